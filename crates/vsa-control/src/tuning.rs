//! Stiffness tuning of a two-mass VSA joint (report section 5.2, AwAS): the model (5.15), the
//! inverse dynamics of the motor (5.16), natural frequencies, and actuator energy models.

use std::f64::consts::{PI, TAU};

use vsa_designs::{Awas, AwasParams, Configuration, DualScalar, VsaDesign};

use crate::error::{
    Error, Result, ensure_finite, ensure_finite_derived, ensure_non_negative, ensure_positive,
};

/// Parameters of the two-mass model (5.15) (SI units, rotational).
///
/// ```text
/// I_M θ̈ + B_M θ̇ + K (θ − q) = T_M          motor side (θ: motor angle after the gearbox)
/// J_L q̈ + K (q − θ) = 0,  J_L = I_L + M L²   link side (q: link angle; B_L = 0, T_L = 0)
/// ```
/// The report's text swaps the names ("output position θ, motor position q") against its own
/// equations; we follow the equations (docs/errata/vsa-control.md).
///
/// # Examples
/// ```
/// let p = vsa_control::TwoMassParams::table_5_1();
/// approx::assert_relative_eq!(p.link_side_inertia(), 0.1 + 0.34 * 0.34, max_relative = 1e-15);
/// approx::assert_relative_eq!(p.link_natural_frequency(53.2).unwrap(), 2.5, max_relative = 1e-3);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TwoMassParams {
    /// Motor inertia including the gearbox, reflected to the joint, I_M (kg·m²).
    pub motor_inertia: f64,
    /// Link inertia I_L (kg·m²).
    pub link_inertia: f64,
    /// Load mass M (kg).
    pub load_mass: f64,
    /// Load distance L from the joint axis (m).
    pub load_distance: f64,
    /// Motor-side viscous friction B_M (N·m·s/rad).
    pub motor_damping: f64,
}

impl TwoMassParams {
    /// Validated parameters.
    ///
    /// # Errors
    /// [`Error::NonPositive`] for a non-positive inertia, [`Error::Negative`] for a negative
    /// mass, distance or damping, [`Error::NonFinite`]; [`Error::NonFiniteDerived`] if
    /// `J_L = I_L + M L²` overflows.
    pub fn new(
        motor_inertia: f64,
        link_inertia: f64,
        load_mass: f64,
        load_distance: f64,
        motor_damping: f64,
    ) -> Result<Self> {
        let p = Self {
            motor_inertia: ensure_positive("motor_inertia", motor_inertia)?,
            link_inertia: ensure_positive("link_inertia", link_inertia)?,
            load_mass: ensure_non_negative("load_mass", load_mass)?,
            load_distance: ensure_non_negative("load_distance", load_distance)?,
            motor_damping: ensure_non_negative("motor_damping", motor_damping)?,
        };
        p.validate()?;
        Ok(p)
    }

    /// Checks the (public) fields as [`Self::new`] does, and that `J_L = I_L + M L²` is finite.
    /// Every method that computes with the parameters calls it first.
    ///
    /// # Errors
    /// As [`Self::new`]; [`Error::NonFiniteDerived`] if `J_L` overflows.
    pub fn validate(&self) -> Result<()> {
        ensure_positive("motor_inertia", self.motor_inertia)?;
        ensure_positive("link_inertia", self.link_inertia)?;
        ensure_non_negative("load_mass", self.load_mass)?;
        ensure_non_negative("load_distance", self.load_distance)?;
        ensure_non_negative("motor_damping", self.motor_damping)?;
        ensure_finite_derived("J_L = I_L + M L²", &[self.link_side_inertia()])
    }

    /// Table 5.1: I_M = 0.35, I_L = 0.1 kg·m², M = 1 kg, L = 0.34 m. B_M is not given; the
    /// preset takes B_M = 0 (the pure mechanical model), see [`Self::with_motor_damping`].
    pub fn table_5_1() -> Self {
        Self {
            motor_inertia: 0.35,
            link_inertia: 0.1,
            load_mass: 1.0,
            load_distance: 0.34,
            motor_damping: 0.0,
        }
    }

    /// The same with motor friction `b` (N·m·s/rad).
    ///
    /// # Errors
    /// [`Error::Negative`] / [`Error::NonFinite`].
    pub fn with_motor_damping(mut self, b: f64) -> Result<Self> {
        self.motor_damping = ensure_non_negative("motor_damping", b)?;
        Ok(self)
    }

    /// `J_L = I_L + M L²` (kg·m²). Plain arithmetic on the public fields ([`Self::validate`]
    /// checks that it is finite).
    pub fn link_side_inertia(&self) -> f64 {
        self.link_inertia + self.load_mass * self.load_distance * self.load_distance
    }

    /// Link natural frequency with the motor held, `f = √(K/J_L)/(2π)` (Hz).
    ///
    /// # Errors
    /// [`Error::NonPositive`] / [`Error::NonFinite`] for a bad `K`; [`Self::validate`] errors;
    /// [`Error::NonFiniteDerived`] if the result overflows.
    pub fn link_natural_frequency(&self, stiffness: f64) -> Result<f64> {
        self.validate()?;
        ensure_positive("stiffness", stiffness)?;
        let f = (stiffness / self.link_side_inertia()).sqrt() / TAU;
        ensure_finite_derived("link natural frequency", &[f])?;
        Ok(f)
    }

