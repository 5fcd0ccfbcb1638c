//! The implicit-Euler IPC simulator: `diffipc.IPCImplicitEulerSolver` (the settings) and
//! `diffipc.Simulator` (a mesh, a material and a solver stepping in time). Every step runs
//! with the GIL released; progress bars and frame files are the Python helpers of
//! `diffipc._frames`.

use diffipc::mesh::Plane;
use diffipc::scalar::Derivatives as CoreDerivatives;
use diffipc::sim::{BarrierStiffness, Simulator as CoreSimulator, SolverOptions, StepDiagnostics};
use numpy::{PyArray1, PyArray2};
use pyo3::IntoPyObjectExt;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};

use crate::arrays::positions_to_numpy;
use crate::batch::on_pool;
use crate::candidates::BroadPhaseMethod;
use crate::convert::{Count, IntoPy};
use crate::material::Material;
use crate::potentials::Derivatives;
use crate::rollout::{Rollout, read_frames};
use crate::tet_mesh::TetrahedralMesh;

/// A count argument (>= 1), as a ValueError naming it otherwise.
fn count(name: &str, Count(value): Count) -> PyResult<usize> {
    (value >= 1)
        .then_some(value)
        .ok_or_else(|| PyValueError::new_err(format!("{name}: must be at least 1, got {value}")))
}

/// `gravity`: a number g (acceleration along y, the up axis) or three components (m/s²).
fn read_gravity(obj: Option<&Bound<'_, PyAny>>) -> PyResult<[f64; 3]> {
    let Some(obj) = obj else { return Ok([0.0, -9.8, 0.0]) };
    let gravity = if let Ok(g) = obj.extract::<f64>() {
        [0.0, g, 0.0]
    } else {
        let values: Vec<f64> =
            obj.extract().map_err(|_| PyValueError::new_err("gravity: expected a number (along y) or 3 components"))?;
        <[f64; 3]>::try_from(values.as_slice()).map_err(|_| {
            PyValueError::new_err(format!("gravity: expected a number or 3 components, got {} values", values.len()))
        })?
    };
    diffipc::error::check_finite("gravity", &gravity).py()?;
    Ok(gravity)
}

/// `derivatives`: "handwritten", "autodiff" or a `Derivatives` member.
fn read_derivatives(obj: Option<&Bound<'_, PyAny>>) -> PyResult<CoreDerivatives> {
    let Some(obj) = obj else { return Ok(CoreDerivatives::Handwritten) };
    if let Ok(member) = obj.extract::<Derivatives>() {
        return Ok(member.into());
    }
    let text: String = obj.extract().map_err(|_| {
        PyValueError::new_err("derivatives: expected \"handwritten\", \"autodiff\" or a diffipc.Derivatives member")
    })?;
    match text.to_ascii_lowercase().as_str() {
        "handwritten" => Ok(CoreDerivatives::Handwritten),
        "autodiff" => Ok(CoreDerivatives::Autodiff),
        _ => Err(PyValueError::new_err(format!("derivatives: expected \"handwritten\" or \"autodiff\", got {text:?}"))),
    }
}

/// `planes`: (origin, normal) pairs of three coordinates each.
fn read_planes(planes: Option<Vec<(Vec<f64>, Vec<f64>)>>) -> PyResult<Vec<Plane>> {
    let mut out = Vec::new();
    for (k, (origin, normal)) in planes.unwrap_or_default().iter().enumerate() {
        if origin.len() != 3 || normal.len() != 3 {
            return Err(PyValueError::new_err(format!(
                "planes[{k}]: expected an origin and a normal of 3 coordinates each, got {} and {}",
                origin.len(),
                normal.len()
            )));
        }
        out.push(Plane::new(origin, normal).map_err(|e| PyValueError::new_err(format!("planes[{k}]: {e}")))?);
    }
    Ok(out)
}

