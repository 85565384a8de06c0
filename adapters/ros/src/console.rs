//! A process's console: the lines it says, its log and its progress.
//!
//! - [`init`] installs the process's tracing subscriber: log records to stderr (filtered by
//!   `HOPSWARM_LOG`, default [`crate::DEFAULT_LOG_FILTER`]; colours only on a terminal) and, with
//!   `log`, to that file too (plain text), with panics; progress events (target
//!   [`PROGRESS_TARGET`], from any crate, e.g. the fast gravity field's build) become a
//!   [`Progress`] each.
//! - [`say`] writes one `program: message` line to stderr and to the log file.
//! - [`Progress`] is a progress bar (`indicatif`) when stderr is a terminal, and otherwise a few
//!   plain lines (one per tenth, or one every few seconds for counts that grow slowly); the log
//!   file always gets the plain lines. Lines said while a bar is drawn go above it.
//!
//! - [`rosout`]: from then on, the lines said (INFO) and the warnings and errors logged are also
//!   published on `/rosout` (`rcl_interfaces/msg/Log`) as the given node's, as an rclcpp node's
//!   logger does, for `rqt_console` and `ros2 topic echo /rosout`.
//!
//! Before [`init`] (or without it) lines go to stderr only and progress is plain lines.

use std::fmt::Display;
use std::io::Write as _;
use std::path::Path;
use std::sync::{Mutex, OnceLock};
use std::time::{Duration, Instant};

/// The tracing target of progress events: `tracing::info!(target: PROGRESS_TARGET, done, total,
/// unit = "samples", "what")` reports `done` of `total` for the task named by the message
/// (defined by the fast-field cache, the first crate to report progress this way, which does
/// not depend on this one).
pub use hopswarm_fieldcache::PROGRESS_TARGET;

struct State {
    program: String,
    log: Option<Mutex<std::fs::File>>,
    /// Bars are drawn (stderr is a terminal).
    multi: Option<indicatif::MultiProgress>,
}

static STATE: OnceLock<State> = OnceLock::new();

/// Why the console could not be set up.
#[derive(Debug, thiserror::Error)]
pub enum ConsoleError {
    /// The `--log` file cannot be created (bad input).
    #[error("cannot create the log file {path}: {source}")]
    LogFile { path: String, source: std::io::Error },
    /// The tracing subscriber could not be installed (a runtime failure).
    #[error("cannot install the log subscriber: {0}")]
    Subscriber(String),
}

fn program_name() -> String {
    std::env::args()
        .next()
        .and_then(|a| Path::new(&a).file_name().map(|f| f.to_string_lossy().into_owned()))
        .unwrap_or_else(|| "hopswarm".into())
}

fn multi() -> Option<&'static indicatif::MultiProgress> {
    STATE.get().and_then(|s| s.multi.as_ref())
}

/// Write `text` (whole lines) to stderr, above any bar.
fn to_stderr(text: &str) {
    let write = || {
        let _ = std::io::stderr().lock().write_all(text.as_bytes());
    };
    match multi() {
        Some(m) => m.suspend(write),
        None => write(),
    }
}

fn to_log(text: &str) {
    if let Some(f) = STATE.get().and_then(|s| s.log.as_ref()) {
        let mut f = f.lock().unwrap_or_else(|p| p.into_inner());
        let _ = f.write_all(text.as_bytes()).and_then(|()| f.flush());
    }
}

fn line(msg: impl Display) -> String {
    let program = STATE.get().map_or_else(program_name, |s| s.program.clone());
    format!("{program}: {msg}\n")
}

/// Say `msg` as one line (`program: msg`) on stderr and in the log file (and `/rosout`).
pub fn say(msg: impl Display) {
    let msg = msg.to_string();
    let line = line(&msg);
    to_stderr(&line);
    to_log(&line);
    to_rosout(ros2_client::log::Log::INFO, msg, "", 0);
}

/// The node whose `/rosout` writer carries this process's log ([`rosout`]).
static ROSOUT: Mutex<Option<ros2_client::rosout::NodeLoggingHandle>> = Mutex::new(None);

