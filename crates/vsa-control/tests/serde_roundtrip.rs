//! With the `serde` feature: the two-mass joint presets, the motor models and an energy result
//! survive a JSON round trip unchanged (bitwise: serde_json writes the shortest round-tripping
//! decimal and the dev-dependency enables its exact `float_roundtrip` parser). Types with
//! private, constructor-validated fields (`Disturbance`, `ForceLaw`, ...) are serialize-only:
//! their JSON carries every field, and the constructor rebuilds the same value from it.
#![cfg(feature = "serde")]

use vsa_control::{
    ControllerKind, DcMotor, Demand, Disturbance, LinkReference, Regeneration, StiffnessMechanism,
    StiffnessSchedule, TwoMassJoint, TwoMassParams, motion_energy,
};

/// Serialize to JSON text and read it back.
fn json_round_trip<T: serde::Serialize + serde::de::DeserializeOwned>(x: &T) -> T {
    serde_json::from_str(&serde_json::to_string(x).unwrap()).unwrap()
}

#[test]
fn presets_round_trip() {
    let p = TwoMassParams::table_5_1();
    assert_eq!(json_round_trip(&p), p);

    let joint = TwoMassJoint {
        params: p,
        reference: LinkReference::report_chirp(),
        schedule: StiffnessSchedule::TunedToLink,
    };
    assert_eq!(json_round_trip(&joint), joint);

    let motor = DcMotor::assumed_awas_main(Regeneration::Lost);
    assert_eq!(json_round_trip(&motor), motor);

    for kind in [
        ControllerKind::Nominal,
        ControllerKind::EnergyEfficient,
        ControllerKind::StiffnessRegulated,
    ] {
        assert_eq!(json_round_trip(&kind), kind);
    }
    let demand = Demand {
        force_rate: 2.0,
        output_velocity: -0.05,
    };
    assert_eq!(json_round_trip(&demand), demand);
}

#[test]
fn motion_energy_result_round_trips() {
    let p = TwoMassParams::table_5_1();
    let joint = TwoMassJoint {
        params: p,
        reference: LinkReference::report_fixed(),
        schedule: StiffnessSchedule::Fixed(p.stiffness_for_link_frequency(2.0).unwrap()),
    };
    let e = motion_energy(
        &joint,
        &DcMotor::assumed_awas_main(Regeneration::Lost),
        &StiffnessMechanism::assumed_awas(),
        0.0,
        0.4,
        1e-3,
    )
    .unwrap();
    assert_eq!(json_round_trip(&e), e);
}

#[test]
fn validated_types_serialize_what_their_constructor_needs() {
    let d = Disturbance::report_d5_1();
    let v = serde_json::to_value(d).unwrap();
    let f = |k: &str| v[k].as_f64().unwrap();
    assert_eq!(
        Disturbance::new(f("force"), f("t_on"), f("t_off")).unwrap(),
        d
    );
}
