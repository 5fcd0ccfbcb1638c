use nalgebra::allocator::Allocator;
use nalgebra::{DMatrix, DefaultAllocator, Dim, Dyn, OMatrix, SymmetricEigen};

/// Replace each eigenvalue λ of the symmetric matrix `a` (lower triangle read) by
/// `map(λ)` and rebuild $V \operatorname{diag}(\mathrm{map}(λ)) V^T$.
///
/// When `map` changes no computed eigenvalue the input is returned exactly (not a rounded
/// reconstruction of it), so a matrix safely inside the cone is a fixed point; one with an
/// eigenvalue at rounding level of 0 may be rebuilt to rounding error. Non-finite input,
/// or the (never observed) non-convergence of the QR iteration, gives a matrix of NaN.
///
/// The decomposition runs on a dynamic copy: nalgebra's fixed-size `SymmetricEigen` needs a
/// `DimSub<U1>` bound that every caller generic over the stencil size would have to repeat,
/// for about 15 % of speed on a 12x12 matrix.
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
