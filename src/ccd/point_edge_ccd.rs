//! Continuous collision detection of a point and an edge moving linearly, in 2D or 3D.

use nalgebra::SVector;

use super::ccd_options::{CcdOptions, prepare};
use super::tight_inclusion::{CollisionFunction, time_of_impact};
use crate::error::Result;

/// $F(t, u) = p(t) - e_0(t) - u\,(e_1(t) - e_0(t))$, $u \in [0, 1]$.
pub(crate) struct PointEdge;

impl<const DIM: usize> CollisionFunction<DIM> for PointEdge {
    const PARAMETERS: usize = 1;
    const TRIANGLE: bool = false;
    const DEPTH: u32 = 6;
    const TERMS: f64 = 12.0;

    fn value(x: &[[f64; DIM]; 4], u: f64, _v: f64) -> [f64; DIM] {
        let [p, e0, e1, _] = x;
        std::array::from_fn(|k| (p[k] - e0[k]) - u * (e1[k] - e0[k]))
    }
}

/// Earliest time in `[0, options.tmax]` at which the point `p` and the edge `(e0, e1)`, moving
/// linearly from their `_t0` to their `_t1` positions, may come within
/// `options.min_distance`, or `None` when they provably do not. Conservative: never later
/// than the true time of impact. A zero-length edge acts as a point.
///
/// Fails when a coordinate is not finite or an option is out of range.
#[allow(clippy::too_many_arguments)]
pub fn point_edge_ccd<const DIM: usize>(
    p_t0: &SVector<f64, DIM>,
    e0_t0: &SVector<f64, DIM>,
    e1_t0: &SVector<f64, DIM>,
    p_t1: &SVector<f64, DIM>,
    e0_t1: &SVector<f64, DIM>,
    e1_t1: &SVector<f64, DIM>,
    options: &CcdOptions,
) -> Result<Option<f64>> {
    let (x_t0, x_t1) = prepare(
        options,
        &["p_t0", "e0_t0", "e1_t0", "p_t1", "e0_t1", "e1_t1"],
        &[p_t0, e0_t0, e1_t0, p_t1, e0_t1, e1_t1],
    )?;
    Ok(time_of_impact::<PointEdge, DIM>(&x_t0, &x_t1, &options.settings()))
}
