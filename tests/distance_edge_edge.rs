//! Edge-edge distance types, distances, line-line distance, cross norm and mollifier: known
//! values, values pinned to IPC Toolkit 1.6.1, and degenerate pairs that must not give NaN.

use diffipc::distance::*;
use diffipc::scalar::{Handwritten, autodiff_hessian};
use diffipc::verify::{CheckOptions, check_at};
use nalgebra::{SVector, Vector3};

use EdgeEdgeDistanceType::*;

const TYPES: [EdgeEdgeDistanceType; 10] =
    [EA0_EB0, EA0_EB1, EA1_EB0, EA1_EB1, EA_EB0, EA_EB1, EA0_EB, EA1_EB, EA_EB, AUTO];

fn v(x: f64, y: f64, z: f64) -> Vector3<f64> {
    Vector3::new(x, y, z)
}

fn flatten(e: &[Vector3<f64>; 4]) -> SVector<f64, 12> {
    SVector::from_iterator(e.iter().flat_map(|p| p.iter().copied().collect::<Vec<_>>()))
}

fn close(a: f64, b: f64, tolerance: f64) -> bool {
    (a - b).abs() <= tolerance * b.abs().max(1.0)
}

/// A skew pair whose closest points are interior to both edges.
const SKEW: [[f64; 3]; 4] = [[-0.2, 0.1, 0.3], [0.9, -0.4, 0.2], [0.5, 0.8, -0.6], [1.3, 0.2, 0.7]];

fn skew() -> [Vector3<f64>; 4] {
    SKEW.map(Vector3::from)
}

