//! The world's side of the `simulation_interfaces` services (ros-simulation/simulation_interfaces
//! 2.1.0, the ROS 2 standard simulators serve), over wire messages, with no I/O: whether the
//! world may take its next step, and the answer to every call.
//!
//! The world node feeds each call here between two steps (never during one), so a call sees the
//! state of a whole step and cannot change what a step computes; nothing here is recorded.
//! Pausing, stepping and resuming only decide *when* the next step starts: a run driven by these
//! calls writes the same messages as the same run played straight.
//!
//! Entities: `lander_NNN` (every lander of the scenario, lost or not), `mothership` (runs with an
//! `[impact]`, where it has a position), `asteroid` (the rigid-body model's terrain, static in
//! `map`). States are ground truth in `map` (the site's body-fixed chart, as on `/tf`): pose,
//! velocity relative to the terrain and body rates in `map` axes, and the mean acceleration over
//! the last step (velocity change over the step length; zero before the first).

use crate::names;
use hopswarm_msgs::builtin_interfaces::Time;
use hopswarm_msgs::geometry_msgs::{Accel, Point, Pose, Quaternion, Twist, Vector3};
use hopswarm_msgs::simulation_interfaces::{
    Bounds, EntityCategory, EntityFilters, EntityState, GetEntitiesResponse, GetEntitiesStatesResponse,
    GetEntityStateResponse, GetSimulationStateResponse, GetSimulatorFeaturesResponse, Result as SimResult,
    SetEntityStateRequest, SetEntityStateResponse, SetSimulationStateResponse, SimulationState, SimulatorFeatures,
    StepSimulationResponse,
};
use hopswarm_msgs::std_msgs::Header;
use hopswarm_proto::LanderId;
use hopswarm_world::World;
use nalgebra::{Point3, UnitQuaternion, Vector3 as V3};

/// Whether the world steps on its own.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Run {
    Playing,
    Paused,
}

/// The name of the terrain entity.
pub const ASTEROID: &str = "asteroid";
/// The name of the mothership entity.
pub const MOTHERSHIP: &str = "mothership";

/// The world's run state as the services see and set it.
#[derive(Debug, Clone)]
pub struct SimControl {
    run: Run,
    /// Steps left of the `StepSimulation` being served.
    stepping: u64,
    /// `SetSimulationState(STATE_QUITTING)` was accepted: the run ends before its next step.
    quitting: bool,
    /// Every lander's velocity and rates (`map` axes) after the last step and after the one
    /// before it, for the mean acceleration over the last step.
    kinematics: [Vec<[V3<f64>; 2]>; 2],
}

/// What the world does with a `StepSimulation` call.
#[derive(Debug, Clone, PartialEq)]
pub enum StepCall {
    /// Answer at once (refused, or zero steps).
    Now(StepSimulationResponse),
    /// Accepted: answered by [`SimControl::stepped`] once the steps are done.
    Later,
}

impl SimControl {
    /// Playing, or paused at step 0 (`--start-paused`).
    pub fn new(world: &World, start_paused: bool) -> SimControl {
        let now = velocities(world);
        SimControl {
            run: if start_paused { Run::Paused } else { Run::Playing },
            stepping: 0,
            quitting: false,
            kinematics: [now.clone(), now],
        }
    }

    /// Whether the world may take its next step now.
    pub fn may_step(&self) -> bool {
        !self.quitting && (self.run == Run::Playing || self.stepping > 0)
    }

    /// Whether a `SetSimulationState(STATE_QUITTING)` ends the run.
    pub fn quitting(&self) -> bool {
        self.quitting
    }

    /// Playing or paused.
    pub fn run(&self) -> Run {
        self.run
    }

    /// A step was integrated: the answer to the `StepSimulation` it completes, if it does.
    pub fn stepped(&mut self, world: &World) -> Option<StepSimulationResponse> {
        let [_, last] = std::mem::take(&mut self.kinematics);
        self.kinematics = [last, velocities(world)];
        if self.stepping == 0 {
            return None;
        }
        self.stepping -= 1;
        (self.stepping == 0).then(|| StepSimulationResponse { result: SimResult::ok() })
    }

    /// The answer owed to a `StepSimulation` in progress when the run ends before its steps are
    /// done (a signal, a quit, a failure).
    pub fn abandon(&mut self, world: &World) -> Option<StepSimulationResponse> {
        if self.stepping == 0 {
            return None;
        }
        let left = std::mem::take(&mut self.stepping);
        Some(StepSimulationResponse {
            result: SimResult::err(
                SimResult::RESULT_OPERATION_FAILED,
                format!("the run ended at step {} with {left} of the steps asked not taken", world.step()),
            ),
        })
    }

