//! [`step`]: advance one lander by `dt_s` in `substeps` equal substeps.
//!
//! Model (terrain frame `T` rotating at `w = terrain.spin()`, constant):
//! - translation of the centre of mass, in the terrain frame:
//!   `a = (F_contact + F_thrust) / m + g(p) - a_ground - 2 w x v - w x (w x p)`, where `a_ground`
//!   ([`Actuation::ground_accel_m_s2`], zero unless the world shakes the ground) is the terrain
//!   frame's own acceleration: seismic shaking moves the ground, and the lander, integrated in the
//!   ground's frame, feels the pseudo-acceleration `-a_ground` (the accelerometer does not);
//! - rotation as a gyrostat with isotropic inertia `J = I_s + I_r`: the state carried inside a
//!   step is the total angular momentum `H` (body + wheels, about the centre of mass, in terrain
//!   coordinates) and each rotor's axial momentum `h_k = I_r (w_k + W_k)` (inertial body rate
//!   component plus wheel speed relative to the body). External (contact) torque changes `H`:
//!   `dH/dt = tau - w x H`; motor and brake torques are internal: they change `h_k` only. The
//!   body's inertial rate is `w_i = (R^T H - h) / I_s`;
//! - thrust `thrust_n` along body +z while propellant lasts; the burn in a substep is capped by
//!   what is left (the substep's thrust is scaled by the fraction actually burned).
//!
//! Integrator: semi-implicit (symplectic) Euler as a kick-drift splitting. Each substep evaluates
//! contact, thrust and gravity at the start-of-substep pose (kick: velocity, total angular
//! momentum, rotor momenta), then drifts with the new momenta: the centre of mass moves with its
//! new inertial velocity and the attitude follows the exact torque-free solution of an isotropic
//! gyrostat, `q(t + h) = exp(H h / I_s) q exp(-h_rotor h / I_s)` (first factor about the terrain
//! axes, second about the body axes); finally everything is re-expressed in the terrain frame,
//! which turned by `w h` (so centrifugal and Coriolis terms are exact and a free lander moves
//! uniformly in inertial space). Symplectic Euler keeps the energy of the undamped parts bounded
//! (no secular gain: a resting lander stays at rest and a bouncing one does not pump up), the
//! contact dampers only remove energy, and the drift conserves `|H|` and, torque-free, the kinetic
//! energy exactly. Braking is applied per substep as the momentum exchange that would stop the
//! wheel relative to a free body, capped at `brake_torque * dt`, so it never overshoots.
//!
//! Cheap paths: a lander whose centre of mass is farther from the surface than its reach skips
//! every contact probe; a lander near the surface asks the terrain once per step for a local
//! plane ([`Terrain::local_plane`]) over a ball covering its contact points for a travel of
//! [`PLANE_TRAVEL_M`] plus the step's free-flight bound, and probes that plane (a dot product,
//! the probe's own answer by the trait's contract) while its centre of mass stays within that
//! travel of where the step began, the terrain otherwise; the hull points are probed only when the centre of mass is within the
//! cube's half-diagonal (plus margin) of the surface; a lander at rest with idle actuation sleeps
//! (see `rest.rs`) and costs one comparison per step.
//!
//! Determinism: plain sequential `f64` arithmetic in a fixed order; same inputs, same bits.

use hopswarm_terrain::{LocalPlane, SurfaceProbe, Terrain};
use nalgebra::{Point3, UnitQuaternion, Vector3};

use crate::contact::point_contact_probed;
use crate::params::{LanderParams, CONTACT_POINT_COUNT, SPIKE_COUNT};
use crate::state::{Actuation, GravityMemo, LanderState};

/// Contact state of one spike at the end of a step.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct SpikeReport {
    /// The tip presses on the ground (beyond the dent the ground kept).
    pub touching: bool,
    /// The tip slid in the step's last substep (friction at the Coulomb limit).
    pub sliding: bool,
    /// Normal force, N.
    pub normal_force_n: f64,
    /// Penetration depth below the undisturbed surface, m.
    pub penetration_m: f64,
}

