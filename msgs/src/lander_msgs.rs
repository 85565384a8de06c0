//! `lander_msgs`: the swarm simulator's own interface package (`msgs/msg/`).

use serde::{Deserialize, Serialize};

use crate::geometry_msgs::{Point, Quaternion, Vector3};
use crate::std_msgs::Header;

/// `lander_msgs/msg/Beacon`: a lander's radio beacon (map frame, metres).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Beacon {
    pub lander_id: u16,
    pub position: Point,
    pub heading_rad: f64,
    pub degree: u16,
    pub hops_to_mothership: u16,
}

/// `lander_msgs/msg/DataRecord`: one science record on its way to the mothership.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct DataRecord {
    pub origin: u16,
    pub step: u64,
    /// [`Self::KIND_CAMERA`] or [`Self::KIND_SEISMIC`].
    pub kind: u8,
    pub bytes: u32,
    pub detections: u32,
    pub sector: u8,
}

impl DataRecord {
    pub const KIND_CAMERA: u8 = 0;
    pub const KIND_SEISMIC: u8 = 1;
}

/// `lander_msgs/msg/RangeReading`: nearest obstacle or wall point within R_s,
/// as an offset from the lander (map frame, metres).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct RangeReading {
    /// [`Self::KIND_OBSTACLE`] or [`Self::KIND_WALL`].
    pub kind: u8,
    pub offset: Vector3,
}

impl RangeReading {
    pub const KIND_OBSTACLE: u8 = 0;
    pub const KIND_WALL: u8 = 1;
}

/// `lander_msgs/msg/Mission`: the mothership's mission, relayed by the world.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Mission {
    /// [`Self::MODE_NONE`], [`Self::MODE_COVERAGE`] or [`Self::MODE_RING`].
    pub mode: u8,
    pub issued_step: u64,
    pub area_min: Point,
    pub area_max: Point,
    pub site: Point,
    pub safe_radius_m: f64,
}

impl Mission {
    pub const MODE_NONE: u8 = 0;
    pub const MODE_COVERAGE: u8 = 1;
    pub const MODE_RING: u8 = 2;
    pub const MODE_OBSERVE: u8 = 3;
}

/// `lander_msgs/msg/LanderReport`: a lander's status for the mothership.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct LanderReport {
    pub lander_id: u16,
    pub step: u64,
    pub position: Point,
    pub degree: u16,
    pub settled: bool,
    pub records_made: u32,
    pub records_stored: u32,
}

/// `lander_msgs/msg/LanderTick`: world to lander, start of step `step`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct LanderTick {
    pub header: Header,
    pub step: u64,
    pub dt_ns: u64,
    pub lander_id: u16,
    /// True on the last tick of a run: answer nothing and exit.
    pub shutdown: bool,
    pub position: Point,
    pub velocity: Vector3,
    pub heading_rad: f64,
    pub neighbours: Vec<Beacon>,
    pub ranges: Vec<RangeReading>,
    pub mission: Mission,
    /// Rigid-body model: the full body state (at most one element; empty in the planar model).
    pub body: Vec<LanderBody>,
    pub mothership_in_view: bool,
    pub camera_frame: bool,
    pub camera_in_view: u32,
    /// [`Self::TX_NONE`], [`Self::TX_DELIVERED`] or [`Self::TX_FAILED`].
    pub last_tx: u8,
    pub received: Vec<DataRecord>,
}

impl LanderTick {
    pub const TX_NONE: u8 = 0;
    pub const TX_DELIVERED: u8 = 1;
    pub const TX_FAILED: u8 = 2;
}

/// `lander_msgs/msg/LanderBody`: a rigid-body lander's own state (map frame, body axes).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct LanderBody {
    pub position: Point,
    pub velocity: Vector3,
    pub orientation: Quaternion,
    pub angular_velocity: Vector3,
    pub specific_force: Vector3,
    pub wheel_speed_rad_s: [f64; 3],
    pub propellant_kg: f64,
    pub mass_kg: f64,
    pub contacts: u8,
    pub gravity: Vector3,
    pub escape_speed_m_s: f64,
}

