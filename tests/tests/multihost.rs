//! The swarm across hosts: test hosts are network namespaces joined by a bridge, or by
//! emulated links with loss and delay (`launch_scripts/testnet.sh`), each with its own address,
//! multicast and port space, and each
//! part of the swarm is started on its host with `swarm.sh --role`. Needs root (CI runs as
//! root). The namespaces are removed when a test ends, pass or fail.

use hopswarm_tests::{cache_dir, domain_for, launch, root, summary};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};

/// One test of this binary at a time, baseline runs included: each runs whole swarms on the
/// machine's 2 cores. Two networks at once starved answers past the step timeout, and so did a
/// 40-lander single-host baseline run beside the loss test's swarm.
fn one_at_a_time() -> std::sync::MutexGuard<'static, ()> {
    static TURN: std::sync::Mutex<()> = std::sync::Mutex::new(());
    TURN.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// A test network of `hosts` namespaces; removed on drop (also when the test panics).
struct Net {
    name: String,
}

impl Net {
    fn up(name: &str, hosts: usize, subnet: u8) -> Net {
        Net::make(name, hosts, subnet, false)
    }

    /// Hosts on emulated links (VDE wirefilters), whose loss and delay `set` changes.
    fn emulated(name: &str, hosts: usize, subnet: u8) -> Net {
        Net::make(name, hosts, subnet, true)
    }

    fn make(name: &str, hosts: usize, subnet: u8, emulated: bool) -> Net {
        assert_eq!(
            String::from_utf8_lossy(&Command::new("id").arg("-u").output().unwrap().stdout).trim(),
            "0",
            "the multi-host tests need root (network namespaces); CI runs as root"
        );
        let net = Net { name: name.to_string() };
        let out = Command::new(root().join("launch_scripts/testnet.sh"))
            .args(["up", &hosts.to_string(), "--name", name, "--subnet", &subnet.to_string()])
            .args(emulated.then_some("--emulated"))
            .output()
            .unwrap();
        assert!(out.status.success(), "testnet.sh up: {}", String::from_utf8_lossy(&out.stderr));
        net
    }

    /// `testnet.sh WHAT I VALUE` (link, loss, delay) on host `i`; it must succeed.
    fn set(&self, what: &str, i: usize, value: &str) {
        let out = Command::new(root().join("launch_scripts/testnet.sh"))
            .args([what, &i.to_string(), value, "--name", &self.name])
            .output()
            .unwrap();
        assert!(out.status.success(), "testnet.sh {what} {i} {value}: {}", String::from_utf8_lossy(&out.stderr));
    }

    /// Start `hopswarm netfaults SCENARIO ARGS` for this network on host 0 (the world's),
    /// its output captured.
    fn netfaults(&self, scenario: &Path, args: &[&str]) -> Child {
        Command::new(root().join("launch_scripts/testnet.sh"))
            .args(["exec", "0", "--name", &self.name, "--"])
            .arg(hopswarm_tests::bin("hopswarm"))
            .arg("netfaults")
            .arg(scenario)
            .args(args)
            .args(["--net", &self.name])
            .env("HOPSWARM_LOG", "error")
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap()
    }

    /// Start `hopswarm ARGS` on host `i`, its stdout and stderr piped.
    fn hopswarm(&self, i: usize, args: &[&str]) -> Child {
        Command::new(root().join("launch_scripts/testnet.sh"))
            .args(["exec", &i.to_string(), "--name", &self.name, "--"])
            .arg(hopswarm_tests::bin("hopswarm"))
            .args(args)
            .env("HOPSWARM_CACHE_DIR", cache_dir())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap()
    }

    /// Start `swarm.sh SCENARIO ARGS` on host `i`, logging to `log`.
    fn swarm(&self, i: usize, scenario: &Path, args: &[&str], log: &Path) -> Child {
        Command::new(root().join("launch_scripts/testnet.sh"))
            .args(["exec", &i.to_string(), "--name", &self.name, "--"])
            .arg(root().join("launch_scripts/swarm.sh"))
            .arg(scenario)
            .args(args)
            .arg("--no-build")
            .env("HOPSWARM_LOG", "error")
            .env("HOPSWARM_CACHE_DIR", cache_dir())
            .stdout(Stdio::null())
            .stderr(std::fs::File::create(log).unwrap())
            .spawn()
            .unwrap()
    }
}

/// The namespaces of test network `name`.
fn namespaces_of(name: &str) -> Vec<String> {
    let out = Command::new("ip").args(["netns", "list"]).output().unwrap();
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| l.split_whitespace().next())
        .filter(|ns| ns.starts_with(&format!("{}-", name)))
        .map(str::to_string)
        .collect()
}

