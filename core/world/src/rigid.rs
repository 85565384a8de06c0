//! The rigid-body model inside the world: 6-DOF landers ([`hopswarm_dynamics`]) on a
//! [`Terrain`], seen by the rest of the world (radio, metrics, mission) through their
//! projection on the site's map plane.
//!
//! - [`build_terrain`] turns a scenario's `[terrain]` table into a terrain and its site frame
//!   (the `map` chart); the caller supplies what needs I/O: the Castalia mesh read from its
//!   file and, optionally, a gravity field (the fast field from the disk cache). The seeded
//!   obstacle discs of the layout become boulders: spheres of the disc's radius sitting on the
//!   surface below the disc's centre, sunk by [`BOULDER_SINK_FRACTION`] of their radius.
//! - [`RigidWorld`] holds every lander's body state and integrates a step: each lander under
//!   its own actuation (zero-order hold; the thruster fires for the commanded part of the
//!   step), with the scenario's substeps; landers whose bodies could meet within the step are
//!   integrated together, substep by substep, with the contact between their bodies
//!   ([`crate::collide`]).
//!
//! Frames: dynamics in the terrain frame (body-fixed, rotating); everything a lander is told is
//! in the `map` frame (east, north, up at the site), relative to the rotating terrain.

use std::sync::Arc;

use hopswarm_asteroid::{GravityField, Mesh, Polyhedron};
use std::collections::BTreeMap;

use hopswarm_dynamics::{
    self as dynamics, ContactMemory, LanderParams, LanderState, NormalLaw, StepReport, CONTACT_POINT_COUNT,
};
use hopswarm_proto::{Actuation, BodyState, V2};
use hopswarm_scenario::layout::ObstacleDisc;
use hopswarm_scenario::{ContactModel, Scenario, ScenarioError, TerrainKind};
use hopswarm_terrain::{two_lobed_mesh, Boulder, Boulders, FlatTerrain, MeshTerrain, SiteFrame, Terrain, TerrainError};
use nalgebra::{UnitQuaternion, Vector3};

use crate::collide::{self, PairMemory};
use crate::dynamics::Body;
use crate::impact::Shake;

/// A boulder is sunk into the regolith by this fraction of its radius.
pub const BOULDER_SINK_FRACTION: f64 = 0.3;

/// The terrain of a rigid-body run and its `map` chart.
#[derive(Clone, Debug)]
pub struct RigidSetup {
    pub terrain: Arc<dyn Terrain>,
    pub site: SiteFrame,
    /// One line for logs: terrain kind, size, gravity model, spin.
    pub description: String,
    /// The shape model the terrain was built from (mesh terrains): what a lander's onboard
    /// model is built from (a copy of the scenario's shape file, not the world's field).
    pub shape: Option<Mesh>,
}

/// Build the terrain of `s` (`file` names the scenario in errors). `mesh`: the shape model for
/// `castalia` (ignored otherwise; `two_lobed` is built in). `field`: the gravity model to use
/// for a mesh terrain (the exact polyhedron when `None`).
pub fn build_terrain(
    s: &Scenario,
    file: &str,
    obstacles: &[ObstacleDisc],
    mesh: Option<Mesh>,
    field: Option<Arc<dyn GravityField>>,
) -> Result<RigidSetup, ScenarioError> {
    let t = &s.terrain;
    let err = |key: &str, value: String, allowed: String| ScenarioError::OutOfRange {
        file: file.to_string(),
        key: key.to_string(),
        value,
        allowed,
    };
    let terr = |e: TerrainError| ScenarioError::Layout { file: file.to_string(), message: e.to_string() };
    let direction = Vector3::from(t.site_direction);
    match t.kind {
        TerrainKind::Flat => {
            let bare = FlatTerrain::new(t.gravity_m_s2);
            let site = SiteFrame::new(&bare, &direction).map_err(terr)?;
            let boulders = place_boulders(&bare, &site, obstacles).map_err(terr)?;
            let description = format!("flat plate, g = {} m/s^2, {} boulders", t.gravity_m_s2, boulders.len());
            Ok(RigidSetup { terrain: Arc::new(bare.with_boulders(boulders)), site, description, shape: None })
        }
        TerrainKind::TwoLobed | TerrainKind::Castalia => {
            let (mesh, name) = match t.kind {
                TerrainKind::TwoLobed => (two_lobed_mesh(), "built-in two-lobed body"),
                _ => (
                    mesh.ok_or_else(|| {
                        err("terrain.shape_file", format!("{:?}", t.shape_file), "a readable OBJ file".to_string())
                    })?,
                    "Castalia",
                ),
            };
            let (field, model): (Arc<dyn GravityField>, &str) = match field {
                Some(f) => (f, "fast field"),
                None => (
                    Arc::new(Polyhedron::with_codata_g(&mesh, t.density_kg_m3).map_err(|e| ScenarioError::Layout {
                        file: file.to_string(),
                        message: format!("terrain: {e}"),
                    })?),
                    "exact polyhedron",
                ),
            };
            let faces = mesh.faces().len();
            let period_s = t.spin_period_h * 3600.0;
            let shape = Some(mesh.clone());
            let bare = MeshTerrain::new(mesh, field, period_s).map_err(terr)?;
            let site = SiteFrame::new(&bare, &direction).map_err(terr)?;
            let boulders = place_boulders(&bare, &site, obstacles).map_err(terr)?;
            let description = format!(
                "{name}, {faces} faces, {} kg/m^3, {model}, spin {} h, {} boulders",
                t.density_kg_m3,
                t.spin_period_h,
                boulders.len()
            );
            Ok(RigidSetup { terrain: Arc::new(bare.with_boulders(boulders)), site, description, shape })
        }
    }
}

