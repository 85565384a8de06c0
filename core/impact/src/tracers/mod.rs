//! Ejecta tracer particles: a crater's launched mass as `count` equal-mass tracers, launched from
//! a site on a terrain and integrated in the terrain's own field and rotating frame.
//!
//! # Launch ([`TracerCloud::launch`])
//! - Tracer `i` of `n` carries exactly `total / n` of [`Ejecta::total_mass_kg`]. Its launch radius
//!   is the inverse of [`Ejecta::mass_inside_kg`] (eq 4, which grows as `x^3 - (n1 a)^3`) at the
//!   mass quantile `(i + u_i) / n`, `u_i` a seeded jitter in `[0, 1)`: the launches are stratified
//!   in launched mass.
//! - Azimuth seeded-uniform in `[0, 2 pi)` from the site's east towards its north; elevation
//!   seeded-uniform in `angle_deg +- angle_scatter_deg` above the site's horizontal plane; speed
//!   [`Ejecta::speed_m_s`] at the launch radius, relative to the (rotating) ground.
//! - Position: the surface straight below (along the site's `-up`) the point `x` from the site
//!   along the azimuth in the site's tangent plane, lifted `lift_m` along the surface normal.
//! - Launch time: when the growing crater reaches the tracer's launch radius
//!   ([`crate::LaunchClock`]: the crater's edge moves out at the launch speed there); for SCI the
//!   cavity reaches R after about 150 s and the last tracers leave after about 500 s (`sqrt(D/g)`
//!   is about 330 s). Before its launch time a tracer is pending: not stepped, not in flight,
//!   counted in [`Tally::pending`].
//!
//! # Integration (see `step.rs`)
//! In the terrain frame, `a = g(p) - 2 w x v - w x (w x p)` with `w` = [`Terrain::spin`],
//! integrated as velocity Verlet (kick-drift-kick) in the inertial frame that coincides with the
//! terrain frame at the start of each step, which is exact for the frame terms and reduces to plain
//! Verlet without spin (exact for uniform gravity). Each tracer takes its own steps, chosen from its
//! own state only (see [`TracerConfig`]), so its trajectory does not depend on how the caller
//! slices time: advancing in 0.1 s steps or in one call gives the same bits.
//!
//! # Outcomes ([`Outcome`])
//! - `Landed`: a step ends inside the solid (probe distance <= 0); the crossing is found by
//!   bisection on the step's cubic Hermite path, the landing point is the surface point closest to
//!   the first point found inside.
//! - `Escaped`: bounded terrain: farther than `escape_radius_factor` bounds radii from the bounds'
//!   centre, moving outwards, with inertial two-body energy `v^2 / 2 - U` above the largest
//!   non-Keplerian part the potential can have there (`U (R/r)^2 / (1 - R/r)`, the multipole
//!   remainder of any mass inside radius `R` about its centre of mass), so the tracer is on an
//!   outgoing hyperbola of the body's point mass; or farther than `lost_radius_factor` radii
//!   whatever its energy (default 100: about Castalia's Hill radius, where the Sun's tide, not
//!   modelled, takes over). Unbounded terrain (`flat`): farther than `max_range_m` from the site
//!   in its horizontal plane.
//!
//! Pure: no I/O, no clock; rayon over tracers inside [`TracerCloud::advance_to`] (tracers are
//! independent, so the bits do not depend on the thread count).

mod step;

use hopswarm_terrain::{SiteFrame, SplitMix64, Terrain};
use nalgebra::{Point3, Unit, Vector3};
use rayon::prelude::*;

use crate::{Ejecta, ImpactError};
use step::Ctx;

