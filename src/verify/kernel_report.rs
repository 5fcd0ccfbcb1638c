use std::hint::black_box;
use std::time::{Duration, Instant};

use nalgebra::SVector;

use super::{CheckOptions, Tolerances, check_autodiff_at_best_step, relative_error};
use crate::scalar::{Energy, Handwritten, autodiff_hessian};

/// How long each derivative path is timed per kernel (repeating the samples as needed).
const TIMING_BUDGET: Duration = Duration::from_millis(20);

/// The derivative check of one kernel over a set of sample inputs: worst errors and speed.
///
/// Errors are the worst [`relative_error`](super::relative_error) over the samples; a NaN at
/// any sample makes the worst NaN, which fails every tolerance.
#[derive(Clone, Debug, PartialEq)]
pub struct KernelReport {
    /// The kernel's name.
    pub name: String,
    /// Number of sample inputs checked.
    pub samples: usize,
    /// Worst handwritten gradient vs autodiff (`None` for an autodiff-only energy).
    pub worst_gradient_handwritten_vs_autodiff: Option<f64>,
    /// Worst handwritten Hessian vs autodiff (`None` for an autodiff-only energy).
    pub worst_hessian_handwritten_vs_autodiff: Option<f64>,
    /// Worst autodiff gradient or Hessian vs central differences.
    pub worst_autodiff_vs_finite_difference: f64,
    /// Seconds per call of the handwritten gradient plus Hessian (`None` for autodiff only).
    pub handwritten_seconds_per_call: Option<f64>,
    /// Seconds per call of the autodiff gradient and Hessian (one hyper-dual evaluation).
    pub autodiff_seconds_per_call: f64,
}

/// The larger of two errors, NaN if either is (unlike `f64::max`, which drops NaN).
fn worst(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() { f64::NAN } else { a.max(b) }
}

/// Seconds per call of `f` over the samples, repeated until [`TIMING_BUDGET`] is spent.
fn seconds_per_call<const N: usize, T>(samples: &[SVector<f64, N>], f: impl Fn(&SVector<f64, N>) -> T) -> f64 {
    if samples.is_empty() {
        return f64::NAN;
    }
    let start = Instant::now();
    let mut calls = 0usize;
    while calls == 0 || start.elapsed() < TIMING_BUDGET {
        for x in samples {
            black_box(f(black_box(x)));
        }
        calls += samples.len();
    }
    start.elapsed().as_secs_f64() / calls as f64
}

impl KernelReport {
    /// Check a kernel with handwritten derivatives at every sample: handwritten vs autodiff,
    /// autodiff vs central differences (best of [`finite_difference_steps`](super::finite_difference_steps)), and time both
    /// paths.
    pub fn handwritten<E: Handwritten<N> + ?Sized, const N: usize>(
        name: &str,
        energy: &E,
        samples: &[SVector<f64, N>],
        options: &CheckOptions,
    ) -> Self {
        let mut report = Self::autodiff_only(name, energy, samples, options);
        let (mut gradient, mut hessian) = (0.0, 0.0);
        for x in samples {
            let (_, autodiff_gradient, autodiff_hessian) = autodiff_hessian(energy, x);
            gradient = worst(gradient, relative_error(&energy.gradient(x), &autodiff_gradient, options.gradient_floor));
            hessian = worst(hessian, relative_error(&energy.hessian(x), &autodiff_hessian, options.hessian_floor));
        }
        report.worst_gradient_handwritten_vs_autodiff = Some(gradient);
        report.worst_hessian_handwritten_vs_autodiff = Some(hessian);
        report.handwritten_seconds_per_call =
            Some(seconds_per_call(samples, |x| (energy.gradient(x), energy.hessian(x))));
        report
    }

    /// Check an energy without handwritten derivatives: autodiff vs central differences at
    /// every sample (best of [`finite_difference_steps`](super::finite_difference_steps)), and time autodiff.
    pub fn autodiff_only<E: Energy<N> + ?Sized, const N: usize>(
        name: &str,
        energy: &E,
        samples: &[SVector<f64, N>],
        options: &CheckOptions,
    ) -> Self {
        let mut finite_difference = 0.0;
        for x in samples {
            let check = check_autodiff_at_best_step(energy, x, options);
            let (gradient, hessian) =
                (check.gradient_autodiff_vs_finite_difference, check.hessian_autodiff_vs_finite_difference);
            finite_difference = worst(finite_difference, worst(gradient, hessian));
        }
        Self {
            name: name.to_owned(),
            samples: samples.len(),
            worst_gradient_handwritten_vs_autodiff: None,
            worst_hessian_handwritten_vs_autodiff: None,
            worst_autodiff_vs_finite_difference: finite_difference,
            handwritten_seconds_per_call: None,
            autodiff_seconds_per_call: seconds_per_call(samples, |x| autodiff_hessian(energy, x)),
        }
    }

    /// Whether every error is within `tolerances` (NaN never is; a row without samples
    /// checked nothing and fails too).
    pub fn within(&self, tolerances: &Tolerances) -> bool {
        let handwritten_ok = [self.worst_gradient_handwritten_vs_autodiff, self.worst_hessian_handwritten_vs_autodiff]
            .into_iter()
            .flatten()
            .all(|error| error <= tolerances.handwritten_vs_autodiff);
        self.samples > 0
            && handwritten_ok
            && self.worst_autodiff_vs_finite_difference <= tolerances.autodiff_vs_finite_difference
    }
}
