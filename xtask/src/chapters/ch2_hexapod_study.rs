//! Chapter 2.3: a gait-parameter design study of the hexapod (beyond the report's grid).
//!
//! The grid of Figures 2.19–2.22 runs one gait. The report gives none of its gait
//! parameters, so this study asks which speeds our model reaches when the CPG amplitude, the
//! foot-lift ratio, the servo gains, the frequency and the leg stiffness are chosen by a design
//! rule fixed beforehand (docs/models/hexapod.md, "Gait-parameter design study"): maximise the
//! forward velocity among admissible runs (no fall, RMS height ≤ 10 mm, RMS pitch ≤ 0.1 rad),
//! by greedy coordinate ascent from the nominal tripod.

use serde::Serialize;

use hexapod_cpg::{LegConcept, Metrics, RunOptions, RunOutcome};

use super::Experiment;
use super::ch2_hexapod::{
    ABOVE_2, DOC_ENERGY, DOC_GAIT, DOC_LEGS, Design, GEOMETRY_FIXED, INTEGRATOR_NOTE, TENDENCY,
    par_runs, printed_precision, ratio, run_options,
};
use crate::harness::plot::{Plot, panel};
use crate::harness::{
    Cause, ChapterPart, Claim, Criterion, Ctx, DataTable, Figure, HarnessError, Result, Snapshot,
};

/// The experiments of this module.
pub fn experiments() -> Vec<Experiment> {
    vec![Experiment {
        id: "ch2.hexapod_design_study",
        chapter: 2,
        title: "§2.3.3: gait-parameter design study — which speeds the model reaches (beyond the report)",
        run: study,
    }]
}

const ID: &str = "ch2.hexapod_design_study";

/// Admissible ("stable running"): RMS body-height oscillation at most 10 mm (2.5× the
/// smooth-running threshold; fixed before the study, docs/models/hexapod.md).
const ADMISSIBLE_HEIGHT_RMS: f64 = 0.010;
/// Admissible: RMS pitch oscillation at most 0.1 rad (3.3× the smooth-running threshold).
const ADMISSIBLE_PITCH_RMS: f64 = 0.1;

/// A swept gait parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Param {
    Amplitude,
    LiftRatio,
    Gain,
    Frequency,
    Stiffness,
}

impl Param {
    /// The search order of the greedy coordinate ascent.
    const ORDER: [Param; 5] = [
        Param::Amplitude,
        Param::LiftRatio,
        Param::Gain,
        Param::Frequency,
        Param::Stiffness,
    ];

    fn name(self) -> &'static str {
        match self {
            Param::Amplitude => "amplitude",
            Param::LiftRatio => "lift_ratio",
            Param::Gain => "servo_gain",
            Param::Frequency => "frequency",
            Param::Stiffness => "stiffness",
        }
    }

    fn label(self) -> &'static str {
        match self {
            Param::Amplitude => "CPG amplitude R (rad)",
            Param::LiftRatio => "lift ratio λ (lift = λR)",
            Param::Gain => "servo gain factor g",
            Param::Frequency => "CPG frequency ν (Hz)",
            Param::Stiffness => "log10 leg stiffness k_leg (N/m)",
        }
    }

    /// The grid of the parameter (docs/models/hexapod.md); quick mode sweeps R only.
    fn grid(self, ctx: &Ctx) -> Vec<f64> {
        let n = Design::NOMINAL;
        match self {
            Param::Amplitude => ctx.pick(vec![0.35, 0.5], vec![0.25, 0.35, 0.45, 0.55]),
            Param::LiftRatio => ctx.pick(vec![n.lift_ratio], vec![0.25, 0.5, 0.75, 1.0]),
            Param::Gain => ctx.pick(vec![n.gain], vec![0.5, 1.0, 2.0]),
            Param::Frequency => ctx.pick(vec![n.frequency], vec![4.0, 5.0, 6.0, 8.0, 10.0]),
            Param::Stiffness => ctx.pick(vec![n.stiffness], vec![1000.0, 3000.0, 10000.0]),
        }
    }

    fn get(self, d: &Design) -> f64 {
        match self {
            Param::Amplitude => d.amplitude,
            Param::LiftRatio => d.lift_ratio,
            Param::Gain => d.gain,
            Param::Frequency => d.frequency,
            Param::Stiffness => d.stiffness,
        }
    }

    fn set(self, d: Design, v: f64) -> Design {
        let mut d = d;
        match self {
            Param::Amplitude => d.amplitude = v,
            Param::LiftRatio => d.lift_ratio = v,
            Param::Gain => d.gain = v,
            Param::Frequency => d.frequency = v,
            Param::Stiffness => d.stiffness = v,
        }
        d
    }

    /// Abscissa of the figure.
    fn axis(self, v: f64) -> f64 {
        if self == Param::Stiffness {
            v.log10()
        } else {
            v
        }
    }
}

