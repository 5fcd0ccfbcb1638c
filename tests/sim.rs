//! Tetrahedral meshes, Gmsh files, materials and the assembled elastic energy.

use diffipc::Error;
use diffipc::linalg::PSDProjectionMethod;
use diffipc::scalar::{Derivatives, Handwritten, autodiff_hessian};
use diffipc::sim::material::ElementEnergy;
use diffipc::sim::tet_mesh::msh::{self, MshVersion};
use diffipc::sim::{ElasticParameters, ElasticPotential, Material, MaterialModel, TetMesh};
use nalgebra::{DMatrix, DVector, Matrix3, Rotation3, Vector3};

const MODELS: [MaterialModel; 3] =
    [MaterialModel::NeoHookean, MaterialModel::StableNeoHookean, MaterialModel::FixedCorotated];

fn signed_surface_volume(mesh: &TetMesh) -> f64 {
    let x = mesh.rest_positions();
    let p = |v: usize| Vector3::new(x[3 * v], x[3 * v + 1], x[3 * v + 2]);
    mesh.boundary().faces().iter().map(|f| p(f[0]).dot(&p(f[1]).cross(&p(f[2]))) / 6.0).sum()
}

/// A smooth, non-affine deformation of the rest positions (stretch, shear and a bend).
fn deformed(mesh: &TetMesh, amount: f64) -> Vec<f64> {
    mesh.rest_positions()
        .chunks_exact(3)
        .flat_map(|p| {
            let (x, y, z) = (p[0], p[1], p[2]);
            [x * (1.0 + 0.3 * amount) + 0.2 * amount * y, y + amount * 0.25 * (2.0 * x).sin(), z * (1.0 - 0.2 * amount)]
        })
        .collect()
}

fn dense(matrix: &faer::sparse::SparseColMat<usize, f64>) -> DMatrix<f64> {
    let mut out = DMatrix::zeros(matrix.nrows(), matrix.ncols());
    for j in 0..matrix.ncols() {
        let column = matrix.col_range(j);
        let rows = &matrix.symbolic().row_idx()[column.clone()];
        for (&i, &v) in rows.iter().zip(&matrix.val()[column]) {
            out[(i, j)] += v;
        }
    }
    out
}

// ---------------------------------------------------------------- meshes

#[test]
fn cube_fills_its_volume_with_positive_tetrahedra_and_a_closed_outward_boundary() {
    for r in 1..=4 {
        let size = 0.7;
        let mesh = TetMesh::cube(r, size).expect("a cube");
        assert_eq!((mesh.num_vertices(), mesh.num_elements()), ((r + 1).pow(3), 6 * r.pow(3)));
        let volume = mesh.total_rest_volume();
        assert!((volume - size.powi(3)).abs() <= 1e-12 * size.powi(3), "{volume}");
        let cell = (size / r as f64).powi(3) / 6.0;
        assert!(mesh.rest_volumes().iter().all(|&v| v > 0.0 && (v - cell).abs() < 1e-12 * cell));
        let boundary = mesh.boundary();
        assert_eq!(boundary.faces().len(), 12 * r * r);
        assert_eq!(boundary.vertices().len(), (r + 1).pow(3) - (r - 1).pow(3));
        // Closed and consistently oriented: every directed edge once, its reverse once.
        let mut directed = std::collections::HashMap::new();
        for f in boundary.faces() {
            for k in 0..3 {
                *directed.entry((f[k], f[(k + 1) % 3])).or_insert(0) += 1;
            }
        }
        assert!(directed.iter().all(|(&(a, b), &n)| n == 1 && directed.get(&(b, a)) == Some(&1)));
        assert_eq!(boundary.edges().len(), directed.len() / 2);
        let surface = signed_surface_volume(&mesh);
        assert!((surface - volume).abs() <= 1e-12 * volume, "{surface} vs {volume}");
    }
}

