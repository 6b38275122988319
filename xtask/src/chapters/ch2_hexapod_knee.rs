//! Chapter 2.3: concept 3's "unexpected internal oscillations" (report §2.3.3), measured.
//!
//! The report dropped concept 3 (two segments joined by a knee, a linear foot spring and an
//! upper lateral spring) because of internal oscillations it does not describe. We measure
//! the relative motion of the passive leg joints over stiffness × frequency and split its
//! spectrum into the gait band (f ≤ 4ν) and the internal band (f > 4ν); concepts 1 and 2 are
//! measured the same way for comparison (docs/models/hexapod.md, "Concept 3: internal
//! oscillations").

use serde::Serialize;

use hexapod_cpg::{FallCause, JointKind, LegConcept, RunOptions, RunOutcome};

use super::Experiment;
use super::ch2_hexapod::{
    DAMPING_FACTORS, Design, GEOMETRY_FIXED, INTEGRATOR_NOTE, TENDENCY, par_runs, ratio,
    run_options, slope, three,
};
use crate::harness::plot::{Heatmap, Plot, panel};
use crate::harness::{
    Cause, ChapterPart, Claim, Criterion, Ctx, DataTable, Figure, HarnessError, Result, Snapshot,
};

/// The experiments of this module.
pub fn experiments() -> Vec<Experiment> {
    vec![Experiment {
        id: "ch2.hexapod_concept_3_internal",
        chapter: 2,
        title: "§2.3.3: concept 3's internal oscillations vs stiffness and frequency",
        run: internal,
    }]
}

const ID: &str = "ch2.hexapod_concept_3_internal";

/// Sampling interval of the joint coordinates (s): Nyquist 250 Hz, above the stiffest leg
/// joint modes of the grid.
const SAMPLE_DT: f64 = 0.002;
/// The internal band starts above this multiple of the CPG frequency (above the gait's third
/// harmonic; fixed before the runs).
const INTERNAL_BAND: f64 = 4.0;
/// The comparison frequency of concepts 1 and 2 (Hz).
const COMPARE_F: f64 = 6.0;
/// The explanation's exponent of the internal frequency in the stiffness: a spring–mass mode
/// has f ∝ √k.
const MODE_EXPONENT: f64 = 0.5;
/// Accepted deviation of the fitted exponent (ours, fixed before the runs): the leg mode also
/// couples to the stance contact and the decoupler, whose stiffness is fixed.
const MODE_EXPONENT_TOL: f64 = 0.2;

/// A passive leg joint: its coordinate index in the state and its type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum JointType {
    /// Revolute about the leg's x axis (lateral: concept 3's upper spring, concept 2's
    /// femur–coxa and first femur–tibia DOF).
    Lateral,
    /// Revolute about the leg's y axis (fore-aft: concept 3's knee).
    Knee,
    /// Prismatic (concept 1's leg spring, concept 2's tarsus, concept 3's foot spring).
    Linear,
}

/// The passive leg joints of a hexapod: those whose spring scales with k_leg (found by
/// building the model at two stiffnesses through the public API).
fn leg_joints(d: &Design, concept: LegConcept) -> hexapod_cpg::Result<Vec<(usize, JointType)>> {
    let a = d.hexapod(concept)?;
    let b = Design {
        stiffness: 2.0 * d.stiffness,
        ..*d
    }
    .hexapod(concept)?;
    let off = a.multibody().joint_offset();
    Ok(a.multibody()
        .bodies()
        .iter()
        .zip(b.multibody().bodies())
        .enumerate()
        .filter(|(_, (x, y))| {
            x.spring.stiffness > 0.0 && y.spring.stiffness > 1.5 * x.spring.stiffness
        })
        .map(|(j, (x, _))| {
            let t = match x.kind {
                JointKind::Prismatic => JointType::Linear,
                _ if x.axis.x.abs() > x.axis.y.abs() => JointType::Lateral,
                _ => JointType::Knee,
            };
            (off + j, t)
        })
        .collect())
}

