//! The artificial impact inside the world (not modelled in Kalita et al. 2017; defaults after
//! Hayabusa2's SCI, Arakawa et al. 2020): what the `[impact]` table describes, resolved on the
//! run's terrain, and what it does once it strikes.
//!
//! - **Before**: [`Impact::new`] finds the site on the surface (below the map point), the local
//!   effective gravity there, the crater (Housen & Holsapple 2011 point-source scaling with the
//!   speed's component along the surface normal), the seismic lofting radius and the safe radius
//!   the ring mission keeps (given, or derived: the larger of the lofting radius and five crater
//!   radii, plus [`SAFE_RADIUS_MARGIN`]). The world announces these to the mothership.
//! - **At the impact step** ([`Impact::strike`]): the bowl is cut into the terrain
//!   ([`hopswarm_terrain::Cratered`]) so landers and ejecta meet the new surface; landers inside
//!   the crater's rim are lost with the excavated ground; the ejecta tracers start leaving, each
//!   when the growing crater reaches its launch radius ([`hopswarm_impact::LaunchClock`]).
//! - **After**: every step, the seismic wave's ground acceleration reaches each lander (applied
//!   through its contacts by the dynamics, see [`Shake`]); the tracers are advanced to the end of
//!   the step, and those that landed in it add what they carry to the landers around their
//!   landing points ([`hopswarm_impact::FluenceKernel`]: mass and momentum per area facing the
//!   flow). The momentum fluence damages a lander's radio at `impact.damage_radio_n_s_m2` and
//!   destroys it at `impact.damage_destroy_n_s_m2` (it is lost); the dust on its camera's lens
//!   (the fluence times the size distribution's area per kg) dims its frames and obscures them
//!   for good below `impact.damage_camera_transmission`. A damaged radio or camera is a hardware
//!   fault from the next step on ([`Damage`], applied as the scenario's `[[faults.events]]` are).
//!   A lander that was resting when the wave reached it and loses contact while it passes is
//!   counted lofted; a lander that flies beyond [`ESCAPE_BOUNDS_FACTOR`] bounds radii has escaped.
//!
//! Deterministic: no randomness besides the tracers' seeded launch, landers in id order.

use std::sync::Arc;

use hopswarm_impact::{
    crater, material, seismic_efficiency, Crater, Deposit, Ejecta, FluenceKernel, ImpactError, Impactor, LaunchSite,
    Momentum, Outcome, Seismic, SizeDistribution, Tally, TracerCloud, TracerConfig, SCI_FIT,
};
use hopswarm_proto::LanderId;
use hopswarm_scenario::seeds::{stream_seed, Purpose};
use hopswarm_scenario::{ImpactSpec, Scenario, ScenarioError, SeismicEfficiency};
use hopswarm_terrain::{Bowl, Cratered, SiteFrame, Terrain};
use nalgebra::{Point3, Vector3};

use crate::rigid::RigidWorld;

/// The derived safe radius is the larger hazard radius times (1 + this).
pub const SAFE_RADIUS_MARGIN: f64 = 0.2;

/// The derived safe radius covers this many crater radii (the continuous ejecta blanket of a
/// simple crater reaches about one crater radius beyond the rim, Melosh 1989 s. 6.3; five radii
/// keeps a ringed lander out of the thick of the fall-back: on flat ground 8 % of the launched
/// mass lands beyond 5 R with the sand constants, see `hopswarm_impact`'s tests).
pub const SAFE_RADIUS_CRATER_RADII: f64 = 5.0;

/// A lander on the ground slower than this when the wave reaches it is resting (lofting is
/// judged on resting landers only), m/s.
pub const RESTING_SPEED_M_S: f64 = 1e-3;

/// A lander farther than this many bounding radii from a bounded terrain's centre has escaped.
pub const ESCAPE_BOUNDS_FACTOR: f64 = 3.0;

/// The index of the tracers' random stream (`Purpose::Ejecta`).
const TRACER_SEED_INDEX: u64 = 0;

/// Why the impact took a lander.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LossCause {
    /// It stood inside the crater's rim: excavated with the ground.
    Crater,
    /// The ejecta that came down on it carried `impact.damage_destroy_n_s_m2` or more.
    Hit,
    /// It left the body.
    Escaped,
}

impl LossCause {
    pub fn as_str(self) -> &'static str {
        match self {
            LossCause::Crater => "crater",
            LossCause::Hit => "hit",
            LossCause::Escaped => "escaped",
        }
    }
}