    /// Natural frequency of the free two-mass system (T_M = 0, B_M = 0),
    /// `f = √(K (1/I_M + 1/J_L))/(2π)` (Hz).
    ///
    /// # Errors
    /// [`Error::NonPositive`] / [`Error::NonFinite`] for a bad `K`; [`Self::validate`] errors;
    /// [`Error::NonFiniteDerived`] if the result overflows.
    pub fn coupled_natural_frequency(&self, stiffness: f64) -> Result<f64> {
        self.validate()?;
        ensure_positive("stiffness", stiffness)?;
        let inv = 1.0 / self.motor_inertia + 1.0 / self.link_side_inertia();
        let f = (stiffness * inv).sqrt() / TAU;
        ensure_finite_derived("coupled natural frequency", &[f])?;
        Ok(f)
    }

    /// Stiffness whose link natural frequency is `f`: `K = 4π² f² J_L` (N·m/rad).
    ///
    /// # Errors
    /// [`Error::NonPositive`] / [`Error::NonFinite`] for a bad `f`; [`Self::validate`] errors;
    /// [`Error::NonFiniteDerived`] if `K` overflows.
    pub fn stiffness_for_link_frequency(&self, f: f64) -> Result<f64> {
        self.validate()?;
        ensure_positive("frequency", f)?;
        let k = 4.0 * PI * PI * f * f * self.link_side_inertia();
        ensure_finite_derived("stiffness 4π² f² J_L", &[k])?;
        Ok(k)
    }
}

/// The link reference of section 5.2.3 (rad).
///
/// ```text
/// Sine:  q = A sin(2π f t)                                            (5.17)
/// Chirp: f(t) = f₁ + (f₀ − f₁)(1 + cos(π t/T))/2   (smooth, ḟ = 0 at both ends)
///        q = A sin φ(t),  φ(t) = 2π ∫₀ᵗ f = 2π [f₁ t + (f₀ − f₁)(t + (T/π) sin(π t/T))/2]
/// ```
/// The report says only "starts at 3 Hz and smoothly decreases to 2 Hz within 10 s"; the
/// raised-cosine profile is our choice (docs/models/vsa-control.md).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum LinkReference {
    /// Fixed frequency.
    Sine {
        /// Amplitude A (rad).
        amplitude: f64,
        /// Frequency (Hz).
        frequency: f64,
    },
    /// Smoothly varying frequency from `f_start` to `f_end` over `duration`, then constant.
    Chirp {
        /// Amplitude A (rad).
        amplitude: f64,
        /// Initial frequency f₀ (Hz).
        f_start: f64,
        /// Final frequency f₁ (Hz).
        f_end: f64,
        /// Duration T (s).
        duration: f64,
    },
}

impl LinkReference {
    /// A validated sine.
    ///
    /// # Errors
    /// [`Error::NonPositive`] / [`Error::NonFinite`].
    pub fn sine(amplitude: f64, frequency: f64) -> Result<Self> {
        Ok(Self::Sine {
            amplitude: ensure_positive("amplitude", amplitude)?,
            frequency: ensure_positive("frequency", frequency)?,
        })
    }

    /// A validated chirp.
    ///
    /// # Errors
    /// [`Error::NonPositive`] / [`Error::NonFinite`].
    pub fn chirp(amplitude: f64, f_start: f64, f_end: f64, duration: f64) -> Result<Self> {
        Ok(Self::Chirp {
            amplitude: ensure_positive("amplitude", amplitude)?,
            f_start: ensure_positive("f_start", f_start)?,
            f_end: ensure_positive("f_end", f_end)?,
            duration: ensure_positive("duration", duration)?,
        })
    }

    /// Checks the fields of either variant (they are public) as [`Self::sine`] /
    /// [`Self::chirp`] do.
    ///
    /// # Errors
    /// [`Error::NonPositive`] / [`Error::NonFinite`].
    pub fn validate(&self) -> Result<()> {
        match *self {
            Self::Sine {
                amplitude,
                frequency,
            } => Self::sine(amplitude, frequency).map(|_| ()),
            Self::Chirp {
                amplitude,
                f_start,
                f_end,
                duration,
            } => Self::chirp(amplitude, f_start, f_end, duration).map(|_| ()),
        }
    }

    /// Section 5.2.3, first experiment: A = 0.2 rad at 2.5 Hz.
    pub fn report_fixed() -> Self {
        Self::Sine {
            amplitude: 0.2,
            frequency: 2.5,
        }
    }

    /// Section 5.2.3, Figure 5.12: A = 0.2 rad, 3 Hz → 2 Hz in 10 s.
    pub fn report_chirp() -> Self {
        Self::Chirp {
            amplitude: 0.2,
            f_start: 3.0,
            f_end: 2.0,
            duration: 10.0,
        }
    }

    /// Instantaneous frequency f(t) (Hz).
    ///
    /// This and the other generic methods below are plain closed forms (no error path):
    /// finite for a [validated](Self::validate) reference at finite `t` unless a product
    /// overflows (±∞/NaN then propagate; [`TwoMassJoint::inverse_dynamics`] checks its results).
    pub fn frequency<D: DualScalar>(&self, t: D) -> D {
        match *self {
            Self::Sine { frequency, .. } => D::from(frequency),
            Self::Chirp {
                f_start,
                f_end,
                duration,
                ..
            } => {
                if t.re() >= duration {
                    D::from(f_end)
                } else {
                    (t * (PI / duration)).cos() * (0.5 * (f_start - f_end))
                        + 0.5 * (f_start + f_end)
                }
            }
        }
    }

