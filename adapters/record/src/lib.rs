//! MCAP recording with the `ros2` profile, exactly as `ROS2.md` lays out: `cdr` messages
//! (4-byte encapsulation header + CDR, the bytes that go on the wire), `ros2msg` schemas with
//! every dependency, `offered_qos_profiles` channel metadata, log time = publish time = sim time.
//! Run metadata (scenario text, seed, version) goes in a metadata record named `hopswarm`,
//! with the recording's format version ([`FORMAT_VERSION`], key [`FORMAT_KEY`]): readers accept
//! every version up to theirs and refuse a newer one, naming it ([`format_version`]).
//! [`Recorder::flush`] closes the open chunk, so a crash loses at most what came after it.
//! [`Background`] writes a recorder's file on its own thread.

mod background;
pub use background::Background;

use hopswarm_msgs::RosMessage;
use mcap::records::{MessageHeader, Metadata};
use mcap::{Compression, WriteOptions, Writer};
use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, Seek, Write};
use std::path::Path;
use thiserror::Error;

/// The name of the run-metadata record.
pub const METADATA_NAME: &str = "hopswarm";

/// The metadata key holding the recording's format version.
pub const FORMAT_KEY: &str = "format_version";

/// The format this build writes and the newest it reads. History (`docs/recording.md`):
/// - 0: no `format_version` key (hopswarm 0.1.0 up to 2026-12-20);
/// - 1: the same topics, types, QoS metadata and run metadata as 0, plus `format_version`;
/// - 2: what rosbag2 on ROS 2 Jazzy writes: `offered_qos_profiles` with string policies and
///   infinite durations, `topic_type_hash` filled (RIHS01); sim time starts at
///   `hopswarm_world::SIM_EPOCH_NS` (1 s) and every step's `/clock` comes before
///   the messages stamped with its time.
pub const FORMAT_VERSION: u32 = 2;

/// The format version of a recording with this `hopswarm` metadata record: 0 without the key,
/// an error for a version newer than [`FORMAT_VERSION`] or one that is not a number.
pub fn format_version(metadata: &BTreeMap<String, String>) -> Result<u32, RecordError> {
    let Some(text) = metadata.get(FORMAT_KEY) else { return Ok(0) };
    match text.trim().parse::<u32>() {
        Ok(v) if v <= FORMAT_VERSION => Ok(v),
        _ => Err(RecordError::Format { found: text.clone() }),
    }
}

#[derive(Debug, Error)]
pub enum RecordError {
    #[error("cannot create recording {path}: {source}")]
    Create { path: String, source: std::io::Error },
    #[error("recording: {0}")]
    Mcap(#[from] mcap::McapError),
    #[error("recording: topic {0} written before it was declared")]
    UnknownTopic(String),
    #[error("recording: cannot start the writer thread: {0}")]
    Thread(std::io::Error),
    #[error("recording: the writer thread stopped")]
    Stopped,
    #[error(
        "recording format version {found:?} is not one this hopswarm reads (formats 0..={FORMAT_VERSION}; \
         hopswarm {}): use the hopswarm that made it, or a newer one",
        env!("CARGO_PKG_VERSION")
    )]
    Format { found: String },
}

/// The QoS a channel was offered with (for `offered_qos_profiles`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct QosDesc {
    pub reliable: bool,
    pub transient_local: bool,
    pub depth: u32,
}

impl QosDesc {
    /// The YAML rosbag2 on ROS 2 Jazzy writes for one offered profile: metadata version 9, the
    /// policies as rmw's strings (`rmw_qos_*_policy_to_str`), every duration infinite
    /// (`RMW_DURATION_INFINITE`: no deadline, lifespan or lease is set), all nine keys in
    /// `rosbag2_storage`'s order (ros2/rosbag2 `jazzy`, `rosbag2_storage/src/rosbag2_storage/qos.cpp`).
    pub fn offered_yaml(&self) -> String {
        const INFINITE: &str = "\n    sec: 9223372036\n    nsec: 854775807";
        format!(
            "- history: keep_last\n  depth: {}\n  reliability: {}\n  durability: {}\n  deadline:{INFINITE}\n  \
             lifespan:{INFINITE}\n  liveliness: automatic\n  liveliness_lease_duration:{INFINITE}\n  \
             avoid_ros_namespace_conventions: false",
            self.depth,
            if self.reliable { "reliable" } else { "best_effort" },
            if self.transient_local { "transient_local" } else { "volatile" },
        )
    }

