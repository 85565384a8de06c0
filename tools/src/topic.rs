//! `hopswarm topic list | info | echo | hz`: a running swarm's topics without a ROS 2 install,
//! with the output and the main flags of `ros2 topic` (ros2cli, Jazzy).
//!
//! The tool joins the domain as its own DDS participant (role `hopswarm_tool`, which every
//! participant discovers), reads the topics, types and QoS of the endpoints it discovers, and
//! subscribes with the type the publishers announce and a QoS they can serve (reliable only if
//! every publisher is, transient local only if every publisher is, so a latched topic's last
//! sample arrives). Messages are printed as `ros2 topic echo` prints them
//! ([`hopswarm_msgs::yaml`]). On a secure swarm it joins with an observer enclave
//! (`--keystore DIR --observer NAME`, enrolled with `hopswarm keys enrol DIR --observer NAME`).

use crate::cli::TopicCmd;
use crate::fail::Failure;
use futures::StreamExt as _;
use hopswarm_msgs::yaml::{EchoOptions, Value};
use hopswarm_msgs::{RosMessage, TypeVisitor};
use hopswarm_ros::QosDesc;
use std::collections::{BTreeMap, BTreeSet};
use std::path::PathBuf;
use std::time::{Duration, Instant};
use tokio::sync::mpsc;

/// How to reach the swarm.
pub struct Connection {
    pub domain: u16,
    /// Secure swarm: the observer's enclave directory (checked as enrolled) to join with.
    pub enclave: Option<PathBuf>,
    /// The longest wait for discovery, s.
    pub spin_time_s: f64,
}

/// The verb and its flags.
pub enum Verb {
    List { show_types: bool, count_topics: bool },
    Info { topic: String, verbose: bool },
    Echo(EchoArgs),
    Hz { topic: String, window: usize },
}

pub struct EchoArgs {
    pub topic: String,
    /// The type, when given (`ros2 topic echo TOPIC TYPE`); else the publishers'.
    pub msg_type: Option<String>,
    pub once: bool,
    /// `pose.pose.position`.
    pub field: Option<String>,
    pub options: EchoOptions,
    /// Stop after this long, s.
    pub timeout_s: Option<f64>,
}

/// One discovered endpoint of a topic.
#[derive(Clone, Debug)]
struct Endpoint {
    gid: String,
    ros_type: String,
    reliable: bool,
    transient_local: bool,
    depth: Option<i32>,
}

/// A topic's publishers and subscriptions (ROS names and types).
#[derive(Clone, Debug, Default)]
struct TopicGraph {
    publishers: Vec<Endpoint>,
    subscriptions: Vec<Endpoint>,
}

impl TopicGraph {
    fn types(&self) -> BTreeSet<&str> {
        self.publishers.iter().chain(&self.subscriptions).map(|e| e.ros_type.as_str()).collect()
    }

    /// The QoS that every publisher of the topic can serve.
    fn subscription_qos(&self, depth: u32) -> QosDesc {
        let all = |f: fn(&Endpoint) -> bool| !self.publishers.is_empty() && self.publishers.iter().all(f);
        QosDesc { reliable: all(|e| e.reliable), transient_local: all(|e| e.transient_local), depth }
    }
}

/// A GID as `ros2 topic info -v` prints it: hex bytes joined by dots.
fn gid_text(gid: ros2_client::Gid) -> String {
    gid.to_bytes16().iter().map(|b| format!("{b:02x}")).collect::<Vec<_>>().join(".")
}

