//! Edge-edge distances, line-line distance, cross squared norm and mollifier: handwritten
//! kernels vs autodiff vs central differences, for every distance type, on uniform edges and
//! on hard ones (parallel and nearly parallel, crossing, an endpoint near the other edge,
//! the cross norm near the mollifier threshold) at coordinate scales 1e-4, 1 and 1e3.

use diffipc::distance::*;
use diffipc::scalar::{Handwritten, autodiff_hessian};
use diffipc::verify::{CheckOptions, check_at, relative_error};
use nalgebra::{SVector, Vector3};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

/// `PROPTEST_CASES` if set, else `default`.
fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

const TYPES: [EdgeEdgeDistanceType; 10] = {
    use EdgeEdgeDistanceType::*;
    [
        EA0_EB0, EA0_EB1, EA1_EB0, EA1_EB1, EA_EB0, EA_EB1, EA0_EB, EA1_EB, EA_EB, AUTO,
    ]
};

/// An edge pair, flattened, with its coordinate scale and a label of how it was made.
#[derive(Clone, Debug)]
struct Pair {
    x: SVector<f64, 12>,
    scale: f64,
    kind: &'static str,
}

impl Pair {
    fn vertices(&self) -> [Vector3<f64>; 4] {
        std::array::from_fn(|i| self.x.fixed_rows::<3>(3 * i).into_owned())
    }

    fn dtype(&self) -> EdgeEdgeDistanceType {
        let [ea0, ea1, eb0, eb1] = self.vertices();
        edge_edge_distance_type(&ea0, &ea1, &eb0, &eb1)
    }

    /// The extent of the pair over its shorter edge, at least 1 (capped for zero-length edges).
    fn lever(&self) -> f64 {
        let [ea0, ea1, eb0, eb1] = self.vertices();
        let shorter = (ea1 - ea0).norm().min((eb1 - eb0).norm());
        let extent = (ea0 - eb0)
            .norm()
            .max((ea1 - eb1).norm())
            .max((ea0 - eb1).norm())
            .max((ea1 - eb0).norm());
        (extent / shorter).clamp(1.0, 1e3)
    }

    /// $\sin^2$ of the angle between the edges (0 for a zero-length edge).
    fn sin_squared(&self) -> f64 {
        let [ea0, ea1, eb0, eb1] = self.vertices();
        let (u, v) = (ea1 - ea0, eb1 - eb0);
        let ac = u.norm_squared() * v.norm_squared();
        if ac == 0.0 {
            0.0
        } else {
            u.cross(&v).norm_squared() / ac
        }
    }
}

/// Handwritten == autodiff to 1e-8, floors `1e-6 * scale * lever^2` (gradient) and `1e-10`
/// (Hessian), `lever` = the pair's extent over its shorter edge (at least 1).
///
/// Where the true gradient vanishes (an endpoint on the other edge's line) both sides are
/// rounding noise: a point-line gradient at distance r from a line of length l carries an
/// error of about eps r (r / l)^2, which the floor keeps below 1e-8.
fn assert_handwritten<E: Handwritten<12>>(
    energy: &E,
    pair: &Pair,
    what: &str,
) -> Result<(), TestCaseError> {
    let (value, g, h) = autodiff_hessian(energy, &pair.x);
    let (g_hand, h_hand) = (energy.gradient(&pair.x), energy.hessian(&pair.x));
    prop_assert!(value.is_finite() && g_hand.iter().chain(h_hand.iter()).all(|v| v.is_finite()));
    let g_error = relative_error(&g_hand, &g, 1e-6 * pair.scale * pair.lever().powi(2));
    let h_error = relative_error(&h_hand, &h, 1e-10);
    prop_assert!(
        g_error < 1e-8 && h_error < 1e-8,
        "{what} on {}: {g_error:e} {h_error:e} at {pair:?}",
        pair.kind
    );
    Ok(())
}

