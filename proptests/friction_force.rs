//! The per-collision friction force: handwritten Jacobians with respect to the lagged
//! positions and the velocities vs autodiff of the generic force, and autodiff vs central
//! differences, for every 3D contact type and the 2D ones, static and sliding.

use diffipc::collisions::{
    CollisionStencil, EdgeEdgeCollision, EdgeVertexCollision, FaceVertexCollision, PlaneVertexCollision,
    VertexVertexCollision,
};
use diffipc::distance::EdgeEdgeDistanceType;
use diffipc::friction::*;
use diffipc::mesh::Plane;
use diffipc::potentials::BarrierPotential;
use nalgebra::{SMatrix, SVector, Vector3};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

use crate::cases;

fn friction(kind: FrictionCollisionKind, num_vertices: usize, dim: usize, mu_s: f64, mu_k: f64) -> FrictionCollision {
    let mut tangent_basis = SMatrix::<f64, 3, 2>::zeros();
    if kind == FrictionCollisionKind::PlaneVertex {
        // The fixed basis of the plane with normal z (3D) or y (2D).
        tangent_basis[(0, 0)] = 1.0;
        if dim == 3 {
            tangent_basis[(1, 1)] = 1.0;
        }
    }
    FrictionCollision {
        kind,
        vertex_ids: [0, 1, 2, 3],
        num_vertices,
        dim,
        closest_point: [0.0; 2],
        tangent_basis,
        relative_velocity_weights: [0.0; 4],
        normal_force: 0.0,
        weight: 0.75,
        mu_s,
        mu_k,
    }
}

/// The largest entry of `a - b` over the largest of `b` (at least `floor`).
fn error<const N: usize>(a: &SMatrix<f64, N, N>, b: &SMatrix<f64, N, N>, floor: f64) -> f64 {
    (a - b).amax() / b.amax().max(floor)
}

/// Handwritten == autodiff (1e-8) for both Jacobians; autodiff == central differences (1e-5)
/// at a step far below the distance to the mollifier's kinks.
fn check<C: CollisionStencil<N>, const N: usize>(
    force: &FrictionCollisionForce<'_, C>,
    x: &SVector<f64, N>,
    v: &SVector<f64, N>,
    what: &str,
) -> Result<(), TestCaseError> {
    for wrt in [DiffWrt::LaggedDisplacements, DiffWrt::Velocities] {
        let hand = force.jacobian(x, v, wrt);
        let auto = force.autodiff_jacobian(x, v, wrt);
        prop_assert!(hand.iter().all(|a| a.is_finite()), "{what} {wrt:?}: not finite");
        // Sliding in 2D the exact velocity Jacobian is 0 and autodiff cancels to ~1e-16 of its
        // scale, that of the same Jacobian in the static regime (w N / eps_v times the squared
        // size of the velocity-to-tangent map, large for a point far from a short edge): the
        // floor is 1e-6 of the Jacobian at a thousandth of the velocity.
        let floor =
            if wrt == DiffWrt::Velocities { 1e-6 * force.autodiff_jacobian(x, &(v * 1e-3), wrt).amax() } else { 1e-12 };
        let e = error(&hand, &auto, floor);
        prop_assert!(e <= 1e-8, "{what} {wrt:?}: handwritten vs autodiff {e:e}\n{hand}\n{auto}");
        let (along, h) = if wrt == DiffWrt::Velocities { (v, 1e-6 * force.eps_v) } else { (x, 1e-7) };
        let mut fd = SMatrix::<f64, N, N>::zeros();
        for j in 0..N {
            let (mut up, mut down) = (*along, *along);
            up[j] += h;
            down[j] -= h;
            let column = if wrt == DiffWrt::Velocities {
                force.force(x, &up) - force.force(x, &down)
            } else {
                force.force(&up, v) - force.force(&down, v)
            };
            fd.set_column(j, &(column / (2.0 * h)));
        }
        let e = error(&fd, &auto, 1e3 * floor);
        prop_assert!(e <= 1e-5, "{what} {wrt:?}: autodiff vs differences {e:e}\n{fd}\n{auto}");
    }
    Ok(())
}

