//! The step size of a 3D surface mesh with the hash-grid broad phase, without a candidate
//! list: one uniform grid of the swept edge, face and vertex boxes (a counting sort by cell),
//! whose cells run the narrow phase on each overlapping edge-edge and face-vertex pair as
//! they find it.
//!
//! The pairs are exactly those of [`crate::candidates::Candidates::build`] on the same swept,
//! inflated boxes (the boxes come from the same functions, the overlap test is
//! [`crate::broad_phase::Aabb::overlaps`], and elements sharing a vertex never pair), each
//! offered once: only in the cell holding the lowest corner of the two boxes' intersection,
//! where on every axis one of them starts. The general path builds, sorts and stores those pairs before the
//! narrow phase reads them back; here the grid serves the edge-edge and the face-vertex
//! pairs at once and no pair is stored.

use std::ops::ControlFlow;
use std::sync::atomic::{AtomicU64, Ordering};

use nalgebra::Vector3;
use rayon::prelude::*;

use super::NarrowPhaseCcd;
use crate::broad_phase::{
    CellGrid, START_BITS, edge_boxes, face_boxes, for_each_offered, lowest_common_cell, vertex_boxes,
};
use crate::error::{Error, Result};
use crate::mesh::CollisionMesh;

/// Cell side over the mean largest side of the swept edge boxes (2x gave more pair tests on
/// the two icospheres: 1909M against 1683M instructions).
const CELL_FACTOR: f64 = 1.0;
/// Bits of an entry's kind.
const KIND_BITS: u32 = 2;
/// Kind of an edge entry; faces are 1, vertices 2 (the order of the grid's boxes).
const EDGE: u32 = 0;
/// Kind of a face entry.
const FACE: u32 = 1;

#[inline]
fn kind(entry: u32) -> u32 {
    (entry >> START_BITS) & ((1 << KIND_BITS) - 1)
}

#[inline]
fn id(entry: u32) -> usize {
    (entry >> (KIND_BITS + START_BITS)) as usize
}

