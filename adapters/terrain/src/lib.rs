//! Loading a rigid-body scenario's terrain: the I/O around [`hopswarm_world::build_terrain`].
//!
//! - `castalia`: reads `terrain.shape_file` (relative paths are relative to the scenario
//!   file's folder) and parses it in `terrain.shape_units`; a missing or broken file fails
//!   with one line naming the file and where the model comes from.
//! - `two_lobed` is built in; `flat` needs nothing.
//! - With `terrain.fast_gravity` the mesh terrains use the fast field, read from the disk cache
//!   (built and written on first use: see `hopswarm-fieldcache` for where the cache lives).
//!
//! Every process of a run (world node, in-process twin, tools) loads the terrain through here,
//! so they all integrate the same field, bit for bit.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::{anyhow, Context as _};
use hopswarm_asteroid::{FastFieldParams, GravityField, Mesh, Polyhedron};
use hopswarm_onboard::BodyModel;
use hopswarm_scenario::layout::Layout;
use hopswarm_scenario::{Model, Scenario, TerrainKind};
use hopswarm_terrain::{load_castalia_text, two_lobed_mesh, CASTALIA_SOURCE};
use hopswarm_world::RigidSetup;

/// Where `terrain.shape_file` points for a scenario read from `scenario_path`.
pub fn shape_path(s: &Scenario, scenario_path: &Path) -> PathBuf {
    let p = Path::new(&s.terrain.shape_file);
    if p.is_absolute() {
        return p.to_path_buf();
    }
    scenario_path.parent().unwrap_or(Path::new(".")).join(p)
}

/// `s` (read from `scenario_path`) with its shape file named by absolute path, for a copy written
/// elsewhere (a run folder, a search's `best.toml`); unchanged without a shape file.
pub fn with_absolute_shape(mut s: Scenario, scenario_path: &Path) -> Scenario {
    if !s.terrain.shape_file.is_empty() {
        let p = shape_path(&s, scenario_path);
        let abs = std::fs::canonicalize(&p).or_else(|_| std::path::absolute(&p)).unwrap_or(p);
        s.terrain.shape_file = abs.display().to_string();
    }
    s
}

/// The mesh of a mesh terrain (`None` for `flat`).
pub fn load_mesh(s: &Scenario, scenario_path: &Path) -> anyhow::Result<Option<Mesh>> {
    match s.terrain.kind {
        TerrainKind::Flat => Ok(None),
        TerrainKind::TwoLobed => Ok(Some(two_lobed_mesh())),
        TerrainKind::Castalia => {
            let path = shape_path(s, scenario_path);
            let text = std::fs::read_to_string(&path).map_err(|e| {
                anyhow!(
                    "{}: key `terrain.shape_file`: cannot read {} ({e}); the Castalia model is {CASTALIA_SOURCE}",
                    scenario_path.display(),
                    path.display()
                )
            })?;
            let per_unit = if s.terrain.shape_units == "km" { 1000.0 } else { 1.0 };
            let mesh = load_castalia_text(&text, per_unit).map_err(|e| anyhow!("{}: {e}", path.display()))?;
            Ok(Some(mesh))
        }
    }
}

/// A rigid-body lander's onboard model of the body of `s` (read from `scenario_path`: the shape
/// file, as the world reads it), `None` for the planar model and for hops aimed in the uniform
/// field (`control.hop_aim = "uniform"`), which need none.
pub fn load_body_model(s: &Scenario, scenario_path: &Path) -> anyhow::Result<Option<Arc<BodyModel>>> {
    if s.dynamics.model == Model::Planar || s.control.hop_aim == hopswarm_scenario::HopAim::Uniform {
        return Ok(None);
    }
    let mesh = load_mesh(s, scenario_path)?;
    let model = BodyModel::new(s, mesh.as_ref())
        .ok_or_else(|| anyhow!("{}: the onboard model of the terrain cannot be built", scenario_path.display()))?;
    Ok(Some(Arc::new(model)))
}

/// What a rigid-body terrain is built from, loaded once: the mesh and its gravity field. Many
/// scenarios that share the terrain (an optimiser's evaluations) build their worlds from it.
#[derive(Clone)]
pub struct TerrainSource {
    mesh: Option<Mesh>,
    field: Option<Arc<dyn GravityField>>,
}

impl TerrainSource {
    /// Load the mesh of `s` (read from `scenario_path`) and, with `terrain.fast_gravity`, its
    /// fast field from the cache (built and cached on first use).
    pub fn load(s: &Scenario, scenario_path: &Path) -> anyhow::Result<TerrainSource> {
        let file = scenario_path.display().to_string();
        let mesh = load_mesh(s, scenario_path)?;
        let field: Option<Arc<dyn GravityField>> = match (&mesh, s.terrain.fast_gravity) {
            (Some(mesh), true) => {
                let poly = Polyhedron::with_codata_g(mesh, s.terrain.density_kg_m3)
                    .with_context(|| format!("{file}: terrain gravity"))?;
                let (field, outcome) =
                    hopswarm_fieldcache::load_or_build_with_outcome(&poly, mesh, &FastFieldParams::default(), None)
                        .with_context(|| format!("{file}: fast gravity field"))?;
                tracing::debug!(?outcome, "fast gravity field");
                Some(Arc::new(field))
            }
            _ => None,
        };
        Ok(TerrainSource { mesh, field })
    }

    /// [`Mesh::content_hash`] of the mesh (`None` without one): what a scenario's TOML alone
    /// does not pin down (the shape file it names may differ between hosts).
    pub fn mesh_hash(&self) -> Option<u64> {
        self.mesh.as_ref().map(Mesh::content_hash)
    }

    /// The terrain and site frame of `s` (its own seeded boulders) on this source.
    pub fn setup(&self, s: &Scenario, file: &str) -> Result<RigidSetup, hopswarm_scenario::ScenarioError> {
        let layout = Layout::generate(s, file)?;
        hopswarm_world::build_terrain(s, file, &layout.obstacles, self.mesh.clone(), self.field.clone())
    }

    /// The world of `s` on this source, whatever its model.
    pub fn world(&self, s: &Scenario, file: &str) -> Result<hopswarm_world::World, hopswarm_scenario::ScenarioError> {
        match s.dynamics.model {
            Model::Planar => hopswarm_world::World::new(s, file),
            Model::RigidBody => hopswarm_world::World::with_terrain(s, file, self.setup(s, file)?),
        }
    }
}

/// The terrain and site frame of rigid-body scenario `s`, read from `scenario_path`.
pub fn load_setup(s: &Scenario, scenario_path: &Path) -> anyhow::Result<RigidSetup> {
    let file = scenario_path.display().to_string();
    let setup = TerrainSource::load(s, scenario_path)?.setup(s, &file)?;
    tracing::info!(terrain = %setup.description, "terrain loaded");
    Ok(setup)
}

/// The world of scenario `s` read from `scenario_path`, whatever its model.
pub fn load_world(s: &Scenario, scenario_path: &Path) -> anyhow::Result<hopswarm_world::World> {
    let file = scenario_path.display().to_string();
    Ok(match s.dynamics.model {
        Model::Planar => hopswarm_world::World::new(s, &file)?,
        Model::RigidBody => hopswarm_world::World::with_terrain(s, &file, load_setup(s, scenario_path)?)?,
    })
}
