//! Drop tests of the contact laws (`hopswarm_dynamics::drop`) on the scenario's default lander, as
//! the world builds it (`hopswarm_world::rigid::lander_params`), and its bouncing on a Ryugu-like
//! surface against MASCOT's.
//!
//! The restitution of a drop is taken without gravity, so that only the contact law acts between
//! touchdown and lift-off; `hopswarm contact` prints the same table and draws the curve of
//! `docs/model.md` Sec. 2.3.

use hopswarm_dynamics::drop::{bounces, restitution, Landing};
use hopswarm_dynamics::LanderParams;

/// The default lander with the default `[contact]` table, or with `model = "..."`.
fn params(model: Option<&str>) -> LanderParams {
    let contact = model.map_or(String::new(), |m| format!("[contact]\nmodel = \"{m}\"\n"));
    let text = format!("name = \"drop\"\nlanders = 1\nsteps = 1\n[dynamics]\nmodel = \"rigid_body\"\n{contact}");
    hopswarm_world::rigid::lander_params(&hopswarm_scenario::Scenario::from_toml(&text, "drop.toml").unwrap())
}

/// The drop speeds, m/s.
const SPEEDS_M_S: [f64; 5] = [0.01, 0.03, 0.1, 0.3, 1.0];

/// `(flat on four spikes, on one spike)` at each of [`SPEEDS_M_S`], printed.
fn curve(p: &LanderParams, name: &str) -> Vec<(f64, f64)> {
    SPEEDS_M_S
        .iter()
        .map(|&v| {
            let e = |l| restitution(p, l, v).unwrap_or_else(|| panic!("{name}: no lift-off at {v} m/s"));
            let (four, one) = (e(Landing::Flat), e(Landing::OneSpike));
            eprintln!("{name}: drop at {v:5.2} m/s: e = {four:.3} flat on four spikes, {one:.3} on one spike");
            (four, one)
        })
        .collect()
}

/// Issue 20's band for a flat four-spike landing on regolith at 0.1 to 1 m/s: 0.2-0.5, between
/// regolith simulants in microgravity (e about 0.05, Colwell & Taylor 1999, Icarus 138, 241) and
/// bare rock (0.83 +- 0.06 for 1 m granite spheres, Durda et al. 2011, Icarus 211, 849).
/// Measured with the defaults: 0.23 flat and 0.35 on one spike from 0.1 to 1 m/s, 0.31 and 0.38
/// at 0.01 m/s: at a few mm/s the tips barely load past the yield force and the ground answers
/// elastically. (That departs from regolith simulants, which at low speed keep the impactor:
/// Colwell 2003 saw no rebound below about 20 cm/s. This law has no cohesion or adhesion.)
#[test]
fn the_regolith_law_rebounds_within_the_granular_band_and_more_below_its_yield() {
    let rows = curve(&params(None), "regolith");
    for (v, &(four, one)) in SPEEDS_M_S.iter().zip(&rows) {
        if *v >= 0.1 {
            assert!((0.2..=0.5).contains(&four), "flat at {v} m/s: {rows:?}");
        }
        assert!(one > four && one < 1.0, "one spike at {v} m/s rebounds more than four: {rows:?}");
        // the restitution does not grow with the speed (the touchdown's phase in a substep
        // scatters it by about 0.01)
        assert!(four <= rows[0].0 + 0.01, "flat at {v} m/s: {rows:?}");
    }
    assert!(rows[0].0 > rows[4].0 + 0.05, "softer at low speed, where the ground does not yield: {rows:?}");
}

