//! Broad phase and candidates: every method returns exactly brute force's candidates, brute
//! force returns exactly the pairs a naive loop over the documented rules finds, and bad input
//! is an error.

use std::collections::BTreeSet;

use diffipc::Error;
use diffipc::broad_phase::{Aabb, BoxPairs, BroadPhase, BroadPhaseMethod, edge_boxes, face_boxes, vertex_boxes};
use diffipc::candidates::Candidates;

/// SplitMix64: a tiny deterministic generator, so the tests need no extra dependency.
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1_u64 << 53) as f64
    }

    fn range(&mut self, low: f64, high: f64) -> f64 {
        low + (high - low) * self.uniform()
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
}

/// A mesh as flat arrays.
struct Mesh {
    dim: usize,
    vertices: Vec<f64>,
    edges: Vec<[usize; 2]>,
    faces: Vec<[usize; 3]>,
}

/// The unique sorted edges of the faces.
fn edges_of(faces: &[[usize; 3]]) -> Vec<[usize; 2]> {
    let set: BTreeSet<[usize; 2]> = faces
        .iter()
        .flat_map(|f| [[f[0], f[1]], [f[1], f[2]], [f[2], f[0]]])
        .map(|[a, b]| [a.min(b), a.max(b)])
        .collect();
    set.into_iter().collect()
}

/// Random triangles of side about `size` in the unit cube, plus codimensional edges and
/// vertices, and some triangles sharing vertices so adjacency matters.
fn triangle_soup(rng: &mut Rng, num_triangles: usize, size: f64) -> Mesh {
    let mut vertices = Vec::new();
    let mut faces = Vec::new();
    for t in 0..num_triangles {
        let center = [rng.uniform(), rng.uniform(), rng.uniform()];
        let base = vertices.len() / 3;
        for _ in 0..3 {
            for c in center {
                vertices.push(c + rng.range(-size, size));
            }
        }
        faces.push([base, base + 1, base + 2]);
        // A fan neighbour sharing an edge, to exercise adjacency.
        if t % 3 == 0 {
            for c in center {
                vertices.push(c + rng.range(-size, size));
            }
            faces.push([base + 1, base, base + 3]);
        }
    }
    let mut edges = edges_of(&faces);
    // Codimensional edges (on no face) and vertices (on nothing).
    for _ in 0..num_triangles / 4 + 1 {
        let base = vertices.len() / 3;
        let center = [rng.uniform(), rng.uniform(), rng.uniform()];
        for _ in 0..2 {
            for c in center {
                vertices.push(c + rng.range(-size, size));
            }
        }
        edges.push([base, base + 1]);
    }
    for _ in 0..num_triangles / 4 + 2 {
        for _ in 0..3 {
            vertices.push(rng.uniform());
        }
    }
    Mesh { dim: 3, vertices, edges, faces }
}

/// Random polylines of segments about `size` long in the unit square, plus loose vertices.
fn edge_mesh_2d(rng: &mut Rng, num_edges: usize, size: f64) -> Mesh {
    let mut vertices = Vec::new();
    let mut edges = Vec::new();
    while edges.len() < num_edges {
        let mut point = [rng.uniform(), rng.uniform()];
        let first = vertices.len() / 2;
        vertices.extend_from_slice(&point);
        for k in 0..1 + rng.below(6) {
            point = [point[0] + rng.range(-size, size), point[1] + rng.range(-size, size)];
            vertices.extend_from_slice(&point);
            edges.push([first + k, first + k + 1]);
        }
    }
    for _ in 0..num_edges / 5 + 2 {
        vertices.extend_from_slice(&[rng.uniform(), rng.uniform()]);
    }
    // Two loose vertices at the same place: a vertex-vertex candidate even at radius 0.
    let point = [rng.uniform(), rng.uniform()];
    vertices.extend_from_slice(&[point[0], point[1], point[0], point[1]]);
    Mesh { dim: 2, vertices, edges, faces: Vec::new() }
}

