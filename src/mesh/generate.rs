//! Deterministic generated surfaces for tests and benchmarks.
//!
//! Sizes: [`icosphere`] has `10 * 4^k + 2` vertices (k = 5: 10,242; k = 6: 40,962);
//! [`torus`] has `major_segments * minor_segments` (128 x 80: 10,240; 256 x 160: 40,960);
//! [`grid`] has `(nx + 1) * (ny + 1)`. All are closed or flat 2-manifolds with faces
//! oriented outward (up for the grid).

use std::collections::HashMap;
use std::f64::consts::PI;

use super::io::TriangleMesh;

/// The unit icosahedron's 12 corners (before scaling): cyclic permutations of (0, ±1, ±φ).
fn icosahedron() -> TriangleMesh {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    #[rustfmt::skip]
    let vertices = vec![
        -1.0, t, 0.0,   1.0, t, 0.0,   -1.0, -t, 0.0,   1.0, -t, 0.0,
        0.0, -1.0, t,   0.0, 1.0, t,   0.0, -1.0, -t,   0.0, 1.0, -t,
        t, 0.0, -1.0,   t, 0.0, 1.0,   -t, 0.0, -1.0,   -t, 0.0, 1.0,
    ];
    let faces = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    TriangleMesh { vertices, faces }
}

/// A sphere of `radius` about the origin: an icosahedron whose triangles are split in four
/// `subdivisions` times, new vertices pushed onto the sphere.
pub fn icosphere(subdivisions: u32, radius: f64) -> TriangleMesh {
    let mut mesh = icosahedron();
    for _ in 0..subdivisions {
        let mut midpoints: HashMap<[usize; 2], usize> = HashMap::with_capacity(mesh.faces.len() * 3 / 2);
        let mut faces = Vec::with_capacity(mesh.faces.len() * 4);
        for &[a, b, c] in &mesh.faces {
            let mut midpoint = |i: usize, j: usize| {
                *midpoints.entry([i.min(j), i.max(j)]).or_insert_with(|| {
                    let id = mesh.vertices.len() / 3;
                    for k in 0..3 {
                        mesh.vertices.push(0.5 * (mesh.vertices[3 * i + k] + mesh.vertices[3 * j + k]));
                    }
                    id
                })
            };
            let (ab, bc, ca) = (midpoint(a, b), midpoint(b, c), midpoint(c, a));
            faces.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        mesh.faces = faces;
    }
    for p in mesh.vertices.chunks_exact_mut(3) {
        let scale = radius / (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        p.iter_mut().for_each(|x| *x *= scale);
    }
    mesh
}

/// A torus about the z axis with tube centre radius `major_radius` and tube radius
/// `minor_radius`, sampled on a `major_segments` x `minor_segments` grid of angles.
pub fn torus(major_segments: usize, minor_segments: usize, major_radius: f64, minor_radius: f64) -> TriangleMesh {
    let (m, n) = (major_segments.max(3), minor_segments.max(3));
    let mut vertices = Vec::with_capacity(3 * m * n);
    for i in 0..m {
        let u = 2.0 * PI * i as f64 / m as f64;
        for j in 0..n {
            let v = 2.0 * PI * j as f64 / n as f64;
            let ring = major_radius + minor_radius * v.cos();
            vertices.extend([ring * u.cos(), ring * u.sin(), minor_radius * v.sin()]);
        }
    }
    let id = |i: usize, j: usize| (i % m) * n + (j % n);
    let mut faces = Vec::with_capacity(2 * m * n);
    for i in 0..m {
        for j in 0..n {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            faces.extend([[a, b, c], [a, c, d]]);
        }
    }
    TriangleMesh { vertices, faces }
}

/// The unit square `[0, 1]²` in the plane z = 0 as `nx` x `ny` cells of two triangles each,
/// normals along +z.
pub fn grid(nx: usize, ny: usize) -> TriangleMesh {
    let (nx, ny) = (nx.max(1), ny.max(1));
    let mut vertices = Vec::with_capacity(3 * (nx + 1) * (ny + 1));
    for j in 0..=ny {
        for i in 0..=nx {
            vertices.extend([i as f64 / nx as f64, j as f64 / ny as f64, 0.0]);
        }
    }
    let id = |i: usize, j: usize| j * (nx + 1) + i;
    let mut faces = Vec::with_capacity(2 * nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            faces.extend([[a, b, c], [a, c, d]]);
        }
    }
    TriangleMesh { vertices, faces }
}
