//! The narrow-phase CCD objects, per-candidate CCD, the collision-free step size and the
//! self-intersection test.

use diffipc::candidates as cand;
use diffipc::ccd::{self as core, NarrowPhaseCcd};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

use crate::arrays::{Points, Positions, indices, positions_view};
use crate::candidates::{BroadPhaseMethod, method_of};
use crate::ccd::answer;
use crate::convert::{Count, IntoPy};
use crate::mesh::CollisionMesh;

/// Tight-Inclusion continuous collision detection (Wang et al. 2021) with the strategy of
/// IPC Toolkit's `TightInclusionCCD`: a search with a small added separation, a rerun without
/// it when the time of impact is below `SMALL_TOI`, then scaled by `conservative_rescaling`.
/// Conservative: never later than the true time of impact.
#[pyclass(module = "diffipc", name = "TightInclusionCCD", from_py_object)]
#[derive(Clone, Copy, Debug, Default)]
pub struct TightInclusionCCD {
    pub(crate) inner: core::TightInclusionCcd,
}

/// Reads the named points (2D or 3D, or 3D only) and runs `$ccd.$name` on them.
macro_rules! narrow_phase_call {
    ($py:ident, $ccd:expr, $name:ident, [$($arg:ident),+], $md:ident, $tmax:ident, read) => {{
        let ccd = $ccd;
        match Points::read([$(stringify!($arg)),+], [$($arg),+])? {
            Points::D2([$($arg),+]) => $py.detach(|| ccd.$name($(&$arg),+, $md, $tmax)).py(),
            Points::D3([$($arg),+]) => $py.detach(|| ccd.$name($(&$arg),+, $md, $tmax)).py(),
        }
        .map(|toi| answer(toi, $tmax))
    }};
    ($py:ident, $ccd:expr, $name:ident, [$($arg:ident),+], $md:ident, $tmax:ident, read_3d) => {{
        let ccd = $ccd;
        let [$($arg),+] = Points::read_3d([$(stringify!($arg)),+], [$($arg),+], stringify!($name))?;
        $py.detach(|| ccd.$name($(&$arg),+, $md, $tmax)).py().map(|toi| answer(toi, $tmax))
    }};
}

#[pymethods]
impl TightInclusionCCD {
    #[new]
    #[pyo3(signature = (tolerance = 1e-6, max_iterations = Count(10_000_000), conservative_rescaling = 0.8))]
    #[pyo3(text_signature = "(tolerance=1e-06, max_iterations=10000000, conservative_rescaling=0.8)")]
    fn new(tolerance: f64, max_iterations: Count, conservative_rescaling: f64) -> PyResult<Self> {
        let inner = core::TightInclusionCcd::new(tolerance, max_iterations.0, conservative_rescaling);
        inner.validate().py()?;
        Ok(Self { inner })
    }

    /// The default tolerance, 1e-6.
    #[classattr]
    const DEFAULT_TOLERANCE: f64 = core::TightInclusionCcd::DEFAULT_TOLERANCE;
    /// The default iteration cap, 10'000'000.
    #[classattr]
    const DEFAULT_MAX_ITERATIONS: usize = core::TightInclusionCcd::DEFAULT_MAX_ITERATIONS;
    /// The default conservative rescaling, 0.8.
    #[classattr]
    const DEFAULT_CONSERVATIVE_RESCALING: f64 = core::TightInclusionCcd::DEFAULT_CONSERVATIVE_RESCALING;
    /// A time of impact below this triggers the rerun without the added separation.
    #[classattr]
    const SMALL_TOI: f64 = core::TightInclusionCcd::SMALL_TOI;

    /// Solver tolerance (positive).
    #[getter]
    fn tolerance(&self) -> f64 {
        self.inner.tolerance
    }
    #[setter]
    fn set_tolerance(&mut self, value: f64) -> PyResult<()> {
        diffipc::error::check_positive("tolerance", value).py()?;
        self.inner.tolerance = value;
        Ok(())
    }

    /// Maximum number of boxes examined per search (at least 1).
    #[getter]
    fn max_iterations(&self) -> usize {
        self.inner.max_iterations
    }
    #[setter]
    fn set_max_iterations(&mut self, value: Count) -> PyResult<()> {
        let Count(value) = value;
        if value == 0 {
            return Err(PyValueError::new_err("max_iterations: must be at least 1, got 0"));
        }
        self.inner.max_iterations = value;
        Ok(())
    }

