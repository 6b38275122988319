//! ODE integrators with event location: explicit Dormand–Prince 5(4), stiff Radau IIA 5,
//! fixed-step classical Runge–Kutta 4 and a discrete-gradient method for port-Hamiltonian
//! systems — one ODE contract used by every crate of the workspace.
//!
//! # Problem
//!
//! ```text
//! dx/dt = f(t, x),   x(t0) = x0,   t ∈ [t0, t_end]   (t in s, x in the model's units)
//! events: zero crossings g_i(t, x) = 0 with a direction (Rising: g goes − → +, Falling: + → −)
//! ```
//!
//! A model implements [`OdeSystem`] (state as `&[f64]` slices, so it may keep its own state in
//! stack types such as `SVector<f64, N>` and copy in and out of slices; see the example below).
//! Its right-hand side is *fallible* (it returns the model's own error type, into which the
//! solvers' errors convert) and takes a *caller-owned workspace* (scratch memory created once
//! per solver by [`OdeSystem::workspace`], or handed over with `with_workspace` and recovered
//! with `into_workspace` to reuse it over a sweep). Zero-crossing functions implement
//! [`EventFunctions`] (or use [`EventFn`] for one scalar function, [`NoEvents`] for none).
//! One options type ([`SolverOptions`]) and one method enum ([`Method`]) serve every solver;
//! every result carries [`SolverStats`]. Reference problems with exact solutions or
//! invariants for tests are in [`test_models`].
//!
//! # Two ways to integrate
//!
//! * [`solve`]: integrate from `t0` to `t_end` (or the first terminal event) and return a
//!   [`Solution`] with the recorded trajectory ([`Record`]), all events met, the
//!   [`StopReason`] and [`SolverStats`].
//! * A stepper ([`Dopri5`], [`Radau5`]) implementing [`Stepper`]: [`Stepper::step`] advances one
//!   accepted step and returns a [`StepOutcome`]; the state is available through
//!   [`Stepper::t`]/[`Stepper::x`], the dense output of the last step through
//!   [`Stepper::interpolate`], and [`Stepper::reset`] restarts from a new state (after the reset
//!   map of a hybrid system, e.g. a heel strike). Every buffer is allocated once when the stepper
//!   is created; the step loop does not allocate (except to store an [`EventHit`] when an event
//!   occurs).
//!
//! # Methods
//!
//! | method | type | order | use |
//! |---|---|---|---|
//! | [`Dopri5`] | explicit Runge–Kutta, Dormand & Prince (1980), 5(4) with FSAL | 5, dense output 4 | non-stiff problems |
//! | [`Radau5`] | implicit Radau IIA, 3 stages, Hairer & Wanner (1996) RADAU5 | 5 (stage order 3), dense output 3 | stiff problems (contact, high-gain, μ ≫ 1) |
//! | [`Bdf`] | variable-order NDF/BDF, Shampine & Reichelt (1997), as `ode15s` and scipy's `BDF` | 1–5, dense output of the order | stiff problems with slowly changing Jacobians |
//! | [`Rk4`] | classical Runge–Kutta, fixed step [`SolverOptions::fixed_step`] | 4, dense output 3 (Hermite) | reproducing fixed-step computations |
//! | [`DiscreteGradient`] ([`discrete_gradient`]) | implicit midpoint discrete gradient (Gonzalez 1996) | 2, fixed step | port-Hamiltonian systems: exact discrete power balance |
//!
//! # Error control
//!
//! Both adaptive methods use the weighted RMS norm of Hairer, Nørsett & Wanner (1993, eq. II.4.11):
//!
//! ```text
//! sk_i = atol + rtol · max(|x_i(t_n)|, |x_i(t_n+1)|)
//! err  = sqrt( (1/n) Σ_i (e_i / sk_i)² )          step accepted iff err ≤ 1
//! ```
//!
//! `rtol` is dimensionless, `atol` is in state units: one value for all components
//! ([`Tolerances::atol`]) or one per component ([`SolverOptions::atol_vector`], for states
//! whose components have different units or scales).
//!
//! [`Dopri5`] uses these weights with its order-4 estimate. [`Radau5`] follows RADAU5: its
//! embedded estimate is of order 3, so it works with the transformed tolerances
//! `rtol' = 0.1 rtol^(2/3)`, `atol' = rtol' · atol/rtol` and the weights
//! `sk_i = atol' + rtol' |x_i(t_n)|` (step start); with this convention the global error of both
//! methods is of the order of `rtol`.
//!
//! # Events
//!
//! After every accepted step `[t_n, t_n+1]` each event function is evaluated at `t_n+1`. Event `i`
//! is detected when its value changes sign in the requested [`Direction`]:
//!
//! ```text
//! Rising : g_i(t_n) < 0  and  g_i(t_n+1) ≥ 0
//! Falling: g_i(t_n) > 0  and  g_i(t_n+1) ≤ 0
//! ```
//!
//! The crossing is then located on the step's dense-output polynomial by an Illinois
//! (modified regula falsi) bracketing iteration with a bisection safeguard, down to a bracket of
//! width `4 ε (max(|t_n|, |t_n+1|) + h)` (a few ulps of t), at most [`MAX_ROOT_ITERATIONS`]
//! iterations (else [`Error::NoConvergence`]). The reported time is the *right* end of the final
//! bracket, i.e. the first computed point at which the crossing has happened. All events of a step
//! are reported in time order; at the first *terminal* one the integration stops and the state is
//! the interpolant at the event time.
//!
//! **Restart rule.** A function that is exactly zero at the start of a step (at `t0`, after
//! [`Stepper::reset`], or after a terminal event) cannot trigger in that step, because the test
//! above requires a strictly non-zero value at `t_n`. Since the located event time is on the
//! post-crossing side, continuing after a terminal event does not re-trigger the same event.
//! After a reset map, put the state exactly on the guard surface (g = 0) or on its far side to
//! avoid an immediate re-trigger.
//!
//! # Errors
//!
//! An `Err` of the model's right-hand side or Jacobian stops the solver and is returned
//! unchanged. Invalid options ([`Tolerances`], [`SolverOptions`]) give [`Error::NonPositive`],
//! [`Error::NonFinite`], [`Error::OutOfRange`] or [`Error::NotIncreasing`]; a state or
//! `atol_vector` of the wrong length gives [`Error::DimensionMismatch`]; a non-finite
//! right-hand side, Jacobian or event function at an accepted state gives
//! [`Error::NonFiniteState`] naming what was evaluated, the first non-finite component and the
//! time (a non-finite value in a trial stage is treated as a step rejection with `h ← h/10`,
//! at most [`MAX_NONFINITE_RETRIES`] times in a row); a step size below `16 ε |t|` gives
//! [`Error::StepSizeUnderflow`]; more than `max_steps` attempted steps give
//! [`Error::TooManySteps`].
//!
//! # Example: a fixed-size (stack) model and a terminal event
//!
//! A harmonic oscillator kept in an `SVector<f64, 2>`, stopped when the position falls through
//! zero (a quarter period, t = π/2 s for ω = 1 rad/s):
//!
//! ```
//! use nalgebra::SVector;
//! use phs_core::ode::{solve, Direction, EventFn, Method, OdeSystem, SolverOptions, StopReason};
//!
//! struct Oscillator { omega: f64 }
//! impl OdeSystem for Oscillator {
//!     type Workspace = ();
//!     type Error = phs_core::Error;
//!     fn dim(&self) -> usize { 2 }
//!     fn workspace(&self) {}
//!     fn rhs(&self, _t: f64, x: &[f64], dxdt: &mut [f64], _ws: &mut ()) -> phs_core::Result<()> {
//!         let x = SVector::<f64, 2>::from_column_slice(x);           // stack copy
//!         let f = SVector::<f64, 2>::new(x[1], -self.omega * self.omega * x[0]);
//!         dxdt.copy_from_slice(f.as_slice());
//!         Ok(())
//!     }
//! }
//!
//! let opts = SolverOptions::new(1e-10, 1e-12)?;
//! let zero_crossing = EventFn::new(Direction::Falling, |_t: f64, x: &[f64]| x[0]);
//! let sol = solve(Method::Dopri5, &Oscillator { omega: 1.0 }, 0.0, &[1.0, 0.0], 10.0,
//!                 &zero_crossing, &opts)?;
//! let StopReason::Event { index, t } = sol.stop else { panic!("no event") };
//! assert_eq!(index, 0);
//! approx::assert_abs_diff_eq!(t, std::f64::consts::FRAC_PI_2, epsilon = 1e-9);
//! approx::assert_abs_diff_eq!(sol.last_state()[1], -1.0, epsilon = 1e-9);
//! # Ok::<(), phs_core::Error>(())
//! ```
//!
//! # References
//!
//! * J. R. Dormand, P. J. Prince, "A family of embedded Runge–Kutta formulae", J. Comput. Appl.
//!   Math. 6 (1980) 19–26.
//! * E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential Equations I*, 2nd ed.,
//!   Springer 1993 (DOPRI5, dense output, step-size control).
//! * E. Hairer, G. Wanner, *Solving Ordinary Differential Equations II*, 2nd ed., Springer 1996,
//!   Sec. IV.8 (RADAU5).
//! * O. Gonzalez, "Time integration and discrete Hamiltonian systems", J. Nonlinear Sci. 6 (1996)
//!   449–467 (midpoint discrete gradient).

