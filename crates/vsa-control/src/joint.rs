//! Closed-loop simulation of a VSA driving a linear joint through the power-continuous
//! connection of Figure 5.2, with the energy ledger (section 5.1.3).

use std::f64::consts::TAU;

use nalgebra::DVector;
use phs_core::ode::{Method, NoEvents, OdeSystem, Record, SolverOptions, solve};
use phs_core::{EnergyLedger, LedgerRow};
use vsa_designs::{Configuration, VsaDesign};

use crate::control::{Controller, Demand, ForceLaw};
use crate::error::{
    Error, Result, ensure_finite, ensure_finite_derived, ensure_non_negative, ensure_positive,
};
use crate::field::ControlPoint;

/// A linear joint of mass `m` (kg) without friction: `m ẍ = u + d`, `u = F` the actuator force.
///
/// # Examples
/// ```
/// assert!(vsa_control::LinearJoint::new(1.0).is_ok());
/// assert!(vsa_control::LinearJoint::new(-1.0).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "LinearJointRepr")
)]
pub struct LinearJoint {
    mass: f64,
}

/// The serialised fields of a [`LinearJoint`], checked by its constructor on deserialisation.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct LinearJointRepr {
    mass: f64,
}

#[cfg(feature = "serde")]
impl TryFrom<LinearJointRepr> for LinearJoint {
    type Error = Error;
    fn try_from(r: LinearJointRepr) -> Result<Self> {
        Self::new(r.mass)
    }
}

impl LinearJoint {
    /// A joint of mass `mass` (kg, > 0).
    ///
    /// # Errors
    /// [`Error::NonFinite`] / [`Error::NonPositive`].
    pub fn new(mass: f64) -> Result<Self> {
        Ok(Self {
            mass: ensure_positive("joint_mass", mass)?,
        })
    }

    /// Mass (kg).
    pub fn mass(&self) -> f64 {
        self.mass
    }
}

/// The PD law of section 5.1.3: `u_d = k_p (x_d − x) + k_v (ẋ_d − ẋ)` (N).
///
/// # Examples
/// ```
/// let pd = vsa_control::PdGains::new(50.0, 10.0).unwrap();
/// assert_eq!(pd.force(0.1, 0.0, 0.0, 0.0), 5.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "PdGainsRepr")
)]
pub struct PdGains {
    kp: f64,
    kv: f64,
}

/// The serialised fields of a [`PdGains`], checked by its constructor on deserialisation.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct PdGainsRepr {
    kp: f64,
    kv: f64,
}

#[cfg(feature = "serde")]
impl TryFrom<PdGainsRepr> for PdGains {
    type Error = Error;
    fn try_from(r: PdGainsRepr) -> Result<Self> {
        Self::new(r.kp, r.kv)
    }
}

impl PdGains {
    /// Position gain `k_p` (N/m, > 0) and velocity gain `k_v` (N·s/m, ≥ 0).
    ///
    /// # Errors
    /// [`Error::NonFinite`], [`Error::NonPositive`] for `k_p`, [`Error::Negative`] for `k_v`.
    pub fn new(kp: f64, kv: f64) -> Result<Self> {
        Ok(Self {
            kp: ensure_positive("kp", kp)?,
            kv: ensure_non_negative("kv", kv)?,
        })
    }

    /// `k_p` (N/m).
    pub fn kp(&self) -> f64 {
        self.kp
    }

    /// `k_v` (N·s/m).
    pub fn kv(&self) -> f64 {
        self.kv
    }

    /// `u_d` (N) from the desired and actual position (m) and velocity (m/s). Plain arithmetic:
    /// non-finite input or overflow propagates.
    pub fn force(&self, x_d: f64, v_d: f64, x: f64, v: f64) -> f64 {
        self.kp * (x_d - x) + self.kv * (v_d - v)
    }
}

/// The reference `x_d(t) = A sin(2π f t)` (m), section 5.1.3 (A = 0.10 m, f = 0.1 Hz).
///
/// # Examples
/// ```
/// let r = vsa_control::SineReference::report_d5_1();
/// let (x, v) = r.at(2.5);
/// approx::assert_relative_eq!(x, 0.10, epsilon = 1e-15);
/// approx::assert_abs_diff_eq!(v, 0.0, epsilon = 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "SineReferenceRepr")
)]
pub struct SineReference {
    amplitude: f64,
    frequency: f64,
}