    /// Phase φ(t) = 2π ∫₀ᵗ f (rad).
    pub fn phase<D: DualScalar>(&self, t: D) -> D {
        match *self {
            Self::Sine { frequency, .. } => t * (TAU * frequency),
            Self::Chirp {
                f_start,
                f_end,
                duration,
                ..
            } => {
                let d = f_start - f_end;
                if t.re() >= duration {
                    let end = TAU * (f_end * duration + 0.5 * d * duration);
                    (t - duration) * (TAU * f_end) + end
                } else {
                    (t * f_end + (t + (t * (PI / duration)).sin() * (duration / PI)) * (0.5 * d))
                        * TAU
                }
            }
        }
    }

    /// Amplitude A (rad).
    pub fn amplitude(&self) -> f64 {
        match *self {
            Self::Sine { amplitude, .. } | Self::Chirp { amplitude, .. } => amplitude,
        }
    }

    /// Link position q(t) (rad), generic so that all derivatives are exact.
    pub fn position<D: DualScalar>(&self, t: D) -> D {
        self.phase(t).sin() * self.amplitude()
    }

    /// Link acceleration q̈(t) = A (φ̈ cos φ − φ̇² sin φ) (rad/s²), generic.
    pub fn acceleration<D: DualScalar>(&self, t: D) -> D {
        let phi = self.phase(t);
        let w = self.frequency(t) * TAU;
        let wdot = match *self {
            Self::Sine { .. } => D::from(0.0),
            Self::Chirp {
                f_start,
                f_end,
                duration,
                ..
            } => {
                if t.re() >= duration {
                    D::from(0.0)
                } else {
                    (t * (PI / duration)).sin() * (-TAU * 0.5 * (f_start - f_end) * PI / duration)
                }
            }
        };
        (wdot * phi.cos() - w * w * phi.sin()) * self.amplitude()
    }
}

/// How the joint stiffness K(t) is set during a motion.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum StiffnessSchedule {
    /// A constant stiffness (N·m/rad).
    Fixed(f64),
    /// Continuously tuned so that the link natural frequency equals the reference frequency:
    /// `K(t) = 4π² f(t)² J_L` (section 5.2.3, second strategy).
    TunedToLink,
}

/// The motor motion that makes the link follow the reference, at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MotorState {
    /// Time (s).
    pub t: f64,
    /// Link angle q (rad).
    pub q: f64,
    /// Link velocity (rad/s).
    pub q_dot: f64,
    /// Motor angle θ (rad).
    pub theta: f64,
    /// Motor velocity (rad/s).
    pub theta_dot: f64,
    /// Motor acceleration (rad/s²).
    pub theta_ddot: f64,
    /// Stiffness K (N·m/rad).
    pub stiffness: f64,
    /// Its rate K̇ (N·m/(rad·s)).
    pub stiffness_rate: f64,
    /// Motor torque T_M (N·m, joint side).
    pub torque: f64,
}

impl MotorState {
    /// Mechanical motor power T_M θ̇ (W); plain product of the (public) fields.
    pub fn power(&self) -> f64 {
        self.torque * self.theta_dot
    }
}

/// The two-mass joint driven along a reference with a stiffness schedule.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TwoMassJoint {
    /// The parameters.
    pub params: TwoMassParams,
    /// The link reference.
    pub reference: LinkReference,
    /// The stiffness schedule.
    pub schedule: StiffnessSchedule,
}

impl TwoMassJoint {
    /// Checks the parameters, the reference and a fixed stiffness (finite, `> 0`).
    ///
    /// # Errors
    /// [`TwoMassParams::validate`], [`LinkReference::validate`] errors;
    /// [`Error::NonPositive`] / [`Error::NonFinite`] for a bad [`StiffnessSchedule::Fixed`].
    pub fn validate(&self) -> Result<()> {
        self.params.validate()?;
        self.reference.validate()?;
        if let StiffnessSchedule::Fixed(k) = self.schedule {
            ensure_positive("stiffness", k)?;
        }
        Ok(())
    }

    /// K(t), generic (plain closed form, see [`LinkReference::frequency`]).
    pub fn stiffness<D: DualScalar>(&self, t: D) -> D {
        match self.schedule {
            StiffnessSchedule::Fixed(k) => D::from(k),
            StiffnessSchedule::TunedToLink => {
                let f = self.reference.frequency(t);
                f * f * (4.0 * PI * PI * self.params.link_side_inertia())
            }
        }
    }

    /// Motor angle from the link equation, `θ = q + J_L q̈ / K` (the corrected (5.16)), generic
    /// (plain closed form, see [`LinkReference::frequency`]).
    pub fn motor_angle<D: DualScalar>(&self, t: D) -> D {
        let jl = self.params.link_side_inertia();
        self.reference.position(t) + self.reference.acceleration(t) * jl / self.stiffness(t)
    }

