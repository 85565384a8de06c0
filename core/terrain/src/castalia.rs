//! Asteroid 4769 Castalia: where its shape model comes from, and its physical constants.
//!
//! This crate does no I/O: callers read the OBJ file (a scenario key names the path) and hand
//! the text to [`load_castalia_text`]; when the file is missing they put [`CASTALIA_SOURCE`] in
//! their error so the user knows where to get it.

use hopswarm_asteroid::{parse_obj, Mesh};

use crate::TerrainError;

/// Where the Castalia model comes from (for "file not found" messages), from
/// `data/castalia/README.md` and the PDS3 label `4769castalia.lbl` beside it.
/// Written as a noun phrase, so it reads after "the Castalia model is ".
pub const CASTALIA_SOURCE: &str =
    "the Hudson & Ostro (1994) radar shape model of 4769 Castalia (Science 263, 940-943) \
     from the NASA PDS Small Bodies Node, data set EAR-A-5-DDR-RADARSHAPE-MODELS-V2.0, product \
     RSHAPES-4769CASTALIA-200405 (4769CASTALIA.TAB: 2048 vertices, 4092 faces, km), expected as Wavefront OBJ at \
     data/castalia/castalia.obj relative to the repository root (see data/castalia/README.md)";

/// Castalia's rotation period, s: 4.07 h (Hudson & Ostro 1994, Science 263, 940-943).
pub const CASTALIA_SPIN_PERIOD_S: f64 = 4.07 * 3600.0;

/// Castalia's bulk density assumed by the paper, kg/m^3 (2.1 g/cm^3, Kalita et al. 2017, Sec. 3).
pub const CASTALIA_DENSITY_KG_M3: f64 = 2100.0;

/// Parses Castalia's OBJ text with `metres_per_unit` metres per file unit (1000 for the PDS
/// model in km) and validates it; the same as [`parse_obj`], with the crate's error type.
pub fn load_castalia_text(obj_text: &str, metres_per_unit: f64) -> Result<Mesh, TerrainError> {
    Ok(parse_obj(obj_text, metres_per_unit)?)
}
