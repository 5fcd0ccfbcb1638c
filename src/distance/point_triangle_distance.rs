//! Squared distance between a point and a triangle in 3D.

use nalgebra::{SMatrix, SVector, Vector3};

use super::point_line_distance::{add_point_line_gradient, add_point_line_hessian, point_line_distance};
use super::point_plane_distance::{add_point_plane_gradient, add_point_plane_hessian, point_plane_distance};
use super::point_point_distance::{add_point_point_gradient, add_point_point_hessian, point_point_distance};
use super::point_triangle_distance_type::{PointTriangleDistanceType, point_triangle_distance_type};
use super::stencil::impl_stencil_energy;
use crate::scalar::Scalar;

/// `dtype`, with `AUTO` replaced by [`point_triangle_distance_type`].
#[inline(always)]
fn resolve<D: Scalar>(
    p: &SVector<D, 3>,
    t0: &SVector<D, 3>,
    t1: &SVector<D, 3>,
    t2: &SVector<D, 3>,
    dtype: PointTriangleDistanceType,
) -> PointTriangleDistanceType {
    match dtype {
        PointTriangleDistanceType::AUTO => point_triangle_distance_type(p, t0, t1, t2),
        other => other,
    }
}

/// Evaluates one of three expressions for the closest feature `$dtype` names, with its
/// stencil vertex indices (`0` is the point, `1..=3` the triangle's vertices) bound to
/// constants in each arm: `vertex` for vertex `$i`, `edge` for the edge's line through `$i`
/// and `$j`, `plane` for the triangle's plane.
///
/// As in `edge_edge_distance`, every type gets its own arm so that the positions read are
/// chosen at compile time and stay in registers.
#[rustfmt::skip]
macro_rules! match_feature {
    ($dtype:expr,
     vertex |$v:ident| $vertex:expr,
     edge |$i:ident, $j:ident| $edge:expr,
     plane $plane:expr $(,)?) => {{
        use PointTriangleDistanceType::*;
        match $dtype {
            P_T0 => { let $v = 1; $vertex }
            P_T1 => { let $v = 2; $vertex }
            P_T2 => { let $v = 3; $vertex }
            P_E0 => { let ($i, $j) = (1, 2); $edge }
            P_E1 => { let ($i, $j) = (2, 3); $edge }
            P_E2 => { let ($i, $j) = (3, 1); $edge }
            P_T | AUTO => $plane,
        }
    }};
}

/// Squared distance between the point `p` and the triangle `(t0, t1, t2)`, computed as the
/// distance type `dtype` says: point-point to a vertex (`P_T*`), point-line to an edge's
/// line (`P_E*`) or point-plane (`P_T`); `AUTO` picks the type with
/// [`point_triangle_distance_type`].
///
/// A degenerate (zero-area) triangle is classified by its closest edge, so `AUTO` never
/// evaluates its plane.
#[inline(always)]
pub fn point_triangle_distance<D: Scalar>(
    p: &SVector<D, 3>,
    t0: &SVector<D, 3>,
    t1: &SVector<D, 3>,
    t2: &SVector<D, 3>,
    dtype: PointTriangleDistanceType,
) -> D {
    let x = [p, t0, t1, t2];
    match_feature!(resolve(p, t0, t1, t2, dtype),
        vertex |i| point_point_distance(p, x[i]),
        edge |i, j| point_line_distance(p, x[i], x[j]),
        plane point_plane_distance(p, t0, t1, t2),
    )
}

/// Gradient of [`point_triangle_distance`] with respect to `(p, t0, t1, t2)`.
#[inline(always)]
pub fn point_triangle_distance_gradient(
    p: &Vector3<f64>,
    t0: &Vector3<f64>,
    t1: &Vector3<f64>,
    t2: &Vector3<f64>,
    dtype: PointTriangleDistanceType,
) -> SVector<f64, 12> {
    let x = [p, t0, t1, t2];
    let mut gradient = SVector::zeros();
    match_feature!(resolve(p, t0, t1, t2, dtype),
        vertex |i| add_point_point_gradient(&mut gradient, p, x[i], [0, i]),
        edge |i, j| add_point_line_gradient(&mut gradient, p, x[i], x[j], [0, i, j]),
        plane add_point_plane_gradient(&mut gradient, p, t0, t1, t2, [0, 1, 2, 3]),
    );
    gradient
}

/// Hessian of [`point_triangle_distance`] with respect to `(p, t0, t1, t2)`.
pub fn point_triangle_distance_hessian(
    p: &Vector3<f64>,
    t0: &Vector3<f64>,
    t1: &Vector3<f64>,
    t2: &Vector3<f64>,
    dtype: PointTriangleDistanceType,
) -> SMatrix<f64, 12, 12> {
    let x = [p, t0, t1, t2];
    let mut hessian = SMatrix::zeros();
    match_feature!(resolve(p, t0, t1, t2, dtype),
        vertex |i| add_point_point_hessian(&mut hessian, p, x[i], [0, i]),
        edge |i, j| add_point_line_hessian(&mut hessian, p, x[i], x[j], [0, i, j]),
        plane add_point_plane_hessian(&mut hessian, p, t0, t1, t2, [0, 1, 2, 3]),
    );
    hessian
}

/// The squared point-triangle distance as an energy of the stencil `(p, t0, t1, t2)`,
/// computed as `dtype` says (see [`point_triangle_distance`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PointTriangleDistance {
    /// Which closest feature to differentiate; `AUTO` classifies at each evaluation.
    pub dtype: PointTriangleDistanceType,
}

impl_stencil_energy!(
    PointTriangleDistance,
    dim = 3,
    n = 12,
    vertices = [0, 1, 2, 3],
    point_triangle_distance,
    point_triangle_distance_gradient,
    point_triangle_distance_hessian,
    self.dtype
);
