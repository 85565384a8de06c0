//! Range checks: every numeric key has an allowed range, stated in the error.

use crate::{DeployShape, ImpactSpec, MissionKind, Model, Scenario, ScenarioError, SeismicEfficiency, TerrainKind};

struct Checker<'a> {
    file: &'a str,
}

impl Checker<'_> {
    fn err(&self, key: &str, value: impl ToString, allowed: &str) -> ScenarioError {
        ScenarioError::OutOfRange {
            file: self.file.to_string(),
            key: key.to_string(),
            value: value.to_string(),
            allowed: allowed.to_string(),
        }
    }

    /// `lo < v <= hi` (or `lo <= v` when `closed_lo`), and finite.
    fn f(&self, key: &str, v: f64, lo: f64, hi: f64, closed_lo: bool) -> Result<(), ScenarioError> {
        let ok_lo = if closed_lo { v >= lo } else { v > lo };
        if v.is_finite() && ok_lo && v <= hi {
            Ok(())
        } else {
            let allowed = if closed_lo { format!("{lo} <= x <= {hi}") } else { format!("{lo} < x <= {hi}") };
            Err(self.err(key, v, &allowed))
        }
    }

    fn i(&self, key: &str, v: u64, lo: u64, hi: u64) -> Result<(), ScenarioError> {
        if v >= lo && v <= hi {
            Ok(())
        } else {
            Err(self.err(key, v, &format!("{lo}..={hi}")))
        }
    }

    fn finite2(&self, key: &str, v: [f64; 2]) -> Result<(), ScenarioError> {
        for (i, x) in v.iter().enumerate() {
            self.f(&format!("{key}[{i}]"), *x, -1e6, 1e6, true)?;
        }
        Ok(())
    }
}

/// The largest swarm: ids are three digits wide.
pub const MAX_LANDERS: u16 = 999;

pub(crate) fn validate(s: &Scenario, file: &str) -> Result<(), ScenarioError> {
    let c = Checker { file };
    validate_basics(&c, s)?;
    validate_area_and_deploy(&c, s)?;
    validate_mission(&c, s)?;
    validate_lockstep_and_telemetry(&c, s)?;
    validate_fault_events(&c, s)?;
    validate_network_faults(&c, s)?;
    validate_mothership_and_instruments(&c, s)?;
    if let Some(imp) = &s.impact {
        validate_impact(&c, s, imp)?;
    }
    Ok(())
}

/// The name, frame and units, the swarm's size and length, the dynamics, radio, sensing and planner.
fn validate_basics(c: &Checker<'_>, s: &Scenario) -> Result<(), ScenarioError> {
    if s.name.is_empty() || !s.name.chars().all(|ch| ch.is_ascii_alphanumeric() || ch == '_' || ch == '-') {
        return Err(c.err("name", format!("{:?}", s.name), "non-empty, letters, digits, '_' or '-'"));
    }
    if s.frame != "map" {
        return Err(c.err("frame", format!("{:?}", s.frame), "\"map\""));
    }
    if s.units != "m" {
        return Err(c.err("units", format!("{:?}", s.units), "\"m\""));
    }
    c.i("landers", s.landers.into(), 1, MAX_LANDERS.into())?;
    c.i("steps", s.steps, 1, 100_000_000)?;

    let d = &s.dynamics;
    c.f("dynamics.dt_s", d.dt_s, 1e-6, 3600.0, true)?;
    c.f("dynamics.mass_kg", d.mass_kg, 0.0, 1e6, false)?;
    c.f("dynamics.damping_n_s_per_m", d.damping_n_s_per_m, 0.0, 1e6, false)?;
    c.f("dynamics.lander_radius_m", d.lander_radius_m, 0.0, 10.0, true)?;
    c.i("dynamics.substeps", d.substeps.into(), 1, 100_000)?;
    // checked whatever the model, so a bad value never waits for the day it is used
    validate_rigid_body(c, s)?;

    c.f("radio.comm_range_m", s.radio.comm_range_m, 0.0, 1e5, false)?;
    c.f("sensing.sensing_range_m", s.sensing.sensing_range_m, 0.0, 1e5, false)?;

    let p = &s.planner;
    c.i("planner.degree", p.degree.into(), 0, 7)?;
    c.f("planner.c_cov", p.c_cov, 0.0, 1e6, true)?;
    c.f("planner.c_com", p.c_com, 0.0, 1e6, true)?;
    c.f("planner.c_obs", p.c_obs, 0.0, 1e6, true)?;
    c.f("planner.c_site", p.c_site, 0.0, 1e6, true)?;
    c.f("planner.site_margin_m", p.site_margin_m, 0.0, 1e5, true)?;
    c.f("planner.max_force_n", p.max_force_n, 0.0, 1e6, false)?;
    c.f("planner.min_force_n", p.min_force_n, 0.0, p.max_force_n, true)?;
    c.f("planner.start_force_n", p.start_force_n, p.min_force_n, p.max_force_n, true)?;
    c.f("planner.fade_m", p.fade_m, 0.0, s.radio.comm_range_m, true)?;
    c.f("planner.settle_speed_m_s", p.settle_speed_m_s, 0.0, 1e3, true)?;

    Ok(())
}

