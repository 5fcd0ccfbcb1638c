use super::Barrier;
use crate::scalar::{Scalar, constant, re};

/// The cubic barrier of Ando 2024: $b(d) = -\frac{2}{3 \hat d} (d - \hat d)^3$ on $d < \hat d$,
/// 0 on $d \ge \hat d$. A polynomial with no pole: it stays finite at $d \le 0$, where it is
/// continued (as IPC Toolkit does). Units $\hat d^2$.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct CubicBarrier;

impl Barrier for CubicBarrier {
    fn value<D: Scalar>(&self, d: D, dhat: f64) -> D {
        if re(d) >= dhat {
            return constant(0.0);
        }
        let d_minus_dhat = d - dhat;
        d_minus_dhat * d_minus_dhat * d_minus_dhat * (-2.0 / (3.0 * dhat))
    }

    /// $b' = -\frac{2}{\hat d} (d - \hat d)^2$.
    fn first_derivative(&self, d: f64, dhat: f64) -> f64 {
        if d >= dhat {
            return 0.0;
        }
        let d_minus_dhat = d - dhat;
        -2.0 / dhat * d_minus_dhat * d_minus_dhat
    }

    /// $b'' = -\frac{4}{\hat d} (d - \hat d)$.
    fn second_derivative(&self, d: f64, dhat: f64) -> f64 {
        if d >= dhat {
            return 0.0;
        }
        -4.0 / dhat * (d - dhat)
    }

    fn units(&self, dhat: f64) -> f64 {
        dhat * dhat
    }
}