thread_local! {
    /// Set while a record is being published on `/rosout`: what the publishing logs itself is
    /// not published again.
    static IN_ROSOUT: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// From now on, publish the lines this process says and its warnings and errors on `/rosout`
/// as `node`'s (a node made with rosout on, [`crate::node_with_rosout`]), until the returned
/// guard is dropped: keep it after the node, so that it goes first (on every return path)
/// and the writer goes with the node.
#[must_use = "publishing on /rosout stops when the guard is dropped"]
pub fn rosout(node: &ros2_client::Node) -> Rosout {
    *ROSOUT.lock().unwrap_or_else(|p| p.into_inner()) = Some(node.logging_handle());
    Rosout(())
}

/// Publishing on `/rosout` until dropped ([`rosout`]).
pub struct Rosout(());

impl Drop for Rosout {
    fn drop(&mut self) {
        ROSOUT.lock().unwrap_or_else(|p| p.into_inner()).take();
    }
}

fn to_rosout(level: u8, msg: String, file: &str, line: u32) {
    use ros2_client::rosout::RosoutRaw as _;
    if IN_ROSOUT.with(|f| f.replace(true)) {
        return;
    }
    let guard = ROSOUT.lock().unwrap_or_else(|p| p.into_inner());
    let Some(handle) = guard.as_ref() else {
        IN_ROSOUT.with(|f| f.set(false));
        return;
    };
    if let Some(writer) = handle.rosout_writer().as_ref() {
        let record = ros2_client::log::Log {
            // rclcpp stamps with the node's clock, the system's unless use_sim_time
            stamp: ros2_client::builtin_interfaces::Time::now(),
            level,
            name: handle.base_name().to_string(),
            msg,
            file: file.to_string(),
            function: String::new(),
            line,
        };
        let _ = writer.publish(record); // the log of the log is not logged
    }
    IN_ROSOUT.with(|f| f.set(false));
}

/// The tracing targets of this project's own code (module paths of its crates).
const OWN_TARGETS: [&str; 4] = ["hopswarm", "world_node", "lander_node", "mothership_node"];

/// Warnings and errors of this process's own code on `/rosout` (not the middleware's, which
/// publishing would feed back into).
struct RosoutLayer;

impl<S: tracing::Subscriber> tracing_subscriber::Layer<S> for RosoutLayer {
    fn on_event(&self, event: &tracing::Event<'_>, _: tracing_subscriber::layer::Context<'_, S>) {
        let meta = event.metadata();
        let level = match *meta.level() {
            tracing::Level::ERROR => ros2_client::log::Log::ERROR,
            tracing::Level::WARN => ros2_client::log::Log::WARN,
            _ => return,
        };
        // our own crates' records only: the middleware logs through the `log` crate, whose
        // records arrive with target "log", and publishing feeds back into it
        if !OWN_TARGETS.iter().any(|t| meta.target().starts_with(t)) {
            return;
        }
        struct Message(String);
        impl tracing::field::Visit for Message {
            fn record_debug(&mut self, field: &tracing::field::Field, value: &dyn std::fmt::Debug) {
                if field.name() == "message" {
                    self.0 = format!("{value:?}");
                }
            }
        }
        let mut m = Message(String::new());
        event.record(&mut m);
        to_rosout(level, m.0, meta.file().unwrap_or(""), meta.line().unwrap_or(0));
    }
}

/// A writer for tracing's fmt layer: stderr above the bars.
struct StderrAboveBars;

impl std::io::Write for StderrAboveBars {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        to_stderr(&String::from_utf8_lossy(buf));
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// A writer for tracing's fmt layer: the log file.
struct LogFile;

impl std::io::Write for LogFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        to_log(&String::from_utf8_lossy(buf));
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// Install the process's console (see the module docs), once, first thing in `main`: with
/// `log`, every line, log record and panic also goes to that file (created, or truncated).
/// With `--keystore` among the arguments, DDS Security's refusals are picked out of RustDDS's
/// log ([`crate::security::refusals`]).
pub fn init(log: Option<&Path>) -> Result<(), ConsoleError> {
    use tracing_subscriber::layer::SubscriberExt as _;
    use tracing_subscriber::util::SubscriberInitExt as _;
    use tracing_subscriber::Layer as _;
    let file = match log {
        Some(p) => Some(Mutex::new(
            std::fs::File::create(p)
                .map_err(|source| ConsoleError::LogFile { path: p.display().to_string(), source })?,
        )),
        None => None,
    };
    let terminal = std::io::IsTerminal::is_terminal(&std::io::stderr());
    let state = State { program: program_name(), log: file, multi: terminal.then(indicatif::MultiProgress::new) };
    if STATE.set(state).is_err() {
        return Err(ConsoleError::Subscriber("the console is set up twice".into()));
    }
    // a panic is said in the log file too (the default hook prints it on stderr)
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        default_hook(info);
        to_log(&line(info));
    }));
    let secure = std::env::args().any(|a| a == "--keystore" || a.starts_with("--keystore="));
    let default = if secure { crate::SECURE_LOG_FILTER } else { crate::DEFAULT_LOG_FILTER };
    let filter = || {
        let f = tracing_subscriber::EnvFilter::try_from_env("HOPSWARM_LOG").unwrap_or_else(|_| default.into());
        // progress events are drawn, not logged
        f.add_directive(format!("{PROGRESS_TARGET}=off").parse().expect("a valid directive"))
    };
    let log_level = filter().max_level_hint();
    // Only a secure node has refusals to count: that layer needs RustDDS's info! records.
    let refusals = secure.then(|| {
        crate::security::RefusalLog.with_filter(
            tracing_subscriber::filter::Targets::new()
                .with_target("rustdds::discovery::secure_discovery", tracing::Level::INFO),
        )
    });
    let to_file = STATE
        .get()
        .and_then(|s| s.log.as_ref())
        .map(|_| tracing_subscriber::fmt::layer().with_ansi(false).with_writer(|| LogFile).with_filter(filter()));
    tracing_subscriber::registry()
        .with(
            tracing_subscriber::fmt::layer().with_ansi(terminal).with_writer(|| StderrAboveBars).with_filter(filter()),
        )
        .with(to_file)
        .with(refusals)
        .with(RosoutLayer.with_filter(tracing_subscriber::filter::LevelFilter::WARN))
        .with(
            ProgressLayer::default().with_filter(
                tracing_subscriber::filter::Targets::new().with_target(PROGRESS_TARGET, tracing::Level::INFO),
            ),
        )
        .try_init()
        .map_err(|e| ConsoleError::Subscriber(e.to_string()))?;
    // The progress layer's info-level interest would let every `log` record of RustDDS up to
    // info be built and dispatched (RustDDS logs on its hot paths): the `log` crate keeps the
    // level the filters ask for, info only where the refusals need it.
    let log_max = if secure {
        log::LevelFilter::Info
    } else {
        match log_level.and_then(|l| l.into_level()) {
            None => log::LevelFilter::Off,
            Some(tracing::Level::ERROR) => log::LevelFilter::Error,
            Some(tracing::Level::WARN) => log::LevelFilter::Warn,
            Some(tracing::Level::INFO) => log::LevelFilter::Info,
            Some(tracing::Level::DEBUG) => log::LevelFilter::Debug,
            Some(tracing::Level::TRACE) => log::LevelFilter::Trace,
        }
    };
    log::set_max_level(log_max);
    Ok(())
}

