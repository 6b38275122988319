//! Fuzz-style property tests: the public constructors, oscillators, limit-cycle finder,
//! Poincaré and analysis tools, hybrid strides and walkers of `gait-limit-cycle`, driven with
//! arbitrary values (NaN, ±∞, ±0, subnormals, ±1e308 / `f64::MAX`, ordinary numbers) and
//! degenerate shapes and counts (empty matrices, period 0, grids of one point, hostile
//! `usize::MAX` counts). Nothing may panic, every `Ok` value must be finite, and every
//! iteration must end (bounded iterations with a typed `NoConvergence` / `InvalidCount` /
//! integrator error instead of an endless loop).
//!
//! Time budget: the analysis tools run on cheap synthetic maps (a quadratic map and affine
//! maps written here); walker strides use loose tolerances and `t_max ≤ 6`, limit cycles a
//! transient of 2 crossings, so the whole suite takes a few seconds in the test profile.

use gait_limit_cycle::compliant::{CompliantParams, HuntCrossley, TangentialLaw};
use gait_limit_cycle::{
    Adaptation, Autonomous, BasinCriterion, BasinGrid, CompassParams, CompassWalker,
    ContinuationOptions, CycleOptions, Direction, Error, FixedPointOptions, HybridSystem, Iterated,
    JacobianMethod, Lienard, LienardDomain, LurieOscillator, MapOutcome, OscillatorParams,
    PassiveLti, PeriodOptions, Periodicity, PoincareMap, Rayleigh, Result, ScanOptions, Section,
    SectionChart, SimplestWalker, StrideMap, StrideOptions, StrideOutcome, VanDerPol, basin_cell,
    basin_of_attraction, bifurcation_diagram, central_difference_jacobian, check_lienard,
    continue_branch, detect_period, find_fixed_point, find_limit_cycle, largest_disturbance,
    min_strike_angle, rayleigh_to_van_der_pol_residual, saltation, simulate_stride,
    sorted_eigenvalues, step_down_robustness, stride_trajectory,
};
use nalgebra::{DMatrix, DVector};
use phs_core::STANDARD_GRAVITY;
use phs_core::ode::SolverOptions;
use phs_core::testing::{all_finite as finite, deterministic, wild_f64 as wild};
use proptest::prelude::*;

/// Deterministic: fixed seed, no persistence files.
fn config(cases: u32) -> ProptestConfig {
    deterministic(cases, 0x6a17_f022)
}

/// A small positive tolerance, sometimes wild.
fn tol() -> impl Strategy<Value = f64> {
    prop_oneof![3 => Just(1e-8), 1 => Just(1e-3), 1 => Just(5e-324), 2 => wild()]
}

/// A count: small, or hostile.
fn count() -> impl Strategy<Value = usize> {
    prop_oneof![6 => 0usize..6, 1 => Just(usize::MAX)]
}

fn finite_m(m: &DMatrix<f64>) -> bool {
    finite(m.as_slice())
}

/// The quadratic map `z ↦ a + b z − z²` (fixed points, a fold at `(b − 1)² + 4a = 0`, period
/// doubling, chaos), with its exact Jacobian. Cheap: drives the analysis tools.
#[derive(Debug, Clone, Copy)]
struct Quadratic {
    a: f64,
    b: f64,
}

impl PoincareMap for Quadratic {
    fn dim(&self) -> usize {
        1
    }
    fn apply(&self, z: &[f64], jacobian: bool) -> Result<MapOutcome> {
        let zn = self.a + self.b * z[0] - z[0] * z[0];
        // an escaping orbit "falls", like a walker
        if !zn.is_finite() || zn.abs() > 1e6 {
            return Ok(MapOutcome::Failed {
                mode: gait_limit_cycle::FailureMode::Fell,
            });
        }
        Ok(MapOutcome::Step {
            z: vec![zn],
            duration: 1.0,
            jacobian: jacobian.then(|| DMatrix::from_element(1, 1, self.b - 2.0 * z[0])),
        })
    }
}