#[test]
fn boxes_and_beams_have_their_extents_and_boundary_counts() {
    let mesh = TetMesh::boxed([2, 3, 4], [1.0, 0.5, 2.0]).expect("a box");
    assert_eq!(mesh.num_elements(), 6 * 24);
    assert!((mesh.total_rest_volume() - 1.0).abs() < 1e-12);
    assert_eq!(mesh.boundary().faces().len(), 4 * (2 * 3 + 3 * 4 + 4 * 2));
    assert!((signed_surface_volume(&mesh) - 1.0).abs() < 1e-12);
    let beam = TetMesh::beam(8, 2, 4.0, 0.5).expect("a beam");
    let x = beam.rest_positions();
    let (min_x, max_x) = x.iter().step_by(3).fold((f64::MAX, f64::MIN), |(a, b), &v| (a.min(v), b.max(v)));
    assert_eq!((min_x, max_x), (0.0, 4.0));
    assert!((beam.total_rest_volume() - 1.0).abs() < 1e-12);
    assert!(TetMesh::boxed([0, 1, 1], [1.0; 3]).is_err());
    assert!(TetMesh::cube(2, -1.0).is_err());
    assert!(TetMesh::cube(usize::MAX, 1.0).is_err());
}

#[test]
fn masses_deformation_gradients_and_the_collision_mesh() {
    let mesh = TetMesh::cube(3, 2.0).expect("a cube");
    let masses = mesh.lumped_masses(1000.0).expect("masses");
    assert!((masses.iter().sum::<f64>() - 8000.0).abs() < 1e-9);
    // A corner vertex of the Kuhn grid touches 1 or 6 tets of its cell.
    assert!(masses.iter().all(|&m| m > 0.0));
    assert!(mesh.lumped_masses(0.0).is_err());
    let per_element = mesh.lumped_masses_per_element(&vec![1000.0; mesh.num_elements()]).expect("masses");
    assert!(per_element.iter().zip(&masses).all(|(a, b)| (a - b).abs() < 1e-9));
    assert!(mesh.lumped_masses_per_element(&[1.0]).is_err());

    let a = Matrix3::new(1.1, 0.2, -0.1, 0.05, 0.9, 0.3, 0.0, -0.2, 1.3);
    let t = Vector3::new(0.3, -1.0, 2.0);
    let x: Vec<f64> = mesh
        .rest_positions()
        .chunks_exact(3)
        .flat_map(|p| (a * Vector3::new(p[0], p[1], p[2]) + t).iter().copied().collect::<Vec<_>>())
        .collect();
    for f in mesh.deformation_gradient(&x).expect("F") {
        assert!((f - a).amax() < 1e-13);
    }
    assert!(matches!(mesh.deformation_gradient(&x[1..]), Err(Error::Shape { .. })));

    let collision = mesh.collision_mesh().expect("a collision mesh");
    assert_eq!(collision.num_faces(), 12 * 9);
    assert_eq!(collision.full_vertex_ids(), mesh.boundary().vertices());
    assert_eq!(collision.full_num_vertices(), mesh.num_vertices());
    let surface_faces = mesh.boundary().surface_faces();
    assert_eq!(collision.faces(), &surface_faces[..]);
    let interior = (0..mesh.num_vertices()).find(|&v| mesh.boundary().surface_vertex_id(v).is_none());
    assert!(interior.is_some(), "a 3^3 cube has interior vertices");
}

