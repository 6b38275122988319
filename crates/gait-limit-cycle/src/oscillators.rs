//! Nonlinear oscillators of report §2.1.2: Van der Pol (2.1), Rayleigh (2.2) and Liénard (2.3).
//!
//! All three are written as first-order planar systems with state `x = [x, ẋ]`:
//!
//! ```text
//! Van der Pol (2.1):  ẍ + μ (x² − 1) ẋ + K x = 0      →  ẋ = v,  v̇ = −μ (x² − 1) v − K x
//! Rayleigh    (2.2):  ẍ + μ (ẋ² − 1) ẋ + K x = 0      →  ẋ = v,  v̇ = −μ (v² − 1) v − K x
//! Liénard     (2.3):  ẍ + f(x) ẋ + g(x) = 0           →  ẋ = v,  v̇ = −f(x) v − g(x)
//! ```
//!
//! Relation Rayleigh → Van der Pol (§2.1.2): differentiating (2.2) in time gives, with u = ẋ,
//! `ü + μ (3 u² − 1) u̇ + K u = 0`; with y = √3 ẋ this is exactly
//! `ÿ + μ (y² − 1) ẏ + K y = 0` — the derivative of a Rayleigh solution, scaled by √3, is a Van
//! der Pol solution. The report states "replacing ẋ with y" without the √3 (an erratum, see
//! `docs/errata/gait-limit-cycle.md`).

use nalgebra::DMatrix;
use num_dual::Dual64;

use crate::error::{Result, ensure_finite, ensure_positive};
use crate::flow::Autonomous;

/// Van der Pol oscillator (2.1): `ẍ + μ (x² − 1) ẋ + K x = 0`, state `[x, ẋ]`.
///
/// # Examples
/// ```
/// use gait_limit_cycle::{Autonomous, VanDerPol};
/// let vdp = VanDerPol::new(1.0, 1.0)?;
/// let mut dx = [0.0; 2];
/// vdp.rhs(&[0.5, 1.0], &mut dx);
/// approx::assert_relative_eq!(dx[1], -(0.25 - 1.0) * 1.0 - 0.5, epsilon = 1e-15);
/// # Ok::<(), gait_limit_cycle::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "VanDerPolRepr")
)]
pub struct VanDerPol {
    p: OscillatorParams,
}

/// The serialised fields of a [`VanDerPol`], checked by its constructor on deserialisation.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct VanDerPolRepr {
    p: OscillatorParams,
}

#[cfg(feature = "serde")]
impl TryFrom<VanDerPolRepr> for VanDerPol {
    type Error = crate::error::Error;
    fn try_from(r: VanDerPolRepr) -> Result<Self> {
        Self::new(r.p.mu(), r.p.k())
    }
}

/// Parameters of the Van der Pol and Rayleigh oscillators: damping parameter μ > 0 and
/// stiffness K > 0 (both per unit mass; μ in 1/s per unit amplitude², K in 1/s²).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "OscillatorParamsRepr")
)]
pub struct OscillatorParams {
    mu: f64,
    k: f64,
}

/// The serialised fields of a [`OscillatorParams`], checked by its constructor on deserialisation.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct OscillatorParamsRepr {
    mu: f64,
    k: f64,
}

#[cfg(feature = "serde")]
impl TryFrom<OscillatorParamsRepr> for OscillatorParams {
    type Error = crate::error::Error;
    fn try_from(r: OscillatorParamsRepr) -> Result<Self> {
        Self::new(r.mu, r.k)
    }
}

impl OscillatorParams {
    /// Checked parameters.
    ///
    /// # Errors
    /// [`crate::Error::NonPositive`] if μ or K is not finite and positive.
    pub fn new(mu: f64, k: f64) -> Result<Self> {
        Ok(Self {
            mu: ensure_positive("mu", mu)?,
            k: ensure_positive("k", k)?,
        })
    }
    /// μ.
    pub fn mu(&self) -> f64 {
        self.mu
    }
    /// K.
    pub fn k(&self) -> f64 {
        self.k
    }
}