/// An affine map `z ↦ A z + c` with wild entries and no failure mode (its images may be
/// non-finite: the tools must not return them inside `Ok`).
#[derive(Debug, Clone)]
struct Affine {
    a: DMatrix<f64>,
    c: Vec<f64>,
}

impl PoincareMap for Affine {
    fn dim(&self) -> usize {
        self.c.len()
    }
    fn apply(&self, z: &[f64], jacobian: bool) -> Result<MapOutcome> {
        let zn = &self.a * DVector::from_column_slice(z) + DVector::from_column_slice(&self.c);
        Ok(MapOutcome::Step {
            z: zn.iter().copied().collect(),
            duration: 1.0,
            jacobian: jacobian.then(|| self.a.clone()),
        })
    }
}

fn affine() -> impl Strategy<Value = Affine> {
    (1usize..=2).prop_flat_map(|n| {
        (
            prop::collection::vec(prop_oneof![3 => -1.5..1.5f64, 1 => wild()], n * n),
            prop::collection::vec(wild(), n),
        )
            .prop_map(move |(a, c)| Affine {
                a: DMatrix::from_vec(n, n, a),
                c,
            })
    })
}

fn fp_options() -> impl Strategy<Value = FixedPointOptions> {
    (
        tol(),
        0usize..6,
        0usize..4,
        0usize..6,
        any::<bool>(),
        0usize..3,
    )
        .prop_map(
            |(tol, max_newton, max_halvings, fallback_iterations, fd, pre_iterations)| {
                FixedPointOptions {
                    tol,
                    max_newton,
                    max_halvings,
                    fallback_iterations,
                    jacobian: if fd {
                        JacobianMethod::FiniteDifference
                    } else {
                        JacobianMethod::Sensitivity
                    },
                    pre_iterations,
                }
            },
        )
}

fn check_fixed_point(fp: &gait_limit_cycle::FixedPoint) -> Result<(), TestCaseError> {
    prop_assert!(
        finite(&fp.z) && fp.duration.is_finite() && fp.residual.is_finite(),
        "{fp:?}"
    );
    prop_assert!(finite_m(&fp.jacobian));
    prop_assert!(
        fp.eigenvalues
            .iter()
            .all(|z| z.re.is_finite() && z.im.is_finite())
    );
    Ok(())
}

