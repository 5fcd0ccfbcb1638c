//! Structured tetrahedral meshes of boxes: every grid cell split into 6 tetrahedra.

use crate::error::{Error, Result, check_positive};

use super::TetMesh;

/// The largest number of tetrahedra a generator builds (a guard against a typo asking for
/// terabytes).
pub(super) const MAX_ELEMENTS: usize = 1 << 28;

/// The 3! axis orders of the Kuhn (Freudenthal) subdivision: tetrahedron `p` walks from the
/// cell's corner (0,0,0) to (1,1,1) along axes `p[0]`, `p[1]`, `p[2]`. The first three are even
/// permutations (positive volume as they stand), the last three odd.
const AXIS_ORDERS: [[usize; 3]; 6] = [[0, 1, 2], [1, 2, 0], [2, 0, 1], [0, 2, 1], [2, 1, 0], [1, 0, 2]];

impl TetMesh {
    /// The cube $[-s/2, s/2]^3$ (`size` $= s$) filled with `resolution`³ cells of 6
    /// tetrahedra each: $(r + 1)^3$ vertices, $6 r^3$ elements of volume $(s/r)^3 / 6$, a
    /// boundary of $12 r^2$ triangles.
    pub fn cube(resolution: usize, size: f64) -> Result<Self> {
        Self::boxed([resolution; 3], [size; 3])
    }

    /// The box $\prod_k [-\ell_k/2, \ell_k/2]$ (`extents` $= \ell$) on a grid of
    /// `resolution[k]` cells along axis $k$, each cell split into 6 positively oriented
    /// tetrahedra by the Kuhn (Freudenthal) subdivision: all share the cell diagonal from its
    /// lowest to its highest corner, so neighbouring cells split their shared face the same
    /// way and the mesh is conforming. Vertex $(i, j, k)$ of the grid is index
    /// $i + (n_x + 1)(j + (n_y + 1) k)$.
    pub fn boxed(resolution: [usize; 3], extents: [f64; 3]) -> Result<Self> {
        let origin = extents.map(|l| -0.5 * l);
        grid(resolution, extents, origin)
    }

    /// A beam along x: $[0, \ell] \times [-t/2, t/2]^2$ (`length` $= \ell$, `thickness`
    /// $= t$) on `length_cells` x `cross_cells` x `cross_cells` cells of 6 tetrahedra, its
    /// end $x = 0$ at the origin's plane (the end to clamp).
    pub fn beam(length_cells: usize, cross_cells: usize, length: f64, thickness: f64) -> Result<Self> {
        grid(
            [length_cells, cross_cells, cross_cells],
            [length, thickness, thickness],
            [0.0, -0.5 * thickness, -0.5 * thickness],
        )
    }
}

fn grid(resolution: [usize; 3], extents: [f64; 3], origin: [f64; 3]) -> Result<TetMesh> {
    for (k, &n) in resolution.iter().enumerate() {
        if n == 0 {
            return Err(Error::OutOfRange {
                name: "resolution".into(),
                reason: format!("axis {k} has 0 cells; every axis needs at least 1"),
            });
        }
        check_positive("extents", extents[k])?;
    }
    let [nx, ny, nz] = resolution;
    let cells = nx.checked_mul(ny).and_then(|c| c.checked_mul(nz)).filter(|&c| c <= MAX_ELEMENTS / 6);
    let Some(cells) = cells else {
        return Err(Error::OutOfRange {
            name: "resolution".into(),
            reason: format!("{resolution:?} asks for more than {MAX_ELEMENTS} tetrahedra"),
        });
    };
    let index = |i: usize, j: usize, k: usize| i + (nx + 1) * (j + (ny + 1) * k);
    let mut vertices = Vec::with_capacity(3 * (nx + 1) * (ny + 1) * (nz + 1));
    for k in 0..=nz {
        for j in 0..=ny {
            for i in 0..=nx {
                // i as f64 * h would drift from the far face by round-off; this lands on it.
                for (axis, (c, n)) in [(i, nx), (j, ny), (k, nz)].into_iter().enumerate() {
                    vertices.push(origin[axis] + extents[axis] * (c as f64 / n as f64));
                }
            }
        }
    }
    let mut tetrahedra = Vec::with_capacity(6 * cells);
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                tetrahedra.extend(kuhn_tetrahedra([i, j, k], |[a, b, c]| index(a, b, c)));
            }
        }
    }
    TetMesh::new(vertices, tetrahedra)
}

/// The 6 positively oriented tetrahedra of the grid cell whose lowest corner is `cell`, by the
/// Kuhn (Freudenthal) subdivision; `index` numbers the grid vertex at integer coordinates
/// `[i, j, k]`. Every cell split this way shares its diagonal direction with its neighbours,
/// so any set of cells meshes conformingly.
pub(super) fn kuhn_tetrahedra(cell: [usize; 3], index: impl Fn([usize; 3]) -> usize) -> [[usize; 4]; 6] {
    std::array::from_fn(|p| {
        let mut corner = cell;
        let mut tet = [index(cell); 4];
        for (step, &axis) in AXIS_ORDERS[p].iter().enumerate() {
            corner[axis] += 1;
            tet[step + 1] = index(corner);
        }
        // The odd permutations walk the cell with negative orientation.
        if p >= 3 {
            tet.swap(1, 2);
        }
        tet
    })
}
