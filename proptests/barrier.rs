//! Barrier derivatives (handwritten vs autodiff vs central differences) near 0, near dhat and
//! in between, over decades of dhat; PSD projections are PSD, symmetric and idempotent.

use diffipc::barrier::{
    Barrier, BarrierEnergy, ClampedLogBarrier, ClampedLogSqBarrier, CubicBarrier, NormalizedClampedLogBarrier,
    TwoStageBarrier,
};
use diffipc::linalg::{PSDProjectionMethod, project_to_pd, project_to_psd};
use diffipc::verify::{CheckOptions, check_at_best_step};
use nalgebra::{DMatrix, SMatrix, SVector};
use proptest::prelude::*;

/// Case count: `PROPTEST_CASES` if set, else `default`.
fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

/// Activation distances over decades, as used with squared distances in practice.
fn dhat() -> impl Strategy<Value = f64> {
    (-6.0f64..2.0).prop_map(|e| 10f64.powf(e))
}

/// A fraction `d / dhat` in (0, 1): near 0, just below 1 (gaps down to `min_gap`), or uniform.
fn fraction(min_gap_exponent: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        (-10.0f64..-1.0).prop_map(|e| 10f64.powf(e)),
        (min_gap_exponent..-1.0).prop_map(|e| 1.0 - 10f64.powf(e)),
        0.01f64..0.99,
        (-1e-3f64..1e-3).prop_map(|t| 0.5 + t),
    ]
}

/// Floors in the barrier's units, so the flat tail at dhat is compared absolutely.
fn options<B: Barrier>(barrier: &B, dhat: f64) -> CheckOptions {
    let units = barrier.units(dhat);
    CheckOptions {
        gradient_floor: 1e-10 * units / dhat,
        hessian_floor: 1e-10 * units / (dhat * dhat),
        ..Default::default()
    }
}

/// Handwritten vs autodiff to 1e-8 at any `d` in (0, dhat).
fn handwritten_matches_autodiff<B: Barrier + Copy>(barrier: B, dhat: f64, fraction: f64) -> Result<(), TestCaseError> {
    let x = SVector::<f64, 1>::new(fraction * dhat);
    let check = check_at_best_step(&BarrierEnergy::new(barrier, dhat), &x, &options(&barrier, dhat));
    prop_assert!(check.gradient_handwritten_vs_autodiff <= 1e-8, "d = {:e}, dhat = {dhat:e}: {check:?}", x[0]);
    prop_assert!(check.hessian_handwritten_vs_autodiff <= 1e-8, "d = {:e}, dhat = {dhat:e}: {check:?}", x[0]);
    Ok(())
}

/// Autodiff vs central differences to 1e-5 (gaps to dhat wide enough for a difference step).
fn autodiff_matches_finite_differences<B: Barrier + Copy>(
    barrier: B,
    dhat: f64,
    fraction: f64,
) -> Result<(), TestCaseError> {
    let x = SVector::<f64, 1>::new(fraction * dhat);
    let check = check_at_best_step(&BarrierEnergy::new(barrier, dhat), &x, &options(&barrier, dhat));
    prop_assert!(check.gradient_autodiff_vs_finite_difference <= 1e-5, "d = {:e}, dhat = {dhat:e}: {check:?}", x[0]);
    prop_assert!(check.hessian_autodiff_vs_finite_difference <= 1e-5, "d = {:e}, dhat = {dhat:e}: {check:?}", x[0]);
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(64)))]

    #[test]
    fn barrier_handwritten_derivatives_match_autodiff(dhat in dhat(), fraction in fraction(-12.0)) {
        handwritten_matches_autodiff(ClampedLogBarrier, dhat, fraction)?;
        handwritten_matches_autodiff(NormalizedClampedLogBarrier, dhat, fraction)?;
        handwritten_matches_autodiff(ClampedLogSqBarrier, dhat, fraction)?;
        handwritten_matches_autodiff(CubicBarrier, dhat, fraction)?;
        handwritten_matches_autodiff(TwoStageBarrier, dhat, fraction)?;
    }

    #[test]
    fn barrier_autodiff_matches_finite_differences(dhat in dhat(), fraction in fraction(-5.0)) {
        autodiff_matches_finite_differences(ClampedLogBarrier, dhat, fraction)?;
        autodiff_matches_finite_differences(NormalizedClampedLogBarrier, dhat, fraction)?;
        autodiff_matches_finite_differences(ClampedLogSqBarrier, dhat, fraction)?;
        autodiff_matches_finite_differences(CubicBarrier, dhat, fraction)?;
        autodiff_matches_finite_differences(TwoStageBarrier, dhat, fraction)?;
    }

    #[test]
    fn barriers_are_positive_decreasing_and_convex_below_dhat(dhat in dhat(), fraction in fraction(-12.0)) {
        let d = fraction * dhat;
        for [b, first, second] in [
            [ClampedLogBarrier.value(d, dhat), ClampedLogBarrier.first_derivative(d, dhat), ClampedLogBarrier.second_derivative(d, dhat)],
            [ClampedLogSqBarrier.value(d, dhat), ClampedLogSqBarrier.first_derivative(d, dhat), ClampedLogSqBarrier.second_derivative(d, dhat)],
            [CubicBarrier.value(d, dhat), CubicBarrier.first_derivative(d, dhat), CubicBarrier.second_derivative(d, dhat)],
            [TwoStageBarrier.value(d, dhat), TwoStageBarrier.first_derivative(d, dhat), TwoStageBarrier.second_derivative(d, dhat)],
        ] {
            prop_assert!(b > 0.0 && first < 0.0 && second > 0.0, "d = {d:e}, dhat = {dhat:e}: {b:e} {first:e} {second:e}");
        }
    }
}