fn place_boulders<T: Terrain>(
    terrain: &T,
    site: &SiteFrame,
    obstacles: &[ObstacleDisc],
) -> Result<Boulders, TerrainError> {
    let mut list = Vec::with_capacity(obstacles.len());
    for o in obstacles {
        let (ground, _) = site
            .surface_below(terrain, o.center_m)
            .ok_or_else(|| TerrainError::BadScatter(format!("no surface below map point {:?}", o.center_m)))?;
        let centre = ground + site.up().as_ref() * (o.radius_m * (1.0 - BOULDER_SINK_FRACTION));
        list.push(Boulder { centre, radius_m: o.radius_m });
    }
    Boulders::new(list)
}

/// The lander body of a scenario's `[lander]` and `[contact]` tables.
pub fn lander_params(s: &Scenario) -> LanderParams {
    let l = &s.lander;
    let mut p = LanderParams {
        dry_mass_kg: l.mass_kg - l.propellant_kg,
        propellant_capacity_kg: l.propellant_kg,
        cube_side_m: l.side_m,
        body_inertia_kg_m2: l.body_inertia_kg_m2(),
        spike_length_m: l.spike_length_m,
        ..LanderParams::default()
    };
    p.wheel.mass_kg = l.wheel_mass_kg;
    p.wheel.radius_m = l.wheel_radius_m;
    p.wheel.max_torque_n_m = l.wheel_max_torque_n_m;
    p.wheel.max_speed_rad_s = l.wheel_max_speed_rad_s();
    p.wheel.brake_torque_n_m = l.wheel_brake_torque_n_m;
    p.thruster.thrust_n = l.thrust_n;
    p.thruster.isp_s = l.isp_s;
    let c = &s.contact;
    p.contact.law = match c.model {
        ContactModel::SpringDamper => NormalLaw::SpringDamper,
        ContactModel::Regolith => {
            NormalLaw::Regolith { yield_force_n: c.yield_force_n, hardening_n_per_m: c.hardening_n_per_m }
        }
    };
    p.contact.friction_mu = c.friction_mu;
    p.contact.normal_stiffness_n_per_m = c.stiffness_n_per_m;
    p.contact.normal_damping_n_s_per_m = c.damping_n_s_per_m;
    p
}

/// Per-lander bookkeeping beyond the body state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LanderLog {
    /// The last step's dynamics report.
    pub report: StepReport,
    /// The last step's accepted actuation (zero when none).
    pub actuation: Actuation,
    pub propellant_used_kg: f64,
    pub wheel_energy_j: f64,
    /// Manoeuvres launched: burns begun, and wheel brakes engaged on the ground.
    pub hops: u32,
    /// No contact at the end of the last step.
    pub airborne: bool,
    /// Seismic shaking only (else as `airborne`): no contact at the end of some substep of the
    /// last step (the lofts of a shaken lander can be shorter than a step).
    pub left_ground: bool,
    /// Steps in which this lander's body touched another lander's.
    pub lander_contact_steps: u32,
}

