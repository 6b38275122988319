//! Shared strategies and helpers of the integration tests: the strategies are the crate's own
//! `screw_zmp::testing` (its source, included here so that the tests need no feature).
#![allow(dead_code, unused_imports)] // each test file uses a subset

use proptest::prelude::ProptestConfig;
use screw_zmp::Wrench;

#[path = "../../src/testing.rs"]
mod testing;
pub use testing::{axis, isometry, point, unit, vec3, wild_f64, wild_vec3, wrench};

/// Deterministic proptest configuration of these tests: fixed seed, no persistence files.
pub fn config(cases: u32) -> ProptestConfig {
    testing::deterministic(cases, 0x5c2e_3a6d)
}

/// |a − b| / max(|b|, floor) in angular-first coordinates.
pub fn rel_diff(a: &Wrench, b: &Wrench, floor: f64) -> f64 {
    (a.to_angular_first() - b.to_angular_first()).norm() / b.to_angular_first().norm().max(floor)
}
