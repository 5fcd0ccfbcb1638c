//! Shared pieces of the tangent bases: normalization and cross products, generic, with the
//! f64 Jacobians the chain rule of each basis is written with.

use nalgebra::{Matrix3, SVector, Vector3};

use crate::scalar::Scalar;

/// `v / |v|` for any scalar (callers rule out `v = 0` by branching on the real part).
pub(super) fn normalized<D: Scalar, const R: usize>(v: &SVector<D, R>) -> SVector<D, R> {
    let inverse = v.dot(v).sqrt().recip();
    v.map(|x| x * inverse)
}

/// $\partial (v / \lVert v \rVert) / \partial v = (I - \hat v \hat v^T) / \lVert v \rVert$.
pub(super) fn normalized_jacobian<const R: usize>(v: &SVector<f64, R>) -> nalgebra::SMatrix<f64, R, R> {
    let length = v.norm();
    let unit = v / length;
    (nalgebra::SMatrix::<f64, R, R>::identity() - unit * unit.transpose()) / length
}

/// The matrix $[a]_\times$ with $[a]_\times b = a \times b$.
pub(super) fn cross_matrix(a: &Vector3<f64>) -> Matrix3<f64> {
    a.cross_matrix()
}

/// Whether `v` is too short, against the squared scale `scale`, to be normalized reliably.
pub(super) fn is_degenerate(v_squared_norm: f64, scale: f64) -> bool {
    !(v_squared_norm > 1e-24 * scale)
}
