//! Potentials over collision sets: value, gradient (numpy) and Hessian (scipy.sparse).

use diffipc::potentials as core;
use diffipc::scalar::Derivatives as CoreDerivatives;
use faer::sparse::SparseColMat;
use numpy::PyArray1;
use pyo3::prelude::*;

use crate::arrays::positions_view;
use crate::barrier::{barrier_kind, barrier_object};
use crate::collisions::Collisions;
use crate::convert::IntoPy;
use crate::linalg::PSDProjectionMethod;
use crate::mesh::CollisionMesh;

/// Which derivatives a potential assembles: closed-form kernels or forward-mode autodiff of
/// the same energy (to compare the two on a whole problem).
#[pyclass(eq, eq_int, frozen, hash, from_py_object, name = "Derivatives", module = "diffipc")]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[allow(clippy::upper_case_acronyms)]
pub enum Derivatives {
    /// Handwritten f64 kernels (the default, fast).
    HANDWRITTEN,
    /// num-dual forward-mode autodiff.
    AUTODIFF,
}

#[pymethods]
impl Derivatives {
    /// Pickles as `getattr(cls, name)`: unpickles to the member itself.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> crate::state::EnumReduce<'py> {
        crate::state::reduce_enum(slf.as_any().get_type(), format!("{:?}", slf.get()))
    }
}

impl From<Derivatives> for CoreDerivatives {
    fn from(value: Derivatives) -> Self {
        match value {
            Derivatives::HANDWRITTEN => CoreDerivatives::Handwritten,
            Derivatives::AUTODIFF => CoreDerivatives::Autodiff,
        }
    }
}

/// A faer sparse matrix as a scipy.sparse.csc_matrix (copies the three arrays once).
///
/// The indices go out as int32 when they fit, scipy's own choice, so that scipy neither
/// scans them for their range nor converts them again.
pub fn to_scipy_csc<'py>(py: Python<'py>, matrix: &SparseColMat<usize, f64>) -> PyResult<Bound<'py, PyAny>> {
    let m = matrix.as_ref();
    let symbolic = m.symbolic();
    let data = PyArray1::from_slice(py, m.val());
    let shape = (m.nrows(), m.ncols());
    let fits_i32 = m.nrows().max(m.ncols()).max(m.val().len()) <= i32::MAX as usize;
    let (indices, indptr) = if fits_i32 {
        let indices = PyArray1::from_iter(py, symbolic.row_idx().iter().map(|&i| i as i32)).into_any();
        (indices, PyArray1::from_iter(py, symbolic.col_ptr().iter().map(|&p| p as i32)).into_any())
    } else {
        let indices = PyArray1::from_iter(py, symbolic.row_idx().iter().map(|&i| i as i64)).into_any();
        (indices, PyArray1::from_iter(py, symbolic.col_ptr().iter().map(|&p| p as i64)).into_any())
    };
    let sparse = py.import("scipy.sparse")?;
    sparse.call_method1("csc_matrix", ((data, indices, indptr), shape))
}

/// The barrier potential $B(x) = \kappa \sum_k w_k m_k(x)\, b(d_k(x) - d_{min}^2, \hat s)$ over a
/// collision set, with $\hat s = \hat d (\hat d + 2 d_{min})$ and $m_k$ the edge-edge mollifier
/// (1 for other types). `dhat` is a distance; $d_k$ are squared distances.
#[pyclass(module = "diffipc", frozen)]
pub struct BarrierPotential {
    pub(crate) inner: core::BarrierPotential,
}