/// One simulated design.
#[derive(Clone, Copy, Debug)]
struct Run {
    concept: LegConcept,
    design: Design,
    fell_at: Option<f64>,
    metrics: Option<Metrics>,
}

impl Run {
    /// The design rule's admissibility: completed, RMS height and pitch within the bounds.
    fn admissible(&self) -> bool {
        self.metrics.is_some_and(|m| {
            m.height_rms <= ADMISSIBLE_HEIGHT_RMS && m.pitch_rms <= ADMISSIBLE_PITCH_RMS
        })
    }

    fn velocity(&self) -> Option<f64> {
        self.metrics.map(|m| m.forward_velocity)
    }
}

fn simulate(concept: LegConcept, design: Design, opts: &RunOptions) -> Result<Run> {
    let err = |e: hexapod_cpg::Error| HarnessError::experiment(ID, e);
    let r = design
        .hexapod(concept)
        .map_err(err)?
        .run(opts)
        .map_err(err)?;
    Ok(Run {
        concept,
        design,
        fell_at: match r.outcome {
            RunOutcome::Completed => None,
            RunOutcome::Fell { t, .. } => Some(t),
        },
        metrics: r.metrics,
    })
}

/// Runs of the designs not yet in `cache` (in parallel, appended in index order).
fn run_missing(
    cache: &mut Vec<Run>,
    specs: &[(LegConcept, Design)],
    opts: &RunOptions,
    ctx: &Ctx,
) -> Result<()> {
    let mut todo: Vec<(LegConcept, Design)> = Vec::new();
    for &(c, d) in specs {
        let known = cache.iter().any(|r| r.concept == c && r.design == d);
        if !known && !todo.contains(&(c, d)) {
            todo.push((c, d));
        }
    }
    let new = par_runs(ctx, "hexapod design study", &todo, |&(c, d)| {
        simulate(c, d, opts)
    })?;
    cache.extend(new);
    Ok(())
}

fn lookup(cache: &[Run], c: LegConcept, d: Design) -> Run {
    cache
        .iter()
        .copied()
        .find(|r| r.concept == c && r.design == d)
        .unwrap_or(Run {
            concept: c,
            design: d,
            fell_at: None,
            metrics: None,
        })
}

/// One stage of the ascent for one concept: the sweep and the chosen value.
#[derive(Clone, Debug)]
struct Stage {
    param: Param,
    concept: LegConcept,
    runs: Vec<Run>,
    chosen: f64,
}

impl Stage {
    /// Velocities of the admissible runs of the sweep.
    fn admissible_speeds(&self) -> Vec<f64> {
        self.runs
            .iter()
            .filter(|r| r.admissible())
            .filter_map(Run::velocity)
            .collect()
    }
}