/// The topics this participant has discovered (its own endpoints left out).
fn graph(ctx: &ros2_client::Context) -> BTreeMap<String, TopicGraph> {
    use ros2_client::dds::rustdds::policy::{Durability, History, Reliability};
    use ros2_client::dds::rustdds::RTPSEntity as _;
    let dp = ctx.domain_participant();
    let own = dp.guid().prefix;
    let mut out: BTreeMap<String, TopicGraph> = BTreeMap::new();
    // a reliability left out of an announcement is the DDS default: reliable for a writer,
    // best effort for a reader
    let endpoint = |guid: ros2_client::dds::rustdds::GUID,
                    ty: &str,
                    qos: ros2_client::dds::rustdds::QosPolicies,
                    writer: bool| Endpoint {
        gid: gid_text(ros2_client::Gid::from(guid)),
        ros_type: hopswarm_ros::names::ros_type_of_dds(ty),
        reliable: match qos.reliability() {
            Some(r) => matches!(r, Reliability::Reliable { .. }),
            None => writer,
        },
        transient_local: matches!(qos.durability(), Some(Durability::TransientLocal)),
        depth: match qos.history() {
            Some(History::KeepLast { depth }) => Some(depth),
            _ => None,
        },
    };
    for w in dp.discovered_writers() {
        let p = &w.publication_topic_data;
        if p.key.prefix == own {
            continue;
        }
        if let Some(name) = hopswarm_ros::names::ros_topic_of_dds(&p.topic_name) {
            out.entry(name).or_default().publishers.push(endpoint(p.key, &p.type_name, p.qos(), true));
        }
    }
    for r in dp.discovered_readers() {
        let s = &r.subscription_topic_data;
        if s.key().prefix == own {
            continue;
        }
        if let Some(name) = hopswarm_ros::names::ros_topic_of_dds(s.topic_name()) {
            out.entry(name).or_default().subscriptions.push(endpoint(s.key(), s.type_name(), s.qos(), false));
        }
    }
    out
}

