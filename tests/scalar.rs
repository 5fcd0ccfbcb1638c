use diffipc::scalar::{Energy, Scalar, autodiff_gradient, autodiff_hessian};
use nalgebra::SVector;

struct Rosenbrock;

impl Energy<2> for Rosenbrock {
    fn value<D: Scalar>(&self, x: &SVector<D, 2>) -> D {
        let a = D::from(1.0) - x[0];
        let b = x[1] - x[0] * x[0];
        a * a + b * b * 100.0
    }
}

#[test]
fn autodiff_of_a_user_energy_matches_its_closed_form() {
    let x = SVector::<f64, 2>::new(0.3, -0.7);
    let (f, g, h) = autodiff_hessian(&Rosenbrock, &x);
    let (f1, g1) = autodiff_gradient(&Rosenbrock, &x);
    let (x0, x1) = (x[0], x[1]);
    assert_eq!(f, f1);
    assert!((f - ((1.0 - x0).powi(2) + 100.0 * (x1 - x0 * x0).powi(2))).abs() < 1e-12);
    let gx = -2.0 * (1.0 - x0) - 400.0 * x0 * (x1 - x0 * x0);
    let gy = 200.0 * (x1 - x0 * x0);
    assert!((g[0] - gx).abs() < 1e-12 && (g1[1] - gy).abs() < 1e-12);
    assert!((h[(0, 0)] - (2.0 - 400.0 * x1 + 1200.0 * x0 * x0)).abs() < 1e-10);
    assert!((h[(0, 1)] + 400.0 * x0).abs() < 1e-12 && (h[(1, 1)] - 200.0).abs() < 1e-12);
}

#[test]
fn verify_finds_autodiff_of_a_user_energy_equal_to_finite_differences() {
    let x = SVector::<f64, 2>::new(0.3, -0.7);
    let check = diffipc::verify::check_autodiff_at(&Rosenbrock, &x, &Default::default());
    assert!(check.gradient_autodiff_vs_finite_difference < 1e-6, "{check:?}");
    assert!(check.hessian_autodiff_vs_finite_difference < 1e-6, "{check:?}");
}
