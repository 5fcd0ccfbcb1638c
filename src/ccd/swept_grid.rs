//! The step size of a 3D surface mesh with the hash-grid broad phase, without a candidate
//! list: one uniform grid of the swept edge, face and vertex boxes (a counting sort by cell),
//! whose cells run the narrow phase on each overlapping edge-edge and face-vertex pair as
//! they find it.
//!
//! The pairs are exactly those of [`crate::candidates::Candidates::build`] on the same swept,
//! inflated boxes (the boxes come from the same functions, the overlap test is
//! [`Aabb::overlaps`], and elements sharing a vertex never pair), each offered once: only in
//! the cell holding the lowest corner of the two boxes' intersection, where on every axis
//! one of them starts. The general path builds, sorts and stores those pairs before the
//! narrow phase reads them back; here the grid serves the edge-edge and the face-vertex
//! pairs at once and no pair is stored.

use std::sync::atomic::{AtomicU64, Ordering};

use nalgebra::Vector3;
use rayon::prelude::*;

use super::NarrowPhaseCcd;
use crate::broad_phase::{Aabb, edge_boxes, face_boxes, vertex_boxes};
use crate::error::{Error, Result};
use crate::mesh::CollisionMesh;

/// Entries keep the element id above two bits of its kind and three "starts here" bits.
const START_BITS: u32 = 3;
const CELL_FACTOR: f64 = 1.0;
/// Bits of an entry's kind.
const KIND_BITS: u32 = 2;
/// Kind of an edge entry; faces are 1, vertices 2 (the order of [`SweptGrid::new`]'s boxes).
const EDGE: u32 = 0;
/// Kind of a face entry.
const FACE: u32 = 1;

/// The swept boxes of the mesh's edges, faces and vertices entered in every cell of a
/// uniform grid they touch, sorted by cell (edges, then faces, then vertices within a cell).
struct SweptGrid {
    origin: [f64; 3],
    inverse_cell_size: f64,
    dims: [usize; 3],
    /// `cell_starts[c]..cell_starts[c + 1]` are cell `c`'s entries.
    cell_starts: Vec<u32>,
    /// Per entry: `id << (KIND_BITS + START_BITS) | kind << START_BITS | starts`.
    entries: Vec<u32>,
}

impl SweptGrid {
    /// The grid of `boxes` (edges, faces, vertices), or `None` when it does not fit (too many
    /// elements for the packed entries, or a grid too large even after coarsening).
    ///
    /// Cell side: twice the mean largest side of the edge boxes (as the hash grid chooses for
    /// the edge-edge pairs), doubled while the grid would hold more than 8 cells per box or
    /// the boxes would touch more than 16 cells each on average.
    fn new(boxes: [&[Aabb<3>]; 3]) -> Option<Self> {
        let total_boxes: usize = boxes.iter().map(|b| b.len()).sum();
        if boxes[0].is_empty() || total_boxes >= 1 << (32 - KIND_BITS - START_BITS) {
            return None;
        }
        let all = || boxes[0].par_iter().chain(boxes[1].par_iter()).chain(boxes[2].par_iter());
        let domain = all().copied().reduce(|| boxes[0][0], |a, b| a.union(&b));
        let largest_extent = (0..3).map(|k| domain.max[k] - domain.min[k]).fold(0.0, f64::max);
        if !largest_extent.is_finite() {
            return None;
        }
        let largest_side = |b: &Aabb<3>| (b.max[0] - b.min[0]).max(b.max[1] - b.min[1]).max(b.max[2] - b.min[2]);
        let mean_side = boxes[0].par_iter().map(largest_side).sum::<f64>() / boxes[0].len() as f64;
        let mut cell_size = CELL_FACTOR * mean_side;
        if !(cell_size > 0.0) {
            cell_size = if largest_extent > 0.0 { largest_extent } else { 1.0 };
        }
        let max_cells = 8 * total_boxes + 1024;
        for _ in 0..64 {
            let inverse_cell_size = 1.0 / cell_size;
            let dims: [usize; 3] = std::array::from_fn(|k| {
                let cells = (domain.max[k] - domain.min[k]) * inverse_cell_size;
                if cells >= 0.0 && cells < 1e9 { cells as usize + 1 } else { usize::MAX }
            });
            let total = dims.iter().try_fold(1_usize, |t, &d| t.checked_mul(d)).filter(|&t| t <= max_cells);
            if let Some(total) = total {
                let mut grid =
                    Self { origin: domain.min, inverse_cell_size, dims, cell_starts: Vec::new(), entries: Vec::new() };
                let num_entries: usize = all().map(|b| grid.cell_count(b)).sum();
                if num_entries <= 16 * total_boxes + 1024 && num_entries < u32::MAX as usize {
                    grid.fill(boxes, total);
                    return Some(grid);
                }
            }
            cell_size *= 2.0;
        }
        None
    }

    /// The cell coordinate of `x` on axis `k`, clamped into the grid; monotone in `x`.
    #[inline]
    fn cell(&self, x: f64, k: usize) -> usize {
        let c = (x - self.origin[k]) * self.inverse_cell_size;
        // Truncation is the floor for the positive values.
        if c > 0.0 { (c as usize).min(self.dims[k] - 1) } else { 0 }
    }

    #[inline]
    fn cell_range(&self, b: &Aabb<3>) -> ([usize; 3], [usize; 3]) {
        (std::array::from_fn(|k| self.cell(b.min[k], k)), std::array::from_fn(|k| self.cell(b.max[k], k)))
    }

    fn cell_count(&self, b: &Aabb<3>) -> usize {
        let (low, high) = self.cell_range(b);
        (0..3).map(|k| high[k] - low[k] + 1).product()
    }

