//! Independent check of the wire format: every sample is decoded by Python's
//! `rosbags` (and `mcap_ros2`) from our schema text and compared with the
//! values serde_json wrote, and our standard .msg texts are compared with
//! rosbags' built-in ROS 2 Jazzy type store.
//!
//! Needs the repository's Python venv: run `tests/python/setup_venv.sh` first.

use std::path::{Path, PathBuf};
use std::process::Command;

#[path = "../examples/dump_samples.rs"]
mod dump_samples;

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("msgs/ has a parent").to_path_buf()
}

#[test]
fn python_decodes_every_sample() {
    let root = repo_root();
    let python = root.join(".venv/bin/python");
    assert!(
        python.exists(),
        "{} is missing: run tests/python/setup_venv.sh (from the repository root) \
         to create the Python venv this test needs",
        python.display()
    );
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("hopswarm-msgs-cdr-samples");
    let _ = std::fs::remove_dir_all(&dir);
    let count = dump_samples::dump(&dir).expect("dump samples");
    assert!(count >= 35, "only {count} samples");

    let output =
        Command::new(&python).arg(root.join("tests/python/check_cdr.py")).arg(&dir).output().expect("run check_cdr.py");
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "check_cdr.py failed ({}):\n{stdout}\n{stderr}", output.status);
    assert!(
        stdout.contains(&format!("checked {count} samples")),
        "check_cdr.py did not check every sample:\n{stdout}\n{stderr}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
