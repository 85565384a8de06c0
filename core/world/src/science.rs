//! The science side of an impact run in the world: where the mothership is, which landers see
//! it, what each lander's camera sees of the ejecta, and the data radio that carries science
//! records lander to lander and up to the mothership.
//!
//! - **Mothership**: station-keeping at a fixed point of the inertial frame (which coincides
//!   with the terrain frame at t = 0), given by range, azimuth and elevation from the impact site
//!   at t = 0 (`[mothership]`); in the terrain frame it circles the spin axis once per rotation.
//!   A lander sees it when it is above `elevation_mask_deg` over the lander's own horizon (the
//!   plane normal to its effective gravity) and no terrain lies between them.
//! - **Camera** (every `instruments.camera_every` steps after the impact): a stereo camera on a
//!   pan mount, pointed at the site the lander's mission watches, boresight
//!   `camera_elevation_deg` above the local horizontal; it sees the in-flight tracers inside its
//!   cone (`camera_fov_deg`), within `camera_range_m`, with no terrain in between; dust on its
//!   lens lets only a share of them through (the count times the lens' transmission, rounded
//!   down), and a camera fault (`[[faults.events]]` kind `camera`, or the dust obscuring it)
//!   takes no frames.
//! - **Data radio**: one record per lander per step. A record for the mothership is delivered
//!   when the sender saw the mothership in that step's tick; a record for lander j when j is
//!   active and within R_c of the sender at the start of the step (as beacons are). The sender
//!   learns the outcome in its next tick, the receiver gets the record in its next tick, the
//!   mothership in its next tick.
//!
//! Deterministic: landers in id order, no clocks.

use hopswarm_proto::{DataHop, DataRecord, DataTx, LanderId, RecordKind, Science, V2};
use hopswarm_scenario::{MothershipOrbit, Scenario};
use hopswarm_terrain::{SiteFrame, Terrain};
use nalgebra::{Point3, Rotation3, Unit, Vector3};

use crate::rigid::RigidWorld;

/// The camera and the antenna sit this far above the lander's centre along its vertical, m.
const MAST_M: f64 = 0.1;

/// What reached the mothership so far.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Delivered {
    pub records: u64,
    pub bytes: u64,
    pub camera_records: u64,
    pub seismic_records: u64,
    /// Ejecta detections carried by the camera records.
    pub detections: u64,
    /// Records that reached the mothership through at least one other lander.
    pub relayed: u64,
    /// Bit s set: a camera record with ejecta in view came from sector s.
    pub camera_sectors: u64,
    /// `origins[i]`: a record made by lander i arrived.
    pub origins: Vec<bool>,
}

impl Delivered {
    /// The distinct viewing sectors camera records arrived from, ascending.
    pub fn sectors(&self) -> Vec<u8> {
        (0..64).filter(|s| self.camera_sectors & (1u64 << s) != 0).collect()
    }
}

/// The science state of a run with an impact (see the module docs).
#[derive(Clone, Debug)]
pub struct ScienceWorld {
    /// The mothership's position in the terrain frame at t = 0.
    station0: Point3<f64>,
    /// A circular orbit: the second axis of its plane (with `station0`'s direction) and the mean
    /// motion, rad/s; `None`: station-keeping.
    orbit: Option<(Vector3<f64>, f64)>,
    spin: Vector3<f64>,
    mask_sin: f64,
    fov_cos: f64,
    camera_range_m: f64,
    camera_elevation_rad: f64,
    camera_every: u64,
    /// What each lander's next tick says.
    pub next: Vec<Science>,
    /// Records for the mothership's next tick.
    pub ms_inbox: Vec<DataRecord>,
    pub delivered: Delivered,
}

