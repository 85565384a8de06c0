//! Interoperability with an independent DDS implementation: Eclipse Cyclone DDS (the engine of
//! `rmw_cyclonedds_cpp`, here the `cyclonedds` package from PyPI in the test venv) discovers a
//! running swarm, lists its topics with their ROS type names, and decodes a lander's odometry
//! and `/clock` as published by the Rust nodes. The decoded values must equal the run's own
//! recording bit for bit.
//!
//! The peer (`tests/python/cyclone_peer.py`) starts first so that its readers exist before the
//! world starts stepping; the swarm then runs long enough (3000 steps, a few seconds) for the
//! peer to collect its samples.

use std::collections::{BTreeMap, BTreeSet};
use std::fs::File;
use std::path::Path;
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

use hopswarm_msgs::nav_msgs::Odometry;
use hopswarm_msgs::rosgraph_msgs::Clock;
use hopswarm_tests::{bin, domain_for, messages, root, venv_python};

const LANDERS: &str = "10";
const STEPS: &str = "3000";
/// Samples of each topic the peer collects before it stops.
const SAMPLES: usize = 50;
/// The least the test accepts (the peer also stops when samples stop arriving).
const MIN_SAMPLES: usize = 20;
const ODOM_TOPIC: &str = "/lander_000/odom";
const EXPECTED_TOPICS: [(&str, &str); 4] = [
    ("/clock", "rosgraph_msgs/msg/Clock"),
    ("/lander_000/odom", "nav_msgs/msg/Odometry"),
    ("/swarm/metrics", "lander_msgs/msg/SwarmMetrics"),
    ("/lander_003/tick", "lander_msgs/msg/LanderTick"),
];

/// The peer and the launcher; whatever is still running when this is dropped (a failed
/// assertion, a timeout) is stopped.
#[derive(Default)]
struct Children {
    peer: Option<Child>,
    swarm: Option<Child>,
}

impl Drop for Children {
    fn drop(&mut self) {
        if let Some(peer) = &mut self.peer {
            if matches!(peer.try_wait(), Ok(None)) {
                let _ = peer.kill();
                let _ = peer.wait();
            }
        }
        if let Some(swarm) = &mut self.swarm {
            if matches!(swarm.try_wait(), Ok(None)) {
                // swarm.sh stops its nodes on SIGTERM (the world finishes its recording) and
                // escalates to SIGKILL itself after 10 s; the process group is the last resort.
                let pid = swarm.id().to_string();
                let _ = Command::new("kill").args(["-TERM", &pid]).status();
                let deadline = Instant::now() + Duration::from_secs(15);
                while matches!(swarm.try_wait(), Ok(None)) && Instant::now() < deadline {
                    std::thread::sleep(Duration::from_millis(100));
                }
                let _ = Command::new("kill").args(["-KILL", "--", &format!("-{pid}")]).status();
                let _ = swarm.wait();
            }
        }
    }
}

fn read_text(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| format!("<{}: {e}>", path.display()))
}

/// The last `n` lines of a log, without the DDS libraries' tracing lines (which drown the
/// launcher's and the nodes' own messages).
fn tail(text: &str, n: usize) -> String {
    let lines: Vec<&str> = text.lines().filter(|l| !l.contains("rustdds::") && !l.contains("ros2_client::")).collect();
    lines[lines.len().saturating_sub(n)..].join("\n")
}

