//! The generic scalar bound every energy is written against, and the autodiff helpers.
//!
//! An energy is written once as [`Energy::value`], generic over `D: Scalar`. Plain `f64`
//! evaluates it with no overhead; num-dual's `DualSVec64<N>` and `Dual2SVec64<N>` give its
//! gradient and Hessian by forward-mode automatic differentiation
//! ([`autodiff_gradient`], [`autodiff_hessian`]).

mod derivatives;
mod energy;

pub use derivatives::Derivatives;
pub use energy::{Energy, Handwritten, autodiff_gradient, autodiff_hessian};

use num_dual::DualNum;

/// A real scalar that every kernel is generic over: `f64` or any num-dual number over `f64`.
///
/// nalgebra's `dot`, `cross` and arithmetic work on vectors of it.
pub trait Scalar: DualNum<Primitive = f64> + nalgebra::Scalar + Copy + Send + Sync {}

impl<T> Scalar for T where T: DualNum<Primitive = f64> + nalgebra::Scalar + Copy + Send + Sync {}

/// The real (f64) part of a scalar, used to branch without touching derivatives.
#[inline(always)]
pub fn re<D: Scalar>(x: D) -> f64 {
    x.re()
}

/// A constant as a scalar of type `D` (all derivative parts zero).
#[inline(always)]
pub fn constant<D: Scalar>(c: f64) -> D {
    D::from(c)
}

/// `a` where `condition` holds, else `b`: both already computed, so for `f64` this is a
/// select (a compare and a blend), not a branch.
///
/// Kernels whose pieces are picked by data (a speed below or above a threshold) compute
/// every piece and pick with this: a branch on such data is mispredicted about as often as
/// not, and every misprediction discards the work the processor had started on the next
/// stencils. Pieces must be safe to compute outside their range (a non-finite value there
/// is fine: it is not picked).
#[inline(always)]
pub fn select<D: Scalar>(condition: bool, a: D, b: D) -> D {
    if condition { a } else { b }
}
