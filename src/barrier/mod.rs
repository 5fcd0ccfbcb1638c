//! Barrier functions $b(d, \hat d)$ of the IPC potential: positive and growing without bound as
//! the (squared) distance $d$ goes to 0, exactly 0 from the activation distance $\hat d$ on.
//!
//! Each barrier implements [`Barrier`]: the value written once, generic over the scalar (so
//! autodiff applies), and closed-form f64 first and second derivatives with respect to `d`.
//! [`BarrierEnergy`] wraps a barrier with its `dhat` as an [`Energy<1>`](crate::scalar::Energy)
//! so [`crate::verify`] can check the handwritten derivatives against autodiff.
//!
//! Every barrier here is 0 on `d >= dhat`. On `d <= 0` (penetration) the logarithmic barriers
//! return `+inf` with zero derivatives, as IPC Toolkit 1.6.1 does for the clamped log family
//! (its two-stage barrier gives NaN there instead); the cubic barrier is a polynomial and is
//! continued below 0, as in IPC Toolkit. Autodiff of the generic value agrees: `+inf` is a
//! constant.
//!
//! Values and derivatives are accurate to a few ulps on all of $(0, \hat d)$, also just below
//! $\hat d$, where they vanish: $\ln(d / \hat d)$ is taken through `ln_1p` there.

mod barrier_energy;
mod barrier_kind;
mod clamped_log_barrier;
mod clamped_log_sq_barrier;
mod cubic_barrier;
mod log_ratio;
mod normalized_clamped_log_barrier;
mod two_stage_barrier;

pub use barrier_energy::BarrierEnergy;
pub use barrier_kind::BarrierKind;
pub use clamped_log_barrier::{ClampedLogBarrier, barrier, barrier_first_derivative, barrier_second_derivative};
pub use clamped_log_sq_barrier::ClampedLogSqBarrier;
pub use cubic_barrier::CubicBarrier;
pub use normalized_clamped_log_barrier::NormalizedClampedLogBarrier;
pub use two_stage_barrier::TwoStageBarrier;

use crate::scalar::Scalar;

/// A barrier function $b(d, \hat d)$ of the distance `d` with activation distance `dhat`.
///
/// `value` is written once for any scalar; `first_derivative` and `second_derivative` are
/// its closed-form derivatives with respect to `d`, in f64.
///
/// ```
/// use diffipc::barrier::{Barrier, BarrierEnergy, ClampedLogBarrier};
/// use diffipc::scalar::autodiff_hessian;
/// use nalgebra::SVector;
/// let (d, dhat) = (2e-4, 1e-3);
/// let (_, gradient, hessian) =
///     autodiff_hessian(&BarrierEnergy::new(ClampedLogBarrier, dhat), &SVector::<f64, 1>::new(d));
/// let first = ClampedLogBarrier.first_derivative(d, dhat);
/// assert!((gradient[0] - first).abs() <= 1e-14 * first.abs());
/// let second = ClampedLogBarrier.second_derivative(d, dhat);
/// assert!((hessian[(0, 0)] - second).abs() <= 1e-14 * second);
/// ```
pub trait Barrier: Send + Sync {
    /// The barrier $b(d, \hat d)$.
    fn value<D: Scalar>(&self, d: D, dhat: f64) -> D;
    /// $\partial b / \partial d$.
    fn first_derivative(&self, d: f64, dhat: f64) -> f64;
    /// $\partial^2 b / \partial d^2$.
    fn second_derivative(&self, d: f64, dhat: f64) -> f64;
    /// $b$ and $\partial b / \partial d$ together, as [`Barrier::value`] and
    /// [`Barrier::first_derivative`] give them (barriers override it to share a logarithm).
    fn value_and_first_derivative(&self, d: f64, dhat: f64) -> (f64, f64) {
        (self.value(d, dhat), self.first_derivative(d, dhat))
    }
    /// The units of the barrier's value as a function of `dhat` (IPC Toolkit's `Barrier.units`),
    /// used to make the barrier stiffness independent of the scale of `dhat`.
    fn units(&self, dhat: f64) -> f64;
}
