//! Tetrahedral meshes (`diffipc.mesh.TetrahedralMesh`, torch-diffsim's names): rest geometry,
//! deformation gradients, the boundary surface, generators and mesh files.

use std::path::PathBuf;
use std::sync::OnceLock;

use diffipc::mesh::CollisionMesh as CoreCollisionMesh;
use diffipc::sim::TetMesh;
use diffipc::sim::tet_mesh::msh::{MshVersion, read_msh, write_msh};
use nalgebra::Matrix3;
use numpy::{PyArray1, PyArray2, PyArray3, PyArrayMethods};
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;

use crate::arrays::{Positions, indices, indices_to_numpy, positions, positions_to_numpy, positions_view};
use crate::convert::{Count, IntoPy};
use crate::mesh::CollisionMesh;

/// 3 x 3 matrices as a (T, 3, 3) numpy array, `out[e, i, j] = m[e][(i, j)]`.
pub fn matrices_to_numpy<'py>(py: Python<'py>, matrices: &[Matrix3<f64>]) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let flat: Vec<f64> = matrices.iter().flat_map(|m| m.transpose().as_slice().to_vec()).collect();
    PyArray1::from_vec(py, flat).reshape([matrices.len(), 3, 3])
}

fn msh_version(version: &str) -> PyResult<MshVersion> {
    match version {
        "2.2" | "2" => Ok(MshVersion::V2_2),
        "4.1" | "4" => Ok(MshVersion::V4_1),
        _ => Err(PyValueError::new_err(format!("version: expected \"2.2\" or \"4.1\", got {version:?}"))),
    }
}

/// A tetrahedral mesh with its rest geometry (torch-diffsim's `TetrahedralMesh`, with
/// validated input): `vertices` (N, 3) rest positions and `tetrahedra` (T, 4) vertex indices
/// (int32 or int64), each tetrahedron positively oriented,
/// $\det D_m > 0$ with $D_m = [X_1 - X_0, X_2 - X_0, X_3 - X_0]$.
///
/// An inverted, degenerate or repeated-vertex tetrahedron, an index out of range or a NaN
/// raises ValueError naming it; nothing invalid is simulated. The boundary surface (faces used
/// by one tetrahedron, oriented outward) is computed once and gives `collision_mesh()`.
#[pyclass(module = "diffipc.mesh", name = "TetrahedralMesh", frozen)]
pub struct TetrahedralMesh {
    pub(crate) inner: TetMesh,
    collision_mesh: OnceLock<CoreCollisionMesh>,
}

impl TetrahedralMesh {
    pub(crate) fn from_core(inner: TetMesh) -> Self {
        Self { inner, collision_mesh: OnceLock::new() }
    }

    /// The boundary's collision mesh, built on first use and kept.
    pub(crate) fn core_collision_mesh(&self) -> PyResult<&CoreCollisionMesh> {
        if let Some(mesh) = self.collision_mesh.get() {
            return Ok(mesh);
        }
        let mesh = self.inner.collision_mesh().py()?;
        Ok(self.collision_mesh.get_or_init(|| mesh))
    }

    /// Reads (N, 3) positions of this mesh's vertices named `name`, flat row-major.
    pub(crate) fn read_positions(&self, name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
        Ok(self.read_positions_view(name, obj)?.into_vec())
    }

    /// As `read_positions`, borrowing C-ordered float64 input instead of copying it.
    pub(crate) fn read_positions_view<'py>(&self, name: &str, obj: &Bound<'py, PyAny>) -> PyResult<Positions<'py>> {
        let (x, _) = positions_view(name, obj, &[3])?;
        self.inner.check_positions(name, &x).py()?;
        Ok(x)
    }
}

