//! A potential given by one energy per collision, and its sums over a collision set.

use faer::sparse::SparseColMat;
use nalgebra::{SMatrix, SVector};

use super::assembly::{GradientSum, HessianAssembly, HessianPattern, ValueSum};
use crate::collisions::{
    CollisionStencil, Collisions, EdgeEdgeCollision, EdgeVertexCollision, FaceVertexCollision, PlaneVertexCollision,
    Stencil, VertexVertexCollision,
};
use crate::error::{Error, Result};
use crate::linalg::PSDProjectionMethod;

/// The energy of one collision as a function of its stencil positions `x`, with its
/// gradient and Hessian over the stencil.
pub trait LocalPotential: Sync {
    /// The energy of `collision` at `x`.
    fn local_value<const N: usize, C: CollisionStencil<N>>(&self, collision: &C, x: &SVector<f64, N>) -> f64;
    /// Its gradient with respect to `x`.
    fn local_gradient<const N: usize, C: CollisionStencil<N>>(
        &self,
        collision: &C,
        x: &SVector<f64, N>,
    ) -> SVector<f64, N>;
    /// Whether every local energy is unchanged when all its stencil's points are translated
    /// together (true of barriers of distances): lets the PSD projection of the local
    /// Hessians work in the smaller basis orthogonal to translations. False by default.
    fn is_translation_invariant(&self) -> bool {
        false
    }
    /// Its Hessian with respect to `x`.
    fn local_hessian<const N: usize, C: CollisionStencil<N>>(
        &self,
        collision: &C,
        x: &SVector<f64, N>,
    ) -> SMatrix<f64, N, N>;
}

/// Calls `$body` once per collision list with `$list` bound to it and `$n` to its stencil
/// size, for the dimension of the set.
macro_rules! for_each_list {
    ($collisions:expr, |$list:ident, $n:ident| $body:block) => {{
        let collisions: &Collisions = $collisions;
        if collisions.dim() == 2 {
            {
                const $n: usize = 4;
                let $list: &[VertexVertexCollision] = collisions.vv();
                $body
            }
            {
                const $n: usize = 6;
                let $list: &[EdgeVertexCollision] = collisions.ev();
                $body
            }
            {
                const $n: usize = 2;
                let $list: &[PlaneVertexCollision] = collisions.pv();
                $body
            }
        } else {
            {
                const $n: usize = 6;
                let $list: &[VertexVertexCollision] = collisions.vv();
                $body
            }
            {
                const $n: usize = 9;
                let $list: &[EdgeVertexCollision] = collisions.ev();
                $body
            }
            {
                const $n: usize = 12;
                let $list: &[EdgeEdgeCollision] = collisions.ee();
                $body
            }
            {
                const $n: usize = 12;
                let $list: &[FaceVertexCollision] = collisions.fv();
                $body
            }
            {
                const $n: usize = 3;
                let $list: &[PlaneVertexCollision] = collisions.pv();
                $body
            }
        }
    }};
}

fn check_ndof(collisions: &Collisions, vertices: &[f64]) -> Result<usize> {
    let ndof = vertices.len();
    if collisions.dim() != 0 && !ndof.is_multiple_of(collisions.dim()) {
        return Err(Error::Shape {
            name: "vertices".into(),
            expected: format!("rows of {} coordinates", collisions.dim()),
            got: format!("flat length {ndof}"),
        });
    }
    Ok(ndof)
}

/// $\sum_k$ `potential.local_value` over every collision of `collisions` at `vertices`
/// (flat row-major positions of the mesh the set was built for; validate them first).
pub fn collision_set_value<P: LocalPotential>(potential: &P, collisions: &Collisions, vertices: &[f64]) -> Result<f64> {
    check_ndof(collisions, vertices)?;
    let mut sum = ValueSum::new();
    for_each_list!(collisions, |list, N| {
        sum.add::<N, _>(list, vertices, |c, x| potential.local_value(c, x));
    });
    Ok(sum.total())
}

/// The gradient of [`collision_set_value`]: a dense vector as long as `vertices`.
pub fn collision_set_gradient<P: LocalPotential>(
    potential: &P,
    collisions: &Collisions,
    vertices: &[f64],
) -> Result<Vec<f64>> {
    let ndof = check_ndof(collisions, vertices)?;
    let mut gradient = vec![0.0; ndof];
    let mut sum = GradientSum::new();
    for_each_list!(collisions, |list, N| {
        sum.add::<N, _>(list, vertices, |c, x| potential.local_gradient(c, x));
    });
    sum.add_to(&mut gradient);
    Ok(gradient)
}

/// The Hessian of [`collision_set_value`] as a sparse `ndof x ndof` matrix, each local
/// Hessian projected by `psd` before assembly.
pub fn collision_set_hessian<P: LocalPotential>(
    potential: &P,
    collisions: &Collisions,
    vertices: &[f64],
    psd: PSDProjectionMethod,
) -> Result<SparseColMat<usize, f64>> {
    let ndof = check_ndof(collisions, vertices)?;
    if collisions.dim() == 0 {
        return Ok(SparseColMat::try_new_from_triplets(ndof, ndof, &[]).expect("an empty matrix forms"));
    }
    let mut stencils: Vec<&[usize]> = Vec::with_capacity(collisions.len());
    for_each_list!(collisions, |list, _N| {
        stencils.extend(list.iter().map(|c| c.vertex_ids()));
    });
    let mut hessian = HessianAssembly::new(HessianPattern::new(ndof / collisions.dim(), collisions.dim(), &stencils));
    for_each_list!(collisions, |list, N| {
        let local = |c: &_, x: &_| potential.local_hessian(c, x);
        if potential.is_translation_invariant() {
            hessian.add_translation_invariant_local_hessians::<N, _>(list, vertices, local, psd);
        } else {
            hessian.add_local_hessians::<N, _>(list, vertices, local, psd);
        }
    });
    Ok(hessian.into_sparse())
}
