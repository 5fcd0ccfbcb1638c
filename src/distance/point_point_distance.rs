//! Squared distance between two points, in 2D or 3D.

use nalgebra::{SMatrix, SVector};

use super::stencil::{add_gradient_blocks, add_hessian_blocks, impl_stencil_energy};
use crate::scalar::Scalar;

/// Squared distance between two points: $d = \lVert p_0 - p_1 \rVert^2$.
#[inline(always)]
pub fn point_point_distance<D: Scalar, const DIM: usize>(p0: &SVector<D, DIM>, p1: &SVector<D, DIM>) -> D {
    let difference = p0 - p1;
    difference.dot(&difference)
}

/// Gradient of [`point_point_distance`] with respect to `(p0, p1)`; `N` must be `2 * DIM`.
#[inline(always)]
pub fn point_point_distance_gradient<const DIM: usize, const N: usize>(
    p0: &SVector<f64, DIM>,
    p1: &SVector<f64, DIM>,
) -> SVector<f64, N> {
    const { assert!(N == 2 * DIM, "a point-point stencil has 2 * DIM entries") };
    let mut gradient = SVector::zeros();
    add_point_point_gradient(&mut gradient, p0, p1, [0, 1]);
    gradient
}

/// Hessian of [`point_point_distance`] with respect to `(p0, p1)`; `N` must be `2 * DIM`.
pub fn point_point_distance_hessian<const DIM: usize, const N: usize>(
    p0: &SVector<f64, DIM>,
    p1: &SVector<f64, DIM>,
) -> SMatrix<f64, N, N> {
    const { assert!(N == 2 * DIM, "a point-point stencil has 2 * DIM entries") };
    let mut hessian = SMatrix::zeros();
    add_point_point_hessian(&mut hessian, p0, p1, [0, 1]);
    hessian
}

/// Adds the point-point gradient `(2 (p0 - p1), -2 (p0 - p1))` at stencil vertices `vertices`.
#[inline(always)]
pub(crate) fn add_point_point_gradient<const DIM: usize, const N: usize>(
    out: &mut SVector<f64, N>,
    p0: &SVector<f64, DIM>,
    p1: &SVector<f64, DIM>,
    vertices: [usize; 2],
) {
    let g = 2.0 * (p0 - p1);
    add_gradient_blocks(out, &[g, -g], &vertices);
}

/// Adds the (constant) point-point Hessian `2 [[I, -I], [-I, I]]` at stencil vertices `vertices`.
pub(crate) fn add_point_point_hessian<const DIM: usize, const N: usize>(
    out: &mut SMatrix<f64, N, N>,
    _p0: &SVector<f64, DIM>,
    _p1: &SVector<f64, DIM>,
    vertices: [usize; 2],
) {
    let h = SMatrix::<f64, DIM, DIM>::identity() * 2.0;
    add_hessian_blocks(out, &[[h, -h], [-h, h]], &vertices);
}

/// The squared point-point distance as an energy of the stencil `(p0, p1)` in `DIM`
/// dimensions: $d = \lVert p_0 - p_1 \rVert^2$.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PointPointDistance<const DIM: usize>;

impl_stencil_energy!(
    PointPointDistance<2>,
    dim = 2,
    n = 4,
    vertices = [0, 1],
    point_point_distance,
    point_point_distance_gradient,
    point_point_distance_hessian
);
impl_stencil_energy!(
    PointPointDistance<3>,
    dim = 3,
    n = 6,
    vertices = [0, 1],
    point_point_distance,
    point_point_distance_gradient,
    point_point_distance_hessian
);
