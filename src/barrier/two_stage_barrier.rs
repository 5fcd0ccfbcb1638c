use super::Barrier;
use super::log_ratio::log_ratio;
use crate::scalar::{Scalar, constant, re};

/// The two-stage activation barrier of Chen et al. 2025:
/// $b(d) = -\frac{\hat d^2}{4} (\ln(2 d / \hat d) - \frac12)$ on $0 < d < \hat d / 2$,
/// $\frac12 (\hat d - d)^2$ on $\hat d / 2 \le d < \hat d$, 0 on $d \ge \hat d$. It is $C^2$ at
/// $\hat d / 2$ (value $\hat d^2 / 8$, slope $-\hat d / 2$, curvature 1). Units $\hat d^2$.
///
/// On $d \le 0$ it returns `+inf` with zero derivatives, like the other logarithmic barriers;
/// IPC Toolkit 1.6.1 returns NaN there (the log of a negative number) and at $d = 0$ the
/// derivatives $-\infty$ and $+\infty$.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct TwoStageBarrier;

impl Barrier for TwoStageBarrier {
    fn value<D: Scalar>(&self, d: D, dhat: f64) -> D {
        let r = re(d);
        if r <= 0.0 {
            constant(f64::INFINITY)
        } else if r < 0.5 * dhat {
            (log_ratio(d * 2.0, dhat) - 0.5) * (-0.25 * dhat * dhat)
        } else if r < dhat {
            let dhat_minus_d = -(d - dhat);
            dhat_minus_d * dhat_minus_d * 0.5
        } else {
            constant(0.0)
        }
    }

    /// $b' = -\hat d^2 / (4 d)$ below $\hat d / 2$, $d - \hat d$ above.
    fn first_derivative(&self, d: f64, dhat: f64) -> f64 {
        if d <= 0.0 || d >= dhat {
            0.0
        } else if d < 0.5 * dhat {
            -0.25 * dhat * dhat / d
        } else {
            d - dhat
        }
    }

    /// $b'' = \hat d^2 / (4 d^2)$ below $\hat d / 2$, 1 above.
    fn second_derivative(&self, d: f64, dhat: f64) -> f64 {
        if d <= 0.0 || d >= dhat {
            0.0
        } else if d < 0.5 * dhat {
            let ratio = 0.5 * dhat / d;
            ratio * ratio
        } else {
            1.0
        }
    }

    fn units(&self, dhat: f64) -> f64 {
        dhat * dhat
    }
}
