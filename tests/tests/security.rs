//! DDS Security: a swarm enrolled with `hopswarm keys` runs in secure mode
//! (`swarm.sh --keystore`) with the open-mode result, while strangers try to get in:
//!
//! - an unenrolled participant: Eclipse Cyclone DDS from PyPI (`tests/python/cyclone_peer.py`,
//!   the interoperability test's peer) and ros2-client without security (`hopswarm_impostor`);
//! - an impostor holding lander 3's certificate and key that claims lander 5's topics: its own
//!   DDS refuses it the topics;
//! - lander 3's certificate with permissions for lander 5 forged under another permissions CA;
//! - a certificate from another keystore (a foreign identity CA);
//! - an expired enrolment.
//!
//! None of them hears a tick or gets an action in; the recording equals the open run's, byte
//! for byte.

use hopswarm_tests::{bin, domain_for, launch, root, spawn_launcher, summary, venv_python, wait_for_event};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

// the coverage scenario's 40 landers, in the secure default hosting (10 processes of 4)
const LANDERS: &str = "40";
const STEPS: &str = "4000";

fn keys(args: &[&str]) {
    let out = Command::new(bin("hopswarm")).arg("keys").args(args).output().unwrap();
    assert!(out.status.success(), "hopswarm keys {args:?}: {}", String::from_utf8_lossy(&out.stderr));
}

fn enclave(keystore: &Path, name: &str) -> PathBuf {
    keystore.join("enclaves/hopswarm").join(name)
}

fn openssl(args: &[&str]) {
    let out = Command::new("openssl").args(args).output().expect("the openssl command");
    assert!(out.status.success(), "openssl {args:?}: {}", String::from_utf8_lossy(&out.stderr));
}

/// Lander 3's identity (certificate and key from the swarm's keystore) with a permissions
/// document granting lander 5's topics, signed by `foreign`'s permissions CA, as an attacker
/// who stole lander 3's key but not the swarm's permissions CA would make it.
fn forge(swarm: &Path, foreign: &Path, out: &Path) {
    std::fs::create_dir_all(out).unwrap();
    let l3 = enclave(swarm, "lander_003");
    for f in ["cert.pem", "key.pem", "identity_ca.cert.pem"] {
        std::fs::copy(l3.join(f), out.join(f)).unwrap();
    }
    for f in ["permissions_ca.cert.pem", "governance.p7s"] {
        std::fs::copy(enclave(foreign, "lander_003").join(f), out.join(f)).unwrap();
    }
    let xml = std::fs::read_to_string(l3.join("permissions.xml")).unwrap().replace("lander_003/", "lander_005/");
    assert!(xml.contains("<topic>rt/lander_005/action</topic>"));
    std::fs::write(out.join("permissions.xml"), xml).unwrap();
    let pca = foreign.join("public/permissions_ca.cert.pem");
    let pkey = foreign.join("private/permissions_ca.key.pem");
    openssl(&[
        "smime",
        "-sign",
        "-text",
        "-in",
        out.join("permissions.xml").to_str().unwrap(),
        "-out",
        out.join("permissions.p7s").to_str().unwrap(),
        "-signer",
        pca.to_str().unwrap(),
        "-inkey",
        pkey.to_str().unwrap(),
    ]);
}

/// An intruder claiming lander 5, for `secs` seconds, with `enclave` (open if `None`).
fn intruder(domain: u16, enclave: Option<&Path>, secs: u32, log: &Path) -> Child {
    node_as_lander_5(domain, enclave, secs, log, &[])
}

fn node_as_lander_5(domain: u16, enclave: Option<&Path>, secs: u32, log: &Path, extra: &[&str]) -> Child {
    let mut cmd = Command::new(bin("hopswarm_impostor"));
    cmd.args(["--lander", "5", "--domain", &domain.to_string(), "--for", &secs.to_string()]).args(extra);
    if let Some(e) = enclave {
        cmd.arg("--enclave").arg(e);
    }
    cmd.env("HOPSWARM_LOG", "error").stdout(Stdio::null()).stderr(std::fs::File::create(log).unwrap());
    cmd.spawn().unwrap()
}

