//! The fixed corotated energy density of Stomakhin et al. 2012 ("Energetically Consistent
//! Invertible Elasticity", SCA).
//!
//! $\Psi(F) = \mu \|F - R\|_F^2 + \frac{\lambda}{2}(J - 1)^2$ with $R$ the rotation of the polar
//! decomposition $F = R S$ taken from the SVD $F = U \Sigma V^T$ with $\det U = \det V = 1$
//! (the smallest singular value carries the sign of $J$): $R = U V^T$. Defined for inverted
//! elements; not differentiable where two signed singular values sum to zero (only
//! possible when $J \le 0$), where the rotation jumps.
//!
//! **Generic over the scalar** without an SVD of dual numbers: $\|F - R\|^2 = I_C - 2 e_1 +
//! 3$ with $e_1 = \operatorname{tr} S = \sigma_1 + \sigma_2 + \sigma_3$ (signed singular
//! values), and $e_1$ is a simple root of the quartic
//! $q(e) = \frac14(e^2 - I_C)^2 - 2 J e - \frac12(I_C^2 - \|F^T F\|_F^2)$, whose coefficients
//! are polynomials in $F$. [`signed_singular_value_sum`] takes $e_1$ from the f64 SVD and
//! applies Newton steps on $q$ in the scalar type: at the exact root the Newton map has zero
//! derivative in $e$, so one step makes the first derivatives exact and a second the second
//! derivatives (of the implicit function $e_1(F)$, $\partial e_1 / \partial F = R$).
//! The rotation itself ([`polar_rotation`]) is f64 only; the handwritten kernels use it.

use nalgebra::{Matrix3, SMatrix, Vector3};

use super::Lame;
use super::eigensystem::StretchHessian;
use super::invariants::{axial, cofactor, determinant, determinant_hessian, squared_norm, vec9};
use crate::scalar::{Scalar, re};

/// $\Psi(F)$, for any scalar.
pub fn energy_density<D: Scalar>(f: &Matrix3<D>, p: &Lame<D>) -> D {
    let (i_c, j) = (squared_norm(f), determinant(f));
    let e1 = signed_singular_value_sum(f);
    p.mu * (i_c - e1 * 2.0 + 3.0) + p.lambda * (j - 1.0) * (j - 1.0) * 0.5
}

/// The rotation $R$ and the symmetric factor $S = R^T F$ of the polar decomposition $F = RS$
/// with $\det R = +1$ (from the SVD, the sign of $J$ on the smallest singular value); NaN
/// matrices if the SVD does not converge (non-finite $F$).
pub fn polar_rotation(f: &Matrix3<f64>) -> (Matrix3<f64>, Matrix3<f64>) {
    let nan = Matrix3::from_element(f64::NAN);
    let Some(svd) = f.try_svd(true, true, f64::EPSILON, 200) else {
        return (nan, nan);
    };
    let (Some(mut u), Some(v_t)) = (svd.u, svd.v_t) else {
        return (nan, nan);
    };
    if (u * v_t).determinant() < 0.0 {
        let smallest = svd.singular_values.imin();
        u.column_mut(smallest).neg_mut();
    }
    let r = u * v_t;
    let s = r.transpose() * f;
    (r, (s + s.transpose()) * 0.5)
}

/// $e_1 = \operatorname{tr}(R^T F)$, the sum of the signed singular values, for any scalar
/// (module docs: the f64 SVD refined by Newton steps on its quartic in the scalar type).
pub fn signed_singular_value_sum<D: Scalar>(f: &Matrix3<D>) -> D {
    let (_, s) = polar_rotation(&f.map(|v| v.re()));
    let mut e = D::from(s.trace());
    let (i_c, j) = (squared_norm(f), determinant(f));
    let c = Matrix3::from_fn(|a, b| (0..3).fold(D::from(0.0), |sum, k| sum + f[(k, a)] * f[(k, b)]));
    let constant = (i_c * i_c - squared_norm(&c)) * 0.5;
    for _ in 0..3 {
        let shifted = e * e - i_c;
        let q = shifted * shifted * 0.25 - j * e * 2.0 - constant;
        let dq = e * shifted - j * 2.0;
        let step = q / dq;
        // The SVD's root is accurate: a large step means q has a (nearly) double root here,
        // where e_1 is not differentiable; keep the SVD's value rather than jump roots.
        let size = re(step).abs();
        if size.is_nan() || size > 1e-8 * (1.0 + re(e).abs()) {
            break;
        }
        e -= step;
    }
    e
}

/// $P = 2\mu(F - R) + \lambda(J - 1)\operatorname{cof} F$.
pub fn first_piola(f: &Matrix3<f64>, p: &Lame<f64>) -> Matrix3<f64> {
    let (r, _) = polar_rotation(f);
    (f - r) * (2.0 * p.mu) + cofactor(f) * (p.lambda * (f.determinant() - 1.0))
}

