//! Domain types of the lockstep protocol between the world, the landers and the mothership.
//!
//! These are the physics-shaped types the cores exchange. They mirror the `lander_msgs` wire
//! types one to one (the ROS adapter converts, rejecting non-finite values), but carry no wire
//! format: the in-process twin passes them directly, the distributed run passes them over ROS 2.
//!
//! Conventions: planar model, map frame, SI units (metres, seconds, newtons), lander ids are
//! `0..N`, sim time is integer nanoseconds, and every message names the step it belongs to.

/// A lander's id: `0..N` for a swarm of N landers.
pub type LanderId = u16;

/// A 2-D vector in the map frame.
pub type V2 = [f64; 2];

/// A 3-D vector (frame named where used).
pub type V3 = [f64; 3];

/// Rigid-body model: what a lander's own sensors and navigation tell it at the start of a step.
/// Positions and velocities are in the `map` frame (the site's tangent-plane chart: x, y on the
/// plane, z up along the local vertical), relative to the rotating terrain.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BodyState {
    pub position_m: V3,
    pub velocity_m_s: V3,
    /// Attitude `map_from_body` as a unit quaternion (x, y, z, w).
    pub attitude_xyzw: [f64; 4],
    /// Gyro: angular velocity of the body relative to the terrain, body axes, rad/s.
    pub angular_velocity_rad_s: V3,
    /// Accelerometer: non-gravitational specific force, body axes, m/s^2.
    pub specific_force_m_s2: V3,
    /// Reaction wheel speeds relative to the body, wheels along body x, y, z, rad/s.
    pub wheel_speed_rad_s: V3,
    pub propellant_kg: f64,
    pub mass_kg: f64,
    /// Bit i set: spike i touches the ground.
    pub contacts: u8,
    /// Effective gravity (gravity plus centrifugal) at the lander from the onboard shape model,
    /// map frame, m/s^2.
    pub gravity_m_s2: V3,
    /// Local escape speed from the onboard model, m/s.
    pub escape_speed_m_s: f64,
}

/// Rigid-body model: a lander's actuator commands for one step (zero-order hold).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Actuation {
    /// Motor torque on each wheel (body x, y, z), N m; the body feels the opposite.
    pub wheel_torque_nm: V3,
    /// Bit i set: brake wheel i.
    pub brakes: u8,
    /// The thruster fires for this long from the start of the step, s (0 ..= step length).
    pub thrust_s: f64,
}

/// A lander's radio beacon (sent in step k, delivered in step k+1 to landers within R_c).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Beacon {
    pub lander_id: LanderId,
    pub position_m: V2,
    pub heading_rad: f64,
    pub degree: u16,
    /// Radio hops from this lander to the mothership as it knows them (1: in view), or
    /// [`NO_ROUTE`]; neighbours route science data along decreasing counts.
    pub hops_to_mothership: u16,
}

/// "No route to the mothership known" in [`Beacon::hops_to_mothership`].
pub const NO_ROUTE: u16 = u16::MAX;

/// A [`LanderAction`] with this step is no answer but a request to rejoin the run: a lander
/// process restarted after the world counted it lost sends it until it is ticked again.
pub const JOIN_STEP: u64 = u64::MAX;

/// A tick with this step is no step but a hold: the world is paused between two steps and says
/// it is still there. A follower's silence ends and it answers nothing.
pub const HOLD_STEP: u64 = u64::MAX;

/// What a science record holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RecordKind {
    /// A stereo camera frame pair with ejecta in view.
    Camera,
    /// A seismometer (IMU) record of one shaking episode.
    Seismic,
}

/// One science record, as stored and forwarded towards the mothership (its size is counted,
/// its content not simulated).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DataRecord {
    /// The lander that made it.
    pub origin: LanderId,
    /// The step it was made (camera) or its episode began (seismic).
    pub step: u64,
    pub kind: RecordKind,
    pub bytes: u32,
    /// Ejecta tracers in view (camera), samples (seismic).
    pub detections: u32,
    /// The origin's viewing sector around the impact site (azimuth / (360 deg / sectors)).
    pub sector: u8,
}

/// Where a transmitted record goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DataHop {
    Mothership,
    Lander(LanderId),
}

/// One record sent in one step (a lander's radio slot carries one record per step).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DataTx {
    pub to: DataHop,
    pub record: DataRecord,
}

