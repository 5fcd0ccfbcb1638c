//! The narrow-phase abstraction the step-size search runs on, and its default method.

use nalgebra::{SVector, Vector3};

use super::edge_edge_ccd::EdgeEdge;
use super::point_edge_ccd::PointEdge;
use super::point_point_ccd::PointPoint;
use super::point_triangle_ccd::PointTriangle;
use super::tight_inclusion::{CollisionFunction, Settings, time_of_impact};
use crate::distance::{
    EdgeEdgeDistanceType, PointEdgeDistanceType, PointTriangleDistanceType, edge_edge_distance, point_edge_distance,
    point_point_distance, point_triangle_distance,
};
use crate::error::{Error, Result, all_finite, check_positive};

/// A continuous collision detection method for the four primitive pairs, along linear
/// trajectories from their `_t0` to their `_t1` positions over `t in [0, tmax]`.
///
/// The contract every implementation keeps (the step-size search relies on it):
/// - **conservative**: a returned `Some(toi)` is never later than the first time the
///   primitives come within `min_distance` (a distance, not squared), and `None` means they
///   provably stay farther than `min_distance` apart on `[0, tmax]`;
/// - `toi` lies in `[0, tmax]`; primitives that start within `min_distance` give `Some(0.0)`;
/// - `tmax` is in `[0, 1]`, `min_distance` finite and at least 0, every coordinate finite;
///   anything else is an [`Error`], never a panic, and every call ends (an iteration cap).
///
/// The methods are generic over the dimension where the pair exists in 2D and 3D, so the
/// trait is used as a generic parameter (`N: NarrowPhaseCcd`), not as `dyn`.
pub trait NarrowPhaseCcd: Sync {
    /// Fails when a setting of the method is out of its range (called once per step-size search).
    fn validate(&self) -> Result<()> {
        Ok(())
    }

    /// Time of impact of the points `p0`, `p1`.
    fn point_point_ccd<const DIM: usize>(
        &self,
        p0_t0: &SVector<f64, DIM>,
        p1_t0: &SVector<f64, DIM>,
        p0_t1: &SVector<f64, DIM>,
        p1_t1: &SVector<f64, DIM>,
        min_distance: f64,
        tmax: f64,
    ) -> Result<Option<f64>>;

    /// Time of impact of the point `p` and the edge `(e0, e1)`, in 2D or 3D.
    #[allow(clippy::too_many_arguments)]
    fn point_edge_ccd<const DIM: usize>(
        &self,
        p_t0: &SVector<f64, DIM>,
        e0_t0: &SVector<f64, DIM>,
        e1_t0: &SVector<f64, DIM>,
        p_t1: &SVector<f64, DIM>,
        e0_t1: &SVector<f64, DIM>,
        e1_t1: &SVector<f64, DIM>,
        min_distance: f64,
        tmax: f64,
    ) -> Result<Option<f64>>;

    /// Time of impact of the edges `(ea0, ea1)` and `(eb0, eb1)` in 3D.
    #[allow(clippy::too_many_arguments)]
    fn edge_edge_ccd(
        &self,
        ea0_t0: &Vector3<f64>,
        ea1_t0: &Vector3<f64>,
        eb0_t0: &Vector3<f64>,
        eb1_t0: &Vector3<f64>,
        ea0_t1: &Vector3<f64>,
        ea1_t1: &Vector3<f64>,
        eb0_t1: &Vector3<f64>,
        eb1_t1: &Vector3<f64>,
        min_distance: f64,
        tmax: f64,
    ) -> Result<Option<f64>>;

    /// Time of impact of the point `p` and the triangle `(t0, t1, t2)` in 3D.
    #[allow(clippy::too_many_arguments)]
    fn point_triangle_ccd(
        &self,
        p_t0: &Vector3<f64>,
        t0_t0: &Vector3<f64>,
        t1_t0: &Vector3<f64>,
        t2_t0: &Vector3<f64>,
        p_t1: &Vector3<f64>,
        t0_t1: &Vector3<f64>,
        t1_t1: &Vector3<f64>,
        t2_t1: &Vector3<f64>,
        min_distance: f64,
        tmax: f64,
    ) -> Result<Option<f64>>;
}

