//! Lagged friction: friction collisions at the lagged state and the friction potential.

use diffipc::friction::{self as core, FrictionCoefficients};
use numpy::{AllowTypeChange, PyArray1, PyArrayLike1};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::arrays::positions_view;
use crate::collisions::Collisions;
use crate::convert::IntoPy;
use crate::linalg::PSDProjectionMethod;
use crate::mesh::CollisionMesh;
use crate::potentials::{BarrierPotential, Derivatives, to_scipy_csc};
use crate::state;

/// A friction coefficient: a number, or one per vertex.
#[derive(Clone)]
enum Coefficient {
    Uniform(f64),
    PerVertex(Vec<f64>),
}

fn coefficient(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Coefficient> {
    if let Ok(mu) = obj.extract::<f64>() {
        return Ok(Coefficient::Uniform(mu));
    }
    let array: PyArrayLike1<'_, f64, AllowTypeChange> = obj
        .extract()
        .map_err(|_| PyTypeError::new_err(format!("{name}: expected a number or one number per vertex")))?;
    Ok(Coefficient::PerVertex(array.as_array().iter().copied().collect()))
}

/// The variable a friction force Jacobian is taken with respect to (IPC Toolkit's
/// `TangentialPotential.DiffWRT`; also `FrictionPotential.DiffWRT`).
#[pyclass(eq, eq_int, frozen, hash, from_py_object, name = "DiffWRT", module = "diffipc")]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[allow(non_camel_case_types, clippy::upper_case_acronyms)]
pub enum DiffWRT {
    REST_POSITIONS,
    LAGGED_DISPLACEMENTS,
    VELOCITIES,
}

impl From<DiffWRT> for core::DiffWrt {
    fn from(value: DiffWRT) -> Self {
        match value {
            DiffWRT::REST_POSITIONS => core::DiffWrt::RestPositions,
            DiffWRT::LAGGED_DISPLACEMENTS => core::DiffWrt::LaggedDisplacements,
            DiffWRT::VELOCITIES => core::DiffWrt::Velocities,
        }
    }
}

#[pymethods]
impl DiffWRT {
    /// Pickles as `getattr(cls, name)`: unpickles to the member itself.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> crate::state::EnumReduce<'py> {
        crate::state::reduce_enum(slf.as_any().get_type(), format!("{:?}", slf.get()))
    }

    /// The member's name, as in IPC Toolkit.
    #[getter]
    fn name(&self) -> &'static str {
        match self {
            DiffWRT::REST_POSITIONS => "REST_POSITIONS",
            DiffWRT::LAGGED_DISPLACEMENTS => "LAGGED_DISPLACEMENTS",
            DiffWRT::VELOCITIES => "VELOCITIES",
        }
    }
}

/// Friction collisions: for each normal collision, its normal force magnitude, closest-point
/// coordinates, tangent basis and friction coefficients, fixed at the lagged state.
#[pyclass(module = "diffipc")]
#[derive(Default)]
pub struct FrictionCollisions {
    inner: core::FrictionCollisions,
}

#[pymethods]
impl FrictionCollisions {
    #[new]
    fn new() -> Self {
        Self::default()
    }