proptest! {
    #![proptest_config(config(2048))]

    /// Validated constructors: a typed error or finite parameters.
    #[test]
    fn constructors_validate(a in wild(), b in wild(), c in wild(), d in wild(), n in count()) {
        if let Ok(w) = SimplestWalker::new(a) {
            prop_assert!(w.gamma().is_finite() && finite(&w.seed()));
            if let Ok(w2) = w.with_ground_drop(b) { prop_assert!(w2.gamma() == w.gamma()); }
        }
        prop_assert!(min_strike_angle(a).is_nan() == a.is_nan() || min_strike_angle(a) >= 1e-3);
        if let Ok(p) = CompassParams::new(a.abs(), b.abs(), c.abs(), d, STANDARD_GRAVITY, 0.01) {
            prop_assert!(finite(&[p.hip_mass, p.foot_mass, p.leg_length, p.foot_radius]));
            prop_assert!(p.foot_radius >= 0.0 && p.foot_radius < p.leg_length);
            let w = CompassWalker::new(p);
            prop_assert!(finite(&w.seed()));
        }
        if let Ok(o) = StrideOptions::new(a, b, c) { prop_assert!(o.t_max.is_finite() && o.t_max > 0.0); }
        if let Ok(p) = OscillatorParams::new(a, b) { prop_assert!(p.mu() > 0.0 && p.k().is_finite()); }
        let _ = (VanDerPol::new(a, b), Rayleigh::new(a, b), Lienard::van_der_pol(a, b));
        if let Ok(d) = LienardDomain::new(a, n) {
            prop_assert!(d.x_max().is_finite() && d.intervals() >= 8 && d.intervals() % 2 == 0);
            if let Ok(d) = d.with_symmetry_tol(b) { prop_assert!(d.symmetry_tol() >= 0.0); }
            if let Ok(d) = d.with_f_growth(c) { prop_assert!(d.f_growth().is_finite()); }
        }
        if let Ok(ad) = Adaptation::new(a, b) { prop_assert!(ad.tau > 0.0 && ad.gain.is_finite()); }
        if let Ok(l) = LurieOscillator::van_der_pol_type(a, b) { prop_assert!(l.gain().is_finite()); }
        let _ = LurieOscillator::fitzhugh_nagumo_type(a, b, Adaptation::new(c, d).ok());
        // public fields bypass Adaptation::new: the oscillator re-validates them
        let hand = Adaptation { tau: c, gain: d };
        if LurieOscillator::fitzhugh_nagumo_type(1.0, 1.0, Some(hand)).is_ok() {
            prop_assert!(c.is_finite() && c > 0.0 && d.is_finite() && d > 0.0);
        }
        if let Ok(h) = HuntCrossley::new(a, b, c) {
            prop_assert!(finite(&[h.stiffness, h.damping, h.exponent]));
        }
        if let Ok(p) = CompliantParams::report_d5_1(a) {
            if let Ok(q) = p.with_compliant_legs(b, c) {
                let l = q.leg.expect("legs set");
                prop_assert!(l.stiffness.is_finite() && l.damping.is_finite());
            }
            if let Ok(q) = p.with_slope(b) { prop_assert!(q.slope_rad.is_finite()); }
            let law = TangentialLaw::RegularisedCoulomb { mu: c, v_eps: d };
            if let Ok(q) = p.with_tangential(law) { prop_assert_eq!(q.tangential, law); }
            let hc = HuntCrossley { stiffness: b, damping: c, exponent: d };
            if let Ok(q) = p.with_contact(hc) {
                prop_assert!(finite(&[q.contact.stiffness, q.contact.damping, q.contact.exponent]));
            }
        }
    }

    /// PassiveLti with wild 1×1 and 2×2 matrices (and an empty one): a typed error or a
    /// system whose KYP test passed on finite numbers.
    #[test]
    fn passive_lti_validates(n in 0usize..=2, v in prop::collection::vec(wild(), 12), d in wild()) {
        let a = DMatrix::from_iterator(n, n, v[0..4].iter().copied().take(n * n));
        let b = DVector::from_iterator(n, v[4..6].iter().copied().take(n));
        let p = DMatrix::from_iterator(n, n, v[8..12].iter().copied().take(n * n));
        // C = P B keeps the last condition satisfiable
        let c = &p * &b;
        if let Ok(g) = PassiveLti::new(a, b, c, p) {
            prop_assert!(g.dim() == n && n > 0);
        }
        let _ = PassiveLti::damped_resonator(d);
        let _ = PassiveLti::first_order(d);
    }

    /// Eigenvalues of wild matrices end (bounded Schur iteration): all finite, or all NaN
    /// (the documented outcome for non-finite or non-converging input).
    #[test]
    fn sorted_eigenvalues_end(n in 0usize..=3, v in prop::collection::vec(wild(), 9)) {
        let m = DMatrix::from_iterator(n, n, v.into_iter().take(n * n));
        let e = sorted_eigenvalues(&m);
        prop_assert_eq!(e.len(), n);
        let all_finite = e.iter().all(|z| z.re.is_finite() && z.im.is_finite());
        let all_nan = e.iter().all(|z| z.re.is_nan());
        prop_assert!(all_finite || all_nan);
        if finite_m(&m) && m.amax() < 1e100 {
            prop_assert!(all_finite, "{m} gave {e:?}");
        }
    }

    /// Central differences stay finite for finite f at finite points, even next to f64::MAX
    /// (one-sided there).
    #[test]
    fn central_differences_near_overflow(x in prop::collection::vec(wild(), 2)) {
        let mut jac = DMatrix::zeros(2, 2);
        central_difference_jacobian(|y, f| { f[0] = y[0].sin() + y[1].cos(); f[1] = y[0].tanh() * 0.5; }, &x, &mut jac);
        if finite(&x) {
            prop_assert!(finite_m(&jac), "{x:?} gave {jac}");
        }
    }

    /// The Rayleigh → Van der Pol residual: a typed error or a finite number.
    #[test]
    fn rayleigh_residual_is_finite(mu in wild(), k in wild(), x in wild(), v in wild(), s in wild()) {
        if let Ok(r) = Rayleigh::new(mu, k)
            && let Ok(res) = rayleigh_to_van_der_pol_residual(&r, [x, v], s)
        {
            prop_assert!(res.is_finite());
        }
    }
}

