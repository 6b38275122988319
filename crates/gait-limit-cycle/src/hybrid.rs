//! Hybrid systems (flow, guards, resets, failure detectors) and their strides.
//!
//! ```text
//! ẋ = F(x)                           while no guard fires          (Autonomous)
//! g_i(x) = 0 crossed in direction d_i → on_guard(i, x) decides:
//!     Reset       x⁺ = R_i(x⁻), the stride ends                    (heel strike)
//!     Ignore      the crossing is passed through                   (foot scuffing)
//!     Fail(mode)  the stride ends in a failure                     (fell, scuffed)
//! no reset before t_max                → Fail(Timeout)
//! ```
//!
//! With the variational equations the stride also returns the sensitivity of `x⁺` to the initial
//! state through the event (Aizerman & Gantmacher 1958; Müller 1995 "saltation matrix"):
//!
//! ```text
//! ∂x⁺/∂x₀ = DR(x⁻) · (I − f⁻ ∇gᵀ / (∇g · f⁻)) · Φ(t⁻),      f⁻ = F(x⁻),  Φ̇ = ∂F/∂x Φ, Φ(0) = I
//! ```
//!
//! (the stride ends at the reset, so the `f⁺` term of the full saltation matrix, which moves the
//! end point along the post-reset flow, is absent).

use nalgebra::DMatrix;
use phs_core::ode::{Direction, EventFunctions, Method, SolverOptions, Stepper, stepper};

use crate::error::{Error, Result, ensure_finite, ensure_positive};
use crate::flow::{
    AsOde, Autonomous, OnState, Variational, central_difference_jacobian, step_to_event,
};

/// Why a stride failed (a typed outcome, not an error).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum FailureMode {
    /// The walker fell (hip reached the ground, or another model-defined fall guard fired).
    Fell,
    /// The swing foot hit the ground where this is not allowed (model-defined).
    Scuffed,
    /// No reset event before `t_max` (e.g. the walker stopped or rocked back).
    Timeout,
}

/// What happens when guard `i` is crossed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GuardAction {
    /// Apply the reset map [`HybridSystem::reset`]; the stride ends.
    Reset,
    /// Pass through the crossing (e.g. scuffing of a kneeless walker at mid-stance).
    Ignore,
    /// The stride ends in a failure.
    Fail(FailureMode),
}

/// A hybrid system: an autonomous flow ([`Autonomous`]) with guards and reset maps.
pub trait HybridSystem: Autonomous {
    /// Number of guard functions.
    fn guard_count(&self) -> usize;
    /// Guard value `g_i(x)`.
    fn guard(&self, i: usize, x: &[f64]) -> f64;
    /// Crossing direction of guard `i` that counts.
    fn guard_direction(&self, i: usize) -> Direction;
    /// What a crossing of guard `i` at state `x` means.
    fn on_guard(&self, i: usize, x: &[f64]) -> GuardAction;
    /// Reset map `x⁺ = R_i(x⁻)` of guard `i` into `out`.
    fn reset(&self, i: usize, x: &[f64], out: &mut [f64]);
    /// Gradient `∇g_i(x)` into `grad` (default: central differences, see
    /// [`central_difference_jacobian`]).
    fn guard_gradient(&self, i: usize, x: &[f64], grad: &mut [f64]) {
        let mut j = DMatrix::zeros(1, x.len());
        central_difference_jacobian(|y, g| g[0] = self.guard(i, y), x, &mut j);
        grad.copy_from_slice(j.as_slice());
    }
    /// Jacobian `DR_i(x)` (n × n) into `jac` (default: central differences).
    fn reset_jacobian(&self, i: usize, x: &[f64], jac: &mut DMatrix<f64>) {
        central_difference_jacobian(|y, r| self.reset(i, y, r), x, jac);
    }
}

