//! Variable-order, variable-step backward differentiation formulas in their numerical
//! differentiation (NDF) form, orders 1–5, in the quasi-constant step-size implementation of
//! Shampine & Reichelt (1997) — the method of MATLAB's `ode15s` and scipy's `BDF`.

use nalgebra::DMatrix;

use super::events::EventTracker;
use super::linalg::DenseLu;
use super::{
    Budget, EventFunctions, EventHit, MAX_NONFINITE_RETRIES, NoEvents, OdeSystem, SolverOptions,
    SolverStats, StepOutcome, Stepper, assert_in_last_step, begin_attempt, check_construction,
    check_finite_state, check_len, check_start, checked_t_end, initial_step, stepper_common,
};

/// Highest order.
pub const BDF_MAX_ORDER: usize = 5;
/// Newton iterations per attempt (scipy's `NEWTON_MAXITER`).
pub const BDF_MAX_NEWTON: usize = 4;
/// Bounds of the step-size ratio after an accepted step (scipy's `MIN_FACTOR`, `MAX_FACTOR`).
const MIN_FACTOR: f64 = 0.2;
const MAX_FACTOR: f64 = 10.0;
/// NDF coefficients κ_k (Shampine & Reichelt 1997, Table 1; κ_5 = 0: order 5 is the BDF).
const KAPPA: [f64; BDF_MAX_ORDER + 1] = [0.0, -0.1850, -1.0 / 9.0, -0.0823, -0.0415, 0.0];

/// γ_k = Σ_{j ≤ k} 1/j, α_k = (1 − κ_k) γ_k, and the error constants κ_k γ_k + 1/(k + 1).
struct Coefficients {
    gamma: [f64; BDF_MAX_ORDER + 1],
    alpha: [f64; BDF_MAX_ORDER + 1],
    error_const: [f64; BDF_MAX_ORDER + 1],
}

fn coefficients(kappa: &[f64; BDF_MAX_ORDER + 1]) -> Coefficients {
    let mut gamma = [0.0; BDF_MAX_ORDER + 1];
    for k in 1..=BDF_MAX_ORDER {
        gamma[k] = gamma[k - 1] + 1.0 / k as f64;
    }
    let mut alpha = [0.0; BDF_MAX_ORDER + 1];
    let mut error_const = [0.0; BDF_MAX_ORDER + 1];
    for k in 0..=BDF_MAX_ORDER {
        alpha[k] = (1.0 - kappa[k]) * gamma[k];
        error_const[k] = kappa[k] * gamma[k] + 1.0 / (k as f64 + 1.0);
    }
    Coefficients {
        gamma,
        alpha,
        error_const,
    }
}