/// The inclusion-based root finder (see [`crate::ccd`]) run with the strategy of Li et al.
/// 2020 that IPC Toolkit's `TightInclusionCCD` documents, with IPC Toolkit 1.6.1's defaults.
///
/// With $d_0$ the distance at `t = 0` and $d_{min}$ the `min_distance`:
/// - $d_0 \le d_{min}$: the primitives already touch, `Some(0.0)`; no motion: `None`;
/// - the search runs with the tolerance $\min(0.5\, d_0, \text{tolerance})$ and the
///   effective separation $d_{min} + \min((1 - s)(d_0 - d_{min}), 10^{-4})$,
///   $s$ = `conservative_rescaling`, so the reported time keeps a margin above $d_{min}$;
/// - if that time is below [`TightInclusionCcd::SMALL_TOI`], the search is rerun with the
///   separation $d_{min}$ itself (refining further while it reports 0, each run capped by
///   `max_iterations`) and the time is multiplied by $s$.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TightInclusionCcd {
    /// Width, in the units of the coordinates, below which a box of the search is no longer
    /// split. Positive.
    pub tolerance: f64,
    /// Number of boxes examined before a search conservatively stops. At least 1.
    pub max_iterations: usize,
    /// Fraction $s \in (0, 1]$ of the way to the contact a step may go (above).
    pub conservative_rescaling: f64,
}

impl TightInclusionCcd {
    /// IPC Toolkit's default tolerance.
    pub const DEFAULT_TOLERANCE: f64 = 1e-6;
    /// IPC Toolkit's default iteration cap.
    pub const DEFAULT_MAX_ITERATIONS: usize = 10_000_000;
    /// IPC Toolkit's default conservative rescaling.
    pub const DEFAULT_CONSERVATIVE_RESCALING: f64 = 0.8;
    /// A time of impact below this triggers the rerun without the added separation.
    pub const SMALL_TOI: f64 = 1e-6;
    /// Cap on the effective separation added above `min_distance` (IPC Toolkit's value).
    const MAX_ADDED_SEPARATION: f64 = 1e-4;
    /// Reruns with a tenfold smaller tolerance while the rerun reports 0 (IPC Toolkit's
    /// `no_zero_toi`, but bounded so a call always ends).
    const ZERO_TOI_RETRIES: usize = 4;

    /// The method with the given settings.
    pub fn new(tolerance: f64, max_iterations: usize, conservative_rescaling: f64) -> Self {
        Self { tolerance, max_iterations, conservative_rescaling }
    }

