//! Implicit Radau IIA of order 5 (Hairer & Wanner's RADAU5): simplified Newton iterations on
//! the transformed stage equations, embedded error estimate, Gustafsson step control and the
//! collocation polynomial as dense output.

// Hairer's RADAU5 constants are kept with their published digits (rounded by the compiler).
#![allow(clippy::excessive_precision)]

use nalgebra::{Complex, DMatrix};

use super::events::EventTracker;
use super::linalg::DenseLu;
use super::{
    Budget, EventFunctions, EventHit, MAX_NONFINITE_RETRIES, NoEvents, OdeSystem, SolverOptions,
    SolverStats, StepOutcome, Stepper, assert_in_last_step, begin_attempt, check_construction,
    check_finite_state, check_len, check_start, checked_t_end, initial_step, stepper_common,
};
use crate::Error;

// Nodes c1, c2 (c3 = 1) of the 3-stage Radau IIA method: roots of the Radau polynomial,
// c = (4 ∓ √6)/10.
const SQ6: f64 = 2.449_489_742_783_178;
const C1: f64 = (4.0 - SQ6) / 10.0;
const C2: f64 = (4.0 + SQ6) / 10.0;
const C1M1: f64 = C1 - 1.0;
const C2M1: f64 = C2 - 1.0;
const C1MC2: f64 = C1 - C2;
// Error-estimate coefficients (Hairer & Wanner 1996, Sec. IV.8, eq. 8.19): γ0 = 1/U1 and
// e = γ0 (b̂ − b) expressed on the stage increments: DD = (−(13+7√6)/3, (−13+7√6)/3, −1/3).
const DD1: f64 = -(13.0 + 7.0 * SQ6) / 3.0;
const DD2: f64 = (-13.0 + 7.0 * SQ6) / 3.0;
const DD3: f64 = -1.0 / 3.0;
// Eigenvalues of A⁻¹: one real γ = U1 and a complex pair α ± iβ (Hairer's RADAU5 constants:
// γ = 30/(6 + 81^(1/3) − 9^(1/3)), α + iβ = (12 − 81^(1/3) + 9^(1/3) ± i√3 (81^(1/3) + 9^(1/3)))/60
// inverted), checked against the Butcher matrix in the unit tests.
const U1: f64 = 3.637_834_252_744_496;
const ALPH: f64 = 2.681_082_873_627_752_3;
const BETA: f64 = 3.050_430_199_247_410_5;
// T and T⁻¹ with T⁻¹ A⁻¹ T = [[γ, 0, 0], [0, α, −β], [0, β, α]] (Hairer's RADAU5; T32 = 1,
// T33 = 0).
const T11: f64 = 9.123_239_487_089_294_279_2e-2;
const T12: f64 = -0.141_255_295_020_954_208_43;
const T13: f64 = -3.002_919_410_514_742_449_2e-2;
const T21: f64 = 0.241_717_932_707_107_018_96;
const T22: f64 = 0.204_129_352_293_799_931_99;
const T23: f64 = 0.382_942_112_757_261_937_79;
const T31: f64 = 0.966_048_182_615_092_936_19;
const TI11: f64 = 4.325_579_890_063_155_351_0;
const TI12: f64 = 0.339_199_251_815_809_869_54;
const TI13: f64 = 0.541_770_539_935_874_871_19;
const TI21: f64 = -4.178_718_591_551_904_727_3;
const TI22: f64 = -0.327_682_820_761_062_387_08;
const TI23: f64 = 0.476_623_554_500_550_451_96;
const TI31: f64 = -0.502_872_634_945_786_875_95;
const TI32: f64 = 2.571_926_949_855_605_429_2;
const TI33: f64 = -0.596_039_204_828_224_924_97;

/// Largest number of simplified Newton iterations per step (Hairer's default `NIT = 7`).
pub const RADAU5_MAX_NEWTON: usize = 7;
/// Jacobian reuse threshold (Hairer's `THET = 0.001`): the Jacobian is kept for the next step
/// when the observed Newton contraction rate θ is below it.
const THET: f64 = 0.001;
/// Safety factor of the step-size prediction (Hairer's `SAFE`).
const SAFE: f64 = 0.9;
/// Step-size ratio bounds 1/5 ≤ h_new/h ≤ 8 (Hairer's `FACL = 5`, `FACR = 1/8`).
const FAC_L: f64 = 5.0;
const FAC_R: f64 = 0.125;
/// Keep h (and the LU factors) when 1 ≤ h_new/h ≤ 1.2 (Hairer's `QUOT1`, `QUOT2`).
const QUOT1: f64 = 1.0;
const QUOT2: f64 = 1.2;
/// Consecutive singular iteration matrices tolerated (each halves h) before
/// [`Error::Singular`] (Hairer's limit).
const MAX_SINGULAR: usize = 5;

