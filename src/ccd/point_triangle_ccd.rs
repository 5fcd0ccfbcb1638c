//! Continuous collision detection of a point and a triangle moving linearly in 3D.

use nalgebra::Vector3;

use super::ccd_options::{CcdOptions, prepare};
use super::tight_inclusion::{CollisionFunction, time_of_impact};
use crate::error::Result;

/// $F(t, u, v) = p(t) - t_0(t) - u\,(t_1(t) - t_0(t)) - v\,(t_2(t) - t_0(t))$,
/// $u, v \ge 0$, $u + v \le 1$.
pub(crate) struct PointTriangle;

impl CollisionFunction<3> for PointTriangle {
    const PARAMETERS: usize = 2;
    const TRIANGLE: bool = true;
    const DEPTH: u32 = 7;
    const TERMS: f64 = 18.0;

    fn value(x: &[[f64; 3]; 4], u: f64, v: f64) -> [f64; 3] {
        let [p, t0, t1, t2] = x;
        std::array::from_fn(|k| ((p[k] - t0[k]) - u * (t1[k] - t0[k])) - v * (t2[k] - t0[k]))
    }
}

/// Earliest time in `[0, options.tmax]` at which the point `p` and the triangle
/// `(t0, t1, t2)`, moving linearly from their `_t0` to their `_t1` positions, may come within
/// `options.min_distance`, or `None` when they provably do not. Conservative: never later
/// than the true time of impact. Degenerate (zero-area) triangles need no special case.
///
/// Fails when a coordinate is not finite or an option is out of range.
#[allow(clippy::too_many_arguments)]
pub fn point_triangle_ccd(
    p_t0: &Vector3<f64>,
    t0_t0: &Vector3<f64>,
    t1_t0: &Vector3<f64>,
    t2_t0: &Vector3<f64>,
    p_t1: &Vector3<f64>,
    t0_t1: &Vector3<f64>,
    t1_t1: &Vector3<f64>,
    t2_t1: &Vector3<f64>,
    options: &CcdOptions,
) -> Result<Option<f64>> {
    let (x_t0, x_t1) = prepare(
        options,
        &["p_t0", "t0_t0", "t1_t0", "t2_t0", "p_t1", "t0_t1", "t1_t1", "t2_t1"],
        &[p_t0, t0_t0, t1_t0, t2_t0, p_t1, t0_t1, t1_t1, t2_t1],
    )?;
    Ok(time_of_impact::<PointTriangle, 3>(&x_t0, &x_t1, &options.settings()))
}
