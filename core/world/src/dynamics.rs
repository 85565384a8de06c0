//! Planar dynamics: eq (12), `m r'' + mu r' = F`, integrated exactly over a step with the
//! force held constant, then contacts with walls, obstacles and other landers resolved so that
//! nothing interpenetrates.

use hopswarm_proto::{Area, V2};
use hopswarm_scenario::layout::ObstacleDisc;

/// A lander's planar body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Body {
    pub position_m: V2,
    pub velocity_m_s: V2,
    /// Direction of travel (kept when at rest), rad.
    pub heading_rad: f64,
}

impl Body {
    pub fn at_rest(position_m: V2) -> Body {
        Body { position_m, velocity_m_s: [0.0, 0.0], heading_rad: 0.0 }
    }
}

/// Advance `b` by `dt_s` under a constant force `f_n`: the exact solution of eq (12),
/// `v(t) = F/mu + (v0 - F/mu) e^{-t mu/m}`, `x(t) = x0 + F/mu t + (v0 - F/mu)(m/mu)(1 - e^{-t mu/m})`.
/// Stable for any step length (unlike explicit Euler for stiff damping).
pub fn integrate_planar(b: &mut Body, f_n: V2, mass_kg: f64, damping: f64, dt_s: f64) {
    let tau = mass_kg / damping;
    let decay = (-dt_s / tau).exp();
    let mut moved = false;
    for k in 0..2 {
        let v_inf = f_n[k] / damping;
        let v0 = b.velocity_m_s[k];
        b.position_m[k] += v_inf * dt_s + (v0 - v_inf) * tau * (1.0 - decay);
        b.velocity_m_s[k] = v_inf + (v0 - v_inf) * decay;
        moved |= b.velocity_m_s[k].abs() > 1e-9;
    }
    if moved {
        b.heading_rad = b.velocity_m_s[1].atan2(b.velocity_m_s[0]);
    }
}

/// Push bodies out of each other, out of obstacles and back inside the walls, removing the
/// velocity component into whatever they touched. Pairs are processed in id order, so the
/// result is deterministic.
pub fn resolve_contacts(bodies: &mut [Body], obstacles: &[ObstacleDisc], area: &Area, radius_m: f64) {
    let n = bodies.len();
    let min_gap = 2.0 * radius_m;
    if min_gap > 0.0 {
        for i in 0..n {
            for j in (i + 1)..n {
                let d = [
                    bodies[j].position_m[0] - bodies[i].position_m[0],
                    bodies[j].position_m[1] - bodies[i].position_m[1],
                ];
                let r = (d[0] * d[0] + d[1] * d[1]).sqrt();
                if r >= min_gap {
                    continue;
                }
                let u = if r > 1e-12 { [d[0] / r, d[1] / r] } else { [1.0, 0.0] };
                let push = 0.5 * (min_gap - r);
                for k in 0..2 {
                    bodies[i].position_m[k] -= push * u[k];
                    bodies[j].position_m[k] += push * u[k];
                }
                // equalise the normal velocity components (a perfectly inelastic contact)
                let vi = bodies[i].velocity_m_s[0] * u[0] + bodies[i].velocity_m_s[1] * u[1];
                let vj = bodies[j].velocity_m_s[0] * u[0] + bodies[j].velocity_m_s[1] * u[1];
                if vi > vj {
                    let mean = 0.5 * (vi + vj);
                    for k in 0..2 {
                        bodies[i].velocity_m_s[k] += (mean - vi) * u[k];
                        bodies[j].velocity_m_s[k] += (mean - vj) * u[k];
                    }
                }
            }
        }
    }
    for b in bodies.iter_mut() {
        for o in obstacles {
            let d = [b.position_m[0] - o.center_m[0], b.position_m[1] - o.center_m[1]];
            let r = (d[0] * d[0] + d[1] * d[1]).sqrt();
            let reach = o.radius_m + radius_m;
            if r >= reach {
                continue;
            }
            let u = if r > 1e-12 { [d[0] / r, d[1] / r] } else { [1.0, 0.0] };
            b.position_m = [o.center_m[0] + reach * u[0], o.center_m[1] + reach * u[1]];
            let vn = b.velocity_m_s[0] * u[0] + b.velocity_m_s[1] * u[1];
            if vn < 0.0 {
                b.velocity_m_s[0] -= vn * u[0];
                b.velocity_m_s[1] -= vn * u[1];
            }
        }
        for k in 0..2 {
            let lo = area.min_m[k] + radius_m;
            let hi = area.max_m[k] - radius_m;
            if b.position_m[k] < lo {
                b.position_m[k] = lo;
                b.velocity_m_s[k] = b.velocity_m_s[k].max(0.0);
            } else if b.position_m[k] > hi {
                b.position_m[k] = hi;
                b.velocity_m_s[k] = b.velocity_m_s[k].min(0.0);
            }
        }
    }
}
