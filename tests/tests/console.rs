//! The quick start's console: `./launch_scripts/swarm.sh scenarios/coverage.toml` (40 landers as
//! 42 processes; fewer steps here) prints no `ERROR` or `WARN` line from any process, on the
//! terminal or in `logs/`, with the default log filter; without a terminal it says a few plain
//! lines (discovery, a line per tenth of the steps, the result), and under a pseudo-terminal
//! (`script`) it draws progress bars for discovery and stepping instead.

use hopswarm_tests::{cache_dir, domain_for, root};
use std::path::Path;
use std::process::Command;

/// Lines of `text` (ANSI colours removed) that carry an `ERROR` or `WARN` level.
fn alarms(text: &str) -> Vec<String> {
    let mut plain = String::new();
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        if c == '\u{1b}' {
            // an escape sequence: ESC [ ... final byte
            if chars.peek() == Some(&'[') {
                chars.next();
                for e in chars.by_ref() {
                    if e.is_ascii_alphabetic() {
                        break;
                    }
                }
            }
            continue;
        }
        plain.push(if c == '\r' { '\n' } else { c });
    }
    plain.lines().filter(|l| l.split_whitespace().any(|w| w == "ERROR" || w == "WARN")).map(str::to_string).collect()
}

fn logs(run: &Path) -> String {
    let mut all = String::new();
    for e in std::fs::read_dir(run.join("logs")).unwrap() {
        all.push_str(&std::fs::read_to_string(e.unwrap().path()).unwrap());
    }
    all
}

#[test]
fn the_quick_start_prints_no_error_or_warning_and_a_few_plain_lines() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("run");
    let out = Command::new(root().join("launch_scripts/swarm.sh"))
        .arg(root().join("scenarios/coverage.toml"))
        .args(["--steps", "60", "--no-build", "--domain", &domain_for("console_plain").to_string(), "--run-dir"])
        .arg(&run)
        .env_remove("HOPSWARM_LOG")
        .env("HOPSWARM_CACHE_DIR", cache_dir())
        .output()
        .unwrap();
    let text = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "{text}");
    let bad = alarms(&format!("{text}{}", logs(&run)));
    assert!(bad.is_empty(), "a successful quick start printed:\n{}", bad.join("\n"));
    // plain lines, a few of them
    assert!(text.contains("world_node: discovery 0/40 landers matched\n"), "{text}");
    assert!(text.contains("world_node: all 40 landers and the mothership matched in "), "{text}");
    for k in (6..=60).step_by(6) {
        assert!(text.contains(&format!("world_node: stepping {k}/60 steps, coverage ")), "{k}: {text}");
    }
    assert!(text.lines().count() < 30, "{} lines:\n{text}", text.lines().count());
    assert!(!text.contains('\r'), "no bar redraws without a terminal");
    // the world's log holds the same lines
    let world = std::fs::read_to_string(run.join("logs/world.log")).unwrap();
    assert!(world.contains("world_node: stepping 60/60 steps") && world.contains("final coverage"), "{world}");
}

#[test]
fn on_a_terminal_the_quick_start_draws_progress_bars() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("run");
    let transcript = tmp.path().join("typescript");
    let cmd = format!(
        "stty cols 120; {} {} --landers 6 --steps 400 --no-build --domain {} --run-dir {}",
        root().join("launch_scripts/swarm.sh").display(),
        root().join("scenarios/coverage.toml").display(),
        domain_for("console_terminal"),
        run.display()
    );
    // `script` runs the command on a pseudo-terminal and records what it draws
    let st = Command::new("script")
        .args(["-q", "-e", "-c", &cmd])
        .arg(&transcript)
        .env_remove("HOPSWARM_LOG")
        .env("HOPSWARM_CACHE_DIR", cache_dir())
        .output()
        .unwrap();
    let drawn = String::from_utf8_lossy(&std::fs::read(&transcript).unwrap()).into_owned();
    assert!(st.status.success(), "{drawn}");
    assert!(alarms(&format!("{drawn}{}", logs(&run))).is_empty(), "{drawn}");
    assert!(drawn.contains("discovery [") && drawn.contains("/6 landers matched"), "{drawn}");
    assert!(drawn.contains("stepping [") && drawn.contains("/400 steps") && drawn.contains("ETA"), "{drawn}");
    // indicatif redraws a bar in place: carriage return, then erase the line
    assert!(drawn.matches("\r\u{1b}[2K").count() > 3, "bars redraw in place: {drawn}");
    // the bars are not in the log file, the plain lines are
    let world = std::fs::read_to_string(run.join("logs/world.log")).unwrap();
    assert!(!world.contains("stepping [") && world.contains("world_node: stepping 400/400 steps"), "{world}");
}