/// Tolerances as RADAU5 uses them internally (Hairer & Wanner 1996, Sec. IV.8): the embedded
/// estimate is of order 3, so the user's `rtol` is mapped to `rtol' = 0.1 rtol^(2/3)` and
/// `atol'_i = rtol' · atol_i/rtol`.
fn internal_tolerances(rtol: f64, atol: &mut [f64]) -> f64 {
    let rtol_internal = 0.1 * rtol.powf(2.0 / 3.0);
    for a in atol {
        *a *= rtol_internal / rtol;
    }
    rtol_internal
}

/// Outcome of one simplified Newton solve.
enum Newton {
    Converged,
    /// Too slow or diverging: retry with `h · factor`.
    Failed(f64),
    /// A stage value was not finite.
    NonFinite,
}

/// Implicit Radau IIA stepper of order 5 (3 stages, stage order 3, L-stable; Hairer & Wanner's
/// RADAU5) with event location.
///
/// ```text
/// stages  z_i = h Σ_j a_ij f(t + c_j h, x + z_j),  c = ((4−√6)/10, (4+√6)/10, 1),  x⁺ = x + z_3
/// Newton  simplified, with the Jacobian J = ∂f/∂x at the step start: after the transformation
///         T⁻¹A⁻¹T = diag(γ, [[α, −β], [β, α]]) one real n×n system (γ/h I − J) and one complex
///         n×n system ((α + iβ)/h I − J) per iteration, at most 7 iterations,
///         stopped when  η ‖Δz‖ ≤ κ_N,  η = θ/(1−θ),  κ_N = max(10 ε/rtol', min(0.03, √rtol'))
/// error   err = (γ/h I − J)⁻¹ (f(t, x) + (DD₁ z₁ + DD₂ z₂ + DD₃ z₃)/h)      (order 3),
///         with one extra filtering solve after a rejection or at the first step
/// control h_new = h / clamp(err^(1/4) / fac, 1/8, 5),  fac = min(0.9, 0.9 (1 + 2·7)/(k + 2·7))
///         (k Newton iterations), combined with Gustafsson's predictive controller;
///         h is kept (LU reused) when 1 ≤ h_new/h ≤ 1.2; J is reused while θ ≤ 0.001
/// dense   the collocation polynomial of degree 3 through x, x + z_1, x + z_2, x + z_3
/// ```
///
/// Error norm: the weighted RMS norm of the [module docs](super) with weights
/// `atol' + rtol' |x_i(t_n)|` (the start of the step, as RADAU5), where the user's tolerances are
/// transformed as RADAU5 does, `rtol' = 0.1 rtol^(2/3)`, `atol' = rtol' atol/rtol`, so that the
/// global error is of the order of `rtol` for the order-3 estimate.
///
/// The Jacobian comes from [`OdeSystem::jacobian`] (finite differences unless the model
/// overrides it).
///
/// # Errors
/// Besides those of the [module docs](super): [`Error::Singular`] after
/// 5 consecutive singular iteration matrices (each halves h). A failed Newton iteration halves
/// (or, if it diverges slowly, shrinks) h and retries; repeated failure ends in
/// [`Error::StepSizeUnderflow`] or [`Error::TooManySteps`].
///
/// # Examples
/// The stiff linear problem `x' = −1000 (x − cos t)` integrated with far fewer steps than its
/// explicit stability limit (h < 3.3 ms) would allow:
/// ```
/// use phs_core::ode::{FnSystem, NoEvents, Radau5, SolverOptions, StepOutcome, Stepper};
/// let sys = FnSystem::new(1, |t: f64, x: &[f64], dx: &mut [f64]| dx[0] = -1000.0 * (x[0] - t.cos()));
/// let opts = SolverOptions::new(1e-8, 1e-10)?;
/// let mut s = Radau5::new(sys, NoEvents, 0.0, &[1.0], 10.0, &opts)?;
/// while s.step()? != StepOutcome::ReachedEnd {}
/// // slow manifold x ≈ cos t + sin t / 1000 (transient decays as e^(−1000 t))
/// let exact = (1000.0f64.powi(2) * 10.0f64.cos() + 1000.0 * 10.0f64.sin()) / (1000.0f64.powi(2) + 1.0);
/// approx::assert_abs_diff_eq!(s.x()[0], exact, epsilon = 1e-7);
/// assert!(s.stats().steps < 300, "{:?}", s.stats());
/// # Ok::<(), phs_core::Error>(())
/// ```
pub struct Radau5<S: OdeSystem, E = NoEvents> {
    sys: S,
    ws: S::Workspace,
    tracker: EventTracker<E>,
    /// Internal (transformed) tolerances: rtol' and atol'_i per component.
    rtol: f64,
    atol: Vec<f64>,
    h_max: f64,
    h_initial: Option<f64>,
    budget: Budget,
    fnewt: f64,
    t: f64,
    t_end: f64,
    t_prev: f64,
    /// Step size of the next attempt.
    h: f64,
    x: Vec<f64>,
    /// f(t, x) at the current point.
    f0: Vec<f64>,
    /// Weights atol' + rtol' |x|.
    scal: Vec<f64>,
    jac: DMatrix<f64>,
    /// Whether `jac` was evaluated at the current (t, x).
    jac_current: bool,
    /// Whether a new Jacobian is needed before the next attempt.
    need_jac: bool,
    e1: DenseLu<f64>,
    e2: DenseLu<Complex<f64>>,
    /// Step size the LU factors belong to (NaN: none).
    h_lu: f64,
    /// Stage increments z (physical) and transformed w.
    z: [Vec<f64>; 3],
    w: [Vec<f64>; 3],
    x_stage: Vec<f64>,
    cbuf: Vec<Complex<f64>>,
    err_vec: Vec<f64>,
    err_tmp: Vec<f64>,
    /// Dense output: x_new, and the 3 divided-difference coefficients of the last step.
    cont: [Vec<f64>; 4],
    t_dense: f64,
    h_dense: f64,
    /// Newton convergence memory.
    faccon: f64,
    theta: f64,
    /// Gustafsson controller memory.
    h_acc: f64,
    err_acc: f64,
    n_accepted: usize,
    /// First step after a (re)start: zero Newton start, filtered error estimate.
    first: bool,
    /// Start the Newton iteration from zero (after a terminal event).
    zero_start: bool,
    finished: bool,
    stats: SolverStats,
}