/// Wait until `done(graph)` holds or `limit` passes; returns the last graph.
async fn discover(
    ctx: &ros2_client::Context,
    limit: Duration,
    mut done: impl FnMut(&BTreeMap<String, TopicGraph>, Duration) -> bool,
) -> BTreeMap<String, TopicGraph> {
    let start = Instant::now();
    loop {
        let g = graph(ctx);
        if done(&g, start.elapsed()) || start.elapsed() >= limit {
            return g;
        }
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
}

/// `hopswarm topic`: bad flags are bad input, a failed run a runtime failure (exit 1).
pub fn command(cmd: TopicCmd) -> Result<(), Failure> {
    let (conn, verb) = verb(cmd)?;
    run(&conn, verb).map_err(Failure::runtime)
}

/// The connection and the verb of `cmd`, checked.
fn verb(cmd: TopicCmd) -> Result<(Connection, Verb), Failure> {
    Ok(match cmd {
        TopicCmd::List { show_types, count_topics, conn } => (conn.get()?, Verb::List { show_types, count_topics }),
        TopicCmd::Info { topic, verbose, conn } => (conn.get()?, Verb::Info { topic, verbose }),
        TopicCmd::Echo { topic, message_type, once, field, truncate_length, full_length, no_str, timeout, conn } => {
            if let Some(t) = timeout {
                if !(t.is_finite() && t > 0.0 && t <= 86_400.0) {
                    return Err(Failure::input(format!("--timeout {t} is out of range (allowed: 0 < x <= 86400 s)")));
                }
            }
            if field.as_deref().is_some_and(|f| f.split('.').all(str::is_empty)) {
                return Err(Failure::input(format!("Invalid field value '{}'", field.unwrap_or_default())));
            }
            let message_type = message_type.map(|t| hopswarm_ros::names::full_type_name(&t));
            if let Some(t) = &message_type {
                if hopswarm_msgs::schema::lookup(t).is_none() {
                    return Err(Failure::input(format!(
                        "{t} is not a message type hopswarm knows (`hopswarm topic list -t` shows the types)"
                    )));
                }
            }
            let options = EchoOptions { truncate_length: (!full_length).then_some(truncate_length), no_str };
            let args = EchoArgs { topic, msg_type: message_type, once, field, options, timeout_s: timeout };
            (conn.get()?, Verb::Echo(args))
        }
        TopicCmd::Hz { topic, window, conn } => {
            if window == 0 {
                return Err(Failure::input("--window 0: at least one interval is needed"));
            }
            (conn.get()?, Verb::Hz { topic, window })
        }
    })
}

/// Runs the verb; `Err` is a runtime failure (exit 1), or carries the [`Failure`] of writing
/// stdout ([`Failure::Quiet`] once it is closed). Ctrl-C (or SIGTERM) ends it normally,
/// as it ends `ros2 topic echo` and `hz`.
pub fn run(conn: &Connection, verb: Verb) -> anyhow::Result<()> {
    let rt = tokio::runtime::Builder::new_current_thread().enable_all().build()?;
    rt.block_on(async {
        let ctx = hopswarm_ros::participant(
            conn.domain,
            conn.enclave.as_deref(),
            hopswarm_ros::Role::Tool,
            hopswarm_ros::Discovery::Scoped,
        )?;
        let limit = Duration::from_secs_f64(conn.spin_time_s);
        let work = async {
            match verb {
                Verb::List { show_types, count_topics } => list(&ctx, limit, show_types, count_topics).await,
                Verb::Info { topic, verbose } => info(&ctx, limit, &topic, verbose).await,
                Verb::Echo(args) => echo(&ctx, limit, conn.domain, args).await,
                Verb::Hz { topic, window } => hz(&ctx, limit, conn.domain, &topic, window).await,
            }
        };
        tokio::select! {
            r = work => r,
            _ = hopswarm_ros::shutdown_signal() => Ok(()),
        }
    })
}

/// Discovery is done once something was found and nothing new appeared for a second.
fn settled() -> impl FnMut(&BTreeMap<String, TopicGraph>, Duration) -> bool {
    let mut last = (0usize, Duration::ZERO);
    move |g, t| {
        let n: usize = g.values().map(|t| t.publishers.len() + t.subscriptions.len()).sum();
        if n != last.0 {
            last = (n, t);
        }
        n > 0 && t - last.1 >= Duration::from_secs(1)
    }
}

async fn list(ctx: &ros2_client::Context, limit: Duration, show_types: bool, count: bool) -> anyhow::Result<()> {
    let g = discover(ctx, limit, settled()).await;
    if count {
        crate::common::out(&format!("{}\n", g.len()))?;
        return Ok(());
    }
    let mut text = String::new();
    for (name, t) in &g {
        text.push_str(name);
        if show_types {
            text.push_str(&format!(" [{}]", t.types().into_iter().collect::<Vec<_>>().join(", ")));
        }
        text.push('\n');
    }
    crate::common::out(&text)?;
    Ok(())
}

async fn info(ctx: &ros2_client::Context, limit: Duration, topic: &str, verbose: bool) -> anyhow::Result<()> {
    let mut seen = None;
    let g = discover(ctx, limit, |g, t| {
        // once the topic is there, half a second for the rest of its endpoints
        if g.contains_key(topic) {
            seen.get_or_insert(t);
        }
        seen.is_some_and(|s| t - s >= Duration::from_millis(500))
    })
    .await;
    let Some(t) = g.get(topic) else { anyhow::bail!("Unknown topic '{topic}'") };
    let types: Vec<&str> = t.types().into_iter().collect();
    let mut text = format!("Type: {}\n", types.join(", "));
    let block = |kind: &str, ends: &[Endpoint], text: &mut String| {
        text.push_str(&format!("{}{kind} count: {}\n", if verbose { "\n" } else { "" }, ends.len()));
        if !verbose {
            return;
        }
        for e in ends {
            text.push_str(&format!(
                "\nTopic type: {}\nEndpoint type: {}\nGID: {}\nQoS profile:\n  Reliability: {}\n  History (Depth): \
                 {}\n  Durability: {}\n",
                e.ros_type,
                kind.to_uppercase(),
                e.gid,
                if e.reliable { "RELIABLE" } else { "BEST_EFFORT" },
                e.depth.map_or("UNKNOWN".to_string(), |d| format!("KEEP_LAST ({d})")),
                if e.transient_local { "TRANSIENT_LOCAL" } else { "VOLATILE" },
            ));
        }
    };
    block("Publisher", &t.publishers, &mut text);
    block("Subscription", &t.subscriptions, &mut text);
    crate::common::out(&text)?;
    Ok(())
}

/// What a subscription delivers: when, and the message as a [`Value`] (when asked for).
type Arrival = (Instant, Result<Value, String>);

/// Subscribes to the registered type named `ros_type`, forwarding arrivals on `tx`.
struct Subscriber<'a> {
    node: &'a mut ros2_client::Node,
    topic: &'a str,
    ros_type: &'a str,
    qos: QosDesc,
    values: bool,
    tx: mpsc::UnboundedSender<Arrival>,
    made: Option<anyhow::Result<()>>,
}

