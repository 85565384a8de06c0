//! One tracer step: velocity Verlet in the instantaneous inertial frame, the step size, and the
//! events (landing, escape) of the step.
//!
//! With `w` the terrain's spin, a tracer at terrain-frame `p`, `v` (relative velocity) has
//! inertial velocity `V = v + w x p` in the inertial frame that coincides with the terrain frame
//! at the step's start. Over a step `dt` the terrain frame turns by `|w| dt` about `w`, so with
//! `R` the rotation by `-|w| dt` about `w` (inertial coordinates to the terrain frame at the end):
//!
//! ```text
//! V_half = v + w x p + g(p) dt / 2          (kick)
//! p'     = R (p + V_half dt)                (drift, then into the terrain frame at t + dt)
//! v'     = R V_half + g(p') dt / 2 - w x p' (kick, back to relative velocity)
//! ```
//!
//! This is the leapfrog of the inertial equations of motion (symplectic and second order for
//! a fixed step; the Coriolis and centrifugal terms come from the frame's rotation, exactly). It
//! conserves the Jacobi integral `v^2/2 - U - |w x p|^2/2` to second order (tested).

use hopswarm_terrain::{Bounds, Terrain};
use nalgebra::{Point3, Vector3};

use super::{Outcome, State, Tracer, TracerConfig};
use crate::tracers::LaunchSite;

/// What every step of one advance shares.
pub(crate) struct Ctx {
    config: TracerConfig,
    spin: Vector3<f64>,
    /// Unit spin axis and rate, rad/s (rate 0: no spin).
    axis: Vector3<f64>,
    rate: f64,
    bounds: Option<Bounds>,
    site_point: Point3<f64>,
    site_up: Vector3<f64>,
}

/// The cubic Hermite path of a step from `a` to `b` at fraction `s` of it.
pub(crate) fn hermite(a: &State, b: &State, s: f64) -> Point3<f64> {
    let dt = b.t_s - a.t_s;
    let (s2, s3) = (s * s, s * s * s);
    let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
    let h10 = s3 - 2.0 * s2 + s;
    let h01 = -2.0 * s3 + 3.0 * s2;
    let h11 = s3 - s2;
    Point3::from(a.p.coords * h00 + a.v * (h10 * dt) + b.p.coords * h01 + b.v * (h11 * dt))
}

/// Bisection stops when the bracket is this short along the path, m.
const LANDING_TOL_M: f64 = 1e-6;

impl Ctx {
    pub(crate) fn new<T: Terrain + ?Sized>(terrain: &T, config: &TracerConfig, site: &LaunchSite) -> Ctx {
        let spin = terrain.spin();
        let rate = spin.norm();
        let axis = if rate > 0.0 { spin / rate } else { Vector3::zeros() };
        Ctx {
            config: *config,
            spin,
            axis,
            rate,
            bounds: terrain.bounds(),
            site_point: site.point,
            site_up: site.up.into_inner(),
        }
    }

    /// `x` turned by `-rate dt` about the spin axis (Rodrigues).
    fn unturn(&self, x: &Vector3<f64>, dt: f64) -> Vector3<f64> {
        if self.rate == 0.0 {
            return *x;
        }
        let (sin, cos) = (-self.rate * dt).sin_cos();
        let k = &self.axis;
        x * cos + k.cross(x) * sin + k * (k.dot(x) * (1.0 - cos))
    }

    /// Acceleration in the terrain frame (gravity, Coriolis, centrifugal).
    fn accel(&self, s: &State) -> Vector3<f64> {
        let w = &self.spin;
        s.g - 2.0 * w.cross(&s.v) - w.cross(&w.cross(&s.p.coords))
    }

    /// The step limit from the distance from the body (bounded terrain) and `dt_max`.
    fn dt_free(&self, s: &State) -> f64 {
        let mut dt = self.config.dt_max_s;
        if let Some(b) = &self.bounds {
            let r = (s.p - b.centre).norm();
            let (g, v) = (s.g.norm(), s.v.norm());
            if g > 0.0 {
                dt = dt.min(self.config.accuracy * (r / g).sqrt());
            }
            if v > 0.0 {
                dt = dt.min(self.config.accuracy * r / v);
            }
        }
        dt
    }

