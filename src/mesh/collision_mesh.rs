//! The collision mesh: the surface that takes part in contact, with its adjacency, areas and
//! codimensional elements, and the map from a full (e.g. volumetric) mesh to it.

use std::collections::HashMap;

use crate::error::{Error, Result};

use super::adjacency::Adjacency;
use super::areas;
use super::edges::edges;
use super::plane::Plane;
use super::points::{check_indices, check_positions};
use super::tetrahedra_boundary_faces::tetrahedra_boundary_faces;

/// The vertices, edges and faces that take part in contact, in `dim` = 2 or 3 dimensions.
///
/// Built once from rest positions; everything derived from connectivity and rest positions
/// (adjacency, areas, codimensional elements, face-to-edge map) is computed at construction.
/// Positions passed later (`vertices`) are flat row-major with [`Self::ndof`] entries.
///
/// ```
/// use diffipc::mesh::{CollisionMesh, edges, generate};
///
/// let sphere = generate::icosphere(2, 1.0);
/// let mesh = CollisionMesh::new(sphere.vertices.clone(), 3, edges(&sphere.faces), sphere.faces.clone())?;
/// assert_eq!((mesh.num_vertices(), mesh.num_edges(), mesh.num_faces()), (162, 480, 320));
/// // Vertex and edge areas each split the surface area (just under the sphere's 4π).
/// let area: f64 = mesh.vertex_areas().iter().sum();
/// let edge_area: f64 = mesh.edge_areas().iter().sum();
/// assert!((area - edge_area).abs() < 1e-12 && area < 4.0 * std::f64::consts::PI && area > 12.0);
/// # Ok::<(), diffipc::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct CollisionMesh {
    dim: usize,
    rest_positions: Vec<f64>,
    edges: Vec<[usize; 2]>,
    faces: Vec<[usize; 3]>,
    faces_to_edges: Vec<[usize; 3]>,
    full_vertex_ids: Vec<usize>,
    full_num_vertices: usize,
    vertex_vertex: Adjacency,
    vertex_edge: Adjacency,
    vertex_face: Adjacency,
    edge_face: Adjacency,
    vertex_areas: Vec<f64>,
    edge_areas: Vec<f64>,
    codim_vertices: Vec<usize>,
    codim_edges: Vec<usize>,
    planes: Vec<Plane>,
}

impl CollisionMesh {
    /// A collision mesh from its own rest positions (flat row-major, `dim` in {2, 3}), edges
    /// and faces; every face's three edges must be in `edges` (use [`edges`](super::edges)).
    ///
    /// Fails on a bad `dim`, a length not divisible by `dim`, NaN or infinite positions,
    /// indices out of range, an edge or face repeating a vertex, or a face edge missing from
    /// `edges`.
    pub fn new(rest_positions: Vec<f64>, dim: usize, edges: Vec<[usize; 2]>, faces: Vec<[usize; 3]>) -> Result<Self> {
        let num_vertices = check_positions("rest_positions", &rest_positions, dim, None)?;
        Self::build(rest_positions, dim, edges, faces, (0..num_vertices).collect(), num_vertices)
    }

    /// A collision mesh of the vertices of a full mesh that `edges` and `faces` (indexed into
    /// the full mesh) refer to, in increasing full-mesh order; interior vertices are left out.
    ///
    /// [`Self::to_full_vertex_id`] maps back, [`Self::vertices`] maps full-mesh positions in.
    pub fn from_full_mesh(
        full_rest_positions: &[f64],
        dim: usize,
        edges: &[[usize; 2]],
        faces: &[[usize; 3]],
    ) -> Result<Self> {
        let full_num_vertices = check_positions("full_rest_positions", full_rest_positions, dim, None)?;
        check_indices("edges", edges, full_num_vertices)?;
        check_indices("faces", faces, full_num_vertices)?;
        let mut included = vec![false; full_num_vertices];
        for &v in edges.iter().flatten().chain(faces.iter().flatten()) {
            included[v] = true;
        }
        let full_vertex_ids: Vec<usize> = (0..full_num_vertices).filter(|&v| included[v]).collect();
        let mut collision_id = vec![usize::MAX; full_num_vertices];
        for (i, &v) in full_vertex_ids.iter().enumerate() {
            collision_id[v] = i;
        }
        let rest_positions =
            full_vertex_ids.iter().flat_map(|&v| &full_rest_positions[v * dim..(v + 1) * dim]).copied().collect();
        let edges = edges.iter().map(|e| e.map(|v| collision_id[v])).collect();
        let faces = faces.iter().map(|f| f.map(|v| collision_id[v])).collect();
        Self::build(rest_positions, dim, edges, faces, full_vertex_ids, full_num_vertices)
    }