mod bdf;
mod discrete_gradient;
mod dopri5;
mod events;
mod linalg;
mod radau5;
mod rk4;
mod solve;
pub mod test_models;

pub use bdf::{BDF_MAX_NEWTON, BDF_MAX_ORDER, Bdf};
pub use discrete_gradient::{
    DG_BLEND_REL, DG_MAX_NEWTON, DgStep, DiscreteGradient, DiscreteGradientOptions, dg_blend,
    discrete_gradient,
};
pub use dopri5::Dopri5;
pub use events::MAX_ROOT_ITERATIONS;
pub use radau5::{RADAU5_MAX_NEWTON, Radau5};
pub use rk4::Rk4;
pub use solve::{Solution, solve, solve_stepper, stepper};

use crate::{Error, Result};
use nalgebra::DMatrix;

/// Consecutive trial steps with a non-finite stage value tolerated (each one divides h by 10)
/// before [`Error::NonFiniteState`] is returned.
pub const MAX_NONFINITE_RETRIES: usize = 20;

/// Smallest admissible relative tolerance: `100 ε ≈ 2.2e-14`; below it the error estimate is
/// dominated by round-off and the step size collapses.
pub const MIN_RTOL: f64 = 100.0 * f64::EPSILON;

/// An ODE `dx/dt = f(t, x)` (t in s): the model side of the ODE contract.
///
/// * **Fallible**: [`rhs`](Self::rhs) and [`jacobian`](Self::jacobian) return the model's own
///   error type ([`Error`](Self::Error), e.g. a configuration outside the model's domain); the
///   solver stops at the first `Err` and returns it unchanged — unless the model declares the
///   error *recoverable* ([`is_recoverable`](Self::is_recoverable)) and it occurs in a trial
///   stage of an adaptive method, which then rejects the step and retries with `h ← h/10` (as
///   SUNDIALS does for a recoverable right-hand-side failure), returning the error after
///   [`MAX_NONFINITE_RETRIES`] attempts. Solver failures
///   ([`crate::Error`]: step budget, step-size underflow, …) convert into the same type, so a
///   crate's solve functions return that crate's error enum. Non-finite *values* are not
///   errors of the model: the solver rejects the trial step (`h ← h/10`) and gives up with
///   [`crate::Error::NonFiniteState`] after [`MAX_NONFINITE_RETRIES`] attempts, or at once at
///   an accepted point.
/// * **Caller-owned workspace**: scratch memory of the evaluation ([`Workspace`](Self::Workspace),
///   `()` for none) is created once by [`workspace`](Self::workspace) — the steppers do it when
///   they are created, or take one through `with_workspace` so that a sweep reuses it — and
///   passed to every call, so the model needs no interior mutability and no per-thread state.
///
/// Implemented for references, so a stepper may own a `&Model`.
///
/// # Examples
/// A model with a workspace and a domain error:
/// ```
/// use phs_core::ode::{solve, Method, NoEvents, OdeSystem, SolverOptions};
///
/// /// ẋ = −x / (1 − x), defined for x < 1.
/// struct Saturating;
/// impl OdeSystem for Saturating {
///     type Workspace = ();
///     type Error = phs_core::Error;
///     fn dim(&self) -> usize { 1 }
///     fn workspace(&self) {}
///     fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64], _ws: &mut ()) -> phs_core::Result<()> {
///         if x[0] >= 1.0 {
///             return Err(phs_core::Error::OutOfRange { name: "x", value: x[0], min: f64::NEG_INFINITY, max: 1.0 });
///         }
///         dx[0] = -x[0] / (1.0 - x[0]);
///         Ok(())
///     }
/// }
/// let opts = SolverOptions::new(1e-8, 1e-10)?;
/// let sol = solve(Method::Dopri5, &Saturating, 0.0, &[0.5], 1.0, &NoEvents, &opts)?;
/// assert!(sol.last_state()[0] < 0.5);
/// assert!(solve(Method::Dopri5, &Saturating, 0.0, &[2.0], 1.0, &NoEvents, &opts).is_err());
/// # Ok::<(), phs_core::Error>(())
/// ```
pub trait OdeSystem {
    /// Scratch memory of [`rhs`](Self::rhs)/[`jacobian`](Self::jacobian) (`()` for none).
    type Workspace;
    /// The model's error type; solver errors convert into it.
    type Error: From<Error>;

