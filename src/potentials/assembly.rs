//! Summing per-stencil energies, gradients and Hessians into global ones, in parallel.
//!
//! Each routine evaluates a local function on every stencil's row-flattened positions
//! (gathered from the flat row-major `vertices`), then scatters the results by the
//! stencil's vertex ids. The local results are computed in parallel into one buffer per call
//! (per chunk of stencils for Hessians); Hessians are summed straight into a compressed
//! sparse column matrix whose pattern is built first from the stencils' vertex ids.

use faer::sparse::{SparseColMat, SymbolicSparseColMat};
use nalgebra::{SMatrix, SVector};
use rayon::prelude::*;

use crate::collisions::{Stencil, scatter_add};
use crate::error::{Error, Result};
use crate::linalg::{PSDProjectionMethod, project_to_psd, project_to_psd_translation_invariant};

/// $\sum_k$ `local(stencil_k, x_k)`.
pub fn sum_local_values<const N: usize, S: Stencil>(
    stencils: &[S],
    vertices: &[f64],
    local: impl Fn(&S, &SVector<f64, N>) -> f64 + Sync,
) -> f64 {
    if stencils.len() < SEQUENTIAL_BELOW {
        return stencils.iter().map(|s| local(s, &s.gather::<N>(vertices))).sum();
    }
    stencils.par_iter().with_min_len(MIN_CHEAP_PER_JOB).map(|s| local(s, &s.gather::<N>(vertices))).sum()
}

/// Stencils per rayon job for values and gradients: a kernel costs ~100 ns, so finer jobs
/// spend more on scheduling (and on waking threads of a loaded machine) than on work.
const MIN_CHEAP_PER_JOB: usize = 1024;

/// Lists shorter than this are summed on the calling thread: two jobs' worth of cheap
/// kernels cost less than waking another thread.
const SEQUENTIAL_BELOW: usize = 2 * MIN_CHEAP_PER_JOB;

/// Adds every `local(stencil_k, x_k)` (a gradient over the stencil) into the dense
/// `gradient` (flat row-major, like `vertices`).
pub fn add_local_gradients<const N: usize, S: Stencil>(
    stencils: &[S],
    vertices: &[f64],
    local: impl Fn(&S, &SVector<f64, N>) -> SVector<f64, N> + Sync,
    gradient: &mut [f64],
) {
    if stencils.len() < SEQUENTIAL_BELOW {
        // No buffer of local gradients: each is added as soon as it is computed.
        for s in stencils {
            scatter_add(s.vertex_ids(), &local(s, &s.gather::<N>(vertices)), gradient);
        }
        return;
    }
    let mut locals: Vec<SVector<f64, N>> = Vec::new();
    stencils
        .par_iter()
        .with_min_len(MIN_CHEAP_PER_JOB)
        .map(|s| local(s, &s.gather::<N>(vertices)))
        .collect_into_vec(&mut locals);
    for (s, g) in stencils.iter().zip(&locals) {
        scatter_add(s.vertex_ids(), g, gradient);
    }
}

/// Stencils per job of [`ValueSum`] and [`GradientSum`]: ~50-200 ns kernels make a job of
/// 25-100 us, long against scheduling, short enough for two threads to share a few thousand
/// stencils evenly.
const JOB: usize = 512;

/// A sum of local values over several stencil lists (of different sizes `N`) computed in
/// one parallel region: every list is cut into jobs of [`JOB`] stencils and all jobs of all
/// lists are shared by the threads at once, so one fork-join serves the whole collision
/// set (rather than one per list, each of which wakes the pool and waits for it), and short
/// lists are spread as well as long ones. Jobs are summed in list order, so the total does
/// not depend on how the work was split.
pub struct ValueSum<'a> {
    jobs: Vec<Box<dyn Fn() -> f64 + Sync + 'a>>,
    stencils: usize,
}

impl<'a> ValueSum<'a> {
    /// No lists yet.
    pub fn new() -> Self {
        Self { jobs: Vec::new(), stencils: 0 }
    }

    /// Adds $\sum_k$ `local(stencil_k, x_k)` over `stencils` (positions gathered from the
    /// flat row-major `vertices`).
    pub fn add<const N: usize, S: Stencil + Sync>(
        &mut self,
        stencils: &'a [S],
        vertices: &'a [f64],
        local: impl Fn(&S, &SVector<f64, N>) -> f64 + Sync + Copy + 'a,
    ) {
        self.add_each(stencils, move |s| local(s, &s.gather::<N>(vertices)));
    }

