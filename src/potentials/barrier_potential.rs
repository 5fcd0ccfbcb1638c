//! The barrier potential of a collision set.

use faer::sparse::SparseColMat;
use nalgebra::{SMatrix, SVector};

use super::local_potential::{LocalPotential, collision_set_gradient, collision_set_hessian, collision_set_value};
use crate::barrier::{Barrier, BarrierKind};
use crate::collisions::{CollisionStencil, Collisions};
use crate::error::{Error, Result, check_dhat};
use crate::linalg::PSDProjectionMethod;
use crate::mesh::CollisionMesh;
use crate::scalar::{Derivatives, Energy, Handwritten, Scalar, autodiff_gradient, autodiff_hessian};

/// The barrier potential $B(x) = \sum_k w_k m_k(x) \kappa\, b(s_k(x) - d_{min}^2, \hat s)$
/// over a collision set, with $\hat s = \hat d (\hat d + 2 d_{min})$, $\kappa$ = `stiffness`,
/// $b$ = `barrier`, $\hat d$ = `dhat`, $w_k$ the weights, $m_k$ the edge-edge mollifiers
/// (1 for other collisions), $s_k$ the squared distances and $d_{min}$ the set's thickness.
///
/// `derivatives` picks the handwritten kernels (default) or autodiff for the gradient and
/// Hessian.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BarrierPotential {
    /// The activation distance $\hat d$.
    pub dhat: f64,
    /// The barrier stiffness $\kappa$ (1 by default).
    pub stiffness: f64,
    /// The barrier function $b$.
    pub barrier: BarrierKind,
    /// Which derivatives the gradient and Hessian use.
    pub derivatives: Derivatives,
}

/// The barrier energy of one collision, $w\, m(x)\, \kappa\, b(s(x) - d_{min}^2, \hat s)$, as
/// an [`Energy`] of its stencil (`x` row-flattened), with handwritten derivatives.
#[derive(Clone, Copy, Debug)]
pub struct BarrierCollisionEnergy<'a, C> {
    /// The collision.
    pub collision: &'a C,
    /// The barrier $b$.
    pub barrier: BarrierKind,
    /// The barrier's activation $\hat s = \hat d (\hat d + 2 d_{min})$.
    pub activation: f64,
    /// $d_{min}^2$.
    pub dmin_squared: f64,
    /// $\kappa$.
    pub stiffness: f64,
}

impl BarrierPotential {
    /// The clamped log barrier potential with activation distance `dhat` and stiffness 1.
    pub fn new(dhat: f64) -> Result<Self> {
        check_dhat(dhat)?;
        Ok(Self { dhat, stiffness: 1.0, barrier: BarrierKind::default(), derivatives: Derivatives::default() })
    }

    /// This potential with stiffness `stiffness`.
    pub fn with_stiffness(self, stiffness: f64) -> Self {
        Self { stiffness, ..self }
    }

    /// This potential with barrier `barrier`.
    pub fn with_barrier(self, barrier: BarrierKind) -> Self {
        Self { barrier, ..self }
    }

    /// This potential differentiated by `derivatives`.
    pub fn with_derivatives(self, derivatives: Derivatives) -> Self {
        Self { derivatives, ..self }
    }

    /// The barrier energy of one collision of a set with thickness `dmin`.
    pub fn collision_energy<'a, C>(&self, collision: &'a C, dmin: f64) -> BarrierCollisionEnergy<'a, C> {
        BarrierCollisionEnergy {
            collision,
            barrier: self.barrier,
            activation: self.dhat * (self.dhat + 2.0 * dmin),
            dmin_squared: dmin * dmin,
            stiffness: self.stiffness,
        }
    }

    /// $B$ at `vertices` (flat row-major positions of `mesh`, the mesh `collisions` was
    /// built for).
    pub fn value(&self, collisions: &Collisions, mesh: &CollisionMesh, vertices: &[f64]) -> Result<f64> {
        let local = self.local(collisions, mesh, vertices)?;
        collision_set_value(&local, collisions, vertices)
    }

    /// $\nabla B$ at `vertices`: dense, [`CollisionMesh::ndof`] long.
    pub fn gradient(&self, collisions: &Collisions, mesh: &CollisionMesh, vertices: &[f64]) -> Result<Vec<f64>> {
        let local = self.local(collisions, mesh, vertices)?;
        collision_set_gradient(&local, collisions, vertices)
    }

    /// $\nabla^2 B$ at `vertices`, sparse `ndof x ndof`, with each collision's local Hessian
    /// projected by `psd` (none, clamp or abs) before assembly.
    pub fn hessian(
        &self,
        collisions: &Collisions,
        mesh: &CollisionMesh,
        vertices: &[f64],
        psd: PSDProjectionMethod,
    ) -> Result<SparseColMat<usize, f64>> {
        let local = self.local(collisions, mesh, vertices)?;
        collision_set_hessian(&local, collisions, vertices, psd)
    }

    fn local(&self, collisions: &Collisions, mesh: &CollisionMesh, vertices: &[f64]) -> Result<LocalBarrier> {
        check_dhat(self.dhat)?;
        if !(self.stiffness >= 0.0 && self.stiffness.is_finite()) {
            return Err(Error::OutOfRange {
                name: "stiffness".into(),
                reason: format!("must be finite and >= 0, got {}", self.stiffness),
            });
        }
        collisions.check_mesh(mesh)?;
        mesh.check_vertices("vertices", vertices)?;
        let dmin = collisions.dmin();
        Ok(LocalBarrier { potential: *self, dmin })
    }
}