/// The settings of the implicit-Euler IPC solver (issue 8; the formulation is that of the
/// Rust `diffipc::sim::Simulator`): each step minimises
/// $\frac12 (x - \hat x)^T M (x - \hat x) + h^2 \Psi(x) + \kappa B(x) + h D$ by Newton's method
/// with PSD-projected Hessians and a CCD-filtered line search, so no iterate penetrates.
///
/// `dt` the time step h (s, > 0); `gravity` a number (along y, the up axis) or 3 components
/// (m/s²); `dhat` the barrier's activation distance (m, > 0); `barrier_stiffness` None for
/// IPC's adaptive $\kappa$ or a fixed positive value; `friction_mu` (>= 0, 0 turns friction
/// off) and `epsv` (m/s, > 0) the lagged friction's coefficient and static threshold;
/// `ground_height` a ground plane y = height (None: no ground); `newton_tolerance` (> 0) stops
/// Newton when $\|\Delta x\|_\infty / h$ is below it times the bounding-box diagonal;
/// `max_newton_iterations` and `max_line_search_steps` (>= 1) the limits beyond which a step
/// fails (RuntimeError, state kept); `dmin` (>= 0) the thickness; `lagged_iterations` (>= 1)
/// how often the friction is re-lagged per step; `derivatives` "handwritten" or "autodiff";
/// `planes` more half-space obstacles as (origin, normal) pairs, the normal pointing to the
/// free side; `broad_phase_method` of collisions and CCD; `polish_steps` (>= 0) Newton steps
/// with the exact Hessian after each solve converged (projected Newton converges only
/// linearly; these make the solution accurate to rounding, for finite-difference checks of
/// rollout gradients). A value out of range raises ValueError naming it.
#[pyclass(module = "diffipc", frozen)]
pub struct IPCImplicitEulerSolver {
    pub(crate) options: SolverOptions,
    pub(crate) ground_height: Option<f64>,
    pub(crate) planes: Vec<Plane>,
    broad_phase_method: BroadPhaseMethod,
}

