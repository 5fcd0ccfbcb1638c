//! Hash grid: boxes are sorted into the cells of a uniform grid they touch. Pairs within one
//! set are tested cell by cell; between two sets, the second set is in the grid and every
//! box of the first, in id order, tests the boxes of its cells, so those pairs come out
//! sorted.

use std::ops::{ControlFlow, Range};

use rayon::prelude::*;

use super::grid::Grid;
use super::pairs::{JoinedBoxes, collect_pairs};
use super::{
    Aabb, BoxPairs, BroadPhase, SweepAndPrune, for_each_in_masks, for_each_offered, mask_of_verdicts, sort_pairs,
};

/// A uniform grid (cell size: twice the mean largest side of the boxes).
#[derive(Clone, Copy, Debug, Default)]
pub struct HashGrid;

impl BroadPhase for HashGrid {
    fn overlapping_pairs<const DIM: usize, F>(&self, pairs: BoxPairs<'_, DIM>, keep: &F) -> Vec<[usize; 2]>
    where
        F: Fn(usize, usize) -> bool + Sync,
    {
        match pairs {
            BoxPairs::Within(boxes) => pairs_within(boxes, keep),
            BoxPairs::Between(first, second) => sorted_pairs_between(first, second, keep),
        }
    }

    fn sorted_overlapping_pairs<const DIM: usize, F>(&self, pairs: BoxPairs<'_, DIM>, keep: &F) -> Vec<[usize; 2]>
    where
        F: Fn(usize, usize) -> bool + Sync,
    {
        match pairs {
            BoxPairs::Within(boxes) => sort_pairs(pairs_within(boxes, keep), boxes.len()),
            BoxPairs::Between(first, second) => sorted_pairs_between(first, second, keep),
        }
    }
}

/// The overlapping pairs `[i, j]`, `i < j`, of `boxes` that `keep` accepts, cell by cell.
fn pairs_within<const DIM: usize, F>(boxes: &[Aabb<DIM>], keep: &F) -> Vec<[usize; 2]>
where
    F: Fn(usize, usize) -> bool + Sync,
{
    let boxes = JoinedBoxes { first: boxes, second: &[] };
    // Entries are packed as cell number (high bits), box id, and the box's start bits in
    // the cell (low DIM bits, see `Grid::for_each_cell`) in one u64, so one integer sort
    // orders them by cell and, within a cell, by id.
    let id_bits = usize::BITS - boxes.len().leading_zeros();
    let low_bits = id_bits + DIM as u32;
    let grid = Grid::fit(boxes, 1 << (64 - low_bits));
    let all_axes = (1_u64 << DIM) - 1;
    let mut entries: Vec<u64> = (0..boxes.len())
        .into_par_iter()
        .with_min_len(256)
        .fold(Vec::new, |mut entries, id| {
            grid.for_each_cell(boxes.get(id), |key, starts| {
                entries.push((key << low_bits) | ((id as u64) << DIM) | starts)
            });
            entries
        })
        .flatten_iter()
        .collect();
    entries.par_sort_unstable();
    let mut run_starts: Vec<usize> = (0..entries.len())
        .into_par_iter()
        .filter(|&k| k == 0 || entries[k] >> low_bits != entries[k - 1] >> low_bits)
        .collect();
    run_starts.push(entries.len());
    // The boxes in entry order, so each cell's pair tests read contiguous memory.
    let ids: Vec<usize> = entries.par_iter().map(|&entry| ((entry >> DIM) & ((1 << id_bits) - 1)) as usize).collect();
    let cell_boxes: Vec<Aabb<DIM>> = ids.par_iter().map(|&id| *boxes.get(id)).collect();
    collect_pairs(run_starts.len() - 1, 1, |run, out| {
        let range = run_starts[run]..run_starts[run + 1];
        let cell_entries = &entries[range.clone()];
        let (cell_ids, cell_boxes) = (&ids[range.clone()], &cell_boxes[range]);
        let mut report = |p: usize, q: usize| {
            let (i, j) = (cell_ids[p], cell_ids[q]);
            if keep(i, j) {
                out.push([i, j]);
            }
        };
        for p in 0..cell_ids.len() {
            let (entry, aabb) = (cell_entries[p], &cell_boxes[p]);
            // Offered: only the cell holding the intersection's lowest corner reports a
            // pair, and the boxes overlap.
            let _ = for_each_offered(
                p + 1..cell_ids.len(),
                |q| ((entry | cell_entries[q]) & all_axes == all_axes) & aabb.overlaps_branch_free(&cell_boxes[q]),
                |q| {
                    report(p, q);
                    ControlFlow::<()>::Continue(())
                },
            );
        }
    })
}

/// The overlapping pairs `[i, j]` of `first[i]` and `second[j]` that `keep` accepts, sorted:
/// `second` is entered in the grid, and each box of `first` in turn tests its cells' boxes.
fn sorted_pairs_between<const DIM: usize, F>(first: &[Aabb<DIM>], second: &[Aabb<DIM>], keep: &F) -> Vec<[usize; 2]>
where
    F: Fn(usize, usize) -> bool + Sync,
{
    // The packed entries hold ids and entry counts in u32.
    let Some(cells) = SortedCells::new(JoinedBoxes { first, second }, second) else {
        return SweepAndPrune.sorted_overlapping_pairs(BoxPairs::Between(first, second), keep);
    };
    let all_axes = (1_u32 << DIM) - 1;
    collect_pairs(first.len(), 64, |i, out| {
        let query = &first[i];
        let lanes = Lanes::new(query, cells.grid.origin());
        let group = out.len();
        cells.grid.for_each_cell(query, |key, query_starts| {
            // Entries the pair must start in on the axes where the query does not.
            let need = all_axes & !(query_starts as u32);
            let _ = for_each_in_masks(
                cells.cell(key as usize),
                |chunk| cells.offered(chunk, &lanes, need),
                |k| {
                    let j = cells.ids[k] as usize;
                    if query.overlaps(&second[j]) && keep(i, j) {
                        out.push([i, j]);
                    }
                    ControlFlow::<()>::Continue(())
                },
            );
        });
        // One query's pairs, found cell by cell, in order of the partner.
        out[group..].sort_unstable();
    })
}

/// A box as `f32` lanes relative to the grid's origin.
struct Lanes<const DIM: usize> {
    lower: [f32; DIM],
    upper: [f32; DIM],
}

impl<const DIM: usize> Lanes<DIM> {
    /// `aabb - origin` rounded to `f32`. Both roundings are monotone, so boxes overlapping in
    /// `f64` overlap in these lanes too: the lanes' test only discards pairs, the exact test
    /// decides.
    #[inline]
    fn new(aabb: &Aabb<DIM>, origin: [f64; DIM]) -> Self {
        Self {
            lower: std::array::from_fn(|axis| (aabb.min[axis] - origin[axis]) as f32),
            upper: std::array::from_fn(|axis| (aabb.max[axis] - origin[axis]) as f32),
        }
    }
}

/// The target boxes entered in every cell they touch, sorted by cell and, within a cell, by
/// id; per entry the id, the start bits of [`Grid::for_each_cell`] and the box as `f32`
/// lanes ([`Lanes::new`]), each in its own array so a cell's tests read contiguous
/// memory and the compiler can test several entries at once.
struct SortedCells<const DIM: usize> {
    grid: Grid<DIM>,
    /// `cell_starts[c]..cell_starts[c + 1]` are cell `c`'s entries.
    cell_starts: Vec<u32>,
    ids: Vec<u32>,
    starts: Vec<u32>,
    lower: [Vec<f32>; DIM],
    upper: [Vec<f32>; DIM],
}

impl<const DIM: usize> SortedCells<DIM> {
    /// The grid fitted to `boxes` (both sides) holding `targets`; `None` when the ids or
    /// entry counts would not fit in `u32`.
    fn new(boxes: JoinedBoxes<'_, DIM>, targets: &[Aabb<DIM>]) -> Option<Self> {
        if boxes.len() >= 1 << 26 {
            return None;
        }
        // A dense array of cell starts: at most a few cells per box.
        let grid = Grid::fit(boxes, 4 * boxes.len() as u64 + 1024);
        let num_cells = usize::try_from(grid.num_cells()).ok()?;
        let mut cell_starts = vec![0_u32; num_cells + 1];
        for aabb in targets {
            grid.for_each_cell(aabb, |key, _| cell_starts[key as usize + 1] += 1);
        }
        let mut total = 0_u64;
        for start in &mut cell_starts {
            total += u64::from(*start);
            *start = u32::try_from(total).ok()?;
        }
        // Counting sort: ids in order, so each cell's ids ascend.
        let mut cursor = cell_starts.clone();
        let total = total as usize;
        let mut ids = vec![0_u32; total];
        let mut starts = vec![0_u32; total];
        let mut lower: [Vec<f32>; DIM] = std::array::from_fn(|_| vec![0.0; total]);
        let mut upper: [Vec<f32>; DIM] = std::array::from_fn(|_| vec![0.0; total]);
        for (id, aabb) in targets.iter().enumerate() {
            let lanes = Lanes::new(aabb, grid.origin());
            grid.for_each_cell(aabb, |key, bits| {
                let slot = &mut cursor[key as usize];
                let k = *slot as usize;
                *slot += 1;
                ids[k] = id as u32;
                starts[k] = bits as u32;
                for axis in 0..DIM {
                    lower[axis][k] = lanes.lower[axis];
                    upper[axis][k] = lanes.upper[axis];
                }
            });
        }
        Some(Self { grid, cell_starts, ids, starts, lower, upper })
    }

    /// The entries of cell `key`.
    #[inline]
    fn cell(&self, key: usize) -> Range<usize> {
        self.cell_starts[key] as usize..self.cell_starts[key + 1] as usize
    }

    /// The mask of the entries of `chunk` (at most 64) offered to the query with `lanes`:
    /// those starting in this cell on the axes of `need` (so the cell holds the lowest corner
    /// of the boxes' intersection, see [`Grid::for_each_cell`]) whose lanes overlap the
    /// query's. Every comparison is made, over slices of the chunk's length, so the loop
    /// tests several entries at once.
    #[inline(always)]
    fn offered(&self, chunk: Range<usize>, lanes: &Lanes<DIM>, need: u32) -> u64 {
        let starts = &self.starts[chunk.clone()];
        let lower: [&[f32]; DIM] = std::array::from_fn(|axis| &self.lower[axis][chunk.clone()]);
        let upper: [&[f32]; DIM] = std::array::from_fn(|axis| &self.upper[axis][chunk.clone()]);
        let mut verdicts = [0_u8; 64];
        for (t, verdict) in verdicts.iter_mut().enumerate().take(starts.len()) {
            let offered = (0..DIM).fold(starts[t] & need == need, |all, axis| {
                all & (lower[axis][t] <= lanes.upper[axis]) & (lanes.lower[axis] <= upper[axis][t])
            });
            *verdict = u8::from(offered);
        }
        mask_of_verdicts(&verdicts)
    }
}