    /// State dimension n.
    fn dim(&self) -> usize;

    /// A fresh workspace for this model (called once per solver, not per step).
    fn workspace(&self) -> Self::Workspace;

    /// Right-hand side: writes `f(t, x)` into `dxdt` (both of length [`dim`](Self::dim)).
    ///
    /// # Errors
    /// The model's own errors (the solver returns them unchanged).
    fn rhs(
        &self,
        t: f64,
        x: &[f64],
        dxdt: &mut [f64],
        ws: &mut Self::Workspace,
    ) -> std::result::Result<(), Self::Error>;

    /// Jacobian `∂f/∂x` (n×n) at `(t, x)` into `jac`, used by the implicit methods.
    ///
    /// The default uses forward differences, column by column
    /// ([`finite_difference_jacobian`]):
    ///
    /// ```text
    /// δ_j = sqrt(ε) · max(|x_j|, 1)          (ε = f64::EPSILON ≈ 2.2e-16)
    /// J[:, j] ≈ (f(t, x + δ_j e_j) − f(t, x)) / δ_j
    /// ```
    ///
    /// which balances truncation (∝ δ) and cancellation (∝ ε/δ) errors, so the entries are
    /// accurate to about `sqrt(ε) ≈ 1e-8` relative. That is enough for simplified Newton
    /// iterations; override with an analytic Jacobian for speed or very badly scaled states.
    /// The default allocates two n-vectors per call (Jacobians are evaluated rarely).
    ///
    /// # Errors
    /// As [`rhs`](Self::rhs).
    ///
    /// # Examples
    /// ```
    /// use nalgebra::DMatrix;
    /// use phs_core::ode::{FnSystem, OdeSystem};
    /// let decay = FnSystem::new(1, |_t: f64, x: &[f64], dx: &mut [f64]| dx[0] = -3.0 * x[0]);
    /// let mut jac = DMatrix::zeros(1, 1);
    /// decay.jacobian(0.0, &[2.0], &mut jac, &mut ())?;
    /// approx::assert_abs_diff_eq!(jac[(0, 0)], -3.0, epsilon = 1e-6);
    /// # Ok::<(), phs_core::Error>(())
    /// ```
    fn jacobian(
        &self,
        t: f64,
        x: &[f64],
        jac: &mut DMatrix<f64>,
        ws: &mut Self::Workspace,
    ) -> std::result::Result<(), Self::Error> {
        finite_difference_jacobian(self, t, x, jac, ws)
    }

    /// Whether `err`, returned by [`rhs`](Self::rhs) in a trial stage, may be cured by a
    /// smaller step (e.g. a stage that overshoots the model's domain). Default `false`: every
    /// error stops the solver. Errors at accepted states are never recovered.
    fn is_recoverable(&self, err: &Self::Error) -> bool {
        let _ = err;
        false
    }
}

impl<T: OdeSystem + ?Sized> OdeSystem for &T {
    type Workspace = T::Workspace;
    type Error = T::Error;
    fn dim(&self) -> usize {
        (**self).dim()
    }
    fn workspace(&self) -> T::Workspace {
        (**self).workspace()
    }
    fn rhs(
        &self,
        t: f64,
        x: &[f64],
        dxdt: &mut [f64],
        ws: &mut T::Workspace,
    ) -> std::result::Result<(), T::Error> {
        (**self).rhs(t, x, dxdt, ws)
    }
    fn jacobian(
        &self,
        t: f64,
        x: &[f64],
        jac: &mut DMatrix<f64>,
        ws: &mut T::Workspace,
    ) -> std::result::Result<(), T::Error> {
        (**self).jacobian(t, x, jac, ws)
    }
    fn is_recoverable(&self, err: &T::Error) -> bool {
        (**self).is_recoverable(err)
    }
}

