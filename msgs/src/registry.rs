//! The single list binding each Rust type to its package, name and `.msg` file.

use crate::schema::MsgDef;
use crate::{
    builtin_interfaces, diagnostic_msgs, geometry_msgs, lander_msgs, nav_msgs, rosgraph_msgs, sensor_msgs, std_msgs,
    tf2_msgs, visualization_msgs, RosMessage,
};

/// Calls `visit::<T>()` for every message type of the crate.
pub trait TypeVisitor {
    fn visit<M: RosMessage>(&mut self);
}

macro_rules! ros_messages {
    ($($module:ident :: $ty:ident => $pkg:literal, $file:literal;)*) => {
        $(
            impl RosMessage for $module::$ty {
                const ROS_NAME: &'static str = concat!($pkg, "/msg/", stringify!($ty));
                const PACKAGE: &'static str = $pkg;
                const TYPE_NAME: &'static str = stringify!($ty);
                const MSG_TEXT: &'static str = include_str!($file);
            }
        )*

        pub(crate) static REGISTRY: &[MsgDef] = &[
            $(MsgDef {
                package: $pkg,
                name: stringify!($ty),
                text: <$module::$ty as RosMessage>::MSG_TEXT,
            },)*
        ];

        /// Visits every message type of the crate, in registry order.
        pub fn visit_types<V: TypeVisitor>(visitor: &mut V) {
            $(visitor.visit::<$module::$ty>();)*
        }
    };
}

ros_messages! {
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
}
