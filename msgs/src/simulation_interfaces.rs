//! `simulation_interfaces` 2.1.0 (ros-simulation/simulation_interfaces, the ROS 2 standard for
//! driving a simulator): the messages and services the world serves, their `.msg`/`.srv` texts
//! verbatim in `ros_std/simulation_interfaces/` (see its `PROVENANCE.md`).
//!
//! A service's request and response are message types of their own, as rosidl generates them:
//! `simulation_interfaces/srv/StepSimulation_Request` is [`StepSimulationRequest`], its text the
//! `.srv` file's part before the `---` line. A request or response with no field has rosidl's
//! placeholder member `structure_needs_at_least_one_member` (a `uint8`, CDR is positional).

use serde::{Deserialize, Serialize};

use crate::geometry_msgs::{Accel, Pose, Twist, Vector3};
use crate::std_msgs::Header;

/// `simulation_interfaces/msg/Result`: a service call's outcome.
#[derive(Debug, Clone, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Result {
    pub result: u8,
    pub error_message: String,
}

impl Result {
    pub const RESULT_FEATURE_UNSUPPORTED: u8 = 0;
    pub const RESULT_OK: u8 = 1;
    pub const RESULT_NOT_FOUND: u8 = 2;
    pub const RESULT_INCORRECT_STATE: u8 = 3;
    pub const RESULT_OPERATION_FAILED: u8 = 4;

    /// `RESULT_OK`, no message.
    pub fn ok() -> Result {
        Result { result: Self::RESULT_OK, error_message: String::new() }
    }

    /// `code` with `message`.
    pub fn err(code: u8, message: impl Into<String>) -> Result {
        Result { result: code, error_message: message.into() }
    }
}

/// `simulation_interfaces/msg/SimulationState`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct SimulationState {
    pub state: u8,
}

impl SimulationState {
    pub const STATE_STOPPED: u8 = 0;
    pub const STATE_PLAYING: u8 = 1;
    pub const STATE_PAUSED: u8 = 2;
    pub const STATE_QUITTING: u8 = 3;
    pub const STATE_NO_WORLD: u8 = 4;
    pub const STATE_LOADING_WORLD: u8 = 5;
}

/// `simulation_interfaces/msg/SimulatorFeatures`.
#[derive(Debug, Clone, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct SimulatorFeatures {
    /// The features supported, from the constants below.
    pub features: Vec<u16>,
    pub spawn_formats: Vec<String>,
    pub custom_info: String,
}

impl SimulatorFeatures {
    pub const SPAWNING: u8 = 0;
    pub const DELETING: u8 = 1;
    pub const NAMED_POSES: u8 = 2;
    pub const POSE_BOUNDS: u8 = 3;
    pub const ENTITY_TAGS: u8 = 4;
    pub const ENTITY_BOUNDS: u8 = 5;
    pub const ENTITY_BOUNDS_BOX: u8 = 6;
    pub const ENTITY_BOUNDS_CONVEX: u8 = 7;
    pub const ENTITY_CATEGORIES: u8 = 8;
    pub const SPAWNING_RESOURCE_STRING: u8 = 9;
    pub const ENTITY_STATE_GETTING: u8 = 10;
    pub const ENTITY_STATE_SETTING: u8 = 11;
    pub const ENTITY_INFO_GETTING: u8 = 12;
    pub const ENTITY_INFO_SETTING: u8 = 13;
    pub const SPAWNABLES: u8 = 14;
    pub const SIMULATION_RESET: u8 = 20;
    pub const SIMULATION_RESET_TIME: u8 = 21;
    pub const SIMULATION_RESET_STATE: u8 = 22;
    pub const SIMULATION_RESET_SPAWNED: u8 = 23;
    pub const SIMULATION_STATE_GETTING: u8 = 24;
    pub const SIMULATION_STATE_SETTING: u8 = 25;
    pub const SIMULATION_STATE_PAUSE: u8 = 26;
    pub const STEP_SIMULATION_SINGLE: u8 = 31;
    pub const STEP_SIMULATION_MULTIPLE: u8 = 32;
    pub const STEP_SIMULATION_ACTION: u8 = 33;
    pub const WORLD_LOADING: u8 = 40;
    pub const WORLD_RESOURCE_STRING: u8 = 41;
    pub const WORLD_TAGS: u8 = 42;
    pub const WORLD_UNLOADING: u8 = 43;
    pub const WORLD_INFO_GETTING: u8 = 44;
    pub const AVAILABLE_WORLDS: u8 = 45;
    pub const SPAWNING_ENTITIES: u8 = 50;
}

/// `simulation_interfaces/msg/EntityCategory`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct EntityCategory {
    pub category: u8,
}

