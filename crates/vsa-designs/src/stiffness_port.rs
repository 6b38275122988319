//! The variable stiffness port of section 3.3.1 (Figure 3.4): a linear spring seen by a load
//! through a modulated transformer MTF with ratio `n` and a 1-junction.

use nalgebra::{DMatrix, DVector};
use phs_core::ode::OdeSystem;
use phs_core::{DiracStructure, Mtf};

use crate::error::{Result, ensure_positive};

/// Parameters of the variable stiffness port with a load mass.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct StiffnessPortParams {
    /// Spring constant k (N/m), `H_s(s) = ½ k s²`.
    pub spring_constant: f64,
    /// Load mass (kg), `H_p(p) = p²/(2 m)`.
    pub load_mass: f64,
}

impl StiffnessPortParams {
    /// Normalised preset `k = 1 N/m`, `m = 1 kg` (the report gives no values for Figure 3.4).
    pub fn normalised() -> Self {
        Self {
            spring_constant: 1.0,
            load_mass: 1.0,
        }
    }
}

/// The variable stiffness port of Figure 3.4 driving a load mass, with modulation `n(t) > 0`.
///
/// ```text
/// f_S = n f̄_I,  ē_I = n e_S                      MTF (3.11)
/// f̄_I = f_I = ṙ,  ē_I = −e_I = −F                1-junction (3.12)
/// ṡ = n ṙ,  F = −n k s,  K = −∂F/∂r = n² k        (3.13)
/// ```
///
/// State `x = (s, p, W)`: spring state s (m), load momentum p (kg·m/s), and the work `W` (J)
/// done on the load through the port, `Ẇ = F ṙ`. There is no control port: `H_s + H_p` is
/// constant whatever `n(t)` does (the modulation is a signal, not a power variable), and the work
/// available at the port is bounded by the initial spring energy, `W(t) ≤ H_s(0)` when the load
/// starts at rest.
///
/// # Examples
/// ```
/// use vsa_designs::{StiffnessPort, StiffnessPortParams};
/// let port = StiffnessPort::new(StiffnessPortParams::normalised(), |t: f64| 1.0 + 0.5 * t).unwrap();
/// approx::assert_relative_eq!(port.stiffness(2.0), 4.0, epsilon = 1e-15); // n = 2, K = n² k
/// ```
#[derive(Debug, Clone)]
pub struct StiffnessPort<N> {
    params: StiffnessPortParams,
    modulation: N,
}

impl<N: Fn(f64) -> f64> StiffnessPort<N> {
    /// The port with parameters `params` and modulation `n(t)` (dimensionless, must stay > 0).
    ///
    /// # Errors
    /// [`crate::Error::NonPositive`] / [`crate::Error::NonFinite`] for k or m.
    pub fn new(params: StiffnessPortParams, modulation: N) -> Result<Self> {
        ensure_positive("spring_constant", params.spring_constant)?;
        ensure_positive("load_mass", params.load_mass)?;
        Ok(Self { params, modulation })
    }

    /// The parameters.
    pub fn params(&self) -> &StiffnessPortParams {
        &self.params
    }

    /// `n(t)`, the user's closure as is (not validated: the model assumes a finite `n > 0`).
    pub fn n(&self, t: f64) -> f64 {
        (self.modulation)(t)
    }

    /// Apparent stiffness `K = n(t)² k` (N/m). Plain arithmetic: `≥ 0` and never NaN for a finite
    /// `n(t)` (`+∞` beyond `f64::MAX`); NaN for a NaN `n(t)`.
    pub fn stiffness(&self, t: f64) -> f64 {
        let n = self.n(t);
        n * n * self.params.spring_constant
    }

    /// Spring energy `½ k s²` (J); plain arithmetic (overflow gives `+∞`).
    pub fn spring_energy(&self, s: f64) -> f64 {
        0.5 * self.params.spring_constant * s * s
    }

    /// Load energy `p²/(2m)` (J); plain arithmetic (overflow gives `+∞`).
    pub fn load_energy(&self, p: f64) -> f64 {
        0.5 * p * p / self.params.load_mass
    }

    /// The MTF of Figure 3.4 at time `t` as a phs-core Dirac structure (ports `S`, `Ibar`).
    ///
    /// # Errors
    /// [`crate::Error::Phs`] if `n(t)` is not finite. `n(t) = 0` gives the degenerate,
    /// disconnecting MTF (`f_S = 0`, `ē_I = 0`), a valid Dirac structure.
    pub fn mtf_at(&self, t: f64) -> Result<DiracStructure> {
        let n = self.n(t);
        let mtf = Mtf::new("S", "Ibar", move |_m: &DVector<f64>| {
            DMatrix::from_element(1, 1, n)
        });
        Ok(mtf.at(&DVector::zeros(0))?)
    }
}

impl<N: Fn(f64) -> f64> StiffnessPort<N> {
    /// The whole Dirac structure of Figure 3.4 at time `t`: the MTF composed with the
    /// 1-junction towards the load, with ports `S` (spring) and `I` (load). The 1-junction (3.12),
    /// `f̄_I = f_I`, `ē_I = −e_I`, is a two-port 1-junction with both powers counted into the
    /// structure. In hybrid form (`e_S`, `f_I` in; `f_S`, `e_I` out) the composition is (3.13):
    /// `f_S = n f_I`, `e_I = −n e_S`.
    ///
    /// # Errors
    /// [`crate::Error::Phs`] if `n(t)` is not finite.
    ///
    /// # Examples
    /// ```
    /// use phs_core::Causality;
    /// use vsa_designs::{StiffnessPort, StiffnessPortParams};
    /// let port = StiffnessPort::new(StiffnessPortParams::normalised(), |_t: f64| 1.7).unwrap();
    /// let d = port.structure_at(0.0).unwrap();
    /// let h = d.to_hybrid(&[Causality::EffortIn, Causality::FlowIn]).unwrap();
    /// approx::assert_relative_eq!(h.as_matrix()[(0, 1)], 1.7, epsilon = 1e-12); // f_S = n f_I
    /// approx::assert_relative_eq!(h.as_matrix()[(1, 0)], -1.7, epsilon = 1e-12); // e_I = −n e_S
    /// ```
    pub fn structure_at(&self, t: f64) -> Result<DiracStructure> {
        let mtf = self.mtf_at(t)?;
        let one = DiracStructure::one_junction(
            &[
                ("Ibar1", phs_core::Orientation::In),
                ("I", phs_core::Orientation::In),
            ],
            1,
        )?;
        Ok(mtf.compose(&one, &[("Ibar", "Ibar1")])?)
    }
}

impl<N: Fn(f64) -> f64> OdeSystem for StiffnessPort<N> {
    type Workspace = ();
    type Error = crate::Error;
    fn dim(&self) -> usize {
        3
    }
    fn workspace(&self) {}
    /// # Errors
    /// [`crate::Error::NonFinite`] if the modulus `n(t)` is not finite.
    fn rhs(&self, t: f64, x: &[f64], dxdt: &mut [f64], _ws: &mut ()) -> Result<()> {
        let n = self.n(t);
        if !n.is_finite() {
            return Err(crate::Error::NonFinite {
                name: "modulus n(t)",
                value: n,
            });
        }
        let r_dot = x[1] / self.params.load_mass;
        let force = -n * self.params.spring_constant * x[0];
        dxdt[0] = n * r_dot;
        dxdt[1] = force;
        dxdt[2] = force * r_dot;
        Ok(())
    }
}
