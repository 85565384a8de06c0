//! The scenario schema: serde structs with documented defaults. Every table rejects unknown keys.

use serde::{Deserialize, Serialize};

/// A whole run. Defaults reproduce the paper's coverage experiment (Sec. 6, Figs 15-16).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Short name, used for run folders and in the recording.
    pub name: String,
    #[serde(default)]
    pub description: String,
    /// Master seed: obstacles, deployment and every other random stream derive from it.
    #[serde(default = "d_seed")]
    pub seed: u64,
    /// Number of lockstep steps (one step = one planner iteration of the paper's Table 1).
    #[serde(default = "d_steps")]
    pub steps: u64,
    /// Number of landers, ids 0..landers.
    #[serde(default = "d_landers")]
    pub landers: u16,
    /// Frame of every position in this file and on the wire. Only `map` (REP-105) for now.
    #[serde(default = "d_frame")]
    pub frame: String,
    /// Length unit of this file. Only `m`.
    #[serde(default = "d_units")]
    pub units: String,
    #[serde(default)]
    pub dynamics: Dynamics,
    /// The ground rigid-body landers live on (ignored by the planar model).
    #[serde(default)]
    pub terrain: TerrainSpec,
    /// The rigid-body lander: body, wheels, thruster (ignored by the planar model).
    #[serde(default)]
    pub lander: LanderSpec,
    /// How a rigid-body lander's spikes and hull meet the ground (ignored by the planar model).
    #[serde(default)]
    pub contact: ContactSpec,
    /// The lander's onboard control: attitude PD and manoeuvres (ignored by the planar model).
    #[serde(default)]
    pub control: ControlSpec,
    #[serde(default)]
    pub radio: Radio,
    #[serde(default)]
    pub sensing: Sensing,
    #[serde(default)]
    pub planner: Planner,
    #[serde(default)]
    pub area: AreaSpec,
    #[serde(default)]
    pub obstacles: Obstacles,
    #[serde(default)]
    pub deploy: Deploy,
    #[serde(default)]
    pub mission: MissionSpec,
    #[serde(default)]
    pub lockstep: Lockstep,
    #[serde(default)]
    pub telemetry: Telemetry,
    #[serde(default)]
    pub metrics: Metrics,
    /// Injected failures (the paper kills 10 % of the landers in every evaluation).
    #[serde(default)]
    pub faults: Faults,
    /// The mothership's station and mission phases around an impact.
    #[serde(default)]
    pub mothership: MothershipSpec,
    /// The landers' science instruments and data radio (impact runs).
    #[serde(default)]
    pub instruments: Instruments,
    /// The artificial impact the swarm watches (rigid-body model only; none when absent).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub impact: Option<ImpactSpec>,
}

/// Which dynamics model the world integrates.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Model {
    /// The paper's eq (12): point masses in the plane, `m r'' + mu r' = F`.
    Planar,
    /// 6-DOF landers with spikes, reaction wheels and a thruster on the `[terrain]`; the
    /// planner's output becomes hops. One step is one control tick.
    RigidBody,
}

/// Dynamics of the landers.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Dynamics {
    pub model: Model,
    /// Duration of one step, seconds.
    pub dt_s: f64,
    /// Lander mass m in eq (12), kg.
    pub mass_kg: f64,
    /// Damping mu in eq (12), N s / m.
    pub damping_n_s_per_m: f64,
    /// Radius of a lander's footprint for collisions, m (a 1U lander: 0.1 m cube).
    pub lander_radius_m: f64,
    /// Rigid body: physics substeps per step (the step is the control tick).
    pub substeps: u32,
}

impl Default for Dynamics {
    fn default() -> Self {
        Dynamics {
            model: Model::Planar,
            dt_s: 1.0,
            mass_kg: 1.0,
            damping_n_s_per_m: 2.0,
            lander_radius_m: 0.1,
            substeps: 20,
        }
    }
}

/// Which ground the rigid-body landers stand on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TerrainKind {
    /// A built-in two-lobed body with Castalia's extents and volume (needs no file).
    TwoLobed,
    /// The Hudson & Ostro (1994) radar shape model of 4769 Castalia, from `shape_file`.
    Castalia,
    /// A plate with uniform gravity `gravity_m_s2`, for the paper's mobility studies.
    Flat,
}

