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
        }
    }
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
/// `/clock`.
pub const CLOCK: QosDesc = QosDesc { reliable: false, transient_local: false, depth: 1 };