    /// `GetSimulatorFeatures`: exactly what the calls below support.
    pub fn features() -> GetSimulatorFeaturesResponse {
        let features = [
            SimulatorFeatures::ENTITY_CATEGORIES,
            SimulatorFeatures::ENTITY_STATE_GETTING,
            SimulatorFeatures::ENTITY_STATE_SETTING,
            SimulatorFeatures::SIMULATION_STATE_GETTING,
            SimulatorFeatures::SIMULATION_STATE_SETTING,
            SimulatorFeatures::SIMULATION_STATE_PAUSE,
            SimulatorFeatures::STEP_SIMULATION_SINGLE,
            SimulatorFeatures::STEP_SIMULATION_MULTIPLE,
        ];
        GetSimulatorFeaturesResponse {
            features: SimulatorFeatures {
                features: features.iter().map(|&f| u16::from(f)).collect(),
                spawn_formats: Vec::new(),
                custom_info: format!(
                    "hopswarm {}: a lockstep swarm simulator; steps are whole lockstep steps (every lander \
                     answers each); entities lander_NNN, mothership (impact runs), asteroid (rigid-body model); \
                     states in map; bounds filters: TYPE_SPHERE (landers and the mothership as points); \
                     SetEntityState moves landers (acceleration ignored), between steps, recorded on \
                     /world/set_entity_state",
                    env!("CARGO_PKG_VERSION")
                ),
            },
        }
    }

    /// `GetSimulationState`.
    pub fn state(&self) -> GetSimulationStateResponse {
        let state = match (self.quitting, self.run) {
            (true, _) => SimulationState::STATE_QUITTING,
            (false, Run::Playing) => SimulationState::STATE_PLAYING,
            (false, Run::Paused) => SimulationState::STATE_PAUSED,
        };
        GetSimulationStateResponse { state: SimulationState { state }, result: SimResult::ok() }
    }

    /// `SetSimulationState`: play, pause or quit; stopping (a pause with a reset) is not
    /// supported.
    pub fn set_state(&mut self, world: &World, target: SimulationState) -> SetSimulationStateResponse {
        let result = match target.state {
            SimulationState::STATE_PLAYING | SimulationState::STATE_PAUSED => {
                let want = if target.state == SimulationState::STATE_PLAYING { Run::Playing } else { Run::Paused };
                if want == self.run {
                    SimResult::err(
                        SetSimulationStateResponse::ALREADY_IN_TARGET_STATE,
                        format!(
                            "already {} at step {}",
                            if want == Run::Playing { "playing" } else { "paused" },
                            world.step()
                        ),
                    )
                } else {
                    self.run = want;
                    SimResult::ok()
                }
            }
            SimulationState::STATE_QUITTING => {
                self.quitting = true;
                SimResult::ok()
            }
            SimulationState::STATE_STOPPED => SimResult::err(
                SimResult::RESULT_FEATURE_UNSUPPORTED,
                "STATE_STOPPED resets the simulation, which this world cannot do yet (no SIMULATION_RESET); \
                 pause instead",
            ),
            SimulationState::STATE_NO_WORLD | SimulationState::STATE_LOADING_WORLD => SimResult::err(
                SetSimulationStateResponse::INCORRECT_TRANSITION,
                format!("state {} is not one to set: this world has one scenario, loaded at start", target.state),
            ),
            other => SimResult::err(
                SimResult::RESULT_OPERATION_FAILED,
                format!("state {other} is not a SimulationState (allowed: 0 ..= 5)"),
            ),
        };
        SetSimulationStateResponse { result }
    }

    /// `StepSimulation`: `steps` whole lockstep steps while paused.
    pub fn step(&mut self, world: &World, steps: u64) -> StepCall {
        let refuse = |message: String| {
            StepCall::Now(StepSimulationResponse {
                result: SimResult::err(SimResult::RESULT_OPERATION_FAILED, message),
            })
        };
        let (total, done) = (world.scenario().steps, world.step());
        if self.run == Run::Playing {
            // the .srv: "Calling with simulation not paused will return RESULT_OPERATION_FAILED"
            return refuse(format!("the simulation is playing (step {done}); pause it first"));
        }
        if self.stepping > 0 {
            return refuse(format!("a StepSimulation is in progress ({} steps left)", self.stepping));
        }
        if steps > total - done {
            return refuse(format!("{steps} steps asked, {} left of the run's {total} (step {done})", total - done));
        }
        if steps == 0 {
            return StepCall::Now(StepSimulationResponse { result: SimResult::ok() });
        }
        self.stepping = steps;
        StepCall::Later
    }

    /// `GetEntities`.
    pub fn entities(world: &World, filters: &EntityFilters) -> GetEntitiesResponse {
        match select(world, filters) {
            Ok(list) => {
                GetEntitiesResponse { result: SimResult::ok(), entities: list.into_iter().map(|e| e.name()).collect() }
            }
            Err(result) => GetEntitiesResponse { result, entities: Vec::new() },
        }
    }

