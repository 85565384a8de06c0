//! `hopswarm plot --kind pareto` and `--kind designs`: pictures of the design search.
//!
//! - `pareto`: the final Pareto fronts of `hopswarm evolve`'s `pareto.csv`, one colour per run,
//!   in design space (N against D) and in three projections of objective space (A_n against
//!   D_n, T_n and E_n); the best design of `finalists.csv` beside it, when there, as a cross;
//! - `designs`: coverage and the survivors' minimum degree of designs against the fraction
//!   killed, one line per design (a CSV `objectives,killed_percent,design,coverage,min_degree`,
//!   as `launch_scripts/evolution_answer.sh` writes it).

use crate::plot::{err, legend, line, Chart};
use plotters::prelude::*;
use std::collections::BTreeMap;
use std::path::Path;

/// A CSV's rows as maps from column name to cell, with the file named in errors.
fn table(csv: &Path, needs: &[&str], what: &str) -> anyhow::Result<Vec<BTreeMap<String, String>>> {
    let text = std::fs::read_to_string(csv).map_err(|e| anyhow::anyhow!("{}: cannot read: {e}", csv.display()))?;
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap_or("").split(',').map(str::to_string).collect();
    if let Some(missing) = needs.iter().find(|n| !header.iter().any(|h| h == *n)) {
        anyhow::bail!("{}: no column `{missing}` (expected {what})", csv.display());
    }
    let rows: Vec<BTreeMap<String, String>> = lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| header.iter().cloned().zip(l.split(',').map(str::to_string)).collect())
        .collect();
    if rows.is_empty() {
        anyhow::bail!("{}: no rows", csv.display());
    }
    Ok(rows)
}

/// Cell `col` of row `k` (0-based, after the header) as a finite number.
fn num(csv: &Path, rows: &[BTreeMap<String, String>], k: usize, col: &str) -> anyhow::Result<f64> {
    rows[k]
        .get(col)
        .and_then(|v| v.parse::<f64>().ok())
        .filter(|v| v.is_finite())
        .ok_or_else(|| anyhow::anyhow!("{}: line {}: column `{col}` is not a number", csv.display(), k + 2))
}

/// A captioned chart on `area` with these axes, their descriptions and the search pictures'
/// label sizes.
fn panel<'a, 'b>(
    area: &'a DrawingArea<BitMapBackend<'b>, plotters::coord::Shift>,
    title: &str,
    (xd, yd): (&str, &str),
    (xr, yr): (std::ops::Range<f64>, std::ops::Range<f64>),
) -> anyhow::Result<Chart<'a, 'b>> {
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(52)
        .build_cartesian_2d(xr, yr)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(xd)
        .y_desc(yd)
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 15))
        .light_line_style(WHITE)
        .draw()
        .map_err(err)?;
    Ok(chart)
}

const PARETO_COLUMNS: [&str; 7] = ["run", "landers", "required_degree", "area", "degree", "time", "energy"];

