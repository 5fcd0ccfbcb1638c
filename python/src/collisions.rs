//! Collision sets: the active pairs of a mesh within dhat, by type.

use diffipc::collisions::{self as core, CollisionSetOptions};
use numpy::PyArray2;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::arrays::{indices_to_numpy, positions_view};
use crate::candidates::{BroadPhaseMethod, Candidates, method_of};
use crate::convert::IntoPy;
use crate::distance::EdgeEdgeDistanceType;
use crate::mesh::CollisionMesh;
use crate::state;

/// Defines a frozen Python view of one collision: its element ids and weight.
macro_rules! collision_class {
    ($name:ident, $doc:literal, [$($field:ident: $ty:ty),*]) => {
        #[doc = $doc]
        #[pyclass(frozen, eq, module = "diffipc")]
        #[derive(Clone, Debug, PartialEq)]
        pub struct $name {
            $(#[pyo3(get)] $field: $ty,)*
            /// Vertex ids of the stencil, in the order of its derivatives.
            #[pyo3(get)]
            vertex_ids: Vec<usize>,
            /// Weight (area weight, or the number of merged duplicates).
            #[pyo3(get)]
            weight: f64,
        }

        #[pymethods]
        impl $name {
            /// A view from its fields (what `repr` shows and pickling stores).
            #[new]
            fn new($($field: crate::convert::Arg<$ty>,)* vertex_ids: Vec<crate::convert::Count>, weight: f64) -> Self {
                Self { $($field: $field.0,)* vertex_ids: vertex_ids.into_iter().map(|c| c.0).collect(), weight }
            }

            #[allow(clippy::type_complexity)]
            fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, ($($ty,)* Vec<usize>, f64))> {
                let this = slf.get().clone();
                Ok((slf.get_type().into_any(), ($(this.$field,)* this.vertex_ids, this.weight)))
            }

            fn __repr__(&self) -> String {
                let mut parts: Vec<String> = Vec::new();
                $(parts.push(format!(concat!(stringify!($field), "={:?}"), self.$field));)*
                parts.push(format!("vertex_ids={:?}", self.vertex_ids));
                parts.push(format!("weight={}", self.weight));
                format!(concat!(stringify!($name), "({})"), parts.join(", "))
            }
        }
    };
}

collision_class!(VertexVertexCollision, "A vertex-vertex collision.", [vertex0_id: usize, vertex1_id: usize]);
collision_class!(EdgeVertexCollision, "An edge-vertex collision.", [edge_id: usize, vertex_id: usize]);
collision_class!(EdgeEdgeCollision, "An edge-edge collision (mollified when nearly parallel).", [edge0_id: usize, edge1_id: usize, eps_x: f64, dtype: EdgeEdgeDistanceType]);
collision_class!(FaceVertexCollision, "A face-vertex collision.", [face_id: usize, vertex_id: usize]);
collision_class!(PlaneVertexCollision, "A plane-vertex collision.", [plane_id: usize, vertex_id: usize]);

/// The active collisions of a mesh: pairs closer than dhat (plus dmin), each demoted to the
/// type of its closest features, duplicates merged by summing weights.
#[pyclass(module = "diffipc", subclass)]
#[derive(Default)]
pub struct Collisions {
    pub(crate) inner: core::Collisions,
    options: CollisionSetOptions,
}

#[pymethods]
impl Collisions {
    #[new]
    #[pyo3(signature = (use_area_weighting = false, use_improved_max_approximator = false))]
    fn new(use_area_weighting: bool, use_improved_max_approximator: bool) -> Self {
        Self {
            inner: core::Collisions::default(),
            options: CollisionSetOptions { use_area_weighting, use_improved_max_approximator },
        }
    }

