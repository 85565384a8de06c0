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
//! input, 3 when the crash test hook fires (`--crash-at-step`).

use anyhow::Context as _;
use clap::Parser;
use hopswarm_msgs::lander_msgs::{LanderAction, LanderTick};
use hopswarm_proto::LanderId;
use hopswarm_ros::console::say;
use hopswarm_ros::follower::{self, Ended, LinkSpec};
use hopswarm_ros::security::Enclave;
use hopswarm_ros::{follower_config, names, End, NodeArgs, NodeError, Role};
use hopswarm_scenario::Scenario;
use hopswarm_views::roles::{Hooks, LanderRole};
use std::sync::Arc;
use std::time::Duration;

#[derive(Parser, Debug)]
#[command(version, about = "Landers of a hopswarm swarm, as ROS 2 nodes (one per process, or several with --ids)")]
struct Args {
    #[command(flatten)]
    node: NodeArgs,
    /// This process's lander id, 0..landers.
    #[arg(long, required_unless_present = "ids", conflicts_with = "ids")]
    id: Option<u32>,
    /// Host several landers in this process (one DDS participant, one node each): a list of ids
    /// and ranges, e.g. `0-31` or `0-3,8,10-12`.
    #[arg(long)]
    ids: Option<String>,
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
    let node = args.node.clone();
    hopswarm_ros::run_node(
        &node,
        None,
        move |scenario| {
            let file = args.node.scenario.display().to_string();
            let ids = names::hosted_ids(args.ids.as_deref(), args.id, scenario.landers, &file, &scenario.name)
                .map_err(NodeError::input)?;
            let enclave = Enclave::for_landers(&ids).context("no lander to host").map_err(NodeError::input)?;
            let enclave = hopswarm_ros::enclave(args.node.keystore.as_deref(), &enclave)?;
            let body =
                hopswarm_terrain_io::load_body_model(&scenario, &args.node.scenario).map_err(NodeError::input)?;
            Ok((args, Arc::new(scenario), ids, enclave, body))
        },
        |(args, scenario, ids, enclave, body)| async move {
            Ok(run(&args, scenario, &ids, enclave.as_deref(), body).await?)
        },
    )
}

async fn run(
    args: &Args,
    scenario: Arc<Scenario>,
    ids: &[LanderId],
    enclave: Option<&std::path::Path>,
    body: Option<Arc<hopswarm_onboard::BodyModel>>,
) -> anyhow::Result<End> {
    let domain = hopswarm_ros::domain_id(args.node.domain)?;
    let who = Enclave::for_landers(ids).context("no lander to host")?.to_string();
    let specs: Vec<LinkSpec> = ids
        .iter()
        .map(|&id| LinkSpec {
            namespace: names::lander_ns(id),
            node: "lander",
            tick: names::tick(id),
            action: names::action(id),
        })
        .collect();
    let (ctx, links) =
        follower::connect::<LanderTick, LanderAction>(&who, &scenario, domain, enclave, Role::Landers, &specs).await?;
    if ids.len() > 1 {
        say(format_args!("hosting {} landers ({}..={}) on one participant", ids.len(), ids[0], ids[ids.len() - 1]));
    }
    let hooks = Hooks { nan_from_step: args.nan_from_step, crash_at_step: args.crash_at_step, rejoin: args.rejoin };
    let stop = tokio::sync::watch::channel(false);
    let mut tasks = tokio::task::JoinSet::new();
    for (&id, link) in ids.iter().zip(links) {
        let (scenario, mut stopped, body) = (scenario.clone(), stop.1.clone(), body.clone());
        let stopped = async move {
            let _ = stopped.wait_for(|s| *s).await;
        };
        tasks.spawn(async move {
            let mut role = LanderRole::new(id, &scenario, body, hooks);
            link.follow(&mut role, follower_config(&scenario, true), stopped).await
        });
    }
    // A shutdown signal stops every hosted lander.
    let signal = tokio::spawn(async move {
        hopswarm_ros::shutdown_signal().await;
        let _ = stop.0.send(true);
    });
    let mut failures = Vec::new();
    while let Some(r) = tasks.join_next().await {
        match r {
            Ok(Ok(Ended::Over)) => {}
            // the crash test hook: the process dies now, as a crashed one does, with no goodbye
            // from the participant or any hosted lander
            Ok(Ok(Ended::Crash)) => std::process::exit(i32::from(End::Crashed.code())),
            Ok(Err(e)) => failures.push(e),
            Err(e) => failures.push(anyhow::anyhow!("a lander task failed: {e}")),
        }
    }
    signal.abort();
    // let the last actions' acknowledgements and the participant's goodbye go out
    tokio::time::sleep(Duration::from_millis(50)).await;
    drop(ctx);
    match failures.len() {
        0 => Ok(End::Complete),
        1 => Err(failures.remove(0)),
        k => Err(failures.remove(0).context(format!("and {} more of the {} hosted landers failed", k - 1, ids.len()))),
    }
}
