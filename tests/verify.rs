use diffipc::scalar::{Energy, Handwritten, Scalar};
use diffipc::verify::{CheckOptions, KernelReport, Report, Tolerances, builtin_report, finite_difference_steps};
use nalgebra::{SMatrix, SVector};

#[test]
fn every_builtin_kernel_is_within_tolerance() {
    let report = builtin_report(60, 7);
    let tolerances = Tolerances::default();
    assert!(report.within(&tolerances), "failing rows: {:?}\n{report}", report.failing(&tolerances));
    assert!(report.rows.iter().all(|row| row.samples == 60 && row.handwritten_seconds_per_call.is_some()));
}

/// x0² x1 with a gradient that forgets a factor 2.
struct WrongGradient;

impl Energy<2> for WrongGradient {
    fn value<D: Scalar>(&self, x: &SVector<D, 2>) -> D {
        x[0] * x[0] * x[1]
    }
}

impl Handwritten<2> for WrongGradient {
    fn gradient(&self, x: &SVector<f64, 2>) -> SVector<f64, 2> {
        SVector::<f64, 2>::new(x[0] * x[1], x[0] * x[0])
    }
    fn hessian(&self, x: &SVector<f64, 2>) -> SMatrix<f64, 2, 2> {
        SMatrix::<f64, 2, 2>::new(2.0 * x[1], 2.0 * x[0], 2.0 * x[0], 0.0)
    }
}

/// A Hessian that is NaN: the report must fail it, not drop the NaN.
struct NanHessian;

impl Energy<1> for NanHessian {
    fn value<D: Scalar>(&self, x: &SVector<D, 1>) -> D {
        x[0] * x[0]
    }
}

impl Handwritten<1> for NanHessian {
    fn gradient(&self, x: &SVector<f64, 1>) -> SVector<f64, 1> {
        x * 2.0
    }
    fn hessian(&self, _: &SVector<f64, 1>) -> SMatrix<f64, 1, 1> {
        SMatrix::<f64, 1, 1>::new(f64::NAN)
    }
}

#[test]
fn a_wrong_or_nan_kernel_is_a_failing_row() {
    let samples = [SVector::<f64, 2>::new(0.5, 2.0), SVector::<f64, 2>::new(-1.0, 3.0)];
    let options = CheckOptions::default();
    let mut report = Report::new();
    report
        .add_handwritten("wrong gradient", &WrongGradient, &samples, &options)
        .add_handwritten("nan hessian", &NanHessian, &[SVector::<f64, 1>::new(1.0)], &options)
        .add_autodiff_only("autodiff only", &WrongGradient, &samples, &options);
    let failing: Vec<&str> = report.failing(&Tolerances::default()).iter().map(|row| row.name.as_str()).collect();
    assert_eq!(failing, ["wrong gradient", "nan hessian"]);
    assert!(!report.within(&Tolerances::default()));
    let wrong = &report.rows[0];
    assert!((wrong.worst_gradient_handwritten_vs_autodiff.unwrap() - 0.5).abs() < 1e-12);
    assert!(wrong.worst_hessian_handwritten_vs_autodiff.unwrap() < 1e-14);
    assert!(report.rows[1].worst_hessian_handwritten_vs_autodiff.unwrap().is_nan());
    let autodiff_only = &report.rows[2];
    assert!(autodiff_only.worst_gradient_handwritten_vs_autodiff.is_none());
    assert!(autodiff_only.within(&Tolerances::default()));
    let table = report.to_string();
    assert!(table.contains("wrong gradient") && table.contains("autodiff only"), "{table}");
}

#[test]
fn a_row_without_samples_fails() {
    let row = KernelReport::handwritten("empty", &NanHessian, &[], &CheckOptions::default());
    assert!(!row.within(&Tolerances::default()));
    assert!(!Report::new().within(&Tolerances::default()));
}

#[test]
fn finite_difference_steps_span_the_default_step_down_to_the_input_scale() {
    let options = CheckOptions::default();
    let steps = finite_difference_steps(&SVector::<f64, 1>::new(1e-3), &options);
    assert_eq!(steps.len(), 8);
    assert_eq!(steps[0], 1e-6);
    assert!((steps[7] / 1e-13 - 1.0).abs() < 1e-9);
    let unit = finite_difference_steps(&SVector::<f64, 2>::new(0.0, 5.0), &options);
    assert_eq!(unit.len(), 5);
    assert_eq!(finite_difference_steps(&SVector::<f64, 2>::zeros(), &options), [1e-6]);
}
