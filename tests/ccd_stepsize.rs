//! The narrow-phase abstraction, per-candidate CCD, the collision-free step size and the
//! exact self-intersection test, on hand-made pairs, random scenes and the shared meshes.

use diffipc::Error;
use diffipc::broad_phase::BroadPhaseMethod;
use diffipc::candidates::{Candidates, EdgeEdgeCandidate, FaceVertexCandidate};
use diffipc::ccd::{
    AdditiveCcd, NarrowPhaseCcd, TightInclusionCcd, compute_collision_free_stepsize,
    compute_collision_free_stepsize_assuming_intersection_free, is_step_collision_free,
};
use diffipc::collisions::Collisions;
use diffipc::intersections::{edge_triangle_intersect, has_intersections, segment_segment_intersect};
use diffipc::mesh::io::{read_csv_edges, read_csv_vertices};
use diffipc::mesh::{CollisionMesh, edges, read_mesh};
use nalgebra::Vector3;

const HASH_GRID: BroadPhaseMethod = BroadPhaseMethod::HashGrid;

fn data(path: &str) -> String {
    format!("{}/../shared/data/meshes/{path}", env!("CARGO_MANIFEST_DIR"))
}

/// The mesh with the vertices no face uses removed (two-cubes files carry 18 stray ones).
fn surface(path: &str) -> (Vec<f64>, Vec<[usize; 3]>) {
    let mesh = read_mesh(data(path)).unwrap();
    let mut new_id = vec![usize::MAX; mesh.num_vertices()];
    let mut vertices = Vec::new();
    let faces = mesh
        .faces
        .iter()
        .map(|face| {
            face.map(|v| {
                if new_id[v] == usize::MAX {
                    new_id[v] = vertices.len() / 3;
                    vertices.extend_from_slice(&mesh.vertices[3 * v..3 * v + 3]);
                }
                new_id[v]
            })
        })
        .collect();
    (vertices, faces)
}

fn mesh_3d(vertices: &[f64], faces: &[[usize; 3]]) -> CollisionMesh {
    CollisionMesh::new(vertices.to_vec(), 3, edges(faces), faces.to_vec()).unwrap()
}

fn lerp(a: &[f64], b: &[f64], t: f64) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x + t * (y - x)).collect()
}

/// Stepping by the returned fraction is collision free, leaves no intersection and keeps
/// at least `min_distance`; the fraction is in [0, 1]. Returns it.
fn check_step_invariants(mesh: &CollisionMesh, v0: &[f64], v1: &[f64], min_distance: f64) -> f64 {
    check_step_invariants_with(mesh, v0, v1, min_distance, &TightInclusionCcd::default())
}

/// [`check_step_invariants`] with the narrow phase `ccd` in the search (the checks of the
/// result keep the default Tight Inclusion).
fn check_step_invariants_with<N: NarrowPhaseCcd>(
    mesh: &CollisionMesh,
    v0: &[f64],
    v1: &[f64],
    min_distance: f64,
    narrow_phase: &N,
) -> f64 {
    let ccd = TightInclusionCcd::default();
    let alpha = compute_collision_free_stepsize(mesh, v0, v1, HASH_GRID, min_distance, narrow_phase).unwrap();
    assert!((0.0..=1.0).contains(&alpha), "{alpha}");
    let v_alpha = lerp(v0, v1, alpha);
    assert!(is_step_collision_free(mesh, v0, &v_alpha, HASH_GRID, min_distance, &ccd).unwrap(), "alpha {alpha}");
    assert!(!has_intersections(mesh, &v_alpha, HASH_GRID).unwrap());
    let dhat = 2.0 * min_distance + 1e-3;
    let collisions = Collisions::build(mesh, &v_alpha, dhat, 0.0, HASH_GRID).unwrap();
    let closest = collisions.compute_minimum_distance(mesh, &v_alpha).unwrap();
    assert!(closest.sqrt() > min_distance, "closest {} < {min_distance}", closest.sqrt());
    // The full step is collision free exactly when the fraction is 1 (up to false positives,
    // which only ever shorten the step).
    if alpha == 1.0 {
        assert!(is_step_collision_free(mesh, v0, v1, HASH_GRID, min_distance, &ccd).unwrap());
    }
    alpha
}

