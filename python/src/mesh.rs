//! Collision meshes, edges of a triangle mesh, mesh files and the bounding-box diagonal.

use diffipc::mesh::{self as core, Plane};
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::arrays::{indices, indices_to_numpy, positions, positions_to_numpy, positions_view};
use crate::convert::{Count, IntoPy};

/// A surface (or 2D curve) mesh on which collisions are computed: rest positions (|V| x dim,
/// dim 2 or 3), edges (|E| x 2) and faces (|F| x 3, empty in 2D), with adjacency, vertex and
/// edge areas, codimensional elements and planes (half-space obstacles).
#[pyclass(module = "diffipc", frozen)]
pub struct CollisionMesh {
    pub(crate) inner: core::CollisionMesh,
}

#[pymethods]
impl CollisionMesh {
    #[new]
    #[pyo3(signature = (rest_positions, edges = None, faces = None))]
    fn new(
        py: Python<'_>,
        rest_positions: &Bound<'_, PyAny>,
        edges: Option<&Bound<'_, PyAny>>,
        faces: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let (rest, dim) = positions("rest_positions", rest_positions, &[2, 3])?;
        let edges = edges.map(|e| indices::<2>("edges", e)).transpose()?.unwrap_or_default();
        let faces = faces.map(|f| indices::<3>("faces", f)).transpose()?.unwrap_or_default();
        let inner = py.detach(|| core::CollisionMesh::new(rest, dim, edges, faces)).py()?;
        Ok(Self { inner })
    }

    /// A collision mesh of the surface of a full mesh: only the vertices its edges and faces
    /// use are kept; `vertices(full_positions)` maps full-mesh positions onto it.
    #[staticmethod]
    #[pyo3(signature = (full_rest_positions, edges, faces))]
    fn build_from_full_mesh(
        py: Python<'_>,
        full_rest_positions: &Bound<'_, PyAny>,
        edges: &Bound<'_, PyAny>,
        faces: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let (rest, dim) = positions("full_rest_positions", full_rest_positions, &[2, 3])?;
        let edges = indices::<2>("edges", edges)?;
        let faces = indices::<3>("faces", faces)?;
        let inner = py.detach(|| core::CollisionMesh::from_full_mesh(&rest, dim, &edges, &faces)).py()?;
        Ok(Self { inner })
    }

    /// The collision mesh of the boundary of a tetrahedral mesh (faces oriented outward).
    #[staticmethod]
    fn from_tetrahedra(
        py: Python<'_>,
        rest_positions: &Bound<'_, PyAny>,
        tetrahedra: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let (rest, _) = positions("rest_positions", rest_positions, &[3])?;
        let tets = indices::<4>("tetrahedra", tetrahedra)?;
        let inner = py.detach(|| core::CollisionMesh::from_tetrahedra(&rest, &tets)).py()?;
        Ok(Self { inner })
    }

