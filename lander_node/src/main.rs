//! `lander_node`: landers as ROS 2 nodes (`/lander_NNN/lander`), one per process by default.
//!
//! Each lander node subscribes to nothing but its own `/lander_NNN/tick`, runs the lander core
//! ([`hopswarm_onboard::Onboard`]: the planner, and in the rigid-body model the attitude control and
//! hop sequencer) on each tick, and answers on `/lander_NNN/action`. All it knows of the other
//! landers is the beacons the world delivered in the tick. Time comes from the tick, never from
//! the wall clock.
//!
//! `--ids 0-31` hosts several landers in one process (the shared-process mode): one DDS
//! participant, and still one ROS 2 node per lander in its own namespace, each on its own task,
//! as ROS 2 composition does. One host gives at most about 120 DDS participants per domain, so
//! this is how a host runs the genotype's 127 landers. A lander's behaviour does not depend on
//! how it is hosted.
//!
//! Exit codes: 0 at the end of the run, 1 on a runtime failure (the world vanished), 2 on bad
//! input.

use clap::Parser;
use hopswarm_lockstep::{Follower, Idle};
use hopswarm_msgs::lander_msgs::{LanderAction, LanderTick};
use hopswarm_onboard::Onboard;
use hopswarm_proto::{LanderId, JOIN_STEP};
use hopswarm_ros::console::say;
use hopswarm_ros::security::Enclave;
use hopswarm_ros::{convert, follower, follower_config, names, qos, End, NodeError};
use hopswarm_scenario::Scenario;
use ros2_client::{Node, Publisher, Subscription};
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

#[derive(Parser, Debug)]
#[command(version, about = "Landers of a hopswarm swarm, as ROS 2 nodes (one per process, or several with --ids)")]
struct Args {
    /// The scenario file (the same one every process of the run reads).
    #[arg(long)]
    scenario: PathBuf,
    /// This process's lander id, 0..landers.
    #[arg(long, required_unless_present = "ids", conflicts_with = "ids")]
    id: Option<u32>,
    /// Host several landers in this process (one DDS participant, one node each): a list of ids
    /// and ranges, e.g. `0-31` or `0-3,8,10-12`.
    #[arg(long)]
    ids: Option<String>,
    /// ROS domain id (default: ROS_DOMAIN_ID, else 0).
    #[arg(long)]
    domain: Option<u16>,
    /// Run with DDS Security: the keystore made by `hopswarm keys init` (this node uses its
    /// enrolled enclave, `enclaves/hopswarm/lander_NNN (or landers_AAA-BBB with --ids)`). Without it the node runs open.
    #[arg(long)]
    keystore: Option<PathBuf>,
    /// Rejoin a run in progress (a restarted lander the world counted lost): ask the world
    /// every half second until it ticks this lander again. The lander starts afresh from what
    /// the world's ticks tell it.
    #[arg(long)]
    rejoin: bool,
    /// Test hook: from this step on, answer with a NaN force (a broken lander), so tests can
    /// check that the world rejects and counts such answers.
    #[arg(long, hide = true)]
    nan_from_step: Option<u64>,
    /// Test hook: crash (exit code 3, no goodbye) on receiving the tick of this step.
    #[arg(long, hide = true)]
    crash_at_step: Option<u64>,
}

/// Parse `--ids`: comma-separated ids and inclusive ranges, each below `landers`; the result is
/// ascending and without repeats.
fn parse_ids(spec: &str, landers: u16) -> Result<Vec<LanderId>, String> {
    let mut ids = Vec::new();
    for part in spec.split(',').map(str::trim) {
        let num = |s: &str| -> Result<u32, String> {
            s.trim().parse::<u32>().map_err(|_| format!("--ids {spec:?}: {s:?} is not a lander id"))
        };
        let (a, b) = match part.split_once('-') {
            Some((a, b)) => (num(a)?, num(b)?),
            None => (num(part)?, num(part)?),
        };
        if a > b {
            return Err(format!("--ids {spec:?}: range {part} is empty"));
        }
        if b >= u32::from(landers) {
            return Err(format!("--ids {spec:?}: lander {b} is out of range (allowed: 0..={})", landers - 1));
        }
        ids.extend((a..=b).map(|i| i as LanderId));
    }
    ids.sort_unstable();
    ids.dedup();
    Ok(ids)
}