/// The area, the obstacles, and the deployment inside the area.
fn validate_area_and_deploy(c: &Checker<'_>, s: &Scenario) -> Result<(), ScenarioError> {
    let a = &s.area;
    c.finite2("area.min_m", a.min_m)?;
    c.finite2("area.max_m", a.max_m)?;
    for i in 0..2 {
        if a.max_m[i] <= a.min_m[i] {
            return Err(c.err(&format!("area.max_m[{i}]"), a.max_m[i], &format!("> area.min_m[{i}] = {}", a.min_m[i])));
        }
    }

    let o = &s.obstacles;
    c.i("obstacles.count", o.count.into(), 0, 10_000)?;
    c.f("obstacles.radius_min_m", o.radius_min_m, 0.0, 1e4, false)?;
    c.f("obstacles.radius_max_m", o.radius_max_m, o.radius_min_m, 1e4, true)?;

    let dep = &s.deploy;
    c.finite2("deploy.min_m", dep.min_m)?;
    c.finite2("deploy.max_m", dep.max_m)?;
    c.finite2("deploy.center_m", dep.center_m)?;
    c.f("deploy.radius_min_m", dep.radius_min_m, 0.0, 1e5, true)?;
    c.f("deploy.radius_max_m", dep.radius_max_m, dep.radius_min_m, 1e5, false)?;
    if dep.shape != DeployShape::Points && !dep.points_m.is_empty() {
        return Err(c.err(
            "deploy.points_m",
            format!("{} points", dep.points_m.len()),
            "none unless deploy.shape = \"points\"",
        ));
    }
    if dep.shape == DeployShape::Points {
        if dep.points_m.len() != usize::from(s.landers) {
            return Err(c.err(
                "deploy.points_m",
                format!("{} points", dep.points_m.len()),
                &format!("one point per lander ({})", s.landers),
            ));
        }
        for (i, p) in dep.points_m.iter().enumerate() {
            for k in 0..2 {
                c.f(&format!("deploy.points_m[{i}][{k}]"), p[k], a.min_m[k], a.max_m[k], true)?;
            }
        }
    }
    if dep.shape == DeployShape::Annulus {
        for i in 0..2 {
            let (lo, hi) = (dep.center_m[i] - dep.radius_max_m, dep.center_m[i] + dep.radius_max_m);
            if lo < a.min_m[i] || hi > a.max_m[i] {
                return Err(c.err(
                    "deploy.radius_max_m",
                    dep.radius_max_m,
                    &format!("an annulus around deploy.center_m inside the area ({:?}..{:?})", a.min_m, a.max_m),
                ));
            }
        }
    }
    for i in 0..2 {
        let allowed = format!("{} <= x <= {} (inside the area)", a.min_m[i], a.max_m[i]);
        if dep.min_m[i] < a.min_m[i] || dep.min_m[i] > a.max_m[i] {
            return Err(c.err(&format!("deploy.min_m[{i}]"), dep.min_m[i], &allowed));
        }
        if dep.max_m[i] < dep.min_m[i] || dep.max_m[i] > a.max_m[i] {
            return Err(c.err(
                &format!("deploy.max_m[{i}]"),
                dep.max_m[i],
                &format!("deploy.min_m[{i}] <= x <= {}", a.max_m[i]),
            ));
        }
    }
    c.f("deploy.min_separation_m", dep.min_separation_m, 0.0, 1e4, true)?;

    Ok(())
}

