//! Everything the world writes, as plain data, in the order it writes it: the static scene when
//! stepping starts; for each step, `/clock` and the ticks, the answers it took, then the
//! telemetry of the integrated step (`/tf`, odometry, IMU and status, metrics, markers, the
//! impact's topics, `/diagnostics`) at the cadences the scenario sets.
//!
//! The world node publishes and records these messages; `hopswarm resim` regenerates them from
//! the in-process twin and compares them with a recording, byte for byte. One definition of
//! what a run writes, so the two cannot drift apart.

use crate::convert;
use crate::names;
use crate::world as views;
use hopswarm_lockstep::Counters;
use hopswarm_msgs::builtin_interfaces::Time;
use hopswarm_msgs::diagnostic_msgs::DiagnosticArray;
use hopswarm_msgs::lander_msgs::{
    EntityStateSet, ImpactEvent, ImpactStatus, LanderAction, LanderStatus, LanderTick, MothershipAction,
    MothershipTick, SwarmMetrics,
};
use hopswarm_msgs::nav_msgs::Odometry;
use hopswarm_msgs::rosgraph_msgs::Clock;
use hopswarm_msgs::sensor_msgs::Imu;
use hopswarm_msgs::tf2_msgs::TFMessage;
use hopswarm_msgs::visualization_msgs::{Marker, MarkerArray};
use hopswarm_msgs::{DecodeError, RosMessage};
use hopswarm_proto::LanderId;
use hopswarm_world::World;

/// One message the world writes.
// (built once and moved to its writer: boxing the large ticks would only add an allocation each)
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum Msg {
    Clock(Clock),
    Tick(LanderId, LanderTick),
    MothershipTick(MothershipTick),
    /// An answer the world took (recorded, not published).
    Action(LanderId, LanderAction),
    /// The mothership's answer the world took (recorded, not published).
    MothershipAction(MothershipAction),
    Tf(TFMessage),
    Odom(LanderId, Odometry),
    Imu(LanderId, Imu),
    Status(LanderId, LanderStatus),
    Metrics(SwarmMetrics),
    Markers(MarkerArray),
    Diagnostics(DiagnosticArray),
    TfStatic(TFMessage),
    Mesh(Marker),
    ImpactEvent(ImpactEvent),
    ImpactStatus(ImpactStatus),
    Ejecta(Marker),
    /// A `SetEntityState` call the world applied between two steps (recorded, not published;
    /// resim applies it again at the same time).
    SetEntityState(EntityStateSet),
}

/// A message with the sim time it is stamped and recorded at.
pub type Stamped = (u64, Msg);

/// Apply `$f` to the message inside any variant.
macro_rules! each {
    ($m:expr, $x:ident => $f:expr) => {
        match $m {
            Msg::Clock($x) => $f,
            Msg::Tick(_, $x) => $f,
            Msg::MothershipTick($x) => $f,
            Msg::Action(_, $x) => $f,
            Msg::MothershipAction($x) => $f,
            Msg::Tf($x) | Msg::TfStatic($x) => $f,
            Msg::Odom(_, $x) => $f,
            Msg::Imu(_, $x) => $f,
            Msg::Status(_, $x) => $f,
            Msg::Metrics($x) => $f,
            Msg::Markers($x) => $f,
            Msg::Diagnostics($x) => $f,
            Msg::Mesh($x) | Msg::Ejecta($x) => $f,
            Msg::ImpactEvent($x) => $f,
            Msg::ImpactStatus($x) => $f,
            Msg::SetEntityState($x) => $f,
        }
    };
}

/// The same variant (and lander) around `$f` of the message inside.
macro_rules! rebuild {
    ($m:expr, $x:ident => $f:expr) => {
        match $m {
            Msg::Clock($x) => Msg::Clock($f),
            Msg::Tick(id, $x) => Msg::Tick(*id, $f),
            Msg::MothershipTick($x) => Msg::MothershipTick($f),
            Msg::Action(id, $x) => Msg::Action(*id, $f),
            Msg::MothershipAction($x) => Msg::MothershipAction($f),
            Msg::Tf($x) => Msg::Tf($f),
            Msg::Odom(id, $x) => Msg::Odom(*id, $f),
            Msg::Imu(id, $x) => Msg::Imu(*id, $f),
            Msg::Status(id, $x) => Msg::Status(*id, $f),
            Msg::Metrics($x) => Msg::Metrics($f),
            Msg::Markers($x) => Msg::Markers($f),
            Msg::Diagnostics($x) => Msg::Diagnostics($f),
            Msg::TfStatic($x) => Msg::TfStatic($f),
            Msg::Mesh($x) => Msg::Mesh($f),
            Msg::ImpactEvent($x) => Msg::ImpactEvent($f),
            Msg::ImpactStatus($x) => Msg::ImpactStatus($f),
            Msg::Ejecta($x) => Msg::Ejecta($f),
            Msg::SetEntityState($x) => Msg::SetEntityState($f),
        }
    };
}