/// The serialised fields of a [`SineReference`], checked by its constructor on deserialisation.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct SineReferenceRepr {
    amplitude: f64,
    frequency: f64,
}

#[cfg(feature = "serde")]
impl TryFrom<SineReferenceRepr> for SineReference {
    type Error = Error;
    fn try_from(r: SineReferenceRepr) -> Result<Self> {
        Self::new(r.amplitude, r.frequency)
    }
}

impl SineReference {
    /// Amplitude (m, ≥ 0) and frequency (Hz, > 0).
    ///
    /// # Errors
    /// [`Error::NonFinite`], [`Error::Negative`], [`Error::NonPositive`];
    /// [`Error::NonFiniteDerived`] if `2πf` or the velocity amplitude `A · 2πf` overflows.
    pub fn new(amplitude: f64, frequency: f64) -> Result<Self> {
        let amplitude = ensure_non_negative("amplitude", amplitude)?;
        let frequency = ensure_positive("frequency", frequency)?;
        // the angular frequency 2πf and the velocity amplitude A·2πf must be representable
        ensure_finite_derived("2π frequency", &[TAU * frequency])?;
        ensure_finite_derived("amplitude · 2π frequency", &[amplitude * TAU * frequency])?;
        Ok(Self {
            amplitude,
            frequency,
        })
    }

    /// Section 5.1.3: 10 cm at 0.1 Hz.
    pub fn report_d5_1() -> Self {
        Self {
            amplitude: 0.10,
            frequency: 0.1,
        }
    }

    /// `(x_d, ẋ_d)` at time `t` (s). Finite for every `t` with a finite phase `2πf t`; NaN when
    /// `t` is not finite or the phase overflows (`sin ∞`).
    pub fn at(&self, t: f64) -> (f64, f64) {
        let w = TAU * self.frequency;
        (
            self.amplitude * (w * t).sin(),
            self.amplitude * w * (w * t).cos(),
        )
    }
}

/// A constant disturbance force `d` (N) on the joint for `t_on ≤ t < t_off` (s).
///
/// # Examples
/// ```
/// let d = vsa_control::Disturbance::report_d5_1();
/// assert_eq!((d.force(), d.t_on(), d.t_off()), (2.0, 5.0, 6.0));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "DisturbanceRepr")
)]
pub struct Disturbance {
    force: f64,
    t_on: f64,
    t_off: f64,
}

/// The serialised fields of a [`Disturbance`], checked by its constructor on deserialisation.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct DisturbanceRepr {
    force: f64,
    t_on: f64,
    t_off: f64,
}

#[cfg(feature = "serde")]
impl TryFrom<DisturbanceRepr> for Disturbance {
    type Error = Error;
    fn try_from(r: DisturbanceRepr) -> Result<Self> {
        Self::new(r.force, r.t_on, r.t_off)
    }
}

impl Disturbance {
    /// A pulse of `force` (N) on `[t_on, t_off)`.
    ///
    /// # Errors
    /// [`Error::NonFinite`]; [`Error::InvalidRange`] unless `t_on < t_off`.
    pub fn new(force: f64, t_on: f64, t_off: f64) -> Result<Self> {
        ensure_finite("disturbance_force", force)?;
        ensure_finite("t_on", t_on)?;
        ensure_finite("t_off", t_off)?;
        if t_on >= t_off {
            return Err(Error::InvalidRange {
                name: "disturbance",
                min: t_on,
                max: t_off,
            });
        }
        Ok(Self { force, t_on, t_off })
    }

    /// Section 5.1.3: 2 N for 5 ≤ t ≤ 6 s.
    pub fn report_d5_1() -> Self {
        Self {
            force: 2.0,
            t_on: 5.0,
            t_off: 6.0,
        }
    }

    /// Force (N).
    pub fn force(&self) -> f64 {
        self.force
    }

    /// Start (s).
    pub fn t_on(&self) -> f64 {
        self.t_on
    }

    /// End (s).
    pub fn t_off(&self) -> f64 {
        self.t_off
    }
}

