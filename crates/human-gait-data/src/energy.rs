//! Joint energy absorbed and generated over the phases of the gait cycle (report section
//! 1.2.1, Figure 1.1).
//!
//! ```text
//! E⁺[a, b] = T/100 ∫ₐᵇ max(P, 0) d%     generation  (J/kg)
//! E⁻[a, b] = T/100 ∫ₐᵇ max(−P, 0) d%    absorption  (J/kg, reported positive)
//! ```
//! `P` is linearly interpolated between samples and the integrals of its positive and negative
//! parts are exact for that interpolant (split at the zero crossings). `T` is the real stride
//! time: the energy of a stride does not change when it is resampled to % of cycle.

use crate::error::{Error, Result, ensure_finite};
use crate::record::{CycleRecord, Joint};

/// Which part of the power to integrate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum PowerSign {
    /// `max(P, 0)`: generation.
    Generation,
    /// `max(−P, 0)`: absorption (returned positive).
    Absorption,
}

/// `∫ₐᵇ max(±y, 0) dx` of the piecewise-linear interpolant of `(x, y)`, with `[a, b]` clipped to
/// `[x₀, xₙ]`; 0 if `b ≤ a`.
///
/// Infallible; its outcome for hostile input (`docs/reliability.md`): fewer than 2 samples
/// give 0; a NaN bound is ignored (`f64::max`/`min` semantics: the integral runs to the end of
/// the data); for strictly increasing finite `x` with a finite span and finite `y` the result
/// is ≥ 0 and never NaN (+∞ only when the area exceeds `f64::MAX`); a non-increasing `x`
/// gives a meaningless number (validated records never have one).
///
/// # Panics
/// If `x` and `y` have different lengths (programmer error).
///
/// # Examples
/// ```
/// use human_gait_data::{PowerSign, integrate_signed};
/// // y = x − 1 on [0, 2]: positive area 0.5, negative area 0.5
/// let x = [0.0, 2.0];
/// let y = [-1.0, 1.0];
/// approx::assert_abs_diff_eq!(integrate_signed(&x, &y, 0.0, 2.0, PowerSign::Generation), 0.5, epsilon = 1e-15);
/// approx::assert_abs_diff_eq!(integrate_signed(&x, &y, 0.5, 2.0, PowerSign::Absorption), 0.125, epsilon = 1e-15);
/// ```
#[track_caller]
pub fn integrate_signed(x: &[f64], y: &[f64], a: f64, b: f64, sign: PowerSign) -> f64 {
    assert_eq!(x.len(), y.len(), "integrate_signed: lengths differ");
    let n = x.len();
    if n < 2 {
        return 0.0;
    }
    let a = a.max(x[0]);
    let b = b.min(x[n - 1]);
    if b <= a {
        return 0.0;
    }
    let s = match sign {
        PowerSign::Generation => 1.0,
        PowerSign::Absorption => -1.0,
    };
    let at = |t: f64| s * crate::record::interp(x, y, t);
    // positive part of a linear segment from (x0, y0) to (x1, y1)
    let seg = |x0: f64, y0: f64, x1: f64, y1: f64| -> f64 {
        let h = x1 - x0;
        match (y0 >= 0.0, y1 >= 0.0) {
            // `h · (y0/2 + y1/2)` rounds exactly as `h/2 · (y0 + y1)` but cannot overflow in
            // the sum (y0 = y1 = f64::MAX gave ∞ · 0.5 h, and 0 · ∞ = NaN for h = 0)
            (true, true) => h * (0.5 * y0 + 0.5 * y1),
            (false, false) => 0.0,
            (true, false) => crossing_area(h, y0, y1),
            (false, true) => crossing_area(h, y1, y0),
        }
    };
    let mut total = 0.0;
    let mut xl = a;
    let mut yl = at(a);
    for i in 0..n {
        if x[i] <= a {
            continue;
        }
        if x[i] >= b {
            break;
        }
        let yi = s * y[i];
        total += seg(xl, yl, x[i], yi);
        xl = x[i];
        yl = yi;
    }
    total + seg(xl, yl, b, at(b))
}

