//! Gait records: time-sampled trials and strides resampled to % of the gait cycle.
//!
//! # Sign conventions (used everywhere in this crate)
//! ```text
//! knee angle   θk  (rad)  flexion +          (0 = fully extended)
//! ankle angle  θa  (rad)  dorsiflexion +     (0 = neutral, foot ⟂ shank)
//! joint moment M   (N·m/kg) the muscle moment that OPPOSES a positive angle:
//!                   knee extensor +, ankle plantarflexor +   (Winter's plotting convention)
//! joint power  P   (W/kg)  P = −M · dθ/dt ;  P > 0 generation, P < 0 absorption
//! ```
//! With these signs a passive linear spring `M = K (θ − θ0)` has `K > 0`, and the energy it
//! absorbs from the joint is `−∫P dt = ∫M dθ`.

use crate::error::{Error, Result, ensure_finite, ensure_positive};

/// Angle, moment and power of one joint, one value per sample.
///
/// Units and signs: see the [module documentation](self).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct JointSeries {
    /// Joint angle (rad): knee flexion +, ankle dorsiflexion +.
    pub angle_rad: Vec<f64>,
    /// Joint moment per body mass (N·m/kg): knee extensor +, ankle plantarflexor +.
    pub moment_n_m_per_kg: Option<Vec<f64>>,
    /// Joint power per body mass (W/kg): generation +, `P = −M dθ/dt`.
    pub power_w_per_kg: Option<Vec<f64>>,
}

impl JointSeries {
    /// A series with angles only.
    pub fn angles(angle_rad: Vec<f64>) -> Self {
        Self {
            angle_rad,
            moment_n_m_per_kg: None,
            power_w_per_kg: None,
        }
    }

    /// Moments, or [`Error::MissingQuantity`].
    ///
    /// # Errors
    /// [`Error::MissingQuantity`] if the series has no moments.
    pub fn moments(&self) -> Result<&[f64]> {
        self.moment_n_m_per_kg
            .as_deref()
            .ok_or(Error::MissingQuantity {
                quantity: "joint moment",
            })
    }

    /// Powers, or [`Error::MissingQuantity`].
    ///
    /// # Errors
    /// [`Error::MissingQuantity`] if the series has no powers.
    pub fn powers(&self) -> Result<&[f64]> {
        self.power_w_per_kg
            .as_deref()
            .ok_or(Error::MissingQuantity {
                quantity: "joint power",
            })
    }

    fn validate(&self, n: usize, joint: Joint) -> Result<()> {
        let (a, m, p) = match joint {
            Joint::Knee => ("knee angle", "knee moment", "knee power"),
            Joint::Ankle => ("ankle angle", "ankle moment", "ankle power"),
        };
        check_series(a, &self.angle_rad, n)?;
        if let Some(v) = &self.moment_n_m_per_kg {
            check_series(m, v, n)?;
        }
        if let Some(v) = &self.power_w_per_kg {
            check_series(p, v, n)?;
        }
        Ok(())
    }

    fn resampled(&self, xs: &[f64], grid: &[f64]) -> Self {
        let r = |v: &Vec<f64>| grid.iter().map(|&x| interp(xs, v, x)).collect();
        Self {
            angle_rad: r(&self.angle_rad),
            moment_n_m_per_kg: self.moment_n_m_per_kg.as_ref().map(r),
            power_w_per_kg: self.power_w_per_kg.as_ref().map(r),
        }
    }
}

/// The two joints analysed in chapter 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Joint {
    /// Knee (flexion +).
    Knee,
    /// Ankle (dorsiflexion +).
    Ankle,
}

fn check_series(name: &'static str, v: &[f64], n: usize) -> Result<()> {
    if v.len() != n {
        return Err(Error::DimensionMismatch {
            name,
            expected: n,
            got: v.len(),
        });
    }
    for &x in v {
        ensure_finite(name, x)?;
    }
    Ok(())
}

fn check_increasing(name: &'static str, v: &[f64]) -> Result<()> {
    for &x in v {
        ensure_finite(name, x)?;
    }
    for (i, w) in v.windows(2).enumerate() {
        if w[1] <= w[0] {
            return Err(Error::NotIncreasing {
                name,
                index: i + 1,
                previous: w[0],
                value: w[1],
            });
        }
    }
    Ok(())
}

