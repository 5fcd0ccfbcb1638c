use std::time::Instant;

use diffipc::Error;
use diffipc::ccd::*;
use diffipc::distance::{
    EdgeEdgeDistanceType, PointEdgeDistanceType, PointTriangleDistanceType, edge_edge_distance, point_edge_distance,
    point_point_distance, point_triangle_distance,
};
use nalgebra::{SVector, Vector2, Vector3};

pub(crate) fn v3(x: f64, y: f64, z: f64) -> Vector3<f64> {
    Vector3::new(x, y, z)
}

pub(crate) fn lerp<const DIM: usize>(a: &SVector<f64, DIM>, b: &SVector<f64, DIM>, t: f64) -> SVector<f64, DIM> {
    a + (b - a) * t
}

fn with(min_distance: f64, tmax: f64) -> CcdOptions {
    CcdOptions { min_distance, tmax, ..CcdOptions::default() }
}

/// A small deterministic generator (xorshift64*), so failures reproduce.
pub(crate) struct Rng(pub(crate) u64);

impl Rng {
    pub(crate) fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    pub(crate) fn point(&mut self) -> Vector3<f64> {
        v3(self.uniform(), self.uniform(), self.uniform()) * 2.0 - v3(1.0, 1.0, 1.0)
    }
}

// ---------------------------------------------------------------------------------------
// The benchmark queries of Wang et al. 2021 (unit-tests scene) with exact ground truth.

/// Each query: 8 points (exact doubles) and the ground truth.
pub(crate) fn read_queries(kind: &str) -> Vec<([Vector3<f64>; 8], bool)> {
    let folder = format!("{}/../shared/data/ccd-queries/unit-tests/{kind}", env!("CARGO_MANIFEST_DIR"));
    let mut files: Vec<_> = std::fs::read_dir(&folder)
        .unwrap_or_else(|e| panic!("{folder}: {e}"))
        .map(|entry| entry.unwrap().path())
        .filter(|path| path.extension().is_some_and(|e| e == "csv"))
        .collect();
    files.sort();
    let mut queries = Vec::new();
    for file in files {
        let text = std::fs::read_to_string(&file).unwrap();
        let rows: Vec<(Vector3<f64>, bool)> = text
            .lines()
            .filter(|line| !line.trim().is_empty())
            .map(|line| {
                let fields: Vec<i128> = line.split(',').map(|f| f.trim().parse().unwrap()).collect();
                let coordinate = |i: usize| {
                    let (numerator, denominator) = (fields[2 * i], fields[2 * i + 1]);
                    let value = numerator as f64 / denominator as f64;
                    assert_eq!((value * denominator as f64) as i128, numerator, "not an exact double");
                    value
                };
                (v3(coordinate(0), coordinate(1), coordinate(2)), fields[6] == 1)
            })
            .collect();
        assert_eq!(rows.len() % 8, 0, "{}", file.display());
        for chunk in rows.chunks(8) {
            let points: [Vector3<f64>; 8] = std::array::from_fn(|i| chunk[i].0);
            queries.push((points, chunk[0].1));
        }
    }
    queries
}

fn run_query(kind: &str, x: &[Vector3<f64>; 8], options: &CcdOptions) -> Option<f64> {
    let [a, b, c, d, e, f, g, h] = x;
    match kind {
        "edge-edge" => edge_edge_ccd(a, b, c, d, e, f, g, h, options),
        _ => point_triangle_ccd(a, b, c, d, e, f, g, h, options),
    }
    .unwrap()
}

#[test]
fn benchmark_queries_have_no_false_negatives() {
    let mut total = 0;
    let mut false_positives = Vec::new();
    let mut false_negatives = Vec::new();
    let mut elapsed = 0.0;
    for kind in ["edge-edge", "vertex-face"] {
        let queries = read_queries(kind);
        for (index, (x, truth)) in queries.iter().enumerate() {
            let start = Instant::now();
            let toi = run_query(kind, x, &CcdOptions::default());
            elapsed += start.elapsed().as_secs_f64();
            total += 1;
            match (toi, truth) {
                (Some(toi), false) => false_positives.push(format!("{kind} #{index}: toi {toi}")),
                (None, true) => false_negatives.push(format!("{kind} #{index}")),
                _ => {}
            }
        }
    }
    assert_eq!(total, 324);
    println!("{total} queries in {:.3} ms", elapsed * 1e3);
    println!("{} false positives:", false_positives.len());
    for line in &false_positives {
        println!("  {line}");
    }
    assert!(false_negatives.is_empty(), "false negatives: {false_negatives:?}");
}

