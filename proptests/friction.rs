//! Friction: the mollifiers and the μ blend, tangent bases and closest points, and the
//! per-collision friction energy, handwritten vs autodiff vs central differences.

use diffipc::friction::*;
use diffipc::verify::{CheckOptions, check_at};
use nalgebra::SVector;
use proptest::prelude::*;

use crate::cases;

/// Velocity thresholds over decades.
fn eps_v() -> impl Strategy<Value = f64> {
    (-6.0f64..1.0).prop_map(|e| 10f64.powf(e))
}

/// `y / eps_v`: tiny, near the blend's kink at 1/2 and the threshold 1 (on either side, far
/// enough for a difference step), uniform below and above.
fn ratio() -> impl Strategy<Value = f64> {
    prop_oneof![
        (-8.0f64..-1.0).prop_map(|e| 10f64.powf(e)),
        (-4.0f64..-2.0, any::<bool>()).prop_map(|(e, up)| if up { 0.5 + 10f64.powf(e) } else { 0.5 - 10f64.powf(e) }),
        (-4.0f64..-2.0, any::<bool>()).prop_map(|(e, up)| if up { 1.0 + 10f64.powf(e) } else { 1.0 - 10f64.powf(e) }),
        0.0f64..1.0,
        1.0f64..10.0,
    ]
}

/// The gap from `y` to the nearest kink of the mollifiers and the blend (eps_v / 2, eps_v).
fn gap_to_kink(y: f64, eps_v: f64) -> f64 {
    (y - 0.5 * eps_v).abs().min((y - eps_v).abs())
}

/// Handwritten vs autodiff (tight floors), autodiff vs central differences with step `step`;
/// `units` is the value's scale (eps_v for the mollifiers, 1 for μ), so gradients are
/// O(units / eps_v) and Hessians O(units / eps_v²).
fn check_mollifier<E: diffipc::scalar::Handwritten<1>>(
    energy: &E,
    y: f64,
    eps_v: f64,
    units: f64,
    step: f64,
) -> Result<(), TestCaseError> {
    let x = SVector::from_element(y);
    let (gradient_units, hessian_units) = (units / eps_v, units / (eps_v * eps_v));
    let tight = CheckOptions {
        gradient_floor: 1e-10 * gradient_units,
        hessian_floor: 1e-10 * hessian_units,
        ..Default::default()
    };
    let check = check_at(energy, &x, &tight);
    prop_assert!(
        check.gradient_handwritten_vs_autodiff <= 1e-8 && check.hessian_handwritten_vs_autodiff <= 1e-8,
        "{check:?}"
    );
    // The looser floors absorb the roundoff of differencing where a derivative is nearly 0.
    let loose = CheckOptions {
        gradient_floor: 1e-4 * gradient_units,
        hessian_floor: 1e-3 * hessian_units,
        relative_step: step / y.max(1.0),
    };
    let check = check_at(energy, &x, &loose);
    prop_assert!(
        check.gradient_autodiff_vs_finite_difference <= 1e-5 && check.hessian_autodiff_vs_finite_difference <= 1e-5,
        "{check:?}"
    );
    Ok(())
}

