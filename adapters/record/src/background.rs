//! A recorder that writes on its own thread: channels are declared up front on the caller's
//! thread, then a writer thread compresses and writes while the caller goes on (the world waits
//! for answers). Messages are encoded on the caller's thread, in its order, so the file's order
//! is the caller's.

use crate::{Channel, QosDesc, RecordError, Recorder};
use hopswarm_msgs::RosMessage;
use std::fs::File;
use std::io::BufWriter;
use std::sync::mpsc::{sync_channel, SyncSender};
use std::thread::JoinHandle;

enum Cmd {
    Write(Channel, u64, Vec<u8>),
    Flush,
}

/// Recording of a run (or nothing, when the run is not recorded).
pub struct Background {
    recorder: Option<Recorder<BufWriter<File>>>,
    thread: Option<(SyncSender<Cmd>, Writer)>,
}

/// The writer thread: the number of messages written, or why it stopped.
type Writer = JoinHandle<Result<u64, RecordError>>;

impl Background {
    pub fn new(recorder: Option<Recorder<BufWriter<File>>>) -> Self {
        Background { recorder, thread: None }
    }

    /// Declare a channel (before [`Background::start`]).
    pub fn channel<M: RosMessage>(&mut self, topic: &str, q: QosDesc) -> Result<Option<Channel>, RecordError> {
        match &mut self.recorder {
            Some(r) => Ok(Some(r.channel::<M>(topic, q)?)),
            None => Ok(None),
        }
    }

    /// Hand the file to the writer thread.
    pub fn start(&mut self) -> Result<(), RecordError> {
        if let Some(mut r) = self.recorder.take() {
            let (tx, rx) = sync_channel::<Cmd>(1 << 16);
            let handle = std::thread::Builder::new()
                .name("recorder".into())
                .spawn(move || -> Result<u64, RecordError> {
                    for cmd in rx {
                        match cmd {
                            Cmd::Write(ch, t, bytes) => r.write_encoded(ch, t, &bytes)?,
                            Cmd::Flush => r.flush()?,
                        }
                    }
                    r.finish()
                })
                .map_err(RecordError::Thread)?;
            self.thread = Some((tx, handle));
        }
        Ok(())
    }

    /// Record `m` at `t` on `ch` (nothing without a channel: the run is not recorded).
    pub fn write<M: RosMessage>(&mut self, ch: Option<Channel>, t: u64, m: &M) -> Result<(), RecordError> {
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
    pub fn flush(&mut self) -> Result<(), RecordError> {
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
    fn fail(&mut self) -> Result<(), RecordError> {
        match self.thread.take() {
            Some((_, h)) => match h.join() {
                Ok(Err(e)) => Err(e),
                _ => Err(RecordError::Stopped),
            },
            None => Ok(()),
        }
    }

    /// Write the summary and indexes; returns the number of messages recorded.
    pub fn finish(mut self) -> Result<Option<u64>, RecordError> {
        if let Some((tx, h)) = self.thread.take() {
            drop(tx);
            return Ok(Some(h.join().map_err(|_| RecordError::Stopped)??));
        }
        self.recorder.take().map(Recorder::finish).transpose()
    }
}