#[test]
fn benchmark_collisions_are_reported_with_min_distance_too() {
    // Keeping a separation can only make a query report earlier, never miss.
    for kind in ["edge-edge", "vertex-face"] {
        for (x, truth) in read_queries(kind) {
            let plain = run_query(kind, &x, &CcdOptions::default());
            let separated = run_query(kind, &x, &with(1e-3, 1.0));
            if truth {
                assert!(separated.is_some());
            }
            if let (Some(plain), Some(separated)) = (plain, separated) {
                assert!(separated <= plain + 1e-6, "{separated} > {plain}");
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// The seed case and simple trajectories.

pub(crate) fn seed() -> [Vector3<f64>; 8] {
    let (t0, t1, t2) = (v3(0.0, 0.0, 0.0), v3(1.0, 0.0, 0.0), v3(0.0, 0.0, 1.0));
    [v3(0.2, -1.0, 0.2), t0, t1, t2, v3(0.2, 1.0, 0.2), t0, t1, t2]
}

#[test]
fn point_through_static_triangle_hits_at_one_half() {
    let toi = run_query("vertex-face", &seed(), &CcdOptions::default()).unwrap();
    assert!(toi <= 0.5 && (toi - 0.5).abs() < 1e-8, "{toi}");
}

#[test]
fn tmax_before_the_impact_finds_nothing() {
    assert_eq!(run_query("vertex-face", &seed(), &with(0.0, 0.3)), None);
    let toi = run_query("vertex-face", &seed(), &with(0.0, 0.6)).unwrap();
    assert!((toi - 0.5).abs() < 1e-8);
    // tmax exactly at the impact still sees it.
    let toi = run_query("vertex-face", &seed(), &with(0.0, 0.5)).unwrap();
    assert!((toi - 0.5).abs() < 1e-8);
}

#[test]
fn point_missing_the_triangle_is_not_a_collision() {
    let mut x = seed();
    x[0].x = 0.6;
    x[4].x = 0.6;
    x[0].z = 0.6;
    x[4].z = 0.6; // u + v = 1.2: through the plane, outside the triangle
    assert_eq!(run_query("vertex-face", &x, &CcdOptions::default()), None);
}

#[test]
fn start_closer_than_min_distance_gives_zero() {
    let mut x = seed();
    x[0].y = 0.0; // starts on the triangle
    assert_eq!(run_query("vertex-face", &x, &CcdOptions::default()), Some(0.0));
    let toi = run_query("vertex-face", &seed(), &with(1.5, 1.0)).unwrap();
    assert_eq!(toi, 0.0);
}

#[test]
fn min_distance_stops_the_point_short_of_the_triangle() {
    for min_distance in [1e-6, 1e-3, 0.1] {
        let x = seed();
        let toi = run_query("vertex-face", &x, &with(min_distance, 1.0)).unwrap();
        let exact = 0.5 - min_distance / 2.0;
        assert!(toi <= exact && exact - toi < 1e-6, "{min_distance}: {toi}");
        let at = |i: usize| lerp(&x[i], &x[i + 4], toi);
        let distance = point_triangle_distance(&at(0), &at(1), &at(2), &at(3), PointTriangleDistanceType::AUTO);
        assert!(distance >= min_distance * min_distance * (1.0 - 1e-12), "{distance}");
    }
}

/// Squared distance of the query's primitives at time t.
pub(crate) fn distance_at(kind: &str, x: &[Vector3<f64>; 8], t: f64) -> f64 {
    let at = |i: usize| lerp(&x[i], &x[i + 4], t);
    match kind {
        "edge-edge" => edge_edge_distance(&at(0), &at(1), &at(2), &at(3), EdgeEdgeDistanceType::AUTO),
        _ => point_triangle_distance(&at(0), &at(1), &at(2), &at(3), PointTriangleDistanceType::AUTO),
    }
}

#[test]
fn random_trajectories_keep_min_distance_before_the_toi() {
    // Points near a unit-scale configuration moving up to their own size: many contacts.
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let samples = 400;
    for kind in ["edge-edge", "vertex-face"] {
        let (mut hits, mut misses) = (0, 0);
        for _ in 0..200 {
            let x: [Vector3<f64>; 8] = std::array::from_fn(|_| rng.point());
            for min_distance in [0.0, 0.05] {
                let toi = run_query(kind, &x, &with(min_distance, 1.0));
                // Before the toi the distance never drops below min_distance ...
                let before = match toi {
                    Some(toi) => {
                        (0..samples).map(|s| toi * s as f64 / samples as f64).filter(|&t| t < toi).collect::<Vec<_>>()
                    }
                    None => (0..=samples).map(|s| s as f64 / samples as f64).collect(),
                };
                for t in before {
                    let d = distance_at(kind, &x, t);
                    assert!(d >= min_distance * min_distance * (1.0 - 1e-9) - 1e-15, "{kind} {x:?} t {t} d {d}");
                }
                // ... and after a reported toi the primitives come about as close as
                // min_distance (each component of their difference within it, so the distance
                // within sqrt(3) min_distance; the rest is the sampling's slack).
                match toi {
                    Some(toi) => {
                        hits += 1;
                        let approach = (0..=samples)
                            .map(|s| toi + (1.0 - toi) * s as f64 / samples as f64)
                            .map(|t| distance_at(kind, &x, t).sqrt())
                            .fold(f64::INFINITY, f64::min);
                        let reach = 3f64.sqrt() * min_distance + 0.03;
                        assert!(approach <= reach, "{kind} {x:?}: toi {toi}, closest {approach}");
                    }
                    None => misses += 1,
                }
            }
        }
        assert!(hits > 20 && misses > 20, "{kind}: {hits} hits, {misses} misses");
    }
}

// ---------------------------------------------------------------------------------------
// Parallel and degenerate configurations.

/// Contacts along a curve (parallel edges, a segment-like triangle) leave a whole curve of
/// roots to refine; a modest iteration cap ends them early with a conservative time of
/// impact close to the contact (the default cap takes about 3 s in release, as IPC Toolkit).
fn curve_options() -> CcdOptions {
    CcdOptions { max_iterations: 200_000, ..CcdOptions::default() }
}

#[test]
fn parallel_edges_moving_into_each_other() {
    // Two parallel edges, 1 apart in z, closing at speed 2: touch at t = 0.5 along a segment.
    let (ea0, ea1) = (v3(0.0, 0.0, 0.0), v3(1.0, 0.0, 0.0));
    let (eb0, eb1) = (v3(0.5, 0.0, 1.0), v3(1.5, 0.0, 1.0));
    let down = v3(0.0, 0.0, -1.0);
    let start = Instant::now();
    let toi =
        edge_edge_ccd(&ea0, &ea1, &eb0, &eb1, &ea0, &ea1, &(eb0 + 2.0 * down), &(eb1 + 2.0 * down), &curve_options())
            .unwrap()
            .unwrap();
    assert!(toi <= 0.5 && 0.5 - toi < 1e-4, "{toi}");
    assert!(start.elapsed().as_secs_f64() < 10.0);
    // Parallel and sliding past one another without ever closing the gap.
    let toi = edge_edge_ccd(
        &ea0,
        &ea1,
        &eb0,
        &eb1,
        &ea0,
        &ea1,
        &(eb0 + v3(3.0, 0.0, 0.0)),
        &(eb1 + v3(3.0, 0.0, 0.0)),
        &CcdOptions::default(),
    )
    .unwrap();
    assert_eq!(toi, None);
}

#[test]
fn zero_length_edge_acts_as_a_point() {
    // Edge a collapsed to a point passing through the middle of edge b.
    let p_t0 = v3(0.5, -1.0, 0.0);
    let p_t1 = v3(0.5, 1.0, 0.0);
    let (eb0, eb1) = (v3(0.0, 0.0, 0.0), v3(1.0, 0.0, 0.0));
    let toi =
        edge_edge_ccd(&p_t0, &p_t0, &eb0, &eb1, &p_t1, &p_t1, &eb0, &eb1, &CcdOptions::default()).unwrap().unwrap();
    assert!((toi - 0.5).abs() < 1e-8 && toi <= 0.5);
    // Both edges collapsed: point-point.
    let toi = edge_edge_ccd(&p_t0, &p_t0, &eb0, &eb0, &p_t1, &p_t1, &eb0, &eb0, &CcdOptions::default()).unwrap();
    assert_eq!(toi, None);
    let q = v3(0.5, 0.0, 0.0);
    let toi = edge_edge_ccd(&p_t0, &p_t0, &q, &q, &p_t1, &p_t1, &q, &q, &CcdOptions::default()).unwrap().unwrap();
    assert!((toi - 0.5).abs() < 1e-8 && toi <= 0.5);
}

#[test]
fn degenerate_triangle_is_hit_along_its_segment() {
    // A zero-area triangle (all on the x axis) crossed by a point.
    let (t0, t1, t2) = (v3(0.0, 0.0, 0.0), v3(1.0, 0.0, 0.0), v3(2.0, 0.0, 0.0));
    let toi =
        point_triangle_ccd(&v3(0.5, -1.0, 0.0), &t0, &t1, &t2, &v3(0.5, 1.0, 0.0), &t0, &t1, &t2, &curve_options())
            .unwrap()
            .unwrap();
    assert!(toi <= 0.5 && 0.5 - toi < 1e-4, "{toi}");
}

#[test]
fn coplanar_motion_crossing_an_edge() {
    // The point moves inside the triangle's plane, entering through the edge x = 0 at t = 0.25.
    let (t0, t1, t2) = (v3(0.0, 0.0, 0.0), v3(1.0, 0.0, 0.0), v3(0.0, 0.0, 1.0));
    let toi = point_triangle_ccd(
        &v3(-0.25, 0.0, 0.25),
        &t0,
        &t1,
        &t2,
        &v3(0.75, 0.0, 0.25),
        &t0,
        &t1,
        &t2,
        &CcdOptions::default(),
    )
    .unwrap()
    .unwrap();
    assert!(toi <= 0.25 && 0.25 - toi < 1e-8, "{toi}");
    // Coplanar edges crossing in their common plane.
    let toi = edge_edge_ccd(
        &v3(-1.0, 0.0, 0.0),
        &v3(1.0, 0.0, 0.0),
        &v3(0.0, 0.0, -2.0),
        &v3(0.0, 0.0, -1.0),
        &v3(-1.0, 0.0, 0.0),
        &v3(1.0, 0.0, 0.0),
        &v3(0.0, 0.0, 0.0),
        &v3(0.0, 0.0, 1.0),
        &CcdOptions::default(),
    )
    .unwrap()
    .unwrap();
    assert!(toi <= 0.5 && 0.5 - toi < 1e-8, "{toi}");
}

#[test]
fn point_edge_in_2d_and_3d() {
    let (e0, e1) = (Vector2::new(-1.0, 0.0), Vector2::new(1.0, 0.0));
    let toi =
        point_edge_ccd(&Vector2::new(0.3, -1.0), &e0, &e1, &Vector2::new(0.3, 3.0), &e0, &e1, &CcdOptions::default())
            .unwrap()
            .unwrap();
    assert!(toi <= 0.25 && 0.25 - toi < 1e-8, "{toi}");
    let toi =
        point_edge_ccd(&Vector2::new(1.5, -1.0), &e0, &e1, &Vector2::new(1.5, 3.0), &e0, &e1, &CcdOptions::default())
            .unwrap();
    assert_eq!(toi, None);
    // Minimum separation in 2D, checked with the distance kernel.
    let (p_t0, p_t1) = (Vector2::new(0.3, -1.0), Vector2::new(0.3, 3.0));
    let toi = point_edge_ccd(&p_t0, &e0, &e1, &p_t1, &e0, &e1, &with(0.01, 1.0)).unwrap().unwrap();
    let distance = point_edge_distance(&lerp(&p_t0, &p_t1, toi), &e0, &e1, PointEdgeDistanceType::AUTO);
    assert!(distance >= 1e-4 * (1.0 - 1e-12) && (0.2475 - toi) < 1e-6, "{toi} {distance}");
    // 3D, the edge moving and rotating onto a static point.
    let p = v3(0.0, 0.0, 0.0);
    let toi = point_edge_ccd(
        &p,
        &v3(-1.0, 1.0, 0.0),
        &v3(1.0, 1.0, 1.0),
        &p,
        &v3(-1.0, -1.0, 0.0),
        &v3(1.0, -1.0, -1.0),
        &CcdOptions::default(),
    )
    .unwrap()
    .unwrap();
    assert!(toi <= 0.5 && 0.5 - toi < 1e-8, "{toi}");
}

#[test]
fn point_point_in_2d_and_3d() {
    let toi = point_point_ccd(
        &v3(0.0, -1.0, 0.0),
        &v3(0.0, 1.0, 0.0),
        &v3(0.0, 1.0, 0.0),
        &v3(0.0, -1.0, 0.0),
        &CcdOptions::default(),
    )
    .unwrap()
    .unwrap();
    assert!(toi <= 0.5 && 0.5 - toi < 1e-8, "{toi}");
    let (p0_t0, p1_t0) = (Vector2::new(0.0, 0.0), Vector2::new(4.0, 0.0));
    let toi = point_point_ccd(&p0_t0, &p1_t0, &p0_t0, &Vector2::new(0.0, 0.0), &with(1.0, 1.0)).unwrap().unwrap();
    let distance = point_point_distance(&p0_t0, &lerp(&p1_t0, &Vector2::new(0.0, 0.0), toi));
    assert!(distance >= 1.0 * (1.0 - 1e-12) && 0.75 - toi < 1e-6, "{toi}");
    // Passing side by side, 0.1 apart.
    let toi = point_point_ccd(
        &v3(0.0, -1.0, 0.0),
        &v3(0.1, 1.0, 0.0),
        &v3(0.0, 1.0, 0.0),
        &v3(0.1, -1.0, 0.0),
        &CcdOptions::default(),
    )
    .unwrap();
    assert_eq!(toi, None);
}

#[test]
fn huge_and_tiny_coordinates() {
    for scale in [1e-4, 1e3] {
        let x = seed().map(|p| p * scale);
        let options = CcdOptions { tolerance: 1e-6 * scale, ..CcdOptions::default() };
        let toi = run_query("vertex-face", &x, &options).unwrap();
        assert!(toi <= 0.5 && 0.5 - toi < 1e-8, "{scale}: {toi}");
    }
}

// ---------------------------------------------------------------------------------------
// The iteration cap and bad input.

#[test]
fn iteration_cap_ends_quickly_with_a_conservative_collision() {
    for max_iterations in [1, 5, 100] {
        let options = CcdOptions { max_iterations, ..CcdOptions::default() };
        let toi = run_query("vertex-face", &seed(), &options).unwrap();
        assert!(toi <= 0.5);
    }
    // Edges sliding along each other in contact for the whole step: a root everywhere.
    let (a0, a1) = (v3(0.0, 0.0, 0.0), v3(1.0, 0.0, 0.0));
    let start = Instant::now();
    let options = CcdOptions { max_iterations: 10_000, tolerance: 1e-12, ..with(0.0, 1.0) };
    let toi = edge_edge_ccd(
        &a0,
        &a1,
        &v3(0.5, 0.0, 0.0),
        &v3(0.5, 0.0, 1.0),
        &a0,
        &a1,
        &v3(0.5, 0.0, 1e-9),
        &v3(0.5, 0.0, 1.0),
        &options,
    )
    .unwrap();
    assert_eq!(toi, Some(0.0));
    assert!(start.elapsed().as_secs_f64() < 1.0);
}

#[test]
fn bad_input_is_an_error() {
    let x = seed();
    let call = |x: &[Vector3<f64>; 8], options: &CcdOptions| {
        let [a, b, c, d, e, f, g, h] = x;
        point_triangle_ccd(a, b, c, d, e, f, g, h, options)
    };
    let mut nan = x;
    nan[5].y = f64::NAN;
    assert!(matches!(call(&nan, &CcdOptions::default()), Err(Error::NotFinite { name, .. }) if name == "t0_t1"));
    let mut infinite = x;
    infinite[0].x = f64::INFINITY;
    assert!(matches!(call(&infinite, &CcdOptions::default()), Err(Error::NotFinite { .. })));
    for options in [
        CcdOptions { tolerance: 0.0, ..CcdOptions::default() },
        CcdOptions { tolerance: -1.0, ..CcdOptions::default() },
        CcdOptions { tolerance: f64::NAN, ..CcdOptions::default() },
        with(0.0, 0.0),
        with(0.0, 1.5),
        with(0.0, f64::NAN),
        with(-1e-3, 1.0),
        with(f64::NAN, 1.0),
        CcdOptions { max_iterations: 0, ..CcdOptions::default() },
    ] {
        assert!(matches!(call(&x, &options), Err(Error::OutOfRange { .. })), "{options:?}");
    }
}

// ---------------------------------------------------------------------------------------
// TightInclusionCcd's filters in front of the root finder.

/// The strategy of `TightInclusionCcd` (see its documentation) run directly on the root
/// finder, without the separation filters the method applies first.
fn reference_strategy(kind: &str, x: &[Vector3<f64>; 8], min_distance: f64, tmax: f64) -> Option<f64> {
    let ccd = TightInclusionCcd::default();
    let d0 = distance_at(kind, x, 0.0).sqrt();
    if d0 <= min_distance {
        return Some(0.0);
    }
    if x[..4] == x[4..] || tmax == 0.0 {
        return None;
    }
    let s = ccd.conservative_rescaling;
    let tolerance = ccd.tolerance.min(0.5 * d0);
    let added = ((1.0 - s) * (d0 - min_distance)).min(1e-4);
    let run = |min_distance, tolerance| {
        run_query(kind, x, &CcdOptions { min_distance, tmax, tolerance, max_iterations: ccd.max_iterations })
    };
    match run(min_distance + added, tolerance) {
        Some(t) if t < TightInclusionCcd::SMALL_TOI => {
            let mut tolerance = tolerance;
            let mut toi = run(min_distance, tolerance);
            for _ in 0..4 {
                if toi != Some(0.0) {
                    break;
                }
                tolerance *= 0.1;
                toi = run(min_distance, tolerance);
            }
            toi.map(|t| t * s)
        }
        other => other,
    }
}

#[test]
fn tight_inclusion_filters_change_no_result() {
    // Small primitives near each other, far from the origin, moving together with a small
    // relative motion: distances and approaches around the filters' thresholds (the added
    // separation 1e-4 and min_distance), at three coordinate scales.
    let mut rng = Rng(0x2545_F491_4F6C_DD1D);
    let ccd = TightInclusionCcd::default();
    let (mut filtered_kind, mut hits) = (0, 0);
    for kind in ["edge-edge", "vertex-face"] {
        for trial in 0..1200 {
            let scale = [1e-3, 1.0, 1e3][trial % 3];
            let size = [3e-4, 1e-3, 1e-2][(trial / 3) % 3] * scale;
            let relative = [0.0, 1e-4, 2e-3][(trial / 9) % 3] * scale;
            let min_distance = [0.0, 1e-4 * scale][(trial / 27) % 2];
            let tmax = [1.0, 0.5][(trial / 54) % 2];
            let offset = rng.point() * scale;
            let common = rng.point() * (0.1 * scale);
            let mut x: [Vector3<f64>; 8] = [Vector3::zeros(); 8];
            for i in 0..4 {
                x[i] = offset + rng.point() * size;
                x[i + 4] = x[i] + common + rng.point() * relative;
            }
            let [a, b, c, d, e, f, g, h] = &x;
            let ours = match kind {
                "edge-edge" => ccd.edge_edge_ccd(a, b, c, d, e, f, g, h, min_distance, tmax),
                _ => ccd.point_triangle_ccd(a, b, c, d, e, f, g, h, min_distance, tmax),
            }
            .unwrap();
            let reference = reference_strategy(kind, &x, min_distance, tmax);
            assert_eq!(ours, reference, "{kind} trial {trial}: {x:?}, min_distance {min_distance}, tmax {tmax}");
            if reference.is_some() {
                hits += 1;
            } else {
                filtered_kind += 1;
            }
        }
    }
    assert!(hits > 100 && filtered_kind > 100, "{hits} hits, {filtered_kind} misses");
}
