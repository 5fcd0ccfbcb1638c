//! The static-to-kinetic friction coefficient blend $\mu(y)$ of IPC Toolkit and the
//! mollifier products $\mu f_1$, their antiderivative and derivatives.
//!
//! With $z = y / \epsilon_v$ and $\Delta = \mu_k - \mu_s$, $\mu(y) = \mu_s + \Delta\, g(z)$,
//! $g(z) = 2 z^2$ on $[0, 1/2)$, $1 - 2 (1 - z)^2$ on $[1/2, 1)$ and 1 from $z = 1$ on: a $C^1$
//! blend from $\mu_s$ at rest to $\mu_k$ from the velocity threshold on.

use nalgebra::{SMatrix, SVector};

use super::smooth_friction_mollifier::{
    smooth_friction_f1, smooth_friction_f1_over_x, smooth_friction_f2, smooth_friction_f2_x_minus_f1_over_x3,
};
use crate::scalar::{Energy, Handwritten, Scalar, constant, re, select};

/// $\mu(y) = \mu_s + (\mu_k - \mu_s)\, g(y / \epsilon_v)$ (see the module), for `y` $\ge 0$.
pub fn smooth_mu<D: Scalar>(y: D, mu_s: f64, mu_k: f64, eps_v: f64) -> D {
    if mu_k == mu_s {
        // Δ = 0: the blend's term is 0, so this rounds the same.
        return constant(mu_s);
    }
    let z = y * (1.0 / eps_v);
    let r = -z + 1.0;
    let rising = select(re(z) < 0.5, z * z * 2.0, -(r * r * 2.0) + 1.0);
    select(re(z) >= 1.0, constant(1.0), rising) * (mu_k - mu_s) + mu_s
}

/// $\mu'(y)$: $4 \Delta z / \epsilon_v$ below $z = 1/2$, $4 \Delta (1 - z) / \epsilon_v$ up to
/// $z = 1$, 0 from it on.
pub fn smooth_mu_derivative<D: Scalar>(y: D, mu_s: f64, mu_k: f64, eps_v: f64) -> D {
    let z = y * (1.0 / eps_v);
    let scale = 4.0 * (mu_k - mu_s) / eps_v;
    if re(z) >= 1.0 {
        constant(0.0)
    } else if re(z) < 0.5 {
        z * scale
    } else {
        (-z + 1.0) * scale
    }
}

/// $\mu''(y)$: $4 \Delta / \epsilon_v^2$ below $z = 1/2$, $-4 \Delta / \epsilon_v^2$ up to $z = 1$,
/// 0 from it on.
pub fn smooth_mu_second_derivative(y: f64, mu_s: f64, mu_k: f64, eps_v: f64) -> f64 {
    let z = y / eps_v;
    let scale = 4.0 * (mu_k - mu_s) / (eps_v * eps_v);
    if z >= 1.0 {
        0.0
    } else if z < 0.5 {
        scale
    } else {
        -scale
    }
}

/// $\int \mu(y) f_1(y)\, dy$, fixed so that it equals $\mu_k y$ from $\epsilon_v$ on (so it
/// is $\mu f_0$ when $\mu_s = \mu_k = \mu$).
///
/// Below $\epsilon_v$: $\mu_k \epsilon_v + \epsilon_v [\mu_s (F(z) - 2/3) + \Delta (G(z) - 7/16)]$,
/// $F(z) = z^2 - z^3/3 = \int_0^z f_1$, $G(z) = \int_0^z g f_1$: $z^4 - 2 z^5 / 5$ below $z = 1/2$,
/// $-z^2 + 3 z^3 - 2 z^4 + 2 z^5 / 5 + 3/80$ above.
pub fn smooth_mu_f0<D: Scalar>(y: D, mu_s: f64, mu_k: f64, eps_v: f64) -> D {
    // Both pieces and the constant tail computed, then picked (see `select`).
    let z = y * (1.0 / eps_v);
    let z2 = z * z;
    let f = z2 * (-z * (1.0 / 3.0) + 1.0) - 2.0 / 3.0;
    let below = if mu_k == mu_s {
        // Δ = 0: G's term is 0 (G is finite), so skipping it rounds the same.
        f * mu_s + mu_k
    } else {
        let g =
            select(re(z) < 0.5, z2 * z2 * (-z * 0.4 + 1.0), z2 * (z * (z * (z * 0.4 - 2.0) + 3.0) - 1.0) + 3.0 / 80.0)
                - 7.0 / 16.0;
        f * mu_s + g * (mu_k - mu_s) + mu_k
    };
    select(re(y) >= eps_v, y * mu_k, below * eps_v)
}