/// A step for the cubic and quintic pieces (valid a little below 0 too): a thousandth of the
/// way to the nearest kink, and at most 1e-5 eps_v so truncation stays small.
fn polynomial_step(y: f64, eps_v: f64) -> f64 {
    (1e-3 * gap_to_kink(y, eps_v)).min(1e-5 * eps_v)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(64)))]

    #[test]
    fn mollifier_derivatives_are_f1_and_f2(eps_v in eps_v(), ratio in ratio()) {
        let y = ratio * eps_v;
        check_mollifier(&SmoothFrictionMollifier { eps_v }, y, eps_v, eps_v, polynomial_step(y, eps_v))?;
    }

    #[test]
    fn mu_blend_and_mu_mollifier_derivatives(
        eps_v in eps_v(),
        ratio in ratio(),
        mu_s in 0.0f64..1.0,
        mu_k in 0.0f64..1.0,
        equal in any::<bool>(),
    ) {
        // Equal coefficients take a shortcut (no blend): tested as often as distinct ones.
        let mu_k = if equal { mu_s } else { mu_k };
        let y = ratio * eps_v;
        // μ is piecewise quadratic: central differences are exact up to roundoff, so step wide.
        check_mollifier(&SmoothMu { mu_s, mu_k, eps_v }, y, eps_v, 1.0, 0.1 * gap_to_kink(y, eps_v))?;
        check_mollifier(&SmoothMuMollifier { mu_s, mu_k, eps_v }, y, eps_v, eps_v, polynomial_step(y, eps_v))?;
        // The quotients are the products they name.
        let f1 = smooth_mu_f1(y, mu_s, mu_k, eps_v);
        let f2 = smooth_mu_f2(y, mu_s, mu_k, eps_v);
        prop_assert!((smooth_mu_f1_over_x(y, mu_s, mu_k, eps_v) - f1 / y).abs() <= 1e-9 * (f1 / y).abs().max(1e-300));
        let quotient = (f2 * y - f1) / (y * y * y);
        let got = smooth_mu_f2_x_minus_mu_f1_over_x3(y, mu_s, mu_k, eps_v);
        prop_assert!((got - quotient).abs() <= 1e-6 * quotient.abs() + 1e-12 / (eps_v * eps_v * y), "{got:e} vs {quotient:e}");
    }
}

mod kernels {
    //! Tangent bases and closest points: handwritten Jacobians vs autodiff (num-dual's
    //! `jacobian`) on uniform, nearly degenerate and exactly degenerate stencils at coordinate
    //! scales 1e-4 to 1e3, autodiff vs central differences on uniform ones; never NaN.

    use diffipc::friction::*;
    use nalgebra::{SMatrix, SVector, Vector2, Vector3};
    use num_dual::DualSVec64;
    use proptest::prelude::*;

    use crate::cases;

    type Dual12 = DualSVec64<12>;
    type Dual6 = DualSVec64<6>;

    /// How a stencil of 4 points `(x0, x1, x2, x3)` is made hard.
    #[derive(Clone, Copy, Debug)]
    enum Hard {
        Uniform,
        /// x3 - x2 nearly parallel to x1 - x0.
        NearlyParallel,
        /// x0 nearly on the line of (x1, x2).
        NearlyCollinear,
        /// x3 nearly on the line of (x1, x2): a sliver triangle.
        Sliver,
        /// x1 = x0, x2 = x1, x3 on (x1, x2): every fallback.
        Coincident,
        ExactlyParallel,
        ExactlyCollinear,
    }

