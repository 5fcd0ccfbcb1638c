//! Collision sets: counts per type equal IPC Toolkit 1.6.1's on the tutorial case, two cubes
//! and a generated 10k-vertex sphere; demotion, merging, dmin, plane-vertex pairs, bad input.
//!
//! The pinned counts were measured with `ipctk.NormalCollisions().build(mesh, vertices, dhat,
//! dmin)` (ipctk 1.6.1, default broad phase) on the same arrays.

use diffipc::Error;
use diffipc::broad_phase::BroadPhaseMethod;
use diffipc::collisions::{CollisionSetOptions, Collisions};
use diffipc::mesh::{CollisionMesh, Plane, edges, generate, read_mesh};

/// A named case: the mesh, the positions, dhat, and a nonzero dmin to test thickness with.
pub struct Case {
    pub mesh: CollisionMesh,
    pub vertices: Vec<f64>,
    pub dhat: f64,
    pub dmin: f64,
}

fn squashed(rest: Vec<f64>, faces: Vec<[usize; 3]>, dhat: f64, dmin: f64) -> Case {
    let mesh = CollisionMesh::new(rest.clone(), 3, edges(&faces), faces).unwrap();
    let mut vertices = rest;
    for v in vertices.chunks_mut(3) {
        v[1] *= 0.01;
    }
    Case { mesh, vertices, dhat, dmin }
}