proptest! {
    #![proptest_config(config(512))]

    /// Fixed points, period detection and basin cells of cheap synthetic maps with wild
    /// seeds and options: typed errors or finite results, always ending.
    #[test]
    fn fixed_points_and_periods_of_synthetic_maps(
        (qa, qb) in (prop_oneof![3 => -1.0..1.0f64, 1 => wild()], prop_oneof![3 => -1.0..3.5f64, 1 => wild()]),
        m in affine(),
        seed in prop::collection::vec(wild(), 2),
        opts in fp_options(),
        (transient, record, max_period) in (count(), 0usize..6, count()),
        ptol in tol(),
        (rel_step, conv) in (wild(), prop::option::of(wild())),
        p in 0usize..3,
    ) {
        let q = Quadratic { a: qa, b: qb };
        if let Ok(fp) = find_fixed_point(&q, &seed[..1], &opts) {
            check_fixed_point(&fp)?;
            prop_assert!(fp.residual <= 10.0 * opts.tol);
        }
        let it = Iterated { map: &q, p };
        if let Ok(fp) = find_fixed_point(&it, &seed[..1], &opts) { check_fixed_point(&fp)?; }
        let r = m.dim();
        if let Ok(fp) = find_fixed_point(&m, &seed[..r], &opts) { check_fixed_point(&fp)?; }
        if let Ok(j) = m.jacobian_fd(&seed[..r], rel_step) { prop_assert!(finite_m(&j)); }
        let po = PeriodOptions { transient: transient.min(50), record, max_period, tol: ptol };
        let per = detect_period(&q, &seed[..1], &po);
        if let Ok(Periodicity::Period { p, points }) = per {
            prop_assert!(p >= 1 && points.iter().all(|z| finite(z)));
        }
        // transient + record overflowing usize is a typed error, not a panic
        let huge = PeriodOptions { transient: usize::MAX, record: 1, max_period: 1, tol: 1e-9 };
        prop_assert!(detect_period(&q, &seed[..1], &huge).is_err());
        let crit = BasinCriterion { steps: record, convergence_tol: conv , rule: gait_limit_cycle::ConvergenceRule::AfterAllStrides};
        if let Ok(c) = basin_cell(&q, &seed[..1], &[0.5], &crit) {
            prop_assert!(c.steps <= record);
        }
        if let Ok(cols) = bifurcation_diagram(|b| Ok(Quadratic { a: qa, b }), &[qb, 0.5 * qb], &seed[..1], transient.min(20), record) {
            for col in cols {
                prop_assert!(col.points.iter().all(|z| finite(z)));
            }
        }
    }

    /// Continuation, directional robustness and basins of synthetic maps with wild ranges,
    /// steps, tolerances and grids: typed errors or finite results, always ending (a `tol`
    /// below the spacing of f64, a zero `min_step`, infinite parameter ends and a period of
    /// 0 used to loop forever or return nonsense).
    #[test]
    fn continuation_and_robustness_of_synthetic_maps(
        (mu0, mu_end) in (prop_oneof![3 => -0.2..0.0f64, 1 => wild()], prop_oneof![3 => 0.0..0.3f64, 1 => wild()]),
        (step, min_step) in (prop_oneof![3 => Just(0.05), 1 => wild()], prop_oneof![3 => Just(1e-3), 1 => wild()]),
        p in 0usize..3,
        (s_max, dtol, scan) in (wild(), tol(), 0usize..5),
        dir in prop::collection::vec(wild(), 1),
        (range, n_grid) in (prop::collection::vec(wild(), 2), (0usize..4, prop_oneof![3 => 0usize..4, 1 => Just(usize::MAX)])),
        conv in prop::option::of(wild()),
    ) {
        let opts = ContinuationOptions {
            step,
            min_step,
            fixed_point: FixedPointOptions { max_newton: 8, ..FixedPointOptions::default() },
        };
        // z ↦ μ + 0.5 z: fixed point 2μ, multiplier 0.5
        let family = |mu: f64| Ok(Quadratic { a: mu, b: 0.5 + 0.0 * mu });
        if let Ok(b) = continue_branch(family, mu0, mu_end, &[2.0 * mu0], p, &opts) {
            prop_assert!(b.period == p && p >= 1);
            prop_assert!(b.points.iter().all(|pt| pt.parameter.is_finite() && finite(&pt.z)));
            prop_assert!(b.bifurcations.iter().all(|x| x.parameter.is_finite()));
        }
        let q = Quadratic { a: 0.0, b: 0.5 };
        let crit = BasinCriterion { steps: 3, convergence_tol: conv , rule: gait_limit_cycle::ConvergenceRule::AfterAllStrides};
        if let Ok((s, _)) = largest_disturbance(&q, &[0.0], &dir, &ScanOptions { max: s_max, scan, tol: dtol }, &crit) {
            prop_assert!(s.is_finite() && s >= 0.0 && s <= s_max);
        }
        let grid = BasinGrid { axes: [0, 0], ranges: [[range[0], range[1]], [range[0], range[1]]], counts: [n_grid.0, n_grid.1] };
        if let Ok(cells) = basin_of_attraction(&q, &[0.0], &grid, &crit, &|| {}) {
            prop_assert_eq!(cells.len(), n_grid.0 * n_grid.1);
        }
    }
}

