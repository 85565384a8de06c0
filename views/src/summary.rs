//! `summary.json`, the run's machine-readable account: timings, final metrics, the lockstep's
//! counters, the impact and the science delivered. Built from plain data; the node writes it.

use hopswarm_lockstep::Counters;
use hopswarm_world::{Standing, SwarmMetrics, World};

/// The run's wall-clock timing.
#[derive(Clone, Copy, Debug)]
pub struct Timing {
    pub discovery_s: f64,
    pub ready_s: f64,
    /// The stepping loop, pauses excluded.
    pub loop_s: f64,
    /// Paused by a `simulation_interfaces` call (or `--start-paused`) between steps.
    pub paused_s: f64,
    pub steps: u64,
}

impl Timing {
    /// Steps per second of the stepping loop, pauses excluded.
    pub fn rate(&self) -> f64 {
        self.steps as f64 / self.loop_s.max(1e-9)
    }
}

/// What the run ended with, besides the world: the lockstep's counters and what the node saw.
pub struct RunEnd<'a> {
    pub scenario: &'a str,
    pub timing: Timing,
    pub counters: &'a Counters,
    /// messages written to the recording (`None` without one)
    pub recorded_messages: Option<u64>,
    /// `{"id", "step"}` for each lander that rejoined
    pub rejoined: &'a [serde_json::Value],
    /// participants DDS Security refused (secure mode; not recorded: intruders come and go with
    /// wall-clock time, the recording must not depend on them)
    pub security_refused: u64,
    /// `simulation_interfaces` requests that did not deserialise
    pub service_requests_refused: u64,
    pub last_metrics: Option<SwarmMetrics>,
}

/// The run's last lines: steps and rate (and where `recorded_to`), the final metrics, and in a
/// secure run DDS Security's refusals.
pub fn end_lines(
    world: &World,
    end: &RunEnd<'_>,
    total_steps: u64,
    recorded_to: Option<&str>,
    secure: bool,
) -> Vec<String> {
    let t = &end.timing;
    let recorded = match (recorded_to, end.recorded_messages) {
        (Some(p), Some(m)) => format!("; recorded {m} messages to {p}"),
        _ => String::new(),
    };
    let paused = if t.paused_s > 0.0 { format!(", paused {:.1} s", t.paused_s) } else { String::new() };
    let mut lines = vec![format!(
        "{}/{total_steps} steps in {:.2} s ({:.0} steps/s) after {:.1} s discovery{paused}{recorded}",
        t.steps,
        t.loop_s,
        t.rate(),
        t.discovery_s,
    )];
    if let Some(m) = &end.last_metrics {
        lines.push(format!(
            "final coverage {:.3} (±{:.1e}), mean degree {:.2}, min degree {}, {} component(s), {} lost, {} rejected",
            m.coverage,
            m.coverage_error,
            m.mean_degree,
            m.min_degree,
            m.components,
            world.lost_landers().len(),
            end.counters.rejected_total()
        ));
    }
    if secure {
        lines.push(format!("secure run; DDS Security refused {} participant(s) or attempt(s)", end.security_refused));
    }
    lines
}

/// `summary.json`.
pub fn summary(world: &World, end: &RunEnd<'_>) -> serde_json::Value {
    let (c, timing) = (end.counters, &end.timing);
    serde_json::json!({
        "scenario": end.scenario,
        "landers": world.lander_count(),
        "steps": timing.steps,
        "discovery_s": timing.discovery_s,
        "ready_s": timing.ready_s,
        "loop_s": timing.loop_s,
        "paused_s": timing.paused_s,
        "steps_per_s": timing.rate(),
        "recorded_messages": end.recorded_messages,
        "lost": world.lost_landers(),
        "lost_at": world.standing().iter().enumerate().filter_map(|(i, st)| match st {
            Standing::Lost { at_step } => Some(serde_json::json!({"id": i, "step": at_step})),
            Standing::Active => None,
        }).collect::<Vec<_>>(),
        "rejoined": end.rejoined,
        "unresponsive_answers": c.unresponsive,
        "rejected_total": c.rejected_total(),
        "rejected_non_finite": c.rejected_non_finite,
        "rejected_impostor": c.rejected_impostor,
        "security_refused": end.security_refused,
        "service_requests_refused": end.service_requests_refused,
        "impact": impact_summary(world),
        "science": science_summary(world),
        "final_coverage": end.last_metrics.map(|m| m.coverage),
        "final_min_degree": end.last_metrics.map(|m| m.min_degree),
    })
}