impl LanderLog {
    /// Bit i set: spike i touched the ground at the end of the last step.
    pub fn contact_mask(&self) -> u8 {
        self.report.spikes.iter().enumerate().filter(|(_, sp)| sp.touching).fold(0u8, |m, (k, _)| m | (1 << k))
    }
}

/// How deep a teleported lander's contact points may be inside the terrain, m: a lander put on
/// the ground sits on its spikes' springs (millimetres at most on an asteroid).
pub const TELEPORT_PENETRATION_M: f64 = 0.01;

/// Every lander's rigid body and the terrain they stand on.
#[derive(Clone, Debug)]
pub struct RigidWorld {
    pub setup: RigidSetup,
    pub params: LanderParams,
    pub states: Vec<LanderState>,
    pub logs: Vec<LanderLog>,
    substeps: u32,
    /// Rotation taking terrain vectors to map vectors (the site chart's axes).
    map_from_terrain: UnitQuaternion<f64>,
    /// The contact memories of the pairs of landers close at the last step, by `(a, b)`, `a < b`.
    pair_memory: BTreeMap<(usize, usize), PairMemory>,
    /// `contact.between_landers`: the landers' bodies collide.
    collide: bool,
}

impl RigidWorld {
    /// Landers resting upright on the surface below their deployment points (map frame),
    /// turned to a heading derived from the id (so they are not all aligned).
    pub fn new(s: &Scenario, file: &str, setup: RigidSetup, positions_m: &[V2]) -> Result<RigidWorld, ScenarioError> {
        let params = lander_params(s);
        params
            .validate()
            .map_err(|e| ScenarioError::Layout { file: file.to_string(), message: format!("lander: {e}") })?;
        let mut states = Vec::with_capacity(positions_m.len());
        for (i, &xy) in positions_m.iter().enumerate() {
            let (ground, _) =
                setup.site.surface_below(setup.terrain.as_ref(), xy).ok_or_else(|| ScenarioError::Layout {
                    file: file.to_string(),
                    message: format!("lander {i}: no surface below map point ({}, {}) m", xy[0], xy[1]),
                })?;
            // just above the ground point, so the nearest surface is that ground and not the side
            // of a boulder nearby (a lander would then be stood on the boulder's flank)
            let above = ground + setup.site.up().as_ref() * 1e-3;
            let heading = (i as f64 * 2.399_963_229_728_653) % std::f64::consts::TAU; // golden angle
            let state = dynamics::rest_on(setup.terrain.as_ref(), &above, heading, &params).ok_or_else(|| {
                ScenarioError::Layout {
                    file: file.to_string(),
                    message: format!("lander {i}: cannot be placed on the surface at ({}, {}) m", xy[0], xy[1]),
                }
            })?;
            states.push(state);
        }
        let logs = vec![LanderLog::default(); states.len()];
        let map_from_terrain = UnitQuaternion::from_rotation_matrix(&setup.site.terrain_from_map()).inverse();
        Ok(RigidWorld {
            setup,
            params,
            states,
            logs,
            substeps: s.dynamics.substeps,
            map_from_terrain,
            pair_memory: BTreeMap::new(),
            collide: s.contact.between_landers,
        })
    }

    /// Lander `i`'s pose in `map`: position (x, y on the chart, height along up) and attitude
    /// `map_from_body`.
    pub fn pose_map(&self, i: usize) -> ([f64; 3], UnitQuaternion<f64>) {
        let st = &self.states[i];
        let (xy, h) = self.setup.site.to_map(&st.pos_m);
        ([xy[0], xy[1], h], self.map_from_terrain * st.terrain_from_body)
    }

    /// Lander `i`'s velocity relative to the terrain and its angular velocity relative to the
    /// terrain, both in `map` axes (ground truth; no gravity evaluation).
    pub fn twist_map(&self, i: usize) -> (Vector3<f64>, Vector3<f64>) {
        let st = &self.states[i];
        let map_from_body = self.map_from_terrain * st.terrain_from_body;
        (self.map_from_terrain * st.vel_m_s, map_from_body * st.omega_body_rad_s)
    }

