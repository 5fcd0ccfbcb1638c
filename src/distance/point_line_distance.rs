//! Squared distance between a point and the infinite line through two points, in 2D or 3D.

use nalgebra::{SMatrix, SVector};

use super::point_point_distance::{add_point_point_gradient, add_point_point_hessian, point_point_distance};
use super::stencil::{add_relative_gradient_blocks, add_relative_hessian_blocks, impl_stencil_energy};
use crate::scalar::{Scalar, re};

/// Squared distance between the point `p` and the line through `e0` and `e1`:
/// $d = \lVert (p - e_0) \times (e_1 - e_0) \rVert^2 / \lVert e_1 - e_0 \rVert^2$
/// (in 2D the cross product is the scalar $r_x e_y - r_y e_x$).
///
/// A zero-length edge (`e0 == e1`) has no line; the distance is then the point-point
/// distance to `e0`.
#[inline(always)]
pub fn point_line_distance<D: Scalar, const DIM: usize>(
    p: &SVector<D, DIM>,
    e0: &SVector<D, DIM>,
    e1: &SVector<D, DIM>,
) -> D {
    const { assert!(DIM == 2 || DIM == 3, "point_line_distance is defined in 2D and 3D") };
    let e = e1 - e0;
    let e_squared = e.dot(&e);
    if re(e_squared) == 0.0 {
        return point_point_distance(p, e0);
    }
    let r = p - e0;
    let cross_squared = if DIM == 2 {
        let c = r[0] * e[1] - r[1] * e[0];
        c * c
    } else {
        let c0 = r[1] * e[2] - r[2] * e[1];
        let c1 = r[2] * e[0] - r[0] * e[2];
        let c2 = r[0] * e[1] - r[1] * e[0];
        c0 * c0 + c1 * c1 + c2 * c2
    };
    cross_squared / e_squared
}

/// Gradient of [`point_line_distance`] with respect to `(p, e0, e1)`; `N` must be `3 * DIM`.
#[inline(always)]
pub fn point_line_distance_gradient<const DIM: usize, const N: usize>(
    p: &SVector<f64, DIM>,
    e0: &SVector<f64, DIM>,
    e1: &SVector<f64, DIM>,
) -> SVector<f64, N> {
    const { assert!(N == 3 * DIM, "a point-line stencil has 3 * DIM entries") };
    let mut gradient = SVector::zeros();
    add_point_line_gradient(&mut gradient, p, e0, e1, [0, 1, 2]);
    gradient
}

/// Hessian of [`point_line_distance`] with respect to `(p, e0, e1)`; `N` must be `3 * DIM`.
pub fn point_line_distance_hessian<const DIM: usize, const N: usize>(
    p: &SVector<f64, DIM>,
    e0: &SVector<f64, DIM>,
    e1: &SVector<f64, DIM>,
) -> SMatrix<f64, N, N> {
    const { assert!(N == 3 * DIM, "a point-line stencil has 3 * DIM entries") };
    let mut hessian = SMatrix::zeros();
    add_point_line_hessian(&mut hessian, p, e0, e1, [0, 1, 2]);
    hessian
}

// The derivatives use the closest-point form: with r = p - e0, e = e1 - e0,
// t = r·e / |e|² and q = r - t e, the distance is d = |q|² = min_s |r - s e|².
// By the envelope theorem ∂d/∂r = 2q and ∂d/∂e = -2t q, and the Hessian of the minimum is
// f_xx - f_xt f_tt⁻¹ f_tx with f(r, e, s) = |r - s e|²:
//   [[2I, -2tI], [-2tI, 2t²I]] - (2/|e|²) g gᵀ,  g = (e, q - t e).

/// Adds the point-line gradient at stencil vertices `vertices = [p, e0, e1]`.
#[inline(always)]
pub(crate) fn add_point_line_gradient<const DIM: usize, const N: usize>(
    out: &mut SVector<f64, N>,
    p: &SVector<f64, DIM>,
    e0: &SVector<f64, DIM>,
    e1: &SVector<f64, DIM>,
    vertices: [usize; 3],
) {
    let e = e1 - e0;
    let e_squared = e.dot(&e);
    if e_squared == 0.0 {
        return add_point_point_gradient(out, p, e0, [vertices[0], vertices[1]]);
    }
    let r = p - e0;
    let t = r.dot(&e) / e_squared;
    let q = r - t * e;
    let blocks = [2.0 * q, -2.0 * t * q];
    add_relative_gradient_blocks(out, &blocks, vertices[1], &[vertices[0], vertices[2]]);
}

/// Adds the point-line Hessian at stencil vertices `vertices = [p, e0, e1]`.
pub(crate) fn add_point_line_hessian<const DIM: usize, const N: usize>(
    out: &mut SMatrix<f64, N, N>,
    p: &SVector<f64, DIM>,
    e0: &SVector<f64, DIM>,
    e1: &SVector<f64, DIM>,
    vertices: [usize; 3],
) {
    let e = e1 - e0;
    let e_squared = e.dot(&e);
    if e_squared == 0.0 {
        return add_point_point_hessian(out, p, e0, [vertices[0], vertices[1]]);
    }
    let r = p - e0;
    let t = r.dot(&e) / e_squared;
    let q = r - t * e;
    let g_e = q - t * e;
    let c = 2.0 / e_squared;
    let identity = SMatrix::<f64, DIM, DIM>::identity();
    let h_rr = identity * 2.0 - c * e * e.transpose();
    let h_re = identity * (-2.0 * t) - c * e * g_e.transpose();
    let h_ee = identity * (2.0 * t * t) - c * g_e * g_e.transpose();
    let blocks = [[h_rr, h_re], [h_re.transpose(), h_ee]];
    add_relative_hessian_blocks(out, &blocks, vertices[1], &[vertices[0], vertices[2]]);
}

/// The squared point-line distance as an energy of the stencil `(p, e0, e1)` in `DIM`
/// dimensions: $d = \lVert (p - e_0) \times (e_1 - e_0) \rVert^2 / \lVert e_1 - e_0 \rVert^2$.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PointLineDistance<const DIM: usize>;

impl_stencil_energy!(
    PointLineDistance<2>,
    dim = 2,
    n = 6,
    vertices = [0, 1, 2],
    point_line_distance,
    point_line_distance_gradient,
    point_line_distance_hessian
);
impl_stencil_energy!(
    PointLineDistance<3>,
    dim = 3,
    n = 9,
    vertices = [0, 1, 2],
    point_line_distance,
    point_line_distance_gradient,
    point_line_distance_hessian
);