/// Autodiff == central differences to 1e-5 with a step well below the features of the pair.
///
/// `feature` is the length over which the energy varies (an edge length, the angle times the
/// scale); the step stays far below it. Skipped when `feature` is below 1e-2 of the scale,
/// where rounding in the differences dominates; handwritten == autodiff covers those inputs.
fn assert_finite_differences<E: Handwritten<12>>(
    energy: &E,
    pair: &Pair,
    feature: f64,
    what: &str,
) -> Result<(), TestCaseError> {
    if feature < 1e-2 * pair.scale {
        return Ok(());
    }
    // Derivatives grow like the lever scale / feature: the step shrinks with its square.
    let step = (1e-6 * pair.scale).min(1e-4 * feature * (feature / pair.scale).min(1.0));
    let options = CheckOptions {
        gradient_floor: 1e-3 * pair.scale,
        hessian_floor: 1e-6,
        relative_step: step / pair.x.amax().max(1.0),
    };
    let check = check_at(energy, &pair.x, &options);
    prop_assert!(
        check.gradient_autodiff_vs_finite_difference < 1e-5
            && check.hessian_autodiff_vs_finite_difference < 1e-5,
        "{what}: {check:?} at {pair:?}"
    );
    Ok(())
}

/// Whether the AUTO type is the same at every point of the finite-difference stencil, so the
/// (only C1 across types) distance is smooth there.
fn type_is_stable(pair: &Pair, step: f64) -> bool {
    let dtype = pair.dtype();
    (0..12).all(|i| {
        [-1.0, 1.0].iter().all(|s| {
            let mut y = pair.clone();
            y.x[i] += s * step;
            y.dtype() == dtype
        })
    })
}

fn scale() -> impl Strategy<Value = f64> {
    prop_oneof![Just(1e-4), Just(1.0), Just(1e3)]
}

fn unit3() -> impl Strategy<Value = Vector3<f64>> {
    prop::array::uniform3(-1.0..1.0f64).prop_map(Vector3::from)
}

/// A unit vector perpendicular to `d` (`d` nonzero), built from `seed`.
fn perpendicular(d: &Vector3<f64>, seed: &Vector3<f64>) -> Vector3<f64> {
    let p = d.cross(seed);
    let p = if p.norm_squared() > 1e-12 {
        p
    } else {
        d.cross(&Vector3::new(d.y, d.z, -d.x + 0.5))
    };
    p.normalize()
}

/// Edge pairs: uniform; nearly parallel (angles 1e-9 to 1e-3) or exactly parallel, offset
/// or collinear; crossing at a small separation; an endpoint close to the other edge.
fn edge_pair() -> impl Strategy<Value = Pair> {
    (
        [unit3(), unit3(), unit3(), unit3(), unit3()],
        (
            -9.0..-3.0f64,
            -9.0..-2.0f64,
            0.1..0.9f64,
            0.1..0.9f64,
            0.3..1.5f64,
        ),
        0..6usize,
        scale(),
    )
        .prop_map(
            |([a0, a1, b0, b1, seed], (log_angle, log_offset, s, t, length), kind, scale)| {
                let angle = 10f64.powf(log_angle);
                let offset = 10f64.powf(log_offset);
                let (points, kind) = match kind {
                    0 => ([a0, a1, b0, b1], "uniform"),
                    1 | 2 => {
                        // Edge b is edge a's direction rotated by `angle`, placed near it.
                        let d = (a1 - a0).normalize();
                        let e = angle.cos() * d + angle.sin() * perpendicular(&d, &seed);
                        let base = if kind == 1 {
                            b0
                        } else {
                            a0 + s * (a1 - a0) + offset * seed
                        };
                        ([a0, a1, base, base + length * e], "nearly parallel")
                    }
                    3 => {
                        let d = a1 - a0;
                        let base = if s < 0.5 {
                            b0
                        } else {
                            a0 + 2.0 * (t - 0.5) * d * 2.0
                        };
                        (
                            [a0, a1, base, base + (length - 0.9) * 2.0 * d],
                            "parallel or collinear",
                        )
                    }
                    4 => {
                        // Edges crossing at parameters s, t, separated by `offset` along their normal.
                        let (u, v) = (a1 - a0, b1 - b0);
                        let n = u.cross(&v).normalize();
                        let shift = a0 + s * u - (b0 + t * v) + offset * n;
                        ([a0, a1, b0 + shift, b1 + shift], "crossing")
                    }
                    _ => {
                        // ea0 just off the interior of edge b.
                        let p = b0 + s * (b1 - b0) + offset * perpendicular(&(b1 - b0), &seed);
                        ([p, a1, b0, b1], "endpoint near edge")
                    }
                };
                let x = SVector::from_iterator(
                    points
                        .iter()
                        .flat_map(|v| (v * scale).iter().copied().collect::<Vec<_>>()),
                );
                Pair { x, scale, kind }
            },
        )
}

