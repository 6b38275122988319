//! Reference ODEs shared by the tests, benches and examples of every crate: each with its
//! exact solution or conserved quantity and an analytic Jacobian.
//!
//! | model | dim | property | stiff |
//! |---|---|---|---|
//! | [`Harmonic`] | 2 | exact solution `x(t) = x0 cos ωt + v0/ω sin ωt` | no |
//! | [`Pendulum`] | 2 | energy `½θ̇² − (g/l) cos θ` conserved | no |
//! | [`Duffing`] | 2 | energy `½v² + ½αx² + ¼βx⁴` conserved (unforced, undamped) | no |
//! | [`VanDerPol`] | 2 | limit cycle, period ≈ (3 − 2 ln 2) μ for μ ≫ 1 | for μ ≫ 1 |
//! | [`Robertson`] | 3 | mass `x1 + x2 + x3` conserved | yes (rates 4e-2, 1e4, 3e7) |
//! | [`LinearDecay`] | n | exact solution `x_i(t) = x_i(0) e^{−λ_i t}` | for spread λ |
//!
//! All implement [`OdeSystem`] with `Workspace = ()` and [`crate::Error`] as error type; their
//! Jacobians are analytic (checked against finite differences in the crate's tests).
//!
//! # References
//! * E. Hairer, G. Wanner, *Solving Ordinary Differential Equations II*, 2nd ed., Springer 1996
//!   (Van der Pol, Sec. IV.1 and IV.10; Robertson, Sec. IV.1).
//! * H. H. Robertson, "The solution of a set of reaction rate equations", in *Numerical
//!   Analysis*, Academic Press 1966, 178–182.

use nalgebra::DMatrix;

use super::OdeSystem;
use crate::{Error, Result};

/// Harmonic oscillator `ẍ = −ω² x` (ω in rad/s), state `[x, ẋ]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Harmonic {
    /// Angular frequency ω (rad/s).
    pub omega: f64,
}

impl Harmonic {
    /// The exact state at time `t` (s) from `[x0, v0]` at `t = 0`.
    ///
    /// # Examples
    /// ```
    /// use phs_core::ode::test_models::Harmonic;
    /// let h = Harmonic { omega: 2.0 };
    /// let x = h.exact(std::f64::consts::PI, [1.0, 0.0]);   // one full period
    /// approx::assert_abs_diff_eq!(x[0], 1.0, epsilon = 1e-12);
    /// ```
    ///
    /// At `ω = 0` it is the free motion `[x0 + v0 t, v0]` (the limit ω → 0).
    pub fn exact(&self, t: f64, [x0, v0]: [f64; 2]) -> [f64; 2] {
        if self.omega == 0.0 {
            return [x0 + v0 * t, v0];
        }
        let (s, c) = (self.omega * t).sin_cos();
        [x0 * c + v0 / self.omega * s, -x0 * self.omega * s + v0 * c]
    }
}

impl OdeSystem for Harmonic {
    type Workspace = ();
    type Error = Error;
    fn dim(&self) -> usize {
        2
    }
    fn workspace(&self) {}
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64], _ws: &mut ()) -> Result<()> {
        dx[0] = x[1];
        dx[1] = -self.omega * self.omega * x[0];
        Ok(())
    }
    fn jacobian(&self, _t: f64, _x: &[f64], j: &mut DMatrix<f64>, _ws: &mut ()) -> Result<()> {
        j.fill(0.0);
        j[(0, 1)] = 1.0;
        j[(1, 0)] = -self.omega * self.omega;
        Ok(())
    }
}

/// Planar pendulum `θ̈ = −(g/l) sin θ` (g in m/s², l in m), state `[θ, θ̇]` (rad, rad/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pendulum {
    /// Gravity g (m/s²).
    pub g: f64,
    /// Length l (m).
    pub l: f64,
}

impl Pendulum {
    /// Energy per unit `m l²`: `½θ̇² − (g/l) cos θ` (1/s²), conserved.
    pub fn energy(&self, x: &[f64]) -> f64 {
        0.5 * x[1] * x[1] - self.g / self.l * x[0].cos()
    }
}

