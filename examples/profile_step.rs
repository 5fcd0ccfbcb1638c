use diffipc::linalg::PSDProjectionMethod;
use diffipc::sim::{ElasticPotential, Material, TetMesh};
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
fn main() -> diffipc::Result<()> {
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
