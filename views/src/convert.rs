//! Domain types <-> `lander_msgs` wire types.
//!
//! Domain to wire never fails. Wire to domain rejects what the domain cannot hold (an unknown
//! enum value, a non-finite number) with a [`WireError`] instead of panicking; the world also
//! re-checks every action against the step in progress.

use hopswarm_msgs::builtin_interfaces::Time;
use hopswarm_msgs::geometry_msgs::{Point, Quaternion, Vector3};
use hopswarm_msgs::lander_msgs as w;
use hopswarm_msgs::std_msgs::Header;
use hopswarm_proto as d;
use thiserror::Error;

/// A wire message the domain cannot accept.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum WireError {
    #[error("unknown {field} value {value}")]
    UnknownEnum { field: &'static str, value: u8 },
    #[error("non-finite value in {field}")]
    NonFinite { field: &'static str },
    #[error("{field} holds {len} elements (at most {max})")]
    TooLong { field: &'static str, len: usize, max: usize },
    #[error("{field} is not a unit quaternion (norm {norm})")]
    NotUnit { field: &'static str, norm: f64 },
}

fn p2(v: d::V2) -> Point {
    Point { x: v[0], y: v[1], z: 0.0 }
}
fn v3(v: d::V2) -> Vector3 {
    Vector3 { x: v[0], y: v[1], z: 0.0 }
}
fn from_p(p: &Point, field: &'static str) -> Result<d::V2, WireError> {
    finite(field, &[p.x, p.y, p.z])?;
    Ok([p.x, p.y])
}
fn from_v(p: &Vector3, field: &'static str) -> Result<d::V2, WireError> {
    finite(field, &[p.x, p.y, p.z])?;
    Ok([p.x, p.y])
}
fn finite(field: &'static str, vs: &[f64]) -> Result<(), WireError> {
    if vs.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(WireError::NonFinite { field })
    }
}

fn p3(v: d::V3) -> Point {
    Point { x: v[0], y: v[1], z: v[2] }
}
fn v3d(v: d::V3) -> Vector3 {
    Vector3 { x: v[0], y: v[1], z: v[2] }
}
fn from_p3(p: &Point, field: &'static str) -> Result<d::V3, WireError> {
    finite(field, &[p.x, p.y, p.z])?;
    Ok([p.x, p.y, p.z])
}
fn from_v3(p: &Vector3, field: &'static str) -> Result<d::V3, WireError> {
    finite(field, &[p.x, p.y, p.z])?;
    Ok([p.x, p.y, p.z])
}

pub fn body_to_wire(b: &d::BodyState) -> w::LanderBody {
    let [x, y, z, qw] = b.attitude_xyzw;
    w::LanderBody {
        position: p3(b.position_m),
        velocity: v3d(b.velocity_m_s),
        orientation: Quaternion { x, y, z, w: qw },
        angular_velocity: v3d(b.angular_velocity_rad_s),
        specific_force: v3d(b.specific_force_m_s2),
        wheel_speed_rad_s: b.wheel_speed_rad_s,
        propellant_kg: b.propellant_kg,
        mass_kg: b.mass_kg,
        contacts: b.contacts,
        gravity: v3d(b.gravity_m_s2),
        escape_speed_m_s: b.escape_speed_m_s,
    }
}
pub fn body_from_wire(b: &w::LanderBody) -> Result<d::BodyState, WireError> {
    let q = &b.orientation;
    finite("body.orientation", &[q.x, q.y, q.z, q.w])?;
    let norm = (q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w).sqrt();
    if (norm - 1.0).abs() > 1e-6 {
        return Err(WireError::NotUnit { field: "body.orientation", norm });
    }
    finite("body.wheel_speed_rad_s", &b.wheel_speed_rad_s)?;
    finite("body.mass", &[b.propellant_kg, b.mass_kg, b.escape_speed_m_s])?;
    Ok(d::BodyState {
        position_m: from_p3(&b.position, "body.position")?,
        velocity_m_s: from_v3(&b.velocity, "body.velocity")?,
        attitude_xyzw: [q.x, q.y, q.z, q.w],
        angular_velocity_rad_s: from_v3(&b.angular_velocity, "body.angular_velocity")?,
        specific_force_m_s2: from_v3(&b.specific_force, "body.specific_force")?,
        wheel_speed_rad_s: b.wheel_speed_rad_s,
        propellant_kg: b.propellant_kg,
        mass_kg: b.mass_kg,
        contacts: b.contacts,
        gravity_m_s2: from_v3(&b.gravity, "body.gravity")?,
        escape_speed_m_s: b.escape_speed_m_s,
    })
}

pub fn header(stamp_ns: u64) -> Header {
    Header { stamp: Time::from_nanos(stamp_ns), frame_id: crate::names::MAP_FRAME.to_string() }
}

pub fn beacon_to_wire(b: &d::Beacon) -> w::Beacon {
    w::Beacon {
        lander_id: b.lander_id,
        position: p2(b.position_m),
        heading_rad: b.heading_rad,
        degree: b.degree,
        hops_to_mothership: b.hops_to_mothership,
    }
}
pub fn beacon_from_wire(b: &w::Beacon) -> Result<d::Beacon, WireError> {
    finite("beacon.heading_rad", &[b.heading_rad])?;
    Ok(d::Beacon {
        lander_id: b.lander_id,
        position_m: from_p(&b.position, "beacon.position")?,
        heading_rad: b.heading_rad,
        degree: b.degree,
        hops_to_mothership: b.hops_to_mothership,
    })
}

pub fn record_to_wire(r: &d::DataRecord) -> w::DataRecord {
    w::DataRecord {
        origin: r.origin,
        step: r.step,
        kind: match r.kind {
            d::RecordKind::Camera => w::DataRecord::KIND_CAMERA,
            d::RecordKind::Seismic => w::DataRecord::KIND_SEISMIC,
        },
        bytes: r.bytes,
        detections: r.detections,
        sector: r.sector,
    }
}
pub fn record_from_wire(r: &w::DataRecord) -> Result<d::DataRecord, WireError> {
    let kind = match r.kind {
        w::DataRecord::KIND_CAMERA => d::RecordKind::Camera,
        w::DataRecord::KIND_SEISMIC => d::RecordKind::Seismic,
        value => return Err(WireError::UnknownEnum { field: "record.kind", value }),
    };
    Ok(d::DataRecord {
        origin: r.origin,
        step: r.step,
        kind,
        bytes: r.bytes,
        detections: r.detections,
        sector: r.sector,
    })
}

pub fn report_to_wire(r: &d::LanderReport) -> w::LanderReport {
    w::LanderReport {
        lander_id: r.lander_id,
        step: r.step,
        position: p2(r.position_m),
        degree: r.degree,
        settled: r.settled,
        records_made: r.records_made,
        records_stored: r.records_stored,
    }
}
pub fn report_from_wire(r: &w::LanderReport) -> Result<d::LanderReport, WireError> {
    Ok(d::LanderReport {
        lander_id: r.lander_id,
        step: r.step,
        position_m: from_p(&r.position, "report.position")?,
        degree: r.degree,
        settled: r.settled,
        records_made: r.records_made,
        records_stored: r.records_stored,
    })
}

pub fn mission_to_wire(m: &d::Mission) -> w::Mission {
    let mut out = w::Mission { issued_step: m.issued_step, ..Default::default() };
    match m.goal {
        d::MissionGoal::None => out.mode = w::Mission::MODE_NONE,
        d::MissionGoal::Coverage { area } => {
            out.mode = w::Mission::MODE_COVERAGE;
            out.area_min = p2(area.min_m);
            out.area_max = p2(area.max_m);
        }
        d::MissionGoal::Ring { area, site_m, safe_radius_m } => {
            out.mode = w::Mission::MODE_RING;
            out.area_min = p2(area.min_m);
            out.area_max = p2(area.max_m);
            out.site = p2(site_m);
            out.safe_radius_m = safe_radius_m;
        }
        d::MissionGoal::Observe { site_m } => {
            out.mode = w::Mission::MODE_OBSERVE;
            out.site = p2(site_m);
        }
    }
    out
}
pub fn mission_from_wire(m: &w::Mission) -> Result<d::Mission, WireError> {
    let area = || -> Result<d::Area, WireError> {
        Ok(d::Area { min_m: from_p(&m.area_min, "mission.area_min")?, max_m: from_p(&m.area_max, "mission.area_max")? })
    };
    let goal = match m.mode {
        w::Mission::MODE_NONE => d::MissionGoal::None,
        w::Mission::MODE_COVERAGE => d::MissionGoal::Coverage { area: area()? },
        w::Mission::MODE_RING => {
            finite("mission.safe_radius_m", &[m.safe_radius_m])?;
            d::MissionGoal::Ring {
                area: area()?,
                site_m: from_p(&m.site, "mission.site")?,
                safe_radius_m: m.safe_radius_m,
            }
        }
        w::Mission::MODE_OBSERVE => d::MissionGoal::Observe { site_m: from_p(&m.site, "mission.site")? },
        value => return Err(WireError::UnknownEnum { field: "mission.mode", value }),
    };
    Ok(d::Mission { goal, issued_step: m.issued_step })
}

pub fn tick_to_wire(t: &d::LanderTick) -> w::LanderTick {
    w::LanderTick {
        header: header(t.time_ns),
        step: t.step,
        dt_ns: t.dt_ns,
        lander_id: t.lander_id,
        shutdown: t.shutdown,
        position: p2(t.position_m),
        velocity: v3(t.velocity_m_s),
        heading_rad: t.heading_rad,
        neighbours: t.neighbours.iter().map(beacon_to_wire).collect(),
        ranges: t
            .ranges
            .iter()
            .map(|r| w::RangeReading {
                kind: match r.kind {
                    d::RangeKind::Obstacle => w::RangeReading::KIND_OBSTACLE,
                    d::RangeKind::Wall => w::RangeReading::KIND_WALL,
                },
                offset: v3(r.offset_m),
            })
            .collect(),
        mission: mission_to_wire(&t.mission),
        body: t.body.iter().map(body_to_wire).collect(),
        mothership_in_view: t.science.mothership_in_view,
        camera_frame: t.science.camera_in_view.is_some(),
        camera_in_view: t.science.camera_in_view.unwrap_or(0),
        last_tx: match t.science.last_tx_delivered {
            None => w::LanderTick::TX_NONE,
            Some(true) => w::LanderTick::TX_DELIVERED,
            Some(false) => w::LanderTick::TX_FAILED,
        },
        received: t.science.received.iter().map(record_to_wire).collect(),
    }
}
pub fn tick_from_wire(t: &w::LanderTick) -> Result<d::LanderTick, WireError> {
    finite("tick.heading_rad", &[t.heading_rad])?;
    let mut ranges = Vec::with_capacity(t.ranges.len());
    for r in &t.ranges {
        let kind = match r.kind {
            w::RangeReading::KIND_OBSTACLE => d::RangeKind::Obstacle,
            w::RangeReading::KIND_WALL => d::RangeKind::Wall,
            value => return Err(WireError::UnknownEnum { field: "range.kind", value }),
        };
        ranges.push(d::RangeReading { kind, offset_m: from_v(&r.offset, "range.offset")? });
    }
    if t.body.len() > 1 {
        return Err(WireError::TooLong { field: "tick.body", len: t.body.len(), max: 1 });
    }
    Ok(d::LanderTick {
        step: t.step,
        time_ns: t.header.stamp.to_nanos(),
        dt_ns: t.dt_ns,
        lander_id: t.lander_id,
        shutdown: t.shutdown,
        position_m: from_p(&t.position, "tick.position")?,
        velocity_m_s: from_v(&t.velocity, "tick.velocity")?,
        heading_rad: t.heading_rad,
        neighbours: t.neighbours.iter().map(beacon_from_wire).collect::<Result<_, _>>()?,
        ranges,
        mission: mission_from_wire(&t.mission)?,
        body: t.body.first().map(body_from_wire).transpose()?,
        science: d::Science {
            mothership_in_view: t.mothership_in_view,
            camera_in_view: t.camera_frame.then_some(t.camera_in_view),
            last_tx_delivered: match t.last_tx {
                w::LanderTick::TX_NONE => None,
                w::LanderTick::TX_DELIVERED => Some(true),
                w::LanderTick::TX_FAILED => Some(false),
                value => return Err(WireError::UnknownEnum { field: "tick.last_tx", value }),
            },
            received: t.received.iter().map(record_from_wire).collect::<Result<_, _>>()?,
        },
    })
}

pub fn action_to_wire(a: &d::LanderAction, stamp_ns: u64) -> w::LanderAction {
    w::LanderAction {
        header: header(stamp_ns),
        step: a.step,
        lander_id: a.lander_id,
        force: v3(a.force_n),
        wheel_torque_nm: a.actuation.wheel_torque_nm,
        brakes: a.actuation.brakes,
        thrust_s: a.actuation.thrust_s,
        beacon: beacon_to_wire(&a.beacon),
        report: report_to_wire(&a.report),
        data_send: a.data.is_some(),
        data_to: match a.data.map(|t| t.to) {
            Some(d::DataHop::Lander(id)) => id,
            _ => w::LanderAction::TO_MOTHERSHIP,
        },
        data_record: a.data.map(|t| record_to_wire(&t.record)).unwrap_or_default(),
    }
}
pub fn action_from_wire(a: &w::LanderAction) -> Result<d::LanderAction, WireError> {
    Ok(d::LanderAction {
        step: a.step,
        lander_id: a.lander_id,
        force_n: from_v(&a.force, "action.force")?,
        actuation: {
            finite("action.wheel_torque_nm", &a.wheel_torque_nm)?;
            finite("action.thrust_s", &[a.thrust_s])?;
            d::Actuation { wheel_torque_nm: a.wheel_torque_nm, brakes: a.brakes, thrust_s: a.thrust_s }
        },
        beacon: beacon_from_wire(&a.beacon)?,
        report: report_from_wire(&a.report)?,
        data: if a.data_send {
            let to = match a.data_to {
                w::LanderAction::TO_MOTHERSHIP => d::DataHop::Mothership,
                id => d::DataHop::Lander(id),
            };
            Some(d::DataTx { to, record: record_from_wire(&a.data_record)? })
        } else {
            None
        },
    })
}

pub fn ms_tick_to_wire(t: &d::MothershipTick) -> w::MothershipTick {
    w::MothershipTick {
        header: header(t.time_ns),
        step: t.step,
        dt_ns: t.dt_ns,
        shutdown: t.shutdown,
        reports: t.reports.iter().map(report_to_wire).collect(),
        lost_landers: t.lost_landers.clone(),
        impact_announced: t.impact.is_some(),
        impact_site: t.impact.map(|a| p2(a.site_m)).unwrap_or_default(),
        impact_step: t.impact.map(|a| a.step).unwrap_or(0),
        impact_safe_radius_m: t.impact.map(|a| a.safe_radius_m).unwrap_or(0.0),
        data: t.data.iter().map(record_to_wire).collect(),
    }
}
pub fn ms_tick_from_wire(t: &w::MothershipTick) -> Result<d::MothershipTick, WireError> {
    Ok(d::MothershipTick {
        step: t.step,
        time_ns: t.header.stamp.to_nanos(),
        dt_ns: t.dt_ns,
        shutdown: t.shutdown,
        reports: t.reports.iter().map(report_from_wire).collect::<Result<_, _>>()?,
        lost_landers: t.lost_landers.clone(),
        impact: if t.impact_announced {
            finite("mothership_tick.impact_site", &[t.impact_site.x, t.impact_site.y])?;
            finite("mothership_tick.impact_safe_radius_m", &[t.impact_safe_radius_m])?;
            Some(d::ImpactAnnouncement {
                site_m: [t.impact_site.x, t.impact_site.y],
                step: t.impact_step,
                safe_radius_m: t.impact_safe_radius_m,
            })
        } else {
            None
        },
        data: t.data.iter().map(record_from_wire).collect::<Result<_, _>>()?,
    })
}

pub fn ms_action_to_wire(a: &d::MothershipAction, stamp_ns: u64) -> w::MothershipAction {
    w::MothershipAction {
        header: header(stamp_ns),
        step: a.step,
        issue_mission: a.issue.is_some(),
        mission: mission_to_wire(&a.issue.unwrap_or(d::Mission::NONE)),
        records_received: a.received.records,
        camera_records_received: a.received.camera_records,
        seismic_records_received: a.received.seismic_records,
        bytes_received: a.received.bytes,
        detections_received: a.received.detections,
        sectors_received: a.received.sectors.clone(),
        landers_received: a.received.origins.clone(),
    }
}
pub fn ms_action_from_wire(a: &w::MothershipAction) -> Result<d::MothershipAction, WireError> {
    let issue = if a.issue_mission { Some(mission_from_wire(&a.mission)?) } else { None };
    let received = d::ScienceReceived {
        records: a.records_received,
        bytes: a.bytes_received,
        camera_records: a.camera_records_received,
        seismic_records: a.seismic_records_received,
        detections: a.detections_received,
        sectors: a.sectors_received.clone(),
        origins: a.landers_received.clone(),
    };
    Ok(d::MothershipAction { step: a.step, issue, received })
}

pub fn metrics_to_wire(m: &hopswarm_world::SwarmMetrics, stamp_ns: u64) -> w::SwarmMetrics {
    w::SwarmMetrics {
        header: header(stamp_ns),
        step: m.step,
        coverage: m.coverage,
        coverage_error: m.coverage_error,
        eq13_area_m2: m.eq13_area_m2,
        mean_degree: m.mean_degree,
        min_degree: m.min_degree,
        components: m.components,
        landers_live: m.landers_live,
        landers_settled: m.landers_settled,
        landers_unresponsive: m.landers_unresponsive,
        cumulative_displacement_m: m.cumulative_displacement_m,
        cumulative_energy_j: m.cumulative_energy_j,
        hops: m.hops,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tick() -> d::LanderTick {
        d::LanderTick {
            step: 3,
            time_ns: 3_000_000_000,
            dt_ns: 1_000_000_000,
            lander_id: 2,
            shutdown: false,
            position_m: [1.5, -0.25],
            velocity_m_s: [0.1, 0.2],
            heading_rad: 0.3,
            neighbours: vec![d::Beacon {
                lander_id: 4,
                position_m: [2.0, 1.0],
                heading_rad: 1.0,
                degree: 3,
                hops_to_mothership: 2,
            }],
            ranges: vec![d::RangeReading { kind: d::RangeKind::Wall, offset_m: [0.0, 1.0] }],
            mission: d::Mission {
                goal: d::MissionGoal::Ring {
                    area: d::Area { min_m: [-15.0, -15.0], max_m: [15.0, 15.0] },
                    site_m: [3.0, -1.0],
                    safe_radius_m: 6.0,
                },
                issued_step: 1,
            },
            body: Some(d::BodyState {
                position_m: [1.5, -0.25, 0.125],
                velocity_m_s: [0.1, 0.2, -0.01],
                attitude_xyzw: [0.0, 0.6, 0.0, 0.8],
                angular_velocity_rad_s: [0.01, 0.0, -0.02],
                specific_force_m_s2: [0.0, 0.0, 1e-4],
                wheel_speed_rad_s: [10.0, -20.0, 0.5],
                propellant_kg: 0.05,
                mass_kg: 1.0,
                contacts: 0b1111,
                gravity_m_s2: [0.0, 1e-6, -2e-4],
                escape_speed_m_s: 0.45,
            }),
            science: d::Science {
                mothership_in_view: false,
                camera_in_view: Some(12),
                last_tx_delivered: Some(false),
                received: vec![d::DataRecord {
                    origin: 9,
                    step: 2,
                    kind: d::RecordKind::Seismic,
                    bytes: 480,
                    detections: 20,
                    sector: 5,
                }],
            },
        }
    }

    #[test]
    fn ticks_round_trip_exactly_through_cdr() {
        let t = tick();
        let bytes = hopswarm_msgs::encode(&tick_to_wire(&t));
        let back: w::LanderTick = hopswarm_msgs::decode(&bytes).unwrap();
        assert_eq!(tick_from_wire(&back).unwrap(), t);
    }

    #[test]
    fn malformed_wire_values_are_rejected() {
        let mut wt = tick_to_wire(&tick());
        wt.mission.mode = 9;
        assert!(matches!(tick_from_wire(&wt), Err(WireError::UnknownEnum { .. })));
        let mut wt = tick_to_wire(&tick());
        wt.position.x = f64::NAN;
        assert!(matches!(tick_from_wire(&wt), Err(WireError::NonFinite { .. })));
        let mut wt = tick_to_wire(&tick());
        wt.body[0].orientation.w = 2.0;
        assert!(matches!(tick_from_wire(&wt), Err(WireError::NotUnit { .. })));
        let mut wt = tick_to_wire(&tick());
        wt.body.push(wt.body[0]);
        assert!(matches!(tick_from_wire(&wt), Err(WireError::TooLong { .. })));
        let mut wt = tick_to_wire(&tick());
        wt.body[0].wheel_speed_rad_s[1] = f64::INFINITY;
        assert!(matches!(tick_from_wire(&wt), Err(WireError::NonFinite { .. })));
        let mut wt = tick_to_wire(&tick());
        wt.received[0].kind = 7;
        assert!(matches!(tick_from_wire(&wt), Err(WireError::UnknownEnum { field: "record.kind", .. })));
        let mut wt = tick_to_wire(&tick());
        wt.last_tx = 3;
        assert!(matches!(tick_from_wire(&wt), Err(WireError::UnknownEnum { field: "tick.last_tx", .. })));
    }
}
