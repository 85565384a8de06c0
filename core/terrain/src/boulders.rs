//! Boulders: spheres partly embedded in the surface, obstacles for contact.
//!
//! A terrain with boulders is the union of its ground (plate or mesh) and the spheres. For that
//! union, [`Boulders::nearest`] gives the part the probe needs: the sphere surface nearest to a
//! point. Combined with the ground's probe by taking the smaller signed distance, the result is
//! exact outside the union (the nearest surface point of the union, whose distance is the
//! smallest of the members'), and inside it the sign is right and the depth is that of the
//! deepest member (a lower bound on the depth below the union's surface, exact where only one
//! member contains the point).
//!
//! [`Boulders::scatter`] places a seeded random set on any terrain: centres drawn uniformly on
//! a disc in the local tangent plane around a point, dropped onto the surface along the local
//! vertical with [`Terrain::surface_along`], then set so each sphere's lowest point along the
//! surface normal is `sink_fraction` of its radius below the surface. Same spec and terrain,
//! same boulders (bits), via the fixed [`SplitMix64`] generator.
//!
//! Units: metres; frame: the terrain frame.

use nalgebra::{Point3, Unit, Vector3};

use crate::site::tangent_basis;
use crate::{RayHit, SurfaceProbe, Terrain, TerrainError};
use hopswarm_rng::SplitMix64;

/// One spherical boulder.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Boulder {
    /// Centre, m, terrain frame.
    pub centre: Point3<f64>,
    /// Radius, m (> 0).
    pub radius_m: f64,
}

/// A validated set of boulders, kept sorted by centre `x` (then `y`, `z`, radius) so nearest
/// queries scan only a window.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Boulders {
    list: Vec<Boulder>,
    max_radius_m: f64,
}

/// A request for [`Boulders::scatter`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scatter {
    /// Centre of the patch, m (near the surface; the local vertical is taken here).
    pub around: Point3<f64>,
    /// Radius of the disc (in the local tangent plane) the boulders are dropped onto, m (> 0).
    pub radius_m: f64,
    /// Number of boulders.
    pub count: usize,
    /// Boulder radii are uniform in `[radius_min_m, radius_max_m]` (0 < min <= max).
    pub radius_min_m: f64,
    /// See `radius_min_m`.
    pub radius_max_m: f64,
    /// Depth of each sphere's lowest point below the surface (along the surface normal at the
    /// drop point), as a fraction of its radius, in `[0, 1]`: 0 touches, 1 puts the centre on the
    /// surface.
    pub sink_fraction: f64,
    /// Seed of the generator.
    pub seed: u64,
}

impl Boulders {
    /// No boulders.
    pub fn empty() -> Boulders {
        Boulders::default()
    }

    /// Validates (finite centres, radii > 0 and finite) and sorts `list`.
    pub fn new(mut list: Vec<Boulder>) -> Result<Boulders, TerrainError> {
        for (index, b) in list.iter().enumerate() {
            let c = b.centre;
            if !(c.coords.iter().all(|x| x.is_finite()) && b.radius_m.is_finite() && b.radius_m > 0.0) {
                return Err(TerrainError::BadBoulder { index, x_m: c.x, y_m: c.y, z_m: c.z, radius_m: b.radius_m });
            }
        }
        list.sort_by(|a, b| {
            let ka = [a.centre.x, a.centre.y, a.centre.z, a.radius_m];
            let kb = [b.centre.x, b.centre.y, b.centre.z, b.radius_m];
            ka.iter().zip(&kb).map(|(x, y)| x.total_cmp(y)).find(|o| o.is_ne()).unwrap_or(std::cmp::Ordering::Equal)
        });
        let max_radius_m = list.iter().map(|b| b.radius_m).fold(0.0, f64::max);
        Ok(Boulders { list, max_radius_m })
    }

    /// The boulders of both sets.
    pub fn merged(&self, other: &Boulders) -> Boulders {
        let list = self.list.iter().chain(&other.list).copied().collect();
        Boulders::new(list).expect("both sets were validated")
    }

    /// The boulders, sorted by centre `x`.
    pub fn as_slice(&self) -> &[Boulder] {
        &self.list
    }

    /// Number of boulders.
    pub fn len(&self) -> usize {
        self.list.len()
    }

    /// No boulders?
    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    /// Largest radius, m (0 when empty).
    pub fn max_radius_m(&self) -> f64 {
        self.max_radius_m
    }

