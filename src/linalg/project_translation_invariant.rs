//! PSD projection of the Hessian of a translation-invariant stencil energy in the reduced
//! basis orthogonal to translations.

use nalgebra::SMatrix;

use super::symmetric_eigen::small_eigen;
use super::{PSDProjectionMethod, project_to_psd};

/// The Helmert basis of the vectors of $\mathbb{R}^K$ orthogonal to $(1, \dots, 1)$: row
/// $r < K - 1$ is $(1, \dots, 1, -(r + 1), 0, \dots, 0) / \sqrt{(r + 1)(r + 2)}$ ($r + 1$
/// ones). The rows are orthonormal.
pub(crate) fn helmert(k: usize) -> [[f64; 4]; 3] {
    let mut h = [[0.0; 4]; 3];
    for (r, row) in h.iter_mut().enumerate().take(k - 1) {
        let scale = 1.0 / (((r + 1) * (r + 2)) as f64).sqrt();
        for entry in row.iter_mut().take(r + 1) {
            *entry = scale;
        }
        row[r + 1] = -((r + 1) as f64) * scale;
    }
    h
}

/// The shift, relative to the trace, of the positive-definiteness test.
const PD_SHIFT: f64 = 1e-13;

/// Whether the symmetric `m x m` matrix `b + shift I` (`b` column-major, `m <= 9`) has a
/// Cholesky factorization with positive pivots.
fn is_positive_definite(m: usize, b: &[f64], shift: f64) -> bool {
    let mut l = [0.0; 81];
    for j in 0..m {
        let mut pivot = b[j * m + j] + shift;
        for k in 0..j {
            pivot -= l[k * m + j] * l[k * m + j];
        }
        if !(pivot > 0.0) {
            return false;
        }
        let root = pivot.sqrt();
        l[j * m + j] = root;
        for i in j + 1..m {
            let mut value = b[j * m + i];
            for k in 0..j {
                value -= l[k * m + i] * l[k * m + j];
            }
            l[j * m + i] = value / root;
        }
    }
    true
}

/// [`project_to_psd`] of the symmetric Hessian `a` (lower triangle read) of an energy of
/// `N / dim` points in `dim` dimensions that is invariant under translating all points
/// together, so that `a` annihilates the `dim` translations.
///
/// With $Q$ the orthonormal basis $H \otimes I_{dim}$ of the complement of the translations
/// ($H$ the Helmert basis, [`helmert`]), $a = Q^T (Q a Q^T) Q$, and the eigenpairs of $a$ are
/// those of the smaller $B = Q a Q^T$ (mapped by $Q^T$) plus zeros on the translations. So
/// projecting $B$ and mapping back gives the projection of $a$ to rounding (the translation
/// eigenvalues of a computed `a` are rounding-level, clamped or not), at about
/// $((K - 1)/K)^3$ of the cost of the full decomposition. When the map changes no eigenvalue
/// of $B$, `a` is returned exactly (symmetrised from its lower triangle), like
/// [`project_to_psd`].
///
/// Stencils of more than 4 points, of one point, or of more than 3 dimensions go to
/// [`project_to_psd`].
pub(crate) fn project_to_psd_translation_invariant<const N: usize>(
    a: &SMatrix<f64, N, N>,
    dim: usize,
    method: PSDProjectionMethod,
) -> SMatrix<f64, N, N> {
    let k = if dim == 0 { 0 } else { N / dim };
    if method == PSDProjectionMethod::None || !(2..=4).contains(&k) || !(1..=3).contains(&dim) || k * dim != N {
        return project_to_psd(a, method);
    }
    let mut lower = *a;
    lower.fill_upper_triangle_with_lower_triangle();
    if !lower.iter().all(|v| v.is_finite()) {
        return lower.map(|_| f64::NAN);
    }
    let h = helmert(k);
    let m = (k - 1) * dim;
    // Q is m x N with Q[(r, c), (i, c)] = h[r][i]: rows indexed r * dim + c.
    // First a Qᵀ (N x m): column (r, c) of it is Σ_i h[r][i] a[:, (i, c)].
    let mut aq = [0.0; 12 * 9];
    for r in 0..k - 1 {
        for c in 0..dim {
            let column = &mut aq[(r * dim + c) * N..][..N];
            for i in 0..k {
                let w = h[r][i];
                if w != 0.0 {
                    let source = lower.column(i * dim + c);
                    for (out, value) in column.iter_mut().zip(source.iter()) {
                        *out += w * value;
                    }
                }
            }
        }
    }
    // B = Q (a Qᵀ) (m x m, column-major): B[(s, c'), col] = Σ_j h[s][j] aq[(j, c'), col].
    let mut b = [0.0; 81];
    for col in 0..m {
        let column = &aq[col * N..][..N];
        for s in 0..k - 1 {
            for c in 0..dim {
                let mut sum = 0.0;
                for j in 0..k {
                    sum += h[s][j] * column[j * dim + c];
                }
                b[col * m + s * dim + c] = sum;
            }
        }
    }
    project_reduced(&mut b[..m * m], k, dim, method, lower)
}