    /// Adds $\sum_k$ `local(stencil_k)` over `stencils` (for kernels that read the positions
    /// themselves).
    pub fn add_each<S: Sync>(&mut self, stencils: &'a [S], local: impl Fn(&S) -> f64 + Sync + Copy + 'a) {
        self.stencils += stencils.len();
        for chunk in stencils.chunks(JOB) {
            self.jobs.push(Box::new(move || chunk.iter().map(local).sum::<f64>()));
        }
    }

    /// The total, on the calling thread for fewer than [`SEQUENTIAL_BELOW`] stencils.
    pub fn total(self) -> f64 {
        if self.stencils < SEQUENTIAL_BELOW {
            return self.jobs.iter().map(|job| job()).sum();
        }
        let mut sums = Vec::new();
        self.jobs.par_iter().with_max_len(1).map(|job| job()).collect_into_vec(&mut sums);
        sums.iter().sum()
    }
}

impl Default for ValueSum<'_> {
    fn default() -> Self {
        Self::new()
    }
}

/// One job of a [`GradientSum`]: its stencils' local gradients, then their scatter.
trait GradientJob: Sync {
    /// The local gradients, concatenated.
    fn compute(&self) -> Vec<f64>;
    /// Adds `locals` (from [`GradientJob::compute`]) at the stencils' vertices.
    fn scatter(&self, locals: &[f64], gradient: &mut [f64]);
}

struct GradientChunk<'a, const N: usize, S, F> {
    stencils: &'a [S],
    vertices: &'a [f64],
    local: F,
}

impl<const N: usize, S, F> GradientJob for GradientChunk<'_, N, S, F>
where
    S: Stencil + Sync,
    F: Fn(&S, &SVector<f64, N>) -> SVector<f64, N> + Sync,
{
    fn compute(&self) -> Vec<f64> {
        let mut locals = Vec::with_capacity(self.stencils.len() * N);
        for s in self.stencils {
            locals.extend_from_slice((self.local)(s, &s.gather::<N>(self.vertices)).as_slice());
        }
        locals
    }

    fn scatter(&self, locals: &[f64], gradient: &mut [f64]) {
        for (s, g) in self.stencils.iter().zip(locals.chunks_exact(N)) {
            scatter_add(s.vertex_ids(), &SVector::<f64, N>::from_column_slice(g), gradient);
        }
    }
}

/// A dense gradient summed from local gradients over several stencil lists in one parallel
/// region (as [`ValueSum`]): the jobs' local gradients are computed in parallel and
/// scattered by one thread at a time in list order, so the result is the same however the
/// work was split (and the same as adding each local gradient in turn).
pub struct GradientSum<'a> {
    jobs: Vec<Box<dyn GradientJob + 'a>>,
    stencils: usize,
}

impl<'a> GradientSum<'a> {
    /// No lists yet.
    pub fn new() -> Self {
        Self { jobs: Vec::new(), stencils: 0 }
    }

    /// Adds every `local(stencil_k, x_k)` (a gradient over the stencil, positions gathered
    /// from the flat row-major `vertices`).
    pub fn add<const N: usize, S: Stencil + Sync>(
        &mut self,
        stencils: &'a [S],
        vertices: &'a [f64],
        local: impl Fn(&S, &SVector<f64, N>) -> SVector<f64, N> + Sync + Copy + 'a,
    ) {
        self.stencils += stencils.len();
        for chunk in stencils.chunks(JOB) {
            self.jobs.push(Box::new(GradientChunk::<N, S, _> { stencils: chunk, vertices, local }));
        }
    }

