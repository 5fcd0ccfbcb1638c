//! The tangent basis of a point-point contact, in 3D and 2D.

use nalgebra::{Matrix2, SMatrix, Vector2, Vector3};

use super::frames::{cross_matrix, is_degenerate, normalized, normalized_jacobian};
use crate::scalar::{Scalar, constant, re};

/// An orthonormal basis `[t0, t1]` (3x2) of the plane orthogonal to $d = p_1 - p_0$:
/// $t_0 = c / \lVert c \rVert$, $t_1 = (d \times c) / \lVert d \times c \rVert$ with
/// $c = e_x \times d$, or $c = e_y \times d$ when that is longer (IPC Toolkit's choice).
/// Coincident points give `[e_x, e_y]`.
pub fn point_point_tangent_basis<D: Scalar>(p0: &Vector3<D>, p1: &Vector3<D>) -> SMatrix<D, 3, 2> {
    let d = p1 - p0;
    if is_degenerate(re(d.dot(&d)), 0.0) {
        return SMatrix::from_fn(|i, j| constant(if i == j { 1.0 } else { 0.0 }));
    }
    let (c, _) = axis_cross(&d);
    let t1 = d.cross(&c);
    SMatrix::from_columns(&[normalized(&c), normalized(&t1)])
}

/// $c = e_x \times d$ or $e_y \times d$, whichever is longer, and whether it is the first.
fn axis_cross<D: Scalar>(d: &Vector3<D>) -> (Vector3<D>, bool) {
    let zero = constant::<D>(0.0);
    let cross_x = Vector3::new(zero, -d[2], d[1]);
    let cross_y = Vector3::new(d[2], zero, -d[0]);
    if re(cross_x.dot(&cross_x)) > re(cross_y.dot(&cross_y)) { (cross_x, true) } else { (cross_y, false) }
}

/// $\partial\, \mathrm{vec}(T) / \partial (p_0, p_1)$ of [`point_point_tangent_basis`] (6x6;
/// rows are $t_0$ then $t_1$, columns $p_0$ then $p_1$).
pub fn point_point_tangent_basis_jacobian(p0: &Vector3<f64>, p1: &Vector3<f64>) -> SMatrix<f64, 6, 6> {
    let d = p1 - p0;
    let mut jacobian = SMatrix::<f64, 6, 6>::zeros();
    if is_degenerate(d.dot(&d), 0.0) {
        return jacobian;
    }
    let (c, along_x) = axis_cross(&d);
    // c = [axis]x d, so dc = [axis]x dd; d(d x c) = [d]x dc - [c]x dd.
    let axis = if along_x { Vector3::x() } else { Vector3::y() };
    let dc = cross_matrix(&axis);
    let dt1 = cross_matrix(&d) * dc - cross_matrix(&c);
    let j0 = normalized_jacobian(&c) * dc;
    let j1 = normalized_jacobian(&d.cross(&c)) * dt1;
    // dd/dp0 = -I, dd/dp1 = I.
    for (block, sign) in [(0, -1.0), (1, 1.0)] {
        jacobian.fixed_view_mut::<3, 3>(0, 3 * block).copy_from(&(sign * j0));
        jacobian.fixed_view_mut::<3, 3>(3, 3 * block).copy_from(&(sign * j1));
    }
    jacobian
}

/// The unit tangent (2x1) of a 2D point-point contact: $(-d_y, d_x) / \lVert d \rVert$,
/// $d = p_1 - p_0$; coincident points give $e_x$.
pub fn point_point_tangent_basis_2d<D: Scalar>(p0: &Vector2<D>, p1: &Vector2<D>) -> SMatrix<D, 2, 1> {
    let d = p1 - p0;
    if is_degenerate(re(d.dot(&d)), 0.0) {
        return SMatrix::from_column_slice(&[constant(1.0), constant(0.0)]);
    }
    normalized(&Vector2::new(-d[1], d[0]))
}

/// $\partial\, \mathrm{vec}(T) / \partial (p_0, p_1)$ of [`point_point_tangent_basis_2d`] (2x4).
pub fn point_point_tangent_basis_2d_jacobian(p0: &Vector2<f64>, p1: &Vector2<f64>) -> SMatrix<f64, 2, 4> {
    let d = p1 - p0;
    let mut jacobian = SMatrix::<f64, 2, 4>::zeros();
    if is_degenerate(d.dot(&d), 0.0) {
        return jacobian;
    }
    let rotation = Matrix2::new(0.0, -1.0, 1.0, 0.0);
    let j = normalized_jacobian(&(rotation * d)) * rotation;
    jacobian.fixed_view_mut::<2, 2>(0, 0).copy_from(&(-j));
    jacobian.fixed_view_mut::<2, 2>(0, 2).copy_from(&j);
    jacobian
}