/// The stroke of the internal degrees of freedom, `lo_i ≤ q_i ≤ hi_i` (design units).
///
/// The kinematic models of vsa-designs have no end stops; a real actuator does (vsaUT's lever
/// length q1 cannot exceed ℓ). Leaving the stroke ends a simulation with
/// [`Error::StrokeExceeded`] inside [`Error::LeftDomain`].
///
/// # Examples
/// ```
/// let s = vsa_control::Stroke::new(&[0.01, -1.0], &[0.1, 1.0]).unwrap();
/// assert!(s.check(&[0.05, 0.0]).is_ok());
/// assert!(s.check(&[0.2, 0.0]).is_err());
/// assert!(vsa_control::Stroke::new(&[1.0], &[0.0]).is_err());
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "StrokeRepr")
)]
pub struct Stroke {
    lo: Vec<f64>,
    hi: Vec<f64>,
}

/// The serialised fields of a [`Stroke`], checked by its constructor on deserialisation.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct StrokeRepr {
    lo: Vec<f64>,
    hi: Vec<f64>,
}

#[cfg(feature = "serde")]
impl TryFrom<StrokeRepr> for Stroke {
    type Error = Error;
    fn try_from(r: StrokeRepr) -> Result<Self> {
        Self::new(&r.lo, &r.hi)
    }
}

impl Stroke {
    /// Bounds `lo ≤ q ≤ hi` (each `lo_i < hi_i`; infinite ends allowed).
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] if `lo` and `hi` differ in length; [`Error::NonFinite`] for
    /// NaN, [`Error::InvalidRange`] unless `lo_i < hi_i`.
    pub fn new(lo: &[f64], hi: &[f64]) -> Result<Self> {
        if lo.len() != hi.len() {
            return Err(Error::DimensionMismatch {
                name: "stroke hi",
                expected: lo.len(),
                got: hi.len(),
            });
        }
        for (&a, &b) in lo.iter().zip(hi) {
            if a.is_nan() || b.is_nan() {
                return Err(Error::NonFinite {
                    name: "stroke",
                    value: f64::NAN,
                });
            }
            if a >= b {
                return Err(Error::InvalidRange {
                    name: "stroke",
                    min: a,
                    max: b,
                });
            }
        }
        Ok(Self {
            lo: lo.to_vec(),
            hi: hi.to_vec(),
        })
    }

    /// No end stops for `n` degrees of freedom.
    pub fn unbounded(n: usize) -> Self {
        Self {
            lo: vec![f64::NEG_INFINITY; n],
            hi: vec![f64::INFINITY; n],
        }
    }

    /// Checks `q` against the stroke.
    ///
    /// # Errors
    /// [`Error::StrokeExceeded`] for the first violated bound; [`Error::DimensionMismatch`] if
    /// `q` has the wrong length.
    pub fn check(&self, q: &[f64]) -> Result<()> {
        if q.len() != self.lo.len() {
            return Err(Error::DimensionMismatch {
                name: "q",
                expected: self.lo.len(),
                got: q.len(),
            });
        }
        for (index, &value) in q.iter().enumerate() {
            let (lo, hi) = (self.lo[index], self.hi[index]);
            if !(lo..=hi).contains(&value) {
                return Err(Error::StrokeExceeded {
                    index,
                    value,
                    lo,
                    hi,
                });
            }
        }
        Ok(())
    }
}

/// Largest number of recorded samples `t_end / sample_dt` of [`ClosedLoop::simulate`] (the
/// default run records 2 000); beyond it the request is a typed [`Error::TooLarge`] instead of an
/// allocation failure.
pub const SIM_MAX_SAMPLES: usize = 1_000_000;

/// Integration and recording options of [`ClosedLoop::simulate`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SimOptions {
    /// Final time (s), default 20 s (two periods of the 0.1 Hz reference).
    pub t_end: f64,
    /// Sampling interval of the recorded [`Sample`]s (s), default 0.01 s.
    pub sample_dt: f64,
    /// Relative tolerance of DOPRI5 (also on the energy integrals), default 1e-9.
    pub rtol: f64,
    /// Absolute tolerance (state units: m, m/s, J), default 1e-11.
    pub atol: f64,
}

