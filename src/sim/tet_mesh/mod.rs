//! Tetrahedral meshes: validated rest geometry (shape matrices, volumes, lumped masses),
//! deformation gradients, the boundary surface, generators (boxes, and the voxelized inside
//! of a triangle surface) and Gmsh files.

mod boundary_surface;
mod combine;
mod deformation_gradient;
mod generate;
pub mod msh;
mod voxelize;

pub use boundary_surface::BoundarySurface;
pub use deformation_gradient::{deformation_gradient, deformation_gradient_jacobian, shape_gradients};

use std::sync::OnceLock;

use nalgebra::{Matrix3, Vector3};
use rayon::prelude::*;

use crate::error::{Error, Result, check_positive};
use crate::mesh::{CollisionMesh, check_positions};
use crate::potentials::assembly::{HessianPattern, StencilBlocks};

/// The relative volume below which a tetrahedron counts as degenerate: $6V \le 10^{-12}
/// \ell_{max}^3$ with $\ell_{max}$ its longest edge (a flat or needle element whose shape
/// matrix cannot be inverted to useful precision).
pub const DEGENERATE_RELATIVE_VOLUME: f64 = 1e-12;

/// A tetrahedral mesh with its rest geometry: for element $e$ with rest corners
/// $X_0, \dots, X_3$, the rest shape matrix $D_m = [X_1 - X_0, X_2 - X_0, X_3 - X_0]$, its
/// inverse, and the rest volume $V = \det(D_m) / 6 > 0$.
///
/// Every element is checked at construction: indices in range, 4 distinct vertices, finite
/// coordinates, and positive volume; an inverted or degenerate element is an error naming it,
/// never simulated. The boundary surface is computed once too.
///
/// ```
/// use diffipc::sim::TetMesh;
///
/// let mesh = TetMesh::cube(2, 1.0)?;
/// assert_eq!((mesh.num_vertices(), mesh.num_elements()), (27, 48));
/// let volume: f64 = mesh.rest_volumes().iter().sum();
/// assert!((volume - 1.0).abs() < 1e-12);
/// // 6 faces x 2 x 2 squares x 2 triangles.
/// assert_eq!(mesh.boundary().faces().len(), 48);
/// # Ok::<(), diffipc::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct TetMesh {
    rest_positions: Vec<f64>,
    tetrahedra: Vec<[usize; 4]>,
    rest_shapes: Vec<Matrix3<f64>>,
    rest_shape_inverses: Vec<Matrix3<f64>>,
    rest_volumes: Vec<f64>,
    boundary: BoundarySurface,
    hessian_pattern: OnceLock<HessianPattern>,
    hessian_blocks: OnceLock<Vec<StencilBlocks<4>>>,
}

