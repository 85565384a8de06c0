//! ROS 2 wiring shared by the node binaries: the participant on the chosen domain, the QoS
//! profiles, the console, the follower loop, the world's endpoints, the events file, DDS
//! Security; `convert` and `names` are re-exported from `hopswarm-views`.

pub mod console;
pub mod events;
pub mod follower;
pub use hopswarm_views::{convert, names};
pub mod node_main;
pub use node_main::{enclave, load_scenario, run_node, End, NodeArgs, NodeError};
pub mod qos;
pub mod security;
pub mod sim_services;
pub mod world_io;

use anyhow::Context as _;
use hopswarm_msgs::RosMessage;
pub use qos::QosDesc;
use ros2_client::{Context, MessageTypeName, Name, Node, NodeName, NodeOptions, Publisher, Subscription};

/// The default `HOPSWARM_LOG` filter: warnings, without ros2-client's ROS_DISTRO notice and
/// without its node module, which logs an error for every endpoint not matched yet each time
/// the world polls the match counts during discovery (hundreds per run; the world reports
/// discovery itself). `HOPSWARM_LOG=warn` shows them all.
pub const DEFAULT_LOG_FILTER: &str = "warn,ros2_client::distributions=error,ros2_client::node=off";

/// The default filter of a secure node (`--keystore`): also without RustDDS's security
/// modules, which log every start-up race of the key exchange as an error (a sample that
/// arrives before its keys, resent later by the reliable protocol) and match the participant's
/// own builtin endpoints with a warning each. DDS Security's refusals of other participants are
/// still said, once each, by [`security::RefusalLog`].
pub const SECURE_LOG_FILTER: &str = "warn,ros2_client::distributions=error,ros2_client::node=off,\
rustdds::security=off,rustdds::discovery::secure_discovery=off,rustdds::rtps::message_receiver=off,\
rustdds::rtps::writer=off,rustdds::rtps::reader=off,rustdds::rtps::dp_event_loop=error";

/// The ROS domain id: `--domain` if given, else `ROS_DOMAIN_ID`, else 0.
pub fn domain_id(flag: Option<u16>) -> anyhow::Result<u16> {
    if let Some(d) = flag {
        return check_domain(d);
    }
    match std::env::var("ROS_DOMAIN_ID") {
        Ok(v) if !v.trim().is_empty() => {
            let d: u16 = v
                .trim()
                .parse()
                .map_err(|_| anyhow::anyhow!("ROS_DOMAIN_ID = {v:?} is not a domain id (allowed: 0..=232)"))?;
            check_domain(d)
        }
        _ => Ok(0),
    }
}

fn check_domain(d: u16) -> anyhow::Result<u16> {
    if d > 232 {
        anyhow::bail!("domain id {d} is out of range (allowed: 0..=232)");
    }
    Ok(d)
}

/// What a participant is in the swarm. It is announced as the participant's entity name in
/// its SPDP data (`PID_ENTITY_NAME`), and a lander participant ignores the other lander
/// participants ([`Discovery::Scoped`]): they share no topic (each lander subscribes only to
/// its own tick; the world is the radio channel), so matching them would only cost discovery
/// traffic, which grows with the square of the number of participants (RustDDS matches every
/// pair's builtin endpoints, and answers every new participant's announcement with its own).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    World,
    Mothership,
    /// A process running one or more landers.
    Landers,
    /// Recorder, replayer, fault injector and other tools.
    Tool,
}

impl Role {
    /// The entity name announced in SPDP.
    pub fn entity_name(self) -> &'static str {
        match self {
            Role::World => "hopswarm_world",
            Role::Mothership => "hopswarm_mothership",
            Role::Landers => "hopswarm_landers",
            Role::Tool => "hopswarm_tool",
        }
    }

    /// The roles whose participants this one ignores under `discovery`.
    pub fn ignores(self, discovery: Discovery) -> &'static [Role] {
        match (self, discovery) {
            (Role::Landers, Discovery::Scoped) => &[Role::Landers],
            _ => &[],
        }
    }
}

/// Which participants discover each other: `HOPSWARM_DISCOVERY`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Discovery {
    /// Lander participants ignore each other (the default).
    Scoped,
    /// Every participant matches every other, as plain DDS does.
    All,
}

impl Discovery {
    /// `HOPSWARM_DISCOVERY`: `scoped` (default) or `all`.
    pub fn from_env() -> anyhow::Result<Discovery> {
        match std::env::var("HOPSWARM_DISCOVERY") {
            Err(_) => Ok(Discovery::Scoped),
            Ok(v) => Discovery::parse(&v),
        }
    }

    fn parse(v: &str) -> anyhow::Result<Discovery> {
        match v.trim() {
            "" | "scoped" => Ok(Discovery::Scoped),
            "all" => Ok(Discovery::All),
            _ => anyhow::bail!("HOPSWARM_DISCOVERY = {v:?} is not a discovery mode (allowed: scoped, all)"),
        }
    }
}