    /// Put lander `i` at `position_map` (m) with attitude `map_from_body` and, when given, the
    /// velocity relative to the terrain and the body rates (`map` axes), as a teleport between
    /// steps: its contact and sleep memories start afresh (the ground it stood on is gone), and
    /// so do those of its pairs with other landers; wheels and propellant are kept. Refused,
    /// changing nothing, when a contact point would be more than [`TELEPORT_PENETRATION_M`]
    /// inside the terrain.
    pub fn teleport(
        &mut self,
        i: usize,
        position_map: [f64; 3],
        map_from_body: UnitQuaternion<f64>,
        twist_map: Option<(Vector3<f64>, Vector3<f64>)>,
    ) -> Result<(), crate::SetStateError> {
        let old = &self.states[i];
        let pos = self.setup.site.from_map([position_map[0], position_map[1]], position_map[2]);
        let terrain_from_body = self.map_from_terrain.inverse() * map_from_body;
        let mut st = LanderState::new(&self.params, pos, terrain_from_body);
        st.wheel_speed_rad_s = old.wheel_speed_rad_s;
        st.propellant_kg = old.propellant_kg;
        (st.vel_m_s, st.omega_body_rad_s) = match twist_map {
            Some((v, w)) => (self.map_from_terrain.inverse() * v, map_from_body.inverse() * w),
            None => {
                // the same motion, seen in the new attitude's axes
                let w_map = self.map_from_terrain * (old.terrain_from_body * old.omega_body_rad_s);
                (old.vel_m_s, map_from_body.inverse() * w_map)
            }
        };
        let depth = dynamics::deepest_contact_m(self.setup.terrain.as_ref(), &st, &self.params);
        if depth > TELEPORT_PENETRATION_M {
            return Err(crate::SetStateError::InsideTerrain { depth_m: depth });
        }
        self.states[i] = st;
        self.pair_memory.retain(|&(a, b), _| a != i && b != i);
        // the last step's report was of the old place: the next tick reads the new state (the
        // gyro as before a first step, no contact, touching the ground only if it does)
        self.logs[i].report = StepReport::default();
        self.logs[i].airborne = depth <= 0.0;
        self.logs[i].left_ground = false;
        Ok(())
    }

    /// Set lander `i`'s velocity relative to the terrain and its body rates (`map` axes), where
    /// it is: it wakes, and keeps its contacts.
    pub fn set_twist(&mut self, i: usize, v_map: Vector3<f64>, w_map: Vector3<f64>) {
        let map_from_terrain = self.map_from_terrain;
        let st = &mut self.states[i];
        st.vel_m_s = map_from_terrain.inverse() * v_map;
        st.omega_body_rad_s = (map_from_terrain * st.terrain_from_body).inverse() * w_map;
        st.wake();
    }

    /// What lander `i`'s sensors and onboard model tell it (map frame).
    pub fn body_state(&self, i: usize) -> BodyState {
        let st = &self.states[i];
        let log = &self.logs[i];
        let map_from_terrain = self.map_from_terrain;
        let (position_m, q) = self.pose_map(i);
        let v = map_from_terrain * st.vel_m_s;
        // one gravity evaluation for the onboard model's local field and escape speed
        let terrain = self.setup.terrain.as_ref();
        let gravity = terrain.gravity(&st.pos_m);
        let w = terrain.spin();
        let g = map_from_terrain * (gravity.accel - w.cross(&w.cross(&st.pos_m.coords)));
        let gyro = if log.report.substeps_run == 0 && !log.report.asleep {
            // before the first step: the rate relative to the terrain plus its spin
            st.omega_body_rad_s + st.terrain_from_body.inverse() * self.setup.terrain.spin()
        } else {
            log.report.gyro_body_rad_s
        };
        BodyState {
            position_m,
            velocity_m_s: [v.x, v.y, v.z],
            attitude_xyzw: [q.i, q.j, q.k, q.w],
            angular_velocity_rad_s: gyro.into(),
            specific_force_m_s2: log.report.specific_force_body_m_s2.into(),
            wheel_speed_rad_s: st.wheel_speed_rad_s,
            propellant_kg: st.propellant_kg,
            mass_kg: st.mass_kg(&self.params),
            contacts: log.contact_mask(),
            gravity_m_s2: [g.x, g.y, g.z],
            escape_speed_m_s: terrain.escape_speed_m_s(&st.pos_m, gravity.potential),
        }
    }