/// The potential bound to a set's thickness: what assembly evaluates per collision.
struct LocalBarrier {
    potential: BarrierPotential,
    dmin: f64,
}

impl LocalPotential for LocalBarrier {
    /// Every collision's energy is a function of its squared distance (and mollifier), which
    /// depend on differences of positions only. Plane-vertex stencils (one point) are not,
    /// and are projected in full (see `project_to_psd_translation_invariant`).
    fn is_translation_invariant(&self) -> bool {
        true
    }

    // Inlined into the assembly loop, so that the gathered positions need not go through memory.
    #[inline(always)]
    fn local_value<const N: usize, C: CollisionStencil<N>>(&self, collision: &C, x: &SVector<f64, N>) -> f64 {
        self.potential.collision_energy(collision, self.dmin).value(x)
    }

    #[inline(always)]
    fn local_gradient<const N: usize, C: CollisionStencil<N>>(
        &self,
        collision: &C,
        x: &SVector<f64, N>,
    ) -> SVector<f64, N> {
        let energy = self.potential.collision_energy(collision, self.dmin);
        match self.potential.derivatives {
            Derivatives::Handwritten => energy.gradient(x),
            Derivatives::Autodiff => autodiff_gradient(&energy, x).1,
        }
    }

    fn local_hessian<const N: usize, C: CollisionStencil<N>>(
        &self,
        collision: &C,
        x: &SVector<f64, N>,
    ) -> SMatrix<f64, N, N> {
        let energy = self.potential.collision_energy(collision, self.dmin);
        match self.potential.derivatives {
            Derivatives::Handwritten => energy.hessian(x),
            Derivatives::Autodiff => autodiff_hessian(&energy, x).2,
        }
    }
}

impl<const N: usize, C: CollisionStencil<N>> Energy<N> for BarrierCollisionEnergy<'_, C> {
    #[inline(always)]
    fn value<D: Scalar>(&self, x: &SVector<D, N>) -> D {
        let b = self.barrier.value(self.collision.distance(x) - self.dmin_squared, self.activation);
        let scale = self.collision.weight() * self.stiffness;
        if self.collision.is_mollified() { self.collision.mollifier(x) * b * scale } else { b * scale }
    }
}

impl<const N: usize, C: CollisionStencil<N>> Handwritten<N> for BarrierCollisionEnergy<'_, C> {
    #[inline(always)]
    fn gradient(&self, x: &SVector<f64, N>) -> SVector<f64, N> {
        let d = self.collision.distance(x) - self.dmin_squared;
        if d >= self.activation {
            return SVector::zeros();
        }
        let scale = self.collision.weight() * self.stiffness;
        if !self.collision.is_mollified() {
            let b1 = self.barrier.first_derivative(d, self.activation);
            return (scale * b1) * self.collision.distance_gradient(x);
        }
        // Product rule on m(x) b(s(x)): m b' ∇s + b ∇m.
        let (b, b1) = self.barrier.value_and_first_derivative(d, self.activation);
        let (m, grad_m) = self.collision.mollifier_with_gradient(x);
        let barrier_part = (scale * m * b1) * self.collision.distance_gradient(x);
        match grad_m {
            Some(grad_m) => barrier_part + (scale * b) * grad_m,
            // ∇m = 0: the term is zero, unless b is infinite (then it is NaN, as computed).
            None if (scale * b).is_finite() => barrier_part,
            None => barrier_part + (scale * b) * SVector::<f64, N>::zeros(),
        }
    }

    fn hessian(&self, x: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        let d = self.collision.distance(x) - self.dmin_squared;
        if d >= self.activation {
            return SMatrix::zeros();
        }
        let scale = self.collision.weight() * self.stiffness;
        let b1 = self.barrier.first_derivative(d, self.activation);
        let b2 = self.barrier.second_derivative(d, self.activation);
        let grad_d = self.collision.distance_gradient(x);
        // ∇²b(s) = b'' ∇s ∇sᵀ + b' ∇²s.
        let barrier_hessian = b2 * grad_d * grad_d.transpose() + b1 * self.collision.distance_hessian(x);
        if !self.collision.is_mollified() {
            return scale * barrier_hessian;
        }
        // ∇²(m b) = m ∇²b + b' (∇s ∇mᵀ + ∇m ∇sᵀ) + b ∇²m.
        let b = self.barrier.value(d, self.activation);
        let m = self.collision.mollifier(x);
        let grad_m = self.collision.mollifier_gradient(x);
        let cross = grad_d * grad_m.transpose();
        scale * (m * barrier_hessian + b1 * (cross + cross.transpose()) + b * self.collision.mollifier_hessian(x))
    }
}
