//! The world's phases as JSON lines (`world_node --events FILE`, `RUN_DIR/events.jsonl` from the
//! launcher), for scripts and tests that wait for a phase of a run: one object a line, written
//! and flushed as it happens, each with an `"event"` key:
//!
//! - `{"event": "stepping", "landers": N}`: discovery is over, step 0 begins;
//! - `{"event": "step", "step": K}`: K steps integrated, at each tenth of the run (as the
//!   progress lines);
//! - `{"event": "lost", "lander": ID, "step": K, "cause": "silent" | "impact: ..."}`;
//! - `{"event": "rejoined", "lander": ID, "step": K}`: ticked again from step K;
//! - `{"event": "impact", "step": K}`: the impact happened at step K;
//! - `{"event": "end", "steps": K, "signalled": BOOL, "quit": BOOL}` (quit: a
//!   `SetSimulationState(STATE_QUITTING)` ended the run).
//!
//! The wording of the log lines may change; these keys do not.

use anyhow::Context as _;
use std::io::Write as _;
use std::path::Path;

/// The events file, or nothing when none was asked for.
pub struct Events(Option<std::io::LineWriter<std::fs::File>>);

impl Events {
    /// Events written to `path` (created or truncated), or nowhere.
    pub fn create(path: Option<&Path>) -> anyhow::Result<Events> {
        let file = path
            .map(|p| std::fs::File::create(p).with_context(|| format!("cannot create events file {}", p.display())))
            .transpose()?;
        Ok(Events(file.map(std::io::LineWriter::new)))
    }

    /// Write one event: `event` and the fields of `fields` (a JSON object).
    pub fn emit(&mut self, event: &str, fields: serde_json::Value) {
        let Some(w) = &mut self.0 else { return };
        let mut line = serde_json::Map::new();
        line.insert("event".into(), event.into());
        if let serde_json::Value::Object(f) = fields {
            line.extend(f);
        }
        if let Err(e) = writeln!(w, "{}", serde_json::Value::Object(line)) {
            tracing::warn!("cannot write the events file: {e}");
            self.0 = None;
        }
    }
}
