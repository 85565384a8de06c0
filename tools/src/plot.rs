//! `hopswarm plot`: pictures of recordings (PNG, with `plotters`).
//!
//! - `positions`: lander positions, radio links (within R_c) and obstacles at chosen steps, one
//!   panel per step (the paper's Figs 15 and 17; the impact site's safe radius is drawn for ring
//!   missions);
//! - `coverage`: coverage against step for one or several recordings (Fig 16, e.g. a D sweep),
//!   labelled by each run's required degree;
//! - `evolution` (Figs 18-19), `lander`, `gravity`, `impact`, and the design search's `pareto`
//!   and `designs` ([`crate::plot_evolve`]).

use crate::cli::{PlotArgs, PlotKind};
use crate::common::out;
use crate::fail::{Failure, OrInput as _};
use crate::info::{Info, Recording};
use hopswarm_msgs::lander_msgs::SwarmMetrics;
use hopswarm_msgs::tf2_msgs::TFMessage;
use hopswarm_scenario::layout::Layout;
use hopswarm_scenario::{MissionKind, Scenario};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::path::Path;

/// What a plot needs from one recording.
pub struct Run {
    pub label: String,
    pub scenario: Scenario,
    pub layout: Layout,
    /// Positions after each step (index k: after step k); index 0 is prepended with the
    /// deployment positions, so `positions[k]` is the state at the start of step k.
    pub positions: Vec<Vec<[f64; 2]>>,
    pub metrics: Vec<SwarmMetrics>,
    /// What the recording holds.
    pub info: Info,
}

/// `hopswarm plot`: draws `--kind` of the files into `--out` and prints its path. A bad
/// `--size`, the wrong number of files or a file that cannot be drawn is bad input.
pub fn command(a: PlotArgs) -> Result<(), Failure> {
    let size = image_size(&a.size)?;
    let (files, png) = (&a.files, &a.out);
    match a.kind {
        PlotKind::Evolution => evolution(single(files, "evolution")?, png, size).or_input()?,
        PlotKind::Pareto => crate::plot_evolve::pareto(single(files, "pareto")?, png, size).or_input()?,
        PlotKind::Designs => crate::plot_evolve::designs(single(files, "designs")?, png, size).or_input()?,
        PlotKind::Lander => crate::plot_lander::load(single(files, "lander")?, a.lander)
            .and_then(|series| crate::plot_lander::lander(&series, png, size))
            .or_input()?,
        PlotKind::Gravity => crate::plot_lander::gravity(single(files, "gravity")?, png, size).or_input()?,
        PlotKind::Impact => crate::plot_impact::load(single(files, "impact")?)
            .and_then(|run| crate::plot_impact::impact(&run, png, size))
            .or_input()?,
        PlotKind::Positions => {
            let runs = load_all(files)?;
            if runs.len() != 1 {
                return Err(Failure::input("--kind positions takes exactly one recording"));
            }
            let last = runs[0].positions.len() as u64 - 1;
            let steps = if a.at.is_empty() { vec![0, last / 2, last] } else { a.at.clone() };
            positions(&runs[0], &steps, png, size).or_input()?;
        }
        PlotKind::Coverage => coverage(&load_all(files)?, png, size)?,
    }
    out(&format!("{}\n", png.display()))
}

/// `--size WIDTHxHEIGHT`, each 200..=8000 pixels.
fn image_size(size: &str) -> Result<(u32, u32), Failure> {
    size.split_once('x')
        .and_then(|(w, h)| Some((w.parse::<u32>().ok()?, h.parse::<u32>().ok()?)))
        .filter(|&(w, h)| (200..=8000).contains(&w) && (200..=8000).contains(&h))
        .ok_or_else(|| Failure::input(format!("--size {size}: expected WIDTHxHEIGHT, each 200..=8000")))
}

/// The one file of `--kind what`.
fn single<'a>(files: &'a [std::path::PathBuf], what: &str) -> Result<&'a Path, Failure> {
    match files {
        [file] => Ok(file),
        _ => Err(Failure::input(format!("--kind {what} takes exactly one file"))),
    }
}

/// Every recording, in order; the first that cannot be read is bad input.
fn load_all(files: &[std::path::PathBuf]) -> Result<Vec<Run>, Failure> {
    files.iter().map(|f| load(f).or_input()).collect()
}

