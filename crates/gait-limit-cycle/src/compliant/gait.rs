//! One call from a walker to its period-one gait: [`CompliantWalker::gait_at`].

use nalgebra::Complex;

use super::model::CompliantWalker;
use super::section::{CompliantCycle, find_cycle, seed_from_rigid};
use super::stride::{CompliantOptions, StepLedger};
use crate::error::Result;
use crate::floquet::FloquetModes;
use crate::poincare::{FixedPointOptions, StrideMap, find_fixed_point};
use crate::walkers::{CompassParams, CompassWalker};
use crate::{Error, StrideOptions};

/// The section coordinates of the compliant walker ([`super::SectionCoords`]) by name, in SI
/// units, at the section (both feet penetrating equally, before the leg swap).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SectionState {
    /// Stance-leg angle θ from the slope normal (rad).
    pub theta: f64,
    /// Stance-leg rate θ̇ (rad/s).
    pub theta_dot: f64,
    /// Inter-leg rate φ̇ (rad/s).
    pub phi_dot: f64,
    /// Stance-foot penetration z (m).
    pub penetration: f64,
    /// Stance-foot penetration rate ż (m/s).
    pub penetration_rate: f64,
    /// Stance-foot slip velocity v_s (m/s).
    pub slip_velocity: f64,
    /// Tangential anchor displacement of the stance foot δ_st (m).
    pub anchor_stance: f64,
    /// Tangential anchor displacement of the swing foot δ_sw (m).
    pub anchor_swing: f64,
    /// Leg lengths and rates, for compliant legs.
    pub legs: Option<LegState>,
}

/// Lengths (m) and rates (m/s) of compliant legs at the section.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LegState {
    /// Stance-leg length ℓ_st (m).
    pub stance_length: f64,
    /// Stance-leg rate ℓ̇_st (m/s).
    pub stance_rate: f64,
    /// Swing-leg length ℓ_sw (m).
    pub swing_length: f64,
    /// Swing-leg rate ℓ̇_sw (m/s).
    pub swing_rate: f64,
}

impl SectionState {
    /// The named state of section coordinates `w` (8 entries, or 12 with compliant legs).
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] for another length.
    pub fn from_coordinates(w: &[f64]) -> Result<Self> {
        if w.len() != 8 && w.len() != 12 {
            return Err(Error::DimensionMismatch {
                name: "section coordinates (length)",
                expected: if w.len() < 10 { 8 } else { 12 },
                got: w.len(),
            });
        }
        Ok(Self {
            theta: w[0],
            theta_dot: w[1],
            phi_dot: w[2],
            penetration: w[3],
            penetration_rate: w[4],
            slip_velocity: w[5],
            anchor_stance: w[6],
            anchor_swing: w[7],
            legs: (w.len() == 12).then(|| LegState {
                stance_length: w[8],
                stance_rate: w[9],
                swing_length: w[10],
                swing_rate: w[11],
            }),
        })
    }

    /// The section coordinates in the order of [`super::SectionCoords`].
    pub fn to_coordinates(&self) -> Vec<f64> {
        let mut w = vec![
            self.theta,
            self.theta_dot,
            self.phi_dot,
            self.penetration,
            self.penetration_rate,
            self.slip_velocity,
            self.anchor_stance,
            self.anchor_swing,
        ];
        if let Some(l) = self.legs {
            w.extend([l.stance_length, l.stance_rate, l.swing_length, l.swing_rate]);
        }
        w
    }
}

/// Options of [`CompliantWalker::gait_at_with`].
#[derive(Debug, Clone, PartialEq)]
pub struct GaitOptions {
    /// Plain strides walked from the rigid-contact seed before Newton, default 10 (they bring
    /// the contact state, which the rigid seed only guesses, onto the cycle).
    pub transient: usize,
    /// Newton residual `‖S(z) − z‖∞` of the fixed point, default 1e-9 (the tolerance of the
    /// chapter-2 reproduction; Newton reaches it with the sensitivity Jacobian).
    pub tol: f64,
    /// Integration of the strides, default Radau5 at rtol = atol = 1e-12.
    pub integrator: CompliantOptions,
}

impl Default for GaitOptions {
    fn default() -> Self {
        Self {
            transient: 10,
            tol: 1e-9,
            integrator: CompliantOptions::new(1e-12, 1e-12, phs_core::ode::Method::Radau5)
                .expect("valid tolerances"),
        }
    }
}

