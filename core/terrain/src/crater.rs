//! `Cratered`: a terrain with a bowl-shaped crater cut out of it (the crater the swarm's
//! artificial impact leaves; its size from `hopswarm-impact`'s Housen & Holsapple 2011 scaling).
//!
//! The bowl ([`Bowl`]) is a spherical cap removed from the solid: with the crater centre `c` (a
//! point of the original surface), the outward unit normal `n` there, the crater radius `R` and
//! depth `d`, the removed ball has radius `Rs = (R^2 + d^2) / (2 d)` and centre
//! `k = c + n (Rs - d)`, so it meets the tangent plane through `c` in the circle of radius `R` and
//! reaches `d` below `c`:
//!
//! `Solid_new = Solid_base \ Ball(k, Rs)`.
//!
//! On a flat base (the plane through `c` normal to `n`) the rim is the circle of radius `R` at
//! the original surface (no raised rim) and the floor is `d` below `c`; on a curved or faceted
//! base the rim follows the base surface where the sphere meets it. The default depth is
//! [`SIMPLE_CRATER_DEPTH_TO_DIAMETER`].
//!
//! Queries:
//! - [`Terrain::probe`]: the CSG difference `max(d_base, Rs - |p - k|)` with the winner's normal
//!   and closest point (ties go to the base). The sign is exact wherever the base's is. Inside the
//!   new solid the depth is exact where the base's is (the depth below an intersection is the
//!   smaller of the members' depths). Outside it is a lower bound of the true distance (the new
//!   solid is a subset of both members), so sphere tracing and the dynamics' free-flight bounds
//!   stay safe; it is exact where the winner's closest point lies on the new surface: the base's
//!   outside the ball, the sphere's inside the base solid. In particular it is exact in the whole
//!   cavity below the original surface (where a lander in the bowl lives), and a bound above the
//!   rim edge and high over the cavity (where the nearest feature is the rim, whose witness point
//!   may then be on the removed sphere above the original ground: place landers from a point
//!   just above the surface, as `SiteFrame::surface_below` gives). `None` composes: the base
//!   answers `None` only when its distance exceeds the limit outside, and then so does the
//!   difference; a point deeper than the limit inside the removed ball is `None` without asking
//!   the base; inside points always get an answer.
//! - [`Terrain::surface_along`]: exact: the ray against the sphere (two roots) and the base's own
//!   ray cast, at most twice (before the ball and after leaving it).
//! - [`Terrain::local_plane`]: the base's plane when the query ball is clear of the removed ball
//!   by more than its own depth below that plane (then the base wins the difference at every
//!   point of the ball, by a margin), else `None`.
//! - gravity, spin, effective gravity and bounds: the base's. The removed mass is neglected: for
//!   the SCI-sized crater (R = 7.25 m, d = 2.9 m, about 250 m^3 of regolith at 1190 kg/m^3,
//!   3e5 kg) it is 2e-7 of Castalia's 1.4e12 kg; its pull at the rim, `G M / R^2`, is 4e-7 m/s^2,
//!   0.3 % of the local gravity. The removed ball stays inside the bounds.
//!
//! Determinism: every query is a pure function of the point, the bowl and the base.

use std::sync::Arc;

use nalgebra::{Point3, Unit, Vector3};

use crate::flat::PLANE_MARGIN_M;
use crate::{Bounds, GravityAt, LocalPlane, RayHit, SurfaceProbe, Terrain, TerrainError};

/// Depth-to-diameter ratio of a fresh simple (bowl-shaped) crater, rim to floor over rim to rim:
/// about 1/5 (Melosh 1989, *Impact Cratering: A Geologic Process*, Oxford, after Pike 1977's
/// measurements of fresh lunar simple craters). For the SCI crater (D = 14.5 m) it gives
/// d = 2.9 m; JAXA's first estimate of the SCI crater's depth was 2-3 m (as reported by NHK,
/// May 2019). Transient craters are deeper (about 1/3); the SCI crater's own profile (a central
/// pit inside a shallower bowl, Arakawa et al. 2020) is not modelled.
pub const SIMPLE_CRATER_DEPTH_TO_DIAMETER: f64 = 0.2;