/// Largest number of points of [`GaitRecord::resample_cycle`]: 10⁷ (0.00001 % of the cycle,
/// far below any motion-capture resolution; ≈ 0.5 GB for a record with every series).
pub const MAX_RESAMPLE_POINTS: usize = 10_000_000;

/// Gait events of one stride (s, on the record's time axis).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct GaitEvents {
    /// Heel strike that starts the stride (0 % of the cycle).
    pub heel_strike_s: f64,
    /// Next heel strike of the same foot (100 %).
    pub next_heel_strike_s: f64,
    /// Toe-off of the same foot, if known.
    pub toe_off_s: Option<f64>,
    /// Push-off (heel-off, the heel starts to leave the ground), if known.
    pub push_off_s: Option<f64>,
}

/// A time-sampled walking trial with the events of one stride.
///
/// The record may extend beyond the stride (Appendix A covers 1.5 s); analyses use
/// [`GaitRecord::resample_cycle`] to obtain the stride on a % of cycle axis.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "GaitRecordRepr")
)]
pub struct GaitRecord {
    body_mass_kg: f64,
    time_s: Vec<f64>,
    knee: JointSeries,
    ankle: JointSeries,
    vertical_grf_n_per_kg: Option<Vec<f64>>,
    events: GaitEvents,
}

/// The serialised fields of a [`GaitRecord`], checked by its constructor on deserialisation.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct GaitRecordRepr {
    body_mass_kg: f64,
    time_s: Vec<f64>,
    knee: JointSeries,
    ankle: JointSeries,
    vertical_grf_n_per_kg: Option<Vec<f64>>,
    events: GaitEvents,
}

#[cfg(feature = "serde")]
impl TryFrom<GaitRecordRepr> for GaitRecord {
    type Error = Error;
    fn try_from(r: GaitRecordRepr) -> Result<Self> {
        let record = Self::new(r.body_mass_kg, r.time_s, r.knee, r.ankle, r.events)?;
        match r.vertical_grf_n_per_kg {
            Some(grf) => record.with_vertical_grf(grf),
            None => Ok(record),
        }
    }
}

impl GaitRecord {
    /// Builds and validates a record.
    ///
    /// # Errors
    /// [`Error::NonPositive`] for the mass, [`Error::TooFewSamples`] (< 2 samples),
    /// [`Error::NotIncreasing`] for the time axis, [`Error::DimensionMismatch`] /
    /// [`Error::NonFinite`] for the series (and for a stride time that overflows),
    /// [`Error::EventOutOfOrder`] if the heel strikes are not inside the record in order or
    /// toe-off/push-off lie outside the stride.
    ///
    /// # Examples
    /// ```
    /// use human_gait_data::{GaitEvents, GaitRecord, JointSeries};
    /// let t: Vec<f64> = (0..11).map(|i| 0.1 * i as f64).collect();
    /// let knee = JointSeries::angles(vec![0.0; 11]);
    /// let ankle = JointSeries::angles(vec![0.0; 11]);
    /// let ev = GaitEvents { heel_strike_s: 0.0, next_heel_strike_s: 1.0, toe_off_s: Some(0.6), push_off_s: None };
    /// let r = GaitRecord::new(70.0, t, knee, ankle, ev)?;
    /// approx::assert_relative_eq!(r.stride_time_s(), 1.0, epsilon = 1e-12);
    /// # Ok::<(), human_gait_data::Error>(())
    /// ```
    pub fn new(
        body_mass_kg: f64,
        time_s: Vec<f64>,
        knee: JointSeries,
        ankle: JointSeries,
        events: GaitEvents,
    ) -> Result<Self> {
        ensure_positive("body_mass_kg", body_mass_kg)?;
        if time_s.len() < 2 {
            return Err(Error::TooFewSamples {
                name: "time_s",
                needed: 2,
                got: time_s.len(),
            });
        }
        check_increasing("time_s", &time_s)?;
        let n = time_s.len();
        knee.validate(n, Joint::Knee)?;
        ankle.validate(n, Joint::Ankle)?;
        let (t0, t1) = (time_s[0], time_s[n - 1]);
        let hs = ensure_finite("heel_strike_s", events.heel_strike_s)?;
        let hs2 = ensure_finite("next_heel_strike_s", events.next_heel_strike_s)?;
        check_event("heel strike", hs, t0, t1)?;
        check_event("next heel strike", hs2, hs, t1)?;
        if hs2 <= hs {
            return Err(Error::EventOutOfOrder {
                event: "next heel strike",
                value_s: hs2,
                min_s: hs,
                max_s: t1,
            });
        }
        // a span from −1e308 s to 1e308 s is increasing and finite, its length is not
        ensure_finite("stride time (s)", hs2 - hs)?;
        if let Some(t) = events.toe_off_s {
            check_event("toe-off", t, hs, hs2)?;
        }
        if let Some(t) = events.push_off_s {
            check_event("push-off", t, hs, hs2)?;
        }
        Ok(Self {
            body_mass_kg,
            time_s,
            knee,
            ankle,
            vertical_grf_n_per_kg: None,
            events,
        })
    }

