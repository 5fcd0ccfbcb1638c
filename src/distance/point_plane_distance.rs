//! Squared distance between a point and a plane in 3D, the plane given by a triangle or by
//! an origin and a normal.

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

use super::point_line_distance::{add_point_line_gradient, add_point_line_hessian, point_line_distance};
use super::point_point_distance::point_point_distance;
use super::stencil::{add_relative_gradient_blocks, add_relative_hessian_blocks, impl_stencil_energy};
use crate::scalar::{Scalar, re};

/// Squared distance between the point `p` and the plane of the triangle `(t0, t1, t2)`:
/// $d = (n \cdot (p - t_0))^2 / \lVert n \rVert^2$ with $n = (t_1 - t_0) \times (t_2 - t_0)$.
///
/// Collinear or coincident vertices (`n == 0`) span no plane; the distance is then the
/// point-line distance to the line through the triangle's longest edge (point-point when
/// all three vertices coincide), which for the constant map that turns line-line distance
/// into point-plane distance is the distance between the parallel lines.
#[inline(always)]
pub fn point_plane_distance<D: Scalar>(
    p: &SVector<D, 3>,
    t0: &SVector<D, 3>,
    t1: &SVector<D, 3>,
    t2: &SVector<D, 3>,
) -> D {
    let normal = (t1 - t0).cross(&(t2 - t0));
    let normal_squared = normal.dot(&normal);
    if re(normal_squared) == 0.0 {
        let [a, b] = longest_edge(&[t0.map(re), t1.map(re), t2.map(re)]);
        let t = [t0, t1, t2];
        return point_line_distance(p, t[a], t[b]);
    }
    let s = normal.dot(&(p - t0));
    s * s / normal_squared
}

/// Gradient of [`point_plane_distance`] with respect to `(p, t0, t1, t2)`.
#[inline(always)]
pub fn point_plane_distance_gradient(
    p: &Vector3<f64>,
    t0: &Vector3<f64>,
    t1: &Vector3<f64>,
    t2: &Vector3<f64>,
) -> SVector<f64, 12> {
    let mut gradient = SVector::zeros();
    add_point_plane_gradient(&mut gradient, p, t0, t1, t2, [0, 1, 2, 3]);
    gradient
}

/// Hessian of [`point_plane_distance`] with respect to `(p, t0, t1, t2)`.
pub fn point_plane_distance_hessian(
    p: &Vector3<f64>,
    t0: &Vector3<f64>,
    t1: &Vector3<f64>,
    t2: &Vector3<f64>,
) -> SMatrix<f64, 12, 12> {
    let mut hessian = SMatrix::zeros();
    add_point_plane_hessian(&mut hessian, p, t0, t1, t2, [0, 1, 2, 3]);
    hessian
}

/// The two vertex indices of the longest edge of a triangle (the first on ties).
fn longest_edge(t: &[Vector3<f64>; 3]) -> [usize; 2] {
    let edges = [[0, 1], [1, 2], [2, 0]];
    let length = |[a, b]: [usize; 2]| (t[b] - t[a]).norm_squared();
    let mut best = edges[0];
    for edge in &edges[1..] {
        if length(*edge) > length(best) {
            best = *edge;
        }
    }
    best
}

// Derivatives in the difference coordinates w = p - t0, a = t1 - t0, b = t2 - t0:
// n = a × b, s = n·w (the triple product det[w, a, b]), m = |n|², d = s²/m.
//   ∇s = (a × b, b × w, w × a),          ∇m = (0, 2 b × n, 2 n × a),
//   ∇d = (2s/m) ∇s - (s²/m²) ∇m,
//   ∇²d = (2/m) u uᵀ + (2s/m) ∇²s - (s²/m²) ∇²m   with u = ∇s - (s/m) ∇m,
// where ∇²s has blocks wa = -[b]×, wb = [a]×, ab = -[w]× (zero diagonal) and ∇²m has
// aa = 2(|b|² I - b bᵀ), bb = 2(|a|² I - a aᵀ), ab = 2(2 a bᵀ - (a·b) I - b aᵀ).

/// Adds the point-plane gradient at stencil vertices `vertices = [p, t0, t1, t2]`.
#[inline(always)]
pub(crate) fn add_point_plane_gradient<const N: usize>(
    out: &mut SVector<f64, N>,
    p: &Vector3<f64>,
    t0: &Vector3<f64>,
    t1: &Vector3<f64>,
    t2: &Vector3<f64>,
    vertices: [usize; 4],
) {
    let (w, a, b) = (p - t0, t1 - t0, t2 - t0);
    let n = a.cross(&b);
    let m = n.dot(&n);
    if m == 0.0 {
        let [i, j] = longest_edge(&[*t0, *t1, *t2]);
        let t = [t0, t1, t2];
        return add_point_line_gradient(out, p, t[i], t[j], [vertices[0], vertices[i + 1], vertices[j + 1]]);
    }
    let s = n.dot(&w);
    let (c_s, c_m) = (2.0 * s / m, s * s / (m * m));
    let blocks = [c_s * n, c_s * b.cross(&w) - 2.0 * c_m * b.cross(&n), c_s * w.cross(&a) - 2.0 * c_m * n.cross(&a)];
    add_relative_gradient_blocks(out, &blocks, vertices[1], &[vertices[0], vertices[2], vertices[3]]);
}