stepper_common!(
    Radau5,
    debug: [],
    /// Create a stepper at `(t0, x0)` integrating towards `t_end > t0` (s), with a fresh
    /// workspace of the model ([`OdeSystem::workspace`]).
    ///
    /// # Errors
    /// Invalid options ([`SolverOptions::validate`]); [`Error::DimensionMismatch`] if
    /// `x0.len() != sys.dim()` or the `atol_vector` length differs; [`Error::NonFinite`] for
    /// non-finite `t0`, `t_end` or `x0`; [`Error::NonPositive`] if `t_end ≤ t0`;
    /// [`Error::NonFiniteState`] if `f(t0, x0)` is not finite; the model's errors.
);

impl<S: OdeSystem, E: EventFunctions> Radau5<S, E> {
    /// As [`Radau5::new`] with a caller-provided workspace (e.g. one recovered with
    /// [`Radau5::into_workspace`] from an earlier solve).
    ///
    /// # Errors
    /// As [`Radau5::new`].
    pub fn with_workspace(
        sys: S,
        ws: S::Workspace,
        events: E,
        t0: f64,
        x0: &[f64],
        t_end: f64,
        opts: &SolverOptions,
    ) -> Result<Self, S::Error> {
        let n = sys.dim();
        check_construction(n, t0, x0, t_end, opts)?;
        let mut atol = opts.atol_components(n)?;
        let rtol = internal_tolerances(opts.tolerances.rtol, &mut atol);
        let fnewt = (10.0 * f64::EPSILON / rtol).max(0.03f64.min(rtol.sqrt()));
        let z = || vec![0.0; n];
        let mut s = Self {
            sys,
            ws,
            tracker: EventTracker::new(events, n),
            rtol,
            atol,
            h_max: opts.h_max,
            h_initial: opts.h_initial,
            budget: Budget::new(opts),
            fnewt,
            t: t0,
            t_end,
            t_prev: t0,
            h: 0.0,
            x: x0.to_vec(),
            f0: z(),
            scal: z(),
            jac: DMatrix::zeros(n, n),
            jac_current: false,
            need_jac: true,
            e1: DenseLu::new(n, 0.0),
            e2: DenseLu::new(n, Complex::new(0.0, 0.0)),
            h_lu: f64::NAN,
            z: [z(), z(), z()],
            w: [z(), z(), z()],
            x_stage: z(),
            cbuf: vec![Complex::new(0.0, 0.0); n],
            err_vec: z(),
            err_tmp: z(),
            cont: [z(), z(), z(), z()],
            t_dense: t0,
            h_dense: 1.0,
            faccon: 1.0,
            theta: THET,
            h_acc: 0.0,
            err_acc: 1e-2,
            n_accepted: 0,
            first: true,
            zero_start: true,
            finished: false,
            stats: SolverStats::default(),
        };
        s.restart()?;
        Ok(s)
    }

