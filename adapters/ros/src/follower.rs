//! A follower node's I/O loop (a lander or the mothership): read its tick, feed the
//! [`Follower`] state machine, let the role answer, publish what it returns.
//!
//! The rules (when to ask to join, when to ask to rejoin, when the run is over) are the
//! follower's, in `core/lockstep`; what a tick is answered with is the role's. This loop only
//! moves messages and says what happened.

use crate::console::say;
use crate::{next_tick, Next};
use hopswarm_lockstep::{Follower, FollowerConfig, Idle, Tick};
use hopswarm_msgs::RosMessage;
use hopswarm_views::roles::{Reply, Role};
use ros2_client::{Node, Publisher, Subscription};
use std::future::Future;
use std::time::Duration;

/// How a follower's run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ended {
    /// The run is over for it (the world said so, a signal came, or a scenario fault stopped it).
    Over,
    /// Its crash test hook fired: the caller exits at once, with no goodbye.
    Crash,
}

/// Run one follower until the world says the run is over, `stop` resolves (a signal), its role
/// stops or crashes, or the world is gone (an error). `world_known`: the world's tick writer and answer reader are
/// discovered, so a join request would be heard.
pub async fn follow<R: Role>(
    role: &mut R,
    config: FollowerConfig,
    ticks: &Subscription<R::Wire>,
    actions: &Publisher<R::Action>,
    world_known: impl Fn() -> bool,
    stop: impl Future<Output = ()>,
) -> anyhow::Result<Ended> {
    let mut follower = Follower::new(config);
    let mut lines = Vec::new();
    let mut stream = Box::pin(ticks.async_stream());
    let mut stop = Box::pin(stop);
    let mut rejected = 0u64;
    if follower.start(&world_known) {
        publish(actions, role.join(), role.who(), "cannot ask to join").await;
    }
    let outcome = loop {
        let wire = match next_tick(&mut stream, &mut stop, Follower::POLL).await {
            Next::Tick(m) => {
                follower.heard();
                m
            }
            Next::Signal => break Ok(Ended::Over),
            Next::Idle(_) => {
                let idle = follower.idle(&world_known);
                role.idle(&idle, &follower, &mut lines);
                say_all(&mut lines);
                match idle {
                    Idle::Wait => {}
                    Idle::AskToJoin | Idle::AskToRejoin { .. } => {
                        publish(actions, role.join(), role.who(), "cannot ask to join").await;
                    }
                    Idle::Done => {
                        // the run's last step was answered; its shutdown tick was lost (a lossy link)
                        say(format_args!("{}: answered the run's last step; no shutdown tick came; done", role.who()));
                        break Ok(Ended::Over);
                    }
                    Idle::GiveUp(e) => break Err(anyhow::anyhow!("{}: {e}; exiting", role.who())),
                }
                continue;
            }
            Next::Closed => break Err(anyhow::anyhow!("{}: tick stream closed", role.who())),
            Next::Unreadable(e) => {
                follower.unreadable();
                rejected += 1;
                tracing::warn!("{}: unreadable tick rejected ({e}), {rejected} so far", role.who());
                continue;
            }
        };
        let tick = match role.read(&wire) {
            Ok(t) => t,
            Err(e) => {
                rejected += 1;
                tracing::warn!("{}: {e}, {rejected} so far", role.who());
                continue;
            }
        };
        let (step, shutdown) = R::step(&tick);
        match follower.tick(step, shutdown) {
            Tick::Shutdown => {
                role.over(&tick, &mut lines);
                say_all(&mut lines);
                break Ok(Ended::Over);
            }
            Tick::Repeat => continue,
            Tick::Answer { first, restart_after } => role.ticked(&tick, first, restart_after, &mut lines),
        }
        let reply = role.answer(&tick, &mut lines);
        say_all(&mut lines);
        let action = match reply {
            Reply::Answer(action) => action,
            Reply::Stop => break Ok(Ended::Over),
            Reply::Crash => return Ok(Ended::Crash),
        };
        follower.answered(step);
        publish(actions, action, role.who(), &format!("cannot publish action for step {step}")).await;
    };
    drop(stream);
    // let the last action's acknowledgement go out before the endpoints are dropped
    tokio::time::sleep(Duration::from_millis(50)).await;
    outcome
}

fn say_all(lines: &mut Vec<String>) {
    for line in lines.drain(..) {
        say(line);
    }
}

async fn publish<M: RosMessage>(actions: &Publisher<M>, m: M, who: &str, what: &str) {
    if let Err(e) = actions.async_publish(m).await {
        tracing::warn!("{who}: {what}: {e:?}");
    }
}

/// Whether `node` has discovered the world's writer of `tick` and its reader of `action`.
pub fn world_known(node: &Node, tick: &str, action: &str) -> bool {
    node.publisher_count(tick) > 0 && node.subscription_count(action) > 0
}
