//! Relative velocities of the closest points of a contact, linear in the stencil's
//! velocities, and their (constant) Jacobians.

use nalgebra::{SMatrix, SVector, Vector2, Vector3};

use crate::scalar::Scalar;

/// $v_{p_0} - v_{p_1}$ (2D or 3D).
pub fn point_point_relative_velocity<D: Scalar, const DIM: usize>(
    dp0: &SVector<D, DIM>,
    dp1: &SVector<D, DIM>,
) -> SVector<D, DIM> {
    dp0 - dp1
}

/// $v_p - ((1 - \alpha) v_{e_0} + \alpha v_{e_1})$, `alpha` from
/// [`super::point_edge_closest_point`] (2D or 3D).
pub fn point_edge_relative_velocity<D: Scalar, const DIM: usize>(
    dp: &SVector<D, DIM>,
    de0: &SVector<D, DIM>,
    de1: &SVector<D, DIM>,
    alpha: f64,
) -> SVector<D, DIM> {
    dp - (de0 * D::from(1.0 - alpha) + de1 * D::from(alpha))
}

/// $((1 - \alpha) v_{e_{a0}} + \alpha v_{e_{a1}}) - ((1 - \beta) v_{e_{b0}} + \beta v_{e_{b1}})$,
/// `coordinates` $= (\alpha, \beta)$ from [`super::edge_edge_closest_point`].
pub fn edge_edge_relative_velocity<D: Scalar>(
    dea0: &Vector3<D>,
    dea1: &Vector3<D>,
    deb0: &Vector3<D>,
    deb1: &Vector3<D>,
    coordinates: &Vector2<f64>,
) -> Vector3<D> {
    let (alpha, beta) = (coordinates[0], coordinates[1]);
    dea0 * D::from(1.0 - alpha) + dea1 * D::from(alpha) - deb0 * D::from(1.0 - beta) - deb1 * D::from(beta)
}

/// $v_p - ((1 - \beta - \gamma) v_{t_0} + \beta v_{t_1} + \gamma v_{t_2})$, `coordinates`
/// $= (\beta, \gamma)$ from [`super::point_triangle_closest_point`].
pub fn point_triangle_relative_velocity<D: Scalar>(
    dp: &Vector3<D>,
    dt0: &Vector3<D>,
    dt1: &Vector3<D>,
    dt2: &Vector3<D>,
    coordinates: &Vector2<f64>,
) -> Vector3<D> {
    let (beta, gamma) = (coordinates[0], coordinates[1]);
    dp - (dt0 * D::from(1.0 - beta - gamma) + dt1 * D::from(beta) + dt2 * D::from(gamma))
}

/// The matrix $\Gamma = [w_0 I, w_1 I, \dots]$ (DIM x N) with $v_{rel} = \Gamma v$ for the
/// per-vertex weights `weights` (`N = DIM * weights.len()`).
pub fn relative_velocity_matrix<const DIM: usize, const N: usize>(weights: &[f64]) -> SMatrix<f64, DIM, N> {
    assert_eq!(N, DIM * weights.len(), "N must be DIM times the number of weights");
    SMatrix::from_fn(|i, j| if j % DIM == i { weights[j / DIM] } else { 0.0 })
}

/// The Jacobian (DIM x 2 DIM) of [`point_point_relative_velocity`]: $[I, -I]$.
pub fn point_point_relative_velocity_jacobian<const DIM: usize, const N: usize>() -> SMatrix<f64, DIM, N> {
    relative_velocity_matrix(&[1.0, -1.0])
}

/// The Jacobian (DIM x 3 DIM) of [`point_edge_relative_velocity`]: $[I, -(1 - \alpha) I, -\alpha I]$.
pub fn point_edge_relative_velocity_jacobian<const DIM: usize, const N: usize>(alpha: f64) -> SMatrix<f64, DIM, N> {
    relative_velocity_matrix(&[1.0, alpha - 1.0, -alpha])
}

/// The Jacobian (3x12) of [`edge_edge_relative_velocity`].
pub fn edge_edge_relative_velocity_jacobian(coordinates: &Vector2<f64>) -> SMatrix<f64, 3, 12> {
    let (alpha, beta) = (coordinates[0], coordinates[1]);
    relative_velocity_matrix(&[1.0 - alpha, alpha, beta - 1.0, -beta])
}

/// The Jacobian (3x12) of [`point_triangle_relative_velocity`].
pub fn point_triangle_relative_velocity_jacobian(coordinates: &Vector2<f64>) -> SMatrix<f64, 3, 12> {
    let (beta, gamma) = (coordinates[0], coordinates[1]);
    relative_velocity_matrix(&[1.0, beta + gamma - 1.0, -beta, -gamma])
}