proptest! {
    #![proptest_config(config(160))]

    /// Walker strides from wild starts, slopes, drops and options (loose tolerances, short
    /// `t_max`): a typed failure or error, or a finite stride; trajectories bounded in size.
    #[test]
    fn walker_strides_are_typed(
        gamma in prop_oneof![3 => 0.0..0.02f64, 1 => wild()],
        dz in prop::collection::vec(prop_oneof![3 => -0.05..0.05f64, 1 => wild()], 3),
        drop in prop_oneof![3 => -0.01..0.01f64, 1 => wild()],
        t_max in prop_oneof![3 => 0.5..6.0f64, 1 => wild()],
        rtol in prop_oneof![3 => Just(1e-6), 1 => wild()],
        dt in prop_oneof![3 => 0.05..1.0f64, 1 => wild()],
        sens in any::<bool>(),
        compass in any::<bool>(),
    ) {
        let Ok(opts) = StrideOptions::new(rtol, 1e-6, t_max) else { return Ok(()) };
        let check = |o: StrideOutcome| -> Result<(), TestCaseError> {
            match o {
                StrideOutcome::Step(s) => {
                    prop_assert!(s.duration.is_finite() && finite(&s.x_minus) && finite(&s.x_plus));
                    prop_assert!(s.sensitivity.as_ref().is_none_or(finite_m));
                }
                StrideOutcome::Failed { t, x, .. } => prop_assert!(t.is_finite() && finite(&x)),
            }
            Ok(())
        };
        if compass {
            let Ok(w) = CompassWalker::report_d5_1(gamma) else { return Ok(()) };
            let Ok(w) = w.with_ground_drop(drop) else { return Ok(()) };
            let s = w.seed();
            let z: Vec<f64> = s.iter().zip(&dz).map(|(a, b)| a + b).collect();
            let mut x = [0.0; 4];
            w.lift(&z, &mut x);
            if let Ok(o) = simulate_stride(&w, &x, sens, &opts) { check(o)?; }
            if let Ok(Some(tr)) = stride_trajectory(&w, &x, dt, &opts) {
                prop_assert!(tr.iter().all(|(t, y)| t.is_finite() && finite(y)));
            }
        } else {
            let Ok(w) = SimplestWalker::garcia_1998(gamma) else { return Ok(()) };
            let Ok(w) = w.with_ground_drop(drop) else { return Ok(()) };
            let s = w.seed();
            let z = [s[0] + dz[0], s[1] + dz[1]];
            let mut x = [0.0; 4];
            w.lift(&z, &mut x);
            if let Ok(o) = simulate_stride(&w, &x, sens, &opts) { check(o)?; }
            if let Ok(m) = saltation(&w, 0, &x) { prop_assert!(finite_m(&m)); }
            if let Ok(Some(tr)) = stride_trajectory(&w, &x, dt, &opts) {
                prop_assert!(tr.len() <= gait_limit_cycle::MAX_TRAJECTORY_SAMPLES);
                prop_assert!(tr.iter().all(|(t, y)| t.is_finite() && finite(y)));
            }
            let map = StrideMap::new(&w, opts.clone());
            let fpo = FixedPointOptions { max_newton: 4, fallback_iterations: 3, tol: 1e-6, ..FixedPointOptions::default() };
            if let Ok(fp) = find_fixed_point(&map, &z, &fpo) { check_fixed_point(&fp)?; }
        }
        // a hand-built compass walker with zero masses: typed errors, never NaN inside Ok
        let p = CompassParams { hip_mass: 0.0, foot_mass: 0.0, ..CompassParams::report_d5_1(0.01).expect("valid") };
        let w = CompassWalker::new(p);
        let x = [0.2, 0.4, -1.0, 0.3];
        if let Ok(o) = simulate_stride(&w, &x, sens, &opts) { check(o)?; }
        let mut out = [0.0; 4];
        w.reset(0, &x, &mut out);
    }

    /// Limit cycles of Van der Pol / Rayleigh / Lurie oscillators from wild guesses, sections
    /// and options; critical gains with wild `k_max`; Liénard checks of wild polynomials on
    /// wild domains. Typed errors or finite results, always ending.
    #[test]
    fn oscillators_cycles_and_checks(
        mu in prop_oneof![3 => 0.2..3.0f64, 1 => wild()],
        guess in prop::collection::vec(prop_oneof![3 => -3.0..3.0f64, 1 => wild()], 2),
        (offset, normal) in (prop_oneof![3 => Just(0.0), 1 => wild()], prop::collection::vec(prop_oneof![3 => Just(1.0), 1 => wild()], 2)),
        samples in prop_oneof![3 => 0usize..20, 1 => Just(usize::MAX)],
        (k_max, gain_samples) in (prop_oneof![2 => 0.5..10.0f64, 1 => Just(1e5), 1 => Just(1e300), 1 => wild()], 0usize..40),
        (x_max, intervals, coef) in (wild(), prop_oneof![3 => 8usize..64, 1 => count()], wild()),
        rayleigh in any::<bool>(),
    ) {
        let solver = SolverOptions::new(1e-8, 1e-8).expect("valid").with_max_steps(20_000).expect("valid");
        let opts = CycleOptions {
            solver,
            transient_crossings: 2,
            max_return_time: 50.0,
            newton_tol: 1e-7,
            max_newton: 6,
            samples,
        };
        let section = Section { normal: DVector::from_vec(normal), offset, direction: Direction::Falling };
        let found = if rayleigh {
            Rayleigh::new(mu, 1.0).ok().map(|s| find_limit_cycle(&s, &guess, &section, &opts))
        } else {
            VanDerPol::new(mu, 1.0).ok().map(|s| find_limit_cycle(&s, &guess, &section, &opts))
        };
        if let Some(Ok(c)) = found {
            prop_assert!(c.period.is_finite() && c.period > 0.0 && finite(c.x0.as_slice()));
            prop_assert!(finite_m(&c.monodromy) && c.residual.is_finite());
            prop_assert!(c.multipliers.iter().all(|z| z.re.is_finite() && z.im.is_finite()));
            prop_assert!(c.trajectory.iter().all(|(t, x)| t.is_finite() && finite(x)));
        }
        if let Ok(l) = LurieOscillator::van_der_pol_type(mu, 1.0)
            && let Ok(g) = l.critical_gain(k_max, gain_samples)
        {
            prop_assert!(finite(&[g.k_star, g.omega, g.speed]) && g.k_star > 0.0);
        }
        if let Ok(l) = LurieOscillator::fitzhugh_nagumo_type(mu, 2.0, None)
            && let Ok(g) = l.critical_gain(k_max, gain_samples)
        {
            prop_assert!(finite(&[g.k_star, g.omega, g.speed]));
            let _ = l.dim();
        }
        if let Ok(d) = LienardDomain::new(x_max, intervals) {
            let l = Lienard::new(Box::new(move |x| (x * x - 1.0) * coef), Box::new(move |x| x * coef));
            let r = check_lienard(&l, &d);
            for c in [r.c1_differentiable, r.c2_g_odd, r.c3_g_positive, r.c4_f_even, r.c5_antiderivative] {
                prop_assert!(c.holds == c.fails_at.is_none());
                prop_assert!(c.fails_at.is_none_or(f64::is_finite));
            }
            prop_assert!(r.zero_a.is_none_or(f64::is_finite));
        }
    }
}