/// [`smooth_mu_f0`] at rest ($y = 0$): $\epsilon_v (\mu_k - 2 \mu_s / 3 - 7 \Delta / 16)$, the
/// same operations on the same numbers, so the same rounding.
pub fn smooth_mu_f0_at_rest(mu_s: f64, mu_k: f64, eps_v: f64) -> f64 {
    (-(2.0 / 3.0) * mu_s + -(7.0 / 16.0) * (mu_k - mu_s) + mu_k) * eps_v
}

/// $\mu(y) f_1(y)$, the derivative of [`smooth_mu_f0`].
pub fn smooth_mu_f1<D: Scalar>(y: D, mu_s: f64, mu_k: f64, eps_v: f64) -> D {
    smooth_mu(y, mu_s, mu_k, eps_v) * smooth_friction_f1(y, eps_v)
}

/// $(\mu f_1)'(y) = \mu'(y) f_1(y) + \mu(y) f_2(y)$.
pub fn smooth_mu_f2<D: Scalar>(y: D, mu_s: f64, mu_k: f64, eps_v: f64) -> D {
    smooth_mu_derivative(y, mu_s, mu_k, eps_v) * smooth_friction_f1(y, eps_v)
        + smooth_mu(y, mu_s, mu_k, eps_v) * smooth_friction_f2(y, eps_v)
}

/// $\mu(y) f_1(y) / y$, finite at $y = 0$.
pub fn smooth_mu_f1_over_x<D: Scalar>(y: D, mu_s: f64, mu_k: f64, eps_v: f64) -> D {
    smooth_mu(y, mu_s, mu_k, eps_v) * smooth_friction_f1_over_x(y, eps_v)
}

/// $((\mu f_1)'(y)\, y - \mu(y) f_1(y)) / y^3 = \mu'(y) f_1(y) / y^2 + \mu(y) (f_2 y - f_1) / y^3$.
pub fn smooth_mu_f2_x_minus_mu_f1_over_x3<D: Scalar>(y: D, mu_s: f64, mu_k: f64, eps_v: f64) -> D {
    let mu = smooth_mu(y, mu_s, mu_k, eps_v);
    let rest = mu * smooth_friction_f2_x_minus_f1_over_x3(y, eps_v);
    if re(y) >= eps_v {
        return rest;
    }
    // μ' f₁ / y² = (μ' / y)(f₁ / y), both finite at 0.
    let mu_derivative_over_y = if re(y) < 0.5 * eps_v {
        constant::<D>(4.0 * (mu_k - mu_s) / (eps_v * eps_v))
    } else {
        smooth_mu_derivative(y, mu_s, mu_k, eps_v) / y
    };
    mu_derivative_over_y * smooth_friction_f1_over_x(y, eps_v) + rest
}

/// $\mu(y)$ as an [`Energy<1>`] of $y$ with handwritten $\mu'$ and $\mu''$.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SmoothMu {
    /// The static coefficient $\mu_s$.
    pub mu_s: f64,
    /// The kinetic coefficient $\mu_k$.
    pub mu_k: f64,
    /// The velocity threshold $\epsilon_v$.
    pub eps_v: f64,
}

impl Energy<1> for SmoothMu {
    fn value<D: Scalar>(&self, y: &SVector<D, 1>) -> D {
        smooth_mu(y[0], self.mu_s, self.mu_k, self.eps_v)
    }
}

impl Handwritten<1> for SmoothMu {
    fn gradient(&self, y: &SVector<f64, 1>) -> SVector<f64, 1> {
        SVector::from_element(smooth_mu_derivative(y[0], self.mu_s, self.mu_k, self.eps_v))
    }
    fn hessian(&self, y: &SVector<f64, 1>) -> SMatrix<f64, 1, 1> {
        SMatrix::from_element(smooth_mu_second_derivative(y[0], self.mu_s, self.mu_k, self.eps_v))
    }
}

/// [`smooth_mu_f0`] as an [`Energy<1>`] of $y$ with handwritten derivatives
/// [`smooth_mu_f1`] and [`smooth_mu_f2`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SmoothMuMollifier {
    /// The static coefficient $\mu_s$.
    pub mu_s: f64,
    /// The kinetic coefficient $\mu_k$.
    pub mu_k: f64,
    /// The velocity threshold $\epsilon_v$.
    pub eps_v: f64,
}

impl Energy<1> for SmoothMuMollifier {
    fn value<D: Scalar>(&self, y: &SVector<D, 1>) -> D {
        smooth_mu_f0(y[0], self.mu_s, self.mu_k, self.eps_v)
    }
}

impl Handwritten<1> for SmoothMuMollifier {
    fn gradient(&self, y: &SVector<f64, 1>) -> SVector<f64, 1> {
        SVector::from_element(smooth_mu_f1(y[0], self.mu_s, self.mu_k, self.eps_v))
    }
    fn hessian(&self, y: &SVector<f64, 1>) -> SMatrix<f64, 1, 1> {
        SMatrix::from_element(smooth_mu_f2(y[0], self.mu_s, self.mu_k, self.eps_v))
    }
}
