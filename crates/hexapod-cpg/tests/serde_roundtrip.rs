//! With the `serde` feature: CPG and hexapod presets and a run result (samples, ledgers,
//! metrics) survive a JSON round trip unchanged (bitwise: serde_json writes the shortest
//! round-tripping decimal and the dev-dependency enables its exact `float_roundtrip` parser).
#![cfg(feature = "serde")]

use hexapod_cpg::{
    CpgCommand, CpgParams, Gait, Hexapod, HexapodParams, HipMap, LegConcept, RunOptions, RunResult,
};

/// Serialize to JSON text and read it back.
fn json_round_trip<T: serde::Serialize + serde::de::DeserializeOwned>(x: &T) -> T {
    serde_json::from_str(&serde_json::to_string(x).unwrap()).unwrap()
}

#[test]
fn presets_round_trip() {
    for concept in [LegConcept::Slip, LegConcept::Insect, LegConcept::Knee] {
        let p = HexapodParams::new(concept);
        assert_eq!(json_round_trip(&p), p);
    }
    let cpg = CpgParams::default();
    assert_eq!(json_round_trip(&cpg), cpg);
    for gait in [Gait::Tripod, Gait::Tetrapod, Gait::Ripple, Gait::Wave] {
        let cmd = CpgCommand::new(3.0, 0.3, gait).unwrap();
        assert_eq!(json_round_trip(&cmd), cmd);
    }
    let map = HipMap::hexapod_default();
    assert_eq!(json_round_trip(&map), map);
    let opts = RunOptions::default();
    assert_eq!(json_round_trip(&opts), opts);
}

#[test]
fn run_result_round_trips() {
    let hex = Hexapod::preset(LegConcept::Slip).unwrap();
    let opts = RunOptions {
        duration: 0.4,
        settle: 0.2,
        ..RunOptions::default()
    };
    let run = hex.run(&opts).unwrap();
    let back: RunResult = json_round_trip(&run);
    assert_eq!(back, run);
}
