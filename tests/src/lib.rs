//! Helpers for the process-level tests: locate the release binaries, give every test its own
//! ROS domain id and temp dir, run the launcher, and read recordings back.
//!
//! The binaries must be built first (`cargo build --release --bins`, which the README's test
//! command does); a missing binary fails the test with that instruction.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

/// The repository root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("tests/ has a parent").to_path_buf()
}

/// The directory holding the release binaries.
pub fn bin_dir() -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| root().join("target"));
    let target = if target.is_relative() { root().join(target) } else { target };
    target.join("release")
}

/// Path of a release binary, failing clearly if it has not been built.
pub fn bin(name: &str) -> PathBuf {
    let p = bin_dir().join(name);
    assert!(p.exists(), "{} is missing: run `cargo build --release --bins` first (tests/run.sh does)", p.display());
    p
}

/// A ROS domain id for one test: distinct per test name, in 100..=199, away from the default
/// 0 and from the launcher's examples.
pub fn domain_for(test: &str) -> u16 {
    let h = test.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3));
    100 + (h % 100) as u16
}

/// Run `launch_scripts/swarm.sh` with `args` on `domain`, without rebuilding.
pub fn launch(scenario: &Path, domain: u16, run_dir: &Path, args: &[&str]) -> Output {
    let mut cmd = Command::new(root().join("launch_scripts/swarm.sh"));
    cmd.arg(scenario)
        .args(args)
        .arg("--domain")
        .arg(domain.to_string())
        .arg("--run-dir")
        .arg(run_dir)
        .arg("--no-build");
    cmd.env("HOPSWARM_LOG", "error");
    cmd.env("HOPSWARM_CACHE_DIR", cache_dir());
    cmd.output().expect("launch_scripts/swarm.sh runs")
}

/// The fast-gravity-field cache the tests share (built once per checkout, in the target dir, so
/// tests never write to the user's home).
pub fn cache_dir() -> PathBuf {
    bin_dir().join("hopswarm-test-cache")
}

/// All messages of `topic` in a recording, as (log time, raw CDR payload), in file order.
pub fn messages(mcap_path: &Path, topic: &str) -> Vec<(u64, Vec<u8>)> {
    let bytes = std::fs::read(mcap_path).expect("recording readable");
    let mut out = Vec::new();
    for m in mcap::MessageStream::new(&bytes).expect("valid MCAP") {
        let m = m.expect("valid message");
        if m.channel.topic == topic {
            out.push((m.log_time, m.data.into_owned()));
        }
    }
    out
}

/// rclcpp's `TimeSource` rule, checked on a recording in file order (the order the world
/// published): the first message is a `/clock` at [`hopswarm_world::SIM_EPOCH_NS`] (a zero ROS
/// time is a clock "not started"), every `/clock` carries its log time and advances, and no
/// message is logged after a `/clock` with a later time than it; the last `/clock` is the
/// recording's end. Returns how many `/clock`s there were.
pub fn assert_clock_leads(mcap_path: &Path) -> u64 {
    use hopswarm_msgs::rosgraph_msgs::Clock;
    let bytes = std::fs::read(mcap_path).expect("recording readable");
    let (mut clock, mut clocks, mut end) = (None::<u64>, 0, 0);
    for m in mcap::MessageStream::new(&bytes).expect("valid MCAP") {
        let m = m.expect("valid message");
        end = end.max(m.log_time);
        if m.channel.topic == "/clock" {
            let c = hopswarm_msgs::decode::<Clock>(&m.data).expect("a /clock decodes").clock.to_nanos();
            assert_eq!(c, m.log_time, "a /clock is logged at its own time");
            assert!(clock.is_none_or(|last| c > last), "/clock {c} after {clock:?}");
            (clock, clocks) = (Some(c), clocks + 1);
            continue;
        }
        let Some(now) = clock else { panic!("{} logged at {} before any /clock", m.channel.topic, m.log_time) };
        assert!(m.log_time <= now, "{} logged at {} ahead of the /clock of {now}", m.channel.topic, m.log_time);
    }
    assert_eq!(clock, Some(end), "the recording's last time has its /clock");
    let first = mcap::MessageStream::new(&bytes).unwrap().next().unwrap().unwrap();
    assert_eq!((first.channel.topic.as_str(), first.log_time), ("/clock", hopswarm_world::SIM_EPOCH_NS));
    clocks
}

/// Every message of a recording by topic, as (log time, raw CDR payload) in file order: one
/// pass over the file (where [`messages`] makes one per topic).
pub fn by_topic(mcap_path: &Path) -> BTreeMap<String, Vec<(u64, Vec<u8>)>> {
    let bytes = std::fs::read(mcap_path).expect("recording readable");
    let mut out: BTreeMap<String, Vec<(u64, Vec<u8>)>> = BTreeMap::new();
    for m in mcap::MessageStream::new(&bytes).expect("valid MCAP") {
        let m = m.expect("valid message");
        out.entry(m.channel.topic.clone()).or_default().push((m.log_time, m.data.into_owned()));
    }
    out
}

