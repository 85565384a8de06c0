//! The fast field against the exact one on Castalia: the 1e-4 band 0-100 m above the surface, no NaN on the
//! mesh's own vertices, edges and faces, the fallbacks, serialisation and determinism.
//!
//! Expected values come from `Polyhedron` (validated in `castalia_reference.rs`,
//! `esa_cross_check.rs` and against 40-digit arithmetic to 2e-14); the tolerance, 1e-4 relative
//! in `|a_fast - a_exact| / |a_exact|`, is the bound `docs/model.md` states for the fast field.

mod common;

use std::sync::OnceLock;

use common::{castalia, castalia_mesh, norm, offset, surface_point, SplitMix64, CASTALIA_DENSITY};
use hopswarm_asteroid::{AsteroidError, FastField, FastFieldKey, FastFieldParams, GravityField, Mesh, Polyhedron};

/// Issue 3's acceptance bound on the acceleration's relative error in the 0-100 m band.
const BAND_TOLERANCE: f64 = 1e-4;

struct Fixture {
    mesh: Mesh,
    exact: Polyhedron,
    fast: FastField,
}

/// Built once per test binary (about 10 s in release on 2 cores) and shared by the tests.
fn fixture() -> &'static Fixture {
    static F: OnceLock<Fixture> = OnceLock::new();
    F.get_or_init(|| {
        let mesh = castalia_mesh();
        let exact = castalia();
        let start = std::time::Instant::now();
        let fast = FastField::build(&exact, &mesh, &FastFieldParams::default()).unwrap();
        eprintln!("fast field built in {:.1} s: {:?}", start.elapsed().as_secs_f64(), fast.stats());
        Fixture { mesh, exact, fast }
    })
}

fn rel_accel(got: [f64; 3], want: [f64; 3]) -> f64 {
    norm([got[0] - want[0], got[1] - want[1], got[2] - want[2]]) / norm(want)
}

#[derive(Default)]
struct Errors {
    max: f64,
    sum: f64,
    n: usize,
    at: String,
    max_potential: f64,
    sum_potential: f64,
}

impl Errors {
    fn see(&mut self, fix: &Fixture, p: [f64; 3], what: impl FnOnce() -> String) {
        let (u, a) = fix.fast.accel_potential(p);
        let (u0, a0) = fix.exact.accel_potential(p);
        assert!(u.is_finite() && a.iter().all(|x| x.is_finite()), "non-finite at {p:?} ({})", what());
        let e = rel_accel(a, a0);
        let eu = ((u - u0) / u0).abs();
        if e > self.max {
            self.max = e;
            self.at = format!("{p:?} ({})", what());
        }
        self.max_potential = self.max_potential.max(eu);
        self.sum += e;
        self.sum_potential += eu;
        self.n += 1;
    }
    fn report(&self, name: &str) {
        eprintln!(
            "{name}: {} points, acceleration max {:.3e} mean {:.3e} (max at {}); potential max {:.3e} mean {:.3e}",
            self.n,
            self.max,
            self.sum / self.n as f64,
            self.at,
            self.max_potential,
            self.sum_potential / self.n as f64
        );
    }
}

#[test]
fn band_0_to_100_m_within_1e_4() {
    let fix = fixture();
    let mut rng = SplitMix64(0xfa57_f1e1d);
    let mut band = Errors::default();
    let mut uncovered = 0;
    // 12,000 points at U(0, 100) m along the outward normal above area-weighted random surface
    // points, and 2,000 exactly on the surface
    for i in 0..14_000 {
        let (q, n) = surface_point(&fix.mesh, &mut rng);
        let h = if i < 12_000 { rng.range(0.0, 100.0) } else { 0.0 };
        let p = offset(q, n, h);
        uncovered += usize::from(!fix.fast.covers(p));
        band.see(fix, p, || format!("{h:.2} m above the surface"));
    }
    band.report("band 0-100 m");
    assert_eq!(uncovered, 0, "band points outside the interpolated cells (they would be exact)");
    assert!(band.max <= BAND_TOLERANCE, "max relative acceleration error {:.3e} at {}", band.max, band.at);
}