/// The terrain of a rigid-body run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TerrainSpec {
    pub kind: TerrainKind,
    /// `castalia`: the OBJ shape model. A relative path is relative to the scenario file's
    /// folder (the launcher's resolved copy holds the absolute path).
    pub shape_file: String,
    /// Length unit of `shape_file`: `km` or `m`.
    pub shape_units: String,
    /// Bulk density of the body, kg/m^3 (the paper assumes 2.1 g/cm^3 for Castalia).
    pub density_kg_m3: f64,
    /// Rotation period about the maximum-moment axis, hours (0 = not rotating).
    pub spin_period_h: f64,
    /// `flat`: magnitude of the uniform gravity, m/s^2 (the paper's test value 1e-3).
    pub gravity_m_s2: f64,
    /// Where the `map` frame sits: the surface point along this direction from the body's
    /// centroid (ignored by `flat`, whose map is the plate).
    pub site_direction: [f64; 3],
    /// Use the fast gravity field (built once, cached on disk) instead of the exact one.
    pub fast_gravity: bool,
    /// Reserved, not used yet: the terrain's boulders are the layout's obstacle discs. Kept
    /// (and range-checked) so that scenario files and recordings that set them stay valid.
    pub boulders: u32,
    /// Reserved with [`TerrainSpec::boulders`].
    pub boulder_radius_min_m: f64,
    /// Reserved with [`TerrainSpec::boulders`].
    pub boulder_radius_max_m: f64,
}

impl Default for TerrainSpec {
    fn default() -> Self {
        TerrainSpec {
            kind: TerrainKind::TwoLobed,
            shape_file: String::new(),
            shape_units: "km".to_string(),
            density_kg_m3: 2100.0,
            spin_period_h: 4.07,
            gravity_m_s2: 1e-3,
            site_direction: [1.0, 0.0, 0.0],
            fast_gravity: true,
            boulders: 0,
            boulder_radius_min_m: 0.3,
            boulder_radius_max_m: 1.0,
        }
    }
}

/// The 1U rigid-body lander (defaults from Kalita et al. 2017, Secs. 4, 5.1 and 5.2).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LanderSpec {
    /// Total mass at launch including propellant, kg.
    pub mass_kg: f64,
    /// Propellant on board at the start, kg.
    pub propellant_kg: f64,
    /// Edge of the cube, m.
    pub side_m: f64,
    /// Length of each corner spike, m.
    pub spike_length_m: f64,
    pub wheel_mass_kg: f64,
    pub wheel_radius_m: f64,
    /// Largest motor torque of a wheel, N m (the paper's "10 mN").
    pub wheel_max_torque_n_m: f64,
    /// Wheel speed limit relative to the body, rpm.
    pub wheel_max_speed_rpm: f64,
    /// Brake torque of a wheel, N m.
    pub wheel_brake_torque_n_m: f64,
    /// Thrust along body +z, N.
    pub thrust_n: f64,
    /// Specific impulse, s.
    pub isp_s: f64,
}

/// The normal force law at a contact point (`docs/model.md` Sec. 2.3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactModel {
    /// Regolith that yields under the tip: elastic up to `yield_force_n`, then flowing with the
    /// slope `hardening_n_per_m`, unloading elastically from the dent it keeps; the damper on top.
    Regolith,
    /// The paper's linear spring-damper (Sec. 5.2): elastic ground, the damper alone dissipates.
    /// `yield_force_n` and `hardening_n_per_m` are neither used nor checked.
    SpringDamper,
}

/// Contact between a rigid-body lander (spike tips, hull points) and the ground, per point.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ContactSpec {
    pub model: ContactModel,
    /// Elastic normal stiffness of the ground at a point, N/m.
    pub stiffness_n_per_m: f64,
    /// Normal damper at a point, N s/m.
    pub damping_n_s_per_m: f64,
    /// Coulomb friction coefficient.
    pub friction_mu: f64,
    /// `regolith`: the force at which the ground under a tip starts to flow, N.
    pub yield_force_n: f64,
    /// `regolith`: the force's slope once the ground flows, N/m (at most `stiffness_n_per_m`).
    pub hardening_n_per_m: f64,
    /// Rigid-body landers' bodies collide with each other (elastic: the stiffness, damper and
    /// friction above without the regolith's yield).
    pub between_landers: bool,
}