/// The tutorial: bunny.ply squashed to 1% of its height, dhat 1e-3.
pub fn bunny() -> Case {
    let bunny = read_mesh(concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/data/meshes/bunny.ply")).unwrap();
    squashed(bunny.vertices, bunny.faces, 1e-3, 1e-5)
}

/// two-cubes-close.ply at rest; dhat 0.1, since at 1e-3 nothing is active (the gap is 6.3e-3).
pub fn two_cubes() -> Case {
    let cubes = read_mesh(concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/data/meshes/two-cubes-close.ply")).unwrap();
    let mesh = CollisionMesh::new(cubes.vertices.clone(), 3, edges(&cubes.faces), cubes.faces).unwrap();
    Case { mesh, vertices: cubes.vertices, dhat: 0.1, dmin: 1e-3 }
}

/// A 10,242-vertex icosphere (5 subdivisions) squashed to 1% of its height, dhat 1e-3.
pub fn sphere() -> Case {
    let sphere = generate::icosphere(5, 1.0);
    squashed(sphere.vertices, sphere.faces, 1e-3, 1e-5)
}

fn counts(c: &Collisions) -> [usize; 4] {
    [c.vv().len(), c.ev().len(), c.ee().len(), c.fv().len()]
}

fn build(case: &Case, dmin: f64, area_weighting: bool) -> Collisions {
    let options = CollisionSetOptions { use_area_weighting: area_weighting, ..Default::default() };
    Collisions::build_with_options(&case.mesh, &case.vertices, case.dhat, dmin, BroadPhaseMethod::default(), options)
        .unwrap()
}

#[test]
fn tutorial_bunny_counts_equal_ipctk() {
    let case = bunny();
    assert_eq!(case.mesh.num_vertices(), case.vertices.len() / 3);
    for area_weighting in [false, true] {
        assert_eq!(counts(&build(&case, 0.0, area_weighting)), [9, 1123, 6145, 1317]);
        assert_eq!(counts(&build(&case, case.dmin, area_weighting)), [9, 1138, 6206, 1326]);
    }
}

#[test]
fn two_cubes_counts_equal_ipctk() {
    let case = two_cubes();
    assert_eq!(counts(&build(&case, 0.0, false)), [110, 149, 184, 42]);
    assert_eq!(counts(&build(&case, case.dmin, true)), [110, 149, 184, 42]);
    // ipctk at dhat 1e-2: 20 vertex-vertex pairs (between the codimensional vertices) only.
    let c = Collisions::build(&case.mesh, &case.vertices, 1e-2, 0.0, BroadPhaseMethod::default()).unwrap();
    assert_eq!(counts(&c), [20, 0, 0, 0]);
    let c = Collisions::build(&case.mesh, &case.vertices, 1e-3, 0.0, BroadPhaseMethod::default()).unwrap();
    assert!(c.is_empty());
}

#[test]
fn generated_sphere_counts_equal_ipctk() {
    let case = sphere();
    assert!(case.mesh.num_vertices() >= 10_000);
    assert_eq!(counts(&build(&case, 0.0, false)), [318, 1964, 4668, 360]);
    assert_eq!(counts(&build(&case, case.dmin, true)), [318, 1972, 4684, 360]);
}

#[test]
fn every_broad_phase_gives_the_same_set() {
    let case = two_cubes();
    let reference = build(&case, 0.0, true);
    for method in BroadPhaseMethod::ALL {
        let c = Collisions::build_with_options(
            &case.mesh,
            &case.vertices,
            case.dhat,
            0.0,
            method,
            CollisionSetOptions { use_area_weighting: true, ..Default::default() },
        )
        .unwrap();
        assert_eq!(c, reference, "{method:?}");
    }
}

/// The simulator's reuse of one broad phase: candidates built with their boxes inflated a
/// margin `m` more serve every position moved by at most `m` per coordinate, giving the set
/// a fresh build gives there (with area weighting, so weights are compared too).
#[test]
fn candidates_with_a_margin_serve_positions_moved_less_than_it() {
    use diffipc::candidates::Candidates;
    for case in [bunny(), two_cubes()] {
        let (dhat, dmin) = (case.dhat, case.dmin);
        let margin = dhat + dmin;
        let options = CollisionSetOptions { use_area_weighting: true, ..Default::default() };
        let method = BroadPhaseMethod::default();
        let candidates =
            Candidates::build(&case.mesh, &case.vertices, None, 0.5 * (dhat + dmin) + margin, method).unwrap();
        let at_start = Collisions::build_with_options(&case.mesh, &case.vertices, dhat, dmin, method, options).unwrap();
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut changed = 0;
        for trial in 0..4 {
            // Every coordinate moved by up to the margin, some by exactly it.
            let moved: Vec<f64> = case
                .vertices
                .iter()
                .map(|x| {
                    state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                    let u = (state >> 11) as f64 / (1u64 << 53) as f64;
                    let step =
                        if trial == 0 { margin * if u < 0.5 { -1.0 } else { 1.0 } } else { margin * (2.0 * u - 1.0) };
                    x + step
                })
                .collect();
            let fresh = Collisions::build_with_options(&case.mesh, &moved, dhat, dmin, method, options).unwrap();
            let reused = Collisions::from_candidates(&candidates, &case.mesh, &moved, dhat, dmin, options).unwrap();
            assert_eq!(reused, fresh, "trial {trial}");
            changed += usize::from(fresh != at_start);
        }
        assert!(changed > 0, "the moves change the collision set");
    }
}

#[test]
fn minimum_distance_equals_ipctk() {
    // ipctk's compute_minimum_distance (squared, thickness not subtracted).
    for (case, expected) in [
        (bunny(), 4.39958316484019011e-09),
        (two_cubes(), 4.00220408622374124e-05),
        (sphere(), 1.06159695843056919e-07),
    ] {
        let c = build(&case, case.dmin, false);
        let d = c.compute_minimum_distance(&case.mesh, &case.vertices).unwrap();
        assert!((d - expected).abs() <= 1e-12 * expected, "{d} vs {expected}");
    }
    let empty = Collisions::default();
    let case = two_cubes();
    assert_eq!(empty.compute_minimum_distance(&case.mesh, &case.vertices).unwrap(), f64::INFINITY);
}

/// A vertex above the interior of the middle of a 2x2-square grid, near grid vertex 4 (at
/// (1, 1, 0)): the face-vertex candidates of the six faces around vertex 4 that the point is
/// not over are demoted to its vertex or edges, and merge.
#[test]
fn demoted_candidates_merge_by_summed_weight() {
    let mut rest: Vec<f64> = (0..9).flat_map(|k| [(k % 3) as f64, (k / 3) as f64, 0.0]).collect();
    let mut faces = Vec::new();
    for j in 0..2 {
        for i in 0..2 {
            let a = j * 3 + i;
            faces.extend([[a, a + 1, a + 4], [a, a + 4, a + 3]]);
        }
    }
    rest.extend([1.02, 1.03, 0.05, 1.5, 1.1, 0.3, 1.1, 1.6, 0.3]);
    faces.push([9, 10, 11]);
    let mesh = CollisionMesh::new(rest.clone(), 3, edges(&faces), faces).unwrap();
    let c = Collisions::build(&mesh, &rest, 0.2, 0.0, BroadPhaseMethod::BruteForce).unwrap();
    // As ipctk 1.6.1: ev (9; 4-5), (9; 4-7), (9; 4-8) each of weight 3, fv (9; 4 8 7) of
    // weight 1, vv (4, 9) of weight 9; barrier potential 0.06398512900157075.
    assert_eq!(c.vv().len(), 1);
    assert_eq!((c.vv()[0].vertex_ids, c.vv()[0].weight), ([4, 9], 9.0));
    let ev: Vec<_> = c.ev().iter().map(|e| (e.vertex_ids, e.weight)).collect();
    assert_eq!(ev.len(), 3);
    for (ids, weight) in ev {
        assert_eq!((ids[0], ids[1], weight), (9, 4, 3.0));
    }
    assert_eq!((c.fv().len(), c.ee().len()), (1, 0));
    assert_eq!(c.fv()[0].vertex_ids, [9, 4, 8, 7]);
    let b = diffipc::potentials::BarrierPotential::new(0.2).unwrap();
    let value = b.value(&c, &mesh, &rest).unwrap();
    assert!((value - 0.06398512900157075).abs() < 1e-12 * value, "{value}");
}

#[test]
fn planes_give_plane_vertex_collisions() {
    let sphere = generate::icosphere(1, 1.0);
    let mesh = CollisionMesh::new(sphere.vertices.clone(), 3, edges(&sphere.faces), sphere.faces)
        .unwrap()
        .with_planes([Plane::new(&[0.0, -1.05, 0.0], &[0.0, 2.0, 0.0]).unwrap()])
        .unwrap();
    let c = Collisions::build(&mesh, &sphere.vertices, 0.1, 0.0, BroadPhaseMethod::default()).unwrap();
    let lowest = sphere.vertices.chunks(3).filter(|p| p[1] + 1.05 < 0.1).count();
    assert!(lowest >= 1);
    assert_eq!(c.pv().len(), lowest);
    let d = c.compute_minimum_distance(&mesh, &sphere.vertices).unwrap();
    assert!((d - 0.05f64.powi(2)).abs() < 1e-12);
}

#[test]
fn two_dimensional_meshes_give_edge_vertex_and_vertex_vertex() {
    // Two polylines 0.05 apart; every closest pair is vertex-to-edge-interior or vertex-vertex.
    let rest = vec![0.0, 0.0, 0.3, 0.0, 0.5, 0.0, 1.2, 0.0, 2.0, 0.0, 0.1, 0.05, 0.7, 0.05, 1.0, 0.05, 1.9, 0.05];
    let edges = vec![[0, 1], [1, 2], [2, 3], [3, 4], [5, 6], [6, 7], [7, 8]];
    let mesh = CollisionMesh::new(rest.clone(), 2, edges, vec![]).unwrap();
    let c = Collisions::build_with_options(
        &mesh,
        &rest,
        0.1,
        0.0,
        BroadPhaseMethod::default(),
        CollisionSetOptions { use_area_weighting: true, ..Default::default() },
    )
    .unwrap();
    assert_eq!((c.ee().len(), c.fv().len()), (0, 0));
    // ipctk 1.6.1 with area weighting: 7 edge-vertex collisions of weight vertex_area / 2.
    assert_eq!(c.ev().len(), 7);
    let mut weights: Vec<f64> = c.ev().iter().map(|e| e.weight).collect();
    weights.sort_by(f64::total_cmp);
    let expected = [0.125, 0.15, 0.225, 0.225, 0.225, 0.3, 0.375];
    for (w, e) in weights.iter().zip(expected) {
        assert!((w - e).abs() < 1e-15, "{weights:?}");
    }
}

#[test]
fn bad_input_is_an_error_naming_the_argument() {
    let case = two_cubes();
    let method = BroadPhaseMethod::default();
    let name = |e: Error| match e {
        Error::Shape { name, .. } | Error::NotFinite { name, .. } | Error::OutOfRange { name, .. } => name,
        other => panic!("unexpected {other:?}"),
    };
    let short = &case.vertices[..case.vertices.len() - 3];
    assert_eq!(name(Collisions::build(&case.mesh, short, 0.1, 0.0, method).unwrap_err()), "vertices");
    let mut nan = case.vertices.clone();
    nan[7] = f64::NAN;
    assert_eq!(name(Collisions::build(&case.mesh, &nan, 0.1, 0.0, method).unwrap_err()), "vertices");
    nan[7] = f64::INFINITY;
    assert_eq!(name(Collisions::build(&case.mesh, &nan, 0.1, 0.0, method).unwrap_err()), "vertices");
    // Beyond 1e75 the barrier's fourth powers of distances would overflow.
    for dhat in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e76, 1e150] {
        assert_eq!(name(Collisions::build(&case.mesh, &case.vertices, dhat, 0.0, method).unwrap_err()), "dhat");
        assert_eq!(name(diffipc::potentials::BarrierPotential::new(dhat).unwrap_err()), "dhat");
    }
    for dmin in [-1e-3, f64::NAN, f64::INFINITY, 1e76] {
        assert_eq!(name(Collisions::build(&case.mesh, &case.vertices, 0.1, dmin, method).unwrap_err()), "dmin");
    }
    let c = Collisions::build(&case.mesh, &case.vertices, 0.1, 0.0, method).unwrap();
    let other = sphere();
    assert_eq!(name(c.compute_minimum_distance(&other.mesh, &other.vertices).unwrap_err()), "mesh");
    // The improved max approximator has no rule (pinned against ipctk) for codimensional
    // edges in 3D.
    let options = CollisionSetOptions { use_improved_max_approximator: true, ..Default::default() };
    let mut codim = diffipc::candidates::Candidates::new();
    codim.ev.push(diffipc::candidates::EdgeVertexCandidate { edge_id: 0, vertex_id: 200 });
    let e = Collisions::from_candidates(&codim, &case.mesh, &case.vertices, 0.1, 0.0, options).unwrap_err();
    assert_eq!(name(e), "use_improved_max_approximator");
    let mut candidates = diffipc::candidates::Candidates::new();
    candidates.fv.push(diffipc::candidates::FaceVertexCandidate { face_id: 10_000, vertex_id: 0 });
    let e =
        Collisions::from_candidates(&candidates, &case.mesh, &case.vertices, 0.1, 0.0, Default::default()).unwrap_err();
    assert_eq!(name(e), "candidates.fv");
}

// The improved max approximator (ipctk `collision_set_type = IMPROVED_MAX_APPROX`).
//
// Reference values were measured with ipctk 1.6.1 run single-threaded
// (`ipctk.set_num_threads(1)`) with `broad_phase=ipctk.HashGrid()`: ipctk merges edge-edge
// correction terms by (unordered edge pair, distance type), so its result depends on the
// orientation of its edge-edge candidates and, with several threads, on thread timing (its
// value on the bunny varies by ~1e-4 relative from run to run). HashGrid orders each
// candidate's edges as diffipc's broad phases do (smaller id first); ipctk's default broad
// phase (LBVH) does not, and gives values ~1e-3 different on the bunny. With area weighting
// ipctk also keeps terms that cancel to rounding (|w| ~ 1e-17); the counts below leave them
// out, as diffipc drops them.

pub fn improved(case: &Case, dmin: f64, area_weighting: bool) -> Collisions {
    let options = CollisionSetOptions { use_area_weighting: area_weighting, use_improved_max_approximator: true };
    Collisions::build_with_options(&case.mesh, &case.vertices, case.dhat, dmin, BroadPhaseMethod::default(), options)
        .unwrap()
}

#[test]
fn improved_max_approximator_counts_equal_ipctk() {
    // [vv, ev, ee, fv] for (dmin, area weighting) = (0, no), (0, yes), (dmin, no), (dmin, yes).
    let table = [
        (bunny(), [[9, 947, 6462, 1317], [9, 1152, 6554, 1317], [9, 960, 6525, 1326], [9, 1167, 6615, 1326]]),
        (two_cubes(), [[104, 116, 261, 42], [104, 141, 252, 42], [104, 116, 261, 42], [104, 141, 252, 42]]),
        (
            sphere(),
            [[310, 1580, 10365, 360], [274, 2080, 10527, 360], [310, 1580, 10396, 360], [274, 2088, 10562, 360]],
        ),
    ];
    for (case, expected) in table {
        let got = [
            counts(&improved(&case, 0.0, false)),
            counts(&improved(&case, 0.0, true)),
            counts(&improved(&case, case.dmin, false)),
            counts(&improved(&case, case.dmin, true)),
        ];
        assert_eq!(got, expected);
    }
}

#[test]
fn improved_max_approximator_gives_integer_weights_without_area_weighting() {
    let case = bunny();
    let c = improved(&case, 0.0, false);
    let weights =
        c.vv().iter().map(|x| x.weight).chain(c.ev().iter().map(|x| x.weight)).chain(c.ee().iter().map(|x| x.weight));
    let mut negative = 0;
    for w in weights {
        assert!(w == w.round() && w != 0.0, "{w}");
        negative += usize::from(w < 0.0);
    }
    assert!(negative > 0);
    assert!(c.fv().iter().all(|x| x.weight == 1.0));
}

/// A closed fan of `k` triangles around vertex 0 at the origin in the plane y = 0, rim
/// radius 1, and one free vertex at `p`; the edges in ipctk's `edges(faces)` order.
pub fn fan(k: usize, p: [f64; 3]) -> (CollisionMesh, Vec<f64>) {
    let mut rest = vec![0.0; 3];
    for i in 0..k {
        let angle = 2.0 * std::f64::consts::PI * i as f64 / k as f64;
        rest.extend([angle.cos(), 0.0, angle.sin()]);
    }
    rest.extend(p);
    let faces: Vec<[usize; 3]> = (0..k).map(|i| [0, 1 + i, 1 + (i + 1) % k]).collect();
    let mesh = CollisionMesh::new(rest.clone(), 3, edges(&faces), faces).unwrap();
    (mesh, rest)
}

fn improved_options(area_weighting: bool) -> CollisionSetOptions {
    CollisionSetOptions { use_area_weighting: area_weighting, use_improved_max_approximator: true }
}

#[test]
fn improved_point_above_a_closed_fan_vertex_counts_the_vertex_once() {
    // ipctk: vv (0, 6) weight 6 (five demoted face-vertex pairs plus the interior vertex) and
    // an edge-vertex collision of weight -1 on each of the five spokes; with area weighting
    // (the free vertex has area 1) 1.5 and -0.25.
    let (mesh, x) = fan(5, [0.0, 0.01, 0.0]);
    let spokes = [0, 1, 3, 5, 7];
    assert_eq!(mesh.edges(), [[0, 1], [0, 2], [1, 2], [0, 3], [2, 3], [0, 4], [3, 4], [0, 5], [1, 5], [4, 5]]);
    for (area_weighting, vv, ev) in [(false, 6.0, -1.0), (true, 1.5, -0.25)] {
        let c = Collisions::build_with_options(
            &mesh,
            &x,
            0.1,
            0.0,
            BroadPhaseMethod::BruteForce,
            improved_options(area_weighting),
        )
        .unwrap();
        assert_eq!(counts(&c), [1, 5, 0, 0]);
        assert_eq!((c.vv()[0].vertex_ids, c.vv()[0].weight), ([0, 6], vv));
        for (collision, edge) in c.ev().iter().zip(spokes) {
            assert_eq!((collision.edge_id, collision.vertex_id, collision.weight), (edge, 6, ev));
        }
        // ipctk's barrier potential (dhat 0.1): one vertex-vertex barrier (times 1/4 with
        // area weighting), where the plain IPC sum counts it five times.
        let b = diffipc::potentials::BarrierPotential::new(0.1).unwrap();
        let expected = if area_weighting { 1.12838182482173353e-04 } else { 4.51352729928693414e-04 };
        let value = b.value(&c, &mesh, &x).unwrap();
        assert!((value - expected).abs() <= 1e-12 * expected, "{value} vs {expected}");
    }
}

#[test]
fn improved_point_above_an_open_fan_subtracts_interior_spokes_only() {
    // Three triangles of a fan opened at one side (angles 2 pi i / 4.5): ipctk gives vv (0, 5)
    // weight 4 and -1 on the two interior spokes, none on the boundary spokes.
    let mut rest = vec![0.0; 3];
    for i in 0..4 {
        let angle = 2.0 * std::f64::consts::PI * i as f64 / 4.5;
        rest.extend([angle.cos(), 0.0, angle.sin()]);
    }
    rest.extend([0.0, 0.01, 0.0]);
    let faces = vec![[0, 1, 2], [0, 2, 3], [0, 3, 4]];
    let mesh = CollisionMesh::new(rest.clone(), 3, edges(&faces), faces).unwrap();
    let c =
        Collisions::build_with_options(&mesh, &rest, 0.1, 0.0, BroadPhaseMethod::BruteForce, improved_options(false))
            .unwrap();
    let ev: Vec<_> = c.ev().iter().map(|x| (mesh.edges()[x.edge_id], x.vertex_id, x.weight)).collect();
    assert_eq!(ev, [([0, 2], 5, -1.0), ([0, 3], 5, -1.0)]);
    assert_eq!((c.vv().len(), c.vv()[0].vertex_ids, c.vv()[0].weight), (1, [0, 5], 4.0));
}

/// Two cones, tip to tip: a 5-triangle cone pointing up with its tip at the origin and a
/// 4-triangle cone pointing down with its tip at (0.001, 0.01, 0.002).
pub fn cones() -> (CollisionMesh, Vec<f64>) {
    let mut rest = vec![0.0; 3];
    for i in 0..5 {
        let angle = 2.0 * std::f64::consts::PI * i as f64 / 5.0;
        rest.extend([angle.cos(), -0.5, angle.sin()]);
    }
    let tip = [0.001, 0.01, 0.002];
    rest.extend(tip);
    for i in 0..4 {
        let angle = 2.0 * std::f64::consts::PI * i as f64 / 4.0 + 0.4;
        rest.extend([tip[0] + angle.cos(), tip[1] + 0.5, tip[2] + angle.sin()]);
    }
    let mut faces: Vec<[usize; 3]> = (0..5).map(|i| [0, 1 + i, 1 + (i + 1) % 5]).collect();
    faces.extend((0..4).map(|i| [6, 7 + (i + 1) % 4, 7 + i]));
    let mesh = CollisionMesh::new(rest.clone(), 3, edges(&faces), faces).unwrap();
    (mesh, rest)
}

#[test]
fn improved_cone_tips_give_one_negative_vertex_vertex_collision() {
    // ipctk: the only collision is vv (0, 6) of weight -9 (plain IPC: 4 + 5 + 20 = 29 copies;
    // the approximator is not exact for edge-edge near two vertices, as in ipctk).
    let (mesh, x) = cones();
    let c = Collisions::build_with_options(&mesh, &x, 0.1, 0.0, BroadPhaseMethod::default(), improved_options(false))
        .unwrap();
    assert_eq!(counts(&c), [1, 0, 0, 0]);
    assert_eq!((c.vv()[0].vertex_ids, c.vv()[0].weight), ([0, 6], -9.0));
}

/// A closed fan of four triangles and a triangle whose edge (5, 6) runs just above the fan,
/// over vertex 0, nearly parallel to the spokes along x (mollified edge-edge pairs).
pub fn nearly_parallel_edge_over_a_fan() -> (CollisionMesh, Vec<f64>) {
    let (fan_mesh, mut rest) = fan(4, [-0.3, 0.01, 0.0001]);
    rest.extend([2.0, 0.01, 0.01, 1.0, 2.0, 0.0001]);
    let mut faces = fan_mesh.faces().to_vec();
    faces.push([5, 6, 7]);
    let mesh = CollisionMesh::new(rest.clone(), 3, edges(&faces), faces).unwrap();
    (mesh, rest)
}

#[test]
fn improved_nearly_parallel_edges_keep_their_mollifier() {
    use diffipc::distance::EdgeEdgeDistanceType::*;
    // ipctk (edges [0,1] [0,2] [1,2] [0,3] [2,3] [0,4] [1,4] [3,4] [5,6] [5,7] [6,7]): ee (0, 8,
    // EA0_EB) 1, (1, 8, EA_EB) 1, (2, 8, EA_EB) 1, (3, 8, EA_EB0) -1, (8, 0, EA_EB0) -1,
    // (8, 0, EA_EB1) -1; ev (3; 5) 1, (8; 0) 1, (8; 1) 1; fv (1; 5) 1.
    let (mesh, x) = nearly_parallel_edge_over_a_fan();
    assert_eq!(mesh.edges(), [[0, 1], [0, 2], [1, 2], [0, 3], [2, 3], [0, 4], [1, 4], [3, 4], [5, 6], [5, 7], [6, 7]]);
    let c = Collisions::build_with_options(&mesh, &x, 0.1, 0.0, BroadPhaseMethod::default(), improved_options(false))
        .unwrap();
    let mut ee: Vec<_> = c
        .ee()
        .iter()
        .map(|x| {
            let (a, b) = if x.dtype == EA_EB {
                (x.edge0_id.min(x.edge1_id), x.edge0_id.max(x.edge1_id))
            } else {
                (x.edge0_id, x.edge1_id)
            };
            (a, b, x.dtype, x.weight)
        })
        .collect();
    ee.sort_by_key(|&(a, b, d, _)| (a, b, d as u8));
    assert_eq!(
        ee,
        [
            (0, 8, EA0_EB, 1.0),
            (1, 8, EA_EB, 1.0),
            (2, 8, EA_EB, 1.0),
            (3, 8, EA_EB0, -1.0),
            (8, 0, EA_EB0, -1.0),
            (8, 0, EA_EB1, -1.0)
        ]
    );
    assert!(c.ee().iter().all(|x| x.eps_x > 0.0));
    let ev: Vec<_> = c.ev().iter().map(|x| (x.edge_id, x.vertex_id, x.weight)).collect();
    assert_eq!(ev, [(3, 5, 1.0), (8, 0, 1.0), (8, 1, 1.0)]);
    assert_eq!((c.fv().len(), c.fv()[0].face_id, c.fv()[0].vertex_id, c.fv()[0].weight), (1, 1, 5, 1.0));
    assert!(c.vv().is_empty());
}

/// 2D: a vertex of three edges (a star at (0, 0)) and a free edge from (0.01, 0.02).
pub fn star_2d() -> (CollisionMesh, Vec<f64>) {
    let rest = vec![-1.0, 0.0, 0.0, 0.0, 1.2, 0.0, 0.0, -1.0, 0.01, 0.02, 3.0, 3.0];
    let mesh = CollisionMesh::new(rest.clone(), 2, vec![[0, 1], [1, 2], [1, 3], [4, 5]], vec![]).unwrap();
    (mesh, rest)
}

#[test]
fn improved_two_dimensional_star_counts_the_shared_vertex_once() {
    // ipctk: vv (1, 4) 1 and ev (1; 4) 1 (plain IPC: vv weight 3); with area weighting
    // 0.8 = a_1 / 2 and 1.0553583514617204 = a_4 / 2.
    let (mesh, x) = star_2d();
    for (area_weighting, vv, ev) in [(false, 1.0, 1.0), (true, 0.8000000000000003, 1.0553583514617204)] {
        let c = Collisions::build_with_options(
            &mesh,
            &x,
            0.1,
            0.0,
            BroadPhaseMethod::default(),
            improved_options(area_weighting),
        )
        .unwrap();
        assert_eq!(counts(&c), [1, 1, 0, 0]);
        assert_eq!(c.vv()[0].vertex_ids, [1, 4]);
        assert_eq!((c.ev()[0].edge_id, c.ev()[0].vertex_id), (1, 4));
        assert!((c.vv()[0].weight - vv).abs() < 1e-15 && (c.ev()[0].weight - ev).abs() < 1e-15);
    }
}

/// The edge-edge mollifier and its gradient in one evaluation are exactly the separate ones,
/// below the threshold (nearly parallel edges) and beyond it (crossing edges).
#[test]
fn edge_edge_mollifier_with_gradient_equals_the_separate_calls() {
    use diffipc::collisions::{CollisionStencil, EdgeEdgeCollision};
    use diffipc::distance::EdgeEdgeDistanceType;
    use nalgebra::SVector;
    let collision = EdgeEdgeCollision {
        edge0_id: 0,
        edge1_id: 1,
        vertex_ids: [0, 1, 2, 3],
        eps_x: 1e-3,
        dtype: EdgeEdgeDistanceType::EA_EB,
        weight: 1.0,
    };
    let nearly_parallel = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.1, 1e-3, 0.01, 1.2, 1e-3, 0.0101];
    let crossing = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.5, -0.5, 0.01, 0.5, 0.5, 0.01];
    for x in [nearly_parallel, crossing] {
        let x = SVector::<f64, 12>::from_column_slice(&x);
        let (m, gradient) = collision.mollifier_with_gradient(&x);
        assert_eq!(m.to_bits(), collision.mollifier(&x).to_bits());
        match gradient {
            Some(g) => assert_eq!(g, collision.mollifier_gradient(&x)),
            None => assert_eq!(collision.mollifier_gradient(&x), SVector::<f64, 12>::zeros()),
        }
    }
    let near = SVector::<f64, 12>::from_column_slice(&nearly_parallel);
    assert!(collision.mollifier_with_gradient(&near).1.is_some(), "the nearly parallel pair is below eps_x");
}