impl VanDerPol {
    /// New oscillator with μ > 0 and K > 0 ([`OscillatorParams::new`]).
    ///
    /// # Errors
    /// [`crate::Error::NonPositive`] if μ or K is not finite and positive.
    pub fn new(mu: f64, k: f64) -> Result<Self> {
        Ok(Self {
            p: OscillatorParams::new(mu, k)?,
        })
    }
    /// Parameters.
    pub fn params(&self) -> &OscillatorParams {
        &self.p
    }
}

impl Autonomous for VanDerPol {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, x: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = -self.p.mu * (x[0] * x[0] - 1.0) * x[1] - self.p.k * x[0];
    }
    fn jacobian(&self, x: &[f64], jac: &mut DMatrix<f64>) {
        jac[(0, 0)] = 0.0;
        jac[(0, 1)] = 1.0;
        jac[(1, 0)] = -2.0 * self.p.mu * x[0] * x[1] - self.p.k;
        jac[(1, 1)] = -self.p.mu * (x[0] * x[0] - 1.0);
    }
}

/// Rayleigh oscillator (2.2): `ẍ + μ (ẋ² − 1) ẋ + K x = 0`, state `[x, ẋ]`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "RayleighRepr")
)]
pub struct Rayleigh {
    p: OscillatorParams,
}

/// The serialised fields of a [`Rayleigh`], checked by its constructor on deserialisation.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct RayleighRepr {
    p: OscillatorParams,
}

#[cfg(feature = "serde")]
impl TryFrom<RayleighRepr> for Rayleigh {
    type Error = crate::error::Error;
    fn try_from(r: RayleighRepr) -> Result<Self> {
        Self::new(r.p.mu(), r.p.k())
    }
}

impl Rayleigh {
    /// New oscillator with μ > 0 and K > 0 ([`OscillatorParams::new`]).
    ///
    /// # Errors
    /// [`crate::Error::NonPositive`] if μ or K is not finite and positive.
    pub fn new(mu: f64, k: f64) -> Result<Self> {
        Ok(Self {
            p: OscillatorParams::new(mu, k)?,
        })
    }
    /// Parameters.
    pub fn params(&self) -> &OscillatorParams {
        &self.p
    }
}

impl Autonomous for Rayleigh {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, x: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = -self.p.mu * (x[1] * x[1] - 1.0) * x[1] - self.p.k * x[0];
    }
    fn jacobian(&self, x: &[f64], jac: &mut DMatrix<f64>) {
        jac[(0, 0)] = 0.0;
        jac[(0, 1)] = 1.0;
        jac[(1, 0)] = -self.p.k;
        jac[(1, 1)] = -self.p.mu * (3.0 * x[1] * x[1] - 1.0);
    }
}

/// A scalar function given on dual numbers, so that its derivative is exact (forward-mode AD).
pub type DualFn = Box<dyn Fn(Dual64) -> Dual64 + Send + Sync>;

/// General Liénard system (2.3): `ẍ + f(x) ẋ + g(x) = 0`, state `[x, ẋ]`, with user f and g.
///
/// f and g are given as functions of [`Dual64`] so their derivatives (needed by the variational
/// equations and by condition 1 of the Liénard checker) are exact.
///
/// # Examples
/// ```
/// use gait_limit_cycle::{Autonomous, Lienard};
/// // Van der Pol with μ = 2 as a Liénard system
/// let l = Lienard::new(Box::new(|x| (x * x - 1.0) * 2.0), Box::new(|x| x));
/// let mut dx = [0.0; 2];
/// l.rhs(&[0.5, 1.0], &mut dx);
/// approx::assert_relative_eq!(dx[1], 1.5 - 0.5, epsilon = 1e-15);
/// ```
pub struct Lienard {
    f: DualFn,
    g: DualFn,
}