fn study(ctx: &Ctx) -> Result<ChapterPart> {
    let opts = run_options(ctx);
    let concepts = [LegConcept::Slip, LegConcept::Insect];
    let mut design = [Design::NOMINAL; 2];
    let mut cache: Vec<Run> = Vec::new();
    let mut stages: Vec<Stage> = Vec::new();
    for param in Param::ORDER {
        let grid = param.grid(ctx);
        let specs: Vec<(LegConcept, Design)> = concepts
            .iter()
            .zip(&design)
            .flat_map(|(&c, &d)| grid.iter().map(move |&v| (c, param.set(d, v))))
            .collect();
        run_missing(&mut cache, &specs, &opts, ctx)?;
        for (ci, &c) in concepts.iter().enumerate() {
            let runs: Vec<Run> = grid
                .iter()
                .map(|&v| lookup(&cache, c, param.set(design[ci], v)))
                .collect();
            let cands: Vec<(bool, Option<f64>)> = runs
                .iter()
                .map(|r| (r.admissible(), r.velocity()))
                .collect();
            if let Some(i) = best_index(&cands) {
                design[ci] = runs[i].design;
            }
            stages.push(Stage {
                param,
                concept: c,
                runs,
                chosen: param.get(&design[ci]),
            });
        }
    }
    // both concepts at concept 1's design: the same excitation (report: "at the same tripod
    // excitation frequency")
    let same = [
        (LegConcept::Slip, design[0]),
        (LegConcept::Insect, design[0]),
        (LegConcept::Slip, design[1]),
        (LegConcept::Insect, design[1]),
    ];
    run_missing(&mut cache, &same, &opts, ctx)?;
    let best: Vec<Run> = concepts
        .iter()
        .zip(&design)
        .map(|(&c, &d)| lookup(&cache, c, d))
        .collect();
    // chosen values on the edge of their grid: the optimum may lie outside the swept range
    let edges: Vec<String> = concepts
        .iter()
        .zip(&design)
        .map(|(c, d)| {
            let e: Vec<String> = Param::ORDER
                .iter()
                .filter(|p| {
                    let g = p.grid(ctx);
                    let v = p.get(d);
                    g.len() > 1 && (v == g[0] || v == g[g.len() - 1])
                })
                .map(|p| format!("{} = {}", p.name(), p.get(d)))
                .collect();
            format!(
                "concept {}: {}",
                c.number(),
                if e.is_empty() {
                    "none".into()
                } else {
                    e.join(", ")
                }
            )
        })
        .collect();
    let mut part = ChapterPart::new();
    claims(&mut part, &best, &stages, &cache, design, &edges.join("; "));
    figure(&mut part, &stages, ctx);
    table(&mut part, &stages, &design);
    #[derive(Serialize)]
    struct SnapBest {
        concept: u32,
        design: Design,
        velocity_m_s: Option<f64>,
        admissible: bool,
    }
    #[derive(Serialize)]
    struct SnapStage {
        concept: u32,
        param: &'static str,
        chosen: f64,
        speeds: Vec<Option<f64>>,
    }
    let snap_best: Vec<SnapBest> = best
        .iter()
        .map(|r| SnapBest {
            concept: r.concept.number(),
            design: r.design,
            velocity_m_s: r.velocity(),
            admissible: r.admissible(),
        })
        .collect();
    let snap_stages: Vec<SnapStage> = stages
        .iter()
        .map(|s| SnapStage {
            concept: s.concept.number(),
            param: s.param.name(),
            chosen: s.chosen,
            speeds: s.runs.iter().map(Run::velocity).collect(),
        })
        .collect();
    part.snapshots.push(Snapshot::new(
        "ch2_hexapod_design_study_best",
        &snap_best,
        3,
    ));
    part.snapshots.push(Snapshot::new(
        "ch2_hexapod_design_study_stages",
        &snap_stages,
        3,
    ));
    Ok(part)
}

/// The design rule's choice among the runs of a sweep, given (admissible, velocity) in grid
/// order: the fastest admissible run; ties keep the earlier grid value; `None` if no run is
/// admissible (the stage then keeps the incumbent).
fn best_index(cands: &[(bool, Option<f64>)]) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for (i, c) in cands.iter().enumerate() {
        if let (true, Some(v)) = *c
            && best.is_none_or(|(_, b)| v > b)
        {
            best = Some((i, v));
        }
    }
    best.map(|b| b.0)
}

fn describe(d: &Design) -> String {
    format!(
        "R = {} rad, λ = {}, g = {} (k_p = {} N·m/rad), ν = {} Hz, k_leg = {} N/m",
        d.amplitude,
        d.lift_ratio,
        d.gain,
        20.0 * d.gain,
        d.frequency,
        d.stiffness
    )
}

