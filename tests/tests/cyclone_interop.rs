//! Interoperability with an independent DDS implementation: Eclipse Cyclone DDS (the engine of
//! `rmw_cyclonedds_cpp`, here the `cyclonedds` package from PyPI in the test venv) discovers a
//! running swarm, lists its topics with their ROS type names, and decodes a lander's odometry
//! and `/clock` as published by the Rust nodes. The decoded values must equal the run's own
//! recording bit for bit.
//!
//! The same run proves, from the ROS graph as Cyclone DDS discovered it (every remote
//! participant's readers and writers), that a lander subscribes to nothing but its own tick
//! (the mission reaches it inside the tick) and publishes nothing but its own action, that the
//! mothership reads only its tick, and that only the world reads the landers' actions.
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
use hopswarm_tests::{assert_clock_leads, bin, domain_for, messages, root, venv_python};
use serde_json::Value;

const LANDERS: u32 = 10;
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
/// Remote participants of the run: the world, the mothership and one per lander.
const PARTICIPANTS: usize = 2 + LANDERS as usize;
/// ros2-client's graph topic, which every participant may write and read besides its own
/// topics; the peer lists it apart, as infrastructure.
const DISCOVERY_INFO: (&str, &str) = ("ros_discovery_info", "rmw_dds_common/msg/ParticipantEntitiesInfo");
/// The writer ros2-client 0.12 creates for every Node unconditionally (`Node::new`; rclcpp
/// nodes have one too); the peer lists it as infrastructure. Nobody may read it.
const PARAMETER_EVENTS: (&str, &str) = ("/parameter_events", "rcl_interfaces/msg/ParameterEvent");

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
// one swarm seen by an independent DDS, check after check: one story
#[allow(clippy::too_many_lines)]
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
        // wait for every participant's endpoints, so that the graph below is complete (a lost
        // discovery packet is resent after a RustDDS heartbeat, at most 1 s apart)
        "--participants",
        &PARTICIPANTS.to_string(),
        "--settle",
        "2",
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
        .args(["--landers", &LANDERS.to_string(), "--steps", STEPS, "--domain", &domain.to_string(), "--no-build"])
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
    let report: Value = serde_json::from_str(&read_text(&peer_json))
        .unwrap_or_else(|e| panic!("peer output {} is not JSON: {e}; stderr:\n{peer_stderr}", peer_json.display()));
    let topics: BTreeMap<String, String> = serde_json::from_value(field(&report, "topics").clone())
        .unwrap_or_else(|e| panic!("peer report: \"topics\" is not a map of strings: {e}"));
    for (topic, ty) in EXPECTED_TOPICS {
        assert_eq!(
            topics.get(topic).map(String::as_str),
            Some(ty),
            "topic {topic} as listed by Cyclone DDS; all: {topics:#?}"
        );
    }

    // Every swarm topic's writers and readers announce its type hash in USER_DATA, as rmw does
    // (`typehash=RIHS01_...;`, rmw_dds_common), with the hash of the type Cyclone DDS saw;
    // ros2-client's own infrastructure endpoints have none.
    let hashes: BTreeMap<String, Vec<String>> = serde_json::from_value(field(&report, "type_hashes").clone())
        .unwrap_or_else(|e| panic!("peer report: \"type_hashes\" is not a map of lists: {e}"));
    let mut hashed = 0;
    for (topic, ty) in &topics {
        if [DISCOVERY_INFO.0, PARAMETER_EVENTS.0].contains(&topic.as_str()) {
            continue;
        }
        // /rosout is ros2-client's writer (patched to announce rcl_interfaces/msg/Log's Jazzy hash)
        let want = match topic.as_str() {
            "/rosout" => ros2_client::LOG_TYPE_HASH.to_string(),
            _ => hopswarm_msgs::type_hash::type_hash(ty).unwrap_or_else(|e| panic!("{topic}: {ty}: {e}")),
        };
        assert_eq!(hashes.get(topic), Some(&vec![want]), "{topic} ({ty}): the type hashes its endpoints announce");
        hashed += 1;
    }
    assert!(hashed >= EXPECTED_TOPICS.len(), "{hashed} topics with type hashes");

    let scenario_text = read_text(&run_dir.join("scenario.toml"));
    let dt_ns =
        hopswarm_scenario::Scenario::from_toml(&scenario_text, "scenario.toml").expect("resolved scenario").dt_ns();
    assert!(dt_ns > 0);
    let mcap = run_dir.join("run.mcap");

    let clock_ns: Vec<u64> = serde_json::from_value(field(&report, "clock_ns").clone())
        .unwrap_or_else(|e| panic!("peer report: \"clock_ns\" is not a list of u64: {e}"));
    assert!(clock_ns.len() >= MIN_SAMPLES, "only {} /clock samples: {clock_ns:?}", clock_ns.len());
    for c in &clock_ns {
        let since =
            c.checked_sub(hopswarm_world::SIM_EPOCH_NS).unwrap_or_else(|| panic!("/clock {c} before the epoch"));
        assert_eq!(since % dt_ns, 0, "/clock {c} ns is not the epoch plus whole steps of {dt_ns} ns: {clock_ns:?}");
    }
    assert!(clock_ns.windows(2).all(|w| w[0] < w[1]), "/clock not strictly increasing: {clock_ns:?}");
    let recorded_clock: BTreeSet<u64> = messages(&mcap, "/clock")
        .iter()
        .map(|(_, data)| hopswarm_msgs::decode::<Clock>(data).expect("recorded /clock decodes").clock.to_nanos())
        .collect();
    for c in &clock_ns {
        assert!(recorded_clock.contains(c), "/clock {c} ns seen by Cyclone DDS is not in the recording");
    }

    let odom = field(&report, "odom").as_array().unwrap_or_else(|| panic!("peer report: \"odom\" is not a list"));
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
        let stamp = u64_field(o, "stamp_ns");
        // exact bits as the peer read them (serde_json's default float parsing may be 1 ulp off)
        let (x, y) = (f64::from_bits(u64_field(o, "x_bits")), f64::from_bits(u64_field(o, "y_bits")));
        assert_eq!(field(o, "frame_id").as_str(), Some("map"), "odom header.frame_id");
        assert_eq!(field(o, "child_frame_id").as_str(), Some("lander_000/base_link"), "odom child_frame_id");
        assert!(
            recorded.contains(&(stamp, x.to_bits(), y.to_bits())),
            "odom seen by Cyclone DDS (stamp {stamp} ns, x {x}, y {y}) matches no recorded {ODOM_TOPIC} message"
        );
        assert!(last_stamp < Some(stamp), "odom stamps not strictly increasing at {stamp} ns");
        last_stamp = Some(stamp);
    }

    // The world's log on /rosout, as an rclcpp node's logger publishes it (`rcl_interfaces/msg/Log`,
    // INFO = 20): the line it says when discovery is done.
    let rosout = field(&report, "rosout").as_array().unwrap_or_else(|| panic!("peer report: \"rosout\" is not a list"));
    assert!(
        rosout.iter().any(|r| r["name"] == "world"
            && r["level"] == 20
            && r["msg"].as_str().is_some_and(|m| m.contains("landers and the mothership matched"))),
        "the world's discovery line on /rosout: {rosout:?}"
    );

    // The recording keeps rclcpp's clock rule (nothing stamped ahead of the last /clock).
    assert_clock_leads(&mcap);

    // 5. The ROS graph.
    let graph = parse_graph(field(&report, "graph"));
    check_graph(&graph);
    eprintln!("cyclone_interop: the ROS graph as Cyclone DDS saw it:");
    for (key, p) in &graph {
        eprintln!("{}", describe(key, p));
    }
    eprintln!(
        "cyclone_interop: {} ROS topics listed, {} /clock and {} odom samples match the recording, \
         graph of {} participants as required; {:.1} s",
        topics.len(),
        clock_ns.len(),
        odom.len(),
        graph.len(),
        started.elapsed().as_secs_f64()
    );
}

