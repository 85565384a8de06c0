use crate::follower::*;
use crate::*;
use std::time::Duration;

/// The scenario defaults: 2 s step timeout, lost after 3 missed steps, 120 s discovery, 30 s idle.
fn config(steps: u64, rejoins: bool) -> FollowerConfig {
    FollowerConfig::new(2000, 3, 120, 30, steps, rejoins)
}

fn polls(f: &mut Follower, n: usize, known: impl Fn(usize) -> bool) -> Vec<(usize, Idle)> {
    (1..=n).map(|p| (p, f.idle(|| known(p)))).filter(|(_, i)| *i != Idle::Wait).collect()
}

#[test]
fn the_timing_comes_from_the_scenario() {
    let c = config(100, true);
    assert_eq!(c.first_wait, Duration::from_secs(150));
    assert_eq!(c.idle, Duration::from_secs(30));
    assert_eq!(c.lost_wait, Duration::from_secs(7));
    assert_eq!(c.last_step, 99);
}

#[test]
fn a_join_request_goes_out_once_the_world_is_known_then_every_5_s() {
    let mut f = Follower::new(config(100, true));
    assert!(!f.start(|| false), "not before the world is known");
    // known at the third poll (1.5 s), then every 10 polls (5 s)
    let asked = polls(&mut f, 30, |p| p >= 3);
    assert_eq!(asked, vec![(3, Idle::AskToJoin), (13, Idle::AskToJoin), (23, Idle::AskToJoin)]);
    assert_eq!(f.first_wait_so_far(), Duration::from_secs(15));
}

#[test]
fn the_discovery_database_is_read_only_when_a_request_is_due() {
    let mut f = Follower::new(config(100, true));
    assert!(f.start(|| true));
    let mut asked = 0;
    for _ in 0..9 {
        assert_eq!(
            f.idle(|| {
                asked += 1;
                true
            }),
            Idle::Wait
        );
    }
    assert_eq!(asked, 0, "no request is due within 5 s of the last");
    assert_eq!(f.idle(|| true), Idle::AskToJoin);
}

#[test]
fn a_follower_never_ticked_gives_up_after_the_first_wait() {
    let mut f = Follower::new(config(100, true));
    let n = (150_000 / 500) as usize;
    let seen = polls(&mut f, n + 1, |_| false);
    assert_eq!(seen, vec![(n + 1, Idle::GiveUp(NoTick { waited: Duration::from_secs(150), last_step: None }))]);
    assert_eq!(
        NoTick { waited: Duration::from_secs(150), last_step: None }.to_string(),
        "no tick from the world for 150 s (last step None)"
    );
}

#[test]
fn ticks_are_answered_once_in_order_and_the_first_is_named() {
    let mut f = Follower::new(config(100, true));
    assert_eq!(f.tick(0, false), Tick::Answer { first: true, restart_after: None });
    f.answered(0);
    assert_eq!(f.tick(0, false), Tick::Repeat);
    assert_eq!(f.tick(1, false), Tick::Answer { first: false, restart_after: None });
    f.answered(1);
    assert_eq!(f.tick(4, false), Tick::Answer { first: false, restart_after: None }, "3 missed steps: not yet lost");
    assert_eq!(f.tick(2, true), Tick::Shutdown, "a shutdown tick ends the run whatever its step");
    assert_eq!(f.last_step(), Some(1));
}

#[test]
fn a_lander_taken_back_after_being_counted_lost_restarts() {
    let mut f = Follower::new(config(100, true));
    f.answered(10);
    assert_eq!(f.tick(14, false), Tick::Answer { first: false, restart_after: Some(10) });
    // the mothership is never counted lost: it just answers
    let mut m = Follower::new(config(100, false));
    m.answered(10);
    assert_eq!(m.tick(14, false), Tick::Answer { first: false, restart_after: None });
}

