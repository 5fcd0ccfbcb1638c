//! Barrier potential: value, gradient and Hessian equal IPC Toolkit 1.6.1's on the three
//! collision cases (with and without dmin and area weighting), finite differences of the
//! assembled gradient and Hessian, handwritten vs autodiff assembly, PSD projection, bad input.

use diffipc::Error;
use diffipc::broad_phase::BroadPhaseMethod;
use diffipc::collisions::{CollisionSetOptions, Collisions};
use diffipc::linalg::PSDProjectionMethod;
use diffipc::mesh::{CollisionMesh, edges};
use diffipc::potentials::BarrierPotential;
use diffipc::scalar::Derivatives;
use faer::sparse::SparseColMat;

use crate::collisions::{Case, bunny, cones, improved, nearly_parallel_edge_over_a_fan, sphere, star_2d, two_cubes};

/// ipctk `BarrierPotential(dhat, 1.0)`: value, |gradient|, |Hessian|_F (none projection).
/// Measured on the same arrays; the full gradient and Hessian were also compared entrywise
/// (|g - g_ipctk| / |g_ipctk| <= 2e-15, |H - H_ipctk|_F / |H_ipctk|_F <= 7e-15 on every row).
struct Expected {
    dmin: bool,
    area_weighting: bool,
    value: f64,
    gradient_norm: f64,
    hessian_norm: f64,
}

const fn e(dmin: bool, area_weighting: bool, value: f64, gradient_norm: f64, hessian_norm: f64) -> Expected {
    Expected { dmin, area_weighting, value, gradient_norm, hessian_norm }
}

const BUNNY: [Expected; 4] = [
    e(false, false, 1.01719639918514985e-08, 2.57846210344381925e-06, 1.49654043024924199e-02),
    e(false, true, 1.10990633932315390e-12, 2.88820833355436252e-10, 1.61588071452864701e-06),
    e(true, false, 1.07704183339827790e-08, 2.69791597067464369e-06, 1.58920428760119352e-02),
    e(true, true, 1.17636261343652228e-12, 3.02277836021125088e-10, 1.71091529366225578e-06),
];
const TWO_CUBES: [Expected; 4] = [
    e(false, false, 4.64388442883698835e-02, 6.96646218492860680e-01, 1.00928729906542216e+02),
    e(false, true, 2.61226782528716436e-02, 3.48726579703396433e-01, 5.76776927164325599e+01),
    e(true, false, 4.98794768088434079e-02, 7.40367767710248370e-01, 1.07929259487220122e+02),
    e(true, true, 2.74452970240145790e-02, 3.66126813942636131e-01, 6.11954061554576043e+01),
];
const SPHERE: [Expected; 4] = [
    e(false, false, 4.06455329679645295e-09, 2.25386482903629953e-06, 1.40093085854973484e-02),
    e(false, true, 8.96843284731980457e-13, 5.11302939051713786e-10, 3.18480686435659526e-06),
    e(true, false, 4.35419697118345150e-09, 2.36462623372501358e-06, 1.45533572561341099e-02),
    e(true, true, 9.60854523883699243e-13, 5.36321725971859461e-10, 3.31013167424941244e-06),
];

fn frobenius(h: &SparseColMat<usize, f64>) -> f64 {
    h.val().iter().map(|v| v * v).sum::<f64>().sqrt()
}

fn close(got: f64, expected: f64, what: &str) {
    assert!((got - expected).abs() <= 1e-10 * expected.abs(), "{what}: {got:e} vs ipctk {expected:e}");
}

fn check_case(case: &Case, table: &[Expected]) {
    check_case_with(case, table, false);
}

fn check_case_with(case: &Case, table: &[Expected], use_improved_max_approximator: bool) {
    let b = BarrierPotential::new(case.dhat).unwrap();
    for expected in table {
        let dmin = if expected.dmin { case.dmin } else { 0.0 };
        let options =
            CollisionSetOptions { use_area_weighting: expected.area_weighting, use_improved_max_approximator };
        let c = Collisions::build_with_options(
            &case.mesh,
            &case.vertices,
            case.dhat,
            dmin,
            BroadPhaseMethod::default(),
            options,
        )
        .unwrap();
        let what = format!("dmin {dmin}, area weighting {}", expected.area_weighting);
        close(b.value(&c, &case.mesh, &case.vertices).unwrap(), expected.value, &format!("value, {what}"));
        let g = b.gradient(&c, &case.mesh, &case.vertices).unwrap();
        assert_eq!(g.len(), case.mesh.ndof());
        close(g.iter().map(|v| v * v).sum::<f64>().sqrt(), expected.gradient_norm, &format!("gradient, {what}"));
        let h = b.hessian(&c, &case.mesh, &case.vertices, PSDProjectionMethod::None).unwrap();
        assert_eq!((h.nrows(), h.ncols()), (case.mesh.ndof(), case.mesh.ndof()));
        close(frobenius(&h), expected.hessian_norm, &format!("hessian, {what}"));
    }
}

