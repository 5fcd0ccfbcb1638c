//! Conversions between numpy and the core's types, and the mapping of core errors to Python.

use numpy::{AllowTypeChange, PyArray1, PyArrayLikeDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// A core error as a Python exception carrying its message: `RuntimeError` for a solve that
/// did not converge, `OSError` for a file that cannot be opened, read or written,
/// `ValueError` for bad input.
pub fn to_py_err(error: diffipc::Error) -> PyErr {
    let message = error.to_string();
    to_py_err_with(&error, message)
}

/// The exception type [`to_py_err`] gives `error`, with `message` (the error's text with
/// more said around it).
pub fn to_py_err_with(error: &diffipc::Error, message: String) -> PyErr {
    match error {
        diffipc::Error::NotConverged { .. } => pyo3::exceptions::PyRuntimeError::new_err(message),
        // With an error number, OSError picks its subclass (FileNotFoundError, ...).
        diffipc::Error::FileAccess { os_error: Some(errno), .. } => {
            pyo3::exceptions::PyOSError::new_err((*errno, message))
        }
        diffipc::Error::FileAccess { os_error: None, .. } => pyo3::exceptions::PyOSError::new_err(message),
        _ => PyValueError::new_err(message),
    }
}

/// Extension to turn core results into Python results with `?`.
pub trait IntoPy<T> {
    /// Maps the error with [`to_py_err`].
    fn py(self) -> PyResult<T>;
}

impl<T> IntoPy<T> for diffipc::Result<T> {
    fn py(self) -> PyResult<T> {
        self.map_err(to_py_err)
    }
}

/// The coordinates of one 2D or 3D point (`values[..dim]`).
#[derive(Clone, Copy, Debug, Default)]
pub struct Coordinates {
    /// The coordinates, zero-padded to 3.
    pub values: [f64; 3],
    /// 2 or 3.
    pub dim: usize,
}

impl Coordinates {
    fn from_slice(name: &str, values: &[f64]) -> PyResult<Self> {
        diffipc::error::check_finite(name, values).py()?;
        let mut out = Coordinates { values: [0.0; 3], dim: values.len() };
        out.values[..values.len()].copy_from_slice(values);
        Ok(out)
    }
}

/// Reads a point (any array-like of 2 or 3 numbers, float32 or float64, shape (d,) or (d, 1))
/// as finite f64 coordinates, naming `name` in every error.
pub fn point(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Coordinates> {
    // The common case, a float64 vector, is read directly; anything else goes through
    // numpy's conversion (dtype change, lists, column vectors).
    if let Ok(array) = obj.cast::<PyArray1<f64>>() {
        let readonly = array.readonly();
        let view = readonly.as_array();
        if let (2 | 3, Some(values)) = (view.len(), view.as_slice()) {
            return Coordinates::from_slice(name, values);
        }
    }
    let array: PyArrayLikeDyn<'_, f64, AllowTypeChange> = obj.extract().map_err(|_| {
        PyValueError::new_err(format!("{name}: expected an array of 2 or 3 numbers, got {}", describe(obj)))
    })?;
    let shape = array.shape().to_vec();
    let is_vector = match shape.as_slice() {
        [n] => *n == 2 || *n == 3,
        [n, 1] | [1, n] => *n == 2 || *n == 3,
        _ => false,
    };
    if !is_vector {
        return Err(PyValueError::new_err(format!("{name}: expected 2 or 3 coordinates, got shape {shape:?}")));
    }
    let values: Vec<f64> = array.as_array().iter().copied().collect();
    Coordinates::from_slice(name, &values)
}

/// Reads several points of one common dimension; `names` name them in errors.
pub fn points<const K: usize>(names: [&str; K], objs: [&Bound<'_, PyAny>; K]) -> PyResult<(usize, [Coordinates; K])> {
    let mut out = [Coordinates::default(); K];
    for k in 0..K {
        out[k] = point(names[k], objs[k])?;
    }
    let dim = out[0].dim;
    if let Some(k) = (1..K).find(|&k| out[k].dim != dim) {
        return Err(PyValueError::new_err(format!(
            "{}: has {} coordinates but {} has {dim}; all points must have the same dimension",
            names[k], out[k].dim, names[0]
        )));
    }
    Ok((dim, out))
}

/// A short description of a Python object for error messages.
pub fn describe(obj: &Bound<'_, PyAny>) -> String {
    match obj.get_type().name() {
        Ok(name) => format!("an object of type {name}"),
        Err(_) => "an object of unknown type".to_owned(),
    }
}

/// A count or an index from Python: a non-negative integer that fits in `usize`.
///
/// pyo3's own `usize` argument answers a negative or too large integer with OverflowError;
/// this one raises ValueError ("expected a non-negative integer, got -1"), and TypeError for
/// a float or another non-integer, and pyo3 notes the argument's name on either.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Count(pub usize);

impl<'a, 'py> FromPyObject<'a, 'py> for Count {
    type Error = PyErr;

    fn extract(obj: pyo3::Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        let index = obj.call_method0("__index__").map_err(|_| {
            pyo3::exceptions::PyTypeError::new_err(format!("expected an integer, got {}", describe(&obj)))
        })?;
        index.extract::<usize>().map(Count).map_err(|_| {
            let text = index.str().map(|s| s.to_string()).unwrap_or_default();
            PyValueError::new_err(format!("expected a non-negative integer below 2^64, got {text}"))
        })
    }
}

/// A constructor argument of the collision views, read with [`Count`]'s checks for ids.
pub struct Arg<T>(pub T);

impl<'a, 'py> FromPyObject<'a, 'py> for Arg<usize> {
    type Error = PyErr;

    fn extract(obj: pyo3::Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        Ok(Arg(obj.extract::<Count>()?.0))
    }
}

impl<'a, 'py> FromPyObject<'a, 'py> for Arg<f64> {
    type Error = PyErr;

    fn extract(obj: pyo3::Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        obj.extract::<f64>().map(Arg)
    }
}

impl<'a, 'py> FromPyObject<'a, 'py> for Arg<crate::distance::EdgeEdgeDistanceType> {
    type Error = PyErr;

    fn extract(obj: pyo3::Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        obj.extract::<crate::distance::EdgeEdgeDistanceType>().map(Arg).map_err(Into::into)
    }
}
