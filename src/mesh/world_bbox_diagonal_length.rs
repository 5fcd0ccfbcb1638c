//! The length of the diagonal of the axis-aligned box around a set of vertices.

use crate::error::Result;

use super::points::check_positions;

/// The diagonal length of the axis-aligned bounding box of `vertices` (flat row-major,
/// `dim` in {2, 3}), IPC Toolkit's scale for adaptive barrier stiffness; 0 for no vertices.
pub fn world_bbox_diagonal_length(vertices: &[f64], dim: usize) -> Result<f64> {
    let num_vertices = check_positions("vertices", vertices, dim, None)?;
    if num_vertices == 0 {
        return Ok(0.0);
    }
    let mut min = [f64::INFINITY; 3];
    let mut max = [f64::NEG_INFINITY; 3];
    for row in vertices.chunks_exact(dim) {
        for (k, &x) in row.iter().enumerate() {
            min[k] = min[k].min(x);
            max[k] = max[k].max(x);
        }
    }
    Ok((0..dim).map(|k| (max[k] - min[k]).powi(2)).sum::<f64>().sqrt())
}