    /// Inverse dynamics at time `t`: θ, θ̇, θ̈ exactly (forward-mode autodiff of the closed
    /// form), and `T_M = I_M θ̈ + B_M θ̇ + K (θ − q)`.
    ///
    /// # Errors
    /// [`Self::validate`] errors; [`Error::NonPositive`] if the stiffness is not positive;
    /// [`Error::NonFinite`] for a non-finite `t`; [`Error::NonFiniteDerived`] if a component
    /// of the motor state overflows.
    pub fn inverse_dynamics(&self, t: f64) -> Result<MotorState> {
        self.validate()?;
        ensure_finite("t", t)?;
        let (k, k_dot) = num_dual::first_derivative(|x| self.stiffness(x), t);
        ensure_positive("stiffness", k)?;
        let (theta, theta_dot, theta_ddot) =
            num_dual::second_derivative(|x| self.motor_angle(x), t);
        let (q, q_dot) = num_dual::first_derivative(|x| self.reference.position(x), t);
        let p = &self.params;
        let torque = p.motor_inertia * theta_ddot + p.motor_damping * theta_dot + k * (theta - q);
        ensure_finite_derived(
            "motor state",
            &[q, q_dot, theta, theta_dot, theta_ddot, k, k_dot, torque],
        )?;
        Ok(MotorState {
            t,
            q,
            q_dot,
            theta,
            theta_dot,
            theta_ddot,
            stiffness: k,
            stiffness_rate: k_dot,
            torque,
        })
    }

    /// The motor motion on `[t0, t1]` sampled every `dt` (s), both ends included.
    ///
    /// # Errors
    /// [`Error::InvalidRange`] unless `t0 < t1`; [`Error::NonPositive`] for `dt`;
    /// [`Error::TooLarge`] for more than [`TRAJECTORY_MAX_POINTS`] points (also when
    /// `t1 − t0` overflows); as [`Self::inverse_dynamics`].
    pub fn trajectory(&self, t0: f64, t1: f64, dt: f64) -> Result<Vec<MotorState>> {
        ensure_finite("t0", t0)?;
        ensure_finite("t1", t1)?;
        ensure_positive("dt", dt)?;
        if t0 >= t1 {
            return Err(Error::InvalidRange {
                name: "time",
                min: t0,
                max: t1,
            });
        }
        let steps = ((t1 - t0) / dt).ceil();
        if steps.is_nan() || steps > TRAJECTORY_MAX_POINTS as f64 {
            return Err(Error::TooLarge {
                name: "trajectory points (t1 − t0) / dt",
                requested: steps as usize, // saturating
                max: TRAJECTORY_MAX_POINTS,
            });
        }
        // at least one step (the ratio underflows to 0 for a subnormal t1 − t0)
        let n = (steps as usize).max(1);
        (0..=n)
            .map(|i| self.inverse_dynamics(t0 + (t1 - t0) * i as f64 / n as f64))
            .collect()
    }
}

/// Largest number of points of [`TwoMassJoint::trajectory`], [`motion_energy`] and
/// [`track_link`] (the report's runs use 10⁵); beyond it the request is a typed
/// [`Error::TooLarge`] instead of an allocation failure or an effectively endless loop.
pub const TRAJECTORY_MAX_POINTS: usize = 10_000_000;

/// Whether a DC drive recovers the energy of negative electrical power.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Regeneration {
    /// Negative electrical power is returned to the supply (counted negative).
    Recovered,
    /// Negative electrical power is dissipated (braking resistor): consumption `∫ max(P_el, 0)`.
    Lost,
}

/// A DC motor with gearbox driving the joint (joint-side torque T, speed ω):
///
/// ```text
/// ω_m = N ω,   τ_m = T/(N η) when motoring (T ω ≥ 0),  τ_m = T η / N when back-driven
/// i = τ_m / k_t,   P_el = R i² + k_t i ω_m        (k_e = k_t in SI units)
/// ```
///
/// # Examples
/// ```
/// use vsa_control::{DcMotor, Regeneration};
/// let m = DcMotor::new(1.0, 0.1, 10.0, 1.0, Regeneration::Recovered).unwrap();
/// // holding torque: copper loss only, (1 N·m / 10 / 0.1)² · 1 Ω = 1 W
/// approx::assert_relative_eq!(m.electrical_power(1.0, 0.0), 1.0, max_relative = 1e-12);
/// // lossless gear: P_el = R i² + T ω
/// approx::assert_relative_eq!(m.electrical_power(1.0, 2.0), 3.0, max_relative = 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DcMotor {
    /// Winding resistance R (Ω).
    pub resistance: f64,
    /// Torque constant k_t (N·m/A).
    pub torque_constant: f64,
    /// Gear ratio N (motor turns per joint turn).
    pub gear_ratio: f64,
    /// Gear efficiency η ∈ (0, 1].
    pub gear_efficiency: f64,
    /// Regeneration.
    pub regeneration: Regeneration,
}

impl DcMotor {
    /// Validated motor.
    ///
    /// # Errors
    /// [`Error::NonPositive`] / [`Error::NonFinite`]; [`Error::OutOfRange`] for η > 1.
    pub fn new(
        resistance: f64,
        torque_constant: f64,
        gear_ratio: f64,
        gear_efficiency: f64,
        regeneration: Regeneration,
    ) -> Result<Self> {
        let m = Self {
            resistance,
            torque_constant,
            gear_ratio,
            gear_efficiency,
            regeneration,
        };
        m.validate()?;
        Ok(m)
    }

