use nalgebra::{SMatrix, SVector, Vector3};

use crate::scalar::Scalar;

use super::edge_edge_cross_squarednorm::{
    edge_edge_cross_squarednorm, edge_edge_cross_squarednorm_gradient, edge_edge_cross_squarednorm_hessian,
};
use super::mollifier::{mollifier, mollifier_derivative, mollifier_second_derivative};
use super::stencil::impl_stencil_energy;

/// The mollifier threshold $\epsilon_x = 10^{-3} |e_{a1} - e_{a0}|^2 |e_{b1} - e_{b0}|^2$ of
/// an edge pair, from its rest positions.
pub fn edge_edge_mollifier_threshold(
    ea0_rest: &Vector3<f64>,
    ea1_rest: &Vector3<f64>,
    eb0_rest: &Vector3<f64>,
    eb1_rest: &Vector3<f64>,
) -> f64 {
    1e-3 * (ea1_rest - ea0_rest).norm_squared() * (eb1_rest - eb0_rest).norm_squared()
}

/// $m(x, \epsilon_x)$ with $x = |(e_{a1} - e_{a0}) \times (e_{b1} - e_{b0})|^2$: the
/// [`mollifier`] of the edge pair's [`edge_edge_cross_squarednorm`].
#[inline(always)]
pub fn edge_edge_mollifier<D: Scalar>(
    ea0: &SVector<D, 3>,
    ea1: &SVector<D, 3>,
    eb0: &SVector<D, 3>,
    eb1: &SVector<D, 3>,
    eps_x: f64,
) -> D {
    mollifier(edge_edge_cross_squarednorm(ea0, ea1, eb0, eb1), eps_x)
}

/// Gradient of [`edge_edge_mollifier`]: $m'(x) \nabla x$ (zero once $x \ge \epsilon_x$).
#[inline(always)]
pub fn edge_edge_mollifier_gradient(
    ea0: &Vector3<f64>,
    ea1: &Vector3<f64>,
    eb0: &Vector3<f64>,
    eb1: &Vector3<f64>,
    eps_x: f64,
) -> SVector<f64, 12> {
    let x = edge_edge_cross_squarednorm(ea0, ea1, eb0, eb1);
    if x >= eps_x {
        return SVector::zeros();
    }
    mollifier_derivative(x, eps_x) * edge_edge_cross_squarednorm_gradient(ea0, ea1, eb0, eb1)
}

/// Hessian of [`edge_edge_mollifier`]: $m''(x) \nabla x \nabla x^T + m'(x) \nabla^2 x$.
pub fn edge_edge_mollifier_hessian(
    ea0: &Vector3<f64>,
    ea1: &Vector3<f64>,
    eb0: &Vector3<f64>,
    eb1: &Vector3<f64>,
    eps_x: f64,
) -> SMatrix<f64, 12, 12> {
    let x = edge_edge_cross_squarednorm(ea0, ea1, eb0, eb1);
    if x >= eps_x {
        return SMatrix::zeros();
    }
    let grad = edge_edge_cross_squarednorm_gradient(ea0, ea1, eb0, eb1);
    let hess = edge_edge_cross_squarednorm_hessian(ea0, ea1, eb0, eb1);
    mollifier_second_derivative(x, eps_x) * grad * grad.transpose() + mollifier_derivative(x, eps_x) * hess
}

/// [`edge_edge_mollifier`] as an energy of the flattened (ea0, ea1, eb0, eb1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EdgeEdgeMollifier {
    /// The threshold $\epsilon_x$, usually [`edge_edge_mollifier_threshold`] of the rest pose.
    pub eps_x: f64,
}

impl_stencil_energy!(
    EdgeEdgeMollifier,
    dim = 3,
    n = 12,
    vertices = [0, 1, 2, 3],
    edge_edge_mollifier,
    edge_edge_mollifier_gradient,
    edge_edge_mollifier_hessian,
    self.eps_x
);