    /// `GetEntityState`.
    pub fn entity_state(&self, world: &World, name: &str) -> GetEntityStateResponse {
        match Entity::named(world, name) {
            Some(e) => GetEntityStateResponse { result: SimResult::ok(), state: self.state_of(world, e) },
            None => GetEntityStateResponse {
                result: SimResult::err(SimResult::RESULT_NOT_FOUND, not_found(world, name)),
                state: EntityState::default(),
            },
        }
    }

    /// `GetEntitiesStates`.
    pub fn entities_states(&self, world: &World, filters: &EntityFilters) -> GetEntitiesStatesResponse {
        match select(world, filters) {
            Ok(list) => GetEntitiesStatesResponse {
                result: SimResult::ok(),
                entities: list.iter().map(|e| e.name()).collect(),
                states: list.iter().map(|&e| self.state_of(world, e)).collect(),
            },
            Err(result) => GetEntitiesStatesResponse { result, entities: Vec::new(), states: Vec::new() },
        }
    }

    fn state_of(&self, world: &World, e: Entity) -> EntityState {
        let header = Header { stamp: Time::from_nanos(world.time_ns()), frame_id: names::MAP_FRAME.to_string() };
        match e {
            Entity::Lander(id) => {
                let i = usize::from(id);
                let (position, attitude) = lander_pose(world, i);
                let [prev, last] = [&self.kinematics[0][i], &self.kinematics[1][i]];
                let dt_s = world.scenario().dynamics.dt_s;
                let accel = |k: usize| if world.step() == 0 { V3::zeros() } else { (last[k] - prev[k]) / dt_s };
                // the twist now (a SetEntityState may have changed it since the last step)
                let [v, w] = twist_of(world, i);
                EntityState {
                    header,
                    pose: Pose { position: point(position), orientation: quaternion(&attitude) },
                    twist: Twist { linear: vector(v), angular: vector(w) },
                    acceleration: Accel { linear: vector(accel(0)), angular: vector(accel(1)) },
                }
            }
            Entity::Mothership => {
                let (p, v, a) = mothership_motion(world).unwrap_or_default();
                EntityState {
                    header,
                    pose: Pose { position: point(p.coords), orientation: Quaternion::identity() },
                    twist: Twist { linear: vector(v), angular: Vector3::default() },
                    acceleration: Accel { linear: vector(a), angular: Vector3::default() },
                }
            }
            Entity::Asteroid => {
                let pose = crate::world::tf_static(world, 0)
                    .and_then(|tf| tf.transforms.first().map(|t| t.transform))
                    .map(|t| Pose {
                        position: Point { x: t.translation.x, y: t.translation.y, z: t.translation.z },
                        orientation: t.rotation,
                    })
                    .unwrap_or_default();
                EntityState { header, pose, ..EntityState::default() }
            }
        }
    }
}

/// `SetEntityState`: move a lander between steps (its pose and its twist, each if asked; the
/// acceleration is ignored, as the standard allows). The world node records each request it
/// applies, and resim applies it again at the same time. The asteroid and the mothership do not
/// move (`RESULT_OPERATION_FAILED`); a pose that is not finite, not a unit quaternion, inside the
/// terrain or an obstacle, or off the plane of the planar model is `INVALID_POSE`.
pub fn set_entity_state(world: &mut World, q: &SetEntityStateRequest) -> SetEntityStateResponse {
    let failed = |code: u8, message: String| SetEntityStateResponse { result: SimResult::err(code, message) };
    let id = match Entity::named(world, &q.entity) {
        Some(Entity::Lander(id)) => id,
        Some(Entity::Asteroid) => {
            return failed(SimResult::RESULT_OPERATION_FAILED, "the asteroid is the terrain: it does not move".into())
        }
        Some(Entity::Mothership) => {
            return failed(
                SimResult::RESULT_OPERATION_FAILED,
                "the mothership keeps the station of the scenario's [mothership]: it is not moved".into(),
            )
        }
        None => return failed(SimResult::RESULT_NOT_FOUND, not_found(world, &q.entity)),
    };
    if !["", names::MAP_FRAME].contains(&q.state.header.frame_id.as_str()) {
        return failed(
            SimResult::RESULT_OPERATION_FAILED,
            format!("frame {:?}: states are set in map (or an empty frame)", q.state.header.frame_id),
        );
    }
    let (p, o) = (q.state.pose.position, q.state.pose.orientation);
    let (v, w) = (q.state.twist.linear, q.state.twist.angular);
    let pose = q.set_pose.then_some(([p.x, p.y, p.z], [o.x, o.y, o.z, o.w]));
    let twist = q.set_twist.then_some(([v.x, v.y, v.z], [w.x, w.y, w.z]));
    match world.set_lander_state(id, pose, twist) {
        Ok(()) => SetEntityStateResponse { result: SimResult::ok() },
        Err(e) if e.is_invalid_pose() => failed(SetEntityStateResponse::INVALID_POSE, format!("{}: {e}", q.entity)),
        Err(e) => failed(SimResult::RESULT_OPERATION_FAILED, format!("{}: {e}", q.entity)),
    }
}

