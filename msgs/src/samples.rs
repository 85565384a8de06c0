//! One non-trivial sample value of every message type, for tests here and in
//! other crates (odd-length strings, nested sequences, full covariances).
//!
//! Float values are exact in binary so that independent decoders can compare
//! them with `==`.

use crate::builtin_interfaces::{Duration, Time};
use crate::diagnostic_msgs::{DiagnosticArray, DiagnosticStatus, KeyValue};
use crate::geometry_msgs::{
    Accel, Point, Pose, PoseStamped, PoseWithCovariance, Quaternion, Transform, TransformStamped, Twist,
    TwistWithCovariance, Vector3,
};
use crate::lander_msgs::{
    Beacon, DataRecord, EvaluationReply, EvaluationRequest, EvaluationWorker, ImpactEvent, ImpactStatus, LanderAction,
    LanderBody, LanderReport, LanderStatus, LanderTick, Mission, MothershipAction, MothershipTick, RangeReading,
    SwarmMetrics,
};
use crate::nav_msgs::Odometry;
use crate::rosgraph_msgs::Clock;
use crate::sensor_msgs::{CompressedImage, Imu};
use crate::simulation_interfaces::{
    Bounds, EntityCategory, EntityFilters, EntityState, GetEntitiesRequest, GetEntitiesResponse,
    GetEntitiesStatesRequest, GetEntitiesStatesResponse, GetEntityStateRequest, GetEntityStateResponse,
    GetSimulationStateRequest, GetSimulationStateResponse, GetSimulatorFeaturesRequest, GetSimulatorFeaturesResponse,
    Result as SimResult, SetEntityStateRequest, SetEntityStateResponse, SetSimulationStateRequest,
    SetSimulationStateResponse, SimulationState, SimulatorFeatures, StepSimulationRequest, StepSimulationResponse,
    TagsFilter,
};
use crate::std_msgs::{ColorRGBA, Header};
use crate::tf2_msgs::TFMessage;
use crate::visualization_msgs::{Marker, MarkerArray, MeshFile, UVCoordinate};
use crate::{Covariance36, RosMessage};

/// Receives one sample value per message type.
pub trait SampleVisitor {
    fn visit<M: RosMessage>(&mut self, sample: &M);
}

/// Calls `visitor.visit(&sample)` once for every message type of the crate.
pub fn visit_samples<V: SampleVisitor>(visitor: &mut V) {
    visit_standard(visitor);
    visit_lockstep(visitor);
    visit_telemetry(visitor);
    visit_evaluation(visitor);
    visit_simulation(visitor);
}

/// `simulation_interfaces`: its messages, and each service's request and response.
fn visit_simulation<V: SampleVisitor>(visitor: &mut V) {
    let result = SimResult::err(SimResult::RESULT_NOT_FOUND, "no entity named \"lander_999\"");
    let state = SimulationState { state: SimulationState::STATE_PAUSED };
    let features = SimulatorFeatures {
        features: vec![SimulatorFeatures::SIMULATION_STATE_GETTING.into(), 33, 1000],
        spawn_formats: vec!["toml".into()],
        custom_info: "hopswarm".into(),
    };
    visitor.visit(&result);
    visitor.visit(&state);
    visitor.visit(&features);
    let category = EntityCategory { category: EntityCategory::CATEGORY_ROBOT };
    let tags = TagsFilter { tags: vec!["lander".into(), "odd".into()], filter_mode: TagsFilter::FILTER_MODE_ALL };
    let bounds = Bounds {
        r#type: Bounds::TYPE_SPHERE,
        points: vec![Vector3::new(1.5, -2.0, 0.25), Vector3::new(3.0, 0.0, 0.0)],
    };
    let filters = EntityFilters {
        filter: "^lander_0[0-9]+$".into(),
        categories: vec![category],
        tags: tags.clone(),
        bounds: bounds.clone(),
    };
    let entity_state = EntityState {
        header: header("map"),
        pose: pose(),
        twist: twist(),
        acceleration: Accel { linear: Vector3::new(0.0, -1.5e-4, 2.0), angular: Vector3::new(0.125, 0.0, -3.0) },
    };
    visitor.visit(&category);
    visitor.visit(&tags);
    visitor.visit(&bounds);
    visitor.visit(&filters);
    visitor.visit(&entity_state);
    visitor.visit(&entity_state.acceleration);
    visitor.visit(&GetSimulatorFeaturesRequest::default());
    visitor.visit(&GetSimulatorFeaturesResponse { features });
    visitor.visit(&GetSimulationStateRequest::default());
    visitor.visit(&GetSimulationStateResponse { state, result: SimResult::ok() });
    visitor.visit(&SetSimulationStateRequest { state: SimulationState { state: SimulationState::STATE_QUITTING } });
    visitor.visit(&SetSimulationStateResponse { result: result.clone() });
    visitor.visit(&StepSimulationRequest { steps: 10_000_000_007 });
    visitor.visit(&StepSimulationResponse { result: result.clone() });
    visitor.visit(&GetEntitiesRequest { filters: filters.clone() });
    visitor.visit(&GetEntitiesResponse {
        result: SimResult::ok(),
        entities: vec!["asteroid".into(), "lander_007".into()],
    });
    visitor.visit(&GetEntityStateRequest { entity: "lander_007".into() });
    visitor.visit(&GetEntityStateResponse { result: SimResult::ok(), state: entity_state.clone() });
    visitor.visit(&GetEntitiesStatesRequest { filters });
    visitor.visit(&GetEntitiesStatesResponse {
        result: SimResult::ok(),
        entities: vec!["mothership".into(), "lander_000".into()],
        states: vec![entity_state.clone(), EntityState::default()],
    });
    let set = SetEntityStateRequest {
        entity: "lander_003".into(),
        state: entity_state,
        set_pose: true,
        set_twist: false,
        set_acceleration: true,
    };
    visitor.visit(&crate::lander_msgs::EntityStateSet::from(set.clone()));
    visitor.visit(&set);
    visitor.visit(&SetEntityStateResponse { result });
}