impl TypeVisitor for Subscriber<'_> {
    fn visit<M: RosMessage>(&mut self) {
        if self.made.is_some() || M::ROS_NAME != self.ros_type {
            return;
        }
        let (tx, values) = (self.tx.clone(), self.values);
        self.made = Some(hopswarm_ros::subscription::<M>(self.node, self.topic, self.qos).map(|sub| {
            tokio::task::spawn_local(async move {
                let mut stream = std::pin::pin!(sub.async_stream());
                while let Some(r) = stream.next().await {
                    let v = match r {
                        Ok((m, _)) if values => hopswarm_msgs::yaml::message_value(&m).map_err(|e| e.to_string()),
                        Ok(_) => Ok(Value::Map(Vec::new())),
                        Err(e) => Err(format!("{e:?}")),
                    };
                    if tx.send((Instant::now(), v)).is_err() {
                        break;
                    }
                }
            });
        }));
    }
}

/// Subscribe to `topic` (its type: `msg_type`, else the publishers'), waiting up to `limit`
/// for it to be discovered.
async fn subscribe(
    ctx: &ros2_client::Context,
    node: &mut ros2_client::Node,
    limit: Duration,
    domain: u16,
    topic: &str,
    msg_type: Option<&str>,
    values: bool,
) -> anyhow::Result<mpsc::UnboundedReceiver<Arrival>> {
    // once a publisher is there, half a second for the others (the QoS must suit them all)
    let mut seen = None;
    let g = discover(ctx, limit, |g, t| {
        if g.get(topic).is_some_and(|t| !t.publishers.is_empty()) {
            seen.get_or_insert(t);
        }
        seen.is_some_and(|s| t - s >= Duration::from_millis(500))
    })
    .await;
    let found = g.get(topic).cloned().unwrap_or_default();
    let ros_type = match msg_type {
        Some(t) => t.to_string(),
        None => {
            let types: BTreeSet<&str> = found.publishers.iter().map(|e| e.ros_type.as_str()).collect();
            match types.into_iter().collect::<Vec<_>>().as_slice() {
                [one] => one.to_string(),
                [] => anyhow::bail!(
                    "topic {topic} is not published on domain {domain} (waited {:.1} s; `hopswarm topic list` shows \
                     what is)",
                    limit.as_secs_f64()
                ),
                many => anyhow::bail!("topic {topic} has publishers of several types ({}): give one", many.join(", ")),
            }
        }
    };
    let (tx, rx) = mpsc::unbounded_channel();
    let mut s =
        Subscriber { node, topic, ros_type: &ros_type, qos: found.subscription_qos(10), values, tx, made: None };
    hopswarm_msgs::visit_types(&mut s);
    s.made.ok_or_else(|| anyhow::anyhow!("{ros_type} is not a message type hopswarm knows (topic {topic})"))??;
    Ok(rx)
}

async fn echo(ctx: &ros2_client::Context, limit: Duration, domain: u16, a: EchoArgs) -> anyhow::Result<()> {
    let field: Vec<&str> =
        a.field.as_deref().map(|f| f.split('.').filter(|s| !s.is_empty()).collect()).unwrap_or_default();
    let mut node = hopswarm_ros::node(ctx, "/", "hopswarm_topic_echo")?;
    let local = tokio::task::LocalSet::new();
    local
        .run_until(async {
            let mut rx = subscribe(ctx, &mut node, limit, domain, &a.topic, a.msg_type.as_deref(), true).await?;
            let deadline = a.timeout_s.map(|s| tokio::time::Instant::now() + Duration::from_secs_f64(s));
            let mut printed = 0u64;
            loop {
                let next = match deadline {
                    Some(d) => match tokio::time::timeout_at(d, rx.recv()).await {
                        Ok(n) => n,
                        Err(_) if printed > 0 => return Ok(()),
                        Err(_) => anyhow::bail!("no message on {} within {} s", a.topic, a.timeout_s.unwrap_or(0.0)),
                    },
                    None => rx.recv().await,
                };
                let Some((_, value)) = next else { anyhow::bail!("the subscription to {} closed", a.topic) };
                let value = value.map_err(|e| anyhow::anyhow!("a message on {} could not be read: {e}", a.topic))?;
                let selected = if field.is_empty() {
                    &value
                } else {
                    value.field(&field).ok_or_else(|| {
                        anyhow::anyhow!("Invalid field '{}': the message has no such field", field.join("."))
                    })?
                };
                crate::common::out(&match selected {
                    Value::Map(_) => format!("{}---\n", selected.truncated(&a.options).to_yaml()),
                    other => format!("{}\n---\n", other.truncated(&a.options).to_python_str()),
                })?;
                printed += 1;
                if a.once {
                    return Ok(());
                }
            }
        })
        .await
}

