//! Planes (half-spaces) as static obstacles: a line in 2D, a plane in 3D.

use crate::error::{Error, Result, check_finite};

use super::points::check_dim;

/// The half-space `{x : (x - origin) · normal >= 0}` bounded by a plane through `origin`
/// with unit `normal`; the obstacle is on the negative side.
///
/// A collision mesh carries its planes ([`super::CollisionMesh::planes`]) so that collision
/// sets can add one plane-vertex pair per (plane, vertex) within d̂.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane {
    origin: [f64; 3],
    normal: [f64; 3],
    dim: usize,
}

impl Plane {
    /// A plane through `origin` with normal direction `normal` (normalized here), both of
    /// length 2 or 3; a zero, NaN or infinite normal is an error.
    pub fn new(origin: &[f64], normal: &[f64]) -> Result<Self> {
        check_dim("plane origin length", origin.len())?;
        if normal.len() != origin.len() {
            return Err(Error::Shape {
                name: "normal".into(),
                expected: format!("{} coordinates, as many as origin", origin.len()),
                got: format!("{} coordinates", normal.len()),
            });
        }
        check_finite("origin", origin)?;
        check_finite("normal", normal)?;
        let length = normal.iter().map(|n| n * n).sum::<f64>().sqrt();
        if !(length > 0.0 && length.is_finite()) {
            return Err(Error::OutOfRange {
                name: "normal".into(),
                reason: format!("must be nonzero, got {normal:?}"),
            });
        }
        let dim = origin.len();
        let mut plane = Self { origin: [0.0; 3], normal: [0.0; 3], dim };
        plane.origin[..dim].copy_from_slice(origin);
        for (n, &m) in plane.normal.iter_mut().zip(normal) {
            *n = m / length;
        }
        Ok(plane)
    }

    /// A point on the plane (length [`Self::dim`]).
    pub fn origin(&self) -> &[f64] {
        &self.origin[..self.dim]
    }

    /// The unit normal, pointing into the free side (length [`Self::dim`]).
    pub fn normal(&self) -> &[f64] {
        &self.normal[..self.dim]
    }

    /// The dimension of the space (2: a line, 3: a plane).
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// The signed distance `(point - origin) · normal` of a point with [`Self::dim`]
    /// coordinates (positive on the free side).
    pub fn signed_distance(&self, point: &[f64]) -> f64 {
        point.iter().zip(&self.origin).zip(&self.normal).map(|((p, o), n)| (p - o) * n).sum()
    }
}