/// `--kind pareto`: the final fronts of `pareto.csv` (and the best design of the
/// `finalists.csv` beside it).
pub fn pareto(csv: &Path, out: &Path, size: (u32, u32)) -> anyhow::Result<()> {
    let rows = table(csv, &PARETO_COLUMNS, "the pareto.csv of hopswarm evolve")?;
    let mut points: Vec<(usize, [f64; 6])> = Vec::with_capacity(rows.len());
    for k in 0..rows.len() {
        let v: Vec<f64> = PARETO_COLUMNS.iter().map(|c| num(csv, &rows, k, c)).collect::<Result<_, _>>()?;
        points.push((v[0] as usize, [v[1], v[2], v[3], v[4], v[5], v[6]]));
    }
    let best = csv.parent().map(|d| d.join("finalists.csv")).filter(|f| f.exists()).map_or(Ok(None), |f| {
        let rows = table(&f, &PARETO_COLUMNS[1..], "the finalists.csv of hopswarm evolve")?;
        let v: Vec<f64> = PARETO_COLUMNS[1..].iter().map(|c| num(&f, &rows, 0, c)).collect::<Result<_, _>>()?;
        Ok::<_, anyhow::Error>(Some([v[0], v[1], v[2], v[3], v[4], v[5]]))
    })?;
    let root = BitMapBackend::new(out, size).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let panels = root.split_evenly((2, 2));
    let max_n = points.iter().map(|p| p.1[0]).fold(0.0, f64::max).max(10.0) * 1.05;
    let specs = [
        ("Final fronts in design space", "landers N", "required degree D", 0, 1, (0.0..max_n, -0.5..7.5)),
        ("A_n against D_n", "D_n (degree)", "A_n (coverage)", 3, 2, (0.0..1.05, 0.0..1.05)),
        ("A_n against T_n", "T_n (settling time)", "A_n (coverage)", 4, 2, (0.0..1.05, 0.0..1.05)),
        ("A_n against E_n", "E_n (energy)", "A_n (coverage)", 5, 2, (0.0..1.05, 0.0..1.05)),
    ];
    let runs = points.iter().map(|p| p.0).max().unwrap_or(0) + 1;
    // one legend, where the fronts leave room (no good design settles fast with little coverage)
    for (k, (area, (title, xd, yd, x, y, (xr, yr)))) in panels.iter().zip(specs).enumerate() {
        let mut chart = panel(area, title, (xd, yd), (xr, yr))?;
        for r in 0..runs {
            let color = Palette99::pick(r).to_rgba();
            chart
                .draw_series(
                    points.iter().filter(|p| p.0 == r).map(|p| Circle::new((p.1[x], p.1[y]), 4, color.filled())),
                )
                .map_err(err)?
                .label(format!("run {r}"))
                .legend(move |(lx, ly)| Circle::new((lx + 8, ly), 4, color.filled()));
        }
        if let Some(b) = best {
            chart
                .draw_series(std::iter::once(Cross::new((b[x], b[y]), 8, BLACK.stroke_width(3))))
                .map_err(err)?
                .label("best (finalists.csv)")
                .legend(|(lx, ly)| Cross::new((lx + 8, ly), 6, BLACK.stroke_width(2)));
        }
        if k == 2 {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .label_font(("sans-serif", 14))
                .position(SeriesLabelPosition::LowerLeft)
                .draw()
                .map_err(err)?;
        }
    }
    root.present().map_err(err)?;
    Ok(())
}

/// `--kind designs`: coverage and minimum degree against the fraction killed, a line per
/// (objective set, design); a design scored the same way under every set (the human one, the
/// paper's) is drawn once.
pub fn designs(csv: &Path, out: &Path, size: (u32, u32)) -> anyhow::Result<()> {
    let cols = ["objectives", "killed_percent", "design", "coverage", "min_degree"];
    let rows = table(csv, &cols, "objectives,killed_percent,design,coverage,min_degree")?;
    // label -> (killed %, coverage, min degree), in order of first appearance
    type Points = Vec<(f64, f64, f64)>;
    let mut series: Vec<(String, Points)> = Vec::new();
    for k in 0..rows.len() {
        let (set, design) = (&rows[k]["objectives"], &rows[k]["design"]);
        let label = if design.starts_with("chosen") { format!("{set}: {design}") } else { design.clone() };
        let point =
            (num(csv, &rows, k, "killed_percent")?, num(csv, &rows, k, "coverage")?, num(csv, &rows, k, "min_degree")?);
        match series.iter_mut().find(|s| s.0 == label) {
            Some(s) if !s.1.iter().any(|p| p.0 == point.0) => s.1.push(point),
            Some(_) => {}
            None => series.push((label, vec![point])),
        }
    }
    let max_kill = series.iter().flat_map(|s| s.1.iter().map(|p| p.0)).fold(0.0, f64::max).max(1.0);
    let max_degree = series.iter().flat_map(|s| s.1.iter().map(|p| p.2)).fold(0.0, f64::max).max(1.0) * 1.15;
    let root = BitMapBackend::new(out, size).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let (left, right) = root.split_horizontally(size.0 / 2);
    let panels = [
        (left, "Coverage of the survivors", "coverage (mean of the seeds)", 1.05, 1),
        (right, "Weakest survivor's neighbours", "minimum degree (mean of the seeds)", max_degree, 2),
    ];
    for (area, title, yd, ymax, k) in panels {
        let mut chart = panel(&area, title, ("landers killed at step 20, %", yd), (0.0..max_kill, 0.0..ymax))?;
        for (i, (label, pts)) in series.iter().enumerate() {
            let mut pts = pts.clone();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            let xy = pts.iter().map(|p| (p.0, if k == 1 { p.1 } else { p.2 }));
            line(&mut chart, xy.clone(), i, label)?;
            let color = Palette99::pick(i).to_rgba();
            chart.draw_series(xy.map(|(x, y)| Circle::new((x, y), 4, color.filled()))).map_err(err)?;
        }
        legend(&mut chart)?;
    }
    root.present().map_err(err)?;
    Ok(())
}