/// `lander_msgs/msg/LanderStatus`: a rigid-body lander's actuators and contacts after a step.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct LanderStatus {
    pub header: Header,
    pub lander_id: u16,
    pub wheel_speed_rad_s: [f64; 3],
    pub wheel_torque_nm: [f64; 3],
    pub brakes: u8,
    pub thrust_s: f64,
    pub propellant_kg: f64,
    pub mass_kg: f64,
    pub contacts: u8,
    pub sliding: bool,
    pub at_rest: bool,
    pub propellant_used_kg: f64,
    pub wheel_energy_j: f64,
    pub hops: u32,
}

/// `lander_msgs/msg/LanderAction`: lander to world, answer for step `step`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct LanderAction {
    pub header: Header,
    pub step: u64,
    pub lander_id: u16,
    pub force: Vector3,
    pub wheel_torque_nm: [f64; 3],
    pub brakes: u8,
    pub thrust_s: f64,
    pub beacon: Beacon,
    pub report: LanderReport,
    pub data_send: bool,
    pub data_to: u16,
    pub data_record: DataRecord,
}

impl LanderAction {
    pub const TO_MOTHERSHIP: u16 = 65535;
}

/// `lander_msgs/msg/MothershipTick`: world to mothership, start of step `step`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct MothershipTick {
    pub header: Header,
    pub step: u64,
    pub dt_ns: u64,
    /// True on the last tick of a run: answer nothing and exit.
    pub shutdown: bool,
    pub reports: Vec<LanderReport>,
    pub lost_landers: Vec<u16>,
    pub impact_announced: bool,
    pub impact_site: Point,
    pub impact_step: u64,
    pub impact_safe_radius_m: f64,
    pub data: Vec<DataRecord>,
}

/// `lander_msgs/msg/MothershipAction`: mothership to world, answer for step `step`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct MothershipAction {
    pub header: Header,
    pub step: u64,
    pub issue_mission: bool,
    pub mission: Mission,
    pub records_received: u64,
    pub camera_records_received: u64,
    pub seismic_records_received: u64,
    pub bytes_received: u64,
    pub detections_received: u64,
    pub sectors_received: Vec<u8>,
    pub landers_received: Vec<u16>,
}

/// `lander_msgs/msg/SwarmMetrics`: ground-truth metrics after step `step`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SwarmMetrics {
    pub header: Header,
    pub step: u64,
    pub coverage: f64,
    pub coverage_error: f64,
    pub eq13_area_m2: f64,
    pub mean_degree: f64,
    pub min_degree: u16,
    pub components: u16,
    pub landers_live: u16,
    pub landers_settled: u16,
    pub landers_unresponsive: u16,
    pub cumulative_displacement_m: f64,
    pub cumulative_energy_j: f64,
    pub hops: u64,
}

/// `lander_msgs/msg/ImpactEvent`: the impact, published once (latched) by the world.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ImpactEvent {
    pub header: Header,
    pub step: u64,
    pub site: Point,
    pub normal: Vector3,
    pub impactor_velocity: Vector3,
    pub impactor_mass_kg: f64,
    pub kinetic_energy_j: f64,
    pub material: String,
    pub regime: String,
    pub crater_radius_m: f64,
    pub crater_depth_m: f64,
    pub local_gravity_m_s2: f64,
    pub ejecta_mass_kg: f64,
    pub tracers: u32,
    pub lofting_radius_m: f64,
    pub safe_radius_m: f64,
    pub momentum_enhancement_beta: f64,
    pub escape_speed_m_s: f64,
    pub escaping_momentum_enhancement_beta: f64,
    pub crater_formation_time_s: f64,
    pub ejection_end_s: f64,
}

