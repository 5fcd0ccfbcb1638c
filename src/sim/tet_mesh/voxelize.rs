//! Volumetric meshes of closed triangle surfaces: the cells of a regular grid whose centres
//! the surface winds around, each split into 6 tetrahedra.

use std::collections::VecDeque;
use std::f64::consts::PI;

use rayon::prelude::*;

use crate::error::{Error, Result};
use crate::mesh::{check_indices, check_positions};

use super::TetMesh;
use super::generate::{MAX_ELEMENTS, kuhn_tetrahedra};

/// The winding number above which a cell centre counts as inside the surface.
const INSIDE: f64 = 0.5;

impl TetMesh {
    /// A tetrahedral mesh filling the closed (or nearly closed) triangle surface `vertices`
    /// (flat row-major 3D) / `faces` (outward oriented): the cells of a regular grid of cubes
    /// with `resolution` cells along the longest side of the surface's bounding box (the grid
    /// is centred on the box, cell size $h = \ell_{max} / r$) whose centres lie inside the
    /// surface, each split into 6 tetrahedra as in [`TetMesh::cube`], vertices shared between
    /// cells and unused grid vertices dropped.
    ///
    /// A centre $p$ is inside when the generalized winding number
    /// $w(p) = \frac{1}{4\pi} \sum_f \Omega_f(p) > 1/2$, with the signed solid angle of
    /// triangle $f$ (corners $a, b, c$ relative to $p$) by Van Oosterom and Strackee (1983):
    /// $\tan\frac{\Omega_f}{2} = \frac{a \cdot (b \times c)}{|a||b||c| + (a \cdot b)|c|
    /// + (b \cdot c)|a| + (c \cdot a)|b|}$. $w$ is 1 inside and 0 outside a closed surface
    /// and degrades smoothly across small holes, so slightly open scans still voxelize. The
    /// cost is one solid angle per cell and triangle, spread over rayon's threads (the
    /// 5,002-triangle bunny at resolution 12: about 0.25 s in a release build on 2 cores).
    ///
    /// Only the largest face-connected set of kept cells stays (no floating islands). Cells are
    /// then added (never removed) where two kept cells would meet along an edge or at a corner
    /// only, until the boundary surface is a closed 2-manifold: every boundary edge in exactly
    /// two boundary triangles, every boundary vertex with a single fan of triangles.
    ///
    /// Fails with [`Error::Shape`], [`Error::NotFinite`] or [`Error::IndexOutOfRange`] on
    /// malformed arrays (no faces, a length not divisible by 3, NaN, an index past the
    /// vertices), and with [`Error::OutOfRange`] on `resolution` 0 or one asking for more than
    /// $2^{28}$ tetrahedra, on a flat bounding box, or when no cell centre is inside (the
    /// surface is inward oriented, open, or thinner than a cell).
    ///
    /// ```
    /// use diffipc::sim::TetMesh;
    ///
    /// // The surface of the cube [0, 2]^3: 8 corners, 12 outward triangles.
    /// let vertices: Vec<f64> =
    ///     (0..8).flat_map(|v| [0, 1, 2].map(|k| if v >> k & 1 == 1 { 2.0 } else { 0.0 })).collect();
    /// let faces = [
    ///     [0, 2, 3], [0, 3, 1], [4, 5, 7], [4, 7, 6], [0, 1, 5], [0, 5, 4],
    ///     [2, 6, 7], [2, 7, 3], [0, 4, 6], [0, 6, 2], [1, 3, 7], [1, 7, 5],
    /// ];
    /// let mesh = TetMesh::from_surface(&vertices, &faces, 3)?;
    /// assert_eq!(mesh.num_elements(), 6 * 27);
    /// assert!((mesh.total_rest_volume() - 8.0).abs() < 1e-12);
    /// # Ok::<(), diffipc::Error>(())
    /// ```
    pub fn from_surface(vertices: &[f64], faces: &[[usize; 3]], resolution: usize) -> Result<Self> {
        let num_vertices = check_positions("vertices", vertices, 3, None)?;
        if faces.is_empty() {
            return Err(Error::Shape {
                name: "faces".into(),
                expected: "at least one triangle".into(),
                got: "none".into(),
            });
        }
        check_indices("faces", faces, num_vertices)?;
        if resolution == 0 {
            return Err(Error::OutOfRange {
                name: "resolution".into(),
                reason: "must be at least 1 cell along the longest side".into(),
            });
        }
        let grid = Grid::around(vertices, faces, resolution)?;
        let corners: Vec<[[f64; 3]; 3]> =
            faces.iter().map(|f| f.map(|v| [vertices[3 * v], vertices[3 * v + 1], vertices[3 * v + 2]])).collect();
        let winding: Vec<f64> =
            (0..grid.num_cells()).into_par_iter().map(|c| winding_number(&corners, grid.centre(c))).collect();
        let mut kept: Vec<bool> = winding.iter().map(|&w| w > INSIDE).collect();
        if !kept.contains(&true) {
            let inward = winding.iter().any(|&w| w < -INSIDE);
            let reason = if inward {
                "the surface winds around the cell centres negatively: its faces are oriented inward; reverse each face"
                    .to_string()
            } else {
                format!(
                    "no cell centre is inside the surface (winding number > 1/2) at resolution {resolution}: the surface may be open or thinner than a cell; raise the resolution"
                )
            };
            return Err(Error::OutOfRange { name: "faces".into(), reason });
        }
        grid.keep_largest_component(&mut kept);
        grid.make_manifold(&mut kept);
        grid.tet_mesh(&kept)
    }
}

