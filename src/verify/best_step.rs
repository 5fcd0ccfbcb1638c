use nalgebra::SVector;

use super::{CheckOptions, PointCheck, check_autodiff_at_with_step, relative_error};
use crate::scalar::{Energy, Handwritten, autodiff_hessian};

/// The finite-difference steps [`check_at_best_step`] tries at `x`, by decades: from [`super::check_at`]'s
/// `relative_step * max(1, ‖x‖∞)` down to `relative_step * ‖x‖∞ * 1e-4`, at most 20 of them.
///
/// No single step suits every input: a barrier at $d = 10^{-8} \hat d$ needs a step below
/// `d`, the same barrier just below $\hat d$ needs one far below the gap to $\hat d$, and a
/// smooth kernel needs a large one against rounding. A correct gradient agrees with central
/// differences at some step of the ladder; a wrong one at none.
pub fn finite_difference_steps<const N: usize>(x: &SVector<f64, N>, options: &CheckOptions) -> Vec<f64> {
    let size = x.amax();
    let largest = options.relative_step * size.max(1.0);
    let smallest = if size > 0.0 { options.relative_step * size * 1e-4 } else { largest };
    let mut steps = vec![largest];
    while steps.len() < 20 && steps[steps.len() - 1] / 10.0 >= smallest * (1.0 - 1e-12) {
        steps.push(steps[steps.len() - 1] / 10.0);
    }
    steps
}

/// [`check_autodiff_at`](super::check_autodiff_at) at the best step: the smallest finite-difference errors over
/// [`finite_difference_steps`] (NaN only when every step gives NaN, as when autodiff is NaN).
pub fn check_autodiff_at_best_step<E: Energy<N> + ?Sized, const N: usize>(
    energy: &E,
    x: &SVector<f64, N>,
    options: &CheckOptions,
) -> PointCheck {
    let mut best = PointCheck {
        gradient_handwritten_vs_autodiff: f64::NAN,
        hessian_handwritten_vs_autodiff: f64::NAN,
        gradient_autodiff_vs_finite_difference: f64::NAN,
        hessian_autodiff_vs_finite_difference: f64::NAN,
    };
    for step in finite_difference_steps(x, options) {
        let check = check_autodiff_at_with_step(energy, x, options, step);
        // f64::min keeps the non-NaN operand: a step across a pole does not count.
        best.gradient_autodiff_vs_finite_difference =
            best.gradient_autodiff_vs_finite_difference.min(check.gradient_autodiff_vs_finite_difference);
        best.hessian_autodiff_vs_finite_difference =
            best.hessian_autodiff_vs_finite_difference.min(check.hessian_autodiff_vs_finite_difference);
    }
    best
}

/// [`check_at`](super::check_at) with the finite-difference errors at the best step (see
/// [`check_autodiff_at_best_step`]); use it for kernels with features much smaller than 1.
pub fn check_at_best_step<E: Handwritten<N> + ?Sized, const N: usize>(
    energy: &E,
    x: &SVector<f64, N>,
    options: &CheckOptions,
) -> PointCheck {
    let (_, gradient, hessian) = autodiff_hessian(energy, x);
    PointCheck {
        gradient_handwritten_vs_autodiff: relative_error(&energy.gradient(x), &gradient, options.gradient_floor),
        hessian_handwritten_vs_autodiff: relative_error(&energy.hessian(x), &hessian, options.hessian_floor),
        ..check_autodiff_at_best_step(energy, x, options)
    }
}
