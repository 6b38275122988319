//! The ODE contract: fallible right-hand sides whose errors reach the caller unchanged, a
//! caller-owned workspace reused across solves, per-component absolute tolerances, errors that
//! name what was not finite, the fixed-step RK4 (order, events, step count), and the shared
//! reference models (analytic Jacobians against finite differences, invariants).

use approx::assert_abs_diff_eq;
use nalgebra::DMatrix;
use phs_core::Error;
use phs_core::ode::test_models::{
    Duffing, Harmonic, LinearDecay, Pendulum, Robertson, VanDerPol, WithFdJacobian,
};
use phs_core::ode::{
    Direction, Dopri5, EventFn, FnSystem, Method, NoEvents, OdeSystem, Radau5, Record, Rk4,
    SolverOptions, StepOutcome, Stepper, StopReason, finite_difference_jacobian, solve,
};

/// A model error of its own type: it must come back from `solve` as that type.
#[derive(Debug, PartialEq)]
enum ModelError {
    Domain { t: f64, x: f64 },
    Solver(Error),
}
impl From<Error> for ModelError {
    fn from(e: Error) -> Self {
        Self::Solver(e)
    }
}

/// ẋ = 1 on x < 1; outside the domain x ≥ 1 the model refuses. Counts its evaluations in the
/// workspace.
struct Bounded;
impl OdeSystem for Bounded {
    type Workspace = usize;
    type Error = ModelError;
    fn dim(&self) -> usize {
        1
    }
    fn workspace(&self) -> usize {
        0
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64], ws: &mut usize) -> Result<(), ModelError> {
        *ws += 1;
        if x[0] >= 1.0 {
            return Err(ModelError::Domain { t, x: x[0] });
        }
        dx[0] = 1.0;
        Ok(())
    }
}

#[test]
fn model_errors_reach_the_caller_unchanged_for_every_method() {
    let opts = SolverOptions::new(1e-8, 1e-10)
        .unwrap()
        .with_fixed_step(0.1)
        .unwrap();
    for method in [Method::Dopri5, Method::Radau5, Method::Rk4] {
        // From x = 0, x reaches 1 at t = 1: the first stage beyond it is refused.
        let r = solve(method, &Bounded, 0.0, &[0.0], 5.0, &NoEvents, &opts);
        match r {
            Err(ModelError::Domain { t, x }) => {
                assert!(x >= 1.0, "{method:?}: x = {x}");
                assert!(t > 0.0 && t <= 5.0, "{method:?}: t = {t}");
            }
            other => panic!("{method:?}: {other:?}"),
        }
        // Solver errors convert into the model's type.
        let r = solve(method, &Bounded, 0.0, &[0.0, 1.0], 0.5, &NoEvents, &opts);
        assert!(
            matches!(
                r,
                Err(ModelError::Solver(Error::DimensionMismatch {
                    expected: 1,
                    got: 2,
                    ..
                }))
            ),
            "{method:?}: {r:?}"
        );
    }
}

#[test]
fn the_workspace_is_owned_by_the_caller_and_reused() {
    let opts = SolverOptions::new(1e-8, 1e-10).unwrap();
    let mut s = Dopri5::new(&Bounded, NoEvents, 0.0, &[0.0], 0.5, &opts).unwrap();
    while s.step().unwrap() != StepOutcome::ReachedEnd {}
    let evals = s.stats().rhs_evals;
    let ws = s.into_workspace();
    // The workspace saw exactly the evaluations the solver counted.
    assert_eq!(ws, evals);
    // Handed to the next solve, it keeps counting.
    let mut s = Radau5::with_workspace(&Bounded, ws, NoEvents, 0.0, &[0.0], 0.5, &opts).unwrap();
    while s.step().unwrap() != StepOutcome::ReachedEnd {}
    let radau_evals = s.stats().rhs_evals;
    // Radau's Jacobian default (finite differences) evaluates f outside `rhs_evals`: n + 1
    // evaluations per Jacobian.
    let fd_evals = s.stats().jac_evals * 2;
    assert_eq!(s.into_workspace(), evals + radau_evals + fd_evals);
}