/// One DDS participant on `domain`.
pub fn context(domain: u16, role: Role) -> anyhow::Result<Context> {
    secure_context(domain, None, role)
}

/// One DDS participant on `domain`; with `enclave` (an enrolled identity's directory, see
/// [`security`]) it authenticates, checks access and encrypts with DDS Security.
/// The participant discovers as `HOPSWARM_DISCOVERY` says.
pub fn secure_context(domain: u16, enclave: Option<&std::path::Path>, role: Role) -> anyhow::Result<Context> {
    participant(domain, enclave, role, Discovery::from_env()?)
}

/// [`secure_context`] with the discovery mode given.
pub fn participant(
    domain: u16,
    enclave: Option<&std::path::Path>,
    role: Role,
    discovery: Discovery,
) -> anyhow::Result<Context> {
    use ros2_client::dds::rustdds;
    let mut builder = rustdds::DomainParticipantBuilder::new(domain).entity_name(role.entity_name());
    for ignored in role.ignores(discovery) {
        builder = builder.ignore_participants_named(ignored.entity_name());
    }
    if let Some(dir) = enclave {
        // The keys `hopswarm keys` writes are not password-protected (RustDDS reads only those).
        builder = builder.builtin_security(rustdds::DomainParticipantSecurityConfigFiles::with_ros_default_names(
            dir,
            String::new(),
        ));
    }
    builder.build().map_err(anyhow::Error::from).and_then(|dp| Ok(Context::from_domain_participant(dp)?)).with_context(
        || match enclave {
            None => format!("cannot create a DDS participant on domain {domain} (too many on this host?)"),
            Some(dir) => format!(
                "cannot create a secure DDS participant on domain {domain} with {} (expired, foreign or \
                 damaged enrolment?)",
                dir.display()
            ),
        },
    )
}

/// A node with rosout and parameter services off (they multiply discovery traffic).
pub fn node(ctx: &Context, namespace: &str, name: &str) -> anyhow::Result<Node> {
    node_with(ctx, namespace, name, false)
}

/// A node with a `/rosout` writer (what it logs goes there once [`console::rosout`] is given
/// it), parameter services off. The world's: one writer more for its whole run.
pub fn node_with_rosout(ctx: &Context, namespace: &str, name: &str) -> anyhow::Result<Node> {
    node_with(ctx, namespace, name, true)
}

fn node_with(ctx: &Context, namespace: &str, name: &str, rosout: bool) -> anyhow::Result<Node> {
    let node_name =
        NodeName::new(namespace, name).map_err(|e| anyhow::anyhow!("bad node name {namespace}/{name}: {e:?}"))?;
    ctx.new_node(node_name, NodeOptions::new().enable_rosout(rosout).start_parameter_services(false))
        .with_context(|| format!("cannot create node {namespace}/{name}"))
}

fn topic_name(full: &str) -> anyhow::Result<Name> {
    let (ns, base) = full.rsplit_once('/').ok_or_else(|| anyhow::anyhow!("topic {full} is not absolute"))?;
    let ns = if ns.is_empty() { "/" } else { ns };
    Name::new(ns, base).map_err(|e| anyhow::anyhow!("bad topic name {full}: {e:?}"))
}

/// A publisher of `M` on the absolute topic `full` with `qos`.
pub fn publisher<M: RosMessage>(node: &mut Node, full: &str, q: QosDesc) -> anyhow::Result<Publisher<M>> {
    let qos = &qos::profile_of::<M>(&q);
    let (pkg, ty) = M::package_and_type();
    let topic = node
        .create_topic(&topic_name(full)?, MessageTypeName::new(pkg, ty), qos)
        .with_context(|| format!("cannot create topic {full}"))?;
    node.create_publisher::<M>(&topic, Some(qos.clone())).with_context(|| format!("cannot publish {full}"))
}

/// A subscription to `M` on the absolute topic `full` with `qos`.
pub fn subscription<M: RosMessage>(node: &mut Node, full: &str, q: QosDesc) -> anyhow::Result<Subscription<M>> {
    let qos = &qos::profile_of::<M>(&q);
    let (pkg, ty) = M::package_and_type();
    let topic = node
        .create_topic(&topic_name(full)?, MessageTypeName::new(pkg, ty), qos)
        .with_context(|| format!("cannot create topic {full}"))?;
    node.create_subscription::<M>(&topic, Some(qos.clone())).with_context(|| format!("cannot subscribe {full}"))
}

/// Resolves on SIGINT or SIGTERM.
pub async fn shutdown_signal() {
    let mut term = tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()).expect("SIGTERM handler");
    tokio::select! {
        _ = tokio::signal::ctrl_c() => {}
        _ = term.recv() => {}
    }
}

