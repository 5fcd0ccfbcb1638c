use nalgebra::{SVector, Vector3};

use super::{CheckOptions, EdgePairCase, Sample, SampleRng, Stencil, cycle_until, edge_pair_stencil, vertex};
use crate::distance::{EdgeEdgeMollifier, Mollifier, edge_edge_cross_squarednorm, edge_edge_mollifier_threshold};

/// Where the argument $x$ of the scalar mollifier lies against its threshold $\epsilon_x$
/// (drawn from $10^{-8}$ to $10^3$).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MollifierCase {
    /// $x$ uniform in $[0, 2 \epsilon_x)$.
    Uniform,
    /// $x$ within $10^{-7}$ to $10^{-2}$ (relative) of $\epsilon_x$ on either side, or on it.
    NearThreshold,
    /// $x$ from $10^{-8} \epsilon_x$ to $10^{-1} \epsilon_x$.
    WellBelow,
}

impl MollifierCase {
    /// Every case.
    pub const ALL: [Self; 3] = [Self::Uniform, Self::NearThreshold, Self::WellBelow];
}

/// A scalar mollifier and an argument placed as `case` says, with the options to check it:
/// floors $10^{-10} / \epsilon_x$ (gradient) and $10^{-10} / \epsilon_x^2$ (Hessian), and
/// central differences (step $10^{-6} \epsilon_x$) except within $10^{-3} \epsilon_x$ of the
/// threshold, where $m$ is only $C^1$.
///
/// Gaps to the threshold stay above $10^{-7}$: below, autodiff's $m'$ (a difference of two
/// terms of size $2/\epsilon_x$) is rounding noise against the floor.
pub fn mollifier_input(case: MollifierCase, rng: &mut SampleRng) -> (Mollifier, Sample<1>) {
    let eps_x = rng.log_uniform(-8.0, 3.0);
    let x = match case {
        MollifierCase::Uniform => rng.uniform(0.0, 2.0) * eps_x,
        MollifierCase::NearThreshold if rng.unit() < 0.1 => eps_x,
        MollifierCase::NearThreshold => eps_x * (1.0 + rng.sign() * rng.log_uniform(-7.0, -2.0)),
        MollifierCase::WellBelow => eps_x * rng.log_uniform(-8.0, -1.0),
    };
    let energy = Mollifier { eps_x };
    (energy, mollifier_sample(&energy, x))
}

/// `count` scalar mollifier inputs cycling through every [`MollifierCase`].
pub fn mollifier_inputs(count: usize, rng: &mut SampleRng) -> Vec<(Mollifier, Sample<1>)> {
    (0..count).map(|i| mollifier_input(MollifierCase::ALL[i % MollifierCase::ALL.len()], rng)).collect()
}

/// How the scalar mollifier `energy` is checked at `x` (see [`mollifier_input`]).
pub fn mollifier_sample(energy: &Mollifier, x: f64) -> Sample<1> {
    let eps_x = energy.eps_x;
    let x = SVector::<f64, 1>::new(x);
    let options = CheckOptions {
        gradient_floor: 1e-10 / eps_x,
        hessian_floor: 1e-10 / (eps_x * eps_x),
        relative_step: 1e-6 * eps_x / x.amax().max(1.0),
    };
    Sample {
        x,
        handwritten_vs_autodiff: options,
        autodiff_vs_finite_difference: ((x[0] - eps_x).abs() > 1e-3 * eps_x).then_some(options),
    }
}

/// How the threshold $\epsilon_x$ of an edge-edge mollifier is chosen against the pair's
/// cross squared norm $x = |u \times v|^2$.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum EdgeEdgeMollifierCase {
    /// The pair's own rest threshold $10^{-3} |u|^2 |v|^2$ (nearly parallel pairs fall below it).
    RestThreshold,
    /// $\epsilon_x$ within $10^{-9}$ to $10^{-2}$ (relative) of $x$, on either side.
    NearCrossNorm,
    /// $\epsilon_x$ from $10^{0.5}$ to $10^3$ times $x$: the mollifier ramping.
    CrossNormBelow,
    /// $\epsilon_x$ from $10^{-3}$ to $10^{-0.5}$ times $x$: the mollifier at 1.
    CrossNormAbove,
}

impl EdgeEdgeMollifierCase {
    /// Every case.
    pub const ALL: [Self; 4] = [Self::RestThreshold, Self::NearCrossNorm, Self::CrossNormBelow, Self::CrossNormAbove];
}