    /// Conservative rescaling of the time of impact, in (0, 1].
    #[getter]
    fn conservative_rescaling(&self) -> f64 {
        self.inner.conservative_rescaling
    }
    #[setter]
    fn set_conservative_rescaling(&mut self, value: f64) -> PyResult<()> {
        let mut inner = self.inner;
        inner.conservative_rescaling = value;
        inner.validate().py()?;
        self.inner = inner;
        Ok(())
    }

    /// Point-point CCD with these settings: (is_colliding, toi), toi the earliest time in
    /// [0, tmax] at which the points may be within `min_distance`.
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
        narrow_phase_call!(py, self.inner, point_point_ccd, [p0_t0, p1_t0, p0_t1, p1_t1], min_distance, tmax, read)
    }

    /// Point-edge CCD (2D or 3D) with these settings: (is_colliding, toi).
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
        narrow_phase_call!(
            py,
            self.inner,
            point_edge_ccd,
            [p_t0, e0_t0, e1_t0, p_t1, e0_t1, e1_t1],
            min_distance,
            tmax,
            read
        )
    }

    /// Edge-edge CCD (3D) with these settings: (is_colliding, toi).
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
        narrow_phase_call!(
            py,
            self.inner,
            edge_edge_ccd,
            [ea0_t0, ea1_t0, eb0_t0, eb1_t0, ea0_t1, ea1_t1, eb0_t1, eb1_t1],
            min_distance,
            tmax,
            read_3d
        )
    }

    /// Point-triangle CCD (3D) with these settings: (is_colliding, toi).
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
        narrow_phase_call!(
            py,
            self.inner,
            point_triangle_ccd,
            [p_t0, t0_t0, t1_t0, t2_t0, p_t1, t0_t1, t1_t1, t2_t1],
            min_distance,
            tmax,
            read_3d
        )
    }

    fn __repr__(&self) -> String {
        format!(
            "TightInclusionCCD(tolerance={}, max_iterations={}, conservative_rescaling={})",
            self.inner.tolerance, self.inner.max_iterations, self.inner.conservative_rescaling
        )
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<TightInclusionCCD>().is_ok_and(|o| {
            let (a, b) = (o.borrow().inner, self.inner);
            a.tolerance == b.tolerance
                && a.max_iterations == b.max_iterations
                && a.conservative_rescaling == b.conservative_rescaling
        })
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (f64, usize, f64))> {
        let inner = slf.borrow().inner;
        Ok((slf.get_type().into_any(), (inner.tolerance, inner.max_iterations, inner.conservative_rescaling)))
    }
}

/// The narrow-phase method of a call (`narrow_phase_ccd=`; default TightInclusionCCD()).
/// New methods join as variants here and in [`with_narrow_phase`].
#[derive(Clone, Copy, Debug)]
pub enum NarrowPhase {
    /// Tight Inclusion with IPC Toolkit's strategy.
    TightInclusion(core::TightInclusionCcd),
    /// The additive CCD of Li et al. 2021.
    Additive(core::AdditiveCcd),
}

/// Reads `narrow_phase_ccd`.
pub fn narrow_phase_of(obj: Option<&Bound<'_, PyAny>>) -> PyResult<NarrowPhase> {
    match obj {
        None => Ok(NarrowPhase::TightInclusion(core::TightInclusionCcd::default())),
        Some(obj) if obj.is_none() => Ok(NarrowPhase::TightInclusion(core::TightInclusionCcd::default())),
        Some(obj) => {
            if let Ok(ccd) = obj.extract::<TightInclusionCCD>() {
                Ok(NarrowPhase::TightInclusion(ccd.inner))
            } else if let Ok(ccd) = obj.extract::<crate::additive_ccd::AdditiveCcd>() {
                Ok(NarrowPhase::Additive(ccd.inner))
            } else {
                Err(PyTypeError::new_err(
                    "narrow_phase_ccd: expected a diffipc.TightInclusionCCD or a diffipc.AdditiveCCD",
                ))
            }
        }
    }
}

/// Evaluates `$body` with `$ccd` bound to the concrete narrow-phase method of `$np`.
macro_rules! with_narrow_phase {
    ($np:expr, |$ccd:ident| $body:expr) => {
        match $np {
            NarrowPhase::TightInclusion($ccd) => $body,
            NarrowPhase::Additive($ccd) => $body,
        }
    };
}