impl Default for ContactSpec {
    fn default() -> Self {
        use hopswarm_lander::contact as c;
        ContactSpec {
            model: ContactModel::Regolith,
            stiffness_n_per_m: c::STIFFNESS_N_PER_M,
            damping_n_s_per_m: c::DAMPING_N_S_PER_M,
            friction_mu: c::FRICTION_MU,
            yield_force_n: c::YIELD_FORCE_N,
            hardening_n_per_m: c::HARDENING_N_PER_M,
            between_landers: true,
        }
    }
}

impl LanderSpec {
    /// The cube body's moment of inertia about its centre, `m a^2 / 6`, kg m^2 (a uniform cube of
    /// the whole mass: 1.667e-3 for 1 kg, 10 cm).
    pub fn body_inertia_kg_m2(&self) -> f64 {
        hopswarm_lander::cube_inertia_kg_m2(self.mass_kg, self.side_m)
    }

    /// A wheel's axial moment of inertia as a solid disc, `m r^2 / 2`, kg m^2 (9.245e-5 for
    /// 100 g, 4.3 cm).
    pub fn wheel_inertia_kg_m2(&self) -> f64 {
        hopswarm_lander::disc_inertia_kg_m2(self.wheel_mass_kg, self.wheel_radius_m)
    }

    /// The wheel speed limit relative to the body, rad/s.
    pub fn wheel_max_speed_rad_s(&self) -> f64 {
        hopswarm_units::rad_s_of_rpm(self.wheel_max_speed_rpm)
    }

    /// The tumbling pivot's distance from the centre, m: the edge between two bottom spike tips,
    /// which sit on the corner diagonals at `a/2 + s/sqrt 3` per axis from the centre.
    pub fn pivot_m(&self) -> f64 {
        hopswarm_lander::pivot_m(self.side_m, self.spike_length_m)
    }
}

impl Default for LanderSpec {
    fn default() -> Self {
        LanderSpec {
            mass_kg: 1.0,
            propellant_kg: 0.05,
            side_m: 0.1,
            spike_length_m: 0.1,
            wheel_mass_kg: 0.1,
            wheel_radius_m: 0.043,
            wheel_max_torque_n_m: 0.01,
            wheel_max_speed_rpm: 6000.0,
            wheel_brake_torque_n_m: 0.03,
            thrust_n: 0.0445,
            isp_s: 370.0,
        }
    }
}

/// How a rigid-body lander moves when its planner asks it to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Mobility {
    /// Thruster hops (orient on the spikes, burn, coast, settle).
    Thruster,
    /// Reaction-wheel hops (spin a wheel up, brake it: eqs 5-7) for requests of at least
    /// `control.tumble_below_m`, tumbles onto the next face (eq 3) for shorter ones. No
    /// propellant; the hop goes along the body axis nearest the request.
    Wheels,
}

/// How a rigid-body lander aims its thruster hops.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HopAim {
    /// Through the onboard model of the body in its rotating frame (gravity varying along the
    /// path, centrifugal and Coriolis terms, the shape model's surface), by a shooting method,
    /// the burn trimmed at ignition for how the lander moved while it turned on its spikes.
    Rotating,
    /// In the uniform local field over the tangent plane (paper Sec. 5.1), as planned.
    Uniform,
}

/// Onboard control of a rigid-body lander.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControlSpec {
    /// PD attitude gains, eq (1) with the corrected sign: N m / rad and N m s / rad.
    pub kp_n_m_per_rad: f64,
    pub kd_n_m_s_per_rad: f64,
    /// Launch elevation of a thruster hop above the local horizontal, degrees.
    pub hop_elevation_deg: f64,
    /// Launch speed cap as a fraction of the local escape speed.
    pub escape_fraction: f64,
    /// Metres of hop per newton of the planner's virtual force (the longest hop is
    /// `planner.max_force_n` times this).
    pub hop_m_per_n: f64,
    /// Thruster hops or reaction-wheel hops and tumbles.
    pub mobility: Mobility,
    /// `wheels`: requests shorter than this tumble instead of hopping, m.
    pub tumble_below_m: f64,
    /// How thruster hops are aimed.
    pub hop_aim: HopAim,
    /// Scripted thruster hops, flown instead of the planner's decision (e.g. the paper's hop).
    pub script: Vec<ScriptedHop>,
}