#[test]
fn perpendicular_edges_one_above_the_other_are_at_their_height_squared() {
    let [ea0, ea1, eb0, eb1] = [v(-1.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(0.0, -1.0, 0.5), v(0.0, 1.0, 0.5)];
    assert_eq!(edge_edge_distance_type(&ea0, &ea1, &eb0, &eb1), EA_EB);
    assert!(close(edge_edge_distance(&ea0, &ea1, &eb0, &eb1, AUTO), 0.25, 1e-15));
    assert!(close(line_line_distance(&ea0, &ea1, &eb0, &eb1), 0.25, 1e-15));
    assert!(close(edge_edge_cross_squarednorm(&ea0, &ea1, &eb0, &eb1), 16.0, 1e-15));
}

#[test]
fn skew_edges_match_ipctk() {
    // ipctk 1.6.1: edge_edge_distance(_gradient, _hessian) and line_line_distance at SKEW.
    let [ea0, ea1, eb0, eb1] = skew();
    let gradient_ipctk = [
        -0.09182130820274544,
        -0.19528193716358583,
        -0.033624704412273346,
        -0.5654477850015466,
        -1.2025720497920214,
        -0.2070653860569042,
        0.18488718232992607,
        0.3932107680537863,
        0.06770516536025466,
        0.47238191087436604,
        1.0046432189018208,
        0.1729849251089229,
    ];
    assert_eq!(edge_edge_distance_type(&ea0, &ea1, &eb0, &eb1), EA_EB);
    assert!(close(edge_edge_distance(&ea0, &ea1, &eb0, &eb1, AUTO), 0.6109825373448349, 1e-13));
    assert!(close(line_line_distance(&ea0, &ea1, &eb0, &eb1), 0.6109825373448349, 1e-13));
    let g = edge_edge_distance_gradient(&ea0, &ea1, &eb0, &eb1, AUTO);
    for (mine, theirs) in g.iter().zip(gradient_ipctk) {
        assert!(close(*mine, theirs, 1e-12), "{mine} {theirs}");
    }
    let h = edge_edge_distance_hessian(&ea0, &ea1, &eb0, &eb1, AUTO);
    for ((i, j), theirs) in
        [((0, 0), -0.3333003055755288), ((0, 11), -0.3125356101855976), ((5, 7), -0.9617187098830742)]
    {
        assert!(close(h[(i, j)], theirs, 1e-12), "{} {theirs}", h[(i, j)]);
    }
    assert!(close(edge_edge_cross_squarednorm(&ea0, &ea1, &eb0, &eb1), 2.8518, 1e-14));
    assert!(close(edge_edge_mollifier_threshold(&ea0, &ea1, &eb0, &eb1), 0.0039543, 1e-14));
    let eps_x = 10.0 * 2.8518;
    assert!(close(edge_edge_mollifier(&ea0, &ea1, &eb0, &eb1, eps_x), 0.19, 1e-14));
    let mollifier_gradient_ipctk = [
        -0.26749421418051755,
        0.0902587839259415,
        0.20626972438459928,
        0.26749421418051755,
        -0.0902587839259415,
        -0.20626972438459928,
        -0.0026509572901325367,
        0.045066273932253334,
        -0.25449189985272463,
        0.0026509572901325367,
        -0.045066273932253334,
        0.25449189985272463,
    ];
    let mg = edge_edge_mollifier_gradient(&ea0, &ea1, &eb0, &eb1, eps_x);
    for (mine, theirs) in mg.iter().zip(mollifier_gradient_ipctk) {
        assert!(close(*mine, theirs, 1e-12), "{mine} {theirs}");
    }
}

#[test]
fn edges_parallel_to_1e_9_rad_take_a_point_edge_type_like_ipctk() {
    // Below the parallel threshold the line-line formula is never used: ipctk gives EA_EB0
    // and a distance of exactly 1 for this pair, as we do.
    let angle: f64 = 1e-9;
    let (c, s) = (angle.cos(), angle.sin());
    let [ea0, ea1, eb0, eb1] =
        [v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(0.5 - 0.5 * c, -0.5 * s, 1.0), v(0.5 + 0.5 * c, 0.5 * s, 1.0)];
    assert_eq!(edge_edge_distance_type(&ea0, &ea1, &eb0, &eb1), EA_EB0);
    assert!(close(edge_edge_distance(&ea0, &ea1, &eb0, &eb1, AUTO), 1.0, 1e-15));
    let g = edge_edge_distance_gradient(&ea0, &ea1, &eb0, &eb1, AUTO);
    assert!((g[2] + 2.0).abs() < 1e-14 && (g[8] - 2.0).abs() < 1e-14 && (g[1] - 1e-9).abs() < 1e-20);
    // Just above the threshold (angle 1.6e-8 rad) the same pair is line-line.
    let angle: f64 = 1.6e-8;
    let (c, s) = (angle.cos(), angle.sin());
    let [eb0, eb1] = [v(0.5 - 0.5 * c, -0.5 * s, 1.0), v(0.5 + 0.5 * c, 0.5 * s, 1.0)];
    assert_eq!(edge_edge_distance_type(&ea0, &ea1, &eb0, &eb1), EA_EB);
}

#[test]
fn parallel_types_follow_the_overlap_of_the_projections() {
    let x = |t: f64| v(t, 0.0, 0.0);
    let above = |t: f64| v(t, 0.0, 1.0);
    let cases = [
        ([x(0.0), x(3.0), above(1.0), above(2.0)], EA_EB0),  // b over a
        ([x(1.0), x(2.0), above(0.0), above(3.0)], EA0_EB),  // a under b
        ([x(0.0), x(1.0), above(3.0), above(2.0)], EA1_EB1), // disjoint, eb1 nearer
        ([x(0.0), x(1.0), above(2.0), above(3.0)], EA1_EB0),
        ([x(0.0), x(1.0), above(-1.0), above(0.5)], EA_EB1),
        ([x(0.0), x(1.0), above(-2.0), above(-1.0)], EA0_EB1),
        ([x(0.0), x(1.0), above(-1.0), above(-2.0)], EA0_EB0),
    ];
    for ([ea0, ea1, eb0, eb1], expected) in cases {
        assert_eq!(edge_edge_distance_type(&ea0, &ea1, &eb0, &eb1), expected);
        assert_eq!(edge_edge_parallel_distance_type(&ea0, &ea1, &eb0, &eb1), expected);
    }
}

#[test]
fn zero_length_edges_fall_back_to_the_true_point_edge_or_point_point_distance() {
    // ipctk classifies any zero-length edge a as EA0_EB (the point-LINE distance, 1 here);
    // the point-segment distance is 2: ea0 is beyond eb0.
    let o = v(0.0, 0.0, 0.0);
    let (b0, b1) = (v(1.0, 0.0, 1.0), v(2.0, 0.0, 1.0));
    assert_eq!(edge_edge_distance_type(&o, &o, &b0, &b1), EA0_EB0);
    assert_eq!(edge_edge_distance(&o, &o, &b0, &b1, AUTO), 2.0);
    assert_eq!(edge_edge_distance_type(&b0, &b1, &o, &o), EA0_EB0);
    assert_eq!(edge_edge_distance_type(&o, &o, &v(-1.0, 0.0, 1.0), &b1), EA0_EB);
    assert_eq!(edge_edge_distance(&o, &o, &v(-1.0, 0.0, 1.0), &b1, AUTO), 1.0);
    assert_eq!(edge_edge_distance_type(&b1, &v(-1.0, 0.0, 1.0), &o, &o), EA_EB0);
    assert_eq!(edge_edge_distance_type(&o, &o, &b0, &b0), EA0_EB0);
    assert_eq!(edge_edge_distance(&o, &o, &b0, &b0, AUTO), 2.0);
}

/// Degenerate pairs: zero-length edges, both zero-length (apart and at one point),
/// coincident and reversed edges, exactly parallel, collinear apart and overlapping.
fn degenerate_pairs() -> Vec<(&'static str, [Vector3<f64>; 4])> {
    let o = v(0.0, 0.0, 0.0);
    let x = v(1.0, 0.0, 0.0);
    let p = v(0.3, 0.2, 1.0);
    let q = v(2.0, 0.5, 1.0);
    let up = v(0.0, 0.0, 1.0);
    vec![
        ("edge a zero-length", [o, o, p, q]),
        ("edge b zero-length", [p, q, o, o]),
        ("both zero-length", [o, o, p, p]),
        ("both zero-length at one point", [p, p, p, p]),
        ("coincident", [o, x, o, x]),
        ("coincident reversed", [o, x, x, o]),
        ("parallel", [o, x, up + 0.5 * x, up + 2.0 * x]),
        ("collinear apart", [o, x, 2.0 * x, 3.0 * x]),
        ("collinear overlapping", [o, 2.0 * x, x, 3.0 * x]),
        ("crossing at a point", [-x, x, v(0.0, -1.0, 0.0), v(0.0, 1.0, 0.0)]),
    ]
}

#[test]
fn degenerate_pairs_give_no_nan_for_any_type_nor_path() {
    for (name, e) in degenerate_pairs() {
        let x = flatten(&e);
        for dtype in TYPES {
            let energy = EdgeEdgeDistance { dtype };
            let (value, g, h) = autodiff_hessian(&energy, &x);
            let finite = value.is_finite()
                && g.iter().chain(h.iter()).all(|v| v.is_finite())
                && energy.gradient(&x).iter().chain(energy.hessian(&x).iter()).all(|v| v.is_finite());
            assert!(finite, "{name}, {dtype:?}");
        }
        for eps_x in [1e-3, edge_edge_mollifier_threshold(&e[0], &e[1], &e[2], &e[3])] {
            let energy = EdgeEdgeMollifier { eps_x: eps_x.max(1e-12) };
            let (value, g, h) = autodiff_hessian(&energy, &x);
            assert!(value.is_finite() && g.iter().chain(h.iter()).all(|v| v.is_finite()), "{name}");
            assert!(energy.gradient(&x).iter().chain(energy.hessian(&x).iter()).all(|v| v.is_finite()), "{name}");
        }
        let (value, g, h) = autodiff_hessian(&LineLineDistance, &x);
        assert!(value.is_finite() && g.iter().chain(h.iter()).all(|v| v.is_finite()), "{name}");
        let hand =
            LineLineDistance.gradient(&x).iter().chain(LineLineDistance.hessian(&x).iter()).all(|v| v.is_finite());
        assert!(hand, "{name}");
    }
}

#[test]
fn degenerate_pairs_have_the_segment_distance_and_matching_derivatives() {
    let expected = [1.0 + 0.09 + 0.04, 1.0 + 0.09 + 0.04, 1.0 + 0.09 + 0.04, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0];
    for ((name, e), expected) in degenerate_pairs().into_iter().zip(expected) {
        let [ea0, ea1, eb0, eb1] = e;
        let d = edge_edge_distance(&ea0, &ea1, &eb0, &eb1, AUTO);
        assert!(close(d, expected, 1e-14), "{name}: {d} {expected}");
        let energy = EdgeEdgeDistance { dtype: AUTO };
        let check = check_at(&energy, &flatten(&e), &CheckOptions::default());
        assert!(check.gradient_handwritten_vs_autodiff < 1e-12, "{name}: {check:?}");
        assert!(check.hessian_handwritten_vs_autodiff < 1e-12, "{name}: {check:?}");
    }
}

#[test]
fn parallel_line_line_distance_is_the_distance_between_the_lines() {
    let [ea0, ea1] = [v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0)];
    let [eb0, eb1] = [v(5.0, 0.0, 2.0), v(7.0, 0.0, 2.0)];
    assert_eq!(line_line_distance(&ea0, &ea1, &eb0, &eb1), 4.0);
}