/// How a [`Progress`] without a bar says how far it is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cadence {
    /// A line at each tenth of the total (a node's steps: its log should show them all).
    Tenths,
    /// A line at each tenth once the task has run for a second (a tool's evaluations or
    /// messages: a quick task says nothing but its result).
    LongTenths,
    /// A line when the count changed and 5 s passed since the last one (discovery).
    Every5s,
}

/// Progress of one task towards `total` (see the module docs). It only moves forwards
/// ([`Progress::restart`] starts it again); dropped unfinished, its bar is removed.
pub struct Progress {
    bar: Option<indicatif::ProgressBar>,
    label: String,
    unit: String,
    total: u64,
    cadence: Cadence,
    done: u64,
    message: String,
    last_line: Option<(Instant, u64)>,
    next_tenth: u64,
    started: Instant,
}

impl Progress {
    /// `label` names the task (`discovery`), `unit` what is counted (`landers matched`,
    /// `steps`); `per_sec` adds the rate and the time left to the bar.
    pub fn new(label: &str, unit: &str, total: u64, cadence: Cadence, per_sec: bool) -> Progress {
        let bar = multi().map(|m| {
            let template = if per_sec {
                "{prefix} [{bar:20}] {pos}/{len} {unit}, {rate}, ETA {eta}{wide_msg}"
            } else {
                "{prefix} [{bar:20}] {pos}/{len} {unit}, {elapsed}{wide_msg}"
            };
            let unit_text = unit.to_string();
            let style = indicatif::ProgressStyle::with_template(template)
                .expect("a valid template")
                .with_key("rate", |s: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
                    let _ = write!(w, "{:.0}/s", s.per_sec());
                })
                .with_key("unit", move |_: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
                    let _ = w.write_str(&unit_text);
                })
                .progress_chars("=> ");
            let b = m.add(indicatif::ProgressBar::new(total));
            b.set_style(style);
            b.set_prefix(label.to_string());
            b.enable_steady_tick(Duration::from_millis(200));
            b
        });
        Progress::with_bar(label, unit, total, cadence, bar)
    }

    fn with_bar(
        label: &str,
        unit: &str,
        total: u64,
        cadence: Cadence,
        bar: Option<indicatif::ProgressBar>,
    ) -> Progress {
        Progress {
            bar,
            label: label.to_string(),
            unit: unit.to_string(),
            total,
            cadence,
            done: 0,
            message: String::new(),
            last_line: None,
            next_tenth: (total / 10).max(1),
            started: Instant::now(),
        }
    }

    /// `done` of the total, with `message` (e.g. `, coverage 0.61`) after the unit; a count
    /// below the last one (a report that arrived late from another thread) is ignored.
    pub fn set(&mut self, done: u64, message: impl Display) {
        if done < self.done {
            return;
        }
        self.done = done;
        self.message = message.to_string();
        if let Some(b) = &self.bar {
            b.set_position(done);
            b.set_message(self.message.clone());
        }
        if self.plain_line_due() {
            self.plain_line();
        }
    }

    /// Start counting again from 0 (the next pass of a looped replay).
    pub fn restart(&mut self) {
        self.done = 0;
        self.next_tenth = (self.total / 10).max(1);
        self.started = Instant::now();
        if let Some(b) = &self.bar {
            b.reset();
        }
    }

    fn plain_line_due(&mut self) -> bool {
        match self.cadence {
            Cadence::Tenths | Cadence::LongTenths => {
                let crossed = self.done >= self.next_tenth;
                while self.next_tenth <= self.done {
                    self.next_tenth += (self.total / 10).max(1);
                }
                let long = self.started.elapsed() >= Duration::from_secs(1) || self.last_line.is_some();
                crossed && (self.cadence == Cadence::Tenths || long)
            }
            Cadence::Every5s => match self.last_line {
                None => true,
                Some((t, n)) => n != self.done && t.elapsed() >= Duration::from_secs(5),
            },
        }
    }

    fn plain_line(&mut self) {
        let text = format!("{} {}/{} {}{}", self.label, self.done, self.total, self.unit, self.message);
        if self.bar.is_some() {
            to_log(&line(text)); // stderr shows the bar
        } else {
            say(text);
        }
        self.last_line = Some((Instant::now(), self.done));
    }

    fn clear_bar(&mut self) {
        if let Some(b) = self.bar.take() {
            b.finish_and_clear();
            if let Some(m) = multi() {
                m.remove(&b);
            }
        }
    }

    /// Remove the bar, saying `summary` as a line (if not empty).
    pub fn finish(mut self, summary: impl Display) {
        if self.cadence == Cadence::Every5s && self.last_line.map(|l| l.1) != Some(self.done) {
            self.plain_line();
        }
        self.clear_bar();
        let summary = summary.to_string();
        if !summary.is_empty() {
            say(summary);
        }
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        self.clear_bar();
    }
}