/// A symmetric matrix with entries of magnitude `scale`, from `values` (lower triangle used).
fn symmetric<const N: usize>(values: &[f64], scale: f64) -> SMatrix<f64, N, N> {
    let a = SMatrix::<f64, N, N>::from_fn(|i, j| values[i * N + j] * scale);
    (a + a.transpose()) * 0.5
}

fn smallest_eigenvalue<const N: usize>(a: &SMatrix<f64, N, N>) -> f64 {
    DMatrix::from_column_slice(N, N, a.as_slice()).symmetric_eigenvalues().min()
}

fn scale() -> impl Strategy<Value = f64> {
    (-4.0f64..3.0).prop_map(|e| 10f64.powf(e))
}

/// PSD, symmetric and idempotent (to rounding) for one method.
fn check_projection<const N: usize>(a: &SMatrix<f64, N, N>, method: PSDProjectionMethod) -> Result<(), TestCaseError> {
    let size = a.amax();
    let projected = project_to_psd(a, method);
    prop_assert_eq!(projected, projected.transpose());
    prop_assert!(smallest_eigenvalue(&projected) >= -1e-12 * size, "{method:?}: {}", smallest_eigenvalue(&projected));
    let twice = project_to_psd(&projected, method);
    prop_assert!((twice - projected).amax() <= 1e-12 * size, "{method:?} not idempotent");
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(64)))]

    #[test]
    fn psd_projections_are_psd_symmetric_and_idempotent(values in prop::collection::vec(-1.0f64..1.0, 144), scale in scale()) {
        check_projection(&symmetric::<12>(&values, scale), PSDProjectionMethod::Clamp)?;
        check_projection(&symmetric::<12>(&values, scale), PSDProjectionMethod::Abs)?;
        check_projection(&symmetric::<9>(&values, scale), PSDProjectionMethod::Clamp)?;
        check_projection(&symmetric::<6>(&values, scale), PSDProjectionMethod::Abs)?;
    }

    #[test]
    fn clamping_removes_exactly_the_negative_part(values in prop::collection::vec(-1.0f64..1.0, 144), scale in scale()) {
        // A = A+ + A- with A- negative semi-definite and A+ A- = 0 (disjoint eigenspaces).
        let a = symmetric::<12>(&values, scale);
        let positive = project_to_psd(&a, PSDProjectionMethod::Clamp);
        let negative = a - positive;
        prop_assert!(-smallest_eigenvalue(&-negative) <= 1e-12 * a.amax());
        prop_assert!((positive * negative).amax() <= 1e-11 * a.amax() * a.amax());
        // |A| = A+ - A-.
        let absolute = project_to_psd(&a, PSDProjectionMethod::Abs);
        prop_assert!((absolute - (positive - negative)).amax() <= 1e-12 * a.amax());
    }

    #[test]
    fn a_positive_definite_input_is_returned_unchanged(values in prop::collection::vec(-1.0f64..1.0, 144), scale in scale()) {
        let b = symmetric::<12>(&values, scale);
        let a = b * b + SMatrix::<f64, 12, 12>::identity() * (scale * scale);
        prop_assert_eq!(project_to_psd(&a, PSDProjectionMethod::Clamp), a);
        prop_assert_eq!(project_to_psd(&a, PSDProjectionMethod::Abs), a);
        prop_assert_eq!(project_to_pd(&a, 1e-8 * scale * scale), a);
    }

    #[test]
    fn dynamic_projection_is_psd_and_keeps_positive_eigenvalues(n in 1usize..16, values in prop::collection::vec(-1.0f64..1.0, 225), scale in scale()) {
        let a = DMatrix::from_fn(n, n, |i, j| values[i.max(j) * 15 + i.min(j)] * scale);
        let eps = 1e-3 * scale;
        let projected = project_to_pd(&a, eps);
        let mut before: Vec<f64> = a.clone().symmetric_eigenvalues().iter().copied().collect();
        let mut after: Vec<f64> = projected.clone().symmetric_eigenvalues().iter().copied().collect();
        before.sort_by(f64::total_cmp);
        after.sort_by(f64::total_cmp);
        let expected: Vec<f64> = {
            let mut mapped: Vec<f64> = before.iter().map(|&l| if l <= 0.0 { eps } else { l }).collect();
            mapped.sort_by(f64::total_cmp);
            mapped
        };
        for (got, want) in after.iter().zip(&expected) {
            prop_assert!((got - want).abs() <= 1e-12 * scale * n as f64, "{after:?} vs {expected:?}");
        }
    }
}
