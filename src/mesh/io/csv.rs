//! Comma-separated arrays: vertex positions (one vertex a row) and edges (one edge a row),
//! as in the 2D edge mesh of the shared data (`mesh-2D/V_t0.csv`, `E.csv`).

use std::path::Path;

use crate::error::Result;

use super::{at_path, parse_error, read_bytes, text_lines};

/// The rows of comma- (or whitespace-) separated numbers, skipping blank lines; every row
/// must have the same number of columns.
fn parse_rows(text: &str) -> Result<(Vec<f64>, usize)> {
    let mut values = Vec::new();
    let mut columns = None;
    for (line_index, line) in text_lines(text).enumerate() {
        let row: Vec<&str> = line.split(|c: char| c == ',' || c.is_whitespace()).filter(|t| !t.is_empty()).collect();
        if row.is_empty() {
            continue;
        }
        if *columns.get_or_insert(row.len()) != row.len() {
            return Err(parse_error(format!(
                "line {}: {} columns, but the first row has {}",
                line_index + 1,
                row.len(),
                columns.unwrap_or(0)
            )));
        }
        for token in row {
            values.push(
                token
                    .parse::<f64>()
                    .map_err(|_| parse_error(format!("line {}: '{token}' is not a number", line_index + 1)))?,
            );
        }
    }
    Ok((values, columns.unwrap_or(0)))
}

/// Parses vertex rows into flat row-major positions of `dim` coordinates: the first `dim`
/// columns; further columns must be zero (e.g. the z = 0 column of a 2D mesh written in 3D).
pub fn parse_csv_vertices(text: &str, dim: usize) -> Result<Vec<f64>> {
    crate::mesh::check_dim("dim", dim)?;
    let (values, columns) = parse_rows(text)?;
    if values.is_empty() {
        return Ok(values);
    }
    if columns < dim {
        return Err(parse_error(format!("rows have {columns} columns, fewer than the {dim} coordinates asked for")));
    }
    let mut vertices = Vec::with_capacity(values.len() / columns * dim);
    for (row_index, row) in values.chunks_exact(columns).enumerate() {
        if let Some(extra) = row[dim..].iter().find(|&&x| x != 0.0) {
            return Err(parse_error(format!(
                "row {row_index} has the value {extra} beyond the first {dim} columns: not a {dim}D mesh"
            )));
        }
        vertices.extend_from_slice(&row[..dim]);
    }
    Ok(vertices)
}

/// Parses edge rows of two vertex indices counted from `first_index` (0, or 1 for files
/// written from MATLAB or Julia, like the shared `mesh-2D/E.csv`) into 0-based edges.
pub fn parse_csv_edges(text: &str, first_index: usize) -> Result<Vec<[usize; 2]>> {
    let (values, columns) = parse_rows(text)?;
    if values.is_empty() {
        return Ok(Vec::new());
    }
    if columns != 2 {
        return Err(parse_error(format!("an edge row needs 2 indices, got {columns} columns")));
    }
    values
        .chunks_exact(2)
        .enumerate()
        .map(|(row_index, row)| {
            let mut edge = [0; 2];
            for (k, &x) in row.iter().enumerate() {
                if !(x.fract() == 0.0 && x >= first_index as f64 && x < 1e15) {
                    return Err(parse_error(format!(
                        "row {row_index}: {x} is not an index (integers from {first_index})"
                    )));
                }
                edge[k] = x as usize - first_index;
            }
            Ok(edge)
        })
        .collect()
}

/// Reads vertex rows from a file (see [`parse_csv_vertices`]).
pub fn read_csv_vertices(path: impl AsRef<Path>, dim: usize) -> Result<Vec<f64>> {
    let path = path.as_ref();
    at_path(path, parse_csv_vertices(&String::from_utf8_lossy(&read_bytes(path)?), dim))
}

/// Reads edge rows from a file (see [`parse_csv_edges`]).
pub fn read_csv_edges(path: impl AsRef<Path>, first_index: usize) -> Result<Vec<[usize; 2]>> {
    let path = path.as_ref();
    at_path(path, parse_csv_edges(&String::from_utf8_lossy(&read_bytes(path)?), first_index))
}