/// Forward-difference Jacobian with the step of [`OdeSystem::jacobian`]'s default
/// (`δ_j = √ε · max(|x_j|, 1)`, backward where `x_j + δ_j` overflows). Non-finite values of the
/// right-hand side propagate into `jac`; the solvers check it.
///
/// # Errors
/// The model's errors; [`Error::DimensionMismatch`] if `x.len()` or the shape of `jac` differs
/// from `sys.dim()`.
pub fn finite_difference_jacobian<S: OdeSystem + ?Sized>(
    sys: &S,
    t: f64,
    x: &[f64],
    jac: &mut DMatrix<f64>,
    ws: &mut S::Workspace,
) -> std::result::Result<(), S::Error> {
    let n = sys.dim();
    check_len("x", x.len(), n)?;
    check_len("Jacobian rows", jac.nrows(), n)?;
    check_len("Jacobian columns", jac.ncols(), n)?;
    let mut f0 = vec![0.0; n];
    let mut f1 = vec![0.0; n];
    let mut xp = x.to_vec();
    sys.rhs(t, x, &mut f0, ws)?;
    let sqrt_eps = f64::EPSILON.sqrt();
    for j in 0..n {
        let delta = sqrt_eps * x[j].abs().max(1.0);
        // Forward step; backward if the forward one overflows (|x_j| near f64::MAX).
        xp[j] = x[j] + delta;
        if !xp[j].is_finite() {
            xp[j] = x[j] - delta;
        }
        // The step actually taken (representable), for a consistent quotient.
        let d = xp[j] - x[j];
        sys.rhs(t, &xp, &mut f1, ws)?;
        for i in 0..n {
            jac[(i, j)] = (f1[i] - f0[i]) / d;
        }
        xp[j] = x[j];
    }
    Ok(())
}

/// The constructor `new`, the accessors (`system`, `system_mut`, `events`, `into_workspace`)
/// and the `Debug` impl that every stepper has in the same form. A stepper type has the fields
/// `sys`, `ws`, `tracker` (an [`EventTracker`](events::EventTracker)), `t`, `t_end`, `x`, `h`,
/// `stats`, and defines `with_workspace` itself; `extra` names further fields for `Debug`.
/// The doc comment given is `new`'s.
macro_rules! stepper_common {
    ($ty:ident, debug: [$($extra:ident),*], $(#[$new_doc:meta])*) => {
        impl<S: OdeSystem, E> std::fmt::Debug for $ty<S, E> {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.debug_struct(stringify!($ty))
                    .field("t", &self.t)
                    .field("t_end", &self.t_end)
                    .field("x", &self.x)
                    .field("h", &self.h)
                    $(.field(stringify!($extra), &self.$extra))*
                    .field("stats", &self.stats)
                    .finish_non_exhaustive()
            }
        }

        impl<S: OdeSystem, E: EventFunctions> $ty<S, E> {
            $(#[$new_doc])*
            pub fn new(
                sys: S,
                events: E,
                t0: f64,
                x0: &[f64],
                t_end: f64,
                opts: &SolverOptions,
            ) -> Result<Self, S::Error> {
                let ws = sys.workspace();
                Self::with_workspace(sys, ws, events, t0, x0, t_end, opts)
            }

            /// The system.
            pub fn system(&self) -> &S {
                &self.sys
            }

            /// Mutable access to the system (e.g. to switch the mode of a hybrid model); call
            /// [`Stepper::reset`] afterwards so that the step history is discarded.
            pub fn system_mut(&mut self) -> &mut S {
                &mut self.sys
            }

            /// The event functions.
            pub fn events(&self) -> &E {
                self.tracker.events()
            }

            /// The model's workspace, for reuse by another solve.
            pub fn into_workspace(self) -> S::Workspace {
                self.ws
            }
        }
    };
}
pub(crate) use stepper_common;

/// The checks every stepper makes on construction: `x0` of length `n`, valid options, finite
/// `t0`, `t_end` and `x0` with `t_end > t0`.
pub(crate) fn check_construction(
    n: usize,
    t0: f64,
    x0: &[f64],
    t_end: f64,
    opts: &SolverOptions,
) -> Result<()> {
    check_len("x0", x0.len(), n)?;
    opts.validate()?;
    check_start(t0, x0, t_end)
}

/// A stepper's work budget: attempted steps, and optionally wall-clock time from its
/// construction ([`SolverOptions::max_steps`], [`SolverOptions::time_limit`]).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Budget {
    max_steps: usize,
    deadline: Option<(std::time::Instant, std::time::Duration)>,
}

impl Budget {
    pub(crate) fn new(opts: &SolverOptions) -> Self {
        Self {
            max_steps: opts.max_steps,
            deadline: opts.time_limit.map(|l| (std::time::Instant::now(), l)),
        }
    }

    /// [`Error::TooManySteps`] once `attempted` reaches the step budget, [`Error::TimeLimit`]
    /// once the wall-clock limit has passed.
    pub(crate) fn check(&self, attempted: usize, t: f64) -> Result<()> {
        if attempted >= self.max_steps {
            return Err(Error::TooManySteps {
                max_steps: self.max_steps,
                t,
            });
        }
        if let Some((start, limit)) = self.deadline
            && start.elapsed() > limit
        {
            return Err(Error::TimeLimit {
                limit_s: limit.as_secs_f64(),
                t,
            });
        }
        Ok(())
    }
}

/// [`Error::DimensionMismatch`] unless `got == expected`.
pub(crate) fn check_len(name: &'static str, got: usize, expected: usize) -> Result<()> {
    if got == expected {
        Ok(())
    } else {
        Err(Error::DimensionMismatch {
            name,
            expected,
            got,
        })
    }
}

/// [`Error::NonFiniteState`] naming the first non-finite entry of `v`, if any.
pub(crate) fn check_finite_state(what: &'static str, t: f64, v: &[f64]) -> Result<()> {
    match v.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(index) => Err(Error::NonFiniteState { what, index, t }),
    }
}

/// An [`OdeSystem`] from an infallible closure `f(t, x, dxdt)` (no workspace; errors are
/// [`crate::Error`]).
///
/// # Examples
/// ```
/// use phs_core::ode::{FnSystem, OdeSystem};
/// let decay = FnSystem::new(1, |_t: f64, x: &[f64], dx: &mut [f64]| dx[0] = -x[0]);
/// let mut dx = [0.0];
/// decay.rhs(0.0, &[2.0], &mut dx, &mut ())?;
/// assert_eq!(dx[0], -2.0);
/// # Ok::<(), phs_core::Error>(())
/// ```
#[derive(Clone, Copy, Debug)]
pub struct FnSystem<F> {
    dim: usize,
    f: F,
}