fn main() -> std::process::ExitCode {
    let args = Args::parse();
    hopswarm_ros::run_node(
        None,
        move || {
            let scenario = hopswarm_ros::load_scenario(&args.scenario)?;
            let ids = match (&args.ids, args.id) {
                (Some(spec), _) => parse_ids(spec, scenario.landers),
                (None, Some(id)) if id < u32::from(scenario.landers) => Ok(vec![id as LanderId]),
                (None, id) => Err(format!(
                    "--id {} is not a lander of {} (scenario `{}` has ids 0..={})",
                    id.unwrap_or_default(),
                    args.scenario.display(),
                    scenario.name,
                    scenario.landers - 1
                )),
            }
            .map_err(|e| NodeError::input(anyhow::anyhow!(e)))?;
            let enclave = Enclave::for_landers(&ids).expect("parse_ids gives at least one id");
            let enclave =
                hopswarm_ros::security::enclave_dir(args.keystore.as_deref(), &enclave).map_err(NodeError::input)?;
            Ok((args, Arc::new(scenario), ids, enclave))
        },
        |(args, scenario, ids, enclave)| async move {
            run(&args, scenario, &ids, enclave.as_deref()).await?;
            Ok(End::Complete)
        },
    )
}

/// One hosted lander's ROS side.
struct Endpoints {
    ticks: Subscription<LanderTick>,
    actions: Publisher<LanderAction>,
    node: Node,
}

/// Test hooks, the same for every lander of the process.
#[derive(Clone, Copy)]
struct Hooks {
    nan_from_step: Option<u64>,
    crash_at_step: Option<u64>,
    rejoin: bool,
}

/// A participant on `domain` and the hosted landers' nodes and endpoints.
fn connect(
    domain: u16,
    enclave: Option<&std::path::Path>,
    ids: &[LanderId],
) -> anyhow::Result<(ros2_client::Context, Vec<Endpoints>)> {
    let ctx = hopswarm_ros::secure_context(domain, enclave, hopswarm_ros::Role::Landers)?;
    let mut endpoints = Vec::with_capacity(ids.len());
    for &id in ids {
        let mut node = hopswarm_ros::node(&ctx, &names::lander_ns(id), "lander")?;
        let ticks = hopswarm_ros::subscription::<LanderTick>(&mut node, &names::tick(id), qos::LOCKSTEP)?;
        let actions = hopswarm_ros::publisher::<LanderAction>(&mut node, &names::action(id), qos::LOCKSTEP)?;
        // No spinner: it would add ros2-client's own /clock reader, and a lander needs no graph
        // events. The node subscribes to its tick and nothing else.
        endpoints.push(Endpoints { ticks, actions, node });
    }
    Ok((ctx, endpoints))
}

async fn run(
    args: &Args,
    scenario: Arc<Scenario>,
    ids: &[LanderId],
    enclave: Option<&std::path::Path>,
) -> anyhow::Result<()> {
    let domain = hopswarm_ros::domain_id(args.domain)?;
    let limit = Duration::from_secs(scenario.lockstep.discovery_timeout_s + 30);
    let who = format!("{} on domain {domain}", Enclave::for_landers(ids).expect("ids"));
    let seen = |(_, eps): &(_, Vec<Endpoints>)| {
        ids.iter().zip(eps).all(|(&id, ep)| ep.node.publisher_count(&names::tick(id)) > 0)
    };
    let (ctx, endpoints) =
        hopswarm_ros::connect_follower(&who, enclave.is_some(), limit, || connect(domain, enclave, ids), seen).await?;
    if ids.len() > 1 {
        say(format_args!("hosting {} landers ({}..={}) on one participant", ids.len(), ids[0], ids[ids.len() - 1]));
    }
    let hooks = Hooks { nan_from_step: args.nan_from_step, crash_at_step: args.crash_at_step, rejoin: args.rejoin };
    let stop = tokio::sync::watch::channel(false);
    let mut tasks = tokio::task::JoinSet::new();
    for (&id, ep) in ids.iter().zip(endpoints) {
        let scenario = scenario.clone();
        let stopped = stop.1.clone();
        tasks.spawn(async move { fly(id, ep, &scenario, hooks, stopped).await });
    }
    // A shutdown signal stops every hosted lander.
    let signal = tokio::spawn(async move {
        hopswarm_ros::shutdown_signal().await;
        let _ = stop.0.send(true);
    });
    let mut failures = Vec::new();
    while let Some(r) = tasks.join_next().await {
        match r {
            Ok(Ok(())) => {}
            Ok(Err(e)) => failures.push(e),
            Err(e) => failures.push(anyhow::anyhow!("a lander task failed: {e}")),
        }
    }
    signal.abort();
    // let the last actions' acknowledgements and the participant's goodbye go out
    tokio::time::sleep(Duration::from_millis(50)).await;
    drop(ctx);
    match failures.len() {
        0 => Ok(()),
        1 => Err(failures.remove(0)),
        k => Err(failures.remove(0).context(format!("and {} more of the {} hosted landers failed", k - 1, ids.len()))),
    }
}