/// A bowl-shaped crater: a spherical cap (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bowl {
    centre: Point3<f64>,
    up: Unit<Vector3<f64>>,
    radius_m: f64,
    depth_m: f64,
    sphere_centre: Point3<f64>,
    sphere_radius_m: f64,
}

impl Bowl {
    /// A bowl centred on the surface point `centre` (terrain frame, m) with outward direction `up`
    /// (any non-zero length; the site's up or the surface normal), rim radius `radius_m` (> 0) and
    /// depth `depth_to_diameter * 2 radius_m` (ratio in `(0, 0.5]`: 0.5 is a hemisphere; use
    /// [`SIMPLE_CRATER_DEPTH_TO_DIAMETER`] by default). Fails on non-finite or out-of-range values.
    ///
    /// ```
    /// use std::sync::Arc;
    /// use hopswarm_terrain::{Bowl, Cratered, FlatTerrain, Terrain, SIMPLE_CRATER_DEPTH_TO_DIAMETER};
    /// use nalgebra::{Point3, Vector3};
    ///
    /// let bowl = Bowl::new(Point3::origin(), Vector3::z(), 7.25, SIMPLE_CRATER_DEPTH_TO_DIAMETER)?;
    /// let t = Cratered::new(Arc::new(FlatTerrain::new(1.3e-4)), bowl);
    /// // The floor is 2.9 m below the original surface at the centre; the plate beyond the rim.
    /// let hit = t.surface_along(&Point3::new(0.0, 0.0, 10.0), &-Vector3::z_axis(), 100.0).unwrap();
    /// assert!((hit.point.z + 2.9).abs() < 1e-12);
    /// assert_eq!(t.probe(&Point3::new(9.0, 0.0, 0.1), 1.0).unwrap().distance_m, 0.1);
    /// # Ok::<(), hopswarm_terrain::TerrainError>(())
    /// ```
    pub fn new(
        centre: Point3<f64>,
        up: Vector3<f64>,
        radius_m: f64,
        depth_to_diameter: f64,
    ) -> Result<Bowl, TerrainError> {
        let bad = |why: String| Err(TerrainError::BadBowl(why));
        if !centre.coords.iter().all(|x| x.is_finite()) {
            return bad(format!("centre ({}, {}, {}) m is not finite", centre.x, centre.y, centre.z));
        }
        let Some(up) = Unit::try_new(up, 0.0).filter(|_| up.iter().all(|x| x.is_finite())) else {
            return bad(format!("up ({}, {}, {}) is not a finite non-zero vector", up.x, up.y, up.z));
        };
        if !(radius_m.is_finite() && radius_m > 0.0) {
            return bad(format!("radius {radius_m} m must be > 0 and finite"));
        }
        if !(depth_to_diameter > 0.0 && depth_to_diameter <= 0.5) {
            return bad(format!("depth-to-diameter ratio {depth_to_diameter} must be in (0, 0.5]"));
        }
        let depth_m = depth_to_diameter * 2.0 * radius_m;
        let sphere_radius_m = (radius_m * radius_m + depth_m * depth_m) / (2.0 * depth_m);
        let sphere_centre = centre + up.as_ref() * (sphere_radius_m - depth_m);
        Ok(Bowl { centre, up, radius_m, depth_m, sphere_centre, sphere_radius_m })
    }

    /// The crater centre on the original surface, m.
    pub fn centre(&self) -> Point3<f64> {
        self.centre
    }

    /// The outward direction at the centre (unit).
    pub fn up(&self) -> Unit<Vector3<f64>> {
        self.up
    }

    /// Rim radius `R`, m.
    pub fn radius_m(&self) -> f64 {
        self.radius_m
    }

    /// Depth `d` of the floor below the centre, m.
    pub fn depth_m(&self) -> f64 {
        self.depth_m
    }

    /// Depth over diameter, `d / 2R`.
    pub fn depth_to_diameter(&self) -> f64 {
        self.depth_m / (2.0 * self.radius_m)
    }

    /// Centre `k` of the removed ball, m.
    pub fn sphere_centre(&self) -> Point3<f64> {
        self.sphere_centre
    }

    /// Radius `Rs` of the removed ball, m.
    pub fn sphere_radius_m(&self) -> f64 {
        self.sphere_radius_m
    }

