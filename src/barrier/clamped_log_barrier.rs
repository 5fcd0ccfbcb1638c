use super::Barrier;
use super::log_ratio::log_ratio;
use crate::scalar::{Scalar, constant, re};

/// The smoothly clamped log barrier of Li et al. 2020:
/// $b(d) = -(d - \hat d)^2 \ln(d / \hat d)$ on $0 < d < \hat d$, 0 on $d \ge \hat d$,
/// `+inf` (with zero derivatives) on $d \le 0$. Units $\hat d^2$.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct ClampedLogBarrier;

impl Barrier for ClampedLogBarrier {
    #[inline(always)]
    fn value<D: Scalar>(&self, d: D, dhat: f64) -> D {
        if re(d) <= 0.0 {
            return constant(f64::INFINITY);
        }
        if re(d) >= dhat {
            return constant(0.0);
        }
        let d_minus_dhat = d - dhat;
        -(d_minus_dhat * d_minus_dhat) * log_ratio(d, dhat)
    }

    #[inline(always)]
    fn first_derivative(&self, d: f64, dhat: f64) -> f64 {
        barrier_first_derivative(d, dhat)
    }

    fn second_derivative(&self, d: f64, dhat: f64) -> f64 {
        barrier_second_derivative(d, dhat)
    }

    /// One logarithm for both, each formula as in `value` and `barrier_first_derivative`.
    #[inline(always)]
    fn value_and_first_derivative(&self, d: f64, dhat: f64) -> (f64, f64) {
        if d <= 0.0 {
            return (f64::INFINITY, 0.0);
        }
        if d >= dhat {
            return (0.0, 0.0);
        }
        let log = log_ratio(d, dhat);
        let d_minus_dhat = d - dhat;
        (-(d_minus_dhat * d_minus_dhat) * log, (dhat - d) * (2.0 * log + (d - dhat) / d))
    }

    fn units(&self, dhat: f64) -> f64 {
        dhat * dhat
    }
}

/// The clamped log barrier $b(d) = -(d - \hat d)^2 \ln(d / \hat d)$ (see [`ClampedLogBarrier`]).
pub fn barrier(d: f64, dhat: f64) -> f64 {
    ClampedLogBarrier.value(d, dhat)
}

/// $b'(d) = (\hat d - d)\,(2 \ln(d / \hat d) + (d - \hat d) / d)$ of the clamped log barrier
/// on $0 < d < \hat d$, 0 elsewhere.
#[inline(always)]
pub fn barrier_first_derivative(d: f64, dhat: f64) -> f64 {
    if d <= 0.0 || d >= dhat {
        return 0.0;
    }
    // Both bracketed terms are negative on (0, dhat): no cancellation near dhat.
    (dhat - d) * (2.0 * log_ratio(d, dhat) + (d - dhat) / d)
}

/// $b''(d) = -2 \ln(d / \hat d) + (\hat d - d)(\hat d + 3 d) / d^2$ of the clamped log barrier
/// on $0 < d < \hat d$, 0 elsewhere.
pub fn barrier_second_derivative(d: f64, dhat: f64) -> f64 {
    if d <= 0.0 || d >= dhat {
        return 0.0;
    }
    // Both terms are positive on (0, dhat), so b'' -> 0 at dhat without cancellation.
    -2.0 * log_ratio(d, dhat) + (dhat - d) * (dhat + 3.0 * d) / (d * d)
}
