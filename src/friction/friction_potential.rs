//! The lagged friction dissipative potential over velocities.

use faer::sparse::SparseColMat;
use nalgebra::{SMatrix, SVector};

use super::friction_collision::{FrictionCollision, FrictionCollisionEnergy};
use super::friction_collisions::FrictionCollisions;
use crate::error::{Result, check_positive};
use crate::linalg::{PSDProjectionMethod, project_to_psd};
use crate::mesh::CollisionMesh;
use crate::potentials::assembly::{GradientSum, HessianAssembly, HessianPattern, ValueSum};
use crate::scalar::{Derivatives, Handwritten, autodiff_gradient, autodiff_hessian};

/// The friction potential $D(v) = \sum_k w_k \lambda_k\, \mu f_0(\lVert T_k^T \Gamma_k v
/// \rVert)$ over the velocities $v$, with the lagged normal forces $\lambda_k$, tangent bases
/// $T_k$ and relative-velocity maps $\Gamma_k$ of a [`FrictionCollisions`], and $\mu f_0$ the
/// [`smooth_mu_f0`](super::smooth_mu_f0) of each collision's coefficients with threshold
/// `eps_v`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrictionPotential {
    /// The velocity threshold $\epsilon_v$ below which friction is static.
    pub eps_v: f64,
    /// Which derivatives the gradient and Hessian use.
    pub derivatives: Derivatives,
}

/// Calls `$body` once per friction collision list with `$list` bound to it and `$n` to its
/// stencil size, for the dimension of the set.
macro_rules! for_each_list {
    ($collisions:expr, |$list:ident, $n:ident| $body:block) => {{
        let collisions: &FrictionCollisions = $collisions;
        if collisions.dim() == 2 {
            {
                const $n: usize = 4;
                let $list: &[FrictionCollision] = collisions.vv();
                $body
            }
            {
                const $n: usize = 6;
                let $list: &[FrictionCollision] = collisions.ev();
                $body
            }
            {
                const $n: usize = 2;
                let $list: &[FrictionCollision] = collisions.pv();
                $body
            }
        } else {
            {
                const $n: usize = 6;
                let $list: &[FrictionCollision] = collisions.vv();
                $body
            }
            {
                const $n: usize = 9;
                let $list: &[FrictionCollision] = collisions.ev();
                $body
            }
            {
                const $n: usize = 12;
                let $list: &[FrictionCollision] = collisions.ee();
                $body
            }
            {
                const $n: usize = 12;
                let $list: &[FrictionCollision] = collisions.fv();
                $body
            }
            {
                const $n: usize = 3;
                let $list: &[FrictionCollision] = collisions.pv();
                $body
            }
        }
    }};
}

impl FrictionPotential {
    /// The friction potential with threshold `eps_v` (> 0, a speed).
    pub fn new(eps_v: f64) -> Result<Self> {
        check_positive("eps_v", eps_v)?;
        Ok(Self { eps_v, derivatives: Derivatives::default() })
    }

    /// This potential differentiated by `derivatives`.
    pub fn with_derivatives(self, derivatives: Derivatives) -> Self {
        Self { derivatives, ..self }
    }

