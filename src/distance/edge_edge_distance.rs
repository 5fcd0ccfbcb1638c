//! Squared distance between two edges (segments) in 3D, by distance type.

use nalgebra::{SMatrix, SVector, Vector3};

use super::edge_edge_distance_type::{EdgeEdgeDistanceType, edge_edge_distance_type};
use super::line_line_distance::{line_line_distance, line_line_distance_gradient, line_line_distance_hessian};
use super::point_line_distance::{add_point_line_gradient, add_point_line_hessian, point_line_distance};
use super::point_point_distance::{add_point_point_gradient, add_point_point_hessian, point_point_distance};
use super::stencil::impl_stencil_energy;
use crate::scalar::{Scalar, re};

/// Evaluates one of three expressions for the pair of features `$dtype` measures, with the
/// features' stencil vertex indices (ea0 = 0, ea1 = 1, eb0 = 2, eb1 = 3) bound to constants in
/// each arm: `pp` for the point-point distance between vertices `[$i, $j]`, `pl` for the
/// point-line distance of vertex `$p` to the line through `$e0` and `$e1`, `ll` for the
/// line-line distance.
///
/// Every type gets its own arm, so the positions a kernel reads are chosen at compile time
/// and stay in registers: one arm per kind with the indices in variables made the kernels
/// read the positions back from the stack, where the loads waited on the stores just made.
#[rustfmt::skip]
macro_rules! match_pair {
    ($dtype:expr,
     pp |$i:ident, $j:ident| $pp:expr,
     pl |$p:ident, $e0:ident, $e1:ident| $pl:expr,
     ll $ll:expr $(,)?) => {{
        use EdgeEdgeDistanceType::*;
        match $dtype {
            EA0_EB0 => { let ($i, $j) = (0, 2); $pp }
            EA0_EB1 => { let ($i, $j) = (0, 3); $pp }
            EA1_EB0 => { let ($i, $j) = (1, 2); $pp }
            EA1_EB1 => { let ($i, $j) = (1, 3); $pp }
            EA_EB0 => { let ($p, $e0, $e1) = (2, 0, 1); $pl }
            EA_EB1 => { let ($p, $e0, $e1) = (3, 0, 1); $pl }
            EA0_EB => { let ($p, $e0, $e1) = (0, 2, 3); $pl }
            EA1_EB => { let ($p, $e0, $e1) = (1, 2, 3); $pl }
            EA_EB | AUTO => $ll,
        }
    }};
}

/// `dtype`, with `AUTO` replaced by [`edge_edge_distance_type`] of the real parts.
#[inline(always)]
fn resolve<D: Scalar>(
    ea0: &SVector<D, 3>,
    ea1: &SVector<D, 3>,
    eb0: &SVector<D, 3>,
    eb1: &SVector<D, 3>,
    dtype: EdgeEdgeDistanceType,
) -> EdgeEdgeDistanceType {
    match dtype {
        EdgeEdgeDistanceType::AUTO => edge_edge_distance_type(&ea0.map(re), &ea1.map(re), &eb0.map(re), &eb1.map(re)),
        other => other,
    }
}

/// Squared distance between the edges (ea0, ea1) and (eb0, eb1), computed as `dtype` says:
/// a point-point distance (`EA0_EB1`: $|e_{a0} - e_{b1}|^2$), a point-line distance
/// (`EA_EB0`: eb0 to the line of edge a) or the line-line distance $(n \cdot w)^2 / |n|^2$
/// (`EA_EB`); `AUTO` classifies with [`edge_edge_distance_type`].
///
/// With `AUTO` parallel and zero-length edges get a point-edge or point-point type, so the
/// result and its derivatives are never NaN.
#[inline(always)]
pub fn edge_edge_distance<D: Scalar>(
    ea0: &SVector<D, 3>,
    ea1: &SVector<D, 3>,
    eb0: &SVector<D, 3>,
    eb1: &SVector<D, 3>,
    dtype: EdgeEdgeDistanceType,
) -> D {
    let v = [ea0, ea1, eb0, eb1];
    match_pair!(resolve(ea0, ea1, eb0, eb1, dtype),
        pp |i, j| point_point_distance(v[i], v[j]),
        pl |p, e0, e1| point_line_distance(v[p], v[e0], v[e1]),
        ll line_line_distance(ea0, ea1, eb0, eb1),
    )
}

/// Gradient of [`edge_edge_distance`] with respect to (ea0, ea1, eb0, eb1).
#[inline(always)]
pub fn edge_edge_distance_gradient(
    ea0: &Vector3<f64>,
    ea1: &Vector3<f64>,
    eb0: &Vector3<f64>,
    eb1: &Vector3<f64>,
    dtype: EdgeEdgeDistanceType,
) -> SVector<f64, 12> {
    let v = [ea0, ea1, eb0, eb1];
    let mut g = SVector::<f64, 12>::zeros();
    match_pair!(resolve(ea0, ea1, eb0, eb1, dtype),
        pp |i, j| add_point_point_gradient(&mut g, v[i], v[j], [i, j]),
        pl |p, e0, e1| add_point_line_gradient(&mut g, v[p], v[e0], v[e1], [p, e0, e1]),
        ll g = line_line_distance_gradient(ea0, ea1, eb0, eb1),
    );
    g
}

/// Hessian of [`edge_edge_distance`] with respect to (ea0, ea1, eb0, eb1).
pub fn edge_edge_distance_hessian(
    ea0: &Vector3<f64>,
    ea1: &Vector3<f64>,
    eb0: &Vector3<f64>,
    eb1: &Vector3<f64>,
    dtype: EdgeEdgeDistanceType,
) -> SMatrix<f64, 12, 12> {
    let v = [ea0, ea1, eb0, eb1];
    let mut h = SMatrix::<f64, 12, 12>::zeros();
    match_pair!(resolve(ea0, ea1, eb0, eb1, dtype),
        pp |i, j| add_point_point_hessian(&mut h, v[i], v[j], [i, j]),
        pl |p, e0, e1| add_point_line_hessian(&mut h, v[p], v[e0], v[e1], [p, e0, e1]),
        ll h = line_line_distance_hessian(ea0, ea1, eb0, eb1),
    );
    h
}

/// [`edge_edge_distance`] of type `dtype` as an energy of the flattened (ea0, ea1, eb0, eb1).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EdgeEdgeDistance {
    /// The distance type; `AUTO` classifies at every evaluation.
    pub dtype: EdgeEdgeDistanceType,
}

impl Default for EdgeEdgeDistance {
    fn default() -> Self {
        Self { dtype: EdgeEdgeDistanceType::AUTO }
    }
}

impl_stencil_energy!(
    EdgeEdgeDistance,
    dim = 3,
    n = 12,
    vertices = [0, 1, 2, 3],
    edge_edge_distance,
    edge_edge_distance_gradient,
    edge_edge_distance_hessian,
    self.dtype
);
