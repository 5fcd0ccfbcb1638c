//! The elastic energy of one tetrahedron over its 12 dof.

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

use super::{Lame, MaterialModel};
use crate::linalg::{PSDProjectionMethod, project_to_psd};
use crate::scalar::{Energy, Handwritten, Scalar, autodiff_hessian};
use crate::sim::tet_mesh::{deformation_gradient, shape_gradients};

/// $W(x) = V \Psi(F(x))$ for the row-flattened corners $x = (x_0, \dots, x_3)$ of a
/// tetrahedron with rest volume $V$ and rest shape inverse $D_m^{-1}$, $F = D_s(x) D_m^{-1}$.
///
/// With $\partial F_{ij}/\partial x_{a,k} = \delta_{ik} (\nabla N_a)_j$
/// ([`shape_gradients`]), the gradient is $\partial W / \partial x_a = V P \nabla N_a$ and the
/// Hessian $V B^T \frac{\partial \operatorname{vec} P}{\partial \operatorname{vec} F} B$ with
/// $B = \partial \operatorname{vec}(F)/\partial x$ ([`deformation_gradient_jacobian`]).
///
/// ```
/// use diffipc::scalar::{Handwritten, autodiff_gradient};
/// use diffipc::sim::{Material, TetMesh};
/// use diffipc::sim::material::ElementEnergy;
///
/// let mesh = TetMesh::cube(1, 1.0)?;
/// let material = Material::stable_neo_hookean(1e5, 0.3)?;
/// let energy = ElementEnergy::of_mesh(&mesh, 0, &material);
/// let mut x = mesh.element_positions(0, mesh.rest_positions());
/// x[4] += 0.1; // stretch
/// let (_, autodiff) = autodiff_gradient(&energy, &x);
/// assert!((energy.gradient(&x) - autodiff).amax() < 1e-8 * autodiff.amax());
/// # Ok::<(), diffipc::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ElementEnergy {
    /// The energy density.
    pub model: MaterialModel,
    /// The model's parameters $(\mu, \lambda)$.
    pub parameters: Lame<f64>,
    /// $D_m^{-1}$.
    pub rest_shape_inverse: Matrix3<f64>,
    /// $V$.
    pub rest_volume: f64,
}

impl ElementEnergy {
    /// The energy of element `element` of `mesh` made of `material` (panics if `element` is
    /// out of range).
    pub fn of_mesh(mesh: &crate::sim::TetMesh, element: usize, material: &super::Material) -> Self {
        Self {
            model: material.model(),
            parameters: material.parameters(),
            rest_shape_inverse: mesh.rest_shape_inverses()[element],
            rest_volume: mesh.rest_volumes()[element],
        }
    }

    /// $F(x)$.
    pub fn deformation_gradient(&self, x: &SVector<f64, 12>) -> Matrix3<f64> {
        deformation_gradient(x, &self.rest_shape_inverse)
    }

    /// The Hessian with the stress derivative projected onto the positive semi-definite cone
    /// by `method` in deformation-gradient space: $V B^T [\partial P/\partial F]_+ B$, PSD as
    /// a congruence of a PSD matrix (Teran et al. 2005). The projection is closed-form from
    /// the eigensystem of $\partial P/\partial F$ ([`MaterialModel::projected_stress_derivative`]:
    /// a 3x3 SVD instead of a 9x9 or 12x12 eigen-decomposition); its autodiff twin is
    /// [`Self::autodiff_projected_hessian`]. [`PSDProjectionMethod::None`] gives the exact
    /// Hessian.
    pub fn projected_hessian(&self, x: &SVector<f64, 12>, method: PSDProjectionMethod) -> SMatrix<f64, 12, 12> {
        let f = self.deformation_gradient(x);
        self.hessian_of(&self.model.projected_stress_derivative(&f, &self.parameters, method))
    }

    /// [`Self::projected_hessian`] with $\partial^2\Psi/\partial F^2$ by forward-mode autodiff
    /// of the energy density and projected by a numerical eigen-decomposition
    /// ([`project_to_psd`]).
    pub fn autodiff_projected_hessian(
        &self,
        x: &SVector<f64, 12>,
        method: PSDProjectionMethod,
    ) -> SMatrix<f64, 12, 12> {
        let f = self.deformation_gradient(x);
        let density = Density { model: self.model, parameters: self.parameters };
        let (_, _, a) = autodiff_hessian(&density, &SVector::from_column_slice(f.as_slice()));
        self.hessian_of(&project_to_psd(&((a + a.transpose()) * 0.5), method))
    }

