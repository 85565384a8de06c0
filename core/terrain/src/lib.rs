//! Terrains for rigid-body landers: a pure core crate (no I/O, no clock).
//!
//! A [`Terrain`] is everything a lander's dynamics needs to know about the ground it lives on,
//! in one frame (the terrain frame: body-fixed for an asteroid, the plate's frame for `flat`):
//!
//! - [`Terrain::probe`]: where the surface is near a point (signed distance, outward normal,
//!   closest point), for contact at spike tips and cube faces;
//! - [`Terrain::gravity`]: the static gravitational acceleration and potential;
//! - [`Terrain::spin`]: the frame's angular velocity relative to inertial space, so the dynamics
//!   can add centrifugal and Coriolis terms (zero for `flat`);
//! - [`Terrain::surface_along`]: where a ray first meets the surface (placing landers, charts).
//!
//! Terrains here:
//! - [`FlatTerrain`]: the plate `z = 0` with uniform gravity, optionally with [`Boulders`];
//! - [`MeshTerrain`]: a validated closed mesh ([`hopswarm_asteroid::Mesh`]) with any
//!   [`hopswarm_asteroid::GravityField`], spin about its maximum-moment axis ([`max_moment_axis`])
//!   and boulders; [`two_lobed_mesh`] is the built-in body (Castalia's extents and volume, no file
//!   needed) and [`CASTALIA_SOURCE`] says where the real Castalia model comes from.
//! - [`Cratered`]: any terrain with a bowl-shaped crater ([`Bowl`], a spherical cap) cut out of it.
//! - [`SiteFrame`]: the local tangent-plane chart (east, north, up) the 2-D planner uses on a 3-D
//!   terrain.
//!
//! Frames: right-handed, metres, SI units. The spin axis passes through the terrain frame's
//! origin (for a body, its centre of mass). Determinism: every query is a pure function of its
//! input and the terrain's construction arguments (same input, same bits).

mod band;
mod boulders;
mod castalia;
mod crater;
mod error;
mod flat;
mod mesh_terrain;
mod site;
mod spin;
mod two_lobed;

pub use boulders::{Boulder, Boulders, Scatter};
pub use castalia::{load_castalia_text, CASTALIA_DENSITY_KG_M3, CASTALIA_SOURCE, CASTALIA_SPIN_PERIOD_S};
pub use crater::{Bowl, Cratered, SIMPLE_CRATER_DEPTH_TO_DIAMETER};
pub use error::TerrainError;
pub use flat::FlatTerrain;
pub use hopswarm_rng::SplitMix64;
pub use mesh_terrain::MeshTerrain;
pub use site::SiteFrame;
pub use spin::{max_moment_axis, spin_from_period};
pub use two_lobed::{two_lobed_mesh, TWO_LOBED_EXTENTS_M, TWO_LOBED_VOLUME_M3};

use nalgebra::{Point3, Unit, Vector3};

/// The surface near a query point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceProbe {
    /// Signed distance from the query point to the surface, m: positive outside the solid,
    /// negative inside (penetration depth is `-distance_m`).
    pub distance_m: f64,
    /// Outward unit normal of the surface at `point` (for contact forces).
    pub normal: Unit<Vector3<f64>>,
    /// Closest point on the surface, m.
    pub point: Point3<f64>,
}

/// Static gravity at a point (no spin terms).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GravityAt {
    /// Gravitational potential `U > 0` (m^2/s^2); for `flat`, `-g . p` relative to the plate.
    pub potential: f64,
    /// Gravitational acceleration `+grad U`, m/s^2.
    pub accel: Vector3<f64>,
}

/// A patch of the surface that is one plane for every point of a ball (see
/// [`Terrain::local_plane`]): a point on it and its outward unit normal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalPlane {
    /// A point of the plane, m.
    pub point: Point3<f64>,
    /// Outward unit normal (the solid is on the negative side).
    pub normal: Unit<Vector3<f64>>,
}

impl LocalPlane {
    /// Signed distance from `p` to the plane, m (positive on the normal's side).
    #[inline]
    pub fn distance_m(&self, p: &Point3<f64>) -> f64 {
        (p - self.point).dot(&self.normal)
    }

    /// What [`Terrain::probe`] answers at `p` for a point of the ball the plane was given for:
    /// the plane's signed distance, normal and projected point; `None` when `p` is outside and
    /// farther than `max_dist_m`.
    #[inline]
    pub fn probe(&self, p: &Point3<f64>, max_dist_m: f64) -> Option<SurfaceProbe> {
        let d = self.distance_m(p);
        (d <= 0.0 || d <= max_dist_m).then(|| SurfaceProbe {
            distance_m: d,
            normal: self.normal,
            point: p - self.normal.as_ref() * d,
        })
    }
}

/// Where a ray meets the surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayHit {
    /// Distance along the (unit) ray direction from its origin, m (>= 0).
    pub distance_m: f64,
    /// The hit point, m.
    pub point: Point3<f64>,
    /// Outward unit normal of the surface at `point`.
    pub normal: Unit<Vector3<f64>>,
}

/// A sphere enclosing all of a bounded terrain's surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    /// Centre, m: the body's centroid for a mesh terrain (site directions start here).
    pub centre: Point3<f64>,
    /// Radius, m: every surface point (boulders included) is within it.
    pub radius_m: f64,
}