impl std::fmt::Debug for Lienard {
    fn fmt(&self, fm: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        fm.debug_struct("Lienard").finish_non_exhaustive()
    }
}

impl Lienard {
    /// New Liénard system from damping f(x) and restoring force g(x).
    pub fn new(f: DualFn, g: DualFn) -> Self {
        Self { f, g }
    }
    /// The Van der Pol oscillator (2.1) as a Liénard system: f = μ (x² − 1), g = K x.
    ///
    /// # Errors
    /// [`crate::Error::NonPositive`] if μ or K is not positive.
    pub fn van_der_pol(mu: f64, k: f64) -> Result<Self> {
        ensure_positive("mu", mu)?;
        ensure_positive("k", k)?;
        Ok(Self::new(
            Box::new(move |x| (x * x - 1.0) * mu),
            Box::new(move |x| x * k),
        ))
    }
    /// f(x) and f'(x).
    pub fn f(&self, x: f64) -> (f64, f64) {
        let r = (self.f)(Dual64::from(x).derivative());
        (r.re, r.eps)
    }
    /// g(x) and g'(x).
    pub fn g(&self, x: f64) -> (f64, f64) {
        let r = (self.g)(Dual64::from(x).derivative());
        (r.re, r.eps)
    }
}

impl Autonomous for Lienard {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, x: &[f64], dx: &mut [f64]) {
        let (f, _) = self.f(x[0]);
        let (g, _) = self.g(x[0]);
        dx[0] = x[1];
        dx[1] = -f * x[1] - g;
    }
    fn jacobian(&self, x: &[f64], jac: &mut DMatrix<f64>) {
        let (f, df) = self.f(x[0]);
        let (_, dg) = self.g(x[0]);
        jac[(0, 0)] = 0.0;
        jac[(0, 1)] = 1.0;
        jac[(1, 0)] = -df * x[1] - dg;
        jac[(1, 1)] = -f;
    }
}

/// Residual of the Van der Pol equation (2.1) for y(t) = √3 ẋ(t) built from a Rayleigh solution
/// x(t) of (2.2) with the same μ, K:
///
/// ```text
/// y = √3 ẋ,  ẏ = √3 ẍ = √3 (−μ (ẋ² − 1) ẋ − K x),
/// ÿ = √3 d/dt(ẍ) = √3 (−μ (3ẋ² − 1) ẍ − K ẋ)
/// residual = ÿ + μ (y² − 1) ẏ + K y         (≡ 0 analytically)
/// ```
///
/// Evaluated from the Rayleigh state `[x, ẋ]` only (no differentiation of data needed).
/// With `scale = 1.0` instead of √3 (the report's literal "replace ẋ by y") the residual is
/// `2 μ ẋ² ẏ`-like and does not vanish.
///
/// # Errors
/// [`crate::Error::NonFinite`] if a state entry or `scale` is not finite, or if the residual
/// overflows (states or parameters whose cubes exceed `f64::MAX`: ∞ − ∞ was NaN inside
/// `Ok`).
pub fn rayleigh_to_van_der_pol_residual(
    rayleigh: &Rayleigh,
    state: [f64; 2],
    scale: f64,
) -> Result<f64> {
    ensure_finite("x", state[0])?;
    ensure_finite("xdot", state[1])?;
    ensure_finite("scale", scale)?;
    let (mu, k) = (rayleigh.p.mu, rayleigh.p.k);
    let (x, v) = (state[0], state[1]);
    let a = -mu * (v * v - 1.0) * v - k * x; // ẍ
    let jerk = -mu * (3.0 * v * v - 1.0) * a - k * v; // d³x/dt³
    let y = scale * v;
    let yd = scale * a;
    let ydd = scale * jerk;
    ensure_finite(
        "Rayleigh → Van der Pol residual",
        ydd + mu * (y * y - 1.0) * yd + k * y,
    )
}