    fn restart(&mut self) -> Result<(), S::Error> {
        self.finished = false;
        self.t_prev = self.t;
        self.t_dense = self.t;
        self.h_dense = 1.0;
        self.cont[0].copy_from_slice(&self.x);
        for c in &mut self.cont[1..] {
            c.fill(0.0);
        }
        self.first = true;
        self.zero_start = true;
        self.need_jac = true;
        self.jac_current = false;
        self.h_lu = f64::NAN;
        self.faccon = 1.0;
        self.theta = THET;
        self.n_accepted = 0;
        self.err_acc = 1e-2;
        self.eval_f0()?;
        self.update_scal();
        self.h = match self.h_initial {
            Some(h) => h,
            None => {
                self.stats.rhs_evals += 1;
                initial_step(
                    &self.sys,
                    &mut self.ws,
                    self.t,
                    &self.x,
                    &self.f0,
                    3,
                    self.h_max.min(self.t_end - self.t),
                    (self.rtol, &self.atol),
                    &mut self.x_stage,
                    &mut self.err_tmp,
                )?
            }
        };
        Ok(self.tracker.init(self.t, &self.x, &mut self.stats)?)
    }

    fn eval_f0(&mut self) -> Result<(), S::Error> {
        self.stats.rhs_evals += 1;
        self.sys.rhs(self.t, &self.x, &mut self.f0, &mut self.ws)?;
        check_finite_state("right-hand side", self.t, &self.f0)?;
        Ok(())
    }

    fn update_scal(&mut self) {
        for ((s, x), a) in self.scal.iter_mut().zip(&self.x).zip(&self.atol) {
            *s = a + self.rtol * x.abs();
        }
    }

    /// Weighted RMS norm with the current weights over `k` stacked vectors.
    fn norm(&self, vs: &[&Vec<f64>]) -> f64 {
        let mut s = 0.0;
        let mut count = 0usize;
        for v in vs {
            for (vi, si) in v.iter().zip(&self.scal) {
                let r = vi / si;
                s += r * r;
            }
            count += v.len();
        }
        if count == 0 {
            0.0
        } else {
            (s / count as f64).sqrt()
        }
    }

    /// Build and factor `γ/h I − J` and `(α + iβ)/h I − J`. Returns false if singular.
    fn decompose(&mut self, h: f64) -> bool {
        let n = self.x.len();
        let fac1 = U1 / h;
        let (alphn, betan) = (ALPH / h, BETA / h);
        for i in 0..n {
            for j in 0..n {
                let jij = self.jac[(i, j)];
                let d = if i == j { 1.0 } else { 0.0 };
                self.e1.a[i * n + j] = fac1 * d - jij;
                self.e2.a[i * n + j] = Complex::new(alphn * d - jij, betan * d);
            }
        }
        self.stats.lu_decompositions += 1;
        let ok = self.e1.factor() && self.e2.factor();
        self.h_lu = if ok { h } else { f64::NAN };
        ok
    }

    /// Starting values of the Newton iteration: zero, or the extrapolated collocation
    /// polynomial of the previous step.
    fn newton_start(&mut self, h: f64) {
        let n = self.x.len();
        if self.first || self.zero_start {
            for k in 0..3 {
                self.z[k].fill(0.0);
                self.w[k].fill(0.0);
            }
            return;
        }
        let c3q = h / self.h_dense;
        let (c1q, c2q) = (C1 * c3q, C2 * c3q);
        let [_, a1, a2, a3] = &self.cont;
        for i in 0..n {
            let (ak1, ak2, ak3) = (a1[i], a2[i], a3[i]);
            let z1 = c1q * (ak1 + (c1q - C2M1) * (ak2 + (c1q - C1M1) * ak3));
            let z2 = c2q * (ak1 + (c2q - C2M1) * (ak2 + (c2q - C1M1) * ak3));
            let z3 = c3q * (ak1 + (c3q - C2M1) * (ak2 + (c3q - C1M1) * ak3));
            self.z[0][i] = z1;
            self.z[1][i] = z2;
            self.z[2][i] = z3;
            self.w[0][i] = TI11 * z1 + TI12 * z2 + TI13 * z3;
            self.w[1][i] = TI21 * z1 + TI22 * z2 + TI23 * z3;
            self.w[2][i] = TI31 * z1 + TI32 * z2 + TI33 * z3;
        }
    }

