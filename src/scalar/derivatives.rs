/// Which derivatives assembly uses: the closed-form f64 kernels or forward-mode autodiff.
///
/// Both are computed from the same generic energy; `Handwritten` is fast, `Autodiff` is
/// correct by construction. A whole simulation can run on either path to compare them.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Derivatives {
    /// Closed-form gradient and Hessian written in f64 (the default).
    #[default]
    Handwritten,
    /// Gradient and Hessian from num-dual (dual and hyper-dual numbers).
    Autodiff,
}