/// The paper's spring-damper (kept as `[contact] model = "spring_damper"`): 0.46-0.47 flat on
/// four spikes and 0.67 on one spike, at every speed (measured; a linear law's restitution does
/// not depend on the speed; the touchdown's phase in a substep scatters it by about 0.01).
#[test]
fn the_spring_damper_restitution_is_the_same_at_every_speed_and_higher_on_one_spike() {
    let rows = curve(&params(Some("spring_damper")), "spring_damper");
    for &(four, single) in &rows {
        assert!(0.0 < four && four < 1.0 && 0.0 < single && single < 1.0, "{rows:?}");
        assert!((four - rows[0].0).abs() < 0.02, "flat landings: {rows:?}");
        assert!(single > four, "one spike rebounds more than four: {rows:?}");
    }
}

/// MASCOT on Ryugu (Scholten et al. 2019, A&A, doi:10.1051/0004-6361/201936757, abstract): a free
/// fall of 350 s from about 41 m to its first contact, then 663 s of bouncing over four
/// intermediate contacts to rest; path reconstructed to about 0.1 m (1 sigma). Its per-contact
/// velocities are in the paper's body, which we could not obtain, so this compares the whole
/// sequence's duration. On a sphere of Ryugu's volume-equivalent radius (448 m) with
/// GM = 30.0 m^3/s^2 and a 7.63 h spin (Watanabe et al. 2019, Science 364, 268) the effective
/// gravity runs from 1.26e-4 m/s^2 at the equator to 1.49e-4 at the poles, 1.3e-4 at 22 deg
/// latitude, near MASCOT's site; with 1.3e-4 the fall's 41 m in 350 s gives a touchdown at
/// `41/350 + g 350/2` = 0.14 m/s. Our 1 kg spiked cube dropped flat at that speed onto flat
/// regolith under 1.3e-4 m/s^2 must rest 663 s +- 10 % after its first contact: Ryugu's range of
/// gravity moves the result by about +-7 % (measured: 708 s at 1.26e-4, 616 s at 1.49e-4). The
/// default hardening (1750 N/m) was chosen so that it does (measured 691 s): this is the law's
/// calibration, kept as a test. Not represented: MASCOT's first contact was with a boulder (Ho et
/// al. 2021, Planet. Space Sci. 200, 105200), it weighs 10 kg, has no spikes and moved sideways.
#[test]
fn a_lander_dropped_like_mascot_bounces_about_as_long_as_mascot_did() {
    let g = 1.3e-4;
    let v_in = 41.0 / 350.0 + g * 350.0 / 2.0;
    let b = bounces(&params(None), g, v_in, 3000.0);
    let first = b.first().expect("it lands");
    let last = b.last().expect("it lands");
    assert_eq!(last.v_out_m_s, 0.0, "still bouncing after 3000 s: {b:?}");
    let bouncing_s = last.touchdown_s - first.touchdown_s;
    eprintln!(
        "touchdown at {v_in:.3} m/s, first rebound {:.4} m/s (e {:.2}), {} contacts, rest {bouncing_s:.0} s after \
         the first contact (MASCOT: 663 s)",
        first.v_out_m_s,
        first.v_out_m_s / first.v_in_m_s,
        b.len()
    );
    assert!((bouncing_s - 663.0).abs() <= 0.1 * 663.0, "bounced {bouncing_s:.0} s: {b:?}");
}

mod collisions {
    //! Issue 20, item 4: two landers collide in the world (`hopswarm_world::collide`), in free
    //! space above a plate without gravity, head on and glancing.

    use std::sync::Arc;

    use hopswarm_dynamics::{angular_momentum_com, energy, LanderParams, LanderState};
    use hopswarm_proto::Actuation;
    use hopswarm_terrain::{FlatTerrain, SiteFrame, Terrain};
    use hopswarm_world::rigid::{RigidSetup, RigidWorld};
    use nalgebra::{Point3, UnitQuaternion, Vector3};

