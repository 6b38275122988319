//! Inputs of the wrong size are typed `DimensionMismatch` errors (with the expected and the
//! received size), never panics: every public entry point that takes a vector of the design's
//! internal degrees of freedom or springs, for lengths 0…6 around the design's own.

use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;
use vsa_designs::{
    Antagonistic, Configuration, DatasheetSpec, Error, QuadraticSpringParams, VsaDesign, datasheet,
    equilibrium_position, m_frame, power_flows,
};

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        // deterministic: fixed seed, no persistence files
        failure_persistence: None,
        rng_algorithm: prop::test_runner::RngAlgorithm::ChaCha,
        rng_seed: prop::test_runner::RngSeed::Fixed(0x000d_15e5),
        ..ProptestConfig::default()
    }
}

fn design() -> Antagonistic {
    Antagonistic::new(QuadraticSpringParams::report_d5_1()).unwrap()
}

fn is_mismatch(e: &Error, what: &str, want: usize, len: usize) -> bool {
    matches!(e, Error::DimensionMismatch { name, expected, got }
        if *name == what && *expected == want && *got == len)
}

proptest! {
    #![proptest_config(config(48))]

    #[test]
    fn wrong_lengths_are_dimension_mismatches(len in 0usize..=6, v in -1.0..1.0f64) {
        let d = design();
        let n = d.dims().dof; // 2
        let m = d.dims().springs; // 2
        let c = d.configuration_at(0.5, 0.4, 0.05).unwrap();
        let vec = DVector::from_element(len, v);
        // q̇ of the wrong length
        match power_flows(&d, &c, &vec) {
            Ok(_) => prop_assert_eq!(len, n),
            Err(e) if len != n => prop_assert!(is_mismatch(&e, "q_dot", n, len), "{e:?}"),
            Err(e) => prop_assert!(!matches!(e, Error::DimensionMismatch { .. }), "{e:?}"),
        }
        // a configuration with the wrong number of q, through every evaluation
        let wrong = Configuration::new(&vec![0.5; len], 0.0).unwrap();
        if len != n {
            for e in [
                d.evaluate(&wrong).unwrap_err(),
                d.force(&wrong).unwrap_err(),
                d.stiffness(&wrong).unwrap_err(),
                equilibrium_position(&d, &wrong).unwrap_err(),
            ] {
                prop_assert!(is_mismatch(&e, "q", n, len), "{e:?}");
            }
        }
        // spring states of the wrong length
        if len != m {
            let e = d.effort_and_metric(&vec).unwrap_err();
            prop_assert!(is_mismatch(&e, "s", m, len), "{e:?}");
        }
        // a displacement of the wrong length
        if len != n {
            let e = c.displaced(&vec, 0.0).unwrap_err();
            prop_assert!(is_mismatch(&e, "dq", n, len), "{e:?}");
        }
        // a metric that is not m × m for B of length m
        let b = DVector::from_element(m, 1.0);
        let metric = DMatrix::<f64>::identity(len, m);
        if len != m {
            let e = m_frame(&metric, &b).unwrap_err();
            prop_assert!(is_mismatch(&e, "metric rows", m, len), "{e:?}");
        }
        // a datasheet box with the wrong number of ranges
        if len != n {
            let spec = DatasheetSpec {
                q_box: vec![(0.2, 1.0); len], grid: 3, r_guess: 0.0, held_load: 0.0,
                presets: 2, max_deflection: 0.1, curve_points: 3, path_points: 4,
            };
            let e = datasheet(&d, &spec).unwrap_err();
            prop_assert!(is_mismatch(&e, "q_box", n, len), "{e:?}");
        }
    }
}