#[test]
fn tutorial_bunny_equals_ipctk() {
    check_case(&bunny(), &BUNNY);
}

#[test]
fn two_cubes_equal_ipctk() {
    check_case(&two_cubes(), &TWO_CUBES);
}

#[test]
fn generated_sphere_equals_ipctk() {
    check_case(&sphere(), &SPHERE);
}

/// A small 3D scene with every collision type: a 2x2-square grid, a triangle above it
/// (vertex-vertex, edge-vertex, face-vertex) and two free, nearly parallel edges (a mollified
/// edge-edge pair), plus a plane below.
fn small_scene() -> (CollisionMesh, Vec<f64>, Collisions) {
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
    rest.extend([3.0, 0.0, 0.0, 4.0, 0.0, 0.0, 3.0, 0.0, 0.1, 4.0, 0.0, 0.1]);
    let mut all_edges = edges(&faces);
    all_edges.extend([[12, 13], [14, 15]]);
    let mesh = CollisionMesh::new(rest.clone(), 3, all_edges, faces)
        .unwrap()
        .with_planes([diffipc::mesh::Plane::new(&[0.0, 0.0, -0.1], &[0.0, 0.0, 1.0]).unwrap()])
        .unwrap();
    let mut vertices = rest;
    vertices[15 * 3 + 1] += 0.01;
    vertices[15 * 3] += 0.003;
    let c = Collisions::build_with_options(
        &mesh,
        &vertices,
        0.2,
        0.01,
        BroadPhaseMethod::BruteForce,
        CollisionSetOptions { use_area_weighting: true, ..Default::default() },
    )
    .unwrap();
    (mesh, vertices, c)
}

#[test]
fn small_scene_has_every_collision_type() {
    let (_, _, c) = small_scene();
    assert!(!c.vv().is_empty() && !c.ev().is_empty() && !c.fv().is_empty() && !c.pv().is_empty());
    assert_eq!(c.ee().len(), 1);
    // Rest edges are parallel, so the pair stays edge-edge and mollified.
    assert!(c.ee()[0].eps_x > 0.0);
}

#[test]
fn assembled_gradient_and_hessian_match_finite_differences() {
    let (mesh, x, c) = small_scene();
    let b = BarrierPotential::new(0.2).unwrap().with_stiffness(3.0);
    let value = |y: &[f64]| b.value(&c, &mesh, y).unwrap();
    let g = b.gradient(&c, &mesh, &x).unwrap();
    let h = b.hessian(&c, &mesh, &x, PSDProjectionMethod::None).unwrap();
    let dense = h.to_dense();
    let step = 1e-6;
    let g_scale = g.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let h_scale = h.val().iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for i in 0..x.len() {
        let (mut plus, mut minus) = (x.clone(), x.clone());
        plus[i] += step;
        minus[i] -= step;
        let fd = (value(&plus) - value(&minus)) / (2.0 * step);
        assert!((fd - g[i]).abs() <= 1e-6 * g_scale, "gradient {i}: {fd} vs {}", g[i]);
        let (gp, gm) = (b.gradient(&c, &mesh, &plus).unwrap(), b.gradient(&c, &mesh, &minus).unwrap());
        for j in 0..x.len() {
            let fd = (gp[j] - gm[j]) / (2.0 * step);
            assert!((fd - dense[(j, i)]).abs() <= 1e-6 * h_scale, "hessian ({j}, {i}): {fd} vs {}", dense[(j, i)]);
        }
    }
}