impl Default for SimOptions {
    fn default() -> Self {
        Self {
            t_end: 20.0,
            sample_dt: 0.01,
            rtol: 1e-9,
            atol: 1e-11,
        }
    }
}

/// One recorded instant of a closed-loop run (SI units).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// Internal configuration q.
    pub q: Vec<f64>,
    /// Joint position x = r (m).
    pub x: f64,
    /// Joint velocity (m/s).
    pub v: f64,
    /// Reference position (m).
    pub x_d: f64,
    /// Reference velocity (m/s).
    pub v_d: f64,
    /// Actuator force on the joint F (N).
    pub force: f64,
    /// Desired force F_d = u_d (N).
    pub force_desired: f64,
    /// Output stiffness K (N/m).
    pub stiffness: f64,
    /// Spring energy H (J).
    pub spring_energy: f64,
    /// Joint kinetic energy ½ m v² (J).
    pub kinetic_energy: f64,
    /// Control-port power P_C (W).
    pub control_power: f64,
    /// ∫ P_C dt (J).
    pub control_work: f64,
    /// ∫ |P_C| dt (J), Figure 5.5.
    pub control_abs_work: f64,
    /// ∫ d ẋ dt, work of the disturbance (J).
    pub disturbance_work: f64,
    /// α of the metric (1 for the nominal law).
    pub alpha: f64,
    /// Norm of the component of the force part of q̇ in D (None without kernel).
    pub complement_norm: Option<f64>,
    /// Stiffness-rate demand g_K (None without stiffness regulation).
    pub stiffness_demand: Option<f64>,
    /// Stiffness rate delivered by q̇_kV (Remark 5.1.6).
    pub stiffness_delivered: Option<f64>,
    /// Fraction of q̇_kV outside ker A (Remark 5.1.7).
    pub outside_kernel_fraction: Option<f64>,
}

/// The result of [`ClosedLoop::simulate`].
#[derive(Debug, Clone, PartialEq)]
pub struct ClosedLoopRun {
    /// Samples every `sample_dt` (plus the disturbance switching times).
    pub samples: Vec<Sample>,
    /// The energy ledger: stored = H + ½mv², ports `[control, disturbance]`, no dissipation.
    pub ledger: EnergyLedger,
    /// Accepted integrator steps.
    pub steps: usize,
}

impl ClosedLoopRun {
    /// `∫|P_C| dt` over the whole run (J).
    pub fn control_abs_energy(&self) -> f64 {
        self.samples.last().map_or(0.0, |s| s.control_abs_work)
    }

    /// Largest `|x − x_d|` (m) over samples with `t ≥ t0` (0 if there is none, e.g. for a NaN
    /// `t0`).
    pub fn max_tracking_error_after(&self, t0: f64) -> f64 {
        self.samples
            .iter()
            .filter(|s| s.t >= t0)
            .fold(0.0, |m, s| m.max((s.x - s.x_d).abs()))
    }

    /// The first time `t ≥ t0` after which `|x − x_d| ≤ band` for every later sample
    /// (None if the error is above `band` at the last sample; a NaN `band` compares false, so
    /// every sample counts as settled).
    pub fn settling_time_after(&self, t0: f64, band: f64) -> Option<f64> {
        let mut settle = None;
        for s in self.samples.iter().filter(|s| s.t >= t0) {
            if (s.x - s.x_d).abs() > band {
                settle = None;
            } else if settle.is_none() {
                settle = Some(s.t);
            }
        }
        settle
    }
}

/// A VSA driving a linear joint (Figure 5.2): `ṙ = y = ẋ`, `u = F`, controller `q̇`.
///
/// ```text
/// state  (q, x, v, ∫P_C, ∫|P_C|, ∫d v)
/// q̇ = controller(q, x; Ḟ = g_F(u_d, F), ṙ = v),  u_d = k_p(x_d − x) + k_v(ẋ_d − v)
/// ẋ = v,   m v̇ = F(q, x) + d(t)
/// d/dt (H + ½ m v²) = P_C + d v        (the ledger: no dissipation)
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct ClosedLoop<D> {
    /// The actuator.
    pub design: D,
    /// The joint.
    pub joint: LinearJoint,
    /// PD gains of u_d.
    pub gains: PdGains,
    /// The reference.
    pub reference: SineReference,
    /// The disturbance pulse.
    pub disturbance: Disturbance,
    /// g_F.
    pub force_law: ForceLaw,
    /// The controller.
    pub controller: Controller,
    /// End stops of q.
    pub stroke: Stroke,
}

