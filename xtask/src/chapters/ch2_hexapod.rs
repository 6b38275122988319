//! Chapter 2.3: CPG-driven hexapods with compliant legs (hexapod-cpg).
//!
//! The report (§2.3.3) gives no numbers besides "above 2 m/s", "up to 3 m/s" and "specific
//! resistance within 1 to 4", and its Figures 2.19–2.22 are missing from the text: every other
//! statement is a qualitative claim tested on our stiffness × frequency grid. Our hexapod is
//! not the report's Simpack model (whose geometry and parameters are not given): the modelling
//! choices are in `docs/models/hexapod.md`.

use rayon::prelude::*;
use serde::Serialize;

use hexapod_cpg::{
    Cpg, CpgCommand, CpgParams, Gait, Hexapod, HexapodParams, HipMap, Integrator, LegConcept,
    Metrics, OscillatorModel, RunOptions, RunOutcome,
};
use phs_core::ode::SolverOptions;

use super::Experiment;
use crate::harness::plot::{Heatmap, Plot, panel};
use crate::harness::{
    Cause, ChapterPart, Claim, Criterion, Ctx, DataTable, Figure, HarnessError, Result, Snapshot,
    Tolerance,
};

/// The experiments of this module.
pub fn experiments() -> Vec<Experiment> {
    vec![
        Experiment {
            id: "ch2.hexapod_cpg_locking",
            chapter: 2,
            title: "§2.3.3: CPG networks lock to the tripod, tetrapod, ripple and wave patterns",
            run: cpg_locking,
        },
        Experiment {
            id: "ch2.hexapod_tripod",
            chapter: 2,
            title: "§2.3.3: open-loop tripod gait of the three leg concepts, energy ledger",
            run: tripod,
        },
        Experiment {
            id: "ch2.hexapod_fig_2_19_2_22",
            chapter: 2,
            title: "Figures 2.19–2.22: velocity and energy per stance vs stiffness and frequency",
            run: grid,
        },
    ]
}

/// Nominal tripod amplitude of the fore-aft hip angle (rad): `Hexapod::preset`'s.
pub(super) const AMPLITUDE: f64 = Hexapod::NOMINAL_AMPLITUDE_RAD;
/// Nominal leg stiffness (N/m) and CPG frequency (Hz) of the single tripod runs:
/// `Hexapod::preset`'s.
pub(super) const NOMINAL_K: f64 = 3000.0;
pub(super) const NOMINAL_F: f64 = Hexapod::NOMINAL_FREQUENCY_HZ;

/// The gait and leg parameters an experiment varies; everything else is the crate default
/// (`HexapodParams::new`, `CpgParams::default`, `HipMap::hexapod_default`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub(super) struct Design {
    /// CPG amplitude R of the fore-aft hip angle (rad).
    pub amplitude: f64,
    /// Lift ratio λ of the hip map (lift amplitude λR).
    pub lift_ratio: f64,
    /// Servo gain factor g: k_p = 20 g N·m/rad, k_d = 0.15 g N·m·s/rad.
    pub gain: f64,
    /// CPG frequency ν (Hz).
    pub frequency: f64,
    /// Leg stiffness k_leg (N/m).
    pub stiffness: f64,
}

impl Design {
    /// The nominal tripod: R = 0.35 rad, λ = 0.5, g = 1, ν = 5 Hz, k_leg = 3000 N/m.
    pub(super) const NOMINAL: Design = Design {
        amplitude: AMPLITUDE,
        lift_ratio: 0.5,
        gain: 1.0,
        frequency: NOMINAL_F,
        stiffness: NOMINAL_K,
    };

    /// The nominal design at stiffness `k` (N/m) and frequency `f` (Hz).
    pub(super) fn at(k: f64, f: f64) -> Self {
        Self {
            stiffness: k,
            frequency: f,
            ..Self::NOMINAL
        }
    }

    /// The hexapod of `concept` with this design (open-loop tripod, phase oscillators).
    pub(super) fn hexapod(&self, concept: LegConcept) -> hexapod_cpg::Result<Hexapod> {
        self.hexapod_with(concept, |_| {})
    }

    /// As [`Design::hexapod`], with a last `edit` of the parameters (a sensitivity check).
    pub(super) fn hexapod_with(
        &self,
        concept: LegConcept,
        edit: impl FnOnce(&mut HexapodParams),
    ) -> hexapod_cpg::Result<Hexapod> {
        let mut p = HexapodParams::new(concept);
        p.leg_stiffness = self.stiffness;
        p.servo.kp *= self.gain;
        p.servo.kd *= self.gain;
        edit(&mut p);
        let map = HipMap {
            lift_ratio: self.lift_ratio,
            ..HipMap::hexapod_default()
        };
        Hexapod::tripod(p, self.frequency, self.amplitude, map)
    }
}

fn hexapod(concept: LegConcept, k_leg: f64, freq: f64) -> hexapod_cpg::Result<Hexapod> {
    Design::at(k_leg, freq).hexapod(concept)
}

/// The step of the linearly implicit integrator (ROS2) of every hexapod run (s): the step at
/// which the forward velocity and the positive actuator work per stance of all three concepts
/// are within 1 % of a DOPRI5 run at rtol 1e-9 on the nominal tripod
/// (docs/models/hexapod.md#integrators).
pub(super) const STEP: f64 = 2.5e-4;

/// The sentence on the integrator that the notes of the hexapod experiments end with.
pub(super) const INTEGRATOR_NOTE: &str = " Integration: the linearly implicit ROS2 method at a \
     fixed 0.25 ms step (docs/models/hexapod.md#experiments-integrator), whose velocity and \
     energy per stance are within 1 % of a tight reference on the nominal 1.2 s runs; the claims \
     whose verdict differs from the DOPRI5 (rtol 1e-5) runs of earlier versions are listed with \
     both values in docs/models/hexapod.md#integrator-switch.";

/// The run options of the tripod runs and of the grid: 3 s with 1.5 s settling (quick mode:
/// 0.5 s with 0.25 s), the linearly implicit integrator at [`STEP`].
pub(super) fn run_options(ctx: &Ctx) -> RunOptions {
    RunOptions {
        duration: ctx.pick(0.5, 3.0),
        settle: ctx.pick(0.25, 1.5),
        sample_dt: 0.005,
        integrator: Integrator::LinearlyImplicit { step: STEP },
        ..RunOptions::default()
    }
}

/// `f` over `items` in parallel (rayon) with a progress bar; results in index order, so the
/// outcome does not depend on the thread count.
pub(super) fn par_runs<T: Sync, R: Send>(
    ctx: &Ctx,
    label: &str,
    items: &[T],
    f: impl Fn(&T) -> Result<R> + Sync,
) -> Result<Vec<R>> {
    let progress = ctx.progress(label, items.len() as u64);
    let out = items
        .par_iter()
        .map(|x| {
            let r = f(x);
            progress.inc();
            r
        })
        .collect::<Result<Vec<_>>>();
    progress.finish();
    out
}

/// The claims of experiment `run` in quick mode on a rayon pool of `threads` threads (for the
/// determinism tests of the hexapod experiments).
#[cfg(test)]
pub(super) fn quick_claims_on(
    run: fn(&Ctx) -> Result<ChapterPart>,
    threads: usize,
) -> std::result::Result<Vec<Claim>, String> {
    let ctx = Ctx::for_tests();
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| e.to_string())?
        .install(|| run(&ctx).map(|p| p.claims).map_err(|e| e.to_string()))
}

