//! The hexapod driven by a Hopf oscillator network: the tripod pattern locks inside the
//! hexapod from random oscillator states, the robot walks forward, and the hip targets the
//! servos follow are continuous with the analytic rate bound. The Matsuoka network drives it
//! too.

use std::f64::consts::TAU;

use hexapod_cpg::{
    CpgCommand, CpgParams, Gait, Hexapod, HexapodParams, HipMap, LEG_COUNT, LegConcept,
    OscillatorModel, RunOptions, RunOutcome,
};
use phs_core::ode::{Method, NoEvents, OdeSystem, Record, SolverOptions, solve};

/// CPG frequency (Hz) and fore-aft amplitude (rad) of the tests (the chapter's nominal
/// excitation).
const FREQ: f64 = 5.0;
const AMPLITUDE: f64 = 0.35;
/// Locking error (rad) after 1.5 s inside the hexapod: the diffusive Hopf coupling locks at a
/// rate of order N w = 30 1/s (all-to-all, w = 5), so the error is set by the integration
/// tolerance (rtol 1e-6); 1 mrad is the locking criterion of the CPG tests.
const LOCK_TOL: f64 = 1e-3;
/// Smallest forward velocity (m/s) that counts as walking: a tenth of the phase-driven
/// hexapod's nominal speed, far above the creep of the regularised friction.
const MIN_WALKING_SPEED: f64 = 0.1;
/// Finite-difference rates may exceed the analytic bound on the target rates only by the
/// integration error over one sampling interval (1e-8 rad / 5e-4 s) and round-off: 1e-3
/// relative.
const RATE_BOUND_SLACK: f64 = 1e-3;
/// A jump of size J shows as J/dt in the finite-difference rate and doubles when dt halves;
/// a bounded derivative gives the same maximum up to the sampling of its peak (5 %).
const HALVING_TOL: f64 = 0.05;

fn hopf_hexapod(concept: LegConcept) -> Hexapod {
    hexapod_with(concept, OscillatorModel::Hopf)
}

fn hexapod_with(concept: LegConcept, model: OscillatorModel) -> Hexapod {
    Hexapod::new(
        HexapodParams::new(concept),
        model,
        CpgParams::default(),
        CpgCommand::new(FREQ, AMPLITUDE, Gait::Tripod).unwrap(),
        HipMap::hexapod_default(),
    )
    .unwrap()
}

#[test]
fn hopf_tripod_locks_inside_the_hexapod_from_random_states() {
    let hex = hopf_hexapod(LegConcept::Slip);
    let range = hex.cpg_state_range();
    for seed in [1_u64, 2] {
        let mut x0 = hex.initial_state(0.001).unwrap();
        x0[range.clone()].copy_from_slice(&hex.cpg().random_initial_state(seed));
        let e0 = hex.cpg().locking_error(&x0[range.clone()]);
        assert!(
            e0 > 0.1,
            "seed {seed}: the random start is off the pattern ({e0} rad)"
        );
        let opts = SolverOptions::new(1e-6, 1e-8)
            .unwrap()
            .with_record(Record::Nothing);
        let sol = solve(Method::Dopri5, &hex, 0.0, &x0, 1.5, &NoEvents, &opts).unwrap();
        let e = hex.cpg().locking_error(&sol.last_state()[range.clone()]);
        assert!(
            e < LOCK_TOL,
            "seed {seed}: locking error {e} rad after 1.5 s"
        );
        // the amplitudes reach the command (Hopf limit cycle ρ = R)
        for o in hex.cpg().oscillators(1.5, &sol.last_state()[range.clone()]) {
            assert!((o.amplitude - AMPLITUDE).abs() < LOCK_TOL * AMPLITUDE);
        }
    }
}

#[test]
fn hopf_and_matsuoka_driven_tripods_walk_forward() {
    for (concept, model) in [
        (LegConcept::Slip, OscillatorModel::Hopf),
        (LegConcept::Insect, OscillatorModel::Hopf),
        (LegConcept::Slip, OscillatorModel::Matsuoka),
    ] {
        let hex = hexapod_with(concept, model);
        let r = hex
            .run(&RunOptions {
                duration: 1.0,
                settle: 0.5,
                ..RunOptions::default()
            })
            .unwrap();
        assert_eq!(r.outcome, RunOutcome::Completed, "{concept:?} {model:?}");
        let m = r.metrics.unwrap();
        assert!(
            m.forward_velocity > MIN_WALKING_SPEED,
            "{concept:?} {model:?}: v = {} m/s",
            m.forward_velocity
        );
        // the feet alternate between stance and swing (the running gait has flight phases)
        assert!(
            m.duty_factor > 0.0 && m.duty_factor < 1.0,
            "{concept:?}: β = {}",
            m.duty_factor
        );
    }
}

#[test]
fn hopf_hip_targets_are_continuous_along_the_run() {
    let hex = hopf_hexapod(LegConcept::Slip);
    let x0 = hex.initial_state(0.001).unwrap();
    // Started on the pattern the coupling vanishes: θ̇ = 2πν, ρ̇ = α ρ (1 − ρ²/R²) ≤
    // 2αR/(3√3). For the tripod (β = 1/2) the warped phase has rate φ̇_w = θ̇/(2β) = θ̇, so
    // |q̇_fa| ≤ |ρ̇| + ρ φ̇_w and |q̇_lift| ≤ λ (|ρ̇| + ρ φ̇_w) with λ = 1/2.
    let alpha = CpgParams::default().amplitude_gain;
    let rho_rate = 2.0 * alpha * AMPLITUDE / (3.0 * 3f64.sqrt());
    let bound = rho_rate + AMPLITUDE * TAU * FREQ;
    let duration = 1.0;
    let mut max_rate = [0.0; 2];
    for (pass, dt) in [1e-3, 5e-4].into_iter().enumerate() {
        let n = (duration / dt) as usize;
        let times: Vec<f64> = (1..=n).map(|k| dt * k as f64).collect();
        let opts = SolverOptions::new(1e-8, 1e-10)
            .unwrap()
            .with_record(Record::Times(times.clone()));
        let sol = solve(Method::Dopri5, &hex, 0.0, &x0, duration, &NoEvents, &opts).unwrap();
        let mut prev = hex.hip_targets(0.0, &x0);
        for (k, &t) in times.iter().enumerate() {
            let h = hex.hip_targets(t, sol.state(k));
            for i in 0..LEG_COUNT {
                assert!(h[i].fore_aft_rate.abs() <= bound * (1.0 + RATE_BOUND_SLACK));
                assert!(h[i].lift_rate.abs() <= bound * (1.0 + RATE_BOUND_SLACK));
                for d in [h[i].fore_aft - prev[i].fore_aft, h[i].lift - prev[i].lift] {
                    max_rate[pass] = f64::max(max_rate[pass], d.abs() / dt);
                }
            }
            prev = h;
        }
        assert!(
            max_rate[pass] <= bound * (1.0 + RATE_BOUND_SLACK),
            "dt = {dt}: {} > {bound} rad/s",
            max_rate[pass]
        );
    }
    assert!(
        (max_rate[1] - max_rate[0]).abs() <= HALVING_TOL * max_rate[0],
        "{max_rate:?}"
    );
    assert!(hex.dim() > hex.cpg().dim());
}
