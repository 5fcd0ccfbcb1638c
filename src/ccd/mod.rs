//! Continuous collision detection (CCD): the earliest time at which two primitives moving
//! linearly from `t = 0` to `t = 1` may come within a minimum separation.
//!
//! Every query is **conservative**: it never reports a time later than the true time of
//! impact, and never misses a contact, floating-point rounding included. The root finder is
//! the inclusion-based bisection of Tight Inclusion (Wang et al. 2021, "A Large Scale
//! Benchmark and an Inclusion-Based Algorithm for Continuous Collision Detection").
//! [`AdditiveCcd`] is a second, faster narrow phase (the conservative advancement of Li et
//! al. 2021): each step is certified by a bound on the distance (exactly in real arithmetic; its
//! rescaling leaves a margin far above rounding), and its time of impact is only as tight as
//! that rescaling.
//!
//! [`NarrowPhaseCcd`] abstracts the method ([`TightInclusionCcd`] by default, with the
//! conservative rescaling of IPC Toolkit); [`compute_collision_free_stepsize`] and
//! [`is_step_collision_free`] run it over a whole mesh after a broad phase on swept boxes.
//!
//! ```
//! use diffipc::ccd::{CcdOptions, point_triangle_ccd};
//! use nalgebra::Vector3;
//!
//! // A point moving from y = -1 to y = 1 through a static triangle in y = 0.
//! let (t0, t1, t2) = (Vector3::zeros(), Vector3::x(), Vector3::z());
//! let (p_t0, p_t1) = (Vector3::new(0.2, -1.0, 0.2), Vector3::new(0.2, 1.0, 0.2));
//! let toi = point_triangle_ccd(&p_t0, &t0, &t1, &t2, &p_t1, &t0, &t1, &t2, &CcdOptions::default())?;
//! assert!((toi.unwrap() - 0.5).abs() < 1e-8);
//! # Ok::<(), diffipc::Error>(())
//! ```

mod additive;
mod ccd_options;
mod collision_free_stepsize;
mod edge_edge_ccd;
mod narrow_phase;
mod point_edge_ccd;
mod point_point_ccd;
mod point_triangle_ccd;
mod swept_grid;
mod tight_inclusion;

pub use additive::AdditiveCcd;
pub use ccd_options::CcdOptions;
pub use collision_free_stepsize::{
    compute_collision_free_stepsize, compute_collision_free_stepsize_assuming_intersection_free, is_step_collision_free,
};
pub use edge_edge_ccd::edge_edge_ccd;
pub use narrow_phase::{NarrowPhaseCcd, TightInclusionCcd};
pub use point_edge_ccd::point_edge_ccd;
pub use point_point_ccd::point_point_ccd;
pub use point_triangle_ccd::point_triangle_ccd;
