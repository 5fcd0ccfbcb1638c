//! Sparse Cholesky solves of Newton systems, reusing the symbolic factorization while the
//! sparsity pattern holds.

use faer::Side;
use faer::linalg::solvers::Solve;
use faer::sparse::SparseColMat;
use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};

/// A sparse $LL^T$ solver that keeps the last symbolic factorization (elimination tree,
/// fill-reducing ordering) with the pattern it was computed for: a matrix with the same
/// pattern only pays the numeric factorization.
#[derive(Default)]
pub(crate) struct CholeskySolver {
    cached: Option<(Vec<usize>, Vec<usize>, SymbolicLlt<usize>)>,
    /// How many symbolic factorizations were computed (a diagnostic).
    pub(crate) symbolic_factorizations: usize,
}

impl CholeskySolver {
    /// Solves $A x = b$ for a symmetric positive-definite `matrix` (its lower triangle is
    /// read); `None` if the matrix is not numerically positive definite.
    pub(crate) fn solve(&mut self, matrix: &SparseColMat<usize, f64>, rhs: &[f64]) -> Option<Vec<f64>> {
        let symbolic = matrix.symbolic();
        let same = matches!(&self.cached, Some((col_ptr, row_idx, _))
            if col_ptr.as_slice() == symbolic.col_ptr() && row_idx.as_slice() == symbolic.row_idx());
        if !same {
            let factorization = SymbolicLlt::try_new(symbolic, Side::Lower).ok()?;
            self.cached = Some((symbolic.col_ptr().to_vec(), symbolic.row_idx().to_vec(), factorization));
            self.symbolic_factorizations += 1;
        }
        let (_, _, factorization) = self.cached.as_ref()?;
        // Sequential: the Newton systems of a simulation are a few thousand dofs, where faer's
        // parallel numeric factorization measured slower (5.3 vs 7.3 ms on a 729-vertex cube).
        let llt =
            with_sequential_faer(|| Llt::try_new_with_symbolic(factorization.clone(), matrix.as_ref(), Side::Lower))
                .ok()?;
        let mut x = faer::Mat::from_fn(rhs.len(), 1, |i, _| rhs[i]);
        llt.solve_in_place(x.as_mut());
        let solution: Vec<f64> = (0..rhs.len()).map(|i| x[(i, 0)]).collect();
        solution.iter().all(|v| v.is_finite()).then_some(solution)
    }
}

/// Runs `f` with faer's global parallelism set to sequential, restoring it after.
fn with_sequential_faer<T>(f: impl FnOnce() -> T) -> T {
    let previous = faer::get_global_parallelism();
    faer::set_global_parallelism(faer::Par::Seq);
    let result = f();
    faer::set_global_parallelism(previous);
    result
}
