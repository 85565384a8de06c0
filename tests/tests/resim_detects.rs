//! `hopswarm resim` compares every message a run recorded, byte for byte: in a planar and a
//! rigid-body recording (`tests/data/recordings`), one value of one message of each topic is
//! moved by the smallest step there is (a floating-point number by one unit in the last place,
//! an integer by one), and resim must fail (exit 1) naming the topic, the step and the field.
//! The impact's topics are checked the same way in `impact.rs`, on its run.

use hopswarm_tests::{check_resim_detects, root, topic_counts};

#[test]
fn a_one_value_change_in_any_recorded_topic_is_found_and_named() {
    let tmp = tempfile::tempdir().unwrap();
    for f in ["coverage-format1.mcap", "hop-format1.mcap"] {
        let src = root().join("tests/data/recordings").join(f);
        let counts = topic_counts(&src);
        assert!(counts.len() >= 14, "{f}: {counts:?}");
        for (topic, n) in &counts {
            check_resim_detects(&src, tmp.path(), topic, (*n as usize - 1).min(2));
        }
    }
}
