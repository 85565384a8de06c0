//! The world's lockstep loop over ROS 2, with recording: DDS in, [`WorldRole`] fed, what it
//! returns published, recorded and said.

use crate::Args;
use anyhow::Context as _;
use hopswarm_msgs::visualization_msgs::Marker;
use hopswarm_record::{Background, Recorder};
use hopswarm_ros::console::{Cadence, Progress};
use hopswarm_ros::events::Events;
use hopswarm_ros::sim_services::SimServer;
use hopswarm_ros::world_io::{forward, metadata, Endpoints, Inbound};
use hopswarm_ros::End;
use hopswarm_views::outbox;
use hopswarm_views::summary::{self, Timing};
use hopswarm_views::world_role::WorldRole;
use hopswarm_world::World;
use ros2_client::{Gid, Node};
use std::time::{Duration, Instant};
use tokio::sync::mpsc;

/// The run: endpoints, discovery, the steps, the end. `scene` is the terrain's shape, written
/// once when stepping starts.
pub async fn run(
    args: Args,
    enclave: Option<std::path::PathBuf>,
    mut world: World,
    scene: Option<Marker>,
    launched: Instant,
) -> anyhow::Result<End> {
    let domain = hopswarm_ros::domain_id(args.node.domain)?;
    let events = Events::create(args.events.as_deref())?;
    let mut rec = Background::new(match &args.record {
        Some(p) => Some(Recorder::create(p, &metadata(world.scenario()))?),
        None => None,
    });
    let ctx = hopswarm_ros::secure_context(domain, enclave.as_deref(), hopswarm_ros::Role::World)?;
    let mut node = hopswarm_ros::node_with_rosout(&ctx, "/", "world")?;
    // what the world says and warns goes to /rosout too, until this is dropped (before the node)
    let rosout = hopswarm_ros::console::rosout(&node);
    // Spin from the start: the spinner drains the participant's status events (the matches the
    // discovery wait counts), and RustDDS drops them once 2048 are queued, which a swarm of
    // 127 landers matching while the world still creates its endpoints would exceed.
    let spinner = node.spinner().context("node spinner")?;
    let spin = tokio::spawn(spinner.spin());
    let (eps, answers) = Endpoints::create(&mut node, &mut rec, &world).await?;
    // DDS Security: no enrolment may call the services yet (the world's permissions cover none)
    let mut sim = match enclave {
        None => SimServer::start(&mut node, &world, args.start_paused)?,
        Some(_) => SimServer::off(&world),
    };
    rec.start()?;
    let (forwarders, mut rx) = forward(answers);
    let mut stepping = Stepping { role: WorldRole::new(&world), progress: None, events };
    let mut stop = Box::pin(hopswarm_ros::shutdown_signal());
    let started = Instant::now();
    let bar = tokio::select! {
        r = discover(&node, &eps, &mut stepping.role, &mut rx, &mut sim, &mut world, domain) => r?,
        _ = &mut stop => return Ok(End::Signalled),
    };
    let (discovery_s, ready_s) = (started.elapsed().as_secs_f64(), launched.elapsed().as_secs_f64());
    let n = world.lander_count();
    bar.finish(format_args!(
        "all {n} landers and the mothership matched in {discovery_s:.1} s ({ready_s:.1} s after the world started); \
         stepping"
    ));
    eps.write_all(&mut rec, outbox::scene(&world, scene, outbox::Layout::CURRENT))?;
    sim.started();
    stepping.events.emit("stepping", serde_json::json!({ "landers": n }));
    stepping.progress = Some(Progress::new("stepping", "steps", world.scenario().steps, Cadence::Tenths, true));
    if args.start_paused {
        hopswarm_ros::console::say("paused at step 0 (--start-paused)");
    }
    let loop_started = Instant::now();
    let (signalled, paused) = match stepping.run(&mut world, &eps, &mut rec, &mut rx, &mut sim, &mut stop).await {
        Ok(ended) => ended,
        Err(e) => {
            // the followers are told and the recording is finished before the error is said
            sim.stop(&world).await;
            eps.shutdown(&world).await;
            rec.finish().context("finishing the recording")?;
            return Err(e);
        }
    };
    let (quit, services_refused) = (sim.control.quitting(), sim.refused());
    sim.stop(&world).await;
    let (paused_s, loop_s) = (paused.as_secs_f64(), (loop_started.elapsed() - paused).as_secs_f64());
    if let Some(bar) = stepping.progress.take() {
        bar.finish("");
    }
    eps.shutdown(&world).await;
    let messages = rec.finish().context("finishing the recording")?;
    let steps = world.step();
    stepping.events.emit("end", serde_json::json!({ "steps": steps, "signalled": signalled, "quit": quit }));
    let timing = Timing { discovery_s, ready_s, loop_s, paused_s, steps };
    report(&world, &args, &stepping.role, timing, messages, enclave.is_some(), services_refused)?;
    // Let the shutdown ticks go out before the participant says goodbye.
    tokio::time::sleep(Duration::from_millis(300)).await;
    for f in forwarders {
        f.abort();
        let _ = f.await; // the subscriptions drop with their tasks, before the participant
    }
    spin.abort();
    let _ = spin.await; // its readers and writers drop with it, before the participant
    drop(eps);
    drop(rosout);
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
    role: &mut WorldRole<Gid>,
    rx: &mut mpsc::UnboundedReceiver<Inbound>,
    sim: &mut SimServer,
    world: &mut World,
    domain: u16,
) -> anyhow::Result<Progress> {
    let n = eps.landers();
    let timeout_s = world.scenario().lockstep.discovery_timeout_s;
    let deadline = Instant::now() + Duration::from_secs(timeout_s);
    let mut discovery = Progress::new("discovery", "landers matched", n as u64, Cadence::Every5s, false);
    loop {
        let missing: Vec<usize> = (0..n).filter(|&i| !role.is_ready(i) || !eps.lander_matched(node, i)).collect();
        let ms_ok = role.mothership_ready() && eps.mothership_matched(node);
        let found = n - missing.len();
        discovery.set(found as u64, if ms_ok { ", the mothership" } else { "" });
        if missing.is_empty() && ms_ok {
            return Ok(discovery);
        }
        if Instant::now() > deadline {
            let list: Vec<String> = missing.iter().take(20).map(|i| i.to_string()).collect();
            anyhow::bail!(
                "only {found}/{n} landers{} appeared within lockstep.discovery_timeout_s = {timeout_s} s on domain \
                 {domain}; missing: {}{}",
                if ms_ok { " and the mothership" } else { " (and no mothership)" },
                list.join(", "),
                if missing.len() > 20 { ", ..." } else { "" }
            );
        }
        tokio::select! {
            m = rx.recv() => role.discovering(m.context("all subscriptions closed")?),
            // (nothing is set before stepping starts: no state to record)
            call = sim.next() => if let Some(call) = call { let _ = sim.answer(world, call); },
            _ = tokio::time::sleep(Duration::from_millis(100)) => {}
        }
    }
}

