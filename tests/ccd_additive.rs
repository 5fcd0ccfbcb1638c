//! The additive CCD (conservative advancement, Li et al. 2021): no false negative on the
//! benchmark queries, never later than the inclusion CCD or a closed-form time of impact,
//! its iteration cap, stationary and parallel motion, and bad input.

use std::time::Instant;

use diffipc::Error;
use diffipc::ccd::{AdditiveCcd, CcdOptions, edge_edge_ccd, point_edge_ccd, point_triangle_ccd};
use diffipc::distance::{PointEdgeDistanceType, point_edge_distance, point_point_distance};
use nalgebra::{SVector, Vector2, Vector3};

use crate::ccd::{Rng, distance_at, lerp, read_queries, seed, v3};

fn additive(kind: &str, ccd: &AdditiveCcd, x: &[Vector3<f64>; 8], min_distance: f64, tmax: f64) -> Option<f64> {
    let [a, b, c, d, e, f, g, h] = x;
    match kind {
        "edge-edge" => ccd.edge_edge_ccd(a, b, c, d, e, f, g, h, min_distance, tmax),
        _ => ccd.point_triangle_ccd(a, b, c, d, e, f, g, h, min_distance, tmax),
    }
    .unwrap()
}

fn inclusion(kind: &str, x: &[Vector3<f64>; 8], min_distance: f64) -> Option<f64> {
    let [a, b, c, d, e, f, g, h] = x;
    let options = CcdOptions { min_distance, ..CcdOptions::default() };
    match kind {
        "edge-edge" => edge_edge_ccd(a, b, c, d, e, f, g, h, &options),
        _ => point_triangle_ccd(a, b, c, d, e, f, g, h, &options),
    }
    .unwrap()
}

// ---------------------------------------------------------------------------------------
// The benchmark queries of Wang et al. 2021 with exact ground truth.

#[test]
fn additive_benchmark_queries_have_no_false_negatives() {
    for ccd in [AdditiveCcd::default(), AdditiveCcd { conservative_rescaling: 0.5, ..AdditiveCcd::default() }] {
        let (mut total, mut false_positives, mut false_negatives) = (0, Vec::new(), Vec::new());
        let mut elapsed = 0.0;
        for kind in ["edge-edge", "vertex-face"] {
            for (index, (x, truth)) in read_queries(kind).iter().enumerate() {
                let start = Instant::now();
                let toi = additive(kind, &ccd, x, 0.0, 1.0);
                elapsed += start.elapsed().as_secs_f64();
                total += 1;
                match (toi, truth) {
                    (Some(toi), false) => false_positives.push(format!("{kind} #{index}: toi {toi}")),
                    (None, true) => false_negatives.push(format!("{kind} #{index}")),
                    _ => {}
                }
                if let Some(toi) = toi {
                    assert!((0.0..=1.0).contains(&toi), "{kind} #{index}: {toi}");
                }
            }
        }
        assert_eq!(total, 324);
        println!(
            "additive (c = {}): {total} queries in {:.3} ms, {} false positives:",
            ccd.conservative_rescaling,
            elapsed * 1e3,
            false_positives.len()
        );
        for line in &false_positives {
            println!("  {line}");
        }
        assert!(false_negatives.is_empty(), "false negatives: {false_negatives:?}");
    }
}