/// What a follower node (lander, mothership) got when it waited for its next tick.
pub enum Next<M> {
    /// A tick arrived.
    Tick(M),
    /// A sample could not be read (counted and skipped by the caller).
    Unreadable(String),
    /// SIGINT or SIGTERM.
    Signal,
    /// No tick for `wait`: the world is gone.
    Idle(std::time::Duration),
    /// The subscription ended.
    Closed,
}

/// Wait for the next sample of `stream`, at most `wait`, or a shutdown signal.
pub async fn next_tick<M, S, F>(stream: &mut S, stop: &mut F, wait: std::time::Duration) -> Next<M>
where
    S: futures::Stream<Item = ros2_client::ReadResult<(M, ros2_client::MessageInfo)>> + Unpin,
    F: std::future::Future<Output = ()> + Unpin,
{
    use futures::StreamExt;
    tokio::select! {
        n = tokio::time::timeout(wait, stream.next()) => match n {
            Err(_) => Next::Idle(wait),
            Ok(None) => Next::Closed,
            Ok(Some(Err(e))) => Next::Unreadable(format!("{e:?}")),
            Ok(Some(Ok((m, _)))) => Next::Tick(m),
        },
        _ = stop => Next::Signal,
    }
}

/// How long a secure follower first waits for the world's tick writers before it starts a fresh
/// participant (a 10-lander secure swarm is ready in about 8 s on 2 cores); doubled each time.
pub const SECURE_RETRY: std::time::Duration = std::time::Duration::from_secs(20);

/// A follower's (lander, mothership) participant and endpoints from `connect`, once.
///
/// Secure mode (`secure`): RustDDS 0.15.1's authentication handshake can stall for good
/// between two participants (each side ignores the other's message as "not related to the
/// message that we have sent"). Until `seen` says the world's tick writers are discovered
/// (which needs a completed handshake), a fresh participant is started after
/// [`SECURE_RETRY`], then twice as long each time, for `limit` in all (as long as an open
/// follower waits for its first tick); then an error naming `who`. Each new participant is
/// said ([`console::say`]).
pub async fn connect_follower<T>(
    who: &str,
    secure: bool,
    limit: std::time::Duration,
    mut connect: impl FnMut() -> anyhow::Result<T>,
    seen: impl Fn(&T) -> bool,
) -> anyhow::Result<T> {
    let started = std::time::Instant::now();
    let mut retry = SECURE_RETRY;
    loop {
        let parts = connect()?;
        if !secure {
            return Ok(parts);
        }
        let t0 = std::time::Instant::now();
        while !seen(&parts) && t0.elapsed() < retry && started.elapsed() < limit {
            tokio::time::sleep(std::time::Duration::from_millis(100)).await;
        }
        if seen(&parts) {
            return Ok(parts);
        }
        if started.elapsed() >= limit {
            anyhow::bail!(
                "{who}: no authenticated world within {} s (is it running, enrolled in the same keystore?)",
                limit.as_secs()
            );
        }
        console::say(format_args!(
            "{who}: no authenticated world after {} s; starting a fresh DDS participant",
            retry.as_secs()
        ));
        retry *= 2;
    }
}

/// The follower timing of `scenario`'s `[lockstep]` (landers rejoin, the mothership does not).
pub fn follower_config(scenario: &hopswarm_scenario::Scenario, rejoins: bool) -> hopswarm_lockstep::FollowerConfig {
    let l = &scenario.lockstep;
    hopswarm_lockstep::FollowerConfig::new(
        l.timeout_ms,
        l.lost_after_missed,
        l.discovery_timeout_s,
        l.idle_timeout_s,
        scenario.steps,
        rejoins,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_lander_participants_ignore_each_other_and_only_when_scoped() {
        assert_eq!(Discovery::parse("").unwrap(), Discovery::Scoped);
        assert_eq!(Discovery::parse("scoped").unwrap(), Discovery::Scoped);
        assert_eq!(Discovery::parse("all").unwrap(), Discovery::All);
        let e = Discovery::parse("hub").unwrap_err().to_string();
        assert_eq!(e, "HOPSWARM_DISCOVERY = \"hub\" is not a discovery mode (allowed: scoped, all)");
        assert_eq!(Role::Landers.ignores(Discovery::Scoped), &[Role::Landers]);
        assert!(Role::Landers.ignores(Discovery::All).is_empty());
        for role in [Role::World, Role::Mothership, Role::Tool] {
            assert!(role.ignores(Discovery::Scoped).is_empty(), "{role:?}");
        }
        let names: std::collections::BTreeSet<_> =
            [Role::World, Role::Mothership, Role::Landers, Role::Tool].map(Role::entity_name).into();
        assert_eq!(names.len(), 4, "distinct entity names");
    }
}
