//! Inspecting recordings of every shipped scenario: `hopswarm resim` passes on a fresh
//! recording of each (coverage and donut planar, hop and castalia rigid body) and fails naming
//! the step and lander on an altered one; the rigid-body pictures (`--kind lander`, Figs 7-10,
//! and `--kind gravity`, Fig 2) are valid PNGs of the asked size with real content; bad lander
//! ids and wrong recordings give one line and exit 2; the run report of a rigid-body run shows
//! the lander telemetry and every picture it references exists.

use hopswarm_msgs::tf2_msgs::TFMessage;
use hopswarm_tests::{assert_png, bin, domain_for, launch, rewrite_mcap, root};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn hopswarm(args: &[&str]) -> Output {
    Command::new(bin("hopswarm"))
        .args(args)
        .env("HOPSWARM_CACHE_DIR", hopswarm_tests::cache_dir())
        .output()
        .expect("hopswarm runs")
}

fn record(tmp: &Path, scenario: &str, args: &[&str]) -> PathBuf {
    let dir = tmp.join(scenario.trim_end_matches(".toml"));
    let out = launch(&root().join("scenarios").join(scenario), domain_for(&format!("inspect_{scenario}")), &dir, args);
    assert!(out.status.success(), "{scenario}: swarm.sh failed: {}", String::from_utf8_lossy(&out.stderr));
    dir.join("run.mcap")
}

/// Paper Sec. 5.1, read from the recording of `scenarios/hop.toml` (the lander's ticks: its
/// body state each step): the first touchdown after the burn (a contact after a second in the
/// air) is 3.8 m +- 2 % (the tolerance) from where the lander stood, and the burn used
/// the paper's 20 mg of propellant within 10 %.
fn hop_lands_where_the_paper_says(mcap: &Path) {
    use hopswarm_msgs::lander_msgs::LanderTick;
    let bodies: Vec<_> = hopswarm_tests::messages(mcap, "/lander_000/tick")
        .iter()
        .filter_map(|(_, data)| hopswarm_msgs::decode::<LanderTick>(data).ok()?.body.first().cloned())
        .collect();
    let start = &bodies[0];
    let (mut air, mut touchdown) = (0, None);
    for b in &bodies {
        if b.contacts != 0 && air >= 10 {
            touchdown = Some(b);
            break;
        }
        air = if b.contacts == 0 { air + 1 } else { 0 };
    }
    let t = touchdown.expect("the recorded lander hopped and came down");
    let hop = (t.position.x - start.position.x).hypot(t.position.y - start.position.y);
    assert!((hop - 3.8).abs() <= 0.02 * 3.8, "hop.toml's first touchdown {hop} m from the start (3.8 m +- 2 %)");
    let used = start.propellant_kg - bodies.last().unwrap().propellant_kg;
    assert!((used - 20e-6).abs() <= 0.1 * 20e-6, "hop.toml burnt {used} kg (the paper's 20 mg +- 10 %)");
}

fn one_line_error(out: &Output, want: &str) {
    assert_eq!(out.status.code(), Some(2), "{want}");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains(want), "{err}");
}

