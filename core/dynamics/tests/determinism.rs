//! Determinism as a contract (STYLE.md habit 3): the same inputs give the same bits, and a state
//! snapshot restored and continued gives the same bits as the uninterrupted run. The scenario
//! exercises every path: placement and sleep, a wheel spin-up and brake hop, thrust, tumbling
//! flight, bounces with hull contact and sliding, settling.

mod common;

use common::flat;
use hopswarm_dynamics::{rest_on, step, Actuation, LanderParams, LanderState, StepReport};
use nalgebra::Point3;

fn actuation(k: u32) -> Actuation {
    let mut a = Actuation::IDLE;
    match k {
        0..=3000 => a.wheel_torque_nm[1] = 4e-5,
        3001..=4000 => a.brake[1] = true,
        4001..=4100 => {
            a.thruster_on = true;
            a.wheel_torque_nm = [2e-3, -1e-3, 5e-3];
        }
        _ => {}
    }
    a
}

fn run(s: &mut LanderState, params: &LanderParams, from: u32, to: u32) -> Vec<StepReport> {
    let terrain = flat(1e-3);
    (from..to).map(|k| step(s, params, &actuation(k), &terrain, 0.01, 10)).collect()
}

fn bits(s: &LanderState) -> String {
    format!("{s:?}")
}

#[test]
fn same_inputs_same_bits_and_snapshots_continue_identically() {
    let params = LanderParams::default();
    let terrain = flat(1e-3);
    let start = rest_on(&terrain, &Point3::new(0.5, -0.25, 1.0), 0.3, &params).unwrap();
    let (mut a, mut b) = (start, start);
    let ra = run(&mut a, &params, 0, 20_000);
    let rb = run(&mut b, &params, 0, 20_000);
    assert_eq!(bits(&a), bits(&b));
    assert_eq!(format!("{ra:?}"), format!("{rb:?}"));
    // It did move: hopped, flew and came back to rest.
    assert!((a.pos_m - start.pos_m).norm() > 0.1, "{:?}", a.pos_m);
    assert!(ra.iter().any(|r| r.hull_touching || r.contacts_sliding > 0));
    // Snapshot at step 3500 (mid-brake), restore, continue.
    let mut c = start;
    run(&mut c, &params, 0, 3500);
    let mut restored = c;
    let rc = run(&mut restored, &params, 3500, 20_000);
    assert_eq!(bits(&restored), bits(&a));
    assert_eq!(format!("{rc:?}"), format!("{:?}", &ra[3500..]));
}