    /// A hard stencil and the handwritten-vs-autodiff tolerance it allows: 1e-8, or 1e-6 when the
    /// stencil is within 1e-5 (relative) of degenerate, where both sides lose digits to the
    /// conditioning (derivatives grow like 1 / sine of the angle, or worse).
    fn stencil() -> impl Strategy<Value = (Hard, [f64; 12], f64)> {
        let hard = prop::sample::select(vec![
            Hard::Uniform,
            Hard::NearlyParallel,
            Hard::NearlyCollinear,
            Hard::Sliver,
            Hard::Coincident,
            Hard::ExactlyParallel,
            Hard::ExactlyCollinear,
        ]);
        let scale = prop::sample::select(vec![1e-4, 1e-2, 1.0, 1e3]);
        (hard, scale, prop::array::uniform12(-1.0f64..1.0), -0.5f64..1.5, -9.0f64..-4.0, 0usize..3).prop_map(
            |(hard, scale, mut x, t, exponent, which)| {
                let tiny = 10f64.powf(exponent);
                let point = |x: &[f64; 12], i: usize| Vector3::new(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
                let set =
                    |x: &mut [f64; 12], i: usize, v: Vector3<f64>| x[3 * i..3 * i + 3].copy_from_slice(v.as_slice());
                let bump = Vector3::new(0.3, -0.7, 0.2).normalize() * tiny;
                match hard {
                    Hard::Uniform => {}
                    Hard::NearlyParallel | Hard::ExactlyParallel => {
                        let eps = if matches!(hard, Hard::NearlyParallel) { bump } else { Vector3::zeros() };
                        let v = point(&x, 2) + (point(&x, 1) - point(&x, 0)) * t + eps;
                        set(&mut x, 3, v);
                    }
                    Hard::NearlyCollinear | Hard::ExactlyCollinear => {
                        let eps = if matches!(hard, Hard::NearlyCollinear) { bump } else { Vector3::zeros() };
                        let v = point(&x, 1) + (point(&x, 2) - point(&x, 1)) * t + eps;
                        set(&mut x, 0, v);
                    }
                    Hard::Sliver => {
                        let v = point(&x, 1) + (point(&x, 2) - point(&x, 1)) * t + bump;
                        set(&mut x, 3, v);
                    }
                    Hard::Coincident => {
                        let v = point(&x, which);
                        set(&mut x, which + 1, v);
                    }
                }
                let nearly = matches!(hard, Hard::NearlyParallel | Hard::NearlyCollinear | Hard::Sliver);
                let tolerance = if nearly && tiny < 1e-5 { 1e-6 } else { 1e-8 };
                (hard, x.map(|v| v * scale), tolerance)
            },
        )
    }

    fn split<D: diffipc::scalar::Scalar>(x: &SVector<D, 12>) -> [Vector3<D>; 4] {
        std::array::from_fn(|i| x.fixed_rows::<3>(3 * i).into_owned())
    }

    fn split_2d<D: diffipc::scalar::Scalar>(x: &SVector<D, 6>) -> [Vector2<D>; 3] {
        std::array::from_fn(|i| x.fixed_rows::<2>(2 * i).into_owned())
    }

    fn flatten<D: diffipc::scalar::Scalar, const R: usize, const C: usize, const M: usize>(
        m: &SMatrix<D, R, C>,
    ) -> SVector<D, M> {
        SVector::from_column_slice(m.as_slice())
    }

    /// Central differences of `f` at `x` with step `h`, one column per input.
    fn finite_difference<const M: usize, const N: usize>(
        f: impl Fn(&SVector<f64, N>) -> SVector<f64, M>,
        x: &SVector<f64, N>,
        h: f64,
    ) -> SMatrix<f64, M, N> {
        let mut jacobian = SMatrix::<f64, M, N>::zeros();
        for j in 0..N {
            let (mut up, mut down) = (*x, *x);
            up[j] += h;
            down[j] -= h;
            jacobian.set_column(j, &((f(&up) - f(&down)) / (2.0 * h)));
        }
        jacobian
    }

    /// Handwritten == autodiff to `tolerance` (floor 1e-10 / scale: derivatives of unit vectors and
    /// coordinates scale like 1 / length), and, for uniform stencils, autodiff == central
    /// differences to 1e-5; value and Jacobian finite.
    fn check<const M: usize, const N: usize>(
        hard: Hard,
        x: &SVector<f64, N>,
        value: impl Fn(&SVector<f64, N>) -> SVector<f64, M>,
        dual: impl FnOnce(SVector<DualSVec64<N>, N>) -> SVector<DualSVec64<N>, M>,
        handwritten: SMatrix<f64, M, N>,
        tolerance: f64,
        what: &str,
    ) -> Result<(), TestCaseError> {
        let scale = x.amax();
        let (v, autodiff) = num_dual::jacobian(dual, x);
        prop_assert!(v.iter().chain(handwritten.iter()).all(|v| v.is_finite()), "{what}: not finite at {x:?}");
        prop_assert!((v - value(x)).amax() <= 1e-14 * v.amax().max(1.0), "{what}: f64 and dual values differ");
        let floor = 1e-10 / scale;
        let error = (handwritten - autodiff).amax() / autodiff.amax().max(floor);
        prop_assert!(
            error <= tolerance,
            "{what}: handwritten vs autodiff {error:e} ({hard:?}) at {x:?}\n{handwritten}\n{autodiff}"
        );
        if matches!(hard, Hard::Uniform) {
            let fd = finite_difference(&value, x, 1e-6 * scale);
            let error = (fd - autodiff).amax() / fd.amax().max(1e-5 / scale);
            prop_assert!(error <= 1e-5, "{what}: autodiff vs finite differences {error:e} at {x:?}");
        }
        Ok(())
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(cases(64)))]