#[pymethods]
impl BarrierPotential {
    #[new]
    #[pyo3(signature = (dhat, stiffness = 1.0, barrier = None, derivatives = Derivatives::HANDWRITTEN))]
    fn new(dhat: f64, stiffness: f64, barrier: Option<&Bound<'_, PyAny>>, derivatives: Derivatives) -> PyResult<Self> {
        let mut inner =
            core::BarrierPotential::new(dhat).py()?.with_stiffness(stiffness).with_derivatives(derivatives.into());
        if let Some(b) = barrier {
            inner = inner.with_barrier(barrier_kind(b)?);
        }
        if !(stiffness >= 0.0 && stiffness.is_finite()) {
            return Err(pyo3::exceptions::PyValueError::new_err(format!(
                "stiffness: must be finite and >= 0, got {stiffness}"
            )));
        }
        Ok(Self { inner })
    }

    /// The activation distance.
    #[getter]
    fn dhat(&self) -> f64 {
        self.inner.dhat
    }

    /// The barrier stiffness kappa.
    #[getter]
    fn stiffness(&self) -> f64 {
        self.inner.stiffness
    }

    /// The barrier function b.
    #[getter]
    fn barrier(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        barrier_object(py, self.inner.barrier)
    }

    /// B at `vertices`.
    fn __call__(
        &self,
        py: Python<'_>,
        collisions: &Collisions,
        mesh: &CollisionMesh,
        vertices: &Bound<'_, PyAny>,
    ) -> PyResult<f64> {
        let (v, _) = positions_view("vertices", vertices, &[mesh.inner.dim()])?;
        let v = v.as_slice();
        py.detach(|| self.inner.value(&collisions.inner, &mesh.inner, v)).py()
    }

    /// The gradient of B, length ndof (row-flattened vertices).
    fn gradient<'py>(
        &self,
        py: Python<'py>,
        collisions: &Collisions,
        mesh: &CollisionMesh,
        vertices: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (v, _) = positions_view("vertices", vertices, &[mesh.inner.dim()])?;
        let v = v.as_slice();
        let g = py.detach(|| self.inner.gradient(&collisions.inner, &mesh.inner, v)).py()?;
        Ok(PyArray1::from_vec(py, g))
    }

    /// The Hessian of B as a scipy.sparse.csc_matrix (ndof x ndof), each collision's local
    /// Hessian projected by `project_hessian_to_psd` (NONE, CLAMP or ABS) before assembly.
    #[pyo3(signature = (collisions, mesh, vertices, project_hessian_to_psd = PSDProjectionMethod::NONE))]
    fn hessian<'py>(
        &self,
        py: Python<'py>,
        collisions: &Collisions,
        mesh: &CollisionMesh,
        vertices: &Bound<'py, PyAny>,
        project_hessian_to_psd: PSDProjectionMethod,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (v, _) = positions_view("vertices", vertices, &[mesh.inner.dim()])?;
        let v = v.as_slice();
        let h =
            py.detach(|| self.inner.hessian(&collisions.inner, &mesh.inner, v, project_hessian_to_psd.into())).py()?;
        to_scipy_csc(py, &h)
    }

    /// Which derivatives the gradient and Hessian use.
    #[getter]
    fn derivatives(&self) -> Derivatives {
        match self.inner.derivatives {
            CoreDerivatives::Handwritten => Derivatives::HANDWRITTEN,
            CoreDerivatives::Autodiff => Derivatives::AUTODIFF,
        }
    }

    fn __repr__(&self) -> String {
        format!(
            "BarrierPotential(dhat={}, stiffness={}, barrier={:?}, derivatives={:?})",
            self.inner.dhat,
            self.inner.stiffness,
            self.inner.barrier,
            self.derivatives()
        )
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<BarrierPotential>().is_ok_and(|o| o.get().inner == self.inner)
    }

    #[allow(clippy::type_complexity)]
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (f64, f64, Py<PyAny>, Derivatives))> {
        let this = slf.get();
        let barrier = barrier_object(slf.py(), this.inner.barrier)?;
        Ok((slf.get_type().into_any(), (this.inner.dhat, this.inner.stiffness, barrier, this.derivatives())))
    }
}

/// Registers this file's classes.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Derivatives>()?;
    m.add_class::<BarrierPotential>()?;
    Ok(())
}
