//! The smooth friction mollifier $f_0$ of IPC (Li et al. 2020) and its derivatives.

use nalgebra::{SMatrix, SVector};

use crate::scalar::{Energy, Handwritten, Scalar, constant, re, select};

/// $f_0(y) = -y^3 / (3 \epsilon_v^2) + y^2 / \epsilon_v + \epsilon_v / 3$ for $y < \epsilon_v$,
/// $y$ from `eps_v` on: a $C^1$ stand-in for $|y|$ of the tangential speed $y \ge 0$.
pub fn smooth_friction_f0<D: Scalar>(y: D, eps_v: f64) -> D {
    if re(y) >= eps_v {
        return y;
    }
    y * y * (constant::<D>(1.0 / eps_v) - y * (1.0 / (3.0 * eps_v * eps_v))) + eps_v / 3.0
}

/// $f_1(y) = f_0'(y) = 2 y / \epsilon_v - y^2 / \epsilon_v^2$ below `eps_v`, 1 from it on.
pub fn smooth_friction_f1<D: Scalar>(y: D, eps_v: f64) -> D {
    if re(y) >= eps_v {
        return constant(1.0);
    }
    y * (constant::<D>(2.0 / eps_v) - y * (1.0 / (eps_v * eps_v)))
}

/// $f_2(y) = f_0''(y) = 2 / \epsilon_v - 2 y / \epsilon_v^2$ below `eps_v`, 0 from it on.
pub fn smooth_friction_f2<D: Scalar>(y: D, eps_v: f64) -> D {
    if re(y) >= eps_v {
        return constant(0.0);
    }
    constant::<D>(2.0 / eps_v) - y * (2.0 / (eps_v * eps_v))
}

/// $f_1(y) / y = 2 / \epsilon_v - y / \epsilon_v^2$ below `eps_v`, $1 / y$ from it on; finite
/// at $y = 0$, which is why the gradient of the friction potential uses it.
pub fn smooth_friction_f1_over_x<D: Scalar>(y: D, eps_v: f64) -> D {
    // Both pieces computed, then picked (see `select`); 1 / y is infinite at 0, not picked.
    select(re(y) >= eps_v, y.recip(), constant::<D>(2.0 / eps_v) - y * (1.0 / (eps_v * eps_v)))
}

/// $(f_2(y)\, y - f_1(y)) / y^3 = -1 / (y \epsilon_v^2)$ below `eps_v`, $-1 / y^3$ from it on
/// (the coefficient of $u u^T$ in the Hessian of $f_0(\lVert u \rVert)$; $-\infty$ at $y = 0$).
pub fn smooth_friction_f2_x_minus_f1_over_x3<D: Scalar>(y: D, eps_v: f64) -> D {
    if re(y) >= eps_v {
        return -(y * y * y).recip();
    }
    -(y * (eps_v * eps_v)).recip()
}

/// $f_0(y)$ with threshold `eps_v` as an [`Energy<1>`] of $y$, its handwritten derivatives
/// being $f_1$ and $f_2$.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SmoothFrictionMollifier {
    /// The velocity threshold $\epsilon_v$.
    pub eps_v: f64,
}

impl Energy<1> for SmoothFrictionMollifier {
    fn value<D: Scalar>(&self, y: &SVector<D, 1>) -> D {
        smooth_friction_f0(y[0], self.eps_v)
    }
}

impl Handwritten<1> for SmoothFrictionMollifier {
    fn gradient(&self, y: &SVector<f64, 1>) -> SVector<f64, 1> {
        SVector::from_element(smooth_friction_f1(y[0], self.eps_v))
    }
    fn hessian(&self, y: &SVector<f64, 1>) -> SMatrix<f64, 1, 1> {
        SMatrix::from_element(smooth_friction_f2(y[0], self.eps_v))
    }
}
