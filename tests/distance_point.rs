use diffipc::distance::*;
use diffipc::scalar::{Handwritten, autodiff_hessian};
use diffipc::verify::relative_error;
use nalgebra::{SVector, Vector2, Vector3};

use PointEdgeDistanceType as E;
use PointTriangleDistanceType as T;

fn v3(x: f64, y: f64, z: f64) -> Vector3<f64> {
    Vector3::new(x, y, z)
}

fn flatten<const DIM: usize, const N: usize>(vertices: &[SVector<f64, DIM>]) -> SVector<f64, N> {
    SVector::from_iterator(vertices.iter().flat_map(|v| v.iter().copied()))
}

/// Handwritten derivatives are finite and equal autodiff's at `x`.
fn assert_kernel_matches_autodiff<E: Handwritten<N>, const N: usize>(energy: &E, x: &SVector<f64, N>) {
    let (value, g, h) = autodiff_hessian(energy, x);
    let (hand_g, hand_h) = (energy.gradient(x), energy.hessian(x));
    assert!(value.is_finite() && hand_g.iter().all(|v| v.is_finite()) && hand_h.iter().all(|v| v.is_finite()));
    assert!(relative_error(&hand_g, &g, 1e-12) < 1e-12, "{hand_g} vs {g}");
    assert!(relative_error(&hand_h, &h, 1e-12) < 1e-12, "{hand_h} vs {h}");
}

fn triangle() -> [Vector3<f64>; 3] {
    [v3(0.0, 0.0, 0.0), v3(2.0, 0.0, 0.0), v3(0.0, 2.0, 0.0)]
}

#[test]
fn point_point_distance_is_squared_in_2d_and_3d() {
    assert_eq!(point_point_distance(&v3(1.0, 2.0, 3.0), &v3(4.0, 6.0, 3.0)), 25.0);
    assert_eq!(point_point_distance(&Vector2::new(1.0, 2.0), &Vector2::new(4.0, 6.0)), 25.0);
    let g: SVector<f64, 4> = point_point_distance_gradient(&Vector2::new(1.0, 2.0), &Vector2::new(4.0, 6.0));
    assert_eq!(g, SVector::<f64, 4>::new(-6.0, -8.0, 6.0, 8.0));
}

#[test]
fn point_line_distance_measures_to_the_infinite_line() {
    assert_eq!(point_line_distance(&v3(0.0, 0.0, 5.0), &v3(-1.0, 0.0, 0.0), &v3(3.0, 0.0, 0.0)), 25.0);
    // Beyond the segment's end the line, not the segment, is measured.
    let (e0, e1) = (Vector2::new(0.0, 0.0), Vector2::new(2.0, 0.0));
    assert_eq!(point_line_distance(&Vector2::new(5.0, 3.0), &e0, &e1), 9.0);
    assert_eq!(point_line_distance(&Vector2::new(1.0, 1.0), &Vector2::new(0.0, 2.0), &Vector2::new(2.0, 0.0)), 0.0);
}

#[test]
fn point_edge_distance_type_and_value_by_region_in_2d_and_3d() {
    let (e0, e1) = (Vector2::new(0.0, 0.0), Vector2::new(2.0, 0.0));
    let cases = [((-1.0, 1.0), E::P_E0, 2.0), ((5.0, 3.0), E::P_E1, 18.0), ((1.0, -2.0), E::P_E, 4.0)];
    for ((x, y), dtype, distance) in cases {
        let p = Vector2::new(x, y);
        assert_eq!(point_edge_distance_type(&p, &e0, &e1), dtype);
        assert_eq!(point_edge_distance(&p, &e0, &e1, E::AUTO), distance);
        assert_eq!(point_edge_distance(&p, &e0, &e1, dtype), distance);
        let p3 = v3(x, 0.0, y);
        let (a, b) = (v3(0.0, 0.0, 0.0), v3(2.0, 0.0, 0.0));
        assert_eq!(point_edge_distance_type(&p3, &a, &b), dtype);
        assert_eq!(point_edge_distance(&p3, &a, &b, E::AUTO), distance);
        assert_kernel_matches_autodiff(&PointEdgeDistance::<2> { dtype: E::AUTO }, &flatten(&[p, e0, e1]));
        assert_kernel_matches_autodiff(&PointEdgeDistance::<3> { dtype: E::AUTO }, &flatten(&[p3, a, b]));
    }
    // Exactly above an endpoint counts as the interior, as in IPC Toolkit.
    assert_eq!(point_edge_distance_type(&Vector2::new(0.0, 1.0), &e0, &e1), E::P_E);
    assert_eq!(point_edge_distance_type(&Vector2::new(2.0, 1.0), &e0, &e1), E::P_E);
}