/// A square grid of n x n cells, triangulated, folded in half so its two halves face each
/// other at distance `gap` (many near-contacts, many equal coordinates).
fn folded_grid(n: usize, gap: f64) -> Mesh {
    let mut vertices = Vec::new();
    let h = 1.0 / n as f64;
    for j in 0..=n {
        for i in 0..=n {
            let x = i as f64 * h;
            let y = j as f64 * h;
            // Fold at x = 0.5: the right half is mirrored back over the left, rising to gap at its end.
            let (x, z) = if x <= 0.5 { (x, 0.0) } else { (1.0 - x, gap * (x - 0.5) / 0.5) };
            vertices.extend_from_slice(&[x, y, z]);
        }
    }
    let index = |i: usize, j: usize| j * (n + 1) + i;
    let mut faces = Vec::new();
    for j in 0..n {
        for i in 0..n {
            faces.push([index(i, j), index(i + 1, j), index(i + 1, j + 1)]);
            faces.push([index(i, j), index(i + 1, j + 1), index(i, j + 1)]);
        }
    }
    let edges = edges_of(&faces);
    Mesh { dim: 3, vertices, edges, faces }
}

/// The vertices moved by a random displacement of up to `amount` per coordinate.
fn displaced(rng: &mut Rng, vertices: &[f64], amount: f64) -> Vec<f64> {
    vertices.iter().map(|&x| x + rng.range(-amount, amount)).collect()
}

