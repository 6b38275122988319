//! The midpoint discrete gradient of Gonzalez (1996) and the energy-consistent fixed-step
//! method for port-Hamiltonian systems built on it.

use nalgebra::{DMatrix, DVector};

use crate::{Error, PortHamiltonian, Result};

/// Relative state increment below which the Gonzalez correction of [`discrete_gradient`] is
/// blended out: `δ = DG_BLEND_REL · max(1, ‖x‖∞, ‖x⁺‖∞)` with `DG_BLEND_REL = ε^(1/3) ≈ 6.1e-6`.
///
/// Below δ the dropped part of the correction is `(1 − w) (H(x⁺) − H(x) − ∇H(x̄)ᵀΔ)`, which is
/// `O(‖∇³H‖ |Δ|³) ≤ O(‖∇³H‖ ε scale³)`: round-off for an O(1)-scaled state, while the quotient
/// it replaces would amplify the round-off of `H(x⁺) − H(x)` by `1/|Δ|`.
pub const DG_BLEND_REL: f64 = 6.055_454_452_393_343e-6;

/// Default Newton iteration budget per discrete-gradient step.
pub const DG_MAX_NEWTON: usize = 50;

/// The C¹ blend `w(s)` of the Gonzalez correction, `s = |Δ|/δ`:
///
/// ```text
/// w(s) = 3 s² − 2 s³   (0 ≤ s ≤ 1),     w(s) = 1   (s ≥ 1)
/// w(0) = 0, w'(0) = 0, w(1) = 1, w'(1) = 0        (C¹ at both joints)
/// ```
///
/// # Examples
/// ```
/// use phs_core::ode::dg_blend;
/// assert_eq!(dg_blend(0.0), 0.0);
/// assert_eq!(dg_blend(0.5), 0.5);
/// assert_eq!(dg_blend(1.0), 1.0);
/// assert_eq!(dg_blend(3.0), 1.0);
/// ```
pub fn dg_blend(s: f64) -> f64 {
    if s >= 1.0 {
        1.0
    } else if s <= 0.0 {
        0.0
    } else {
        s * s * (3.0 - 2.0 * s)
    }
}

/// The midpoint discrete gradient of Gonzalez (1996, eq. 3.5), with a C¹ switch to the
/// midpoint gradient for tiny increments:
///
/// ```text
/// x̄ = (x + x⁺)/2,   Δ = x⁺ − x,   δ = DG_BLEND_REL · max(1, ‖x‖∞, ‖x⁺‖∞),   s = |Δ|/δ
/// ∇̄H(x, x⁺) = ∇H(x̄) + w(s) · (H(x⁺) − H(x) − ∇H(x̄)ᵀΔ) / |Δ|² · Δ        (w = dg_blend)
/// ```
///
/// For `s ≥ 1` it satisfies the discrete chain rule `∇̄Hᵀ Δ = H(x⁺) − H(x)` exactly (up to the
/// round-off of the arithmetic); it is symmetric in `(x, x⁺)` and a second-order
/// approximation of `∇H(x̄)`. For `s < 1` the chain rule holds up to
/// `(1 − w) (H(x⁺) − H(x) − ∇H(x̄)ᵀΔ) = O(‖∇³H‖ δ³)`, see [`DG_BLEND_REL`]; at `Δ = 0` it is
/// `∇H(x)`. The factor `w/|Δ|²` is evaluated as `(3 − 2s)/δ²` below the switch, so it never
/// overflows. `|·|` is the Euclidean norm: scale the state so that its components are O(1).
///
/// # Examples
/// ```
/// use nalgebra::{DMatrix, DVector};
/// use phs_core::{Dissipation, LinearPhs, PortHamiltonian, SkewSymmetric};
/// use phs_core::ode::discrete_gradient;
/// let sys = LinearPhs::new(DMatrix::identity(2, 2), SkewSymmetric::zeros(2),
///                          Dissipation::zeros(2), DMatrix::zeros(2, 0)).unwrap();
/// let (x, x1) = (DVector::from_vec(vec![1.0, 0.0]), DVector::from_vec(vec![0.6, 0.8]));
/// let g = discrete_gradient(&sys, &x, &x1);
/// let chain = g.dot(&(&x1 - &x)) - (sys.hamiltonian(&x1) - sys.hamiltonian(&x));
/// assert!(chain.abs() < 1e-15);
/// ```
///
/// # Panics
/// If `x` and `x_new` differ in length.
#[track_caller]
pub fn discrete_gradient<P: PortHamiltonian + ?Sized>(
    sys: &P,
    x: &DVector<f64>,
    x_new: &DVector<f64>,
) -> DVector<f64> {
    assert_eq!(x.len(), x_new.len(), "states of equal dimension");
    let mid = (x + x_new) * 0.5;
    let mut g = sys.gradient(&mid);
    let d = x_new - x;
    let d2 = d.norm_squared();
    if d2 == 0.0 {
        return g;
    }
    let scale = 1.0_f64.max(x.amax()).max(x_new.amax());
    let delta = DG_BLEND_REL * scale;
    let s = d2.sqrt() / delta;
    // w(s)/|Δ|², without dividing by a tiny |Δ|² below the switch.
    let factor = if s >= 1.0 {
        1.0 / d2
    } else {
        (3.0 - 2.0 * s) / (delta * delta)
    };
    let num = sys.hamiltonian(x_new) - sys.hamiltonian(x) - g.dot(&d);
    g.axpy(factor * num, &d, 1.0);
    g
}

