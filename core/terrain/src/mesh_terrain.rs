//! `MeshTerrain`: a closed triangle mesh (an asteroid's shape) with a gravity field, spin and
//! boulders.
//!
//! Frame: the mesh's body-fixed frame, metres. The spin axis is the mesh's principal axis of
//! maximum moment ([`max_moment_axis`]) through the frame origin, so a spinning mesh must have
//! its centroid at the origin (within 1e-3 of its radius; Castalia's is 4 cm off in 860 m).
//!
//! Surface queries use parry3d-f64's `TriMesh` (a bounding-volume hierarchy) built with
//! `TriMeshFlags::ORIENTED`, whose angle-weighted pseudo-normals (Baerentzen & Aanaes 2005,
//! "Signed distance computation using the angle weighted pseudonormal", IEEE TVCG 11(3)) give an
//! inside/outside test that is exact for a closed, consistently oriented mesh:
//! `p` is inside when `(p - q) . n <= 0` for its nearest point `q` and the pseudo-normal `n` of
//! the feature (face, edge or vertex) `q` lies on.
//! - [`Terrain::probe`]: the nearest point of the union of the mesh and the boulders (see
//!   [`Boulders`] for the union's contract); normal: the face's normal when the nearest point is
//!   inside a face, the normalised edge pseudo-normal (sum of the two face normals) on an edge,
//!   the angle-weighted vertex pseudo-normal on a vertex. `None` exactly when the point is
//!   outside the union and farther than `max_dist_m` from it; inside points always get an answer.
//!   Three stages, all exact (they only decide what they can prove):
//!   1. reject a point farther than `max_dist_m` outside the mesh's bounding box, or in a cell
//!      of a coarse grid (48 cells along the longest axis) whose lower bound on the outside
//!      distance exceeds `max_dist_m` (landers in flight): a few nanoseconds;
//!   2. for `max_dist_m` up to [`MeshTerrain::contact_band_m`] (2 m), a uniform grid of
//!      about 9 m cells listing the two or three triangles that can be nearest to a point of the
//!      cell within the band (see `band.rs`); a point in a listing cell but beyond the band gets
//!      a tree search limited to its distance to the nearest listed triangle;
//!   3. otherwise the tree, limited to `max_dist_m`, then unlimited if nothing was found
//!      (deep inside, or far out in a concavity).
//!
//!   Both grids are built once in [`MeshTerrain::new`] (about 0.1-0.2 s and 4 MB for Castalia).
//! - [`Terrain::surface_along`]: the first crossing of the mesh or a boulder.
//! - [`Terrain::gravity`]: the given field (mesh frame, SI); spin terms are the caller's, from
//!   [`Terrain::spin`] (see [`Terrain::effective_gravity`]).
//!
//! Determinism: construction and every query are pure functions of the inputs (no threads, no
//! hash order reaches results: parry's pseudo-normal sums run in face order).

use std::sync::Arc;

use hopswarm_asteroid::{GravityField, Mesh};
use nalgebra::{Point3, Unit, Vector3};
use parry3d_f64::query::{PointQuery, PointQueryWithLocation, Ray, RayCast};
use parry3d_f64::shape::{FeatureId, TriMesh, TriMeshFlags, TrianglePointLocation};

use crate::band::{Band, BandAnswer};
use crate::flat::PLANE_MARGIN_M;
use crate::spin::{max_moment_axis, spin_from_period};
use crate::{Boulders, Bounds, GravityAt, LocalPlane, RayHit, SurfaceProbe, Terrain, TerrainError};

/// A mesh terrain (see the module docs).
#[derive(Clone)]
pub struct MeshTerrain {
    mesh: Mesh,
    tree: TriMesh,
    face_normals: Vec<Unit<Vector3<f64>>>,
    /// Normalised pseudo-normals: per vertex, and per face edge (AB, BC, CA).
    vertex_normals: Vec<Unit<Vector3<f64>>>,
    edge_normals: Vec<[Unit<Vector3<f64>>; 3]>,
    box_lo: Point3<f64>,
    box_hi: Point3<f64>,
    far: FarField,
    band: Band,
    centroid: Point3<f64>,
    mesh_radius_m: f64,
    gravity: Arc<dyn GravityField>,
    spin_axis: Unit<Vector3<f64>>,
    spin_period_s: f64,
    spin: Vector3<f64>,
    boulders: Boulders,
}

