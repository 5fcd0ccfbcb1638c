//! `diffipc.Rollout`: a recorded rollout of a `diffipc.Simulator`, its states as numpy arrays
//! and its backward pass (the adjoint gradients of a loss over the trajectory).

use diffipc::sim::{Gradients, Rollout as CoreRollout, StepDiagnostics, StepRecordData};
use numpy::{PyArray1, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::{PyKeyError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};

use crate::arrays::positions_to_numpy;
use crate::batch::on_pool;
use crate::convert::{Count, IntoPy};
use crate::simulator::{IPCImplicitEulerSolver, Simulator};
use crate::tet_mesh::TetrahedralMesh;

/// Reads a (frames, N, 3) array of finite numbers (any real dtype and memory order) as one flat
/// row-major vector per frame.
pub(crate) fn read_frames(name: &str, obj: &Bound<'_, PyAny>, frames: usize, n: usize) -> PyResult<Vec<Vec<f64>>> {
    let array: numpy::PyArrayLikeDyn<'_, f64, numpy::AllowTypeChange> = obj.extract().map_err(|_| {
        PyValueError::new_err(format!("{name}: expected an array of shape ({frames}, {n}, 3) of numbers"))
    })?;
    let shape = array.shape().to_vec();
    if shape != [frames, n, 3] {
        return Err(PyValueError::new_err(format!("{name}: expected shape ({frames}, {n}, 3), got {shape:?}")));
    }
    let view = array.as_array();
    let values: Vec<f64> = match view.as_slice() {
        Some(slice) => slice.to_vec(),
        None => view.iter().copied().collect(),
    };
    diffipc::error::check_finite(name, &values).py()?;
    if n == 0 {
        return Ok(vec![Vec::new(); frames]);
    }
    Ok(values.chunks_exact(3 * n).map(<[f64]>::to_vec).collect())
}

/// Stacks flat frames into a (frames, N, 3) numpy array.
fn stack<'py>(py: Python<'py>, frames: &[Vec<f64>], n: usize) -> PyResult<Bound<'py, PyAny>> {
    let flat: Vec<f64> = frames.iter().flatten().copied().collect();
    Ok(PyArray1::from_vec(py, flat).reshape([frames.len(), n, 3])?.into_any())
}

/// A rollout of `Simulator.rollout`: `positions` and `velocities` (num_steps + 1, N, 3), entry 0
/// the state before the first step, `diagnostics` (one dict per step), `external_forces`
/// (num_steps, N, 3), and `backward`, the gradient of a loss over the trajectory. Indexing by
/// "positions", "velocities" or "diagnostics" reads those too.
///
/// `backward(dloss_dpositions=None, dloss_dvelocities=None)` takes the loss's partial
/// derivatives $\partial L/\partial x_t$ and $\partial L/\partial v_t$ (arrays shaped like
/// `positions`; None: the loss does not depend on them) and returns a dict:
/// `initial_positions`, `initial_velocities` (N, 3), `external_forces` (num_steps, N, 3),
/// `youngs_modulus` and `poissons_ratio` (floats for a global material, one per tetrahedron
/// otherwise), `density` and `friction_mu` (floats). It solves, step by step from the last,
/// the adjoint of each step's optimality condition (the implicit function theorem) with the
/// exact Hessian at the step's solution. Held fixed: each step's barrier stiffness and the
/// contact set of every state; the lagged friction's normal forces and tangent bases are
/// differentiated through their lagging point (the step's start). Gradients are those of the
/// rollout where no contact appears or disappears under the perturbation.
#[pyclass(module = "diffipc")]
pub struct Rollout {
    pub(crate) inner: CoreRollout,
    pub(crate) diagnostics: Py<PyList>,
    pub(crate) global_material: bool,
    /// The simulation's (mesh, material, solver, density, fixed vertices), for pickling.
    pub(crate) parts: Py<PyTuple>,
}

/// A step's diagnostics from its dict ([`diagnostics_dict`]).
fn diagnostics_from_dict(d: &Bound<'_, PyAny>) -> PyResult<StepDiagnostics> {
    let item = |key: &str| d.get_item(key);
    Ok(StepDiagnostics {
        newton_iterations: item("newton_iterations")?.extract()?,
        line_search_steps: item("line_search_steps")?.extract()?,
        min_distance: item("min_distance")?.extract()?,
        energy: item("energy")?.extract()?,
        barrier_stiffness: item("barrier_stiffness")?.extract()?,
        num_collisions: item("num_collisions")?.extract()?,
        symbolic_factorizations: item("symbolic_factorizations")?.extract()?,
        time: item("time")?.extract()?,
        seconds: item("seconds")?.extract()?,
    })
}

