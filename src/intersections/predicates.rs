//! Exact signs of the 2D and 3D orientation determinants of floating-point points.
//!
//! A floating-point evaluation decides whenever its rounding-error bound (Shewchuk 1997,
//! "Adaptive Precision Floating-Point Arithmetic and Fast Robust Geometric Predicates", with
//! a safety factor) is below the computed magnitude; otherwise the determinant is expanded
//! into a sum of exactly representable products (error-free transformations: `two_sum`,
//! `two_product` by fused multiply-add) and summed exactly into a nonoverlapping expansion,
//! whose largest component has the sign of the exact determinant. Exact unless products
//! underflow (coordinates below about 1e-100 in magnitude, other than 0).

use std::cmp::Ordering;

/// $a + b = s + e$ exactly (Knuth's two-sum).
#[inline]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bv = s - a;
    let av = s - bv;
    (s, (a - av) + (b - bv))
}

/// $a b = p + e$ exactly (barring underflow), by fused multiply-add.
#[inline]
fn two_product(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

/// The sign of the exact sum of `terms` (Shewchuk's grow-expansion, then the sign of the
/// largest nonzero component).
fn exact_sum_sign(terms: &[f64]) -> Ordering {
    let mut expansion: Vec<f64> = Vec::with_capacity(terms.len());
    // Zero terms (the rounding errors of exact differences and products, often) add nothing.
    for &term in terms.iter().filter(|&&term| term != 0.0) {
        let mut q = term;
        for component in expansion.iter_mut() {
            let (s, e) = two_sum(q, *component);
            *component = e;
            q = s;
        }
        expansion.push(q);
        // Zero components carry nothing; dropping them keeps the expansion short.
        expansion.retain(|&c| c != 0.0);
    }
    expansion.last().map_or(Ordering::Equal, |c| c.partial_cmp(&0.0).unwrap_or(Ordering::Equal))
}

/// The exact difference `a - b` as two doubles.
#[inline]
fn difference(a: f64, b: f64) -> [f64; 2] {
    let (s, e) = two_sum(a, -b);
    [s, e]
}

/// Appends the exact expansion of `sign * x * y` for two-term factors (8 doubles).
fn push_product2(out: &mut Vec<f64>, sign: f64, x: [f64; 2], y: [f64; 2]) {
    for xi in x {
        for yj in y {
            let (p, e) = two_product(xi, yj);
            out.push(sign * p);
            out.push(sign * e);
        }
    }
}

/// Appends the exact expansion of `sign * x * y * z` for two-term factors (32 doubles).
fn push_product3(out: &mut Vec<f64>, sign: f64, x: [f64; 2], y: [f64; 2], z: [f64; 2]) {
    for xi in x {
        for yj in y {
            let (p, e) = two_product(xi, yj);
            for zk in z {
                for part in [p, e] {
                    let (q, f) = two_product(part, zk);
                    out.push(sign * q);
                    out.push(sign * f);
                }
            }
        }
    }
}

/// Sign of $\det[b - a, c - a]$: `Greater` when `a, b, c` turn counter-clockwise, `Less`
/// clockwise, `Equal` when they are exactly collinear.
pub fn orient2d(a: &[f64; 2], b: &[f64; 2], c: &[f64; 2]) -> Ordering {
    let left = (b[0] - a[0]) * (c[1] - a[1]);
    let right = (b[1] - a[1]) * (c[0] - a[0]);
    let det = left - right;
    // Shewchuk's bound for this evaluation is (3 + 16 eps) eps (|left| + |right|); 4x safer.
    let bound = 1.4e-15 * (left.abs() + right.abs());
    if det.abs() > bound {
        return det.partial_cmp(&0.0).unwrap_or(Ordering::Equal);
    }
    let mut terms = Vec::with_capacity(16);
    push_product2(&mut terms, 1.0, difference(b[0], a[0]), difference(c[1], a[1]));
    push_product2(&mut terms, -1.0, difference(b[1], a[1]), difference(c[0], a[0]));
    exact_sum_sign(&terms)
}

/// Sign of $\det[b - a, c - a, d - a]$ (rows): `Equal` exactly when the four points are
/// coplanar; otherwise the sign tells on which side of the plane of `a, b, c` the point `d`
/// lies (`Greater` on the side of $(b - a) \times (c - a)$).
pub fn orient3d(a: &[f64; 3], b: &[f64; 3], c: &[f64; 3], d: &[f64; 3]) -> Ordering {
    orient3d_filtered(a, b, c, d).unwrap_or_else(|| orient3d_exact(a, b, c, d))
}

/// [`orient3d`] by its floating-point filter alone: the sign when the rounded determinant
/// is beyond its error bound (never `Equal`), `None` when only exact arithmetic can tell.
#[inline]
pub(crate) fn orient3d_filtered(a: &[f64; 3], b: &[f64; 3], c: &[f64; 3], d: &[f64; 3]) -> Option<Ordering> {
    let u: [f64; 3] = std::array::from_fn(|k| b[k] - a[k]);
    let v: [f64; 3] = std::array::from_fn(|k| c[k] - a[k]);
    let w: [f64; 3] = std::array::from_fn(|k| d[k] - a[k]);
    let cross = [v[1] * w[2] - v[2] * w[1], v[2] * w[0] - v[0] * w[2], v[0] * w[1] - v[1] * w[0]];
    let det = u[0] * cross[0] + u[1] * cross[1] + u[2] * cross[2];
    let permanent = u[0].abs() * ((v[1] * w[2]).abs() + (v[2] * w[1]).abs())
        + u[1].abs() * ((v[2] * w[0]).abs() + (v[0] * w[2]).abs())
        + u[2].abs() * ((v[0] * w[1]).abs() + (v[1] * w[0]).abs());
    // Shewchuk's bound for this evaluation is (7 + 56 eps) eps * permanent; 4x safer.
    let bound = 3.2e-15 * permanent;
    if det.abs() > bound { det.partial_cmp(&0.0) } else { None }
}

/// [`orient3d`] in exact arithmetic.
fn orient3d_exact(a: &[f64; 3], b: &[f64; 3], c: &[f64; 3], d: &[f64; 3]) -> Ordering {
    let u: [[f64; 2]; 3] = std::array::from_fn(|k| difference(b[k], a[k]));
    let v: [[f64; 2]; 3] = std::array::from_fn(|k| difference(c[k], a[k]));
    let w: [[f64; 2]; 3] = std::array::from_fn(|k| difference(d[k], a[k]));
    let mut terms = Vec::with_capacity(192);
    // det = sum over the cyclic (i, j, k) of u_i (v_j w_k - v_k w_j).
    for (i, j, k) in [(0, 1, 2), (1, 2, 0), (2, 0, 1)] {
        push_product3(&mut terms, 1.0, u[i], v[j], w[k]);
        push_product3(&mut terms, -1.0, u[i], v[k], w[j]);
    }
    exact_sum_sign(&terms)
}
