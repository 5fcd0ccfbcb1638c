//! Reading meshes: PLY (ASCII and binary, both byte orders), OBJ, and CSV arrays; writing
//! triangle surfaces as PLY (ASCII or binary little-endian) and OBJ.

mod csv;
mod obj;
mod ply;
mod write;

use std::path::Path;

use crate::error::{Error, Result};

pub use csv::{parse_csv_edges, parse_csv_vertices, read_csv_edges, read_csv_vertices};
pub use obj::{parse_obj, read_obj};
pub use ply::{parse_ply, read_ply};
pub use write::{format_obj, format_ply, write_mesh, write_obj, write_ply};

/// A triangle surface as read from a file: 3D positions, flat row-major, and faces
/// (polygons triangulated by a fan from their first corner), every index in range.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TriangleMesh {
    /// Positions `x0, y0, z0, x1, ...`.
    pub vertices: Vec<f64>,
    /// Triangles, indices into the vertices.
    pub faces: Vec<[usize; 3]>,
}

impl TriangleMesh {
    /// The number of vertices.
    pub fn num_vertices(&self) -> usize {
        self.vertices.len() / 3
    }
}

/// Reads a `.ply` or `.obj` file (chosen by extension, case-insensitive).
pub fn read_mesh(path: impl AsRef<Path>) -> Result<TriangleMesh> {
    let path = path.as_ref();
    match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
        Some("ply") => read_ply(path),
        Some("obj") => read_obj(path),
        _ => Err(file_error(path, "unknown mesh format: expected a .ply or .obj extension")),
    }
}

/// The source name used in errors for bytes parsed from memory.
pub(crate) const MEMORY: &str = "<memory>";

pub(crate) fn file_error(path: &Path, reason: impl Into<String>) -> Error {
    Error::MeshFile { path: path.display().to_string(), reason: reason.into() }
}

pub(crate) fn read_bytes(path: &Path) -> Result<Vec<u8>> {
    std::fs::read(path).map_err(|e| access_error(path, "cannot read the file", &e))
}

/// [`Error::FileAccess`] for a failed system call on `path`.
pub(crate) fn access_error(path: &Path, what: &str, error: &std::io::Error) -> Error {
    Error::FileAccess {
        path: path.display().to_string(),
        reason: format!("{what}: {error}"),
        os_error: error.raw_os_error(),
    }
}

/// Replaces the `<memory>` source name of a parse error with the file's path.
pub(crate) fn at_path<T>(path: &Path, result: Result<T>) -> Result<T> {
    result.map_err(|error| match error {
        Error::MeshFile { reason, .. } => file_error(path, reason),
        other => other,
    })
}

pub(crate) fn parse_error(reason: impl Into<String>) -> Error {
    Error::MeshFile { path: MEMORY.into(), reason: reason.into() }
}

/// Triangulates a polygon by a fan from its first corner, checking every index.
pub(crate) fn push_fan(faces: &mut Vec<[usize; 3]>, polygon: &[usize], where_: impl Fn() -> String) -> Result<()> {
    if polygon.len() < 3 {
        return Err(parse_error(format!("{}: a face needs at least 3 vertices, got {}", where_(), polygon.len())));
    }
    for k in 1..polygon.len() - 1 {
        faces.push([polygon[0], polygon[k], polygon[k + 1]]);
    }
    Ok(())
}

/// The lines of `text`, whatever their endings (`\n`, `\r\n`, or the `\r` of old Mac
/// writers), after a leading UTF-8 byte order mark if any.
pub(crate) fn text_lines(text: &str) -> impl Iterator<Item = &str> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    text.split('\n').flat_map(|line| line.strip_suffix('\r').unwrap_or(line).split('\r'))
}
