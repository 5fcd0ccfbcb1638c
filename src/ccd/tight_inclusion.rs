//! The inclusion-based root finder of Tight Inclusion (Wang, Ferguson, Schneider, Jiang,
//! Attene, Panozzo 2021): the earliest time at which a collision function $F(t, u, v)$ can come
//! within the minimum separation of zero, found by bisecting boxes of $(t, u, v)$.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// The collision function of a pair of primitives on linear trajectories,
/// $F(t, u, v) = $ (a point of the first primitive) $-$ (a point of the second), which vanishes
/// exactly when they touch. $F$ is linear in each of $t$, $u$, $v$ separately, so its range over
/// a box is the hull of its values at the box's corners.
pub(crate) trait CollisionFunction<const DIM: usize> {
    /// Number of parameters besides time: 0 (point-point), 1 (point-edge) or 2.
    const PARAMETERS: usize;
    /// Whether `(u, v)` are barycentric coordinates of a triangle ($u + v \le 1$) rather than
    /// a point of the unit square.
    const TRIANGLE: bool;
    /// Longest chain of floating-point operations from an input coordinate to a value of
    /// [`Self::value`], counting the three of the vertex position $x_0 + t (x_1 - x_0)$.
    const DEPTH: u32;
    /// Sum of the absolute coefficients of $F$ expanded into monomials of the input
    /// coordinates (each at most the largest coordinate, times products of $t, u, v \le 1$).
    const TERMS: f64;
    /// $F$ at parameters `(u, v)` from the vertex positions `x` at one time.
    fn value(x: &[[f64; DIM]; 4], u: f64, v: f64) -> [f64; DIM];
}

/// A box of the domain: `lower[d]..=upper[d]` for `d` = 0 (time), 1 (u), 2 (v).
#[derive(Clone, Copy, Debug)]
struct Domain {
    lower: [f64; 3],
    upper: [f64; 3],
}

impl Domain {
    /// The split point of dimension `d`, if the interval is still wide enough to split.
    fn midpoint(&self, d: usize) -> Option<f64> {
        let (lower, upper) = (self.lower[d], self.upper[d]);
        let midpoint = 0.5 * (lower + upper);
        (lower < midpoint && midpoint < upper).then_some(midpoint)
    }
}

/// Time is refined until its share of a box's width falls below this fraction of the
/// tolerance, so the returned time of impact is much closer to the contact than the
/// tolerance (about ten more bisections on the few boxes left near the contact).
const TIME_REFINEMENT: f64 = 1e-3;

/// Once a box has met the tolerance, the refinement of time may examine this many more boxes;
/// then the earliest time not yet ruled out is reported. A contact along a curve or surface
/// (parallel edges, a minimum separation) would otherwise refine every box along it.
const REFINEMENT_ITERATIONS: usize = 1000;

/// The settings of one query, already validated.
pub(crate) struct Settings {
    pub min_distance: f64,
    pub tmax: f64,
    pub tolerance: f64,
    pub max_iterations: usize,
}