    /// Simplified Newton iteration for the stage increments at step size `h`.
    fn newton(&mut self, h: f64) -> Result<Newton, S::Error> {
        let n = self.x.len();
        let t = self.t;
        let fac1 = U1 / h;
        let (alphn, betan) = (ALPH / h, BETA / h);
        self.faccon = self.faccon.max(f64::EPSILON).powf(0.8);
        self.theta = THET;
        let mut dyno_old = 1.0;
        let mut thq_old = 1.0;
        let mut newt = 0usize;
        // Each iteration overwrites z with the stage values f(t + c_k h, x + z_k), then with the
        // Newton corrections Δw, and finally rebuilds z = T w.
        loop {
            if newt >= RADAU5_MAX_NEWTON {
                return Ok(Newton::Failed(0.5));
            }
            for (k, c) in [C1, C2, 1.0].into_iter().enumerate() {
                for i in 0..n {
                    self.x_stage[i] = self.x[i] + self.z[k][i];
                }
                self.stats.rhs_evals += 1;
                self.sys
                    .rhs(t + c * h, &self.x_stage, &mut self.z[k], &mut self.ws)?;
            }
            if self.z.iter().any(|v| v.iter().any(|x| !x.is_finite())) {
                return Ok(Newton::NonFinite);
            }
            // Transformed right-hand sides and the two linear solves.
            for i in 0..n {
                let (a1, a2, a3) = (self.z[0][i], self.z[1][i], self.z[2][i]);
                let g1 = TI11 * a1 + TI12 * a2 + TI13 * a3;
                let g2 = TI21 * a1 + TI22 * a2 + TI23 * a3;
                let g3 = TI31 * a1 + TI32 * a2 + TI33 * a3;
                let (w1, w2, w3) = (self.w[0][i], self.w[1][i], self.w[2][i]);
                self.z[0][i] = g1 - fac1 * w1;
                self.cbuf[i] =
                    Complex::new(g2 - alphn * w2 + betan * w3, g3 - alphn * w3 - betan * w2);
            }
            self.e1.solve(&mut self.z[0]);
            self.e2.solve(&mut self.cbuf);
            for i in 0..n {
                self.z[1][i] = self.cbuf[i].re;
                self.z[2][i] = self.cbuf[i].im;
            }
            self.stats.newton_iterations += 1;
            newt += 1;
            let dyno = self.norm(&[&self.z[0], &self.z[1], &self.z[2]]);
            if !dyno.is_finite() {
                return Ok(Newton::NonFinite);
            }
            if newt > 1 && newt < RADAU5_MAX_NEWTON {
                let thq = dyno / dyno_old;
                self.theta = if newt == 2 {
                    thq
                } else {
                    (thq * thq_old).sqrt()
                };
                thq_old = thq;
                if self.theta < 0.99 {
                    self.faccon = self.theta / (1.0 - self.theta);
                    let remaining = (RADAU5_MAX_NEWTON - 1 - newt) as i32;
                    let dyth = self.faccon * dyno * self.theta.powi(remaining) / self.fnewt;
                    if dyth >= 1.0 {
                        let qnewt = dyth.clamp(1e-4, 20.0);
                        return Ok(Newton::Failed(
                            0.8 * qnewt.powf(-1.0 / (4.0 + f64::from(remaining))),
                        ));
                    }
                } else {
                    return Ok(Newton::Failed(0.5));
                }
            }
            dyno_old = dyno.max(f64::EPSILON);
            for i in 0..n {
                self.w[0][i] += self.z[0][i];
                self.w[1][i] += self.z[1][i];
                self.w[2][i] += self.z[2][i];
                let (w1, w2, w3) = (self.w[0][i], self.w[1][i], self.w[2][i]);
                self.z[0][i] = T11 * w1 + T12 * w2 + T13 * w3;
                self.z[1][i] = T21 * w1 + T22 * w2 + T23 * w3;
                self.z[2][i] = T31 * w1 + w2;
            }
            if self.faccon * dyno <= self.fnewt {
                return Ok(Newton::Converged);
            }
        }
    }

