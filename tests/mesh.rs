//! Collision meshes, mesh files and generated surfaces.

use diffipc::Error;
use diffipc::mesh::{self, CollisionMesh, Plane, TriangleMesh, generate, io};

fn data(path: &str) -> String {
    format!("{}/../shared/data/meshes/{path}", env!("CARGO_MANIFEST_DIR"))
}

fn collision_mesh(mesh: &TriangleMesh) -> CollisionMesh {
    CollisionMesh::new(mesh.vertices.clone(), 3, mesh::edges(&mesh.faces), mesh.faces.clone()).expect("a valid mesh")
}

fn assert_close(a: f64, b: f64, relative: f64) {
    assert!((a - b).abs() <= relative * b.abs().max(1e-300), "{a} vs {b}");
}

fn signed_volume(mesh: &TriangleMesh) -> f64 {
    let p = |v: usize| nalgebra::Vector3::from_column_slice(&mesh.vertices[3 * v..3 * v + 3]);
    mesh.faces.iter().map(|f| p(f[0]).dot(&p(f[1]).cross(&p(f[2]))) / 6.0).sum()
}

// ---------------------------------------------------------------- files

#[test]
fn every_shared_mesh_loads_with_its_documented_counts() {
    for (path, vertices, faces) in [
        ("bunny.ply", 2503, 5002),
        ("cube.ply", 8, 12),
        ("two-cubes-far.ply", 262, 480),
        ("two-cubes-close.ply", 262, 480),
        ("two-cubes-intersecting.ply", 262, 480),
        ("thick-cloth/t0.ply", 233, 404),
        ("thick-cloth/t1.ply", 233, 404),
    ] {
        let mesh = io::read_mesh(data(path)).unwrap_or_else(|e| panic!("{path}: {e}"));
        assert_eq!((mesh.num_vertices(), mesh.faces.len()), (vertices, faces), "{path}");
        assert!(mesh.vertices.iter().all(|x| x.is_finite()));
        collision_mesh(&mesh);
    }
}

#[test]
fn the_2d_csv_mesh_loads_with_one_based_edges() {
    let vertices_t0 = io::read_csv_vertices(data("mesh-2D/V_t0.csv"), 2).unwrap();
    let vertices_t1 = io::read_csv_vertices(data("mesh-2D/V_t1.csv"), 2).unwrap();
    let edges = io::read_csv_edges(data("mesh-2D/E.csv"), 1).unwrap();
    assert_eq!((vertices_t0.len(), vertices_t1.len(), edges.len()), (162 * 2, 162 * 2, 64));
    let mesh = CollisionMesh::new(vertices_t0, 2, edges, vec![]).unwrap();
    // Read 0-based, this file's edges would include zero-length ones; 1-based, none is.
    assert!(mesh.edge_areas().iter().all(|&length| length > 0.02));
    assert_eq!(mesh.codim_edges().len(), 64);
    assert_eq!(mesh.codim_vertices().len(), 162 - 64);
}

/// The PLY encoding of `mesh` with distracting extras: a per-vertex list and uchar, a
/// per-face int, and an `edge` element after the faces.
fn encode_ply(mesh: &TriangleMesh, format: &str) -> Vec<u8> {
    let n = mesh.num_vertices();
    let mut out = format!(
        "ply\r\nformat {format} 1.0\ncomment written by the test\nelement vertex {n}\nproperty uchar flag\nproperty double x\n\
         property list uchar short extra\nproperty float confidence\nproperty double y\nproperty double z\n\
         element face {}\nproperty int material\nproperty list uint8 uint32 vertex_indices\n\
         element edge 2\nproperty int vertex1\nproperty int vertex2\nend_header\n",
        mesh.faces.len()
    )
    .into_bytes();
    let big = format == "binary_big_endian";
    macro_rules! put {
        ($value:expr) => {
            if format == "ascii" {
                out.extend(format!("{:?} ", $value).bytes())
            } else if big {
                out.extend($value.to_be_bytes())
            } else {
                out.extend($value.to_le_bytes())
            }
        };
    }
    for v in 0..n {
        let p = &mesh.vertices[3 * v..3 * v + 3];
        put!(7u8);
        put!(p[0]);
        put!(2u8);
        put!(-3i16);
        put!(4i16);
        put!(0.5f32);
        put!(p[1]);
        put!(p[2]);
        if format == "ascii" {
            out.push(b'\n');
        }
    }
    for f in &mesh.faces {
        put!(-1i32);
        put!(3u8);
        for &v in f {
            put!(v as u32);
        }
        if format == "ascii" {
            out.push(b'\n');
        }
    }
    for _ in 0..2 {
        put!(0i32);
        put!(1i32);
        if format == "ascii" {
            out.push(b'\n');
        }
    }
    out
}

