//! The single list binding each Rust type to its package, name and `.msg` file, and each
//! service to its request and response types and `.srv` file.

use crate::schema::MsgDef;
use crate::{
    builtin_interfaces, diagnostic_msgs, geometry_msgs, lander_msgs, nav_msgs, rosgraph_msgs, sensor_msgs,
    simulation_interfaces, std_msgs, tf2_msgs, visualization_msgs, RosMessage, RosService,
};

/// Calls `visit::<T>()` for every message type of the crate.
pub trait TypeVisitor {
    fn visit<M: RosMessage>(&mut self);
}

/// The part of a `.srv` text before its `---` line (the request), or after it (the response),
/// as `rosidl_adapter` splits a service: at the line that is exactly `---`.
const fn srv_part(text: &'static str, response: bool) -> &'static str {
    let b = text.as_bytes();
    let mut i = 0;
    while i + 3 <= b.len() {
        let line_start = i == 0 || b[i - 1] == b'\n';
        let line_end = i + 3 == b.len() || b[i + 3] == b'\n';
        if line_start && line_end && b[i] == b'-' && b[i + 1] == b'-' && b[i + 2] == b'-' {
            let (request, rest) = b.split_at(i);
            let skip = if rest.len() > 3 { 4 } else { 3 };
            let part = if response { rest.split_at(skip).1 } else { request };
            return match core::str::from_utf8(part) {
                Ok(s) => s,
                Err(_) => panic!("a .srv text is not UTF-8"),
            };
        }
        i += 1;
    }
    panic!("a .srv text has no --- line")
}

macro_rules! ros_messages {
    (
        messages { $($module:ident :: $ty:ident => $pkg:literal, $file:literal;)* }
        services { $($smodule:ident :: $srv:ident ($req:ident, $resp:ident) => $spkg:literal, $sfile:literal;)* }
    ) => {
        $(
            impl RosMessage for $module::$ty {
                const ROS_NAME: &'static str = concat!($pkg, "/msg/", stringify!($ty));
                const PACKAGE: &'static str = $pkg;
                const TYPE_NAME: &'static str = stringify!($ty);
                const MSG_TEXT: &'static str = include_str!($file);
            }
        )*
        $(
            impl RosMessage for $smodule::$req {
                const ROS_NAME: &'static str = concat!($spkg, "/srv/", stringify!($srv), "_Request");
                const PACKAGE: &'static str = $spkg;
                const TYPE_NAME: &'static str = concat!(stringify!($srv), "_Request");
                const MSG_TEXT: &'static str = srv_part(include_str!($sfile), false);
            }
            impl RosMessage for $smodule::$resp {
                const ROS_NAME: &'static str = concat!($spkg, "/srv/", stringify!($srv), "_Response");
                const PACKAGE: &'static str = $spkg;
                const TYPE_NAME: &'static str = concat!(stringify!($srv), "_Response");
                const MSG_TEXT: &'static str = srv_part(include_str!($sfile), true);
            }
            impl RosService for $smodule::$req {
                type Response = $smodule::$resp;
                const ROS_NAME: &'static str = concat!($spkg, "/srv/", stringify!($srv));
                const PACKAGE: &'static str = $spkg;
                const TYPE_NAME: &'static str = stringify!($srv);
                const SRV_TEXT: &'static str = include_str!($sfile);
            }
        )*

        pub(crate) static REGISTRY: &[MsgDef] = &[
            $(MsgDef {
                package: $pkg,
                kind: "msg",
                name: stringify!($ty),
                text: <$module::$ty as RosMessage>::MSG_TEXT,
            },)*
            $(MsgDef {
                package: $spkg,
                kind: "srv",
                name: <$smodule::$req as RosMessage>::TYPE_NAME,
                text: <$smodule::$req as RosMessage>::MSG_TEXT,
            },
            MsgDef {
                package: $spkg,
                kind: "srv",
                name: <$smodule::$resp as RosMessage>::TYPE_NAME,
                text: <$smodule::$resp as RosMessage>::MSG_TEXT,
            },)*
        ];

        /// Visits every message type of the crate (services' requests and responses
        /// included), in registry order.
        pub fn visit_types<V: TypeVisitor>(visitor: &mut V) {
            $(visitor.visit::<$module::$ty>();)*
            $(visitor.visit::<$smodule::$req>(); visitor.visit::<$smodule::$resp>();)*
        }
    };
}

ros_messages! {
  messages {
    builtin_interfaces::Time => "builtin_interfaces", "../ros_std/builtin_interfaces/msg/Time.msg";
    builtin_interfaces::Duration => "builtin_interfaces", "../ros_std/builtin_interfaces/msg/Duration.msg";
    std_msgs::Header => "std_msgs", "../ros_std/std_msgs/msg/Header.msg";
    std_msgs::ColorRGBA => "std_msgs", "../ros_std/std_msgs/msg/ColorRGBA.msg";
    geometry_msgs::Point => "geometry_msgs", "../ros_std/geometry_msgs/msg/Point.msg";
    geometry_msgs::Vector3 => "geometry_msgs", "../ros_std/geometry_msgs/msg/Vector3.msg";
    geometry_msgs::Quaternion => "geometry_msgs", "../ros_std/geometry_msgs/msg/Quaternion.msg";
    geometry_msgs::Pose => "geometry_msgs", "../ros_std/geometry_msgs/msg/Pose.msg";
    geometry_msgs::PoseWithCovariance => "geometry_msgs", "../ros_std/geometry_msgs/msg/PoseWithCovariance.msg";
    geometry_msgs::PoseStamped => "geometry_msgs", "../ros_std/geometry_msgs/msg/PoseStamped.msg";
    geometry_msgs::Twist => "geometry_msgs", "../ros_std/geometry_msgs/msg/Twist.msg";
    geometry_msgs::Accel => "geometry_msgs", "../ros_std/geometry_msgs/msg/Accel.msg";
    geometry_msgs::TwistWithCovariance => "geometry_msgs", "../ros_std/geometry_msgs/msg/TwistWithCovariance.msg";
    geometry_msgs::Transform => "geometry_msgs", "../ros_std/geometry_msgs/msg/Transform.msg";
    geometry_msgs::TransformStamped => "geometry_msgs", "../ros_std/geometry_msgs/msg/TransformStamped.msg";
    nav_msgs::Odometry => "nav_msgs", "../ros_std/nav_msgs/msg/Odometry.msg";
    rosgraph_msgs::Clock => "rosgraph_msgs", "../ros_std/rosgraph_msgs/msg/Clock.msg";
    tf2_msgs::TFMessage => "tf2_msgs", "../ros_std/tf2_msgs/msg/TFMessage.msg";
    sensor_msgs::CompressedImage => "sensor_msgs", "../ros_std/sensor_msgs/msg/CompressedImage.msg";
    sensor_msgs::Imu => "sensor_msgs", "../ros_std/sensor_msgs/msg/Imu.msg";
    visualization_msgs::UVCoordinate => "visualization_msgs", "../ros_std/visualization_msgs/msg/UVCoordinate.msg";
    visualization_msgs::MeshFile => "visualization_msgs", "../ros_std/visualization_msgs/msg/MeshFile.msg";
    visualization_msgs::Marker => "visualization_msgs", "../ros_std/visualization_msgs/msg/Marker.msg";
    visualization_msgs::MarkerArray => "visualization_msgs", "../ros_std/visualization_msgs/msg/MarkerArray.msg";
    diagnostic_msgs::KeyValue => "diagnostic_msgs", "../ros_std/diagnostic_msgs/msg/KeyValue.msg";
    diagnostic_msgs::DiagnosticStatus => "diagnostic_msgs", "../ros_std/diagnostic_msgs/msg/DiagnosticStatus.msg";
    diagnostic_msgs::DiagnosticArray => "diagnostic_msgs", "../ros_std/diagnostic_msgs/msg/DiagnosticArray.msg";
    lander_msgs::Beacon => "lander_msgs", "../msg/Beacon.msg";
    lander_msgs::DataRecord => "lander_msgs", "../msg/DataRecord.msg";
    lander_msgs::RangeReading => "lander_msgs", "../msg/RangeReading.msg";
    lander_msgs::Mission => "lander_msgs", "../msg/Mission.msg";
    lander_msgs::LanderReport => "lander_msgs", "../msg/LanderReport.msg";
    lander_msgs::LanderBody => "lander_msgs", "../msg/LanderBody.msg";
    lander_msgs::LanderStatus => "lander_msgs", "../msg/LanderStatus.msg";
    lander_msgs::LanderTick => "lander_msgs", "../msg/LanderTick.msg";
    lander_msgs::LanderAction => "lander_msgs", "../msg/LanderAction.msg";
    lander_msgs::MothershipTick => "lander_msgs", "../msg/MothershipTick.msg";
    lander_msgs::MothershipAction => "lander_msgs", "../msg/MothershipAction.msg";
    lander_msgs::SwarmMetrics => "lander_msgs", "../msg/SwarmMetrics.msg";
    lander_msgs::ImpactEvent => "lander_msgs", "../msg/ImpactEvent.msg";
    lander_msgs::ImpactStatus => "lander_msgs", "../msg/ImpactStatus.msg";
    lander_msgs::EvaluationWorker => "lander_msgs", "../msg/EvaluationWorker.msg";
    lander_msgs::EvaluationRequest => "lander_msgs", "../msg/EvaluationRequest.msg";
    lander_msgs::EvaluationReply => "lander_msgs", "../msg/EvaluationReply.msg";
    lander_msgs::EntityStateSet => "lander_msgs", "../msg/EntityStateSet.msg";
    simulation_interfaces::Result => "simulation_interfaces", "../ros_std/simulation_interfaces/msg/Result.msg";
    simulation_interfaces::SimulationState => "simulation_interfaces", "../ros_std/simulation_interfaces/msg/SimulationState.msg";
    simulation_interfaces::SimulatorFeatures => "simulation_interfaces", "../ros_std/simulation_interfaces/msg/SimulatorFeatures.msg";
    simulation_interfaces::EntityCategory => "simulation_interfaces", "../ros_std/simulation_interfaces/msg/EntityCategory.msg";
    simulation_interfaces::TagsFilter => "simulation_interfaces", "../ros_std/simulation_interfaces/msg/TagsFilter.msg";
    simulation_interfaces::Bounds => "simulation_interfaces", "../ros_std/simulation_interfaces/msg/Bounds.msg";
    simulation_interfaces::EntityFilters => "simulation_interfaces", "../ros_std/simulation_interfaces/msg/EntityFilters.msg";
    simulation_interfaces::EntityState => "simulation_interfaces", "../ros_std/simulation_interfaces/msg/EntityState.msg";
  }
  services {
    simulation_interfaces::GetSimulatorFeatures(GetSimulatorFeaturesRequest, GetSimulatorFeaturesResponse)
        => "simulation_interfaces", "../ros_std/simulation_interfaces/srv/GetSimulatorFeatures.srv";
    simulation_interfaces::GetSimulationState(GetSimulationStateRequest, GetSimulationStateResponse)
        => "simulation_interfaces", "../ros_std/simulation_interfaces/srv/GetSimulationState.srv";
    simulation_interfaces::SetSimulationState(SetSimulationStateRequest, SetSimulationStateResponse)
        => "simulation_interfaces", "../ros_std/simulation_interfaces/srv/SetSimulationState.srv";
    simulation_interfaces::StepSimulation(StepSimulationRequest, StepSimulationResponse)
        => "simulation_interfaces", "../ros_std/simulation_interfaces/srv/StepSimulation.srv";
    simulation_interfaces::GetEntities(GetEntitiesRequest, GetEntitiesResponse)
        => "simulation_interfaces", "../ros_std/simulation_interfaces/srv/GetEntities.srv";
    simulation_interfaces::GetEntityState(GetEntityStateRequest, GetEntityStateResponse)
        => "simulation_interfaces", "../ros_std/simulation_interfaces/srv/GetEntityState.srv";
    simulation_interfaces::GetEntitiesStates(GetEntitiesStatesRequest, GetEntitiesStatesResponse)
        => "simulation_interfaces", "../ros_std/simulation_interfaces/srv/GetEntitiesStates.srv";
    simulation_interfaces::SetEntityState(SetEntityStateRequest, SetEntityStateResponse)
        => "simulation_interfaces", "../ros_std/simulation_interfaces/srv/SetEntityState.srv";
  }
}
