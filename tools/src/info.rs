//! `hopswarm info RUN.mcap`: what a recording holds, like `ros2 bag info`.
//!
//! Reads the summary section when the file has one (a finished recording); a file without one
//! (a run that was killed) is scanned message by message up to its last complete chunk.

use crate::cli::InfoArgs;
use crate::common::out;
use crate::fail::{Failure, OrInput as _};
use anyhow::Context as _;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// One topic of a recording.
pub struct TopicInfo {
    pub ros_type: String,
    pub count: u64,
}

/// What `hopswarm info` reports.
pub struct Info {
    pub messages: u64,
    pub start_ns: u64,
    pub end_ns: u64,
    pub steps: u64,
    pub topics: BTreeMap<String, TopicInfo>,
    pub metadata: BTreeMap<String, String>,
    pub complete: bool,
}

/// A recording read into memory once: its bytes and what its summary (or a scan) says.
pub struct Recording {
    pub path: PathBuf,
    bytes: Vec<u8>,
    pub info: Info,
}

impl Recording {
    pub fn open(path: &Path) -> anyhow::Result<Recording> {
        let bytes = std::fs::read(path).with_context(|| format!("{}: cannot read", path.display()))?;
        let info = info_of(path, &bytes)?;
        Ok(Recording { path: path.to_path_buf(), bytes, info })
    }

    /// The scenario the recording was made with (from its metadata record).
    pub fn scenario(&self) -> anyhow::Result<hopswarm_scenario::Scenario> {
        let text = self.info.metadata.get("scenario_toml").with_context(|| {
            format!("{}: no hopswarm metadata record (not a hopswarm recording?)", self.path.display())
        })?;
        Ok(hopswarm_scenario::Scenario::from_recorded_toml(
            text,
            &format!("{} (recorded scenario)", self.path.display()),
        )?)
    }

    /// How the recording lays out sim time (its format's [`Layout`](hopswarm_views::outbox::Layout)).
    pub fn layout(&self) -> hopswarm_views::outbox::Layout {
        let format = hopswarm_record::format_version(&self.info.metadata).unwrap_or(hopswarm_record::FORMAT_VERSION);
        hopswarm_views::outbox::Layout::of_format(format)
    }

    /// The recorded scenario, checked to have lander `k` (`--lander K`).
    pub fn scenario_with_lander(&self, k: u16) -> anyhow::Result<hopswarm_scenario::Scenario> {
        let s = self.scenario()?;
        if k >= s.landers {
            anyhow::bail!(
                "{}: --lander {k} is out of range (the recording has landers 0..={})",
                self.path.display(),
                s.landers - 1
            );
        }
        Ok(s)
    }

    /// Call `f(topic, payload)` for every readable message in file order; a cut recording
    /// ends at its last complete chunk.
    pub fn for_each(&self, mut f: impl FnMut(&str, &[u8]) -> anyhow::Result<()>) -> anyhow::Result<()> {
        let stream = mcap::MessageStream::new(&self.bytes)
            .with_context(|| format!("{}: not a readable MCAP file", self.path.display()))?;
        for m in stream {
            let Ok(m) = m else { break };
            f(&m.channel.topic, &m.data).with_context(|| format!("{}: {}", self.path.display(), m.channel.topic))?;
        }
        Ok(())
    }
}

impl Recording {
    /// Call `f(message)` (topic, schema, channel metadata, log time, payload) for every
    /// readable message in file order; a cut recording ends at its last complete chunk.
    pub fn for_each_full(&self, mut f: impl FnMut(&mcap::Message) -> anyhow::Result<()>) -> anyhow::Result<()> {
        let stream = mcap::MessageStream::new(&self.bytes)
            .with_context(|| format!("{}: not a readable MCAP file", self.path.display()))?;
        for m in stream {
            let Ok(m) = m else { break };
            f(&m)?;
        }
        Ok(())
    }
}

/// What a recording holds (see [`Recording::open`]).
pub fn read(path: &Path) -> anyhow::Result<Info> {
    Ok(Recording::open(path)?.info)
}