#[test]
fn big_endian_little_endian_and_ascii_twins_of_the_bunny_load_the_same() {
    let bunny = io::read_ply(data("bunny.ply")).unwrap();
    let little = io::parse_ply(&encode_ply(&bunny, "binary_little_endian")).unwrap();
    let big = io::parse_ply(&encode_ply(&bunny, "binary_big_endian")).unwrap();
    let ascii = io::parse_ply(&encode_ply(&bunny, "ascii")).unwrap();
    assert_eq!(little, bunny);
    assert_eq!(big, little);
    assert_eq!(ascii, little);
}

#[test]
fn ply_polygons_are_triangulated_by_a_fan_and_float_coordinates_read() {
    let text = "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\nproperty float z\n\
                element face 2\nproperty list int int vertex_index\nend_header\n\
                0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 1\n4 0 1 2 3\n3 0 1 4\n";
    let mesh = io::parse_ply(text.as_bytes()).unwrap();
    assert_eq!(mesh.faces, vec![[0, 1, 2], [0, 2, 3], [0, 1, 4]]);
    assert_eq!(&mesh.vertices[12..], &[0.5, 0.5, 1.0]);
}

#[test]
fn obj_reads_slash_forms_negative_indices_and_ignores_the_rest() {
    let text = "# a quad and a triangle\nmtllib x.mtl\no thing\nv 0 0 0\nv 1 0 0\nv 1 1 0 1.0\nv 0 1 0\n\
                vt 0 0\nvn 0 0 1\ns off\nusemtl red\nf 1/1/1 2/1/1 3//1 4/1\nv 0.5 0.5 1\nf -1 -5 -4\nl 1 2\n";
    let mesh = io::parse_obj(text).unwrap();
    assert_eq!(mesh.num_vertices(), 5);
    assert_eq!(mesh.faces, vec![[0, 1, 2], [0, 2, 3], [4, 0, 1]]);
}

#[test]
fn an_obj_written_from_the_cube_reads_back_equal() {
    let cube = io::read_ply(data("cube.ply")).unwrap();
    let mut text = String::new();
    for p in cube.vertices.chunks_exact(3) {
        text += &format!("v {:?} {:?} {:?}\n", p[0], p[1], p[2]);
    }
    for f in &cube.faces {
        text += &format!("f {} {} {}\n", f[0] + 1, f[1] + 1, f[2] + 1);
    }
    let path = std::env::temp_dir().join(format!("diffipc-cube-{}.obj", std::process::id()));
    std::fs::write(&path, text).unwrap();
    let read = io::read_mesh(&path);
    std::fs::remove_file(&path).ok();
    assert_eq!(read.unwrap(), cube);
}

#[test]
fn written_ply_and_obj_files_read_back_bit_for_bit() {
    let bunny = io::read_ply(data("bunny.ply")).unwrap();
    // Extreme magnitudes and negative zero must survive the ASCII forms too.
    let mut extreme = bunny.clone();
    extreme.vertices[..6].copy_from_slice(&[1e-300, -2.5e300, -0.0, std::f64::consts::PI, 1.0 / 3.0, 5e-324]);
    for mesh in [&bunny, &extreme] {
        for binary in [true, false] {
            assert_eq!(&io::parse_ply(&io::format_ply(mesh, binary).unwrap()).unwrap(), mesh);
        }
        assert_eq!(&io::parse_obj(&io::format_obj(mesh).unwrap()).unwrap(), mesh);
        let bits = |m: &TriangleMesh| m.vertices.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&io::parse_obj(&io::format_obj(mesh).unwrap()).unwrap()), bits(mesh));
    }
    let directory = std::env::temp_dir();
    for (name, binary) in [("binary.ply", Some(true)), ("ascii.PLY", Some(false)), ("surface.obj", None)] {
        let path = directory.join(format!("diffipc-write-{}-{name}", std::process::id()));
        match binary {
            Some(binary) => io::write_ply(&path, &bunny, binary).unwrap(),
            None => io::write_obj(&path, &bunny).unwrap(),
        }
        let read = io::read_mesh(&path);
        let via_extension = io::write_mesh(&path, &bunny).and_then(|()| io::read_mesh(&path));
        std::fs::remove_file(&path).ok();
        assert_eq!(read.unwrap(), bunny, "{name}");
        assert_eq!(via_extension.unwrap(), bunny, "{name} by extension");
    }
}

#[test]
fn writing_a_malformed_surface_or_to_a_bad_path_is_an_error() {
    let cube = io::read_ply(data("cube.ply")).unwrap();
    let mut nan = cube.clone();
    nan.vertices[4] = f64::NAN;
    assert!(matches!(io::format_ply(&nan, true), Err(Error::NotFinite { index: 4, .. })));
    let mut past = cube.clone();
    past.faces[2][0] = 8;
    assert!(matches!(io::format_obj(&past), Err(Error::IndexOutOfRange { index: 2, value: 8, .. })));
    let mut ragged = cube.clone();
    ragged.vertices.pop();
    assert!(matches!(io::format_ply(&ragged, false), Err(Error::Shape { .. })));
    assert_mesh_file_error(io::write_mesh(std::env::temp_dir().join("diffipc-cube.stl"), &cube), "unknown mesh format");
    assert!(matches!(
        io::write_ply("/nonexistent-directory/cube.ply", &cube, true),
        Err(Error::FileAccess { reason, .. }) if reason.contains("cannot write")
    ));
}

