//! Docs that cannot go stale: every shell block of `README.md` and `docs/*.md` that a reader is
//! meant to run (fenced ```` ```sh ````) is run here, in a copy of the tracked files with the
//! built binaries, in the order a reader meets them (the README first: its quick start makes the
//! `runs/coverage-*` the other pages use); a block that is not meant to be run as it stands
//! (it needs root, several hosts, ROS 2, a running swarm, or runs until Ctrl-C) is fenced
//! ```` ```sh illustrative ````. Any other fence for shell (`bash`, `console`, `shell`) fails.
//!
//! Runs are made short, by the rules in [`shorten`]: a swarm or an in-process run gets at most
//! [`LANDERS`] landers and a few steps (but past the scenario's scripted hops, impact, kills and
//! fault events), an evolution the smallest population, and a replay no discovery delay; every
//! swarm runs on this test's own ROS domain. `./tests/run.sh` (the test command itself) is not
//! run from here: CI runs it.

use hopswarm_tests::{bin_dir, cache_dir, copy_tracked, domain_for, few_steps, root};
use std::path::Path;
use std::process::Command;
use std::time::Instant;

/// The most landers a shortened run has.
const LANDERS: u64 = 6;

/// One fenced block: where, its info string, its text.
struct Block {
    file: String,
    line: usize,
    info: String,
    text: String,
}

fn blocks(file: &str, text: &str) -> Vec<Block> {
    let mut out = Vec::new();
    let mut open: Option<(usize, String, String)> = None;
    for (i, line) in text.lines().enumerate() {
        match &mut open {
            None => {
                if let Some(info) = line.trim_start().strip_prefix("```") {
                    open = Some((i + 1, info.trim().to_string(), String::new()));
                }
            }
            Some((at, info, body)) => {
                if line.trim_start().starts_with("```") {
                    out.push(Block { file: file.to_string(), line: *at, info: info.clone(), text: body.clone() });
                    open = None;
                } else {
                    body.push_str(line);
                    body.push('\n');
                }
            }
        }
    }
    assert!(open.is_none(), "{file}: a code fence is not closed");
    out
}

/// The logical lines of a shell block: continuations joined, comments dropped.
fn commands(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut acc = String::new();
    for line in text.lines() {
        let line = match line.find(" #") {
            Some(i) if !line[..i].contains('\'') && !line[..i].contains('"') => &line[..i],
            _ if line.trim_start().starts_with('#') => "",
            _ => line,
        };
        match line.trim_end().strip_suffix('\\') {
            Some(head) => acc.push_str(head),
            None => {
                acc.push_str(line);
                if !acc.trim().is_empty() {
                    out.push(acc.trim().to_string());
                }
                acc.clear();
            }
        }
    }
    out
}

/// The value after `flag` in `args`, and its index.
fn flag(args: &[String], name: &str) -> Option<(usize, u64)> {
    let i = args.iter().position(|a| a == name)?;
    Some((i, args.get(i + 1)?.parse().ok()?))
}

/// Cap `name`'s value at `max` (adding it when absent and `add` says so).
fn cap(args: &mut Vec<String>, name: &str, max: u64, add: bool) {
    match flag(args, name) {
        Some((i, v)) => args[i + 1] = v.min(max).to_string(),
        None if add => args.extend([name.to_string(), max.to_string()]),
        None => {}
    }
}

/// The command as the test runs it (see the module docs), in the copy `dir`.
fn shorten(cmd: &str, dir: &Path, domain: u16) -> String {
    // pipelines keep their first stages as written
    let (head, last) = match cmd.rsplit_once(" | ") {
        Some((h, l)) => (format!("{h} | "), l.to_string()),
        None => (String::new(), cmd.to_string()),
    };
    let mut args: Vec<String> = last.split_whitespace().map(String::from).collect();
    let program = args.first().cloned().unwrap_or_default();
    let verb = args.get(1).cloned().unwrap_or_default();
    let scenario = args.iter().find(|a| a.ends_with(".toml")).map(|a| dir.join(a));
    let scenario_caps = |args: &mut Vec<String>| {
        if let Some(s) = &scenario {
            cap(args, "--steps", few_steps(s), true);
            let text = std::fs::read_to_string(s).unwrap_or_default();
            let landers = hopswarm_scenario::Scenario::from_toml(&text, "docs").map_or(0, |s| u64::from(s.landers));
            cap(args, "--landers", LANDERS, landers > LANDERS);
        }
    };
    if program.ends_with("swarm.sh") {
        scenario_caps(&mut args);
        args.extend(["--no-build", "--domain", &domain.to_string()].map(String::from));
    } else if program.ends_with("hopswarm") {
        match verb.as_str() {
            "sim" => scenario_caps(&mut args),
            "evolve" => {
                cap(&mut args, "--runs", 1, true);
                cap(&mut args, "--population", 8, true);
                cap(&mut args, "--generations", 2, true);
                cap(&mut args, "--compare-seeds", 1, true);
            }
            "replay" => args.extend(["--delay", "0", "--domain", &domain.to_string()].map(String::from)),
            _ => {}
        }
    }
    format!("{head}{}", args.join(" "))
}