/// The mission: issued before the last step; a ring's site inside the area and its safe radius.
fn validate_mission(c: &Checker<'_>, s: &Scenario) -> Result<(), ScenarioError> {
    let (m, a) = (&s.mission, &s.area);
    if m.issue_step >= s.steps {
        return Err(c.err("mission.issue_step", m.issue_step, &format!("0..{} (before the last step)", s.steps)));
    }
    if m.kind == MissionKind::Ring {
        c.finite2("mission.site_m", m.site_m)?;
        for i in 0..2 {
            if m.site_m[i] < a.min_m[i] || m.site_m[i] > a.max_m[i] {
                return Err(c.err(
                    &format!("mission.site_m[{i}]"),
                    m.site_m[i],
                    &format!("{} <= x <= {} (inside the area)", a.min_m[i], a.max_m[i]),
                ));
            }
        }
        // 0 with an impact: derived from the impact's models when the world is built
        let derived = s.impact.is_some() && m.safe_radius_m == 0.0;
        let in_range = m.safe_radius_m.is_finite() && m.safe_radius_m > 0.0 && m.safe_radius_m <= 1e5;
        if !(derived || in_range) {
            let allowed =
                if s.impact.is_some() { "0 (derived from the impact) or 0 < x <= 100000" } else { "0 < x <= 100000" };
            return Err(c.err("mission.safe_radius_m", m.safe_radius_m, allowed));
        }
    }

    Ok(())
}

/// The lockstep's timing, the telemetry cadences, the metrics and the `[faults]` kill.
fn validate_lockstep_and_telemetry(c: &Checker<'_>, s: &Scenario) -> Result<(), ScenarioError> {
    let l = &s.lockstep;
    c.i("lockstep.timeout_ms", l.timeout_ms, 1, 600_000)?;
    c.i("lockstep.lost_after_missed", l.lost_after_missed.into(), 1, 1_000_000)?;
    c.i("lockstep.discovery_timeout_s", l.discovery_timeout_s, 1, 3600)?;
    c.i("lockstep.idle_timeout_s", l.idle_timeout_s, 1, 3600)?;

    let t = &s.telemetry;
    c.i("telemetry.odom_every", t.odom_every, 1, 1_000_000)?;
    c.i("telemetry.markers_every", t.markers_every, 1, 1_000_000)?;
    c.i("telemetry.diagnostics_every", t.diagnostics_every, 1, 1_000_000)?;

    c.i("metrics.coverage_rows", s.metrics.coverage_rows.into(), 10, 1_000_000)?;
    c.f("metrics.settle_displacement_m", s.metrics.settle_displacement_m, 0.0, 1e3, true)?;
    c.i("metrics.settle_window_steps", u64::from(s.metrics.settle_window_steps), 0, 10_000)?;
    c.f("faults.kill_fraction", s.faults.kill_fraction, 0.0, 1.0, true)?;
    if s.faults.kill_step >= s.steps {
        return Err(c.err("faults.kill_step", s.faults.kill_step, &format!("0..{} (before the last step)", s.steps)));
    }
    Ok(())
}

/// `[[faults.events]]`: each one's lander, step, axis, and what its kind allows.
fn validate_fault_events(c: &Checker<'_>, s: &Scenario) -> Result<(), ScenarioError> {
    for (k, e) in s.faults.events.iter().enumerate() {
        let key = |f: &str| format!("faults.events[{k}].{f}");
        c.i(&key("lander"), e.lander.into(), 0, u64::from(s.landers) - 1)?;
        if e.step >= s.steps {
            return Err(c.err(&key("step"), e.step, &format!("0..{} (before the last step)", s.steps)));
        }
        c.i(&key("axis"), e.axis.into(), 0, 2)?;
        if e.kind == crate::FaultKind::Wheel && s.dynamics.model != Model::RigidBody {
            return Err(c.err(
                &key("kind"),
                "\"wheel\"",
                "radio, thruster, camera or kill (wheels need dynamics.model = \"rigid_body\")",
            ));
        }
        if e.kind == crate::FaultKind::Kill && e.steps != 0 {
            return Err(c.err(&key("steps"), e.steps, "0 (a killed lander does not come back)"));
        }
    }
    Ok(())
}