/// Options of the [`DiscreteGradient`] method.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DiscreteGradientOptions {
    /// Fixed step size h (s), > 0.
    pub h: f64,
    /// Newton iteration budget per step (default [`DG_MAX_NEWTON`]).
    pub max_newton: usize,
}

impl DiscreteGradientOptions {
    /// Options with step `h` (s) and the default Newton budget.
    ///
    /// # Errors
    /// [`Error::NonFinite`] or [`Error::NonPositive`] for a bad `h`.
    pub fn new(h: f64) -> Result<Self> {
        let o = Self {
            h,
            max_newton: DG_MAX_NEWTON,
        };
        o.validate()?;
        Ok(o)
    }

    /// Check the (public) fields.
    ///
    /// # Errors
    /// As [`DiscreteGradientOptions::new`]; [`Error::NonPositive`] for `max_newton == 0`.
    pub fn validate(&self) -> Result<()> {
        crate::ensure_positive("h", self.h)?;
        if self.max_newton == 0 {
            return Err(Error::NonPositive {
                name: "max_newton",
                value: 0.0,
            });
        }
        Ok(())
    }
}

/// The discrete power balance of one [`DiscreteGradient`] step over `[t, t + h]` (J):
///
/// ```text
/// stored    = H(x⁺) − H(x)
/// supplied  = h ȳᵀū,  per port  h ȳ_i ū_i,   ȳ = g(x̄)ᵀ ∇̄H
/// dissipated = h ∇̄Hᵀ R(x̄) ∇̄H ≥ 0
/// residual  = stored − (supplied − dissipated)        (round-off)
/// ```
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DgStep {
    /// Start time of the step (s).
    pub t: f64,
    /// Step size (s).
    pub h: f64,
    /// Change of stored energy `H(x⁺) − H(x)` (J).
    pub stored: f64,
    /// Energy supplied through the ports, `h ȳᵀū` (J).
    pub supplied: f64,
    /// Energy supplied per port, `h ȳ_i ū_i` (J).
    pub supplied_per_port: DVector<f64>,
    /// Energy dissipated, `h ∇̄Hᵀ R ∇̄H` (J).
    pub dissipated: f64,
    /// Newton iterations used.
    pub newton_iterations: usize,
}

impl DgStep {
    /// `stored − (supplied − dissipated)` (J): zero up to round-off and the Newton residual.
    pub fn residual(&self) -> f64 {
        self.stored - (self.supplied - self.dissipated)
    }
}

