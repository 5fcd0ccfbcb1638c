/// The largest relative errors a [`KernelReport`](super::KernelReport) may show to pass.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerances {
    /// Handwritten gradient and Hessian vs autodiff (both are exact formulas: tight).
    pub handwritten_vs_autodiff: f64,
    /// Autodiff vs central differences (truncation and rounding of the differences: loose).
    pub autodiff_vs_finite_difference: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Self { handwritten_vs_autodiff: 1e-8, autodiff_vs_finite_difference: 1e-5 }
    }
}
