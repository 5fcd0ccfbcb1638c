//! The elastic energy of one tetrahedron over its 12 dof.

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

use super::{Lame, MaterialModel};
use crate::linalg::{PSDProjectionMethod, helmert, project_reduced};
use crate::scalar::{Energy, Handwritten, Scalar};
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

    /// The Hessian projected onto the positive semi-definite cone by `method`
    /// ([`crate::linalg::project_to_psd`] of [`Handwritten::hessian`], to rounding).
    ///
    /// $W$ depends on differences of the corners only, so the projection runs on the 9x9
    /// block $R = Q H Q^T$ orthogonal to translations ($Q = \text{Helmert} \otimes I_3$), which
    /// is the congruence $V \Gamma^T \frac{\partial P}{\partial F} \Gamma$ with the Helmert
    /// combinations $\gamma_r = \sum_a Q_{ra} \nabla N_a$ of the shape gradients in place of
    /// them: the 12x12 Hessian is built only if the projection leaves it unchanged.
    pub fn projected_hessian(&self, x: &SVector<f64, 12>, method: PSDProjectionMethod) -> SMatrix<f64, 12, 12> {
        let dp = self.stress_derivative(x);
        if method == PSDProjectionMethod::None {
            return self.hessian_of(&dp);
        }
        if !dp.iter().all(|v| v.is_finite()) {
            return SMatrix::from_element(f64::NAN);
        }
        let g = shape_gradients(&self.rest_shape_inverse);
        let h = helmert(4);
        let gamma: [Vector3<f64>; 3] = std::array::from_fn(|r| (0..4).map(|a| g[a] * h[r][a]).sum());
        let mut reduced = [0.0; 81];
        congruence(&gamma, &dp, self.rest_volume, &mut reduced);
        project_reduced(&mut reduced, 4, 3, method, || self.hessian_of(&dp))
    }

    /// $\frac{\partial \operatorname{vec} P}{\partial \operatorname{vec} F}$ at $F(x)$,
    /// symmetrised (it is in exact arithmetic: the Hessian of $\Psi$).
    fn stress_derivative(&self, x: &SVector<f64, 12>) -> SMatrix<f64, 9, 9> {
        let dp = self.model.first_piola_derivative(&self.deformation_gradient(x), &self.parameters);
        (dp + dp.transpose()) * 0.5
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
        let p = Lame { mu: D::from(self.parameters.mu), lambda: D::from(self.parameters.lambda) };
        self.model.energy_density(&f, &p) * self.rest_volume
    }
}

impl Handwritten<12> for ElementEnergy {
    fn gradient(&self, x: &SVector<f64, 12>) -> SVector<f64, 12> {
        self.pull_back(&self.model.first_piola(&self.deformation_gradient(x), &self.parameters))
    }

    fn hessian(&self, x: &SVector<f64, 12>) -> SMatrix<f64, 12, 12> {
        self.hessian_of(&self.stress_derivative(x))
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
