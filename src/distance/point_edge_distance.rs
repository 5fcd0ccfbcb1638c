//! Squared distance between a point and an edge (a segment), in 2D or 3D.

use nalgebra::{SMatrix, SVector};

use super::point_edge_distance_type::{PointEdgeDistanceType, point_edge_distance_type};
use super::point_line_distance::{add_point_line_gradient, add_point_line_hessian, point_line_distance};
use super::point_point_distance::{add_point_point_gradient, add_point_point_hessian, point_point_distance};
use super::stencil::impl_stencil_energy;
use crate::scalar::Scalar;

/// Squared distance between the point `p` and the edge `(e0, e1)`, computed as the distance
/// type `dtype` says: $\lVert p - e_0 \rVert^2$ (`P_E0`), $\lVert p - e_1 \rVert^2$ (`P_E1`)
/// or the point-line distance (`P_E`); `AUTO` picks the type with
/// [`point_edge_distance_type`].
///
/// A zero-length edge gives the point-point distance to `e0`.
#[inline(always)]
pub fn point_edge_distance<D: Scalar, const DIM: usize>(
    p: &SVector<D, DIM>,
    e0: &SVector<D, DIM>,
    e1: &SVector<D, DIM>,
    dtype: PointEdgeDistanceType,
) -> D {
    match resolve(p, e0, e1, dtype) {
        PointEdgeDistanceType::P_E0 => point_point_distance(p, e0),
        PointEdgeDistanceType::P_E1 => point_point_distance(p, e1),
        _ => point_line_distance(p, e0, e1),
    }
}

/// Gradient of [`point_edge_distance`] with respect to `(p, e0, e1)`; `N` must be `3 * DIM`.
#[inline(always)]
pub fn point_edge_distance_gradient<const DIM: usize, const N: usize>(
    p: &SVector<f64, DIM>,
    e0: &SVector<f64, DIM>,
    e1: &SVector<f64, DIM>,
    dtype: PointEdgeDistanceType,
) -> SVector<f64, N> {
    const { assert!(N == 3 * DIM, "a point-edge stencil has 3 * DIM entries") };
    let mut gradient = SVector::zeros();
    add_point_edge_gradient(&mut gradient, p, e0, e1, dtype, [0, 1, 2]);
    gradient
}

/// Hessian of [`point_edge_distance`] with respect to `(p, e0, e1)`; `N` must be `3 * DIM`.
pub fn point_edge_distance_hessian<const DIM: usize, const N: usize>(
    p: &SVector<f64, DIM>,
    e0: &SVector<f64, DIM>,
    e1: &SVector<f64, DIM>,
    dtype: PointEdgeDistanceType,
) -> SMatrix<f64, N, N> {
    const { assert!(N == 3 * DIM, "a point-edge stencil has 3 * DIM entries") };
    let mut hessian = SMatrix::zeros();
    add_point_edge_hessian(&mut hessian, p, e0, e1, dtype, [0, 1, 2]);
    hessian
}

/// `dtype`, with `AUTO` replaced by the classified type.
fn resolve<D: Scalar, const DIM: usize>(
    p: &SVector<D, DIM>,
    e0: &SVector<D, DIM>,
    e1: &SVector<D, DIM>,
    dtype: PointEdgeDistanceType,
) -> PointEdgeDistanceType {
    match dtype {
        PointEdgeDistanceType::AUTO => point_edge_distance_type(p, e0, e1),
        other => other,
    }
}

/// Adds the point-edge gradient at stencil vertices `vertices = [p, e0, e1]`.
#[inline(always)]
pub(crate) fn add_point_edge_gradient<const DIM: usize, const N: usize>(
    out: &mut SVector<f64, N>,
    p: &SVector<f64, DIM>,
    e0: &SVector<f64, DIM>,
    e1: &SVector<f64, DIM>,
    dtype: PointEdgeDistanceType,
    vertices: [usize; 3],
) {
    let [vp, v0, v1] = vertices;
    match resolve(p, e0, e1, dtype) {
        PointEdgeDistanceType::P_E0 => add_point_point_gradient(out, p, e0, [vp, v0]),
        PointEdgeDistanceType::P_E1 => add_point_point_gradient(out, p, e1, [vp, v1]),
        _ => add_point_line_gradient(out, p, e0, e1, vertices),
    }
}

/// Adds the point-edge Hessian at stencil vertices `vertices = [p, e0, e1]`.
pub(crate) fn add_point_edge_hessian<const DIM: usize, const N: usize>(
    out: &mut SMatrix<f64, N, N>,
    p: &SVector<f64, DIM>,
    e0: &SVector<f64, DIM>,
    e1: &SVector<f64, DIM>,
    dtype: PointEdgeDistanceType,
    vertices: [usize; 3],
) {
    let [vp, v0, v1] = vertices;
    match resolve(p, e0, e1, dtype) {
        PointEdgeDistanceType::P_E0 => add_point_point_hessian(out, p, e0, [vp, v0]),
        PointEdgeDistanceType::P_E1 => add_point_point_hessian(out, p, e1, [vp, v1]),
        _ => add_point_line_hessian(out, p, e0, e1, vertices),
    }
}

/// The squared point-edge distance as an energy of the stencil `(p, e0, e1)` in `DIM`
/// dimensions, computed as `dtype` says (see [`point_edge_distance`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PointEdgeDistance<const DIM: usize> {
    /// Which closest feature to differentiate; `AUTO` classifies at each evaluation.
    pub dtype: PointEdgeDistanceType,
}

impl_stencil_energy!(
    PointEdgeDistance<2>,
    dim = 2,
    n = 6,
    vertices = [0, 1, 2],
    point_edge_distance,
    point_edge_distance_gradient,
    point_edge_distance_hessian,
    self.dtype
);
impl_stencil_energy!(
    PointEdgeDistance<3>,
    dim = 3,
    n = 9,
    vertices = [0, 1, 2],
    point_edge_distance,
    point_edge_distance_gradient,
    point_edge_distance_hessian,
    self.dtype
);