    /// Adds the sum into the dense `gradient` (flat row-major, like the vertices).
    pub fn add_to(self, gradient: &mut [f64]) {
        if self.stencils < SEQUENTIAL_BELOW {
            for job in &self.jobs {
                job.scatter(&job.compute(), gradient);
            }
            return;
        }
        // In stages: while the threads compute one stage's local gradients, one of them
        // scatters the stage before, so the sequential scatter overlaps the parallel work.
        let scatter = |jobs: &[Box<dyn GradientJob + 'a>], locals: &[Vec<f64>], gradient: &mut [f64]| {
            for (job, locals) in jobs.iter().zip(locals) {
                job.scatter(locals, gradient);
            }
        };
        let (mut done, mut locals): (&[Box<dyn GradientJob + 'a>], Vec<Vec<f64>>) = (&[], Vec::new());
        for stage in self.jobs.chunks(self.jobs.len().div_ceil(GRADIENT_STAGES)) {
            let ((), computed) = rayon::join(
                || scatter(done, &locals, gradient),
                || {
                    let mut computed = Vec::new();
                    stage.par_iter().with_max_len(1).map(|job| job.compute()).collect_into_vec(&mut computed);
                    computed
                },
            );
            (done, locals) = (stage, computed);
        }
        scatter(done, &locals, gradient);
    }
}

/// The stages of [`GradientSum::add_to`]: the last stage's scatter runs alone, and each stage
/// ends in a wait for the slower side.
const GRADIENT_STAGES: usize = 4;

impl Default for GradientSum<'_> {
    fn default() -> Self {
        Self::new()
    }
}

/// The sparsity pattern of a sum of local Hessians over stencils of mesh vertices: vertex
/// `a` couples to vertex `b` when some stencil holds both, which fills a `dim x dim` block.
///
/// Stored by vertex columns: `rows[column_starts[b]..column_starts[b + 1]]` are the
/// distinct vertices coupled to `b`, ascending. The scalar (dof) pattern follows from it,
/// so building it costs one entry per vertex pair of a stencil, not one per matrix entry.
#[derive(Clone, Debug)]
pub struct HessianPattern {
    dim: usize,
    column_starts: Vec<usize>,
    rows: Vec<usize>,
}

impl HessianPattern {
    /// The pattern of `stencils` (lists of vertex ids below `num_vertices`) for `dim`
    /// coordinates per vertex.
    pub fn new(num_vertices: usize, dim: usize, stencils: &[&[usize]]) -> Self {
        // A counting sort of the (row, column) vertex pairs by column, then each short
        // column sorted and deduplicated in place.
        let mut starts = vec![0usize; num_vertices + 1];
        for ids in stencils {
            for &b in *ids {
                starts[b + 1] += ids.len();
            }
        }
        for b in 0..num_vertices {
            starts[b + 1] += starts[b];
        }
        let mut next = starts.clone();
        let mut rows = vec![0usize; starts[num_vertices]];
        for ids in stencils {
            for &b in *ids {
                rows[next[b]..next[b] + ids.len()].copy_from_slice(ids);
                next[b] += ids.len();
            }
        }
        let mut column_starts = vec![0usize; num_vertices + 1];
        let mut kept = 0;
        for b in 0..num_vertices {
            rows[starts[b]..starts[b + 1]].sort_unstable();
            for k in starts[b]..starts[b + 1] {
                if k == starts[b] || rows[k] != rows[k - 1] {
                    rows[kept] = rows[k];
                    kept += 1;
                }
            }
            column_starts[b + 1] = kept;
        }
        rows.truncate(kept);
        Self { dim, column_starts, rows }
    }

    /// The number of rows (and columns) of the scalar matrix.
    pub fn ndof(&self) -> usize {
        (self.column_starts.len() - 1) * self.dim
    }

    /// The stored entries of the scalar matrix.
    pub fn nnz(&self) -> usize {
        self.rows.len() * self.dim * self.dim
    }

    /// Where the `dim x dim` block of vertices (`a`, `b`) starts in the column-major values,
    /// and the stride between its columns: column `b`·dim + `c` holds, for each vertex
    /// coupled to `b` in ascending order, its `dim` rows.
    fn block(&self, a: usize, b: usize) -> (usize, usize) {
        self.find_block(a, b).expect("the stencil was in the pattern")
    }

    /// [`Self::block`], or `None` if the pair is not in the pattern.
    fn find_block(&self, a: usize, b: usize) -> Option<(usize, usize)> {
        let (start, end) = (*self.column_starts.get(b)?, *self.column_starts.get(b + 1)?);
        let slot = self.rows[start..end].binary_search(&a).ok()?;
        Some((self.dim * (self.dim * start + slot), self.dim * (end - start)))
    }

    /// Where the blocks of the stencil of vertices `ids` lie in the values, for
    /// [`HessianAssembly::add_local_hessians_at`]; `None` if a pair of them is not in the
    /// pattern. For a fixed pattern (a mesh's elements) these are found once, so that each
    /// assembly scatters without searching.
    pub fn stencil_blocks<const K: usize>(&self, ids: &[usize; K]) -> Option<StencilBlocks<K>> {
        let mut blocks = StencilBlocks { first: [[0; K]; K], stride: [0; K] };
        for (kb, &b) in ids.iter().enumerate() {
            for (ka, &a) in ids.iter().enumerate() {
                let (first, stride) = self.find_block(a, b)?;
                blocks.first[kb][ka] = first;
                blocks.stride[kb] = stride;
            }
        }
        Some(blocks)
    }
}

/// Where the `dim x dim` blocks of a stencil of `K` vertices lie in the values of a
/// [`HessianAssembly`] on one [`HessianPattern`] ([`HessianPattern::stencil_blocks`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StencilBlocks<const K: usize> {
    /// `first[kb][ka]`: the value index of entry (0, 0) of the block of vertices (`ka`, `kb`).
    first: [[usize; K]; K],
    /// `stride[kb]`: the distance between consecutive columns of vertex `kb`'s blocks.
    stride: [usize; K],
}