    /// The first profile of an `offered_qos_profiles` YAML, in either form rosbag2 reads:
    /// Jazzy's strings (version 9, what [`QosDesc::offered_yaml`] writes) or the integer enums
    /// of earlier versions (recording formats 0 and 1: reliability 1 reliable, durability 1
    /// transient local), which `rosbag2_storage` tells apart by the type of `history`.
    pub fn from_offered_yaml(yaml: &str) -> Option<QosDesc> {
        let key = |name: &str| -> Option<&str> {
            yaml.lines().find_map(|l| Some(l.trim().trim_start_matches("- ").strip_prefix(name)?.trim()))
        };
        let policy = |name: &str, yes: [&str; 2], no: [&str; 2]| -> Option<bool> {
            let v = key(name)?;
            if yes.contains(&v) {
                Some(true)
            } else {
                no.contains(&v).then_some(false)
            }
        };
        let reliable = policy("reliability:", ["reliable", "1"], ["best_effort", "2"])?;
        let transient_local = policy("durability:", ["transient_local", "1"], ["volatile", "2"])?;
        Some(QosDesc { reliable, transient_local, depth: key("depth:")?.parse().ok()? })
    }
}

/// A channel handle returned by [`Recorder::channel`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Channel(u16);

/// An MCAP writer for one run.
pub struct Recorder<W: Write + Seek> {
    writer: Writer<W>,
    schemas: BTreeMap<&'static str, u16>,
    topics: BTreeMap<String, u16>,
    sequence: u32,
    buf: Vec<u8>,
    messages: u64,
}

impl Recorder<BufWriter<File>> {
    /// Create `path` (overwriting) and write the run metadata.
    pub fn create(path: &Path, metadata: &BTreeMap<String, String>) -> Result<Self, RecordError> {
        let file =
            File::create(path).map_err(|source| RecordError::Create { path: path.display().to_string(), source })?;
        Recorder::new(BufWriter::with_capacity(1 << 20, file), metadata)
    }
}

impl<W: Write + Seek> Recorder<W> {
    /// A recorder over any seekable writer (tests use an in-memory cursor).
    pub fn new(w: W, metadata: &BTreeMap<String, String>) -> Result<Self, RecordError> {
        let opts = WriteOptions::new()
            .profile("ros2")
            .library(concat!("hopswarm ", env!("CARGO_PKG_VERSION")))
            .compression(Some(Compression::Zstd))
            .compression_level(1)
            .chunk_size(Some(4 << 20));
        let mut writer = opts.create(w)?;
        let mut metadata = metadata.clone();
        metadata.insert(FORMAT_KEY.to_string(), FORMAT_VERSION.to_string());
        writer.write_metadata(&Metadata { name: METADATA_NAME.to_string(), metadata })?;
        Ok(Recorder {
            writer,
            schemas: BTreeMap::new(),
            topics: BTreeMap::new(),
            sequence: 0,
            buf: Vec::new(),
            messages: 0,
        })
    }

    /// Declare `topic` carrying `M`, offered with `qos`. Idempotent.
    pub fn channel<M: RosMessage>(&mut self, topic: &str, qos: QosDesc) -> Result<Channel, RecordError> {
        if let Some(&id) = self.topics.get(topic) {
            return Ok(Channel(id));
        }
        let schema = match self.schemas.get(M::ROS_NAME) {
            Some(&id) => id,
            None => {
                let id = self.writer.add_schema(M::ROS_NAME, "ros2msg", M::schema_text().as_bytes())?;
                self.schemas.insert(M::ROS_NAME, id);
                id
            }
        };
        let mut meta = BTreeMap::new();
        meta.insert("offered_qos_profiles".to_string(), qos.offered_yaml());
        meta.insert("topic_type_hash".to_string(), M::type_hash());
        let id = self.writer.add_channel(schema, topic, "cdr", &meta)?;
        self.topics.insert(topic.to_string(), id);
        Ok(Channel(id))
    }