#[test]
fn autodiff_assembly_equals_handwritten() {
    let (mesh, x, c) = small_scene();
    let cubes = two_cubes();
    let cubes_collisions =
        Collisions::build(&cubes.mesh, &cubes.vertices, cubes.dhat, cubes.dmin, BroadPhaseMethod::default()).unwrap();
    for (mesh, x, c, dhat) in [(&mesh, &x, &c, 0.2), (&cubes.mesh, &cubes.vertices, &cubes_collisions, cubes.dhat)] {
        let hand = BarrierPotential::new(dhat).unwrap();
        let auto = hand.with_derivatives(Derivatives::Autodiff);
        let (gh, ga) = (hand.gradient(c, mesh, x).unwrap(), auto.gradient(c, mesh, x).unwrap());
        let g_scale = gh.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (a, b) in gh.iter().zip(&ga) {
            assert!((a - b).abs() <= 1e-10 * g_scale);
        }
        for psd in [PSDProjectionMethod::None, PSDProjectionMethod::Clamp, PSDProjectionMethod::Abs] {
            let hh = hand.hessian(c, mesh, x, psd).unwrap().to_dense();
            let ha = auto.hessian(c, mesh, x, psd).unwrap().to_dense();
            let scale = hh.norm_max();
            assert!((&hh - &ha).norm_max() <= 1e-9 * scale, "{psd:?}");
        }
    }
}

#[test]
fn projected_hessians_are_positive_semidefinite() {
    let (mesh, x, c) = small_scene();
    let b = BarrierPotential::new(0.2).unwrap();
    let none = b.hessian(&c, &mesh, &x, PSDProjectionMethod::None).unwrap().to_dense();
    let none_min = none
        .self_adjoint_eigen(faer::Side::Lower)
        .unwrap()
        .S()
        .column_vector()
        .iter()
        .fold(f64::INFINITY, |m, &v| m.min(v));
    assert!(none_min < 0.0, "the scene should have an indefinite barrier Hessian");
    for psd in [PSDProjectionMethod::Clamp, PSDProjectionMethod::Abs] {
        let h = b.hessian(&c, &mesh, &x, psd).unwrap().to_dense();
        let eig = h.self_adjoint_eigen(faer::Side::Lower).unwrap();
        let min = eig.S().column_vector().iter().fold(f64::INFINITY, |m, &v| m.min(v));
        let max = eig.S().column_vector().iter().fold(0.0f64, |m, &v| m.max(v));
        assert!(min >= -1e-12 * max, "{psd:?}: {min}");
    }
}

#[test]
fn every_barrier_kind_assembles() {
    use diffipc::barrier::BarrierKind::*;
    let (mesh, x, c) = small_scene();
    for kind in [ClampedLog, NormalizedClampedLog, ClampedLogSq, Cubic, TwoStage] {
        let hand = BarrierPotential::new(0.2).unwrap().with_barrier(kind);
        let auto = hand.with_derivatives(Derivatives::Autodiff);
        assert!(hand.value(&c, &mesh, &x).unwrap() > 0.0, "{kind:?}");
        let (gh, ga) = (hand.gradient(&c, &mesh, &x).unwrap(), auto.gradient(&c, &mesh, &x).unwrap());
        let scale = gh.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(gh.iter().zip(&ga).all(|(a, b)| (a - b).abs() <= 1e-10 * scale), "{kind:?}");
    }
}

#[test]
fn bad_input_is_an_error_naming_the_argument() {
    let case = two_cubes();
    let c = Collisions::build(&case.mesh, &case.vertices, case.dhat, 0.0, BroadPhaseMethod::default()).unwrap();
    let name = |e: Error| match e {
        Error::Shape { name, .. } | Error::NotFinite { name, .. } | Error::OutOfRange { name, .. } => name,
        other => panic!("unexpected {other:?}"),
    };
    assert_eq!(name(BarrierPotential::new(0.0).unwrap_err()), "dhat");
    let b = BarrierPotential::new(case.dhat).unwrap();
    let short = &case.vertices[..3];
    assert_eq!(name(b.value(&c, &case.mesh, short).unwrap_err()), "vertices");
    assert_eq!(name(b.gradient(&c, &case.mesh, short).unwrap_err()), "vertices");
    let mut nan = case.vertices.clone();
    nan[0] = f64::NAN;
    assert_eq!(name(b.hessian(&c, &case.mesh, &nan, PSDProjectionMethod::None).unwrap_err()), "vertices");
    let other = bunny();
    assert_eq!(name(b.value(&c, &other.mesh, &other.vertices).unwrap_err()), "mesh");
    assert_eq!(name(b.with_stiffness(-1.0).value(&c, &case.mesh, &case.vertices).unwrap_err()), "stiffness");
    let bad_dhat = BarrierPotential { dhat: -1.0, ..b };
    assert_eq!(name(bad_dhat.gradient(&c, &case.mesh, &case.vertices).unwrap_err()), "dhat");
}

