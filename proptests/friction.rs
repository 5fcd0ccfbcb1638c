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
    let tight = CheckOptions { gradient_floor: 1e-10 * gradient_units, hessian_floor: 1e-10 * hessian_units, ..Default::default() };
    let check = check_at(energy, &x, &tight);
    prop_assert!(check.gradient_handwritten_vs_autodiff <= 1e-8 && check.hessian_handwritten_vs_autodiff <= 1e-8, "{check:?}");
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
    fn mu_blend_and_mu_mollifier_derivatives(eps_v in eps_v(), ratio in ratio(), mu_s in 0.0f64..1.0, mu_k in 0.0f64..1.0) {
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