/// Turns progress events into [`Progress`] bars or lines, one per task message.
#[derive(Default)]
struct ProgressLayer {
    tasks: Mutex<Vec<(String, Progress)>>,
}

#[derive(Default)]
struct ProgressEvent {
    done: Option<u64>,
    total: Option<u64>,
    unit: String,
    message: String,
}

impl tracing::field::Visit for ProgressEvent {
    fn record_u64(&mut self, field: &tracing::field::Field, value: u64) {
        match field.name() {
            "done" => self.done = Some(value),
            "total" => self.total = Some(value),
            _ => {}
        }
    }
    fn record_i64(&mut self, field: &tracing::field::Field, value: i64) {
        self.record_u64(field, value.max(0) as u64);
    }
    fn record_str(&mut self, field: &tracing::field::Field, value: &str) {
        if field.name() == "unit" {
            self.unit = value.to_string();
        }
    }
    fn record_debug(&mut self, field: &tracing::field::Field, value: &dyn std::fmt::Debug) {
        if field.name() == "message" {
            self.message = format!("{value:?}");
        }
    }
}

impl<S: tracing::Subscriber> tracing_subscriber::Layer<S> for ProgressLayer {
    fn on_event(&self, event: &tracing::Event<'_>, _: tracing_subscriber::layer::Context<'_, S>) {
        let mut e = ProgressEvent::default();
        event.record(&mut e);
        let (Some(done), Some(total)) = (e.done, e.total) else { return };
        // not re-entrant: an event from inside (none today) is dropped rather than deadlock
        let Ok(mut tasks) = self.tasks.try_lock() else { return };
        let i = match tasks.iter().position(|(m, _)| *m == e.message) {
            Some(i) => i,
            None => {
                tasks.push((e.message.clone(), Progress::new(&e.message, &e.unit, total, Cadence::LongTenths, true)));
                tasks.len() - 1
            }
        };
        tasks[i].1.set(done, "");
        if done >= total {
            let (_, p) = tasks.remove(i);
            p.finish("");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn without_a_terminal_progress_says_a_line_per_tenth() {
        let mut p = Progress::with_bar("x", "steps", 100, Cadence::Tenths, None);
        let mut lines = Vec::new();
        for k in 1..=100 {
            p.done = k;
            if p.plain_line_due() {
                lines.push(k);
            }
        }
        assert_eq!(lines, (1..=10).map(|t| t * 10).collect::<Vec<_>>());
        let mut quick = Progress::with_bar("x", "steps", 100, Cadence::LongTenths, None);
        let said: Vec<u64> = (1..=100)
            .filter(|&k| {
                quick.done = k;
                quick.plain_line_due()
            })
            .collect();
        assert!(said.is_empty(), "a tool's task under a second says nothing: {said:?}");
        let mut q = Progress::with_bar("x", "steps", 7, Cadence::Tenths, None);
        let due: Vec<u64> = (1..=7)
            .filter(|&k| {
                q.done = k;
                q.plain_line_due()
            })
            .collect();
        assert_eq!(due, (1..=7).collect::<Vec<_>>(), "a short task says every step");
    }

    #[test]
    fn a_slow_count_is_said_at_most_every_five_seconds() {
        let mut p = Progress::with_bar("discovery", "landers", 40, Cadence::Every5s, None);
        assert!(p.plain_line_due(), "the first line at once");
        p.last_line = Some((Instant::now(), 0));
        p.done = 10;
        assert!(!p.plain_line_due(), "not within 5 s");
        p.last_line = Some((Instant::now() - Duration::from_secs(6), 0));
        assert!(p.plain_line_due());
        p.last_line = Some((Instant::now() - Duration::from_secs(6), 10));
        assert!(!p.plain_line_due(), "nothing new to say");
    }

    #[test]
    fn progress_only_moves_forwards_until_restarted() {
        let mut p = Progress::with_bar("x", "things", 10, Cadence::LongTenths, None);
        p.set(7, "");
        p.set(5, "late");
        assert_eq!((p.done, p.message.as_str()), (7, ""), "a late report is ignored");
        p.restart();
        p.set(1, "");
        assert_eq!(p.done, 1);
    }
}
