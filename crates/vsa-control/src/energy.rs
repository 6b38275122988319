//! A family of actuator-energy models: how much energy a drive (motor, gear, friction) draws to
//! deliver a given output effort and speed (report section 5.2, where the consumption of AwAS
//! was measured on the hardware and no model of it is given).
//!
//! One instant of a drive with output effort `T` (N·m or N) and output speed `ω` (rad/s or m/s):
//!
//! ```text
//! friction      T_f = b ω + c sign(ω)                     (viscous b, Coulomb c; 0 when off)
//! gear input    T_g = T + T_f
//! motor torque  τ N = T_g                                  lossless gear
//!               τ N = T_g / η  (motoring, T_g ω > 0)       PowerEfficiency: the same efficiency η
//!               τ N = T_g η    (back-driven, T_g ω < 0)      of the power in both directions
//!               τ N = T_g + (1/η − 1)|T_g| sign(ω)         LoadFriction: the same load-proportional
//!                                                            friction in both directions (back-driven
//!                                                            efficiency 2 − 1/η, self-locking for η ≤ ½)
//! holding       |ω| ≤ ω_h: the gear sticks (no gear loss); τ N = T_g/η (Holding::Motoring) or
//!               τ N = T_g η_b (Holding::BackDriven, η_b the back-driven efficiency of the rule, ≥ 0)
//! current       i = τ / k_t,   Joule loss R i²
//! ledger        P_el = T ω + T_f ω + P_gear + R i²   (every loss ≥ 0)
//! ```
//!
//! What is charged ([`Measure`]): the positive mechanical work at the motor shaft, its absolute
//! value, or the electrical energy with or without regeneration. The same [`EnergyModel`] is
//! applied to every drive of a motion (the main motor and the stiffness drive of AwAS), in both
//! directions of power flow.

use crate::error::{Error, Result, ensure_finite, ensure_non_negative, ensure_positive};
use crate::tuning::{MotorState, Regeneration, StiffnessMechanism, TwoMassJoint};

/// Winding of a DC motor: resistance and torque constant (`k_e = k_t` in SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Winding {
    /// Terminal resistance R (Ω), ≥ 0 (0: no Joule losses).
    pub resistance: f64,
    /// Torque constant k_t (N·m/A), > 0.
    pub torque_constant: f64,
}

impl Winding {
    /// maxon RE 40, 150 W, 48 V winding (order number 148877), catalogue data: terminal
    /// resistance 1.16 Ω, torque constant 60.3 mN·m/A (rotor inertia 134 g·cm²). The report
    /// names no motor; this is a plausible motor of the class AwAS was built with.
    pub fn maxon_re40_48v() -> Self {
        Self {
            resistance: 1.16,
            torque_constant: 0.0603,
        }
    }

    /// Checks the fields.
    ///
    /// # Errors
    /// [`Error::Negative`] for a negative resistance, [`Error::NonPositive`] for a non-positive
    /// torque constant, [`Error::NonFinite`].
    pub fn validate(&self) -> Result<()> {
        ensure_non_negative("resistance", self.resistance)?;
        ensure_positive("torque_constant", self.torque_constant)?;
        Ok(())
    }
}

/// A drive: motor winding, gear (ratio and efficiency) and output-side friction.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Drive {
    /// Transmission ratio N: motor rad per output unit (rad for a gear, m for a screw).
    pub ratio: f64,
    /// Gear efficiency η ∈ (0, 1].
    pub efficiency: f64,
    /// Viscous friction b at the output (N·m·s/rad or N·s/m).
    pub viscous: f64,
    /// Coulomb friction c at the output (N·m or N).
    pub coulomb: f64,
    /// Output speed ω_h at or below which the gear is taken to stick (holding).
    pub holding_speed: f64,
    /// The motor winding.
    pub winding: Winding,
}

impl Drive {
    /// Assumed main drive of AwAS (docs/models/vsa-control.md): a maxon RE 40 (48 V) behind a
    /// 160:1 gear of efficiency 0.8 (N = 160 follows from Table 5.1, I_M = 0.35 kg·m² ≈
    /// 134 g·cm² · 160²); joint-side friction b = 0.5 N·m·s/rad, c = 0.5 N·m; holding speed
    /// 0.05 rad/s at the joint (8 rad/s, 76 rpm at the motor).
    pub fn awas_main_assumed() -> Self {
        Self {
            ratio: 160.0,
            efficiency: 0.8,
            viscous: 0.5,
            coulomb: 0.5,
            holding_speed: 0.05,
            winding: Winding::maxon_re40_48v(),
        }
    }