/// The earliest time in `[0, tmax]` at which the primitives may come within `min_distance`,
/// or `None` when they provably stay farther apart.
///
/// A box is discarded when, on some axis, the hull of $F$ at its corners widened by the
/// floating-point error bound and by `min_distance` excludes zero (a distance at most
/// `min_distance` makes every component of $F$ at most `min_distance`). A box that cannot be
/// discarded is bisected on the dimension along which $F$ varies most, until its hull is
/// narrower than `tolerance` (or lies within `min_distance` of zero, where no sub-box could be
/// discarded either); then its earliest time is the time of impact, refined further in time
/// for at most `REFINEMENT_ITERATIONS` more boxes.
///
/// Boxes wait in a queue ordered by their earliest time, so the first box to be reported
/// starts no later than any box still waiting: its earliest time is a lower bound on every
/// root. Among boxes starting at the same time the deepest goes first, which dives to a
/// report instead of refining a whole curve or surface of contacts level by level (parallel
/// edges, a minimum separation). When `max_iterations` boxes have been examined the search
/// stops and reports a collision at the earliest time not yet ruled out, which is never later
/// than the true time of impact.
pub(crate) fn time_of_impact<F: CollisionFunction<DIM>, const DIM: usize>(
    x_t0: &[[f64; DIM]; 4],
    x_t1: &[[f64; DIM]; 4],
    settings: &Settings,
) -> Option<f64> {
    let mut displacement = [[0.0; DIM]; 4];
    let mut largest = [0.0_f64; DIM];
    for j in 0..4 {
        for k in 0..DIM {
            displacement[j][k] = x_t1[j][k] - x_t0[j][k];
            largest[k] = largest[k].max(x_t0[j][k].abs()).max(x_t1[j][k].abs());
        }
    }
    let margin = margins::<F, DIM>(&largest, settings.min_distance);

    let unit = |d: usize| if d <= F::PARAMETERS { 1.0 } else { 0.0 };
    let mut queue = BinaryHeap::new();
    queue.push(Queued { depth: 0, domain: Domain { lower: [0.0; 3], upper: [settings.tmax, unit(1), unit(2)] } });
    let mut iterations = 0;
    let mut refinement_left: Option<usize> = None;
    while let Some(Queued { depth, domain }) = queue.pop() {
        if iterations >= settings.max_iterations || refinement_left == Some(0) {
            // Every root lies in this box or one still queued, all starting no earlier.
            return Some(domain.lower[0]);
        }
        iterations += 1;
        if let Some(left) = refinement_left.as_mut() {
            *left -= 1;
        }
        if F::TRIANGLE && domain.lower[1] + domain.lower[2] > 1.0 {
            continue;
        }
        let margin = &margin;
        let min_distance = settings.min_distance;
        let Some(inclusion) = include::<F, DIM>(x_t0, &displacement, &domain, margin, min_distance) else {
            continue;
        };
        if inclusion.inside {
            return Some(domain.lower[0]);
        }
        let (d, midpoint) = match step::<F, DIM>(&domain, &inclusion, settings.tolerance) {
            Step::Report => return Some(domain.lower[0]),
            Step::Bisect(d, midpoint) => (d, midpoint),
            Step::Refine(midpoint) => {
                refinement_left.get_or_insert(REFINEMENT_ITERATIONS);
                (0, midpoint)
            }
        };
        let (mut left, mut right) = (domain, domain);
        left.upper[d] = midpoint;
        right.lower[d] = midpoint;
        queue.push(Queued { depth: depth + 1, domain: left });
        queue.push(Queued { depth: depth + 1, domain: right });
    }
    None
}

/// A box waiting in the queue; the greatest (popped first) starts earliest, then is deepest.
struct Queued {
    depth: u32,
    domain: Domain,
}

impl Ord for Queued {
    fn cmp(&self, other: &Self) -> Ordering {
        other.domain.lower[0].total_cmp(&self.domain.lower[0]).then(self.depth.cmp(&other.depth))
    }
}

