//! Small fixed-size points in, numpy arrays out.

use nalgebra::{SMatrix, SVector};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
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
pub fn matrix<'py, const R: usize, const C: usize>(py: Python<'py>, m: &SMatrix<f64, R, C>) -> Bound<'py, PyArray2<f64>> {
    let row_major: Vec<f64> = m.transpose().as_slice().to_vec();
    PyArray1::from_vec(py, row_major).reshape([R, C]).expect("R * C entries reshape to (R, C)")
}