#[test]
fn per_component_atol_controls_each_component() {
    // Two decoupled decays of very different size: with one atol the tiny component is
    // integrated to absolute accuracy only; with its own atol it is resolved relatively.
    let sys = LinearDecay {
        rates: vec![1.0, 5.0],
    };
    let x0 = [1.0, 1e-9];
    let exact = sys.exact(2.0, &x0).unwrap();
    let rel_err = |opts: &SolverOptions| {
        let sol = solve(Method::Dopri5, &sys, 0.0, &x0, 2.0, &NoEvents, opts).unwrap();
        (sol.last_state()[1] - exact[1]).abs() / exact[1]
    };
    let scalar = SolverOptions::new(1e-6, 1e-6).unwrap();
    let vector = scalar.clone().with_atol_vector(vec![1e-6, 1e-20]).unwrap();
    // Global relative error of a component under relative control: within 10 rtol.
    const RESOLVED: f64 = 1e-5;
    let (e_vec, e_scalar) = (rel_err(&vector), rel_err(&scalar));
    assert!(e_vec < RESOLVED, "{e_vec}");
    // Under the scalar atol the tiny component is below the absolute tolerance: not resolved.
    assert!(e_scalar > 10.0 * e_vec, "{e_scalar} vs {e_vec}");
    // The same options with a wrong-length vector are a typed error.
    let bad = scalar.clone().with_atol_vector(vec![1e-6]).unwrap();
    assert!(matches!(
        solve(Method::Radau5, &sys, 0.0, &x0, 5.0, &NoEvents, &bad),
        Err(Error::DimensionMismatch {
            name: "atol_vector",
            expected: 2,
            got: 1
        })
    ));
    assert!(matches!(
        scalar.with_atol_vector(vec![1e-6, 0.0]),
        Err(Error::NonPositive { .. })
    ));
}

#[test]
fn non_finite_errors_name_what_and_which_component() {
    let f = FnSystem::new(3, |_t: f64, x: &[f64], dx: &mut [f64]| {
        dx[0] = 0.0;
        dx[1] = 0.0;
        dx[2] = if x[2] > 0.5 { f64::NAN } else { 0.0 };
    });
    let opts = SolverOptions::new(1e-8, 1e-10).unwrap();
    for method in [Method::Dopri5, Method::Radau5] {
        let r = solve(method, &f, 0.25, &[0.0, 0.0, 1.0], 1.0, &NoEvents, &opts);
        assert_eq!(
            r.unwrap_err(),
            Error::NonFiniteState {
                what: "right-hand side",
                index: 2,
                t: 0.25
            },
            "{method:?}"
        );
    }
    // A Jacobian with a non-finite entry (row 1, column 0: column-major index 1).
    struct BadJac;
    impl OdeSystem for BadJac {
        type Workspace = ();
        type Error = Error;
        fn dim(&self) -> usize {
            2
        }
        fn workspace(&self) {}
        fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64], _: &mut ()) -> Result<(), Error> {
            dx[0] = -x[0];
            dx[1] = -x[1];
            Ok(())
        }
        fn jacobian(
            &self,
            _t: f64,
            _x: &[f64],
            j: &mut DMatrix<f64>,
            _: &mut (),
        ) -> Result<(), Error> {
            j.fill(0.0);
            j[(1, 0)] = f64::INFINITY;
            Ok(())
        }
    }
    let r = solve(
        Method::Radau5,
        &BadJac,
        0.0,
        &[1.0, 1.0],
        1.0,
        &NoEvents,
        &opts,
    );
    assert_eq!(
        r.unwrap_err(),
        Error::NonFiniteState {
            what: "Jacobian",
            index: 1,
            t: 0.0
        }
    );
}

