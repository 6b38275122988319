//! With the `serde` feature: ZMP results and pitches survive a JSON round trip unchanged
//! (bitwise: serde_json writes the shortest round-tripping decimal and the dev-dependency
//! enables its exact `float_roundtrip` parser). Constructor-validated geometric types (`Wrench`,
//! `Twist`, `UnitAxis`, `Line`, `Screw`, `GroundPlane`, `ZmpOptions`, `PointContact`,
//! `CentroidalMotion`) are deserialised through their constructors: invalid JSON gives
//! `screw_zmp::Error` (serde shows its message, which names the field).
#![cfg(feature = "serde")]

use nalgebra::{Point3, Vector3};
use screw_zmp::{
    CentroidalMotion, GroundPlane, Line, Pitch, PointContact, Screw, Twist, UnitAxis, Wrench, Zmp,
    ZmpConstruction, ZmpOptions, zmp_on_plane,
};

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

/// Deserialise `T` from `v` and return the error message (must fail).
fn rejection<T: serde::de::DeserializeOwned + std::fmt::Debug>(v: &serde_json::Value) -> String {
    serde_json::from_value::<T>(v.clone())
        .unwrap_err()
        .to_string()
}

#[test]
fn validated_types_deserialise_through_their_constructors() {
    let axis = UnitAxis::new(Vector3::new(0.0, 0.6, 0.8)).unwrap();
    assert_eq!(json_round_trip(&axis), axis);
    let w = ground_reaction();
    assert_eq!(json_round_trip(&w), w);
    let t = Twist::new(Vector3::new(0.1, -0.2, 0.3), Vector3::new(1.0, 0.0, -0.5)).unwrap();
    assert_eq!(json_round_trip(&t), t);
    let line = Line::new(Point3::new(1.0, 0.0, 0.0), UnitAxis::z()).unwrap();
    assert_eq!(json_round_trip(&line), line);
    let screw = Screw::new(line, Pitch::Finite(-0.07)).unwrap();
    assert_eq!(json_round_trip(&screw), screw);
    let opts = ZmpOptions::new(0.5).unwrap();
    assert_eq!(json_round_trip(&opts), opts);
    let plane = GroundPlane::new(Point3::new(0.0, 0.0, 0.1), UnitAxis::z()).unwrap();
    assert_eq!(json_round_trip(&plane), plane);
    let contact =
        PointContact::new(Point3::new(0.1, 0.0, 0.0), Vector3::new(0.0, 0.0, 300.0)).unwrap();
    assert_eq!(json_round_trip(&contact), contact);
    let body = CentroidalMotion::new(
        60.0,
        Point3::new(0.0, 0.0, 0.9),
        Vector3::new(0.3, 0.0, 0.0),
        Vector3::zeros(),
        CentroidalMotion::gravity_down_z(),
    )
    .unwrap();
    assert_eq!(json_round_trip(&body), body);

    // The zero vector is no axis, a zero mass no body: rejected, the message names the problem.
    let zero = serde_json::to_value(Vector3::<f64>::zeros()).unwrap();
    assert!(rejection::<UnitAxis>(&zero).contains("zero vector"));
    let mut v = serde_json::to_value(plane).unwrap();
    v["normal"] = zero;
    assert!(rejection::<GroundPlane>(&v).contains("zero vector"));
    let mut v = serde_json::to_value(line).unwrap();
    v["direction"] = serde_json::to_value(Vector3::<f64>::zeros()).unwrap();
    assert!(rejection::<Line>(&v).contains("zero vector"));
    let mut v = serde_json::to_value(body).unwrap();
    v["mass"] = 0.0.into();
    assert!(rejection::<CentroidalMotion>(&v).contains("mass"));
    // `ZmpOptions`, `Wrench`, `Twist`, `PointContact` accept every finite number, and JSON
    // (serde_json) has no NaN or infinity: they have no invalid JSON value beyond a serde error.
    assert!(serde_json::from_str::<ZmpOptions>(r#"{"min_normal_force":null}"#).is_err());
}

#[test]
fn results_holding_validated_types_round_trip() {
    let w = ground_reaction();
    let on_screw = w.screw_form().unwrap();
    assert_eq!(json_round_trip(&on_screw), on_screw);
    let plane = GroundPlane::new(Point3::origin(), UnitAxis::z()).unwrap();
    let construction = ZmpConstruction::new(&w, &plane, &ZmpOptions::default()).unwrap();
    assert_eq!(json_round_trip(&construction), construction);
}

/// Vertex positions agree to round-off of the re-projection (metres on a 0.1 m polygon).
const HULL_ROUND_TRIP_TOL: f64 = 1e-15;

#[test]
fn support_polygon_deserialises_through_its_constructor() {
    use screw_zmp::SupportPolygon;
    let tilt = 10f64.to_radians();
    let normal = UnitAxis::new(Vector3::new(tilt.sin(), 0.0, tilt.cos())).unwrap();
    let plane = GroundPlane::new(Point3::new(0.0, 0.0, 0.05), normal).unwrap();
    let feet = [
        Point3::new(0.0, 0.0, 0.05),
        Point3::new(0.1, 0.0, 0.05 - 0.1 * tilt.tan()),
        Point3::new(0.1, 0.08, 0.05 - 0.1 * tilt.tan()),
        Point3::new(0.0, 0.08, 0.05),
        Point3::new(0.05, 0.04, 0.05 - 0.05 * tilt.tan()),
    ];
    let poly = SupportPolygon::new(&feet, plane, 1e-9).unwrap();
    let back = json_round_trip(&poly);
    let (a, b) = (poly.vertices(), back.vertices());
    assert_eq!(a.len(), b.len());
    for (p, q) in a.iter().zip(&b) {
        assert!((p - q).norm() <= HULL_ROUND_TRIP_TOL, "{p} vs {q}");
    }

    let mut v = serde_json::to_value(&poly).unwrap();
    v["edge_tolerance"] = (-1.0).into();
    assert!(rejection::<SupportPolygon>(&v).contains("edge_tolerance"));
    let mut v = serde_json::to_value(&poly).unwrap();
    v["hull"] = serde_json::json!([]);
    assert!(rejection::<SupportPolygon>(&v).contains("support points"));
}