    /// One query: checks, the two separation filters, then the strategy above around the
    /// root finder of `F`.
    ///
    /// `points` are the stencil's vertices at t0 then the same at t1, in the order of `F`'s
    /// slots; the first `first` of each time belong to one primitive, the rest to the other.
    /// `squared_distance` is the squared distance of the primitives at t0, and `thin` says
    /// whether the stencil is too close to degenerate for that distance's rounding bound (see
    /// [`Separation::distance_allowance`]).
    #[allow(clippy::too_many_arguments)]
    fn query<F: CollisionFunction<DIM>, const DIM: usize>(
        &self,
        names: &[&str],
        points: &[&SVector<f64, DIM>],
        first: usize,
        squared_distance: impl FnOnce() -> f64,
        thin: impl FnOnce() -> bool,
        min_distance: f64,
        tmax: f64,
    ) -> Result<Option<f64>> {
        let count = points.len() / 2;
        let (mut x_t0, mut x_t1) = ([[0.0; DIM]; 4], [[0.0; DIM]; 4]);
        let mut largest = 0.0_f64;
        for j in 0..count {
            for k in 0..DIM {
                x_t0[j][k] = points[j][k];
                x_t1[j][k] = points[count + j][k];
                largest = largest.max(x_t0[j][k].abs()).max(x_t1[j][k].abs());
            }
        }
        // One vectorised test of every coordinate; the per-point pass only names the culprit.
        if !(all_finite(x_t0.as_flattened()) && all_finite(x_t1.as_flattened())) {
            check_points(names, points)?;
        }
        self.validate()?;
        check_query(min_distance, tmax)?;

        // `largest` is used only below, where every coordinate is known to be finite.
        let separation = Separation::new(self, largest, min_distance);
        if separation.apart_on_an_axis(&x_t0, &x_t1, first, count, tmax) {
            return Ok(None);
        }
        let initial_distance = squared_distance().sqrt();
        if initial_distance <= min_distance {
            return Ok(Some(0.0));
        }
        if x_t0 == x_t1 || tmax == 0.0 {
            return Ok(None);
        }
        if separation.apart_in_distance(&x_t0, &x_t1, first, count, initial_distance, tmax) && !thin() {
            return Ok(None);
        }

        let s = self.conservative_rescaling;
        let tolerance = self.tolerance.min(0.5 * initial_distance);
        let added = ((1.0 - s) * (initial_distance - min_distance)).min(Self::MAX_ADDED_SEPARATION);
        // Every setting is valid here: tolerance > 0 as initial_distance > min_distance >= 0,
        // 0 < tmax <= 1, max_iterations >= 1 (validated).
        let run = |min_distance, tolerance| {
            time_of_impact::<F, DIM>(
                &x_t0,
                &x_t1,
                &Settings { min_distance, tmax, tolerance, max_iterations: self.max_iterations },
            )
        };
        match run(min_distance + added, tolerance) {
            Some(t) if t < Self::SMALL_TOI => {
                let mut tolerance = tolerance;
                let mut toi = run(min_distance, tolerance);
                for _ in 0..Self::ZERO_TOI_RETRIES {
                    if toi != Some(0.0) {
                        break;
                    }
                    tolerance *= 0.1;
                    toi = run(min_distance, tolerance);
                }
                Ok(toi.map(|t| t * s))
            }
            other => Ok(other),
        }
    }
}

/// What the two filters in front of the root finder need: how close the primitives may come
/// before a search of [`TightInclusionCcd`] can report anything, and bounds on the rounding
/// of the quantities the filters compare.
///
/// **Why a filtered pair changes no result.** The first search runs with the separation
/// $d_e = d_{min} + \min(0.2 (d_0 - d_{min}), 10^{-4}) \le d_{min} + 10^{-4}$ and a tolerance
/// $\tau \le$ `tolerance`. A box it reports was not discarded, and its hull meets the
/// tolerance (or lies within $d_e$ of zero): on every axis $k$ each computed corner value is
/// within $m_k + \tau$ of zero, $m_k$ the margin ($d_e$ plus twice the rounding bound), so the
/// exact $F$ at the box's lowest corner (a point of the domain, also for a triangle) has every
/// component within $r = d_e + \tau + 3 \cdot$ rounding of zero. A pair that provably keeps,
/// at every time of $[0, t_{max}]$, some component of $F$ beyond $r$ for every $(u, v)$, or
/// its distance beyond $\sqrt{\dim}\, r$, is therefore never reported: the search would
/// return `None` after discarding every box. (The search can also stop at its iteration cap
/// or on a box it can no longer split; both report a time the pair cannot reach, a false
/// positive the filter removes.) Both filters hold their claims in floating point with the
/// allowances below, orders of magnitude above the rounding they cover.
struct Separation {
    /// $r$ above, widened: every component of $F$ within this of zero may be reported.
    axis_reach: f64,
    /// Absolute allowance for rounding, relative to the largest coordinate.
    absolute: f64,
}

