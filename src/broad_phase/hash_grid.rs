//! Hash grid: every box is entered in the uniform-grid cells it touches, the entries are
//! sorted by cell, and the boxes sharing a cell are paired.

use std::ops::ControlFlow;

use rayon::prelude::*;

use super::grid::Grid;
use super::pairs::{JoinedBoxes, collect_pairs};
use super::{Aabb, BoxPairs, BroadPhase, for_each_offered};

/// A uniform grid (cell size: the mean largest side of the boxes) sorted by cell number.
#[derive(Clone, Copy, Debug, Default)]
pub struct HashGrid;

impl BroadPhase for HashGrid {
    fn overlapping_pairs<const DIM: usize, F>(&self, pairs: BoxPairs<'_, DIM>, keep: &F) -> Vec<[usize; 2]>
    where
        F: Fn(usize, usize) -> bool + Sync,
    {
        let boxes = JoinedBoxes::new(pairs);
        let num_first = boxes.first.len();
        // Entries are packed as cell number (high bits), box id, and the box's start bits in
        // the cell (low DIM bits, see `Grid::for_each_cell`) in one u64, so one integer sort
        // orders them by cell and, within a cell, by id.
        let id_bits = usize::BITS - boxes.len().leading_zeros();
        let low_bits = id_bits + DIM as u32;
        let grid = Grid::fit(boxes, 64 - low_bits);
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
        let ids: Vec<usize> =
            entries.par_iter().map(|&entry| ((entry >> DIM) & ((1 << id_bits) - 1)) as usize).collect();
        let cell_boxes: Vec<Aabb<DIM>> = ids.par_iter().map(|&id| *boxes.get(id)).collect();
        let within = matches!(pairs, BoxPairs::Within(_));
        collect_pairs(run_starts.len() - 1, 1, |run, out| {
            let range = run_starts[run]..run_starts[run + 1];
            let cell_entries = &entries[range.clone()];
            let (cell_ids, cell_boxes) = (&ids[range.clone()], &cell_boxes[range]);
            let mut report = |p: usize, q: usize| {
                let (i, j) = (cell_ids[p], cell_ids[q]);
                let pair = if within { [i, j] } else { [i, j - num_first] };
                if keep(pair[0], pair[1]) {
                    out.push(pair);
                }
            };
            // Ids ascend within a cell, so the first set's entries come first.
            let split = if within { cell_ids.len() } else { cell_ids.partition_point(|&id| id < num_first) };
            for p in 0..split {
                let second = if within { p + 1 } else { split };
                let (entry, aabb) = (cell_entries[p], &cell_boxes[p]);
                // Offered: only the cell holding the intersection's lowest corner reports a
                // pair, and the boxes overlap.
                let _ = for_each_offered(
                    second..cell_ids.len(),
                    |q| ((entry | cell_entries[q]) & all_axes == all_axes) & aabb.overlaps_branch_free(&cell_boxes[q]),
                    |q| {
                        report(p, q);
                        ControlFlow::<()>::Continue(())
                    },
                );
            }
        })
    }
}