pub fn load(path: &Path) -> anyhow::Result<Run> {
    let rec = Recording::open(path)?;
    let scenario = rec.scenario()?;
    let layout = Layout::generate(&scenario, "recorded scenario")?;
    let mut positions = vec![layout.positions_m.clone()];
    let mut metrics = Vec::new();
    rec.for_each(|topic, data| {
        match topic {
            "/tf" => {
                let tf: TFMessage = hopswarm_msgs::decode(data)?;
                positions.push(
                    tf.transforms.iter().map(|t| [t.transform.translation.x, t.transform.translation.y]).collect(),
                );
            }
            "/swarm/metrics" => metrics.push(hopswarm_msgs::decode(data)?),
            _ => {}
        }
        Ok(())
    })?;
    let label = format!("{} D={} seed {}", scenario.name, scenario.planner.degree, scenario.seed);
    Ok(Run { label, scenario, layout, positions, metrics, info: rec.info })
}

pub(crate) fn err(e: impl std::fmt::Display) -> anyhow::Error {
    anyhow::anyhow!("drawing: {e}")
}

/// Fig 15/17 style: one panel per requested step.
pub fn positions(run: &Run, steps: &[u64], out: &Path, size: (u32, u32)) -> anyhow::Result<()> {
    let last = run.positions.len() as u64 - 1;
    for &k in steps {
        if k > last {
            anyhow::bail!("--at {k}: the recording holds steps 0..={last}");
        }
    }
    let root = BitMapBackend::new(out, size).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let cols = steps.len().clamp(1, 3);
    let rows = steps.len().div_ceil(cols);
    let panels = root.split_evenly((rows, cols));
    let s = &run.scenario;
    let (min, max) = (s.area.min_m, s.area.max_m);
    for (panel, &k) in panels.iter().zip(steps) {
        let mut chart = ChartBuilder::on(panel)
            .caption(format!("{} — step {k}", run.label), ("sans-serif", 18))
            .margin(8)
            .x_label_area_size(28)
            .y_label_area_size(36)
            .build_cartesian_2d(min[0]..max[0], min[1]..max[1])
            .map_err(err)?;
        chart.configure_mesh().x_desc("x (m)").y_desc("y (m)").light_line_style(WHITE).draw().map_err(err)?;
        if s.mission.kind == MissionKind::Ring {
            let c = s.mission.site_m;
            let r = s.mission.safe_radius_m;
            let ring: Vec<(f64, f64)> = (0..=120)
                .map(|i| {
                    let a = i as f64 / 120.0 * std::f64::consts::TAU;
                    (c[0] + r * a.cos(), c[1] + r * a.sin())
                })
                .collect();
            chart.draw_series(LineSeries::new(ring, RGBColor(240, 140, 0).stroke_width(2))).map_err(err)?;
            chart
                .draw_series(std::iter::once(Cross::new((c[0], c[1]), 6, RGBColor(240, 140, 0).stroke_width(2))))
                .map_err(err)?;
        }
        let p = &run.positions[k as usize];
        let rc2 = s.radio.comm_range_m * s.radio.comm_range_m;
        let mut links = Vec::new();
        for (i, a) in p.iter().enumerate() {
            for b in &p[i + 1..] {
                if (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) <= rc2 {
                    links.push([(a[0], a[1]), (b[0], b[1])]);
                }
            }
        }
        chart
            .draw_series(
                links.into_iter().map(|l| PathElement::new(l.to_vec(), RGBColor(90, 120, 200).stroke_width(1))),
            )
            .map_err(err)?;
        chart
            .draw_series(run.layout.obstacles.iter().map(|o| {
                // radius in pixels from the panel's x scale
                let (w, _) = panel.dim_in_pixel();
                let px = (o.radius_m / (max[0] - min[0]) * w as f64).max(2.0) as i32;
                Circle::new((o.center_m[0], o.center_m[1]), px, RED.filled())
            }))
            .map_err(err)?;
        chart.draw_series(p.iter().map(|a| Circle::new((a[0], a[1]), 3, BLACK.filled()))).map_err(err)?;
    }
    root.present().map_err(err)?;
    Ok(())
}

