//! The closest point of a triangle's plane to a point, as barycentric-like coordinates.

use nalgebra::{SMatrix, Vector2, Vector3};

use super::point_edge_closest_point::{point_edge_closest_point, point_edge_closest_point_jacobian};
use crate::scalar::{Scalar, constant, re};

/// The coordinates $(\beta, \gamma)$ of the point $t_0 + \beta e_0 + \gamma e_1$ of the
/// triangle's plane closest to `p` ($e_0 = t_1 - t_0$, $e_1 = t_2 - t_0$): the solution of
/// $[e_0 \cdot e_0, e_0 \cdot e_1; e_0 \cdot e_1, e_1 \cdot e_1] (\beta, \gamma) = (e_0 \cdot q,
/// e_1 \cdot q)$, $q = p - t_0$ (not clamped). A zero-area triangle gives $\gamma = 0$ and
/// $\beta$ the [`point_edge_closest_point`] of `p` on $(t_0, t_1)$.
pub fn point_triangle_closest_point<D: Scalar>(
    p: &Vector3<D>,
    t0: &Vector3<D>,
    t1: &Vector3<D>,
    t2: &Vector3<D>,
) -> Vector2<D> {
    let (e0, e1, q) = (t1 - t0, t2 - t0, p - t0);
    let (a00, a01, a11) = (e0.dot(&e0), e0.dot(&e1), e1.dot(&e1));
    let determinant = a00 * a11 - a01 * a01;
    if is_flat(re(determinant), re(a00) * re(a11)) {
        return Vector2::new(point_edge_closest_point(p, t0, t1), constant(0.0));
    }
    let (b0, b1) = (e0.dot(&q), e1.dot(&q));
    Vector2::new((a11 * b0 - a01 * b1) / determinant, (a00 * b1 - a01 * b0) / determinant)
}

fn is_flat(determinant: f64, scale: f64) -> bool {
    !(determinant > 1e-24 * scale)
}

/// $\partial (\beta, \gamma) / \partial (p, t_0, t_1, t_2)$ of [`point_triangle_closest_point`]
/// (2x12): the quotient rule on Cramer's rule $\beta = (a_{11} b_0 - a_{01} b_1) / \det$,
/// $\gamma = (a_{00} b_1 - a_{01} b_0) / \det$, $\det = a_{00} a_{11} - a_{01}^2$ (the residual
/// form of implicit differentiation loses digits on slivers).
pub fn point_triangle_closest_point_jacobian(
    p: &Vector3<f64>,
    t0: &Vector3<f64>,
    t1: &Vector3<f64>,
    t2: &Vector3<f64>,
) -> SMatrix<f64, 2, 12> {
    let (e0, e1, q) = (t1 - t0, t2 - t0, p - t0);
    let (a00, a01, a11) = (e0.dot(&e0), e0.dot(&e1), e1.dot(&e1));
    let determinant = a00 * a11 - a01 * a01;
    let mut jacobian = SMatrix::<f64, 2, 12>::zeros();
    if is_flat(determinant, a00 * a11) {
        let beta = point_edge_closest_point_jacobian::<3, 9>(p, t0, t1);
        for i in 0..9 {
            jacobian[(0, i)] = beta[i];
        }
        return jacobian;
    }
    let (b0, b1) = (e0.dot(&q), e1.dot(&q));
    let beta = (a11 * b0 - a01 * b1) / determinant;
    let gamma = (a00 * b1 - a01 * b0) / determinant;
    // Gradients of the numerators and the determinant along (q, e0, e1).
    let det_e0 = 2.0 * (a11 * e0 - a01 * e1);
    let det_e1 = 2.0 * (a00 * e1 - a01 * e0);
    let beta_blocks =
        [a11 * e0 - a01 * e1, (a11 * q - b1 * e1) - beta * det_e0, (2.0 * b0 * e1 - b1 * e0 - a01 * q) - beta * det_e1];
    let gamma_blocks = [
        a00 * e1 - a01 * e0,
        (2.0 * b1 * e0 - b0 * e1 - a01 * q) - gamma * det_e0,
        (a00 * q - b0 * e0) - gamma * det_e1,
    ];
    // q = p - t0, e0 = t1 - t0, e1 = t2 - t0: blocks p, t1, t2; t0 is minus their sum.
    for (row, blocks) in [(0, beta_blocks), (1, gamma_blocks)] {
        let blocks = blocks.map(|g| g / determinant);
        for i in 0..3 {
            jacobian[(row, i)] = blocks[0][i];
            jacobian[(row, 6 + i)] = blocks[1][i];
            jacobian[(row, 9 + i)] = blocks[2][i];
            jacobian[(row, 3 + i)] = -(blocks[0][i] + blocks[1][i] + blocks[2][i]);
        }
    }
    jacobian
}