/// Result of one cell.
#[derive(Clone, Debug)]
struct Cell {
    concept: LegConcept,
    k: f64,
    f: f64,
    fell_at: Option<f64>,
    /// Which fall event stopped the run: 0 = body centre low, 1 = tilt.
    fall_event: Option<usize>,
    /// Largest |angle| of a fore-aft revolute leg joint (concept 3: the knee) over the whole
    /// run (rad): the knee's deflection, NaN if the concept has none.
    knee_max: f64,
    /// Mean over the passive joints of the share of their power above 4ν.
    internal_fraction: f64,
    /// Highest local maximum of the mean normalised spectrum in the internal band (Hz).
    internal_frequency: f64,
    /// RMS of the joint coordinate about its mean, averaged over legs, per type
    /// (rad, rad, m; NaN if the concept has no such joint).
    rms: [f64; 3],
    /// Forward velocity over the window (m/s).
    velocity: f64,
}

/// Power spectrum (one-sided, bins 1..n/2) of `x` after removing its mean and applying a Hann
/// window; bin k is at k/(n dt).
fn spectrum(x: &[f64]) -> Vec<f64> {
    let n = x.len();
    let mean = x.iter().sum::<f64>() / n.max(1) as f64;
    let w: Vec<f64> = x
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let h = 0.5 - 0.5 * (std::f64::consts::TAU * i as f64 / n as f64).cos();
            (v - mean) * h
        })
        .collect();
    (1..=n / 2)
        .map(|k| {
            let (mut re, mut im) = (0.0, 0.0);
            for (i, v) in w.iter().enumerate() {
                let a = std::f64::consts::TAU * (k * i % n) as f64 / n as f64;
                re += v * a.cos();
                im -= v * a.sin();
            }
            re * re + im * im
        })
        .collect()
}