#[test]
fn narrow_phase_defaults_are_ipc_toolkits() {
    let ccd = TightInclusionCcd::default();
    assert_eq!((ccd.tolerance, ccd.max_iterations, ccd.conservative_rescaling), (1e-6, 10_000_000, 0.8));
    assert_eq!(TightInclusionCcd::SMALL_TOI, 1e-6);
}

#[test]
fn narrow_phase_seed_case_stops_just_before_the_triangle() {
    let (t0, t1, t2) = (Vector3::new(-1.0, 0.0, 1.0), Vector3::new(1.0, 0.0, 1.0), Vector3::new(0.0, 0.0, -1.0));
    let (p_t0, p_t1) = (Vector3::new(0.0, -1.0, 0.0), Vector3::new(0.0, 1.0, 0.0));
    let ccd = TightInclusionCcd::default();
    let toi = ccd.point_triangle_ccd(&p_t0, &t0, &t1, &t2, &p_t1, &t0, &t1, &t2, 0.0, 1.0).unwrap().unwrap();
    // The effective separation is min(0.2 * 1, 1e-4): the contact at 0.5 less 0.5e-4.
    assert!(toi <= 0.5 - 4e-5 && toi > 0.499, "{toi}");
    // With tmax below the impact there is none.
    assert_eq!(ccd.point_triangle_ccd(&p_t0, &t0, &t1, &t2, &p_t1, &t0, &t1, &t2, 0.0, 0.4).unwrap(), None);
}

#[test]
fn narrow_phase_starting_in_contact_is_toi_zero() {
    let ccd = TightInclusionCcd::default();
    let (a, b) = (Vector3::zeros(), Vector3::new(0.01, 0.0, 0.0));
    assert_eq!(ccd.point_point_ccd(&a, &b, &a, &b, 0.1, 1.0).unwrap(), Some(0.0));
    // Separated and not moving: no impact.
    assert_eq!(ccd.point_point_ccd(&a, &b, &a, &b, 0.001, 1.0).unwrap(), None);
}

#[test]
fn narrow_phase_small_toi_retry_is_rescaled() {
    // A point 1e-9 above a triangle moving through it: the first search reports ~0, the
    // retry without the added separation finds the contact at 1e-9 / 2 and scales it by 0.8.
    let (t0, t1, t2) = (Vector3::new(-1.0, 0.0, 1.0), Vector3::new(1.0, 0.0, 1.0), Vector3::new(0.0, 0.0, -1.0));
    let (p_t0, p_t1) = (Vector3::new(0.0, 1e-9, 0.0), Vector3::new(0.0, -1e-9, 0.0));
    let ccd = TightInclusionCcd::default();
    let toi = ccd.point_triangle_ccd(&p_t0, &t0, &t1, &t2, &p_t1, &t0, &t1, &t2, 0.0, 1.0).unwrap().unwrap();
    assert!(toi <= 0.8 * 0.5 + 1e-9 && toi > 0.0, "{toi}");
}

#[test]
fn narrow_phase_rejects_bad_settings_and_input() {
    let (a, b) = (Vector3::zeros(), Vector3::new(1.0, 0.0, 0.0));
    let bad_tolerance = TightInclusionCcd { tolerance: 0.0, ..Default::default() };
    assert!(matches!(bad_tolerance.point_point_ccd(&a, &b, &b, &a, 0.0, 1.0), Err(Error::OutOfRange { .. })));
    let bad_rescaling = TightInclusionCcd { conservative_rescaling: 1.5, ..Default::default() };
    assert!(bad_rescaling.point_point_ccd(&a, &b, &b, &a, 0.0, 1.0).is_err());
    let ccd = TightInclusionCcd::default();
    assert!(ccd.point_point_ccd(&a, &b, &b, &a, -1.0, 1.0).is_err());
    assert!(ccd.point_point_ccd(&a, &b, &b, &a, 0.0, 1.5).is_err());
    let nan = Vector3::new(f64::NAN, 0.0, 0.0);
    assert!(matches!(ccd.point_point_ccd(&a, &b, &nan, &a, 0.0, 1.0), Err(Error::NotFinite { .. })));
}