/// A hop a lander flies as soon as it is idle on the ground at or after `step`, with its
/// `control.mobility` (a wheel hop or tumble ignores the elevation).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScriptedHop {
    pub lander: u16,
    pub step: u64,
    /// Displacement on the map plane, m.
    pub displacement_m: [f64; 2],
    /// Launch elevation above the local horizontal, degrees.
    pub elevation_deg: f64,
}

impl Default for ControlSpec {
    fn default() -> Self {
        ControlSpec {
            kp_n_m_per_rad: 0.02,
            kd_n_m_s_per_rad: 0.01,
            hop_elevation_deg: 45.0,
            escape_fraction: 0.3,
            hop_m_per_n: 2.0,
            mobility: Mobility::Thruster,
            tumble_below_m: 0.5,
            hop_aim: HopAim::Rotating,
            script: Vec::new(),
        }
    }
}

/// The world's radio channel model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Radio {
    /// Communication range R_c, m.
    pub comm_range_m: f64,
}

impl Default for Radio {
    fn default() -> Self {
        Radio { comm_range_m: 5.0 }
    }
}

/// Sensing: the coverage footprint and the rangefinder.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Sensing {
    /// Sensor range R_s, m: the radius of the coverage disc and the rangefinder's reach.
    pub sensing_range_m: f64,
}

impl Default for Sensing {
    fn default() -> Self {
        Sensing { sensing_range_m: 2.5 }
    }
}

/// The virtual-force planner (paper eqs 8-11, range-limited to R_c; eq 9 attracts critical
/// neighbours only, after Poduri & Sukhatme 2004, ICRA).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Planner {
    /// Required degree D: landers with at most D neighbours attract them (critical neighbours).
    pub degree: u16,
    /// C_cov in eq (8): repulsion between neighbours heard, N m.
    pub c_cov: f64,
    /// C_com in eq (9): spring attraction to critical neighbours, N / m.
    pub c_com: f64,
    /// C_obs in eq (10): repulsion from obstacles and walls seen by the rangefinder, N m.
    pub c_obs: f64,
    /// Repulsion from the impact site in a ring mission, N: a constant push away from the site
    /// while the lander is within the safe radius plus `site_margin_m`, none beyond.
    pub c_site: f64,
    /// Margin beyond the safe radius within which the site still repels, m.
    pub site_margin_m: f64,
    /// Saturation of the planner's net force, N.
    pub max_force_n: f64,
    /// Deadband: a net force below this moves nothing (a hop has a minimum size), N.
    pub min_force_n: f64,
    /// Hysteresis: a lander standing still (slower than `settle_speed_m_s`), or asked to reverse
    /// its motion, starts only for a net force of at least this, N (`min_force_n` switches it off).
    pub start_force_n: f64,
    /// A neighbour within this of the radio range's edge counts, pushes and pulls only in part
    /// (a half cosine from 1 to 0 at R_c), and so does a rangefinder return near R_s, so that
    /// neighbours and walls entering or leaving range and the degree crossing D change the force
    /// smoothly, m (0: the paper's all-or-nothing law).
    pub fade_m: f64,
    /// A lander reports itself settled when its speed is below this, m/s.
    pub settle_speed_m_s: f64,
}

impl Default for Planner {
    fn default() -> Self {
        Planner {
            degree: 3,
            c_cov: 1.0,
            c_com: 0.05,
            c_obs: 1.0,
            c_site: 2.0,
            site_margin_m: 1.0,
            max_force_n: 0.5,
            min_force_n: 0.05,
            start_force_n: 0.08,
            fade_m: 1.0,
            settle_speed_m_s: 0.01,
        }
    }
}

/// The target area: an axis-aligned rectangle whose edges are walls.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AreaSpec {
    pub min_m: [f64; 2],
    pub max_m: [f64; 2],
}

impl Default for AreaSpec {
    fn default() -> Self {
        AreaSpec { min_m: [-15.0, -15.0], max_m: [15.0, 15.0] }
    }
}

/// Seeded random obstacles: discs of random radius at random positions inside the area.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Obstacles {
    pub count: u32,
    pub radius_min_m: f64,
    pub radius_max_m: f64,
}

