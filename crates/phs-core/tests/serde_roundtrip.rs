//! With the `serde` feature: solver options, solutions and energy ledgers survive a JSON round
//! trip unchanged (bitwise: serde_json writes the shortest round-tripping decimal and the
//! dev-dependency enables its exact `float_roundtrip` parser). JSON has no infinity: the default
//! `h_max = ∞` is written as `null` and reading it back is a typed serde error, not a panic.
//! Structure-carrying model types (`LinearPhs`, `SkewSymmetric`, `Dissipation`,
//! `DiracStructure`) are deserialised through their validating constructors: their JSON holds
//! the matrices, the constructors rebuild the same value from them, and invalid JSON gives
//! `phs_core::Error` (shown by serde through its Display).
#![cfg(feature = "serde")]

use nalgebra::{DMatrix, DVector};
use phs_core::ode::{Direction, EventFn, FnSystem, Method, Record, SolverOptions, solve};
use phs_core::{
    Causality, DiracStructure, Dissipation, LedgerMethod, LinearPhs, Port, SkewSymmetric,
    simulate_ledger,
};

/// Serialize to JSON text and read it back.
fn json_round_trip<T: serde::Serialize + serde::de::DeserializeOwned>(x: &T) -> T {
    serde_json::from_str(&serde_json::to_string(x).unwrap()).unwrap()
}

/// Mass–spring–damper `x = (q, p)`, `H = ½ k q² + p²/(2m)`, force port on `p`.
fn oscillator() -> LinearPhs {
    let (k, m, c) = (4.0, 2.0, 0.3);
    LinearPhs::new(
        DMatrix::from_row_slice(2, 2, &[k, 0.0, 0.0, 1.0 / m]),
        SkewSymmetric::new(DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, 0.0])).unwrap(),
        Dissipation::new(DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 0.0, c])).unwrap(),
        DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
    )
    .unwrap()
}

#[test]
fn solver_options_round_trip_and_infinity_is_a_typed_error() {
    let opts = SolverOptions::new(1e-9, 1e-12)
        .unwrap()
        .with_h_max(0.01)
        .unwrap()
        .with_record(Record::Times(vec![0.0, 0.5, 1.0]));
    assert_eq!(json_round_trip(&opts), opts);

    let default = SolverOptions::default();
    let text = serde_json::to_string(&default).unwrap();
    assert!(text.contains("\"h_max\":null"), "{text}");
    assert!(serde_json::from_str::<SolverOptions>(&text).is_err());
}

#[test]
fn solution_with_event_round_trips() {
    let sys = FnSystem::new(1, |_t: f64, x: &[f64], dx: &mut [f64]| {
        dx[0] = -1000.0 * (x[0] - 2.0)
    });
    let half = EventFn::new(Direction::Rising, |_t: f64, x: &[f64]| x[0] - 1.0);
    let opts = SolverOptions::new(1e-8, 1e-10).unwrap();
    let sol = solve(Method::Radau5, &sys, 0.0, &[0.0], 1.0, &half, &opts).unwrap();
    assert_eq!(sol.events.len(), 1);
    assert_eq!(json_round_trip(&sol), sol);
}

#[test]
fn energy_ledger_and_method_round_trip() {
    let method = LedgerMethod::DiscreteGradient { h: 0.05 };
    assert_eq!(json_round_trip(&method), method);
    let x0 = DVector::from_vec(vec![0.1, 0.0]);
    let input = |t: f64| DVector::from_vec(vec![t.sin()]);
    let ledger = simulate_ledger(oscillator(), input, 0.0, &x0, 2.0, &method).unwrap();
    assert_eq!(json_round_trip(&ledger), ledger);
}

#[test]
fn model_json_rebuilds_the_model_through_its_constructors() {
    let sys = oscillator();
    let v = serde_json::to_value(&sys).unwrap();
    let m = |k: &str| serde_json::from_value::<DMatrix<f64>>(v[k].clone()).unwrap();
    let rebuilt = LinearPhs::new(
        m("q"),
        SkewSymmetric::new(m("j")).unwrap(),
        Dissipation::new(m("r")).unwrap(),
        m("g"),
    )
    .unwrap();
    assert_eq!(rebuilt, sys);
}

