//! Linear elastic fits of joint torque–angle loops (report section 1.2.4, Figures 1.5, 1.6).
//!
//! Over an interval `[a, b]` % of the cycle the joint moment `M` (crate convention: the moment
//! opposing a positive angle, knee extensor +, ankle plantarflexor +) is fitted by a line
//! ```text
//! M ≈ K θ + c        K (N·m/kg/rad), c (N·m/kg)
//! ```
//! - *secant*: the line through the points at `a` and `b` (the report's construction);
//! - *least squares*: ordinary least squares over the samples with `a ≤ % ≤ b`.
//!
//! `R² = 1 − Σ(M − K θ − c)² / Σ(M − M̄)²` over the same samples, for either line. The energy
//! the line-spring stores between `θ(a)` and `θ(b)` is `∫ (K θ + c) dθ`; the energy the joint
//! absorbs is `∫ M dθ = −∫ P dt` along the measured path (trapezoid rule on the samples with
//! interpolated end points). Both are J/kg; positive = stored/absorbed.

use crate::error::{Error, Result, ensure_finite};
use crate::record::{CycleRecord, Joint, interp};

/// Smallest angle spread (rad) over an interval that still defines a slope: 1e-6 rad.
pub const MIN_ANGLE_SPREAD_RAD: f64 = 1e-6;

/// How the line is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum FitMethod {
    /// Through the two end points of the interval.
    Secant,
    /// Ordinary least squares over the interval's samples.
    LeastSquares,
}

/// A linear elastic fit `M ≈ K θ + c` over `[from_pct, to_pct]`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LinearFit {
    /// Method.
    pub method: FitMethod,
    /// Start of the interval (% of cycle).
    pub from_pct: f64,
    /// End of the interval (% of cycle).
    pub to_pct: f64,
    /// Slope `K` (N·m/kg/rad).
    pub stiffness_n_m_per_kg_rad: f64,
    /// Intercept `c` (N·m/kg).
    pub intercept_n_m_per_kg: f64,
    /// Coefficient of determination over the interval's samples.
    pub r_squared: f64,
    /// Number of samples in the interval.
    pub samples: usize,
    /// Angle at the start and end (rad).
    pub angle_from_rad: f64,
    /// Angle at the end (rad).
    pub angle_to_rad: f64,
    /// Energy stored by the line-spring, `∫ (K θ + c) dθ` from `θ(a)` to `θ(b)` (J/kg).
    pub spring_energy_j_per_kg: f64,
    /// Energy absorbed by the joint, `∫ M dθ` along the measured path (J/kg).
    pub joint_energy_j_per_kg: f64,
}

impl LinearFit {
    /// Slope per degree (N·m/kg/deg) = `K · π/180`.
    pub fn stiffness_n_m_per_kg_deg(&self) -> f64 {
        self.stiffness_n_m_per_kg_rad * std::f64::consts::PI / 180.0
    }
    /// Rest angle `θ₀ = −c/K` (rad) of the equivalent spring `M = K (θ − θ₀)` (±∞ or NaN for
    /// `K = 0`: IEEE division, documented outcome).
    pub fn rest_angle_rad(&self) -> f64 {
        -self.intercept_n_m_per_kg / self.stiffness_n_m_per_kg_rad
    }
}

