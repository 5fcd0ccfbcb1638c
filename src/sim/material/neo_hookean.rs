//! The compressible Neo-Hookean energy density.
//!
//! $\Psi(F) = \frac{\mu}{2}(I_C - 3) - \mu \ln J + \frac{\lambda}{2} (\ln J)^2$ with
//! $I_C = \|F\|_F^2$, $J = \det F$ (Bonet and Wood, Nonlinear Continuum Mechanics, 2008).
//! Zero with zero stress at rest; undefined for $J \le 0$, where the energy is $+\infty$ and
//! the stress NaN (use the stable Neo-Hookean or fixed corotated model where elements may
//! invert). Linear in the parameters: $\Psi = \mu \Psi_\mu + \lambda \Psi_\lambda$.

use nalgebra::{Matrix3, SMatrix, Vector3};

use super::Lame;
use super::eigensystem::StretchHessian;
use super::invariants::{cofactor, determinant, determinant_hessian, squared_norm, vec9};
use crate::scalar::{Scalar, re};

/// $\Psi(F)$, for any scalar ($+\infty$ when $J \le 0$).
pub fn energy_density<D: Scalar>(f: &Matrix3<D>, p: &Lame<D>) -> D {
    let j = determinant(f);
    if re(j) <= 0.0 {
        return D::from(f64::INFINITY);
    }
    let log_j = j.ln();
    p.mu * (squared_norm(f) - 3.0) * 0.5 - p.mu * log_j + p.lambda * log_j * log_j * 0.5
}

/// The first Piola-Kirchhoff stress $P = \partial\Psi/\partial F = \mu F + (\lambda \ln J - \mu)
/// F^{-T}$, with $F^{-T} = \operatorname{cof}(F) / J$.
pub fn first_piola(f: &Matrix3<f64>, p: &Lame<f64>) -> Matrix3<f64> {
    let (g, j) = (cofactor(f), f.determinant());
    f * p.mu + g * ((p.lambda * j.ln() - p.mu) / j)
}

/// $\partial \operatorname{vec}(P) / \partial \operatorname{vec}(F) = \mu I + \frac{\lambda + \mu -
/// \lambda \ln J}{J^2} g g^T + \frac{\lambda \ln J - \mu}{J} \nabla^2 J$, $g = \operatorname{vec}
/// (\operatorname{cof} F)$.
pub fn first_piola_derivative(f: &Matrix3<f64>, p: &Lame<f64>) -> SMatrix<f64, 9, 9> {
    let (g, j) = (vec9(&cofactor(f)), f.determinant());
    let log_j = j.ln();
    SMatrix::<f64, 9, 9>::identity() * p.mu
        + g * g.transpose() * ((p.lambda + p.mu - p.lambda * log_j) / (j * j))
        + determinant_hessian(f) * ((p.lambda * log_j - p.mu) / j)
}

/// $(\Psi_\mu, \Psi_\lambda) = (\frac12(I_C - 3) - \ln J, \frac12 (\ln J)^2)$.
pub fn parameter_gradient(f: &Matrix3<f64>) -> [f64; 2] {
    let log_j = f.determinant().ln();
    [0.5 * (f.norm_squared() - 3.0) - log_j, 0.5 * log_j * log_j]
}

/// $(\partial P / \partial\mu, \partial P / \partial\lambda) = (F - F^{-T}, \ln J \, F^{-T})$.
pub fn first_piola_parameter_derivative(f: &Matrix3<f64>) -> [Matrix3<f64>; 2] {
    let (g, j) = (cofactor(f), f.determinant());
    let f_inv_t = g / j;
    [f - f_inv_t, f_inv_t * j.ln()]
}

/// The eigensystem of $\partial^2\Psi/\partial F^2$ at signed singular values $\sigma$
/// ([`super::eigensystem`]): with $\hat\Psi_i = \mu\sigma_i + c/\sigma_i$, $c = \lambda\ln J
/// - \mu$, the flip of the pair $(i, j)$ is $\mu - c/(\sigma_i\sigma_j)$, the twist $\mu +
/// c/(\sigma_i\sigma_j)$, and $\partial^2\hat\Psi/\partial\sigma^2$ has diagonal $\mu +
/// (\lambda - c)/\sigma_i^2$ and off-diagonal $\lambda/(\sigma_i\sigma_j)$.
pub fn stretch_hessian(sigma: &Vector3<f64>, p: &Lame<f64>) -> StretchHessian {
    let c = p.lambda * (sigma[0] * sigma[1] * sigma[2]).ln() - p.mu;
    let pair = |k: usize| sigma[(k + 1) % 3] * sigma[(k + 2) % 3];
    StretchHessian {
        scaling: Matrix3::from_fn(|i, j| {
            if i == j { p.mu + (p.lambda - c) / (sigma[i] * sigma[i]) } else { p.lambda / (sigma[i] * sigma[j]) }
        }),
        flip: std::array::from_fn(|k| p.mu - c / pair(k)),
        twist: std::array::from_fn(|k| p.mu + c / pair(k)),
    }
}