// The improved max approximator: ipctk 1.6.1 `BarrierPotential(dhat, 1.0)` on
// `NormalCollisions` with `collision_set_type = IMPROVED_MAX_APPROX`, built single-threaded
// with `broad_phase=ipctk.HashGrid()` (see tests/collisions.rs for why); the gradient and
// Hessian were also compared entrywise (relative errors <= 2e-14).

const BUNNY_IMPROVED: [Expected; 4] = [
    e(false, false, 7.26030143303316109e-09, 1.87697756871922069e-06, 1.27891195299736967e-02),
    e(false, true, 9.21646043521823918e-13, 2.35262544799347477e-10, 1.41435725725388438e-06),
    e(true, false, 7.66592155065593066e-09, 1.96205610784257495e-06, 1.36644380197314345e-02),
    e(true, true, 9.75432913593196606e-13, 2.46081889401986245e-10, 1.50498668431952769e-06),
];
const TWO_CUBES_IMPROVED: [Expected; 4] = [
    e(false, false, 1.94582399522726032e-02, 4.12736280747036277e-01, 1.07887619351514772e+02),
    e(false, true, 2.39950850959159932e-02, 3.33570780895355246e-01, 5.74235692984212207e+01),
    e(true, false, 1.99190262457001194e-02, 4.39777804343662426e-01, 1.17976074372560802e+02),
    e(true, true, 2.51934606128078678e-02, 3.50356830526142304e-01, 6.09657739149042044e+01),
];
const SPHERE_IMPROVED: [Expected; 4] = [
    e(false, false, -4.04388246718823695e-10, 4.80753007351201581e-07, 5.05589725699445193e-03),
    e(false, true, 2.95578240827660444e-13, 1.47262138313315334e-10, 8.55424650005448698e-07),
    e(true, false, -4.40282835013894895e-10, 5.06464291925024563e-07, 5.27347420848327947e-03),
    e(true, true, 3.15617075888703887e-13, 1.54147530259170021e-10, 8.88713620635401366e-07),
];

#[test]
fn improved_tutorial_bunny_equals_ipctk() {
    check_case_with(&bunny(), &BUNNY_IMPROVED, true);
}

#[test]
fn improved_two_cubes_equal_ipctk() {
    check_case_with(&two_cubes(), &TWO_CUBES_IMPROVED, true);
}

#[test]
fn improved_generated_sphere_equals_ipctk() {
    check_case_with(&sphere(), &SPHERE_IMPROVED, true);
}

fn improved_set(mesh: &CollisionMesh, x: &[f64], dhat: f64, dmin: f64, area_weighting: bool) -> Collisions {
    let options = CollisionSetOptions { use_area_weighting: area_weighting, use_improved_max_approximator: true };
    Collisions::build_with_options(mesh, x, dhat, dmin, BroadPhaseMethod::default(), options).unwrap()
}

