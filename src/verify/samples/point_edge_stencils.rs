use nalgebra::SVector;

use super::{Sample, SampleRng, Stencil, cycle, flatten, point_distance_sample, vertex, with_stable_type};
use crate::distance::{PointEdgeDistanceType, point_edge_distance_type};

/// How a point-edge stencil `(p, e0, e1)` is placed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PointEdgeCase {
    /// Every vertex uniform in the cube of half-width `scale`.
    Uniform,
    /// The point within $10^{-9}$ to $10^{-2}$ (of the scale) of `e0`.
    NearFirstVertex,
    /// The point within $10^{-9}$ to $10^{-2}$ of `e1`.
    NearSecondVertex,
    /// The point within $10^{-9}$ to $10^{-2}$ of the edge's interior.
    NearInterior,
    /// The point within $10^{-9}$ to $10^{-2}$ of the edge's line, beyond an endpoint.
    NearLineBeyondEnd,
    /// The edge nearly zero-length: `e1` within $10^{-9}$ to $10^{-2}$ of `e0`.
    ShortEdge,
}

impl PointEdgeCase {
    /// Every case.
    pub const ALL: [Self; 6] = [
        Self::Uniform,
        Self::NearFirstVertex,
        Self::NearSecondVertex,
        Self::NearInterior,
        Self::NearLineBeyondEnd,
        Self::ShortEdge,
    ];

    fn name(self) -> &'static str {
        match self {
            Self::Uniform => "uniform",
            Self::NearFirstVertex => "point near e0",
            Self::NearSecondVertex => "point near e1",
            Self::NearInterior => "point near the edge",
            Self::NearLineBeyondEnd => "point near the line beyond an end",
            Self::ShortEdge => "short edge",
        }
    }
}

/// A point-edge stencil `(p, e0, e1)` in `DIM` dimensions (`N = 3 DIM`), placed as `case`
/// says, coordinates of size `scale`. Its first two vertices make a point-point stencil
/// ([`leading_vertices`]) with the points nearly coincident in the near-vertex cases.
pub fn point_edge_stencil<const DIM: usize, const N: usize>(
    case: PointEdgeCase,
    scale: f64,
    rng: &mut SampleRng,
) -> Stencil<N> {
    let (p, e0, e1, direction) = (rng.vector::<DIM>(), rng.vector::<DIM>(), rng.vector::<DIM>(), rng.vector::<DIM>());
    let offset = rng.log_uniform(-9.0, -2.0);
    let lambda = rng.unit();
    let (p, e1) = match case {
        PointEdgeCase::Uniform => (p, e1),
        PointEdgeCase::NearFirstVertex => (e0 + offset * direction, e1),
        PointEdgeCase::NearSecondVertex => (e1 + offset * direction, e1),
        PointEdgeCase::NearInterior => (e0 + lambda * (e1 - e0) + offset * direction, e1),
        PointEdgeCase::NearLineBeyondEnd => {
            // Parameter in (-1, 0) or (1, 2): past one end by up to the edge's length.
            let t = if lambda < 0.5 { -2.0 * lambda } else { 2.0 * lambda };
            (e0 + t * (e1 - e0) + offset * direction, e1)
        }
        PointEdgeCase::ShortEdge => (p, e0 + offset * direction),
    };
    Stencil { x: flatten(&[p, e0, e1], scale), scale, case: case.name() }
}

/// `count` point-edge stencils cycling through every [`PointEdgeCase`] and scale.
pub fn point_edge_stencils<const DIM: usize, const N: usize>(count: usize, rng: &mut SampleRng) -> Vec<Stencil<N>> {
    cycle(&PointEdgeCase::ALL, count, rng, point_edge_stencil::<DIM, N>)
}

/// The first `N` coordinates of a stencil: its leading vertices (the `(p, e0)` point-point
/// stencil of a point-edge stencil).
pub fn leading_vertices<const M: usize, const N: usize>(stencil: &Stencil<M>) -> Stencil<N> {
    Stencil { x: stencil.x.fixed_rows::<N>(0).into_owned(), scale: stencil.scale, case: stencil.case }
}

/// The length of the edge `(e0, e1)` of a point-edge stencil `(p, e0, e1)` in `DIM` dimensions.
pub fn edge_length<const DIM: usize, const N: usize>(x: &SVector<f64, N>) -> f64 {
    (vertex::<DIM, N>(x, 2) - vertex::<DIM, N>(x, 1)).norm()
}

/// How the point-point distance is checked at a stencil `(p0, p1)`: always with central
/// differences (it is a quadratic).
pub fn point_point_sample<const N: usize>(stencil: &Stencil<N>) -> Sample<N> {
    point_distance_sample(&stencil.x, stencil.scale, stencil.scale)
}

/// How the point-line distance is checked at a point-edge stencil: central differences
/// unless the edge is shorter than `1e-3` of the scale.
pub fn point_line_sample<const DIM: usize, const N: usize>(stencil: &Stencil<N>) -> Sample<N> {
    point_distance_sample(&stencil.x, stencil.scale, edge_length::<DIM, N>(&stencil.x))
}

/// How the point-edge distance of type `dtype` is checked at a point-edge stencil: as
/// [`point_line_sample`], and for `AUTO` central differences only where the type does not
/// change within the step (the distance is only $C^1$ across types).
pub fn point_edge_sample<const DIM: usize, const N: usize>(
    stencil: &Stencil<N>,
    dtype: PointEdgeDistanceType,
) -> Sample<N> {
    let sample = point_line_sample::<DIM, N>(stencil);
    if dtype != PointEdgeDistanceType::AUTO {
        return sample;
    }
    with_stable_type(sample, |y| {
        point_edge_distance_type(&vertex::<DIM, N>(y, 0), &vertex::<DIM, N>(y, 1), &vertex::<DIM, N>(y, 2))
    })
}