fn assert_mesh_file_error<T: std::fmt::Debug>(result: diffipc::Result<T>, needle: &str) {
    match result {
        Err(Error::MeshFile { reason, .. }) => assert!(reason.contains(needle), "'{reason}' should mention '{needle}'"),
        other => panic!("expected a mesh file error mentioning '{needle}', got {other:?}"),
    }
}

#[test]
fn malformed_ply_files_are_errors_not_panics() {
    let bunny_bytes = std::fs::read(data("bunny.ply")).unwrap();
    for cut in [10, 200, 250, bunny_bytes.len() / 2, bunny_bytes.len() - 1] {
        assert!(matches!(io::parse_ply(&bunny_bytes[..cut]), Err(Error::MeshFile { .. })), "cut at {cut}");
    }
    let header = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n\
                  element face 1\nproperty list uchar int vertex_indices\nend_header\n";
    let vertices = "0 0 0\n1 0 0\n0 1 0\n";
    assert_mesh_file_error(io::parse_ply(format!("{header}{vertices}3 0 1 7\n").as_bytes()), "vertex 7");
    assert_mesh_file_error(io::parse_ply(format!("{header}{vertices}2 0 1\n").as_bytes()), "at least 3");
    assert_mesh_file_error(io::parse_ply(format!("{header}{vertices}3 0 1 -2\n").as_bytes()), "not a valid index");
    assert_mesh_file_error(io::parse_ply(format!("{header}0 0 zero\n").as_bytes()), "not a number");
    assert_mesh_file_error(io::parse_ply(b"plx\n"), "not a PLY");
    assert_mesh_file_error(io::parse_ply(b"ply\nformat ascii 1.0\nelement vertex 1\n"), "end_header");
    assert_mesh_file_error(io::parse_ply(b"ply\nformat ebcdic 1.0\nend_header\n"), "unknown format");
    assert_mesh_file_error(
        io::parse_ply(b"ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n"),
        "known type",
    );
    assert_mesh_file_error(
        io::parse_ply(b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n"),
        "x, y and z",
    );
    // A header claiming 10^18 vertices over no data fails fast instead of allocating.
    let huge = b"ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000000000\nproperty double x\n\
                 property double y\nproperty double z\nend_header\n";
    assert_mesh_file_error(io::parse_ply(huge), "truncated");
    // A missing file is an access error with the system's error number (Python: FileNotFoundError).
    assert!(matches!(
        io::read_ply(data("no-such-file.ply")),
        Err(Error::FileAccess { path, os_error: Some(_), .. }) if path.ends_with("no-such-file.ply")
    ));
    assert_mesh_file_error(io::read_mesh("mesh.stl"), "unknown mesh format");
}

/// The ASCII PLY triangle of `faces` (rows after the header) over three vertices.
fn ascii_triangle_ply(faces: &str, face_count: usize) -> String {
    format!(
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n\
         element face {face_count}\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n{faces}"
    )
}

#[test]
fn ply_data_that_disagrees_with_its_header_is_an_error() {
    // A face row with more values than its list length says, found on its line.
    assert_mesh_file_error(io::parse_ply(ascii_triangle_ply("3 0 1 2 2\n", 1).as_bytes()), "face 0: its line has more");
    // Data left after the declared elements: a face count too small, or garbage.
    assert_mesh_file_error(
        io::parse_ply(ascii_triangle_ply("3 0 1 2\n3 0 2 1\n", 1).as_bytes()),
        "follow the elements",
    );
    assert_mesh_file_error(io::parse_ply(ascii_triangle_ply("3 0 1 2\nend\n", 1).as_bytes()), "follow the elements");
    // A value outside its declared type.
    assert_mesh_file_error(io::parse_ply(ascii_triangle_ply("300 0 1 2\n", 1).as_bytes()), "declared type uchar");
    // The index is reported against the file's face number (before triangulation).
    assert_mesh_file_error(
        io::parse_ply(ascii_triangle_ply("4 0 1 2 0\n3 0 1 5\n", 2).as_bytes()),
        "face 1: refers to vertex 5, but the file has 3 vertices",
    );
    // Trailing whitespace is fine, and a row may span lines.
    let mesh = io::parse_ply(ascii_triangle_ply("3 0\n1 2  \n\n \n", 1).as_bytes()).unwrap();
    assert_eq!(mesh.faces, vec![[0, 1, 2]]);
    // Binary: bytes past the declared data.
    let cube = io::read_ply(data("cube.ply")).unwrap();
    let mut binary = io::format_ply(&cube, true).unwrap();
    assert_eq!(io::parse_ply(&binary).unwrap(), cube);
    binary.extend_from_slice(b"\n");
    assert_eq!(io::parse_ply(&binary).unwrap(), cube, "a final newline is allowed");
    binary.extend_from_slice(&[7, 0, 0, 0]);
    assert_mesh_file_error(io::parse_ply(&binary), "5 bytes of data follow");
}

#[test]
fn ply_and_obj_files_with_a_byte_order_mark_or_old_mac_line_endings_read() {
    let ply = ascii_triangle_ply("3 0 1 2\n", 1);
    let expected = io::parse_ply(ply.as_bytes()).unwrap();
    assert_eq!(expected.faces, vec![[0, 1, 2]]);
    let with_bom = [b"\xef\xbb\xbf".as_slice(), ply.as_bytes()].concat();
    assert_eq!(io::parse_ply(&with_bom).unwrap(), expected);
    assert_eq!(io::parse_ply(ply.replace('\n', "\r").as_bytes()).unwrap(), expected);
    assert_eq!(io::parse_ply(ply.replace('\n', "\r\n").as_bytes()).unwrap(), expected);
    // A binary body after a `\r\n` header whose first byte is 10 (a newline) is data.
    let cube = io::read_ply(data("cube.ply")).unwrap();
    let binary = io::format_ply(&cube, true).unwrap();
    let split = binary.windows(11).position(|w| w == b"end_header\n").unwrap() + 11;
    let header = String::from_utf8(binary[..split].to_vec()).unwrap().replace('\n', "\r");
    assert_eq!(io::parse_ply(&[header.as_bytes(), &binary[split..]].concat()).unwrap(), cube);

    let obj = "# exported\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    let expected = io::parse_obj(obj).unwrap();
    assert_eq!((expected.num_vertices(), expected.faces.clone()), (3, vec![[0, 1, 2]]));
    assert_eq!(io::parse_obj(&format!("\u{feff}{obj}")).unwrap(), expected);
    assert_eq!(io::parse_obj(&obj.replace('\n', "\r")).unwrap(), expected);
    assert_eq!(io::parse_obj(&obj.replace('\n', "\r\n")).unwrap(), expected);
}

#[test]
fn ply_triangle_strips_read_and_other_face_lists_are_not_dropped_silently() {
    // Two strips over a square's 4 corners and a 5th vertex; the second strip is one triangle.
    let strips = "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\nproperty float z\n\
                  element tristrips 1\nproperty list int int vertex_indices\nend_header\n\
                  0 0 0\n1 0 0\n0 1 0\n1 1 0\n2 2 0\n8 0 1 2 3 -1 3 1 4\n";
    let mesh = io::parse_ply(strips.as_bytes()).unwrap();
    assert_eq!(mesh.faces, vec![[0, 1, 2], [2, 1, 3], [3, 1, 4]]);
    // Every triangle of a strip winds the same way (here: all counter-clockwise, +z normal).
    for &[a, b, c] in &mesh.faces {
        let p = |i: usize| [mesh.vertices[3 * i], mesh.vertices[3 * i + 1]];
        let (pa, pb, pc) = (p(a), p(b), p(c));
        let cross = (pb[0] - pa[0]) * (pc[1] - pa[1]) - (pb[1] - pa[1]) * (pc[0] - pa[0]);
        assert!(cross > 0.0, "triangle {a} {b} {c}");
    }
    let plural = ascii_triangle_ply("3 0 1 2\n", 1).replace("element face", "element faces");
    assert_mesh_file_error(io::parse_ply(plural.as_bytes()), "element 'faces' has a list 'vertex_indices'");
}

#[test]
fn obj_index_errors_name_the_line_and_the_index_as_written() {
    let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n";
    assert_mesh_file_error(io::parse_obj(text), "line 4: face index 4 is out of range: the file has 3 vertices");
    // Vertices defined after the face that uses them are fine.
    assert_eq!(io::parse_obj("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n").unwrap().faces, vec![[0, 1, 2]]);
    assert_mesh_file_error(
        io::parse_obj("v 0 0 0\nf 1 2 99999999999999999999\n"),
        "99999999999999999999 is out of range",
    );
}

#[test]
fn malformed_obj_and_csv_files_are_errors_not_panics() {
    assert_mesh_file_error(io::parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"), "start at 1");
    assert_mesh_file_error(io::parse_obj("v 0 0 0\nf -2 1 1\n"), "invalid");
    assert_mesh_file_error(io::parse_obj("v 0 0\n"), "3 coordinates");
    assert_mesh_file_error(io::parse_obj("v 0 0 x\n"), "not a number");
    assert_mesh_file_error(io::parse_obj("v 0 0 0\nf a b c\n"), "vertex index");
    assert_mesh_file_error(io::parse_csv_vertices("1,2,0\n3,4\n", 2), "columns");
    assert_mesh_file_error(io::parse_csv_vertices("1,2,0.5\n", 2), "not a 2D mesh");
    assert_mesh_file_error(io::parse_csv_edges("1,2\n0,3\n", 1), "not an index");
    assert_mesh_file_error(io::parse_csv_edges("1,2,3\n", 0), "2 indices");
}

// ---------------------------------------------------------------- edges

#[test]
fn edges_come_in_ipctk_order_sorted_by_larger_then_smaller_index() {
    // ipctk.edges([[5, 1, 2], [2, 1, 0], [0, 4, 2]]) as printed by ipctk 1.6.1.
    let faces = [[5, 1, 2], [2, 1, 0], [0, 4, 2]];
    assert_eq!(mesh::edges(&faces), vec![[0, 1], [0, 2], [1, 2], [0, 4], [2, 4], [1, 5], [2, 5]]);
    assert_eq!(mesh::edges(&[[1, 1, 1], [3, 4, 4]]), vec![[3, 4]]);
    let bunny = io::read_ply(data("bunny.ply")).unwrap();
    let edges = mesh::edges(&bunny.faces);
    // Euler characteristic of the bunny surface (a sphere with 5 boundary loops closed).
    assert_eq!(edges.len(), 7503);
    // ipctk 1.6.1's rows 5000 and 7502 of edges(bunny faces).
    assert_eq!((edges[5000], edges[7502]), ([1781, 1825], [2460, 2502]));
}

// ---------------------------------------------------------------- areas

#[test]
fn bunny_areas_equal_ipctk() {
    let mesh = collision_mesh(&io::read_ply(data("bunny.ply")).unwrap());
    // Printed by ipctk 1.6.1's CollisionMesh(V, edges(F), F).vertex_areas / edge_areas.
    for (v, expected) in [
        (0, 0.0009666054864172258),
        (1, 0.00043347524788178786),
        (2, 0.0003871082681486917),
        (1000, 0.0009738959602607299),
        (2502, 0.0008974974045495392),
    ] {
        assert_close(mesh.vertex_area(v), expected, 1e-12);
    }
    for (e, expected) in [
        (0, 0.00018548603426723736),
        (1, 0.00018983830369473349),
        (2, 0.00017572983611531897),
        (5000, 0.0003252081785363534),
        (7502, 0.00020926040347489657),
    ] {
        assert_close(mesh.edge_area(e), expected, 1e-12);
    }
    let total = 1.7198667091928552;
    assert_close(mesh.vertex_areas().iter().sum(), total, 1e-12);
    assert_close(mesh.edge_areas().iter().sum(), total, 1e-12);
    assert_close(mesh::world_bbox_diagonal_length(mesh.rest_positions(), 3).unwrap(), 1.3603422171578738, 1e-14);
}

#[test]
fn cube_areas_are_a_third_of_the_incident_faces() {
    let mesh = collision_mesh(&io::read_ply(data("cube.ply")).unwrap());
    // ipctk: vertices with 6 faces 1, with 4 faces 2/3; every edge 1/3 (two faces of 1/2).
    for v in 0..8 {
        let faces = mesh.vertex_face_adjacencies().neighbors(v).len() as f64;
        assert_close(mesh.vertex_area(v), faces * 0.5 / 3.0, 1e-15);
    }
    assert!(mesh.edge_areas().iter().all(|&a| (a - 1.0 / 3.0).abs() < 1e-15));
    assert!(mesh.codim_vertices().is_empty() && mesh.codim_edges().is_empty());
    assert!(mesh.edge_face_adjacencies().to_vecs().iter().all(|faces| faces.len() == 2));
}

#[test]
fn codimensional_edges_and_points_weigh_by_length_and_one() {
    // One triangle, a codimensional edge hanging off vertex 2, a lone edge and a lone point:
    // ipctk 1.6.1 gives these areas.
    #[rustfmt::skip]
    let positions = vec![0., 0., 0.,  1., 0., 0.,  0., 1., 0.,  0., 0., 2.,  5., 5., 5.,  7., 7., 7.,  9., 9., 9.];
    let edges = vec![[0, 1], [1, 2], [2, 0], [2, 3], [4, 5]];
    let mesh = CollisionMesh::new(positions.clone(), 3, edges.clone(), vec![[0, 1, 2]]).unwrap();
    let (sixth, l23, l45) = (1.0 / 6.0, 5f64.sqrt(), 12f64.sqrt());
    let expected = [sixth, sixth, sixth, l23 / 2.0, l45 / 2.0, l45 / 2.0, 1.0];
    mesh.vertex_areas().iter().zip(expected).for_each(|(&a, b)| assert_close(a, b, 1e-15));
    let expected = [sixth, sixth, sixth, l23, l45];
    mesh.edge_areas().iter().zip(expected).for_each(|(&a, b)| assert_close(a, b, 1e-15));
    assert_eq!(mesh.codim_vertices(), &[6]);
    assert_eq!(mesh.codim_edges(), &[3, 4]);
    assert_eq!(
        mesh.vertex_vertex_adjacencies().to_vecs(),
        vec![vec![1, 2], vec![0, 2], vec![0, 1, 3], vec![2], vec![5], vec![4], vec![]]
    );
    assert_eq!(mesh.vertex_edge_adjacencies().neighbors(2), &[1, 2, 3]);
    assert_eq!(mesh.faces_to_edges(), &[[0, 1, 2]]);

    // In 2D faces play no part: vertex areas are half the incident lengths, edges their length.
    let positions_2d: Vec<f64> = positions.chunks_exact(3).flat_map(|p| [p[0], p[1]]).collect();
    let mesh = CollisionMesh::new(positions_2d, 2, edges, vec![]).unwrap();
    // ipctk 1.6.1: [1, 1.207107, 1.707107, 0.5, 1.414214, 1.414214, 1].
    let expected = [1.0, (1.0 + 2f64.sqrt()) / 2.0, (2.0 + 2f64.sqrt()) / 2.0, 0.5, 2f64.sqrt(), 2f64.sqrt(), 1.0];
    mesh.vertex_areas().iter().zip(expected).for_each(|(&a, b)| assert_close(a, b, 1e-15));
    assert_eq!(mesh.codim_edges(), &[0, 1, 2, 3, 4]);
}

#[test]
fn zero_area_faces_give_zero_weight_not_a_fallback_to_edges() {
    let positions = vec![0., 0., 0., 1., 0., 0., 2., 0., 0., 0., 0., 2.];
    let mesh = CollisionMesh::new(positions, 3, vec![[0, 1], [1, 2], [0, 2], [2, 3]], vec![[0, 1, 2]]).unwrap();
    // ipctk 1.6.1: [0, 0, 0, √8/2] and [0, 0, 0, √8].
    assert_eq!(&mesh.vertex_areas()[..3], &[0.0; 3]);
    assert_close(mesh.vertex_area(3), 8f64.sqrt() / 2.0, 1e-15);
    assert_close(mesh.edge_area(3), 8f64.sqrt(), 1e-15);
}

// ---------------------------------------------------------------- validation

#[test]
fn bad_collision_mesh_input_names_the_argument() {
    let positions = vec![0., 0., 0., 1., 0., 0., 0., 1., 0.];
    let triangle = vec![[0, 1, 2]];
    let edges = mesh::edges(&triangle);
    match CollisionMesh::new(positions.clone(), 3, vec![[0, 1], [1, 3]], vec![]) {
        Err(Error::IndexOutOfRange { name, index, value, len }) => {
            assert_eq!((name.as_str(), index, value, len), ("edges", 1, 3, 3))
        }
        other => panic!("{other:?}"),
    }
    match CollisionMesh::new(positions.clone(), 3, edges.clone(), vec![[0, 1, 2], [2, 1, 9]]) {
        Err(Error::IndexOutOfRange { name, index, value, .. }) => {
            assert_eq!((name.as_str(), index, value), ("faces", 1, 9))
        }
        other => panic!("{other:?}"),
    }
    let mut nan = positions.clone();
    nan[4] = f64::NAN;
    assert!(matches!(
        CollisionMesh::new(nan, 3, edges.clone(), triangle.clone()),
        Err(Error::NotFinite { index: 4, .. })
    ));
    let mut infinite = positions.clone();
    infinite[0] = f64::NEG_INFINITY;
    assert!(matches!(
        CollisionMesh::new(infinite, 3, edges.clone(), triangle.clone()),
        Err(Error::NotFinite { index: 0, .. })
    ));
    assert!(
        matches!(CollisionMesh::new(positions[..8].to_vec(), 3, vec![], vec![]), Err(Error::Shape { name, .. }) if name == "rest_positions")
    );
    assert!(
        matches!(CollisionMesh::new(positions.clone(), 4, vec![], vec![]), Err(Error::OutOfRange { name, .. }) if name == "dim")
    );
    let repeated = CollisionMesh::new(positions.clone(), 3, edges.clone(), vec![[0, 1, 2], [1, 1, 2]]);
    assert!(
        matches!(&repeated, Err(Error::OutOfRange { name, reason }) if name == "faces" && reason.contains("row 1")),
        "{repeated:?}"
    );
    assert!(
        matches!(CollisionMesh::new(positions.clone(), 3, vec![[2, 2]], vec![]), Err(Error::OutOfRange { name, .. }) if name == "edges")
    );
    let missing = CollisionMesh::new(positions.clone(), 3, vec![[0, 1]], triangle.clone());
    assert!(
        matches!(&missing, Err(Error::OutOfRange { name, reason }) if name == "edges" && reason.contains("[1, 2]")),
        "{missing:?}"
    );

    let mesh = CollisionMesh::new(positions.clone(), 3, edges, triangle).unwrap();
    assert!(mesh.check_vertices("vertices", &positions).is_ok());
    let error = mesh.check_vertices("vertices", &positions[..6]).unwrap_err();
    assert!(matches!(&error, Error::Shape { name, .. } if name == "vertices"));
    assert!(error.to_string().contains("3 vertices"), "{error}");
    assert!(matches!(mesh.vertices(&[0.0; 12]), Err(Error::Shape { .. })));
    assert!(matches!(mesh::world_bbox_diagonal_length(&[0.0, f64::NAN], 2), Err(Error::NotFinite { .. })));
}

// ---------------------------------------------------------------- full meshes and tetrahedra

#[test]
fn a_full_mesh_keeps_only_the_referenced_vertices_in_order() {
    // ipctk.CollisionMesh.build_from_full_mesh on this mesh gives the same ids and faces.
    let full = vec![9., 9., 9., 0., 0., 0., 1., 0., 0., 8., 8., 8., 0., 1., 0.];
    let faces = [[4, 2, 1]];
    let mesh = CollisionMesh::from_full_mesh(&full, 3, &mesh::edges(&faces), &faces).unwrap();
    assert_eq!(mesh.full_vertex_ids(), &[1, 2, 4]);
    assert_eq!((mesh.to_full_vertex_id(2), mesh.full_num_vertices(), mesh.full_ndof()), (4, 5, 15));
    assert_eq!(mesh.rest_positions(), &[0., 0., 0., 1., 0., 0., 0., 1., 0.]);
    assert_eq!(mesh.faces(), &[[2, 1, 0]]);
    assert_eq!(mesh.edges(), &[[0, 1], [0, 2], [1, 2]]);
    let displacements: Vec<f64> = (0..15).map(f64::from).collect();
    assert_eq!(mesh.map_displacements(&displacements).unwrap(), vec![3., 4., 5., 6., 7., 8., 12., 13., 14.]);
    let moved: Vec<f64> = full.iter().zip(&displacements).map(|(x, u)| x + u).collect();
    assert_eq!(mesh.vertices(&moved).unwrap(), vec![3., 4., 5., 7., 7., 8., 12., 14., 14.]);
    let gradient: Vec<f64> = (1..=9).map(f64::from).collect();
    assert_eq!(mesh.to_full_dof(&gradient).unwrap(), vec![0., 0., 0., 1., 2., 3., 4., 5., 6., 0., 0., 0., 7., 8., 9.]);
    assert!(matches!(mesh.vertices(&full[..12]), Err(Error::Shape { name, .. }) if name == "full_positions"));
    assert!(matches!(
        CollisionMesh::from_full_mesh(&full, 3, &[[0, 5]], &[]),
        Err(Error::IndexOutOfRange { value: 5, len: 5, .. })
    ));
}

#[test]
fn two_cubes_as_a_full_mesh_drop_their_18_unreferenced_vertices() {
    let file = io::read_ply(data("two-cubes-close.ply")).unwrap();
    let direct = collision_mesh(&file);
    assert_eq!(direct.codim_vertices().len(), 18);
    let mesh = CollisionMesh::from_full_mesh(&file.vertices, 3, &mesh::edges(&file.faces), &file.faces).unwrap();
    // ipctk 1.6.1's build_from_full_mesh: 244 vertices of 262, 720 edges, total area below.
    assert_eq!(
        (mesh.num_vertices(), mesh.full_num_vertices(), mesh.num_edges(), mesh.num_faces()),
        (244, 262, 720, 480)
    );
    assert!(mesh.codim_vertices().is_empty());
    assert_close(mesh.vertex_areas().iter().sum(), 11.625327530601078, 1e-12);
}

/// A `n`³ block of unit cubes, each split into the six tetrahedra of its main diagonal
/// (Freudenthal), so neighbouring cubes share faces; signs of volumes alternate on purpose.
fn tetrahedral_block(n: usize) -> (Vec<f64>, Vec<[usize; 4]>) {
    let id = |i: usize, j: usize, k: usize| (k * (n + 1) + j) * (n + 1) + i;
    let mut positions = Vec::new();
    for k in 0..=n {
        for j in 0..=n {
            for i in 0..=n {
                positions.extend([i as f64, j as f64, k as f64]);
            }
        }
    }
    let mut tetrahedra = Vec::new();
    let axes = [[0, 1, 2], [0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]];
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                for (p, order) in axes.iter().enumerate() {
                    let mut corner = [i, j, k];
                    let mut tet = [id(i, j, k), 0, 0, 0];
                    for (slot, &axis) in order.iter().enumerate() {
                        corner[axis] += 1;
                        tet[slot + 1] = id(corner[0], corner[1], corner[2]);
                    }
                    if p % 2 == 1 {
                        tet.swap(0, 1);
                    }
                    tetrahedra.push(tet);
                }
            }
        }
    }
    (positions, tetrahedra)
}

