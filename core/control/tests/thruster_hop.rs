//! The thruster hop planner against figures derived from Kalita et al. 2017, Sec. 5.1 (0.0445 N,
//! Isp 370 s, 1 kg, 20 mg, a 3.8 m hop at g = 1e-3 m/s^2, peak speed 0.07 m/s) and an
//! independent ballistic check: an RK4 integration of the burn (constant thrust, falling mass,
//! gravity on) and of the flight in the same uniform field, landing on the tangent plane.

use hopswarm_control::{
    plan_thruster_hop, HopLimit, HopSite, LaunchAngle, ThrusterHopPlan, ThrusterHopRequest, ThrusterParams,
};
use nalgebra::{Unit, UnitQuaternion, Vector3};

const MG: f64 = 1e-6;

fn flat(g: f64) -> HopSite {
    HopSite {
        gravity_m_s2: Vector3::new(0.0, 0.0, -g),
        up: Vector3::z_axis(),
        position_m: Vector3::new(10.0, -3.0, 0.0),
        escape_speed_m_s: 1.0,
    }
}

/// Flies `plan` with RK4 (burn at 1 ms, flight at 10 ms, the touchdown interpolated on the
/// quadratic of the last step): landing point relative to the start, flight time, apex, peak speed.
fn fly(
    site: &HopSite,
    thruster: &ThrusterParams,
    mass_kg: f64,
    plan: &ThrusterHopPlan,
) -> (Vector3<f64>, f64, f64, f64) {
    let g = site.gravity_m_s2;
    let up = site.up.into_inner();
    let mdot = thruster.thrust_n / (thruster.isp_s * 9.80665);
    let u = plan.thrust_dir.into_inner();
    // `burning` is decided per step (steps end exactly at burnout), so RK4's end-of-step stage
    // of the last burn step still sees the thrust
    let accel = |t: f64, burning: bool| -> Vector3<f64> {
        if burning {
            g + u * (thruster.thrust_n / (mass_kg - mdot * t))
        } else {
            g
        }
    };
    let (mut x, mut v, mut t) = (Vector3::zeros(), Vector3::zeros(), 0.0);
    let (mut apex, mut peak) = (0.0f64, 0.0f64);
    loop {
        let burning = t < plan.burn_s;
        let h = if burning { (plan.burn_s - t).min(1e-3) } else { 1e-2 };
        let (k1x, k1v) = (v, accel(t, burning));
        let (k2x, k2v) = (v + k1v * (h / 2.0), accel(t + h / 2.0, burning));
        let (k3x, k3v) = (v + k2v * (h / 2.0), accel(t + h / 2.0, burning));
        let (k4x, k4v) = (v + k3v * h, accel(t + h, burning));
        let x1 = x + (k1x + k2x * 2.0 + k3x * 2.0 + k4x) * (h / 6.0);
        let v1 = v + (k1v + k2v * 2.0 + k3v * 2.0 + k4v) * (h / 6.0);
        if !burning && x1.dot(&up) < 0.0 {
            // ballistic: x(s) = x + v s + g s^2 / 2 exactly; solve up . x(s) = 0
            let (a, b, c) = (0.5 * g.dot(&up), v.dot(&up), x.dot(&up));
            let s = (-b - (b * b - 4.0 * a * c).sqrt()) / (2.0 * a);
            let land = x + v * s + g * (0.5 * s * s);
            return (land - up * land.dot(&up), t + s, apex, peak);
        }
        x = x1;
        v = v1;
        t = if burning && h == plan.burn_s - t { plan.burn_s } else { t + h };
        apex = apex.max(x.dot(&up));
        peak = peak.max(v.norm());
    }
}

#[test]
fn twenty_milligrams_burn_1_631_s_for_0_0726_m_s() {
    // Derived from paper Sec. 5.1: mass flow F / (Isp g0) = 1.226e-5 kg/s, burn 20 mg / mdot =
    // 1.631 s, delta-v Isp g0 ln(m0 / m1) = 0.0726 m/s, peak speed 0.0718-0.0722 m/s (paper: 0.07).
    // Tolerance: the printed digits (half a unit of the last); peak in the range.
    let t = ThrusterParams::default();
    assert!((t.mass_flow_kg_s() - 1.226e-5).abs() <= 0.0005e-5);
    let req = ThrusterHopRequest {
        launch: LaunchAngle::Propellant { propellant_kg: 20.0 * MG, lofted: true },
        ..ThrusterHopRequest::new(Vector3::new(3.8, 0.0, 0.0), 1.0, 50.0 * MG)
    };
    let site = flat(1e-3);
    let plan = plan_thruster_hop(&site, &t, &req, &UnitQuaternion::identity()).unwrap();
    assert!((plan.burn_s - 1.631).abs() <= 0.0005, "{}", plan.burn_s);
    assert!((plan.delta_v_m_s - 0.0726).abs() <= 0.00005, "{}", plan.delta_v_m_s);
    assert!((plan.propellant_kg - 20.0 * MG).abs() < 1e-15);
    let (_, _, _, peak) = fly(&site, &t, 1.0, &plan);
    assert!((0.0718..=0.0722).contains(&peak), "{peak}");
}

