//! Radau IIA 5 on the stiff Van der Pol oscillator at μ = 1000 against the published reference
//! (analytic and finite-difference Jacobians) and against DOPRI5's stability-limited step
//! count. The tests shared with DOPRI5 (analytic solutions, order, events, errors) are in
//! `ode_methods.rs`.

use approx::assert_abs_diff_eq;
use phs_core::ode::test_models::{VanDerPol, WithFdJacobian};
use phs_core::ode::{Dopri5, Method, NoEvents, Record, SolverOptions, StepOutcome, Stepper, solve};

/// Van der Pol μ = 1000 at t = 2000 vs the Test Set reference: relative error allowed at
/// rtol = 1e-10. Near the fast jumps the global error is amplified by ~10³–10⁴ over the local
/// tolerance (the Test Set reports ≈ 7–9 significant digits for RADAU5 at tol = 1e-10).
const VDP_REL_TOL: f64 = 1e-5;

/// Both methods at rtol = atol = 1e-6 on the slow manifold of Van der Pol (μ = 1000), where
/// |y| ~ 2: global errors ~1e-4; 1e-3 compares "same trajectory", not accuracy.
const SLOW_MANIFOLD_TOL: f64 = 1e-3;
/// Stiff relaxation at rtol = 1e-10: event time from the order-3 dense output to ~1e-9
/// relative, state at the event and at the end to the tolerance scale (~1e-10·2).
const RELAXATION_TOL: f64 = 1e-8;
/// The end state x = 2 on the slow manifold after large steps: ~atol + rtol·2.
const RELAXATION_END_TOL: f64 = 1e-9;

// Van der Pol y'' − μ (1 − y²) y' + y = 0 in the unscaled form of the Test Set for IVP
// solvers (Mazzia & Magherini, problem VDPOL): x = (y, y'), x(0) = (2, 0), t ∈ [0, 2000] s;
// the shared model `test_models::VanDerPol` (analytic Jacobian) and the same with a
// finite-difference Jacobian.

/// Test Set for IVP Solvers (problem VDPOL, μ = 1000): reference solution at t = 2000.
const VDP_REF: [f64; 2] = VanDerPol::TEST_SET_MU_1000_AT_2000;

#[test]
fn van_der_pol_mu_1000_matches_test_set_reference() {
    let opts = SolverOptions::new(1e-10, 1e-10)
        .unwrap()
        .with_record(Record::Nothing);
    let sys = VanDerPol { mu: 1000.0 };
    for analytic_jacobian in [true, false] {
        let sol = if analytic_jacobian {
            solve(
                Method::Radau5,
                &sys,
                0.0,
                &[2.0, 0.0],
                2000.0,
                &NoEvents,
                &opts,
            )
        } else {
            let fd = WithFdJacobian(sys);
            solve(
                Method::Radau5,
                &fd,
                0.0,
                &[2.0, 0.0],
                2000.0,
                &NoEvents,
                &opts,
            )
        }
        .unwrap();
        let x = sol.last_state();
        for i in 0..2 {
            let rel = (x[i] - VDP_REF[i]).abs() / VDP_REF[i].abs();
            assert!(
                rel < VDP_REL_TOL,
                "component {i}: {} vs {} (rel {rel:e}), {:?}",
                x[i],
                VDP_REF[i],
                sol.stats
            );
        }
        // Stiffness: the explicit stability limit is h ≲ 3/μ·… ≈ 1e-3 s over 2000 s (≥ 10⁶
        // steps); the implicit method needs a few thousand.
        assert!(sol.stats.steps < 20_000, "{:?}", sol.stats);
    }
}

#[test]
fn dopri5_is_stability_limited_on_the_stiff_van_der_pol() {
    // Same problem, short horizon: the explicit method needs orders of magnitude more steps.
    let sys = VanDerPol { mu: 1000.0 };
    let opts = SolverOptions::new(1e-6, 1e-6)
        .unwrap()
        .with_record(Record::Nothing);
    let implicit = solve(
        Method::Radau5,
        &sys,
        0.0,
        &[2.0, 0.0],
        50.0,
        &NoEvents,
        &opts,
    )
    .unwrap();
    let mut explicit = Dopri5::new(&sys, NoEvents, 0.0, &[2.0, 0.0], 50.0, &opts).unwrap();
    while explicit.step().unwrap() != StepOutcome::ReachedEnd {}
    assert!(
        explicit.stats().steps > 50 * implicit.stats.steps,
        "explicit {:?} vs implicit {:?}",
        explicit.stats(),
        implicit.stats
    );
    // Both on the slow manifold: same y(50) to the tolerance scale.
    assert_abs_diff_eq!(
        explicit.x()[0],
        implicit.last_state()[0],
        epsilon = SLOW_MANIFOLD_TOL
    );
}

