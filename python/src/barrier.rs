//! Barrier functions b(d, dhat) as IPC Toolkit's Python classes, and the free clamped-log functions.

use diffipc::barrier::{self as core, Barrier};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// `d` must not be NaN (it may be <= 0: the log barriers are +inf there); `dhat` must be
/// positive and finite.
fn check_arguments(d: f64, dhat: f64) -> PyResult<()> {
    if d.is_nan() {
        return Err(PyValueError::new_err("d: the distance is NaN"));
    }
    diffipc::error::check_positive("dhat", dhat).map_err(crate::convert::to_py_err)
}

/// Defines a Python class for a core barrier: `b(d, dhat)`, its derivatives and units.
macro_rules! barrier_class {
    ($name:ident, $doc:literal) => {
        #[doc = $doc]
        #[pyclass(frozen, module = "diffipc", from_py_object)]
        #[derive(Clone, Default)]
        pub struct $name;

        #[pymethods]
        impl $name {
            #[new]
            fn new() -> Self {
                $name
            }

            /// The barrier b(d, dhat) of the squared distance d.
            fn __call__(&self, d: f64, dhat: f64) -> PyResult<f64> {
                check_arguments(d, dhat)?;
                Ok(core::$name.value(d, dhat))
            }

            /// db/dd.
            fn first_derivative(&self, d: f64, dhat: f64) -> PyResult<f64> {
                check_arguments(d, dhat)?;
                Ok(core::$name.first_derivative(d, dhat))
            }

            /// d^2b/dd^2.
            fn second_derivative(&self, d: f64, dhat: f64) -> PyResult<f64> {
                check_arguments(d, dhat)?;
                Ok(core::$name.second_derivative(d, dhat))
            }

            /// The units of the barrier's value for this dhat (scales the barrier stiffness).
            fn units(&self, dhat: f64) -> PyResult<f64> {
                check_arguments(0.0, dhat)?;
                Ok(core::$name.units(dhat))
            }

            fn __repr__(&self) -> &'static str {
                concat!(stringify!($name), "()")
            }

            fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
                other.cast::<$name>().is_ok()
            }

            fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, ())> {
                Ok((slf.get_type().into_any(), ()))
            }
        }
    };
}

barrier_class!(
    ClampedLogBarrier,
    "Clamped log barrier (Li et al. 2020): b(d) = -(d - dhat)^2 ln(d / dhat) on 0 < d < dhat, 0 beyond, +inf at d <= 0."
);
barrier_class!(
    NormalizedClampedLogBarrier,
    "Normalized clamped log barrier (Li et al. 2023): b(d) = -(d/dhat - 1)^2 ln(d/dhat) on 0 < d < dhat, 0 beyond; unitless."
);
barrier_class!(
    ClampedLogSqBarrier,
    "Clamped log-squared barrier (Huang et al. 2024): b(d) = (d - dhat)^2 ln^2(d / dhat) on 0 < d < dhat, 0 beyond."
);
barrier_class!(
    CubicBarrier,
    "Cubic barrier (Ando 2024): b(d) = -2/(3 dhat) (d - dhat)^3 on d < dhat, 0 beyond (finite, continued below 0)."
);
barrier_class!(
    TwoStageBarrier,
    "Two-stage barrier (Chen et al. 2025): -dhat^2/4 (ln(2d/dhat) - 1/2) on 0 < d < dhat/2, (dhat - d)^2 / 2 on dhat/2 <= d < dhat, 0 beyond; C^2 at dhat/2."
);

/// The core barrier named by a Python barrier object (one of the five classes above).
pub fn barrier_kind(obj: &Bound<'_, PyAny>) -> PyResult<core::BarrierKind> {
    use core::BarrierKind::*;
    Ok(if obj.cast::<ClampedLogBarrier>().is_ok() {
        ClampedLog
    } else if obj.cast::<NormalizedClampedLogBarrier>().is_ok() {
        NormalizedClampedLog
    } else if obj.cast::<ClampedLogSqBarrier>().is_ok() {
        ClampedLogSq
    } else if obj.cast::<CubicBarrier>().is_ok() {
        Cubic
    } else if obj.cast::<TwoStageBarrier>().is_ok() {
        TwoStage
    } else {
        return Err(pyo3::exceptions::PyTypeError::new_err(
            "barrier: expected one of ClampedLogBarrier, NormalizedClampedLogBarrier, ClampedLogSqBarrier, CubicBarrier, TwoStageBarrier",
        ));
    })
}

/// The Python object of a core barrier.
pub fn barrier_object(py: Python<'_>, kind: core::BarrierKind) -> PyResult<Py<PyAny>> {
    use core::BarrierKind::*;
    Ok(match kind {
        ClampedLog => Py::new(py, ClampedLogBarrier)?.into_any(),
        NormalizedClampedLog => Py::new(py, NormalizedClampedLogBarrier)?.into_any(),
        ClampedLogSq => Py::new(py, ClampedLogSqBarrier)?.into_any(),
        Cubic => Py::new(py, CubicBarrier)?.into_any(),
        TwoStage => Py::new(py, TwoStageBarrier)?.into_any(),
    })
}

/// The clamped log barrier b(d, dhat) = -(d - dhat)^2 ln(d / dhat) on 0 < d < dhat, 0 beyond.
#[pyfunction]
pub fn barrier(d: f64, dhat: f64) -> PyResult<f64> {
    check_arguments(d, dhat)?;
    Ok(core::barrier(d, dhat))
}

/// b'(d) = (dhat - d)(2 ln(d / dhat) - dhat / d + 1) on 0 < d < dhat, 0 beyond.
#[pyfunction]
pub fn barrier_first_derivative(d: f64, dhat: f64) -> PyResult<f64> {
    check_arguments(d, dhat)?;
    Ok(core::barrier_first_derivative(d, dhat))
}

/// b''(d) = (dhat / d + 2) dhat / d - 2 ln(d / dhat) - 3 on 0 < d < dhat, 0 beyond.
#[pyfunction]
pub fn barrier_second_derivative(d: f64, dhat: f64) -> PyResult<f64> {
    check_arguments(d, dhat)?;
    Ok(core::barrier_second_derivative(d, dhat))
}

/// Registers this file's classes and functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<ClampedLogBarrier>()?;
    m.add_class::<NormalizedClampedLogBarrier>()?;
    m.add_class::<ClampedLogSqBarrier>()?;
    m.add_class::<CubicBarrier>()?;
    m.add_class::<TwoStageBarrier>()?;
    m.add_function(wrap_pyfunction!(barrier, m)?)?;
    m.add_function(wrap_pyfunction!(barrier_first_derivative, m)?)?;
    m.add_function(wrap_pyfunction!(barrier_second_derivative, m)?)?;
    Ok(())
}
