//! Simulation of a port-Hamiltonian system under given inputs with an energy ledger
//! ([`simulate_ledger`], [`EnergyLedger`]).

use nalgebra::DVector;

use crate::ode::{
    DiscreteGradient, DiscreteGradientOptions, Method, NoEvents, OdeSystem, Record, SolverOptions,
    solve,
};
use crate::{Error, PortHamiltonian, Result};

/// Default step budget of [`LedgerMethod::DiscreteGradient`] ([`LedgerBudget::max_steps`]):
/// `⌈(t_end − t0)/h⌉` above this is [`Error::TooManySteps`] before any step is taken (the
/// adaptive methods use [`SolverOptions::max_steps`]). 10⁶ steps of a two-state oscillator
/// take about 6 s on one core (the budget was 10⁷: about a minute).
pub const LEDGER_MAX_STEPS: usize = 1_000_000;

/// Default bound on the rows a discrete-gradient ledger keeps ([`LedgerBudget::max_rows`]):
/// 10⁵ rows of a two-state system are about 15 MB (every one of 10⁷ steps kept was 1.5 GB).
pub const LEDGER_MAX_ROWS: usize = 100_000;

/// Work and memory bounds of [`simulate_ledger_with_budget`] for
/// [`LedgerMethod::DiscreteGradient`] (the adaptive methods are bounded by their
/// [`SolverOptions`]: `max_steps` and the record times).
///
/// # Examples
/// ```
/// use phs_core::{LEDGER_MAX_ROWS, LEDGER_MAX_STEPS, LedgerBudget};
/// let b = LedgerBudget::default();
/// assert_eq!((b.max_steps, b.max_rows), (LEDGER_MAX_STEPS, LEDGER_MAX_ROWS));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LedgerBudget {
    /// Largest number of steps `⌈(t_end − t0)/h⌉`, checked before the first step
    /// ([`Error::TooManySteps`] beyond it); default [`LEDGER_MAX_STEPS`].
    pub max_steps: usize,
    /// Largest number of rows after the initial one; default [`LEDGER_MAX_ROWS`]. A run of
    /// `steps ≤ max_rows` keeps every step; a longer one keeps every `k`-th step,
    /// `k = ⌈steps / max_rows⌉`, and the last (the energy integrals are accumulated over every
    /// step either way, so each kept row is exact).
    pub max_rows: usize,
}

impl Default for LedgerBudget {
    fn default() -> Self {
        Self {
            max_steps: LEDGER_MAX_STEPS,
            max_rows: LEDGER_MAX_ROWS,
        }
    }
}

impl LedgerBudget {
    /// Check the fields.
    ///
    /// # Errors
    /// [`Error::NonPositive`] for a zero `max_steps` or `max_rows`.
    pub fn validate(&self) -> Result<()> {
        for (name, v) in [("max_steps", self.max_steps), ("max_rows", self.max_rows)] {
            if v == 0 {
                return Err(Error::NonPositive { name, value: 0.0 });
            }
        }
        Ok(())
    }
}

/// A port-Hamiltonian system driven by an input signal `u(t)`, as an [`OdeSystem`] on `x`:
/// `ẋ = (J(x) − R(x))∇H(x) + g(x) u(t)`.
///
/// # Examples
/// ```
/// use nalgebra::{DMatrix, DVector};
/// use phs_core::{Dissipation, DrivenPhs, LinearPhs, SkewSymmetric};
/// use phs_core::ode::OdeSystem;
/// let sys = LinearPhs::new(DMatrix::identity(1, 1), SkewSymmetric::zeros(1),
///                          Dissipation::zeros(1), DMatrix::identity(1, 1)).unwrap();
/// let driven = DrivenPhs::new(sys, |t: f64| DVector::from_vec(vec![2.0 * t]));
/// let mut dx = [0.0];
/// driven.rhs(1.5, &[0.0], &mut dx, &mut ())?;
/// assert_eq!(dx[0], 3.0);
/// # Ok::<(), phs_core::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct DrivenPhs<P, U> {
    sys: P,
    input: U,
}

impl<P: PortHamiltonian, U: Fn(f64) -> DVector<f64>> DrivenPhs<P, U> {
    /// Drive `sys` with `input(t)` (length `sys.input_dim()`).
    pub fn new(sys: P, input: U) -> Self {
        Self { sys, input }
    }