    /// Builds the set at the lagged `vertices` from `collisions` (built on `mesh`):
    /// `build(mesh, vertices, collisions, dhat, barrier_stiffness, mu[, mu_k])` (the tutorial's
    /// form, clamped log barrier) or `build(mesh, vertices, collisions, barrier_potential, mu[,
    /// mu_k])` (IPC Toolkit 1.6). `mu` (static) and `mu_k` (kinetic, default = mu) are numbers
    /// or arrays of one coefficient per vertex. Normal force: -kappa b'(s - dmin^2, s_hat) 2 sqrt(s).
    #[pyo3(signature = (mesh, vertices, collisions, *args))]
    fn build(
        &mut self,
        py: Python<'_>,
        mesh: &CollisionMesh,
        vertices: &Bound<'_, PyAny>,
        collisions: &Collisions,
        args: &Bound<'_, PyTuple>,
    ) -> PyResult<()> {
        let usage = "build(mesh, vertices, collisions, dhat, barrier_stiffness, mu[, mu_k]) or build(mesh, vertices, collisions, barrier_potential, mu[, mu_k])";
        let first = args.get_item(0).map_err(|_| PyTypeError::new_err(usage))?;
        let (barrier, rest) = if let Ok(potential) = first.cast::<BarrierPotential>() {
            (potential.get().inner, 1)
        } else {
            let dhat: f64 =
                first.extract().map_err(|_| PyTypeError::new_err(format!("dhat: expected a number; {usage}")))?;
            let stiffness: f64 = args
                .get_item(1)
                .map_err(|_| PyTypeError::new_err(usage))?
                .extract()
                .map_err(|_| PyTypeError::new_err("barrier_stiffness: expected a number"))?;
            let barrier = diffipc::potentials::BarrierPotential::new(dhat).py()?.with_stiffness(stiffness);
            (barrier, 2)
        };
        if !(rest + 1..=rest + 2).contains(&args.len()) {
            return Err(PyTypeError::new_err(usage));
        }
        let mu_s = coefficient("mu", &args.get_item(rest)?)?;
        let mu_k = if args.len() == rest + 2 { coefficient("mu_k", &args.get_item(rest + 1)?)? } else { mu_s.clone() };
        let (v, _) = positions_view("vertices", vertices, &[mesh.inner.dim()])?;
        let v = v.as_slice();
        let inner = match (&mu_s, &mu_k) {
            (Coefficient::Uniform(s), Coefficient::Uniform(k)) => {
                let coefficients = FrictionCoefficients::Uniform { mu_s: *s, mu_k: *k };
                py.detach(|| {
                    core::FrictionCollisions::build_with_coefficients(
                        &mesh.inner,
                        v,
                        &collisions.inner,
                        &barrier,
                        coefficients,
                    )
                })
            }
            (Coefficient::PerVertex(s), Coefficient::PerVertex(k)) => {
                let coefficients = FrictionCoefficients::PerVertex { mu_s: s, mu_k: k };
                py.detach(|| {
                    core::FrictionCollisions::build_with_coefficients(
                        &mesh.inner,
                        v,
                        &collisions.inner,
                        &barrier,
                        coefficients,
                    )
                })
            }
            _ => return Err(PyValueError::new_err("mu, mu_k: both numbers or both per-vertex arrays")),
        }
        .py()?;
        self.inner = inner;
        Ok(())
    }

    fn __len__(&self) -> usize {
        self.inner.len()
    }

    /// Whether the set is empty.
    fn empty(&self) -> bool {
        self.inner.is_empty()
    }

    /// Normal force magnitudes, one per friction collision (vv, ev, ee, fv, pv order).
    #[getter]
    fn normal_force_magnitudes<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.inner.iter().map(|c| c.normal_force).collect())
    }

    fn __repr__(&self) -> String {
        format!(
            "FrictionCollisions(vv={}, ev={}, ee={}, fv={}, pv={}, dim={})",
            self.inner.vv().len(),
            self.inner.ev().len(),
            self.inner.ee().len(),
            self.inner.fv().len(),
            self.inner.pv().len(),
            self.inner.dim()
        )
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<FrictionCollisions>().is_ok_and(|o| o.borrow().inner == self.inner)
    }

    /// The compact state pickling stores: a dict of numpy arrays, one row per friction
    /// collision (vertex ids; closest point, tangent basis, relative-velocity weights, normal
    /// force, weight, mu_s, mu_k) and the normal collisions they came from.
    fn __getstate__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let f = &self.inner;
        d.set_item("version", 1)?;
        d.set_item("dim", f.dim())?;
        d.set_item("mesh_sizes", f.mesh_sizes().to_vec())?;
        state::put_friction(&d, [f.vv(), f.ev(), f.ee(), f.fv(), f.pv()])?;
        let n = f.normal_collisions();
        state::put_lists(&d, "normal_", n.vv(), n.ev(), n.ee(), n.fv(), n.pv())?;
        Ok(d)
    }

    fn __setstate__(&mut self, state: &Bound<'_, PyDict>) -> PyResult<()> {
        *self = Self::_from_state(state)?;
        Ok(())
    }

    /// The set a `__getstate__` dict describes, exactly (checked: ids in range, finite data,
    /// lists aligned with their normal collisions).
    #[staticmethod]
    fn _from_state(state: &Bound<'_, PyDict>) -> PyResult<Self> {
        let dim: usize = state::get_value(state, "dim")?;
        let mesh_sizes: [usize; 4] = state::get_value(state, "mesh_sizes")?;
        let lists = state::get_friction(state, dim)?;
        let l = state::get_lists(state, "normal_", dim)?;
        let normals = diffipc::collisions::Collisions::from_parts(
            Default::default(),
            l.vv,
            l.ev,
            l.ee,
            l.fv,
            l.pv,
            dim,
            mesh_sizes,
            0.0,
            0.0,
        )
        .py()?;
        Ok(Self { inner: core::FrictionCollisions::from_parts(lists, &normals, dim, mesh_sizes).py()? })
    }
}