fn claims(
    part: &mut ChapterPart,
    best: &[Run],
    stages: &[Stage],
    cache: &[Run],
    designs: [Design; 2],
    edges: &str,
) {
    part.note = format!(
        "Beyond the report's grid: the report gives none of its gait parameters, so the gait is \
         chosen by a design rule fixed before the study (docs/models/hexapod.md#gait): maximise \
         the mean forward velocity among admissible runs (3 s, no fall, RMS height ≤ {} mm, RMS \
         pitch ≤ {} rad) by greedy coordinate ascent R → λ → g → ν → k_leg from the nominal \
         tripod; {} runs in all. Our robot's geometry is ours, not the report's (unknown). \
         Chosen values on the edge of their grid (the optimum may lie beyond it): {edges}. The \
         ascent is greedy: it finds a good design, not necessarily the best of the whole grid. \
         Every stage is a one-at-a-time sweep about the design reached so far: its velocity span \
         is the measured sensitivity of the speed to that parameter.{INTEGRATOR_NOTE}",
        ADMISSIBLE_HEIGHT_RMS * 1e3,
        ADMISSIBLE_PITCH_RMS,
        cache.len()
    );
    // the measured sensitivity of the speed, per concept: each stage's admissible span
    let sensitivity = |n: u32| -> String {
        let mine: Vec<&Stage> = stages.iter().filter(|s| s.concept.number() == n).collect();
        let all: Vec<f64> = mine.iter().flat_map(|s| s.admissible_speeds()).collect();
        let above = all.iter().filter(|&&v| v > ABOVE_2).count();
        let (_, hi) = all
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        let spans: Vec<String> = mine
            .iter()
            .map(|s| {
                let v = s.admissible_speeds();
                // the sweep's grid values are distinct: one admissible run per value
                if v.len() < 2 {
                    format!("{} fewer than two admissible values", s.param.name())
                } else {
                    let (lo, hi) = v
                        .iter()
                        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                            (a.min(x), b.max(x))
                        });
                    format!("{} {:.2} m/s", s.param.name(), hi - lo)
                }
            })
            .collect();
        format!(
            "velocity span of the admissible runs of each one-at-a-time sweep: {}; the fastest \
             admissible run of all sweeps reaches {hi:.2} m/s and {above} of {} admissible runs \
             exceed 2 m/s",
            spans.join(", "),
            all.len()
        )
    };
    let choice = "the gait parameters (chosen by our design rule) and our 0.2 m legs: the report \
                  gives neither";
    for r in best {
        let n = r.concept.number();
        let v = r.velocity().filter(|_| r.admissible());
        part.claims.push(
            Claim::statement(
                format!("{ID}.concept_{n}_above_2_m_s"),
                2,
                "§2.3.3, Figs. 2.19–2.20",
                format!(
                    "concept {n}: “stable running at velocities above 2 m/s was achieved using an \
                     open-loop tripod gait”, with the gait chosen by our design rule"
                ),
                Criterion::above(
                    format!(
                        "mean forward velocity (m/s) of concept {n}'s chosen design (no value if \
                         it is not admissible); holds if above the report's 2 m/s"
                    ),
                    v.unwrap_or(f64::NAN),
                    ABOVE_2,
                ),
            )
            .because(Cause::model_choice(choice, DOC_GAIT, sensitivity(n)))
            .note(format!(
                "concept {n}'s chosen design: {}",
                describe(&r.design)
            )),
        );
    }
    let v2 = best[1].velocity().filter(|_| best[1].admissible());
    part.claims.push(
        Claim::reproduce(
            format!("{ID}.concept_2_top_speed"),
            2,
            "§2.3.3, Fig. 2.20",
            "“The stronger biologically motivated concept achieved even higher speeds of up to 3 \
             m/s”: concept 2's speed at its chosen design",
            "3",
            v2.unwrap_or(f64::NAN),
            "m/s",
            printed_precision("3"),
        )
        .because(Cause::model_choice(choice, DOC_GAIT, sensitivity(2)))
        .note("Tolerance ±0.5 m/s: half a unit of the printed '3'."),
    );
    // both concepts at the same excitation: at each concept's chosen design
    // (the two designs once each: when the ascent chose the same design for both concepts,
    // it is one comparison, not two)
    let distinct: Vec<Design> = designs
        .iter()
        .enumerate()
        .filter(|(i, d)| !designs[..*i].contains(d))
        .map(|(_, &d)| d)
        .collect();
    let pairs: Vec<(Design, Run, Run)> = distinct
        .iter()
        .map(|&d| {
            (
                d,
                lookup(cache, LegConcept::Slip, d),
                lookup(cache, LegConcept::Insect, d),
            )
        })
        .collect();
    let show =
        |x: Option<f64>, unit: &str| x.map_or("fell".to_string(), |v| format!("{v:.3} {unit}"));
    let compare = |f: fn(&Metrics) -> f64, unit: &str| -> (usize, usize, String) {
        let (mut higher, mut both) = (0, 0);
        let mut listing = Vec::new();
        for (d, a, b) in &pairs {
            let (x, y) = (a.metrics.map(|m| f(&m)), b.metrics.map(|m| f(&m)));
            if let (Some(x), Some(y)) = (x, y) {
                both += 1;
                if y > x {
                    higher += 1;
                }
            }
            let whose: Vec<String> = designs
                .iter()
                .enumerate()
                .filter(|(_, e)| *e == d)
                .map(|(i, _)| format!("{}", i + 1))
                .collect();
            listing.push(format!(
                "design of concept {}: concept 1 {} / concept 2 {}",
                whose.join(" and "),
                show(x, unit),
                show(y, unit)
            ));
        }
        (higher, both, listing.join("; "))
    };
    let (faster, both, listing) = compare(|m| m.forward_velocity, "m/s");
    part.claims.push(
        Claim::statement(
            format!("{ID}.concept_2_faster_same_frequency"),
            2,
            "§2.3.3, Figs. 2.19–2.20",
            "concept 2 “achieved even higher speeds … at the same tripod excitation frequency \
             compared to the first concept”, at the chosen designs",
            Criterion::above(
                format!(
                    "fraction of the {} distinct chosen designs, run by both concepts, at which \
                     concept 2 is faster ({faster} of {both} where both stand); holds if more \
                     than half",
                    pairs.len()
                ),
                ratio(faster, both),
                TENDENCY,
            ),
        )
        .because(Cause::model_choice(choice, DOC_GAIT, sensitivity(2)))
        .note(listing),
    );
    let (more, both, listing) = compare(|m| m.energy_per_stance, "J");
    part.claims.push(
        Claim::statement(
            format!("{ID}.concept_2_more_energy_per_stance"),
            2,
            "§2.3.3, Figs. 2.21–2.22",
            "“The energy consumed at each tripod stance phase is higher for the second concept”, \
             at the chosen designs",
            Criterion::above(
                format!(
                    "fraction of the {} distinct chosen designs, run by both concepts, at which \
                     concept 2's positive actuator work per stance is higher ({more} of {both} \
                     where both stand); holds if more than half",
                    pairs.len()
                ),
                ratio(more, both),
                TENDENCY,
            ),
        )
        .because(Cause::model_choice(
            "our leg geometries, with the same damping c_leg = 5 N·s/m per damper (concept 2 \
             has more dampers): the report gives neither",
            DOC_LEGS,
            format!(
                "measured at the two chosen gaits; the leg damping was varied (c_leg × 0.5, × \
                 1.5) at the nominal gait, where the cause of \
                 ch2.hexapod_fig_2_19_2_22.concept_2_more_energy_per_stance gives its effect, not \
                 at the chosen gaits; {GEOMETRY_FIXED}; the comparison at concept 1's design is \
                 a near tie that the integrator decides (it held with DOPRI5 at rtol 1e-5, which \
                 also chose another concept-1 design: docs/models/hexapod.md#integrator-switch)"
            ),
        ))
        .note(listing),
    );
    let eps: Vec<f64> = cache
        .iter()
        .filter(|r| r.admissible())
        .filter_map(|r| r.metrics.map(|m| m.specific_resistance))
        .collect();
    let inside = eps.iter().filter(|e| (1.0..=4.0).contains(*e)).count();
    let (lo, hi) = eps
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &e| {
            (a.min(e), b.max(e))
        });
    part.claims.push(
        Claim::statement(
            format!("{ID}.specific_resistance_1_to_4"),
            2,
            "§2.3.3",
            "“For both concepts … the specific resistance was within a range of 1 to 4”, over \
             the admissible runs of the design study",
            Criterion::fraction(
                format!(
                    "fraction of the {} admissible runs of the study with 1 ≤ ε ≤ 4, ε = \
                     W⁺/(m g d) ({inside}); holds if all",
                    eps.len()
                ),
                inside,
                eps.len(),
                1.0,
            ),
        )
        .because(Cause::model_choice(
            "ε counts the positive mechanical work of the hip actuators; the report does not \
             say which energy enters ε, nor its gait",
            DOC_ENERGY,
            format!(
                "over the admissible runs ε ranges {lo:.2}–{hi:.2}: the designed gaits are \
                 cheaper than the nominal one, so ε depends on the gait as much as on the legs"
            ),
        ))
        .note(format!("ε over the admissible runs: {lo:.2}–{hi:.2}")),
    );
}

