//! `rosgraph_msgs`: `Clock`.

use serde::{Deserialize, Serialize};

use crate::builtin_interfaces::Time;

/// `rosgraph_msgs/msg/Clock`, published on `/clock` for simulated time.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Clock {
    pub clock: Time,
}
