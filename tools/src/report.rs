//! `hopswarm report RUN_DIR`: a small HTML page beside a run's recording, with the final
//! metrics, the main pictures and the scenario, that a person can open in a browser.

use crate::cli::ReportArgs;
use crate::common::out;
use crate::fail::{Failure, OrInput as _};
use anyhow::Context as _;
use std::fmt::Write as _;
use std::path::Path;

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// `x` to 3 significant digits (`0.634`, `87.3`, `1810`), in scientific notation beyond
/// 1e6 or below 1e-3 (`2.50e-5`).
pub fn sig3(x: f64) -> String {
    if !x.is_finite() {
        return x.to_string();
    }
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if !(1e-3..1e6).contains(&a) {
        return format!("{x:.2e}");
    }
    // round to 3 significant digits first: 9.996 is 10.0, not 10.00
    let rounded: f64 = format!("{x:.2e}").parse().unwrap_or(x);
    let decimals = (2 - rounded.abs().log10().floor() as i32).max(0) as usize;
    format!("{rounded:.decimals$}")
}

/// `hopswarm report`: writes the page and prints its path; a run that cannot be reported is
/// bad input.
pub fn command(a: ReportArgs) -> Result<(), Failure> {
    let rec = a.recording.unwrap_or_else(|| a.run_dir.join("run.mcap"));
    let page = write(&a.run_dir, &rec).or_input()?;
    out(&format!("{}\n", page.display()))
}

/// Write `RUN_DIR/report.html`, `positions.png` and `coverage.png` from `RUN_DIR/run.mcap`
/// (or `recording`), `lander.png` for a rigid-body run, `impact.png` for a run with an impact,
/// and `summary.json` if present. Returns the page's path.
pub fn write(run_dir: &Path, recording: &Path) -> anyhow::Result<std::path::PathBuf> {
    let run = crate::plot::load(recording)?;
    let pictures = pictures(run_dir, recording, &run)?;
    let summary: Option<serde_json::Value> =
        std::fs::read_to_string(run_dir.join("summary.json")).ok().and_then(|t| serde_json::from_str(&t).ok());
    let mut h = head(&run.scenario);
    h.push_str("<h2>Result</h2>\n<table>\n");
    {
        let mut row = |k: &str, v: String| {
            let _ = writeln!(h, "<tr><th>{}</th><td>{}</td></tr>", esc(k), esc(&v));
        };
        result_rows(&run, recording, &mut row);
        if let Some(v) = &summary {
            summary_rows(v, &mut row);
        }
    }
    h.push_str("</table>\n");
    h.push_str(&tail(&run.scenario, &pictures));
    let page = run_dir.join("report.html");
    std::fs::write(&page, h).with_context(|| format!("cannot write {}", page.display()))?;
    Ok(page)
}

/// The pictures drawn beside the page.
struct Pictures {
    /// The steps of `positions.png`.
    steps: Vec<u64>,
    /// `lander.png` (a rigid-body run).
    lander: bool,
    /// `impact.png` (a run with an impact).
    impact: bool,
}

fn pictures(run_dir: &Path, recording: &Path, run: &crate::plot::Run) -> anyhow::Result<Pictures> {
    let last = run.positions.len() as u64 - 1;
    let mut steps = vec![0, last / 4, last / 2, last];
    steps.dedup();
    crate::plot::positions(run, &steps, &run_dir.join("positions.png"), (1200, 800))?;
    crate::plot::coverage(std::slice::from_ref(run), &run_dir.join("coverage.png"), (900, 500))?;
    // rigid body: lander 0's hop telemetry (Figs 7-10)
    let lander = run.scenario.dynamics.model == hopswarm_scenario::Model::RigidBody;
    if lander {
        let series = crate::plot_lander::load(recording, 0)?;
        crate::plot_lander::lander(&series, &run_dir.join("lander.png"), (1200, 800))?;
    }
    // an impact: the crater, the ejecta, their fate and the shaking
    let impact = run.info.topics.contains_key("/impact/event");
    if impact {
        let imp = crate::plot_impact::load(recording)?;
        crate::plot_impact::impact(&imp, &run_dir.join("impact.png"), (1400, 1000))?;
    }
    Ok(Pictures { steps, lander, impact })
}

/// The page up to its first section: title, style, the run's name and description.
fn head(s: &hopswarm_scenario::Scenario) -> String {
    format!(
        "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>hopswarm run {name}</title>\n\
         <style>body{{font-family:sans-serif;max-width:1250px;margin:2em auto;padding:0 1em}}\
         table{{border-collapse:collapse}}td,th{{border:1px solid #ccc;padding:4px 10px;text-align:left}}\
         pre{{background:#f6f6f6;padding:1em;overflow:auto}}img{{max-width:100%}}</style></head><body>\n\
         <h1>Run <code>{name}</code></h1>\n<p>{desc}</p>\n",
        name = esc(&s.name),
        desc = esc(&s.description)
    )
}

