//! Continuous collision detection of two edges moving linearly in 3D.

use nalgebra::Vector3;

use super::ccd_options::{CcdOptions, prepare};
use super::tight_inclusion::{CollisionFunction, time_of_impact};
use crate::error::Result;

/// $F(t, u, v) = e_{a0}(t) - e_{b0}(t) + u\,(e_{a1}(t) - e_{a0}(t)) - v\,(e_{b1}(t) - e_{b0}(t))$,
/// $(u, v) \in [0, 1]^2$.
pub(crate) struct EdgeEdge;

impl CollisionFunction<3> for EdgeEdge {
    const PARAMETERS: usize = 2;
    const TRIANGLE: bool = false;
    const DEPTH: u32 = 7;
    const TERMS: f64 = 18.0;

    fn value(x: &[[f64; 3]; 4], u: f64, v: f64) -> [f64; 3] {
        let [ea0, ea1, eb0, eb1] = x;
        std::array::from_fn(|k| ((ea0[k] - eb0[k]) + u * (ea1[k] - ea0[k])) - v * (eb1[k] - eb0[k]))
    }
}

/// Earliest time in `[0, options.tmax]` at which the edges `(ea0, ea1)` and `(eb0, eb1)`,
/// moving linearly from their `_t0` to their `_t1` positions, may come within
/// `options.min_distance`, or `None` when they provably do not. Conservative: never later
/// than the true time of impact. Parallel and zero-length edges need no special case.
///
/// Fails when a coordinate is not finite or an option is out of range.
#[allow(clippy::too_many_arguments)]
pub fn edge_edge_ccd(
    ea0_t0: &Vector3<f64>,
    ea1_t0: &Vector3<f64>,
    eb0_t0: &Vector3<f64>,
    eb1_t0: &Vector3<f64>,
    ea0_t1: &Vector3<f64>,
    ea1_t1: &Vector3<f64>,
    eb0_t1: &Vector3<f64>,
    eb1_t1: &Vector3<f64>,
    options: &CcdOptions,
) -> Result<Option<f64>> {
    let (x_t0, x_t1) = prepare(
        options,
        &["ea0_t0", "ea1_t0", "eb0_t0", "eb1_t0", "ea0_t1", "ea1_t1", "eb0_t1", "eb1_t1"],
        &[ea0_t0, ea1_t0, eb0_t0, eb1_t0, ea0_t1, ea1_t1, eb0_t1, eb1_t1],
    )?;
    Ok(time_of_impact::<EdgeEdge, 3>(&x_t0, &x_t1, &options.settings()))
}
