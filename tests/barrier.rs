use diffipc::barrier::{
    Barrier, BarrierEnergy, ClampedLogBarrier, ClampedLogSqBarrier, CubicBarrier, NormalizedClampedLogBarrier,
    TwoStageBarrier, barrier, barrier_first_derivative, barrier_second_derivative,
};
use diffipc::scalar::{Handwritten, autodiff_hessian};
use nalgebra::SVector;

const DHAT: f64 = 2e-3;

/// (d, b, b', b'') printed by IPC Toolkit 1.6.1 at dhat = 2e-3.
type Table = [(f64, f64, f64, f64); 5];

const CLAMPED_LOG: Table = [
    (1e-9, 5.8034572919480446e-05, -4000.054034602937, 4000004000026.017),
    (3e-5, 1.6298635436744207e-05, -0.14591017134018025, 4583.177187933538),
    (7e-4, 1.7741993904027654e-06, -0.005143823237982277, 12.97719526940552),
    (1e-3, 6.931471805599452e-07, -0.0023862943611198907, 6.386294361119891),
    (1.5e-3, 7.192051811294522e-08, -0.0004543487391184475, 2.0198085893480053),
];
const NORMALIZED_CLAMPED_LOG: Table = [
    (1e-9, 14.50864322987011, -1000013508.6507343, 1.0000010000065043e+18),
    (3e-5, 4.074658859186052, -36477.54283504506, 1145794296.9833846),
    (7e-4, 0.44354984760069144, -1285.9558094955694, 3244298.8173513804),
    (1e-3, 0.17328679513998632, -596.5735902799727, 1596573.5902799729),
    (1.5e-3, 0.017980129528236306, -113.58718477961187, 504952.14733700134),
];
const CLAMPED_LOG_SQ: Table = [
    (1e-9, 0.0008420037554901681, -116069.98784313737, 124069369977791.62),
    (3e-5, 6.844946200620836e-05, -1.1560675353831587, 47084.93219471572),
    (7e-4, 1.8625937733168904e-06, -0.007934669997462458, 31.941199613022626),
    (1e-3, 4.804530139182013e-07, -0.0023472003889562936, 9.892377833435855),
    (1.5e-3, 2.0690243702537928e-08, -0.00017865499896074536, 1.2188257144810037),
];
const CUBIC: Table = [
    (1e-9, 2.666662666668667e-06, -0.0039999960000010005, 3.999998),
    (3e-5, 2.5484576666666664e-06, -0.0038809, 3.94),
    (7e-4, 7.323333333333332e-07, -0.0016899999999999999, 2.6),
    (1e-3, 3.3333333333333335e-07, -0.001, 2.0),
    (1.5e-3, 4.166666666666667e-08, -0.00025, 1.0),
];
const TWO_STAGE: Table = [
    (1e-9, 1.4315510557964273e-05, -999.9999999999999, 999999999999.9999),
    (3e-5, 4.006557897319982e-06, -0.03333333333333333, 1111.111111111111),
    (7e-4, 8.566749439387325e-07, -0.0014285714285714286, 2.0408163265306123),
    (1e-3, 5e-07, -0.001, 1.0),
    (1.5e-3, 1.25e-07, -0.0005, 1.0),
];

fn assert_close(ours: f64, reference: f64, what: &str) {
    let error = if ours == reference { 0.0 } else { (ours - reference).abs() / reference.abs() };
    assert!(error < 1e-12, "{what}: ours {ours:e}, reference {reference:e}, relative error {error:e}");
}

fn assert_matches_table<B: Barrier>(barrier: B, table: &Table) {
    for &(d, b, first, second) in table {
        assert_close(barrier.value(d, DHAT), b, &format!("b({d:e})"));
        assert_close(barrier.first_derivative(d, DHAT), first, &format!("b'({d:e})"));
        assert_close(barrier.second_derivative(d, DHAT), second, &format!("b''({d:e})"));
    }
}