/// Energy-consistent fixed-step method for a port-Hamiltonian system (Gonzalez 1996; the
/// "discrete gradient" method of McLachlan, Quispel & Robidoux 1999 for pH systems):
///
/// ```text
/// (x⁺ − x)/h = (J(x̄) − R(x̄)) ∇̄H(x, x⁺) + g(x̄) ū,     x̄ = (x + x⁺)/2
/// ```
///
/// with the input `ū` held over the step (the caller passes e.g. `u(t + h/2)`) and the
/// [`discrete_gradient`] `∇̄H`. By the discrete chain rule and `J = −Jᵀ` the discrete power
/// balance holds to round-off:
///
/// ```text
/// H(x⁺) − H(x) = h (−∇̄Hᵀ R ∇̄H + ȳᵀ ū),   ȳ = g(x̄)ᵀ ∇̄H
/// ```
///
/// The implicit equation is solved by Newton's method with a forward-difference Jacobian
/// (re-evaluated when the contraction is slower than 1/4), from the explicit Euler predictor,
/// until the correction is at round-off: `‖δ‖∞ ≤ 16 ε max(1, ‖x⁺‖∞)`, or it stagnates below
/// `1e-10 max(1, ‖x⁺‖∞)`. The method is of order 2 (it is the implicit midpoint rule for
/// quadratic H and constant J, R, g), symmetric, and unconditionally energy-stable (H cannot
/// grow without supply).
///
/// # Examples
/// A lossless pendulum `H = p²/2 + (1 − cos q)`: the energy stays at round-off over 1000 steps
/// of h = 0.1 s.
/// ```
/// use nalgebra::{DMatrix, DVector};
/// use phs_core::{Dissipation, PortHamiltonian, SkewSymmetric};
/// use phs_core::ode::{DiscreteGradient, DiscreteGradientOptions};
/// struct Pendulum;
/// impl PortHamiltonian for Pendulum {
///     fn state_dim(&self) -> usize { 2 }
///     fn input_dim(&self) -> usize { 0 }
///     fn hamiltonian(&self, x: &DVector<f64>) -> f64 { 0.5 * x[1] * x[1] + 1.0 - x[0].cos() }
///     fn gradient(&self, x: &DVector<f64>) -> DVector<f64> { DVector::from_vec(vec![x[0].sin(), x[1]]) }
///     fn structure(&self, _x: &DVector<f64>) -> SkewSymmetric {
///         SkewSymmetric::new_unchecked(DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, 0.0]))
///     }
///     fn dissipation(&self, _x: &DVector<f64>) -> Dissipation { Dissipation::zeros(2) }
///     fn input_map(&self, _x: &DVector<f64>) -> DMatrix<f64> { DMatrix::zeros(2, 0) }
/// }
/// let x0 = DVector::from_vec(vec![2.0, 0.0]);
/// let h0 = Pendulum.hamiltonian(&x0);
/// let mut dg = DiscreteGradient::new(Pendulum, 0.0, &x0, DiscreteGradientOptions::new(0.1)?)?;
/// let u = DVector::zeros(0);
/// for _ in 0..1000 { dg.step(&u)?; }
/// assert!((Pendulum.hamiltonian(dg.x()) - h0).abs() < 1e-12);
/// # Ok::<(), phs_core::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct DiscreteGradient<P> {
    sys: P,
    opts: DiscreteGradientOptions,
    t: f64,
    /// Time of the last (re)start and steps since then: `t = t_origin + k h` (no accumulated
    /// rounding in t).
    t_origin: f64,
    k: usize,
    x: DVector<f64>,
    steps: usize,
    newton_iterations: usize,
}

impl<P: PortHamiltonian> DiscreteGradient<P> {
    /// A method at `(t0, x0)` with fixed step `opts.h`.
    ///
    /// # Errors
    /// Invalid `opts`; [`Error::NonFinite`] for a non-finite `t0` or `x0`;
    /// [`Error::DimensionMismatch`] if `x0.len() != sys.state_dim()`.
    pub fn new(sys: P, t0: f64, x0: &DVector<f64>, opts: DiscreteGradientOptions) -> Result<Self> {
        opts.validate()?;
        crate::ensure_finite("t0", t0)?;
        if x0.len() != sys.state_dim() {
            return Err(Error::DimensionMismatch {
                name: "x0",
                expected: sys.state_dim(),
                got: x0.len(),
            });
        }
        for &v in x0.iter() {
            crate::ensure_finite("x0", v)?;
        }
        Ok(Self {
            sys,
            opts,
            t: t0,
            t_origin: t0,
            k: 0,
            x: x0.clone(),
            steps: 0,
            newton_iterations: 0,
        })
    }

    /// Current time (s).
    pub fn t(&self) -> f64 {
        self.t
    }

    /// Current state.
    pub fn x(&self) -> &DVector<f64> {
        &self.x
    }

    /// The system.
    pub fn system(&self) -> &P {
        &self.sys
    }

    /// The options.
    pub fn options(&self) -> &DiscreteGradientOptions {
        &self.opts
    }