impl OdeSystem for Pendulum {
    type Workspace = ();
    type Error = Error;
    fn dim(&self) -> usize {
        2
    }
    fn workspace(&self) {}
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64], _ws: &mut ()) -> Result<()> {
        dx[0] = x[1];
        dx[1] = -self.g / self.l * x[0].sin();
        Ok(())
    }
    fn jacobian(&self, _t: f64, x: &[f64], j: &mut DMatrix<f64>, _ws: &mut ()) -> Result<()> {
        j.fill(0.0);
        j[(0, 1)] = 1.0;
        j[(1, 0)] = -self.g / self.l * x[0].cos();
        Ok(())
    }
}

/// Duffing oscillator `ẍ + δẋ + αx + βx³ = γ cos ωt`, state `[x, ẋ]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Duffing {
    /// Damping δ (1/s).
    pub delta: f64,
    /// Linear stiffness α (1/s²).
    pub alpha: f64,
    /// Cubic stiffness β (1/(s² · unit²)).
    pub beta: f64,
    /// Forcing amplitude γ.
    pub gamma: f64,
    /// Forcing frequency ω (rad/s).
    pub omega: f64,
}

impl Duffing {
    /// `½ẋ² + ½αx² + ¼βx⁴`, conserved when δ = γ = 0.
    pub fn energy(&self, x: &[f64]) -> f64 {
        0.5 * x[1] * x[1] + 0.5 * self.alpha * x[0] * x[0] + 0.25 * self.beta * x[0].powi(4)
    }
}

impl OdeSystem for Duffing {
    type Workspace = ();
    type Error = Error;
    fn dim(&self) -> usize {
        2
    }
    fn workspace(&self) {}
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64], _ws: &mut ()) -> Result<()> {
        dx[0] = x[1];
        dx[1] = -self.delta * x[1] - self.alpha * x[0] - self.beta * x[0].powi(3)
            + self.gamma * (self.omega * t).cos();
        Ok(())
    }
    fn jacobian(&self, _t: f64, x: &[f64], j: &mut DMatrix<f64>, _ws: &mut ()) -> Result<()> {
        j[(0, 0)] = 0.0;
        j[(0, 1)] = 1.0;
        j[(1, 0)] = -self.alpha - 3.0 * self.beta * x[0] * x[0];
        j[(1, 1)] = -self.delta;
        Ok(())
    }
}

/// Van der Pol oscillator `ẍ − μ(1 − x²)ẋ + x = 0`, state `[x, ẋ]`; stiff for μ ≫ 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VanDerPol {
    /// μ (dimensionless, time in units of the linear period / 2π).
    pub mu: f64,
}

impl VanDerPol {
    /// The reference solution at `t = 2000` from `x(0) = [2, 0]` for `μ = 1000`: problem VDPOL
    /// of the Test Set for IVP Solvers (Mazzia & Magherini, Univ. Bari, release 2.4), the
    /// unscaled form `ẍ − μ(1 − x²)ẋ + x = 0` used here.
    pub const TEST_SET_MU_1000_AT_2000: [f64; 2] =
        [1.706_167_732_170_469, -0.892_809_701_024_812_5e-3];
}

impl OdeSystem for VanDerPol {
    type Workspace = ();
    type Error = Error;
    fn dim(&self) -> usize {
        2
    }
    fn workspace(&self) {}
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64], _ws: &mut ()) -> Result<()> {
        dx[0] = x[1];
        dx[1] = self.mu * (1.0 - x[0] * x[0]) * x[1] - x[0];
        Ok(())
    }
    fn jacobian(&self, _t: f64, x: &[f64], j: &mut DMatrix<f64>, _ws: &mut ()) -> Result<()> {
        j[(0, 0)] = 0.0;
        j[(0, 1)] = 1.0;
        j[(1, 0)] = -2.0 * self.mu * x[0] * x[1] - 1.0;
        j[(1, 1)] = self.mu * (1.0 - x[0] * x[0]);
        Ok(())
    }
}

/// Robertson's chemical kinetics (the classic stiff test):
///
/// ```text
/// x1' = −0.04 x1 + 1e4 x2 x3
/// x2' =  0.04 x1 − 1e4 x2 x3 − 3e7 x2²
/// x3' =  3e7 x2²
/// ```
///
/// from `[1, 0, 0]`; `x1 + x2 + x3 = 1` for all t. Reference values (Hairer & Wanner 1996,
/// Sec. IV.10): at t = 40, x1 ≈ 0.7158, x2 ≈ 9.185e-6.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Robertson;