    /// Checks the (public) fields as [`Self::new`] does; [`motion_energy`] calls it.
    ///
    /// # Errors
    /// As [`Self::new`].
    pub fn validate(&self) -> Result<()> {
        ensure_positive("gear_efficiency", self.gear_efficiency)?;
        if self.gear_efficiency > 1.0 {
            return Err(Error::OutOfRange {
                name: "gear_efficiency",
                value: self.gear_efficiency,
                min: 0.0,
                max: 1.0,
            });
        }
        ensure_positive("resistance", self.resistance)?;
        ensure_positive("torque_constant", self.torque_constant)?;
        ensure_positive("gear_ratio", self.gear_ratio)?;
        Ok(())
    }

    /// Assumed main drive of the AwAS set-up (docs/models/vsa-control.md): a 150 W class
    /// brushed DC motor (R = 1.16 Ω, k_t = 0.0603 N·m/A, rotor 134 g·cm²) behind a 160:1
    /// harmonic drive of efficiency 0.8; N = 160 is inferred from Table 5.1's
    /// I_M = 0.35 kg·m² ≈ 134e-7 · 160². The report names no motor.
    pub fn assumed_awas_main(regeneration: Regeneration) -> Self {
        Self {
            resistance: 1.16,
            torque_constant: 0.0603,
            gear_ratio: 160.0,
            gear_efficiency: 0.8,
            regeneration,
        }
    }

    /// Electrical power P_el (W) for joint-side torque `torque` (N·m) and speed `speed` (rad/s).
    ///
    /// Plain arithmetic (no error path): finite for a [validated](Self::validate) motor and
    /// finite arguments unless the copper loss `R i²` overflows; non-finite input propagates.
    pub fn electrical_power(&self, torque: f64, speed: f64) -> f64 {
        let motor_torque = if torque * speed >= 0.0 {
            torque / (self.gear_ratio * self.gear_efficiency)
        } else {
            torque * self.gear_efficiency / self.gear_ratio
        };
        let i = motor_torque / self.torque_constant;
        self.resistance * i * i + self.torque_constant * i * self.gear_ratio * speed
    }

    /// Power drawn from the supply under the regeneration rule (W); as
    /// [`Self::electrical_power`].
    pub fn supply_power(&self, torque: f64, speed: f64) -> f64 {
        let p = self.electrical_power(torque, speed);
        match self.regeneration {
            Regeneration::Recovered => p,
            Regeneration::Lost => p.max(0.0),
        }
    }
}

/// The stiffness actuator of AwAS: the springs slide along the lever (position `r_s`) and
/// `K = 2 k_s r_s² cos 2α` (design II of vsa-designs, α = θ − q the spring deflection angle).
///
/// ```text
/// r_s(t) = √(K(t) / (2 k_s))                 (small-deflection inverse, cos 2α ≈ 1)
/// P_s = (∂H̄/∂r_s) ṙ_s = 2 k_s r_s sin²α ṙ_s  (power into the springs, from vsa-designs' Awas)
/// P_f = μ · 2 k_s r_s |sin α| · |ṙ_s|         (sliding friction under the net spring load)
/// consumption = ∫ (|P_s| + P_f) / η_s dt     (negative work lost)
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct StiffnessMechanism {
    /// Spring constant of each of the two springs k_s (N/m).
    pub spring_constant: f64,
    /// Friction coefficient μ of the spring carriage (dimensionless).
    pub friction: f64,
    /// Efficiency η_s of the stiffness drive (ball screw and motor) ∈ (0, 1].
    pub efficiency: f64,
}

impl StiffnessMechanism {
    /// Validated mechanism.
    ///
    /// # Errors
    /// [`Error::NonPositive`] / [`Error::Negative`] / [`Error::NonFinite`]; [`Error::OutOfRange`]
    /// for η_s > 1.
    pub fn new(spring_constant: f64, friction: f64, efficiency: f64) -> Result<Self> {
        let m = Self {
            spring_constant,
            friction,
            efficiency,
        };
        m.validate()?;
        Ok(m)
    }

    /// Checks the (public) fields as [`Self::new`] does; [`Self::power`] and
    /// [`Self::lever_position`] call it.
    ///
    /// # Errors
    /// As [`Self::new`].
    pub fn validate(&self) -> Result<()> {
        ensure_positive("efficiency", self.efficiency)?;
        if self.efficiency > 1.0 {
            return Err(Error::OutOfRange {
                name: "efficiency",
                value: self.efficiency,
                min: 0.0,
                max: 1.0,
            });
        }
        ensure_positive("spring_constant", self.spring_constant)?;
        ensure_non_negative("friction", self.friction)?;
        Ok(())
    }

    /// Assumed AwAS values (docs/models/vsa-control.md): k_s = 77 kN/m per spring (so that
    /// 30–70 N·m/rad needs r_s = 14–21 mm on a lever of ~0.1 m), μ = 0.05, η_s = 0.5.
    pub fn assumed_awas() -> Self {
        Self {
            spring_constant: 77_000.0,
            friction: 0.05,
            efficiency: 0.5,
        }
    }

    /// Lever position `r_s = √(K/(2 k_s))` (m) for stiffness `K`.
    ///
    /// # Errors
    /// [`Error::NonPositive`] / [`Error::NonFinite`] for a bad `K`; [`Self::validate`] errors;
    /// [`Error::NonFiniteDerived`] if `K/(2 k_s)` overflows.
    pub fn lever_position(&self, stiffness: f64) -> Result<f64> {
        self.validate()?;
        ensure_positive("stiffness", stiffness)?;
        let rs = (stiffness / (2.0 * self.spring_constant)).sqrt();
        ensure_finite_derived("lever position", &[rs])?;
        Ok(rs)
    }

