//! `hopswarm plot --kind impact`: the artificial impact as the swarm saw it, from a recording
//! with an `[impact]` (one PNG, four panels).
//!
//! - map view (`map` x/y, m, centred on the site): the crater rim, the derived safe radius, the
//!   seismic lofting radius (dashed), the landers at the end of the recording (lost and lofted
//!   ones marked) and the ground tracks of the in-flight ejecta tracers of a few
//!   `/impact/ejecta` snapshots, moved from `asteroid` into `map` with the recording's
//!   `/tf_static` and coloured by the time since the impact;
//! - side view: the same tracers' height above the site's tangent plane (the plane through the
//!   site normal to `/impact/event`'s `normal`) against their distance from the site along it
//!   (the ejecta curtain), with the landers at theirs. The tangent plane, not the map plane: on
//!   Castalia the chart's up can be tens of degrees off the local normal;
//! - ejecta fate: the fraction of the tracers (each carries an equal share of the mass) in
//!   flight, landed and escaped against the time since the impact (`/impact/status`);
//! - seismic: a few resting landers' change of |specific force| (the IMU's accelerometer,
//!   `/lander_NNN/imu`) from its last value before the impact, with each one's expected P-wave
//!   arrival r / v_p (r: straight-line range from the site at the impact; v_p from the recorded
//!   scenario). The IMU is published every `telemetry.odom_every` steps and averages each step;
//!   when that is coarser than the wave packet (`cycles / f`, 0.3 s by default) the panel says so.
//!
//! Times are seconds since the impact: it happens at the start of step `event.step`, sim time
//! `step * dt_s`; a message stamped after step k is at `(k + 1) * dt_s`.

use crate::info::Recording;
use crate::plot::{err, Chart};
use hopswarm_impact::Seismic;
use hopswarm_msgs::lander_msgs::{ImpactEvent, ImpactStatus};
use hopswarm_msgs::sensor_msgs::Imu;
use hopswarm_msgs::tf2_msgs::TFMessage;
use hopswarm_msgs::visualization_msgs::Marker;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;
use std::path::Path;

/// What the impact plot needs from one recording; every time is seconds since the impact,
/// every position in `map`, m.
pub struct ImpactRun {
    pub event: ImpactEvent,
    /// The seismic model of the recorded scenario (as the world builds it).
    pub seismic: Seismic,
    /// `/impact/status` in file order: (time, status).
    pub status: Vec<(f64, ImpactStatus)>,
    /// `/impact/ejecta` in file order: (time, in-flight tracers).
    pub ejecta: Vec<(f64, Vec<[f64; 3]>)>,
    /// The landers at the impact (the last `/tf` before it) and at the end (the last `/tf`).
    pub landers_at_impact_m: Vec<[f64; 3]>,
    pub landers_end_m: Vec<[f64; 3]>,
    /// Per lander: (time, specific force in the body frame, m/s^2).
    pub imu: Vec<Vec<(f64, [f64; 3])>>,
}

/// A rigid transform `p_map = rotation * p_child + translation` (rotation as matrix rows).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MapFrom {
    pub rotation: [[f64; 3]; 3],
    pub translation_m: [f64; 3],
}