    /// Record `msg` on `ch` at sim time `time_ns`.
    pub fn write<M: RosMessage>(&mut self, ch: Channel, time_ns: u64, msg: &M) -> Result<(), RecordError> {
        let mut buf = std::mem::take(&mut self.buf);
        buf.clear();
        hopswarm_msgs::encode_into(msg, &mut buf);
        let r = self.write_encoded(ch, time_ns, &buf);
        self.buf = buf;
        r
    }

    /// Record an already encoded payload (encapsulation header + CDR) on `ch`.
    pub fn write_encoded(&mut self, ch: Channel, time_ns: u64, payload: &[u8]) -> Result<(), RecordError> {
        let header =
            MessageHeader { channel_id: ch.0, sequence: self.sequence, log_time: time_ns, publish_time: time_ns };
        self.sequence = self.sequence.wrapping_add(1);
        self.messages += 1;
        self.writer.write_to_known_channel(&header, payload)?;
        Ok(())
    }

    /// Close the open chunk and push it to the file.
    pub fn flush(&mut self) -> Result<(), RecordError> {
        self.writer.flush()?;
        Ok(())
    }

    /// Messages written so far.
    pub fn messages(&self) -> u64 {
        self.messages
    }

    /// Write the summary and indexes; the file is then complete.
    pub fn finish(mut self) -> Result<u64, RecordError> {
        self.writer.finish()?;
        Ok(self.messages)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn readers_take_every_format_up_to_theirs_and_refuse_a_newer_one() {
        let meta = |v: Option<&str>| -> BTreeMap<String, String> {
            v.map(|v| (FORMAT_KEY.to_string(), v.to_string())).into_iter().collect()
        };
        assert_eq!(format_version(&meta(None)).unwrap(), 0, "before versioning");
        assert_eq!(format_version(&meta(Some("1"))).unwrap(), 1);
        assert_eq!(format_version(&meta(Some("2"))).unwrap(), 2);
        for bad in ["3", "99", "one", "-1"] {
            let e = format_version(&meta(Some(bad))).unwrap_err().to_string();
            assert!(e.contains(&format!("recording format version \"{bad}\"")) && e.contains("formats 0..=2"), "{e}");
        }
    }

    /// Every QoS the nodes offer survives the YAML in the form this build writes, and the
    /// integer form of formats 0 and 1 (a line of a format-1 recording) still reads.
    #[test]
    fn offered_qos_reads_back_in_both_of_rosbag2s_forms() {
        for reliable in [false, true] {
            for transient_local in [false, true] {
                let q = QosDesc { reliable, transient_local, depth: 7 };
                assert_eq!(QosDesc::from_offered_yaml(&q.offered_yaml()), Some(q));
            }
        }
        let format_1 = "- history: 1\n  depth: 1\n  reliability: 2\n  durability: 2\n  deadline:\n    sec: 0\n    \
                        nsec: 0\n  liveliness: 1";
        assert_eq!(
            QosDesc::from_offered_yaml(format_1),
            Some(QosDesc { reliable: false, transient_local: false, depth: 1 })
        );
        assert_eq!(QosDesc::from_offered_yaml("nonsense"), None);
        assert_eq!(QosDesc::from_offered_yaml("- reliability: sometimes\n  durability: 1\n  depth: 1"), None);
    }

    #[test]
    fn a_recording_says_its_format() {
        let mut rec = Recorder::new(std::io::Cursor::new(Vec::new()), &BTreeMap::new()).unwrap();
        let ch = rec
            .channel::<hopswarm_msgs::rosgraph_msgs::Clock>(
                "/clock",
                QosDesc { reliable: false, transient_local: false, depth: 1 },
            )
            .unwrap();
        rec.write(ch, 1, &hopswarm_msgs::rosgraph_msgs::Clock::default()).unwrap();
        let bytes = {
            rec.writer.finish().unwrap();
            rec.writer.into_inner().into_inner()
        };
        let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
        let meta = mcap::read::metadata(&bytes, &summary.metadata_indexes[0]).unwrap();
        assert_eq!(meta.name, METADATA_NAME);
        assert_eq!(format_version(&meta.metadata).unwrap(), FORMAT_VERSION);
    }
}
