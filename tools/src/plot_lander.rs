//! `hopswarm plot --kind lander` and `--kind gravity`: pictures of the rigid-body model.
//!
//! - `lander` (the paper's Figs 7-10): one lander's hop trajectory (distance over the ground
//!   from its start against height, in `map`), its Euler angles (roll, pitch, yaw of
//!   `map_from_body`, ZYX), its body rates (the IMU's gyro) and its wheel speeds, against sim
//!   time, from `/lander_NNN/odom`, `/lander_NNN/imu` and `/lander_NNN/status`;
//! - `gravity` (Fig 2): the gravity magnitude of the recording's shape model (exact polyhedron,
//!   the scenario's density, no spin) in the body's equatorial plane z = 0, with the surface
//!   outline where the plane cuts the mesh.

use crate::info::Recording;
use crate::plot::{err, legend, line};
use hopswarm_asteroid::Polyhedron;
use hopswarm_msgs::lander_msgs::LanderStatus;
use hopswarm_msgs::nav_msgs::Odometry;
use hopswarm_msgs::sensor_msgs::Imu;
use hopswarm_scenario::{Model, TerrainKind};
use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;
use rayon::prelude::*;
use std::path::Path;

/// One lander's recorded telemetry.
pub struct LanderSeries {
    pub lander: u16,
    /// (time s, position m, quaternion xyzw)
    pub pose: Vec<(f64, [f64; 3], [f64; 4])>,
    /// (time s, gyro rad/s)
    pub gyro: Vec<(f64, [f64; 3])>,
    /// (time s, wheel speeds rad/s)
    pub wheels: Vec<(f64, [f64; 3])>,
}

/// Lander `k`'s telemetry from a rigid-body recording.
pub fn load(path: &Path, k: u16) -> anyhow::Result<LanderSeries> {
    let rec = Recording::open(path)?;
    let s = rec.scenario_with_lander(k)?;
    let layout = rec.layout();
    if s.dynamics.model != Model::RigidBody {
        anyhow::bail!(
            "{}: --kind lander needs a rigid_body recording (this one is planar: no attitude or wheels)",
            path.display()
        );
    }
    let ns = format!("/lander_{k:03}");
    let (odom, imu, status) = (format!("{ns}/odom"), format!("{ns}/imu"), format!("{ns}/status"));
    let mut out = LanderSeries { lander: k, pose: Vec::new(), gyro: Vec::new(), wheels: Vec::new() };
    rec.for_each(|topic, data| {
        if topic == odom {
            let m: Odometry = hopswarm_msgs::decode(data)?;
            let (p, q) = (&m.pose.pose.position, &m.pose.pose.orientation);
            out.pose.push((layout.elapsed_s(&m.header.stamp), [p.x, p.y, p.z], [q.x, q.y, q.z, q.w]));
        } else if topic == imu {
            let m: Imu = hopswarm_msgs::decode(data)?;
            let w = &m.angular_velocity;
            out.gyro.push((layout.elapsed_s(&m.header.stamp), [w.x, w.y, w.z]));
        } else if topic == status {
            let m: LanderStatus = hopswarm_msgs::decode(data)?;
            let w = m.wheel_speed_rad_s;
            out.wheels.push((layout.elapsed_s(&m.header.stamp), [w[0], w[1], w[2]]));
        }
        Ok(())
    })?;
    if out.pose.is_empty() {
        anyhow::bail!("{}: no {odom} messages", path.display());
    }
    Ok(out)
}

/// Roll, pitch, yaw (ZYX, degrees) of a unit quaternion (x, y, z, w).
pub fn euler_deg(q: [f64; 4]) -> [f64; 3] {
    let [x, y, z, w] = q;
    let roll = (2.0 * (w * x + y * z)).atan2(1.0 - 2.0 * (x * x + y * y));
    let pitch = (2.0 * (w * y - z * x)).clamp(-1.0, 1.0).asin();
    let yaw = (2.0 * (w * z + x * y)).atan2(1.0 - 2.0 * (y * y + z * z));
    [roll.to_degrees(), pitch.to_degrees(), yaw.to_degrees()]
}

fn range(values: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !lo.is_finite() {
        return 0.0..1.0;
    }
    let pad = ((hi - lo) * 0.05).max(1e-9);
    (lo - pad)..(hi + pad)
}