#[test]
fn a_3_8_m_hop_on_20_mg_tilts_23_5_or_66_0_deg_from_vertical() {
    // Derived from paper Sec. 5.1 (3.8 m on 20 mg; the paper gives no angle): the two ballistic
    // solutions, 23.5 deg (apex 2.16 m, flight 132 s) or 66.0 deg (apex 0.41 m, 58 s) from vertical
    // at g = 1e-3. Tolerance: half a unit of the printed digit; the RK4 flight of
    // the plan lands on the target to 1 mm.
    let t = ThrusterParams::default();
    let site = flat(1e-3);
    let cases = [(true, 23.5, 2.16, 132.0), (false, 66.0, 0.41, 58.0)];
    for (lofted, tilt_deg, apex_m, flight_s) in cases {
        let req = ThrusterHopRequest {
            launch: LaunchAngle::Propellant { propellant_kg: 20.0 * MG, lofted },
            ..ThrusterHopRequest::new(Vector3::new(0.0, 3.8, 0.0), 1.0, 50.0 * MG)
        };
        let plan = plan_thruster_hop(&site, &t, &req, &UnitQuaternion::identity()).unwrap();
        let tilt = 90.0 - plan.elevation_rad.to_degrees();
        assert!((tilt - tilt_deg).abs() <= 0.05, "tilt {tilt}");
        assert!((plan.apex_m - apex_m).abs() <= 0.005, "apex {}", plan.apex_m);
        assert!((plan.flight_time_s - flight_s).abs() <= 0.5, "flight {}", plan.flight_time_s);
        assert!((plan.predicted_displacement_m - Vector3::new(0.0, 3.8, 0.0)).norm() < 1e-9);
        assert!(plan.limited_by.is_none());
        let (land, flight, apex, _) = fly(&site, &t, 1.0, &plan);
        assert!((land - Vector3::new(0.0, 3.8, 0.0)).norm() < 1e-3, "landed at {land}");
        assert!((flight - plan.flight_time_s).abs() < 0.05 && (apex - plan.apex_m).abs() < 1e-3);
        // body +z along the thrust
        assert!((plan.terrain_from_body * Vector3::z() - plan.thrust_dir.into_inner()).norm() < 1e-12);
    }
}

#[test]
fn the_longest_20_mg_hop_is_5_18_m_at_45_deg() {
    // Derived from paper Sec. 5.1: the range of its 20 mg burn (0.0726 m/s) at 45 deg with gravity
    // acting during the burn, 5.18 m. Tolerance: half a unit of the printed digit.
    let t = ThrusterParams::default();
    let site = flat(1e-3);
    let mut req = ThrusterHopRequest::new(Vector3::new(-8.0, 0.0, 0.0), 1.0, 20.0 * MG);
    assert_eq!(req.launch, LaunchAngle::ElevationRad(std::f64::consts::FRAC_PI_4));
    let plan = plan_thruster_hop(&site, &t, &req, &UnitQuaternion::identity()).unwrap();
    assert_eq!(plan.limited_by, Some(HopLimit::Propellant));
    assert!((plan.propellant_kg - 20.0 * MG).abs() < 1e-12);
    let d = plan.predicted_displacement_m;
    assert!((d.x + 5.18).abs() <= 0.005 && d.y.abs() < 1e-12, "{d}");
    let (land, ..) = fly(&site, &t, 1.0, &plan);
    assert!((land - d).norm() < 1e-3, "{land} vs {d}");
    // asking for 5.18 m at 45 deg takes just under 20 mg; minimum speed agrees on level ground
    req.displacement_m = Vector3::new(-5.18, 0.0, 0.0);
    req.propellant_left_kg = 50.0 * MG;
    let plan = plan_thruster_hop(&site, &t, &req, &UnitQuaternion::identity()).unwrap();
    assert!((plan.propellant_kg / MG - 20.0).abs() < 0.05, "{} mg", plan.propellant_kg / MG);
    req.launch = LaunchAngle::MinimumSpeed;
    let min = plan_thruster_hop(&site, &t, &req, &UnitQuaternion::identity()).unwrap();
    // the burn's lag puts the equivalent launch point 4 cm below the start, so the least-speed
    // launch leans up by half the 0.45 deg that target sits above it
    assert!((min.elevation_rad.to_degrees() - 45.0).abs() < 0.3, "{}", min.elevation_rad.to_degrees());
    assert!(min.delta_v_m_s <= plan.delta_v_m_s + 1e-12);
}

