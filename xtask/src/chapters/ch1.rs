//! Chapter 1: physical properties of the human gait — gait events (section 1.1), joint power
//! and the energies A1, A2, A3, G (section 1.2.1, Figure 1.1), the stiffness of the knee and
//! ankle torque–angle loops (section 1.2.4, Figures 1.5, 1.6), and the natural-cadence angles.
//!
//! Data: Winter's Appendix A trial and natural-cadence ensemble angles, read from the
//! directory of `--gait-data DIR` / `VIA_GAIT_DATA` (copyrighted, never in the repository).
//! Without it every claim is `skipped` with [`GAIT_DATA_NOT_SUPPLIED`]; in CI it is an error.
//! Modelling choices: `docs/models/human-gait.md`; errata: `docs/errata/human-gait-data.md`.
//!
//! Claims (audit rules in `docs/audit.md`): a *reproduction* quotes a number or statement the
//! report prints (its `source` and its text of the number), with the tolerance of the printed
//! precision; values the report does not print (the cadence stated with the data, agreement
//! between the tables) are *checks*. Statements are judged by criteria whose thresholds are the
//! constants below, fixed before the data were analysed.

use std::path::Path;

use human_gait_data::{
    AppendixATrial, CsvMeta, CycleRecord, DetectedStride, EventDetection, FitMethod, FittedStorage,
    GaitRecord, Joint, LinearFit, PhaseEnergies, PhaseWindows, PowerSign, PowerSource, TrialParams,
    WINTER_APPENDIX_A_BODY_MASS_KG, Window, angle_max_pct, conceptual_design_fig_1_4,
    detect_stride, fit_linear, fit_storage, grf_crossing_pct, phase_energies, read_cycle_csv,
    storage_ledger, window_energy,
};
use nalgebra::{DMatrix, DVector};
use phs_core::{Dissipation, LinearPhs, PortHamiltonian, SkewSymmetric};
use serde::Serialize;

use super::Experiment;
use crate::harness::plot::{Plot, Style, panel};
use crate::harness::{
    Cause, ChapterPart, Claim, Criterion, Ctx, DataTable, Figure, GAIT_DATA_NOT_SUPPLIED,
    HarnessError, ROUND_OFF_FLOOR, Result, Snapshot, Tolerance,
};

/// The experiments of chapter 1.
pub fn experiments() -> Vec<Experiment> {
    vec![
        Experiment {
            id: "ch1.sec_1_1_gait_events",
            chapter: 1,
            title: "Section 1.1: heel strike, push-off and toe-off detected from the data",
            run: gait_events,
        },
        Experiment {
            id: "ch1.fig_1_1_power_flow",
            chapter: 1,
            title: "Figure 1.1: knee and ankle power, energies A1, A2, A3 and G",
            run: power_flow,
        },
        Experiment {
            id: "ch1.fig_1_5_knee_stiffness",
            chapter: 1,
            title: "Figure 1.5: knee torque–angle loop and linear elastic fits",
            run: knee_stiffness,
        },
        Experiment {
            id: "ch1.fig_1_6_ankle_stiffness",
            chapter: 1,
            title: "Figure 1.6: ankle torque–angle loop and linear elastic fits",
            run: ankle_stiffness,
        },
        Experiment {
            id: "ch1.fig_1_4_storage_elements",
            chapter: 1,
            title: "Figures 1.3–1.4: storage elements C1, C2, C3 driven by the measured angles",
            run: storage_elements,
        },
        Experiment {
            id: "ch1.natural_cadence_angles",
            chapter: 1,
            title: "Natural-cadence ensemble angles beside the Appendix A trial",
            run: natural_cadence,
        },
    ]
}

/// Points of the % of cycle grid (0.1 % steps): fine enough that linear resampling of the
/// 69.9 Hz samples changes no energy by more than 1e-4 J/kg (see the models document).
const CYCLE_POINTS: usize = 1001;
/// "About the 80 %": one significant digit, ±5 percentage points.
const SHARE_TOL: Tolerance = Tolerance::Abs(5.0);
/// "Almost the same" / "as much as the same amount": the report calls its own 0.35 J/kg
/// against 0.33 J/kg "almost complete balance"; at their printed precision (±0.005 on each of
/// the four energies) these differ by up to 0.355/0.315 − 1 = 13 %.
const ALMOST_EQUAL_REL: f64 = 0.13;
/// "Negligible" energy: it would print as 0.00 J/kg at the report's precision of the energies
/// (two decimals: below half a unit of the last digit).
const NEGLIGIBLE_J_PER_KG: f64 = 0.005;
/// A.5/A.7 print moments to 0.1 N·m, powers to 0.1 W, A.3 velocities to 0.01 rad/s:
/// |ΔP| ≤ 0.05 W + 0.05 N·m · |ω| + |M| · 0.005 rad/s ≲ 0.6 W → 0.011 W/kg (56.7 kg).
const PRINTED_POWER_TOL_W_PER_KG: f64 = 0.011;
/// §1.1's 180° phase shift of the other leg, tested on the trunk: the two halves of the stride
/// alike means at least this share of the power of the trunk's vertical oscillation in the even
/// harmonics of the stride frequency (a shift of exactly half a stride cancels the odd ones;
/// stride-to-stride variation and marker noise leave some). The rule is the majority: even
/// harmonics carry more than half the power, the boundary between a trunk driven once per stride
/// (one leg, odd harmonics) and twice per stride (two legs half a stride apart, even ones). It
/// is the one threshold that needs no reference to the data.
const EVEN_HARMONIC_SHARE: f64 = 0.5;
/// "Approximately linear": the line explains at least 90 % of the moment's variance.
const LINEAR_R2: f64 = 0.9;
/// A linear spring "reproduces" an absorption if its stored energy is within 25 % of it.
const SPRING_ENERGY_RTOL: f64 = 0.25;
/// Cadence stated with Winter's Appendix A tables (steps/min), to its printed 0.1.
const APPENDIX_A_CADENCE: f64 = 121.6;
/// Natural-cadence stride time (s) and mass (kg) of Winter's ensemble (from Winter 1991 via
/// BioMAC-Sim-Toolbox `Winter_normal.mat`).
const NATURAL_STRIDE_S: f64 = 1.1396;
/// Where the models document explains each choice (anchors of `docs/models/human-gait.md`).
const DOC_EVENTS: &str = "docs/models/human-gait.md#gait-events-section-11";
const DOC_AREAS: &str = "docs/models/human-gait.md#the-areas-a1-a2-a3-g-figure-11";
const DOC_STORAGE: &str = "docs/models/human-gait.md#storage-elements-c1-c2-c3-figures-1314";
/// Derivations of the errata (anchors of `docs/errata/human-gait-data.md`).
const ERR_PUSH_OFF: &str = "docs/errata/human-gait-data.md#push-off-instant";
const ERR_SPRING_LAW: &str = "docs/errata/human-gait-data.md#spring-law-without-rest-angle";
const ERR_ANKLE_UNIT: &str = "docs/errata/human-gait-data.md#ankle-angle-unit";

/// Which data our numbers come from, for the `data` causes.
const TRIAL_DATA: &str = "Winter's Appendix A trial (one subject, one stride at 121.6 \
                          steps/min) instead of the natural-cadence curves behind the report's \
                          figures (105.3 steps/min)";

/// Everything the chapter's experiments need, loaded once per experiment.
struct GaitData {
    trial: AppendixATrial,
    stride: DetectedStride,
    record: GaitRecord,
    cycle: CycleRecord,
    /// Winter's natural-cadence ensemble, if `winter-natural-cadence/angles.csv` exists.
    natural: Option<CycleRecord>,
}

impl GaitData {
    fn pct(&self, i: usize) -> f64 {
        self.record.percent_of(self.trial.time_s()[i])
    }
    fn push_off_pct(&self) -> f64 {
        self.pct(self.stride.push_off)
    }
    fn toe_off_pct(&self) -> f64 {
        self.pct(self.stride.toe_off)
    }
    /// Frame spacing in % of the stride.
    fn frame_pct(&self) -> f64 {
        let t = self.trial.time_s();
        100.0 * (t[1] - t[0]) / self.record.stride_time_s()
    }
    fn knee_max_flexion_pct(&self) -> Result<f64> {
        angle_max_pct(&self.cycle, Joint::Knee, self.toe_off_pct(), 100.0)
            .map_err(|e| HarnessError::experiment("ch1", e))
    }
    fn windows(&self) -> Result<PhaseWindows> {
        Ok(PhaseWindows::report_d5_1(
            self.push_off_pct(),
            self.toe_off_pct(),
            self.knee_max_flexion_pct()?,
        ))
    }
}

fn record_with(
    trial: &AppendixATrial,
    stride: &DetectedStride,
    source: PowerSource,
) -> human_gait_data::Result<GaitRecord> {
    trial.to_record(stride.to_events(trial.time_s()), source)
}

fn load_from(dir: &Path) -> human_gait_data::Result<GaitData> {
    let trial = AppendixATrial::read_dir(
        &dir.join("winter-appendix-a"),
        TrialParams::winter_appendix_a(),
    )?;
    let stride = detect_stride(&trial.foot_signals(), &EventDetection::default())?;
    let record = record_with(&trial, &stride, PowerSource::default())?;
    let cycle = record.resample_cycle(CYCLE_POINTS)?;
    let path = dir.join(NATURAL_FILE);
    let natural = if path.exists() {
        let text = std::fs::read_to_string(&path).map_err(|source| human_gait_data::Error::Io {
            path: path.clone(),
            source,
        })?;
        Some(read_cycle_csv(
            &path.display().to_string(),
            &text,
            &CsvMeta {
                body_mass_kg: Some(WINTER_APPENDIX_A_BODY_MASS_KG),
                stride_time_s: Some(NATURAL_STRIDE_S),
                ..CsvMeta::default()
            },
        )?)
    } else {
        None
    };
    Ok(GaitData {
        trial,
        stride,
        record,
        cycle,
        natural,
    })
}

/// The data, `None` without a data directory outside CI.
fn load(ctx: &Ctx, id: &str) -> Result<Option<GaitData>> {
    match ctx.gait_data_dir()? {
        None => Ok(None),
        Some(dir) => load_from(dir)
            .map(Some)
            .map_err(|e| HarnessError::experiment(id, e)),
    }
}

/// What a claim states, for skipped and evaluated claims alike.
struct Spec {
    id: &'static str,
    /// Where the report says it (for checks: the data the check is about).
    source: &'static str,
    what: &'static str,
    /// The report's text of the number, for numeric reproductions and errata.
    printed: Option<&'static str>,
    unit: &'static str,
}

impl Spec {
    /// A reproduction of the printed number at its printed precision.
    fn reproduce(&self, ours: f64) -> Claim {
        let p = self.printed.unwrap_or("");
        let tol = Tolerance::half_unit(p).unwrap_or(Tolerance::Abs(0.0));
        Claim::reproduce(self.id, 1, self.source, self.what, p, ours, self.unit, tol)
    }
    /// A reproduction of a statement.
    fn statement(&self, criterion: Criterion) -> Claim {
        Claim::statement(self.id, 1, self.source, self.what, criterion)
    }
    /// A check of ours judged by a criterion.
    fn check(&self, criterion: Criterion) -> Claim {
        Claim::check(self.id, 1, self.what, criterion)
    }
    /// A check of ours: `ours ≤ bound`.
    fn check_bound(&self, ours: f64, bound: f64) -> Claim {
        Claim::check_bound(self.id, 1, self.what, ours, bound, self.unit)
    }
    fn skipped(&self, reason: &str) -> Claim {
        Claim::skipped(
            self.id,
            1,
            self.source,
            self.what,
            self.printed,
            self.unit,
            reason,
        )
    }
}

/// Without a gait-data directory: every claim skipped with [`GAIT_DATA_NOT_SUPPLIED`] (short,
/// so that it is not a shared note), how to supply the data in the experiment's note.
fn skipped(specs: &[&Spec]) -> ChapterPart {
    let mut part = ChapterPart::new();
    part.note = "Set VIA_GAIT_DATA or pass --gait-data DIR: a directory holding \
                 winter-appendix-a/ with Winter's tables A1, A3, A4, A5 and A7 as CSV (and \
                 optionally winter-natural-cadence/angles.csv)."
        .to_string();
    part.claims = specs
        .iter()
        .map(|s| s.skipped(GAIT_DATA_NOT_SUPPLIED))
        .collect();
    part
}

/// The natural-cadence file, relative to the gait-data directory (optional).
const NATURAL_FILE: &str = "winter-natural-cadence/angles.csv";

fn no_natural(s: &Spec) -> Claim {
    s.skipped(&format!(
        "skipped: {NATURAL_FILE} is not in the gait-data directory"
    ))
}