impl<F: Fn(f64, &[f64], &mut [f64])> FnSystem<F> {
    /// Wrap `f` as a system of dimension `dim`.
    pub fn new(dim: usize, f: F) -> Self {
        Self { dim, f }
    }
}

impl<F: Fn(f64, &[f64], &mut [f64])> OdeSystem for FnSystem<F> {
    type Workspace = ();
    type Error = Error;
    fn dim(&self) -> usize {
        self.dim
    }
    fn workspace(&self) {}
    fn rhs(&self, t: f64, x: &[f64], dxdt: &mut [f64], _ws: &mut ()) -> Result<()> {
        (self.f)(t, x, dxdt);
        Ok(())
    }
}

/// Crossing direction of an event function.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Direction {
    /// g goes from negative to non-negative.
    Rising,
    /// g goes from positive to non-positive.
    Falling,
    /// Either of the above.
    Either,
}

/// Zero-crossing (event, guard) functions `g_i(t, x)`, `i = 0..count()`.
///
/// See the [module documentation](self) for the detection and restart rules.
/// Implemented for references.
pub trait EventFunctions {
    /// Number of event functions.
    fn count(&self) -> usize;
    /// Writes `g_i(t, x)` for all `i` into `g` (length [`count`](Self::count)).
    fn eval(&self, t: f64, x: &[f64], g: &mut [f64]);
    /// Which crossings of `g_i` count (default [`Direction::Either`]).
    fn direction(&self, _i: usize) -> Direction {
        Direction::Either
    }
    /// Whether the integration stops at a crossing of `g_i` (default `true`).
    fn terminal(&self, _i: usize) -> bool {
        true
    }
}

impl<T: EventFunctions + ?Sized> EventFunctions for &T {
    fn count(&self) -> usize {
        (**self).count()
    }
    fn eval(&self, t: f64, x: &[f64], g: &mut [f64]) {
        (**self).eval(t, x, g)
    }
    fn direction(&self, i: usize) -> Direction {
        (**self).direction(i)
    }
    fn terminal(&self, i: usize) -> bool {
        (**self).terminal(i)
    }
}

/// No event functions.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct NoEvents;

impl EventFunctions for NoEvents {
    fn count(&self) -> usize {
        0
    }
    fn eval(&self, _t: f64, _x: &[f64], _g: &mut [f64]) {}
}

/// One scalar event function from a closure `g(t, x) -> f64`, terminal unless
/// [`non_terminal`](Self::non_terminal) is called.
///
/// # Examples
/// ```
/// use phs_core::ode::{Direction, EventFn, EventFunctions};
/// let ground = EventFn::new(Direction::Falling, |_t: f64, x: &[f64]| x[0]).non_terminal();
/// let mut g = [0.0];
/// ground.eval(0.0, &[0.5, -1.0], &mut g);
/// assert_eq!(g[0], 0.5);
/// assert!(!ground.terminal(0));
/// ```
#[derive(Clone, Copy, Debug)]
pub struct EventFn<G> {
    direction: Direction,
    terminal: bool,
    g: G,
}

impl<G: Fn(f64, &[f64]) -> f64> EventFn<G> {
    /// A terminal event on the zero crossings of `g` in `direction`.
    pub fn new(direction: Direction, g: G) -> Self {
        Self {
            direction,
            terminal: true,
            g,
        }
    }
    /// Make the event non-terminal (recorded, integration continues).
    pub fn non_terminal(mut self) -> Self {
        self.terminal = false;
        self
    }
}

impl<G: Fn(f64, &[f64]) -> f64> EventFunctions for EventFn<G> {
    fn count(&self) -> usize {
        1
    }
    fn eval(&self, t: f64, x: &[f64], g: &mut [f64]) {
        g[0] = (self.g)(t, x);
    }
    fn direction(&self, _i: usize) -> Direction {
        self.direction
    }
    fn terminal(&self, _i: usize) -> bool {
        self.terminal
    }
}

/// Relative and absolute error tolerances (see the [module docs](self) for the norm).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Tolerances {
    /// Relative tolerance (dimensionless), `MIN_RTOL ≤ rtol ≤ 1`.
    pub rtol: f64,
    /// Absolute tolerance (state units), `> 0`.
    pub atol: f64,
}

impl Tolerances {
    /// Checked constructor.
    ///
    /// # Errors
    /// [`Error::NonFinite`], [`Error::NonPositive`] for `atol ≤ 0`, [`Error::OutOfRange`] for
    /// `rtol ∉ [MIN_RTOL, 1]`.
    ///
    /// # Examples
    /// ```
    /// use phs_core::ode::Tolerances;
    /// assert!(Tolerances::new(1e-8, 1e-10).is_ok());
    /// assert!(Tolerances::new(0.0, 1e-10).is_err());
    /// ```
    pub fn new(rtol: f64, atol: f64) -> Result<Self> {
        let t = Self { rtol, atol };
        t.validate()?;
        Ok(t)
    }

    /// Re-check the (public) fields.
    ///
    /// # Errors
    /// As [`Tolerances::new`].
    pub fn validate(&self) -> Result<()> {
        crate::ensure_finite("rtol", self.rtol)?;
        crate::ensure_positive("atol", self.atol)?;
        if !(MIN_RTOL..=1.0).contains(&self.rtol) {
            return Err(Error::OutOfRange {
                name: "rtol",
                value: self.rtol,
                min: MIN_RTOL,
                max: 1.0,
            });
        }
        Ok(())
    }
}

impl Default for Tolerances {
    /// `rtol = 1e-6`, `atol = 1e-9`.
    fn default() -> Self {
        Self {
            rtol: 1e-6,
            atol: 1e-9,
        }
    }
}

