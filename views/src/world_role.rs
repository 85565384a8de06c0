//! The world's side of the lockstep over wire messages, with no I/O: what a follower's answer
//! means before the first tick and during a step, what a step integrated with the answers taken
//! writes, and what the world says about it. `world_node` reads the answers from DDS, feeds them
//! here, and publishes and records the messages returned, in order; the twin (`hopswarm_sim`)
//! runs the same [`Barrier`] rules on domain values.

use crate::convert;
use crate::outbox::{self, Msg, Stamped, Telemetry};
use hopswarm_lockstep::{Answer, Barrier, Counters, Join, Mothership, Rejoin};
use hopswarm_msgs::lander_msgs::{LanderAction, MothershipAction};
use hopswarm_proto::{LanderId, JOIN_STEP};
use hopswarm_world::{Reject, Standing, SwarmMetrics, World, WorldError};

/// An answer as it arrives from writer `W` (a DDS writer's GUID on the network).
#[derive(Debug, Clone)]
pub enum Inbound<W> {
    /// On lander `id`'s action topic.
    Lander { id: LanderId, msg: LanderAction, writer: W },
    /// A sample on lander `id`'s action topic that did not deserialise.
    LanderUnreadable { id: LanderId },
    /// On the mothership's action topic.
    Mothership { msg: MothershipAction },
}

/// What the world says or does about what it was fed, in order.
#[derive(Debug, Clone, PartialEq)]
pub enum Note {
    /// A line for the console and the log.
    Say(String),
    /// A WARN record: something refused or missing that the run survives.
    Warn(String),
    /// A DEBUG record.
    Debug(String),
    /// A machine-readable phase of the run (`--events`): its kind and fields.
    Event(&'static str, serde_json::Value),
    /// Tell lander `id`'s process that the run is over for it (it is no longer ticked).
    ShutdownTick(LanderId),
}

/// An accepted lander answer: the domain action and the wire message recorded.
pub type Accepted = (hopswarm_proto::LanderAction, LanderAction);

/// The world's lockstep state between steps.
#[derive(Debug)]
pub struct WorldRole<W> {
    barrier: Barrier<W, Accepted>,
    /// The mothership's answer to the current step, once it came.
    ms_answer: Option<(hopswarm_proto::MothershipAction, MothershipAction)>,
    telemetry: Telemetry,
    rejoined: Vec<serde_json::Value>,
    last_metrics: Option<SwarmMetrics>,
}

impl<W: Copy + PartialEq> WorldRole<W> {
    pub fn new(world: &World) -> WorldRole<W> {
        WorldRole {
            barrier: Barrier::new(world.lander_count(), world.scenario().lockstep.lost_after_missed),
            ms_answer: None,
            telemetry: Telemetry::default(),
            rejoined: Vec::new(),
            last_metrics: None,
        }
    }

    /// Before the first tick: a follower asks to join (a `JOIN_STEP` answer) once it has
    /// discovered the world's answer reader; nothing else is answered then.
    pub fn discovering(&mut self, msg: Inbound<W>) {
        match msg {
            Inbound::Lander { id, msg, writer } if msg.step == JOIN_STEP && msg.lander_id == id => {
                self.barrier.join(id, writer, false);
            }
            Inbound::Mothership { msg } if msg.step == JOIN_STEP => self.barrier.mothership_join(),
            _ => {}
        }
    }

    /// Whether lander `i` asked to join before the first tick.
    pub fn is_ready(&self, i: usize) -> bool {
        self.barrier.is_ready(i)
    }

    /// Whether the mothership asked to join before the first tick.
    pub fn mothership_ready(&self) -> bool {
        self.barrier.mothership_ready()
    }

    /// The start of the world's step: the ticks of the landers it expects and of
    /// the mothership, to publish and record; the barrier waits for their answers.
    pub fn begin_step(&mut self, world: &World) -> Vec<Stamped> {
        let expected = world.expected_landers();
        self.barrier.begin_step(world.step(), &expected);
        self.ms_answer = None;
        outbox::ticks(world, &expected, outbox::Layout::CURRENT)
    }

    /// Whether an expected lander or the mothership has not answered yet.
    pub fn waiting(&self) -> bool {
        self.barrier.waiting()
    }