/// The vertex arrays of a step: both (N, dim) with the mesh's dim and N.
fn step_arrays<'py>(
    mesh: &CollisionMesh,
    vertices_t0: &Bound<'py, PyAny>,
    vertices_t1: &Bound<'py, PyAny>,
) -> PyResult<(Positions<'py>, Positions<'py>)> {
    let dim = mesh.inner.dim();
    let (v0, _) = positions_view("vertices_t0", vertices_t0, &[dim])?;
    let (v1, _) = positions_view("vertices_t1", vertices_t1, &[dim])?;
    if v0.len() != v1.len() {
        return Err(PyValueError::new_err(format!(
            "vertices_t1: expected the shape of vertices_t0 ({}, {dim}), got ({}, {dim})",
            v0.len() / dim,
            v1.len() / dim
        )));
    }
    Ok((v0, v1))
}

/// The largest fraction in [0, 1] of the linear step from `vertices_t0` to `vertices_t1`
/// that keeps every pair of elements farther than `min_distance` apart (1.0: the full step;
/// 0.0: no step, which is also the answer for a start state already within `min_distance`
/// or intersecting). Broad phase on swept boxes (`broad_phase`: an object such as
/// `diffipc.HashGrid()` or a `BroadPhaseMethod`; or `broad_phase_method=`), then the
/// narrow phase `narrow_phase_ccd` (default `TightInclusionCCD()`) in parallel.
/// `check_intersections=False` skips the exact intersection test of the start state (IPC
/// Toolkit assumes it intersection free), which costs about one more broad phase.
#[pyfunction]
#[pyo3(signature = (mesh, vertices_t0, vertices_t1, min_distance = 0.0, broad_phase = None, narrow_phase_ccd = None, broad_phase_method = None, check_intersections = true))]
#[allow(clippy::too_many_arguments)]
pub fn compute_collision_free_stepsize(
    py: Python<'_>,
    mesh: &CollisionMesh,
    vertices_t0: &Bound<'_, PyAny>,
    vertices_t1: &Bound<'_, PyAny>,
    min_distance: f64,
    broad_phase: Option<&Bound<'_, PyAny>>,
    narrow_phase_ccd: Option<&Bound<'_, PyAny>>,
    broad_phase_method: Option<BroadPhaseMethod>,
    check_intersections: bool,
) -> PyResult<f64> {
    let (v0, v1) = step_arrays(mesh, vertices_t0, vertices_t1)?;
    let (v0, v1) = (v0.as_slice(), v1.as_slice());
    let method = method_of(broad_phase_method, broad_phase)?;
    let np = narrow_phase_of(narrow_phase_ccd)?;
    py.detach(|| {
        with_narrow_phase!(np, |ccd| if check_intersections {
            core::compute_collision_free_stepsize(&mesh.inner, v0, v1, method, min_distance, &ccd)
        } else {
            core::compute_collision_free_stepsize_assuming_intersection_free(
                &mesh.inner,
                v0,
                v1,
                method,
                min_distance,
                &ccd,
            )
        })
    })
    .py()
}

/// Whether the whole linear step keeps every pair of elements farther than `min_distance`
/// apart (False when the conservative narrow phase finds any possible impact; a start state
/// within `min_distance` is not collision free). Arguments as
/// `compute_collision_free_stepsize`.
#[pyfunction]
#[pyo3(signature = (mesh, vertices_t0, vertices_t1, min_distance = 0.0, broad_phase = None, narrow_phase_ccd = None, broad_phase_method = None))]
#[allow(clippy::too_many_arguments)]
pub fn is_step_collision_free(
    py: Python<'_>,
    mesh: &CollisionMesh,
    vertices_t0: &Bound<'_, PyAny>,
    vertices_t1: &Bound<'_, PyAny>,
    min_distance: f64,
    broad_phase: Option<&Bound<'_, PyAny>>,
    narrow_phase_ccd: Option<&Bound<'_, PyAny>>,
    broad_phase_method: Option<BroadPhaseMethod>,
) -> PyResult<bool> {
    let (v0, v1) = step_arrays(mesh, vertices_t0, vertices_t1)?;
    let (v0, v1) = (v0.as_slice(), v1.as_slice());
    let method = method_of(broad_phase_method, broad_phase)?;
    let np = narrow_phase_of(narrow_phase_ccd)?;
    py.detach(|| {
        with_narrow_phase!(np, |ccd| core::is_step_collision_free(&mesh.inner, v0, v1, method, min_distance, &ccd))
    })
    .py()
}