/// The lagged friction potential $D(v) = \sum_k w_k \lambda_k \mu_k f_0(\lVert T_k^\top \Gamma_k v \rVert)$
/// over friction collisions, with the smooth mollifier $f_0$ of width `eps_v` (a speed, or a
/// displacement per step when v is a displacement).
#[pyclass(module = "diffipc", frozen)]
pub struct FrictionPotential {
    inner: core::FrictionPotential,
}

#[pymethods]
impl FrictionPotential {
    #[new]
    #[pyo3(signature = (eps_v, derivatives = Derivatives::HANDWRITTEN))]
    fn new(eps_v: f64, derivatives: Derivatives) -> PyResult<Self> {
        Ok(Self { inner: core::FrictionPotential::new(eps_v).py()?.with_derivatives(derivatives.into()) })
    }

    /// The mollifier width.
    #[getter]
    fn eps_v(&self) -> f64 {
        self.inner.eps_v
    }

    /// D at `velocities` (|V| x dim).
    fn __call__(
        &self,
        py: Python<'_>,
        collisions: &FrictionCollisions,
        mesh: &CollisionMesh,
        velocities: &Bound<'_, PyAny>,
    ) -> PyResult<f64> {
        let (v, _) = positions_view("velocities", velocities, &[mesh.inner.dim()])?;
        let v = v.as_slice();
        py.detach(|| self.inner.value(&collisions.inner, &mesh.inner, v)).py()
    }

