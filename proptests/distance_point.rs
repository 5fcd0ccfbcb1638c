//! Point distances: handwritten kernels vs autodiff vs central differences, for every
//! distance type, on uniform inputs and on inputs placed near region boundaries and
//! degeneracies on purpose, at coordinate scales 1e-4, 1 and 1e3.
//!
//! Inputs, floors and where finite differences apply come from `diffipc::verify::samples`.

use diffipc::distance::*;
use diffipc::verify::samples::{
    PointEdgeCase, PointPlaneCase, PointTriangleCase, Stencil, leading_vertices, point_edge_sample, point_edge_stencil,
    point_line_sample, point_plane_from_normal_input, point_plane_sample, point_point_sample, point_triangle_sample,
    point_triangle_stencil,
};
use nalgebra::{SVector, Vector3};
use proptest::prelude::*;

use crate::{assert_sample, cases, generated};

fn vertex<const DIM: usize, const N: usize>(x: &SVector<f64, N>, i: usize) -> SVector<f64, DIM> {
    x.fixed_rows::<DIM>(i * DIM).into_owned()
}

const EDGE_TYPES: [PointEdgeDistanceType; 4] =
    [PointEdgeDistanceType::P_E0, PointEdgeDistanceType::P_E1, PointEdgeDistanceType::P_E, PointEdgeDistanceType::AUTO];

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

/// Point-edge stencils (`DIM` = 2 or 3) of every [`PointEdgeCase`].
fn point_edge<const DIM: usize, const N: usize>() -> impl Strategy<Value = Stencil<N>> {
    generated(&PointEdgeCase::ALL, point_edge_stencil::<DIM, N>)
}

/// Point-triangle stencils of every [`PointTriangleCase`].
fn point_triangle() -> impl Strategy<Value = Stencil<12>> {
    generated(&PointTriangleCase::ALL, point_triangle_stencil)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(64)))]

    #[test]
    fn point_point_derivatives_match(x in point_edge::<3, 9>(), y in point_edge::<2, 6>()) {
        let (x, y) = (leading_vertices::<9, 6>(&x), leading_vertices::<6, 4>(&y));
        assert_sample(&PointPointDistance::<3>, &point_point_sample(&x), x.case)?;
        assert_sample(&PointPointDistance::<2>, &point_point_sample(&y), y.case)?;
    }

    #[test]
    fn point_line_derivatives_match(x in point_edge::<3, 9>(), y in point_edge::<2, 6>()) {
        assert_sample(&PointLineDistance::<3>, &point_line_sample::<3, 9>(&x), x.case)?;
        assert_sample(&PointLineDistance::<2>, &point_line_sample::<2, 6>(&y), y.case)?;
    }

    #[test]
    fn point_edge_derivatives_match_for_every_type(x in point_edge::<3, 9>(), y in point_edge::<2, 6>()) {
        for dtype in EDGE_TYPES {
            // AUTO is compared with differences only where its type is stable over the step.
            let what = format!("{dtype:?}");
            assert_sample(&PointEdgeDistance::<3> { dtype }, &point_edge_sample::<3, 9>(&x, dtype), &format!("{what} on {}", x.case))?;
            assert_sample(&PointEdgeDistance::<2> { dtype }, &point_edge_sample::<2, 6>(&y, dtype), &format!("{what} on {}", y.case))?;
        }
    }

    #[test]
    fn point_plane_derivatives_match(x in point_triangle()) {
        assert_sample(&PointPlaneDistance, &point_plane_sample(&x), x.case)?;
    }

    #[test]
    fn point_plane_from_normal_derivatives_match(input in generated(&PointPlaneCase::ALL, point_plane_from_normal_input)) {
        let (energy, sample) = input;
        assert_sample(&energy, &sample, "point-plane from normal")?;
    }

    #[test]
    fn point_triangle_derivatives_match_for_every_type(x in point_triangle()) {
        for dtype in TRIANGLE_TYPES {
            assert_sample(&PointTriangleDistance { dtype }, &point_triangle_sample(&x, dtype), &format!("{dtype:?} on {}", x.case))?;
        }
    }

    #[test]
    fn point_triangle_distance_is_the_distance_to_the_closest_point(x in point_triangle()) {
        let (scale, x) = (x.scale, x.x);
        let [p, t0, t1, t2]: [Vector3<f64>; 4] = [0, 1, 2, 3].map(|i| vertex::<3, 12>(&x, i));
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