    /// Lander `i` projected on the map plane (for radio, metrics and the planar fields).
    pub fn planar_view(&self, i: usize) -> Body {
        let st = &self.states[i];
        let map_from_terrain = self.map_from_terrain;
        let (xy, _) = self.setup.site.to_map(&st.pos_m);
        let v = map_from_terrain * st.vel_m_s;
        let x_axis = map_from_terrain * (st.terrain_from_body * Vector3::x());
        Body { position_m: xy, velocity_m_s: [v.x, v.y], heading_rad: x_axis.y.atan2(x_axis.x) }
    }

    /// Integrate one step of `dt_s` for every lander under `acts` (by id; idle for none).
    /// Landers out of reach of each other are independent within a step, so they are integrated
    /// in parallel (rayon); landers that could touch are integrated together, cluster by cluster
    /// in id order ([`crate::collide`]). Each lander's arithmetic is the same whatever the thread
    /// count, so the result is too.
    pub fn advance(&mut self, acts: &[Actuation], dt_s: f64) {
        self.advance_shaken(acts, dt_s, &[]);
    }

    /// [`RigidWorld::advance`] with seismic shaking: `shakes[i]` is the wave passing lander i
    /// during this step (an empty slice or `None`: still ground). A shaken lander is integrated
    /// one substep at a time with the ground's acceleration at each substep's midpoint along its
    /// local vertical (the wave's 10 Hz would alias on the 0.1 s step).
    pub fn advance_shaken(&mut self, acts: &[Actuation], dt_s: f64, shakes: &[Option<Shake>]) {
        use rayon::prelude::*;
        let pairs = if self.collide { collide::close_pairs(&self.states, &self.params, dt_s) } else { Vec::new() };
        self.pair_memory.retain(|k, _| pairs.contains(k));
        // a cluster whose landers all sleep under idle commands stays as it is (asleep, as alone)
        let idle = Actuation::default();
        let still = |i: usize| {
            self.states[i].sleep.asleep
                && dynamics_actuation(acts.get(i).unwrap_or(&idle)).is_idle(&self.states[i])
                && acts.get(i).is_none_or(|a| a.thrust_s == 0.0)
                && shakes.get(i).copied().flatten().is_none()
        };
        let groups: Vec<Vec<usize>> =
            collide::clusters(self.states.len(), &pairs).into_iter().filter(|g| !g.iter().all(|&i| still(i))).collect();
        let mut together = vec![false; self.states.len()];
        for &i in groups.iter().flatten() {
            together[i] = true;
        }
        let terrain = self.setup.terrain.as_ref();
        let (params, substeps) = (&self.params, self.substeps);
        self.states.par_iter_mut().zip(self.logs.par_iter_mut()).zip(acts.par_iter()).enumerate().for_each(
            |(i, ((st, log), act))| match (together[i], shakes.get(i).copied().flatten()) {
                (true, _) => {}
                (false, Some(shake)) => advance_one_shaken(st, log, act, params, terrain, dt_s, substeps, &shake),
                (false, None) => advance_one(st, log, act, params, terrain, dt_s, substeps),
            },
        );
        for group in &groups {
            let group_pairs: Vec<(usize, usize)> =
                pairs.iter().copied().filter(|(a, _)| group.binary_search(a).is_ok()).collect();
            self.advance_cluster(group, &group_pairs, acts, dt_s, shakes);
        }
    }