/// [`super::compute_collision_free_stepsize_assuming_intersection_free`] for a 3D mesh with
/// no codimensional vertices or edges and the hash-grid broad phase, on arrays already
/// checked; `None` when the grid does not fit (the caller then takes the general path).
pub(crate) fn stepsize<N: NarrowPhaseCcd>(
    mesh: &CollisionMesh,
    vertices_t0: &[f64],
    vertices_t1: &[f64],
    inflation_radius: f64,
    min_distance: f64,
    narrow_phase: &N,
) -> Result<Option<f64>> {
    let (edges, faces) = (mesh.edges(), mesh.faces());
    let vertex_boxes = vertex_boxes::<3>(vertices_t0, Some(vertices_t1), inflation_radius)?;
    let (edge_boxes, face_boxes) = (edge_boxes(&vertex_boxes, edges)?, face_boxes(&vertex_boxes, faces)?);
    // Sized by the edge boxes (the first kind).
    let Some(grid) = CellGrid::new(&[&edge_boxes, &face_boxes, &vertex_boxes], KIND_BITS, CELL_FACTOR) else {
        return Ok(None);
    };
    // Non-negative f64 order equals the order of their bit patterns as u64, so the earliest
    // time is kept with an atomic fetch_min on the bits.
    let earliest = AtomicU64::new(1.0_f64.to_bits());
    // A narrow-phase result: its time of impact kept, or its error stopping the search.
    let report = |toi: Result<Option<f64>>| match toi {
        Ok(toi) => {
            if let Some(toi) = toi {
                earliest.fetch_min(toi.max(0.0).to_bits(), Ordering::Relaxed);
            }
            ControlFlow::Continue(())
        }
        Err(error) => ControlFlow::Break(Err(error)),
    };
    // The mesh's rows index its vertices (checked when the mesh and the boxes were built) and
    // both arrays fit the mesh (checked by the caller), so the points are read directly, in
    // the order the candidates' `ccd` reads them.
    let point = |x: &[f64], v: usize| Vector3::new(x[3 * v], x[3 * v + 1], x[3 * v + 2]);
    (0..grid.num_cells()).into_par_iter().with_min_len(64).try_for_each(|cell| {
        let entries = grid.cell_entries(cell);
        if entries.len() < 2 {
            return Ok(());
        }
        let faces_start = entries.partition_point(|&e| kind(e) == EDGE);
        let vertices_start = faces_start + entries[faces_start..].partition_point(|&e| kind(e) == FACE);
        let (cell_edges, cell_faces, cell_vertices) =
            (&entries[..faces_start], &entries[faces_start..vertices_start], &entries[vertices_start..]);
        // Offered (see `for_each_offered`): lowest common cell, no shared vertex, boxes
        // overlap. A visit breaks when the step is already 0 or the narrow phase fails.
        for (p, &ep) in cell_edges.iter().enumerate() {
            let (i, [a0, a1]) = (id(ep), edges[id(ep)]);
            let offered = |q: usize| {
                let eq = cell_edges[q];
                let (j, [b0, b1]) = (id(eq), edges[id(eq)]);
                lowest_common_cell(ep, eq)
                    & (a0 != b0)
                    & (a0 != b1)
                    & (a1 != b0)
                    & (a1 != b1)
                    & edge_boxes[i].overlaps_branch_free(&edge_boxes[j])
            };
            let visited = for_each_offered(p + 1..cell_edges.len(), offered, |q| {
                let tmax = f64::from_bits(earliest.load(Ordering::Relaxed));
                if tmax == 0.0 {
                    return ControlFlow::Break(Ok(()));
                }
                let (j, [b0, b1]) = (id(cell_edges[q]), edges[id(cell_edges[q])]);
                // In the candidates' order: the smaller edge row first.
                let ([a0, a1], [b0, b1]) = if i < j { ([a0, a1], [b0, b1]) } else { ([b0, b1], [a0, a1]) };
                let (x0, x1) = (|v| point(vertices_t0, v), |v| point(vertices_t1, v));
                report(narrow_phase.edge_edge_ccd(
                    &x0(a0),
                    &x0(a1),
                    &x0(b0),
                    &x0(b1),
                    &x1(a0),
                    &x1(a1),
                    &x1(b0),
                    &x1(b1),
                    min_distance,
                    tmax,
                ))
            });
            if let ControlFlow::Break(result) = visited {
                return result;
            }
        }
        for &ef in cell_faces {
            let (face_id, face) = (id(ef), faces[id(ef)]);
            let offered = |k: usize| {
                let (ev, vertex_id) = (cell_vertices[k], id(cell_vertices[k]));
                lowest_common_cell(ef, ev)
                    & (face[0] != vertex_id)
                    & (face[1] != vertex_id)
                    & (face[2] != vertex_id)
                    & face_boxes[face_id].overlaps_branch_free(&vertex_boxes[vertex_id])
            };
            let visited = for_each_offered(0..cell_vertices.len(), offered, |k| {
                let tmax = f64::from_bits(earliest.load(Ordering::Relaxed));
                if tmax == 0.0 {
                    return ControlFlow::Break(Ok(()));
                }
                let (v, [f0, f1, f2]) = (id(cell_vertices[k]), face);
                let (x0, x1) = (|v| point(vertices_t0, v), |v| point(vertices_t1, v));
                report(narrow_phase.point_triangle_ccd(
                    &x0(v),
                    &x0(f0),
                    &x0(f1),
                    &x0(f2),
                    &x1(v),
                    &x1(f0),
                    &x1(f1),
                    &x1(f2),
                    min_distance,
                    tmax,
                ))
            });
            if let ControlFlow::Break(result) = visited {
                return result;
            }
        }
        Ok::<(), Error>(())
    })?;
    Ok(Some(f64::from_bits(earliest.load(Ordering::Relaxed))))
}