fn wait_with_limit(child: &mut Child, limit: Duration) -> std::process::ExitStatus {
    let t0 = Instant::now();
    loop {
        if let Some(s) = child.try_wait().unwrap() {
            return s;
        }
        if t0.elapsed() > limit {
            let _ = child.kill();
            return child.wait().unwrap();
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}

#[test]
// one secure swarm, then each intruder in turn: one story
#[allow(clippy::too_many_lines)]
fn a_secure_swarm_gives_the_open_result_and_lets_no_stranger_in() {
    let tmp = tempfile::tempdir().unwrap();
    let (ks, foreign, stale) = (tmp.path().join("keys"), tmp.path().join("foreign"), tmp.path().join("stale"));
    keys(&["init", ks.to_str().unwrap(), "--landers", LANDERS]);
    keys(&["init", foreign.to_str().unwrap(), "--landers", LANDERS]);
    keys(&["enrol", ks.to_str().unwrap(), "--observer", "lab"]);
    // the swarm's own CAs, but an enrolment that ended in 2020
    let cp = Command::new("cp").arg("-a").arg(&ks).arg(&stale).status().unwrap();
    assert!(cp.success());
    keys(&["enrol", stale.to_str().unwrap(), "--lander", "5", "--start", "2020-01-01", "--days", "30"]);
    let forged = tmp.path().join("forged");
    forge(&ks, &foreign, &forged);
    // no private key in the keystore is readable by others
    for key in [ks.join("private/identity_ca.key.pem"), enclave(&ks, "lander_003").join("key.pem")] {
        use std::os::unix::fs::PermissionsExt as _;
        assert_eq!(std::fs::metadata(&key).unwrap().permissions().mode() & 0o077, 0, "{}", key.display());
    }

    let domain = domain_for("security_secure_swarm");
    // the unenrolled Cyclone DDS peer listens from before the swarm starts
    let peer_json = tmp.path().join("peer.json");
    let mut peer = Command::new(venv_python())
        .arg(root().join("tests/python/cyclone_peer.py"))
        .arg(domain.to_string())
        .arg(&peer_json)
        .args(["--timeout", "50"])
        .stdout(Stdio::null())
        .stderr(std::fs::File::create(tmp.path().join("peer.log")).unwrap())
        .spawn()
        .unwrap();
    let scenario = root().join("scenarios/coverage.toml");
    let ks_arg = ks.to_str().unwrap().to_string();
    let mut launcher =
        spawn_launcher(&scenario, domain, tmp.path(), &["--landers", LANDERS, "--steps", STEPS, "--keystore", &ks_arg]);
    let run = tmp.path().join("run");
    wait_for_event(&run, "stepping", &[], Duration::from_secs(120));
    let logs = tmp.path();
    let mut intruders = [
        ("unenrolled ros2-client", intruder(domain, None, 15, &logs.join("open.log"))),
        ("lander 3's identity", intruder(domain, Some(&enclave(&ks, "lander_003")), 15, &logs.join("l3.log"))),
        ("forged permissions", intruder(domain, Some(&forged), 15, &logs.join("forged.log"))),
        (
            "foreign identity CA",
            intruder(domain, Some(&enclave(&foreign, "lander_005")), 15, &logs.join("foreign.log")),
        ),
        ("expired enrolment", intruder(domain, Some(&enclave(&stale, "lander_005")), 15, &logs.join("stale.log"))),
    ];
    // an enrolled observer may read lander 5's ticks (and publishes nothing)
    let mut observer =
        node_as_lander_5(domain, Some(&enclave(&ks, "observer_lab")), 120, &logs.join("observer.log"), &["--listen"]);
    // `hopswarm topic echo` joins with the observer enclave; without it, it sees no swarm topic
    let echo = |secure: bool, spin: &str| {
        let mut c = Command::new(bin("hopswarm"));
        c.args(["topic", "echo", "/lander_005/odom", "--once", "--timeout", "150", "--domain", &domain.to_string()]);
        c.args(["--spin-time", spin]);
        if secure {
            c.args(["--keystore", &ks_arg, "--observer", "lab"]);
        }
        c.stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap()
    };
    let (echo_observer, echo_open) = (echo(true, "90"), echo(false, "10"));
    let status = wait_with_limit(&mut launcher, Duration::from_secs(300));
    let launcher_log = std::fs::read_to_string(tmp.path().join("launcher.log")).unwrap();
    assert!(status.success(), "{launcher_log}");
    let log_of = |name: &str| std::fs::read_to_string(logs.join(name)).unwrap();
    for ((what, child), file) in
        intruders.iter_mut().zip(["open.log", "l3.log", "forged.log", "foreign.log", "stale.log"])
    {
        let st = wait_with_limit(child, Duration::from_secs(30));
        let log = log_of(file);
        match *what {
            // lander 3's own DDS refuses it lander 5's topics
            "lander 3's identity" => {
                assert_eq!(st.code(), Some(3), "{what}: {log}");
                assert!(log.contains("refused: cannot") && log.contains("/lander_005/action"), "{what}: {log}");
                assert!(log.contains("not allowed by security"), "{what}: {log}");
            }
            // its own permissions are out of date: no participant at all
            "expired enrolment" => {
                assert!(!st.success(), "{what}: {log}");
                assert!(log.contains("cannot create a secure DDS participant"), "{what}: {log}");
            }
            // it runs, and hears nothing and gets nothing in
            _ => {
                assert!(st.success(), "{what}: {log}");
                assert!(log.contains("heard 0 ticks, sent 0 actions"), "{what}: {log}");
                assert!(log.contains("discovered 0 writer(s) of /lander_005/tick"), "{what}: {log}");
            }
        }
    }
    let o = echo_observer.wait_with_output().unwrap();
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "topic echo with the observer enclave: {}", String::from_utf8_lossy(&o.stderr));
    assert!(text.contains("child_frame_id: lander_005/base_link") && text.ends_with("---\n"), "{text}");
    let o = echo_open.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(1), "an open topic echo: {}", String::from_utf8_lossy(&o.stdout));
    assert!(String::from_utf8_lossy(&o.stderr).contains("is not published"), "{}", String::from_utf8_lossy(&o.stderr));
    // it stops at the world's shutdown tick
    let st = wait_with_limit(&mut observer, Duration::from_secs(30));
    let log = log_of("observer.log");
    assert!(st.success(), "observer: {log}");
    let heard: u64 = log.split("heard ").nth(1).and_then(|r| r.split(' ').next()).and_then(|n| n.parse().ok()).unwrap();
    assert!(heard > 0 && log.contains("sent 0 actions"), "the observer heard ticks: {log}");
    assert!(heard >= 500, "the observer heard much of the run: {log}");
    let st = wait_with_limit(&mut peer, Duration::from_secs(60));
    let peer_log = std::fs::read_to_string(tmp.path().join("peer.log")).unwrap();
    let p: serde_json::Value = serde_json::from_slice(&std::fs::read(&peer_json).unwrap()).unwrap();
    // it saw the open intruder's endpoints (they are not secured), and nothing of the swarm's
    let allowed = |t: &str| {
        ["rt/lander_005/action", "rt/lander_005/tick", "ros_discovery_info", "rt/parameter_events"].contains(&t)
    };
    for kind in ["dds_topics", "dds_reader_topics"] {
        let seen: Vec<&String> = p[kind].as_object().unwrap().keys().collect();
        assert!(
            seen.iter().all(|t| allowed(t)),
            "the Cyclone peer discovered swarm endpoints: {kind} {seen:?}\n{peer_log}"
        );
    }
    // it was listening while the swarm stepped: it saw the open intruder, who came then
    assert!(p["dds_topics"].get("rt/lander_005/action").is_some(), "the Cyclone peer missed the intruder: {p}");
    assert_eq!(st.code(), Some(3), "the Cyclone peer received no sample: {peer_log}");
    assert_eq!(p["clock_ns"], serde_json::json!([]), "{p}");
    assert_eq!(p["odom"], serde_json::json!([]), "{p}");

    let s = summary(&run);
    assert_eq!(s["lost"], serde_json::json!([]), "{s}");
    assert_eq!(s["rejected_total"], 0, "{s}");
    assert_eq!(s["rejected_impostor"], 0, "nothing got as far as the world's checks: {s}");
    // The world's DDS said it refused the Cyclone peer and the open intruder (unauthenticated)
    // and the forged permissions (checked once the identity is). The foreign certificate is
    // said only when the world answers its handshake request; when the world is the one that
    // asks (the larger GUID asks), the stranger's own DDS drops the handshake and the world
    // just never completes it.
    let world_log = std::fs::read_to_string(run.join("logs/world.log")).unwrap();
    let refused = s["security_refused"].as_u64().unwrap();
    assert!(refused >= 3, "{refused} refusals\n{world_log}");
    for said in ["incompatible Security, not matching", "Could not verify signature on remote permissions"] {
        assert!(world_log.contains(said), "{said:?} not in the world's log:\n{world_log}");
    }
    assert_eq!(world_log.matches("DDS Security refused a participant:").count() as u64, refused, "{world_log}");
    // no private key (the CAs', any node's) in the logs or the recording
    let mut secrets = vec![ks.join("private/identity_ca.key.pem"), ks.join("private/permissions_ca.key.pem")];
    for e in std::fs::read_dir(ks.join("enclaves/hopswarm")).unwrap() {
        secrets.push(e.unwrap().path().join("key.pem"));
    }
    let rec = std::fs::read(run.join("run.mcap")).unwrap();
    let mut logs_text = Vec::new();
    for f in std::fs::read_dir(run.join("logs")).unwrap() {
        logs_text.extend(std::fs::read(f.unwrap().path()).unwrap());
    }
    logs_text.extend(launcher_log.as_bytes());
    for key in &secrets {
        let pem = std::fs::read_to_string(key).unwrap();
        let body: String = pem.lines().filter(|l| !l.starts_with("-----")).collect();
        let needle = &body.as_bytes()[..32];
        for (what, hay) in [("recording", &rec), ("logs", &logs_text)] {
            assert!(!hay.windows(needle.len()).any(|w| w == needle), "{} in the {what}", key.display());
        }
    }

    // the same scenario in open mode records the same bytes
    let open: Output = launch(
        &scenario,
        domain_for("security_open_swarm"),
        &tmp.path().join("open"),
        &["--landers", LANDERS, "--steps", STEPS],
    );
    assert!(open.status.success(), "{}", String::from_utf8_lossy(&open.stderr));
    assert!(rec == std::fs::read(tmp.path().join("open/run.mcap")).unwrap(), "secure and open recordings differ");
}