    /// The collision mesh of a tetrahedral mesh's boundary: its outward faces
    /// ([`tetrahedra_boundary_faces`](super::tetrahedra_boundary_faces)), their edges and
    /// vertices, mapped to and from the full mesh (`full_rest_positions` flat row-major 3D).
    pub fn from_tetrahedra(full_rest_positions: &[f64], tetrahedra: &[[usize; 4]]) -> Result<Self> {
        let faces = tetrahedra_boundary_faces(full_rest_positions, tetrahedra)?;
        Self::from_full_mesh(full_rest_positions, 3, &edges(&faces), &faces)
    }

    fn build(
        rest_positions: Vec<f64>,
        dim: usize,
        edges: Vec<[usize; 2]>,
        faces: Vec<[usize; 3]>,
        full_vertex_ids: Vec<usize>,
        full_num_vertices: usize,
    ) -> Result<Self> {
        let num_vertices = rest_positions.len() / dim;
        check_indices("edges", &edges, num_vertices)?;
        check_indices("faces", &faces, num_vertices)?;
        if let Some(index) = edges.iter().position(|e| e[0] == e[1]) {
            return Err(Error::OutOfRange {
                name: "edges".into(),
                reason: format!(
                    "row {index} {:?} joins a vertex to itself; an edge needs 2 distinct vertices",
                    edges[index]
                ),
            });
        }
        if let Some(index) = faces.iter().position(|f| f[0] == f[1] || f[1] == f[2] || f[2] == f[0]) {
            return Err(Error::OutOfRange {
                name: "faces".into(),
                reason: format!("row {index} {:?} repeats a vertex; a face needs 3 distinct vertices", faces[index]),
            });
        }
        let faces_to_edges = faces_to_edges(&edges, &faces)?;

        let vertex_vertex =
            Adjacency::from_pairs(num_vertices, edges.iter().flat_map(|e| [(e[0], e[1]), (e[1], e[0])]));
        let vertex_edge =
            Adjacency::from_pairs(num_vertices, edges.iter().enumerate().flat_map(|(i, e)| [(e[0], i), (e[1], i)]));
        let vertex_face =
            Adjacency::from_pairs(num_vertices, faces.iter().enumerate().flat_map(|(i, f)| f.map(|v| (v, i))));
        let edge_face = Adjacency::from_pairs(
            edges.len(),
            faces_to_edges.iter().enumerate().flat_map(|(i, fe)| fe.map(|e| (e, i))),
        );

        let codim_vertices = (0..num_vertices)
            .filter(|&v| vertex_edge.neighbors(v).is_empty() && vertex_face.neighbors(v).is_empty())
            .collect();
        let codim_edges = (0..edges.len()).filter(|&e| edge_face.neighbors(e).is_empty()).collect();
        let vertex_areas = areas::vertex_areas(&rest_positions, dim, &edges, &faces);
        let edge_areas = areas::edge_areas(&rest_positions, dim, &edges, &faces, &faces_to_edges);

        Ok(Self {
            dim,
            rest_positions,
            edges,
            faces,
            faces_to_edges,
            full_vertex_ids,
            full_num_vertices,
            vertex_vertex,
            vertex_edge,
            vertex_face,
            edge_face,
            vertex_areas,
            edge_areas,
            codim_vertices,
            codim_edges,
            planes: Vec::new(),
        })
    }

    /// This mesh with `planes` as static obstacles (each of the mesh's dimension).
    pub fn with_planes(mut self, planes: impl IntoIterator<Item = Plane>) -> Result<Self> {
        for plane in planes {
            self.add_plane(plane)?;
        }
        Ok(self)
    }

