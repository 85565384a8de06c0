//! A rigid-body evaluation whose survivors stay split is cut short and scores zero
//! (`hopswarm_design::FRAGMENTED_S_TO_CUT`); one that stays connected, and any reference, runs
//! to the end with the uncut run's measurement, bit for bit.

use hopswarm_design::{cut_steps, job_scenario, run_job, Design, Job, Kills, Measurement};

#[test]
fn a_rigid_evaluation_whose_survivors_stay_split_is_cut_and_scores_zero_and_only_that_one() {
    let steps = 7000;
    let (base, source) = hopswarm_tests::castalia_search_base(steps);
    let kills = Kills { fraction: 0.1, step: 20 };
    let limit = cut_steps(&base).expect("a rigid-body base is cut");
    let world = |s: &hopswarm_scenario::Scenario| source.world(s, "castalia.toml");
    let run = |d: &Design, whole: bool| -> Measurement {
        run_job(&base, kills, &Job { design: *d, seed: 1001, whole }, &world).unwrap()
    };
    // two landers deployed out of radio range, with no spring to bring them together: split from
    // the start (10 % of 2 rounds to no kill); counted from the state after the kills would be
    // counted lost, step 20 + 3
    let apart = Design { landers: 2, degree: 0, c_cov: 1.0, c_com: 0.05 };
    assert_eq!(job_scenario(&base, kills, &Job { design: apart, seed: 1001, whole: false }).unwrap().landers, 2);
    // the human design: one group to the end
    let human = Design { landers: 40, degree: 3, c_cov: 1.0, c_com: 0.05 };
    let (split, whole_split, kept, whole_kept) = std::thread::scope(|t| {
        let a = t.spawn(|| (run(&apart, false), run(&apart, true)));
        let (kept, whole_kept) = (run(&human, false), run(&human, true));
        let (split, whole_split) = a.join().unwrap();
        (split, whole_split, kept, whole_kept)
    });
    println!("{apart}: {split:?}\n  whole: {whole_split:?}\n{human}: {kept:?}");
    let counted_from = kills.step + u64::from(base.lockstep.lost_after_missed);
    assert!(
        split.cut_short && split.steps_run == counted_from + limit - 1,
        "{apart}: cut at the {limit}th split state from step {counted_from}: {split:?}"
    );
    assert!(whole_split.components > 1 && !whole_split.cut_short && whole_split.steps_run == steps, "{whole_split:?}");
    assert!(!kept.cut_short && kept.components == 1 && kept.steps_run == steps, "{human}: {kept:?}");
    assert_eq!(kept, whole_kept, "a connected swarm's measurement is the uncut run's");
    // a design cut short scores zero on every objective, under either set; uncut it scores its area
    let r = hopswarm_design::Reference::from(&kept, hopswarm_design::EnergyMeasure::Swarm);
    for set in hopswarm_design::ObjectiveSet::ALL {
        let f = hopswarm_design::Fitness::of(&split, &r, 3.0, set);
        assert_eq!(f.as_array(), [0.0; 4], "{set:?}");
        assert!(hopswarm_design::Fitness::of(&whole_split, &r, 3.0, set).area > 0.0, "{set:?}");
    }
}