/// The generalized winding number $\frac{1}{4\pi} \sum_f \Omega_f(p)$ of triangles `corners`
/// around `p`; a triangle with a corner at `p` contributes 0 (atan2(0, 0)).
fn winding_number(corners: &[[[f64; 3]; 3]], p: [f64; 3]) -> f64 {
    let sub = |x: [f64; 3]| [x[0] - p[0], x[1] - p[1], x[2] - p[2]];
    let dot = |x: [f64; 3], y: [f64; 3]| x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
    let norm = |x: [f64; 3]| dot(x, x).sqrt();
    let mut total = 0.0;
    for triangle in corners {
        let [a, b, c] = triangle.map(sub);
        let (la, lb, lc) = (norm(a), norm(b), norm(c));
        let b_cross_c = [b[1] * c[2] - b[2] * c[1], b[2] * c[0] - b[0] * c[2], b[0] * c[1] - b[1] * c[0]];
        let numerator = dot(a, b_cross_c);
        let denominator = la * lb * lc + dot(a, b) * lc + dot(b, c) * la + dot(c, a) * lb;
        total += 2.0 * numerator.atan2(denominator);
    }
    total / (4.0 * PI)
}

/// A regular grid of `n[0] x n[1] x n[2]` cubic cells of side `h` from corner `origin`; cell
/// $(i, j, k)$ is index $i + n_x (j + n_y k)$.
struct Grid {
    n: [usize; 3],
    origin: [f64; 3],
    extents: [f64; 3],
}

impl Grid {
    fn around(vertices: &[f64], faces: &[[usize; 3]], resolution: usize) -> Result<Self> {
        // The box of the vertices the faces use: stray unused vertices do not stretch the grid.
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for &v in faces.iter().flatten() {
            for k in 0..3 {
                lo[k] = lo[k].min(vertices[3 * v + k]);
                hi[k] = hi[k].max(vertices[3 * v + k]);
            }
        }
        let longest = (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max);
        if longest <= 0.0 {
            return Err(Error::OutOfRange {
                name: "vertices".into(),
                reason: "the faces span a single point; a surface to fill needs a nonzero bounding box".into(),
            });
        }
        let h = longest / resolution as f64;
        // Axes as long as the longest get exactly `resolution` cells despite round-off in the ratio.
        let n = [0, 1, 2].map(|k| (((hi[k] - lo[k]) / h) * (1.0 - 1e-12)).ceil().max(1.0) as usize);
        let cells = n[0].checked_mul(n[1]).and_then(|c| c.checked_mul(n[2])).filter(|&c| c <= MAX_ELEMENTS / 6);
        if cells.is_none() {
            return Err(Error::OutOfRange {
                name: "resolution".into(),
                reason: format!(
                    "{resolution} cells along the longest side ask for more than {MAX_ELEMENTS} tetrahedra"
                ),
            });
        }
        let extents = n.map(|c| c as f64 * h);
        let origin = [0, 1, 2].map(|k| 0.5 * (lo[k] + hi[k]) - 0.5 * extents[k]);
        Ok(Self { n, origin, extents })
    }