impl EntityCategory {
    pub const CATEGORY_OBJECT: u8 = 0;
    pub const CATEGORY_ROBOT: u8 = 1;
    pub const CATEGORY_HUMAN: u8 = 2;
    pub const CATEGORY_DYNAMIC_OBJECT: u8 = 4;
    pub const CATEGORY_STATIC_OBJECT: u8 = 5;
}

/// `simulation_interfaces/msg/TagsFilter`.
#[derive(Debug, Clone, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct TagsFilter {
    pub tags: Vec<String>,
    pub filter_mode: u8,
}

impl TagsFilter {
    pub const FILTER_MODE_ANY: u8 = 0;
    pub const FILTER_MODE_ALL: u8 = 1;
}

/// `simulation_interfaces/msg/Bounds`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Bounds {
    pub r#type: u8,
    pub points: Vec<Vector3>,
}

impl Bounds {
    pub const TYPE_EMPTY: u8 = 0;
    pub const TYPE_BOX: u8 = 1;
    pub const TYPE_CONVEX_HULL: u8 = 2;
    pub const TYPE_SPHERE: u8 = 3;
}

/// `simulation_interfaces/msg/EntityFilters`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct EntityFilters {
    /// A POSIX extended regular expression on the names; empty: every entity.
    pub filter: String,
    pub categories: Vec<EntityCategory>,
    pub tags: TagsFilter,
    pub bounds: Bounds,
}

/// `simulation_interfaces/msg/EntityState`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct EntityState {
    pub header: Header,
    pub pose: Pose,
    pub twist: Twist,
    pub acceleration: Accel,
}

/// `simulation_interfaces/srv/GetSimulatorFeatures_Request` (no field).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct GetSimulatorFeaturesRequest {
    pub structure_needs_at_least_one_member: u8,
}

/// `simulation_interfaces/srv/GetSimulatorFeatures_Response`.
#[derive(Debug, Clone, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct GetSimulatorFeaturesResponse {
    pub features: SimulatorFeatures,
}

/// `simulation_interfaces/srv/GetSimulationState_Request` (no field).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct GetSimulationStateRequest {
    pub structure_needs_at_least_one_member: u8,
}

/// `simulation_interfaces/srv/GetSimulationState_Response`.
#[derive(Debug, Clone, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct GetSimulationStateResponse {
    pub state: SimulationState,
    pub result: Result,
}

/// `simulation_interfaces/srv/SetSimulationState_Request`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct SetSimulationStateRequest {
    pub state: SimulationState,
}

/// `simulation_interfaces/srv/SetSimulationState_Response`.
#[derive(Debug, Clone, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct SetSimulationStateResponse {
    pub result: Result,
}

impl SetSimulationStateResponse {
    pub const ALREADY_IN_TARGET_STATE: u8 = 101;
    pub const STATE_TRANSITION_ERROR: u8 = 102;
    pub const INCORRECT_TRANSITION: u8 = 103;
}

/// `simulation_interfaces/srv/StepSimulation_Request`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct StepSimulationRequest {
    pub steps: u64,
}

impl Default for StepSimulationRequest {
    /// One step, the `.srv`'s default (`uint64 steps 1`).
    fn default() -> Self {
        Self { steps: 1 }
    }
}

/// `simulation_interfaces/srv/StepSimulation_Response`.
#[derive(Debug, Clone, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct StepSimulationResponse {
    pub result: Result,
}

/// `simulation_interfaces/srv/GetEntities_Request`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct GetEntitiesRequest {
    pub filters: EntityFilters,
}

/// `simulation_interfaces/srv/GetEntities_Response`.
#[derive(Debug, Clone, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct GetEntitiesResponse {
    pub result: Result,
    pub entities: Vec<String>,
}

/// `simulation_interfaces/srv/GetEntityState_Request`.
#[derive(Debug, Clone, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct GetEntityStateRequest {
    pub entity: String,
}

/// `simulation_interfaces/srv/GetEntityState_Response`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct GetEntityStateResponse {
    pub result: Result,
    pub state: EntityState,
}

/// `simulation_interfaces/srv/GetEntitiesStates_Request`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct GetEntitiesStatesRequest {
    pub filters: EntityFilters,
}

/// `simulation_interfaces/srv/GetEntitiesStates_Response`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct GetEntitiesStatesResponse {
    pub result: Result,
    pub entities: Vec<String>,
    pub states: Vec<EntityState>,
}

/// `simulation_interfaces/srv/SetEntityState_Request`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SetEntityStateRequest {
    pub entity: String,
    pub state: EntityState,
    pub set_pose: bool,
    pub set_twist: bool,
    pub set_acceleration: bool,
}

/// `simulation_interfaces/srv/SetEntityState_Response`.
#[derive(Debug, Clone, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct SetEntityStateResponse {
    pub result: Result,
}

impl SetEntityStateResponse {
    pub const INVALID_POSE: u8 = 101;
}