#[test]
fn tetrahedra_give_their_closed_outward_boundary_without_interior_vertices() {
    let (positions, tetrahedra) = tetrahedral_block(2);
    let faces = mesh::tetrahedra_boundary_faces(&positions, &tetrahedra).unwrap();
    // 6 sides of 2x2 squares, 2 triangles each.
    assert_eq!(faces.len(), 6 * 4 * 2);
    let surface = TriangleMesh { vertices: positions.clone(), faces };
    assert_close(signed_volume(&surface), 8.0, 1e-14);
    let mesh = CollisionMesh::from_tetrahedra(&positions, &tetrahedra).unwrap();
    assert_eq!((mesh.num_vertices(), mesh.full_num_vertices()), (26, 27));
    assert!(!mesh.full_vertex_ids().contains(&13), "the centre vertex is interior");
    assert!(mesh.edge_face_adjacencies().to_vecs().iter().all(|faces| faces.len() == 2), "closed");
    assert_eq!(mesh.num_vertices() + mesh.num_faces(), mesh.num_edges() + 2, "Euler characteristic 2");
    assert_close(mesh.vertex_areas().iter().sum(), 24.0, 1e-14);
    assert!(
        matches!(CollisionMesh::from_tetrahedra(&positions, &[[0, 1, 2, 99]]), Err(Error::IndexOutOfRange { name, .. }) if name == "tetrahedra")
    );
    assert!(matches!(CollisionMesh::from_tetrahedra(&positions, &[[0, 1, 1, 2]]), Err(Error::OutOfRange { .. })));
    // A repeated tetrahedron (in any vertex order) would take its faces off the boundary.
    let mut repeated = tetrahedra.clone();
    let [a, b, c, d] = tetrahedra[3];
    repeated.push([b, c, a, d]);
    match mesh::tetrahedra_boundary_faces(&positions, &repeated) {
        Err(Error::OutOfRange { name, reason }) => {
            assert_eq!(name, "tetrahedra");
            assert!(reason.starts_with(&format!("rows 3 {:?} and {} ", tetrahedra[3], tetrahedra.len())), "{reason}");
        }
        other => panic!("expected an overlap error, got {other:?}"),
    }
    assert!(CollisionMesh::from_tetrahedra(&positions, &repeated).is_err());
}

