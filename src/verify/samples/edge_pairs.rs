use nalgebra::{SVector, Vector3};

use super::{CheckOptions, Sample, SampleRng, Stencil, cycle, cycle_until, flatten, vertex, with_stable_type};
use crate::distance::{EDGE_EDGE_PARALLEL_THRESHOLD, EdgeEdgeDistanceType, edge_edge_distance_type};

/// How an edge pair `(ea0, ea1, eb0, eb1)` is placed. Angles are drawn from $10^{-9}$ to
/// $10^{-3}$ rad and small offsets from $10^{-9}$ to $10^{-2}$ of the scale.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum EdgePairCase {
    /// Every vertex uniform in the cube of half-width `scale`.
    Uniform,
    /// Edge b is edge a's direction turned by a small angle, placed anywhere.
    NearlyParallel,
    /// Edge b nearly parallel to edge a and starting a small offset from its interior.
    NearlyParallelClose,
    /// Edge b exactly parallel to edge a, offset (of any length, down to nearly zero).
    Parallel,
    /// Edge b on edge a's line (of any length, down to nearly zero).
    Collinear,
    /// The edges cross at interior points, separated by a small gap along their normal.
    Crossing,
    /// Endpoint ea0 a small offset from the interior of edge b.
    EndpointNearEdge,
}

impl EdgePairCase {
    /// Every case.
    pub const ALL: [Self; 7] = [
        Self::Uniform,
        Self::NearlyParallel,
        Self::NearlyParallelClose,
        Self::Parallel,
        Self::Collinear,
        Self::Crossing,
        Self::EndpointNearEdge,
    ];

    fn name(self) -> &'static str {
        match self {
            Self::Uniform => "uniform",
            Self::NearlyParallel => "nearly parallel",
            Self::NearlyParallelClose => "nearly parallel, close",
            Self::Parallel => "parallel",
            Self::Collinear => "collinear",
            Self::Crossing => "crossing",
            Self::EndpointNearEdge => "endpoint near edge",
        }
    }
}

/// A unit vector perpendicular to `d` (`d` nonzero), built from `seed`.
fn perpendicular(d: &Vector3<f64>, seed: &Vector3<f64>) -> Vector3<f64> {
    let p = d.cross(seed);
    let p = if p.norm_squared() > 1e-12 { p } else { d.cross(&Vector3::new(d.y, d.z, -d.x + 0.5)) };
    p.normalize()
}

/// An edge pair `(ea0, ea1, eb0, eb1)` placed as `case` says, coordinates of size `scale`.
pub fn edge_pair_stencil(case: EdgePairCase, scale: f64, rng: &mut SampleRng) -> Stencil<12> {
    let [a0, a1, b0, b1, seed] = std::array::from_fn(|_| rng.vector::<3>());
    let angle = rng.log_uniform(-9.0, -3.0);
    let offset = rng.log_uniform(-9.0, -2.0);
    let (s, t) = (rng.uniform(0.1, 0.9), rng.uniform(0.1, 0.9));
    let length = rng.uniform(0.3, 1.5);
    let nearly_parallel = |base: Vector3<f64>| {
        let d = (a1 - a0).normalize();
        let e = angle.cos() * d + angle.sin() * perpendicular(&d, &seed);
        [a0, a1, base, base + length * e]
    };
    // A parallel edge b of length |length - 0.9| * 2 |a|, nearly zero at length = 0.9.
    let parallel = |base: Vector3<f64>| [a0, a1, base, base + (length - 0.9) * 2.0 * (a1 - a0)];
    let points = match case {
        EdgePairCase::Uniform => [a0, a1, b0, b1],
        EdgePairCase::NearlyParallel => nearly_parallel(b0),
        EdgePairCase::NearlyParallelClose => nearly_parallel(a0 + s * (a1 - a0) + offset * seed),
        EdgePairCase::Parallel => parallel(b0),
        EdgePairCase::Collinear => parallel(a0 + (4.0 * t - 2.0) * (a1 - a0)),
        EdgePairCase::Crossing => {
            let (u, v) = (a1 - a0, b1 - b0);
            let n = u.cross(&v).normalize();
            let shift = a0 + s * u - (b0 + t * v) + offset * n;
            [a0, a1, b0 + shift, b1 + shift]
        }
        EdgePairCase::EndpointNearEdge => {
            let p = b0 + s * (b1 - b0) + offset * perpendicular(&(b1 - b0), &seed);
            [p, a1, b0, b1]
        }
    };
    Stencil { x: flatten(&points, scale), scale, case: case.name() }
}