/// What the impact did to one lander.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LanderFate {
    /// Lofted by the seismic wave at this step (it was resting when the wave reached it).
    pub lofted_at: Option<u64>,
    /// Taken by the impact at this step.
    pub lost: Option<(LossCause, u64)>,
    /// The ejecta that came down on it so far.
    pub deposit: Deposit,
    /// Its camera's lens was obscured by dust, its radio damaged, after this step.
    pub camera_obscured_at: Option<u64>,
    pub radio_damaged_at: Option<u64>,
}

/// A part of a lander the ejecta put out of action after a step: from the next step on it is a
/// hardware fault (`[[faults.events]]` kind `camera` or `radio`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Damage {
    /// Dust let less than `impact.damage_camera_transmission` of the light through its lens.
    CameraObscured,
    /// The momentum fluence reached `impact.damage_radio_n_s_m2`.
    RadioDamaged,
}

/// What one step after the impact did (ascending lander ids in each).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StepFates {
    pub lost: Vec<(LanderId, LossCause)>,
    pub damaged: Vec<(LanderId, Damage)>,
}

/// The impact before and after it strikes (see the module docs).
#[derive(Clone, Debug)]
pub struct Impact {
    pub spec: ImpactSpec,
    /// The step at whose start the impactor strikes.
    pub step: u64,
    /// The impact point on the surface (terrain frame) and its local frame (up: the effective
    /// vertical).
    pub site: SiteFrame,
    /// The site in the map chart, m (x, y, height).
    pub site_map_m: [f64; 3],
    /// The outward surface normal at the site, terrain frame (the bowl's axis: on a slope the
    /// effective vertical would leave the downhill rim inside the crater's radius).
    pub normal: Vector3<f64>,
    /// The impactor's velocity, terrain frame, m/s.
    pub velocity_m_s: Vector3<f64>,
    pub crater: Crater,
    pub depth_m: f64,
    /// |effective gravity| at the site, m/s^2.
    pub gravity_m_s2: f64,
    pub seismic: Seismic,
    /// The impactor's kinetic energy, J (the seismic source).
    pub energy_j: f64,
    pub lofting_radius_m: f64,
    pub safe_radius_m: f64,
    /// The momentum of all the ejecta leaving the crater along the normal ([`Ejecta::momentum`]).
    pub momentum: Momentum,
    /// ... of the ejecta faster than the site's escape speed (what leaves the body for good).
    pub escaping: Momentum,
    /// When the growing crater reaches its radius, and when the last ejecta leave, s after the
    /// impact ([`hopswarm_impact::LaunchClock`]).
    pub formation_time_s: f64,
    pub ejection_end_s: f64,
    /// The site's escape speed relative to the rotating ground, m/s
    /// ([`Terrain::escape_speed_m_s`]).
    pub escape_speed_m_s: f64,
    /// The sizes each tracer's parcel holds, and how landed tracers spread over the ground.
    pub sizes: SizeDistribution,
    pub kernel: FluenceKernel,
    /// The dust's projected area per kg of ejecta fluence on a lens, m^2/kg (grains of the
    /// target's bulk density).
    pub dust_area_m2_kg: f64,
    /// The ejecta tracers, once launched.
    pub cloud: Option<TracerCloud>,
    /// The tracers as they will leave and the bowl the strike cuts, made when the impact is
    /// resolved (so whatever the strike needs fails there, with the scenario named) and taken
    /// by [`Impact::strike`].
    prepared: Option<(TracerCloud, Bowl)>,
    /// By lander index.
    pub fates: Vec<LanderFate>,
    /// Whether each lander was resting when the wave reached it (lofting is judged on these).
    resting_at_arrival: Vec<Option<bool>>,
    /// Whether each landed tracer's ejecta has been laid on the landers.
    deposited: Vec<bool>,
}

