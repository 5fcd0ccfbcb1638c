//! Small fixed-size points in, numpy arrays out.

use nalgebra::{SMatrix, SVector};
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::convert::points;

/// `K` points of one dimension, 2 or 3, read from Python with their names for errors.
pub enum Points<const K: usize> {
    /// Every point is 2D.
    D2([SVector<f64, 2>; K]),
    /// Every point is 3D.
    D3([SVector<f64, 3>; K]),
}

impl<const K: usize> Points<K> {
    /// Reads `objs`, all 2D or all 3D.
    pub fn read(names: [&str; K], objs: [&Bound<'_, PyAny>; K]) -> PyResult<Self> {
        let (dim, values) = points(names, objs)?;
        Ok(if dim == 2 {
            Points::D2(values.map(|c| SVector::from_column_slice(&c.values[..2])))
        } else {
            Points::D3(values.map(|c| SVector::from_column_slice(&c.values)))
        })
    }

    /// Reads `objs`, all 3D; `what` names the primitive in the error.
    pub fn read_3d(names: [&str; K], objs: [&Bound<'_, PyAny>; K], what: &str) -> PyResult<[SVector<f64, 3>; K]> {
        match Self::read(names, objs)? {
            Points::D3(p) => Ok(p),
            Points::D2(_) => Err(PyValueError::new_err(format!("{what} is defined in 3D only, got 2D points"))),
        }
    }
}

/// A vector as a 1-D numpy array.
pub fn vector<'py, const N: usize>(py: Python<'py>, v: &SVector<f64, N>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v.as_slice())
}

/// A matrix as a 2-D C-ordered numpy array.
pub fn matrix<'py, const R: usize, const C: usize>(
    py: Python<'py>,
    m: &SMatrix<f64, R, C>,
) -> Bound<'py, PyArray2<f64>> {
    let row_major: Vec<f64> = m.transpose().as_slice().to_vec();
    PyArray1::from_vec(py, row_major).reshape([R, C]).expect("R * C entries reshape to (R, C)")
}

/// An (N, d) array of coordinates read from Python, flat row-major: borrowed from the numpy
/// array when it already is C-contiguous float64 (no copy), converted once otherwise (other
/// memory orders, strided views, float32, integers, lists).
///
/// The borrow is a numpy-crate readonly borrow, so while it lives no Rust code can write the
/// array; `as_slice` gives a `&[f64]`, which is `Send`, so the computation may run with the
/// GIL released. Python code writing the same array from another thread during the call is,
/// as for every numpy extension, the caller's responsibility.
pub struct Positions<'py> {
    array: numpy::PyArrayLike2<'py, f64, numpy::AllowTypeChange>,
    /// The row-major copy when the array's layout is not C-contiguous.
    converted: Option<Vec<f64>>,
}

impl Positions<'_> {
    /// The coordinates, flat row-major.
    pub fn as_slice(&self) -> &[f64] {
        match &self.converted {
            Some(values) => values,
            None => self.array.as_slice().expect("checked C-contiguous when read"),
        }
    }

    /// The coordinates as an owned vector (for a core type that keeps them).
    pub fn into_vec(self) -> Vec<f64> {
        match self.converted {
            Some(values) => values,
            None => self.as_slice().to_vec(),
        }
    }
}

impl std::ops::Deref for Positions<'_> {
    type Target = [f64];
    fn deref(&self) -> &[f64] {
        self.as_slice()
    }
}

/// Reads an (N, d) array of finite coordinates (any real dtype and memory order) without
/// copying when it is C-contiguous float64 (see [`Positions`]); `dims` lists the accepted d.
/// Returns the values and d.
pub fn positions_view<'py>(name: &str, obj: &Bound<'py, PyAny>, dims: &[usize]) -> PyResult<(Positions<'py>, usize)> {
    // numpy would turn booleans into 0/1 and drop imaginary parts: neither is a coordinate.
    if let Ok(untyped) = obj.cast::<numpy::PyUntypedArray>() {
        let kind = numpy::PyArrayDescrMethods::kind(&untyped.dtype());
        if kind == b'b' || kind == b'c' {
            let what = if kind == b'b' { "boolean" } else { "complex" };
            return Err(PyValueError::new_err(format!("{name}: expected real coordinates, got a {what} array")));
        }
    }
    let array: numpy::PyArrayLike2<'py, f64, numpy::AllowTypeChange> = obj.extract().map_err(|_| {
        PyValueError::new_err(format!("{name}: expected a 2-D array of shape (num_vertices, dim) of numbers"))
    })?;
    let [rows, cols] = [array.shape()[0], array.shape()[1]];
    if !dims.contains(&cols) {
        return Err(PyValueError::new_err(format!(
            "{name}: expected shape (num_vertices, {}), got ({rows}, {cols})",
            dims.iter().map(|d| d.to_string()).collect::<Vec<_>>().join(" or ")
        )));
    }
    // numpy's `as_slice` also accepts Fortran-contiguous data (in column order), so the row-major
    // layout is checked here; anything else is copied in row-major order.
    let converted = if array.is_c_contiguous() { None } else { Some(row_major(&array, rows, cols)) };
    let values = Positions { array, converted };
    diffipc::error::check_finite(name, &values).map_err(crate::convert::to_py_err)?;
    Ok((values, cols))
}

