//! Sparse Cholesky solves of Newton systems, reusing the symbolic factorization while the
//! sparsity pattern holds.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::solvers::Solve;
use faer::sparse::SparseColMat;
use faer::sparse::linalg::cholesky::{LltRef, SymbolicCholesky, factorize_symbolic_cholesky};
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::{Conj, Par, Side};

/// A sparse $LL^T$ solver that keeps the last symbolic factorization (elimination tree,
/// fill-reducing ordering) with the pattern it was computed for: a matrix with the same
/// pattern only pays the numeric factorization.
///
/// The numeric factorization and the triangular solves run sequentially, asked of faer per
/// call (its `Par` argument) rather than through its global parallelism setting, which
/// several simulations on threads at once would race on: the Newton systems of a simulation
/// are a few thousand dofs, where faer's parallel factorization measured slower (5.3 vs 7.3
/// ms on a 729-vertex cube).
#[derive(Default)]
pub(crate) struct CholeskySolver {
    cached: Option<Factorization>,
    /// How many symbolic factorizations were computed (a diagnostic).
    pub(crate) symbolic_factorizations: usize,
}

/// A symbolic factorization with the pattern it is for, and the buffers of its numeric
/// factorization (kept: the same sizes serve every matrix of the pattern).
struct Factorization {
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    symbolic: SymbolicCholesky<usize>,
    values: Vec<f64>,
    scratch: MemBuffer,
    /// Whether `values` hold the factor of the last matrix solved (its numeric factorization
    /// succeeded).
    factored: bool,
}

impl CholeskySolver {
    /// Solves $A x = b$ for a symmetric positive-definite `matrix` (its lower triangle is
    /// read); `None` if the matrix is not numerically positive definite.
    pub(crate) fn solve(&mut self, matrix: &SparseColMat<usize, f64>, rhs: &[f64]) -> Option<Vec<f64>> {
        let pattern = matrix.symbolic();
        let same = matches!(&self.cached, Some(f)
            if f.col_ptr.as_slice() == pattern.col_ptr() && f.row_idx.as_slice() == pattern.row_idx());
        if !same {
            // faer's defaults (its own choice of ordering and of simplicial or supernodal),
            // as its high-level `SymbolicLlt` takes them.
            let symbolic =
                factorize_symbolic_cholesky(pattern, Side::Lower, Default::default(), Default::default()).ok()?;
            let scratch = symbolic
                .factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default())
                .or(symbolic.solve_in_place_scratch::<f64>(1, Par::Seq));
            self.cached = Some(Factorization {
                col_ptr: pattern.col_ptr().to_vec(),
                row_idx: pattern.row_idx().to_vec(),
                values: vec![0.0; symbolic.len_val()],
                scratch: MemBuffer::try_new(scratch).ok()?,
                factored: false,
                symbolic,
            });
            self.symbolic_factorizations += 1;
        }
        let f = self.cached.as_mut()?;
        f.factored = false;
        let llt = f
            .symbolic
            .factorize_numeric_llt::<f64>(
                &mut f.values,
                matrix.as_ref(),
                Side::Lower,
                Default::default(),
                Par::Seq,
                MemStack::new(&mut f.scratch),
                Default::default(),
            )
            .ok()?;
        let x =
            solve_column(rhs, |x| llt.solve_in_place_with_conj(Conj::No, x, Par::Seq, MemStack::new(&mut f.scratch)));
        f.factored = true;
        x
    }

    /// Solves with the factor of the last matrix [`Self::solve`] factored (no factorization);
    /// `None` if it has none.
    pub(crate) fn solve_with_last_factor(&mut self, rhs: &[f64]) -> Option<Vec<f64>> {
        let f = self.cached.as_mut().filter(|f| f.factored)?;
        let llt = LltRef::new(&f.symbolic, &f.values);
        solve_column(rhs, |x| llt.solve_in_place_with_conj(Conj::No, x, Par::Seq, MemStack::new(&mut f.scratch)))
    }

    /// [`Self::solve`], or where the matrix is not positive definite (an exact, unprojected
    /// Hessian can be indefinite) faer's sparse LU; `None` if that fails too.
    pub(crate) fn solve_or_lu(&mut self, matrix: &SparseColMat<usize, f64>, rhs: &[f64]) -> Option<Vec<f64>> {
        if let Some(x) = self.solve(matrix, rhs) {
            return Some(x);
        }
        let lu = Lu::try_new_with_symbolic(SymbolicLu::try_new(matrix.symbolic()).ok()?, matrix.as_ref()).ok()?;
        solve_column(rhs, |x| lu.solve_in_place(x))
    }
}

/// `rhs` as a column solved in place by `solve`; `None` unless every entry is finite.
fn solve_column(rhs: &[f64], solve: impl FnOnce(faer::MatMut<'_, f64>)) -> Option<Vec<f64>> {
    let mut x = faer::Mat::from_fn(rhs.len(), 1, |i, _| rhs[i]);
    solve(x.as_mut());
    let solution: Vec<f64> = (0..rhs.len()).map(|i| x[(i, 0)]).collect();
    solution.iter().all(|v| v.is_finite()).then_some(solution)
}