fn cpg_locking(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch2.hexapod_cpg_locking";
    let err = |e: hexapod_cpg::Error| HarnessError::experiment(id, e);
    let seeds = ctx.pick(2u64, 10);
    let opts = SolverOptions::new(1e-9, 1e-11).map_err(|e| HarnessError::experiment(id, e))?;
    /// Threshold (rad) of the convergence time: 1 mrad.
    const LOCK: f64 = 1e-3;
    /// Bound (ours) on the worst locking time: 10 s is 50 gait cycles at 5 Hz; a network that
    /// needs longer would not set the gait within a run.
    const LOCK_BOUND: f64 = 10.0;
    let mut part = ChapterPart::new();
    part.note = format!(
        "Checks of the network we drive the hexapods with, not numbers of the report (its CPGs \
         were Simulink blocks, §2.3.3, whose equations and phase relations are not printed). \
         Convergence time = last downward crossing of the locking residual (largest phase error \
         against the gait's pattern) below 1 mrad, located by DOPRI5 event detection; all-to-all \
         coupling w = 5, ν = {NOMINAL_F} Hz, R = {AMPLITUDE} rad."
    );
    let mut rows = Vec::new();
    let mut plot = Plot::new(
        "CPG locking from random phases (phase oscillators, seed 0)",
        "t (s)",
        "log10 max locking error (rad)",
    );
    #[derive(Serialize)]
    struct Row {
        model: &'static str,
        gait: &'static str,
        worst_time_s: f64,
        mean_time_s: f64,
    }
    let mut snap = Vec::new();
    for (model, mname) in [
        (OscillatorModel::Phase, "phase"),
        (OscillatorModel::Hopf, "hopf"),
    ] {
        for (gait, gname) in [
            (Gait::Tripod, "tripod"),
            (Gait::Tetrapod, "tetrapod"),
            (Gait::Ripple, "ripple"),
            (Gait::Wave, "wave"),
        ] {
            let cmd = CpgCommand::new(NOMINAL_F, AMPLITUDE, gait).map_err(err)?;
            let cpg = Cpg::new(model, CpgParams::default(), cmd).map_err(err)?;
            let mut times = Vec::new();
            for seed in 0..seeds {
                let x0 = cpg.random_initial_state(seed);
                let t = cpg.convergence_time(&x0, 20.0, LOCK, &opts).map_err(err)?;
                times.push(t.unwrap_or(f64::INFINITY));
                rows.push(vec![
                    if model == OscillatorModel::Phase {
                        0.0
                    } else {
                        1.0
                    },
                    gait.duty_factor(),
                    seed as f64,
                    t.unwrap_or(f64::NAN),
                ]);
                if seed == 0 && model == OscillatorModel::Phase {
                    let ts: Vec<f64> = (0..=200).map(|k| 0.02 * f64::from(k)).collect();
                    let xs = cpg.simulate(&x0, 0.0, 4.0, &[], &ts, &opts).map_err(err)?;
                    let pts = ts
                        .iter()
                        .zip(&xs)
                        .map(|(t, x)| (*t, cpg.locking_error(x).max(1e-12).log10()))
                        .collect();
                    plot = plot.line(gname, pts);
                }
            }
            let worst = times.iter().copied().fold(0.0, f64::max);
            let mean = times.iter().sum::<f64>() / times.len() as f64;
            part.claims.push(
                Claim::check_bound(
                    format!("ch2.hexapod_cpg_locking.{mname}_{gname}_time"),
                    2,
                    format!(
                        "the {mname}-oscillator CPG locks to the {gname} pattern (error < 1 mrad) \
                         from {seeds} random seeded phases within 10 s (worst time)"
                    ),
                    worst,
                    LOCK_BOUND,
                    "s",
                )
                .because(Cause::model_choice(
                    "our CPG: all-to-all coupled phase or Hopf oscillators with coupling w = 5 \
                     (the report's Simulink CPG is not described)",
                    "docs/models/hexapod.md#actuation-and-cpg",
                    format!("mean locking time {mean:.2} s; the coupling was not varied"),
                ))
                .note(format!("mean time {mean:.2} s")),
            );
            snap.push(Row {
                model: mname,
                gait: gname,
                worst_time_s: worst,
                mean_time_s: mean,
            });
        }
    }
    part.figures.push(Figure::new(
        "fig_hexapod_cpg_locking",
        None,
        "Locking error of the phase-oscillator CPG from random initial phases (seed 0), for the \
         four gait presets: exponential convergence to the phase-locked pattern.",
        plot.hline(-3.0, "1 mrad").render(),
    ));
    part.tables.push(DataTable::new(
        "hexapod_cpg_locking",
        &["model_hopf", "duty_factor", "seed", "convergence_time_s"],
        rows,
    ));
    part.snapshots
        .push(Snapshot::new("ch2_hexapod_cpg_locking", &snap, 3));
    Ok(part)
}

/// Outcome of one simulated cell, flattened for tables and claims.
#[derive(Clone, Copy, Debug)]
struct Cell {
    concept: LegConcept,
    k: f64,
    f: f64,
    metrics: Option<Metrics>,
    fell_at: Option<f64>,
    /// |ledger residual| (with the numerical-dissipation line) / throughput.
    ledger_residual_rel: f64,
    /// The numerical-dissipation line / throughput (signed: negative if the scheme added
    /// energy).
    numerical_share: f64,
}

fn simulate(id: &str, concept: LegConcept, k: f64, f: f64, opts: &RunOptions) -> Result<Cell> {
    let err = |e: hexapod_cpg::Error| HarnessError::experiment(id, e);
    let hex = hexapod(concept, k, f).map_err(err)?;
    let r = hex.run(opts).map_err(err)?;
    let (a, b) = (&r.ledger_initial, &r.ledger_end);
    let throughput = b.throughput(a).max(1e-12);
    Ok(Cell {
        concept,
        k,
        f,
        metrics: r.metrics,
        fell_at: match r.outcome {
            RunOutcome::Completed => None,
            RunOutcome::Fell { t, .. } => Some(t),
        },
        ledger_residual_rel: b.residual(a).abs() / throughput,
        numerical_share: (b.numerical_dissipation - a.numerical_dissipation) / throughput,
    })
}

