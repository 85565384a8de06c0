//! The world's lockstep loop over ROS 2, with recording.

use crate::Args;
use anyhow::Context as _;
use hopswarm_lockstep::{Answer, Barrier, Join, Mothership, Rejoin};
use hopswarm_msgs::lander_msgs::{LanderAction, MothershipAction};
use hopswarm_msgs::visualization_msgs::Marker;
use hopswarm_proto::{LanderId, MothershipAction as DomainMsAction, JOIN_STEP};
use hopswarm_record::{Background, Recorder};
use hopswarm_ros::console::{Cadence, Progress};
use hopswarm_ros::events::Events;
use hopswarm_ros::world_io::{forward, metadata, Endpoints, Inbound};
use hopswarm_ros::{convert, names, End};
use hopswarm_scenario::Scenario;
use hopswarm_views::outbox::{self, Msg, Telemetry};
use hopswarm_views::summary::{self, Timing};
use hopswarm_views::world as views;
use hopswarm_world::{Reject, Standing, World};
use ros2_client::{Gid, Node};

/// Say a line on stderr and in the log file (`--log`).
macro_rules! say {
    ($($t:tt)*) => { hopswarm_ros::console::say(format_args!($($t)*)) };
}
use std::time::{Duration, Instant};
use tokio::sync::mpsc;

/// The step's accepted lander answers: the domain action and the wire message recorded.
type Accepted = (hopswarm_proto::LanderAction, LanderAction);

pub async fn run(
    args: Args,
    scenario: Scenario,
    enclave: Option<std::path::PathBuf>,
    mut world: World,
    launched: Instant,
) -> anyhow::Result<End> {
    let domain = hopswarm_ros::domain_id(args.domain)?;
    let mut events = Events::create(args.events.as_deref())?;
    let mut rec = Background::new(match &args.record {
        Some(p) => Some(Recorder::create(p, &metadata(&scenario))?),
        None => None,
    });
    let ctx = hopswarm_ros::secure_context(domain, enclave.as_deref(), hopswarm_ros::Role::World)?;
    let mut node = hopswarm_ros::node(&ctx, "/", "world")?;
    // Spin from the start: the spinner drains the participant's status events (the matches the
    // discovery wait counts), and RustDDS drops them once 2048 are queued, which a swarm of
    // 127 landers matching while the world still creates its endpoints would exceed.
    let spinner = node.spinner().context("node spinner")?;
    let spin = tokio::spawn(spinner.spin());
    let (eps, answers) = Endpoints::create(&mut node, &mut rec, &world).await?;
    let scene = match world.rigid() {
        Some(_) => Some(terrain_marker(&world, &scenario, &args)?),
        None => None,
    };
    rec.start()?;
    let (forwarders, mut rx) = forward(answers);
    let mut barrier: Barrier<Gid, Accepted> = Barrier::new(world.lander_count(), scenario.lockstep.lost_after_missed);
    let mut stop = Box::pin(hopswarm_ros::shutdown_signal());
    let started = Instant::now();
    let bar = tokio::select! {
        r = discover(&node, &eps, &mut barrier, &mut rx, &scenario, domain) => r?,
        _ = &mut stop => return Ok(End::Signalled),
    };
    let discovery_s = started.elapsed().as_secs_f64();
    let ready_s = launched.elapsed().as_secs_f64();
    let n = world.lander_count();
    bar.finish(format_args!(
        "all {n} landers and the mothership matched in {discovery_s:.1} s ({ready_s:.1} s after the world started); \
         stepping"
    ));
    eps.write_all(&mut rec, outbox::scene(&world, scene))?;
    events.emit("stepping", serde_json::json!({ "landers": n }));

    let mut stepping = Stepping {
        progress: Some(Progress::new("stepping", "steps", scenario.steps, Cadence::Tenths, true)),
        rejoined: Vec::new(),
        telemetry: Telemetry::default(),
        last_metrics: None,
        events,
    };
    let loop_started = Instant::now();
    let mut signalled = false;
    while !world.is_done() {
        if !stepping.step(&mut world, &eps, &mut rec, &mut barrier, &mut rx, &mut stop, &scenario).await? {
            signalled = true;
            break;
        }
    }
    let loop_s = loop_started.elapsed().as_secs_f64();
    if let Some(bar) = stepping.progress.take() {
        bar.finish("");
    }
    eps.shutdown(&world).await;
    let messages = rec.finish().context("finishing the recording")?;
    let steps_done = world.step();
    stepping.events.emit("end", serde_json::json!({ "steps": steps_done, "signalled": signalled }));
    let timing = Timing { discovery_s, ready_s, loop_s, steps: steps_done };
    report(&world, &scenario, &args, &barrier, &stepping, timing, messages, enclave.is_some())?;
    // Let the shutdown ticks go out before the participant says goodbye.
    tokio::time::sleep(Duration::from_millis(300)).await;
    for f in forwarders {
        f.abort();
        let _ = f.await; // the subscriptions drop with their tasks, before the participant
    }
    spin.abort();
    let _ = spin.await; // its readers and writers drop with it, before the participant
    drop(eps);
    drop(node);
    drop(ctx);
    Ok(if signalled { End::Signalled } else { End::Complete })
}

