//! `tf2_msgs`: `TFMessage`.

use serde::{Deserialize, Serialize};

use crate::geometry_msgs::TransformStamped;

/// `tf2_msgs/msg/TFMessage`, published on `/tf` and `/tf_static`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct TFMessage {
    pub transforms: Vec<TransformStamped>,
}
