//! What a lander carries about the body it is on: the onboard model its hop planner flies
//! through ([`BodyModel`]).
//!
//! - **Shape**: the scenario's shape model (Castalia's radar model, or the built-in two-lobed
//!   body; a plate for `flat`), without the boulders the world scatters on it (the lander does
//!   not know them).
//! - **Gravity**: the constant-density polyhedron of that shape (Werner & Scheeres 1997) at the
//!   scenario's density: about 1 MB for Castalia's 4092 faces, against the 52 MB fast field the
//!   world integrates. A hop evaluates it (value and gravity-gradient tensor) at a few points along
//!   its path, on the arc of a 45 degree hop at every [`EXPANSION_SPACING_M`] along its chord, and
//!   flies through
//!   the first-order Taylor expansions about them, blended linearly along the hop
//!   ([`LocalField`]). Against the exact polyhedron on and 1 m either side of the arcs of 1, 4 and
//!   16 m hops at five Castalia sites (`tests/tests/castalia.rs`, asserted below 5e-3), the blend
//!   is within 3.7e-3 of `|g_eff|` (typically 3e-4; the largest errors are within a few metres
//!   of facet edges, where the field bends fastest), which moves a landing by millimetres; the
//!   world's fast field is within 8e-5 of the exact one.
//! - **Spin**: the scenario's period about the shape's maximum-moment axis (as the world's).
//! - **Chart**: the same `map` chart as the world's (the site frame of `terrain.site_direction`),
//!   computed on the onboard model: its up is the onboard model's effective gravity at the site
//!   (the world's is its fast field's, within 8e-5 of it).
//!
//! Frames: the model answers in `map` (east, north, up at the site, fixed to the body).

use std::sync::Arc;

use hopswarm_asteroid::{Mesh, Polyhedron};
use hopswarm_control::{FlightField, HopSite};
use hopswarm_scenario::{Scenario, TerrainKind};
use hopswarm_terrain::{two_lobed_mesh, FlatTerrain, MeshTerrain, SiteFrame, Terrain};
use nalgebra::{Matrix3, Point3, Rotation3, Unit, UnitQuaternion, Vector3};

/// Spacing of the gravity expansions along a hop, m.
pub const EXPANSION_SPACING_M: f64 = 2.0;

/// Heights above this are reported as this, m ([`BodyModel::height_m`]).
pub const HEIGHT_CAP_M: f64 = 1.0;

/// The onboard model of the body (see the module docs).
#[derive(Clone, Debug)]
pub struct BodyModel {
    site: SiteFrame,
    surface: Arc<dyn Terrain>,
    /// The polyhedron's field (mesh terrains) or `None` (the plate's uniform field).
    polyhedron: Option<Arc<Polyhedron>>,
    /// Rotation taking map vectors to terrain vectors.
    terrain_from_map: Rotation3<f64>,
    /// The spin, map frame, rad/s.
    spin_map: Vector3<f64>,
    /// The lander's spike tips, body frame, m (what touches the ground first).
    tips_body: Vec<Vector3<f64>>,
}

/// The field near one point: potential, acceleration and gravity-gradient tensor, map frame.
#[derive(Clone, Copy, Debug)]
struct Expansion {
    centre: Vector3<f64>,
    potential: f64,
    accel: Vector3<f64>,
    tensor: Matrix3<f64>,
}