/// The impact's part of `summary.json`.
fn impact_summary(world: &World) -> Option<serde_json::Value> {
    world.impact().map(|imp| {
        let t = imp.tally();
        let (hit, lofted, escaped) = imp.fate_lists();
        let (camera, radio) = imp.damage_lists();
        serde_json::json!({
            "step": imp.step,
            "happened": imp.happened(),
            "crater_diameter_m": 2.0 * imp.crater.radius_m,
            "crater_depth_m": imp.depth_m,
            "regime": imp.crater.regime.name(),
            "local_gravity_m_s2": imp.gravity_m_s2,
            "lofting_radius_m": imp.lofting_radius_m,
            "safe_radius_m": imp.safe_radius_m,
            "momentum_enhancement_beta": imp.momentum.beta,
            "escape_speed_m_s": imp.escape_speed_m_s,
            "escaping_momentum_enhancement_beta": imp.escaping.beta,
            "crater_formation_time_s": imp.formation_time_s,
            "ejection_end_s": imp.ejection_end_s,
            "tracers": {"pending": t.pending.count, "in_flight": t.in_flight.count, "landed": t.landed.count,
                        "escaped": t.escaped.count},
            "mass_kg": {"pending": t.pending.mass_kg, "in_flight": t.in_flight.mass_kg, "landed": t.landed.mass_kg,
                        "escaped": t.escaped.mass_kg},
            "landers_hit": hit,
            "landers_lofted": lofted,
            "landers_escaped": escaped,
            "landers_camera_obscured": camera,
            "landers_radio_damaged": radio,
            "ejecta_sizes": {"cumulative_index": imp.sizes.cumulative_index, "min_m": imp.sizes.min_m,
                             "max_m": imp.sizes.max_m, "mass_median_m": imp.sizes.mass_median_m(),
                             "dust_area_m2_kg": imp.dust_area_m2_kg},
            "landers": (0..imp.fates.len()).map(|i| {
                let f = &imp.fates[i];
                serde_json::json!({
                    "ejecta_fluence_kg_m2": f.deposit.fluence_kg_m2,
                    "ejecta_ground_kg_m2": f.deposit.ground_kg_m2,
                    "ejecta_momentum_n_s_m2": f.deposit.momentum_n_s_m2,
                    "camera_transmission": imp.camera_transmission(i),
                    "camera_obscured_at": f.camera_obscured_at,
                    "radio_damaged_at": f.radio_damaged_at,
                    "lost": f.lost.map(|(c, k)| serde_json::json!({"cause": c.as_str(), "step": k})),
                })
            }).collect::<Vec<_>>(),
        })
    })
}

/// The science delivered to the mothership, for `summary.json`.
fn science_summary(world: &World) -> Option<serde_json::Value> {
    world.science().map(|sci| {
        let d = &sci.delivered;
        // the landers' last reports (of the last step they answered)
        let reports = world.mothership_tick().reports;
        serde_json::json!({
            "records_delivered": d.records,
            "camera_records": d.camera_records,
            "seismic_records": d.seismic_records,
            "relayed_records": d.relayed,
            "bytes_delivered": d.bytes,
            "detections_delivered": d.detections,
            "sectors_delivered": d.sectors(),
            "landers_delivered": d.origins.iter().filter(|o| **o).count(),
            "records_made": reports.iter().map(|r| u64::from(r.records_made)).sum::<u64>(),
            "records_stored": reports.iter().map(|r| u64::from(r.records_stored)).sum::<u64>(),
        })
    })
}
