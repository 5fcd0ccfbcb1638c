use super::Barrier;
use super::log_ratio::log_ratio;
use crate::scalar::{Scalar, constant, re};

/// The clamped log-squared barrier of Huang et al. 2024:
/// $b(d) = (d - \hat d)^2 \ln^2(d / \hat d)$ on $0 < d < \hat d$, 0 on $d \ge \hat d$,
/// `+inf` (with zero derivatives) on $d \le 0$. Units $\hat d^2$.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct ClampedLogSqBarrier;

impl Barrier for ClampedLogSqBarrier {
    fn value<D: Scalar>(&self, d: D, dhat: f64) -> D {
        if re(d) <= 0.0 {
            return constant(f64::INFINITY);
        }
        if re(d) >= dhat {
            return constant(0.0);
        }
        let d_minus_dhat_log = (d - dhat) * log_ratio(d, dhat);
        d_minus_dhat_log * d_minus_dhat_log
    }

    /// $b' = 2 (d - \hat d) L (L + (d - \hat d) / d)$ with $L = \ln(d / \hat d)$.
    fn first_derivative(&self, d: f64, dhat: f64) -> f64 {
        if d <= 0.0 || d >= dhat {
            return 0.0;
        }
        let log = log_ratio(d, dhat);
        let d_minus_dhat = d - dhat;
        2.0 * d_minus_dhat * log * (log + d_minus_dhat / d)
    }

    /// $b'' = 2 L^2 + 8 (d - \hat d) L / d + 2 (d - \hat d)^2 (1 - L) / d^2$ with
    /// $L = \ln(d / \hat d)$; every term is positive on $(0, \hat d)$.
    fn second_derivative(&self, d: f64, dhat: f64) -> f64 {
        if d <= 0.0 || d >= dhat {
            return 0.0;
        }
        let log = log_ratio(d, dhat);
        let ratio = (d - dhat) / d;
        2.0 * log * log + 8.0 * ratio * log + 2.0 * ratio * ratio * (1.0 - log)
    }

    fn units(&self, dhat: f64) -> f64 {
        dhat * dhat
    }
}