impl BodyModel {
    /// The model for rigid-body scenario `s`; `mesh` is the shape file's mesh for `castalia` (the
    /// two-lobed body is built in, `flat` needs none). `None` for a mesh terrain without its mesh
    /// or a field that cannot be built (the world refuses those scenarios first).
    pub fn new(s: &Scenario, mesh: Option<&Mesh>) -> Option<BodyModel> {
        let t = &s.terrain;
        let direction = Vector3::from(t.site_direction);
        let (surface, polyhedron): (Arc<dyn Terrain>, _) = match t.kind {
            TerrainKind::Flat => (Arc::new(FlatTerrain::new(t.gravity_m_s2)), None),
            TerrainKind::TwoLobed | TerrainKind::Castalia => {
                let mesh = match t.kind {
                    TerrainKind::TwoLobed => two_lobed_mesh(),
                    _ => mesh?.clone(),
                };
                let poly = Arc::new(Polyhedron::with_codata_g(&mesh, t.density_kg_m3).ok()?);
                let terrain = MeshTerrain::new(mesh, poly.clone(), t.spin_period_h * 3600.0).ok()?;
                (Arc::new(terrain), Some(poly))
            }
        };
        let site = SiteFrame::new(surface.as_ref(), &direction).ok()?;
        let terrain_from_map = site.terrain_from_map();
        let spin_map = terrain_from_map.inverse() * surface.spin();
        let body = hopswarm_dynamics::LanderParams {
            cube_side_m: s.lander.side_m,
            spike_length_m: s.lander.spike_length_m,
            ..hopswarm_dynamics::LanderParams::default()
        };
        let tips_body = (0..hopswarm_dynamics::SPIKE_COUNT).map(|i| body.spike_tip_body_m(i)).collect();
        Some(BodyModel { site, surface, polyhedron, terrain_from_map, spin_map, tips_body })
    }

    fn to_terrain(&self, p_map: &Vector3<f64>) -> Point3<f64> {
        self.site.from_map([p_map.x, p_map.y], p_map.z)
    }

    /// Gravity (no spin terms), its potential and its tensor at a map point.
    fn expansion(&self, p_map: &Vector3<f64>) -> Expansion {
        let p = self.to_terrain(p_map);
        let map_from_terrain = self.terrain_from_map.inverse();
        match &self.polyhedron {
            Some(poly) => {
                let g = poly.eval([p.x, p.y, p.z]);
                let r = self.terrain_from_map.matrix();
                let tensor = r.transpose() * Matrix3::from_fn(|i, j| g.gradient[i][j]) * r;
                let accel = map_from_terrain * Vector3::from(g.accel);
                Expansion { centre: *p_map, potential: g.potential, accel, tensor }
            }
            None => {
                let g = self.surface.gravity(&p);
                let accel = map_from_terrain * g.accel;
                Expansion { centre: *p_map, potential: g.potential, accel, tensor: Matrix3::zeros() }
            }
        }
    }

    /// Centrifugal acceleration at a map point.
    fn centrifugal(&self, p_map: &Vector3<f64>) -> Vector3<f64> {
        let r = self.terrain_from_map.inverse() * self.to_terrain(p_map).coords;
        -self.spin_map.cross(&self.spin_map.cross(&r))
    }

    /// Effective gravity (gravity plus centrifugal) at a map point, m/s^2, from the model itself
    /// (no expansion).
    pub fn effective_gravity(&self, p_map: &Vector3<f64>) -> Vector3<f64> {
        self.expansion(p_map).accel + self.centrifugal(p_map)
    }

    /// Local escape speed relative to the rotating surface at a map point where the potential is
    /// `u`, m/s ([`Terrain::escape_speed_m_s`], as the world's).
    fn escape_speed_m_s(&self, p_map: &Vector3<f64>, u: f64) -> f64 {
        self.surface.escape_speed_m_s(&self.to_terrain(p_map), u)
    }

    /// Signed height of a map point above the shape model's surface, m; [`HEIGHT_CAP_M`] for
    /// points farther than that (a lower bound, all a hop's touchdown test needs: the surface
    /// queries far from the surface are the slow ones).
    pub fn height_m(&self, p_map: &Vector3<f64>) -> f64 {
        self.surface
            .probe(&self.to_terrain(p_map), HEIGHT_CAP_M)
            .map_or(HEIGHT_CAP_M, |s| s.distance_m.min(HEIGHT_CAP_M))
    }