/// Whether a forced type's formula is defined and well-conditioned at `pair`: line-line only
/// for edges that are not parallel by [`EDGE_EDGE_PARALLEL_THRESHOLD`].
fn forced_type_is_defined(dtype: EdgeEdgeDistanceType, pair: &Pair) -> bool {
    dtype != EdgeEdgeDistanceType::EA_EB || pair.sin_squared() >= EDGE_EDGE_PARALLEL_THRESHOLD
}

/// The length over which the distance of type `dtype` varies: the shorter edge, and for
/// line-line also the angle times the scale.
fn feature(dtype: EdgeEdgeDistanceType, pair: &Pair) -> f64 {
    let [ea0, ea1, eb0, eb1] = pair.vertices();
    let shorter = (ea1 - ea0).norm().min((eb1 - eb0).norm());
    match dtype {
        EdgeEdgeDistanceType::EA_EB | EdgeEdgeDistanceType::AUTO => {
            shorter.min(pair.sin_squared().sqrt() * pair.scale)
        }
        _ => shorter,
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(64)))]

    #[test]
    fn edge_edge_distance_derivatives_match_for_every_type(pair in edge_pair()) {
        for dtype in TYPES {
            if !forced_type_is_defined(dtype, &pair) {
                continue;
            }
            let energy = EdgeEdgeDistance { dtype };
            assert_handwritten(&energy, &pair, &format!("{dtype:?}"))?;
            let step = 1e-6 * pair.scale;
            if dtype != EdgeEdgeDistanceType::AUTO || type_is_stable(&pair, step) {
                let resolved = if dtype == EdgeEdgeDistanceType::AUTO { pair.dtype() } else { dtype };
                assert_finite_differences(&energy, &pair, feature(resolved, &pair), &format!("{dtype:?}"))?;
            }
        }
    }

    #[test]
    fn auto_edge_edge_distance_is_never_line_line_for_parallel_edges(pair in edge_pair()) {
        if pair.sin_squared() < EDGE_EDGE_PARALLEL_THRESHOLD {
            prop_assert_ne!(pair.dtype(), EdgeEdgeDistanceType::EA_EB);
        }
    }

    #[test]
    fn auto_edge_edge_distance_is_the_smallest_of_the_feature_distances(pair in edge_pair()) {
        // The segment distance is the minimum over the four point-segment distances and,
        // for crossing edges, the line-line distance; AUTO must pick it.
        let [ea0, ea1, eb0, eb1] = pair.vertices();
        let auto = edge_edge_distance(&ea0, &ea1, &eb0, &eb1, EdgeEdgeDistanceType::AUTO);
        let point_edge = [
            point_edge_distance(&ea0, &eb0, &eb1, PointEdgeDistanceType::AUTO),
            point_edge_distance(&ea1, &eb0, &eb1, PointEdgeDistanceType::AUTO),
            point_edge_distance(&eb0, &ea0, &ea1, PointEdgeDistanceType::AUTO),
            point_edge_distance(&eb1, &ea0, &ea1, PointEdgeDistanceType::AUTO),
        ];
        let smallest = point_edge.iter().copied().fold(f64::INFINITY, f64::min);
        // Line-line loses accuracy like 1 / sin(angle) for nearly parallel edges.
        let rounding = 1e-14 * pair.scale * pair.scale / pair.sin_squared().sqrt().max(1e-8);
        prop_assert!(auto <= smallest * (1.0 + 1e-9) + rounding, "{auto:e} {smallest:e} {pair:?}");
        if pair.dtype() != EdgeEdgeDistanceType::EA_EB {
            // Nearly parallel edges classify with a determinant of relative accuracy
            // eps / sin^2(angle), so a neighbouring pair a little farther may win.
            let relative = 1e-9 + 1e-15 / pair.sin_squared().max(1e-300);
            let tolerance = relative * smallest + 1e-14 * pair.scale * pair.scale;
            prop_assert!((auto - smallest).abs() <= tolerance, "{auto:e} {smallest:e} {pair:?}");
        }
    }

    #[test]
    fn line_line_distance_derivatives_match(pair in edge_pair()) {
        if pair.sin_squared() >= EDGE_EDGE_PARALLEL_THRESHOLD {
            assert_handwritten(&LineLineDistance, &pair, "line-line")?;
            assert_finite_differences(&LineLineDistance, &pair, feature(EdgeEdgeDistanceType::EA_EB, &pair), "line-line")?;
        }
    }

    #[test]
    fn cross_squarednorm_derivatives_match(pair in edge_pair()) {
        assert_handwritten(&EdgeEdgeCrossSquaredNorm, &pair, "cross")?;
        assert_finite_differences(&EdgeEdgeCrossSquaredNorm, &pair, pair.scale, "cross")?;
    }

    #[test]
    fn edge_edge_mollifier_derivatives_match(pair in edge_pair(), log_ratio in -3.0..3.0f64, near in -1e-6..1e-6f64, at_threshold in any::<bool>()) {
        // eps_x either a multiple of the pair's own cross norm (x near eps_x when the ratio
        // is near 1) or the rest threshold of the pair.
        let [ea0, ea1, eb0, eb1] = pair.vertices();
        let x = edge_edge_cross_squarednorm(&ea0, &ea1, &eb0, &eb1);
        let eps_x = if at_threshold || x == 0.0 {
            edge_edge_mollifier_threshold(&ea0, &ea1, &eb0, &eb1)
        } else if log_ratio.abs() < 0.5 {
            x * (1.0 + near)
        } else {
            x * 10f64.powf(log_ratio)
        };
        prop_assume!(eps_x > 0.0);
        let energy = EdgeEdgeMollifier { eps_x };
        // Floors: 1e-6 of the sizes m'(x) |grad x| and m''(x) |grad x|^2 can reach, since
        // m' vanishes at x = eps_x, where both sides are rounding noise of (eps_x - x).
        let (u, v) = (ea1 - ea0, eb1 - eb0);
        let grad_x = 2.0 * u.norm() * v.norm() * u.norm().max(v.norm());
        let gradient_floor = 1e-6 * 2.0 / eps_x * grad_x;
        let hessian_floor = 1e-6 * 2.0 / (eps_x * eps_x) * grad_x * grad_x;
        let (_, g, h) = autodiff_hessian(&energy, &pair.x);
        let g_error = relative_error(&energy.gradient(&pair.x), &g, gradient_floor);
        let h_error = relative_error(&energy.hessian(&pair.x), &h, hessian_floor);
        prop_assert!(g_error < 1e-8 && h_error < 1e-8, "{g_error:e} {h_error:e} at {pair:?}");
        // m is only C1 at x = eps_x: skip finite differences whose stencil straddles it. m
        // ramps up over angles of about sqrt(eps_x / (|u|^2 |v|^2)); the step resolves that.
        let ramp_angle = (eps_x / (u.norm_squared() * v.norm_squared())).sqrt();
        let feature = ramp_angle.min(1.0) * u.norm().min(v.norm());
        if (x - eps_x).abs() > 1e-3 * eps_x && feature > 1e-4 * pair.scale {
            let step = (1e-6 * pair.scale).min(1e-4 * feature);
            let options = CheckOptions {
                gradient_floor,
                hessian_floor,
                relative_step: step / pair.x.amax().max(1.0),
            };
            let check = check_at(&energy, &pair.x, &options);
            prop_assert!(
                check.gradient_autodiff_vs_finite_difference < 1e-5
                    && check.hessian_autodiff_vs_finite_difference < 1e-5,
                "{check:?} at eps_x {eps_x:e}, x {x:e}, {pair:?}"
            );
        }
    }

    #[test]
    fn scalar_mollifier_derivatives_match(x in 0.0..2.0f64, log_eps in -8.0..3.0f64) {
        let eps_x = 10f64.powf(log_eps);
        let energy = Mollifier { eps_x };
        let x = SVector::<f64, 1>::new(x * eps_x);
        let check = check_at(&energy, &x, &CheckOptions { gradient_floor: 1e-10 / eps_x, hessian_floor: 1e-10 / (eps_x * eps_x), relative_step: 1e-6 * eps_x / x.amax().max(1.0) });
        prop_assert!(check.gradient_handwritten_vs_autodiff < 1e-8 && check.hessian_handwritten_vs_autodiff < 1e-8, "{check:?}");
        if (x[0] - eps_x).abs() > 1e-3 * eps_x {
            prop_assert!(check.gradient_autodiff_vs_finite_difference < 1e-5 && check.hessian_autodiff_vs_finite_difference < 1e-5, "{check:?}");
        }
    }
}