/// A time-series panel: (samples, title, unit, the three series' names).
type Panel<'a> = (&'a [(f64, [f64; 3])], &'a str, &'a str, [&'a str; 3]);

/// Figs 7-10: four panels of lander `series`.
pub fn lander(series: &LanderSeries, out: &Path, size: (u32, u32)) -> anyhow::Result<()> {
    let root = BitMapBackend::new(out, size).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let panels = root.split_evenly((2, 2));
    let t_range = range(series.pose.iter().map(|p| p.0));
    let start = series.pose[0].1;
    let traj: Vec<(f64, f64)> = series
        .pose
        .iter()
        .map(|(_, p, _)| (((p[0] - start[0]).powi(2) + (p[1] - start[1]).powi(2)).sqrt(), p[2] - start[2]))
        .collect();
    let k = series.lander;
    // (a) trajectory
    {
        let mut c = ChartBuilder::on(&panels[0])
            .caption(format!("lander {k}: trajectory in map (Fig 7)"), ("sans-serif", 16))
            .margin(10)
            .x_label_area_size(32)
            .y_label_area_size(48)
            .build_cartesian_2d(range(traj.iter().map(|p| p.0)), range(traj.iter().map(|p| p.1)))
            .map_err(err)?;
        c.configure_mesh()
            .x_desc("distance from start over the ground (m)")
            .y_desc("height (m)")
            .draw()
            .map_err(err)?;
        line(&mut c, traj.iter().copied(), 0, "path")?;
    }
    // (b) Euler angles, (c) rates, (d) wheel speeds
    let euler: Vec<(f64, [f64; 3])> = series.pose.iter().map(|(t, _, q)| (*t, euler_deg(*q))).collect();
    let rpm: Vec<(f64, [f64; 3])> =
        series.wheels.iter().map(|(t, w)| (*t, w.map(|v| v * 60.0 / (2.0 * std::f64::consts::PI)))).collect();
    let deg_s: Vec<(f64, [f64; 3])> = series.gyro.iter().map(|(t, w)| (*t, w.map(f64::to_degrees))).collect();
    let specs: [Panel; 3] = [
        (&euler, "Euler angles (Fig 8)", "angle (deg)", ["roll", "pitch", "yaw"]),
        (&deg_s, "body rates, gyro (Fig 9)", "rate (deg/s)", ["x", "y", "z"]),
        (&rpm, "reaction wheel speeds (Fig 10)", "speed (rpm)", ["wheel x", "wheel y", "wheel z"]),
    ];
    for (panel, (data, title, unit, names)) in panels[1..].iter().zip(specs) {
        let mut c = ChartBuilder::on(panel)
            .caption(format!("lander {k}: {title}"), ("sans-serif", 16))
            .margin(10)
            .x_label_area_size(32)
            .y_label_area_size(48)
            .build_cartesian_2d(t_range.clone(), range(data.iter().flat_map(|(_, v)| v.iter().copied())))
            .map_err(err)?;
        c.configure_mesh().x_desc("sim time (s)").y_desc(unit).draw().map_err(err)?;
        for (i, name) in names.iter().enumerate() {
            line(&mut c, data.iter().map(|(t, v)| (*t, v[i])), i, name)?;
        }
        legend(&mut c)?;
    }
    root.present().map_err(err)?;
    Ok(())
}

/// Fig 2: |g| of the recording's shape in the plane z = 0.
pub fn gravity(path: &Path, out: &Path, size: (u32, u32)) -> anyhow::Result<()> {
    let rec = Recording::open(path)?;
    let s = rec.scenario()?;
    if s.dynamics.model != Model::RigidBody || s.terrain.kind == TerrainKind::Flat {
        anyhow::bail!(
            "{}: --kind gravity needs a rigid_body recording on a mesh terrain (two_lobed or castalia)",
            path.display()
        );
    }
    let mesh = hopswarm_terrain_io::load_mesh(&s, path)?.expect("a mesh terrain has a mesh");
    let poly = Polyhedron::with_codata_g(&mesh, s.terrain.density_kg_m3)?;
    let grid = Grid::of(&poly, &mesh, size.0);
    let (x0, x1, y0, y1) = grid.bounds;
    let (gmin, gmax) = grid.g.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &v| (a.min(v), b.max(v)));
    let root = BitMapBackend::new(out, size).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let (plot_area, bar_area) = root.split_horizontally(size.0 - 110);
    let mut c = ChartBuilder::on(&plot_area)
        .caption(
            format!(
                "|g| in the plane z = 0 of {} (density {} kg/m^3, no spin) (Fig 2)",
                terrain_name(&s),
                s.terrain.density_kg_m3
            ),
            ("sans-serif", 16),
        )
        .margin(10)
        .x_label_area_size(32)
        .y_label_area_size(56)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    c.configure_mesh().x_desc("x (m)").y_desc("y (m)").disable_mesh().draw().map_err(err)?;
    let (cols, (dx, dy)) = (grid.cols, grid.cell);
    c.draw_series(grid.g.iter().enumerate().map(|(i, &v)| {
        let (r, col) = (i / cols, i % cols);
        let (xa, ya) = (x0 + col as f64 * dx, y0 + r as f64 * dy);
        Rectangle::new([(xa, ya), (xa + dx, ya + dy)], ViridisRGB::get_color_normalized(v, gmin, gmax).filled())
    }))
    .map_err(err)?;
    // the outline: where each face crosses z = 0
    c.draw_series(outline(&mesh).into_iter().map(|s| PathElement::new(s.to_vec(), WHITE.stroke_width(2))))
        .map_err(err)?;
    colour_bar(&bar_area, gmin, gmax)?;
    root.present().map_err(err)?;
    Ok(())
}