/// What [`solve`] stores in [`Solution::t`]/[`Solution::x`].
#[derive(Clone, Debug, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Record {
    /// The initial state and the state after every accepted step (default).
    #[default]
    Steps,
    /// Only the initial and the final state.
    Nothing,
    /// The dense output at these times (s), strictly increasing, within `[t0, t_end]`; times
    /// after a terminal event are not reached and not recorded.
    Times(Vec<f64>),
}

/// Options of the adaptive solvers.
///
/// Fields are public; every solver validates them ([`SolverOptions::validate`]) when it is
/// created.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SolverOptions {
    /// Error tolerances (default [`Tolerances::default`]).
    pub tolerances: Tolerances,
    /// First step size (s); `None` (default) selects it automatically (Hairer et al. 1993,
    /// Sec. II.4, "starting step size").
    pub h_initial: Option<f64>,
    /// Largest step size (s), default `f64::INFINITY`. Set it below the shortest duration of a
    /// sign excursion of an event function to be sure not to step over a pair of crossings.
    pub h_max: f64,
    /// Largest number of attempted (accepted + rejected) steps over the lifetime of a stepper,
    /// default 100 000.
    pub max_steps: usize,
    /// What [`solve`] records (default [`Record::Steps`]).
    pub record: Record,
    /// Per-component absolute tolerances (state units, each `> 0`), overriding
    /// `tolerances.atol` when set (default `None`); the length must equal the system
    /// dimension (checked when a stepper is created).
    pub atol_vector: Option<Vec<f64>>,
    /// Step size (s) of the fixed-step method [`Method::Rk4`] (required by it, ignored by the
    /// adaptive methods; default `None`).
    pub fixed_step: Option<f64>,
    /// Optional wall-clock limit on a stepper's work, measured from its construction (default
    /// `None`: no limit). When set, a step that would start after the limit returns
    /// [`Error::TimeLimit`]. A run that ends within the limit is bitwise the same as without
    /// one; whether a run ends within it depends on the machine, so results that must be
    /// reproducible bound their work by [`Self::max_steps`] instead.
    #[cfg_attr(feature = "serde", serde(default))]
    pub time_limit: Option<std::time::Duration>,
}

impl Default for SolverOptions {
    fn default() -> Self {
        Self {
            tolerances: Tolerances::default(),
            h_initial: None,
            h_max: f64::INFINITY,
            max_steps: 100_000,
            record: Record::Steps,
            atol_vector: None,
            fixed_step: None,
            time_limit: None,
        }
    }
}

impl SolverOptions {
    /// Default options with the given tolerances.
    ///
    /// # Errors
    /// As [`Tolerances::new`].
    ///
    /// # Examples
    /// ```
    /// use phs_core::ode::{Record, SolverOptions};
    /// let opts = SolverOptions::new(1e-8, 1e-10)?.with_h_max(0.01)?.with_record(Record::Nothing);
    /// assert_eq!(opts.h_max, 0.01);
    /// # Ok::<(), phs_core::Error>(())
    /// ```
    pub fn new(rtol: f64, atol: f64) -> Result<Self> {
        Ok(Self {
            tolerances: Tolerances::new(rtol, atol)?,
            ..Self::default()
        })
    }

    /// Set the largest step size (s).
    ///
    /// # Errors
    /// [`Error::NonPositive`] unless `h_max > 0` (`f64::INFINITY` allowed).
    pub fn with_h_max(mut self, h_max: f64) -> Result<Self> {
        self.h_max = h_max;
        self.validate()?;
        Ok(self)
    }

    /// Set the first step size (s).
    ///
    /// # Errors
    /// [`Error::NonFinite`], [`Error::NonPositive`].
    pub fn with_h_initial(mut self, h: f64) -> Result<Self> {
        self.h_initial = Some(h);
        self.validate()?;
        Ok(self)
    }

    /// Set the step budget.
    ///
    /// # Errors
    /// A wall-clock limit on a stepper's work ([`Self::time_limit`]).
    ///
    /// # Errors
    /// [`Error::NonPositive`] for a zero limit.
    pub fn with_time_limit(mut self, limit: std::time::Duration) -> Result<Self> {
        self.time_limit = Some(limit);
        self.validate()?;
        Ok(self)
    }

    /// [`Error::NonPositive`] if `max_steps == 0`.
    pub fn with_max_steps(mut self, max_steps: usize) -> Result<Self> {
        self.max_steps = max_steps;
        self.validate()?;
        Ok(self)
    }

    /// Set what [`solve`] records (checked by [`solve`] against the interval).
    pub fn with_record(mut self, record: Record) -> Self {
        self.record = record;
        self
    }

    /// Set per-component absolute tolerances (state units).
    ///
    /// # Errors
    /// [`Error::NonFinite`] / [`Error::NonPositive`] for an entry that is not finite and
    /// positive.
    ///
    /// # Examples
    /// A position in m and a velocity in m/s with their own absolute tolerances:
    /// ```
    /// use phs_core::ode::SolverOptions;
    /// let opts = SolverOptions::new(1e-8, 1e-10)?.with_atol_vector(vec![1e-9, 1e-6])?;
    /// assert_eq!(opts.atol_components(2)?, vec![1e-9, 1e-6]);
    /// assert!(opts.atol_components(3).is_err());
    /// # Ok::<(), phs_core::Error>(())
    /// ```
    pub fn with_atol_vector(mut self, atol: Vec<f64>) -> Result<Self> {
        self.atol_vector = Some(atol);
        self.validate()?;
        Ok(self)
    }

    /// Set the step size (s) of the fixed-step method [`Method::Rk4`].
    ///
    /// # Errors
    /// [`Error::NonFinite`], [`Error::NonPositive`].
    pub fn with_fixed_step(mut self, h: f64) -> Result<Self> {
        self.fixed_step = Some(h);
        self.validate()?;
        Ok(self)
    }

