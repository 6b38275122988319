//! Explicit Dormand–Prince 5(4) with FSAL, PI step-size control and 4th-order dense output.

use super::events::EventTracker;
use super::{
    Budget, EventFunctions, EventHit, MAX_NONFINITE_RETRIES, NoEvents, OdeSystem, SolverOptions,
    SolverStats, StepOutcome, Stepper, assert_in_last_step, begin_attempt, check_construction,
    check_finite_state, check_len, check_start, checked_t_end, error_norm, initial_step,
    stepper_common,
};
use crate::Error;

// Butcher tableau (Dormand & Prince 1980; Hairer, Nørsett & Wanner 1993, Table II.5.2).
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// Error coefficients b − b̂.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Dense output (Hairer's CONTD5, Shampine 1986).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

// Step-size controller (Hairer's DOPRI5 defaults): safety factor, bounds of h_new/h, PI beta.
const SAFE: f64 = 0.9;
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 10.0;
const BETA: f64 = 0.04;
const EXPO1: f64 = 0.2 - BETA * 0.75;

/// Explicit Dormand–Prince 5(4) stepper (Hairer's DOPRI5) with event location.
///
/// ```text
/// 7 stages, FSAL (6 new f evaluations per step), local error estimate of order 4,
/// PI step-size control h_new = h · min(10, max(0.2, err^(−0.17) · err_old^0.04 / 0.9)),
/// dense output: the 4th-order continuous extension of Shampine (Hairer's CONTD5).
/// ```
///
/// Use for non-stiff problems; on stiff ones the step size is limited by stability, not
/// accuracy, and [`Radau5`](super::Radau5) is far cheaper.
///
/// # Examples
/// Exponential decay `x' = −x` integrated step by step:
/// ```
/// use phs_core::ode::{Dopri5, FnSystem, NoEvents, SolverOptions, StepOutcome, Stepper};
/// let sys = FnSystem::new(1, |_t: f64, x: &[f64], dx: &mut [f64]| dx[0] = -x[0]);
/// let opts = SolverOptions::new(1e-10, 1e-12)?;
/// let mut s = Dopri5::new(sys, NoEvents, 0.0, &[1.0], 2.0, &opts)?;
/// while s.step()? != StepOutcome::ReachedEnd {}
/// assert_eq!(s.t(), 2.0);
/// approx::assert_relative_eq!(s.x()[0], (-2.0f64).exp(), max_relative = 1e-9);
/// # Ok::<(), phs_core::Error>(())
/// ```
pub struct Dopri5<S: OdeSystem, E = NoEvents> {
    sys: S,
    ws: S::Workspace,
    tracker: EventTracker<E>,
    rtol: f64,
    /// Absolute tolerance per component.
    atol: Vec<f64>,
    h_max: f64,
    h_initial: Option<f64>,
    budget: Budget,
    t: f64,
    t_end: f64,
    t_prev: f64,
    /// Proposed next step (0 → choose automatically).
    h: f64,
    x: Vec<f64>,
    /// k[0] = f(t, x) (valid iff `fsal_valid`), k[1..7] stages, k[6] = f(t+h, x_new).
    k: [Vec<f64>; 7],
    fsal_valid: bool,
    x_stage: Vec<f64>,
    x_new: Vec<f64>,
    err: Vec<f64>,
    /// Dense output coefficients of the last step and its start time and length.
    rcont: [Vec<f64>; 5],
    t_dense: f64,
    h_dense: f64,
    fac_old: f64,
    finished: bool,
    stats: SolverStats,
}