/// One entity of the world.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Entity {
    Lander(LanderId),
    Mothership,
    Asteroid,
}

impl Entity {
    /// Every entity, in the order the services list them: the asteroid, the mothership, the
    /// landers by id.
    fn all(world: &World) -> Vec<Entity> {
        let mut all = Vec::with_capacity(world.lander_count() + 2);
        if world.rigid().is_some() {
            all.push(Entity::Asteroid);
        }
        if world.science().is_some() {
            all.push(Entity::Mothership);
        }
        all.extend((0..world.lander_count()).map(|i| Entity::Lander(i as LanderId)));
        all
    }

    fn named(world: &World, name: &str) -> Option<Entity> {
        Entity::all(world).into_iter().find(|e| e.name() == name)
    }

    fn name(self) -> String {
        match self {
            Entity::Lander(id) => hopswarm_proto::lander_namespace(id),
            Entity::Mothership => MOTHERSHIP.to_string(),
            Entity::Asteroid => ASTEROID.to_string(),
        }
    }

    fn category(self) -> u8 {
        match self {
            Entity::Lander(_) | Entity::Mothership => EntityCategory::CATEGORY_ROBOT,
            Entity::Asteroid => EntityCategory::CATEGORY_STATIC_OBJECT,
        }
    }

    /// Whether the entity overlaps the sphere (`map`, m): the asteroid if its surface comes
    /// within the radius of the centre, the others if their reference point is inside.
    fn in_sphere(self, world: &World, centre: V3<f64>, radius_m: f64) -> bool {
        match self {
            Entity::Lander(id) => (V3::from(lander_pose(world, usize::from(id)).0) - centre).norm() <= radius_m,
            Entity::Mothership => {
                mothership_motion(world).is_some_and(|(p, _, _)| (p.coords - centre).norm() <= radius_m)
            }
            Entity::Asteroid => world.rigid().is_some_and(|r| {
                let p = r.setup.site.from_map([centre.x, centre.y], centre.z);
                r.setup.terrain.probe(&p, radius_m).is_some_and(|s| s.distance_m <= radius_m)
            }),
        }
    }
}

fn not_found(world: &World, name: &str) -> String {
    let n = world.lander_count();
    let others = match (world.rigid().is_some(), world.science().is_some()) {
        (true, true) => ", mothership, asteroid",
        (true, false) => ", asteroid",
        (false, true) => ", mothership",
        (false, false) => "",
    };
    format!(
        "no entity named {name:?} (this run has lander_000 ..= {}{others})",
        hopswarm_proto::lander_namespace((n.max(1) - 1) as LanderId)
    )
}

/// The entities that pass every filter, or the standard's error result.
fn select(world: &World, f: &EntityFilters) -> Result<Vec<Entity>, SimResult> {
    let unsupported = |what: &str| SimResult::err(SimResult::RESULT_FEATURE_UNSUPPORTED, what.to_string());
    if !f.tags.tags.is_empty() {
        return Err(unsupported("entity tags are not supported (no ENTITY_TAGS); leave filters.tags empty"));
    }
    let sphere = match f.bounds.r#type {
        Bounds::TYPE_EMPTY => None,
        Bounds::TYPE_SPHERE => match f.bounds.points.as_slice() {
            [c, r, ..] if r.x >= 0.0 && [c.x, c.y, c.z, r.x].iter().all(|v| v.is_finite()) => {
                Some((V3::new(c.x, c.y, c.z), r.x))
            }
            _ => {
                return Err(SimResult::err(
                    SimResult::RESULT_OPERATION_FAILED,
                    "TYPE_SPHERE bounds need two points: the centre, and the radius (>= 0) in the second's x",
                ))
            }
        },
        Bounds::TYPE_BOX | Bounds::TYPE_CONVEX_HULL => {
            return Err(unsupported("only TYPE_SPHERE bounds are supported (no ENTITY_BOUNDS_BOX or _CONVEX)"))
        }
        other => {
            return Err(SimResult::err(
                SimResult::RESULT_OPERATION_FAILED,
                format!("bounds type {other} is not a Bounds type (allowed: 0 ..= 3)"),
            ))
        }
    };
    let pattern = if f.filter.is_empty() {
        None
    } else {
        Some(regex::Regex::new(&f.filter).map_err(|e| {
            SimResult::err(
                SimResult::RESULT_OPERATION_FAILED,
                format!("filters.filter {:?} is not a regular expression: {e}", f.filter),
            )
        })?)
    };
    Ok(Entity::all(world)
        .into_iter()
        .filter(|e| pattern.as_ref().is_none_or(|p| p.is_match(&e.name())))
        .filter(|e| f.categories.is_empty() || f.categories.iter().any(|c| c.category == e.category()))
        .filter(|e| sphere.is_none_or(|(c, r)| e.in_sphere(world, c, r)))
        .collect())
}