/// A sparse Hessian summed from local Hessians on a fixed [`HessianPattern`].
#[derive(Clone, Debug)]
pub struct HessianAssembly {
    pattern: HessianPattern,
    values: Vec<f64>,
}

/// Stencils whose local Hessians are computed (in parallel) before being scattered: bounds
/// the buffer of local matrices.
const CHUNK: usize = 4096;

/// Fewer local Hessians than this are scattered on the calling thread.
const PARALLEL_SCATTER_FROM: usize = 256;

/// Calls `scatter(lo, part)` on disjoint parts of the `values` of `pattern`, in parallel
/// when there are `work` local Hessians or more: each part is the values of a range of
/// vertex columns, starting at value index `lo`, and about the same size. The caller adds
/// into `part` only the columns it holds, so every entry still receives its terms in the
/// order of the stencils, on one thread: the sum is the same, to the bit, whatever the
/// number of threads.
fn for_each_column_range(
    values: &mut [f64],
    pattern: &HessianPattern,
    work: usize,
    scatter: impl Fn(usize, &mut [f64]) + Sync,
) {
    let parts = if work < PARALLEL_SCATTER_FROM { 1 } else { rayon::current_num_threads() };
    if parts <= 1 {
        scatter(0, values);
        return;
    }
    let d2 = pattern.dim * pattern.dim;
    let total = values.len();
    let mut pieces = Vec::with_capacity(parts);
    let (mut rest, mut lo) = (values, 0);
    for p in 1..parts {
        // The first vertex column starting at or after the p-th fraction of the values.
        let target = p * total / parts;
        let b = pattern.column_starts.partition_point(|&start| start * d2 < target);
        let cut = pattern.column_starts.get(b).map_or(total, |&start| start * d2).max(lo);
        let (head, tail) = rest.split_at_mut(cut - lo);
        pieces.push((lo, head));
        (rest, lo) = (tail, cut);
    }
    pieces.push((lo, rest));
    pieces.into_par_iter().for_each(|(lo, part)| scatter(lo, part));
}

impl HessianAssembly {
    /// The zero matrix on `pattern`.
    pub fn new(pattern: HessianPattern) -> Self {
        let values = vec![0.0; pattern.nnz()];
        Self { pattern, values }
    }

    /// Adds every `local(stencil_k, x_k)` (a Hessian over the stencil, positions gathered
    /// from the flat row-major `vertices`), projected by `psd` first. Every stencil must be
    /// one the pattern was built from.
    pub fn add_local_hessians<const N: usize, S: Stencil>(
        &mut self,
        stencils: &[S],
        vertices: &[f64],
        local: impl Fn(&S, &SVector<f64, N>) -> SMatrix<f64, N, N> + Sync,
        psd: PSDProjectionMethod,
    ) {
        self.add_local_hessians_with(stencils, vertices, local, psd, false);
    }

    /// [`HessianAssembly::add_local_hessians`] for local energies invariant under translating
    /// the stencil's points together (those of distances, as barriers): each projection then
    /// runs in the basis orthogonal to translations (12x12 becomes 9x9, see
    /// `project_to_psd_translation_invariant`), to rounding the same projected matrix.
    pub fn add_translation_invariant_local_hessians<const N: usize, S: Stencil>(
        &mut self,
        stencils: &[S],
        vertices: &[f64],
        local: impl Fn(&S, &SVector<f64, N>) -> SMatrix<f64, N, N> + Sync,
        psd: PSDProjectionMethod,
    ) {
        self.add_local_hessians_with(stencils, vertices, local, psd, true);
    }