/// Whether the mesh at `vertices` intersects itself (2D: two edges without a common vertex
/// share a point; 3D: an edge meets a triangle it shares no vertex with), decided with exact
/// predicates; touching counts.
#[pyfunction]
#[pyo3(signature = (mesh, vertices, broad_phase = None, broad_phase_method = None))]
pub fn has_intersections(
    py: Python<'_>,
    mesh: &CollisionMesh,
    vertices: &Bound<'_, PyAny>,
    broad_phase: Option<&Bound<'_, PyAny>>,
    broad_phase_method: Option<BroadPhaseMethod>,
) -> PyResult<bool> {
    let (v, _) = positions_view("vertices", vertices, &[mesh.inner.dim()])?;
    let v = v.as_slice();
    let method = method_of(broad_phase_method, broad_phase)?;
    py.detach(|| diffipc::intersections::has_intersections(&mesh.inner, v, method)).py()
}

/// `Candidates.compute_collision_free_stepsize`: the earliest time of impact over the
/// candidates, 1.0 if there is none.
pub fn candidates_stepsize(
    py: Python<'_>,
    candidates: &cand::Candidates,
    mesh: &CollisionMesh,
    vertices_t0: &Bound<'_, PyAny>,
    vertices_t1: &Bound<'_, PyAny>,
    min_distance: f64,
    narrow_phase_ccd: Option<&Bound<'_, PyAny>>,
) -> PyResult<f64> {
    let (v0, v1) = step_arrays(mesh, vertices_t0, vertices_t1)?;
    let (v0, v1) = (v0.as_slice(), v1.as_slice());
    let np = narrow_phase_of(narrow_phase_ccd)?;
    py.detach(|| {
        with_narrow_phase!(np, |ccd| candidates.compute_collision_free_stepsize(
            &mesh.inner,
            v0,
            v1,
            min_distance,
            &ccd
        ))
    })
    .py()
}

/// `Candidates.is_step_collision_free`: whether no candidate may come within `min_distance`.
pub fn candidates_step_is_free(
    py: Python<'_>,
    candidates: &cand::Candidates,
    mesh: &CollisionMesh,
    vertices_t0: &Bound<'_, PyAny>,
    vertices_t1: &Bound<'_, PyAny>,
    min_distance: f64,
    narrow_phase_ccd: Option<&Bound<'_, PyAny>>,
) -> PyResult<bool> {
    let (v0, v1) = step_arrays(mesh, vertices_t0, vertices_t1)?;
    let (v0, v1) = (v0.as_slice(), v1.as_slice());
    let np = narrow_phase_of(narrow_phase_ccd)?;
    py.detach(|| {
        with_narrow_phase!(np, |ccd| candidates.is_step_collision_free(&mesh.inner, v0, v1, min_distance, &ccd))
    })
    .py()
}

/// A candidate pair's CCD, for the Python candidate classes.
pub trait CandidateCcd: Sync {
    /// Number of vertices of the stencil.
    const STENCIL: usize;
    /// The candidate on a mesh made of its own stencil (vertices 0.., in IPC Toolkit's order),
    /// with that mesh's edges and faces.
    fn on_stencil() -> (Self, Vec<[usize; 2]>, Vec<[usize; 3]>)
    where
        Self: Sized;
    /// The core CCD of this candidate.
    #[allow(clippy::too_many_arguments)]
    fn run<N: NarrowPhaseCcd>(
        &self,
        v0: &[f64],
        v1: &[f64],
        dim: usize,
        edges: &[[usize; 2]],
        faces: &[[usize; 3]],
        min_distance: f64,
        tmax: f64,
        ccd: &N,
    ) -> diffipc::Result<Option<f64>>;
}

macro_rules! candidate_ccd {
    ($core:ident, $stencil:literal, $local:expr, $edges:expr, $faces:expr) => {
        impl CandidateCcd for cand::$core {
            const STENCIL: usize = $stencil;
            fn on_stencil() -> (Self, Vec<[usize; 2]>, Vec<[usize; 3]>) {
                ($local, $edges, $faces)
            }
            fn run<N: NarrowPhaseCcd>(
                &self,
                v0: &[f64],
                v1: &[f64],
                dim: usize,
                edges: &[[usize; 2]],
                faces: &[[usize; 3]],
                min_distance: f64,
                tmax: f64,
                ccd: &N,
            ) -> diffipc::Result<Option<f64>> {
                self.ccd(v0, v1, dim, edges, faces, min_distance, tmax, ccd)
            }
        }
    };
}