#[test]
fn improved_hand_made_cases_equal_ipctk() {
    let (cone_mesh, cone_x) = cones();
    let (parallel_mesh, parallel_x) = nearly_parallel_edge_over_a_fan();
    let (star_mesh, star_x) = star_2d();
    // (mesh, positions, dmin, area weighting, value, |gradient|, |Hessian|_F), dhat 0.1.
    let table = [
        (&cone_mesh, &cone_x, 0.0, false, -4.01507854403208853e-03, 2.66754666785173344e-01, 6.17722710037654892e+01),
        (
            &parallel_mesh,
            &parallel_x,
            0.0,
            false,
            2.64371518504653326e-03,
            1.30177858557410958e-01,
            1.65967426396872320e+01,
        ),
        (
            &parallel_mesh,
            &parallel_x,
            0.002,
            true,
            6.63101842043395330e-04,
            3.43137356924723552e-02,
            4.46441582128164249e+00,
        ),
        (&star_mesh, &star_x, 0.0, false, 5.67016433708101382e-04, 3.06362910538092933e-02, 1.87734690250832070e+00),
        (&star_mesh, &star_x, 0.0, true, 5.29365609484599249e-04, 2.86250856345263045e-02, 1.70871993933765021e+00),
    ];
    let b = BarrierPotential::new(0.1).unwrap();
    for (mesh, x, dmin, area_weighting, value, gradient_norm, hessian_norm) in table {
        let c = improved_set(mesh, x, 0.1, dmin, area_weighting);
        let what = format!("{}D, dmin {dmin}, area weighting {area_weighting}", mesh.dim());
        close(b.value(&c, mesh, x).unwrap(), value, &format!("value, {what}"));
        let g = b.gradient(&c, mesh, x).unwrap();
        close(g.iter().map(|v| v * v).sum::<f64>().sqrt(), gradient_norm, &format!("gradient, {what}"));
        let h = b.hessian(&c, mesh, x, PSDProjectionMethod::None).unwrap();
        close(frobenius(&h), hessian_norm, &format!("hessian, {what}"));
    }
}

#[test]
fn improved_assembled_gradient_and_hessian_match_finite_differences() {
    // Negative weights and mollified correction terms, with thickness and area weighting.
    let (mesh, x) = nearly_parallel_edge_over_a_fan();
    let c = improved_set(&mesh, &x, 0.1, 0.002, true);
    assert!(c.ee().iter().any(|x| x.weight < 0.0));
    let b = BarrierPotential::new(0.1).unwrap();
    let value = |y: &[f64]| b.value(&c, &mesh, y).unwrap();
    let g = b.gradient(&c, &mesh, &x).unwrap();
    let dense = b.hessian(&c, &mesh, &x, PSDProjectionMethod::None).unwrap().to_dense();
    let step = 1e-7;
    let g_scale = g.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let h_scale = dense.norm_max();
    for i in 0..x.len() {
        let (mut plus, mut minus) = (x.clone(), x.clone());
        plus[i] += step;
        minus[i] -= step;
        let fd = (value(&plus) - value(&minus)) / (2.0 * step);
        assert!((fd - g[i]).abs() <= 1e-6 * g_scale, "gradient {i}: {fd} vs {}", g[i]);
        let (gp, gm) = (b.gradient(&c, &mesh, &plus).unwrap(), b.gradient(&c, &mesh, &minus).unwrap());
        for j in 0..x.len() {
            let fd = (gp[j] - gm[j]) / (2.0 * step);
            assert!((fd - dense[(j, i)]).abs() <= 1e-6 * h_scale, "hessian ({j}, {i}): {fd} vs {}", dense[(j, i)]);
        }
    }
}

#[test]
fn improved_autodiff_assembly_equals_handwritten() {
    let (parallel_mesh, parallel_x) = nearly_parallel_edge_over_a_fan();
    let (star_mesh, star_x) = star_2d();
    let cubes = two_cubes();
    let sets = [
        (&parallel_mesh, &parallel_x, improved_set(&parallel_mesh, &parallel_x, 0.1, 0.002, true), 0.1),
        (&star_mesh, &star_x, improved_set(&star_mesh, &star_x, 0.1, 0.0, false), 0.1),
        (&cubes.mesh, &cubes.vertices, improved(&cubes, cubes.dmin, true), cubes.dhat),
    ];
    for (mesh, x, c, dhat) in &sets {
        let hand = BarrierPotential::new(*dhat).unwrap();
        let auto = hand.with_derivatives(Derivatives::Autodiff);
        let value = hand.value(c, mesh, x).unwrap();
        assert!((auto.value(c, mesh, x).unwrap() - value).abs() <= 1e-14 * value.abs());
        let (gh, ga) = (hand.gradient(c, mesh, x).unwrap(), auto.gradient(c, mesh, x).unwrap());
        let g_scale = gh.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(gh.iter().zip(&ga).all(|(a, b)| (a - b).abs() <= 1e-10 * g_scale));
        for psd in [PSDProjectionMethod::None, PSDProjectionMethod::Clamp] {
            let hh = hand.hessian(c, mesh, x, psd).unwrap().to_dense();
            let ha = auto.hessian(c, mesh, x, psd).unwrap().to_dense();
            assert!((&hh - &ha).norm_max() <= 1e-9 * hh.norm_max(), "{psd:?}");
        }
    }
}

