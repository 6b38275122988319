//! Autonomous vector fields `ẋ = F(x)`, their variational equations, and thin drivers of the
//! `phs-core` DOPRI5 integrator used by the limit-cycle and Poincaré tools.

use nalgebra::DMatrix;
use phs_core::linalg::{self, Scaling};
use phs_core::ode::{
    Dopri5, EventFunctions, NoEvents, OdeSystem, SolverOptions, StepOutcome, Stepper,
};

use crate::error::{Error, Result};

/// Eigenvalues of the square matrix `m` (unsorted) by the workspace's bounded Schur
/// decomposition ([`phs_core::linalg::eigenvalues`], `Scaling::WhenExtreme`: an ordinary
/// matrix is decomposed unchanged; nalgebra's `complex_eigenvalues` iterates without a bound
/// and can spin forever on a matrix with NaN or overflowing entries). An empty matrix has no
/// eigenvalues.
///
/// # Errors
/// [`Error::NonFinite`] for a non-finite entry; [`Error::NoConvergence`] when the budget is
/// exhausted or an eigenvalue is not finite.
pub(crate) fn eigenvalues(m: &DMatrix<f64>) -> Result<Vec<nalgebra::Complex<f64>>> {
    if m.is_empty() {
        return Ok(Vec::new());
    }
    if let Some(&v) = m.iter().find(|v| !v.is_finite()) {
        return Err(Error::NonFinite {
            name: "matrix entry (eigenvalues)",
            value: v,
        });
    }
    linalg::eigenvalues(m, Scaling::WhenExtreme).map_err(|e| match e {
        phs_core::Error::NoConvergence {
            what, iterations, ..
        } => Error::NoConvergence {
            what,
            iterations,
            residual: f64::NAN,
        },
        other => Error::Phs(other),
    })
}

/// An autonomous ODE `ẋ = F(x)` (time in the model's unit, usually s) with its Jacobian
/// `∂F/∂x`, the interface of the limit-cycle finder and of the flow of hybrid systems.
///
/// Use [`AsOde`] to hand it to the `phs-core` integrators.
pub trait Autonomous: Sync {
    /// State dimension n.
    fn dim(&self) -> usize;
    /// Writes F(x) into `dx` (both of length n).
    fn rhs(&self, x: &[f64], dx: &mut [f64]);
    /// Writes ∂F/∂x (n × n) into `jac`.
    ///
    /// The default uses central differences with step `δ_j = ε^{1/3} max(|x_j|, 1)`
    /// (truncation ∝ δ², cancellation ∝ ε/δ: balanced at ε^{1/3}, entries accurate to ≈ 1e-10
    /// relative); models override it with an exact Jacobian where they can.
    fn jacobian(&self, x: &[f64], jac: &mut DMatrix<f64>) {
        central_difference_jacobian(|x, f| self.rhs(x, f), x, jac);
    }
}

impl<T: Autonomous + ?Sized> Autonomous for &T {
    fn dim(&self) -> usize {
        (**self).dim()
    }
    fn rhs(&self, x: &[f64], dx: &mut [f64]) {
        (**self).rhs(x, dx)
    }
    fn jacobian(&self, x: &[f64], jac: &mut DMatrix<f64>) {
        (**self).jacobian(x, jac)
    }
}

/// Central-difference Jacobian of `f: ℝⁿ → ℝᵐ` at `x` into the m × n matrix `jac`, step
/// `δ_j = ε^{1/3} max(|x_j|, 1)` (see [`Autonomous::jacobian`]).
///
/// Infallible; documented outcome for hostile input: where `x_j ± δ_j` would overflow (|x_j|
/// near `f64::MAX`) that side uses `x_j` itself (a one-sided difference), so the entries are
/// finite whenever `f` is finite at the evaluated points; a non-finite `x` or `f` propagates.
///
/// # Panics
/// If `x.len()` differs from the number of columns of `jac` (programmer error).
#[track_caller]
pub fn central_difference_jacobian(
    f: impl Fn(&[f64], &mut [f64]),
    x: &[f64],
    jac: &mut DMatrix<f64>,
) {
    let (m, n) = jac.shape();
    assert_eq!(
        x.len(),
        n,
        "Jacobian columns must equal the argument length"
    );
    let mut xp = x.to_vec();
    let mut fp = vec![0.0; m];
    let mut fm = vec![0.0; m];
    let cbrt_eps = f64::EPSILON.cbrt();
    for j in 0..n {
        let d = cbrt_eps * x[j].abs().max(1.0);
        // near ±f64::MAX the perturbed point overflows (x + δ = ∞, then ∞ − x = ∞ and the
        // entry was NaN or 0): that side uses x itself (a one-sided difference)
        xp[j] = x[j] + d;
        if !xp[j].is_finite() {
            xp[j] = x[j];
        }
        let dp = xp[j] - x[j];
        f(&xp, &mut fp);
        xp[j] = x[j] - d;
        if !xp[j].is_finite() {
            xp[j] = x[j];
        }
        let dm = x[j] - xp[j];
        f(&xp, &mut fm);
        xp[j] = x[j];
        for i in 0..m {
            jac[(i, j)] = (fp[i] - fm[i]) / (dp + dm);
        }
    }
}

