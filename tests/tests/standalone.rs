//! The repository stands on its own: nothing it tracks refers to a folder beside it, the data it
//! ships is the data its README describes, and every shipped scenario runs from a copy of the
//! tracked files in a directory with nothing beside it (with the binaries already built: no
//! second build).

use hopswarm_tests::{bin, bin_dir, cache_dir, copy_tracked, few_steps, root, tracked};
use sha2::{Digest, Sha256};
use std::path::PathBuf;
use std::process::Command;

#[test]
fn no_tracked_file_refers_to_a_folder_beside_the_repository() {
    // spelled in two halves so that this file does not match itself
    let needle = ["../", "shared"].concat();
    let mut hits = Vec::new();
    for f in tracked() {
        let Ok(text) = std::fs::read(root().join(&f)) else { continue };
        let text = String::from_utf8_lossy(&text);
        for (i, line) in text.lines().enumerate() {
            if line.contains(&needle) {
                hits.push(format!("{f}:{}: {}", i + 1, line.trim()));
            }
        }
    }
    assert!(
        hits.is_empty(),
        "tracked files refer to {needle}, which is not part of the repository:\n{}",
        hits.join("\n")
    );
}

/// `data/castalia/README.md`: the SHA-256, the counts and the closed-manifold property of the
/// shape model it documents.
#[test]
fn the_castalia_model_is_the_one_its_readme_documents() {
    let obj = std::fs::read(root().join("data/castalia/castalia.obj")).unwrap();
    let digest: String = Sha256::digest(&obj).iter().map(|b| format!("{b:02x}")).collect();
    let readme = std::fs::read_to_string(root().join("data/castalia/README.md")).unwrap();
    assert!(readme.contains(&digest), "castalia.obj's SHA-256 {digest} is not the one data/castalia/README.md gives");
    assert_eq!(digest, "6b4d376e291e2e2a1b772a05134b2c68c2751c99136e53c257afede45eab6039");
    let text = String::from_utf8(obj).unwrap();
    let vertices = text.lines().filter(|l| l.starts_with("v ")).count();
    let faces: Vec<[usize; 3]> = text
        .lines()
        .filter_map(|l| l.strip_prefix("f "))
        .map(|f| {
            let v: Vec<usize> = f.split_whitespace().map(|i| i.parse().unwrap()).collect();
            [v[0], v[1], v[2]]
        })
        .collect();
    assert_eq!((vertices, faces.len()), (2048, 4092), "data/castalia/README.md: 2048 vertices, 4092 faces");
    // closed and consistently oriented: every directed edge meets its reverse exactly once
    let mut edges = std::collections::BTreeMap::new();
    for f in &faces {
        for k in 0..3 {
            *edges.entry((f[k], f[(k + 1) % 3])).or_insert(0u32) += 1;
        }
    }
    assert_eq!(edges.len(), 3 * faces.len(), "a directed edge appears twice");
    assert!(edges.keys().all(|(a, b)| edges.get(&(*b, *a)) == Some(&1)), "an edge has no reverse");
    assert_eq!(edges.len() / 2, 6138, "data/castalia/README.md: 6138 edges");
}

#[test]
fn every_shipped_scenario_runs_from_a_copy_with_nothing_beside_it() {
    let tmp = tempfile::tempdir().unwrap();
    let copy = copy_tracked(tmp.path());
    let mut scenarios: Vec<PathBuf> = std::fs::read_dir(copy.join("scenarios"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    scenarios.sort();
    assert!(scenarios.len() >= 6, "{scenarios:?}");
    for s in &scenarios {
        let steps = few_steps(s);
        let out = Command::new(bin("hopswarm"))
            .arg("sim")
            .arg(s)
            .args(["--steps", &steps.to_string()])
            .current_dir(&copy)
            .env("HOPSWARM_CACHE_DIR", cache_dir())
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "hopswarm sim {} in a copy with nothing beside it: {}",
            s.display(),
            String::from_utf8_lossy(&out.stderr)
        );
    }
    // the launcher of the copy, with the binaries already built
    let run = tmp.path().join("run");
    let out = Command::new(copy.join("launch_scripts/swarm.sh"))
        .arg(copy.join("scenarios/coverage.toml"))
        .args(["--landers", "4", "--steps", "5", "--no-build", "--no-record", "--domain"])
        .arg(hopswarm_tests::domain_for("standalone_copy").to_string())
        .arg("--run-dir")
        .arg(&run)
        .env("CARGO_TARGET_DIR", bin_dir().parent().unwrap())
        .output()
        .unwrap();
    assert!(out.status.success(), "swarm.sh from the copy: {}", String::from_utf8_lossy(&out.stderr));
    assert!(run.join("summary.json").exists());
}
