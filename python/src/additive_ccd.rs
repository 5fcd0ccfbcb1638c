//! `AdditiveCCD`: the additive (conservative advancement) narrow phase of Li et al. 2021, with
//! the constructor and methods of IPC Toolkit 1.6's `ipctk.AdditiveCCD`.

use diffipc::ccd::AdditiveCcd as Core;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::arrays::Points;
use crate::ccd::answer;
use crate::convert::IntoPy;

/// `max_iterations` as IPC Toolkit takes it: a positive count, or -1 for no limit. Read from
/// any Python integer: one beyond 64 bits is a ValueError too (pyo3's `i64` would raise
/// OverflowError), a float a TypeError.
#[derive(Clone, Copy)]
struct Iterations(usize);

impl<'a, 'py> FromPyObject<'a, 'py> for Iterations {
    type Error = PyErr;

    fn extract(obj: pyo3::Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        let index = obj.call_method0("__index__").map_err(|_| {
            pyo3::exceptions::PyTypeError::new_err(format!(
                "max_iterations: expected an integer, got {}",
                crate::convert::describe(&obj)
            ))
        })?;
        match index.extract::<i64>() {
            Ok(-1) => Ok(Iterations(usize::MAX)),
            Ok(n) if n >= 1 => Ok(Iterations(usize::try_from(n).unwrap_or(usize::MAX))),
            _ => Err(PyValueError::new_err(format!(
                "max_iterations: must be at least 1 (or -1 for no limit), got {}",
                index.str().map(|s| s.to_string()).unwrap_or_default()
            ))),
        }
    }
}

/// Additive CCD (Li et al. 2021): conservative advancement with a lower bound on the distance.
/// Each step advances by `conservative_rescaling` times the time the distance bound certifies;
/// the search stops once the gap falls below (1 - conservative_rescaling) times its initial
/// value, or after `max_iterations` steps (reporting the time reached: conservative). Every
/// method returns (is_colliding, toi): toi never later than the true time of impact, so a
/// head-on approach reports conservative_rescaling times it; (False, tmax) when no impact.
#[pyclass(name = "AdditiveCCD", module = "diffipc", from_py_object)]
#[derive(Clone)]
pub struct AdditiveCcd {
    pub(crate) inner: Core,
}

#[pymethods]
impl AdditiveCcd {
    /// The default `conservative_rescaling`, 0.9.
    #[classattr]
    const DEFAULT_CONSERVATIVE_RESCALING: f64 = 0.9;

    #[new]
    #[pyo3(signature = (max_iterations = Iterations(10_000_000), conservative_rescaling = 0.9))]
    #[pyo3(text_signature = "(max_iterations=10000000, conservative_rescaling=0.9)")]
    fn new(max_iterations: Iterations, conservative_rescaling: f64) -> PyResult<Self> {
        let inner = Core { max_iterations: max_iterations.0, conservative_rescaling };
        inner.validate().py()?;
        Ok(Self { inner })
    }

    /// Fraction of the certified step taken, in (0, 1) (ipctk also takes 1: no margin for rounding).
    #[getter]
    fn conservative_rescaling(&self) -> f64 {
        self.inner.conservative_rescaling
    }

    #[setter]
    fn set_conservative_rescaling(&mut self, value: f64) -> PyResult<()> {
        let inner = Core { conservative_rescaling: value, ..self.inner };
        inner.validate().py()?;
        self.inner = inner;
        Ok(())
    }

    /// Steps after which the search stops with a conservative impact (-1: no limit).
    #[getter]
    fn max_iterations(&self) -> i64 {
        i64::try_from(self.inner.max_iterations).unwrap_or(-1)
    }

    #[setter]
    fn set_max_iterations(&mut self, value: Iterations) -> PyResult<()> {
        self.inner.max_iterations = value.0;
        Ok(())
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<AdditiveCcd>().is_ok_and(|o| {
            let o = o.borrow();
            o.inner.max_iterations == self.inner.max_iterations
                && o.inner.conservative_rescaling == self.inner.conservative_rescaling
        })
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (i64, f64))> {
        let this = slf.borrow();
        Ok((slf.get_type().into_any(), (this.max_iterations(), this.inner.conservative_rescaling)))
    }

    fn __repr__(&self) -> String {
        format!(
            "AdditiveCCD(max_iterations={}, conservative_rescaling={})",
            self.max_iterations(),
            self.inner.conservative_rescaling
        )
    }

    /// Two points, 2D or 3D: (is_colliding, toi).
    #[pyo3(signature = (p0_t0, p1_t0, p0_t1, p1_t1, min_distance = 0.0, tmax = 1.0))]
    #[allow(clippy::too_many_arguments)]
    fn point_point_ccd(
        &self,
        py: Python<'_>,
        p0_t0: &Bound<'_, PyAny>,
        p1_t0: &Bound<'_, PyAny>,
        p0_t1: &Bound<'_, PyAny>,
        p1_t1: &Bound<'_, PyAny>,
        min_distance: f64,
        tmax: f64,
    ) -> PyResult<(bool, f64)> {
        let ccd = self.inner;
        let toi = match Points::read(["p0_t0", "p1_t0", "p0_t1", "p1_t1"], [p0_t0, p1_t0, p0_t1, p1_t1])? {
            Points::D2([a, b, c, d]) => py.detach(|| ccd.point_point_ccd(&a, &b, &c, &d, min_distance, tmax)),
            Points::D3([a, b, c, d]) => py.detach(|| ccd.point_point_ccd(&a, &b, &c, &d, min_distance, tmax)),
        };
        toi.py().map(|toi| answer(toi, tmax))
    }

