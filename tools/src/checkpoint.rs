//! `hopswarm evolve`'s checkpoint: `checkpoint.json` in the output folder, rewritten (whole,
//! atomically) after every generation of every run, and read back by `--resume DIR`.
//!
//! It holds each run's last population, random stream position and generation statistics
//! ([`RunState`]), and the search's fingerprint: this executable's build, the experiment (base
//! scenario, kills, terrain) and every setting of the protocol. A checkpoint of another search
//! or another executable is refused, since only the same code continues a run bit for bit.

use crate::fail::Failure;
use hopswarm_design::{Design, EvolveConfig, RunState, GENOME_BITS};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The file's name in the output folder.
pub const FILE: &str = "checkpoint.json";

#[derive(serde::Serialize, serde::Deserialize)]
struct File {
    fingerprint: String,
    runs: Vec<Option<RunState>>,
}

/// What identifies a search: this executable's build, the experiment, the protocol's settings
/// and the human design.
#[derive(Clone)]
pub struct Search {
    pub experiment: String,
    pub cfg: EvolveConfig,
    pub human: Design,
}

impl Search {
    /// The fingerprint (hashes this executable the first time: start
    /// [`crate::workers::build_id`] early on another thread to overlap it).
    pub fn fingerprint(&self) -> String {
        let build = crate::workers::build_id().unwrap_or_else(|e| format!("unknown ({e})"));
        format!("build {build}; experiment {}; {:?}; human {:?}", self.experiment, self.cfg, self.human)
    }
}

/// The checkpoint being written into a folder.
pub struct Writer {
    path: PathBuf,
    search: Search,
    fingerprint: std::sync::OnceLock<String>,
    runs: Mutex<Vec<Option<RunState>>>,
    /// The first write's failure (the search goes on; it is said at the end).
    failed: Mutex<Option<String>>,
}

impl Writer {
    /// A checkpoint in `dir` of `search`, starting from `from` (a resumed search's states).
    pub fn new(dir: &Path, search: Search, from: &[Option<RunState>]) -> Writer {
        let mut states = vec![None; search.cfg.runs];
        for (slot, s) in states.iter_mut().zip(from) {
            slot.clone_from(s);
        }
        Writer {
            path: dir.join(FILE),
            search,
            fingerprint: std::sync::OnceLock::new(),
            runs: Mutex::new(states),
            failed: Mutex::new(None),
        }
    }

    /// Run `r` reached `state`: the file is rewritten.
    pub fn save(&self, r: usize, state: &RunState) {
        let fingerprint = self.fingerprint.get_or_init(|| self.search.fingerprint()).clone();
        let mut runs = self.runs.lock().unwrap_or_else(|p| p.into_inner());
        runs[r] = Some(state.clone());
        let file = File { fingerprint, runs: runs.clone() };
        if let Err(e) = write_atomically(&self.path, &file) {
            self.failed.lock().unwrap_or_else(|p| p.into_inner()).get_or_insert(e);
        }
    }

    /// Why the checkpoint could not be written, if it could not.
    pub fn failure(&self) -> Option<String> {
        self.failed.lock().unwrap_or_else(|p| p.into_inner()).clone()
    }
}

fn write_atomically(path: &Path, file: &File) -> Result<(), String> {
    let text = serde_json::to_string(file).map_err(|e| format!("{}: cannot encode: {e}", path.display()))?;
    let tmp = path.with_extension("json.tmp");
    std::fs::write(&tmp, text).map_err(|e| format!("{}: cannot write: {e}", tmp.display()))?;
    std::fs::rename(&tmp, path).map_err(|e| format!("{}: cannot write: {e}", path.display()))
}

/// The run states of the checkpoint in `dir`, which must be of `search`; anything else is bad
/// input naming the file.
pub fn read(dir: &Path, search: &Search) -> Result<Vec<Option<RunState>>, Failure> {
    let fingerprint = search.fingerprint();
    let path = dir.join(FILE);
    let text = std::fs::read_to_string(&path).map_err(|e| {
        Failure::input(format!(
            "--resume {}: cannot read {FILE}: {e} (hopswarm evolve writes it after each generation)",
            dir.display()
        ))
    })?;
    let file: File = serde_json::from_str(&text)
        .map_err(|e| Failure::input(format!("{}: not a hopswarm evolve checkpoint: {e}", path.display())))?;
    if file.fingerprint != fingerprint {
        let field = |s: &str, key: &str| s.split("; ").find(|f| f.starts_with(key)).unwrap_or("").to_string();
        let parts = [
            ("build", "build (executable)"),
            ("experiment", "experiment (scenario, kills, terrain)"),
            ("EvolveConfig", "protocol settings"),
            ("human", "human design"),
        ];
        let differs: Vec<&str> = parts
            .into_iter()
            .filter(|(k, _)| field(&file.fingerprint, k) != field(&fingerprint, k))
            .map(|p| p.1)
            .collect();
        return Err(Failure::input(format!(
            "{}: a checkpoint of another search (different {}); resume with the executable and flags it was made with",
            path.display(),
            differs.join(", ")
        )));
    }
    check(&path, &file.runs, &search.cfg)?;
    Ok(file.runs)
}

/// The states fit the protocol (a file edited by hand, or cut, is refused before NSGA-II
/// meets it).
fn check(path: &Path, runs: &[Option<RunState>], cfg: &EvolveConfig) -> Result<(), Failure> {
    let bad = |r: usize, what: String| Failure::input(format!("{}: run {r}: {what}", path.display()));
    if runs.len() != cfg.runs {
        return Err(Failure::input(format!("{}: {} runs, the search has {}", path.display(), runs.len(), cfg.runs)));
    }
    for (r, s) in runs.iter().enumerate() {
        let Some(s) = s else { continue };
        let p = &s.population;
        if p.members.len() != cfg.population {
            return Err(bad(r, format!("{} members, the population is {}", p.members.len(), cfg.population)));
        }
        if p.generation > cfg.generations || s.history.len() != p.generation + 1 {
            let (g, h) = (p.generation, s.history.len());
            return Err(bad(
                r,
                format!("generation {g} with {h} generations of statistics (allowed: 0..={})", cfg.generations),
            ));
        }
        if let Some(m) = p.members.iter().find(|m| m.genome.len() != GENOME_BITS || m.objectives.len() != 4) {
            return Err(bad(
                r,
                format!(
                    "a member {} with {} objectives (a design has {GENOME_BITS} bits, 4 objectives)",
                    m.genome,
                    m.objectives.len()
                ),
            ));
        }
        if s.rng_word_pos.parse::<u128>().is_err() {
            return Err(bad(r, format!("rng_word_pos {:?} is not a decimal integer", s.rng_word_pos)));
        }
    }
    Ok(())
}