/// RK4's global error is O(h⁴): halving h divides it by 16 (the observed ratio within 10 % of
/// 16 in the asymptotic range, h = 0.1 → 0.05 on the harmonic oscillator over 2π).
#[test]
fn rk4_has_order_four_and_exact_step_counts() {
    const ORDER_RATIO_TOL: f64 = 0.1;
    let sys = Harmonic { omega: 1.0 };
    let t_end = 2.0 * std::f64::consts::PI;
    let exact = sys.exact(t_end, [1.0, 0.0]);
    let err = |h: f64| {
        let opts = SolverOptions::default()
            .with_fixed_step(h)
            .unwrap()
            .with_record(Record::Nothing);
        let sol = solve(Method::Rk4, &sys, 0.0, &[1.0, 0.0], t_end, &NoEvents, &opts).unwrap();
        // ⌈t_end / h⌉ steps, 4 evaluations each plus the one at the start.
        let steps = (t_end / h).ceil() as usize;
        assert_eq!(sol.stats.steps, steps);
        assert_eq!(sol.stats.rhs_evals, 4 * steps + 1);
        assert_eq!(sol.t_final, t_end);
        (sol.last_state()[0] - exact[0]).hypot(sol.last_state()[1] - exact[1])
    };
    let ratio = err(0.1) / err(0.05);
    assert!(
        (ratio / 16.0 - 1.0).abs() < ORDER_RATIO_TOL,
        "ratio {ratio}"
    );
    // Missing step size: a typed error naming the option.
    assert_eq!(
        Rk4::new(
            sys,
            NoEvents,
            0.0,
            &[1.0, 0.0],
            1.0,
            &SolverOptions::default()
        )
        .unwrap_err(),
        Error::MissingOption {
            name: "fixed_step",
            method: "Rk4"
        }
    );
}

/// Events of RK4 are located on its cubic Hermite interpolant: a ball dropped from 1 m
/// (g = 9.81 m/s², no air) lands at √(2/g) s; with h = 1e-2 s the quadratic trajectory is
/// integrated exactly by RK4 and interpolated exactly by the cubic, so the event time is
/// exact to round-off.
#[test]
fn rk4_locates_events_on_its_dense_output() {
    const ROUNDOFF: f64 = 1e-12;
    let g = 9.81;
    let ball = FnSystem::new(2, move |_t: f64, x: &[f64], dx: &mut [f64]| {
        dx[0] = x[1];
        dx[1] = -g;
    });
    let ground = EventFn::new(Direction::Falling, |_t: f64, x: &[f64]| x[0]);
    let opts = SolverOptions::default().with_fixed_step(1e-2).unwrap();
    let sol = solve(Method::Rk4, &ball, 0.0, &[1.0, 0.0], 2.0, &ground, &opts).unwrap();
    let StopReason::Event { index: 0, t } = sol.stop else {
        panic!("{:?}", sol.stop)
    };
    assert_abs_diff_eq!(t, (2.0 / g).sqrt(), epsilon = ROUNDOFF);
    assert_abs_diff_eq!(sol.last_state()[1], -(2.0 * g).sqrt(), epsilon = ROUNDOFF);
}

/// Analytic Jacobians of the shared models against forward differences (√ε relative accuracy
/// of the difference quotient, scaled by the entries: 1e-6 relative to max(1, |J|)).
#[test]
fn shared_models_have_correct_jacobians() {
    const FD_REL: f64 = 1e-6;
    fn check<S: OdeSystem<Workspace = (), Error = Error>>(name: &str, sys: &S, x: &[f64]) {
        check_with(name, sys, x, FD_REL)
    }
    fn check_with<S: OdeSystem<Workspace = (), Error = Error>>(
        name: &str,
        sys: &S,
        x: &[f64],
        rel: f64,
    ) {
        let n = sys.dim();
        let (mut a, mut b) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
        sys.jacobian(0.3, x, &mut a, &mut ()).unwrap();
        finite_difference_jacobian(sys, 0.3, x, &mut b, &mut ()).unwrap();
        let scale = a.amax().max(1.0);
        assert!((&a - &b).amax() < rel * scale, "{name}: {a} vs {b}");
    }
    check("harmonic", &Harmonic { omega: 3.0 }, &[0.4, -1.2]);
    check("pendulum", &Pendulum { g: 9.81, l: 0.7 }, &[1.1, 0.3]);
    let duffing = Duffing {
        delta: 0.2,
        alpha: -1.0,
        beta: 1.0,
        gamma: 0.3,
        omega: 1.2,
    };
    check("duffing", &duffing, &[0.8, 0.1]);
    check("van der pol", &VanDerPol { mu: 5.0 }, &[1.5, -0.4]);
    // Robertson: the forward difference errs by ½ |∂²f/∂x2²| δ = 3e7 · 1.5e-8 ≈ 0.45 in the
    // x2 column (entries ~3e3): 1e-3 relative to the largest entry covers it.
    check_with("robertson", &Robertson, &[0.9, 3e-5, 0.1], 1e-3);
    check(
        "decay",
        &LinearDecay {
            rates: vec![1.0, 1e3],
        },
        &[1.0, 2.0],
    );
    // The finite-difference wrapper gives the same Jacobian as the quotient it wraps.
    let fd = WithFdJacobian(VanDerPol { mu: 5.0 });
    check("fd wrapper", &fd, &[1.5, -0.4]);
}

