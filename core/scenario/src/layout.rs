//! The seeded layout of a run: obstacle discs and the landers' initial positions.
//!
//! Obstacles: `count` discs, radius uniform in [radius_min, radius_max], centre uniform in the
//! area (drawn from the `Obstacles` stream). Landers: uniform in the deploy square or annulus (the `Deploy`
//! stream), rejected when closer than `lander_radius + 0.05 m` to an obstacle's edge or closer
//! than `min_separation_m` to an earlier lander; or at the deploy's points (which must pass the
//! same tests).

use crate::seeds::{stream, Purpose};
use crate::{DeployShape, Scenario, ScenarioError};
use rand::Rng;

/// An obstacle: a disc in the map frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObstacleDisc {
    pub center_m: [f64; 2],
    pub radius_m: f64,
}

/// Everything seeded about a run's starting state.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    pub obstacles: Vec<ObstacleDisc>,
    /// Initial position of lander i at index i.
    pub positions_m: Vec<[f64; 2]>,
}

/// Attempts per lander before deployment is declared impossible.
const MAX_TRIES: usize = 10_000;

impl Layout {
    /// Build the layout for `s`; `file` names the scenario in errors.
    pub fn generate(s: &Scenario, file: &str) -> Result<Layout, ScenarioError> {
        let mut rng = stream(s.seed, Purpose::Obstacles, 0);
        let (amin, amax) = (s.area.min_m, s.area.max_m);
        let o = &s.obstacles;
        let obstacles: Vec<ObstacleDisc> = (0..o.count)
            .map(|_| {
                let radius_m = if o.radius_max_m > o.radius_min_m {
                    rng.random_range(o.radius_min_m..o.radius_max_m)
                } else {
                    o.radius_min_m
                };
                let center_m = [rng.random_range(amin[0]..amax[0]), rng.random_range(amin[1]..amax[1])];
                ObstacleDisc { center_m, radius_m }
            })
            .collect();

        let mut rng = stream(s.seed, Purpose::Deploy, 0);
        let (dmin, dmax) = (s.deploy.min_m, s.deploy.max_m);
        let clearance = s.dynamics.lander_radius_m + 0.05;
        let sep2 = s.deploy.min_separation_m * s.deploy.min_separation_m;
        let mut positions_m: Vec<[f64; 2]> = Vec::with_capacity(s.landers.into());
        for id in 0..s.landers {
            let mut placed = false;
            let tries = if s.deploy.shape == DeployShape::Points { 1 } else { MAX_TRIES };
            for _ in 0..tries {
                let p = match s.deploy.shape {
                    DeployShape::Square => [uniform(&mut rng, dmin[0], dmax[0]), uniform(&mut rng, dmin[1], dmax[1])],
                    DeployShape::Points => s.deploy.points_m[usize::from(id)],
                    DeployShape::Annulus => {
                        // uniform in area: r^2 uniform between the radii squared
                        let (r0, r1) = (s.deploy.radius_min_m, s.deploy.radius_max_m);
                        let r = uniform(&mut rng, r0 * r0, r1 * r1).sqrt();
                        let t = uniform(&mut rng, 0.0, std::f64::consts::TAU);
                        [s.deploy.center_m[0] + r * t.cos(), s.deploy.center_m[1] + r * t.sin()]
                    }
                };
                let clear_of_obstacles = obstacles.iter().all(|ob| {
                    let d = ((p[0] - ob.center_m[0]).powi(2) + (p[1] - ob.center_m[1]).powi(2)).sqrt();
                    d > ob.radius_m + clearance
                });
                let clear_of_landers =
                    positions_m.iter().all(|q| (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) >= sep2);
                if clear_of_obstacles && clear_of_landers {
                    positions_m.push(p);
                    placed = true;
                    break;
                }
            }
            if !placed {
                let region = match s.deploy.shape {
                    DeployShape::Square => format!("square {dmin:?}..{dmax:?}"),
                    DeployShape::Annulus => format!(
                        "annulus {}..{} m around {:?}",
                        s.deploy.radius_min_m, s.deploy.radius_max_m, s.deploy.center_m
                    ),
                    DeployShape::Points => {
                        let message = format!(
                            "cannot deploy lander {id} of {} at deploy.points_m[{id}] = {:?}: closer than \
                             deploy.min_separation_m = {} to an earlier lander, or not clear of an obstacle",
                            s.landers,
                            s.deploy.points_m[usize::from(id)],
                            s.deploy.min_separation_m
                        );
                        return Err(ScenarioError::Layout { file: file.to_string(), message });
                    }
                };
                let message = format!(
                    "cannot deploy lander {id} of {}: the deploy {} has no room at \
                     deploy.min_separation_m = {} clear of obstacles (enlarge the region or lower the separation)",
                    s.landers, region, s.deploy.min_separation_m
                );
                return Err(ScenarioError::Layout { file: file.to_string(), message });
            }
        }
        Ok(Layout { obstacles, positions_m })
    }
}

fn uniform(rng: &mut impl Rng, lo: f64, hi: f64) -> f64 {
    if hi > lo {
        rng.random_range(lo..hi)
    } else {
        lo
    }
}
