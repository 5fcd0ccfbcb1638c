//! Moving between a flattened stencil (x1, y1, z1, x2, ...) and its vertices, and assembling
//! derivatives of edge-vector functions into the 12-dof edge-edge stencil.

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

use crate::scalar::Scalar;

/// The `V` vertices of a row-flattened stencil of `N = 3 V` coordinates.
pub(crate) fn vertices<D: Scalar, const N: usize, const V: usize>(
    x: &SVector<D, N>,
) -> [SVector<D, 3>; V] {
    debug_assert_eq!(N, 3 * V);
    std::array::from_fn(|i| x.fixed_rows::<3>(3 * i).into_owned())
}

/// The cross-product matrix $[c]_\times$, with $[c]_\times y = c \times y$.
pub(crate) fn matrix_cross(c: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -c.z, c.y, c.z, 0.0, -c.x, -c.y, c.x, 0.0)
}

/// The 12-dof Hessian of $f(u, v)$ with $u = e_{a1} - e_{a0}$, $v = e_{b1} - e_{b0}$, given
/// its blocks $\partial_{uu} f$, $\partial_{uv} f$ (rows u, columns v) and $\partial_{vv} f$.
pub(crate) fn edge_edge_split(
    h_uu: &Matrix3<f64>,
    h_uv: &Matrix3<f64>,
    h_vv: &Matrix3<f64>,
) -> SMatrix<f64, 12, 12> {
    // Vertex k enters u (k < 2) or v (k >= 2) with sign -1 (first vertex) or +1 (second).
    let sign = [-1.0, 1.0, -1.0, 1.0];
    let h_vu = h_uv.transpose();
    let mut h = SMatrix::<f64, 12, 12>::zeros();
    for i in 0..4 {
        for j in 0..4 {
            let block = match (i < 2, j < 2) {
                (true, true) => h_uu,
                (true, false) => h_uv,
                (false, true) => &h_vu,
                (false, false) => h_vv,
            };
            h.fixed_view_mut::<3, 3>(3 * i, 3 * j).copy_from(&(sign[i] * sign[j] * block));
        }
    }
    h
}
