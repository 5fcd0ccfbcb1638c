//! The edge-face broad phase of the 3D intersection test: a uniform grid of the faces only,
//! queried by each edge, stopping at the first pair the caller accepts.
//!
//! Built for this one query, where the general [`crate::broad_phase::HashGrid`] on edges and
//! faces together sorts several entries per box and stores every box once per cell: here only
//! the faces are entered (a counting sort by cell, no comparison sort), each edge looks up the
//! cells its box touches, and the boxes are the exact coordinate ranges (a min/max of
//! coordinates is exact, so an edge meeting a triangle always has overlapping boxes).

use rayon::prelude::*;

/// A closed box as `[min, max]` per axis.
type Box3 = [[f64; 3]; 2];

/// The exact box of a set of points.
#[inline]
fn box_of<const N: usize>(points: [[f64; 3]; N]) -> Box3 {
    let mut b = [points[0], points[0]];
    for p in &points[1..] {
        for k in 0..3 {
            b[0][k] = b[0][k].min(p[k]);
            b[1][k] = b[1][k].max(p[k]);
        }
    }
    b
}

#[inline]
fn overlaps(a: &Box3, b: &Box3) -> bool {
    (0..3).all(|k| a[0][k] <= b[1][k] && b[0][k] <= a[1][k])
}

/// Entries keep the face id above the three "starts here" bits (see [`FaceGrid::any_pair`]).
const START_BITS: u32 = 3;

/// Faces entered in every cell of a uniform grid their box touches, sorted by cell.
pub(crate) struct FaceGrid {
    origin: [f64; 3],
    inverse_cell_size: f64,
    dims: [usize; 3],
    /// `cell_starts[c]..cell_starts[c + 1]` are cell `c`'s entries.
    cell_starts: Vec<u32>,
    /// Per entry: `face << START_BITS | starts`, bit k of `starts` set when the face's box has
    /// its lowest cell on axis k there.
    entries: Vec<u32>,
    face_boxes: Vec<Box3>,
}