#[test]
fn candidate_ccd_reads_the_mesh_arrays() {
    // A vertex falling through a triangle (face 0 = vertices 1, 2, 3).
    let v0 = [0.0, 1.0, 0.0, -1.0, 0.0, 1.0, 1.0, 0.0, 1.0, 0.0, 0.0, -1.0];
    let mut v1 = v0;
    v1[1] = -1.0;
    let faces = [[1, 2, 3]];
    let ccd = TightInclusionCcd::default();
    let toi = FaceVertexCandidate { face_id: 0, vertex_id: 0 }.ccd(&v0, &v1, 3, &[], &faces, 0.0, 1.0, &ccd).unwrap();
    assert!(toi.unwrap() <= 0.5 && toi.unwrap() > 0.49);
    let missing = FaceVertexCandidate { face_id: 1, vertex_id: 0 }.ccd(&v0, &v1, 3, &[], &faces, 0.0, 1.0, &ccd);
    assert!(missing.is_err());
    let edge_edge = EdgeEdgeCandidate { edge0_id: 0, edge1_id: 1 }.ccd(&v0, &v1, 3, &[[0, 1]], &faces, 0.0, 1.0, &ccd);
    assert!(edge_edge.is_err());
    assert!(
        FaceVertexCandidate { face_id: 0, vertex_id: 0 }.ccd(&v0, &v1[..9], 3, &[], &faces, 0.0, 1.0, &ccd).is_err()
    );
}

#[test]
fn two_cubes_pushed_together_stop_before_contact() {
    let (v0, faces) = surface("two-cubes-close.ply");
    let mesh = mesh_3d(&v0, &faces);
    // Push the cubes (split at x = 0.7, between them) into each other by 0.4 each.
    let v1: Vec<f64> = v0
        .chunks(3)
        .flat_map(|p| {
            let dx = if p[0] < 0.7 { 0.4 } else { -0.4 };
            [p[0] + dx, p[1], p[2]]
        })
        .collect();
    assert!(!has_intersections(&mesh, &v0, HASH_GRID).unwrap());
    assert!(has_intersections(&mesh, &v1, HASH_GRID).unwrap());
    for min_distance in [0.0, 1e-3] {
        let alpha = check_step_invariants(&mesh, &v0, &v1, min_distance);
        assert!(alpha > 0.0 && alpha < 1.0, "{alpha}");
    }
}

#[test]
fn two_cubes_intersecting_start_gives_zero_and_has_intersections() {
    let (v0, faces) = surface("two-cubes-intersecting.ply");
    let mesh = mesh_3d(&v0, &faces);
    assert!(has_intersections(&mesh, &v0, HASH_GRID).unwrap());
    // A rigid translation: no pair comes closer, so CCD alone would allow the full step.
    let v1: Vec<f64> = v0.iter().map(|x| x + 0.01).collect();
    let ccd = TightInclusionCcd::default();
    assert_eq!(compute_collision_free_stepsize(&mesh, &v0, &v1, HASH_GRID, 0.0, &ccd).unwrap(), 0.0);
    assert!(!is_step_collision_free(&mesh, &v0, &v1, HASH_GRID, 0.0, &ccd).unwrap());
    let candidates = Candidates::build(&mesh, &v0, Some(&v1), 0.0, HASH_GRID).unwrap();
    assert_eq!(candidates.compute_collision_free_stepsize(&mesh, &v0, &v1, 0.0, &ccd).unwrap(), 1.0);
}

#[test]
fn thick_cloth_step_is_shortened_and_safe() {
    let (v0, faces) = surface("thick-cloth/t0.ply");
    let (v1, faces1) = surface("thick-cloth/t1.ply");
    assert_eq!(faces, faces1);
    let mesh = mesh_3d(&v0, &faces);
    for min_distance in [0.0, 1e-3] {
        let alpha = check_step_invariants(&mesh, &v0, &v1, min_distance);
        assert!(alpha > 0.3 && alpha < 0.6, "{alpha}");
    }
}

