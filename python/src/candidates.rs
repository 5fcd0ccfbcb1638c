//! Broad-phase methods and the candidate pairs they find.

use diffipc::broad_phase as bp;
use diffipc::candidates as core;
use numpy::PyArray2;
use pyo3::prelude::*;

use crate::arrays::{indices_to_numpy, positions_view};
use crate::convert::IntoPy;
use crate::mesh::CollisionMesh;

/// The broad-phase method: which pairs of inflated (swept) boxes overlap. Every method gives
/// the same candidates; they differ in speed.
#[pyclass(eq, eq_int, frozen, hash, from_py_object, name = "BroadPhaseMethod", module = "diffipc")]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[allow(clippy::upper_case_acronyms, non_camel_case_types)]
pub enum BroadPhaseMethod {
    /// Every pair, in parallel (the reference).
    BRUTE_FORCE,
    /// A uniform grid with sorted cells (the default).
    HASH_GRID,
    /// A hashed uniform grid queried box by box.
    SPATIAL_HASH,
    /// A bounding volume hierarchy over Morton-sorted boxes.
    BVH,
    /// Sort along the axis of largest variance and sweep.
    SWEEP_AND_PRUNE,
    /// Sort and sweep with the pair tests spread evenly over threads (Wang et al. 2021).
    SWEEP_AND_TINIEST_QUEUE,
}

impl From<BroadPhaseMethod> for bp::BroadPhaseMethod {
    fn from(value: BroadPhaseMethod) -> Self {
        match value {
            BroadPhaseMethod::BRUTE_FORCE => bp::BroadPhaseMethod::BruteForce,
            BroadPhaseMethod::HASH_GRID => bp::BroadPhaseMethod::HashGrid,
            BroadPhaseMethod::SPATIAL_HASH => bp::BroadPhaseMethod::SpatialHash,
            BroadPhaseMethod::BVH => bp::BroadPhaseMethod::Bvh,
            BroadPhaseMethod::SWEEP_AND_PRUNE => bp::BroadPhaseMethod::SweepAndPrune,
            BroadPhaseMethod::SWEEP_AND_TINIEST_QUEUE => bp::BroadPhaseMethod::SweepAndTiniestQueue,
        }
    }
}

#[pymethods]
impl BroadPhaseMethod {
    /// Pickles as `getattr(cls, name)`: unpickles to the member itself.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> crate::state::EnumReduce<'py> {
        crate::state::reduce_enum(slf.as_any().get_type(), format!("{:?}", slf.get()))
    }

    /// The member's name.
    #[getter]
    fn name(&self) -> &'static str {
        match self {
            BroadPhaseMethod::BRUTE_FORCE => "BRUTE_FORCE",
            BroadPhaseMethod::HASH_GRID => "HASH_GRID",
            BroadPhaseMethod::SPATIAL_HASH => "SPATIAL_HASH",
            BroadPhaseMethod::BVH => "BVH",
            BroadPhaseMethod::SWEEP_AND_PRUNE => "SWEEP_AND_PRUNE",
            BroadPhaseMethod::SWEEP_AND_TINIEST_QUEUE => "SWEEP_AND_TINIEST_QUEUE",
        }
    }

    /// Every method, for loops over them.
    #[classattr]
    #[pyo3(name = "ALL")]
    fn all() -> Vec<BroadPhaseMethod> {
        use BroadPhaseMethod::*;
        vec![BRUTE_FORCE, HASH_GRID, SPATIAL_HASH, BVH, SWEEP_AND_PRUNE, SWEEP_AND_TINIEST_QUEUE]
    }
}

/// The broad-phase method of a call: `broad_phase_method`, or IPC Toolkit 1.6's
/// `broad_phase=` object (any object with a `broad_phase_method` attribute, e.g.
/// `diffipc.HashGrid()`), or the default hash grid.
pub fn method_of(
    broad_phase_method: Option<BroadPhaseMethod>,
    broad_phase: Option<&Bound<'_, PyAny>>,
) -> PyResult<bp::BroadPhaseMethod> {
    if let Some(m) = broad_phase_method {
        if broad_phase.is_some_and(|obj| !obj.is_none()) {
            return Err(pyo3::exceptions::PyValueError::new_err(
                "broad_phase, broad_phase_method: give one of them, not both",
            ));
        }
        return Ok(m.into());
    }
    match broad_phase {
        None => Ok(bp::BroadPhaseMethod::HashGrid),
        Some(obj) if obj.is_none() => Ok(bp::BroadPhaseMethod::HashGrid),
        Some(obj) if obj.extract::<BroadPhaseMethod>().is_ok() => Ok(obj.extract::<BroadPhaseMethod>()?.into()),
        Some(obj) => {
            let method = obj.getattr("broad_phase_method").map_err(|_| {
                pyo3::exceptions::PyTypeError::new_err(
                    "broad_phase: expected a BroadPhaseMethod or an object such as diffipc.HashGrid()",
                )
            })?;
            Ok(method.extract::<BroadPhaseMethod>()?.into())
        }
    }
}

