//! Building the candidate lists from vertex positions and the element lists.

use rayon::prelude::*;

use super::{
    Candidates, EdgeEdgeCandidate, EdgeVertexCandidate, FaceVertexCandidate, VertexVertexCandidate,
    codimensional_edges, codimensional_vertices,
};
use crate::broad_phase::{
    Aabb, BoxPairs, BroadPhase, BroadPhaseMethod, check_element_indices, edge_boxes, face_boxes, vertex_boxes,
};
use crate::error::{Error, Result};

/// The boxes of a mesh's vertices, edges and faces and the topology the candidates need.
pub(crate) struct MeshBoxes<'a, const DIM: usize> {
    pub vertex_boxes: &'a [Aabb<DIM>],
    pub edge_boxes: &'a [Aabb<DIM>],
    pub face_boxes: &'a [Aabb<DIM>],
    pub edges: &'a [[usize; 2]],
    pub faces: &'a [[usize; 3]],
    /// Vertices on no edge and no face, ascending.
    pub codimensional_vertices: &'a [usize],
    /// Edges on no face, ascending (used in 3D only).
    pub codimensional_edges: &'a [usize],
}

/// A test every candidate pair must also pass to be listed, applied in the broad phase as
/// each overlapping pair is found (so pairs it rejects are never stored). Arguments are mesh
/// ids: `(vertex, vertex)`, `(edge, vertex)`, `(edge, edge)` and `(face, vertex)`.
pub(crate) trait PairFilter: Sync {
    fn vertex_vertex(&self, vertex0: usize, vertex1: usize) -> bool;
    fn edge_vertex(&self, edge: usize, vertex: usize) -> bool;
    fn edge_edge(&self, edge0: usize, edge1: usize) -> bool;
    fn face_vertex(&self, face: usize, vertex: usize) -> bool;
}

/// Every pair passes: the candidates of IPC Toolkit's `Candidates.build`.
pub(crate) struct AllPairs;

impl PairFilter for AllPairs {
    fn vertex_vertex(&self, _: usize, _: usize) -> bool {
        true
    }
    fn edge_vertex(&self, _: usize, _: usize) -> bool {
        true
    }
    fn edge_edge(&self, _: usize, _: usize) -> bool {
        true
    }
    fn face_vertex(&self, _: usize, _: usize) -> bool {
        true
    }
}

/// The boxes of the listed elements, in list order.
fn gather<const DIM: usize>(boxes: &[Aabb<DIM>], ids: &[usize]) -> Vec<Aabb<DIM>> {
    ids.par_iter().map(|&id| boxes[id]).collect()
}