fn rms_about_mean(x: &[f64]) -> f64 {
    let n = x.len().max(1) as f64;
    let mean = x.iter().sum::<f64>() / n;
    (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt()
}

fn simulate(concept: LegConcept, k: f64, f: f64, opts: &RunOptions) -> Result<Cell> {
    simulate_damped(concept, k, f, opts, 1.0, CLEARANCE)
}

/// The drop of every run: the lowest foot starts this far (m) above the ground.
const CLEARANCE: f64 = 0.001;
/// The perturbed start of the fall-sensitivity runs: a drop from twice as high (m).
const CLEARANCE_PERTURBED: f64 = 0.002;

/// [`simulate`] with the leg damping c_leg scaled by `damping`, dropped from `clearance` (m).
fn simulate_damped(
    concept: LegConcept,
    k: f64,
    f: f64,
    opts: &RunOptions,
    damping: f64,
    clearance: f64,
) -> Result<Cell> {
    let err = |e: hexapod_cpg::Error| HarnessError::experiment(ID, e);
    let d = Design::at(k, f);
    let hex = d
        .hexapod_with(concept, |p| p.leg_damping *= damping)
        .map_err(err)?;
    let joints = leg_joints(&d, concept).map_err(err)?;
    // the library's run, sampled every SAMPLE_DT with the full states kept
    let run = hex
        .run(&RunOptions {
            sample_dt: SAMPLE_DT,
            clearance,
            record_states: true,
            ..*opts
        })
        .map_err(err)?;
    let (fell_at, fall_event) = match run.outcome {
        RunOutcome::Completed => (None, None),
        RunOutcome::Fell { t, cause } => (
            Some(t),
            Some(match cause {
                FallCause::BodyOnGround { .. } => 0,
                FallCause::Flipped { .. } => 1,
            }),
        ),
    };
    let states: Vec<(f64, &[f64])> = run
        .samples
        .iter()
        .zip(&run.states)
        .map(|(s, x)| (s.t, x.as_slice()))
        .collect();
    let knee_max = joints
        .iter()
        .filter(|(_, ty)| *ty == JointType::Knee)
        .flat_map(|&(j, _)| states.iter().map(move |(_, x)| x[j].abs()))
        .fold(f64::NAN, f64::max);
    let window: Vec<(f64, &[f64])> = states
        .iter()
        .copied()
        .filter(|(t, _)| *t >= opts.settle - 1e-12)
        .collect();
    let mut cell = Cell {
        concept,
        k,
        f,
        fell_at,
        fall_event,
        knee_max,
        internal_fraction: f64::NAN,
        internal_frequency: f64::NAN,
        rms: [f64::NAN; 3],
        velocity: f64::NAN,
    };
    if fell_at.is_some() || window.len() < 8 {
        return Ok(cell);
    }
    let nq = hex.multibody().nq();
    let base_x = |x: &[f64]| hex.multibody().base_pose(&x[..nq]).translation.vector.x;
    let (t0, x_first) = window[0];
    let (t1, x_last) = window[window.len() - 1];
    cell.velocity = (base_x(x_last) - base_x(x_first)) / (t1 - t0);
    let df = 1.0 / (window.len() as f64 * SAMPLE_DT);
    let mut mean_spec: Vec<f64> = Vec::new();
    let mut fractions = Vec::new();
    let mut rms_sum = [0.0; 3];
    let mut rms_n = [0usize; 3];
    for &(j, ty) in &joints {
        let q: Vec<f64> = window.iter().map(|(_, x)| x[j]).collect();
        let s = spectrum(&q);
        let total: f64 = s.iter().sum();
        let ti = ty as usize;
        rms_sum[ti] += rms_about_mean(&q);
        rms_n[ti] += 1;
        if total <= 0.0 {
            continue;
        }
        let internal: f64 = s
            .iter()
            .enumerate()
            .filter(|(b, _)| (*b + 1) as f64 * df > INTERNAL_BAND * f)
            .map(|(_, p)| p)
            .sum();
        fractions.push(internal / total);
        if mean_spec.is_empty() {
            mean_spec = vec![0.0; s.len()];
        }
        for (m, p) in mean_spec.iter_mut().zip(&s) {
            *m += p / total;
        }
    }
    cell.internal_fraction = fractions.iter().sum::<f64>() / fractions.len().max(1) as f64;
    // the highest local maximum (a bin above both neighbours) in the internal band: the
    // band's edge bin, where the gait harmonics' tail is largest, is not a peak
    cell.internal_frequency = (1..mean_spec.len().saturating_sub(1))
        .filter(|&b| (b + 1) as f64 * df > INTERNAL_BAND * f)
        .filter(|&b| mean_spec[b] > mean_spec[b - 1] && mean_spec[b] > mean_spec[b + 1])
        .map(|b| (b, &mean_spec[b]))
        .fold((f64::NAN, f64::NEG_INFINITY), |(fb, pb), (b, &p)| {
            if p > pb {
                ((b + 1) as f64 * df, p)
            } else {
                (fb, pb)
            }
        })
        .0;
    for t in 0..3 {
        if rms_n[t] > 0 {
            cell.rms[t] = rms_sum[t] / rms_n[t] as f64;
        }
    }
    Ok(cell)
}

fn internal(ctx: &Ctx) -> Result<ChapterPart> {
    let opts = run_options(ctx);
    let ks: Vec<f64> = ctx.pick(
        vec![1000.0, 10000.0],
        vec![300.0, 1000.0, 3000.0, 10000.0, 30000.0],
    );
    let fs: Vec<f64> = ctx.pick(vec![COMPARE_F], vec![4.0, COMPARE_F, 8.0]);
    let mut specs: Vec<(LegConcept, f64, f64)> = Vec::new();
    for &k in &ks {
        for &f in &fs {
            specs.push((LegConcept::Knee, k, f));
        }
    }
    for c in [LegConcept::Slip, LegConcept::Insect] {
        for &k in &ks {
            specs.push((c, k, COMPARE_F));
        }
    }
    let mut cells: Vec<Cell> = par_runs(ctx, "hexapod concept 3", &specs, |&(c, k, f)| {
        simulate(c, k, f, &opts)
    })?;
    // concepts 1 and 2 at the other frequencies, where concept 3 stands (the comparison of
    // the internal fractions needs all three at the same cell)
    let more: Vec<(LegConcept, f64, f64)> = cells
        .iter()
        .filter(|x| x.concept == LegConcept::Knee && x.f != COMPARE_F && x.fell_at.is_none())
        .flat_map(|x| [(LegConcept::Slip, x.k, x.f), (LegConcept::Insect, x.k, x.f)])
        .collect();
    cells.extend(par_runs(
        ctx,
        "hexapod concept 3 (comparison)",
        &more,
        |&(c, k, f)| simulate(c, k, f, &opts),
    )?);
    let get = |c: LegConcept, k: f64, f: f64| {
        cells
            .iter()
            .find(|x| x.concept == c && x.k == k && x.f == f)
    };
    // damping sensitivity: concept 3 at c_leg × 0.5 and × 1.5 at the first cell where all
    // three concepts stand (two runs)
    let fraction =
        |c: LegConcept, k: f64, f: f64| get(c, k, f).map_or(f64::NAN, |x| x.internal_fraction);
    let sens_cell = fs
        .iter()
        .flat_map(|&f| ks.iter().map(move |&k| (k, f)))
        .find(|&(k, f)| {
            [LegConcept::Slip, LegConcept::Insect, LegConcept::Knee]
                .iter()
                .all(|&c| fraction(c, k, f).is_finite())
        });
    let damping_text = match sens_cell {
        None => "no cell where all three concepts stand for the damping runs".to_string(),
        Some((k, f)) => {
            let factors = [DAMPING_FACTORS[0], DAMPING_FACTORS[2]];
            let runs = par_runs(ctx, "hexapod concept 3 (damping)", &factors, |&d| {
                simulate_damped(LegConcept::Knee, k, f, &opts, d, CLEARANCE)
            })?;
            let nominal = get(LegConcept::Knee, k, f);
            let show =
                |x: Option<&Cell>, g: fn(&Cell) -> f64| x.filter(|c| c.fell_at.is_none()).map(g);
            format!(
                "leg damping c_leg × 0.5 / × 1 / × 1.5 at k_leg = {k} N/m, ν = {f} Hz: concept \
                 3's internal fraction {}, its largest knee deflection {} (concepts 1 / 2 at \
                 the nominal damping: {:.3} / {:.3})",
                three(
                    [
                        show(runs.first(), |c| c.internal_fraction),
                        show(nominal, |c| c.internal_fraction),
                        show(runs.get(1), |c| c.internal_fraction),
                    ],
                    ""
                ),
                three(
                    [
                        show(runs.first(), |c| c.knee_max),
                        show(nominal, |c| c.knee_max),
                        show(runs.get(1), |c| c.knee_max),
                    ],
                    "rad"
                ),
                fraction(LegConcept::Slip, k, f),
                fraction(LegConcept::Insect, k, f)
            )
        }
    };
    let mut part = ChapterPart::new();
    part.note = format!(
        "Internal fraction = share of the passive leg-joint motion (each joint's power spectrum \
         over the measurement window, mean removed, Hann window, joint-averaged) above \
         {INTERNAL_BAND}ν, the gait's third harmonic; internal frequency = highest spectral peak \
         in that band. Concept 3 over k_leg ∈ {{{}}} N/m × ν ∈ {{{}}} Hz, concepts 1 and 2 at ν = \
         {COMPARE_F} Hz and at the cells where concept 3 stands. The report drops concept 3 for \
         “unexpected internal oscillations due to some poor design decisions” that it does not \
         describe: our concept 3 geometry is our own (docs/models/hexapod.md#concept-3).\
         {INTEGRATOR_NOTE}",
        ks.iter()
            .map(|k| format!("{k}"))
            .collect::<Vec<_>>()
            .join(", "),
        fs.iter()
            .map(|f| format!("{f}"))
            .collect::<Vec<_>>()
            .join(", "),
    );
    // (a) concept 3 oscillates more internally than concepts 1 and 2, at every cell where all
    // three stand
    let (mut more, mut compared) = (0, 0);
    let mut listing = Vec::new();
    for &f in &fs {
        for &k in &ks {
            let fr = |c| get(c, k, f).map_or(f64::NAN, |x| x.internal_fraction);
            let (a, b, c) = (
                fr(LegConcept::Slip),
                fr(LegConcept::Insect),
                fr(LegConcept::Knee),
            );
            if a.is_finite() && b.is_finite() && c.is_finite() {
                compared += 1;
                if c > a && c > b {
                    more += 1;
                }
                listing.push(format!("k = {k} ν = {f}: {a:.3} / {b:.3} / {c:.3}"));
            }
        }
    }
    let frac_span = |c: LegConcept| {
        cells
            .iter()
            .filter(|x| x.concept == c && x.internal_fraction.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                (a.min(x.internal_fraction), b.max(x.internal_fraction))
            })
    };
    let (l3, h3) = frac_span(LegConcept::Knee);
    let (l1, h1) = frac_span(LegConcept::Slip);
    let (l2, h2) = frac_span(LegConcept::Insect);
    part.claims.push(
        Claim::statement(
            format!("{ID}.concept_3_more_internal_motion"),
            2,
            "§2.3.3",
            "“the third concept experienced unexpected internal oscillations”: more of its \
             leg-joint motion lies above the gait band than for concepts 1 and 2",
            Criterion::above(
                format!(
                    "fraction of the {compared} cells (k_leg, ν) where all three concepts stand \
                     in which concept 3's internal fraction exceeds both others' ({more}); holds \
                     if more than half"
                ),
                ratio(more, compared),
                TENDENCY,
            ),
        )
        .because(Cause::model_choice(
            "concept 3's geometry (knee lever arm 0.028 m, lateral and foot springs) is ours: the \
             report describes neither the design nor its oscillations",
            "docs/models/hexapod.md#concept-3",
            format!(
                "internal fractions over the map: concept 3 {l3:.3}–{h3:.3}, concept 1 \
                 {l1:.3}–{h1:.3}, concept 2 {l2:.3}–{h2:.3}; {damping_text}; {GEOMETRY_FIXED}"
            ),
        ))
        .note(format!(
            "internal fraction, concept 1 / 2 / 3: {}",
            if listing.is_empty() {
                "no cell where all three stand".to_string()
            } else {
                listing.join("; ")
            }
        )),
    );
    // (a') robustness: concept 3 falls more often than concepts 1 and 2
    let fall_share = |c: LegConcept, f: f64| {
        let row: Vec<&Cell> = ks.iter().filter_map(|&k| get(c, k, f)).collect();
        row.iter().filter(|x| x.fell_at.is_some()).count() as f64 / row.len().max(1) as f64
    };
    let (s1, s2, s3) = (
        fall_share(LegConcept::Slip, COMPARE_F),
        fall_share(LegConcept::Insect, COMPARE_F),
        fall_share(LegConcept::Knee, COMPARE_F),
    );
    // sensitivity of the fall pattern to the start: the same runs dropped from 2 mm
    let concepts = [LegConcept::Slip, LegConcept::Insect, LegConcept::Knee];
    let perturbed_specs: Vec<(LegConcept, f64)> = concepts
        .iter()
        .flat_map(|&c| ks.iter().map(move |&k| (c, k)))
        .collect();
    let perturbed = par_runs(
        ctx,
        "hexapod concept 3 (start)",
        &perturbed_specs,
        |&(c, k)| simulate_damped(c, k, COMPARE_F, &opts, 1.0, CLEARANCE_PERTURBED),
    )?;
    let perturbed_share = |c: LegConcept| {
        let row: Vec<&Cell> = perturbed.iter().filter(|x| x.concept == c).collect();
        row.iter().filter(|x| x.fell_at.is_some()).count() as f64 / row.len().max(1) as f64
    };
    let (p1, p2, p3) = (
        perturbed_share(LegConcept::Slip),
        perturbed_share(LegConcept::Insect),
        perturbed_share(LegConcept::Knee),
    );
    let changed = perturbed
        .iter()
        .filter(|p| {
            get(p.concept, p.k, COMPARE_F)
                .is_some_and(|n| n.fell_at.is_some() != p.fell_at.is_some())
        })
        .count();
    let start_text = format!(
        "dropped from {:.0} mm instead of {:.0} mm, the fall shares are {p1:.2} / {p2:.2} / \
         {p3:.2} and {changed} of the {} runs change between standing and falling: the fall \
         pattern is sensitive to the start, so the comparison is one sample of it",
        CLEARANCE_PERTURBED * 1e3,
        CLEARANCE * 1e3,
        perturbed.len()
    );
    let knee_listing: Vec<String> = cells
        .iter()
        .filter(|x| x.concept == LegConcept::Knee)
        .map(|x| {
            format!(
                "k = {} ν = {}: {:.2} rad{}",
                x.k,
                x.f,
                x.knee_max,
                match (x.fell_at, x.fall_event) {
                    (Some(t), Some(0)) => format!(" (body down at {t:.2} s)"),
                    (Some(t), _) => format!(" (flipped at {t:.2} s)"),
                    _ => String::new(),
                }
            )
        })
        .collect();
    part.claims.push(
        Claim::check(
            format!("{ID}.concept_3_falls_most"),
            2,
            "our explanation of the report's failure of concept 3: it falls at more stiffness \
             settings than concepts 1 and 2",
            Criterion::above(
                format!(
                    "share of the {} stiffnesses at ν = {COMPARE_F} Hz at which concept 3 falls \
                     minus the larger share of concepts 1 and 2 (concepts 1 / 2 / 3: {s1:.2} / \
                     {s2:.2} / {s3:.2}); holds if above 0",
                    ks.len()
                ),
                s3 - s1.max(s2),
                0.0,
            ),
        )
        .because(Cause::model_choice(
            "concept 3's geometry (knee lever arm 0.028 m on the load path) is ours",
            "docs/models/hexapod.md#concept-3",
            format!(
                "fall shares at ν = {COMPARE_F} Hz: concepts 1 / 2 / 3 {s1:.2} / {s2:.2} / \
                 {s3:.2}; {start_text}; {damping_text}; {GEOMETRY_FIXED}"
            ),
        ))
        .note(format!(
            "Largest knee deflection over each concept-3 run: {}. A soft knee with a short lever \
             arm (0.028 m) deflects statically by about m g/(3·2 k_leg·0.028 m) (0.58 rad at 300 \
             N/m) under a tripod's share of the weight.",
            knee_listing.join(", ")
        )),
    );
    // (b) explanation: the internal frequency is a leg-joint spring–mass mode, f ∝ k^α
    let pts: Vec<(f64, f64)> = cells
        .iter()
        .filter(|x| x.concept == LegConcept::Knee && x.internal_frequency.is_finite())
        .map(|x| (x.k.ln(), x.internal_frequency.ln()))
        .collect();
    let alpha = slope(&pts);
    let knee_rms_slope = slope(
        &cells
            .iter()
            .filter(|x| x.concept == LegConcept::Knee && x.rms[1] > 0.0)
            .map(|x| (x.k.ln(), x.rms[1].ln()))
            .collect::<Vec<_>>(),
    );
    let harmonics: Vec<String> = cells
        .iter()
        .filter(|x| x.concept == LegConcept::Knee && x.internal_frequency.is_finite())
        .map(|x| {
            format!(
                "k = {} ν = {}: {:.1} Hz ({:.2}ν)",
                x.k,
                x.f,
                x.internal_frequency,
                x.internal_frequency / x.f
            )
        })
        .collect();
    let a = alpha.unwrap_or(f64::NAN);
    part.claims.push(
        Claim::check(
            format!("{ID}.concept_3_internal_frequency_exponent"),
            2,
            "a hypothesis of ours for the report's internal oscillations: they are a spring–mass \
             mode of concept 3's leg joints, whose frequency grows as k_leg^α with α ≈ 0.5",
            Criterion::at_most(
                format!(
                    "|α − {MODE_EXPONENT}|, α = {a:.3} the least-squares slope of ln(internal \
                     frequency) on ln(k_leg) over the {} standing concept-3 cells with a peak; \
                     holds if at most {MODE_EXPONENT_TOL} (fixed before the runs)",
                    pts.len()
                ),
                (a - MODE_EXPONENT).abs(),
                MODE_EXPONENT_TOL,
            ),
        )
        .because(Cause::model_choice(
            "concept 3's geometry is ours; the hypothesis is ours",
            "docs/models/hexapod.md#concept-3",
            format!(
                "fitted α = {a:.3}; the internal peaks sit at multiples of ν (listed in the note), \
                 the gait's harmonics rather than a leg mode"
            ),
        ))
        .note(format!(
            "Internal frequencies, in multiples of ν (a value near an integer is a gait harmonic \
             rather than a free leg mode): {}. The knee's RMS motion scales as k_leg^{} (least \
             squares over the same cells; −1 is a quasi-static compliance).",
            if harmonics.is_empty() {
                "none".to_string()
            } else {
                harmonics.join(", ")
            },
            knee_rms_slope.map_or("(no fit)".to_string(), |s| format!("{s:.2}"))
        )),
    );
    // figure
    let logk = |k: f64| k.log10();
    let mut p_frac = Plot::new(
        "share of leg-joint motion above 4ν",
        "log10 k_leg (N/m)",
        "internal fraction",
    );
    let mut p_freq = Plot::new(
        "internal frequency (concept 3)",
        "log10 k_leg (N/m)",
        "log10 peak frequency above 4ν (Hz)",
    );
    let mut p_rms = Plot::new(
        "concept 3 joint motion (RMS about mean)",
        "log10 k_leg (N/m)",
        "log10 RMS (rad or m)",
    );
    for &f in &fs {
        let row: Vec<&Cell> = ks
            .iter()
            .filter_map(|&k| get(LegConcept::Knee, k, f))
            .filter(|x| x.fell_at.is_none())
            .collect();
        p_frac = p_frac.line(
            &format!("concept 3, ν = {f} Hz"),
            row.iter()
                .map(|x| (logk(x.k), x.internal_fraction))
                .collect(),
        );
        p_freq = p_freq.line(
            &format!("ν = {f} Hz"),
            row.iter()
                .filter(|x| x.internal_frequency.is_finite())
                .map(|x| (logk(x.k), x.internal_frequency.log10()))
                .collect(),
        );
        if f == COMPARE_F {
            for (ti, name) in [
                (0, "lateral (rad)"),
                (1, "knee (rad)"),
                (2, "foot spring (m)"),
            ] {
                p_rms = p_rms.line(
                    name,
                    row.iter()
                        .filter(|x| x.rms[ti] > 0.0)
                        .map(|x| (logk(x.k), x.rms[ti].log10()))
                        .collect(),
                );
            }
        }
    }
    for c in [LegConcept::Slip, LegConcept::Insect] {
        p_frac = p_frac.dashed(
            &format!("concept {}, ν = {COMPARE_F} Hz", c.number()),
            ks.iter()
                .filter_map(|&k| get(c, k, COMPARE_F))
                .filter(|x| x.fell_at.is_none())
                .map(|x| (logk(x.k), x.internal_fraction))
                .collect(),
        );
    }
    if let Some(a) = alpha {
        // lines through the centroid of the fitted points, over their stiffness range
        let n = pts.len() as f64;
        let (xm, ym) = (
            pts.iter().map(|p| p.0).sum::<f64>() / n,
            pts.iter().map(|p| p.1).sum::<f64>() / n,
        );
        let (xa, xb) = pts
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                (a.min(p.0), b.max(p.0))
            });
        let ln10 = std::f64::consts::LN_10;
        let line = |e: f64| {
            [xa, xb]
                .iter()
                .map(|&x| (x / ln10, (ym + e * (x - xm)) / ln10))
                .collect::<Vec<_>>()
        };
        p_freq = p_freq
            .dashed(&format!("fit α = {a:.2}"), line(a))
            .dashed("√k (α = 0.5)", line(MODE_EXPONENT));
    }
    part.figures.push(Figure::new(
        "fig_hexapod_concept_3_internal",
        None,
        format!(
            "Concept 3 in the stiffness × frequency grid (report §2.3.3 gives no figure): forward \
             velocity (grey: fell or flipped); share of the \
             passive leg-joint motion above {INTERNAL_BAND}ν (the gait's third harmonic) vs leg \
             stiffness, with concepts 1 and 2 at ν = {COMPARE_F} Hz; the frequency of the internal \
             peak with a √k reference; RMS relative motion of the lateral joint, knee and foot \
             spring. Fallen runs are missing."
        ),
        panel(
            &[
                Heatmap::new(
                    "Concept 3: forward velocity",
                    "CPG frequency ν (Hz)",
                    "log10 leg stiffness k_leg (N/m)",
                    fs.clone(),
                    ks.iter().map(|k| k.log10()).collect(),
                    ks.iter()
                        .map(|&k| {
                            fs.iter()
                                .map(|&f| {
                                    get(LegConcept::Knee, k, f).map_or(f64::NAN, |x| x.velocity)
                                })
                                .collect()
                        })
                        .collect(),
                )
                .z_label("v (m/s)")
                .render(),
                p_frac.render(),
                p_freq.render(),
                p_rms.render(),
            ],
            2,
        ),
    ));
    part.tables.push(DataTable::new(
        "hexapod_concept_3_internal",
        &[
            "concept",
            "k_leg_N_per_m",
            "frequency_Hz",
            "fell_at_s",
            "velocity_m_s",
            "internal_fraction",
            "internal_frequency_Hz",
            "rms_lateral_rad",
            "rms_knee_rad",
            "rms_linear_m",
            "knee_max_rad",
            "fall_event",
        ],
        cells
            .iter()
            .map(|x| {
                vec![
                    f64::from(x.concept.number()),
                    x.k,
                    x.f,
                    x.fell_at.unwrap_or(f64::NAN),
                    x.velocity,
                    x.internal_fraction,
                    x.internal_frequency,
                    x.rms[0],
                    x.rms[1],
                    x.rms[2],
                    x.knee_max,
                    x.fall_event.map_or(f64::NAN, |e| e as f64),
                ]
            })
            .collect(),
    ));
    #[derive(Serialize)]
    struct Snap {
        concept: u32,
        k: f64,
        f: f64,
        fell_at: Option<f64>,
        internal_fraction: Option<f64>,
        internal_frequency_hz: Option<f64>,
    }
    let fin = |v: f64| v.is_finite().then_some(v);
    let snap: Vec<Snap> = cells
        .iter()
        .map(|x| Snap {
            concept: x.concept.number(),
            k: x.k,
            f: x.f,
            fell_at: x.fell_at,
            internal_fraction: fin(x.internal_fraction),
            internal_frequency_hz: fin(x.internal_frequency),
        })
        .collect();
    part.snapshots
        .push(Snapshot::new("ch2_hexapod_concept_3_internal", &snap, 3));
    Ok(part)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Round-off bound of the DFT and the least-squares slope on exact data.
    const ROUND_OFF: f64 = 1e-9;

    #[test]
    fn spectrum_of_a_sinusoid_peaks_at_its_frequency() {
        // 30 Hz plus an offset, 1.5 s at the experiment's sampling: bin k is at k/1.5 Hz
        let n = 750;
        let x: Vec<f64> = (0..n)
            .map(|i| 0.3 + (std::f64::consts::TAU * 30.0 * i as f64 * SAMPLE_DT).sin())
            .collect();
        let s = spectrum(&x);
        assert_eq!(s.len(), n / 2);
        let peak = (0..s.len())
            .max_by(|&a, &b| s[a].total_cmp(&s[b]))
            .unwrap_or(0);
        let df = 1.0 / (n as f64 * SAMPLE_DT);
        assert!(((peak + 1) as f64 * df - 30.0).abs() < ROUND_OFF);
        // the mean is removed: the power near 0 Hz is round-off
        assert!(s[0] < ROUND_OFF * s[peak]);
        // a Hann window leaks into the two neighbouring bins only (sidelobes < 1e-3)
        let total: f64 = s.iter().sum();
        let main: f64 = s[peak - 1..=peak + 1].iter().sum();
        assert!(main / total > 0.999);
    }

    #[test]
    fn rms_and_slope_on_exact_data() {
        assert!((rms_about_mean(&[1.0, -1.0, 1.0, -1.0]) - 1.0).abs() < ROUND_OFF);
        let pts: Vec<(f64, f64)> = (0..5).map(|i| (i as f64, 0.5 * i as f64 - 2.0)).collect();
        assert!((slope(&pts).unwrap_or(f64::NAN) - 0.5).abs() < ROUND_OFF);
        assert_eq!(slope(&[(1.0, 2.0), (1.0, 3.0)]), None);
    }

    #[test]
    fn claims_are_identical_on_one_and_two_threads() {
        let one = super::super::ch2_hexapod::quick_claims_on(internal, 1);
        assert!(one.is_ok(), "{one:?}");
        assert_eq!(one, super::super::ch2_hexapod::quick_claims_on(internal, 2));
    }
}