    /// The sphere surface nearest to `p` among the boulders whose signed distance is below
    /// `below_m` (`f64::INFINITY` for all), or `None`. Ties go to the first in sorted order.
    /// At a boulder's exact centre the normal is `+z`.
    pub fn nearest(&self, p: &Point3<f64>, below_m: f64) -> Option<SurfaceProbe> {
        if self.list.is_empty() {
            return None;
        }
        // |p - c| - r < below  implies  |p.x - c.x| < below + r_max.
        let reach = below_m + self.max_radius_m;
        if reach <= 0.0 {
            return None;
        }
        let (lo, hi) = if reach.is_finite() {
            let lo = self.list.partition_point(|b| b.centre.x <= p.x - reach);
            let hi = self.list.partition_point(|b| b.centre.x < p.x + reach);
            (lo, hi)
        } else {
            (0, self.list.len())
        };
        let mut best: Option<(f64, usize, f64)> = None; // (signed distance, index, |p - c|)
        for (k, b) in self.list[lo..hi].iter().enumerate() {
            let r = (p - b.centre).norm();
            let d = r - b.radius_m;
            if d < below_m && best.is_none_or(|x| d < x.0) {
                best = Some((d, lo + k, r));
            }
        }
        let (d, i, r) = best?;
        let b = &self.list[i];
        let normal = if r > 0.0 { Unit::new_unchecked((p - b.centre) / r) } else { Vector3::z_axis() };
        Some(SurfaceProbe { distance_m: d, normal, point: b.centre + normal.as_ref() * b.radius_m })
    }

    /// The first sphere surface crossed by the ray `origin + t dir`, `0 <= t <= max_dist_m`.
    pub fn cast(&self, origin: &Point3<f64>, dir: &Unit<Vector3<f64>>, max_dist_m: f64) -> Option<RayHit> {
        let mut best: Option<(f64, usize)> = None;
        for (i, b) in self.list.iter().enumerate() {
            let oc = origin - b.centre;
            let half_b = oc.dot(dir);
            let c = oc.norm_squared() - b.radius_m * b.radius_m;
            let disc = half_b * half_b - c;
            if disc < 0.0 {
                continue;
            }
            let sq = disc.sqrt();
            let (t0, t1) = (-half_b - sq, -half_b + sq);
            let t = if t0 >= 0.0 { t0 } else { t1 };
            if t >= 0.0 && t <= max_dist_m && best.is_none_or(|x| t < x.0) {
                best = Some((t, i));
            }
        }
        let (t, i) = best?;
        let b = &self.list[i];
        let point = origin + dir.as_ref() * t;
        let n = point - b.centre;
        let normal = Unit::try_new(n, 0.0).unwrap_or(Vector3::z_axis());
        Some(RayHit { distance_m: t, point, normal })
    }

    /// A seeded random set on `terrain` (see the module docs). Fails on an invalid spec, where
    /// the local vertical is undefined (no gravity and no surface near `around`), or when a drop
    /// ray misses the surface.
    ///
    /// ```
    /// use hopswarm_terrain::{Boulders, FlatTerrain, Scatter, Terrain};
    /// use nalgebra::Point3;
    ///
    /// let plate = FlatTerrain::new(1e-3);
    /// let spec = Scatter {
    ///     around: Point3::origin(),
    ///     radius_m: 20.0,
    ///     count: 10,
    ///     radius_min_m: 0.2,
    ///     radius_max_m: 1.0,
    ///     sink_fraction: 0.3,
    ///     seed: 7,
    /// };
    /// let boulders = Boulders::scatter(&plate, &spec)?;
    /// assert_eq!(boulders, Boulders::scatter(&plate, &spec)?); // seeded
    /// let b = boulders.as_slice()[0];
    /// assert!((b.centre.z - 0.7 * b.radius_m).abs() < 1e-12); // 30 % of the radius sunk
    /// let rocky = plate.with_boulders(boulders);
    /// let top = b.centre + nalgebra::Vector3::z() * b.radius_m;
    /// assert!(rocky.probe(&top, 0.1).unwrap().distance_m.abs() < 1e-12);
    /// # Ok::<(), hopswarm_terrain::TerrainError>(())
    /// ```
    pub fn scatter<T: Terrain + ?Sized>(terrain: &T, spec: &Scatter) -> Result<Boulders, TerrainError> {
        check_scatter(spec)?;
        let up = local_up(terrain, &spec.around)?;
        let (east, north) = tangent_basis(&up, &terrain.spin());
        let drop_height_m = 2.0 * spec.radius_m + 4.0 * spec.radius_max_m + 1.0;
        let down = -up;
        let mut rng = SplitMix64(spec.seed);
        let mut list = Vec::with_capacity(spec.count);
        for _ in 0..spec.count {
            let radius_m = rng.range(spec.radius_min_m, spec.radius_max_m);
            let rho = spec.radius_m * rng.unit().sqrt();
            let phi = std::f64::consts::TAU * rng.unit();
            let offset = east.as_ref() * (rho * phi.cos()) + north.as_ref() * (rho * phi.sin());
            let start = spec.around + offset + up.as_ref() * drop_height_m;
            let hit = terrain.surface_along(&start, &down, 4.0 * drop_height_m).ok_or_else(|| {
                TerrainError::BadScatter(format!(
                    "no surface below ({:.3}, {:.3}, {:.3}) m: the patch radius {} m reaches off the body",
                    start.x, start.y, start.z, spec.radius_m
                ))
            })?;
            let centre = hit.point + hit.normal.as_ref() * ((1.0 - spec.sink_fraction) * radius_m);
            list.push(Boulder { centre, radius_m });
        }
        Boulders::new(list)
    }
}