/// Area `h y₊² / (2 (y₊ − y₋))` of the positive triangle of a segment whose end values
/// `y₊ ≥ 0 > y₋` straddle zero. For ordinary values this is the plain formula (bitwise as
/// before); where `y₊²` or `y₊ − y₋` overflow (|y| near `f64::MAX`, which made the result
/// ∞/∞ = NaN) the zero-crossing fraction `y₊/(y₊ − y₋) ∈ [0, 1]` is formed from halved values.
fn crossing_area(h: f64, yp: f64, ym: f64) -> f64 {
    let a = 0.5 * h * yp * yp / (yp - ym);
    if a.is_finite() {
        return a;
    }
    let frac = (0.5 * yp) / (0.5 * yp - 0.5 * ym);
    0.5 * h * yp * frac
}

/// A phase window `[from, to]` in % of cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Window {
    /// Start (% of cycle).
    pub from_pct: f64,
    /// End (% of cycle).
    pub to_pct: f64,
}

/// The four areas of Figure 1.1 as windows in % of cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PhaseWindows {
    /// Knee absorption A1 (pre-swing).
    pub a1_knee: Window,
    /// Knee absorption A2 (late swing).
    pub a2_knee: Window,
    /// Ankle absorption A3 (stance).
    pub a3_ankle: Window,
    /// Ankle generation G (push-off).
    pub g_ankle: Window,
}

impl PhaseWindows {
    /// The windows as the report uses them (default of this crate): A3 = ankle absorption from
    /// heel strike to push-off; G = ankle generation from push-off to toe-off; A1 = knee
    /// absorption from push-off to the maximum knee flexion in swing (the report's "pre-swing"
    /// of Figure 1.5, 52–72 %); A2 = knee absorption from there to the next heel strike
    /// ("late swing", 72–96 %).
    pub fn report_d5_1(push_off_pct: f64, toe_off_pct: f64, knee_max_flexion_pct: f64) -> Self {
        Self {
            a1_knee: Window {
                from_pct: push_off_pct,
                to_pct: knee_max_flexion_pct,
            },
            a2_knee: Window {
                from_pct: knee_max_flexion_pct,
                to_pct: 100.0,
            },
            a3_ankle: Window {
                from_pct: 0.0,
                to_pct: push_off_pct,
            },
            g_ankle: Window {
                from_pct: push_off_pct,
                to_pct: toe_off_pct,
            },
        }
    }

    /// Windows bounded by the three events only (section 1.1): A1 = knee absorption in
    /// pre-swing [push-off, toe-off], A2 = knee absorption in swing [toe-off, 100 %],
    /// A3 = ankle absorption in stance [0, push-off], G = ankle generation in pre-swing.
    pub fn strict_events(push_off_pct: f64, toe_off_pct: f64) -> Self {
        Self {
            a1_knee: Window {
                from_pct: push_off_pct,
                to_pct: toe_off_pct,
            },
            a2_knee: Window {
                from_pct: toe_off_pct,
                to_pct: 100.0,
            },
            a3_ankle: Window {
                from_pct: 0.0,
                to_pct: push_off_pct,
            },
            g_ankle: Window {
                from_pct: push_off_pct,
                to_pct: toe_off_pct,
            },
        }
    }
}

impl PhaseWindows {
    /// As [`PhaseWindows::report_d5_1`] for the knee, but the ankle areas take the whole
    /// stance: A3 = ankle absorption and G = ankle generation over `[0, toe-off]`, independent
    /// of the push-off instant.
    pub fn whole_stance(toe_off_pct: f64, push_off_pct: f64, knee_max_flexion_pct: f64) -> Self {
        let mut w = Self::report_d5_1(push_off_pct, toe_off_pct, knee_max_flexion_pct);
        w.a3_ankle = Window {
            from_pct: 0.0,
            to_pct: toe_off_pct,
        };
        w.g_ankle = w.a3_ankle;
        w
    }
}

/// The energies of Figure 1.1 and the stride totals (J/kg).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PhaseEnergies {
    /// Knee absorption A1 (J/kg).
    pub a1_j_per_kg: f64,
    /// Knee absorption A2 (J/kg).
    pub a2_j_per_kg: f64,
    /// Ankle absorption A3 (J/kg).
    pub a3_j_per_kg: f64,
    /// Ankle generation G (J/kg).
    pub g_j_per_kg: f64,
    /// Knee absorption from heel strike to push-off (J/kg).
    pub knee_stance_absorbed_j_per_kg: f64,
    /// Knee generation from heel strike to push-off (J/kg).
    pub knee_stance_generated_j_per_kg: f64,
    /// Knee generation over the whole stride (J/kg).
    pub knee_generated_j_per_kg: f64,
    /// Knee absorption over the whole stride (J/kg).
    pub knee_absorbed_j_per_kg: f64,
    /// Ankle generation over the whole stride (J/kg).
    pub ankle_generated_j_per_kg: f64,
    /// Ankle absorption over the whole stride (J/kg).
    pub ankle_absorbed_j_per_kg: f64,
}