#[test]
fn point_edge_distance_of_a_zero_length_edge_is_the_point_point_distance() {
    let (p, e) = (v3(1.0, 2.0, 3.0), v3(0.5, 0.5, 0.5));
    assert_eq!(point_edge_distance_type(&p, &e, &e), E::P_E0);
    for dtype in [E::P_E0, E::P_E1, E::P_E, E::AUTO] {
        assert_eq!(point_edge_distance(&p, &e, &e, dtype), point_point_distance(&p, &e));
        assert_kernel_matches_autodiff(&PointEdgeDistance::<3> { dtype }, &flatten(&[p, e, e]));
    }
    assert_eq!(point_line_distance(&p, &e, &e), point_point_distance(&p, &e));
    let (p2, e2) = (Vector2::new(1.0, 2.0), Vector2::new(-1.0, 0.0));
    assert_eq!(point_edge_distance(&p2, &e2, &e2, E::P_E), 8.0);
    assert_kernel_matches_autodiff(&PointLineDistance::<2>, &flatten(&[p2, e2, e2]));
}

#[test]
fn point_plane_distance_from_a_triangle_ignores_the_triangle_bounds() {
    let [t0, t1, t2] = triangle();
    assert_eq!(point_plane_distance(&v3(0.3, 7.0, 2.0), &t0, &t1, &t2), 4.0);
    assert_eq!(point_plane_distance(&v3(-5.0, 1.0, -3.0), &t0, &t1, &t2), 9.0);
    assert_kernel_matches_autodiff(&PointPlaneDistance, &flatten(&[v3(0.3, 7.0, 2.0), t0, t1, t2]));
}

#[test]
fn point_plane_distance_from_a_normal_is_differentiated_in_the_point_only() {
    let (p, origin, normal) = (v3(5.0, 5.0, 4.0), v3(0.0, 0.0, 1.0), v3(0.0, 0.0, 3.0));
    assert_eq!(point_plane_distance_from_normal(&p, &origin, &normal), 9.0);
    assert_eq!(point_plane_distance_from_normal_gradient(&p, &origin, &normal), v3(0.0, 0.0, 6.0));
    let hessian = point_plane_distance_from_normal_hessian(&p, &origin, &normal);
    assert_eq!(hessian, nalgebra::Matrix3::from_diagonal(&v3(0.0, 0.0, 2.0)));
    assert_kernel_matches_autodiff(&PointPlaneDistanceFromNormal { origin, normal: v3(1.0, -2.0, 0.5) }, &p);
    // A zero normal spans no plane: the distance to the origin.
    assert_eq!(point_plane_distance_from_normal(&p, &origin, &Vector3::zeros()), 59.0);
}

#[test]
fn point_triangle_distance_type_and_value_in_every_region() {
    let [t0, t1, t2] = triangle();
    let cases = [
        (v3(0.5, 0.5, 1.0), T::P_T, 1.0),
        (v3(-1.0, -1.0, 1.0), T::P_T0, 3.0),
        (v3(3.0, -1.0, 0.0), T::P_T1, 2.0),
        (v3(-1.0, 3.0, 0.0), T::P_T2, 2.0),
        (v3(1.0, -1.0, 2.0), T::P_E0, 5.0),
        (v3(2.0, 2.0, 0.0), T::P_E1, 2.0),
        (v3(-1.0, 1.0, 1.0), T::P_E2, 2.0),
    ];
    for (p, dtype, distance) in cases {
        assert_eq!(point_triangle_distance_type(&p, &t0, &t1, &t2), dtype, "{p}");
        assert!((point_triangle_distance(&p, &t0, &t1, &t2, T::AUTO) - distance).abs() < 1e-14, "{p}");
        assert!((point_triangle_distance(&p, &t0, &t1, &t2, dtype) - distance).abs() < 1e-14, "{p}");
        assert_kernel_matches_autodiff(&PointTriangleDistance { dtype: T::AUTO }, &flatten(&[p, t0, t1, t2]));
    }
}

#[test]
fn point_triangle_distance_type_on_an_obtuse_triangle() {
    // Obtuse at t2: the region below t2 belongs to t2, the regions beside it to the edges.
    let (t0, t1, t2) = (v3(0.0, 0.0, 0.0), v3(4.0, 0.0, 0.0), v3(2.0, 0.5, 0.0));
    assert_eq!(point_triangle_distance_type(&v3(2.0, 3.0, 1.0), &t0, &t1, &t2), T::P_T2);
    assert_eq!(point_triangle_distance_type(&v3(1.0, 1.0, 0.0), &t0, &t1, &t2), T::P_E2);
    assert_eq!(point_triangle_distance_type(&v3(3.0, 1.0, 0.0), &t0, &t1, &t2), T::P_E1);
    assert_eq!(point_triangle_distance_type(&v3(2.0, 0.2, -1.0), &t0, &t1, &t2), T::P_T);
    assert_eq!(point_triangle_distance_type(&v3(2.0, -3.0, 0.0), &t0, &t1, &t2), T::P_E0);
}