impl Drop for Net {
    fn drop(&mut self) {
        let _ = Command::new(root().join("launch_scripts/testnet.sh")).args(["down", "--name", &self.name]).status();
    }
}

/// The parts of one swarm, each started with `swarm.sh SCENARIO COMMON --run-dir DIR/ROLE
/// --role ...` on its host, logging to `DIR/ROLE.log`.
struct Parts {
    dir: PathBuf,
    children: Vec<(String, Child)>,
}

impl Parts {
    /// Start `parts` (host, role name, role arguments) on `net`.
    fn start(net: &Net, scenario: &Path, dir: &Path, common: &[&str], parts: &[(usize, &str, &[&str])]) -> Parts {
        std::fs::create_dir_all(dir).unwrap();
        let children = parts
            .iter()
            .map(|&(host, role, extra)| {
                let run_dir = dir.join(role).display().to_string();
                let mut args: Vec<&str> = common.to_vec();
                args.extend(["--run-dir", &run_dir]);
                args.extend(extra);
                (role.to_string(), net.swarm(host, scenario, &args, &dir.join(format!("{role}.log"))))
            })
            .collect();
        Parts { dir: dir.to_path_buf(), children }
    }

    /// The run folder of part `role`.
    fn run(&self, role: &str) -> PathBuf {
        self.dir.join(role)
    }

    /// Wait for every part; each must succeed.
    fn wait(&mut self) {
        for (role, child) in &mut self.children {
            let status = child.wait().unwrap();
            let log = std::fs::read_to_string(self.dir.join(format!("{role}.log"))).unwrap_or_default();
            assert!(status.success(), "{role}: {status}\n{log}");
        }
    }
}

#[test]
fn world_mothership_and_40_landers_on_five_hosts_record_the_single_host_bytes() {
    let _turn = one_at_a_time();
    let tmp = tempfile::tempdir().unwrap();
    // the coverage scenario with a step timeout no late answer outlasts on a loaded machine
    // (the bytes are equal where every answer arrives in time)
    let text = std::fs::read_to_string(root().join("scenarios/coverage.toml")).unwrap();
    let scenario = tmp.path().join("s.toml");
    std::fs::write(&scenario, format!("{text}\n[lockstep]\ntimeout_ms = 20000\n")).unwrap();
    // the single-host run of the same seed
    let single = tmp.path().join("single");
    let out = launch(&scenario, domain_for("multihost_single"), &single, &["--landers", "40"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));

    let net = Net::up("hsmh5", 5, 11);
    let domain = domain_for("multihost_five").to_string();
    let common = ["--landers", "40", "--domain", &domain];
    let mut parts = Parts::start(
        &net,
        &scenario,
        &tmp.path().join("multi"),
        &common,
        &[
            (0, "world", &["--role", "world"]),
            (1, "mothership", &["--role", "mothership"]),
            (2, "landers-a", &["--role", "landers", "--ids", "0-13"]),
            (3, "landers-b", &["--role", "landers", "--ids", "14-26"]),
            (4, "landers-c", &["--role", "landers", "--ids", "27-39"]),
        ],
    );
    parts.wait();
    let part = |role: &str| parts.run(role);
    let s = summary(&part("world"));
    assert_eq!(s["lost"], serde_json::json!([]), "{s}");
    assert_eq!(s["unresponsive_answers"], 0, "{s}");
    assert_eq!(
        std::fs::read(single.join("run.mcap")).unwrap(),
        std::fs::read(part("world").join("run.mcap")).unwrap(),
        "the five-host recording equals the single-host one, byte for byte"
    );
    // each host ran its own part
    assert!(part("landers-b").join("logs/lander_020.log").exists());
    assert!(!part("landers-b").join("logs/lander_000.log").exists());
    drop(net);
    assert!(namespaces_of("hsmh5").is_empty(), "namespaces left behind");
}