/// Rows of comma-separated numbers from a shared data file.
fn read_csv(name: &str) -> Vec<Vec<f64>> {
    let path = format!("{}/../shared/data/meshes/mesh-2D/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    text.lines()
        .filter(|line| !line.trim().is_empty())
        .map(|line| line.split(',').map(|x| x.trim().parse::<f64>().expect("a number")).collect())
        .collect()
}

/// The shared 2D edge mesh at t0 and t1 (its files carry a zero z column, dropped here).
fn shared_mesh_2d() -> (Mesh, Vec<f64>) {
    let flat = |rows: Vec<Vec<f64>>| -> Vec<f64> {
        rows.iter()
            .flat_map(|row| {
                assert!(row.len() == 2 || row[2] == 0.0, "the 2D mesh has a nonzero z");
                row[..2].to_vec()
            })
            .collect()
    };
    let vertices = flat(read_csv("V_t0.csv"));
    let vertices_t1 = flat(read_csv("V_t1.csv"));
    let edges = read_csv("E.csv").iter().map(|row| [row[0] as usize, row[1] as usize]).collect();
    (Mesh { dim: 2, vertices, edges, faces: Vec::new() }, vertices_t1)
}

/// A shared binary little-endian PLY with double x, y, z and uint8/int32 face lists (the
/// layout of the shared meshes; anything else fails the test rather than misreading).
fn shared_ply(name: &str) -> Mesh {
    let path = format!("{}/../shared/data/meshes/{name}", env!("CARGO_MANIFEST_DIR"));
    let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let end = b"end_header\n";
    let header_end = bytes.windows(end.len()).position(|w| w == end).expect("a PLY header") + end.len();
    let header = std::str::from_utf8(&bytes[..header_end]).expect("an ASCII header");
    assert!(header.contains("format binary_little_endian 1.0"));
    assert!(header.contains("property double x\nproperty double y\nproperty double z\nelement face"));
    assert!(header.contains("property list uint8 int32 vertex_indices"));
    let count = |element: &str| -> usize {
        let line = header.lines().find(|l| l.starts_with(&format!("element {element} "))).expect("an element");
        line.rsplit(' ').next().unwrap().parse().unwrap()
    };
    let (num_vertices, num_faces) = (count("vertex"), count("face"));
    let mut at = header_end;
    let mut vertices = Vec::with_capacity(3 * num_vertices);
    for _ in 0..3 * num_vertices {
        vertices.push(f64::from_le_bytes(bytes[at..at + 8].try_into().unwrap()));
        at += 8;
    }
    let mut faces = Vec::with_capacity(num_faces);
    for _ in 0..num_faces {
        assert_eq!(bytes[at], 3, "only triangles");
        at += 1;
        let mut face = [0; 3];
        for corner in &mut face {
            *corner = i32::from_le_bytes(bytes[at..at + 4].try_into().unwrap()) as usize;
            at += 4;
        }
        faces.push(face);
    }
    let edges = edges_of(&faces);
    Mesh { dim: 3, vertices, edges, faces }
}

fn build(mesh: &Mesh, vertices_t1: Option<&[f64]>, radius: f64, method: BroadPhaseMethod) -> Candidates {
    Candidates::build_from_arrays(&mesh.vertices, vertices_t1, mesh.dim, &mesh.edges, &mesh.faces, radius, method)
        .expect("valid input")
}

/// Every method's candidates equal brute force's, which equal the naive reference's; returns them.
fn assert_all_methods_agree(mesh: &Mesh, vertices_t1: Option<&[f64]>, radius: f64) -> Candidates {
    let reference = build(mesh, vertices_t1, radius, BroadPhaseMethod::BruteForce);
    for method in BroadPhaseMethod::ALL {
        let candidates = build(mesh, vertices_t1, radius, method);
        assert_eq!(candidates.vv, reference.vv, "{method:?}: vertex-vertex");
        assert_eq!(candidates.ev, reference.ev, "{method:?}: edge-vertex");
        assert_eq!(candidates.ee, reference.ee, "{method:?}: edge-edge");
        assert_eq!(candidates.fv, reference.fv, "{method:?}: face-vertex");
    }
    reference
}

/// The candidates by the documented rules, with an O(n^2) loop (small meshes only).
#[allow(clippy::needless_range_loop)]
fn naive_candidates(
    mesh: &Mesh,
    vertices_t1: Option<&[f64]>,
    radius: f64,
    can_collide: &dyn Fn(usize, usize) -> bool,
) -> Candidates {
    fn boxes<const D: usize>(mesh: &Mesh, t1: Option<&[f64]>, r: f64) -> (Vec<Aabb<3>>, Vec<Aabb<3>>, Vec<Aabb<3>>) {
        let lift = |b: Aabb<D>| {
            let mut out = Aabb::<3>::from_point([0.0; 3]);
            out.min[..D].copy_from_slice(&b.min);
            out.max[..D].copy_from_slice(&b.max);
            out
        };
        let v = vertex_boxes::<D>(&mesh.vertices, t1, r).unwrap();
        let e = edge_boxes(&v, &mesh.edges).unwrap();
        let f = if D == 3 { face_boxes(&v, &mesh.faces).unwrap() } else { Vec::new() };
        (v.into_iter().map(lift).collect(), e.into_iter().map(lift).collect(), f.into_iter().map(lift).collect())
    }
    let (vb, eb, fb) =
        if mesh.dim == 2 { boxes::<2>(mesh, vertices_t1, radius) } else { boxes::<3>(mesh, vertices_t1, radius) };
    let n = vb.len();
    let on_edge: Vec<bool> = (0..n).map(|v| mesh.edges.iter().any(|e| e.contains(&v))).collect();
    let on_face: Vec<bool> = (0..n).map(|v| mesh.faces.iter().any(|f| f.contains(&v))).collect();
    let codim_vertex = |v: usize| !on_edge[v] && !on_face[v];
    let face_edges = edges_of(&mesh.faces);
    let codim_edge = |e: usize| {
        let [a, b] = mesh.edges[e];
        !face_edges.contains(&[a.min(b), a.max(b)])
    };
    let any = |xs: &[usize], ys: &[usize]| xs.iter().any(|&x| ys.iter().any(|&y| can_collide(x, y)));
    let mut c = Candidates::new();
    for i in 0..n {
        for j in i + 1..n {
            if codim_vertex(i) && codim_vertex(j) && vb[i].overlaps(&vb[j]) && can_collide(i, j) {
                c.vv.push(diffipc::candidates::VertexVertexCandidate { vertex0_id: i, vertex1_id: j });
            }
        }
    }
    for (e, edge) in mesh.edges.iter().enumerate() {
        for v in 0..n {
            let allowed = mesh.dim == 2 || (codim_edge(e) && codim_vertex(v));
            if allowed && !edge.contains(&v) && eb[e].overlaps(&vb[v]) && any(&[v], edge) {
                c.ev.push(diffipc::candidates::EdgeVertexCandidate { edge_id: e, vertex_id: v });
            }
        }
    }
    if mesh.dim == 3 {
        for (i, a) in mesh.edges.iter().enumerate() {
            for (j, b) in mesh.edges.iter().enumerate().skip(i + 1) {
                if !a.iter().any(|v| b.contains(v)) && eb[i].overlaps(&eb[j]) && any(a, b) {
                    c.ee.push(diffipc::candidates::EdgeEdgeCandidate { edge0_id: i, edge1_id: j });
                }
            }
        }
        for (f, face) in mesh.faces.iter().enumerate() {
            for v in 0..n {
                if !face.contains(&v) && fb[f].overlaps(&vb[v]) && any(&[v], face) {
                    c.fv.push(diffipc::candidates::FaceVertexCandidate { face_id: f, vertex_id: v });
                }
            }
        }
    }
    c.sort();
    c
}

#[test]
fn brute_force_equals_the_naive_rules_on_small_meshes() {
    let mut rng = Rng(1);
    for (mesh, radius) in [
        (triangle_soup(&mut rng, 40, 0.1), 0.02),
        (triangle_soup(&mut rng, 30, 0.2), 0.0),
        (edge_mesh_2d(&mut rng, 60, 0.08), 0.01),
        (folded_grid(6, 0.05), 0.02),
    ] {
        let t1 = displaced(&mut rng, &mesh.vertices, 0.05);
        for vertices_t1 in [None, Some(t1.as_slice())] {
            let reference = build(&mesh, vertices_t1, radius, BroadPhaseMethod::BruteForce);
            assert_eq!(reference, naive_candidates(&mesh, vertices_t1, radius, &|_, _| true));
            assert!(!reference.is_empty());
        }
    }
}

#[test]
fn every_method_equals_brute_force_on_random_triangle_soups() {
    let mut rng = Rng(2);
    for (num_triangles, size, radius) in [(300, 0.05, 0.0), (500, 0.03, 0.01), (200, 0.2, 0.005), (2, 0.3, 0.1)] {
        let mesh = triangle_soup(&mut rng, num_triangles, size);
        let candidates = assert_all_methods_agree(&mesh, None, radius);
        assert!(!candidates.ee.is_empty() && !candidates.fv.is_empty());
    }
}

#[test]
fn every_method_equals_brute_force_on_random_2d_edge_meshes() {
    let mut rng = Rng(3);
    for (num_edges, size, radius) in [(400, 0.03, 0.0), (800, 0.02, 0.005), (50, 0.3, 0.02)] {
        let mesh = edge_mesh_2d(&mut rng, num_edges, size);
        let candidates = assert_all_methods_agree(&mesh, None, radius);
        assert!(!candidates.ev.is_empty() && !candidates.vv.is_empty());
        assert!(candidates.ee.is_empty() && candidates.fv.is_empty());
    }
}

#[test]
fn every_method_equals_brute_force_on_a_folded_grid() {
    // Many coordinates are exactly equal, and boxes touch exactly at shared grid lines.
    for (n, gap, radius) in [(20, 0.01, 0.005), (32, 0.0, 0.0), (16, 0.02, 0.03)] {
        let mesh = folded_grid(n, gap);
        let candidates = assert_all_methods_agree(&mesh, None, radius);
        assert!(!candidates.ee.is_empty() && !candidates.fv.is_empty());
    }
}

#[test]
fn every_method_equals_brute_force_on_the_swept_case() {
    let mut rng = Rng(4);
    let soup = triangle_soup(&mut rng, 300, 0.04);
    let soup_t1 = displaced(&mut rng, &soup.vertices, 0.05);
    let edges_2d = edge_mesh_2d(&mut rng, 500, 0.03);
    let edges_2d_t1 = displaced(&mut rng, &edges_2d.vertices, 0.05);
    let grid = folded_grid(16, 0.05);
    let grid_t1: Vec<f64> = grid.vertices.chunks(3).flat_map(|p| [p[0], p[1], 0.5 * p[2]]).collect();
    for (mesh, t1) in [(&soup, &soup_t1), (&edges_2d, &edges_2d_t1), (&grid, &grid_t1)] {
        let swept = assert_all_methods_agree(mesh, Some(t1), 0.001);
        // Swept boxes hold the static boxes at both ends, so they find at least those pairs.
        let at_t0 = build(mesh, None, 0.001, BroadPhaseMethod::BruteForce);
        assert!(swept.len() >= at_t0.len());
        assert!(at_t0.ee.iter().all(|c| swept.ee.binary_search(c).is_ok()));
        assert!(at_t0.fv.iter().all(|c| swept.fv.binary_search(c).is_ok()));
        assert!(at_t0.ev.iter().all(|c| swept.ev.binary_search(c).is_ok()));
    }
}

#[test]
fn every_method_equals_brute_force_on_the_shared_2d_mesh() {
    let (mesh, vertices_t1) = shared_mesh_2d();
    for radius in [0.0, 1e-3, 0.05, 0.5] {
        let static_candidates = assert_all_methods_agree(&mesh, None, radius);
        let swept = assert_all_methods_agree(&mesh, Some(&vertices_t1), radius);
        assert_eq!(static_candidates, naive_candidates(&mesh, None, radius, &|_, _| true));
        assert_eq!(swept, naive_candidates(&mesh, Some(&vertices_t1), radius, &|_, _| true));
    }
}

#[test]
fn every_method_equals_brute_force_on_the_shared_meshes() {
    for name in ["two-cubes-close.ply", "two-cubes-far.ply", "two-cubes-intersecting.ply", "cube.ply", "bunny.ply"] {
        let mesh = shared_ply(name);
        for radius in [0.0, 1e-3] {
            assert_all_methods_agree(&mesh, None, radius);
        }
    }
}

#[test]
fn the_hash_grid_is_the_same_in_pools_of_any_size() {
    // The hash grid's counting sort splits its cells into one run per thread of the pool.
    let mesh = shared_ply("bunny.ply");
    let reference = build(&mesh, None, 1e-3, BroadPhaseMethod::BruteForce);
    for threads in [1, 3, 7] {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("a pool");
        let candidates = pool.install(|| build(&mesh, None, 1e-3, BroadPhaseMethod::HashGrid));
        assert_eq!(candidates.ee, reference.ee, "{threads} threads: edge-edge");
        assert_eq!(candidates.fv, reference.fv, "{threads} threads: face-vertex");
    }
}

#[test]
fn the_user_filter_keeps_pairs_with_any_vertex_pair_that_can_collide() {
    let mut rng = Rng(5);
    // Vertices in three groups of 16 consecutive ones (mostly whole elements); only vertices
    // of different groups collide.
    let can_collide = |i: usize, j: usize| (i / 16) % 3 != (j / 16) % 3;
    for mesh in [triangle_soup(&mut rng, 60, 0.1), edge_mesh_2d(&mut rng, 100, 0.08)] {
        let reference = naive_candidates(&mesh, None, 0.01, &can_collide);
        let unfiltered = build(&mesh, None, 0.01, BroadPhaseMethod::BruteForce);
        assert!(reference.len() < unfiltered.len());
        for method in BroadPhaseMethod::ALL {
            let candidates = Candidates::build_from_arrays_with_filter(
                &mesh.vertices,
                None,
                mesh.dim,
                &mesh.edges,
                &mesh.faces,
                0.01,
                method,
                &can_collide,
            )
            .unwrap();
            assert_eq!(candidates, reference, "{method:?}");
        }
    }
}

#[test]
fn adjacent_elements_never_pair() {
    let mesh = folded_grid(10, 0.0);
    for method in BroadPhaseMethod::ALL {
        let candidates = build(&mesh, None, 0.5, method);
        for c in &candidates.ee {
            let (a, b) = (mesh.edges[c.edge0_id], mesh.edges[c.edge1_id]);
            assert!(!a.iter().any(|v| b.contains(v)));
        }
        for c in &candidates.fv {
            assert!(!mesh.faces[c.face_id].contains(&c.vertex_id));
        }
    }
}

#[test]
fn box_pairs_of_every_method_equal_brute_force_on_random_and_degenerate_boxes() {
    let mut rng = Rng(6);
    let random_boxes = |rng: &mut Rng, n: usize, size: f64| -> Vec<Aabb<3>> {
        (0..n)
            .map(|_| {
                let min = [rng.uniform(), rng.uniform(), rng.uniform()];
                let max = std::array::from_fn(|k| min[k] + size * rng.uniform());
                Aabb::new(min, max)
            })
            .collect()
    };
    let sorted = |mut pairs: Vec<[usize; 2]>| {
        pairs.sort_unstable();
        pairs
    };
    let same_point = vec![Aabb::from_point([0.25, 0.5, 0.75]); 50];
    // Unit boxes on an integer lattice touch their neighbours exactly on shared faces.
    let lattice: Vec<Aabb<3>> = (0..125)
        .map(|k| {
            let p = [(k % 5) as f64, ((k / 5) % 5) as f64, (k / 25) as f64];
            Aabb::new(p, p.map(|x| x + 1.0))
        })
        .collect();
    let mut huge_and_tiny = random_boxes(&mut rng, 300, 0.001);
    huge_and_tiny.push(Aabb::new([-10.0; 3], [10.0; 3]));
    // Far from the origin, at coordinates no f32 holds: boxes touching exactly, and boxes one
    // f64 ulp apart (the grid's f32 prefilter passes both, the exact test must split them).
    let ulp_apart: Vec<Aabb<3>> = (0..60)
        .map(|k| {
            let x = 12345.678901 + 0.001 * (k / 2) as f64;
            let (min, max) =
                if k % 2 == 0 { (x - 0.0005, x) } else { (if k % 4 == 1 { x } else { x.next_up() }, x + 0.0005) };
            Aabb::new([min, -3.3e4 + 1e-9 * k as f64, 7.1], [max, -3.3e4 + 1e-9 * k as f64 + 1e-3, 7.2])
        })
        .collect();
    // Two clusters far apart fill little of their bounding box: the hash grid keeps its cells
    // small and gives slots to the occupied ones only.
    let mut far_apart = random_boxes(&mut rng, 300, 0.02);
    for aabb in &mut far_apart[150..] {
        *aabb = Aabb::new(aabb.min.map(|x| x + 1000.0), aabb.max.map(|x| x + 1000.0));
    }
    let sets = [
        random_boxes(&mut rng, 400, 0.05),
        random_boxes(&mut rng, 300, 0.3),
        same_point,
        lattice,
        huge_and_tiny,
        ulp_apart,
        far_apart,
    ];
    let keep = |i: usize, j: usize| !(i * 7 + j).is_multiple_of(5);
    for first in &sets {
        let reference = sorted(BroadPhaseMethod::BruteForce.overlapping_pairs(BoxPairs::Within(first), &keep));
        for method in BroadPhaseMethod::ALL {
            assert_eq!(sorted(method.overlapping_pairs(BoxPairs::Within(first), &keep)), reference, "{method:?}");
            assert_eq!(method.sorted_overlapping_pairs(BoxPairs::Within(first), &keep), reference, "{method:?}");
        }
        for second in &sets {
            let reference =
                sorted(BroadPhaseMethod::BruteForce.overlapping_pairs(BoxPairs::Between(first, second), &keep));
            for method in BroadPhaseMethod::ALL {
                let pairs = sorted(method.overlapping_pairs(BoxPairs::Between(first, second), &keep));
                assert_eq!(pairs, reference, "{method:?}");
                let pairs = method.sorted_overlapping_pairs(BoxPairs::Between(first, second), &keep);
                assert_eq!(pairs, reference, "{method:?}, sorted");
            }
        }
    }
    // Empty and single-box inputs.
    for method in BroadPhaseMethod::ALL {
        assert!(method.overlapping_pairs(BoxPairs::<3>::Within(&[]), &keep).is_empty());
        assert!(method.overlapping_pairs(BoxPairs::Within(&sets[0][..1]), &keep).is_empty());
        assert!(method.overlapping_pairs(BoxPairs::Between(&sets[0], &[]), &keep).is_empty());
    }
}

/// The exact rounding error of `a + b` (Knuth's two-sum): `a + b = s + error` in reals.
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let b_virtual = s - a;
    let a_virtual = s - b_virtual;
    (s, (a - a_virtual) + (b - b_virtual))
}

