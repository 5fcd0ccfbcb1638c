//! Wavefront OBJ: `v` positions and `f` polygons; everything else is ignored.

use std::path::Path;

use crate::error::Result;

use super::{TriangleMesh, at_path, parse_error, push_fan, read_bytes, text_lines};

/// Reads an OBJ file (see [`parse_obj`]).
pub fn read_obj(path: impl AsRef<Path>) -> Result<TriangleMesh> {
    let path = path.as_ref();
    let bytes = read_bytes(path)?;
    at_path(path, parse_obj(&String::from_utf8_lossy(&bytes)))
}

/// Parses OBJ text: `v x y z ...` lines give vertices, `f` lines polygons whose corners are
/// `i`, `i/t`, `i//n` or `i/t/n` with 1-based or negative (relative to the vertices so far)
/// indices; polygons are fan-triangulated; other statements are ignored. Lines may end in
/// `\n`, `\r\n` or `\r`, and a leading byte order mark is skipped.
pub fn parse_obj(text: &str) -> Result<TriangleMesh> {
    let mut mesh = TriangleMesh::default();
    let mut polygon = Vec::new();
    // Corners naming a vertex not defined yet, as (line, index as written, vertex): checked
    // once every vertex is read.
    let mut forward = Vec::new();
    for (line_index, line) in text_lines(text).enumerate() {
        let line_number = line_index + 1;
        let line = line.split('#').next().unwrap_or("");
        let mut tokens = line.split_whitespace();
        match tokens.next() {
            Some("v") => {
                let coordinates: Vec<&str> = tokens.collect();
                // Extra values (w, or the r g b of some writers) are ignored.
                if coordinates.len() < 3 {
                    return Err(parse_error(format!(
                        "line {line_number}: a vertex needs 3 coordinates, got {}",
                        coordinates.len()
                    )));
                }
                for c in &coordinates[..3] {
                    let x: f64 =
                        c.parse().map_err(|_| parse_error(format!("line {line_number}: '{c}' is not a number")))?;
                    mesh.vertices.push(x);
                }
            }
            Some("f") => {
                let num_vertices = mesh.vertices.len() / 3;
                polygon.clear();
                for corner in tokens {
                    let index_text = corner.split('/').next().unwrap_or("");
                    let index: i64 = index_text.parse().map_err(|_| {
                        let digits = index_text.strip_prefix('-').unwrap_or(index_text);
                        if !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit()) {
                            parse_error(format!("line {line_number}: face index {index_text} is out of range"))
                        } else {
                            parse_error(format!(
                                "line {line_number}: face corner '{corner}' does not start with a vertex index"
                            ))
                        }
                    })?;
                    let resolved = if index > 0 {
                        Some(index as usize - 1)
                    } else if index < 0 {
                        num_vertices.checked_sub(index.unsigned_abs() as usize)
                    } else {
                        None
                    };
                    let vertex = resolved.ok_or_else(|| {
                        parse_error(format!("line {line_number}: face index {index} is invalid with {num_vertices} vertices defined so far (OBJ indices start at 1, negative ones count back)"))
                    })?;
                    if vertex >= num_vertices {
                        forward.push((line_number, index, vertex));
                    }
                    polygon.push(vertex);
                }
                push_fan(&mut mesh.faces, &polygon, || format!("line {line_number}"))?;
            }
            _ => {}
        }
    }
    let num_vertices = mesh.num_vertices();
    if let Some((line_number, index, _)) = forward.into_iter().find(|&(_, _, vertex)| vertex >= num_vertices) {
        return Err(parse_error(format!(
            "line {line_number}: face index {index} is out of range: the file has {num_vertices} vertices"
        )));
    }
    Ok(mesh)
}