/// Variable-order backward differentiation stepper (NDF form, orders 1–5) with event
/// location.
///
/// The solution is represented by its backward differences `D_k = ∇^k x_n` at a constant step
/// `h` (Shampine & Reichelt 1997); a change of `h` re-expresses them on the new grid
/// (`D ← (R U)ᵀ D`). One step of order k solves
///
/// ```text
/// (1 − κ) γ_k (x_{n+1} − x⁽⁰⁾_{n+1}) + Σ_{j=1..k} γ_j ∇^j x_n  =  h f(t_{n+1}, x_{n+1})
/// x⁽⁰⁾_{n+1} = Σ_{j=0..k} ∇^j x_n                                   (predictor)
/// ```
///
/// by simplified Newton iterations with `I − h/α_k J` (J = ∂f/∂x, from
/// [`OdeSystem::jacobian`], kept across steps and refreshed only when Newton fails; the LU
/// is refactored when h or k changes), at most [`BDF_MAX_NEWTON`] iterations, stopped at
/// `rate/(1 − rate) ‖Δ‖ < max(10 ε/rtol, min(0.03, √rtol))`. The local error estimate is
/// `(κ_k γ_k + 1/(k+1)) ‖x_{n+1} − x⁽⁰⁾_{n+1}‖` with weights `atol_i + rtol |x_{n+1,i}|`
/// (RMS norm). After `k + 1` steps at constant h the order moves by at most one towards the
/// largest step-size factor of orders k − 1, k, k + 1. Dense output: the interpolating
/// polynomial of the backward differences (order k). `κ` are the NDF coefficients
/// (−0.1850, −1/9, −0.0823, −0.0415, 0) of `ode15s` and scipy's `BDF`; orders 1–2 are
/// A-stable, 3–5 A(α)-stable.
///
/// Use for stiff problems where the Jacobian changes slowly (it is reused over many steps):
/// one Newton iteration costs one right-hand side and one solve with the kept LU.
///
/// # References
/// * L. F. Shampine, M. W. Reichelt, "The MATLAB ODE suite", SIAM J. Sci. Comput. 18 (1997)
///   1–22.
/// * E. Hairer, G. Wanner, *Solving Ordinary Differential Equations II*, Sec. III.1 and V.1.
///
/// # Examples
/// Robertson's stiff kinetics to t = 40 (reference x1 ≈ 0.7158):
/// ```
/// use phs_core::ode::{Bdf, NoEvents, SolverOptions, StepOutcome, Stepper};
/// use phs_core::ode::test_models::Robertson;
/// let opts = SolverOptions::new(1e-6, 1e-10)?;
/// let mut s = Bdf::new(Robertson, NoEvents, 0.0, &[1.0, 0.0, 0.0], 40.0, &opts)?;
/// while s.step()? != StepOutcome::ReachedEnd {}
/// approx::assert_abs_diff_eq!(s.x()[0], 0.7158, epsilon = 1e-4);
/// assert!(s.stats().steps < 300);
/// # Ok::<(), phs_core::Error>(())
/// ```
pub struct Bdf<S: OdeSystem, E = NoEvents> {
    sys: S,
    ws: S::Workspace,
    tracker: EventTracker<E>,
    coef: Coefficients,
    rtol: f64,
    atol: Vec<f64>,
    newton_tol: f64,
    h_max: f64,
    budget: Budget,
    t: f64,
    t_end: f64,
    t_prev: f64,
    x: Vec<f64>,
    /// Step size of the difference representation (s, > 0) and the order.
    h: f64,
    order: usize,
    n_equal_steps: usize,
    /// Backward differences D_0 … D_{K+2}.
    d: Vec<Vec<f64>>,
    jac: DMatrix<f64>,
    /// Whether `jac` was evaluated at the current step's predictor.
    jac_current: bool,
    lu: DenseLu<f64>,
    lu_valid: bool,
    /// Scratch: predictor, Newton iterate and correction, right-hand side, weights, ψ.
    y_predict: Vec<f64>,
    y: Vec<f64>,
    corr: Vec<f64>,
    dy: Vec<f64>,
    f: Vec<f64>,
    scale: Vec<f64>,
    psi: Vec<f64>,
    tmp: Vec<Vec<f64>>,
    /// Dense output of the last step: differences, order, step size, end time.
    dense_d: Vec<Vec<f64>>,
    dense_order: usize,
    dense_h: f64,
    dense_t: f64,
    finished: bool,
    /// After a terminal event: restart the history (order 1) before the next step, with this
    /// first step size.
    pending_restart: Option<f64>,
    stats: SolverStats,
}

/// RMS norm of `v / scale`.
fn rms(v: &[f64], scale: &[f64]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    let s: f64 = v.iter().zip(scale).map(|(a, b)| (a / b) * (a / b)).sum();
    (s / v.len() as f64).sqrt()
}

/// The matrix `R(k, ρ)` of Shampine & Reichelt: `R_ij = Π_{m=1..i} (m − 1 − ρ j)/m`
/// (`R_0j = 1`, `R_i0 = 0` for i ≥ 1), (k+1) × (k+1), row-major.
fn compute_r(order: usize, factor: f64, out: &mut [f64]) {
    let m = order + 1;
    for j in 0..m {
        out[j] = 1.0;
    }
    for i in 1..m {
        for j in 0..m {
            let mij = if j == 0 {
                0.0
            } else {
                (i as f64 - 1.0 - factor * j as f64) / i as f64
            };
            out[i * m + j] = out[(i - 1) * m + j] * mij;
        }
    }
}

stepper_common!(
    Bdf,
    debug: [order],
    /// Create a stepper at `(t0, x0)` integrating towards `t_end > t0` (s), with a fresh
    /// workspace of the model.
    ///
    /// # Errors
    /// As [`Radau5::new`](super::Radau5::new).
);