/// A bare list of vertex ids, to assemble arbitrary local matrices.
struct Ids([usize; 3]);

impl diffipc::collisions::Stencil for Ids {
    fn vertex_ids(&self) -> &[usize] {
        &self.0
    }
}

/// Overlapping 2D stencils of 3 vertices (one listed twice, one repeating a vertex; vertices 5
/// and 7 in none), their dimension, the number of vertices and positions.
fn assembly_scene() -> ([Ids; 5], usize, usize, Vec<f64>) {
    let stencils = [Ids([0, 3, 1]), Ids([3, 4, 6]), Ids([0, 3, 1]), Ids([6, 6, 2]), Ids([4, 0, 8])];
    let (dim, num_vertices) = (2, 9);
    let vertices: Vec<f64> = (0..num_vertices * dim).map(|k| (k as f64 * 0.37).sin()).collect();
    (stencils, dim, num_vertices, vertices)
}

/// A non-symmetric local "Hessian" of a stencil, so misplaced entries show.
fn assembly_local(s: &Ids, x: &nalgebra::SVector<f64, 6>) -> nalgebra::SMatrix<f64, 6, 6> {
    nalgebra::SMatrix::<f64, 6, 6>::from_fn(|i, j| x[i] * x[j] + (s.0[0] + 3 * i + 5 * j) as f64 * 0.01 - 0.2)
}

#[test]
fn direct_sparse_assembly_equals_summed_triplets() {
    use diffipc::potentials::assembly::{HessianAssembly, HessianPattern};
    use faer::sparse::Triplet;
    use nalgebra::SVector;
    let (stencils, dim, num_vertices, vertices) = assembly_scene();
    let local = assembly_local;
    let ids: Vec<&[usize]> = stencils.iter().map(|s| &s.0[..]).collect();
    let mut assembly = HessianAssembly::new(HessianPattern::new(num_vertices, dim, &ids));
    assembly.add_local_hessians::<6, _>(&stencils[..2], &vertices, local, PSDProjectionMethod::None);
    assembly.add_local_hessians::<6, _>(&stencils[2..], &vertices, local, PSDProjectionMethod::None);
    let direct = assembly.into_sparse();
    let mut triplets = Vec::new();
    for s in &stencils {
        let x = SVector::<f64, 6>::from_fn(|i, _| vertices[s.0[i / dim] * dim + i % dim]);
        let h = local(s, &x);
        for j in 0..6 {
            for i in 0..6 {
                triplets.push(Triplet::new(s.0[i / dim] * dim + i % dim, s.0[j / dim] * dim + j % dim, h[(i, j)]));
            }
        }
    }
    let summed = SparseColMat::try_new_from_triplets(num_vertices * dim, num_vertices * dim, &triplets).unwrap();
    assert_eq!(direct.symbolic().col_ptr(), summed.symbolic().col_ptr());
    assert_eq!(direct.symbolic().row_idx(), summed.symbolic().row_idx());
    for (a, b) in direct.val().iter().zip(summed.val()) {
        assert!((a - b).abs() <= 1e-15 * b.abs().max(1.0), "{a} vs {b}");
    }
}

#[test]
fn assembly_at_precomputed_blocks_equals_the_searched_one() {
    use diffipc::potentials::assembly::{HessianAssembly, HessianPattern};
    use nalgebra::SVector;
    let (stencils, dim, num_vertices, vertices) = assembly_scene();
    let local = assembly_local;
    let ids: Vec<&[usize]> = stencils.iter().map(|s| &s.0[..]).collect();
    let pattern = HessianPattern::new(num_vertices, dim, &ids);
    let mut searched = HessianAssembly::new(pattern.clone());
    searched.add_local_hessians::<6, _>(&stencils, &vertices, local, PSDProjectionMethod::None);
    let blocks: Vec<_> = stencils.iter().map(|s| pattern.stencil_blocks(&s.0).expect("in the pattern")).collect();
    let mut direct = HessianAssembly::new(pattern.clone());
    let gathered = |s: &Ids| SVector::<f64, 6>::from_fn(|i, _| vertices[s.0[i / dim] * dim + i % dim]);
    direct.add_local_hessians_at::<6, 3>(&blocks, |k| local(&stencils[k], &gathered(&stencils[k]))).expect("6 = 3 x 2");
    assert_eq!(direct.into_sparse().val(), searched.into_sparse().val());
    // Vertices 5 and 7 share no stencil; 9 is out of range.
    assert!(pattern.stencil_blocks(&[5, 7]).is_none());
    assert!(pattern.stencil_blocks(&[0, 9]).is_none());
    let mut wrong = HessianAssembly::new(pattern);
    let error = wrong
        .add_local_hessians_at::<4, 3>(&blocks, |_| nalgebra::SMatrix::<f64, 4, 4>::zeros())
        .expect_err("4 != 3 x 2");
    assert!(matches!(error, diffipc::Error::Shape { .. }), "{error}");
}

