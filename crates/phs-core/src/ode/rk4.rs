//! Classical fourth-order Runge–Kutta with a fixed step, cubic Hermite dense output and the
//! same event location as the adaptive methods.

use super::events::EventTracker;
use super::{
    Budget, EventFunctions, EventHit, NoEvents, OdeSystem, SolverOptions, SolverStats, StepOutcome,
    Stepper, assert_in_last_step, check_construction, check_finite_state, check_len, check_start,
    checked_t_end, stepper_common,
};
use crate::Error;

/// Fixed-step classical Runge–Kutta (RK4) stepper with event location.
///
/// ```text
/// k1 = f(t, x)                 k2 = f(t + h/2, x + h/2 k1)
/// k3 = f(t + h/2, x + h/2 k2)  k4 = f(t + h, x + h k3)
/// x_{n+1} = x_n + h/6 (k1 + 2 k2 + 2 k3 + k4)          (global error O(h⁴))
/// ```
///
/// The step is [`SolverOptions::fixed_step`] (s); the last step before `t_end` is shortened to
/// end exactly there (a remainder below `1e-12 h` is merged into the previous step). No error
/// control: tolerances are ignored. `f(t_{n+1}, x_{n+1})` is evaluated at the end of every step
/// (it is the next step's `k1`, so a step costs 4 evaluations) and the dense output on
/// `[t_n, t_{n+1}]` is the cubic Hermite interpolant of `(x_n, k1)` and `(x_{n+1}, f_{n+1})`
/// (error O(h⁴), the order of the method). Events are located on it as in the
/// [module documentation](super). A non-finite stage is an error at once
/// ([`Error::NonFiniteState`], `what = "trial stage"`): a fixed-step method cannot shrink its
/// step.
///
/// Use it to reproduce a computation made with a fixed-step RK4; for accuracy per unit of
/// work use [`Dopri5`](super::Dopri5) or [`Radau5`](super::Radau5).
///
/// # Examples
/// `x' = −x` with h = 0.01 s: the error after 1 s is about `h⁴/120 ≈ 1e-10`.
/// ```
/// use phs_core::ode::{FnSystem, NoEvents, Rk4, SolverOptions, StepOutcome, Stepper};
/// let sys = FnSystem::new(1, |_t: f64, x: &[f64], dx: &mut [f64]| dx[0] = -x[0]);
/// let opts = SolverOptions::default().with_fixed_step(0.01)?;
/// let mut s = Rk4::new(sys, NoEvents, 0.0, &[1.0], 1.0, &opts)?;
/// while s.step()? != StepOutcome::ReachedEnd {}
/// assert_eq!(s.stats().steps, 100);
/// approx::assert_abs_diff_eq!(s.x()[0], (-1.0f64).exp(), epsilon = 1e-9);
/// # Ok::<(), phs_core::Error>(())
/// ```
pub struct Rk4<S: OdeSystem, E = NoEvents> {
    sys: S,
    ws: S::Workspace,
    tracker: EventTracker<E>,
    h: f64,
    budget: Budget,
    t: f64,
    t_end: f64,
    t_prev: f64,
    x: Vec<f64>,
    /// k[0] = f(t, x) (valid iff `f_valid`), k[1..4] stages.
    k: [Vec<f64>; 4],
    f_valid: bool,
    x_stage: Vec<f64>,
    /// Hermite data of the last step `[t_prev, t_prev + h_dense]`: x and f at both ends.
    x_a: Vec<f64>,
    f_a: Vec<f64>,
    x_b: Vec<f64>,
    f_b: Vec<f64>,
    h_dense: f64,
    finished: bool,
    stats: SolverStats,
}

stepper_common!(
    Rk4,
    debug: [],
    /// Create a stepper at `(t0, x0)` integrating towards `t_end > t0` (s) with the step
    /// `opts.fixed_step`, with a fresh workspace of the model.
    ///
    /// # Errors
    /// [`Error::MissingOption`] if `opts.fixed_step` is `None`; invalid options;
    /// [`Error::DimensionMismatch`] if `x0.len() != sys.dim()`; [`Error::NonFinite`] for
    /// non-finite `t0`, `t_end` or `x0`; [`Error::NonPositive`] if `t_end ≤ t0`;
    /// [`Error::NonFiniteState`] if `f(t0, x0)` is not finite; the model's errors.
);