/// How tracers are launched and integrated. `Default` gives the documented defaults with
/// `count` 1000 and seed 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TracerConfig {
    /// Number of tracers (1 to 10,000,000).
    pub count: usize,
    /// Mean launch elevation above the site's horizontal plane, deg (0 < angle < 90). Default 45
    /// (the usual ejecta-curtain angle, Melosh 1989, Impact Cratering: A Geologic Process).
    pub angle_deg: f64,
    /// Half-width of the uniform seeded scatter of the elevation, deg (>= 0, keeping the
    /// elevation inside (0, 90)). Default 5.
    pub angle_scatter_deg: f64,
    /// Seed of the launch draws (jitter, azimuth, elevation).
    pub seed: u64,
    /// Height of the launch point above the surface, m (0 < lift <= 1). Default 1 mm.
    pub lift_m: f64,
    /// Shortest step, s. Default 1e-6.
    pub dt_min_s: f64,
    /// Longest step, s. Default 20 (0.8 % of Castalia's spin period over 2 pi).
    pub dt_max_s: f64,
    /// A step moves a tracer at most this fraction of its height above the ground
    /// (0 < f < 1), so a step cannot pass through the surface. Default 0.5.
    pub ground_fraction: f64,
    /// ... or at least this far, m (near the ground: landing takes a few steps, not infinitely
    /// many; features thinner than this may be passed through). Default 0.01.
    pub min_step_m: f64,
    /// Bounded terrain: a step is at most this fraction of `r / |v|` and of `sqrt(r / |g|)` (r the
    /// distance from the bounds' centre): about 600 steps per orbit. Default 0.01.
    pub accuracy: f64,
    /// Bounded terrain: escape is checked beyond this many bounds radii (> 1). Default 10.
    pub escape_radius_factor: f64,
    /// Bounded terrain: beyond this many bounds radii a tracer has escaped whatever its energy
    /// (>= `escape_radius_factor`). Default 100.
    pub lost_radius_factor: f64,
    /// Unbounded terrain: a tracer farther than this from the site, horizontally, has escaped
    /// (m, > 0, may be infinite). Default infinite.
    pub max_range_m: f64,
}

impl Default for TracerConfig {
    fn default() -> Self {
        TracerConfig {
            count: 1000,
            angle_deg: 45.0,
            angle_scatter_deg: 5.0,
            seed: 0,
            lift_m: 1e-3,
            dt_min_s: 1e-6,
            dt_max_s: 20.0,
            ground_fraction: 0.5,
            min_step_m: 0.01,
            accuracy: 0.01,
            escape_radius_factor: 10.0,
            lost_radius_factor: 100.0,
            max_range_m: f64::INFINITY,
        }
    }
}

/// Largest tracer count accepted.
pub const MAX_TRACERS: usize = 10_000_000;

fn in_range(name: &'static str, value: f64, ok: bool, allowed: &'static str) -> Result<(), ImpactError> {
    if ok && !value.is_nan() {
        Ok(())
    } else {
        Err(ImpactError::OutOfRange { name, value, allowed })
    }
}

impl TracerConfig {
    /// Checks every field; the error names the first bad one and its allowed range.
    pub fn validate(&self) -> Result<(), ImpactError> {
        let c = self;
        in_range("tracer count", c.count as f64, (1..=MAX_TRACERS).contains(&c.count), "1 <= count <= 10000000")?;
        in_range("launch angle (deg)", c.angle_deg, c.angle_deg > 0.0 && c.angle_deg < 90.0, "0 < x < 90")?;
        let s = c.angle_scatter_deg;
        in_range("launch angle scatter (deg)", s, s.is_finite() && s >= 0.0, "finite, >= 0")?;
        if !(c.angle_deg - s > 0.0 && c.angle_deg + s < 90.0) {
            return Err(ImpactError::AngleRange { angle_deg: c.angle_deg, scatter_deg: s });
        }
        in_range("lift (m)", c.lift_m, c.lift_m > 0.0 && c.lift_m <= 1.0, "0 < x <= 1")?;
        in_range("dt_min (s)", c.dt_min_s, c.dt_min_s > 0.0 && c.dt_min_s.is_finite(), "0 < x, finite")?;
        in_range("dt_max (s)", c.dt_max_s, c.dt_max_s >= c.dt_min_s && c.dt_max_s.is_finite(), "dt_min <= x, finite")?;
        let f = c.ground_fraction;
        in_range("ground fraction", f, f > 0.0 && f < 1.0, "0 < x < 1")?;
        in_range("min step (m)", c.min_step_m, c.min_step_m > 0.0 && c.min_step_m.is_finite(), "0 < x, finite")?;
        in_range("accuracy", c.accuracy, c.accuracy > 0.0 && c.accuracy <= 1.0, "0 < x <= 1")?;
        let e = c.escape_radius_factor;
        in_range("escape radius factor", e, e > 1.0 && e.is_finite(), "1 < x, finite")?;
        let l = c.lost_radius_factor;
        in_range("lost radius factor", l, l >= e && l.is_finite(), "escape radius factor <= x, finite")?;
        in_range("max range (m)", c.max_range_m, c.max_range_m > 0.0, "0 < x (may be infinite)")?;
        Ok(())
    }
}

/// Where the crater is: a surface point and the local (east, north, up) basis, terrain frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LaunchSite {
    pub point: Point3<f64>,
    pub east: Unit<Vector3<f64>>,
    pub north: Unit<Vector3<f64>>,
    pub up: Unit<Vector3<f64>>,
}