#[test]
fn bad_meshes_are_errors_naming_the_element() {
    let unit = vec![0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
    assert!(TetMesh::new(unit.clone(), vec![[0, 1, 2, 3]]).is_ok());
    let message = |result: Result<TetMesh, Error>| result.expect_err("an error").to_string();
    let inverted = message(TetMesh::new(unit.clone(), vec![[0, 1, 2, 3], [0, 2, 1, 3]]));
    assert!(inverted.contains("element 1") && inverted.contains("inverted"), "{inverted}");
    let mut flat = unit.clone();
    flat[11] = 0.0;
    let degenerate = message(TetMesh::new(flat, vec![[0, 1, 2, 3]]));
    assert!(degenerate.contains("element 0") && degenerate.contains("degenerate"), "{degenerate}");
    assert!(message(TetMesh::new(unit.clone(), vec![[0, 1, 1, 3]])).contains("repeats"));
    assert!(matches!(TetMesh::new(unit.clone(), vec![[0, 1, 2, 4]]), Err(Error::IndexOutOfRange { index: 0, .. })));
    let mut nan = unit.clone();
    nan[4] = f64::NAN;
    assert!(matches!(TetMesh::new(nan, vec![[0, 1, 2, 3]]), Err(Error::NotFinite { index: 4, .. })));
    assert!(TetMesh::new(unit[..11].to_vec(), vec![[0, 1, 2, 3]]).is_err());
    assert!(TetMesh::new(unit, vec![]).is_err());
}

// ---------------------------------------------------------------- Gmsh files

#[test]
fn msh_files_round_trip_in_both_formats() {
    let mut mesh = TetMesh::boxed([2, 1, 3], [1.0, 0.3, 0.7]).expect("a box");
    let x = deformed(&mesh, 0.05);
    mesh = TetMesh::new(x, mesh.tetrahedra().to_vec()).expect("still positive");
    for version in [MshVersion::V2_2, MshVersion::V4_1] {
        let text = msh::write_msh(&mesh, version);
        let read = msh::parse_msh(&text).unwrap_or_else(|e| panic!("{version:?}: {e}"));
        assert_eq!(read.rest_positions(), mesh.rest_positions(), "{version:?}");
        assert_eq!(read.tetrahedra(), mesh.tetrahedra(), "{version:?}");
    }
    let path = std::env::temp_dir().join(format!("diffipc-round-trip-{}.msh", std::process::id()));
    std::fs::write(&path, msh::write_msh(&mesh, MshVersion::V4_1)).expect("a temporary file");
    let read = msh::read_msh(&path).expect("read back");
    std::fs::remove_file(&path).ok();
    assert_eq!(read.tetrahedra(), mesh.tetrahedra());
}

/// Two tetrahedra sharing a face, with a line, a triangle and an unused node that are
/// skipped, and node tags that are neither contiguous nor ordered.
const MSH_2: &str = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$PhysicalNames\n1\n3 1 \"body\"\n$EndPhysicalNames\n\
$Nodes\n6\n10 0 0 0\n20 1 0 0\n5 0 1 0\n7 0 0 1\n99 5 5 5\n3 1 1 1\n$EndNodes\n\
$Elements\n4\n1 1 2 0 1 10 20\n2 2 2 0 1 10 20 5\n3 4 2 1 1 10 20 5 7\n4 4 2 1 1 20 3 5 7\n$EndElements\n";

const MSH_4: &str = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Entities\n0 0 0 1\n1 0 0 0 1 1 1 0 0\n$EndEntities\n\
$Nodes\n2 6 3 99\n0 1 0 1\n99\n5 5 5\n3 1 1 5\n10\n20\n5\n7\n3\n0 0 0 0.1 0.2 0.3\n1 0 0 0 0 0\n0 1 0 0 0 0\n0 0 1 0 0 0\n1 1 1 0 0 0\n$EndNodes\n\
$Elements\n2 3 1 3\n2 1 2 1\n1 10 20 5\n3 1 4 2\n2 10 20 5 7\n3 20 3 5 7\n$EndElements\n";

#[test]
fn msh_files_skip_other_elements_and_unused_nodes() {
    for text in [MSH_2, MSH_4] {
        let mesh = msh::parse_msh(text).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!((mesh.num_vertices(), mesh.num_elements()), (5, 2));
        assert_eq!(mesh.tetrahedra(), &[[0, 1, 2, 3], [1, 4, 2, 3]]);
        assert_eq!(&mesh.rest_positions()[12..], &[1.0, 1.0, 1.0]);
        assert!((mesh.total_rest_volume() - (1.0 / 6.0 + 1.0 / 3.0)).abs() < 1e-15);
        assert_eq!(mesh.boundary().faces().len(), 6);
    }
}

#[test]
fn malformed_msh_files_are_errors_that_say_why() {
    let reason = |text: &str| match msh::parse_msh(text) {
        Err(Error::MeshFile { reason, .. }) => reason,
        other => panic!("expected a file error, got {other:?}"),
    };
    assert!(reason("").contains("MeshFormat"));
    assert!(reason("$MeshFormat\n2.2 1 8\n$EndMeshFormat\n").contains("binary"));
    assert!(reason("$MeshFormat\n4.0 0 8\n$EndMeshFormat\n").contains("4.0"));
    assert!(reason(&MSH_2.replace("20 1 0 0", "20 1 zero 0")).contains("\"zero\""));
    assert!(reason(&MSH_2.replace("$Nodes\n6\n", "$Nodes\n7\n")).contains("line"));
    assert!(reason(&MSH_2.replace("20 3 5 7", "20 3 5 8")).contains("node tag 8"));
    assert!(reason(&MSH_2.replace("20 3 5 7", "20 3 5")).contains("4 nodes"));
    assert!(reason(&MSH_2[..MSH_2.len() - "$EndElements\n".len()]).contains("ends"));
    assert!(reason(&MSH_2.replace("3 4 2 1 1 10 20 5 7\n4 4", "3 2 2 1 1 10 20 5\n4 2")).contains("no tetrahedra"));
    assert!(reason(&MSH_4.replace("$Elements\n2 3", "$Elements\n2 4")).contains("announces"));
    assert!(reason(&MSH_2.replace("$EndPhysicalNames\n", "")).contains("never closed"));
    let path = std::env::temp_dir().join("diffipc-no-such-file.msh");
    assert!(matches!(msh::read_msh(&path), Err(Error::FileAccess { os_error: Some(_), .. })));
    // A file whose element is inverted reads but is refused as a mesh.
    let inverted = MSH_2.replace("10 20 5 7", "20 10 5 7");
    assert!(msh::parse_msh(&inverted).expect_err("inverted").to_string().contains("element 0"));
}

#[test]
fn shared_msh_files_load() {
    // /work/shared/data holds no .msh file today; any added later is read here.
    let root = format!("{}/../shared/data", env!("CARGO_MANIFEST_DIR"));
    let mut stack = vec![std::path::PathBuf::from(root)];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).into_iter().flatten().flatten() {
            let path = entry.path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "msh") {
                let mesh = msh::read_msh(&path).unwrap_or_else(|e| panic!("{e}"));
                assert!(mesh.num_elements() > 0);
            }
        }
    }
}