    /// Rest positions, |V| x dim.
    #[getter]
    fn rest_positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        positions_to_numpy(py, self.inner.rest_positions(), self.inner.dim())
    }

    /// Edges, |E| x 2 vertex indices.
    #[getter]
    fn edges<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i64>>> {
        indices_to_numpy(py, self.inner.edges())
    }

    /// Faces, |F| x 3 vertex indices.
    #[getter]
    fn faces<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i64>>> {
        indices_to_numpy(py, self.inner.faces())
    }

    /// For each face, the indices of its three edges (corner j to corner j+1).
    #[getter]
    fn faces_to_edges<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i64>>> {
        indices_to_numpy(py, self.inner.faces_to_edges())
    }

    /// 2 or 3.
    #[getter]
    fn dim(&self) -> usize {
        self.inner.dim()
    }

    /// Number of vertices of the collision mesh.
    #[getter]
    fn num_vertices(&self) -> usize {
        self.inner.num_vertices()
    }

    /// Number of edges.
    #[getter]
    fn num_edges(&self) -> usize {
        self.inner.num_edges()
    }

    /// Number of faces.
    #[getter]
    fn num_faces(&self) -> usize {
        self.inner.num_faces()
    }

    /// Degrees of freedom, num_vertices * dim.
    #[getter]
    fn ndof(&self) -> usize {
        self.inner.ndof()
    }

    /// Number of vertices of the full mesh it was built from.
    #[getter]
    fn full_num_vertices(&self) -> usize {
        self.inner.full_num_vertices()
    }

    /// Per-vertex areas (IPC Toolkit's rule: a third of the incident face areas in 3D, half
    /// the incident edge lengths for vertices on edges only, 1 for isolated vertices).
    #[getter]
    fn vertex_areas<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.vertex_areas())
    }

    /// Per-edge areas (a third of the incident face areas, or the length of a free edge).
    #[getter]
    fn edge_areas<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.edge_areas())
    }

    /// Vertices in no edge and no face.
    #[getter]
    fn codim_vertices<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        let v: Vec<i64> = self.inner.codim_vertices().iter().map(|&i| i as i64).collect();
        PyArray1::from_vec(py, v)
    }

    /// Edges in no face.
    #[getter]
    fn codim_edges<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        let v: Vec<i64> = self.inner.codim_edges().iter().map(|&i| i as i64).collect();
        PyArray1::from_vec(py, v)
    }

    /// The collision mesh's vertex positions from full-mesh positions.
    fn vertices<'py>(
        &self,
        py: Python<'py>,
        full_positions: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let (full, _) = positions_view("full_positions", full_positions, &[self.inner.dim()])?;
        let v = self.inner.vertices(&full).py()?;
        positions_to_numpy(py, &v, self.inner.dim())
    }

    /// The collision mesh's displacements from full-mesh displacements.
    fn map_displacements<'py>(
        &self,
        py: Python<'py>,
        full_displacements: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let (full, _) = positions_view("full_displacements", full_displacements, &[self.inner.dim()])?;
        let v = self.inner.map_displacements(&full).py()?;
        positions_to_numpy(py, &v, self.inner.dim())
    }

    /// A copy of this mesh with half-space obstacles: `planes` is a sequence of
    /// (origin, normal) pairs, each normal nonzero (normalized here).
    fn with_planes(&self, planes: Vec<(Vec<f64>, Vec<f64>)>) -> PyResult<Self> {
        let planes = planes.iter().map(|(o, n)| Plane::new(o, n)).collect::<diffipc::Result<Vec<_>>>().py()?;
        Ok(Self { inner: self.inner.clone().with_planes(planes).py()? })
    }

    /// Planes as a list of (origin, unit normal).
    #[getter]
    fn planes(&self) -> Vec<(Vec<f64>, Vec<f64>)> {
        self.inner.planes().iter().map(|p| (p.origin().to_vec(), p.normal().to_vec())).collect()
    }

    fn __repr__(&self) -> String {
        format!(
            "CollisionMesh(dim={}, num_vertices={}, num_edges={}, num_faces={}, planes={})",
            self.inner.dim(),
            self.inner.num_vertices(),
            self.inner.num_edges(),
            self.inner.num_faces(),
            self.inner.planes().len()
        )
    }

    /// Equal meshes: the same dimension, rest positions, edges, faces, planes and map to the
    /// full mesh (bit for bit).
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<CollisionMesh>().is_ok_and(|o| {
            let (a, b) = (&self.inner, &o.get().inner);
            a.dim() == b.dim()
                && a.rest_positions() == b.rest_positions()
                && a.edges() == b.edges()
                && a.faces() == b.faces()
                && a.planes() == b.planes()
                && a.full_vertex_ids() == b.full_vertex_ids()
                && a.full_num_vertices() == b.full_num_vertices()
        })
    }

    /// Pickles as `CollisionMesh._from_state(state)`: the rest positions, edges, faces,
    /// planes and the map to the full mesh.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        let this = slf.get();
        let m = &this.inner;
        let state = PyDict::new(py);
        state.set_item("rest_positions", this.rest_positions(py)?)?;
        state.set_item("edges", this.edges(py)?)?;
        state.set_item("faces", this.faces(py)?)?;
        state.set_item("planes", this.planes())?;
        state.set_item("full_vertex_ids", m.full_vertex_ids().to_vec())?;
        state.set_item("full_num_vertices", m.full_num_vertices())?;
        let args = (state,).into_pyobject(py)?;
        Ok((slf.get_type().getattr("_from_state")?, args))
    }

    /// The mesh a `__reduce__` state describes (checked as the constructors check).
    #[staticmethod]
    fn _from_state(py: Python<'_>, state: &Bound<'_, PyDict>) -> PyResult<Self> {
        let item =
            |key: &str| state.get_item(key)?.ok_or_else(|| PyValueError::new_err(format!("state: no entry {key:?}")));
        let (rest, dim) = positions("rest_positions", &item("rest_positions")?, &[2, 3])?;
        let edges = indices::<2>("edges", &item("edges")?)?;
        let faces = indices::<3>("faces", &item("faces")?)?;
        let planes: Vec<(Vec<f64>, Vec<f64>)> = item("planes")?.extract()?;
        let full_ids: Vec<usize> = item("full_vertex_ids")?.extract()?;
        let full_num: usize = item("full_num_vertices")?.extract()?;
        let num = rest.len() / dim;
        let identity = full_num == num && full_ids.iter().enumerate().all(|(i, &v)| i == v);
        let inner = if identity {
            py.detach(|| core::CollisionMesh::new(rest, dim, edges, faces)).py()?
        } else {
            // A surface of a full mesh: rebuild it from a full mesh with these vertices at
            // their full ids (the others unused), which gives the same map.
            if full_ids.len() != num || full_ids.iter().any(|&v| v >= full_num) {
                return Err(PyValueError::new_err(
                    "state: full_vertex_ids must give each vertex an id below full_num_vertices",
                ));
            }
            let mut full = vec![0.0; full_num * dim];
            for (i, &v) in full_ids.iter().enumerate() {
                full[v * dim..(v + 1) * dim].copy_from_slice(&rest[i * dim..(i + 1) * dim]);
            }
            let map = |i: usize| full_ids.get(i).copied().unwrap_or(usize::MAX);
            let edges: Vec<[usize; 2]> = edges.iter().map(|e| e.map(map)).collect();
            let faces: Vec<[usize; 3]> = faces.iter().map(|f| f.map(map)).collect();
            let mesh = py.detach(|| core::CollisionMesh::from_full_mesh(&full, dim, &edges, &faces)).py()?;
            if mesh.full_vertex_ids() != full_ids.as_slice() {
                return Err(PyValueError::new_err("state: full_vertex_ids disagree with the edges and faces"));
            }
            mesh
        };
        let planes = planes.iter().map(|(o, n)| Plane::new(o, n)).collect::<diffipc::Result<Vec<_>>>().py()?;
        let inner = if planes.is_empty() { inner } else { inner.with_planes(planes).py()? };
        Ok(Self { inner })
    }
}

