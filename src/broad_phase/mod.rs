//! Broad phase: which pairs of axis-aligned boxes overlap, by six interchangeable methods.
//!
//! Every method returns exactly the same set of pairs as [`BruteForce`] (the order of the
//! returned pairs is unspecified); they differ only in speed. Boxes come from
//! [`vertex_boxes`], [`edge_boxes`] and [`face_boxes`], which round outwards so no
//! overlap is lost to floating-point rounding.

mod aabb;
mod brute_force;
mod bvh;
mod cell_grid;
mod grid;
mod hash_grid;
mod offered;
mod pairs;
mod spatial_hash;
mod sweep_and_prune;
mod sweep_and_tiniest_queue;

pub use aabb::{Aabb, edge_boxes, face_boxes, vertex_boxes};
pub use brute_force::BruteForce;
pub use bvh::Bvh;
pub use hash_grid::HashGrid;
pub(crate) use offered::{for_each_offered, mask_of_verdicts};
pub(crate) use pairs::sort_pairs;
pub use spatial_hash::SpatialHash;
pub use sweep_and_prune::SweepAndPrune;
pub use sweep_and_tiniest_queue::SweepAndTiniestQueue;

pub(crate) use aabb::check_element_indices;
pub(crate) use cell_grid::{CellGrid, START_BITS, lowest_common_cell};

/// Which pairs of boxes a broad phase considers.
#[derive(Clone, Copy, Debug)]
pub enum BoxPairs<'a, const DIM: usize> {
    /// Every unordered pair of one set, reported as `[i, j]` with `i < j`.
    Within(&'a [Aabb<DIM>]),
    /// Every pair `[i, j]` with `i` indexing the first set and `j` the second.
    Between(&'a [Aabb<DIM>], &'a [Aabb<DIM>]),
}

impl<const DIM: usize> BoxPairs<'_, DIM> {
    /// The number of boxes the pairs' first indices range over.
    pub fn num_first(&self) -> usize {
        match self {
            BoxPairs::Within(boxes) | BoxPairs::Between(boxes, _) => boxes.len(),
        }
    }

    /// Whether no pair can exist (fewer than two boxes, or an empty side).
    pub fn has_no_pairs(&self) -> bool {
        match self {
            BoxPairs::Within(boxes) => boxes.len() < 2,
            BoxPairs::Between(first, second) => first.is_empty() || second.is_empty(),
        }
    }
}

/// A broad-phase algorithm: finds every pair of overlapping boxes that `keep` accepts.
///
/// `keep(i, j)` is called only for overlapping pairs, with the indices as they will be
/// reported; it is where adjacency and user filters go, so rejected pairs are never stored.
/// Boxes must have `min <= max` on every axis and finite coordinates.
pub trait BroadPhase {
    /// Every pair of overlapping boxes in `pairs` for which `keep` returns true, in no
    /// particular order, each exactly once.
    fn overlapping_pairs<const DIM: usize, F>(&self, pairs: BoxPairs<'_, DIM>, keep: &F) -> Vec<[usize; 2]>
    where
        F: Fn(usize, usize) -> bool + Sync;

    /// [`Self::overlapping_pairs`] in lexicographic order.
    fn sorted_overlapping_pairs<const DIM: usize, F>(&self, pairs: BoxPairs<'_, DIM>, keep: &F) -> Vec<[usize; 2]>
    where
        F: Fn(usize, usize) -> bool + Sync,
    {
        sort_pairs(self.overlapping_pairs(pairs, keep), pairs.num_first())
    }
}

/// The broad-phase method to run (IPC Toolkit's `BroadPhaseMethod`); all give the same pairs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum BroadPhaseMethod {
    /// Test every pair, in parallel: the reference.
    BruteForce,
    /// A uniform grid whose cells are sorted by index (IPC Toolkit's default).
    #[default]
    HashGrid,
    /// A hashed uniform grid queried box by box.
    SpatialHash,
    /// A bounding volume hierarchy over Morton-sorted boxes, traversed in parallel.
    Bvh,
    /// Sort on the axis of largest variance and sweep.
    SweepAndPrune,
    /// Sort and sweep with the pair tests spread evenly over threads (Wang et al.'s STQ).
    SweepAndTiniestQueue,
}

impl BroadPhaseMethod {
    /// Every method, in declaration order.
    pub const ALL: [BroadPhaseMethod; 6] = [
        BroadPhaseMethod::BruteForce,
        BroadPhaseMethod::HashGrid,
        BroadPhaseMethod::SpatialHash,
        BroadPhaseMethod::Bvh,
        BroadPhaseMethod::SweepAndPrune,
        BroadPhaseMethod::SweepAndTiniestQueue,
    ];
}

impl BroadPhase for BroadPhaseMethod {
    fn overlapping_pairs<const DIM: usize, F>(&self, pairs: BoxPairs<'_, DIM>, keep: &F) -> Vec<[usize; 2]>
    where
        F: Fn(usize, usize) -> bool + Sync,
    {
        if pairs.has_no_pairs() {
            return Vec::new();
        }
        match self {
            BroadPhaseMethod::BruteForce => BruteForce.overlapping_pairs(pairs, keep),
            BroadPhaseMethod::HashGrid => HashGrid.overlapping_pairs(pairs, keep),
            BroadPhaseMethod::SpatialHash => SpatialHash.overlapping_pairs(pairs, keep),
            BroadPhaseMethod::Bvh => Bvh.overlapping_pairs(pairs, keep),
            BroadPhaseMethod::SweepAndPrune => SweepAndPrune.overlapping_pairs(pairs, keep),
            BroadPhaseMethod::SweepAndTiniestQueue => SweepAndTiniestQueue.overlapping_pairs(pairs, keep),
        }
    }

    fn sorted_overlapping_pairs<const DIM: usize, F>(&self, pairs: BoxPairs<'_, DIM>, keep: &F) -> Vec<[usize; 2]>
    where
        F: Fn(usize, usize) -> bool + Sync,
    {
        match self {
            // Sorted as found.
            BroadPhaseMethod::HashGrid if !pairs.has_no_pairs() => HashGrid.sorted_overlapping_pairs(pairs, keep),
            _ => sort_pairs(self.overlapping_pairs(pairs, keep), pairs.num_first()),
        }
    }
}