#[test]
fn a_lander_host_cut_off_for_10_s_by_the_fault_schedule_is_lost_then_rejoins_and_the_run_completes() {
    let _turn = one_at_a_time();
    let tmp = tempfile::tempdir().unwrap();
    // the scenario's fault schedule cuts host 3 (landers 6-11) off for 10 s at step 1500;
    // `hopswarm netfaults` on the world's host applies it when /clock gets there
    let text = std::fs::read_to_string(root().join("scenarios/coverage.toml")).unwrap();
    assert!(text.contains("\nsteps = 200\n"));
    let text = text.replace("\nsteps = 200\n", "\nsteps = 12000\n");
    let scenario = tmp.path().join("s.toml");
    std::fs::write(
        &scenario,
        format!("{text}\n[[faults.network]]\nkind = \"partition\"\nhost = 3\nstep = 1500\nseconds = 10\n"),
    )
    .unwrap();
    let net = Net::up("hsmhpart", 4, 12);
    let domain = domain_for("multihost_partition").to_string();
    let common = ["--landers", "12", "--steps", "12000", "--domain", &domain];
    let faults = net.netfaults(&scenario, &common);
    let mut parts = Parts::start(
        &net,
        &scenario,
        tmp.path(),
        &common,
        &[
            (0, "world", &["--role", "world"]),
            (1, "mothership", &["--role", "mothership"]),
            (2, "landers-a", &["--role", "landers", "--ids", "0-5"]),
            (3, "landers-b", &["--role", "landers", "--ids", "6-11"]),
        ],
    );
    let run = |role: &str| tmp.path().join(role);
    let world_log = run("world").join("logs/world.log");
    let faults = faults.wait_with_output().unwrap();
    let flog = String::from_utf8_lossy(&faults.stderr);
    assert!(faults.status.success(), "hopswarm netfaults: {flog}");
    let cut = flog.lines().find(|l| l.contains("host 3 cut off for 10 s")).unwrap_or_else(|| panic!("{flog}"));
    let at: u64 = cut.split("step ").nth(1).and_then(|r| r.split(' ').next()).unwrap().parse().unwrap();
    assert!((1500..1800).contains(&at), "cut at the world's step 1500, as soon as /clock said so: {cut}");
    let healed = flog.lines().find(|l| l.contains("host 3 partition healed")).unwrap_or_else(|| panic!("{flog}"));
    println!("{cut}\n{healed}");
    parts.wait();
    let s = summary(&run("world"));
    let wlog = std::fs::read_to_string(&world_log).unwrap();
    for line in wlog.lines().filter(|l| l.contains("rejoined at step") || l.contains("steps in")) {
        println!("{line}");
    }
    for id in 6..12 {
        assert!(wlog.contains(&format!("lander {id} lost at step")), "lander {id} lost: {wlog}");
        assert!(wlog.contains(&format!("lander {id} rejoined at step")), "lander {id} rejoined: {wlog}");
    }
    assert_eq!(s["lost"], serde_json::json!([]), "all back at the end: {s}");
    assert_eq!(s["rejoined"].as_array().unwrap().len(), 6, "{s}");
    assert!(s["unresponsive_answers"].as_u64().unwrap() >= 18, "3 missed steps each: {s}");
    // in the recording: /diagnostics reported them lost during the cut, and rejoined after
    let mcap = run("world").join("run.mcap");
    let diags: Vec<hopswarm_msgs::diagnostic_msgs::DiagnosticArray> = hopswarm_tests::messages(&mcap, "/diagnostics")
        .iter()
        .map(|(_, p)| hopswarm_msgs::decode(p).unwrap())
        .collect();
    assert!(diags.iter().any(|d| d.status.iter().filter(|st| st.message.starts_with("lost at step")).count() == 6));
    let last = diags.last().unwrap();
    let value = |k: &str| last.status[0].values.iter().find(|v| v.key == k).unwrap().value.clone();
    assert_eq!(value("landers_rejoined"), "6");
    assert_eq!(value("landers_lost"), "0");
    // and hopswarm resim replays the cut and the rejoins bit for bit
    let resim = Command::new(hopswarm_tests::bin("hopswarm")).arg("resim").arg(&mcap).output().unwrap();
    assert!(resim.status.success(), "{}", String::from_utf8_lossy(&resim.stderr));
    drop(net);
}