/// Adds the point-plane Hessian at stencil vertices `vertices = [p, t0, t1, t2]`.
pub(crate) fn add_point_plane_hessian<const N: usize>(
    out: &mut SMatrix<f64, N, N>,
    p: &Vector3<f64>,
    t0: &Vector3<f64>,
    t1: &Vector3<f64>,
    t2: &Vector3<f64>,
    vertices: [usize; 4],
) {
    let (w, a, b) = (p - t0, t1 - t0, t2 - t0);
    let n = a.cross(&b);
    let m = n.dot(&n);
    if m == 0.0 {
        let [i, j] = longest_edge(&[*t0, *t1, *t2]);
        let t = [t0, t1, t2];
        return add_point_line_hessian(out, p, t[i], t[j], [vertices[0], vertices[i + 1], vertices[j + 1]]);
    }
    let s = n.dot(&w);
    let ratio = s / m;
    let u = [n, b.cross(&w) - 2.0 * ratio * b.cross(&n), w.cross(&a) - 2.0 * ratio * n.cross(&a)];
    let (c_u, c_s, c_m) = (2.0 / m, 2.0 * ratio, ratio * ratio);

    let ab = a.dot(&b);
    let identity = Matrix3::identity();
    let hm_aa = 2.0 * (identity * b.norm_squared() - b * b.transpose());
    let hm_bb = 2.0 * (identity * a.norm_squared() - a * a.transpose());
    let hm_ab = 2.0 * (2.0 * a * b.transpose() - identity * ab - b * a.transpose());
    let hs_wa = -b.cross_matrix();
    let hs_wb = a.cross_matrix();
    let hs_ab = -w.cross_matrix();

    let uu = |i: usize, j: usize| c_u * u[i] * u[j].transpose();
    let h_ww = uu(0, 0);
    let h_wa = uu(0, 1) + c_s * hs_wa;
    let h_wb = uu(0, 2) + c_s * hs_wb;
    let h_aa = uu(1, 1) - c_m * hm_aa;
    let h_ab = uu(1, 2) + c_s * hs_ab - c_m * hm_ab;
    let h_bb = uu(2, 2) - c_m * hm_bb;
    let blocks = [[h_ww, h_wa, h_wb], [h_wa.transpose(), h_aa, h_ab], [h_wb.transpose(), h_ab.transpose(), h_bb]];
    add_relative_hessian_blocks(out, &blocks, vertices[1], &[vertices[0], vertices[2], vertices[3]]);
}

/// Squared distance between the point `p` and the plane through `origin` with normal
/// `normal` (any nonzero length): $d = (n \cdot (p - o))^2 / \lVert n \rVert^2$ with
/// $n$ = `normal`, $o$ = `origin`.
///
/// A zero normal spans no plane; the distance is then the point-point distance to `origin`.
pub fn point_plane_distance_from_normal<D: Scalar>(
    p: &SVector<D, 3>,
    origin: &SVector<D, 3>,
    normal: &SVector<D, 3>,
) -> D {
    let normal_squared = normal.dot(normal);
    if re(normal_squared) == 0.0 {
        return point_point_distance(p, origin);
    }
    let s = normal.dot(&(p - origin));
    s * s / normal_squared
}

/// Gradient of [`point_plane_distance_from_normal`] with respect to `p` only (the plane is
/// fixed), as in IPC Toolkit: $2 (n \cdot (p - o)) n / \lVert n \rVert^2$.
#[inline(always)]
pub fn point_plane_distance_from_normal_gradient(
    p: &Vector3<f64>,
    origin: &Vector3<f64>,
    normal: &Vector3<f64>,
) -> Vector3<f64> {
    let normal_squared = normal.norm_squared();
    if normal_squared == 0.0 {
        return 2.0 * (p - origin);
    }
    (2.0 * normal.dot(&(p - origin)) / normal_squared) * normal
}

/// Hessian of [`point_plane_distance_from_normal`] with respect to `p` only:
/// $2 n n^\top / \lVert n \rVert^2$.
pub fn point_plane_distance_from_normal_hessian(
    _p: &Vector3<f64>,
    _origin: &Vector3<f64>,
    normal: &Vector3<f64>,
) -> Matrix3<f64> {
    let normal_squared = normal.norm_squared();
    if normal_squared == 0.0 {
        return Matrix3::identity() * 2.0;
    }
    (2.0 / normal_squared) * normal * normal.transpose()
}

/// The squared point-plane distance as an energy of the stencil `(p, t0, t1, t2)`:
/// $d = (n \cdot (p - t_0))^2 / \lVert n \rVert^2$, $n = (t_1 - t_0) \times (t_2 - t_0)$.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PointPlaneDistance;

impl_stencil_energy!(
    PointPlaneDistance,
    dim = 3,
    n = 12,
    vertices = [0, 1, 2, 3],
    point_plane_distance,
    point_plane_distance_gradient,
    point_plane_distance_hessian
);

/// The squared distance of the point `p` (the 3 unknowns) to a fixed plane through
/// `origin` with normal `normal`: $d = (n \cdot (p - o))^2 / \lVert n \rVert^2$.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PointPlaneDistanceFromNormal {
    /// A point of the plane.
    pub origin: Vector3<f64>,
    /// The plane's normal, of any nonzero length.
    pub normal: Vector3<f64>,
}

impl crate::scalar::Energy<3> for PointPlaneDistanceFromNormal {
    fn value<D: Scalar>(&self, p: &SVector<D, 3>) -> D {
        let lift = |v: &Vector3<f64>| v.map(D::from);
        point_plane_distance_from_normal(p, &lift(&self.origin), &lift(&self.normal))
    }
}

impl crate::scalar::Handwritten<3> for PointPlaneDistanceFromNormal {
    fn gradient(&self, p: &Vector3<f64>) -> Vector3<f64> {
        point_plane_distance_from_normal_gradient(p, &self.origin, &self.normal)
    }

    fn hessian(&self, p: &Vector3<f64>) -> Matrix3<f64> {
        point_plane_distance_from_normal_hessian(p, &self.origin, &self.normal)
    }
}