struct Segment<'a, D> {
    cl: &'a ClosedLoop<D>,
    d: f64,
}

impl<D: VsaDesign> Segment<'_, D> {
    fn n(&self) -> usize {
        self.cl.design.dims().dof
    }
}

impl<D: VsaDesign> OdeSystem for Segment<'_, D> {
    type Workspace = ();
    type Error = Error;
    fn dim(&self) -> usize {
        self.n() + 5
    }
    fn workspace(&self) {}
    /// # Errors
    /// [`Error::LeftDomain`] at `t` with the design's or the controller's error inside.
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64], _ws: &mut ()) -> Result<()> {
        let e = self.cl.evaluate(t, x).map_err(|source| Error::LeftDomain {
            t,
            source: Box::new(source),
        })?;
        let n = self.n();
        dx[..n].copy_from_slice(&e.rate.qdot);
        dx[n] = x[n + 1];
        dx[n + 1] = (e.point.force() + self.d) / self.cl.joint.mass;
        dx[n + 2] = e.power;
        dx[n + 3] = e.power.abs();
        dx[n + 4] = self.d * x[n + 1];
        Ok(())
    }
    /// A trial stage outside the domain is cured by a smaller step (the accepted states are
    /// inside it).
    fn is_recoverable(&self, err: &Error) -> bool {
        matches!(err, Error::LeftDomain { .. })
    }
}

struct Eval {
    point: ControlPoint,
    rate: crate::control::ControlRate,
    power: f64,
    x_d: f64,
    v_d: f64,
    force_desired: f64,
}

impl<D: VsaDesign> ClosedLoop<D> {
    fn evaluate(&self, t: f64, x: &[f64]) -> Result<Eval> {
        let n = self.design.dims().dof;
        let c = Configuration::new(&x[..n], x[n])?;
        let point = ControlPoint::new(&self.design, &c)?;
        self.stroke.check(&x[..n])?;
        let (x_d, v_d) = self.reference.at(t);
        let v = x[n + 1];
        let force_desired = self.gains.force(x_d, v_d, x[n], v);
        let demand = Demand {
            force_rate: self.force_law.rate(force_desired, point.force()),
            output_velocity: v,
        };
        let rate = self.controller.rate(&point, &demand)?;
        let power = point.control_power(&DVector::from_column_slice(&rate.qdot));
        Ok(Eval {
            point,
            rate,
            power,
            x_d,
            v_d,
            force_desired,
        })
    }