/// The projection of a translation-invariant Hessian $a$ of `k` points in `dim` dimensions
/// from its reduced block $B = Q a Q^T$ (`b`, `m x m` column-major, $m = (k - 1)$ `dim`,
/// symmetric to rounding; [`project_to_psd_translation_invariant`]); `unprojected` is $a$
/// (symmetric), returned if the projection leaves it unchanged.
/// `method` must not be [`PSDProjectionMethod::None`] and `b` must be finite.
pub(crate) fn project_reduced<const N: usize>(
    b: &mut [f64],
    k: usize,
    dim: usize,
    method: PSDProjectionMethod,
    unprojected: SMatrix<f64, N, N>,
) -> SMatrix<f64, N, N> {
    let m = (k - 1) * dim;
    let h = helmert(k);
    // Symmetrise exactly: the two triangles differ by rounding.
    for col in 0..m {
        for row in col + 1..m {
            let mean = 0.5 * (b[col * m + row] + b[row * m + col]);
            b[col * m + row] = mean;
            b[row * m + col] = mean;
        }
    }
    // A positive-definite B maps no eigenvalue: a Cholesky factorization proves it at a
    // fraction of the decomposition's cost. The shift by 1e-13 of the trace lets through
    // PSD matrices whose zero eigenvalues came out of rounding a little negative (an element at
    // rest), which the projection would move by less than that.
    if is_positive_definite(m, &b[..m * m], PD_SHIFT * (0..m).map(|j| b[j * m + j].abs()).sum::<f64>()) {
        return unprojected;
    }
    let Some((values, vectors)) = small_eigen(m, &b[..m * m]) else {
        return SMatrix::from_element(f64::NAN);
    };
    let mapped = values.map(|lambda| method.map_eigenvalue(lambda));
    if mapped[..m] == values[..m] {
        return unprojected;
    }
    // W = Qᵀ V (N x m): W[(i, c), e] = Σ_r h[r][i] V[(r, c), e]; result = W diag(μ) Wᵀ.
    let mut result = SMatrix::<f64, N, N>::zeros();
    let mut w = [0.0; N];
    for (e, &mu) in mapped[..m].iter().enumerate() {
        if mu == 0.0 {
            continue;
        }
        let v = &vectors[e][..m];
        for i in 0..k {
            for c in 0..dim {
                let mut sum = 0.0;
                for r in 0..k - 1 {
                    sum += h[r][i] * v[r * dim + c];
                }
                w[i * dim + c] = sum;
            }
        }
        for col in 0..N {
            let scaled = mu * w[col];
            for row in col..N {
                result[(row, col)] += scaled * w[row];
            }
        }
    }
    result.fill_upper_triangle_with_lower_triangle();
    result
}