impl LaunchSite {
    /// A site from its point and basis; fails unless the basis is orthonormal and right-handed
    /// (to 1e-9) and everything is finite.
    pub fn new(
        point: Point3<f64>,
        east: Vector3<f64>,
        north: Vector3<f64>,
        up: Vector3<f64>,
    ) -> Result<LaunchSite, ImpactError> {
        let finite = point.coords.iter().chain(east.iter()).chain(north.iter()).chain(up.iter()).all(|x| x.is_finite());
        let tol = 1e-9;
        let unit = [east, north, up].iter().all(|v| (v.norm() - 1.0).abs() < tol);
        let orthogonal = east.dot(&north).abs() < tol && east.dot(&up).abs() < tol && north.dot(&up).abs() < tol;
        let right = (east.cross(&north) - up).norm() < 1e-6;
        if !(finite && unit && orthogonal && right) {
            return Err(ImpactError::BadSite { east: east.into(), north: north.into(), up: up.into() });
        }
        Ok(LaunchSite {
            point,
            east: Unit::new_unchecked(east),
            north: Unit::new_unchecked(north),
            up: Unit::new_unchecked(up),
        })
    }

    /// The site of a terrain chart: its origin, east, north and up.
    pub fn from_frame(site: &SiteFrame) -> LaunchSite {
        LaunchSite { point: site.origin(), east: site.east(), north: site.north(), up: site.up() }
    }
}

/// How one tracer was launched (terrain frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Launch {
    /// When it leaves, s after the impact ([`crate::LaunchClock::time_at_s`] of its radius).
    pub time_s: f64,
    /// Launch radius x from the impact point, m.
    pub radius_m: f64,
    /// Azimuth from the site's east towards its north, rad.
    pub azimuth_rad: f64,
    /// Elevation above the site's horizontal plane, rad.
    pub elevation_rad: f64,
    /// Launch speed relative to the ground, m/s.
    pub speed_m_s: f64,
    /// Launch point (on the surface, lifted), m.
    pub position: Point3<f64>,
    /// Launch velocity relative to the rotating ground, m/s.
    pub velocity: Vector3<f64>,
}

/// What became of a tracer. Times are seconds since the impact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Outcome {
    /// Not landed or escaped yet: in flight once its launch time has come, pending
    /// before ([`Tracer::launched_by`]).
    InFlight,
    /// Came down on the surface at `point` (terrain frame).
    Landed { point: Point3<f64>, time_s: f64 },
    /// Left for good (see the module docs).
    Escaped { time_s: f64 },
}

impl Outcome {
    /// The time of the event, or `None` in flight.
    pub fn time_s(&self) -> Option<f64> {
        match *self {
            Outcome::InFlight => None,
            Outcome::Landed { time_s, .. } | Outcome::Escaped { time_s } => Some(time_s),
        }
    }
}

/// A tracer's integration state at one time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct State {
    pub t_s: f64,
    pub p: Point3<f64>,
    pub v: Vector3<f64>,
    /// Gravitational acceleration at `p` (terrain frame).
    pub g: Vector3<f64>,
}

/// One tracer: its launch, its state and what became of it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tracer {
    launch: Launch,
    /// The state at the end of the last step (at or after the cloud's time).
    now: State,
    /// The state at the start of the last step (at or before the cloud's time).
    before: State,
    /// The next step, s.
    dt_s: f64,
    steps: u64,
    outcome: Outcome,
}

impl Tracer {
    pub fn launch(&self) -> &Launch {
        &self.launch
    }
    pub fn outcome(&self) -> Outcome {
        self.outcome
    }
    /// Steps taken so far.
    pub fn steps(&self) -> u64 {
        self.steps
    }
    /// Whether it has left the ground by time `t_s` (its launch time is not after it).
    pub fn launched_by(&self, t_s: f64) -> bool {
        self.launch.time_s <= t_s
    }
    /// Time of the tracer's own state, s (at or after the cloud's time; the launch time while
    /// pending; the event's time once done).
    pub fn time_s(&self) -> f64 {
        self.now.t_s
    }
    /// Position and velocity (relative to the ground) at [`Tracer::time_s`], terrain frame (once
    /// landed: the landing point, and the velocity at the end of that last step).
    pub fn state(&self) -> (Point3<f64>, Vector3<f64>) {
        (self.now.p, self.now.v)
    }
    /// Position at time `t_s` within the last step (clamped to it), on the step's cubic Hermite
    /// path; for rendering at the cloud's time.
    pub fn position_at(&self, t_s: f64) -> Point3<f64> {
        let span = self.now.t_s - self.before.t_s;
        if span <= 0.0 || t_s >= self.now.t_s {
            return self.now.p;
        }
        let s = ((t_s - self.before.t_s) / span).clamp(0.0, 1.0);
        step::hermite(&self.before, &self.now, s)
    }
}

