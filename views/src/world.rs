//! The standard views of the world for people and tools: `/tf`, odometry, markers,
//! diagnostics, built from the world core's state, and (rigid-body model) the static scene:
//! `/tf_static` and the terrain's shape. Pure functions, no I/O.

use crate::convert::header;
use crate::names;
use hopswarm_msgs::builtin_interfaces::{Duration, Time};
use hopswarm_msgs::diagnostic_msgs::{DiagnosticArray, DiagnosticStatus, KeyValue};
use hopswarm_msgs::geometry_msgs::{
    Point, Pose, PoseWithCovariance, Quaternion, Transform, TransformStamped, Twist, TwistWithCovariance, Vector3,
};
use hopswarm_msgs::lander_msgs::{ImpactEvent, ImpactStatus, LanderStatus};
use hopswarm_msgs::nav_msgs::Odometry;
use hopswarm_msgs::sensor_msgs::Imu;
use hopswarm_msgs::std_msgs::{ColorRGBA, Header};
use hopswarm_msgs::tf2_msgs::TFMessage;
use hopswarm_msgs::visualization_msgs::{Marker, MarkerArray};
use hopswarm_proto::{BodyState, LanderId, MissionGoal};
use hopswarm_world::{Body, Standing, World};

fn point(p: [f64; 2]) -> Point {
    Point { x: p[0], y: p[1], z: 0.0 }
}

fn quat(b: &BodyState) -> Quaternion {
    let [x, y, z, w] = b.attitude_xyzw;
    Quaternion { x, y, z, w }
}

/// `v` (in `map` axes) in the axes of a body whose attitude is `map_from_body`.
fn in_body_axes(map_from_body_xyzw: [f64; 4], v: [f64; 3]) -> [f64; 3] {
    let [x, y, z, w] = map_from_body_xyzw;
    let q = nalgebra::UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(w, x, y, z));
    q.inverse_transform_vector(&nalgebra::Vector3::from(v)).into()
}

fn v3(v: [f64; 3]) -> Vector3 {
    Vector3 { x: v[0], y: v[1], z: v[2] }
}

/// One `TFMessage` with every lander's `base_link` under `map` (full 6-DOF pose in the
/// rigid-body model, position and heading in the plane otherwise).
pub fn tf(world: &World, stamp_ns: u64) -> TFMessage {
    let transforms = world
        .bodies()
        .iter()
        .enumerate()
        .map(|(i, b)| {
            let transform = match world.rigid() {
                Some(r) => {
                    let (p, q) = r.pose_map(i);
                    Transform { translation: v3(p), rotation: Quaternion { x: q.i, y: q.j, z: q.k, w: q.w } }
                }
                None => Transform {
                    translation: Vector3 { x: b.position_m[0], y: b.position_m[1], z: 0.0 },
                    rotation: Quaternion::from_yaw(b.heading_rad),
                },
            };
            TransformStamped { header: header(stamp_ns), child_frame_id: names::base_link(i as LanderId), transform }
        })
        .collect();
    TFMessage { transforms }
}

/// Rigid-body model: lander `id`'s odometry: pose in `map`; twist in its own axes (the
/// message's `child_frame_id`): velocity relative to the terrain and body rates (with
/// `twist_in_body` false, recording format 1, the velocity in `map` axes).
pub fn odom_3d(id: LanderId, s: &BodyState, stamp_ns: u64, twist_in_body: bool) -> Odometry {
    let v = if twist_in_body { in_body_axes(s.attitude_xyzw, s.velocity_m_s) } else { s.velocity_m_s };
    Odometry {
        header: header(stamp_ns),
        child_frame_id: names::base_link(id),
        pose: PoseWithCovariance {
            pose: Pose {
                position: Point { x: s.position_m[0], y: s.position_m[1], z: s.position_m[2] },
                orientation: quat(s),
            },
            ..Default::default()
        },
        twist: TwistWithCovariance {
            // nav_msgs/Odometry: "the twist in this message should be specified in the
            // coordinate frame given by the child_frame_id", the body's axes (REP-105)
            twist: Twist { linear: v3(v), angular: v3(s.angular_velocity_rad_s) },
            ..Default::default()
        },
    }
}

