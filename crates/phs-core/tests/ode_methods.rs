//! Tests shared by the adaptive methods (Dormand–Prince 5(4) and Radau IIA 5): accuracy on
//! analytic solutions, convergence order, dense output, event location on the analytic
//! bouncing ball, the restart rule, and typed errors. Each test runs every [`Method`] with the
//! tolerances of its [`Case`].

use approx::assert_abs_diff_eq;
use nalgebra::{DMatrix, SVector};
use phs_core::Error;
use phs_core::ode::{
    Direction, Dopri5, EventFn, EventFunctions, FnSystem, Method, NoEvents, OdeSystem, Radau5,
    Record, SolverOptions, StepOutcome, Stepper, StopReason, solve,
};

/// Global error allowed at rtol = 1e-10 over ~6 periods of an oscillator: error accumulates
/// over O(10) periods, so a factor ~100 over the tolerance.
const TIGHT_GLOBAL: f64 = 1e-8;

/// Event times of cos t = 0 at rtol = 1e-10 through the stepper interface: global error
/// ~1e-9 after one period, root to ulps on the dense output: 1e-8.
const STEPPER_EVENT_TOL: f64 = 1e-8;

/// x' = x² blows up at t = 1; at rtol = 1e-8 the solvers give up within ~1e-4 of it (the
/// step size collapses as x grows like 1/(1 − t)): 1e-3 says "at the singularity".
const BLOW_UP_TIME_TOL: f64 = 1e-3;

/// Per-method test parameters, each with its reason.
struct Case {
    method: Method,
    /// rtol of the dense-output test and the relative error allowed there: DOPRI5's dense
    /// output has order 4 (the solution 5), error ~10·rtol; Radau5's is the collocation
    /// polynomial (order 3 between nodes), so a tighter rtol for the same bound.
    dense_rtol: f64,
    dense_rel: f64,
    /// Fixed step sizes (h, h/2) of the order test, in the asymptotic range of each method.
    order_h: f64,
    /// Event-time accuracy on the bouncing ball at rtol = 1e-12: the root is located to a few
    /// ulps on the dense output, whose own error is ~1e-11 (DOPRI5, order 4) or ~1e-10
    /// (Radau5, order 3).
    event_time_tol: f64,
    /// Impact velocity accuracy (dense output of the velocity, same orders).
    event_state_tol: f64,
}

const CASES: [Case; 2] = [
    Case {
        method: Method::Dopri5,
        dense_rtol: 1e-9,
        dense_rel: 1e-7,
        order_h: 0.1,
        event_time_tol: 1e-10,
        event_state_tol: 1e-9,
    },
    Case {
        method: Method::Radau5,
        dense_rtol: 1e-10,
        dense_rel: 1e-7,
        order_h: 0.2,
        event_time_tol: 1e-9,
        event_state_tol: 1e-8,
    },
];

/// A stepper of `method` as a trait object.
fn stepper<'a, S: OdeSystem<Error = Error> + 'a, E: EventFunctions + 'a>(
    method: Method,
    sys: S,
    events: E,
    t0: f64,
    x0: &[f64],
    t_end: f64,
    opts: &SolverOptions,
) -> Box<dyn Stepper<Error = Error> + 'a> {
    match method {
        Method::Dopri5 => Box::new(Dopri5::new(sys, events, t0, x0, t_end, opts).unwrap()),
        Method::Radau5 => Box::new(Radau5::new(sys, events, t0, x0, t_end, opts).unwrap()),
        other => panic!("no stepper for {other:?}"),
    }
}

/// Harmonic oscillator x'' = −ω² x in a fixed-size (stack) state, with an analytic Jacobian.
struct Oscillator {
    omega: f64,
}
type State2 = SVector<f64, 2>;
impl OdeSystem for Oscillator {
    type Workspace = ();
    type Error = Error;
    fn dim(&self) -> usize {
        2
    }
    fn workspace(&self) {}
    fn rhs(&self, _t: f64, x: &[f64], dxdt: &mut [f64], _ws: &mut ()) -> Result<(), Error> {
        let x = State2::from_column_slice(x);
        let f = State2::new(x[1], -self.omega * self.omega * x[0]);
        dxdt.copy_from_slice(f.as_slice());
        Ok(())
    }
    fn jacobian(
        &self,
        _t: f64,
        _x: &[f64],
        jac: &mut DMatrix<f64>,
        _ws: &mut (),
    ) -> Result<(), Error> {
        // column-major [[0, 1], [−ω², 0]]
        jac.copy_from_slice(&[0.0, -self.omega * self.omega, 1.0, 0.0]);
        Ok(())
    }
}