    /// `Rs - |p - k|`: the signed distance from `p` to the outside of the removed ball (positive
    /// inside the ball), m.
    pub fn cavity_m(&self, p: &Point3<f64>) -> f64 {
        self.sphere_radius_m - (p - self.sphere_centre).norm()
    }

    /// The sphere's point nearest `p` and the new solid's outward normal there (towards `k`).
    fn on_sphere(&self, p: &Point3<f64>) -> (Point3<f64>, Unit<Vector3<f64>>) {
        // From the centre itself every sphere point is nearest: take the floor's lowest point.
        let out = Unit::try_new(p - self.sphere_centre, 0.0).unwrap_or(-self.up);
        (self.sphere_centre + out.as_ref() * self.sphere_radius_m, -out)
    }
}

/// A terrain with a [`Bowl`] cut out of it (see the module docs).
#[derive(Clone, Debug)]
pub struct Cratered {
    base: Arc<dyn Terrain>,
    bowl: Bowl,
}

impl Cratered {
    /// `base` with `bowl` removed.
    pub fn new(base: Arc<dyn Terrain>, bowl: Bowl) -> Cratered {
        Cratered { base, bowl }
    }

    /// The terrain before the impact.
    pub fn base(&self) -> &Arc<dyn Terrain> {
        &self.base
    }

    /// The crater.
    pub fn bowl(&self) -> &Bowl {
        &self.bowl
    }

    /// Whether `p` is inside the base solid (the base's probe is inside-exact).
    fn inside_base(&self, p: &Point3<f64>) -> bool {
        self.base.probe(p, 0.0).is_some_and(|s| s.distance_m <= 0.0)
    }

    /// The hit where the ray leaves the removed ball at `t1` (<= `max_dist_m`): the sphere when
    /// the exit point is in the base solid, else the base's next crossing after it.
    fn after_ball(&self, origin: &Point3<f64>, dir: &Unit<Vector3<f64>>, t1: f64, max_dist_m: f64) -> Option<RayHit> {
        if t1 > max_dist_m {
            return None;
        }
        let q = origin + dir.as_ref() * t1;
        if self.inside_base(&q) {
            let (_, normal) = self.bowl.on_sphere(&q);
            return Some(RayHit { distance_m: t1, point: q, normal });
        }
        // Outside the ball for good (it is convex): the next entry into the base solid.
        self.base
            .surface_along(&q, dir, max_dist_m - t1)
            .map(|h| RayHit { distance_m: t1 + h.distance_m, ..h })
            .filter(|h| h.distance_m <= max_dist_m)
    }
}

impl Terrain for Cratered {
    fn probe(&self, p: &Point3<f64>, max_dist_m: f64) -> Option<SurfaceProbe> {
        let cavity = self.bowl.cavity_m(p);
        // Deep in the removed ball: farther than the limit from any solid (the difference is at
        // least `cavity`).
        if cavity > max_dist_m.max(0.0) {
            return None;
        }
        let base = self.base.probe(p, max_dist_m)?;
        if cavity > base.distance_m {
            let (point, normal) = self.bowl.on_sphere(p);
            Some(SurfaceProbe { distance_m: cavity, normal, point })
        } else {
            Some(base)
        }
    }

    fn gravity(&self, p: &Point3<f64>) -> GravityAt {
        self.base.gravity(p)
    }

    fn spin(&self) -> Vector3<f64> {
        self.base.spin()
    }

    fn effective_gravity(&self, p: &Point3<f64>) -> Vector3<f64> {
        self.base.effective_gravity(p)
    }