impl Separation {
    /// Relative widening of every bound (the rounding of a few operations is below 1e-15).
    const RELATIVE: f64 = 1e-12;
    /// Rounding of the distance functions, relative to the stencil's extent: the line-line
    /// distance divides by $|u \times v|$, at least $1.6 \cdot 10^{-8} |u| |v|$ below the
    /// parallel threshold, which amplifies rounding to a few $10^{-8}$ of the extent; the
    /// point-triangle distance is only trusted on triangles at least as well shaped (`thin`).
    const DISTANCE_RELATIVE_TO_EXTENT: f64 = 1e-6;

    /// The reach of `ccd`'s search for `min_distance`, on coordinates at most `largest` in
    /// magnitude.
    fn new(ccd: &TightInclusionCcd, largest: f64, min_distance: f64) -> Self {
        let absolute = Self::RELATIVE * largest + 1e-300;
        let reach = min_distance + TightInclusionCcd::MAX_ADDED_SEPARATION + ccd.tolerance;
        Self { axis_reach: reach * (1.0 + Self::RELATIVE) + absolute, absolute }
    }

    /// Whether the t0 distance `initial_distance` (computed), less what rounding may have
    /// added to it and the most the relative motion can take off by `tmax`, still exceeds
    /// $\sqrt{\dim}$ times the reach.
    ///
    /// The relative motion: the difference of a point of one primitive and a point of the
    /// other is a convex combination of the differences $a_i - b_j$ of their vertices, so the
    /// distance shrinks by at most $\max_{i, j} |\Delta a_i - \Delta b_j|$ per unit of time.
    fn apart_in_distance<const DIM: usize>(
        &self,
        x_t0: &[[f64; DIM]; 4],
        x_t1: &[[f64; DIM]; 4],
        first: usize,
        count: usize,
        initial_distance: f64,
        tmax: f64,
    ) -> bool {
        let mut extent = 0.0_f64;
        for k in 0..DIM {
            let (mut lower, mut upper) = (f64::INFINITY, f64::NEG_INFINITY);
            for x in &x_t0[..count] {
                lower = lower.min(x[k]);
                upper = upper.max(x[k]);
            }
            extent = extent.max(upper - lower);
        }
        let mut motion = 0.0_f64;
        for i in 0..first {
            for j in first..count {
                let mut squared = 0.0;
                for k in 0..DIM {
                    let relative = (x_t1[i][k] - x_t0[i][k]) - (x_t1[j][k] - x_t0[j][k]);
                    squared += relative * relative;
                }
                motion = motion.max(squared);
            }
        }
        let relative_motion = motion.sqrt() * (1.0 + Self::RELATIVE) + self.absolute;
        let distance_allowance = Self::DISTANCE_RELATIVE_TO_EXTENT * extent + self.absolute;
        let euclidean_reach = (DIM as f64).sqrt() * self.axis_reach * (1.0 + Self::RELATIVE);
        initial_distance - distance_allowance - tmax * relative_motion > euclidean_reach
    }

