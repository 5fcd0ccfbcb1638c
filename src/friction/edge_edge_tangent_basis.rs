//! The tangent basis of an edge-edge contact.

use nalgebra::{SMatrix, Vector3};

use super::frames::{cross_matrix, is_degenerate, normalized, normalized_jacobian};
use super::point_edge_tangent_basis::{point_edge_tangent_basis, point_edge_tangent_basis_jacobian};
use crate::scalar::{Scalar, re};

/// An orthonormal basis `[t0, t1]` (3x2) of the plane of both edge directions:
/// $t_0 = a / \lVert a \rVert$, $t_1 = (n \times a) / \lVert n \times a \rVert$ with
/// $a = e_{a1} - e_{a0}$, $b = e_{b1} - e_{b0}$, $n = a \times b$.
///
/// Parallel edges (no such plane) fall back to [`point_edge_tangent_basis`]`(eb0, ea0, ea1)`,
/// whose plane contains $a$ and is orthogonal to the edges' offset.
pub fn edge_edge_tangent_basis<D: Scalar>(
    ea0: &Vector3<D>,
    ea1: &Vector3<D>,
    eb0: &Vector3<D>,
    eb1: &Vector3<D>,
) -> SMatrix<D, 3, 2> {
    let (a, b) = (ea1 - ea0, eb1 - eb0);
    let n = a.cross(&b);
    if is_degenerate(re(n.dot(&n)), re(a.dot(&a)) * re(b.dot(&b))) {
        return point_edge_tangent_basis(eb0, ea0, ea1);
    }
    SMatrix::from_columns(&[normalized(&a), normalized(&n.cross(&a))])
}

/// $\partial\, \mathrm{vec}(T) / \partial (e_{a0}, e_{a1}, e_{b0}, e_{b1})$ of
/// [`edge_edge_tangent_basis`] (6x12; rows are $t_0$ then $t_1$).
pub fn edge_edge_tangent_basis_jacobian(
    ea0: &Vector3<f64>,
    ea1: &Vector3<f64>,
    eb0: &Vector3<f64>,
    eb1: &Vector3<f64>,
) -> SMatrix<f64, 6, 12> {
    let (a, b) = (ea1 - ea0, eb1 - eb0);
    let n = a.cross(&b);
    let mut jacobian = SMatrix::<f64, 6, 12>::zeros();
    if is_degenerate(n.dot(&n), a.dot(&a) * b.dot(&b)) {
        let pe = point_edge_tangent_basis_jacobian(eb0, ea0, ea1);
        // (p, e0, e1) = (eb0, ea0, ea1).
        for (from, to) in [(0, 2), (1, 0), (2, 1)] {
            jacobian.fixed_view_mut::<6, 3>(0, 3 * to).copy_from(&pe.fixed_view::<6, 3>(0, 3 * from));
        }
        return jacobian;
    }
    let m = n.cross(&a);
    let (ja, jm) = (normalized_jacobian(&a), normalized_jacobian(&m));
    let (ca, cb, cn) = (cross_matrix(&a), cross_matrix(&b), cross_matrix(&n));
    // dn = [a]x db - [b]x da; dm = [n]x da - [a]x dn.
    let dm_da = cn + ca * cb;
    let dm_db = -(ca * ca);
    for (block, sign) in [(0, -1.0), (1, 1.0)] {
        jacobian.fixed_view_mut::<3, 3>(0, 3 * block).copy_from(&(sign * ja));
        jacobian.fixed_view_mut::<3, 3>(3, 3 * block).copy_from(&(sign * jm * dm_da));
        jacobian.fixed_view_mut::<3, 3>(3, 3 * (block + 2)).copy_from(&(sign * jm * dm_db));
    }
    jacobian
}