impl Default for Obstacles {
    fn default() -> Self {
        Obstacles { count: 8, radius_min_m: 0.3, radius_max_m: 1.0 }
    }
}

/// The region landers are deployed in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DeployShape {
    /// The rectangle `min_m`..`max_m`.
    Square,
    /// The annulus `radius_min_m`..`radius_max_m` around `center_m` (uniform in area), e.g. a
    /// ring around an impact site.
    Annulus,
    /// Exactly at `points_m`, lander i at the i-th point (no draw).
    Points,
}

/// Where landers start: uniformly at random in a square (or an annulus), clear of obstacles and
/// of each other; or at given points.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Deploy {
    pub shape: DeployShape,
    /// `square`: the corners, m.
    pub min_m: [f64; 2],
    pub max_m: [f64; 2],
    /// `annulus`: centre and radii, m.
    pub center_m: [f64; 2],
    pub radius_min_m: f64,
    pub radius_max_m: f64,
    /// `points`: one position per lander, m.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub points_m: Vec<[f64; 2]>,
    /// Minimum distance between two landers at deployment, m.
    pub min_separation_m: f64,
}

impl Default for Deploy {
    fn default() -> Self {
        Deploy {
            shape: DeployShape::Square,
            min_m: [-5.0, -5.0],
            max_m: [5.0, 5.0],
            center_m: [0.0, 0.0],
            radius_min_m: 0.0,
            radius_max_m: 5.0,
            points_m: Vec::new(),
            min_separation_m: 0.5,
        }
    }
}

/// How the mothership moves in the inertial frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MothershipOrbit {
    /// Station-keeping at a fixed inertial point.
    Station,
    /// A circular Keplerian orbit about the body's centre through the station point.
    Circular,
}

/// The mothership: station-keeping at a fixed point of the inertial frame (the frame the
/// terrain frame coincides with at t = 0) or on a circular Keplerian orbit through it, seen
/// from the rotating body, and its mission phases (impact runs).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MothershipSpec {
    pub orbit: MothershipOrbit,
    /// `circular`: the orbit plane's tilt about the centre-to-station line from the plane that
    /// contains the spin axis' perpendicular (0: prograde, equatorial-most), deg.
    pub inclination_deg: f64,
    /// Where it is at t = 0, seen from the impact site (or the map origin): range, azimuth
    /// (from map east, counter-clockwise) and elevation above the local horizon.
    pub station_range_m: f64,
    pub station_azimuth_deg: f64,
    pub station_elevation_deg: f64,
    /// A lander links to it only above this elevation over its horizon, with a clear line of sight.
    pub elevation_mask_deg: f64,
    /// The landers hold still and watch (the observe phase) from this long before the impact, s.
    pub observe_lead_s: f64,
    /// The observe phase lasts this long after the impact; downlink follows, s.
    pub observe_s: f64,
}

impl Default for MothershipSpec {
    fn default() -> Self {
        MothershipSpec {
            orbit: MothershipOrbit::Station,
            inclination_deg: 0.0,
            station_range_m: 5000.0,
            station_azimuth_deg: 0.0,
            station_elevation_deg: 60.0,
            elevation_mask_deg: 10.0,
            observe_lead_s: 5.0,
            observe_s: 240.0,
        }
    }
}

/// The landers' science instruments: a stereo camera on a pan mount pointed at the watched
/// site, the IMU as seismometer, and a data radio that forwards one record per step.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Instruments {
    /// Full cone angle of the camera's field of view, deg.
    pub camera_fov_deg: f64,
    /// Farthest ejecta the camera resolves, m.
    pub camera_range_m: f64,
    /// Boresight elevation above the local horizontal, deg.
    pub camera_elevation_deg: f64,
    /// A frame every this many steps.
    pub camera_every: u64,
    /// Size of one stereo frame pair with ejecta in view, bytes.
    pub camera_frame_bytes: u32,
    /// The seismometer triggers when the specific force departs from its running mean by more
    /// than this, m/s^2.
    pub seismic_trigger_m_s2: f64,
    /// Bytes per seismometer sample (one per step while triggered).
    pub seismic_sample_bytes: u32,
    /// Viewing sectors around the impact site for the records' provenance.
    pub sectors: u8,
}

