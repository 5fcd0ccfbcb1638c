//! Checking derivatives: handwritten kernels against autodiff, autodiff against central
//! finite differences.
//!
//! Works for any [`Energy`] written generically, a user's own included. [`check_at`]
//! compares everything at one point; the errors are relative in the infinity norm with an
//! absolute floor the caller scales to the input (see [`relative_error`]).
//!
//! [`KernelReport`] runs the check over a set of [`Sample`]s ([`samples`] generates hard ones,
//! each with the floors that suit it and finite differences off where they cannot be
//! trusted) and times both derivative paths; a [`Report`] collects the rows of many kernels into a
//! table with a pass/fail verdict against [`Tolerances`]. [`builtin_report`] is the report of
//! every kernel of the crate (`cargo run --release --example verify_derivatives`).
//!
//! [`rollout`] checks the simulator's rollout gradients ([`crate::sim::Rollout::backward`])
//! against central differences of whole rollouts ([`builtin_rollout_report`]: the example's
//! second table).

mod best_step;
mod catalogue;
mod finite_difference;
mod kernel_report;
mod report;
pub mod rollout;
pub mod samples;
mod tolerances;

pub use best_step::{check_at_best_step, check_autodiff_at_best_step, finite_difference_steps};
pub use catalogue::builtin_report;
pub use finite_difference::{finite_difference_gradient, finite_difference_hessian};
pub use kernel_report::KernelReport;
pub use report::Report;
pub use rollout::{
    RolloutGradientCheck, RolloutInputs, RolloutParameter, RolloutReport, RolloutScene, builtin_rollout_report,
    check_rollout_gradients,
};
pub use samples::Sample;
pub use tolerances::Tolerances;

use nalgebra::{SMatrix, SVector};

use crate::scalar::{Energy, Handwritten, autodiff_gradient, autodiff_hessian};

/// `‖a − b‖∞ / max(‖b‖∞, floor)`: relative error of `a` against the reference `b`, with an
/// absolute floor so that a reference near zero does not blow the ratio up.
pub fn relative_error<const R: usize, const C: usize>(
    a: &SMatrix<f64, R, C>,
    b: &SMatrix<f64, R, C>,
    floor: f64,
) -> f64 {
    let diff = (a - b).amax();
    if diff == 0.0 {
        return 0.0;
    }
    diff / b.amax().max(floor)
}

/// The errors found at one input, each a [`relative_error`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PointCheck {
    /// Handwritten gradient vs autodiff gradient (NaN when there is no handwritten kernel).
    pub gradient_handwritten_vs_autodiff: f64,
    /// Handwritten Hessian vs autodiff Hessian (NaN when there is no handwritten kernel).
    pub hessian_handwritten_vs_autodiff: f64,
    /// Autodiff gradient vs central differences of the value.
    pub gradient_autodiff_vs_finite_difference: f64,
    /// Autodiff Hessian vs central differences of the autodiff gradient.
    pub hessian_autodiff_vs_finite_difference: f64,
}

/// Options of a check: floors of the relative errors and the finite-difference step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CheckOptions {
    /// Absolute floor of the gradient error's denominator.
    pub gradient_floor: f64,
    /// Absolute floor of the Hessian error's denominator.
    pub hessian_floor: f64,
    /// Finite-difference step relative to `max(1, ‖x‖∞)` ([`check_at`]; a [`KernelReport`]
    /// tries smaller ones too, see [`finite_difference_steps`]).
    pub relative_step: f64,
}

impl Default for CheckOptions {
    fn default() -> Self {
        Self { gradient_floor: 1e-12, hessian_floor: 1e-12, relative_step: 1e-6 }
    }
}

/// The finite-difference step of [`check_at`]: `relative_step * max(1, ‖x‖∞)`.
fn default_step<const N: usize>(x: &SVector<f64, N>, options: &CheckOptions) -> f64 {
    options.relative_step * x.amax().max(1.0)
}

/// Compare the derivatives of an energy without handwritten kernels: autodiff vs finite
/// differences (the handwritten fields are NaN).
pub fn check_autodiff_at<E: Energy<N> + ?Sized, const N: usize>(
    energy: &E,
    x: &SVector<f64, N>,
    options: &CheckOptions,
) -> PointCheck {
    check_autodiff_at_with_step(energy, x, options, default_step(x, options))
}

/// [`check_autodiff_at`] with an explicit absolute finite-difference `step`.
pub fn check_autodiff_at_with_step<E: Energy<N> + ?Sized, const N: usize>(
    energy: &E,
    x: &SVector<f64, N>,
    options: &CheckOptions,
    step: f64,
) -> PointCheck {
    let (_, g_ad, h_ad) = autodiff_hessian(energy, x);
    let g_fd = finite_difference_gradient(|y| energy.value(y), x, step);
    let h_fd = finite_difference_hessian(|y| autodiff_gradient(energy, y).1, x, step);
    PointCheck {
        gradient_handwritten_vs_autodiff: f64::NAN,
        hessian_handwritten_vs_autodiff: f64::NAN,
        gradient_autodiff_vs_finite_difference: relative_error(&g_ad, &g_fd, options.gradient_floor),
        hessian_autodiff_vs_finite_difference: relative_error(&h_ad, &h_fd, options.hessian_floor),
    }
}

/// Compare handwritten kernels with autodiff, and autodiff with finite differences, at `x`.
pub fn check_at<E: Handwritten<N> + ?Sized, const N: usize>(
    energy: &E,
    x: &SVector<f64, N>,
    options: &CheckOptions,
) -> PointCheck {
    check_at_with_step(energy, x, options, default_step(x, options))
}

/// [`check_at`] with an explicit absolute finite-difference `step`.
pub fn check_at_with_step<E: Handwritten<N> + ?Sized, const N: usize>(
    energy: &E,
    x: &SVector<f64, N>,
    options: &CheckOptions,
    step: f64,
) -> PointCheck {
    let (_, g_ad, h_ad) = autodiff_hessian(energy, x);
    let mut check = check_autodiff_at_with_step(energy, x, options, step);
    check.gradient_handwritten_vs_autodiff = relative_error(&energy.gradient(x), &g_ad, options.gradient_floor);
    check.hessian_handwritten_vs_autodiff = relative_error(&energy.hessian(x), &h_ad, options.hessian_floor);
    check
}