    /// The landers of `group` (ascending ids), close by `pairs`, integrated together one substep
    /// at a time with the contact between their bodies ([`crate::collide`]).
    fn advance_cluster(
        &mut self,
        group: &[usize],
        pairs: &[(usize, usize)],
        acts: &[Actuation],
        dt_s: f64,
        shakes: &[Option<Shake>],
    ) {
        let terrain = self.setup.terrain.as_ref();
        let params = &self.params;
        let contact = collide::body_contact(params);
        let idle = Actuation::default();
        let act_of = |i: usize| acts.get(i).unwrap_or(&idle);
        let burn_of = |i: usize| act_of(i).thrust_s.clamp(0.0, dt_s);
        // the step cut where a burn ends, each piece in substeps of at most half the suggested one
        let n = (self.substeps as f64).max((dt_s / (0.5 * params.suggested_substep_s())).ceil());
        let mut cuts: Vec<f64> = group.iter().map(|&i| burn_of(i)).filter(|&b| b > 0.0 && b < dt_s).collect();
        cuts.push(dt_s);
        cuts.sort_by(f64::total_cmp);
        cuts.dedup();
        let ups: Vec<Vector3<f64>> =
            group.iter().map(|&i| -terrain.effective_gravity(&self.states[i].pos_m).normalize()).collect();
        let before: Vec<(bool, f64)> =
            group.iter().map(|&i| (!self.logs[i].airborne, self.states[i].propellant_kg)).collect();
        let mut totals: Vec<Option<StepReport>> = vec![None; group.len()];
        let mut left_ground = vec![false; group.len()];
        let mut touched = vec![false; group.len()];
        let mut t0 = 0.0;
        for &t1 in &cuts {
            let pieces = ((n * (t1 - t0) / dt_s).ceil() as u32).max(1);
            let h = (t1 - t0) / f64::from(pieces);
            for j in 0..pieces {
                let t = t0 + f64::from(j) * h;
                let mut ext = vec![(Vector3::zeros(), Vector3::zeros()); group.len()];
                for &(a, b) in pairs {
                    let memory =
                        self.pair_memory.entry((a, b)).or_insert([ContactMemory::default(); 2 * CONTACT_POINT_COUNT]);
                    let f = collide::pair_force(&self.states[a], &self.states[b], params, &contact, memory);
                    if f.touching == 0 {
                        continue;
                    }
                    let (ka, kb) = (index_in(group, a), index_in(group, b));
                    ext[ka].0 += f.force_on_a_n;
                    ext[ka].1 += f.torque_on_a_n_m;
                    ext[kb].0 -= f.force_on_a_n;
                    ext[kb].1 += f.torque_on_b_n_m;
                    touched[ka] = true;
                    touched[kb] = true;
                }
                for (k, &i) in group.iter().enumerate() {
                    let mut a = dynamics_actuation(act_of(i));
                    a.thruster_on = burn_of(i) >= t1;
                    if let Some(shake) = shakes.get(i).copied().flatten() {
                        a.ground_accel_m_s2 = (ups[k] * shake.accel_m_s2(t + 0.5 * h)).into();
                    }
                    a.external_force_n = ext[k].0.into();
                    a.external_torque_n_m = ext[k].1.into();
                    let r = dynamics::step(&mut self.states[i], params, &a, terrain, h, 1);
                    left_ground[k] |= r.contacts_touching == 0;
                    totals[k] = Some(merge_substep(totals[k].take(), r));
                }
            }
            t0 = t1;
        }
        for (k, &i) in group.iter().enumerate() {
            let mut report = totals[k].take().expect("at least one substep");
            let (grounded_before, prop_before) = before[k];
            report.propellant_used_kg = prop_before - self.states[i].propellant_kg;
            let log = &mut self.logs[i];
            log_step(log, report, act_of(i), burn_of(i), grounded_before);
            if shakes.get(i).copied().flatten().is_some() {
                log.left_ground = left_ground[k];
            }
            log.lander_contact_steps += u32::from(touched[k]);
        }
    }
}

/// The position of `id` in the ascending `group`.
fn index_in(group: &[usize], id: usize) -> usize {
    group.binary_search(&id).expect("a pair's landers are in its cluster")
}

/// A step's report so far (`None` before the first substep) with one more substep's: the last
/// substep's state, the step's sums and extremes.
fn merge_substep(total: Option<StepReport>, r: StepReport) -> StepReport {
    match total {
        None => r,
        Some(prev) => {
            let mut r = r;
            r.wheel_energy_j += prev.wheel_energy_j;
            r.touched_during_step |= prev.touched_during_step;
            r.max_penetration_m = r.max_penetration_m.max(prev.max_penetration_m);
            r.substeps_run += prev.substeps_run;
            r
        }
    }
}