#[test]
fn every_runnable_shell_block_of_the_docs_runs() {
    let tmp = tempfile::tempdir().unwrap();
    let copy = copy_tracked(tmp.path());
    // the built binaries, as a reader's `target/` after the quick start's build
    std::os::unix::fs::symlink(bin_dir().parent().unwrap(), copy.join("target")).unwrap();
    let domain = domain_for("docs_shell_blocks");
    let mut files = vec!["README.md".to_string()];
    let mut pages: Vec<String> = std::fs::read_dir(root().join("docs"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|f| f.ends_with(".md"))
        .collect();
    pages.sort();
    files.extend(pages.into_iter().map(|p| format!("docs/{p}")));
    let (mut ran, mut illustrative) = (0, 0);
    for file in &files {
        let text = std::fs::read_to_string(root().join(file)).unwrap();
        for b in blocks(file, &text) {
            let lang = b.info.split_whitespace().next().unwrap_or("");
            assert!(
                !matches!(lang, "bash" | "console" | "shell" | "shell-session"),
                "{}:{}: a shell block is fenced `{lang}`; use `sh` (run by this test) or `sh illustrative`",
                b.file,
                b.line
            );
            if lang != "sh" {
                continue;
            }
            if b.info.split_whitespace().any(|w| w == "illustrative") {
                illustrative += 1;
                continue;
            }
            for cmd in commands(&b.text) {
                if cmd.contains("tests/run.sh") {
                    continue; // the test command itself: CI runs it
                }
                let run = shorten(&cmd, &copy, domain);
                let t0 = Instant::now();
                let out = Command::new("timeout")
                    .args(["600", "bash", "-o", "pipefail", "-c", &run])
                    .current_dir(&copy)
                    .env("HOPSWARM_CACHE_DIR", cache_dir())
                    .env("ROS_DOMAIN_ID", domain.to_string())
                    .env_remove("HOPSWARM_LOG")
                    .output()
                    .unwrap();
                assert!(
                    out.status.success(),
                    "{}:{}: `{cmd}` (run as `{run}`) failed with {}:\n{}{}",
                    b.file,
                    b.line,
                    out.status,
                    String::from_utf8_lossy(&out.stdout),
                    String::from_utf8_lossy(&out.stderr)
                );
                eprintln!("{}:{}: {:.1} s  {run}", b.file, b.line, t0.elapsed().as_secs_f64());
                ran += 1;
            }
        }
    }
    assert!(ran >= 20 && illustrative >= 5, "{ran} commands run, {illustrative} illustrative blocks");
}

#[test]
fn the_shortening_rules_cap_runs_and_keep_everything_else() {
    let dir = root();
    let d = 123;
    assert_eq!(
        shorten("./launch_scripts/swarm.sh scenarios/coverage.toml", &dir, d),
        "./launch_scripts/swarm.sh scenarios/coverage.toml --steps 20 --landers 6 --no-build --domain 123"
    );
    // the hop scenario has one lander and its scripted hop at step 10
    assert_eq!(
        shorten("./launch_scripts/swarm.sh scenarios/hop.toml --steps 2000", &dir, d),
        "./launch_scripts/swarm.sh scenarios/hop.toml --steps 20 --no-build --domain 123"
    );
    // the impact at 30 s (step 300) stays inside the run
    assert_eq!(shorten("target/release/hopswarm sim scenarios/impact.toml", &dir, d).split(' ').nth(4), Some("310"));
    assert_eq!(
        shorten("target/release/hopswarm evolve --out runs/e", &dir, d),
        "target/release/hopswarm evolve --out runs/e --runs 1 --population 8 --generations 2 --compare-seeds 1"
    );
    assert_eq!(
        shorten("printf 'x\\n' | target/release/hopswarm gravity --units km", &dir, d),
        "printf 'x\\n' | target/release/hopswarm gravity --units km"
    );
    assert_eq!(commands("a \\\n  b  # note\n# only a comment\nc\n"), ["a   b", "c"]);
}
