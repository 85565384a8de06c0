//! The world's recorder: channels are declared up front on the world thread, then a writer
//! thread compresses and writes while the world waits for answers. Messages are encoded on the
//! world thread, in step order, so the file's order is the world's order.

use anyhow::Context as _;
use hopswarm_msgs::RosMessage;
use hopswarm_record::{Channel, QosDesc, Recorder};
use std::fs::File;
use std::io::BufWriter;
use std::sync::mpsc::{sync_channel, SyncSender};
use std::thread::JoinHandle;

enum Cmd {
    Write(Channel, u64, Vec<u8>),
    Flush,
}

/// Recording of a run (or nothing, when the run is not recorded).
pub struct Rec {
    recorder: Option<Recorder<BufWriter<File>>>,
    thread: Option<(SyncSender<Cmd>, JoinHandle<anyhow::Result<u64>>)>,
}

impl Rec {
    pub fn new(recorder: Option<Recorder<BufWriter<File>>>) -> Self {
        Rec { recorder, thread: None }
    }

    /// Declare a channel (before [`Rec::start`]).
    pub fn channel<M: RosMessage>(&mut self, topic: &str, q: QosDesc) -> anyhow::Result<Option<Channel>> {
        match &mut self.recorder {
            Some(r) => Ok(Some(r.channel::<M>(topic, q)?)),
            None => Ok(None),
        }
    }

    /// Hand the file to the writer thread.
    pub fn start(&mut self) {
        if let Some(mut r) = self.recorder.take() {
            let (tx, rx) = sync_channel::<Cmd>(1 << 16);
            let handle = std::thread::Builder::new()
                .name("recorder".into())
                .spawn(move || -> anyhow::Result<u64> {
                    for cmd in rx {
                        match cmd {
                            Cmd::Write(ch, t, bytes) => r.write_encoded(ch, t, &bytes)?,
                            Cmd::Flush => r.flush()?,
                        }
                    }
                    Ok(r.finish()?)
                })
                .expect("recorder thread");
            self.thread = Some((tx, handle));
        }
    }

    pub fn write<M: RosMessage>(&mut self, ch: Option<Channel>, t: u64, m: &M) -> anyhow::Result<()> {
        let Some(ch) = ch else { return Ok(()) };
        if let Some((tx, _)) = &self.thread {
            if tx.send(Cmd::Write(ch, t, hopswarm_msgs::encode(m))).is_err() {
                return self.fail();
            }
        } else if let Some(r) = &mut self.recorder {
            r.write(ch, t, m)?;
        }
        Ok(())
    }

    /// Close the open chunk so a crash loses at most what follows.
    pub fn flush(&mut self) -> anyhow::Result<()> {
        if let Some((tx, _)) = &self.thread {
            if tx.send(Cmd::Flush).is_err() {
                return self.fail();
            }
        } else if let Some(r) = &mut self.recorder {
            r.flush()?;
        }
        Ok(())
    }

    /// The writer thread stopped early: collect its error.
    fn fail(&mut self) -> anyhow::Result<()> {
        match self.thread.take() {
            Some((_, h)) => match h.join() {
                Ok(Err(e)) => Err(e.context("recording failed")),
                _ => anyhow::bail!("recording thread stopped"),
            },
            None => Ok(()),
        }
    }

    /// Write the summary and indexes; returns the number of messages recorded.
    pub fn finish(mut self) -> anyhow::Result<Option<u64>> {
        if let Some((tx, h)) = self.thread.take() {
            drop(tx);
            let n = h
                .join()
                .map_err(|_| anyhow::anyhow!("recording thread panicked"))?
                .context("finishing the recording")?;
            return Ok(Some(n));
        }
        match self.recorder.take() {
            Some(r) => Ok(Some(r.finish().context("finishing the recording")?)),
            None => Ok(None),
        }
    }
}