/// Count and mass of the tracers with one kind of outcome.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Share {
    pub count: usize,
    pub mass_kg: f64,
}

/// Count and mass by outcome.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Tally {
    /// Not launched yet (the crater has not reached their launch radius).
    pub pending: Share,
    pub in_flight: Share,
    pub landed: Share,
    pub escaped: Share,
}

impl Tally {
    /// All the mass, kg (pending, in flight and done).
    pub fn total_mass_kg(&self) -> f64 {
        self.pending.mass_kg + self.in_flight.mass_kg + self.landed.mass_kg + self.escaped.mass_kg
    }
}

/// A cloud of tracers launched together (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct TracerCloud {
    config: TracerConfig,
    site: LaunchSite,
    mass_per_tracer_kg: f64,
    time_s: f64,
    tracers: Vec<Tracer>,
}

/// The launch radius holding mass fraction `q` (0..=1) of the ejecta inside it: eq 4's mass grows
/// as `x^3 - lo^3` over the launch range `lo..hi`, so `x = cbrt(lo^3 + q (hi^3 - lo^3))`.
pub fn radius_at_mass_fraction(ejecta: &Ejecta, q: f64) -> f64 {
    let (lo, hi) = ejecta.launch_range_m();
    let (lo3, hi3) = (lo * lo * lo, hi * hi * hi);
    (lo3 + q.clamp(0.0, 1.0) * (hi3 - lo3)).cbrt().clamp(lo, hi)
}

/// Mixes the seed so the tracer stream differs from other SplitMix64 users of the same seed.
const STREAM: u64 = 0x656a_6563_7461_0001; // "ejecta", 1

