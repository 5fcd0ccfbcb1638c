//! Gathering the pairs found by parallel tasks into one vector.

use rayon::prelude::*;

use super::Aabb;

/// Runs `task(t, &mut state, &mut out)` for every `t < num_tasks` in parallel and
/// concatenates the outputs.
///
/// Each rayon job owns one scratch `state` from `init` and one growing output vector (not one
/// per task or per pair); the parts are joined once at the end with the exact total capacity.
pub(crate) fn collect_pairs_with<S, I, T>(
    num_tasks: usize,
    min_tasks_per_job: usize,
    init: I,
    task: T,
) -> Vec<[usize; 2]>
where
    S: Send,
    I: Fn() -> S + Sync,
    T: Fn(usize, &mut S, &mut Vec<[usize; 2]>) + Sync,
{
    let parts: std::collections::LinkedList<Vec<[usize; 2]>> = (0..num_tasks)
        .into_par_iter()
        .with_min_len(min_tasks_per_job.max(1))
        .fold(
            // Boxed, so a large scratch state is not copied as the fold hands it from task to task.
            || (Box::new(init()), Vec::new()),
            |(mut state, mut out), t| {
                task(t, &mut state, &mut out);
                (state, out)
            },
        )
        .map(|(_, out)| out)
        .collect();
    let total = parts.iter().map(Vec::len).sum();
    // Copied in parallel: the output's fresh pages fault in as they are first written, and
    // on one thread those faults and the copy left the other workers idle.
    let mut pairs = vec![[0, 0]; total];
    let mut rest = pairs.as_mut_slice();
    let copies: Vec<_> = parts.iter().map(|part| (take_front(&mut rest, part.len()), part)).collect();
    copies.into_par_iter().for_each(|(to, part)| to.copy_from_slice(part));
    pairs
}

/// The first `len` items of `slice`, which keeps the rest.
pub(crate) fn take_front<'a, T>(slice: &mut &'a mut [T], len: usize) -> &'a mut [T] {
    let (front, rest) = std::mem::take(slice).split_at_mut(len);
    *slice = rest;
    front
}

/// The pairs in lexicographic order, by a counting sort on the first index (below
/// `num_first`) and a sort of each first index's few second indices: much faster than a
/// comparison sort of the whole list.
pub(crate) fn sort_pairs(pairs: Vec<[usize; 2]>, num_first: usize) -> Vec<[usize; 2]> {
    let mut starts = vec![0_usize; num_first + 1];
    for pair in &pairs {
        starts[pair[0] + 1] += 1;
    }
    for k in 1..starts.len() {
        starts[k] += starts[k - 1];
    }
    let mut sorted = vec![[0, 0]; pairs.len()];
    for pair in pairs {
        sorted[starts[pair[0]]] = pair;
        starts[pair[0]] += 1;
    }
    sorted.par_chunk_by_mut(|a, b| a[0] == b[0]).for_each(|run| run.sort_unstable());
    sorted
}

/// [`collect_pairs_with`] for tasks that need no scratch state.
pub(crate) fn collect_pairs<T>(num_tasks: usize, min_tasks_per_job: usize, task: T) -> Vec<[usize; 2]>
where
    T: Fn(usize, &mut Vec<[usize; 2]>) + Sync,
{
    collect_pairs_with(num_tasks, min_tasks_per_job, || (), |t, _, out| task(t, out))
}

/// The two boxes' overlap test on every axis but `skip_axis` (already known to overlap).
#[inline]
pub(crate) fn overlaps_except<const DIM: usize>(a: &Aabb<DIM>, b: &Aabb<DIM>, skip_axis: usize) -> bool {
    (0..DIM).all(|axis| axis == skip_axis || (a.min[axis] <= b.max[axis] && b.min[axis] <= a.max[axis]))
}

/// The two sides of a query as one set of boxes (for `Within` the second side is empty).
#[derive(Clone, Copy)]
pub(crate) struct JoinedBoxes<'a, const DIM: usize> {
    pub first: &'a [Aabb<DIM>],
    pub second: &'a [Aabb<DIM>],
}

impl<'a, const DIM: usize> JoinedBoxes<'a, DIM> {
    pub fn new(pairs: super::BoxPairs<'a, DIM>) -> Self {
        match pairs {
            super::BoxPairs::Within(boxes) => Self { first: boxes, second: &[] },
            super::BoxPairs::Between(first, second) => Self { first, second },
        }
    }

    #[inline]
    pub fn len(&self) -> usize {
        self.first.len() + self.second.len()
    }
}
