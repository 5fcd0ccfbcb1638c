//! Continuous collision detection of two points moving linearly, in 2D or 3D.

use nalgebra::SVector;

use super::ccd_options::{CcdOptions, prepare};
use super::tight_inclusion::{CollisionFunction, time_of_impact};
use crate::error::Result;

/// $F(t) = p_0(t) - p_1(t)$.
pub(crate) struct PointPoint;

impl<const DIM: usize> CollisionFunction<DIM> for PointPoint {
    const PARAMETERS: usize = 0;
    const TRIANGLE: bool = false;
    const DEPTH: u32 = 4;
    const TERMS: f64 = 6.0;

    fn value(x: &[[f64; DIM]; 4], _u: f64, _v: f64) -> [f64; DIM] {
        std::array::from_fn(|k| x[0][k] - x[1][k])
    }
}

/// Earliest time in `[0, options.tmax]` at which the points `p0`, `p1`, moving linearly from
/// their `_t0` to their `_t1` positions, may come within `options.min_distance`, or `None` when
/// they provably do not. Conservative: never later than the true time of impact.
///
/// Fails when a coordinate is not finite or an option is out of range.
pub fn point_point_ccd<const DIM: usize>(
    p0_t0: &SVector<f64, DIM>,
    p1_t0: &SVector<f64, DIM>,
    p0_t1: &SVector<f64, DIM>,
    p1_t1: &SVector<f64, DIM>,
    options: &CcdOptions,
) -> Result<Option<f64>> {
    let (x_t0, x_t1) = prepare(options, &["p0_t0", "p1_t0", "p0_t1", "p1_t1"], &[p0_t0, p1_t0, p0_t1, p1_t1])?;
    Ok(time_of_impact::<PointPoint, DIM>(&x_t0, &x_t1, &options.settings()))
}