    /// The friction energy of one collision.
    pub fn collision_energy<'a>(&self, collision: &'a FrictionCollision) -> FrictionCollisionEnergy<'a> {
        FrictionCollisionEnergy { collision, eps_v: self.eps_v }
    }

    fn check(&self, collisions: &FrictionCollisions, mesh: &CollisionMesh, velocities: &[f64]) -> Result<()> {
        check_positive("eps_v", self.eps_v)?;
        collisions.check_mesh(mesh)?;
        mesh.check_vertices("velocities", velocities)
    }

    /// $D$ at `velocities` (flat row-major, one row per vertex of `mesh`, the mesh the
    /// friction collisions were built for).
    pub fn value(&self, collisions: &FrictionCollisions, mesh: &CollisionMesh, velocities: &[f64]) -> Result<f64> {
        self.check(collisions, mesh, velocities)?;
        // A copy, so that eps_v and what is computed from it stay out of the per-collision loop.
        let potential = *self;
        let mut sum = ValueSum::new();
        for_each_list!(collisions, |list, N| {
            sum.add_each(list, move |c| {
                potential.collision_energy(c).value_at(c.tangential_velocity_in::<N>(velocities))
            });
        });
        Ok(sum.total())
    }

    /// $\nabla_v D$: dense, [`CollisionMesh::ndof`] long.
    pub fn gradient(
        &self,
        collisions: &FrictionCollisions,
        mesh: &CollisionMesh,
        velocities: &[f64],
    ) -> Result<Vec<f64>> {
        self.check(collisions, mesh, velocities)?;
        let mut gradient = vec![0.0; velocities.len()];
        let potential = *self;
        let mut sum = GradientSum::new();
        for_each_list!(collisions, |list, N| {
            sum.add::<N, _>(list, velocities, move |c, v| potential.local_gradient::<N>(c, v));
        });
        sum.add_to(&mut gradient);
        Ok(gradient)
    }

    /// $\nabla_v^2 D$, sparse `ndof x ndof`. With `psd` other than `None`, each collision's
    /// tangential Hessian (2x2 in 3D, 1x1 in 2D, with respect to $u$) is projected before the
    /// map $M = T^T \Gamma$ is applied, so every local Hessian $M^T H_u M$ is PSD (on the
    /// autodiff path the whole local Hessian is projected instead).
    pub fn hessian(
        &self,
        collisions: &FrictionCollisions,
        mesh: &CollisionMesh,
        velocities: &[f64],
        psd: PSDProjectionMethod,
    ) -> Result<SparseColMat<usize, f64>> {
        self.check(collisions, mesh, velocities)?;
        let ndof = velocities.len();
        let dim = collisions.dim();
        if dim == 0 || collisions.is_empty() {
            return Ok(SparseColMat::try_new_from_triplets(ndof, ndof, &[]).expect("an empty matrix forms"));
        }
        let assembly_psd = match self.derivatives {
            Derivatives::Handwritten => PSDProjectionMethod::None,
            Derivatives::Autodiff => psd,
        };
        let mut stencils: Vec<&[usize]> = Vec::with_capacity(collisions.len());
        for_each_list!(collisions, |list, _N| {
            stencils.extend(list.iter().map(|c| crate::collisions::Stencil::vertex_ids(c)));
        });
        let mut hessian = HessianAssembly::new(HessianPattern::new(ndof / dim, dim, &stencils));
        for_each_list!(collisions, |list, N| {
            hessian.add_local_hessians::<N, _>(
                list,
                velocities,
                |c, v| self.local_hessian::<N>(c, v, psd),
                assembly_psd,
            );
        });
        Ok(hessian.into_sparse())
    }

    fn local_gradient<const N: usize>(&self, c: &FrictionCollision, v: &SVector<f64, N>) -> SVector<f64, N> {
        let energy = self.collision_energy(c);
        match self.derivatives {
            Derivatives::Handwritten => energy.gradient(v),
            Derivatives::Autodiff => autodiff_gradient(&energy, v).1,
        }
    }

    fn local_hessian<const N: usize>(
        &self,
        c: &FrictionCollision,
        v: &SVector<f64, N>,
        psd: PSDProjectionMethod,
    ) -> SMatrix<f64, N, N> {
        let energy = self.collision_energy(c);
        match self.derivatives {
            Derivatives::Handwritten => {
                let mut inner = energy.tangential_hessian(&c.tangential_velocity(v));
                if psd != PSDProjectionMethod::None {
                    inner = if c.dim == 2 {
                        let mut one = inner;
                        if psd == PSDProjectionMethod::Clamp {
                            one[(0, 0)] = one[(0, 0)].max(0.0)
                        } else {
                            one[(0, 0)] = one[(0, 0)].abs()
                        }
                        one
                    } else {
                        project_to_psd(&inner, psd)
                    };
                }
                energy.hessian_with(&inner)
            }
            Derivatives::Autodiff => autodiff_hessian(&energy, v).2,
        }
    }
}