    /// Adds a plane obstacle; fails if its dimension is not the mesh's.
    pub fn add_plane(&mut self, plane: Plane) -> Result<()> {
        if plane.dim() != self.dim {
            return Err(Error::Shape {
                name: "plane".into(),
                expected: format!("{} coordinates, the mesh's dimension", self.dim),
                got: format!("{} coordinates", plane.dim()),
            });
        }
        self.planes.push(plane);
        Ok(())
    }

    /// The plane obstacles; collision sets pair each with every vertex.
    pub fn planes(&self) -> &[Plane] {
        &self.planes
    }

    /// The dimension of the space: 2 or 3.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// The number of collision-mesh vertices.
    pub fn num_vertices(&self) -> usize {
        self.rest_positions.len() / self.dim
    }

    /// The number of degrees of freedom, `num_vertices * dim`: the length of vertex arrays
    /// and gradients.
    pub fn ndof(&self) -> usize {
        self.rest_positions.len()
    }

    /// The number of edges.
    pub fn num_edges(&self) -> usize {
        self.edges.len()
    }

    /// The number of faces.
    pub fn num_faces(&self) -> usize {
        self.faces.len()
    }

    /// The rest positions, flat row-major (`num_vertices * dim`).
    pub fn rest_positions(&self) -> &[f64] {
        &self.rest_positions
    }

    /// The edges, indexed into the collision-mesh vertices.
    pub fn edges(&self) -> &[[usize; 2]] {
        &self.edges
    }

    /// The faces, indexed into the collision-mesh vertices.
    pub fn faces(&self) -> &[[usize; 3]] {
        &self.faces
    }

    /// For each face, its three edge ids: entry `j` is the edge between corners `j` and
    /// `(j + 1) % 3`.
    pub fn faces_to_edges(&self) -> &[[usize; 3]] {
        &self.faces_to_edges
    }

    /// The number of vertices of the full mesh this mesh was built from (equal to
    /// [`Self::num_vertices`] for [`Self::new`]).
    pub fn full_num_vertices(&self) -> usize {
        self.full_num_vertices
    }

    /// The number of degrees of freedom of the full mesh, `full_num_vertices * dim`.
    pub fn full_ndof(&self) -> usize {
        self.full_num_vertices * self.dim
    }

    /// The full-mesh id of collision-mesh vertex `vertex` (panics if `vertex` is out of range).
    pub fn to_full_vertex_id(&self, vertex: usize) -> usize {
        self.full_vertex_ids[vertex]
    }

    /// The full-mesh id of every collision-mesh vertex, increasing.
    pub fn full_vertex_ids(&self) -> &[usize] {
        &self.full_vertex_ids
    }

    /// The collision-mesh positions of full-mesh positions `full_positions`
    /// ([`Self::full_ndof`] entries): the rows of the collision vertices, copied exactly.
    pub fn vertices(&self, full_positions: &[f64]) -> Result<Vec<f64>> {
        check_positions("full_positions", full_positions, self.dim, Some(self.full_num_vertices))?;
        Ok(self.select_rows(full_positions))
    }

    /// The collision-mesh displacements of full-mesh displacements (same map as
    /// [`Self::vertices`]: the mesh is a selection of full-mesh vertices).
    pub fn map_displacements(&self, full_displacements: &[f64]) -> Result<Vec<f64>> {
        check_positions("full_displacements", full_displacements, self.dim, Some(self.full_num_vertices))?;
        Ok(self.select_rows(full_displacements))
    }

    /// A collision-mesh per-dof vector (e.g. a gradient) scattered to the full mesh, zero at
    /// vertices not in the collision mesh.
    pub fn to_full_dof(&self, collision_values: &[f64]) -> Result<Vec<f64>> {
        check_positions("collision_values", collision_values, self.dim, Some(self.num_vertices()))?;
        let mut full = vec![0.0; self.full_ndof()];
        for (row, &v) in collision_values.chunks_exact(self.dim).zip(&self.full_vertex_ids) {
            full[v * self.dim..(v + 1) * self.dim].copy_from_slice(row);
        }
        Ok(full)
    }

    fn select_rows(&self, full: &[f64]) -> Vec<f64> {
        let dim = self.dim;
        self.full_vertex_ids.iter().flat_map(|&v| &full[v * dim..(v + 1) * dim]).copied().collect()
    }

