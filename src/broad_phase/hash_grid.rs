//! Hash grid: every box is entered in the uniform-grid cells it touches, the entries are
//! sorted by cell, and the boxes sharing a cell are paired.

use rayon::prelude::*;

use super::grid::Grid;
use super::pairs::{JoinedBoxes, collect_pairs};
use super::{Aabb, BoxPairs, BroadPhase};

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
        // Entries are packed as cell number (high bits) and box id (low bits) in one u64, so
        // one integer sort orders them by cell and, within a cell, by id.
        let id_bits = usize::BITS - boxes.len().leading_zeros();
        let grid = Grid::fit(boxes, 64 - id_bits);
        let id_mask = (1_u64 << id_bits) - 1;
        let mut entries: Vec<u64> = (0..boxes.len())
            .into_par_iter()
            .with_min_len(256)
            .fold(Vec::new, |mut entries, id| {
                grid.for_each_cell(boxes.get(id), |key| entries.push((key << id_bits) | id as u64));
                entries
            })
            .flatten_iter()
            .collect();
        entries.par_sort_unstable();
        let mut run_starts: Vec<usize> = (0..entries.len())
            .into_par_iter()
            .filter(|&k| k == 0 || entries[k] >> id_bits != entries[k - 1] >> id_bits)
            .collect();
        run_starts.push(entries.len());
        // The boxes in entry order, so each cell's pair tests read contiguous memory.
        let ids: Vec<usize> = entries.par_iter().map(|&entry| (entry & id_mask) as usize).collect();
        let cell_boxes: Vec<Aabb<DIM>> = ids.par_iter().map(|&id| *boxes.get(id)).collect();
        let within = matches!(pairs, BoxPairs::Within(_));
        collect_pairs(run_starts.len() - 1, 1, |run, out| {
            let range = run_starts[run]..run_starts[run + 1];
            let key = entries[range.start] >> id_bits;
            let (cell_ids, cell_boxes) = (&ids[range.clone()], &cell_boxes[range]);
            let mut report = |p: usize, q: usize| {
                let (a, b) = (&cell_boxes[p], &cell_boxes[q]);
                if a.overlaps(b) && grid.reference_key(a, b) == key {
                    let (i, j) = (cell_ids[p], cell_ids[q]);
                    let pair = if within { [i, j] } else { [i, j - num_first] };
                    if keep(pair[0], pair[1]) {
                        out.push(pair);
                    }
                }
            };
            // Ids ascend within a cell, so the first set's entries come first.
            let split = if within { cell_ids.len() } else { cell_ids.partition_point(|&id| id < num_first) };
            for p in 0..split {
                let second = if within { p + 1 } else { split };
                for q in second..cell_ids.len() {
                    report(p, q);
                }
            }
        })
    }
}