/// Wait until every lander and the mothership is matched both ways. The world's side is its
/// tick writer's matched reader; the far side says so itself: a follower asks to join (a
/// JOIN_STEP answer) once it has discovered the world's answer reader, and repeats it until
/// ticked. The far side can learn the world's endpoints long after the world learnt its own (the
/// world announces several endpoints per lander to every participant), and an answer written
/// before that would be lost. The discovery bar, for the caller to finish.
async fn discover(
    node: &Node,
    eps: &Endpoints,
    barrier: &mut Barrier<Gid, Accepted>,
    rx: &mut mpsc::UnboundedReceiver<Inbound>,
    scenario: &Scenario,
    domain: u16,
) -> anyhow::Result<Progress> {
    let n = eps.landers();
    let deadline = Instant::now() + Duration::from_secs(scenario.lockstep.discovery_timeout_s);
    let mut discovery = Progress::new("discovery", "landers matched", n as u64, Cadence::Every5s, false);
    loop {
        let missing: Vec<usize> = (0..n).filter(|&i| !barrier.is_ready(i) || !eps.lander_matched(node, i)).collect();
        let ms_ok = barrier.mothership_ready() && eps.mothership_matched(node);
        let found = n - missing.len();
        discovery.set(found as u64, if ms_ok { ", the mothership" } else { "" });
        if missing.is_empty() && ms_ok {
            return Ok(discovery);
        }
        if Instant::now() > deadline {
            let list: Vec<String> = missing.iter().take(20).map(|i| i.to_string()).collect();
            anyhow::bail!(
                "only {found}/{n} landers{} appeared within lockstep.discovery_timeout_s = {} s on domain {domain}; missing: {}{}",
                if ms_ok { " and the mothership" } else { " (and no mothership)" },
                scenario.lockstep.discovery_timeout_s,
                list.join(", "),
                if missing.len() > 20 { ", ..." } else { "" }
            );
        }
        let msg = tokio::select! {
            m = rx.recv() => m,
            _ = tokio::time::sleep(Duration::from_millis(100)) => continue,
        };
        match msg {
            None => anyhow::bail!("all subscriptions closed"),
            Some(Inbound::Lander { id, msg, writer }) if msg.step == JOIN_STEP && msg.lander_id == id => {
                barrier.join(id, writer, false);
            }
            Some(Inbound::Mothership { msg }) if msg.step == JOIN_STEP => barrier.mothership_join(),
            Some(_) => {} // nothing else is answered before the first tick
        }
    }
}