    /// The field a hop from `start` towards `target` (map points) flies through, for a lander
    /// that comes down in attitude `landing` (map from body): expansions on the arc of a 45
    /// degree hop between them, one every [`EXPANSION_SPACING_M`] (at least the two ends). The
    /// same field serves the hop's re-aims and burn trim (the lander has moved centimetres).
    pub fn local_field(
        self: &Arc<Self>,
        start: &Vector3<f64>,
        target: &Vector3<f64>,
        landing: &UnitQuaternion<f64>,
    ) -> LocalField {
        let chord = target - start;
        let n = ((chord.norm() / EXPANSION_SPACING_M).ceil() as usize).max(1) + 1;
        let apex = 0.25 * chord.norm();
        let up = Vector3::z();
        let expansions = (0..n)
            .map(|k| {
                let s = k as f64 / (n - 1) as f64;
                self.expansion(&(start + chord * s + up * (4.0 * apex * s * (1.0 - s))))
            })
            .collect();
        let tips: Vec<Vector3<f64>> = self.tips_body.iter().map(|t| landing * t).collect();
        let reach = tips.iter().map(|t| t.norm()).fold(0.0, f64::max);
        LocalField { model: self.clone(), start: *start, chord, expansions, tips, reach }
    }
}

/// The onboard field along one hop (see [`BodyModel::local_field`]): the gravity expansions
/// blended linearly along the hop's chord, the exact centrifugal and Coriolis terms, and as the
/// "height" the clearance of the lander's lowest spike tip above the shape model in its landing
/// attitude (the hop lands when a spike touches).
#[derive(Clone, Debug)]
pub struct LocalField {
    model: Arc<BodyModel>,
    start: Vector3<f64>,
    chord: Vector3<f64>,
    expansions: Vec<Expansion>,
    /// Spike tips in the landing attitude, map frame, relative to the centre of mass.
    tips: Vec<Vector3<f64>>,
    /// The farthest tip from the centre of mass, m.
    reach: f64,
}

impl LocalField {
    /// The two expansions nearest `p` along the chord and the blend weight of the second.
    fn blend(&self, p: &Vector3<f64>) -> (&Expansion, &Expansion, f64) {
        let n = self.expansions.len();
        let c2 = self.chord.norm_squared();
        let s = if c2 > 0.0 { ((p - self.start).dot(&self.chord) / c2).clamp(0.0, 1.0) } else { 0.0 };
        let x = s * (n - 1) as f64;
        let k = (x.floor() as usize).min(n - 2);
        (&self.expansions[k], &self.expansions[k + 1], x - k as f64)
    }

    /// Gravity (no spin terms) at a map point from the expansions.
    pub fn gravity(&self, p: &Vector3<f64>) -> Vector3<f64> {
        let (a, b, f) = self.blend(p);
        let at = |e: &Expansion| e.accel + e.tensor * (p - e.centre);
        at(a) * (1.0 - f) + at(b) * f
    }

    /// The uniform-field site of a hop from `p` (map frame): the effective gravity, the local up
    /// along it and the escape speed, from the expansions.
    pub fn site(&self, p: &Vector3<f64>) -> Option<HopSite> {
        let g = self.effective_gravity(p);
        let up = Unit::try_new(-g, 1e-12)?;
        let (a, b, f) = self.blend(p);
        let u = |e: &Expansion| e.potential - e.accel.dot(&(e.centre - p));
        let potential = u(a) * (1.0 - f) + u(b) * f;
        Some(HopSite {
            gravity_m_s2: g,
            up,
            position_m: *p,
            escape_speed_m_s: self.model.escape_speed_m_s(p, potential),
        })
    }
}

impl FlightField for LocalField {
    fn effective_gravity(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.gravity(p) + self.model.centrifugal(p)
    }

    fn spin(&self) -> Vector3<f64> {
        self.model.spin_map
    }

    fn height_m(&self, p: &Vector3<f64>) -> f64 {
        self.model.height_m(p)
    }