/// The result table's rows from the recording: its size and the final metrics.
fn result_rows(run: &crate::plot::Run, recording: &Path, row: &mut impl FnMut(&str, String)) {
    let (s, info) = (&run.scenario, &run.info);
    row("landers / steps / seed", format!("{} / {} / {}", s.landers, info.steps, s.seed));
    row("recording", format!("{} ({} messages on {} topics)", recording.display(), info.messages, info.topics.len()));
    if let Some(m) = run.metrics.last() {
        row("final coverage", format!("{} (± {:.1e})", sig3(m.coverage), m.coverage_error));
        row("paper's eq (13) area (convex hull)", format!("{} m²", sig3(m.eq13_area_m2)));
        row("mean / min degree", format!("{} / {}", sig3(m.mean_degree), m.min_degree));
        row("connected components", m.components.to_string());
        row(
            "landers live / settled / unresponsive",
            format!("{} / {} / {}", m.landers_live, m.landers_settled, m.landers_unresponsive),
        );
        row(
            "cumulative displacement / energy",
            format!("{} m / {} J", sig3(m.cumulative_displacement_m), sig3(m.cumulative_energy_j)),
        );
        row("hops", m.hops.to_string());
    }
}

/// The result table's rows from the run's `summary.json`: timings, landers lost, rejections.
fn summary_rows(v: &serde_json::Value, row: &mut impl FnMut(&str, String)) {
    let num = |k: &str| v.get(k).and_then(serde_json::Value::as_f64);
    if let Some(x) = num("ready_s") {
        row("ready (launch to step 0)", format!("{} s", sig3(x)));
    }
    if let Some(x) = num("discovery_s") {
        row("discovery (the world's start to every node matched)", format!("{} s", sig3(x)));
    }
    if let Some(x) = num("steps_per_s") {
        row("steps per second (wall clock)", format!("{} steps/s", sig3(x)));
    }
    if let Some(lost) = v.get("lost").and_then(serde_json::Value::as_array) {
        let ids: Vec<String> = lost.iter().map(|v| v.to_string()).collect();
        row(
            "landers lost",
            if lost.is_empty() { "none".into() } else { format!("{} ({})", lost.len(), ids.join(", ")) },
        );
    }
    if let Some(x) = v.get("rejected_total").and_then(serde_json::Value::as_u64) {
        row("rejected messages", x.to_string());
    }
}

/// The page after the result table: the pictures' sections and the scenario.
fn tail(s: &hopswarm_scenario::Scenario, p: &Pictures) -> String {
    format!(
        "<h2>Positions</h2>\n<p>Landers (black), links within R_c = {rc} m (blue), obstacles (red), at steps {steps:?}.</p>\n\
         <img src=\"positions.png\" alt=\"lander positions\">\n<h2>Coverage</h2>\n<img src=\"coverage.png\" alt=\"coverage against step\">\n\
         {lander}{impact}<h2>Scenario</h2>\n<pre>{toml}</pre>\n<p>Generated by <code>hopswarm report</code> from the recording.</p>\n</body></html>\n",
        rc = s.radio.comm_range_m,
        steps = p.steps,
        lander = if p.lander {
            "<h2>Lander 0</h2>\n<p>Trajectory, Euler angles, body rates and wheel speeds (the paper's Figs 7-10).</p>\n\
             <img src=\"lander.png\" alt=\"lander 0 telemetry\">\n"
        } else {
            ""
        },
        impact = if p.impact {
            "<h2>Impact</h2>\n<p>Map view (crater rim, safe and lofting radii, landers at the end, ejecta ground tracks), \
             the ejecta curtain, the ejecta's fate and the landers' IMU as the seismic wave passes.</p>\n\
             <img src=\"impact.png\" alt=\"the impact\">\n"
        } else {
            ""
        },
        toml = esc(&s.to_toml())
    )
}

#[cfg(test)]
mod tests {
    use super::sig3;

    #[test]
    fn numbers_have_three_significant_digits() {
        let cases = [
            (2.695240176, "2.70"),
            (57.9341509253498, "57.9"),
            (0.6339411367594189, "0.634"),
            (1809.6281414518485, "1810"),
            (100.0, "100"),
            (-0.0123456, "-0.0123"),
            (2.5e-5, "2.50e-5"),
            (3.2e7, "3.20e7"),
            (0.0, "0"),
            (9.996, "10.0"),
            (0.9996, "1.00"),
            (99.96, "100"),
        ];
        for (x, want) in cases {
            assert_eq!(sig3(x), want, "{x}");
        }
    }
}
