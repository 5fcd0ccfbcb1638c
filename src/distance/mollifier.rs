use nalgebra::{SMatrix, SVector};

use crate::scalar::{Energy, Handwritten, Scalar, re};

/// The edge-edge mollifier $m(x) = (2 - x / \epsilon_x)(x / \epsilon_x)$ for
/// $x < \epsilon_x$, 1 beyond: a $C^1$ ramp from 0 to 1 that switches parallel edge pairs off.
#[inline(always)]
pub fn mollifier<D: Scalar>(x: D, eps_x: f64) -> D {
    if re(x) < eps_x {
        let r = x / eps_x;
        (-r + 2.0) * r
    } else {
        D::one()
    }
}

/// $m'(x) = 2/\epsilon_x - 2x/\epsilon_x^2$ for $x < \epsilon_x$, 0 beyond.
pub fn mollifier_derivative(x: f64, eps_x: f64) -> f64 {
    if x < eps_x { 2.0 * (eps_x - x) / (eps_x * eps_x) } else { 0.0 }
}

/// $m''(x) = -2/\epsilon_x^2$ for $x < \epsilon_x$, 0 beyond.
pub fn mollifier_second_derivative(x: f64, eps_x: f64) -> f64 {
    if x < eps_x { -2.0 / (eps_x * eps_x) } else { 0.0 }
}

/// [`mollifier`] as a one-dof energy of $x$, with threshold `eps_x`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mollifier {
    /// The threshold $\epsilon_x$ at which the mollifier reaches 1.
    pub eps_x: f64,
}

impl Energy<1> for Mollifier {
    fn value<D: Scalar>(&self, x: &SVector<D, 1>) -> D {
        mollifier(x[0], self.eps_x)
    }
}

impl Handwritten<1> for Mollifier {
    fn gradient(&self, x: &SVector<f64, 1>) -> SVector<f64, 1> {
        SVector::<f64, 1>::new(mollifier_derivative(x[0], self.eps_x))
    }

    fn hessian(&self, x: &SVector<f64, 1>) -> SMatrix<f64, 1, 1> {
        SMatrix::<f64, 1, 1>::new(mollifier_second_derivative(x[0], self.eps_x))
    }
}