#[test]
fn finite_and_accurate_on_vertices_edges_and_faces() {
    let fix = fixture();
    let mut errs = Errors::default();
    let v = fix.mesh.vertices();
    for (i, &p) in v.iter().enumerate() {
        errs.see(fix, p, || format!("vertex {i}"));
    }
    let mid = |a: [f64; 3], b: [f64; 3]| std::array::from_fn(|k| 0.5 * (a[k] + b[k]));
    for (f, tri) in fix.mesh.faces().iter().enumerate() {
        let [a, b, c] = tri.map(|i| v[i as usize]);
        errs.see(fix, std::array::from_fn(|k| (a[k] + b[k] + c[k]) / 3.0), || format!("centroid of face {f}"));
        for (x, y) in [(tri[0], tri[1]), (tri[1], tri[2]), (tri[2], tri[0])] {
            if x < y {
                errs.see(fix, mid(v[x as usize], v[y as usize]), || format!("midpoint of edge {x}-{y}"));
            }
        }
    }
    errs.report("vertices, edge midpoints, face centroids");
    assert!(errs.max <= BAND_TOLERANCE, "max relative acceleration error {:.3e} at {}", errs.max, errs.at);
}

#[test]
fn fallbacks_inside_high_and_far() {
    let fix = fixture();
    // Deep inside and 500 m up: not interpolated, the exact field bit for bit.
    for p in [[0.0, 0.0, 0.0], [0.0, 0.0, 1000.0], [3000.0, -2000.0, 500.0]] {
        assert!(!fix.fast.covers(p), "{p:?}");
        assert_eq!(fix.fast.accel_potential(p), fix.exact.accel_potential(p), "{p:?}");
    }
    // Beyond far_m (1000 km): a point mass, within (R / r)^2 ~ 1e-6 of the exact field.
    let p = [2.0e6, 1.0e6, -0.5e6];
    let (u, a) = fix.fast.accel_potential(p);
    let (u0, a0) = fix.exact.accel_potential(p);
    assert!(((u - u0) / u0).abs() < 1e-6 && rel_accel(a, a0) < 1e-6, "{u} {u0} {a:?} {a0:?}");
    // Debug stays short (the key and the sizes, not the cells).
    let debug = format!("{:?}", fix.fast);
    assert!(debug.len() < 1000 && debug.contains("cells"), "{debug}");
    // Through the trait object too.
    let field: &dyn GravityField = &fix.fast;
    assert_eq!(field.accel_potential([0.0, 0.0, 1000.0]), fix.exact.accel_potential([0.0, 0.0, 1000.0]));
}

#[test]
fn bytes_round_trip_bit_exact_and_mismatches_are_refused() {
    let fix = fixture();
    let bytes = fix.fast.to_bytes();
    let key = fix.fast.key();
    let back = FastField::from_bytes(&bytes, &key).unwrap();
    assert!(back.to_bytes() == bytes, "to_bytes(from_bytes(b)) != b");
    let mut rng = SplitMix64(7);
    for _ in 0..500 {
        let (q, n) = surface_point(&fix.mesh, &mut rng);
        let p = offset(q, n, rng.range(-5.0, 150.0));
        let (a, b) = (fix.fast.accel_potential(p), back.accel_potential(p));
        assert!(a.0.to_bits() == b.0.to_bits() && (0..3).all(|k| a.1[k].to_bits() == b.1[k].to_bits()), "{p:?}");
    }

    let refuse = |bytes: &[u8], key: &FastFieldKey, want: &str| {
        let err = FastField::from_bytes(bytes, key).unwrap_err();
        assert!(err.to_string().contains(want), "expected `{want}`, got `{err}`");
        err
    };
    let other = |f: &dyn Fn(&mut FastFieldKey)| {
        let mut k = key;
        f(&mut k);
        k
    };
    let e = refuse(&bytes, &other(&|k| k.mesh_hash ^= 1), "mesh hash");
    assert!(matches!(e, AsteroidError::FieldMismatch { what: "mesh hash", .. }));
    refuse(&bytes, &other(&|k| k.density_kg_m3 = 2000.0), "density");
    refuse(&bytes, &other(&|k| k.gravitational_constant = 6.67e-11), "gravitational constant");
    refuse(&bytes, &other(&|k| k.params.near_m = 25.0), "near_m");
    refuse(&bytes, &other(&|k| k.params.cell_m = 10.0), "cell_m");
    // corrupt data: one flipped bit anywhere is caught by the checksum
    for at in [20, bytes.len() / 3, bytes.len() - 100, bytes.len() - 1] {
        let mut bad = bytes.clone();
        bad[at] ^= 0x10;
        refuse(&bad, &key, "checksum mismatch");
    }
    refuse(&bytes[..bytes.len() / 2], &key, "checksum mismatch");
    refuse(&bytes[..10], &key, "bad magic");
    refuse(b"not a field at all, just text", &key, "bad magic");
    let mut newer = bytes.clone();
    newer[8..12].copy_from_slice(&99u32.to_le_bytes());
    refuse(&newer, &key, "format version 99");
}

