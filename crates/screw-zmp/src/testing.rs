//! Proptest strategies for the spatial types (feature `proptest`, off by default): vectors,
//! points, unit axes, rigid transforms, wrenches, twists and screws, for the property tests of
//! this crate and of the crates built on it.
//!
//! The crate's own integration tests compile this same file (`tests/common/mod.rs` includes
//! it by path; the crate refers to itself as `screw_zmp`), so there is one copy of every
//! strategy. `screw-zmp` depends on no workspace crate, so [`deterministic`] and [`wild_f64`]
//! repeat `phs_core::testing`'s; a test of the workspace checks that both draw the same values.
//!
//! ```
//! use proptest::prelude::*;
//! use screw_zmp::testing::{deterministic, wrench};
//! proptest!(deterministic(16, 0x5eed), |(w in wrench())| {
//!     prop_assert!(w.force().norm() > 1.0);
//! });
//! ```

use nalgebra::{Isometry3, Point3, Vector3};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, RngSeed};
use screw_zmp::{Pitch, Twist, UnitAxis, Wrench};

/// The configuration of a property test: `cases` cases drawn by ChaCha from the fixed `seed`,
/// no failure-persistence files (the same as `phs_core::testing::deterministic`).
pub fn deterministic(cases: u32, seed: u64) -> Config {
    Config {
        cases,
        failure_persistence: None,
        rng_algorithm: RngAlgorithm::ChaCha,
        rng_seed: RngSeed::Fixed(seed),
        ..Config::default()
    }
}

/// Any `f64`, the troublesome classes over-represented (the same as
/// `phs_core::testing::wild_f64`): ordinary values in `[−10, 10)`, ±0 and 1, huge and tiny
/// magnitudes, subnormals, NaN and ±∞, any bit pattern.
pub fn wild_f64() -> impl Strategy<Value = f64> + Clone {
    prop_oneof![
        3 => -10.0..10.0f64,
        1 => Just(0.0),
        1 => Just(-0.0),
        1 => Just(1.0),
        1 => prop_oneof![Just(f64::MAX), Just(f64::MIN), Just(1e308), Just(-1e300), Just(1e154)],
        1 => prop_oneof![Just(f64::MIN_POSITIVE), Just(5e-324), Just(1e-310), Just(-1e-200)],
        1 => prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY)],
        1 => any::<f64>(),
    ]
}

/// A 3-vector of [`wild_f64`] components, or the special vectors `z` and `0`.
pub fn wild_vec3() -> impl Strategy<Value = Vector3<f64>> + Clone {
    prop_oneof![
        4 => (wild_f64(), wild_f64(), wild_f64()).prop_map(|(x, y, z)| Vector3::new(x, y, z)),
        1 => Just(Vector3::z()),
        1 => Just(Vector3::zeros()),
    ]
}

/// A vector with components in `[−s, s)`.
pub fn vec3(s: f64) -> impl Strategy<Value = Vector3<f64>> + Clone {
    (-s..s, -s..s, -s..s).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

/// A point with coordinates in `[−s, s)` (m).
pub fn point(s: f64) -> impl Strategy<Value = Point3<f64>> + Clone {
    vec3(s).prop_map(Point3::from)
}

/// A unit vector (vectors shorter than 0.2 are rejected, so the direction is well defined).
pub fn unit() -> impl Strategy<Value = Vector3<f64>> + Clone {
    vec3(1.0)
        .prop_filter("not too short", |v| v.norm() > 0.2)
        .prop_map(|v| v.normalize())
}

/// A unit axis ([`unit`]).
pub fn axis() -> impl Strategy<Value = UnitAxis> + Clone {
    unit().prop_map(|v| UnitAxis::new(v).expect("a unit vector is an axis"))
}

/// A rigid transform: translation in `[−2, 2)³` m, rotation vector in `[−π, π)³`.
pub fn isometry() -> impl Strategy<Value = Isometry3<f64>> + Clone {
    (vec3(2.0), vec3(std::f64::consts::PI)).prop_map(|(t, r)| Isometry3::new(t, r))
}

/// A general wrench `(m; f)` with `|mᵢ| < 50` N·m, `|fᵢ| < 500` N and `|f| > 1` N (a force that
/// defines a line of action).
pub fn wrench() -> impl Strategy<Value = Wrench> + Clone {
    (vec3(50.0), vec3(500.0))
        .prop_filter("force not tiny", |(_, f)| f.norm() > 1.0)
        .prop_map(|(m, f)| Wrench::new(m, f).expect("finite components"))
}

/// A general twist `(ω; v)` with `|ωᵢ| < 10` rad/s and `|vᵢ| < 2` m/s.
pub fn twist() -> impl Strategy<Value = Twist> + Clone {
    (vec3(10.0), vec3(2.0)).prop_map(|(w, v)| Twist::new(w, v).expect("finite components"))
}

/// A screw's pitch: finite in `[−1, 1)` m (9 in 10) or infinite.
pub fn pitch() -> impl Strategy<Value = Pitch> + Clone {
    prop_oneof![
        9 => (-1.0..1.0f64).prop_map(Pitch::Finite),
        1 => Just(Pitch::Infinite),
    ]
}