#[pymethods]
impl IPCImplicitEulerSolver {
    #[new]
    #[pyo3(signature = (
        dt = 0.01, gravity = None, dhat = 1e-3, barrier_stiffness = None, friction_mu = 0.0, epsv = 1e-3,
        ground_height = None, newton_tolerance = 1e-5, max_newton_iterations = Count(100), dmin = 0.0,
        lagged_iterations = Count(1), derivatives = None, planes = None,
        broad_phase_method = BroadPhaseMethod::HASH_GRID, max_line_search_steps = Count(40), polish_steps = Count(0)
    ), text_signature = "(dt=0.01, gravity=-9.8, dhat=0.001, barrier_stiffness=None, friction_mu=0.0, \
        epsv=0.001, ground_height=None, newton_tolerance=1e-05, max_newton_iterations=100, dmin=0.0, \
        lagged_iterations=1, derivatives='handwritten', planes=None, broad_phase_method=..., \
        max_line_search_steps=40, polish_steps=0)")]
    #[allow(clippy::too_many_arguments)]
    fn new(
        dt: f64,
        gravity: Option<&Bound<'_, PyAny>>,
        dhat: f64,
        barrier_stiffness: Option<f64>,
        friction_mu: f64,
        epsv: f64,
        ground_height: Option<f64>,
        newton_tolerance: f64,
        max_newton_iterations: Count,
        dmin: f64,
        lagged_iterations: Count,
        derivatives: Option<&Bound<'_, PyAny>>,
        planes: Option<Vec<(Vec<f64>, Vec<f64>)>>,
        broad_phase_method: BroadPhaseMethod,
        max_line_search_steps: Count,
        polish_steps: Count,
    ) -> PyResult<Self> {
        let options = SolverOptions {
            dt,
            gravity: read_gravity(gravity)?,
            dhat,
            dmin,
            barrier_stiffness: match barrier_stiffness {
                None => BarrierStiffness::default(),
                Some(kappa) => BarrierStiffness::Fixed(kappa),
            },
            friction_mu,
            epsv,
            lagged_iterations: count("lagged_iterations", lagged_iterations)?,
            newton_tolerance,
            max_newton_iterations: count("max_newton_iterations", max_newton_iterations)?,
            max_line_search_steps: count("max_line_search_steps", max_line_search_steps)?,
            polish_steps: polish_steps.0,
            derivatives: read_derivatives(derivatives)?,
            broad_phase: broad_phase_method.into(),
        };
        options.check().py()?;
        if let Some(height) = ground_height {
            diffipc::error::check_finite("ground_height", &[height]).py()?;
        }
        Ok(Self { options, ground_height, planes: read_planes(planes)?, broad_phase_method })
    }

    /// The time step h (s).
    #[getter]
    fn dt(&self) -> f64 {
        self.options.dt
    }

    /// The gravitational acceleration: a float (its y component) when it is along y, else
    /// its 3 components (m/s²).
    #[getter]
    fn gravity<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let g = self.options.gravity;
        if g[0] == 0.0 && g[2] == 0.0 {
            Ok(g[1].into_pyobject(py)?.into_any())
        } else {
            Ok(PyTuple::new(py, g)?.into_any())
        }
    }

    /// The gravitational acceleration's 3 components (m/s²).
    #[getter]
    fn gravity_vector(&self) -> (f64, f64, f64) {
        let g = self.options.gravity;
        (g[0], g[1], g[2])
    }

    /// The barrier's activation distance (m).
    #[getter]
    fn dhat(&self) -> f64 {
        self.options.dhat
    }

    /// The fixed barrier stiffness, or None for the adaptive one.
    #[getter]
    fn barrier_stiffness(&self) -> Option<f64> {
        match self.options.barrier_stiffness {
            BarrierStiffness::Fixed(kappa) => Some(kappa),
            BarrierStiffness::Adaptive { .. } => None,
        }
    }

    /// The friction coefficient (static = kinetic).
    #[getter]
    fn friction_mu(&self) -> f64 {
        self.options.friction_mu
    }

    /// The friction's static velocity threshold (m/s).
    #[getter]
    fn epsv(&self) -> f64 {
        self.options.epsv
    }

    /// The height of the ground plane y = height, or None.
    #[getter]
    fn ground_height(&self) -> Option<f64> {
        self.ground_height
    }

    /// Newton's tolerance (a relative speed).
    #[getter]
    fn newton_tolerance(&self) -> f64 {
        self.options.newton_tolerance
    }

    /// Newton iterations per solve before a step fails.
    #[getter]
    fn max_newton_iterations(&self) -> usize {
        self.options.max_newton_iterations
    }

    /// Line-search halvings before a step fails.
    #[getter]
    fn max_line_search_steps(&self) -> usize {
        self.options.max_line_search_steps
    }

    /// Exact-Hessian Newton steps after each solve converged (0: none); they make solutions
    /// accurate to rounding, for finite differences of rollouts.
    #[getter]
    fn polish_steps(&self) -> usize {
        self.options.polish_steps
    }

    /// The thickness (m).
    #[getter]
    fn dmin(&self) -> f64 {
        self.options.dmin
    }

    /// Friction lagging iterations per step.
    #[getter]
    fn lagged_iterations(&self) -> usize {
        self.options.lagged_iterations
    }

    /// "handwritten" or "autodiff".
    #[getter]
    fn derivatives(&self) -> &'static str {
        match self.options.derivatives {
            CoreDerivatives::Handwritten => "handwritten",
            CoreDerivatives::Autodiff => "autodiff",
        }
    }

    /// The half-space obstacles besides the ground, as (origin, unit normal) pairs.
    #[getter]
    fn planes(&self) -> Vec<(Vec<f64>, Vec<f64>)> {
        self.planes.iter().map(|p| (p.origin().to_vec(), p.normal().to_vec())).collect()
    }

    /// The broad phase of collisions and CCD.
    #[getter]
    fn broad_phase_method(&self) -> BroadPhaseMethod {
        self.broad_phase_method
    }

    /// Pickles as the constructor call with every setting, positionally.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        let this = slf.get();
        let args = PyTuple::new(
            py,
            [
                this.dt().into_bound_py_any(py)?,
                this.gravity_vector().into_bound_py_any(py)?,
                this.dhat().into_bound_py_any(py)?,
                this.barrier_stiffness().into_bound_py_any(py)?,
                this.friction_mu().into_bound_py_any(py)?,
                this.epsv().into_bound_py_any(py)?,
                this.ground_height.into_bound_py_any(py)?,
                this.newton_tolerance().into_bound_py_any(py)?,
                this.max_newton_iterations().into_bound_py_any(py)?,
                this.dmin().into_bound_py_any(py)?,
                this.lagged_iterations().into_bound_py_any(py)?,
                this.derivatives().into_bound_py_any(py)?,
                this.planes().into_bound_py_any(py)?,
                this.broad_phase_method.into_bound_py_any(py)?,
                this.max_line_search_steps().into_bound_py_any(py)?,
                this.polish_steps().into_bound_py_any(py)?,
            ],
        )?;
        Ok((slf.get_type().into_any(), args))
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<IPCImplicitEulerSolver>().is_ok_and(|o| {
            let o = o.get();
            o.options == self.options && o.ground_height == self.ground_height && o.planes == self.planes
        })
    }

    fn __repr__(&self) -> String {
        let o = &self.options;
        let kappa = self.barrier_stiffness().map_or("None".to_owned(), |k| format!("{k:?}"));
        let ground = self.ground_height.map_or("None".to_owned(), |h| format!("{h:?}"));
        format!(
            "IPCImplicitEulerSolver(dt={:?}, gravity={:?}, dhat={:?}, barrier_stiffness={kappa}, friction_mu={:?}, \
             epsv={:?}, ground_height={ground}, newton_tolerance={:?}, max_newton_iterations={}, dmin={:?}, \
             lagged_iterations={}, derivatives={:?}, planes={:?}, broad_phase_method={:?}, polish_steps={})",
            o.dt,
            o.gravity,
            o.dhat,
            o.friction_mu,
            o.epsv,
            o.newton_tolerance,
            o.max_newton_iterations,
            o.dmin,
            o.lagged_iterations,
            self.derivatives(),
            self.planes(),
            self.broad_phase_method,
            o.polish_steps,
        )
    }
}

