//! Squared distance between the infinite lines through two edges, in 3D.

use nalgebra::{SMatrix, SVector, Vector3};

use super::point_plane_distance::{add_point_plane_gradient, add_point_plane_hessian, point_plane_distance};
use super::stencil::impl_stencil_energy;
use crate::scalar::Scalar;

/// Squared distance between the line through (ea0, ea1) and the line through (eb0, eb1):
/// $d = (n \cdot w)^2 / |n|^2$ with $n = u \times v$, $u = e_{a1} - e_{a0}$,
/// $v = e_{b1} - e_{b0}$, $w = e_{a0} - e_{b0}$.
///
/// It is the point-plane distance of the point $w$ to the plane through $0$, $u$, $v$ (that
/// plane contains line b shifted by $-e_{b0}$ and is parallel to line a). Parallel lines
/// ($n = 0$) span no plane: the distance is then that between the parallel lines (the
/// point-line distance of [`point_plane_distance`]'s fallback), so it is never NaN.
#[inline(always)]
pub fn line_line_distance<D: Scalar>(
    ea0: &SVector<D, 3>,
    ea1: &SVector<D, 3>,
    eb0: &SVector<D, 3>,
    eb1: &SVector<D, 3>,
) -> D {
    let [p, t0, t1, t2] = point_plane_stencil(ea0, ea1, eb0, eb1);
    point_plane_distance(&p, &t0, &t1, &t2)
}

/// The point-plane stencil (p, t0, t1, t2) = (w, 0, u, v) of an edge pair: a constant linear
/// map of (ea0, ea1, eb0, eb1) whose differences carry no rounding (t1 - t0 is exactly u).
fn point_plane_stencil<D: Scalar>(
    ea0: &SVector<D, 3>,
    ea1: &SVector<D, 3>,
    eb0: &SVector<D, 3>,
    eb1: &SVector<D, 3>,
) -> [SVector<D, 3>; 4] {
    [ea0 - eb0, SVector::<D, 3>::zeros(), ea1 - ea0, eb1 - eb0]
}

/// Coefficients of the map: point-plane vertex k = Σ_i `MAP[k][i]` edge-edge vertex i.
const MAP: [[f64; 4]; 4] = [[1.0, 0.0, -1.0, 0.0], [0.0, 0.0, 0.0, 0.0], [-1.0, 1.0, 0.0, 0.0], [0.0, 0.0, -1.0, 1.0]];

/// Gradient of [`line_line_distance`] with respect to (ea0, ea1, eb0, eb1): $A^T g$ with $g$
/// the point-plane gradient at (w, 0, u, v) and $A$ the map to that stencil.
#[inline(always)]
pub fn line_line_distance_gradient(
    ea0: &Vector3<f64>,
    ea1: &Vector3<f64>,
    eb0: &Vector3<f64>,
    eb1: &Vector3<f64>,
) -> SVector<f64, 12> {
    let [w, _, u, v] = point_plane_stencil(ea0, ea1, eb0, eb1);
    let n = u.cross(&v);
    let m = n.dot(&n);
    if m == 0.0 {
        // Parallel lines: the point-line fallback, through the general map.
        return mapped_point_plane_gradient(ea0, ea1, eb0, eb1);
    }
    // The point-plane gradient blocks in the difference coordinates (w, u, v) (see
    // `add_point_plane_gradient`; t0 = 0 carries no gradient), pulled back through
    // w = ea0 - eb0, u = ea1 - ea0, v = eb1 - eb0. Each entry is the same one or two
    // roundings as `A^T g` computed through `MAP`, so the result is identical to it.
    let s = n.dot(&w);
    let (c_s, c_m) = (2.0 * s / m, s * s / (m * m));
    let g_w = c_s * n;
    let g_u = c_s * v.cross(&w) - 2.0 * c_m * v.cross(&n);
    let g_v = c_s * w.cross(&u) - 2.0 * c_m * n.cross(&u);
    let mut g = SVector::<f64, 12>::zeros();
    g.fixed_rows_mut::<3>(0).copy_from(&(g_w - g_u));
    g.fixed_rows_mut::<3>(3).copy_from(&g_u);
    g.fixed_rows_mut::<3>(6).copy_from(&(-g_w - g_v));
    g.fixed_rows_mut::<3>(9).copy_from(&g_v);
    g
}

/// $A^T g$ with $g$ the point-plane gradient at (w, 0, u, v): the general path, for the
/// parallel fallback.
#[inline(always)]
fn mapped_point_plane_gradient(
    ea0: &Vector3<f64>,
    ea1: &Vector3<f64>,
    eb0: &Vector3<f64>,
    eb1: &Vector3<f64>,
) -> SVector<f64, 12> {
    let [p, t0, t1, t2] = point_plane_stencil(ea0, ea1, eb0, eb1);
    let mut g_plane = SVector::<f64, 12>::zeros();
    add_point_plane_gradient(&mut g_plane, &p, &t0, &t1, &t2, [0, 1, 2, 3]);
    let mut g = SVector::<f64, 12>::zeros();
    for (k, row) in MAP.iter().enumerate() {
        let block = g_plane.fixed_rows::<3>(3 * k);
        for (i, &c) in row.iter().enumerate().filter(|(_, c)| **c != 0.0) {
            g.fixed_rows_mut::<3>(3 * i).axpy(c, &block, 1.0);
        }
    }
    g
}

/// Hessian of [`line_line_distance`] with respect to (ea0, ea1, eb0, eb1): $A^T H A$ with
/// $H$ the point-plane Hessian at (w, 0, u, v).
pub fn line_line_distance_hessian(
    ea0: &Vector3<f64>,
    ea1: &Vector3<f64>,
    eb0: &Vector3<f64>,
    eb1: &Vector3<f64>,
) -> SMatrix<f64, 12, 12> {
    let [p, t0, t1, t2] = point_plane_stencil(ea0, ea1, eb0, eb1);
    let mut h_plane = SMatrix::<f64, 12, 12>::zeros();
    add_point_plane_hessian(&mut h_plane, &p, &t0, &t1, &t2, [0, 1, 2, 3]);
    // Each row of MAP has two nonzero ±1 entries, so A^T H A is 36 signed 3x3 block adds.
    let nonzeros = |row: &[f64; 4]| {
        let mut entries = row.iter().copied().enumerate().filter(|(_, c)| *c != 0.0);
        [entries.next(), entries.next()]
    };
    let mut h = SMatrix::<f64, 12, 12>::zeros();
    for (k, row_k) in MAP.iter().enumerate() {
        for (l, row_l) in MAP.iter().enumerate() {
            let block = h_plane.fixed_view::<3, 3>(3 * k, 3 * l);
            for (i, ci) in nonzeros(row_k).into_iter().flatten() {
                for (j, cj) in nonzeros(row_l).into_iter().flatten() {
                    let mut target = h.fixed_view_mut::<3, 3>(3 * i, 3 * j);
                    target += (ci * cj) * block;
                }
            }
        }
    }
    h
}

/// [`line_line_distance`] as an energy of the flattened (ea0, ea1, eb0, eb1):
/// $d = (n \cdot w)^2 / |n|^2$, $n = u \times v$.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LineLineDistance;

impl_stencil_energy!(
    LineLineDistance,
    dim = 3,
    n = 12,
    vertices = [0, 1, 2, 3],
    line_line_distance,
    line_line_distance_gradient,
    line_line_distance_hessian
);