#[test]
fn additive_ccd_steps_keep_the_invariants() {
    let additive = AdditiveCcd::default();
    let (v0, faces) = surface("thick-cloth/t0.ply");
    let (v1, _) = surface("thick-cloth/t1.ply");
    let mesh = mesh_3d(&v0, &faces);
    for min_distance in [0.0, 1e-3] {
        let alpha = check_step_invariants_with(&mesh, &v0, &v1, min_distance, &additive);
        // Conservative advancement stops at about conservative_rescaling (0.9) of the impact.
        assert!(alpha > 0.3 && alpha < 0.6, "{alpha}");
    }
    let (v0, faces) = surface("two-cubes-close.ply");
    let mesh = mesh_3d(&v0, &faces);
    let v1: Vec<f64> = v0.chunks(3).flat_map(|p| [p[0] + if p[0] < 0.7 { 0.4 } else { -0.4 }, p[1], p[2]]).collect();
    let alpha = check_step_invariants_with(&mesh, &v0, &v1, 0.0, &additive);
    assert!(alpha > 0.0 && alpha < 1.0, "{alpha}");
    let bad = AdditiveCcd { conservative_rescaling: 1.5, ..additive };
    assert!(compute_collision_free_stepsize(&mesh, &v0, &v1, HASH_GRID, 0.0, &bad).is_err());
}

#[test]
fn mesh_2d_step_is_safe() {
    let v0_3 = read_csv_vertices(data("mesh-2D/V_t0.csv"), 3).unwrap();
    let v1_3 = read_csv_vertices(data("mesh-2D/V_t1.csv"), 3).unwrap();
    let all_edges = read_csv_edges(data("mesh-2D/E.csv"), 1).unwrap();
    // Only the vertices the edges use: the file's other 98 are stray points, some on top of
    // each other, which would make the step 0 (as in IPC Toolkit).
    let mut new_id = vec![usize::MAX; v0_3.len() / 3];
    let (mut v0, mut v1) = (Vec::new(), Vec::new());
    let edges: Vec<[usize; 2]> = all_edges
        .iter()
        .map(|e| {
            e.map(|v| {
                if new_id[v] == usize::MAX {
                    new_id[v] = v0.len() / 2;
                    v0.extend_from_slice(&v0_3[3 * v..3 * v + 2]);
                    v1.extend_from_slice(&v1_3[3 * v..3 * v + 2]);
                }
                new_id[v]
            })
        })
        .collect();
    let mesh = CollisionMesh::new(v0.clone(), 2, edges, Vec::new()).unwrap();
    assert!(!has_intersections(&mesh, &v0, HASH_GRID).unwrap());
    for min_distance in [0.0, 1e-3] {
        let alpha = check_step_invariants(&mesh, &v0, &v1, min_distance);
        assert!(alpha > 0.0, "{alpha}");
    }
}

/// A small deterministic generator (xorshift64*), so failures reproduce.
struct Rng(u64);

impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn random_scenes_keep_the_invariants() {
    // Small icospheres at random places moving with random velocities, in 3D; random
    // segments in 2D. The start states that already intersect are skipped.
    let mut rng = Rng(0x1234_5678_9abc_def1);
    let sphere = diffipc::mesh::generate::icosphere(1, 0.3);
    let mut tested = 0;
    for _ in 0..12 {
        let (v0, v1, faces) = three_moving_spheres(&mut rng, &sphere, 2.0, 1.0);
        let mesh = mesh_3d(&v0, &faces);
        if has_intersections(&mesh, &v0, HASH_GRID).unwrap() {
            continue;
        }
        check_step_invariants(&mesh, &v0, &v1, 1e-3 * rng.uniform());
        tested += 1;
    }
    assert!(tested > 3, "{tested}");

    for _ in 0..12 {
        let (mut v0, mut v1, mut edges) = (Vec::new(), Vec::new(), Vec::new());
        for e in 0..20 {
            for _ in 0..2 {
                let p = [rng.uniform() * 4.0, rng.uniform() * 4.0];
                v0.extend_from_slice(&p);
                v1.extend_from_slice(&[p[0] + rng.uniform() - 0.5, p[1] + rng.uniform() - 0.5]);
            }
            edges.push([2 * e, 2 * e + 1]);
        }
        let mesh = CollisionMesh::new(v0.clone(), 2, edges, Vec::new()).unwrap();
        if has_intersections(&mesh, &v0, HASH_GRID).unwrap() {
            continue;
        }
        check_step_invariants(&mesh, &v0, &v1, 0.0);
    }
}