#[test]
fn a_silent_lander_asks_to_rejoin_after_the_lost_wait_and_gives_up_when_idle() {
    let mut f = Follower::new(config(100, true));
    f.answered(10);
    let seen = polls(&mut f, 60, |_| true);
    // 7 s of silence (14 polls) then a request every poll, the first one named; 30 s: give up
    assert_eq!(seen[0], (14, Idle::AskToRejoin { first: true, silent: Duration::from_secs(7), last_step: 10 }));
    assert_eq!(seen[1], (15, Idle::AskToRejoin { first: false, silent: Duration::from_millis(7500), last_step: 10 }));
    assert_eq!(seen.len(), 47, "polls 14 to 60: {seen:?}");
    assert!(seen[..46].iter().all(|(_, i)| matches!(i, Idle::AskToRejoin { first: false, .. }) || i == &seen[0].1));
    assert_eq!(seen[46], (60, Idle::GiveUp(NoTick { waited: Duration::from_secs(30), last_step: Some(10) })));
    // a tick ends the silence
    let mut f = Follower::new(config(100, true));
    f.answered(10);
    polls(&mut f, 13, |_| true);
    f.heard();
    assert!(polls(&mut f, 13, |_| true).is_empty());
}

#[test]
fn an_unreadable_sample_ends_the_mothership_s_silence_but_not_a_lander_s() {
    for (rejoins, asks) in [(true, true), (false, false)] {
        let mut f = Follower::new(config(100, rejoins));
        f.answered(10);
        polls(&mut f, 13, |_| true);
        f.unreadable();
        let asked = polls(&mut f, 1, |_| true).iter().any(|(_, i)| matches!(i, Idle::AskToRejoin { .. }));
        assert_eq!(asked, asks, "rejoins {rejoins}");
    }
    // the mothership's idle wait restarts at an unreadable sample
    let mut m = Follower::new(config(100, false));
    m.answered(10);
    polls(&mut m, 59, |_| true);
    m.unreadable();
    assert!(polls(&mut m, 59, |_| true).is_empty());
}

#[test]
fn the_mothership_never_asks_to_rejoin_and_gives_up_when_idle() {
    let mut m = Follower::new(config(100, false));
    m.answered(10);
    assert_eq!(
        polls(&mut m, 60, |_| true),
        vec![(60, Idle::GiveUp(NoTick { waited: Duration::from_secs(30), last_step: Some(10) }))]
    );
}

#[test]
fn after_the_last_step_a_lost_shutdown_tick_ends_the_run_after_the_lost_wait() {
    for rejoins in [true, false] {
        let mut f = Follower::new(config(100, rejoins));
        f.answered(99);
        assert_eq!(polls(&mut f, 20, |_| true)[0], (14, Idle::Done), "rejoins {rejoins}");
    }
    // with an idle timeout shorter than the lost wait, the idle timeout decides
    let mut f = Follower::new(FollowerConfig::new(2000, 3, 120, 2, 100, true));
    f.answered(99);
    assert_eq!(polls(&mut f, 4, |_| true), vec![(4, Idle::Done)], "2 s idle: done at the fourth poll");
}

// ---- the world's barrier ----

type B = Barrier<u32, &'static str>;

/// Landers 0..n joined by writers 100 + id, the mothership too, stepping at `step`.
fn stepping(n: usize, step: u64) -> B {
    let mut b = B::new(n, 3);
    for id in 0..n as LanderId {
        assert_eq!(b.join(id, 100 + u32::from(id), false), Some(Join::Ready));
    }
    b.mothership_join();
    let expected: Vec<LanderId> = (0..n as LanderId).collect();
    b.begin_step(step, &expected);
    b
}

#[test]
fn before_stepping_the_first_writer_to_ask_owns_the_lander() {
    let mut b = B::new(3, 3);
    assert!(!b.is_ready(0) && !b.mothership_ready());
    assert_eq!(b.join(0, 7, false), Some(Join::Ready));
    assert_eq!(b.join(0, 7, false), Some(Join::Ready), "repeats are harmless");
    assert_eq!(b.join(0, 8, false), Some(Join::Refused { report: false }), "named when it answers");
    assert_eq!(b.join(9, 7, false), None, "beyond the swarm");
    b.mothership_join();
    assert!(b.is_ready(0) && !b.is_ready(1) && b.mothership_ready());
    assert_eq!(b.counters().rejected_impostor, 1);
    // the impostor's answers are refused once stepping, and it is named once
    b.begin_step(0, &[0]);
    assert_eq!(b.answer(0, 8, 0, 0, Ok("x")), Answer::Impostor { report: true });
    assert_eq!(b.answer(0, 8, 0, 0, Ok("x")), Answer::Impostor { report: false });
    assert_eq!(b.answer(0, 7, 0, 0, Ok("mine")), Answer::Accepted);
    assert_eq!(b.answers()[0], Some("mine"));
    assert_eq!(b.counters().rejected_impostor, 3);
}

