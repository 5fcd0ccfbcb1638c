//! Per-stencil plumbing shared by the distance kernels: reading vertices out of a
//! row-flattened stencil and adding per-vertex derivative blocks into a flattened gradient
//! or Hessian.
//!
//! A kernel writes its derivatives as blocks over the vertices it touches; the caller says
//! which stencil vertices those are, so one kernel serves every stencil it appears in
//! (point-edge inside point-triangle, for instance).

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

use crate::scalar::Scalar;

/// Vertex `i` of a row-flattened stencil `x = (x0, y0, z0, x1, ...)`.
#[inline(always)]
pub(crate) fn vertex<D: Scalar, const DIM: usize, const N: usize>(x: &SVector<D, N>, i: usize) -> SVector<D, DIM> {
    x.fixed_rows::<DIM>(i * DIM).into_owned()
}

/// `out[vertices[k]] += blocks[k]`.
#[inline(always)]
pub(crate) fn add_gradient_blocks<const DIM: usize, const K: usize, const N: usize>(
    out: &mut SVector<f64, N>,
    blocks: &[SVector<f64, DIM>; K],
    vertices: &[usize; K],
) {
    for (block, &v) in blocks.iter().zip(vertices) {
        for c in 0..DIM {
            out[v * DIM + c] += block[c];
        }
    }
}

/// `out[vertices[k], vertices[l]] += blocks[k][l]`.
#[inline(always)]
pub(crate) fn add_hessian_blocks<const DIM: usize, const K: usize, const N: usize>(
    out: &mut SMatrix<f64, N, N>,
    blocks: &[[SMatrix<f64, DIM, DIM>; K]; K],
    vertices: &[usize; K],
) {
    for (row, &vk) in blocks.iter().zip(vertices) {
        for (block, &vl) in row.iter().zip(vertices) {
            for j in 0..DIM {
                for i in 0..DIM {
                    out[(vk * DIM + i, vl * DIM + j)] += block[(i, j)];
                }
            }
        }
    }
}

/// Adds a gradient given in difference coordinates `y_k = x[vertices[k]] - x[origin]`.
///
/// By the chain rule the block of `vertices[k]` gets `g_k` and the origin gets `-Σ_k g_k`.
#[inline(always)]
pub(crate) fn add_relative_gradient_blocks<const DIM: usize, const K: usize, const N: usize>(
    out: &mut SVector<f64, N>,
    blocks: &[SVector<f64, DIM>; K],
    origin: usize,
    vertices: &[usize; K],
) {
    for (block, &v) in blocks.iter().zip(vertices) {
        for c in 0..DIM {
            out[v * DIM + c] += block[c];
            out[origin * DIM + c] -= block[c];
        }
    }
}

/// Adds a Hessian given in difference coordinates `y_k = x[vertices[k]] - x[origin]`.
///
/// With `y = L x`, the Hessian over `x` is `Lᵀ H L`: block `H_kl` lands at `(v_k, v_l)`, the
/// origin's row gets `-Σ_k H_kl`, its column the transpose, and `(o, o)` gets `Σ_kl H_kl`.
#[inline(always)]
pub(crate) fn add_relative_hessian_blocks<const DIM: usize, const K: usize, const N: usize>(
    out: &mut SMatrix<f64, N, N>,
    blocks: &[[SMatrix<f64, DIM, DIM>; K]; K],
    origin: usize,
    vertices: &[usize; K],
) {
    let mut column_sums = [SMatrix::<f64, DIM, DIM>::zeros(); K];
    for row in blocks {
        for (sum, block) in column_sums.iter_mut().zip(row) {
            *sum += block;
        }
    }
    let total: SMatrix<f64, DIM, DIM> = column_sums.iter().sum();
    let mut add = |r: usize, c: usize, block: &SMatrix<f64, DIM, DIM>, sign: f64| {
        for j in 0..DIM {
            for i in 0..DIM {
                out[(r * DIM + i, c * DIM + j)] += sign * block[(i, j)];
            }
        }
    };
    for (row, &vk) in blocks.iter().zip(vertices) {
        for (block, &vl) in row.iter().zip(vertices) {
            add(vk, vl, block, 1.0);
        }
    }
    for (sum, &v) in column_sums.iter().zip(vertices) {
        add(origin, v, sum, -1.0);
        add(v, origin, &sum.transpose(), -1.0);
    }
    add(origin, origin, &total, 1.0);
}

/// Implements [`Energy`](crate::scalar::Energy) and [`Handwritten`](crate::scalar::Handwritten)
/// for a distance struct by splitting the row-flattened stencil into its vertices and calling
/// the kernel's value, gradient and Hessian functions, passing the listed fields after them.
macro_rules! impl_stencil_energy {
    (
        $ty:ty, dim = $dim:literal, n = $n:literal, vertices = [$($i:literal),+],
        $value:ident, $gradient:ident, $hessian:ident $(, self.$field:ident)*
    ) => {
        impl $crate::scalar::Energy<$n> for $ty {
            fn value<D: $crate::scalar::Scalar>(&self, x: &nalgebra::SVector<D, $n>) -> D {
                $value($(&$crate::distance::stencil::vertex::<D, $dim, $n>(x, $i)),+ $(, self.$field)*)
            }
        }

        impl $crate::scalar::Handwritten<$n> for $ty {
            fn gradient(&self, x: &nalgebra::SVector<f64, $n>) -> nalgebra::SVector<f64, $n> {
                $gradient($(&$crate::distance::stencil::vertex::<f64, $dim, $n>(x, $i)),+ $(, self.$field)*)
            }

            fn hessian(
                &self,
                x: &nalgebra::SVector<f64, $n>,
            ) -> nalgebra::SMatrix<f64, $n, $n> {
                $hessian($(&$crate::distance::stencil::vertex::<f64, $dim, $n>(x, $i)),+ $(, self.$field)*)
            }
        }
    };
}

pub(crate) use impl_stencil_energy;

/// The cross-product matrix $[c]_\times$, with $[c]_\times y = c \times y$.
pub(crate) fn matrix_cross(c: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -c.z, c.y, c.z, 0.0, -c.x, -c.y, c.x, 0.0)
}

/// The 12-dof Hessian of $f(u, v)$ with $u = e_{a1} - e_{a0}$, $v = e_{b1} - e_{b0}$, given
/// its blocks $\partial_{uu} f$, $\partial_{uv} f$ (rows u, columns v) and $\partial_{vv} f$.
pub(crate) fn edge_edge_split(h_uu: &Matrix3<f64>, h_uv: &Matrix3<f64>, h_vv: &Matrix3<f64>) -> SMatrix<f64, 12, 12> {
    // Vertex k enters u (k < 2) or v (k >= 2) with sign -1 (first vertex) or +1 (second).
    let sign = [-1.0, 1.0, -1.0, 1.0];
    let h_vu = h_uv.transpose();
    let mut h = SMatrix::<f64, 12, 12>::zeros();
    for i in 0..4 {
        for j in 0..4 {
            let block = match (i < 2, j < 2) {
                (true, true) => h_uu,
                (true, false) => h_uv,
                (false, true) => &h_vu,
                (false, false) => h_vv,
            };
            h.fixed_view_mut::<3, 3>(3 * i, 3 * j).copy_from(&(sign[i] * sign[j] * block));
        }
    }
    h
}
