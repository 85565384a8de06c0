//! Broken meshes fail on load with an error naming the first offending face, edge or vertex and
//! its line; tolerated OBJ forms load.

mod common;
use common::*;
use hopswarm_asteroid::{parse_obj, AsteroidError, FaceRef, Mesh, Polyhedron};

/// Castalia's OBJ text with line `line` (1-based) replaced by `with` (`None` deletes it).
fn castalia_edited(line: usize, with: Option<&str>) -> String {
    let text = read_data("castalia/castalia.obj");
    let mut out = String::new();
    for (i, l) in text.lines().enumerate() {
        if i + 1 == line {
            if let Some(w) = with {
                out.push_str(w);
                out.push('\n');
            }
        } else {
            out.push_str(l);
            out.push('\n');
        }
    }
    out
}

/// Face 17 of castalia.obj is on line 2070 (4 comment lines, 2048 vertices, then faces).
const FACE17_LINE: usize = 2070;

fn face17_corners() -> [u32; 3] {
    castalia_mesh().faces()[17]
}

fn castalia_err(text: &str) -> AsteroidError {
    let err = parse_obj(text, 1000.0).expect_err("broken mesh must be rejected");
    let msg = err.to_string();
    assert!(!msg.contains('\n'), "one-line message: {msg:?}");
    eprintln!("{msg}");
    err
}

#[test]
fn hole_names_a_face_and_the_open_edge() {
    let err = castalia_err(&castalia_edited(FACE17_LINE, None));
    let [a, b, c] = face17_corners();
    match &err {
        AsteroidError::OpenEdge { face, a: x, b: y } => {
            // Some neighbour of the deleted face has the edge the deleted face ran the other way.
            let open = [(b, a), (c, b), (a, c)];
            assert!(open.contains(&(*x, *y)), "{err}");
            assert!(face.line.is_some(), "{err}");
            assert!(err.to_string().contains(&format!("edge {x}-{y}")), "{err}");
        }
        other => panic!("expected OpenEdge, got {other}"),
    }
}

#[test]
fn flipped_face_is_named_with_its_line() {
    let [a, b, c] = face17_corners();
    let flipped = format!("f {} {} {}", a + 1, c + 1, b + 1);
    let err = castalia_err(&castalia_edited(FACE17_LINE, Some(&flipped)));
    assert!(
        matches!(err, AsteroidError::FlippedFace { face: FaceRef { index: 17, line: Some(FACE17_LINE) }, .. }),
        "{err}"
    );
    assert!(err.to_string().starts_with("face 17 (line 2070): flipped"), "{err}");
}

#[test]
fn duplicate_face_names_both_copies() {
    let [a, b, c] = face17_corners();
    let mut text = read_data("castalia/castalia.obj");
    text.push_str(&format!("f {} {} {}\n", b + 1, c + 1, a + 1)); // same triangle, rotated
    let err = castalia_err(&text);
    match err {
        AsteroidError::DuplicateFace { face, first, .. } => {
            assert_eq!(face.index, 4092);
            assert_eq!(first, FaceRef { index: 17, line: Some(FACE17_LINE) });
        }
        other => panic!("expected DuplicateFace, got {other}"),
    }
}

#[test]
fn nan_vertex_is_named_with_its_line() {
    // Vertex 5 is on line 10.
    let err = castalia_err(&castalia_edited(10, Some("v 0.1 nan 0.2")));
    assert!(err.to_string().starts_with("vertex 5 (line 10): coordinate NaN is not finite"), "{err}");
    let err = castalia_err(&castalia_edited(10, Some("v 0.1 inf 0.2")));
    assert!(matches!(err, AsteroidError::NonFiniteVertex { .. }), "{err}");
}

#[test]
fn index_out_of_range_is_named() {
    let err = castalia_err(&castalia_edited(FACE17_LINE, Some("f 1 2 2049")));
    assert_eq!(
        err,
        AsteroidError::IndexOutOfRange {
            face: FaceRef { index: 17, line: Some(FACE17_LINE) },
            index: 2049,
            vertex_count: 2048
        }
    );
    assert_eq!(err.to_string(), "face 17 (line 2070): vertex index 2049 is out of range (the mesh has 2048 vertices)");
    let err = castalia_err(&castalia_edited(FACE17_LINE, Some("f 0 2 3")));
    assert!(matches!(err, AsteroidError::IndexOutOfRange { index: 0, .. }), "{err}");
    let err = Mesh::new(vec![[0.0; 3]; 3], vec![[0, 1, 3]]).unwrap_err();
    assert_eq!(err.to_string(), "face 0: vertex index 3 is out of range (the mesh has 3 vertices)");
}

