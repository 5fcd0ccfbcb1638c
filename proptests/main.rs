//! Property tests: handwritten kernels vs autodiff vs central finite differences.
//!
//! Case counts are small by default so CI stays fast; set `PROPTEST_CASES` to raise them.

mod barrier;
