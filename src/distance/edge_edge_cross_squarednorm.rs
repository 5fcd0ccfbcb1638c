use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

use crate::scalar::Scalar;

use super::stencil::{edge_edge_split, impl_stencil_energy, matrix_cross};

/// $|u \times v|^2$ with $u = e_{a1} - e_{a0}$, $v = e_{b1} - e_{b0}$: the squared norm of the
/// cross product of the two edge vectors (zero when the edges are parallel).
#[inline(always)]
pub fn edge_edge_cross_squarednorm<D: Scalar>(
    ea0: &SVector<D, 3>,
    ea1: &SVector<D, 3>,
    eb0: &SVector<D, 3>,
    eb1: &SVector<D, 3>,
) -> D {
    let c = (ea1 - ea0).cross(&(eb1 - eb0));
    c.dot(&c)
}

/// Gradient of [`edge_edge_cross_squarednorm`] with respect to (ea0, ea1, eb0, eb1).
///
/// With $c = u \times v$: $\partial_u = 2\, v \times c$, $\partial_v = 2\, c \times u$.
#[inline(always)]
pub fn edge_edge_cross_squarednorm_gradient(
    ea0: &Vector3<f64>,
    ea1: &Vector3<f64>,
    eb0: &Vector3<f64>,
    eb1: &Vector3<f64>,
) -> SVector<f64, 12> {
    let u = ea1 - ea0;
    let v = eb1 - eb0;
    let c = u.cross(&v);
    let grad_u = 2.0 * v.cross(&c);
    let grad_v = 2.0 * c.cross(&u);
    let mut g = SVector::<f64, 12>::zeros();
    g.fixed_rows_mut::<3>(0).copy_from(&-grad_u);
    g.fixed_rows_mut::<3>(3).copy_from(&grad_u);
    g.fixed_rows_mut::<3>(6).copy_from(&-grad_v);
    g.fixed_rows_mut::<3>(9).copy_from(&grad_v);
    g
}

/// Hessian of [`edge_edge_cross_squarednorm`] with respect to (ea0, ea1, eb0, eb1).
///
/// $\partial_{uu} = 2(|v|^2 I - v v^T)$, $\partial_{vv} = 2(|u|^2 I - u u^T)$,
/// $\partial_{uv} = 2(u v^T - (u \cdot v) I - \lbrack c \rbrack_\times)$, mapped through $u$, $v$.
pub fn edge_edge_cross_squarednorm_hessian(
    ea0: &Vector3<f64>,
    ea1: &Vector3<f64>,
    eb0: &Vector3<f64>,
    eb1: &Vector3<f64>,
) -> SMatrix<f64, 12, 12> {
    let u = ea1 - ea0;
    let v = eb1 - eb0;
    let c = u.cross(&v);
    let identity = Matrix3::<f64>::identity();
    let h_uu = 2.0 * (v.norm_squared() * identity - v * v.transpose());
    let h_vv = 2.0 * (u.norm_squared() * identity - u * u.transpose());
    let h_uv = 2.0 * (u * v.transpose() - u.dot(&v) * identity - matrix_cross(&c));
    edge_edge_split(&h_uu, &h_uv, &h_vv)
}

/// [`edge_edge_cross_squarednorm`] as an energy of the flattened (ea0, ea1, eb0, eb1).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EdgeEdgeCrossSquaredNorm;

impl_stencil_energy!(
    EdgeEdgeCrossSquaredNorm,
    dim = 3,
    n = 12,
    vertices = [0, 1, 2, 3],
    edge_edge_cross_squarednorm,
    edge_edge_cross_squarednorm_gradient,
    edge_edge_cross_squarednorm_hessian
);
