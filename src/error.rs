//! The error type of every fallible call: each variant names the argument and what is wrong.

/// What went wrong, in terms a user can act on.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// An argument has the wrong length or shape.
    #[error("{name}: expected {expected}, got {got}")]
    Shape {
        /// The argument's name.
        name: String,
        /// The shape expected, in words (e.g. "3 coordinates").
        expected: String,
        /// The shape received.
        got: String,
    },
    /// An argument holds NaN or an infinity.
    #[error("{name}: entry {index} is {value}, every coordinate must be finite")]
    NotFinite {
        /// The argument's name.
        name: String,
        /// Flat index of the first offending entry.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// An argument is out of its valid range (e.g. dhat <= 0).
    #[error("{name}: {reason}")]
    OutOfRange {
        /// The argument's name.
        name: String,
        /// Why the value is not accepted.
        reason: String,
    },
    /// A connectivity array (edges, faces, tetrahedra) refers to a vertex that does not exist.
    #[error(
        "{name}: row {index} refers to vertex {value}, but there are only {len} vertices (valid indices are 0..{len})"
    )]
    IndexOutOfRange {
        /// The argument's name.
        name: String,
        /// The offending row.
        index: usize,
        /// The vertex index found in that row.
        value: usize,
        /// The number of vertices, one past the largest valid index.
        len: usize,
    },
    /// An iterative solve (a simulation step's Newton method or line search) stopped without
    /// converging; whatever state it started from is kept unchanged.
    #[error("{what} did not converge: {reason}")]
    NotConverged {
        /// What was being solved (e.g. "step 12").
        what: String,
        /// Why it stopped, with the numbers that tell.
        reason: String,
    },
    /// A file could not be opened, read or written (missing, a directory, no permission...).
    #[error("{path}: {reason}")]
    FileAccess {
        /// The file's path.
        path: String,
        /// What the system reported.
        reason: String,
        /// The system's error number, if any (Python raises the matching `OSError` subclass).
        os_error: Option<i32>,
    },
    /// A mesh file was read but is truncated or malformed.
    #[error("{path}: {reason}")]
    MeshFile {
        /// The file's path (or `<memory>` for bytes parsed directly).
        path: String,
        /// What is wrong, with the line or element where it was found.
        reason: String,
    },
}

/// Shorthand for results of diffipc.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Fails with [`Error::NotFinite`] naming `name` at the first NaN or infinite entry.
pub fn check_finite(name: &str, values: &[f64]) -> Result<()> {
    if all_finite(values) {
        return Ok(());
    }
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(index) => Err(Error::NotFinite { name: name.to_owned(), index, value: values[index] }),
    }
}

/// Whether every entry is finite, branch-free so that it vectorises: `v * 0` is 0 for
/// finite `v` and NaN for infinities and NaNs, and a sum of zeros stays 0 while one NaN makes
/// it NaN. Eight independent sums let the compiler keep them in vector registers (float
/// addition is not reassociated for it). A validation of every vertex on every potential
/// call then costs far less than the potential itself.
#[inline]
pub fn all_finite(values: &[f64]) -> bool {
    let mut sums = [0.0f64; 8];
    let mut chunks = values.chunks_exact(8);
    for chunk in &mut chunks {
        for (s, v) in sums.iter_mut().zip(chunk) {
            *s += v * 0.0;
        }
    }
    let tail = chunks.remainder().iter().fold(0.0, |s, v| s + v * 0.0);
    sums.iter().sum::<f64>() + tail == 0.0
}

/// The largest `dhat` and `dmin` accepted. The barrier computes fourth powers of distances up
/// to `dhat + dmin` (the squared distance's activation, squared again), which overflow `f64`
/// beyond `2^256` (about 1.2e77); a scene that large needs smaller units.
pub const MAX_BARRIER_DISTANCE: f64 = 1e75;

/// Fails with [`Error::OutOfRange`] unless `dhat` is positive and at most
/// [`MAX_BARRIER_DISTANCE`].
pub fn check_dhat(dhat: f64) -> Result<()> {
    check_positive("dhat", dhat)?;
    check_barrier_distance("dhat", dhat)
}

/// Fails with [`Error::OutOfRange`] unless `dmin` is at least 0 and at most
/// [`MAX_BARRIER_DISTANCE`].
pub fn check_dmin(dmin: f64) -> Result<()> {
    check_nonnegative("dmin", dmin)?;
    check_barrier_distance("dmin", dmin)
}

fn check_barrier_distance(name: &str, value: f64) -> Result<()> {
    if value <= MAX_BARRIER_DISTANCE {
        Ok(())
    } else {
        Err(Error::OutOfRange {
            name: name.to_owned(),
            reason: format!(
                "must be at most {MAX_BARRIER_DISTANCE:e} (the barrier's fourth powers of distances would overflow), got {value:e}"
            ),
        })
    }
}

/// Fails with [`Error::OutOfRange`] unless `value` is finite and strictly positive.
pub fn check_positive(name: &str, value: f64) -> Result<()> {
    if value > 0.0 && value.is_finite() {
        Ok(())
    } else {
        Err(Error::OutOfRange { name: name.to_owned(), reason: format!("must be positive and finite, got {value}") })
    }
}

/// Fails with [`Error::OutOfRange`] unless `value` is finite and at least 0.
pub fn check_nonnegative(name: &str, value: f64) -> Result<()> {
    if value >= 0.0 && value.is_finite() {
        Ok(())
    } else {
        Err(Error::OutOfRange { name: name.to_owned(), reason: format!("must be finite and >= 0, got {value}") })
    }
}
