//! Passive storage elements driven by the measured joint angles: the conceptual design of the
//! report's Figures 1.3 and 1.4 (C1 knee torsion spring, C2 knee–ankle coupling spring via
//! lever arms, C3 heel–ankle spring).
//!
//! Each element is a linear spring whose elongation is a linear function of the joint angles,
//! engaged (clutched) over a window of the cycle:
//! ```text
//! s(t) = r_k θk(t) + r_a θa(t) − s₀        s₀ = r_k θk + r_a θa at engagement (H = 0 there)
//! H    = ½ k s²   (J/kg)                   while engaged; the element is slack otherwise
//!                                           (tension-only elements: s → max(s, 0))
//! M_j  = k s r_j  (N·m/kg)                 moment on joint j, crate convention (opposing +θ)
//! dH/dt = Σ_j M_j θ̇_j = −(joint power the element takes)
//! ```
//! `r` is in m/rad for linear springs and 1 for the torsion spring; only `k r_i r_j` enters
//! moments and energies, so for a single-lever element `k r²` is the torsional stiffness. A
//! window whose start exceeds its end wraps through heel strike (100 % → 0 %), treating the
//! stride as periodic.
//!
//! [`fit_storage`] chooses the stiffnesses `k ≥ 0` by least squares of the elements' summed
//! moments against the measured moments over their windows; [`storage_ledger`] gives, per
//! element and phase, the energy stored and returned, and the muscle work that remains
//! (`P_muscle = P_joint + Σ dH/dt`).

use crate::energy::{PhaseWindows, Window};
use crate::error::{Error, Result, ensure_finite};
use crate::record::{CycleRecord, Joint};

/// One spring of the conceptual design.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SpringElement {
    /// Name (`C1`, `C2`, `C3`).
    pub name: String,
    /// Lever `r_k` of the knee angle in the elongation (m/rad, 1 for a torsion spring).
    pub knee_lever: f64,
    /// Lever `r_a` of the ankle angle in the elongation (m/rad, 1 for a torsion spring).
    pub ankle_lever: f64,
    /// Engagement window (% of cycle; `from > to` wraps through heel strike).
    pub engaged: Window,
    /// A cable-like spring that is slack in compression: `H = ½ k max(s, 0)²`.
    pub tension_only: bool,
}

impl SpringElement {
    /// A validated element.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for levers or window bounds, [`Error::OutOfRange`] for a window
    /// outside [0, 100] %, [`Error::DegenerateDesign`] if both levers are zero.
    pub fn new(
        name: &str,
        knee_lever: f64,
        ankle_lever: f64,
        engaged: Window,
        tension_only: bool,
    ) -> Result<Self> {
        ensure_finite("knee_lever", knee_lever)?;
        ensure_finite("ankle_lever", ankle_lever)?;
        for v in [engaged.from_pct, engaged.to_pct] {
            ensure_finite("engagement window (%)", v)?;
            if !(0.0..=100.0).contains(&v) {
                return Err(Error::OutOfRange {
                    name: "engagement window (%)",
                    value: v,
                    min: 0.0,
                    max: 100.0,
                });
            }
        }
        if knee_lever == 0.0 && ankle_lever == 0.0 {
            return Err(Error::DegenerateDesign {
                what: "spring element without levers",
            });
        }
        Ok(Self {
            name: name.to_owned(),
            knee_lever,
            ankle_lever,
            engaged,
            tension_only,
        })
    }

    /// The spring's effective deflection: `max(s, 0)` for a tension-only spring, else `s`.
    pub fn deflection(&self, s: f64) -> f64 {
        if self.tension_only { s.max(0.0) } else { s }
    }

    /// The elongation `s − s₀` (m, or rad for a torsion spring) on the samples of the
    /// engagement window, in time order: `(sample index, s − s₀)`. A wrapping window lists the
    /// samples from its start to 100 %, then from 0 % to its end.
    pub fn elongation_path(&self, cycle: &CycleRecord) -> Vec<(usize, f64)> {
        let idx = window_indices(cycle.percent(), self.engaged);
        let s0 = idx.first().map_or(0.0, |&i| raw_elongation(cycle, self, i));
        idx.into_iter()
            .map(|i| (i, raw_elongation(cycle, self, i) - s0))
            .collect()
    }

    fn lever(&self, joint: Joint) -> f64 {
        match joint {
            Joint::Knee => self.knee_lever,
            Joint::Ankle => self.ankle_lever,
        }
    }
}

