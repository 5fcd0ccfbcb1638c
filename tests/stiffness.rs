use diffipc::barrier::{ClampedLogBarrier, CubicBarrier};
use diffipc::stiffness::{initial_barrier_stiffness, update_barrier_stiffness};

// Reference values printed by ipctk 1.6.1's initial_barrier_stiffness on the same inputs.
#[test]
fn initial_stiffness_equals_ipctk() {
    let grad_energy = [1.0, -2.0, 0.5, 3.0];
    let grad_barrier = [-1e-6, 2e-6, 0.0, -1e-6];
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-14 * b.abs();
    // The gradient ratio -gE.gB / |gB|^2 = 8e-6 / 6e-12 lies inside [kappa_min, kappa_max].
    let (kappa, max_kappa) =
        initial_barrier_stiffness(1.3603, &ClampedLogBarrier, 1e-3, 0.1, &grad_energy, &grad_barrier, 1e11, 0.0)
            .unwrap();
    assert!(close(kappa, 1333333.3333333335) && close(max_kappa, 46260402.23287981), "{kappa} {max_kappa}");
    // With thickness and a heavier body the ratio is below kappa_min: kappa = kappa_min.
    let (kappa, max_kappa) =
        initial_barrier_stiffness(1.3603, &ClampedLogBarrier, 1e-3, 10.0, &grad_energy, &grad_barrier, 1e11, 1e-4)
            .unwrap();
    assert!(close(kappa, 128483057.6861912) && close(max_kappa, 12848305768.61912), "{kappa} {max_kappa}");
}

#[test]
fn stiffness_lies_between_its_bounds_and_takes_the_gradient_ratio_inside() {
    let grad_barrier = [1.0, 0.0];
    let (kappa_min, max_kappa) =
        initial_barrier_stiffness(1.0, &CubicBarrier, 1e-2, 1.0, &[0.0, 0.0], &grad_barrier, 1e11, 0.0).unwrap();
    let ratio = 10.0 * kappa_min;
    let (kappa, _) =
        initial_barrier_stiffness(1.0, &CubicBarrier, 1e-2, 1.0, &[-ratio, 0.0], &grad_barrier, 1e11, 0.0).unwrap();
    assert!((kappa - ratio).abs() <= 1e-12 * ratio);
    let (kappa, _) =
        initial_barrier_stiffness(1.0, &CubicBarrier, 1e-2, 1.0, &[-1e3 * ratio, 0.0], &grad_barrier, 1e11, 0.0)
            .unwrap();
    assert_eq!(kappa, max_kappa);
}

#[test]
fn stiffness_doubles_only_while_a_tiny_gap_closes() {
    let eps = (1e-9f64 * 2.0).powi(2);
    assert_eq!(update_barrier_stiffness(0.5 * eps, 0.25 * eps, 1e9, 10.0, 2.0, 1e-9, 0.0), 20.0);
    assert_eq!(update_barrier_stiffness(0.5 * eps, 0.25 * eps, 15.0, 10.0, 2.0, 1e-9, 0.0), 15.0);
    assert_eq!(update_barrier_stiffness(0.25 * eps, 0.5 * eps, 1e9, 10.0, 2.0, 1e-9, 0.0), 10.0);
    assert_eq!(update_barrier_stiffness(2.0 * eps, 0.5 * eps, 1e9, 10.0, 2.0, 1e-9, 0.0), 10.0);
}

#[test]
fn bad_arguments_are_named() {
    let g = [1.0];
    let err = |r: diffipc::Result<(f64, f64)>| r.unwrap_err().to_string();
    assert!(
        err(initial_barrier_stiffness(0.0, &ClampedLogBarrier, 1e-3, 1.0, &g, &g, 1e11, 0.0)).contains("bbox_diagonal")
    );
    assert!(err(initial_barrier_stiffness(1.0, &ClampedLogBarrier, -1e-3, 1.0, &g, &g, 1e11, 0.0)).contains("dhat"));
    assert!(
        err(initial_barrier_stiffness(1.0, &ClampedLogBarrier, 1e-3, 0.0, &g, &g, 1e11, 0.0)).contains("average_mass")
    );
    assert!(
        err(initial_barrier_stiffness(1.0, &ClampedLogBarrier, 1e-3, 1.0, &g, &[1.0, 2.0], 1e11, 0.0))
            .contains("grad_barrier")
    );
    assert!(
        err(initial_barrier_stiffness(1.0, &ClampedLogBarrier, 1e-3, 1.0, &[f64::NAN], &g, 1e11, 0.0))
            .contains("grad_energy")
    );
    assert!(err(initial_barrier_stiffness(1.0, &ClampedLogBarrier, 1e-3, 1.0, &g, &g, 1e11, -1.0)).contains("dmin"));
}
