//! Eigen-decomposition of small fixed-size symmetric matrices: Householder reduction to
//! tridiagonal form, then the implicit symmetric QR iteration with Wilkinson shifts (Golub and
//! Van Loan, *Matrix Computations*, 4th ed., algorithms 8.3.1 and 8.3.3).
//!
//! Written for the reduced blocks of the PSD projections (sizes 1 to 9), where it takes a
//! fraction of the time of nalgebra's generic `SymmetricEigen`: with the size a constant, every
//! loop has fixed bounds and the matrix stays in a stack array.

/// The eigenvalues and orthonormal eigenvectors of the symmetric `M x M` matrix `a` (both
/// triangles read, so `a` must be symmetric): `(values, vectors)` with `vectors[e]` the unit
/// eigenvector of `values[e]`, in no particular order. `None` if `a` has a non-finite entry or
/// the iteration did not converge in `30 M` steps (never observed: the Wilkinson-shifted
/// iteration converges for every symmetric tridiagonal matrix).
///
/// Backward stable: the computed pairs are exact for a matrix within a small multiple of
/// `M² ε ‖a‖` of `a`, and the vectors are orthonormal to a small multiple of `M² ε`.
pub(crate) fn symmetric_eigen<const M: usize>(a: &[[f64; M]; M]) -> Option<([f64; M], [[f64; M]; M])> {
    // The largest magnitude, in four lanes for speed; a non-finite entry fails `<= MAX`.
    let mut lanes = [0.0_f64; 4];
    let mut finite = true;
    for (i, v) in a.as_flattened().iter().enumerate() {
        let lane = &mut lanes[i % 4];
        *lane = if v.abs() > *lane { v.abs() } else { *lane };
        finite &= v.abs() <= f64::MAX;
    }
    let largest = lanes[0].max(lanes[1]).max(lanes[2].max(lanes[3]));
    let mut vectors = [[0.0; M]; M];
    for (e, row) in vectors.iter_mut().enumerate() {
        row[e] = 1.0;
    }
    if !finite {
        return None;
    }
    if largest == 0.0 {
        return Some(([0.0; M], vectors));
    }
    // Work on a scaled by the power of two (exact) that brings its largest entry into [1, 2):
    // no square below can overflow, and underflow only touches entries below 1e-150 of the
    // largest.
    let exponent = (largest.to_bits() >> 52) as i64;
    let scale = f64::from_bits(((2046 - exponent).max(1) as u64) << 52);
    let mut t = *a;
    for v in t.as_flattened_mut() {
        *v *= scale;
    }
    let (mut diagonal, mut off) = tridiagonalize(&mut t, &mut vectors);
    if !tridiagonal_qr(&mut diagonal, &mut off, &mut vectors) {
        return None;
    }
    for value in &mut diagonal {
        *value /= scale;
    }
    Some((diagonal, vectors))
}

/// Reduces the symmetric `t` to tridiagonal form by Householder reflections `H_k`, applied
/// from both sides: returns the diagonal and the off-diagonal (`off[i]` couples `i` and
/// `i + 1`; `off[M - 1]` is unused), and multiplies the rows of `q` (the transposed
/// eigenvector matrix) by `H_0 … H_{M-3}` so that the columns of `qᵀ` span what the rows of
/// the tridiagonal matrix do. `t` is left overwritten.
fn tridiagonalize<const M: usize>(t: &mut [[f64; M]; M], q: &mut [[f64; M]; M]) -> ([f64; M], [f64; M]) {
    let mut off = [0.0; M];
    for k in 0..M.saturating_sub(2) {
        // x = t[k + 1.., k]; reflect it onto alpha e_1 with alpha = -sign(x_0) |x|.
        let mut v = [0.0; M];
        let mut tail = 0.0;
        for i in k + 2..M {
            v[i] = t[i][k];
            tail += v[i] * v[i];
        }
        let x0 = t[k + 1][k];
        if tail == 0.0 {
            off[k] = x0;
            continue;
        }
        let norm = (x0 * x0 + tail).sqrt();
        let alpha = if x0 > 0.0 { -norm } else { norm };
        v[k + 1] = x0 - alpha;
        let beta = 2.0 / (v[k + 1] * v[k + 1] + tail);
        off[k] = alpha;
        // The trailing block S = t[k + 1.., k + 1..] becomes H S H with H = I - beta v vᵀ:
        // p = beta S v, w = p - (beta/2)(pᵀ v) v, S -= v wᵀ + w vᵀ. The loops run over all of
        // t, for fixed bounds: v vanishes on 0..=k, and what they write there (rows and
        // columns 0..=k off the diagonal) is never read again.
        let mut p = [0.0; M];
        for i in 0..M {
            let mut sum = 0.0;
            for j in 0..M {
                sum += t[i][j] * v[j];
            }
            p[i] = beta * sum;
        }
        let mut pv = 0.0;
        for i in 0..M {
            pv += p[i] * v[i];
        }
        let half = 0.5 * beta * pv;
        let w: [f64; M] = std::array::from_fn(|i| if i > k { p[i] - half * v[i] } else { 0.0 });
        for i in 0..M {
            for j in 0..M {
                t[i][j] -= v[i] * w[j] + w[i] * v[j];
            }
        }
        // q ← H q: q -= beta v (vᵀ q). Starting from the identity, q stays the transpose of
        // H_0 … H_k.
        let mut dot = [0.0; M];
        for i in k + 1..M {
            for c in 0..M {
                dot[c] += v[i] * q[i][c];
            }
        }
        for i in k + 1..M {
            for c in 0..M {
                q[i][c] -= beta * v[i] * dot[c];
            }
        }
    }
    if M >= 2 {
        off[M - 2] = t[M - 1][M - 2];
    }
    let mut diagonal = [0.0; M];
    for (i, d) in diagonal.iter_mut().enumerate() {
        *d = t[i][i];
    }
    (diagonal, off)
}

