//! `world_node`: the physics authority, the radio channel and the recorder of a run.
//!
//! It owns the [`hopswarm_world::World`] core and drives the lockstep over ROS 2: for each step
//! it publishes `/lander_NNN/tick` to every live lander and `/mothership/tick`, waits for every
//! answer (up to the scenario's timeout), applies them in lander-id order, integrates, and
//! publishes `/clock`, `/tf`, `/lander_NNN/odom`, `/swarm/metrics`, `/swarm/markers` and
//! `/diagnostics`; in the rigid-body model it also publishes, once when stepping starts and
//! latched, `/tf_static` (`asteroid` under `map`) and the terrain's shape on `/asteroid/mesh`.
//! Everything it publishes or accepts goes to the MCAP recording, in step order. It serves the
//! `simulation_interfaces` services under `/world/` (features, state, pause, step, entities),
//! answered between steps, which never change what is recorded.
//!
//! Exit codes: 0 run complete, 1 runtime failure (nodes never appeared, recording failed),
//! 2 bad input, 130 stopped by a signal (the recording is still finished and indexed).

mod lockstep;

use clap::Parser;
use hopswarm_msgs::visualization_msgs::Marker;
use hopswarm_ros::security::Enclave;
use hopswarm_ros::{NodeArgs, NodeError};
use hopswarm_scenario::Scenario;
use hopswarm_views::world as views;
use hopswarm_world::World;
use std::path::{Path, PathBuf};

#[derive(Parser, Debug)]
#[command(version, about = "The hopswarm world: physics authority, radio channel and recorder")]
pub struct Args {
    #[command(flatten)]
    node: NodeArgs,
    /// Record every topic to this MCAP file.
    #[arg(long)]
    record: Option<PathBuf>,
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
    /// Start paused at step 0, once every node has joined: the run steps when
    /// `/world/set_simulation_state` plays it or `/world/step_simulation` steps it
    /// (simulation_interfaces; docs/topics.md). Not with `--keystore`: a secure run serves
    /// no simulation services.
    #[arg(long)]
    start_paused: bool,
}

fn main() -> std::process::ExitCode {
    let args = Args::parse();
    let (node, log) = (args.node.clone(), args.log.clone());
    hopswarm_ros::run_node(
        &node,
        log.as_deref(),
        move |scenario| {
            if args.start_paused && args.node.keystore.is_some() {
                return Err(NodeError::input(anyhow::anyhow!(
                    "--start-paused needs the simulation services, which a secure run (--keystore) does not serve"
                )));
            }
            let enclave = hopswarm_ros::enclave(args.node.keystore.as_deref(), &Enclave::World)?;
            let launched = std::time::Instant::now(); // `ready_s` counts from here
            let file = &args.node.scenario;
            let world = hopswarm_terrain_io::load_world(&scenario, file).map_err(NodeError::input)?;
            let scene = terrain_marker(&world, &scenario, file).map_err(NodeError::input)?;
            Ok((args, launched, enclave, world, scene))
        },
        |(args, launched, enclave, world, scene)| async move {
            Ok(lockstep::run(args, enclave, world, scene, launched).await?)
        },
    )
}

/// The terrain's shape as a marker in the rigid-body model: the mesh of a mesh terrain (read
/// again through the loader the world used, so the same vertices), the plate on `flat`.
fn terrain_marker(world: &World, scenario: &Scenario, file: &Path) -> anyhow::Result<Option<Marker>> {
    if world.rigid().is_none() {
        return Ok(None);
    }
    Ok(Some(match hopswarm_terrain_io::load_mesh(scenario, file)? {
        Some(mesh) => views::asteroid_mesh(mesh.vertices(), mesh.faces(), world.time_ns()),
        None => views::flat_plate(world, world.time_ns()),
    }))
}