        #[test]
        fn tangent_basis_jacobians((hard, x, tolerance) in stencil()) {
            let x = SVector::<f64, 12>::from(x);
            let [a, b, c, d] = split(&x);
            let x6 = x.fixed_rows::<6>(0).into_owned();
            let x9 = x.fixed_rows::<9>(0).into_owned();
            check(hard, &x6, |x| { let [p0, p1, ..] = split_pp(x); flatten(&point_point_tangent_basis(&p0, &p1)) },
                |x: SVector<Dual6, 6>| { let [p0, p1, ..] = split_pp(&x); flatten(&point_point_tangent_basis(&p0, &p1)) },
                point_point_tangent_basis_jacobian(&a, &b), tolerance, "point-point basis")?;
            check(hard, &x9, |x| { let [p, e0, e1] = split_pe(x); flatten(&point_edge_tangent_basis(&p, &e0, &e1)) },
                |x: SVector<DualSVec64<9>, 9>| { let [p, e0, e1] = split_pe(&x); flatten(&point_edge_tangent_basis(&p, &e0, &e1)) },
                point_edge_tangent_basis_jacobian(&a, &b, &c), tolerance, "point-edge basis")?;
            check(hard, &x, |x| { let [a, b, c, d] = split(x); flatten(&edge_edge_tangent_basis(&a, &b, &c, &d)) },
                |x: SVector<Dual12, 12>| { let [a, b, c, d] = split(&x); flatten(&edge_edge_tangent_basis(&a, &b, &c, &d)) },
                edge_edge_tangent_basis_jacobian(&a, &b, &c, &d), tolerance, "edge-edge basis")?;
            check(hard, &x, |x| { let [a, b, c, d] = split(x); flatten(&point_triangle_tangent_basis(&a, &b, &c, &d)) },
                |x: SVector<Dual12, 12>| { let [a, b, c, d] = split(&x); flatten(&point_triangle_tangent_basis(&a, &b, &c, &d)) },
                point_triangle_tangent_basis_jacobian(&a, &b, &c, &d), tolerance, "point-triangle basis")?;
            let [q0, q1, q2] = split_2d(&x6);
            let x4 = x.fixed_rows::<4>(0).into_owned();
            check(hard, &x4, |x| flatten(&point_point_tangent_basis_2d(&x.fixed_rows::<2>(0).into_owned(), &x.fixed_rows::<2>(2).into_owned())),
                |x: SVector<DualSVec64<4>, 4>| flatten(&point_point_tangent_basis_2d(&x.fixed_rows::<2>(0).into_owned(), &x.fixed_rows::<2>(2).into_owned())),
                point_point_tangent_basis_2d_jacobian(&q0, &q1), tolerance, "2D point-point basis")?;
            check(hard, &x6, |x| { let [p, e0, e1] = split_2d(x); flatten(&point_edge_tangent_basis_2d(&p, &e0, &e1)) },
                |x: SVector<Dual6, 6>| { let [p, e0, e1] = split_2d(&x); flatten(&point_edge_tangent_basis_2d(&p, &e0, &e1)) },
                point_edge_tangent_basis_2d_jacobian(&q0, &q1, &q2), tolerance, "2D point-edge basis")?;
        }