    /// Attaches the vertical ground reaction force (N/kg, upward +).
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] or [`Error::NonFinite`].
    pub fn with_vertical_grf(mut self, grf_n_per_kg: Vec<f64>) -> Result<Self> {
        check_series("vertical GRF", &grf_n_per_kg, self.time_s.len())?;
        self.vertical_grf_n_per_kg = Some(grf_n_per_kg);
        Ok(self)
    }

    /// Body mass (kg).
    pub fn body_mass_kg(&self) -> f64 {
        self.body_mass_kg
    }
    /// Sample times (s), strictly increasing.
    pub fn time_s(&self) -> &[f64] {
        &self.time_s
    }
    /// Knee series.
    pub fn knee(&self) -> &JointSeries {
        &self.knee
    }
    /// Ankle series.
    pub fn ankle(&self) -> &JointSeries {
        &self.ankle
    }
    /// Vertical ground reaction force per body mass (N/kg), if known.
    pub fn vertical_grf_n_per_kg(&self) -> Option<&[f64]> {
        self.vertical_grf_n_per_kg.as_deref()
    }
    /// Stride events.
    pub fn events(&self) -> &GaitEvents {
        &self.events
    }
    /// Stride time `T = t(next heel strike) − t(heel strike)` (s).
    pub fn stride_time_s(&self) -> f64 {
        self.events.next_heel_strike_s - self.events.heel_strike_s
    }
    /// Cadence in steps per minute (two steps per stride): `120 / T` (+∞ for a stride time
    /// below 120/`f64::MAX` s: IEEE division, documented outcome).
    pub fn cadence_steps_per_min(&self) -> f64 {
        120.0 / self.stride_time_s()
    }
    /// % of the cycle of time `t`: `100 (t − t_HS) / T`.
    pub fn percent_of(&self, t_s: f64) -> f64 {
        100.0 * (t_s - self.events.heel_strike_s) / self.stride_time_s()
    }

    /// Resamples the stride onto `n` equally spaced points from 0 % to 100 % (inclusive), by
    /// linear interpolation in time, keeping the real stride time.
    ///
    /// # Errors
    /// [`Error::TooFewSamples`] if `n < 3`, [`Error::OutOfRange`] if `n` exceeds
    /// [`MAX_RESAMPLE_POINTS`] (the allocation of `usize::MAX` points aborted the process).
    pub fn resample_cycle(&self, n: usize) -> Result<CycleRecord> {
        if n < 3 {
            return Err(Error::TooFewSamples {
                name: "resample points",
                needed: 3,
                got: n,
            });
        }
        if n > MAX_RESAMPLE_POINTS {
            return Err(Error::OutOfRange {
                name: "resample points",
                value: n as f64,
                min: 3.0,
                max: MAX_RESAMPLE_POINTS as f64,
            });
        }
        let t_hs = self.events.heel_strike_s;
        let period = self.stride_time_s();
        let percent: Vec<f64> = (0..n).map(|i| 100.0 * i as f64 / (n - 1) as f64).collect();
        let times: Vec<f64> = percent.iter().map(|p| t_hs + p / 100.0 * period).collect();
        let pct = |t: Option<f64>| t.map(|t| self.percent_of(t));
        Ok(CycleRecord {
            stride_time_s: period,
            body_mass_kg: self.body_mass_kg,
            knee: self.knee.resampled(&self.time_s, &times),
            ankle: self.ankle.resampled(&self.time_s, &times),
            vertical_grf_n_per_kg: self
                .vertical_grf_n_per_kg
                .as_ref()
                .map(|v| times.iter().map(|&t| interp(&self.time_s, v, t)).collect()),
            toe_off_pct: pct(self.events.toe_off_s),
            push_off_pct: pct(self.events.push_off_s),
            percent,
        })
    }
}