// ---------------------------------------------------------------- planes, boundary, generators

#[test]
fn planes_are_normalized_checked_and_carried_by_the_mesh() {
    let plane = Plane::new(&[0.0, 1.0, 0.0], &[0.0, 2.0, 0.0]).unwrap();
    assert_eq!(plane.normal(), &[0.0, 1.0, 0.0]);
    assert_eq!(plane.signed_distance(&[5.0, 3.5, -1.0]), 2.5);
    assert!(matches!(Plane::new(&[0.0; 3], &[0.0; 3]), Err(Error::OutOfRange { name, .. }) if name == "normal"));
    assert!(matches!(Plane::new(&[0.0; 3], &[0.0, f64::NAN, 1.0]), Err(Error::NotFinite { .. })));
    assert!(matches!(Plane::new(&[0.0; 3], &[0.0, 1.0]), Err(Error::Shape { .. })));
    let line = Plane::new(&[0.0, -1.0], &[3.0, 4.0]).unwrap();
    assert_eq!((line.dim(), line.normal()), (2, &[0.6, 0.8][..]));
    let cube = collision_mesh(&io::read_ply(data("cube.ply")).unwrap());
    let cube = cube.with_planes([plane]).unwrap();
    assert_eq!(cube.planes().len(), 1);
    assert!(matches!(cube.with_planes([line]), Err(Error::Shape { name, .. }) if name == "plane"));
}

