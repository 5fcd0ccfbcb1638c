//! A collision's squared distance as an energy of its stencil, so autodiff and
//! [`crate::verify`] apply to it.

use nalgebra::{SMatrix, SVector};

use super::CollisionStencil;
use crate::scalar::{Energy, Handwritten, Scalar};

/// The squared distance $s(x)$ of `collision` as an [`Energy`] of its row-flattened stencil.
#[derive(Clone, Copy, Debug)]
pub struct CollisionDistance<'a, C>(pub &'a C);

impl<const N: usize, C: CollisionStencil<N>> Energy<N> for CollisionDistance<'_, C> {
    fn value<D: Scalar>(&self, x: &SVector<D, N>) -> D {
        self.0.distance(x)
    }
}

impl<const N: usize, C: CollisionStencil<N>> Handwritten<N> for CollisionDistance<'_, C> {
    fn gradient(&self, x: &SVector<f64, N>) -> SVector<f64, N> {
        self.0.distance_gradient(x)
    }

    fn hessian(&self, x: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        self.0.distance_hessian(x)
    }
}