#[test]
fn additive_benchmark_collisions_are_reported_with_min_distance_too() {
    let ccd = AdditiveCcd::default();
    for kind in ["edge-edge", "vertex-face"] {
        for (x, truth) in read_queries(kind) {
            let plain = additive(kind, &ccd, &x, 0.0, 1.0);
            let separated = additive(kind, &ccd, &x, 1e-3, 1.0);
            if truth {
                assert!(plain.is_some() && separated.is_some());
            }
            // Before a reported time the primitives are never within the separation.
            if let Some(toi) = separated {
                for t in (0..50).map(|s| toi * s as f64 / 50.0).filter(|&t| t < toi) {
                    assert!(distance_at(kind, &x, t) >= 1e-6 * (1.0 - 1e-9), "{kind} {x:?} t {t}");
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// The seed case, and times of impact known in closed form.

#[test]
fn additive_seed_case_is_the_rescaled_half() {
    // Head-on at relative speed 2 from distance 1: the bound is tight, so the first step lands
    // at c * 0.5 where the gap is (1 - c), and the next step stops the search there.
    for (c, expected) in [(0.9, 0.45), (0.5, 0.25), (0.99, 0.495)] {
        let ccd = AdditiveCcd { conservative_rescaling: c, ..AdditiveCcd::default() };
        let toi = additive("vertex-face", &ccd, &seed(), 0.0, 1.0).unwrap();
        assert!(toi <= 0.5 && (toi - expected).abs() < 1e-12, "{c}: {toi}");
    }
    let ccd = AdditiveCcd::default();
    // tmax: the search ends as soon as a certified time passes it.
    assert_eq!(additive("vertex-face", &ccd, &seed(), 0.0, 0.3), None);
    assert_eq!(additive("vertex-face", &ccd, &seed(), 0.0, 0.6), Some(0.45));
    // With a separation of 0.1 the impact is at 0.45, reported at 0.9 * 0.45.
    let toi = additive("vertex-face", &ccd, &seed(), 0.1, 1.0).unwrap();
    assert!((toi - 0.405).abs() < 1e-12, "{toi}");
}

/// Smallest t in [0, 1] with |a + t b| = min_distance, if any.
fn approach_time<const DIM: usize>(a: &SVector<f64, DIM>, b: &SVector<f64, DIM>, min_distance: f64) -> Option<f64> {
    let (qa, qb, qc) = (b.norm_squared(), a.dot(b), a.norm_squared() - min_distance * min_distance);
    if qc <= 0.0 {
        return Some(0.0);
    }
    let discriminant = qb * qb - qa * qc;
    if qa == 0.0 || discriminant < 0.0 {
        return None;
    }
    let t = (-qb - discriminant.sqrt()) / qa;
    (0.0..=1.0).contains(&t).then_some(t)
}

#[test]
fn additive_point_falling_onto_a_plane_is_never_late() {
    // A large static-or-translating triangle in y = 0; the point stays over its interior, so
    // the distance is its height h - v t and the impact is at (h - min_distance) / v.
    let mut rng = Rng(0x0DDB_1A5E_5BAD_5EED);
    let (t0, t1, t2) = (v3(-100.0, 0.0, -100.0), v3(100.0, 0.0, -100.0), v3(0.0, 0.0, 100.0));
    let mut hits = 0;
    for _ in 0..300 {
        let h = 0.1 + 2.0 * rng.uniform();
        let v = 0.1 + 4.0 * rng.uniform();
        let min_distance = [0.0, 1e-3, 0.1 * h][(3.0 * rng.uniform()) as usize % 3];
        let slide = v3(rng.uniform() - 0.5, 0.0, rng.uniform() - 0.5) * 4.0;
        let translation = rng.point() * 3.0;
        let p_t0 = v3(rng.uniform() - 0.5, h, rng.uniform() - 0.5);
        let p_t1 = p_t0 + slide + v3(0.0, -v, 0.0) + translation;
        let exact = (h - min_distance) / v;
        for c in [0.5, 0.9, 0.99] {
            let ccd = AdditiveCcd { conservative_rescaling: c, ..AdditiveCcd::default() };
            let (a, b, d) = (t0 + translation, t1 + translation, t2 + translation);
            let toi = ccd.point_triangle_ccd(&p_t0, &t0, &t1, &t2, &p_t1, &a, &b, &d, min_distance, 1.0).unwrap();
            match toi {
                Some(toi) => {
                    assert!(toi <= exact, "c {c}: toi {toi} > exact {exact}");
                    hits += 1;
                }
                None => assert!(exact > 1.0, "c {c}: missed the impact at {exact}"),
            }
        }
    }
    assert!(hits > 300, "{hits}");
}

#[test]
fn additive_points_approaching_are_never_late() {
    let mut rng = Rng(0xA11C_E5ED_0000_0001);
    let mut hits = 0;
    for _ in 0..300 {
        let (p0_t0, p1_t0, p0_t1, p1_t1) = (rng.point(), rng.point(), rng.point(), rng.point());
        for min_distance in [0.0, 0.05, 0.3] {
            let exact = approach_time(&(p0_t0 - p1_t0), &((p0_t1 - p0_t0) - (p1_t1 - p1_t0)), min_distance);
            for c in [0.9, 0.99] {
                let ccd = AdditiveCcd { conservative_rescaling: c, ..AdditiveCcd::default() };
                let toi = ccd.point_point_ccd(&p0_t0, &p1_t0, &p0_t1, &p1_t1, min_distance, 1.0).unwrap();
                if let Some(exact) = exact {
                    let toi = toi.unwrap_or_else(|| panic!("missed the approach at {exact}"));
                    assert!(toi <= exact * (1.0 + 1e-12) + 1e-15, "c {c}: toi {toi} > exact {exact}");
                    hits += 1;
                }
            }
            // The same in 2D (the x, y coordinates).
            let xy = |p: &Vector3<f64>| Vector2::new(p.x, p.y);
            let exact = approach_time(
                &(xy(&p0_t0) - xy(&p1_t0)),
                &((xy(&p0_t1) - xy(&p0_t0)) - (xy(&p1_t1) - xy(&p1_t0))),
                min_distance,
            );
            let toi = AdditiveCcd::default()
                .point_point_ccd(&xy(&p0_t0), &xy(&p1_t0), &xy(&p0_t1), &xy(&p1_t1), min_distance, 1.0)
                .unwrap();
            if let Some(exact) = exact {
                assert!(toi.is_some_and(|toi| toi <= exact * (1.0 + 1e-12)), "2D: {toi:?} vs {exact}");
            }
        }
    }
    assert!(hits > 50, "{hits}");
    // Head-on: tight bound, so c = 0.9 gives 0.9 times the impact time.
    let toi = AdditiveCcd::default()
        .point_point_ccd(&v3(0.0, -1.0, 0.0), &v3(0.0, 1.0, 0.0), &v3(0.0, 1.0, 0.0), &v3(0.0, -1.0, 0.0), 0.0, 1.0)
        .unwrap()
        .unwrap();
    assert!((toi - 0.45).abs() < 1e-12, "{toi}");
}

// ---------------------------------------------------------------------------------------
// Against the inclusion-based CCD on random trajectories.

#[test]
fn additive_is_never_later_than_the_inclusion_ccd() {
    // The inclusion CCD's toi is within its tolerance (1e-6, in coordinates) of the true one.
    // Its separation is per coordinate (|F_k| <= min_distance for each k): run with
    // min_distance / sqrt(3) its impact has Euclidean distance <= min_distance, so the
    // additive CCD must report no later.
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let ccd = AdditiveCcd::default();
    let samples = 200;
    for kind in ["edge-edge", "vertex-face"] {
        let (mut both, mut additive_only) = (0, 0);
        for _ in 0..200 {
            let x: [Vector3<f64>; 8] = std::array::from_fn(|_| rng.point());
            for min_distance in [0.0, 0.05] {
                let ours = additive(kind, &ccd, &x, min_distance, 1.0);
                let reference = inclusion(kind, &x, min_distance / 3f64.sqrt());
                match (ours, reference) {
                    (Some(ours), Some(reference)) => {
                        assert!(ours <= reference + 1e-6, "{kind} {x:?}: {ours} > {reference}");
                        both += 1;
                    }
                    (None, Some(reference)) => panic!("{kind} {x:?}: missed the impact at {reference}"),
                    (Some(_), None) => additive_only += 1,
                    (None, None) => {}
                }
                // Up to a reported time (or over the whole step), the separation holds.
                let end = ours.unwrap_or(1.0 + 1e-9);
                for t in (0..=samples).map(|s| s as f64 / samples as f64).filter(|&t| t < end) {
                    let d = distance_at(kind, &x, t);
                    assert!(d >= min_distance * min_distance * (1.0 - 1e-9) - 1e-15, "{kind} {x:?} t {t} d {d}");
                }
            }
        }
        println!("{kind}: {both} impacts found by both, {additive_only} false positives of the additive CCD only");
        assert!(both > 20, "{kind}: {both}");
    }
}

#[test]
fn additive_point_edge_in_2d_and_3d_against_the_inclusion_ccd() {
    let mut rng = Rng(0x5EED_0F_2D_3D);
    let ccd = AdditiveCcd::default();
    let mut both = 0;
    for _ in 0..300 {
        let x: [Vector3<f64>; 6] = std::array::from_fn(|_| rng.point());
        for min_distance in [0.0, 0.05] {
            let options = CcdOptions { min_distance: min_distance / 3f64.sqrt(), ..CcdOptions::default() };
            let reference = point_edge_ccd(&x[0], &x[1], &x[2], &x[3], &x[4], &x[5], &options).unwrap();
            let ours = ccd.point_edge_ccd(&x[0], &x[1], &x[2], &x[3], &x[4], &x[5], min_distance, 1.0).unwrap();
            let x2 = x.map(|p| Vector2::new(p.x, p.y));
            let reference_2d = point_edge_ccd(&x2[0], &x2[1], &x2[2], &x2[3], &x2[4], &x2[5], &options).unwrap();
            let ours_2d =
                ccd.point_edge_ccd(&x2[0], &x2[1], &x2[2], &x2[3], &x2[4], &x2[5], min_distance, 1.0).unwrap();
            for (ours, reference) in [(ours, reference), (ours_2d, reference_2d)] {
                if let Some(reference) = reference {
                    let ours = ours.unwrap_or_else(|| panic!("{x:?}: missed the impact at {reference}"));
                    assert!(ours <= reference + 1e-6, "{x:?}: {ours} > {reference}");
                    both += 1;
                }
            }
            // Up to the reported time the 2D point keeps its separation.
            let end = ours_2d.unwrap_or(1.0 + 1e-9);
            for t in (0..=100).map(|s| s as f64 / 100.0).filter(|&t| t < end) {
                let at = |i: usize| lerp(&x2[i], &x2[i + 3], t);
                let d = point_edge_distance(&at(0), &at(1), &at(2), PointEdgeDistanceType::AUTO);
                assert!(d >= min_distance * min_distance * (1.0 - 1e-9) - 1e-15, "{x2:?} t {t} d {d}");
            }
        }
    }
    assert!(both > 50, "{both}");
}

// ---------------------------------------------------------------------------------------
// Stationary, rigidly translating and parallel motion; the iteration cap.

#[test]
fn additive_stationary_and_translating_primitives() {
    let ccd = AdditiveCcd::default();
    let mut x = seed();
    x[4] = x[0]; // the point stays below the triangle
    assert_eq!(additive("vertex-face", &ccd, &x, 0.0, 1.0), None);
    // ... within the separation from the start: an impact at 0, moving or not.
    assert_eq!(additive("vertex-face", &ccd, &x, 2.0, 1.0), Some(0.0));
    assert_eq!(additive("vertex-face", &ccd, &seed(), 2.0, 1.0), Some(0.0));
    // Starting in contact.
    let mut touching = seed();
    touching[0].y = 0.0;
    assert_eq!(additive("vertex-face", &ccd, &touching, 0.0, 1.0), Some(0.0));
    // Everything translating together: the distance is constant.
    let shift = v3(3.0, -7.0, 1.5);
    let moved: [Vector3<f64>; 8] = std::array::from_fn(|i| if i < 4 { x[i] } else { x[i - 4] + shift });
    assert_eq!(additive("vertex-face", &ccd, &moved, 0.0, 1.0), None);
    let (p, q) = (v3(0.0, 0.0, 0.0), v3(1.0, 0.0, 0.0));
    assert_eq!(ccd.point_point_ccd(&p, &q, &(p + shift), &(q + shift), 0.5, 1.0).unwrap(), None);
    assert_eq!(ccd.point_point_ccd(&p, &q, &(p + shift), &(q + shift), 1.0, 1.0).unwrap(), Some(0.0));
}

#[test]
fn additive_parallel_edges() {
    let ccd = AdditiveCcd::default();
    let (ea0, ea1) = (v3(0.0, 0.0, 0.0), v3(1.0, 0.0, 0.0));
    let (eb0, eb1) = (v3(0.5, 0.0, 1.0), v3(1.5, 0.0, 1.0));
    // Closing head-on at speed 2 from 1 apart: 0.9 * 0.5.
    let down = v3(0.0, 0.0, -2.0);
    let toi = ccd.edge_edge_ccd(&ea0, &ea1, &eb0, &eb1, &ea0, &ea1, &(eb0 + down), &(eb1 + down), 0.0, 1.0).unwrap();
    assert!(toi.is_some_and(|toi| (toi - 0.45).abs() < 1e-12), "{toi:?}");
    // Sliding past one another at a constant gap.
    let slide = v3(3.0, 0.0, 0.0);
    let toi = ccd.edge_edge_ccd(&ea0, &ea1, &eb0, &eb1, &ea0, &ea1, &(eb0 + slide), &(eb1 + slide), 0.0, 1.0).unwrap();
    assert_eq!(toi, None);
    // ... and at a gap of 1e-3: a step of 0.9 * 1e-3 / 5 each (the relative speed bound
    // is 5 = 2.5 + 2.5 after the mean is taken out), 5556 steps in all.
    let (eb0, eb1) = (v3(0.0, 1e-3, 0.0), v3(1.0, 1e-3, 0.0));
    let slide = v3(5.0, 0.0, 0.0);
    let toi = ccd.edge_edge_ccd(&ea0, &ea1, &eb0, &eb1, &ea0, &ea1, &(eb0 + slide), &(eb1 + slide), 0.0, 1.0).unwrap();
    assert_eq!(toi, None);
    // A cap ends the search with the time reached: a conservative impact.
    for (max_iterations, reached) in [(1, 1.8e-4), (1000, 0.18)] {
        let capped = AdditiveCcd { max_iterations, ..AdditiveCcd::default() };
        let toi =
            capped.edge_edge_ccd(&ea0, &ea1, &eb0, &eb1, &ea0, &ea1, &(eb0 + slide), &(eb1 + slide), 0.0, 1.0).unwrap();
        assert!(toi.is_some_and(|toi| (toi - reached).abs() < 1e-9), "{max_iterations}: {toi:?}");
    }
    // The cap holds on an endless slide (a gap of 1e-12: about 5e12 steps otherwise).
    let (eb0, eb1) = (v3(0.0, 1e-12, 0.0), v3(1.0, 1e-12, 0.0));
    let capped = AdditiveCcd { max_iterations: 10_000, ..AdditiveCcd::default() };
    let start = Instant::now();
    let toi =
        capped.edge_edge_ccd(&ea0, &ea1, &eb0, &eb1, &ea0, &ea1, &(eb0 + slide), &(eb1 + slide), 0.0, 1.0).unwrap();
    assert!(toi.is_some_and(|toi| toi < 1e-8), "{toi:?}");
    assert!(start.elapsed().as_secs_f64() < 1.0);
}

#[test]
fn additive_point_edge_and_point_point_distances_hold() {
    let ccd = AdditiveCcd::default();
    let (e0, e1) = (Vector2::new(-1.0, 0.0), Vector2::new(1.0, 0.0));
    let (p_t0, p_t1) = (Vector2::new(0.3, -1.0), Vector2::new(0.3, 3.0));
    // Impact at 0.25 head-on with relative speed 4 (the edge is static: the bound is
    // 4 * 2/3 + 4 / 3 = 4 after the mean is taken out), reported at 0.9 * 0.25.
    let toi = ccd.point_edge_ccd(&p_t0, &e0, &e1, &p_t1, &e0, &e1, 0.0, 1.0).unwrap();
    assert!(toi.is_some_and(|toi| (toi - 0.225).abs() < 1e-12), "{toi:?}");
    let toi = ccd.point_edge_ccd(&p_t0, &e0, &e1, &p_t1, &e0, &e1, 0.01, 1.0).unwrap().unwrap();
    let distance = point_edge_distance(&lerp(&p_t0, &p_t1, toi), &e0, &e1, PointEdgeDistanceType::AUTO);
    assert!(distance >= 1e-4 && toi <= 0.2475, "{toi} {distance}");
    // Passing beside the edge's end.
    let toi =
        ccd.point_edge_ccd(&Vector2::new(1.5, -1.0), &e0, &e1, &Vector2::new(1.5, 3.0), &e0, &e1, 0.0, 1.0).unwrap();
    assert_eq!(toi, None);
    let (a, b) = (Vector2::new(0.0, 0.0), Vector2::new(4.0, 0.0));
    let toi = ccd.point_point_ccd(&a, &b, &a, &a, 1.0, 1.0).unwrap().unwrap();
    assert!(point_point_distance(&a, &lerp(&b, &a, toi)) >= 1.0 && toi <= 0.75, "{toi}");
}

// ---------------------------------------------------------------------------------------
// Bad input.

#[test]
fn additive_bad_input_is_an_error() {
    let x = seed();
    let [a, b, c, d, e, f, g, h] = &x;
    let ccd = AdditiveCcd::default();
    let mut nan = x;
    nan[5].y = f64::NAN;
    let [na, nb, nc, nd, ne, nf, ng, nh] = &nan;
    let result = ccd.point_triangle_ccd(na, nb, nc, nd, ne, nf, ng, nh, 0.0, 1.0);
    assert!(matches!(result, Err(Error::NotFinite { ref name, .. }) if name == "t0_t1"), "{result:?}");
    let result = ccd.edge_edge_ccd(na, nb, nc, nd, ne, nf, ng, nh, 0.0, 1.0);
    assert!(matches!(result, Err(Error::NotFinite { ref name, .. }) if name == "ea1_t1"), "{result:?}");
    let result = ccd.point_point_ccd(a, &v3(f64::INFINITY, 0.0, 0.0), e, f, 0.0, 1.0);
    assert!(matches!(result, Err(Error::NotFinite { ref name, .. }) if name == "p1_t0"), "{result:?}");
    let result = ccd.point_edge_ccd(a, b, c, e, f, &v3(0.0, f64::NAN, 0.0), 0.0, 1.0);
    assert!(matches!(result, Err(Error::NotFinite { ref name, .. }) if name == "e1_t1"), "{result:?}");
    for (min_distance, tmax, name) in [
        (0.0, 0.0, "tmax"),
        (0.0, 1.5, "tmax"),
        (0.0, -0.5, "tmax"),
        (0.0, f64::NAN, "tmax"),
        (-1e-3, 1.0, "min_distance"),
        (f64::NAN, 1.0, "min_distance"),
        (f64::INFINITY, 1.0, "min_distance"),
    ] {
        let result = ccd.point_triangle_ccd(a, b, c, d, e, f, g, h, min_distance, tmax);
        assert!(matches!(result, Err(Error::OutOfRange { name: ref n, .. }) if n == name), "{result:?}");
        let result = ccd.point_point_ccd(a, b, e, f, min_distance, tmax);
        assert!(matches!(result, Err(Error::OutOfRange { name: ref n, .. }) if n == name), "{result:?}");
    }
    for (settings, name) in [
        (AdditiveCcd { max_iterations: 0, ..ccd }, "max_iterations"),
        (AdditiveCcd { conservative_rescaling: 0.0, ..ccd }, "conservative_rescaling"),
        (AdditiveCcd { conservative_rescaling: -0.5, ..ccd }, "conservative_rescaling"),
        (AdditiveCcd { conservative_rescaling: 1.0, ..ccd }, "conservative_rescaling"),
        (AdditiveCcd { conservative_rescaling: 1.5, ..ccd }, "conservative_rescaling"),
        (AdditiveCcd { conservative_rescaling: f64::NAN, ..ccd }, "conservative_rescaling"),
    ] {
        assert!(matches!(settings.validate(), Err(Error::OutOfRange { name: ref n, .. }) if n == name));
        let result = settings.edge_edge_ccd(a, b, c, d, e, f, g, h, 0.0, 1.0);
        assert!(matches!(result, Err(Error::OutOfRange { name: ref n, .. }) if n == name), "{result:?}");
    }
    assert!(AdditiveCcd { conservative_rescaling: 0.999, max_iterations: 1 }.validate().is_ok());
}

#[test]
fn additive_huge_coordinates_end_conservatively() {
    // Displacements overflow to infinity: nothing can be certified, so an impact at 0.
    let ccd = AdditiveCcd::default();
    let big = 1.5e308;
    let toi =
        ccd.point_point_ccd(&v3(-big, 0.0, 0.0), &v3(big, 0.0, 0.0), &v3(big, 0.0, 0.0), &v3(-big, 0.0, 0.0), 0.0, 1.0);
    assert_eq!(toi.unwrap(), Some(0.0));
    // Large and small but within the distance kernels' range: the seed case scaled still
    // reports c times the impact.
    for scale in [1e-20, 1e-4, 1e3, 1e20] {
        let x = seed().map(|p| p * scale);
        let toi = additive("vertex-face", &ccd, &x, 0.0, 1.0).unwrap();
        assert!((toi - 0.45).abs() < 1e-12, "{scale}: {toi}");
    }
    // Beyond, the kernels' products overflow or underflow: still conservative, if not tight.
    for scale in [1e-60, 1e60] {
        let x = seed().map(|p| p * scale);
        assert!(additive("vertex-face", &ccd, &x, 0.0, 1.0).is_some_and(|toi| toi <= 0.5), "{scale}");
    }
}