/// `lo–hi` of `v`, and whether that range contains `paper` (within `half` of its ends).
fn span(v: &[f64], paper: f64, half: f64, digits: usize) -> String {
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let spans = lo - half <= paper && paper <= hi + half;
    format!(
        "{lo:.digits$}–{hi:.digits$}, which {} the report's {paper}",
        if spans { "spans" } else { "does not reach" }
    )
}

/// `max(a, b)/min(a, b) − 1`: how far two positive energies are from equal (∞ if one is ≤ 0).
fn rel_gap(a: f64, b: f64) -> f64 {
    let (lo, hi) = (a.min(b), a.max(b));
    if lo > 0.0 {
        hi / lo - 1.0
    } else {
        f64::INFINITY
    }
}

// ---------------------------------------------------------------------------------------
// Section 1.1: events

const TOE_OFF: Spec = Spec {
    id: "ch1.sec_1_1.toe_off_pct",
    source: "§1.1 (stance phase; toe-off)",
    what: "Toe-off occurs at 60 % of the gait cycle (stance lasts 60 % of the cycle)",
    printed: Some("60"),
    unit: "%",
};
const PUSH_OFF: Spec = Spec {
    id: "ch1.sec_1_1.push_off_pct",
    source: "§1.1 (push-off)",
    what: "Push-off (the heel starts to leave the ground) occurs at 40 % of the gait cycle",
    printed: Some("40"),
    unit: "%",
};
const HS_GRF: Spec = Spec {
    id: "ch1.sec_1_1.heel_strike_kinematic_vs_grf",
    source: "Appendix A tables A.1, A.5",
    what: "Heel strike from the heel marker agrees with the onset of the ground reaction \
           force (|Δt| at most one frame)",
    printed: None,
    unit: "s",
};
const TO_KIN: Spec = Spec {
    id: "ch1.sec_1_1.toe_off_grf_vs_kinematic",
    source: "Appendix A tables A.1, A.5",
    what: "Toe-off from the ground reaction force agrees with the toe-marker criterion \
           (|Δt| at most one frame)",
    printed: None,
    unit: "s",
};
const CADENCE: Spec = Spec {
    id: "ch1.appendix_a.cadence",
    source: "Appendix A tables A.1, A.4",
    what: "Cadence of the detected stride equals the 121.6 steps/min stated with the Appendix \
           A tables",
    printed: None,
    unit: "steps/min",
};
const NAT_TOE_OFF: Spec = Spec {
    id: "ch1.sec_1_1.natural_cadence_toe_off_pct",
    source: "§1.1 (stance phase; toe-off)",
    what: "Toe-off at 60 % of the cycle in Winter's natural-cadence ensemble (from its mean \
           vertical ground reaction force)",
    printed: Some("60"),
    unit: "%",
};
const SWING: Spec = Spec {
    id: "ch1.sec_1_1.swing_pct",
    source: "§1.1 (swing phase)",
    what: "Swing (toe-off to heel strike) takes 40 % of the gait cycle",
    printed: Some("40"),
    unit: "%",
};
const OTHER_LEG: Spec = Spec {
    id: "ch1.sec_1_1.other_leg_phase_shift",
    source: "§1.1",
    what: "The other leg goes through the same events with a 180° phase shift",
    printed: None,
    unit: "",
};
const PUSH_OFF_ERRATUM: Spec = Spec {
    id: "ch1.erratum.push_off_instant",
    source: "§1.1; captions of Figs. 1.5 and 1.6",
    what: "Push-off instant: §1.1 prints 40 % (the heel starts to leave the ground), the \
           captions of Figures 1.5 and 1.6 print 47 %",
    printed: Some("47"),
    unit: "%",
};

/// Heights (m) of the Table A.1 marker `name` (its `Y` column, cm in the table), by frame.
fn a1_marker_height(path: &Path, name: &str) -> std::result::Result<Vec<(i64, f64)>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let lines: Vec<Vec<&str>> = text
        .lines()
        .map(|l| l.split(',').map(str::trim).collect())
        .collect();
    let at = |line: usize, what: &str| format!("{}, line {}: {what}", path.display(), line + 1);
    let header = lines
        .iter()
        .position(|c| c.first().is_some_and(|x| x.eq_ignore_ascii_case("FRAME")))
        .ok_or_else(|| at(0, "no FRAME header"))?;
    let col = lines[header]
        .iter()
        .position(|x| x.eq_ignore_ascii_case(name))
        .ok_or_else(|| at(header, &format!("no {name} column")))?;
    let axes = lines
        .get(header + 1)
        .ok_or_else(|| at(header, "no X/Y row"))?;
    if axes
        .get(col + 1)
        .is_none_or(|x| !x.eq_ignore_ascii_case("Y"))
    {
        return Err(at(header + 1, &format!("{name} has no Y column")));
    }
    let mut out = Vec::new();
    for (i, c) in lines.iter().enumerate().skip(header + 2) {
        let Some(Ok(frame)) = c.first().map(|x| x.parse::<i64>()) else {
            continue;
        };
        let y: f64 = c
            .get(col + 1)
            .and_then(|x| x.parse().ok())
            .filter(|y: &f64| y.is_finite())
            .ok_or_else(|| at(i, &format!("{name} Y is not a number")))?;
        out.push((frame, y / 100.0));
    }
    Ok(out)
}

/// Share of the power (one-sided DFT, bins 1..n/2) of `y` over the frames `first..last` (one
/// stride, `last` excluded, the drift from `first` to `last` removed) in the even harmonics of
/// the stride frequency; `None` if a frame is missing.
fn even_harmonic_share(y: &[(i64, f64)], first: i64, last: i64) -> Option<f64> {
    let at = |f: i64| y.iter().find(|p| p.0 == f).map(|p| p.1);
    let n = usize::try_from(last - first).ok().filter(|&n| n >= 4)?;
    let (y0, y1) = (at(first)?, at(last)?);
    let v: Vec<f64> = (0..n)
        .map(|i| Some(at(first + i as i64)? - (y0 + (y1 - y0) * i as f64 / n as f64)))
        .collect::<Option<_>>()?;
    let mean = v.iter().sum::<f64>() / n as f64;
    let power = |k: usize| {
        let (mut re, mut im) = (0.0, 0.0);
        for (i, x) in v.iter().enumerate() {
            let a = std::f64::consts::TAU * (k * i % n) as f64 / n as f64;
            re += (x - mean) * a.cos();
            im -= (x - mean) * a.sin();
        }
        re * re + im * im
    };
    let p: Vec<f64> = (1..=n / 2).map(power).collect();
    let total: f64 = p.iter().sum();
    let even: f64 = p.iter().skip(1).step_by(2).sum();
    (total > 0.0).then(|| even / total)
}

const EVENT_SPECS: [&Spec; 9] = [
    &TOE_OFF,
    &PUSH_OFF,
    &HS_GRF,
    &TO_KIN,
    &CADENCE,
    &NAT_TOE_OFF,
    &SWING,
    &OTHER_LEG,
    &PUSH_OFF_ERRATUM,
];

/// Onset of the ankle's push-off generation: the last % of cycle before the peak ankle power
/// (between heel strike and toe-off) at which the power is not positive; and the peak's %.
fn ankle_generation_onset(cycle: &CycleRecord, to_pct: f64) -> Result<(f64, f64)> {
    let p = cycle
        .ankle()
        .powers()
        .map_err(|e| HarnessError::experiment("ch1", e))?;
    let pct = cycle.percent();
    let stance: Vec<usize> = (0..pct.len()).filter(|&i| pct[i] <= to_pct).collect();
    let peak = stance
        .iter()
        .copied()
        .max_by(|&a, &b| p[a].total_cmp(&p[b]))
        .unwrap_or(0);
    let onset = (0..=peak).rev().find(|&i| p[i] <= 0.0).unwrap_or(0);
    Ok((pct[onset], pct[peak]))
}

