//! A disk cache for [`FastField`]: build it once per mesh, density, gravitational constant and
//! parameters, then load it in milliseconds.
//!
//! - Key: [`FastFieldKey`] (mesh content hash, density, G, [`FastFieldParams`]); the file is
//!   `<dir>/fastfield-v<format>-<digest>.bin` with `digest` = [`FastFieldKey::digest`], and its
//!   header is checked against the key again on load (a digest collision cannot load the wrong
//!   field).
//! - Directory: the one passed in, else `$HOPSWARM_CACHE_DIR`, else `$XDG_CACHE_HOME/hopswarm`,
//!   else `$HOME/.cache/hopswarm`. Without any of them the field is built and not cached.
//! - Writes are atomic: a temporary file in the same directory, flushed to disk, then renamed
//!   over the final name, so a reader never sees a half-written file and concurrent builders
//!   leave one complete file.
//! - A file that cannot be read, is corrupt, or is stale (another format version or key in its
//!   header) is rebuilt and replaced, with a `tracing::warn!`. A failed write is also a warning:
//!   the built field is returned anyway. Building logs `tracing::info!` with its duration.

use std::ffi::OsString;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The tracing target of progress events: `tracing::info!(target: PROGRESS_TARGET, done, total,
/// unit = "things", "task")`; `hopswarm_ros::console` draws them as progress bars or lines.
pub const PROGRESS_TARGET: &str = "hopswarm_progress";

use hopswarm_asteroid::{
    AsteroidError, FastField, FastFieldKey, FastFieldParams, Mesh, Polyhedron, FAST_FIELD_FORMAT_VERSION,
};

/// Why no field could be had.
#[derive(Debug, thiserror::Error)]
pub enum CacheError {
    /// Building the field failed (bad parameters, or a polyhedron and mesh that do not match).
    #[error("building the fast gravity field: {0}")]
    Build(#[from] AsteroidError),
}

/// How [`load_or_build_with_outcome`] got its field.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum CacheOutcome {
    /// Read from this file.
    Loaded(PathBuf),
    /// Built (no file yet) and written to this file.
    Built(PathBuf),
    /// Built because the file was unreadable, corrupt or stale, and written over it.
    Rebuilt(PathBuf),
    /// Built and not cached: no cache directory, or the write failed (see the warning).
    NotCached,
}

/// The default cache directory from the environment (see the crate docs), or `None`.
pub fn default_dir() -> Option<PathBuf> {
    dir_from(std::env::var_os("HOPSWARM_CACHE_DIR"), std::env::var_os("XDG_CACHE_HOME"), std::env::var_os("HOME"))
}

/// [`default_dir`] from given values of `HOPSWARM_CACHE_DIR`, `XDG_CACHE_HOME` and `HOME` (empty
/// values count as unset).
pub fn dir_from(hopswarm: Option<OsString>, xdg: Option<OsString>, home: Option<OsString>) -> Option<PathBuf> {
    let set = |v: Option<OsString>| v.filter(|s| !s.is_empty()).map(PathBuf::from);
    set(hopswarm)
        .or_else(|| set(xdg).map(|x| x.join("hopswarm")))
        .or_else(|| set(home).map(|h| h.join(".cache").join("hopswarm")))
}

/// The cache file for `key` in `dir`.
pub fn cache_path(dir: &Path, key: &FastFieldKey) -> PathBuf {
    dir.join(format!("fastfield-v{FAST_FIELD_FORMAT_VERSION}-{:016x}.bin", key.digest()))
}

/// The fast field of `poly` (built from `mesh`) with `params`, from the cache in `dir` (or the
/// default directory) when a valid file is there, else built and cached.
pub fn load_or_build(
    poly: &Polyhedron,
    mesh: &Mesh,
    params: &FastFieldParams,
    dir: Option<&Path>,
) -> Result<FastField, CacheError> {
    load_or_build_with_outcome(poly, mesh, params, dir).map(|(field, _)| field)
}

/// [`load_or_build`], also saying where the field came from.
pub fn load_or_build_with_outcome(
    poly: &Polyhedron,
    mesh: &Mesh,
    params: &FastFieldParams,
    dir: Option<&Path>,
) -> Result<(FastField, CacheOutcome), CacheError> {
    if poly.mesh_hash() != mesh.content_hash() {
        return Err(AsteroidError::MeshMismatch { expected: poly.mesh_hash(), found: mesh.content_hash() }.into());
    }
    let key = FastFieldKey::new(poly, params);
    let Some(dir) = dir.map(Path::to_path_buf).or_else(default_dir) else {
        tracing::warn!("no cache directory (HOPSWARM_CACHE_DIR, XDG_CACHE_HOME and HOME are unset): the fast gravity field is not cached");
        return Ok((build(poly, mesh, params, None)?, CacheOutcome::NotCached));
    };
    let path = cache_path(&dir, &key);
    let mut stale = false;
    match std::fs::read(&path) {
        Ok(bytes) => match FastField::from_bytes(&bytes, &key) {
            Ok(field) => {
                tracing::debug!(path = %path.display(), bytes = bytes.len(), "fast gravity field loaded from the cache");
                return Ok((field, CacheOutcome::Loaded(path)));
            }
            Err(e) => {
                tracing::warn!(path = %path.display(), "cached fast gravity field is unusable ({e}); rebuilding it");
                stale = true;
            }
        },
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        Err(e) => {
            tracing::warn!(path = %path.display(), "cannot read the cached fast gravity field ({e}); rebuilding it");
            stale = true;
        }
    }
    let field = build(poly, mesh, params, Some(&path))?;
    match write_atomic(&path, &field.to_bytes()) {
        Ok(()) => Ok((field, if stale { CacheOutcome::Rebuilt(path) } else { CacheOutcome::Built(path) })),
        Err(e) => {
            tracing::warn!(path = %path.display(), "cannot write the fast gravity field cache ({e}); continuing without it");
            Ok((field, CacheOutcome::NotCached))
        }
    }
}

fn build(
    poly: &Polyhedron,
    mesh: &Mesh,
    params: &FastFieldParams,
    path: Option<&Path>,
) -> Result<FastField, CacheError> {
    let start = Instant::now();
    // progress events for whoever draws them (hopswarm_ros::console): the build takes 10-30 s
    let report = |done: u64, total: u64| {
        tracing::info!(target: PROGRESS_TARGET, done, total, unit = "exact samples", "building the fast gravity field");
    };
    let field = FastField::build_with_progress(poly, mesh, params, &report)?;
    let stats = field.stats();
    tracing::info!(
        seconds = start.elapsed().as_secs_f64(),
        cells = stats.cells,
        nodes = stats.nodes,
        cache = %path.map_or("none".to_string(), |p| p.display().to_string()),
        "built the fast gravity field in {:.1} s",
        start.elapsed().as_secs_f64()
    );
    Ok(field)
}

/// Writes `bytes` to a temporary file beside `path`, flushes it to disk and renames it to `path`.
fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = path.parent().unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir)?;
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("fastfield");
    let nanos = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.subsec_nanos());
    let tmp = dir.join(format!(".{name}.{}.{nanos}.tmp", std::process::id()));
    let result = (|| {
        let mut file = std::fs::File::create(&tmp)?;
        file.write_all(bytes)?;
        file.sync_all()?;
        drop(file);
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}