/// A field of a JSON object; panics (naming it) if absent.
fn field<'a>(v: &'a Value, key: &str) -> &'a Value {
    v.get(key).unwrap_or_else(|| panic!("peer report: no field {key:?} in {v}"))
}

fn u64_field(v: &Value, key: &str) -> u64 {
    field(v, key).as_u64().unwrap_or_else(|| panic!("peer report: {key:?} is not a u64 in {v}"))
}

/// (topic, ROS type) of one endpoint.
type Endpoint = (String, String);

/// One remote participant's endpoints, as the peer reports them.
#[derive(Debug, Default)]
struct Participant {
    writes: BTreeSet<Endpoint>,
    reads: BTreeSet<Endpoint>,
    /// ros2-client's own endpoints: `ros_discovery_info` (graph bookkeeping) and the
    /// `/parameter_events` writer.
    infrastructure_writes: BTreeSet<Endpoint>,
    infrastructure_reads: BTreeSet<Endpoint>,
}

impl Participant {
    fn writes_topic(&self, topic: &str) -> bool {
        self.writes.iter().any(|(t, _)| t == topic)
    }
}

fn parse_graph(v: &Value) -> BTreeMap<String, Participant> {
    let raw: BTreeMap<String, BTreeMap<String, BTreeSet<Endpoint>>> = serde_json::from_value(v.clone())
        .unwrap_or_else(|e| panic!("peer report: \"graph\" is not participant -> kind -> [[topic, type]]: {e}\n{v}"));
    raw.into_iter()
        .map(|(key, mut kinds)| {
            let mut take = |kind: &str| {
                kinds.remove(kind).unwrap_or_else(|| panic!("peer report: participant {key} has no {kind:?} list"))
            };
            let p = Participant {
                writes: take("writes"),
                reads: take("reads"),
                infrastructure_writes: take("infrastructure_writes"),
                infrastructure_reads: take("infrastructure_reads"),
            };
            assert!(kinds.is_empty(), "peer report: participant {key} has unknown lists {:?}", kinds.keys());
            (key, p)
        })
        .collect()
}

