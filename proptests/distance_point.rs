//! Point distances: handwritten kernels vs autodiff vs central differences, for every
//! distance type, on uniform inputs and on inputs placed near region boundaries and
//! degeneracies on purpose, at coordinate scales 1e-4, 1 and 1e3.

use diffipc::distance::*;
use diffipc::scalar::{Handwritten, autodiff_hessian};
use diffipc::verify::{CheckOptions, check_at, relative_error};
use nalgebra::{SVector, Vector3};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

/// `PROPTEST_CASES` if set, else `default`.
fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

/// Handwritten == autodiff to 1e-8 (floors `1e-6 * scale` for gradients, `1e-10` for
/// Hessians) at `x`, whose coordinates are of size `scale`.
fn assert_handwritten<E: Handwritten<N>, const N: usize>(
    energy: &E,
    x: &SVector<f64, N>,
    scale: f64,
) -> Result<(), TestCaseError> {
    let (_, g, h) = autodiff_hessian(energy, x);
    let g_error = relative_error(&energy.gradient(x), &g, 1e-6 * scale);
    let h_error = relative_error(&energy.hessian(x), &h, 1e-10);
    prop_assert!(
        g_error < 1e-8 && h_error < 1e-8,
        "{g_error:e} {h_error:e} at {x:?}"
    );
    Ok(())
}

/// [`assert_handwritten`], and autodiff == central differences to 1e-5 when the smallest
/// primitive of the stencil (`feature`: an edge's length, a triangle's height) is not far
/// below `scale`.
///
/// The step stays below `feature` so it does not straddle the primitive, and the floors
/// are looser because the truncation error `h² f'''` does not vanish with the gradient.
fn assert_derivatives<E: Handwritten<N>, const N: usize>(
    energy: &E,
    x: &SVector<f64, N>,
    scale: f64,
    feature: f64,
) -> Result<(), TestCaseError> {
    assert_handwritten(energy, x, scale)?;
    if feature < 1e-3 * scale {
        return Ok(());
    }
    let step = (1e-6 * scale).min(1e-4 * feature);
    let options = CheckOptions {
        gradient_floor: 1e-3 * scale,
        hessian_floor: 1e-6,
        relative_step: step / x.amax().max(1.0),
    };
    let check = check_at(energy, x, &options);
    prop_assert!(
        check.gradient_autodiff_vs_finite_difference < 1e-5,
        "{check:?} at {x:?}"
    );
    prop_assert!(
        check.hessian_autodiff_vs_finite_difference < 1e-5,
        "{check:?} at {x:?}"
    );
    Ok(())
}

fn flatten<const DIM: usize, const N: usize>(vertices: &[SVector<f64, DIM>]) -> SVector<f64, N> {
    SVector::from_iterator(vertices.iter().flat_map(|v| v.iter().copied()))
}

fn vertex<const DIM: usize, const N: usize>(x: &SVector<f64, N>, i: usize) -> SVector<f64, DIM> {
    x.fixed_rows::<DIM>(i * DIM).into_owned()
}

/// Length of the edge `(x[1], x[2])` of a point-edge stencil.
fn edge_length<const DIM: usize, const N: usize>(x: &SVector<f64, N>) -> f64 {
    (vertex::<DIM, N>(x, 2) - vertex::<DIM, N>(x, 1)).norm()
}

/// Smallest edge length or height of the triangle `(x[1], x[2], x[3])`.
fn triangle_feature(x: &SVector<f64, 12>) -> f64 {
    let t: [Vector3<f64>; 3] = [vertex(x, 1), vertex(x, 2), vertex(x, 3)];
    let lengths = [
        (t[1] - t[0]).norm(),
        (t[2] - t[1]).norm(),
        (t[0] - t[2]).norm(),
    ];
    let longest = lengths.iter().copied().fold(0.0, f64::max);
    let shortest = lengths.iter().copied().fold(f64::INFINITY, f64::min);
    let height = if longest > 0.0 {
        (t[1] - t[0]).cross(&(t[2] - t[0])).norm() / longest
    } else {
        0.0
    };
    shortest.min(height)
}

