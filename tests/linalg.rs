use diffipc::linalg::{PSDProjectionMethod, project_to_pd, project_to_psd};
use nalgebra::{DMatrix, Matrix3, SMatrix};

/// Eigenvalues -3.50, 0.51, 2.24.
fn indefinite() -> Matrix3<f64> {
    Matrix3::new(2.0, -1.0, 0.5, -1.0, -3.0, 1.0, 0.5, 1.0, 0.25)
}

fn assert_close(ours: &Matrix3<f64>, reference: [[f64; 3]; 3]) {
    let reference = Matrix3::from_fn(|i, j| reference[i][j]);
    let error = (ours - reference).amax() / reference.amax();
    assert!(error < 1e-10, "ours {ours}, ipctk {reference}, error {error:e}");
}

#[test]
fn projections_match_ipc_toolkit() {
    let a = indefinite();
    assert_close(
        &project_to_psd(&a, PSDProjectionMethod::Clamp),
        [
            [2.1347032282051543, -0.3538335555509148, 0.3098661374895719],
            [-0.3538335555509148, 0.09963673102235127, 0.08793483612268505],
            [0.3098661374895719, 0.08793483612268505, 0.5183743081351925],
        ],
    );
    assert_close(
        &project_to_psd(&a, PSDProjectionMethod::Abs),
        [
            [2.269406456410306, 0.29233288889817155, 0.11973227497914346],
            [0.29233288889817166, 3.199273462044704, -0.8241303277546301],
            [0.11973227497914343, -0.82413032775463, 0.786748616270385],
        ],
    );
    assert_close(
        &project_to_pd(&a, 1e-2),
        [
            [2.1350877963369608, -0.35198879632955926, 0.3093233188409541],
            [-0.35198879632955926, 0.10848597333681549, 0.08533095497720972],
            [0.3093233188409541, 0.08533095497720972, 0.5191404976889218],
        ],
    );
}

#[test]
fn no_projection_returns_the_input() {
    assert_eq!(project_to_psd(&indefinite(), PSDProjectionMethod::None), indefinite());
}

#[test]
fn a_positive_definite_matrix_is_returned_exactly() {
    let b = SMatrix::<f64, 12, 5>::from_fn(|i, j| ((3 * i + 7 * j) % 11) as f64 - 4.5);
    let pd = b * b.transpose() + SMatrix::<f64, 12, 12>::identity();
    assert_eq!(project_to_psd(&pd, PSDProjectionMethod::Clamp), pd);
    assert_eq!(project_to_psd(&pd, PSDProjectionMethod::Abs), pd);
    assert_eq!(project_to_pd(&pd, 1e-8), pd);
}

#[test]
fn a_singular_positive_semi_definite_matrix_is_kept_to_rounding_error() {
    // Rank 5 of 12: seven eigenvalues are zero up to rounding, of either sign.
    let b = SMatrix::<f64, 12, 5>::from_fn(|i, j| ((3 * i + 7 * j) % 11) as f64 - 4.5);
    let psd = b * b.transpose();
    for method in [PSDProjectionMethod::Clamp, PSDProjectionMethod::Abs] {
        assert!((project_to_psd(&psd, method) - psd).amax() < 1e-13 * psd.amax());
    }
}

#[test]
fn fixed_and_dynamic_matrices_project_alike() {
    let a =
        SMatrix::<f64, 9, 9>::from_fn(|i, j| (((i + 1) * (j + 1)) % 7) as f64 - 3.0 + if i == j { -2.0 } else { 0.0 });
    let dynamic = DMatrix::from_column_slice(9, 9, a.as_slice());
    for method in [PSDProjectionMethod::Clamp, PSDProjectionMethod::Abs] {
        let fixed = project_to_psd(&a, method);
        let dyn_projected = project_to_psd(&dynamic, method);
        assert!((DMatrix::from_column_slice(9, 9, fixed.as_slice()) - dyn_projected).amax() < 1e-13);
    }
}

#[test]
fn only_the_lower_triangle_is_read() {
    let mut a = indefinite();
    a[(0, 2)] = 100.0;
    a[(1, 2)] = f64::NAN;
    let projected = project_to_psd(&a, PSDProjectionMethod::Clamp);
    assert_eq!(projected, project_to_psd(&indefinite(), PSDProjectionMethod::Clamp));
}

#[test]
fn positive_definite_projection_replaces_only_nonpositive_eigenvalues() {
    // IPC Toolkit's rule: eigenvalues <= 0 become eps; positive ones below eps are kept.
    let a = Matrix3::from_diagonal(&nalgebra::Vector3::new(-2.0, 1e-9, 0.0));
    let projected = project_to_pd(&a, 1e-3);
    assert_eq!(projected.diagonal(), nalgebra::Vector3::new(1e-3, 1e-9, 1e-3));
    assert_eq!(project_to_psd(&a, PSDProjectionMethod::Abs).diagonal(), nalgebra::Vector3::new(2.0, 1e-9, 0.0));
}

#[test]
fn non_finite_input_gives_nan_instead_of_hanging() {
    let mut a = indefinite();
    a[(2, 1)] = f64::NAN;
    assert!(project_to_psd(&a, PSDProjectionMethod::Clamp).iter().all(|v| v.is_nan()));
    a[(2, 1)] = f64::INFINITY;
    assert!(project_to_pd(&a, 1e-8).iter().all(|v| v.is_nan()));
}

#[test]
fn empty_and_one_by_one_matrices_project() {
    let empty = DMatrix::<f64>::zeros(0, 0);
    assert_eq!(project_to_psd(&empty, PSDProjectionMethod::Clamp), empty);
    let one = DMatrix::from_element(1, 1, -3.0);
    assert_eq!(project_to_psd(&one, PSDProjectionMethod::Abs)[(0, 0)], 3.0);
    assert_eq!(project_to_psd(&one, PSDProjectionMethod::Clamp)[(0, 0)], 0.0);
    assert_eq!(project_to_pd(&SMatrix::<f64, 1, 1>::new(-3.0), 1e-8)[(0, 0)], 1e-8);
}
