//! Hash grid: every box is entered in the uniform-grid cells it touches, the entries are
//! sorted by cell, and the boxes sharing a cell are paired.

use rayon::prelude::*;

use super::grid::Grid;
use super::pairs::{JoinedBoxes, collect_pairs};
use super::{BoxPairs, BroadPhase};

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
        let grid = Grid::fit(boxes);
        let mut entries: Vec<(u64, usize)> = (0..boxes.len())
            .into_par_iter()
            .with_min_len(256)
            .fold(Vec::new, |mut entries, id| {
                grid.for_each_cell(boxes.get(id), |key| entries.push((key, id)));
                entries
            })
            .flatten_iter()
            .collect();
        // Sorting by (cell, id) puts the first set's entries before the second's in each cell.
        entries.par_sort_unstable();
        let mut run_starts: Vec<usize> = (0..entries.len())
            .into_par_iter()
            .filter(|&k| k == 0 || entries[k].0 != entries[k - 1].0)
            .collect();
        run_starts.push(entries.len());
        let within = matches!(pairs, BoxPairs::Within(_));
        collect_pairs(run_starts.len() - 1, 1, |run, out| {
            let cell = &entries[run_starts[run]..run_starts[run + 1]];
            let key = cell[0].0;
            let report = |out: &mut Vec<[usize; 2]>, i: usize, j: usize| {
                let (a, b) = (boxes.get(i), boxes.get(j));
                if a.overlaps(b) && grid.reference_key(a, b) == key {
                    let pair = if within { [i, j] } else { [i, j - num_first] };
                    if keep(pair[0], pair[1]) {
                        out.push(pair);
                    }
                }
            };
            if within {
                for (p, &(_, i)) in cell.iter().enumerate() {
                    for &(_, j) in &cell[p + 1..] {
                        report(out, i, j);
                    }
                }
            } else {
                let split = cell.partition_point(|&(_, id)| id < num_first);
                for &(_, i) in &cell[..split] {
                    for &(_, j) in &cell[split..] {
                        report(out, i, j);
                    }
                }
            }
        })
    }
}