#[test]
fn five_percent_loss_and_5_ms_delay_between_hosts_still_give_the_single_host_bytes() {
    let _turn = one_at_a_time();
    let tmp = tempfile::tempdir().unwrap();
    // every message eventually arrives (reliable DDS repairs the losses); the step timeout is
    // long enough that no repair outlasts it, so the lockstep result cannot change
    // Emulated links (this kernel has no netem). The loss comes from the test: each host
    // loses 5 % of what it receives. The delay comes from the scenario's fault schedule, from
    // step 0 for the rest of the run: every packet a host sends waits 5 ms (4-6 ms, order kept).
    // The single-host run of the same scenario has no test network: its faults are not applied.
    let text = std::fs::read_to_string(root().join("scenarios/coverage.toml")).unwrap();
    let delays: String = (0..4)
        .map(|h| format!("[[faults.network]]\nkind = \"delay\"\nhost = {h}\nstep = 0\nms = 5\njitter_ms = 1\n"))
        .collect();
    let scenario = tmp.path().join("s.toml");
    std::fs::write(&scenario, format!("{text}\n[lockstep]\ntimeout_ms = 20000\n{delays}")).unwrap();
    let single = tmp.path().join("single");
    let out = launch(&scenario, domain_for("multihost_loss_single"), &single, &["--landers", "12", "--steps", "60"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));

    let net = Net::emulated("hsmhloss", 4, 13);
    for host in 0..4 {
        net.set("loss", host, "5");
    }
    let domain = domain_for("multihost_loss").to_string();
    let common = ["--landers", "12", "--steps", "60", "--domain", &domain];
    let faults = net.netfaults(&scenario, &common);
    let mut parts = Parts::start(
        &net,
        &scenario,
        &tmp.path().join("multi"),
        &common,
        &[
            (0, "world", &["--role", "world"]),
            (1, "mothership", &["--role", "mothership"]),
            (2, "landers-a", &["--role", "landers", "--ids", "0-5"]),
            (3, "landers-b", &["--role", "landers", "--ids", "6-11"]),
        ],
    );
    let faults = faults.wait_with_output().unwrap();
    let flog = String::from_utf8_lossy(&faults.stderr);
    assert!(faults.status.success(), "hopswarm netfaults: {flog}");
    let list =
        Command::new(root().join("launch_scripts/testnet.sh")).args(["list", "--name", "hsmhloss"]).output().unwrap();
    let list = String::from_utf8_lossy(&list.stdout);
    for h in 0..4 {
        assert!(flog.contains(&format!("host {h} sends 5+-1 ms late for the rest of the run")), "{flog}");
        let line = list.lines().find(|l| l.starts_with(&format!("hsmhloss-{h} "))).unwrap_or_else(|| panic!("{list}"));
        assert!(line.ends_with(" up delay 5+1 ms, loss 5 %"), "host {h}: {line}");
    }
    parts.wait();
    let run = |role: &str| parts.run(role);
    let s = summary(&run("world"));
    assert_eq!(s["unresponsive_answers"], 0, "{s}");
    eprintln!("5 % loss, 5 ms delay: {} steps/s", s["steps_per_s"]);
    assert!(
        std::fs::read(single.join("run.mcap")).unwrap() == std::fs::read(run("world").join("run.mcap")).unwrap(),
        "with 5 % loss and 5 ms delay the recording equals the single-host one, byte for byte"
    );
    drop(net);
    assert!(
        !Path::new("/run/hopswarm-testnet/hsmhloss").exists(),
        "testnet.sh down removes the emulated links' switches and sockets"
    );
    let left = Command::new("pgrep").args(["-f", "/run/hopswarm-testnet/hsmhloss/"]).output().unwrap();
    assert!(left.stdout.is_empty(), "VDE processes left: {}", String::from_utf8_lossy(&left.stdout));
}

#[test]
fn a_160_lander_swarm_over_two_lander_hosts_runs_to_completion() {
    let _turn = one_at_a_time();
    // More landers than one host's participant limit would allow one process each; each
    // lander host shares processes (the launcher's default beyond 64 landers per host).
    let tmp = tempfile::tempdir().unwrap();
    let scenario = root().join("scenarios/coverage.toml");
    let net = Net::up("hsmh160", 4, 14);
    let domain = domain_for("multihost_160").to_string();
    let common = ["--landers", "160", "--steps", "100", "--domain", &domain];
    let mut parts = Parts::start(
        &net,
        &scenario,
        tmp.path(),
        &common,
        &[
            (0, "world", &["--role", "world"]),
            (1, "mothership", &["--role", "mothership"]),
            (2, "landers-a", &["--role", "landers", "--ids", "0-79"]),
            (3, "landers-b", &["--role", "landers", "--ids", "80-159"]),
        ],
    );
    parts.wait();
    let run = |role: &str| parts.run(role);
    let landers_log = std::fs::read_to_string(tmp.path().join("landers-b.log")).unwrap();
    assert!(landers_log.contains("landers 80-159 of 160 in 4 lander processes"), "{landers_log}");
    let s = summary(&run("world"));
    assert_eq!(s["landers"], 160);
    assert_eq!(s["steps"], 100);
    assert_eq!(s["lost"], serde_json::json!([]), "{s}");
    assert_eq!(s["unresponsive_answers"], 0, "{s}");
    let counts = hopswarm_tests::topic_counts(&run("world").join("run.mcap"));
    assert_eq!(counts["/lander_159/action"], 100);
    drop(net);
}