/// Lander `i`'s position and attitude (`map_from_body`) in `map`.
fn lander_pose(world: &World, i: usize) -> ([f64; 3], UnitQuaternion<f64>) {
    match world.rigid() {
        Some(r) => r.pose_map(i),
        None => {
            let b = &world.bodies()[i];
            ([b.position_m[0], b.position_m[1], 0.0], UnitQuaternion::from_euler_angles(0.0, 0.0, b.heading_rad))
        }
    }
}

/// Every lander's velocity relative to the terrain and body rates, in `map` axes (the planar
/// model has no rotational dynamics: zero rates).
fn velocities(world: &World) -> Vec<[V3<f64>; 2]> {
    (0..world.lander_count()).map(|i| twist_of(world, i)).collect()
}

/// Lander `i`'s velocity relative to the terrain and body rates, `map` axes.
fn twist_of(world: &World, i: usize) -> [V3<f64>; 2] {
    match world.rigid() {
        Some(r) => {
            let (v, w) = r.twist_map(i);
            [v, w]
        }
        None => {
            let [vx, vy] = world.bodies()[i].velocity_m_s;
            [V3::new(vx, vy, 0.0), V3::zeros()]
        }
    }
}

/// The mothership's position, velocity and acceleration in `map` now (central differences of
/// its path over one step), in runs where it has one.
fn mothership_motion(world: &World) -> Option<(Point3<f64>, V3<f64>, V3<f64>)> {
    let (s, r) = (world.science()?, world.rigid()?);
    let site = &r.setup.site;
    let at = |t_s: f64| {
        let (xy, h) = site.to_map(&s.mothership_at(t_s));
        V3::new(xy[0], xy[1], h)
    };
    let dt = world.scenario().dynamics.dt_s;
    let t = world.step() as f64 * dt; // as the world places it for a tick (`World::advance`)
    let (before, now, after) = (at(t - dt), at(t), at(t + dt));
    Some((Point3::from(now), (after - before) / (2.0 * dt), (after - 2.0 * now + before) / (dt * dt)))
}

fn point(p: impl Into<[f64; 3]>) -> Point {
    let [x, y, z] = p.into();
    Point { x, y, z }
}

fn vector(v: V3<f64>) -> Vector3 {
    Vector3 { x: v.x, y: v.y, z: v.z }
}