impl Impact {
    /// The impact of `s` (which has an `[impact]` table) on the rigid world's terrain; `file`
    /// names the scenario in errors.
    pub fn new(s: &Scenario, file: &str, rigid: &RigidWorld) -> Result<Impact, ScenarioError> {
        let spec = s.impact.clone().expect("Impact::new needs an [impact] table");
        let bad = |key: &str, value: String, allowed: &str| ScenarioError::OutOfRange {
            file: file.to_string(),
            key: key.to_string(),
            value,
            allowed: allowed.to_string(),
        };
        let terrain = rigid.setup.terrain.as_ref();
        let chart = &rigid.setup.site;
        let (point, site, velocity_m_s, normal_speed) = resolve_site(&spec, rigid, &bad)?;
        let (xy, h) = chart.to_map(&point);
        let up = site.up();
        let gravity_m_s2 = terrain.effective_gravity(&point).norm();
        let normal = terrain.probe(&point, 1.0).map(|p| p.normal.into_inner()).unwrap_or(up.into_inner());
        let mat = material(&spec.material)
            .map_err(|e| bad("impact.material", format!("{:?}", spec.material), &e.to_string()))?;
        let impactor =
            Impactor { mass_kg: spec.mass_kg, speed_m_s: normal_speed, density_kg_m3: spec.impactor_density_kg_m3 };
        let crater = crater(impactor, spec.target_density_kg_m3, gravity_m_s2, mat)
            .map_err(|e| bad("impact", String::from("these values"), &e.to_string()))?;
        let seismic = seismic_of(&spec).map_err(|e| bad_seismic(&spec, file, e))?;
        let energy_j = 0.5 * spec.mass_kg * spec.speed_m_s * spec.speed_m_s;
        let lofting_radius_m = seismic
            .lofting_radius_m(energy_j, spec.target_density_kg_m3, gravity_m_s2)
            .map_err(|e| bad("impact", String::from("the seismic values"), &e.to_string()))?;
        let safe_radius_m = if s.mission.safe_radius_m > 0.0 {
            s.mission.safe_radius_m
        } else {
            (1.0 + SAFE_RADIUS_MARGIN) * lofting_radius_m.max(SAFE_RADIUS_CRATER_RADII * crater.radius_m)
        };
        let escape_speed_m_s = terrain.escape_speed_m_s(&point, terrain.gravity(&point).potential);
        let (momentum, escaping, (formation_time_s, ejection_end_s)) = ejecta_figures(&spec, crater, escape_speed_m_s)
            .map_err(|e| bad("impact", String::from("the ejecta's angles"), &e.to_string()))?;
        let sizes = sizes_of(&spec).map_err(|(key, value, allowed)| bad(&key, value, &allowed))?;
        let dust_area_m2_kg = sizes.area_per_mass_m2_kg(spec.target_density_kg_m3);
        let kernel =
            FluenceKernel { site: site.origin(), fraction: spec.fluence_kernel_fraction, min_range_m: crater.radius_m };
        let step = spec.step(s.dynamics.dt_s);
        let n = rigid.states.len();
        let prepared = prepare(&spec, &site, normal, crater, rigid, s.seed)
            .map_err(|message| ScenarioError::Layout { file: file.to_string(), message })?;
        Ok(Impact {
            depth_m: spec.depth_to_diameter * 2.0 * crater.radius_m,
            spec,
            step,
            site,
            site_map_m: [xy[0], xy[1], h],
            normal,
            velocity_m_s,
            crater,
            gravity_m_s2,
            seismic,
            energy_j,
            lofting_radius_m,
            safe_radius_m,
            momentum,
            escaping,
            escape_speed_m_s,
            formation_time_s,
            ejection_end_s,
            sizes,
            kernel,
            dust_area_m2_kg,
            cloud: None,
            prepared: Some(prepared),
            fates: vec![LanderFate::default(); n],
            resting_at_arrival: vec![None; n],
            deposited: Vec::new(),
        })
    }

    /// Whether the impactor has struck.
    pub fn happened(&self) -> bool {
        self.cloud.is_some()
    }

    /// Seconds since the impact at the start of step `k` (negative before it).
    pub fn since_s(&self, k: u64, dt_s: f64) -> f64 {
        (k as f64 - self.step as f64) * dt_s
    }

    /// The tracers by outcome (zero before the impact).
    pub fn tally(&self) -> Tally {
        self.cloud.as_ref().map(|c| c.tally()).unwrap_or_default()
    }

    /// Strike at the start of step `k`: cut the bowl into `rigid`'s terrain, take the landers
    /// inside the rim (returned), launch the tracers. Once only: a second strike takes nothing.
    pub fn strike(&mut self, rigid: &mut RigidWorld, k: u64) -> Vec<LanderId> {
        let Some((cloud, bowl)) = self.prepared.take() else { return Vec::new() };
        let up = self.site.up();
        let base: Arc<dyn Terrain> = rigid.setup.terrain.clone();
        rigid.setup.terrain = Arc::new(Cratered::new(base, bowl));
        let mut taken = Vec::new();
        for (i, st) in rigid.states.iter().enumerate() {
            let d = st.pos_m - self.site.origin();
            let horizontal = (d - up.as_ref() * d.dot(&up)).norm();
            if horizontal <= self.crater.radius_m && self.fates[i].lost.is_none() {
                self.fates[i].lost = Some((LossCause::Crater, k));
                taken.push(i as LanderId);
            }
        }
        self.cloud = Some(cloud);
        taken
    }

