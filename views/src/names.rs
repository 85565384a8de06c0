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
/// The world's `simulation_interfaces` services, under its node's name.
pub const SERVICES_NS: &str = "/world";
/// Recorded only: each `SetEntityState` call the world applied (`lander_msgs/EntityStateSet`,
/// the request's fields) at the sim time it took effect.
pub const SET_ENTITY_STATE: &str = "/world/set_entity_state";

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

/// What is wrong with the lander ids a process is asked to host.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum IdsError {
    #[error("--ids {spec:?}: {part:?} is not a lander id")]
    NotAnId { spec: String, part: String },
    #[error("--ids {spec:?}: range {part} is empty")]
    EmptyRange { spec: String, part: String },
    #[error("--ids {spec:?}: lander {id} is out of range (allowed: 0..={max})")]
    OutOfRange { spec: String, id: u32, max: u32 },
    #[error("--id {id} is not a lander of {file} (scenario `{name}` has ids 0..={max})")]
    NotALander { id: u32, file: String, name: String, max: u32 },
}

/// Parse a list of lander ids (`lander_node --ids`): comma-separated ids and inclusive ranges
/// (`0-3,8,10-12`), each below `landers`; the result is ascending, without repeats and never
/// empty.
pub fn parse_ids(spec: &str, landers: u16) -> Result<Vec<LanderId>, IdsError> {
    let mut ids = Vec::new();
    for part in spec.split(',').map(str::trim) {
        let num = |s: &str| -> Result<u32, IdsError> {
            s.trim().parse::<u32>().map_err(|_| IdsError::NotAnId { spec: spec.into(), part: s.into() })
        };
        let (a, b) = match part.split_once('-') {
            Some((a, b)) => (num(a)?, num(b)?),
            None => (num(part)?, num(part)?),
        };
        if a > b {
            return Err(IdsError::EmptyRange { spec: spec.into(), part: part.into() });
        }
        if b >= u32::from(landers) {
            return Err(IdsError::OutOfRange { spec: spec.into(), id: b, max: u32::from(landers) - 1 });
        }
        ids.extend((a..=b).map(|i| i as LanderId));
    }
    ids.sort_unstable();
    ids.dedup();
    Ok(ids)
}

/// The landers a `lander_node` process hosts: `--ids` (see [`parse_ids`]) or `--id`, of the
/// scenario `name` read from `file` with `landers` landers.
pub fn hosted_ids(
    ids: Option<&str>,
    id: Option<u32>,
    landers: u16,
    file: &str,
    name: &str,
) -> Result<Vec<LanderId>, IdsError> {
    match (ids, id) {
        (Some(spec), _) => parse_ids(spec, landers),
        (None, Some(id)) if id < u32::from(landers) => Ok(vec![id as LanderId]),
        (None, id) => Err(IdsError::NotALander {
            id: id.unwrap_or_default(),
            file: file.into(),
            name: name.into(),
            max: u32::from(landers).saturating_sub(1),
        }),
    }
}

/// Open swarms beyond this many landers on a host share lander processes by default.
pub const SHARED_BEYOND: u16 = 64;
/// Lander processes of an open swarm of more than [`SHARED_BEYOND`] landers on one host.
pub const SHARED_PROCESSES: u16 = 4;
/// Lander processes of a secure swarm, at most: every pair of participants authenticates (a
/// handshake each), which on 2 cores gets through about 12 participants.
pub const SECURE_PROCESSES: u16 = 10;
/// About the most DDS participants one host allows per domain (world and mothership included).
pub const PARTICIPANTS_PER_HOST: usize = 120;
/// More lander processes than this on one host is said with a warning: with the world, the
/// mothership and a tool or two they would reach [`PARTICIPANTS_PER_HOST`].
pub const LANDER_PROCESSES_WARN: usize = 110;

/// The lander processes of a host that runs landers `first..=last` of a swarm of `landers`:
/// each process's first and last id. `per_process` landers each when given; by default one
/// each up to [`SHARED_BEYOND`] landers on the host, else [`SHARED_PROCESSES`] processes; a
/// secure swarm ([`SECURE_PROCESSES`]) `ceil(landers / 10)` each, the ranges `hopswarm keys init`
/// enrols (a host's first id should be a multiple of it).
pub fn hosting(landers: u16, first: u16, last: u16, per_process: Option<u16>, secure: bool) -> Vec<(u16, u16)> {
    if first > last {
        return Vec::new();
    }
    let here = last - first + 1;
    let per = per_process.unwrap_or(if secure {
        landers.div_ceil(SECURE_PROCESSES)
    } else if here > SHARED_BEYOND {
        here.div_ceil(SHARED_PROCESSES)
    } else {
        1
    });
    let per = per.max(1);
    (first..=last).step_by(usize::from(per)).map(|a| (a, a.saturating_add(per - 1).min(last))).collect()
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

    #[test]
    fn ids_are_lists_and_ranges_checked_against_the_swarm() {
        assert_eq!(parse_ids("0-3,8,10-11", 20).unwrap(), vec![0, 1, 2, 3, 8, 10, 11]);
        assert_eq!(parse_ids("5", 6).unwrap(), vec![5]);
        assert_eq!(parse_ids("3,1-3", 6).unwrap(), vec![1, 2, 3]);
        assert!(parse_ids("0-6", 6).unwrap_err().to_string().contains("lander 6 is out of range (allowed: 0..=5)"));
        assert!(parse_ids("4-2", 6).unwrap_err().to_string().contains("range 4-2 is empty"));
        assert!(parse_ids("a", 6).unwrap_err().to_string().contains("\"a\" is not a lander id"));
        assert_eq!(hosted_ids(None, Some(3), 6, "s.toml", "s"), Ok(vec![3]));
        assert_eq!(hosted_ids(Some("1-2"), None, 6, "s.toml", "s"), Ok(vec![1, 2]));
        assert_eq!(
            hosted_ids(None, Some(6), 6, "s.toml", "s").unwrap_err().to_string(),
            "--id 6 is not a lander of s.toml (scenario `s` has ids 0..=5)"
        );
    }

    #[test]
    fn hosting_is_one_lander_a_process_up_to_64_then_four_processes_and_at_most_ten_secure() {
        assert_eq!(hosting(40, 0, 39, None, false).len(), 40);
        assert_eq!(hosting(64, 0, 63, None, false)[63], (63, 63));
        assert_eq!(hosting(127, 0, 126, None, false), vec![(0, 31), (32, 63), (64, 95), (96, 126)]);
        assert_eq!(
            hosting(40, 0, 39, None, true),
            vec![(0, 3), (4, 7), (8, 11), (12, 15), (16, 19), (20, 23), (24, 27), (28, 31), (32, 35), (36, 39)]
        );
        assert_eq!(hosting(12, 0, 11, Some(5), false), vec![(0, 4), (5, 9), (10, 11)]);
        // a host's share of the swarm
        assert_eq!(hosting(160, 80, 159, None, false), vec![(80, 99), (100, 119), (120, 139), (140, 159)]);
        assert!(hosting(10, 1, 0, None, false).is_empty());
    }
}