impl<S: OdeSystem, E: EventFunctions> Bdf<S, E> {
    /// As [`Bdf::new`] with a caller-provided workspace.
    ///
    /// # Errors
    /// As [`Bdf::new`].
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
        let rtol = opts.tolerances.rtol;
        let z = || vec![0.0; n];
        let mut s = Self {
            sys,
            ws,
            tracker: EventTracker::new(events, n),
            coef: coefficients(&KAPPA),
            rtol,
            atol,
            newton_tol: (10.0 * f64::EPSILON / rtol).max(0.03f64.min(rtol.sqrt())),
            h_max: opts.h_max,
            budget: Budget::new(opts),
            t: t0,
            t_end,
            t_prev: t0,
            x: x0.to_vec(),
            h: opts.h_initial.unwrap_or(0.0),
            order: 1,
            n_equal_steps: 0,
            d: (0..BDF_MAX_ORDER + 3).map(|_| z()).collect(),
            jac: DMatrix::zeros(n, n),
            jac_current: false,
            lu: DenseLu::new(n, 0.0),
            lu_valid: false,
            y_predict: z(),
            y: z(),
            corr: z(),
            dy: z(),
            f: z(),
            scale: z(),
            psi: z(),
            tmp: (0..=BDF_MAX_ORDER).map(|_| z()).collect(),
            dense_d: (0..=BDF_MAX_ORDER).map(|_| z()).collect(),
            dense_order: 0,
            dense_h: 1.0,
            dense_t: t0,
            finished: false,
            pending_restart: None,
            stats: SolverStats::default(),
        };
        s.restart_history(opts.h_initial)?;
        Ok(s.tracker.init(s.t, &s.x, &mut s.stats).map(|()| s)?)
    }

    /// Current order (1–5).
    pub fn order(&self) -> usize {
        self.order
    }

    /// Order 1 from the current state: D_0 = x, D_1 = h f(t, x), a fresh Jacobian (the event
    /// signs are the caller's business).
    fn restart_history(&mut self, h_initial: Option<f64>) -> Result<(), S::Error> {
        self.finished = false;
        self.pending_restart = None;
        self.t_prev = self.t;
        self.stats.rhs_evals += 1;
        self.sys.rhs(self.t, &self.x, &mut self.f, &mut self.ws)?;
        check_finite_state("right-hand side", self.t, &self.f)?;
        let h_limit = self.h_max.min(self.t_end - self.t);
        self.h = match h_initial {
            Some(h) => h.min(h_limit),
            None => {
                self.stats.rhs_evals += 1;
                let (x1, f1) = (&mut self.y, &mut self.dy);
                initial_step(
                    &self.sys,
                    &mut self.ws,
                    self.t,
                    &self.x,
                    &self.f,
                    2,
                    h_limit,
                    (self.rtol, &self.atol),
                    x1,
                    f1,
                )?
            }
        };
        self.order = 1;
        self.n_equal_steps = 0;
        for v in &mut self.d {
            v.fill(0.0);
        }
        self.d[0].copy_from_slice(&self.x);
        for (d1, f) in self.d[1].iter_mut().zip(&self.f) {
            *d1 = self.h * f;
        }
        self.stats.jac_evals += 1;
        self.sys
            .jacobian(self.t, &self.x, &mut self.jac, &mut self.ws)?;
        check_finite_state("Jacobian", self.t, self.jac.as_slice())?;
        self.jac_current = true;
        self.lu_valid = false;
        self.dense_order = 0;
        self.dense_t = self.t;
        for v in &mut self.dense_d {
            v.fill(0.0);
        }
        self.dense_d[0].copy_from_slice(&self.x);
        Ok(())
    }

    /// Re-express D_0 … D_k for the step `factor · h`.
    fn change_d(&mut self, factor: f64) {
        let k = self.order;
        let m = k + 1;
        let mut r = [0.0; (BDF_MAX_ORDER + 1) * (BDF_MAX_ORDER + 1)];
        let mut u = [0.0; (BDF_MAX_ORDER + 1) * (BDF_MAX_ORDER + 1)];
        compute_r(k, factor, &mut r);
        compute_r(k, 1.0, &mut u);
        // RU = R · U; D_new[i] = Σ_j RU[j][i] D[j]
        let mut ru = [0.0; (BDF_MAX_ORDER + 1) * (BDF_MAX_ORDER + 1)];
        for i in 0..m {
            for j in 0..m {
                let mut s = 0.0;
                for l in 0..m {
                    s += r[i * m + l] * u[l * m + j];
                }
                ru[i * m + j] = s;
            }
        }
        let n = self.x.len();
        for i in 0..m {
            for c in 0..n {
                let mut s = 0.0;
                for j in 0..m {
                    s += ru[j * m + i] * self.d[j][c];
                }
                self.tmp[i][c] = s;
            }
        }
        for i in 0..m {
            self.d[i].copy_from_slice(&self.tmp[i]);
        }
        self.h *= factor;
        self.n_equal_steps = 0;
        self.lu_valid = false;
    }

    /// Factor `I − c J`; false if singular.
    fn factor_lu(&mut self, c: f64) -> bool {
        let n = self.x.len();
        for i in 0..n {
            for j in 0..n {
                let d = if i == j { 1.0 } else { 0.0 };
                self.lu.a[i * n + j] = d - c * self.jac[(i, j)];
            }
        }
        self.stats.lu_decompositions += 1;
        self.lu_valid = self.lu.factor();
        self.lu_valid
    }

    /// Simplified Newton iteration at `t_new` from the predictor; `Ok(Some(iterations))` if
    /// converged (iterate in `y`, correction in `corr`), `Ok(None)` if not (or non-finite, or
    /// a recoverable model error, returned in `model_error`).
    fn newton(
        &mut self,
        t_new: f64,
        c: f64,
        model_error: &mut Option<S::Error>,
    ) -> Result<Option<usize>, S::Error> {
        let n = self.x.len();
        self.y.copy_from_slice(&self.y_predict);
        self.corr.fill(0.0);
        let mut dy_norm_old: Option<f64> = None;
        for k in 0..BDF_MAX_NEWTON {
            self.stats.rhs_evals += 1;
            match self.sys.rhs(t_new, &self.y, &mut self.f, &mut self.ws) {
                Ok(()) => {}
                Err(e) if self.sys.is_recoverable(&e) => {
                    *model_error = Some(e);
                    return Ok(None);
                }
                Err(e) => return Err(e),
            }
            if self.f.iter().any(|v| !v.is_finite()) {
                return Ok(None);
            }
            for i in 0..n {
                self.dy[i] = c * self.f[i] - self.psi[i] - self.corr[i];
            }
            self.lu.solve(&mut self.dy);
            self.stats.newton_iterations += 1;
            let dy_norm = rms(&self.dy, &self.scale);
            if !dy_norm.is_finite() {
                return Ok(None);
            }
            let rate = dy_norm_old.map(|old| dy_norm / old);
            if let Some(rate) = rate {
                let remaining = (BDF_MAX_NEWTON - k) as i32;
                if rate >= 1.0 || rate.powi(remaining) / (1.0 - rate) * dy_norm > self.newton_tol {
                    return Ok(None);
                }
            }
            for i in 0..n {
                self.y[i] += self.dy[i];
                self.corr[i] += self.dy[i];
            }
            if dy_norm == 0.0 || rate.is_some_and(|r| r / (1.0 - r) * dy_norm < self.newton_tol) {
                return Ok(Some(k + 1));
            }
            dy_norm_old = Some(dy_norm);
        }
        Ok(None)
    }

    fn dense(&self, t: f64, out: &mut [f64]) {
        dense_eval(
            &self.dense_d,
            self.dense_order,
            self.dense_t,
            self.dense_h,
            t,
            out,
        );
    }
}