fn gait_events(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch1.sec_1_1_gait_events";
    let Some(d) = load(ctx, id)? else {
        return Ok(skipped(&EVENT_SPECS));
    };
    let err = |e: human_gait_data::Error| HarnessError::experiment(id, e);
    let t = d.trial.time_s();
    let dt = t[1] - t[0];
    let frame = |i: usize| d.trial.frames()[i];
    let s = &d.stride;
    let (to, po) = (d.toe_off_pct(), d.push_off_pct());
    let res = d.frame_pct();
    let mut part = ChapterPart::new();
    part.note = format!(
        "Appendix A trial, right foot: heel strike at frame {} (0 %), toe-off at frame {} (first \
         frame with vertical GRF ≤ 0.3 N/kg), next heel strike at frame {} (100 %); stride \
         {:.4} s, so one frame is {res:.2} % of the cycle and every event percentage has that \
         resolution. This trial is 15 % faster (121.6 steps/min) than the natural cadence of \
         the curves the report describes (105.3 steps/min).",
        frame(s.heel_strike),
        frame(s.toe_off),
        frame(s.next_heel_strike),
        d.record.stride_time_s()
    );
    let resolution_cause = || {
        Cause::data(format!(
            "{TRIAL_DATA}: toe-off is the first unloaded frame ({to:.1} %), the last loaded \
             frame is at {:.1} %, so the instant lies between the two",
            to - res
        ))
    };
    part.claims.push(
        TOE_OFF
            .reproduce(to)
            .because(resolution_cause())
            .note("The report's 60 % is the textbook round value for natural cadence."),
    );
    // sensitivity of heel-off to its threshold
    let rises = [0.005, 0.01, 0.015, 0.02];
    let mut po_sens = Vec::new();
    for r in rises {
        let cfg = EventDetection::new(0.3, r).map_err(err)?;
        let st = detect_stride(&d.trial.foot_signals(), &cfg).map_err(err)?;
        po_sens.push((r, d.pct(st.push_off)));
    }
    let po_values: Vec<f64> = po_sens.iter().map(|x| x.1).collect();
    let sens_text = po_values
        .iter()
        .map(|p| format!("{p:.1}"))
        .collect::<Vec<_>>()
        .join(" / ");
    part.claims.push(
        PUSH_OFF
            .reproduce(po)
            .because(Cause::model_choice(
                "heel-off = first frame after which the heel marker stays at least 1 cm above \
                 its foot-flat level until toe-off",
                DOC_EVENTS,
                format!(
                    "heel-rise threshold 0.5 / 1 / 1.5 / 2 cm: {sens_text} %, a range of {}",
                    span(&po_values, 40.0, 0.5, 1)
                ),
            ))
            .note(format!(
                "Heel-off at frame {}. The captions of Figures 1.5 and 1.6 put push-off at 47 % \
                 instead (erratum ch1.erratum.push_off_instant).",
                frame(s.push_off)
            )),
    );
    let hs_grf = s.heel_strike_grf.map(|i| (t[i] - t[s.heel_strike]).abs());
    part.claims.push(
        HS_GRF
            .check_bound(hs_grf.unwrap_or(f64::INFINITY), dt)
            .because(Cause::unexplained(
                "the kinematic and the force-plate heel strike were compared frame by frame",
            ))
            .note(
                "Kinematic heel strike: first heel-height minimum after the heel's forward \
                 extreme relative to the hip (Zeni et al. 2008). Bound: one frame (0.0143 s). \
                 The second heel strike is off the force plate and can only be found \
                 kinematically.",
            ),
    );
    let to_kin = s.toe_off_kinematic.map(|i| (t[i] - t[s.toe_off]).abs());
    part.claims.push(
        TO_KIN
            .check_bound(to_kin.unwrap_or(f64::INFINITY), dt)
            .because(Cause::unexplained(
                "the kinematic and the force-plate toe-off were compared frame by frame",
            ))
            .note(
                "Kinematic toe-off: minimum of x_toe − x_hip (Zeni et al. 2008). Bound: one \
                 frame.",
            ),
    );
    part.claims.push(
        Claim::check_close(
            CADENCE.id,
            1,
            CADENCE.what,
            APPENDIX_A_CADENCE,
            d.record.cadence_steps_per_min(),
            CADENCE.unit,
            Tolerance::Abs(0.05),
        )
        .because(Cause::unexplained(
            "the stride time was recomputed from the detected heel strikes and the TIME column",
        ))
        .note(format!(
            "Reference: the cadence stated with the tables, to its printed 0.1 steps/min. \
             Stride time {:.4} s = 69 frames of 0.0143 s (the printed TIME column; 69.9 Hz \
             would give 0.9871 s, the same cadence to 0.1). Winter's natural cadence: \
             {NATURAL_STRIDE_S} s = {:.1} steps/min.",
            d.record.stride_time_s(),
            120.0 / NATURAL_STRIDE_S
        )),
    );
    let nat_to = match &d.natural {
        Some(n) => {
            let g = n.vertical_grf_n_per_kg().ok_or_else(|| {
                HarnessError::experiment(id, "natural-cadence file without grf_y_BW")
            })?;
            let v = grf_crossing_pct(n.percent(), g, 10.0, 0.3);
            part.claims.push(
                NAT_TOE_OFF
                    .reproduce(v.unwrap_or(f64::NAN))
                    .because(Cause::data(
                        "Winter's natural-cadence ensemble (1991) is one average of many \
                         strides; its stance is longer than the report's round 60 %",
                    ))
                    .note(
                        "Ensemble vertical GRF sampled every 2 % of the cycle; toe-off where it \
                         falls to 0.3 N/kg, by linear interpolation between samples.",
                    ),
            );
            v
        }
        None => {
            part.claims.push(no_natural(&NAT_TOE_OFF));
            None
        }
    };
    part.claims.push(
        SWING
            .reproduce(100.0 - to)
            .because(resolution_cause())
            .note(format!(
                "100 % − toe-off. Phases of this stride: stance 0–{to:.1} %, pre-swing \
                 (push-off to toe-off) {po:.1}–{to:.1} % = {:.1} % of the cycle, swing \
                 {to:.1}–100 %.",
                to - po
            )),
    );
    let a1 = ctx
        .gait_data_dir()?
        .map(|dir| dir.join("winter-appendix-a").join("A1.csv"));
    let (s_hs, s_next) = (frame(s.heel_strike), frame(s.next_heel_strike));
    let share = |name: &str| -> Result<f64> {
        let path = a1.as_deref().ok_or_else(|| {
            HarnessError::experiment(id, "the A.1 table is needed for the trunk marker")
        })?;
        let y = a1_marker_height(path, name).map_err(|e| HarnessError::experiment(id, e))?;
        even_harmonic_share(&y, s_hs, s_next).ok_or_else(|| {
            HarnessError::experiment(
                id,
                format!(
                    "{}: the {name} marker lacks frames {s_hs}–{s_next}",
                    path.display()
                ),
            )
        })
    };
    let (rib, hip) = (share("BASE RIB CAGE")?, share("RIGHT HIP")?);
    part.claims.push(
        OTHER_LEG
            .statement(Criterion::at_least(
                format!(
                    "share of the power of the trunk's vertical oscillation (A.1 base-of-rib-cage \
                     marker, frames {s_hs}–{s_next}, linear drift removed) in the even harmonics \
                     of the stride frequency; holds if they carry the majority (at least {EVEN_HARMONIC_SHARE})"
                ),
                rib,
                EVEN_HARMONIC_SHARE,
            ))
            .because(Cause::unexplained(
                "the marker heights were read from Table A.1 and their spectrum over the one \
                 stride recomputed; the tables hold no marker or force of the left leg",
            ))
            .note(format!(
                "The tables hold the right leg only, so the statement is tested on what both legs \
                 move: the trunk. If the left leg repeats the right's events half a stride \
                 later, the trunk's motion repeats every half stride and the odd harmonics \
                 vanish; a necessary consequence, not a measurement of the left leg's events. \
                 The right hip marker, which also follows the right leg's pelvic list, has \
                 {:.0} % of its vertical power in the even harmonics (rib cage: {:.1} %).",
                100.0 * hip,
                100.0 * rib
            )),
    );
    let (onset, peak) = ankle_generation_onset(&d.cycle, to)?;
    part.claims.push(
        Claim::erratum_value(
            1,
            "push_off_instant",
            PUSH_OFF_ERRATUM.source,
            PUSH_OFF_ERRATUM.what,
            "47",
            po,
            "%",
            ERR_PUSH_OFF,
        )
        .note(format!(
            "One instant cannot be at both 40 % and 47 %. Heel-off as §1.1 defines it is at \
             {po:.1} % in this trial (heel-rise thresholds 0.5–2 cm: {:.1}–{:.1} %), so 40 % is \
             the consistent value. No reading we tried makes 47 % right: in this trial the \
             ankle's push-off generation begins at {onset:.1} % and peaks at {peak:.1} %.",
            po_values[0],
            po_values[po_values.len() - 1]
        )),
    );

    // Figure: heel height and GRF over the stride with the events.
    let pts = |v: &[f64], scale: f64| -> Vec<(f64, f64)> {
        (s.heel_strike..=s.next_heel_strike)
            .map(|i| (d.pct(i), v[i] * scale))
            .collect()
    };
    let heel = Plot::new(
        "Right heel marker height",
        "% of gait cycle",
        "heel height (cm)",
    )
    .line("heel marker", pts(d.trial.heel_y_m(), 100.0))
    .vline(po, "push-off (heel-off)")
    .vline(to, "toe-off")
    .render();
    let grf = Plot::new(
        "Vertical ground reaction force",
        "% of gait cycle",
        "GRF (N/kg)",
    )
    .line(
        "right foot (force plate)",
        pts(d.trial.vertical_grf_n_per_kg(), 1.0),
    )
    .vline(po, "push-off")
    .vline(to, "toe-off")
    .render();
    part.figures.push(Figure::new(
        "sec_1_1_gait_events",
        None,
        format!(
            "Events of the Appendix A stride (right foot, heel strike at 0 %): push-off \
             (heel-off) at {po:.1} %, toe-off at {to:.1} %; report: 40 % (47 % in the \
             captions) and 60 %."
        ),
        panel(&[heel, grf], 2),
    ));
    #[derive(Serialize)]
    struct Events {
        heel_strike_frame: i64,
        next_heel_strike_frame: i64,
        toe_off_frame: i64,
        push_off_frame: i64,
        toe_off_pct: f64,
        push_off_pct: f64,
        push_off_pct_by_heel_rise_m: Vec<(f64, f64)>,
        stance_pre_swing_swing_pct: [f64; 3],
        natural_cadence_toe_off_pct: Option<f64>,
        ankle_generation_onset_and_peak_pct: [f64; 2],
    }
    part.snapshots.push(Snapshot::new(
        "ch1_sec_1_1_events",
        &Events {
            heel_strike_frame: frame(s.heel_strike),
            next_heel_strike_frame: frame(s.next_heel_strike),
            toe_off_frame: frame(s.toe_off),
            push_off_frame: frame(s.push_off),
            toe_off_pct: to,
            push_off_pct: po,
            push_off_pct_by_heel_rise_m: po_sens,
            stance_pre_swing_swing_pct: [to, to - po, 100.0 - to],
            natural_cadence_toe_off_pct: nat_to,
            ankle_generation_onset_and_peak_pct: [onset, peak],
        },
        5,
    ));
    Ok(part)
}

// ---------------------------------------------------------------------------------------
// Section 1.2.1, Figure 1.1: power flow and energies

const A1: Spec = Spec {
    id: "ch1.fig_1_1.a1_knee_pre_swing",
    source: "§1.2.1 (A1), Fig. 1.1",
    what: "The knee absorbs about 0.09 J/kg during pre-swing (A1)",
    printed: Some("0.09"),
    unit: "J/kg",
};
const A2: Spec = Spec {
    id: "ch1.fig_1_1.a2_knee_late_swing",
    source: "§1.2.1 (A2), Fig. 1.1",
    what: "The knee absorbs about 0.11 J/kg during late swing (A2)",
    printed: Some("0.11"),
    unit: "J/kg",
};
const A3: Spec = Spec {
    id: "ch1.fig_1_1.a3_ankle_stance",
    source: "§1.2.1 (A3), Fig. 1.1",
    what: "The ankle absorbs approximately 0.13 J/kg during stance (A3)",
    printed: Some("0.13"),
    unit: "J/kg",
};
const G: Spec = Spec {
    id: "ch1.fig_1_1.g_ankle_push_off",
    source: "§1.2.1 (G), Fig. 1.1",
    what: "The ankle generates about 0.35 J/kg for push-off (G)",
    printed: Some("0.35"),
    unit: "J/kg",
};
const BALANCE: Spec = Spec {
    id: "ch1.fig_1_1.balance",
    source: "§1.2.1; §1.2.3",
    what: "Almost complete balance: the push-off generation G is almost the same as the total \
           absorption A1 + A2 + A3",
    printed: None,
    unit: "",
};
const G_SHARE: Spec = Spec {
    id: "ch1.fig_1_1.g_share_of_generation",
    source: "§1.2.1 (pre-swing)",
    what: "G is about 80 % of the overall generation (knee and ankle over the stride)",
    printed: Some("80"),
    unit: "%",
};
const KNEE_STANCE: Spec = Spec {
    id: "ch1.fig_1_1.knee_stance_balance",
    source: "§1.2.1 (stance); §1.2.3",
    what: "In stance the knee generates as much energy as it absorbs",
    printed: None,
    unit: "",
};
const ROLES: Spec = Spec {
    id: "ch1.fig_1_1.knee_absorber_ankle_generator",
    source: "§1.2.1",
    what: "The knee is mainly an energy absorber, the ankle an energy generator (net work over \
           the stride: knee < 0 < ankle)",
    printed: None,
    unit: "J/kg",
};
const ANKLE_SWING: Spec = Spec {
    id: "ch1.fig_1_1.ankle_negligible_in_swing",
    source: "§1.2.1 (swing); §1.2.4",
    what: "In swing the energy of the ankle joint is negligible (its action between toe-off and \
           the end of the stride can be neglected)",
    printed: None,
    unit: "J/kg",
};
const KNEE_A7: Spec = Spec {
    id: "ch1.appendix_a.knee_power_vs_table_a7",
    source: "Appendix A tables A.3, A.5, A.7",
    what: "Knee power −M θ̇ from A.5 moments and A.3 segment velocities equals table A.7 (max \
           |ΔP| over the frames A.7 covers)",
    printed: None,
    unit: "W/kg",
};
const ANKLE_A7: Spec = Spec {
    id: "ch1.appendix_a.ankle_power_vs_table_a7",
    source: "Appendix A tables A.3, A.5, A.7",
    what: "Ankle power −M θ̇ from A.5 moments and A.3 segment velocities equals table A.7 (max \
           |ΔP| over the frames A.7 covers)",
    printed: None,
    unit: "W/kg",
};

const POWER_SPECS: [&Spec; 11] = [
    &A1,
    &A2,
    &A3,
    &G,
    &BALANCE,
    &G_SHARE,
    &KNEE_STANCE,
    &ROLES,
    &ANKLE_SWING,
    &KNEE_A7,
    &ANKLE_A7,
];

fn max_abs_diff(computed: &[f64], published: &[Option<f64>]) -> (f64, usize) {
    computed
        .iter()
        .zip(published)
        .filter_map(|(c, p)| p.map(|p| (c - p).abs()))
        .fold((0.0_f64, 0), |(m, n), x| (m.max(x), n + 1))
}

#[derive(Serialize)]
struct EnergyRow {
    source: &'static str,
    windows: &'static str,
    a1: f64,
    a2: f64,
    a3: f64,
    g: f64,
    balance: f64,
}

