use nalgebra::{SMatrix, SVector};

/// Central-difference gradient of `f` at `x` with step `h`: $(f(x + h e_i) - f(x - h e_i)) / 2h$.
pub fn finite_difference_gradient<F, const N: usize>(f: F, x: &SVector<f64, N>, h: f64) -> SVector<f64, N>
where
    F: Fn(&SVector<f64, N>) -> f64,
{
    let mut g = SVector::<f64, N>::zeros();
    let mut y = *x;
    for i in 0..N {
        y[i] = x[i] + h;
        let fp = f(&y);
        y[i] = x[i] - h;
        let fm = f(&y);
        y[i] = x[i];
        g[i] = (fp - fm) / (2.0 * h);
    }
    g
}

/// Central-difference Jacobian of the gradient `grad` at `x` with step `h`, symmetrised.
pub fn finite_difference_hessian<F, const N: usize>(grad: F, x: &SVector<f64, N>, h: f64) -> SMatrix<f64, N, N>
where
    F: Fn(&SVector<f64, N>) -> SVector<f64, N>,
{
    let mut hess = SMatrix::<f64, N, N>::zeros();
    let mut y = *x;
    for i in 0..N {
        y[i] = x[i] + h;
        let gp = grad(&y);
        y[i] = x[i] - h;
        let gm = grad(&y);
        y[i] = x[i];
        hess.set_column(i, &((gp - gm) / (2.0 * h)));
    }
    (hess + hess.transpose()) * 0.5
}
