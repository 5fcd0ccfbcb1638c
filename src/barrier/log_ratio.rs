use crate::scalar::{Scalar, re};

/// $\ln(a / b)$ for $a, b > 0$, accurate also when `a` is close to `b`.
///
/// Near $a = b$ the rounding of `a / b` would dominate the tiny logarithm (IPC Toolkit loses up
/// to 5 digits there), so from `a >= b / 2` on, where `a - b` is exact (Sterbenz), it is
/// $\operatorname{ln\\_1p}((a - b) / b)$. Below that `ln_1p` would suffer near its pole instead.
#[inline(always)]
pub(crate) fn log_ratio<D: Scalar>(a: D, b: f64) -> D {
    if re(a) < 0.5 * b { (a / b).ln() } else { ((a - b) / b).ln_1p() }
}