impl Msg {
    /// The topic it goes to.
    pub fn topic(&self) -> String {
        match self {
            Msg::Clock(_) => names::CLOCK.into(),
            Msg::Tick(id, _) => names::tick(*id),
            Msg::MothershipTick(_) => names::MOTHERSHIP_TICK.into(),
            Msg::Action(id, _) => names::action(*id),
            Msg::MothershipAction(_) => names::MOTHERSHIP_ACTION.into(),
            Msg::Tf(_) => names::TF.into(),
            Msg::Odom(id, _) => names::odom(*id),
            Msg::Imu(id, _) => names::imu(*id),
            Msg::Status(id, _) => names::status(*id),
            Msg::Metrics(_) => names::METRICS.into(),
            Msg::Markers(_) => names::MARKERS.into(),
            Msg::Diagnostics(_) => names::DIAGNOSTICS.into(),
            Msg::TfStatic(_) => names::TF_STATIC.into(),
            Msg::Mesh(_) => names::ASTEROID_MESH.into(),
            Msg::ImpactEvent(_) => names::IMPACT_EVENT.into(),
            Msg::ImpactStatus(_) => names::IMPACT_STATUS.into(),
            Msg::Ejecta(_) => names::IMPACT_EJECTA.into(),
            Msg::SetEntityState(_) => names::SET_ENTITY_STATE.into(),
        }
    }

    /// The lander it is about, if one.
    pub fn lander(&self) -> Option<LanderId> {
        match self {
            Msg::Tick(id, _) | Msg::Action(id, _) | Msg::Odom(id, _) | Msg::Imu(id, _) | Msg::Status(id, _) => {
                Some(*id)
            }
            _ => None,
        }
    }

    /// The message's ROS type, `pkg/msg/Type`.
    pub fn ros_type(&self) -> &'static str {
        fn name<M: RosMessage>(_: &M) -> &'static str {
            M::ROS_NAME
        }
        each!(self, m => name(m))
    }

    /// Its CDR bytes, as they are published and recorded.
    pub fn encode(&self) -> Vec<u8> {
        each!(self, m => hopswarm_msgs::encode(m))
    }

    /// The message as JSON (field names as in its `.msg` file).
    pub fn to_json(&self) -> serde_json::Value {
        each!(self, m => serde_json::to_value(m).unwrap_or(serde_json::Value::Null))
    }

    /// A recorded message of `topic` (one the world writes), or `None` for another topic.
    pub fn decode(topic: &str, bytes: &[u8]) -> Option<Result<Msg, DecodeError>> {
        let template = match topic {
            names::CLOCK => Msg::Clock(Clock::default()),
            names::MOTHERSHIP_TICK => Msg::MothershipTick(MothershipTick::default()),
            names::MOTHERSHIP_ACTION => Msg::MothershipAction(MothershipAction::default()),
            names::TF => Msg::Tf(TFMessage::default()),
            names::METRICS => Msg::Metrics(SwarmMetrics::default()),
            names::MARKERS => Msg::Markers(MarkerArray::default()),
            names::DIAGNOSTICS => Msg::Diagnostics(DiagnosticArray::default()),
            names::TF_STATIC => Msg::TfStatic(TFMessage::default()),
            names::ASTEROID_MESH => Msg::Mesh(Marker::default()),
            names::IMPACT_EVENT => Msg::ImpactEvent(ImpactEvent::default()),
            names::IMPACT_STATUS => Msg::ImpactStatus(ImpactStatus::default()),
            names::IMPACT_EJECTA => Msg::Ejecta(Marker::default()),
            names::SET_ENTITY_STATE => Msg::SetEntityState(EntityStateSet::default()),
            _ => {
                let (ns, leaf) = topic.strip_prefix('/')?.split_once('/')?;
                let id: LanderId = ns.strip_prefix("lander_")?.parse().ok()?;
                if names::lander_ns(id) != format!("/{ns}") {
                    return None;
                }
                match leaf {
                    "tick" => Msg::Tick(id, LanderTick::default()),
                    "action" => Msg::Action(id, LanderAction::default()),
                    "odom" => Msg::Odom(id, Odometry::default()),
                    "imu" => Msg::Imu(id, Imu::default()),
                    "status" => Msg::Status(id, LanderStatus::default()),
                    _ => return None,
                }
            }
        };
        Some(template.decode_like(bytes))
    }

    /// This message's type built from `json` (as [`Msg::to_json`] gives it), on the same topic.
    pub fn with_json(&self, json: serde_json::Value) -> Result<Msg, serde_json::Error> {
        Ok(rebuild!(self, m => from_json_as(m, json)?))
    }

    /// `bytes` read as a message of this one's type, on the same topic.
    pub fn decode_like(&self, bytes: &[u8]) -> Result<Msg, DecodeError> {
        fn like<M: RosMessage>(_: &M, b: &[u8]) -> Result<M, DecodeError> {
            hopswarm_msgs::decode(b)
        }
        Ok(rebuild!(self, m => like(m, bytes)?))
    }
}

