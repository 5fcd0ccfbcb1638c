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

/// Where each slot's items start in a stable counting sort of (slot, item) pairs by slot
/// (below `num_slots`): `num_slots + 1` entries, the last being the number of pairs.
pub(crate) fn slot_starts<T>(keyed: &[(u32, T)], num_slots: usize) -> Vec<u32> {
    let mut starts = vec![0_u32; num_slots + 1];
    for &(slot, _) in keyed {
        starts[slot as usize + 1] += 1;
    }
    for c in 1..starts.len() {
        starts[c] += starts[c - 1];
    }
    starts
}

/// A stable counting sort of (slot, item) pairs by slot (below `num_slots`): calls
/// `place(position, item)` for the pairs in order, `position` being the item's place in slot
/// order, and returns [`slot_starts`].
pub(crate) fn counting_sort_by_slot<T: Copy>(
    keyed: &[(u32, T)],
    num_slots: usize,
    mut place: impl FnMut(usize, T),
) -> Vec<u32> {
    let starts = slot_starts(keyed, num_slots);
    let mut cursor = starts.clone();
    for &(slot, item) in keyed {
        let next = &mut cursor[slot as usize];
        place(*next as usize, item);
        *next += 1;
    }
    starts
}

/// The elementary symmetric polynomials of `extent` (at most 3 axes), by degree.
#[inline]
fn symmetric_polynomials<const DIM: usize>(extent: [f64; DIM]) -> [f64; 4] {
    const { assert!(DIM <= 3, "the polynomials of at most 3 extents") };
    let mut symmetric = [1.0, 0.0, 0.0, 0.0];
    for e in extent {
        for k in (1..=DIM).rev() {
            symmetric[k] += symmetric[k - 1] * e;
        }
    }
    symmetric
}

/// A bound on the cells that boxes touch, in a grid with `inverse_cell_size` s, from the sums
/// over the boxes of [`symmetric_polynomials`] of their extents: a box of extent e touches at
/// most e_k s + 2 cells on axis k, and the sum over boxes of prod_k (e_k s + 2) is
/// sum_k symmetric[k] s^k 2^(DIM - k).
fn cells_bound<const DIM: usize>(symmetric: &[f64; 4], inverse_cell_size: f64) -> f64 {
    (0..=DIM).map(|k| symmetric[k] * inverse_cell_size.powi(k as i32) * 2_f64.powi((DIM - k) as i32)).sum()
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
        // In one pass: the domain, the sum of the boxes' largest sides, and the sums over boxes
        // of the elementary symmetric polynomials of their extents (`symmetric[k]`, of degree
        // k), which bound the cells the boxes touch for any cell size (see below).
        let (domain, side_sum, symmetric) = all()
            .map(|aabb| {
                let extent = aabb.extent();
                (*aabb, extent.iter().copied().fold(0.0_f64, f64::max), symmetric_polynomials(extent))
            })
            .reduce_with(|(a, sa, pa), (b, sb, pb)| (a.union(&b), sa + sb, std::array::from_fn(|k| pa[k] + pb[k])))
            .unwrap_or((Aabb::from_point([0.0; DIM]), 0.0, [0.0; 4]));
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
                // Only when the bound of `cells_bound` is over the budget are the cells counted
                // (as `for_each_cell` finds them). The bound is used only where the cell
                // coordinates are small enough (below 2^40) for their rounding not to matter.
                let bound = cells_bound::<DIM>(&symmetric, grid.inverse_cell_size);
                let small = grid.dims.iter().all(|&d| d < 1 << 40);
                if small && bound * (1.0 + 1e-9) <= budget as f64 {
                    return grid;
                }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cells_bound_is_at_least_the_cells_the_boxes_touch() {
        // Boxes of many sizes and places (a fixed pseudo-random sequence), in grids of cells
        // from much smaller to much larger than the boxes.
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let boxes: Vec<Aabb<3>> = (0..500)
            .map(|_| {
                let min: [f64; 3] = std::array::from_fn(|_| 10.0 * next() - 5.0);
                let size = 10_f64.powf(-3.0 * next());
                Aabb::new(min, std::array::from_fn(|k| min[k] + size * next()))
            })
            .collect();
        let domain = boxes.iter().copied().reduce(|a, b| a.union(&b)).expect("boxes");
        let symmetric = boxes
            .iter()
            .map(|b| symmetric_polynomials(b.extent()))
            .fold([0.0; 4], |a, p| std::array::from_fn(|k| a[k] + p[k]));
        for cell_size in [1e-3, 7e-3, 0.05, 0.3, 2.0, 20.0] {
            let grid = Grid::with_cell_size(domain.min, domain.extent(), cell_size);
            let cells: u64 = boxes.iter().map(|b| grid.cell_count(b)).sum();
            let bound = cells_bound::<3>(&symmetric, grid.inverse_cell_size);
            assert!(cells as f64 <= bound, "cell size {cell_size}: {cells} cells, bound {bound}");
        }
    }
}