#[test]
fn barriers_match_ipc_toolkit_values_and_derivatives() {
    assert_matches_table(ClampedLogBarrier, &CLAMPED_LOG);
    assert_matches_table(NormalizedClampedLogBarrier, &NORMALIZED_CLAMPED_LOG);
    assert_matches_table(ClampedLogSqBarrier, &CLAMPED_LOG_SQ);
    assert_matches_table(CubicBarrier, &CUBIC);
    assert_matches_table(TwoStageBarrier, &TWO_STAGE);
}

#[test]
fn plain_barrier_functions_are_the_clamped_log_barrier() {
    for &(d, b, first, second) in &CLAMPED_LOG {
        assert_close(barrier(d, DHAT), b, "barrier");
        assert_close(barrier_first_derivative(d, DHAT), first, "barrier_first_derivative");
        assert_close(barrier_second_derivative(d, DHAT), second, "barrier_second_derivative");
    }
}

#[test]
fn units_match_ipc_toolkit() {
    assert_eq!(ClampedLogBarrier.units(DHAT), DHAT * DHAT);
    assert_eq!(NormalizedClampedLogBarrier.units(DHAT), 1.0);
    assert_eq!(ClampedLogSqBarrier.units(DHAT), DHAT * DHAT);
    assert_eq!(CubicBarrier.units(DHAT), DHAT * DHAT);
    assert_eq!(TwoStageBarrier.units(DHAT), DHAT * DHAT);
}

fn value_and_derivatives<B: Barrier>(barrier: &B, d: f64) -> [f64; 3] {
    [barrier.value(d, DHAT), barrier.first_derivative(d, DHAT), barrier.second_derivative(d, DHAT)]
}

#[test]
fn every_barrier_is_zero_from_dhat_on() {
    for d in [DHAT, DHAT * (1.0 + 1e-15), 1.5 * DHAT, 1e3] {
        assert_eq!(value_and_derivatives(&ClampedLogBarrier, d), [0.0; 3]);
        assert_eq!(value_and_derivatives(&NormalizedClampedLogBarrier, d), [0.0; 3]);
        assert_eq!(value_and_derivatives(&ClampedLogSqBarrier, d), [0.0; 3]);
        assert_eq!(value_and_derivatives(&CubicBarrier, d), [0.0; 3]);
        assert_eq!(value_and_derivatives(&TwoStageBarrier, d), [0.0; 3]);
    }
}

#[test]
fn logarithmic_barriers_are_infinite_with_zero_derivatives_at_and_below_zero() {
    for d in [0.0, -0.0, -1e-12, -1.0] {
        let expected = [f64::INFINITY, 0.0, 0.0];
        assert_eq!(value_and_derivatives(&ClampedLogBarrier, d), expected);
        assert_eq!(value_and_derivatives(&NormalizedClampedLogBarrier, d), expected);
        assert_eq!(value_and_derivatives(&ClampedLogSqBarrier, d), expected);
        assert_eq!(value_and_derivatives(&TwoStageBarrier, d), expected);
        // Autodiff of the generic value sees the same constant +inf.
        let (value, gradient, hessian) =
            autodiff_hessian(&BarrierEnergy::new(ClampedLogBarrier, DHAT), &SVector::<f64, 1>::new(d));
        assert_eq!((value, gradient[0], hessian[(0, 0)]), (f64::INFINITY, 0.0, 0.0));
    }
}

#[test]
fn cubic_barrier_is_continued_as_a_polynomial_below_zero() {
    // IPC Toolkit at dhat = 1, d = -1: 16/3, -8, 8.
    assert_eq!(value_and_derivatives(&CubicBarrier, -DHAT), [16.0 / 3.0 * DHAT * DHAT, -8.0 * DHAT, 8.0]);
}