    fn num_cells(&self) -> usize {
        self.n.iter().product()
    }

    fn cell_index(&self, [i, j, k]: [usize; 3]) -> usize {
        i + self.n[0] * (j + self.n[1] * k)
    }

    fn cell(&self, index: usize) -> [usize; 3] {
        let [nx, ny, _] = self.n;
        [index % nx, (index / nx) % ny, index / (nx * ny)]
    }

    /// Coordinate `c` (in cells, possibly half-integer) along `axis`, landing exactly on the
    /// grid's far side at `c = n`.
    fn coordinate(&self, axis: usize, c: f64) -> f64 {
        self.origin[axis] + self.extents[axis] * (c / self.n[axis] as f64)
    }

    fn centre(&self, index: usize) -> [f64; 3] {
        let cell = self.cell(index);
        [0, 1, 2].map(|k| self.coordinate(k, cell[k] as f64 + 0.5))
    }

    /// Whether the cell at signed integer coordinates is in the grid and kept.
    fn is_kept(&self, kept: &[bool], cell: [isize; 3]) -> bool {
        self.in_grid(cell).is_some_and(|c| kept[c])
    }

    fn in_grid(&self, cell: [isize; 3]) -> Option<usize> {
        let inside = (0..3).all(|k| cell[k] >= 0 && (cell[k] as usize) < self.n[k]);
        inside.then(|| self.cell_index(cell.map(|c| c as usize)))
    }

    /// Clears every kept cell outside the largest face-connected set (the first found on a tie).
    fn keep_largest_component(&self, kept: &mut [bool]) {
        let mut label = vec![usize::MAX; kept.len()];
        let (mut best, mut best_size) = (usize::MAX, 0);
        let mut queue = VecDeque::new();
        for start in 0..kept.len() {
            if !kept[start] || label[start] != usize::MAX {
                continue;
            }
            // Cells are visited in index order, so `start` is the component's smallest cell.
            let mut size = 0;
            label[start] = start;
            queue.push_back(start);
            while let Some(c) = queue.pop_front() {
                size += 1;
                let cell = self.cell(c).map(|x| x as isize);
                for axis in 0..3 {
                    for step in [-1, 1] {
                        let mut neighbour = cell;
                        neighbour[axis] += step;
                        if let Some(n) = self.in_grid(neighbour)
                            && kept[n]
                            && label[n] == usize::MAX
                        {
                            label[n] = start;
                            queue.push_back(n);
                        }
                    }
                }
            }
            if size > best_size {
                (best, best_size) = (start, size);
            }
        }
        for (k, l) in kept.iter_mut().zip(&label) {
            *k = *k && *l == best;
        }
    }

