//! Viewing flat row-major positions as points, and validating them.

use nalgebra::SVector;

use crate::error::{Error, Result, check_finite};

/// Vertex `index` of the flat row-major `vertices` as a `DIM`-vector.
///
/// Panics if `vertices` holds fewer than `(index + 1) * DIM` entries; validate user input with
/// [`check_positions`] first.
#[inline(always)]
pub fn point<const DIM: usize>(vertices: &[f64], index: usize) -> SVector<f64, DIM> {
    SVector::from_column_slice(&vertices[index * DIM..(index + 1) * DIM])
}

/// Fails with [`Error::OutOfRange`] naming `name` unless `dim` is 2 or 3.
pub fn check_dim(name: &str, dim: usize) -> Result<()> {
    if dim == 2 || dim == 3 {
        Ok(())
    } else {
        Err(Error::OutOfRange { name: name.to_owned(), reason: format!("the dimension must be 2 or 3, got {dim}") })
    }
}

/// Checks that `positions` is a finite flat row-major array of `dim`-vectors and returns how
/// many vertices it holds; with `expected_vertices` it must hold exactly that many.
pub fn check_positions(name: &str, positions: &[f64], dim: usize, expected_vertices: Option<usize>) -> Result<usize> {
    check_dim("dim", dim)?;
    if !positions.len().is_multiple_of(dim) {
        return Err(Error::Shape {
            name: name.to_owned(),
            expected: format!("rows of {dim} coordinates (a flat length divisible by {dim})"),
            got: format!("flat length {}", positions.len()),
        });
    }
    let num_vertices = positions.len() / dim;
    if let Some(expected) = expected_vertices
        && num_vertices != expected
    {
        return Err(Error::Shape {
            name: name.to_owned(),
            expected: format!("{expected} vertices x {dim} ({} values)", expected * dim),
            got: format!("{num_vertices} vertices ({} values)", positions.len()),
        });
    }
    check_finite(name, positions)?;
    Ok(num_vertices)
}

/// Fails with [`Error::IndexOutOfRange`] at the first row of `elements` that refers to a vertex
/// `>= num_vertices`.
pub(crate) fn check_indices<const K: usize>(name: &str, elements: &[[usize; K]], num_vertices: usize) -> Result<()> {
    for (index, element) in elements.iter().enumerate() {
        if let Some(&value) = element.iter().find(|&&v| v >= num_vertices) {
            return Err(Error::IndexOutOfRange { name: name.to_owned(), index, value, len: num_vertices });
        }
    }
    Ok(())
}
