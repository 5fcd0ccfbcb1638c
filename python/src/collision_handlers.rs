//! The kernels behind `diffipc.collision` (torch-diffsim's collision handlers): batched
//! point-triangle distances with nearest points, and vertex-vertex repulsion.

use diffipc::distance::{PointTriangleDistanceType, point_triangle_distance, point_triangle_nearest_point};
use diffipc::sim::VertexRepulsion as CoreVertexRepulsion;
use nalgebra::Vector3;
use numpy::{PyArray1, PyArray2, PyArray3, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use rayon::prelude::*;

use crate::arrays::{positions, positions_to_numpy};
use crate::convert::IntoPy;
use crate::tet_mesh::TetrahedralMesh;

/// (N, M) squared distances and (N, M, 3) nearest points.
type DistanceTable<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray3<f64>>);

/// (K, 2) vertex ids and (K,) distances.
type PairArrays<'py> = (Bound<'py, PyArray2<i64>>, Bound<'py, PyArray1<f64>>);

fn points(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Vec<Vector3<f64>>> {
    let (values, _) = positions(name, obj, &[3])?;
    Ok(values.chunks_exact(3).map(Vector3::from_column_slice).collect())
}

/// Squared distances and nearest points between every point `p` (N, 3) and every triangle
/// (`v0`, `v1`, `v2`, each (M, 3)): returns (N, M) squared distances (the full point-triangle
/// distance: to the face, an edge or a vertex, whichever is nearest) and (N, M, 3) nearest
/// points on the triangles.
#[pyfunction]
pub fn point_triangle_distances<'py>(
    py: Python<'py>,
    p: &Bound<'py, PyAny>,
    v0: &Bound<'py, PyAny>,
    v1: &Bound<'py, PyAny>,
    v2: &Bound<'py, PyAny>,
) -> PyResult<DistanceTable<'py>> {
    let p = points("p", p)?;
    let t = [points("v0", v0)?, points("v1", v1)?, points("v2", v2)?];
    if t[1].len() != t[0].len() || t[2].len() != t[0].len() {
        return Err(PyValueError::new_err(format!(
            "v0, v1, v2: expected the same number of triangle corners, got {}, {} and {}",
            t[0].len(),
            t[1].len(),
            t[2].len()
        )));
    }
    let (n, m) = (p.len(), t[0].len());
    let (distances, nearest): (Vec<f64>, Vec<[f64; 3]>) = py.detach(|| {
        (0..n * m)
            .into_par_iter()
            .with_min_len(1024)
            .map(|k| {
                let (i, j) = (k / m, k % m);
                let (a, b, c) = (&t[0][j], &t[1][j], &t[2][j]);
                let d = point_triangle_distance(&p[i], a, b, c, PointTriangleDistanceType::AUTO);
                let q = point_triangle_nearest_point(&p[i], a, b, c);
                (d, [q.x, q.y, q.z])
            })
            .unzip()
    });
    let distances = PyArray1::from_vec(py, distances).reshape([n, m])?;
    let nearest = PyArray1::from_vec(py, nearest.into_iter().flatten().collect()).reshape([n, m, 3])?;
    Ok((distances, nearest))
}

/// Penalty repulsion between surface vertices of a `TetrahedralMesh` that share no
/// tetrahedron: $E = \sum \frac{k}{2}(d_0 - d_{ij})^2$ over pairs closer than $d_0$
/// (`collision_distance`), $k$ = `stiffness`, found through a spatial hash, the closest
/// `max_pairs` kept (ties by vertex ids: deterministic). Forces $f = -\nabla E$ with the
/// pair set held fixed.
#[pyclass(module = "diffipc", frozen)]
pub struct VertexRepulsion {
    inner: CoreVertexRepulsion,
}

#[pymethods]
impl VertexRepulsion {
    /// Pickles as the constructor call on its three settings.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (f64, f64, usize))> {
        let r = slf.get().inner;
        Ok((slf.get_type().into_any(), (r.collision_distance, r.stiffness, r.max_pairs)))
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<VertexRepulsion>().is_ok_and(|o| o.get().inner == self.inner)
    }

    #[new]
    #[pyo3(signature = (collision_distance = 0.02, stiffness = 1e4, max_pairs = crate::convert::Count(1000)))]
    #[pyo3(text_signature = "(collision_distance=0.02, stiffness=10000.0, max_pairs=1000)")]
    fn new(collision_distance: f64, stiffness: f64, max_pairs: crate::convert::Count) -> PyResult<Self> {
        let max_pairs = max_pairs.0;
        Ok(Self { inner: CoreVertexRepulsion::new(collision_distance, stiffness, max_pairs).py()? })
    }

    /// $d_0$.
    #[getter]
    fn collision_distance(&self) -> f64 {
        self.inner.collision_distance
    }

    /// $k$.
    #[getter]
    fn stiffness(&self) -> f64 {
        self.inner.stiffness
    }

    /// The cap on pairs per call.
    #[getter]
    fn max_pairs(&self) -> usize {
        self.inner.max_pairs
    }

    /// The pairs at `positions` (N, 3), closest first: ((K, 2) int64 mesh vertex ids with
    /// i < j, (K,) distances).
    fn pairs<'py>(
        &self,
        py: Python<'py>,
        mesh: &TetrahedralMesh,
        positions: &Bound<'py, PyAny>,
    ) -> PyResult<PairArrays<'py>> {
        let x = mesh.read_positions("positions", positions)?;
        let pairs = py.detach(|| self.inner.pairs(&mesh.inner, &x)).py()?;
        let ids: Vec<i64> = pairs.iter().flat_map(|p| p.vertices.map(|v| v as i64)).collect();
        let distances: Vec<f64> = pairs.iter().map(|p| p.distance).collect();
        Ok((PyArray1::from_vec(py, ids).reshape([pairs.len(), 2])?, PyArray1::from_vec(py, distances)))
    }

    /// $E$ at `positions` (N, 3).
    fn energy(&self, py: Python<'_>, mesh: &TetrahedralMesh, positions: &Bound<'_, PyAny>) -> PyResult<f64> {
        let x = mesh.read_positions("positions", positions)?;
        py.detach(|| self.inner.energy(&mesh.inner, &x)).py()
    }

    /// The forces $-\nabla E$ at `positions` (N, 3): (N, 3).
    fn forces<'py>(
        &self,
        py: Python<'py>,
        mesh: &TetrahedralMesh,
        positions: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let x = mesh.read_positions("positions", positions)?;
        let f = py.detach(|| self.inner.forces(&mesh.inner, &x)).py()?;
        positions_to_numpy(py, &f, 3)
    }

    fn __repr__(&self) -> String {
        format!(
            "VertexRepulsion(collision_distance={:?}, stiffness={:?}, max_pairs={})",
            self.inner.collision_distance, self.inner.stiffness, self.inner.max_pairs
        )
    }
}

/// Registers this file's classes and functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<VertexRepulsion>()?;
    m.add_function(wrap_pyfunction!(point_triangle_distances, m)?)?;
    Ok(())
}