fn scale() -> impl Strategy<Value = f64> {
    prop_oneof![Just(1e-4), Just(1.0), Just(1e3)]
}

fn unit3() -> impl Strategy<Value = Vector3<f64>> {
    prop::array::uniform3(-1.0..1.0f64).prop_map(Vector3::from)
}

/// Small offsets, from 1e-9 to 1e-2 (relative to the scale).
fn tiny() -> impl Strategy<Value = f64> {
    (-9.0..-2.0f64).prop_map(|e| 10f64.powf(e))
}

const EDGE_TYPES: [PointEdgeDistanceType; 4] = [
    PointEdgeDistanceType::P_E0,
    PointEdgeDistanceType::P_E1,
    PointEdgeDistanceType::P_E,
    PointEdgeDistanceType::AUTO,
];

const TRIANGLE_TYPES: [PointTriangleDistanceType; 8] = [
    PointTriangleDistanceType::P_T0,
    PointTriangleDistanceType::P_T1,
    PointTriangleDistanceType::P_T2,
    PointTriangleDistanceType::P_E0,
    PointTriangleDistanceType::P_E1,
    PointTriangleDistanceType::P_E2,
    PointTriangleDistanceType::P_T,
    PointTriangleDistanceType::AUTO,
];

/// Point-edge stencils (`DIM` = 2 or 3): uniform, or the point near an endpoint, near the
/// edge's interior, or the edge nearly zero-length.
fn point_edge<const DIM: usize, const N: usize>() -> impl Strategy<Value = (SVector<f64, N>, f64)> {
    let v = || prop::collection::vec(-1.0..1.0f64, DIM).prop_map(SVector::<f64, DIM>::from_vec);
    (
        (v(), v(), v(), v()),
        tiny(),
        0.0..1.0f64,
        0..5usize,
        scale(),
    )
        .prop_map(|((p, e0, e1, direction), offset, lambda, kind, scale)| {
            let (p, e1) = match kind {
                0 => (p, e1),
                1 => (e0 + offset * direction, e1),
                2 => (e1 + offset * direction, e1),
                3 => (e0 + lambda * (e1 - e0) + offset * direction, e1),
                _ => (p, e0 + offset * direction),
            };
            (flatten(&[p * scale, e0 * scale, e1 * scale]), scale)
        })
}