/// The unique undirected edges of a triangle mesh, in IPC Toolkit's order.
#[pyfunction]
pub fn edges<'py>(py: Python<'py>, faces: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray2<i64>>> {
    let faces = indices::<3>("faces", faces)?;
    let edges = py.detach(|| core::edges(&faces));
    indices_to_numpy(py, &edges)
}

/// The length of the diagonal of the vertices' axis-aligned bounding box.
#[pyfunction]
pub fn world_bbox_diagonal_length(vertices: &Bound<'_, PyAny>) -> PyResult<f64> {
    let (v, dim) = positions_view("vertices", vertices, &[2, 3])?;
    core::world_bbox_diagonal_length(&v, dim).py()
}

/// Reads a triangle mesh from a PLY (ASCII or binary, either byte order) or OBJ file:
/// returns (vertices |V| x 3, faces |F| x 3). ValueError on a malformed file, OSError (e.g.
/// FileNotFoundError) when it cannot be read.
#[pyfunction]
pub fn read_mesh<'py>(
    py: Python<'py>,
    path: std::path::PathBuf,
) -> PyResult<(Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<i64>>)> {
    let mesh = py.detach(|| core::io::read_mesh(&path)).py()?;
    Ok((positions_to_numpy(py, &mesh.vertices, 3)?, indices_to_numpy(py, &mesh.faces)?))
}