/// What happened in one step.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct StepReport {
    /// Each spike at the end of the step.
    pub spikes: [SpikeReport; SPIKE_COUNT],
    /// A hull point (cube corner or face centre) touched in the last substep.
    pub hull_touching: bool,
    /// Any contact point touched in any substep of the step (touchdown detection).
    pub touched_during_step: bool,
    /// Contact points (spikes and hull) touching in the last substep.
    pub contacts_touching: u32,
    /// Contact points sliding in the last substep.
    pub contacts_sliding: u32,
    /// Largest penetration of any contact point over the step's substeps, m.
    pub max_penetration_m: f64,
    /// Mean non-gravitational specific force over the step (contact + thrust) / m, body frame,
    /// m/s^2: what an ideal accelerometer at the centre of mass reads.
    pub specific_force_body_m_s2: Vector3<f64>,
    /// Inertial angular velocity of the body at the end of the step, body frame, rad/s: what an
    /// ideal gyro reads (relative rate plus the terrain's spin).
    pub gyro_body_rad_s: Vector3<f64>,
    /// Propellant burned in the step, kg.
    pub propellant_used_kg: f64,
    /// Electrical energy the wheel motors used in the step, J: the integral of `|motor torque x
    /// wheel speed|` over the three wheels (no regeneration; braking is a mechanical brake and
    /// costs nothing; speed-governor torque counts as motor torque).
    pub wheel_energy_j: f64,
    /// The lander has been still, idle and sticking for `sleep.rest_time_s` ([`crate::is_at_rest`]).
    pub at_rest: bool,
    /// The lander was asleep for the whole step (nothing was integrated).
    pub asleep: bool,
    /// Substeps integrated (0 when asleep).
    pub substeps_run: u32,
}

/// Advances `state` by `dt_s` (> 0) in `substeps` (>= 1) equal substeps under `act` (held for the
/// whole step) on `terrain`. `params` must have passed [`LanderParams::validate`].
///
/// `substeps` is a minimum: when a contact point could touch the surface during the step and
/// `dt_s / substeps` exceeds [`LanderParams::suggested_substep_s`] (1.9 ms with the defaults), the
/// step uses `ceil(dt_s / suggested_substep_s)` substeps instead, so the contact springs stay
/// stable whatever the caller's tick; [`StepReport::substeps_run`] says how many ran. Free flight
/// keeps the caller's substeps (the drift is exact there).
pub fn step(
    state: &mut LanderState,
    params: &LanderParams,
    act: &Actuation,
    terrain: &dyn Terrain,
    dt_s: f64,
    substeps: u32,
) -> StepReport {
    if state.sleep.asleep {
        if act.is_idle(state) {
            return crate::rest::sleeping_report(state, params, terrain);
        }
        state.wake();
    }
    let g = start_gravity(state, terrain);
    let ground = act.ground_accel();
    let (substeps, near) = contact_substeps(state, params, terrain, &g, ground.as_ref(), dt_s, substeps.max(1));
    let h = dt_s / substeps as f64;
    let mut w = Working::load(state, params, terrain, g, h);
    w.ground = ground;
    if let Some(travel) = near {
        let allow = travel + PLANE_TRAVEL_M;
        let radius = (w.reach + BROAD_MARGIN_M + allow) * (1.0 + 1e-9);
        w.plane = terrain.local_plane(&state.pos_m, radius).map(|plane| (plane, state.pos_m, allow));
    }
    let mut report = StepReport::default();
    let mut sf_sum = Vector3::zeros();
    for _ in 0..substeps {
        sf_sum += w.substep(state, params, act, terrain, h, &mut report);
    }
    w.store(state);
    report.substeps_run = substeps;
    report.specific_force_body_m_s2 = sf_sum / substeps as f64;
    report.gyro_body_rad_s = w.omega_inertial_body();
    crate::rest::update_rest(state, params, act, terrain, dt_s, &mut report);
    report
}

/// The gravity at the start of a step: the last evaluation while the centre of mass is within
/// [`GRAVITY_REUSE_M`] of where it was made, else a fresh one (see [`Working::gravity`] for the
/// correction; a lander moved by hand farther than [`GRAVITY_JUMP_M`] gets none).
fn start_gravity(state: &mut LanderState, terrain: &dyn Terrain) -> Vector3<f64> {
    let memo = state.gravity;
    let moved2 = (state.pos_m - memo.at_m).norm_squared();
    if memo.valid && moved2 <= GRAVITY_REUSE_M * GRAVITY_REUSE_M {
        return memo.accel_m_s2;
    }
    let g = terrain.gravity(&state.pos_m).accel;
    if memo.valid && moved2 <= GRAVITY_JUMP_M * GRAVITY_JUMP_M {
        state.vel_m_s += (g - memo.accel_m_s2) * (0.5 * memo.applied_s);
    }
    state.gravity = GravityMemo { at_m: state.pos_m, accel_m_s2: g, applied_s: 0.0, valid: true };
    g
}