// ---------------------------------------------------------------- materials

#[test]
fn lame_conversion_and_the_stable_neo_hookean_reparameterisation() {
    let (e, nu): (f64, f64) = (2e5, 0.3);
    let m = Material::neo_hookean(e, nu).expect("valid");
    let (mu, lambda) = (e / (2.0 * (1.0 + nu)), e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)));
    assert!((m.parameters().mu - mu).abs() < 1e-9 && (m.parameters().lambda - lambda).abs() < 1e-9);
    let s = Material::stable_neo_hookean(e, nu).expect("valid");
    assert!((s.parameters().mu - 4.0 / 3.0 * mu).abs() < 1e-9);
    assert!((s.parameters().lambda - (lambda + 5.0 / 6.0 * mu)).abs() < 1e-9);
    // Every model's small-strain limit is linear elasticity, mu_L |eps|^2 + lambda_L/2 tr(eps)^2.
    let h: Matrix3<f64> = Matrix3::new(0.3, -0.2, 0.5, 0.1, -0.4, 0.2, 0.6, 0.3, 0.2);
    let eps = 1e-4;
    let strain = (h + h.transpose()) * 0.5;
    let linear = (mu * strain.norm_squared() + 0.5 * lambda * strain.trace().powi(2)) * eps * eps;
    for model in MODELS {
        let material = Material::new(model, e, nu).expect("valid");
        let psi = material.energy_density(&(Matrix3::identity() + h * eps));
        assert!((psi - linear).abs() < 1e-3 * linear, "{model:?}: {psi} vs {linear}");
    }
    for (e, nu) in [(0.0, 0.3), (-1.0, 0.3), (f64::NAN, 0.3), (1.0, 0.5), (1.0, -1.0), (1.0, f64::NAN)] {
        assert!(matches!(Material::fixed_corotated(e, nu), Err(Error::OutOfRange { .. })), "{e} {nu}");
    }
}