impl Rollout {
    fn n(&self) -> usize {
        self.inner.positions[0].len() / 3
    }

    /// A loss's partial derivatives over the states (None: zero), read as (num_steps + 1, N, 3)
    /// frames, errors naming `name`.
    pub(crate) fn read_adjoint(&self, name: &str, obj: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<Vec<f64>>> {
        match obj {
            Some(obj) if !obj.is_none() => read_frames(name, obj, self.inner.positions.len(), self.n()),
            _ => Ok(Vec::new()),
        }
    }

    /// The dict `backward` returns.
    pub(crate) fn gradients_dict<'py>(&self, py: Python<'py>, g: Gradients) -> PyResult<Bound<'py, PyDict>> {
        let n = self.n();
        let out = PyDict::new(py);
        out.set_item("initial_positions", positions_to_numpy(py, &g.initial_positions, 3)?)?;
        out.set_item("initial_velocities", positions_to_numpy(py, &g.initial_velocities, 3)?)?;
        let forces = if g.external_forces.is_empty() {
            numpy::PyArray3::<f64>::zeros(py, [0, n, 3], false).into_any()
        } else {
            stack(py, &g.external_forces, n)?
        };
        out.set_item("external_forces", forces)?;
        if self.global_material {
            out.set_item("youngs_modulus", g.youngs_modulus[0])?;
            out.set_item("poissons_ratio", g.poisson_ratio[0])?;
        } else {
            out.set_item("youngs_modulus", PyArray1::from_vec(py, g.youngs_modulus))?;
            out.set_item("poissons_ratio", PyArray1::from_vec(py, g.poisson_ratio))?;
        }
        out.set_item("density", g.density)?;
        out.set_item("friction_mu", g.friction_mu)?;
        Ok(out)
    }
}