/// Diagonalizes the symmetric tridiagonal matrix (`d`, `e`; `e[i]` couples `i` and `i + 1`) by
/// implicit QR steps with Wilkinson shifts, rotating the rows of `q` alongside; false if it did
/// not converge in `30 M` steps.
fn tridiagonal_qr<const M: usize>(d: &mut [f64; M], e: &mut [f64; M], q: &mut [[f64; M]; M]) -> bool {
    let mut steps = 0;
    let mut high = M.saturating_sub(1);
    // Deflation drops an off-diagonal entry below ε times the largest row sum of the matrix:
    // a perturbation no larger than what the reduction's rounding already made. (The test
    // relative to the two neighbouring diagonal entries took up to half again as many steps on
    // the barriers' reduced Hessians, whose spectra span many orders of magnitude.)
    let norm = (0..M).fold(0.0_f64, |m, i| m.max(d[i].abs() + e[i].abs() + if i > 0 { e[i - 1].abs() } else { 0.0 }));
    let tol = f64::EPSILON * norm;
    while high > 0 {
        for value in &mut e[..high] {
            if value.abs() <= tol {
                *value = 0.0;
            }
        }
        if e[high - 1] == 0.0 {
            high -= 1;
            continue;
        }
        let mut low = high - 1;
        while low > 0 && e[low - 1] != 0.0 {
            low -= 1;
        }
        steps += 1;
        if steps > 30 * M {
            return false;
        }
        qr_step(d, e, q, low, high);
    }
    true
}

