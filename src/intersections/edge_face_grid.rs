//! The edge-face broad phase of the 3D intersection test: a uniform grid of the faces only,
//! queried by each edge, stopping at the first pair the caller accepts.
//!
//! Built for this one query, where the general [`crate::broad_phase::HashGrid`] on edges and
//! faces together sorts several entries per box and stores every box once per cell: here only
//! the faces are entered (a counting sort by cell, no comparison sort), each edge looks up the
//! cells its box touches, and the boxes hold the exact coordinate ranges (a min/max of
//! coordinates is exact, so an edge meeting a triangle always has overlapping boxes).
//!
//! Nearly every face whose box an edge's box overlaps shares a vertex with the edge (on a
//! mesh without intersections, all of them), so the scan of the cells is what costs, and the
//! exact test almost never runs. Every entry a cell offers an edge is therefore tested with
//! one branch-free predicate (lowest common cell, boxes overlap, no shared vertex) on a
//! compact copy of each face's box (`f32`) and corners: the loads of several faces overlap,
//! and the one branch, on a mask of a chunk's verdicts, is almost never taken.

use std::ops::ControlFlow;

use rayon::prelude::*;

use crate::broad_phase::{Aabb, CellGrid, START_BITS, for_each_offered, lowest_common_cell};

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

/// A box rounded to `f32`, as eight lanes that make the overlap test one lane-wise
/// comparison: a face's lanes are `(min, -max, -inf, -inf)`, an edge's `(max, -min, inf,
/// inf)`, and the boxes overlap when no face lane exceeds the edge's.
///
/// Rounding to nearest is monotone (and odd), so `a <= b` implies `round(a) <= round(b)`:
/// boxes that overlap exactly still overlap rounded (coordinates beyond the `f32` range
/// become infinite, still in order). Rounded boxes may also overlap where the exact ones
/// only nearly do; the exact test decides those pairs.
#[derive(Clone, Copy, Debug)]
struct Lanes([f32; 8]);

impl Lanes {
    #[inline]
    fn face(b: &Aabb<3>) -> Self {
        let [x, y, z] = b.min.map(|c| c as f32);
        let [u, v, w] = b.max.map(|c| c as f32);
        Self([x, y, z, -u, -v, -w, f32::NEG_INFINITY, f32::NEG_INFINITY])
    }

    #[inline]
    fn edge(b: &Aabb<3>) -> Self {
        let [x, y, z] = b.max.map(|c| c as f32);
        let [u, v, w] = b.min.map(|c| c as f32);
        Self([x, y, z, -u, -v, -w, f32::INFINITY, f32::INFINITY])
    }

    /// Whether the face box `self` overlaps the edge box `edge`, without an early exit.
    #[inline]
    fn face_overlaps(&self, edge: &Self) -> bool {
        let mut outside = 0_u32;
        for (f, e) in self.0.iter().zip(&edge.0) {
            outside |= u32::from(f > e);
        }
        outside == 0
    }
}

/// What the scan tests of a face: its box and its vertex ids.
#[derive(Clone, Copy, Debug)]
#[repr(align(16))]
struct FaceData {
    bounds: Lanes,
    corners: [u32; 3],
}

/// Faces entered in every cell of a uniform grid their box touches, sorted by cell (entries
/// `face << START_BITS | starts`, one kind).
pub(crate) struct FaceGrid {
    grid: CellGrid,
    faces: Vec<FaceData>,
}

impl FaceGrid {
    /// The grid of the faces at `vertices` (flat, 3D), or `None` when this grid does not fit
    /// the input (more than 2^29 faces or 2^32 vertices, no faces, or a grid too large even
    /// after coarsening): the caller then uses a general broad phase.
    ///
    /// Cell side: twice the mean largest side of the face boxes, coarsened as
    /// [`CellGrid::new`] says, so memory stays linear in the input.
    pub fn new(vertices: &[f64], faces: &[[usize; 3]]) -> Option<Self> {
        if vertices.len() / 3 > u32::MAX as usize {
            return None;
        }
        let point = |v: usize| [vertices[3 * v], vertices[3 * v + 1], vertices[3 * v + 2]];
        let face_boxes: Vec<Aabb<3>> = faces.par_iter().with_min_len(1024).map(|f| box_of(f.map(point))).collect();
        let grid = CellGrid::new(&[&face_boxes], 0, 2.0)?;
        let faces = faces
            .par_iter()
            .zip(&face_boxes)
            .with_min_len(1024)
            // Every vertex id is below the number of vertices, which fits (checked above).
            .map(|(face, face_box)| FaceData { bounds: Lanes::face(face_box), corners: face.map(|v| v as u32) })
            .collect();
        Some(Self { grid, faces })
    }

    /// Whether `accept(edge, face)` holds for some pair of an edge (its endpoints at
    /// `vertices`) and a face with no vertex in common whose boxes overlap; each such pair
    /// is offered at most once (only in the cell holding the lowest corner of the two boxes'
    /// intersection), and the search stops at the first accepted pair.
    pub fn any_pair<A>(&self, vertices: &[f64], edges: &[[usize; 2]], accept: &A) -> bool
    where
        A: Fn(usize, usize) -> bool + Sync,
    {
        let point = |v: usize| [vertices[3 * v], vertices[3 * v + 1], vertices[3 * v + 2]];
        // `any` stops the other threads once one edge is accepted.
        edges.par_iter().enumerate().with_min_len(512).any(|(e, &[a, b])| {
            let edge_box = box_of([point(a), point(b)]);
            let bounds = Lanes::edge(&edge_box);
            let (a, b) = (a as u32, b as u32);
            let mut hit = false;
            self.grid.for_each_cell(&edge_box, |key, edge_starts| {
                if hit {
                    return;
                }
                // Offered (see `for_each_offered`): lowest common cell, the boxes in f32
                // overlap, no shared vertex; the visit is almost never made.
                let entries = self.grid.cell_entries(key);
                let offered = |k: usize| {
                    let face = &self.faces[(entries[k] >> START_BITS) as usize];
                    let shares_vertex = face.corners.iter().fold(false, |s, &v| s | (v == a) | (v == b));
                    lowest_common_cell(entries[k], edge_starts) & face.bounds.face_overlaps(&bounds) & !shares_vertex
                };
                let visited = for_each_offered(0..entries.len(), offered, |k| {
                    if accept(e, (entries[k] >> START_BITS) as usize) {
                        ControlFlow::Break(())
                    } else {
                        ControlFlow::Continue(())
                    }
                });
                hit = visited.is_break();
            });
            hit
        })
    }
}
