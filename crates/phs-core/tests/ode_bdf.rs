//! The variable-order BDF (NDF form) against published references and exact solutions: the
//! stiff Robertson kinetics and Van der Pol μ = 1000, the harmonic oscillator's exact solution,
//! event location on its dense output, its order selection, and its work on a stiff linear
//! problem against the explicit method.

use approx::assert_relative_eq;
use phs_core::ode::test_models::{Harmonic, LinearDecay, Robertson, VanDerPol};
use phs_core::ode::{
    Bdf, Direction, EventFn, FnSystem, Method, NoEvents, Record, SolverOptions, StepOutcome,
    Stepper, StopReason, solve,
};

/// Robertson at t = 40 (Hairer & Wanner 1996, Sec. IV.10, computed to 10 digits):
/// x1 = 0.7158270687, x2 = 9.185534764e-6, x3 = 0.2841637457.
const ROBER_40: [f64; 3] = [0.715_827_068_7, 9.185_534_764e-6, 0.284_163_745_7];
/// At rtol = 1e-8 (atol 1e-14 below x2's scale) the global relative error is of the order of
/// rtol (measured 2.5e-8); 1e-6 allows the error growth of other platforms' rounding.
const ROBER_REL: f64 = 1e-6;

#[test]
fn robertson_matches_the_published_reference() {
    let opts = SolverOptions::new(1e-8, 1e-14)
        .unwrap()
        .with_record(Record::Nothing);
    let sol = solve(
        Method::Bdf,
        &Robertson,
        0.0,
        &[1.0, 0.0, 0.0],
        40.0,
        &NoEvents,
        &opts,
    )
    .unwrap();
    let x = sol.last_state();
    for i in 0..3 {
        assert_relative_eq!(x[i], ROBER_40[i], max_relative = ROBER_REL);
    }
    // Stiff: a few hundred steps (an explicit method needs ~10⁶ for the 3e7 rate).
    assert!(sol.stats.steps < 2000, "{:?}", sol.stats);
    // The Jacobian is kept over many steps.
    assert!(sol.stats.jac_evals * 5 < sol.stats.steps, "{:?}", sol.stats);
}

/// Van der Pol μ = 1000 at t = 2000 against the Test Set reference (as in ode_radau5.rs); at
/// rtol = 1e-9 the error amplification across the fast jumps (~1e2–1e4) leaves up to ~1e-5
/// (measured 3.6e-7).
#[test]
fn van_der_pol_mu_1000_matches_test_set_reference() {
    const VDP_REF: [f64; 2] = VanDerPol::TEST_SET_MU_1000_AT_2000;
    const VDP_REL: f64 = 1e-5;
    let opts = SolverOptions::new(1e-9, 1e-9)
        .unwrap()
        .with_max_steps(1_000_000)
        .unwrap()
        .with_record(Record::Nothing);
    let sol = solve(
        Method::Bdf,
        &VanDerPol { mu: 1000.0 },
        0.0,
        &[2.0, 0.0],
        2000.0,
        &NoEvents,
        &opts,
    )
    .unwrap();
    let x = sol.last_state();
    for i in 0..2 {
        assert_relative_eq!(x[i], VDP_REF[i], max_relative = VDP_REL);
    }
}