fn from_json_as<M: RosMessage>(_like: &M, json: serde_json::Value) -> Result<M, serde_json::Error> {
    serde_json::from_value(json)
}

/// How a run lays out sim time, by recording format (`docs/recording.md`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layout {
    /// Sim time at step 0 ([`hopswarm_world::SIM_EPOCH_NS`]; 0 in format 1).
    pub epoch_ns: u64,
    /// Format 2: a step's `/clock` goes out after its integration, before the telemetry stamped
    /// with it, and one at the start of the run; no message is stamped ahead of the last
    /// `/clock`. Format 1: the `/clock` of each step's start went out with its ticks, so the
    /// telemetry (stamped with the step's end) led it by one step and the final state had none.
    pub clock_after_step: bool,
    /// Format 2: odometry's twist in the lander's own axes (`child_frame_id`), as
    /// `nav_msgs/Odometry` says; format 1 had the linear part in `map` axes.
    pub twist_in_body: bool,
}

impl Layout {
    /// What this build writes.
    pub const CURRENT: Layout =
        Layout { epoch_ns: hopswarm_world::SIM_EPOCH_NS, clock_after_step: true, twist_in_body: true };
    /// Recording formats 0 and 1.
    pub const FORMAT_1: Layout = Layout { epoch_ns: 0, clock_after_step: false, twist_in_body: false };

    /// A stamp (sim time) as seconds since step 0.
    pub fn elapsed_s(&self, stamp: &Time) -> f64 {
        hopswarm_units::seconds_of_ns(stamp.to_nanos().saturating_sub(self.epoch_ns))
    }

    /// The layout of a recording of format `version`.
    pub fn of_format(version: u32) -> Layout {
        if version >= 2 {
            Layout::CURRENT
        } else {
            Layout::FORMAT_1
        }
    }
}

impl Default for Layout {
    fn default() -> Layout {
        Layout::CURRENT
    }
}

fn clock(t: u64) -> Stamped {
    (t, Msg::Clock(Clock { clock: Time::from_nanos(t) }))
}

/// The start of the run, once when stepping starts: the first `/clock` (format 2), then in the
/// rigid-body model the static scene, `/tf_static` and the terrain's shape `mesh`.
pub fn scene(world: &World, mesh: Option<Marker>, layout: Layout) -> Vec<Stamped> {
    let t0 = world.time_ns();
    let mut out = Vec::with_capacity(3);
    if layout.clock_after_step {
        out.push(clock(t0));
    }
    let (Some(mesh), Some(_)) = (mesh, world.rigid()) else { return out };
    if let Some(m) = views::tf_static(world, t0) {
        out.push((t0, Msg::TfStatic(m)));
    }
    out.push((t0, Msg::Mesh(mesh)));
    out
}

/// The start of the step: the ticks of the `expected` landers and the mothership's (after the
/// step's `/clock` in format 1).
pub fn ticks(world: &World, expected: &[LanderId], layout: Layout) -> Vec<Stamped> {
    let t = world.time_ns();
    let mut out = Vec::with_capacity(expected.len() + 2);
    if !layout.clock_after_step {
        out.push(clock(t));
    }
    out.extend(expected.iter().map(|&id| (t, Msg::Tick(id, convert::tick_to_wire(&world.lander_tick(id))))));
    out.push((t, Msg::MothershipTick(convert::ms_tick_to_wire(&world.mothership_tick()))));
    out
}

