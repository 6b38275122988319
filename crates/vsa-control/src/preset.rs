//! The section 5.1.3 set-up with our documented choices for what the report leaves open.

use vsa_designs::{Configuration, VsaUt, VsaUtParams};

use crate::control::{Controller, EnergyWeight, ForceLaw, StiffnessLaw};
use crate::error::{Result, ensure_positive};
use crate::joint::{
    ClosedLoop, ClosedLoopRun, Disturbance, LinearJoint, PdGains, SimOptions, SineReference, Stroke,
};

/// Which of the three laws of section 5.1.2.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum ControllerKind {
    /// (5.8).
    Nominal,
    /// (5.13).
    EnergyEfficient,
    /// (5.13) + (5.14).
    StiffnessRegulated,
}

impl ControllerKind {
    /// The three, in the report's order.
    pub const ALL: [Self; 3] = [
        Self::Nominal,
        Self::EnergyEfficient,
        Self::StiffnessRegulated,
    ];

    /// Short name (`nominal`, `efficient`, `regulated`).
    pub fn name(&self) -> &'static str {
        match self {
            Self::Nominal => "nominal",
            Self::EnergyEfficient => "efficient",
            Self::StiffnessRegulated => "regulated",
        }
    }
}

/// The experiment of section 5.1.3: vsaUT (design I) moving a linear joint on
/// `x_d = 0.10 sin(2π·0.1 t)` m, PD force demand, 2 N disturbance on 5 ≤ t < 6 s, K_d = 200 N/m.
///
/// The report gives neither the actuator, nor the joint, nor the gains; the values of
/// [`DisturbanceExperiment::ours`] are justified in `docs/models/vsa-control.md`.
///
/// # Examples
/// ```
/// use vsa_control::{ControllerKind, DisturbanceExperiment, SimOptions};
/// let e = DisturbanceExperiment::ours();
/// let opts = SimOptions { t_end: 1.0, ..SimOptions::default() };
/// let run = e.run(ControllerKind::Nominal, &opts).unwrap();
/// approx::assert_relative_eq!(run.samples[0].stiffness, 200.0, max_relative = 1e-12);
/// assert!(run.ledger.max_abs_residual() < 1e-8);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DisturbanceExperiment {
    /// vsaUT spring constant k (N/m).
    pub spring_constant: f64,
    /// vsaUT lever length ℓ (m).
    pub lever_length: f64,
    /// Joint mass (kg).
    pub mass: f64,
    /// PD position gain (N/m).
    pub kp: f64,
    /// PD velocity gain (N·s/m).
    pub kv: f64,
    /// Force-law bandwidth k_F (1/s).
    pub force_gain: f64,
    /// α₀ of the metric (5.12).
    pub alpha_floor: f64,
    /// E_α of the metric (5.12) (J).
    pub alpha_energy_scale: f64,
    /// K_d (N/m), also the initial stiffness.
    pub stiffness_target: f64,
    /// Stiffness-law bandwidth k_K (1/s).
    pub stiffness_gain: f64,
    /// The disturbance.
    pub disturbance: Disturbance,
    /// The reference.
    pub reference: SineReference,
}

impl DisturbanceExperiment {
    /// Our choices (docs/models/vsa-control.md): k = 50 N/m, ℓ = 0.1 m (K from 50 N/m at
    /// q1 = ℓ; 200 N/m at q1 = ℓ/2), m = 1 kg, k_p = 50 N/m, k_v = 10 N·s/m (ζ ≈ 0.71),
    /// k_F = 50 1/s, α₀ = 1, E_α = 1 mJ, K_d = 200 N/m, k_K = 5 1/s; lever stroke
    /// q1 ∈ [ℓ/10, ℓ] ([`stroke`](Self::stroke)).
    pub fn ours() -> Self {
        Self {
            spring_constant: 50.0,
            lever_length: 0.1,
            mass: 1.0,
            kp: 50.0,
            kv: 10.0,
            force_gain: 50.0,
            alpha_floor: 1.0,
            alpha_energy_scale: 1e-3,
            stiffness_target: 200.0,
            stiffness_gain: 5.0,
            disturbance: Disturbance::report_d5_1(),
            reference: SineReference::report_d5_1(),
        }
    }

    /// The actuator.
    ///
    /// # Errors
    /// Non-positive `k` or `ℓ`.
    pub fn design(&self) -> Result<VsaUt> {
        Ok(VsaUt::new(VsaUtParams {
            spring_constant: self.spring_constant,
            lever_length: self.lever_length,
        })?)
    }

    /// The stroke: lever `q1 ∈ [ℓ/10, ℓ]` (K from k to 100 k), `q2` unbounded.
    ///
    /// # Errors
    /// A non-positive or non-finite ℓ.
    pub fn stroke(&self) -> Result<Stroke> {
        let l = ensure_positive("lever_length", self.lever_length)?;
        Stroke::new(&[0.1 * l, f64::NEG_INFINITY], &[l, f64::INFINITY])
    }

    /// The controller of `kind` with these parameters.
    ///
    /// # Errors
    /// Invalid α or stiffness-law parameters.
    pub fn controller(&self, kind: ControllerKind) -> Result<Controller> {
        let weight = EnergyWeight::new(self.alpha_floor, self.alpha_energy_scale)?;
        Ok(match kind {
            ControllerKind::Nominal => Controller::Nominal,
            ControllerKind::EnergyEfficient => Controller::EnergyEfficient(weight),
            ControllerKind::StiffnessRegulated => Controller::StiffnessRegulated {
                weight,
                law: StiffnessLaw::new(self.stiffness_target, self.stiffness_gain)?,
            },
        })
    }

    /// The closed loop for `kind`.
    ///
    /// # Errors
    /// Any invalid parameter.
    pub fn closed_loop(&self, kind: ControllerKind) -> Result<ClosedLoop<VsaUt>> {
        Ok(ClosedLoop {
            design: self.design()?,
            joint: LinearJoint::new(self.mass)?,
            gains: PdGains::new(self.kp, self.kv)?,
            reference: self.reference,
            disturbance: self.disturbance,
            force_law: ForceLaw::new(self.force_gain)?,
            controller: self.controller(kind)?,
            stroke: self.stroke()?,
        })
    }

    /// The start: on the reference (`x = x_d(0)`, `ẋ = ẋ_d(0)`), spring relaxed (`q2 = x`,
    /// F = 0 = F_d(0)), lever `q1 = ℓ √(k/K_d)` so that K(0) = K_d. Returns `(q, r)` and `ẋ(0)`.
    ///
    /// # Errors
    /// [`crate::Error::NonPositive`] / [`crate::Error::NonFinite`] for the stiffness target;
    /// [`crate::Error::Design`] if `q1 = ℓ √(k/K_d)` or the reference start is not finite
    /// (e.g. a negative `k`).
    pub fn start(&self) -> Result<(Configuration, f64)> {
        ensure_positive("stiffness_target", self.stiffness_target)?;
        let q1 = self.lever_length * (self.spring_constant / self.stiffness_target).sqrt();
        let (x0, v0) = self.reference.at(0.0);
        Ok((Configuration::new(&[q1, x0], x0)?, v0))
    }

    /// Simulate the experiment with controller `kind`.
    ///
    /// # Errors
    /// As [`ClosedLoop::simulate`].
    pub fn run(&self, kind: ControllerKind, opts: &SimOptions) -> Result<ClosedLoopRun> {
        let (c, v0) = self.start()?;
        self.closed_loop(kind)?.simulate(&c, v0, opts)
    }
}