    /// Assumed stiffness drive of AwAS: the same motor type on a lead screw of 2 mm lead
    /// (N = 2π/0.002 m), efficiency 0.5; no friction of its own (the carriage friction under the
    /// spring load is [`StiffnessMechanism::friction`]); holding speed 0.1 mm/s.
    pub fn awas_stiffness_assumed() -> Self {
        Self {
            ratio: std::f64::consts::TAU / 0.002,
            efficiency: 0.5,
            viscous: 0.0,
            coulomb: 0.0,
            holding_speed: 1e-4,
            winding: Winding::maxon_re40_48v(),
        }
    }

    /// Checks the fields.
    ///
    /// # Errors
    /// [`Error::NonPositive`], [`Error::Negative`], [`Error::NonFinite`];
    /// [`Error::OutOfRange`] for η > 1; [`Winding::validate`] errors.
    pub fn validate(&self) -> Result<()> {
        ensure_positive("ratio", self.ratio)?;
        ensure_positive("efficiency", self.efficiency)?;
        if self.efficiency > 1.0 {
            return Err(Error::OutOfRange {
                name: "efficiency",
                value: self.efficiency,
                min: 0.0,
                max: 1.0,
            });
        }
        ensure_non_negative("viscous", self.viscous)?;
        ensure_non_negative("coulomb", self.coulomb)?;
        ensure_non_negative("holding_speed", self.holding_speed)?;
        self.winding.validate()
    }

    /// The power flows of one instant under `model`: output effort `effort`, output speed
    /// `speed`, and an extra Coulomb friction magnitude `load_friction ≥ 0` (a friction that
    /// depends on the load, e.g. the spring carriage of AwAS; ignored when friction is off).
    ///
    /// Plain arithmetic on validated values (call [`Self::validate`] first); non-finite input
    /// propagates.
    pub fn flows(
        &self,
        model: &EnergyModel,
        effort: f64,
        speed: f64,
        load_friction: f64,
    ) -> PowerFlows {
        let sgn = if speed > 0.0 {
            1.0
        } else if speed < 0.0 {
            -1.0
        } else {
            0.0
        };
        let t_f = if model.friction {
            self.viscous * speed + (self.coulomb + load_friction) * sgn
        } else {
            0.0
        };
        let t_g = effort + t_f;
        let eta = self.efficiency;
        let back_eff = match model.gear {
            GearLoss::Lossless => 1.0,
            GearLoss::PowerEfficiency => eta,
            GearLoss::LoadFriction => (2.0 - 1.0 / eta).max(0.0),
        };
        let holding = speed.abs() <= self.holding_speed;
        let (tn, gear) = match model.gear {
            GearLoss::Lossless => (t_g, 0.0),
            _ if holding => {
                let tn = match model.holding {
                    Holding::Motoring => t_g / eta,
                    Holding::BackDriven => t_g * back_eff,
                };
                (tn, 0.0)
            }
            GearLoss::PowerEfficiency => {
                let tn = if t_g * speed > 0.0 {
                    t_g / eta
                } else {
                    t_g * eta
                };
                (tn, (tn - t_g) * speed)
            }
            GearLoss::LoadFriction => {
                let tn = t_g + (1.0 / eta - 1.0) * t_g.abs() * sgn;
                (tn, (tn - t_g) * speed)
            }
        };
        let current = tn / self.ratio / self.winding.torque_constant;
        let joule = match model.measure {
            Measure::Electrical(_) => self.winding.resistance * current * current,
            _ => 0.0,
        };
        let output = effort * speed;
        let friction = t_f * speed;
        let shaft = output + friction + gear;
        let supplied = shaft + joule;
        let charged = match model.measure {
            Measure::PositiveWork => shaft.max(0.0),
            Measure::AbsoluteWork => shaft.abs(),
            Measure::Electrical(Regeneration::Recovered) => supplied,
            Measure::Electrical(Regeneration::Lost) => supplied.max(0.0),
        };
        PowerFlows {
            output,
            friction,
            gear,
            joule,
            supplied,
            charged,
        }
    }
}