/// The three elements of Figure 1.4 with engagement windows from the stride's events:
/// C1 (knee torsion spring, `s = θk`, two-sided) over A1's window, push-off → maximum swing knee flexion;
/// C2 (thigh–foot spring, `s = −r θk + ρ r θa`: stretched by knee extension and ankle
/// dorsiflexion) from the maximum swing knee flexion through heel strike to toe-off (late
/// swing A2, stance A3, released in push-off G); C3 (heel spring, `s = r θa`) from heel strike
/// to toe-off. C2 and C3 are tension-only (cables to the foot, slack in compression).
/// `lever_m` is `r` (m), `ankle_ratio` is `ρ = r_a / r_k` of C2.
///
/// # Errors
/// As [`SpringElement::new`], and [`Error::NonPositive`] for `lever_m` or `ankle_ratio`.
pub fn conceptual_design_fig_1_4(
    windows: &PhaseWindows,
    toe_off_pct: f64,
    lever_m: f64,
    ankle_ratio: f64,
) -> Result<Vec<SpringElement>> {
    crate::error::ensure_positive("lever_m", lever_m)?;
    crate::error::ensure_positive("ankle_ratio", ankle_ratio)?;
    Ok(vec![
        SpringElement::new("C1", 1.0, 0.0, windows.a1_knee, false)?,
        SpringElement::new(
            "C2",
            -lever_m,
            ankle_ratio * lever_m,
            Window {
                from_pct: windows.a2_knee.from_pct,
                to_pct: toe_off_pct,
            },
            true,
        )?,
        SpringElement::new(
            "C3",
            0.0,
            lever_m,
            Window {
                from_pct: 0.0,
                to_pct: toe_off_pct,
            },
            true,
        )?,
    ])
}

/// Sample indices of a (possibly wrapping) window, in time order.
fn window_indices(pct: &[f64], w: Window) -> Vec<usize> {
    let inside = |p: f64, a: f64, b: f64| p >= a && p <= b;
    if w.from_pct <= w.to_pct {
        (0..pct.len())
            .filter(|&i| inside(pct[i], w.from_pct, w.to_pct))
            .collect()
    } else {
        // [from, 100] then [0, to]: the 100 % sample and the 0 % sample are the same instant
        // of two strides (equal for a periodic gait; the measured stride is nearly periodic)
        let mut v: Vec<usize> = (0..pct.len()).filter(|&i| pct[i] >= w.from_pct).collect();
        v.extend((0..pct.len()).filter(|&i| inside(pct[i], 0.0, w.to_pct)));
        v
    }
}

/// Elongation `r_k θk + r_a θa` of `e` at sample `i` (before subtracting `s₀`).
fn raw_elongation(cycle: &CycleRecord, e: &SpringElement, i: usize) -> f64 {
    e.knee_lever * cycle.knee().angle_rad[i] + e.ankle_lever * cycle.ankle().angle_rad[i]
}

/// Fitted stiffnesses of a design.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FittedStorage {
    /// The elements.
    pub elements: Vec<SpringElement>,
    /// Stiffness `k ≥ 0` of each element (N/m/kg for linear springs, N·m/kg/rad for torsion).
    pub stiffness: Vec<f64>,
    /// RMS of the measured moments over the fitted samples (N·m/kg).
    pub moment_rms_n_m_per_kg: f64,
    /// RMS of measured − element moments over the same samples (N·m/kg).
    pub residual_rms_n_m_per_kg: f64,
}

