//! Per-collision barrier energies $w\,m(x)\,\kappa\,b(s(x) - d_{min}^2, \hat s)$ and collision
//! distances: handwritten vs autodiff (1e-8) and autodiff vs central differences, for every
//! collision type and barrier, with thickness, at scales 1e-4 to 1e3, on nearly parallel
//! (mollified) edges and distances just inside the activation distance.

use diffipc::barrier::BarrierKind;
use diffipc::collisions::{
    CollisionDistance, CollisionStencil, EdgeEdgeCollision, EdgeVertexCollision, FaceVertexCollision,
    PlaneVertexCollision, VertexVertexCollision,
};
use diffipc::distance::{edge_edge_distance_type, edge_edge_mollifier_threshold};
use diffipc::mesh::Plane;
use diffipc::potentials::BarrierPotential;
use diffipc::verify::{CheckOptions, check_at_best_step};
use nalgebra::{SVector, Vector3};
use proptest::prelude::*;

fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

fn scale() -> impl Strategy<Value = f64> {
    prop_oneof![Just(1e-4), Just(1.0), Just(1e3), (-4.0f64..3.0).prop_map(|e| 10f64.powf(e))]
}

fn coordinates<const N: usize>() -> impl Strategy<Value = SVector<f64, N>> {
    proptest::collection::vec(-1.0f64..1.0, N).prop_map(|v| SVector::from_column_slice(&v))
}

/// `(s - dmin²) / ŝ`: near 0, just below 1, or in between.
fn fraction() -> impl Strategy<Value = f64> {
    prop_oneof![
        (-6.0f64..-1.0).prop_map(|e| 10f64.powf(e)),
        (-6.0f64..-1.0).prop_map(|e| 1.0 - 10f64.powf(e)),
        0.05f64..0.95
    ]
}

fn barrier_kind() -> impl Strategy<Value = BarrierKind> {
    prop_oneof![
        Just(BarrierKind::ClampedLog),
        Just(BarrierKind::NormalizedClampedLog),
        Just(BarrierKind::ClampedLogSq),
        Just(BarrierKind::Cubic),
        Just(BarrierKind::TwoStage),
    ]
}

/// Picks dmin and dhat so the collision is active at `x` with `(s - dmin²) / ŝ = fraction`,
/// then checks the barrier energy and the distance.
fn check<const N: usize, C: CollisionStencil<N>>(
    collision: &C,
    x: &SVector<f64, N>,
    fraction: f64,
    thickness: f64,
    barrier: BarrierKind,
) -> Result<(), TestCaseError> {
    let s = collision.distance(x);
    prop_assume!(s > 0.0 && s.is_finite());
    let dmin = (thickness * s).sqrt();
    let activation = (s - dmin * dmin) / fraction;
    let dhat = -dmin + (dmin * dmin + activation).sqrt();
    prop_assume!(dhat > 0.0);
    let potential = BarrierPotential { dhat, stiffness: 2.5, barrier, derivatives: Default::default() };
    let energy = potential.collision_energy(collision, dmin);
    let options = CheckOptions { gradient_floor: 0.0, hessian_floor: 0.0, ..Default::default() };
    let check = check_at_best_step(&energy, x, &options);
    prop_assert!(check.gradient_handwritten_vs_autodiff <= 1e-8, "{check:?}");
    prop_assert!(check.hessian_handwritten_vs_autodiff <= 1e-8, "{check:?}");
    // Central differences of the value lose digits to cancellation when the barrier's
    // argument is tiny against ŝ or varies over lengths tiny against the coordinates (s - dmin²
    // over |∇s| ~ √s); the value differences are then only a coarse check, and the
    // Hessian (differences of the exact gradient) is compared with finite differences.
    if fraction > 1e-3 && fraction < 1.0 - 1e-3 && (s - dmin * dmin) / s.sqrt() > 1e-2 * x.amax() {
        prop_assert!(check.gradient_autodiff_vs_finite_difference <= 1e-3, "{check:?}");
    }
    // Just below ŝ the barrier's tail is flat to fourth order (clamped log squared:
    // (s - ŝ)² ln²(s/ŝ)), so its Hessian is itself of the size of the differences' rounding;
    // there the handwritten-vs-autodiff checks above carry the proof (and the gradient's
    // differences, above, are skipped for the same reason).
    if fraction < 1.0 - 1e-3 {
        prop_assert!(check.hessian_autodiff_vs_finite_difference <= 1e-4, "{check:?}");
    }
    let distance = check_at_best_step(&CollisionDistance(collision), x, &options);
    prop_assert!(distance.gradient_handwritten_vs_autodiff <= 1e-8, "{distance:?}");
    prop_assert!(distance.hessian_handwritten_vs_autodiff <= 1e-8, "{distance:?}");
    Ok(())
}