    /// The system.
    pub fn system(&self) -> &P {
        &self.sys
    }

    /// The input at time `t` (s).
    pub fn input(&self, t: f64) -> DVector<f64> {
        (self.input)(t)
    }
}

impl<P: PortHamiltonian, U: Fn(f64) -> DVector<f64>> DrivenPhs<P, U> {
    /// The input at `t`, checked against the input dimension.
    fn checked_input(&self, t: f64) -> Result<DVector<f64>> {
        let u = (self.input)(t);
        crate::ode::check_len("input u(t)", u.len(), self.sys.input_dim())?;
        Ok(u)
    }
}

impl<P: PortHamiltonian, U: Fn(f64) -> DVector<f64>> OdeSystem for DrivenPhs<P, U> {
    type Workspace = ();
    type Error = Error;
    fn dim(&self) -> usize {
        self.sys.state_dim()
    }
    fn workspace(&self) {}
    /// # Errors
    /// [`Error::DimensionMismatch`] if `input(t)` does not have `input_dim()` entries.
    fn rhs(&self, t: f64, x: &[f64], dxdt: &mut [f64], _ws: &mut ()) -> Result<()> {
        let x = DVector::from_column_slice(x);
        let f = self.sys.dynamics(&x, &self.checked_input(t)?);
        dxdt.copy_from_slice(f.as_slice());
        Ok(())
    }
}

/// The augmented system `(x, e_1..e_m, d)` with the ledger integrals as quadrature states.
struct LedgerOde<'a, P, U> {
    driven: &'a DrivenPhs<P, U>,
}

impl<P: PortHamiltonian, U: Fn(f64) -> DVector<f64>> OdeSystem for LedgerOde<'_, P, U> {
    type Workspace = ();
    type Error = Error;
    fn dim(&self) -> usize {
        let s = &self.driven.sys;
        s.state_dim() + s.input_dim() + 1
    }
    fn workspace(&self) {}
    fn rhs(&self, t: f64, z: &[f64], dzdt: &mut [f64], _ws: &mut ()) -> Result<()> {
        let s = &self.driven.sys;
        let (n, m) = (s.state_dim(), s.input_dim());
        let x = DVector::from_column_slice(&z[..n]);
        let u = self.driven.checked_input(t)?;
        let grad = s.gradient(&x);
        let jr = s.structure(&x).into_inner() - s.dissipation(&x).as_matrix();
        let g = s.input_map(&x);
        let f = &jr * &grad + &g * &u;
        dzdt[..n].copy_from_slice(f.as_slice());
        let y = g.transpose() * &grad;
        for i in 0..m {
            dzdt[n + i] = y[i] * u[i];
        }
        dzdt[n + m] = grad.dot(&(s.dissipation(&x).as_matrix() * &grad));
        Ok(())
    }
}

/// How [`simulate_ledger`] integrates.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum LedgerMethod {
    /// An adaptive method of [`solve`] on the augmented ODE; records as `options.record` says.
    Adaptive {
        /// [`Method::Dopri5`] or [`Method::Radau5`].
        method: Method,
        /// Tolerances (they apply to the energy integrals too), record times, step limits.
        options: SolverOptions,
    },
    /// The fixed-step [`DiscreteGradient`] method with step `h` (s); the input is sampled at
    /// the midpoint of each step; every step is recorded, up to [`LedgerBudget::max_rows`]
    /// rows (beyond, every `k`-th step). `t_end − t0` should be a multiple of `h`: the last
    /// step is shortened to end at `t_end`.
    DiscreteGradient {
        /// Step size (s).
        h: f64,
    },
}

/// One row of an [`EnergyLedger`] (J, at time `t` in s).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LedgerRow {
    /// Time (s).
    pub t: f64,
    /// State at `t`.
    pub x: Vec<f64>,
    /// Stored energy `H(x(t))` (J).
    pub stored: f64,
    /// Energy supplied per port since `t0`, `∫ y_i u_i dt` (J).
    pub supplied_per_port: Vec<f64>,
    /// Total energy supplied since `t0` (J).
    pub supplied: f64,
    /// Energy dissipated since `t0`, `∫ ∇HᵀR∇H dt ≥ 0` (J).
    pub dissipated: f64,
    /// `H(t) − H(t0) − supplied + dissipated` (J).
    pub residual: f64,
}

