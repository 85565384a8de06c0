//! Physical parameters the controller and the planners assume (defaults from Kalita et al. 2017,
//! Secs. 4, 5.1, 5.2). They are the lander's own model of itself, kept separate from the dynamics
//! crate's parameters so the onboard code depends on no simulator.

use hopswarm_units::rad_s_of_rpm;
pub use hopswarm_units::STANDARD_GRAVITY_M_S2;

/// The lander body as the pivot model of eqs (2)-(7) sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyParams {
    /// Total mass, kg (the planners take the current mass separately where it matters).
    pub mass_kg: f64,
    /// Moment of inertia about the centre, kg m^2 (`I_s`; 1 kg, 10 cm cube: 1.667e-3).
    pub inertia_kg_m2: f64,
    /// Pivot-to-centre distance `l`, m (the paper's "length of spike", 0.1 m, Sec. 5.2, read as the
    /// pivot-to-centre distance of eqs (2)-(7)).
    pub pivot_m: f64,
    /// Half-angle `alpha` between adjacent spikes seen from the centre, rad (45 deg).
    pub alpha_rad: f64,
}

impl Default for BodyParams {
    fn default() -> Self {
        BodyParams { mass_kg: 1.0, inertia_kg_m2: 1.667e-3, pivot_m: 0.1, alpha_rad: std::f64::consts::FRAC_PI_4 }
    }
}

impl BodyParams {
    /// Moment of inertia about the pivot spike, `I_s + m l^2`, kg m^2.
    pub fn pivot_inertia_kg_m2(&self) -> f64 {
        self.inertia_kg_m2 + self.mass_kg * self.pivot_m * self.pivot_m
    }

    /// Moment transfer efficiency of a wheel brake, `eta = I_r / (I_s + m l^2 + I_r)`: angular
    /// momentum about the pivot spike is conserved while the brake locks the wheel to the body
    /// (derived from paper eqs (4)-(7), which leave eta undefined; 7.86e-3 for the defaults).
    pub fn eta(&self, wheel: &WheelParams) -> f64 {
        wheel.inertia_kg_m2 / (self.pivot_inertia_kg_m2() + wheel.inertia_kg_m2)
    }
}

/// One of the three identical reaction wheels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelParams {
    /// Moment of inertia about the spin axis, kg m^2 (`I_r`; 100 g solid disc of r = 4.3 cm:
    /// 9.245e-5).
    pub inertia_kg_m2: f64,
    /// Largest motor torque, N m (10 mN m).
    pub max_torque_n_m: f64,
    /// Wheel speed limit relative to the body, rad/s (6000 rpm, the scenario default).
    pub max_speed_rad_s: f64,
    /// Torque of the brake when engaged, N m (30 mN m, the scenario default).
    pub brake_torque_n_m: f64,
}

impl WheelParams {
    /// A solid disc of `mass_kg` and `radius_m` with the default limits.
    pub fn disc(mass_kg: f64, radius_m: f64) -> WheelParams {
        WheelParams { inertia_kg_m2: 0.5 * mass_kg * radius_m * radius_m, ..WheelParams::default() }
    }
}

impl Default for WheelParams {
    fn default() -> Self {
        WheelParams {
            inertia_kg_m2: 0.5 * 0.1 * 0.043 * 0.043,
            max_torque_n_m: 0.01,
            max_speed_rad_s: rad_s_of_rpm(6000.0),
            brake_torque_n_m: 0.03,
        }
    }
}

/// The micro-thruster along body `+z`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThrusterParams {
    /// Thrust, N (0.0445).
    pub thrust_n: f64,
    /// Specific impulse, s (370).
    pub isp_s: f64,
}

impl Default for ThrusterParams {
    fn default() -> Self {
        ThrusterParams { thrust_n: 0.0445, isp_s: 370.0 }
    }
}

impl ThrusterParams {
    /// Exhaust speed `Isp g0`, m/s.
    pub fn exhaust_speed_m_s(&self) -> f64 {
        self.isp_s * STANDARD_GRAVITY_M_S2
    }

    /// Propellant mass flow `F / (Isp g0)`, kg/s (1.226e-5 for the defaults).
    pub fn mass_flow_kg_s(&self) -> f64 {
        self.thrust_n / self.exhaust_speed_m_s()
    }
}
