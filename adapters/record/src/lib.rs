//! MCAP recording with the `ros2` profile, exactly as `ROS2.md` lays out: `cdr` messages
//! (4-byte encapsulation header + CDR, the bytes that go on the wire), `ros2msg` schemas with
//! every dependency, `offered_qos_profiles` channel metadata, log time = publish time = sim time.
//! Run metadata (scenario text, seed, version) goes in a metadata record named `hopswarm`.
//! [`Recorder::flush`] closes the open chunk, so a crash loses at most what came after it.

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

#[derive(Debug, Error)]
pub enum RecordError {
    #[error("cannot create recording {path}: {source}")]
    Create { path: String, source: std::io::Error },
    #[error("recording: {0}")]
    Mcap(#[from] mcap::McapError),
    #[error("recording: topic {0} written before it was declared")]
    UnknownTopic(String),
}

/// The QoS a channel was offered with (for `offered_qos_profiles`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct QosDesc {
    pub reliable: bool,
    pub transient_local: bool,
    pub depth: u32,
}

impl QosDesc {
    /// The YAML rosbag2 writes for one offered profile (integer enums, all nine keys).
    pub fn offered_yaml(&self) -> String {
        format!(
            "- history: 1\n  depth: {}\n  reliability: {}\n  durability: {}\n  deadline:\n    sec: 0\n    nsec: 0\n  \
             lifespan:\n    sec: 0\n    nsec: 0\n  liveliness: 1\n  liveliness_lease_duration:\n    sec: 0\n    nsec: 0\n  \
             avoid_ros_namespace_conventions: false",
            self.depth,
            if self.reliable { 1 } else { 2 },
            if self.transient_local { 1 } else { 2 },
        )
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
        writer.write_metadata(&Metadata { name: METADATA_NAME.to_string(), metadata: metadata.clone() })?;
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
        meta.insert("topic_type_hash".to_string(), String::new());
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