impl<T: HybridSystem + ?Sized> HybridSystem for &T {
    fn guard_count(&self) -> usize {
        (**self).guard_count()
    }
    fn guard(&self, i: usize, x: &[f64]) -> f64 {
        (**self).guard(i, x)
    }
    fn guard_direction(&self, i: usize) -> Direction {
        (**self).guard_direction(i)
    }
    fn on_guard(&self, i: usize, x: &[f64]) -> GuardAction {
        (**self).on_guard(i, x)
    }
    fn reset(&self, i: usize, x: &[f64], out: &mut [f64]) {
        (**self).reset(i, x, out)
    }
    fn guard_gradient(&self, i: usize, x: &[f64], grad: &mut [f64]) {
        (**self).guard_gradient(i, x, grad)
    }
    fn reset_jacobian(&self, i: usize, x: &[f64], jac: &mut DMatrix<f64>) {
        (**self).reset_jacobian(i, x, jac)
    }
}

/// The guards of a [`HybridSystem`] as `phs_core` event functions (all terminal).
struct Guards<'a, H: ?Sized>(&'a H);

impl<H: HybridSystem + ?Sized> EventFunctions for Guards<'_, H> {
    fn count(&self) -> usize {
        self.0.guard_count()
    }
    fn eval(&self, _t: f64, x: &[f64], g: &mut [f64]) {
        for (i, gi) in g.iter_mut().enumerate() {
            *gi = self.0.guard(i, x);
        }
    }
    fn direction(&self, i: usize) -> Direction {
        self.0.guard_direction(i)
    }
}

/// Options of a stride simulation.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct StrideOptions {
    /// Integration method (default [`Method::Dopri5`]: the rigid walkers are not stiff).
    pub method: Method,
    /// Integrator options (default rtol = atol = 1e-11).
    pub solver: SolverOptions,
    /// Longest stride (model time units) before [`FailureMode::Timeout`], default 20.
    pub t_max: f64,
}

impl StrideOptions {
    /// Options with tolerances `rtol`, `atol` and stride time limit `t_max`.
    ///
    /// # Errors
    /// [`Error::Phs`] for invalid tolerances, [`Error::NonPositive`] for `t_max ≤ 0`.
    pub fn new(rtol: f64, atol: f64, t_max: f64) -> Result<Self> {
        ensure_positive("t_max", t_max)?;
        Ok(Self {
            method: Method::Dopri5,
            solver: SolverOptions::new(rtol, atol)?.with_max_steps(1_000_000)?,
            t_max,
        })
    }
}

impl Default for StrideOptions {
    fn default() -> Self {
        Self::new(1e-11, 1e-11, 20.0).expect("valid defaults")
    }
}

/// A completed stride (from the start state to just after the reset).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Stride {
    /// Duration (model time units).
    pub duration: f64,
    /// Index of the guard whose reset ended the stride.
    pub guard: usize,
    /// State just before the reset `x⁻`.
    pub x_minus: Vec<f64>,
    /// State just after the reset `x⁺`.
    pub x_plus: Vec<f64>,
    /// `∂x⁺/∂x₀` with the saltation matrix (only from [`simulate_stride`] with sensitivities).
    pub sensitivity: Option<DMatrix<f64>>,
}

/// The outcome of a stride: a step or a typed failure.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum StrideOutcome {
    /// The stride ended with a reset.
    Step(Stride),
    /// The stride ended in a failure.
    Failed {
        /// Failure mode.
        mode: FailureMode,
        /// Time of the failure since the stride start.
        t: f64,
        /// State at the failure.
        x: Vec<f64>,
    },
}

impl StrideOutcome {
    /// The stride, if it completed.
    pub fn step(self) -> Option<Stride> {
        match self {
            Self::Step(s) => Some(s),
            Self::Failed { .. } => None,
        }
    }
}

