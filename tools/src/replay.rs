//! `hopswarm replay RUN.mcap`: republish a recording on ROS 2, like `ros2 bag play --clock`.
//!
//! Every recorded topic (or those asked for) is published again with its recorded type and
//! the QoS it was offered with (the channel's `offered_qos_profiles`), messages in log-time
//! order, paced so that sim time advances `rate` times faster than the wall clock. `/clock` is
//! the recording's own (one per step), published with the rest, so nodes using sim time follow
//! the replay. Payloads are decoded into the Rust wire types and re-encoded, which gives the
//! recorded bytes (the CDR encoding is canonical): stamps are the recorded ones.

use crate::cli::ReplayArgs;
use crate::common::out;
use crate::fail::{Failure, OrInput as _};
use crate::info::Recording;
use anyhow::Context as _;
use hopswarm_msgs::{RosMessage, TypeVisitor};
use hopswarm_record::QosDesc;
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// What to replay and how fast.
pub struct Options {
    pub rate: f64,
    pub looped: bool,
    /// Topics to replay (all when empty; `/clock` always).
    pub topics: Vec<String>,
    /// Window in seconds of sim time from the recording's first message.
    pub from_s: Option<f64>,
    pub to_s: Option<f64>,
    pub domain: u16,
    /// Wall seconds between creating the publishers and the first message (discovery).
    pub delay_s: f64,
}

/// What a replay did.
pub struct Outcome {
    pub messages: u64,
    pub passes: u64,
    /// Sim seconds replayed per wall second over the last pass.
    pub achieved_rate: f64,
    /// The latest any message went out after its due time, s.
    pub max_lag_s: f64,
}

/// A type-erased publisher: decode a recorded payload, publish it.
trait Republish {
    fn republish(&self, cdr: &[u8]) -> anyhow::Result<()>;
}

impl<M: RosMessage> Republish for ros2_client::Publisher<M> {
    fn republish(&self, cdr: &[u8]) -> anyhow::Result<()> {
        let m: M = hopswarm_msgs::decode(cdr)?;
        self.publish(m).map_err(|e| anyhow::anyhow!("publish failed: {e:?}"))
    }
}

/// Creates the publisher of the registered type whose ROS name is `ros_type`.
struct Maker<'a> {
    node: &'a mut ros2_client::Node,
    topic: &'a str,
    ros_type: &'a str,
    qos: QosDesc,
    made: Option<anyhow::Result<Box<dyn Republish>>>,
}

impl TypeVisitor for Maker<'_> {
    fn visit<M: RosMessage>(&mut self) {
        if self.made.is_none() && M::ROS_NAME == self.ros_type {
            self.made = Some(
                hopswarm_ros::publisher::<M>(self.node, self.topic, self.qos)
                    .map(|p| Box::new(p) as Box<dyn Republish>),
            );
        }
    }
}

/// One message to send.
struct Entry {
    log_time: u64,
    channel: usize,
    data: Vec<u8>,
}

/// `hopswarm replay`: a rate, delay or window out of range, a recording that cannot be read or
/// replayed, or a bad domain is bad input; Ctrl-C ends the replay normally.
pub fn command(a: ReplayArgs) -> Result<(), Failure> {
    let ReplayArgs { file, rate, looped, topics, from, to, domain, delay } = a;
    if !(rate.is_finite() && rate > 0.0 && rate <= 1e6) {
        return Err(Failure::input(format!("--rate {rate} is out of range (allowed: 0 < x <= 1e6)")));
    }
    if !(delay.is_finite() && (0.0..=600.0).contains(&delay)) {
        return Err(Failure::input(format!("--delay {delay} is out of range (allowed: 0 <= x <= 600 s)")));
    }
    let rec = Recording::open(&file).or_input()?;
    check_window(from, to, hopswarm_units::seconds_of_ns(rec.info.end_ns - rec.info.start_ns))?;
    let domain = hopswarm_ros::domain_id(domain).or_input()?;
    let stop = Arc::new(AtomicBool::new(false));
    let flag = stop.clone();
    ctrlc::set_handler(move || flag.store(true, Ordering::Relaxed)).map_err(Failure::runtime)?;
    let opts = Options { rate, looped, topics, from_s: from, to_s: to, domain, delay_s: delay };
    let o = run(&rec, &opts, stop).or_input()?;
    out(&format!(
        "{}: replayed {} messages in {} pass(es) on domain {domain}, {:.2}x sim time (asked {rate}x), \
         latest message {:.1} ms late\n",
        file.display(),
        o.messages,
        o.passes,
        o.achieved_rate,
        o.max_lag_s * 1e3
    ))
}