#[allow(clippy::neg_cmp_op_on_partial_ord)] // NaN must fail the checks
fn check_scatter(s: &Scatter) -> Result<(), TerrainError> {
    let bad = |why: String| Err(TerrainError::BadScatter(why));
    if !s.around.coords.iter().all(|x| x.is_finite()) {
        return bad(format!("around {:?} is not finite", s.around.coords.as_slice()));
    }
    if !(s.radius_m.is_finite() && s.radius_m > 0.0) {
        return bad(format!("patch radius {} m must be > 0 and finite", s.radius_m));
    }
    if !(s.radius_min_m > 0.0 && s.radius_min_m <= s.radius_max_m && s.radius_max_m.is_finite()) {
        return bad(format!(
            "boulder radii [{}, {}] m must satisfy 0 < min <= max, finite",
            s.radius_min_m, s.radius_max_m
        ));
    }
    if !(0.0..=1.0).contains(&s.sink_fraction) {
        return bad(format!("sink fraction {} must be in [0, 1]", s.sink_fraction));
    }
    Ok(())
}

/// `-effective_gravity` normalised at `p`, or the surface normal there when gravity vanishes.
pub(crate) fn local_up<T: Terrain + ?Sized>(terrain: &T, p: &Point3<f64>) -> Result<Unit<Vector3<f64>>, TerrainError> {
    if let Some(up) = Unit::try_new(-terrain.effective_gravity(p), 0.0) {
        if up.iter().all(|x| x.is_finite()) {
            return Ok(up);
        }
    }
    terrain.probe(p, f64::INFINITY).map(|s| s.normal).ok_or_else(|| {
        TerrainError::BadScatter(format!("no local vertical at ({}, {}, {}) m: no gravity, no surface", p.x, p.y, p.z))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two() -> Boulders {
        Boulders::new(vec![
            Boulder { centre: Point3::new(5.0, 0.0, 0.0), radius_m: 1.0 },
            Boulder { centre: Point3::new(0.0, 0.0, 0.0), radius_m: 2.0 },
        ])
        .unwrap()
    }

    #[test]
    fn nearest_sphere_and_window() {
        let b = two();
        assert_eq!(b.as_slice()[0].radius_m, 2.0, "sorted by x");
        let s = b.nearest(&Point3::new(3.0, 0.0, 0.0), f64::INFINITY).unwrap();
        assert_eq!(s.distance_m, 1.0);
        assert_eq!(s.point, Point3::new(2.0, 0.0, 0.0));
        let s = b.nearest(&Point3::new(5.0, 0.0, 0.5), 10.0).unwrap();
        assert_eq!(s.distance_m, -0.5);
        assert_eq!(*s.normal, Vector3::z());
        assert!(b.nearest(&Point3::new(0.0, 10.0, 0.0), 7.9).is_none());
        assert!(b.nearest(&Point3::new(0.0, 10.0, 0.0), 8.1).is_some());
        // At a centre: finite, +z.
        let s = b.nearest(&Point3::new(0.0, 0.0, 0.0), 1.0).unwrap();
        assert_eq!((s.distance_m, *s.normal), (-2.0, Vector3::z()));
    }

    #[test]
    fn ray_enters_first_sphere() {
        let b = two();
        let h = b.cast(&Point3::new(-10.0, 0.0, 0.0), &Vector3::x_axis(), 100.0).unwrap();
        assert_eq!(h.distance_m, 8.0);
        assert_eq!(*h.normal, -Vector3::x());
        // From inside: the exit point.
        let h = b.cast(&Point3::new(0.0, 0.0, 0.0), &Vector3::x_axis(), 100.0).unwrap();
        assert_eq!(h.distance_m, 2.0);
        assert!(b.cast(&Point3::new(-10.0, 0.0, 0.0), &Vector3::x_axis(), 7.0).is_none());
    }

    #[test]
    fn bad_boulders_are_rejected() {
        let e = Boulders::new(vec![Boulder { centre: Point3::origin(), radius_m: 0.0 }]).unwrap_err();
        assert!(e.to_string().starts_with("boulder 0:"), "{e}");
    }
}