/// The substep count for this step: `requested`, raised to `ceil(dt / suggested_substep_s)` when a
/// contact point could touch the surface during the step (the contact springs need it for
/// stability and accuracy); free flight keeps the caller's substeps. Also the step's free-flight
/// travel bound when a contact point could touch (`None`: far from the surface). `g` is the
/// gravity at the centre of mass, `ground` the ground's acceleration (the lander feels minus it).
fn contact_substeps(
    state: &LanderState,
    params: &LanderParams,
    terrain: &dyn Terrain,
    g: &Vector3<f64>,
    ground: Option<&Vector3<f64>>,
    dt_s: f64,
    requested: u32,
) -> (u32, Option<f64>) {
    let h_max = params.suggested_substep_s();
    let reach = params.reach_m() + BROAD_MARGIN_M;
    let v = state.vel_m_s.norm() + state.omega_body_rad_s.norm() * params.reach_m();
    let w = terrain.spin().norm();
    let mut a =
        g.norm() + params.thruster.thrust_n / params.dry_mass_kg + w * w * state.pos_m.coords.norm() + 2.0 * w * v;
    if let Some(ground) = ground {
        a += ground.norm();
    }
    let travel = v * dt_s + a * dt_s * dt_s;
    let free = terrain.probe(&state.pos_m, reach + travel).is_none_or(|s| s.distance_m > reach + travel);
    if free {
        (requested, None)
    } else if dt_s / requested as f64 <= h_max {
        (requested, Some(travel))
    } else {
        (((dt_s / h_max).ceil() as u32).max(requested), Some(travel))
    }
}

/// Travel of the centre of mass within one step (beyond the free-flight bound) that the step's
/// local plane still covers, m: contact forces can push a lander farther than the bound (a
/// bounce); past this the step probes the terrain.
pub const PLANE_TRAVEL_M: f64 = 0.02;

/// Rates below this magnitude (m/s, rad/s) are stored as zero: a resting lander's velocity decays
/// exponentially in the dampers and would otherwise reach subnormal numbers, which are 10-100x
/// slower to compute with. Physically irrelevant (1e-150 m/s).
const FLUSH_BELOW: f64 = 1e-150;

fn flush_tiny(v: Vector3<f64>) -> Vector3<f64> {
    v.map(|x| if x.abs() < FLUSH_BELOW { 0.0 } else { x })
}

/// Margin added to the contact reach in the broad phase, m.
const BROAD_MARGIN_M: f64 = 0.01;

/// The integration variables inside one step.
struct Working {
    pos: nalgebra::Point3<f64>,
    vel: Vector3<f64>,
    q: UnitQuaternion<f64>,
    prop: f64,
    spin: Vector3<f64>,
    /// Total angular momentum (body + rotors) about the centre of mass, terrain coordinates.
    h_total: Vector3<f64>,
    /// Rotor axial momenta about body x, y, z.
    h_rotor: Vector3<f64>,
    i_s: f64,
    i_r: f64,
    /// Substeps left in which no contact is possible (broad phase), within this step.
    free_substeps: u32,
    /// Contact points in the body frame (spikes, then hull points).
    points_body: [Vector3<f64>; CONTACT_POINT_COUNT],
    /// Farthest contact point and farthest hull point from the centre of mass, m.
    reach: f64,
    hull_reach: f64,
    /// The terrain frame's turn over one substep (`None` when the terrain does not spin).
    frame: Option<UnitQuaternion<f64>>,
    /// Gravity last evaluated at `g_at` (see [`GRAVITY_REUSE_M`]), applied for `g_for` s since.
    g_at: nalgebra::Point3<f64>,
    g: Vector3<f64>,
    g_for: f64,
    /// The step's local plane, the centre of its ball and the travel of the centre of mass from
    /// there that it covers.
    plane: Option<(LocalPlane, Point3<f64>, f64)>,
    /// The ground's acceleration over the step (`None`: still ground); the lander feels minus it.
    ground: Option<Vector3<f64>>,
}

