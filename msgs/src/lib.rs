//! ROS 2 wire types (standard, `simulation_interfaces` and `lander_msgs`) with their ros2msg
//! schema text.
//!
//! Every message type is a plain serde struct whose fields mirror its `.msg`
//! definition one to one and in the same order (CDR is positional). The `.msg`
//! texts are compiled in with `include_str!`: the custom ones from `msgs/msg/`,
//! the standard ones (exact ROS 2 Jazzy texts) from `msgs/ros_std/<pkg>/msg/`.
//!
//! * [`RosMessage`] gives a type's ROS name, its `.msg` text and the full
//!   rosbag2-style schema (dependencies computed from the `.msg` texts).
//! * [`encode`] / [`decode`] convert to and from the serialized payload as it
//!   travels over DDS: 4-byte encapsulation header followed by plain CDR.

mod cdr;
mod fixed_array;
mod registry;
pub mod schema;
pub mod type_hash;

pub mod builtin_interfaces;
pub mod diagnostic_msgs;
pub mod geometry_msgs;
pub mod lander_msgs;
pub mod nav_msgs;
pub mod rosgraph_msgs;
pub mod samples;
pub mod sensor_msgs;
pub mod simulation_interfaces;
pub mod std_msgs;
pub mod tf2_msgs;
pub mod visualization_msgs;
pub mod yaml;

#[cfg(test)]
mod shape;
#[cfg(test)]
mod tests;

pub use cdr::{decode, encode, encode_into, DecodeError, CDR_BE_HEADER, CDR_LE_HEADER};
pub use fixed_array::{Covariance36, FixedArray};
pub use registry::{visit_types, TypeVisitor};

/// A ROS 2 message type with a known `.msg` definition.
///
/// Implemented for every message type of this crate.
pub trait RosMessage:
    serde::Serialize + serde::de::DeserializeOwned + Clone + std::fmt::Debug + PartialEq + 'static
{
    /// `"pkg/msg/Type"`, e.g. `"nav_msgs/msg/Odometry"`.
    const ROS_NAME: &'static str;
    /// The ROS package, e.g. `"nav_msgs"`.
    const PACKAGE: &'static str;
    /// The bare type name, e.g. `"Odometry"`.
    const TYPE_NAME: &'static str;
    /// This type's own `.msg` text, byte for byte as in the file.
    const MSG_TEXT: &'static str;

    /// The full `ros2msg` schema, as rosbag2 writes it into MCAP: this type's
    /// `.msg` text, then for each dependency (transitively, each once, in
    /// rosbag2's order) a line of 80 `=`, a line `MSG: pkg/Type` and its text.
    fn schema_text() -> String {
        schema::full_text(Self::ROS_NAME).unwrap_or_else(|e| panic!("schema of {}: {e}", Self::ROS_NAME))
    }

    /// The type's hash, `RIHS01_...` (REP-2011; [`type_hash`]).
    fn type_hash() -> String {
        type_hash::type_hash(Self::ROS_NAME).unwrap_or_else(|e| panic!("type hash of {}: {e}", Self::ROS_NAME))
    }

    /// The `USER_DATA` of an rmw endpoint of this type, `typehash=RIHS01_...;`.
    fn user_data() -> String {
        format!("typehash={};", Self::type_hash())
    }

    /// `(package, type)` as `ros2_client::MessageTypeName::new` wants them,
    /// e.g. `("nav_msgs", "Odometry")`.
    fn package_and_type() -> (&'static str, &'static str) {
        (Self::PACKAGE, Self::TYPE_NAME)
    }
}

/// A ROS 2 service type with a known `.srv` definition, implemented on its request type: the
/// request and the response are [`RosMessage`]s of their own (`pkg/srv/Type_Request`,
/// `pkg/srv/Type_Response`).
pub trait RosService: RosMessage {
    type Response: RosMessage;
    /// `"pkg/srv/Type"`, e.g. `"simulation_interfaces/srv/StepSimulation"`.
    const ROS_NAME: &'static str;
    /// The ROS package.
    const PACKAGE: &'static str;
    /// The bare service name, e.g. `"StepSimulation"`.
    const TYPE_NAME: &'static str;
    /// The `.srv` text, byte for byte as in the file.
    const SRV_TEXT: &'static str;
}