    /// Accepted steps and Newton iterations so far.
    pub fn counts(&self) -> (usize, usize) {
        (self.steps, self.newton_iterations)
    }

    /// Change the step size to `h` (s) from the current time on.
    ///
    /// # Errors
    /// [`Error::NonFinite`] or [`Error::NonPositive`] for a bad `h`.
    pub fn set_step(&mut self, h: f64) -> Result<()> {
        crate::ensure_positive("h", h)?;
        self.opts.h = h;
        self.t_origin = self.t;
        self.k = 0;
        Ok(())
    }

    /// Restart from `(t, x)` (e.g. after a reset map).
    ///
    /// # Errors
    /// As [`DiscreteGradient::new`].
    pub fn reset(&mut self, t: f64, x: &DVector<f64>) -> Result<()> {
        crate::ensure_finite("t", t)?;
        self.check_state(x)?;
        self.t = t;
        self.t_origin = t;
        self.k = 0;
        self.x.copy_from(x);
        Ok(())
    }

    fn check_state(&self, x: &DVector<f64>) -> Result<()> {
        if x.len() != self.sys.state_dim() {
            return Err(Error::DimensionMismatch {
                name: "x",
                expected: self.sys.state_dim(),
                got: x.len(),
            });
        }
        for &v in x.iter() {
            crate::ensure_finite("x", v)?;
        }
        Ok(())
    }

    /// Residual `F(y) = y − x − h[(J(ȳ) − R(ȳ)) ∇̄H(x, y) + g(ȳ) ū]` and its pieces.
    fn residual(&self, y: &DVector<f64>, u: &DVector<f64>) -> DVector<f64> {
        let h = self.opts.h;
        let mid = (&self.x + y) * 0.5;
        let dg = discrete_gradient(&self.sys, &self.x, y);
        let jr = self.sys.structure(&mid).into_inner() - self.sys.dissipation(&mid).into_inner();
        let f = jr * &dg + self.sys.input_map(&mid) * u;
        y - &self.x - f * h
    }

    /// Advance one step of size `h` with the input `ū` held over it.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] if `u.len() != input_dim`; [`Error::NonFinite`] for a
    /// non-finite input; [`Error::NoConvergence`] if Newton's method does not converge in
    /// `max_newton` iterations; [`Error::Singular`] for a singular Newton matrix;
    /// [`Error::NonFiniteState`] if the model returns non-finite values or an energy of the
    /// step (stored, supplied, dissipated) is not finite; the state is then unchanged.
    pub fn step(&mut self, u: &DVector<f64>) -> Result<DgStep> {
        let (n, m) = (self.sys.state_dim(), self.sys.input_dim());
        if u.len() != m {
            return Err(Error::DimensionMismatch {
                name: "u",
                expected: m,
                got: u.len(),
            });
        }
        for &v in u.iter() {
            crate::ensure_finite("u", v)?;
        }
        let h = self.opts.h;
        let non_finite = |v: &DVector<f64>| v.iter().any(|c| !c.is_finite());
        // Explicit Euler predictor (fall back to x if it is not finite).
        let mut y = &self.x + self.sys.dynamics(&self.x, u) * h;
        if non_finite(&y) {
            y.copy_from(&self.x);
        }
        let mut f = self.residual(&y, u);
        if let Some(index) = f.iter().position(|c| !c.is_finite()) {
            return Err(Error::NonFiniteState {
                what: "discrete-gradient residual",
                index,
                t: self.t,
            });
        }
        let mut jac = DMatrix::zeros(n, n);
        let mut lu = None;
        let mut prev_norm = f64::INFINITY;
        let mut converged = false;
        let mut iterations = 0;
        while iterations < self.opts.max_newton {
            if lu.is_none() {
                fd_jacobian(|z| self.residual(z, u), &y, &f, &mut jac);
                let l = jac.clone().lu();
                if !l.is_invertible() || jac.iter().any(|c| !c.is_finite()) {
                    return Err(Error::Singular { t: self.t });
                }
                lu = Some(l);
            }
            let delta = lu
                .as_ref()
                .expect("LU computed above")
                .solve(&(-&f))
                .ok_or(Error::Singular { t: self.t })?;
            y += &delta;
            iterations += 1;
            let dn = delta.amax();
            let scale = 1.0_f64.max(y.amax());
            if !dn.is_finite() || non_finite(&y) {
                let index = delta.iter().chain(y.iter()).position(|c| !c.is_finite());
                return Err(Error::NonFiniteState {
                    what: "Newton iterate",
                    index: index.unwrap_or(0) % n.max(1),
                    t: self.t,
                });
            }
            f = self.residual(&y, u);
            if dn <= 16.0 * f64::EPSILON * scale || (dn <= 1e-10 * scale && dn >= 0.5 * prev_norm) {
                converged = true;
                break;
            }
            if dn > 0.25 * prev_norm {
                lu = None; // slow contraction: refresh the Jacobian
            }
            prev_norm = dn;
        }
        self.newton_iterations += iterations;
        if !converged {
            return Err(Error::NoConvergence {
                what: "discrete-gradient Newton iteration",
                iterations,
                t: self.t,
            });
        }
        // The discrete power balance from the converged x⁺.
        let mid = (&self.x + &y) * 0.5;
        let dg = discrete_gradient(&self.sys, &self.x, &y);
        let r = self.sys.dissipation(&mid);
        let ybar = self.sys.input_map(&mid).transpose() * &dg;
        let supplied_per_port = ybar.component_mul(u) * h;
        let step = DgStep {
            t: self.t,
            h,
            stored: self.sys.hamiltonian(&y) - self.sys.hamiltonian(&self.x),
            supplied: supplied_per_port.sum(),
            supplied_per_port,
            dissipated: h * dg.dot(&(r.as_matrix() * &dg)),
            newton_iterations: iterations,
        };
        // A converged but overflowing energy (H(x⁺) = ∞ for a huge state) must not hand a
        // NaN residual to the caller.
        let energies = [step.stored, step.supplied, step.dissipated];
        if let Some(index) = energies.iter().position(|e| !e.is_finite()) {
            return Err(Error::NonFiniteState {
                what: "step energy (stored, supplied, dissipated)",
                index,
                t: self.t,
            });
        }
        self.x = y;
        self.steps += 1;
        self.k += 1;
        self.t = self.t_origin + self.k as f64 * h;
        Ok(step)
    }
}