/// Gravity is re-evaluated when the centre of mass has moved this far from where it was last
/// evaluated, m. The field changes by about `2 |g| d / r` over `d` at distance `r` from the body's
/// centre: on Castalia (r > 400 m) 1 cm is a relative change below 5e-5, under the fast field's
/// own error budget. The last evaluation is kept in the lander's state across steps, so a
/// resting or turning lander hardly ever evaluates gravity (evaluating it every substep was 40 %
/// of the swarm's time). On `flat` gravity is uniform: no change. The reuse is made
/// energy-consistent in flight by the trapezoid correction of [`Working::gravity`].
pub const GRAVITY_REUSE_M: f64 = 0.01;

/// At the start of a step, a centre of mass farther than this from the last gravity evaluation
/// gets a fresh one with no correction, m: it was moved by hand, or moved farther in one
/// substep than the correction's path assumption covers (about 1.8 m/s at 20 substeps per
/// second), where the step falls back to plain symplectic Euler.
pub const GRAVITY_JUMP_M: f64 = 0.1;

impl Working {
    /// The probe at `p`, a point within `reach` of the current centre of mass: from the step's
    /// plane while the centre of mass is within its ball's travel (`on_plane`), else the terrain.
    fn probe(terrain: &dyn Terrain, on_plane: Option<&LocalPlane>, p: &Point3<f64>, max: f64) -> Option<SurfaceProbe> {
        match on_plane {
            Some(plane) => plane.probe(p, max),
            None => terrain.probe(p, max),
        }
    }

    /// Gravity at the current position, reusing the last evaluation within [`GRAVITY_REUSE_M`].
    /// A fresh evaluation `g1` also corrects the velocity by `(g1 - g0) t / 2` for the `t`
    /// seconds the stale `g0` was applied in flight since (time in contact does not count): the
    /// trapezoid rule over the path, so the work the reused field did in flight matches the
    /// potential's change to second order and a free flight keeps its Jacobi integral (without
    /// it, 1 cm reuse leaked 2.6e-6 of it per hour over Castalia, `tests/tests/jacobi.rs`).
    fn gravity(&mut self, terrain: &dyn Terrain) -> Vector3<f64> {
        if (self.pos - self.g_at).norm_squared() > GRAVITY_REUSE_M * GRAVITY_REUSE_M {
            let g = terrain.gravity(&self.pos).accel;
            self.vel += (g - self.g) * (0.5 * self.g_for);
            self.g_at = self.pos;
            self.g = g;
            self.g_for = 0.0;
        }
        self.g
    }

    /// The working variables at the start of a step; `g` is the gravity at the centre of mass.
    fn load(state: &LanderState, params: &LanderParams, terrain: &dyn Terrain, g: Vector3<f64>, h: f64) -> Working {
        let spin = terrain.spin();
        let i_s = params.body_inertia_kg_m2;
        let i_r = params.wheel_inertia_kg_m2();
        let r = &state.terrain_from_body;
        let omega_i = state.omega_body_rad_s + r.inverse_transform_vector(&spin);
        let h_rotor = (omega_i + Vector3::from(state.wheel_speed_rad_s)) * i_r;
        let h_total = r.transform_vector(&(omega_i * i_s + h_rotor));
        Working {
            pos: state.pos_m,
            vel: state.vel_m_s,
            q: state.terrain_from_body,
            prop: state.propellant_kg,
            spin,
            h_total,
            h_rotor,
            i_s,
            i_r,
            free_substeps: 0,
            g_at: state.gravity.at_m,
            g,
            g_for: state.gravity.applied_s,
            points_body: std::array::from_fn(|i| params.contact_point_body_m(i)),
            reach: params.reach_m(),
            hull_reach: 0.5 * params.cube_side_m * 3f64.sqrt(),
            frame: (spin != Vector3::zeros()).then(|| UnitQuaternion::from_scaled_axis(-spin * h)),
            plane: None,
            ground: None,
        }
    }

    /// Inertial angular velocity of the body, body frame.
    fn omega_inertial_body(&self) -> Vector3<f64> {
        (self.q.inverse_transform_vector(&self.h_total) - self.h_rotor) / self.i_s
    }

    fn store(&self, state: &mut LanderState) {
        state.pos_m = self.pos;
        state.vel_m_s = flush_tiny(self.vel);
        state.terrain_from_body = self.q;
        state.propellant_kg = self.prop;
        state.gravity = GravityMemo { at_m: self.g_at, accel_m_s2: self.g, applied_s: self.g_for, valid: true };
        let omega_i = self.omega_inertial_body();
        state.omega_body_rad_s = flush_tiny(omega_i - self.q.inverse_transform_vector(&self.spin));
        for k in 0..3 {
            state.wheel_speed_rad_s[k] = self.h_rotor[k] / self.i_r - omega_i[k];
        }
    }