/// `lander_msgs` of the design search's workers.
fn visit_evaluation<V: SampleVisitor>(visitor: &mut V) {
    visitor.visit(&EvaluationWorker {
        worker: "host-4242".into(),
        build: "0.1.0 3f2a".into(),
        experiment: "9c0e".into(),
        threads: 2,
        busy: 3,
        served: 1025,
    });
    visitor.visit(&EvaluationRequest {
        client: "host-77-1700000000".into(),
        worker: "host-4242".into(),
        job: 513,
        build: "0.1.0 3f2a".into(),
        experiment: "9c0e".into(),
        seed: 1003,
        whole: true,
        landers: 65,
        required_degree: 5,
        c_cov: 1.125,
        c_com: 0.0625,
    });
    visitor.visit(&EvaluationReply {
        client: "host-77-1700000000".into(),
        job: 513,
        worker: "host-4242".into(),
        status: EvaluationReply::STATUS_FAILED,
        error: "no room".into(),
        landers: 65,
        live: 59,
        coverage: 0.8125,
        mean_degree: 4.25,
        min_degree: 2,
        components: 1,
        settle_steps: 91,
        energy_j: 120.5,
        energy_per_lander_j: 1.853515625,
        hops: 4096,
        steps_run: 12000,
        cut_short: true,
    });
}

/// The standard ROS 2 messages.
fn visit_standard<V: SampleVisitor>(visitor: &mut V) {
    visitor.visit(&time());
    visitor.visit(&Duration { sec: -2, nanosec: 300_000_000 });
    visitor.visit(&header("base_link"));
    visitor.visit(&ColorRGBA::new(0.25, 0.5, 0.75, 1.0));
    visitor.visit(&point(1.5, -2.25, 1e-3));
    visitor.visit(&Vector3::new(-0.125, 7.0, 1.0e10));
    visitor.visit(&quaternion());
    visitor.visit(&pose());
    visitor.visit(&pose_with_covariance());
    visitor.visit(&PoseStamped { header: header("map"), pose: pose() });
    visitor.visit(&twist());
    visitor.visit(&twist_with_covariance());
    visitor.visit(&transform());
    visitor.visit(&transform_stamped("lander_7"));
    visitor.visit(&Odometry {
        header: header("odom"),
        child_frame_id: "lander_12/base".to_string(),
        pose: pose_with_covariance(),
        twist: twist_with_covariance(),
    });
    visitor.visit(&Clock { clock: Time::from_nanos(42_000_000_123) });
    visitor.visit(&TFMessage { transforms: vec![transform_stamped("a"), transform_stamped("lander_10")] });
    visitor.visit(&compressed_image());
    visitor.visit(&imu());
    visitor.visit(&UVCoordinate { u: 0.5, v: 0.875 });
    visitor.visit(&mesh_file());
    visitor.visit(&marker(3));
    visitor.visit(&MarkerArray { markers: vec![marker(1), marker(2)] });
    visitor.visit(&key_value("a", "three"));
    visitor.visit(&diagnostic_status());
    visitor.visit(&DiagnosticArray {
        header: header("diag"),
        status: vec![diagnostic_status(), DiagnosticStatus::default()],
    });
}