    /// Builds the set: `build(mesh, vertices, dhat, dmin=0, broad_phase_method=None)`, or
    /// from given candidates `build(candidates, mesh, vertices, dhat, dmin=0)` (IPC Toolkit's
    /// two forms). dhat is a distance (not squared), dmin >= 0 the thickness.
    #[pyo3(signature = (*args, dmin = None, broad_phase_method = None, broad_phase = None))]
    fn build(
        &mut self,
        py: Python<'_>,
        args: &Bound<'_, PyTuple>,
        dmin: Option<f64>,
        broad_phase_method: Option<BroadPhaseMethod>,
        broad_phase: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let first =
            args.get_item(0).map_err(|_| PyTypeError::new_err("build: expected (mesh, vertices, dhat, dmin=0)"))?;
        let from_candidates = first.cast::<Candidates>().is_ok();
        let offset = usize::from(from_candidates);
        let arity = args.len() - offset;
        if !(3..=4).contains(&arity) || (arity == 4 && dmin.is_some()) {
            return Err(PyTypeError::new_err(
                "build: expected (mesh, vertices, dhat, dmin=0) or (candidates, mesh, vertices, dhat, dmin=0)",
            ));
        }
        let mesh_obj = args.get_item(offset)?;
        let mesh = mesh_obj
            .cast::<CollisionMesh>()
            .map_err(|_| PyTypeError::new_err("mesh: expected a diffipc.CollisionMesh"))?;
        let mesh = &mesh.get().inner;
        let vertices_obj = args.get_item(offset + 1)?;
        let (vertices, _) = positions_view("vertices", &vertices_obj, &[mesh.dim()])?;
        let vertices = vertices.as_slice();
        let dhat: f64 =
            args.get_item(offset + 2)?.extract().map_err(|_| PyTypeError::new_err("dhat: expected a number"))?;
        let dmin = match (arity, dmin) {
            (4, _) => {
                args.get_item(offset + 3)?.extract().map_err(|_| PyTypeError::new_err("dmin: expected a number"))?
            }
            (_, Some(d)) => d,
            _ => 0.0,
        };
        let options = self.options;
        self.inner = if from_candidates {
            let candidates = first.cast::<Candidates>()?.borrow();
            candidates.check_mesh(mesh)?;
            let candidates = &candidates.inner;
            py.detach(|| core::Collisions::from_candidates(candidates, mesh, vertices, dhat, dmin, options)).py()?
        } else {
            let method = method_of(broad_phase_method, broad_phase)?;
            py.detach(|| core::Collisions::build_with_options(mesh, vertices, dhat, dmin, method, options)).py()?
        };
        Ok(())
    }

    /// Whether each collision is weighted by the area of its elements (Li et al. 2023).
    #[getter]
    fn get_use_area_weighting(&self) -> bool {
        self.options.use_area_weighting
    }

    #[setter]
    fn set_use_area_weighting(&mut self, value: bool) {
        self.options.use_area_weighting = value;
    }

    /// Whether the improved max approximator (Li et al. 2023) removes duplicate lower-dimensional terms.
    #[getter]
    fn get_use_improved_max_approximator(&self) -> bool {
        self.options.use_improved_max_approximator
    }

    #[setter]
    fn set_use_improved_max_approximator(&mut self, value: bool) {
        self.options.use_improved_max_approximator = value;
    }

    /// The smallest squared distance over the collisions at `vertices` (dhat^2 when empty).
    fn compute_minimum_distance(
        &self,
        py: Python<'_>,
        mesh: &CollisionMesh,
        vertices: &Bound<'_, PyAny>,
    ) -> PyResult<f64> {
        let (v, _) = positions_view("vertices", vertices, &[mesh.inner.dim()])?;
        let v = v.as_slice();
        py.detach(|| self.inner.compute_minimum_distance(&mesh.inner, v)).py()
    }

    /// The activation distance the set was built with.
    #[getter]
    fn dhat(&self) -> f64 {
        self.inner.dhat()
    }

    /// The thickness the set was built with.
    #[getter]
    fn dmin(&self) -> f64 {
        self.inner.dmin()
    }

    fn __len__(&self) -> usize {
        self.inner.len()
    }

    /// Whether the set is empty.
    fn empty(&self) -> bool {
        self.inner.is_empty()
    }

    /// Removes every collision.
    fn clear(&mut self) {
        self.inner = core::Collisions::default();
    }

    /// Vertex-vertex collisions.
    #[getter]
    fn vv_collisions(&self) -> Vec<VertexVertexCollision> {
        self.inner
            .vv()
            .iter()
            .map(|c| VertexVertexCollision {
                vertex0_id: c.vertex_ids[0],
                vertex1_id: c.vertex_ids[1],
                vertex_ids: c.vertex_ids.to_vec(),
                weight: c.weight,
            })
            .collect()
    }

    /// Edge-vertex collisions.
    #[getter]
    fn ev_collisions(&self) -> Vec<EdgeVertexCollision> {
        self.inner
            .ev()
            .iter()
            .map(|c| EdgeVertexCollision {
                edge_id: c.edge_id,
                vertex_id: c.vertex_id,
                vertex_ids: c.vertex_ids.to_vec(),
                weight: c.weight,
            })
            .collect()
    }

    /// Edge-edge collisions.
    #[getter]
    fn ee_collisions(&self) -> Vec<EdgeEdgeCollision> {
        self.inner
            .ee()
            .iter()
            .map(|c| EdgeEdgeCollision {
                edge0_id: c.edge0_id,
                edge1_id: c.edge1_id,
                eps_x: c.eps_x,
                dtype: c.dtype.into(),
                vertex_ids: c.vertex_ids.to_vec(),
                weight: c.weight,
            })
            .collect()
    }

    /// Face-vertex collisions.
    #[getter]
    fn fv_collisions(&self) -> Vec<FaceVertexCollision> {
        self.inner
            .fv()
            .iter()
            .map(|c| FaceVertexCollision {
                face_id: c.face_id,
                vertex_id: c.vertex_id,
                vertex_ids: c.vertex_ids.to_vec(),
                weight: c.weight,
            })
            .collect()
    }

