//! Hash grid: boxes are sorted into the cells of a uniform grid they touch, and every query
//! box, in id order, tests the boxes of its cells, so the pairs come out sorted. Between two
//! sets the second set is in the grid and the first queries it; within one set, every box is
//! in the grid and tests the boxes after its own entry in each of its cells.

use std::ops::Range;
use std::sync::atomic::{AtomicU32, Ordering};

use rayon::prelude::*;

use super::grid::{Grid, slot_starts};
use super::pairs::{JoinedBoxes, collect_pairs_with, take_front};
use super::{Aabb, BoxPairs, BroadPhase, SweepAndPrune, mask_of_verdicts};

/// A uniform grid (cell size: twice the mean largest side of the boxes).
#[derive(Clone, Copy, Debug, Default)]
pub struct HashGrid;

impl BroadPhase for HashGrid {
    /// The pairs are sorted as found, so this is [`Self::sorted_overlapping_pairs`].
    fn overlapping_pairs<const DIM: usize, F>(&self, pairs: BoxPairs<'_, DIM>, keep: &F) -> Vec<[usize; 2]>
    where
        F: Fn(usize, usize) -> bool + Sync,
    {
        self.sorted_overlapping_pairs(pairs, keep)
    }

    fn sorted_overlapping_pairs<const DIM: usize, F>(&self, pairs: BoxPairs<'_, DIM>, keep: &F) -> Vec<[usize; 2]>
    where
        F: Fn(usize, usize) -> bool + Sync,
    {
        let (queries, targets, within) = match pairs {
            BoxPairs::Within(boxes) => (boxes, boxes, true),
            BoxPairs::Between(first, second) => (first, second, false),
        };
        let Some(cells) = SortedCells::new(JoinedBoxes::new(pairs), targets, within) else {
            return SweepAndPrune.sorted_overlapping_pairs(pairs, keep);
        };
        collect_pairs_with(
            queries.len(),
            64,
            || [[0_usize; 2]; 64],
            |i, found, out| {
                let group = out.len();
                let mut num_found = 0;
                // Within one set, only the entries after the query's own: a cell's entries ascend
                // by id, so those are the boxes of higher id.
                let mut own_entries = within.then(|| cells.entries_of(i));
                cells.for_each_offered(
                    &queries[i],
                    |key| {
                        let cell = cells.cell(key);
                        match &mut own_entries {
                            Some(own) => own.next().expect("one entry per cell the box touches") + 1..cell.end,
                            None => cell,
                        }
                    },
                    |j| {
                        // Written, then counted only if kept: most offered pairs share a vertex
                        // and are rejected, so a branch on the verdict would often mispredict.
                        let kept = queries[i].overlaps(&targets[j]) && keep(i, j);
                        found[num_found] = [i, j];
                        num_found += usize::from(kept);
                        if num_found == found.len() {
                            out.extend_from_slice(found);
                            num_found = 0;
                        }
                    },
                );
                out.extend_from_slice(&found[..num_found]);
                // One query's pairs, found cell by cell, in order of the partner.
                out[group..].sort_unstable();
            },
        )
    }
}

/// A box as `f32` lanes relative to the grid's origin.
struct Lanes<const DIM: usize> {
    lower: [f32; DIM],
    upper: [f32; DIM],
}

impl<const DIM: usize> Lanes<DIM> {
    #[inline]
    fn new(aabb: &Aabb<DIM>, origin: [f64; DIM]) -> Self {
        Self {
            lower: std::array::from_fn(|axis| lane(aabb.min[axis], origin[axis])),
            upper: std::array::from_fn(|axis| lane(aabb.max[axis], origin[axis])),
        }
    }
}

/// `x - origin` rounded to `f32`. Both roundings are monotone, so boxes overlapping in `f64`
/// overlap in these lanes too; lanes that touch where the boxes do not are discarded by the
/// exact test of the offered pairs.
#[inline(always)]
fn lane(x: f64, origin: f64) -> f32 {
    (x - origin) as f32
}

/// Slot boundaries `0 = b_0 <= b_1 <= ... <= b_n = num_slots` cutting the slots into `n` runs
/// of about as many entries each (`cell_starts` as a counting sort gives them).
fn split_by_slots(cell_starts: &[u32], n: usize) -> Vec<usize> {
    let num_slots = cell_starts.len() - 1;
    let total = u64::from(cell_starts[num_slots]);
    let n = n.max(1) as u64;
    // For t = 0 no start is below 0, so the first boundary is 0.
    let mut bounds: Vec<usize> =
        (0..n).map(|t| cell_starts.partition_point(|&start| u64::from(start) * n < t * total).min(num_slots)).collect();
    bounds.push(num_slots);
    bounds
}

/// The slot of cell `key` in [`SortedCells::cell_starts`]: the cell's number when every cell
/// has one (`occupied` is `None`), else its place among the `occupied` cells, if there.
#[inline]
fn slot_of(occupied: Option<&[u64]>, key: u64) -> Option<usize> {
    match occupied {
        Some(keys) => keys.binary_search(&key).ok(),
        None => Some(key as usize),
    }
}

/// The target boxes entered in every cell they touch, sorted by cell and, within a cell, by
/// id; per entry the id with the start bits of [`Grid::for_each_cell`], and the box as `f32`
/// lanes ([`lane`]) in one array per bound and axis, so a cell's tests read contiguous
/// memory and the compiler can test several entries at once.
struct SortedCells<const DIM: usize> {
    grid: Grid<DIM>,
    /// Where the cells' entries start: `cell_starts[c]..cell_starts[c + 1]` are the entries
    /// of the cell in slot `c` (see [`slot_of`]).
    cell_starts: Vec<u32>,
    /// `None` when every cell of the grid has a slot (its number); else the numbers of the
    /// cells some target touches, ascending, each cell's slot being its place here.
    occupied: Option<Vec<u64>>,
    /// Per entry `id << DIM | starts`: the target's id and its start bits in the cell.
    entries: Vec<u32>,
    lower: [Vec<f32>; DIM],
    upper: [Vec<f32>; DIM],
    /// When the targets are queried against themselves: target `i`'s entries, in the order
    /// [`Grid::for_each_cell`] visits its cells, are
    /// `own_entries[entries_start[i]..entries_start[i + 1]]` (atomic, as the sort's tasks each
    /// fill their own scattered entries of it).
    entries_start: Vec<u32>,
    own_entries: Vec<AtomicU32>,
}

impl<const DIM: usize> SortedCells<DIM> {
    /// The grid fitted to `boxes` (both sides) holding `targets`, recording where each
    /// target's entries are if `record_own_entries`; `None` when the ids or entry counts
    /// would not fit in `u32`.
    fn new(boxes: JoinedBoxes<'_, DIM>, targets: &[Aabb<DIM>], record_own_entries: bool) -> Option<Self> {
        if boxes.len() >= 1 << 26 {
            return None;
        }
        let grid = Grid::fit(boxes);
        // A slot for every cell when they are at most a few per box; else (the boxes fill
        // little of their bounding box, as two objects far apart) for the cells the targets
        // touch only, found by a binary search, so the cells keep their size.
        let occupied = if grid.num_cells() <= 4 * boxes.len() as u64 + 1024 {
            None
        } else {
            let mut keys: Vec<u64> = targets
                .par_iter()
                .with_min_len(256)
                .fold(Vec::new, |mut keys, aabb| {
                    grid.for_each_cell(aabb, |key, _| keys.push(key));
                    keys
                })
                .flatten_iter()
                .collect();
            keys.par_sort_unstable();
            keys.dedup();
            Some(keys)
        };
        let num_slots = match &occupied {
            Some(keys) => keys.len(),
            None => usize::try_from(grid.num_cells()).ok()?,
        };
        u32::try_from(num_slots).ok()?;
        let slot = |key: u64| slot_of(occupied.as_deref(), key).expect("a target's cell has a slot");
        // Per entry, in id order (rayon's collect keeps it): the cell's slot and the packed
        // entry. Every box touches at least one cell.
        let keyed: Vec<(u32, u32)> = targets
            .par_iter()
            .enumerate()
            .with_min_len(256)
            .fold(Vec::new, |mut keyed, (id, aabb)| {
                grid.for_each_cell(aabb, |key, bits| {
                    keyed.push((slot(key) as u32, ((id as u32) << DIM) | bits as u32))
                });
                keyed
            })
            .flatten_iter()
            .collect();
        let total = u32::try_from(keyed.len()).ok()? as usize;
        // A stable counting sort of the packed entries by slot (so each cell's ids ascend), the
        // boxes' lanes written alongside.
        let cell_starts = slot_starts(&keyed, num_slots);
        let mut entries = vec![0_u32; total];
        let mut lower: [Vec<f32>; DIM] = std::array::from_fn(|_| vec![0.0; total]);
        let mut upper: [Vec<f32>; DIM] = std::array::from_fn(|_| vec![0.0; total]);
        let (mut entries_start, mut own_entries) = (Vec::new(), Vec::new());
        if record_own_entries {
            entries_start = vec![0_u32; targets.len() + 1];
            for (index, &(_, entry)) in keyed.iter().enumerate() {
                // The last entry of a target so far ends its entries.
                entries_start[(entry >> DIM) as usize + 1] = index as u32 + 1;
            }
            own_entries = (0..total).map(|_| AtomicU32::new(0)).collect();
        }
        // One task per run of slots holding about as many entries as the others: each writes
        // its own part of the arrays, reading every keyed entry and placing those of its slots.
        let origin = grid.origin();
        let parts = split_by_slots(&cell_starts, rayon::current_num_threads().min(total / 4096 + 1));
        let mut rest_entries = entries.as_mut_slice();
        let mut rest_lower = lower.each_mut().map(|v| v.as_mut_slice());
        let mut rest_upper = upper.each_mut().map(|v| v.as_mut_slice());
        let pieces: Vec<_> = parts
            .windows(2)
            .map(|bounds| {
                let slots = bounds[0]..bounds[1];
                let len = (cell_starts[slots.end] - cell_starts[slots.start]) as usize;
                let lower = rest_lower.each_mut().map(|slice| take_front(slice, len));
                let upper = rest_upper.each_mut().map(|slice| take_front(slice, len));
                (slots, take_front(&mut rest_entries, len), lower, upper)
            })
            .collect();
        pieces.into_par_iter().for_each(|(slots, entries, lower, upper)| {
            let first = cell_starts[slots.start];
            let mut cursor = cell_starts[slots.clone()].to_vec();
            for (index, &(slot, entry)) in keyed.iter().enumerate() {
                let Some(next) = (slot as usize).checked_sub(slots.start).and_then(|c| cursor.get_mut(c)) else {
                    continue;
                };
                let k = *next;
                *next += 1;
                let local = (k - first) as usize;
                entries[local] = entry;
                let lanes = Lanes::new(&targets[(entry >> DIM) as usize], origin);
                for axis in 0..DIM {
                    lower[axis][local] = lanes.lower[axis];
                    upper[axis][local] = lanes.upper[axis];
                }
                if record_own_entries {
                    own_entries[index].store(k, Ordering::Relaxed);
                }
            }
        });
        Some(Self { grid, cell_starts, occupied, entries, lower, upper, entries_start, own_entries })
    }

    /// The entries of cell `key`.
    #[inline]
    fn cell(&self, key: u64) -> Range<usize> {
        match slot_of(self.occupied.as_deref(), key) {
            Some(c) => self.cell_starts[c] as usize..self.cell_starts[c + 1] as usize,
            None => 0..0,
        }
    }

    /// Target `i`'s entries, one per cell it touches, in the order [`Grid::for_each_cell`]
    /// visits them (recorded only when the grid was built to query its own targets).
    fn entries_of(&self, i: usize) -> impl Iterator<Item = usize> + '_ {
        let range = self.entries_start[i] as usize..self.entries_start[i + 1] as usize;
        self.own_entries[range].iter().map(|k| k.load(Ordering::Relaxed) as usize)
    }

    /// `visit(j)` for every target `j` whose entry, among `entries(key)` of each cell `key`
    /// the query touches, is offered to it ([`Self::offered`]): every overlapping pair exactly
    /// once, and a few more (boxes whose `f32` lanes touch but whose `f64` bounds do not) that
    /// the caller's exact test must discard.
    #[inline]
    fn for_each_offered(
        &self,
        query: &Aabb<DIM>,
        mut entries: impl FnMut(u64) -> Range<usize>,
        mut visit: impl FnMut(usize),
    ) {
        let lanes = Lanes::new(query, self.grid.origin());
        let all_axes = (1_u32 << DIM) - 1;
        self.grid.for_each_cell(query, |key, query_starts| {
            // Entries the pair must start in on the axes where the query does not.
            let need = all_axes & !(query_starts as u32);
            let range = entries(key);
            // A plain loop: `step_by` costs more per cell than the few chunks it yields.
            let mut start = range.start;
            while start < range.end {
                let end = (start + 64).min(range.end);
                let mut offered = self.offered(start..end, &lanes, need);
                while offered != 0 {
                    let t = offered.trailing_zeros();
                    visit((self.entries[start + t as usize] >> DIM) as usize);
                    offered &= offered - 1;
                }
                start = end;
            }
        });
    }

    /// The mask of the entries of `chunk` (at most 64) offered to the query with `lanes`:
    /// those starting in this cell on the axes of `need` (so the cell holds the lowest corner
    /// of the boxes' intersection, see [`Grid::for_each_cell`]) whose lanes overlap the
    /// query's. Every comparison is made, over slices of the chunk's length, so the loop tests
    /// several entries at once. (Telling apart here the lanes that overlap strictly, whose
    /// boxes surely overlap, took more instructions than the exact tests it saved.)
    #[inline(always)]
    fn offered(&self, chunk: Range<usize>, lanes: &Lanes<DIM>, need: u32) -> u64 {
        let starts = &self.entries[chunk.clone()];
        let lower: [&[f32]; DIM] = std::array::from_fn(|axis| &self.lower[axis][chunk.clone()]);
        let upper: [&[f32]; DIM] = std::array::from_fn(|axis| &self.upper[axis][chunk.clone()]);
        let mut offered = [0_u8; 64];
        for t in 0..starts.len() {
            let mut overlap = starts[t] & need == need;
            for axis in 0..DIM {
                let (low, high) = (lower[axis][t], upper[axis][t]);
                overlap &= (low <= lanes.upper[axis]) & (lanes.lower[axis] <= high);
            }
            offered[t] = u8::from(overlap);
        }
        mask_of_verdicts(&offered)
    }
}