/// `lander_msgs/msg/ImpactStatus`: the ejecta's and the landers' fate after the impact.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ImpactStatus {
    pub header: Header,
    pub step: u64,
    pub tracers_pending: u32,
    pub tracers_in_flight: u32,
    pub tracers_landed: u32,
    pub tracers_escaped: u32,
    pub mass_pending_kg: f64,
    pub mass_in_flight_kg: f64,
    pub mass_landed_kg: f64,
    pub mass_escaped_kg: f64,
    pub landers_hit: Vec<u16>,
    pub landers_lofted: Vec<u16>,
    pub landers_escaped: Vec<u16>,
    pub landers_camera_obscured: Vec<u16>,
    pub landers_radio_damaged: Vec<u16>,
    pub ejecta_fluence_kg_m2: Vec<f64>,
    pub ejecta_momentum_n_s_m2: Vec<f64>,
    pub camera_transmission: Vec<f64>,
    pub records_delivered: u64,
    pub camera_records_delivered: u64,
    pub seismic_records_delivered: u64,
    pub relayed_records_delivered: u64,
    pub bytes_delivered: u64,
    pub detections_delivered: u64,
    pub sectors_delivered: Vec<u8>,
}

/// `lander_msgs/msg/EvaluationWorker`: a design-search worker's announcement.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct EvaluationWorker {
    pub worker: String,
    pub build: String,
    pub experiment: String,
    pub threads: u32,
    pub busy: u32,
    pub served: u64,
}

/// `lander_msgs/msg/EvaluationRequest`: one evaluation of the design search, to one worker.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct EvaluationRequest {
    pub client: String,
    pub worker: String,
    pub job: u64,
    pub build: String,
    pub experiment: String,
    pub seed: u64,
    pub whole: bool,
    pub landers: u16,
    pub required_degree: u16,
    pub c_cov: f64,
    pub c_com: f64,
}

/// `lander_msgs/msg/EvaluationReply`: a worker's measurements of one evaluation, or why none.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct EvaluationReply {
    pub client: String,
    pub job: u64,
    pub worker: String,
    /// [`Self::STATUS_MEASURED`], [`Self::STATUS_FAILED`] or [`Self::STATUS_REFUSED`].
    pub status: u8,
    pub error: String,
    pub landers: u16,
    pub live: u16,
    pub coverage: f64,
    pub mean_degree: f64,
    pub min_degree: u16,
    pub components: u16,
    pub settle_steps: u64,
    pub energy_j: f64,
    pub energy_per_lander_j: f64,
    pub hops: u64,
    pub steps_run: u64,
    pub cut_short: bool,
}

impl EvaluationReply {
    pub const STATUS_MEASURED: u8 = 0;
    pub const STATUS_FAILED: u8 = 1;
    pub const STATUS_REFUSED: u8 = 2;
}

/// `lander_msgs/msg/EntityStateSet`: a `SetEntityState` call the world applied between two
/// steps, recorded at the sim time it took effect; the request's fields.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct EntityStateSet {
    pub entity: String,
    pub state: crate::simulation_interfaces::EntityState,
    pub set_pose: bool,
    pub set_twist: bool,
    pub set_acceleration: bool,
}

impl From<crate::simulation_interfaces::SetEntityStateRequest> for EntityStateSet {
    fn from(q: crate::simulation_interfaces::SetEntityStateRequest) -> Self {
        let crate::simulation_interfaces::SetEntityStateRequest {
            entity,
            state,
            set_pose,
            set_twist,
            set_acceleration,
        } = q;
        EntityStateSet { entity, state, set_pose, set_twist, set_acceleration }
    }
}

impl From<EntityStateSet> for crate::simulation_interfaces::SetEntityStateRequest {
    fn from(m: EntityStateSet) -> Self {
        let EntityStateSet { entity, state, set_pose, set_twist, set_acceleration } = m;
        crate::simulation_interfaces::SetEntityStateRequest { entity, state, set_pose, set_twist, set_acceleration }
    }
}
