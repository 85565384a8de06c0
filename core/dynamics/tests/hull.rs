//! The cube body cannot sink through the ground where its spikes miss it ("cube faces as
//! a fallback"): an upright lander dropped onto a small knob (a 3 cm sphere, gravity -z) lands on
//! its bottom face centre, between its spikes; the hull contact holds it. Tolerance: penetration
//! below 2 mm (a 1 kg lander at 1 cm/s on one 5000 N/m point: about v sqrt(m / k) = 0.14 mm).

mod common;

use common::{DT_S, SUBSTEPS};
use hopswarm_dynamics::{step, Actuation, LanderParams, LanderState};
use hopswarm_terrain::{GravityAt, SurfaceProbe, Terrain};
use nalgebra::{Point3, Unit, UnitQuaternion, Vector3};

#[derive(Debug)]
struct Knob {
    r: f64,
    g: f64,
}

impl Terrain for Knob {
    fn probe(&self, p: &Point3<f64>, max_dist_m: f64) -> Option<SurfaceProbe> {
        let d = p.coords.norm() - self.r;
        let n = Unit::try_new(p.coords, 1e-300).unwrap_or(Vector3::z_axis());
        (d <= max_dist_m).then(|| SurfaceProbe {
            distance_m: d,
            normal: n,
            point: Point3::from(n.into_inner() * self.r),
        })
    }
    fn gravity(&self, p: &Point3<f64>) -> GravityAt {
        GravityAt { potential: -self.g * p.z, accel: Vector3::new(0.0, 0.0, -self.g) }
    }
    fn spin(&self) -> Vector3<f64> {
        Vector3::zeros()
    }
}

#[test]
fn the_bottom_face_lands_on_a_knob_between_the_spikes() {
    let params = LanderParams::default();
    let terrain = Knob { r: 0.03, g: 1e-3 };
    let half = 0.5 * params.cube_side_m;
    let mut s = LanderState::new(&params, Point3::new(0.0, 0.0, 0.03 + half + 0.05), UnitQuaternion::identity());
    s.vel_m_s = Vector3::new(0.0, 0.0, -0.01);
    let (mut hull, mut spikes, mut pen) = (false, false, 0.0f64);
    for _ in 0..(20.0 / DT_S) as usize {
        let r = step(&mut s, &params, &Actuation::IDLE, &terrain, DT_S, SUBSTEPS);
        hull |= r.hull_touching;
        spikes |= r.spikes.iter().any(|sp| sp.touching);
        pen = pen.max(r.max_penetration_m);
    }
    let bottom = s.pos_m.z - half;
    eprintln!(
        "knob: hull contact {hull}, spikes touched {spikes}, max penetration {pen:.3e} m, bottom face at {bottom:.4} m"
    );
    assert!(hull && !spikes);
    assert!(pen < 2e-3, "penetration {pen}");
    assert!(bottom > 0.03 - 2e-3, "the face sank to {bottom}");
}