    /// Contact forces (terrain frame): returns (force, torque about the centre of mass).
    fn contacts(
        &mut self,
        state: &mut LanderState,
        params: &LanderParams,
        terrain: &dyn Terrain,
        h: f64,
        extra_accel: f64,
        report: &mut StepReport,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let mut force = Vector3::zeros();
        let mut torque = Vector3::zeros();
        report.hull_touching = false;
        report.contacts_touching = 0;
        report.contacts_sliding = 0;
        if self.free_substeps > 0 {
            self.free_substeps -= 1;
            report.spikes = [SpikeReport::default(); SPIKE_COUNT];
            return (force, torque);
        }
        let (reach, hull_reach) = (self.reach, self.hull_reach);
        let max_dist = reach + BROAD_MARGIN_M;
        let on_plane = match &self.plane {
            Some((plane, centre, allow)) if (self.pos - centre).norm_squared() <= allow * allow => Some(*plane),
            _ => None,
        };
        let on_plane = on_plane.as_ref();
        let d_com = Self::probe(terrain, on_plane, &self.pos, max_dist).map_or(f64::INFINITY, |s| s.distance_m);
        let n_points = if d_com > reach + BROAD_MARGIN_M {
            // No point can touch: forget all anchors and skip probing while the centre of mass
            // cannot have travelled the free distance (|v| t + a t^2 / 2 <= gap, conservatively).
            for m in state.contacts.iter_mut() {
                m.forget();
            }
            report.spikes = [SpikeReport::default(); SPIKE_COUNT];
            let gap = if d_com.is_finite() { d_com - reach } else { max_dist - reach };
            let w = self.spin.norm();
            let a = self.gravity(terrain).norm()
                + extra_accel
                + w * w * (self.pos.coords.norm() + max_dist)
                + 2.0 * w * (self.vel.norm() + 1.0);
            let v = self.vel.norm();
            let t = 2.0 * gap / (v + (v * v + 2.0 * a * gap).sqrt()).max(1e-300);
            self.free_substeps = ((t / h).floor() as u32).saturating_sub(1);
            return (force, torque);
        } else if d_com > hull_reach + BROAD_MARGIN_M {
            for m in state.contacts[SPIKE_COUNT..].iter_mut() {
                m.forget();
            }
            SPIKE_COUNT
        } else {
            CONTACT_POINT_COUNT
        };
        let rot = self.q.to_rotation_matrix();
        let omega_rel_t = rot * self.omega_inertial_body() - self.spin;
        for i in 0..n_points {
            let r_t = rot * self.points_body[i];
            let p = self.pos + r_t;
            let v = self.vel + omega_rel_t.cross(&r_t);
            let probe = Self::probe(terrain, on_plane, &p, BROAD_MARGIN_M);
            let c = point_contact_probed(probe, &params.contact, &mut state.contacts[i], &v);
            if c.touching {
                force += c.force_n;
                torque += r_t.cross(&c.force_n);
                report.touched_during_step = true;
                report.contacts_touching += 1;
                report.contacts_sliding += c.sliding as u32;
                report.max_penetration_m = report.max_penetration_m.max(c.penetration_m);
                if i >= SPIKE_COUNT {
                    report.hull_touching = true;
                }
            }
            if i < SPIKE_COUNT {
                report.spikes[i] = SpikeReport {
                    touching: c.touching,
                    sliding: c.sliding,
                    normal_force_n: c.normal_force_n,
                    penetration_m: c.penetration_m,
                };
            }
        }
        (force, torque)
    }

