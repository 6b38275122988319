//! The default work budget of a hexapod run, and the checked entry points of the hot paths.
//!
//! * `Hexapod::run` with the *default* `RunOptions` budget (100 000 steps per simulated
//!   second, at most 200 000): a leg stiffness of 10¹² N/m (which needs millions of steps per
//!   simulated second) ends in a typed `TooManySteps` after `RunOptions::step_budget` steps;
//!   the property cases (leg stiffness 10²…10¹², 0.02 s) are each bounded by 2000 steps.
//! * `try_kinematics`, `try_passive_torques`, `try_forward_dynamics`, `Hexapod::try_feet`,
//!   `try_hip_targets`, `try_ledger`: a state of the wrong length is an `Error::DimensionMismatch`.

use hexapod_cpg::{Error, Hexapod, HexapodParams, HipMap, LegConcept, RunOptions};
use nalgebra::Vector6;
use phs_core::ode::OdeSystem;
use proptest::prelude::*;

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        // deterministic: fixed seed, no persistence files
        failure_persistence: None,
        rng_algorithm: prop::test_runner::RngAlgorithm::ChaCha,
        rng_seed: prop::test_runner::RngSeed::Fixed(0x00ba_d9e7),
        ..ProptestConfig::default()
    }
}

fn hexapod(concept: LegConcept, leg_stiffness: f64) -> Hexapod {
    let mut p = HexapodParams::new(concept);
    p.leg_stiffness = leg_stiffness;
    Hexapod::tripod(
        p,
        Hexapod::NOMINAL_FREQUENCY_HZ,
        Hexapod::NOMINAL_AMPLITUDE_RAD,
        HipMap::hexapod_default(),
    )
    .unwrap()
}

#[test]
fn default_budget_scales_with_the_duration_and_is_capped() {
    let d = RunOptions::default();
    assert_eq!(d.step_budget(), d.max_steps);
    let short = RunOptions {
        duration: 0.5,
        settle: 0.1,
        ..RunOptions::default()
    };
    assert_eq!(short.step_budget(), 50_000);
    let long = RunOptions {
        duration: 1000.0,
        ..RunOptions::default()
    };
    assert_eq!(long.step_budget(), d.max_steps);
    let bad = RunOptions {
        max_steps_per_second: 0.0,
        ..RunOptions::default()
    };
    assert!(matches!(
        bad.validate(),
        Err(Error::NonPositive {
            name: "max_steps_per_second",
            ..
        })
    ));
}

/// 0.2 s of a hexapod whose legs have a stiffness of 10¹² N/m ran for 204 s within the
/// former budget of 2·10⁶ steps; with the default budget it stops after 20 000 steps (about
/// 5 s); 0.05 s here, 5000 steps.
#[test]
fn a_stiff_leg_exhausts_the_default_budget() {
    let hex = hexapod(LegConcept::Knee, 1e12);
    let opts = RunOptions {
        duration: 0.05,
        settle: 0.02,
        ..RunOptions::default()
    };
    match hex.run(&opts) {
        Err(Error::Phs(phs_core::Error::TooManySteps { max_steps, t })) => {
            assert_eq!(max_steps, 5_000);
            assert!(t < 0.05);
        }
        other => panic!("expected the step budget error, got {other:?}"),
    }
}

#[test]
fn checked_entry_points_reject_wrong_lengths() {
    let hex = hexapod(LegConcept::Insect, 3000.0);
    let x = hex.initial_state(0.001).unwrap();
    let mb = hex.multibody();
    let (nq, nv, n) = (mb.nq(), mb.nv(), mb.joint_count());
    let pos = &x[..nq];
    let vel = &x[nq..nq + nv];
    // the checked forms agree with the unchecked ones on valid input
    assert_eq!(hex.try_feet(&x).unwrap(), hex.feet(&x));
    assert_eq!(hex.try_ledger(0.0, &x).unwrap(), hex.ledger(0.0, &x));
    assert_eq!(
        hex.try_hip_targets(0.0, &x).unwrap(),
        hex.hip_targets(0.0, &x)
    );
    let kin = mb.try_kinematics(pos, vel).unwrap();
    assert_eq!(kin.pose, mb.kinematics(pos, vel).pose);
    let mut tau = vec![0.0; n];
    mb.try_passive_torques(pos, vel, &mut tau).unwrap();
    let mut acc = vec![0.0; nv];
    let f_ext = vec![Vector6::zeros(); n + 1];
    mb.try_forward_dynamics(pos, vel, &tau, &f_ext, &mut acc)
        .unwrap();
    assert!(acc.iter().all(|a| a.is_finite()));
    let dim = hex.dim();
    let dimension = |e: Error, what: &str| {
        assert!(
            matches!(e, Error::DimensionMismatch { name, .. } if name == what),
            "{e:?}"
        );
    };
    for len in [0, 1, dim - 1, dim + 1] {
        let y = vec![0.0; len];
        dimension(hex.try_feet(&y).unwrap_err(), "hexapod state");
        dimension(hex.try_ledger(0.0, &y).unwrap_err(), "hexapod state");
        dimension(hex.try_hip_targets(0.0, &y).unwrap_err(), "hexapod state");
    }
    dimension(mb.try_kinematics(&pos[1..], vel).unwrap_err(), "position");
    dimension(mb.try_kinematics(pos, &vel[1..]).unwrap_err(), "velocity");
    dimension(
        mb.try_passive_torques(pos, vel, &mut tau[1..]).unwrap_err(),
        "tau",
    );
    dimension(
        mb.try_forward_dynamics(pos, vel, &tau, &f_ext[1..], &mut acc)
            .unwrap_err(),
        "f_ext",
    );
    dimension(
        mb.try_forward_dynamics(pos, vel, &tau, &f_ext, &mut acc[1..])
            .unwrap_err(),
        "acceleration",
    );
}

proptest! {
    #![proptest_config(config(4))]

    /// Default budget (2000 steps for 0.02 s): every leg stiffness from soft to absurdly
    /// stiff gives a completed run, a fall, or a typed integrator error.
    #[test]
    fn runs_with_the_default_budget_return(exponent in 2.0..12.0f64, concept in 0usize..3) {
        let hex = hexapod(LegConcept::ALL[concept], 10f64.powf(exponent));
        let opts = RunOptions { duration: 0.02, settle: 0.01, ..RunOptions::default() };
        prop_assert_eq!(opts.step_budget(), 2000);
        match hex.run(&opts) {
            Ok(r) => {
                prop_assert!(r.steps <= 2000);
                prop_assert!(r.samples.iter().all(|s| s.position.iter().all(|v| v.is_finite())));
            }
            Err(Error::Phs(e)) => prop_assert!(
                matches!(e, phs_core::Error::TooManySteps { max_steps: 2000, .. }
                    | phs_core::Error::StepSizeUnderflow { .. }
                    | phs_core::Error::NonFiniteState { .. }),
                "{e:?}"
            ),
            Err(e) => prop_assert!(false, "unexpected error {e:?}"),
        }
    }
}
