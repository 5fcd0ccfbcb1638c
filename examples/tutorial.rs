//! The diffipc tutorial: a collision mesh from a real scan, squared distances with their
//! types, a barrier on top, and every derivative computed twice (handwritten and autodiff).
//!
//! `cargo run --release --example tutorial [path/to/mesh.ply]`

use diffipc::barrier::{Barrier, ClampedLogBarrier};
use diffipc::broad_phase::BroadPhaseMethod;
use diffipc::collisions::Collisions;
use diffipc::distance::{
    PointTriangleDistanceType, point_triangle_distance, point_triangle_distance_gradient,
    point_triangle_distance_hessian, point_triangle_distance_type,
};
use diffipc::linalg::PSDProjectionMethod;
use diffipc::mesh::{CollisionMesh, edges, io::read_mesh, world_bbox_diagonal_length};
use diffipc::potentials::BarrierPotential;
use diffipc::scalar::Derivatives;
use diffipc::scalar::{Energy, Scalar, autodiff_hessian};
use diffipc::verify::relative_error;
use nalgebra::{SMatrix, SVector, Vector3};

/// The barrier of the point-triangle distance, written once for every scalar:
/// $E(x) = b(d(p, t_0, t_1, t_2), \hat d)$ with `x = (p, t0, t1, t2)` row-flattened.
struct PointTriangleBarrier {
    dhat: f64,
}

impl Energy<12> for PointTriangleBarrier {
    fn value<D: Scalar>(&self, x: &SVector<D, 12>) -> D {
        let v = |i: usize| SVector::<D, 3>::from_fn(|k, _| x[3 * i + k]);
        let d = point_triangle_distance(&v(0), &v(1), &v(2), &v(3), PointTriangleDistanceType::AUTO);
        ClampedLogBarrier.value(d, self.dhat)
    }
}

/// The same derivatives by the chain rule from the handwritten kernels:
/// $\nabla E = b'(d) \nabla d$, $\nabla^2 E = b''(d) \nabla d \nabla d^\top + b'(d) \nabla^2 d$.
fn chain_rule(x: &SVector<f64, 12>, dhat: f64) -> (SVector<f64, 12>, SMatrix<f64, 12, 12>) {
    let v = |i: usize| Vector3::new(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
    let (p, t0, t1, t2) = (v(0), v(1), v(2), v(3));
    let dtype = PointTriangleDistanceType::AUTO;
    let d = point_triangle_distance(&p, &t0, &t1, &t2, dtype);
    let grad_d = point_triangle_distance_gradient(&p, &t0, &t1, &t2, dtype);
    let hess_d = point_triangle_distance_hessian(&p, &t0, &t1, &t2, dtype);
    let (b1, b2) = (ClampedLogBarrier.first_derivative(d, dhat), ClampedLogBarrier.second_derivative(d, dhat));
    (grad_d * b1, grad_d * grad_d.transpose() * b2 + hess_d * b1)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/data/meshes/bunny.ply").to_owned());
    let surface = read_mesh(&path)?;
    let mesh = CollisionMesh::new(surface.vertices.clone(), 3, edges(&surface.faces), surface.faces.clone())?;
    println!(
        "{path}: {} vertices, {} edges, {} faces, bbox diagonal {:.4}",
        mesh.num_vertices(),
        mesh.num_edges(),
        mesh.num_faces(),
        world_bbox_diagonal_length(mesh.rest_positions(), 3)?
    );

    // Squash the bunny to 1% of its height, as IPC Toolkit's tutorial does, and look at the
    // closest face of vertex 0 among the faces that do not contain it.
    let mut vertices = mesh.rest_positions().to_vec();
    vertices.iter_mut().skip(1).step_by(3).for_each(|y| *y *= 0.01);
    let point = |i: usize| Vector3::new(vertices[3 * i], vertices[3 * i + 1], vertices[3 * i + 2]);
    let p = point(0);
    let (face, d) = mesh
        .faces()
        .iter()
        .filter(|f| !f.contains(&0))
        .map(|f| {
            (*f, point_triangle_distance(&p, &point(f[0]), &point(f[1]), &point(f[2]), PointTriangleDistanceType::AUTO))
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .ok_or("the mesh has no face")?;
    let [t0, t1, t2] = face.map(point);
    let dtype = point_triangle_distance_type(&p, &t0, &t1, &t2);
    println!("vertex 0 is closest to face {face:?}: squared distance {d:.3e}, type {dtype:?}");

    // A barrier whose activation distance puts this pair in contact, differentiated twice.
    let dhat = 4.0 * d;
    let energy = PointTriangleBarrier { dhat };
    let x = SVector::<f64, 12>::from_iterator([p, t0, t1, t2].iter().flat_map(|v| v.iter().copied()));
    let (value, g_ad, h_ad) = autodiff_hessian(&energy, &x);
    let (g_hw, h_hw) = chain_rule(&x, dhat);
    let (eg, eh) = (relative_error(&g_hw, &g_ad, 1e-300), relative_error(&h_hw, &h_ad, 1e-300));
    println!("barrier b(d, dhat = {dhat:.3e}) = {value:.6e}");
    println!("handwritten vs autodiff: gradient {eg:.2e}, Hessian {eh:.2e} (relative, infinity norm)");
    if eg > 1e-8 || eh > 1e-8 {
        return Err("handwritten and autodiff derivatives disagree".into());
    }

    // IPC Toolkit's tutorial: the collision set of the squashed bunny at dhat = 1e-3 and the
    // barrier potential over it, assembled by both derivative paths.
    let dhat = 1e-3;
    let start = std::time::Instant::now();
    let collisions = Collisions::build(&mesh, &vertices, dhat, 0.0, BroadPhaseMethod::HashGrid)?;
    let build_time = start.elapsed();
    println!(
        "collisions at dhat {dhat}: {} vertex-vertex, {} edge-vertex, {} edge-edge, {} face-vertex ({:.1} ms)",
        collisions.vv().len(),
        collisions.ev().len(),
        collisions.ee().len(),
        collisions.fv().len(),
        build_time.as_secs_f64() * 1e3
    );
    let handwritten = BarrierPotential::new(dhat)?;
    let autodiff = handwritten.with_derivatives(Derivatives::Autodiff);
    let value = handwritten.value(&collisions, &mesh, &vertices)?;
    let mut norms = Vec::new();
    for (name, potential) in [("handwritten", handwritten), ("autodiff", autodiff)] {
        let start = std::time::Instant::now();
        let gradient = potential.gradient(&collisions, &mesh, &vertices)?;
        let hessian = potential.hessian(&collisions, &mesh, &vertices, PSDProjectionMethod::Clamp)?;
        let norm = gradient.iter().map(|g| g * g).sum::<f64>().sqrt();
        let frobenius = hessian.val().iter().map(|h| h * h).sum::<f64>().sqrt();
        println!(
            "  {name:11}: |grad B| = {norm:.12e}, |hess B|_F = {frobenius:.12e}, {} nonzeros ({:.1} ms)",
            hessian.compute_nnz(),
            start.elapsed().as_secs_f64() * 1e3
        );
        norms.push(norm);
    }
    let worst = (norms[0] - norms[1]).abs() / norms[0];
    println!("barrier potential B = {value:.12e}; gradient norms of the two paths differ by {worst:.1e} relative");
    if worst > 1e-10 {
        return Err("the handwritten and autodiff potentials disagree".into());
    }
    Ok(())
}
