//! The stable Neo-Hookean energy density of Smith, de Goes and Kim 2018 ("Stable
//! Neo-Hookean Flesh Simulation", ACM TOG 37(2)).
//!
//! The paper's energy is $\frac{\mu}{2}(I_C - 3) + \frac{\lambda}{2}(J - \alpha)^2 -
//! \frac{\mu}{2}\ln(I_C + 1)$ with $\alpha = 1 + \frac{3\mu}{4\lambda}$ (its
//! $1 + \frac{\mu}{\lambda} - \frac{\mu}{4\lambda}$, which makes the rest state stress-free).
//! Subtracting its rest value $\frac{\lambda}{2}(1 - \alpha)^2 - \frac{\mu}{2}\ln 4$ (so that
//! $\Psi(I) = 0$) and expanding the square gives the form used here, linear in the
//! parameters and without $1/\lambda$:
//!
//! $\Psi(F) = \frac{\mu}{2}(I_C - 3) + \frac{\lambda}{2}(J - 1)^2 - \frac{3\mu}{4}(J - 1) -
//! \frac{\mu}{2}\ln\frac{I_C + 1}{4}$.
//!
//! Defined for every $F$ (inverted elements included): $I_C + 1 \ge 1$. Its parameters are the
//! paper's reparameterisation of the Lamé ones (section 3.4), $\mu = \frac43 \mu_L$,
//! $\lambda = \lambda_L + \frac56 \mu_L$, so that it linearises to linear elasticity with
//! $(\mu_L, \lambda_L)$.

use nalgebra::{Matrix3, SMatrix, Vector3};

use super::Lame;
use super::eigensystem::StretchHessian;
use super::invariants::{cofactor, determinant, determinant_hessian, squared_norm, vec9};
use crate::scalar::Scalar;

/// $\Psi(F)$, for any scalar.
pub fn energy_density<D: Scalar>(f: &Matrix3<D>, p: &Lame<D>) -> D {
    let (i_c, j) = (squared_norm(f), determinant(f));
    let j1 = j - 1.0;
    p.mu * (i_c - 3.0) * 0.5 + p.lambda * j1 * j1 * 0.5 - p.mu * j1 * 0.75 - p.mu * ((i_c + 1.0) * 0.25).ln() * 0.5
}

/// $P = \mu\left(1 - \frac{1}{I_C + 1}\right) F + \left(\lambda (J - 1) - \frac{3\mu}{4}\right)
/// \operatorname{cof} F$.
pub fn first_piola(f: &Matrix3<f64>, p: &Lame<f64>) -> Matrix3<f64> {
    let (i_c, j) = (f.norm_squared(), f.determinant());
    f * (p.mu * (1.0 - 1.0 / (i_c + 1.0))) + cofactor(f) * (p.lambda * (j - 1.0) - 0.75 * p.mu)
}

/// $\partial \operatorname{vec}(P)/\partial \operatorname{vec}(F) = \mu\left(1 - \frac{1}{I_C +
/// 1}\right) I + \frac{2\mu}{(I_C + 1)^2} f f^T + \lambda g g^T + \left(\lambda(J - 1) -
/// \frac{3\mu}{4}\right) \nabla^2 J$ with $f = \operatorname{vec} F$, $g = \operatorname{vec}
/// (\operatorname{cof} F)$.
pub fn first_piola_derivative(f: &Matrix3<f64>, p: &Lame<f64>) -> SMatrix<f64, 9, 9> {
    let (i_c, j) = (f.norm_squared(), f.determinant());
    let (fv, g) = (vec9(f), vec9(&cofactor(f)));
    SMatrix::<f64, 9, 9>::identity() * (p.mu * (1.0 - 1.0 / (i_c + 1.0)))
        + fv * fv.transpose() * (2.0 * p.mu / ((i_c + 1.0) * (i_c + 1.0)))
        + g * g.transpose() * p.lambda
        + determinant_hessian(f) * (p.lambda * (j - 1.0) - 0.75 * p.mu)
}

/// $(\Psi_\mu, \Psi_\lambda) = \left(\frac12(I_C - 3) - \frac34(J - 1) - \frac12\ln\frac{I_C +
/// 1}{4}, \frac12(J - 1)^2\right)$.
pub fn parameter_gradient(f: &Matrix3<f64>) -> [f64; 2] {
    let (i_c, j) = (f.norm_squared(), f.determinant());
    [0.5 * (i_c - 3.0) - 0.75 * (j - 1.0) - 0.5 * ((i_c + 1.0) / 4.0).ln(), 0.5 * (j - 1.0) * (j - 1.0)]
}

/// $(\partial P/\partial\mu, \partial P/\partial\lambda) = \left(\left(1 - \frac{1}{I_C +
/// 1}\right) F - \frac34 \operatorname{cof} F, (J - 1) \operatorname{cof} F\right)$.
pub fn first_piola_parameter_derivative(f: &Matrix3<f64>) -> [Matrix3<f64>; 2] {
    let (i_c, j, g) = (f.norm_squared(), f.determinant(), cofactor(f));
    [f * (1.0 - 1.0 / (i_c + 1.0)) - g * 0.75, g * (j - 1.0)]
}

/// The eigensystem of $\partial^2\Psi/\partial F^2$ at signed singular values $\sigma$
/// ([`super::eigensystem`]): with $a = \mu(1 - \frac{1}{I_C + 1})$ and $c = \lambda(J - 1) -
/// \frac{3\mu}{4}$, $\hat\Psi_i = a\sigma_i + c\,\sigma_j\sigma_k$, so the flip of the pair
/// $(i, j)$ opposite $k$ is $a - c\sigma_k$ and the twist $a + c\sigma_k$;
/// $\partial^2\hat\Psi/\partial\sigma_i^2 = a + \frac{2\mu\sigma_i^2}{(I_C + 1)^2} +
/// \lambda(\sigma_j\sigma_k)^2$ and $\partial^2\hat\Psi/\partial\sigma_i\partial\sigma_j =
/// \frac{2\mu\sigma_i\sigma_j}{(I_C + 1)^2} + (\lambda J + c)\sigma_k$.
pub fn stretch_hessian(sigma: &Vector3<f64>, p: &Lame<f64>) -> StretchHessian {
    let (i_c, j) = (sigma.norm_squared(), sigma[0] * sigma[1] * sigma[2]);
    let a = p.mu * (1.0 - 1.0 / (i_c + 1.0));
    let c = p.lambda * (j - 1.0) - 0.75 * p.mu;
    let b = 2.0 * p.mu / ((i_c + 1.0) * (i_c + 1.0));
    StretchHessian {
        scaling: Matrix3::from_fn(|r, s| {
            if r == s {
                let pair = sigma[(r + 1) % 3] * sigma[(r + 2) % 3];
                a + b * sigma[r] * sigma[r] + p.lambda * pair * pair
            } else {
                b * sigma[r] * sigma[s] + (p.lambda * j + c) * sigma[3 - r - s]
            }
        }),
        flip: std::array::from_fn(|k| a - c * sigma[k]),
        twist: std::array::from_fn(|k| a + c * sigma[k]),
    }
}
