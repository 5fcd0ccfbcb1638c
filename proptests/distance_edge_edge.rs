//! Edge-edge distances, line-line distance, cross squared norm and mollifiers: handwritten
//! kernels vs autodiff vs central differences, for every distance type, on uniform edges and
//! on hard ones (parallel and nearly parallel, crossing, an endpoint near the other edge,
//! the cross norm near the mollifier threshold) at coordinate scales 1e-4, 1 and 1e3.
//!
//! Inputs, floors and where finite differences apply come from `diffipc::verify::samples`.

use diffipc::distance::*;
use diffipc::verify::samples::{
    EdgeEdgeMollifierCase, EdgePairCase, MollifierCase, SampleRng, Stencil, cross_squarednorm_sample,
    edge_edge_mollifier_sample, edge_edge_mollifier_threshold_for, edge_edge_sample, edge_pair_distance_type,
    edge_pair_sin_squared, edge_pair_stencil, line_line_sample, mollifier_input,
};
use nalgebra::Vector3;
use proptest::prelude::*;

use crate::{assert_sample, cases, generated};

const TYPES: [EdgeEdgeDistanceType; 10] = {
    use EdgeEdgeDistanceType::*;
    [EA0_EB0, EA0_EB1, EA1_EB0, EA1_EB1, EA_EB0, EA_EB1, EA0_EB, EA1_EB, EA_EB, AUTO]
};

fn vertices(pair: &Stencil<12>) -> [Vector3<f64>; 4] {
    std::array::from_fn(|i| pair.x.fixed_rows::<3>(3 * i).into_owned())
}

/// Edge pairs of every [`EdgePairCase`]: uniform; nearly parallel (angles 1e-9 to 1e-3) or
/// exactly parallel, offset or collinear; crossing at a small separation; an endpoint close
/// to the other edge.
fn edge_pair() -> impl Strategy<Value = Stencil<12>> {
    generated(&EdgePairCase::ALL, edge_pair_stencil)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(64)))]

    #[test]
    fn edge_edge_distance_derivatives_match_for_every_type(pair in edge_pair()) {
        for dtype in TYPES {
            // None: line-line of parallel edges, whose formula is not defined. AUTO is
            // compared with differences only where its type is stable over the step.
            if let Some(sample) = edge_edge_sample(&pair, dtype) {
                assert_sample(&EdgeEdgeDistance { dtype }, &sample, &format!("{dtype:?} on {}", pair.case))?;
            }
        }
    }

    #[test]
    fn auto_edge_edge_distance_is_never_line_line_for_parallel_edges(pair in edge_pair()) {
        if edge_pair_sin_squared(&pair.x) < EDGE_EDGE_PARALLEL_THRESHOLD {
            prop_assert_ne!(edge_pair_distance_type(&pair.x), EdgeEdgeDistanceType::EA_EB);
        }
    }

    #[test]
    fn auto_edge_edge_distance_is_the_smallest_of_the_feature_distances(pair in edge_pair()) {
        // The segment distance is the minimum over the four point-segment distances and,
        // for crossing edges, the line-line distance; AUTO must pick it.
        let [ea0, ea1, eb0, eb1] = vertices(&pair);
        let sin_squared = edge_pair_sin_squared(&pair.x);
        let auto = edge_edge_distance(&ea0, &ea1, &eb0, &eb1, EdgeEdgeDistanceType::AUTO);
        let point_edge = [
            point_edge_distance(&ea0, &eb0, &eb1, PointEdgeDistanceType::AUTO),
            point_edge_distance(&ea1, &eb0, &eb1, PointEdgeDistanceType::AUTO),
            point_edge_distance(&eb0, &ea0, &ea1, PointEdgeDistanceType::AUTO),
            point_edge_distance(&eb1, &ea0, &ea1, PointEdgeDistanceType::AUTO),
        ];
        let smallest = point_edge.iter().copied().fold(f64::INFINITY, f64::min);
        // Line-line loses accuracy like 1 / sin(angle) for nearly parallel edges.
        let rounding = 1e-14 * pair.scale * pair.scale / sin_squared.sqrt().max(1e-8);
        prop_assert!(auto <= smallest * (1.0 + 1e-9) + rounding, "{auto:e} {smallest:e} {pair:?}");
        if edge_pair_distance_type(&pair.x) != EdgeEdgeDistanceType::EA_EB {
            // Nearly parallel edges classify with a determinant of relative accuracy
            // eps / sin^2(angle), so a neighbouring pair a little farther may win.
            let relative = 1e-9 + 1e-15 / sin_squared.max(1e-300);
            let tolerance = relative * smallest + 1e-14 * pair.scale * pair.scale;
            prop_assert!((auto - smallest).abs() <= tolerance, "{auto:e} {smallest:e} {pair:?}");
        }
    }

    #[test]
    fn line_line_distance_derivatives_match(pair in edge_pair()) {
        if let Some(sample) = line_line_sample(&pair) {
            assert_sample(&LineLineDistance, &sample, pair.case)?;
        }
    }

    #[test]
    fn cross_squarednorm_derivatives_match(pair in edge_pair()) {
        assert_sample(&EdgeEdgeCrossSquaredNorm, &cross_squarednorm_sample(&pair), pair.case)?;
    }

    #[test]
    fn edge_edge_mollifier_derivatives_match(
        pair in edge_pair(),
        case in prop::sample::select(&EdgeEdgeMollifierCase::ALL[..]),
        seed in any::<u64>(),
    ) {
        // eps_x the pair's rest threshold, or near, above or below its own cross norm.
        let eps_x = edge_edge_mollifier_threshold_for(&pair, case, &mut SampleRng::new(seed));
        let sample = edge_edge_mollifier_sample(&pair, eps_x);
        prop_assume!(sample.is_some());
        if let Some(sample) = sample {
            assert_sample(&EdgeEdgeMollifier { eps_x }, &sample, &format!("{case:?}, eps_x {eps_x:e}, on {}", pair.case))?;
        }
    }

    #[test]
    fn scalar_mollifier_derivatives_match(case in prop::sample::select(&MollifierCase::ALL[..]), seed in any::<u64>()) {
        let (energy, sample) = mollifier_input(case, &mut SampleRng::new(seed));
        assert_sample(&energy, &sample, &format!("{case:?}, eps_x {:e}", energy.eps_x))?;
    }
}