fn list(endpoints: &BTreeSet<Endpoint>) -> String {
    if endpoints.is_empty() {
        return "(none)".into();
    }
    endpoints.iter().map(|(t, ty)| format!("{t} [{ty}]")).collect::<Vec<_>>().join(", ")
}

/// A participant's full read/write lists, for messages.
fn describe(key: &str, p: &Participant) -> String {
    format!(
        "participant {key}\n  writes: {}\n  reads: {}\n  infrastructure writes: {}\n  infrastructure reads: {}",
        list(&p.writes),
        list(&p.reads),
        list(&p.infrastructure_writes),
        list(&p.infrastructure_reads)
    )
}

fn describe_all(graph: &BTreeMap<String, Participant>) -> String {
    graph.iter().map(|(k, p)| describe(k, p)).collect::<Vec<_>>().join("\n")
}

/// `/lander_NNN{suffix}` -> NNN (three digits).
fn lander_topic_id(topic: &str, suffix: &str) -> Option<u32> {
    let digits = topic.strip_prefix("/lander_")?.strip_suffix(suffix)?;
    (digits.len() == 3 && digits.bytes().all(|b| b.is_ascii_digit())).then(|| digits.parse().ok()).flatten()
}

fn endpoint(topic: impl Into<String>, ty: &str) -> Endpoint {
    (topic.into(), ty.to_string())
}

