//! What can go wrong while the world integrates a step (bad input is refused when the world
//! is built, as a [`hopswarm_scenario::ScenarioError`]).

/// A step the world could not integrate; the world is not to be stepped further.
#[derive(Debug, PartialEq, thiserror::Error)]
pub enum WorldError {
    /// The ejecta tracers could not be advanced through the step (a lander's state is not
    /// finite, or the step's end is before the cloud's time).
    #[error("step {step}: the impact's ejecta: {source}")]
    Ejecta {
        step: u64,
        #[source]
        source: hopswarm_impact::ImpactError,
    },
}

/// Why a lander's state could not be set ([`crate::World::set_lander_state`]); nothing changed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SetStateError {
    #[error("no lander {0} in this run")]
    NoSuchLander(u16),
    #[error("lander {id} is lost (since step {since}): the world no longer moves it")]
    Lost { id: u16, since: u64 },
    #[error("a value is not finite")]
    NotFinite,
    #[error("the orientation is not a unit quaternion (norm {norm})")]
    NotUnit { norm: f64 },
    #[error("a contact point would be {depth_m:.3} m inside the terrain (at most 0.01 m)")]
    InsideTerrain { depth_m: f64 },
    #[error("the lander would overlap obstacle {index} (centre ({x}, {y}) m, radius {radius_m} m)")]
    InObstacle { index: usize, x: f64, y: f64, radius_m: f64 },
    #[error("the lander would overlap lander {other}")]
    OnLander { other: u16 },
    #[error("the lander would not be inside the area ({min:?} to {max:?} m, less its radius {radius_m} m)")]
    OutsideArea { min: [f64; 2], max: [f64; 2], radius_m: f64 },
    #[error("the planar model has {0}")]
    Planar(&'static str),
    #[error("the planar model has {0}")]
    PlanarMotion(&'static str),
}

impl SetStateError {
    /// Whether the pose itself is at fault (simulation_interfaces' `INVALID_POSE`).
    pub fn is_invalid_pose(&self) -> bool {
        matches!(
            self,
            SetStateError::NotFinite
                | SetStateError::NotUnit { .. }
                | SetStateError::InsideTerrain { .. }
                | SetStateError::InObstacle { .. }
                | SetStateError::OnLander { .. }
                | SetStateError::OutsideArea { .. }
                | SetStateError::Planar(_)
        )
    }
}