#[test]
fn degenerate_and_malformed_faces_are_named() {
    let err = castalia_err(&castalia_edited(FACE17_LINE, Some("f 5 5 7")));
    assert!(err.to_string().starts_with("face 17 (line 2070): degenerate triangle 4-4-6"), "{err}");
    let err = castalia_err(&castalia_edited(FACE17_LINE, Some("f 1 2 3 4")));
    assert!(matches!(err, AsteroidError::NotATriangle { corners: 4, .. }), "{err}");
    let err = castalia_err(&castalia_edited(FACE17_LINE, Some("f 1 x 3")));
    assert!(err.to_string().starts_with("line 2070: face corner \"x\""), "{err}");
    let err = castalia_err(&castalia_edited(10, Some("v 1 2")));
    assert!(err.to_string().starts_with("line 10: vertex has 2 coordinates"), "{err}");
    // Collinear corners: zero area.
    let v = vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]];
    let err = Mesh::new(v, vec![[0, 1, 2]]).unwrap_err();
    assert!(err.to_string().contains("zero area"), "{err}");
}

#[test]
fn inward_and_non_manifold_surfaces_are_rejected() {
    let cube = cube_mesh();
    let inward: Vec<[u32; 3]> = cube.faces().iter().map(|&[a, b, c]| [a, c, b]).collect();
    let err = Mesh::new(cube.vertices().to_vec(), inward).unwrap_err();
    assert!(matches!(err, AsteroidError::InwardSurface { face: FaceRef { index: 0, line: None }, .. }), "{err}");
    // Two cubes glued along one edge: that edge has four faces, so some directed edge repeats.
    let mut v = cube.vertices().to_vec();
    let mut f = cube.faces().to_vec();
    // The second cube [1, 3] x [1, 3] x [-1, 1] shares the edge x = y = 1 (vertices 3 and 7).
    let base = v.len() as u32;
    v.extend(cube.vertices().iter().map(|p| [p[0] + 2.0, p[1] + 2.0, p[2]]));
    let map = |i: u32| match i {
        0 => 3,
        4 => 7,
        _ => base + i,
    };
    f.extend(cube.faces().iter().map(|t| t.map(map)));
    let err = Mesh::new(v, f).unwrap_err();
    assert!(matches!(err, AsteroidError::DuplicateDirectedEdge { .. }), "{err}");
    assert!(err.to_string().contains("is used twice in the same direction"), "{err}");
    assert_eq!(Mesh::new(vec![], vec![]).unwrap_err(), AsteroidError::Empty);
}

#[test]
fn bad_parameters_are_rejected() {
    let tetra = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
    assert_eq!(parse_obj(tetra, 0.0).unwrap_err(), AsteroidError::BadScale(0.0));
    let mesh = parse_obj(tetra, 1.0).unwrap();
    assert!(matches!(Polyhedron::new(&mesh, -1.0, 1.0), Err(AsteroidError::BadDensity(_))));
    assert!(matches!(Polyhedron::new(&mesh, f64::NAN, 1.0), Err(AsteroidError::BadDensity(_))));
    assert!(matches!(Polyhedron::new(&mesh, 1.0, 0.0), Err(AsteroidError::BadGravitationalConstant(_))));
}

/// `f a/b/c`, `f a//c`, negative indices, comments, CRLF line ends, `vn`/`vt`/`o`/`g`/`s` lines and
/// extra vertex values load as the plain form does.
#[test]
fn tolerated_obj_forms_give_the_same_mesh() {
    let plain = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
    let fancy = "# a tetrahedron\r\no tetra\r\nv 0 0 0 1.0\r\nv 1 0 0 # corner\r\nv 0 1 0 0.5 0.5 0.5\r\n\
                 v 0 0 1\r\nvn 0 0 1\r\nvt 0 0\r\ng all\r\ns off\r\n\r\nf 1/1/1 3/1/1 2/1/1\r\nf 1//1 2//1 4//1\r\n\
                 f -4 -1 -2\r\nf 2/1 3/1 4/1\r\n";
    assert_eq!(parse_obj(plain, 1.0).unwrap(), parse_obj(fancy, 1.0).unwrap());
    let km = parse_obj(plain, 1000.0).unwrap();
    assert_eq!(km.vertices()[3], [0.0, 0.0, 1000.0]);
}