fn tripod(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch2.hexapod_tripod";
    let opts = run_options(ctx);
    let cells: Vec<Cell> = LegConcept::ALL
        .par_iter()
        .map(|&c| simulate(id, c, NOMINAL_K, NOMINAL_F, &opts))
        .collect::<Result<Vec<_>>>()?;
    let mut part = ChapterPart::new();
    part.note = format!(
        "The nominal open-loop tripod (k_leg = {NOMINAL_K} N/m, ν = {NOMINAL_F} Hz, R = \
         {AMPLITUDE} rad) of the three leg concepts; checks of our multibody model, which the \
         report (no ledger, no equations) does not give. The runs use the linearly implicit \
         integrator (ROS2, fixed step {step_ms} ms; docs/models/hexapod.md#integrators), whose own \
         energy error is booked step by step as the ledger line D_numerical. Ledger residual = \
         |ΔE_stored − W_act + D + D_numerical| relative to the energy throughput of the run \
         (|W_act⁺| + |W_act⁻| + D + |D_numerical|). The report's reason for dropping concept \
         3 is judged over stiffness × frequency by ch2.hexapod_concept_3_internal.{INTEGRATOR_NOTE}",
        step_ms = STEP * 1e3
    );
    #[derive(Serialize)]
    struct Row {
        concept: u32,
        fell_at_s: Option<f64>,
        velocity_m_s: Option<f64>,
        specific_resistance: Option<f64>,
        energy_per_stance_j: Option<f64>,
        height_rms_m: Option<f64>,
        pitch_rms_rad: Option<f64>,
        internal_motion_rms: Option<f64>,
        numerical_dissipation_share: f64,
    }
    let mut snap = Vec::new();
    /// Ledger closure bound: with the numerical-dissipation line booked per step the ledger
    /// closes to round-off (~1e-15 of the throughput); 1e-6 is the closure the library states
    /// and tests.
    const LEDGER_BOUND: f64 = 1e-6;
    /// Bound (ours) on the energy the integrator removes or adds, relative to the throughput:
    /// at the chosen step it must be a small correction to the physical lines (1 %, the bound
    /// of the library's test of the line).
    const NUMERICAL_BOUND: f64 = 0.01;
    for c in &cells {
        let n = c.concept.number();
        part.claims.push(
            Claim::check_bound(
                format!("ch2.hexapod_tripod.concept_{n}_ledger_residual"),
                2,
                format!(
                    "concept {n}: the energy ledger (actuator work ±, joint and contact springs, \
                 dampers, contact dissipation, kinetic and potential energy, numerical \
                 dissipation) closes to 1e-6 of the throughput"
                ),
                c.ledger_residual_rel,
                LEDGER_BOUND,
                "",
            )
            .because(Cause::unexplained(
                "the numerical-dissipation line is booked per step from the stored energies, so \
                 the ledger closes by construction; a larger residual means an energy term \
                 missing from the ledger or a solver failure, not yet located",
            )),
        );
        part.claims.push(
            Claim::check_bound(
                format!("ch2.hexapod_tripod.concept_{n}_numerical_dissipation"),
                2,
                format!(
                    "concept {n}: the energy the integrator removes (the ledger's numerical \
                     dissipation line) is below 1 % of the throughput"
                ),
                c.numerical_share.abs(),
                NUMERICAL_BOUND,
                "",
            )
            .because(Cause::unexplained(
                "the line shrinks with the step (library test: at least 2× from 0.5 to 0.25 ms); \
                 a larger share at this step was not investigated",
            ))
            .note(format!(
                "D_numerical = {:.3} % of the throughput ({}: the scheme {} energy)",
                c.numerical_share * 100.0,
                if c.fell_at.is_some() {
                    "until the fall"
                } else {
                    "whole run"
                },
                if c.numerical_share >= 0.0 {
                    "removes"
                } else {
                    "adds"
                }
            )),
        );
        let m = c.metrics;
        snap.push(Row {
            concept: n,
            fell_at_s: c.fell_at,
            velocity_m_s: m.map(|m| m.forward_velocity),
            specific_resistance: m.map(|m| m.specific_resistance),
            energy_per_stance_j: m.map(|m| m.energy_per_stance),
            height_rms_m: m.map(|m| m.height_rms),
            pitch_rms_rad: m.map(|m| m.pitch_rms),
            internal_motion_rms: m.map(|m| m.internal_motion_rms),
            numerical_dissipation_share: c.numerical_share,
        });
    }
    // Sensitivity to the friction regularisation (docs/models/hexapod.md): halve v_s, for
    // concepts 1 and 2 at the nominal cell (a concept that falls in both versions gives no
    // velocity; one whose fall outcome changes counts as an infinite change)
    let err = |e: hexapod_cpg::Error| HarnessError::experiment(id, e);
    let halved: Vec<Option<f64>> = [LegConcept::Slip, LegConcept::Insect]
        .par_iter()
        .map(|&c| {
            let hex = Design::NOMINAL
                .hexapod_with(c, |p| p.contact.slip_velocity *= 0.5)
                .map_err(err)?;
            Ok(hex
                .run(&opts)
                .map_err(err)?
                .metrics
                .map(|m| m.forward_velocity))
        })
        .collect::<Result<Vec<_>>>()?;
    let mut rel = f64::NAN;
    let mut pairs = Vec::new();
    for (c, v_half) in cells.iter().zip(&halved) {
        let v_nom = c.metrics.map(|m| m.forward_velocity);
        let r = match (v_nom, *v_half) {
            (Some(a), Some(b)) => (b - a).abs() / a.abs().max(1e-3),
            (None, None) => f64::NAN,
            _ => f64::INFINITY,
        };
        if !r.is_nan() {
            rel = if rel.is_nan() { r } else { rel.max(r) };
        }
        let show = |v: Option<f64>| v.map_or("fell".to_string(), |v| format!("{v:.3} m/s"));
        pairs.push(format!(
            "concept {}: {} → {}",
            c.concept.number(),
            show(v_nom),
            show(*v_half)
        ));
    }
    /// Bound (ours): a modelling detail the report leaves open should move the speed by < 20 %.
    const SENSITIVITY_BOUND: f64 = 0.2;
    part.claims.push(
        Claim::check_bound(
            "ch2.hexapod_tripod.sensitivity_slip_velocity",
            2,
            "the forward velocity of concepts 1 and 2 changes by less than 20 % when the friction \
             regularisation velocity v_s is halved (0.05 → 0.025 m/s)",
            rel,
            SENSITIVITY_BOUND,
            "",
        )
        .because(Cause::model_choice(
            "Coulomb friction regularised below the slip velocity v_s = 0.05 m/s",
            "docs/models/hexapod.md#contact-unilateral-springdamper-and-regularised-coulomb-friction",
            format!("halving v_s: {}", pairs.join("; ")),
        ))
        .note(format!(
            "ours = the largest relative change of the velocity over the concepts that stand in \
             both versions (a changed fall outcome counts as infinite; none standing: no value): \
             {}. The regularised Coulomb law replaces stick–slip \
             (docs/models/hexapod.md#contact-unilateral-springdamper-and-regularised-coulomb-friction).",
            pairs.join("; ")
        )),
    );
    part.snapshots
        .push(Snapshot::new("ch2_hexapod_tripod", &snap, 3));
    Ok(part)
}