/// Solves the small symmetric system `A x = b` by Gaussian elimination with partial
/// pivoting; `None` if singular.
fn solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    let n = b.len();
    let scale = a.iter().flatten().fold(0.0_f64, |m, v| m.max(v.abs()));
    for c in 0..n {
        let p = (c..n).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[p][c].abs() <= 1e-12 * scale {
            return None;
        }
        a.swap(c, p);
        b.swap(c, p);
        for r in c + 1..n {
            let f = a[r][c] / a[c][c];
            for k in c..n {
                a[r][k] -= f * a[c][k];
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = vec![0.0; n];
    for c in (0..n).rev() {
        let s: f64 = (c + 1..n).map(|k| a[c][k] * x[k]).sum();
        x[c] = (b[c] - s) / a[c][c];
    }
    Some(x)
}

/// Least-squares stiffnesses `k ≥ 0` of `elements` so that the elements' summed moments match
/// the measured knee and ankle moments on every sample where at least one element is engaged.
/// Elements whose unconstrained fit is negative, and tension-only elements that never stretch,
/// are set to zero (slack) and the rest refitted.
///
/// # Errors
/// [`Error::MissingQuantity`] without moments; [`Error::DegenerateFit`] if an element's
/// elongation never changes over its window; [`Error::DegenerateDesign`] if the elements'
/// moments are linearly dependent or `elements` is empty; the errors of
/// [`SpringElement::new`] for an element built by hand with invalid fields;
/// [`Error::NonFinite`] if a fitted value overflows (levers or angles near `f64::MAX`).
///
/// The active-set loop drops one element per pass, so it ends after at most
/// `elements.len() + 1` least-squares solves.
pub fn fit_storage(cycle: &CycleRecord, elements: &[SpringElement]) -> Result<FittedStorage> {
    if elements.is_empty() {
        return Err(Error::DegenerateDesign {
            what: "no storage elements",
        });
    }
    for el in elements {
        // the fields are public: a hand-built element gets the checks of `SpringElement::new`
        SpringElement::new(
            &el.name,
            el.knee_lever,
            el.ankle_lever,
            el.engaged,
            el.tension_only,
        )?;
    }
    let mk = cycle.knee().moments()?;
    let ma = cycle.ankle().moments()?;
    let n = cycle.percent().len();
    // basis[e][i] = (knee, ankle) moment per unit stiffness of element e at sample i
    let mut basis = vec![vec![None; n]; elements.len()];
    let mut used = vec![false; n];
    for (e, el) in elements.iter().enumerate() {
        let s = el.elongation_path(cycle);
        let spread = s.iter().fold(0.0_f64, |m, &(_, v)| m.max(v.abs()));
        if spread
            < crate::stiffness::MIN_ANGLE_SPREAD_RAD * el.knee_lever.abs().max(el.ankle_lever.abs())
        {
            return Err(Error::DegenerateFit {
                name: "storage element elongation",
                spread_rad: spread,
            });
        }
        for (i, v) in s {
            let v = el.deflection(v);
            basis[e][i] = Some((v * el.lever(Joint::Knee), v * el.lever(Joint::Ankle)));
            used[i] = true;
        }
    }
    let samples: Vec<usize> = (0..n).filter(|&i| used[i]).collect();
    // a tension-only element that never stretches stays slack: k = 0
    let mut active: Vec<bool> = basis
        .iter()
        .map(|b| b.iter().flatten().any(|&(x, y)| x != 0.0 || y != 0.0))
        .collect();
    let mut k = vec![0.0; elements.len()];
    loop {
        let act: Vec<usize> = (0..elements.len()).filter(|&e| active[e]).collect();
        let mut a = vec![vec![0.0; act.len()]; act.len()];
        let mut b = vec![0.0; act.len()];
        for &i in &samples {
            let phi: Vec<(f64, f64)> = act
                .iter()
                .map(|&e| basis[e][i].unwrap_or((0.0, 0.0)))
                .collect();
            for (r, pr) in phi.iter().enumerate() {
                b[r] += pr.0 * mk[i] + pr.1 * ma[i];
                for (c, pc) in phi.iter().enumerate() {
                    a[r][c] += pr.0 * pc.0 + pr.1 * pc.1;
                }
            }
        }
        let x = if act.is_empty() {
            Vec::new()
        } else {
            solve(a, b).ok_or(Error::DegenerateDesign {
                what: "storage elements with linearly dependent moments",
            })?
        };
        k.iter_mut().for_each(|v| *v = 0.0);
        for (j, &e) in act.iter().enumerate() {
            k[e] = x[j];
        }
        match act.iter().copied().min_by(|&p, &q| k[p].total_cmp(&k[q])) {
            Some(worst) if k[worst] < 0.0 => {
                active[worst] = false;
            }
            _ => break,
        }
    }
    let (mut ss_m, mut ss_r) = (0.0, 0.0);
    for &i in &samples {
        let (mut fk, mut fa) = (0.0, 0.0);
        for e in 0..elements.len() {
            if let Some((bk, ba)) = basis[e][i] {
                fk += k[e] * bk;
                fa += k[e] * ba;
            }
        }
        ss_m += mk[i] * mk[i] + ma[i] * ma[i];
        ss_r += (mk[i] - fk).powi(2) + (ma[i] - fa).powi(2);
    }
    let m = (2 * samples.len()).max(1) as f64;
    let fitted = FittedStorage {
        elements: elements.to_vec(),
        stiffness: k,
        moment_rms_n_m_per_kg: (ss_m / m).sqrt(),
        residual_rms_n_m_per_kg: (ss_r / m).sqrt(),
    };
    // levers and angles are finite, but the normal equations square them: values near
    // f64::MAX overflow (∞ − ∞ = NaN in the elimination)
    for &v in &fitted.stiffness {
        ensure_finite("storage stiffness", v)?;
    }
    ensure_finite("moment RMS (N·m/kg)", fitted.moment_rms_n_m_per_kg)?;
    ensure_finite("residual RMS (N·m/kg)", fitted.residual_rms_n_m_per_kg)?;
    Ok(fitted)
}

/// Energy exchanged by one element (J/kg).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ElementLedger {
    /// Element name.
    pub name: String,
    /// Energy stored (ΔH > 0) in each of the windows A1, A2, A3 (J/kg).
    pub stored_a1_a2_a3_j_per_kg: [f64; 3],
    /// Energy returned (ΔH < 0) during the push-off window G (J/kg).
    pub returned_in_g_j_per_kg: f64,
    /// Total stored and total returned over the engagement (J/kg).
    pub stored_total_j_per_kg: f64,
    /// Total returned over the engagement (J/kg).
    pub returned_total_j_per_kg: f64,
    /// Energy still in the spring when it disengages (J/kg) = stored − returned.
    pub left_at_release_j_per_kg: f64,
}

/// The storage elements against the measured energies of Figure 1.1.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct StorageLedger {
    /// Per element.
    pub elements: Vec<ElementLedger>,
    /// Muscle absorption left in A1, A2 (knee) and A3 (ankle) with the springs in parallel
    /// (J/kg).
    pub muscle_absorption_a1_a2_a3_j_per_kg: [f64; 3],
    /// Muscle generation left in the push-off window G (J/kg).
    pub muscle_generation_g_j_per_kg: f64,
    /// Positive muscle work of knee + ankle over the stride, without and with the springs
    /// (J/kg).
    pub muscle_positive_work_j_per_kg: [f64; 2],
}