/// The energy ledger of a simulation: rows in time order, the first at `t0`.
///
/// Over the simulation the ledger reports, at each recorded time t (s), in J:
///
/// ```text
/// stored      H(x(t))
/// supplied_i  ∫_{t0}^{t} y_i u_i dt          (per port; y = gᵀ∇H, positive into the system)
/// supplied    Σ_i supplied_i
/// dissipated  ∫_{t0}^{t} ∇Hᵀ R ∇H dt  ≥ 0
/// residual    H(x(t)) − H(x(t0)) − supplied + dissipated
/// ```
///
/// The residual is the integrated power balance (3.6) and must vanish:
///
/// * with an adaptive solver ([`LedgerMethod::Adaptive`]) the integrals are extra quadrature
///   states of the augmented ODE `(ẋ, ė_i, ḋ) = (f(x, u), y_i u_i, ∇HᵀR∇H)` under the same error
///   control as the state, so the residual closes to the solver tolerance
///   (≈ rtol × the energy scale);
/// * with the [`DiscreteGradient`] method ([`LedgerMethod::DiscreteGradient`]) the integrals
///   are the exact discrete ones `h ȳ_i ū_i` and `h ∇̄HᵀR∇̄H` of each step (input sampled at the
///   step midpoint), so the residual is at round-off; the trajectory itself is then of order 2.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct EnergyLedger {
    /// Stored energy at `t0` (J).
    pub initial: f64,
    /// The recorded rows.
    pub rows: Vec<LedgerRow>,
}

impl EnergyLedger {
    /// Largest `|residual|` over all rows (J).
    pub fn max_abs_residual(&self) -> f64 {
        self.rows.iter().fold(0.0, |a, r| a.max(r.residual.abs()))
    }

    /// The last row.
    ///
    /// # Panics
    /// If `rows` is empty; never for a ledger from [`simulate_ledger`] (it has the initial row,
    /// or with [`Record::Times`] at least the first record time).
    pub fn last(&self) -> &LedgerRow {
        self.rows
            .last()
            .expect("a ledger has at least its initial row")
    }

    /// Append a row; a non-finite energy (a Hamiltonian or an energy integral that overflows)
    /// is [`Error::NonFiniteState`] rather than a NaN residual in the ledger.
    fn push(
        &mut self,
        t: f64,
        x: Vec<f64>,
        stored: f64,
        per_port: Vec<f64>,
        dissipated: f64,
    ) -> Result<()> {
        let supplied: f64 = per_port.iter().sum();
        let residual = stored - self.initial - supplied + dissipated;
        if !residual.is_finite() {
            let energies = [stored, supplied, dissipated];
            return Err(Error::NonFiniteState {
                what: "ledger energy (stored, supplied, dissipated)",
                index: energies.iter().position(|e| !e.is_finite()).unwrap_or(0),
                t,
            });
        }
        self.rows.push(LedgerRow {
            t,
            x,
            stored,
            supplied,
            supplied_per_port: per_port,
            dissipated,
            residual,
        });
        Ok(())
    }
}

