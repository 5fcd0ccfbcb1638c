//! # diffipc
//!
//! Incremental Potential Contact (IPC) whose derivatives are checked by automatic
//! differentiation. Every distance, barrier and energy is written once, generic over the
//! scalar ([`scalar::Scalar`]); plain `f64` evaluates it, num-dual differentiates it, and a
//! handwritten f64 kernel gives the fast path. [`verify`] holds the two together.
#![warn(missing_docs)]

pub mod barrier;
pub mod broad_phase;
pub mod candidates;
pub mod ccd;
pub mod collisions;
pub mod distance;
pub mod error;
pub mod friction;
pub mod intersections;
pub mod linalg;
pub mod mesh;
mod parallel;
pub mod potentials;
pub mod scalar;
pub mod sim;
pub mod stiffness;
pub mod verify;

pub use error::{Error, Result};
