//! Sweep and prune: boxes sorted by their minimum on the axis along which the centres spread
//! most, each box sweeping forward over the boxes that start before it ends.

use rayon::prelude::*;

use super::pairs::{JoinedBoxes, collect_pairs, overlaps_except};
use super::{Aabb, BoxPairs, BroadPhase};

/// Sort on the axis of largest variance of the box centres, then sweep (one task per box).
#[derive(Clone, Copy, Debug, Default)]
pub struct SweepAndPrune;

/// The axis along which the centres of all boxes have the largest variance.
pub(crate) fn axis_of_largest_variance<const DIM: usize>(boxes: JoinedBoxes<'_, DIM>) -> usize {
    let (sum, sum_of_squares) = boxes
        .first
        .par_iter()
        .chain(boxes.second.par_iter())
        .map(|aabb| {
            let center = aabb.center();
            (center, center.map(|c| c * c))
        })
        .reduce(
            || ([0.0; DIM], [0.0; DIM]),
            |(s, q), (t, r)| (std::array::from_fn(|k| s[k] + t[k]), std::array::from_fn(|k| q[k] + r[k])),
        );
    let n = boxes.len().max(1) as f64;
    let variance = |axis: usize| sum_of_squares[axis] / n - (sum[axis] / n).powi(2);
    (0..DIM).fold(0, |best, axis| if variance(axis) > variance(best) { axis } else { best })
}

/// The boxes and their indices, sorted by their minimum along `axis`.
pub(crate) fn sorted_along<const DIM: usize>(boxes: &[Aabb<DIM>], axis: usize) -> (Vec<Aabb<DIM>>, Vec<usize>) {
    let mut order: Vec<usize> = (0..boxes.len()).collect();
    order.par_sort_unstable_by(|&a, &b| boxes[a].min[axis].total_cmp(&boxes[b].min[axis]));
    (order.par_iter().map(|&id| boxes[id]).collect(), order)
}

impl BroadPhase for SweepAndPrune {
    fn overlapping_pairs<const DIM: usize, F>(&self, pairs: BoxPairs<'_, DIM>, keep: &F) -> Vec<[usize; 2]>
    where
        F: Fn(usize, usize) -> bool + Sync,
    {
        let axis = axis_of_largest_variance(JoinedBoxes::new(pairs));
        match pairs {
            BoxPairs::Within(boxes) => {
                let (sorted, ids) = sorted_along(boxes, axis);
                collect_pairs(sorted.len(), 16, |p, out| {
                    let a = &sorted[p];
                    for (q, b) in sorted.iter().enumerate().skip(p + 1) {
                        if b.min[axis] > a.max[axis] {
                            break;
                        }
                        if overlaps_except(a, b, axis) {
                            let (i, j) = (ids[p].min(ids[q]), ids[p].max(ids[q]));
                            if keep(i, j) {
                                out.push([i, j]);
                            }
                        }
                    }
                })
            }
            BoxPairs::Between(first, second) => {
                let (sorted_first, first_ids) = sorted_along(first, axis);
                let (sorted_second, second_ids) = sorted_along(second, axis);
                // A pair overlapping on `axis` has either first.min <= second.min (found sweeping
                // from the first box) or second.min < first.min (from the second box): never both.
                let from_first = collect_pairs(sorted_first.len(), 16, |p, out| {
                    let a = &sorted_first[p];
                    let start = sorted_second.partition_point(|b| b.min[axis] < a.min[axis]);
                    for (q, b) in sorted_second.iter().enumerate().skip(start) {
                        if b.min[axis] > a.max[axis] {
                            break;
                        }
                        if overlaps_except(a, b, axis) && keep(first_ids[p], second_ids[q]) {
                            out.push([first_ids[p], second_ids[q]]);
                        }
                    }
                });
                let from_second = collect_pairs(sorted_second.len(), 16, |q, out| {
                    let b = &sorted_second[q];
                    let start = sorted_first.partition_point(|a| a.min[axis] <= b.min[axis]);
                    for (p, a) in sorted_first.iter().enumerate().skip(start) {
                        if a.min[axis] > b.max[axis] {
                            break;
                        }
                        if overlaps_except(a, b, axis) && keep(first_ids[p], second_ids[q]) {
                            out.push([first_ids[p], second_ids[q]]);
                        }
                    }
                });
                let mut pairs = from_first;
                pairs.extend_from_slice(&from_second);
                pairs
            }
        }
    }
}