fn figure(part: &mut ChapterPart, stages: &[Stage], ctx: &Ctx) {
    let mut svgs = Vec::new();
    for param in Param::ORDER {
        let mut plot = Plot::new(
            &format!("velocity vs {}", param.name().replace('_', " ")),
            param.label(),
            "forward velocity (m/s)",
        );
        for s in stages.iter().filter(|s| s.param == param) {
            let n = s.concept.number();
            let pts = |admissible_only: bool| -> Vec<(f64, f64)> {
                s.runs
                    .iter()
                    .filter(|r| !admissible_only || r.admissible())
                    .filter_map(|r| Some((param.axis(param.get(&r.design)), r.velocity()?)))
                    .collect()
            };
            plot = plot
                .dashed(&format!("concept {n}, standing"), pts(false))
                .scatter(&format!("concept {n}, admissible"), pts(true));
        }
        svgs.push(plot.hline(2.0, "2 m/s").hline(3.0, "3 m/s").render());
    }
    part.figures.push(Figure::new(
        "fig_hexapod_design_study",
        None,
        format!(
            "Gait-parameter design study (greedy coordinate ascent, one panel per stage in search \
             order): forward velocity of every standing run of the sweep (dashed) and of the \
             admissible ones (dots: RMS height ≤ 10 mm, RMS pitch ≤ 0.1 rad); fallen runs are \
             missing. Horizontal lines: the report's 2 and 3 m/s.{}",
            if ctx.quick {
                " Quick mode: amplitude only."
            } else {
                ""
            }
        ),
        panel(&svgs, 3),
    ));
}