fn power_flow(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch1.fig_1_1_power_flow";
    let Some(d) = load(ctx, id)? else {
        return Ok(skipped(&POWER_SPECS));
    };
    let err = |e: human_gait_data::Error| HarnessError::experiment(id, e);
    let w = d.windows()?;
    let e = phase_energies(&d.cycle, &w).map_err(err)?;
    // Sensitivity: power source × window definition.
    let mut rows = Vec::new();
    let mut by_source = Vec::new();
    for (name, src) in [
        (
            "A.3 segment velocities (default)",
            PowerSource::SegmentVelocities,
        ),
        ("A.7 where available", PowerSource::PublishedWhereAvailable),
        (
            "A.4 relative velocities",
            PowerSource::TableRelativeVelocities,
        ),
        ("d/dt of A.4 angles", PowerSource::AngleDerivative),
    ] {
        let c = record_with(&d.trial, &d.stride, src)
            .and_then(|r| r.resample_cycle(CYCLE_POINTS))
            .map_err(err)?;
        for (wn, ww) in [
            ("report (A1 to max knee flexion)", w),
            (
                "strict events",
                PhaseWindows::strict_events(d.push_off_pct(), d.toe_off_pct()),
            ),
            (
                "ankle over whole stance",
                PhaseWindows::whole_stance(
                    d.toe_off_pct(),
                    d.push_off_pct(),
                    d.knee_max_flexion_pct()?,
                ),
            ),
        ] {
            let x = phase_energies(&c, &ww).map_err(err)?;
            rows.push(EnergyRow {
                source: name,
                windows: wn,
                a1: x.a1_j_per_kg,
                a2: x.a2_j_per_kg,
                a3: x.a3_j_per_kg,
                g: x.g_j_per_kg,
                balance: x.balance_ratio(),
            });
        }
        by_source.push((name, phase_energies(&c, &w).map_err(err)?));
    }
    // every (power source, window set) value of one energy
    let all = |f: fn(&EnergyRow) -> f64| -> Vec<f64> { rows.iter().map(f).collect() };
    let range = |f: fn(&PhaseEnergies) -> f64| -> String {
        let v: Vec<f64> = by_source.iter().map(|(_, x)| f(x)).collect();
        let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        format!("{lo:.3}–{hi:.3}")
    };
    let strict = &rows[1];
    let whole = &rows[2];
    let mut part = ChapterPart::new();
    part.note = format!(
        "Power P = −M θ̇ per body mass with the moments of table A.5 and the segment angular \
         velocities of table A.3 on the whole stride (the other power sources are A.7 where it \
         has the frame, A.4's relative velocities, and the derivative of A.4's angles; their \
         values are in the sensitivity table). Windows: A1 from push-off ({:.1} %) to the \
         maximum swing knee flexion ({:.1} %), A2 from there to heel strike, A3 from heel \
         strike to push-off, G from push-off to toe-off ({:.1} %). The report's energies come \
         from Winter's natural-cadence curves; this stride is {:.3} s against \
         {NATURAL_STRIDE_S} s, 15 % faster, and joint energies depend on cadence (Winter 1983). \
         The natural-cadence data supplied has angles only, so the cadence effect cannot be \
         separated here from subject and processing differences.",
        w.a1_knee.from_pct,
        w.a1_knee.to_pct,
        w.g_ankle.to_pct,
        d.record.stride_time_s()
    );
    let tol = |s: &Spec| {
        s.printed
            .and_then(Tolerance::half_unit)
            .and_then(|t| t.half_width(0.0))
            .unwrap_or(0.0)
    };
    let paper = |s: &Spec| s.printed.and_then(|p| p.parse::<f64>().ok()).unwrap_or(0.0);
    let a1_all = all(|r| r.a1);
    part.claims.push(
        A1.reproduce(e.a1_j_per_kg)
            .because(Cause::model_choice(
                "the end of A1: the maximum swing knee flexion (the report's 'pre-swing' of \
                 Fig. 1.5 runs to 72 %), not toe-off",
                DOC_AREAS,
                format!(
                    "A1 ending at toe-off: {:.3} J/kg; over the four power sources and three \
                     window sets A1 = {} J/kg",
                    strict.a1,
                    span(&a1_all, paper(&A1), tol(&A1), 3)
                ),
            ))
            .note(format!(
                "Across the four power sources: {} J/kg.",
                range(|x| x.a1_j_per_kg)
            )),
    );
    let data_energy = |name: &str, v: &[f64], s: &Spec| {
        Cause::data(format!(
            "{TRIAL_DATA}; over the four power sources and three window sets {name} = {} J/kg",
            span(v, paper(s), tol(s), 3)
        ))
    };
    part.claims.push(
        A2.reproduce(e.a2_j_per_kg)
            .because(data_energy("A2", &all(|r| r.a2), &A2))
            .note(format!(
                "From toe-off instead of the maximum flexion: {:.3} J/kg; across the four power \
                 sources: {} J/kg.",
                strict.a2,
                range(|x| x.a2_j_per_kg)
            )),
    );
    part.claims.push(
        A3.reproduce(e.a3_j_per_kg)
            .because(data_energy("A3", &all(|r| r.a3), &A3))
            .note(format!(
                "Across the four power sources: {} J/kg (A.7's ankle power is larger: see \
                 ch1.appendix_a.ankle_power_vs_table_a7); ankle absorption over the whole stance \
                 [0, toe-off]: {:.3} J/kg; A3 moves with the push-off instant (heel-rise \
                 threshold 0.5–2 cm: see the models document).",
                range(|x| x.a3_j_per_kg),
                whole.a3
            )),
    );
    part.claims.push(
        G.reproduce(e.g_j_per_kg)
            .because(data_energy("G", &all(|r| r.g), &G))
            .note(format!(
                "Across the four power sources: {} J/kg; ankle generation over the whole \
                 stride {:.3} J/kg.",
                range(|x| x.g_j_per_kg),
                e.ankle_generated_j_per_kg
            )),
    );
    let absorbed = e.a1_j_per_kg + e.a2_j_per_kg + e.a3_j_per_kg;
    part.claims.push(
        BALANCE
            .statement(Criterion::at_most(
                format!(
                    "max(G, A1 + A2 + A3) / min(G, A1 + A2 + A3) − 1 at most {ALMOST_EQUAL_REL} \
                     (the report's own 0.35 against 0.33 J/kg differ by up to 13 % at their \
                     printed precision)"
                ),
                rel_gap(e.g_j_per_kg, absorbed),
                ALMOST_EQUAL_REL,
            ))
            .because(Cause::data(format!(
                "{TRIAL_DATA}: G is larger and A3 smaller than the report's; G/(A1 + A2 + A3) \
                 across the four power sources is {}",
                range(|x| x.balance_ratio())
            )))
            .note(format!(
                "G = {:.3}, A1 + A2 + A3 = {absorbed:.3} J/kg (ratio {:.2}).",
                e.g_j_per_kg,
                e.balance_ratio()
            )),
    );
    part.claims.push(
        G_SHARE
            .reproduce(100.0 * e.g_share_of_generation())
            .with_tolerance(SHARE_TOL)
            .because(Cause::data(TRIAL_DATA))
            .note(format!(
                "Tolerance ±5 percentage points: 'about the 80 %' has one significant digit. \
                 Generation over the stride: knee {:.3}, ankle {:.3} J/kg (the hip is not \
                 included: the report analyses knee and ankle only); across the four power \
                 sources G is {} of it.",
                e.knee_generated_j_per_kg,
                e.ankle_generated_j_per_kg,
                {
                    let v: Vec<f64> = by_source
                        .iter()
                        .map(|(_, x)| 100.0 * x.g_share_of_generation())
                        .collect();
                    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
                    let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                    format!("{lo:.1}–{hi:.1} %")
                }
            )),
    );
    let (ka, kg) = (
        e.knee_stance_absorbed_j_per_kg,
        e.knee_stance_generated_j_per_kg,
    );
    part.claims.push(
        KNEE_STANCE
            .statement(Criterion::at_most(
                format!(
                    "max(absorbed, generated) / min(absorbed, generated) − 1 of the knee from \
                     heel strike to push-off at most {ALMOST_EQUAL_REL} (as for the balance)"
                ),
                rel_gap(ka, kg),
                ALMOST_EQUAL_REL,
            ))
            .because(Cause::data(TRIAL_DATA))
            .note(format!(
                "Heel strike to push-off: the knee absorbs {ka:.3} and generates {kg:.3} J/kg."
            )),
    );
    let knee_net = e.knee_generated_j_per_kg - e.knee_absorbed_j_per_kg;
    let ankle_net = e.ankle_generated_j_per_kg - e.ankle_absorbed_j_per_kg;
    part.claims.push(
        ROLES
            .statement(Criterion::above(
                "min(−W_knee, W_ankle), the smaller of the knee's net absorption and the \
                 ankle's net generation over the stride (J/kg), above 0",
                (-knee_net).min(ankle_net),
                0.0,
            ))
            .because(Cause::data(TRIAL_DATA))
            .note(format!(
                "Net work over the stride: knee {knee_net:.3} J/kg, ankle {ankle_net:.3} J/kg."
            )),
    );
    let swing = Window {
        from_pct: d.toe_off_pct(),
        to_pct: 100.0,
    };
    let ankle_abs =
        window_energy(&d.cycle, Joint::Ankle, swing, PowerSign::Absorption).map_err(err)?;
    let ankle_gen =
        window_energy(&d.cycle, Joint::Ankle, swing, PowerSign::Generation).map_err(err)?;
    let knee_swing_abs =
        window_energy(&d.cycle, Joint::Knee, swing, PowerSign::Absorption).map_err(err)?;
    part.claims.push(
        ANKLE_SWING
            .statement(Criterion::below(
                format!(
                    "the larger of the ankle's absorbed and generated energy from toe-off to \
                     heel strike (J/kg) below {NEGLIGIBLE_J_PER_KG}: it would print as 0.00 at \
                     the precision of the report's energies"
                ),
                ankle_abs.max(ankle_gen),
                NEGLIGIBLE_J_PER_KG,
            ))
            .because(Cause::data(TRIAL_DATA))
            .note(format!(
                "Toe-off to heel strike: the ankle absorbs {ankle_abs:.4} and generates \
                 {ankle_gen:.4} J/kg (within {:.1e} J/kg of the threshold: the verdict sits at \
                 it); the knee absorbs {knee_swing_abs:.3} J/kg.",
                (NEGLIGIBLE_J_PER_KG - ankle_abs.max(ankle_gen)).abs()
            )),
    );
    let (dk, nk) = max_abs_diff(
        &d.trial.knee().computed_power_w_per_kg(),
        &d.trial.knee().published_power_w_per_kg,
    );
    part.claims.push(
        KNEE_A7
            .check_bound(dk, PRINTED_POWER_TOL_W_PER_KG)
            .because(Cause::data(
                "table A.7's knee power is not M (ω_leg − ω_thigh) with A.3's velocities",
            ))
            .note(format!(
                "{nk} frames (A.7 covers frames 2–70); bound = printed precision of the tables. \
                 Confirms the sign conventions: extensor moment = A.5 knee moment on the leg, \
                 P = M (ω_leg − ω_thigh)."
            )),
    );
    let (da, na) = max_abs_diff(
        &d.trial.ankle().computed_power_w_per_kg(),
        &d.trial.ankle().published_power_w_per_kg,
    );
    part.claims.push(
        ANKLE_A7
            .check_bound(da, PRINTED_POWER_TOL_W_PER_KG)
            .because(Cause::data(format!(
                "table A.7 lists its own foot angular velocity, which differs from A.3's foot \
                 OMEGA (and from the derivative of A.3's foot angle), while its leg and thigh \
                 columns equal A.3's; A.7's ankle power is M_fa (ω_foot,A.7 − ω_leg) and \
                 differs from the A.3-based power by up to {:.0} W: an inconsistency of the \
                 source tables",
                da * d.trial.params().body_mass_kg
            )))
            .note(format!(
                "{na} frames; frame 67: foot velocity −8.57 rad/s in A.7, −7.65 rad/s in A.3. \
                 We use A.3 on the whole stride (one consistent kinematics); the A.7 hybrid \
                 gives G = {:.3} J/kg.",
                by_source[1].1.g_j_per_kg
            )),
    );
    // Figure 1.1
    let pct = d.cycle.percent();
    let pk = d.cycle.knee().powers().map_err(err)?;
    let pa = d.cycle.ankle().powers().map_err(err)?;
    let curve =
        |p: &[f64]| -> Vec<(f64, f64)> { pct.iter().copied().zip(p.iter().copied()).collect() };
    let part_of = |p: &[f64], a: f64, b: f64, neg: bool| -> Vec<(f64, f64)> {
        pct.iter()
            .zip(p)
            .filter(|(x, _)| **x >= a && **x <= b)
            .map(|(x, y)| (*x, if neg { y.min(0.0) } else { y.max(0.0) }))
            .collect()
    };
    let (po, to) = (d.push_off_pct(), d.toe_off_pct());
    let knee_plot = Plot::new("Knee power", "% of gait cycle", "power (W/kg)")
        .fill(
            part_of(pk, w.a1_knee.from_pct, w.a1_knee.to_pct, true),
            0.0,
            "#D55E00",
            &format!("A1 = {:.3} J/kg", e.a1_j_per_kg),
        )
        .fill(
            part_of(pk, w.a2_knee.from_pct, w.a2_knee.to_pct, true),
            0.0,
            "#CC79A7",
            &format!("A2 = {:.3} J/kg", e.a2_j_per_kg),
        )
        .line("knee", curve(pk))
        .vline(po, "push-off")
        .vline(to, "toe-off")
        .hline(0.0, "");
    let ankle_plot = Plot::new("Ankle power", "% of gait cycle", "power (W/kg)")
        .fill(
            part_of(pa, w.a3_ankle.from_pct, w.a3_ankle.to_pct, true),
            0.0,
            "#56B4E9",
            &format!("A3 = {:.3} J/kg", e.a3_j_per_kg),
        )
        .fill(
            part_of(pa, w.g_ankle.from_pct, w.g_ankle.to_pct, false),
            0.0,
            "#009E73",
            &format!("G = {:.3} J/kg", e.g_j_per_kg),
        )
        .line("ankle (A.3 velocities)", curve(pa))
        .dashed(
            "ankle, A.7 where available",
            d.trial
                .ankle()
                .published_power_w_per_kg
                .iter()
                .enumerate()
                .filter(|(i, _)| (d.stride.heel_strike..=d.stride.next_heel_strike).contains(i))
                .filter_map(|(i, p)| p.map(|p| (d.pct(i), p)))
                .collect(),
        )
        .vline(po, "push-off")
        .vline(to, "toe-off")
        .hline(0.0, "");
    part.figures.push(Figure::new(
        "fig_1_1_power_flow",
        Some("1.1"),
        format!(
            "Knee (left) and ankle (right) power per body mass over the Appendix A stride \
             (heel strike at 0 %), with the areas A1, A2 (knee absorption), A3 (ankle \
             absorption) and G (ankle generation). Report (natural cadence): A1 0.09, A2 0.11, \
             A3 0.13, G 0.35 J/kg; here A1 {:.3}, A2 {:.3}, A3 {:.3}, G {:.3} J/kg for a 15 % \
             faster stride. Dashed: table A.7's ankle power (see the claims).",
            e.a1_j_per_kg, e.a2_j_per_kg, e.a3_j_per_kg, e.g_j_per_kg
        ),
        panel(&[knee_plot.render(), ankle_plot.render()], 2),
    ));
    let step = (CYCLE_POINTS - 1) / 100;
    part.tables.push(DataTable::new(
        "fig_1_1_power_flow",
        &["pct_cycle", "knee_power_w_per_kg", "ankle_power_w_per_kg"],
        (0..pct.len())
            .step_by(step)
            .map(|i| vec![pct[i], pk[i], pa[i]])
            .collect(),
    ));
    part.snapshots
        .push(Snapshot::new("ch1_fig_1_1_energy_sensitivity", &rows, 4));
    Ok(part)
}

