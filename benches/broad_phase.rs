//! Candidates build time of every broad-phase method on a generated ~10k-vertex cloth: a
//! 100 x 100 triangulated square folded onto itself (10,201 vertices, 20,000 faces), whose
//! two halves face each other 0.01 apart, inflated by 1e-3.

use criterion::{Criterion, criterion_group, criterion_main};
use diffipc::broad_phase::BroadPhaseMethod;
use diffipc::candidates::Candidates;

/// The folded square: flat row-major vertices, unique edges and faces.
fn folded_cloth(n: usize, gap: f64) -> (Vec<f64>, Vec<[usize; 2]>, Vec<[usize; 3]>) {
    let h = 1.0 / n as f64;
    let mut vertices = Vec::with_capacity(3 * (n + 1) * (n + 1));
    for j in 0..=n {
        for i in 0..=n {
            let (x, y) = (i as f64 * h, j as f64 * h);
            let (x, z) = if x <= 0.5 { (x, 0.0) } else { (1.0 - x, gap * (x - 0.5) / 0.5) };
            vertices.extend_from_slice(&[x, y, z]);
        }
    }
    let index = |i: usize, j: usize| j * (n + 1) + i;
    let mut faces = Vec::with_capacity(2 * n * n);
    for j in 0..n {
        for i in 0..n {
            faces.push([index(i, j), index(i + 1, j), index(i + 1, j + 1)]);
            faces.push([index(i, j), index(i + 1, j + 1), index(i, j + 1)]);
        }
    }
    let mut edges: Vec<[usize; 2]> = faces
        .iter()
        .flat_map(|f| [[f[0], f[1]], [f[1], f[2]], [f[2], f[0]]])
        .map(|[a, b]| [a.min(b), a.max(b)])
        .collect();
    edges.sort_unstable();
    edges.dedup();
    (vertices, edges, faces)
}

fn candidates_build(c: &mut Criterion) {
    let (vertices, edges, faces) = folded_cloth(100, 0.01);
    let vertices_t1: Vec<f64> = vertices.chunks(3).flat_map(|p| [p[0], p[1], 0.5 * p[2]]).collect();
    let mut group = c.benchmark_group("candidates_build_folded_cloth_10k");
    group.sample_size(10);
    for method in BroadPhaseMethod::ALL {
        group.bench_function(format!("{method:?}/static"), |b| {
            b.iter(|| Candidates::build_from_arrays(&vertices, None, 3, &edges, &faces, 1e-3, method).unwrap())
        });
        group.bench_function(format!("{method:?}/swept"), |b| {
            b.iter(|| {
                Candidates::build_from_arrays(&vertices, Some(&vertices_t1), 3, &edges, &faces, 1e-3, method).unwrap()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, candidates_build);
criterion_main!(benches);