    /// Two default landers 5 m above a plate without gravity, at `a` and `b` in attitudes `qa`,
    /// `qb`, moving at `va`, `vb`, flown until they separate; the world after.
    fn collide(
        scenario_extra: &str,
        (a, qa, va): (Point3<f64>, UnitQuaternion<f64>, Vector3<f64>),
        (b, qb, vb): (Point3<f64>, UnitQuaternion<f64>, Vector3<f64>),
    ) -> (RigidWorld, RigidWorld) {
        let text = format!(
            "name = \"collide\"\nlanders = 2\nsteps = 1\n[dynamics]\nmodel = \"rigid_body\"\n[terrain]\nkind = \"flat\"\n{scenario_extra}"
        );
        let s = hopswarm_scenario::Scenario::from_toml(&text, "collide.toml").unwrap();
        let plate = FlatTerrain::new(0.0);
        let site = SiteFrame::new(&plate, &Vector3::z()).unwrap();
        let setup = RigidSetup { terrain: Arc::new(plate), site, description: "plate, g = 0".into(), shape: None };
        let mut w = RigidWorld::new(&s, "collide.toml", setup, &[[0.0, 0.0], [1.0, 0.0]]).unwrap();
        let p = w.params;
        let place = |pos, q, v| {
            let mut st = LanderState::new(&p, pos, q);
            st.vel_m_s = v;
            st
        };
        w.states = vec![place(a, qa, va), place(b, qb, vb)];
        let before = w.clone();
        let idle = [Actuation::default(); 2];
        let mut touched = false;
        for _ in 0..200 {
            w.advance(&idle, 0.1);
            let now = w.logs.iter().all(|l| l.lander_contact_steps > 0);
            if touched && (w.states[0].pos_m - w.states[1].pos_m).norm() > 0.5 {
                break;
            }
            touched |= now;
        }
        assert!(touched, "the landers met");
        (before, w)
    }

    /// Linear momentum, angular momentum about the origin (bodies and wheels) and kinetic energy
    /// of the two landers.
    fn totals(w: &RigidWorld) -> (Vector3<f64>, Vector3<f64>, f64) {
        let t: &dyn Terrain = w.setup.terrain.as_ref();
        let p: &LanderParams = &w.params;
        let mut out = (Vector3::zeros(), Vector3::zeros(), 0.0);
        for st in &w.states {
            let m = st.mass_kg(p);
            out.0 += st.vel_m_s * m;
            out.1 += st.pos_m.coords.cross(&(st.vel_m_s * m)) + angular_momentum_com(st, p, t);
            out.2 += energy(st, p, t).kinetic_j;
        }
        out
    }

    /// Head on, a spike tip of one on the middle of the other's face, along the line of the
    /// centres: a single linear spring-dashpot (k = 5000 N/m, c = 20 N s/m, the reduced mass
    /// m/2), which lets go when its force would pull. Its restitution, Schwager & Poeschel 2007
    /// (Granular Matter 9, 465), `e = exp(-(b/w) (pi - atan(2 b w / (w^2 - b^2))))` with
    /// `b = c / 2 m_eff`, `w = sqrt(k / m_eff - b^2)`, is 0.572; measured 0.566 (-0.9 %: the
    /// substeps' discretisation), asserted within 2 %. Momentum is conserved to rounding.
    #[test]
    fn a_head_on_collision_rebounds_as_the_dashpot_says_and_conserves_momentum() {
        let p = hopswarm_world::rigid::lander_params(
            &hopswarm_scenario::Scenario::from_toml(
                "name = \"x\"\nlanders = 2\nsteps = 1\n[dynamics]\nmodel = \"rigid_body\"\n",
                "x.toml",
            )
            .unwrap(),
        );
        // lander a's spike along (+1, +1, +1) turned onto +x
        let tip = (0..8).map(|i| p.spike_tip_body_m(i)).find(|t| t.iter().all(|c| *c > 0.0)).unwrap();
        let qa = UnitQuaternion::rotation_between(&tip, &Vector3::x()).unwrap();
        let v = 0.05;
        let (before, after) = collide(
            "",
            (Point3::new(-0.3, 0.0, 5.0), qa, Vector3::new(v, 0.0, 0.0)),
            (Point3::new(0.3, 0.0, 5.0), UnitQuaternion::identity(), Vector3::new(-v, 0.0, 0.0)),
        );
        let (p0, l0, _) = totals(&before);
        let (p1, l1, _) = totals(&after);
        assert!((p1 - p0).norm() < 1e-14, "momentum {p0:?} -> {p1:?}");
        assert!((l1 - l0).norm() < 1e-14, "angular momentum {l0:?} -> {l1:?}");
        let m = after.states[0].mass_kg(&after.params);
        let m_eff = m * m / (m + m);
        let (k, c) = (after.params.contact.normal_stiffness_n_per_m, after.params.contact.normal_damping_n_s_per_m);
        let b = c / (2.0 * m_eff);
        let w = (k / m_eff - b * b).sqrt();
        let expected = (-(b / w) * (std::f64::consts::PI - (2.0 * b * w / (w * w - b * b)).atan())).exp();
        let rel = |s: &RigidWorld| (s.states[1].vel_m_s - s.states[0].vel_m_s).x;
        let e = -rel(&after) / rel(&before);
        eprintln!("head-on: e = {e:.4} (Schwager & Poeschel: {expected:.4})");
        assert!((e - expected).abs() < 0.02 * expected, "restitution {e} against {expected}");
        // straight along the line of centres: nothing turns, nothing moves sideways
        for st in &after.states {
            assert!(st.omega_body_rad_s.norm() < 1e-9 && st.vel_m_s.yz().norm() < 1e-9, "{st:?}");
        }
    }