    /// Whether at every time of `[0, tmax]` some axis keeps every point of one primitive
    /// farther than `axis_reach` from every point of the other along it.
    ///
    /// On axis $k$, a point of the first primitive minus a point of the second lies at time
    /// $t$ in $[l + t\,\dot l, h + t\,\dot h]$ with $l = \min a - \max b$ over the t0
    /// coordinates, $\dot l = \min \Delta a - \max \Delta b$ over the displacements (and $h$,
    /// $\dot h$ the other way round). The times at which that interval, widened by the
    /// reach, contains 0 form an interval; the pair is apart when these intervals of the
    /// axes and $[0, t_{max}]$ have nothing in common. Each quotient is widened outwards by
    /// a few units in the last place (the rounding of $l$, $\dot l$, ... is in the reach).
    fn apart_on_an_axis<const DIM: usize>(
        &self,
        x_t0: &[[f64; DIM]; 4],
        x_t1: &[[f64; DIM]; 4],
        first: usize,
        count: usize,
        tmax: f64,
    ) -> bool {
        let down = |t: f64| t * (1.0 - 4.0 * f64::EPSILON) - 1e-300;
        let up = |t: f64| t * (1.0 + 4.0 * f64::EPSILON) + 1e-300;
        let (mut t_low, mut t_high) = (0.0_f64, tmax);
        for k in 0..DIM {
            let range = |vertices: std::ops::Range<usize>| {
                let (mut x, mut dx) = ([f64::INFINITY, f64::NEG_INFINITY], [f64::INFINITY, f64::NEG_INFINITY]);
                for j in vertices {
                    let (position, displacement) = (x_t0[j][k], x_t1[j][k] - x_t0[j][k]);
                    x = [x[0].min(position), x[1].max(position)];
                    dx = [dx[0].min(displacement), dx[1].max(displacement)];
                }
                (x, dx)
            };
            let ((a, da), (b, db)) = (range(0..first), range(first..count));
            let (lower, lower_rate) = (a[0] - b[1] - self.axis_reach, da[0] - db[1]);
            let (upper, upper_rate) = (a[1] - b[0] + self.axis_reach, da[1] - db[0]);
            // lower + t lower_rate <= 0 ...
            if lower > 0.0 {
                if lower_rate >= 0.0 {
                    return true;
                }
                t_low = t_low.max(down(lower / -lower_rate));
            } else if lower_rate > 0.0 {
                t_high = t_high.min(up(-lower / lower_rate));
            }
            // ... and upper + t upper_rate >= 0.
            if upper < 0.0 {
                if upper_rate <= 0.0 {
                    return true;
                }
                t_low = t_low.max(down(-upper / upper_rate));
            } else if upper_rate < 0.0 {
                t_high = t_high.min(up(upper / -upper_rate));
            }
        }
        t_low > t_high
    }
}

/// Whether the triangle `(t0, t1, t2)` is too thin to trust the rounding bound of its
/// distance: $|e_1 \times e_2|^2 < 10^{-8} |e_1|^2 |e_2|^2$ (an angle below $10^{-4}$).
fn thin_triangle(t0: &Vector3<f64>, t1: &Vector3<f64>, t2: &Vector3<f64>) -> bool {
    let (e1, e2) = (t1 - t0, t2 - t0);
    !(e1.cross(&e2).norm_squared() >= 1e-8 * e1.norm_squared() * e2.norm_squared())
}

impl Default for TightInclusionCcd {
    fn default() -> Self {
        Self::new(Self::DEFAULT_TOLERANCE, Self::DEFAULT_MAX_ITERATIONS, Self::DEFAULT_CONSERVATIVE_RESCALING)
    }
}

/// Fails unless `min_distance` is finite and at least 0 and `tmax` is in `[0, 1]`.
pub(crate) fn check_query(min_distance: f64, tmax: f64) -> Result<()> {
    if !(min_distance >= 0.0 && min_distance.is_finite()) {
        return Err(Error::OutOfRange {
            name: "min_distance".into(),
            reason: format!("must be finite and at least 0, got {min_distance}"),
        });
    }
    if !(0.0..=1.0).contains(&tmax) {
        return Err(Error::OutOfRange { name: "tmax".into(), reason: format!("must be in [0, 1], got {tmax}") });
    }
    Ok(())
}

/// Fails naming the first non-finite coordinate (before any distance is computed from it).
fn check_points<const DIM: usize>(names: &[&str], points: &[&SVector<f64, DIM>]) -> Result<()> {
    for (name, point) in names.iter().zip(points) {
        crate::error::check_finite(name, point.as_slice())?;
    }
    Ok(())
}

impl NarrowPhaseCcd for TightInclusionCcd {
    fn validate(&self) -> Result<()> {
        check_positive("tolerance", self.tolerance)?;
        if self.max_iterations == 0 {
            return Err(Error::OutOfRange {
                name: "max_iterations".into(),
                reason: "must be at least 1, got 0".into(),
            });
        }
        let s = self.conservative_rescaling;
        if !(s > 0.0 && s <= 1.0) {
            return Err(Error::OutOfRange {
                name: "conservative_rescaling".into(),
                reason: format!("must be in (0, 1], got {s}"),
            });
        }
        Ok(())
    }

