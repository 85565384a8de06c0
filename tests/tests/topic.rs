//! `hopswarm topic list | info | echo | hz` during a distributed run, and its YAML checked
//! against PyYAML, the emitter `ros2 topic echo` prints with (`tests/python/check_echo_yaml.py`),
//! on every topic of a planar and a rigid-body recording. (The secure swarm's observer enclave
//! is exercised in `security.rs`.)

use hopswarm_tests::{bin, domain_for, root, spawn_launcher, venv_python, wait_for_event};
use std::process::{Command, Output, Stdio};
use std::time::Duration;

fn topic(domain: u16, args: &[&str]) -> Output {
    Command::new(bin("hopswarm")).arg("topic").args(args).args(["--domain", &domain.to_string()]).output().unwrap()
}

/// The launcher, stopped (SIGTERM) when the test ends, also when it fails.
struct Swarm(std::process::Child);

impl Drop for Swarm {
    fn drop(&mut self) {
        if matches!(self.0.try_wait(), Ok(None)) {
            let _ = Command::new("kill").args(["-TERM", &self.0.id().to_string()]).status();
            let _ = self.0.wait();
        }
    }
}

/// The output of a successful run, which says nothing on stderr (no WARN or ERROR line).
fn stdout(o: &Output) -> String {
    assert!(o.status.success() && o.stderr.is_empty(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

#[test]
fn list_info_echo_and_hz_work_during_a_run() {
    let tmp = tempfile::tempdir().unwrap();
    let domain = domain_for("topic_during_a_run");
    let scenario = root().join("scenarios/coverage.toml");
    let mut launcher = Swarm(spawn_launcher(&scenario, domain, tmp.path(), &["--landers", "6", "--steps", "100000"]));
    let run = tmp.path().join("run");
    wait_for_event(&run, "stepping", &[], Duration::from_secs(60));

    let list = stdout(&topic(domain, &["list", "-t"]));
    for want in
        ["/clock [rosgraph_msgs/msg/Clock]", "/lander_003/odom [nav_msgs/msg/Odometry]", "/tf [tf2_msgs/msg/TFMessage]"]
    {
        assert!(list.lines().any(|l| l == want), "topic list -t lacks {want:?}:\n{list}");
    }
    let info = stdout(&topic(domain, &["info", "/clock"]));
    assert!(info.starts_with("Type: rosgraph_msgs/msg/Clock\nPublisher count: 1\n"), "{info}");

    let echo = stdout(&topic(domain, &["echo", "/lander_003/odom", "--once"]));
    assert!(echo.starts_with("header:\n  stamp:\n    sec: "), "{echo}");
    assert!(echo.contains("\n  frame_id: map\nchild_frame_id: lander_003/base_link\n"), "{echo}");
    assert!(echo.ends_with("---\n") && echo.matches("---\n").count() == 1, "one message: {echo}");
    let position = stdout(&topic(domain, &["echo", "/lander_003/odom", "--once", "--field", "pose.pose.position"]));
    let keys: Vec<&str> = position.lines().map(|l| l.split(':').next().unwrap()).collect();
    assert_eq!(keys, ["x", "y", "z", "---"], "{position}");
    let x = stdout(&topic(domain, &["echo", "/lander_003/odom", "--once", "--field", "pose.pose.position.x"]));
    assert!(x.lines().next().unwrap().parse::<f64>().is_ok_and(f64::is_finite), "{x}");
    let bad = topic(domain, &["echo", "/lander_003/odom", "--once", "--field", "pose.nope"]);
    assert_eq!(bad.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("Invalid field 'pose.nope'"));
    // bad input, named in one line, exit 2
    for (args, says) in [
        (&["echo", "/clock", "--field", "."][..], "Invalid field value '.'"),
        (&["echo", "/clock", "no_pkg/msg/Nothing"], "no_pkg/msg/Nothing is not a message type hopswarm knows"),
    ] {
        let o = topic(domain, args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.code() == Some(2) && err.contains(says) && err.lines().count() == 1, "{args:?}: {err}");
    }
    // `pkg/Type` names a type as `pkg/msg/Type` does
    let typed = stdout(&topic(domain, &["echo", "/clock", "rosgraph_msgs/Clock", "--once"]));
    assert!(typed.starts_with("clock:\n  sec: "), "{typed}");

    // hz until Ctrl-C, as ros2 topic hz: interrupted once it has said two rates
    let mut hz = Command::new(bin("hopswarm"))
        .args(["topic", "hz", "/clock", "--domain", &domain.to_string()])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut said = String::new();
    let reader = std::io::BufReader::new(hz.stdout.take().unwrap());
    let t0 = std::time::Instant::now();
    for line in std::io::BufRead::lines(reader) {
        let line = line.unwrap();
        said.push_str(&line);
        said.push('\n');
        if said.matches("average rate: ").count() == 2 {
            break;
        }
        assert!(t0.elapsed() < Duration::from_secs(60), "no rate in 60 s: {said}");
    }
    let _ = Command::new("kill").args(["-INT", &hz.id().to_string()]).status();
    let end = hz.wait_with_output().unwrap();
    assert!(end.status.success(), "hz ends normally on Ctrl-C: {}", String::from_utf8_lossy(&end.stderr));
    let hz = said;
    let rates: Vec<f64> =
        hz.lines().filter_map(|l| l.strip_prefix("average rate: ")).map(|r| r.parse().unwrap()).collect();
    assert!(!rates.is_empty() && rates.iter().all(|r| *r > 10.0), "{hz}");
    assert!(hz.contains("\tmin: ") && hz.contains("s std dev: ") && hz.contains("s window: "), "{hz}");

    let _ = Command::new("kill").args(["-TERM", &launcher.0.id().to_string()]).status();
    let st = launcher.0.wait().unwrap();
    assert_eq!(st.code(), Some(130), "the launcher stops on SIGTERM");
    // nothing is published on another domain
    let none = topic(domain_for("topic_empty_domain"), &["echo", "/clock", "--once", "--spin-time", "2"]);
    assert_eq!(none.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&none.stderr).contains("topic /clock is not published on domain"));
}

/// `tests/python/check_echo_yaml.py ARGS...` passes (`what` names the check in a failure).
fn check_echo_yaml(what: &str, args: &[&std::ffi::OsStr]) {
    let check =
        Command::new(venv_python()).arg(root().join("tests/python/check_echo_yaml.py")).args(args).output().unwrap();
    assert!(
        check.status.success(),
        "{what}: {}{}",
        String::from_utf8_lossy(&check.stdout),
        String::from_utf8_lossy(&check.stderr)
    );
}

#[test]
fn echo_prints_what_pyyaml_prints_for_every_recorded_topic() {
    // first the scalars: 3000 random strings and floats besides the tricky ones
    check_echo_yaml("scalars", &["scalars".as_ref(), bin("hopswarm_yaml").as_os_str()]);
    let tmp = tempfile::tempdir().unwrap();
    for rec in ["coverage-format1.mcap", "hop-format1.mcap"] {
        let mcap = root().join("tests/data/recordings").join(rec);
        let out = Command::new(bin("hopswarm_yaml")).arg(&mcap).arg("3").output().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let jsonl = tmp.path().join(format!("{rec}.jsonl"));
        std::fs::write(&jsonl, &out.stdout).unwrap();
        check_echo_yaml(rec, &[mcap.as_os_str(), jsonl.as_os_str()]);
    }
}