    /// `(P_s, P_f)` (W) at one instant of a motion: spring power and friction loss of the
    /// stiffness drive. `P_s` comes from vsa-designs' [`Awas`] model (τ₁ = −∂H̄/∂r_s).
    ///
    /// # Errors
    /// As [`Self::lever_position`]; design errors; [`Error::NonFinite`] for a non-finite
    /// `m.stiffness_rate` (the fields of [`MotorState`] are public); [`Error::NonFiniteDerived`]
    /// if a power overflows.
    pub fn power(&self, m: &MotorState) -> Result<(f64, f64)> {
        let rs = self.lever_position(m.stiffness)?;
        ensure_finite("stiffness_rate", m.stiffness_rate)?;
        let rs_dot = m.stiffness_rate / (2.0 * (2.0 * self.spring_constant * m.stiffness).sqrt());
        let design = Awas::new(AwasParams {
            spring_constant: self.spring_constant,
            rest_state: 1.0,
        })?;
        // AwAS kinematics: α = q2 − r with q2 the motor angle, r the link angle
        let c = Configuration::new(&[rs, m.theta], m.q)?;
        let e = design.evaluate(&c)?;
        let p_s = -e.tau[0] * rs_dot;
        let alpha = m.theta - m.q;
        let p_f =
            self.friction * 2.0 * self.spring_constant * rs * alpha.sin().abs() * rs_dot.abs();
        ensure_finite_derived("stiffness drive power", &[p_s, p_f])?;
        Ok((p_s, p_f))
    }
}

/// Energies of one motion (J).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MotionEnergy {
    /// Duration (s).
    pub duration: f64,
    /// Main motor, mechanical, negative work lost: ∫|T_M θ̇| dt.
    pub motor_abs_work: f64,
    /// Main motor, mechanical positive work ∫max(T_M θ̇, 0) dt.
    pub motor_positive_work: f64,
    /// Main motor, DC model without regeneration.
    pub motor_electrical: f64,
    /// Main motor, DC model with regeneration.
    pub motor_electrical_regen: f64,
    /// Stiffness actuator, spring work ∫|P_s| dt.
    pub stiffness_abs_work: f64,
    /// Stiffness actuator consumption ∫(|P_s| + P_f)/η_s dt.
    pub stiffness_consumption: f64,
    /// Motor amplitude max |θ| (rad).
    pub motor_amplitude: f64,
}

impl MotionEnergy {
    /// Total consumption under the DC model without regeneration plus the stiffness actuator
    /// (a plain sum of the public fields; finite for a [`motion_energy`] result unless it
    /// overflows).
    pub fn total_consumption(&self) -> f64 {
        self.motor_electrical + self.stiffness_consumption
    }

    /// Total mechanical measure (negative work lost), main and stiffness actuators (a plain sum,
    /// as [`Self::total_consumption`]).
    pub fn total_mechanical(&self) -> f64 {
        self.motor_abs_work + self.stiffness_abs_work
    }
}

/// Energies of `joint` on `[t0, t1]` by the composite trapezoidal rule on a grid of step `dt`.
///
/// # Errors
/// [`DcMotor::validate`] errors; as [`TwoMassJoint::trajectory`] and
/// [`StiffnessMechanism::power`]; [`Error::NonFiniteDerived`] if an energy overflows.
///
/// # Examples
/// At the link natural frequency the motor stands still: no mechanical work.
/// ```
/// use vsa_control::*;
/// let p = TwoMassParams::table_5_1();
/// let k = p.stiffness_for_link_frequency(2.5).unwrap();
/// let joint = TwoMassJoint { params: p, reference: LinkReference::report_fixed(),
///                            schedule: StiffnessSchedule::Fixed(k) };
/// let e = motion_energy(&joint, &DcMotor::assumed_awas_main(Regeneration::Lost),
///                       &StiffnessMechanism::assumed_awas(), 0.0, 0.4, 1e-4).unwrap();
/// assert!(e.motor_abs_work < 1e-9 && e.motor_amplitude < 1e-12);
/// assert!(e.motor_electrical > 0.0); // but the holding torque costs copper losses
/// ```
pub fn motion_energy(
    joint: &TwoMassJoint,
    motor: &DcMotor,
    mechanism: &StiffnessMechanism,
    t0: f64,
    t1: f64,
    dt: f64,
) -> Result<MotionEnergy> {
    motor.validate()?;
    mechanism.validate()?;
    let traj = joint.trajectory(t0, t1, dt)?;
    let mut acc = [0.0; 6];
    let mut prev: Option<[f64; 6]> = None;
    let h = (t1 - t0) / (traj.len() - 1) as f64;
    let mut amp = 0.0_f64;
    let mut regen = *motor;
    regen.regeneration = Regeneration::Recovered;
    let mut lost = *motor;
    lost.regeneration = Regeneration::Lost;
    for m in &traj {
        amp = amp.max(m.theta.abs());
        let p = m.power();
        let (ps, pf) = mechanism.power(m)?;
        let now = [
            p.abs(),
            p.max(0.0),
            lost.supply_power(m.torque, m.theta_dot),
            regen.supply_power(m.torque, m.theta_dot),
            ps.abs(),
            (ps.abs() + pf) / mechanism.efficiency,
        ];
        if let Some(pr) = prev {
            for i in 0..6 {
                acc[i] += 0.5 * h * (pr[i] + now[i]);
            }
        }
        prev = Some(now);
    }
    ensure_finite_derived("motion energy", &acc)?;
    Ok(MotionEnergy {
        duration: t1 - t0,
        motor_abs_work: acc[0],
        motor_positive_work: acc[1],
        motor_electrical: acc[2],
        motor_electrical_regen: acc[3],
        stiffness_abs_work: acc[4],
        stiffness_consumption: acc[5],
        motor_amplitude: amp,
    })
}