    /// The clearance of the lowest spike tip in the landing attitude: the hop lands when it
    /// reaches 0. Where the shape is one plane under all the tips (`Terrain::local_plane`, the
    /// common case) from that plane, else from a probe at each tip.
    fn clearance_m(&self, p: &Vector3<f64>) -> f64 {
        let m = &self.model;
        let centre = m.to_terrain(p);
        if let Some(plane) = m.surface.local_plane(&centre, self.reach) {
            let n_map = m.terrain_from_map.inverse() * plane.normal.into_inner();
            let d = plane.distance_m(&centre);
            return self.tips.iter().map(|t| d + t.dot(&n_map)).fold(f64::INFINITY, f64::min);
        }
        self.tips.iter().map(|t| m.height_m(&(p + t))).fold(f64::INFINITY, f64::min)
    }

    fn reach_m(&self) -> f64 {
        self.reach
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plate() -> Arc<BodyModel> {
        let text = "name = \"p\"\nlanders = 1\nsteps = 1\n[dynamics]\nmodel = \"rigid_body\"\n[terrain]\nkind = \"flat\"\ngravity_m_s2 = 1e-3\n";
        let s = Scenario::from_toml(text, "p.toml").unwrap();
        Arc::new(BodyModel::new(&s, None).expect("a plate needs no mesh"))
    }

    #[test]
    fn on_the_plate_the_field_is_uniform_and_a_spike_touches_at_the_tip_depth() {
        let m = plate();
        let (start, target) = (Vector3::new(0.0, 0.0, 0.2), Vector3::new(5.0, 0.0, 0.2));
        let f = m.local_field(&start, &target, &UnitQuaternion::identity());
        for p in [start, target, Vector3::new(2.0, 1.0, 3.0)] {
            assert_eq!(f.gravity(&p), Vector3::new(0.0, 0.0, -1e-3));
            assert_eq!(FlightField::spin(&f), Vector3::zeros());
        }
        let site = f.site(&start).unwrap();
        assert_eq!((site.up.into_inner(), site.escape_speed_m_s), (Vector3::z(), 1000.0));
        // upright: the bottom spike tips are the body's bottom tip depth below the centre of mass
        let depth = -m.tips_body.iter().map(|t| t.z).fold(f64::INFINITY, f64::min);
        assert!((f.clearance_m(&Vector3::new(1.0, 2.0, 0.3)) - (0.3 - depth)).abs() < 1e-12);
        assert!((f.height_m(&Vector3::new(1.0, 2.0, 0.3)) - 0.3).abs() < 1e-12);
        assert_eq!(f.height_m(&Vector3::new(0.0, 0.0, 50.0)), HEIGHT_CAP_M);
    }

    #[test]
    fn on_the_two_lobed_body_the_blend_is_exact_at_its_expansion_points_and_close_between() {
        let text = "name = \"t\"\nlanders = 1\nsteps = 1\n[dynamics]\nmodel = \"rigid_body\"\n[terrain]\nkind = \"two_lobed\"\n";
        let s = Scenario::from_toml(text, "t.toml").unwrap();
        let m = Arc::new(BodyModel::new(&s, None).expect("the two-lobed body is built in"));
        let start = Vector3::new(0.0, 0.0, 0.1);
        let target = start + Vector3::new(4.0, 0.0, 0.0);
        let f = m.local_field(&start, &target, &UnitQuaternion::identity());
        // at the ends (expansion points) the blend is the model itself
        for p in [start, target] {
            let (exact, blended) = (m.effective_gravity(&p), f.effective_gravity(&p));
            assert!((exact - blended).norm() < 1e-12 * exact.norm(), "{exact:?} vs {blended:?}");
        }
        // a metre above the middle of the hop, within 1e-2 of |g| (first order over 1-2 m)
        let p = start + Vector3::new(2.0, 0.0, 1.0);
        let (exact, blended) = (m.effective_gravity(&p), f.effective_gravity(&p));
        assert!((exact - blended).norm() < 1e-2 * exact.norm(), "{exact:?} vs {blended:?}");
        // the first-order potential gives the model's escape speed at the start
        let site = f.site(&start).unwrap();
        assert!(site.escape_speed_m_s > 0.0 && site.escape_speed_m_s < 1.0, "{}", site.escape_speed_m_s);
        assert!(site.up.dot(&Vector3::z()) > 0.9, "up along the chart's up at the site");
    }
}
