//! The edge-face broad phase of the 3D intersection test: a uniform grid of the faces only,
//! queried by each edge, stopping at the first pair the caller accepts.
//!
//! Built for this one query, where the general [`crate::broad_phase::HashGrid`] on edges and
//! faces together sorts several entries per box and stores every box once per cell: here only
//! the faces are entered (a counting sort by cell, no comparison sort), each edge looks up the
//! cells its box touches, and the boxes are the exact coordinate ranges (a min/max of
//! coordinates is exact, so an edge meeting a triangle always has overlapping boxes).

use rayon::prelude::*;

use crate::broad_phase::{Aabb, CellGrid, START_BITS, lowest_common_cell};

/// The exact box of a set of points.
#[inline]
fn box_of<const N: usize>(points: [[f64; 3]; N]) -> Aabb<3> {
    let mut b = Aabb::from_point(points[0]);
    for p in &points[1..] {
        for k in 0..3 {
            b.min[k] = b.min[k].min(p[k]);
            b.max[k] = b.max[k].max(p[k]);
        }
    }
    b
}

/// Faces entered in every cell of a uniform grid their box touches, sorted by cell (entries
/// `face << START_BITS | starts`, one kind).
pub(crate) struct FaceGrid {
    grid: CellGrid,
    face_boxes: Vec<Aabb<3>>,
}

impl FaceGrid {
    /// The grid of the faces at `vertices` (flat, 3D), or `None` when this grid does not fit
    /// the input (more than 2^29 faces, no faces, or a grid too large even after coarsening):
    /// the caller then uses a general broad phase.
    ///
    /// Cell side: twice the mean largest side of the face boxes, coarsened as
    /// [`CellGrid::new`] says, so memory stays linear in the input.
    pub fn new(vertices: &[f64], faces: &[[usize; 3]]) -> Option<Self> {
        let point = |v: usize| [vertices[3 * v], vertices[3 * v + 1], vertices[3 * v + 2]];
        let face_boxes: Vec<Aabb<3>> = faces.par_iter().with_min_len(1024).map(|f| box_of(f.map(point))).collect();
        let grid = CellGrid::new(&[&face_boxes], 0, 2.0)?;
        Some(Self { grid, face_boxes })
    }

    /// Whether `accept(edge, face)` holds for some pair of an edge (its endpoints at
    /// `vertices`) and a face whose boxes overlap; each overlapping pair is offered at most
    /// once (only in the cell holding the lowest corner of the two boxes' intersection), and
    /// the search stops at the first accepted pair.
    pub fn any_pair<A>(&self, vertices: &[f64], edges: &[[usize; 2]], accept: &A) -> bool
    where
        A: Fn(usize, usize) -> bool + Sync,
    {
        let point = |v: usize| [vertices[3 * v], vertices[3 * v + 1], vertices[3 * v + 2]];
        // `any` stops the other threads once one edge is accepted.
        edges.par_iter().enumerate().with_min_len(512).any(|(e, &[a, b])| {
            let edge_box = box_of([point(a), point(b)]);
            let mut hit = false;
            self.grid.for_each_cell(&edge_box, |key, edge_starts| {
                if hit {
                    return;
                }
                for &entry in self.grid.cell_entries(key) {
                    if !lowest_common_cell(entry, edge_starts) {
                        continue;
                    }
                    let face = (entry >> START_BITS) as usize;
                    if edge_box.overlaps(&self.face_boxes[face]) && accept(e, face) {
                        hit = true;
                        return;
                    }
                }
            });
            hit
        })
    }
}
