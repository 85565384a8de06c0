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
use hopswarm_msgs::lander_msgs::{LanderAction, LanderTick};
use hopswarm_proto::LanderId;
use hopswarm_ros::console::say;
use hopswarm_ros::security::Enclave;
use hopswarm_ros::{follower, follower_config, names, qos, End, NodeError};
use hopswarm_scenario::Scenario;
use hopswarm_views::roles::{Hooks, LanderRole};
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

fn main() -> std::process::ExitCode {
    let args = Args::parse();
    let file = args.scenario.clone();
    hopswarm_ros::run_node(
        None,
        &file,
        move |scenario| {
            let ids = match (&args.ids, args.id) {
                (Some(spec), _) => names::parse_ids(spec, scenario.landers),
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
            let enclave = hopswarm_ros::enclave(args.keystore.as_deref(), &enclave)?;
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
    let mut role = LanderRole::new(id, scenario, hooks);
    let (tick, action) = (names::tick(id), names::action(id));
    let stop = async move {
        let _ = stopped.wait_for(|s| *s).await;
    };
    let config = follower_config(scenario, true);
    let known = || follower::world_known(&node, &tick, &action);
    if follower::follow(&mut role, config, &ticks, &actions, known, stop).await? == follower::Ended::Crash {
        std::process::exit(3); // the crash test hook: no goodbye
    }
    drop(actions);
    drop(ticks);
    drop(node);
    Ok(())
}
