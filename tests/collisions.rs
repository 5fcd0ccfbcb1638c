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
    let bunny = read_mesh("/work/shared/data/meshes/bunny.ply").unwrap();
    squashed(bunny.vertices, bunny.faces, 1e-3, 1e-5)
}

/// two-cubes-close.ply at rest; dhat 0.1, since at 1e-3 nothing is active (the gap is 6.3e-3).
pub fn two_cubes() -> Case {
    let cubes = read_mesh("/work/shared/data/meshes/two-cubes-close.ply").unwrap();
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

#[test]
fn minimum_distance_equals_ipctk() {
    // ipctk's compute_minimum_distance (squared, thickness not subtracted).
    for (case, expected) in [(bunny(), 4.39958316484019011e-09), (two_cubes(), 4.00220408622374124e-05), (sphere(), 1.06159695843056919e-07)] {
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
    for dhat in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert_eq!(name(Collisions::build(&case.mesh, &case.vertices, dhat, 0.0, method).unwrap_err()), "dhat");
    }
    for dmin in [-1e-3, f64::NAN, f64::INFINITY] {
        assert_eq!(name(Collisions::build(&case.mesh, &case.vertices, 0.1, dmin, method).unwrap_err()), "dmin");
    }
    let c = Collisions::build(&case.mesh, &case.vertices, 0.1, 0.0, method).unwrap();
    let other = sphere();
    assert_eq!(name(c.compute_minimum_distance(&other.mesh, &other.vertices).unwrap_err()), "mesh");
    let options = CollisionSetOptions { use_improved_max_approximator: true, ..Default::default() };
    let e = Collisions::build_with_options(&case.mesh, &case.vertices, 0.1, 0.0, method, options).unwrap_err();
    assert_eq!(name(e), "use_improved_max_approximator");
    let mut candidates = diffipc::candidates::Candidates::new();
    candidates.fv.push(diffipc::candidates::FaceVertexCandidate { face_id: 10_000, vertex_id: 0 });
    let e = Collisions::from_candidates(&candidates, &case.mesh, &case.vertices, 0.1, 0.0, Default::default()).unwrap_err();
    assert_eq!(name(e), "candidates.fv");
}