fn quaternion(q: &UnitQuaternion<f64>) -> Quaternion {
    Quaternion { x: q.i, y: q.j, z: q.k, w: q.w }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hopswarm_msgs::simulation_interfaces::{EntityFilters, SetSimulationStateResponse as Set, TagsFilter};
    use hopswarm_scenario::Scenario;

    fn planar(landers: u16, steps: u64) -> World {
        let text = format!("name = \"t\"\nlanders = {landers}\nsteps = {steps}\nseed = 3\n");
        World::new(&Scenario::from_toml(&text, "t.toml").unwrap(), "t.toml").unwrap()
    }

    /// Three rigid-body landers on the two-lobed body with an impact (so a mothership).
    fn rigid() -> World {
        let text = "name = \"t\"\nlanders = 3\nsteps = 20\n[dynamics]\nmodel = \"rigid_body\"\n[terrain]\n\
                    kind = \"two_lobed\"\nfast_gravity = false\nsite_direction = [1.0, 0.2, 0.1]\n[impact]\ntime_s = 1.0\n";
        let s = Scenario::from_toml(text, "t.toml").unwrap();
        hopswarm_terrain_io::load_world(&s, std::path::Path::new("t.toml")).unwrap()
    }

    fn code(r: &SimResult) -> u8 {
        r.result
    }

    fn step_code(c: StepCall) -> Option<u8> {
        match c {
            StepCall::Now(r) => Some(r.result.result),
            StepCall::Later => None,
        }
    }

    #[test]
    fn the_features_are_the_calls_served_and_nothing_else() {
        let f = SimControl::features().features;
        // the constants of simulation_interfaces/msg/SimulatorFeatures.msg (2.1.0)
        assert_eq!(f.features, vec![8, 10, 11, 24, 25, 26, 31, 32]);
        assert!(f.spawn_formats.is_empty(), "no SPAWNING");
        assert!(f.custom_info.starts_with("hopswarm "));
    }

    #[test]
    fn play_pause_step_and_quit_follow_the_standard() {
        let world = planar(2, 10);
        let mut c = SimControl::new(&world, false);
        assert_eq!(c.state().state.state, SimulationState::STATE_PLAYING);
        assert!(c.may_step());
        // StepSimulation.srv: "Calling with simulation not paused will return RESULT_OPERATION_FAILED"
        assert_eq!(step_code(c.step(&world, 1)), Some(SimResult::RESULT_OPERATION_FAILED));
        let paused = SimulationState { state: SimulationState::STATE_PAUSED };
        assert_eq!(code(&c.set_state(&world, paused).result), SimResult::RESULT_OK);
        assert_eq!(code(&c.set_state(&world, paused).result), Set::ALREADY_IN_TARGET_STATE);
        assert!(!c.may_step());
        assert_eq!(c.state().state.state, SimulationState::STATE_PAUSED);
        assert_eq!(step_code(c.step(&world, 0)), Some(SimResult::RESULT_OK), "zero steps: done at once");
        assert_eq!(step_code(c.step(&world, 11)), Some(SimResult::RESULT_OPERATION_FAILED), "10 steps left");
        assert_eq!(step_code(c.step(&world, 3)), None, "accepted");
        assert_eq!(step_code(c.step(&world, 1)), Some(SimResult::RESULT_OPERATION_FAILED), "one at a time");
        for i in 0..3 {
            assert!(c.may_step());
            let done = c.stepped(&world);
            assert_eq!(done.map(|r| r.result.result), (i == 2).then_some(SimResult::RESULT_OK), "step {i}");
        }
        assert!(!c.may_step(), "paused again");
        assert_eq!(c.abandon(&world), None);
        for (state, want) in [
            (SimulationState::STATE_STOPPED, SimResult::RESULT_FEATURE_UNSUPPORTED),
            (SimulationState::STATE_NO_WORLD, Set::INCORRECT_TRANSITION),
            (SimulationState::STATE_LOADING_WORLD, Set::INCORRECT_TRANSITION),
            (9, SimResult::RESULT_OPERATION_FAILED),
        ] {
            let r = c.set_state(&world, SimulationState { state }).result;
            assert_eq!(code(&r), want, "state {state}: {}", r.error_message);
            assert!(!r.error_message.is_empty());
        }
        assert_eq!(step_code(c.step(&world, 2)), None);
        assert!(c.stepped(&world).is_none());
        let quit = c.set_state(&world, SimulationState { state: SimulationState::STATE_QUITTING });
        assert_eq!(code(&quit.result), SimResult::RESULT_OK);
        assert!(c.quitting() && !c.may_step());
        assert_eq!(c.state().state.state, SimulationState::STATE_QUITTING);
        let left = c.abandon(&world).expect("the step call in progress is answered");
        assert_eq!(left.result.result, SimResult::RESULT_OPERATION_FAILED);
        assert!(left.result.error_message.contains("1 of the steps"), "{}", left.result.error_message);
        assert!(SimControl::new(&world, true).state().state.state == SimulationState::STATE_PAUSED);
    }

    #[test]
    fn entities_are_filtered_by_name_category_and_sphere() {
        let world = planar(12, 5);
        let names = |f: &EntityFilters| SimControl::entities(&world, f);
        let all = names(&EntityFilters::default());
        assert_eq!(code(&all.result), SimResult::RESULT_OK);
        assert_eq!(all.entities.len(), 12, "the planar model has landers only");
        assert_eq!(all.entities[0], "lander_000");
        let f = EntityFilters { filter: "^lander_01[01]$".into(), ..Default::default() };
        assert_eq!(names(&f).entities, vec!["lander_010", "lander_011"]);
        let f = EntityFilters { filter: "lander_(".into(), ..Default::default() };
        assert_eq!(code(&names(&f).result), SimResult::RESULT_OPERATION_FAILED);
        let f = EntityFilters {
            categories: vec![EntityCategory { category: EntityCategory::CATEGORY_STATIC_OBJECT }],
            ..Default::default()
        };
        assert_eq!(names(&f).entities, Vec::<String>::new());
        let f = EntityFilters { tags: TagsFilter { tags: vec!["x".into()], filter_mode: 0 }, ..Default::default() };
        assert_eq!(code(&names(&f).result), SimResult::RESULT_FEATURE_UNSUPPORTED);
        let b = world.bodies()[4].position_m;
        let sphere = |r: f64| EntityFilters {
            bounds: Bounds {
                r#type: Bounds::TYPE_SPHERE,
                points: vec![Vector3::new(b[0], b[1], 0.0), Vector3::new(r, 0.0, 0.0)],
            },
            ..Default::default()
        };
        assert_eq!(names(&sphere(1e-9)).entities, vec!["lander_004"]);
        assert_eq!(names(&sphere(1e6)).entities.len(), 12);
        assert_eq!(code(&names(&sphere(-1.0)).result), SimResult::RESULT_OPERATION_FAILED);
        let boxed = EntityFilters { bounds: Bounds { r#type: Bounds::TYPE_BOX, points: vec![] }, ..Default::default() };
        assert_eq!(code(&names(&boxed).result), SimResult::RESULT_FEATURE_UNSUPPORTED);
    }

    #[test]
    fn a_landers_state_is_its_ground_truth_with_the_last_steps_acceleration() {
        let mut world = planar(3, 5);
        let mut c = SimControl::new(&world, true);
        let s0 = c.entity_state(&world, "lander_001");
        assert_eq!(code(&s0.result), SimResult::RESULT_OK);
        assert_eq!(s0.state.acceleration, Accel::default(), "no step yet");
        let v0 = world.bodies()[1].velocity_m_s;
        // a lander pushed by its planner's force for a step
        world.advance(&[None, None, None], None).unwrap();
        c.stepped(&world);
        let s = c.entity_state(&world, "lander_001").state;
        let b = &world.bodies()[1];
        assert_eq!((s.pose.position.x, s.pose.position.y, s.pose.position.z), (b.position_m[0], b.position_m[1], 0.0));
        assert_eq!((s.twist.linear.x, s.twist.linear.y), (b.velocity_m_s[0], b.velocity_m_s[1]));
        let dt = world.scenario().dynamics.dt_s;
        assert_eq!(s.acceleration.linear.x, (b.velocity_m_s[0] - v0[0]) / dt);
        assert_eq!(s.header.stamp.to_nanos(), world.time_ns());
        assert_eq!(s.header.frame_id, "map");
        let missing = c.entity_state(&world, "lander_003");
        assert_eq!(code(&missing.result), SimResult::RESULT_NOT_FOUND);
        assert!(missing.result.error_message.contains("lander_000 ..= lander_002"), "{}", missing.result.error_message);
        let all = c.entities_states(&world, &EntityFilters::default());
        assert_eq!(all.entities.len(), 3);
        assert_eq!(all.states[1], s);
    }

    #[test]
    fn the_rigid_model_has_the_asteroid_and_an_impact_run_the_mothership() {
        let world = rigid();
        let c = SimControl::new(&world, false);
        let all = SimControl::entities(&world, &EntityFilters::default()).entities;
        assert_eq!(all, vec!["asteroid", "mothership", "lander_000", "lander_001", "lander_002"]);
        let statics = EntityFilters {
            categories: vec![EntityCategory { category: EntityCategory::CATEGORY_STATIC_OBJECT }],
            ..Default::default()
        };
        assert_eq!(SimControl::entities(&world, &statics).entities, vec!["asteroid"]);
        // the asteroid sits where /tf_static puts its frame
        let a = c.entity_state(&world, ASTEROID).state;
        let t = crate::world::tf_static(&world, 0).unwrap().transforms[0].transform;
        assert_eq!((a.pose.position.x, a.pose.orientation), (t.translation.x, t.rotation));
        // a lander stands on the ground: a small sphere at it overlaps the asteroid
        let (p, q) = world.rigid().unwrap().pose_map(1);
        let lander = c.entity_state(&world, "lander_001").state;
        assert_eq!([lander.pose.position.x, lander.pose.position.y, lander.pose.position.z], p);
        assert_eq!(lander.pose.orientation.w, q.w);
        let sphere = EntityFilters {
            bounds: Bounds {
                r#type: Bounds::TYPE_SPHERE,
                points: vec![Vector3::new(p[0], p[1], p[2]), Vector3::new(0.5, 0.0, 0.0)],
            },
            ..Default::default()
        };
        assert_eq!(SimControl::entities(&world, &sphere).entities, vec!["asteroid", "lander_001"]);
        // the mothership station-keeps in the inertial frame: it moves in the body-fixed map
        let m = c.entity_state(&world, MOTHERSHIP).state;
        let range = (m.pose.position.x.powi(2) + m.pose.position.y.powi(2) + m.pose.position.z.powi(2)).sqrt();
        assert!((range - 5000.0).abs() < 1.0, "5 km from the site: {range}");
        let speed = (m.twist.linear.x.powi(2) + m.twist.linear.y.powi(2) + m.twist.linear.z.powi(2)).sqrt();
        assert!(speed > 0.0 && speed.is_finite(), "{speed}");
    }

    fn set(entity: &str, position: [f64; 3], q: [f64; 4]) -> SetEntityStateRequest {
        let mut r = SetEntityStateRequest { entity: entity.into(), set_pose: true, ..Default::default() };
        r.state.pose.position = Point { x: position[0], y: position[1], z: position[2] };
        r.state.pose.orientation = Quaternion { x: q[0], y: q[1], z: q[2], w: q[3] };
        r
    }

    #[test]
    fn set_entity_state_moves_landers_and_refuses_what_it_cannot_be() {
        let mut world = planar(4, 5);
        let c = SimControl::new(&world, true);
        let yaw = Quaternion::from_yaw(0.5);
        let q = [yaw.x, yaw.y, yaw.z, yaw.w];
        assert_eq!(
            code(&set_entity_state(&mut world, &set("lander_002", [1.5, -2.0, 0.0], q)).result),
            SimResult::RESULT_OK
        );
        let s = c.entity_state(&world, "lander_002").state;
        assert_eq!((s.pose.position.x, s.pose.position.y), (1.5, -2.0));
        assert!((world.bodies()[2].heading_rad - 0.5).abs() < 1e-12);
        let before = world.bodies().to_vec();
        let refused = |world: &mut World, r: &SetEntityStateRequest| {
            let got = set_entity_state(world, r).result;
            assert!(!got.error_message.is_empty());
            got.result
        };
        // off the plane, a non-unit quaternion, not finite, on an obstacle, on another lander,
        // outside the area: INVALID_POSE
        let o = world.obstacles()[0];
        let r = world.scenario().dynamics.lander_radius_m;
        let other = world.bodies()[0].position_m;
        let edge = world.area().max_m;
        for r in [
            set("lander_001", [0.0, 0.0, 1.0], q),
            set("lander_001", [0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 2.0]),
            set("lander_001", [f64::NAN, 0.0, 0.0], q),
            set("lander_001", [o.center_m[0] + o.radius_m + 0.5 * r, o.center_m[1], 0.0], q),
            set("lander_001", [other[0] + r, other[1], 0.0], q),
            set("lander_001", [edge[0] - 0.5 * r, edge[1] - 2.0 * r, 0.0], q),
        ] {
            assert_eq!(refused(&mut world, &r), SetEntityStateResponse::INVALID_POSE, "{r:?}");
        }
        let mut spin = SetEntityStateRequest { entity: "lander_001".into(), set_twist: true, ..Default::default() };
        spin.state.twist.angular.z = 1.0;
        assert_eq!(refused(&mut world, &spin), SimResult::RESULT_OPERATION_FAILED, "the planar model does not spin");
        let mut odom = set("lander_001", [0.0, 0.0, 0.0], q);
        odom.state.header.frame_id = "odom".into();
        assert_eq!(refused(&mut world, &odom), SimResult::RESULT_OPERATION_FAILED);
        assert_eq!(refused(&mut world, &set("lander_009", [0.0; 3], q)), SimResult::RESULT_NOT_FOUND);
        assert_eq!(world.bodies(), &before[..], "nothing refused changed anything");
        let mut push = SetEntityStateRequest { entity: "lander_003".into(), set_twist: true, ..Default::default() };
        push.state.twist.linear.x = 0.25;
        assert_eq!(code(&set_entity_state(&mut world, &push).result), SimResult::RESULT_OK);
        assert_eq!(world.bodies()[3].velocity_m_s, [0.25, 0.0]);
        assert_eq!(c.entity_state(&world, "lander_003").state.twist.linear.x, 0.25, "the state reads the set twist");
        assert_eq!(world.bodies()[3].position_m, before[3].position_m, "the pose is kept");
    }

    #[test]
    fn a_rigid_lander_is_set_above_the_ground_but_not_into_it() {
        let mut world = rigid();
        let (p, q) = world.rigid().unwrap().pose_map(0);
        let q = [q.i, q.j, q.k, q.w];
        // 2 m up from where it stands: accepted, and the state reads it back
        let up = [p[0], p[1], p[2] + 2.0];
        assert_eq!(code(&set_entity_state(&mut world, &set("lander_000", up, q)).result), SimResult::RESULT_OK);
        let s = SimControl::new(&world, false).entity_state(&world, "lander_000").state;
        for (got, want) in [s.pose.position.x, s.pose.position.y, s.pose.position.z].iter().zip(up) {
            assert!((got - want).abs() < 1e-9, "{got} vs {want}");
        }
        assert_eq!(world.bodies()[0], world.rigid().unwrap().planar_view(0), "the planar view follows");
        // 1 m into the ground: INVALID_POSE, nothing moved
        let before = world.rigid().unwrap().pose_map(0);
        let down = [p[0], p[1], p[2] - 1.0];
        let r = set_entity_state(&mut world, &set("lander_000", down, q)).result;
        assert_eq!(r.result, SetEntityStateResponse::INVALID_POSE, "{}", r.error_message);
        assert!(r.error_message.contains("inside the terrain"), "{}", r.error_message);
        assert_eq!(world.rigid().unwrap().pose_map(0), before);
        for entity in [ASTEROID, MOTHERSHIP] {
            let r = set_entity_state(&mut world, &set(entity, p, q)).result;
            assert_eq!(r.result, SimResult::RESULT_OPERATION_FAILED, "{entity}: {}", r.error_message);
        }
    }
}