#[test]
fn candidates_level_step_size_equals_the_free_function() {
    let (v0, faces) = surface("thick-cloth/t0.ply");
    let (v1, _) = surface("thick-cloth/t1.ply");
    let mesh = mesh_3d(&v0, &faces);
    let ccd = TightInclusionCcd::default();
    let candidates = Candidates::build(&mesh, &v0, Some(&v1), 0.0, HASH_GRID).unwrap();
    let alpha = candidates.compute_collision_free_stepsize(&mesh, &v0, &v1, 0.0, &ccd).unwrap();
    // Equal up to the search grid: each candidate is searched on [0, earliest so far], which
    // depends on the order threads finish in.
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-6 * a;
    assert!(close(alpha, compute_collision_free_stepsize(&mesh, &v0, &v1, HASH_GRID, 0.0, &ccd).unwrap()));
    assert!(!candidates.is_step_collision_free(&mesh, &v0, &v1, 0.0, &ccd).unwrap());
    // Every broad-phase method gives the same step.
    for method in BroadPhaseMethod::ALL {
        let other = compute_collision_free_stepsize(&mesh, &v0, &v1, method, 0.0, &ccd).unwrap();
        assert!(close(other, alpha), "{method:?}: {other} vs {alpha}");
    }
}

#[test]
fn step_size_rejects_bad_input() {
    let (v0, faces) = surface("cube.ply");
    let mesh = mesh_3d(&v0, &faces);
    let ccd = TightInclusionCcd::default();
    let short = &v0[..v0.len() - 3];
    assert!(matches!(
        compute_collision_free_stepsize(&mesh, &v0, short, HASH_GRID, 0.0, &ccd),
        Err(Error::Shape { .. })
    ));
    let mut nan = v0.clone();
    nan[4] = f64::NAN;
    assert!(matches!(
        compute_collision_free_stepsize(&mesh, &v0, &nan, HASH_GRID, 0.0, &ccd),
        Err(Error::NotFinite { .. })
    ));
    let mut inf = v0.clone();
    inf[0] = f64::INFINITY;
    assert!(is_step_collision_free(&mesh, &inf, &v0, HASH_GRID, 0.0, &ccd).is_err());
    assert!(compute_collision_free_stepsize(&mesh, &v0, &v0, HASH_GRID, -1.0, &ccd).is_err());
    let bad = TightInclusionCcd { tolerance: -1.0, ..Default::default() };
    assert!(compute_collision_free_stepsize(&mesh, &v0, &v0, HASH_GRID, 0.0, &bad).is_err());
    assert!(has_intersections(&mesh, &nan, HASH_GRID).is_err());
    // No motion: the full step.
    assert_eq!(compute_collision_free_stepsize(&mesh, &v0, &v0, HASH_GRID, 0.0, &ccd).unwrap(), 1.0);
}

