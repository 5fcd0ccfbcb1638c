//! Axis-aligned bounding boxes of vertices, edges and faces, static or swept, inflated.

use rayon::prelude::*;

use crate::error::{Error, Result};

/// An axis-aligned box `[min, max]` in `DIM` dimensions (closed on every side).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb<const DIM: usize> {
    /// The smallest corner.
    pub min: [f64; DIM],
    /// The largest corner.
    pub max: [f64; DIM],
}

impl<const DIM: usize> Aabb<DIM> {
    /// The box `[min, max]` as given (no rounding, no inflation).
    pub fn new(min: [f64; DIM], max: [f64; DIM]) -> Self {
        Self { min, max }
    }

    /// The degenerate box holding the single point `point`.
    pub fn from_point(point: [f64; DIM]) -> Self {
        Self { min: point, max: point }
    }

    /// The smallest box holding both `self` and `other`.
    pub fn union(&self, other: &Self) -> Self {
        let mut result = *self;
        for axis in 0..DIM {
            result.min[axis] = result.min[axis].min(other.min[axis]);
            result.max[axis] = result.max[axis].max(other.max[axis]);
        }
        result
    }

    /// The box grown by `radius` on every side, rounded outwards.
    ///
    /// `min - radius` and `max + radius` are each rounded to nearest, which can land up to
    /// half an ulp inside the exact value; one more ulp outwards (`next_down` on the minimum,
    /// `next_up` on the maximum) makes the stored box contain the exact inflated box. (Rounding
    /// is monotone, so boxes touching in exact arithmetic would still compare as touching; the
    /// extra ulp is a margin for narrow phases whose rounded distances come out a little short.)
    pub fn inflated(&self, radius: f64) -> Self {
        let mut result = *self;
        for axis in 0..DIM {
            result.min[axis] = (result.min[axis] - radius).next_down();
            result.max[axis] = (result.max[axis] + radius).next_up();
        }
        result
    }

    /// Whether the two closed boxes share at least one point.
    #[inline]
    pub fn overlaps(&self, other: &Self) -> bool {
        (0..DIM).all(|axis| self.min[axis] <= other.max[axis] && other.min[axis] <= self.max[axis])
    }

    /// [`Self::overlaps`] with every comparison made (combined bitwise, no early exit): for
    /// loops that gather verdicts without branching on each.
    #[inline]
    pub fn overlaps_branch_free(&self, other: &Self) -> bool {
        (0..DIM).fold(true, |all, axis| all & (self.min[axis] <= other.max[axis]) & (other.min[axis] <= self.max[axis]))
    }

    /// The midpoint of the box.
    #[inline]
    pub fn center(&self) -> [f64; DIM] {
        std::array::from_fn(|axis| 0.5 * (self.min[axis] + self.max[axis]))
    }

    /// The side length along each axis.
    #[inline]
    pub fn extent(&self) -> [f64; DIM] {
        std::array::from_fn(|axis| self.max[axis] - self.min[axis])
    }
}

/// Fails unless `vertices` is a flat row-major array of `DIM`-vectors of finite numbers.
fn check_vertices<const DIM: usize>(name: &str, vertices: &[f64]) -> Result<()> {
    if !vertices.len().is_multiple_of(DIM) {
        return Err(Error::Shape {
            name: name.to_owned(),
            expected: format!("a flat row-major array whose length is a multiple of dim = {DIM}"),
            got: format!("length {}", vertices.len()),
        });
    }
    crate::error::check_finite(name, vertices)
}

/// Fails unless every index of every row of `elements` is below `num_vertices`.
pub(crate) fn check_element_indices<const N: usize>(
    name: &str,
    elements: &[[usize; N]],
    num_vertices: usize,
) -> Result<()> {
    for (row, element) in elements.iter().enumerate() {
        if let Some(&index) = element.iter().find(|&&index| index >= num_vertices) {
            return Err(Error::OutOfRange {
                name: name.to_owned(),
                reason: format!("row {row} refers to vertex {index}, but there are only {num_vertices} vertices"),
            });
        }
    }
    Ok(())
}