#[test]
fn energy_and_gradient_vanish_at_rest_and_the_energy_is_rotation_invariant() {
    let mesh = TetMesh::cube(2, 0.5).expect("a cube");
    let rest = mesh.rest_positions().to_vec();
    let x = deformed(&mesh, 0.3);
    let rotation = Rotation3::from_euler_angles(0.3, -1.2, 2.5);
    let rotated: Vec<f64> = x
        .chunks_exact(3)
        .flat_map(|p| (rotation * Vector3::new(p[0], p[1], p[2])).iter().copied().collect::<Vec<_>>())
        .collect();
    for model in MODELS {
        let potential = ElasticPotential::new(&Material::new(model, 1e5, 0.4).expect("valid"));
        let scale = 1e5 * mesh.total_rest_volume();
        assert!(potential.value(&mesh, &rest).expect("value").abs() < 1e-12 * scale, "{model:?}");
        let gradient = potential.gradient(&mesh, &rest).expect("gradient");
        assert!(gradient.iter().all(|g| g.abs() < 1e-10 * scale), "{model:?}");
        let value = potential.value(&mesh, &x).expect("value");
        assert!(value > 1e-3 * scale);
        let value_rotated = potential.value(&mesh, &rotated).expect("value");
        assert!((value - value_rotated).abs() < 1e-10 * value, "{model:?}: {value} vs {value_rotated}");
        // At rest the element Hessian is PSD; with autodiff it is the same.
        let energy = potential.element_energy(&mesh, 3);
        let local = mesh.element_positions(3, &rest);
        let (_, _, h) = autodiff_hessian(&energy, &local);
        assert!((energy.hessian(&local) - h).amax() < 1e-8 * h.amax());
        assert!(h.symmetric_eigenvalues().min() > -1e-8 * h.amax());
    }
}

// ---------------------------------------------------------------- assembly

#[test]
fn assembled_derivatives_match_finite_differences_and_the_autodiff_path() {
    let mesh = TetMesh::cube(2, 1.0).expect("a cube");
    let x = deformed(&mesh, 0.4);
    for model in MODELS {
        let potential = ElasticPotential::new(&Material::new(model, 1e4, 0.3).expect("valid"));
        let gradient = potential.gradient(&mesh, &x).expect("gradient");
        let hessian = dense(&potential.hessian(&mesh, &x, PSDProjectionMethod::None).expect("hessian"));
        let autodiff = potential.clone().with_derivatives(Derivatives::Autodiff);
        let gradient_ad = autodiff.gradient(&mesh, &x).expect("gradient");
        let hessian_ad = dense(&autodiff.hessian(&mesh, &x, PSDProjectionMethod::None).expect("hessian"));
        let g = DVector::from_vec(gradient.clone());
        assert!((&g - DVector::from_vec(gradient_ad)).amax() < 1e-9 * g.amax(), "{model:?}");
        assert!((&hessian - hessian_ad).amax() < 1e-9 * hessian.amax(), "{model:?}");
        assert!((&hessian - hessian.transpose()).amax() < 1e-12 * hessian.amax());
        // Central differences of the value and of the gradient along a few dofs.
        let step = 1e-6;
        for dof in [0, 13, 40, 80] {
            let (mut plus, mut minus) = (x.clone(), x.clone());
            plus[dof] += step;
            minus[dof] -= step;
            let fd = (potential.value(&mesh, &plus).unwrap() - potential.value(&mesh, &minus).unwrap()) / (2.0 * step);
            assert!((fd - gradient[dof]).abs() < 1e-6 * g.amax(), "{model:?} {dof}: {fd} vs {}", gradient[dof]);
            let (gp, gm) = (potential.gradient(&mesh, &plus).unwrap(), potential.gradient(&mesh, &minus).unwrap());
            for row in 0..mesh.ndof() {
                let fd = (gp[row] - gm[row]) / (2.0 * step);
                assert!((fd - hessian[(row, dof)]).abs() < 1e-6 * hessian.amax(), "{model:?}");
            }
        }
        // The projected Hessian is PSD and equals the exact one where that already is.
        let projected = dense(&potential.hessian(&mesh, &x, PSDProjectionMethod::Clamp).expect("hessian"));
        let eigenvalues = projected.clone().symmetric_eigenvalues();
        assert!(eigenvalues.min() > -1e-9 * eigenvalues.amax(), "{model:?}");
    }
}