/// The power flows of a drive at one instant (W), or their time integrals (J).
///
/// Ledger: `supplied = output + friction + gear + joule`, every loss `≥ 0`; `charged` is what
/// the [`Measure`] counts.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PowerFlows {
    /// Power into the load `T ω`.
    pub output: f64,
    /// Friction loss `T_f ω`.
    pub friction: f64,
    /// Gear loss.
    pub gear: f64,
    /// Joule loss `R i²` (only under [`Measure::Electrical`]).
    pub joule: f64,
    /// Power supplied to the drive (motor shaft power plus Joule loss).
    pub supplied: f64,
    /// What the measure charges.
    pub charged: f64,
}

impl PowerFlows {
    fn axpy(&mut self, h: f64, a: &Self, b: &Self) {
        self.output += 0.5 * h * (a.output + b.output);
        self.friction += 0.5 * h * (a.friction + b.friction);
        self.gear += 0.5 * h * (a.gear + b.gear);
        self.joule += 0.5 * h * (a.joule + b.joule);
        self.supplied += 0.5 * h * (a.supplied + b.supplied);
        self.charged += 0.5 * h * (a.charged + b.charged);
    }

    /// `supplied − (output + friction + gear + joule)`: zero up to round-off.
    pub fn ledger_residual(&self) -> f64 {
        self.supplied - (self.output + self.friction + self.gear + self.joule)
    }
}

/// What an energy model charges.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Measure {
    /// Positive mechanical work at the motor shaft, `∫ max(P_shaft, 0) dt` (work only:
    /// negative work is neither charged nor recovered).
    PositiveWork,
    /// `∫ |P_shaft| dt` (negative work charged as if it were positive).
    AbsoluteWork,
    /// Electrical energy `∫ (P_shaft + R i²) dt`, negative power recovered or lost.
    Electrical(Regeneration),
}

/// How the gear is charged.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum GearLoss {
    /// No gear loss.
    Lossless,
    /// The same efficiency η of the power in both directions: motoring `P_shaft = P/η`,
    /// back-driven `P_shaft = η P`.
    PowerEfficiency,
    /// A load-proportional friction with the same coefficient in both directions: motoring
    /// efficiency η, back-driven efficiency `2 − 1/η` (self-locking for η ≤ ½).
    LoadFriction,
}

/// How a drive at or below its holding speed is charged (the gear sticks: no gear loss).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Holding {
    /// The motor carries the load through the motoring branch: `τ N = T_g / η`.
    Motoring,
    /// The gear's friction helps the motor hold: `τ N = T_g η_b` with η_b the back-driven
    /// efficiency of the [`GearLoss`] rule (0 for a self-locking gear).
    BackDriven,
}

/// An actuator-energy model: applied alike to every drive of a motion.
///
/// The default is the most complete member of [`EnergyModel::family`]: electrical energy
/// without regeneration, load-proportional gear friction, drive friction on, holding on the
/// motoring branch.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct EnergyModel {
    /// What is charged.
    pub measure: Measure,
    /// How the gear is charged.
    pub gear: GearLoss,
    /// Whether the drives' friction (and the load-dependent friction) acts.
    pub friction: bool,
    /// How a holding drive is charged.
    pub holding: Holding,
}

impl Default for EnergyModel {
    fn default() -> Self {
        Self {
            measure: Measure::Electrical(Regeneration::Lost),
            gear: GearLoss::LoadFriction,
            friction: true,
            holding: Holding::Motoring,
        }
    }
}

impl EnergyModel {
    /// The family of models over which the section 5.2 results are reported, with short names
    /// (fixed before any run; docs/models/vsa-control.md): work only (positive, |work|),
    /// friction, the two gear rules, the two holding rules, Joule losses with and without
    /// regeneration.
    pub fn family() -> Vec<(&'static str, Self)> {
        use GearLoss::*;
        use Holding::*;
        use Measure::*;
        let m = |measure, gear, friction, holding| Self {
            measure,
            gear,
            friction,
            holding,
        };
        let lost = Electrical(Regeneration::Lost);
        let regen = Electrical(Regeneration::Recovered);
        vec![
            ("positive work", m(PositiveWork, Lossless, false, Motoring)),
            ("|work|", m(AbsoluteWork, Lossless, false, Motoring)),
            (
                "|work|, friction",
                m(AbsoluteWork, Lossless, true, Motoring),
            ),
            (
                "positive work, friction, gear η both ways",
                m(PositiveWork, PowerEfficiency, true, BackDriven),
            ),
            (
                "Joule, lossless gear, no friction",
                m(lost, Lossless, false, Motoring),
            ),
            (
                "Joule, friction, gear η both ways, holding back-driven",
                m(lost, PowerEfficiency, true, BackDriven),
            ),
            (
                "Joule, friction, gear η both ways, holding motoring",
                m(lost, PowerEfficiency, true, Motoring),
            ),
            (
                "Joule, friction, load friction, holding back-driven",
                m(lost, LoadFriction, true, BackDriven),
            ),
            (
                "Joule, friction, load friction, holding motoring",
                m(lost, LoadFriction, true, Motoring),
            ),
            (
                "Joule, no friction, gear η both ways, holding back-driven",
                m(lost, PowerEfficiency, false, BackDriven),
            ),
            (
                "Joule, friction, load friction, holding motoring, regeneration",
                m(regen, LoadFriction, true, Motoring),
            ),
        ]
    }
}