/// `lander_msgs` of the lockstep: ticks, answers and what they carry.
fn visit_lockstep<V: SampleVisitor>(visitor: &mut V) {
    visitor.visit(&beacon(3));
    visitor.visit(&range_reading(RangeReading::KIND_WALL));
    visitor.visit(&mission());
    visitor.visit(&report(9));
    visitor.visit(&LanderTick {
        header: header("map"),
        step: 1234,
        dt_ns: 50_000_000,
        lander_id: 7,
        shutdown: false,
        position: point(10.5, -3.25, 0.0),
        velocity: Vector3::new(0.5, -0.25, 0.0),
        heading_rad: 1.25,
        neighbours: vec![beacon(2), beacon(11), beacon(65535)],
        ranges: vec![range_reading(RangeReading::KIND_OBSTACLE), range_reading(RangeReading::KIND_WALL)],
        mission: mission(),
        body: vec![lander_body()],
        mothership_in_view: true,
        camera_frame: true,
        camera_in_view: 17,
        last_tx: LanderTick::TX_FAILED,
        received: vec![data_record(3), data_record(8)],
    });
    visitor.visit(&data_record(5));
    visitor.visit(&lander_body());
    visitor.visit(&lander_status());
    visitor.visit(&lander_action());
    visitor.visit(&mothership_tick());
    visitor.visit(&mothership_action());
}

/// `lander_msgs` of the telemetry: metrics and the impact.
fn visit_telemetry<V: SampleVisitor>(visitor: &mut V) {
    visitor.visit(&swarm_metrics());
    visitor.visit(&impact_event());
    visitor.visit(&impact_status());
}

fn lander_status() -> LanderStatus {
    LanderStatus {
        header: header("map"),
        lander_id: 12,
        wheel_speed_rad_s: [125.5, -0.25, 0.0],
        wheel_torque_nm: [0.01, -0.005, 0.0],
        brakes: 0b101,
        thrust_s: 0.0625,
        propellant_kg: 0.049875,
        mass_kg: 0.999875,
        contacts: 0b1001_0110,
        sliding: true,
        at_rest: false,
        propellant_used_kg: 0.000125,
        wheel_energy_j: 3.5,
        hops: 17,
    }
}

fn lander_action() -> LanderAction {
    LanderAction {
        header: header("map"),
        step: 1234,
        lander_id: 7,
        force: Vector3::new(-1.5, 2.75, 0.0),
        wheel_torque_nm: [0.0025, -0.01, 0.0],
        brakes: 0b010,
        thrust_s: 0.03125,
        beacon: beacon(7),
        report: report(7),
        data_send: true,
        data_to: LanderAction::TO_MOTHERSHIP,
        data_record: data_record(2),
    }
}

fn mothership_tick() -> MothershipTick {
    MothershipTick {
        header: header("mothership"),
        step: u64::MAX - 1,
        dt_ns: 50_000_000,
        shutdown: true,
        reports: vec![report(1), report(4), report(5)],
        lost_landers: vec![2, 3, 65535],
        impact_announced: true,
        impact_site: point(3.0, -1.0, 0.0),
        impact_step: 600,
        impact_safe_radius_m: 44.25,
        data: vec![data_record(1), data_record(6)],
    }
}

fn mothership_action() -> MothershipAction {
    MothershipAction {
        header: header("m"),
        step: 99,
        issue_mission: true,
        mission: mission(),
        records_received: 3555,
        camera_records_received: 3489,
        seismic_records_received: 66,
        bytes_received: 457_323_768,
        detections_received: 1_314_865,
        sectors_received: vec![0, 1, 2, 3, 6, 7],
        landers_received: vec![0, 4, 19],
    }
}