impl MapFrom {
    /// From a ROS transform: a quaternion (x, y, z, w; normalised here) and a translation.
    pub fn from_quat(q: [f64; 4], translation_m: [f64; 3]) -> MapFrom {
        let n = q.iter().map(|c| c * c).sum::<f64>().sqrt();
        let [x, y, z, w] = q.map(|c| c / n);
        let rotation = [
            [1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y)],
            [2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x)],
            [2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y)],
        ];
        MapFrom { rotation, translation_m }
    }

    pub fn apply(&self, p: [f64; 3]) -> [f64; 3] {
        let r = &self.rotation;
        [0, 1, 2].map(|i| r[i][0] * p[0] + r[i][1] * p[1] + r[i][2] * p[2] + self.translation_m[i])
    }
}

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// The impact of the recording at `path`; a recording without `/impact/event` is an error
/// naming the file.
pub fn load(path: &Path) -> anyhow::Result<ImpactRun> {
    let rec = Recording::open(path)?;
    let s = rec.scenario()?;
    let layout = rec.layout();
    let n = usize::from(s.landers);
    let imu_topics: Vec<String> = (0..n).map(|k| format!("/lander_{k:03}/imu")).collect();
    let mut event: Option<ImpactEvent> = None;
    let mut map_from_asteroid: Option<MapFrom> = None;
    let mut status = Vec::new();
    let mut raw_ejecta: Vec<(f64, Vec<[f64; 3]>)> = Vec::new();
    let mut tf: Vec<(f64, Vec<[f64; 3]>)> = Vec::new();
    let mut imu: Vec<Vec<(f64, [f64; 3])>> = vec![Vec::new(); n];
    rec.for_each(|topic, data| {
        match topic {
            "/impact/event" => event = Some(hopswarm_msgs::decode(data)?),
            "/impact/status" => {
                let m: ImpactStatus = hopswarm_msgs::decode(data)?;
                status.push((layout.elapsed_s(&m.header.stamp), m));
            }
            "/impact/ejecta" => {
                let m: Marker = hopswarm_msgs::decode(data)?;
                if m.header.frame_id != "asteroid" {
                    anyhow::bail!("ejecta in frame {:?} (expected \"asteroid\")", m.header.frame_id);
                }
                raw_ejecta
                    .push((layout.elapsed_s(&m.header.stamp), m.points.iter().map(|p| [p.x, p.y, p.z]).collect()));
            }
            "/tf_static" => {
                let m: TFMessage = hopswarm_msgs::decode(data)?;
                for t in m.transforms.iter().filter(|t| t.header.frame_id == "map" && t.child_frame_id == "asteroid") {
                    let (q, v) = (&t.transform.rotation, &t.transform.translation);
                    map_from_asteroid = Some(MapFrom::from_quat([q.x, q.y, q.z, q.w], [v.x, v.y, v.z]));
                }
            }
            "/tf" => {
                let m: TFMessage = hopswarm_msgs::decode(data)?;
                let stamp = m.transforms.first().map_or(0.0, |t| layout.elapsed_s(&t.header.stamp));
                let p = m.transforms.iter().map(|t| t.transform.translation).map(|v| [v.x, v.y, v.z]).collect();
                tf.push((stamp, p));
            }
            _ => {
                if let Some(k) = imu_topics.iter().position(|t| t == topic) {
                    let m: Imu = hopswarm_msgs::decode(data)?;
                    let f = &m.linear_acceleration;
                    imu[k].push((layout.elapsed_s(&m.header.stamp), [f.x, f.y, f.z]));
                }
            }
        }
        Ok(())
    })?;
    let Some(event) = event else {
        anyhow::bail!("{}: no impact in this recording (no /impact/event message)", path.display());
    };
    let map_from = map_from_asteroid.ok_or_else(|| {
        anyhow::anyhow!("{}: no map -> asteroid transform on /tf_static (needed for the ejecta)", path.display())
    })?;
    let spec = s.impact.clone().unwrap_or_default();
    let seismic = hopswarm_world::impact::seismic_of(&spec)
        .map_err(|e| anyhow::anyhow!("{}: the recorded [impact] table: {e}", path.display()))?;
    let impact_s = event.step as f64 * s.dynamics.dt_s;
    // stamps are whole multiples of dt: half a step of slack against rounding
    let before = |t: f64| t <= impact_s + 0.5 * s.dynamics.dt_s;
    let landers_at_impact_m = tf.iter().rev().find(|(t, _)| before(*t)).or(tf.first()).map(|x| x.1.clone());
    let since = |t: f64| t - impact_s;
    Ok(ImpactRun {
        event,
        seismic,
        status: status.into_iter().map(|(t, m)| (since(t), m)).collect(),
        ejecta: raw_ejecta
            .into_iter()
            .map(|(t, pts)| (since(t), pts.into_iter().map(|p| map_from.apply(p)).collect()))
            .collect(),
        landers_at_impact_m: landers_at_impact_m.unwrap_or_default(),
        landers_end_m: tf.last().map(|x| x.1.clone()).unwrap_or_default(),
        imu: imu.into_iter().map(|v| v.into_iter().map(|(t, f)| (since(t), f)).collect()).collect(),
    })
}