/// Integrate `sys` from `(t0, x0)` to `t_end` (s) under `input(t)` and keep the energy ledger
/// (see [`EnergyLedger`] for the quantities and how the residual closes), within the default
/// [`LedgerBudget`] (see [`simulate_ledger_with_budget`]).
///
/// # Errors
/// [`Error::DimensionMismatch`] if `x0` or `input(t0)` has the wrong length, or for an empty
/// [`Record::Times`] list (the ledger would have no row);
/// [`Error::NonFinite`] for non-finite start values, a span `t_end − t0` that overflows or a
/// non-finite `H(x0)`; [`Error::NonPositive`] for `t_end ≤ t0` or a bad `h`;
/// [`Error::TooManySteps`] if the discrete-gradient method would need more than
/// [`LEDGER_MAX_STEPS`] steps; [`Error::NonFiniteState`] if an energy of a ledger row is not
/// finite; any error of the solver.
///
/// Bounded: the discrete-gradient method by [`LEDGER_MAX_STEPS`] steps of at most
/// `max_newton` Newton iterations each and [`LEDGER_MAX_ROWS`] rows; the adaptive methods by
/// their options' `max_steps`.
///
/// # Examples
/// A capacitor–resistor `H = x²/(2C)`, `R = r`: from `x0` without input the dissipated energy
/// is `H0 (1 − e^(−2rt/C))` and the ledger closes.
/// ```
/// use nalgebra::{DMatrix, DVector};
/// use phs_core::{Dissipation, LedgerMethod, LinearPhs, SkewSymmetric, simulate_ledger};
/// use phs_core::ode::{Method, SolverOptions};
/// let (c, r) = (2.0_f64, 0.5);
/// let sys = LinearPhs::new(DMatrix::from_element(1, 1, 1.0 / c), SkewSymmetric::zeros(1),
///     Dissipation::new(DMatrix::from_element(1, 1, r)).unwrap(), DMatrix::identity(1, 1)).unwrap();
/// let method = LedgerMethod::Adaptive { method: Method::Dopri5, options: SolverOptions::new(1e-10, 1e-12)? };
/// let ledger = simulate_ledger(&sys, |_t: f64| DVector::zeros(1), 0.0, &DVector::from_vec(vec![3.0]), 4.0, &method)?;
/// let h0 = 9.0 / (2.0 * c);
/// approx::assert_relative_eq!(ledger.last().dissipated, h0 * (1.0 - (-2.0 * r * 4.0 / c).exp()), max_relative = 1e-8);
/// assert!(ledger.max_abs_residual() < 1e-8);
/// # Ok::<(), phs_core::Error>(())
/// ```
pub fn simulate_ledger<P, U>(
    sys: P,
    input: U,
    t0: f64,
    x0: &DVector<f64>,
    t_end: f64,
    method: &LedgerMethod,
) -> Result<EnergyLedger>
where
    P: PortHamiltonian,
    U: Fn(f64) -> DVector<f64>,
{
    simulate_ledger_with_budget(sys, input, t0, x0, t_end, method, &LedgerBudget::default())
}