/// `count` edge pairs cycling through every [`EdgePairCase`] and scale.
pub fn edge_pair_stencils(count: usize, rng: &mut SampleRng) -> Vec<Stencil<12>> {
    cycle(&EdgePairCase::ALL, count, rng, edge_pair_stencil)
}

/// The four vertices of an edge pair.
fn vertices(x: &SVector<f64, 12>) -> [Vector3<f64>; 4] {
    std::array::from_fn(|i| vertex(x, i))
}

/// The distance type of an edge pair (never `AUTO`).
pub fn edge_pair_distance_type(x: &SVector<f64, 12>) -> EdgeEdgeDistanceType {
    let [ea0, ea1, eb0, eb1] = vertices(x);
    edge_edge_distance_type(&ea0, &ea1, &eb0, &eb1)
}

/// The extent of an edge pair over its shorter edge, clamped to `[1, 1e3]` (the cap holds
/// for zero-length edges).
pub fn edge_pair_lever(x: &SVector<f64, 12>) -> f64 {
    let [ea0, ea1, eb0, eb1] = vertices(x);
    let shorter = (ea1 - ea0).norm().min((eb1 - eb0).norm());
    let extent = (ea0 - eb0).norm().max((ea1 - eb1).norm()).max((ea0 - eb1).norm()).max((ea1 - eb0).norm());
    (extent / shorter).clamp(1.0, 1e3)
}

/// $\sin^2$ of the angle between the edges of a pair (0 for a zero-length edge).
pub fn edge_pair_sin_squared(x: &SVector<f64, 12>) -> f64 {
    let [ea0, ea1, eb0, eb1] = vertices(x);
    let (u, v) = (ea1 - ea0, eb1 - eb0);
    let ac = u.norm_squared() * v.norm_squared();
    if ac == 0.0 { 0.0 } else { u.cross(&v).norm_squared() / ac }
}

/// Handwritten vs autodiff floors of an edge-pair kernel: gradient `1e-6 scale lever^2`,
/// Hessian `1e-10`, `lever` = [`edge_pair_lever`].
///
/// Where the true gradient vanishes (an endpoint on the other edge's line) both sides are
/// rounding noise: a point-line gradient at distance r from a line of length l carries an
/// error of about eps r (r / l)^2, which the floor keeps below 1e-8.
fn edge_pair_handwritten(stencil: &Stencil<12>) -> CheckOptions {
    let lever = edge_pair_lever(&stencil.x);
    CheckOptions {
        gradient_floor: 1e-6 * stencil.scale * lever * lever,
        hessian_floor: 1e-10,
        ..CheckOptions::default()
    }
}

/// Central-difference options of an edge-pair kernel varying over the length `feature` (an
/// edge's length, the angle times the scale), or `None` when `feature` is below `1e-2` of
/// the scale, where rounding in the differences dominates.
fn edge_pair_finite_difference(stencil: &Stencil<12>, feature: f64) -> Option<CheckOptions> {
    let scale = stencil.scale;
    if feature < 1e-2 * scale {
        return None;
    }
    // Derivatives grow like the lever scale / feature: the step shrinks with its square.
    let step = (1e-6 * scale).min(1e-4 * feature * (feature / scale).min(1.0));
    Some(CheckOptions {
        gradient_floor: 1e-3 * scale,
        hessian_floor: 1e-6,
        relative_step: step / stencil.x.amax().max(1.0),
    })
}

/// The length over which the distance of type `dtype` varies: the shorter edge, and for
/// line-line (or `AUTO`) also the angle times the scale.
fn feature(dtype: EdgeEdgeDistanceType, stencil: &Stencil<12>) -> f64 {
    let [ea0, ea1, eb0, eb1] = vertices(&stencil.x);
    let shorter = (ea1 - ea0).norm().min((eb1 - eb0).norm());
    match dtype {
        EdgeEdgeDistanceType::EA_EB | EdgeEdgeDistanceType::AUTO => {
            shorter.min(edge_pair_sin_squared(&stencil.x).sqrt() * stencil.scale)
        }
        _ => shorter,
    }
}