/// Velocities along `direction` scaled so that the tangential speed is `ratio * eps_v`, and
/// dhat so that the contact is active (s < dhat²) well inside the barrier.
fn setup<C: CollisionStencil<N>, const N: usize>(
    c: &FrictionCollision,
    normal: &C,
    x: &SVector<f64, N>,
    direction: &[f64; 12],
    ratio: f64,
    eps_v: f64,
) -> Option<(BarrierPotential, SVector<f64, N>)> {
    let unit = BarrierPotential::new(1.0).ok()?;
    let s: f64 =
        FrictionCollisionForce { friction: c, normal, barrier: unit, dmin: 0.0, eps_v, no_mu: true }.distance(x);
    if !(s > 1e-4) {
        return None;
    }
    let barrier = BarrierPotential::new(2.0 * s.sqrt()).ok()?.with_stiffness(3.0);
    let probe = FrictionCollisionForce { friction: c, normal, barrier, dmin: 0.0, eps_v, no_mu: true };
    let v = SVector::<f64, N>::from_fn(|i, _| direction[i]);
    // Far above eps_v, where the speed follows from the force (see tangential_speed).
    let big = v * (1e4 * eps_v / v.norm());
    let speed = tangential_speed(&probe, x, &big);
    if !(speed > 1e-3 * big.norm()) {
        return None;
    }
    Some((barrier, big * (ratio * eps_v / speed)))
}

/// ‖τ‖ = y from F·v = -w N g y², with g = 1 / y above eps_v (μ = 1 in the probe).
fn tangential_speed<C: CollisionStencil<N>, const N: usize>(
    probe: &FrictionCollisionForce<'_, C>,
    x: &SVector<f64, N>,
    v: &SVector<f64, N>,
) -> f64 {
    let s: f64 = probe.distance(x);
    let (n, _) = probe.normal_force(s);
    -probe.force(x, v).dot(v) / (probe.friction.weight * n)
}

fn points(x: &[f64; 12]) -> SVector<f64, 12> {
    SVector::from_column_slice(x)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(48)))]

    #[test]
    fn friction_force_jacobians(
        x in prop::array::uniform12(-1.0f64..1.0),
        direction in prop::array::uniform12(-1.0f64..1.0),
        ratio in prop_oneof![1e-3f64..0.45, 0.55f64..0.95, 1.05f64..5.0],
        mu_s in 0.1f64..1.0,
        mu_k in 0.1f64..1.0,
        no_mu in any::<bool>(),
    ) {
        let eps_v = 1e-2;
        let x12 = points(&x);
        let p = |i: usize| Vector3::new(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
        // Well-conditioned stencils only (the bases' own proptests cover degenerate ones).
        prop_assume!((p(2) - p(1)).cross(&(p(3) - p(1))).norm() > 0.1);
        prop_assume!((p(1) - p(0)).cross(&(p(3) - p(2))).norm() > 0.1);
        prop_assume!((p(2) - p(1)).norm() > 0.2 && (p(1) - p(0)).norm() > 0.2);
        macro_rules! run {
            ($kind:expr, $nv:expr, $dim:expr, $normal:expr, $n:literal) => {{
                let c = friction($kind, $nv, $dim, mu_s, mu_k);
                let normal = $normal;
                let xs = x12.fixed_rows::<$n>(0).into_owned();
                if let Some((barrier, v)) = setup::<_, $n>(&c, &normal, &xs, &direction, ratio, eps_v) {
                    let force = FrictionCollisionForce { friction: &c, normal: &normal, barrier, dmin: 0.0, eps_v, no_mu };
                    check::<_, $n>(&force, &xs, &v, stringify!($kind $dim))?;
                }
            }};
        }
        use FrictionCollisionKind as K;
        run!(K::FaceVertex, 4, 3, FaceVertexCollision { face_id: 0, vertex_id: 0, vertex_ids: [0, 1, 2, 3], weight: 1.0 }, 12);
        let ee = EdgeEdgeCollision { edge0_id: 0, edge1_id: 1, vertex_ids: [0, 1, 2, 3], eps_x: 0.0, dtype: EdgeEdgeDistanceType::EA_EB, weight: 1.0 };
        run!(K::EdgeEdge, 4, 3, ee, 12);
        run!(K::EdgeVertex, 3, 3, EdgeVertexCollision { edge_id: 0, vertex_id: 0, vertex_ids: [0, 1, 2], weight: 1.0 }, 9);
        run!(K::VertexVertex, 2, 3, VertexVertexCollision { vertex_ids: [0, 1], weight: 1.0 }, 6);
        let plane3 = Plane::new(&[0.0, 0.0, -1.5], &[0.0, 0.0, 1.0]).unwrap();
        run!(K::PlaneVertex, 1, 3, PlaneVertexCollision { plane_id: 0, vertex_ids: [0], plane: plane3, weight: 1.0 }, 3);
        run!(K::EdgeVertex, 3, 2, EdgeVertexCollision { edge_id: 0, vertex_id: 0, vertex_ids: [0, 1, 2], weight: 1.0 }, 6);
        run!(K::VertexVertex, 2, 2, VertexVertexCollision { vertex_ids: [0, 1], weight: 1.0 }, 4);
        let plane2 = Plane::new(&[0.0, -1.5], &[0.0, 1.0]).unwrap();
        run!(K::PlaneVertex, 1, 2, PlaneVertexCollision { plane_id: 0, vertex_ids: [0], plane: plane2, weight: 1.0 }, 2);
    }
}