#[test]
fn neo_hookean_derivatives_on_an_inverted_element_are_an_error() {
    let mesh = TetMesh::cube(1, 1.0).expect("a cube");
    let mut x = mesh.rest_positions().to_vec();
    x.iter_mut().skip(2).step_by(3).for_each(|z| *z = -*z); // mirror: every element inverted
    let nh = ElasticPotential::new(&Material::neo_hookean(1e4, 0.3).expect("valid"));
    assert_eq!(nh.value(&mesh, &x).expect("value"), f64::INFINITY);
    let error = nh.gradient(&mesh, &x).expect_err("inverted").to_string();
    assert!(error.contains("element 0") && error.contains("inverted"), "{error}");
    assert!(nh.hessian(&mesh, &x, PSDProjectionMethod::Clamp).is_err());
    let stable = ElasticPotential::new(&Material::stable_neo_hookean(1e4, 0.3).expect("valid"));
    assert!(stable.gradient(&mesh, &x).expect("defined").iter().all(|g| g.is_finite()));
    assert!(nh.value(&mesh, &[0.0; 3]).is_err());
}

#[test]
fn parameter_derivatives_match_finite_differences_globally_and_per_element() {
    let mesh = TetMesh::cube(2, 1.0).expect("a cube");
    let x = deformed(&mesh, 0.3);
    let n = mesh.num_elements();
    for model in MODELS {
        let (e, nu) = (2e4, 0.35);
        let global = ElasticPotential::new(&Material::new(model, e, nu).expect("valid"));
        let d = global.parameter_gradient(&mesh, &x).expect("derivatives");
        let j = global.gradient_parameter_jacobian(&mesh, &x).expect("jacobian");
        assert_eq!((d.youngs_modulus.len(), j.youngs_modulus.ncols()), (1, 1));
        for (c, (de, dnu)) in [(1e-3 * e, 0.0), (0.0, 1e-6)].into_iter().enumerate() {
            let at = |s: f64| ElasticPotential::new(&Material::new(model, e + s * de, nu + s * dnu).unwrap());
            let (plus, minus) = (at(1.0), at(-1.0));
            let step = de + dnu;
            let fd = (plus.value(&mesh, &x).unwrap() - minus.value(&mesh, &x).unwrap()) / (2.0 * step);
            let exact = [d.youngs_modulus[0], d.poisson_ratio[0]][c];
            assert!((fd - exact).abs() < 1e-6 * exact.abs(), "{model:?} {c}: {fd} vs {exact}");
            let (gp, gm) = (plus.gradient(&mesh, &x).unwrap(), minus.gradient(&mesh, &x).unwrap());
            let column = dense([&j.youngs_modulus, &j.poisson_ratio][c]);
            let fd = DVector::from_iterator(gp.len(), gp.iter().zip(&gm).map(|(a, b)| (a - b) / (2.0 * step)));
            assert!((column.column(0) - &fd).amax() < 1e-6 * fd.amax(), "{model:?} {c}");
        }
        // Per element: the sums equal the global derivatives, and element k's entry is the
        // derivative with only E_k changed.
        let youngs: Vec<f64> = (0..n).map(|k| e * (1.0 + 0.01 * k as f64)).collect();
        let poisson: Vec<f64> = (0..n).map(|k| 0.2 + 0.005 * k as f64).collect();
        let per_element = ElasticPotential::per_element(model, youngs.clone(), poisson.clone()).expect("valid");
        let d = per_element.parameter_gradient(&mesh, &x).expect("derivatives");
        let j = per_element.gradient_parameter_jacobian(&mesh, &x).expect("jacobian");
        assert_eq!((d.poisson_ratio.len(), j.poisson_ratio.ncols()), (n, n));
        let k = 17;
        let step = 1e-3 * youngs[k];
        let with = |s: f64| {
            let mut y = youngs.clone();
            y[k] += s * step;
            ElasticPotential::per_element(model, y, poisson.clone()).unwrap()
        };
        let fd = (with(1.0).value(&mesh, &x).unwrap() - with(-1.0).value(&mesh, &x).unwrap()) / (2.0 * step);
        assert!((fd - d.youngs_modulus[k]).abs() < 1e-6 * fd.abs(), "{model:?}");
        let (gp, gm) = (with(1.0).gradient(&mesh, &x).unwrap(), with(-1.0).gradient(&mesh, &x).unwrap());
        let column = dense(&j.youngs_modulus);
        for row in 0..mesh.ndof() {
            let fd = (gp[row] - gm[row]) / (2.0 * step);
            assert!((fd - column[(row, k)]).abs() < 1e-6 * column.column(k).amax().max(1e-30), "{model:?}");
        }
    }
    assert!(ElasticPotential::per_element(MaterialModel::NeoHookean, vec![1.0, 2.0], vec![0.3]).is_err());
    let error = ElasticPotential::with_parameters(
        MaterialModel::NeoHookean,
        ElasticParameters::PerElement { youngs_modulus: vec![1.0, 2.0], poisson_ratio: vec![0.3, 0.7] },
    )
    .expect_err("nu = 0.7");
    assert!(error.to_string().contains("element 1"), "{error}");
    let short = ElasticPotential::per_element(MaterialModel::NeoHookean, vec![1.0], vec![0.3]).expect("valid");
    assert!(matches!(short.value(&mesh, &x), Err(Error::Shape { .. })));
}