#[test]
fn build_is_deterministic_whatever_the_thread_count() {
    // A thinner band than the default keeps this test short; the code path is the same.
    let params = FastFieldParams { band_m: 15.0, ..FastFieldParams::default() };
    let fix = fixture();
    let build = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| FastField::build(&fix.exact, &fix.mesh, &params).unwrap().to_bytes())
    };
    let one = build(1);
    let three = build(3);
    assert!(one == three, "1 thread and 3 threads give different fields");
    let key = FastFieldKey::new(&fix.exact, &params);
    assert_eq!(FastField::from_bytes(&one, &key).unwrap().to_bytes(), one);
}

#[test]
fn bad_inputs_are_refused() {
    let fix = fixture();
    let err = FastField::build(&fix.exact, &fix.mesh, &FastFieldParams { cell_m: -1.0, ..Default::default() });
    assert!(matches!(err, Err(AsteroidError::BadFieldParam { name: "cell_m", .. })), "{err:?}");
    let cube = common::cube_mesh();
    let err = FastField::build(&fix.exact, &cube, &FastFieldParams::default()).unwrap_err();
    assert!(matches!(err, AsteroidError::MeshMismatch { .. }), "{err}");
}

#[test]
fn a_cube_scaled_down_works_the_same() {
    // The cube [-1, 1]^3 m with cells of 0.1 m: the same error measure in a 0-0.5 m band, and
    // finite on its corners and edges (where the exact field is known in closed form, see
    // cube_reference.rs).
    let mesh = common::cube_mesh();
    let exact = Polyhedron::new(&mesh, CASTALIA_DENSITY, hopswarm_asteroid::GRAVITATIONAL_CONSTANT).unwrap();
    let params = FastFieldParams { cell_m: 0.1, near_m: 0.15, band_m: 0.6, depth_m: 0.1, far_m: 1e4 };
    let fast = FastField::build(&exact, &mesh, &params).unwrap();
    let fix = Fixture { mesh, exact, fast };
    let mut rng = SplitMix64(3);
    let mut errs = Errors::default();
    for _ in 0..2000 {
        let (q, n) = surface_point(&fix.mesh, &mut rng);
        let h = rng.range(0.0, 0.5);
        errs.see(&fix, offset(q, n, h), || format!("{h:.3} m above the cube"));
    }
    for p in [[1.0, 1.0, 1.0], [1.0, 0.0, 1.0], [-1.0, 0.3, 1.0], [0.0, 0.0, 1.0]] {
        errs.see(&fix, p, || "corner, edge or face".into());
    }
    errs.report("cube, 0-0.5 m band");
    assert!(errs.max <= BAND_TOLERANCE, "max relative acceleration error {:.3e} at {}", errs.max, errs.at);
}
