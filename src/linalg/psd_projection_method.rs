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
