//! Proptest strategies for the common types, shared by the property tests of every crate
//! (feature `proptest`, off by default; crates enable it in their `dev-dependencies`).
//!
//! - [`deterministic`]: the configuration of every property test (ChaCha, fixed seed, no
//!   persistence files), so that a failure reproduces bit for bit on any machine;
//! - scalars: [`wild_f64`] (any `f64` with NaN, ±∞, ±0, subnormals and extremes
//!   over-represented: fuzzing of constructors and solvers), [`wild_magnitude`] and
//!   [`finite_f64`];
//! - vectors and matrices: [`finite_vector`], [`wild_matrix`], [`wild_square`],
//!   [`skew_matrix`] (`J = −Jᵀ`) and [`spd_matrix`] (symmetric positive definite);
//! - [`all_finite`]: the predicate every fuzz test asserts on `Ok` values.
//!
//! ```
//! use phs_core::testing::{deterministic, skew_matrix, spd_matrix};
//! use proptest::prelude::*;
//! proptest!(deterministic(16, 0x5eed), |(j in skew_matrix(3, 2.0), q in spd_matrix(3, 2.0))| {
//!     prop_assert_eq!(&j, &(-j.transpose()));
//!     prop_assert!(q.clone().cholesky().is_some());
//! });
//! ```
//!
//! `screw-zmp` depends on no workspace crate, so its `testing` module (screws, wrenches,
//! twists, frames) carries its own copies of [`deterministic`] and [`wild_f64`]; a test of the
//! workspace checks that both draw the same values.

use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, RngSeed};

/// The configuration of a property test: `cases` cases drawn by ChaCha from the fixed `seed`,
/// no failure-persistence files (a failing case is reproduced by the seed alone).
pub fn deterministic(cases: u32, seed: u64) -> Config {
    Config {
        cases,
        failure_persistence: None,
        rng_algorithm: RngAlgorithm::ChaCha,
        rng_seed: RngSeed::Fixed(seed),
        ..Config::default()
    }
}

/// Any `f64`, the troublesome classes over-represented: ordinary values in `[−10, 10)` (3 in
/// 10), ±0 and 1, huge magnitudes (`f64::MAX`, `1e308`, …), tiny ones (`f64::MIN_POSITIVE`,
/// subnormals), NaN and ±∞, and any bit pattern.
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

/// A [`wild_f64`] (2 in 3) or a finite magnitude of either sign anywhere in `10^[−300, 300)`
/// (1 in 3): values that overflow derived quantities of otherwise valid parameters.
pub fn wild_magnitude() -> impl Strategy<Value = f64> + Clone {
    prop_oneof![
        2 => wild_f64(),
        1 => (-300.0..300.0f64, any::<bool>())
            .prop_map(|(e, neg)| if neg { -(10f64.powf(e)) } else { 10f64.powf(e) }),
    ]
}

/// Any finite `f64`: normal, subnormal, ±0 and the extremes (`±f64::MAX`, `f64::MIN_POSITIVE`).
pub fn finite_f64() -> impl Strategy<Value = f64> + Clone {
    prop_oneof![
        prop::num::f64::POSITIVE
            | prop::num::f64::NEGATIVE
            | prop::num::f64::NORMAL
            | prop::num::f64::SUBNORMAL
            | prop::num::f64::ZERO,
        Just(f64::MAX),
        Just(f64::MIN_POSITIVE),
        Just(-f64::MAX),
    ]
}

/// A vector of length `n` with entries uniform in `[−scale, scale)`.
pub fn finite_vector(n: usize, scale: f64) -> impl Strategy<Value = DVector<f64>> + Clone {
    prop::collection::vec(-scale..scale, n).prop_map(DVector::from_vec)
}

/// A matrix of `rows × cols` wild entries ([`wild_f64`]), `rows, cols ∈ 0..=max` (empty and
/// rectangular shapes included).
pub fn wild_matrix(max: usize) -> impl Strategy<Value = DMatrix<f64>> {
    (0..=max, 0..=max).prop_flat_map(|(r, c)| {
        prop::collection::vec(wild_f64(), r * c).prop_map(move |v| DMatrix::from_vec(r, c, v))
    })
}

/// A square matrix of wild entries ([`wild_f64`]), size `0..=max`.
pub fn wild_square(max: usize) -> impl Strategy<Value = DMatrix<f64>> {
    (0..=max).prop_flat_map(|n| {
        prop::collection::vec(wild_f64(), n * n).prop_map(move |v| DMatrix::from_vec(n, n, v))
    })
}

/// An `n × n` skew-symmetric matrix `A − Aᵀ`, `A` with entries in `[−scale, scale)`: exactly
/// skew (`J = −Jᵀ` bitwise, zero diagonal), as [`crate::SkewSymmetric::new`] requires.
pub fn skew_matrix(n: usize, scale: f64) -> impl Strategy<Value = DMatrix<f64>> + Clone {
    prop::collection::vec(-scale..scale, n * n).prop_map(move |v| {
        let a = DMatrix::from_vec(n, n, v);
        &a - a.transpose()
    })
}

/// An `n × n` symmetric positive definite matrix `AᵀA + scale² / 10 · I`, `A` with entries in
/// `[−scale, scale)`: exactly symmetric, smallest eigenvalue ≥ `scale² / 10` (a
/// [`crate::Dissipation`] or an inertia matrix).
pub fn spd_matrix(n: usize, scale: f64) -> impl Strategy<Value = DMatrix<f64>> + Clone {
    prop::collection::vec(-scale..scale, n * n).prop_map(move |v| {
        let a = DMatrix::from_vec(n, n, v);
        let mut m = a.transpose() * &a + DMatrix::identity(n, n) * (0.1 * scale * scale);
        // AᵀA is symmetric in exact arithmetic; make it so in floating point
        for i in 0..n {
            for j in 0..i {
                m[(i, j)] = m[(j, i)];
            }
        }
        m
    })
}

/// Whether every value is finite (what fuzz tests assert of every `Ok` result).
pub fn all_finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}
