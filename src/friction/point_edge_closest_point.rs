//! The closest point of an edge's line to a point, as the edge coordinate.

use nalgebra::SVector;

use crate::scalar::{Scalar, constant, re};

/// The coordinate $\alpha = (p - e_0) \cdot e / (e \cdot e)$, $e = e_1 - e_0$, of the point
/// $e_0 + \alpha e$ of the edge's line closest to `p` (not clamped to [0, 1]); 0 for a
/// zero-length edge. In 2D or 3D.
pub fn point_edge_closest_point<D: Scalar, const DIM: usize>(
    p: &SVector<D, DIM>,
    e0: &SVector<D, DIM>,
    e1: &SVector<D, DIM>,
) -> D {
    let e = e1 - e0;
    let e_squared = e.dot(&e);
    if re(e_squared) == 0.0 {
        return constant(0.0);
    }
    (p - e0).dot(&e) / e_squared
}

/// $\nabla \alpha$ of [`point_edge_closest_point`] with respect to $(p, e_0, e_1)$, `N = 3 DIM`
/// entries: $e / (e \cdot e)$ along $p$, $(q - 2 \alpha e) / (e \cdot e)$ along $e_1$ with
/// $q = p - e_0$, and minus their sum along $e_0$ (translation invariance).
pub fn point_edge_closest_point_jacobian<const DIM: usize, const N: usize>(
    p: &SVector<f64, DIM>,
    e0: &SVector<f64, DIM>,
    e1: &SVector<f64, DIM>,
) -> SVector<f64, N> {
    assert_eq!(N, 3 * DIM, "the gradient has 3 DIM entries");
    let mut gradient = SVector::<f64, N>::zeros();
    let e = e1 - e0;
    let e_squared = e.dot(&e);
    if e_squared == 0.0 {
        return gradient;
    }
    let q = p - e0;
    let alpha = q.dot(&e) / e_squared;
    let along_p = e / e_squared;
    let along_e1 = (q - 2.0 * alpha * e) / e_squared;
    for i in 0..DIM {
        gradient[i] = along_p[i];
        gradient[DIM + i] = -along_p[i] - along_e1[i];
        gradient[2 * DIM + i] = along_e1[i];
    }
    gradient
}