fn table(part: &mut ChapterPart, stages: &[Stage], design: &[Design; 2]) {
    let mut rows = Vec::new();
    for (si, s) in stages.iter().enumerate() {
        for r in &s.runs {
            let m = r.metrics;
            let g = |f: fn(&Metrics) -> f64| m.as_ref().map_or(f64::NAN, f);
            let d = r.design;
            let ci = usize::from(s.concept == LegConcept::Insect);
            rows.push(vec![
                f64::from(s.concept.number()),
                (si / 2) as f64,
                d.amplitude,
                d.lift_ratio,
                d.gain,
                d.frequency,
                d.stiffness,
                r.fell_at.unwrap_or(f64::NAN),
                g(|m| m.forward_velocity),
                g(|m| m.height_rms),
                g(|m| m.pitch_rms),
                g(|m| m.mean_pitch),
                g(|m| m.duty_factor),
                g(|m| m.specific_resistance),
                g(|m| m.energy_per_stance),
                if r.admissible() { 1.0 } else { 0.0 },
                if d == design[ci] { 1.0 } else { 0.0 },
            ]);
        }
    }
    part.tables.push(DataTable::new(
        "hexapod_design_study",
        &[
            "concept",
            "stage",
            "amplitude_rad",
            "lift_ratio",
            "servo_gain",
            "frequency_Hz",
            "k_leg_N_per_m",
            "fell_at_s",
            "velocity_m_s",
            "height_rms_m",
            "pitch_rms_rad",
            "mean_pitch_rad",
            "duty_factor",
            "specific_resistance",
            "energy_per_stance_J",
            "admissible",
            "chosen",
        ],
        rows,
    ));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn design_rule_picks_the_fastest_admissible_run_and_keeps_ties_in_grid_order() {
        // an inadmissible faster run is skipped; a fallen run has no velocity
        let c = [
            (true, Some(1.0)),
            (false, Some(3.0)),
            (true, None),
            (true, Some(1.5)),
        ];
        assert_eq!(best_index(&c), Some(3));
        // ties: the earlier grid value
        assert_eq!(best_index(&[(true, Some(2.0)), (true, Some(2.0))]), Some(0));
        // nothing admissible: no choice (the incumbent stays)
        assert_eq!(best_index(&[(false, Some(2.0)), (true, None)]), None);
    }

    #[test]
    fn every_parameter_sets_what_it_gets() {
        let d = Design::NOMINAL;
        for p in Param::ORDER {
            let v = 1.25 * p.get(&d);
            assert_eq!(p.get(&p.set(d, v)), v);
        }
    }

    #[test]
    fn claims_are_identical_on_one_and_two_threads() {
        let one = super::super::ch2_hexapod::quick_claims_on(study, 1);
        assert!(one.is_ok(), "{one:?}");
        assert_eq!(one, super::super::ch2_hexapod::quick_claims_on(study, 2));
    }
}