#[pymethods]
impl Rollout {
    /// The positions (num_steps + 1, N, 3) (m).
    #[getter]
    fn positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        stack(py, &self.inner.positions, self.n())
    }

    /// The velocities (num_steps + 1, N, 3) (m/s).
    #[getter]
    fn velocities<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        stack(py, &self.inner.velocities, self.n())
    }

    /// The external forces of every step (num_steps, N, 3) (N).
    #[getter]
    fn external_forces<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        if self.inner.external_forces.is_empty() {
            return Ok(numpy::PyArray3::<f64>::zeros(py, [0, self.n(), 3], false).into_any());
        }
        stack(py, &self.inner.external_forces, self.n())
    }

    /// One diagnostics dict per step (as `Simulator.step` returns).
    #[getter]
    fn diagnostics(&self, py: Python<'_>) -> Py<PyList> {
        self.diagnostics.clone_ref(py)
    }

    /// The number of steps.
    #[getter]
    fn num_steps(&self) -> usize {
        self.inner.num_steps()
    }

    fn __getitem__<'py>(&self, py: Python<'py>, key: &str) -> PyResult<Bound<'py, PyAny>> {
        match key {
            "positions" => self.positions(py),
            "velocities" => self.velocities(py),
            "external_forces" => self.external_forces(py),
            "diagnostics" => Ok(self.diagnostics.bind(py).clone().into_any()),
            other => Err(PyKeyError::new_err(format!(
                "{other:?}: a Rollout has positions, velocities, external_forces and diagnostics"
            ))),
        }
    }

    /// The gradient of a loss over the rollout (see the class documentation), the GIL
    /// released while it runs. ValueError on arrays of another shape or with non-finite
    /// entries; RuntimeError if a step's exact Hessian is singular.
    #[pyo3(signature = (dloss_dpositions = None, dloss_dvelocities = None))]
    fn backward<'py>(
        &self,
        py: Python<'py>,
        dloss_dpositions: Option<&Bound<'py, PyAny>>,
        dloss_dvelocities: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let dx = self.read_adjoint("dloss_dpositions", dloss_dpositions)?;
        let dv = self.read_adjoint("dloss_dvelocities", dloss_dvelocities)?;
        let inner = &self.inner;
        let g = py.detach(|| on_pool(|| inner.backward(&dx, &dv))).py()?;
        self.gradients_dict(py, g)
    }

    /// A rollout from pickled parts: the simulation's constructor arguments and fixed
    /// vertices, the states, external forces, diagnostics and per-step records
    /// (barrier stiffness, friction stiffness, lagging point or None), each checked.
    #[staticmethod]
    #[allow(clippy::too_many_arguments)]
    fn _from_parts(
        py: Python<'_>,
        mesh: &Bound<'_, TetrahedralMesh>,
        material: &Bound<'_, PyAny>,
        solver: &Bound<'_, IPCImplicitEulerSolver>,
        density: f64,
        fixed_vertices: Vec<Count>,
        positions: &Bound<'_, PyAny>,
        velocities: &Bound<'_, PyAny>,
        external_forces: &Bound<'_, PyAny>,
        diagnostics: &Bound<'_, PyList>,
        records: Vec<(f64, f64, Option<Bound<'_, PyAny>>)>,
    ) -> PyResult<Self> {
        let mut sim = Simulator::new(py, mesh, material, solver, density)?;
        let fixed: Vec<usize> = fixed_vertices.iter().map(|c| c.0).collect();
        sim.fix_vertices(fixed_vertices)?;
        let (steps, n) = (records.len(), sim.inner.mesh().num_vertices());
        let x = read_frames("positions", positions, steps + 1, n)?;
        let v = read_frames("velocities", velocities, steps + 1, n)?;
        let f = read_frames("external_forces", external_forces, steps, n)?;
        let d = diagnostics.iter().map(|d| diagnostics_from_dict(&d)).collect::<PyResult<Vec<_>>>()?;
        let records = records
            .into_iter()
            .map(|(barrier_stiffness, friction_stiffness, lag)| {
                let lag = match lag {
                    Some(l) if !l.is_none() => Some(read_frames("lag", &l, 1, n)?.remove(0)),
                    _ => None,
                };
                Ok(StepRecordData { barrier_stiffness, friction_stiffness, lag })
            })
            .collect::<PyResult<Vec<_>>>()?;
        let inner = CoreRollout::from_parts(&sim.inner, x, v, d, f, records).py()?;
        let parts = (mesh.clone(), material.clone(), solver.clone(), density, fixed).into_pyobject(py)?;
        Ok(Self {
            inner,
            diagnostics: diagnostics.clone().unbind(),
            global_material: sim.inner.elasticity().parameters().is_global(),
            parts: parts.unbind(),
        })
    }

    /// Pickles as `Rollout._from_parts(...)`: the simulation's constructor arguments, its fixed
    /// vertices, and everything the rollout recorded.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        let this = slf.borrow();
        let parts = this.parts.bind(py);
        let n = this.n();
        let records: Vec<(f64, f64, Option<Bound<'py, PyAny>>)> = this
            .inner
            .step_records()
            .into_iter()
            .map(|r| {
                let lag = r.lag.map(|l| stack(py, &[l], n)).transpose()?;
                Ok((r.barrier_stiffness, r.friction_stiffness, lag))
            })
            .collect::<PyResult<_>>()?;
        let mut args: Vec<Bound<'py, PyAny>> = parts.iter().collect();
        args.extend([
            this.positions(py)?,
            this.velocities(py)?,
            this.external_forces(py)?,
            this.diagnostics.bind(py).clone().into_any(),
            records.into_pyobject(py)?.into_any(),
        ]);
        Ok((slf.get_type().getattr("_from_parts")?, PyTuple::new(py, args)?))
    }

    /// Equal rollouts: of equal simulations (constructor arguments and fixed vertices), with
    /// equal states, forces, diagnostics and records, bit for bit.
    fn __eq__(&self, py: Python<'_>, other: &Bound<'_, PyAny>) -> PyResult<bool> {
        let Ok(other) = other.cast::<Rollout>() else { return Ok(false) };
        let o = other.try_borrow()?;
        let (a, b) = (&self.inner, &o.inner);
        let same = a.positions == b.positions
            && a.velocities == b.velocities
            && a.external_forces == b.external_forces
            && a.diagnostics == b.diagnostics
            && a.step_records() == b.step_records();
        Ok(same && self.parts.bind(py).eq(o.parts.bind(py))?)
    }

    fn __repr__(&self) -> String {
        format!("Rollout(num_steps={}, num_vertices={})", self.inner.num_steps(), self.n())
    }
}

/// Registers this file's classes.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Rollout>()
}