#[test]
fn boundary_vertices_are_the_border_of_an_open_sheet_and_none_of_a_closed_surface() {
    let sheet = collision_mesh(&generate::grid(4, 3));
    for v in 0..sheet.num_vertices() {
        let (i, j) = (v % 5, v / 5);
        assert_eq!(sheet.is_vertex_on_boundary(v), i == 0 || i == 4 || j == 0 || j == 3, "vertex {v}");
    }
    let sphere = collision_mesh(&generate::icosphere(2, 1.0));
    assert!((0..sphere.num_vertices()).all(|v| !sphere.is_vertex_on_boundary(v)));
    let polyline = CollisionMesh::new(vec![0., 0., 1., 0., 2., 0., 5., 5.], 2, vec![[0, 1], [1, 2]], vec![]).unwrap();
    assert_eq!((0..4).map(|v| polyline.is_vertex_on_boundary(v)).collect::<Vec<_>>(), vec![true, false, true, true]);
}

#[test]
fn generated_surfaces_have_the_documented_sizes_and_are_closed_and_outward() {
    for (mesh, vertices, euler) in [
        (generate::icosphere(5, 1.0), 10_242, 2),
        (generate::icosphere(6, 1.0), 40_962, 2),
        (generate::torus(128, 80, 1.0, 0.3), 10_240, 0),
        (generate::torus(256, 160, 1.0, 0.3), 40_960, 0),
    ] {
        assert_eq!(mesh.num_vertices(), vertices);
        let collision = collision_mesh(&mesh);
        assert_eq!(
            collision.num_vertices() as i64 - collision.num_edges() as i64 + collision.num_faces() as i64,
            euler
        );
        assert!(collision.edge_face_adjacencies().to_vecs().iter().all(|faces| faces.len() == 2));
        assert!(signed_volume(&mesh) > 0.0);
    }
    let sphere = generate::icosphere(5, 2.0);
    assert_close(signed_volume(&sphere), 4.0 / 3.0 * std::f64::consts::PI * 8.0, 2e-3);
    assert_eq!(generate::icosphere(3, 1.0), generate::icosphere(3, 1.0), "deterministic");
    let sheet = generate::grid(10, 20);
    assert_eq!((sheet.num_vertices(), sheet.faces.len()), (11 * 21, 400));
    assert_close(collision_mesh(&sheet).vertex_areas().iter().sum(), 1.0, 1e-14);
}