/// Invariants of the shared models hold along solutions: energy of the pendulum and of the
/// unforced undamped Duffing oscillator (relative drift ≤ 1e-7 at rtol = 1e-10 over 20 s),
/// mass of Robertson's kinetics (≤ 1e-9 absolute at rtol = 1e-8 with Radau5 to t = 40) and its
/// reference value x1(40) ≈ 0.7158 (printed to 4 digits: half a unit of the last one).
#[test]
fn shared_models_keep_their_invariants() {
    const ENERGY_DRIFT: f64 = 1e-7;
    const MASS: f64 = 1e-9;
    const ROBERTSON_X1: f64 = 5e-5;
    let opts = SolverOptions::new(1e-10, 1e-12)
        .unwrap()
        .with_record(Record::Nothing);
    let p = Pendulum { g: 9.81, l: 1.0 };
    let sol = solve(Method::Dopri5, &p, 0.0, &[2.0, 0.0], 20.0, &NoEvents, &opts).unwrap();
    let e0 = p.energy(&[2.0, 0.0]);
    assert!(((p.energy(sol.last_state()) - e0) / e0).abs() < ENERGY_DRIFT);
    let d = Duffing {
        delta: 0.0,
        alpha: 1.0,
        beta: 2.0,
        gamma: 0.0,
        omega: 1.0,
    };
    let sol = solve(Method::Radau5, &d, 0.0, &[1.0, 0.0], 20.0, &NoEvents, &opts).unwrap();
    let e0 = d.energy(&[1.0, 0.0]);
    assert!(((d.energy(sol.last_state()) - e0) / e0).abs() < ENERGY_DRIFT);
    let opts = SolverOptions::new(1e-8, 1e-12)
        .unwrap()
        .with_record(Record::Nothing);
    let sol = solve(
        Method::Radau5,
        &Robertson,
        0.0,
        &[1.0, 0.0, 0.0],
        40.0,
        &NoEvents,
        &opts,
    )
    .unwrap();
    let x = sol.last_state();
    assert!((x.iter().sum::<f64>() - 1.0).abs() < MASS);
    assert_abs_diff_eq!(x[0], 0.7158, epsilon = ROBERTSON_X1);
}

/// A model error declared recoverable in a trial stage is cured by a smaller step:
/// ẋ = −λx (λ = 1/s) is defined for x > 0 only; the exact solution stays positive, but a first
/// step of 10 s puts Dopri5's second stage at x(1 − 2) < 0. Declared recoverable, that stage
/// rejects the step and the solver goes on; undeclared, it stops the solver.
#[test]
fn recoverable_errors_reject_the_step_and_retry() {
    /// Global error at rtol = 1e-10 (atol far below the solution) over 12 decay times:
    /// ≲ 12 · 10 rtol relative; 1e-7 leaves a margin.
    const DECAY_TOL: f64 = 1e-7;
    struct Fence {
        recoverable: bool,
    }
    impl OdeSystem for Fence {
        type Workspace = ();
        type Error = ModelError;
        fn dim(&self) -> usize {
            1
        }
        fn workspace(&self) {}
        fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64], _: &mut ()) -> Result<(), ModelError> {
            if x[0] <= 0.0 {
                return Err(ModelError::Domain { t, x: x[0] });
            }
            dx[0] = -x[0];
            Ok(())
        }
        fn is_recoverable(&self, err: &ModelError) -> bool {
            self.recoverable && matches!(err, ModelError::Domain { .. })
        }
    }
    let opts = SolverOptions::new(1e-10, 1e-16)
        .unwrap()
        .with_h_initial(10.0)
        .unwrap()
        .with_record(Record::Nothing);
    let run = |recoverable| {
        solve(
            Method::Dopri5,
            &Fence { recoverable },
            0.0,
            &[1.0],
            12.0,
            &NoEvents,
            &opts,
        )
    };
    let ok = run(true).unwrap();
    approx::assert_relative_eq!(
        ok.last_state()[0],
        (-12.0f64).exp(),
        max_relative = DECAY_TOL
    );
    assert!(ok.stats.rejected > 0, "{:?}", ok.stats);
    assert!(
        matches!(run(false), Err(ModelError::Domain { .. })),
        "{:?}",
        run(false)
    );
}