impl PhaseEnergies {
    /// `G / (A1 + A2 + A3)`: 1 is a complete balance (+∞ or NaN when no energy is
    /// absorbed: IEEE division, documented outcome).
    pub fn balance_ratio(&self) -> f64 {
        self.g_j_per_kg / (self.a1_j_per_kg + self.a2_j_per_kg + self.a3_j_per_kg)
    }
    /// `G / (knee + ankle generation over the stride)` (NaN when nothing is generated).
    pub fn g_share_of_generation(&self) -> f64 {
        self.g_j_per_kg / (self.knee_generated_j_per_kg + self.ankle_generated_j_per_kg)
    }
}

/// Energy `T/100 ∫ max(±P, 0) d%` of `joint` over `w` (J/kg).
///
/// # Errors
/// [`Error::MissingQuantity`] if the record has no power of that joint;
/// [`Error::NonFinite`] for a non-finite window bound, or an energy that overflows (powers
/// and stride time whose product exceeds `f64::MAX`).
pub fn window_energy(cycle: &CycleRecord, joint: Joint, w: Window, sign: PowerSign) -> Result<f64> {
    ensure_finite("window start (%)", w.from_pct)?;
    ensure_finite("window end (%)", w.to_pct)?;
    let p = cycle.joint(joint).powers()?;
    ensure_finite(
        "window energy (J/kg)",
        cycle.stride_time_s() / 100.0
            * integrate_signed(cycle.percent(), p, w.from_pct, w.to_pct, sign),
    )
}

/// The energies of Figure 1.1 for `windows`; the knee stance energies use `[0, push-off]`
/// (= `windows.a3_ankle`).
///
/// # Errors
/// [`Error::MissingQuantity`] without powers, [`Error::NonFinite`] for non-finite windows.
pub fn phase_energies(cycle: &CycleRecord, windows: &PhaseWindows) -> Result<PhaseEnergies> {
    for w in [
        windows.a1_knee,
        windows.a2_knee,
        windows.a3_ankle,
        windows.g_ankle,
    ] {
        ensure_finite("window start (%)", w.from_pct)?;
        ensure_finite("window end (%)", w.to_pct)?;
    }
    let all = Window {
        from_pct: 0.0,
        to_pct: 100.0,
    };
    use Joint::{Ankle, Knee};
    use PowerSign::{Absorption, Generation};
    Ok(PhaseEnergies {
        a1_j_per_kg: window_energy(cycle, Knee, windows.a1_knee, Absorption)?,
        a2_j_per_kg: window_energy(cycle, Knee, windows.a2_knee, Absorption)?,
        a3_j_per_kg: window_energy(cycle, Ankle, windows.a3_ankle, Absorption)?,
        g_j_per_kg: window_energy(cycle, Ankle, windows.g_ankle, Generation)?,
        knee_stance_absorbed_j_per_kg: window_energy(cycle, Knee, windows.a3_ankle, Absorption)?,
        knee_stance_generated_j_per_kg: window_energy(cycle, Knee, windows.a3_ankle, Generation)?,
        knee_generated_j_per_kg: window_energy(cycle, Knee, all, Generation)?,
        knee_absorbed_j_per_kg: window_energy(cycle, Knee, all, Absorption)?,
        ankle_generated_j_per_kg: window_energy(cycle, Ankle, all, Generation)?,
        ankle_absorbed_j_per_kg: window_energy(cycle, Ankle, all, Absorption)?,
    })
}

/// % of cycle of the maximum of `joint`'s angle within `[from, to]` (sample resolution).
///
/// # Errors
/// [`Error::TooFewSamples`] when no sample lies in the window.
pub fn angle_max_pct(cycle: &CycleRecord, joint: Joint, from_pct: f64, to_pct: f64) -> Result<f64> {
    let a = &cycle.joint(joint).angle_rad;
    cycle
        .percent()
        .iter()
        .zip(a)
        .filter(|(p, _)| (from_pct..=to_pct).contains(*p))
        .max_by(|x, y| x.1.total_cmp(y.1))
        .map(|(p, _)| *p)
        .ok_or(Error::TooFewSamples {
            name: "angle maximum window",
            needed: 1,
            got: 0,
        })
}