/// `[[faults.network]]`: each one's host, step, duration, and the fields its kind has.
fn validate_network_faults(c: &Checker<'_>, s: &Scenario) -> Result<(), ScenarioError> {
    for (k, e) in s.faults.network.iter().enumerate() {
        let key = |f: &str| format!("faults.network[{k}].{f}");
        c.i(&key("host"), e.host.into(), 0, 199)?;
        if e.step >= s.steps {
            return Err(c.err(&key("step"), e.step, &format!("0..{} (before the last step)", s.steps)));
        }
        c.f(&key("seconds"), e.seconds, 0.0, 86_400.0, true)?;
        let kind = e.kind.as_str();
        let only = |f: &str, v: u64, of: &str| {
            if v != 0 && kind != of {
                return Err(c.err(&key(f), v, &format!("0 (only kind = \"{of}\" has {f})")));
            }
            Ok(())
        };
        only("percent", e.percent.into(), "loss")?;
        only("ms", e.ms.into(), "delay")?;
        only("jitter_ms", e.jitter_ms.into(), "delay")?;
        match e.kind {
            crate::NetworkFaultKind::Partition => {}
            crate::NetworkFaultKind::Loss => c.i(&key("percent"), e.percent.into(), 1, 100)?,
            crate::NetworkFaultKind::Delay => {
                c.i(&key("ms"), e.ms.into(), 1, 10_000)?;
                c.i(&key("jitter_ms"), e.jitter_ms.into(), 0, e.ms.into())?;
            }
        }
    }
    Ok(())
}

/// The mothership's station and observation, the instruments.
fn validate_mothership_and_instruments(c: &Checker<'_>, s: &Scenario) -> Result<(), ScenarioError> {
    let ms = &s.mothership;
    c.f("mothership.station_range_m", ms.station_range_m, 0.0, 1e9, false)?;
    c.f("mothership.inclination_deg", ms.inclination_deg, -180.0, 180.0, true)?;
    c.f("mothership.station_azimuth_deg", ms.station_azimuth_deg, -360.0, 360.0, true)?;
    c.f("mothership.station_elevation_deg", ms.station_elevation_deg, -90.0, 90.0, true)?;
    c.f("mothership.elevation_mask_deg", ms.elevation_mask_deg, -90.0, 90.0, true)?;
    c.f("mothership.observe_lead_s", ms.observe_lead_s, 0.0, 1e9, true)?;
    c.f("mothership.observe_s", ms.observe_s, 0.0, 1e9, true)?;
    let ins = &s.instruments;
    c.f("instruments.camera_fov_deg", ins.camera_fov_deg, 0.0, 180.0, false)?;
    c.f("instruments.camera_range_m", ins.camera_range_m, 0.0, 1e6, false)?;
    c.f("instruments.camera_elevation_deg", ins.camera_elevation_deg, -90.0, 90.0, true)?;
    c.i("instruments.camera_every", ins.camera_every, 1, 1_000_000)?;
    c.i("instruments.camera_frame_bytes", ins.camera_frame_bytes.into(), 1, u64::from(u32::MAX))?;
    c.f("instruments.seismic_trigger_m_s2", ins.seismic_trigger_m_s2, 0.0, 1e3, false)?;
    c.i("instruments.seismic_sample_bytes", ins.seismic_sample_bytes.into(), 1, 1_000_000)?;
    c.i("instruments.sectors", ins.sectors.into(), 1, 36)?;
    Ok(())
}

