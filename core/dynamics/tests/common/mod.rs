//! Shared helpers for the validation tests (flat terrain, paper geometry).
#![allow(dead_code)]

use hopswarm_dynamics::{step, Actuation, LanderParams, LanderState, StepReport, CONTACT_POINT_COUNT};
use hopswarm_terrain::{FlatTerrain, Terrain};
use nalgebra::{Point3, UnitQuaternion, Vector3};

/// Step used by the validation tests: 10 ms steps of ten 1 ms substeps.
pub const DT_S: f64 = 0.01;
pub const SUBSTEPS: u32 = 10;

/// Lowest contact point's height above the plate for a given attitude with the centre of mass at the origin.
pub fn lowest_point_z(params: &LanderParams, q: &UnitQuaternion<f64>) -> f64 {
    (0..CONTACT_POINT_COUNT)
        .map(|i| q.transform_vector(&params.contact_point_body_m(i)).z)
        .fold(f64::INFINITY, f64::min)
}

/// A lander turned by `tilt_rad` about the terrain y axis (body +z tilts towards +x), its lowest
/// point just touching the plate (zero penetration), still, awake.
pub fn tilted_on_plate(params: &LanderParams, tilt_rad: f64) -> LanderState {
    let q = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), tilt_rad);
    let z = -lowest_point_z(params, &q);
    LanderState::new(params, Point3::new(0.0, 0.0, z), q)
}

/// Angle between body +z and the terrain's +z, rad.
pub fn tilt_rad(state: &LanderState) -> f64 {
    let z = state.terrain_from_body.transform_vector(&Vector3::z());
    z.z.clamp(-1.0, 1.0).acos()
}

/// Steps until `done(state, report, t)` or `max_s`; returns the elapsed time.
pub fn run(
    state: &mut LanderState,
    params: &LanderParams,
    terrain: &dyn Terrain,
    max_s: f64,
    mut act: impl FnMut(&LanderState, f64) -> Actuation,
    mut done: impl FnMut(&LanderState, &StepReport, f64) -> bool,
) -> f64 {
    let mut t = 0.0;
    while t < max_s {
        let a = act(state, t);
        let r = step(state, params, &a, terrain, DT_S, SUBSTEPS);
        t += DT_S;
        if done(state, &r, t) {
            break;
        }
    }
    t
}

pub fn flat(g: f64) -> FlatTerrain {
    FlatTerrain::new(g)
}
