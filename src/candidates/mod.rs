//! Collision candidates: the element pairs whose (inflated, possibly swept) boxes overlap.

mod build;
mod candidate;
mod candidate_ccd;
mod codimensional;

pub use candidate::{EdgeEdgeCandidate, EdgeVertexCandidate, FaceVertexCandidate, VertexVertexCandidate};

pub(crate) use build::{AllPairs, PairFilter};
pub(crate) use codimensional::{codimensional_edges, codimensional_vertices};

use rayon::prelude::*;

/// The candidate pairs of a mesh, by type, each list sorted (see [`Candidates::sort`]).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Candidates {
    /// Vertex-vertex pairs (between codimensional vertices).
    pub vv: Vec<VertexVertexCandidate>,
    /// Edge-vertex pairs (2D; in 3D between codimensional edges and vertices).
    pub ev: Vec<EdgeVertexCandidate>,
    /// Edge-edge pairs (3D).
    pub ee: Vec<EdgeEdgeCandidate>,
    /// Face-vertex pairs (3D).
    pub fv: Vec<FaceVertexCandidate>,
}

impl Candidates {
    /// No candidates.
    pub fn new() -> Self {
        Self::default()
    }

    /// The number of candidates of all types.
    pub fn len(&self) -> usize {
        self.vv.len() + self.ev.len() + self.ee.len() + self.fv.len()
    }

    /// Whether there is no candidate at all.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Removes every candidate, keeping the allocations.
    pub fn clear(&mut self) {
        self.vv.clear();
        self.ev.clear();
        self.ee.clear();
        self.fv.clear();
    }

    /// Puts every list in canonical order: symmetric pairs with the smaller index first, each
    /// list sorted lexicographically, so two candidate sets compare exactly with `==`.
    pub fn sort(&mut self) {
        self.vv.par_iter_mut().for_each(|c| {
            if c.vertex0_id > c.vertex1_id {
                std::mem::swap(&mut c.vertex0_id, &mut c.vertex1_id);
            }
        });
        self.ee.par_iter_mut().for_each(|c| {
            if c.edge0_id > c.edge1_id {
                std::mem::swap(&mut c.edge0_id, &mut c.edge1_id);
            }
        });
        self.vv.par_sort_unstable();
        self.ev.par_sort_unstable();
        self.ee.par_sort_unstable();
        self.fv.par_sort_unstable();
    }
}
