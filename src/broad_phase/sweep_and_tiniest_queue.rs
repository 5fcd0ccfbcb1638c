//! Sweep and tiniest queue (STQ), after the GPU broad phase of Wang et al. 2021 ("A Large
//! Scale Benchmark and an Inclusion-Based Algorithm for Continuous Collision Detection"),
//! on the CPU: the boxes are sorted along one axis as in sweep and prune, but instead of one
//! sweep per box (whose lengths vary wildly), every box's sweep range is found first by
//! binary search, and the flattened stream of (box, candidate) tests is cut into equal
//! chunks, so each thread gets the same number of box tests however the boxes cluster.

use rayon::prelude::*;

use super::pairs::{JoinedBoxes, collect_pairs, overlaps_except};
use super::sweep_and_prune::{axis_of_largest_variance, sorted_along};
use super::{Aabb, BoxPairs, BroadPhase};

/// Sort and sweep with the pair tests balanced evenly over threads.
#[derive(Clone, Copy, Debug, Default)]
pub struct SweepAndTiniestQueue;

/// Box tests per parallel task: small enough to balance, large enough to amortise the task.
const TESTS_PER_TASK: usize = 4096;

/// Tests `queries[p]` against `targets[q]` for every `q` in `ranges[p]`, the ranges flattened
/// and split into equal chunks; `emit(p, q, out)` handles a pair overlapping on every axis.
fn balanced_sweep<const DIM: usize, E>(
    queries: &[Aabb<DIM>],
    targets: &[Aabb<DIM>],
    ranges: &[(usize, usize)],
    axis: usize,
    emit: E,
) -> Vec<[usize; 2]>
where
    E: Fn(usize, usize, &mut Vec<[usize; 2]>) + Sync,
{
    // offsets[p] = number of tests before query p's.
    let mut offsets = Vec::with_capacity(ranges.len() + 1);
    offsets.push(0_usize);
    for &(start, end) in ranges {
        offsets.push(offsets[offsets.len() - 1] + (end - start));
    }
    let total = offsets[ranges.len()];
    collect_pairs(total.div_ceil(TESTS_PER_TASK), 1, |task, out| {
        let begin = task * TESTS_PER_TASK;
        let finish = (begin + TESTS_PER_TASK).min(total);
        let mut p = offsets.partition_point(|&offset| offset <= begin) - 1;
        let mut q = ranges[p].0 + (begin - offsets[p]);
        for _ in begin..finish {
            while q >= ranges[p].1 {
                p += 1;
                q = ranges[p].0;
            }
            if overlaps_except(&queries[p], &targets[q], axis) {
                emit(p, q, out);
            }
            q += 1;
        }
    })
}

impl BroadPhase for SweepAndTiniestQueue {
    fn overlapping_pairs<const DIM: usize, F>(&self, pairs: BoxPairs<'_, DIM>, keep: &F) -> Vec<[usize; 2]>
    where
        F: Fn(usize, usize) -> bool + Sync,
    {
        let axis = axis_of_largest_variance(JoinedBoxes::new(pairs));
        match pairs {
            BoxPairs::Within(boxes) => {
                let (sorted, ids) = sorted_along(boxes, axis);
                // Box p overlaps on `axis` exactly the later boxes starting before it ends.
                let ranges: Vec<(usize, usize)> = (0..sorted.len())
                    .into_par_iter()
                    .map(|p| {
                        let end = sorted.partition_point(|b| b.min[axis] <= sorted[p].max[axis]);
                        (p + 1, end.max(p + 1))
                    })
                    .collect();
                balanced_sweep(&sorted, &sorted, &ranges, axis, |p, q, out| {
                    let (i, j) = (ids[p].min(ids[q]), ids[p].max(ids[q]));
                    if keep(i, j) {
                        out.push([i, j]);
                    }
                })
            }
            BoxPairs::Between(first, second) => {
                let (sorted_first, first_ids) = sorted_along(first, axis);
                let (sorted_second, second_ids) = sorted_along(second, axis);
                // As in sweep and prune: first.min <= second.min from the first set's ranges,
                // second.min < first.min from the second set's, so no pair is found twice.
                let ranges_of = |queries: &[Aabb<DIM>], targets: &[Aabb<DIM>], strict: bool| -> Vec<(usize, usize)> {
                    queries
                        .par_iter()
                        .map(|a| {
                            let start = if strict {
                                targets.partition_point(|b| b.min[axis] < a.min[axis])
                            } else {
                                targets.partition_point(|b| b.min[axis] <= a.min[axis])
                            };
                            let end = targets.partition_point(|b| b.min[axis] <= a.max[axis]);
                            (start, end.max(start))
                        })
                        .collect()
                };
                let first_ranges = ranges_of(&sorted_first, &sorted_second, true);
                let mut pairs = balanced_sweep(&sorted_first, &sorted_second, &first_ranges, axis, |p, q, out| {
                    if keep(first_ids[p], second_ids[q]) {
                        out.push([first_ids[p], second_ids[q]]);
                    }
                });
                let second_ranges = ranges_of(&sorted_second, &sorted_first, false);
                let from_second = balanced_sweep(&sorted_second, &sorted_first, &second_ranges, axis, |q, p, out| {
                    if keep(first_ids[p], second_ids[q]) {
                        out.push([first_ids[p], second_ids[q]]);
                    }
                });
                pairs.extend_from_slice(&from_second);
                pairs
            }
        }
    }
}
