//! The tangent basis of a point-triangle contact.

use nalgebra::{SMatrix, Vector3};

use super::frames::{cross_matrix, is_degenerate, normalized, normalized_jacobian};
use super::point_edge_tangent_basis::{point_edge_tangent_basis, point_edge_tangent_basis_jacobian};
use crate::scalar::{Scalar, re};

/// An orthonormal basis `[t0, t1]` (3x2) of the triangle's plane: $t_0 = e_0 / \lVert e_0
/// \rVert$, $t_1 = (n \times e_0) / \lVert n \times e_0 \rVert$ with $e_0 = t_1 - t_0$,
/// $n = e_0 \times (t_2 - t_0)$.
///
/// A zero-area triangle falls back to [`point_edge_tangent_basis`] of the point and the
/// triangle's longest edge.
pub fn point_triangle_tangent_basis<D: Scalar>(
    p: &Vector3<D>,
    t0: &Vector3<D>,
    t1: &Vector3<D>,
    t2: &Vector3<D>,
) -> SMatrix<D, 3, 2> {
    let (e0, e1) = (t1 - t0, t2 - t0);
    let n = e0.cross(&e1);
    if is_degenerate(re(n.dot(&n)), re(e0.dot(&e0)) * re(e1.dot(&e1))) {
        let t = [t0, t1, t2];
        let [i, j] = longest_edge(&[t0.map(re), t1.map(re), t2.map(re)]);
        return point_edge_tangent_basis(p, t[i], t[j]);
    }
    SMatrix::from_columns(&[normalized(&e0), normalized(&n.cross(&e0))])
}

/// The vertex pair of the longest edge of a triangle.
fn longest_edge(t: &[Vector3<f64>; 3]) -> [usize; 2] {
    let pairs = [[0, 1], [1, 2], [2, 0]];
    let length = |[i, j]: [usize; 2]| (t[j] - t[i]).norm_squared();
    pairs.into_iter().fold(pairs[0], |best, pair| if length(pair) > length(best) { pair } else { best })
}

/// $\partial\, \mathrm{vec}(T) / \partial (p, t_0, t_1, t_2)$ of
/// [`point_triangle_tangent_basis`] (6x12; rows are $t_0$ then $t_1$).
pub fn point_triangle_tangent_basis_jacobian(
    p: &Vector3<f64>,
    t0: &Vector3<f64>,
    t1: &Vector3<f64>,
    t2: &Vector3<f64>,
) -> SMatrix<f64, 6, 12> {
    let (e0, e1) = (t1 - t0, t2 - t0);
    let n = e0.cross(&e1);
    let mut jacobian = SMatrix::<f64, 6, 12>::zeros();
    if is_degenerate(n.dot(&n), e0.dot(&e0) * e1.dot(&e1)) {
        let t = [t0, t1, t2];
        let [i, j] = longest_edge(&[*t0, *t1, *t2]);
        let pe = point_edge_tangent_basis_jacobian(p, t[i], t[j]);
        // (p, e0, e1) = (p, t_i, t_j): blocks 0, 1 + i, 1 + j.
        for (from, to) in [(0, 0), (1, 1 + i), (2, 1 + j)] {
            jacobian.fixed_view_mut::<6, 3>(0, 3 * to).copy_from(&pe.fixed_view::<6, 3>(0, 3 * from));
        }
        return jacobian;
    }
    let m = n.cross(&e0);
    let (j0, jm) = (normalized_jacobian(&e0), normalized_jacobian(&m));
    let (c0, c1, cn) = (cross_matrix(&e0), cross_matrix(&e1), cross_matrix(&n));
    // dn = [e0]x de1 - [e1]x de0; dm = [n]x de0 - [e0]x dn.
    let dm_de0 = cn + c0 * c1;
    let dm_de1 = -(c0 * c0);
    // de0/dt1 = I, de1/dt2 = I, both -I along t0.
    jacobian.fixed_view_mut::<3, 3>(0, 6).copy_from(&j0);
    jacobian.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-j0));
    jacobian.fixed_view_mut::<3, 3>(3, 6).copy_from(&(jm * dm_de0));
    jacobian.fixed_view_mut::<3, 3>(3, 9).copy_from(&(jm * dm_de1));
    jacobian.fixed_view_mut::<3, 3>(3, 3).copy_from(&(-(jm * (dm_de0 + dm_de1))));
    jacobian
}