fn grid(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch2.hexapod_fig_2_19_2_22";
    let opts = run_options(ctx);
    let ks: Vec<f64> = ctx.pick(
        vec![1000.0, 10000.0],
        vec![300.0, 1000.0, 3000.0, 10000.0, 30000.0],
    );
    let fs: Vec<f64> = ctx.pick(vec![5.0], vec![2.0, 4.0, 6.0, 8.0, 10.0]);
    let concepts = [LegConcept::Slip, LegConcept::Insect];
    let mut specs: Vec<(LegConcept, f64, f64)> = Vec::new();
    for &c in &concepts {
        for &k in &ks {
            for &f in &fs {
                specs.push((c, k, f));
            }
        }
    }
    let cells: Vec<Cell> = par_runs(ctx, "hexapod grid", &specs, |&(c, k, f)| {
        simulate(id, c, k, f, &opts)
    })?;
    let at = |c: LegConcept, ik: usize, jf: usize| {
        let ci = concepts.iter().position(|&x| x == c).unwrap_or(0);
        &cells[(ci * ks.len() + ik) * fs.len() + jf]
    };
    let metric = |c: LegConcept, f: &dyn Fn(&Metrics) -> f64| -> Vec<Vec<f64>> {
        (0..ks.len())
            .map(|ik| {
                (0..fs.len())
                    .map(|jf| at(c, ik, jf).metrics.map_or(f64::NAN, |m| f(&m)))
                    .collect()
            })
            .collect()
    };
    let logk: Vec<f64> = ks.iter().map(|k| k.log10()).collect();
    let mut part = ChapterPart::new();
    let fig_num = |c: LegConcept, energy: bool| match (c, energy) {
        (LegConcept::Slip, false) => "2.19",
        (LegConcept::Insect, false) => "2.20",
        (LegConcept::Slip, true) => "2.21",
        _ => "2.22",
    };
    for &c in &concepts {
        let n = c.number();
        let v = metric(c, &|m| m.forward_velocity);
        let e = metric(c, &|m| m.energy_per_stance);
        let hm = |title: &str, z: Vec<Vec<f64>>, zl: &str| {
            Heatmap::new(
                title,
                "CPG frequency ν (Hz)",
                "log10 leg stiffness k_leg (N/m)",
                fs.clone(),
                logk.clone(),
                z,
            )
            .z_label(zl)
            .render()
        };
        part.figures.push(Figure::new(
            format!(
                "fig_{}_velocity_concept_{n}",
                fig_num(c, false).replace('.', "_")
            ),
            Some(fig_num(c, false)),
            format!(
                "Forward velocity of concept {n} (open-loop tripod, R = {AMPLITUDE} rad) over leg \
                 stiffness and CPG frequency; grey cells: the hexapod fell or flipped. The \
                 report's figure is missing from the text; its axes are assumed to be stiffness \
                 and velocity/frequency."
            ),
            hm(
                &format!("Concept {n}: forward velocity"),
                v.clone(),
                "v (m/s)",
            ),
        ));
        part.figures.push(Figure::new(
            format!(
                "fig_{}_energy_concept_{n}",
                fig_num(c, true).replace('.', "_")
            ),
            Some(fig_num(c, true)),
            format!(
                "Energy consumption of concept {n}: positive actuator work per tripod stance \
                 phase (J) over leg stiffness and CPG frequency; grey: fell."
            ),
            hm(
                &format!("Concept {n}: energy per stance"),
                e,
                "W⁺ per stance (J)",
            ),
        ));
        let eps = metric(c, &|m| m.specific_resistance);
        let rec = metric(c, &|m| m.recovered_per_stance);
        let smooth = metric(c, &|m| {
            if m.smooth && m.mean_pitch > 0.0 {
                1.0
            } else {
                0.0
            }
        });
        part.figures.push(Figure::new(
            format!("fig_hexapod_maps_concept_{n}"),
            None,
            format!(
                "Concept {n}: specific resistance ε = W⁺/(m g d), energy returned by the leg \
                 springs per stance, and smooth running with the nose up (1 = RMS height < 4 mm, \
                 RMS pitch < 0.03 rad, mean pitch > 0)."
            ),
            panel(
                &[
                    hm("specific resistance", eps, "ε"),
                    hm("recovered per stance", rec, "J"),
                    Heatmap::new(
                        "smooth, nose up",
                        "CPG frequency ν (Hz)",
                        "log10 k_leg (N/m)",
                        fs.clone(),
                        logk.clone(),
                        smooth,
                    )
                    .categories(&[
                        (0.0, "shaky", "#d9d9d9"),
                        (1.0, "smooth, nose up", "#21918c"),
                    ])
                    .render(),
                ],
                3,
            ),
        ));
        let mut rows = Vec::new();
        for (ik, &k) in ks.iter().enumerate() {
            for (jf, &f) in fs.iter().enumerate() {
                let cell = at(c, ik, jf);
                let m = cell.metrics;
                let g = |f: fn(&Metrics) -> f64| m.as_ref().map_or(f64::NAN, f);
                rows.push(vec![
                    k,
                    f,
                    cell.fell_at.unwrap_or(f64::NAN),
                    g(|m| m.forward_velocity),
                    g(|m| m.specific_resistance),
                    g(|m| m.specific_resistance_electrical),
                    g(|m| m.energy_per_stance),
                    g(|m| m.dissipated_per_stance),
                    g(|m| m.recovered_per_stance),
                    g(|m| m.duty_factor),
                    g(|m| m.mean_pitch),
                    g(|m| m.height_rms),
                    g(|m| m.pitch_rms),
                    g(|m| if m.smooth { 1.0 } else { 0.0 }),
                ]);
            }
        }
        part.tables.push(DataTable::new(
            format!("hexapod_grid_concept_{n}"),
            &[
                "k_leg_N_per_m",
                "frequency_Hz",
                "fell_at_s",
                "velocity_m_s",
                "specific_resistance",
                "specific_resistance_el",
                "energy_per_stance_J",
                "dissipated_per_stance_J",
                "recovered_per_stance_J",
                "duty_factor",
                "mean_pitch_rad",
                "height_rms_m",
                "pitch_rms_rad",
                "smooth",
            ],
            rows,
        ));
    }
    // damping sensitivity: both concepts at the softest and stiffest grid stiffness that are
    // not the extremes, at one frequency (4 Hz; quick mode: the only one)
    let jf = fs.iter().position(|&f| f == 4.0).unwrap_or(0);
    let f_sens = fs[jf];
    let sens_ks: Vec<f64> = if ks.len() > 2 {
        vec![ks[1], ks[ks.len() - 2]]
    } else {
        ks.clone()
    };
    let sens_specs: Vec<(LegConcept, Design)> = concepts
        .iter()
        .flat_map(|&c| sens_ks.iter().map(move |&k| (c, Design::at(k, f_sens))))
        .collect();
    let varied = damping_runs(ctx, id, &sens_specs, &opts)?;
    let sens = DampingSensitivity {
        frequency: fs[jf],
        cells: sens_specs
            .iter()
            .zip(&varied)
            .map(|(&(c, d), v)| {
                let ik = ks.iter().position(|&k| k == d.stiffness).unwrap_or(0);
                (c, d.stiffness, [v[0], at(c, ik, jf).metrics, v[1]])
            })
            .collect(),
    };
    claims(&mut part, &ks, &fs, &at, &sens);
    #[derive(Serialize)]
    struct SnapCell {
        concept: u32,
        k: f64,
        f: f64,
        fell_at: Option<f64>,
        v: Option<f64>,
        eps: Option<f64>,
        e_stance: Option<f64>,
    }
    let snap: Vec<SnapCell> = cells
        .iter()
        .map(|c| SnapCell {
            concept: c.concept.number(),
            k: c.k,
            f: c.f,
            fell_at: c.fell_at,
            v: c.metrics.map(|m| m.forward_velocity),
            eps: c.metrics.map(|m| m.specific_resistance),
            e_stance: c.metrics.map(|m| m.energy_per_stance),
        })
        .collect();
    part.snapshots
        .push(Snapshot::new("ch2_hexapod_fig_2_19_2_22_grid", &snap, 3));
    Ok(part)
}

/// The models page's sections the causes of §2.3 cite.
pub(super) const DOC_GAIT: &str = "docs/models/hexapod.md#gait";
pub(super) const DOC_LEGS: &str = "docs/models/hexapod.md#legs";
pub(super) const DOC_ENERGY: &str = "docs/models/hexapod.md#energy";
const DOC_SMOOTH: &str = "docs/models/hexapod.md#smooth";

/// Threshold of a statement the report makes of a whole map without a quantifier ("is higher
/// for the second concept", "more efficient at higher stiffness"): it holds if it is true in
/// more than half of the compared cases (a tendency read off two figures). Statements with
/// "all", "each" or "within" need every case (threshold 1). Fixed before the runs
/// (docs/models/hexapod.md#judging).
pub(super) const TENDENCY: f64 = 0.5;

/// The report's "above 2 m/s" (§2.3.3): a lower bound, no tolerance.
pub(super) const ABOVE_2: f64 = 2.0;

/// `printed`'s half-unit tolerance (the report's printed precision).
pub(super) fn printed_precision(printed: &str) -> Tolerance {
    Tolerance::half_unit(printed).unwrap_or(Tolerance::Abs(0.0))
}

/// Least-squares slope of y on x; `None` for fewer than two distinct x.
pub(super) fn slope(pts: &[(f64, f64)]) -> Option<f64> {
    let n = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    (pts.len() >= 2 && sxx > 1e-12).then(|| sxy / sxx)
}

/// `(lo, hi)` of `v` (`(inf, -inf)` when empty).
fn span(v: impl IntoIterator<Item = f64>) -> (f64, f64) {
    v.into_iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        })
}