fn check_event(event: &'static str, t: f64, min_s: f64, max_s: f64) -> Result<()> {
    ensure_finite(event, t)?;
    if t < min_s || t > max_s {
        return Err(Error::EventOutOfOrder {
            event,
            value_s: t,
            min_s,
            max_s,
        });
    }
    Ok(())
}

/// One stride on a % of cycle axis, keeping the real stride time.
///
/// Energy of a power trace: `E = T/100 · ∫ P d(%)` (J/kg). A cycle record is periodic: when the
/// last sample is below 100 % the constructor repeats the 0 % sample at 100 %.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "CycleRecordRepr")
)]
pub struct CycleRecord {
    stride_time_s: f64,
    body_mass_kg: f64,
    percent: Vec<f64>,
    knee: JointSeries,
    ankle: JointSeries,
    vertical_grf_n_per_kg: Option<Vec<f64>>,
    toe_off_pct: Option<f64>,
    push_off_pct: Option<f64>,
}

/// The serialised fields of a [`CycleRecord`], checked by its constructor on deserialisation.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct CycleRecordRepr {
    stride_time_s: f64,
    body_mass_kg: f64,
    percent: Vec<f64>,
    knee: JointSeries,
    ankle: JointSeries,
    vertical_grf_n_per_kg: Option<Vec<f64>>,
    toe_off_pct: Option<f64>,
    push_off_pct: Option<f64>,
}

#[cfg(feature = "serde")]
impl TryFrom<CycleRecordRepr> for CycleRecord {
    type Error = Error;
    fn try_from(r: CycleRecordRepr) -> Result<Self> {
        Self::new(
            r.stride_time_s,
            r.body_mass_kg,
            r.percent,
            r.knee,
            r.ankle,
            r.vertical_grf_n_per_kg,
            r.toe_off_pct,
            r.push_off_pct,
        )
    }
}