    /// Simulate from `(q0, x0)` with joint velocity `v0` on `[0, opts.t_end]`.
    ///
    /// The disturbance switches are integration boundaries (the right-hand side is smooth on
    /// each segment); DOPRI5 integrates the state and the three energy integrals together.
    ///
    /// # Errors
    /// [`Error::Design`] / [`Error::OutsideDomain`] / [`Error::StrokeExceeded`] if the start is
    /// outside the domain;
    /// [`Error::LeftDomain`] if the trajectory leaves it (also when a recorded quantity, e.g. the
    /// kinetic energy, overflows: [`Error::NonFiniteDerived`] inside); option errors
    /// ([`Error::NonFinite`], [`Error::NonPositive`], [`Error::TooLarge`] for more than
    /// [`SIM_MAX_SAMPLES`] samples); [`Error::Phs`] (e.g. `TooManySteps` after 100 000
    /// integrator steps: every run is bounded).
    ///
    /// # Panics
    /// If `start` or `self.stroke` does not have the design's number `n` of internal degrees
    /// of freedom (a programmer error).
    pub fn simulate(
        &self,
        start: &Configuration,
        v0: f64,
        opts: &SimOptions,
    ) -> Result<ClosedLoopRun> {
        ensure_positive("t_end", opts.t_end)?;
        ensure_positive("sample_dt", opts.sample_dt)?;
        ensure_finite("v0", v0)?;
        let n = self.design.dims().dof;
        let mut x: Vec<f64> = start.q().iter().copied().collect();
        x.extend([start.r(), v0, 0.0, 0.0, 0.0]);
        let solver = SolverOptions::new(opts.rtol, opts.atol)?;
        // segment boundaries
        let mut cuts = vec![0.0];
        for b in [self.disturbance.t_on, self.disturbance.t_off] {
            if b > 0.0 && b < opts.t_end {
                cuts.push(b);
            }
        }
        cuts.push(opts.t_end);
        let ratio = (opts.t_end / opts.sample_dt).round();
        if ratio.is_nan() || ratio > SIM_MAX_SAMPLES as f64 {
            return Err(Error::TooLarge {
                name: "samples t_end / sample_dt",
                requested: ratio as usize, // saturating
                max: SIM_MAX_SAMPLES,
            });
        }
        let n_samples = ratio as usize;
        let grid: Vec<f64> = (0..=n_samples).map(|k| k as f64 * opts.sample_dt).collect();
        let mut samples = vec![self.sample(0.0, &x, n)?];
        let mut steps = 0;
        for w in cuts.windows(2) {
            let (a, b) = (w[0], w[1]);
            let d = if a >= self.disturbance.t_on && a < self.disturbance.t_off {
                self.disturbance.force
            } else {
                0.0
            };
            let eps = 1e-9 * opts.sample_dt;
            let mut times: Vec<f64> = grid
                .iter()
                .copied()
                .filter(|&t| t > a + eps && t < b - eps)
                .collect();
            times.push(b);
            let seg = Segment { cl: self, d };
            let sol = solve(
                Method::Dopri5,
                &seg,
                a,
                &x,
                b,
                &NoEvents,
                &solver.clone().with_record(Record::Times(times)),
            );
            let sol = match sol {
                Ok(s) => s,
                Err(e @ Error::LeftDomain { .. }) => return Err(e),
                // A solver failure (budget, step size): reported at the last sample reached.
                Err(source) => {
                    return Err(Error::LeftDomain {
                        t: samples.last().map_or(a, |s| s.t),
                        source: Box::new(source),
                    });
                }
            };
            steps += sol.stats.steps;
            for (t, xs) in sol.iter() {
                samples.push(self.sample(t, xs, n).map_err(|e| Error::LeftDomain {
                    t,
                    source: Box::new(e),
                })?);
            }
            x = sol.x_final.clone();
        }
        let initial = samples[0].spring_energy + samples[0].kinetic_energy;
        let rows = samples
            .iter()
            .map(|s| {
                let stored = s.spring_energy + s.kinetic_energy;
                let supplied = s.control_work + s.disturbance_work;
                let mut x = s.q.clone();
                x.extend([s.x, s.v]);
                LedgerRow {
                    t: s.t,
                    x,
                    stored,
                    supplied_per_port: vec![s.control_work, s.disturbance_work],
                    supplied,
                    dissipated: 0.0,
                    residual: stored - initial - supplied,
                }
            })
            .collect();
        Ok(ClosedLoopRun {
            samples,
            ledger: EnergyLedger { initial, rows },
            steps,
        })
    }

    fn sample(&self, t: f64, x: &[f64], n: usize) -> Result<Sample> {
        let e = self.evaluate(t, x)?;
        let v = x[n + 1];
        let st = e.rate.stiffness.as_ref();
        let kinetic_energy = 0.5 * self.joint.mass * v * v;
        ensure_finite_derived(
            "sample",
            &[kinetic_energy, e.power, x[n + 2], x[n + 3], x[n + 4]],
        )?;
        Ok(Sample {
            t,
            q: x[..n].to_vec(),
            x: x[n],
            v,
            x_d: e.x_d,
            v_d: e.v_d,
            force: e.point.force(),
            force_desired: e.force_desired,
            stiffness: e.point.stiffness(),
            spring_energy: e.point.spring_energy(),
            kinetic_energy,
            control_power: e.power,
            control_work: x[n + 2],
            control_abs_work: x[n + 3],
            disturbance_work: x[n + 4],
            alpha: e.rate.alpha,
            complement_norm: e.rate.complement_norm,
            stiffness_demand: st.map(|s| s.demanded_rate),
            stiffness_delivered: st.map(|s| s.delivered_rate),
            outside_kernel_fraction: st.map(|s| s.outside_kernel_fraction),
        })
    }
}