/// Integrate one stride of `sys` from `x0`: until a guard crossing whose action is
/// [`GuardAction::Reset`] or [`GuardAction::Fail`], or `t_max`.
///
/// With `sensitivity = true` the variational equations are integrated alongside and the
/// saltation matrix is applied at the reset ([`saltation`]):
///
/// ```text
/// ∂x⁺/∂x₀ = DR(x⁻) · (I − f⁻ ∇gᵀ / (∇g · f⁻)) · Φ(t⁻),   f⁻ = F(x⁻),  Φ̇ = ∂F/∂x Φ,  Φ(0) = I
/// ```
///
/// (the stride ends at the reset, so the `f⁺` term of the full saltation matrix is absent).
///
/// Bounded: the integrator stops after `opts.solver`'s step budget (default 10⁶ steps,
/// [`StrideOptions::new`]) with a typed error.
///
/// # Errors
/// [`Error::Phs`] for integrator failures (a non-finite `x0`, a non-finite right-hand side,
/// guard or state, the step budget); [`Error::Grazing`] if the reset guard is crossed
/// tangentially while sensitivities are requested; [`Error::NonFinite`] if the reset map
/// gives a non-finite state or sensitivity; [`Error::DimensionMismatch`] if
/// `x0.len() != sys.dim()`.
pub fn simulate_stride<H: HybridSystem + ?Sized>(
    sys: &H,
    x0: &[f64],
    sensitivity: bool,
    opts: &StrideOptions,
) -> Result<StrideOutcome> {
    let n = sys.dim();
    crate::error::ensure_len("x0 (length)", x0.len(), n)?;
    let ev = OnState {
        events: Guards(sys),
        n,
    };
    if sensitivity {
        let v = Variational::new(sys);
        let y0 = v.initial(x0);
        let s = stepper(opts.method, &v, ev, 0.0, &y0, opts.t_max, &opts.solver)?;
        finish(sys, s, n, true)
    } else {
        let s = stepper(
            opts.method,
            AsOde(sys),
            ev,
            0.0,
            x0,
            opts.t_max,
            &opts.solver,
        )?;
        finish(sys, s, n, false)
    }
}

fn finish<H: HybridSystem + ?Sized>(
    sys: &H,
    mut s: Box<dyn Stepper<Error = crate::Error> + '_>,
    n: usize,
    sensitivity: bool,
) -> Result<StrideOutcome> {
    loop {
        let Some((i, t)) = step_to_event(&mut *s)? else {
            return Ok(StrideOutcome::Failed {
                mode: FailureMode::Timeout,
                t: s.t(),
                x: s.x()[..n].to_vec(),
            });
        };
        let y = s.x();
        let x = &y[..n];
        match sys.on_guard(i, x) {
            GuardAction::Ignore => continue,
            GuardAction::Fail(mode) => {
                return Ok(StrideOutcome::Failed {
                    mode,
                    t,
                    x: x.to_vec(),
                });
            }
            GuardAction::Reset => {
                let mut xp = vec![0.0; n];
                sys.reset(i, x, &mut xp);
                // a singular impact (e.g. a hand-built walker with NaN or zero masses, or a
                // reset whose momentum system is singular) gave NaN inside `Ok`
                for &v in &xp {
                    ensure_finite("post-reset state", v)?;
                }
                let sens = if sensitivity {
                    let phi = DMatrix::from_column_slice(n, n, &y[n..]);
                    let s = saltation(sys, i, x)? * phi;
                    for &v in s.iter() {
                        ensure_finite("stride sensitivity", v)?;
                    }
                    Some(s)
                } else {
                    None
                };
                return Ok(StrideOutcome::Step(Stride {
                    duration: t,
                    guard: i,
                    x_minus: x.to_vec(),
                    x_plus: xp,
                    sensitivity: sens,
                }));
            }
        }
    }
}