/// Fills the lists IPC Toolkit fills: in 2D edge-vertex (all edges, all vertices) and
/// vertex-vertex between codimensional vertices; in 3D edge-edge (all edges), face-vertex
/// (all faces, all vertices), edge-vertex between codimensional edges and codimensional
/// vertices, and vertex-vertex between codimensional vertices.
///
/// Elements sharing a vertex never pair; a pair is kept only if `can_collide` holds for at
/// least one (vertex of one, vertex of the other) combination, as in IPC Toolkit, and only
/// if it passes `filter`.
pub(crate) fn detect_candidates<const DIM: usize, B, C, P>(
    mesh: &MeshBoxes<'_, DIM>,
    method: &B,
    can_collide: &C,
    filter: &P,
) -> Candidates
where
    B: BroadPhase,
    C: Fn(usize, usize) -> bool + Sync,
    P: PairFilter,
{
    let (edges, faces) = (mesh.edges, mesh.faces);
    let mut candidates = Candidates::new();

    let codim_vertices = mesh.codimensional_vertices;
    if codim_vertices.len() > 1 {
        let boxes = gather(mesh.vertex_boxes, codim_vertices);
        let candidates_vv = method.sorted_overlapping_pairs(BoxPairs::Within(&boxes), &|p, q| {
            let (v0, v1) = (codim_vertices[p], codim_vertices[q]);
            can_collide(v0, v1) && filter.vertex_vertex(v0, v1)
        });
        candidates.vv = candidates_vv
            .into_iter()
            .map(|[p, q]| VertexVertexCandidate { vertex0_id: codim_vertices[p], vertex1_id: codim_vertices[q] })
            .collect();
    }

    let edge_vertex_keep = |edge_id: usize, vertex_id: usize| {
        let [a, b] = edges[edge_id];
        vertex_id != a
            && vertex_id != b
            && (can_collide(vertex_id, a) || can_collide(vertex_id, b))
            && filter.edge_vertex(edge_id, vertex_id)
    };
    if DIM == 2 {
        let pairs =
            method.sorted_overlapping_pairs(BoxPairs::Between(mesh.edge_boxes, mesh.vertex_boxes), &edge_vertex_keep);
        candidates.ev =
            pairs.into_iter().map(|[edge_id, vertex_id]| EdgeVertexCandidate { edge_id, vertex_id }).collect();
    } else {
        let codim_edges = mesh.codimensional_edges;
        if !codim_edges.is_empty() && !codim_vertices.is_empty() {
            let edge_boxes = gather(mesh.edge_boxes, codim_edges);
            let vertex_boxes = gather(mesh.vertex_boxes, codim_vertices);
            let pairs = method.sorted_overlapping_pairs(BoxPairs::Between(&edge_boxes, &vertex_boxes), &|p, q| {
                edge_vertex_keep(codim_edges[p], codim_vertices[q])
            });
            candidates.ev = pairs
                .into_iter()
                .map(|[p, q]| EdgeVertexCandidate { edge_id: codim_edges[p], vertex_id: codim_vertices[q] })
                .collect();
        }

        let pairs = method.sorted_overlapping_pairs(BoxPairs::Within(mesh.edge_boxes), &|i, j| {
            let ([a0, a1], [b0, b1]) = (edges[i], edges[j]);
            ((a0 != b0) & (a0 != b1) & (a1 != b0) & (a1 != b1))
                && (can_collide(a0, b0) || can_collide(a0, b1) || can_collide(a1, b0) || can_collide(a1, b1))
                && filter.edge_edge(i, j)
        });
        candidates.ee =
            pairs.into_iter().map(|[edge0_id, edge1_id]| EdgeEdgeCandidate { edge0_id, edge1_id }).collect();

        let pairs = method.sorted_overlapping_pairs(
            BoxPairs::Between(mesh.face_boxes, mesh.vertex_boxes),
            &|face_id, vertex_id| {
                let face: [usize; 3] = faces[face_id];
                ((face[0] != vertex_id) & (face[1] != vertex_id) & (face[2] != vertex_id))
                    && face.iter().any(|&f| can_collide(vertex_id, f))
                    && filter.face_vertex(face_id, vertex_id)
            },
        );
        candidates.fv =
            pairs.into_iter().map(|[face_id, vertex_id]| FaceVertexCandidate { face_id, vertex_id }).collect();
    }
    // The pairs become candidates in place (`into_iter().map().collect()` reuses the buffer:
    // a candidate is two ids, as a pair), not in a fresh vector whose pages would all fault.
    // Every list is now in canonical order: sorted, and symmetric pairs come as [i, j], i < j.
    candidates
}

/// The codimensional vertices and edges when the caller already has them (a
/// [`CollisionMesh`](crate::mesh::CollisionMesh) holds them), else computed from the lists.
type Codimensional<'a> = Option<(&'a [usize], &'a [usize])>;

#[allow(clippy::too_many_arguments)]
fn build<const DIM: usize, C>(
    vertices_t0: &[f64],
    vertices_t1: Option<&[f64]>,
    edges: &[[usize; 2]],
    faces: &[[usize; 3]],
    codimensional: Codimensional<'_>,
    inflation_radius: f64,
    method: BroadPhaseMethod,
    can_collide: &C,
    filter: &impl PairFilter,
) -> Result<Candidates>
where
    C: Fn(usize, usize) -> bool + Sync,
{
    // One entry into the thread pool for the boxes' and the four lists' loops.
    crate::parallel::in_thread_pool(|| {
        let vertex_boxes = vertex_boxes::<DIM>(vertices_t0, vertices_t1, inflation_radius)?;
        let num_vertices = vertex_boxes.len();
        let edge_boxes = edge_boxes(&vertex_boxes, edges)?;
        let face_boxes = if DIM == 3 {
            face_boxes(&vertex_boxes, faces)?
        } else {
            // 2D collisions involve edges and vertices only; faces are checked, not boxed.
            check_element_indices("faces", faces, num_vertices)?;
            Vec::new()
        };
        let computed;
        let (codim_vertices, codim_edges): (&[usize], &[usize]) = match codimensional {
            Some(lists) => lists,
            None => {
                let codim_edges = if DIM == 3 { codimensional_edges(num_vertices, edges, faces) } else { Vec::new() };
                computed = (codimensional_vertices(num_vertices, edges, faces), codim_edges);
                (&computed.0, &computed.1)
            }
        };
        let mesh = MeshBoxes {
            vertex_boxes: &vertex_boxes,
            edge_boxes: &edge_boxes,
            face_boxes: &face_boxes,
            edges,
            faces,
            codimensional_vertices: codim_vertices,
            codimensional_edges: codim_edges,
        };
        Ok(detect_candidates(&mesh, &method, can_collide, filter))
    })
}