    /// Exact: the sphere's roots split the ray into before, inside and after the removed ball;
    /// before it the base's first crossing counts, inside it nothing is solid, at its exit the
    /// sphere counts if the exit point is in the base solid, after it the base's next crossing.
    fn surface_along(&self, origin: &Point3<f64>, dir: &Unit<Vector3<f64>>, max_dist_m: f64) -> Option<RayHit> {
        let b = &self.bowl;
        let oc = origin - b.sphere_centre;
        let half_b = oc.dot(dir);
        let c = oc.norm_squared() - b.sphere_radius_m * b.sphere_radius_m;
        let disc = half_b * half_b - c;
        let span = (disc > 0.0).then(|| (-half_b - disc.sqrt(), -half_b + disc.sqrt())).filter(|&(_, t1)| t1 > 0.0);
        let Some((t0, t1)) = span else {
            return self.base.surface_along(origin, dir, max_dist_m);
        };
        if t0 < 0.0 {
            // The origin is inside the removed ball: nothing is solid before the exit.
            return self.after_ball(origin, dir, t1, max_dist_m);
        }
        let first = self.base.surface_along(origin, dir, max_dist_m);
        if let Some(h) = first.filter(|h| h.distance_m < t0) {
            return Some(h); // a crossing of the base surface outside the ball
        }
        // No base crossing before the ball: the ray is where the origin is until `t0`.
        if self.inside_base(origin) {
            if t0 > max_dist_m {
                return None;
            }
            let q = origin + dir.as_ref() * t0;
            let (_, normal) = b.on_sphere(&q);
            return Some(RayHit { distance_m: t0, point: q, normal });
        }
        self.after_ball(origin, dir, t1, max_dist_m)
    }

    /// The base's plane when, for every `p` of the ball, the base's distance (at least the
    /// plane's distance of `centre` less `radius_m`) exceeds the cavity term (at most
    /// `Rs - |centre - k| + radius_m`) by the margin: the probe then answers the base's very bits.
    fn local_plane(&self, centre: &Point3<f64>, radius_m: f64) -> Option<LocalPlane> {
        let plane = self.base.local_plane(centre, radius_m)?;
        let lowest_base = plane.distance_m(centre) - radius_m;
        let highest_cavity = self.bowl.cavity_m(centre) + radius_m;
        (highest_cavity + PLANE_MARGIN_M < lowest_base).then_some(plane)
    }

    fn bounds(&self) -> Option<Bounds> {
        self.base.bounds()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::FlatTerrain;

    #[test]
    fn bowl_geometry_and_validation() {
        let b = Bowl::new(Point3::new(1.0, 2.0, 3.0), Vector3::new(0.0, 0.0, 2.0), 5.0, 0.2).unwrap();
        assert_eq!(b.depth_m(), 2.0);
        assert_eq!(b.sphere_radius_m(), 7.25);
        assert_eq!(b.sphere_centre(), Point3::new(1.0, 2.0, 8.25));
        assert!((b.depth_to_diameter() - 0.2).abs() < 1e-15);
        // The sphere meets the tangent plane on the rim circle and reaches d below the centre.
        assert!(b.cavity_m(&Point3::new(6.0, 2.0, 3.0)).abs() < 1e-14);
        assert!(b.cavity_m(&Point3::new(1.0, 2.0, 1.0)).abs() < 1e-14);
        let hemi = Bowl::new(Point3::origin(), Vector3::z(), 5.0, 0.5).unwrap();
        assert_eq!((hemi.sphere_radius_m(), hemi.sphere_centre()), (5.0, Point3::origin()));
        for (r, dd) in [(0.0, 0.2), (-1.0, 0.2), (f64::NAN, 0.2), (5.0, 0.0), (5.0, 0.51), (5.0, f64::NAN)] {
            let e = Bowl::new(Point3::origin(), Vector3::z(), r, dd).unwrap_err();
            assert!(e.to_string().starts_with("crater bowl: "), "{e}");
        }
        assert!(Bowl::new(Point3::origin(), Vector3::zeros(), 5.0, 0.2).is_err());
        assert!(Bowl::new(Point3::new(f64::INFINITY, 0.0, 0.0), Vector3::z(), 5.0, 0.2).is_err());
    }

    #[test]
    fn probe_at_the_sphere_centre_names_the_floor() {
        let bowl = Bowl::new(Point3::origin(), Vector3::z(), 5.0, 0.5).unwrap();
        let t = Cratered::new(Arc::new(FlatTerrain::new(1e-3)), bowl);
        let s = t.probe(&Point3::origin(), 10.0).unwrap();
        assert_eq!((s.distance_m, s.point, *s.normal), (5.0, Point3::new(0.0, 0.0, -5.0), Vector3::z()));
        // Deep in the ball beyond the limit: None without asking the base.
        assert!(t.probe(&Point3::origin(), 4.0).is_none());
        assert!(t.bounds().is_none());
    }
}