/// A step's diagnostics as a dict.
pub(crate) fn diagnostics_dict<'py>(py: Python<'py>, d: &StepDiagnostics) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    dict.set_item("newton_iterations", d.newton_iterations)?;
    dict.set_item("line_search_steps", d.line_search_steps)?;
    dict.set_item("min_distance", d.min_distance)?;
    dict.set_item("energy", d.energy)?;
    dict.set_item("barrier_stiffness", d.barrier_stiffness)?;
    dict.set_item("num_collisions", d.num_collisions)?;
    dict.set_item("symbolic_factorizations", d.symbolic_factorizations)?;
    dict.set_item("time", d.time)?;
    dict.set_item("seconds", d.seconds)?;
    Ok(dict)
}

/// An implicit-Euler IPC simulation of a tetrahedral mesh: `mesh` a
/// `diffipc.mesh.TetrahedralMesh`, `material` a `diffipc.material` class (global or
/// per-element parameters; the solver's `derivatives` choice applies to it), `solver` an
/// `IPCImplicitEulerSolver`, `density` (kg/m³, > 0). It starts at rest in the rest positions;
/// an intersecting start, a vertex not above the ground or a plane, or a bad setting raises
/// ValueError before any step.
///
/// `step()` advances one time step (dict of diagnostics), `rollout(n)` n steps; both release
/// the GIL while stepping. A step that does not converge raises RuntimeError and leaves the
/// state as it was.
#[pyclass(module = "diffipc")]
pub struct Simulator {
    pub(crate) inner: CoreSimulator,
    mesh: Py<TetrahedralMesh>,
    material: Py<Material>,
    solver: Py<IPCImplicitEulerSolver>,
}

impl Simulator {
    fn read(&self, name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
        self.mesh.get().read_positions(name, obj)
    }

    fn set_state_checked(&mut self, py: Python<'_>, x: Vec<f64>, v: Vec<f64>) -> PyResult<()> {
        let inner = &mut self.inner;
        py.detach(|| inner.set_state(&x, &v)).py()
    }

    /// The external forces of `num_steps` steps: `forces` read as (num_steps, N, 3) (errors
    /// name `name`), or the held forces every step when it is None.
    pub(crate) fn read_step_forces(
        &self,
        name: &str,
        forces: Option<&Bound<'_, PyAny>>,
        num_steps: usize,
    ) -> PyResult<Vec<Vec<f64>>> {
        match forces {
            Some(f) if !f.is_none() => read_frames(name, f, num_steps, self.inner.mesh().num_vertices()),
            _ => Ok(vec![self.inner.external_forces().to_vec(); num_steps]),
        }
    }

    /// A `diffipc.Rollout` of this simulation from its core record and diagnostics dicts.
    pub(crate) fn wrap_rollout(
        &self,
        py: Python<'_>,
        rollout: diffipc::sim::Rollout,
        diagnostics: Bound<'_, PyList>,
    ) -> PyResult<Rollout> {
        let parts = (
            self.mesh.clone_ref(py),
            self.material.clone_ref(py),
            self.solver.clone_ref(py),
            self.inner.density(),
            self.inner.fixed_vertices(),
        )
            .into_pyobject(py)?;
        Ok(Rollout {
            inner: rollout,
            diagnostics: diagnostics.unbind(),
            global_material: self.inner.elasticity().parameters().is_global(),
            parts: parts.unbind(),
        })
    }

