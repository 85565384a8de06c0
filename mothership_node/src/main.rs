//! `mothership_node`: the mission coordinator (`/mothership/mothership`).
//!
//! It takes part in the lockstep like a lander: `/mothership/tick` in, `/mothership/action`
//! out. It issues the scenario's mission at its step (the world relays it to every lander in
//! the next tick), collects the lander reports the world's channel delivered, and reports
//! landers the world counts lost. Exit codes: 0 at the end of the run, 1 runtime failure,
//! 2 bad input.

use clap::Parser;
use hopswarm_mission::Mothership;
use hopswarm_msgs::lander_msgs::{MothershipAction, MothershipTick};
use hopswarm_proto::JOIN_STEP;
use hopswarm_ros::console::say;
use hopswarm_ros::security::Enclave;
use hopswarm_ros::{convert, follower, names, qos};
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
    let mut role = Coordinator {
        ms: Mothership::new(hopswarm_world::scenario_goal(&scenario), scenario.mission.issue_step)
            .with_observation(lead, observe),
        known_lost: Vec::new(),
    };
    follower::follow(
        &mut role,
        hopswarm_ros::follower_config(&scenario, false),
        &ticks,
        &actions,
        || follower::world_known(&node, names::MOTHERSHIP_TICK, names::MOTHERSHIP_ACTION),
        hopswarm_ros::shutdown_signal(),
    )
    .await
}

/// The mothership's side of the lockstep: the mission core on each tick.
struct Coordinator {
    ms: Mothership,
    /// the landers said lost (to say each loss and return once)
    known_lost: Vec<u16>,
}

impl follower::Role for Coordinator {
    type Wire = MothershipTick;
    type Tick = hopswarm_proto::MothershipTick;
    type Action = MothershipAction;

    fn who(&self) -> &str {
        "mothership"
    }

    fn read(&self, wire: &MothershipTick) -> Result<Self::Tick, String> {
        convert::ms_tick_from_wire(wire).map_err(|e| format!("malformed tick rejected: {e}"))
    }

    fn step(tick: &Self::Tick) -> (u64, bool) {
        (tick.step, tick.shutdown)
    }

    fn join(&self) -> MothershipAction {
        MothershipAction { step: JOIN_STEP, ..MothershipAction::default() }
    }

    fn over(&mut self, tick: &Self::Tick) {
        let ms = &self.ms;
        say(format_args!(
            "run over at step {}: {} reports received from {} landers, {} lost",
            tick.step,
            ms.reports_received(),
            ms.latest_reports().len(),
            tick.lost_landers.len()
        ));
        let r = ms.received();
        if r.records > 0 || tick.impact.is_some() {
            say(format_args!(
                "science received: {} records ({} camera, {} seismic), {} bytes, {} ejecta detections, from {} \
                 landers in sectors {:?}",
                r.records,
                r.camera_records,
                r.seismic_records,
                r.bytes,
                r.detections,
                r.origins.len(),
                r.sectors
            ));
        }
    }

    fn answer(&mut self, tick: &Self::Tick) -> Option<MothershipAction> {
        let action = self.ms.step(tick);
        for id in self.ms.lost() {
            if !self.known_lost.contains(id) {
                say(format_args!("lander {id} reported lost by the world at step {}", tick.step));
                self.known_lost.push(*id);
            }
        }
        let ms = &self.ms;
        self.known_lost.retain(|id| {
            let back = !ms.lost().contains(id);
            if back {
                say(format_args!("lander {id} is back (rejoined) at step {}", tick.step));
            }
            !back
        });
        if let Some(m) = &action.issue {
            say(format_args!("{} phase: issuing mission {:?} at step {}", ms.phase().as_str(), m.goal, tick.step));
        }
        Some(convert::ms_action_to_wire(&action, tick.time_ns))
    }
}
