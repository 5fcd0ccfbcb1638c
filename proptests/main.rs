//! Property tests: handwritten kernels vs autodiff vs central finite differences.
//!
//! Case counts are small by default so CI stays fast; set `PROPTEST_CASES` to raise them.

mod barrier;
mod distance_edge_edge;
mod distance_point;
mod mesh;
mod potentials;