/// Is `p` (the midpoint of a sample interval) inside the (non-wrapping) window `w`?
fn in_window(p: f64, w: Window) -> bool {
    p >= w.from_pct && p <= w.to_pct
}

/// Energy ledger of `fitted` over the stride, with the Figure 1.1 windows.
///
/// Per sample interval, `ΔH` of an engaged element is attributed to the window that contains
/// the interval's midpoint; `Σ ΔH⁺ − Σ ΔH⁻ = H(release)` exactly (a wrapping window also
/// counts, in its totals only, the jump of `H` between the 100 % and 0 % samples). Muscle powers are
/// `P_muscle = P_joint + dH/dt` per joint (the torsion/linear springs in parallel), integrated
/// with the trapezoid rule over the same intervals.
///
/// # Errors
/// [`Error::MissingQuantity`] without powers; [`Error::DimensionMismatch`] if `fitted` (public
/// fields) has not one stiffness per element; [`Error::NonFinite`] /
/// [`Error::NonPositive`] for a stiffness that is not finite and ≥ 0, a non-finite window,
/// or a ledger energy that overflows; the errors of [`SpringElement::new`] for an invalid
/// element.
pub fn storage_ledger(
    cycle: &CycleRecord,
    fitted: &FittedStorage,
    windows: &PhaseWindows,
) -> Result<StorageLedger> {
    if fitted.stiffness.len() != fitted.elements.len() {
        return Err(Error::DimensionMismatch {
            name: "storage stiffness",
            expected: fitted.elements.len(),
            got: fitted.stiffness.len(),
        });
    }
    for (el, &k) in fitted.elements.iter().zip(&fitted.stiffness) {
        SpringElement::new(
            &el.name,
            el.knee_lever,
            el.ankle_lever,
            el.engaged,
            el.tension_only,
        )?;
        ensure_finite("storage stiffness", k)?;
        if k < 0.0 {
            return Err(Error::NonPositive {
                name: "storage stiffness",
                value: k,
            });
        }
    }
    for w in [
        windows.a1_knee,
        windows.a2_knee,
        windows.a3_ankle,
        windows.g_ankle,
    ] {
        ensure_finite("window start (%)", w.from_pct)?;
        ensure_finite("window end (%)", w.to_pct)?;
    }
    let pct = cycle.percent();
    let t = cycle.stride_time_s();
    let n = pct.len();
    let pk = cycle.knee().powers()?;
    let pa = cycle.ankle().powers()?;
    // per interval [i, i+1]: energy flowing into the springs from each joint (J/kg)
    let mut into_k = vec![0.0; n - 1];
    let mut into_a = vec![0.0; n - 1];
    let mut elements = Vec::new();
    let phase = [windows.a1_knee, windows.a2_knee, windows.a3_ankle];
    for (el, &k) in fitted.elements.iter().zip(&fitted.stiffness) {
        let s = el.elongation_path(cycle);
        let mut led = ElementLedger {
            name: el.name.clone(),
            stored_a1_a2_a3_j_per_kg: [0.0; 3],
            returned_in_g_j_per_kg: 0.0,
            stored_total_j_per_kg: 0.0,
            returned_total_j_per_kg: 0.0,
            left_at_release_j_per_kg: 0.0,
        };
        for w in s.windows(2) {
            let ((i, s0), (j, s1)) = (w[0], w[1]);
            let (d0, d1) = (el.deflection(s0), el.deflection(s1));
            let dh = 0.5 * k * (d1 * d1 - d0 * d0);
            if j != i + 1 {
                // the wrap 100 % → 0 %: no time passes; the non-periodicity of the measured
                // stride changes H here, counted in the totals only
                if dh > 0.0 {
                    led.stored_total_j_per_kg += dh;
                } else {
                    led.returned_total_j_per_kg -= dh;
                }
                continue;
            }
            // split ΔH between the joints by their share of the elongation change
            let dsk = el.knee_lever * (cycle.knee().angle_rad[j] - cycle.knee().angle_rad[i]);
            let dsa = el.ankle_lever * (cycle.ankle().angle_rad[j] - cycle.ankle().angle_rad[i]);
            if dsk + dsa != 0.0 {
                into_k[i] += dh * dsk / (dsk + dsa);
                into_a[i] += dh * dsa / (dsk + dsa);
            }
            let mid = 0.5 * (pct[i] + pct[j]);
            if dh > 0.0 {
                led.stored_total_j_per_kg += dh;
                for (p, w) in phase.iter().enumerate() {
                    if in_window(mid, *w) {
                        led.stored_a1_a2_a3_j_per_kg[p] += dh;
                    }
                }
            } else {
                led.returned_total_j_per_kg -= dh;
                if in_window(mid, windows.g_ankle) {
                    led.returned_in_g_j_per_kg -= dh;
                }
            }
        }
        led.left_at_release_j_per_kg = led.stored_total_j_per_kg - led.returned_total_j_per_kg;
        elements.push(led);
    }
    let mut absorb = [0.0; 3];
    let mut gen_g = 0.0;
    let mut work = [0.0; 2];
    for i in 0..n - 1 {
        let dt = t * (pct[i + 1] - pct[i]) / 100.0;
        let mid = 0.5 * (pct[i] + pct[i + 1]);
        let ek = 0.5 * (pk[i] + pk[i + 1]) * dt; // joint energy generated in the interval
        let ea = 0.5 * (pa[i] + pa[i + 1]) * dt;
        let (mk, ma) = (ek + into_k[i], ea + into_a[i]);
        work[0] += ek.max(0.0) + ea.max(0.0);
        work[1] += mk.max(0.0) + ma.max(0.0);
        for (p, w) in phase.iter().enumerate() {
            if in_window(mid, *w) {
                absorb[p] += (-(if p < 2 { mk } else { ma })).max(0.0);
            }
        }
        if in_window(mid, windows.g_ankle) {
            gen_g += ma.max(0.0);
        }
    }
    let ledger = StorageLedger {
        elements,
        muscle_absorption_a1_a2_a3_j_per_kg: absorb,
        muscle_generation_g_j_per_kg: gen_g,
        muscle_positive_work_j_per_kg: work,
    };
    // ½ k s² and the power integrals overflow for stiffnesses, levers or powers near f64::MAX
    let mut all: Vec<f64> = ledger
        .elements
        .iter()
        .flat_map(|e| {
            e.stored_a1_a2_a3_j_per_kg.into_iter().chain([
                e.returned_in_g_j_per_kg,
                e.stored_total_j_per_kg,
                e.returned_total_j_per_kg,
                e.left_at_release_j_per_kg,
            ])
        })
        .collect();
    all.extend(ledger.muscle_absorption_a1_a2_a3_j_per_kg);
    all.push(ledger.muscle_generation_g_j_per_kg);
    all.extend(ledger.muscle_positive_work_j_per_kg);
    for v in all {
        ensure_finite("storage ledger energy (J/kg)", v)?;
    }
    Ok(ledger)
}