impl std::fmt::Debug for MeshTerrain {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MeshTerrain")
            .field("faces", &self.mesh.faces().len())
            .field("mesh_hash", &format_args!("{:016x}", self.mesh.content_hash()))
            .field("box_lo", &self.box_lo)
            .field("box_hi", &self.box_hi)
            .field("spin_axis", &self.spin_axis)
            .field("spin_period_s", &self.spin_period_s)
            .field("boulders", &self.boulders.len())
            .finish_non_exhaustive()
    }
}

impl MeshTerrain {
    /// A terrain on `mesh` (metres, body frame) with `gravity` (usually the exact
    /// `Polyhedron` of the same mesh, or a fast field built from it), spinning with period
    /// `spin_period_s` seconds about the maximum-moment axis (0 or `+inf`: no spin), without
    /// boulders. Fails on a negative or NaN period, or a spinning mesh whose centroid is off the
    /// origin.
    ///
    /// ```
    /// use std::sync::Arc;
    /// use hopswarm_asteroid::{Polyhedron, GRAVITATIONAL_CONSTANT};
    /// use hopswarm_terrain::{two_lobed_mesh, MeshTerrain, SiteFrame, Terrain, CASTALIA_SPIN_PERIOD_S};
    /// use nalgebra::{Point3, Vector3};
    ///
    /// let mesh = two_lobed_mesh();
    /// let gravity = Arc::new(Polyhedron::new(&mesh, 2100.0, GRAVITATIONAL_CONSTANT)?);
    /// let t = MeshTerrain::new(mesh, gravity, CASTALIA_SPIN_PERIOD_S)?;
    /// // A site at the tip of the big lobe; a spike tip 2 cm into the ground there.
    /// let site = SiteFrame::new(&t, &-Vector3::x())?;
    /// let tip = site.from_map([0.0, 0.0], -0.02);
    /// let s = t.probe(&tip, 0.5).unwrap();
    /// assert!((s.distance_m + 0.02).abs() < 1e-3 && s.normal.x < -0.99);
    /// assert!(t.probe(&Point3::new(0.0, 0.0, 5000.0), 0.5).is_none());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn new(mesh: Mesh, gravity: Arc<dyn GravityField>, spin_period_s: f64) -> Result<MeshTerrain, TerrainError> {
        let spin_axis = max_moment_axis(&mesh);
        let spin = spin_from_period(&spin_axis, spin_period_s)?;
        let c = mesh.centroid_m();
        let centroid = Point3::new(c[0], c[1], c[2]);
        let points: Vec<Point3<f64>> = mesh.vertices().iter().map(|v| Point3::new(v[0], v[1], v[2])).collect();
        let mesh_radius_m = points.iter().map(|p| (p - centroid).norm()).fold(0.0, f64::max);
        let limit_m = 1e-3 * mesh_radius_m;
        if spin != Vector3::zeros() && centroid.coords.norm() > limit_m {
            return Err(TerrainError::OffCentre { x_m: c[0], y_m: c[1], z_m: c[2], limit_m });
        }
        let (lo, hi) = mesh.bounding_box_m();
        let face_normals = (0..mesh.faces().len())
            .map(|f| {
                let [a, b, c] = mesh.triangle(f).map(|v| Point3::new(v[0], v[1], v[2]));
                Unit::new_normalize((b - a).cross(&(c - a)))
            })
            .collect::<Vec<_>>();
        let tree = TriMesh::with_flags(points, mesh.faces().to_vec(), TriMeshFlags::ORIENTED)
            .map_err(|e| TerrainError::QueryStructure(e.to_string()))?;
        let pseudo = tree
            .pseudo_normals_if_oriented()
            .ok_or_else(|| TerrainError::QueryStructure("parry computed no pseudo-normals".into()))?;
        let vertex_normals = pseudo.vertices_pseudo_normal.iter().map(|n| Unit::new_normalize(*n)).collect();
        let edge_normals = pseudo.edges_pseudo_normal.iter().map(|e| e.map(Unit::new_normalize)).collect();
        let mut terrain = MeshTerrain {
            far: FarField::default(),
            band: Band::default(),
            tree,
            face_normals,
            vertex_normals,
            edge_normals,
            box_lo: Point3::from(lo),
            box_hi: Point3::from(hi),
            centroid,
            mesh_radius_m,
            gravity,
            spin_axis,
            spin_period_s,
            spin,
            boulders: Boulders::empty(),
            mesh,
        };
        terrain.far = FarField::new(&terrain);
        let triangles = terrain.tree.triangles().collect();
        terrain.band = Band::new(triangles, terrain.box_lo, terrain.box_hi, &|p, tri, q, location| {
            terrain.is_inside(p, tri, q, location)
        });
        Ok(terrain)
    }

    /// The same terrain with `boulders` (replacing any it had).
    pub fn with_boulders(mut self, boulders: Boulders) -> MeshTerrain {
        self.boulders = boulders;
        self
    }

    /// The shape.
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }

    /// The gravity model.
    pub fn gravity_field(&self) -> &Arc<dyn GravityField> {
        &self.gravity
    }

    /// The principal axis of maximum moment (the spin axis, also when the period means no spin).
    pub fn spin_axis(&self) -> Unit<Vector3<f64>> {
        self.spin_axis
    }

    /// The spin period as given, s (0 or `+inf`: no spin).
    pub fn spin_period_s(&self) -> f64 {
        self.spin_period_s
    }

    /// The boulders.
    pub fn boulders(&self) -> &Boulders {
        &self.boulders
    }

    /// The largest `max_dist_m` for which [`Terrain::probe`] near the surface takes the fast
    /// path (the band grid), m (at least 2 m).
    pub fn contact_band_m(&self) -> f64 {
        self.band.band_m()
    }

    /// The volume centroid of the mesh, m.
    pub fn centroid(&self) -> Point3<f64> {
        self.centroid
    }

    /// [`Terrain::probe`] against the mesh alone (no boulders), with the same contract: `None`
    /// exactly when `p` is outside and farther than `max_dist_m`.
    pub fn probe_mesh(&self, p: &Point3<f64>, max_dist_m: f64) -> Option<SurfaceProbe> {
        let outside_box = (self.box_lo - p).sup(&(p - self.box_hi)).sup(&Vector3::zeros()).norm();
        if outside_box > max_dist_m || self.far.beyond(p, max_dist_m) {
            return None;
        }
        let mut limit_m = max_dist_m;
        match self.band.query(p, max_dist_m) {
            BandAnswer::Nearest(n) => {
                let s = self.finish(p, n.tri, n.point, n.location);
                return (s.distance_m <= 0.0 || s.distance_m <= max_dist_m).then_some(s);
            }
            BandAnswer::OutsideBeyond => return None,
            // The nearest surface is at most this far: a short tree search finds it.
            BandAnswer::Between { upper_bound_m } => limit_m = upper_bound_m * (1.0 + 1e-9) + 1e-9,
            BandAnswer::Unknown => {}
        }
        let found = if limit_m.is_finite() {
            self.tree.project_local_point_and_get_location_with_max_dist(p, false, limit_m.max(0.0))
        } else {
            None
        };
        // Nothing within the limit: far outside, or deep inside; the unlimited search decides.
        let (proj, (tri, location)) = found.unwrap_or_else(|| self.tree.project_local_point_and_get_location(p, false));
        let s = self.finish(p, tri, proj.point, location);
        (s.distance_m <= 0.0 || s.distance_m <= max_dist_m).then_some(s)
    }

    /// The outward normal at a point at `location` on triangle `tri`: the face normal inside the
    /// face, the normalised pseudo-normal on an edge or a vertex.
    fn normal_at(&self, tri: u32, location: TrianglePointLocation) -> Unit<Vector3<f64>> {
        let tri = tri as usize;
        match location {
            TrianglePointLocation::OnVertex(i) => self.vertex_normals[self.mesh.faces()[tri][i as usize] as usize],
            TrianglePointLocation::OnEdge(i, _) => self.edge_normals[tri][i as usize],
            TrianglePointLocation::OnFace(..) | TrianglePointLocation::OnSolid => self.face_normals[tri],
        }
    }

    /// Is `p`, whose nearest surface point is `q` at `location` on `tri`, inside? (The
    /// pseudo-normal test: exact for a closed, consistently oriented mesh.)
    fn is_inside(&self, p: &Point3<f64>, tri: u32, q: &Point3<f64>, location: TrianglePointLocation) -> bool {
        (p - q).dot(&self.normal_at(tri, location)) <= 0.0
    }

    fn finish(&self, p: &Point3<f64>, tri: u32, q: Point3<f64>, location: TrianglePointLocation) -> SurfaceProbe {
        let d = (p - q).norm();
        let inside = self.is_inside(p, tri, &q, location);
        SurfaceProbe { distance_m: if inside { -d } else { d }, normal: self.normal_at(tri, location), point: q }
    }

    /// [`Terrain::local_plane`] for the mesh alone (no boulders) and the plane's signed distance
    /// from `centre`. The proof, for `p` within `r = radius_m` of `c = centre`, with `f` the
    /// listed face nearest to `c` at plane distance `d0` and `D = |d0| + 2 r + margin`:
    /// - `D <= band_m`, so the band cell of `c` lists every triangle within `D` of `c`;
    /// - `c`'s projection onto `f`'s plane is at least `r + margin` inside each edge of `f`
    ///   (in-plane distances to the edge lines), so `p`'s projection is inside `f`, whose distance
    ///   from `p` is its plane distance, at most `|d0| + r`;
    /// - every other listed triangle is farther than `D` from `c`, so farther than `|d0| + r`
    ///   from `p`; unlisted ones are farther than `band_m >= D`.
    ///
    /// So `f`'s interior is the unique nearest feature of every `p` (by at least the margin, far
    /// above the rounding of the probe's distances): the probe finds `f` (band or tree), at
    /// `OnFace`, with `f`'s normal, and the plane's distance and projection.
    pub fn local_plane_mesh(&self, centre: &Point3<f64>, radius_m: f64) -> Option<(LocalPlane, f64)> {
        if !(centre.coords.iter().all(|x| x.is_finite()) && radius_m.is_finite() && radius_m >= 0.0) {
            return None;
        }
        // The nearest listed triangle and the distance of the next nearest (one pass).
        let listed = self.band.listed_near(centre)?;
        let (mut best, mut best_d, mut second_d) = (u32::MAX, f64::INFINITY, f64::INFINITY);
        for &t in listed {
            let d = self.band.triangle(t).distance_to_local_point(centre, false);
            if d < best_d {
                (best, best_d, second_d) = (t, d, best_d);
            } else if d < second_d {
                second_d = d;
            }
        }
        let tri = self.band.triangle(best);
        let normal = self.face_normals[best as usize];
        let plane = LocalPlane { point: tri.a, normal };
        let d0 = plane.distance_m(centre);
        let reach = d0.abs() + 2.0 * radius_m + PLANE_MARGIN_M;
        if reach > self.band.band_m() {
            return None;
        }
        let edge_clear = radius_m + PLANE_MARGIN_M;
        for (a, b) in [(tri.a, tri.b), (tri.b, tri.c), (tri.c, tri.a)] {
            let inward = Unit::try_new(normal.cross(&(b - a)), 0.0)?;
            if (centre - a).dot(&inward) < edge_clear {
                return None;
            }
        }
        // Every other listed triangle farther than `reach`.
        if second_d <= reach {
            return None;
        }
        Some((plane, d0))
    }

    /// [`Terrain::surface_along`] against the mesh alone (no boulders).
    pub fn cast_mesh(&self, origin: &Point3<f64>, dir: &Unit<Vector3<f64>>, max_dist_m: f64) -> Option<RayHit> {
        let ray = Ray::new(*origin, dir.into_inner());
        let hit = self.tree.cast_local_ray_and_get_normal(&ray, max_dist_m, false)?;
        let point = origin + dir.as_ref() * hit.time_of_impact;
        // parry names the face hit (offset by the face count for a back face).
        let normal = match hit.feature {
            FeatureId::Face(i) => self.face_normals[(i % self.face_normals.len() as u32) as usize],
            _ => self.probe_mesh(&point, f64::INFINITY).map_or(Unit::new_normalize(-dir.into_inner()), |s| s.normal),
        };
        Some(RayHit { distance_m: hit.time_of_impact, point, normal })
    }
}

