//! `mothership_node`: the mission coordinator (`/mothership/mothership`).
//!
//! It takes part in the lockstep like a lander: `/mothership/tick` in, `/mothership/action`
//! out. It issues the scenario's mission at its step (the world relays it to every lander in
//! the next tick), collects the lander reports the world's channel delivered, and reports
//! landers the world counts lost. Exit codes: 0 at the end of the run, 1 runtime failure,
//! 2 bad input.

use clap::Parser;
use hopswarm_lockstep::{Follower, Idle, Tick};
use hopswarm_mission::Mothership;
use hopswarm_msgs::lander_msgs::{MothershipAction, MothershipTick};
use hopswarm_proto::JOIN_STEP;
use hopswarm_ros::security::Enclave;
use hopswarm_ros::{convert, names, qos, Next};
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
    hopswarm_ros::run_node(
        None,
        move || {
            let scenario = hopswarm_ros::load_scenario(&args.scenario)?;
            let enclave = hopswarm_ros::security::enclave_dir(args.keystore.as_deref(), &Enclave::Mothership)
                .map_err(hopswarm_ros::NodeError::input)?;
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

    let (lead, observe) = hopswarm_world::observation_steps(&scenario);
    let mut ms = Mothership::new(hopswarm_world::scenario_goal(&scenario), scenario.mission.issue_step)
        .with_observation(lead, observe);
    let mut follower = Follower::new(hopswarm_ros::follower_config(&scenario, false));
    let mut stream = Box::pin(ticks.async_stream());
    let mut stop = Box::pin(hopswarm_ros::shutdown_signal());
    let mut known_lost: Vec<u16> = Vec::new();
    let world_known =
        || node.publisher_count(names::MOTHERSHIP_TICK) > 0 && node.subscription_count(names::MOTHERSHIP_ACTION) > 0;
    if follower.start(world_known) {
        ask_to_join(&actions).await;
    }
    let outcome = loop {
        let msg = match hopswarm_ros::next_tick(&mut stream, &mut stop, Follower::POLL).await {
            Next::Tick(m) => {
                follower.heard();
                m
            }
            Next::Signal => break Ok(()),
            Next::Idle(_) => match follower.idle(world_known) {
                Idle::Wait | Idle::AskToRejoin { .. } => continue,
                Idle::AskToJoin => {
                    ask_to_join(&actions).await;
                    continue;
                }
                Idle::Done => {
                    eprintln!("mothership_node: answered the run's last step; no shutdown tick came; done");
                    break Ok(());
                }
                Idle::GiveUp(e) => break Err(e.into()),
            },
            Next::Closed => break Err(anyhow::anyhow!("tick stream closed")),
            Next::Unreadable(e) => {
                follower.heard();
                tracing::warn!("unreadable tick rejected: {e}");
                continue;
            }
        };
        let tick = match convert::ms_tick_from_wire(&msg) {
            Ok(t) => t,
            Err(e) => {
                tracing::warn!("malformed tick rejected: {e}");
                continue;
            }
        };
        if follower.tick(tick.step, tick.shutdown) == Tick::Repeat {
            continue;
        }
        if tick.shutdown {
            eprintln!(
                "mothership_node: run over at step {}: {} reports received from {} landers, {} lost",
                tick.step,
                ms.reports_received(),
                ms.latest_reports().len(),
                tick.lost_landers.len()
            );
            let r = ms.received();
            if r.records > 0 || tick.impact.is_some() {
                eprintln!(
                    "mothership_node: science received: {} records ({} camera, {} seismic), {} bytes, {} ejecta \
                     detections, from {} landers in sectors {:?}",
                    r.records,
                    r.camera_records,
                    r.seismic_records,
                    r.bytes,
                    r.detections,
                    r.origins.len(),
                    r.sectors
                );
            }
            break Ok(());
        }
        let action = ms.step(&tick);
        for id in ms.lost() {
            if !known_lost.contains(id) {
                eprintln!("mothership_node: lander {id} reported lost by the world at step {}", tick.step);
                known_lost.push(*id);
            }
        }
        known_lost.retain(|id| {
            let back = !ms.lost().contains(id);
            if back {
                eprintln!("mothership_node: lander {id} is back (rejoined) at step {}", tick.step);
            }
            !back
        });
        if let Some(m) = &action.issue {
            eprintln!(
                "mothership_node: {} phase: issuing mission {:?} at step {}",
                ms.phase().as_str(),
                m.goal,
                tick.step
            );
        }
        follower.answered(tick.step);
        if let Err(e) = actions.async_publish(convert::ms_action_to_wire(&action, tick.time_ns)).await {
            tracing::warn!("cannot publish action for step {}: {e:?}", tick.step);
        }
    };
    drop(stream);
    tokio::time::sleep(Duration::from_millis(50)).await;
    outcome
}

/// Ask the world to take the mothership in ([`JOIN_STEP`]).
async fn ask_to_join(actions: &ros2_client::Publisher<MothershipAction>) {
    let join = MothershipAction { step: JOIN_STEP, ..MothershipAction::default() };
    if let Err(e) = actions.async_publish(join).await {
        tracing::warn!("cannot ask to join: {e:?}");
    }
}