/// Indices of up to `n` of `times` (sorted, seconds since the impact) spread geometrically
/// between the first at or after `from_s` (else the first positive one) and the last, without
/// repeats.
pub fn spread_in_time(times: &[f64], n: usize, from_s: f64) -> Vec<usize> {
    let first = times.iter().position(|&t| t >= from_s).or_else(|| times.iter().position(|&t| t > 0.0));
    let Some(first) = first else { return Vec::new() };
    let (t0, t1) = (times[first], times[times.len() - 1]);
    let mut out: Vec<usize> = (0..n)
        .map(|i| {
            let target = if n <= 1 { t1 } else { t0 * (t1 / t0).powf(i as f64 / (n - 1) as f64) };
            (first..times.len())
                .min_by(|&a, &b| (times[a] - target).abs().total_cmp(&(times[b] - target).abs()))
                .unwrap_or(first)
        })
        .collect();
    out.dedup();
    out
}

/// (distance along the tangent plane, height above it) of `p` for the plane through `site`
/// with unit `normal`.
pub fn in_site_plane(p: [f64; 3], site: [f64; 3], normal: [f64; 3]) -> (f64, f64) {
    let d = [p[0] - site[0], p[1] - site[1], p[2] - site[2]];
    let h = d[0] * normal[0] + d[1] * normal[1] + d[2] * normal[2];
    (norm([d[0] - h * normal[0], d[1] - h * normal[1], d[2] - h * normal[2]]), h)
}

/// What became of each lander: lost (in the crater or escaped) or lofted, from the last status.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Fate {
    Fine,
    Lofted,
    Lost,
}

fn fates(run: &ImpactRun, n: usize) -> Vec<Fate> {
    let mut out = vec![Fate::Fine; n];
    if let Some((_, st)) = run.status.last() {
        for &k in &st.landers_lofted {
            if let Some(f) = out.get_mut(usize::from(k)) {
                *f = Fate::Lofted;
            }
        }
        for &k in st.landers_hit.iter().chain(&st.landers_escaped) {
            if let Some(f) = out.get_mut(usize::from(k)) {
                *f = Fate::Lost;
            }
        }
    }
    out
}

/// Snapshot `i` of `n`: viridis without its pale yellow end.
fn snapshot_color(i: usize, n: usize) -> RGBColor {
    ViridisRGB::get_color_normalized(i as f64 / (n.max(2) - 1) as f64 * 0.85, 0.0, 1.0)
}

fn circle(c: [f64; 3], r: f64) -> Vec<(f64, f64)> {
    (0..=180)
        .map(|i| {
            let a = i as f64 / 180.0 * std::f64::consts::TAU;
            (c[0] + r * a.cos(), c[1] + r * a.sin())
        })
        .collect()
}

type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

const CRATER: RGBColor = RGBColor(140, 80, 30);
const SAFE: RGBColor = RGBColor(240, 140, 0);
const LOFTING: RGBColor = RGBColor(200, 30, 30);

/// The four panels of `run` into a PNG at `out`.
pub fn impact(run: &ImpactRun, out: &Path, size: (u32, u32)) -> anyhow::Result<()> {
    let e = &run.event;
    let root = BitMapBackend::new(out, size).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let speed = norm([e.impactor_velocity.x, e.impactor_velocity.y, e.impactor_velocity.z]);
    let title = format!(
        "Impact at step {}: {} kg at {:.0} m/s into {}, crater {:.1} m across ({} regime), {:.2e} kg of ejecta in {} tracers",
        e.step,
        e.impactor_mass_kg,
        speed,
        e.material,
        2.0 * e.crater_radius_m,
        e.regime,
        e.ejecta_mass_kg,
        e.tracers
    );
    let area = root.titled(&title, ("sans-serif", 20)).map_err(err)?;
    let panels = area.split_evenly((2, 2));
    let snaps: Vec<usize> = {
        let live: Vec<usize> = (0..run.ejecta.len()).filter(|&k| !run.ejecta[k].1.is_empty()).collect();
        let times: Vec<f64> = live.iter().map(|&k| run.ejecta[k].0).collect();
        // from 1 s: before that the tracers have barely left the crater
        spread_in_time(&times, 6, 1.0).into_iter().map(|i| live[i]).collect()
    };
    let site = [e.site.x, e.site.y, e.site.z];
    let fate = fates(run, run.landers_end_m.len());
    // the view: the circles and the landers, but not a lander thrown far away
    let cap = 4.0 * e.safe_radius_m.max(e.lofting_radius_m).max(e.crater_radius_m);
    let farthest = run
        .landers_end_m
        .iter()
        .map(|p| (p[0] - site[0]).hypot(p[1] - site[1]))
        .filter(|&r| r <= cap)
        .fold(0.0, f64::max);
    let r_view = 1.15 * farthest.max(e.safe_radius_m).max(e.lofting_radius_m).max(e.crater_radius_m).max(1.0);
    map_view(&panels[0], run, &snaps, &fate, r_view)?;
    side_view(&panels[1], run, &snaps, &fate, r_view)?;
    fate_panel(&panels[2], run)?;
    seismic_panel(&panels[3], run)?;
    root.present().map_err(err)?;
    Ok(())
}