/// `x(t) = D_0 + Σ_{k=1..K} D_k Π_{j<k} (t − (t_n − j h)) / ((j + 1) h)`.
fn dense_eval(d: &[Vec<f64>], order: usize, t_n: f64, h: f64, t: f64, out: &mut [f64]) {
    out.copy_from_slice(&d[0]);
    let mut p = 1.0;
    for k in 0..order {
        p *= (t - (t_n - h * k as f64)) / (h * (k as f64 + 1.0));
        for (o, dk) in out.iter_mut().zip(&d[k + 1]) {
            *o += dk * p;
        }
    }
}

impl<S: OdeSystem, E: EventFunctions> Stepper for Bdf<S, E> {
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
        if let Some(h) = self.pending_restart {
            self.restart_history(Some(h))?;
        }
        let n = self.x.len();
        if self.h > self.h_max {
            self.change_d(self.h_max / self.h);
        }
        let mut failures = 0usize;
        let mut model_error: Option<S::Error> = None;
        let (t_new, err_norm, safety, last) = loop {
            let (h_clipped, last) =
                begin_attempt(&self.stats, &self.budget, self.t, self.t_end, self.h)?;
            if h_clipped != self.h {
                self.change_d(h_clipped / self.h);
            }
            let t_new = if last { self.t_end } else { self.t + self.h };
            let k = self.order;
            // predictor, weights, ψ
            for i in 0..n {
                let mut yp = 0.0;
                for j in 0..=k {
                    yp += self.d[j][i];
                }
                self.y_predict[i] = yp;
                self.scale[i] = self.atol[i] + self.rtol * yp.abs();
                let mut ps = 0.0;
                for j in 1..=k {
                    ps += self.coef.gamma[j] * self.d[j][i];
                }
                self.psi[i] = ps / self.coef.alpha[k];
            }
            let c = self.h / self.coef.alpha[k];
            let mut converged = None;
            loop {
                if !self.lu_valid && !self.factor_lu(c) {
                    break;
                }
                converged = self.newton(t_new, c, &mut model_error)?;
                if converged.is_some() || self.jac_current {
                    break;
                }
                self.stats.jac_evals += 1;
                self.sys
                    .jacobian(t_new, &self.y_predict, &mut self.jac, &mut self.ws)?;
                check_finite_state("Jacobian", t_new, self.jac.as_slice())?;
                self.jac_current = true;
                self.lu_valid = false;
            }
            let Some(n_iter) = converged else {
                self.stats.rejected += 1;
                failures += 1;
                if failures > MAX_NONFINITE_RETRIES && model_error.is_some() {
                    return Err(model_error.take().expect("checked"));
                }
                self.change_d(0.5);
                continue;
            };
            let safety =
                0.9 * (2 * BDF_MAX_NEWTON + 1) as f64 / (2 * BDF_MAX_NEWTON + n_iter) as f64;
            for i in 0..n {
                self.scale[i] = self.atol[i] + self.rtol * self.y[i].abs();
                self.dy[i] = self.coef.error_const[k] * self.corr[i];
            }
            let err_norm = rms(&self.dy, &self.scale);
            if err_norm > 1.0 {
                self.stats.rejected += 1;
                let factor = MIN_FACTOR.max(safety * err_norm.powf(-1.0 / (k as f64 + 1.0)));
                self.change_d(factor);
                continue;
            }
            break (t_new, err_norm, safety, last);
        };
        // accept
        self.stats.steps += 1;
        self.n_equal_steps += 1;
        self.t_prev = self.t;
        self.t = t_new;
        self.x.copy_from_slice(&self.y);
        self.jac_current = false;
        let k = self.order;
        for i in 0..n {
            self.d[k + 2][i] = self.corr[i] - self.d[k + 1][i];
            self.d[k + 1][i] = self.corr[i];
        }
        for j in (0..=k).rev() {
            let (lo, hi) = self.d.split_at_mut(j + 1);
            for (a, b) in lo[j].iter_mut().zip(&hi[0]) {
                *a += b;
            }
        }
        // order and step-size selection after k + 1 steps at constant h
        if self.n_equal_steps > k {
            let err_m = if k > 1 {
                for i in 0..n {
                    self.dy[i] = self.coef.error_const[k - 1] * self.d[k][i];
                }
                rms(&self.dy, &self.scale)
            } else {
                f64::INFINITY
            };
            let err_p = if k < BDF_MAX_ORDER {
                for i in 0..n {
                    self.dy[i] = self.coef.error_const[k + 1] * self.d[k + 2][i];
                }
                rms(&self.dy, &self.scale)
            } else {
                f64::INFINITY
            };
            let norms = [err_m, err_norm, err_p];
            let mut best = 0usize;
            let mut best_factor = f64::NEG_INFINITY;
            for (m, e) in norms.iter().enumerate() {
                let f = e.powf(-1.0 / (k + m) as f64);
                if f > best_factor {
                    best_factor = f;
                    best = m;
                }
            }
            self.order = k + best - 1;
            let factor = MAX_FACTOR.min(safety * best_factor);
            self.change_d(factor);
        }
        // dense output on [t_prev, t] in the current representation
        self.dense_order = self.order;
        self.dense_h = self.h;
        self.dense_t = self.t;
        for j in 0..=self.order {
            self.dense_d[j].copy_from_slice(&self.d[j]);
        }
        let terminal = {
            let (dd, ko, td, hd) = (&self.dense_d, self.dense_order, self.dense_t, self.dense_h);
            let dense = |s: f64, out: &mut [f64]| dense_eval(dd, ko, td, hd, s, out);
            self.tracker.detect_and_stop(
                self.t_prev,
                &mut self.t,
                &mut self.x,
                dense,
                &mut self.stats,
            )?
        };
        if let Some((index, te)) = terminal {
            // The history past the event is invalid: the next step restarts at order 1 from
            // the event (the dense output of this step stays valid until then).
            self.pending_restart = Some(self.h.min(te - self.t_prev).max(f64::MIN_POSITIVE));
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
        self.restart_history(None)?;
        Ok(self.tracker.init(self.t, &self.x, &mut self.stats)?)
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
