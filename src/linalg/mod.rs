//! Dense linear algebra of local Hessians: projection onto the positive semi-definite and
//! positive definite cones by symmetric eigen-decomposition.
//!
//! The projections work on any square nalgebra matrix of f64, fixed-size (`SMatrix<f64, 12, 12>`
//! for an edge-edge stencil) or dynamic (`DMatrix<f64>`). Only the lower triangle is read, as in
//! IPC Toolkit (Eigen's `SelfAdjointEigenSolver`).

mod project_to_pd;
mod project_to_psd;
mod project_translation_invariant;
mod psd_projection_method;
mod small_symmetric_eigen;
mod symmetric_eigen;

pub use project_to_pd::project_to_pd;
pub use project_to_psd::project_to_psd;
pub use psd_projection_method::PSDProjectionMethod;

pub(crate) use project_translation_invariant::project_to_psd_translation_invariant;