macro_rules! candidate_class {
    ($name:ident, $core:ident, [$a:ident, $b:ident], $doc:literal) => {
        #[doc = $doc]
        #[pyclass(frozen, eq, hash, from_py_object, module = "diffipc")]
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub struct $name {
            #[pyo3(get)]
            $a: usize,
            #[pyo3(get)]
            $b: usize,
        }

        #[pymethods]
        impl $name {
            #[new]
            fn new($a: crate::convert::Count, $b: crate::convert::Count) -> Self {
                Self { $a: $a.0, $b: $b.0 }
            }

            fn __repr__(&self) -> String {
                format!(concat!(stringify!($name), "({}, {})"), self.$a, self.$b)
            }

            fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (usize, usize))> {
                let this = slf.get();
                Ok((slf.get_type().into_any(), (this.$a, this.$b)))
            }

            /// Conservative CCD of this pair: (is_colliding, toi), toi the earliest time in
            /// [0, tmax] at which it may come within `min_distance`. Either the mesh's (N, dim)
            /// `vertices_t0`/`vertices_t1` with `edges` and `faces`, or (IPC Toolkit 1.6) the
            /// stencil's own vertices (`vertices(...)` order) without `edges`/`faces`.
            #[pyo3(signature = (vertices_t0, vertices_t1, edges = None, faces = None, min_distance = 0.0, tmax = 1.0, narrow_phase_ccd = None))]
            #[allow(clippy::too_many_arguments)]
            fn ccd(
                &self,
                py: Python<'_>,
                vertices_t0: &Bound<'_, PyAny>,
                vertices_t1: &Bound<'_, PyAny>,
                edges: Option<&Bound<'_, PyAny>>,
                faces: Option<&Bound<'_, PyAny>>,
                min_distance: f64,
                tmax: f64,
                narrow_phase_ccd: Option<&Bound<'_, PyAny>>,
            ) -> PyResult<(bool, f64)> {
                let candidate = core::$core { $a: self.$a, $b: self.$b };
                crate::step_size::candidate_ccd(
                    py, &candidate, vertices_t0, vertices_t1, edges, faces, min_distance, tmax, narrow_phase_ccd,
                )
            }
        }

        impl From<&core::$core> for $name {
            fn from(c: &core::$core) -> Self {
                Self { $a: c.$a, $b: c.$b }
            }
        }
    };
}

candidate_class!(
    VertexVertexCandidate,
    VertexVertexCandidate,
    [vertex0_id, vertex1_id],
    "A candidate pair of vertices."
);
candidate_class!(EdgeVertexCandidate, EdgeVertexCandidate, [edge_id, vertex_id], "A candidate edge-vertex pair.");
candidate_class!(EdgeEdgeCandidate, EdgeEdgeCandidate, [edge0_id, edge1_id], "A candidate pair of edges.");
candidate_class!(FaceVertexCandidate, FaceVertexCandidate, [face_id, vertex_id], "A candidate face-vertex pair.");

/// The candidate pairs of a collision mesh whose inflated (or swept) boxes overlap.
#[pyclass(module = "diffipc")]
#[derive(Default)]
pub struct Candidates {
    pub(crate) inner: core::Candidates,
    /// (dim, vertices, edges, faces) of the mesh `build` found them on; None for candidates
    /// given as ids (pickled before this was kept), which are only range-checked.
    built_for: Option<[usize; 4]>,
}

/// The (dim, vertices, edges, faces) a candidate set is tied to.
fn mesh_key(mesh: &diffipc::mesh::CollisionMesh) -> [usize; 4] {
    [mesh.dim(), mesh.num_vertices(), mesh.num_edges(), mesh.num_faces()]
}

