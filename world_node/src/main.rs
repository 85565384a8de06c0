//! `world_node`: the physics authority, the radio channel and the recorder of a run.
//!
//! It owns the [`hopswarm_world::World`] core and drives the lockstep over ROS 2: for each step
//! it publishes `/lander_NNN/tick` to every live lander and `/mothership/tick`, waits for every
//! answer (up to the scenario's timeout), applies them in lander-id order, integrates, and
//! publishes `/clock`, `/tf`, `/lander_NNN/odom`, `/swarm/metrics`, `/swarm/markers` and
//! `/diagnostics`; in the rigid-body model it also publishes, once when stepping starts and
//! latched, `/tf_static` (`asteroid` under `map`) and the terrain's shape on `/asteroid/mesh`.
//! Everything it publishes or accepts goes to the MCAP recording, in step order.
//!
//! Exit codes: 0 run complete, 1 runtime failure (nodes never appeared, recording failed),
//! 2 bad input, 130 stopped by a signal (the recording is still finished and indexed).

mod lockstep;

use clap::Parser;
use hopswarm_ros::security::Enclave;
use std::path::PathBuf;

#[derive(Parser, Debug)]
#[command(version, about = "The hopswarm world: physics authority, radio channel and recorder")]
pub struct Args {
    /// The scenario file (the same one every process of the run reads).
    #[arg(long)]
    scenario: PathBuf,
    /// Record every topic to this MCAP file.
    #[arg(long)]
    record: Option<PathBuf>,
    /// ROS domain id (default: ROS_DOMAIN_ID, else 0).
    #[arg(long)]
    domain: Option<u16>,
    /// Run with DDS Security: the keystore made by `hopswarm keys init` (this node uses its
    /// enrolled enclave, `enclaves/hopswarm/world`). Without it the node runs open.
    #[arg(long)]
    keystore: Option<PathBuf>,
    /// Write a JSON summary of the run (timings, final metrics, counters) to this file.
    #[arg(long)]
    summary: Option<PathBuf>,
    /// Write the run's phases (stepping, each tenth of the steps, losses, rejoins, the impact,
    /// the end) to this file as JSON lines, for scripts and tests (`hopswarm_ros::events`).
    #[arg(long)]
    events: Option<PathBuf>,
    /// Also write every line and log record to this file (plain text; stderr keeps the
    /// progress bars when it is a terminal).
    #[arg(long)]
    log: Option<PathBuf>,
}

fn main() -> std::process::ExitCode {
    let args = Args::parse();
    let (log, file) = (args.log.clone(), args.scenario.clone());
    hopswarm_ros::run_node(
        log.as_deref(),
        &file,
        move |scenario| {
            let enclave = hopswarm_ros::enclave(args.keystore.as_deref(), &Enclave::World)?;
            let launched = std::time::Instant::now(); // `ready_s` counts from here
            let world =
                hopswarm_terrain_io::load_world(&scenario, &args.scenario).map_err(hopswarm_ros::NodeError::input)?;
            Ok((args, launched, scenario, enclave, world))
        },
        |(args, launched, scenario, enclave, world)| async move {
            Ok(lockstep::run(args, scenario, enclave, world, launched).await?)
        },
    )
}
