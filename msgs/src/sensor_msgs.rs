//! `sensor_msgs`: `CompressedImage` and `Imu`.

use serde::{Deserialize, Serialize};

use crate::geometry_msgs::{Quaternion, Vector3};
use crate::std_msgs::Header;

/// `sensor_msgs/msg/CompressedImage`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct CompressedImage {
    pub header: Header,
    pub format: String,
    #[serde(with = "serde_bytes")]
    pub data: Vec<u8>,
}

/// `sensor_msgs/msg/Imu`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Imu {
    pub header: Header,
    pub orientation: Quaternion,
    /// Row major about x, y, z axes.
    pub orientation_covariance: [f64; 9],
    pub angular_velocity: Vector3,
    /// Row major about x, y, z axes.
    pub angular_velocity_covariance: [f64; 9],
    pub linear_acceleration: Vector3,
    /// Row major x, y, z.
    pub linear_acceleration_covariance: [f64; 9],
}