#[test]
fn tilted_fields_and_lower_angles_still_land_on_target() {
    // A spinning asteroid's slope: gravity 2e-4 m/s^2 leaning 20 deg off the normal, the normal
    // itself tilted. The RK4 flight lands within 1 mm of the request at every launch rule.
    let t = ThrusterParams::default();
    let up = Unit::new_normalize(Vector3::new(0.3, -0.2, 1.0));
    let lean = UnitQuaternion::from_axis_angle(&Unit::new_normalize(Vector3::new(1.0, 1.0, 0.0)), 0.35);
    let site = HopSite {
        gravity_m_s2: lean * (-up.into_inner() * 2e-4),
        up,
        position_m: Vector3::new(300.0, 0.0, 200.0),
        escape_speed_m_s: 0.5,
    };
    let tangent = |v: Vector3<f64>| v - up.into_inner() * v.dot(&up);
    for target in [Vector3::new(4.0, 1.0, 0.0), Vector3::new(-3.0, 2.0, 0.0), Vector3::new(0.0, -6.0, 1.0)] {
        for launch in [LaunchAngle::default(), LaunchAngle::ElevationRad(25f64.to_radians()), LaunchAngle::MinimumSpeed]
        {
            let req = ThrusterHopRequest { launch, ..ThrusterHopRequest::new(target, 1.2, 30.0 * MG) };
            let plan = plan_thruster_hop(&site, &t, &req, &UnitQuaternion::identity()).unwrap();
            assert!(plan.limited_by.is_none());
            let miss = (plan.predicted_displacement_m - tangent(target)).norm();
            assert!(miss < 1e-9, "{launch:?} {target:?}: {miss}");
            assert!((plan.landing_point_m - site.position_m - tangent(target)).norm() < 1e-9);
            if let LaunchAngle::ElevationRad(e) = launch {
                assert!((plan.elevation_rad - e).abs() < 1e-9);
            }
            let (land, flight, ..) = fly(&site, &t, 1.2, &plan);
            assert!((land - tangent(target)).norm() < 1e-3, "{launch:?}: {:?} vs {:?}", land, tangent(target));
            assert!((flight - plan.flight_time_s).abs() < 0.05);
        }
    }
}

#[test]
fn launch_speed_stays_below_the_escape_fraction() {
    // Castalia-like: g = 2e-4, escape 0.5 m/s, cap 0.3 * 0.5 = 0.15 m/s; a 200 m request is cut.
    let t = ThrusterParams::default();
    let site = HopSite { escape_speed_m_s: 0.5, ..flat(2e-4) };
    let req = ThrusterHopRequest::new(Vector3::new(200.0, 0.0, 0.0), 1.0, 1e-3);
    let plan = plan_thruster_hop(&site, &t, &req, &UnitQuaternion::identity()).unwrap();
    assert_eq!(plan.limited_by, Some(HopLimit::EscapeSpeed));
    assert!((plan.delta_v_m_s - 0.15).abs() < 1e-15);
    let (land, _, _, peak) = fly(&site, &t, 1.0, &plan);
    assert!(peak <= 0.15 + 1e-6, "{peak}");
    assert!((land - plan.predicted_displacement_m).norm() < 1e-3, "{land} vs {}", plan.predicted_displacement_m);
    assert!(plan.predicted_displacement_m.x < 200.0 && plan.predicted_displacement_m.x > 100.0);
}

#[test]
fn bad_inputs_fail_with_the_offending_value() {
    let t = ThrusterParams::default();
    let ok = ThrusterHopRequest::new(Vector3::new(1.0, 0.0, 0.0), 1.0, 1e-5);
    let q = UnitQuaternion::identity();
    let up_gravity = HopSite { gravity_m_s2: Vector3::new(0.0, 0.0, 1e-3), ..flat(1e-3) };
    assert!(plan_thruster_hop(&up_gravity, &t, &ok, &q).is_err());
    let vertical = ThrusterHopRequest { displacement_m: Vector3::new(0.0, 0.0, 2.0), ..ok };
    assert!(plan_thruster_hop(&flat(1e-3), &t, &vertical, &q).is_err());
    let nan = ThrusterHopRequest { mass_kg: f64::NAN, ..ok };
    let e = plan_thruster_hop(&flat(1e-3), &t, &nan, &q).unwrap_err();
    assert!(e.to_string().contains("mass_kg"), "{e}");
    let too_far = ThrusterHopRequest { launch: LaunchAngle::Propellant { propellant_kg: 1e-6, lofted: true }, ..ok };
    let too_far = ThrusterHopRequest { displacement_m: Vector3::new(5.0, 0.0, 0.0), ..too_far };
    assert!(plan_thruster_hop(&flat(1e-3), &t, &too_far, &q).is_err());
}