impl TetMesh {
    /// A mesh from rest positions (flat row-major, `3 * |V|` values) and tetrahedra.
    ///
    /// Fails with [`Error::Shape`] or [`Error::NotFinite`] on bad positions,
    /// [`Error::IndexOutOfRange`] on an index past the vertices, and [`Error::OutOfRange`]
    /// naming the element on one that repeats a vertex, is inverted (negative volume: swap
    /// two of its vertices) or is degenerate (see [`DEGENERATE_RELATIVE_VOLUME`]).
    pub fn new(rest_positions: Vec<f64>, tetrahedra: Vec<[usize; 4]>) -> Result<Self> {
        let num_vertices = check_positions("vertices", &rest_positions, 3, None)?;
        if tetrahedra.is_empty() {
            return Err(Error::Shape {
                name: "tetrahedra".into(),
                expected: "at least one tetrahedron".into(),
                got: "none".into(),
            });
        }
        for (index, tet) in tetrahedra.iter().enumerate() {
            if let Some(&value) = tet.iter().find(|&&v| v >= num_vertices) {
                return Err(Error::IndexOutOfRange { name: "tetrahedra".into(), index, value, len: num_vertices });
            }
            if (1..4).any(|i| tet[..i].contains(&tet[i])) {
                return Err(Error::OutOfRange {
                    name: "tetrahedra".into(),
                    reason: format!(
                        "element {index} {tet:?} repeats a vertex; a tetrahedron needs 4 distinct vertices"
                    ),
                });
            }
        }
        let corner = |v: usize| Vector3::from_column_slice(&rest_positions[3 * v..3 * v + 3]);
        let mut rest_shapes = Vec::with_capacity(tetrahedra.len());
        let mut rest_shape_inverses = Vec::with_capacity(tetrahedra.len());
        let mut rest_volumes = Vec::with_capacity(tetrahedra.len());
        for (index, tet) in tetrahedra.iter().enumerate() {
            let [x0, x1, x2, x3] = tet.map(corner);
            let dm = Matrix3::from_columns(&[x1 - x0, x2 - x0, x3 - x0]);
            let det = dm.determinant();
            let longest =
                [x1 - x0, x2 - x0, x3 - x0, x2 - x1, x3 - x1, x3 - x2].iter().map(|e| e.norm()).fold(0.0, f64::max);
            let tolerance = DEGENERATE_RELATIVE_VOLUME * longest.powi(3);
            let inverse = dm.try_inverse().filter(|_| det > tolerance);
            let Some(inverse) = inverse else {
                let what = if det < -tolerance {
                    "is inverted (negative volume; swap two of its vertices)"
                } else {
                    "is degenerate (flat or with a vanishing edge)"
                };
                return Err(Error::OutOfRange {
                    name: "tetrahedra".into(),
                    reason: format!(
                        "element {index} {tet:?} {what}: signed volume {:e}, longest edge {longest:e}",
                        det / 6.0
                    ),
                });
            };
            rest_shapes.push(dm);
            rest_shape_inverses.push(inverse);
            rest_volumes.push(det / 6.0);
        }
        let boundary = BoundarySurface::new(&rest_positions, &tetrahedra)?;
        Ok(Self {
            rest_positions,
            tetrahedra,
            rest_shapes,
            rest_shape_inverses,
            rest_volumes,
            boundary,
            hessian_pattern: OnceLock::new(),
            hessian_blocks: OnceLock::new(),
        })
    }

    /// The number of vertices $|V|$.
    pub fn num_vertices(&self) -> usize {
        self.rest_positions.len() / 3
    }

    /// The number of tetrahedra $|T|$.
    pub fn num_elements(&self) -> usize {
        self.tetrahedra.len()
    }

    /// The number of degrees of freedom, `3 * num_vertices`: the length of position arrays
    /// and gradients.
    pub fn ndof(&self) -> usize {
        self.rest_positions.len()
    }

    /// The rest positions, flat row-major.
    pub fn rest_positions(&self) -> &[f64] {
        &self.rest_positions
    }

    /// The tetrahedra, each positively oriented at rest.
    pub fn tetrahedra(&self) -> &[[usize; 4]] {
        &self.tetrahedra
    }

    /// The rest shape matrix $D_m = [X_1 - X_0, X_2 - X_0, X_3 - X_0]$ of every element.
    pub fn rest_shape_matrices(&self) -> &[Matrix3<f64>] {
        &self.rest_shapes
    }

    /// $D_m^{-1}$ of every element.
    pub fn rest_shape_inverses(&self) -> &[Matrix3<f64>] {
        &self.rest_shape_inverses
    }

    /// The rest volume $V = \det(D_m)/6 > 0$ of every element.
    pub fn rest_volumes(&self) -> &[f64] {
        &self.rest_volumes
    }

    /// The total rest volume $\sum_e V_e$.
    pub fn total_rest_volume(&self) -> f64 {
        self.rest_volumes.iter().sum()
    }

    /// Lumped vertex masses (one per vertex, kg if `density` is kg/m³ and lengths are m) from
    /// a uniform density: each element's mass $\rho V_e$ split equally among its 4 vertices.
    pub fn lumped_masses(&self, density: f64) -> Result<Vec<f64>> {
        check_positive("density", density)?;
        Ok(self.lump(|_| density))
    }

