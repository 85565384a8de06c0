//! QoS profiles, set explicitly (ros2-client's defaults differ from rclcpp's).

use ros2_client::qos::{Durability, History, Liveliness, Reliability, WhenFull};
use ros2_client::QosProfile;

pub use hopswarm_record::QosDesc;

/// The ros2-client profile of a QoS description.
pub fn profile(q: &QosDesc) -> QosProfile {
    {
        let reliability =
            if q.reliable { Reliability::Reliable { when_full: WhenFull::DEFAULT } } else { Reliability::BestEffort };
        let durability = if q.transient_local { Durability::TransientLocal } else { Durability::Volatile };
        QosProfile {
            reliability,
            durability,
            history: History::KeepLast { depth: q.depth as usize },
            deadline: None,
            lifespan: None,
            liveliness: Liveliness::Automatic,
            liveliness_lease: None,
            user_data: None,
        }
    }
}

/// `q` for an endpoint of `M`: with the `USER_DATA` rmw gives every endpoint since ROS 2 Iron,
/// `typehash=RIHS01_...;` (`rmw_dds_common::encode_type_hash_for_user_data_qos`), so that rmw
/// peers see the type's hash (`ros2 topic info -v`) and can tell versions of a type apart.
pub fn profile_of<M: hopswarm_msgs::RosMessage>(q: &QosDesc) -> QosProfile {
    QosProfile { user_data: Some(M::user_data().into_bytes()), ..profile(q) }
}

/// The lockstep pair (`tick`, `action`): reliable, keeping a few steps of history.
pub const LOCKSTEP: QosDesc = QosDesc { reliable: true, transient_local: false, depth: 16 };
/// State and telemetry for people and tools.
pub const TELEMETRY: QosDesc = QosDesc { reliable: true, transient_local: false, depth: 10 };
/// `/tf`.
pub const TF: QosDesc = QosDesc { reliable: true, transient_local: false, depth: 100 };
/// `/tf_static`.
pub const TF_STATIC: QosDesc = QosDesc { reliable: true, transient_local: true, depth: 1 };
/// Published once and kept for late joiners, like `/tf_static` (the terrain's shape).
pub const LATCHED: QosDesc = QosDesc { reliable: true, transient_local: true, depth: 1 };
/// Services (rclcpp's `rmw_qos_profile_services_default`): reliable, volatile, the last 10.
pub const SERVICES: QosDesc = QosDesc { reliable: true, transient_local: false, depth: 10 };
/// `/clock`.
pub const CLOCK: QosDesc = QosDesc { reliable: false, transient_local: false, depth: 1 };

#[cfg(test)]
mod tests {
    use super::*;
    use hopswarm_msgs::rosgraph_msgs::Clock;
    use hopswarm_msgs::RosMessage;

    /// Every endpoint of a type announces its hash; the vendored ros2-client's own `/clock`
    /// reader announces the same one as the world's `/clock` writer.
    #[test]
    fn endpoints_carry_their_types_hash_as_rmw_writes_it() {
        let p = profile_of::<Clock>(&CLOCK);
        let text = String::from_utf8(p.user_data.clone().unwrap()).unwrap();
        assert_eq!(text, format!("typehash={};", Clock::type_hash()));
        assert_eq!(ros2_client::CLOCK_TYPE_HASH, Clock::type_hash());
        assert_eq!(QosProfile { user_data: None, ..p }, profile(&CLOCK), "the rest of the profile unchanged");
    }
}
