//! The uniform grid shared by the hash grid and the spatial hash.

use rayon::prelude::*;

use super::Aabb;
use super::pairs::JoinedBoxes;

/// Cell side over the mean largest side of the boxes: fewer entries per box against more
/// pair tests per cell; 2 was fastest on the folded cloths and the squashed bunny.
const CELL_SIZE_FACTOR: f64 = 2.0;

/// A uniform grid of cubic cells covering a set of boxes; cells are numbered linearly.
pub(crate) struct Grid<const DIM: usize> {
    origin: [f64; DIM],
    inverse_cell_size: f64,
    dims: [u64; DIM],
    /// The highest cell coordinate per axis, as the signed integer `cell` clamps to.
    last: [i64; DIM],
}

impl<const DIM: usize> Grid<DIM> {
    /// A grid over `boxes` whose cell size is [`CELL_SIZE_FACTOR`] times the mean over boxes of
    /// their largest side.
    ///
    /// The cell size is doubled until the number of cells fits in a `u64`, and while boxes
    /// would cover more than 32 cells each on average, so a few huge boxes among tiny ones
    /// cannot exhaust memory.
    pub fn fit(boxes: JoinedBoxes<'_, DIM>) -> Self {
        let num_boxes = boxes.len();
        let all = || boxes.first.par_iter().chain(boxes.second.par_iter());
        // The domain and the sum of the boxes' largest sides, in one pass.
        let (domain, side_sum) = all()
            .map(|aabb| (*aabb, aabb.extent().iter().copied().fold(0.0_f64, f64::max)))
            .reduce_with(|(a, sa), (b, sb)| (a.union(&b), sa + sb))
            .unwrap_or((Aabb::from_point([0.0; DIM]), 0.0));
        let extent = domain.extent();
        let largest_side = extent.iter().copied().fold(0.0_f64, f64::max);
        let mean_side = side_sum / num_boxes.max(1) as f64;
        let mut cell_size = CELL_SIZE_FACTOR * mean_side;
        if !(cell_size > 0.0 && cell_size.is_finite()) {
            cell_size = if largest_side > 0.0 && largest_side.is_finite() { largest_side } else { 1.0 };
        }
        let budget = 32 * num_boxes as u64 + 1024;
        loop {
            let grid = Self::with_cell_size(domain.min, extent, cell_size);
            let fits = grid.dims.iter().try_fold(1_u64, |total, &d| total.checked_mul(d)).is_some();
            if fits {
                let cells: u64 = all().map(|aabb| grid.cell_count(aabb)).reduce(|| 0, u64::saturating_add);
                if cells <= budget || grid.dims.iter().all(|&d| d == 1) {
                    return grid;
                }
            }
            cell_size *= 2.0;
        }
    }

    fn with_cell_size(origin: [f64; DIM], extent: [f64; DIM], cell_size: f64) -> Self {
        let inverse_cell_size = 1.0 / cell_size;
        let dims = std::array::from_fn(|axis| {
            let cells = extent[axis] * inverse_cell_size;
            if cells >= 0.0 { (cells as u64).saturating_add(1) } else { 1 }
        });
        let last = dims.map(|d: u64| i64::try_from(d - 1).unwrap_or(i64::MAX));
        Self { origin, inverse_cell_size, dims, last }
    }

    /// The number of cells.
    pub fn num_cells(&self) -> u64 {
        self.dims.iter().product()
    }

    /// The grid's lowest corner.
    pub fn origin(&self) -> [f64; DIM] {
        self.origin
    }

    /// The cell coordinate of `x` on `axis`, clamped into the grid; monotone in `x`.
    #[inline]
    fn cell(&self, x: f64, axis: usize) -> u64 {
        // Truncation is the floor for the positive values (`floor` itself is a libm call); the
        // saturating conversion to a signed integer is a few instructions, to u64 many more.
        let cell = ((x - self.origin[axis]) * self.inverse_cell_size) as i64;
        cell.clamp(0, self.last[axis]) as u64
    }

    /// The lowest and highest cell coordinates the box touches.
    #[inline]
    pub fn cell_range(&self, aabb: &Aabb<DIM>) -> ([u64; DIM], [u64; DIM]) {
        (
            std::array::from_fn(|axis| self.cell(aabb.min[axis], axis)),
            std::array::from_fn(|axis| self.cell(aabb.max[axis], axis)),
        )
    }

    /// How many cells the box touches.
    #[inline]
    pub fn cell_count(&self, aabb: &Aabb<DIM>) -> u64 {
        let (low, high) = self.cell_range(aabb);
        (0..DIM).fold(1_u64, |count, axis| count.saturating_mul(high[axis].saturating_sub(low[axis]) + 1))
    }

    /// The linear number of a cell.
    #[inline]
    pub fn key(&self, cell: [u64; DIM]) -> u64 {
        // Wrapping only matters for non-finite boxes, which callers must not pass.
        (0..DIM).rev().fold(0_u64, |key, axis| key.wrapping_mul(self.dims[axis]).wrapping_add(cell[axis]))
    }

    /// Calls `visit(key, starts)` for every cell the box touches; bit `k` of `starts` says
    /// whether the box starts (has its lowest cell) there along axis `k`.
    ///
    /// Two overlapping boxes are both entered in the cell holding the lowest corner of their
    /// intersection, and that corner's cell is where, on every axis, one of them starts
    /// (the cell map is monotone, so the cell of a maximum is the maximum of the cells):
    /// `starts_a | starts_b` has all `DIM` bits set there and in no other shared cell.
    /// Reporting a pair only there reports it exactly once, without deduplication.
    #[inline]
    pub fn for_each_cell(&self, aabb: &Aabb<DIM>, mut visit: impl FnMut(u64, u64)) {
        let (low, high) = self.cell_range(aabb);
        let mut cell = low;
        loop {
            let starts = (0..DIM).fold(0_u64, |bits, axis| bits | (((cell[axis] == low[axis]) as u64) << axis));
            visit(self.key(cell), starts);
            // Odometer increment over the DIM axes.
            let mut axis = 0;
            loop {
                if axis == DIM {
                    return;
                }
                if cell[axis] < high[axis] {
                    cell[axis] += 1;
                    break;
                }
                cell[axis] = low[axis];
                axis += 1;
            }
        }
    }
}
