//! A triangle's plane prepared once for many exact side-of-plane tests.

use std::cmp::Ordering;

/// A triangle `(t0, t1, t2)` with the parts of the floating-point filter of
/// [`orient3d`](super::orient3d)`(t0, t1, t2, p)` that do not depend on `p`, so testing many points against one
/// triangle (every edge near it, in [`super::has_intersections`]) costs a dot product each.
///
/// $\det[t_1 - t_0, t_2 - t_0, p - t_0] = \det[p - t_0, t_1 - t_0, t_2 - t_0]$ (a cyclic
/// permutation of the rows), and the right-hand side is what `orient3d(t0, p, t1, t2)`
/// evaluates: `(p - t0) . normal` with `normal` $= (t_1 - t_0) \times (t_2 - t_0)$ rounded as
/// there, under the same error bound. So [`FacePlane::filtered_side`] decides exactly when it
/// decides at all, and callers fall back to the exact predicates when it cannot tell.
#[derive(Clone, Copy, Debug)]
pub(crate) struct FacePlane {
    origin: [f64; 3],
    normal: [f64; 3],
    /// Per axis k, `|v_j w_l| + |v_l w_j|`: the permanent's factor of `|(p - t0)_k|`.
    magnitude: [f64; 3],
}

/// The relative error bound of `orient3d`'s filter (there: Shewchuk's
/// `(7 + 56 eps) eps`, 4x safer), times the permanent.
const BOUND: f64 = 3.2e-15;

impl FacePlane {
    /// The plane of the triangle `(t0, t1, t2)`.
    #[inline]
    pub fn new(t0: &[f64; 3], t1: &[f64; 3], t2: &[f64; 3]) -> Self {
        let v: [f64; 3] = std::array::from_fn(|k| t1[k] - t0[k]);
        let w: [f64; 3] = std::array::from_fn(|k| t2[k] - t0[k]);
        let products = [[v[1] * w[2], v[2] * w[1]], [v[2] * w[0], v[0] * w[2]], [v[0] * w[1], v[1] * w[0]]];
        Self { origin: *t0, normal: products.map(|[a, b]| a - b), magnitude: products.map(|[a, b]| a.abs() + b.abs()) }
    }

    /// The side of `p` in the filter alone: `Some(sign of orient3d(t0, t1, t2, p))` when the
    /// floating-point value is beyond its error bound, `None` when only exact arithmetic can
    /// tell.
    #[inline]
    pub fn filtered_side(&self, p: &[f64; 3]) -> Option<Ordering> {
        let u: [f64; 3] = std::array::from_fn(|k| p[k] - self.origin[k]);
        let det = u[0] * self.normal[0] + u[1] * self.normal[1] + u[2] * self.normal[2];
        let permanent =
            u[0].abs() * self.magnitude[0] + u[1].abs() * self.magnitude[1] + u[2].abs() * self.magnitude[2];
        let bound = BOUND * permanent;
        if det > bound {
            Some(Ordering::Greater)
        } else if det < -bound {
            Some(Ordering::Less)
        } else {
            None
        }
    }
}

/// Whether the closed segment `(e0, e1)` surely misses the triangle of `plane`: both
/// endpoints strictly on one side of its plane, decided by the filter alone (false when the
/// filter cannot tell or the segment reaches the plane; the caller then runs the exact test).
#[inline]
pub(crate) fn surely_misses(plane: &FacePlane, e0: &[f64; 3], e1: &[f64; 3]) -> bool {
    match (plane.filtered_side(e0), plane.filtered_side(e1)) {
        (Some(s0), Some(s1)) => s0 == s1,
        _ => false,
    }
}