#[test]
fn exact_predicates_decide_touching_and_near_degenerate_cases() {
    // Touching at an endpoint, collinear overlap, parallel apart, and a crossing.
    assert!(segment_segment_intersect(&[0.0, 0.0], &[1.0, 0.0], &[1.0, 0.0], &[2.0, 1.0]));
    assert!(segment_segment_intersect(&[0.0, 0.0], &[2.0, 0.0], &[1.0, 0.0], &[3.0, 0.0]));
    assert!(!segment_segment_intersect(&[0.0, 0.0], &[1.0, 0.0], &[0.0, 1e-300], &[1.0, 1e-300]));
    assert!(segment_segment_intersect(&[0.0, -1.0], &[0.0, 1.0], &[-1.0, 0.0], &[1.0, 0.0]));
    // A point exactly on a long segment whose floating-point orientation is ambiguous.
    let (a, b) = ([0.1, 0.1], [0.7, 0.7]);
    let c = [0.3_f64, 0.3];
    let (inside, outside) = ([c[0], c[1]], [c[0], f64::from_bits(c[1].to_bits() + 1)]);
    assert_eq!(
        segment_segment_intersect(&a, &b, &inside, &[0.3, 5.0]),
        diffipc::intersections::orient2d(&a, &b, &inside) != std::cmp::Ordering::Less
    );
    assert!(segment_segment_intersect(&a, &b, &outside, &[0.3, -5.0]));
    // Edge through a triangle, beside it, in its plane, touching a vertex.
    let t = ([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]);
    assert!(edge_triangle_intersect(&[0.2, 0.2, -1.0], &[0.2, 0.2, 1.0], &t.0, &t.1, &t.2));
    assert!(!edge_triangle_intersect(&[0.8, 0.8, -1.0], &[0.8, 0.8, 1.0], &t.0, &t.1, &t.2));
    assert!(edge_triangle_intersect(&[-1.0, 0.2, 0.0], &[1.0, 0.2, 0.0], &t.0, &t.1, &t.2));
    assert!(!edge_triangle_intersect(&[-1.0, 2.0, 0.0], &[2.0, 2.0, 0.0], &t.0, &t.1, &t.2));
    assert!(edge_triangle_intersect(&[0.0, 0.0, 0.0], &[0.0, 0.0, 1.0], &t.0, &t.1, &t.2));
    assert!(!edge_triangle_intersect(&[0.0, 0.0, 1e-300], &[0.0, 0.0, 1.0], &t.0, &t.1, &t.2));
    // Degenerate triangles: every point is in their "plane", and no projection of a plane is
    // one-to-one; they are their edges. A segment (from the lattice soup's scene 42) with an
    // edge beside it along the axis a projection would drop, one crossing it, one skew to it.
    let segment = ([3.0, 2.0, 3.0], [4.0, 2.0, 3.0], [4.0, 2.0, 3.0]);
    assert!(!edge_triangle_intersect(&[4.0, 2.0, 1.0], &[4.0, 1.0, 1.0], &segment.0, &segment.1, &segment.2));
    assert!(!edge_triangle_intersect(&[4.0, 2.0, 1.0], &[4.0, 2.0, 2.0], &segment.0, &segment.1, &segment.2));
    assert!(edge_triangle_intersect(&[3.5, 1.0, 3.0], &[3.5, 3.0, 3.0], &segment.0, &segment.1, &segment.2));
    assert!(edge_triangle_intersect(&[4.0, 2.0, 1.0], &[4.0, 2.0, 5.0], &segment.0, &segment.1, &segment.2));
    assert!(!edge_triangle_intersect(&[3.5, 1.0, 3.5], &[3.5, 3.0, 3.5], &segment.0, &segment.1, &segment.2));
    // Collinear overlap, touching at an end, and the same line apart.
    let collinear = ([0.0, 0.0, 0.0], [2.0, 2.0, 2.0], [1.0, 1.0, 1.0]);
    assert!(edge_triangle_intersect(&[1.5, 1.5, 1.5], &[3.0, 3.0, 3.0], &collinear.0, &collinear.1, &collinear.2));
    assert!(edge_triangle_intersect(&[2.0, 2.0, 2.0], &[3.0, 3.0, 3.0], &collinear.0, &collinear.1, &collinear.2));
    assert!(!edge_triangle_intersect(&[2.5, 2.5, 2.5], &[3.0, 3.0, 3.0], &collinear.0, &collinear.1, &collinear.2));
    // A triangle shrunk to a point: on the segment or not.
    let point = ([1.0, 1.0, 1.0], [1.0, 1.0, 1.0], [1.0, 1.0, 1.0]);
    assert!(edge_triangle_intersect(&[0.0, 0.0, 0.0], &[2.0, 2.0, 2.0], &point.0, &point.1, &point.2));
    assert!(!edge_triangle_intersect(&[0.0, 0.0, 0.0], &[2.0, 2.0, 2.1], &point.0, &point.1, &point.2));
    // A needle triangle, non-degenerate, with an edge in its plane through it.
    let needle = ([0.0, 0.0, 0.0], [1.0, 1.0, 1.0], [1.0, 1.0, 1.0 + 1e-12]);
    assert!(edge_triangle_intersect(&[0.9, 0.9, 0.0], &[0.9, 0.9, 2.0], &needle.0, &needle.1, &needle.2));
    assert!(!edge_triangle_intersect(&[0.9, 0.9, 1.5], &[0.9, 0.9, 2.0], &needle.0, &needle.1, &needle.2));
}