impl Default for Instruments {
    fn default() -> Self {
        Instruments {
            camera_fov_deg: 60.0,
            camera_range_m: 150.0,
            camera_elevation_deg: 15.0,
            camera_every: 10,
            camera_frame_bytes: 131_072,
            seismic_trigger_m_s2: 1e-5,
            seismic_sample_bytes: 24,
            sectors: 8,
        }
    }
}

/// The artificial impact (not modelled in Kalita et al. 2017). Defaults: Hayabusa2's Small
/// Carry-on Impactor (2 kg of copper at 2 km/s into regolith of 1190 kg/m^3, Arakawa et al. 2020).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ImpactSpec {
    /// Sim time of the impact, s (the impact happens at the start of step round(time_s / dt_s)).
    pub time_s: f64,
    /// Where the impactor strikes, map frame, m: the surface point below this chart point.
    pub site_m: [f64; 2],
    pub mass_kg: f64,
    pub speed_m_s: f64,
    pub impactor_density_kg_m3: f64,
    /// The impactor's direction of travel in the map frame (normalised; `[0, 0, -1]` straight
    /// down). The crater scales with the speed's component along the surface normal.
    pub direction: [f64; 3],
    /// Target material of Housen & Holsapple (2011) Table 3 (`hopswarm crater --help` lists them).
    pub material: String,
    /// Bulk density of the target regolith, kg/m^3.
    pub target_density_kg_m3: f64,
    /// Crater depth over diameter (the bowl cut into the terrain).
    pub depth_to_diameter: f64,
    /// Ejecta tracer particles (each carries an equal share of the launched mass).
    pub tracers: u32,
    /// Ejecta launch elevation above the local horizontal, deg, and its seeded scatter: each
    /// tracer's elevation is drawn uniformly within +- the scatter.
    pub ejecta_angle_deg: f64,
    pub ejecta_angle_scatter_deg: f64,
    /// Seismic shaking: the apparent seismic efficiency eta_s (fraction of the kinetic energy
    /// radiated as seismic waves), attenuation Q, P-wave speed and dominant frequency. The
    /// efficiency is a number or a name: `"sci_fit"` (the default: fitted to SCI's shaking with
    /// this table's Q, v_p and f) or a published value (`hopswarm seismic` lists them).
    pub seismic_efficiency: SeismicEfficiency,
    pub seismic_q: f64,
    pub p_wave_speed_m_s: f64,
    pub seismic_frequency_hz: f64,
    /// `/impact/ejecta` (the in-flight tracers as a point cloud) every this many steps.
    pub ejecta_every: u64,
    /// The sizes of the ejecta particles each tracer's parcel holds: the number larger than `d`
    /// grows as `d^-index` between the smallest and the largest diameter, m (the largest may be
    /// `inf` when the index is above 3). Defaults: Ryugu's boulders' cumulative index 2.65
    /// (Michikami & Hagermann 2021), 1 mm to 0.5 m (Wada et al. 2021's SCI ejecta).
    pub ejecta_size_index: f64,
    pub ejecta_size_min_m: f64,
    pub ejecta_size_max_m: f64,
    /// A landed tracer spreads its mass over a disc of this fraction of its landing range from
    /// the site (the range taken as at least one crater radius) when it is laid on the landers
    /// around it.
    pub fluence_kernel_fraction: f64,
    /// Damage by the ejecta that come down on a lander (assumptions of this project, no
    /// published thresholds for a 1 kg lander): its camera is obscured when the dust on the lens
    /// lets less than this share of the light through ...
    pub damage_camera_transmission: f64,
    /// ... its radio is damaged at this momentum per area facing the flow, N s/m^2 ...
    pub damage_radio_n_s_m2: f64,
    /// ... and it is destroyed at this one.
    pub damage_destroy_n_s_m2: f64,
}

/// `impact.seismic_efficiency`: a number in (0, 1], or the name of the SCI fit or of a published
/// value (`hopswarm_materials::seismic_efficiency_names`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged, expecting = "a number 0 < x <= 1, or one of sci_fit, richardson2005, daubar2018, wojcicka2020")]
pub enum SeismicEfficiency {
    Value(f64),
    Named(String),
}

impl ImpactSpec {
    /// The step the impact happens at the start of: `round(time_s / dt_s)`.
    pub fn step(&self, dt_s: f64) -> u64 {
        (self.time_s / dt_s).round() as u64
    }
}