/// Rigid-body model: lander `id`'s IMU in its body frame: attitude in `map`, gyro (inertial
/// rates) and accelerometer (non-gravitational specific force). Covariances unknown (0).
pub fn imu(id: LanderId, s: &BodyState, stamp_ns: u64) -> Imu {
    Imu {
        header: Header { stamp: Time::from_nanos(stamp_ns), frame_id: names::base_link(id) },
        orientation: quat(s),
        angular_velocity: v3(s.angular_velocity_rad_s),
        linear_acceleration: v3(s.specific_force_m_s2),
        ..Default::default()
    }
}

/// Rigid-body model: lander `i`'s actuators and contact state after the last step.
pub fn status(world: &World, i: usize, stamp_ns: u64) -> Option<LanderStatus> {
    let r = world.rigid()?;
    let (st, log) = (&r.states[i], &r.logs[i]);
    Some(LanderStatus {
        header: header(stamp_ns),
        lander_id: i as u16,
        wheel_speed_rad_s: st.wheel_speed_rad_s,
        wheel_torque_nm: log.actuation.wheel_torque_nm,
        brakes: log.actuation.brakes,
        thrust_s: log.actuation.thrust_s,
        propellant_kg: st.propellant_kg,
        mass_kg: st.mass_kg(&r.params),
        contacts: log.contact_mask(),
        sliding: log.report.contacts_sliding > 0,
        at_rest: r.at_rest(i),
        propellant_used_kg: log.propellant_used_kg,
        wheel_energy_j: log.wheel_energy_j,
        hops: log.hops,
    })
}

/// Lander `id`'s odometry: its pose in `map`, its velocity in its own axes (`base_link`
/// heads along the heading; the planar model has no rotational dynamics: the heading follows
/// the velocity, so the angular velocity is left 0).
pub fn odom(id: LanderId, b: &Body, stamp_ns: u64, twist_in_body: bool) -> Odometry {
    let (sin, cos) = if twist_in_body { b.heading_rad.sin_cos() } else { (0.0, 1.0) };
    let [vx, vy] = b.velocity_m_s;
    Odometry {
        header: header(stamp_ns),
        child_frame_id: names::base_link(id),
        pose: PoseWithCovariance {
            pose: Pose { position: point(b.position_m), orientation: Quaternion::from_yaw(b.heading_rad) },
            ..Default::default()
        },
        twist: TwistWithCovariance {
            twist: Twist {
                linear: Vector3 { x: cos * vx + sin * vy, y: -sin * vx + cos * vy, z: 0.0 },
                ..Default::default()
            },
            ..Default::default()
        },
    }
}

fn marker(stamp_ns: u64, ns: &str, id: i32, kind: i32, color: ColorRGBA) -> Marker {
    Marker {
        header: header(stamp_ns),
        ns: ns.to_string(),
        id,
        r#type: kind,
        action: Marker::ADD,
        pose: Pose::default(),
        scale: Vector3 { x: 1.0, y: 1.0, z: 1.0 },
        color,
        lifetime: Duration::default(),
        ..Default::default()
    }
}

