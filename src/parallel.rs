//! Running a routine of several parallel loops inside the thread pool.

/// `f()` run on a thread of rayon's pool, so that the parallel loops in it start as forks
/// and joins among the pool's threads.
///
/// A parallel loop started from a thread outside the pool (a Python caller's) hands its work
/// to the pool, wakes the sleeping threads and blocks until they are done: some tens of
/// microseconds each time on a virtual machine, about what a short list's whole loop costs.
/// A routine of several loops pays that once this way instead of once per loop. Inside the
/// pool already, it just calls `f`.
pub(crate) fn in_thread_pool<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    if rayon::current_thread_index().is_some() {
        return f();
    }
    rayon::scope(|_| f())
}