    /// The state after the steps taken, as numpy arrays.
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        dict.set_item("positions", positions_to_numpy(py, self.inner.positions(), 3)?)?;
        dict.set_item("velocities", positions_to_numpy(py, self.inner.velocities(), 3)?)?;
        dict.set_item(
            "fixed_vertices",
            PyArray1::from_iter(py, self.inner.fixed_vertices().iter().map(|&v| v as i64)),
        )?;
        dict.set_item("external_forces", positions_to_numpy(py, self.inner.external_forces(), 3)?)?;
        dict.set_item("time", self.inner.time())?;
        dict.set_item("num_steps", self.inner.num_steps())?;
        dict.set_item("barrier_stiffness", self.inner.barrier_stiffness())?;
        Ok(dict)
    }
}

#[pymethods]
impl Simulator {
    #[new]
    #[pyo3(signature = (mesh, material, solver, density = 1000.0))]
    pub(crate) fn new(
        py: Python<'_>,
        mesh: &Bound<'_, TetrahedralMesh>,
        material: &Bound<'_, PyAny>,
        solver: &Bound<'_, IPCImplicitEulerSolver>,
        density: f64,
    ) -> PyResult<Self> {
        let material = material.cast::<Material>().map_err(|_| {
            PyTypeError::new_err("material: expected a diffipc.material class (NeoHookean, StableNeoHookean, ...)")
        })?;
        let elasticity = material.get().potential().clone();
        let tet_mesh = mesh.get().inner.clone();
        let parameters = elasticity.parameters();
        if !parameters.is_global() && parameters.len() != tet_mesh.num_elements() {
            return Err(PyValueError::new_err(format!(
                "material: has {} per-element parameters, but the mesh has {} tetrahedra",
                parameters.len(),
                tet_mesh.num_elements()
            )));
        }
        let settings = solver.get();
        let (options, ground, planes) = (settings.options, settings.ground_height, settings.planes.clone());
        let inner = py.detach(|| -> PyResult<CoreSimulator> {
            let mut sim = CoreSimulator::new(tet_mesh, elasticity, density, options).py()?;
            if let Some(height) = ground {
                sim = sim.with_ground(height).map_err(|e| PyValueError::new_err(format!("ground_height: {e}")))?;
            }
            for (k, plane) in planes.into_iter().enumerate() {
                sim = sim.with_plane(plane).map_err(|e| PyValueError::new_err(format!("planes[{k}]: {e}")))?;
            }
            Ok(sim)
        })?;
        Ok(Self {
            inner,
            mesh: mesh.clone().unbind(),
            material: material.clone().unbind(),
            solver: solver.clone().unbind(),
        })
    }