fn swarm_metrics() -> SwarmMetrics {
    SwarmMetrics {
        header: header("map"),
        step: 5000,
        coverage: 0.6875,
        coverage_error: 0.001953125,
        eq13_area_m2: 1234.5,
        mean_degree: 4.25,
        min_degree: 2,
        components: 1,
        landers_live: 30,
        landers_settled: 28,
        landers_unresponsive: 1,
        cumulative_displacement_m: 987.625,
        cumulative_energy_j: 12.5,
        hops: 4321,
    }
}

fn impact_event() -> ImpactEvent {
    ImpactEvent {
        header: header("map"),
        step: 600,
        site: point(3.0, -1.0, -0.25),
        normal: Vector3::new(0.0, 0.125, 0.9921875),
        impactor_velocity: Vector3::new(0.0, 0.0, -2000.0),
        impactor_mass_kg: 2.0,
        kinetic_energy_j: 4e6,
        material: "sand".to_string(),
        regime: "gravity".to_string(),
        crater_radius_m: 7.375,
        crater_depth_m: 2.95,
        local_gravity_m_s2: 1.25e-4,
        ejecta_mass_kg: 262144.5,
        tracers: 2000,
        lofting_radius_m: 29.5,
        safe_radius_m: 44.25,
        momentum_enhancement_beta: 3.375,
        escape_speed_m_s: 0.3125,
        escaping_momentum_enhancement_beta: 2.125,
        crater_formation_time_s: 131.5,
        ejection_end_s: 471.75,
    }
}

fn impact_status() -> ImpactStatus {
    ImpactStatus {
        header: header("map"),
        step: 1200,
        tracers_in_flight: 100,
        tracers_landed: 1800,
        tracers_escaped: 100,
        mass_in_flight_kg: 13107.25,
        mass_landed_kg: 235930.0,
        mass_escaped_kg: 13107.0625,
        landers_hit: vec![7],
        landers_lofted: vec![1, 2, 30],
        landers_escaped: vec![12],
        landers_camera_obscured: vec![3],
        landers_radio_damaged: vec![3, 5],
        ejecta_fluence_kg_m2: vec![0.0, 0.5, 0.25, 40.5, 0.0, 12.75],
        ejecta_momentum_n_s_m2: vec![0.0, 0.03125, 0.015625, 12.5, 0.0, 10.25],
        camera_transmission: vec![1.0, 0.96875, 0.984375, 0.03125, 1.0, 0.375],
        records_delivered: 3555,
        camera_records_delivered: 3489,
        seismic_records_delivered: 66,
        relayed_records_delivered: 1465,
        bytes_delivered: 457_323_768,
        detections_delivered: 1_314_865,
        sectors_delivered: vec![0, 1, 2, 3, 6, 7],
        tracers_pending: 3,
        mass_pending_kg: 393.1875,
    }
}

fn lander_body() -> LanderBody {
    LanderBody {
        position: point(1.25, -2.5, 0.1875),
        velocity: Vector3::new(0.0625, 0.0, -0.015625),
        orientation: quaternion(),
        angular_velocity: Vector3::new(0.001, -0.002, 0.5),
        specific_force: Vector3::new(0.0, 1e-4, 2.5e-4),
        wheel_speed_rad_s: [100.0, -50.5, 0.125],
        propellant_kg: 0.0498,
        mass_kg: 0.9998,
        contacts: 0b0000_1111,
        gravity: Vector3::new(1e-6, -2e-6, -2.5e-4),
        escape_speed_m_s: 0.4375,
    }
}

fn time() -> Time {
    Time { sec: 1_700_000_123, nanosec: 999_999_999 }
}

fn header(frame_id: &str) -> Header {
    Header { stamp: time(), frame_id: frame_id.to_string() }
}

fn point(x: f64, y: f64, z: f64) -> Point {
    Point::new(x, y, z)
}

fn quaternion() -> Quaternion {
    Quaternion { x: 0.5, y: -0.5, z: 0.5, w: -0.5 }
}

fn pose() -> Pose {
    Pose { position: point(-4.0, 0.0625, 3.5), orientation: quaternion() }
}

fn covariance(offset: f64) -> Covariance36 {
    Covariance36::from(std::array::from_fn(|i| offset + i as f64 * 0.5))
}

fn pose_with_covariance() -> PoseWithCovariance {
    PoseWithCovariance { pose: pose(), covariance: covariance(-9.0) }
}