/// The (rows, cols) array's values in row-major order. A Fortran-ordered array is transposed
/// from its column-major memory and rows with contiguous entries (row-strided views) are copied
/// a row at a time: both several times faster than an element-wise strided iteration.
fn row_major(array: &numpy::PyReadonlyArray2<'_, f64>, rows: usize, cols: usize) -> Vec<f64> {
    let mut out = Vec::with_capacity(rows * cols);
    if let (true, Ok(column_major)) = (array.is_fortran_contiguous(), array.as_slice()) {
        for i in 0..rows {
            out.extend((0..cols).map(|j| column_major[j * rows + i]));
        }
        return out;
    }
    for row in array.as_array().rows() {
        match row.as_slice() {
            Some(values) => out.extend_from_slice(values),
            None => out.extend(row.iter().copied()),
        }
    }
    out
}

/// Reads an (N, d) array of finite coordinates (any real dtype and memory order) as an owned
/// flat row-major vector, for the core types that keep their positions (meshes); `dims`
/// lists the accepted d. Returns the values and d.
pub fn positions(name: &str, obj: &Bound<'_, PyAny>, dims: &[usize]) -> PyResult<(Vec<f64>, usize)> {
    let (values, dim) = positions_view(name, obj, dims)?;
    Ok((values.into_vec(), dim))
}

/// Reads an (M, W) array of non-negative integer indices (int32, int64 or unsigned; any
/// memory order). An empty sequence is M = 0. Floats are refused rather than truncated.
pub fn indices<const W: usize>(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Vec<[usize; W]>> {
    let py = obj.py();
    let numpy = py.import("numpy")?;
    let array = numpy.call_method1("asarray", (obj,))?;
    let size: usize = array.getattr("size")?.extract()?;
    if size == 0 {
        return Ok(Vec::new());
    }
    let kind: String = array.getattr("dtype")?.getattr("kind")?.extract()?;
    if kind != "i" && kind != "u" {
        return Err(PyValueError::new_err(format!("{name}: expected integer indices, got dtype kind '{kind}'")));
    }
    // Already int64 (the usual case): no copy before the checked conversion to usize below.
    // Unsigned arrays go through uint64, so that values of 2^63 and more are not wrapped.
    let kwargs = pyo3::types::PyDict::new(py);
    kwargs.set_item("copy", false)?;
    if kind == "u" {
        let array = array.call_method("astype", ("uint64",), Some(&kwargs))?;
        rows_of_indices(name, &array.extract::<numpy::PyReadonlyArrayDyn<'_, u64>>()?)
    } else {
        let array = array.call_method("astype", ("int64",), Some(&kwargs))?;
        rows_of_indices(name, &array.extract::<numpy::PyReadonlyArrayDyn<'_, i64>>()?)
    }
}

/// The rows of an (M, W) integer array as indices, each checked to be a `usize`.
fn rows_of_indices<const W: usize, T>(name: &str, array: &numpy::PyReadonlyArrayDyn<'_, T>) -> PyResult<Vec<[usize; W]>>
where
    T: numpy::Element + Copy + std::fmt::Display,
    usize: TryFrom<T>,
{
    let shape = array.shape().to_vec();
    if shape.len() != 2 || shape[1] != W {
        return Err(PyValueError::new_err(format!("{name}: expected shape (n, {W}), got {shape:?}")));
    }
    let view = array.as_array();
    let mut out = Vec::with_capacity(shape[0]);
    for (row, values) in view.outer_iter().enumerate() {
        let mut entry = [0usize; W];
        for (col, &value) in values.iter().enumerate() {
            entry[col] = usize::try_from(value).map_err(|_| {
                PyValueError::new_err(format!("{name}: entry ({row}, {col}) is {value}; indices must be >= 0"))
            })?;
        }
        out.push(entry);
    }
    Ok(out)
}

/// A flat row-major vector as an (N, d) numpy array.
pub fn positions_to_numpy<'py>(py: Python<'py>, values: &[f64], dim: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
    PyArray1::from_slice(py, values).reshape([values.len() / dim.max(1), dim])
}

/// Index rows as an (M, W) int64 numpy array.
pub fn indices_to_numpy<'py, const W: usize>(
    py: Python<'py>,
    rows: &[[usize; W]],
) -> PyResult<Bound<'py, PyArray2<i64>>> {
    let flat: Vec<i64> = rows.iter().flatten().map(|&i| i as i64).collect();
    PyArray1::from_vec(py, flat).reshape([rows.len(), W])
}