/// Non-stiff accuracy: the harmonic oscillator over ~3 periods at rtol = 1e-10 (global error
/// ≈ 10–100 rtol for a multistep method over O(10³) steps: 1e-7).
#[test]
fn harmonic_oscillator_matches_its_exact_solution_and_raises_the_order() {
    const GLOBAL: f64 = 1e-7;
    let sys = Harmonic { omega: 1.0 };
    let opts = SolverOptions::new(1e-10, 1e-12).unwrap();
    let mut s = Bdf::new(sys, NoEvents, 0.0, &[1.0, 0.0], 20.0, &opts).unwrap();
    let mut max_order = 1;
    while s.step().unwrap() != StepOutcome::ReachedEnd {
        max_order = max_order.max(s.order());
        let exact = sys.exact(s.t(), [1.0, 0.0]);
        assert!((s.x()[0] - exact[0]).abs() < GLOBAL, "t = {}", s.t());
        assert!((s.x()[1] - exact[1]).abs() < GLOBAL, "t = {}", s.t());
        // Dense output at the middle of the step against the exact solution.
        let tm = 0.5 * (s.last_step_start() + s.t());
        let mut xm = [0.0; 2];
        s.interpolate(tm, &mut xm);
        let em = sys.exact(tm, [1.0, 0.0]);
        assert!((xm[0] - em[0]).abs() < 10.0 * GLOBAL, "dense at {tm}");
    }
    // At tight tolerance on a smooth problem the order rises to the maximum.
    assert_eq!(max_order, 5);
}

/// A ball dropped from 1 m (g = 9.81 m/s²): the ground is met at √(2/g) s; the event time is
/// located on the dense output to the integration accuracy (rtol 1e-10: 1e-8 s).
#[test]
fn events_are_located_on_the_dense_output() {
    const EVENT_T: f64 = 1e-8;
    let g = 9.81;
    let ball = FnSystem::new(2, move |_t: f64, x: &[f64], dx: &mut [f64]| {
        dx[0] = x[1];
        dx[1] = -g;
    });
    let ground = EventFn::new(Direction::Falling, |_t: f64, x: &[f64]| x[0]);
    let opts = SolverOptions::new(1e-10, 1e-12).unwrap();
    let sol = solve(Method::Bdf, &ball, 0.0, &[1.0, 0.0], 2.0, &ground, &opts).unwrap();
    let StopReason::Event { index: 0, t } = sol.stop else {
        panic!("{:?}", sol.stop)
    };
    assert!((t - (2.0 / g).sqrt()).abs() < EVENT_T, "t = {t}");
    // Continuing after the event restarts the history there and keeps integrating.
    let mut s = Bdf::new(&ball, &ground, 0.0, &[1.0, 0.0], 2.0, &opts).unwrap();
    let mut events = 0;
    loop {
        match s.step().unwrap() {
            StepOutcome::Event { .. } => events += 1,
            StepOutcome::ReachedEnd => break,
            StepOutcome::Step => {}
        }
    }
    assert_eq!(events, 1);
    // Free fall after the event: x(2) = 1 − g·2²/2.
    assert!((s.x()[0] - (1.0 - 0.5 * g * 4.0)).abs() < 1e-6);
}

/// Rates 1 and 1e6 1/s over 1 s: the explicit method is held to h ≲ 3.3e-6 s by stability
/// (≈ 3e5 steps); BDF needs a few hundred. Both end at the exact solution within rtol.
#[test]
fn bdf_is_not_stability_limited_on_a_stiff_linear_problem() {
    let sys = LinearDecay {
        rates: vec![1.0, 1e6],
    };
    let opts = SolverOptions::new(1e-6, 1e-10)
        .unwrap()
        .with_max_steps(10_000_000)
        .unwrap()
        .with_record(Record::Nothing);
    let bdf = solve(Method::Bdf, &sys, 0.0, &[1.0, 1.0], 1.0, &NoEvents, &opts).unwrap();
    let dp = solve(
        Method::Dopri5,
        &sys,
        0.0,
        &[1.0, 1.0],
        1.0,
        &NoEvents,
        &opts,
    )
    .unwrap();
    assert!(
        bdf.stats.steps * 100 < dp.stats.steps,
        "{:?} vs {:?}",
        bdf.stats,
        dp.stats
    );
    // rtol 1e-6: the slow component to 1e-5 relative.
    assert_relative_eq!(bdf.last_state()[0], (-1.0f64).exp(), max_relative = 1e-5);
    assert!(bdf.last_state()[1].abs() < 1e-9);
}