/// The design search's files that do not hold wall times.
const EVOLVE_FILES: [&str; 6] =
    ["generations.csv", "generations_by_run.csv", "pareto.csv", "finalists.csv", "best.toml", "comparison.md"];

/// A worker on its own host, its stderr lines forwarded.
struct Worker {
    child: Child,
    lines: std::sync::mpsc::Receiver<String>,
}

impl Worker {
    fn start(net: &Net, host: usize, domain: &str) -> Worker {
        let name = format!("worker-{host}");
        let mut child = net.hopswarm(host, &["worker", "--threads", "1", "--name", &name, "--domain", domain]);
        let (tx, lines) = std::sync::mpsc::channel();
        let err = child.stderr.take().unwrap();
        std::thread::spawn(move || {
            use std::io::BufRead as _;
            for line in std::io::BufReader::new(err).lines().map_while(Result::ok) {
                let _ = tx.send(line);
            }
        });
        Worker { child, lines }
    }

    /// Wait for a stderr line containing `what`.
    fn wait_for(&self, what: &str) -> String {
        let deadline = std::time::Instant::now() + std::time::Duration::from_secs(120);
        loop {
            let left = deadline.saturating_duration_since(std::time::Instant::now());
            match self.lines.recv_timeout(left) {
                Ok(l) if l.contains(what) => return l,
                Ok(_) => {}
                Err(e) => panic!("no worker line with {what:?}: {e}"),
            }
        }
    }
}

impl Drop for Worker {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// `hopswarm evolve --workers ros` on host 0 with 1, 2 and then 3 `hopswarm worker`s, each on
/// a host of its own, the third killed (SIGKILL) as soon as it takes its first evaluation: the
/// search's files are the local run's, byte for byte, every time; the killed worker's
/// evaluations go to the others.
#[test]
fn evolution_on_one_two_and_three_worker_hosts_one_killed_writes_the_local_files_byte_for_byte() {
    let _turn = one_at_a_time();
    let tmp = tempfile::tempdir().unwrap();
    let small = ["--runs", "2", "--population", "12", "--generations", "4", "--seed", "7", "--compare-seeds", "2"];
    let local = tmp.path().join("local");
    let out = Command::new(hopswarm_tests::bin("hopswarm"))
        .args(["evolve", "--out", local.to_str().unwrap()])
        .args(small)
        .env("HOPSWARM_CACHE_DIR", cache_dir())
        .output()
        .unwrap();
    assert!(out.status.success(), "local search: {}", String::from_utf8_lossy(&out.stderr));

    let net = Net::up("hsmhevo", 4, 15);
    let domain = domain_for("multihost_evolve").to_string();
    let mut workers: Vec<Worker> = Vec::new();
    for n in 1..=3 {
        workers.push(Worker::start(&net, n, &domain));
        workers[n - 1].wait_for("serving experiment");
        let dir = tmp.path().join(format!("ros{n}"));
        let mut args = vec!["evolve", "--workers", "ros", "--domain", &domain, "--out", dir.to_str().unwrap()];
        args.extend(small);
        let searcher = net.hopswarm(0, &args);
        if n == 3 {
            workers[2].wait_for("first request from");
            workers[2].child.kill().unwrap();
        }
        let out = searcher.wait_with_output().unwrap();
        let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
        assert!(out.status.success(), "{n} worker(s): {stderr}");
        for f in EVOLVE_FILES {
            assert!(
                std::fs::read(local.join(f)).unwrap() == std::fs::read(dir.join(f)).unwrap(),
                "{f} differs between the local search and the one on {n} worker host(s)"
            );
        }
        let line = stdout.lines().find(|l| l.starts_with("workers: ")).expect("a workers line");
        eprintln!("{n} worker host(s): {line}");
        // (the killed worker may have answered nothing)
        for w in 1..=n.min(2) {
            assert!(line.contains(&format!("worker-{w} ")), "worker-{w} answered nothing: {line}");
        }
        if n == 3 {
            assert!(stderr.contains("worker worker-3 silent for 5 s: gone"), "{stderr}");
            let handed: u64 = line.rsplit(", ").next().unwrap().trim_end_matches(" handed over").parse().unwrap();
            assert!(handed >= 1, "nothing handed over from the killed worker: {line}");
        } else {
            assert!(line.ends_with(", 0 handed over"), "{line}");
        }
    }
}