/// How the edge-edge distance of type `dtype` is checked at a pair, or `None` where that
/// type's formula is not defined (line-line of edges parallel by
/// [`EDGE_EDGE_PARALLEL_THRESHOLD`]). `AUTO` is compared with central differences only where
/// its type does not change within the step.
pub fn edge_edge_sample(stencil: &Stencil<12>, dtype: EdgeEdgeDistanceType) -> Option<Sample<12>> {
    if dtype == EdgeEdgeDistanceType::EA_EB && edge_pair_sin_squared(&stencil.x) < EDGE_EDGE_PARALLEL_THRESHOLD {
        return None;
    }
    let resolved = if dtype == EdgeEdgeDistanceType::AUTO { edge_pair_distance_type(&stencil.x) } else { dtype };
    let handwritten_vs_autodiff = if resolved == EdgeEdgeDistanceType::EA_EB {
        line_line_conditioned(stencil, edge_pair_handwritten(stencil))
    } else {
        edge_pair_handwritten(stencil)
    };
    let sample = Sample {
        x: stencil.x,
        handwritten_vs_autodiff,
        autodiff_vs_finite_difference: edge_pair_finite_difference(stencil, feature(resolved, stencil)),
    };
    Some(if dtype == EdgeEdgeDistanceType::AUTO { with_stable_type(sample, edge_pair_distance_type) } else { sample })
}

/// Widens the floors of the line-line formula to its conditioning.
///
/// With $n = u \times v$ of relative rounding error $\epsilon / \sin\theta$, any two f64
/// evaluations of $(n \cdot w)^2 / |n|^2$ and its derivatives agree only to about
/// $8 \epsilon / \sin\theta$ relative (1.4e-8 at the parallel cut-off
/// $\sin^2\theta = 2.5 \times 10^{-16}$). The floors are raised so that the relative error
/// allowed is $\max(10^{-8}, 8 \epsilon / \sin\theta)$ of the derivative's size, and no less.
fn line_line_conditioned(stencil: &Stencil<12>, options: CheckOptions) -> CheckOptions {
    let sin_theta = edge_pair_sin_squared(&stencil.x).sqrt();
    let widen = (8.0 * f64::EPSILON / sin_theta / 1e-8).max(1.0);
    if widen == 1.0 {
        return options;
    }
    let [ea0, ea1, eb0, eb1] = vertices(&stencil.x);
    let gradient = crate::distance::line_line_distance_gradient(&ea0, &ea1, &eb0, &eb1).amax();
    let hessian = crate::distance::line_line_distance_hessian(&ea0, &ea1, &eb0, &eb1).amax();
    CheckOptions {
        gradient_floor: options.gradient_floor.max(gradient * widen),
        hessian_floor: options.hessian_floor.max(hessian * widen),
        ..options
    }
}

/// `count` samples of the edge-edge distance of type `dtype` at edge pairs cycling through
/// every [`EdgePairCase`] and scale, drawing a pair again where the type is not defined.
pub fn edge_edge_samples(count: usize, dtype: EdgeEdgeDistanceType, rng: &mut SampleRng) -> Vec<Sample<12>> {
    cycle_until(&EdgePairCase::ALL, count, rng, |case, scale, rng| {
        edge_edge_sample(&edge_pair_stencil(case, scale, rng), dtype)
    })
}

/// How the line-line distance is checked at a pair, or `None` for parallel edges.
pub fn line_line_sample(stencil: &Stencil<12>) -> Option<Sample<12>> {
    edge_edge_sample(stencil, EdgeEdgeDistanceType::EA_EB)
}

/// How the cross squared norm $|u \times v|^2$ is checked at a pair: everywhere, with
/// central differences over the scale (it is a polynomial).
pub fn cross_squarednorm_sample(stencil: &Stencil<12>) -> Sample<12> {
    Sample {
        x: stencil.x,
        handwritten_vs_autodiff: edge_pair_handwritten(stencil),
        autodiff_vs_finite_difference: edge_pair_finite_difference(stencil, stencil.scale),
    }
}