/// $\partial \operatorname{vec}(P) / \partial \operatorname{vec}(F) = 2\mu(I - \partial
/// \operatorname{vec}(R) / \partial \operatorname{vec}(F)) + \lambda g g^T + \lambda (J - 1)
/// \nabla^2 J$, $g = \operatorname{vec}(\operatorname{cof} F)$; see [`rotation_derivative`].
pub fn first_piola_derivative(f: &Matrix3<f64>, p: &Lame<f64>) -> SMatrix<f64, 9, 9> {
    let (r, s) = polar_rotation(f);
    let g = vec9(&cofactor(f));
    (SMatrix::<f64, 9, 9>::identity() - rotation_derivative(&r, &s)) * (2.0 * p.mu)
        + g * g.transpose() * p.lambda
        + determinant_hessian(f) * (p.lambda * (f.determinant() - 1.0))
}

/// $\partial \operatorname{vec}(R) / \partial \operatorname{vec}(F)$ of the polar decomposition
/// $F = RS$: differentiating, $R^T dF = \Omega S + dS$ with $\Omega = R^T dR$ skew and $dS$
/// symmetric, so $R^T dF - dF^T R = \Omega S + S \Omega = [(\operatorname{tr}(S) I - S)
/// \omega]_\times$ and $dR = R [\omega]_\times$. Singular (NaN or huge) where two signed
/// singular values sum to zero.
pub fn rotation_derivative(r: &Matrix3<f64>, s: &Matrix3<f64>) -> SMatrix<f64, 9, 9> {
    let m = Matrix3::identity() * s.trace() - s;
    let m_inv = m.try_inverse().unwrap_or_else(|| Matrix3::from_element(f64::NAN));
    let mut derivative = SMatrix::<f64, 9, 9>::zeros();
    for j in 0..3 {
        for i in 0..3 {
            // dF = E_ij: R^T dF has column j equal to row i of R.
            let mut a = Matrix3::zeros();
            a.set_column(j, &r.row(i).transpose());
            let omega = m_inv * axial(&(a - a.transpose()));
            derivative.set_column(i + 3 * j, &vec9(&(r * omega.cross_matrix())));
        }
    }
    derivative
}

/// $(\Psi_\mu, \Psi_\lambda) = (\|F - R\|_F^2, \frac12 (J - 1)^2)$.
pub fn parameter_gradient(f: &Matrix3<f64>) -> [f64; 2] {
    let (r, _) = polar_rotation(f);
    let j = f.determinant();
    [(f - r).norm_squared(), 0.5 * (j - 1.0) * (j - 1.0)]
}

/// $(\partial P/\partial\mu, \partial P/\partial\lambda) = (2(F - R), (J - 1)\operatorname{cof} F)$.
pub fn first_piola_parameter_derivative(f: &Matrix3<f64>) -> [Matrix3<f64>; 2] {
    let (r, _) = polar_rotation(f);
    [(f - r) * 2.0, cofactor(f) * (f.determinant() - 1.0)]
}

/// The eigensystem of $\partial^2\Psi/\partial F^2$ at signed singular values $\sigma$
/// ([`super::eigensystem`]): $\hat\Psi = \mu\sum_i(\sigma_i - 1)^2 + \frac\lambda2(J - 1)^2$,
/// $\hat\Psi_i = 2\mu(\sigma_i - 1) + \lambda(J - 1)\sigma_j\sigma_k$, so the flip of the pair
/// $(i, j)$ opposite $k$ is $2\mu - \lambda(J - 1)\sigma_k$ and the twist $2\mu -
/// \frac{4\mu}{\sigma_i + \sigma_j} + \lambda(J - 1)\sigma_k$ (unbounded where $\sigma_i +
/// \sigma_j = 0$, where the rotation jumps); $\partial^2\hat\Psi/\partial\sigma_i^2 = 2\mu +
/// \lambda(\sigma_j\sigma_k)^2$ and $\partial^2\hat\Psi/\partial\sigma_i\partial\sigma_j =
/// \lambda(2J - 1)\sigma_k$.
pub fn stretch_hessian(sigma: &Vector3<f64>, p: &Lame<f64>) -> StretchHessian {
    let j = sigma[0] * sigma[1] * sigma[2];
    StretchHessian {
        scaling: Matrix3::from_fn(|r, s| {
            if r == s {
                let pair = sigma[(r + 1) % 3] * sigma[(r + 2) % 3];
                2.0 * p.mu + p.lambda * pair * pair
            } else {
                p.lambda * (2.0 * j - 1.0) * sigma[3 - r - s]
            }
        }),
        flip: std::array::from_fn(|k| 2.0 * p.mu - p.lambda * (j - 1.0) * sigma[k]),
        twist: std::array::from_fn(|k| {
            let sum = sigma[(k + 1) % 3] + sigma[(k + 2) % 3];
            2.0 * p.mu - 4.0 * p.mu / sum + p.lambda * (j - 1.0) * sigma[k]
        }),
    }
}