    /// Advances one time step (GIL released) and returns its diagnostics: newton_iterations,
    /// line_search_steps, min_distance (m; inf when nothing is within dhat + dmin), energy
    /// (the incremental potential at the solution), barrier_stiffness, num_collisions,
    /// symbolic_factorizations (since the start), time (s, after the step), seconds (wall
    /// clock). RuntimeError, with the state unchanged, if the step does not converge.
    fn step<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let inner = &mut self.inner;
        let d = py.detach(|| on_pool(|| inner.step())).py()?;
        diagnostics_dict(py, &d)
    }

    /// Takes `num_steps` steps, each with the GIL released, and returns a `diffipc.Rollout`:
    /// `positions` and `velocities` (num_steps + 1, N, 3), entry 0 the state before the first
    /// step, `diagnostics` (a list of `step()` dicts) and `backward(...)`, the adjoint
    /// gradient of a loss over the trajectory. `forces`: None (the held `external_forces`
    /// every step) or (num_steps, N, 3) external forces per step (the controls of a trajectory
    /// optimisation; the held forces stay as they were). `progress`: show a tqdm bar (if tqdm
    /// is installed; None: when num_steps >= 100 and stderr is a terminal). `frames`: a format
    /// string such as "out/frame_{:04d}.ply" or ".obj"; the boundary surface of every state
    /// (0 to num_steps) is written there. A step that fails raises RuntimeError; the
    /// simulation then holds the last good state.
    #[pyo3(signature = (num_steps, forces = None, progress = None, frames = None))]
    fn rollout(
        &mut self,
        py: Python<'_>,
        num_steps: Count,
        forces: Option<&Bound<'_, PyAny>>,
        progress: Option<bool>,
        frames: Option<String>,
    ) -> PyResult<Rollout> {
        let num_steps = num_steps.0;
        let forces = self.read_step_forces("forces", forces, num_steps)?;
        let helpers = py.import("diffipc._frames")?;
        let bar = helpers.call_method1("progress_bar", (num_steps, progress))?;
        let writer = match &frames {
            Some(pattern) => {
                let mesh = self.mesh.bind(py);
                Some(helpers.call_method1("FrameWriter", (pattern, mesh))?)
            }
            None => None,
        };
        let mut rollout = self.inner.empty_rollout();
        let diagnostics = PyList::empty(py);
        let result = (|| -> PyResult<()> {
            if let Some(w) = &writer {
                w.call1((0, positions_to_numpy(py, self.inner.positions(), 3)?))?;
            }
            for (t, f) in forces.iter().enumerate() {
                let (inner, record) = (&mut self.inner, &mut rollout);
                let d = py.detach(|| on_pool(|| inner.extend_rollout(record, f))).py()?;
                diagnostics.append(diagnostics_dict(py, &d)?)?;
                if let Some(w) = &writer {
                    w.call1((t + 1, positions_to_numpy(py, self.inner.positions(), 3)?))?;
                }
                if !bar.is_none() {
                    bar.call_method1("update", (1,))?;
                }
            }
            Ok(())
        })();
        if !bar.is_none() {
            bar.call_method0("close")?;
        }
        result?;
        self.wrap_rollout(py, rollout, diagnostics)
    }

    /// The positions (N, 3); setting them checks them (shape, finite, no inverted element, no
    /// intersection, above the planes) and raises ValueError, changing nothing, if they fail.
    #[getter]
    fn positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        positions_to_numpy(py, self.inner.positions(), 3)
    }

    #[setter]
    fn set_positions(&mut self, py: Python<'_>, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let x = self.read("positions", value)?;
        let v = self.inner.velocities().to_vec();
        self.set_state_checked(py, x, v)
    }

    /// The velocities (N, 3) (m/s); those of fixed vertices are kept at zero.
    #[getter]
    fn velocities<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        positions_to_numpy(py, self.inner.velocities(), 3)
    }

    #[setter]
    fn set_velocities(&mut self, py: Python<'_>, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let v = self.read("velocities", value)?;
        let x = self.inner.positions().to_vec();
        self.set_state_checked(py, x, v)
    }

    /// Sets positions and velocities (N, 3) together; ValueError, changing nothing, on bad
    /// input (as the `positions` setter).
    fn set_state(
        &mut self,
        py: Python<'_>,
        positions: &Bound<'_, PyAny>,
        velocities: &Bound<'_, PyAny>,
    ) -> PyResult<()> {
        let x = self.read("positions", positions)?;
        let v = self.read("velocities", velocities)?;
        self.set_state_checked(py, x, v)
    }

    /// The external force on every vertex (N, 3) (N), held over the next steps.
    #[getter]
    fn external_forces<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        positions_to_numpy(py, self.inner.external_forces(), 3)
    }

    #[setter]
    fn set_external_forces(&mut self, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let forces = self.read("external_forces", value)?;
        self.inner.set_external_forces(&forces).py()
    }

    /// Fixes `indices` (vertex ids) where they are now; their velocity is zero from now on.
    pub(crate) fn fix_vertices(&mut self, indices: Vec<Count>) -> PyResult<()> {
        let ids: Vec<usize> = indices.into_iter().map(|Count(v)| v).collect();
        self.inner.fix_vertices(&ids).py()
    }

    /// The fixed vertices, increasing (int64).
    #[getter]
    fn fixed_vertices<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        PyArray1::from_iter(py, self.inner.fixed_vertices().iter().map(|&v| v as i64))
    }

    /// The simulated time (s).
    #[getter]
    fn time(&self) -> f64 {
        self.inner.time()
    }

    /// The number of steps taken.
    #[getter]
    fn num_steps(&self) -> usize {
        self.inner.num_steps()
    }

    /// The barrier stiffness of the last step (the fixed one if fixed; None before the first
    /// adaptive step).
    #[getter]
    fn barrier_stiffness(&self) -> Option<f64> {
        self.inner.barrier_stiffness()
    }

    /// Kinetic + elastic + gravitational potential energy (relative to the origin) at the
    /// current state (J).
    fn mechanical_energy(&self) -> PyResult<f64> {
        self.inner.mechanical_energy().py()
    }

    /// The lumped vertex masses (N,) (kg).
    #[getter]
    fn masses<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.masses())
    }

    /// The density (kg/m³).
    #[getter]
    fn density(&self) -> f64 {
        self.inner.density()
    }

    /// The tetrahedral mesh (its rest geometry).
    #[getter]
    fn mesh(&self, py: Python<'_>) -> Py<TetrahedralMesh> {
        self.mesh.clone_ref(py)
    }

    /// The material.
    #[getter]
    fn material(&self, py: Python<'_>) -> Py<Material> {
        self.material.clone_ref(py)
    }

    /// The solver settings.
    #[getter]
    fn solver(&self, py: Python<'_>) -> Py<IPCImplicitEulerSolver> {
        self.solver.clone_ref(py)
    }

    /// A simulation from its constructor arguments and a `state` dict (positions, velocities,
    /// fixed_vertices, external_forces, time, num_steps, barrier_stiffness), as pickled.
    #[staticmethod]
    fn _from_state(
        py: Python<'_>,
        mesh: &Bound<'_, TetrahedralMesh>,
        material: &Bound<'_, PyAny>,
        solver: &Bound<'_, IPCImplicitEulerSolver>,
        density: f64,
        state: &Bound<'_, PyDict>,
    ) -> PyResult<Self> {
        let mut sim = Self::new(py, mesh, material, solver, density)?;
        let item = |key: &str| -> PyResult<Bound<'_, PyAny>> {
            state.get_item(key)?.ok_or_else(|| PyValueError::new_err(format!("state: no entry {key:?}")))
        };
        sim.fix_vertices(item("fixed_vertices")?.extract()?)?;
        let x = sim.read("state[\"positions\"]", &item("positions")?)?;
        let v = sim.read("state[\"velocities\"]", &item("velocities")?)?;
        sim.set_state_checked(py, x, v)?;
        sim.set_external_forces(&item("external_forces")?)?;
        let kappa: Option<f64> = item("barrier_stiffness")?.extract()?;
        sim.inner.restore_progress(item("time")?.extract()?, item("num_steps")?.extract()?, kappa).py()?;
        Ok(sim)
    }

    /// Pickles as `Simulator._from_state(mesh, material, solver, density, state)`.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        let this = slf.borrow();
        let args = (
            this.mesh.clone_ref(py),
            this.material.clone_ref(py),
            this.solver.clone_ref(py),
            this.inner.density(),
            this.state(py)?,
        )
            .into_pyobject(py)?;
        Ok((slf.get_type().getattr("_from_state")?, args))
    }

    /// Equal simulations: equal mesh, material, solver, density and state, bit for bit.
    fn __eq__(&self, py: Python<'_>, other: &Bound<'_, PyAny>) -> PyResult<bool> {
        let Ok(other) = other.cast::<Simulator>() else { return Ok(false) };
        let o = other.try_borrow()?;
        let (a, b) = (&self.inner, &o.inner);
        let same_state = a.positions() == b.positions()
            && a.velocities() == b.velocities()
            && a.external_forces() == b.external_forces()
            && a.fixed_vertices() == b.fixed_vertices()
            && a.time() == b.time()
            && a.num_steps() == b.num_steps()
            && a.barrier_stiffness() == b.barrier_stiffness()
            && a.density() == b.density();
        Ok(same_state
            && self.mesh.bind(py).eq(o.mesh.bind(py))?
            && self.material.bind(py).eq(o.material.bind(py))?
            && self.solver.bind(py).eq(o.solver.bind(py))?)
    }

    fn __repr__(&self) -> String {
        format!(
            "Simulator(num_vertices={}, num_elements={}, density={:?}, time={:?}, num_steps={})",
            self.inner.mesh().num_vertices(),
            self.inner.mesh().num_elements(),
            self.inner.density(),
            self.inner.time(),
            self.inner.num_steps()
        )
    }
}

/// Registers this file's classes.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<IPCImplicitEulerSolver>()?;
    m.add_class::<Simulator>()?;
    Ok(())
}