impl Default for ImpactSpec {
    fn default() -> Self {
        ImpactSpec {
            time_s: 10.0,
            site_m: [0.0, 0.0],
            mass_kg: 2.0,
            speed_m_s: 2000.0,
            impactor_density_kg_m3: 8960.0,
            direction: [0.0, 0.0, -1.0],
            material: "sand".to_string(),
            target_density_kg_m3: 1190.0,
            depth_to_diameter: 0.2,
            tracers: 2000,
            ejecta_angle_deg: 45.0,
            ejecta_angle_scatter_deg: 5.0,
            seismic_efficiency: SeismicEfficiency::Named(hopswarm_materials::SCI_FIT.to_string()),
            seismic_q: 2000.0,
            p_wave_speed_m_s: 150.0,
            seismic_frequency_hz: 10.0,
            ejecta_every: 10,
            ejecta_size_index: 2.65,
            ejecta_size_min_m: 1e-3,
            ejecta_size_max_m: 0.5,
            fluence_kernel_fraction: 0.2,
            damage_camera_transmission: 0.1,
            damage_radio_n_s_m2: 10.0,
            damage_destroy_n_s_m2: 100.0,
        }
    }
}

/// What the mothership asks of the swarm.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MissionKind {
    /// Cover the target area (Figs 15-16).
    Coverage,
    /// Ring an impact site at a safe radius (Fig 17).
    Ring,
}

/// The mission the mothership issues.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MissionSpec {
    pub kind: MissionKind,
    /// Step at which the mothership issues the mission.
    pub issue_step: u64,
    /// Impact site (ring missions), m.
    pub site_m: [f64; 2],
    /// No lander may end closer than this to the site (ring missions), m.
    pub safe_radius_m: f64,
}

impl Default for MissionSpec {
    fn default() -> Self {
        MissionSpec { kind: MissionKind::Coverage, issue_step: 0, site_m: [3.0, -1.0], safe_radius_m: 6.0 }
    }
}

/// The lockstep barrier between the world and the other nodes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Lockstep {
    /// How long the world waits for a step's answers before marking the missing ones
    /// unresponsive for that step, ms.
    pub timeout_ms: u64,
    /// After this many consecutive missed steps a lander is counted lost and no longer waited for.
    pub lost_after_missed: u32,
    /// How long the world waits for every node to be matched before step 0, s.
    pub discovery_timeout_s: u64,
    /// A lander or mothership that hears no tick for this long after its first exits, s.
    pub idle_timeout_s: u64,
}

impl Default for Lockstep {
    fn default() -> Self {
        Lockstep { timeout_ms: 2000, lost_after_missed: 3, discovery_timeout_s: 120, idle_timeout_s: 30 }
    }
}

/// How often the world publishes the views for people and tools.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Telemetry {
    /// `/lander_NNN/odom` every this many steps.
    pub odom_every: u64,
    /// `/swarm/markers` every this many steps.
    pub markers_every: u64,
    /// `/diagnostics` every this many steps.
    pub diagnostics_every: u64,
}

impl Default for Telemetry {
    fn default() -> Self {
        Telemetry { odom_every: 1, markers_every: 10, diagnostics_every: 10 }
    }
}

/// Ground-truth metrics settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Metrics {
    /// Scanlines over the area's height for the coverage integral (exact along each line).
    pub coverage_rows: u32,
    /// A lander counts as settled in the ground truth when it moved (path length) less than this
    /// over the last `settle_window_steps` steps, m.
    pub settle_displacement_m: f64,
    /// The steps over which `settle_displacement_m` is measured (0: as recordings made before the
    /// window counted, one step's displacement in the planar model and the sleep's "at rest" in the
    /// rigid-body model).
    pub settle_window_steps: u32,
}

impl Default for Metrics {
    fn default() -> Self {
        Metrics { coverage_rows: 1000, settle_displacement_m: 0.01, settle_window_steps: 10 }
    }
}