/// |g| on a grid of cells over the shape's x-y extent (padded by a quarter), in the plane
/// z = 0, about one cell per 6 pixels of an image `width` wide.
struct Grid {
    /// x0, x1, y0, y1 (m).
    bounds: (f64, f64, f64, f64),
    cols: usize,
    /// A cell's width and height (m).
    cell: (f64, f64),
    /// |g| of each cell at its centre, row by row from y0 (m/s^2).
    g: Vec<f64>,
}

impl Grid {
    fn of(poly: &Polyhedron, mesh: &hopswarm_asteroid::Mesh, width: u32) -> Grid {
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for v in mesh.vertices() {
            for k in 0..2 {
                lo[k] = lo[k].min(v[k]);
                hi[k] = hi[k].max(v[k]);
            }
        }
        let pad = 0.25 * (hi[0] - lo[0]).max(hi[1] - lo[1]);
        let (x0, x1, y0, y1) = (lo[0] - pad, hi[0] + pad, lo[1] - pad, hi[1] + pad);
        let cols = (width / 6).clamp(40, 240) as usize;
        let rows = ((cols as f64) * (y1 - y0) / (x1 - x0)).round().max(10.0) as usize;
        let (dx, dy) = ((x1 - x0) / cols as f64, (y1 - y0) / rows as f64);
        let g: Vec<f64> = (0..rows * cols)
            .into_par_iter()
            .map(|i| {
                let (r, c) = (i / cols, i % cols);
                let p = [x0 + (c as f64 + 0.5) * dx, y0 + (r as f64 + 0.5) * dy, 0.0];
                let (_, a) = poly.accel_potential(p);
                (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
            })
            .collect();
        Grid { bounds: (x0, x1, y0, y1), cols, cell: (dx, dy), g }
    }
}

/// The shape's outline in the plane z = 0: one segment per face that crosses it.
fn outline(mesh: &hopswarm_asteroid::Mesh) -> Vec<[(f64, f64); 2]> {
    mesh.faces()
        .iter()
        .filter_map(|f| {
            let v = f.map(|i| mesh.vertices()[i as usize]);
            let mut pts = Vec::new();
            for (a, b) in [(v[0], v[1]), (v[1], v[2]), (v[2], v[0])] {
                if (a[2] < 0.0) != (b[2] < 0.0) {
                    let t = a[2] / (a[2] - b[2]);
                    pts.push((a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])));
                }
            }
            (pts.len() == 2).then(|| [pts[0], pts[1]])
        })
        .collect()
}

/// The colour bar of |g| from `gmin` to `gmax` (m/s^2), labelled in mm/s^2.
fn colour_bar(
    area: &DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>,
    gmin: f64,
    gmax: f64,
) -> anyhow::Result<()> {
    let mut bar = ChartBuilder::on(area)
        .margin_top(40)
        .margin_bottom(42)
        .margin_right(10)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..1.0, gmin * 1e3..gmax * 1e3)
        .map_err(err)?;
    bar.configure_mesh()
        .disable_x_axis()
        .disable_mesh()
        .y_desc("|g| (mm/s^2)")
        .y_label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 14))
        .draw()
        .map_err(err)?;
    let steps = 100;
    bar.draw_series((0..steps).map(|i| {
        let (a, b) = (i as f64 / steps as f64, (i + 1) as f64 / steps as f64);
        let (va, vb) = (gmin + a * (gmax - gmin), gmin + b * (gmax - gmin));
        Rectangle::new([(0.0, va * 1e3), (1.0, vb * 1e3)], ViridisRGB::get_color_normalized(va, gmin, gmax).filled())
    }))
    .map_err(err)?;
    Ok(())
}

fn terrain_name(s: &hopswarm_scenario::Scenario) -> &'static str {
    match s.terrain.kind {
        TerrainKind::Castalia => "Castalia",
        TerrainKind::TwoLobed => "the two-lobed body",
        TerrainKind::Flat => "the flat terrain",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn euler_angles_of_simple_rotations() {
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let near = |a: [f64; 3], b: [f64; 3]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-9);
        assert!(near(euler_deg([0.0, 0.0, 0.0, 1.0]), [0.0, 0.0, 0.0]));
        assert!(near(euler_deg([h, 0.0, 0.0, h]), [90.0, 0.0, 0.0]));
        // pitch away from gimbal lock (at 90 deg roll and yaw are not defined)
        let (s30, c30) = (30f64.to_radians().sin(), 30f64.to_radians().cos());
        assert!(near(euler_deg([0.0, s30, 0.0, c30]), [0.0, 60.0, 0.0]));
        assert!(near(euler_deg([0.0, 0.0, h, h]), [0.0, 0.0, 90.0]));
    }
}
