//! Placing meshes: translated copies and the union of several bodies in one mesh.

use crate::error::{Result, check_finite};

use super::TetMesh;

impl TetMesh {
    /// This mesh moved by `offset` (m).
    pub fn translated(&self, offset: [f64; 3]) -> Result<Self> {
        check_finite("offset", &offset)?;
        let positions =
            self.rest_positions().chunks_exact(3).flat_map(|p| [0, 1, 2].map(|k| p[k] + offset[k])).collect();
        Self::new(positions, self.tetrahedra().to_vec())
    }

    /// One mesh holding every body of `meshes` (their vertices and elements in order, the
    /// indices of mesh `k` shifted past those before it): a scene of several objects.
    pub fn concatenate(meshes: &[TetMesh]) -> Result<Self> {
        let mut positions = Vec::new();
        let mut tetrahedra = Vec::new();
        for mesh in meshes {
            let offset = positions.len() / 3;
            positions.extend_from_slice(mesh.rest_positions());
            tetrahedra.extend(mesh.tetrahedra().iter().map(|t| t.map(|v| v + offset)));
        }
        Self::new(positions, tetrahedra)
    }
}