/// The `[impact]` table (whether the site is on the surface is checked with the terrain).
fn validate_impact(c: &Checker, s: &Scenario, imp: &ImpactSpec) -> Result<(), ScenarioError> {
    if s.dynamics.model != Model::RigidBody {
        return Err(c.err(
            "impact",
            "present",
            "only with dynamics.model = \"rigid_body\" (the impact needs a terrain)",
        ));
    }
    let last_s = s.steps as f64 * s.dynamics.dt_s;
    c.f("impact.time_s", imp.time_s, 0.0, 1e9, true)?;
    let step = imp.step(s.dynamics.dt_s);
    if step >= s.steps {
        return Err(c.err("impact.time_s", imp.time_s, &format!("0 <= x < {last_s} (before the last step)")));
    }
    for (i, x) in imp.site_m.iter().enumerate() {
        c.f(&format!("impact.site_m[{i}]"), *x, -1e5, 1e5, true)?;
    }
    c.f("impact.mass_kg", imp.mass_kg, 0.0, 1e15, false)?;
    c.f("impact.speed_m_s", imp.speed_m_s, 0.0, 1e5, false)?;
    c.f("impact.impactor_density_kg_m3", imp.impactor_density_kg_m3, 0.0, 1e5, false)?;
    for (i, x) in imp.direction.iter().enumerate() {
        c.f(&format!("impact.direction[{i}]"), *x, -1e6, 1e6, true)?;
    }
    let n = imp.direction.iter().map(|x| x * x).sum::<f64>().sqrt();
    if !(n > 0.0 && imp.direction[2] / n < -0.1) {
        return Err(c.err(
            "impact.direction",
            format!("{:?}", imp.direction),
            "a direction pointing into the ground (z < 0, at least 6 deg below the horizon)",
        ));
    }
    if let Err(e) = hopswarm_materials::material(&imp.material) {
        let known: Vec<&str> = hopswarm_materials::MATERIALS.iter().map(|m| m.name).collect();
        let _ = e;
        return Err(c.err("impact.material", format!("{:?}", imp.material), &format!("one of {}", known.join(", "))));
    }
    c.f("impact.target_density_kg_m3", imp.target_density_kg_m3, 0.0, 1e5, false)?;
    c.f("impact.depth_to_diameter", imp.depth_to_diameter, 0.0, 0.5, false)?;
    c.i("impact.tracers", imp.tracers.into(), 1, 1_000_000)?;
    c.f("impact.ejecta_angle_deg", imp.ejecta_angle_deg, 0.0, 89.0, false)?;
    c.f("impact.ejecta_angle_scatter_deg", imp.ejecta_angle_scatter_deg, 0.0, 30.0, true)?;
    match &imp.seismic_efficiency {
        SeismicEfficiency::Value(v) => c.f("impact.seismic_efficiency", *v, 0.0, 1.0, false)?,
        SeismicEfficiency::Named(name) => {
            let names = hopswarm_materials::seismic_efficiency_names();
            if !names.contains(&name.as_str()) {
                let allowed = format!("a number 0 < x <= 1, or one of {}", names.join(", "));
                return Err(c.err("impact.seismic_efficiency", format!("{name:?}"), &allowed));
            }
        }
    }
    c.f("impact.seismic_q", imp.seismic_q, 0.0, 1e6, false)?;
    c.f("impact.p_wave_speed_m_s", imp.p_wave_speed_m_s, 0.0, 1e5, false)?;
    c.f("impact.seismic_frequency_hz", imp.seismic_frequency_hz, 0.0, 1e4, false)?;
    c.i("impact.ejecta_every", imp.ejecta_every, 1, 1_000_000)?;
    if let Err(e) =
        hopswarm_materials::SizeDistribution::new(imp.ejecta_size_index, imp.ejecta_size_min_m, imp.ejecta_size_max_m)
    {
        return Err(c.err(&format!("impact.{}", e.field.key()), e.value, e.allowed));
    }
    c.f("impact.fluence_kernel_fraction", imp.fluence_kernel_fraction, 0.0, 1.0, false)?;
    c.f("impact.damage_camera_transmission", imp.damage_camera_transmission, 0.0, 1.0, true)?;
    c.f("impact.damage_radio_n_s_m2", imp.damage_radio_n_s_m2, 0.0, 1e12, false)?;
    c.f("impact.damage_destroy_n_s_m2", imp.damage_destroy_n_s_m2, 0.0, 1e12, false)?;
    Ok(())
}