/// The ground a lander lives on, in the terrain frame.
pub trait Terrain: Send + Sync + std::fmt::Debug {
    /// The surface near `p`, or `None` when `p` is certainly farther than `max_dist_m` outside
    /// the surface (a cheap reject; implementations may still answer for farther points).
    /// Points inside the solid always get an answer (negative distance).
    fn probe(&self, p: &Point3<f64>, max_dist_m: f64) -> Option<SurfaceProbe>;

    /// Static gravitational acceleration and potential at `p` (no centrifugal term).
    fn gravity(&self, p: &Point3<f64>) -> GravityAt;

    /// Angular velocity of the terrain frame relative to inertial space, rad/s, in the terrain
    /// frame (constant). Zero for a non-rotating terrain.
    fn spin(&self) -> Vector3<f64>;

    /// Effective acceleration felt by a body at rest in the terrain frame: gravity plus the
    /// centrifugal term `-w x (w x p)`, m/s^2.
    fn effective_gravity(&self, p: &Point3<f64>) -> Vector3<f64> {
        let w = self.spin();
        self.gravity(p).accel - w.cross(&w.cross(&p.coords))
    }

    /// Local escape speed relative to the rotating surface at `p` where the gravitational
    /// potential is `potential_m2_s2`, m/s: `sqrt(2 U)` less the speed the spin already gives
    /// there (the most it can help); 1000 m/s on an unbounded terrain (`flat`), which nothing
    /// escapes.
    fn escape_speed_m_s(&self, p: &Point3<f64>, potential_m2_s2: f64) -> f64 {
        if self.bounds().is_none() {
            return 1000.0;
        }
        let spin_speed = self.spin().cross(&p.coords).norm();
        ((2.0 * potential_m2_s2.max(0.0)).sqrt() - spin_speed).max(0.0)
    }

    /// The first point at distance `0..=max_dist_m` along the ray `origin + t dir` where it
    /// crosses the surface (for an origin outside the solid: where it enters), or `None`.
    ///
    /// The provided implementation sphere-traces with [`Terrain::probe`] (exact for terrains
    /// whose probe gives exact distances outside, stopping within 1 micrometre of the surface);
    /// the terrains of this crate override it with exact ray casts.
    fn surface_along(&self, origin: &Point3<f64>, dir: &Unit<Vector3<f64>>, max_dist_m: f64) -> Option<RayHit> {
        const TOUCH_M: f64 = 1e-6;
        let mut t = 0.0;
        for _ in 0..100_000 {
            let p = origin + dir.as_ref() * t;
            let s = self.probe(&p, max_dist_m - t)?;
            if s.distance_m <= TOUCH_M {
                return Some(RayHit { distance_m: t, point: p, normal: s.normal });
            }
            t += s.distance_m;
            if t > max_dist_m {
                return None;
            }
        }
        None
    }

    /// The surface near the ball of radius `radius_m` around `centre` as one plane, when that is
    /// guaranteed: `Some(plane)` only if for every point `p` with `|p - centre| <= radius_m` and
    /// every `max_dist_m`, [`Terrain::probe`]`(p, max_dist_m)` answers the plane's signed
    /// distance, normal and projected point ([`LocalPlane::probe`], up to rounding: 1e-12 m) —
    /// the nearest surface feature of every such point is the interior of one face, and no
    /// other face or boulder is within reach. `None` says nothing (ask [`Terrain::probe`]).
    ///
    /// The provided implementation returns `None` (always correct); callers use a plane for many
    /// probes of nearby points (a lander's contact points over one step).
    fn local_plane(&self, centre: &Point3<f64>, radius_m: f64) -> Option<LocalPlane> {
        let _ = (centre, radius_m);
        None
    }

    /// A sphere enclosing the whole surface, or `None` for an unbounded terrain (`flat`).
    fn bounds(&self) -> Option<Bounds> {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A ball of radius 10 m at the origin with the provided `surface_along`.
    #[derive(Debug)]
    struct Ball;

    impl Terrain for Ball {
        fn probe(&self, p: &Point3<f64>, max_dist_m: f64) -> Option<SurfaceProbe> {
            let r = p.coords.norm();
            let normal = Unit::try_new(p.coords, 0.0).unwrap_or(Vector3::z_axis());
            (r - 10.0 <= max_dist_m).then(|| SurfaceProbe {
                distance_m: r - 10.0,
                normal,
                point: Point3::from(normal.as_ref() * 10.0),
            })
        }
        fn gravity(&self, _p: &Point3<f64>) -> GravityAt {
            GravityAt { potential: 0.0, accel: Vector3::zeros() }
        }
        fn spin(&self) -> Vector3<f64> {
            Vector3::zeros()
        }
    }

    #[test]
    fn provided_ray_cast_sphere_traces_the_probe() {
        let down = -Vector3::z_axis();
        let hit = Ball.surface_along(&Point3::new(3.0, 0.0, 50.0), &down, 100.0).unwrap();
        let want = 50.0 - (100.0f64 - 9.0).sqrt();
        assert!((hit.distance_m - want).abs() < 1e-5, "{hit:?}");
        assert!((hit.normal.x - 0.3).abs() < 1e-6);
        assert!(Ball.surface_along(&Point3::new(3.0, 0.0, 50.0), &down, 30.0).is_none());
        assert!(Ball.surface_along(&Point3::new(11.0, 0.0, 50.0), &down, 100.0).is_none());
        assert!(Ball.bounds().is_none());
        assert!(Ball.local_plane(&Point3::new(0.0, 0.0, 10.1), 0.1).is_none());
    }
}
