use nalgebra::{SMatrix, SVector};
use num_dual::{Dual2SVec64, DualSVec64};

use super::Scalar;

/// A scalar function of `N` inputs written once, generic over the scalar type.
///
/// Implement it for your own energy to get autodiff derivatives ([`autodiff_gradient`],
/// [`autodiff_hessian`]) and to check handwritten ones with [`crate::verify`].
pub trait Energy<const N: usize>: Sync {
    /// The energy at `x`, for any scalar type.
    fn value<D: Scalar>(&self, x: &SVector<D, N>) -> D;
}

/// Closed-form f64 derivatives of an [`Energy`], the fast path used by assembly.
pub trait Handwritten<const N: usize>: Energy<N> {
    /// The gradient at `x`.
    fn gradient(&self, x: &SVector<f64, N>) -> SVector<f64, N>;
    /// The Hessian at `x` (symmetric).
    fn hessian(&self, x: &SVector<f64, N>) -> SMatrix<f64, N, N>;
}

/// Value and gradient of `energy` at `x` by forward-mode autodiff (dual numbers).
pub fn autodiff_gradient<E: Energy<N> + ?Sized, const N: usize>(
    energy: &E,
    x: &SVector<f64, N>,
) -> (f64, SVector<f64, N>) {
    num_dual::gradient(|x: SVector<DualSVec64<N>, N>| energy.value(&x), x)
}

/// Value, gradient and Hessian of `energy` at `x` by forward-mode autodiff (hyper-dual numbers).
pub fn autodiff_hessian<E: Energy<N> + ?Sized, const N: usize>(
    energy: &E,
    x: &SVector<f64, N>,
) -> (f64, SVector<f64, N>, SMatrix<f64, N, N>) {
    num_dual::hessian(|x: SVector<Dual2SVec64<N>, N>| energy.value(&x), x)
}
