//! The site frame: a local tangent-plane chart of a terrain, for the 2-D swarm planner.
//!
//! A [`SiteFrame`] is an origin on the surface and a right-handed orthonormal basis
//! (east, north, up):
//! - origin: for a bounded terrain, the outermost surface point along the site direction from
//!   the terrain's centre ([`Terrain::bounds`]); for an unbounded one (`flat`), the terrain
//!   frame's origin;
//! - up: the local vertical, `-effective_gravity` normalised at the origin (spin included); where
//!   gravity vanishes, the surface normal at the origin;
//! - east: `spin x up` normalised (the direction the ground moves, as on Earth); where that is
//!   undefined (no spin, or a site on the spin axis), the terrain `x` axis projected onto the
//!   tangent plane (or `y` when `x` is vertical); north = up x east.
//!
//! Map coordinates `[x_m, y_m]` are metres east and north in the plane through the origin
//! normal to up; height is metres along up. On `FlatTerrain` with gravity, the chart is the
//! identity: map `(x, y)` and height are the terrain `x`, `y`, `z`.

use nalgebra::{Matrix3, Point3, Rotation3, Unit, Vector3};

use crate::boulders::local_up;
use crate::{Terrain, TerrainError};

/// A local tangent-plane chart (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SiteFrame {
    origin: Point3<f64>,
    terrain_from_map: Rotation3<f64>,
    /// Height above the chart plane from which `surface_below` casts down, m (plus |xy|).
    clear_height_m: f64,
}

/// How high above the chart plane `surface_below` starts on an unbounded terrain, m.
const UNBOUNDED_CLEAR_HEIGHT_M: f64 = 1000.0;

impl SiteFrame {
    /// The chart of `terrain` at the site in `direction` (terrain frame, any non-zero length)
    /// from the terrain's centre. Fails when the direction is zero or not finite, or no surface
    /// lies along it.
    ///
    /// ```
    /// use hopswarm_terrain::{FlatTerrain, SiteFrame};
    /// use nalgebra::{Point3, Vector3};
    ///
    /// let plate = FlatTerrain::new(1e-3);
    /// let site = SiteFrame::new(&plate, &Vector3::z())?;
    /// assert_eq!(site.to_map(&Point3::new(2.0, -1.0, 0.5)), ([2.0, -1.0], 0.5));
    /// let (ground, normal) = site.surface_below(&plate, [2.0, -1.0]).unwrap();
    /// assert_eq!((ground, *normal), (Point3::new(2.0, -1.0, 0.0), Vector3::z()));
    /// # Ok::<(), hopswarm_terrain::TerrainError>(())
    /// ```
    pub fn new<T: Terrain + ?Sized>(terrain: &T, direction: &Vector3<f64>) -> Result<SiteFrame, TerrainError> {
        let bad = || TerrainError::BadDirection(direction.x, direction.y, direction.z);
        if !direction.iter().all(|x| x.is_finite()) {
            return Err(bad());
        }
        let dir = Unit::try_new(*direction, 0.0).ok_or_else(bad)?;
        match terrain.bounds() {
            Some(b) => {
                let out = b.radius_m * 1.01 + 1.0;
                let start = b.centre + dir.as_ref() * out;
                let hit = terrain
                    .surface_along(&start, &-dir, 2.0 * out)
                    .ok_or(TerrainError::NoSurface(dir.x, dir.y, dir.z))?;
                let clear = (hit.point - b.centre).norm() + b.radius_m + 1.0;
                SiteFrame::at(terrain, hit.point, clear)
            }
            None => SiteFrame::at(terrain, Point3::origin(), UNBOUNDED_CLEAR_HEIGHT_M),
        }
    }

    /// The chart with its origin at `origin` (normally a surface point); `clear_height_m` is how
    /// far above the chart plane [`SiteFrame::surface_below`] starts its downward rays (plus the
    /// map distance from the origin), so it must clear the terrain.
    pub fn at<T: Terrain + ?Sized>(
        terrain: &T,
        origin: Point3<f64>,
        clear_height_m: f64,
    ) -> Result<SiteFrame, TerrainError> {
        let up = local_up(terrain, &origin)?;
        let (east, north) = tangent_basis(&up, &terrain.spin());
        let m = Matrix3::from_columns(&[east.into_inner(), north.into_inner(), up.into_inner()]);
        Ok(SiteFrame { origin, terrain_from_map: Rotation3::from_matrix_unchecked(m), clear_height_m })
    }