#[test]
fn barriers_near_dhat_keep_their_relative_accuracy() {
    // Exact values (60-digit decimals) at d = dhat (1 - 2^-40), dhat = 1: IPC Toolkit, which
    // takes ln(d / dhat) directly, is off by about 1e-4 here.
    let d = 1.0 - 2f64.powi(-40);
    let gap: f64 = 2f64.powi(-40);
    let log = (-gap).ln_1p();
    assert_close(ClampedLogBarrier.value(d, 1.0), -gap * gap * log, "b near dhat");
    assert_close(ClampedLogBarrier.first_derivative(d, 1.0), gap * (2.0 * log - gap / d), "b' near dhat");
    assert_close(ClampedLogBarrier.second_derivative(d, 1.0), -2.0 * log + gap * (1.0 + 3.0 * d) / (d * d), "b''");
    assert!((ClampedLogBarrier.second_derivative(d, 1.0) / (6.0 * gap) - 1.0).abs() < 1e-11);
}

#[test]
fn normalized_clamped_log_barrier_is_the_clamped_log_over_dhat_squared() {
    for d in [1e-7, 1e-4, 1.2e-3, 1.999e-3] {
        let [b, first, second] = value_and_derivatives(&ClampedLogBarrier, d);
        let scale = DHAT * DHAT;
        assert_close(NormalizedClampedLogBarrier.value(d, DHAT), b / scale, "b");
        assert_close(NormalizedClampedLogBarrier.first_derivative(d, DHAT), first / scale, "b'");
        assert_close(NormalizedClampedLogBarrier.second_derivative(d, DHAT), second / scale, "b''");
    }
}

#[test]
fn two_stage_barrier_is_twice_continuously_differentiable_at_half_dhat() {
    let half = 0.5 * DHAT;
    let below = value_and_derivatives(&TwoStageBarrier, half * (1.0 - 1e-12));
    let above = value_and_derivatives(&TwoStageBarrier, half);
    for (b, a) in below.iter().zip(above) {
        assert!((b - a).abs() <= 1e-10 * a.abs(), "{below:?} vs {above:?}");
    }
    assert_eq!(above, [DHAT * DHAT / 8.0, -DHAT / 2.0, 1.0]);
}

#[test]
fn barrier_energy_exposes_the_barrier_derivatives() {
    let energy = BarrierEnergy::new(ClampedLogSqBarrier, DHAT);
    let x = SVector::<f64, 1>::new(3e-5);
    assert_eq!(energy.gradient(&x)[0], ClampedLogSqBarrier.first_derivative(3e-5, DHAT));
    assert_eq!(energy.hessian(&x)[(0, 0)], ClampedLogSqBarrier.second_derivative(3e-5, DHAT));
    let check = diffipc::verify::check_at(&energy, &x, &Default::default());
    assert!(check.gradient_handwritten_vs_autodiff < 1e-12, "{check:?}");
    assert!(check.hessian_handwritten_vs_autodiff < 1e-12, "{check:?}");
}

/// The fused value and first derivative (one logarithm) are exactly the separate ones,
/// also at and beyond the ends of (0, dhat).
#[test]
fn value_and_first_derivative_equal_the_separate_calls() {
    fn check<B: Barrier>(b: &B) {
        for d in [-1e-3, 0.0, 1e-12, 1e-9, 3e-5, 7e-4, 1e-3, 1.5e-3, DHAT * 0.999_999, DHAT, 3e-3, f64::NAN] {
            let (value, first) = b.value_and_first_derivative(d, DHAT);
            let expected = (b.value(d, DHAT), b.first_derivative(d, DHAT));
            // Bit for bit, except that a NaN's sign bit depends on how the optimiser folded it.
            let same = |a: f64, b: f64| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
            assert!(same(value, expected.0), "value at d = {d}: {value} vs {}", expected.0);
            assert!(same(first, expected.1), "first derivative at d = {d}: {first} vs {}", expected.1);
        }
    }
    check(&ClampedLogBarrier);
    check(&NormalizedClampedLogBarrier);
    check(&ClampedLogSqBarrier);
    check(&CubicBarrier);
    check(&TwoStageBarrier);
}
