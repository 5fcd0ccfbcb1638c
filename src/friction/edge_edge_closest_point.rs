//! The closest points of two edges' lines, as the two edge coordinates.

use nalgebra::{SMatrix, Vector2, Vector3};

use super::point_edge_closest_point::{point_edge_closest_point, point_edge_closest_point_jacobian};
use crate::scalar::{Scalar, constant, re};

/// The coordinates $(\alpha, \beta)$ of the closest points $e_{a0} + \alpha a$ and
/// $e_{b0} + \beta b$ of the two edges' lines ($a = e_{a1} - e_{a0}$, $b = e_{b1} - e_{b0}$),
/// solving $a \cdot d = b \cdot d = 0$ for $d = e_{a0} + \alpha a - e_{b0} - \beta b$ (not
/// clamped). Parallel lines have no unique pair: $\alpha = 0$ and $\beta$ the
/// [`point_edge_closest_point`] of `ea0` on edge b.
pub fn edge_edge_closest_point<D: Scalar>(
    ea0: &Vector3<D>,
    ea1: &Vector3<D>,
    eb0: &Vector3<D>,
    eb1: &Vector3<D>,
) -> Vector2<D> {
    let (a, b, r) = (ea1 - ea0, eb1 - eb0, eb0 - ea0);
    let (aa, ab, bb) = (a.dot(&a), a.dot(&b), b.dot(&b));
    // [a.a, -a.b; a.b, -b.b] (alpha, beta) = (a.r, b.r); its determinant is -|a x b|^2.
    let determinant = ab * ab - aa * bb;
    if is_parallel(re(determinant), re(aa) * re(bb)) {
        return Vector2::new(constant(0.0), point_edge_closest_point(ea0, eb0, eb1));
    }
    let (ar, br) = (a.dot(&r), b.dot(&r));
    Vector2::new((ab * br - bb * ar) / determinant, (aa * br - ab * ar) / determinant)
}

fn is_parallel(determinant: f64, scale: f64) -> bool {
    !(determinant.abs() > 1e-24 * scale)
}

/// $\partial (\alpha, \beta) / \partial (e_{a0}, e_{a1}, e_{b0}, e_{b1})$ of
/// [`edge_edge_closest_point`] (2x12): the quotient rule on Cramer's rule
/// $\alpha = ((a \cdot b)(b \cdot r) - (b \cdot b)(a \cdot r)) / \det$,
/// $\beta = ((a \cdot a)(b \cdot r) - (a \cdot b)(a \cdot r)) / \det$,
/// $\det = (a \cdot b)^2 - (a \cdot a)(b \cdot b)$, $r = e_{b0} - e_{a0}$.
pub fn edge_edge_closest_point_jacobian(
    ea0: &Vector3<f64>,
    ea1: &Vector3<f64>,
    eb0: &Vector3<f64>,
    eb1: &Vector3<f64>,
) -> SMatrix<f64, 2, 12> {
    let (a, b, r) = (ea1 - ea0, eb1 - eb0, eb0 - ea0);
    let (aa, ab, bb) = (a.dot(&a), a.dot(&b), b.dot(&b));
    let determinant = ab * ab - aa * bb;
    let mut jacobian = SMatrix::<f64, 2, 12>::zeros();
    if is_parallel(determinant, aa * bb) {
        let beta = point_edge_closest_point_jacobian::<3, 9>(ea0, eb0, eb1);
        for i in 0..3 {
            jacobian[(1, i)] = beta[i];
            jacobian[(1, 6 + i)] = beta[3 + i];
            jacobian[(1, 9 + i)] = beta[6 + i];
        }
        return jacobian;
    }
    let (ar, br) = (a.dot(&r), b.dot(&r));
    let alpha = (ab * br - bb * ar) / determinant;
    let beta = (aa * br - ab * ar) / determinant;
    // Gradients along (a, b, r) of the numerators, minus the coordinate times the
    // determinant's.
    let det_a = 2.0 * (ab * b - bb * a);
    let det_b = 2.0 * (ab * a - aa * b);
    let alpha_blocks =
        [(br * b - bb * r) - alpha * det_a, (br * a + ab * r - 2.0 * ar * b) - alpha * det_b, ab * b - bb * a];
    let beta_blocks =
        [(2.0 * br * a - ar * b - ab * r) - beta * det_a, (aa * r - ar * a) - beta * det_b, aa * b - ab * a];
    // a = ea1 - ea0, b = eb1 - eb0, r = eb0 - ea0.
    for (row, blocks) in [(0, alpha_blocks), (1, beta_blocks)] {
        let [ga, gb, gr] = blocks.map(|g| g / determinant);
        for i in 0..3 {
            jacobian[(row, i)] = -ga[i] - gr[i];
            jacobian[(row, 3 + i)] = ga[i];
            jacobian[(row, 6 + i)] = gr[i] - gb[i];
            jacobian[(row, 9 + i)] = gb[i];
        }
    }
    jacobian
}