#[test]
fn cyclone_dds_discovers_and_decodes_the_swarm() {
    let started = Instant::now();
    let domain = domain_for("cyclone_interop");
    let tmp = tempfile::tempdir().expect("temp dir");
    let run_dir = tmp.path().join("run");
    let peer_json = tmp.path().join("peer.json");
    let peer_out = tmp.path().join("peer.stdout");
    let peer_err = tmp.path().join("peer.stderr");
    let swarm_log = tmp.path().join("swarm.log");
    for b in ["world_node", "mothership_node", "lander_node", "hopswarm"] {
        bin(b);
    }
    let mut children = Children::default();

    // 1. The peer joins the domain and creates its readers.
    let mut peer_cmd = Command::new(venv_python());
    peer_cmd.arg(root().join("tests/python/cyclone_peer.py")).arg(domain.to_string()).arg(&peer_json).args([
        "--samples",
        &SAMPLES.to_string(),
        "--timeout",
        "60",
        "--idle",
        "5",
        "--odom-topic",
        ODOM_TOPIC,
    ]);
    for (topic, _) in EXPECTED_TOPICS {
        peer_cmd.args(["--expect", topic]);
    }
    peer_cmd
        .stdin(Stdio::null())
        .stdout(File::create(&peer_out).expect("peer stdout file"))
        .stderr(File::create(&peer_err).expect("peer stderr file"));
    let peer = children.peer.insert(peer_cmd.spawn().expect("the venv python starts"));
    let ready_by = Instant::now() + Duration::from_secs(30);
    while !read_text(&peer_out).lines().any(|l| l == "ready") {
        if let Some(status) = peer.try_wait().expect("peer status") {
            panic!("cyclone_peer.py exited ({status}) before it was ready; stderr:\n{}", read_text(&peer_err));
        }
        assert!(Instant::now() < ready_by, "cyclone_peer.py not ready within 30 s; stderr:\n{}", read_text(&peer_err));
        std::thread::sleep(Duration::from_millis(50));
    }

    // 2. The swarm, on the same domain, in its own process group.
    // (Like `hopswarm_tests::launch`, but spawned, so that a hung run can be stopped.)
    let log = File::create(&swarm_log).expect("swarm log file");
    let mut swarm_cmd = Command::new(root().join("launch_scripts/swarm.sh"));
    swarm_cmd
        .arg(root().join("scenarios/coverage.toml"))
        .args(["--landers", LANDERS, "--steps", STEPS, "--domain", &domain.to_string(), "--no-build"])
        .arg("--run-dir")
        .arg(&run_dir)
        .env("HOPSWARM_LOG", "error")
        .stdin(Stdio::null())
        .stdout(log.try_clone().expect("swarm log file"))
        .stderr(log);
    std::os::unix::process::CommandExt::process_group(&mut swarm_cmd, 0);
    children.swarm = Some(swarm_cmd.spawn().expect("launch_scripts/swarm.sh starts"));

    // 3. Both finish on their own: the peer once it has its samples, the swarm after its steps.
    let limit = Duration::from_secs(120);
    let deadline = Instant::now() + limit;
    let mut peer_status: Option<ExitStatus> = None;
    let mut swarm_status: Option<ExitStatus> = None;
    while peer_status.is_none() || swarm_status.is_none() {
        if peer_status.is_none() {
            peer_status = children.peer.as_mut().and_then(|c| c.try_wait().expect("peer status"));
        }
        if swarm_status.is_none() {
            swarm_status = children.swarm.as_mut().and_then(|c| c.try_wait().expect("swarm status"));
        }
        assert!(
            Instant::now() < deadline,
            "not finished within {limit:?} (peer {peer_status:?}, swarm {swarm_status:?}); peer stderr:\n{}\nswarm log:\n{}",
            read_text(&peer_err),
            tail(&read_text(&swarm_log), 30)
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    let (peer_status, swarm_status) = (peer_status.unwrap(), swarm_status.unwrap());
    let peer_stderr = read_text(&peer_err);
    assert!(peer_status.success(), "cyclone_peer.py failed ({peer_status}); its stderr:\n{peer_stderr}");
    assert!(
        swarm_status.success(),
        "swarm.sh failed ({swarm_status}); peer stderr:\n{peer_stderr}\nswarm log:\n{}",
        tail(&read_text(&swarm_log), 30)
    );
    eprint!("{peer_stderr}");

    // 4. What the peer saw.
    let report = Json::parse(&read_text(&peer_json))
        .unwrap_or_else(|e| panic!("peer output {} is not JSON: {e}; stderr:\n{peer_stderr}", peer_json.display()));
    let topics: BTreeMap<&str, &str> =
        report.get("topics").as_object().iter().map(|(name, ty)| (name.as_str(), ty.as_str())).collect();
    for (topic, ty) in EXPECTED_TOPICS {
        assert_eq!(topics.get(topic).copied(), Some(ty), "topic {topic} as listed by Cyclone DDS; all: {topics:#?}");
    }

    let scenario_text = read_text(&run_dir.join("scenario.toml"));
    let dt_ns =
        hopswarm_scenario::Scenario::from_toml(&scenario_text, "scenario.toml").expect("resolved scenario").dt_ns();
    assert!(dt_ns > 0);
    let mcap = run_dir.join("run.mcap");

    let clock_ns: Vec<u64> = report.get("clock_ns").as_array().iter().map(Json::as_u64).collect();
    assert!(clock_ns.len() >= MIN_SAMPLES, "only {} /clock samples: {clock_ns:?}", clock_ns.len());
    for c in &clock_ns {
        assert_eq!(c % dt_ns, 0, "/clock {c} ns is not a whole multiple of dt = {dt_ns} ns: {clock_ns:?}");
    }
    assert!(clock_ns.windows(2).all(|w| w[0] < w[1]), "/clock not strictly increasing: {clock_ns:?}");
    let recorded_clock: BTreeSet<u64> = messages(&mcap, "/clock")
        .iter()
        .map(|(_, data)| hopswarm_msgs::decode::<Clock>(data).expect("recorded /clock decodes").clock.to_nanos())
        .collect();
    for c in &clock_ns {
        assert!(recorded_clock.contains(c), "/clock {c} ns seen by Cyclone DDS is not in the recording");
    }

    let odom = report.get("odom").as_array();
    assert!(odom.len() >= MIN_SAMPLES, "only {} {ODOM_TOPIC} samples", odom.len());
    let recorded: BTreeSet<(u64, u64, u64)> = messages(&mcap, ODOM_TOPIC)
        .iter()
        .map(|(_, data)| {
            let m = hopswarm_msgs::decode::<Odometry>(data).expect("recorded odom decodes");
            let p = m.pose.pose.position;
            (m.header.stamp.to_nanos(), p.x.to_bits(), p.y.to_bits())
        })
        .collect();
    assert!(!recorded.is_empty(), "no {ODOM_TOPIC} in {}", mcap.display());
    let mut last_stamp = None;
    for o in odom {
        let stamp = o.get("stamp_ns").as_u64();
        let (x, y) = (o.get("x").as_f64(), o.get("y").as_f64());
        assert_eq!(o.get("frame_id").as_str(), "map", "odom header.frame_id");
        assert_eq!(o.get("child_frame_id").as_str(), "lander_000/base_link", "odom child_frame_id");
        assert!(
            recorded.contains(&(stamp, x.to_bits(), y.to_bits())),
            "odom seen by Cyclone DDS (stamp {stamp} ns, x {x}, y {y}) matches no recorded {ODOM_TOPIC} message"
        );
        assert!(last_stamp < Some(stamp), "odom stamps not strictly increasing at {stamp} ns");
        last_stamp = Some(stamp);
    }
    eprintln!(
        "cyclone_interop: {} ROS topics listed, {} /clock and {} odom samples match the recording; {:.1} s",
        topics.len(),
        clock_ns.len(),
        odom.len(),
        started.elapsed().as_secs_f64()
    );
}

/// Just enough JSON to read the peer's report (the test crate has no JSON dependency).
/// Numbers keep their text, so floats parse exactly (Python writes the shortest round trip).
#[derive(Debug, Clone, PartialEq)]
enum Json {
    Null,
    Bool(bool),
    Number(String),
    String(String),
    Array(Vec<Json>),
    Object(Vec<(String, Json)>),
}

impl Json {
    fn parse(text: &str) -> Result<Json, String> {
        let mut p = Parser { s: text.as_bytes(), i: 0 };
        let v = p.value()?;
        p.ws();
        if p.i != p.s.len() {
            return Err(format!("trailing text at byte {}", p.i));
        }
        Ok(v)
    }

    /// A field of an object; panics (with the path) if absent.
    fn get(&self, key: &str) -> &Json {
        match self {
            Json::Object(fields) => fields
                .iter()
                .find(|(k, _)| k == key)
                .map(|(_, v)| v)
                .unwrap_or_else(|| panic!("peer report: no field {key:?} in {self:?}")),
            other => panic!("peer report: expected an object with {key:?}, got {other:?}"),
        }
    }

    fn as_object(&self) -> &[(String, Json)] {
        match self {
            Json::Object(fields) => fields,
            other => panic!("peer report: expected an object, got {other:?}"),
        }
    }

    fn as_array(&self) -> &[Json] {
        match self {
            Json::Array(items) => items,
            other => panic!("peer report: expected an array, got {other:?}"),
        }
    }

    fn as_str(&self) -> &str {
        match self {
            Json::String(s) => s,
            other => panic!("peer report: expected a string, got {other:?}"),
        }
    }

    fn as_u64(&self) -> u64 {
        match self {
            Json::Number(n) => n.parse().unwrap_or_else(|e| panic!("peer report: {n} is not a u64: {e}")),
            other => panic!("peer report: expected an integer, got {other:?}"),
        }
    }

    fn as_f64(&self) -> f64 {
        match self {
            Json::Number(n) => n.parse().unwrap_or_else(|e| panic!("peer report: {n} is not a number: {e}")),
            other => panic!("peer report: expected a number, got {other:?}"),
        }
    }
}

struct Parser<'a> {
    s: &'a [u8],
    i: usize,
}

impl Parser<'_> {
    fn ws(&mut self) {
        while self.s.get(self.i).is_some_and(u8::is_ascii_whitespace) {
            self.i += 1;
        }
    }

    fn eat(&mut self, b: u8) -> bool {
        self.ws();
        let hit = self.s.get(self.i) == Some(&b);
        if hit {
            self.i += 1;
        }
        hit
    }

    fn expect(&mut self, b: u8) -> Result<(), String> {
        if self.eat(b) {
            Ok(())
        } else {
            Err(format!("expected '{}' at byte {}", b as char, self.i))
        }
    }

    fn literal(&mut self, word: &str, v: Json) -> Result<Json, String> {
        if self.s[self.i..].starts_with(word.as_bytes()) {
            self.i += word.len();
            Ok(v)
        } else {
            Err(format!("unexpected text at byte {}", self.i))
        }
    }

    fn value(&mut self) -> Result<Json, String> {
        self.ws();
        match self.s.get(self.i).copied() {
            None => Err("unexpected end".into()),
            Some(b'{') => {
                self.i += 1;
                let mut fields = Vec::new();
                if !self.eat(b'}') {
                    loop {
                        self.ws();
                        let k = self.string()?;
                        self.expect(b':')?;
                        fields.push((k, self.value()?));
                        if self.eat(b'}') {
                            break;
                        }
                        self.expect(b',')?;
                    }
                }
                Ok(Json::Object(fields))
            }
            Some(b'[') => {
                self.i += 1;
                let mut items = Vec::new();
                if !self.eat(b']') {
                    loop {
                        items.push(self.value()?);
                        if self.eat(b']') {
                            break;
                        }
                        self.expect(b',')?;
                    }
                }
                Ok(Json::Array(items))
            }
            Some(b'"') => Ok(Json::String(self.string()?)),
            Some(b't') => self.literal("true", Json::Bool(true)),
            Some(b'f') => self.literal("false", Json::Bool(false)),
            Some(b'n') => self.literal("null", Json::Null),
            Some(b'-' | b'0'..=b'9') => {
                let start = self.i;
                while self.s.get(self.i).is_some_and(|b| b.is_ascii_digit() || b"+-.eE".contains(b)) {
                    self.i += 1;
                }
                Ok(Json::Number(String::from_utf8_lossy(&self.s[start..self.i]).into_owned()))
            }
            Some(b) => Err(format!("unexpected '{}' at byte {}", b as char, self.i)),
        }
    }

    fn hex4(&mut self) -> Result<u32, String> {
        let h = self.s.get(self.i..self.i + 4).ok_or("short \\u escape")?;
        self.i += 4;
        u32::from_str_radix(std::str::from_utf8(h).map_err(|e| e.to_string())?, 16).map_err(|e| e.to_string())
    }

    fn string(&mut self) -> Result<String, String> {
        if self.s.get(self.i) != Some(&b'"') {
            return Err(format!("expected a string at byte {}", self.i));
        }
        self.i += 1;
        let mut out = Vec::new();
        loop {
            let b = *self.s.get(self.i).ok_or("unterminated string")?;
            self.i += 1;
            match b {
                b'"' => return String::from_utf8(out).map_err(|e| e.to_string()),
                b'\\' => {
                    let e = *self.s.get(self.i).ok_or("unterminated escape")?;
                    self.i += 1;
                    let c = match e {
                        b'"' => '"',
                        b'\\' => '\\',
                        b'/' => '/',
                        b'b' => '\u{8}',
                        b'f' => '\u{c}',
                        b'n' => '\n',
                        b'r' => '\r',
                        b't' => '\t',
                        b'u' => {
                            let mut cp = self.hex4()?;
                            if (0xd800..0xdc00).contains(&cp) && self.s[self.i..].starts_with(b"\\u") {
                                self.i += 2;
                                let low = self.hex4()?;
                                cp = 0x10000 + ((cp - 0xd800) << 10) + (low.wrapping_sub(0xdc00) & 0x3ff);
                            }
                            char::from_u32(cp).unwrap_or('\u{fffd}')
                        }
                        other => return Err(format!("bad escape \\{}", other as char)),
                    };
                    out.extend_from_slice(c.encode_utf8(&mut [0; 4]).as_bytes());
                }
                _ => out.push(b),
            }
        }
    }
}

#[test]
fn the_report_parser_reads_what_python_writes() {
    let v = Json::parse(r#"{"a": [1, -2.5e-3, 4.761346105428748], "b\u00e9\ud83d\ude00": "x\"y\\", "c": {}, "d": [], "e": [true, false, null]}"#)
        .expect("valid JSON");
    let a = v.get("a").as_array();
    assert_eq!(a[0].as_u64(), 1);
    assert_eq!(a[1].as_f64(), -2.5e-3);
    assert_eq!(a[2].as_f64().to_bits(), 4.761346105428748f64.to_bits());
    assert_eq!(v.get("b\u{e9}\u{1f600}").as_str(), "x\"y\\");
    assert!(v.get("c").as_object().is_empty() && v.get("d").as_array().is_empty());
    assert_eq!(v.get("e"), &Json::Array(vec![Json::Bool(true), Json::Bool(false), Json::Null]));
    assert!(Json::parse("[1,").is_err() && Json::parse("{} x").is_err());
}
