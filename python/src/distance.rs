//! Squared distances with their gradients, Hessians and types (IPC Toolkit's names).

use diffipc::distance as core;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

use crate::arrays::{Points, matrix, vector};
use crate::enums::mirror_enum;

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
/// 3D points only. An optional `dtype` argument (default AUTO) is passed through.
macro_rules! distance_kernel {
    (2d3d $value:ident, $gradient:ident, $hessian:ident, [$($arg:ident),+], $n2:literal, $n3:literal $(, $dtype:ident: $dty:ty)?) => {
        #[doc = concat!("Squared distance; see the Rust `diffipc::distance::", stringify!($value), "`.")]
        #[pyfunction]
        #[pyo3(signature = ($($arg),+ $(, $dtype = <$dty>::AUTO)?))]
        pub fn $value($($arg: &Bound<'_, PyAny>),+ $(, $dtype: $dty)?) -> PyResult<f64> {
            Ok(match Points::read([$(stringify!($arg)),+], [$($arg),+])? {
                Points::D2([$($arg),+]) => core::$value($(&$arg),+ $(, $dtype.into())?),
                Points::D3([$($arg),+]) => core::$value($(&$arg),+ $(, $dtype.into())?),
            })
        }

        #[doc = concat!("Gradient of `", stringify!($value), "` with respect to the row-flattened points.")]
        #[pyfunction]
        #[pyo3(signature = ($($arg),+ $(, $dtype = <$dty>::AUTO)?))]
        pub fn $gradient<'py>(py: Python<'py>, $($arg: &Bound<'py, PyAny>),+ $(, $dtype: $dty)?) -> PyResult<Bound<'py, PyArray1<f64>>> {
            Ok(match Points::read([$(stringify!($arg)),+], [$($arg),+])? {
                Points::D2([$($arg),+]) => vector(py, &core::$gradient::<2, $n2>($(&$arg),+ $(, $dtype.into())?)),
                Points::D3([$($arg),+]) => vector(py, &core::$gradient::<3, $n3>($(&$arg),+ $(, $dtype.into())?)),
            })
        }

        #[doc = concat!("Hessian of `", stringify!($value), "` with respect to the row-flattened points.")]
        #[pyfunction]
        #[pyo3(signature = ($($arg),+ $(, $dtype = <$dty>::AUTO)?))]
        pub fn $hessian<'py>(py: Python<'py>, $($arg: &Bound<'py, PyAny>),+ $(, $dtype: $dty)?) -> PyResult<Bound<'py, PyArray2<f64>>> {
            Ok(match Points::read([$(stringify!($arg)),+], [$($arg),+])? {
                Points::D2([$($arg),+]) => matrix(py, &core::$hessian::<2, $n2>($(&$arg),+ $(, $dtype.into())?)),
                Points::D3([$($arg),+]) => matrix(py, &core::$hessian::<3, $n3>($(&$arg),+ $(, $dtype.into())?)),
            })
        }
    };
    (3d $value:ident, $gradient:ident, $hessian:ident, [$($arg:ident),+] $(, $dtype:ident: $dty:ty)?) => {
        #[doc = concat!("Squared distance in 3D; see the Rust `diffipc::distance::", stringify!($value), "`.")]
        #[pyfunction]
        #[pyo3(signature = ($($arg),+ $(, $dtype = <$dty>::AUTO)?))]
        pub fn $value($($arg: &Bound<'_, PyAny>),+ $(, $dtype: $dty)?) -> PyResult<f64> {
            let [$($arg),+] = Points::read_3d([$(stringify!($arg)),+], [$($arg),+], stringify!($value))?;
            Ok(core::$value($(&$arg),+ $(, $dtype.into())?))
        }

        #[doc = concat!("Gradient of `", stringify!($value), "` with respect to the row-flattened points.")]
        #[pyfunction]
        #[pyo3(signature = ($($arg),+ $(, $dtype = <$dty>::AUTO)?))]
        pub fn $gradient<'py>(py: Python<'py>, $($arg: &Bound<'py, PyAny>),+ $(, $dtype: $dty)?) -> PyResult<Bound<'py, PyArray1<f64>>> {
            let [$($arg),+] = Points::read_3d([$(stringify!($arg)),+], [$($arg),+], stringify!($value))?;
            Ok(vector(py, &core::$gradient($(&$arg),+ $(, $dtype.into())?)))
        }

        #[doc = concat!("Hessian of `", stringify!($value), "` with respect to the row-flattened points.")]
        #[pyfunction]
        #[pyo3(signature = ($($arg),+ $(, $dtype = <$dty>::AUTO)?))]
        pub fn $hessian<'py>(py: Python<'py>, $($arg: &Bound<'py, PyAny>),+ $(, $dtype: $dty)?) -> PyResult<Bound<'py, PyArray2<f64>>> {
            let [$($arg),+] = Points::read_3d([$(stringify!($arg)),+], [$($arg),+], stringify!($value))?;
            Ok(matrix(py, &core::$hessian($(&$arg),+ $(, $dtype.into())?)))
        }
    };
}

distance_kernel!(2d3d point_point_distance, point_point_distance_gradient, point_point_distance_hessian, [p0, p1], 4, 6);
distance_kernel!(2d3d point_line_distance, point_line_distance_gradient, point_line_distance_hessian, [p, e0, e1], 6, 9);
distance_kernel!(2d3d point_edge_distance, point_edge_distance_gradient, point_edge_distance_hessian, [p, e0, e1], 6, 9, dtype: PointEdgeDistanceType);
distance_kernel!(3d point_triangle_distance, point_triangle_distance_gradient, point_triangle_distance_hessian, [p, t0, t1, t2], dtype: PointTriangleDistanceType);
distance_kernel!(3d point_plane_distance, point_plane_distance_gradient, point_plane_distance_hessian, [p, t0, t1, t2]);
distance_kernel!(3d point_plane_distance_from_normal, point_plane_distance_from_normal_gradient, point_plane_distance_from_normal_hessian, [p, origin, normal]);

/// The closest feature of the edge `(e0, e1)` to the point `p` (2D or 3D).
#[pyfunction]
pub fn point_edge_distance_type(p: &Bound<'_, PyAny>, e0: &Bound<'_, PyAny>, e1: &Bound<'_, PyAny>) -> PyResult<PointEdgeDistanceType> {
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

/// Registers this file's classes and functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PointEdgeDistanceType>()?;
    m.add_class::<PointTriangleDistanceType>()?;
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