/// Three copies of `sphere` at random centres in `[0, spread)^3`, each moving by a random
/// velocity in `[-speed, speed)^3` from t0 to t1: (positions at t0, at t1, faces).
fn three_moving_spheres(
    rng: &mut Rng,
    sphere: &diffipc::mesh::TriangleMesh,
    spread: f64,
    speed: f64,
) -> (Vec<f64>, Vec<f64>, Vec<[usize; 3]>) {
    let (mut v0, mut v1, mut faces) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..3 {
        let center: [f64; 3] = std::array::from_fn(|_| spread * rng.uniform());
        let velocity: [f64; 3] = std::array::from_fn(|_| speed * (2.0 * rng.uniform() - 1.0));
        let base = v0.len() / 3;
        for p in sphere.vertices.chunks(3) {
            for k in 0..3 {
                v0.push(p[k] + center[k]);
                v1.push(p[k] + center[k] + velocity[k]);
            }
        }
        faces.extend(sphere.faces.iter().map(|f| f.map(|v| v + base)));
    }
    (v0, v1, faces)
}

/// Every edge against every face it shares no vertex with, by the exact test alone.
fn brute_force_has_intersections(vertices: &[f64], faces: &[[usize; 3]]) -> bool {
    let point = |v: usize| [vertices[3 * v], vertices[3 * v + 1], vertices[3 * v + 2]];
    edges(faces).iter().any(|&[a, b]| {
        faces.iter().any(|face| {
            !face.contains(&a)
                && !face.contains(&b)
                && edge_triangle_intersect(&point(a), &point(b), &point(face[0]), &point(face[1]), &point(face[2]))
        })
    })
}

#[test]
fn has_intersections_of_every_method_equals_brute_force_on_random_soups() {
    // Random triangles on a coarse integer lattice (many exactly coplanar and touching
    // pairs, which only the exact predicates decide), on fine random coordinates, and with
    // one huge triangle among small ones (the face grid coarsens or gives way).
    let mut rng = Rng(0x0dd_ba11_cafe_f00d);
    let (mut intersecting, mut free) = (0, 0);
    for scene in 0..60 {
        let num_triangles = 2 + scene % 7 * 3;
        let lattice = scene % 3 == 0;
        let mut vertices = Vec::new();
        let mut faces = Vec::new();
        for t in 0..num_triangles {
            let center: [f64; 3] = std::array::from_fn(|_| 4.0 * rng.uniform());
            let size = if scene % 5 == 4 && t == 0 { 20.0 } else { 1.0 };
            for _ in 0..3 {
                for c in center {
                    let x = c + size * (rng.uniform() - 0.5);
                    vertices.push(if lattice { x.round() } else { x });
                }
            }
            faces.push([3 * t, 3 * t + 1, 3 * t + 2]);
        }
        let mesh = mesh_3d(&vertices, &faces);
        // The lattice scenes hold degenerate triangles (collinear or repeated corners): scenes
        // 42 and 57 have an edge near one that misses it.
        let expected = brute_force_has_intersections(&vertices, &faces);
        for method in BroadPhaseMethod::ALL {
            assert_eq!(has_intersections(&mesh, &vertices, method).unwrap(), expected, "scene {scene}, {method:?}");
        }
        if expected { intersecting += 1 } else { free += 1 }
    }
    assert!(intersecting > 5 && free > 5, "{intersecting} intersecting, {free} free");
}

