//! Potentials over collision sets: the barrier potential $B(x) = \sum_k w_k m_k(x) \kappa
//! b(s_k(x) - d_{min}^2, \hat s)$ with its gradient and sparse Hessian.
//!
//! A potential is a per-collision energy ([`LocalPotential`]); [`collision_set_value`],
//! [`collision_set_gradient`] and [`collision_set_hessian`] sum it over a
//! [`Collisions`](crate::collisions::Collisions) in parallel. The lower-level routines of
//! [`assembly`] work on any slice of [`Stencil`](crate::collisions::Stencil)s, so other
//! potentials (friction) reuse them.

pub mod assembly;
mod barrier_potential;
mod local_potential;

pub use barrier_potential::{BarrierCollisionEnergy, BarrierPotential};
pub use local_potential::{LocalPotential, collision_set_gradient, collision_set_hessian, collision_set_value};