    /// Embedded error estimate (Hairer's ESTRAD); `Ok(None)` if a filtering evaluation is not
    /// finite.
    fn error_estimate(&mut self, h: f64, filter: bool) -> Result<Option<f64>, S::Error> {
        let n = self.x.len();
        let (hee1, hee2, hee3) = (DD1 / h, DD2 / h, DD3 / h);
        for i in 0..n {
            let f2 = hee1 * self.z[0][i] + hee2 * self.z[1][i] + hee3 * self.z[2][i];
            self.err_tmp[i] = f2;
            self.err_vec[i] = f2 + self.f0[i];
        }
        self.e1.solve(&mut self.err_vec);
        let mut err = self.norm(&[&self.err_vec]).max(1e-10);
        if err >= 1.0 && filter {
            for i in 0..n {
                self.x_stage[i] = self.x[i] + self.err_vec[i];
            }
            self.stats.rhs_evals += 1;
            self.sys
                .rhs(self.t, &self.x_stage, &mut self.err_vec, &mut self.ws)?;
            if self.err_vec.iter().any(|v| !v.is_finite()) {
                return Ok(None);
            }
            for i in 0..n {
                self.err_vec[i] += self.err_tmp[i];
            }
            self.e1.solve(&mut self.err_vec);
            err = self.norm(&[&self.err_vec]).max(1e-10);
        }
        Ok(err.is_finite().then_some(err))
    }
}

impl<S: OdeSystem, E: EventFunctions> Radau5<S, E> {
    /// The error after too many trial steps with non-finite stages, naming the first
    /// non-finite component of the stage values or the error estimate.
    fn nonfinite_stage(&self, h: f64) -> S::Error {
        let n = self.x.len().max(1);
        let mut all = self.z.iter().flatten().chain(&self.err_vec);
        let index = all.position(|v| !v.is_finite()).unwrap_or(0) % n;
        Error::NonFiniteState {
            what: "trial stage",
            index,
            t: self.t + h,
        }
        .into()
    }
}

fn dense_eval(cont: &[Vec<f64>; 4], t_dense: f64, h: f64, t: f64, out: &mut [f64]) {
    let s = (t - t_dense) / h;
    let [c0, c1, c2, c3] = cont;
    for i in 0..out.len() {
        out[i] = c0[i] + s * (c1[i] + (s - C2M1) * (c2[i] + (s - C1M1) * c3[i]));
    }
}

impl<S: OdeSystem, E: EventFunctions> Stepper for Radau5<S, E> {
    type Error = S::Error;

    fn t(&self) -> f64 {
        self.t
    }

    fn x(&self) -> &[f64] {
        &self.x
    }

    fn t_end(&self) -> f64 {
        self.t_end
    }

    fn set_t_end(&mut self, t_end: f64) -> Result<(), S::Error> {
        self.t_end = checked_t_end(self.t, t_end)?;
        self.finished = false;
        Ok(())
    }

