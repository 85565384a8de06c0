//! `hopswarm gravity`: the exact polyhedron field of a shape at given points, as CSV.
//!
//! With `--fast`, the fast field (`hopswarm_asteroid::FastField`, default parameters) from the
//! disk cache (`hopswarm_fieldcache`), built and cached on first use; one line on stderr says
//! whether it was loaded or built. Its acceleration is within 1e-4 relative of the exact one
//! 0-100 m above the surface (exact farther out, a point mass beyond 1000 km).
//!
//! Input: CSV with header `x_m,y_m,z_m` (file or stdin), body-fixed frame, metres.
//! Output: `x_m,y_m,z_m,potential,ax,ay,az`, potential > 0 (m^2/s^2), acceleration = +grad
//! potential (m/s^2, pointing into the body), full f64 precision.

use crate::cli::{GravityArgs, Units};
use crate::fail::{Failure, OrInput as _};
use anyhow::Context as _;
use hopswarm_asteroid::GravityField;
use hopswarm_fieldcache::CacheOutcome;
use std::io::{BufRead, Write};
use std::path::Path;

/// `hopswarm gravity`: a density out of 0 < x <= 1e5 kg/m^3, or a shape or points that cannot
/// be read, is bad input.
pub fn command(a: GravityArgs) -> Result<(), Failure> {
    let GravityArgs { shape, units, density, points, fast } = a;
    if !(density.is_finite() && density > 0.0 && density <= 1e5) {
        return Err(Failure::input(format!("--density {density} is out of range (allowed: 0 < x <= 100000 kg/m^3)")));
    }
    let scale = match units {
        Units::Km => 1000.0,
        Units::M => 1.0,
    };
    run(&shape, scale, density, points.as_deref(), fast).or_input()
}

pub fn run(shape: &Path, metres_per_unit: f64, density: f64, points: Option<&Path>, fast: bool) -> anyhow::Result<()> {
    let text = std::fs::read_to_string(shape).with_context(|| format!("{}: cannot read shape", shape.display()))?;
    let mesh = hopswarm_asteroid::parse_obj(&text, metres_per_unit)
        .map_err(|e| anyhow::anyhow!("{}: {e}", shape.display()))?;
    let body = hopswarm_asteroid::Polyhedron::with_codata_g(&mesh, density)
        .map_err(|e| anyhow::anyhow!("{}: {e}", shape.display()))?;
    let field: Box<dyn GravityField> = if fast {
        let start = std::time::Instant::now();
        let params = hopswarm_asteroid::FastFieldParams::default();
        let (field, outcome) = hopswarm_fieldcache::load_or_build_with_outcome(&body, &mesh, &params, None)?;
        let took = start.elapsed().as_secs_f64();
        match outcome {
            CacheOutcome::Loaded(p) => {
                hopswarm_ros::console::say(format_args!("fast field: loaded {} ({took:.2} s)", p.display()))
            }
            CacheOutcome::Built(p) => {
                hopswarm_ros::console::say(format_args!("fast field: built in {took:.1} s, cached as {}", p.display()))
            }
            CacheOutcome::Rebuilt(p) => hopswarm_ros::console::say(format_args!(
                "fast field: cache file was unusable, rebuilt in {took:.1} s as {}",
                p.display()
            )),
            CacheOutcome::NotCached => hopswarm_ros::console::say(format_args!(
                "fast field: built in {took:.1} s, not cached (no usable cache dir)"
            )),
        }
        Box::new(field)
    } else {
        Box::new(body)
    };
    let input: Box<dyn BufRead> = match points {
        Some(p) => Box::new(std::io::BufReader::new(
            std::fs::File::open(p).with_context(|| format!("{}: cannot open points", p.display()))?,
        )),
        None => Box::new(std::io::stdin().lock()),
    };
    let name = points.map_or("stdin".to_string(), |p| p.display().to_string());
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    let mut header_seen = false;
    for (i, line) in input.lines().enumerate() {
        let line = line.with_context(|| format!("{name}: cannot read line {}", i + 1))?;
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        if !header_seen {
            if line.replace(' ', "") != "x_m,y_m,z_m" {
                anyhow::bail!("{name}: line {}: expected the header `x_m,y_m,z_m`, found `{line}`", i + 1);
            }
            header_seen = true;
            writeln!(out, "x_m,y_m,z_m,potential,ax,ay,az")?;
            continue;
        }
        let v: Vec<f64> = line
            .split(',')
            .map(|f| f.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .ok()
            .filter(|v: &Vec<f64>| v.len() == 3 && v.iter().all(|x| x.is_finite()))
            .with_context(|| {
                format!("{name}: line {}: expected three finite numbers x_m,y_m,z_m, found `{line}`", i + 1)
            })?;
        let (u, a) = field.accel_potential([v[0], v[1], v[2]]);
        writeln!(out, "{:?},{:?},{:?},{:?},{:?},{:?},{:?}", v[0], v[1], v[2], u, a[0], a[1], a[2])?;
    }
    if !header_seen {
        anyhow::bail!("{name}: no points (expected a header `x_m,y_m,z_m` and rows)");
    }
    out.flush()?;
    Ok(())
}