// ---------------------------------------------------------------------------------------
// Section 1.2.4, Figures 1.5 and 1.6: stiffness

#[derive(Serialize)]
struct FitRow {
    interval: String,
    method: FitMethod,
    stiffness_n_m_per_kg_rad: f64,
    stiffness_n_m_per_kg_deg: f64,
    intercept_n_m_per_kg: f64,
    r_squared: f64,
    spring_energy_j_per_kg: f64,
    joint_energy_j_per_kg: f64,
}

fn fit_row(f: &LinearFit) -> FitRow {
    FitRow {
        interval: format!("{}-{} %", f.from_pct, f.to_pct),
        method: f.method,
        stiffness_n_m_per_kg_rad: f.stiffness_n_m_per_kg_rad,
        stiffness_n_m_per_kg_deg: f.stiffness_n_m_per_kg_deg(),
        intercept_n_m_per_kg: f.intercept_n_m_per_kg,
        r_squared: f.r_squared,
        spring_energy_j_per_kg: f.spring_energy_j_per_kg,
        joint_energy_j_per_kg: f.joint_energy_j_per_kg,
    }
}

fn fits(
    cycle: &CycleRecord,
    joint: Joint,
    a: f64,
    b: f64,
) -> human_gait_data::Result<[LinearFit; 2]> {
    Ok([
        fit_linear(cycle, joint, a, b, FitMethod::Secant)?,
        fit_linear(cycle, joint, a, b, FitMethod::LeastSquares)?,
    ])
}

fn fit_note(f: &[LinearFit; 2]) -> String {
    let [s, l] = f;
    format!(
        "Secant K = {:.3} N·m/kg/rad (R² {:.2}), least squares K = {:.3} N·m/kg/rad ({:.4} \
         N·m/kg/deg, R² {:.2}, intercept {:.3} N·m/kg), over {} samples.",
        s.stiffness_n_m_per_kg_rad,
        s.r_squared,
        l.stiffness_n_m_per_kg_rad,
        l.stiffness_n_m_per_kg_deg(),
        l.r_squared,
        l.intercept_n_m_per_kg,
        l.samples
    )
}

/// "Approximately linear (elastic)": R² of the least-squares line, counted as 0 when its
/// slope is not positive (no passive spring has a negative stiffness).
fn linear_claim(s: &Spec, f: &[LinearFit; 2]) -> Claim {
    let l = &f[1];
    let measure = if l.stiffness_n_m_per_kg_rad > 0.0 {
        l.r_squared
    } else {
        0.0
    };
    s.statement(Criterion::at_least(
        format!(
            "R² of the least-squares line M = K θ + c over the interval at least {LINEAR_R2}, \
             counted as 0 if K ≤ 0 (a passive spring has K > 0)"
        ),
        measure,
        LINEAR_R2,
    ))
    .note(fit_note(f))
}

/// "A line identifies the elastic behaviour": the least-squares spring stores the energy the
/// joint absorbs, within [`SPRING_ENERGY_RTOL`] (∞ for K ≤ 0).
fn energy_claim(s: &Spec, f: &[LinearFit; 2]) -> Claim {
    let l = &f[1];
    let rel = (l.spring_energy_j_per_kg - l.joint_energy_j_per_kg) / l.joint_energy_j_per_kg;
    let measure = if l.stiffness_n_m_per_kg_rad > 0.0 {
        rel.abs()
    } else {
        f64::INFINITY
    };
    s.statement(Criterion::at_most(
        format!(
            "|E_spring − E_joint| / E_joint of the least-squares spring at most \
             {SPRING_ENERGY_RTOL} (∞ if K ≤ 0), E_joint = ∫ M dθ along the measured path"
        ),
        measure,
        SPRING_ENERGY_RTOL,
    ))
    .note(format!(
        "Over {}–{} %: the joint absorbs ∫ M dθ = {:.4} J/kg; the least-squares spring \
         (K = {:.3} N·m/kg/rad) stores {:.4}, the secant spring {:.4} J/kg.",
        l.from_pct,
        l.to_pct,
        l.joint_energy_j_per_kg,
        l.stiffness_n_m_per_kg_rad,
        l.spring_energy_j_per_kg,
        f[0].spring_energy_j_per_kg
    ))
}

fn method_name(m: FitMethod) -> &'static str {
    match m {
        FitMethod::Secant => "secant",
        FitMethod::LeastSquares => "least squares",
    }
}

fn loop_plot(
    title: &str,
    cycle: &CycleRecord,
    joint: Joint,
    fits: &[&[LinearFit; 2]],
    marks: &[(f64, &str)],
) -> Result<String> {
    let s = cycle.joint(joint);
    let m = s
        .moments()
        .map_err(|e| HarnessError::experiment("ch1", e))?;
    let deg = 180.0 / std::f64::consts::PI;
    let pts: Vec<(f64, f64)> = s
        .angle_rad
        .iter()
        .zip(m)
        .map(|(a, m)| (a * deg, *m))
        .collect();
    let axis = match joint {
        Joint::Knee => "knee flexion (deg)",
        Joint::Ankle => "ankle dorsiflexion (deg)",
    };
    let ylabel = match joint {
        Joint::Knee => "knee extensor moment (N·m/kg)",
        Joint::Ankle => "ankle plantarflexor moment (N·m/kg)",
    };
    let mut p = Plot::new(title, axis, ylabel).line("one stride", pts);
    for f in fits {
        for fit in f.iter() {
            let line = |t: f64| fit.stiffness_n_m_per_kg_rad * t + fit.intercept_n_m_per_kg;
            let (a, b) = (fit.angle_from_rad, fit.angle_to_rad);
            let label = format!(
                "{} {}–{} %: K = {:.2} N·m/kg/rad",
                method_name(fit.method),
                fit.from_pct,
                fit.to_pct,
                fit.stiffness_n_m_per_kg_rad
            );
            p = p.dashed(&label, vec![(a * deg, line(a)), (b * deg, line(b))]);
        }
    }
    let mut marked = Vec::new();
    for (pct, name) in marks {
        let a = cycle.at(&s.angle_rad, *pct) * deg;
        let mm = cycle.at(m, *pct);
        marked.push((a, mm));
        p = p.text(a, mm, &format!("{name} {pct:.0} %"));
    }
    Ok(p.scatter("events", marked).render())
}

const FULL_EXT: Spec = Spec {
    id: "ch1.fig_1_5.full_extension_pct",
    source: "§1.2.4, Fig. 1.5",
    what: "The knee reaches full extension at approximately 52 % of the gait cycle",
    printed: Some("52"),
    unit: "%",
};
const MAX_FLEX: Spec = Spec {
    id: "ch1.fig_1_5.max_flexion_pct",
    source: "§1.2.4, Fig. 1.5",
    what: "The knee's full-flexion point, where the pre-swing line (52–72 %) meets the \
           late-swing line (72–96 %), is at 72 %",
    printed: Some("72"),
    unit: "%",
};
const KNEE_STANCE_LIN: Spec = Spec {
    id: "ch1.fig_1_5.stance_linear",
    source: "§1.2.4, Fig. 1.5",
    what: "From heel strike to full extension the knee is approximately linear elastic",
    printed: None,
    unit: "",
};
const KNEE_PRE_LIN: Spec = Spec {
    id: "ch1.fig_1_5.pre_swing_linear",
    source: "§1.2.4, Fig. 1.5",
    what: "52–72 % (pre-swing): a line between the two points approximates the knee's elastic \
           behaviour",
    printed: None,
    unit: "",
};
const KNEE_LATE_LIN: Spec = Spec {
    id: "ch1.fig_1_5.late_swing_linear",
    source: "§1.2.4, Fig. 1.5",
    what: "72–96 % (late swing): the knee shows approximately linear elastic behaviour",
    printed: None,
    unit: "",
};
const KNEE_LATE_E: Spec = Spec {
    id: "ch1.fig_1_5.late_swing_spring_energy",
    source: "§1.2.4, Fig. 1.5",
    what: "A linear torsion spring fitted to 72–96 % stores the energy the knee absorbs there",
    printed: None,
    unit: "",
};
/// The erratum's id, for the skipped claim without data.
const SPRING_LAW_SPEC: Spec = Spec {
    id: "ch1.erratum.spring_law_without_rest_angle",
    source: "§1.2.4 (τ_k = K × θ_k)",
    what: "τ_k = K × θ_k for lines between two torque–angle points (no rest angle)",
    printed: None,
    unit: "",
};

const KNEE_SPECS: [&Spec; 7] = [
    &FULL_EXT,
    &MAX_FLEX,
    &KNEE_STANCE_LIN,
    &KNEE_PRE_LIN,
    &KNEE_LATE_LIN,
    &KNEE_LATE_E,
    &SPRING_LAW_SPEC,
];

const SIGN_NOTE: &str = "Moments per body mass, knee extensor and ankle plantarflexor \
                         positive; angles knee flexion and ankle dorsiflexion positive (rad); \
                         lines by secant (through the end points, the report's construction) \
                         and by least squares over the interval's samples on the 0.1 % grid \
                         (frame spacing of the data 1.45 %).";