#[test]
fn a_node_that_is_not_enrolled_is_refused_with_the_command_that_enrols_it() {
    let tmp = tempfile::tempdir().unwrap();
    let ks = tmp.path().join("keys");
    keys(&["init", ks.to_str().unwrap(), "--landers", "2"]);
    let scenario = root().join("scenarios/coverage.toml");
    // the launcher checks every enclave before it starts anything
    let out = launch(
        &scenario,
        domain_for("security_not_enrolled"),
        &tmp.path().join("run"),
        &["--landers", "3", "--keystore", ks.to_str().unwrap()],
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("lander_002 is not enrolled (identity_ca.cert.pem is missing; run hopswarm keys enrol"),
        "{err}"
    );
    assert!(err.contains("--lander 2)"), "{err}");
    // and so does a node started by hand
    let out = Command::new(bin("lander_node"))
        .args(["--scenario", scenario.to_str().unwrap(), "--id", "2", "--keystore", ks.to_str().unwrap()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("lander_002 is not enrolled") && err.contains("--lander 2`"), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    // an enrolment out of its validity is bad input too
    keys(&["enrol", ks.to_str().unwrap(), "--lander", "1", "--start", "2020-01-01", "--days", "30"]);
    let out = Command::new(bin("lander_node"))
        .args(["--scenario", scenario.to_str().unwrap(), "--id", "1", "--keystore", ks.to_str().unwrap()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("the enrolment of lander_001 is valid from 2020-01-01") && err.contains("not now"), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
}

/// Capture the UDP traffic of `domain` (its RTPS port range, 7400 + 250 d ...) while `run`
/// runs; the capture's bytes.
fn capture(domain: u16, dir: &Path, run: impl FnOnce()) -> Vec<u8> {
    let base = 7400 + 250 * u32::from(domain);
    let pcap = dir.join(format!("d{domain}.pcap"));
    /// Stops tcpdump also when an assertion fails on the way.
    struct Capture(Child);
    impl Drop for Capture {
        fn drop(&mut self) {
            let _ = Command::new("kill").arg("-INT").arg(self.0.id().to_string()).status();
            let _ = self.0.wait();
        }
    }
    let mut tcpdump = Command::new("tcpdump")
        .args(["-i", "any", "-U", "-s", "0", "-w"])
        .arg(&pcap)
        .arg(format!("udp portrange {}-{}", base, base + 249))
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("tcpdump (tests/run.sh installs it)");
    let err = tcpdump.stderr.take().unwrap();
    let tcpdump = Capture(tcpdump);
    // tcpdump says "listening on ..." once it captures
    let mut err = std::io::BufReader::new(err);
    let mut said = String::new();
    while !said.contains("listening") {
        let mut line = String::new();
        assert!(std::io::BufRead::read_line(&mut err, &mut line).unwrap() > 0, "tcpdump: {said}");
        said.push_str(&line);
    }
    run();
    std::thread::sleep(Duration::from_millis(500));
    drop(tcpdump);
    std::fs::read(&pcap).unwrap()
}

#[test]
fn the_samples_on_the_wire_are_encrypted() {
    // ros2-client's `ros_discovery_info` samples carry every node's namespace as a CDR string
    // ("/lander_000" and its NUL): plain on the wire in open mode, not in secure mode.
    let tmp = tempfile::tempdir().unwrap();
    let ks = tmp.path().join("keys");
    keys(&["init", ks.to_str().unwrap(), "--landers", "3"]);
    let scenario = root().join("scenarios/coverage.toml");
    let swarm = |domain: u16, name: &str, extra: &[&str]| {
        let mut args = vec!["--landers", "3", "--steps", "300", "--no-record"];
        args.extend_from_slice(extra);
        let out = launch(&scenario, domain, &tmp.path().join(name), &args);
        assert!(out.status.success(), "{name}: {}", String::from_utf8_lossy(&out.stderr));
    };
    let count = |hay: &[u8], needle: &[u8]| hay.windows(needle.len()).filter(|w| *w == needle).count();
    let (open_d, secure_d) = (domain_for("security_wire_open"), domain_for("security_wire_secure"));
    let open = capture(open_d, tmp.path(), || swarm(open_d, "open", &[]));
    let secure = capture(secure_d, tmp.path(), || swarm(secure_d, "secure", &["--keystore", ks.to_str().unwrap()]));
    assert!(count(&open, b"/lander_000\0") > 0, "the open capture holds the plain sample ({} bytes)", open.len());
    assert!(secure.len() > open.len() / 2, "the secure run was captured ({} bytes)", secure.len());
    assert_eq!(count(&secure, b"/lander_000\0"), 0, "a plain sample in the secure capture");
    assert_eq!(count(&secure, b"/mothership\0"), 0, "a plain sample in the secure capture");
}
