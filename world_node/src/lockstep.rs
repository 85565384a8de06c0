//! The world's lockstep loop over ROS 2, with recording.

use crate::recording::Rec;
use crate::Args;
use anyhow::Context as _;
use futures::StreamExt;
use hopswarm_lockstep::{Answer, Barrier, Join, Mothership, Rejoin};
use hopswarm_msgs::diagnostic_msgs::DiagnosticArray;
use hopswarm_msgs::lander_msgs::{
    ImpactEvent, ImpactStatus, LanderAction, LanderStatus, LanderTick, MothershipAction, MothershipTick, SwarmMetrics,
};
use hopswarm_msgs::nav_msgs::Odometry;
use hopswarm_msgs::rosgraph_msgs::Clock;
use hopswarm_msgs::sensor_msgs::Imu;
use hopswarm_msgs::tf2_msgs::TFMessage;
use hopswarm_msgs::visualization_msgs::{Marker, MarkerArray};
use hopswarm_msgs::RosMessage;
use hopswarm_proto::{LanderId, MothershipAction as DomainMsAction, JOIN_STEP};
use hopswarm_record::{Channel, Recorder};
use hopswarm_ros::console::{Cadence, Progress};
use hopswarm_ros::{convert, names, qos, End, QosDesc};
use hopswarm_scenario::Scenario;
use hopswarm_views::outbox::{self, Msg, Stamped, Telemetry};
use hopswarm_views::summary::{self, Timing};
use hopswarm_views::world as views;
use hopswarm_world::{Reject, Standing, World};
use ros2_client::{Gid, Node, Publisher, Subscription};
use std::collections::BTreeMap;

/// Say a line on stderr and in the log file (`--log`).
macro_rules! say {
    ($($t:tt)*) => { hopswarm_ros::console::say(format_args!($($t)*)) };
}
use std::time::{Duration, Instant};
use tokio::sync::mpsc;

enum Inbound {
    Lander { id: LanderId, msg: LanderAction, writer: Gid },
    LanderUnreadable { id: LanderId },
    Mothership { msg: MothershipAction },
}

/// A publisher paired with its recording channel.
struct Out<M: RosMessage> {
    publisher: Publisher<M>,
    channel: Option<Channel>,
}

fn out<M: RosMessage>(node: &mut Node, rec: &mut Rec, topic: &str, q: QosDesc) -> anyhow::Result<Out<M>> {
    Ok(Out { publisher: hopswarm_ros::publisher::<M>(node, topic, q)?, channel: rec.channel::<M>(topic, q)? })
}

impl<M: RosMessage> Out<M> {
    /// Publish and record `m` at sim time `t`.
    fn send(&self, rec: &mut Rec, t: u64, m: M) -> anyhow::Result<()> {
        rec.write(self.channel, t, &m)?;
        if let Err(e) = self.publisher.publish(m) {
            tracing::warn!("publish failed: {e:?}");
        }
        Ok(())
    }
}

/// The run's metadata record. No paths, hosts or wall-clock times: the same scenario gives the
/// same recording, byte for byte.
fn metadata(scenario: &Scenario) -> BTreeMap<String, String> {
    let mut m = BTreeMap::new();
    m.insert("scenario_name".to_string(), scenario.name.clone());
    m.insert("scenario_toml".to_string(), scenario.to_toml());
    m.insert("seed".to_string(), scenario.seed.to_string());
    m.insert("landers".to_string(), scenario.landers.to_string());
    m.insert("steps".to_string(), scenario.steps.to_string());
    m.insert("hopswarm_version".to_string(), env!("CARGO_PKG_VERSION").to_string());
    m
}

/// The world's endpoints, each publisher paired with its recording channel.
struct Endpoints {
    ticks: Vec<Out<LanderTick>>,
    odoms: Vec<Out<Odometry>>,
    imus: Vec<Out<Imu>>,
    statuses: Vec<Out<LanderStatus>>,
    action_channels: Vec<Option<Channel>>,
    ms_tick: Out<MothershipTick>,
    ms_channel: Option<Channel>,
    clock: Out<Clock>,
    tf: Out<TFMessage>,
    metrics: Out<SwarmMetrics>,
    markers: Out<MarkerArray>,
    diagnostics: Out<DiagnosticArray>,
    /// The static scene (rigid-body model): `/tf_static` and the terrain's shape, latched,
    /// published and recorded once when stepping starts.
    scene: Option<(Out<TFMessage>, Out<Marker>)>,
    /// The impact (scenario [impact]): the event once (latched), the status and the ejecta.
    impact: Option<(Out<ImpactEvent>, Out<ImpactStatus>, Out<Marker>)>,
}