fn twist() -> Twist {
    Twist { linear: Vector3::new(1.0, 2.0, 3.0), angular: Vector3::new(-0.5, -0.25, -0.125) }
}

fn twist_with_covariance() -> TwistWithCovariance {
    TwistWithCovariance { twist: twist(), covariance: covariance(100.0) }
}

fn transform() -> Transform {
    Transform { translation: Vector3::new(0.75, -1.0, 2.5), rotation: Quaternion::identity() }
}

fn transform_stamped(child: &str) -> TransformStamped {
    TransformStamped { header: header("world"), child_frame_id: child.to_string(), transform: transform() }
}

fn compressed_image() -> CompressedImage {
    CompressedImage {
        header: header("camera_optical"),
        format: "png".to_string(),
        data: vec![0x89, b'P', b'N', b'G', 0, 255, 7],
    }
}

fn imu() -> Imu {
    Imu {
        header: header("imu_link"),
        orientation: quaternion(),
        orientation_covariance: std::array::from_fn(|i| i as f64),
        angular_velocity: Vector3::new(0.01, -0.02, 0.03),
        angular_velocity_covariance: std::array::from_fn(|i| -(i as f64) * 0.25),
        linear_acceleration: Vector3::new(0.0, 0.0, 9.81),
        linear_acceleration_covariance: [-1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    }
}

fn mesh_file() -> MeshFile {
    MeshFile { filename: "rock.stl".to_string(), data: b"solid rock\nendsolid".to_vec() }
}

fn marker(id: i32) -> Marker {
    Marker {
        header: header("map"),
        ns: "landers".to_string(),
        id,
        r#type: Marker::SPHERE_LIST,
        action: Marker::ADD,
        pose: pose(),
        scale: Vector3::new(0.5, 0.5, 0.5),
        color: ColorRGBA::new(1.0, 0.5, 0.0, 0.75),
        lifetime: Duration { sec: 1, nanosec: 500_000_000 },
        frame_locked: true,
        points: vec![point(1.0, 2.0, 0.0), point(-1.0, 0.5, 0.0)],
        colors: vec![ColorRGBA::new(0.0, 1.0, 0.0, 1.0)],
        texture_resource: "embedded://tex".to_string(),
        texture: compressed_image(),
        uv_coordinates: vec![UVCoordinate { u: 0.0, v: 1.0 }, UVCoordinate { u: 0.25, v: 0.5 }],
        text: "λ lander #3".to_string(),
        mesh_resource: "embedded://rock".to_string(),
        mesh_file: mesh_file(),
        mesh_use_embedded_materials: true,
    }
}

fn key_value(key: &str, value: &str) -> KeyValue {
    KeyValue { key: key.to_string(), value: value.to_string() }
}

fn diagnostic_status() -> DiagnosticStatus {
    DiagnosticStatus {
        level: DiagnosticStatus::WARN,
        name: "world/step".to_string(),
        message: "late by 3 ms".to_string(),
        hardware_id: "".to_string(),
        values: vec![key_value("late_ms", "3"), key_value("x", "")],
    }
}

fn beacon(id: u16) -> Beacon {
    Beacon {
        lander_id: id,
        position: point(f64::from(id), -f64::from(id) / 4.0, 0.0),
        heading_rad: -3.0,
        degree: id % 7,
        hops_to_mothership: id % 3 + 1,
    }
}

fn data_record(origin: u16) -> DataRecord {
    DataRecord {
        origin,
        step: 700 + u64::from(origin),
        kind: DataRecord::KIND_SEISMIC,
        bytes: 65536 + u32::from(origin),
        detections: 12,
        sector: (origin % 8) as u8,
    }
}

fn range_reading(kind: u8) -> RangeReading {
    RangeReading { kind, offset: Vector3::new(-0.5, 1.75, 0.0) }
}

fn mission() -> Mission {
    Mission {
        mode: Mission::MODE_RING,
        issued_step: 17,
        area_min: point(-50.0, -40.0, 0.0),
        area_max: point(50.0, 40.0, 0.0),
        site: point(12.5, -7.25, 0.0),
        safe_radius_m: 15.5,
    }
}

fn report(id: u16) -> LanderReport {
    LanderReport {
        lander_id: id,
        step: 1233,
        position: point(3.0, f64::from(id), 0.0),
        degree: 3,
        settled: id % 2 == 1,
        records_made: 40 + u32::from(id),
        records_stored: 5,
    }
}