/// Landers, links, obstacles, the target area and the impact site.
pub fn markers(world: &World, stamp_ns: u64) -> MarkerArray {
    let s = world.scenario();
    let mut out = Vec::new();
    let live: Vec<[f64; 2]> = world
        .bodies()
        .iter()
        .zip(world.standing())
        .filter(|(_, st)| **st == Standing::Active)
        .map(|(b, _)| b.position_m)
        .collect();
    let mut landers = marker(stamp_ns, "landers", 0, Marker::SPHERE_LIST, ColorRGBA::new(0.1, 0.1, 0.1, 1.0));
    landers.scale = Vector3 { x: 0.4, y: 0.4, z: 0.4 };
    landers.points = live.iter().map(|&p| point(p)).collect();
    out.push(landers);
    let mut links = marker(stamp_ns, "links", 0, Marker::LINE_LIST, ColorRGBA::new(0.2, 0.4, 0.9, 0.8));
    links.scale = Vector3 { x: 0.05, y: 0.0, z: 0.0 };
    let rc2 = s.radio.comm_range_m * s.radio.comm_range_m;
    for (i, p) in live.iter().enumerate() {
        for q in &live[i + 1..] {
            if (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) <= rc2 {
                links.points.push(point(*p));
                links.points.push(point(*q));
            }
        }
    }
    out.push(links);
    for (k, o) in world.obstacles().iter().enumerate() {
        let mut m = marker(stamp_ns, "obstacles", k as i32, Marker::CYLINDER, ColorRGBA::new(0.85, 0.1, 0.1, 1.0));
        m.pose.position = point(o.center_m);
        m.scale = Vector3 { x: 2.0 * o.radius_m, y: 2.0 * o.radius_m, z: 0.5 };
        out.push(m);
    }
    let a = world.area();
    let mut area = marker(stamp_ns, "area", 0, Marker::LINE_STRIP, ColorRGBA::new(0.5, 0.5, 0.5, 1.0));
    area.scale = Vector3 { x: 0.08, y: 0.0, z: 0.0 };
    area.points = [
        [a.min_m[0], a.min_m[1]],
        [a.max_m[0], a.min_m[1]],
        [a.max_m[0], a.max_m[1]],
        [a.min_m[0], a.max_m[1]],
        a.min_m,
    ]
    .iter()
    .map(|&p| point(p))
    .collect();
    out.push(area);
    if let MissionGoal::Ring { site_m, safe_radius_m, .. } = world.mission().goal {
        let mut m = marker(stamp_ns, "impact_site", 0, Marker::CYLINDER, ColorRGBA::new(1.0, 0.6, 0.0, 0.3));
        m.pose.position = point(site_m);
        m.scale = Vector3 { x: 2.0 * safe_radius_m, y: 2.0 * safe_radius_m, z: 0.05 };
        out.push(m);
    }
    MarkerArray { markers: out }
}

/// Rigid-body model: `/tf_static` with the terrain frame `asteroid` under `map`, or `None` in the
/// planar model. `map` is the site's tangent-plane chart (origin on the surface, east, north,
/// up); `asteroid` is the frame the dynamics integrate in (for a body: body-fixed, origin at the
/// centre of mass), so `p_map = rotation * p_asteroid + translation`, exactly the chart the
/// landers' poses on `/tf` are expressed in.
pub fn tf_static(world: &World, stamp_ns: u64) -> Option<TFMessage> {
    let site = &world.rigid()?.setup.site;
    let (o, rows) = (site.origin(), [site.east(), site.north(), site.up()]);
    // map_from_asteroid has the chart axes as rows; the asteroid origin sits at -o in the chart
    let m = rows.map(|r| [r.x, r.y, r.z]);
    let t = rows.map(|r| -(r.x * o.x + r.y * o.y + r.z * o.z));
    Some(TFMessage {
        transforms: vec![TransformStamped {
            header: header(stamp_ns),
            child_frame_id: names::ASTEROID_FRAME.to_string(),
            transform: Transform { translation: v3(t), rotation: quat_from_matrix(&m) },
        }],
    })
}