#[test]
fn harmonic_oscillator_matches_analytic_solution() {
    let omega = 2.0;
    let opts = SolverOptions::new(1e-10, 1e-12).unwrap();
    for case in &CASES {
        let sol = solve(
            case.method,
            &Oscillator { omega },
            0.0,
            &[1.0, 0.0],
            20.0,
            &NoEvents,
            &opts,
        )
        .unwrap();
        assert_eq!(sol.stop, StopReason::ReachedEnd);
        assert_eq!(sol.t_final, 20.0);
        for (t, x) in sol.iter() {
            assert_abs_diff_eq!(x[0], (omega * t).cos(), epsilon = TIGHT_GLOBAL);
            assert_abs_diff_eq!(x[1], -omega * (omega * t).sin(), epsilon = TIGHT_GLOBAL);
        }
        // Sanity on the work: 20 s at ω = 2 is ~6 periods; a 5th-order method needs hundreds
        // to a few thousand steps at 1e-10, not tens of thousands.
        assert!(
            sol.stats.steps > 50 && sol.stats.steps < 5000,
            "{:?} {:?}",
            case.method,
            sol.stats
        );
    }
}

#[test]
fn exponential_decay_and_dense_output() {
    let lambda = 1.5;
    let sys = FnSystem::new(1, move |_t: f64, x: &[f64], dx: &mut [f64]| {
        dx[0] = -lambda * x[0]
    });
    let times: Vec<f64> = (0..=40).map(|i| 0.1 * f64::from(i)).collect();
    for case in &CASES {
        let opts = SolverOptions::new(case.dense_rtol, 1e-14)
            .unwrap()
            .with_record(Record::Times(times.clone()));
        let sol = solve(case.method, &sys, 0.0, &[3.0], 4.0, &NoEvents, &opts).unwrap();
        assert_eq!(sol.t, times);
        for (t, x) in sol.iter() {
            let exact = 3.0 * (-lambda * t).exp();
            assert!(
                (x[0] - exact).abs() <= case.dense_rel * exact,
                "{:?}: t={t} x={} exact={exact}",
                case.method,
                x[0]
            );
        }
    }
}

#[test]
fn convergence_order_is_five_on_decay() {
    // Fixed steps (huge tolerance + h_max) isolate the method's order: the error of x(1) for
    // x' = −x must scale as h⁵ (ratio 2⁵ = 32 when h halves). DOPRI5 has order 5; Radau IIA
    // with 3 stages is superconvergent of order 2s − 1 = 5 at the step points.
    let sys = FnSystem::new(1, |_t: f64, x: &[f64], dx: &mut [f64]| dx[0] = -x[0]);
    for case in &CASES {
        let err = |h: f64| {
            let opts = SolverOptions::new(1.0, 1.0)
                .unwrap()
                .with_h_initial(h)
                .unwrap()
                .with_h_max(h)
                .unwrap()
                .with_record(Record::Nothing);
            let sol = solve(case.method, &sys, 0.0, &[1.0], 1.0, &NoEvents, &opts).unwrap();
            assert_eq!(sol.stats.rejected, 0, "{:?}", case.method);
            (sol.last_state()[0] - (-1.0f64).exp()).abs()
        };
        let (e1, e2) = (err(case.order_h), err(0.5 * case.order_h));
        let order = (e1 / e2).log2();
        // Asymptotic order 5 (local 6); ±0.3 for the pre-asymptotic regime.
        assert!(
            (order - 5.0).abs() < 0.3,
            "{:?}: observed order {order} (e1={e1:e}, e2={e2:e})",
            case.method
        );
    }
}