/// `--from` and `--to` lie in the recording (`duration` s long), `--from` before `--to`.
fn check_window(from: Option<f64>, to: Option<f64>, duration: f64) -> Result<(), Failure> {
    for (flag, v) in [("--from", from), ("--to", to)] {
        if let Some(v) = v {
            if !(v.is_finite() && (0.0..=duration).contains(&v)) {
                return Err(Failure::input(format!(
                    "{flag} {v} is out of range (allowed: 0 <= x <= {duration} s, the recording's length)"
                )));
            }
        }
    }
    if let (Some(a), Some(b)) = (from, to) {
        if a >= b {
            return Err(Failure::input(format!("--from {a} must be before --to {b}")));
        }
    }
    Ok(())
}

/// A recorded channel: topic, ROS type and offered QoS.
type Channel = (String, String, QosDesc);

pub fn run(rec: &Recording, opts: &Options, stop: Arc<AtomicBool>) -> anyhow::Result<Outcome> {
    let path = rec.path.display().to_string();
    check_topics(rec, opts, &path)?;
    let (channels, entries) = window(rec, opts)?;
    if entries.is_empty() {
        anyhow::bail!("{path}: no messages in the chosen window and topics");
    }
    let ctx = hopswarm_ros::context(opts.domain, hopswarm_ros::Role::Tool)?;
    let mut node = hopswarm_ros::node(&ctx, "/", "hopswarm_replay")?;
    let pubs = publishers(&mut node, &channels, &path)?;
    std::thread::sleep(Duration::from_secs_f64(opts.delay_s));
    let outcome = pace(rec, opts, &stop, &entries, &pubs, |e| format!("{path}: {}", channels[e.channel].0))?;
    // let reliable writers deliver the tail before the participant leaves
    std::thread::sleep(Duration::from_millis(500));
    drop(pubs);
    drop(node);
    drop(ctx);
    Ok(outcome)
}

/// Every topic asked for is in the recording.
fn check_topics(rec: &Recording, opts: &Options, path: &str) -> anyhow::Result<()> {
    let known: BTreeMap<&str, &str> = rec.info.topics.iter().map(|(t, i)| (t.as_str(), i.ros_type.as_str())).collect();
    for t in &opts.topics {
        if !known.contains_key(t.as_str()) {
            let all: Vec<&str> = known.keys().copied().filter(|k| !k.starts_with("/lander_")).collect();
            anyhow::bail!(
                "{path}: topic {t} is not in the recording (it has {} topics: {}, and /lander_NNN/...)",
                known.len(),
                all.join(", ")
            );
        }
    }
    Ok(())
}

