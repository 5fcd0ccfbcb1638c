//! Spatial hash: the second set's boxes are entered in a hash table keyed by grid cell, and
//! each box of the first set looks up the cells it touches.

use rayon::prelude::*;

use super::grid::Grid;
use super::pairs::{JoinedBoxes, collect_pairs};
use super::{BoxPairs, BroadPhase};

/// A hashed uniform grid (same cells as [`super::HashGrid`]), queried box by box.
#[derive(Clone, Copy, Debug, Default)]
pub struct SpatialHash;

/// Fibonacci hashing of a cell number into `bits` bits.
#[inline]
fn bucket(key: u64, bits: u32) -> usize {
    (key.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> (64 - bits)) as usize
}

impl BroadPhase for SpatialHash {
    fn overlapping_pairs<const DIM: usize, F>(&self, pairs: BoxPairs<'_, DIM>, keep: &F) -> Vec<[usize; 2]>
    where
        F: Fn(usize, usize) -> bool + Sync,
    {
        let (queries, targets, within) = match pairs {
            BoxPairs::Within(boxes) => (boxes, boxes, true),
            BoxPairs::Between(first, second) => (first, second, false),
        };
        let grid = Grid::fit(JoinedBoxes::new(pairs));
        let all_axes = (1_u64 << DIM) - 1;
        // Each entry: the cell number, and the box id with its start bits in that cell (see
        // `Grid::for_each_cell`) in the low DIM bits.
        let cell_entries: Vec<(u64, usize)> = targets
            .par_iter()
            .enumerate()
            .with_min_len(256)
            .fold(Vec::new, |mut entries, (id, aabb)| {
                grid.for_each_cell(aabb, |key, starts| entries.push((key, (id << DIM) | starts as usize)));
                entries
            })
            .flatten_iter()
            .collect();
        // About two buckets per entry keeps chains short; a counting sort fills the table.
        let bits = (2 * cell_entries.len()).next_power_of_two().trailing_zeros().clamp(1, 63);
        let mut bucket_starts = vec![0_usize; (1 << bits) + 1];
        for &(key, _) in &cell_entries {
            bucket_starts[bucket(key, bits) + 1] += 1;
        }
        for b in 1..bucket_starts.len() {
            bucket_starts[b] += bucket_starts[b - 1];
        }
        let mut cursor = bucket_starts.clone();
        let mut entries = vec![(0_u64, 0_usize); cell_entries.len()];
        for &(key, packed) in &cell_entries {
            let slot = &mut cursor[bucket(key, bits)];
            entries[*slot] = (key, packed);
            *slot += 1;
        }
        collect_pairs(queries.len(), 64, |i, out| {
            let query = &queries[i];
            grid.for_each_cell(query, |key, query_starts| {
                let b = bucket(key, bits);
                for &(entry_key, packed) in &entries[bucket_starts[b]..bucket_starts[b + 1]] {
                    let j = packed >> DIM;
                    // Only the cell holding the intersection's lowest corner reports the pair.
                    let reported_here = (packed as u64 | query_starts) & all_axes == all_axes;
                    // Other cells hashed to this bucket are skipped by their key.
                    if entry_key != key || !reported_here || (within && j <= i) {
                        continue;
                    }
                    let target = &targets[j];
                    if query.overlaps(target) && keep(i, j) {
                        out.push([i, j]);
                    }
                }
            });
        })
    }
}
