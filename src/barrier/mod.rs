//! Barrier functions $b(d, \hat d)$ of the IPC potential: positive and growing without bound as
//! the (squared) distance $d$ goes to 0, exactly 0 from the activation distance $\hat d$ on.
//!
//! Each barrier implements [`Barrier`]: the value written once, generic over the scalar (so
//! autodiff applies), and closed-form f64 first and second derivatives with respect to `d`.
//! [`BarrierEnergy`] wraps a barrier with its `dhat` as an [`Energy<1>`](crate::scalar::Energy)
//! so [`crate::verify`] can check the handwritten derivatives against autodiff.
//!
//! Every barrier here is 0 on `d >= dhat`. On `d <= 0` (penetration) the logarithmic barriers
//! return `+inf` with zero derivatives, as IPC Toolkit 1.6.1 does; the cubic barrier is a
//! polynomial and is continued below 0 (also as IPC Toolkit does).

mod barrier_energy;
mod clamped_log_barrier;
mod clamped_log_sq_barrier;
mod cubic_barrier;
mod log_ratio;
mod normalized_clamped_log_barrier;
mod two_stage_barrier;

pub use barrier_energy::BarrierEnergy;
pub use clamped_log_barrier::{
    ClampedLogBarrier, barrier, barrier_first_derivative, barrier_second_derivative,
};
pub use clamped_log_sq_barrier::ClampedLogSqBarrier;
pub use cubic_barrier::CubicBarrier;
pub use normalized_clamped_log_barrier::NormalizedClampedLogBarrier;
pub use two_stage_barrier::TwoStageBarrier;

use crate::scalar::Scalar;

/// A barrier function $b(d, \hat d)$ of the distance `d` with activation distance `dhat`.
///
/// `value` is written once for any scalar; `first_derivative` and `second_derivative` are
/// its closed-form derivatives with respect to `d`, in f64.
pub trait Barrier: Send + Sync {
    /// The barrier $b(d, \hat d)$.
    fn value<D: Scalar>(&self, d: D, dhat: f64) -> D;
    /// $\partial b / \partial d$.
    fn first_derivative(&self, d: f64, dhat: f64) -> f64;
    /// $\partial^2 b / \partial d^2$.
    fn second_derivative(&self, d: f64, dhat: f64) -> f64;
    /// The units of the barrier's value as a function of `dhat` (IPC Toolkit's `Barrier.units`),
    /// used to make the barrier stiffness independent of the scale of `dhat`.
    fn units(&self, dhat: f64) -> f64;
}