/// The messages of the wanted topics in the window, in log-time order (file order within a
/// time), with their channels.
fn window(rec: &Recording, opts: &Options) -> anyhow::Result<(Vec<Channel>, Vec<Entry>)> {
    let wanted = |topic: &str| topic == "/clock" || opts.topics.is_empty() || opts.topics.iter().any(|t| t == topic);
    let start_ns = rec.info.start_ns;
    let from_ns = start_ns + opts.from_s.map_or(0, hopswarm_units::ns_of_seconds);
    let to_ns = opts.to_s.map_or(u64::MAX, |s| start_ns + hopswarm_units::ns_of_seconds(s));
    let mut channels: Vec<Channel> = Vec::new();
    let mut index: BTreeMap<String, usize> = BTreeMap::new();
    let mut entries: Vec<Entry> = Vec::new();
    rec.for_each_full(|m| {
        if !wanted(&m.channel.topic) || m.log_time < from_ns || m.log_time > to_ns {
            return Ok(());
        }
        let ch = match index.get(&m.channel.topic) {
            Some(&c) => c,
            None => {
                let ros_type = m.channel.schema.as_ref().map(|s| s.name.clone()).unwrap_or_default();
                let qos = m
                    .channel
                    .metadata
                    .get("offered_qos_profiles")
                    .and_then(|y| QosDesc::from_offered_yaml(y))
                    .unwrap_or(hopswarm_ros::qos::TELEMETRY);
                channels.push((m.channel.topic.clone(), ros_type, qos));
                index.insert(m.channel.topic.clone(), channels.len() - 1);
                channels.len() - 1
            }
        };
        entries.push(Entry { log_time: m.log_time, channel: ch, data: m.data.to_vec() });
        Ok(())
    })?;
    entries.sort_by_key(|e| e.log_time); // stable: file order within a time
    Ok((channels, entries))
}

/// One publisher per channel, of its recorded type and QoS.
fn publishers(
    node: &mut ros2_client::Node,
    channels: &[Channel],
    path: &str,
) -> anyhow::Result<Vec<Box<dyn Republish>>> {
    let mut pubs: Vec<Box<dyn Republish>> = Vec::with_capacity(channels.len());
    for (topic, ros_type, qos) in channels {
        let mut maker = Maker { node: &mut *node, topic, ros_type, qos: *qos, made: None };
        hopswarm_msgs::visit_types(&mut maker);
        let made = maker
            .made
            .with_context(|| format!("{path}: topic {topic} has type {ros_type:?}, not a hopswarm message type"))?;
        pubs.push(made?);
    }
    Ok(pubs)
}

/// Publish `entries` paced in sim time, once or (looped) until `stop`; `what` names an entry
/// in a publishing error.
fn pace(
    rec: &Recording,
    opts: &Options,
    stop: &AtomicBool,
    entries: &[Entry],
    pubs: &[Box<dyn Republish>],
    what: impl Fn(&Entry) -> String,
) -> anyhow::Result<Outcome> {
    let start_ns = rec.info.start_ns;
    let mut bar = crate::common::progress("replay", "messages", entries.len() as u64);
    let t_first = entries[0].log_time;
    let (mut messages, mut passes, mut max_lag, mut achieved) = (0u64, 0u64, 0.0f64, 0.0f64);
    'outer: loop {
        let t0 = Instant::now();
        bar.restart();
        for (i, e) in entries.iter().enumerate() {
            if stop.load(Ordering::Relaxed) {
                break 'outer;
            }
            let due = Duration::from_secs_f64(hopswarm_units::seconds_of_ns(e.log_time - t_first) / opts.rate);
            let now = t0.elapsed();
            if due > now {
                std::thread::sleep(due - now);
            } else {
                max_lag = max_lag.max((now - due).as_secs_f64());
            }
            pubs[e.channel].republish(&e.data).with_context(|| what(e))?;
            messages += 1;
            bar.set(i as u64 + 1, format_args!(", sim {:.1} s", hopswarm_units::seconds_of_ns(e.log_time - start_ns)));
        }
        passes += 1;
        let span = hopswarm_units::seconds_of_ns(entries.last().map_or(t_first, |e| e.log_time) - t_first);
        achieved = span / t0.elapsed().as_secs_f64().max(1e-9);
        if !opts.looped {
            break;
        }
    }
    bar.finish("");
    Ok(Outcome { messages, passes, achieved_rate: achieved, max_lag_s: max_lag })
}
