//! Recordings of each released format (`tests/data/recordings/`: format 1 made by the code of
//! 2026-12-20, format 2 by that of 2026-12-21) still read with today's `hopswarm info`, `resim`
//! and `replay`, each re-simulated in its own format's layout; a recording that says it is
//! of a newer format is refused by each of them with one line naming the version (exit 2);
//! an unversioned recording (format 0, before the key existed) still reads.

use hopswarm_tests::{bin, domain_for, rewrite_mcap_with, root};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// (file, format)
fn fixtures() -> Vec<(PathBuf, u32)> {
    [("coverage-format1.mcap", 1), ("hop-format1.mcap", 1), ("coverage-format2.mcap", 2), ("hop-format2.mcap", 2)]
        .iter()
        .map(|(f, v)| (root().join("tests/data/recordings").join(f), *v))
        .collect()
}

fn hopswarm(args: &[&str], file: &Path) -> Output {
    Command::new(bin("hopswarm")).args(args).arg(file).output().unwrap()
}

fn text(o: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

#[test]
fn recordings_of_every_format_still_read_with_info_resim_and_replay() {
    for (i, (f, format)) in fixtures().iter().enumerate() {
        let info = hopswarm(&["info"], f);
        assert!(info.status.success(), "info {}: {}", f.display(), text(&info));
        let t = text(&info);
        assert!(t.contains(&format!("(recording format {format})")) && t.contains("Steps:             30"), "{t}");
        // the model has not changed since these were made: re-simulated bit for bit
        let resim = hopswarm(&["resim"], f);
        assert!(resim.status.success() && text(&resim).contains("identical, bit for bit"), "{}", text(&resim));
        let domain = (domain_for("recording_format_replay") + i as u16).to_string();
        let replay = hopswarm(&["replay", "--rate", "1000", "--delay", "0", "--domain", &domain], f);
        assert!(replay.status.success(), "replay {}: {}", f.display(), text(&replay));
        assert!(text(&replay).contains("replayed"), "{}", text(&replay));
    }
}

#[test]
fn a_newer_format_is_refused_by_name_and_an_unversioned_one_reads() {
    let tmp = tempfile::tempdir().unwrap();
    let src = &fixtures()[0].0;
    let newer = tmp.path().join("newer.mcap");
    rewrite_mcap_with(src, &newer, |m| drop(m.insert("format_version".into(), "99".into())), |_, _, _| {});
    for verb in [&["info"][..], &["resim"], &["replay", "--delay", "0", "--domain", "231"]] {
        let o = hopswarm(verb, &newer);
        assert_eq!(o.status.code(), Some(2), "{verb:?}: {}", text(&o));
        let t = text(&o);
        assert!(t.contains("recording format version \"99\"") && t.contains("formats 0..=2"), "{verb:?}: {t}");
        assert_eq!(t.trim().lines().count(), 1, "one line: {t}");
    }
    let unversioned = tmp.path().join("unversioned.mcap");
    rewrite_mcap_with(src, &unversioned, |m| drop(m.remove("format_version")), |_, _, _| {});
    let info = hopswarm(&["info"], &unversioned);
    assert!(info.status.success() && text(&info).contains("(recording format 0)"), "{}", text(&info));
    let resim = hopswarm(&["resim"], &unversioned);
    assert!(resim.status.success(), "{}", text(&resim));
}
