//! A uniform grid of 3D boxes sorted by cell, for queries that walk its cells themselves
//! (the start-state intersection test's face grid, the step size's swept grid) instead of
//! asking a broad phase for a list of pairs.

use rayon::prelude::*;

use super::Aabb;
use super::grid::counting_sort_by_slot;

/// The low bits of every entry: bit k set when the entry's box has its lowest cell on axis k
/// in the entry's cell.
pub(crate) const START_BITS: u32 = 3;

/// Boxes of one or more kinds entered in every cell of a uniform grid they touch, sorted by
/// cell; within a cell by kind, then by id.
pub(crate) struct CellGrid {
    origin: [f64; 3],
    inverse_cell_size: f64,
    dims: [usize; 3],
    /// `cell_starts[c]..cell_starts[c + 1]` are cell `c`'s entries.
    cell_starts: Vec<u32>,
    /// Per entry: `id << (kind_bits + START_BITS) | kind << START_BITS | starts`.
    entries: Vec<u32>,
}

impl CellGrid {
    /// The grid of `boxes` (one slice per kind, `kind_bits` bits to tell them apart), or
    /// `None` when it does not fit: no boxes of the first kind, too many boxes for the packed
    /// entries, or a grid too large even after coarsening.
    ///
    /// Cell side: `cell_factor` times the mean largest side of the first kind's boxes (the
    /// domain's largest extent if that is not positive), doubled while the grid would hold
    /// more than 8 cells per box or the boxes would touch more than 16 cells each on average
    /// (few huge boxes among small ones), so memory stays linear in the input.
    pub fn new(boxes: &[&[Aabb<3>]], kind_bits: u32, cell_factor: f64) -> Option<Self> {
        let total_boxes: usize = boxes.iter().map(|b| b.len()).sum();
        let sized_by = boxes.first().filter(|b| !b.is_empty())?;
        if total_boxes >= 1 << (32 - kind_bits - START_BITS) {
            return None;
        }
        let largest_side = |b: &Aabb<3>| b.extent().into_iter().fold(0.0, f64::max);
        let mut cell_size = cell_factor * sized_by.par_iter().map(largest_side).sum::<f64>() / sized_by.len() as f64;
        let all = || boxes.par_iter().flat_map(|b| b.par_iter());
        let domain = all().copied().reduce_with(|a, b| a.union(&b))?;
        let largest_extent = (0..3).map(|k| domain.max[k] - domain.min[k]).fold(0.0, f64::max);
        if !largest_extent.is_finite() {
            return None;
        }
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
                    grid.fill(boxes, kind_bits, total);
                    return Some(grid);
                }
            }
            cell_size *= 2.0;
        }
        None
    }

    /// The number of cells.
    pub fn num_cells(&self) -> usize {
        self.cell_starts.len() - 1
    }

    /// The entries of cell `key`.
    #[inline]
    pub fn cell_entries(&self, key: usize) -> &[u32] {
        &self.entries[self.cell_starts[key] as usize..self.cell_starts[key + 1] as usize]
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
    ///
    /// Two overlapping boxes share the cell holding the lowest corner of their intersection,
    /// and only there does each axis see one of them start (the cell map is monotone):
    /// offering a pair only where `starts_a | starts_b` has all three bits
    /// ([`lowest_common_cell`]) offers it exactly once.
    #[inline]
    pub fn for_each_cell(&self, b: &Aabb<3>, mut visit: impl FnMut(usize, u32)) {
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

    /// Counting sort of the entries by cell. The (cell, entry) pairs are listed in parallel
    /// in the order of the kinds and ids (rayon's collect keeps it), then placed by a stable
    /// counting sort on the cell, which keeps each cell's kinds contiguous and ids ascending.
    fn fill(&mut self, boxes: &[&[Aabb<3>]], kind_bits: u32, num_cells: usize) {
        // Box i of the concatenated kinds is box i - firsts[kind] of `kind`.
        let firsts: Vec<usize> = boxes
            .iter()
            .scan(0, |first, b| {
                let start = *first;
                *first += b.len();
                Some(start)
            })
            .collect();
        let total: usize = boxes.iter().map(|b| b.len()).sum();
        let keyed: Vec<(u32, u32)> = (0..total)
            .into_par_iter()
            .with_min_len(1024)
            .fold(Vec::new, |mut out, i| {
                let kind = firsts.partition_point(|&first| first <= i) - 1;
                let id = i - firsts[kind];
                let tag = ((id as u32) << (kind_bits + START_BITS)) | ((kind as u32) << START_BITS);
                self.for_each_cell(&boxes[kind][id], |key, bits| out.push((key as u32, tag | bits)));
                out
            })
            .flatten_iter()
            .collect();
        let mut entries = vec![0_u32; keyed.len()];
        self.cell_starts = counting_sort_by_slot(&keyed, num_cells, |k, entry| entries[k] = entry);
        self.entries = entries;
    }
}

/// Whether two entries of one cell are offered there: the cell holds the lowest corner of
/// their boxes' intersection ([`CellGrid::for_each_cell`]).
#[inline]
pub(crate) fn lowest_common_cell(p: u32, q: u32) -> bool {
    (p | q) & 0b111 == 0b111
}