    /// A point and an edge, 2D or 3D: (is_colliding, toi).
    #[pyo3(signature = (p_t0, e0_t0, e1_t0, p_t1, e0_t1, e1_t1, min_distance = 0.0, tmax = 1.0))]
    #[allow(clippy::too_many_arguments)]
    fn point_edge_ccd(
        &self,
        py: Python<'_>,
        p_t0: &Bound<'_, PyAny>,
        e0_t0: &Bound<'_, PyAny>,
        e1_t0: &Bound<'_, PyAny>,
        p_t1: &Bound<'_, PyAny>,
        e0_t1: &Bound<'_, PyAny>,
        e1_t1: &Bound<'_, PyAny>,
        min_distance: f64,
        tmax: f64,
    ) -> PyResult<(bool, f64)> {
        let ccd = self.inner;
        let names = ["p_t0", "e0_t0", "e1_t0", "p_t1", "e0_t1", "e1_t1"];
        let toi = match Points::read(names, [p_t0, e0_t0, e1_t0, p_t1, e0_t1, e1_t1])? {
            Points::D2([a, b, c, d, e, f]) => {
                py.detach(|| ccd.point_edge_ccd(&a, &b, &c, &d, &e, &f, min_distance, tmax))
            }
            Points::D3([a, b, c, d, e, f]) => {
                py.detach(|| ccd.point_edge_ccd(&a, &b, &c, &d, &e, &f, min_distance, tmax))
            }
        };
        toi.py().map(|toi| answer(toi, tmax))
    }

    /// Two edges, 3D: (is_colliding, toi).
    #[pyo3(signature = (ea0_t0, ea1_t0, eb0_t0, eb1_t0, ea0_t1, ea1_t1, eb0_t1, eb1_t1, min_distance = 0.0, tmax = 1.0))]
    #[allow(clippy::too_many_arguments)]
    fn edge_edge_ccd(
        &self,
        py: Python<'_>,
        ea0_t0: &Bound<'_, PyAny>,
        ea1_t0: &Bound<'_, PyAny>,
        eb0_t0: &Bound<'_, PyAny>,
        eb1_t0: &Bound<'_, PyAny>,
        ea0_t1: &Bound<'_, PyAny>,
        ea1_t1: &Bound<'_, PyAny>,
        eb0_t1: &Bound<'_, PyAny>,
        eb1_t1: &Bound<'_, PyAny>,
        min_distance: f64,
        tmax: f64,
    ) -> PyResult<(bool, f64)> {
        let ccd = self.inner;
        let [a, b, c, d, e, f, g, h] = Points::read_3d(
            ["ea0_t0", "ea1_t0", "eb0_t0", "eb1_t0", "ea0_t1", "ea1_t1", "eb0_t1", "eb1_t1"],
            [ea0_t0, ea1_t0, eb0_t0, eb1_t0, ea0_t1, ea1_t1, eb0_t1, eb1_t1],
            "edge_edge_ccd",
        )?;
        let toi = py.detach(|| ccd.edge_edge_ccd(&a, &b, &c, &d, &e, &f, &g, &h, min_distance, tmax));
        toi.py().map(|toi| answer(toi, tmax))
    }

    /// A point and a triangle, 3D: (is_colliding, toi).
    #[pyo3(signature = (p_t0, t0_t0, t1_t0, t2_t0, p_t1, t0_t1, t1_t1, t2_t1, min_distance = 0.0, tmax = 1.0))]
    #[allow(clippy::too_many_arguments)]
    fn point_triangle_ccd(
        &self,
        py: Python<'_>,
        p_t0: &Bound<'_, PyAny>,
        t0_t0: &Bound<'_, PyAny>,
        t1_t0: &Bound<'_, PyAny>,
        t2_t0: &Bound<'_, PyAny>,
        p_t1: &Bound<'_, PyAny>,
        t0_t1: &Bound<'_, PyAny>,
        t1_t1: &Bound<'_, PyAny>,
        t2_t1: &Bound<'_, PyAny>,
        min_distance: f64,
        tmax: f64,
    ) -> PyResult<(bool, f64)> {
        let ccd = self.inner;
        let [a, b, c, d, e, f, g, h] = Points::read_3d(
            ["p_t0", "t0_t0", "t1_t0", "t2_t0", "p_t1", "t0_t1", "t1_t1", "t2_t1"],
            [p_t0, t0_t0, t1_t0, t2_t0, p_t1, t0_t1, t1_t1, t2_t1],
            "point_triangle_ccd",
        )?;
        let toi = py.detach(|| ccd.point_triangle_ccd(&a, &b, &c, &d, &e, &f, &g, &h, min_distance, tmax));
        toi.py().map(|toi| answer(toi, tmax))
    }
}

/// Registers `AdditiveCCD`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<AdditiveCcd>()
}
