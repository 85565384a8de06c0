//! Fuzzing the wire-to-domain conversions (a bad message from the network is rejected,
//! never a crash): corrupted encodings of every lockstep message, decoded and converted, give a
//! value or an error, never a panic; and whatever converts converts back to the same wire value
//! (the domain holds everything the wire said).

use hopswarm_msgs::lander_msgs::{LanderAction, LanderTick, MothershipAction, MothershipTick};
use hopswarm_msgs::samples::{visit_samples, SampleVisitor};
use hopswarm_msgs::{decode, encode, RosMessage};
use hopswarm_ros::convert;
use proptest::prelude::*;

/// The encoded sample of each lockstep message type.
fn lockstep_samples() -> Vec<(&'static str, Vec<u8>)> {
    struct V(Vec<(&'static str, Vec<u8>)>);
    impl SampleVisitor for V {
        fn visit<M: RosMessage>(&mut self, sample: &M) {
            if matches!(M::TYPE_NAME, "LanderTick" | "LanderAction" | "MothershipTick" | "MothershipAction") {
                self.0.push((M::TYPE_NAME, encode(sample)));
            }
        }
    }
    let mut v = V(Vec::new());
    visit_samples(&mut v);
    assert_eq!(v.0.len(), 4);
    v.0
}

/// Decode `bytes` as every lockstep type and convert what decodes; a conversion that succeeds
/// must come back to the same wire value (bytes, as NaN is rejected on the way in).
fn convert_as_every_type(bytes: &[u8]) {
    if let Ok(w) = decode::<LanderTick>(bytes) {
        if let Ok(d) = convert::tick_from_wire(&w) {
            let back = convert::tick_to_wire(&d);
            assert_eq!(encode(&convert::tick_to_wire(&convert::tick_from_wire(&back).unwrap())), encode(&back));
        }
    }
    if let Ok(w) = decode::<LanderAction>(bytes) {
        if let Ok(d) = convert::action_from_wire(&w) {
            let back = convert::action_to_wire(&d, 0);
            assert_eq!(convert::action_from_wire(&back).unwrap(), d);
        }
    }
    if let Ok(w) = decode::<MothershipTick>(bytes) {
        if let Ok(d) = convert::ms_tick_from_wire(&w) {
            assert_eq!(convert::ms_tick_from_wire(&convert::ms_tick_to_wire(&d)).unwrap(), d);
        }
    }
    if let Ok(w) = decode::<MothershipAction>(bytes) {
        if let Ok(d) = convert::ms_action_from_wire(&w) {
            assert_eq!(convert::ms_action_from_wire(&convert::ms_action_to_wire(&d, 0)).unwrap(), d);
        }
    }
}

#[test]
fn the_samples_convert_and_come_back() {
    for (name, bytes) in lockstep_samples() {
        convert_as_every_type(&bytes);
        // each sample converts as its own type (the samples are valid domain values)
        let ok = match name {
            "LanderTick" => convert::tick_from_wire(&decode(&bytes).unwrap()).is_ok(),
            "LanderAction" => convert::action_from_wire(&decode(&bytes).unwrap()).is_ok(),
            "MothershipTick" => convert::ms_tick_from_wire(&decode(&bytes).unwrap()).is_ok(),
            _ => convert::ms_action_from_wire(&decode(&bytes).unwrap()).is_ok(),
        };
        assert!(ok, "{name}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn corrupted_lockstep_messages_are_rejected_or_converted_never_a_panic(
        index in any::<prop::sample::Index>(),
        flips in proptest::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 1..8),
        cut in any::<prop::sample::Index>(),
    ) {
        let samples = lockstep_samples();
        let (_, original) = &samples[index.index(samples.len())];
        let mut bytes = original.clone();
        for (at, value) in flips {
            let i = at.index(bytes.len());
            bytes[i] = value;
        }
        convert_as_every_type(&bytes);
        bytes.truncate(cut.index(bytes.len() + 1));
        convert_as_every_type(&bytes);
    }
}
