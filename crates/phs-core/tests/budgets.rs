//! Budgets that bound time and memory, and validation on the way in.
//!
//! * The discrete-gradient energy ledger runs within its *default* [`LedgerBudget`]: a request
//!   beyond `LEDGER_MAX_STEPS` steps is refused before the first step, and a ledger never keeps
//!   more than `LEDGER_MAX_ROWS` rows after the initial one. The property cases use spans of at
//!   most 3000 steps or far beyond the budget, so that every case is bounded by 3000 Newton
//!   solves of a 2-state system (milliseconds).
//! * `solve` (DOPRI5 and Radau5) with the default `SolverOptions` step budget (10⁵ attempted
//!   steps) on `ẋ = λx + sin t` from mildly to very stiff λ: each case is bounded by that budget.
//! * [`LinearPhs::new`] checks `J` and `R` again, so that matrices wrapped by `new_unchecked`
//!   cannot carry a NaN or a structural defect into an `Ok` system.

use nalgebra::{DMatrix, DVector};
use phs_core::ode::{FnSystem, Method, NoEvents, SolverOptions, solve};
use phs_core::{
    Dissipation, Error, LEDGER_MAX_ROWS, LEDGER_MAX_STEPS, LedgerBudget, LedgerMethod, LinearPhs,
    SkewSymmetric, simulate_ledger, simulate_ledger_with_budget,
};
use proptest::prelude::*;

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        // deterministic: fixed seed, no persistence files
        failure_persistence: None,
        rng_algorithm: prop::test_runner::RngAlgorithm::ChaCha,
        rng_seed: prop::test_runner::RngSeed::Fixed(0x0b0d_6e75),
        ..ProptestConfig::default()
    }
}

/// Driven mass–spring–damper `H = (k q² + p²)/2`, `R = diag(0, c)`, force input on p.
fn oscillator(k: f64, c: f64) -> LinearPhs {
    LinearPhs::new(
        DMatrix::from_diagonal(&DVector::from_vec(vec![k, 1.0])),
        SkewSymmetric::new(DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, 0.0])).unwrap(),
        Dissipation::new(DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 0.0, c])).unwrap(),
        DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
    )
    .unwrap()
}

fn input(t: f64) -> DVector<f64> {
    DVector::from_vec(vec![0.7 * (1.3 * t).sin()])
}

#[test]
fn linear_phs_checks_unchecked_structure_and_dissipation_again() {
    let q = DMatrix::identity(2, 2);
    let g = DMatrix::zeros(2, 0);
    let j_ok = SkewSymmetric::new(DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, 0.0])).unwrap();
    let r_ok = Dissipation::new(DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 0.0, 0.3])).unwrap();
    let nan = DMatrix::from_row_slice(2, 2, &[0.0, f64::NAN, 1.0, 0.0]);
    let build = |j: SkewSymmetric, r: Dissipation| LinearPhs::new(q.clone(), j, r, g.clone());
    assert!(matches!(
        build(SkewSymmetric::new_unchecked(nan.clone()), r_ok.clone()),
        Err(Error::NonFinite { .. })
    ));
    let symmetric = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 1.0, 0.0]);
    assert!(matches!(
        build(SkewSymmetric::new_unchecked(symmetric), r_ok.clone()),
        Err(Error::NotSkewSymmetric { .. })
    ));
    assert!(matches!(
        build(j_ok.clone(), Dissipation::new_unchecked(nan)),
        Err(Error::NonFinite { .. })
    ));
    let indefinite = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 1.0]);
    assert!(matches!(
        build(j_ok.clone(), Dissipation::new_unchecked(indefinite)),
        Err(Error::NotPositiveSemiDefinite { .. })
    ));
    // checked matrices pass unchanged
    let sys = build(j_ok.clone(), r_ok.clone()).unwrap();
    use phs_core::PortHamiltonian;
    let x = DVector::zeros(2);
    assert_eq!(sys.structure(&x), j_ok);
    assert_eq!(sys.dissipation(&x), r_ok);
}

#[test]
fn a_request_beyond_the_default_step_budget_is_refused_before_stepping() {
    let sys = oscillator(1.0, 0.1);
    let x0 = DVector::from_vec(vec![0.3, 0.0]);
    // one step more than the budget, with a span of 1 s
    let h = 1.0 / (LEDGER_MAX_STEPS as f64 + 1.0);
    let e = simulate_ledger(
        &sys,
        input,
        0.0,
        &x0,
        1.0,
        &LedgerMethod::DiscreteGradient { h },
    )
    .unwrap_err();
    assert_eq!(
        e,
        Error::TooManySteps {
            max_steps: LEDGER_MAX_STEPS,
            t: 0.0
        }
    );
    let zero = LedgerBudget {
        max_rows: 0,
        ..LedgerBudget::default()
    };
    let method = LedgerMethod::DiscreteGradient { h: 0.1 };
    assert!(matches!(
        simulate_ledger_with_budget(&sys, input, 0.0, &x0, 1.0, &method, &zero),
        Err(Error::NonPositive {
            name: "max_rows",
            ..
        })
    ));
}