/// One implicit symmetric QR step with Wilkinson shift on the unreduced block `low..=high`
/// (Golub and Van Loan, algorithm 8.3.2): the Givens rotation that the shifted first column
/// calls for, then the rotations that chase its bulge down the band. What each rotation hands
/// to the next stays in registers: the chain of square roots and divisions from one rotation
/// to the next bounds the step's time.
fn qr_step<const M: usize>(d: &mut [f64; M], e: &mut [f64; M], q: &mut [[f64; M]; M], low: usize, high: usize) {
    // The eigenvalue of the trailing 2x2 block closer to its last diagonal entry.
    let last = e[high - 1];
    let delta = 0.5 * (d[high - 1] - d[high]);
    let root = (delta * delta + last * last).sqrt();
    let shift = d[high] - last * last / (delta + if delta >= 0.0 { root } else { -root });
    // Rotation k turns the block [[a, b], [b, d[k + 1]]] at (k, k) so as to zero z against x:
    // first the shifted first column, then the bulge at (k - 1, k + 1) against (k - 1, k).
    let (mut a, mut b) = (d[low], e[low]);
    let (mut x, mut z) = (a - shift, b);
    for k in low..high {
        // G = [[c, s], [-s, c]] on rows k, k + 1 maps (x, z) to (r, 0); T ← G T Gᵀ. The
        // entries the next rotation needs are written with r² = x² + z² in place of c and s
        // (c s = x z / r², c² - s² = (x² - z²) / r²), so that they wait for one division and
        // no square root.
        let r2 = x * x + z * z;
        let r = r2.sqrt();
        if k > low {
            e[k - 1] = r;
        }
        let next = d[k + 1];
        // The new (k, k), (k + 1, k) and (k + 1, k + 1); r = 0 (x = z = 0) is the identity.
        let (c, s, top, off, bottom) = if r == 0.0 {
            (1.0, 0.0, a, b, next)
        } else {
            let (xz, xx, zz) = (x * z, x * x, z * z);
            let inverse = 1.0 / r2;
            let top = (xx * a + 2.0 * xz * b + zz * next) * inverse;
            let off = (xz * (next - a) + (xx - zz) * b) * inverse;
            (x / r, z / r, top, off, (zz * a - 2.0 * xz * b + xx * next) * inverse)
        };
        d[k] = top;
        (x, a) = (off, bottom);
        if k + 1 < high {
            // The bulge at (k, k + 2), and what is left of (k + 1, k + 2).
            let below = e[k + 1];
            z = s * below;
            b = c * below;
        } else {
            e[k] = x;
        }
        let (upper, lower) = q.split_at_mut(k + 1);
        for (u, w) in upper[k].iter_mut().zip(lower[0].iter_mut()) {
            let (qu, qw) = (*u, *w);
            *u = c * qu + s * qw;
            *w = c * qw - s * qu;
        }
    }
    d[high] = a;
}

#[cfg(test)]
mod tests {
    use nalgebra::{DMatrix, SymmetricEigen};
    use proptest::prelude::*;

    use super::symmetric_eigen;

    /// ‖a - Vᵀ diag(λ) V‖_max and ‖V Vᵀ - I‖_max.
    fn residuals<const M: usize>(a: &[[f64; M]; M]) -> (f64, f64) {
        let (values, vectors) = symmetric_eigen(a).expect("converges");
        let mut reconstruction = 0.0_f64;
        let mut orthogonality = 0.0_f64;
        for i in 0..M {
            for j in 0..M {
                let sum: f64 = (0..M).map(|e| values[e] * vectors[e][i] * vectors[e][j]).sum();
                reconstruction = reconstruction.max((sum - a[i][j]).abs());
                let dot: f64 = (0..M).map(|c| vectors[i][c] * vectors[j][c]).sum();
                orthogonality = orthogonality.max((dot - if i == j { 1.0 } else { 0.0 }).abs());
            }
        }
        (reconstruction, orthogonality)
    }

    #[test]
    fn diagonal_zero_and_one_by_one() {
        assert_eq!(symmetric_eigen(&[[-3.0]]).unwrap().0, [-3.0]);
        let (values, vectors) = symmetric_eigen(&[[0.0; 4]; 4]).unwrap();
        assert_eq!(values, [0.0; 4]);
        assert_eq!(vectors[2], [0.0, 0.0, 1.0, 0.0]);
        let (values, _) = symmetric_eigen(&[[2.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 5.0]]).unwrap();
        let mut sorted = values;
        sorted.sort_by(f64::total_cmp);
        assert_eq!(sorted, [-1.0, 2.0, 5.0]);
    }

    #[test]
    fn non_finite_is_none() {
        assert!(symmetric_eigen(&[[1.0, f64::NAN], [f64::NAN, 1.0]]).is_none());
        assert!(symmetric_eigen(&[[f64::INFINITY, 0.0], [0.0, 1.0]]).is_none());
    }

    #[test]
    fn graded_and_repeated_spectra() {
        // The 9x9 second-difference matrix, a matrix with a triple eigenvalue (the all-ones
        // rank-one update of the identity) and one with entries from 1e-12 to 1e12.
        let mut laplacian = [[0.0; 9]; 9];
        let mut ones = [[1.0; 9]; 9];
        let mut graded = [[0.0; 9]; 9];
        for i in 0..9 {
            laplacian[i][i] = 2.0;
            if i + 1 < 9 {
                laplacian[i][i + 1] = -1.0;
                laplacian[i + 1][i] = -1.0;
            }
            ones[i][i] += 1.0;
            for j in 0..9 {
                graded[i][j] = 10f64.powi(12 - 3 * (i + j) as i32) * if (i + j) % 3 == 0 { -1.0 } else { 1.0 };
            }
        }
        for (a, norm) in [(laplacian, 4.0), (ones, 10.0), (graded, 1e12)] {
            let (reconstruction, orthogonality) = residuals(&a);
            assert!(reconstruction <= 1e-14 * norm, "{reconstruction}");
            assert!(orthogonality <= 1e-14, "{orthogonality}");
        }
        let (values, _) = symmetric_eigen(&laplacian).unwrap();
        let mut sorted = values;
        sorted.sort_by(f64::total_cmp);
        for (k, value) in sorted.iter().enumerate() {
            let exact = 2.0 - 2.0 * (std::f64::consts::PI * (k + 1) as f64 / 10.0).cos();
            assert!((value - exact).abs() <= 1e-14, "{value} {exact}");
        }
    }

