//! With the `serde` feature: gait series, phase windows and fit results survive a JSON round
//! trip unchanged (bitwise: serde_json writes the shortest round-tripping decimal and the
//! dev-dependency enables its exact `float_roundtrip` parser). `CycleRecord` and `GaitRecord`
//! (private fields checked by their constructors) are deserialised through their constructors:
//! invalid JSON gives `human_gait_data::Error` (serde shows its message).
#![cfg(feature = "serde")]

use human_gait_data::fit_linear;
use human_gait_data::{CycleRecord, FitMethod, Joint, JointSeries, PhaseWindows};

fn cycle() -> CycleRecord {
    let pct: Vec<f64> = (0..=200).map(|i| 0.5 * f64::from(i)).collect();
    let th: Vec<f64> = pct
        .iter()
        .map(|p| 0.5 * (std::f64::consts::PI * p / 100.0).sin())
        .collect();
    let m: Vec<f64> = th.iter().map(|t| 3.0 * (t - 0.2)).collect();
    let pw: Vec<f64> = th.iter().map(|t| t * 0.3 - 0.05).collect();
    let knee = JointSeries {
        angle_rad: th.clone(),
        moment_n_m_per_kg: Some(m),
        power_w_per_kg: Some(pw),
    };
    CycleRecord::new(
        1.1,
        60.0,
        pct,
        knee,
        JointSeries::angles(th),
        None,
        None,
        None,
    )
    .unwrap()
}

/// Serialize to JSON text and read it back.
fn json_round_trip<T: serde::Serialize + serde::de::DeserializeOwned>(x: &T) -> T {
    serde_json::from_str(&serde_json::to_string(x).unwrap()).unwrap()
}

#[test]
fn series_and_fit_round_trip() {
    let c = cycle();
    let knee = c.joint(Joint::Knee).clone();
    assert_eq!(json_round_trip(&knee), knee);

    let fit = fit_linear(&c, Joint::Knee, 10.0, 40.0, FitMethod::LeastSquares).unwrap();
    assert_eq!(json_round_trip(&fit), fit);
}

#[test]
fn phase_windows_round_trip() {
    let w = PhaseWindows::report_d5_1(50.0, 62.0, 73.0);
    assert_eq!(json_round_trip(&w), w);
}

#[test]
fn cycle_record_json_rebuilds_the_record_through_its_constructor() {
    let c = cycle();
    let v = serde_json::to_value(&c).unwrap();
    let series = |k: &str| serde_json::from_value::<JointSeries>(v[k].clone()).unwrap();
    let percent: Vec<f64> = serde_json::from_value(v["percent"].clone()).unwrap();
    let rebuilt = CycleRecord::new(
        v["stride_time_s"].as_f64().unwrap(),
        v["body_mass_kg"].as_f64().unwrap(),
        percent,
        series("knee"),
        series("ankle"),
        serde_json::from_value(v["vertical_grf_n_per_kg"].clone()).unwrap(),
        serde_json::from_value(v["toe_off_pct"].clone()).unwrap(),
        serde_json::from_value(v["push_off_pct"].clone()).unwrap(),
    )
    .unwrap();
    assert_eq!(rebuilt, c);
}

#[test]
fn records_deserialise_through_their_constructors() {
    use human_gait_data::{GaitEvents, GaitRecord};
    let c = cycle();
    assert_eq!(json_round_trip(&c), c);
    let mut v = serde_json::to_value(&c).unwrap();
    v["stride_time_s"] = (-1.0).into();
    let err = serde_json::from_value::<CycleRecord>(v).unwrap_err();
    assert!(err.to_string().contains("stride_time_s"), "{err}");

    let t: Vec<f64> = (0..11).map(|i| 0.1 * f64::from(i)).collect();
    let events = GaitEvents {
        heel_strike_s: 0.0,
        next_heel_strike_s: 1.0,
        toe_off_s: Some(0.6),
        push_off_s: None,
    };
    let r = GaitRecord::new(
        70.0,
        t,
        JointSeries::angles(vec![0.1; 11]),
        JointSeries::angles(vec![0.0; 11]),
        events,
    )
    .unwrap()
    .with_vertical_grf(vec![9.81; 11])
    .unwrap();
    assert_eq!(json_round_trip(&r), r);
    let mut v = serde_json::to_value(&r).unwrap();
    v["body_mass_kg"] = 0.0.into();
    let err = serde_json::from_value::<GaitRecord>(v).unwrap_err();
    assert!(err.to_string().contains("body_mass_kg"), "{err}");
    // A GRF series of the wrong length is caught by `with_vertical_grf`.
    let mut v = serde_json::to_value(&r).unwrap();
    v["vertical_grf_n_per_kg"] = serde_json::json!([9.81, 9.81]);
    let err = serde_json::from_value::<GaitRecord>(v).unwrap_err();
    assert!(err.to_string().contains("vertical GRF"), "{err}");
}