impl TracerCloud {
    /// Launches `config.count` tracers of `ejecta` from `site` on `terrain` (see the module docs).
    /// Fails on a bad config, or when no surface lies below a launch point.
    ///
    /// ```
    /// use hopswarm_impact::{crater, material, Ejecta, Impactor, LaunchSite, TracerCloud, TracerConfig};
    /// use hopswarm_terrain::{FlatTerrain, SiteFrame};
    /// use nalgebra::Vector3;
    ///
    /// let g = 1.3e-4;
    /// let imp = Impactor { mass_kg: 2.0, speed_m_s: 2000.0, density_kg_m3: 8960.0 };
    /// let ejecta = Ejecta::of(crater(imp, 1190.0, g, material("sand")?)?);
    /// let plate = FlatTerrain::new(g);
    /// let site = LaunchSite::from_frame(&SiteFrame::new(&plate, &Vector3::z())?);
    /// let config = TracerConfig { count: 100, max_range_m: 100.0, ..TracerConfig::default() };
    /// let mut cloud = TracerCloud::launch(&ejecta, &site, &plate, &config)?;
    /// cloud.advance_to(&plate, 60.0)?; // one minute after the impact
    /// let tally = cloud.tally();
    /// assert_eq!(tally.pending.count + tally.in_flight.count + tally.landed.count + tally.escaped.count, 100);
    /// let left = cloud.run_to_completion(&plate, 1e5)?;
    /// assert_eq!(left, 0);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn launch<T: Terrain + ?Sized>(
        ejecta: &Ejecta,
        site: &LaunchSite,
        terrain: &T,
        config: &TracerConfig,
    ) -> Result<TracerCloud, ImpactError> {
        config.validate()?;
        let n = config.count;
        let mut rng = SplitMix64(config.seed ^ STREAM);
        let (e, no) = (site.east.into_inner(), site.north.into_inner());
        let up = site.up;
        let ctx = Ctx::new(terrain, config, site);
        let clock = ejecta.launch_clock();
        let mut tracers = Vec::with_capacity(n);
        for i in 0..n {
            let q = (i as f64 + rng.unit()) / n as f64;
            let azimuth_rad = rng.range(0.0, std::f64::consts::TAU);
            let elevation_deg = config.angle_deg + config.angle_scatter_deg * rng.range(-1.0, 1.0);
            let elevation_rad = elevation_deg.to_radians();
            let radius_m = radius_at_mass_fraction(ejecta, q);
            let speed_m_s = ejecta.speed_m_s(radius_m);
            let horizontal = e * azimuth_rad.cos() + no * azimuth_rad.sin();
            let in_plane = site.point + horizontal * radius_m;
            let clear = 2.0 * radius_m + 1.0;
            let hit = terrain
                .surface_along(&(in_plane + up.as_ref() * clear), &-up, 2.0 * clear)
                .ok_or(ImpactError::NoLaunchSurface { radius_m, azimuth_deg: azimuth_rad.to_degrees() })?;
            let position = hit.point + hit.normal.as_ref() * config.lift_m;
            let velocity = (horizontal * elevation_rad.cos() + up.as_ref() * elevation_rad.sin()) * speed_m_s;
            let time_s = clock.time_at_s(radius_m);
            let launch = Launch { time_s, radius_m, azimuth_rad, elevation_rad, speed_m_s, position, velocity };
            let g = terrain.gravity(&position).accel;
            let now = State { t_s: time_s, p: position, v: velocity, g };
            let dt_s = ctx.next_dt(terrain, &now, None);
            tracers.push(Tracer { launch, now, before: now, dt_s, steps: 0, outcome: Outcome::InFlight });
        }
        Ok(TracerCloud {
            config: *config,
            site: *site,
            mass_per_tracer_kg: ejecta.total_mass_kg() / n as f64,
            time_s: 0.0,
            tracers,
        })
    }

    /// Advances every tracer in flight to `t_s` (s since the impact; finite, not before the cloud's
    /// time). Each tracer steps until its own time reaches `t_s` (its last step may end after
    /// `t_s`; [`Tracer::position_at`] interpolates back).
    pub fn advance_to<T: Terrain + ?Sized>(&mut self, terrain: &T, t_s: f64) -> Result<(), ImpactError> {
        if !(t_s.is_finite() && t_s >= self.time_s) {
            return Err(ImpactError::BadTime { to_s: t_s, now_s: self.time_s });
        }
        let ctx = Ctx::new(terrain, &self.config, &self.site);
        self.tracers.par_iter_mut().for_each(|tr| {
            while tr.outcome == Outcome::InFlight && tr.now.t_s < t_s {
                ctx.step(terrain, tr);
            }
        });
        self.time_s = t_s;
        Ok(())
    }

    /// Advances until every tracer is done or `max_time_s` is reached; returns how many are still
    /// pending or in flight (0: complete). The cloud's time becomes `max_time_s`.
    pub fn run_to_completion<T: Terrain + ?Sized>(
        &mut self,
        terrain: &T,
        max_time_s: f64,
    ) -> Result<usize, ImpactError> {
        self.advance_to(terrain, max_time_s)?;
        let t = self.tally();
        Ok(t.pending.count + t.in_flight.count)
    }

    /// The cloud's time, s since the impact.
    pub fn time_s(&self) -> f64 {
        self.time_s
    }
    pub fn config(&self) -> &TracerConfig {
        &self.config
    }
    pub fn site(&self) -> &LaunchSite {
        &self.site
    }
    /// Mass each tracer carries, kg (the ejecta's total over the count).
    pub fn mass_per_tracer_kg(&self) -> f64 {
        self.mass_per_tracer_kg
    }
    pub fn tracers(&self) -> &[Tracer] {
        &self.tracers
    }
    pub fn len(&self) -> usize {
        self.tracers.len()
    }
    pub fn is_empty(&self) -> bool {
        self.tracers.is_empty()
    }

    /// Index and position at the cloud's time of every tracer in flight (launched, not done), in
    /// index order.
    pub fn in_flight(&self) -> impl Iterator<Item = (usize, Point3<f64>)> + '_ {
        self.tracers
            .iter()
            .enumerate()
            .filter(|(_, t)| t.outcome == Outcome::InFlight && t.launched_by(self.time_s))
            .map(|(i, t)| (i, t.position_at(self.time_s)))
    }

    /// Count and mass by outcome.
    pub fn tally(&self) -> Tally {
        let mut tally = Tally::default();
        for t in &self.tracers {
            let share = match t.outcome {
                Outcome::InFlight if !t.launched_by(self.time_s) => &mut tally.pending,
                Outcome::InFlight => &mut tally.in_flight,
                Outcome::Landed { .. } => &mut tally.landed,
                Outcome::Escaped { .. } => &mut tally.escaped,
            };
            share.count += 1;
            share.mass_kg += self.mass_per_tracer_kg;
        }
        tally
    }

    /// Total steps taken by all tracers (for benchmarks).
    pub fn total_steps(&self) -> u64 {
        self.tracers.iter().map(|t| t.steps).sum()
    }
}

#[cfg(test)]
mod tests;