#[test]
fn stiff_relaxation_event_time_is_analytic() {
    // x' = −λ (x − 2), x(0) = 0: x = 2 (1 − e^(−λt)) rises through 1 at t = ln 2 / λ.
    // λ = 1e4: stiff for any step much larger than 1e-4 s.
    use phs_core::ode::{Direction, EventFn, FnSystem, StopReason};
    const LAMBDA: f64 = 1e4;
    let sys = FnSystem::new(1, |_t: f64, x: &[f64], dx: &mut [f64]| {
        dx[0] = -LAMBDA * (x[0] - 2.0)
    });
    let half = EventFn::new(Direction::Rising, |_t: f64, x: &[f64]| x[0] - 1.0);
    let opts = SolverOptions::new(1e-10, 1e-12).unwrap();
    let sol = solve(Method::Radau5, &sys, 0.0, &[0.0], 1.0, &half, &opts).unwrap();
    let StopReason::Event { index, t } = sol.stop else {
        panic!("no event: {:?}", sol.stop)
    };
    assert_eq!(index, 0);
    // Event time to ~1e-8 relative: dense output (order 3) at rtol = 1e-10.
    let exact = 2f64.ln() / LAMBDA;
    assert!((t - exact).abs() < RELAXATION_TOL * exact, "{t} vs {exact}");
    assert!((sol.last_state()[0] - 1.0).abs() < RELAXATION_TOL);
    // Continue to the end: on the slow manifold x = 2 with large steps.
    let sol = solve(
        Method::Radau5,
        &sys,
        0.0,
        &[0.0],
        1.0,
        &phs_core::ode::NoEvents,
        &opts,
    )
    .unwrap();
    assert!((sol.last_state()[0] - 2.0).abs() < RELAXATION_END_TOL);
    assert!(sol.stats.steps < 200, "{:?}", sol.stats);
}

/// Robertson's chemical kinetics (Hairer & Wanner 1996, §IV.1, eq. 1.4), stiffness ratio ~1e11:
/// y1' = −0.04 y1 + 1e4 y2 y3,  y2' = 0.04 y1 − 1e4 y2 y3 − 3e7 y2²,  y3' = 3e7 y2².
#[test]
fn robertson_matches_reference_and_conserves_mass() {
    use phs_core::ode::FnSystem;
    let rober = FnSystem::new(3, |_t: f64, y: &[f64], d: &mut [f64]| {
        d[0] = -0.04 * y[0] + 1e4 * y[1] * y[2];
        d[2] = 3e7 * y[1] * y[1];
        d[1] = -d[0] - d[2];
    });
    // Reference at t = 40 s as printed by the ODEPACK (DLSODE) and SUNDIALS (cvRoberts_dns)
    // demonstration programs, which run at rtol = 1e-4: that is the accuracy we can ask for.
    // (The 5-digit table in diffsol's test models, 9.1838e-6 for y2, differs from both in the 4th
    // digit; we do not use it.)
    const REF_40: [f64; 3] = [7.158271e-1, 9.185535e-6, 2.841637e-1];
    const REF_REL: f64 = 1e-4;
    /// Mass y1 + y2 + y3 = 1 is a linear invariant, kept by any Runge–Kutta method up to the
    /// Newton/round-off error.
    const MASS_TOL: f64 = 1e-12;
    let opts = SolverOptions::new(1e-8, 1e-12)
        .unwrap()
        .with_record(Record::Nothing);
    let sol = solve(
        Method::Radau5,
        &rober,
        0.0,
        &[1.0, 0.0, 0.0],
        40.0,
        &NoEvents,
        &opts,
    )
    .unwrap();
    let y = sol.last_state();
    for i in 0..3 {
        assert!(
            (y[i] - REF_40[i]).abs() <= REF_REL * REF_40[i],
            "y{i} = {} vs {}",
            y[i],
            REF_40[i]
        );
    }
    assert!((y.iter().sum::<f64>() - 1.0).abs() < MASS_TOL);
    assert!(sol.stats.steps < 1000, "{:?}", sol.stats);
}