    /// Glancing: the cubes meet edge on, 6 cm off centre, so the contact turns both and friction
    /// acts. Linear and angular momentum are conserved to rounding; kinetic energy is lost (58 %);
    /// with the damper and friction off the same collision gives back its energy within 1 %
    /// (measured +0.27 %: the springs store and return it; a penalty contact that begins inside
    /// a substep starts up to `v h` deep, `k (v h)^2 / 2` of energy per point, about 1e-5 J here
    /// against 2.5e-3 J), so what is lost is what the law's dissipative terms take.
    #[test]
    fn a_glancing_collision_conserves_momentum_and_loses_energy_only_to_the_dampers_and_friction() {
        let approach = |extra: &str| {
            collide(
                extra,
                (Point3::new(-0.3, 0.0, 5.0), UnitQuaternion::identity(), Vector3::new(0.05, 0.0, 0.0)),
                (
                    Point3::new(0.3, 0.06, 5.0),
                    UnitQuaternion::from_euler_angles(0.0, 0.0, 0.3),
                    Vector3::new(-0.05, 0.0, 0.0),
                ),
            )
        };
        let (before, after) = approach("");
        let (p0, l0, e0) = totals(&before);
        let (p1, l1, e1) = totals(&after);
        assert!((p1 - p0).norm() < 1e-14, "momentum {p0:?} -> {p1:?}");
        assert!((l1 - l0).norm() < 1e-14, "angular momentum {l0:?} -> {l1:?}");
        let spun = after.states.iter().map(|s| s.omega_body_rad_s.norm()).fold(0.0, f64::max);
        assert!(spun > 1e-3, "an off-centre contact turns the landers ({spun} rad/s)");
        let lost = 1.0 - e1 / e0;
        eprintln!("glancing: kinetic energy lost {:.1} %, largest spin {spun:.3} rad/s", 100.0 * lost);
        assert!(lost > 0.05, "the dampers and friction take energy ({lost})");
        let (before, after) =
            approach("[contact]\nmodel = \"spring_damper\"\ndamping_n_s_per_m = 0.0\nfriction_mu = 0.0\n");
        let (e0, e1) = (totals(&before).2, totals(&after).2);
        eprintln!("glancing, elastic: kinetic energy {e0} -> {e1} J");
        assert!((e1 / e0 - 1.0).abs() < 1e-2, "elastic: kinetic energy {e0} -> {e1}");
    }
}
