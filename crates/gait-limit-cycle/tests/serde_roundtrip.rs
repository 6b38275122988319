//! With the `serde` feature: walker presets and analysis results survive a JSON round trip
//! unchanged (bitwise: serde_json writes the shortest round-tripping decimal and the
//! dev-dependency enables its exact `float_roundtrip` parser). Types whose fields are private
//! and validated by a constructor (`VanDerPol`, `SimplestWalker`, `LienardDomain`, ...) are
//! deserialised through that constructor: invalid JSON gives `gait_limit_cycle::Error`.
#![cfg(feature = "serde")]

use gait_limit_cycle::compliant::{CompliantParams, CompliantWalker, HuntCrossley};
use gait_limit_cycle::{
    CompassParams, Lienard, LienardDomain, LurieOscillator, VanDerPol, check_lienard,
};
use gait_limit_cycle::{
    FixedPointOptions, SimplestWalker, StrideMap, StrideOptions, find_fixed_point,
};

/// Serialize to JSON text and read it back.
fn json_round_trip<T: serde::Serialize + serde::de::DeserializeOwned>(x: &T) -> T {
    serde_json::from_str(&serde_json::to_string(x).unwrap()).unwrap()
}

#[test]
fn presets_round_trip() {
    let compass = CompassParams::report_d5_1(0.0).unwrap();
    assert_eq!(json_round_trip(&compass), compass);

    let ground = HuntCrossley::report_d5_1();
    assert_eq!(json_round_trip(&ground), ground);

    let compliant = CompliantParams::report_d5_1(0.05).unwrap();
    assert_eq!(json_round_trip(&compliant), compliant);
    let walker = CompliantWalker::new(compliant);
    assert_eq!(json_round_trip(&walker), walker);
}

#[test]
fn analysis_results_round_trip() {
    let domain = LienardDomain::new(4.0, 400).unwrap();
    assert_eq!(json_round_trip(&domain), domain);

    let report = check_lienard(&Lienard::van_der_pol(1.0, 1.0).unwrap(), &domain);
    assert!(report.all_hold());
    assert_eq!(json_round_trip(&report), report);

    let gain = LurieOscillator::van_der_pol_type(0.5, 1.0)
        .unwrap()
        .critical_gain(10.0, 200)
        .unwrap();
    assert_eq!(json_round_trip(&gain), gain);
}

#[test]
fn validated_types_serialize_what_their_constructor_needs() {
    let vdp = VanDerPol::new(0.7, 2.0).unwrap();
    let v = serde_json::to_value(vdp).unwrap();
    let (mu, k) = (
        v["p"]["mu"].as_f64().unwrap(),
        v["p"]["k"].as_f64().unwrap(),
    );
    assert_eq!(VanDerPol::new(mu, k).unwrap(), vdp);
}

#[test]
fn fixed_point_of_the_simplest_walker_round_trips() {
    let walker = SimplestWalker::garcia_1998(0.009).unwrap();
    let map = StrideMap::new(&walker, StrideOptions::default());
    let opts = FixedPointOptions::default();
    assert_eq!(json_round_trip(&opts), opts);
    let fp = find_fixed_point(&map, &walker.seed(), &opts).unwrap();
    assert_eq!(json_round_trip(&fp), fp);
    // the stride options hold `h_max = ∞`, which JSON writes as null: a typed error on reading
    let text = serde_json::to_string(&StrideOptions::default()).unwrap();
    assert!(serde_json::from_str::<StrideOptions>(&text).is_err());
}

/// A `LienardDomain` is read back through `new` + `with_symmetry_tol` + `with_f_growth`:
/// invalid JSON is rejected with the crate's error, whose message names the field.
#[test]
fn lienard_domain_deserialises_through_its_constructor() {
    let domain = LienardDomain::new(3.0, 101)
        .unwrap()
        .with_symmetry_tol(1e-9)
        .unwrap()
        .with_f_growth(2.5)
        .unwrap();
    assert_eq!(json_round_trip(&domain), domain);

    let bad = [
        (
            r#"{"x_max":-1.0,"intervals":400,"symmetry_tol":1e-12,"f_growth":1.0}"#,
            "x_max",
        ),
        (
            r#"{"x_max":4.0,"intervals":3,"symmetry_tol":1e-12,"f_growth":1.0}"#,
            "intervals",
        ),
        (
            r#"{"x_max":-1.0,"intervals":3,"symmetry_tol":1e-12,"f_growth":1.0}"#,
            "x_max",
        ),
        (
            r#"{"x_max":4.0,"intervals":400,"symmetry_tol":-1.0,"f_growth":1.0}"#,
            "symmetry_tol",
        ),
    ];
    for (json, field) in bad {
        let err = serde_json::from_str::<LienardDomain>(json).unwrap_err();
        assert!(err.to_string().contains(field), "{json}: {err}");
    }
}

/// Deserialise `T` from `v` and return the error message (must fail).
fn rejection<T: serde::de::DeserializeOwned + std::fmt::Debug>(v: &serde_json::Value) -> String {
    serde_json::from_value::<T>(v.clone())
        .unwrap_err()
        .to_string()
}

/// Oscillators, walkers and the passive LTI block read back through their constructors.
#[test]
fn validated_types_deserialise_through_their_constructors() {
    use gait_limit_cycle::{CompassWalker, OscillatorParams, PassiveLti, Rayleigh};
    let vdp = VanDerPol::new(0.7, 2.0).unwrap();
    assert_eq!(json_round_trip(&vdp), vdp);
    let ray = Rayleigh::new(1.5, 0.5).unwrap();
    assert_eq!(json_round_trip(&ray), ray);
    let params = OscillatorParams::new(0.3, 4.0).unwrap();
    assert_eq!(json_round_trip(&params), params);
    let simplest = SimplestWalker::new(0.009)
        .unwrap()
        .with_ground_drop(0.01)
        .unwrap();
    assert_eq!(json_round_trip(&simplest), simplest);
    let compass = CompassWalker::report_d5_1(0.0).unwrap();
    assert_eq!(json_round_trip(&compass), compass);
    let lti = PassiveLti::damped_resonator(0.4).unwrap();
    assert_eq!(json_round_trip(&lti), lti);

    let mut v = serde_json::to_value(vdp).unwrap();
    v["p"]["mu"] = (-1.0).into();
    assert!(rejection::<VanDerPol>(&v).contains("mu"));
    let mut v = serde_json::to_value(params).unwrap();
    v["k"] = 0.0.into();
    assert!(rejection::<OscillatorParams>(&v).contains("k"));
    let mut v = serde_json::to_value(ray).unwrap();
    v["p"]["k"] = (-2.0).into();
    assert!(rejection::<Rayleigh>(&v).contains("k"));
    let mut v = serde_json::to_value(simplest).unwrap();
    v["gamma"] = 2.0.into();
    // The slope is named by its physical meaning, `slope_rad`, in the error.
    assert!(rejection::<SimplestWalker>(&v).contains("slope_rad"));
    let mut v = serde_json::to_value(&lti).unwrap();
    v["b"] = serde_json::to_value(nalgebra::DVector::from_vec(vec![1.0, 0.0, 0.0])).unwrap();
    // `PassiveLti::new` panics on mismatched sizes; deserialisation checks them first.
    assert!(rejection::<PassiveLti>(&v).contains("length of b"));
}