    fn point_point_ccd<const DIM: usize>(
        &self,
        p0_t0: &SVector<f64, DIM>,
        p1_t0: &SVector<f64, DIM>,
        p0_t1: &SVector<f64, DIM>,
        p1_t1: &SVector<f64, DIM>,
        min_distance: f64,
        tmax: f64,
    ) -> Result<Option<f64>> {
        self.query::<PointPoint, DIM>(
            &["p0_t0", "p1_t0", "p0_t1", "p1_t1"],
            &[p0_t0, p1_t0, p0_t1, p1_t1],
            1,
            || point_point_distance(p0_t0, p1_t0),
            || false,
            min_distance,
            tmax,
        )
    }

    fn point_edge_ccd<const DIM: usize>(
        &self,
        p_t0: &SVector<f64, DIM>,
        e0_t0: &SVector<f64, DIM>,
        e1_t0: &SVector<f64, DIM>,
        p_t1: &SVector<f64, DIM>,
        e0_t1: &SVector<f64, DIM>,
        e1_t1: &SVector<f64, DIM>,
        min_distance: f64,
        tmax: f64,
    ) -> Result<Option<f64>> {
        self.query::<PointEdge, DIM>(
            &["p_t0", "e0_t0", "e1_t0", "p_t1", "e0_t1", "e1_t1"],
            &[p_t0, e0_t0, e1_t0, p_t1, e0_t1, e1_t1],
            1,
            || point_edge_distance(p_t0, e0_t0, e1_t0, PointEdgeDistanceType::AUTO),
            || false,
            min_distance,
            tmax,
        )
    }

    fn edge_edge_ccd(
        &self,
        ea0_t0: &Vector3<f64>,
        ea1_t0: &Vector3<f64>,
        eb0_t0: &Vector3<f64>,
        eb1_t0: &Vector3<f64>,
        ea0_t1: &Vector3<f64>,
        ea1_t1: &Vector3<f64>,
        eb0_t1: &Vector3<f64>,
        eb1_t1: &Vector3<f64>,
        min_distance: f64,
        tmax: f64,
    ) -> Result<Option<f64>> {
        self.query::<EdgeEdge, 3>(
            &["ea0_t0", "ea1_t0", "eb0_t0", "eb1_t0", "ea0_t1", "ea1_t1", "eb0_t1", "eb1_t1"],
            &[ea0_t0, ea1_t0, eb0_t0, eb1_t0, ea0_t1, ea1_t1, eb0_t1, eb1_t1],
            2,
            || edge_edge_distance(ea0_t0, ea1_t0, eb0_t0, eb1_t0, EdgeEdgeDistanceType::AUTO),
            || false,
            min_distance,
            tmax,
        )
    }

    fn point_triangle_ccd(
        &self,
        p_t0: &Vector3<f64>,
        t0_t0: &Vector3<f64>,
        t1_t0: &Vector3<f64>,
        t2_t0: &Vector3<f64>,
        p_t1: &Vector3<f64>,
        t0_t1: &Vector3<f64>,
        t1_t1: &Vector3<f64>,
        t2_t1: &Vector3<f64>,
        min_distance: f64,
        tmax: f64,
    ) -> Result<Option<f64>> {
        self.query::<PointTriangle, 3>(
            &["p_t0", "t0_t0", "t1_t0", "t2_t0", "p_t1", "t0_t1", "t1_t1", "t2_t1"],
            &[p_t0, t0_t0, t1_t0, t2_t0, p_t1, t0_t1, t1_t1, t2_t1],
            1,
            || point_triangle_distance(p_t0, t0_t0, t1_t0, t2_t0, PointTriangleDistanceType::AUTO),
            || thin_triangle(t0_t0, t1_t0, t2_t0),
            min_distance,
            tmax,
        )
    }
}