#[test]
fn a_step_waits_for_every_expected_lander_and_the_mothership() {
    let mut b = stepping(3, 5);
    assert!(b.waiting());
    assert_eq!(b.answer(2, 102, 5, 2, Ok("c")), Answer::Accepted);
    assert_eq!(b.answer(0, 100, 5, 0, Ok("a")), Answer::Accepted);
    assert!(b.waiting());
    assert_eq!(b.answer(1, 101, 5, 1, Ok("b")), Answer::Accepted);
    assert!(b.waiting(), "the mothership is waited for");
    b.mothership_answer();
    assert!(!b.waiting());
    // by id, whatever the arrival order
    assert_eq!(b.answers(), &[Some("a"), Some("b"), Some("c")]);
    // the next step starts empty
    b.begin_step(6, &[0, 1, 2]);
    assert_eq!(b.answers(), &[None, None, None]);
    assert!(b.waiting());
}

#[test]
fn a_second_answer_is_a_duplicate_and_a_late_one_is_counted() {
    let mut b = stepping(2, 5);
    assert_eq!(b.answer(0, 100, 5, 0, Ok("a")), Answer::Accepted);
    assert_eq!(b.answer(0, 100, 5, 0, Ok("again")), Answer::Duplicate);
    assert_eq!(b.answers()[0], Some("a"), "the first answer stands");
    assert_eq!(b.answer(1, 101, 4, 1, Err(Reject::WrongStep)), Answer::Late);
    assert!(b.waiting(), "a late answer is no answer to this step");
    let c = b.counters();
    assert_eq!((c.duplicate_answers, c.rejected_wrong_step, c.rejected_total()), (1, 1, 1));
}

#[test]
fn a_refused_answer_closes_the_wait_unless_it_names_another_lander_or_is_not_expected() {
    let mut b = stepping(4, 5);
    b.mothership_answer();
    let r = b.answer(0, 100, 5, 0, Err(Reject::NonFinite));
    assert_eq!(r, Answer::Rejected { reason: Reject::NonFinite, first_non_finite: true });
    let r = b.answer(1, 101, 5, 1, Err(Reject::NonFinite));
    assert_eq!(r, Answer::Rejected { reason: Reject::NonFinite, first_non_finite: false }, "named once per run");
    assert_eq!(
        b.answer(2, 102, 5, 2, Err(Reject::OutOfRange)).clone(),
        Answer::Rejected { reason: Reject::OutOfRange, first_non_finite: false }
    );
    assert!(b.waiting(), "lander 3 has not answered");
    // an answer naming lander 0 on lander 3's topic, and a future step's: lander 3 still waited for
    b.answer(3, 103, 5, 0, Err(Reject::WrongLander));
    b.answer(3, 103, 6, 3, Err(Reject::WrongStep));
    assert!(b.waiting());
    b.answer(3, 103, 5, 3, Err(Reject::NotExpected));
    assert!(b.waiting(), "not expected: no answer closes a wait it is not part of");
    assert_eq!(b.answer(3, 103, 5, 3, Ok("d")), Answer::Accepted);
    assert!(!b.waiting());
    assert_eq!(b.answers(), &[None, None, None, Some("d")], "refused answers are not taken");
    let c = b.counters();
    assert_eq!(
        (
            c.rejected_non_finite,
            c.rejected_out_of_range,
            c.rejected_wrong_lander,
            c.rejected_wrong_step,
            c.rejected_not_expected
        ),
        (2, 1, 1, 1, 1)
    );
    b.unreadable();
    assert_eq!(b.counters().rejected_malformed, 1);
    assert_eq!(b.counters().rejected_total(), 7);
}