fn map_view(area: &Area, run: &ImpactRun, snaps: &[usize], fate: &[Fate], r: f64) -> anyhow::Result<()> {
    let e = &run.event;
    let site = [e.site.x, e.site.y, e.site.z];
    // equal scales: widen the longer side of the plotting area (label areas and margins off)
    let (w, h) = area.dim_in_pixel();
    let (pw, ph) = ((f64::from(w) - 76.0).max(1.0), (f64::from(h) - 82.0).max(1.0));
    let (hx, hy) = if pw > ph { (r * pw / ph, r) } else { (r, r * ph / pw) };
    let (xs, ys) = ((site[0] - hx)..(site[0] + hx), (site[1] - hy)..(site[1] + hy));
    let mut c = ChartBuilder::on(area)
        .caption("map view (landers at the end; ejecta ground tracks)", ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(32)
        .y_label_area_size(44)
        .build_cartesian_2d(xs.clone(), ys.clone())
        .map_err(err)?;
    c.configure_mesh().x_desc("map x (m)").y_desc("map y (m)").light_line_style(WHITE).draw().map_err(err)?;
    // the latest first, so the compact early snapshots stay visible on top
    for (i, &k) in snaps.iter().enumerate().rev() {
        let color = snapshot_color(i, snaps.len());
        let inside = run.ejecta[k].1.iter().filter(|p| xs.contains(&p[0]) && ys.contains(&p[1]));
        c.draw_series(inside.map(|p| Circle::new((p[0], p[1]), 1, color.mix(0.7).filled()))).map_err(err)?;
    }
    let rings = [
        (e.crater_radius_m, CRATER, format!("crater rim, {:.1} m", e.crater_radius_m)),
        (e.safe_radius_m, SAFE, format!("safe radius, {:.1} m", e.safe_radius_m)),
    ];
    for (radius, color, label) in rings {
        c.draw_series(LineSeries::new(circle(site, radius), color.stroke_width(2)))
            .map_err(err)?
            .label(label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2)));
    }
    c.draw_series(DashedLineSeries::new(circle(site, e.lofting_radius_m), 8, 5, LOFTING.stroke_width(2)))
        .map_err(err)?
        .label(format!("lofting radius, {:.1} m", e.lofting_radius_m))
        .legend(|(x, y)| {
            plotters::element::DashedPathElement::new(vec![(x, y), (x + 18, y)], 5, 3, LOFTING.stroke_width(2))
        });
    c.draw_series(std::iter::once(Cross::new((site[0], site[1]), 6, BLACK.stroke_width(2)))).map_err(err)?;
    let pts: Vec<(f64, f64)> = run.landers_end_m.iter().map(|p| (p[0], p[1])).collect();
    draw_landers(&mut c, &pts, fate)?;
    legend_at(&mut c, SeriesLabelPosition::UpperRight)
}

/// The landers at `pts`: fine ones black dots, lofted ones orange triangles, lost ones red
/// crosses (one legend entry per kind present).
fn draw_landers<'a, 'b: 'a>(c: &mut Chart<'a, 'b>, pts: &[(f64, f64)], fate: &[Fate]) -> anyhow::Result<()> {
    let kinds = [(Fate::Fine, "lander"), (Fate::Lofted, "lofted lander"), (Fate::Lost, "lost lander (hit or escaped)")];
    for (kind, label) in kinds {
        let these: Vec<(f64, f64)> = pts.iter().zip(fate).filter(|(_, f)| **f == kind).map(|(p, _)| *p).collect();
        if these.is_empty() && kind != Fate::Fine {
            continue;
        }
        let a = match kind {
            Fate::Fine => c.draw_series(these.iter().map(|&p| Circle::new(p, 4, BLACK.filled()))),
            Fate::Lofted => c.draw_series(these.iter().map(|&p| TriangleMarker::new(p, 7, SAFE.filled()))),
            Fate::Lost => c.draw_series(these.iter().map(|&p| Cross::new(p, 6, LOFTING.stroke_width(3)))),
        }
        .map_err(err)?;
        a.label(label).legend(move |(x, y)| match kind {
            Fate::Fine => Circle::new((x + 9, y), 4, BLACK.filled()).into_dyn(),
            Fate::Lofted => TriangleMarker::new((x + 9, y), 7, SAFE.filled()).into_dyn(),
            Fate::Lost => Cross::new((x + 9, y), 6, LOFTING.stroke_width(3)).into_dyn(),
        });
    }
    Ok(())
}

