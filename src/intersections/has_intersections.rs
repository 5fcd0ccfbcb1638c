//! Whether a mesh intersects itself, through the broad phase and the exact tests.

use std::sync::atomic::{AtomicBool, Ordering};

use super::edge_face_grid::FaceGrid;
use super::{edge_triangle_intersect, segment_segment_intersect};
use crate::broad_phase::{BoxPairs, BroadPhase, BroadPhaseMethod, edge_boxes, face_boxes, vertex_boxes};
use crate::error::Result;
use crate::mesh::CollisionMesh;

/// Whether `mesh` at `vertices` (flat row-major, the mesh's dimension) intersects itself: in
/// 2D two edges without a common vertex share a point; in 3D an edge meets a triangle it has
/// no vertex in common with. Pairs come from the broad phase `method` on the elements' boxes
/// (not inflated); each is decided exactly (see [`crate::intersections`]), so touching counts
/// as intersecting. Fails when `vertices` does not fit the mesh or is not finite.
///
/// The exact test runs inside the broad phase's pair filter, so no pair list is stored; once
/// one intersection is found the remaining pairs are refused at the cost of one load. In 3D
/// with the default [`BroadPhaseMethod::HashGrid`] the pairs come from a uniform grid of the
/// faces alone queried edge by edge (cheaper for this one query, and stopping at the
/// first intersection); every method gives the same answer.
pub fn has_intersections(mesh: &CollisionMesh, vertices: &[f64], method: BroadPhaseMethod) -> Result<bool> {
    mesh.check_vertices("vertices", vertices)?;
    let (edges, faces) = (mesh.edges(), mesh.faces());
    let found = AtomicBool::new(false);
    if mesh.dim() == 2 {
        let point = |v: usize| [vertices[2 * v], vertices[2 * v + 1]];
        let boxes = edge_boxes(&vertex_boxes::<2>(vertices, None, 0.0)?, edges)?;
        method.overlapping_pairs(BoxPairs::Within(&boxes), &|i, j| {
            let ([a0, a1], [b0, b1]) = (edges[i], edges[j]);
            if !found.load(Ordering::Relaxed)
                && a0 != b0
                && a0 != b1
                && a1 != b0
                && a1 != b1
                && segment_segment_intersect(&point(a0), &point(a1), &point(b0), &point(b1))
            {
                found.store(true, Ordering::Relaxed);
            }
            false
        });
        return Ok(found.load(Ordering::Relaxed));
    }
    let point = |v: usize| [vertices[3 * v], vertices[3 * v + 1], vertices[3 * v + 2]];
    let intersects = |e: usize, f: usize| {
        let ([a, b], face) = (edges[e], faces[f]);
        let [t0, t1, t2] = face;
        !face.contains(&a)
            && !face.contains(&b)
            && edge_triangle_intersect(&point(a), &point(b), &point(t0), &point(t1), &point(t2))
    };
    if method == BroadPhaseMethod::HashGrid
        && let Some(grid) = FaceGrid::new(vertices, faces)
    {
        return Ok(grid.any_pair(vertices, edges, &intersects));
    }
    let vertex_boxes = vertex_boxes::<3>(vertices, None, 0.0)?;
    let (edge_boxes, face_boxes) = (edge_boxes(&vertex_boxes, edges)?, face_boxes(&vertex_boxes, faces)?);
    method.overlapping_pairs(BoxPairs::Between(&edge_boxes, &face_boxes), &|e, f| {
        if !found.load(Ordering::Relaxed) && intersects(e, f) {
            found.store(true, Ordering::Relaxed);
        }
        false
    });
    Ok(found.load(Ordering::Relaxed))
}
