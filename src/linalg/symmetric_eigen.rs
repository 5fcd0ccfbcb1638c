use nalgebra::allocator::Allocator;
use nalgebra::{DMatrix, DefaultAllocator, Dim, Dyn, OMatrix, SymmetricEigen};

use super::small_symmetric_eigen::symmetric_eigen;

/// The largest matrix decomposed by [`symmetric_eigen`] (fixed-size, on the stack); larger
/// ones go to nalgebra's `SymmetricEigen`.
const LARGEST_FIXED: usize = 12;

/// Eigenvalues and eigenvectors of a matrix of at most [`LARGEST_FIXED`] rows: `vectors[e]`
/// (its first n entries) belongs to `values[e]`.
pub(crate) type Small = ([f64; LARGEST_FIXED], [[f64; LARGEST_FIXED]; LARGEST_FIXED]);

/// [`symmetric_eigen`] of the symmetric `n x n` matrix `a` (column-major): `None` if it did
/// not converge, or if `n` is 0 or above [`LARGEST_FIXED`].
pub(crate) fn small_eigen(n: usize, a: &[f64]) -> Option<Small> {
    fn run<const M: usize>(a: &[f64]) -> Option<Small> {
        let matrix: [[f64; M]; M] = std::array::from_fn(|col| std::array::from_fn(|row| a[col * M + row]));
        let (values, vectors) = symmetric_eigen(&matrix)?;
        let mut out: Small = ([0.0; LARGEST_FIXED], [[0.0; LARGEST_FIXED]; LARGEST_FIXED]);
        out.0[..M].copy_from_slice(&values);
        for (row, vector) in out.1.iter_mut().zip(&vectors) {
            row[..M].copy_from_slice(vector);
        }
        Some(out)
    }
    macro_rules! sizes {
        ($($m:literal),*) => {
            match n {
                $($m => run::<$m>(a),)*
                _ => None,
            }
        };
    }
    sizes!(1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12)
}

/// Replace each eigenvalue λ of the symmetric matrix `a` (lower triangle read) by
/// `map(λ)` and rebuild $V \operatorname{diag}(\mathrm{map}(λ)) V^T$.
///
/// When `map` changes no computed eigenvalue the input is returned exactly (not a rounded
/// reconstruction of it), so a matrix safely inside the cone is a fixed point; one with an
/// eigenvalue at rounding level of 0 may be rebuilt to rounding error. Non-finite input,
/// or the (never observed) non-convergence of the QR iteration, gives a matrix of NaN.
///
/// Matrices of up to 12 rows (every stencil's) are decomposed by the fixed-size
/// [`symmetric_eigen`], in a fraction of the time of nalgebra's generic `SymmetricEigen`,
/// which takes the larger ones (on a dynamic copy: its fixed-size version needs a
/// `DimSub<U1>` bound that every caller generic over the size would have to repeat).
pub(crate) fn map_eigenvalues<R>(a: &OMatrix<f64, R, R>, map: impl Fn(f64) -> f64) -> OMatrix<f64, R, R>
where
    R: Dim,
    DefaultAllocator: Allocator<R, R>,
{
    let n = a.nrows();
    let (rows, columns) = a.shape_generic();
    let mut lower = a.clone();
    lower.fill_upper_triangle_with_lower_triangle();
    if n == 0 {
        return lower;
    }
    if !lower.iter().all(|v| v.is_finite()) {
        return lower.map(|_| f64::NAN);
    }
    if n <= LARGEST_FIXED {
        let Some((values, vectors)) = small_eigen(n, lower.as_slice()) else {
            return lower.map(|_| f64::NAN);
        };
        let mapped = values.map(&map);
        if mapped[..n] == values[..n] {
            return lower;
        }
        // V diag(μ) Vᵀ, lower triangle, mirrored: symmetric exactly.
        let mut result = lower.map(|_| 0.0);
        for (vector, &mu) in vectors.iter().zip(&mapped).take(n) {
            if mu == 0.0 {
                continue;
            }
            for col in 0..n {
                let scaled = mu * vector[col];
                for row in col..n {
                    result[(row, col)] += scaled * vector[row];
                }
            }
        }
        result.fill_upper_triangle_with_lower_triangle();
        return result;
    }
    let dynamic = DMatrix::from_column_slice(n, n, lower.as_slice());
    // nalgebra's own `new` iterates without bound; 30 sweeps per eigenvalue is far beyond
    // what the implicit QR needs.
    let Some(eigen) = SymmetricEigen::<f64, Dyn>::try_new(dynamic, f64::EPSILON, 30 * n + 100) else {
        return lower.map(|_| f64::NAN);
    };
    let mapped = eigen.eigenvalues.map(&map);
    if mapped == eigen.eigenvalues {
        return lower;
    }
    let vectors = &eigen.eigenvectors;
    let mut scaled = vectors.clone();
    for (mut column, lambda) in scaled.column_iter_mut().zip(mapped.iter()) {
        column *= *lambda;
    }
    let result = scaled * vectors.transpose();
    // V diag V^T is symmetric in exact arithmetic; take its lower triangle to make it so.
    OMatrix::from_fn_generic(rows, columns, |i, j| if i >= j { result[(i, j)] } else { result[(j, i)] })
}