impl<S: OdeSystem, E: EventFunctions> Rk4<S, E> {
    /// As [`Rk4::new`] with a caller-provided workspace.
    ///
    /// # Errors
    /// As [`Rk4::new`].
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
        let Some(h) = opts.fixed_step else {
            return Err(Error::MissingOption {
                name: "fixed_step",
                method: "Rk4",
            }
            .into());
        };
        let z = || vec![0.0; n];
        let mut s = Self {
            sys,
            ws,
            tracker: EventTracker::new(events, n),
            h,
            budget: Budget::new(opts),
            t: t0,
            t_end,
            t_prev: t0,
            x: x0.to_vec(),
            k: [z(), z(), z(), z()],
            f_valid: false,
            x_stage: z(),
            x_a: x0.to_vec(),
            f_a: z(),
            x_b: x0.to_vec(),
            f_b: z(),
            h_dense: 0.0,
            finished: false,
            stats: SolverStats::default(),
        };
        s.restart()?;
        Ok(s)
    }

    fn restart(&mut self) -> Result<(), S::Error> {
        self.finished = false;
        self.t_prev = self.t;
        self.h_dense = 0.0;
        self.eval_f()?;
        self.x_a.copy_from_slice(&self.x);
        self.x_b.copy_from_slice(&self.x);
        self.f_a.copy_from_slice(&self.k[0]);
        self.f_b.copy_from_slice(&self.k[0]);
        Ok(self.tracker.init(self.t, &self.x, &mut self.stats)?)
    }

    fn eval_f(&mut self) -> Result<(), S::Error> {
        self.stats.rhs_evals += 1;
        self.sys
            .rhs(self.t, &self.x, &mut self.k[0], &mut self.ws)?;
        check_finite_state("right-hand side", self.t, &self.k[0])?;
        self.f_valid = true;
        Ok(())
    }
}

/// Cubic Hermite interpolant on `[ta, ta + h]` of `(xa, fa)` and `(xb, fb)`.
#[allow(clippy::too_many_arguments)]
fn hermite(
    xa: &[f64],
    fa: &[f64],
    xb: &[f64],
    fb: &[f64],
    ta: f64,
    h: f64,
    t: f64,
    out: &mut [f64],
) {
    let s = (t - ta) / h;
    let s2 = s * s;
    let s3 = s2 * s;
    let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
    let h10 = s3 - 2.0 * s2 + s;
    let h01 = -2.0 * s3 + 3.0 * s2;
    let h11 = s3 - s2;
    for i in 0..out.len() {
        out[i] = h00 * xa[i] + h * h10 * fa[i] + h01 * xb[i] + h * h11 * fb[i];
    }
}

impl<S: OdeSystem, E: EventFunctions> Stepper for Rk4<S, E> {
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
        self.budget.check(self.stats.steps, self.t)?;
        if !self.f_valid {
            self.eval_f()?;
        }
        let remaining = self.t_end - self.t;
        let last = remaining <= self.h * (1.0 + 1e-12);
        let h = if last { remaining } else { self.h };
        let n = self.x.len();
        let t = self.t;
        {
            let [k1, k2, k3, k4] = &mut self.k;
            let (x, xs, ws) = (&self.x, &mut self.x_stage, &mut self.ws);
            for i in 0..n {
                xs[i] = x[i] + 0.5 * h * k1[i];
            }
            self.sys.rhs(t + 0.5 * h, xs, k2, ws)?;
            for i in 0..n {
                xs[i] = x[i] + 0.5 * h * k2[i];
            }
            self.sys.rhs(t + 0.5 * h, xs, k3, ws)?;
            for i in 0..n {
                xs[i] = x[i] + h * k3[i];
            }
            self.sys.rhs(t + h, xs, k4, ws)?;
            for i in 0..n {
                self.x_b[i] = x[i] + h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
            }
        }
        self.stats.rhs_evals += 3;
        let t_new = if last { self.t_end } else { t + h };
        check_finite_state("trial stage", t_new, &self.x_b)?;
        self.stats.steps += 1;
        self.x_a.copy_from_slice(&self.x);
        self.f_a.copy_from_slice(&self.k[0]);
        self.t_prev = t;
        self.h_dense = t_new - t;
        self.t = t_new;
        self.x.copy_from_slice(&self.x_b);
        self.eval_f()?;
        self.f_b.copy_from_slice(&self.k[0]);
        let terminal = {
            // Disjoint field borrows: the Hermite data vs the event tracker and the state.
            let (xa, fa, xb, fb) = (&self.x_a, &self.f_a, &self.x_b, &self.f_b);
            let (tp, hd) = (self.t_prev, self.h_dense);
            let dense = |s: f64, out: &mut [f64]| hermite(xa, fa, xb, fb, tp, hd, s, out);
            self.tracker.detect_and_stop(
                self.t_prev,
                &mut self.t,
                &mut self.x,
                dense,
                &mut self.stats,
            )?
        };
        if let Some((index, te)) = terminal {
            self.f_valid = false;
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
        if self.h_dense > 0.0 {
            let (xa, fa, xb, fb) = (&self.x_a, &self.f_a, &self.x_b, &self.f_b);
            hermite(xa, fa, xb, fb, self.t_prev, self.h_dense, t, out);
        } else {
            out.copy_from_slice(&self.x);
        }
    }

    fn last_events(&self) -> &[EventHit] {
        &self.tracker.hits
    }

    fn stats(&self) -> SolverStats {
        self.stats
    }
}
