//! `flat`: an infinite horizontal plate `z = 0` (solid below) with uniform gravity `-g z`,
//! for reproducing the paper's mobility studies (Sec. 5) at its test gravity.

use nalgebra::{Point3, Vector3};

use crate::{GravityAt, SurfaceProbe, Terrain};

/// A plate at `z = 0` with the solid below and uniform gravity `(0, 0, -g)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlatTerrain {
    g_m_s2: f64,
}

impl FlatTerrain {
    /// A plate with gravity of magnitude `g_m_s2` (m/s^2, finite and >= 0).
    pub fn new(g_m_s2: f64) -> FlatTerrain {
        assert!(g_m_s2.is_finite() && g_m_s2 >= 0.0, "flat terrain gravity must be finite and >= 0, got {g_m_s2}");
        FlatTerrain { g_m_s2 }
    }

    /// Magnitude of gravity, m/s^2.
    pub fn g_m_s2(&self) -> f64 {
        self.g_m_s2
    }
}

impl Terrain for FlatTerrain {
    fn probe(&self, p: &Point3<f64>, max_dist_m: f64) -> Option<SurfaceProbe> {
        if p.z > max_dist_m {
            return None;
        }
        Some(SurfaceProbe { distance_m: p.z, normal: Vector3::z_axis(), point: Point3::new(p.x, p.y, 0.0) })
    }

    fn gravity(&self, p: &Point3<f64>) -> GravityAt {
        GravityAt { potential: -self.g_m_s2 * p.z, accel: Vector3::new(0.0, 0.0, -self.g_m_s2) }
    }

    fn spin(&self) -> Vector3<f64> {
        Vector3::zeros()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn probe_is_the_height_above_the_plate() {
        let t = FlatTerrain::new(1e-3);
        let s = t.probe(&Point3::new(1.0, 2.0, -0.25), 0.1).unwrap();
        assert_eq!(s.distance_m, -0.25);
        assert_eq!(s.point, Point3::new(1.0, 2.0, 0.0));
        assert!(t.probe(&Point3::new(0.0, 0.0, 0.5), 0.1).is_none());
        assert_eq!(t.effective_gravity(&Point3::new(3.0, 0.0, 1.0)), Vector3::new(0.0, 0.0, -1e-3));
    }
}