/// One lander's loop: tick in, action out, until the world says the run is over.
async fn fly(
    id: LanderId,
    ep: Endpoints,
    scenario: &Scenario,
    hooks: Hooks,
    mut stopped: tokio::sync::watch::Receiver<bool>,
) -> anyhow::Result<()> {
    let Endpoints { ticks, actions, node } = ep;
    let mut role = Lander {
        id,
        who: format!("lander {id}"),
        onboard: Onboard::new(id, scenario),
        killed: hopswarm_scenario::faults::killed_landers(scenario),
        scenario,
        hooks,
    };
    let (tick, action) = (names::tick(id), names::action(id));
    let stop = async move {
        let _ = stopped.wait_for(|s| *s).await;
    };
    let config = follower_config(scenario, true);
    let outcome =
        follower::follow(&mut role, config, &ticks, &actions, || follower::world_known(&node, &tick, &action), stop)
            .await;
    drop(actions);
    drop(ticks);
    drop(node);
    outcome
}

/// One lander's side of the lockstep: the onboard software on each tick.
struct Lander<'a> {
    id: LanderId,
    who: String,
    onboard: Onboard,
    killed: Vec<LanderId>,
    scenario: &'a Scenario,
    hooks: Hooks,
}

impl follower::Role for Lander<'_> {
    type Wire = LanderTick;
    type Tick = hopswarm_proto::LanderTick;
    type Action = LanderAction;

    fn who(&self) -> &str {
        &self.who
    }

    fn read(&self, wire: &LanderTick) -> Result<Self::Tick, String> {
        match convert::tick_from_wire(wire) {
            Ok(t) if t.lander_id == self.id => Ok(t),
            Ok(t) => Err(format!("tick addressed to lander {} rejected", t.lander_id)),
            Err(e) => Err(format!("malformed tick rejected: {e}")),
        }
    }

    fn step(tick: &Self::Tick) -> (u64, bool) {
        (tick.step, tick.shutdown)
    }

    fn join(&self) -> LanderAction {
        LanderAction { step: JOIN_STEP, lander_id: self.id, ..LanderAction::default() }
    }

    fn idle(&mut self, idle: &Idle, follower: &Follower) {
        match idle {
            Idle::Wait | Idle::AskToJoin
                if self.hooks.rejoin
                    && follower.last_step().is_none()
                    && follower.first_wait_so_far() == Follower::POLL =>
            {
                say(format_args!("{}: asking the world to rejoin the run", self.who));
            }
            Idle::AskToRejoin { first: true, silent, last_step } => say(format_args!(
                "{}: no tick for {:.1} s after step {last_step}; asking the world to rejoin",
                self.who,
                silent.as_secs_f64(),
            )),
            _ => {}
        }
    }

    fn ticked(&mut self, tick: &Self::Tick, first: bool, restart_after: Option<u64>) {
        if first && self.hooks.rejoin {
            say(format_args!("{}: rejoined, ticked again from step {}", self.who, tick.step));
        }
        // The world counted this lander lost and took it back: it starts afresh from what the
        // tick says, as a restarted process does (and as the twin and `hopswarm resim` replay a
        // rejoin).
        if let Some(last) = restart_after {
            say(format_args!(
                "{}: rejoined at step {} (last tick {last}); onboard software restarted",
                self.who, tick.step
            ));
            self.onboard = Onboard::new(self.id, self.scenario);
        }
    }

    fn answer(&mut self, tick: &Self::Tick) -> Option<LanderAction> {
        if self.hooks.crash_at_step.is_some_and(|s| tick.step >= s) {
            std::process::exit(3);
        }
        if hopswarm_scenario::faults::is_killed(self.scenario, &self.killed, self.id, tick.step) {
            say(format_args!("{}: failing at step {} as the scenario's [faults] say; stopping", self.who, tick.step));
            return None;
        }
        let mut action = self.onboard.step(tick);
        if self.hooks.nan_from_step.is_some_and(|s| tick.step >= s) {
            action.force_n = [f64::NAN, f64::INFINITY];
        }
        Some(convert::action_to_wire(&action, tick.time_ns))
    }
}

#[cfg(test)]
mod tests {
    use super::parse_ids;

    #[test]
    fn ids_are_lists_and_ranges_checked_against_the_swarm() {
        assert_eq!(parse_ids("0-3,8,10-11", 20).unwrap(), vec![0, 1, 2, 3, 8, 10, 11]);
        assert_eq!(parse_ids("5", 6).unwrap(), vec![5]);
        assert_eq!(parse_ids("3,1-3", 6).unwrap(), vec![1, 2, 3]);
        assert!(parse_ids("0-6", 6).unwrap_err().contains("lander 6 is out of range (allowed: 0..=5)"));
        assert!(parse_ids("4-2", 6).unwrap_err().contains("range 4-2 is empty"));
        assert!(parse_ids("a", 6).unwrap_err().contains("\"a\" is not a lander id"));
    }
}