/// [`simulate_ledger`] with an explicit [`LedgerBudget`] for the discrete-gradient method.
///
/// # Errors
/// As [`simulate_ledger`], with `budget.max_steps` for [`LEDGER_MAX_STEPS`];
/// [`Error::NonPositive`] for a zero budget field.
///
/// # Examples
/// A million-step run is refused at once with a budget of 1000 steps; a 100-step run kept in
/// 10 rows (every 10th step) ends with the same last row as the full ledger.
/// ```
/// use nalgebra::{DMatrix, DVector};
/// use phs_core::{Dissipation, Error, LedgerBudget, LedgerMethod, LinearPhs, SkewSymmetric,
///     simulate_ledger, simulate_ledger_with_budget};
/// let sys = LinearPhs::new(DMatrix::identity(2, 2),
///     SkewSymmetric::new(DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, 0.0]))?,
///     Dissipation::zeros(2), DMatrix::zeros(2, 0))?;
/// let (x0, u) = (DVector::from_vec(vec![1.0, 0.0]), |_t: f64| DVector::zeros(0));
/// let small = LedgerBudget { max_steps: 1000, max_rows: 10 };
/// let huge = LedgerMethod::DiscreteGradient { h: 1e-6 };
/// let e = simulate_ledger_with_budget(&sys, u, 0.0, &x0, 1.0, &huge, &small).unwrap_err();
/// assert!(matches!(e, Error::TooManySteps { max_steps: 1000, .. }));
/// let dg = LedgerMethod::DiscreteGradient { h: 0.01 };
/// let kept = simulate_ledger_with_budget(&sys, u, 0.0, &x0, 1.0, &dg, &small)?;
/// let full = simulate_ledger(&sys, u, 0.0, &x0, 1.0, &dg)?;
/// assert_eq!((kept.rows.len(), full.rows.len()), (11, 101));
/// assert_eq!(kept.last(), full.last());
/// # Ok::<(), phs_core::Error>(())
/// ```
pub fn simulate_ledger_with_budget<P, U>(
    sys: P,
    input: U,
    t0: f64,
    x0: &DVector<f64>,
    t_end: f64,
    method: &LedgerMethod,
    budget: &LedgerBudget,
) -> Result<EnergyLedger>
where
    P: PortHamiltonian,
    U: Fn(f64) -> DVector<f64>,
{
    budget.validate()?;
    let (n, m) = (sys.state_dim(), sys.input_dim());
    crate::ensure_finite("t0", t0)?;
    crate::ensure_finite("t_end", t_end)?;
    if x0.len() != n {
        return Err(Error::DimensionMismatch {
            name: "x0",
            expected: n,
            got: x0.len(),
        });
    }
    for &v in x0.iter() {
        crate::ensure_finite("x0", v)?;
    }
    if t_end <= t0 {
        return Err(Error::NonPositive {
            name: "t_end - t0",
            value: t_end - t0,
        });
    }
    crate::ensure_finite("t_end - t0", t_end - t0)?;
    let u0 = input(t0);
    if u0.len() != m {
        return Err(Error::DimensionMismatch {
            name: "u(t0)",
            expected: m,
            got: u0.len(),
        });
    }
    let initial = crate::ensure_finite("H(x0)", sys.hamiltonian(x0))?;
    let mut ledger = EnergyLedger {
        initial,
        rows: Vec::new(),
    };
    match method {
        LedgerMethod::Adaptive { method, options } => {
            if matches!(&options.record, Record::Times(ts) if ts.is_empty()) {
                // No row would be recorded, and a ledger always has at least one.
                return Err(Error::DimensionMismatch {
                    name: "record times (at least one)",
                    expected: 1,
                    got: 0,
                });
            }
            let driven = DrivenPhs::new(sys, input);
            let aug = LedgerOde { driven: &driven };
            let mut z0 = vec![0.0; n + m + 1];
            z0[..n].copy_from_slice(x0.as_slice());
            let sol = solve(*method, &aug, t0, &z0, t_end, &NoEvents, options)?;
            for (t, z) in sol.iter() {
                let x = DVector::from_column_slice(&z[..n]);
                let stored = driven.sys.hamiltonian(&x);
                ledger.push(t, z[..n].to_vec(), stored, z[n..n + m].to_vec(), z[n + m])?;
            }
        }
        LedgerMethod::DiscreteGradient { h } => {
            let opts = DiscreteGradientOptions::new(*h)?;
            ledger.push(t0, x0.as_slice().to_vec(), initial, vec![0.0; m], 0.0)?;
            let mut dg = DiscreteGradient::new(&sys, t0, x0, opts)?;
            let mut per_port = vec![0.0; m];
            let mut dissipated = 0.0;
            let span = t_end - t0;
            let steps_f = ((span / h) * (1.0 - 1e-12)).ceil().max(1.0);
            // Checked before the loop: `as usize` saturates, so a tiny `h` would otherwise
            // mean an (effectively) endless loop of Newton solves.
            if steps_f > budget.max_steps as f64 {
                return Err(Error::TooManySteps {
                    max_steps: budget.max_steps,
                    t: t0,
                });
            }
            let steps = steps_f as usize;
            // keep every `stride`-th row (and the last): at most `max_rows` rows after t0
            let stride = steps.div_ceil(budget.max_rows);
            ledger
                .rows
                .reserve((steps / stride + 2).min(LEDGER_MAX_ROWS + 2));
            for k in 0..steps {
                let t_k = t0 + k as f64 * h;
                let h_k = if k + 1 == steps { t_end - t_k } else { *h };
                if h_k != *h {
                    dg.set_step(h_k)?; // shortened last step
                }
                let s = dg.step(&input(t_k + 0.5 * h_k))?;
                for i in 0..m {
                    per_port[i] += s.supplied_per_port[i];
                }
                dissipated += s.dissipated;
                if (k + 1) % stride != 0 && k + 1 != steps {
                    continue;
                }
                let t_row = if k + 1 == steps {
                    t_end
                } else {
                    t0 + (k + 1) as f64 * h
                };
                ledger.push(
                    t_row,
                    dg.x().as_slice().to_vec(),
                    sys.hamiltonian(dg.x()),
                    per_port.clone(),
                    dissipated,
                )?;
            }
        }
    }
    Ok(ledger)
}
