use nalgebra::{SMatrix, SVector};

use super::Barrier;
use crate::scalar::{Energy, Handwritten, Scalar};

/// A barrier with its activation distance as an energy of one input, $E(x) = b(x_0, \hat d)$
/// with `dhat` $= \hat d$, so that autodiff and [`crate::verify`] apply to it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BarrierEnergy<B> {
    /// The barrier function.
    pub barrier: B,
    /// Its activation distance $\hat d$.
    pub dhat: f64,
}

impl<B: Barrier> BarrierEnergy<B> {
    /// The energy $b(x_0, \hat d)$ of `barrier` with activation distance `dhat`.
    pub fn new(barrier: B, dhat: f64) -> Self {
        Self { barrier, dhat }
    }
}

impl<B: Barrier> Energy<1> for BarrierEnergy<B> {
    fn value<D: Scalar>(&self, x: &SVector<D, 1>) -> D {
        self.barrier.value(x[0], self.dhat)
    }
}

impl<B: Barrier> Handwritten<1> for BarrierEnergy<B> {
    fn gradient(&self, x: &SVector<f64, 1>) -> SVector<f64, 1> {
        SVector::<f64, 1>::new(self.barrier.first_derivative(x[0], self.dhat))
    }

    fn hessian(&self, x: &SVector<f64, 1>) -> SMatrix<f64, 1, 1> {
        SMatrix::<f64, 1, 1>::new(self.barrier.second_derivative(x[0], self.dhat))
    }
}
