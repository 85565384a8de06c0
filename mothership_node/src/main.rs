//! `mothership_node`: the mission coordinator (`/mothership/mothership`).
//!
//! It takes part in the lockstep like a lander: `/mothership/tick` in, `/mothership/action`
//! out. It issues the scenario's mission at its step (the world relays it to every lander in
//! the next tick), collects the lander reports the world's channel delivered, and reports
//! landers the world counts lost. Exit codes: 0 at the end of the run, 1 runtime failure,
//! 2 bad input.

use clap::Parser;
use hopswarm_msgs::lander_msgs::{MothershipAction, MothershipTick};
use hopswarm_ros::security::Enclave;
use hopswarm_ros::{follower, names, qos};
use hopswarm_views::roles::MothershipRole;
use std::path::PathBuf;
use std::time::Duration;

#[derive(Parser, Debug)]
#[command(version, about = "The hopswarm mothership: mission coordinator, as a ROS 2 node")]
struct Args {
    /// The scenario file (the same one every process of the run reads).
    #[arg(long)]
    scenario: PathBuf,
    /// ROS domain id (default: ROS_DOMAIN_ID, else 0).
    #[arg(long)]
    domain: Option<u16>,
    /// Run with DDS Security: the keystore made by `hopswarm keys init` (this node uses its
    /// enrolled enclave, `enclaves/hopswarm/mothership`). Without it the node runs open.
    #[arg(long)]
    keystore: Option<PathBuf>,
}

fn main() -> std::process::ExitCode {
    let args = Args::parse();
    let file = args.scenario.clone();
    hopswarm_ros::run_node(
        None,
        &file,
        move |scenario| {
            let enclave = hopswarm_ros::enclave(args.keystore.as_deref(), &Enclave::Mothership)?;
            Ok((args, scenario, enclave))
        },
        |(args, scenario, enclave)| async move {
            run(args, scenario, enclave).await?;
            Ok(hopswarm_ros::End::Complete)
        },
    )
}

async fn run(args: Args, scenario: hopswarm_scenario::Scenario, enclave: Option<PathBuf>) -> anyhow::Result<()> {
    let domain = hopswarm_ros::domain_id(args.domain)?;
    let connect = || -> anyhow::Result<_> {
        let ctx = hopswarm_ros::secure_context(domain, enclave.as_deref(), hopswarm_ros::Role::Mothership)?;
        let mut node = hopswarm_ros::node(&ctx, names::MOTHERSHIP_NS, "mothership")?;
        let ticks = hopswarm_ros::subscription::<MothershipTick>(&mut node, names::MOTHERSHIP_TICK, qos::LOCKSTEP)?;
        let actions = hopswarm_ros::publisher::<MothershipAction>(&mut node, names::MOTHERSHIP_ACTION, qos::LOCKSTEP)?;
        Ok((ctx, node, ticks, actions))
    };
    let limit = Duration::from_secs(scenario.lockstep.discovery_timeout_s + 30);
    let (_ctx, node, ticks, actions) = hopswarm_ros::connect_follower(
        &format!("the mothership on domain {domain}"),
        enclave.is_some(),
        limit,
        connect,
        |parts| parts.1.publisher_count(names::MOTHERSHIP_TICK) > 0,
    )
    .await?;
    // No spinner: it would add ros2-client's own /clock reader; the node needs no graph events.
    let mut role = MothershipRole::new(&scenario);
    let config = hopswarm_ros::follower_config(&scenario, false);
    let known = || follower::world_known(&node, names::MOTHERSHIP_TICK, names::MOTHERSHIP_ACTION);
    follower::follow(&mut role, config, &ticks, &actions, known, hopswarm_ros::shutdown_signal()).await?;
    Ok(())
}