fn info_of(path: &Path, bytes: &[u8]) -> anyhow::Result<Info> {
    if bytes.len() < 8 || &bytes[..8] != mcap::MAGIC {
        anyhow::bail!("{}: not an MCAP file (no MCAP magic at the start)", path.display());
    }
    let summary = mcap::Summary::read(bytes).ok().flatten();
    let mut info = Info {
        messages: 0,
        start_ns: 0,
        end_ns: 0,
        steps: 0,
        topics: BTreeMap::new(),
        metadata: BTreeMap::new(),
        complete: false,
    };
    match summary.as_ref().and_then(|s| s.stats.as_ref().map(|st| (s, st))) {
        Some((s, st)) => {
            info.complete = true;
            info.messages = st.message_count;
            info.start_ns = st.message_start_time;
            info.end_ns = st.message_end_time;
            for (id, ch) in &s.channels {
                let count = st.channel_message_counts.get(id).copied().unwrap_or(0);
                let ros_type = ch.schema.as_ref().map(|sc| sc.name.clone()).unwrap_or_default();
                info.topics.insert(ch.topic.clone(), TopicInfo { ros_type, count });
            }
            for idx in &s.metadata_indexes {
                if let Ok(m) = mcap::read::metadata(bytes, idx) {
                    if m.name == hopswarm_record::METADATA_NAME {
                        info.metadata = m.metadata;
                    }
                }
            }
        }
        None => {
            // no summary (a cut recording): the run metadata comes first, before any chunk
            if let Ok(records) = mcap::read::LinearReader::new(bytes) {
                for r in records.take(64) {
                    match r {
                        Ok(mcap::records::Record::Metadata(m)) if m.name == hopswarm_record::METADATA_NAME => {
                            info.metadata = m.metadata;
                            break;
                        }
                        Ok(_) => {}
                        Err(_) => break,
                    }
                }
            }
            if !info.metadata.is_empty() {
                hopswarm_record::format_version(&info.metadata).with_context(|| path.display().to_string())?;
            }
            // then scan what is readable
            let (mut start, mut end) = (u64::MAX, 0u64);
            let stream = mcap::MessageStream::new(bytes)
                .with_context(|| format!("{}: not a readable MCAP file", path.display()))?;
            for m in stream {
                let Ok(m) = m else { break };
                start = start.min(m.log_time);
                end = end.max(m.log_time);
                info.messages += 1;
                let ros_type = m.channel.schema.as_ref().map(|s| s.name.clone()).unwrap_or_default();
                info.topics.entry(m.channel.topic.clone()).or_insert(TopicInfo { ros_type, count: 0 }).count += 1;
            }
            if info.messages == 0 {
                anyhow::bail!("{}: truncated MCAP file: no summary and no complete chunk", path.display());
            }
            info.start_ns = start;
            info.end_ns = end;
        }
    }
    let clocks = info.topics.get("/clock").map(|t| t.count).unwrap_or(0);
    info.steps = clocks;
    if !info.metadata.is_empty() {
        let format = hopswarm_record::format_version(&info.metadata).with_context(|| path.display().to_string())?;
        // format 2 has a `/clock` at the start of the run and one after each step
        if hopswarm_views::outbox::Layout::of_format(format).clock_after_step {
            info.steps = clocks.saturating_sub(1);
        }
    }
    Ok(info)
}

/// `hopswarm info`: the text report or, with `--json`, its JSON; a file that is not a
/// readable recording is bad input.
pub fn command(a: InfoArgs) -> Result<(), Failure> {
    let info = read(&a.file).or_input()?;
    if a.json {
        out(&format!("{}\n", serde_json::to_string_pretty(&json(&info)).map_err(Failure::runtime)?))
    } else {
        out(&render(&a.file, &info))
    }
}

/// The JSON report: the same fields as the text, topics by name.
fn json(info: &Info) -> serde_json::Value {
    let topics: serde_json::Map<String, serde_json::Value> = info
        .topics
        .iter()
        .map(|(k, t)| (k.clone(), serde_json::json!({"type": t.ros_type, "count": t.count})))
        .collect();
    serde_json::json!({
        "complete": info.complete, "messages": info.messages, "steps": info.steps,
        "start_ns": info.start_ns, "end_ns": info.end_ns, "topics": topics, "metadata": info.metadata,
    })
}

/// The text report, as `ros2 bag info` lays it out.
pub fn render(path: &Path, info: &Info) -> String {
    use std::fmt::Write as _;
    let mut o = String::new();
    let secs = hopswarm_units::seconds_of_ns;
    let _ = writeln!(o, "Files:             {}", path.display());
    let _ = writeln!(
        o,
        "Complete:          {}",
        if info.complete {
            "yes (summary and indexes present)"
        } else {
            "no (no summary: scanned up to the last readable chunk)"
        }
    );
    if let Some(name) = info.metadata.get("scenario_name") {
        let _ = writeln!(
            o,
            "Scenario:          {name} (seed {}, {} landers)",
            info.metadata.get("seed").map_or("?", |s| s),
            info.metadata.get("landers").map_or("?", |s| s)
        );
    }
    if let Some(v) = info.metadata.get("hopswarm_version") {
        let format = hopswarm_record::format_version(&info.metadata).map_or("?".to_string(), |f| f.to_string());
        let _ = writeln!(o, "Recorded by:       hopswarm {v} (recording format {format})");
    }
    let _ = writeln!(o, "Duration:          {:.3} s (sim time)", secs(info.end_ns.saturating_sub(info.start_ns)));
    let _ = writeln!(o, "Start:             {:.3} s", secs(info.start_ns));
    let _ = writeln!(o, "End:               {:.3} s", secs(info.end_ns));
    let _ = writeln!(o, "Steps:             {}", info.steps);
    let _ = writeln!(o, "Messages:          {}", info.messages);
    let _ = writeln!(o, "Topics:            {}", info.topics.len());
    for (topic, t) in &info.topics {
        let _ = writeln!(o, "  {topic} | Type: {} | Count: {}", t.ros_type, t.count);
    }
    o
}
