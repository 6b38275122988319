//! Fuzz-style property test: every public constructor and solver of `phs-core` driven with
//! arbitrary values (NaN, ±∞, subnormals, ±0, 1e±308, ordinary numbers) and degenerate shapes
//! (empty, rectangular, rank-deficient, duplicate ports). Nothing may panic, every `Ok` value
//! must be finite, and every iterative solver must return (bounded iterations: a typed
//! `TooManySteps` / `NoConvergence` / `StepSizeUnderflow` error instead of an endless loop).
//!
//! Time budget: the integrator cases use small step budgets (`MAX_STEPS`) so that the whole
//! suite stays within a few seconds on 2 cores in the test profile.

#![allow(clippy::collapsible_if)] // nested `if let` mirror the order in which values become valid

use nalgebra::{DMatrix, DVector};
use phs_core::ode::{
    Direction, DiscreteGradient, DiscreteGradientOptions, Dopri5, EventFn, FnSystem, Method,
    NoEvents, OdeSystem, Radau5, Record, SolverOptions, Stepper, Tolerances, dg_blend,
    discrete_gradient, finite_difference_jacobian, solve,
};
use phs_core::{
    Causality, DiracStructure, Dissipation, Interconnection, LedgerMethod, LinearPhs, Mtf,
    Orientation, Port, PortHamiltonian, SkewSymmetric, ensure_finite, ensure_positive,
    gradient_autodiff, simulate_ledger, vsa_from_elements, vsa_hybrid,
};
use proptest::prelude::*;

/// Step budget of every integrator case: enough to finish the benign cases, small enough that
/// a case that would take forever (huge stiffness, a tiny step) ends in `TooManySteps` fast.
const MAX_STEPS: usize = 2_000;

// The shared strategies of `phs_core::testing` (its source, so that the tests need no feature).
#[allow(dead_code)] // the strategies this test does not use
#[path = "../src/testing.rs"]
mod testing;
use testing::{all_finite as finite, wild_f64 as wild, wild_matrix, wild_square};

/// Deterministic: fixed seed, no persistence files.
fn config(cases: u32) -> ProptestConfig {
    testing::deterministic(cases, 0xf022_c0de)
}

fn finite_m(m: &DMatrix<f64>) -> bool {
    finite(m.as_slice())
}
fn finite_d(d: &DiracStructure) -> bool {
    finite_m(d.flow_matrix()) && finite_m(d.effort_matrix())
}

fn ports(dims: &[usize]) -> Vec<Port> {
    dims.iter()
        .enumerate()
        .map(|(i, &d)| Port::new(format!("p{i}"), d))
        .collect()
}

fn causality(flags: &[bool]) -> Vec<Causality> {
    flags
        .iter()
        .map(|&b| {
            if b {
                Causality::EffortIn
            } else {
                Causality::FlowIn
            }
        })
        .collect()
}

/// A scalar linear pH system `H = k x²/2`, `R = r`, `g = 1` built through the checked
/// constructors (so every wild parameter goes through validation).
fn scalar_phs(k: f64, r: f64) -> Option<LinearPhs> {
    let r = Dissipation::new(DMatrix::from_element(1, 1, r)).ok()?;
    LinearPhs::new(
        DMatrix::from_element(1, 1, k),
        SkewSymmetric::zeros(1),
        r,
        DMatrix::identity(1, 1),
    )
    .ok()
}

/// An oscillator `H = (k q² + p²/m)/2` with damping `c` and a force input.
fn oscillator(k: f64, m: f64, c: f64) -> Option<LinearPhs> {
    LinearPhs::new(
        DMatrix::from_diagonal(&DVector::from_vec(vec![k, 1.0 / m])),
        SkewSymmetric::new(DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, 0.0])).ok()?,
        Dissipation::new(DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 0.0, c])).ok()?,
        DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
    )
    .ok()
}

fn check_solution(sol: &phs_core::ode::Solution) -> Result<(), TestCaseError> {
    prop_assert!(finite(&sol.t) && finite(&sol.x) && finite(&sol.x_final));
    prop_assert!(sol.t_final.is_finite());
    prop_assert!(sol.events.iter().all(|e| e.t.is_finite() && finite(&e.x)));
    Ok(())
}