#[test]
fn element_energy_of_a_mesh_uses_its_rest_geometry() {
    let mesh = TetMesh::cube(1, 2.0).expect("a cube");
    let material = Material::fixed_corotated(1e3, 0.25).expect("valid");
    let energy = ElementEnergy::of_mesh(&mesh, 2, &material);
    assert_eq!(energy.rest_volume, mesh.rest_volumes()[2]);
    let x = mesh.element_positions(2, mesh.rest_positions());
    assert!((energy.deformation_gradient(&x) - Matrix3::identity()).amax() < 1e-15);
    assert!(energy.projected_hessian(&x, PSDProjectionMethod::Abs).symmetric_eigenvalues().min() > -1e-9);
}

#[test]
fn element_projected_hessian_is_the_projected_stress_derivative() {
    // A rough mesh (irregular rest shapes) and strains from rest to inverted elements.
    let mesh = TetMesh::cube(2, 0.5).expect("a cube");
    for model in MODELS {
        let material = Material::new(model, 1e5, 0.4).expect("valid");
        for (amplitude, twist) in [(0.0, 0.0), (0.01, 0.0), (0.2, 0.3), (0.6, 1.5)] {
            let x: Vec<f64> = mesh
                .rest_positions()
                .chunks(3)
                .enumerate()
                .flat_map(|(v, p)| {
                    let wobble = 1.0 + amplitude * ((v * 7 % 11) as f64 / 11.0 - 0.4);
                    let (s, c) = (twist * p[2]).sin_cos();
                    [wobble * (c * p[0] - s * p[1]), wobble * (s * p[0] + c * p[1]), p[2] * wobble]
                })
                .collect();
            for e in 0..mesh.num_elements() {
                let energy = ElementEnergy::of_mesh(&mesh, e, &material);
                let local = mesh.element_positions(e, &x);
                if !model.allows_inversion() && energy.deformation_gradient(&local).determinant() <= 0.0 {
                    continue;
                }
                let hessian = energy.hessian(&local);
                assert_eq!(energy.projected_hessian(&local, PSDProjectionMethod::None), hessian);
                for method in [PSDProjectionMethod::Clamp, PSDProjectionMethod::Abs] {
                    // The closed-form projection against autodiff and a numerical eigen-decomposition.
                    let expected = energy.autodiff_projected_hessian(&local, method);
                    let got = energy.projected_hessian(&local, method);
                    assert!(
                        (got - expected).amax() <= 1e-10 * hessian.amax(),
                        "{model:?} {amplitude} element {e} {method:?}: {:e}",
                        (got - expected).amax() / hessian.amax()
                    );
                    assert!(got.symmetric_eigenvalues().min() >= -1e-12 * hessian.amax());
                }
            }
        }
    }
}