impl Candidates {
    /// Fails unless `mesh` looks like the mesh these candidates were built on (same
    /// dimension and numbers of vertices, edges and faces): ids of another mesh would
    /// silently name other elements.
    pub(crate) fn check_mesh(&self, mesh: &diffipc::mesh::CollisionMesh) -> PyResult<()> {
        match self.built_for {
            Some(key) if key != mesh_key(mesh) => Err(pyo3::exceptions::PyValueError::new_err(format!(
                "mesh: expected the mesh the candidates were built on ({}D, {} vertices, {} edges, {} faces), got {}D, {} vertices, {} edges, {} faces",
                key[0],
                key[1],
                key[2],
                key[3],
                mesh.dim(),
                mesh.num_vertices(),
                mesh.num_edges(),
                mesh.num_faces()
            ))),
            _ => Ok(()),
        }
    }
}

#[pymethods]
impl Candidates {
    #[new]
    fn new() -> Self {
        Self::default()
    }

    /// Finds the candidates of `mesh` at `vertices_t0`, or swept from `vertices_t0` to
    /// `vertices_t1`, with boxes inflated by `inflation_radius` (same units as positions).
    #[pyo3(signature = (mesh, vertices_t0, vertices_t1 = None, inflation_radius = 0.0, broad_phase_method = None, broad_phase = None))]
    fn build(
        &mut self,
        py: Python<'_>,
        mesh: &CollisionMesh,
        vertices_t0: &Bound<'_, PyAny>,
        vertices_t1: Option<&Bound<'_, PyAny>>,
        inflation_radius: f64,
        broad_phase_method: Option<BroadPhaseMethod>,
        broad_phase: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let dim = mesh.inner.dim();
        let (v0, _) = positions_view("vertices_t0", vertices_t0, &[dim])?;
        let v1 = vertices_t1.map(|v| positions_view("vertices_t1", v, &[dim]).map(|p| p.0)).transpose()?;
        let method = method_of(broad_phase_method, broad_phase)?;
        let (v0, v1) = (v0.as_slice(), v1.as_ref().map(|v| v.as_slice()));
        let inner = py.detach(|| core::Candidates::build(&mesh.inner, v0, v1, inflation_radius, method)).py()?;
        self.inner = inner;
        self.built_for = Some(mesh_key(&mesh.inner));
        Ok(())
    }

    /// The earliest time of impact over these candidates (built on swept boxes inflated by at
    /// least `min_distance / 2`), 1.0 if there is none: a collision-free step size. The start
    /// state is assumed intersection free, as in IPC Toolkit (the free function
    /// `compute_collision_free_stepsize` checks it).
    #[pyo3(signature = (mesh, vertices_t0, vertices_t1, min_distance = 0.0, narrow_phase_ccd = None))]
    fn compute_collision_free_stepsize(
        &self,
        py: Python<'_>,
        mesh: &CollisionMesh,
        vertices_t0: &Bound<'_, PyAny>,
        vertices_t1: &Bound<'_, PyAny>,
        min_distance: f64,
        narrow_phase_ccd: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<f64> {
        self.check_mesh(&mesh.inner)?;
        crate::step_size::candidates_stepsize(
            py,
            &self.inner,
            mesh,
            vertices_t0,
            vertices_t1,
            min_distance,
            narrow_phase_ccd,
        )
    }

    /// Whether no candidate may come within `min_distance` during the step (the start state
    /// assumed intersection free, as in `compute_collision_free_stepsize` of this class).
    #[pyo3(signature = (mesh, vertices_t0, vertices_t1, min_distance = 0.0, narrow_phase_ccd = None))]
    fn is_step_collision_free(
        &self,
        py: Python<'_>,
        mesh: &CollisionMesh,
        vertices_t0: &Bound<'_, PyAny>,
        vertices_t1: &Bound<'_, PyAny>,
        min_distance: f64,
        narrow_phase_ccd: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<bool> {
        self.check_mesh(&mesh.inner)?;
        crate::step_size::candidates_step_is_free(
            py,
            &self.inner,
            mesh,
            vertices_t0,
            vertices_t1,
            min_distance,
            narrow_phase_ccd,
        )
    }

    /// Removes every candidate.
    fn clear(&mut self) {
        self.inner.clear();
        self.built_for = None;
    }

    /// Whether there is no candidate.
    fn empty(&self) -> bool {
        self.inner.is_empty()
    }

    fn __len__(&self) -> usize {
        self.inner.len()
    }

    /// Vertex-vertex candidates.
    #[getter]
    fn vv_candidates(&self) -> Vec<VertexVertexCandidate> {
        self.inner.vv.iter().map(Into::into).collect()
    }

    /// Edge-vertex candidates.
    #[getter]
    fn ev_candidates(&self) -> Vec<EdgeVertexCandidate> {
        self.inner.ev.iter().map(Into::into).collect()
    }

    /// Edge-edge candidates.
    #[getter]
    fn ee_candidates(&self) -> Vec<EdgeEdgeCandidate> {
        self.inner.ee.iter().map(Into::into).collect()
    }

    /// Face-vertex candidates.
    #[getter]
    fn fv_candidates(&self) -> Vec<FaceVertexCandidate> {
        self.inner.fv.iter().map(Into::into).collect()
    }

    /// The candidates of one type (`"vv"`, `"ev"`, `"ee"` or `"fv"`) as an (n, 2) int64 array
    /// of element ids, in canonical (sorted) order; faster than the lists of objects.
    fn to_array<'py>(&self, py: Python<'py>, kind: &str) -> PyResult<Bound<'py, PyArray2<i64>>> {
        let pairs: Vec<[usize; 2]> = match kind {
            "vv" => self.inner.vv.iter().map(|c| [c.vertex0_id, c.vertex1_id]).collect(),
            "ev" => self.inner.ev.iter().map(|c| [c.edge_id, c.vertex_id]).collect(),
            "ee" => self.inner.ee.iter().map(|c| [c.edge0_id, c.edge1_id]).collect(),
            "fv" => self.inner.fv.iter().map(|c| [c.face_id, c.vertex_id]).collect(),
            _ => {
                return Err(pyo3::exceptions::PyValueError::new_err(format!(
                    "kind: expected 'vv', 'ev', 'ee' or 'fv', got {kind:?}"
                )));
            }
        };
        indices_to_numpy(py, &pairs)
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<Candidates>().is_ok_and(|o| o.borrow().inner == self.inner)
    }