candidate_ccd!(
    VertexVertexCandidate,
    2,
    cand::VertexVertexCandidate { vertex0_id: 0, vertex1_id: 1 },
    Vec::new(),
    Vec::new()
);
candidate_ccd!(
    EdgeVertexCandidate,
    3,
    cand::EdgeVertexCandidate { edge_id: 0, vertex_id: 0 },
    vec![[1, 2]],
    Vec::new()
);
candidate_ccd!(
    EdgeEdgeCandidate,
    4,
    cand::EdgeEdgeCandidate { edge0_id: 0, edge1_id: 1 },
    vec![[0, 1], [2, 3]],
    Vec::new()
);
candidate_ccd!(
    FaceVertexCandidate,
    4,
    cand::FaceVertexCandidate { face_id: 0, vertex_id: 0 },
    Vec::new(),
    vec![[1, 2, 3]]
);

/// Reads a stencil's vertices: a flat vector of `k * dim` numbers or a (k, dim) array.
fn stencil_positions(name: &str, obj: &Bound<'_, PyAny>, k: usize) -> PyResult<(Vec<f64>, usize)> {
    let numpy = obj.py().import("numpy")?;
    let array = numpy.call_method1("asarray", (obj, "float64"))?;
    let flat = array.call_method1("reshape", (-1,))?;
    let values: Vec<f64> = flat.extract()?;
    if values.len() != 2 * k && values.len() != 3 * k {
        return Err(PyValueError::new_err(format!(
            "{name}: expected the stencil's {k} vertices ({} or {} numbers), got {}",
            2 * k,
            3 * k,
            values.len()
        )));
    }
    diffipc::error::check_finite(name, &values).py()?;
    Ok((values.clone(), values.len() / k))
}

/// `candidate.ccd(...)` in both forms: with the mesh's `(N, dim)` vertices and its `edges`
/// and `faces`, or (IPC Toolkit 1.6) with the stencil's own vertices and no `edges`/`faces`.
#[allow(clippy::too_many_arguments)]
pub fn candidate_ccd<C: CandidateCcd>(
    py: Python<'_>,
    candidate: &C,
    vertices_t0: &Bound<'_, PyAny>,
    vertices_t1: &Bound<'_, PyAny>,
    edges: Option<&Bound<'_, PyAny>>,
    faces: Option<&Bound<'_, PyAny>>,
    min_distance: f64,
    tmax: f64,
    narrow_phase_ccd: Option<&Bound<'_, PyAny>>,
) -> PyResult<(bool, f64)> {
    let np = narrow_phase_of(narrow_phase_ccd)?;
    let is_none = |o: Option<&Bound<'_, PyAny>>| o.is_none_or(|o| o.is_none());
    let toi = if is_none(edges) && is_none(faces) {
        let (v0, dim) = stencil_positions("vertices_t0", vertices_t0, C::STENCIL)?;
        let (v1, dim1) = stencil_positions("vertices_t1", vertices_t1, C::STENCIL)?;
        if dim != dim1 {
            return Err(PyValueError::new_err("vertices_t1: expected the shape of vertices_t0"));
        }
        let (local, edges, faces) = C::on_stencil();
        py.detach(|| with_narrow_phase!(np, |ccd| local.run(&v0, &v1, dim, &edges, &faces, min_distance, tmax, &ccd)))
    } else {
        let (v0, dim) = positions_view("vertices_t0", vertices_t0, &[2, 3])?;
        let (v1, _) = positions_view("vertices_t1", vertices_t1, &[dim])?;
        let (v0, v1) = (v0.as_slice(), v1.as_slice());
        let edges = edges.filter(|e| !e.is_none()).map(|e| indices::<2>("edges", e)).transpose()?.unwrap_or_default();
        let faces = faces.filter(|f| !f.is_none()).map(|f| indices::<3>("faces", f)).transpose()?.unwrap_or_default();
        py.detach(|| with_narrow_phase!(np, |ccd| candidate.run(v0, v1, dim, &edges, &faces, min_distance, tmax, &ccd)))
    }
    .py()?;
    Ok(answer(toi, tmax))
}

/// Registers this file's classes and functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<TightInclusionCCD>()?;
    m.add_function(wrap_pyfunction!(compute_collision_free_stepsize, m)?)?;
    m.add_function(wrap_pyfunction!(is_step_collision_free, m)?)?;
    m.add_function(wrap_pyfunction!(has_intersections, m)?)?;
    Ok(())
}
