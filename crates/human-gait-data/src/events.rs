//! Gait events detected from the data (report section 1.1): heel strike, push-off (heel-off)
//! and toe-off of one foot.
//!
//! Methods (all on sampled series, one value per frame):
//! ```text
//! heel strike  kinematic: after each forward extreme of the heel relative to the hip
//!              (max of x_heel − x_hip, Zeni et al. 2008), the first local minimum of the heel
//!              height (the heel lands);   cross-check: onset of the vertical GRF
//! toe-off      first frame after heel strike with vertical GRF ≤ threshold;
//!              cross-check: minimum of x_toe − x_hip (Zeni et al. 2008)
//! push-off     heel-off: first frame after which the heel height stays above its
//!              foot-flat level (median over the first half of stance) + `heel_rise_m`
//!              until toe-off
//! ```
//! Indices are 0-based sample indices; [`DetectedStride::to_events`] turns them into times.

use crate::error::{Error, Result, ensure_positive};
use crate::record::GaitEvents;

/// Thresholds of the event detection.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct EventDetection {
    /// Vertical GRF below which the foot is off the ground (N/kg). Default 0.3 N/kg
    /// (≈ 3 % of body weight, the usual 20 N for a 60 kg subject).
    pub grf_threshold_n_per_kg: f64,
    /// Heel rise above its foot-flat level that marks heel-off (m). Default 0.01 m (twice the
    /// ±0.5 cm scatter of the Appendix A heel marker during foot-flat).
    pub heel_rise_m: f64,
}

impl Default for EventDetection {
    fn default() -> Self {
        Self {
            grf_threshold_n_per_kg: 0.3,
            heel_rise_m: 0.01,
        }
    }
}

impl EventDetection {
    /// Validated thresholds.
    ///
    /// # Errors
    /// [`Error::NonFinite`] / [`Error::NonPositive`].
    pub fn new(grf_threshold_n_per_kg: f64, heel_rise_m: f64) -> Result<Self> {
        ensure_positive("grf_threshold_n_per_kg", grf_threshold_n_per_kg)?;
        ensure_positive("heel_rise_m", heel_rise_m)?;
        Ok(Self {
            grf_threshold_n_per_kg,
            heel_rise_m,
        })
    }
}

/// Marker and force series of one foot (one value per sample).
#[derive(Debug, Clone, Copy)]
pub struct FootSignals<'a> {
    /// Sample times (s).
    pub time_s: &'a [f64],
    /// Hip marker, horizontal (m).
    pub hip_x_m: &'a [f64],
    /// Heel marker, horizontal (m).
    pub heel_x_m: &'a [f64],
    /// Heel marker, height (m).
    pub heel_y_m: &'a [f64],
    /// Toe marker, horizontal (m).
    pub toe_x_m: &'a [f64],
    /// Vertical ground reaction force (N/kg); zero off the force plate.
    pub vertical_grf_n_per_kg: &'a [f64],
}

/// The events of one stride, as sample indices.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DetectedStride {
    /// Heel strike starting the stride (kinematic).
    pub heel_strike: usize,
    /// Next heel strike of the same foot (kinematic).
    pub next_heel_strike: usize,
    /// Toe-off (GRF).
    pub toe_off: usize,
    /// Push-off = heel-off (heel marker).
    pub push_off: usize,
    /// Cross-check: first sample of the GRF contact containing the stride's start, if the foot
    /// lands on the force plate.
    pub heel_strike_grf: Option<usize>,
    /// Cross-check: toe-off from the minimum of `x_toe − x_hip`.
    pub toe_off_kinematic: Option<usize>,
}

impl DetectedStride {
    /// Event times on `time_s`.
    ///
    /// # Panics
    /// If an index is outside `time_s` (a stride detected on another series: programmer
    /// error).
    #[track_caller]
    pub fn to_events(&self, time_s: &[f64]) -> GaitEvents {
        GaitEvents {
            heel_strike_s: time_s[self.heel_strike],
            next_heel_strike_s: time_s[self.next_heel_strike],
            toe_off_s: Some(time_s[self.toe_off]),
            push_off_s: Some(time_s[self.push_off]),
        }
    }
}

#[track_caller]
fn same_len(s: &FootSignals<'_>) -> usize {
    let n = s.time_s.len();
    for (name, v) in [
        ("hip_x_m", s.hip_x_m),
        ("heel_x_m", s.heel_x_m),
        ("heel_y_m", s.heel_y_m),
        ("toe_x_m", s.toe_x_m),
        ("vertical_grf_n_per_kg", s.vertical_grf_n_per_kg),
    ] {
        assert_eq!(v.len(), n, "{name}: one value per sample");
    }
    n
}