    /// The compact state pickling stores: the four (n, 2) int64 arrays of `to_array`.
    fn __getstate__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
        let d = pyo3::types::PyDict::new(py);
        for kind in ["vv", "ev", "ee", "fv"] {
            d.set_item(kind, self.to_array(py, kind)?)?;
        }
        if let Some(key) = self.built_for {
            d.set_item("built_for", key.to_vec())?;
        }
        Ok(d)
    }

    fn __setstate__(&mut self, py: Python<'_>, state: &Bound<'_, pyo3::types::PyDict>) -> PyResult<()> {
        let read = |kind: &str| -> PyResult<Vec<[usize; 2]>> {
            let item = state
                .get_item(kind)?
                .ok_or_else(|| pyo3::exceptions::PyValueError::new_err(format!("state: no entry {kind:?}")))?;
            crate::arrays::indices::<2>(kind, &item)
        };
        let _ = py;
        self.built_for = match state.get_item("built_for")? {
            Some(key) => Some(key.extract::<[crate::convert::Count; 4]>()?.map(|c| c.0)),
            None => None,
        };
        self.inner = core::Candidates {
            vv: read("vv")?
                .into_iter()
                .map(|[a, b]| core::VertexVertexCandidate { vertex0_id: a, vertex1_id: b })
                .collect(),
            ev: read("ev")?.into_iter().map(|[a, b]| core::EdgeVertexCandidate { edge_id: a, vertex_id: b }).collect(),
            ee: read("ee")?.into_iter().map(|[a, b]| core::EdgeEdgeCandidate { edge0_id: a, edge1_id: b }).collect(),
            fv: read("fv")?.into_iter().map(|[a, b]| core::FaceVertexCandidate { face_id: a, vertex_id: b }).collect(),
        };
        Ok(())
    }

    fn __repr__(&self) -> String {
        format!(
            "Candidates(vv={}, ev={}, ee={}, fv={})",
            self.inner.vv.len(),
            self.inner.ev.len(),
            self.inner.ee.len(),
            self.inner.fv.len()
        )
    }
}

/// Registers this file's classes.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<BroadPhaseMethod>()?;
    m.add_class::<Candidates>()?;
    m.add_class::<VertexVertexCandidate>()?;
    m.add_class::<EdgeVertexCandidate>()?;
    m.add_class::<EdgeEdgeCandidate>()?;
    m.add_class::<FaceVertexCandidate>()?;
    Ok(())
}