/// Topic -> message count of a recording.
pub fn topic_counts(mcap_path: &Path) -> BTreeMap<String, u64> {
    let bytes = std::fs::read(mcap_path).expect("recording readable");
    let mut out = BTreeMap::new();
    for m in mcap::MessageStream::new(&bytes).expect("valid MCAP") {
        *out.entry(m.expect("valid message").channel.topic.clone()).or_insert(0) += 1;
    }
    out
}

/// The `hopswarm` metadata record of a recording.
pub fn run_metadata(mcap_path: &Path) -> BTreeMap<String, String> {
    let bytes = std::fs::read(mcap_path).expect("recording readable");
    let summary = mcap::Summary::read(&bytes).expect("summary").expect("a summary section");
    for idx in &summary.metadata_indexes {
        let meta = mcap::read::metadata(&bytes, idx).expect("metadata record");
        if meta.name == hopswarm_record::METADATA_NAME {
            return meta.metadata;
        }
    }
    panic!("no {} metadata record in {}", hopswarm_record::METADATA_NAME, mcap_path.display());
}

/// The Python interpreter of the test venv (created by tests/python/setup_venv.sh).
pub fn venv_python() -> PathBuf {
    let p = root().join(".venv/bin/python");
    assert!(p.exists(), "{} is missing: run tests/python/setup_venv.sh (tests/run.sh does)", p.display());
    p
}

/// The `summary.json` the world wrote into a run folder.
pub fn summary(run_dir: &Path) -> serde_json::Value {
    let p = run_dir.join("summary.json");
    let text = std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    serde_json::from_str(&text).expect("summary.json is JSON")
}

/// Copy a recording, letting `edit(topic, index_within_topic, payload)` change payloads.
/// Schemas, channels (with their metadata) and the `hopswarm` metadata record are kept.
pub fn rewrite_mcap(src: &Path, dst: &Path, edit: impl FnMut(&str, usize, &mut Vec<u8>)) {
    rewrite_mcap_with(src, dst, |_| {}, edit)
}

/// [`rewrite_mcap`], also letting `meta` change the `hopswarm` metadata record.
pub fn rewrite_mcap_with(
    src: &Path,
    dst: &Path,
    meta: impl FnOnce(&mut BTreeMap<String, String>),
    mut edit: impl FnMut(&str, usize, &mut Vec<u8>),
) {
    rewrite_mcap_while(src, dst, meta, |t, i, d| {
        edit(t, i, d);
        Some(())
    })
}

/// Copy a recording with one value of one message changed: message `index` of `topic` gets its
/// last floating-point field moved by one unit in the last place (or, if it has none, its last
/// integer field moved by one). At most `keep_after` messages after it are kept (a cut
/// recording, which `hopswarm resim` compares as far as it goes). Returns the changed field's
/// path as `hopswarm resim` names it (`pose.pose.position.z`, `transforms[0].transform...`).
pub fn alter_one_value(src: &Path, dst: &Path, topic: &str, index: usize, keep_after: usize) -> String {
    use hopswarm_views::outbox::Msg;
    let mut field = None;
    let mut left: Option<usize> = None;
    rewrite_mcap_while(
        src,
        dst,
        |_| {},
        |t, i, data| {
            if let Some(n) = &mut left {
                *n = n.checked_sub(1)?;
            } else if t == topic && i == index {
                let msg = Msg::decode(t, data).expect("a topic the world writes").expect("readable");
                let mut json = msg.to_json();
                let (path, pointer) = last_number(&json, String::new(), String::new(), true)
                    .or_else(|| last_number(&json, String::new(), String::new(), false))
                    .expect("a message with a number");
                let leaf = json.pointer_mut(&pointer).unwrap();
                *leaf = match leaf.as_f64() {
                    Some(x) if leaf.is_f64() => serde_json::Value::from(f64::from_bits(x.to_bits() + 1)),
                    _ => serde_json::Value::from(leaf.as_u64().expect("an unsigned integer") + 1),
                };
                *data = msg.with_json(json).expect("the same type").encode();
                field = Some(path);
                left = Some(keep_after);
            }
            Some(())
        },
    );
    field.unwrap_or_else(|| panic!("{}: no message {index} on {topic}", src.display()))
}