    fn add_local_hessians_with<const N: usize, S: Stencil>(
        &mut self,
        stencils: &[S],
        vertices: &[f64],
        local: impl Fn(&S, &SVector<f64, N>) -> SMatrix<f64, N, N> + Sync,
        psd: PSDProjectionMethod,
        translation_invariant: bool,
    ) {
        let dim = self.pattern.dim;
        let mut hessians: Vec<SMatrix<f64, N, N>> = Vec::with_capacity(CHUNK.min(stencils.len()));
        for chunk in stencils.chunks(CHUNK) {
            chunk
                .par_iter()
                .with_min_len(64)
                .map(|s| {
                    let hessian = local(s, &s.gather::<N>(vertices));
                    if psd == PSDProjectionMethod::None {
                        hessian
                    } else if translation_invariant {
                        project_to_psd_translation_invariant(&hessian, dim, psd)
                    } else {
                        project_to_psd(&hessian, psd)
                    }
                })
                .collect_into_vec(&mut hessians);
            let pattern = &self.pattern;
            let d2 = dim * dim;
            for_each_column_range(&mut self.values, pattern, chunk.len(), |lo, part| {
                for (s, hessian) in chunk.iter().zip(&hessians) {
                    let ids = s.vertex_ids();
                    for (kb, &b) in ids.iter().enumerate() {
                        let start = d2 * pattern.column_starts[b];
                        if start < lo || start >= lo + part.len() {
                            continue;
                        }
                        for (ka, &a) in ids.iter().enumerate() {
                            let (first, stride) = pattern.block(a, b);
                            for c in 0..dim {
                                let local = &hessian.as_slice()[(kb * dim + c) * N + ka * dim..][..dim];
                                let global = &mut part[first + c * stride - lo..][..dim];
                                global.iter_mut().zip(local).for_each(|(g, l)| *g += l);
                            }
                        }
                    }
                }
            });
        }
    }

    /// Adds `local(k)`, the (already projected, if wanted) Hessian of the `k`-th stencil of
    /// `K` vertices, at the blocks `blocks[k]` ([`HessianPattern::stencil_blocks`] of this
    /// assembly's pattern), for every `k`; the local Hessians are computed in parallel.
    /// Fails if `N` is not `K` times the pattern's dimension. Panics if `blocks` come from a
    /// pattern with fewer values.
    pub fn add_local_hessians_at<const N: usize, const K: usize>(
        &mut self,
        blocks: &[StencilBlocks<K>],
        local: impl Fn(usize) -> SMatrix<f64, N, N> + Sync,
    ) -> Result<()> {
        let dim = self.pattern.dim;
        if N != K * dim {
            return Err(Error::Shape {
                name: "local".into(),
                expected: format!("{K} x {dim} rows and columns (stencils of {K} vertices in {dim} dimensions)"),
                got: format!("{N}"),
            });
        }
        let mut hessians: Vec<SMatrix<f64, N, N>> = Vec::with_capacity(CHUNK.min(blocks.len()));
        for (c, chunk) in blocks.chunks(CHUNK).enumerate() {
            (c * CHUNK..c * CHUNK + chunk.len())
                .into_par_iter()
                .with_min_len(64)
                .map(&local)
                .collect_into_vec(&mut hessians);
            for_each_column_range(&mut self.values, &self.pattern, chunk.len(), |lo, part| {
                for (stencil, hessian) in chunk.iter().zip(&hessians) {
                    for kb in 0..K {
                        // All of vertex kb's blocks lie in its columns: in this part or not.
                        if stencil.first[kb][0] < lo || stencil.first[kb][0] >= lo + part.len() {
                            continue;
                        }
                        let stride = stencil.stride[kb];
                        for c in 0..dim {
                            let column = &hessian.as_slice()[(kb * dim + c) * N..][..N];
                            for ka in 0..K {
                                let global = &mut part[stencil.first[kb][ka] + c * stride - lo..][..dim];
                                global.iter_mut().zip(&column[ka * dim..][..dim]).for_each(|(g, l)| *g += l);
                            }
                        }
                    }
                }
            });
        }
        Ok(())
    }

    /// The assembled `ndof x ndof` matrix.
    pub fn into_sparse(self) -> SparseColMat<usize, f64> {
        let HessianPattern { dim, column_starts, rows } = self.pattern;
        let ndof = (column_starts.len() - 1) * dim;
        let mut column_pointers = Vec::with_capacity(ndof + 1);
        let mut row_indices = Vec::with_capacity(self.values.len());
        column_pointers.push(0);
        for b in 0..column_starts.len() - 1 {
            let coupled = &rows[column_starts[b]..column_starts[b + 1]];
            for _ in 0..dim {
                row_indices.extend(coupled.iter().flat_map(|a| a * dim..(a + 1) * dim));
                column_pointers.push(row_indices.len());
            }
        }
        let symbolic = SymbolicSparseColMat::new_checked(ndof, ndof, column_pointers, None, row_indices);
        SparseColMat::new(symbolic, self.values)
    }
}