mod finite_numbers {
    use phs_core::ode::Tolerances;
    use proptest::prelude::*;

    fn config() -> ProptestConfig {
        ProptestConfig {
            cases: 256,
            // deterministic: fixed seed, no persistence files
            failure_persistence: None,
            rng_algorithm: prop::test_runner::RngAlgorithm::ChaCha,
            rng_seed: prop::test_runner::RngSeed::Fixed(0x5e7d_e5e7),
            ..ProptestConfig::default()
        }
    }

    /// Any finite f64: normal, subnormal, ±0 and the extremes.
    fn finite() -> impl Strategy<Value = f64> {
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

    proptest! {
        #![proptest_config(config())]

        /// The JSON text of every finite number reads back to the same bits (serde_json's
        /// shortest round-tripping output with its exact `float_roundtrip` parser), so the
        /// equality asserted by the round-trip tests is bitwise, not approximate.
        #[test]
        fn finite_fields_round_trip_bitwise(rtol in finite(), atol in finite()) {
            let t = Tolerances { rtol, atol };
            let back: Tolerances = serde_json::from_str(&serde_json::to_string(&t).unwrap()).unwrap();
            prop_assert_eq!(back.rtol.to_bits(), rtol.to_bits());
            prop_assert_eq!(back.atol.to_bits(), atol.to_bits());
        }
    }
}

/// Deserialise `T` from the JSON of `v` and return the error message (must fail).
fn rejection<T: serde::de::DeserializeOwned + std::fmt::Debug>(v: &serde_json::Value) -> String {
    serde_json::from_value::<T>(v.clone())
        .unwrap_err()
        .to_string()
}

#[test]
fn structure_types_deserialise_through_their_constructors() {
    let sys = oscillator();
    assert_eq!(json_round_trip(&sys), sys);
    let j = SkewSymmetric::new(DMatrix::from_row_slice(2, 2, &[0.0, 0.7, -0.7, 0.0])).unwrap();
    assert_eq!(json_round_trip(&j), j);
    let r = Dissipation::new(DMatrix::from_row_slice(2, 2, &[0.2, 0.1, 0.1, 0.3])).unwrap();
    assert_eq!(json_round_trip(&r), r);

    // A symmetric matrix is not a structure matrix J, a negative one is not a dissipation R.
    let sym = serde_json::to_value(DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 1.0, 0.0])).unwrap();
    assert!(rejection::<SkewSymmetric>(&sym).contains("skew-symmetric"));
    let neg = serde_json::to_value(DMatrix::from_row_slice(1, 1, &[-0.1])).unwrap();
    assert!(rejection::<Dissipation>(&neg).contains("positive semi-definite"));

    // LinearPhs: an input map g with the wrong number of rows; a J that is not skew.
    let mut v = serde_json::to_value(&sys).unwrap();
    v["g"] = serde_json::to_value(DMatrix::from_row_slice(3, 1, &[0.0, 1.0, 0.0])).unwrap();
    assert!(rejection::<LinearPhs>(&v).contains("`g rows`"));
    let mut v = serde_json::to_value(&sys).unwrap();
    v["j"] = sym;
    assert!(rejection::<LinearPhs>(&v).contains("skew-symmetric"));
}

#[test]
fn dirac_structure_deserialises_through_from_kernel() {
    let d = SkewSymmetric::new(DMatrix::from_row_slice(2, 2, &[0.0, 0.7, -0.7, 0.0])).unwrap();
    let ports = vec![Port::new("S", 1), Port::new("C", 1)];
    let dirac =
        DiracStructure::from_hybrid(ports, &[Causality::EffortIn, Causality::FlowIn], &d).unwrap();
    // from_kernel re-orthonormalises: the same subspace, the matrices up to round-off.
    assert!(json_round_trip(&dirac).same_subspace(&dirac));

    let mut v = serde_json::to_value(&dirac).unwrap();
    v["ports"][1]["name"] = "S".into();
    assert!(rejection::<DiracStructure>(&v).contains("port `S`: used twice"));
}