/// Relative residual at which [`track_link`]'s Newton iteration stops (of `|F| + 1` and
/// `|K|`): 1e-12, a few hundred ulps of the autodiff-evaluated force and stiffness.
pub const TRACK_RTOL: f64 = 1e-12;
/// Newton iterations allowed per time step of [`track_link`] (quadratic convergence from the
/// previous step's solution needs 3–5).
pub const TRACK_MAX_NEWTON: usize = 30;

/// Which stiffness [`track_link`] holds at the scheduled value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum StiffnessDefinition {
    /// The local apparent stiffness `K(q, r) = −∂F/∂r` at the current deflection.
    Local,
    /// The stiffness at the equilibrium `r₀(q)` (`F(q, r₀) = 0`), `K(q, r₀(q))`: the spring
    /// constant of the linear model (5.15). Differs from `Local` for designs whose stiffness
    /// depends on the deflection (AwAS: `K = 2k q1² cos 2α`).
    AtEquilibrium,
}

/// `(K(q, r₀), ∂/∂q K(q, r₀(q)))` at the equilibrium `r₀` of `q` (Newton in r from `r_guess`),
/// using `dr₀/dq = V/K` and `∂K/∂r = ∂³H̄/∂r³` (exact, third-order forward autodiff).
fn equilibrium_stiffness<D: VsaDesign>(
    design: &D,
    q: &[f64],
    r_guess: f64,
    t: f64,
) -> Result<(f64, nalgebra::Vector2<f64>, f64)> {
    let mut r0 = r_guess;
    let mut residual = f64::INFINITY;
    for _ in 0..TRACK_MAX_NEWTON {
        let e = design.evaluate(&Configuration::new(q, r0)?)?;
        let step = e.force / e.stiffness; // F(r0 + δ) ≈ F − K δ
        residual = e.force;
        r0 += step;
        if step.abs() <= TRACK_RTOL * (1.0 + r0.abs()) {
            let e = design.evaluate(&Configuration::new(q, r0)?)?;
            let qd: Vec<num_dual::Dual3_64> =
                q.iter().map(|&x| num_dual::Dual3_64::from(x)).collect();
            let (_, _, _, dk_dr) =
                num_dual::third_derivative(|r| design.composed_energy(&qd, r), r0);
            let g = nalgebra::Vector2::new(
                e.stiffness_gradient_q[0] + dk_dr * e.force_gradient_q[0] / e.stiffness,
                e.stiffness_gradient_q[1] + dk_dr * e.force_gradient_q[1] / e.stiffness,
            );
            ensure_finite_derived("K(q, r₀) and its gradient", &[dk_dr, g[0], g[1]])?;
            return Ok((e.stiffness, g, r0));
        }
    }
    Err(Error::NoConvergence {
        what: "equilibrium position",
        t,
        residual,
    })
}

type RawTrack = (f64, nalgebra::Vector2<f64>, f64, f64, Vec<f64>);

/// One instant of a VSA design driving the link: the internal configuration q that realises
/// the link motion and the scheduled stiffness, and the power of each internal actuator.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TrackPoint {
    /// Time (s).
    pub t: f64,
    /// Internal configuration q.
    pub q: Vec<f64>,
    /// Internal velocities q̇ (central differences of q(t); one-sided at the ends).
    pub q_dot: Vec<f64>,
    /// Output force F = J_L r̈ (N·m).
    pub force: f64,
    /// Stiffness K (N·m/rad).
    pub stiffness: f64,
    /// Power of each internal actuator into the springs, −τ_i q̇_i (W).
    pub power: Vec<f64>,
}