#[test]
fn every_scenario_resims_and_the_rigid_body_pictures_draw() {
    let tmp = tempfile::tempdir().unwrap();
    let recordings = [
        ("coverage.toml", record(tmp.path(), "coverage.toml", &["--landers", "8", "--steps", "40"])),
        ("donut.toml", record(tmp.path(), "donut.toml", &["--landers", "8", "--steps", "40"])),
        ("hop.toml", record(tmp.path(), "hop.toml", &[])),
        ("castalia.toml", record(tmp.path(), "castalia.toml", &["--landers", "3", "--steps", "60"])),
        // the DART-like impact, a little past the impact at step 300
        ("impact_dart.toml", record(tmp.path(), "impact_dart.toml", &["--landers", "4", "--steps", "330"])),
    ];
    for (name, mcap) in &recordings {
        let out = hopswarm(&["resim", mcap.to_str().unwrap()]);
        assert!(out.status.success(), "{name}: resim failed: {}", String::from_utf8_lossy(&out.stderr));
        assert!(String::from_utf8_lossy(&out.stdout).contains("identical, bit for bit"), "{name}");
    }
    // an altered castalia recording (lander 1's x on /tf at step 30, one ulp) names step and field
    let castalia = &recordings[3].1;
    let altered = tmp.path().join("altered.mcap");
    rewrite_mcap(castalia, &altered, |topic, idx, data| {
        if topic == "/tf" && idx == 30 {
            let mut m: TFMessage = hopswarm_msgs::decode(data).unwrap();
            let x = &mut m.transforms[1].transform.translation.x;
            *x = f64::from_bits(x.to_bits() + 1);
            *data = hopswarm_msgs::encode(&m);
        }
    });
    let bad = hopswarm(&["resim", altered.to_str().unwrap()]);
    assert_eq!(bad.status.code(), Some(1));
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(err.contains("differs at step 30, /tf: transforms[1].transform.translation.x: recorded"), "{err}");

    // Figs 7-10 from the hop recording, Fig 2 from the castalia one
    let hop = &recordings[2].1;
    hop_lands_where_the_paper_says(hop);
    let draw = |rec: &Path, kind: &str, extra: &[&str], size: (u32, u32)| {
        let png = tmp.path().join(format!("{kind}.png"));
        let size_arg = format!("{}x{}", size.0, size.1);
        let mut args = vec!["plot", rec.to_str().unwrap(), "--kind", kind, "--size", &size_arg, "--out"];
        args.push(png.to_str().unwrap());
        args.extend(extra);
        let out = hopswarm(&args);
        assert!(out.status.success(), "{kind}: {}", String::from_utf8_lossy(&out.stderr));
        png
    };
    assert_png(&draw(hop, "lander", &["--lander", "0"], (1000, 700)), (1000, 700), 30_000);
    let gravity_png = draw(castalia, "gravity", &[], (800, 500));
    assert_png(&gravity_png, (800, 500), 40_000);

    // the launcher's report of the hop run shows lander 0's telemetry, and every picture exists
    let page = std::fs::read_to_string(hop.parent().unwrap().join("report.html")).unwrap();
    let images: Vec<&str> = page.split("<img src=\"").skip(1).map(|r| r.split('"').next().unwrap()).collect();
    assert!(images.contains(&"lander.png"), "{images:?}");
    for img in images {
        assert!(hop.parent().unwrap().join(img).exists(), "report.html shows {img}, which is missing");
    }
    // its result table gives numbers to 3 significant digits, with units (no raw floats)
    let table = page.split("<h2>Result</h2>").nth(1).and_then(|t| t.split("</table>").next()).unwrap();
    for cell in table.split("<td>").skip(1).map(|c| c.split("</td>").next().unwrap()) {
        for number in cell.split(|c: char| !(c.is_ascii_digit() || c == '.')).filter(|n| n.contains('.')) {
            let digits = number.trim_start_matches(['0', '.']).chars().filter(char::is_ascii_digit).count();
            assert!(digits <= 3, "report.html: {number} in {cell:?} has more than 3 significant digits");
        }
    }
    assert!(table.contains(" s</td>") && table.contains(" steps/s</td>"), "{table}");

    // bad input
    let junk = tmp.path().join("x.png");
    let j = junk.to_str().unwrap();
    one_line_error(
        &hopswarm(&["plot", hop.to_str().unwrap(), "--kind", "lander", "--lander", "5", "--out", j]),
        "--lander 5 is out of range (the recording has landers 0..=0)",
    );
    let coverage = recordings[0].1.to_str().unwrap();
    one_line_error(&hopswarm(&["plot", coverage, "--kind", "lander", "--out", j]), "needs a rigid_body recording");
    one_line_error(&hopswarm(&["plot", hop.to_str().unwrap(), "--kind", "gravity", "--out", j]), "on a mesh terrain");
    one_line_error(&hopswarm(&["resim", coverage, "--lander", "8"]), "--lander 8 is out of range");
}