impl FaceGrid {
    /// The grid of the faces at `vertices` (flat, 3D), or `None` when this grid does not fit
    /// the input (more than 2^29 faces, no faces, or a grid too large even after coarsening):
    /// the caller then uses a general broad phase.
    ///
    /// Cell side: twice the mean largest side of the face boxes, doubled while the grid would
    /// hold more than 8 cells per face or the faces would touch more than 16 cells each on
    /// average (few huge faces among small ones), so memory stays linear in the input.
    pub fn new(vertices: &[f64], faces: &[[usize; 3]]) -> Option<Self> {
        if faces.is_empty() || faces.len() >= 1 << (32 - START_BITS) {
            return None;
        }
        let point = |v: usize| [vertices[3 * v], vertices[3 * v + 1], vertices[3 * v + 2]];
        let face_boxes: Vec<Box3> = faces.par_iter().with_min_len(1024).map(|f| box_of(f.map(point))).collect();
        let domain = face_boxes.iter().fold(face_boxes[0], |d, b| {
            [std::array::from_fn(|k| d[0][k].min(b[0][k])), std::array::from_fn(|k| d[1][k].max(b[1][k]))]
        });
        let mean_side = face_boxes.iter().map(|b| (0..3).map(|k| b[1][k] - b[0][k]).fold(0.0, f64::max)).sum::<f64>()
            / face_boxes.len() as f64;
        let largest_extent = (0..3).map(|k| domain[1][k] - domain[0][k]).fold(0.0, f64::max);
        if !largest_extent.is_finite() {
            return None;
        }
        let mut cell_size = 2.0 * mean_side;
        if !(cell_size > 0.0) {
            cell_size = if largest_extent > 0.0 { largest_extent } else { 1.0 };
        }
        let max_cells = 8 * faces.len() + 1024;
        for _ in 0..64 {
            let inverse_cell_size = 1.0 / cell_size;
            let dims: [usize; 3] = std::array::from_fn(|k| {
                let cells = (domain[1][k] - domain[0][k]) * inverse_cell_size;
                if cells >= 0.0 && cells < 1e9 { cells as usize + 1 } else { usize::MAX }
            });
            let total = dims.iter().try_fold(1_usize, |t, &d| t.checked_mul(d)).filter(|&t| t <= max_cells);
            if let Some(total) = total {
                let mut grid = Self {
                    origin: domain[0],
                    inverse_cell_size,
                    dims,
                    cell_starts: Vec::new(),
                    entries: Vec::new(),
                    face_boxes: Vec::new(),
                };
                let num_entries: usize = face_boxes.iter().map(|b| grid.cell_count(b)).sum();
                if num_entries <= 16 * faces.len() + 1024 && num_entries < u32::MAX as usize {
                    grid.fill(&face_boxes, total, num_entries);
                    grid.face_boxes = face_boxes;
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
    fn cell_range(&self, b: &Box3) -> ([usize; 3], [usize; 3]) {
        (std::array::from_fn(|k| self.cell(b[0][k], k)), std::array::from_fn(|k| self.cell(b[1][k], k)))
    }

    fn cell_count(&self, b: &Box3) -> usize {
        let (low, high) = self.cell_range(b);
        (0..3).map(|k| high[k] - low[k] + 1).product()
    }

    #[inline]
    fn key(&self, c: [usize; 3]) -> usize {
        (c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]
    }

    /// Calls `visit(key, starts)` for every cell of `b`, x fastest.
    #[inline]
    fn for_each_cell(&self, b: &Box3, mut visit: impl FnMut(usize, u32)) {
        let (low, high) = self.cell_range(b);
        for z in low[2]..=high[2] {
            for y in low[1]..=high[1] {
                let row = self.key([0, y, z]);
                let yz_starts = (u32::from(y == low[1]) << 1) | (u32::from(z == low[2]) << 2);
                for x in low[0]..=high[0] {
                    visit(row + x, yz_starts | u32::from(x == low[0]));
                }
            }
        }
    }

    /// Counting sort of the faces' cell entries.
    fn fill(&mut self, face_boxes: &[Box3], num_cells: usize, num_entries: usize) {
        let mut starts = vec![0_u32; num_cells + 1];
        for b in face_boxes {
            self.for_each_cell(b, |key, _| starts[key + 1] += 1);
        }
        for c in 1..starts.len() {
            starts[c] += starts[c - 1];
        }
        let mut cursor = starts.clone();
        let mut entries = vec![0_u32; num_entries];
        for (face, b) in face_boxes.iter().enumerate() {
            self.for_each_cell(b, |key, bits| {
                entries[cursor[key] as usize] = ((face as u32) << START_BITS) | bits;
                cursor[key] += 1;
            });
        }
        self.cell_starts = starts;
        self.entries = entries;
    }

    /// Whether `accept(edge, face)` holds for some pair of an edge (its endpoints at
    /// `vertices`) and a face whose boxes overlap; each overlapping pair is offered at most
    /// once (only in the cell holding the lowest corner of the two boxes' intersection, where
    /// on every axis one of them starts), and the search stops at the first accepted pair.
    pub fn any_pair<A>(&self, vertices: &[f64], edges: &[[usize; 2]], accept: &A) -> bool
    where
        A: Fn(usize, usize) -> bool + Sync,
    {
        let point = |v: usize| [vertices[3 * v], vertices[3 * v + 1], vertices[3 * v + 2]];
        // `any` stops the other threads once one edge is accepted.
        edges.par_iter().enumerate().with_min_len(512).any(|(e, &[a, b])| {
            let edge_box = box_of([point(a), point(b)]);
            let mut hit = false;
            self.for_each_cell(&edge_box, |key, edge_starts| {
                if hit {
                    return;
                }
                let cell = &self.entries[self.cell_starts[key] as usize..self.cell_starts[key + 1] as usize];
                for &entry in cell {
                    if (entry | edge_starts) & 0b111 != 0b111 {
                        continue;
                    }
                    let face = (entry >> START_BITS) as usize;
                    if overlaps(&edge_box, &self.face_boxes[face]) && accept(e, face) {
                        hit = true;
                        return;
                    }
                }
            });
            hit
        })
    }
}