#[test]
fn empty_collision_set_has_a_zero_hessian() {
    let case = two_cubes();
    let h = BarrierPotential::new(case.dhat)
        .unwrap()
        .hessian(&Collisions::default(), &case.mesh, &case.vertices, PSDProjectionMethod::Clamp)
        .unwrap();
    assert_eq!((h.nrows(), h.ncols(), h.val().len()), (case.mesh.ndof(), case.mesh.ndof(), 0));
}

/// Four vertex ids, for 12-entry (3D point-triangle sized) stencils.
struct Ids4([usize; 4]);

impl diffipc::collisions::Stencil for Ids4 {
    fn vertex_ids(&self) -> &[usize] {
        &self.0
    }
}

/// `Jᵀ S J` with `J` the differences `x_i - x_0` of a stencil of `N / dim` points and `S` an
/// indefinite symmetric matrix from `x`: annihilates translations, as a barrier's Hessian.
fn translation_invariant_matrix<const N: usize>(
    dim: usize,
    x: &nalgebra::SVector<f64, N>,
) -> nalgebra::SMatrix<f64, N, N> {
    let m = N - dim;
    let s = nalgebra::DMatrix::<f64>::from_fn(m, m, |i, j| ((i * 7 + j * 7) as f64 * 0.31 + x[(i + j) % N]).sin());
    let j = nalgebra::DMatrix::<f64>::from_fn(m, N, |r, c| {
        let (point, axis) = (r / dim + 1, r % dim);
        if c == point * dim + axis {
            1.0
        } else if c == axis {
            -1.0
        } else {
            0.0
        }
    });
    let a = j.transpose() * s * j;
    nalgebra::SMatrix::<f64, N, N>::from_fn(|r, c| a[(r, c)])
}

#[test]
fn translation_invariant_projection_equals_full_projection() {
    use diffipc::potentials::assembly::{HessianAssembly, HessianPattern};
    use nalgebra::SVector;
    fn compare<const N: usize, S: diffipc::collisions::Stencil>(dim: usize, stencils: &[S], num_vertices: usize) {
        let vertices: Vec<f64> = (0..num_vertices * dim).map(|k| (k as f64 * 0.73).cos()).collect();
        let ids: Vec<&[usize]> = stencils.iter().map(|s| s.vertex_ids()).collect();
        let local = |_: &S, x: &SVector<f64, N>| translation_invariant_matrix::<N>(dim, x);
        for psd in [PSDProjectionMethod::Clamp, PSDProjectionMethod::Abs] {
            let mut full = HessianAssembly::new(HessianPattern::new(num_vertices, dim, &ids));
            full.add_local_hessians::<N, _>(stencils, &vertices, local, psd);
            let mut reduced = HessianAssembly::new(HessianPattern::new(num_vertices, dim, &ids));
            reduced.add_translation_invariant_local_hessians::<N, _>(stencils, &vertices, local, psd);
            let (full, reduced) = (full.into_sparse().to_dense(), reduced.into_sparse().to_dense());
            let scale = full.norm_l2();
            assert!(scale > 0.0);
            assert!((&full - &reduced).norm_l2() <= 1e-13 * scale, "{psd:?} N = {N}: {}", (&full - &reduced).norm_l2());
        }
    }
    compare::<6, _>(2, &[Ids([0, 3, 1]), Ids([3, 4, 6]), Ids([4, 0, 5])], 7);
    compare::<9, _>(3, &[Ids([0, 3, 1]), Ids([3, 4, 6]), Ids([4, 0, 5])], 7);
    compare::<12, _>(3, &[Ids4([0, 3, 1, 2]), Ids4([3, 4, 6, 5]), Ids4([4, 0, 5, 6])], 7);
}