fn legend_at<'a, 'b: 'a>(c: &mut Chart<'a, 'b>, at: SeriesLabelPosition) -> anyhow::Result<()> {
    c.configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 13))
        .position(at)
        .draw()
        .map_err(err)
}

fn side_view(area: &Area, run: &ImpactRun, snaps: &[usize], fate: &[Fate], r: f64) -> anyhow::Result<()> {
    let e = &run.event;
    let (site, n) = ([e.site.x, e.site.y, e.site.z], [e.normal.x, e.normal.y, e.normal.z]);
    let landers: Vec<(f64, f64)> = run.landers_end_m.iter().map(|&p| in_site_plane(p, site, n)).collect();
    let snap_pts: Vec<Vec<(f64, f64)>> = snaps
        .iter()
        .map(|&k| run.ejecta[k].1.iter().map(|&p| in_site_plane(p, site, n)).filter(|p| p.0 <= r).collect())
        .collect();
    // up to the 99th percentile of the tracers' heights: a few fast ones would squash the curtain
    let mut heights: Vec<f64> = snap_pts.iter().flatten().map(|p| p.1).collect();
    heights.sort_by(f64::total_cmp);
    let p99 = heights.get(heights.len() * 99 / 100).copied().unwrap_or(0.0);
    let top = (1.3 * p99).clamp(5.0, 1.5 * r);
    let bottom = landers.iter().filter(|p| p.0 <= r).map(|p| p.1).fold(-e.crater_depth_m, f64::min) - 2.0;
    let mut c = ChartBuilder::on(area)
        .caption("side view: the ejecta curtain (rim, lofting and safe radius as in the map)", ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(32)
        .y_label_area_size(44)
        .build_cartesian_2d(0.0..r, bottom..top * 1.05)
        .map_err(err)?;
    c.configure_mesh()
        .x_desc("distance from the site along its tangent plane (m)")
        .y_desc("height above the tangent plane (m)")
        .light_line_style(WHITE)
        .draw()
        .map_err(err)?;
    c.draw_series(LineSeries::new([(0.0, 0.0), (r, 0.0)], RGBColor(150, 150, 150).stroke_width(1))).map_err(err)?;
    for (radius, color) in [(e.crater_radius_m, CRATER), (e.safe_radius_m, SAFE)] {
        c.draw_series(LineSeries::new([(radius, bottom), (radius, top)], color.stroke_width(2))).map_err(err)?;
    }
    c.draw_series(DashedLineSeries::new(
        [(e.lofting_radius_m, bottom), (e.lofting_radius_m, top)],
        8,
        5,
        LOFTING.stroke_width(2),
    ))
    .map_err(err)?;
    for (i, (pts, &k)) in snap_pts.iter().zip(snaps).enumerate().rev() {
        let color = snapshot_color(i, snaps.len());
        let shown = pts.iter().filter(|p| p.1 >= bottom && p.1 <= top * 1.05);
        c.draw_series(shown.map(|&p| Circle::new(p, 1, color.filled())))
            .map_err(err)?
            .label(format!("t + {:.1} s, {} in flight", run.ejecta[k].0, run.ejecta[k].1.len()))
            .legend(move |(x, y)| Circle::new((x + 9, y), 4, color.filled()));
    }
    let shown: Vec<(f64, f64)> = landers.iter().map(|&(d, h)| (d.min(r), h)).collect();
    draw_landers(&mut c, &shown, fate)?;
    legend_at(&mut c, SeriesLabelPosition::UpperRight)
}

fn fate_panel(area: &Area, run: &ImpactRun) -> anyhow::Result<()> {
    let total = f64::from(run.event.tracers.max(1));
    let t_end = run.status.last().map_or(1.0, |s| s.0).max(1.0);
    let mut c = ChartBuilder::on(area)
        .caption("ejecta fate (/impact/status)", ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(32)
        .y_label_area_size(44)
        .build_cartesian_2d(0.0..t_end, 0.0..1.05)
        .map_err(err)?;
    c.configure_mesh()
        .x_desc("time since the impact (s)")
        .y_desc("fraction of the tracers (= of the mass)")
        .light_line_style(WHITE)
        .draw()
        .map_err(err)?;
    type Count = fn(&ImpactStatus) -> u32;
    let series: [(&str, Count); 4] = [
        ("not launched yet", |s| s.tracers_pending),
        ("in flight", |s| s.tracers_in_flight),
        ("landed", |s| s.tracers_landed),
        ("escaped", |s| s.tracers_escaped),
    ];
    for (i, (label, count)) in series.into_iter().enumerate() {
        let last = run.status.last().map_or(0, |s| count(&s.1));
        let pts = run.status.iter().map(|(t, s)| (*t, f64::from(count(s)) / total));
        crate::plot::line(&mut c, pts, i, &format!("{label} ({last} at the end)"))?;
    }
    legend_at(&mut c, SeriesLabelPosition::MiddleLeft)
}

/// One lander's accelerometer around the seismic arrival.
#[derive(Clone, Debug)]
struct Trace {
    lander: usize,
    /// Straight-line range from the site at the impact, m.
    range_m: f64,
    /// (time since the impact s, change of |specific force| from before the impact m/s^2).
    change: Vec<(f64, f64)>,
}

/// Up to `n` of the landers resting through `window` (s since the impact), spread in range from
/// the site. Resting: in contact before the impact (non-zero specific force) and never changing
/// it by more than twice the site's gravity (a hop's thrust or a bounce does; shaking below
/// lofting does not).
fn seismic_landers(run: &ImpactRun, n: usize, window: std::ops::Range<f64>) -> Vec<Trace> {
    let e = &run.event;
    let site = [e.site.x, e.site.y, e.site.z];
    let mut resting: Vec<Trace> = run
        .imu
        .iter()
        .enumerate()
        .filter_map(|(k, samples)| {
            let p = run.landers_at_impact_m.get(k)?;
            let pre = samples.iter().rev().find(|s| s.0 <= 0.0).map(|s| norm(s.1)).filter(|&f| f > 0.0)?;
            let r = norm([p[0] - site[0], p[1] - site[1], p[2] - site[2]]);
            let change: Vec<(f64, f64)> =
                samples.iter().filter(|s| window.contains(&s.0)).map(|&(t, f)| (t, norm(f) - pre)).collect();
            let quiet = change.iter().all(|s| s.1.abs() <= 2.0 * e.local_gravity_m_s2);
            quiet.then_some(Trace { lander: k, range_m: r, change })
        })
        .collect();
    resting.sort_by(|a, b| a.range_m.total_cmp(&b.range_m).then(a.lander.cmp(&b.lander)));
    if resting.len() <= n {
        return resting;
    }
    let m = resting.len() - 1;
    let mut keep: Vec<usize> = (0..n).map(|i| i * m / (n - 1)).collect();
    keep.dedup();
    keep.into_iter().map(|i| resting[i].clone()).collect()
}

fn seismic_panel(area: &Area, run: &ImpactRun) -> anyhow::Result<()> {
    let sm = &run.seismic;
    let packet_s = sm.duration_s();
    let arrival = |r: f64| r / sm.p_wave_speed_m_s;
    let e = &run.event;
    let last_arrival = run
        .landers_at_impact_m
        .iter()
        .map(|p| arrival(norm([p[0] - e.site.x, p[1] - e.site.y, p[2] - e.site.z])))
        .fold(0.0, f64::max);
    // the IMU's sample interval: the smallest gap between samples
    let dt = run
        .imu
        .iter()
        .flat_map(|s| s.windows(2).map(|w| w[1].0 - w[0].0))
        .filter(|&d| d > 0.0)
        .fold(f64::INFINITY, f64::min);
    let dt = if dt.is_finite() { dt } else { 0.0 };
    let (t0, t1) = (-(1.0f64.max(2.0 * dt)), last_arrival + packet_s + (2.0f64).max(3.0 * dt));
    let chosen = seismic_landers(run, 5, t0..t1);
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for trace in &chosen {
        for &(_, v) in &trace.change {
            (lo, hi) = (lo.min(v * 1e6), hi.max(v * 1e6));
        }
    }
    if !lo.is_finite() || hi - lo < 1e-3 {
        (lo, hi) = (lo.min(0.0) - 1.0, hi.max(0.0) + 1.0);
    }
    let pad = 0.08 * (hi - lo);
    let (lo, hi) = (lo - pad, hi + pad);
    let mut caption =
        format!("seismic: resting landers' IMU (dashed: arrival r / v_p, v_p {} m/s)", sm.p_wave_speed_m_s);
    if dt > packet_s {
        caption = format!("seismic: IMU every {dt:.1} s, coarser than the {packet_s:.1} s wave: not resolved");
    }
    let mut c = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(32)
        .y_label_area_size(52)
        .build_cartesian_2d(t0..t1, lo..hi)
        .map_err(err)?;
    c.configure_mesh()
        .x_desc("time since the impact (s)")
        .y_desc("change of |specific force| (µm/s²)")
        .light_line_style(WHITE)
        .draw()
        .map_err(err)?;
    let (rmin, rmax) =
        chosen.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), c| (a.min(c.range_m), b.max(c.range_m)));
    for Trace { lander: k, range_m: r, change } in &chosen {
        let color = ViridisRGB::get_color_normalized(
            if rmax > rmin { (r - rmin) / (rmax - rmin) * 0.85 } else { 0.0 },
            0.0,
            1.0,
        );
        let pts: Vec<(f64, f64)> = change.iter().map(|&(t, v)| (t, v * 1e6)).collect();
        c.draw_series(LineSeries::new(pts.clone(), color.stroke_width(2)))
            .map_err(err)?
            .label(format!("lander {k}, {r:.1} m"))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2)));
        c.draw_series(pts.iter().map(|&p| Circle::new(p, 2, color.filled()))).map_err(err)?;
        let ta = arrival(*r);
        c.draw_series(DashedLineSeries::new([(ta, lo), (ta, hi)], 6, 4, color.stroke_width(1))).map_err(err)?;
    }
    if chosen.is_empty() {
        c.draw_series(std::iter::once(Text::new(
            "no lander resting on the ground around the arrival",
            (t0 + 0.05 * (t1 - t0), 0.0),
            ("sans-serif", 14),
        )))
        .map_err(err)?;
    }
    legend_at(&mut c, SeriesLabelPosition::UpperRight)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn snapshots_spread_geometrically_without_repeats() {
        let times: Vec<f64> = (0..=120).map(|k| k as f64 + 0.1).collect();
        // 0.1 * 1201^(i/3): 0.1, 1.06, 11.3, 120.1
        assert_eq!(spread_in_time(&times, 4, 0.0), vec![0, 1, 11, 120]);
        // 1.1 * (120.1 / 1.1)^(i/2): 1.1, 11.49, 120.1 (nearest: 1.1, 11.1, 120.1)
        assert_eq!(spread_in_time(&times, 3, 1.0), vec![1, 11, 120]);
        assert_eq!(spread_in_time(&[0.5, 0.6], 6, 1.0), vec![0, 1]);
        assert!(spread_in_time(&[-1.0, 0.0], 3, 1.0).is_empty());
    }

    #[test]
    fn the_site_plane_splits_distance_and_height() {
        let n = [0.0, 0.6, 0.8];
        let (d, h) = in_site_plane([3.0, 0.6 * 2.0, 0.8 * 2.0 + 1.0], [0.0, 0.0, 1.0], n);
        assert!((h - 2.0).abs() < 1e-12 && (d - 3.0).abs() < 1e-12, "{d} {h}");
    }

    #[test]
    fn the_transform_of_a_quarter_turn_about_z() {
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let t = MapFrom::from_quat([0.0, 0.0, h, h], [1.0, 2.0, 3.0]);
        let p = t.apply([1.0, 0.0, 0.0]);
        assert!((p[0] - 1.0).abs() < 1e-12 && (p[1] - 3.0).abs() < 1e-12 && (p[2] - 3.0).abs() < 1e-12, "{p:?}");
    }
}