    /// [`Self::lumped_masses`] with one density per element.
    pub fn lumped_masses_per_element(&self, densities: &[f64]) -> Result<Vec<f64>> {
        if densities.len() != self.num_elements() {
            return Err(Error::Shape {
                name: "densities".into(),
                expected: format!("{} values, one per element", self.num_elements()),
                got: format!("{} values", densities.len()),
            });
        }
        for &density in densities {
            check_positive("densities", density)?;
        }
        Ok(self.lump(|e| densities[e]))
    }

    fn lump(&self, density: impl Fn(usize) -> f64) -> Vec<f64> {
        let mut masses = vec![0.0; self.num_vertices()];
        for (e, tet) in self.tetrahedra.iter().enumerate() {
            let quarter = 0.25 * density(e) * self.rest_volumes[e];
            for &v in tet {
                masses[v] += quarter;
            }
        }
        masses
    }

    /// The row-flattened corners `(x0, y0, z0, ..., x3, y3, z3)` of element `element` read
    /// from positions `x` (flat row-major, [`Self::ndof`] values; not checked).
    pub fn element_positions(&self, element: usize, x: &[f64]) -> nalgebra::SVector<f64, 12> {
        let tet = &self.tetrahedra[element];
        nalgebra::SVector::from_fn(|i, _| x[3 * tet[i / 3] + i % 3])
    }

    /// Fails unless `x` holds exactly [`Self::ndof`] finite values; `name` is the argument's
    /// name in the error.
    pub fn check_positions(&self, name: &str, x: &[f64]) -> Result<()> {
        check_positions(name, x, 3, Some(self.num_vertices())).map(|_| ())
    }

    /// The deformation gradient $F_e = D_s(x) D_m^{-1}$ of every element at positions `x`
    /// (flat row-major), with $D_s = [x_1 - x_0, x_2 - x_0, x_3 - x_0]$.
    pub fn deformation_gradient(&self, x: &[f64]) -> Result<Vec<Matrix3<f64>>> {
        self.check_positions("x", x)?;
        Ok((0..self.num_elements())
            .into_par_iter()
            .map(|e| deformation_gradient(&self.element_positions(e, x), &self.rest_shape_inverses[e]))
            .collect())
    }

    /// The boundary surface: the faces used by one element only, oriented outward.
    pub fn boundary(&self) -> &BoundarySurface {
        &self.boundary
    }

    /// The collision mesh of the boundary surface, mapped to and from this mesh's vertices
    /// ([`CollisionMesh::to_full_vertex_id`], [`CollisionMesh::vertices`]); interior
    /// vertices are left out.
    pub fn collision_mesh(&self) -> Result<CollisionMesh> {
        CollisionMesh::from_full_mesh(&self.rest_positions, 3, self.boundary.edges(), self.boundary.faces())
    }

    /// The sparsity pattern of Hessians over the elements (3 x 3 blocks of vertex pairs
    /// sharing an element), built on first use and kept.
    pub fn hessian_pattern(&self) -> &HessianPattern {
        self.hessian_pattern.get_or_init(|| {
            let stencils: Vec<&[usize]> = self.tetrahedra.iter().map(|t| &t[..]).collect();
            HessianPattern::new(self.num_vertices(), 3, &stencils)
        })
    }

    /// Where each element's 16 vertex blocks lie in the values of a Hessian on
    /// [`Self::hessian_pattern`] ([`HessianPattern::stencil_blocks`]), found on first use and
    /// kept, so that assembling an elastic Hessian does no search.
    pub fn hessian_blocks(&self) -> &[StencilBlocks<4>] {
        self.hessian_blocks.get_or_init(|| {
            let pattern = self.hessian_pattern();
            self.tetrahedra
                .iter()
                .map(|t| pattern.stencil_blocks(t).expect("the pattern was built from the elements"))
                .collect()
        })
    }
}