/// Regression: the bisection of `largest_disturbance` looped forever when `tol` was below the
/// spacing of f64 near the boundary (`h − lo` stuck at one ulp > tol); the same loop in
/// `step_down_robustness` and `LurieOscillator::critical_gain`. Now it stops when the
/// midpoint no longer moves.
#[test]
fn bisection_below_f64_spacing_ends() {
    // z ↦ 0.5 z: every disturbance converges back, so with s_max beyond the "basin" of a
    // map that fails above |z| = 1e6 the boundary is near 2e6
    let q = Quadratic { a: 0.0, b: 0.5 };
    let crit = BasinCriterion {
        steps: 1,
        convergence_tol: None,
        rule: gait_limit_cycle::ConvergenceRule::AfterAllStrides,
    };
    let (s, mode) = largest_disturbance(
        &q,
        &[0.0],
        &[1.0],
        &ScanOptions {
            max: 1e7,
            scan: 3,
            tol: 5e-324,
        },
        &crit,
    )
    .unwrap();
    assert!(s > 0.0 && s < 1e7 && mode.is_some(), "{s} {mode:?}");
    let w = SimplestWalker::garcia_1998(0.009).unwrap();
    let z = w.seed();
    let opts = StrideOptions::new(1e-6, 1e-6, 6.0).unwrap();
    // fails from the first height: the result is 0 without an endless bisection
    let r = step_down_robustness(
        &StrideMap::new(&w, opts),
        &[z.to_vec()],
        &ScanOptions {
            max: 1e300,
            scan: 1,
            tol: 5e-324,
        },
        &BasinCriterion {
            steps: 1,
            convergence_tol: None,
            rule: gait_limit_cycle::ConvergenceRule::AfterAllStrides,
        },
    )
    .unwrap();
    assert!(r.0.is_finite());
    // k* = d for the Van der Pol type (A_k = [[0, 1], [−1, k − d]]); at d = 1e5 the spacing
    // of f64 near k* is 1.5e-11 > the bisection tolerance 1e-12
    let l = LurieOscillator::van_der_pol_type(1e5, 1.0).unwrap();
    let g = l.critical_gain(2e5, 2).unwrap();
    assert!((g.k_star - 1e5).abs() < 1e-9 * 1e5, "{g:?}");
}