/// Bouncing ball: height y, velocity v, y'' = −g; bounces with restitution e.
/// Analytic impact times from y0 = 1 m at rest: t1 = sqrt(2 y0/g), then intervals
/// 2 e^k v1 / g with v1 = g t1.
#[test]
fn bouncing_ball_event_times_match_analytic() {
    const G: f64 = 9.81;
    const E: f64 = 0.8;
    let ball = FnSystem::new(2, |_t: f64, x: &[f64], dx: &mut [f64]| {
        dx[0] = x[1];
        dx[1] = -G;
    });
    let ground = EventFn::new(Direction::Falling, |_t: f64, x: &[f64]| x[0]);
    let opts = SolverOptions::new(1e-12, 1e-14).unwrap();
    for case in &CASES {
        let mut s = stepper(case.method, ball, ground, 0.0, &[1.0, 0.0], 10.0, &opts);
        let t1 = (2.0 / G).sqrt();
        let mut expected = t1;
        let mut v_impact = G * t1;
        let mut bounces = 0;
        while bounces < 8 {
            match s.step().unwrap() {
                StepOutcome::Step => {}
                StepOutcome::Event { index, t } => {
                    assert_eq!(index, 0);
                    assert_abs_diff_eq!(t, expected, epsilon = case.event_time_tol);
                    let hit = s.last_events().last().unwrap();
                    assert_eq!(hit.direction, Direction::Falling);
                    assert!(hit.terminal);
                    assert_abs_diff_eq!(hit.x[1], -v_impact, epsilon = case.event_state_tol);
                    // Reset map: put the ball exactly on the ground, reverse the velocity.
                    let v = -E * s.x()[1];
                    s.reset(t, &[0.0, v]).unwrap();
                    expected += 2.0 * v / G;
                    v_impact = v;
                    bounces += 1;
                }
                StepOutcome::ReachedEnd => panic!("reached end after {bounces} bounces"),
            }
        }
    }
}

#[test]
fn continuing_after_terminal_event_does_not_retrigger() {
    let osc = Oscillator { omega: 1.0 };
    let ev = EventFn::new(Direction::Either, |_t: f64, x: &[f64]| x[0]);
    let opts = SolverOptions::new(1e-10, 1e-12).unwrap();
    for case in &CASES {
        let mut s = stepper(case.method, &osc, ev, 0.0, &[1.0, 0.0], 7.0, &opts);
        let mut times = Vec::new();
        loop {
            match s.step().unwrap() {
                StepOutcome::Event { t, .. } => times.push(t),
                StepOutcome::Step => {}
                StepOutcome::ReachedEnd => break,
            }
        }
        // cos t = 0 at π/2 + kπ: 1.571, 4.712 in [0, 7].
        assert_eq!(times.len(), 2, "{:?}: {times:?}", case.method);
        assert_abs_diff_eq!(
            times[0],
            std::f64::consts::FRAC_PI_2,
            epsilon = STEPPER_EVENT_TOL
        );
        assert_abs_diff_eq!(
            times[1],
            1.5 * std::f64::consts::PI,
            epsilon = STEPPER_EVENT_TOL
        );
        // Idempotent end.
        assert_eq!(s.step().unwrap(), StepOutcome::ReachedEnd);
        assert_eq!(s.t(), 7.0);
    }
}

#[test]
fn blow_up_and_budget_are_typed_errors() {
    // x' = x² from x0 = 1 blows up at t = 1.
    let blow = FnSystem::new(1, |_t: f64, x: &[f64], dx: &mut [f64]| dx[0] = x[0] * x[0]);
    let nan = FnSystem::new(1, |_t: f64, _x: &[f64], dx: &mut [f64]| dx[0] = f64::NAN);
    let opts = SolverOptions::new(1e-8, 1e-10).unwrap();
    let few = SolverOptions::new(1e-12, 1e-14)
        .unwrap()
        .with_max_steps(5)
        .unwrap();
    for case in &CASES {
        let r = solve(case.method, &blow, 0.0, &[1.0], 2.0, &NoEvents, &opts);
        assert!(
            matches!(
                r,
                Err(Error::StepSizeUnderflow { .. }
                    | Error::NonFiniteState { .. }
                    | Error::TooManySteps { .. })
            ),
            "{r:?}"
        );
        if let Err(Error::StepSizeUnderflow { t, .. } | Error::NonFiniteState { t, .. }) = r {
            assert!(
                (t - 1.0).abs() < BLOW_UP_TIME_TOL,
                "{:?} stopped at {t}",
                case.method
            );
        }
        assert!(matches!(
            solve(case.method, &nan, 0.0, &[1.0], 1.0, &NoEvents, &opts),
            Err(Error::NonFiniteState {
                what: "right-hand side",
                index: 0,
                t: 0.0
            })
        ));
        assert!(matches!(
            solve(
                case.method,
                &Oscillator { omega: 1.0 },
                0.0,
                &[1.0, 0.0],
                100.0,
                &NoEvents,
                &few
            ),
            Err(Error::TooManySteps { max_steps: 5, .. })
        ));
        assert!(matches!(
            solve(case.method, &blow, 1.0, &[1.0], 0.5, &NoEvents, &opts),
            Err(Error::NonPositive {
                name: "t_end - t0",
                ..
            })
        ));
    }
}
