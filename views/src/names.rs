//! The ROS names users see: one namespace per lander, swarm-wide topics absolute.

use hopswarm_proto::{lander_namespace, LanderId};

pub fn lander_ns(id: LanderId) -> String {
    format!("/{}", lander_namespace(id))
}
pub fn tick(id: LanderId) -> String {
    format!("/{}/tick", lander_namespace(id))
}
pub fn action(id: LanderId) -> String {
    format!("/{}/action", lander_namespace(id))
}
pub fn odom(id: LanderId) -> String {
    format!("/{}/odom", lander_namespace(id))
}
/// Rigid-body model: the lander's IMU (gyro and accelerometer, body frame).
pub fn imu(id: LanderId) -> String {
    format!("/{}/imu", lander_namespace(id))
}
/// Rigid-body model: wheel speeds, propellant, contact state.
pub fn status(id: LanderId) -> String {
    format!("/{}/status", lander_namespace(id))
}
/// The TF frame of lander `id`'s body.
pub fn base_link(id: LanderId) -> String {
    format!("{}/base_link", lander_namespace(id))
}
pub const MOTHERSHIP_NS: &str = "/mothership";
pub const MOTHERSHIP_TICK: &str = "/mothership/tick";
pub const MOTHERSHIP_ACTION: &str = "/mothership/action";
pub const CLOCK: &str = "/clock";
pub const TF: &str = "/tf";
pub const TF_STATIC: &str = "/tf_static";
pub const METRICS: &str = "/swarm/metrics";
pub const MARKERS: &str = "/swarm/markers";
pub const DIAGNOSTICS: &str = "/diagnostics";
pub const MAP_FRAME: &str = "map";
/// Rigid-body model: the terrain's own frame (an asteroid's body-fixed frame, origin at its
/// centre of mass; the `flat` plate's frame), a child of `map` on `/tf_static`.
pub const ASTEROID_FRAME: &str = "asteroid";
/// Rigid-body model: the terrain's shape as one `visualization_msgs/msg/Marker`, latched.
pub const ASTEROID_MESH: &str = "/asteroid/mesh";
/// The impact, once, latched (`lander_msgs/ImpactEvent`).
pub const IMPACT_EVENT: &str = "/impact/event";
/// The ejecta's and the landers' fate after the impact (`lander_msgs/ImpactStatus`).
pub const IMPACT_STATUS: &str = "/impact/status";
/// The in-flight ejecta tracers as a POINTS marker in the `asteroid` frame.
pub const IMPACT_EJECTA: &str = "/impact/ejecta";

/// The ROS name of a DDS topic name (`rt/lander_003/odom` -> `/lander_003/odom`): the inverse
/// of ros2-client's `Name::to_dds_name("rt", ..)`. `None` for DDS-only topics
/// (`ros_discovery_info`) and for services' request and reply topics (`rq/`, `rr/`).
pub fn ros_topic_of_dds(dds: &str) -> Option<String> {
    dds.strip_prefix("rt/").map(|n| format!("/{n}"))
}

/// The ROS type of a DDS type name (`nav_msgs::msg::dds_::Odometry_` ->
/// `nav_msgs/msg/Odometry`): the inverse of ros2-client's `MessageTypeName::dds_msg_type`.
/// Anything else is returned as it is.
pub fn ros_type_of_dds(dds: &str) -> String {
    match dds.split("::").collect::<Vec<_>>().as_slice() {
        [pkg, kind, "dds_", ty] => format!("{pkg}/{kind}/{}", ty.strip_suffix('_').unwrap_or(ty)),
        _ => dds.to_string(),
    }
}

/// `pkg/msg/Type` for `pkg/msg/Type` or `pkg/Type` (both forms `ros2 topic echo` takes).
pub fn full_type_name(name: &str) -> String {
    match name.split('/').collect::<Vec<_>>().as_slice() {
        [pkg, ty] => format!("{pkg}/msg/{ty}"),
        _ => name.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ros2_client::{MessageTypeName, Name, NodeName};

    #[test]
    fn dds_names_turn_back_into_the_ros_names_ros2_client_made_them_from() {
        let node = NodeName::new("/", "world").unwrap();
        for topic in [tick(3), odom(127), CLOCK.to_string(), METRICS.to_string(), IMPACT_EVENT.to_string()] {
            let (ns, base) = topic.rsplit_once('/').unwrap();
            let name = Name::new(if ns.is_empty() { "/" } else { ns }, base).unwrap();
            assert_eq!(ros_topic_of_dds(&name.to_dds_name("rt", &node, "")).as_deref(), Some(topic.as_str()));
        }
        assert_eq!(ros_topic_of_dds("ros_discovery_info"), None);
        assert_eq!(ros_topic_of_dds("rq/world/get_parametersRequest"), None);
        for (pkg, ty) in [("nav_msgs", "Odometry"), ("lander_msgs", "LanderTick"), ("rosgraph_msgs", "Clock")] {
            let dds = MessageTypeName::new(pkg, ty).dds_msg_type();
            assert_eq!(ros_type_of_dds(&dds), format!("{pkg}/msg/{ty}"));
        }
        assert_eq!(ros_type_of_dds("odd"), "odd");
        assert_eq!(full_type_name("nav_msgs/Odometry"), "nav_msgs/msg/Odometry");
        assert_eq!(full_type_name("nav_msgs/msg/Odometry"), "nav_msgs/msg/Odometry");
    }
}