/// Adapter: an [`Autonomous`] field as a `phs_core::ode::OdeSystem` (time ignored).
#[derive(Debug, Clone, Copy)]
pub struct AsOde<'a, A: ?Sized>(pub &'a A);

impl<A: Autonomous + ?Sized> OdeSystem for AsOde<'_, A> {
    type Workspace = ();
    type Error = crate::Error;
    fn dim(&self) -> usize {
        self.0.dim()
    }
    fn workspace(&self) {}
    fn rhs(&self, _t: f64, x: &[f64], dxdt: &mut [f64], _ws: &mut ()) -> Result<()> {
        self.0.rhs(x, dxdt);
        Ok(())
    }
    fn jacobian(&self, _t: f64, x: &[f64], jac: &mut DMatrix<f64>, _ws: &mut ()) -> Result<()> {
        self.0.jacobian(x, jac);
        Ok(())
    }
}

/// The state together with its variational equations:
///
/// ```text
/// y = [x; vec Φ] (Φ column-major, n + n² entries),   ẋ = F(x),   Φ̇ = ∂F/∂x(x) Φ
/// ```
///
/// Started with Φ(0) = I, Φ(t) is the state-transition (sensitivity) matrix ∂φ_t(x₀)/∂x₀.
#[derive(Debug)]
pub(crate) struct Variational<'a, A: ?Sized> {
    pub(crate) sys: &'a A,
}

impl<'a, A: Autonomous + ?Sized> Variational<'a, A> {
    pub(crate) fn new(sys: &'a A) -> Self {
        Self { sys }
    }

    /// `[x; vec I]`.
    pub(crate) fn initial(&self, x: &[f64]) -> Vec<f64> {
        let n = self.sys.dim();
        let mut y = vec![0.0; n + n * n];
        y[..n].copy_from_slice(x);
        for i in 0..n {
            y[n + i * n + i] = 1.0;
        }
        y
    }
}

impl<A: Autonomous + ?Sized> OdeSystem for Variational<'_, A> {
    /// The Jacobian ∂F/∂x (n × n) at the current state.
    type Workspace = DMatrix<f64>;
    type Error = crate::Error;
    fn dim(&self) -> usize {
        let n = self.sys.dim();
        n + n * n
    }
    fn workspace(&self) -> DMatrix<f64> {
        let n = self.sys.dim();
        DMatrix::zeros(n, n)
    }
    fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64], jac: &mut DMatrix<f64>) -> Result<()> {
        let n = self.sys.dim();
        self.sys.rhs(&y[..n], &mut dy[..n]);
        self.sys.jacobian(&y[..n], jac);
        for c in 0..n {
            for r in 0..n {
                let mut s = 0.0;
                for k in 0..n {
                    s += jac[(r, k)] * y[n + c * n + k];
                }
                dy[n + c * n + r] = s;
            }
        }
        Ok(())
    }
}

/// φ_t(x) (and Φ(t) if `variational`), integrating from 0 to `t > 0`.
pub(crate) fn flow_for<A: Autonomous + ?Sized>(
    sys: &A,
    x: &[f64],
    t: f64,
    variational: bool,
    opts: &SolverOptions,
) -> Result<(Vec<f64>, Option<DMatrix<f64>>)> {
    let n = sys.dim();
    if variational {
        let v = Variational::new(sys);
        let y0 = v.initial(x);
        let y = run_to_end(&v, &y0, t, opts)?;
        Ok((
            y[..n].to_vec(),
            Some(DMatrix::from_column_slice(n, n, &y[n..])),
        ))
    } else {
        Ok((run_to_end(&AsOde(sys), x, t, opts)?, None))
    }
}

fn run_to_end<S: OdeSystem<Error = crate::Error>>(
    sys: &S,
    y0: &[f64],
    t: f64,
    opts: &SolverOptions,
) -> Result<Vec<f64>> {
    let mut s = Dopri5::new(sys, NoEvents, 0.0, y0, t, opts)?;
    while s.step()? != StepOutcome::ReachedEnd {}
    Ok(s.x().to_vec())
}

/// Drive `stepper` until a terminal event (`Some((index, t))`) or its end time (`None`).
pub(crate) fn step_to_event<St: Stepper + ?Sized>(
    stepper: &mut St,
) -> std::result::Result<Option<(usize, f64)>, St::Error> {
    loop {
        match stepper.step()? {
            StepOutcome::Step => {}
            StepOutcome::Event { index, t } => return Ok(Some((index, t))),
            StepOutcome::ReachedEnd => return Ok(None),
        }
    }
}

/// Event functions evaluated on the first `n` components of an (augmented) state.
pub(crate) struct OnState<E> {
    pub(crate) events: E,
    pub(crate) n: usize,
}

impl<E: EventFunctions> EventFunctions for OnState<E> {
    fn count(&self) -> usize {
        self.events.count()
    }
    fn eval(&self, t: f64, x: &[f64], g: &mut [f64]) {
        self.events.eval(t, &x[..self.n], g);
    }
    fn direction(&self, i: usize) -> phs_core::ode::Direction {
        self.events.direction(i)
    }
    fn terminal(&self, i: usize) -> bool {
        self.events.terminal(i)
    }
}