/// The claims of §2.3.3 on the grid.
fn claims<'a>(
    part: &mut ChapterPart,
    ks: &[f64],
    fs: &[f64],
    at: &dyn Fn(LegConcept, usize, usize) -> &'a Cell,
    sens: &DampingSensitivity,
) {
    let c1 = LegConcept::Slip;
    let c2 = LegConcept::Insect;
    let stand = |c: LegConcept, ik: usize, jf: usize| at(c, ik, jf).metrics;
    let cells = || (0..ks.len()).flat_map(|ik| (0..fs.len()).map(move |jf| (ik, jf)));
    let standing = |c: LegConcept| -> Vec<(usize, usize, Metrics)> {
        cells()
            .filter_map(|(ik, jf)| stand(c, ik, jf).map(|m| (ik, jf, m)))
            .collect()
    };
    part.note = format!(
        "Grid: k_leg ∈ {{{}}} N/m × ν ∈ {{{}}} Hz, open-loop tripod, R = {AMPLITUDE} rad, lift \
         ratio 0.5, fixed low damping (c_leg = 5 N·s/m per damper); velocity = mean over the \
         measurement window of a run that did not fall (standing run). Figures 2.19–2.22 are \
         missing from the report's text, so every claim is a statement of §2.3.3 judged over the \
         whole grid it covers, with the threshold fixed before the run (docs/models/hexapod.md#judging). \
         Our robot is our own model of the report's, whose geometry and gait parameters are not \
         given (docs/models/hexapod.md).{INTEGRATOR_NOTE}",
        ks.iter()
            .map(|k| format!("{k}"))
            .collect::<Vec<_>>()
            .join(", "),
        fs.iter()
            .map(|f| format!("{f}"))
            .collect::<Vec<_>>()
            .join(", "),
    );
    // speeds: the top speed and how much stiffness and frequency move it
    let top = |c: LegConcept| {
        standing(c)
            .into_iter()
            .fold(None::<(usize, usize, f64)>, |b, (ik, jf, m)| match b {
                Some(b) if b.2 >= m.forward_velocity => Some(b),
                _ => Some((ik, jf, m.forward_velocity)),
            })
    };
    let speed_sensitivity = |c: LegConcept| -> String {
        let Some((ik, jf, v)) = top(c) else {
            return "no standing run in the grid".to_string();
        };
        let (lo, hi) = span(standing(c).iter().map(|x| x.2.forward_velocity));
        let (klo, khi) =
            span((0..ks.len()).filter_map(|i| stand(c, i, jf).map(|m| m.forward_velocity)));
        let (flo, fhi) =
            span((0..fs.len()).filter_map(|j| stand(c, ik, j).map(|m| m.forward_velocity)));
        format!(
            "over the {} standing runs of the grid the speed ranges {lo:.2}–{hi:.2} m/s; at the \
             top speed's frequency ({} Hz) the stiffness moves it by {:.2} m/s, at its stiffness \
             ({} N/m) the frequency by {:.2} m/s; the top speed {v:.2} m/s is {} 2 m/s. The gait \
             parameters are varied by ch2.hexapod_design_study",
            standing(c).len(),
            fs[jf],
            khi - klo,
            ks[ik],
            fhi - flo,
            if v > ABOVE_2 { "above" } else { "below" }
        )
    };
    let gait_choice = "one nominal gait (R = 0.35 rad, lift ratio 0.5, k_p = 20 N·m/rad) and \
                       our 0.2 m legs: the report gives neither its gait parameters nor its leg \
                       geometry";
    for (c, n, fig) in [(c1, 1, "Fig. 2.19"), (c2, 2, "Fig. 2.20")] {
        let t = top(c);
        let v = t.map_or(f64::NAN, |t| t.2);
        part.claims.push(
            Claim::statement(
                format!("ch2.hexapod_fig_2_19_2_22.concept_{n}_above_2_m_s"),
                2,
                format!("§2.3.3, {fig}"),
                format!(
                    "concept {n}: “stable running at velocities above 2 m/s was achieved using an \
                     open-loop tripod gait”"
                ),
                Criterion::above(
                    format!(
                        "highest mean forward velocity (m/s) of a standing run of concept {n} \
                         over the grid; holds if above the report's 2 m/s"
                    ),
                    v,
                    ABOVE_2,
                ),
            )
            .because(Cause::model_choice(
                gait_choice,
                DOC_GAIT,
                speed_sensitivity(c),
            ))
            .note(match t {
                Some((ik, jf, _)) => format!(
                    "top speed {v:.3} m/s at k_leg = {} N/m, ν = {} Hz",
                    ks[ik], fs[jf]
                ),
                None => "no standing run".to_string(),
            }),
        );
    }
    let v2 = top(c2).map_or(f64::NAN, |t| t.2);
    part.claims.push(
        Claim::reproduce(
            "ch2.hexapod_fig_2_19_2_22.concept_2_top_speed",
            2,
            "§2.3.3, Fig. 2.20",
            "“The stronger biologically motivated concept achieved even higher speeds of up to 3 \
             m/s”: concept 2's top speed over the grid",
            "3",
            v2,
            "m/s",
            printed_precision("3"),
        )
        .because(Cause::model_choice(
            gait_choice,
            DOC_GAIT,
            speed_sensitivity(c2),
        ))
        .note("Tolerance ±0.5 m/s: half a unit of the printed '3'."),
    );
    // same excitation frequency: at each frequency where both stand, the faster concept
    let best_at = |c: LegConcept, jf: usize| {
        (0..ks.len())
            .filter_map(|ik| stand(c, ik, jf).map(|m| m.forward_velocity))
            .fold(None::<f64>, |a, v| Some(a.map_or(v, |a| a.max(v))))
    };
    let mut listing = Vec::new();
    let (mut faster, mut both) = (0, 0);
    for (jf, f) in fs.iter().enumerate() {
        if let (Some(a), Some(b)) = (best_at(c1, jf), best_at(c2, jf)) {
            both += 1;
            if b > a {
                faster += 1;
            }
            listing.push(format!("{f} Hz: {a:.2} / {b:.2}"));
        }
    }
    part.claims.push(
        Claim::statement(
            "ch2.hexapod_fig_2_19_2_22.concept_2_faster_same_frequency",
            2,
            "§2.3.3, Figs. 2.19–2.20",
            "concept 2 “achieved even higher speeds … at the same tripod excitation frequency \
             compared to the first concept”",
            Criterion::above(
                format!(
                    "fraction of the grid frequencies with a standing run of both concepts at \
                     which concept 2's top speed (best over stiffness) exceeds concept 1's \
                     ({faster} of {both}); holds if more than half"
                ),
                ratio(faster, both),
                TENDENCY,
            ),
        )
        .because(Cause::model_choice(
            gait_choice,
            DOC_GAIT,
            "only the grid's frequencies and stiffnesses were varied for this comparison; \
             ch2.hexapod_design_study compares the concepts at designed gaits",
        ))
        .note(format!(
            "top speeds concept 1 / 2 (m/s): {}",
            if listing.is_empty() {
                "none".to_string()
            } else {
                listing.join("; ")
            }
        )),
    );
    // energy per stance and dissipation per stance: concept 2 vs concept 1, cell by cell
    let both_cells: Vec<(usize, usize, Metrics, Metrics)> = cells()
        .filter_map(|(ik, jf)| Some((ik, jf, stand(c1, ik, jf)?, stand(c2, ik, jf)?)))
        .collect();
    let per_freq = |pred: &dyn Fn(&Metrics, &Metrics) -> bool| -> String {
        fs.iter()
            .enumerate()
            .filter_map(|(jf, f)| {
                let row: Vec<_> = both_cells.iter().filter(|x| x.1 == jf).collect();
                (!row.is_empty()).then(|| {
                    format!(
                        "{f} Hz: {} of {}",
                        row.iter().filter(|x| pred(&x.2, &x.3)).count(),
                        row.len()
                    )
                })
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mean = |v: Vec<f64>| v.iter().sum::<f64>() / v.len().max(1) as f64;
    let more_e = |a: &Metrics, b: &Metrics| b.energy_per_stance > a.energy_per_stance;
    let more_d = |a: &Metrics, b: &Metrics| b.dissipated_per_stance > a.dissipated_per_stance;
    let n_e = both_cells.iter().filter(|x| more_e(&x.2, &x.3)).count();
    let n_d = both_cells.iter().filter(|x| more_d(&x.2, &x.3)).count();
    let (e1, e2) = (
        mean(both_cells.iter().map(|x| x.2.energy_per_stance).collect()),
        mean(both_cells.iter().map(|x| x.3.energy_per_stance).collect()),
    );
    let (d1, d2) = (
        mean(
            both_cells
                .iter()
                .map(|x| x.2.dissipated_per_stance)
                .collect(),
        ),
        mean(
            both_cells
                .iter()
                .map(|x| x.3.dissipated_per_stance)
                .collect(),
        ),
    );
    let damping_choice = "our leg geometries, with the same damping c_leg = 5 N·s/m per damper \
                          (concept 2 has more dampers): the report gives neither";
    part.claims.push(
        Claim::statement(
            "ch2.hexapod_fig_2_19_2_22.concept_2_more_energy_per_stance",
            2,
            "§2.3.3, Figs. 2.21–2.22",
            "“The energy consumed at each tripod stance phase is higher for the second concept”",
            Criterion::above(
                format!(
                    "fraction of the {} cells where both concepts stand in which concept 2's \
                     positive actuator work per stance exceeds concept 1's ({n_e}); holds if \
                     more than half",
                    both_cells.len()
                ),
                ratio(n_e, both_cells.len()),
                TENDENCY,
            ),
        )
        .because(Cause::model_choice(
            damping_choice,
            DOC_LEGS,
            format!(
                "per frequency (cells with concept 2 higher): {}; {}; {GEOMETRY_FIXED}",
                per_freq(&more_e),
                sens.text(
                    "W⁺ per stance",
                    |m| m.energy_per_stance,
                    "J",
                    &format!(
                        "concept 2 higher at {} of the stiffnesses",
                        sens.concept_2_higher(|m| m.energy_per_stance)
                    )
                )
            ),
        ))
        .note(format!(
            "mean W⁺ per stance over these cells: concept 1 {e1:.3} J, concept 2 {e2:.3} J"
        )),
    );
    part.claims.push(
        Claim::statement(
            "ch2.hexapod_fig_2_19_2_22.concept_2_more_dissipation_per_stance",
            2,
            "§2.3.3, Figs. 2.21–2.22",
            "the higher energy per stance of concept 2 “is attributed to its higher number of \
             joints and thus higher number of damping elements”: concept 2 dissipates more per \
             stance",
            Criterion::above(
                format!(
                    "fraction of the {} cells where both concepts stand in which concept 2's \
                     dissipation per stance (dampers and contacts) exceeds concept 1's ({n_d}); \
                     holds if more than half",
                    both_cells.len()
                ),
                ratio(n_d, both_cells.len()),
                TENDENCY,
            ),
        )
        .because(Cause::model_choice(
            damping_choice,
            DOC_LEGS,
            format!(
                "per frequency (cells with concept 2 higher): {}; {}; {GEOMETRY_FIXED}",
                per_freq(&more_d),
                sens.text(
                    "dissipation per stance",
                    |m| m.dissipated_per_stance,
                    "J",
                    &format!(
                        "concept 2 higher at {} of the stiffnesses",
                        sens.concept_2_higher(|m| m.dissipated_per_stance)
                    )
                )
            ),
        ))
        .note(format!(
            "mean dissipation per stance over these cells: concept 1 {d1:.3} J, concept 2 \
             {d2:.3} J"
        )),
    );
    // higher stiffness: lower ε and lower dissipation, over every pair of standing runs at the
    // same frequency
    let stiffer_lower = |c: LegConcept, f: fn(&Metrics) -> f64| -> (usize, usize, String) {
        let (mut lower, mut total) = (0, 0);
        let mut per = Vec::new();
        for (jf, fr) in fs.iter().enumerate() {
            let row: Vec<f64> = (0..ks.len())
                .filter_map(|ik| stand(c, ik, jf).map(|m| f(&m)))
                .collect();
            let (mut l, mut t) = (0, 0);
            for i in 0..row.len() {
                for j in i + 1..row.len() {
                    t += 1;
                    if row[j] < row[i] {
                        l += 1;
                    }
                }
            }
            if t > 0 {
                per.push(format!("{fr} Hz: {l} of {t}"));
            }
            lower += l;
            total += t;
        }
        (
            lower,
            total,
            if per.is_empty() {
                "none".to_string()
            } else {
                per.join(", ")
            },
        )
    };
    for (c, n) in [(c1, 1), (c2, 2)] {
        let fig = if n == 1 { "Fig. 2.21" } else { "Fig. 2.22" };
        let (l, t, per) = stiffer_lower(c, |m| m.specific_resistance);
        let (lo, hi) = span(standing(c).iter().map(|x| x.2.specific_resistance));
        part.claims.push(
            Claim::statement(
                format!("ch2.hexapod_fig_2_19_2_22.concept_{n}_efficient_at_high_stiffness"),
                2,
                format!("§2.3.3, {fig}"),
                format!(
                    "concept {n}: “Both concepts are more efficient at higher joint stiffness \
                     settings”"
                ),
                Criterion::above(
                    format!(
                        "fraction of the {t} pairs of standing runs at the same frequency and \
                         different stiffness in which the stiffer run has the lower specific \
                         resistance ε = W⁺/(m g d) ({l}); holds if more than half"
                    ),
                    ratio(l, t),
                    TENDENCY,
                ),
            )
            .because(Cause::model_choice(
                damping_choice,
                DOC_LEGS,
                format!(
                    "ε over the standing runs {lo:.2}–{hi:.2}; the verdict per frequency is in \
                     the note; {}; {GEOMETRY_FIXED}; which runs near the stability edge stand \
                     (and so which pairs are compared) depends on the integrator \
                     (docs/models/hexapod.md#integrator-switch)",
                    sens.text(
                        "ε",
                        |m| m.specific_resistance,
                        "",
                        &format!(
                            "concept {n}'s stiffer run more efficient: {}",
                            sens.stiffer_lower(c, |m| m.specific_resistance)
                        )
                    )
                ),
            ))
            .note(format!(
                "pairs with the stiffer run more efficient, per frequency: {per}"
            )),
        );
        let (l, t, per) = stiffer_lower(c, |m| m.dissipated_per_stance);
        part.claims.push(
            Claim::statement(
                format!("ch2.hexapod_fig_2_19_2_22.concept_{n}_dissipation_falls_with_stiffness"),
                2,
                format!("§2.3.3, {fig}"),
                format!(
                    "concept {n}: the efficiency at high stiffness “is most likely a result of \
                     limited joint motions and thus limited energy dissipation by the joint \
                     dampers”"
                ),
                Criterion::above(
                    format!(
                        "fraction of the {t} pairs of standing runs at the same frequency and \
                         different stiffness in which the stiffer run dissipates less per stance \
                         (dampers and contacts) ({l}); holds if more than half"
                    ),
                    ratio(l, t),
                    TENDENCY,
                ),
            )
            .because(Cause::model_choice(
                damping_choice,
                DOC_LEGS,
                format!(
                    "the verdict per frequency is in the note; {}; {GEOMETRY_FIXED}",
                    sens.text(
                        "dissipation per stance",
                        |m| m.dissipated_per_stance,
                        "J",
                        &format!(
                            "concept {n}'s stiffer run dissipates less: {}",
                            sens.stiffer_lower(c, |m| m.dissipated_per_stance)
                        )
                    )
                ),
            ))
            .note(format!(
                "pairs with the stiffer run dissipating less, per frequency: {per}"
            )),
        );
    }
    // concept 2 dissipates strongly at high velocity and high stiffness: its high-stiffness,
    // high-velocity region against the rest of its standing runs
    let high_k = ks.len() - ks.len() / 2;
    let region = |c: LegConcept| {
        let st = standing(c);
        let mut vs: Vec<f64> = st.iter().map(|x| x.2.forward_velocity).collect();
        vs.sort_by(f64::total_cmp);
        let median = vs.get(vs.len() / 2).copied().unwrap_or(f64::NAN);
        let (inside, rest): (Vec<_>, Vec<_>) = st
            .into_iter()
            .partition(|x| x.0 >= high_k && x.2.forward_velocity >= median);
        let d = |v: &[(usize, usize, Metrics)]| {
            mean(v.iter().map(|x| x.2.dissipated_per_stance).collect())
        };
        let r = |v: &[(usize, usize, Metrics)]| {
            mean(v.iter().map(|x| x.2.recovered_per_stance).collect())
        };
        let q = if inside.is_empty() || rest.is_empty() {
            f64::NAN
        } else {
            d(&inside) / d(&rest)
        };
        (
            q,
            inside.len(),
            rest.len(),
            median,
            d(&inside),
            d(&rest),
            r(&inside),
            r(&rest),
        )
    };
    let (q2, n_in, n_rest, med, d_in, d_rest, r_in, r_rest) = region(c2);
    let (q1, ..) = region(c1);
    part.claims.push(
        Claim::statement(
            "ch2.hexapod_fig_2_19_2_22.concept_2_dissipation_high_speed_stiffness",
            2,
            "§2.3.3, Fig. 2.22",
            "“At high velocities and high joint stiffness settings, the second concept \
             experiences large energy dissipation”",
            Criterion::above(
                format!(
                    "mean dissipation per stance of concept 2's standing runs at the upper {} \
                     grid stiffnesses with a velocity at or above the median of its standing runs \
                     ({n_in} runs), over that of its other {n_rest} standing runs; holds if above 1",
                    ks.len() / 2
                ),
                q2,
                1.0,
            ),
        )
        .because(Cause::model_choice(
            damping_choice,
            DOC_LEGS,
            format!(
                "the same ratio for concept 1 is {q1:.2}; {}; {GEOMETRY_FIXED}",
                sens.text(
                    "dissipation per stance",
                    |m| m.dissipated_per_stance,
                    "J",
                    &format!(
                        "concept 2's stiffer run dissipates less: {}",
                        sens.stiffer_lower(c2, |m| m.dissipated_per_stance)
                    )
                )
            ),
        ))
        .note(format!(
            "median velocity {med:.2} m/s; dissipation per stance {d_in:.3} J in the region, \
             {d_rest:.3} J elsewhere; recovered per stance {r_in:.3} J and {r_rest:.3} J; the same \
             ratio for concept 1: {q1:.2}"
        )),
    );
    // recovered energy falls with speed, for every stiffness setting
    for (c, n) in [(c1, 1), (c2, 2)] {
        let (mut falls, mut rows) = (0, 0);
        let mut per = Vec::new();
        for (ik, k) in ks.iter().enumerate() {
            let pts: Vec<(f64, f64)> = (0..fs.len())
                .filter_map(|jf| {
                    stand(c, ik, jf).map(|m| (m.forward_velocity, m.recovered_per_stance))
                })
                .collect();
            if let Some(s) = slope(&pts) {
                rows += 1;
                if s < 0.0 {
                    falls += 1;
                }
                per.push(format!("{k} N/m: {s:.3} J·s/m ({} runs)", pts.len()));
            }
        }
        let per = if per.is_empty() {
            "none".to_string()
        } else {
            per.join(", ")
        };
        part.claims.push(
            Claim::statement(
                format!("ch2.hexapod_fig_2_19_2_22.concept_{n}_recovery_falls_with_speed"),
                2,
                format!("§2.3.3, Fig. 2.2{}", n),
                format!(
                    "concept {n}: “the amount of recovered energy decreased at higher speeds for \
                     all stiffness settings”"
                ),
                Criterion::fraction(
                    format!(
                        "fraction of the stiffness settings with at least two standing runs \
                         ({rows} of {}) in which the least-squares slope of the energy returned \
                         by the leg springs per stance against the velocity is negative \
                         ({falls}); holds if all",
                        ks.len()
                    ),
                    falls,
                    rows,
                    1.0,
                ),
            )
            .because(Cause::model_choice(
                damping_choice,
                DOC_LEGS,
                format!(
                    "the slope per stiffness is in the note; {}; {GEOMETRY_FIXED}",
                    sens.text(
                        "recovered energy per stance",
                        |m| m.recovered_per_stance,
                        "J",
                        &format!("velocity {}", sens.values(|m| m.forward_velocity, "m/s"))
                    )
                ),
            ))
            .note(format!("slopes per stiffness: {per}")),
        );
    }
    // specific resistance within 1..4, both concepts, mechanical (and electrical) energy
    let within = |f: fn(&Metrics) -> f64| {
        let eps: Vec<f64> = standing(c1)
            .iter()
            .chain(standing(c2).iter())
            .map(|x| f(&x.2))
            .collect();
        let inside = eps.iter().filter(|&&e| (1.0..=4.0).contains(&e)).count();
        let (lo, hi) = span(eps.iter().copied());
        (inside, eps.len(), lo, hi)
    };
    let (inside, total, lo, hi) = within(|m| m.specific_resistance);
    let (inside_el, total_el, lo_el, hi_el) = within(|m| m.specific_resistance_electrical);
    part.claims.push(
        Claim::statement(
            "ch2.hexapod_fig_2_19_2_22.specific_resistance_1_to_4",
            2,
            "§2.3.3",
            "“For both concepts … the specific resistance was within a range of 1 to 4”",
            Criterion::fraction(
                format!(
                    "fraction of the {total} standing runs of both concepts with 1 ≤ ε ≤ 4, ε = \
                     W⁺/(m g d) with the positive actuator work ({inside}); holds if all"
                ),
                inside,
                total,
                1.0,
            ),
        )
        .because(Cause::model_choice(
            "ε counts the positive mechanical work of the hip actuators; the report does not \
             say which energy enters ε",
            DOC_ENERGY,
            format!(
                "with the electrical energy of our motor model {inside_el} of {total_el} runs lie \
                 in 1–4 (range {lo_el:.2}–{hi_el:.2}), with the mechanical {inside} of {total} \
                 (range {lo:.2}–{hi:.2}): neither reading puts every run inside"
            ),
        ))
        .note(format!("ε over the standing runs: {lo:.2}–{hi:.2}")),
    );
    // smooth running with the nose up, for each stiffness; variable stiffness widens it
    for (c, n) in [(c1, 1), (c2, 2)] {
        let ok =
            |ik: usize, jf: usize| stand(c, ik, jf).is_some_and(|m| m.smooth && m.mean_pitch > 0.0);
        // the thresholds halved and doubled: the two measures below, re-judged on the same runs
        let judged = |factor: f64| {
            let ok = |ik: usize, jf: usize| stand(c, ik, jf).is_some_and(|m| smooth_at(&m, factor));
            let rows = (0..ks.len())
                .filter(|&ik| (0..fs.len()).any(|jf| ok(ik, jf)))
                .count();
            let fixed = (0..ks.len())
                .map(|ik| (0..fs.len()).filter(|&jf| ok(ik, jf)).count())
                .max()
                .unwrap_or(0);
            let scheduled = (0..fs.len())
                .filter(|&jf| (0..ks.len()).any(|ik| ok(ik, jf)))
                .count();
            let smooth = cells().filter(|&(ik, jf)| ok(ik, jf)).count();
            (rows, scheduled as i64 - fixed as i64, smooth)
        };
        let scaled: Vec<_> = [0.5, 1.0, 2.0].into_iter().map(judged).collect();
        let thresholds = format!(
            "thresholds halved / as chosen / doubled (2 mm, 0.015 rad / 4 mm, 0.03 rad / 8 mm, \
             0.06 rad): smooth nose-up runs {} / {} / {}, stiffness settings with one {} / {} / \
             {} of {}, frequencies gained by choosing the stiffness per frequency {} / {} / {}",
            scaled[0].2,
            scaled[1].2,
            scaled[2].2,
            scaled[0].0,
            scaled[1].0,
            scaled[2].0,
            ks.len(),
            scaled[0].1,
            scaled[1].1,
            scaled[2].1
        );
        let rows_with = (0..ks.len())
            .filter(|&ik| (0..fs.len()).any(|jf| ok(ik, jf)))
            .count();
        let n_smooth = cells().filter(|&(ik, jf)| ok(ik, jf)).count();
        let n_standing = standing(c).len();
        let smooth_choice = "smooth running = RMS body-height oscillation < 4 mm and RMS pitch \
                             oscillation < 0.03 rad (our thresholds; the report gives none), \
                             nose up = mean pitch > 0";
        part.claims.push(
            Claim::statement(
                format!("ch2.hexapod_fig_2_19_2_22.concept_{n}_smooth_range_per_stiffness"),
                2,
                "§2.3.3",
                format!(
                    "concept {n}: “for each stiffness setting, velocity ranges that resulted in \
                     smooth running with a slightly upward pitched nose”"
                ),
                Criterion::fraction(
                    format!(
                        "fraction of the {} stiffness settings with at least one smooth, nose-up \
                         standing run ({rows_with}); holds if all",
                        ks.len()
                    ),
                    rows_with,
                    ks.len(),
                    1.0,
                ),
            )
            .because(Cause::model_choice(
                smooth_choice,
                DOC_SMOOTH,
                format!("{n_smooth} of the {n_standing} standing runs are smooth and nose up; {thresholds}"),
            )),
        );
        let fixed = (0..ks.len())
            .map(|ik| (0..fs.len()).filter(|&jf| ok(ik, jf)).count())
            .max()
            .unwrap_or(0);
        let scheduled = (0..fs.len())
            .filter(|&jf| (0..ks.len()).any(|ik| ok(ik, jf)))
            .count();
        part.claims.push(
            Claim::statement(
                format!(
                    "ch2.hexapod_fig_2_19_2_22.concept_{n}_variable_stiffness_widens_smooth_range"
                ),
                2,
                "§2.3.3",
                format!(
                    "concept {n}: “variable joint stiffness actuators will result in a broader \
                     range of smooth gaits”"
                ),
                Criterion::above(
                    format!(
                        "frequencies with a smooth, nose-up run when the stiffness is chosen per \
                         frequency from the grid ({scheduled}) minus those of the best fixed \
                         stiffness ({fixed}); holds if above 0"
                    ),
                    scheduled as f64 - fixed as f64,
                    0.0,
                ),
            )
            .because(Cause::model_choice(
                smooth_choice,
                DOC_SMOOTH,
                format!("{n_smooth} of the {n_standing} standing runs are smooth and nose up; {thresholds}"),
            )),
        );
    }
}

/// `passed / total` (NaN for `total = 0`: the criterion then fails).
pub(super) fn ratio(passed: usize, total: usize) -> f64 {
    if total == 0 {
        f64::NAN
    } else {
        passed as f64 / total as f64
    }
}

/// Leg-damping factors of the sensitivity runs (c_leg × 0.5, × 1, × 1.5; the middle one is the
/// nominal run, taken from the experiment's own runs).
pub(super) const DAMPING_FACTORS: [f64; 3] = [0.5, 1.0, 1.5];

/// The metrics of `d` for `concept` with the leg damping scaled by the first and last of
/// [`DAMPING_FACTORS`], in parallel: `(concept, design) → [×0.5, ×1.5]` (`None`: fell).
pub(super) fn damping_runs(
    ctx: &Ctx,
    id: &str,
    specs: &[(LegConcept, Design)],
    opts: &RunOptions,
) -> Result<Vec<[Option<Metrics>; 2]>> {
    let err = |e: hexapod_cpg::Error| HarnessError::experiment(id, e);
    let runs: Vec<(LegConcept, Design, f64)> = specs
        .iter()
        .flat_map(|&(c, d)| [(c, d, DAMPING_FACTORS[0]), (c, d, DAMPING_FACTORS[2])])
        .collect();
    let out = par_runs(ctx, "hexapod damping sensitivity", &runs, |&(c, d, f)| {
        let hex = d.hexapod_with(c, |p| p.leg_damping *= f).map_err(err)?;
        Ok(hex.run(opts).map_err(err)?.metrics)
    })?;
    Ok(out.chunks(2).map(|w| [w[0], w[1]]).collect())
}

/// `a / b / c` of the three damping variants of a metric (`fell` for a fallen run).
pub(super) fn three(v: [Option<f64>; 3], unit: &str) -> String {
    let s: Vec<String> = v
        .iter()
        .map(|x| x.map_or("fell".to_string(), |x| format!("{x:.3}")))
        .collect();
    format!("{} {unit}", s.join(" / "))
}

/// The damping sensitivity of the grid: per sensitivity cell (concept, stiffness) the metrics
/// at c_leg × 0.5 / × 1 / × 1.5, at one frequency.
struct DampingSensitivity {
    frequency: f64,
    cells: Vec<(LegConcept, f64, [Option<Metrics>; 3])>,
}

impl DampingSensitivity {
    fn get(&self, c: LegConcept, k: f64) -> Option<&[Option<Metrics>; 3]> {
        self.cells
            .iter()
            .find(|x| x.0 == c && x.1 == k)
            .map(|x| &x.2)
    }
    fn stiffnesses(&self) -> Vec<f64> {
        let mut ks: Vec<f64> = self.cells.iter().map(|x| x.1).collect();
        ks.sort_by(f64::total_cmp);
        ks.dedup();
        ks
    }
    /// `metric` at every cell for the three variants.
    fn values(&self, f: fn(&Metrics) -> f64, unit: &str) -> String {
        self.cells
            .iter()
            .map(|(c, k, m)| {
                format!(
                    "concept {} at {k} N/m {}",
                    c.number(),
                    three(m.map(|m| m.map(|m| f(&m))), unit)
                )
            })
            .collect::<Vec<_>>()
            .join(", ")
    }
    /// Per variant, how many of the stiffnesses have concept 2's `f` above concept 1's.
    fn concept_2_higher(&self, f: fn(&Metrics) -> f64) -> String {
        let ks = self.stiffnesses();
        let per: Vec<String> = (0..3)
            .map(|v| {
                let (mut hi, mut both) = (0, 0);
                for &k in &ks {
                    let a = self.get(LegConcept::Slip, k).and_then(|m| m[v]);
                    let b = self.get(LegConcept::Insect, k).and_then(|m| m[v]);
                    if let (Some(a), Some(b)) = (a, b) {
                        both += 1;
                        hi += usize::from(f(&b) > f(&a));
                    }
                }
                format!("{hi} of {both}")
            })
            .collect();
        per.join(" / ")
    }
    /// Per variant, whether the stiffest sensitivity run of `c` has the lower `f`.
    fn stiffer_lower(&self, c: LegConcept, f: fn(&Metrics) -> f64) -> String {
        let ks = self.stiffnesses();
        let (Some(lo), Some(hi)) = (
            ks.first().and_then(|&k| self.get(c, k)),
            ks.last().and_then(|&k| self.get(c, k)),
        ) else {
            return "no sensitivity runs".to_string();
        };
        (0..3)
            .map(|v| match (lo[v], hi[v]) {
                (Some(a), Some(b)) => if f(&b) < f(&a) { "yes" } else { "no" }.to_string(),
                _ => "fell".to_string(),
            })
            .collect::<Vec<_>>()
            .join(" / ")
    }
    /// The damping sentence of a cause: the variants, what `f` does and the comparison.
    fn text(&self, what: &str, f: fn(&Metrics) -> f64, unit: &str, comparison: &str) -> String {
        format!(
            "leg damping c_leg × 0.5 / × 1 / × 1.5 at ν = {} Hz: {what} {}; {comparison}",
            self.frequency,
            self.values(f, unit)
        )
    }
}

/// Smooth running re-judged with both thresholds (4 mm, 0.03 rad) scaled by `factor`.
fn smooth_at(m: &Metrics, factor: f64) -> bool {
    m.height_rms < 0.004 * factor && m.pitch_rms < 0.03 * factor && m.mean_pitch > 0.0
}

/// What a statement about the leg geometry can say: it is not a parameter of the model.
pub(super) const GEOMETRY_FIXED: &str = "the leg geometry (segment lengths, lever arms) is fixed by \
                              hexapod-cpg's leg chains, not a parameter, and was not varied";