fn knee_stiffness(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch1.fig_1_5_knee_stiffness";
    let Some(d) = load(ctx, id)? else {
        return Ok(skipped(&KNEE_SPECS));
    };
    let err = |e: human_gait_data::Error| HarnessError::experiment(id, e);
    let c = &d.cycle;
    let to = d.toe_off_pct();
    let th = &c.knee().angle_rad;
    // full extension: minimum knee flexion in late stance (between 20 % and toe-off)
    let ext = c
        .percent()
        .iter()
        .zip(th)
        .filter(|(p, _)| **p >= 20.0 && **p <= to)
        .min_by(|a, b| a.1.total_cmp(b.1))
        .map(|(p, _)| *p)
        .unwrap_or(f64::NAN);
    let mf = d.knee_max_flexion_pct()?;
    let stance = fits(c, Joint::Knee, 0.0, ext).map_err(err)?;
    let pre = fits(c, Joint::Knee, 52.0, 72.0).map_err(err)?;
    let late = fits(c, Joint::Knee, 72.0, 96.0).map_err(err)?;
    let mut part = ChapterPart::new();
    part.note = SIGN_NOTE.to_string();
    let nat_ext = d.natural.as_ref().and_then(|n| {
        n.percent()
            .iter()
            .zip(&n.knee().angle_rad)
            .filter(|(p, _)| **p >= 20.0 && **p <= 60.0)
            .min_by(|a, b| a.1.total_cmp(b.1))
            .map(|(p, _)| *p)
    });
    let nat_text = match nat_ext {
        Some(p) => format!(
            "; Winter's natural-cadence ensemble has its late-stance minimum at {p:.0} % (2 % \
             grid)"
        ),
        None => String::new(),
    };
    part.claims.push(
        FULL_EXT
            .reproduce(ext)
            .because(Cause::unexplained(format!(
                "the knee's late-stance extension extreme (minimum flexion between 20 % and \
                 toe-off) is at {ext:.1} % in this trial{nat_text}; 52 % is neither, but is \
                 where the knee begins to flex rapidly before toe-off"
            )))
            .note("Minimum knee flexion between 20 % and toe-off, on the 0.1 % grid."),
    );
    part.claims.push(
        MAX_FLEX
            .reproduce(mf)
            .because(Cause::data(format!(
                "{TRIAL_DATA}: its swing flexion maximum is the sample at {mf:.1} %, with the \
                 neighbouring frames {:.1} % away",
                d.frame_pct()
            )))
            .note("Maximum knee flexion in swing, on the 0.1 % grid."),
    );
    let unexplained_fit = |what: &str| {
        Cause::unexplained(format!(
            "secant and least-squares lines over {what}, on the 0.1 % grid and on the raw \
             samples; the moment does not follow a line of positive slope there"
        ))
    };
    part.claims.push(
        linear_claim(&KNEE_STANCE_LIN, &stance).because(unexplained_fit("0 % to full extension")),
    );
    part.claims.push(
        linear_claim(&KNEE_PRE_LIN, &pre).because(Cause::unexplained(
            "secant and least-squares lines over 52–72 %: the knee's extensor moment falls \
             while it flexes (negative slope), a damper-like unloading that absorbs energy but \
             is no spring; the report itself calls it pseudo-elastic",
        )),
    );
    part.claims
        .push(linear_claim(&KNEE_LATE_LIN, &late).because(unexplained_fit("72–96 %")));
    part.claims
        .push(energy_claim(&KNEE_LATE_E, &late).because(unexplained_fit("72–96 %")));
    part.claims.push(spring_law_erratum(&late[1]));
    let svg = loop_plot(
        "Knee moment vs knee angle (Appendix A stride)",
        c,
        Joint::Knee,
        &[&pre, &late],
        &[(0.0, "HS"), (d.push_off_pct(), "PO"), (to, "TO")],
    )?;
    part.figures.push(Figure::new(
        "fig_1_5_knee_stiffness",
        Some("1.5"),
        format!(
            "Knee extensor moment vs knee flexion over one stride with the secant and \
             least-squares lines over 52–72 % and 72–96 % (dashed). Late swing: K = {:.3} \
             N·m/kg/rad (least squares, R² {:.2}); pre-swing: K = {:.3} N·m/kg/rad (R² {:.2}){}.",
            late[1].stiffness_n_m_per_kg_rad,
            late[1].r_squared,
            pre[1].stiffness_n_m_per_kg_rad,
            pre[1].r_squared,
            if pre[1].stiffness_n_m_per_kg_rad < 0.0 {
                ": the moment falls while the knee flexes, which no passive spring does"
            } else {
                ""
            }
        ),
        svg,
    ));
    let rows: Vec<FitRow> = stance
        .iter()
        .chain(&pre)
        .chain(&late)
        .map(fit_row)
        .collect();
    part.snapshots
        .push(Snapshot::new("ch1_fig_1_5_knee_fits", &rows, 4));
    Ok(part)
}

fn spring_law_erratum(f: &LinearFit) -> Claim {
    let k = f.stiffness_n_m_per_kg_rad;
    let origin = 0.5 * k * (f.angle_to_rad.powi(2) - f.angle_from_rad.powi(2));
    Claim::erratum(
        1,
        "spring_law_without_rest_angle",
        SPRING_LAW_SPEC.source,
        "τ_k = K × θ_k with θ_k the joint angle (and τ_a = K_{1,2} × θ_a) for a line between \
         the points at 52 %/72 %, 72 %/96 % (6 %/22 %, 22 %/44 %)",
        "τ = K (θ − θ₀) with the rest angle θ₀ = θ(a) − τ(a)/K of the line; the printed law \
         holds for the changes from the line's first point, Δτ = K Δθ",
        ERR_SPRING_LAW,
    )
    .note(format!(
        "Read with θ the joint angle, τ = K θ passes through the origin, which a line through \
         two measured points does not: the late-swing least-squares line has intercept {:.3} \
         N·m/kg, i.e. rest angle θ₀ = {:.3} rad ({:.1}°). Over 72–96 % the knee absorbs {:.3} \
         J/kg and the line (with its rest angle) stores {:.3} J/kg, but ½ K θ² with the same K \
         changes by {origin:.3} J/kg. Read as changes from the line's first point (as δs is \
         for the linear springs), the printed law is right.",
        f.intercept_n_m_per_kg,
        f.rest_angle_rad(),
        f.rest_angle_rad().to_degrees(),
        f.joint_energy_j_per_kg,
        f.spring_energy_j_per_kg
    ))
}

const FLAT_FOOT: Spec = Spec {
    id: "ch1.fig_1_6.flat_foot_pct",
    source: "§1.2.4, Fig. 1.6",
    what: "Flat foot (end of the first, approximately linear absorption) at approximately 6 % \
           of the cycle",
    printed: Some("6"),
    unit: "%",
};
const ANKLE_FIRST_LIN: Spec = Spec {
    id: "ch1.fig_1_6.heel_strike_to_flat_foot_linear",
    source: "§1.2.4, Fig. 1.6",
    what: "From heel strike to flat foot the ankle is approximately linear elastic",
    printed: None,
    unit: "",
};
const ANKLE_LOAD_LIN: Spec = Spec {
    id: "ch1.fig_1_6.loading_6_22_linear",
    source: "§1.2.4, Fig. 1.6",
    what: "6–22 %: a line approximates the ankle's elastic loading",
    printed: None,
    unit: "",
};
const ANKLE_ROLL_LIN: Spec = Spec {
    id: "ch1.fig_1_6.roll_over_22_44_linear",
    source: "§1.2.4, Fig. 1.6",
    what: "22–44 % (roll-over): a second line approximates the ankle's elastic loading",
    printed: None,
    unit: "",
};
const STIFFENING: Spec = Spec {
    id: "ch1.fig_1_6.stiffening",
    source: "§1.2.4, Fig. 1.6",
    what: "Stiffening elastic behaviour in roll-over: K(22–44 %) > K(6–22 %)",
    printed: None,
    unit: "",
};
const ANKLE_E: Spec = Spec {
    id: "ch1.fig_1_6.roll_over_spring_energy",
    source: "§1.2.4, Fig. 1.6",
    what: "Linear springs fitted to 6–22 % and 22–44 % store the energy the ankle absorbs there",
    printed: None,
    unit: "",
};
/// The erratum's id, for the skipped claim without data.
const ANKLE_UNIT_SPEC: Spec = Spec {
    id: "ch1.erratum.ankle_angle_unit",
    source: "§1.2.4 (τ_{a1,2} = K_{1,2} × θ_{a1,2})",
    what: "θ_a in degrees with K in N·m/kg/rad",
    printed: None,
    unit: "",
};

const ANKLE_SPECS: [&Spec; 7] = [
    &FLAT_FOOT,
    &ANKLE_FIRST_LIN,
    &ANKLE_LOAD_LIN,
    &ANKLE_ROLL_LIN,
    &STIFFENING,
    &ANKLE_E,
    &ANKLE_UNIT_SPEC,
];

fn ankle_unit_erratum(f: &LinearFit) -> Claim {
    Claim::erratum(
        1,
        "ankle_angle_unit",
        ANKLE_UNIT_SPEC.source,
        "θ_{a1,2} … in degrees, and K_{1,2} … in Nm/kg/rad",
        "θ in rad for K in N·m/kg/rad (or K in N·m/kg/deg for θ in degrees)",
        ERR_ANKLE_UNIT,
    )
    .note(format!(
        "[K] = [τ]/[θ]: with θ in degrees the constants are per degree. The least-squares \
         roll-over slope is {:.3} N·m/kg/rad = {:.4} N·m/kg/deg, a factor 180/π = 57.3 apart. \
         The printed units are right if 'in degrees' only says how the angle is shown (the \
         axes of Figs. 1.5 and 1.6) and θ is converted to rad before it is multiplied by K.",
        f.stiffness_n_m_per_kg_rad,
        f.stiffness_n_m_per_kg_deg()
    ))
}

fn ankle_stiffness(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch1.fig_1_6_ankle_stiffness";
    let Some(d) = load(ctx, id)? else {
        return Ok(skipped(&ANKLE_SPECS));
    };
    let err = |e: human_gait_data::Error| HarnessError::experiment(id, e);
    let c = &d.cycle;
    let th = &c.ankle().angle_rad;
    // flat foot: the first plantarflexion extreme after heel strike (minimum ankle angle in 0–20 %)
    let ff = c
        .percent()
        .iter()
        .zip(th)
        .filter(|(p, _)| **p <= 20.0)
        .min_by(|a, b| a.1.total_cmp(b.1))
        .map(|(p, _)| *p)
        .unwrap_or(f64::NAN);
    let first = fits(c, Joint::Ankle, 0.0, ff).map_err(err)?;
    let load1 = fits(c, Joint::Ankle, 6.0, 22.0).map_err(err)?;
    let roll = fits(c, Joint::Ankle, 22.0, 44.0).map_err(err)?;
    let mut part = ChapterPart::new();
    part.note = SIGN_NOTE.to_string();
    part.claims.push(
        FLAT_FOOT
            .reproduce(ff)
            .because(Cause::data(format!(
                "{TRIAL_DATA}: its first plantarflexion extreme is the sample at {ff:.1} %, with \
                 the neighbouring frames {:.1} % away",
                d.frame_pct()
            )))
            .note(
                "First minimum of the ankle angle (maximum plantarflexion) after heel strike, on \
                 the 0.1 % grid.",
            ),
    );
    let unexplained_fit = |what: &str| {
        Cause::unexplained(format!(
            "secant and least-squares lines over {what} on the 0.1 % grid; the moment does not \
             follow one line there"
        ))
    };
    part.claims.push(
        linear_claim(&ANKLE_FIRST_LIN, &first).because(unexplained_fit(&format!(
            "heel strike to flat foot (0–{ff:.1} %, {} samples of the data)",
            1 + (ff / d.frame_pct()).round() as usize
        ))),
    );
    part.claims
        .push(linear_claim(&ANKLE_LOAD_LIN, &load1).because(unexplained_fit("6–22 %")));
    part.claims.push(
        linear_claim(&ANKLE_ROLL_LIN, &roll).because(unexplained_fit(
            "22–44 %: the moment stiffens within the interval, as the report's 'stiffening' says",
        )),
    );
    let ratio = roll[1].stiffness_n_m_per_kg_rad / load1[1].stiffness_n_m_per_kg_rad;
    part.claims.push(
        STIFFENING
            .statement(Criterion::above(
                "K(22–44 %) / K(6–22 %) of the least-squares lines, above 1",
                ratio,
                1.0,
            ))
            .because(Cause::data(TRIAL_DATA))
            .note(format!(
                "Least squares: K = {:.2} and {:.2} N·m/kg/rad; secant ratio {:.2}.",
                load1[1].stiffness_n_m_per_kg_rad,
                roll[1].stiffness_n_m_per_kg_rad,
                roll[0].stiffness_n_m_per_kg_rad / load1[0].stiffness_n_m_per_kg_rad
            )),
    );
    let es = load1[1].spring_energy_j_per_kg + roll[1].spring_energy_j_per_kg;
    let ej = load1[1].joint_energy_j_per_kg + roll[1].joint_energy_j_per_kg;
    let positive =
        load1[1].stiffness_n_m_per_kg_rad > 0.0 && roll[1].stiffness_n_m_per_kg_rad > 0.0;
    let rel = if positive {
        ((es - ej) / ej).abs()
    } else {
        f64::INFINITY
    };
    part.claims.push(
        ANKLE_E
            .statement(Criterion::at_most(
                format!(
                    "|E_spring − E_joint| / E_joint over 6–44 % for the two least-squares \
                     springs at most {SPRING_ENERGY_RTOL} (∞ if a K ≤ 0)"
                ),
                rel,
                SPRING_ENERGY_RTOL,
            ))
            .because(unexplained_fit("6–22 % and 22–44 %"))
            .note(format!(
                "The springs store {es:.4} J/kg, the ankle absorbs {ej:.4} J/kg over 6–44 %; its \
                 absorption A3 up to push-off is {:.4} J/kg.",
                phase_energies(c, &d.windows()?).map_err(err)?.a3_j_per_kg
            )),
    );
    part.claims.push(ankle_unit_erratum(&roll[1]));
    let svg = loop_plot(
        "Ankle moment vs ankle angle (Appendix A stride)",
        c,
        Joint::Ankle,
        &[&load1, &roll],
        &[
            (0.0, "HS"),
            (d.push_off_pct(), "PO"),
            (d.toe_off_pct(), "TO"),
        ],
    )?;
    part.figures.push(Figure::new(
        "fig_1_6_ankle_stiffness",
        Some("1.6"),
        format!(
            "Ankle plantarflexor moment vs dorsiflexion over one stride with the secant and \
             least-squares lines over 6–22 % and 22–44 % (dashed): K = {:.2} and {:.2} \
             N·m/kg/rad (least squares, R² {:.2} and {:.2}).",
            load1[1].stiffness_n_m_per_kg_rad,
            roll[1].stiffness_n_m_per_kg_rad,
            load1[1].r_squared,
            roll[1].r_squared
        ),
        svg,
    ));
    let rows: Vec<FitRow> = first
        .iter()
        .chain(&load1)
        .chain(&roll)
        .map(fit_row)
        .collect();
    part.snapshots
        .push(Snapshot::new("ch1_fig_1_6_ankle_fits", &rows, 4));
    Ok(part)
}