    /// An answer that arrived during the step: admitted or rejected and counted.
    pub fn inbound(&mut self, world: &World, msg: Inbound<W>, notes: &mut Vec<Note>) {
        let k = world.step();
        match msg {
            Inbound::LanderUnreadable { id } => {
                self.barrier.unreadable();
                notes.push(Note::Warn(format!("lander {id}: unreadable action rejected")));
            }
            // asked to join before its first tick (repeated until it came)
            Inbound::Mothership { msg } if msg.step == JOIN_STEP => {}
            Inbound::Mothership { msg } => match convert::ms_action_from_wire(&msg) {
                Ok(a) if a.step == k => {
                    self.ms_answer = Some((a, msg));
                    self.barrier.mothership_answer();
                }
                Ok(a) => notes.push(Note::Debug(format!("mothership answer for step {} ignored at step {k}", a.step))),
                Err(e) => notes.push(Note::Warn(format!("mothership: malformed action rejected: {e}"))),
            },
            Inbound::Lander { id, msg, writer } if msg.step == JOIN_STEP && msg.lander_id == id => {
                self.join_request(world, id, writer, notes);
            }
            Inbound::Lander { id, msg, writer } => self.answer(world, id, writer, msg, notes),
        }
    }

    /// A lander's request to join during the run: a restarted process of a lost lander is
    /// taken at the end of the step.
    fn join_request(&mut self, world: &World, id: LanderId, writer: W, notes: &mut Vec<Note>) {
        let lost = matches!(world.standing().get(usize::from(id)), Some(Standing::Lost { .. }));
        match self.barrier.join(id, writer, lost) {
            // the lander itself, after a long silence (it was slow, not lost)
            Some(Join::StillRunning) => {
                notes.push(Note::Debug(format!("lander {id}: asks to rejoin but is still in the run")));
            }
            Some(Join::Refused { report: true }) => notes.push(Note::Say(format!(
                "lander {id}: a second process asks to join as lander {id}, which is running; refused"
            ))),
            _ => {}
        }
    }

    /// A lander's answer to the step, checked by the world and admitted by the barrier.
    fn answer(&mut self, world: &World, id: LanderId, writer: W, msg: LanderAction, notes: &mut Vec<Note>) {
        let checked = convert::action_from_wire(&msg)
            .map_err(|_| Reject::NonFinite)
            .and_then(|a| world.check_action(id, &a).map(|()| a));
        let (step, lander) = (msg.step, msg.lander_id);
        match self.barrier.answer(id, writer, step, lander, checked.map(|a| (a, msg))) {
            Answer::Impostor { report: true } => notes.push(Note::Say(format!(
                "lander {id}: a second process publishes {}; its answers are rejected (the topic is bound to its \
                 first writer)",
                crate::names::action(id)
            ))),
            Answer::Rejected { reason, first_non_finite } => {
                if first_non_finite {
                    notes.push(Note::Say(format!(
                        "lander {id}: action with non-finite values rejected at step {}",
                        world.step()
                    )));
                }
                notes.push(Note::Warn(format!("lander {id}: action for step {step} rejected: {}", reason.as_str())));
            }
            _ => {}
        }
    }

    /// The end of the step: the accepted answers to record (in lander-id order: arrival order
    /// never reaches the file), the world integrated with them, what the step changed (losses,
    /// the mothership's liveness, rejoins from the next step), then the step's telemetry.
    pub fn end_step(&mut self, world: &mut World, notes: &mut Vec<Note>) -> Result<Vec<Stamped>, WorldError> {
        let k = world.step();
        let answers = self.barrier.answers();
        let taken = answers.iter().enumerate().filter_map(|(i, a)| a.as_ref().map(|(_, w)| (i as LanderId, w)));
        let ms = self.ms_answer.take();
        let mut out = outbox::answers(world.time_ns(), taken, ms.as_ref().map(|(_, w)| w));
        let domain: Vec<Option<hopswarm_proto::LanderAction>> =
            answers.iter().map(|a| a.as_ref().map(|(a, _)| *a)).collect();
        let outcome = world.advance(&domain, ms.as_ref().map(|(a, _)| a))?;
        lost(world, &outcome.newly_lost, k, notes);
        mothership(self.barrier.end_step(outcome.unresponsive.len()), k, notes);
        for r in self.barrier.take_rejoins(|id| world.rejoin(id)) {
            match r {
                Rejoin::Taken { id, from_step } => {
                    self.rejoined.push(serde_json::json!({"id": id, "step": from_step}));
                    notes.push(Note::Say(format!("lander {id} rejoined at step {from_step} (a restarted process)")));
                    notes.push(Note::Event("rejoined", serde_json::json!({ "lander": id, "step": from_step })));
                }
                Rejoin::Refused { id, why } => {
                    notes.push(Note::Say(format!("lander {id}: rejoin refused at step {k}: {why}")))
                }
            }
        }
        let telemetry = self.telemetry.after_step(world, k, &outcome.metrics, self.barrier.counters());
        if telemetry.iter().any(|(_, m)| matches!(m, Msg::ImpactEvent(_))) {
            notes.push(Note::Say(outbox::impact_line(world).unwrap_or_default()));
            notes.push(Note::Event("impact", serde_json::json!({ "step": world.impact().map(|i| i.step) })));
        }
        out.extend(telemetry);
        self.last_metrics = Some(outcome.metrics);
        Ok(out)
    }