#[test]
fn a_point_in_the_triangles_plane_just_beyond_a_vertex_is_closest_to_that_vertex() {
    // From a cube stack in a simulation: the corner of the upper cube lies in the plane of a
    // side face of the lower one, 5 mm beyond its top vertex t2. Rounding put (p - t2)·(t1 - t2)
    // at +1.6e-34 (not <= 0) and p's parameter along edge t1 t2 exactly at 1, so every vertex and
    // edge test failed and the type used to fall through to P_T (distance 0: a CCD reporting an
    // impact at t = 0 between bodies 5 mm apart). IPC Toolkit 1.6.1 answers P_T2; the point
    // sits exactly at the end of edge t1 t2 too, where that edge's distance is the same.
    let p = v3(-0.050000000000000065, 0.41520000000000024, -0.04999999999999996);
    let t0 = v3(-0.050000000000000065, 0.31020000000000025, -0.04999999999999996);
    let t1 = v3(-0.05000000000000003, 0.41020000000000023, 0.05000000000000004);
    let t2 = v3(-0.05000000000000007, 0.41020000000000023, -0.04999999999999996);
    let dtype = point_triangle_distance_type(&p, &t0, &t1, &t2);
    assert!(matches!(dtype, T::P_T2 | T::P_E1), "{dtype:?}");
    let d = point_triangle_distance(&p, &t0, &t1, &t2, T::AUTO);
    assert!((d - 2.5e-5).abs() < 1e-15, "{d}");
}

#[test]
fn collinear_triangle_falls_back_to_its_closest_edge() {
    let (t0, t1, t2) = (v3(0.0, 0.0, 0.0), v3(1.0, 0.0, 0.0), v3(2.0, 0.0, 0.0));
    assert!(is_triangle_degenerate(&t0, &t1, &t2));
    let cases = [
        (v3(0.5, 1.0, 0.0), T::P_E0, 1.0),
        (v3(1.5, 0.0, 2.0), T::P_E1, 4.0),
        (v3(3.0, 1.0, 0.0), T::P_T2, 2.0),
        (v3(-1.0, 0.0, 1.0), T::P_T0, 2.0),
    ];
    for (p, dtype, distance) in cases {
        assert_eq!(point_triangle_distance_type(&p, &t0, &t1, &t2), dtype, "{p}");
        assert_eq!(point_triangle_distance(&p, &t0, &t1, &t2, T::AUTO), distance, "{p}");
        assert_kernel_matches_autodiff(&PointTriangleDistance { dtype: T::AUTO }, &flatten(&[p, t0, t1, t2]));
    }
    // Asked for the plane anyway, the distance is to the triangle's line, not NaN.
    let p = v3(0.5, 1.0, 0.0);
    assert_eq!(point_triangle_distance(&p, &t0, &t1, &t2, T::P_T), 1.0);
    assert_eq!(point_plane_distance(&p, &t0, &t1, &t2), 1.0);
    assert_kernel_matches_autodiff(&PointTriangleDistance { dtype: T::P_T }, &flatten(&[p, t0, t1, t2]));
    assert_kernel_matches_autodiff(&PointPlaneDistance, &flatten(&[p, t0, t1, t2]));
}

#[test]
fn collinear_triangle_up_to_rounding_is_degenerate() {
    let (t0, t1) = (v3(0.1, 0.7, -0.3), v3(1.3, -0.2, 0.9));
    let t2 = t0 + 0.3 * (t1 - t0);
    assert!(is_triangle_degenerate(&t0, &t1, &t2));
    let p = v3(0.4, 1.0, 0.2);
    let distance = point_triangle_distance(&p, &t0, &t1, &t2, T::AUTO);
    assert!((distance - point_edge_distance(&p, &t0, &t1, E::AUTO)).abs() < 1e-15);
    assert!(!is_triangle_degenerate(&t0, &t1, &(t2 + v3(0.0, 0.0, 1e-6))));
}

#[test]
fn triangle_with_coincident_vertices_falls_back_to_point_edge_or_point_point() {
    let z = Vector3::zeros();
    let p = v3(1.0, 2.0, 2.0);
    assert_eq!(point_triangle_distance_type(&p, &z, &z, &z), T::P_T0);
    assert_eq!(point_triangle_distance(&p, &z, &z, &z, T::AUTO), 9.0);
    for dtype in [T::P_T0, T::P_T1, T::P_T2, T::P_E0, T::P_E1, T::P_E2, T::P_T, T::AUTO] {
        assert_eq!(point_triangle_distance(&p, &z, &z, &z, dtype), 9.0);
        assert_kernel_matches_autodiff(&PointTriangleDistance { dtype }, &flatten(&[p, z, z, z]));
    }
    // Two coincident vertices: a segment from t0 = t1 to t2.
    let t2 = v3(2.0, 0.0, 0.0);
    assert_eq!(point_triangle_distance_type(&v3(1.0, 1.0, 0.0), &z, &z, &t2), T::P_E1);
    assert_eq!(point_triangle_distance(&v3(1.0, 1.0, 0.0), &z, &z, &t2, T::AUTO), 1.0);
}