#[test]
fn the_mollifier_ramps_from_zero_to_one_with_a_continuous_slope() {
    let eps_x = 0.5;
    assert_eq!(mollifier(0.0, eps_x), 0.0);
    assert!(close(mollifier(0.25, eps_x), 0.75, 1e-15));
    assert_eq!(mollifier(eps_x, eps_x), 1.0);
    assert_eq!(mollifier(2.0, eps_x), 1.0);
    assert!(close(mollifier_derivative(0.0, eps_x), 4.0, 1e-15));
    assert!(mollifier_derivative(eps_x * (1.0 - 1e-12), eps_x).abs() < 1e-10);
    assert_eq!(mollifier_second_derivative(0.1, eps_x), -8.0);
    assert_eq!(mollifier_second_derivative(1.0, eps_x), 0.0);
    let check = check_at(&Mollifier { eps_x }, &SVector::<f64, 1>::new(0.2), &CheckOptions::default());
    assert!(check.gradient_handwritten_vs_autodiff < 1e-14 && check.hessian_handwritten_vs_autodiff < 1e-14);
    assert!(check.gradient_autodiff_vs_finite_difference < 1e-8);
}

#[test]
fn every_energy_agrees_with_autodiff_and_finite_differences_on_a_skew_pair() {
    let x = flatten(&skew());
    let options = CheckOptions { gradient_floor: 1e-10, hessian_floor: 1e-10, relative_step: 1e-6 };
    let mut checks = vec![
        ("line-line", check_at(&LineLineDistance, &x, &options)),
        ("cross", check_at(&EdgeEdgeCrossSquaredNorm, &x, &options)),
        ("mollifier", check_at(&EdgeEdgeMollifier { eps_x: 10.0 }, &x, &options)),
    ];
    for dtype in TYPES {
        checks.push(("edge-edge", check_at(&EdgeEdgeDistance { dtype }, &x, &options)));
    }
    for (name, check) in checks {
        assert!(check.gradient_handwritten_vs_autodiff < 1e-12, "{name}: {check:?}");
        assert!(check.hessian_handwritten_vs_autodiff < 1e-12, "{name}: {check:?}");
        assert!(check.gradient_autodiff_vs_finite_difference < 1e-7, "{name}: {check:?}");
        assert!(check.hessian_autodiff_vs_finite_difference < 1e-7, "{name}: {check:?}");
    }
}
