//! `builtin_interfaces`: `Time` and `Duration`.

use serde::{Deserialize, Serialize};

const NANOS_PER_SEC: u64 = 1_000_000_000;

/// `builtin_interfaces/msg/Time`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Time {
    pub sec: i32,
    pub nanosec: u32,
}

impl Time {
    /// Nanoseconds since the clock's zero; saturates at `i32::MAX` seconds.
    pub fn from_nanos(nanos: u64) -> Self {
        let sec = nanos / NANOS_PER_SEC;
        if sec > i32::MAX as u64 {
            return Self { sec: i32::MAX, nanosec: (NANOS_PER_SEC - 1) as u32 };
        }
        Self { sec: sec as i32, nanosec: (nanos % NANOS_PER_SEC) as u32 }
    }

    /// Nanoseconds since the clock's zero; times before zero give 0.
    pub fn to_nanos(&self) -> u64 {
        let nanos = i64::from(self.sec) * NANOS_PER_SEC as i64 + i64::from(self.nanosec);
        nanos.max(0) as u64
    }

    /// Seconds since the clock's zero as a float.
    pub fn as_secs_f64(&self) -> f64 {
        f64::from(self.sec) + f64::from(self.nanosec) * 1e-9
    }
}

/// `builtin_interfaces/msg/Duration`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Duration {
    pub sec: i32,
    pub nanosec: u32,
}

impl Duration {
    /// A signed number of nanoseconds (`nanosec` is kept in `[0, 1e9)`);
    /// saturates at the `i32` seconds range.
    pub fn from_nanos(nanos: i64) -> Self {
        let sec = nanos.div_euclid(NANOS_PER_SEC as i64);
        let nanosec = nanos.rem_euclid(NANOS_PER_SEC as i64) as u32;
        if sec > i64::from(i32::MAX) {
            Self { sec: i32::MAX, nanosec: (NANOS_PER_SEC - 1) as u32 }
        } else if sec < i64::from(i32::MIN) {
            Self { sec: i32::MIN, nanosec: 0 }
        } else {
            Self { sec: sec as i32, nanosec }
        }
    }

    /// The signed length in nanoseconds.
    pub fn to_nanos(&self) -> i64 {
        i64::from(self.sec) * NANOS_PER_SEC as i64 + i64::from(self.nanosec)
    }
}

impl From<std::time::Duration> for Duration {
    fn from(d: std::time::Duration) -> Self {
        Self::from_nanos(i64::try_from(d.as_nanos()).unwrap_or(i64::MAX))
    }
}
