use std::hint::black_box;
use std::time::{Duration, Instant};

use nalgebra::SVector;

use super::{CheckOptions, Sample, Tolerances, check_autodiff_at_best_step, relative_error};
use crate::scalar::{Energy, Handwritten, autodiff_hessian};

/// How long each derivative path is timed per kernel (repeating the samples as needed).
const TIMING_BUDGET: Duration = Duration::from_millis(20);

/// The derivative check of one kernel over a set of sample inputs: worst errors and speed.
///
/// Errors are the worst [`relative_error`](super::relative_error) over the samples; a NaN at
/// any sample makes the worst NaN, which fails every tolerance. Handwritten vs autodiff runs
/// at every sample, autodiff vs central differences at the samples that allow it (see
/// [`Sample`]).
#[derive(Clone, Debug, PartialEq)]
pub struct KernelReport {
    /// The kernel's name.
    pub name: String,
    /// Number of sample inputs checked.
    pub samples: usize,
    /// Number of those at which autodiff was compared with central differences.
    pub finite_difference_samples: usize,
    /// Worst handwritten gradient vs autodiff (`None` for an autodiff-only energy).
    pub worst_gradient_handwritten_vs_autodiff: Option<f64>,
    /// Worst handwritten Hessian vs autodiff (`None` for an autodiff-only energy).
    pub worst_hessian_handwritten_vs_autodiff: Option<f64>,
    /// Worst autodiff gradient or Hessian vs central differences (0 when none was compared).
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
fn seconds_per_call<S, T>(samples: &[S], f: impl Fn(&S) -> T) -> f64 {
    if samples.is_empty() {
        return f64::NAN;
    }
    let start = Instant::now();
    let mut calls = 0usize;
    while calls == 0 || start.elapsed() < TIMING_BUDGET {
        for sample in samples {
            black_box(f(black_box(sample)));
        }
        calls += samples.len();
    }
    start.elapsed().as_secs_f64() / calls as f64
}

/// The same `options` for both comparisons at every point of `samples`.
fn uniform_samples<const N: usize>(samples: &[SVector<f64, N>], options: &CheckOptions) -> Vec<Sample<N>> {
    samples.iter().map(|x| Sample::new(*x, *options)).collect()
}

impl KernelReport {
    /// Check a kernel with handwritten derivatives at every sample, with the same `options`
    /// everywhere: see [`KernelReport::handwritten_at`].
    pub fn handwritten<E: Handwritten<N> + ?Sized, const N: usize>(
        name: &str,
        energy: &E,
        samples: &[SVector<f64, N>],
        options: &CheckOptions,
    ) -> Self {
        Self::handwritten_at(name, energy, &uniform_samples(samples, options))
    }

    /// Check a kernel with handwritten derivatives at every sample: handwritten vs autodiff
    /// everywhere, autodiff vs central differences (best of
    /// [`finite_difference_steps`](super::finite_difference_steps)) where the sample allows,
    /// each with the sample's floors, and time both paths.
    pub fn handwritten_at<E: Handwritten<N> + ?Sized, const N: usize>(
        name: &str,
        energy: &E,
        samples: &[Sample<N>],
    ) -> Self {
        let pairs: Vec<(&E, &Sample<N>)> = samples.iter().map(|sample| (energy, sample)).collect();
        Self::handwritten_pairs(name, &pairs)
    }

    /// [`KernelReport::handwritten_at`] for a kernel with a parameter (a mollifier threshold,
    /// a fixed plane) that each sample sets: every sample comes with its own energy.
    pub fn handwritten_each<E: Handwritten<N>, const N: usize>(name: &str, samples: &[(E, Sample<N>)]) -> Self {
        let pairs: Vec<(&E, &Sample<N>)> = samples.iter().map(|(energy, sample)| (energy, sample)).collect();
        Self::handwritten_pairs(name, &pairs)
    }

    fn handwritten_pairs<E: Handwritten<N> + ?Sized, const N: usize>(name: &str, pairs: &[(&E, &Sample<N>)]) -> Self {
        let mut report = Self::autodiff_only_pairs(name, pairs);
        let (mut gradient, mut hessian) = (0.0, 0.0);
        for (energy, sample) in pairs {
            let (x, options) = (&sample.x, &sample.handwritten_vs_autodiff);
            let (_, autodiff_gradient, autodiff_hessian) = autodiff_hessian(*energy, x);
            gradient = worst(gradient, relative_error(&energy.gradient(x), &autodiff_gradient, options.gradient_floor));
            hessian = worst(hessian, relative_error(&energy.hessian(x), &autodiff_hessian, options.hessian_floor));
        }
        report.worst_gradient_handwritten_vs_autodiff = Some(gradient);
        report.worst_hessian_handwritten_vs_autodiff = Some(hessian);
        report.handwritten_seconds_per_call =
            Some(seconds_per_call(pairs, |(energy, sample)| (energy.gradient(&sample.x), energy.hessian(&sample.x))));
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
        Self::autodiff_only_at(name, energy, &uniform_samples(samples, options))
    }

    /// [`KernelReport::autodiff_only`] at samples with their own options: autodiff vs
    /// central differences where the sample allows.
    pub fn autodiff_only_at<E: Energy<N> + ?Sized, const N: usize>(
        name: &str,
        energy: &E,
        samples: &[Sample<N>],
    ) -> Self {
        let pairs: Vec<(&E, &Sample<N>)> = samples.iter().map(|sample| (energy, sample)).collect();
        Self::autodiff_only_pairs(name, &pairs)
    }

    fn autodiff_only_pairs<E: Energy<N> + ?Sized, const N: usize>(name: &str, pairs: &[(&E, &Sample<N>)]) -> Self {
        let mut finite_difference = 0.0;
        let mut finite_difference_samples = 0;
        for (energy, sample) in pairs {
            let Some(options) = &sample.autodiff_vs_finite_difference else { continue };
            let check = check_autodiff_at_best_step(*energy, &sample.x, options);
            let (gradient, hessian) =
                (check.gradient_autodiff_vs_finite_difference, check.hessian_autodiff_vs_finite_difference);
            finite_difference = worst(finite_difference, worst(gradient, hessian));
            finite_difference_samples += 1;
        }
        Self {
            name: name.to_owned(),
            samples: pairs.len(),
            finite_difference_samples,
            worst_gradient_handwritten_vs_autodiff: None,
            worst_hessian_handwritten_vs_autodiff: None,
            worst_autodiff_vs_finite_difference: finite_difference,
            handwritten_seconds_per_call: None,
            autodiff_seconds_per_call: seconds_per_call(pairs, |(energy, sample)| autodiff_hessian(*energy, &sample.x)),
        }
    }

    /// Whether every error is within `tolerances` (NaN never is; a row that compared no
    /// sample with central differences checked autodiff nowhere and fails too).
    pub fn within(&self, tolerances: &Tolerances) -> bool {
        let handwritten_ok = [self.worst_gradient_handwritten_vs_autodiff, self.worst_hessian_handwritten_vs_autodiff]
            .into_iter()
            .flatten()
            .all(|error| error <= tolerances.handwritten_vs_autodiff);
        self.finite_difference_samples > 0
            && handwritten_ok
            && self.worst_autodiff_vs_finite_difference <= tolerances.autodiff_vs_finite_difference
    }
}
