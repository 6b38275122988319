//! Limit cycles of autonomous systems: period, amplitude, trajectory and Floquet multipliers.
//!
//! A periodic orbit through x₀ with period T solves
//!
//! ```text
//! r(x₀, T) = φ_T(x₀) − x₀ = 0,        s(x₀) = nᵀ x₀ − c = 0   (phase condition: x₀ on a section)
//! ```
//!
//! solved by Newton's method with the monodromy matrix M = Φ(T) from the variational equations
//!
//! ```text
//! Φ̇ = ∂F/∂x (x(t)) Φ,   Φ(0) = I,          [ M − I   F(φ_T(x₀)) ] [δx]   [−r]
//!                                            [ nᵀ       0         ] [δT] = [−s]
//! ```
//!
//! The Floquet multipliers are the eigenvalues of M; one of them is 1 (the flow direction), the
//! others decide orbital stability (all other |λ| < 1 ⇒ asymptotically stable cycle).
//! Reference: Y. A. Kuznetsov, *Elements of Applied Bifurcation Theory*, 3rd ed., §1.5 and §10.3.

use nalgebra::{Complex, DMatrix, DVector};
use phs_core::ode::{Direction, Dopri5, EventFn, Record, SolverOptions, solve};

use crate::error::{Error, Result, ensure_finite, ensure_positive};
use crate::flow::{AsOde, Autonomous, flow_for, step_to_event};

/// A hyperplane section `nᵀ x = c` crossed in a given direction (of `nᵀ x − c`).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Section {
    /// Normal n.
    pub normal: DVector<f64>,
    /// Offset c (state units).
    pub offset: f64,
    /// Crossing direction of `nᵀ x − c`.
    pub direction: Direction,
}

impl Section {
    /// Section `x_i = c` crossed in `direction`.
    ///
    /// # Panics
    /// If `i ≥ dim`.
    #[track_caller]
    pub fn coordinate(dim: usize, i: usize, c: f64, direction: Direction) -> Self {
        assert!(i < dim, "section coordinate out of range");
        let mut normal = DVector::zeros(dim);
        normal[i] = 1.0;
        Self {
            normal,
            offset: c,
            direction,
        }
    }

    /// `nᵀ x − c`.
    pub fn value(&self, x: &[f64]) -> f64 {
        self.normal.iter().zip(x).map(|(a, b)| a * b).sum::<f64>() - self.offset
    }
}

/// Largest [`CycleOptions::samples`]: 10⁶ (`usize::MAX` samples aborted the allocation).
pub const MAX_CYCLE_SAMPLES: usize = 1_000_000;

/// Options of [`find_limit_cycle`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct CycleOptions {
    /// Integrator options (default rtol = 1e-12, atol = 1e-12: the orbit is wanted to ≈ 1e-10).
    pub solver: SolverOptions,
    /// Section crossings integrated before Newton starts (transient decay), default 20.
    pub transient_crossings: usize,
    /// Longest time allowed between two section crossings, default 1000 (time units).
    pub max_return_time: f64,
    /// Newton stops when ‖φ_T(x₀) − x₀‖∞ ≤ this, default 1e-11.
    pub newton_tol: f64,
    /// Newton iteration budget, default 30.
    pub max_newton: usize,
    /// Number of trajectory samples stored for plotting, default 400 (at most
    /// [`MAX_CYCLE_SAMPLES`]; 0 and 1 are raised to 2).
    pub samples: usize,
}

impl Default for CycleOptions {
    fn default() -> Self {
        Self {
            solver: SolverOptions::new(1e-12, 1e-12)
                .expect("valid tolerances")
                .with_max_steps(10_000_000)
                .expect("positive step budget"),
            transient_crossings: 20,
            max_return_time: 1e3,
            newton_tol: 1e-11,
            max_newton: 30,
            samples: 400,
        }
    }
}

/// A located periodic orbit.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LimitCycle {
    /// Period T (time units of the system).
    pub period: f64,
    /// The point of the orbit on the section.
    pub x0: DVector<f64>,
    /// Monodromy matrix Φ(T) from the variational equations.
    pub monodromy: DMatrix<f64>,
    /// Floquet multipliers (eigenvalues of Φ(T)), sorted by decreasing modulus.
    pub multipliers: Vec<Complex<f64>>,
    /// Newton residual ‖φ_T(x₀) − x₀‖∞ at convergence.
    pub residual: f64,
    /// `samples` points `(t, x(t))` over one period, t ∈ [0, T].
    pub trajectory: Vec<(f64, Vec<f64>)>,
}