    fn step(&mut self) -> Result<StepOutcome, S::Error> {
        if self.finished {
            return Ok(StepOutcome::ReachedEnd);
        }
        let mut h = self.h.min(self.h_max);
        let mut reject = false;
        let mut nonfinite = 0usize;
        let mut singular = 0usize;
        let mut model_error: Option<S::Error>;
        let (h_taken, h_next, last) = loop {
            let (h_clipped, last) =
                begin_attempt(&self.stats, &self.budget, self.t, self.t_end, h)?;
            h = h_clipped;
            if self.need_jac {
                self.stats.jac_evals += 1;
                self.sys
                    .jacobian(self.t, &self.x, &mut self.jac, &mut self.ws)?;
                // Column-major storage: entry k is (row k mod n, column k div n).
                check_finite_state("Jacobian", self.t, self.jac.as_slice())?;
                self.need_jac = false;
                self.jac_current = true;
                self.h_lu = f64::NAN; // the factors belong to the old Jacobian
            }
            if self.h_lu != h && !self.decompose(h) {
                singular += 1;
                if singular > MAX_SINGULAR {
                    return Err(Error::Singular { t: self.t }.into());
                }
                self.stats.rejected += 1;
                h *= 0.5;
                reject = true;
                continue;
            }
            self.newton_start(h);
            let newt_before = self.stats.newton_iterations;
            // A recoverable model error in a stage counts as a non-finite stage; the error
            // itself is returned if the retries run out on it.
            let newton = match self.newton(h) {
                Ok(outcome) => {
                    model_error = None;
                    outcome
                }
                Err(e) if self.sys.is_recoverable(&e) => {
                    model_error = Some(e);
                    Newton::NonFinite
                }
                Err(e) => return Err(e),
            };
            match newton {
                Newton::Converged => {}
                Newton::Failed(factor) => {
                    self.stats.rejected += 1;
                    h *= factor;
                    reject = true;
                    self.need_jac = !self.jac_current;
                    continue;
                }
                Newton::NonFinite => {
                    nonfinite += 1;
                    self.stats.rejected += 1;
                    if nonfinite > MAX_NONFINITE_RETRIES {
                        return Err(model_error
                            .take()
                            .unwrap_or_else(|| self.nonfinite_stage(h)));
                    }
                    h *= 0.1;
                    reject = true;
                    self.need_jac = !self.jac_current;
                    continue;
                }
            }
            let newt = self.stats.newton_iterations - newt_before;
            let estimate = match self.error_estimate(h, self.first || reject) {
                Ok(estimate) => estimate,
                Err(e) if self.sys.is_recoverable(&e) => {
                    model_error = Some(e);
                    None
                }
                Err(e) => return Err(e),
            };
            let Some(err) = estimate else {
                nonfinite += 1;
                self.stats.rejected += 1;
                if nonfinite > MAX_NONFINITE_RETRIES {
                    return Err(model_error
                        .take()
                        .unwrap_or_else(|| self.nonfinite_stage(h)));
                }
                h *= 0.1;
                reject = true;
                continue;
            };
            let cfac = SAFE * (1.0 + 2.0 * RADAU5_MAX_NEWTON as f64);
            let fac = SAFE.min(cfac / (newt + 2 * RADAU5_MAX_NEWTON) as f64);
            let mut quot = (err.powf(0.25) / fac).clamp(FAC_R, FAC_L);
            let mut h_new = h / quot;
            if err < 1.0 {
                // Gustafsson's predictive controller.
                if self.n_accepted >= 1 {
                    let facgus = ((self.h_acc / h) * (err * err / self.err_acc).powf(0.25) / SAFE)
                        .clamp(FAC_R, FAC_L);
                    quot = quot.max(facgus);
                    h_new = h / quot;
                }
                self.h_acc = h;
                self.err_acc = err.max(1e-2);
                if reject {
                    h_new = h_new.min(h);
                }
                break (h, h_new.min(self.h_max), last);
            }
            // Rejected by the error test.
            self.stats.rejected += 1;
            h = if self.first { 0.1 * h } else { h_new };
            reject = true;
            self.need_jac = !self.jac_current;
        };
        // Accept.
        self.stats.steps += 1;
        self.n_accepted += 1;
        self.first = false;
        self.zero_start = false;
        let n = self.x.len();
        self.t_prev = self.t;
        self.t = if last { self.t_end } else { self.t + h_taken };
        {
            let [z1, z2, z3] = &self.z;
            let [c0, c1, c2, c3] = &mut self.cont;
            for i in 0..n {
                self.x[i] += z3[i];
                c0[i] = self.x[i];
                c1[i] = (z2[i] - z3[i]) / C2M1;
                let ak = (z1[i] - z2[i]) / C1MC2;
                let acont3 = (ak - z1[i] / C1) / C2;
                c2[i] = (ak - c1[i]) / C1M1;
                c3[i] = c2[i] - acont3;
            }
        }
        self.t_dense = self.t;
        self.h_dense = h_taken;
        self.update_scal();
        self.jac_current = false;
        self.eval_f0()?;
        // Reuse of the Jacobian / LU for the next step.
        let qt = h_next / h_taken;
        self.h = if self.theta <= THET && (QUOT1..=QUOT2).contains(&qt) {
            h_taken
        } else {
            h_next
        };
        self.need_jac = self.theta > THET;
        let terminal = {
            let (cont, td, hd) = (&self.cont, self.t_dense, self.h_dense);
            let dense = |s: f64, out: &mut [f64]| dense_eval(cont, td, hd, s, out);
            self.tracker.detect_and_stop(
                self.t_prev,
                &mut self.t,
                &mut self.x,
                dense,
                &mut self.stats,
            )?
        };
        if let Some((index, te)) = terminal {
            // Newton restarts from zero (the truncated step's extrapolation is invalid).
            self.zero_start = true;
            self.update_scal();
            self.eval_f0()?;
            self.need_jac = true;
            return Ok(StepOutcome::Event { index, t: te });
        }
        if last {
            self.finished = true;
            return Ok(StepOutcome::ReachedEnd);
        }
        Ok(StepOutcome::Step)
    }

    fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), S::Error> {
        check_len("x", x.len(), self.x.len())?;
        check_start(t, x, self.t_end)?;
        self.t = t;
        self.x.copy_from_slice(x);
        self.restart()
    }

    fn last_step_start(&self) -> f64 {
        self.t_prev
    }

    #[track_caller]
    fn interpolate(&self, t: f64, out: &mut [f64]) {
        assert_in_last_step(t, self.t_prev, self.t, out.len(), self.x.len());
        dense_eval(&self.cont, self.t_dense, self.h_dense, t, out);
    }

    fn last_events(&self) -> &[EventHit] {
        &self.tracker.hits
    }

    fn stats(&self) -> SolverStats {
        self.stats
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix3;

    /// The hard-coded constants are consistent with the Radau IIA Butcher matrix:
    /// T⁻¹ A⁻¹ T = diag(γ, [[α, −β], [β, α]]), T T⁻¹ = I, and the error weights DD.
    /// Identities between the printed 16-digit constants: a few ulps of unit-size numbers.
    const ULPS_TOL: f64 = 1e-15;
    /// Products of 3×3 matrices of printed constants (entries up to ~10): tens of ulps.
    const PRODUCT_TOL: f64 = 1e-14;
    /// Through `A⁻¹` (condition number ~10²) and two products: 1e-12 leaves margin.
    const INVERSE_TOL: f64 = 1e-12;
    /// Closed forms with cube roots and the DD moments (sums of terms of size ~10): ~1e-14.
    const CLOSED_FORM_TOL: f64 = 1e-13;
    /// The degree-4 moment is O(1e-1) by construction: anything above 1e-2 shows it is non-zero.
    const NONZERO_MOMENT: f64 = 1e-2;

    #[test]
    fn constants_match_the_butcher_tableau() {
        let a = Matrix3::new(
            (88.0 - 7.0 * SQ6) / 360.0,
            (296.0 - 169.0 * SQ6) / 1800.0,
            (-2.0 + 3.0 * SQ6) / 225.0,
            (296.0 + 169.0 * SQ6) / 1800.0,
            (88.0 + 7.0 * SQ6) / 360.0,
            (-2.0 - 3.0 * SQ6) / 225.0,
            (16.0 - SQ6) / 36.0,
            (16.0 + SQ6) / 36.0,
            1.0 / 9.0,
        );
        // row sums = c (collocation condition)
        for (i, c) in [C1, C2, 1.0].into_iter().enumerate() {
            assert!((a.row(i).sum() - c).abs() < ULPS_TOL);
        }
        let t = Matrix3::new(T11, T12, T13, T21, T22, T23, T31, 1.0, 0.0);
        let ti = Matrix3::new(TI11, TI12, TI13, TI21, TI22, TI23, TI31, TI32, TI33);
        assert!((t * ti - Matrix3::identity()).amax() < PRODUCT_TOL);
        let lambda = ti * a.try_inverse().unwrap() * t;
        let expected = Matrix3::new(U1, 0.0, 0.0, 0.0, ALPH, -BETA, 0.0, BETA, ALPH);
        assert!(
            (lambda - expected).amax() < INVERSE_TOL,
            "{lambda} vs {expected}"
        );
        assert!((SQ6 - 6f64.sqrt()).abs() < ULPS_TOL);
        // γ = 1/γ0 real eigenvalue of A⁻¹: the closed form of Hairer's U1.
        let cbrt81 = 81f64.cbrt();
        let cbrt9 = 9f64.cbrt();
        assert!((U1 - 30.0 / (6.0 + cbrt81 - cbrt9)).abs() < CLOSED_FORM_TOL);
        // The embedded estimate γ0 h f0 + γ0 Σ DD_k z_k is exact (zero) for solutions that are
        // polynomials of degree ≤ 3, whose stage increments are z_k = (c_k h)^q / q!:
        // 1 + Σ DD_k c_k = 0 (q = 1, f0 = 1) and Σ DD_k c_k^q = 0 for q = 2, 3; not for q = 4.
        let moment = |q: i32| DD1 * C1.powi(q) + DD2 * C2.powi(q) + DD3;
        assert!((1.0 + moment(1)).abs() < CLOSED_FORM_TOL);
        assert!(moment(2).abs() < CLOSED_FORM_TOL && moment(3).abs() < CLOSED_FORM_TOL);
        assert!(moment(4).abs() > NONZERO_MOMENT);
    }
}
