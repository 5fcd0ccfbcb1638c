//! Summing per-stencil energies, gradients and Hessians into global ones, in parallel.
//!
//! Each routine evaluates a local function on every stencil's row-flattened positions
//! (gathered from the flat row-major `vertices`), then scatters the results by the
//! stencil's vertex ids. The local results are computed in parallel into one buffer per call.

use faer::sparse::Triplet;
use nalgebra::{SMatrix, SVector};
use rayon::prelude::*;

use crate::collisions::Stencil;
use crate::linalg::{PSDProjectionMethod, project_to_psd};

/// $\sum_k$ `local(stencil_k, x_k)`.
pub fn sum_local_values<const N: usize, S: Stencil>(
    stencils: &[S],
    vertices: &[f64],
    local: impl Fn(&S, &SVector<f64, N>) -> f64 + Sync,
) -> f64 {
    stencils.par_iter().map(|s| local(s, &s.gather::<N>(vertices))).sum()
}

/// Adds every `local(stencil_k, x_k)` (a gradient over the stencil) into the dense
/// `gradient` (flat row-major, like `vertices`).
pub fn add_local_gradients<const N: usize, S: Stencil>(
    stencils: &[S],
    vertices: &[f64],
    local: impl Fn(&S, &SVector<f64, N>) -> SVector<f64, N> + Sync,
    gradient: &mut [f64],
) {
    let locals: Vec<SVector<f64, N>> = stencils.par_iter().map(|s| local(s, &s.gather::<N>(vertices))).collect();
    for (s, g) in stencils.iter().zip(&locals) {
        let ids = s.vertex_ids();
        let dim = N / ids.len();
        for (k, &v) in ids.iter().enumerate() {
            for c in 0..dim {
                gradient[v * dim + c] += g[k * dim + c];
            }
        }
    }
}

/// Appends the entries of every `local(stencil_k, x_k)` (a Hessian over the stencil),
/// projected by `psd` first, to `triplets` as (row, column, value) of the global matrix;
/// duplicates are meant to be summed when the sparse matrix is formed.
pub fn push_local_hessians<const N: usize, S: Stencil>(
    stencils: &[S],
    vertices: &[f64],
    local: impl Fn(&S, &SVector<f64, N>) -> SMatrix<f64, N, N> + Sync,
    psd: PSDProjectionMethod,
    triplets: &mut Vec<Triplet<usize, usize, f64>>,
) {
    let start = triplets.len();
    triplets.resize(start + stencils.len() * N * N, Triplet::new(0, 0, 0.0));
    triplets[start..].par_chunks_mut(N * N).zip(stencils.par_iter()).for_each(|(chunk, s)| {
        let mut hessian = local(s, &s.gather::<N>(vertices));
        if psd != PSDProjectionMethod::None {
            hessian = project_to_psd(&hessian, psd);
        }
        let ids = s.vertex_ids();
        let dim = N / ids.len();
        let global = |i: usize| ids[i / dim] * dim + i % dim;
        for j in 0..N {
            for i in 0..N {
                chunk[j * N + i] = Triplet::new(global(i), global(j), hessian[(i, j)]);
            }
        }
    });
}
