//! Where a simulator step's time goes.
//!
//! `cargo run --release --example profile_step -- [kernels | cube | bunny] [steps]`:
//! `kernels` times the pieces of a step on a cube of resolution 8 one by one; `cube` and
//! `bunny` run the Python simulator benchmark's scenes (python/benchmarks/sim.py: cube of
//! resolution 8 or the bunny voxelized at 12, dropped 5 mm onto the ground, Neo-Hookean
//! E = 1e5, nu = 0.4, density 1000, dt 0.01, dhat 1e-3, mu 0.2) for `steps` steps (15 by
//! default) and print the median time per step, Newton iterations and a checksum of the final
//! positions; with `PROFILE_DUMP=file` the final positions are written there (one `{:e}` per
//! line, round-trip exact) to compare two builds.

use diffipc::linalg::PSDProjectionMethod;
use diffipc::sim::{ElasticPotential, Material, Simulator, SolverOptions, TetMesh};
use std::time::Instant;
fn t<T>(name: &str, f: impl Fn() -> T) -> T {
    let r = f();
    let s = Instant::now();
    for _ in 0..5 {
        std::hint::black_box(f());
    }
    println!("{name}: {:.2} ms", s.elapsed().as_secs_f64() * 200.0);
    r
}
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let steps: usize = args.get(2).map(|s| s.parse()).transpose()?.unwrap_or(15);
    match args.get(1).map(String::as_str).unwrap_or("kernels") {
        "kernels" => Ok(kernels()?),
        scene @ ("cube" | "bunny") => simulate(scene, steps),
        other => Err(format!("unknown mode {other}: kernels, cube or bunny").into()),
    }
}

fn simulate(scene: &str, steps: usize) -> Result<(), Box<dyn std::error::Error>> {
    let mesh = if scene == "cube" {
        TetMesh::cube(8, 0.1)?
    } else {
        let surface =
            diffipc::mesh::io::read_mesh(concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/data/meshes/bunny.ply"))?;
        TetMesh::from_surface(&surface.vertices, &surface.faces, 12)?
    };
    let ground = mesh.rest_positions().iter().skip(1).step_by(3).fold(f64::INFINITY, |m, &y| m.min(y)) - 0.005;
    let options = SolverOptions { friction_mu: 0.2, ..SolverOptions::default() };
    let elasticity = ElasticPotential::new(&Material::neo_hookean(1e5, 0.4)?);
    let mut sim = Simulator::new(mesh, elasticity, 1000.0, options)?.with_ground(ground)?;
    let mut times = Vec::new();
    let mut newton = 0;
    for _ in 0..steps {
        let d = sim.step()?;
        times.push(d.seconds * 1e3);
        newton += d.newton_iterations;
    }
    let total: f64 = times.iter().sum();
    times.sort_by(f64::total_cmp);
    let checksum: f64 = sim.positions().iter().enumerate().map(|(i, x)| x * (1.0 + (i % 7) as f64)).sum();
    println!(
        "{scene}: {} vertices, median {:.2} ms/step (mean {:.2}), {:.2} Newton iterations/step, checksum {checksum:.17e}",
        sim.mesh().num_vertices(),
        times[times.len() / 2],
        total / steps as f64,
        newton as f64 / steps as f64
    );
    if let Ok(path) = std::env::var("PROFILE_DUMP") {
        let text: String = sim.positions().iter().map(|x| format!("{x:e}\n")).collect();
        std::fs::write(path, text)?;
    }
    Ok(())
}

fn kernels() -> diffipc::Result<()> {
    let mesh = TetMesh::cube(8, 0.1)?;
    let el = ElasticPotential::new(&Material::neo_hookean(1e5, 0.4)?);
    let x0 = mesh.rest_positions().to_vec();
    t("elastic hessian clamp at rest", || el.hessian(&mesh, &x0, PSDProjectionMethod::Clamp).unwrap());
    let mut x = mesh.rest_positions().to_vec();
    x.iter_mut().enumerate().for_each(|(i, v)| *v *= 1.0 + 0.01 * ((i * 7 % 13) as f64 / 13.0));
    t("elastic value", || el.value(&mesh, &x).unwrap());
    t("elastic gradient", || el.gradient(&mesh, &x).unwrap());
    t("elastic hessian none", || el.hessian(&mesh, &x, PSDProjectionMethod::None).unwrap());
    let h = t("elastic hessian clamp", || el.hessian(&mesh, &x, PSDProjectionMethod::Clamp).unwrap());
    let n = h.nrows();
    let mut trip: Vec<faer::sparse::Triplet<usize, usize, f64>> =
        (0..n).map(|k| faer::sparse::Triplet::new(k, k, 1e-3)).collect();
    t("triplets->csc", || faer::sparse::SparseColMat::try_new_from_triplets(n, n, &trip).unwrap());
    let other = faer::sparse::SparseColMat::try_new_from_triplets(n, n, &trip).unwrap();
    let sum = t("add", || faer::sparse::ops::add(h.as_ref(), other.as_ref()).unwrap());
    use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
    let sym = t("symbolic llt", || SymbolicLlt::try_new(sum.symbolic(), faer::Side::Lower).unwrap());
    let llt = t("numeric llt", || Llt::try_new_with_symbolic(sym.clone(), sum.as_ref(), faer::Side::Lower).unwrap());
    faer::set_global_parallelism(faer::Par::Seq);
    t("numeric llt seq", || Llt::try_new_with_symbolic(sym.clone(), sum.as_ref(), faer::Side::Lower).unwrap());
    use faer::linalg::solvers::Solve;
    t("solve", || {
        let mut b = faer::Mat::<f64>::from_fn(n, 1, |i, _| i as f64);
        llt.solve_in_place(b.as_mut());
        b
    });
    let cm = mesh.collision_mesh()?;
    let xc = cm.vertices(&x)?;
    t("collisions build", || diffipc::collisions::Collisions::build(&cm, &xc, 1e-3, 0.0, Default::default()).unwrap());
    t("has_intersections", || diffipc::intersections::has_intersections(&cm, &xc, Default::default()).unwrap());
    let x1: Vec<f64> = xc.iter().map(|v| v * 1.001).collect();
    t("ccd", || {
        diffipc::ccd::compute_collision_free_stepsize_assuming_intersection_free(
            &cm,
            &xc,
            &x1,
            Default::default(),
            0.0,
            &diffipc::ccd::TightInclusionCcd::default(),
        )
        .unwrap()
    });
    trip.clear();
    Ok(())
}