    /// Calls `visit(key, starts)` for every cell of `b`, x fastest; bit k of `starts` says
    /// whether the box has its lowest cell on axis k there.
    #[inline]
    fn for_each_cell(&self, b: &Aabb<3>, mut visit: impl FnMut(usize, u32)) {
        let (low, high) = self.cell_range(b);
        for z in low[2]..=high[2] {
            for y in low[1]..=high[1] {
                let row = (z * self.dims[1] + y) * self.dims[0];
                let yz_starts = (u32::from(y == low[1]) << 1) | (u32::from(z == low[2]) << 2);
                for x in low[0]..=high[0] {
                    visit(row + x, yz_starts | u32::from(x == low[0]));
                }
            }
        }
    }

    /// Counting sort of the entries by cell; within a cell, kinds in the order of `boxes`
    /// and ids ascending. The (cell, entry) pairs are listed in parallel in that order (rayon's
    /// collect keeps it), then placed by a stable counting sort on the cell, which keeps the
    /// kinds of a cell contiguous for the pair loops.
    fn fill(&mut self, boxes: [&[Aabb<3>]; 3], num_cells: usize) {
        let tagged = |kind: usize| {
            boxes[kind]
                .par_iter()
                .enumerate()
                .map(move |(id, b)| (b, ((id as u32) << (KIND_BITS + START_BITS)) | ((kind as u32) << START_BITS)))
        };
        let keyed: Vec<(u32, u32)> = tagged(0)
            .chain(tagged(1))
            .chain(tagged(2))
            .with_min_len(1024)
            .fold(Vec::new, |mut out, (b, tag)| {
                self.for_each_cell(b, |key, bits| out.push((key as u32, tag | bits)));
                out
            })
            .flatten_iter()
            .collect();
        let mut starts = vec![0_u32; num_cells + 1];
        for &(key, _) in &keyed {
            starts[key as usize + 1] += 1;
        }
        for c in 1..starts.len() {
            starts[c] += starts[c - 1];
        }
        let mut cursor = starts.clone();
        let mut entries = vec![0_u32; keyed.len()];
        for (key, entry) in keyed {
            entries[cursor[key as usize] as usize] = entry;
            cursor[key as usize] += 1;
        }
        self.cell_starts = starts;
        self.entries = entries;
    }
}

#[inline]
fn kind(entry: u32) -> u32 {
    (entry >> START_BITS) & ((1 << KIND_BITS) - 1)
}

#[inline]
fn id(entry: u32) -> usize {
    (entry >> (KIND_BITS + START_BITS)) as usize
}

/// Whether two entries of one cell are offered there: the cell holds the lowest corner of
/// their boxes' intersection.
#[inline]
fn lowest_common_cell(p: u32, q: u32) -> bool {
    (p | q) & 0b111 == 0b111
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
    let Some(grid) = SweptGrid::new([&edge_boxes, &face_boxes, &vertex_boxes]) else {
        return Ok(None);
    };
    // Non-negative f64 order equals the order of their bit patterns as u64, so the earliest
    // time is kept with an atomic fetch_min on the bits.
    let earliest = AtomicU64::new(1.0_f64.to_bits());
    let report = |toi: Option<f64>| {
        if let Some(toi) = toi {
            earliest.fetch_min(toi.max(0.0).to_bits(), Ordering::Relaxed);
        }
    };
    // The mesh's rows index its vertices (checked when the mesh and the boxes were built) and
    // both arrays fit the mesh (checked by the caller), so the points are read directly, in
    // the order the candidates' `ccd` reads them.
    let point = |x: &[f64], v: usize| Vector3::new(x[3 * v], x[3 * v + 1], x[3 * v + 2]);
    let num_cells = grid.cell_starts.len() - 1;
    (0..num_cells).into_par_iter().with_min_len(64).try_for_each(|cell| {
        let entries = &grid.entries[grid.cell_starts[cell] as usize..grid.cell_starts[cell + 1] as usize];
        if entries.len() < 2 {
            return Ok(());
        }
        let faces_start = entries.partition_point(|&e| kind(e) == EDGE);
        let vertices_start = faces_start + entries[faces_start..].partition_point(|&e| kind(e) == FACE);
        let (cell_edges, cell_faces, cell_vertices) =
            (&entries[..faces_start], &entries[faces_start..vertices_start], &entries[vertices_start..]);
        for (p, &ep) in cell_edges.iter().enumerate() {
            let (i, [a0, a1]) = (id(ep), edges[id(ep)]);
            for &eq in &cell_edges[p + 1..] {
                if !lowest_common_cell(ep, eq) {
                    continue;
                }
                let (j, [b0, b1]) = (id(eq), edges[id(eq)]);
                if a0 == b0 || a0 == b1 || a1 == b0 || a1 == b1 || !edge_boxes[i].overlaps(&edge_boxes[j]) {
                    continue;
                }
                let tmax = f64::from_bits(earliest.load(Ordering::Relaxed));
                if tmax == 0.0 {
                    return Ok(());
                }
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
                )?);
            }
        }
        for &ef in cell_faces {
            let (face_id, face) = (id(ef), faces[id(ef)]);
            for &ev in cell_vertices {
                let vertex_id = id(ev);
                if !lowest_common_cell(ef, ev)
                    || face.contains(&vertex_id)
                    || !face_boxes[face_id].overlaps(&vertex_boxes[vertex_id])
                {
                    continue;
                }
                let tmax = f64::from_bits(earliest.load(Ordering::Relaxed));
                if tmax == 0.0 {
                    return Ok(());
                }
                let ([f0, f1, f2], v) = (face, vertex_id);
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
                )?);
            }
        }
        Ok::<(), Error>(())
    })?;
    Ok(Some(f64::from_bits(earliest.load(Ordering::Relaxed))))
}