impl CycleRecord {
    /// Builds and validates a cycle record.
    ///
    /// # Errors
    /// [`Error::NonPositive`] (stride time, mass), [`Error::NotIncreasing`] /
    /// [`Error::OutOfRange`] for the % axis (must start at 0 and stay within [0, 100]),
    /// [`Error::DimensionMismatch`] / [`Error::NonFinite`] for the series,
    /// [`Error::OutOfRange`] for event percentages outside [0, 100].
    ///
    /// # Examples
    /// ```
    /// use human_gait_data::{CycleRecord, JointSeries};
    /// let pct = vec![0.0, 50.0];
    /// let r = CycleRecord::new(1.0, 60.0, pct, JointSeries::angles(vec![0.0, 1.0]),
    ///     JointSeries::angles(vec![0.0, 0.0]), None, Some(60.0), None)?;
    /// // the 0 % sample is repeated at 100 %
    /// approx::assert_abs_diff_eq!(r.percent()[2], 100.0);
    /// approx::assert_abs_diff_eq!(r.knee().angle_rad[2], 0.0);
    /// # Ok::<(), human_gait_data::Error>(())
    /// ```
    pub fn new(
        stride_time_s: f64,
        body_mass_kg: f64,
        percent: Vec<f64>,
        knee: JointSeries,
        ankle: JointSeries,
        vertical_grf_n_per_kg: Option<Vec<f64>>,
        toe_off_pct: Option<f64>,
        push_off_pct: Option<f64>,
    ) -> Result<Self> {
        ensure_positive("stride_time_s", stride_time_s)?;
        ensure_positive("body_mass_kg", body_mass_kg)?;
        if percent.len() < 2 {
            return Err(Error::TooFewSamples {
                name: "percent",
                needed: 2,
                got: percent.len(),
            });
        }
        check_increasing("percent", &percent)?;
        let first = percent[0];
        if first != 0.0 {
            return Err(Error::OutOfRange {
                name: "first % of cycle",
                value: first,
                min: 0.0,
                max: 0.0,
            });
        }
        let last = percent[percent.len() - 1];
        if last > 100.0 {
            return Err(Error::OutOfRange {
                name: "last % of cycle",
                value: last,
                min: 0.0,
                max: 100.0,
            });
        }
        let n = percent.len();
        knee.validate(n, Joint::Knee)?;
        ankle.validate(n, Joint::Ankle)?;
        if let Some(g) = &vertical_grf_n_per_kg {
            check_series("vertical GRF", g, n)?;
        }
        for (name, v) in [("toe_off_pct", toe_off_pct), ("push_off_pct", push_off_pct)] {
            if let Some(v) = v {
                ensure_finite(name, v)?;
                if !(0.0..=100.0).contains(&v) {
                    return Err(Error::OutOfRange {
                        name,
                        value: v,
                        min: 0.0,
                        max: 100.0,
                    });
                }
            }
        }
        let mut r = Self {
            stride_time_s,
            body_mass_kg,
            percent,
            knee,
            ankle,
            vertical_grf_n_per_kg,
            toe_off_pct,
            push_off_pct,
        };
        if last < 100.0 {
            r.close_cycle();
        }
        Ok(r)
    }

    fn close_cycle(&mut self) {
        fn wrap(v: &mut Vec<f64>) {
            let first = v[0];
            v.push(first);
        }
        self.percent.push(100.0);
        for j in [&mut self.knee, &mut self.ankle] {
            wrap(&mut j.angle_rad);
            if let Some(v) = j.moment_n_m_per_kg.as_mut() {
                wrap(v);
            }
            if let Some(v) = j.power_w_per_kg.as_mut() {
                wrap(v);
            }
        }
        if let Some(v) = self.vertical_grf_n_per_kg.as_mut() {
            wrap(v);
        }
    }

    /// Stride time (s).
    pub fn stride_time_s(&self) -> f64 {
        self.stride_time_s
    }
    /// Body mass (kg).
    pub fn body_mass_kg(&self) -> f64 {
        self.body_mass_kg
    }
    /// Cadence in steps per minute: `120 / T`.
    pub fn cadence_steps_per_min(&self) -> f64 {
        120.0 / self.stride_time_s
    }
    /// % of cycle of each sample, from 0 to 100.
    pub fn percent(&self) -> &[f64] {
        &self.percent
    }
    /// Knee series.
    pub fn knee(&self) -> &JointSeries {
        &self.knee
    }
    /// Ankle series.
    pub fn ankle(&self) -> &JointSeries {
        &self.ankle
    }
    /// The series of `joint`.
    pub fn joint(&self, joint: Joint) -> &JointSeries {
        match joint {
            Joint::Knee => &self.knee,
            Joint::Ankle => &self.ankle,
        }
    }
    /// Vertical ground reaction force per body mass (N/kg), if known.
    pub fn vertical_grf_n_per_kg(&self) -> Option<&[f64]> {
        self.vertical_grf_n_per_kg.as_deref()
    }
    /// Toe-off (% of cycle), if known.
    pub fn toe_off_pct(&self) -> Option<f64> {
        self.toe_off_pct
    }
    /// Push-off (% of cycle), if known.
    pub fn push_off_pct(&self) -> Option<f64> {
        self.push_off_pct
    }
    /// Linear interpolation of `values` (one per sample) at `pct` (clamped to [0, 100]; a NaN
    /// `pct` gives NaN).
    ///
    /// # Panics
    /// If `values` has not one value per sample (programmer error).
    #[track_caller]
    pub fn at(&self, values: &[f64], pct: f64) -> f64 {
        assert_eq!(values.len(), self.percent.len(), "one value per sample");
        interp(&self.percent, values, pct)
    }
}