impl Candidates {
    /// The candidates of a mesh given as arrays: static at `vertices_t0`, or swept from
    /// `vertices_t0` to `vertices_t1` when that is given (every box then holds the element at
    /// both times), each box inflated by `inflation_radius` on every side.
    ///
    /// `vertices_t0`/`vertices_t1` are flat row-major (x0, y0, z0, x1, ... in 3D; x0, y0, x1, ... in 2D) with `dim` in
    /// {2, 3}; `edges` and `faces` index vertices. Which lists are filled, and what never
    /// pairs, is as in IPC Toolkit's `Candidates.build` (see the field docs of
    /// [`Candidates`]); every method gives the same, sorted, lists.
    pub fn build_from_arrays(
        vertices_t0: &[f64],
        vertices_t1: Option<&[f64]>,
        dim: usize,
        edges: &[[usize; 2]],
        faces: &[[usize; 3]],
        inflation_radius: f64,
        method: BroadPhaseMethod,
    ) -> Result<Self> {
        Self::build_from_arrays_with_filter(
            vertices_t0,
            vertices_t1,
            dim,
            edges,
            faces,
            inflation_radius,
            method,
            &|_, _| true,
        )
    }

    /// [`Candidates::build_from_arrays`] keeping only pairs of elements with at least one
    /// vertex `i` of one and `j` of the other for which `can_collide(i, j)` holds (IPC
    /// Toolkit's `CollisionMesh.can_collide`).
    #[allow(clippy::too_many_arguments)]
    pub fn build_from_arrays_with_filter<C>(
        vertices_t0: &[f64],
        vertices_t1: Option<&[f64]>,
        dim: usize,
        edges: &[[usize; 2]],
        faces: &[[usize; 3]],
        inflation_radius: f64,
        method: BroadPhaseMethod,
        can_collide: &C,
    ) -> Result<Self>
    where
        C: Fn(usize, usize) -> bool + Sync,
    {
        let (v0, v1, radius) = (vertices_t0, vertices_t1, inflation_radius);
        match dim {
            2 => build::<2, C>(v0, v1, edges, faces, None, radius, method, can_collide, &AllPairs),
            3 => build::<3, C>(v0, v1, edges, faces, None, radius, method, can_collide, &AllPairs),
            _ => Err(Error::OutOfRange { name: "dim".to_owned(), reason: format!("must be 2 or 3, got {dim}") }),
        }
    }
}

impl Candidates {
    /// The candidates of `mesh` at `vertices_t0`, or swept to `vertices_t1`, every box inflated
    /// by `inflation_radius`: [`Candidates::build_from_arrays`] on the mesh's edges and faces,
    /// with the vertex arrays checked against the mesh.
    pub fn build(
        mesh: &crate::mesh::CollisionMesh,
        vertices_t0: &[f64],
        vertices_t1: Option<&[f64]>,
        inflation_radius: f64,
        method: BroadPhaseMethod,
    ) -> Result<Self> {
        mesh.check_vertices("vertices_t0", vertices_t0)?;
        if let Some(v1) = vertices_t1 {
            mesh.check_vertices("vertices_t1", v1)?;
        }
        Self::build_for_checked_mesh(mesh, vertices_t0, vertices_t1, inflation_radius, method, &AllPairs)
    }

    /// [`Candidates::build`] for vertex arrays already checked against `mesh`, keeping only
    /// the pairs that pass `filter`; uses the mesh's codimensional vertex and edge lists
    /// instead of recomputing them.
    pub(crate) fn build_for_checked_mesh(
        mesh: &crate::mesh::CollisionMesh,
        vertices_t0: &[f64],
        vertices_t1: Option<&[f64]>,
        inflation_radius: f64,
        method: BroadPhaseMethod,
        filter: &impl PairFilter,
    ) -> Result<Self> {
        let (edges, faces) = (mesh.edges(), mesh.faces());
        let always = |_: usize, _: usize| true;
        let (v0, v1, radius) = (vertices_t0, vertices_t1, inflation_radius);
        match mesh.dim() {
            2 => {
                let codimensional = Some((mesh.codim_vertices(), &[][..]));
                build::<2, _>(v0, v1, edges, faces, codimensional, radius, method, &always, filter)
            }
            _ => {
                let codimensional = Some((mesh.codim_vertices(), mesh.codim_edges()));
                build::<3, _>(v0, v1, edges, faces, codimensional, radius, method, &always, filter)
            }
        }
    }
}