    /// The chart's origin, terrain frame, m.
    pub fn origin(&self) -> Point3<f64> {
        self.origin
    }

    /// Rotation from map axes (east, north, up) to terrain axes: its columns are east, north, up.
    pub fn terrain_from_map(&self) -> Rotation3<f64> {
        self.terrain_from_map
    }

    /// East, terrain frame.
    pub fn east(&self) -> Unit<Vector3<f64>> {
        Unit::new_unchecked(self.terrain_from_map.matrix().column(0).into_owned())
    }

    /// North, terrain frame.
    pub fn north(&self) -> Unit<Vector3<f64>> {
        Unit::new_unchecked(self.terrain_from_map.matrix().column(1).into_owned())
    }

    /// Up (the local vertical at the origin), terrain frame.
    pub fn up(&self) -> Unit<Vector3<f64>> {
        Unit::new_unchecked(self.terrain_from_map.matrix().column(2).into_owned())
    }

    /// Map coordinates `[east_m, north_m]` and height above the chart plane (m) of a terrain
    /// point.
    pub fn to_map(&self, p_terrain: &Point3<f64>) -> ([f64; 2], f64) {
        let d = p_terrain - self.origin;
        ([d.dot(&self.east()), d.dot(&self.north())], d.dot(&self.up()))
    }

    /// The terrain point at map coordinates `xy` and `height_m` above the chart plane.
    pub fn from_map(&self, xy: [f64; 2], height_m: f64) -> Point3<f64> {
        self.origin + self.east().as_ref() * xy[0] + self.north().as_ref() * xy[1] + self.up().as_ref() * height_m
    }

    /// The outermost surface point straight below map point `xy` (a ray along `-up` from high
    /// above) and the outward normal there, or `None` when the ray misses the terrain.
    pub fn surface_below<T: Terrain + ?Sized>(
        &self,
        terrain: &T,
        xy: [f64; 2],
    ) -> Option<(Point3<f64>, Unit<Vector3<f64>>)> {
        let h = self.clear_height_m + xy[0].hypot(xy[1]);
        let start = self.from_map(xy, h);
        let reach = match terrain.bounds() {
            Some(b) => 2.0 * h + 2.0 * b.radius_m,
            None => 2.0 * h,
        };
        terrain.surface_along(&start, &-self.up(), reach).map(|hit| (hit.point, hit.normal))
    }
}

/// East and north for `up` (see the module docs), right-handed: east x north = up.
pub(crate) fn tangent_basis(up: &Unit<Vector3<f64>>, spin: &Vector3<f64>) -> (Unit<Vector3<f64>>, Unit<Vector3<f64>>) {
    const MIN_SIN: f64 = 1e-6;
    let w = spin.norm();
    let from_spin = (w > 0.0).then(|| spin.cross(up) / w).filter(|e| e.norm() > MIN_SIN);
    let east = from_spin.unwrap_or_else(|| {
        let x = Vector3::x();
        let ex = x - up.as_ref() * up.dot(&x);
        if ex.norm() > MIN_SIN {
            ex
        } else {
            let y = Vector3::y();
            y - up.as_ref() * up.dot(&y)
        }
    });
    let east = Unit::new_normalize(east);
    let north = Unit::new_normalize(up.cross(&east));
    (east, north)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn basis_is_right_handed_and_east_follows_the_spin() {
        let up = Unit::new_normalize(Vector3::new(1.0, 0.0, 0.2));
        let (e, n) = tangent_basis(&up, &Vector3::new(0.0, 0.0, 1e-4));
        assert!((e.cross(&n) - up.as_ref()).norm() < 1e-15);
        assert!((e.as_ref() - Vector3::y()).norm() < 1e-15);
        // On the spin axis: falls back to x.
        let (e, _) = tangent_basis(&Vector3::z_axis(), &Vector3::new(0.0, 0.0, 1e-4));
        assert_eq!(*e, Vector3::x());
        let (e, _) = tangent_basis(&Vector3::x_axis(), &Vector3::zeros());
        assert_eq!(*e, Vector3::y());
    }
}
