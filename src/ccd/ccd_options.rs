//! The settings shared by every continuous collision detection query.

use crate::error::{Error, Result, check_finite, check_positive};

use super::tight_inclusion::Settings;

/// Settings of a continuous collision detection query along linear trajectories from `t = 0`
/// to `t = 1`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CcdOptions {
    /// Separation to keep (a distance, not squared): a time of impact is reported when the
    /// primitives may come closer than this. At least 0.
    pub min_distance: f64,
    /// Only times in `[0, tmax]` are searched; `0 < tmax <= 1`.
    pub tmax: f64,
    /// Width, in the units of the coordinates, below which a box of the search is no longer
    /// split and its earliest time is reported. Positive.
    pub tolerance: f64,
    /// Number of boxes examined before the search stops and conservatively reports a
    /// collision at the earliest time it could not rule out. At least 1.
    pub max_iterations: usize,
}

impl Default for CcdOptions {
    /// `min_distance = 0`, `tmax = 1`, `tolerance = 1e-6`, `max_iterations = 10_000_000`
    /// (the defaults of IPC Toolkit).
    fn default() -> Self {
        Self { min_distance: 0.0, tmax: 1.0, tolerance: 1e-6, max_iterations: 10_000_000 }
    }
}

impl CcdOptions {
    /// Fails with a message naming the first setting out of its range.
    pub fn validate(&self) -> Result<()> {
        if !(self.min_distance >= 0.0 && self.min_distance.is_finite()) {
            return Err(Error::OutOfRange {
                name: "min_distance".into(),
                reason: format!("must be finite and at least 0, got {}", self.min_distance),
            });
        }
        if !(self.tmax > 0.0 && self.tmax <= 1.0) {
            return Err(Error::OutOfRange {
                name: "tmax".into(),
                reason: format!("must be in (0, 1], got {}", self.tmax),
            });
        }
        check_positive("tolerance", self.tolerance)?;
        if self.max_iterations == 0 {
            return Err(Error::OutOfRange {
                name: "max_iterations".into(),
                reason: "must be at least 1, got 0".into(),
            });
        }
        Ok(())
    }

    pub(crate) fn settings(&self) -> Settings {
        Settings {
            min_distance: self.min_distance,
            tmax: self.tmax,
            tolerance: self.tolerance,
            max_iterations: self.max_iterations,
        }
    }
}

/// Vertex positions at one time, four slots (unused slots zero).
pub(crate) type Vertices<const DIM: usize> = [[f64; DIM]; 4];

/// Validates `options` and the named vertices (all coordinates finite), then packs the
/// vertices into the four-slot arrays of the root finder (unused slots stay zero).
pub(crate) fn prepare<const DIM: usize>(
    options: &CcdOptions,
    names: &[&str],
    vertices: &[&nalgebra::SVector<f64, DIM>],
) -> Result<(Vertices<DIM>, Vertices<DIM>)> {
    options.validate()?;
    for (name, vertex) in names.iter().zip(vertices) {
        check_finite(name, vertex.as_slice())?;
    }
    let half = vertices.len() / 2;
    let (mut x_t0, mut x_t1) = ([[0.0; DIM]; 4], [[0.0; DIM]; 4]);
    for j in 0..half {
        for k in 0..DIM {
            x_t0[j][k] = vertices[j][k];
            x_t1[j][k] = vertices[half + j][k];
        }
    }
    Ok((x_t0, x_t1))
}