/// Regression: `continue_branch` with `min_step = 0` stood still forever once the step had
/// halved to 0, and with `mu_end = ∞` never reached the end; a period of 0 was accepted.
#[test]
fn degenerate_continuation_options_are_typed_errors() {
    let family = |mu: f64| Ok(Quadratic { a: mu, b: 0.5 });
    let zero_min = ContinuationOptions {
        min_step: 0.0,
        ..ContinuationOptions::default()
    };
    assert!(matches!(
        continue_branch(family, 0.0, 1.0, &[0.0], 1, &zero_min),
        Err(Error::OutOfRange { .. })
    ));
    let d = ContinuationOptions::default();
    assert!(matches!(
        continue_branch(family, 0.0, f64::INFINITY, &[0.0], 1, &d),
        Err(Error::InvalidRange { .. })
    ));
    assert!(matches!(
        continue_branch(family, 0.0, 1.0, &[0.0], 0, &d),
        Err(Error::InvalidCount { .. })
    ));
}

/// Regression: `stride_trajectory` with `dt = 1e-300` never advanced its sample time
/// (`next += dt` is `next`) and looped forever; a tiny finite `dt` tried to allocate
/// `t_max/dt` states. Now a typed `InvalidCount`.
#[test]
fn tiny_trajectory_step_is_a_typed_error() {
    let w = SimplestWalker::garcia_1998(0.009).unwrap();
    let mut x = [0.0; 4];
    w.lift(&w.seed(), &mut x);
    for dt in [1e-300, 1e-9] {
        assert!(matches!(
            stride_trajectory(&w, &x, dt, &StrideOptions::default()),
            Err(Error::InvalidCount { .. })
        ));
    }
}