#[test]
fn inflated_boxes_contain_the_exact_inflated_box() {
    let mut rng = Rng(7);
    for _ in 0..20_000 {
        let x = rng.range(-10.0, 10.0) * 10f64.powi(rng.below(9) as i32 - 4);
        let radius = rng.uniform() * 10f64.powi(rng.below(9) as i32 - 6);
        let aabb = Aabb::from_point([x]).inflated(radius);
        let (high, high_error) = two_sum(x, radius);
        let (low, low_error) = two_sum(x, -radius);
        assert!(aabb.max[0] > high || (aabb.max[0] == high && high_error <= 0.0));
        assert!(aabb.min[0] < low || (aabb.min[0] == low && low_error >= 0.0));
    }
}

#[test]
fn vertices_at_most_twice_the_radius_apart_are_always_candidates() {
    let mut rng = Rng(8);
    let mut vertices = Vec::new();
    let mut edges = Vec::new();
    let radius = 0.013;
    for k in 0..400 {
        // The largest x1 with x1 - x0 <= 2 radius in exact arithmetic (checked by two-sum).
        let x0 = rng.range(-3.0, 3.0);
        let mut x1 = x0 + 2.0 * radius;
        let touching = |x1: f64| {
            let (difference, error) = two_sum(x1, -x0);
            difference < 2.0 * radius || (difference == 2.0 * radius && error <= 0.0)
        };
        while !touching(x1) {
            x1 = x1.next_down();
        }
        // Each (vertex, edge) pair sits on its own row, far from the others.
        let y = 10.0 * k as f64;
        let base = vertices.len() / 2;
        vertices.extend_from_slice(&[x0, y, x1, y, x1 + 1.0, y]);
        edges.push([base + 1, base + 2]);
    }
    for method in BroadPhaseMethod::ALL {
        let candidates = Candidates::build_from_arrays(&vertices, None, 2, &edges, &[], radius, method).unwrap();
        let expected: Vec<_> = (0..edges.len())
            .map(|e| diffipc::candidates::EdgeVertexCandidate { edge_id: e, vertex_id: 3 * e })
            .collect();
        assert_eq!(candidates.ev, expected, "{method:?}");
    }
}