/// Fails unless `inflation_radius` is finite and not negative.
fn check_inflation_radius(inflation_radius: f64) -> Result<()> {
    if inflation_radius.is_finite() && inflation_radius >= 0.0 {
        Ok(())
    } else {
        Err(Error::OutOfRange {
            name: "inflation_radius".to_owned(),
            reason: format!("must be finite and not negative, got {inflation_radius}"),
        })
    }
}

/// The box of every vertex, inflated by `inflation_radius`, rounded outwards.
///
/// `vertices_t0` (and `vertices_t1`, if given) are flat row-major (x0, y0, z0, x1, ...).
/// With `vertices_t1` each box holds the vertex's whole linear trajectory from t0 to t1
/// (the box of its two endpoints), as continuous collision detection needs.
pub fn vertex_boxes<const DIM: usize>(
    vertices_t0: &[f64],
    vertices_t1: Option<&[f64]>,
    inflation_radius: f64,
) -> Result<Vec<Aabb<DIM>>> {
    check_vertices::<DIM>("vertices_t0", vertices_t0)?;
    check_inflation_radius(inflation_radius)?;
    let point =
        |vertices: &[f64], vertex: usize| -> [f64; DIM] { std::array::from_fn(|axis| vertices[vertex * DIM + axis]) };
    let num_vertices = vertices_t0.len() / DIM;
    match vertices_t1 {
        None => Ok((0..num_vertices)
            .into_par_iter()
            .map(|vertex| Aabb::from_point(point(vertices_t0, vertex)).inflated(inflation_radius))
            .collect()),
        Some(vertices_t1) => {
            check_vertices::<DIM>("vertices_t1", vertices_t1)?;
            if vertices_t1.len() != vertices_t0.len() {
                return Err(Error::Shape {
                    name: "vertices_t1".to_owned(),
                    expected: format!("the length of vertices_t0 ({})", vertices_t0.len()),
                    got: format!("length {}", vertices_t1.len()),
                });
            }
            Ok((0..num_vertices)
                .into_par_iter()
                .map(|vertex| {
                    Aabb::from_point(point(vertices_t0, vertex))
                        .union(&Aabb::from_point(point(vertices_t1, vertex)))
                        .inflated(inflation_radius)
                })
                .collect())
        }
    }
}

// The box of every element (edge or face): the union of its vertices' boxes.
// Built from the vertex boxes, it inherits their inflation, sweep and outward rounding
// (the union of boxes is exact: only min and max are taken).
fn element_boxes<const DIM: usize, const N: usize>(
    name: &str,
    vertex_boxes: &[Aabb<DIM>],
    elements: &[[usize; N]],
) -> Result<Vec<Aabb<DIM>>> {
    const { assert!(N > 0) };
    check_element_indices(name, elements, vertex_boxes.len())?;
    Ok(elements
        .par_iter()
        .map(|element| {
            element[1..].iter().fold(vertex_boxes[element[0]], |aabb, &vertex| aabb.union(&vertex_boxes[vertex]))
        })
        .collect())
}

/// The box of every edge: the union of its two vertices' boxes from [`vertex_boxes`], so it
/// inherits their inflation, sweep and outward rounding (a union of boxes is exact).
pub fn edge_boxes<const DIM: usize>(vertex_boxes: &[Aabb<DIM>], edges: &[[usize; 2]]) -> Result<Vec<Aabb<DIM>>> {
    element_boxes("edges", vertex_boxes, edges)
}

/// The box of every face: the union of its three vertices' boxes from [`vertex_boxes`].
pub fn face_boxes<const DIM: usize>(vertex_boxes: &[Aabb<DIM>], faces: &[[usize; 3]]) -> Result<Vec<Aabb<DIM>>> {
    element_boxes("faces", vertex_boxes, faces)
}