proptest! {
    #![proptest_config(config(2048))]

    #[test]
    fn scalar_checks_and_tolerances(a in wild(), b in wild(), h in wild(), n in 0usize..3) {
        if let Ok(v) = ensure_finite("a", a) { prop_assert!(v.is_finite()); }
        if let Ok(v) = ensure_positive("a", a) { prop_assert!(v.is_finite() && v > 0.0); }
        if let Ok(t) = Tolerances::new(a, b) { prop_assert!(t.rtol.is_finite() && t.atol > 0.0); }
        if let Ok(o) = SolverOptions::new(a, b) {
            for opts in [o.clone().with_h_max(h), o.clone().with_h_initial(h), o.clone().with_max_steps(n)]
                .into_iter().flatten()
            {
                prop_assert!(opts.validate().is_ok());
            }
            let rec = o.with_record(Record::Times(vec![h, a, b]));
            let _ = rec.validate();
        }
        if let Ok(o) = DiscreteGradientOptions::new(h) { prop_assert!(o.h.is_finite() && o.h > 0.0); }
        let w = dg_blend(a);
        if a.is_finite() { prop_assert!((0.0..=1.0).contains(&w)); }
    }

    #[test]
    fn structure_matrices(j in wild_matrix(4), r in wild_square(4)) {
        for s in [SkewSymmetric::new(j.clone()), SkewSymmetric::skew_part(&j)].into_iter().flatten() {
            let m = s.as_matrix();
            prop_assert!(finite_m(m));
            prop_assert_eq!(m + m.transpose(), DMatrix::zeros(s.dim(), s.dim()));
        }
        if let Ok(d) = Dissipation::new(r.clone()) {
            prop_assert!(finite_m(d.as_matrix()));
            prop_assert_eq!(d.as_matrix(), &d.as_matrix().transpose());
        }
        if let Ok(d) = Dissipation::new(j) { prop_assert!(finite_m(d.as_matrix())); }
    }

    #[test]
    fn kernel_and_hybrid_representations(
        dims in prop::collection::vec(0usize..3, 0..4),
        f in wild_matrix(5),
        e in wild_matrix(5),
        s in wild_square(5),
        flags in prop::collection::vec(any::<bool>(), 0..4),
        dup in any::<bool>(),
    ) {
        let mut p = ports(&dims);
        if dup && p.len() > 1 { p[1].name = p[0].name.clone(); }
        if let Ok(d) = DiracStructure::from_kernel(p.clone(), f.clone(), e.clone()) {
            prop_assert!(finite_d(&d));
            prop_assert!(d.max_power_residual(4, 1).is_finite());
            prop_assert!(finite_m(&d.basis()));
            if let Ok(sh) = d.to_hybrid(&causality(&flags)) { prop_assert!(finite_m(sh.as_matrix())); }
        }
        let c = causality(&flags);
        if let Ok(ss) = SkewSymmetric::skew_part(&s) {
            if let Ok(d) = DiracStructure::from_hybrid(p.clone(), &c, &ss) {
                prop_assert!(finite_d(&d));
                prop_assert!(d.same_subspace(&d));
                if let Ok(back) = d.to_hybrid(&c) { prop_assert!(finite_m(back.as_matrix())); }
                let names: Vec<String> = d.ports().iter().rev().map(|q| q.name.clone()).collect();
                let order: Vec<&str> = names.iter().map(String::as_str).collect();
                if let Ok(r) = d.reorder(&order) { prop_assert!(finite_d(&r)); }
                let _ = d.port_offset("p0");
                if let Ok(r) = d.clone().rename_port("p0", "q") { prop_assert!(finite_d(&r)); }
            }
        }
    }

    #[test]
    fn elements_and_composition(
        a in wild_matrix(3),
        b in wild_matrix(3),
        r in wild(),
        nb in 0usize..4,
        dim in 0usize..3,
        out in any::<bool>(),
        m in wild(),
    ) {
        let o = if out { Orientation::Out } else { Orientation::In };
        let names = [("x", o), ("y", Orientation::In), ("z", o)];
        for d in [
            DiracStructure::zero_junction(&names[..nb], dim),
            DiracStructure::one_junction(&names[..nb], dim),
            DiracStructure::transformer("u", "v", &a),
            DiracStructure::gyrator("u", "v", r),
            vsa_hybrid(&a, &b),
            vsa_from_elements(&a, &b),
        ].into_iter().flatten() {
            prop_assert!(finite_d(&d));
        }
        let mtf = Mtf::new("u", "v", move |q: &DVector<f64>| DMatrix::from_element(1, 1, q[0]));
        if let Ok(d) = mtf.at(&DVector::from_element(1, m)) { prop_assert!(finite_d(&d)); }
        // Composition over a shared port, including pairing every port (no external port
        // left) and pairing ports of different dimension.
        if let (Ok(t), Ok(g)) = (DiracStructure::transformer("u", "v", &a), DiracStructure::gyrator("w", "z", r)) {
            for pairs in [&[("v", "w")][..], &[("v", "w"), ("u", "z")][..], &[("u", "w")][..], &[("v", "nope")][..]] {
                if let Ok(c) = t.compose(&g, pairs) { prop_assert!(finite_d(&c)); }
            }
        }
    }

    #[test]
    fn linear_phs_and_interconnection(
        q in wild_square(3),
        j in wild_square(3),
        r in wild_square(3),
        g in wild_matrix(3),
        x in prop::collection::vec(wild(), 3),
        coupled in 0usize..3,
    ) {
        let (Ok(js), Ok(rs)) = (SkewSymmetric::skew_part(&j), Dissipation::new(r.clone())) else {
            return Ok(());
        };
        let Ok(sys) = LinearPhs::new(q, js, rs, g) else { return Ok(()); };
        let n = sys.state_dim();
        let xv = DVector::from_iterator(n, x.iter().copied().cycle().take(n));
        let u = DVector::from_element(sys.input_dim(), 1.0);
        // Documented outcome: for finite inputs whose products do not overflow the balance is
        // finite; overflow propagates as ±∞/NaN (the trait methods return plain numbers).
        let pb = sys.power_balance(&xv, &u);
        if xv.iter().all(|v| v.abs() < 1e10) {
            prop_assert!(pb.residual().is_finite());
        }
        if let Ok(ic) = Interconnection::new(sys.clone(), sys.clone(), coupled) {
            let x2 = DVector::from_element(ic.state_dim(), 0.5);
            let u2 = DVector::from_element(ic.input_dim(), 0.5);
            prop_assert!(finite(ic.dynamics(&x2, &u2).as_slice()));
        }
        let (h, grad) = gradient_autodiff(|v| v.dot(v) * 0.5, &xv);
        if xv.iter().all(|v| v.abs() < 1e100) {
            prop_assert!(h.is_finite() && finite(grad.as_slice()));
        }
    }

    #[test]
    fn discrete_gradient_method(
        k in wild(), c in wild(), h in wild(), x0 in wild(), v0 in wild(), u in wild(), t0 in wild(),
        max_newton in 0usize..4,
    ) {
        let Some(sys) = oscillator(k.abs(), 1.0, c) else { return Ok(()); };
        let x = DVector::from_vec(vec![x0, v0]);
        let xn = DVector::from_vec(vec![x0 * 0.5, v0]);
        // Documented outcome: finite whenever the model's H and ∇H are finite at the points
        // used (x, x⁺ and the midpoint); an overflowing model propagates ±∞/NaN.
        let mid = (&x + &xn) * 0.5;
        let model_finite = [&x, &xn, &mid].iter().all(|z| {
            sys.hamiltonian(z).is_finite() && finite(sys.gradient(z).as_slice())
        });
        if model_finite && (&xn - &x).norm_squared() > 0.0 {
            prop_assert!(finite(discrete_gradient(&sys, &x, &xn).as_slice()));
        }
        let mut opts = match DiscreteGradientOptions::new(h) { Ok(o) => o, Err(_) => return Ok(()) };
        if max_newton > 0 { opts.max_newton = max_newton; }
        let Ok(mut dg) = DiscreteGradient::new(&sys, t0, &x, opts) else { return Ok(()); };
        for _ in 0..3 {
            match dg.step(&DVector::from_element(1, u)) {
                Ok(s) => {
                    prop_assert!(s.stored.is_finite() && s.supplied.is_finite() && s.dissipated.is_finite());
                    prop_assert!(s.residual().is_finite() && finite(dg.x().as_slice()));
                }
                Err(_) => break,
            }
        }
        let _ = dg.set_step(u);
        let _ = dg.reset(u, &x);
    }

    #[test]
    fn energy_ledger(
        k in wild(), r in wild(), x0 in wild(), t0 in wild(), t_end in wild(), h in wild(),
        amp in wild(), radau in any::<bool>(),
    ) {
        let Some(sys) = scalar_phs(k.abs(), r) else { return Ok(()); };
        let x = DVector::from_element(1, x0);
        let input = move |t: f64| DVector::from_element(1, amp * t.sin());
        let opts = SolverOptions { max_steps: MAX_STEPS, ..SolverOptions::default() };
        let methods = [
            LedgerMethod::Adaptive { method: if radau { Method::Radau5 } else { Method::Dopri5 }, options: opts },
            LedgerMethod::DiscreteGradient { h },
            // a valid step over a moderate span, so the DG branch runs to the end
            LedgerMethod::DiscreteGradient { h: 0.25 },
        ];
        for m in &methods {
            let span_end = if matches!(m, LedgerMethod::DiscreteGradient { h } if *h == 0.25) {
                t0 + 1.0
            } else {
                t_end
            };
            if let Ok(l) = simulate_ledger(&sys, input, t0, &x, span_end, m) {
                prop_assert!(l.initial.is_finite());
                for row in &l.rows {
                    prop_assert!(row.t.is_finite() && finite(&row.x) && row.residual.is_finite());
                    prop_assert!(row.stored.is_finite() && row.supplied.is_finite() && row.dissipated.is_finite());
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(config(1024))]

    /// Both adaptive integrators on `ẋ = λ x + b sin(ω t)` with a wild λ (stiff, explosive,
    /// zero), wild start/end times, state, options and a wild event threshold.
    #[test]
    fn adaptive_integrators(
        lambda in wild(), b in wild(), omega in wild(),
        t0 in wild(), t_end in wild(), x0 in wild(),
        rtol in prop_oneof![Just(1e-6), wild()], atol in prop_oneof![Just(1e-9), wild()],
        h0 in prop_oneof![Just(None), wild().prop_map(Some)],
        h_max in prop_oneof![Just(f64::INFINITY), wild()],
        level in wild(),
        dir in 0u8..3,
        radau in any::<bool>(),
    ) {
        let sys = FnSystem::new(2, move |t: f64, x: &[f64], dx: &mut [f64]| {
            dx[0] = lambda * x[0] + b * (omega * t).sin();
            dx[1] = -x[1] + x[0];
        });
        let Ok(mut opts) = SolverOptions::new(rtol, atol) else { return Ok(()); };
        opts.max_steps = MAX_STEPS;
        opts.h_initial = h0;
        opts.h_max = h_max;
        let direction = [Direction::Rising, Direction::Falling, Direction::Either][dir as usize];
        let ev = EventFn::new(direction, move |_t: f64, x: &[f64]| x[0] - level);
        let method = if radau { Method::Radau5 } else { Method::Dopri5 };
        let x = [x0, 0.0];
        if let Ok(sol) = solve(method, &sys, t0, &x, t_end, &ev, &opts) {
            check_solution(&sol)?;
        }
        if let Ok(sol) = solve(method, &sys, t0, &x, t_end, &ev.non_terminal(), &opts) {
            check_solution(&sol)?;
        }
        let rec = opts.clone().with_record(Record::Times(vec![t0, 0.5 * (t0 + t_end), t_end]));
        if let Ok(sol) = solve(method, &sys, t0, &x, t_end, &NoEvents, &rec) {
            check_solution(&sol)?;
        }
    }

    /// The stepper interface: construction, stepping past a reset with wild values, a wild new
    /// end time, and the finite-difference Jacobian at a wild state.
    #[test]
    fn steppers_reset_and_jacobian(
        lambda in wild(), t_reset in wild(), x_reset in wild(), t_end2 in wild(), radau in any::<bool>(),
    ) {
        let sys = FnSystem::new(1, move |_t: f64, x: &[f64], dx: &mut [f64]| dx[0] = lambda * x[0]);
        let opts = SolverOptions { max_steps: MAX_STEPS, ..SolverOptions::default() };
        let mut jac = DMatrix::zeros(1, 1);
        finite_difference_jacobian(&sys, 0.0, &[x_reset], &mut jac, &mut ()).unwrap();
        // Finite whenever f stays finite at x and at the perturbed point (|λ x| with margin).
        if (2.0 * lambda.abs() * (x_reset.abs() + 1.0)).is_finite() {
            prop_assert!(jac[(0, 0)].is_finite());
        }
        let mut stepper: Box<dyn Stepper<Error = phs_core::Error>> = if radau {
            match Radau5::new(&sys, NoEvents, 0.0, &[1.0], 1.0, &opts) { Ok(s) => Box::new(s), Err(_) => return Ok(()) }
        } else {
            match Dopri5::new(&sys, NoEvents, 0.0, &[1.0], 1.0, &opts) { Ok(s) => Box::new(s), Err(_) => return Ok(()) }
        };
        for _ in 0..3 {
            if stepper.step().is_err() { break; }
            prop_assert!(stepper.t().is_finite() && finite(stepper.x()));
        }
        if stepper.reset(t_reset, &[x_reset]).is_ok() {
            let _ = stepper.set_t_end(t_end2);
            for _ in 0..MAX_STEPS {
                match stepper.step() {
                    Ok(phs_core::ode::StepOutcome::Step) => prop_assert!(finite(stepper.x())),
                    Ok(_) | Err(_) => break,
                }
            }
        }
    }
}

/// A right-hand side that is NaN everywhere must end in a typed error at construction (the
/// first evaluation), never in an `Ok` trajectory.
#[test]
fn nan_right_hand_side_is_a_typed_error() {
    let sys = FnSystem::new(1, |_t: f64, _x: &[f64], dx: &mut [f64]| dx[0] = f64::NAN);
    for method in [Method::Dopri5, Method::Radau5] {
        let r = solve(
            method,
            &sys,
            0.0,
            &[1.0],
            1.0,
            &NoEvents,
            &SolverOptions::default(),
        );
        assert!(
            matches!(r, Err(phs_core::Error::NonFiniteState { .. })),
            "{method:?}: {r:?}"
        );
    }
}

/// A span that overflows (both ends finite) is rejected before any step.
#[test]
fn overflowing_span_is_rejected() {
    let sys = FnSystem::new(1, |_t: f64, x: &[f64], dx: &mut [f64]| dx[0] = -x[0]);
    let r = solve(
        Method::Dopri5,
        &sys,
        -1e308,
        &[1.0],
        1e308,
        &NoEvents,
        &SolverOptions::default(),
    );
    assert!(
        matches!(
            r,
            Err(phs_core::Error::NonFinite {
                name: "t_end - t0",
                ..
            })
        ),
        "{r:?}"
    );
}

/// Ledger of `H = x²/2`, `R = 0.1`, no input, from `x0 = 1` over `[0, 1]` s.
fn unforced_decay_ledger(method: &LedgerMethod) -> phs_core::Result<phs_core::EnergyLedger> {
    let sys = scalar_phs(1.0, 0.1).expect("valid system");
    let x0 = DVector::from_element(1, 1.0);
    simulate_ledger(&sys, |_t: f64| DVector::zeros(1), 0.0, &x0, 1.0, method)
}

/// The discrete-gradient ledger with a step so small that the loop would never end is a typed
/// step-budget error, returned at once.
#[test]
fn tiny_discrete_gradient_step_is_a_budget_error() {
    let r = unforced_decay_ledger(&LedgerMethod::DiscreteGradient { h: 1e-300 });
    assert!(
        matches!(r, Err(phs_core::Error::TooManySteps { .. })),
        "{r:?}"
    );
}

/// An adaptive ledger with an empty list of record times would have no row (and `last()`
/// would panic): a typed error instead.
#[test]
fn empty_record_times_are_rejected_by_the_ledger() {
    let options = SolverOptions::default().with_record(Record::Times(vec![]));
    let r = unforced_decay_ledger(&LedgerMethod::Adaptive {
        method: Method::Dopri5,
        options,
    });
    assert!(
        matches!(r, Err(phs_core::Error::DimensionMismatch { got: 0, .. })),
        "{r:?}"
    );
}

/// Structure matrices near `f64::MAX` stay finite (the symmetrisation halves before adding).
#[test]
fn huge_structure_matrices_stay_finite() {
    let j = DMatrix::from_row_slice(2, 2, &[0.0, f64::MAX, -f64::MAX, 0.0]);
    let s = SkewSymmetric::new(j).expect("exactly skew");
    assert!(finite_m(s.as_matrix()));
    let r = DMatrix::from_row_slice(2, 2, &[f64::MAX, 0.0, 0.0, f64::MAX]);
    let d = Dissipation::new(r).expect("PSD");
    assert!(finite_m(d.as_matrix()));
    let indefinite = DMatrix::from_row_slice(2, 2, &[f64::MAX, 0.0, 0.0, -f64::MAX]);
    assert!(matches!(
        Dissipation::new(indefinite),
        Err(phs_core::Error::NotPositiveSemiDefinite { min_eigenvalue }) if min_eigenvalue == -f64::MAX
    ));
    // A kernel representation with entries near f64::MAX: the scaled SVD keeps it finite.
    let f = DMatrix::from_row_slice(2, 2, &[1e308, 0.0, 0.0, 1e308]);
    let e = DMatrix::from_row_slice(2, 2, &[0.0, 1e308, -1e308, 0.0]);
    let d = DiracStructure::from_kernel(ports(&[1, 1]), f, e).expect("gyrator-like structure");
    assert!(finite_d(&d));
}

/// `OdeSystem` is implemented for references; a trait object must also be accepted by the
/// Jacobian helper (a compile-time check that `?Sized` holds).
#[test]
fn jacobian_of_a_trait_object() {
    let sys = FnSystem::new(1, |_t: f64, x: &[f64], dx: &mut [f64]| dx[0] = 3.0 * x[0]);
    let dynsys: &dyn OdeSystem<Workspace = (), Error = phs_core::Error> = &sys;
    let mut jac = DMatrix::zeros(1, 1);
    finite_difference_jacobian(dynsys, 0.0, &[2.0], &mut jac, &mut ()).unwrap();
    // Forward difference of a linear function: exact up to the rounding of the step (√ε).
    const FD_TOL: f64 = 1e-6;
    assert!((jac[(0, 0)] - 3.0).abs() < FD_TOL);
}

/// Regression (found by the vsa-designs fuzz suite with 30 000 cases): entries 145 orders of
/// magnitude apart in one hybrid matrix made nalgebra's SVD panic ("Singular value was NaN")
/// because the flush threshold 1e-150 left an entry whose square products underflow to
/// subnormals. The structure must be a typed error or a finite structure, never a panic.
#[test]
fn widely_scaled_vsa_hybrid_does_not_panic() {
    let a = DMatrix::from_row_slice(1, 3, &[1.0, 0.0, 0.0]);
    let b = DMatrix::from_element(1, 1, -9.073_314_915_846_835e144);
    match vsa_hybrid(&a, &b) {
        Ok(d) => assert!(finite_d(&d)),
        Err(e) => assert!(
            matches!(
                e,
                phs_core::Error::RankDeficient { .. } | phs_core::Error::NoConvergence { .. }
            ),
            "unexpected error {e:?}"
        ),
    }
}