/// Heel strikes from kinematics: after every forward extreme of `heel_x − hip_x` (a strict
/// local maximum above half the largest forward excursion), the first local minimum of the
/// heel height.
///
/// NaN samples never form an extreme (comparisons are false); fewer than 3 samples give none.
///
/// # Panics
/// If the slices have different lengths (programmer error).
#[track_caller]
pub fn heel_strikes(hip_x_m: &[f64], heel_x_m: &[f64], heel_y_m: &[f64]) -> Vec<usize> {
    assert_eq!(hip_x_m.len(), heel_x_m.len());
    assert_eq!(heel_y_m.len(), heel_x_m.len());
    let n = heel_x_m.len();
    if n < 3 {
        return Vec::new();
    }
    let d: Vec<f64> = heel_x_m.iter().zip(hip_x_m).map(|(h, p)| h - p).collect();
    let dmax = d.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if dmax <= 0.0 {
        return Vec::new();
    }
    let mut out: Vec<usize> = Vec::new();
    for i in 1..n - 1 {
        if !(d[i] > d[i - 1] && d[i] >= d[i + 1] && d[i] > 0.5 * dmax) {
            continue;
        }
        if let Some(j) = (i.max(1)..n - 1)
            .find(|&j| heel_y_m[j] < heel_y_m[j - 1] && heel_y_m[j] <= heel_y_m[j + 1])
            && out.last() != Some(&j)
        {
            out.push(j);
        }
    }
    out
}

/// First sample in `from..to` whose vertical GRF is at or below `threshold` (toe-off).
pub fn grf_off(grf: &[f64], from: usize, to: usize, threshold: f64) -> Option<usize> {
    (from..to.min(grf.len())).find(|&i| grf[i] <= threshold)
}

/// The first sample of the GRF contact that contains sample `at`, if `grf[at] > threshold`
/// or contact starts within `window` samples after `at`.
pub fn grf_onset(grf: &[f64], at: usize, window: usize, threshold: f64) -> Option<usize> {
    let n = grf.len();
    if at >= n {
        return None;
    }
    if grf[at] > threshold {
        let mut i = at;
        while i > 0 && grf[i - 1] > threshold {
            i -= 1;
        }
        // a contact that started at the first sample has no visible onset
        return (i > 0).then_some(i);
    }
    // saturating: `window = usize::MAX` overflowed (a panic in debug builds)
    (at..at.saturating_add(window).saturating_add(1).min(n)).find(|&i| grf[i] > threshold)
}

/// Heel-off: first sample after which the heel stays above its foot-flat level + `rise` until
/// `toe_off` (exclusive). The foot-flat level is the median heel height over the first half of
/// `[heel_strike, toe_off)`.
///
/// # Examples
/// ```
/// // heel on the ground at 4 cm (± 3 mm scatter), rising from sample 7
/// let y = [0.040, 0.043, 0.038, 0.041, 0.040, 0.046, 0.042, 0.055, 0.070, 0.090];
/// assert_eq!(human_gait_data::heel_off(&y, 0, 10, 0.01), Some(7));
/// ```
pub fn heel_off(heel_y_m: &[f64], heel_strike: usize, toe_off: usize, rise: f64) -> Option<usize> {
    // saturating: `heel_strike = usize::MAX` overflowed (a panic in debug builds)
    if toe_off <= heel_strike.saturating_add(2) || toe_off > heel_y_m.len() {
        return None;
    }
    let half = heel_strike + (toe_off - heel_strike) / 2;
    let mut flat: Vec<f64> = heel_y_m[heel_strike..half.max(heel_strike + 1)].to_vec();
    flat.sort_by(f64::total_cmp);
    let level = flat[flat.len() / 2] + rise;
    let last_low = (heel_strike..toe_off)
        .rev()
        .find(|&i| heel_y_m[i] <= level)?;
    (last_low + 1 < toe_off).then_some(last_low + 1)
}