impl LimitCycle {
    /// The nontrivial multipliers: all but the one closest to 1.
    pub fn nontrivial_multipliers(&self) -> Vec<Complex<f64>> {
        let mut m = self.multipliers.clone();
        let one = Complex::new(1.0, 0.0);
        if let Some((i, _)) = m
            .iter()
            .enumerate()
            .min_by(|a, b| (a.1 - one).norm().total_cmp(&(b.1 - one).norm()))
        {
            m.remove(i);
        }
        m
    }

    /// True if every nontrivial multiplier has modulus < 1.
    pub fn is_stable(&self) -> bool {
        self.nontrivial_multipliers().iter().all(|z| z.norm() < 1.0)
    }
}

/// Integrates from `x` to the next crossing of `section`; returns (time, point).
pub(crate) fn next_crossing<A: Autonomous + ?Sized>(
    sys: &A,
    x: &[f64],
    section: &Section,
    t_max: f64,
    opts: &SolverOptions,
) -> Result<(f64, Vec<f64>)> {
    let ev = EventFn::new(section.direction, |_t: f64, y: &[f64]| section.value(y));
    let mut s = Dopri5::new(AsOde(sys), ev, 0.0, x, t_max, opts)?;
    use phs_core::ode::Stepper;
    match step_to_event(&mut s)? {
        Some((_, t)) => Ok((t, s.x().to_vec())),
        None => Err(Error::TrajectoryFailed {
            mode: crate::FailureMode::Timeout,
            t: t_max,
        }),
    }
}

/// Finds the limit cycle reached from `x_guess`, its period and Floquet multipliers.
///
/// The transient is integrated over `transient_crossings` returns to the section, then the
/// periodic-orbit Newton iteration converges quadratically (exact monodromy M = Φ(T) from the
/// variational equations `Φ̇ = ∂F/∂x Φ`, `Φ(0) = I`):
///
/// ```text
/// [ M − I   F(φ_T(x₀)) ] [δx]   [−(φ_T(x₀) − x₀)]
/// [ nᵀ       0         ] [δT] = [−(nᵀx₀ − c)    ]
/// ```
///
/// The Floquet multipliers are the eigenvalues of M (one equals 1, the flow direction).
///
/// Bounded: `transient_crossings + 2` section returns of at most `max_return_time` each, at
/// most `max_newton` Newton steps, each integration within the solver's step budget.
///
/// # Errors
/// [`Error::NonPositive`] for bad options; [`Error::InvalidCount`] for more than
/// [`MAX_CYCLE_SAMPLES`] samples; [`Error::NonFinite`] for a non-finite section (normal or
/// offset); [`Error::TrajectoryFailed`] if the section is not crossed within
/// `max_return_time`; [`Error::NoConvergence`] / [`Error::Singular`] if Newton fails (also
/// for a NaN residual or a monodromy matrix whose eigenvalues do not converge);
/// [`Error::Phs`] for integrator failures (a non-finite guess, a diverging trajectory);
/// [`Error::InvalidCount`] if `x_guess` or the section normal does not have `sys.dim()`
/// entries.
///
/// # Examples
/// Van der Pol at μ = 1 (period and amplitude of the cycle are known to many digits):
/// ```
/// use gait_limit_cycle::{CycleOptions, Direction, Section, VanDerPol, find_limit_cycle};
/// let vdp = VanDerPol::new(1.0, 1.0)?;
/// // section ẋ = 0 crossed downward: the maximum of x
/// let sec = Section::coordinate(2, 1, 0.0, Direction::Falling);
/// let c = find_limit_cycle(&vdp, &[0.1, 0.0], &sec, &CycleOptions::default())?;
/// approx::assert_abs_diff_eq!(c.period, 6.663286859323130, epsilon = 1e-8);
/// approx::assert_abs_diff_eq!(c.x0[0], 2.008619860874843, epsilon = 1e-8);
/// assert!(c.is_stable());
/// # Ok::<(), gait_limit_cycle::Error>(())
/// ```
pub fn find_limit_cycle<A: Autonomous + ?Sized>(
    sys: &A,
    x_guess: &[f64],
    section: &Section,
    opts: &CycleOptions,
) -> Result<LimitCycle> {
    let n = sys.dim();
    crate::error::ensure_len("x_guess (length)", x_guess.len(), n)?;
    crate::error::ensure_len("section normal (length)", section.normal.len(), n)?;
    ensure_positive("max_return_time", opts.max_return_time)?;
    ensure_positive("newton_tol", opts.newton_tol)?;
    if opts.samples > MAX_CYCLE_SAMPLES {
        return Err(Error::InvalidCount {
            name: "cycle samples",
            count: opts.samples,
            min: 2,
            max: MAX_CYCLE_SAMPLES,
        });
    }
    ensure_finite("section offset", section.offset)?;
    for &v in section.normal.iter() {
        ensure_finite("section normal", v)?;
    }
    let tmax = opts.max_return_time;
    let (_, mut x) = next_crossing(sys, x_guess, section, tmax, &opts.solver)?;
    for _ in 0..opts.transient_crossings {
        x = next_crossing(sys, &x, section, tmax, &opts.solver)?.1;
    }
    let (mut period, _) = next_crossing(sys, &x, section, tmax, &opts.solver)?;
    let mut residual;
    let mut monodromy;
    let mut it = 0;
    loop {
        let (xe, phi) = flow_for(sys, &x, period, true, &opts.solver)?;
        let phi = phi.expect("variational requested");
        let r: Vec<f64> = xe.iter().zip(&x).map(|(a, b)| a - b).collect();
        residual = crate::poincare::inf_norm_diff(&xe, &x);
        monodromy = phi;
        if residual <= opts.newton_tol {
            break;
        }
        if it == opts.max_newton {
            return Err(Error::NoConvergence {
                what: "periodic-orbit Newton",
                iterations: it,
                residual,
            });
        }
        it += 1;
        let mut fe = vec![0.0; n];
        sys.rhs(&xe, &mut fe);
        let mut a = DMatrix::zeros(n + 1, n + 1);
        let mut b = DVector::zeros(n + 1);
        for i in 0..n {
            for j in 0..n {
                a[(i, j)] = monodromy[(i, j)] - if i == j { 1.0 } else { 0.0 };
            }
            a[(i, n)] = fe[i];
            a[(n, i)] = section.normal[i];
            b[i] = -r[i];
        }
        b[n] = -section.value(&x);
        let d = a.lu().solve(&b).ok_or(Error::Singular {
            context: "periodic-orbit Newton",
        })?;
        for i in 0..n {
            x[i] += d[i];
        }
        period += d[n];
        ensure_positive("period", period)?;
    }
    let samples = opts.samples.max(2);
    let times: Vec<f64> = (0..samples)
        .map(|k| (period * k as f64 / (samples - 1) as f64).min(period))
        .collect();
    let rec = opts.solver.clone().with_record(Record::Times(times));
    let sol = solve(
        phs_core::ode::Method::Dopri5,
        &AsOde(sys),
        0.0,
        &x,
        period,
        &phs_core::ode::NoEvents,
        &rec,
    )?;
    let trajectory = sol.iter().map(|(t, s)| (t, s.to_vec())).collect();
    let mut multipliers: Vec<Complex<f64>> = crate::flow::eigenvalues(&monodromy)?;
    multipliers.sort_by(|a, b| b.norm().total_cmp(&a.norm()).then(b.im.total_cmp(&a.im)));
    Ok(LimitCycle {
        period,
        x0: DVector::from_vec(x),
        monodromy,
        multipliers,
        residual,
        trajectory,
    })
}

