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
use ros2_client::{Context, Node, Publisher, Subscription};
use std::future::Future;
use std::path::Path;
use std::time::Duration;

/// How a follower's run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ended {
    /// The run is over for it (the world said so, a signal came, or a scenario fault stopped it).
    Over,
    /// Its crash test hook fired: the caller is to exit at once, with no goodbye.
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
            Tick::Repeat | Tick::Hold => continue,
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

/// One follower's ROS side: the publisher of its answers, the subscription to its tick and its
/// node, dropped in that order. No spinner: it would add ros2-client's own `/clock` reader, and
/// a follower needs no graph events.
pub struct Link<T: RosMessage, A: RosMessage> {
    actions: Publisher<A>,
    ticks: Subscription<T>,
    node: Node,
    tick: String,
    action: String,
}

/// Where a follower's link goes: its namespace and node name, its tick topic and its action
/// topic.
pub struct LinkSpec {
    pub namespace: String,
    pub node: &'static str,
    pub tick: String,
    pub action: String,
}

impl<T: RosMessage + 'static, A: RosMessage + 'static> Link<T, A> {
    fn open(ctx: &Context, spec: &LinkSpec) -> anyhow::Result<Link<T, A>> {
        let mut node = crate::node(ctx, &spec.namespace, spec.node)?;
        let ticks = crate::subscription::<T>(&mut node, &spec.tick, crate::qos::LOCKSTEP)?;
        let actions = crate::publisher::<A>(&mut node, &spec.action, crate::qos::LOCKSTEP)?;
        Ok(Link { actions, ticks, node, tick: spec.tick.clone(), action: spec.action.clone() })
    }

    /// Run `role` over this link until the run is over for it, as [`follow`] does. After a
    /// crash the endpoints are left as they are, as a process that died would leave them.
    pub async fn follow<R: Role<Wire = T, Action = A>>(
        self,
        role: &mut R,
        config: FollowerConfig,
        stop: impl Future<Output = ()>,
    ) -> anyhow::Result<Ended> {
        let known = || world_known(&self.node, &self.tick, &self.action);
        let ended = follow(role, config, &self.ticks, &self.actions, known, stop).await;
        if matches!(ended, Ok(Ended::Crash)) {
            std::mem::forget(self); // a crash: the endpoints never say goodbye
        }
        ended
    }
}

/// A participant on `domain` for `role` with one link per spec, for `who` (said in errors). In
/// secure mode it is started afresh until the world's tick writers are seen, as
/// [`crate::connect_follower`] does, for as long as a follower waits for its first tick.
pub async fn connect<T: RosMessage + 'static, A: RosMessage + 'static>(
    who: &str,
    scenario: &hopswarm_scenario::Scenario,
    domain: u16,
    enclave: Option<&Path>,
    role: crate::Role,
    specs: &[LinkSpec],
) -> anyhow::Result<(Context, Vec<Link<T, A>>)> {
    let limit = Duration::from_secs(scenario.lockstep.discovery_timeout_s + 30);
    let open = || -> anyhow::Result<_> {
        let ctx = crate::secure_context(domain, enclave, role)?;
        let links = specs.iter().map(|spec| Link::open(&ctx, spec)).collect::<anyhow::Result<Vec<_>>>()?;
        Ok((ctx, links))
    };
    let seen = |(_, links): &(Context, Vec<Link<T, A>>)| links.iter().all(|l| l.node.publisher_count(&l.tick) > 0);
    crate::connect_follower(&format!("{who} on domain {domain}"), enclave.is_some(), limit, open, seen).await
}