#[test]
fn a_lost_lander_that_asks_again_is_taken_back_at_the_end_of_the_step_by_its_new_process() {
    let mut b = stepping(3, 20);
    // lander 1 was counted lost; its restarted process (writer 201) asks to join
    assert_eq!(b.join(1, 201, true), Some(Join::Queued));
    assert_eq!(b.join(1, 202, true), Some(Join::Queued), "the first request stands");
    // the lander 2 process itself asks after a silence; another process asks as lander 0
    assert_eq!(b.join(2, 102, false), Some(Join::StillRunning));
    assert_eq!(b.join(0, 300, false), Some(Join::Refused { report: true }));
    assert_eq!(b.join(0, 300, false), Some(Join::Refused { report: false }));
    b.end_step(1);
    let rejoins = b.take_rejoins(|id| if id == 1 { Ok(()) } else { Err(RejoinRefused::NotLost) });
    assert_eq!(rejoins, vec![Rejoin::Taken { id: 1, from_step: 21 }]);
    assert_eq!(b.counters().rejoined, 1);
    assert_eq!(b.counters().unresponsive, 1);
    // from the next step the new process owns lander 1's topic; the old one is an impostor
    b.begin_step(21, &[0, 1, 2]);
    assert_eq!(b.answer(1, 201, 21, 1, Ok("new")), Answer::Accepted);
    assert_eq!(b.answer(1, 101, 21, 1, Ok("old")), Answer::Impostor { report: true });
    // a refused rejoin is counted as not expected
    b.join(2, 102, true);
    let rejoins = b.take_rejoins(|_| Err(RejoinRefused::Destroyed));
    assert_eq!(rejoins, vec![Rejoin::Refused { id: 2, why: RejoinRefused::Destroyed }]);
    assert_eq!(b.counters().rejected_not_expected, 1);
    assert_eq!(b.counters().rejected_impostor, 3);
}

#[test]
fn a_silent_mothership_is_given_up_after_lost_after_missed_steps_and_waited_for_again_when_back() {
    let mut b = stepping(1, 0);
    let mut seen = Vec::new();
    for k in 0..6 {
        b.begin_step(k, &[0]);
        b.answer(0, 100, k, 0, Ok("a"));
        assert_eq!(b.waiting(), k < 3, "step {k}: waited for until given up");
        if k == 5 {
            b.mothership_answer();
        }
        seen.push(b.end_step(0));
    }
    use crate::Mothership as M;
    assert_eq!(
        seen,
        vec![
            M::Missed { missed: 1 },
            M::Missed { missed: 2 },
            M::GivenUp { missed: 3 },
            M::Missed { missed: 4 },
            M::Missed { missed: 5 },
            M::Back
        ]
    );
    b.begin_step(6, &[0]);
    b.answer(0, 100, 6, 0, Ok("a"));
    assert!(b.waiting(), "waited for again");
    b.mothership_answer();
    assert_eq!(b.end_step(0), M::Answering);
}

#[test]
fn holds_keep_a_paused_followers_wait_open_and_are_not_answered() {
    // paused at step 0: a hold every second poll for longer than the first wait, then the first tick
    let mut f = Follower::new(config(100, true));
    let mut gave_up = false;
    for p in 0..1000 {
        if p % 2 == 0 {
            f.heard();
            assert_eq!(f.tick(HOLD_STEP, false), Tick::Hold);
        } else {
            gave_up |= matches!(f.idle(|| true), Idle::GiveUp(_));
        }
    }
    assert!(!gave_up, "500 s of holds before the first tick");
    assert_eq!(f.tick(0, false), Tick::Answer { first: true, restart_after: None });
    f.answered(0);
    // paused later: the holds keep it from asking to rejoin and from giving up (30 s idle)
    for p in 0..200 {
        if p % 2 == 0 {
            f.heard();
            assert_eq!(f.tick(HOLD_STEP, false), Tick::Hold);
        } else {
            assert_eq!(f.idle(|| true), Idle::Wait, "poll {p}");
        }
    }
    assert_eq!(f.last_step(), Some(0), "a hold is not a step");
    assert_eq!(f.tick(1, false), Tick::Answer { first: false, restart_after: None });
    // a shutdown is one even when it comes as a hold
    assert_eq!(f.tick(HOLD_STEP, true), Tick::Shutdown);
}
