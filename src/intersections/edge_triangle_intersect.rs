//! Exact test of whether a segment and a triangle in space share a point.

use std::cmp::Ordering;

use super::predicates::orient3d_filtered;
use super::{orient2d, orient3d, segment_segment_intersect};

/// Whether the closed segment `(e0, e1)` and the closed triangle `(t0, t1, t2)` share at
/// least one point, decided exactly.
///
/// The endpoints' sides of the triangle's plane (exact `orient3d`) rule out a segment on one
/// side; a segment crossing or touching the plane meets the triangle exactly when the three
/// orientations of its line against the triangle's edges agree in sign; a segment in the
/// plane is tested in a projection that is one-to-one on the plane.
///
/// Where the sides are not clear in floating point (the segment in or near the plane), the
/// exact sides cost far more than a test of the projection on the plane of the normal's
/// largest components: disjoint projections are disjoint sets, so that test settles most
/// such pairs first (the coplanar neighbours of a flat surface among them).
pub fn edge_triangle_intersect(e0: &[f64; 3], e1: &[f64; 3], t0: &[f64; 3], t1: &[f64; 3], t2: &[f64; 3]) -> bool {
    let filtered = [orient3d_filtered(t0, t1, t2, e0), orient3d_filtered(t0, t1, t2, e1)];
    // Where the filter leaves a side open: the axes by the normal, and whether the segment
    // and the triangle meet in the first projection (`None`: it has no area there).
    let mut projected = None;
    if let [Some(s0), Some(s1)] = filtered {
        if s0 == s1 {
            return false;
        }
    } else {
        let axes = axes_by_normal(t0, t1, t2);
        let meet = meet_in_projection(e0, e1, t0, t1, t2, axes[0]);
        if meet == Some(false) {
            return false;
        }
        projected = Some((axes, meet));
    }
    let s0 = filtered[0].unwrap_or_else(|| orient3d(t0, t1, t2, e0));
    let s1 = filtered[1].unwrap_or_else(|| orient3d(t0, t1, t2, e1));
    if s0 == s1 && s0 != Ordering::Equal {
        return false;
    }
    if s0 == Ordering::Equal && s1 == Ordering::Equal {
        // The filter never answers `Equal`, so the first projection has been tried.
        let (axes, first) = projected.unwrap_or_else(|| {
            let axes = axes_by_normal(t0, t1, t2);
            (axes, meet_in_projection(e0, e1, t0, t1, t2, axes[0]))
        });
        return coplanar_intersect(e0, e1, t0, t1, t2, axes, first);
    }
    let signs = [orient3d(e0, e1, t0, t1), orient3d(e0, e1, t1, t2), orient3d(e0, e1, t2, t0)];
    !(signs.contains(&Ordering::Greater) && signs.contains(&Ordering::Less))
}

/// The segment and triangle lying in one plane: projected on a coordinate plane in which
/// the triangle keeps a nonzero (exact) area, a projection that is one-to-one on the
/// triangle's plane ([`meet_in_projection`], on the `axes` of [`axes_by_normal`] in turn,
/// `first` the verdict on the first). A triangle with no such projection is degenerate (its
/// corners collinear or equal): it is the union of its edges, tested against the segment in
/// space.
fn coplanar_intersect(
    e0: &[f64; 3],
    e1: &[f64; 3],
    t0: &[f64; 3],
    t1: &[f64; 3],
    t2: &[f64; 3],
    axes: [usize; 3],
    first: Option<bool>,
) -> bool {
    if let Some(meet) =
        first.or_else(|| axes[1..].iter().find_map(|&drop| meet_in_projection(e0, e1, t0, t1, t2, drop)))
    {
        return meet;
    }
    let t = [t0, t1, t2];
    (0..3).any(|k| segments_intersect(e0, e1, t[k], t[(k + 1) % 3]))
}

/// The three axes in the order of the triangle's floating-point normal components,
/// largest first: the coordinate planes on which the triangle most likely keeps its area
/// (only the exact orientation in [`meet_in_projection`] decides).
fn axes_by_normal(t0: &[f64; 3], t1: &[f64; 3], t2: &[f64; 3]) -> [usize; 3] {
    let u: [f64; 3] = std::array::from_fn(|k| t1[k] - t0[k]);
    let v: [f64; 3] = std::array::from_fn(|k| t2[k] - t0[k]);
    let normal = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
    let mut axes = [0, 1, 2];
    axes.sort_by(|&i, &j| normal[j].abs().total_cmp(&normal[i].abs()));
    axes
}

/// Whether the projections of the segment and the triangle without coordinate `drop` share
/// a point (exact orientations); `None` when the projected triangle has no area.
fn meet_in_projection(
    e0: &[f64; 3],
    e1: &[f64; 3],
    t0: &[f64; 3],
    t1: &[f64; 3],
    t2: &[f64; 3],
    drop: usize,
) -> Option<bool> {
    let t = [project(t0, drop), project(t1, drop), project(t2, drop)];
    if orient2d(&t[0], &t[1], &t[2]) == Ordering::Equal {
        return None;
    }
    let (a, b) = (project(e0, drop), project(e1, drop));
    Some(
        inside_triangle(&t, &a)
            || inside_triangle(&t, &b)
            || (0..3).any(|k| segment_segment_intersect(&a, &b, &t[k], &t[(k + 1) % 3])),
    )
}

/// Whether `p` lies in the closed triangle `t` of nonzero area (exact orientations).
fn inside_triangle(t: &[[f64; 2]; 3], p: &[f64; 2]) -> bool {
    let signs = [orient2d(&t[0], &t[1], p), orient2d(&t[1], &t[2], p), orient2d(&t[2], &t[0], p)];
    !(signs.contains(&Ordering::Greater) && signs.contains(&Ordering::Less))
}

/// `p` without its coordinate `drop`.
fn project(p: &[f64; 3], drop: usize) -> [f64; 2] {
    match drop {
        0 => [p[1], p[2]],
        1 => [p[0], p[2]],
        _ => [p[0], p[1]],
    }
}

/// Whether the closed segments `(a0, a1)` and `(b0, b1)` in space share a point, decided
/// exactly: they must be coplanar, and then meet in a coordinate projection that is
/// one-to-one on the points' affine hull. A projection is one-to-one there exactly when it
/// keeps the hull's dimension, and one always does (a plane's normal and a line's direction
/// each have a nonzero component to keep), so the projection of largest dimension is one.
fn segments_intersect(a0: &[f64; 3], a1: &[f64; 3], b0: &[f64; 3], b1: &[f64; 3]) -> bool {
    if orient3d(a0, a1, b0, b1) != Ordering::Equal {
        return false;
    }
    let flat = |drop: usize| [a0, a1, b0, b1].map(|p| project(p, drop));
    let drop = (0..3).max_by_key(|&drop| affine_dimension(&flat(drop))).unwrap_or(2);
    let [p0, p1, q0, q1] = flat(drop);
    segment_segment_intersect(&p0, &p1, &q0, &q1)
}

/// The dimension (0, 1 or 2) of the affine hull of four points in the plane, exactly.
fn affine_dimension(points: &[[f64; 2]; 4]) -> usize {
    let triples = [[0, 1, 2], [0, 1, 3], [0, 2, 3], [1, 2, 3]];
    if triples.iter().any(|&[i, j, k]| orient2d(&points[i], &points[j], &points[k]) != Ordering::Equal) {
        2
    } else if points.iter().any(|p| p != &points[0]) {
        1
    } else {
        0
    }
}