/// Alter one value of message `index` of `topic` in `src` ([`alter_one_value`], into `dir`) and
/// check that `hopswarm resim` fails naming the topic, the step and the field.
pub fn check_resim_detects(src: &Path, dir: &Path, topic: &str, index: usize) {
    let dst = dir.join(format!("{}.mcap", topic.replace('/', "_")));
    let field = alter_one_value(src, &dst, topic, index, 200);
    let out = Command::new(bin("hopswarm")).arg("resim").arg(&dst).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{topic} {field}: {err}{}", String::from_utf8_lossy(&out.stdout));
    assert!(
        err.contains(&format!(", {topic}")) && err.contains(&format!(": {field}: recorded")),
        "{topic} {field}: {err}"
    );
    assert!(err.contains("differs at step "), "{err}");
}

/// The last number in `v` (the last floating-point one if `float`): its path and JSON pointer.
fn last_number(v: &serde_json::Value, at: String, ptr: String, float: bool) -> Option<(String, String)> {
    use serde_json::Value;
    let join = |key: &str| if at.is_empty() { key.to_string() } else { format!("{at}.{key}") };
    match v {
        Value::Object(o) => o.iter().rev().find_map(|(k, x)| last_number(x, join(k), format!("{ptr}/{k}"), float)),
        Value::Array(a) => a
            .iter()
            .enumerate()
            .rev()
            .find_map(|(i, x)| last_number(x, format!("{at}[{i}]"), format!("{ptr}/{i}"), float)),
        Value::Number(n) if n.is_f64() == float && (float || n.is_u64()) => Some((at, ptr)),
        _ => None,
    }
}

/// [`rewrite_mcap_with`], stopping where `edit` returns `None`.
fn rewrite_mcap_while(
    src: &Path,
    dst: &Path,
    meta: impl FnOnce(&mut BTreeMap<String, String>),
    mut edit: impl FnMut(&str, usize, &mut Vec<u8>) -> Option<()>,
) {
    let bytes = std::fs::read(src).expect("recording readable");
    let mut metadata = run_metadata(src);
    meta(&mut metadata);
    let meta = metadata;
    let mut w = mcap::WriteOptions::new()
        .profile("ros2")
        .create(std::io::BufWriter::new(std::fs::File::create(dst).unwrap()))
        .unwrap();
    w.write_metadata(&mcap::records::Metadata { name: hopswarm_record::METADATA_NAME.into(), metadata: meta }).unwrap();
    let mut seen: BTreeMap<String, usize> = BTreeMap::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        let idx = seen.entry(m.channel.topic.clone()).or_insert(0);
        let mut data = m.data.into_owned();
        if edit(&m.channel.topic, *idx, &mut data).is_none() {
            break;
        }
        *idx += 1;
        w.write(&mcap::Message {
            channel: m.channel.clone(),
            sequence: m.sequence,
            log_time: m.log_time,
            publish_time: m.publish_time,
            data: std::borrow::Cow::Owned(data),
        })
        .unwrap();
    }
    w.finish().unwrap();
}