/// What a lander's instruments and radio tell it at the start of a step (impact runs; the
/// default says nothing).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Science {
    /// The mothership is above the lander's horizon mask with a clear line of sight.
    pub mothership_in_view: bool,
    /// A camera frame was taken: the ejecta tracers in the camera's field of view, within its
    /// range and not hidden by terrain (`None`: no frame this step).
    pub camera_in_view: Option<u32>,
    /// Whether the record the lander sent in the last step was delivered (`None`: none sent).
    pub last_tx_delivered: Option<bool>,
    /// Records neighbours relayed to this lander in the last step, in sender-id order.
    pub received: Vec<DataRecord>,
}

/// What a laser rangefinder return points at.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RangeKind {
    Obstacle,
    Wall,
}

/// One rangefinder return: the nearest point of an obstacle or wall within R_s, as an offset
/// from the lander.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RangeReading {
    pub kind: RangeKind,
    pub offset_m: V2,
}

/// An axis-aligned rectangle in the map frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Area {
    pub min_m: V2,
    pub max_m: V2,
}

impl Area {
    /// Whether `p` lies inside or on the boundary.
    pub fn contains(&self, p: V2) -> bool {
        p[0] >= self.min_m[0] && p[0] <= self.max_m[0] && p[1] >= self.min_m[1] && p[1] <= self.max_m[1]
    }
}

/// The mission the mothership issues to the swarm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MissionGoal {
    /// No mission yet: landers hold still.
    None,
    /// Spread out to cover `area` (paper Figs 15-16).
    Coverage { area: Area },
    /// Cover `area` while keeping out of the disc of `safe_radius_m` around `site`,
    /// ringing it (paper Fig 17).
    Ring { area: Area, site_m: V2, safe_radius_m: f64 },
    /// Hold still and watch the impact site (cameras pointed at it).
    Observe { site_m: V2 },
}

impl MissionGoal {
    /// The site the landers watch (ring and observe missions).
    pub fn site(&self) -> Option<V2> {
        match *self {
            MissionGoal::Ring { site_m, .. } | MissionGoal::Observe { site_m } => Some(site_m),
            _ => None,
        }
    }
    /// Whether the landers hold still (no mission yet, or observing).
    pub fn holds(&self) -> bool {
        matches!(self, MissionGoal::None | MissionGoal::Observe { .. })
    }
}

/// A mission with the step at which the mothership issued it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mission {
    pub goal: MissionGoal,
    pub issued_step: u64,
}

impl Mission {
    /// The "no mission yet" value.
    pub const NONE: Mission = Mission { goal: MissionGoal::None, issued_step: 0 };
}

/// A lander's status report to the mothership.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LanderReport {
    pub lander_id: LanderId,
    pub step: u64,
    pub position_m: V2,
    pub degree: u16,
    pub settled: bool,
    /// Science records this lander made so far, and holds now (its own and relayed ones).
    pub records_made: u32,
    pub records_stored: u32,
}

/// The world's tick to one lander for step `step`.
#[derive(Clone, Debug, PartialEq)]
pub struct LanderTick {
    pub step: u64,
    /// Sim time at the start of the step.
    pub time_ns: u64,
    pub dt_ns: u64,
    pub lander_id: LanderId,
    /// The run is over: answer nothing and exit.
    pub shutdown: bool,
    pub position_m: V2,
    pub velocity_m_s: V2,
    pub heading_rad: f64,
    /// Beacons heard, sorted by lander id.
    pub neighbours: Vec<Beacon>,
    pub ranges: Vec<RangeReading>,
    pub mission: Mission,
    /// Rigid-body model only: the full body state (the planar fields above then hold its
    /// projection on the map plane).
    pub body: Option<BodyState>,
    /// Instruments and science radio (impact runs).
    pub science: Science,
}

/// A lander's answer for step `step`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LanderAction {
    pub step: u64,
    pub lander_id: LanderId,
    /// Planar model: the planner's net virtual force (eq 11), newtons.
    pub force_n: V2,
    /// Rigid-body model: actuator commands (all zero in the planar model).
    pub actuation: Actuation,
    pub beacon: Beacon,
    pub report: LanderReport,
    /// The science record sent this step, if any.
    pub data: Option<DataTx>,
}