/// The motion of a massless-actuator VSA design driving the link inertia `J_L` along
/// `joint.reference` with stiffness `joint.schedule` (the section 5.2 strategy, for any design):
///
/// ```text
/// F(q, r(t)) = J_L r̈(t),   K(q, r(t)) = K_d(t)      solved for q(t) ∈ ℝ² by Newton,
/// Jacobian [V; ∂K/∂q] (exact, from vsa-designs), started at `q0` and continued in time
/// ```
/// (with [`StiffnessDefinition::AtEquilibrium`] the second equation is `K(q, r₀(q)) = K_d(t)`).
/// The motor inertia `I_M` of (5.15) is not part of this model (the designs of chapter 3 are
/// massless). Returns the points on the grid `t_k = k·dt`, `0 ≤ t_k ≤ t_end`.
///
/// # Errors
/// [`TwoMassJoint::validate`] errors; [`Error::NonFinite`] for a non-finite `q0`;
/// [`Error::NoConvergence`] if Newton fails (at most [`TRACK_MAX_NEWTON`] iterations per grid
/// point; e.g. the demanded (F, K) is outside the design's range); design domain errors;
/// [`Error::NonPositive`] for bad `dt`, `t_end`; [`Error::InvalidRange`] if the grid has a single
/// point (`t_end < dt/2`: no velocity can be differenced); [`Error::TooLarge`] beyond
/// [`TRAJECTORY_MAX_POINTS`] points; [`Error::NonFiniteDerived`] if a velocity or power
/// overflows.
///
/// # Panics
/// If the design does not have exactly two internal degrees of freedom, or `q0` has the wrong
/// length.
#[track_caller]
pub fn track_link<D: VsaDesign>(
    design: &D,
    joint: &TwoMassJoint,
    definition: StiffnessDefinition,
    q0: &[f64],
    t_end: f64,
    dt: f64,
) -> Result<Vec<TrackPoint>> {
    assert_eq!(design.dims().dof, 2, "track_link needs n = 2");
    assert_eq!(q0.len(), 2, "q0 has the wrong length");
    joint.validate()?;
    for &v in q0 {
        ensure_finite("q0", v)?;
    }
    ensure_positive("t_end", t_end)?;
    ensure_positive("dt", dt)?;
    let jl = joint.params.link_side_inertia();
    let ratio = (t_end / dt).round();
    if ratio > TRAJECTORY_MAX_POINTS as f64 {
        return Err(Error::TooLarge {
            name: "track_link points t_end / dt",
            requested: ratio as usize, // saturating
            max: TRAJECTORY_MAX_POINTS,
        });
    }
    if ratio < 1.0 {
        // one grid point: q̇ = Δq/Δt would be 0/0
        return Err(Error::InvalidRange {
            name: "track_link time grid [0, t_end] (t_end < dt/2)",
            min: 0.0,
            max: t_end,
        });
    }
    let n = ratio as usize;
    let mut q = nalgebra::Vector2::new(q0[0], q0[1]);
    // (t, q, F, K, τ) per grid point
    let mut raw: Vec<RawTrack> = Vec::with_capacity(n + 1);
    for k in 0..=n {
        let t = k as f64 * dt;
        let r = joint.reference.position(t);
        let f_req = jl * joint.reference.acceleration(t);
        let k_req: f64 = joint.stiffness(t);
        let mut converged = false;
        let mut residual = f64::INFINITY;
        let mut r0 = r;
        for _ in 0..TRACK_MAX_NEWTON {
            let e = design.evaluate(&Configuration::new(q.as_slice(), r)?)?;
            let (k_now, k_grad) = match definition {
                StiffnessDefinition::Local => (
                    e.stiffness,
                    nalgebra::Vector2::new(e.stiffness_gradient_q[0], e.stiffness_gradient_q[1]),
                ),
                StiffnessDefinition::AtEquilibrium => {
                    let (k, g, r_eq) = equilibrium_stiffness(design, q.as_slice(), r0, t)?;
                    r0 = r_eq;
                    (k, g)
                }
            };
            let res = nalgebra::Vector2::new(e.force - f_req, k_now - k_req);
            residual = (res[0] / (f_req.abs() + 1.0))
                .abs()
                .max((res[1] / k_req.abs()).abs());
            if residual <= TRACK_RTOL {
                converged = true;
                break;
            }
            let jac = nalgebra::Matrix2::new(
                e.force_gradient_q[0],
                e.force_gradient_q[1],
                k_grad[0],
                k_grad[1],
            );
            let Some(step) = jac.lu().solve(&res) else {
                break;
            };
            q -= step;
        }
        if !converged {
            return Err(Error::NoConvergence {
                what: "track_link",
                t,
                residual,
            });
        }
        let e = design.evaluate(&Configuration::new(q.as_slice(), r)?)?;
        raw.push((t, q, e.force, e.stiffness, e.tau.as_slice().to_vec()));
    }
    let m = raw.len();
    (0..m)
        .map(|i| {
            let (lo, hi) = (i.saturating_sub(1), (i + 1).min(m - 1));
            let qd = (raw[hi].1 - raw[lo].1) / (raw[hi].0 - raw[lo].0);
            let (t, q, force, stiffness, tau) = &raw[i];
            let point = TrackPoint {
                t: *t,
                q: q.as_slice().to_vec(),
                q_dot: qd.as_slice().to_vec(),
                force: *force,
                stiffness: *stiffness,
                power: (0..2).map(|j| -tau[j] * qd[j]).collect(),
            };
            ensure_finite_derived("track_link q̇ and power", &point.q_dot)?;
            ensure_finite_derived("track_link q̇ and power", &point.power)?;
            Ok(point)
        })
        .collect()
}

/// `∫ Σ_i |P_i| dt` over a [`track_link`] result (J): the work of every internal actuator,
/// negative work lost (trapezoidal rule). Plain arithmetic over the (public) fields: 0 for
/// fewer than two points; finite for a [`track_link`] result unless the sum overflows.
pub fn actuator_abs_work(points: &[TrackPoint]) -> f64 {
    points
        .windows(2)
        .map(|w| {
            let a: f64 = w[0].power.iter().map(|p| p.abs()).sum();
            let b: f64 = w[1].power.iter().map(|p| p.abs()).sum();
            0.5 * (w[1].t - w[0].t) * (a + b)
        })
        .sum()
}