/// Regression: a passive-looking system with entries near f64::MAX overflowed the KYP test
/// (∞/NaN defects pass `defect > tol`) and was accepted; now a typed `OutOfRange`.
#[test]
fn overflowing_kyp_test_is_rejected() {
    let big = 1e200;
    let r = PassiveLti::new(
        DMatrix::from_element(1, 1, big),
        DVector::from_element(1, 1.0),
        DVector::from_element(1, 1.0),
        DMatrix::identity(1, 1),
    );
    assert!(matches!(r, Err(Error::OutOfRange { .. })), "{r:?}");
}

/// A zero-mass compass walker built by hand (public fields bypass `CompassParams::new`):
/// its singular mass matrix gives a non-finite right-hand side, which the integrator turns
/// into a typed error (and a non-finite reset would be one too: `simulate_stride` checks
/// `x⁺`).
#[test]
fn hand_built_zero_mass_walker_gives_typed_errors() {
    let p = CompassParams {
        hip_mass: 0.0,
        foot_mass: 0.0,
        ..CompassParams::report_d5_1(0.01).unwrap()
    };
    let w = CompassWalker::new(p);
    let mut x = [0.0; 4];
    w.lift(&w.seed(), &mut x);
    let o = simulate_stride(&w, &x, false, &StrideOptions::default());
    assert!(o.is_err(), "{o:?}");
    let _ = w.dim();
}

/// Regression: `passivity_defect` skipped a NaN sample (`f64::max` ignores NaN) and reported
/// a passive-looking defect; now NaN propagates (documented outcome of an infallible check).
#[test]
fn passivity_defect_propagates_nan() {
    let l = LurieOscillator::van_der_pol_type(1.0, 2.0).unwrap();
    let ok = [(0.0, vec![0.1, 0.0]), (0.1, vec![0.1, 0.05])];
    assert!(l.passivity_defect(&ok).is_finite());
    let bad = [(0.0, vec![0.1, 0.0]), (0.1, vec![f64::NAN, 0.05])];
    assert!(l.passivity_defect(&bad).is_nan());
    assert_eq!(l.passivity_defect(&[]), 0.0);
}
