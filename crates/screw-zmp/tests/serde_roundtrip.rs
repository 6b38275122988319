//! With the `serde` feature: ZMP results and pitches survive a JSON round trip unchanged
//! (bitwise: serde_json writes the shortest round-tripping decimal and the dev-dependency
//! enables its exact `float_roundtrip` parser). Constructor-validated geometric types (`Wrench`,
//! `Twist`, `UnitAxis`, `Line`, `GroundPlane`, ...) are serialize-only: their JSON holds the
//! components, and the constructor rebuilds the same value from them.
#![cfg(feature = "serde")]

use nalgebra::{Point3, Vector3};
use screw_zmp::{GroundPlane, Pitch, UnitAxis, Wrench, Zmp, ZmpOptions, zmp_on_plane};

/// Serialize to JSON text and read it back.
fn json_round_trip<T: serde::Serialize + serde::de::DeserializeOwned>(x: &T) -> T {
    serde_json::from_str(&serde_json::to_string(x).unwrap()).unwrap()
}

fn ground_reaction() -> Wrench {
    Wrench::new(
        Vector3::new(8.0, -20.0, 1.5),
        Vector3::new(120.0, 15.0, 590.0),
    )
    .unwrap()
}

#[test]
fn zmp_on_a_slope_round_trips() {
    let tilt = 10f64.to_radians();
    let normal = UnitAxis::new(Vector3::new(tilt.sin(), 0.0, tilt.cos())).unwrap();
    let plane = GroundPlane::new(Point3::origin(), normal).unwrap();
    let z = zmp_on_plane(&ground_reaction(), &plane, &ZmpOptions::default()).unwrap();
    assert_eq!(json_round_trip(&z), z);
    // the JSON of the result is plain data: a point and two numbers
    let v = serde_json::to_value(z).unwrap();
    assert_eq!(v["point"].as_array().map(Vec::len), Some(3));
    assert_eq!(serde_json::from_value::<Zmp>(v).unwrap(), z);
}

#[test]
fn pitches_round_trip() {
    for p in [Pitch::Finite(-0.07), Pitch::Finite(0.0), Pitch::Infinite] {
        assert_eq!(json_round_trip(&p), p);
    }
}

#[test]
fn wrench_json_rebuilds_the_wrench_through_its_constructor() {
    let w = ground_reaction();
    let v = serde_json::to_value(w).unwrap();
    let vec3 = |k: &str| serde_json::from_value::<Vector3<f64>>(v[k].clone()).unwrap();
    assert_eq!(Wrench::new(vec3("moment"), vec3("force")).unwrap(), w);
}
