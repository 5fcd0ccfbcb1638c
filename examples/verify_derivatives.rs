//! Print the derivative report of every built-in kernel and fail when one is out of tolerance.
//!
//! `cargo run --release --example verify_derivatives [samples per kernel]`
//!
//! Each row checks a kernel at generated hard inputs: handwritten gradient and Hessian vs
//! autodiff (relative, tolerance 1e-8), autodiff vs central differences (tolerance 1e-5),
//! and the time per call of both paths. `fd at` counts the samples compared with finite
//! differences: the others (a feature far below the step, an `AUTO` type changing within it)
//! are checked handwritten vs autodiff only. Kernels are registered in
//! `diffipc::verify::builtin_report`, one line each.
//!
//! The second table checks rollout gradients (`Rollout::backward`, the adjoint through every
//! step of the simulator) against central differences of whole rollouts, for every parameter
//! kind on three contact scenes (`diffipc::verify::builtin_rollout_report`, tolerance 1e-4).

use std::process::ExitCode;

use diffipc::verify::{Tolerances, builtin_report, builtin_rollout_report};

/// Relative tolerance of an adjoint rollout gradient against central differences.
const ROLLOUT_TOLERANCE: f64 = 1e-4;

fn main() -> ExitCode {
    let samples = match std::env::args().nth(1).map(|arg| arg.parse::<usize>()) {
        None => 2000,
        Some(Ok(samples)) if samples > 0 => samples,
        Some(_) => {
            eprintln!("usage: verify_derivatives [samples per kernel, a positive integer]");
            return ExitCode::from(2);
        }
    };
    let tolerances = Tolerances::default();
    let report = builtin_report(samples, 0x1FC0_DE);
    println!("{report}");
    let rollouts = match builtin_rollout_report(0x1FC0_DE) {
        Ok(rollouts) => rollouts,
        Err(error) => {
            eprintln!("the rollout-gradient scenes failed to run: {error}");
            return ExitCode::FAILURE;
        }
    };
    println!("{rollouts}");
    let failing_rollouts = rollouts.failing(ROLLOUT_TOLERANCE);
    for (scene, check) in &failing_rollouts {
        eprintln!("out of tolerance: rollout gradient {:?} on {scene}", check.parameter);
    }
    let failing = report.failing(&tolerances);
    if failing.is_empty() && failing_rollouts.is_empty() {
        println!(
            "all {} kernels within tolerance (handwritten vs autodiff {:.0e}, autodiff vs finite differences {:.0e}), \
             all {} rollout gradients within {ROLLOUT_TOLERANCE:.0e} of central differences",
            report.rows.len(),
            tolerances.handwritten_vs_autodiff,
            tolerances.autodiff_vs_finite_difference,
            rollouts.rows.len()
        );
        ExitCode::SUCCESS
    } else {
        for row in failing {
            eprintln!("out of tolerance: {}", row.name);
        }
        ExitCode::FAILURE
    }
}
