//! The channel model and the rangefinder.
//!
//! Radio: a beacon reaches every active lander within R_c of the sender (inclusive), judged on
//! the true positions at transmission time; it is delivered in the next tick, receivers' lists
//! sorted by sender id. Later issues add occlusion and loss here.
//!
//! Rangefinder: the nearest point of each obstacle disc and each wall within R_s, as an offset
//! from the lander; obstacles in index order, then walls (-x, +x, -y, +y).

use hopswarm_proto::{Area, Beacon, RangeKind, RangeReading, V2};
use hopswarm_scenario::layout::ObstacleDisc;

/// Route `sent` (sender index, beacon; ascending sender) to `receivers` (ascending), using
/// `positions` at transmission time. Returns one inbox per lander index in `0..n`.
pub(crate) fn route_beacons(
    positions: &[V2],
    sent: &[(usize, Beacon)],
    receivers: &[usize],
    comm_range_m: f64,
    n: usize,
) -> Vec<Vec<Beacon>> {
    let r2 = comm_range_m * comm_range_m;
    let mut inbox = vec![Vec::new(); n];
    for &rx in receivers {
        let p = positions[rx];
        for &(tx, beacon) in sent {
            if tx == rx {
                continue;
            }
            let q = positions[tx];
            let d2 = (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]);
            if d2 <= r2 {
                inbox[rx].push(beacon);
            }
        }
    }
    inbox
}

/// Rangefinder returns for a lander at `p`.
pub(crate) fn rangefinder(p: V2, range_m: f64, obstacles: &[ObstacleDisc], area: &Area) -> Vec<RangeReading> {
    let mut out = Vec::new();
    for o in obstacles {
        let d = [o.center_m[0] - p[0], o.center_m[1] - p[1]];
        let r = (d[0] * d[0] + d[1] * d[1]).sqrt();
        let gap = r - o.radius_m;
        if gap <= range_m && r > 1e-12 {
            let s = gap.max(1e-6) / r;
            out.push(RangeReading { kind: RangeKind::Obstacle, offset_m: [d[0] * s, d[1] * s] });
        }
    }
    let walls = [
        (p[0] - area.min_m[0], [-1.0, 0.0]),
        (area.max_m[0] - p[0], [1.0, 0.0]),
        (p[1] - area.min_m[1], [0.0, -1.0]),
        (area.max_m[1] - p[1], [0.0, 1.0]),
    ];
    for (gap, dir) in walls {
        if gap <= range_m {
            let g = gap.max(1e-6);
            out.push(RangeReading { kind: RangeKind::Wall, offset_m: [dir[0] * g, dir[1] * g] });
        }
    }
    out
}