// ---------------------------------------------------------------------------------------
// Natural cadence vs Appendix A

const NAT_FASTER: Spec = Spec {
    id: "ch1.natural_cadence.appendix_a_is_faster",
    source: "Appendix A tables; Winter's natural-cadence ensemble",
    what: "The Appendix A trial is faster than Winter's natural cadence (stride-time ratio below \
           1)",
    printed: None,
    unit: "",
};
const NAT_KNEE: Spec = Spec {
    id: "ch1.natural_cadence.knee_within_2sd",
    source: "Appendix A tables; Winter's natural-cadence ensemble",
    what: "The Appendix A knee angle lies within the natural-cadence mean ± 2 SD over at least \
           90 % of the cycle",
    printed: None,
    unit: "",
};
const NAT_ANKLE: Spec = Spec {
    id: "ch1.natural_cadence.ankle_within_2sd",
    source: "Appendix A tables; Winter's natural-cadence ensemble",
    what: "The Appendix A ankle angle lies within the natural-cadence mean ± 2 SD over at least \
           90 % of the cycle",
    printed: None,
    unit: "",
};

const NATURAL_SPECS: [&Spec; 3] = [&NAT_FASTER, &NAT_KNEE, &NAT_ANKLE];

fn natural_cadence(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch1.natural_cadence_angles";
    let Some(d) = load(ctx, id)? else {
        return Ok(skipped(&NATURAL_SPECS));
    };
    let Some(n) = &d.natural else {
        let mut part = ChapterPart::new();
        part.claims = NATURAL_SPECS.iter().map(|s| no_natural(s)).collect();
        return Ok(part);
    };
    let dir = ctx
        .gait_data_dir()?
        .ok_or_else(|| HarnessError::experiment(id, "no data directory"))?;
    // the SD columns are not part of the crate schema: read them from the same file
    let path = dir.join(NATURAL_FILE);
    let text = std::fs::read_to_string(&path).map_err(|source| HarnessError::Io {
        path: path.clone(),
        source,
    })?;
    let sd = |name: &str| -> Result<Vec<f64>> {
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
        let c = header
            .iter()
            .position(|h| h.trim() == name)
            .ok_or_else(|| HarnessError::experiment(id, format!("column {name} missing")))?;
        lines
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty())
            .map(|(i, l)| {
                l.split(',')
                    .nth(c)
                    .and_then(|s| s.trim().parse::<f64>().ok())
                    .filter(|x| x.is_finite() && (0.0..=90.0).contains(x))
                    .map(f64::to_radians)
                    .ok_or_else(|| {
                        HarnessError::experiment(
                            id,
                            format!(
                                "{}: row {}, column {} (`{name}`): not a standard deviation \
                                 in [0, 90] deg",
                                path.display(),
                                i + 2,
                                c + 1
                            ),
                        )
                    })
            })
            .collect()
    };
    let mut part = ChapterPart::new();
    let ratio = d.record.stride_time_s() / n.stride_time_s();
    part.claims.push(
        NAT_FASTER
            .check(Criterion::below(
                "stride time of the Appendix A trial / stride time of the natural-cadence \
                 ensemble, below 1",
                ratio,
                1.0,
            ))
            .because(Cause::data(
                "the Appendix A trial is not faster than the natural-cadence ensemble",
            ))
            .note(format!(
                "Stride {:.4} s vs {:.4} s: cadence {:.1} vs {:.1} steps/min.",
                d.record.stride_time_s(),
                n.stride_time_s(),
                d.record.cadence_steps_per_min(),
                n.cadence_steps_per_min()
            )),
    );
    let mut plots = Vec::new();
    for (k, (joint, col, spec)) in [
        (Joint::Knee, "knee_sd_deg", &NATURAL_SPECS[1]),
        (Joint::Ankle, "ankle_sd_deg", &NATURAL_SPECS[2]),
    ]
    .into_iter()
    .enumerate()
    {
        let s = sd(col)?;
        let mean = &n.joint(joint).angle_rad;
        // the natural-cadence grid is 0..98 % (+ the closing 100 %); compare on its samples
        let inside = (0..s.len())
            .filter(|&i| {
                let a = d.cycle.at(&d.cycle.joint(joint).angle_rad, n.percent()[i]);
                (a - mean[i]).abs() <= 2.0 * s[i]
            })
            .count();
        part.claims.push(
            spec.check(Criterion::fraction(
                format!(
                    "fraction of the {} natural-cadence samples (every 2 % of the cycle) where \
                     the Appendix A angle is within 2 SD of the ensemble mean, at least 0.9",
                    s.len()
                ),
                inside,
                s.len(),
                0.9,
            ))
            .because(Cause::data(
                "the Appendix A stride leaves the natural-cadence band on more than 10 % of the \
                 cycle",
            )),
        );
        let deg = 180.0 / std::f64::consts::PI;
        let name = if k == 0 {
            "knee flexion"
        } else {
            "ankle dorsiflexion"
        };
        let p = Plot::new(
            &format!("{name}: natural cadence vs Appendix A"),
            "% of gait cycle",
            &format!("{name} (deg)"),
        )
        .line(
            "natural cadence (mean)",
            n.percent()
                .iter()
                .zip(mean)
                .map(|(p, a)| (*p, a * deg))
                .collect(),
        )
        .series(
            "mean ± 2 SD",
            (0..s.len())
                .map(|i| (n.percent()[i], (mean[i] + 2.0 * s[i]) * deg))
                .collect(),
            Style::Dashed,
            Some("#888888"),
        )
        .series(
            "",
            (0..s.len())
                .map(|i| (n.percent()[i], (mean[i] - 2.0 * s[i]) * deg))
                .collect(),
            Style::Dashed,
            Some("#888888"),
        )
        .line(
            "Appendix A trial",
            d.cycle
                .percent()
                .iter()
                .zip(&d.cycle.joint(joint).angle_rad)
                .step_by(10)
                .map(|(p, a)| (*p, a * deg))
                .collect(),
        )
        .render();
        plots.push(p);
    }
    part.figures.push(Figure::new(
        "natural_cadence_angles",
        None,
        format!(
            "Knee flexion and ankle dorsiflexion of Winter's natural-cadence ensemble (mean ± \
             2 SD, stride {NATURAL_STRIDE_S} s) beside the Appendix A stride ({:.3} s); both on \
             % of cycle from heel strike.",
            d.record.stride_time_s()
        ),
        panel(&plots, 2),
    ));
    Ok(part)
}

// ---------------------------------------------------------------------------------------
// Figures 1.3–1.4: the conceptual storage elements

/// Lever arm `r` of C2 and C3 (m): the report gives no dimensions; 5 cm is the order of the
/// human Achilles-tendon moment arm. Only `k r²` (C3) and the ratio `r_a/r_k` (C2) enter the
/// energies, so `r` itself changes the fitted `k`, not the ledger.
const LEVER_M: f64 = 0.05;
/// "Responsible for" / "main part of" an absorption: the element stores at least half of it.
const ACCOUNTS_FOR: f64 = 0.5;
/// Round-off bound of the phs-core ledger (∫ yᵀu dt − ΔH over ≤ 1000 intervals), relative to
/// the largest stored energy: 1e-12.
const PHS_LEDGER_RTOL: f64 = 1e-12;

const C1: Spec = Spec {
    id: "ch1.fig_1_4.c1_accounts_for_a1",
    source: "§1.2.3, Fig. 1.4",
    what: "C1 (knee torsion spring) is responsible for the absorption A1 in pre-swing (fraction \
           of A1 it stores)",
    printed: None,
    unit: "",
};
const C2: Spec = Spec {
    id: "ch1.fig_1_4.c2_accounts_for_a2",
    source: "§1.2.3, Fig. 1.4",
    what: "C2 (thigh–foot spring via lever arms) is responsible for the absorption A2 in late \
           swing (fraction of A2 it stores)",
    printed: None,
    unit: "",
};
const C3: Spec = Spec {
    id: "ch1.fig_1_4.c3_main_part_of_a3",
    source: "§1.2.3, Fig. 1.4",
    what: "C3 (heel–ankle spring) takes the main part of the absorption A3 in stance (fraction \
           of A3 it stores)",
    printed: None,
    unit: "",
};
const SPRINGS_G: Spec = Spec {
    id: "ch1.fig_1_4.springs_supply_g",
    source: "§1.2.3, Fig. 1.4",
    what: "The stored energy is exchanged to the push-off generation G (fraction of G the \
           springs return in the push-off window)",
    printed: None,
    unit: "",
};
const MUSCLE_WORK: Spec = Spec {
    id: "ch1.fig_1_4.muscle_work_reduced",
    source: "§1.2.3, Fig. 1.4",
    what: "The passive elements reduce the positive work the knee and ankle muscles must do \
           (ratio with / without springs)",
    printed: None,
    unit: "",
};
const PHS_LEDGER: Spec = Spec {
    id: "ch1.fig_1_4.phs_ledger",
    source: "Appendix A tables; phs-core storage elements",
    what: "Each element as a phs-core storage element (H = ½ k s², J = R = 0, g = 1) driven by \
           ṡ from the measured angles: ∫ yᵀu dt = ΔH, and H at release equals the crate's \
           ledger",
    printed: None,
    unit: "J/kg",
};

const STORAGE_SPECS: [&Spec; 6] = [&C1, &C2, &C3, &SPRINGS_G, &MUSCLE_WORK, &PHS_LEDGER];

/// The phs-core check: max over elements of |∫ yᵀu dt − ΔH| and |H(release) − crate ledger|.
fn phs_ledger_residual(
    cycle: &CycleRecord,
    fitted: &FittedStorage,
    crate_left: &[f64],
) -> phs_core::Result<(f64, f64)> {
    let t = cycle.stride_time_s();
    let pct = cycle.percent();
    let (mut worst, mut scale) = (0.0_f64, 0.0_f64);
    for ((e, &k), &left) in fitted
        .elements
        .iter()
        .zip(&fitted.stiffness)
        .zip(crate_left)
    {
        let phs = LinearPhs::new(
            DMatrix::from_element(1, 1, k),
            SkewSymmetric::zeros(1),
            Dissipation::zeros(1),
            DMatrix::from_element(1, 1, 1.0),
        )?;
        let path = e.elongation_path(cycle);
        let x = |s: f64| DVector::from_element(1, s);
        let (mut supplied, mut dh) = (0.0, 0.0);
        for w in path.windows(2) {
            let (i, j) = (w[0].0, w[1].0);
            let (s0, s1) = (e.deflection(w[0].1), e.deflection(w[1].1));
            let h = phs.hamiltonian(&x(s1)) - phs.hamiltonian(&x(s0));
            if j == i + 1 {
                // u = ṡ over the interval, y = ∂H/∂s at its ends (trapezoid): exact for
                // H = ½ k s² with piecewise-linear s
                let dt = t * (pct[j] - pct[i]) / 100.0;
                let u = DVector::from_element(1, (s1 - s0) / dt);
                let y0 = phs.output(&x(s0));
                let y1 = phs.output(&x(s1));
                supplied += 0.5 * (y0.dot(&u) + y1.dot(&u)) * dt;
            } else {
                supplied += h; // the 100 % → 0 % wrap: no time, H jumps (see the crate docs)
            }
            dh += h;
        }
        let h_end = path
            .last()
            .map_or(0.0, |&(_, s)| phs.hamiltonian(&x(e.deflection(s))));
        worst = worst.max((supplied - dh).abs()).max((h_end - left).abs());
        scale = scale.max(h_end.abs()).max(dh.abs());
    }
    Ok((worst, scale))
}