        #[test]
        fn closest_point_jacobians((hard, x, tolerance) in stencil()) {
            let x = SVector::<f64, 12>::from(x);
            let [a, b, c, d] = split(&x);
            let x9 = x.fixed_rows::<9>(0).into_owned();
            let x6 = x.fixed_rows::<6>(0).into_owned();
            let [q0, q1, q2] = split_2d(&x6);
            check(hard, &x9, |x| { let [p, e0, e1] = split_pe(x); SVector::<f64, 1>::new(point_edge_closest_point(&p, &e0, &e1)) },
                |x: SVector<DualSVec64<9>, 9>| { let [p, e0, e1] = split_pe(&x); SVector::from_element(point_edge_closest_point(&p, &e0, &e1)) },
                point_edge_closest_point_jacobian::<3, 9>(&a, &b, &c).transpose(), tolerance, "point-edge closest point")?;
            check(hard, &x6, |x| { let [p, e0, e1] = split_2d(x); SVector::<f64, 1>::new(point_edge_closest_point(&p, &e0, &e1)) },
                |x: SVector<Dual6, 6>| { let [p, e0, e1] = split_2d(&x); SVector::from_element(point_edge_closest_point(&p, &e0, &e1)) },
                point_edge_closest_point_jacobian::<2, 6>(&q0, &q1, &q2).transpose(), tolerance, "2D point-edge closest point")?;
            check(hard, &x, |x| { let [a, b, c, d] = split(x); edge_edge_closest_point(&a, &b, &c, &d) },
                |x: SVector<Dual12, 12>| { let [a, b, c, d] = split(&x); edge_edge_closest_point(&a, &b, &c, &d) },
                edge_edge_closest_point_jacobian(&a, &b, &c, &d), tolerance, "edge-edge closest point")?;
            check(hard, &x, |x| { let [a, b, c, d] = split(x); point_triangle_closest_point(&a, &b, &c, &d) },
                |x: SVector<Dual12, 12>| { let [a, b, c, d] = split(&x); point_triangle_closest_point(&a, &b, &c, &d) },
                point_triangle_closest_point_jacobian(&a, &b, &c, &d), tolerance, "point-triangle closest point")?;
        }
    }

    fn split_pp<D: diffipc::scalar::Scalar>(x: &SVector<D, 6>) -> [Vector3<D>; 2] {
        std::array::from_fn(|i| x.fixed_rows::<3>(3 * i).into_owned())
    }

    fn split_pe<D: diffipc::scalar::Scalar>(x: &SVector<D, 9>) -> [Vector3<D>; 3] {
        std::array::from_fn(|i| x.fixed_rows::<3>(3 * i).into_owned())
    }
}

mod energy {
    //! The per-collision friction energy: handwritten vs autodiff vs central differences, at
    //! rest (v = 0 exactly), in the static regime, near the threshold and sliding; 3D
    //! face-vertex and 2D edge-vertex stencils.

    use diffipc::friction::*;
    use diffipc::scalar::Handwritten;
    use diffipc::verify::{CheckOptions, check_at};
    use nalgebra::{SMatrix, SVector, Vector2, Vector3};
    use proptest::prelude::*;

    use crate::cases;

