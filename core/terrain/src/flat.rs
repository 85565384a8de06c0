//! `flat`: an infinite horizontal plate `z = 0` (solid below) with uniform gravity `-g z`,
//! for reproducing the paper's mobility studies (Sec. 5) at its test gravity, optionally with
//! boulders on it (the terrain is then the union of the half-space and the spheres; see
//! [`Boulders`] for the probe's contract on a union).

use nalgebra::{Point3, Unit, Vector3};

use crate::{Boulders, GravityAt, LocalPlane, RayHit, SurfaceProbe, Terrain};

/// A plate at `z = 0` with the solid below and uniform gravity `(0, 0, -g)`, no spin.
#[derive(Clone, Debug, PartialEq)]
pub struct FlatTerrain {
    g_m_s2: f64,
    boulders: Boulders,
}

impl FlatTerrain {
    /// A bare plate with gravity of magnitude `g_m_s2` (m/s^2, finite and >= 0).
    pub fn new(g_m_s2: f64) -> FlatTerrain {
        assert!(g_m_s2.is_finite() && g_m_s2 >= 0.0, "flat terrain gravity must be finite and >= 0, got {g_m_s2}");
        FlatTerrain { g_m_s2, boulders: Boulders::empty() }
    }

    /// The same plate with `boulders` (replacing any it had).
    pub fn with_boulders(mut self, boulders: Boulders) -> FlatTerrain {
        self.boulders = boulders;
        self
    }

    /// Magnitude of gravity, m/s^2.
    pub fn g_m_s2(&self) -> f64 {
        self.g_m_s2
    }

    /// The boulders on the plate.
    pub fn boulders(&self) -> &Boulders {
        &self.boulders
    }
}

impl Terrain for FlatTerrain {
    fn probe(&self, p: &Point3<f64>, max_dist_m: f64) -> Option<SurfaceProbe> {
        let plate = (p.z <= max_dist_m).then(|| SurfaceProbe {
            distance_m: p.z,
            normal: Vector3::z_axis(),
            point: Point3::new(p.x, p.y, 0.0),
        });
        let below = plate.map_or(max_dist_m, |s| s.distance_m);
        self.boulders.nearest(p, below).or(plate)
    }

    /// The plate `z = 0` when no boulder is within reach of the ball: for `p` in the ball the
    /// plate's distance is at most `centre.z + radius_m`, a boulder's at least its distance from
    /// `centre` less `radius_m`. The plane (origin, `+z`) gives the probe's very bits.
    fn local_plane(&self, centre: &Point3<f64>, radius_m: f64) -> Option<LocalPlane> {
        if !(centre.coords.iter().all(|x| x.is_finite()) && radius_m.is_finite() && radius_m >= 0.0) {
            return None;
        }
        let clear = centre.z + 2.0 * radius_m + PLANE_MARGIN_M;
        self.boulders
            .nearest(centre, clear)
            .is_none()
            .then(|| LocalPlane { point: Point3::origin(), normal: Vector3::z_axis() })
    }

    fn gravity(&self, p: &Point3<f64>) -> GravityAt {
        GravityAt { potential: -self.g_m_s2 * p.z, accel: Vector3::new(0.0, 0.0, -self.g_m_s2) }
    }

    fn spin(&self) -> Vector3<f64> {
        Vector3::zeros()
    }

    fn surface_along(&self, origin: &Point3<f64>, dir: &Unit<Vector3<f64>>, max_dist_m: f64) -> Option<RayHit> {
        let t = -origin.z / dir.z;
        let plate = (t.is_finite() && t >= 0.0 && t <= max_dist_m).then(|| RayHit {
            distance_m: t,
            point: Point3::new(origin.x + t * dir.x, origin.y + t * dir.y, 0.0),
            normal: Vector3::z_axis(),
        });
        let reach = plate.map_or(max_dist_m, |h| h.distance_m);
        match self.boulders.cast(origin, dir, reach) {
            Some(b) if plate.is_none_or(|m| b.distance_m < m.distance_m) => Some(b),
            _ => plate,
        }
    }
}

/// Clearance kept between a local plane's ball and anything else, m (far above rounding).
pub(crate) const PLANE_MARGIN_M: f64 = 1e-6;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Boulder;

    #[test]
    fn local_plane_is_the_plate_away_from_boulders() {
        let b = Boulders::new(vec![Boulder { centre: Point3::new(0.0, 0.0, 0.3), radius_m: 0.5 }]).unwrap();
        let t = FlatTerrain::new(1e-3).with_boulders(b);
        let plane = t.local_plane(&Point3::new(3.0, 0.0, 0.1), 0.3).unwrap();
        for p in [Point3::new(3.2, 0.1, -0.1), Point3::new(2.8, -0.1, 0.3)] {
            assert_eq!(plane.probe(&p, 0.05), t.probe(&p, 0.05));
            assert_eq!(plane.probe(&p, 1.0), t.probe(&p, 1.0));
        }
        // A ball reaching the boulder: no plane.
        assert!(t.local_plane(&Point3::new(1.0, 0.0, 0.1), 0.3).is_none());
        assert!(t.local_plane(&Point3::new(0.0, 0.0, 2.0), 0.3).is_none());
    }

    #[test]
    fn probe_is_the_height_above_the_plate() {
        let t = FlatTerrain::new(1e-3);
        let s = t.probe(&Point3::new(1.0, 2.0, -0.25), 0.1).unwrap();
        assert_eq!(s.distance_m, -0.25);
        assert_eq!(s.point, Point3::new(1.0, 2.0, 0.0));
        assert!(t.probe(&Point3::new(0.0, 0.0, 0.5), 0.1).is_none());
        assert_eq!(t.effective_gravity(&Point3::new(3.0, 0.0, 1.0)), Vector3::new(0.0, 0.0, -1e-3));
    }

    #[test]
    fn boulders_on_the_plate_are_part_of_the_ground() {
        let b = Boulders::new(vec![Boulder { centre: Point3::new(0.0, 0.0, 0.3), radius_m: 0.5 }]).unwrap();
        let t = FlatTerrain::new(1e-3).with_boulders(b);
        // Above the boulder's top (z = 0.8): the boulder is nearer than the plate.
        let s = t.probe(&Point3::new(0.0, 0.0, 1.0), 2.0).unwrap();
        assert!((s.distance_m - 0.2).abs() < 1e-15 && *s.normal == Vector3::z());
        // Inside the boulder above the plate: negative, normal out of the sphere.
        let s = t.probe(&Point3::new(0.4, 0.0, 0.3), 2.0).unwrap();
        assert!((s.distance_m + 0.1).abs() < 1e-15 && *s.normal == Vector3::x());
        // Far from the boulder: the plate.
        assert_eq!(t.probe(&Point3::new(5.0, 0.0, 0.1), 2.0).unwrap().distance_m, 0.1);
        // Nothing within max_dist: None.
        assert!(t.probe(&Point3::new(0.0, 0.0, 3.0), 2.0).is_none());
        // Ray down onto the boulder's top, and onto the plate beside it.
        let down = -Vector3::z_axis();
        let h = t.surface_along(&Point3::new(0.0, 0.0, 10.0), &down, 100.0).unwrap();
        assert!((h.distance_m - 9.2).abs() < 1e-12);
        let h = t.surface_along(&Point3::new(2.0, 0.0, 10.0), &down, 100.0).unwrap();
        assert_eq!((h.distance_m, h.point), (10.0, Point3::new(2.0, 0.0, 0.0)));
        assert!(t.surface_along(&Point3::new(2.0, 0.0, 10.0), &Vector3::z_axis(), 100.0).is_none());
    }
}