    /// $V B^T A B$ for the symmetric stress derivative $A$ (`dp`).
    fn hessian_of(&self, dp: &SMatrix<f64, 9, 9>) -> SMatrix<f64, 12, 12> {
        let mut h = SMatrix::<f64, 12, 12>::zeros();
        congruence(&shape_gradients(&self.rest_shape_inverse), dp, self.rest_volume, h.as_mut_slice());
        h
    }

    /// $V B^T \operatorname{vec}(M)$: a stress-like $M$ pulled back to the 12 dof.
    pub fn pull_back(&self, m: &Matrix3<f64>) -> SVector<f64, 12> {
        let g = shape_gradients(&self.rest_shape_inverse);
        let mut out = SVector::<f64, 12>::zeros();
        for (a, ga) in g.iter().enumerate() {
            out.fixed_rows_mut::<3>(3 * a).copy_from(&(m * ga * self.rest_volume));
        }
        out
    }

    /// $(\partial W/\partial\mu, \partial W/\partial\lambda) = V (\Psi_\mu, \Psi_\lambda)$.
    pub fn parameter_gradient(&self, x: &SVector<f64, 12>) -> [f64; 2] {
        let f = self.deformation_gradient(x);
        self.model.energy_density_parameter_gradient(&f).map(|d| d * self.rest_volume)
    }

    /// $(\partial \nabla W/\partial\mu, \partial \nabla W/\partial\lambda)$, the mixed
    /// derivatives of the gradient: $V B^T \operatorname{vec}(\partial P/\partial\mu)$ and
    /// likewise for $\lambda$.
    pub fn gradient_parameter_derivative(&self, x: &SVector<f64, 12>) -> [SVector<f64, 12>; 2] {
        let f = self.deformation_gradient(x);
        self.model.first_piola_parameter_derivative(&f).map(|dp| self.pull_back(&dp))
    }
}

impl Energy<12> for ElementEnergy {
    fn value<D: Scalar>(&self, x: &SVector<D, 12>) -> D {
        let f = deformation_gradient(x, &self.rest_shape_inverse);
        let p = self.parameters.to_scalar::<D>();
        self.model.energy_density(&f, &p) * self.rest_volume
    }
}

impl Handwritten<12> for ElementEnergy {
    fn gradient(&self, x: &SVector<f64, 12>) -> SVector<f64, 12> {
        self.pull_back(&self.model.first_piola(&self.deformation_gradient(x), &self.parameters))
    }

    fn hessian(&self, x: &SVector<f64, 12>) -> SMatrix<f64, 12, 12> {
        self.projected_hessian(x, PSDProjectionMethod::None)
    }
}

/// `out` $= s\,G^T A G$ (`3K x 3K`, column-major) for the symmetric 9x9 `a` and
/// $G = [g_0, \dots, g_{K-1}] \otimes I_3$ acting like $B$: its `3 x 3` block $(a, b)$ is
/// $s \sum_{k,l} g_a[k]\, g_b[l]\, A_{(k,l)}$ with $A_{(k,l)}$ the `3 x 3` blocks of $A$
/// (rows $i + 3k$, columns $j + 3l$). The sparsity of $B$ is used (a tenth of the dense
/// products' work) and the upper triangle computed, then mirrored, so `out` is exactly
/// symmetric.
fn congruence<const K: usize>(g: &[Vector3<f64>; K], a: &SMatrix<f64, 9, 9>, s: f64, out: &mut [f64]) {
    let n = 3 * K;
    for (b, gb) in g.iter().enumerate() {
        for j in 0..3 {
            // Column 3b + j of A G.
            let ag: [f64; 9] =
                std::array::from_fn(|r| gb[0] * a[(r, j)] + gb[1] * a[(r, j + 3)] + gb[2] * a[(r, j + 6)]);
            let col = 3 * b + j;
            for (a, ga) in g.iter().enumerate().take(b + 1) {
                for i in 0..if a == b { j + 1 } else { 3 } {
                    let row = 3 * a + i;
                    let value = s * (ga[0] * ag[i] + ga[1] * ag[i + 3] + ga[2] * ag[i + 6]);
                    out[col * n + row] = value;
                    out[row * n + col] = value;
                }
            }
        }
    }
}

/// $\Psi(F)$ over $\operatorname{vec}(F)$, for autodiff in deformation-gradient space.
struct Density {
    model: MaterialModel,
    parameters: Lame<f64>,
}

impl Energy<9> for Density {
    fn value<D: Scalar>(&self, f: &SVector<D, 9>) -> D {
        let p = self.parameters.to_scalar::<D>();
        self.model.energy_density(&Matrix3::from_column_slice(f.as_slice()), &p)
    }
}