impl ScienceWorld {
    /// The science of `s` around `site` (the impact site's frame) on `terrain`, for `n` landers.
    pub fn new(s: &Scenario, site: &SiteFrame, terrain: &dyn Terrain, n: usize) -> ScienceWorld {
        let m = &s.mothership;
        let (az, el) = (m.station_azimuth_deg.to_radians(), m.station_elevation_deg.to_radians());
        let dir_map = Vector3::new(el.cos() * az.cos(), el.cos() * az.sin(), el.sin());
        let station0 = site.origin() + site.terrain_from_map() * dir_map * m.station_range_m;
        // a circular orbit through the station point: GM from the field there (a point mass at
        // that range), the plane through the centre tilted about the centre-to-start line
        let orbit = match m.orbit {
            MothershipOrbit::Station => None,
            MothershipOrbit::Circular => {
                let r = station0.coords;
                let a = r.norm();
                let gm = terrain.gravity(&station0).accel.norm() * a * a;
                let spin = terrain.spin();
                let axis = Unit::try_new(spin, 0.0).map(|u| u.into_inner()).unwrap_or(Vector3::z());
                let e1 = r / a;
                let along =
                    Unit::try_new(axis.cross(&e1), 1e-9).map(|u| u.into_inner()).unwrap_or(e1.cross(&Vector3::x()));
                let tilt = Rotation3::from_axis_angle(&Unit::new_normalize(e1), m.inclination_deg.to_radians());
                Some((tilt * along, (gm / (a * a * a)).sqrt()))
            }
        };
        let ins = &s.instruments;
        ScienceWorld {
            station0,
            orbit,
            spin: terrain.spin(),
            mask_sin: m.elevation_mask_deg.to_radians().sin(),
            fov_cos: (0.5 * ins.camera_fov_deg).to_radians().cos(),
            camera_range_m: ins.camera_range_m,
            camera_elevation_rad: ins.camera_elevation_deg.to_radians(),
            camera_every: ins.camera_every,
            next: vec![Science::default(); n],
            ms_inbox: Vec::new(),
            delivered: Delivered { origins: vec![false; n], ..Delivered::default() },
        }
    }

    /// The mothership's position in the terrain frame at sim time `t_s`: its inertial position
    /// (fixed, or on its circular orbit) turned back by the body's rotation since t = 0.
    pub fn mothership_at(&self, t_s: f64) -> Point3<f64> {
        let inertial = match self.orbit {
            None => self.station0.coords,
            Some((e2, n)) => {
                let (a, e1) = (self.station0.coords.norm(), self.station0.coords.normalize());
                let th = n * t_s;
                (e1 * th.cos() + e2 * th.sin()) * a
            }
        };
        match Unit::try_new(self.spin, 0.0) {
            Some(axis) => {
                let w = self.spin.norm();
                Point3::from(Rotation3::from_axis_angle(&axis, -w * t_s) * inertial)
            }
            None => Point3::from(inertial),
        }
    }

    /// Route the step's records (`sent[i]`: lander i's accepted record; start-of-step map
    /// positions) and prepare the next ticks' science after the physics of step `k` (`radio_up`:
    /// whose radio works in step `k`; `next_up[i]`: whether lander i's radio works in the next
    /// step, and the share of light its camera lens lets through then, `None` with the camera
    /// out): the
    /// mothership's visibility at the next step's start, camera frames, acknowledgements and
    /// received records.
    #[allow(clippy::too_many_arguments)]
    pub fn after_step(
        &mut self,
        rigid: &RigidWorld,
        sent: &[Option<DataTx>],
        active: &[bool],
        radio_up: &[bool],
        next_up: &[(bool, Option<f64>)],
        start_xy: &[V2],
        comm_range_m: f64,
        watched: Option<V2>,
        tracers: Option<&hopswarm_impact::TracerCloud>,
        k: u64,
        t_next_s: f64,
    ) {
        let n = self.next.len();
        let mut acks = vec![None; n];
        let mut received: Vec<Vec<DataRecord>> = vec![Vec::new(); n];
        self.ms_inbox.clear();
        let r2 = comm_range_m * comm_range_m;
        for (i, tx) in sent.iter().enumerate() {
            let Some(tx) = *tx else { continue };
            let delivered = match tx.to {
                DataHop::Mothership => {
                    let ok = self.next[i].mothership_in_view;
                    if ok {
                        self.book(&tx.record, i as LanderId);
                        self.ms_inbox.push(tx.record);
                    }
                    ok
                }
                DataHop::Lander(j) => {
                    let j = usize::from(j);
                    let ok = j < n && j != i && active[j] && radio_up[j] && {
                        let (p, q) = (start_xy[i], start_xy[j]);
                        (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) <= r2
                    };
                    if ok {
                        received[j].push(tx.record);
                    }
                    ok
                }
            };
            acks[i] = Some(delivered);
        }
        // the next tick: visibility and camera at the new positions
        let terrain = rigid.setup.terrain.as_ref();
        let ms = self.mothership_at(t_next_s);
        let frame = (k + 1).is_multiple_of(self.camera_every);
        let points: Vec<Point3<f64>> = match (frame, tracers) {
            (true, Some(c)) => c.in_flight().map(|(_, p)| p).collect(),
            _ => Vec::new(),
        };
        // the watched site on the ground, once per frame (the cameras point at it)
        let chart = &rigid.setup.site;
        let aim = match (frame && tracers.is_some(), watched) {
            (true, Some(xy)) => {
                Some(chart.surface_below(terrain, xy).map(|(s, _)| s).unwrap_or_else(|| chart.origin()))
            }
            _ => None,
        };
        for i in 0..n {
            let sci = &mut self.next[i];
            sci.last_tx_delivered = acks[i];
            sci.received = std::mem::take(&mut received[i]);
            if !active[i] {
                sci.mothership_in_view = false;
                sci.camera_in_view = None;
                continue;
            }
            let p = rigid.states[i].pos_m;
            let (radio_next, lens) = next_up[i];
            sci.mothership_in_view = radio_next && self_sees(self.mask_sin, terrain, &p, &ms);
            // a camera out of action takes no frame; dust on its lens dims what it sees
            sci.camera_in_view = aim.zip(lens).map(|(site, clear)| {
                let seen = camera_count(
                    terrain,
                    &p,
                    &site,
                    &points,
                    self.fov_cos,
                    self.camera_range_m,
                    self.camera_elevation_rad,
                );
                (f64::from(seen) * clear).floor() as u32
            });
        }
    }