/// The answers the world took at step start time `t`, in lander-id order, then the mothership's.
pub fn answers<'a>(
    t: u64,
    landers: impl IntoIterator<Item = (LanderId, &'a LanderAction)>,
    mothership: Option<&MothershipAction>,
) -> Vec<Stamped> {
    let mut out: Vec<Stamped> = landers.into_iter().map(|(id, a)| (t, Msg::Action(id, a.clone()))).collect();
    out.extend(mothership.map(|m| (t, Msg::MothershipAction(m.clone()))));
    out
}

/// The telemetry cadence and what it has written once (the impact event).
#[derive(Debug, Clone, Default)]
pub struct Telemetry {
    layout: Layout,
    impact_out: bool,
}

impl Telemetry {
    /// The telemetry of a run laid out as `layout`.
    pub fn new(layout: Layout) -> Telemetry {
        Telemetry { layout, impact_out: false }
    }

    /// The telemetry of step `k` after its integration, with the step's `metrics` and the
    /// lockstep's `counters` at its end: the `/clock` of the step's end (format 2), `/tf`; odometry (with IMU and status in the rigid-body
    /// model) every `telemetry.odom_every` steps; the metrics; the markers every
    /// `markers_every` steps and at the end; once the impact happened, its event once and its
    /// status and ejecta every `ejecta_every` steps after it and at the end; `/diagnostics`
    /// every `diagnostics_every` steps and at the end.
    pub fn after_step(
        &mut self,
        world: &World,
        k: u64,
        metrics: &hopswarm_world::SwarmMetrics,
        counters: &Counters,
    ) -> Vec<Stamped> {
        let t = &world.scenario().telemetry;
        let now = world.time_ns();
        let mut out = Vec::new();
        if self.layout.clock_after_step {
            out.push(clock(now));
        }
        out.push((now, Msg::Tf(views::tf(world, now))));
        if k.is_multiple_of(t.odom_every) {
            for (i, b) in world.bodies().iter().enumerate() {
                let id = i as LanderId;
                match world.rigid() {
                    Some(r) => {
                        let s = r.body_state(i);
                        out.push((now, Msg::Odom(id, views::odom_3d(id, &s, now, self.layout.twist_in_body))));
                        out.push((now, Msg::Imu(id, views::imu(id, &s, now))));
                        out.extend(views::status(world, i, now).map(|st| (now, Msg::Status(id, st))));
                    }
                    None => out.push((now, Msg::Odom(id, views::odom(id, b, now, self.layout.twist_in_body)))),
                }
            }
        }
        out.push((now, Msg::Metrics(convert::metrics_to_wire(metrics, now))));
        if k.is_multiple_of(t.markers_every) || world.is_done() {
            out.push((now, Msg::Markers(views::markers(world, now))));
        }
        self.impact(world, k, &mut out);
        if diagnostics_due(world, k) {
            out.push((now, Msg::Diagnostics(views::diagnostics(world, counters, now))));
        }
        out
    }

    fn impact(&mut self, world: &World, k: u64, out: &mut Vec<Stamped>) {
        let Some(imp) = world.impact().filter(|imp| imp.happened()) else { return };
        let now = world.time_ns();
        if !std::mem::replace(&mut self.impact_out, true) {
            out.extend(views::impact_event(world, now).map(|m| (now, Msg::ImpactEvent(m))));
        }
        if (k - imp.step).is_multiple_of(imp.spec.ejecta_every) || world.is_done() {
            out.extend(views::impact_status(world, now).map(|m| (now, Msg::ImpactStatus(m))));
            out.extend(views::ejecta_marker(world, now).map(|m| (now, Msg::Ejecta(m))));
        }
    }
}

/// Whether step `k`'s telemetry has a `/diagnostics` (every `telemetry.diagnostics_every`
/// steps and at the end).
pub fn diagnostics_due(world: &World, k: u64) -> bool {
    k.is_multiple_of(world.scenario().telemetry.diagnostics_every) || world.is_done()
}

/// The line the world says when the impact's event goes out.
pub fn impact_line(world: &World) -> Option<String> {
    let imp = world.impact()?;
    let (hit, _, _) = imp.fate_lists();
    Some(format!(
        "impact at step {}: crater {:.2} m across ({} regime, reached after {:.0} s), {} tracers leaving over {:.0} s, \
         beta {:.2}, lofting radius {:.1} m, safe radius {:.1} m, {} lander(s) in the crater",
        imp.step,
        2.0 * imp.crater.radius_m,
        imp.crater.regime.name(),
        imp.formation_time_s,
        imp.spec.tracers,
        imp.ejection_end_s,
        imp.momentum.beta,
        imp.lofting_radius_m,
        imp.safe_radius_m,
        hit.len()
    ))
}