    /// Adds cells until the union of kept cells has a 2-manifold boundary: around every grid
    /// edge the kept cells are not exactly two diagonal ones, and around every grid vertex
    /// the kept and the empty cells of its 2 x 2 x 2 block are each face-connected (then the
    /// boundary near the vertex is one disk). A bad edge gets its two empty cells, a bad vertex
    /// every empty cell of its block inside the grid. Cells outside the grid stay empty; they
    /// never cause a bad configuration since they fill half-spaces of each block. Adding only
    /// grows the set, so the loop ends, and every added cell touches a kept one by a face.
    fn make_manifold(&self, kept: &mut [bool]) {
        let n = self.n.map(|c| c as isize);
        loop {
            let mut changed = false;
            for vz in 0..=n[2] {
                for vy in 0..=n[1] {
                    for vx in 0..=n[0] {
                        // The 8 cells around grid vertex (vx, vy, vz); bit k of b set = the upper one along k.
                        let block: [[isize; 3]; 8] = std::array::from_fn(|b| {
                            [vx - 1 + (b & 1) as isize, vy - 1 + (b >> 1 & 1) as isize, vz - 1 + (b >> 2 & 1) as isize]
                        });
                        let occupied: [bool; 8] = block.map(|c| self.is_kept(kept, c));
                        let fill = |kept: &mut [bool], bits: &[usize]| {
                            let mut added = false;
                            for &b in bits {
                                if let Some(c) = self.in_grid(block[b]) {
                                    added |= !kept[c];
                                    kept[c] = true;
                                }
                            }
                            added
                        };
                        // The grid edges from this vertex along +axis: the 4 cells around each are the
                        // block's upper half along that axis.
                        for axis in 0..3 {
                            let [p, q] = [(axis + 1) % 3, (axis + 2) % 3];
                            let around = [0, 1 << p, 1 << q, (1 << p) | (1 << q)].map(|b| b | 1 << axis);
                            let pattern = around.map(|b| occupied[b]);
                            let diagonal =
                                pattern == [true, false, false, true] || pattern == [false, true, true, false];
                            if diagonal {
                                let empty: Vec<usize> = (0..4).filter(|&i| !pattern[i]).map(|i| around[i]).collect();
                                changed |= fill(kept, &empty);
                            }
                        }
                        let occupied: [bool; 8] = block.map(|c| self.is_kept(kept, c));
                        if !(block_connected(&occupied, true) && block_connected(&occupied, false)) {
                            let empty: Vec<usize> = (0..8).filter(|&b| !occupied[b]).collect();
                            changed |= fill(kept, &empty);
                        }
                    }
                }
            }
            if !changed {
                return;
            }
        }
    }

    /// The tetrahedral mesh of the kept cells, grid vertices numbered in order of first use.
    fn tet_mesh(&self, kept: &[bool]) -> Result<TetMesh> {
        let [nx, ny, nz] = self.n;
        let mut vertex_ids = vec![usize::MAX; (nx + 1) * (ny + 1) * (nz + 1)];
        let grid_vertex = |[i, j, k]: [usize; 3]| i + (nx + 1) * (j + (ny + 1) * k);
        let mut positions = Vec::new();
        let mut tetrahedra = Vec::new();
        for (c, _) in kept.iter().enumerate().filter(|(_, k)| **k) {
            let cell = self.cell(c);
            for b in 0..8 {
                let corner = [cell[0] + (b & 1), cell[1] + (b >> 1 & 1), cell[2] + (b >> 2 & 1)];
                let id = &mut vertex_ids[grid_vertex(corner)];
                if *id == usize::MAX {
                    *id = positions.len() / 3;
                    positions.extend([0, 1, 2].map(|k| self.coordinate(k, corner[k] as f64)));
                }
            }
            tetrahedra.extend(kuhn_tetrahedra(cell, |corner| vertex_ids[grid_vertex(corner)]));
        }
        TetMesh::new(positions, tetrahedra)
    }
}

/// Whether the cells of a 2 x 2 x 2 block with `occupied[b] == value` are face-connected
/// (cells `b` and `b ^ (1 << k)` share a face); an empty selection counts as connected.
fn block_connected(occupied: &[bool; 8], value: bool) -> bool {
    let Some(start) = (0..8).find(|&b| occupied[b] == value) else {
        return true;
    };
    let mut seen = 1u8 << start;
    let mut stack = vec![start];
    while let Some(b) = stack.pop() {
        for k in 0..3 {
            let neighbour = b ^ (1 << k);
            if occupied[neighbour] == value && seen & (1 << neighbour) == 0 {
                seen |= 1 << neighbour;
                stack.push(neighbour);
            }
        }
    }
    (0..8).all(|b| occupied[b] != value || seen & (1 << b) != 0)
}