/// The energy of one motion of the AwAS joint: main drive and stiffness drive (J).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ActuatorEnergy {
    /// The main drive's integrated flows.
    pub main: PowerFlows,
    /// The stiffness drive's integrated flows.
    pub stiffness: PowerFlows,
}

impl ActuatorEnergy {
    /// What the model charges for both drives.
    pub fn charged(&self) -> f64 {
        self.main.charged + self.stiffness.charged
    }
}

/// The stiffness drive's load at one instant: `(force, speed, load_friction)` of the spring
/// carriage (N, m/s, N).
///
/// # Errors
/// As [`StiffnessMechanism::lever_position`]; [`Error::NonFinite`] for a non-finite
/// `m.stiffness_rate`; [`Error::NonFiniteDerived`] on overflow.
pub fn carriage_load(mech: &StiffnessMechanism, m: &MotorState) -> Result<(f64, f64, f64)> {
    let rs = mech.lever_position(m.stiffness)?;
    ensure_finite("stiffness_rate", m.stiffness_rate)?;
    let rs_dot = m.stiffness_rate / (2.0 * (2.0 * mech.spring_constant * m.stiffness).sqrt());
    // P_s = f ṙ_s with f = ∂H̄/∂r_s = 2 k_s r_s sin²α (vsa-designs' Awas, tested against
    // StiffnessMechanism::power); carriage friction μ 2 k_s r_s |sin α|
    let s = (m.theta - m.q).sin();
    let force = 2.0 * mech.spring_constant * rs * s * s;
    let friction = mech.friction * 2.0 * mech.spring_constant * rs * s.abs();
    crate::error::ensure_finite_derived("carriage load", &[force, rs_dot, friction])?;
    Ok((force, rs_dot, friction))
}

/// The energy of `joint` on `[t0, t1]` (grid of step `dt`, trapezoidal rule) under each of
/// `models`: the main drive delivers `T_M` at `θ̇`, the stiffness drive moves the spring
/// carriage of `mech` (force, speed and carriage friction from [`carriage_load`]).
///
/// # Errors
/// [`Drive::validate`] errors; as [`TwoMassJoint::trajectory`] and [`carriage_load`].
#[allow(clippy::too_many_arguments)]
pub fn actuator_energy(
    joint: &TwoMassJoint,
    mech: &StiffnessMechanism,
    main: &Drive,
    stiff: &Drive,
    models: &[EnergyModel],
    t0: f64,
    t1: f64,
    dt: f64,
) -> Result<Vec<ActuatorEnergy>> {
    main.validate()?;
    stiff.validate()?;
    mech.validate()?;
    let traj = joint.trajectory(t0, t1, dt)?;
    let h = (t1 - t0) / (traj.len() - 1) as f64;
    let mut acc = vec![
        ActuatorEnergy {
            main: PowerFlows::default(),
            stiffness: PowerFlows::default(),
        };
        models.len()
    ];
    let mut prev: Option<Vec<(PowerFlows, PowerFlows)>> = None;
    for m in &traj {
        let (f, v, fr) = carriage_load(mech, m)?;
        let now: Vec<(PowerFlows, PowerFlows)> = models
            .iter()
            .map(|md| {
                (
                    main.flows(md, m.torque, m.theta_dot, 0.0),
                    stiff.flows(md, f, v, fr),
                )
            })
            .collect();
        if let Some(pr) = &prev {
            for (a, (p, n)) in acc.iter_mut().zip(pr.iter().zip(&now)) {
                a.main.axpy(h, &p.0, &n.0);
                a.stiffness.axpy(h, &p.1, &n.1);
            }
        }
        prev = Some(now);
    }
    for a in &acc {
        crate::error::ensure_finite_derived(
            "actuator energy",
            &[a.main.supplied, a.stiffness.supplied, a.charged()],
        )?;
    }
    Ok(acc)
}