impl PartialOrd for Queued {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl PartialEq for Queued {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl Eq for Queued {}

/// Per axis, how far from zero a computed corner value may be while the exact $F$ is within
/// `min_distance` of zero: the rounding error bound plus `min_distance`.
///
/// Each computed value is the exact $F$ of inputs perturbed by at most `DEPTH` roundings, so
/// its error is at most $\gamma_n$ times the sum of the monomials' magnitudes,
/// $\gamma_n = n u / (1 - n u)$, $u = 2^{-53}$ (Higham, Accuracy and Stability, ch. 3); the
/// bound is doubled, and a tiny absolute term covers gradual underflow.
fn margins<F: CollisionFunction<DIM>, const DIM: usize>(largest: &[f64; DIM], min_distance: f64) -> [f64; DIM] {
    let unit_roundoff = f64::EPSILON / 2.0;
    let n = f64::from(F::DEPTH);
    let gamma = n * unit_roundoff / (1.0 - n * unit_roundoff);
    let mut margin = [0.0; DIM];
    for k in 0..DIM {
        let rounding = 2.0 * gamma * F::TERMS * largest[k] + 1e-300;
        // The sum itself rounds; widening by a few units in the last place keeps it above
        // the exact sum.
        margin[k] = (rounding + min_distance) * (1.0 + 4.0 * f64::EPSILON);
    }
    margin
}

/// What the corners of a box say about $F$ on it.
struct Inclusion {
    /// Largest width of the hull of $F$ over the undecided axes (those whose hull does not
    /// lie within `min_distance` of zero).
    width: f64,
    /// Whether the hull lies within `min_distance` of zero on every axis, so that no part of
    /// the box could ever be discarded.
    inside: bool,
    /// Per dimension (t, u, v), the largest change of an undecided component of $F$ along an
    /// edge of the box in that dimension.
    variation: [f64; 3],
}

/// The hull of $F$ at the corners of `domain`, or `None` when, widened by `margin`, it
/// excludes zero on some axis.
fn include<F: CollisionFunction<DIM>, const DIM: usize>(
    x_t0: &[[f64; DIM]; 4],
    displacement: &[[f64; DIM]; 4],
    domain: &Domain,
    margin: &[f64; DIM],
    min_distance: f64,
) -> Option<Inclusion> {
    // Corner `i` has t from bit 0, u from bit 1, v from bit 2.
    let corners = 2usize << F::PARAMETERS;
    let mut values = [[0.0; DIM]; 8];
    for (bit, t) in [domain.lower[0], domain.upper[0]].into_iter().enumerate() {
        let mut x = [[0.0; DIM]; 4];
        for j in 0..4 {
            for k in 0..DIM {
                x[j][k] = x_t0[j][k] + t * displacement[j][k];
            }
        }
        for i in (bit..corners).step_by(2) {
            let u = if i & 2 == 0 { domain.lower[1] } else { domain.upper[1] };
            let v = if i & 4 == 0 { domain.lower[2] } else { domain.upper[2] };
            values[i] = F::value(&x, u, v);
        }
    }
    let mut width = 0.0_f64;
    let mut undecided = [false; DIM];
    for k in 0..DIM {
        let (mut lower, mut upper) = (f64::INFINITY, f64::NEG_INFINITY);
        for value in &values[..corners] {
            lower = lower.min(value[k]);
            upper = upper.max(value[k]);
        }
        if lower > margin[k] || upper < -margin[k] {
            return None;
        }
        // An axis whose hull lies within min_distance of zero can never discard a sub-box
        // (the margin exceeds min_distance by twice the rounding error), so bisecting for it
        // is wasted work: only the other axes steer the search.
        undecided[k] = lower < -min_distance || min_distance < upper;
        if undecided[k] {
            width = width.max(upper - lower);
        }
    }
    let inside = !undecided.contains(&true);
    let mut variation = [0.0_f64; 3];
    for (d, change) in variation.iter_mut().enumerate().take(F::PARAMETERS + 1) {
        for i in (0..corners).filter(|i| i & (1 << d) == 0) {
            for k in (0..DIM).filter(|&k| undecided[k]) {
                *change = change.max((values[i | (1 << d)][k] - values[i][k]).abs());
            }
        }
    }
    Some(Inclusion { width, inside, variation })
}

/// What to do with a box that could not be discarded.
enum Step {
    /// Bisect dimension `.0` at `.1`: the hull is wider than the tolerance.
    Bisect(usize, f64),
    /// Bisect time at `.0`: the hull meets the tolerance but time is refined further.
    Refine(f64),
    /// Report the box's earliest time: it meets the tolerance or cannot be split.
    Report,
}

/// While the hull is wider than `tolerance` the dimension along which $F$ changes most is
/// bisected; then time alone, until its change is below `TIME_REFINEMENT * tolerance`.
fn step<F: CollisionFunction<DIM>, const DIM: usize>(domain: &Domain, inclusion: &Inclusion, tolerance: f64) -> Step {
    if inclusion.width > tolerance {
        let mut split: Option<(usize, f64)> = None;
        for d in 0..=F::PARAMETERS {
            if let Some(midpoint) = domain.midpoint(d)
                && split.is_none_or(|(best, _)| inclusion.variation[d] > inclusion.variation[best])
            {
                split = Some((d, midpoint));
            }
        }
        return split.map_or(Step::Report, |(d, midpoint)| Step::Bisect(d, midpoint));
    }
    match domain.midpoint(0) {
        Some(midpoint) if inclusion.variation[0] > TIME_REFINEMENT * tolerance => Step::Refine(midpoint),
        _ => Step::Report,
    }
}