    /// The shaking a lander at terrain point `p` feels during the step starting `since_s`
    /// after the impact, or `None` when the wave is not passing it then.
    pub fn shake(&self, p: &Point3<f64>, since_s: f64, dt_s: f64) -> Option<Shake> {
        if !self.happened() {
            return None;
        }
        let r_m = (p - self.site.origin()).norm();
        let arrival = self.seismic.arrival_s(r_m).ok()?;
        let end = arrival + self.seismic.duration_s();
        (since_s + dt_s > arrival && since_s < end).then_some(Shake {
            seismic: self.seismic,
            energy_j: self.energy_j,
            density_kg_m3: self.spec.target_density_kg_m3,
            r_m,
            since_s,
        })
    }

    /// After the rigid step `k`: judge lofting for the landers the wave passed, advance the
    /// tracers to the end of the step, lay the ejecta that landed in it on the landers the impact
    /// has not taken (answering or not), and return the landers lost and damaged in this step
    /// (see the module docs).
    pub fn after_step(
        &mut self,
        rigid: &RigidWorld,
        k: u64,
        dt_s: f64,
        shaken_resting: &[Option<(bool, bool)>],
    ) -> Result<StepFates, ImpactError> {
        let mut out = StepFates::default();
        let until_s = self.since_s(k + 1, dt_s);
        if self.cloud.is_none() {
            return Ok(out);
        }
        // lofting: resting when the wave reached the lander, and airborne while it passed
        for (i, s) in shaken_resting.iter().enumerate() {
            let Some((resting_before, airborne_after)) = *s else { continue };
            let at_arrival = *self.resting_at_arrival[i].get_or_insert(resting_before);
            if at_arrival && airborne_after && self.fates[i].lofted_at.is_none() {
                self.fates[i].lofted_at = Some(k);
            }
        }
        // every lander the impact has not taken, answering or not (one silent for a while, or
        // killed, still lies there, and a silent one may rejoin)
        let standing: Vec<usize> = (0..rigid.states.len()).filter(|&i| self.fates[i].lost.is_none()).collect();
        self.deposit(rigid, until_s, &standing)?;
        let bounds = rigid.setup.terrain.bounds();
        for &i in &standing {
            let p = self.fates[i].deposit.momentum_n_s_m2;
            let cause = if p >= self.spec.damage_destroy_n_s_m2 {
                Some(LossCause::Hit)
            } else if bounds
                .is_some_and(|b| (rigid.states[i].pos_m - b.centre).norm() > ESCAPE_BOUNDS_FACTOR * b.radius_m)
            {
                Some(LossCause::Escaped)
            } else {
                None
            };
            if let Some(c) = cause {
                self.fates[i].lost = Some((c, k));
                out.lost.push((i as LanderId, c));
                continue;
            }
            let dim = self.camera_transmission(i) < self.spec.damage_camera_transmission;
            let f = &mut self.fates[i];
            if f.radio_damaged_at.is_none() && p >= self.spec.damage_radio_n_s_m2 {
                f.radio_damaged_at = Some(k);
                out.damaged.push((i as LanderId, Damage::RadioDamaged));
            }
            if f.camera_obscured_at.is_none() && dim {
                f.camera_obscured_at = Some(k);
                out.damaged.push((i as LanderId, Damage::CameraObscured));
            }
        }
        Ok(out)
    }

    /// Advance the tracers to `until_s` and add what each one that landed meanwhile carries to
    /// the `standing` landers around its landing point (tracers in index order, once each).
    fn deposit(&mut self, rigid: &RigidWorld, until_s: f64, standing: &[usize]) -> Result<(), ImpactError> {
        let Some(cloud) = self.cloud.as_mut() else { return Ok(()) };
        let terrain = rigid.setup.terrain.as_ref();
        cloud.advance_to(terrain, until_s)?;
        let mass = cloud.mass_per_tracer_kg();
        let up = self.site.up().into_inner();
        self.deposited.resize(cloud.len(), false);
        for (j, t) in cloud.tracers().iter().enumerate() {
            let Outcome::Landed { point, .. } = t.outcome() else { continue };
            if std::mem::replace(&mut self.deposited[j], true) {
                continue;
            }
            let normal = terrain.probe(&point, 1.0).map(|p| p.normal.into_inner()).unwrap_or(up);
            let velocity = t.state().1;
            for &i in standing {
                let d = self.kernel.deposit_at(&rigid.states[i].pos_m, &point, &velocity, &normal, mass);
                self.fates[i].deposit.add(&d);
            }
        }
        Ok(())
    }