stepper_common!(
    Dopri5,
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

impl<S: OdeSystem, E: EventFunctions> Dopri5<S, E> {
    /// As [`Dopri5::new`] with a caller-provided workspace (e.g. one recovered with
    /// [`Dopri5::into_workspace`] from an earlier solve).
    ///
    /// # Errors
    /// As [`Dopri5::new`].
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
        let atol = opts.atol_components(n)?;
        let z = || vec![0.0; n];
        let mut s = Self {
            sys,
            ws,
            tracker: EventTracker::new(events, n),
            rtol: opts.tolerances.rtol,
            atol,
            h_max: opts.h_max,
            h_initial: opts.h_initial,
            budget: Budget::new(opts),
            t: t0,
            t_end,
            t_prev: t0,
            h: 0.0,
            x: x0.to_vec(),
            k: [z(), z(), z(), z(), z(), z(), z()],
            fsal_valid: false,
            x_stage: z(),
            x_new: z(),
            err: z(),
            rcont: [z(), z(), z(), z(), z()],
            t_dense: t0,
            h_dense: 1.0,
            fac_old: 1e-4,
            finished: false,
            stats: SolverStats::default(),
        };
        s.restart()?;
        Ok(s)
    }

    /// Re-initialise history at the current (t, x).
    fn restart(&mut self) -> Result<(), S::Error> {
        self.finished = false;
        self.t_prev = self.t;
        self.t_dense = self.t;
        self.h_dense = 1.0;
        self.rcont[0].copy_from_slice(&self.x);
        for r in &mut self.rcont[1..] {
            r.fill(0.0);
        }
        self.fac_old = 1e-4;
        self.eval_fsal()?;
        self.h = match self.h_initial {
            Some(h) => h,
            None => {
                let [k0, k1, k2, ..] = &mut self.k;
                self.stats.rhs_evals += 1;
                initial_step(
                    &self.sys,
                    &mut self.ws,
                    self.t,
                    &self.x,
                    k0,
                    5,
                    self.h_max.min(self.t_end - self.t),
                    (self.rtol, &self.atol),
                    k1,
                    k2,
                )?
            }
        };
        Ok(self.tracker.init(self.t, &self.x, &mut self.stats)?)
    }

    fn eval_fsal(&mut self) -> Result<(), S::Error> {
        self.stats.rhs_evals += 1;
        self.sys
            .rhs(self.t, &self.x, &mut self.k[0], &mut self.ws)?;
        check_finite_state("right-hand side", self.t, &self.k[0])?;
        self.fsal_valid = true;
        Ok(())
    }

    /// Stages for step h; `Ok(false)` if a stage is non-finite.
    fn stages(&mut self, h: f64) -> Result<bool, S::Error> {
        let n = self.x.len();
        let t = self.t;
        let x = &self.x;
        let [k1, k2, k3, k4, k5, k6, k7] = &mut self.k;
        let xs = &mut self.x_stage;
        let ws = &mut self.ws;
        self.stats.rhs_evals += 6;
        for i in 0..n {
            xs[i] = x[i] + h * A21 * k1[i];
        }
        self.sys.rhs(t + C2 * h, xs, k2, ws)?;
        for i in 0..n {
            xs[i] = x[i] + h * (A31 * k1[i] + A32 * k2[i]);
        }
        self.sys.rhs(t + C3 * h, xs, k3, ws)?;
        for i in 0..n {
            xs[i] = x[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
        }
        self.sys.rhs(t + C4 * h, xs, k4, ws)?;
        for i in 0..n {
            xs[i] = x[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
        }
        self.sys.rhs(t + C5 * h, xs, k5, ws)?;
        for i in 0..n {
            xs[i] =
                x[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
        }
        self.sys.rhs(t + h, xs, k6, ws)?;
        let xn = &mut self.x_new;
        for i in 0..n {
            xn[i] =
                x[i] + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
        }
        self.sys.rhs(t + h, xn, k7, ws)?;
        for i in 0..n {
            self.err[i] =
                h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
        }
        Ok(xn.iter().chain(k7.iter()).all(|v| v.is_finite())
            && self.err.iter().all(|v| v.is_finite()))
    }

    fn dense_coefficients(&mut self, h: f64) {
        let n = self.x.len();
        let [k1, _k2, k3, k4, k5, k6, k7] = &self.k;
        let [r1, r2, r3, r4, r5] = &mut self.rcont;
        for i in 0..n {
            let ydiff = self.x_new[i] - self.x[i];
            let bspl = h * k1[i] - ydiff;
            r1[i] = self.x[i];
            r2[i] = ydiff;
            r3[i] = bspl;
            r4[i] = ydiff - h * k7[i] - bspl;
            r5[i] =
                h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
        }
        self.t_dense = self.t;
        self.h_dense = h;
    }

    fn dense(&self, t: f64, out: &mut [f64]) {
        dense_eval(&self.rcont, self.t_dense, self.h_dense, t, out);
    }
}

/// Evaluate the continuous extension with coefficients `rcont` of the step `[t_dense, t_dense + h]`.
fn dense_eval(rcont: &[Vec<f64>; 5], t_dense: f64, h: f64, t: f64, out: &mut [f64]) {
    let th = (t - t_dense) / h;
    let th1 = 1.0 - th;
    let [r1, r2, r3, r4, r5] = rcont;
    for i in 0..out.len() {
        out[i] = r1[i] + th * (r2[i] + th1 * (r3[i] + th * (r4[i] + th1 * r5[i])));
    }
}

impl<S: OdeSystem, E: EventFunctions> Stepper for Dopri5<S, E> {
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
        if !self.fsal_valid {
            self.eval_fsal()?;
        }
        let mut h = self.h.min(self.h_max);
        let mut last_rejected = false;
        let mut nonfinite = 0usize;
        let (h_taken, h_next, last) = loop {
            let (h_clipped, last) =
                begin_attempt(&self.stats, &self.budget, self.t, self.t_end, h)?;
            h = h_clipped;
            let finite = match self.stages(h) {
                Ok(finite) => finite,
                Err(e) if self.sys.is_recoverable(&e) => {
                    nonfinite += 1;
                    self.stats.rejected += 1;
                    if nonfinite > MAX_NONFINITE_RETRIES {
                        return Err(e);
                    }
                    h *= 0.1;
                    last_rejected = true;
                    continue;
                }
                Err(e) => return Err(e),
            };
            if !finite {
                nonfinite += 1;
                self.stats.rejected += 1;
                if nonfinite > MAX_NONFINITE_RETRIES {
                    let mut index = self.x_new.iter().chain(&self.k[6]).chain(&self.err);
                    let index =
                        index.position(|v| !v.is_finite()).unwrap_or(0) % self.x.len().max(1);
                    return Err(Error::NonFiniteState {
                        what: "trial stage",
                        index,
                        t: self.t + h,
                    }
                    .into());
                }
                h *= 0.1;
                last_rejected = true;
                continue;
            }
            let err = error_norm(&self.err, &self.x, &self.x_new, self.rtol, &self.atol);
            let fac11 = err.powf(EXPO1);
            if err <= 1.0 {
                let fac =
                    (fac11 / self.fac_old.powf(BETA) / SAFE).clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
                let mut h_new = h / fac;
                if last_rejected {
                    h_new = h_new.min(h);
                }
                self.fac_old = err.max(1e-4);
                break (h, h_new.min(self.h_max), last);
            }
            self.stats.rejected += 1;
            h /= (fac11 / SAFE).min(1.0 / FAC_MIN);
            last_rejected = true;
        };
        self.stats.steps += 1;
        self.dense_coefficients(h_taken);
        self.t_prev = self.t;
        self.t = if last { self.t_end } else { self.t + h_taken };
        std::mem::swap(&mut self.x, &mut self.x_new);
        self.k.swap(0, 6);
        self.h = h_next;
        let terminal = {
            // Disjoint field borrows: dense-output data vs the event tracker and the state.
            let (rcont, td, hd) = (&self.rcont, self.t_dense, self.h_dense);
            let dense = |s: f64, out: &mut [f64]| dense_eval(rcont, td, hd, s, out);
            self.tracker.detect_and_stop(
                self.t_prev,
                &mut self.t,
                &mut self.x,
                dense,
                &mut self.stats,
            )?
        };
        if let Some((index, te)) = terminal {
            self.fsal_valid = false;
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
        self.dense(t, out);
    }

    fn last_events(&self) -> &[EventHit] {
        &self.tracker.hits
    }

    fn stats(&self) -> SolverStats {
        self.stats
    }
}
