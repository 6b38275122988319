//! With the `serde` feature: presets, datasheet specifications and results survive a JSON
//! round trip unchanged (bitwise: serde_json writes the shortest round-tripping decimal and the
//! dev-dependency enables its exact `float_roundtrip` parser).
#![cfg(feature = "serde")]

use vsa_designs::{
    AwasParams, Configuration, Datasheet, DatasheetSpec, LoadParams, QuadraticSpringParams, VsaUt,
    VsaUtParams, datasheet, efficiency_report,
};

/// Serialize to JSON text and read it back.
fn json_round_trip<T: serde::Serialize + serde::de::DeserializeOwned>(x: &T) -> T {
    serde_json::from_str(&serde_json::to_string(x).unwrap()).unwrap()
}

#[test]
fn presets_round_trip() {
    let ut = VsaUtParams::report_d5_1();
    assert_eq!(json_round_trip(&ut), ut);
    let awas = AwasParams::report_d5_1();
    assert_eq!(json_round_trip(&awas), awas);
    let quad = QuadraticSpringParams::report_d5_1();
    assert_eq!(json_round_trip(&quad), quad);
}

#[test]
fn datasheet_and_efficiency_report_round_trip() {
    let design = VsaUt::new(VsaUtParams::report_d5_1()).unwrap();
    let spec = DatasheetSpec {
        q_box: vec![(0.3, 1.2), (-0.1, 0.1)],
        grid: 5,
        r_guess: 0.0,
        held_load: 0.0,
        presets: 3,
        max_deflection: 0.05,
        curve_points: 5,
        path_points: 10,
    };
    assert_eq!(json_round_trip(&spec), spec);

    let sheet = datasheet(&design, &spec).unwrap();
    let back: Datasheet = serde_json::from_str(&sheet.to_json().unwrap()).unwrap();
    assert_eq!(back, sheet);

    let report =
        efficiency_report(&design, &Configuration::new(&[0.5, 0.0], 0.1).unwrap()).unwrap();
    assert_eq!(json_round_trip(&report), report);
}

#[test]
fn json_field_names_are_the_rust_field_names() {
    // The JSON schema is the struct: documented field names and SI units carry over.
    let v = serde_json::to_value(VsaUtParams::report_d5_1()).unwrap();
    assert_eq!(
        v["spring_constant"].as_f64(),
        Some(VsaUtParams::report_d5_1().spring_constant)
    );
    let load = LoadParams { mass: 1.5 };
    assert_eq!(json_round_trip(&load), load);
}