    /// The share of the light lander `i`'s camera lens still lets through the dust on it:
    /// `exp(-fluence x dust area per kg)`.
    pub fn camera_transmission(&self, i: usize) -> f64 {
        (-self.fates[i].deposit.fluence_kg_m2 * self.dust_area_m2_kg).exp()
    }

    /// Landers by what the impact did to them: (hit or in the crater, lofted, escaped), ascending.
    pub fn fate_lists(&self) -> (Vec<LanderId>, Vec<LanderId>, Vec<LanderId>) {
        (
            self.landers_where(|x| matches!(x.lost, Some((LossCause::Hit | LossCause::Crater, _)))),
            self.landers_where(|x| x.lofted_at.is_some()),
            self.landers_where(|x| matches!(x.lost, Some((LossCause::Escaped, _)))),
        )
    }

    /// Landers whose camera the dust obscured, and whose radio the ejecta damaged, ascending.
    pub fn damage_lists(&self) -> (Vec<LanderId>, Vec<LanderId>) {
        (self.landers_where(|x| x.camera_obscured_at.is_some()), self.landers_where(|x| x.radio_damaged_at.is_some()))
    }

    /// The landers whose fate satisfies `f`, ascending.
    fn landers_where(&self, f: impl Fn(&LanderFate) -> bool) -> Vec<LanderId> {
        self.fates.iter().enumerate().filter(|(_, x)| f(x)).map(|(i, _)| i as LanderId).collect()
    }

    /// The impact point in `map` and the outward normal there (map axes).
    pub fn site_normal_map(&self, chart: &SiteFrame) -> ([f64; 3], [f64; 3]) {
        let n = chart.terrain_from_map().inverse() * self.normal;
        (self.site_map_m, [n.x, n.y, n.z])
    }
}

/// Where `spec` strikes on `rigid`'s terrain: the surface point, its frame, the impactor's
/// velocity (terrain frame) and its speed into the surface; `bad` makes the errors.
fn resolve_site(
    spec: &ImpactSpec,
    rigid: &RigidWorld,
    bad: &dyn Fn(&str, String, &str) -> ScenarioError,
) -> Result<(Point3<f64>, SiteFrame, Vector3<f64>, f64), ScenarioError> {
    let terrain = rigid.setup.terrain.as_ref();
    let chart = &rigid.setup.site;
    let (point, _) = chart.surface_below(terrain, spec.site_m).ok_or_else(|| {
        bad(
            "impact.site_m",
            format!("{:?}", spec.site_m),
            "a map point with the surface below it (the site is off the surface)",
        )
    })?;
    let site = SiteFrame::at(terrain, point, 1.0)
        .map_err(|e| bad("impact.site_m", format!("{:?}", spec.site_m), &e.to_string()))?;
    let dir_map = Vector3::from(spec.direction).normalize();
    let velocity_m_s = chart.terrain_from_map() * dir_map * spec.speed_m_s;
    // the crater scales with the speed along the surface normal (the vertical component of an
    // oblique impact, Pierazzo & Melosh 2000)
    let normal_speed = -velocity_m_s.dot(&site.up());
    if normal_speed <= 0.0 {
        return Err(bad(
            "impact.direction",
            format!("{:?}", spec.direction),
            "a direction into the surface at the site",
        ));
    }
    Ok((point, site, velocity_m_s, normal_speed))
}

/// The momentum of the ejecta of `crater` (launched as `spec` says) leaving the crater and of
/// those faster than `escape_speed_m_s`, and when the crater reaches its radius and the last
/// ejecta leave (s after the impact).
fn ejecta_figures(
    spec: &ImpactSpec,
    crater: Crater,
    escape_speed_m_s: f64,
) -> Result<(Momentum, Momentum, (f64, f64)), ImpactError> {
    let ejecta = Ejecta::of(crater);
    let above = |min: f64| ejecta.momentum(spec.ejecta_angle_deg, spec.ejecta_angle_scatter_deg, min);
    let clock = ejecta.launch_clock();
    Ok((above(0.0)?, above(escape_speed_m_s)?, (clock.formation_time_s(), clock.end_s())))
}