impl Terrain for MeshTerrain {
    fn probe(&self, p: &Point3<f64>, max_dist_m: f64) -> Option<SurfaceProbe> {
        let mesh = self.probe_mesh(p, max_dist_m);
        let below = mesh.map_or(max_dist_m, |s| s.distance_m);
        self.boulders.nearest(p, below).or(mesh)
    }

    /// The mesh's plane ([`MeshTerrain::local_plane_mesh`]) when no boulder is within reach: for
    /// `p` in the ball the mesh is at most `d0 + r` away (signed), a boulder at least its
    /// distance from the centre less `r`.
    fn local_plane(&self, centre: &Point3<f64>, radius_m: f64) -> Option<LocalPlane> {
        let (plane, d0) = self.local_plane_mesh(centre, radius_m)?;
        self.boulders.nearest(centre, d0 + 2.0 * radius_m + PLANE_MARGIN_M).is_none().then_some(plane)
    }

    fn gravity(&self, p: &Point3<f64>) -> GravityAt {
        let (potential, a) = self.gravity.accel_potential([p.x, p.y, p.z]);
        GravityAt { potential, accel: Vector3::from(a) }
    }

    fn spin(&self) -> Vector3<f64> {
        self.spin
    }

    fn surface_along(&self, origin: &Point3<f64>, dir: &Unit<Vector3<f64>>, max_dist_m: f64) -> Option<RayHit> {
        let mesh = self.cast_mesh(origin, dir, max_dist_m);
        let reach = mesh.map_or(max_dist_m, |h| h.distance_m);
        match self.boulders.cast(origin, dir, reach) {
            Some(b) if mesh.is_none_or(|m| b.distance_m < m.distance_m) => Some(b),
            _ => mesh,
        }
    }