impl OdeSystem for Robertson {
    type Workspace = ();
    type Error = Error;
    fn dim(&self) -> usize {
        3
    }
    fn workspace(&self) {}
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64], _ws: &mut ()) -> Result<()> {
        let (a, b, c) = (0.04 * x[0], 1e4 * x[1] * x[2], 3e7 * x[1] * x[1]);
        dx[0] = -a + b;
        dx[1] = a - b - c;
        dx[2] = c;
        Ok(())
    }
    fn jacobian(&self, _t: f64, x: &[f64], j: &mut DMatrix<f64>, _ws: &mut ()) -> Result<()> {
        j[(0, 0)] = -0.04;
        j[(0, 1)] = 1e4 * x[2];
        j[(0, 2)] = 1e4 * x[1];
        j[(1, 0)] = 0.04;
        j[(1, 1)] = -1e4 * x[2] - 6e7 * x[1];
        j[(1, 2)] = -1e4 * x[1];
        j[(2, 0)] = 0.0;
        j[(2, 1)] = 6e7 * x[1];
        j[(2, 2)] = 0.0;
        Ok(())
    }
}

/// Decoupled linear decay `x_i' = −λ_i x_i` (λ in 1/s): stiff when the rates spread widely.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearDecay {
    /// Rates λ_i (1/s).
    pub rates: Vec<f64>,
}

impl LinearDecay {
    /// The exact state at time `t` (s) from `x0` at `t = 0`.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] unless `x0` has one entry per rate.
    pub fn exact(&self, t: f64, x0: &[f64]) -> Result<Vec<f64>> {
        super::check_len("x0", x0.len(), self.rates.len())?;
        Ok(self
            .rates
            .iter()
            .zip(x0)
            .map(|(l, x)| x * (-l * t).exp())
            .collect())
    }
}

impl OdeSystem for LinearDecay {
    type Workspace = ();
    type Error = Error;
    fn dim(&self) -> usize {
        self.rates.len()
    }
    fn workspace(&self) {}
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64], _ws: &mut ()) -> Result<()> {
        for ((d, x), l) in dx.iter_mut().zip(x).zip(&self.rates) {
            *d = -l * x;
        }
        Ok(())
    }
    fn jacobian(&self, _t: f64, _x: &[f64], j: &mut DMatrix<f64>, _ws: &mut ()) -> Result<()> {
        j.fill(0.0);
        for (i, l) in self.rates.iter().enumerate() {
            j[(i, i)] = -l;
        }
        Ok(())
    }
}

/// A model with its Jacobian replaced by forward differences
/// ([`finite_difference_jacobian`](super::finite_difference_jacobian)), to compare a solver's
/// behaviour with analytic and approximate Jacobians.
///
/// # Examples
/// ```
/// use nalgebra::DMatrix;
/// use phs_core::ode::OdeSystem;
/// use phs_core::ode::test_models::{VanDerPol, WithFdJacobian};
/// let (exact, fd) = (VanDerPol { mu: 10.0 }, WithFdJacobian(VanDerPol { mu: 10.0 }));
/// let (mut a, mut b) = (DMatrix::zeros(2, 2), DMatrix::zeros(2, 2));
/// exact.jacobian(0.0, &[1.5, -0.5], &mut a, &mut ())?;
/// fd.jacobian(0.0, &[1.5, -0.5], &mut b, &mut ())?;
/// assert!((a - b).amax() < 1e-6);
/// # Ok::<(), phs_core::Error>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct WithFdJacobian<S>(pub S);

impl<S: OdeSystem> OdeSystem for WithFdJacobian<S> {
    type Workspace = S::Workspace;
    type Error = S::Error;
    fn dim(&self) -> usize {
        self.0.dim()
    }
    fn workspace(&self) -> S::Workspace {
        self.0.workspace()
    }
    fn rhs(
        &self,
        t: f64,
        x: &[f64],
        dx: &mut [f64],
        ws: &mut S::Workspace,
    ) -> std::result::Result<(), S::Error> {
        self.0.rhs(t, x, dx, ws)
    }
    fn jacobian(
        &self,
        t: f64,
        x: &[f64],
        j: &mut DMatrix<f64>,
        ws: &mut S::Workspace,
    ) -> std::result::Result<(), S::Error> {
        super::finite_difference_jacobian(&self.0, t, x, j, ws)
    }
    fn is_recoverable(&self, err: &S::Error) -> bool {
        self.0.is_recoverable(err)
    }
}
