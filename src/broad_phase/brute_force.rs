//! Brute force: every pair is tested, in parallel. The reference every other method equals.

use super::pairs::collect_pairs;
use super::{BoxPairs, BroadPhase};

/// Tests all pairs (quadratic work, split over threads by first index).
#[derive(Clone, Copy, Debug, Default)]
pub struct BruteForce;

impl BroadPhase for BruteForce {
    fn overlapping_pairs<const DIM: usize, F>(&self, pairs: BoxPairs<'_, DIM>, keep: &F) -> Vec<[usize; 2]>
    where
        F: Fn(usize, usize) -> bool + Sync,
    {
        match pairs {
            BoxPairs::Within(boxes) => collect_pairs(boxes.len(), 1, |i, out| {
                for j in i + 1..boxes.len() {
                    if boxes[i].overlaps(&boxes[j]) && keep(i, j) {
                        out.push([i, j]);
                    }
                }
            }),
            BoxPairs::Between(first, second) => collect_pairs(first.len(), 1, |i, out| {
                for (j, other) in second.iter().enumerate() {
                    if first[i].overlaps(other) && keep(i, j) {
                        out.push([i, j]);
                    }
                }
            }),
        }
    }
}