/// Toe-off cross-check: the minimum of `toe_x − hip_x` in `from..to` (clipped to the data;
/// `None` for an empty range).
///
/// # Panics
/// If the slices have different lengths (programmer error).
#[track_caller]
pub fn toe_behind_hip_min(
    hip_x_m: &[f64],
    toe_x_m: &[f64],
    from: usize,
    to: usize,
) -> Option<usize> {
    assert_eq!(hip_x_m.len(), toe_x_m.len(), "one value per sample");
    (from..to.min(toe_x_m.len()))
        .min_by(|&a, &b| (toe_x_m[a] - hip_x_m[a]).total_cmp(&(toe_x_m[b] - hip_x_m[b])))
}

/// Detects the first complete stride (heel strike to heel strike) of the foot.
///
/// # Errors
/// [`Error::MissingEvent`] when fewer than two heel strikes, no toe-off between them, or no
/// heel-off before toe-off is found.
///
/// # Panics
/// If the series have different lengths (programmer error).
#[track_caller]
pub fn detect_stride(s: &FootSignals<'_>, cfg: &EventDetection) -> Result<DetectedStride> {
    let n = same_len(s);
    let (t0, t1) = match (s.time_s.first(), s.time_s.last()) {
        (Some(&a), Some(&b)) => (a, b),
        _ => (0.0, 0.0),
    };
    let hs = heel_strikes(s.hip_x_m, s.heel_x_m, s.heel_y_m);
    let (&h0, &h1) = match (hs.first(), hs.get(1)) {
        (Some(a), Some(b)) => (a, b),
        (Some(a), None) => {
            return Err(Error::MissingEvent {
                event: "next heel strike",
                from_s: s.time_s[*a],
                to_s: t1,
            });
        }
        _ => {
            return Err(Error::MissingEvent {
                event: "heel strike",
                from_s: t0,
                to_s: t1,
            });
        }
    };
    let missing = |event: &'static str| Error::MissingEvent {
        event,
        from_s: s.time_s[h0],
        to_s: s.time_s[h1],
    };
    let th = cfg.grf_threshold_n_per_kg;
    let toe_off = grf_off(s.vertical_grf_n_per_kg, h0 + 1, h1, th)
        .filter(|&i| i > h0 + 1)
        .ok_or_else(|| missing("toe-off"))?;
    let push_off =
        heel_off(s.heel_y_m, h0, toe_off, cfg.heel_rise_m).ok_or_else(|| missing("push-off"))?;
    debug_assert!(push_off < n);
    Ok(DetectedStride {
        heel_strike: h0,
        next_heel_strike: h1,
        toe_off,
        push_off,
        heel_strike_grf: grf_onset(s.vertical_grf_n_per_kg, h0, 3, th),
        toe_off_kinematic: toe_behind_hip_min(s.hip_x_m, s.toe_x_m, h0, h1),
    })
}

/// First % of cycle at which `grf` (sampled at `percent`) falls to `threshold` or below after
/// `after_pct`, by linear interpolation between samples (toe-off of cycle-averaged data).
///
/// For a finite % axis within `f64` range and any finite `grf` values (including
/// ±`f64::MAX`) a returned crossing is finite and lies between two samples; non-finite
/// samples and a NaN threshold never take part in a crossing.
///
/// # Panics
/// If the slices have different lengths (programmer error).
///
/// # Examples
/// ```
/// let pct = [0.0, 20.0, 40.0, 60.0, 80.0];
/// let grf = [5.0, 10.0, 9.0, 1.0, 0.0];
/// // falls through 0.5 between 60 % (1.0) and 80 % (0.0): at 70 %
/// let to = human_gait_data::grf_crossing_pct(&pct, &grf, 10.0, 0.5).unwrap();
/// approx::assert_abs_diff_eq!(to, 70.0, epsilon = 1e-12);
/// ```
#[track_caller]
pub fn grf_crossing_pct(
    percent: &[f64],
    grf: &[f64],
    after_pct: f64,
    threshold: f64,
) -> Option<f64> {
    assert_eq!(percent.len(), grf.len());
    (1..percent.len()).find_map(|i| {
        let (a, b) = (grf[i - 1], grf[i]);
        let finite = a.is_finite() && b.is_finite();
        (finite && percent[i] > after_pct && a > threshold && b <= threshold).then(|| {
            let mut frac = (a - threshold) / (a - b);
            if !frac.is_finite() {
                // a − b or a − threshold overflowed (values near ±f64::MAX: ∞/∞ = NaN);
                // halved values give the same fraction in [0, 1]
                frac = (0.5 * a - 0.5 * threshold) / (0.5 * a - 0.5 * b);
            }
            percent[i - 1] + frac * (percent[i] - percent[i - 1])
        })
    })
}