/// A period-one gait of the compliant walker.
#[derive(Debug, Clone, PartialEq)]
pub struct CompliantGait {
    /// Slope γ (rad).
    pub slope_rad: f64,
    /// The gait's point on the section, by name.
    pub section: SectionState,
    /// The gait's multipliers (eigenvalues of the full section map's Jacobian, by sensitivities),
    /// by decreasing modulus.
    pub multipliers: Vec<Complex<f64>>,
    /// Floquet modes: the multipliers with their eigenvectors in the labelled section
    /// coordinates.
    pub modes: FloquetModes,
    /// Stride time (s).
    pub period: f64,
    /// Walking speed: hip advance per stride over the stride time (m/s).
    pub speed: f64,
    /// Energy ledger of one stride (J).
    pub ledger: StepLedger,
    /// The cycle with the full details (fixed point, Jacobian, stride, frozen `[θ, θ̇]` block).
    pub cycle: CompliantCycle,
}

impl CompliantGait {
    /// Whether the gait is stable (all multipliers inside the unit circle).
    pub fn is_stable(&self) -> bool {
        self.cycle.fixed_point.is_stable()
    }
}

impl CompliantWalker {
    /// The period-one gait of this walker on slope `slope_rad`, with [`GaitOptions::default`]:
    /// seeded from the rigid-contact compass walker of the same masses, lengths and gravity
    /// ([`seed_from_rigid`]), then [`Self::gait_from`].
    ///
    /// # Errors
    /// [`Error::OutOfRange`] for a bad slope; [`Error::TrajectoryFailed`] or
    /// [`Error::NoConvergence`] if no gait is found from the rigid seed (no stable rigid gait,
    /// or legs too soft for the rigid seed); integrator errors.
    ///
    /// ```no_run
    /// use gait_limit_cycle::compliant::{CompliantParams, CompliantWalker};
    /// let w = CompliantWalker::new(CompliantParams::report_d5_1(0.009)?);
    /// let gait = w.gait_at(0.009)?;
    /// println!("θ* = {:.4} rad, speed {:.3} m/s, |λ₁| = {:.3}",
    ///     gait.section.theta, gait.speed, gait.multipliers[0].norm());
    /// # Ok::<(), gait_limit_cycle::Error>(())
    /// ```
    pub fn gait_at(&self, slope_rad: f64) -> Result<CompliantGait> {
        self.gait_at_with(slope_rad, &GaitOptions::default())
    }

    /// [`Self::gait_at`] with options.
    ///
    /// # Errors
    /// As [`Self::gait_at`]; [`Error::NonPositive`] / [`Error::NonFinite`] for a bad `tol`;
    /// [`Error::InvalidCount`] for a `transient` above [`super::MAX_TRANSIENT_STRIDES`].
    pub fn gait_at_with(&self, slope_rad: f64, opts: &GaitOptions) -> Result<CompliantGait> {
        let p = self.params().with_slope(slope_rad)?;
        let w = CompliantWalker::new(p);
        let rigid = CompassWalker::new(CompassParams::new(
            p.hip_mass,
            p.foot_mass,
            p.leg_length,
            p.foot_radius,
            p.gravity,
            slope_rad,
        )?);
        let map = StrideMap::new(&rigid, StrideOptions::default());
        let fp = find_fixed_point(&map, &rigid.seed(), &FixedPointOptions::default())?;
        w.gait_from(&seed_from_rigid(&w, &fp.z), opts)
    }

    /// The period-one gait of this walker on its own slope from a seed on the full section
    /// (e.g. a neighbouring gait in a continuation, or [`seed_from_rigid`]): `opts.transient`
    /// plain strides, then safeguarded Newton ([`crate::find_fixed_point`]) with the Jacobian
    /// by sensitivities ([`super::CompliantMap::apply_with_sensitivity`]) to `opts.tol`.
    ///
    /// # Errors
    /// [`Error::InvalidCount`] for a `transient` above [`super::MAX_TRANSIENT_STRIDES`];
    /// [`Error::DimensionMismatch`] for a seed that is not a full section point;
    /// [`Error::TrajectoryFailed`] if the walker falls during the transient or Newton;
    /// [`Error::NoConvergence`]; integrator errors.
    pub fn gait_from(&self, seed: &[f64], opts: &GaitOptions) -> Result<CompliantGait> {
        crate::error::ensure_len(
            "seed (length)",
            seed.len(),
            super::SectionCoords { walker: self }.dim(),
        )?;
        let cycle = find_cycle(self, seed, opts.transient, opts.tol, &opts.integrator)?;
        Ok(CompliantGait {
            slope_rad: self.params().slope_rad,
            section: SectionState::from_coordinates(&cycle.fixed_point.z)?,
            multipliers: cycle.multipliers().to_vec(),
            modes: cycle.modes().clone(),
            period: cycle.stride.duration,
            speed: cycle.stride.speed(),
            ledger: cycle.stride.ledger,
            cycle,
        })
    }
}