    /// Set the first tick's visibility (before step 0; `radio_up[i]`: lander i's radio works at
    /// step 0).
    pub fn prime(&mut self, rigid: &RigidWorld, radio_up: &[bool]) {
        let ms = self.mothership_at(0.0);
        for (i, sci) in self.next.iter_mut().enumerate() {
            sci.mothership_in_view =
                radio_up[i] && self_sees(self.mask_sin, rigid.setup.terrain.as_ref(), &rigid.states[i].pos_m, &ms);
        }
    }

    fn book(&mut self, r: &DataRecord, sender: LanderId) {
        let d = &mut self.delivered;
        d.records += 1;
        d.bytes += u64::from(r.bytes);
        match r.kind {
            RecordKind::Camera => {
                d.camera_records += 1;
                d.detections += u64::from(r.detections);
                if r.detections > 0 && r.sector < 64 {
                    d.camera_sectors |= 1u64 << r.sector;
                }
            }
            RecordKind::Seismic => d.seismic_records += 1,
        }
        if r.origin != sender {
            d.relayed += 1;
        }
        if let Some(o) = d.origins.get_mut(usize::from(r.origin)) {
            *o = true;
        }
    }
}

/// Whether a lander at `p` sees the mothership at `ms`: above the mask over its horizon, and no
/// terrain in between.
fn self_sees(mask_sin: f64, terrain: &dyn Terrain, p: &Point3<f64>, ms: &Point3<f64>) -> bool {
    let up = -terrain.effective_gravity(p).normalize();
    let antenna = p + up * MAST_M;
    let d = ms - antenna;
    let dist = d.norm();
    if dist <= 0.0 || d.dot(&up) / dist < mask_sin {
        return false;
    }
    terrain.surface_along(&antenna, &Unit::new_normalize(d), dist).is_none()
}

/// Tracers the camera of a lander at `p` sees (pointed at the ground point `site`).
fn camera_count(
    terrain: &dyn Terrain,
    p: &Point3<f64>,
    site: &Point3<f64>,
    points: &[Point3<f64>],
    fov_cos: f64,
    range_m: f64,
    elevation_rad: f64,
) -> u32 {
    if points.is_empty() {
        return 0;
    }
    let up = -terrain.effective_gravity(p).normalize();
    let cam = p + up * MAST_M;
    let to_site = site - cam;
    let horizontal = to_site - up * to_site.dot(&up);
    let Some(h) = Unit::try_new(horizontal, 1e-9) else { return 0 };
    let boresight = h.into_inner() * elevation_rad.cos() + up * elevation_rad.sin();
    let mut seen = 0;
    for q in points {
        let v = q - cam;
        let dist = v.norm();
        if dist <= 0.0 || dist > range_m || v.dot(&boresight) / dist < fov_cos {
            continue;
        }
        if terrain.surface_along(&cam, &Unit::new_unchecked(v / dist), dist).is_none() {
            seen += 1;
        }
    }
    seen
}