/// A ledger thinned to `max_rows` keeps a subset of the full ledger's rows, bit for bit (the
/// energy integrals are accumulated over every step either way), and always the last row.
#[test]
fn thinned_ledger_rows_are_rows_of_the_full_ledger() {
    let sys = oscillator(4.0, 0.2);
    let x0 = DVector::from_vec(vec![0.3, -0.1]);
    let method = LedgerMethod::DiscreteGradient { h: 0.01 };
    let full = simulate_ledger(&sys, input, 0.0, &x0, 1.0, &method).unwrap();
    assert_eq!(full.rows.len(), 101);
    let budget = LedgerBudget {
        max_rows: 7,
        ..LedgerBudget::default()
    };
    let thin = simulate_ledger_with_budget(&sys, input, 0.0, &x0, 1.0, &method, &budget).unwrap();
    // stride ⌈100/7⌉ = 15: steps 15, 30, …, 90 and the last, after the initial row
    assert_eq!(thin.rows.len(), 1 + 6 + 1);
    for (i, row) in thin.rows.iter().enumerate() {
        let k = if i + 1 == thin.rows.len() {
            100
        } else {
            15 * i
        };
        assert_eq!(row, &full.rows[k], "row {i}");
    }
}

proptest! {
    #![proptest_config(config(64))]

    /// With the default budget every case returns: `Ok` with finite rows, at most
    /// `LEDGER_MAX_ROWS` after the initial one, and a closed ledger; or a typed error
    /// (`TooManySteps` for the spans beyond the budget, checked before any step).
    #[test]
    fn discrete_gradient_ledger_is_bounded_by_its_default_budget(
        k in prop_oneof![Just(1.0), 1e-3..1e3f64, Just(1e150)],
        c in prop_oneof![Just(0.0), 0.0..10.0f64],
        q0 in -2.0..2.0f64,
        span in 1e-3..10.0f64,
        steps in prop_oneof![3 => 1usize..3000, 1 => Just(LEDGER_MAX_STEPS + 1), 1 => Just(usize::MAX)],
    ) {
        let sys = oscillator(k, c);
        let x0 = DVector::from_vec(vec![q0, 0.0]);
        let h = span / steps as f64;
        let r = simulate_ledger(&sys, input, 0.0, &x0, span, &LedgerMethod::DiscreteGradient { h });
        match r {
            Ok(l) => {
                prop_assert!(steps <= LEDGER_MAX_STEPS);
                prop_assert!(l.rows.len() <= LEDGER_MAX_ROWS + 1);
                for row in &l.rows {
                    prop_assert!(row.x.iter().all(|v| v.is_finite()));
                    prop_assert!(row.stored.is_finite() && row.supplied.is_finite());
                    prop_assert!(row.dissipated.is_finite() && row.dissipated >= 0.0);
                }
                // discrete power balance: round-off and the Newton tolerance per step
                let scale = l.rows.iter().fold(l.initial.abs(), |a, r| {
                    a.max(r.stored.abs()).max(r.supplied.abs()).max(r.dissipated.abs())
                });
                prop_assert!(l.max_abs_residual() <= 1e-8 * scale.max(1e-300) * l.rows.len() as f64);
            }
            Err(Error::TooManySteps { max_steps, .. }) => {
                prop_assert_eq!(max_steps, LEDGER_MAX_STEPS);
                prop_assert!(steps > LEDGER_MAX_STEPS);
            }
            Err(e) => prop_assert!(
                matches!(e, Error::NoConvergence { .. } | Error::NonFiniteState { .. }
                    | Error::Singular { .. } | Error::NonPositive { .. }),
                "unexpected error {e:?}"
            ),
        }
    }
}

proptest! {
    #![proptest_config(config(16))]

    /// Default step budget: every case returns a finite solution or a typed error
    /// (`TooManySteps` after 10⁵ attempted steps for DOPRI5 on a stiff λ).
    #[test]
    fn solve_is_bounded_by_its_default_step_budget(
        exponent in -2.0..9.0f64,
        sign in prop_oneof![3 => Just(-1.0), 1 => Just(1.0)],
        span in 0.1..10.0f64,
        radau in any::<bool>(),
    ) {
        // stable (stiff up to 1e9) or explosive (overflowing: a typed error)
        let lambda = sign * 10f64.powf(exponent);
        let sys = FnSystem::new(1, move |t: f64, x: &[f64], dx: &mut [f64]| {
            dx[0] = lambda * x[0] + t.sin();
        });
        let opts = SolverOptions::new(1e-6, 1e-9).unwrap();
        let method = if radau { Method::Radau5 } else { Method::Dopri5 };
        match solve(method, &sys, 0.0, &[1.0], span, &NoEvents, &opts) {
            Ok(sol) => {
                prop_assert!(sol.stats.steps <= opts.max_steps);
                prop_assert!(sol.last_state().iter().all(|v| v.is_finite()));
            }
            Err(e) => prop_assert!(
                matches!(e, Error::TooManySteps { max_steps: 100_000, .. }
                    | Error::StepSizeUnderflow { .. } | Error::NonFiniteState { .. }),
                "{e:?}"
            ),
        }
    }
}
