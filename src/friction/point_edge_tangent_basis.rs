//! The tangent basis of a point-edge contact, in 3D and 2D.

use nalgebra::{SMatrix, Vector2, Vector3};

use super::frames::{cross_matrix, is_degenerate, normalized, normalized_jacobian};
use super::point_point_tangent_basis::{
    point_point_tangent_basis, point_point_tangent_basis_2d, point_point_tangent_basis_2d_jacobian,
    point_point_tangent_basis_jacobian,
};
use crate::scalar::{Scalar, re};

/// An orthonormal basis `[t0, t1]` (3x2) of the plane containing the edge direction and
/// orthogonal to the point's offset from the edge: $t_0 = e / \lVert e \rVert$,
/// $t_1 = m / \lVert m \rVert$, $e = e_1 - e_0$, $m = e \times (p - e_0)$.
///
/// A zero-length edge falls back to [`point_point_tangent_basis`]`(p, e0)`; a point on the
/// edge's line keeps $t_0$ and takes $t_1$ = the first column of
/// [`point_point_tangent_basis`]`(e0, e1)` (orthogonal to the edge).
pub fn point_edge_tangent_basis<D: Scalar>(p: &Vector3<D>, e0: &Vector3<D>, e1: &Vector3<D>) -> SMatrix<D, 3, 2> {
    let e = e1 - e0;
    let e_squared = re(e.dot(&e));
    if is_degenerate(e_squared, 0.0) {
        return point_point_tangent_basis(p, e0);
    }
    let q = p - e0;
    let m = e.cross(&q);
    let t1 = if is_degenerate(re(m.dot(&m)), e_squared * re(q.dot(&q))) {
        point_point_tangent_basis(e0, e1).column(0).into_owned()
    } else {
        normalized(&m)
    };
    SMatrix::from_columns(&[normalized(&e), t1])
}

/// $\partial\, \mathrm{vec}(T) / \partial (p, e_0, e_1)$ of [`point_edge_tangent_basis`]
/// (6x9; rows are $t_0$ then $t_1$).
pub fn point_edge_tangent_basis_jacobian(p: &Vector3<f64>, e0: &Vector3<f64>, e1: &Vector3<f64>) -> SMatrix<f64, 6, 9> {
    let e = e1 - e0;
    let mut jacobian = SMatrix::<f64, 6, 9>::zeros();
    if is_degenerate(e.dot(&e), 0.0) {
        let pp = point_point_tangent_basis_jacobian(p, e0);
        jacobian.fixed_view_mut::<6, 6>(0, 0).copy_from(&pp);
        return jacobian;
    }
    let j0 = normalized_jacobian(&e);
    // de/de0 = -I, de/de1 = I.
    jacobian.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-j0));
    jacobian.fixed_view_mut::<3, 3>(0, 6).copy_from(&j0);
    let q = p - e0;
    let m = e.cross(&q);
    if is_degenerate(m.dot(&m), e.dot(&e) * q.dot(&q)) {
        let pp = point_point_tangent_basis_jacobian(e0, e1);
        jacobian.fixed_view_mut::<3, 6>(3, 3).copy_from(&pp.fixed_view::<3, 6>(0, 0));
        return jacobian;
    }
    // dm = [e]x dq - [q]x de, with dq = dp - de0 and de = de1 - de0.
    let jm = normalized_jacobian(&m);
    let (ce, cq) = (cross_matrix(&e), cross_matrix(&q));
    jacobian.fixed_view_mut::<3, 3>(3, 0).copy_from(&(jm * ce));
    jacobian.fixed_view_mut::<3, 3>(3, 3).copy_from(&(jm * (cq - ce)));
    jacobian.fixed_view_mut::<3, 3>(3, 6).copy_from(&(jm * (-cq)));
    jacobian
}

/// The unit tangent (2x1) of a 2D point-edge contact: $e / \lVert e \rVert$, $e = e_1 - e_0$;
/// a zero-length edge falls back to [`point_point_tangent_basis_2d`]`(p, e0)`.
pub fn point_edge_tangent_basis_2d<D: Scalar>(p: &Vector2<D>, e0: &Vector2<D>, e1: &Vector2<D>) -> SMatrix<D, 2, 1> {
    let e = e1 - e0;
    if is_degenerate(re(e.dot(&e)), 0.0) {
        return point_point_tangent_basis_2d(p, e0);
    }
    normalized(&e)
}

/// $\partial\, \mathrm{vec}(T) / \partial (p, e_0, e_1)$ of [`point_edge_tangent_basis_2d`] (2x6).
pub fn point_edge_tangent_basis_2d_jacobian(
    p: &Vector2<f64>,
    e0: &Vector2<f64>,
    e1: &Vector2<f64>,
) -> SMatrix<f64, 2, 6> {
    let e = e1 - e0;
    let mut jacobian = SMatrix::<f64, 2, 6>::zeros();
    if is_degenerate(e.dot(&e), 0.0) {
        jacobian.fixed_view_mut::<2, 4>(0, 0).copy_from(&point_point_tangent_basis_2d_jacobian(p, e0));
        return jacobian;
    }
    let j = normalized_jacobian(&e);
    jacobian.fixed_view_mut::<2, 2>(0, 2).copy_from(&(-j));
    jacobian.fixed_view_mut::<2, 2>(0, 4).copy_from(&j);
    jacobian
}