/// The `[terrain]`, `[lander]` and `[control]` tables of the rigid-body model.
fn validate_rigid_body(c: &Checker, s: &Scenario) -> Result<(), ScenarioError> {
    let t = &s.terrain;
    if t.kind == TerrainKind::Castalia && t.shape_file.trim().is_empty() {
        return Err(c.err(
            "terrain.shape_file",
            "\"\"",
            "the path of the Castalia OBJ model, relative to the scenario file (e.g. ../data/castalia/castalia.obj)",
        ));
    }
    if t.shape_units != "km" && t.shape_units != "m" {
        return Err(c.err("terrain.shape_units", format!("{:?}", t.shape_units), "\"km\" or \"m\""));
    }
    c.f("terrain.density_kg_m3", t.density_kg_m3, 0.0, 1e5, false)?;
    c.f("terrain.spin_period_h", t.spin_period_h, 0.0, 1e6, true)?;
    if t.spin_period_h > 0.0 && t.spin_period_h < 0.01 {
        return Err(c.err("terrain.spin_period_h", t.spin_period_h, "0 (no spin) or 0.01 <= x <= 1000000"));
    }
    c.f("terrain.gravity_m_s2", t.gravity_m_s2, 0.0, 100.0, true)?;
    for (i, x) in t.site_direction.iter().enumerate() {
        c.f(&format!("terrain.site_direction[{i}]"), *x, -1e6, 1e6, true)?;
    }
    if t.site_direction.iter().map(|x| x * x).sum::<f64>() < 1e-12 {
        return Err(c.err("terrain.site_direction", format!("{:?}", t.site_direction), "a non-zero vector"));
    }
    c.i("terrain.boulders", t.boulders.into(), 0, 10_000)?;
    c.f("terrain.boulder_radius_min_m", t.boulder_radius_min_m, 0.0, 1e3, false)?;
    c.f("terrain.boulder_radius_max_m", t.boulder_radius_max_m, t.boulder_radius_min_m, 1e3, true)?;

    let l = &s.lander;
    c.f("lander.mass_kg", l.mass_kg, 0.0, 1e3, false)?;
    c.f("lander.propellant_kg", l.propellant_kg, 0.0, l.mass_kg, true)?;
    c.f("lander.side_m", l.side_m, 0.0, 10.0, false)?;
    c.f("lander.spike_length_m", l.spike_length_m, 0.0, 10.0, true)?;
    c.f("lander.wheel_mass_kg", l.wheel_mass_kg, 0.0, l.mass_kg, false)?;
    c.f("lander.wheel_radius_m", l.wheel_radius_m, 0.0, l.side_m, false)?;
    c.f("lander.wheel_max_torque_n_m", l.wheel_max_torque_n_m, 0.0, 100.0, false)?;
    c.f("lander.wheel_max_speed_rpm", l.wheel_max_speed_rpm, 0.0, 1e6, false)?;
    c.f("lander.wheel_brake_torque_n_m", l.wheel_brake_torque_n_m, 0.0, 100.0, true)?;
    c.f("lander.thrust_n", l.thrust_n, 0.0, 1e4, true)?;
    c.f("lander.isp_s", l.isp_s, 0.0, 1e5, false)?;

    let g = &s.contact;
    c.f("contact.stiffness_n_per_m", g.stiffness_n_per_m, 0.0, 1e7, false)?;
    c.f("contact.damping_n_s_per_m", g.damping_n_s_per_m, 0.0, 1e5, true)?;
    c.f("contact.friction_mu", g.friction_mu, 0.0, 100.0, true)?;
    if g.model == crate::ContactModel::Regolith {
        c.f("contact.yield_force_n", g.yield_force_n, 0.0, 1e4, true)?;
        c.f("contact.hardening_n_per_m", g.hardening_n_per_m, 0.0, g.stiffness_n_per_m, false)?;
    }

    let k = &s.control;
    c.f("control.kp_n_m_per_rad", k.kp_n_m_per_rad, 0.0, 1e3, true)?;
    c.f("control.kd_n_m_s_per_rad", k.kd_n_m_s_per_rad, 0.0, 1e3, true)?;
    c.f("control.hop_elevation_deg", k.hop_elevation_deg, 0.0, 90.0, false)?;
    c.f("control.escape_fraction", k.escape_fraction, 0.0, 1.0, false)?;
    c.f("control.hop_m_per_n", k.hop_m_per_n, 0.0, 1e6, false)?;
    c.f("control.tumble_below_m", k.tumble_below_m, 0.0, 1e3, true)?;
    for (i, h) in k.script.iter().enumerate() {
        c.i(&format!("control.script[{i}].lander"), h.lander.into(), 0, u64::from(s.landers) - 1)?;
        c.i(&format!("control.script[{i}].step"), h.step, 0, s.steps - 1)?;
        c.finite2(&format!("control.script[{i}].displacement_m"), h.displacement_m)?;
        c.f(&format!("control.script[{i}].elevation_deg"), h.elevation_deg, 0.0, 90.0, false)?;
    }
    Ok(())
}