    /// The absolute tolerance of each of the `n` state components: `atol_vector`, or
    /// `tolerances.atol` repeated.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] if `atol_vector` does not have `n` entries.
    pub fn atol_components(&self, n: usize) -> Result<Vec<f64>> {
        match &self.atol_vector {
            Some(v) => {
                check_len("atol_vector", v.len(), n)?;
                Ok(v.clone())
            }
            None => Ok(vec![self.tolerances.atol; n]),
        }
    }

    /// Check all fields (the [`Record::Times`] range is checked by [`solve`]).
    ///
    /// # Errors
    /// As [`Tolerances::new`]; [`Error::NonPositive`] for `h_max ≤ 0`, `h_initial ≤ 0`, a zero
    /// `time_limit` or `max_steps == 0`; [`Error::NonFinite`] for a NaN `h_max` or non-finite
    /// `h_initial`;
    /// [`Error::NotIncreasing`] / [`Error::NonFinite`] for bad [`Record::Times`].
    pub fn validate(&self) -> Result<()> {
        self.tolerances.validate()?;
        if self.time_limit.is_some_and(|l| l.is_zero()) {
            return Err(Error::NonPositive {
                name: "time_limit",
                value: 0.0,
            });
        }
        if self.h_max.is_nan() {
            return Err(Error::NonFinite {
                name: "h_max",
                value: self.h_max,
            });
        }
        if self.h_max <= 0.0 {
            return Err(Error::NonPositive {
                name: "h_max",
                value: self.h_max,
            });
        }
        if let Some(h) = self.h_initial {
            crate::ensure_positive("h_initial", h)?;
        }
        if self.max_steps == 0 {
            return Err(Error::NonPositive {
                name: "max_steps",
                value: 0.0,
            });
        }
        if let Some(v) = &self.atol_vector {
            for &a in v {
                crate::ensure_positive("atol_vector", a)?;
            }
        }
        if let Some(h) = self.fixed_step {
            crate::ensure_positive("fixed_step", h)?;
        }
        if let Record::Times(ts) = &self.record {
            for (i, &t) in ts.iter().enumerate() {
                crate::ensure_finite("record time", t)?;
                if i > 0 && t <= ts[i - 1] {
                    return Err(Error::NotIncreasing {
                        name: "record times",
                        index: i,
                    });
                }
            }
        }
        Ok(())
    }
}

/// Why an integration stopped.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum StopReason {
    /// `t_end` was reached.
    ReachedEnd,
    /// A terminal event `index` occurred at time `t` (s).
    Event {
        /// Index of the event function.
        index: usize,
        /// Event time (s).
        t: f64,
    },
}

/// Result of one [`Stepper::step`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum StepOutcome {
    /// One step was accepted; non-terminal events met in it are in [`Stepper::last_events`].
    Step,
    /// A terminal event: the state is at the event (time `t`, s); call `step` to continue
    /// (the same crossing does not re-trigger) or [`Stepper::reset`] after a reset map.
    Event {
        /// Index of the event function.
        index: usize,
        /// Event time (s).
        t: f64,
    },
    /// The step ended at `t_end` (also returned, without stepping, by later calls).
    ReachedEnd,
}

/// One located zero crossing.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct EventHit {
    /// Index of the event function.
    pub index: usize,
    /// Event time (s).
    pub t: f64,
    /// State at the event (dense output).
    pub x: Vec<f64>,
    /// Actual crossing direction ([`Direction::Rising`] or [`Direction::Falling`]).
    pub direction: Direction,
    /// Whether the event stopped the integration.
    pub terminal: bool,
}

/// Work counters of a solver.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SolverStats {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps (error test, Newton failure, non-finite stage).
    pub rejected: usize,
    /// Right-hand-side evaluations made by the solver itself (those inside
    /// [`OdeSystem::jacobian`], e.g. the n + 1 of its finite-difference default, are not
    /// counted here; see `jac_evals`).
    pub rhs_evals: usize,
    /// Jacobian evaluations.
    pub jac_evals: usize,
    /// LU decompositions.
    pub lu_decompositions: usize,
    /// Newton iterations.
    pub newton_iterations: usize,
    /// Evaluations of the event functions (all functions at once count as one).
    pub event_evals: usize,
}

/// An integrator advanced one step at a time (for hybrid systems).
///
/// Implemented by [`Dopri5`], [`Radau5`] and [`Rk4`]; errors are the model's
/// ([`OdeSystem::Error`]).
pub trait Stepper {
    /// Error type (the model's [`OdeSystem::Error`]).
    type Error: From<Error>;
    /// Current time (s).
    fn t(&self) -> f64;
    /// Current state.
    fn x(&self) -> &[f64];
    /// Final time (s).
    fn t_end(&self) -> f64;
    /// Change the final time (s); must exceed [`t`](Self::t).
    ///
    /// # Errors
    /// [`Error::NonFinite`], [`Error::NonPositive`] (for `t_end − t ≤ 0`).
    fn set_t_end(&mut self, t_end: f64) -> Result<(), Self::Error>;
    /// Advance one accepted step (or to the first terminal event in it).
    ///
    /// # Errors
    /// See the [module documentation](self).
    fn step(&mut self) -> Result<StepOutcome, Self::Error>;
    /// Restart from `(t, x)` (s, state), e.g. after a reset map: step history, step-size
    /// controller and event signs are re-initialised; `t_end` and statistics are kept.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite `t` or state, [`Error::NonPositive`] if
    /// `t ≥ t_end`, [`Error::NonFiniteState`] if `f(t, x)` is not finite,
    /// [`Error::DimensionMismatch`] if `x.len()` differs from the system dimension; the
    /// model's errors.
    fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), Self::Error>;
    /// Start time of the last step (s): the dense output is valid on
    /// `[last_step_start(), t()]`.
    fn last_step_start(&self) -> f64;
    /// Dense output of the last step at time `t` into `out`.
    ///
    /// # Panics
    /// If `t` is outside `[last_step_start(), t()]` (up to round-off) or `out` has the wrong
    /// length.
    fn interpolate(&self, t: f64, out: &mut [f64]);
    /// Events located in the last step, in time order (the last one is terminal if the step
    /// returned [`StepOutcome::Event`]).
    fn last_events(&self) -> &[EventHit];
    /// Work counters since creation.
    fn stats(&self) -> SolverStats;
}