/// One lander's step under seismic shaking (see [`RigidWorld::advance_shaken`]).
#[allow(clippy::too_many_arguments)]
fn advance_one_shaken(
    st: &mut LanderState,
    log: &mut LanderLog,
    act: &Actuation,
    params: &LanderParams,
    terrain: &dyn Terrain,
    dt_s: f64,
    substeps: u32,
    shake: &Shake,
) {
    let grounded_before = !log.airborne;
    let up = -terrain.effective_gravity(&st.pos_m).normalize();
    let mut a = dynamics_actuation(act);
    let burn_s = act.thrust_s.clamp(0.0, dt_s);
    let prop_before = st.propellant_kg;
    let h = dt_s / f64::from(substeps);
    let mut total: Option<StepReport> = None;
    let mut left_ground = false;
    for j in 0..substeps {
        let t0 = f64::from(j) * h;
        a.thruster_on = t0 < burn_s;
        a.ground_accel_m_s2 = (up * shake.accel_m_s2(t0 + 0.5 * h)).into();
        let r = dynamics::step(st, params, &a, terrain, h, 1);
        left_ground |= r.contacts_touching == 0;
        total = Some(merge_substep(total, r));
    }
    let mut report = total.expect("at least one substep");
    report.propellant_used_kg = prop_before - st.propellant_kg;
    log_step(log, report, act, burn_s, grounded_before);
    log.left_ground = left_ground;
}

/// The dynamics' actuation for a lander's commands (the thruster off: the caller schedules it).
fn dynamics_actuation(act: &Actuation) -> dynamics::Actuation {
    let mut a = dynamics::Actuation::IDLE;
    a.wheel_torque_nm = act.wheel_torque_nm;
    for k in 0..3 {
        a.brake[k] = act.brakes & (1 << k) != 0;
    }
    a
}

/// Book a finished step in the lander's log (`report.propellant_used_kg` already set).
fn log_step(log: &mut LanderLog, report: StepReport, act: &Actuation, burn_s: f64, grounded_before: bool) {
    log.propellant_used_kg += report.propellant_used_kg;
    log.wheel_energy_j += report.wheel_energy_j;
    log.airborne = report.contacts_touching == 0;
    log.left_ground = log.airborne;
    // a manoeuvre starts: a burn begins, or a wheel brake engages on the ground
    let prev = log.actuation;
    if (burn_s > 0.0 && prev.thrust_s == 0.0) || (grounded_before && act.brakes != 0 && prev.brakes == 0) {
        log.hops += 1;
    }
    log.report = report;
    log.actuation = *act;
}

/// One lander's step (see [`RigidWorld::advance`]).
fn advance_one(
    st: &mut LanderState,
    log: &mut LanderLog,
    act: &Actuation,
    params: &LanderParams,
    terrain: &dyn Terrain,
    dt_s: f64,
    substeps: u32,
) {
    {
        {
            let grounded_before = !log.airborne;
            let mut a = dynamics_actuation(act);
            let burn_s = act.thrust_s.clamp(0.0, dt_s);
            let prop_before = st.propellant_kg;
            let mut report = if burn_s > 0.0 {
                let n_on = ((substeps as f64 * burn_s / dt_s).ceil() as u32).max(1);
                a.thruster_on = true;
                let r_on = dynamics::step(st, params, &a, terrain, burn_s, n_on);
                let rest_s = dt_s - burn_s;
                if rest_s > 1e-12 {
                    a.thruster_on = false;
                    let n_off = (substeps - n_on.min(substeps)).max(1);
                    let mut r = dynamics::step(st, params, &a, terrain, rest_s, n_off);
                    r.wheel_energy_j += r_on.wheel_energy_j;
                    r.touched_during_step |= r_on.touched_during_step;
                    r.max_penetration_m = r.max_penetration_m.max(r_on.max_penetration_m);
                    r.substeps_run += r_on.substeps_run;
                    r
                } else {
                    r_on
                }
            } else {
                dynamics::step(st, params, &a, terrain, dt_s, substeps)
            };
            report.propellant_used_kg = prop_before - st.propellant_kg;
            log_step(log, report, act, burn_s, grounded_before);
        }
    }
}

impl RigidWorld {
    /// Energy the swarm spent in the last step, J: the wheels' electrical energy plus the jet's
    /// kinetic energy (`m_p v_e^2 / 2` for the propellant burnt, `v_e = Isp g0`).
    pub fn step_energy_j(&self) -> f64 {
        let ve = self.params.thruster.isp_s * hopswarm_units::STANDARD_GRAVITY_M_S2;
        self.logs.iter().map(|l| l.report.wheel_energy_j + 0.5 * l.report.propellant_used_kg * ve * ve).sum()
    }

    /// Whether lander `i` came to rest in the last step.
    pub fn at_rest(&self, i: usize) -> bool {
        self.logs[i].report.at_rest || self.logs[i].report.asleep
    }
}
