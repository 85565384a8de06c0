//! `lander_node`: one lander as its own ROS 2 node (`/lander_NNN/lander`).
//!
//! It subscribes to nothing but its own `/lander_NNN/tick`, runs the lander core
//! ([`hopswarm_onboard::Onboard`]: the planner, and in the rigid-body model the attitude control and
//! hop sequencer) on each tick, and answers on `/lander_NNN/action`. All it
//! knows of the other landers is the beacons the world delivered in the tick. Time comes from
//! the tick, never from the wall clock. Exit codes: 0 at the end of the run, 1 on a runtime
//! failure (the world vanished), 2 on bad input.

use clap::Parser;
use hopswarm_msgs::lander_msgs::{LanderAction, LanderTick};
use hopswarm_onboard::Onboard;
use hopswarm_proto::LanderId;
use hopswarm_ros::{convert, names, qos, Next};
use std::path::PathBuf;
use std::time::Duration;

#[derive(Parser, Debug)]
#[command(version, about = "One lander of a hopswarm swarm, as a ROS 2 node")]
struct Args {
    /// The scenario file (the same one every process of the run reads).
    #[arg(long)]
    scenario: PathBuf,
    /// This lander's id, 0..landers.
    #[arg(long)]
    id: u32,
    /// ROS domain id (default: ROS_DOMAIN_ID, else 0).
    #[arg(long)]
    domain: Option<u16>,
    /// Test hook: from this step on, answer with a NaN force (a broken lander), so tests can
    /// check that the world rejects and counts such answers.
    #[arg(long, hide = true)]
    nan_from_step: Option<u64>,
    /// Test hook: crash (exit code 3, no goodbye) on receiving the tick of this step.
    #[arg(long, hide = true)]
    crash_at_step: Option<u64>,
}

fn main() {
    hopswarm_ros::init_logging();
    let args = Args::parse();
    let scenario = hopswarm_ros::load_scenario_or_exit(&args.scenario, "lander_node");
    if args.id >= u32::from(scenario.landers) {
        eprintln!(
            "lander_node: --id {} is not a lander of {} (scenario `{}` has ids 0..={})",
            args.id,
            args.scenario.display(),
            scenario.name,
            scenario.landers - 1
        );
        std::process::exit(2);
    }
    let rt = tokio::runtime::Builder::new_current_thread().enable_all().build().expect("tokio runtime");
    match rt.block_on(run(args, scenario)) {
        Ok(()) => {}
        Err(e) => {
            eprintln!("lander_node: {e:#}");
            std::process::exit(1);
        }
    }
}

async fn run(args: Args, scenario: hopswarm_scenario::Scenario) -> anyhow::Result<()> {
    let id = args.id as LanderId;
    let domain = hopswarm_ros::domain_id(args.domain)?;
    let ctx = hopswarm_ros::context(domain)?;
    let mut node = hopswarm_ros::node(&ctx, &names::lander_ns(id), "lander")?;
    let ticks = hopswarm_ros::subscription::<LanderTick>(&mut node, &names::tick(id), qos::LOCKSTEP)?;
    let actions = hopswarm_ros::publisher::<LanderAction>(&mut node, &names::action(id), qos::LOCKSTEP)?;
    // No spinner: it would add ros2-client's own /clock reader, and a lander needs no graph
    // events. The node subscribes to its tick and nothing else.

    let mut lander = Onboard::new(id, &scenario);
    let killed = hopswarm_scenario::faults::killed_landers(&scenario);
    let first_wait = Duration::from_secs(scenario.lockstep.discovery_timeout_s + 30);
    let idle = Duration::from_secs(scenario.lockstep.idle_timeout_s);
    let mut stream = Box::pin(ticks.async_stream());
    let mut stop = Box::pin(hopswarm_ros::shutdown_signal());
    let mut last_step: Option<u64> = None;
    let mut rejected = 0u64;
    let outcome = loop {
        let wait = if last_step.is_some() { idle } else { first_wait };
        let msg = match hopswarm_ros::next_tick(&mut stream, &mut stop, wait).await {
            Next::Tick(m) => m,
            Next::Signal => break Ok(()),
            Next::Idle(w) => {
                break Err(anyhow::anyhow!(
                    "lander {id}: no tick from the world for {} s (last step {last_step:?}); exiting",
                    w.as_secs()
                ))
            }
            Next::Closed => break Err(anyhow::anyhow!("lander {id}: tick stream closed")),
            Next::Unreadable(e) => {
                rejected += 1;
                tracing::warn!("lander {id}: unreadable tick rejected ({e}), {rejected} so far");
                continue;
            }
        };
        let tick = match convert::tick_from_wire(&msg) {
            Ok(t) if t.lander_id == id => t,
            Ok(t) => {
                rejected += 1;
                tracing::warn!("lander {id}: tick addressed to lander {} rejected", t.lander_id);
                continue;
            }
            Err(e) => {
                rejected += 1;
                tracing::warn!("lander {id}: malformed tick rejected: {e}");
                continue;
            }
        };
        if tick.shutdown {
            break Ok(());
        }
        if last_step.is_some_and(|s| tick.step <= s) {
            continue; // a repeat of a step already answered
        }
        if args.crash_at_step.is_some_and(|s| tick.step >= s) {
            std::process::exit(3);
        }
        if hopswarm_scenario::faults::is_killed(&scenario, &killed, id, tick.step) {
            tracing::warn!(
                "lander {id}: failing at step {} as the scenario's [faults] say (kill_fraction {}); exiting",
                tick.step,
                scenario.faults.kill_fraction
            );
            break Ok(());
        }
        let mut action = lander.step(&tick);
        if args.nan_from_step.is_some_and(|s| tick.step >= s) {
            action.force_n = [f64::NAN, f64::INFINITY];
        }
        last_step = Some(tick.step);
        if let Err(e) = actions.async_publish(convert::action_to_wire(&action, tick.time_ns)).await {
            tracing::warn!("lander {id}: cannot publish action for step {}: {e:?}", tick.step);
        }
    };
    drop(stream);
    // let the last action's acknowledgement and the participant's goodbye go out
    tokio::time::sleep(Duration::from_millis(50)).await;
    drop(actions);
    drop(ticks);
    drop(node);
    drop(ctx);
    outcome
}
