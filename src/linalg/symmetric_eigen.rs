use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, DimDiff, DimSub, OMatrix, OVector, SymmetricEigen, U1};

/// Replace each eigenvalue λ of the symmetric matrix `a` (lower triangle read) by
/// `map(λ)` and rebuild $V \operatorname{diag}(\mathrm{map}(λ)) V^T$.
///
/// When `map` changes no computed eigenvalue the input is returned exactly (not a rounded
/// reconstruction of it), so a matrix safely inside the cone is a fixed point; one with an
/// eigenvalue at rounding level of 0 may be rebuilt to rounding error. Non-finite input,
/// or the (never observed) non-convergence of the QR iteration, gives a matrix of NaN.
pub(crate) fn map_eigenvalues<R>(
    a: &OMatrix<f64, R, R>,
    map: impl Fn(f64) -> f64,
) -> OMatrix<f64, R, R>
where
    R: Dim + DimSub<U1>,
    DefaultAllocator: Allocator<R, R> + Allocator<R> + Allocator<DimDiff<R, U1>>,
{
    let n = a.nrows();
    if n == 0 {
        return a.clone();
    }
    let mut lower = a.clone();
    lower.fill_upper_triangle_with_lower_triangle();
    if !lower.iter().all(|v| v.is_finite()) {
        return a.map(|_| f64::NAN);
    }
    // nalgebra's own `new` iterates without bound; 30 sweeps per eigenvalue is far beyond
    // what the implicit QR needs.
    let Some(eigen) = SymmetricEigen::try_new(lower.clone(), f64::EPSILON, 30 * n + 100) else {
        return a.map(|_| f64::NAN);
    };
    let mapped: OVector<f64, R> = eigen.eigenvalues.map(&map);
    if mapped == eigen.eigenvalues {
        return lower;
    }
    let vectors = &eigen.eigenvectors;
    let mut scaled = vectors.clone();
    for (mut column, lambda) in scaled.column_iter_mut().zip(mapped.iter()) {
        column *= *lambda;
    }
    let mut result = scaled * vectors.transpose();
    // V diag V^T is symmetric in exact arithmetic; make it so in floating point.
    result.fill_upper_triangle_with_lower_triangle();
    result
}
