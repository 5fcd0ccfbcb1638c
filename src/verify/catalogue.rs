//! The report of every built-in kernel: what `examples/verify_derivatives.rs` prints and
//! `tests/verify.rs` asserts. Adding a kernel is one line in [`builtin_report`].

use super::samples::{SampleRng, barrier_distance_samples};
use super::{CheckOptions, Report};
use crate::barrier::{
    Barrier, BarrierEnergy, ClampedLogBarrier, ClampedLogSqBarrier, CubicBarrier,
    NormalizedClampedLogBarrier, TwoStageBarrier,
};

/// Activation distance of the barrier rows (a typical $\hat d$ for squared distances).
const BARRIER_DHAT: f64 = 1e-3;

/// Check options for a barrier: error floors in the barrier's own units, so that the nearly
/// flat tail at $\hat d$ is compared absolutely and the rest relatively.
fn barrier_options<B: Barrier>(barrier: &B, dhat: f64) -> CheckOptions {
    let units = barrier.units(dhat);
    CheckOptions {
        gradient_floor: 1e-10 * units / dhat,
        hessian_floor: 1e-10 * units / (dhat * dhat),
        ..CheckOptions::default()
    }
}

/// Add the row of `barrier` with activation distance `dhat`, checked at `samples` distances.
fn add_barrier<B: Barrier>(report: &mut Report, name: &str, barrier: B, dhat: f64, samples: usize, rng: &mut SampleRng) {
    let options = barrier_options(&barrier, dhat);
    let distances = barrier_distance_samples(dhat, samples, rng);
    report.add_handwritten(name, &BarrierEnergy::new(barrier, dhat), &distances, &options);
}

/// Check every built-in kernel at `samples` generated inputs each (seeded by `seed`).
pub fn builtin_report(samples: usize, seed: u64) -> Report {
    let mut rng = SampleRng::new(seed);
    let mut report = Report::new();
    let rng = &mut rng;
    add_barrier(&mut report, "clamped log barrier", ClampedLogBarrier, BARRIER_DHAT, samples, rng);
    add_barrier(&mut report, "normalized clamped log barrier", NormalizedClampedLogBarrier, BARRIER_DHAT, samples, rng);
    add_barrier(&mut report, "clamped log squared barrier", ClampedLogSqBarrier, BARRIER_DHAT, samples, rng);
    add_barrier(&mut report, "cubic barrier", CubicBarrier, BARRIER_DHAT, samples, rng);
    add_barrier(&mut report, "two-stage barrier", TwoStageBarrier, BARRIER_DHAT, samples, rng);
    report
}