/// The shared test models' exact solutions: the harmonic oscillator at ω = 0 is the free
/// motion (its limit), and a start of the wrong length for the linear decay is a typed error.
#[test]
fn test_model_exact_solutions_at_their_edges() {
    use phs_core::ode::test_models::{Harmonic, LinearDecay};
    let free = Harmonic { omega: 0.0 }.exact(2.0, [1.0, 0.5]);
    assert_eq!(free, [2.0, 0.5]);
    // ω → 0: the oscillator's solution tends to the free motion (x0 + v0 t to O(ω² t²))
    let slow = Harmonic { omega: 1e-6 }.exact(2.0, [1.0, 0.5]);
    assert!((slow[0] - 2.0).abs() < 1e-11 && (slow[1] - 0.5).abs() < 1e-11);
    let decay = LinearDecay {
        rates: vec![1.0, 2.0],
    };
    assert!(matches!(
        decay.exact(1.0, &[1.0]),
        Err(phs_core::Error::DimensionMismatch {
            expected: 2,
            got: 1,
            ..
        })
    ));
}

/// The optional wall-clock limit: a solve that needs more time than its limit ends with
/// `TimeLimit` (whatever the method), and a limit that is not reached leaves the result
/// bitwise the same as without one.
#[test]
fn time_limit_ends_a_long_solve_and_does_not_change_a_short_one() {
    use phs_core::ode::test_models::Harmonic;
    use phs_core::ode::{Method, NoEvents, Record, SolverOptions, solve};
    use std::time::Duration;
    let sys = Harmonic { omega: 1.0 };
    for method in [Method::Dopri5, Method::Radau5, Method::Bdf, Method::Rk4] {
        // 10⁹ fixed steps or 10⁷ periods at rtol 1e-12: far more than 1 ms of work
        let mut long = SolverOptions::new(1e-12, 1e-12)
            .unwrap()
            .with_max_steps(usize::MAX)
            .unwrap()
            .with_time_limit(Duration::from_millis(1))
            .unwrap()
            .with_record(Record::Nothing);
        long.fixed_step = Some(1e-2);
        let r = solve(method, &sys, 0.0, &[1.0, 0.0], 1e7, &NoEvents, &long);
        assert!(
            matches!(r, Err(Error::TimeLimit { limit_s, t }) if limit_s == 1e-3 && t > 0.0 && t < 1e7),
            "{method:?}: {r:?}"
        );
        let mut short = SolverOptions::new(1e-8, 1e-10).unwrap();
        short.fixed_step = Some(1e-2);
        let plain = solve(method, &sys, 0.0, &[1.0, 0.0], 1.0, &NoEvents, &short).unwrap();
        let limited = solve(
            method,
            &sys,
            0.0,
            &[1.0, 0.0],
            1.0,
            &NoEvents,
            &short
                .clone()
                .with_time_limit(Duration::from_secs(3600))
                .unwrap(),
        )
        .unwrap();
        assert_eq!(plain.last_state(), limited.last_state(), "{method:?}");
    }
    assert!(matches!(
        SolverOptions::default().with_time_limit(Duration::ZERO),
        Err(Error::NonPositive {
            name: "time_limit",
            ..
        })
    ));
}