    /// Plane-vertex collisions.
    #[getter]
    fn pv_collisions(&self) -> Vec<PlaneVertexCollision> {
        self.inner
            .pv()
            .iter()
            .map(|c| PlaneVertexCollision {
                plane_id: c.plane_id,
                vertex_id: c.vertex_ids[0],
                vertex_ids: c.vertex_ids.to_vec(),
                weight: c.weight,
            })
            .collect()
    }

    /// The collisions of one type (`"vv"`, `"ev"`, `"ee"`, `"fv"`, `"pv"`) as an (n, 2)
    /// int64 array of element ids (vertex, edge, face or plane ids as in the lists).
    fn to_array<'py>(&self, py: Python<'py>, kind: &str) -> PyResult<Bound<'py, PyArray2<i64>>> {
        let pairs: Vec<[usize; 2]> = match kind {
            "vv" => self.inner.vv().iter().map(|c| c.vertex_ids).collect(),
            "ev" => self.inner.ev().iter().map(|c| [c.edge_id, c.vertex_id]).collect(),
            "ee" => self.inner.ee().iter().map(|c| [c.edge0_id, c.edge1_id]).collect(),
            "fv" => self.inner.fv().iter().map(|c| [c.face_id, c.vertex_id]).collect(),
            "pv" => self.inner.pv().iter().map(|c| [c.plane_id, c.vertex_ids[0]]).collect(),
            _ => {
                return Err(PyValueError::new_err(format!(
                    "kind: expected 'vv', 'ev', 'ee', 'fv' or 'pv', got {kind:?}"
                )));
            }
        };
        indices_to_numpy(py, &pairs)
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<Collisions>().is_ok_and(|o| {
            let o = o.borrow();
            o.inner == self.inner && o.options == self.options
        })
    }

    /// The compact state pickling stores: a dict of numbers and numpy arrays, one row per
    /// collision (ids, weights, edge-edge types and mollifier thresholds, planes).
    fn __getstate__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let built = self.inner.options();
        d.set_item("version", 1)?;
        d.set_item("dim", self.inner.dim())?;
        d.set_item("mesh_sizes", self.inner.mesh_sizes().to_vec())?;
        d.set_item("dhat", self.inner.dhat())?;
        d.set_item("dmin", self.inner.dmin())?;
        d.set_item("built_options", (built.use_area_weighting, built.use_improved_max_approximator))?;
        d.set_item("options", (self.options.use_area_weighting, self.options.use_improved_max_approximator))?;
        let c = &self.inner;
        state::put_lists(&d, "", c.vv(), c.ev(), c.ee(), c.fv(), c.pv())?;
        Ok(d)
    }

    fn __setstate__(&mut self, state: &Bound<'_, PyDict>) -> PyResult<()> {
        *self = Self::_from_state(state)?;
        Ok(())
    }

    /// The set a `__getstate__` dict describes, exactly (checked: version 1, ids in range,
    /// finite data, mollifier thresholds >= 0, and weights too unless built with the improved
    /// max approximator, whose corrections subtract).
    #[staticmethod]
    fn _from_state(state: &Bound<'_, PyDict>) -> PyResult<Self> {
        let version: i64 = state::get_value(state, "version")?;
        if version != 1 {
            return Err(PyValueError::new_err(format!(
                "state[\"version\"]: {version} is not a version this diffipc reads (1)"
            )));
        }
        let dim: usize = state::get_value(state, "dim")?;
        let mesh_sizes: [usize; 4] = state::get_value(state, "mesh_sizes")?;
        let (a, i): (bool, bool) = state::get_value(state, "built_options")?;
        let built = CollisionSetOptions { use_area_weighting: a, use_improved_max_approximator: i };
        let (a, i): (bool, bool) = state::get_value(state, "options")?;
        let options = CollisionSetOptions { use_area_weighting: a, use_improved_max_approximator: i };
        let l = state::get_lists(state, "", dim)?;
        let inner = core::Collisions::from_parts(
            built,
            l.vv,
            l.ev,
            l.ee,
            l.fv,
            l.pv,
            dim,
            mesh_sizes,
            state::get_value(state, "dhat")?,
            state::get_value(state, "dmin")?,
        )
        .py()?;
        Ok(Self { inner, options })
    }

    fn __repr__(&self) -> String {
        format!(
            "Collisions(vv={}, ev={}, ee={}, fv={}, pv={}, dhat={}, dmin={})",
            self.inner.vv().len(),
            self.inner.ev().len(),
            self.inner.ee().len(),
            self.inner.fv().len(),
            self.inner.pv().len(),
            self.inner.dhat(),
            self.inner.dmin()
        )
    }
}

/// Registers this file's classes.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Collisions>()?;
    m.add("NormalCollisions", m.getattr("Collisions")?)?;
    m.add_class::<VertexVertexCollision>()?;
    m.add_class::<EdgeVertexCollision>()?;
    m.add_class::<EdgeEdgeCollision>()?;
    m.add_class::<FaceVertexCollision>()?;
    m.add_class::<PlaneVertexCollision>()?;
    Ok(())
}