    /// The lockstep's counters so far.
    pub fn counters(&self) -> &Counters {
        self.barrier.counters()
    }

    /// The rejoins taken, as `summary.json` lists them.
    pub fn rejoined(&self) -> &[serde_json::Value] {
        &self.rejoined
    }

    /// The metrics of the last step integrated.
    pub fn last_metrics(&self) -> Option<SwarmMetrics> {
        self.last_metrics
    }
}

/// The landers step `k` lost: told the run is over for them if the impact destroyed them (they
/// are no longer ticked), said either way.
fn lost(world: &World, newly_lost: &[LanderId], k: u64, notes: &mut Vec<Note>) {
    for &id in newly_lost {
        let fate = world.impact().and_then(|imp| imp.fates[usize::from(id)].lost);
        let (line, cause) = match fate {
            Some((c, _)) => (
                format!("lander {id} lost at step {k} to the impact ({})", c.as_str()),
                format!("impact: {}", c.as_str()),
            ),
            None => {
                let missed = world.scenario().lockstep.lost_after_missed;
                (format!("lander {id} lost at step {k} (no answer for {missed} steps)"), String::from("silent"))
            }
        };
        notes.push(Note::Say(line));
        notes.push(Note::Event("lost", serde_json::json!({ "lander": id, "step": k, "cause": cause })));
        if fate.is_some() {
            notes.push(Note::ShutdownTick(id));
        }
    }
}

/// The mothership's liveness at the end of step `k`: a silent mothership is waited for until it
/// missed `lost_after_missed` steps in a row; then the run goes on with its last mission, and
/// any answer in time is still taken.
fn mothership(state: Mothership, k: u64, notes: &mut Vec<Note>) {
    match state {
        Mothership::Answering => {}
        Mothership::Back => notes.push(Note::Say(format!("the mothership answers again at step {k}"))),
        Mothership::Missed { .. } => notes.push(Note::Warn(format!("step {k}: no answer from the mothership"))),
        Mothership::GivenUp { missed } => {
            notes.push(Note::Warn(format!("step {k}: no answer from the mothership")));
            notes.push(Note::Say(format!(
                "the mothership gave no answer for {missed} steps (step {k}); no longer waited for, the run goes on \
                 with its last mission"
            )));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hopswarm_onboard::Onboard;
    use hopswarm_scenario::Scenario;
    use hopswarm_sim::Sim;

    fn scenario() -> Scenario {
        Scenario::from_toml("name = \"t\"\nlanders = 3\nsteps = 12\nseed = 5\n", "t.toml").unwrap()
    }

    /// The wire answers of every lander's and the mothership's onboard software to the world's
    /// current ticks, as the nodes would send them.
    struct Followers {
        landers: Vec<Onboard>,
        mothership: hopswarm_mission::Mothership,
    }

    impl Followers {
        fn new(s: &Scenario) -> Followers {
            Followers {
                landers: (0..s.landers).map(|id| Onboard::new(id, s, None)).collect(),
                mothership: hopswarm_sim::mothership_of(s),
            }
        }

        fn lander(&mut self, world: &World, id: LanderId) -> LanderAction {
            convert::action_to_wire(&self.landers[usize::from(id)].step(&world.lander_tick(id)), world.time_ns())
        }

        fn mothership(&mut self, world: &World) -> MothershipAction {
            convert::ms_action_to_wire(&self.mothership.step(&world.mothership_tick()), world.time_ns())
        }
    }

    fn join(id: LanderId, writer: u32) -> Inbound<u32> {
        let msg = LanderAction { step: JOIN_STEP, lander_id: id, ..LanderAction::default() };
        Inbound::Lander { id, msg, writer }
    }

    /// A role past discovery: every lander (writer 100 + id) and the mothership joined.
    fn joined(world: &World) -> WorldRole<u32> {
        let mut role = WorldRole::new(world);
        for id in 0..world.lander_count() as LanderId {
            assert!(!role.is_ready(usize::from(id)));
            role.discovering(join(id, 100 + u32::from(id)));
            assert!(role.is_ready(usize::from(id)));
        }
        assert!(!role.mothership_ready());
        role.discovering(Inbound::Mothership { msg: MothershipAction { step: JOIN_STEP, ..Default::default() } });
        assert!(role.mothership_ready());
        role
    }

    fn actions_recorded(out: &[Stamped]) -> Vec<LanderId> {
        out.iter().filter_map(|(_, m)| if let Msg::Action(id, _) = m { Some(*id) } else { None }).collect()
    }

    #[test]
    fn answers_arriving_in_any_order_are_recorded_in_id_order_and_step_the_world_as_the_twin_does() {
        let s = scenario();
        let mut world = World::new(&s, "t.toml").unwrap();
        let mut twin = Sim::new(&s, "t.toml").unwrap();
        let mut role = joined(&world);
        let mut followers = Followers::new(&s);
        // rclcpp's TimeSource: a node's time is the last /clock it heard; nothing may be stamped
        // ahead of it, and the clock starts non-zero (a zero ROS time is "not started")
        let start = outbox::scene(&world, None, outbox::Layout::CURRENT);
        let mut clock = match start.as_slice() {
            [(t, Msg::Clock(c))] => c.clock.to_nanos().max(*t),
            other => panic!("the run starts with its /clock alone: {other:?}"),
        };
        assert_eq!(clock, hopswarm_world::SIM_EPOCH_NS);
        let mut clocks = 1;
        while !world.is_done() {
            let ticks = role.begin_step(&world);
            assert_eq!(ticks.len(), 1 + usize::from(s.landers), "three ticks, the mothership's");
            let mut notes = Vec::new();
            for id in [2, 0, 1] {
                let msg = followers.lander(&world, id);
                role.inbound(&world, Inbound::Lander { id, msg, writer: 100 + u32::from(id) }, &mut notes);
            }
            assert!(role.waiting(), "the mothership has not answered");
            role.inbound(&world, Inbound::Mothership { msg: followers.mothership(&world) }, &mut notes);
            assert!(!role.waiting());
            let out = role.end_step(&mut world, &mut notes).unwrap();
            for (t, m) in ticks.iter().chain(&out) {
                if let Msg::Clock(c) = m {
                    assert!(c.clock.to_nanos() == *t && *t > clock, "the clock advances: {t} after {clock}");
                    (clock, clocks) = (*t, clocks + 1);
                }
                assert!(*t <= clock, "{} stamped {t}, ahead of the /clock of {clock}", m.topic());
            }
            assert_eq!(clock, world.time_ns(), "the step's end has its /clock");
            assert_eq!(actions_recorded(&out), vec![0, 1, 2]);
            assert!(out.iter().any(|(_, m)| matches!(m, Msg::MothershipAction(_))), "the mothership's answer recorded");
            assert!(notes.is_empty(), "{notes:?}");
            twin.step().unwrap();
            for (a, b) in world.bodies().iter().zip(twin.world().bodies()) {
                assert_eq!(a.position_m.map(f64::to_bits), b.position_m.map(f64::to_bits));
            }
        }
        assert_eq!(role.counters(), twin.counters());
        assert_eq!(role.last_metrics(), Some(world.metrics()));
        assert_eq!(clocks, s.steps + 1, "one /clock at the start and one after each step");
    }

    #[test]
    fn an_impostor_an_unreadable_sample_a_non_finite_answer_and_a_late_mothership_are_said_and_counted() {
        let s = scenario();
        let mut world = World::new(&s, "t.toml").unwrap();
        let mut role = joined(&world);
        let mut followers = Followers::new(&s);
        role.begin_step(&world);
        let mut notes = Vec::new();
        let a0 = followers.lander(&world, 0);
        role.inbound(&world, Inbound::Lander { id: 0, msg: a0.clone(), writer: 999 }, &mut notes);
        role.inbound(&world, Inbound::Lander { id: 0, msg: a0.clone(), writer: 999 }, &mut notes);
        assert_eq!(notes.len(), 1, "an impostor is said once: {notes:?}");
        assert!(matches!(&notes[0], Note::Say(l) if l.contains("a second process publishes /lander_000/action")));
        notes.clear();
        role.inbound(&world, Inbound::LanderUnreadable { id: 1 }, &mut notes);
        assert_eq!(notes, vec![Note::Warn("lander 1: unreadable action rejected".into())]);
        notes.clear();
        let mut bad = followers.lander(&world, 1);
        bad.force.x = f64::NAN;
        role.inbound(&world, Inbound::Lander { id: 1, msg: bad, writer: 101 }, &mut notes);
        assert!(matches!(&notes[0], Note::Say(l) if l == "lander 1: action with non-finite values rejected at step 0"));
        assert!(matches!(&notes[1], Note::Warn(l) if l.ends_with("rejected: non_finite")));
        notes.clear();
        let mut late = followers.mothership(&world);
        late.step = 7;
        role.inbound(&world, Inbound::Mothership { msg: late }, &mut notes);
        assert_eq!(notes, vec![Note::Debug("mothership answer for step 7 ignored at step 0".into())]);
        assert!(role.waiting(), "nothing of that is an answer");
        // the real lander 0 answers; lander 1 and 2 and the mothership stay silent (the timeout)
        role.inbound(&world, Inbound::Lander { id: 0, msg: a0, writer: 100 }, &mut notes);
        notes.clear();
        let out = role.end_step(&mut world, &mut notes).unwrap();
        assert_eq!(actions_recorded(&out), vec![0]);
        assert_eq!(notes, vec![Note::Warn("step 0: no answer from the mothership".into())]);
        let c = role.counters();
        let counted = (c.rejected_impostor, c.rejected_malformed, c.rejected_non_finite, c.unresponsive);
        assert_eq!(counted, (2, 1, 1, 2), "landers 1 and 2 unresponsive: {c:?}");
    }

    /// A step in which landers 0 and 1 and the mothership answer: the landers ticked.
    fn step(role: &mut WorldRole<u32>, world: &mut World, f: &mut Followers, notes: &mut Vec<Note>) -> Vec<LanderId> {
        let ticked: Vec<LanderId> = role
            .begin_step(world)
            .iter()
            .filter_map(|(_, m)| if let Msg::Tick(id, _) = m { Some(*id) } else { None })
            .collect();
        for id in [0, 1] {
            let msg = f.lander(world, id);
            role.inbound(world, Inbound::Lander { id, msg, writer: 100 + u32::from(id) }, notes);
        }
        role.inbound(world, Inbound::Mothership { msg: f.mothership(world) }, notes);
        role.end_step(world, notes).unwrap();
        ticked
    }

    #[test]
    fn a_silent_lander_is_said_lost_and_its_restarted_process_rejoins_from_the_next_step() {
        let s = scenario();
        let mut world = World::new(&s, "t.toml").unwrap();
        let mut role = joined(&world);
        let mut followers = Followers::new(&s);
        let mut notes = Vec::new();
        let missed = s.lockstep.lost_after_missed;
        for _ in 0..missed {
            step(&mut role, &mut world, &mut followers, &mut notes);
        }
        let k = u64::from(missed) - 1;
        assert_eq!(
            notes,
            vec![
                Note::Say(format!("lander 2 lost at step {k} (no answer for {missed} steps)")),
                Note::Event("lost", serde_json::json!({ "lander": 2, "step": k, "cause": "silent" })),
            ],
            "said lost, and no shutdown tick: a silent process would not hear it"
        );
        notes.clear();
        assert_eq!(step(&mut role, &mut world, &mut followers, &mut notes), vec![0, 1], "no longer ticked");
        // a restarted process (a new writer) asks to join during a step; taken at its end
        role.begin_step(&world);
        role.inbound(&world, join(2, 202), &mut notes);
        for id in [0, 1] {
            let msg = followers.lander(&world, id);
            role.inbound(&world, Inbound::Lander { id, msg, writer: 100 + u32::from(id) }, &mut notes);
        }
        role.inbound(&world, Inbound::Mothership { msg: followers.mothership(&world) }, &mut notes);
        role.end_step(&mut world, &mut notes).unwrap();
        let from = world.step();
        assert_eq!(
            notes,
            vec![
                Note::Say(format!("lander 2 rejoined at step {from} (a restarted process)")),
                Note::Event("rejoined", serde_json::json!({ "lander": 2, "step": from })),
            ]
        );
        assert_eq!(role.rejoined(), [serde_json::json!({"id": 2, "step": from})]);
        notes.clear();
        assert_eq!(step(&mut role, &mut world, &mut followers, &mut notes), vec![0, 1, 2], "ticked again");
    }
}