/// The run's last lines, and `summary.json` when asked for.
#[allow(clippy::too_many_arguments)]
fn report(
    world: &World,
    scenario: &Scenario,
    args: &Args,
    barrier: &Barrier<Gid, Accepted>,
    stepping: &Stepping,
    timing: Timing,
    messages: Option<u64>,
    secure: bool,
) -> anyhow::Result<()> {
    let end = summary::RunEnd {
        scenario: &scenario.name,
        timing,
        counters: barrier.counters(),
        recorded_messages: messages,
        rejoined: &stepping.rejoined,
        security_refused: hopswarm_ros::security::refusals::count(),
        last_metrics: stepping.last_metrics,
    };
    let recorded_to = args.record.as_deref().map(|p| p.display().to_string());
    for line in summary::end_lines(world, &end, scenario.steps, recorded_to.as_deref(), secure) {
        say!("{line}");
    }
    if let Some(path) = &args.summary {
        std::fs::write(path, serde_json::to_string_pretty(&summary::summary(world, &end))?)
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    Ok(())
}

/// What the stepping loop keeps between steps.
struct Stepping {
    /// The stepping bar (taken when it is finished).
    progress: Option<Progress>,
    rejoined: Vec<serde_json::Value>,
    telemetry: Telemetry,
    last_metrics: Option<hopswarm_world::SwarmMetrics>,
    /// `--events`: the run's phases as JSON lines.
    events: Events,
}

impl Stepping {
    /// One lockstep step: ticks out, the barrier, the answers recorded in lander-id order and
    /// applied, what the step changed said, the telemetry. False when a signal ended the run.
    #[allow(clippy::too_many_arguments)]
    async fn step(
        &mut self,
        world: &mut World,
        eps: &Endpoints,
        rec: &mut Background,
        barrier: &mut Barrier<Gid, Accepted>,
        rx: &mut mpsc::UnboundedReceiver<Inbound>,
        stop: &mut std::pin::Pin<Box<impl std::future::Future<Output = ()>>>,
        scenario: &Scenario,
    ) -> anyhow::Result<bool> {
        let k = world.step();
        let now_ns = world.time_ns();
        let expected = world.expected_landers();
        eps.write_all(rec, outbox::ticks(world, &expected))?;
        barrier.begin_step(k, &expected);
        let timeout = Duration::from_millis(scenario.lockstep.timeout_ms);
        let Some(ms_answer) = (tokio::select! {
            r = collect(world, barrier, rx, k, timeout) => Some(r?),
            _ = &mut *stop => None,
        }) else {
            return Ok(false);
        };
        // Record the accepted answers in lander-id order (arrival order never reaches the file).
        let taken =
            barrier.answers().iter().enumerate().filter_map(|(i, a)| a.as_ref().map(|(_, w)| (i as LanderId, w)));
        eps.write_all(rec, outbox::answers(now_ns, taken, ms_answer.as_ref().map(|(_, w)| w)))?;
        let answers: Vec<Option<hopswarm_proto::LanderAction>> =
            barrier.answers().iter().map(|a| a.as_ref().map(|(a, _)| *a)).collect();
        let outcome = world.advance(&answers, ms_answer.as_ref().map(|(a, _)| a));
        self.after_step(world, eps, barrier, &outcome, k, scenario).await;
        let telemetry = self.telemetry.after_step(world, k, &outcome.metrics, barrier.counters());
        if telemetry.iter().any(|(_, m)| matches!(m, Msg::ImpactEvent(_))) {
            say!("{}", outbox::impact_line(world).unwrap_or_default());
            self.events.emit("impact", serde_json::json!({ "step": world.impact().map(|i| i.step) }));
        }
        eps.write_all(rec, telemetry)?;
        if k % FLUSH_EVERY == FLUSH_EVERY - 1 {
            rec.flush()?;
        }
        self.last_metrics = Some(outcome.metrics);
        if (k + 1).is_multiple_of((scenario.steps / 10).max(1)) {
            self.events.emit("step", serde_json::json!({ "step": k + 1 }));
        }
        let m = &outcome.metrics;
        if let Some(bar) = &mut self.progress {
            bar.set(
                k + 1,
                format_args!(", coverage {:.3}, degree {:.2} (min {})", m.coverage, m.mean_degree, m.min_degree),
            );
        }
        Ok(true)
    }

    /// What the integrated step changed: landers lost (told, if the impact destroyed them),
    /// the mothership's liveness, rejoins taken from the next step.
    async fn after_step(
        &mut self,
        world: &mut World,
        eps: &Endpoints,
        barrier: &mut Barrier<Gid, Accepted>,
        outcome: &hopswarm_world::StepOutcome,
        k: u64,
        scenario: &Scenario,
    ) {
        for id in &outcome.newly_lost {
            match world.impact().and_then(|imp| imp.fates[usize::from(*id)].lost) {
                Some((c, _)) => {
                    say!("lander {id} lost at step {k} to the impact ({})", c.as_str());
                    let cause = format!("impact: {}", c.as_str());
                    self.events.emit("lost", serde_json::json!({ "lander": id, "step": k, "cause": cause }));
                    // it is no longer ticked: tell its process the run is over for it
                    eps.shutdown_tick(world, *id).await;
                }
                None => {
                    say!("lander {id} lost at step {k} (no answer for {} steps)", scenario.lockstep.lost_after_missed);
                    self.events.emit("lost", serde_json::json!({ "lander": id, "step": k, "cause": "silent" }));
                }
            }
        }
        // A silent mothership is waited for until it missed `lost_after_missed` steps in a row;
        // then the run goes on with its last mission, and any answer in time is still taken.
        match barrier.end_step(outcome.unresponsive.len()) {
            Mothership::Answering => {}
            Mothership::Back => say!("the mothership answers again at step {k}"),
            Mothership::Missed { .. } => tracing::warn!("step {k}: no answer from the mothership"),
            Mothership::GivenUp { missed } => {
                tracing::warn!("step {k}: no answer from the mothership");
                say!(
                    "the mothership gave no answer for {missed} steps (step {k}); no longer waited for, the run goes \
                     on with its last mission"
                );
            }
        }
        // Rejoins take effect from the next step; the new process owns the lander's topic.
        for r in barrier.take_rejoins(|id| world.rejoin(id)) {
            match r {
                Rejoin::Taken { id, from_step } => {
                    self.rejoined.push(serde_json::json!({"id": id, "step": from_step}));
                    say!("lander {id} rejoined at step {from_step} (a restarted process)");
                    self.events.emit("rejoined", serde_json::json!({ "lander": id, "step": from_step }));
                }
                Rejoin::Refused { id, why } => say!("lander {id}: rejoin refused at step {k}: {why}"),
            }
        }
    }
}

/// The recording is flushed every this many steps.
const FLUSH_EVERY: u64 = 50;

/// The barrier of step `k`: every answer that arrives goes to the barrier until it has every
/// expected lander and the mothership, or the timeout. The mothership's answer, if it came.
async fn collect(
    world: &World,
    barrier: &mut Barrier<Gid, Accepted>,
    rx: &mut mpsc::UnboundedReceiver<Inbound>,
    k: u64,
    timeout: Duration,
) -> anyhow::Result<Option<(DomainMsAction, MothershipAction)>> {
    let mut ms_answer = None;
    let step_deadline = tokio::time::Instant::now() + timeout;
    while barrier.waiting() {
        let msg = match tokio::time::timeout_at(step_deadline, rx.recv()).await {
            Err(_) => break, // timeout
            Ok(None) => anyhow::bail!("all subscriptions closed"),
            Ok(Some(m)) => m,
        };
        match msg {
            Inbound::LanderUnreadable { id } => {
                barrier.unreadable();
                tracing::warn!("lander {id}: unreadable action rejected");
            }
            // asked to join before its first tick (repeated until it came)
            Inbound::Mothership { msg } if msg.step == JOIN_STEP => {}
            Inbound::Mothership { msg } => match convert::ms_action_from_wire(&msg) {
                Ok(a) if a.step == k => {
                    ms_answer = Some((a, msg));
                    barrier.mothership_answer();
                }
                Ok(a) => tracing::debug!("mothership answer for step {} ignored at step {k}", a.step),
                Err(e) => tracing::warn!("mothership: malformed action rejected: {e}"),
            },
            Inbound::Lander { id, msg, writer } if msg.step == JOIN_STEP && msg.lander_id == id => {
                join_request(world, barrier, id, writer);
            }
            Inbound::Lander { id, msg, writer } => answer(world, barrier, id, writer, msg, k),
        }
    }
    Ok(ms_answer)
}

/// A lander's request to join during the run: a restarted process of a lost lander is taken
/// at the end of the step.
fn join_request(world: &World, barrier: &mut Barrier<Gid, Accepted>, id: LanderId, writer: Gid) {
    let lost = matches!(world.standing().get(usize::from(id)), Some(Standing::Lost { .. }));
    match barrier.join(id, writer, lost) {
        Some(Join::StillRunning) => {
            // the lander itself, after a long silence (it was slow, not lost)
            tracing::debug!("lander {id}: asks to rejoin but is still in the run");
        }
        Some(Join::Refused { report: true }) => {
            say!("lander {id}: a second process asks to join as lander {id}, which is running; refused")
        }
        _ => {}
    }
}

/// A lander's answer to step `k`, checked by the world and admitted by the barrier.
fn answer(world: &World, barrier: &mut Barrier<Gid, Accepted>, id: LanderId, writer: Gid, msg: LanderAction, k: u64) {
    let checked = convert::action_from_wire(&msg)
        .map_err(|_| Reject::NonFinite)
        .and_then(|a| world.check_action(id, &a).map(|()| a));
    let (step, lander) = (msg.step, msg.lander_id);
    match barrier.answer(id, writer, step, lander, checked.map(|a| (a, msg))) {
        Answer::Impostor { report: true } => say!(
            "lander {id}: a second process publishes {}; its answers are rejected (the topic is bound to its first \
             writer)",
            names::action(id)
        ),
        Answer::Rejected { reason, first_non_finite } => {
            if first_non_finite {
                say!("lander {id}: action with non-finite values rejected at step {k}");
            }
            tracing::warn!("lander {id}: action for step {step} rejected: {}", reason.as_str());
        }
        _ => {}
    }
}

/// The terrain's shape as a marker: the mesh of a mesh terrain (read again through the same
/// loader the world used, so the same vertices), the plate on `flat`.
fn terrain_marker(world: &World, scenario: &Scenario, args: &Args) -> anyhow::Result<Marker> {
    Ok(match hopswarm_terrain_io::load_mesh(scenario, &args.scenario)? {
        Some(mesh) => views::asteroid_mesh(mesh.vertices(), mesh.faces(), world.time_ns()),
        None => views::flat_plate(world, world.time_ns()),
    })
}