// every node and endpoint of the graph, in the order `ros2 node info` lists them
#[allow(clippy::too_many_lines)]
fn check_graph(graph: &BTreeMap<String, Participant>) {
    assert_eq!(
        graph.len(),
        PARTICIPANTS,
        "expected {PARTICIPANTS} remote participants (world, mothership, {LANDERS} landers); the graph:\n{}",
        describe_all(graph)
    );
    // Infrastructure: ros2-client's graph topic both ways, and its /parameter_events writer.
    let infra_writes = BTreeSet::from([
        endpoint(DISCOVERY_INFO.0, DISCOVERY_INFO.1),
        endpoint(PARAMETER_EVENTS.0, PARAMETER_EVENTS.1),
    ]);
    let infra_reads = BTreeSet::from([endpoint(DISCOVERY_INFO.0, DISCOVERY_INFO.1)]);
    for (key, p) in graph {
        assert!(
            p.infrastructure_writes.is_subset(&infra_writes) && p.infrastructure_reads.is_subset(&infra_reads),
            "infrastructure endpoints other than {} writers and readers and {} writers\n{}",
            DISCOVERY_INFO.0,
            PARAMETER_EVENTS.0,
            describe(key, p)
        );
    }

    // Exactly one participant per lander id writes that lander's action, and nothing else does.
    let mut landers: BTreeMap<u32, Vec<&str>> = BTreeMap::new();
    for (key, p) in graph {
        let ids: BTreeSet<u32> = p.writes.iter().filter_map(|(t, _)| lander_topic_id(t, "/action")).collect();
        assert!(ids.len() <= 1, "a participant writes the actions of several landers {ids:?}\n{}", describe(key, p));
        if let Some(&id) = ids.first() {
            landers.entry(id).or_default().push(key);
        }
    }
    let writers: usize = landers.values().map(Vec::len).sum();
    assert_eq!(
        writers,
        LANDERS as usize,
        "expected {LANDERS} participants writing a /lander_NNN/action topic, got {writers}: {landers:?}; the graph:\n{}",
        describe_all(graph)
    );
    assert_eq!(
        landers.keys().copied().collect::<Vec<_>>(),
        (0..LANDERS).collect::<Vec<_>>(),
        "lander ids writing /lander_NNN/action: {landers:?}; the graph:\n{}",
        describe_all(graph)
    );
    for (id, keys) in &landers {
        assert_eq!(keys.len(), 1, "lander {id:03}'s action written by several participants {keys:?}");
    }

    // Each lander reads its own tick and writes its own action, and nothing else.
    for (id, keys) in &landers {
        let key = keys[0];
        let p = &graph[key];
        let ns = format!("/lander_{id:03}");
        assert_eq!(
            p.reads,
            BTreeSet::from([endpoint(format!("{ns}/tick"), "lander_msgs/msg/LanderTick")]),
            "lander {id:03} must read {ns}/tick [lander_msgs/msg/LanderTick] and no other user topic\n{}",
            describe(key, p)
        );
        assert_eq!(
            p.writes,
            BTreeSet::from([endpoint(format!("{ns}/action"), "lander_msgs/msg/LanderAction")]),
            "lander {id:03} must write {ns}/action [lander_msgs/msg/LanderAction] and no other user topic\n{}",
            describe(key, p)
        );
    }

    // The mothership reads only its tick.
    let motherships: Vec<(&String, &Participant)> =
        graph.iter().filter(|(_, p)| p.writes_topic("/mothership/action")).collect();
    assert_eq!(
        motherships.len(),
        1,
        "expected one participant writing /mothership/action; the graph:\n{}",
        describe_all(graph)
    );
    let (ms_key, ms) = motherships[0];
    assert_eq!(
        ms.reads,
        BTreeSet::from([endpoint("/mothership/tick", "lander_msgs/msg/MothershipTick")]),
        "the mothership must read /mothership/tick [lander_msgs/msg/MothershipTick] and no other user topic\n{}",
        describe(ms_key, ms)
    );

    // Only the world (the /clock writer) reads the landers' actions, and it reads all of them.
    let worlds: Vec<&String> = graph.iter().filter(|(_, p)| p.writes_topic("/clock")).map(|(k, _)| k).collect();
    assert_eq!(worlds.len(), 1, "expected one participant writing /clock; the graph:\n{}", describe_all(graph));
    let world = worlds[0];
    for (key, p) in graph {
        let reads_actions: BTreeSet<u32> = p.reads.iter().filter_map(|(t, _)| lander_topic_id(t, "/action")).collect();
        if key == world {
            assert_eq!(
                reads_actions,
                (0..LANDERS).collect::<BTreeSet<_>>(),
                "the world must read every lander's action\n{}",
                describe(key, p)
            );
        } else {
            assert!(
                reads_actions.is_empty(),
                "only the world (participant {world}) may read /lander_NNN/action topics\n{}",
                describe(key, p)
            );
        }
    }
}