/// `DR (I − f ∇gᵀ / (∇g·f))` at the pre-reset state `x` of guard `i`.
///
/// # Errors
/// [`Error::Grazing`] if `|∇g·f| ≤ 1e-12 ‖∇g‖ ‖f‖` (or NaN).
///
/// # Panics
/// If `x.len() != sys.dim()` (programmer error).
pub fn saltation<H: HybridSystem + ?Sized>(sys: &H, i: usize, x: &[f64]) -> Result<DMatrix<f64>> {
    let n = x.len();
    let mut f = vec![0.0; n];
    sys.rhs(x, &mut f);
    let mut grad = vec![0.0; n];
    sys.guard_gradient(i, x, &mut grad);
    let rate: f64 = grad.iter().zip(&f).map(|(a, b)| a * b).sum();
    let scale = grad.iter().map(|v| v * v).sum::<f64>().sqrt()
        * f.iter().map(|v| v * v).sum::<f64>().sqrt();
    if rate.is_nan() || rate.abs() <= 1e-12 * scale {
        return Err(Error::Grazing { index: i, rate });
    }
    let mut p = DMatrix::identity(n, n);
    for r in 0..n {
        for c in 0..n {
            p[(r, c)] -= f[r] * grad[c] / rate;
        }
    }
    let mut dr = DMatrix::zeros(n, n);
    sys.reset_jacobian(i, x, &mut dr);
    Ok(dr * p)
}

/// Samples `(t, x(t))` of a trajectory.
pub type Samples = Vec<(f64, Vec<f64>)>;

/// Largest number of samples [`stride_trajectory`] records: `⌈t_max/dt⌉ + 2` must not exceed
/// 10⁶ (a plot needs a few hundred; `dt = 1e-300` looped forever at `next += dt`, and
/// `dt = 1e-9` over `t_max = 20` would have allocated 2·10¹⁰ states).
pub const MAX_TRAJECTORY_SAMPLES: usize = 1_000_000;

/// Uniformly sampled trajectory of one stride (for plots): `(t, x(t))` every `dt` from the
/// dense output, plus the state just before the reset; `None` if the stride failed.
///
/// # Errors
/// As [`simulate_stride`]; [`Error::NonPositive`] for `dt ≤ 0`; [`Error::InvalidCount`] if
/// `t_max/dt` exceeds [`MAX_TRAJECTORY_SAMPLES`]; [`Error::DimensionMismatch`] if
/// `x0.len() != sys.dim()`.
pub fn stride_trajectory<H: HybridSystem + ?Sized>(
    sys: &H,
    x0: &[f64],
    dt: f64,
    opts: &StrideOptions,
) -> Result<Option<Samples>> {
    ensure_positive("dt", dt)?;
    let n = sys.dim();
    crate::error::ensure_len("x0 (length)", x0.len(), n)?;
    let budget = (opts.t_max / dt).ceil() + 2.0;
    if budget.is_nan() || budget > MAX_TRAJECTORY_SAMPLES as f64 {
        return Err(Error::InvalidCount {
            name: "trajectory samples",
            // saturating float → integer conversion
            count: budget as usize,
            min: 1,
            max: MAX_TRAJECTORY_SAMPLES,
        });
    }
    let ev = Guards(sys);
    let mut s = stepper(
        opts.method,
        AsOde(sys),
        ev,
        0.0,
        x0,
        opts.t_max,
        &opts.solver,
    )?;
    let mut out = vec![(0.0, x0.to_vec())];
    let mut next = dt;
    let mut buf = vec![0.0; n];
    loop {
        let o = s.step()?;
        while next <= s.t() {
            s.interpolate(next, &mut buf);
            out.push((next, buf.clone()));
            next += dt;
        }
        match o {
            phs_core::ode::StepOutcome::Step => {}
            phs_core::ode::StepOutcome::ReachedEnd => return Ok(None),
            phs_core::ode::StepOutcome::Event { index, t } => match sys.on_guard(index, s.x()) {
                GuardAction::Ignore => {}
                GuardAction::Fail(_) => return Ok(None),
                GuardAction::Reset => {
                    out.push((t, s.x().to_vec()));
                    return Ok(Some(out));
                }
            },
        }
    }
}