/// Linear interpolation of `(xs, ys)` at `x`, clamped to the end values outside `xs`.
///
/// `xs` must be strictly increasing and as long as `ys` (programmer error otherwise).
#[track_caller]
pub(crate) fn interp(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    assert_eq!(xs.len(), ys.len(), "interp: lengths differ");
    let n = xs.len();
    if x <= xs[0] {
        return ys[0];
    }
    if x >= xs[n - 1] {
        return ys[n - 1];
    }
    let i = xs.partition_point(|&v| v <= x).saturating_sub(1).min(n - 2);
    let w = (x - xs[i]) / (xs[i + 1] - xs[i]);
    ys[i] + w * (ys[i + 1] - ys[i])
}

/// Joint power `P = −M dθ/dt` (W/kg) from moments and angular velocities, sample by sample.
///
/// Infallible: a product beyond `f64::MAX` is ±∞, non-finite input propagates (documented
/// outcome; [`GaitRecord::new`] rejects such series).
///
/// # Panics
/// If the slices have different lengths (programmer error).
///
/// # Examples
/// ```
/// // a flexing knee (dθ/dt > 0) under an extensor moment absorbs energy
/// let p = human_gait_data::joint_power(&[0.5], &[2.0]);
/// approx::assert_abs_diff_eq!(p[0], -1.0);
/// ```
#[track_caller]
pub fn joint_power(moment_n_m_per_kg: &[f64], angular_velocity_rad_s: &[f64]) -> Vec<f64> {
    assert_eq!(moment_n_m_per_kg.len(), angular_velocity_rad_s.len());
    moment_n_m_per_kg
        .iter()
        .zip(angular_velocity_rad_s)
        .map(|(m, w)| -m * w)
        .collect()
}

/// Derivative of a sampled signal by second-order finite differences on a non-uniform grid
/// (central inside, one-sided at the ends).
///
/// # Errors
/// [`Error::TooFewSamples`] (< 3 samples), [`Error::NotIncreasing`], [`Error::DimensionMismatch`],
/// [`Error::NonFinite`] for non-finite samples or a derivative that overflows (spacings near
/// the subnormal range or values near `f64::MAX`).
///
/// # Examples
/// ```
/// // exact for parabolas, also on a non-uniform grid
/// let x = [0.0, 0.1, 0.3, 0.35, 0.6];
/// let y: Vec<f64> = x.iter().map(|t| 2.0 * t * t - t).collect();
/// let d = human_gait_data::derivative(&x, &y)?;
/// for (t, dt) in x.iter().zip(&d) {
///     approx::assert_abs_diff_eq!(*dt, 4.0 * t - 1.0, epsilon = 1e-12);
/// }
/// # Ok::<(), human_gait_data::Error>(())
/// ```
pub fn derivative(x: &[f64], y: &[f64]) -> Result<Vec<f64>> {
    let n = x.len();
    if n < 3 {
        return Err(Error::TooFewSamples {
            name: "derivative",
            needed: 3,
            got: n,
        });
    }
    check_increasing("x", x)?;
    check_series("y", y, n)?;
    let mut d = vec![0.0; n];
    let three = |i0: usize, at: usize| {
        // derivative at x[at] of the parabola through i0, i0+1, i0+2
        let (x0, x1, x2) = (x[i0], x[i0 + 1], x[i0 + 2]);
        let (y0, y1, y2) = (y[i0], y[i0 + 1], y[i0 + 2]);
        let xa = x[at];
        y0 * (2.0 * xa - x1 - x2) / ((x0 - x1) * (x0 - x2))
            + y1 * (2.0 * xa - x0 - x2) / ((x1 - x0) * (x1 - x2))
            + y2 * (2.0 * xa - x0 - x1) / ((x2 - x0) * (x2 - x1))
    };
    d[0] = three(0, 0);
    for i in 1..n - 1 {
        d[i] = three(i - 1, i);
    }
    d[n - 1] = three(n - 3, n - 1);
    for &v in &d {
        ensure_finite("derivative", v)?;
    }
    Ok(d)
}