/// `ros2 topic hz`'s statistics over the last `window` intervals: rate, min, max, standard
/// deviation (s) and the number of intervals.
pub fn hz_stats(intervals: &std::collections::VecDeque<f64>) -> Option<(f64, f64, f64, f64, usize)> {
    let n = intervals.len();
    if n == 0 {
        return None;
    }
    let mean = intervals.iter().sum::<f64>() / n as f64;
    let rate = if mean > 0.0 { 1.0 / mean } else { 0.0 };
    let std = (intervals.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64).sqrt();
    let min = intervals.iter().copied().fold(f64::INFINITY, f64::min);
    let max = intervals.iter().copied().fold(0.0, f64::max);
    Some((rate, min, max, std, n))
}

async fn hz(
    ctx: &ros2_client::Context,
    limit: Duration,
    domain: u16,
    topic: &str,
    window: usize,
) -> anyhow::Result<()> {
    let mut node = hopswarm_ros::node(ctx, "/", "hopswarm_topic_hz")?;
    let local = tokio::task::LocalSet::new();
    local
        .run_until(async {
            let mut rx = subscribe(ctx, &mut node, limit, domain, topic, None, false).await?;
            let mut intervals = std::collections::VecDeque::new();
            let (mut last, mut fresh) = (None::<Instant>, false);
            let mut report = tokio::time::interval(Duration::from_secs(1));
            report.tick().await;
            loop {
                tokio::select! {
                    n = rx.recv() => {
                        let Some((at, _)) = n else { anyhow::bail!("the subscription to {topic} closed") };
                        if let Some(prev) = last {
                            intervals.push_back(at.duration_since(prev).as_secs_f64());
                            if intervals.len() > window {
                                intervals.pop_front();
                            }
                            fresh = true;
                        }
                        last = Some(at);
                    }
                    _ = report.tick() => {
                        if let (true, Some((rate, min, max, std, n))) = (fresh, hz_stats(&intervals)) {
                            crate::common::out(&format!(
                                "average rate: {rate:.3}\n\tmin: {min:.3}s max: {max:.3}s std dev: {std:.5}s window: {n}\n"
                            ))?;
                            fresh = false;
                        }
                    }
                }
            }
        })
        .await
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hz_statistics_are_ros2_topic_hz_s() {
        // ros2topic.verb.hz.ROSTopicHz.get_hz: mean interval, population standard deviation
        let w: std::collections::VecDeque<f64> = [0.1, 0.1, 0.2, 0.2].into();
        let (rate, min, max, std, n) = hz_stats(&w).unwrap();
        assert!((rate - 1.0 / 0.15).abs() < 1e-12);
        assert_eq!((min, max, n), (0.1, 0.2, 4));
        assert!((std - 0.05).abs() < 1e-12);
        assert_eq!(hz_stats(&Default::default()), None);
    }

    #[test]
    fn a_subscription_asks_only_what_every_publisher_offers() {
        let e = |reliable, transient_local| Endpoint {
            gid: String::new(),
            ros_type: "t".into(),
            reliable,
            transient_local,
            depth: None,
        };
        let g = TopicGraph { publishers: vec![e(true, true), e(true, false)], subscriptions: vec![] };
        assert_eq!(g.subscription_qos(10), QosDesc { reliable: true, transient_local: false, depth: 10 });
        let g = TopicGraph { publishers: vec![e(false, true)], subscriptions: vec![] };
        assert_eq!(g.subscription_qos(1), QosDesc { reliable: false, transient_local: true, depth: 1 });
        assert!(!TopicGraph::default().subscription_qos(1).reliable);
    }
}