/// The threshold $\epsilon_x$ for the edge pair `stencil` chosen as `case` says (the rest
/// threshold when the cross norm is 0); 0 when an edge has zero length.
pub fn edge_edge_mollifier_threshold_for(
    stencil: &Stencil<12>,
    case: EdgeEdgeMollifierCase,
    rng: &mut SampleRng,
) -> f64 {
    let [ea0, ea1, eb0, eb1]: [Vector3<f64>; 4] = std::array::from_fn(|i| vertex(&stencil.x, i));
    let x = edge_edge_cross_squarednorm(&ea0, &ea1, &eb0, &eb1);
    match case {
        _ if x == 0.0 => edge_edge_mollifier_threshold(&ea0, &ea1, &eb0, &eb1),
        EdgeEdgeMollifierCase::RestThreshold => edge_edge_mollifier_threshold(&ea0, &ea1, &eb0, &eb1),
        EdgeEdgeMollifierCase::NearCrossNorm => x * (1.0 + rng.sign() * rng.log_uniform(-9.0, -2.0)),
        EdgeEdgeMollifierCase::CrossNormBelow => x * rng.log_uniform(0.5, 3.0),
        EdgeEdgeMollifierCase::CrossNormAbove => x * rng.log_uniform(-3.0, -0.5),
    }
}

/// How the edge-edge mollifier with threshold `eps_x` is checked at a pair, or `None` when
/// `eps_x` is not positive.
///
/// Floors are $10^{-6}$ of the sizes $m'(x) |\nabla x|$ and $m''(x) |\nabla x|^2$ can reach,
/// since $m'$ vanishes at $x = \epsilon_x$, where both sides are rounding noise of
/// $\epsilon_x - x$. Central differences skip stencils within $10^{-3} \epsilon_x$ of the
/// threshold ($m$ is only $C^1$ there) and pairs whose ramp is far below the scale: $m$
/// ramps up over angles of about $\sqrt{\epsilon_x / (|u|^2 |v|^2)}$ and the step resolves that.
pub fn edge_edge_mollifier_sample(stencil: &Stencil<12>, eps_x: f64) -> Option<Sample<12>> {
    if eps_x <= 0.0 {
        return None;
    }
    let [ea0, ea1, eb0, eb1]: [Vector3<f64>; 4] = std::array::from_fn(|i| vertex(&stencil.x, i));
    let x = edge_edge_cross_squarednorm(&ea0, &ea1, &eb0, &eb1);
    let (u, v) = (ea1 - ea0, eb1 - eb0);
    let grad_x = 2.0 * u.norm() * v.norm() * u.norm().max(v.norm());
    let options = CheckOptions {
        gradient_floor: 1e-6 * 2.0 / eps_x * grad_x,
        hessian_floor: 1e-6 * 2.0 / (eps_x * eps_x) * grad_x * grad_x,
        ..CheckOptions::default()
    };
    let ramp_angle = (eps_x / (u.norm_squared() * v.norm_squared())).sqrt();
    let feature = ramp_angle.min(1.0) * u.norm().min(v.norm());
    let finite_difference = ((x - eps_x).abs() > 1e-3 * eps_x && feature > 1e-4 * stencil.scale).then(|| {
        let step = (1e-6 * stencil.scale).min(1e-4 * feature);
        CheckOptions { relative_step: step / stencil.x.amax().max(1.0), ..options }
    });
    Some(Sample { x: stencil.x, handwritten_vs_autodiff: options, autodiff_vs_finite_difference: finite_difference })
}

/// An edge-edge mollifier and a pair: the pair placed as `pair_case` says at `scale`, the
/// threshold as `case` says; `None` when the threshold comes out 0 (a zero-length edge).
pub fn edge_edge_mollifier_input(
    pair_case: EdgePairCase,
    case: EdgeEdgeMollifierCase,
    scale: f64,
    rng: &mut SampleRng,
) -> Option<(EdgeEdgeMollifier, Sample<12>)> {
    let stencil = edge_pair_stencil(pair_case, scale, rng);
    let eps_x = edge_edge_mollifier_threshold_for(&stencil, case, rng);
    edge_edge_mollifier_sample(&stencil, eps_x).map(|sample| (EdgeEdgeMollifier { eps_x }, sample))
}

/// `count` edge-edge mollifier inputs cycling through every scale and every pair of an
/// [`EdgePairCase`] and an [`EdgeEdgeMollifierCase`] (an input whose threshold comes out 0
/// is drawn again).
pub fn edge_edge_mollifier_inputs(count: usize, rng: &mut SampleRng) -> Vec<(EdgeEdgeMollifier, Sample<12>)> {
    let (pairs, thresholds) = (EdgePairCase::ALL.len(), EdgeEdgeMollifierCase::ALL.len());
    // 7 and 4 are coprime: the k-th pair of cases meets both lists in turn, so short lists
    // already vary both.
    let cases: Vec<_> = (0..pairs * thresholds)
        .map(|k| (EdgePairCase::ALL[k % pairs], EdgeEdgeMollifierCase::ALL[k % thresholds]))
        .collect();
    cycle_until(&cases, count, rng, |(pair_case, case), scale, rng| {
        edge_edge_mollifier_input(pair_case, case, scale, rng)
    })
}
