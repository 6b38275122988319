//! The force field of a VSA on its configuration space: `V = (L_{v_q,i} F)_i` (5.7),
//! `L_{v_r} F`, the domain `M` of Lemma 5.1.3 and the control-port power.

use nalgebra::DVector;
use vsa_designs::{Configuration, Evaluation, VsaDesign};

use crate::error::{Error, Result};

/// Relative threshold of the domain `M`: `(q, r) ∉ M` when `‖V‖ ≤ DOMAIN_RTOL · max(|K|, ‖∂K/∂q‖)`
/// (numerically, with q and r in the design's units). 1e-10: six orders above the round-off of
/// the autodiff derivatives, far below any physically meaningful `∂F/∂q`.
pub const DOMAIN_RTOL: f64 = 1e-10;

/// Everything the controllers of section 5.1.2 need at one configuration `(q, r) ∈ M`.
///
/// ```text
/// V(q, r)  = (L_{v_q,1} F, …, L_{v_q,n} F) = ∂F/∂q            (5.7)
/// L_{v_r}F = ∂F/∂r = −K                                       (v_r = 1, eq. 5.3)
/// Ḟ        = V q̇ + (L_{v_r}F) ṙ                               (5.10)
/// P_C      = e_Sᵀ A q̇ = −τᵀ q̇   (power into the springs through the control port, W)
/// ```
///
/// The Lie derivatives along the constant canonical fields `v_{q,i}`, `v_r` are partial
/// derivatives; vsa-designs computes them exactly by forward-mode autodiff of `H ∘ λ`.
/// `F` is the force the actuator exerts on its load in the direction of increasing `r`
/// (vsa-designs' convention, `F = −∂H̄/∂r`).
///
/// # Examples
/// ```
/// use vsa_control::ControlPoint;
/// use vsa_designs::{Configuration, VsaUt, VsaUtParams};
/// let d = VsaUt::new(VsaUtParams { spring_constant: 50.0, lever_length: 0.1 }).unwrap();
/// let p = ControlPoint::new(&d, &Configuration::new(&[0.05, 0.0], 0.01).unwrap()).unwrap();
/// // K = kℓ²/q1² = 200 N/m and L_{v_r}F = −K
/// approx::assert_relative_eq!(p.lvr_force(), -200.0, max_relative = 1e-12);
/// // V = (2kℓ²(r − q2)/q1³, kℓ²/q1²)
/// approx::assert_relative_eq!(p.v()[0], 2.0 * 50.0 * 0.01 * 0.01 / 0.05f64.powi(3), max_relative = 1e-12);
/// approx::assert_relative_eq!(p.v()[1], 200.0, max_relative = 1e-12);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct ControlPoint {
    configuration: Configuration,
    eval: Evaluation,
}

impl ControlPoint {
    /// Evaluates the design at `c` and checks that `c ∈ M`.
    ///
    /// # Errors
    /// The design's domain errors ([`Error::Design`]); [`Error::OutsideDomain`] if `V` vanishes
    /// (see [`DOMAIN_RTOL`]).
    pub fn new<D: VsaDesign>(design: &D, c: &Configuration) -> Result<Self> {
        let eval = design.evaluate(c)?;
        let norm_v = eval.force_gradient_q.norm();
        let scale = eval
            .stiffness
            .abs()
            .max(eval.stiffness_gradient_q.norm())
            .max(f64::MIN_POSITIVE);
        let threshold = DOMAIN_RTOL * scale;
        if norm_v <= threshold {
            return Err(Error::OutsideDomain { norm_v, threshold });
        }
        Ok(Self {
            configuration: c.clone(),
            eval,
        })
    }

    /// The configuration `(q, r)`.
    pub fn configuration(&self) -> &Configuration {
        &self.configuration
    }

    /// All derived quantities of the design at this configuration.
    pub fn evaluation(&self) -> &Evaluation {
        &self.eval
    }

    /// `V = ∂F/∂q` (5.7), in N per unit of q.
    pub fn v(&self) -> &DVector<f64> {
        &self.eval.force_gradient_q
    }

    /// `L_{v_r} F = ∂F/∂r = −K` (N per unit of r).
    pub fn lvr_force(&self) -> f64 {
        -self.eval.stiffness
    }

    /// Output force `F` (N or N·m).
    pub fn force(&self) -> f64 {
        self.eval.force
    }

    /// Apparent output stiffness `K = −∂F/∂r`.
    pub fn stiffness(&self) -> f64 {
        self.eval.stiffness
    }

    /// `(L_{v_q,1} K, …, L_{v_q,n} K) = ∂K/∂q` (Lemma 5.1.5).
    pub fn stiffness_gradient(&self) -> &DVector<f64> {
        &self.eval.stiffness_gradient_q
    }

    /// Stored spring energy `H(λ(q, r))` (J).
    pub fn spring_energy(&self) -> f64 {
        self.eval.energy
    }

    /// `Ḟ = V q̇ + (L_{v_r}F) ṙ` (5.10). Plain arithmetic: non-finite input or overflow
    /// propagates.
    ///
    /// # Panics
    /// If `qdot` has the wrong dimension.
    #[track_caller]
    pub fn force_rate(&self, qdot: &DVector<f64>, rdot: f64) -> f64 {
        assert_eq!(qdot.len(), self.v().len(), "q̇ has the wrong dimension");
        self.v().dot(qdot) + self.lvr_force() * rdot
    }

    /// Power into the springs through the control port, `P_C = e_Sᵀ A q̇ = −τᵀ q̇` (W), eq. (5.5).
    /// Plain arithmetic: non-finite input or overflow propagates.
    ///
    /// # Panics
    /// If `qdot` has the wrong dimension.
    #[track_caller]
    pub fn control_power(&self, qdot: &DVector<f64>) -> f64 {
        assert_eq!(qdot.len(), self.v().len(), "q̇ has the wrong dimension");
        -self.eval.tau.dot(qdot)
    }
}