#[test]
fn has_intersections_decides_touching_and_nearly_touching_pairs_at_every_scale() {
    // A triangle in the plane z = o and a triangle standing on it (touching at one corner) or
    // a few floating point steps above it (missing it), at scales below and beyond the f32
    // range, where boxes compared in f32 coincide, vanish or become infinite: only the exact
    // test may decide. Every method must agree with the brute force. (The exact predicates
    // need products of three coordinates to neither underflow nor overflow, hence 2^±300.)
    let mut checked = 0;
    for scale in [2f64.powi(-300), 2f64.powi(-60), 1.0, 2f64.powi(127), 2f64.powi(300)] {
        for offset in [0.0, scale / 3.0] {
            for lift in [false, true] {
                let base = if lift { offset + scale * f64::EPSILON } else { offset };
                let (s, o) = (scale, offset);
                let points = [
                    [o, o, o],
                    [s + o, o, o],
                    [o, s + o, o],
                    [0.25 * s + o, 0.25 * s + o, base],
                    [0.25 * s + o, 0.25 * s + o, s + o],
                    // A third triangle, apart from both.
                    [2.0 * s + o, o, o],
                    [3.0 * s + o, o, o],
                    [2.0 * s + o, s + o, o],
                    [0.5 * s + o, 0.25 * s + o, s + o],
                ];
                let vertices: Vec<f64> = points.concat();
                if vertices.iter().any(|x| !x.is_finite()) {
                    continue;
                }
                // The standing triangle (3, 4, 8) touches the first one at vertex 3, or not at
                // all when lifted.
                let faces = [[0, 1, 2], [5, 6, 7], [3, 4, 8]];
                let mesh = mesh_3d(&vertices, &faces);
                let expected = brute_force_has_intersections(&vertices, &faces);
                assert_eq!(expected, !lift, "scale {scale:e}, offset {offset:e}");
                for method in BroadPhaseMethod::ALL {
                    assert_eq!(
                        has_intersections(&mesh, &vertices, method).unwrap(),
                        expected,
                        "scale {scale:e}, offset {offset:e}, lifted {lift}, {method:?}"
                    );
                }
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 20);
}

#[test]
fn has_intersections_of_every_method_agrees_on_two_icospheres() {
    // Closed meshes: apart, overlapping, and coinciding (every face on the other's).
    let sphere = diffipc::mesh::generate::icosphere(1, 1.0);
    let n = sphere.num_vertices();
    let mut faces = sphere.faces.clone();
    faces.extend(sphere.faces.iter().map(|f| f.map(|v| v + n)));
    for (shift, expected) in [(2.5, false), (1.2, true), (0.0, true)] {
        let mut vertices = sphere.vertices.clone();
        vertices.extend(sphere.vertices.chunks(3).flat_map(|p| [p[0] + shift, p[1], p[2]]));
        let mesh = mesh_3d(&vertices, &faces);
        assert_eq!(brute_force_has_intersections(&vertices, &faces), expected, "shift {shift}");
        for method in BroadPhaseMethod::ALL {
            assert_eq!(has_intersections(&mesh, &vertices, method).unwrap(), expected, "shift {shift}, {method:?}");
        }
    }
}

#[test]
fn hash_grid_step_from_the_cells_equals_the_brute_force_candidates() {
    // The 3D hash-grid step runs the narrow phase straight from its grid's cells; the pairs
    // must be those of the brute-force broad phase on the same swept boxes. Equal up to the
    // search grid (each pair is searched up to the earliest impact found so far, which
    // depends on the order of the work).
    let mut rng = Rng(0x0bad_cafe_dead_beef);
    let sphere = diffipc::mesh::generate::icosphere(2, 0.3);
    let ccd = TightInclusionCcd::default();
    let mut shortened = 0;
    for scene in 0..8 {
        let (v0, v1, faces) = three_moving_spheres(&mut rng, &sphere, 1.5, 0.5);
        let mesh = mesh_3d(&v0, &faces);
        let min_distance = [0.0, 1e-3][scene % 2];
        let ours =
            compute_collision_free_stepsize_assuming_intersection_free(&mesh, &v0, &v1, HASH_GRID, min_distance, &ccd)
                .unwrap();
        let brute = Candidates::build(&mesh, &v0, Some(&v1), 0.5 * min_distance, BroadPhaseMethod::BruteForce)
            .unwrap()
            .compute_collision_free_stepsize(&mesh, &v0, &v1, min_distance, &ccd)
            .unwrap();
        assert!((ours - brute).abs() <= 1e-6 * brute, "scene {scene}: {ours} vs {brute}");
        if ours < 1.0 {
            shortened += 1;
        }
    }
    assert!(shortened > 2, "{shortened}");
}