/// The unit quaternion of a rotation matrix (rows `m[i]`), by Shepperd's method: the largest of
/// w, x, y, z is taken from the diagonal, the others from the off-diagonal sums, so no branch
/// divides by a small number.
fn quat_from_matrix(m: &[[f64; 3]; 3]) -> Quaternion {
    let trace = m[0][0] + m[1][1] + m[2][2];
    let (w, x, y, z) = if trace > 0.0 {
        let s = 2.0 * (trace + 1.0).sqrt();
        (s / 4.0, (m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s)
    } else if m[0][0] > m[1][1] && m[0][0] > m[2][2] {
        let s = 2.0 * (1.0 + m[0][0] - m[1][1] - m[2][2]).sqrt();
        ((m[2][1] - m[1][2]) / s, s / 4.0, (m[0][1] + m[1][0]) / s, (m[0][2] + m[2][0]) / s)
    } else if m[1][1] > m[2][2] {
        let s = 2.0 * (1.0 + m[1][1] - m[0][0] - m[2][2]).sqrt();
        ((m[0][2] - m[2][0]) / s, (m[0][1] + m[1][0]) / s, s / 4.0, (m[1][2] + m[2][1]) / s)
    } else {
        let s = 2.0 * (1.0 + m[2][2] - m[0][0] - m[1][1]).sqrt();
        ((m[1][0] - m[0][1]) / s, (m[0][2] + m[2][0]) / s, (m[1][2] + m[2][1]) / s, s / 4.0)
    };
    let n = (w * w + x * x + y * y + z * z).sqrt();
    Quaternion { x: x / n, y: y / n, z: z / n, w: w / n }
}

/// The colour of the terrain marker: regolith grey, opaque (one colour for the whole marker).
const TERRAIN_COLOR: ColorRGBA = ColorRGBA { r: 0.55, g: 0.52, b: 0.48, a: 1.0 };

/// How far the `flat` plate reaches beyond the target area on each side, m.
const PLATE_MARGIN_M: f64 = 10.0;

fn terrain_marker(stamp_ns: u64, points: Vec<Point>) -> Marker {
    Marker {
        header: Header { stamp: Time::from_nanos(stamp_ns), frame_id: names::ASTEROID_FRAME.to_string() },
        ns: "terrain".to_string(),
        id: 0,
        r#type: Marker::TRIANGLE_LIST,
        action: Marker::ADD,
        pose: Pose::default(),
        scale: Vector3 { x: 1.0, y: 1.0, z: 1.0 },
        color: TERRAIN_COLOR,
        lifetime: Duration::default(), // forever
        frame_locked: true,
        points,
        ..Default::default()
    }
}

/// Rigid-body model on a mesh terrain: the shape model as one `TRIANGLE_LIST` marker in frame
/// `asteroid`, three points per face in the mesh's face order and winding (outward normals), the
/// vertices exactly as the dynamics use them (m).
pub fn asteroid_mesh(vertices: &[[f64; 3]], faces: &[[u32; 3]], stamp_ns: u64) -> Marker {
    let points =
        faces.iter().flat_map(|f| f.map(|i| vertices[i as usize])).map(|[x, y, z]| Point { x, y, z }).collect();
    terrain_marker(stamp_ns, points)
}

/// Rigid-body model on the `flat` terrain: the plate `z = 0` of frame `asteroid` (two
/// triangles, upward normal) under the target area plus [`PLATE_MARGIN_M`] on each side.
/// Boulders are not drawn here: `/swarm/markers` shows them as obstacles.
pub fn flat_plate(world: &World, stamp_ns: u64) -> Marker {
    let a = world.area();
    let (x0, y0) = (a.min_m[0] - PLATE_MARGIN_M, a.min_m[1] - PLATE_MARGIN_M);
    let (x1, y1) = (a.max_m[0] + PLATE_MARGIN_M, a.max_m[1] + PLATE_MARGIN_M);
    let points = [[x0, y0], [x1, y0], [x1, y1], [x0, y0], [x1, y1], [x0, y1]].iter().map(|&p| point(p)).collect();
    terrain_marker(stamp_ns, points)
}

pub use hopswarm_lockstep::Counters;

fn kv(key: &str, value: impl ToString) -> KeyValue {
    KeyValue { key: key.to_string(), value: value.to_string() }
}

/// `/diagnostics`: the lockstep's health and one entry per lost lander.
pub fn diagnostics(world: &World, c: &Counters, stamp_ns: u64) -> DiagnosticArray {
    let lost = world.lost_landers();
    let level = if c.rejected_total() > 0 || !lost.is_empty() || c.unresponsive > 0 {
        DiagnosticStatus::WARN
    } else {
        DiagnosticStatus::OK
    };
    let message = if level == DiagnosticStatus::OK {
        "all landers answering".to_string()
    } else {
        format!(
            "{} lost, {} unresponsive answers, {} rejected messages",
            lost.len(),
            c.unresponsive,
            c.rejected_total()
        )
    };
    let mut status = vec![DiagnosticStatus {
        level,
        name: "world_node: lockstep".to_string(),
        message,
        hardware_id: "world".to_string(),
        values: vec![
            kv("step", world.step()),
            kv("landers_expected", world.expected_landers().len()),
            kv("landers_lost", lost.len()),
            kv("unresponsive_answers", c.unresponsive),
            kv("rejected_non_finite", c.rejected_non_finite),
            kv("rejected_wrong_step", c.rejected_wrong_step),
            kv("rejected_wrong_lander", c.rejected_wrong_lander),
            kv("rejected_out_of_range", c.rejected_out_of_range),
            kv("rejected_not_expected", c.rejected_not_expected),
            kv("rejected_impostor", c.rejected_impostor),
            kv("rejected_malformed", c.rejected_malformed),
            kv("duplicate_answers", c.duplicate_answers),
            kv("landers_rejoined", c.rejoined),
        ],
    }];
    for (i, st) in world.standing().iter().enumerate() {
        if let Standing::Lost { at_step } = st {
            status.push(DiagnosticStatus {
                level: DiagnosticStatus::ERROR,
                name: format!("world_node: {}", names::lander_ns(i as LanderId)),
                message: format!("lost at step {at_step}"),
                hardware_id: names::lander_ns(i as LanderId),
                values: vec![kv("lost_at_step", at_step)],
            });
        }
    }
    // the hardware faults acting now: the scenario's (`[[faults.events]]`) and the impact's damage
    let k = world.step().saturating_sub(1);
    let (scenario, damage) = (&world.scenario().faults.events, world.damage_faults());
    for i in 0..world.lander_count() {
        let id = i as LanderId;
        let scenario_faults =
            hopswarm_scenario::faults::hardware_faults(scenario, id, k).map(|f| (f, "scenario fault"));
        let damage_faults = hopswarm_scenario::faults::hardware_faults(damage, id, k).map(|f| (f, "impact damage"));
        for (f, source) in scenario_faults.chain(damage_faults) {
            let what = match f.kind {
                hopswarm_scenario::FaultKind::Wheel => format!("wheel {} failed", f.axis),
                kind => format!("{} failed", kind.as_str()),
            };
            let until = if f.steps == 0 { "for good".to_string() } else { format!("for {} steps", f.steps) };
            status.push(DiagnosticStatus {
                level: DiagnosticStatus::WARN,
                name: format!("world_node: {}", names::lander_ns(id)),
                message: format!("{what} ({source} from step {}, {until})", f.step),
                hardware_id: names::lander_ns(id),
                values: vec![kv("fault", f.kind.as_str()), kv("fault_from_step", f.step)],
            });
        }
    }
    DiagnosticArray { header: header(stamp_ns), status }
}

/// The impact as it struck (`/impact/event`), once it has.
pub fn impact_event(world: &World, stamp_ns: u64) -> Option<ImpactEvent> {
    let (r, imp) = (world.rigid()?, world.impact()?);
    let cloud = imp.cloud.as_ref()?;
    let (site, normal) = imp.site_normal_map(&r.setup.site);
    let v = r.setup.site.terrain_from_map().inverse() * imp.velocity_m_s;
    Some(ImpactEvent {
        header: header(stamp_ns),
        step: imp.step,
        site: Point { x: site[0], y: site[1], z: site[2] },
        normal: v3(normal),
        impactor_velocity: Vector3 { x: v.x, y: v.y, z: v.z },
        impactor_mass_kg: imp.spec.mass_kg,
        kinetic_energy_j: imp.energy_j,
        material: imp.crater.material.name.to_string(),
        regime: imp.crater.regime.name().to_string(),
        crater_radius_m: imp.crater.radius_m,
        crater_depth_m: imp.depth_m,
        local_gravity_m_s2: imp.gravity_m_s2,
        ejecta_mass_kg: cloud.mass_per_tracer_kg() * cloud.len() as f64,
        tracers: cloud.len() as u32,
        lofting_radius_m: imp.lofting_radius_m,
        safe_radius_m: imp.safe_radius_m,
        momentum_enhancement_beta: imp.momentum.beta,
        escape_speed_m_s: imp.escape_speed_m_s,
        escaping_momentum_enhancement_beta: imp.escaping.beta,
        crater_formation_time_s: imp.formation_time_s,
        ejection_end_s: imp.ejection_end_s,
    })
}

/// The tracers and the landers after the impact (`/impact/status`), once it has struck.
pub fn impact_status(world: &World, stamp_ns: u64) -> Option<ImpactStatus> {
    let imp = world.impact().filter(|i| i.happened())?;
    let t = imp.tally();
    let (hit, lofted, escaped) = imp.fate_lists();
    let (camera, radio) = imp.damage_lists();
    let d = world.science().map(|s| &s.delivered);
    Some(ImpactStatus {
        header: header(stamp_ns),
        step: world.step().saturating_sub(1),
        tracers_in_flight: t.in_flight.count as u32,
        tracers_landed: t.landed.count as u32,
        tracers_escaped: t.escaped.count as u32,
        mass_in_flight_kg: t.in_flight.mass_kg,
        mass_landed_kg: t.landed.mass_kg,
        mass_escaped_kg: t.escaped.mass_kg,
        landers_hit: hit,
        landers_lofted: lofted,
        landers_escaped: escaped,
        landers_camera_obscured: camera,
        landers_radio_damaged: radio,
        ejecta_fluence_kg_m2: imp.fates.iter().map(|f| f.deposit.fluence_kg_m2).collect(),
        ejecta_momentum_n_s_m2: imp.fates.iter().map(|f| f.deposit.momentum_n_s_m2).collect(),
        camera_transmission: (0..imp.fates.len()).map(|i| imp.camera_transmission(i)).collect(),
        records_delivered: d.map_or(0, |d| d.records),
        camera_records_delivered: d.map_or(0, |d| d.camera_records),
        seismic_records_delivered: d.map_or(0, |d| d.seismic_records),
        relayed_records_delivered: d.map_or(0, |d| d.relayed),
        bytes_delivered: d.map_or(0, |d| d.bytes),
        detections_delivered: d.map_or(0, |d| d.detections),
        sectors_delivered: d.map(|d| d.sectors()).unwrap_or_default(),
        tracers_pending: t.pending.count as u32,
        mass_pending_kg: t.pending.mass_kg,
    })
}

/// The in-flight ejecta tracers as a POINTS marker in the `asteroid` frame (`/impact/ejecta`).
pub fn ejecta_marker(world: &World, stamp_ns: u64) -> Option<Marker> {
    let cloud = world.impact()?.cloud.as_ref()?;
    let mut m = marker(stamp_ns, "ejecta", 0, Marker::POINTS, ColorRGBA::new(0.95, 0.75, 0.3, 1.0));
    m.header.frame_id = names::ASTEROID_FRAME.to_string();
    m.scale = Vector3 { x: 0.15, y: 0.15, z: 0.0 };
    m.points = cloud.in_flight().map(|(_, p)| Point { x: p.x, y: p.y, z: p.z }).collect();
    Some(m)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `q` applied to `v` (v + 2w (q x v) + 2 q x (q x v)).
    fn rotate(q: &Quaternion, v: [f64; 3]) -> [f64; 3] {
        let cross = |a: [f64; 3], b: [f64; 3]| {
            [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
        };
        let u = [q.x, q.y, q.z];
        let t = cross(u, v).map(|c| 2.0 * c);
        let ut = cross(u, t);
        [0, 1, 2].map(|i| v[i] + q.w * t[i] + ut[i])
    }

    fn matrix(q: &Quaternion) -> [[f64; 3]; 3] {
        let cols = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]].map(|e| rotate(q, e));
        [0, 1, 2].map(|i| [cols[0][i], cols[1][i], cols[2][i]])
    }

    #[test]
    fn quaternion_from_matrix_round_trips_in_every_branch() {
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let cases = [
            Quaternion { x: 0.0, y: 0.0, z: 0.0, w: 1.0 },
            Quaternion { x: 1.0, y: 0.0, z: 0.0, w: 0.0 },
            Quaternion { x: 0.0, y: 1.0, z: 0.0, w: 0.0 },
            Quaternion { x: 0.0, y: 0.0, z: 1.0, w: 0.0 },
            Quaternion { x: h, y: 0.0, z: h, w: 0.0 },
            Quaternion { x: 0.1, y: -0.7, z: 0.3, w: 0.2 },
            Quaternion { x: 0.5, y: 0.5, z: -0.5, w: 0.5 },
        ];
        for q in cases {
            let n = (q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w).sqrt();
            let q = Quaternion { x: q.x / n, y: q.y / n, z: q.z / n, w: q.w / n };
            let back = quat_from_matrix(&matrix(&q));
            // q and -q are the same rotation
            let dot = q.x * back.x + q.y * back.y + q.z * back.z + q.w * back.w;
            assert!((dot.abs() - 1.0).abs() < 1e-14, "{q:?} -> {back:?}");
        }
    }

    fn rigid_world(kind: &str) -> World {
        let text = format!(
            "name = \"t\"\nlanders = 3\nsteps = 1\n[dynamics]\nmodel = \"rigid_body\"\n[terrain]\nkind = \"{kind}\"\n\
             fast_gravity = false\nsite_direction = [1.0, 0.2, 0.1]\n"
        );
        let s = hopswarm_scenario::Scenario::from_toml(&text, "t.toml").unwrap();
        hopswarm_terrain_io::load_world(&s, std::path::Path::new("t.toml")).unwrap()
    }

    #[test]
    fn tf_static_maps_the_terrain_frame_onto_the_landers_map_poses() {
        for kind in ["two_lobed", "flat"] {
            let w = rigid_world(kind);
            let tf = tf_static(&w, 0).unwrap();
            assert_eq!(tf.transforms.len(), 1);
            let t = &tf.transforms[0];
            assert_eq!((t.header.frame_id.as_str(), t.child_frame_id.as_str()), ("map", "asteroid"));
            let r = w.rigid().unwrap();
            for i in 0..w.lander_count() {
                let p = r.states[i].pos_m;
                let q = rotate(&t.transform.rotation, [p.x, p.y, p.z]);
                let tr = &t.transform.translation;
                let got = [q[0] + tr.x, q[1] + tr.y, q[2] + tr.z];
                let (want, _) = r.pose_map(i);
                assert!((0..3).all(|c| (got[c] - want[c]).abs() < 1e-9), "{kind}, lander {i}: {got:?} != {want:?}");
            }
        }
    }

    #[test]
    fn the_terrain_marker_has_three_points_per_face_in_the_asteroid_frame() {
        let vertices = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let faces = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
        let m = asteroid_mesh(&vertices, &faces, 7);
        assert_eq!((m.r#type, m.header.frame_id.as_str(), m.points.len()), (Marker::TRIANGLE_LIST, "asteroid", 12));
        assert_eq!(m.points[3..6], [point([0.0, 0.0]), point([1.0, 0.0]), Point { x: 0.0, y: 0.0, z: 1.0 }]);
        assert!(m.colors.is_empty() && m.color.a == 1.0);
        let plate = flat_plate(&rigid_world("flat"), 0);
        assert_eq!(plate.points.len(), 6);
        assert!(plate.points.iter().all(|p| p.z == 0.0));
    }

    #[test]
    fn the_planar_model_has_no_static_scene() {
        let s = hopswarm_scenario::Scenario::from_toml("name = \"t\"\nlanders = 2\nsteps = 1\n", "t.toml").unwrap();
        assert_eq!(tf_static(&World::new(&s, "t.toml").unwrap(), 0), None);
    }

    /// nav_msgs/Odometry.msg: "The twist in this message should be specified in the coordinate
    /// frame given by the child_frame_id" (the lander's `base_link`): a lander yawed +90 deg
    /// about map z moving along map +x moves along its own -y, and one rolled 90 deg about map
    /// x moving up map z moves along its own +y; a planar lander moves along its own +x.
    #[test]
    fn odometry_twists_are_in_the_landers_own_axes() {
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let yawed = BodyState { attitude_xyzw: [0.0, 0.0, h, h], velocity_m_s: [2.0, 0.0, 0.0], ..Default::default() };
        let rolled = BodyState { attitude_xyzw: [h, 0.0, 0.0, h], velocity_m_s: [0.0, 0.0, 3.0], ..Default::default() };
        for (s, want) in [(yawed, [0.0, -2.0, 0.0]), (rolled, [0.0, 3.0, 0.0])] {
            let l = odom_3d(0, &s, 0, true).twist.twist.linear;
            for (got, want) in [l.x, l.y, l.z].into_iter().zip(want) {
                assert!((got - want).abs() < 1e-12, "{:?} in body axes: {:?}, want {want:?}", s.velocity_m_s, l);
            }
        }
        let b = Body { position_m: [0.0, 0.0], velocity_m_s: [-0.3, 0.4], heading_rad: 0.4f64.atan2(-0.3) };
        let o = odom(0, &b, 0, true);
        assert_eq!(odom(0, &b, 0, false).twist.twist.linear.x, -0.3, "format 1: map axes");
        let l = o.twist.twist.linear;
        assert!((l.x - 0.5).abs() < 1e-12 && l.y.abs() < 1e-12 && l.z == 0.0, "{l:?}");
        assert_eq!(o.child_frame_id, "lander_000/base_link");
    }
}