/// Extremes `(min, max)` of component `i` along the cycle, located as zeros of `F_i(x)`
/// (non-terminal events on the dense output, so they are accurate to the integrator tolerance,
/// not to the sampling).
///
/// # Errors
/// [`Error::Phs`] for integrator failures; [`Error::InvalidCount`] if `i ≥ sys.dim()`
/// (`count = i`, `max = dim − 1`) or the cycle's start state does not have `sys.dim()`
/// entries.
pub fn cycle_extremes<A: Autonomous + ?Sized>(
    sys: &A,
    cycle: &LimitCycle,
    i: usize,
    opts: &SolverOptions,
) -> Result<(f64, f64)> {
    let n = sys.dim();
    if i >= n {
        return Err(Error::InvalidCount {
            name: "component index",
            count: i,
            min: 0,
            max: n.saturating_sub(1),
        });
    }
    crate::error::ensure_len("cycle start state (length)", cycle.x0.len(), n)?;
    let ev = EventFn::new(Direction::Either, |_t: f64, y: &[f64]| {
        let mut f = vec![0.0; n];
        sys.rhs(y, &mut f);
        f[i]
    })
    .non_terminal();
    let rec = opts.clone().with_record(Record::Nothing);
    let sol = solve(
        phs_core::ode::Method::Dopri5,
        &AsOde(sys),
        0.0,
        cycle.x0.as_slice(),
        cycle.period,
        &ev,
        &rec,
    )?;
    let mut lo = cycle.x0[i];
    let mut hi = cycle.x0[i];
    for hit in &sol.events {
        lo = lo.min(hit.x[i]);
        hi = hi.max(hit.x[i]);
    }
    Ok((lo, hi))
}
