//! Physical constants and unit conversions shared by the core crates: one definition each, so
//! that the world, the dynamics and the onboard software cannot disagree on them.
//!
//! The conversions keep the order of their floating-point operations fixed (recordings are
//! compared bit for bit).

/// Standard gravity `g0`, m/s^2 (3rd CGPM, 1901; ISO 80000-3), which turns a specific impulse
/// into an exhaust speed: `v_e = Isp g0`.
pub const STANDARD_GRAVITY_M_S2: f64 = 9.80665;

/// `rpm` revolutions per minute in rad/s (`rpm * pi / 30`).
pub fn rad_s_of_rpm(rpm: f64) -> f64 {
    rpm * std::f64::consts::PI / 30.0
}

/// `rad_s` in revolutions per minute (`rad_s * 30 / pi`).
pub fn rpm_of_rad_s(rad_s: f64) -> f64 {
    rad_s * 30.0 / std::f64::consts::PI
}

/// `ns` nanoseconds in seconds.
pub fn seconds_of_ns(ns: u64) -> f64 {
    ns as f64 * 1e-9
}

/// `s` seconds in whole nanoseconds (rounded to the nearest).
pub fn ns_of_seconds(s: f64) -> u64 {
    (s * 1e9).round() as u64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conversions_round_trip_and_match_their_definitions() {
        // 6000 rpm = 200 pi rad/s
        assert!((rad_s_of_rpm(6000.0) - 200.0 * std::f64::consts::PI).abs() < 1e-12);
        assert!((rpm_of_rad_s(rad_s_of_rpm(1234.5)) - 1234.5).abs() < 1e-9);
        assert_eq!(ns_of_seconds(0.1), 100_000_000);
        assert_eq!(seconds_of_ns(ns_of_seconds(2.5)), 2.5);
        // Isp 370 s: v_e = 3628.4605 m/s
        assert!((370.0 * STANDARD_GRAVITY_M_S2 - 3628.4605).abs() < 1e-9);
    }
}