/// Forward-difference Jacobian of `F` at `y` (with `f = F(y)`), step `√ε max(|y_j|, 1)`.
fn fd_jacobian<F: Fn(&DVector<f64>) -> DVector<f64>>(
    fun: F,
    y: &DVector<f64>,
    f: &DVector<f64>,
    jac: &mut DMatrix<f64>,
) {
    let mut yp = y.clone();
    let sqrt_eps = f64::EPSILON.sqrt();
    for j in 0..y.len() {
        let d0 = sqrt_eps * y[j].abs().max(1.0);
        yp[j] = y[j] + d0;
        let d = yp[j] - y[j];
        let fp = fun(&yp);
        for i in 0..y.len() {
            jac[(i, j)] = (fp[i] - f[i]) / d;
        }
        yp[j] = y[j];
    }
}

/// A borrowed port-Hamiltonian system is one (so [`DiscreteGradient`] and the ledger may hold
/// a `&Model`). Every method forwards, including the provided ones, so overrides are kept.
impl<T: PortHamiltonian + ?Sized> PortHamiltonian for &T {
    fn state_dim(&self) -> usize {
        (**self).state_dim()
    }
    fn input_dim(&self) -> usize {
        (**self).input_dim()
    }
    fn hamiltonian(&self, x: &DVector<f64>) -> f64 {
        (**self).hamiltonian(x)
    }
    fn gradient(&self, x: &DVector<f64>) -> DVector<f64> {
        (**self).gradient(x)
    }
    fn structure(&self, x: &DVector<f64>) -> crate::SkewSymmetric {
        (**self).structure(x)
    }
    fn dissipation(&self, x: &DVector<f64>) -> crate::Dissipation {
        (**self).dissipation(x)
    }
    fn input_map(&self, x: &DVector<f64>) -> DMatrix<f64> {
        (**self).input_map(x)
    }
    fn dynamics(&self, x: &DVector<f64>, u: &DVector<f64>) -> DVector<f64> {
        (**self).dynamics(x, u)
    }
    fn output(&self, x: &DVector<f64>) -> DVector<f64> {
        (**self).output(x)
    }
    fn power_balance(&self, x: &DVector<f64>, u: &DVector<f64>) -> crate::PowerBalance {
        (**self).power_balance(x, u)
    }
}