/// Assert that `path` is a PNG of `size` (its IHDR width and height) holding more than
/// `min_bytes`: a blank canvas compresses to a few kB, axes, text and data make far more.
pub fn assert_png(path: &Path, size: (u32, u32), min_bytes: usize) {
    let png = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{}: not a PNG", path.display());
    let w = u32::from_be_bytes(png[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(png[20..24].try_into().unwrap());
    assert_eq!((w, h), size, "{}", path.display());
    assert!(png.len() > min_bytes, "{}: only {} bytes", path.display(), png.len());
}

/// Assert that the run in `run_dir` (its resolved `scenario.toml` and `run.mcap`) equals the
/// in-process twin of the same scenario bit for bit: every lander's position on `/tf`, every
/// step. Returns the resolved scenario.
pub fn assert_matches_twin(run_dir: &Path) -> hopswarm_scenario::Scenario {
    let text = std::fs::read_to_string(run_dir.join("scenario.toml")).expect("resolved scenario");
    let s = hopswarm_scenario::Scenario::from_toml(&text, "scenario.toml").expect("valid scenario");
    let mut sim = hopswarm_sim::Sim::new(&s, "scenario.toml").expect("the twin builds");
    let tf = messages(&run_dir.join("run.mcap"), "/tf");
    assert_eq!(tf.len() as u64, s.steps, "one /tf per step");
    for (k, (_, payload)) in tf.iter().enumerate() {
        sim.step().expect("the twin steps");
        let msg: hopswarm_msgs::tf2_msgs::TFMessage = hopswarm_msgs::decode(payload).expect("a /tf message");
        assert_eq!(msg.transforms.len(), usize::from(s.landers), "step {k}: one transform per lander");
        for (i, (t, p)) in msg.transforms.iter().zip(sim.positions()).enumerate() {
            let got = [t.transform.translation.x.to_bits(), t.transform.translation.y.to_bits()];
            assert_eq!(got, [p[0].to_bits(), p[1].to_bits()], "step {k}, lander {i}: distributed vs twin");
        }
    }
    s
}

/// Start the launcher in the background (stderr to `dir/launcher.log`).
pub fn spawn_launcher(scenario: &Path, domain: u16, dir: &Path, args: &[&str]) -> Child {
    std::fs::create_dir_all(dir).unwrap();
    Command::new(root().join("launch_scripts/swarm.sh"))
        .arg(scenario)
        .args(args)
        .args(["--no-build", "--domain", &domain.to_string(), "--run-dir"])
        .arg(dir.join("run"))
        .env("HOPSWARM_LOG", "error")
        .env("HOPSWARM_CACHE_DIR", cache_dir())
        .stdout(Stdio::null())
        .stderr(std::fs::File::create(dir.join("launcher.log")).unwrap())
        .spawn()
        .unwrap()
}

/// Wait until the world's events file (`RUN_DIR/events.jsonl`, [`hopswarm_ros::events`]) has
/// an event `event` whose `fields` have these values, at most `limit`.
pub fn wait_for_event(run: &Path, event: &str, fields: &[(&str, u64)], limit: Duration) {
    let t0 = Instant::now();
    let seen = || {
        std::fs::read_to_string(run.join("events.jsonl")).unwrap_or_default().lines().any(|line| {
            let Ok(v) = serde_json::from_str::<serde_json::Value>(line) else { return false };
            v["event"] == event && fields.iter().all(|(k, want)| v[*k].as_u64() == Some(*want))
        })
    };
    while !seen() {
        assert!(t0.elapsed() < limit, "the world's events never had {event} {fields:?} within {limit:?}");
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// The tracked files (`git ls-files`), relative to the repository root.
pub fn tracked() -> Vec<String> {
    let out = Command::new("git").arg("-C").arg(root()).args(["ls-files", "-z"]).output().expect("git runs");
    assert!(out.status.success(), "git ls-files: {}", String::from_utf8_lossy(&out.stderr));
    let files: Vec<String> =
        out.stdout.split(|b| *b == 0).filter(|f| !f.is_empty()).map(|f| String::from_utf8_lossy(f).into()).collect();
    assert!(files.len() > 100, "only {} tracked files: not a hopswarm checkout?", files.len());
    files
}

/// Copy the tracked files into `<tmp>/hopswarm` (nothing else in `<tmp>`).
pub fn copy_tracked(tmp: &Path) -> PathBuf {
    let dst = tmp.join("hopswarm");
    for f in tracked() {
        let from = root().join(&f);
        if !from.is_file() {
            continue; // a file deleted in the work tree but still in the index
        }
        let to = dst.join(&f);
        std::fs::create_dir_all(to.parent().unwrap()).unwrap();
        std::fs::copy(&from, &to).unwrap_or_else(|e| panic!("{f}: {e}"));
    }
    assert_eq!(std::fs::read_dir(tmp).unwrap().count(), 1, "the copy has nothing beside it");
    dst
}

/// A few steps of `scenario` (at least 20, at most its own), but past its scripted hops, its
/// impact, its kills and its fault events, which the scenario checks refuse to schedule after
/// the last step.
pub fn few_steps(scenario: &Path) -> u64 {
    let text = std::fs::read_to_string(scenario).unwrap_or_else(|e| panic!("{}: {e}", scenario.display()));
    let s = hopswarm_scenario::Scenario::from_toml(&text, &scenario.display().to_string()).unwrap();
    let impact = s.impact.as_ref().map_or(0, |i| i.step(s.dynamics.dt_s));
    let script = s.control.script.iter().map(|h| h.step).max().unwrap_or(0);
    let kills = if s.faults.kill_fraction > 0.0 { s.faults.kill_step } else { 0 };
    let events = s.faults.events.iter().map(|e| e.step).max().unwrap_or(0);
    (impact.max(script).max(kills).max(events) + 10).max(20).min(s.steps)
}

/// The rigid-body design search's base on Castalia (`scenarios/castalia.toml` cut to `steps`)
/// and its terrain, loaded once (the fast field from the tests' cache).
pub fn castalia_search_base(steps: u64) -> (hopswarm_scenario::Scenario, hopswarm_terrain_io::TerrainSource) {
    std::env::set_var("HOPSWARM_CACHE_DIR", cache_dir());
    let path = root().join("scenarios/castalia.toml");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut s = hopswarm_scenario::Scenario::from_toml(&text, "castalia.toml").expect("castalia.toml is valid");
    s.steps = steps;
    let source = hopswarm_terrain_io::TerrainSource::load(&s, &path).expect("Castalia's terrain loads");
    (s, source)
}