/// The run's last lines, and `summary.json` when asked for.
fn report(
    world: &World,
    args: &Args,
    role: &WorldRole<Gid>,
    timing: Timing,
    messages: Option<u64>,
    secure: bool,
    service_requests_refused: u64,
) -> anyhow::Result<()> {
    let scenario = world.scenario();
    let end = summary::RunEnd {
        scenario: &scenario.name,
        timing,
        counters: role.counters(),
        recorded_messages: messages,
        rejoined: role.rejoined(),
        security_refused: hopswarm_ros::security::refusals::count(),
        service_requests_refused,
        last_metrics: role.last_metrics(),
    };
    let recorded_to = args.record.as_deref().map(|p| p.display().to_string());
    for line in summary::end_lines(world, &end, scenario.steps, recorded_to.as_deref(), secure) {
        hopswarm_ros::console::say(format_args!("{line}"));
    }
    if let Some(path) = &args.summary {
        std::fs::write(path, serde_json::to_string_pretty(&summary::summary(world, &end))?)
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    Ok(())
}

/// What the stepping loop keeps between steps.
struct Stepping {
    role: WorldRole<Gid>,
    /// The stepping bar (taken when it is finished).
    progress: Option<Progress>,
    /// `--events`: the run's phases as JSON lines.
    events: Events,
}

impl Stepping {
    /// Step until the run is over, a quit call or a signal; paused, answer the calls between
    /// steps and hold the followers (so that none takes the pause for a lost world). Whether a
    /// signal ended it, and how long it was paused.
    async fn run(
        &mut self,
        world: &mut World,
        eps: &Endpoints,
        rec: &mut Background,
        rx: &mut mpsc::UnboundedReceiver<Inbound>,
        sim: &mut SimServer,
        stop: &mut std::pin::Pin<Box<impl std::future::Future<Output = ()>>>,
    ) -> anyhow::Result<(bool, Duration)> {
        let mut next_hold = tokio::time::Instant::now();
        let mut paused = Duration::ZERO;
        loop {
            // the calls that came during the last step are answered between steps
            eps.write_all(rec, sim.answer_waiting(world))?;
            if world.is_done() || sim.control.quitting() {
                return Ok((false, paused));
            }
            if !sim.control.may_step() {
                let since = Instant::now();
                tokio::select! {
                    call = sim.next() => if let Some(m) = call.and_then(|call| sim.answer(world, call)) {
                        eps.write(rec, m)?;
                    },
                    _ = tokio::time::sleep_until(next_hold) => {
                        eps.hold(world).await;
                        next_hold = tokio::time::Instant::now() + hopswarm_lockstep::Follower::POLL;
                    }
                    _ = &mut *stop => return Ok((true, paused + since.elapsed())),
                }
                paused += since.elapsed();
                continue;
            }
            if !self.step(world, eps, rec, rx, stop).await? {
                return Ok((true, paused));
            }
            sim.stepped(world);
            next_hold = tokio::time::Instant::now() + hopswarm_lockstep::Follower::POLL;
        }
    }

    /// One lockstep step: ticks out, the answers collected until the barrier has them all or
    /// the timeout, the step integrated, what it wrote recorded and what it said said. False
    /// when a signal ended the run.
    async fn step(
        &mut self,
        world: &mut World,
        eps: &Endpoints,
        rec: &mut Background,
        rx: &mut mpsc::UnboundedReceiver<Inbound>,
        stop: &mut std::pin::Pin<Box<impl std::future::Future<Output = ()>>>,
    ) -> anyhow::Result<bool> {
        let k = world.step();
        eps.write_all(rec, self.role.begin_step(world))?;
        let timeout = Duration::from_millis(world.scenario().lockstep.timeout_ms);
        let mut notes = Vec::new();
        let deadline = tokio::time::Instant::now() + timeout;
        // a signal is seen every step, also when nothing is waited for (all landers lost)
        tokio::select! {
            biased;
            _ = &mut *stop => return Ok(false),
            _ = std::future::ready(()) => {}
        }
        while self.role.waiting() {
            let msg = tokio::select! {
                m = tokio::time::timeout_at(deadline, rx.recv()) => match m {
                    Err(_) => break, // the step's timeout
                    Ok(None) => {
                        eps.act(world, notes, &mut self.events).await;
                        anyhow::bail!("all subscriptions closed");
                    }
                    Ok(Some(m)) => m,
                },
                _ = &mut *stop => {
                    eps.act(world, notes, &mut self.events).await;
                    return Ok(false);
                }
            };
            self.role.inbound(world, msg, &mut notes);
        }
        let out = self.role.end_step(world, &mut notes);
        eps.act(world, notes, &mut self.events).await;
        eps.write_all(rec, out?)?;
        if k % FLUSH_EVERY == FLUSH_EVERY - 1 {
            rec.flush()?;
        }
        if (k + 1).is_multiple_of((world.scenario().steps / 10).max(1)) {
            self.events.emit("step", serde_json::json!({ "step": k + 1 }));
        }
        if let (Some(bar), Some(m)) = (&mut self.progress, self.role.last_metrics()) {
            bar.set(
                k + 1,
                format_args!(", coverage {:.3}, degree {:.2} (min {})", m.coverage, m.mean_degree, m.min_degree),
            );
        }
        Ok(true)
    }
}

/// The recording is flushed every this many steps.
const FLUSH_EVERY: u64 = 50;