    /// The next step from state `s`: the free limit, shortened so the tracer moves at most
    /// `max(ground_fraction h, min_step_m)` with `h` its height above the ground. `probe` is the
    /// already-known probe distance at `s` if the caller has one (`Some(None)`: farther than its
    /// reach); `None` to probe here.
    pub(crate) fn next_dt<T: Terrain + ?Sized>(&self, terrain: &T, s: &State, probe: Option<Option<f64>>) -> f64 {
        let c = &self.config;
        let dt = self.dt_free(s);
        let (v, a) = (s.v.norm(), self.accel(s).norm());
        let reach = self.reach(s, dt);
        let h = match probe {
            Some(h) => h,
            None if reach <= c.min_step_m / c.ground_fraction => None,
            None => terrain.probe(&s.p, reach).map(|p| p.distance_m),
        };
        let dt = match h {
            Some(h) => {
                let d = (c.ground_fraction * h.max(0.0)).max(c.min_step_m);
                dt.min(2.0 * d / (v + (v * v + 2.0 * a * d).sqrt()))
            }
            None => dt,
        };
        dt.max(c.dt_min_s)
    }

    /// The probe reach that matters for a step of `dt` from `s`: heights above it do not limit it.
    fn reach(&self, s: &State, dt: f64) -> f64 {
        let (v, a) = (s.v.norm(), self.accel(s).norm());
        (v * dt + 0.5 * a * dt * dt) / self.config.ground_fraction
    }

    /// One step of `tr` (in flight), with its events.
    pub(crate) fn step<T: Terrain + ?Sized>(&self, terrain: &T, tr: &mut Tracer) {
        let dt = tr.dt_s;
        let a = tr.now;
        let w = &self.spin;
        let v_half = a.v + w.cross(&a.p.coords) + a.g * (0.5 * dt);
        let p = Point3::from(self.unturn(&(a.p.coords + v_half * dt), dt));
        let gravity = terrain.gravity(&p);
        let v = self.unturn(&v_half, dt) + gravity.accel * (0.5 * dt) - w.cross(&p.coords);
        let b = State { t_s: a.t_s + dt, p, v, g: gravity.accel };
        tr.steps += 1;

        // The probe at the end tells both whether the step landed and how long the next one is.
        let reach = self.reach(&b, self.dt_free(&b)).max(self.config.min_step_m / self.config.ground_fraction);
        let end = terrain.probe(&p, reach);
        let landed = match end {
            Some(s) if s.distance_m <= 0.0 => Some(self.landing(terrain, &a, &b, s.point)),
            _ => None,
        };
        tr.before = a;
        tr.now = b;
        if let Some((s, point)) = landed {
            let t_s = a.t_s + s * dt;
            tr.now = State { t_s, p: point, ..b };
            tr.outcome = Outcome::Landed { point, time_s: t_s };
            return;
        }
        if self.escaped(&b, gravity.potential) {
            tr.outcome = Outcome::Escaped { time_s: b.t_s };
            return;
        }
        tr.dt_s = self.next_dt(terrain, &b, Some(end.map(|s| s.distance_m)));
    }

    /// Where in the step `a -> b` (which ends inside the solid) the path first goes in: the
    /// fraction of the step and the surface point closest to the first point found inside.
    /// `end_point` is the surface point closest to `b`.
    fn landing<T: Terrain + ?Sized>(
        &self,
        terrain: &T,
        a: &State,
        b: &State,
        end_point: Point3<f64>,
    ) -> (f64, Point3<f64>) {
        let inside = |q: &Point3<f64>| terrain.probe(q, 0.0).filter(|s| s.distance_m <= 0.0);
        let length = (b.p - a.p).norm() + (a.v.norm() + b.v.norm()) * (b.t_s - a.t_s);
        let (mut lo, mut hi) = (0.0, 1.0);
        let mut hit = end_point;
        for _ in 0..64 {
            if (hi - lo) * length <= LANDING_TOL_M {
                break;
            }
            let mid = 0.5 * (lo + hi);
            match inside(&hermite(a, b, mid)) {
                Some(s) => {
                    hi = mid;
                    hit = s.point;
                }
                None => lo = mid,
            }
        }
        (hi, hit)
    }

    /// Whether the tracer at `s` (potential `u` there) has left for good (see the module docs).
    fn escaped(&self, s: &State, u: f64) -> bool {
        let c = &self.config;
        match &self.bounds {
            Some(b) => {
                let out = s.p - b.centre;
                let r = out.norm();
                let big = b.radius_m;
                if r > c.lost_radius_factor * big {
                    return true;
                }
                if r <= c.escape_radius_factor * big {
                    return false;
                }
                let inertial = s.v + self.spin.cross(&s.p.coords);
                let energy = 0.5 * inertial.norm_squared() - u;
                let x = big / r;
                out.dot(&inertial) > 0.0 && energy > u * x * x / (1.0 - x)
            }
            None => {
                let d = s.p - self.site_point;
                let horizontal = d - self.site_up * d.dot(&self.site_up);
                horizontal.norm() > c.max_range_m
            }
        }
    }
}