    fn collision(x: &[f64; 12], dim: usize, mu_s: f64, mu_k: f64) -> FrictionCollision {
        let p = |i: usize| Vector3::new(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
        let (kind, num_vertices, tangent_basis, closest_point, weights) = if dim == 3 {
            let c = point_triangle_closest_point(&p(0), &p(1), &p(2), &p(3));
            let basis = point_triangle_tangent_basis(&p(0), &p(1), &p(2), &p(3));
            (FrictionCollisionKind::FaceVertex, 4, basis, [c[0], c[1]], [1.0, c[0] + c[1] - 1.0, -c[0], -c[1]])
        } else {
            let q = |i: usize| Vector2::new(x[2 * i], x[2 * i + 1]);
            let alpha = point_edge_closest_point(&q(0), &q(1), &q(2));
            let t = point_edge_tangent_basis_2d(&q(0), &q(1), &q(2));
            let mut basis = SMatrix::<f64, 3, 2>::zeros();
            basis[(0, 0)] = t[0];
            basis[(1, 0)] = t[1];
            (FrictionCollisionKind::EdgeVertex, 3, basis, [alpha, 0.0], [1.0, alpha - 1.0, -alpha, 0.0])
        };
        FrictionCollision {
            kind,
            vertex_ids: [0, 1, 2, 3],
            num_vertices,
            dim,
            closest_point,
            tangent_basis,
            relative_velocity_weights: weights,
            normal_force: 2.5,
            weight: 0.75,
            mu_s,
            mu_k,
        }
    }

    /// Velocities scaled so that the tangential speed is `ratio * eps_v` (0 gives v = 0).
    fn scaled<const N: usize>(c: &FrictionCollision, direction: &[f64; 12], ratio: f64, eps_v: f64) -> SVector<f64, N> {
        let v = SVector::<f64, N>::from_fn(|i, _| direction[i]);
        let [u0, u1] = c.tangential_velocity(&v);
        let speed = (u0 * u0 + u1 * u1).sqrt();
        if ratio == 0.0 || speed == 0.0 { SVector::zeros() } else { v * (ratio * eps_v / speed) }
    }

    fn check<const N: usize>(
        c: &FrictionCollision,
        v: &SVector<f64, N>,
        eps_v: f64,
        fd: bool,
    ) -> Result<(), TestCaseError> {
        let energy = FrictionCollisionEnergy { collision: c, eps_v };
        // The Hessian's scale is w λ |M|² / eps_v with |M|² = Σ c_i² (T has unit columns); the
        // floors are relative to it (autodiff itself cancels where the exact Hessian is 0).
        let map_squared: f64 = c.relative_velocity_weights.iter().map(|w| w * w).sum();
        let units = c.weight * c.normal_force * map_squared;
        // Sliding in 2D the exact Hessian is 0 and autodiff cancels to ~1e-16 of the scale, so
        // the Hessian floor is 1e-6 of it (1e-14 absolute at the 1e-8 tolerance).
        let tight =
            CheckOptions { gradient_floor: 1e-10 * units, hessian_floor: 1e-6 * units / eps_v, ..Default::default() };
        let check = check_at(&energy, v, &tight);
        prop_assert!(energy.gradient(v).iter().chain(energy.hessian(v).iter()).all(|x| x.is_finite()));
        prop_assert!(
            check.gradient_handwritten_vs_autodiff <= 1e-8 && check.hessian_handwritten_vs_autodiff <= 1e-8,
            "{}D {check:?}\n{}\n{}",
            c.dim,
            energy.hessian(v),
            diffipc::scalar::autodiff_hessian(&energy, v).2
        );
        if fd {
            // An absolute step of 1e-7 eps_v keeps the kinks of μf₀ out of reach.
            let relative_step = 1e-7 * eps_v / v.amax().max(1.0);
            let loose =
                CheckOptions { gradient_floor: 1e-4 * units, hessian_floor: 1e-3 * units / eps_v, relative_step };
            let check = check_at(&energy, v, &loose);
            prop_assert!(
                check.gradient_autodiff_vs_finite_difference <= 1e-5
                    && check.hessian_autodiff_vs_finite_difference <= 1e-5,
                "{check:?}"
            );
        }
        Ok(())
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(cases(64)))]

        #[test]
        fn friction_energy_derivatives(
            x in prop::array::uniform12(-1.0f64..1.0),
            direction in prop::array::uniform12(-1.0f64..1.0),
            ratio in prop_oneof![Just(0.0), 1e-6f64..0.4, 0.6f64..0.99, 1.01f64..5.0],
            eps_v in (-5.0f64..0.0).prop_map(|e| 10f64.powf(e)),
            mu_s in 0.0f64..1.0,
            mu_k in 0.0f64..1.0,
            equal in any::<bool>(),
        ) {
            let mu_k = if equal { mu_s } else { mu_k };
            // Differences need the kinks (y = eps_v / 2, eps_v) out of reach of the step.
            let fd = ratio != 0.0;
            let c3 = collision(&x, 3, mu_s, mu_k);
            let c2 = collision(&x, 2, mu_s, mu_k);
            // Degenerate stencils are the kernels' business (tested above); here the map
            // v -> u must be well conditioned, or v is huge for a given speed.
            let p = |i: usize| Vector3::new(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
            let area = (p(2) - p(1)).cross(&(p(3) - p(1))).norm();
            let length = (Vector2::new(x[4], x[5]) - Vector2::new(x[2], x[3])).norm();
            prop_assume!(area > 0.05 && length > 0.1);
            for (c, n) in [(&c3, 12), (&c2, 6)] {
                let v = SVector::<f64, 12>::from_fn(|i, _| if i < n { direction[i] } else { 0.0 });
                let [u0, u1] = c.tangential_velocity(&v.fixed_rows::<12>(0).into_owned());
                prop_assume!((u0 * u0 + u1 * u1).sqrt() > 0.1 * v.norm());
            }
            check::<12>(&c3, &scaled(&c3, &direction, ratio, eps_v), eps_v, fd)?;
            check::<6>(&c2, &scaled(&c2, &direction, ratio, eps_v), eps_v, fd)?;
        }
    }
}