/// Injected failures, the same in the in-process twin and the distributed run.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Faults {
    /// Fraction of the landers that fail at `kill_step` (rounded to the nearest count, halves
    /// up), chosen at random from the seed's `Faults` stream: they stop answering (the lander
    /// process exits), and the world counts them lost after `lockstep.lost_after_missed` steps.
    pub kill_fraction: f64,
    /// The step at which those landers fail.
    pub kill_step: u64,
    /// Named faults of single landers (`[[faults.events]]`), applied by the world (hardware)
    /// or by the lander itself (`kill`), identically in the twin and the distributed run.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub events: Vec<FaultEvent>,
    /// Faults of the network between hosts (`[[faults.network]]`), for a swarm spread over test
    /// hosts: `hopswarm netfaults` applies them to `launch_scripts/testnet.sh` hosts when the
    /// world's `/clock` reaches their step. They act on the DDS traffic between processes, not on
    /// the simulated radio, so the in-process twin and the outcome of a run whose messages all
    /// arrive within `lockstep.timeout_ms` do not depend on them.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub network: Vec<NetworkFault>,
}

/// One fault of a test host's network link, from `step` on, for `seconds` of wall-clock time.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NetworkFault {
    pub kind: NetworkFaultKind,
    /// The test host whose link fails (`testnet.sh` host number, 0..=199).
    pub host: u8,
    /// The world's step at which it starts.
    pub step: u64,
    /// How long it lasts, s of wall-clock time (a network fault is not in simulated time: the
    /// lockstep slows down while it lasts); 0 (the default) for the rest of the run.
    #[serde(default)]
    pub seconds: f64,
    /// `loss` only: the share of the packets the host receives that are dropped, 1..=100 %.
    #[serde(default)]
    pub percent: u8,
    /// `delay` only: how long each packet the host sends waits, 1..=10000 ms.
    #[serde(default)]
    pub ms: u32,
    /// `delay` only: the wait is uniform in `ms` +- `jitter_ms` (0..=`ms`), order kept.
    #[serde(default)]
    pub jitter_ms: u32,
}

/// What fails on a host's link.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NetworkFaultKind {
    /// The link is down: the host is cut off (a partition).
    Partition,
    /// Random loss of the packets the host receives.
    Loss,
    /// Added delay (and jitter) of the packets the host sends; needs emulated links
    /// (`testnet.sh up N --emulated`) on kernels without netem.
    Delay,
}

impl NetworkFaultKind {
    pub fn as_str(self) -> &'static str {
        match self {
            NetworkFaultKind::Partition => "partition",
            NetworkFaultKind::Loss => "loss",
            NetworkFaultKind::Delay => "delay",
        }
    }
}

/// One lander's fault from `step` on.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FaultEvent {
    pub kind: FaultKind,
    /// The lander's id.
    pub lander: u16,
    /// The first step the fault acts on.
    pub step: u64,
    /// How many steps it lasts; 0 (the default) for the rest of the run. `kill` is always for
    /// the rest of the run.
    #[serde(default)]
    pub steps: u64,
    /// `wheel` only: the failed wheel, 0, 1 or 2 (body x, y, z).
    #[serde(default)]
    pub axis: u8,
}

/// What fails.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FaultKind {
    /// The radio: the lander's beacons, reports and data go nowhere and it hears nothing.
    Radio,
    /// The thruster is stuck shut: the planar model's commanded force and the rigid-body
    /// model's thrust have no effect.
    Thruster,
    /// One reaction wheel (`axis`) gives no torque (rigid-body model).
    Wheel,
    /// The camera gives no frames (impact runs: dust on its lens).
    Camera,
    /// The lander stops for good: it gives no answer from `step` on (its process exits), and
    /// the world counts it lost after `lockstep.lost_after_missed` steps.
    Kill,
}

impl FaultKind {
    pub fn as_str(self) -> &'static str {
        match self {
            FaultKind::Radio => "radio",
            FaultKind::Thruster => "thruster",
            FaultKind::Wheel => "wheel",
            FaultKind::Camera => "camera",
            FaultKind::Kill => "kill",
        }
    }
}

impl FaultEvent {
    /// Whether the fault acts at `step`.
    pub fn active_at(&self, step: u64) -> bool {
        step >= self.step && (self.steps == 0 || self.kind == FaultKind::Kill || step < self.step + self.steps)
    }
}

fn d_seed() -> u64 {
    1
}
fn d_steps() -> u64 {
    200
}
fn d_landers() -> u16 {
    40
}
fn d_frame() -> String {
    "map".to_string()
}
fn d_units() -> String {
    "m".to_string()
}