    /// `Vᵀ diag(λ) V` for a random orthogonal V (QR of `entries`) and eigenvalues of random
    /// signs and magnitudes over `decades` decades, some repeated.
    fn with_spectrum<const M: usize>(
        entries: &[f64],
        magnitudes: &[f64],
        repeats: &[bool],
        decades: f64,
    ) -> [[f64; M]; M] {
        let q = DMatrix::from_column_slice(M, M, &entries[..M * M]).qr().q();
        let mut values = [0.0; M];
        for e in 0..M {
            values[e] = if e > 0 && repeats[e] {
                values[e - 1]
            } else {
                magnitudes[e].signum() * 10f64.powf(-decades * magnitudes[e].abs())
            };
        }
        std::array::from_fn(|i| std::array::from_fn(|j| (0..M).map(|e| values[e] * q[(i, e)] * q[(j, e)]).sum()))
    }

    /// The residuals are within a small multiple of M² ε ‖a‖ (the classical bound of
    /// Householder reduction and QR; a near multiple of the identity, which takes several
    /// steps, reached 14 ε at M = 3), and the eigenvalues, sorted, within that of nalgebra's
    /// (Weyl: both are exact for matrices that close to `a`).
    fn check<const M: usize>(a: &[[f64; M]; M]) -> Result<(), TestCaseError> {
        // Exactly symmetric, as the reduced blocks are.
        let a: [[f64; M]; M] = std::array::from_fn(|i| std::array::from_fn(|j| if i >= j { a[i][j] } else { a[j][i] }));
        let norm = a.iter().map(|row| row.iter().map(|v| v.abs()).sum::<f64>()).fold(0.0, f64::max);
        let (reconstruction, orthogonality) = residuals(&a);
        let bound = 4.0 * (M * M) as f64 * f64::EPSILON;
        prop_assert!(reconstruction <= bound * norm, "reconstruction {reconstruction} of norm {norm}");
        prop_assert!(orthogonality <= bound, "orthogonality {orthogonality}");
        let mut ours = symmetric_eigen(&a).expect("converges").0;
        ours.sort_by(f64::total_cmp);
        let reference = SymmetricEigen::new(DMatrix::from_fn(M, M, |i, j| a[i][j])).eigenvalues;
        let mut reference: Vec<f64> = reference.iter().copied().collect();
        reference.sort_by(f64::total_cmp);
        for (x, y) in ours.iter().zip(&reference) {
            prop_assert!((x - y).abs() <= bound * norm, "eigenvalue {x} against nalgebra's {y}");
        }
        Ok(())
    }

    proptest! {
        #[test]
        fn decompositions_are_backward_stable(
            entries in prop::collection::vec(-1.0f64..1.0, 81),
            magnitudes in prop::collection::vec(-1.0f64..1.0, 9),
            repeats in prop::collection::vec(any::<bool>(), 9),
            decades in 0.0f64..16.0,
            scale in -200.0f64..200.0,
        ) {
            let scale = 10f64.powf(scale);
            macro_rules! sizes {
                ($($m:literal),*) => {$(
                    let mut a = with_spectrum::<$m>(&entries, &magnitudes, &repeats, decades);
                    a.iter_mut().flatten().for_each(|v| *v *= scale);
                    check(&a)?;
                    // Plain random entries, and a matrix with a zero row and column.
                    let mut b: [[f64; $m]; $m] = std::array::from_fn(|i| std::array::from_fn(|j| entries[i * $m + j] * scale));
                    check(&b)?;
                    b[0] = [0.0; $m];
                    b.iter_mut().for_each(|row| row[0] = 0.0);
                    check(&b)?;
                )*};
            }
            sizes!(1, 2, 3, 4, 6, 9);
        }
    }
}