/// Fig 16 style: coverage against step, one line per run.
pub fn coverage(runs: &[Run], out: &Path, size: (u32, u32)) -> anyhow::Result<()> {
    let root = BitMapBackend::new(out, size).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let steps = runs.iter().map(|r| r.metrics.len()).max().unwrap_or(1).max(1) as f64;
    let mut chart = ChartBuilder::on(&root)
        .caption("Coverage of the target area", ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(48)
        .build_cartesian_2d(0.0..steps, 0.0..1.0)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("step")
        .y_desc("coverage (fraction of free area)")
        .light_line_style(WHITE)
        .draw()
        .map_err(err)?;
    for (i, r) in runs.iter().enumerate() {
        line(&mut chart, r.metrics.iter().map(|m| (m.step as f64 + 1.0, m.coverage)), i, &r.label)?;
    }
    legend(&mut chart)?;
    root.present().map_err(err)?;
    Ok(())
}

/// Figs 18-19 style, from `hopswarm evolve`'s `generations.csv` (means over the runs): left,
/// the component fitnesses A_n, D_n, T_n, E_n of each generation's best design (by eq 18);
/// right, eq (18) of the best design and the population's mean.
pub fn evolution(csv: &Path, out: &Path, size: (u32, u32)) -> anyhow::Result<()> {
    let text = std::fs::read_to_string(csv).map_err(|e| anyhow::anyhow!("{}: cannot read: {e}", csv.display()))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let col = |name: &str| {
        header.iter().position(|h| *h == name).ok_or_else(|| {
            anyhow::anyhow!("{}: no column `{name}` (expected the generations.csv of hopswarm evolve)", csv.display())
        })
    };
    let names = ["best_area", "best_degree", "best_time", "best_energy", "best_overall", "mean_overall"];
    let idx: Vec<usize> = names.iter().map(|n| col(n)).collect::<Result<_, _>>()?;
    let gen_col = col("generation")?;
    let mut rows: Vec<(f64, Vec<f64>)> = Vec::new();
    for (k, line) in lines.enumerate() {
        let f: Vec<&str> = line.split(',').collect();
        let num = |i: usize| {
            f.get(i)
                .and_then(|v| v.parse::<f64>().ok())
                .filter(|v| v.is_finite())
                .ok_or_else(|| anyhow::anyhow!("{}: line {}: column {} is not a number", csv.display(), k + 2, i + 1))
        };
        rows.push((num(gen_col)?, idx.iter().map(|&i| num(i)).collect::<Result<_, _>>()?));
    }
    if rows.is_empty() {
        anyhow::bail!("{}: no generations", csv.display());
    }
    let last = rows.last().map_or(1.0, |r| r.0).max(1.0);
    let root = BitMapBackend::new(out, size).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let (left, right) = root.split_horizontally(size.0 / 2);
    let panels = [
        (
            left,
            "Component fitness of the best design (Fig 18)",
            vec![(0, "A_n coverage"), (1, "D_n degree"), (2, "T_n settling time"), (3, "E_n energy")],
        ),
        (right, "Overall fitness, eq (18) (Fig 19)", vec![(4, "best"), (5, "population mean")]),
    ];
    for (area, title, series) in panels {
        let mut chart = ChartBuilder::on(&area)
            .caption(title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(44)
            .build_cartesian_2d(0.0..last, 0.0..1.05)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("generation")
            .y_desc("fitness (mean over runs)")
            .light_line_style(WHITE)
            .draw()
            .map_err(err)?;
        for (i, (k, label)) in series.into_iter().enumerate() {
            line(&mut chart, rows.iter().map(|(g, v)| (*g, v[k])), i, label)?;
        }
        legend(&mut chart)?;
    }
    root.present().map_err(err)?;
    Ok(())
}

/// A chart with f64 axes on a bitmap.
pub(crate) type Chart<'a, 'b> = ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Draw one labelled line in the palette's `i`-th colour.
pub(crate) fn line(
    chart: &mut Chart,
    points: impl IntoIterator<Item = (f64, f64)>,
    i: usize,
    label: &str,
) -> anyhow::Result<()> {
    let color = Palette99::pick(i).to_rgba();
    chart
        .draw_series(LineSeries::new(points, color.stroke_width(2)))
        .map_err(err)?
        .label(label)
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2)));
    Ok(())
}

/// The series labels, lower right.
pub(crate) fn legend<'a, 'b: 'a>(chart: &mut Chart<'a, 'b>) -> anyhow::Result<()> {
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .position(SeriesLabelPosition::LowerRight)
        .draw()
        .map_err(err)
}
