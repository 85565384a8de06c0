//! A rigid-body evaluation whose survivors stay split is cut short and counted failed
//! (`hopswarm_design::FRAGMENTED_S_TO_CUT`); one that stays connected runs to the end, and its
//! measurement is the uncut run's, bit for bit.

use hopswarm_design::{job_scenario, measure, measure_cut, Design, Job, Kills, Measurement, FRAGMENTED_S_TO_CUT};

#[test]
fn a_rigid_evaluation_whose_survivors_stay_split_is_cut_and_failed_and_only_that_one() {
    let steps = 4000;
    let (base, source) = hopswarm_tests::castalia_search_base(steps);
    let kills = Kills { fraction: 0.1, step: 20 };
    let limit = (FRAGMENTED_S_TO_CUT / base.dynamics.dt_s).ceil() as u64;
    let run = |d: &Design, cut: bool| -> Measurement {
        let s = job_scenario(&base, kills, &Job { design: *d, seed: 1001 }).unwrap();
        let w = source.world(&s, "castalia.toml").unwrap();
        if cut { measure(w) } else { measure_cut(w, None) }.unwrap()
    };
    // two landers deployed out of radio range, with no spring to bring them together: split
    // from the start (kills counted at step 24), cut 3000 steps later
    let apart = Design { landers: 2, degree: 0, c_cov: 1.0, c_com: 0.05 };
    // the human design: one group to the end
    let human = Design { landers: 40, degree: 3, c_cov: 1.0, c_com: 0.05 };
    let (split, whole_split, kept, whole_kept) = std::thread::scope(|t| {
        let a = t.spawn(|| (run(&apart, true), run(&apart, false)));
        let (kept, whole_kept) = (run(&human, true), run(&human, false));
        let (split, whole_split) = a.join().unwrap();
        (split, whole_split, kept, whole_kept)
    });
    println!("{apart}: {split:?}\n  uncut: {whole_split:?}\n{human}: {kept:?}");
    let counted = kills.step + u64::from(base.lockstep.lost_after_missed) + 1;
    assert!(split.failed && split.steps_run == counted + limit, "{apart}: {split:?}");
    assert!(whole_split.components > 1 && !whole_split.failed && whole_split.steps_run == steps, "{whole_split:?}");
    assert!(!kept.failed && kept.components == 1 && kept.steps_run == steps, "{human}: {kept:?}");
    assert_eq!(kept, whole_kept, "a connected swarm's measurement is the uncut run's");
    // a failed design scores zero on every objective, under either set
    let r = hopswarm_design::Reference::from(&kept, hopswarm_design::EnergyMeasure::Swarm);
    for set in hopswarm_design::ObjectiveSet::ALL {
        let f = hopswarm_design::Fitness::of(&split, &r, 3.0, set);
        assert_eq!(f.as_array(), [0.0; 4], "{set:?}");
        assert!(hopswarm_design::Fitness::of(&whole_split, &r, 3.0, set).area > 0.0, "{set:?}: uncut scores its area");
    }
}