    /// The gradient of D with respect to the velocities, length ndof.
    fn gradient<'py>(
        &self,
        py: Python<'py>,
        collisions: &FrictionCollisions,
        mesh: &CollisionMesh,
        velocities: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (v, _) = positions_view("velocities", velocities, &[mesh.inner.dim()])?;
        let v = v.as_slice();
        let g = py.detach(|| self.inner.gradient(&collisions.inner, &mesh.inner, v)).py()?;
        Ok(PyArray1::from_vec(py, g))
    }

    /// The Hessian of D with respect to the velocities (scipy.sparse.csc_matrix), each local
    /// Hessian made PSD by `project_hessian_to_psd`.
    #[pyo3(signature = (collisions, mesh, velocities, project_hessian_to_psd = PSDProjectionMethod::NONE))]
    fn hessian<'py>(
        &self,
        py: Python<'py>,
        collisions: &FrictionCollisions,
        mesh: &CollisionMesh,
        velocities: &Bound<'py, PyAny>,
        project_hessian_to_psd: PSDProjectionMethod,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (v, _) = positions_view("velocities", velocities, &[mesh.inner.dim()])?;
        let v = v.as_slice();
        let h =
            py.detach(|| self.inner.hessian(&collisions.inner, &mesh.inner, v, project_hessian_to_psd.into())).py()?;
        to_scipy_csc(py, &h)
    }

    /// The friction force (length ndof) at the lagged positions `rest_positions +
    /// lagged_displacements` and `velocities` (each |V| x dim), with the normal force
    /// magnitudes recomputed there by `normal_potential` (its dhat, stiffness and barrier) and
    /// `dmin`; `no_mu` leaves the friction coefficient out. As IPC Toolkit's
    /// `TangentialPotential.force`.
    #[pyo3(signature = (collisions, mesh, rest_positions, lagged_displacements, velocities, normal_potential, dmin = 0.0, no_mu = false))]
    #[allow(clippy::too_many_arguments)]
    fn force<'py>(
        &self,
        py: Python<'py>,
        collisions: &FrictionCollisions,
        mesh: &CollisionMesh,
        rest_positions: &Bound<'py, PyAny>,
        lagged_displacements: &Bound<'py, PyAny>,
        velocities: &Bound<'py, PyAny>,
        normal_potential: &BarrierPotential,
        dmin: f64,
        no_mu: bool,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let dim = [mesh.inner.dim()];
        let (x, _) = positions_view("rest_positions", rest_positions, &dim)?;
        let (u, _) = positions_view("lagged_displacements", lagged_displacements, &dim)?;
        let (v, _) = positions_view("velocities", velocities, &dim)?;
        let (x, u, v) = (x.as_slice(), u.as_slice(), v.as_slice());
        let barrier = normal_potential.inner;
        let f = py.detach(|| self.inner.force(&collisions.inner, &mesh.inner, x, u, v, &barrier, dmin, no_mu)).py()?;
        Ok(PyArray1::from_vec(py, f))
    }

    /// The Jacobian (scipy.sparse.csc_matrix, ndof x ndof) of the friction force with
    /// respect to `wrt` (a DiffWRT): the rest positions, the lagged displacements or the
    /// velocities. Arguments as `force`. As IPC Toolkit's `TangentialPotential.force_jacobian`.
    #[pyo3(signature = (collisions, mesh, rest_positions, lagged_displacements, velocities, normal_potential, wrt, dmin = 0.0))]
    #[allow(clippy::too_many_arguments)]
    fn force_jacobian<'py>(
        &self,
        py: Python<'py>,
        collisions: &FrictionCollisions,
        mesh: &CollisionMesh,
        rest_positions: &Bound<'py, PyAny>,
        lagged_displacements: &Bound<'py, PyAny>,
        velocities: &Bound<'py, PyAny>,
        normal_potential: &BarrierPotential,
        wrt: DiffWRT,
        dmin: f64,
    ) -> PyResult<Bound<'py, PyAny>> {
        let dim = [mesh.inner.dim()];
        let (x, _) = positions_view("rest_positions", rest_positions, &dim)?;
        let (u, _) = positions_view("lagged_displacements", lagged_displacements, &dim)?;
        let (v, _) = positions_view("velocities", velocities, &dim)?;
        let (x, u, v) = (x.as_slice(), u.as_slice(), v.as_slice());
        let barrier = normal_potential.inner;
        let j = py
            .detach(|| self.inner.force_jacobian(&collisions.inner, &mesh.inner, x, u, v, &barrier, wrt.into(), dmin))
            .py()?;
        to_scipy_csc(py, &j)
    }

    /// The enum of `force_jacobian`'s `wrt`, as in IPC Toolkit.
    #[classattr]
    #[pyo3(name = "DiffWRT")]
    fn diff_wrt(py: Python<'_>) -> Py<pyo3::types::PyType> {
        py.get_type::<DiffWRT>().unbind()
    }

    /// Which derivatives the gradient and Hessian use.
    #[getter]
    fn derivatives(&self) -> Derivatives {
        match self.inner.derivatives {
            diffipc::scalar::Derivatives::Handwritten => Derivatives::HANDWRITTEN,
            diffipc::scalar::Derivatives::Autodiff => Derivatives::AUTODIFF,
        }
    }

    fn __repr__(&self) -> String {
        format!("FrictionPotential(eps_v={}, derivatives={:?})", self.inner.eps_v, self.derivatives())
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<FrictionPotential>().is_ok_and(|o| o.get().inner == self.inner)
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (f64, Derivatives))> {
        let this = slf.get();
        Ok((slf.get_type().into_any(), (this.inner.eps_v, this.derivatives())))
    }
}

/// Registers this file's classes.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<FrictionCollisions>()?;
    m.add("TangentialCollisions", m.getattr("FrictionCollisions")?)?;
    m.add_class::<DiffWRT>()?;
    m.add_class::<FrictionPotential>()?;
    Ok(())
}