#[test]
fn bad_input_is_an_error() {
    let vertices = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0];
    let faces = [[0, 1, 2]];
    let edges = [[0, 1], [1, 2], [2, 0]];
    let method = BroadPhaseMethod::default();
    let run = |v: &[f64], t1: Option<&[f64]>, dim: usize, e: &[[usize; 2]], f: &[[usize; 3]], r: f64| {
        Candidates::build_from_arrays(v, t1, dim, e, f, r, method)
    };
    assert!(run(&vertices, None, 3, &edges, &faces, 0.0).is_ok());
    assert!(
        matches!(run(&vertices, None, 4, &edges, &faces, 0.0), Err(Error::OutOfRange { name, .. }) if name == "dim")
    );
    assert!(
        matches!(run(&vertices[..8], None, 3, &edges, &faces, 0.0), Err(Error::Shape { name, .. }) if name == "vertices_t0")
    );
    assert!(
        matches!(run(&vertices, Some(&vertices[..6]), 3, &edges, &faces, 0.0), Err(Error::Shape { name, .. }) if name == "vertices_t1")
    );
    let mut nan = vertices;
    nan[4] = f64::NAN;
    assert!(matches!(run(&nan, None, 3, &edges, &faces, 0.0), Err(Error::NotFinite { index: 4, .. })));
    assert!(
        matches!(run(&vertices, Some(&nan), 3, &edges, &faces, 0.0), Err(Error::NotFinite { name, .. }) if name == "vertices_t1")
    );
    assert!(
        matches!(run(&vertices, None, 3, &[[0, 3]], &faces, 0.0), Err(Error::OutOfRange { name, .. }) if name == "edges")
    );
    assert!(
        matches!(run(&vertices, None, 3, &edges, &[[0, 1, 9]], 0.0), Err(Error::OutOfRange { name, .. }) if name == "faces")
    );
    assert!(
        matches!(run(&vertices, None, 3, &edges, &faces, -1.0), Err(Error::OutOfRange { name, .. }) if name == "inflation_radius")
    );
    assert!(matches!(run(&vertices, None, 3, &edges, &faces, f64::INFINITY), Err(Error::OutOfRange { .. })));
    // 2D checks the face indices too, though it pairs no faces.
    assert!(
        matches!(run(&vertices[..6], None, 2, &edges[..1], &[[0, 1, 5]], 0.0), Err(Error::OutOfRange { name, .. }) if name == "faces")
    );
    // Empty meshes are fine.
    assert!(run(&[], None, 3, &[], &[], 0.0).unwrap().is_empty());
}

#[test]
fn clear_empties_and_sort_canonicalises() {
    let mesh = folded_grid(4, 0.0);
    let mut candidates = build(&mesh, None, 0.3, BroadPhaseMethod::HashGrid);
    assert!(!candidates.is_empty());
    let mut shuffled = candidates.clone();
    shuffled.ee.reverse();
    for c in &mut shuffled.ee {
        std::mem::swap(&mut c.edge0_id, &mut c.edge1_id);
    }
    shuffled.sort();
    assert_eq!(shuffled, candidates);
    candidates.clear();
    assert!(candidates.is_empty());
    assert_eq!(candidates.len(), 0);
}