fn thickness() -> impl Strategy<Value = f64> {
    prop_oneof![Just(0.0), 0.0f64..0.9]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(64)))]

    #[test]
    fn vertex_vertex_3d(x in coordinates::<6>(), scale in scale(), f in fraction(), t in thickness(), b in barrier_kind()) {
        let c = VertexVertexCollision { vertex_ids: [0, 1], weight: 0.7 };
        check::<6, _>(&c, &(x * scale), f, t, b)?;
    }

    #[test]
    fn vertex_vertex_2d(x in coordinates::<4>(), scale in scale(), f in fraction(), t in thickness(), b in barrier_kind()) {
        let c = VertexVertexCollision { vertex_ids: [0, 1], weight: 0.7 };
        check::<4, _>(&c, &(x * scale), f, t, b)?;
    }

    #[test]
    fn edge_vertex_3d(x in coordinates::<9>(), scale in scale(), f in fraction(), t in thickness(), b in barrier_kind()) {
        let c = EdgeVertexCollision { edge_id: 0, vertex_id: 0, vertex_ids: [0, 1, 2], weight: 1.3 };
        check::<9, _>(&c, &(x * scale), f, t, b)?;
    }

    #[test]
    fn edge_vertex_2d(x in coordinates::<6>(), scale in scale(), f in fraction(), t in thickness(), b in barrier_kind()) {
        let c = EdgeVertexCollision { edge_id: 0, vertex_id: 0, vertex_ids: [0, 1, 2], weight: 1.3 };
        check::<6, _>(&c, &(x * scale), f, t, b)?;
    }

    #[test]
    fn face_vertex(x in coordinates::<12>(), scale in scale(), f in fraction(), t in thickness(), b in barrier_kind()) {
        let t0 = Vector3::new(x[3], x[4], x[5]);
        let normal = (Vector3::new(x[6], x[7], x[8]) - t0).cross(&(Vector3::new(x[9], x[10], x[11]) - t0));
        prop_assume!(normal.norm() > 1e-3);
        let c = FaceVertexCollision { face_id: 0, vertex_id: 0, vertex_ids: [0, 1, 2, 3], weight: 0.25 };
        check::<12, _>(&c, &(x * scale), f, t, b)?;
    }

    /// Edge-edge pairs, general or nearly parallel (angle 1e-6 to 1e-2: mollified, with the
    /// distance type of their closest features).
    #[test]
    fn edge_edge(
        x in coordinates::<12>(),
        parallel in any::<bool>(),
        angle in (-6.0f64..-2.0).prop_map(|e| 10f64.powf(e)),
        scale in scale(), f in fraction(), t in thickness(), b in barrier_kind(),
    ) {
        let mut x = x;
        if parallel {
            let u = Vector3::new(x[3] - x[0], x[4] - x[1], x[5] - x[2]);
            let offset = Vector3::new(x[6], x[7], x[8]);
            let perpendicular = u.cross(&Vector3::new(0.3, -0.5, 0.8)).normalize() * u.norm();
            let direction = u + angle * perpendicular;
            x.fixed_rows_mut::<3>(9).copy_from(&(offset + 0.7 * direction));
        }
        let v = |i: usize| Vector3::new(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
        prop_assume!((v(1) - v(0)).norm() > 1e-2 && (v(3) - v(2)).norm() > 1e-2);
        let x = x * scale;
        let v = |i: usize| Vector3::new(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
        let eps_x = edge_edge_mollifier_threshold(&v(0), &v(1), &v(2), &v(3));
        let dtype = edge_edge_distance_type(&v(0), &v(1), &v(2), &v(3));
        let c = EdgeEdgeCollision { edge0_id: 0, edge1_id: 1, vertex_ids: [0, 1, 2, 3], eps_x, dtype, weight: 0.5 };
        check::<12, _>(&c, &x, f, t, b)?;
    }

    #[test]
    fn plane_vertex(
        p in coordinates::<3>(), origin in coordinates::<3>(), normal in coordinates::<3>(),
        scale in scale(), f in fraction(), t in thickness(), b in barrier_kind(),
    ) {
        prop_assume!(normal.norm() > 1e-2);
        let plane = Plane::new((origin * scale).as_slice(), normal.as_slice()).unwrap();
        let c = PlaneVertexCollision { plane_id: 0, vertex_ids: [0], plane, weight: 1.0 };
        check::<3, _>(&c, &(p * scale), f, t, b)?;
    }
}
