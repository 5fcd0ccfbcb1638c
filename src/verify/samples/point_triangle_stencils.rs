use nalgebra::{SVector, Vector3};

use super::{Sample, SampleRng, Stencil, cycle, flatten, point_distance_sample, vertex, with_stable_type};
use crate::distance::{PointPlaneDistanceFromNormal, PointTriangleDistanceType, point_triangle_distance_type};

/// How a point-triangle stencil `(p, t0, t1, t2)` is placed. "Near" means within
/// $10^{-9}$ to $10^{-2}$ of the scale; the vertex or edge concerned is drawn at random.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PointTriangleCase {
    /// Every vertex uniform in the cube of half-width `scale`.
    Uniform,
    /// The point near a vertex.
    NearVertex,
    /// The point near the interior of an edge.
    NearEdge,
    /// The point near the plane, above the triangle's interior.
    NearPlaneInside,
    /// The point near the plane, outside the triangle beyond an edge.
    NearPlaneOutside,
    /// A nearly collinear triangle: a vertex near the line of the opposite edge.
    NearlyCollinear,
    /// A nearly degenerate triangle: a vertex near another.
    NearlyCoincidentVertices,
}

impl PointTriangleCase {
    /// Every case.
    pub const ALL: [Self; 7] = [
        Self::Uniform,
        Self::NearVertex,
        Self::NearEdge,
        Self::NearPlaneInside,
        Self::NearPlaneOutside,
        Self::NearlyCollinear,
        Self::NearlyCoincidentVertices,
    ];

    fn name(self) -> &'static str {
        match self {
            Self::Uniform => "uniform",
            Self::NearVertex => "point near a vertex",
            Self::NearEdge => "point near an edge",
            Self::NearPlaneInside => "point near the plane inside",
            Self::NearPlaneOutside => "point near the plane outside",
            Self::NearlyCollinear => "nearly collinear triangle",
            Self::NearlyCoincidentVertices => "nearly coincident vertices",
        }
    }
}

/// A point-triangle stencil `(p, t0, t1, t2)` placed as `case` says, coordinates of size `scale`.
pub fn point_triangle_stencil(case: PointTriangleCase, scale: f64, rng: &mut SampleRng) -> Stencil<12> {
    let [p, t0, t1, t2, direction] = std::array::from_fn(|_| rng.vector::<3>());
    let offset = rng.log_uniform(-9.0, -2.0);
    let (l0, l1) = (rng.unit(), rng.unit());
    let i = rng.index(3);
    let mut t = [t0, t1, t2];
    let (a, b, c) = (t[i], t[(i + 1) % 3], t[(i + 2) % 3]);
    let normal = || (t1 - t0).cross(&(t2 - t0)).normalize();
    let p = match case {
        PointTriangleCase::Uniform => p,
        PointTriangleCase::NearVertex => a + offset * direction,
        PointTriangleCase::NearEdge => a + l0 * (b - a) + offset * direction,
        PointTriangleCase::NearPlaneInside => {
            let (l0, l1) = (l0 * 0.5, l1 * 0.5);
            t0 + l0 * (t1 - t0) + l1 * (t2 - t0) + offset * normal()
        }
        PointTriangleCase::NearPlaneOutside => {
            // From the opposite vertex through a point of edge (a, b), out past the edge.
            let q = a + l0 * (b - a);
            q + l1 * (q - c) + offset * normal()
        }
        PointTriangleCase::NearlyCollinear => {
            t[(i + 2) % 3] = a + (2.0 * l0 - 0.5) * (b - a) + offset * direction;
            p
        }
        PointTriangleCase::NearlyCoincidentVertices => {
            t[(i + 2) % 3] = a + offset * direction;
            p
        }
    };
    Stencil { x: flatten(&[p, t[0], t[1], t[2]], scale), scale, case: case.name() }
}

/// `count` point-triangle stencils cycling through every [`PointTriangleCase`] and scale.
pub fn point_triangle_stencils(count: usize, rng: &mut SampleRng) -> Vec<Stencil<12>> {
    cycle(&PointTriangleCase::ALL, count, rng, point_triangle_stencil)
}

/// The smallest edge length or height of the triangle `(t0, t1, t2)` of a point-triangle
/// stencil: the length below which central differences straddle the triangle's shape.
pub fn triangle_feature(x: &SVector<f64, 12>) -> f64 {
    let t: [Vector3<f64>; 3] = [vertex(x, 1), vertex(x, 2), vertex(x, 3)];
    let lengths = [(t[1] - t[0]).norm(), (t[2] - t[1]).norm(), (t[0] - t[2]).norm()];
    let longest = lengths.iter().copied().fold(0.0, f64::max);
    let shortest = lengths.iter().copied().fold(f64::INFINITY, f64::min);
    let height = if longest > 0.0 { (t[1] - t[0]).cross(&(t[2] - t[0])).norm() / longest } else { 0.0 };
    shortest.min(height)
}

/// How the point-plane distance (plane through the triangle) is checked at a point-triangle
/// stencil: central differences unless the triangle is thinner than `1e-3` of the scale.
pub fn point_plane_sample(stencil: &Stencil<12>) -> Sample<12> {
    point_distance_sample(&stencil.x, stencil.scale, triangle_feature(&stencil.x))
}

/// How the point-triangle distance of type `dtype` is checked at a stencil: as
/// [`point_plane_sample`], and for `AUTO` central differences only where the type does not
/// change within the step.
pub fn point_triangle_sample(stencil: &Stencil<12>, dtype: PointTriangleDistanceType) -> Sample<12> {
    let sample = point_plane_sample(stencil);
    if dtype != PointTriangleDistanceType::AUTO {
        return sample;
    }
    with_stable_type(sample, |y| {
        point_triangle_distance_type(&vertex(y, 0), &vertex(y, 1), &vertex(y, 2), &vertex(y, 3))
    })
}

/// How a point is placed against a fixed plane.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PointPlaneCase {
    /// Point, plane origin and normal uniform.
    Uniform,
    /// The point within $10^{-9}$ to $10^{-2}$ (of the scale) of the plane.
    NearPlane,
}

impl PointPlaneCase {
    /// Every case.
    pub const ALL: [Self; 2] = [Self::Uniform, Self::NearPlane];
}

/// A point `p` (the 3 unknowns) of size `scale` and a plane through an origin of that size
/// with a normal of length up to $\sqrt 3$, placed as `case` says; the point-plane distance
/// of the normal form is checked with central differences everywhere (it is a quadratic).
pub fn point_plane_from_normal_input(
    case: PointPlaneCase,
    scale: f64,
    rng: &mut SampleRng,
) -> (PointPlaneDistanceFromNormal, Sample<3>) {
    let [p, origin, normal] = std::array::from_fn(|_| rng.vector::<3>());
    let offset = rng.log_uniform(-9.0, -2.0);
    let p = match case {
        PointPlaneCase::Uniform => p,
        PointPlaneCase::NearPlane => {
            let unit = normal.normalize();
            origin + (p - p.dot(&unit) * unit) + offset * unit
        }
    };
    let energy = PointPlaneDistanceFromNormal { origin: origin * scale, normal };
    let x = p * scale;
    (energy, point_distance_sample(&x, scale, scale))
}

/// `count` point-plane inputs cycling through every [`PointPlaneCase`] and scale.
pub fn point_plane_from_normal_inputs(
    count: usize,
    rng: &mut SampleRng,
) -> Vec<(PointPlaneDistanceFromNormal, Sample<3>)> {
    cycle(&PointPlaneCase::ALL, count, rng, point_plane_from_normal_input)
}