    fn bounds(&self) -> Option<Bounds> {
        let reach = self
            .boulders
            .as_slice()
            .iter()
            .map(|b| (b.centre - self.centroid).norm() + b.radius_m)
            .fold(self.mesh_radius_m, f64::max);
        Some(Bounds { centre: self.centroid, radius_m: reach * (1.0 + 1e-9) })
    }
}

/// Lower bounds on the outside distance over the cells of a coarse grid covering the mesh's
/// bounding box (plus one cell each side), for a conservative reject of points in flight: over a
/// cell, the distance is at least the centre's minus the half-diagonal.
#[derive(Clone, Debug, Default)]
struct FarField {
    origin: Point3<f64>,
    cell_m: f64,
    dims: [usize; 3],
    /// A lower bound on the (outside) distance over each cell; `-inf` where the cell may be
    /// inside.
    lower_bound_m: Vec<f64>,
}

impl FarField {
    const CELLS_ALONG_LONGEST: f64 = 48.0;

    fn new(t: &MeshTerrain) -> FarField {
        let extent = t.box_hi - t.box_lo;
        let cell_m = extent.max() / Self::CELLS_ALONG_LONGEST;
        let origin = t.box_lo - Vector3::repeat(cell_m);
        let dims = [0, 1, 2].map(|k| (extent[k] / cell_m).ceil() as usize + 2);
        // (A hair more than the half-diagonal, against rounding in the distances.)
        let half_diag = 0.5 * 3f64.sqrt() * cell_m * (1.0 + 1e-9);
        // Exact distances within `reach` of a centre; beyond it a cell is wholly on one side, the
        // side of the previous cell along z (the surface cannot pass between two neighbouring
        // centres without coming within one cell of one of them). Each z line starts outside.
        let reach = 4.0 * cell_m;
        let mut lower_bound_m = Vec::with_capacity(dims[0] * dims[1] * dims[2]);
        for i in 0..dims[0] {
            for j in 0..dims[1] {
                let mut outside = true;
                for k in 0..dims[2] {
                    let c = origin + Vector3::new(i as f64 + 0.5, j as f64 + 0.5, k as f64 + 0.5) * cell_m;
                    let bound = match t.tree.project_local_point_and_get_location_with_max_dist(&c, false, reach) {
                        Some((proj, _)) => {
                            outside = !proj.is_inside;
                            let d = (c - proj.point).norm();
                            if outside {
                                d - half_diag
                            } else {
                                f64::NEG_INFINITY
                            }
                        }
                        None if outside => reach - half_diag,
                        None => f64::NEG_INFINITY,
                    };
                    lower_bound_m.push(bound);
                }
            }
        }
        FarField { origin, cell_m, dims, lower_bound_m }
    }

    /// Is `p` certainly outside the mesh and farther than `max_dist_m` from it? (`false` when
    /// unknown, e.g. outside the grid or before the grid is built.)
    fn beyond(&self, p: &Point3<f64>, max_dist_m: f64) -> bool {
        if self.lower_bound_m.is_empty() {
            return false;
        }
        let u = (p - self.origin) / self.cell_m;
        let idx = [u.x, u.y, u.z];
        if !idx.iter().zip(&self.dims).all(|(x, &n)| *x >= 0.0 && *x < n as f64) {
            return false;
        }
        let [i, j, k] = idx.map(|x| x as usize);
        self.lower_bound_m[(i * self.dims[1] + j) * self.dims[2] + k] > max_dist_m.max(0.0)
    }
}
