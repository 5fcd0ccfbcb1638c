/// How a local Hessian is made positive semi-definite (IPC Toolkit's `PSDProjectionMethod`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum PSDProjectionMethod {
    /// No projection: the matrix is returned as it is.
    None,
    /// Negative eigenvalues are set to zero (the nearest PSD matrix in the Frobenius norm).
    #[default]
    Clamp,
    /// Negative eigenvalues are flipped to their absolute value.
    Abs,
}

impl PSDProjectionMethod {
    /// What the projection makes of an eigenvalue `lambda`.
    #[inline]
    pub(crate) fn map_eigenvalue(self, lambda: f64) -> f64 {
        match self {
            PSDProjectionMethod::None => lambda,
            PSDProjectionMethod::Clamp => {
                if lambda < 0.0 {
                    0.0
                } else {
                    lambda
                }
            }
            PSDProjectionMethod::Abs => lambda.abs(),
        }
    }
}
