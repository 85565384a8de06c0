//! The crate's one error shape.

/// Why a manoeuvre could not be planned.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ControlError {
    /// An input that must be finite (and sometimes positive) is not.
    #[error("{name} = {value} is not valid: {reason}")]
    BadInput { name: &'static str, value: f64, reason: &'static str },
    /// Gravity does not pull the lander into the surface (`gravity . up >= 0`).
    #[error("gravity {gravity_m_s2:?} m/s^2 does not point into the surface (up {up:?})")]
    GravityNotIntoSurface { gravity_m_s2: [f64; 3], up: [f64; 3] },
    /// The requested displacement has no length in the tangent plane.
    #[error("requested displacement {displacement_m:?} m has no component in the tangent plane")]
    ZeroDisplacement { displacement_m: [f64; 3] },
    /// The requested launch elevation cannot reach the target in this field.
    #[error("launch elevation {elevation_deg} deg cannot reach the target (at most {max_elevation_deg} deg here)")]
    ElevationUnreachable { elevation_deg: f64, max_elevation_deg: f64 },
    /// A fixed-propellant hop cannot reach the target even at the best angle.
    #[error("{propellant_kg} kg of propellant gives {delta_v_m_s} m/s, too little to hop {distance_m} m")]
    OutOfRange { propellant_kg: f64, delta_v_m_s: f64, distance_m: f64 },
    /// The planned flight does not come down (escaped, or still flying after 20,000 s).
    #[error("a {burn_s} s burn does not come down again in the onboard model")]
    NoLanding { burn_s: f64 },
    /// A wheel manoeuvre needs a wheel faster than its limit.
    #[error("wheel speed {needed_rad_s} rad/s exceeds the limit {limit_rad_s} rad/s")]
    WheelSpeedLimit { needed_rad_s: f64, limit_rad_s: f64 },
    /// The brake is too weak to start the manoeuvre at all.
    #[error("brake torque {brake_n_m} N m is below the {needed_n_m} N m the manoeuvre needs")]
    BrakeTooWeak { brake_n_m: f64, needed_n_m: f64 },
}

/// Checks that `value` is finite and `> 0`.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, ControlError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ControlError::BadInput { name, value, reason: "must be finite and > 0" })
    }
}

/// Checks that `value` is finite and `>= 0`.
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<f64, ControlError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(ControlError::BadInput { name, value, reason: "must be finite and >= 0" })
    }
}

/// Checks that every component of a vector is finite.
pub(crate) fn finite_vec(name: &'static str, v: &nalgebra::Vector3<f64>) -> Result<(), ControlError> {
    match v.iter().find(|c| !c.is_finite()) {
        Some(&value) => Err(ControlError::BadInput { name, value, reason: "must be finite" }),
        None => Ok(()),
    }
}