/// Point-triangle stencils: uniform, or the point near a vertex, near an edge, near the
/// plane above the interior, or the triangle nearly degenerate (one vertex close to the
/// line of the opposite edge, or close to another vertex).
fn point_triangle() -> impl Strategy<Value = (SVector<f64, 12>, f64)> {
    (
        [unit3(), unit3(), unit3(), unit3(), unit3()],
        tiny(),
        (0.0..1.0f64, 0.0..1.0f64),
        (0..6usize, 0..3usize),
        scale(),
    )
        .prop_map(
            |([p, t0, t1, t2, direction], offset, (l0, l1), (kind, i), scale)| {
                let mut t = [t0, t1, t2];
                let (a, b) = (t[i], t[(i + 1) % 3]);
                let p = match kind {
                    0 => p,
                    1 => a + offset * direction,
                    2 => a + l0 * (b - a) + offset * direction,
                    3 => {
                        let normal = (t1 - t0).cross(&(t2 - t0)).normalize();
                        let (l0, l1) = (l0 * 0.5, l1 * 0.5);
                        t0 + l0 * (t1 - t0) + l1 * (t2 - t0) + offset * normal
                    }
                    4 => {
                        t[(i + 2) % 3] = a + (2.0 * l0 - 0.5) * (b - a) + offset * direction;
                        p
                    }
                    _ => {
                        t[(i + 2) % 3] = a + offset * direction;
                        p
                    }
                };
                (
                    flatten(&[p * scale, t[0] * scale, t[1] * scale, t[2] * scale]),
                    scale,
                )
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(64)))]

    #[test]
    fn point_point_derivatives_match(x in point_edge::<3, 9>(), y in point_edge::<2, 6>()) {
        let (x, scale) = x;
        assert_derivatives(&PointPointDistance::<3>, &x.fixed_rows::<6>(0).into_owned(), scale, scale)?;
        let (y, scale) = y;
        assert_derivatives(&PointPointDistance::<2>, &y.fixed_rows::<4>(0).into_owned(), scale, scale)?;
    }

    #[test]
    fn point_line_derivatives_match(x in point_edge::<3, 9>(), y in point_edge::<2, 6>()) {
        assert_derivatives(&PointLineDistance::<3>, &x.0, x.1, edge_length::<3, 9>(&x.0))?;
        assert_derivatives(&PointLineDistance::<2>, &y.0, y.1, edge_length::<2, 6>(&y.0))?;
    }

    #[test]
    fn point_edge_derivatives_match_for_every_type(x in point_edge::<3, 9>(), y in point_edge::<2, 6>()) {
        for dtype in EDGE_TYPES {
            if dtype == PointEdgeDistanceType::AUTO {
                // The region may change within a finite-difference step on these inputs.
                assert_handwritten(&PointEdgeDistance::<3> { dtype }, &x.0, x.1)?;
                assert_handwritten(&PointEdgeDistance::<2> { dtype }, &y.0, y.1)?;
            } else {
                assert_derivatives(&PointEdgeDistance::<3> { dtype }, &x.0, x.1, edge_length::<3, 9>(&x.0))?;
                assert_derivatives(&PointEdgeDistance::<2> { dtype }, &y.0, y.1, edge_length::<2, 6>(&y.0))?;
            }
        }
    }

    #[test]
    fn point_plane_derivatives_match(x in point_triangle()) {
        assert_derivatives(&PointPlaneDistance, &x.0, x.1, triangle_feature(&x.0))?;
    }

    #[test]
    fn point_plane_from_normal_derivatives_match(p in unit3(), origin in unit3(), normal in unit3(), scale in scale()) {
        let energy = PointPlaneDistanceFromNormal { origin: origin * scale, normal };
        assert_derivatives(&energy, &(p * scale), scale, scale)?;
    }

    #[test]
    fn point_triangle_derivatives_match_for_every_type(x in point_triangle()) {
        let feature = triangle_feature(&x.0);
        for dtype in TRIANGLE_TYPES {
            if dtype == PointTriangleDistanceType::AUTO {
                assert_handwritten(&PointTriangleDistance { dtype }, &x.0, x.1)?;
            } else {
                assert_derivatives(&PointTriangleDistance { dtype }, &x.0, x.1, feature)?;
            }
        }
    }

    #[test]
    fn point_triangle_distance_is_the_distance_to_the_closest_point(x in point_triangle()) {
        let (x, scale) = x;
        let [p, t0, t1, t2] = [0, 1, 2, 3].map(|i| vertex::<3, 12>(&x, i));
        let auto = point_triangle_distance(&p, &t0, &t1, &t2, PointTriangleDistanceType::AUTO);
        // Independently: the plane distance if the projection's barycentric coordinates are
        // all positive, else the closest of the three point-edge distances.
        let edges = [(t0, t1), (t1, t2), (t2, t0)]
            .map(|(a, b)| point_edge_distance(&p, &a, &b, PointEdgeDistanceType::AUTO));
        let mut expected = edges.into_iter().fold(f64::INFINITY, f64::min);
        if !is_triangle_degenerate(&t0, &t1, &t2) {
            let (a, b, w) = (t1 - t0, t2 - t0, p - t0);
            let gram = nalgebra::Matrix2::new(a.dot(&a), a.dot(&b), a.dot(&b), b.dot(&b));
            if let Some(inverse) = gram.try_inverse() {
                let uv = inverse * nalgebra::Vector2::new(a.dot(&w), b.dot(&w));
                if uv[0] >= 0.0 && uv[1] >= 0.0 && uv[0] + uv[1] <= 1.0 {
                    expected = point_plane_distance(&p, &t0, &t1, &t2);
                }
            }
        }
        let tolerance = 1e-10 * (expected + 1e-6 * scale * scale);
        prop_assert!((auto - expected).abs() <= tolerance, "{auto} vs {expected}");
    }
}