/// Fits `joint`'s moment against its angle over `[from_pct, to_pct]`.
///
/// # Errors
/// [`Error::MissingQuantity`] without moments, [`Error::NonFinite`] / [`Error::OutOfRange`] for
/// a window outside `[0, 100]` or reversed, [`Error::TooFewSamples`] (< 2 samples inside),
/// [`Error::DegenerateFit`] if the angle spread is below [`MIN_ANGLE_SPREAD_RAD`] (or, for
/// least squares, if every sample inside the window has the same angle),
/// [`Error::NonFinite`] if a fitted quantity overflows (moments or angles near `f64::MAX`).
///
/// # Examples
/// ```
/// use human_gait_data::{CycleRecord, FitMethod, Joint, JointSeries, fit_linear};
/// // M = 2 θ + 0.1 exactly: both fits recover it with R² = 1
/// let pct: Vec<f64> = (0..=100).map(f64::from).collect();
/// let th: Vec<f64> = pct.iter().map(|p| (p * 0.06).sin()).collect();
/// let m: Vec<f64> = th.iter().map(|t| 2.0 * t + 0.1).collect();
/// let knee = JointSeries { angle_rad: th.clone(), moment_n_m_per_kg: Some(m), power_w_per_kg: None };
/// let c = CycleRecord::new(1.0, 70.0, pct, knee, JointSeries::angles(th), None, None, None)?;
/// let f = fit_linear(&c, Joint::Knee, 10.0, 40.0, FitMethod::LeastSquares)?;
/// approx::assert_relative_eq!(f.stiffness_n_m_per_kg_rad, 2.0, epsilon = 1e-12);
/// approx::assert_relative_eq!(f.r_squared, 1.0, epsilon = 1e-12);
/// # Ok::<(), human_gait_data::Error>(())
/// ```
pub fn fit_linear(
    cycle: &CycleRecord,
    joint: Joint,
    from_pct: f64,
    to_pct: f64,
    method: FitMethod,
) -> Result<LinearFit> {
    ensure_finite("fit start (%)", from_pct)?;
    ensure_finite("fit end (%)", to_pct)?;
    if !(0.0..=100.0).contains(&from_pct) || !(from_pct..=100.0).contains(&to_pct) {
        return Err(Error::OutOfRange {
            name: "fit window (%)",
            value: if (0.0..=100.0).contains(&from_pct) {
                to_pct
            } else {
                from_pct
            },
            min: 0.0,
            max: 100.0,
        });
    }
    let series = cycle.joint(joint);
    let m = series.moments()?;
    let th = &series.angle_rad;
    let pct = cycle.percent();
    let idx: Vec<usize> = (0..pct.len())
        .filter(|&i| pct[i] >= from_pct && pct[i] <= to_pct)
        .collect();
    if idx.len() < 2 {
        return Err(Error::TooFewSamples {
            name: "fit window",
            needed: 2,
            got: idx.len(),
        });
    }
    let (th_a, th_b) = (interp(pct, th, from_pct), interp(pct, th, to_pct));
    let (m_a, m_b) = (interp(pct, m, from_pct), interp(pct, m, to_pct));
    let (lo, hi) = idx
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &i| {
            (l.min(th[i]), h.max(th[i]))
        });
    let spread = (hi - lo).max(th_a.max(th_b) - th_a.min(th_b));
    let name = match joint {
        Joint::Knee => "knee",
        Joint::Ankle => "ankle",
    };
    if spread < MIN_ANGLE_SPREAD_RAD {
        return Err(Error::DegenerateFit {
            name,
            spread_rad: spread,
        });
    }
    let (k, c) = match method {
        FitMethod::Secant => {
            if (th_b - th_a).abs() < MIN_ANGLE_SPREAD_RAD {
                return Err(Error::DegenerateFit {
                    name,
                    spread_rad: (th_b - th_a).abs(),
                });
            }
            let k = (m_b - m_a) / (th_b - th_a);
            (k, m_a - k * th_a)
        }
        FitMethod::LeastSquares => {
            let nf = idx.len() as f64;
            let tm = idx.iter().map(|&i| th[i]).sum::<f64>() / nf;
            let mm = idx.iter().map(|&i| m[i]).sum::<f64>() / nf;
            let sxy: f64 = idx.iter().map(|&i| (th[i] - tm) * (m[i] - mm)).sum();
            let sxx: f64 = idx.iter().map(|&i| (th[i] - tm).powi(2)).sum();
            if sxx.is_nan() || sxx <= 0.0 {
                // the samples inside all have one angle (the spread above came from the
                // interpolated end points): the least-squares slope is 0/0
                return Err(Error::DegenerateFit {
                    name,
                    spread_rad: hi - lo,
                });
            }
            let k = sxy / sxx;
            (k, mm - k * tm)
        }
    };
    let nf = idx.len() as f64;
    let mm = idx.iter().map(|&i| m[i]).sum::<f64>() / nf;
    let ss_res: f64 = idx.iter().map(|&i| (m[i] - k * th[i] - c).powi(2)).sum();
    let ss_tot: f64 = idx.iter().map(|&i| (m[i] - mm).powi(2)).sum();
    let r_squared = if ss_tot > 0.0 {
        1.0 - ss_res / ss_tot
    } else {
        1.0
    };
    // path integral ∫ M dθ with interpolated end points
    let mut path: Vec<(f64, f64)> = vec![(th_a, m_a)];
    path.extend(
        idx.iter()
            .filter(|&&i| pct[i] > from_pct && pct[i] < to_pct)
            .map(|&i| (th[i], m[i])),
    );
    path.push((th_b, m_b));
    let joint_energy: f64 = path
        .windows(2)
        .map(|w| 0.5 * (w[0].1 + w[1].1) * (w[1].0 - w[0].0))
        .sum();
    let spring_energy = 0.5 * k * (th_b * th_b - th_a * th_a) + c * (th_b - th_a);
    for (what, v) in [
        ("fit stiffness", k),
        ("fit intercept", c),
        ("fit R²", r_squared),
        ("fit spring energy", spring_energy),
        ("fit joint energy", joint_energy),
    ] {
        // angles and moments are finite (validated records), but their sums and products
        // can overflow for values near f64::MAX
        ensure_finite(what, v)?;
    }
    Ok(LinearFit {
        method,
        from_pct,
        to_pct,
        stiffness_n_m_per_kg_rad: k,
        intercept_n_m_per_kg: c,
        r_squared,
        samples: idx.len(),
        angle_from_rad: th_a,
        angle_to_rad: th_b,
        spring_energy_j_per_kg: spring_energy,
        joint_energy_j_per_kg: joint_energy,
    })
}