/// The world's tick to the mothership for step `step`.
#[derive(Clone, Debug, PartialEq)]
pub struct MothershipTick {
    pub step: u64,
    pub time_ns: u64,
    pub dt_ns: u64,
    pub shutdown: bool,
    /// Reports that reached the mothership (sent in step-1), sorted by lander id.
    pub reports: Vec<LanderReport>,
    /// Landers the world counts as lost, sorted.
    pub lost_landers: Vec<LanderId>,
    /// The impact announced to the mission (scenario `[impact]`), if any.
    pub impact: Option<ImpactAnnouncement>,
    /// Science records delivered to the mothership in the last step, in sender-id order.
    pub data: Vec<DataRecord>,
}

/// What the mothership is told of the coming impact: where, when, and the keep-out radius
/// predicted by the world's crater, ejecta and seismic models.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImpactAnnouncement {
    pub site_m: V2,
    pub step: u64,
    pub safe_radius_m: f64,
}

/// The mothership's answer for step `step`.
#[derive(Clone, Debug, PartialEq)]
pub struct MothershipAction {
    pub step: u64,
    /// A new mission to broadcast to every lander, if any.
    pub issue: Option<Mission>,
    /// What it has received of the swarm's science so far (it publishes it with every answer).
    pub received: ScienceReceived,
}

/// The science the mothership has received.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ScienceReceived {
    pub records: u64,
    pub bytes: u64,
    pub camera_records: u64,
    pub seismic_records: u64,
    /// Ejecta detections carried by the camera records.
    pub detections: u64,
    /// Distinct viewing sectors of camera records with ejecta in view, ascending.
    pub sectors: Vec<u8>,
    /// Landers whose records arrived, ascending.
    pub origins: Vec<LanderId>,
}

/// Whether every float in an action is finite (the world rejects the rest).
pub fn action_is_finite(a: &LanderAction) -> bool {
    a.force_n.iter().all(|v| v.is_finite())
        && a.beacon.position_m.iter().all(|v| v.is_finite())
        && a.beacon.heading_rad.is_finite()
        && a.report.position_m.iter().all(|v| v.is_finite())
        && a.actuation.wheel_torque_nm.iter().all(|v| v.is_finite())
        && a.actuation.thrust_s.is_finite()
}

/// The viewing sector (0..sectors) of a lander at `p` around `site` (azimuth from map east,
/// counter-clockwise).
pub fn sector(p: V2, site: V2, sectors: u8) -> u8 {
    let az = (p[1] - site[1]).atan2(p[0] - site[0]).rem_euclid(std::f64::consts::TAU);
    let n = f64::from(sectors.max(1));
    ((az / std::f64::consts::TAU * n).floor() as u8).min(sectors.max(1) - 1)
}

/// The ROS namespace of lander `id`: ids are zero-padded to a fixed width of three digits so
/// every swarm up to 1000 landers sorts the same way (`lander_007`).
pub fn lander_namespace(id: LanderId) -> String {
    format!("lander_{id:03}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sectors_split_the_azimuth_evenly() {
        assert_eq!(sector([1.0, 0.1], [0.0, 0.0], 8), 0);
        assert_eq!(sector([0.0, 1.0], [0.0, 0.0], 8), 2);
        assert_eq!(sector([-1.0, -0.1], [0.0, 0.0], 8), 4);
        assert_eq!(sector([1.0, -0.1], [0.0, 0.0], 8), 7);
        assert_eq!(sector([5.0, 3.0], [5.0, 2.0], 4), 1);
    }

    #[test]
    fn namespaces_are_fixed_width() {
        assert_eq!(lander_namespace(7), "lander_007");
        assert_eq!(lander_namespace(126), "lander_126");
    }

    #[test]
    fn non_finite_actions_are_detected() {
        let b =
            Beacon { lander_id: 1, position_m: [0.0, 0.0], heading_rad: 0.0, degree: 0, hops_to_mothership: NO_ROUTE };
        let r = LanderReport {
            lander_id: 1,
            step: 0,
            position_m: [0.0, 0.0],
            degree: 0,
            settled: false,
            records_made: 0,
            records_stored: 0,
        };
        let mut a = LanderAction {
            step: 0,
            lander_id: 1,
            force_n: [1.0, 2.0],
            actuation: Actuation::default(),
            beacon: b,
            report: r,
            data: None,
        };
        assert!(action_is_finite(&a));
        a.force_n[1] = f64::NAN;
        assert!(!action_is_finite(&a));
        a.force_n[1] = f64::INFINITY;
        assert!(!action_is_finite(&a));
        a.force_n[1] = 0.0;
        a.actuation.thrust_s = f64::NAN;
        assert!(!action_is_finite(&a));
    }
}