/// The answer topics the world reads.
struct Answers {
    landers: Vec<Subscription<LanderAction>>,
    mothership: Subscription<MothershipAction>,
}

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
    let mut rec = Rec::new(match &args.record {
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
    let (eps, answers, scene) = Endpoints::create(&mut node, &mut rec, &world, &scenario, &args).await?;
    rec.start();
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

    let mut stepping = Stepping {
        progress: Some(Progress::new("stepping", "steps", scenario.steps, Cadence::Tenths, true)),
        rejoined: Vec::new(),
        telemetry: Telemetry::default(),
        last_metrics: None,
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
    let messages = rec.finish()?;
    let steps_done = world.step();
    let timing = Timing { discovery_s, ready_s, loop_s, steps: steps_done };
    report_end(&world, &scenario, &args, &barrier, &stepping, &timing, messages, enclave.is_some());
    if let Some(path) = &args.summary {
        let end = summary::RunEnd {
            scenario: &scenario.name,
            timing,
            counters: barrier.counters(),
            recorded_messages: messages,
            rejoined: &stepping.rejoined,
            security_refused: hopswarm_ros::security::refusals::count(),
            last_metrics: stepping.last_metrics,
        };
        let summary = summary::summary(&world, &end);
        std::fs::write(path, serde_json::to_string_pretty(&summary)?)
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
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

impl Endpoints {
    /// Every topic the world writes or reads, in the order their recording channels are
    /// numbered; the terrain's marker for the static scene of a rigid-body run.
    async fn create(
        node: &mut Node,
        rec: &mut Rec,
        world: &World,
        scenario: &Scenario,
        args: &Args,
    ) -> anyhow::Result<(Endpoints, Answers, Option<Marker>)> {
        let n = world.lander_count();
        let (mut ticks, mut odoms, mut imus, mut statuses) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let (mut landers, mut action_channels) = (Vec::new(), Vec::new());
        for i in 0..n {
            let id = i as LanderId;
            ticks.push(out::<LanderTick>(node, rec, &names::tick(id), qos::LOCKSTEP)?);
            odoms.push(out::<Odometry>(node, rec, &names::odom(id), qos::TELEMETRY)?);
            if world.rigid().is_some() {
                imus.push(out::<Imu>(node, rec, &names::imu(id), qos::TELEMETRY)?);
                statuses.push(out::<LanderStatus>(node, rec, &names::status(id), qos::TELEMETRY)?);
            }
            landers.push(hopswarm_ros::subscription::<LanderAction>(node, &names::action(id), qos::LOCKSTEP)?);
            action_channels.push(rec.channel::<LanderAction>(&names::action(id), qos::LOCKSTEP)?);
            tokio::task::yield_now().await; // let the spinner drain the status events
        }
        let ms_tick = out::<MothershipTick>(node, rec, names::MOTHERSHIP_TICK, qos::LOCKSTEP)?;
        let mothership = hopswarm_ros::subscription::<MothershipAction>(node, names::MOTHERSHIP_ACTION, qos::LOCKSTEP)?;
        let ms_channel = rec.channel::<MothershipAction>(names::MOTHERSHIP_ACTION, qos::LOCKSTEP)?;
        let clock = out::<Clock>(node, rec, names::CLOCK, qos::CLOCK)?;
        let tf = out::<TFMessage>(node, rec, names::TF, qos::TF)?;
        let metrics = out::<SwarmMetrics>(node, rec, names::METRICS, qos::TELEMETRY)?;
        let markers = out::<MarkerArray>(node, rec, names::MARKERS, qos::TELEMETRY)?;
        let diagnostics = out::<DiagnosticArray>(node, rec, names::DIAGNOSTICS, qos::TELEMETRY)?;
        let (scene, marker) = match world.rigid() {
            Some(_) => (
                Some((
                    out::<TFMessage>(node, rec, names::TF_STATIC, qos::TF_STATIC)?,
                    out::<Marker>(node, rec, names::ASTEROID_MESH, qos::LATCHED)?,
                )),
                Some(terrain_marker(world, scenario, args)?),
            ),
            None => (None, None),
        };
        let impact = match world.impact() {
            Some(_) => Some((
                out::<ImpactEvent>(node, rec, names::IMPACT_EVENT, qos::LATCHED)?,
                out::<ImpactStatus>(node, rec, names::IMPACT_STATUS, qos::TELEMETRY)?,
                out::<Marker>(node, rec, names::IMPACT_EJECTA, qos::TELEMETRY)?,
            )),
            None => None,
        };
        let eps = Endpoints {
            ticks,
            odoms,
            imus,
            statuses,
            action_channels,
            ms_tick,
            ms_channel,
            clock,
            tf,
            metrics,
            markers,
            diagnostics,
            scene,
            impact,
        };
        Ok((eps, Answers { landers, mothership }, marker))
    }

    /// Publish and record one message of the run (answers are recorded only).
    fn write(&self, rec: &mut Rec, (t, msg): Stamped) -> anyhow::Result<()> {
        let missing = |what: &str| anyhow::anyhow!("no {what} endpoints in this run");
        let lander = |id: LanderId| usize::from(id);
        match msg {
            Msg::Clock(m) => self.clock.send(rec, t, m),
            Msg::Tick(id, m) => self.ticks[lander(id)].send(rec, t, m),
            Msg::MothershipTick(m) => self.ms_tick.send(rec, t, m),
            Msg::Action(id, m) => rec.write(self.action_channels[lander(id)], t, &m),
            Msg::MothershipAction(m) => rec.write(self.ms_channel, t, &m),
            Msg::Tf(m) => self.tf.send(rec, t, m),
            Msg::Odom(id, m) => self.odoms[lander(id)].send(rec, t, m),
            Msg::Imu(id, m) => self.imus[lander(id)].send(rec, t, m),
            Msg::Status(id, m) => self.statuses[lander(id)].send(rec, t, m),
            Msg::Metrics(m) => self.metrics.send(rec, t, m),
            Msg::Markers(m) => self.markers.send(rec, t, m),
            Msg::Diagnostics(m) => self.diagnostics.send(rec, t, m),
            Msg::TfStatic(m) => self.scene.as_ref().ok_or_else(|| missing("scene"))?.0.send(rec, t, m),
            Msg::Mesh(m) => self.scene.as_ref().ok_or_else(|| missing("scene"))?.1.send(rec, t, m),
            Msg::ImpactEvent(m) => self.impact.as_ref().ok_or_else(|| missing("impact"))?.0.send(rec, t, m),
            Msg::ImpactStatus(m) => self.impact.as_ref().ok_or_else(|| missing("impact"))?.1.send(rec, t, m),
            Msg::Ejecta(m) => self.impact.as_ref().ok_or_else(|| missing("impact"))?.2.send(rec, t, m),
        }
    }

    fn write_all(&self, rec: &mut Rec, msgs: Vec<Stamped>) -> anyhow::Result<()> {
        msgs.into_iter().try_for_each(|m| self.write(rec, m))
    }

    /// Tell lander `id` the run is over for it (not recorded).
    async fn shutdown_tick(&self, world: &World, id: LanderId) {
        let mut tick = world.lander_tick(id);
        tick.shutdown = true;
        let _ = self.ticks[usize::from(id)].publisher.async_publish(convert::tick_to_wire(&tick)).await;
    }

    /// Tell every node the run is over (also after a signal, so they exit at once).
    async fn shutdown(&self, world: &World) {
        for id in world.expected_landers() {
            self.shutdown_tick(world, id).await;
        }
        let mut mt = world.mothership_tick();
        mt.shutdown = true;
        let _ = self.ms_tick.publisher.async_publish(convert::ms_tick_to_wire(&mt)).await;
    }
}

/// Forward every answer into one queue, from the start: each lander says it is ready with a
/// JOIN_STEP answer before its first tick.
fn forward(answers: Answers) -> (Vec<tokio::task::JoinHandle<()>>, mpsc::UnboundedReceiver<Inbound>) {
    let (tx, rx) = mpsc::unbounded_channel::<Inbound>();
    let mut forwarders = Vec::new();
    for (i, sub) in answers.landers.into_iter().enumerate() {
        let tx = tx.clone();
        forwarders.push(tokio::spawn(async move {
            let mut s = Box::pin(sub.async_stream());
            while let Some(r) = s.next().await {
                let m = match r {
                    Ok((msg, info)) => Inbound::Lander { id: i as LanderId, msg, writer: info.publisher_gid() },
                    Err(_) => Inbound::LanderUnreadable { id: i as LanderId },
                };
                if tx.send(m).is_err() {
                    break;
                }
            }
        }));
    }
    let ms_sub = answers.mothership;
    forwarders.push(tokio::spawn(async move {
        let mut s = Box::pin(ms_sub.async_stream());
        while let Some(r) = s.next().await {
            if let Ok((msg, _)) = r {
                if tx.send(Inbound::Mothership { msg }).is_err() {
                    break;
                }
            }
        }
    }));
    (forwarders, rx)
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
    let n = eps.ticks.len();
    let deadline = Instant::now() + Duration::from_secs(scenario.lockstep.discovery_timeout_s);
    let mut discovery = Progress::new("discovery", "landers matched", n as u64, Cadence::Every5s, false);
    loop {
        let missing: Vec<usize> = (0..n)
            .filter(|&i| !barrier.is_ready(i) || eps.ticks[i].publisher.get_subscription_count(node) == 0)
            .collect();
        let ms_ok = barrier.mothership_ready() && eps.ms_tick.publisher.get_subscription_count(node) > 0;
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

/// What the stepping loop keeps between steps.
struct Stepping {
    /// The stepping bar (taken when it is finished).
    progress: Option<Progress>,
    rejoined: Vec<serde_json::Value>,
    telemetry: Telemetry,
    last_metrics: Option<hopswarm_world::SwarmMetrics>,
}

impl Stepping {
    /// One lockstep step: ticks out, the barrier, the answers recorded in lander-id order and
    /// applied, what the step changed said, the telemetry. False when a signal ended the run.
    #[allow(clippy::too_many_arguments)]
    async fn step(
        &mut self,
        world: &mut World,
        eps: &Endpoints,
        rec: &mut Rec,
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
        }
        eps.write_all(rec, telemetry)?;
        if k % FLUSH_EVERY == FLUSH_EVERY - 1 {
            rec.flush()?;
        }
        self.last_metrics = Some(outcome.metrics);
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
                    // it is no longer ticked: tell its process the run is over for it
                    eps.shutdown_tick(world, *id).await;
                }
                None => {
                    say!("lander {id} lost at step {k} (no answer for {} steps)", scenario.lockstep.lost_after_missed)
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

/// The run's last lines: steps and rate, the final metrics, DDS Security's refusals.
#[allow(clippy::too_many_arguments)]
fn report_end(
    world: &World,
    scenario: &Scenario,
    args: &Args,
    barrier: &Barrier<Gid, Accepted>,
    stepping: &Stepping,
    timing: &Timing,
    messages: Option<u64>,
    secure: bool,
) {
    say!(
        "{}/{} steps in {:.2} s ({:.0} steps/s) after {:.1} s discovery{}",
        timing.steps,
        scenario.steps,
        timing.loop_s,
        timing.rate(),
        timing.discovery_s,
        match (&args.record, messages) {
            (Some(p), Some(m)) => format!("; recorded {m} messages to {}", p.display()),
            _ => String::new(),
        }
    );
    if let Some(m) = &stepping.last_metrics {
        say!(
            "final coverage {:.3} (±{:.1e}), mean degree {:.2}, min degree {}, {} component(s), {} lost, {} rejected",
            m.coverage,
            m.coverage_error,
            m.mean_degree,
            m.min_degree,
            m.components,
            world.lost_landers().len(),
            barrier.counters().rejected_total()
        );
    }
    if secure {
        say!(
            "secure run; DDS Security refused {} participant(s) or attempt(s)",
            hopswarm_ros::security::refusals::count()
        );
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
