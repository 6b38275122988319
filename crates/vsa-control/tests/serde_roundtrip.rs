//! With the `serde` feature: the two-mass joint presets, the motor models and an energy result
//! survive a JSON round trip unchanged (bitwise: serde_json writes the shortest round-tripping
//! decimal and the dev-dependency enables its exact `float_roundtrip` parser). Types with
//! private, constructor-validated fields (`Disturbance`, `ForceLaw`, `Stroke`, ...) are
//! deserialised through their constructors: invalid JSON gives `vsa_control::Error` (serde
//! shows its message, which names the field).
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

/// Deserialise `T` from `json` and return the error message (must fail).
fn rejection<T: serde::de::DeserializeOwned + std::fmt::Debug>(json: &str) -> String {
    serde_json::from_str::<T>(json).unwrap_err().to_string()
}

#[test]
fn validated_types_deserialise_through_their_constructors() {
    use vsa_control::{
        Controller, DisturbanceExperiment, EnergyWeight, ForceLaw, LinearJoint, PdGains,
        SineReference, StiffnessLaw, Stroke,
    };
    let joint = LinearJoint::new(0.8).unwrap();
    assert_eq!(json_round_trip(&joint), joint);
    let gains = PdGains::new(400.0, 12.0).unwrap();
    assert_eq!(json_round_trip(&gains), gains);
    let sine = SineReference::new(0.01, 0.5).unwrap();
    assert_eq!(json_round_trip(&sine), sine);
    let d = Disturbance::report_d5_1();
    assert_eq!(json_round_trip(&d), d);
    let stroke = Stroke::new(&[-0.5, 0.0], &[0.5, 1.0]).unwrap();
    assert_eq!(json_round_trip(&stroke), stroke);
    let law = StiffnessLaw::new(300.0, 5.0).unwrap();
    assert_eq!(json_round_trip(&law), law);
    let weight = EnergyWeight::new(1.0, 1e-3).unwrap();
    assert_eq!(json_round_trip(&weight), weight);
    let force = ForceLaw::new(50.0).unwrap();
    assert_eq!(json_round_trip(&force), force);
    let c = Controller::StiffnessRegulated { weight, law };
    assert_eq!(json_round_trip(&c), c);
    let exp = DisturbanceExperiment::ours();
    assert_eq!(json_round_trip(&exp), exp);

    assert!(rejection::<LinearJoint>(r#"{"mass":-1.0}"#).contains("mass"));
    assert!(rejection::<PdGains>(r#"{"kp":0.0,"kv":1.0}"#).contains("kp"));
    assert!(rejection::<PdGains>(r#"{"kp":1.0,"kv":-1.0}"#).contains("kv"));
    assert!(
        rejection::<SineReference>(r#"{"amplitude":0.1,"frequency":0.0}"#).contains("frequency")
    );
    assert!(rejection::<ForceLaw>(r#"{"gain":-2.0}"#).contains("gain"));
    assert!(rejection::<StiffnessLaw>(r#"{"target":-1.0,"gain":1.0}"#).contains("target"));
    assert!(rejection::<EnergyWeight>(r#"{"floor":0.0,"energy_scale":1.0}"#).contains("floor"));
    assert!(!rejection::<Stroke>(r#"{"lo":[1.0],"hi":[0.0]}"#).is_empty());
    assert!(!rejection::<Disturbance>(r#"{"force":1.0,"t_on":6.0,"t_off":5.0}"#).is_empty());
    // The nested EnergyWeight of a Controller goes through its constructor too.
    let bad = r#"{"EnergyEfficient":{"floor":-1.0,"energy_scale":1.0}}"#;
    assert!(rejection::<Controller>(bad).contains("floor"));
}