/// Integration method for [`solve`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum Method {
    /// Explicit Dormand–Prince 5(4) ([`Dopri5`]).
    Dopri5,
    /// Implicit Radau IIA of order 5 ([`Radau5`]), for stiff problems.
    Radau5,
    /// Classical 4th-order Runge–Kutta with the fixed step [`SolverOptions::fixed_step`]
    /// ([`Rk4`]): for reproducing fixed-step computations, not for accuracy.
    Rk4,
    /// Variable-order backward differentiation formulas, NDF form, orders 1–5 ([`Bdf`]; the
    /// method of MATLAB's `ode15s` and scipy's `BDF`), for stiff problems.
    Bdf,
}

/// Validate `t0`, `x0`, `t_end` for a stepper.
pub(crate) fn check_start(t0: f64, x0: &[f64], t_end: f64) -> Result<()> {
    crate::ensure_finite("t0", t0)?;
    crate::ensure_finite("t_end", t_end)?;
    for &v in x0 {
        crate::ensure_finite("x0", v)?;
    }
    if t_end <= t0 {
        return Err(Error::NonPositive {
            name: "t_end - t0",
            value: t_end - t0,
        });
    }
    // Both ends finite but the span overflows (e.g. −1e308 → 1e308): no step size exists.
    crate::ensure_finite("t_end - t0", t_end - t0)?;
    Ok(())
}

/// `t_end` for [`Stepper::set_t_end`]: finite and after the current time `t`.
pub(crate) fn checked_t_end(t: f64, t_end: f64) -> Result<f64> {
    crate::ensure_finite("t_end", t_end)?;
    if t_end <= t {
        return Err(Error::NonPositive {
            name: "t_end - t",
            value: t_end - t,
        });
    }
    crate::ensure_finite("t_end - t", t_end - t)?;
    Ok(t_end)
}

/// Start of a step attempt of the adaptive steppers: the step budget, the step `h` clipped to
/// `t_end` (returns `(h, last)`), and the step-size underflow test `h ≤ 16 ε |t|`.
pub(crate) fn begin_attempt(
    stats: &SolverStats,
    budget: &Budget,
    t: f64,
    t_end: f64,
    mut h: f64,
) -> Result<(f64, bool)> {
    budget.check(stats.steps + stats.rejected, t)?;
    let remaining = t_end - t;
    let last = h >= remaining * (1.0 - 1e-12) || t + h >= t_end;
    if last {
        h = remaining;
    }
    if h.is_nan() || h <= 16.0 * f64::EPSILON * t.abs().max(f64::MIN_POSITIVE) {
        return Err(Error::StepSizeUnderflow { t, h });
    }
    Ok((h, last))
}

/// The preconditions of [`Stepper::interpolate`]: `out.len() == n` and `t` in the last step
/// `[t_prev, t_now]` up to round-off.
#[track_caller]
pub(crate) fn assert_in_last_step(t: f64, t_prev: f64, t_now: f64, out_len: usize, n: usize) {
    assert_eq!(out_len, n, "output length must equal the system dimension");
    let slack = 1e-12 * (t_now - t_prev).abs() + 4.0 * f64::EPSILON * t_now.abs();
    assert!(
        t >= t_prev - slack && t <= t_now + slack,
        "interpolation time {t} outside the last step [{t_prev}, {t_now}]"
    );
}

/// Weighted RMS norm of `e` with weights `atol_i + rtol max(|a_i|, |b_i|)`.
pub(crate) fn error_norm(e: &[f64], a: &[f64], b: &[f64], rtol: f64, atol: &[f64]) -> f64 {
    let n = e.len();
    if n == 0 {
        return 0.0;
    }
    let mut s = 0.0;
    for i in 0..n {
        let sk = atol[i] + rtol * a[i].abs().max(b[i].abs());
        let r = e[i] / sk;
        s += r * r;
    }
    (s / n as f64).sqrt()
}

/// Hairer's starting step size (Hairer, Nørsett & Wanner 1993, Sec. II.4) for a method of
/// `order` with weights `atol_i + rtol |x_i|`. `f0 = f(t, x)`; uses `x1`, `f1` as scratch
/// (one right-hand-side evaluation).
#[allow(clippy::too_many_arguments)]
pub(crate) fn initial_step<S: OdeSystem>(
    sys: &S,
    ws: &mut S::Workspace,
    t: f64,
    x: &[f64],
    f0: &[f64],
    order: i32,
    h_limit: f64,
    (rtol, atol): (f64, &[f64]),
    x1: &mut [f64],
    f1: &mut [f64],
) -> Result<f64, S::Error> {
    let n = x.len();
    let mut dnf = 0.0;
    let mut dny = 0.0;
    for i in 0..n {
        let sk = atol[i] + rtol * x[i].abs();
        dnf += (f0[i] / sk).powi(2);
        dny += (x[i] / sk).powi(2);
    }
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    };
    h = h.min(h_limit);
    for i in 0..n {
        x1[i] = x[i] + h * f0[i];
    }
    sys.rhs(t + h, x1, f1, ws)?;
    let mut der2 = 0.0;
    for i in 0..n {
        let sk = atol[i] + rtol * x[i].abs();
        der2 += ((f1[i] - f0[i]) / sk).powi(2);
    }
    let der2 = der2.sqrt() / h;
    let der12 = der2.abs().max(dnf.sqrt());
    let h1 = if !der12.is_finite() {
        h * 1e-3
    } else if der12 <= 1e-15 {
        (h * 1e-3).max(1e-6)
    } else {
        (0.01 / der12).powf(1.0 / f64::from(order))
    };
    Ok((100.0 * h).min(h1).min(h_limit))
}