    /// Fails unless `vertices` holds exactly [`Self::ndof`] finite values; `name` is the
    /// argument's name in the error.
    pub fn check_vertices(&self, name: &str, vertices: &[f64]) -> Result<()> {
        check_positions(name, vertices, self.dim, Some(self.num_vertices())).map(|_| ())
    }

    /// For each vertex, the vertices it shares an edge with.
    pub fn vertex_vertex_adjacencies(&self) -> &Adjacency {
        &self.vertex_vertex
    }

    /// For each vertex, the ids of the edges it is an endpoint of.
    pub fn vertex_edge_adjacencies(&self) -> &Adjacency {
        &self.vertex_edge
    }

    /// For each vertex, the ids of the faces it is a corner of.
    pub fn vertex_face_adjacencies(&self) -> &Adjacency {
        &self.vertex_face
    }

    /// For each edge, the ids of the faces it bounds.
    pub fn edge_face_adjacencies(&self) -> &Adjacency {
        &self.edge_face
    }

    /// The collision weight of every vertex, IPC Toolkit's barycentric areas: in 3D the sum
    /// of area/3 over the vertex's faces, for a vertex in no face the sum of length/2 over its
    /// edges (always so in 2D), and 1 for a vertex in neither.
    pub fn vertex_areas(&self) -> &[f64] {
        &self.vertex_areas
    }

    /// The collision weight of vertex `vertex` (see [`Self::vertex_areas`]).
    pub fn vertex_area(&self, vertex: usize) -> f64 {
        self.vertex_areas[vertex]
    }

    /// The collision weight of every edge, IPC Toolkit's: in 3D the sum of area/3 over the
    /// edge's faces, and its length for an edge in no face (always so in 2D).
    pub fn edge_areas(&self) -> &[f64] {
        &self.edge_areas
    }

    /// The collision weight of edge `edge` (see [`Self::edge_areas`]).
    pub fn edge_area(&self, edge: usize) -> f64 {
        self.edge_areas[edge]
    }

    /// The vertices in no edge and no face (isolated points), increasing.
    pub fn codim_vertices(&self) -> &[usize] {
        &self.codim_vertices
    }

    /// The edges in no face, increasing (in 2D without faces: every edge).
    pub fn codim_edges(&self) -> &[usize] {
        &self.codim_edges
    }

    /// Whether `vertex` is on the topological boundary: in 2D, it has fewer than two edges;
    /// in 3D, it is in no face or on an edge that bounds exactly one face.
    ///
    /// IPC Toolkit 1.6.1's `is_vertex_on_boundary` answers something else in 3D (a vertex
    /// with at most two edges); this follows the definition.
    pub fn is_vertex_on_boundary(&self, vertex: usize) -> bool {
        let vertex_edges = self.vertex_edge.neighbors(vertex);
        if self.dim == 2 {
            return vertex_edges.len() < 2;
        }
        self.vertex_face.neighbors(vertex).is_empty()
            || vertex_edges.iter().any(|&e| self.edge_face.neighbors(e).len() == 1)
    }
}

fn faces_to_edges(edges: &[[usize; 2]], faces: &[[usize; 3]]) -> Result<Vec<[usize; 3]>> {
    if faces.is_empty() {
        return Ok(Vec::new());
    }
    let key = |a: usize, b: usize| [a.min(b), a.max(b)];
    let mut edge_ids: HashMap<[usize; 2], usize> = HashMap::with_capacity(edges.len());
    for (i, e) in edges.iter().enumerate() {
        edge_ids.entry(key(e[0], e[1])).or_insert(i);
    }
    faces
        .iter()
        .enumerate()
        .map(|(f, face)| {
            let mut ids = [0; 3];
            for j in 0..3 {
                let (a, b) = (face[j], face[(j + 1) % 3]);
                ids[j] = *edge_ids.get(&key(a, b)).ok_or_else(|| Error::OutOfRange {
                    name: "edges".into(),
                    reason: format!(
                        "face {f} {face:?} has the edge [{a}, {b}], which is not in edges; build edges with mesh::edges(faces)"
                    ),
                })?;
            }
            Ok(ids)
        })
        .collect()
}