#[derive(Serialize)]
struct StorageRow {
    c2_ankle_ratio: f64,
    stiffness: Vec<f64>,
    residual_rms_n_m_per_kg: f64,
    stored_a1_a2_a3: Vec<[f64; 3]>,
    returned_in_g: Vec<f64>,
    left_at_release: Vec<f64>,
    muscle_absorption_a1_a2_a3: [f64; 3],
    muscle_generation_g: f64,
    muscle_positive_work: [f64; 2],
}

fn storage_elements(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch1.fig_1_4_storage_elements";
    let Some(d) = load(ctx, id)? else {
        return Ok(skipped(&STORAGE_SPECS));
    };
    let err = |e: human_gait_data::Error| HarnessError::experiment(id, e);
    let c = &d.cycle;
    let w = d.windows()?;
    let e = phase_energies(c, &w).map_err(err)?;
    let mut rows = Vec::new();
    let mut main = None;
    for ratio in [0.5, 1.0, 2.0] {
        let design = conceptual_design_fig_1_4(&w, d.toe_off_pct(), LEVER_M, ratio).map_err(err)?;
        let fit = fit_storage(c, &design).map_err(err)?;
        let led = storage_ledger(c, &fit, &w).map_err(err)?;
        // energies that vanish (a slack cable at release) are round-off: snapshot them as 0
        let z = |x: f64| if x.abs() < ROUND_OFF_FLOOR { 0.0 } else { x };
        let per = |f: &dyn Fn(&human_gait_data::ElementLedger) -> f64| -> Vec<f64> {
            led.elements.iter().map(|x| z(f(x))).collect()
        };
        rows.push(StorageRow {
            c2_ankle_ratio: ratio,
            stiffness: fit.stiffness.iter().map(|&x| z(x)).collect(),
            residual_rms_n_m_per_kg: fit.residual_rms_n_m_per_kg,
            stored_a1_a2_a3: led
                .elements
                .iter()
                .map(|x| x.stored_a1_a2_a3_j_per_kg.map(z))
                .collect(),
            returned_in_g: per(&|x| x.returned_in_g_j_per_kg),
            left_at_release: per(&|x| x.left_at_release_j_per_kg),
            muscle_absorption_a1_a2_a3: led.muscle_absorption_a1_a2_a3_j_per_kg.map(z),
            muscle_generation_g: z(led.muscle_generation_g_j_per_kg),
            muscle_positive_work: led.muscle_positive_work_j_per_kg.map(z),
        });
        if ratio == 1.0 {
            main = Some((fit, led));
        }
    }
    let Some((fit, led)) = main else {
        return Err(HarnessError::experiment(id, "no default design"));
    };
    let sens = |f: &dyn Fn(&StorageRow) -> f64| -> String {
        rows.iter()
            .map(|r| format!("{:.2}", f(r)))
            .collect::<Vec<_>>()
            .join(" / ")
    };
    let k = &fit.stiffness;
    let design_note = format!(
        "Design: C1 torsion spring s = θk engaged push-off → max knee flexion ({:.1}–{:.1} %); \
         C2 s = −r θk + ρ r θa (r = {LEVER_M} m, ρ = 1, tension only) engaged max knee flexion → \
         toe-off (through heel strike); C3 s = r θa (tension only) engaged heel strike → \
         toe-off; s measured from the engagement. Stiffnesses by \
         least squares (k ≥ 0) of the springs' moments against the measured moments: \
         k1 = {:.3} N·m/kg/rad, k2 = {:.1} N/m/kg, k3 = {:.1} N/m/kg (moment residual {:.3} of \
         RMS {:.3} N·m/kg). Values for ρ = 0.5 / 1 / 2 in the snapshot.",
        w.a1_knee.from_pct,
        w.a1_knee.to_pct,
        k[0],
        k[1],
        k[2],
        fit.residual_rms_n_m_per_kg,
        fit.moment_rms_n_m_per_kg
    );
    let frac = |num: f64, den: f64| if den > 0.0 { num / den } else { f64::NAN };
    let mut part = ChapterPart::new();
    part.note = design_note;
    let design_choice = |what: &str| {
        Cause::model_choice(
            format!(
                "the report gives no geometry, stiffness or engagement of the elements: lever \
                 arm r = {LEVER_M} m, C2's ankle-to-knee lever ratio ρ = 1, tension-only C2 and \
                 C3, stiffnesses fitted to the measured moments ({what})"
            ),
            DOC_STORAGE,
            "measured for ρ = 0.5 / 1 / 2 in the note; the lever arm r changes the fitted \
             stiffnesses, not the energies",
        )
    };
    let accounts = |share: &str| {
        format!(
            "{share} at least {ACCOUNTS_FOR} ('responsible for' / 'the main part of': at least \
             half)"
        )
    };
    let c1 = frac(led.elements[0].stored_a1_a2_a3_j_per_kg[0], e.a1_j_per_kg);
    part.claims.push(
        C1.statement(Criterion::at_least(
            accounts("energy C1 stores in A1's window / A1"),
            c1,
            ACCOUNTS_FOR,
        ))
        .because(design_choice("C1 over A1"))
        .note(format!(
            "C1 stores {:.3} of A1 = {:.3} J/kg; ρ = 0.5 / 1 / 2: {}.",
            led.elements[0].stored_a1_a2_a3_j_per_kg[0],
            e.a1_j_per_kg,
            sens(&|r| frac(r.stored_a1_a2_a3[0][0], e.a1_j_per_kg))
        )),
    );
    let c2 = frac(led.elements[1].stored_a1_a2_a3_j_per_kg[1], e.a2_j_per_kg);
    part.claims.push(
        C2.statement(Criterion::at_least(
            accounts("energy C2 stores in A2's window / A2"),
            c2,
            ACCOUNTS_FOR,
        ))
        .because(design_choice(
            "C2 cannot store late-swing energy without also loading the knee in stance, where \
             the measured knee moment is extensor, so the fit keeps it soft",
        ))
        .note(format!(
            "C2 stores {:.3} of A2 = {:.3} J/kg; ρ = 0.5 / 1 / 2: {}.",
            led.elements[1].stored_a1_a2_a3_j_per_kg[1],
            e.a2_j_per_kg,
            sens(&|r| frac(r.stored_a1_a2_a3[1][1], e.a2_j_per_kg))
        )),
    );
    let c3 = frac(led.elements[2].stored_a1_a2_a3_j_per_kg[2], e.a3_j_per_kg);
    part.claims.push(
        C3.statement(Criterion::at_least(
            accounts("energy C3 stores in A3's window / A3"),
            c3,
            ACCOUNTS_FOR,
        ))
        .because(design_choice("C3 over A3"))
        .note(format!(
            "C3 stores {:.3} J/kg in A3's window (A3 = {:.3} J/kg; C2 adds {:.3}); ρ = 0.5 / 1 / \
             2: {}. A spring fitted to the moments stores what its line implies, which may \
             exceed the joint's absorption (the muscles then supply the difference).",
            led.elements[2].stored_a1_a2_a3_j_per_kg[2],
            e.a3_j_per_kg,
            led.elements[1].stored_a1_a2_a3_j_per_kg[2],
            sens(&|r| frac(r.stored_a1_a2_a3[2][2], e.a3_j_per_kg))
        )),
    );
    let returned: f64 = led.elements.iter().map(|x| x.returned_in_g_j_per_kg).sum();
    let g_frac = frac(returned, e.g_j_per_kg);
    part.claims.push(
        SPRINGS_G
            .statement(Criterion::at_least(
                accounts("energy the springs return during push-off / G"),
                g_frac,
                ACCOUNTS_FOR,
            ))
            .because(design_choice("the springs release in G's window"))
            .note(format!(
                "The springs return {returned:.3} J/kg during push-off of G = {:.3} J/kg; the \
                 muscles still generate {:.3} J/kg there; energy left in the springs at release \
                 (lost through the clutch): C1 {:.3}, C2 {:.3}, C3 {:.3} J/kg. ρ = 0.5 / 1 / 2: \
                 {}.",
                e.g_j_per_kg,
                led.muscle_generation_g_j_per_kg,
                led.elements[0].left_at_release_j_per_kg,
                led.elements[1].left_at_release_j_per_kg,
                led.elements[2].left_at_release_j_per_kg,
                sens(&|r| frac(r.returned_in_g.iter().sum::<f64>(), e.g_j_per_kg))
            )),
    );
    let [w0, w1] = led.muscle_positive_work_j_per_kg;
    part.claims.push(
        MUSCLE_WORK
            .statement(Criterion::below(
                "positive muscle work of knee and ankle over the stride with the three springs \
                 / without them, below 1",
                w1 / w0,
                1.0,
            ))
            .because(design_choice(
                "the three springs in parallel with the muscles",
            ))
            .note(format!(
                "Positive muscle work of knee + ankle over the stride: {w0:.3} J/kg without, \
                 {w1:.3} J/kg with the three springs in parallel (P_muscle = P_joint + dH/dt per \
                 joint); ρ = 0.5 / 1 / 2: {}. This is what a passive device of this layout could \
                 save.",
                sens(&|r| r.muscle_positive_work[1] / r.muscle_positive_work[0])
            )),
    );
    let left: Vec<f64> = led
        .elements
        .iter()
        .map(|x| x.left_at_release_j_per_kg)
        .collect();
    let (res, scale) =
        phs_ledger_residual(c, &fit, &left).map_err(|e| HarnessError::experiment(id, e))?;
    part.claims.push(
        PHS_LEDGER
            .check_bound(res, PHS_LEDGER_RTOL * scale.max(1e-3))
            .because(Cause::unexplained(
                "the trapezoid port energy and ΔH were compared interval by interval",
            ))
            .note(
                "phs_core::LinearPhs with Q = k, J = 0, R = 0, g = 1 per element; input u = ṡ \
                 from the resampled angles, output y = k s; the trapezoid ∫ yᵀu dt telescopes \
                 to ΔH for piecewise-linear s, so the residual is round-off (bound 1e-12 of \
                 the largest stored energy).",
            ),
    );

    // Figure: spring energies and moments over the cycle
    let pct = c.percent();
    let mut hp = Plot::new(
        "Stored energy of the springs",
        "% of gait cycle",
        "H (J/kg)",
    );
    for (el, &kk) in fit.elements.iter().zip(k) {
        let pts: Vec<(f64, f64)> = {
            let mut v: Vec<(f64, f64)> = el
                .elongation_path(c)
                .into_iter()
                .step_by(5)
                .map(|(i, s)| (pct[i], 0.5 * kk * el.deflection(s).powi(2)))
                .collect();
            v.sort_by(|a, b| a.0.total_cmp(&b.0));
            v
        };
        hp = hp.scatter(&el.name, pts);
    }
    let hp = hp
        .vline(d.push_off_pct(), "push-off")
        .vline(d.toe_off_pct(), "toe-off")
        .render();
    let mut spring_m = [vec![0.0; pct.len()], vec![0.0; pct.len()]];
    for (el, &kk) in fit.elements.iter().zip(k) {
        for (i, s) in el.elongation_path(c) {
            let s = el.deflection(s);
            spring_m[0][i] += kk * s * el.knee_lever;
            spring_m[1][i] += kk * s * el.ankle_lever;
        }
    }
    let mut mp = Plot::new(
        "Measured and spring moments",
        "% of gait cycle",
        "moment (N·m/kg)",
    );
    for (j, (joint, name)) in [(Joint::Knee, "knee"), (Joint::Ankle, "ankle")]
        .into_iter()
        .enumerate()
    {
        let m = c.joint(joint).moments().map_err(err)?;
        mp = mp
            .line(
                &format!("{name} measured"),
                pct.iter()
                    .copied()
                    .zip(m.iter().copied())
                    .step_by(5)
                    .collect(),
            )
            .dashed(
                &format!("{name} springs"),
                pct.iter()
                    .copied()
                    .zip(spring_m[j].iter().copied())
                    .step_by(5)
                    .collect(),
            );
    }
    part.figures.push(Figure::new(
        "fig_1_4_storage_elements",
        Some("1.4"),
        format!(
            "The conceptual design of Figure 1.4 (C1 knee torsion spring, C2 thigh–foot spring, \
             C3 heel spring) driven by the Appendix A angles, stiffnesses fitted to the measured \
             moments: stored energy of each spring (left) and the springs' moments against the \
             measured ones (right). The springs return {returned:.3} of G = {:.3} J/kg; the \
             muscles' positive work falls from {w0:.3} to {w1:.3} J/kg.",
            e.g_j_per_kg
        ),
        panel(&[hp, mp.render()], 2),
    ));
    part.snapshots
        .push(Snapshot::new("ch1_fig_1_4_storage_ledger", &rows, 4));
    Ok(part)
}