#[pymethods]
impl TetrahedralMesh {
    /// Pickles as the constructor call on the rest positions and tetrahedra.
    #[allow(clippy::type_complexity)]
    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<i64>>))> {
        let py = slf.py();
        let this = slf.get();
        Ok((slf.get_type().into_any(), (this.vertices(py)?, this.tetrahedra(py)?)))
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<TetrahedralMesh>().is_ok_and(|o| {
            let o = o.get();
            o.inner.rest_positions() == self.inner.rest_positions() && o.inner.tetrahedra() == self.inner.tetrahedra()
        })
    }

    #[new]
    fn new(py: Python<'_>, vertices: &Bound<'_, PyAny>, tetrahedra: &Bound<'_, PyAny>) -> PyResult<Self> {
        let (rest, _) = positions("vertices", vertices, &[3])?;
        let tets = indices::<4>("tetrahedra", tetrahedra)?;
        let inner = py.detach(|| TetMesh::new(rest, tets)).py()?;
        Ok(Self::from_core(inner))
    }

    /// The cube $[-s/2, s/2]^3$ (`size` = s) filled with `resolution`^3 cells of 6 tetrahedra:
    /// $(r+1)^3$ vertices, $6 r^3$ tetrahedra, total rest volume $s^3$ to round-off.
    /// (torch-diffsim's `resolution` counts grid points and its cube is $[0, s]^3$; here it
    /// counts cells and the cube is centred at the origin.)
    #[staticmethod]
    #[pyo3(signature = (resolution = Count(5), size = 1.0))]
    #[pyo3(text_signature = "(resolution=5, size=1.0)")]
    fn create_cube(py: Python<'_>, resolution: Count, size: f64) -> PyResult<Self> {
        let Count(resolution) = resolution;
        Ok(Self::from_core(py.detach(|| TetMesh::cube(resolution, size)).py()?))
    }

    /// The box $\prod_k [-\ell_k/2, \ell_k/2]$ (`extents` = $\ell$, three lengths) on
    /// `resolution` = (nx, ny, nz) cells, 6 tetrahedra each; vertex (i, j, k) of the grid is
    /// index $i + (n_x + 1)(j + (n_y + 1) k)$.
    #[staticmethod]
    #[pyo3(signature = (resolution = [Count(4); 3], extents = [1.0, 1.0, 1.0]))]
    #[pyo3(text_signature = "(resolution=(4, 4, 4), extents=(1.0, 1.0, 1.0))")]
    fn create_box(py: Python<'_>, resolution: [Count; 3], extents: [f64; 3]) -> PyResult<Self> {
        let resolution = resolution.map(|c| c.0);
        Ok(Self::from_core(py.detach(|| TetMesh::boxed(resolution, extents)).py()?))
    }

    /// A beam along x, $[0, \ell] \times [-t/2, t/2]^2$ (`length` = $\ell$, `thickness` = t) on
    /// `length_cells` x `cross_cells` x `cross_cells` cells; its end x = 0 is the one to clamp.
    #[staticmethod]
    #[pyo3(signature = (length_cells = Count(8), cross_cells = Count(2), length = 1.0, thickness = 0.25))]
    #[pyo3(text_signature = "(length_cells=8, cross_cells=2, length=1.0, thickness=0.25)")]
    fn create_beam(
        py: Python<'_>,
        length_cells: Count,
        cross_cells: Count,
        length: f64,
        thickness: f64,
    ) -> PyResult<Self> {
        let (Count(length_cells), Count(cross_cells)) = (length_cells, cross_cells);
        Ok(Self::from_core(py.detach(|| TetMesh::beam(length_cells, cross_cells, length, thickness)).py()?))
    }

    /// The inside of a closed (or nearly closed) triangle surface, `vertices` (V, 3) and
    /// outward `faces` (F, 3), as a voxel mesh: a regular grid of cubes with `resolution` cells
    /// along the longest side of the surface's bounding box, the cells whose centres have
    /// generalized winding number $w = \frac{1}{4\pi}\sum_f \Omega_f > 1/2$ kept (solid
    /// angles by Van Oosterom-Strackee; robust to small holes), only the largest
    /// face-connected set of them, cells added where two would touch along an edge or at a
    /// corner only (a closed 2-manifold boundary), each cell split into 6 tetrahedra as in
    /// `create_cube`. ValueError on malformed arrays, resolution < 1, or when no cell centre is
    /// inside (inward faces, an open or too thin surface).
    #[staticmethod]
    fn from_surface(
        py: Python<'_>,
        vertices: &Bound<'_, PyAny>,
        faces: &Bound<'_, PyAny>,
        resolution: Count,
    ) -> PyResult<Self> {
        let (vertices, _) = positions("vertices", vertices, &[3])?;
        let faces = indices::<3>("faces", faces)?;
        let Count(resolution) = resolution;
        Ok(Self::from_core(py.detach(|| TetMesh::from_surface(&vertices, &faces, resolution)).py()?))
    }

    /// Reads a Gmsh `.msh` file (ASCII 2.2 or 4.1; the tetrahedra of every volume entity).
    #[staticmethod]
    fn from_msh(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        // A file that cannot be opened is the core's `FileAccess` error: OSError with its errno.
        Ok(Self::from_core(py.detach(|| read_msh(&path)).py()?))
    }

    /// Same as `from_msh`.
    #[staticmethod]
    fn read_msh(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        Self::from_msh(py, path)
    }

    /// Writes the mesh as an ASCII Gmsh file of `version` "4.1" (default) or "2.2".
    #[pyo3(signature = (path, version = "4.1"))]
    fn write_msh(&self, py: Python<'_>, path: PathBuf, version: &str) -> PyResult<()> {
        let text = self.to_msh_string(py, version)?;
        std::fs::write(&path, text).map_err(|e| PyOSError::new_err(format!("path: {}: {e}", path.display())))
    }

    /// The text of an ASCII Gmsh file of `version` "4.1" (default) or "2.2".
    #[pyo3(signature = (version = "4.1"))]
    fn to_msh_string(&self, py: Python<'_>, version: &str) -> PyResult<String> {
        let version = msh_version(version)?;
        Ok(py.detach(|| write_msh(&self.inner, version)))
    }

    /// A mesh from a `meshio.Mesh`: its points and its "tetra" cells (ValueError if it has none).
    #[staticmethod]
    fn from_meshio(py: Python<'_>, mesh: &Bound<'_, PyAny>) -> PyResult<Self> {
        let points = mesh
            .getattr("points")
            .map_err(|_| PyValueError::new_err("mesh: expected a meshio.Mesh (no attribute 'points')"))?;
        let cells = mesh
            .getattr("cells_dict")
            .map_err(|_| PyValueError::new_err("mesh: expected a meshio.Mesh (no attribute 'cells_dict')"))?;
        let tetra = cells.get_item("tetra").map_err(|_| {
            PyValueError::new_err("mesh: has no \"tetra\" cells (only linear tetrahedra are simulated)")
        })?;
        Self::new(py, &points, &tetra)
    }

    /// Reads any volume mesh file: `.msh` with the Rust reader, everything else through
    /// meshio (torch-diffsim's `from_file`).
    #[staticmethod]
    fn from_file(py: Python<'_>, filename: PathBuf) -> PyResult<Self> {
        if filename.extension().is_some_and(|e| e.eq_ignore_ascii_case("msh")) {
            return Self::from_msh(py, filename);
        }
        let mesh = py.import("meshio")?.call_method1("read", (filename,))?;
        Self::from_meshio(py, &mesh)
    }

    /// The mesh as a `meshio.Mesh` with one "tetra" cell block.
    fn to_meshio<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let cells = vec![("tetra", self.tetrahedra(py)?)];
        py.import("meshio")?.getattr("Mesh")?.call1((self.vertices(py)?, cells))
    }

    /// Rest positions, (N, 3).
    #[getter]
    fn vertices<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        positions_to_numpy(py, self.inner.rest_positions(), 3)
    }

    /// Rest positions, (N, 3) (same as `vertices`).
    #[getter]
    fn rest_positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.vertices(py)
    }

    /// Tetrahedra, (T, 4) int64 vertex indices, positively oriented.
    #[getter]
    fn tetrahedra<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i64>>> {
        indices_to_numpy(py, self.inner.tetrahedra())
    }

    /// N, the number of vertices.
    #[getter]
    fn num_vertices(&self) -> usize {
        self.inner.num_vertices()
    }

    /// T, the number of tetrahedra.
    #[getter]
    fn num_elements(&self) -> usize {
        self.inner.num_elements()
    }

    /// 3 N, the length of flat position and gradient vectors.
    #[getter]
    fn ndof(&self) -> usize {
        self.inner.ndof()
    }

    /// Rest shape matrices $D_m = [X_1 - X_0, X_2 - X_0, X_3 - X_0]$ (columns), (T, 3, 3).
    #[getter]
    fn rest_shape_matrices<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray3<f64>>> {
        matrices_to_numpy(py, self.inner.rest_shape_matrices())
    }

    /// torch-diffsim's name for `rest_shape_matrices`.
    #[getter(Dm)]
    fn dm<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray3<f64>>> {
        self.rest_shape_matrices(py)
    }

    /// $D_m^{-1}$ of every tetrahedron, (T, 3, 3).
    #[getter]
    fn rest_shape_inverses<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray3<f64>>> {
        matrices_to_numpy(py, self.inner.rest_shape_inverses())
    }

    /// torch-diffsim's name for `rest_shape_inverses`.
    #[getter(Dm_inv)]
    fn dm_inv<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray3<f64>>> {
        self.rest_shape_inverses(py)
    }

    /// Rest volumes $V_e = \det(D_m)/6 > 0$ (length^3), (T,).
    #[getter]
    fn rest_volumes<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.rest_volumes())
    }

    /// torch-diffsim's name for `rest_volumes`.
    #[getter]
    fn rest_volume<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.rest_volumes(py)
    }

    /// $\sum_e V_e$.
    #[getter]
    fn total_rest_volume(&self) -> f64 {
        self.inner.total_rest_volume()
    }

    /// Lumped vertex masses, (N,): each tetrahedron's mass $\rho V_e$ split equally among its 4
    /// vertices. `density` (kg/m^3 for kg masses with lengths in m) is one positive number or
    /// one per tetrahedron.
    fn lumped_masses<'py>(&self, py: Python<'py>, density: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let masses = if let Ok(value) = density.extract::<f64>() {
            self.inner.lumped_masses(value).py()?
        } else {
            let values: Vec<f64> = density.extract().map_err(|_| {
                PyValueError::new_err("density: expected a number or a sequence of one number per tetrahedron")
            })?;
            self.inner.lumped_masses_per_element(&values).py()?
        };
        Ok(PyArray1::from_vec(py, masses))
    }

    /// The deformation gradients $F_e = D_s D_m^{-1}$, $D_s = [x_1 - x_0, x_2 - x_0, x_3 - x_0]$,
    /// at `current_vertices` (N, 3): (T, 3, 3).
    fn compute_deformation_gradient<'py>(
        &self,
        py: Python<'py>,
        current_vertices: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray3<f64>>> {
        let x = self.read_positions_view("current_vertices", current_vertices)?;
        let x = x.as_slice();
        let f = py.detach(|| self.inner.deformation_gradient(x)).py()?;
        matrices_to_numpy(py, &f)
    }

    /// Boundary triangles (F, 3) in mesh vertex ids, oriented so
    /// $(f_1 - f_0) \times (f_2 - f_0)$ points outward.
    #[getter]
    fn boundary_faces<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i64>>> {
        indices_to_numpy(py, self.inner.boundary().faces())
    }

    /// Edges of the boundary triangles (E, 2) in mesh vertex ids.
    #[getter]
    fn boundary_edges<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i64>>> {
        indices_to_numpy(py, self.inner.boundary().edges())
    }

    /// Mesh ids of the boundary vertices, increasing (S,): surface vertex i is mesh vertex
    /// `boundary_vertices[i]`, the numbering of `collision_mesh()`.
    #[getter]
    fn boundary_vertices<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        PyArray1::from_iter(py, self.inner.boundary().vertices().iter().map(|&v| v as i64))
    }

    /// For every mesh vertex its surface index (position in `boundary_vertices`), -1 for an
    /// interior vertex, (N,).
    #[getter]
    fn surface_vertex_ids<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        let boundary = self.inner.boundary();
        PyArray1::from_iter(
            py,
            (0..self.inner.num_vertices()).map(|v| boundary.surface_vertex_id(v).map_or(-1, |i| i as i64)),
        )
    }

    /// Boundary triangles in surface vertex ids (indices into `boundary_vertices`).
    #[getter]
    fn surface_faces<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i64>>> {
        indices_to_numpy(py, &self.inner.boundary().surface_faces())
    }

    /// Boundary edges in surface vertex ids (indices into `boundary_vertices`).
    #[getter]
    fn surface_edges<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i64>>> {
        indices_to_numpy(py, &self.inner.boundary().surface_edges())
    }

    /// The `CollisionMesh` of the boundary surface: its vertices are `boundary_vertices`,
    /// `collision_mesh().vertices(x)` maps (N, 3) mesh positions onto it.
    fn collision_mesh(&self) -> PyResult<CollisionMesh> {
        Ok(CollisionMesh { inner: self.core_collision_mesh()?.clone() })
    }

    fn __repr__(&self) -> String {
        format!(
            "TetrahedralMesh(num_vertices={}, num_elements={}, num_boundary_faces={}, total_rest_volume={})",
            self.inner.num_vertices(),
            self.inner.num_elements(),
            self.inner.boundary().faces().len(),
            self.inner.total_rest_volume()
        )
    }
}

/// Registers this file's classes.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<TetrahedralMesh>()?;
    Ok(())
}