/// Writes the triangle surface `vertices` (V, 3), `faces` (F, 3) to `path`, as PLY (binary
/// little-endian, or ASCII with `binary=False`) for a `.ply` suffix and as OBJ for `.obj`
/// (case-insensitive); positions are written exactly, so `read_mesh` gives them back bit for
/// bit. ValueError on malformed arrays or another suffix, OSError when the file cannot be
/// written.
#[pyfunction]
#[pyo3(signature = (path, vertices, faces, binary = true))]
pub fn write_surface(
    py: Python<'_>,
    path: std::path::PathBuf,
    vertices: &Bound<'_, PyAny>,
    faces: &Bound<'_, PyAny>,
    binary: bool,
) -> PyResult<()> {
    let (vertices, _) = positions("vertices", vertices, &[3])?;
    let faces = indices::<3>("faces", faces)?;
    let mesh = core::TriangleMesh { vertices, faces };
    let suffix = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let bytes = match suffix.as_deref() {
        Some("ply") => py.detach(|| core::io::format_ply(&mesh, binary)).py()?,
        Some("obj") => py.detach(|| core::io::format_obj(&mesh)).py()?.into_bytes(),
        _ => {
            return Err(PyValueError::new_err(format!("path: expected a .ply or .obj suffix, got {}", path.display())));
        }
    };
    std::fs::write(&path, bytes)
        .map_err(|e| pyo3::exceptions::PyOSError::new_err(format!("path: {}: {e}", path.display())))
}

/// A subdivided icosahedron on a sphere: (vertices |V| x 3, faces |F| x 3); 5 subdivisions
/// give 10,242 vertices, 6 give 40,962.
#[pyfunction]
#[pyo3(signature = (subdivisions, radius = 1.0))]
pub fn icosphere<'py>(
    py: Python<'py>,
    subdivisions: Count,
    radius: f64,
) -> PyResult<(Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<i64>>)> {
    let Count(subdivisions) = subdivisions;
    if subdivisions > 9 {
        return Err(pyo3::exceptions::PyValueError::new_err(format!("subdivisions: at most 9, got {subdivisions}")));
    }
    diffipc::error::check_positive("radius", radius).py()?;
    let subdivisions = subdivisions as u32; // at most 9, checked above
    let mesh = py.detach(|| core::generate::icosphere(subdivisions, radius));
    Ok((positions_to_numpy(py, &mesh.vertices, 3)?, indices_to_numpy(py, &mesh.faces)?))
}

/// A torus surface of major_segments x minor_segments vertices: (vertices, faces).
#[pyfunction]
#[pyo3(signature = (major_segments, minor_segments, major_radius = 1.0, minor_radius = 0.25))]
pub fn torus<'py>(
    py: Python<'py>,
    major_segments: Count,
    minor_segments: Count,
    major_radius: f64,
    minor_radius: f64,
) -> PyResult<(Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<i64>>)> {
    let (Count(major_segments), Count(minor_segments)) = (major_segments, minor_segments);
    if major_segments < 3 || minor_segments < 3 {
        return Err(pyo3::exceptions::PyValueError::new_err("major_segments, minor_segments: at least 3 each"));
    }
    // A cap that keeps a typo from asking for more memory than the machine has.
    const MAX_VERTICES: usize = 1 << 26;
    if major_segments.checked_mul(minor_segments).is_none_or(|n| n > MAX_VERTICES) {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "major_segments, minor_segments: at most {MAX_VERTICES} vertices in all, got {major_segments} x {minor_segments}"
        )));
    }
    diffipc::error::check_positive("major_radius", major_radius).py()?;
    diffipc::error::check_positive("minor_radius", minor_radius).py()?;
    let mesh = py.detach(|| core::generate::torus(major_segments, minor_segments, major_radius, minor_radius));
    Ok((positions_to_numpy(py, &mesh.vertices, 3)?, indices_to_numpy(py, &mesh.faces)?))
}

/// Registers this file's classes and functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<CollisionMesh>()?;
    m.add_function(wrap_pyfunction!(edges, m)?)?;
    m.add_function(wrap_pyfunction!(world_bbox_diagonal_length, m)?)?;
    m.add_function(wrap_pyfunction!(read_mesh, m)?)?;
    m.add_function(wrap_pyfunction!(write_surface, m)?)?;
    m.add_function(wrap_pyfunction!(icosphere, m)?)?;
    m.add_function(wrap_pyfunction!(torus, m)?)?;
    Ok(())
}
