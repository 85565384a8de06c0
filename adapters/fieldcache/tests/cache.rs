//! The cache's behaviour on a small body (the cube [-1, 1]^3 m with 0.25 m cells: built in
//! milliseconds): build then load, stale and corrupt files rebuilt, atomic writes, the key.

use std::path::Path;

use hopswarm_asteroid::{FastField, FastFieldParams, Mesh, Polyhedron, GRAVITATIONAL_CONSTANT};
use hopswarm_fieldcache::{cache_path, dir_from, load_or_build, load_or_build_with_outcome, CacheOutcome};

fn cube() -> (Mesh, Polyhedron) {
    let mesh = Mesh::cube(1.0).unwrap();
    let poly = Polyhedron::new(&mesh, 2100.0, GRAVITATIONAL_CONSTANT).unwrap();
    (mesh, poly)
}

fn params() -> FastFieldParams {
    FastFieldParams { cell_m: 0.25, near_m: 0.3, band_m: 0.5, depth_m: 0.1, far_m: 1e4 }
}

fn files(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    names
}

#[test]
fn builds_once_then_loads_the_same_bits() {
    let (mesh, poly) = cube();
    let tmp = tempfile::tempdir().unwrap();
    let (first, outcome) = load_or_build_with_outcome(&poly, &mesh, &params(), Some(tmp.path())).unwrap();
    let path = cache_path(tmp.path(), &first.key());
    assert_eq!(outcome, CacheOutcome::Built(path.clone()));
    // one file, no temporary left behind
    assert_eq!(files(tmp.path()), vec![path.file_name().unwrap().to_string_lossy().into_owned()]);
    let on_disk = std::fs::read(&path).unwrap();
    assert_eq!(on_disk, first.to_bytes());
    let (second, outcome) = load_or_build_with_outcome(&poly, &mesh, &params(), Some(tmp.path())).unwrap();
    assert_eq!(outcome, CacheOutcome::Loaded(path));
    assert_eq!(second.to_bytes(), on_disk);
    assert_eq!(second.accel_potential([1.1, 0.2, -0.4]), first.accel_potential([1.1, 0.2, -0.4]));
}

#[test]
fn other_parameters_or_density_get_their_own_file() {
    let (mesh, poly) = cube();
    let tmp = tempfile::tempdir().unwrap();
    load_or_build(&poly, &mesh, &params(), Some(tmp.path())).unwrap();
    let finer = FastFieldParams { cell_m: 0.2, ..params() };
    let (_, outcome) = load_or_build_with_outcome(&poly, &mesh, &finer, Some(tmp.path())).unwrap();
    assert!(matches!(outcome, CacheOutcome::Built(_)), "{outcome:?}");
    let denser = Polyhedron::new(&mesh, 3000.0, GRAVITATIONAL_CONSTANT).unwrap();
    let (_, outcome) = load_or_build_with_outcome(&denser, &mesh, &params(), Some(tmp.path())).unwrap();
    assert!(matches!(outcome, CacheOutcome::Built(_)), "{outcome:?}");
    assert_eq!(files(tmp.path()).len(), 3);
}

#[test]
fn corrupt_or_stale_files_are_rebuilt_and_replaced() {
    let (mesh, poly) = cube();
    let tmp = tempfile::tempdir().unwrap();
    let good = load_or_build(&poly, &mesh, &params(), Some(tmp.path())).unwrap().to_bytes();
    let path = cache_path(
        tmp.path(),
        &FastField::from_bytes(&good, &hopswarm_asteroid::FastFieldKey::new(&poly, &params())).unwrap().key(),
    );

    // a flipped bit
    let mut bad = good.clone();
    let mid = bad.len() / 2;
    bad[mid] ^= 1;
    std::fs::write(&path, &bad).unwrap();
    let (field, outcome) = load_or_build_with_outcome(&poly, &mesh, &params(), Some(tmp.path())).unwrap();
    assert_eq!(outcome, CacheOutcome::Rebuilt(path.clone()));
    assert_eq!(field.to_bytes(), good);
    assert_eq!(std::fs::read(&path).unwrap(), good);

    // truncated, empty, and a valid field for another density under this key's name (stale)
    let other = Polyhedron::new(&mesh, 1000.0, GRAVITATIONAL_CONSTANT).unwrap();
    let stale = FastField::build(&other, &mesh, &params()).unwrap().to_bytes();
    for contents in [&good[..100], &[][..], &stale[..]] {
        std::fs::write(&path, contents).unwrap();
        let (field, outcome) = load_or_build_with_outcome(&poly, &mesh, &params(), Some(tmp.path())).unwrap();
        assert_eq!(outcome, CacheOutcome::Rebuilt(path.clone()));
        assert_eq!(field.to_bytes(), good);
    }
    assert_eq!(files(tmp.path()).len(), 1);
}

#[test]
fn an_unwritable_directory_still_gives_a_field() {
    let (mesh, poly) = cube();
    let tmp = tempfile::tempdir().unwrap();
    // a file where the directory should be
    let blocked = tmp.path().join("not-a-dir");
    std::fs::write(&blocked, b"x").unwrap();
    let (field, outcome) = load_or_build_with_outcome(&poly, &mesh, &params(), Some(&blocked)).unwrap();
    assert_eq!(outcome, CacheOutcome::NotCached);
    assert!(field.accel_potential([1.2, 0.0, 0.0]).1[0] < 0.0);
}

#[test]
fn mismatched_polyhedron_and_mesh_is_an_error() {
    let (mesh, _) = cube();
    let tmp = tempfile::tempdir().unwrap();
    let scaled =
        Mesh::new(mesh.vertices().iter().map(|v| v.map(|x| 2.0 * x)).collect(), mesh.faces().to_vec()).unwrap();
    let poly = Polyhedron::new(&scaled, 2100.0, GRAVITATIONAL_CONSTANT).unwrap();
    let err = load_or_build(&poly, &mesh, &params(), Some(tmp.path())).unwrap_err();
    assert!(err.to_string().contains("the polyhedron was built from mesh"), "{err}");
    assert!(files(tmp.path()).is_empty());
}

#[test]
fn default_directory_precedence() {
    let s = |x: &str| Some(std::ffi::OsString::from(x));
    assert_eq!(dir_from(s("/a"), s("/x"), s("/h")), Some("/a".into()));
    assert_eq!(dir_from(None, s("/x"), s("/h")), Some("/x/hopswarm".into()));
    assert_eq!(dir_from(s(""), s(""), s("/h")), Some("/h/.cache/hopswarm".into()));
    assert_eq!(dir_from(None, None, None), None);
}
