use super::Barrier;
use super::log_ratio::log_ratio;
use crate::scalar::{Scalar, constant, re};

/// The normalized clamped log barrier of Li et al. 2023:
/// $b(d) = -(d / \hat d - 1)^2 \ln(d / \hat d)$ on $0 < d < \hat d$, 0 on $d \ge \hat d$,
/// `+inf` (with zero derivatives) on $d \le 0$. It is the clamped log barrier divided by
/// $\hat d^2$, hence unitless (units 1).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct NormalizedClampedLogBarrier;

impl Barrier for NormalizedClampedLogBarrier {
    fn value<D: Scalar>(&self, d: D, dhat: f64) -> D {
        if re(d) <= 0.0 {
            return constant(f64::INFINITY);
        }
        if re(d) >= dhat {
            return constant(0.0);
        }
        let x_minus_1 = (d - dhat) / dhat;
        -(x_minus_1 * x_minus_1) * log_ratio(d, dhat)
    }

    fn first_derivative(&self, d: f64, dhat: f64) -> f64 {
        super::barrier_first_derivative(d, dhat) / (dhat * dhat)
    }

    fn second_derivative(&self, d: f64, dhat: f64) -> f64 {
        super::barrier_second_derivative(d, dhat) / (dhat * dhat)
    }

    fn units(&self, _dhat: f64) -> f64 {
        1.0
    }
}
