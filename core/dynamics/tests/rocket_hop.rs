//! Rocket hops on the paper's test plate (Kalita et al. 2017, Sec. 5.1, Figs 7-8):
//! thrust 0.0445 N, Isp 370 s, a 1 kg lander carrying 20 mg of propellant, g = 1e-3 m/s^2.
//!
//! The lander starts still with its thrust axis tilted from the vertical and its lowest point just
//! touching the plate, fires until the tank is empty (the command stays on: the burn must stop by
//! itself), flies with the full contact model active, and touches down. Hop distance: horizontal
//! distance travelled by the centre of mass from the start to the touchdown, the instant the
//! lowest point meets the plate again (interpolated within the 10 ms step in which the first
//! contact appears). The attitude does not change in flight (thrust through the centre of mass),
//! so touchdown happens at the launch height of the centre of mass: the paper's ground-to-ground hop.

mod common;

use common::{flat, run, tilted_on_plate, DT_S};
use hopswarm_dynamics::{Actuation, LanderParams};

const PROPELLANT_KG: f64 = 20e-6;

/// A 1 kg lander (0.99998 kg dry + 20 mg) as in the paper.
fn paper_params() -> LanderParams {
    LanderParams { dry_mass_kg: 1.0 - PROPELLANT_KG, propellant_capacity_kg: PROPELLANT_KG, ..LanderParams::default() }
}

struct Hop {
    burn_s: f64,
    peak_speed_m_s: f64,
    distance_m: f64,
    flight_s: f64,
    apex_m: f64,
    final_mass_kg: f64,
}

fn hop(tilt_deg: f64) -> Hop {
    let params = paper_params();
    let terrain = flat(1e-3);
    let mut s = tilted_on_plate(&params, tilt_deg.to_radians());
    let z0 = s.pos_m.z;
    let mut burn_s = 0.0;
    let mut peak: f64 = 0.0;
    let mut apex: f64 = 0.0;
    let mut airborne = false;
    let mut prev = s;
    let mut distance = f64::NAN;
    let on = Actuation { thruster_on: true, ..Actuation::IDLE };
    let flight_s = run(
        &mut s,
        &params,
        &terrain,
        400.0,
        |_, _| on,
        |st, r, t| {
            if r.propellant_used_kg > 0.0 {
                burn_s = t;
            }
            peak = peak.max(st.vel_m_s.norm());
            apex = apex.max(st.pos_m.z - z0);
            if !r.touched_during_step {
                airborne = true;
            } else if airborne {
                // Touchdown within this step: interpolate the return of the centre of mass to z0.
                let f = ((prev.pos_m.z - z0) / (prev.pos_m.z - st.pos_m.z)).clamp(0.0, 1.0);
                let p = prev.pos_m + (st.pos_m - prev.pos_m) * f;
                distance = (p.x * p.x + p.y * p.y).sqrt();
                return true;
            }
            prev = *st;
            false
        },
    );
    Hop {
        burn_s,
        peak_speed_m_s: peak,
        distance_m: distance,
        flight_s,
        apex_m: apex,
        final_mass_kg: s.mass_kg(&params),
    }
}

/// Burn 1.631 s (20 mg at F / (Isp g0) = 1.226e-5 kg/s: resolution one 10 ms step), peak speed
/// 0.072 m/s +-2 % (paper Sec. 5.1: 0.07 m/s), a 23.5 deg tilt hops 3.8 m +-2 % (the paper's 3.8 m;
/// the angle, apex 2.16 m and flight 132 s derived here from that burn, the paper gives no angle).
#[test]
fn twenty_mg_at_23_5_deg_hops_3_8_m() {
    let h = hop(23.5);
    eprintln!(
        "23.5 deg: burn {:.3} s, peak {:.5} m/s, hop {:.4} m, apex {:.3} m, flight {:.1} s",
        h.burn_s, h.peak_speed_m_s, h.distance_m, h.apex_m, h.flight_s
    );
    assert!((h.burn_s - 1.631).abs() <= DT_S, "burn {} s", h.burn_s);
    assert!((h.peak_speed_m_s / 0.072 - 1.0).abs() <= 0.02, "peak {} m/s", h.peak_speed_m_s);
    assert!((h.distance_m / 3.8 - 1.0).abs() <= 0.02, "hop {} m", h.distance_m);
    assert!((h.apex_m / 2.16 - 1.0).abs() <= 0.02, "apex {} m", h.apex_m);
    assert!((h.flight_s / 132.0 - 1.0).abs() <= 0.02, "flight {} s", h.flight_s);
    assert!((h.final_mass_kg - (1.0 - PROPELLANT_KG)).abs() < 1e-15, "mass {}", h.final_mass_kg);
}

/// The longest 20 mg hop is 5.18 m +-2 % near 45 deg (derived from paper Sec. 5.1's 20 mg burn,
/// 0.0726 m/s, gravity acting during the burn): scanned in 1 deg steps.
#[test]
fn best_tilt_is_near_45_deg_and_hops_5_18_m() {
    let mut best = (0.0, 0.0);
    for deg in 38..=52 {
        let d = hop(deg as f64).distance_m;
        if d > best.1 {
            best = (deg as f64, d);
        }
    }
    eprintln!("best tilt {} deg: {:.4} m", best.0, best.1);
    assert!((best.0 - 45.0f64).abs() <= 2.0, "best tilt {} deg", best.0);
    assert!((best.1 / 5.18 - 1.0).abs() <= 0.02, "best hop {} m", best.1);
}
