//! Writing triangle surfaces: PLY (ASCII or binary little-endian) and OBJ.
//!
//! Positions are written as doubles in their shortest exact form (ASCII) or bit for bit
//! (binary), so reading a written file back gives the same numbers.

use std::fmt::Write as _;
use std::path::Path;

use crate::error::{Error, Result};
use crate::mesh::{check_indices, check_positions};

use super::{TriangleMesh, access_error, file_error};

/// Fails unless `mesh` holds finite 3D positions and faces whose indices are in range; a PLY
/// file also stores indices as 32-bit signed integers.
fn check_mesh(mesh: &TriangleMesh) -> Result<()> {
    let num_vertices = check_positions("vertices", &mesh.vertices, 3, None)?;
    check_indices("faces", &mesh.faces, num_vertices)?;
    if num_vertices > i32::MAX as usize {
        return Err(Error::OutOfRange {
            name: "vertices".into(),
            reason: format!("{num_vertices} vertices do not fit the 32-bit indices of a mesh file"),
        });
    }
    Ok(())
}

/// The bytes of a PLY file of `mesh`: header `element vertex` with `double x, y, z`, and
/// `element face` with `list uchar int vertex_indices`; the body is ASCII or, with `binary`,
/// binary little-endian. Fails on non-finite positions or out-of-range indices.
pub fn format_ply(mesh: &TriangleMesh, binary: bool) -> Result<Vec<u8>> {
    check_mesh(mesh)?;
    let format = if binary { "binary_little_endian" } else { "ascii" };
    let mut out = format!(
        "ply\nformat {format} 1.0\ncomment written by diffipc\nelement vertex {}\nproperty double x\nproperty double y\nproperty double z\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n",
        mesh.num_vertices(),
        mesh.faces.len()
    )
    .into_bytes();
    if binary {
        out.reserve(24 * mesh.num_vertices() + 13 * mesh.faces.len());
        for x in &mesh.vertices {
            out.extend(x.to_le_bytes());
        }
        for face in &mesh.faces {
            out.push(3);
            for &v in face {
                // In range by check_mesh.
                out.extend((v as i32).to_le_bytes());
            }
        }
        return Ok(out);
    }
    let mut text = String::new();
    for p in mesh.vertices.chunks_exact(3) {
        // `{:?}` is the shortest string that parses back to the same double.
        let _ = writeln!(text, "{:?} {:?} {:?}", p[0], p[1], p[2]);
    }
    for [a, b, c] in &mesh.faces {
        let _ = writeln!(text, "3 {a} {b} {c}");
    }
    out.extend(text.into_bytes());
    Ok(out)
}

/// The text of an OBJ file of `mesh`: `v x y z` lines, then `f a b c` lines with 1-based
/// indices. Fails on non-finite positions or out-of-range indices.
pub fn format_obj(mesh: &TriangleMesh) -> Result<String> {
    check_mesh(mesh)?;
    let mut text = String::from("# written by diffipc\n");
    for p in mesh.vertices.chunks_exact(3) {
        let _ = writeln!(text, "v {:?} {:?} {:?}", p[0], p[1], p[2]);
    }
    for [a, b, c] in &mesh.faces {
        let _ = writeln!(text, "f {} {} {}", a + 1, b + 1, c + 1);
    }
    Ok(text)
}

fn write_bytes(path: &Path, bytes: &[u8]) -> Result<()> {
    std::fs::write(path, bytes).map_err(|e| access_error(path, "cannot write the file", &e))
}

/// Writes `mesh` as a PLY file, binary little-endian or ASCII (see [`format_ply`]).
pub fn write_ply(path: impl AsRef<Path>, mesh: &TriangleMesh, binary: bool) -> Result<()> {
    write_bytes(path.as_ref(), &format_ply(mesh, binary)?)
}

/// Writes `mesh` as an OBJ file (see [`format_obj`]).
pub fn write_obj(path: impl AsRef<Path>, mesh: &TriangleMesh) -> Result<()> {
    write_bytes(path.as_ref(), format_obj(mesh)?.as_bytes())
}

/// Writes `mesh` as `.ply` (binary little-endian) or `.obj`, chosen by the extension
/// (case-insensitive), the counterpart of [`super::read_mesh`].
pub fn write_mesh(path: impl AsRef<Path>, mesh: &TriangleMesh) -> Result<()> {
    let path = path.as_ref();
    match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
        Some("ply") => write_ply(path, mesh, true),
        Some("obj") => write_obj(path, mesh),
        _ => Err(file_error(path, "unknown mesh format: expected a .ply or .obj extension")),
    }
}