    /// One semi-implicit Euler substep; returns the non-gravitational specific force (body frame).
    fn substep(
        &mut self,
        state: &mut LanderState,
        params: &LanderParams,
        act: &Actuation,
        terrain: &dyn Terrain,
        h: f64,
        report: &mut StepReport,
    ) -> Vector3<f64> {
        let m = params.dry_mass_kg + self.prop;
        let thrust_accel = params.thruster.thrust_n / m;
        let external = act.external();
        // The free-flight bound counts every non-contact acceleration the lander may feel.
        let mut extra_accel = match self.ground {
            Some(ground) => thrust_accel + ground.norm(),
            None => thrust_accel,
        };
        if let Some((f, _)) = external {
            extra_accel += f.norm() / m;
        }
        let (f_contact, tau_contact) = self.contacts(state, params, terrain, h, extra_accel, report);
        // Thrust, capped by the propellant left.
        let mut f_thrust = Vector3::zeros();
        if act.thruster_on && self.prop > 0.0 && params.thruster.thrust_n > 0.0 {
            let full = params.thruster.mass_flow_kg_s() * h;
            let dm = full.min(self.prop);
            self.prop -= dm;
            report.propellant_used_kg += dm;
            f_thrust = self.q.transform_vector(&Vector3::new(0.0, 0.0, params.thruster.thrust_n * (dm / full)));
        }
        let mut f_ng = f_contact + f_thrust;
        if let Some((f, _)) = external {
            f_ng += f;
        }
        let sf_body = self.q.inverse_transform_vector(&(f_ng / m));
        let w = self.spin;
        // Kick: translation in inertial velocity (expressed in the terrain axes of time t), then
        // drift and re-express in the turned frame; centrifugal and Coriolis terms come out exact.
        let g = self.gravity(terrain);
        // the trapezoid correction assumes the stale field was applied along a path: a lander held
        // by the ground was not carried along one, so its time in contact does not count
        self.g_for = if report.contacts_touching > 0 || report.hull_touching { 0.0 } else { self.g_for + h };
        let mut accel = f_ng / m + g;
        if let Some(ground) = self.ground {
            // In the accelerating ground frame: the pseudo-acceleration (not sensed).
            accel -= ground;
        }
        let v_inertial = self.vel + w.cross(&self.pos.coords) + accel * h;
        let p_next = self.pos + v_inertial * h;
        // The terrain frame turns by w h during the substep: coordinates at t -> at t + h.
        match self.frame {
            Some(frame) => {
                self.pos = frame * p_next;
                self.vel = frame * v_inertial - w.cross(&self.pos.coords);
            }
            None => {
                self.pos = p_next;
                self.vel = v_inertial;
            }
        }
        // Kick: external torque changes the total momentum; motors and brakes move momentum
        // between the rotors and the body.
        self.h_total += tau_contact * h;
        if let Some((_, tau)) = external {
            self.h_total += tau * h;
        }
        self.wheels(params, act, h, report);
        // Drift: the exact torque-free motion of an isotropic gyrostat with constant rotor momenta,
        // q(t) = exp(H t / I_s) q exp(-h_rotor t / I_s), then the frame's turn.
        let about_h = UnitQuaternion::from_scaled_axis(self.h_total * (h / self.i_s));
        let about_rotors = UnitQuaternion::from_scaled_axis(-self.h_rotor * (h / self.i_s));
        let mut q = about_h * self.q * about_rotors;
        if let Some(frame) = self.frame {
            q = frame * q;
            self.h_total = frame * self.h_total;
        }
        self.q = UnitQuaternion::new_normalize(q.into_inner());
        sf_body
    }

    /// Motor, brake and speed governor: internal torques exchanging momentum between each rotor
    /// and the body (the total `h_total` is unchanged).
    fn wheels(&mut self, params: &LanderParams, act: &Actuation, h: f64, report: &mut StepReport) {
        let wp = &params.wheel;
        // Change of the relative wheel speed per unit of momentum moved from the body to rotor k
        // (the body's rate about axis k drops by dh / I_s; isotropic inertia decouples the axes).
        let couple = 1.0 / self.i_r + 1.0 / self.i_s;
        let omega_i = self.omega_inertial_body();
        for k in 0..3 {
            let rel = self.h_rotor[k] / self.i_r - omega_i[k];
            if act.brake[k] {
                let cap = wp.brake_torque_n_m * h;
                self.h_rotor[k] += (-rel / couple).clamp(-cap, cap);
                continue;
            }
            let cmd = act.wheel_torque_nm[k];
            let tau = if cmd.is_finite() { cmd.clamp(-wp.max_torque_n_m, wp.max_torque_n_m) } else { 0.0 };
            let mut dh = tau * h;
            let after = rel + dh * couple;
            if after.abs() > wp.max_speed_rad_s {
                dh = (wp.max_speed_rad_s.copysign(after) - rel) / couple;
            }
            let after = rel + dh * couple;
            self.h_rotor[k] += dh;
            report.wheel_energy_j += (dh * 0.5 * (rel + after)).abs();
        }
    }
}