/// The ejecta sizes of an `[impact]` table, or the key, value and allowed range that is wrong.
fn sizes_of(spec: &ImpactSpec) -> Result<SizeDistribution, (String, String, String)> {
    SizeDistribution::new(spec.ejecta_size_index, spec.ejecta_size_min_m, spec.ejecta_size_max_m)
        .map_err(|e| (format!("impact.{}", e.field.key()), e.value.to_string(), e.allowed.to_string()))
}

/// `impact.seismic_efficiency` of `spec` in `file` could not be resolved (`e`): the error says
/// which wave parameters the fit to SCI was made with.
fn bad_seismic(spec: &ImpactSpec, file: &str, e: ImpactError) -> ScenarioError {
    ScenarioError::OutOfRange {
        file: file.to_string(),
        key: "impact.seismic_efficiency".to_string(),
        value: format!("{:?}", spec.seismic_efficiency),
        allowed: format!(
            "{e}: the fit to SCI with impact.seismic_q = {}, impact.p_wave_speed_m_s = {} and \
             impact.seismic_frequency_hz = {} needs more; raise impact.seismic_q or give a number",
            spec.seismic_q, spec.p_wave_speed_m_s, spec.seismic_frequency_hz
        ),
    }
}

/// The seismic model of an `[impact]` table (its packet length is [`Seismic::REGOLITH`]'s): the
/// efficiency given, a published one by name, or fitted to SCI with the table's wave parameters.
pub fn seismic_of(spec: &ImpactSpec) -> Result<Seismic, ImpactError> {
    let waves = Seismic {
        q: spec.seismic_q,
        p_wave_speed_m_s: spec.p_wave_speed_m_s,
        frequency_hz: spec.seismic_frequency_hz,
        ..Seismic::REGOLITH
    };
    let efficiency = match &spec.seismic_efficiency {
        SeismicEfficiency::Value(v) => *v,
        SeismicEfficiency::Named(name) if name == SCI_FIT => return waves.fit_sci(),
        SeismicEfficiency::Named(name) => {
            seismic_efficiency(name)
                .ok_or_else(|| ImpactError::UnknownSeismicEfficiency {
                    name: name.clone(),
                    known: hopswarm_impact::seismic_efficiency_names().join(", "),
                })?
                .efficiency
        }
    };
    Ok(Seismic { efficiency, ..waves })
}

/// The seismic wave passing one lander during one step (see [`Impact::shake`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shake {
    pub seismic: Seismic,
    pub energy_j: f64,
    pub density_kg_m3: f64,
    /// Distance from the impact point, m.
    pub r_m: f64,
    /// Seconds since the impact at the start of the step.
    pub since_s: f64,
}

impl Shake {
    /// The ground's acceleration along the outward vertical `t_s` into the step, m/s^2.
    pub fn accel_m_s2(&self, t_s: f64) -> f64 {
        self.seismic.ground_accel_m_s2(self.energy_j, self.density_kg_m3, self.r_m, self.since_s + t_s).unwrap_or(0.0)
    }
}

/// The tracers of the impact `spec` at `site` as they leave the original surface (the bowl
/// forms as they are thrown out), seeded from the scenario's `seed`, and the bowl the strike
/// cuts along the surface `normal`.
fn prepare(
    spec: &ImpactSpec,
    site: &SiteFrame,
    normal: Vector3<f64>,
    crater: Crater,
    rigid: &RigidWorld,
    seed: u64,
) -> Result<(TracerCloud, Bowl), String> {
    let config = TracerConfig {
        count: spec.tracers as usize,
        angle_deg: spec.ejecta_angle_deg,
        angle_scatter_deg: spec.ejecta_angle_scatter_deg,
        seed: stream_seed(seed, Purpose::Ejecta, TRACER_SEED_INDEX),
        ..TracerConfig::default()
    };
    let cloud =
        TracerCloud::launch(&Ejecta::of(crater), &LaunchSite::from_frame(site), rigid.setup.terrain.as_ref(), &config)
            .map_err(|e| format!("impact: ejecta: {e}"))?;
    let bowl = Bowl::new(site.origin(), normal, crater.radius_m, spec.depth_to_diameter)
        .map_err(|e| format!("impact: {e}"))?;
    Ok((cloud, bowl))
}
