//! Squared distances with their gradients, Hessians and types (IPC Toolkit's names).

use diffipc::distance as core;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

use crate::arrays::{Points, matrix, vector};
use crate::enums::{CoreArgument, mirror_enum};

mirror_enum!(PointEdgeDistanceType, "PointEdgeDistanceType", core::PointEdgeDistanceType, [P_E0, P_E1, P_E], AUTO);
mirror_enum!(
    PointTriangleDistanceType,
    "PointTriangleDistanceType",
    core::PointTriangleDistanceType,
    [P_T0, P_T1, P_T2, P_E0, P_E1, P_E2, P_T],
    AUTO
);

/// Defines the Python value, gradient and Hessian of a core distance kernel.
///
/// `2d3d` kernels take points of one dimension, 2 or 3 (`N2`/`N3` dofs); `3d` kernels take
/// 3D points only. An optional trailing argument (a distance type, defaulting to AUTO, or a
/// threshold) is checked and passed through.
macro_rules! distance_kernel {
    (2d3d $value:ident, $gradient:ident, $hessian:ident, [$($arg:ident),+], $n2:literal, $n3:literal $(, $dtype:ident: $dty:ty $(= $default:expr)?)?) => {
        #[doc = concat!("Squared distance; see the Rust `diffipc::distance::", stringify!($value), "`.")]
        #[pyfunction]
        #[pyo3(signature = ($($arg),+ $(, $dtype $(= $default)?)?))]
        pub fn $value($($arg: &Bound<'_, PyAny>),+ $(, $dtype: $dty)?) -> PyResult<f64> {
            Ok(match Points::read([$(stringify!($arg)),+], [$($arg),+])? {
                Points::D2([$($arg),+]) => core::$value($(&$arg),+ $(, $dtype.to_core(stringify!($dtype))?)?),
                Points::D3([$($arg),+]) => core::$value($(&$arg),+ $(, $dtype.to_core(stringify!($dtype))?)?),
            })
        }

        #[doc = concat!("Gradient of `", stringify!($value), "` with respect to the row-flattened points.")]
        #[pyfunction]
        #[pyo3(signature = ($($arg),+ $(, $dtype $(= $default)?)?))]
        pub fn $gradient<'py>(py: Python<'py>, $($arg: &Bound<'py, PyAny>),+ $(, $dtype: $dty)?) -> PyResult<Bound<'py, PyArray1<f64>>> {
            Ok(match Points::read([$(stringify!($arg)),+], [$($arg),+])? {
                Points::D2([$($arg),+]) => vector(py, &core::$gradient::<2, $n2>($(&$arg),+ $(, $dtype.to_core(stringify!($dtype))?)?)),
                Points::D3([$($arg),+]) => vector(py, &core::$gradient::<3, $n3>($(&$arg),+ $(, $dtype.to_core(stringify!($dtype))?)?)),
            })
        }

        #[doc = concat!("Hessian of `", stringify!($value), "` with respect to the row-flattened points.")]
        #[pyfunction]
        #[pyo3(signature = ($($arg),+ $(, $dtype $(= $default)?)?))]
        pub fn $hessian<'py>(py: Python<'py>, $($arg: &Bound<'py, PyAny>),+ $(, $dtype: $dty)?) -> PyResult<Bound<'py, PyArray2<f64>>> {
            Ok(match Points::read([$(stringify!($arg)),+], [$($arg),+])? {
                Points::D2([$($arg),+]) => matrix(py, &core::$hessian::<2, $n2>($(&$arg),+ $(, $dtype.to_core(stringify!($dtype))?)?)),
                Points::D3([$($arg),+]) => matrix(py, &core::$hessian::<3, $n3>($(&$arg),+ $(, $dtype.to_core(stringify!($dtype))?)?)),
            })
        }
    };
    (3d $value:ident, $gradient:ident, $hessian:ident, [$($arg:ident),+] $(, $dtype:ident: $dty:ty $(= $default:expr)?)?) => {
        #[doc = concat!("Squared distance in 3D; see the Rust `diffipc::distance::", stringify!($value), "`.")]
        #[pyfunction]
        #[pyo3(signature = ($($arg),+ $(, $dtype $(= $default)?)?))]
        pub fn $value($($arg: &Bound<'_, PyAny>),+ $(, $dtype: $dty)?) -> PyResult<f64> {
            let [$($arg),+] = Points::read_3d([$(stringify!($arg)),+], [$($arg),+], stringify!($value))?;
            Ok(core::$value($(&$arg),+ $(, $dtype.to_core(stringify!($dtype))?)?))
        }

        #[doc = concat!("Gradient of `", stringify!($value), "` with respect to the row-flattened points.")]
        #[pyfunction]
        #[pyo3(signature = ($($arg),+ $(, $dtype $(= $default)?)?))]
        pub fn $gradient<'py>(py: Python<'py>, $($arg: &Bound<'py, PyAny>),+ $(, $dtype: $dty)?) -> PyResult<Bound<'py, PyArray1<f64>>> {
            let [$($arg),+] = Points::read_3d([$(stringify!($arg)),+], [$($arg),+], stringify!($value))?;
            Ok(vector(py, &core::$gradient($(&$arg),+ $(, $dtype.to_core(stringify!($dtype))?)?)))
        }

        #[doc = concat!("Hessian of `", stringify!($value), "` with respect to the row-flattened points.")]
        #[pyfunction]
        #[pyo3(signature = ($($arg),+ $(, $dtype $(= $default)?)?))]
        pub fn $hessian<'py>(py: Python<'py>, $($arg: &Bound<'py, PyAny>),+ $(, $dtype: $dty)?) -> PyResult<Bound<'py, PyArray2<f64>>> {
            let [$($arg),+] = Points::read_3d([$(stringify!($arg)),+], [$($arg),+], stringify!($value))?;
            Ok(matrix(py, &core::$hessian($(&$arg),+ $(, $dtype.to_core(stringify!($dtype))?)?)))
        }
    };
}

distance_kernel!(2d3d point_point_distance, point_point_distance_gradient, point_point_distance_hessian, [p0, p1], 4, 6);
distance_kernel!(2d3d point_line_distance, point_line_distance_gradient, point_line_distance_hessian, [p, e0, e1], 6, 9);
distance_kernel!(2d3d point_edge_distance, point_edge_distance_gradient, point_edge_distance_hessian, [p, e0, e1], 6, 9, dtype: PointEdgeDistanceType = PointEdgeDistanceType::AUTO);
mirror_enum!(
    EdgeEdgeDistanceType,
    "EdgeEdgeDistanceType",
    core::EdgeEdgeDistanceType,
    [EA0_EB0, EA0_EB1, EA1_EB0, EA1_EB1, EA_EB0, EA_EB1, EA0_EB, EA1_EB, EA_EB],
    AUTO
);

distance_kernel!(3d point_triangle_distance, point_triangle_distance_gradient, point_triangle_distance_hessian, [p, t0, t1, t2], dtype: PointTriangleDistanceType = PointTriangleDistanceType::AUTO);
distance_kernel!(3d point_plane_distance, point_plane_distance_gradient, point_plane_distance_hessian, [p, t0, t1, t2]);
distance_kernel!(3d line_line_distance, line_line_distance_gradient, line_line_distance_hessian, [ea0, ea1, eb0, eb1]);
distance_kernel!(3d edge_edge_distance, edge_edge_distance_gradient, edge_edge_distance_hessian, [ea0, ea1, eb0, eb1], dtype: EdgeEdgeDistanceType = EdgeEdgeDistanceType::AUTO);
distance_kernel!(3d edge_edge_cross_squarednorm, edge_edge_cross_squarednorm_gradient, edge_edge_cross_squarednorm_hessian, [ea0, ea1, eb0, eb1]);
distance_kernel!(3d edge_edge_mollifier, edge_edge_mollifier_gradient, edge_edge_mollifier_hessian, [ea0, ea1, eb0, eb1], eps_x: f64);
distance_kernel!(3d point_plane_distance_from_normal, point_plane_distance_from_normal_gradient, point_plane_distance_from_normal_hessian, [p, origin, normal]);

/// The closest feature of the edge `(e0, e1)` to the point `p` (2D or 3D).
#[pyfunction]
pub fn point_edge_distance_type(
    p: &Bound<'_, PyAny>,
    e0: &Bound<'_, PyAny>,
    e1: &Bound<'_, PyAny>,
) -> PyResult<PointEdgeDistanceType> {
    Ok(match Points::read(["p", "e0", "e1"], [p, e0, e1])? {
        Points::D2([p, e0, e1]) => core::point_edge_distance_type(&p, &e0, &e1),
        Points::D3([p, e0, e1]) => core::point_edge_distance_type(&p, &e0, &e1),
    }
    .into())
}

/// The closest feature of the triangle `(t0, t1, t2)` to the point `p`.
#[pyfunction]
pub fn point_triangle_distance_type(
    p: &Bound<'_, PyAny>,
    t0: &Bound<'_, PyAny>,
    t1: &Bound<'_, PyAny>,
    t2: &Bound<'_, PyAny>,
) -> PyResult<PointTriangleDistanceType> {
    let [p, t0, t1, t2] = Points::read_3d(["p", "t0", "t1", "t2"], [p, t0, t1, t2], "point_triangle_distance_type")?;
    Ok(core::point_triangle_distance_type(&p, &t0, &t1, &t2).into())
}

/// Defines a Python edge-edge distance-type function over the core function of that name.
macro_rules! edge_edge_type_function {
    ($name:ident, $doc:literal) => {
        #[doc = $doc]
        #[pyfunction]
        pub fn $name(
            ea0: &Bound<'_, PyAny>,
            ea1: &Bound<'_, PyAny>,
            eb0: &Bound<'_, PyAny>,
            eb1: &Bound<'_, PyAny>,
        ) -> PyResult<EdgeEdgeDistanceType> {
            let [ea0, ea1, eb0, eb1] =
                Points::read_3d(["ea0", "ea1", "eb0", "eb1"], [ea0, ea1, eb0, eb1], stringify!($name))?;
            Ok(core::$name(&ea0, &ea1, &eb0, &eb1).into())
        }
    };
}

edge_edge_type_function!(
    edge_edge_distance_type,
    "The closest pair of features of the edges (ea0, ea1) and (eb0, eb1); nearly parallel edges (|u x v|^2 < 2.5e-16 |u|^2 |v|^2) take the parallel classification."
);
edge_edge_type_function!(
    edge_edge_parallel_distance_type,
    "The closest pair of features of two edges taken as parallel (point-edge or point-point)."
);

/// The mollifier threshold $\epsilon_x = 10^{-3} \lVert e_a \rVert^2 \lVert e_b \rVert^2$ from rest positions.
#[pyfunction]
pub fn edge_edge_mollifier_threshold(
    ea0_rest: &Bound<'_, PyAny>,
    ea1_rest: &Bound<'_, PyAny>,
    eb0_rest: &Bound<'_, PyAny>,
    eb1_rest: &Bound<'_, PyAny>,
) -> PyResult<f64> {
    let [a0, a1, b0, b1] = Points::read_3d(
        ["ea0_rest", "ea1_rest", "eb0_rest", "eb1_rest"],
        [ea0_rest, ea1_rest, eb0_rest, eb1_rest],
        "edge_edge_mollifier_threshold",
    )?;
    Ok(core::edge_edge_mollifier_threshold(&a0, &a1, &b0, &b1))
}

/// The scalar mollifier $m(x) = (2 - x/\epsilon_x)(x/\epsilon_x)$ for $x < \epsilon_x$, 1 beyond.
#[pyfunction]
pub fn mollifier(x: f64, eps_x: f64) -> PyResult<f64> {
    let x = x.to_core("x")?;
    Ok(core::mollifier(x, eps_x.to_core("eps_x")?))
}

/// Registers this file's classes and functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PointEdgeDistanceType>()?;
    m.add_class::<PointTriangleDistanceType>()?;
    m.add_class::<EdgeEdgeDistanceType>()?;
    m.add_function(wrap_pyfunction!(line_line_distance, m)?)?;
    m.add_function(wrap_pyfunction!(line_line_distance_gradient, m)?)?;
    m.add_function(wrap_pyfunction!(line_line_distance_hessian, m)?)?;
    m.add_function(wrap_pyfunction!(edge_edge_distance, m)?)?;
    m.add_function(wrap_pyfunction!(edge_edge_distance_gradient, m)?)?;
    m.add_function(wrap_pyfunction!(edge_edge_distance_hessian, m)?)?;
    m.add_function(wrap_pyfunction!(edge_edge_distance_type, m)?)?;
    m.add_function(wrap_pyfunction!(edge_edge_parallel_distance_type, m)?)?;
    m.add_function(wrap_pyfunction!(edge_edge_cross_squarednorm, m)?)?;
    m.add_function(wrap_pyfunction!(edge_edge_cross_squarednorm_gradient, m)?)?;
    m.add_function(wrap_pyfunction!(edge_edge_cross_squarednorm_hessian, m)?)?;
    m.add_function(wrap_pyfunction!(edge_edge_mollifier, m)?)?;
    m.add_function(wrap_pyfunction!(edge_edge_mollifier_gradient, m)?)?;
    m.add_function(wrap_pyfunction!(edge_edge_mollifier_hessian, m)?)?;
    m.add_function(wrap_pyfunction!(edge_edge_mollifier_threshold, m)?)?;
    m.add_function(wrap_pyfunction!(mollifier, m)?)?;
    m.add_function(wrap_pyfunction!(point_point_distance, m)?)?;
    m.add_function(wrap_pyfunction!(point_point_distance_gradient, m)?)?;
    m.add_function(wrap_pyfunction!(point_point_distance_hessian, m)?)?;
    m.add_function(wrap_pyfunction!(point_line_distance, m)?)?;
    m.add_function(wrap_pyfunction!(point_line_distance_gradient, m)?)?;
    m.add_function(wrap_pyfunction!(point_line_distance_hessian, m)?)?;
    m.add_function(wrap_pyfunction!(point_edge_distance, m)?)?;
    m.add_function(wrap_pyfunction!(point_edge_distance_gradient, m)?)?;
    m.add_function(wrap_pyfunction!(point_edge_distance_hessian, m)?)?;
    m.add_function(wrap_pyfunction!(point_edge_distance_type, m)?)?;
    m.add_function(wrap_pyfunction!(point_triangle_distance, m)?)?;
    m.add_function(wrap_pyfunction!(point_triangle_distance_gradient, m)?)?;
    m.add_function(wrap_pyfunction!(point_triangle_distance_hessian, m)?)?;
    m.add_function(wrap_pyfunction!(point_triangle_distance_type, m)?)?;
    m.add_function(wrap_pyfunction!(point_plane_distance, m)?)?;
    m.add_function(wrap_pyfunction!(point_plane_distance_gradient, m)?)?;
    m.add_function(wrap_pyfunction!(point_plane_distance_hessian, m)?)?;
    m.add_function(wrap_pyfunction!(point_plane_distance_from_normal, m)?)?;
    m.add_function(wrap_pyfunction!(point_plane_distance_from_normal_gradient, m)?)?;
    m.add_function(wrap_pyfunction!(point_plane_distance_from_normal_hessian, m)?)?;
    Ok(())
}
