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
    Cpg, CpgCommand, CpgParams, Gait, Hexapod, HexapodParams, HipMap, LegConcept, Metrics,
    OscillatorModel, RunOptions, RunOutcome,
};
use phs_core::ode::SolverOptions;

use super::Experiment;
use crate::harness::plot::{Heatmap, Plot, panel};
use crate::harness::{
    ChapterPart, Claim, Ctx, DataTable, Figure, HarnessError, Result, Snapshot, Tolerance,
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

/// Nominal tripod amplitude of the fore-aft hip angle (rad).
pub(super) const AMPLITUDE: f64 = 0.35;
/// Nominal leg stiffness (N/m) and CPG frequency (Hz) of the single tripod runs.
pub(super) const NOMINAL_K: f64 = 3000.0;
pub(super) const NOMINAL_F: f64 = 5.0;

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
        Hexapod::new(
            p,
            OscillatorModel::Phase,
            CpgParams::default(),
            CpgCommand::new(self.frequency, self.amplitude, Gait::Tripod)?,
            map,
        )
    }
}

fn hexapod(concept: LegConcept, k_leg: f64, freq: f64) -> hexapod_cpg::Result<Hexapod> {
    Design::at(k_leg, freq).hexapod(concept)
}

/// The run options of the tripod runs and of the grid: 3 s with 1.5 s settling (quick mode:
/// 0.5 s with 0.25 s).
pub(super) fn run_options(ctx: &Ctx) -> RunOptions {
    RunOptions {
        duration: ctx.pick(0.5, 3.0),
        settle: ctx.pick(0.25, 1.5),
        sample_dt: 0.005,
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
    let mut part = ChapterPart::new();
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
            part.claims.push(Claim::at_most(
                format!("ch2.hexapod_cpg_locking.{mname}_{gname}_time"),
                2,
                format!(
                    "the {mname}-oscillator CPG locks to the {gname} pattern (error < 1 mrad) from \
                     {seeds} random seeded phases within 10 s (worst time)"
                ),
                worst,
                10.0,
                "s",
                "Not a number of the report (its CPGs were Simulink blocks, §2.3.3); checks the \
                 network we drive the hexapods with. Convergence time = last downward crossing of \
                 the locking residual located by DOPRI5 event detection; all-to-all coupling \
                 w = 5, ν = 5 Hz, R = 0.35 rad.",
            ));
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
    ledger_residual_rel: f64,
}

fn simulate(id: &str, concept: LegConcept, k: f64, f: f64, opts: &RunOptions) -> Result<Cell> {
    let err = |e: hexapod_cpg::Error| HarnessError::experiment(id, e);
    let hex = hexapod(concept, k, f).map_err(err)?;
    let r = hex.run(opts).map_err(err)?;
    let b = &r.ledger_end;
    let throughput = b.actuator_positive - b.actuator_negative
        + b.leg_damping
        + b.decoupler_damping
        + b.contact_dissipation;
    Ok(Cell {
        concept,
        k,
        f,
        metrics: r.metrics,
        fell_at: match r.outcome {
            RunOutcome::Completed => None,
            RunOutcome::Fell { t, .. } => Some(t),
        },
        ledger_residual_rel: b.residual(&r.ledger_initial).abs() / throughput.max(1e-12),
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
    }
    let mut snap = Vec::new();
    /// Ledger closure bound at rtol 1e-5: the residual is the integration error, ~1e-5 of the
    /// energy throughput; 1e-3 leaves margin for the non-smooth contact and saturation laws.
    const LEDGER_BOUND: f64 = 1e-3;
    for c in &cells {
        let n = c.concept.number();
        part.claims.push(Claim::at_most(
            format!("ch2.hexapod_tripod.concept_{n}_ledger_residual"),
            2,
            format!(
                "concept {n}: the energy ledger (actuator work ±, joint and contact springs, \
                 dampers, contact dissipation, kinetic and potential energy) closes"
            ),
            c.ledger_residual_rel,
            LEDGER_BOUND,
            "",
            "Residual |ΔE_stored − W_act + D| relative to the energy throughput of the run; \
             beyond the report (which gives no ledger), a check of our multibody model.",
        ));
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
        });
    }
    // Concept 3: "unexpected internal oscillations" (report §2.3.3)
    let shaky = |c: &Cell| c.metrics.map(|m| m.height_rms + m.pitch_rms * 0.1);
    let s: Vec<Option<f64>> = cells.iter().map(shaky).collect();
    let holds = match (s[0], s[1], s[2]) {
        (Some(a), Some(b), Some(c)) => c > a && c > b,
        (_, _, None) => true,
        _ => false,
    };
    part.claims.push(Claim::qualitative(
        "ch2.hexapod_tripod.concept_3_oscillations",
        2,
        "concept 3 shows stronger (internal) oscillations than concepts 1 and 2 (the reason the \
         report dropped it)",
        holds,
        s[2],
        "m",
        format!(
            "Shakiness = RMS body-height oscillation + 0.1 m/rad × RMS pitch oscillation at \
             k_leg = {NOMINAL_K} N/m, ν = {NOMINAL_F} Hz; concepts 1, 2, 3: {:?} (None = fell at \
             {:?} s). The report blames 'poor design decisions' it does not describe; our concept \
             3 geometry is our own (docs/models/hexapod.md), so agreement or not says little \
             about the original design. This is the body's shakiness at one cell; the internal \
             (leg-joint) oscillation over stiffness × frequency is measured by \
             ch2.hexapod_concept_3_internal.",
            s,
            cells.iter().map(|c| c.fell_at).collect::<Vec<_>>()
        ),
    ));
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
        pairs.push(format!(
            "concept {}: {v_nom:?} → {v_half:?} m/s",
            c.concept.number()
        ));
    }
    /// Bound (ours): a modelling detail the report leaves open should move the speed by < 20 %.
    const SENSITIVITY_BOUND: f64 = 0.2;
    part.claims.push(Claim::at_most(
        "ch2.hexapod_tripod.sensitivity_slip_velocity",
        2,
        "the forward velocity of concepts 1 and 2 changes by less than 20 % when the friction \
         regularisation velocity v_s is halved (0.05 → 0.025 m/s)",
        rel,
        SENSITIVITY_BOUND,
        "",
        format!(
            "ours = the largest relative change of the velocity at k_leg = {NOMINAL_K} N/m, ν = \
             {NOMINAL_F} Hz over the concepts that stand in both versions (a changed fall outcome \
             counts as infinite): {} (None = fell). The regularised Coulomb law replaces \
             stick–slip (docs/models/hexapod.md).",
            pairs.join("; ")
        ),
    ));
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
    claims(&mut part, &ks, &fs, &at);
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

/// The claims of §2.3.3 on the grid.
fn claims<'a>(
    part: &mut ChapterPart,
    ks: &[f64],
    fs: &[f64],
    at: &dyn Fn(LegConcept, usize, usize) -> &'a Cell,
) {
    let c1 = LegConcept::Slip;
    let c2 = LegConcept::Insect;
    let all = |c: LegConcept| -> Vec<&'a Cell> {
        (0..ks.len())
            .flat_map(|ik| (0..fs.len()).map(move |jf| (ik, jf)))
            .map(|(ik, jf)| at(c, ik, jf))
            .collect()
    };
    let vmax = |c: LegConcept| {
        all(c)
            .iter()
            .filter_map(|x| x.metrics.map(|m| (m.forward_velocity, x.f)))
            .fold((f64::NAN, f64::NAN), |a, b| {
                if a.0.is_nan() || b.0 > a.0 { b } else { a }
            })
    };
    let grid_note = format!(
        "Grid: k_leg ∈ {ks:?} N/m × ν ∈ {fs:?} Hz, open-loop tripod, R = {AMPLITUDE} rad, fixed low \
         damping (c_leg = 5 N·s/m); velocity = mean over the measurement window of runs that did \
         not fall. Our robot is our own model of the report's (docs/models/hexapod.md)."
    );
    for (c, n) in [(c1, 1), (c2, 2)] {
        let (v, _) = vmax(c);
        part.claims.push(Claim::qualitative(
            format!("ch2.hexapod_fig_2_19_2_22.concept_{n}_above_2_m_s"),
            2,
            format!("concept {n}: stable running above 2 m/s with an open-loop tripod gait"),
            v > 2.0,
            Some(v),
            "m/s",
            format!(
                "ours = the highest velocity of a run that did not fall, with the one gait of \
                 the grid; ch2.hexapod_design_study chooses the gait parameters by a design \
                 rule. {grid_note}"
            ),
        ));
    }
    let (v2, f2) = vmax(c2);
    let (v1, f1) = vmax(c1);
    part.claims.push(Claim::compare(
        "ch2.hexapod_fig_2_19_2_22.concept_2_top_speed",
        2,
        "concept 2 achieves speeds of up to 3 m/s",
        3.0,
        v2,
        "m/s",
        Tolerance::Abs(0.5),
        format!(
            "Tolerance ±0.5 m/s: the report prints one significant digit ('up to 3 m/s'). Our \
             top speed of concept 2 is at ν = {f2} Hz, that of concept 1 ({v1:.3} m/s) at ν = \
             {f1} Hz. {grid_note}"
        ),
    ));
    // same excitation frequency: at f1, concept 2 is faster than concept 1
    let jf1 = fs.iter().position(|&f| f == f1);
    let same_f = jf1.map(|jf| {
        let best = |c: LegConcept| {
            (0..ks.len())
                .filter_map(|ik| at(c, ik, jf).metrics.map(|m| m.forward_velocity))
                .fold(f64::NAN, f64::max)
        };
        (best(c1), best(c2))
    });
    let (a, b) = same_f.unwrap_or((f64::NAN, f64::NAN));
    part.claims.push(Claim::qualitative(
        "ch2.hexapod_fig_2_19_2_22.concept_2_faster_same_frequency",
        2,
        "concept 2 reaches higher speeds than concept 1 at the same tripod excitation frequency",
        b > a,
        Some(b - a),
        "m/s",
        format!("ours = v₂ − v₁ (best over stiffness) at ν = {f1} Hz, concept 1's fastest frequency: {a:.3} vs {b:.3} m/s."),
    ));
    // energy per stance: concept 2 > concept 1 on the cells where both ran
    let pairs: Vec<(Metrics, Metrics)> = (0..ks.len())
        .flat_map(|ik| (0..fs.len()).map(move |jf| (ik, jf)))
        .filter_map(|(ik, jf)| Some((at(c1, ik, jf).metrics?, at(c2, ik, jf).metrics?)))
        .collect();
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    let e1 = mean(
        &pairs
            .iter()
            .map(|p| p.0.energy_per_stance)
            .collect::<Vec<_>>(),
    );
    let e2 = mean(
        &pairs
            .iter()
            .map(|p| p.1.energy_per_stance)
            .collect::<Vec<_>>(),
    );
    part.claims.push(Claim::qualitative(
        "ch2.hexapod_fig_2_19_2_22.concept_2_more_energy_per_stance",
        2,
        "the energy consumed at each tripod stance phase is higher for concept 2 (more joints, more dampers)",
        !pairs.is_empty() && e2 > e1,
        Some(e2 / e1),
        "",
        format!("ours = mean W⁺ per stance of concept 2 / concept 1 over the {} cells where both ran (concept 1: {e1:.3} J, concept 2: {e2:.3} J).", pairs.len()),
    ));
    // more efficient at higher stiffness: at each frequency the stiffest and the softest
    // standing runs (the grid's extremes often fall)
    for (c, n) in [(c1, 1), (c2, 2)] {
        let (mut better, mut total) = (0, 0);
        let mut pairs = Vec::new();
        for jf in 0..fs.len() {
            let standing: Vec<(f64, Metrics)> = (0..ks.len())
                .filter_map(|ik| at(c, ik, jf).metrics.map(|m| (ks[ik], m)))
                .collect();
            if let (Some(lo), Some(hi)) = (standing.first(), standing.last())
                && hi.0 > lo.0
            {
                total += 1;
                if hi.1.specific_resistance < lo.1.specific_resistance {
                    better += 1;
                }
                pairs.push(format!(
                    "ν = {} Hz: ε({}) = {:.2} vs ε({}) = {:.2}",
                    fs[jf], hi.0, hi.1.specific_resistance, lo.0, lo.1.specific_resistance
                ));
            }
        }
        part.claims.push(Claim::qualitative(
            format!("ch2.hexapod_fig_2_19_2_22.concept_{n}_efficient_at_high_stiffness"),
            2,
            format!("concept {n} is more efficient (lower specific resistance) at higher joint stiffness"),
            total > 0 && 2 * better > total,
            Some(better as f64 / total.max(1) as f64),
            "",
            format!(
                "ours = fraction of frequencies at which ε at the stiffest standing run is below ε \
                 at the softest standing run ({better} of {total} frequencies with two standing \
                 stiffnesses; holds if more than half): {}.",
                if pairs.is_empty() { "none".to_string() } else { pairs.join("; ") }
            ),
        ));
    }
    // concept 2 dissipates strongly at high velocity and high stiffness: per concept the cell
    // chosen by a rule (docs/models/hexapod.md): the fastest standing run at the highest grid
    // stiffness that has a standing run
    let rule_cell = |c: LegConcept| -> Option<&'a Cell> {
        (0..ks.len()).rev().find_map(|ik| {
            (0..fs.len())
                .map(|jf| at(c, ik, jf))
                .filter(|x| x.metrics.is_some())
                .fold(None::<&'a Cell>, |best, x| {
                    let v = |y: &Cell| y.metrics.map_or(f64::NEG_INFINITY, |m| m.forward_velocity);
                    match best {
                        Some(b) if v(b) >= v(x) => Some(b),
                        _ => Some(x),
                    }
                })
        })
    };
    let describe = |x: Option<&Cell>| match x.and_then(|x| x.metrics.map(|m| (x, m))) {
        Some((x, m)) => format!(
            "k_leg = {} N/m, ν = {} Hz, v = {:.3} m/s: D = {:.3} J, recovered {:.3} J, W⁺ {:.3} J \
             per stance",
            x.k,
            x.f,
            m.forward_velocity,
            m.dissipated_per_stance,
            m.recovered_per_stance,
            m.energy_per_stance
        ),
        None => "no standing run".to_string(),
    };
    let (r1, r2) = (rule_cell(c1), rule_cell(c2));
    let d_of = |x: Option<&Cell>| x.and_then(|x| x.metrics).map(|m| m.dissipated_per_stance);
    let ratio = match (d_of(r1), d_of(r2)) {
        (Some(a), Some(b)) if a > 0.0 => Some(b / a),
        _ => None,
    };
    part.claims.push(Claim::qualitative(
        "ch2.hexapod_fig_2_19_2_22.concept_2_dissipation_high_speed_stiffness",
        2,
        "concept 2 experiences large energy dissipation at high velocity and high joint stiffness",
        ratio.is_some_and(|r| r > 1.0),
        ratio,
        "",
        format!(
            "ours = D₂/D₁, the dissipation per stance (dampers + contacts) of concept 2 over that \
             of concept 1, each in the cell chosen by the rule 'fastest standing run at the \
             highest grid stiffness that has a standing run'; holds if > 1. Concept 1: {}; \
             concept 2: {}.",
            describe(r1),
            describe(r2)
        ),
    ));
    // recovered energy falls with speed
    for (c, n) in [(c1, 1), (c2, 2)] {
        let (mut falls, mut rows) = (0, 0);
        for ik in 0..ks.len() {
            let pts: Vec<(f64, f64)> = (0..fs.len())
                .filter_map(|jf| {
                    at(c, ik, jf)
                        .metrics
                        .map(|m| (m.forward_velocity, m.recovered_per_stance))
                })
                .collect();
            if pts.len() >= 2 {
                rows += 1;
                let (vmin, vmax) = pts.iter().fold((pts[0], pts[0]), |(a, b), &p| {
                    (if p.0 < a.0 { p } else { a }, if p.0 > b.0 { p } else { b })
                });
                if vmax.1 < vmin.1 {
                    falls += 1;
                }
            }
        }
        part.claims.push(Claim::qualitative(
            format!("ch2.hexapod_fig_2_19_2_22.concept_{n}_recovery_falls_with_speed"),
            2,
            format!("concept {n}: the recovered energy decreases at higher speeds for all stiffness settings"),
            rows > 0 && falls == rows,
            Some(falls as f64 / rows.max(1) as f64),
            "",
            format!("ours = fraction of stiffness rows in which the energy returned by the leg springs per stance is lower at the fastest than at the slowest standing run ({falls} of {rows})."),
        ));
    }
    // specific resistance within 1..4
    let eps: Vec<f64> = all(c1)
        .iter()
        .chain(all(c2).iter())
        .filter_map(|x| x.metrics.map(|m| m.specific_resistance))
        .filter(|e| e.is_finite())
        .collect();
    let inside = eps.iter().filter(|&&e| (1.0..=4.0).contains(&e)).count();
    let (lo, hi) = eps
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &e| {
            (a.min(e), b.max(e))
        });
    part.claims.push(Claim::qualitative(
        "ch2.hexapod_fig_2_19_2_22.specific_resistance_1_to_4",
        2,
        "the specific resistance was within a range of 1 to 4 (both concepts)",
        !eps.is_empty() && inside == eps.len(),
        Some(inside as f64 / eps.len().max(1) as f64),
        "",
        format!("ours = fraction of standing runs with 1 ≤ ε ≤ 4; our range {lo:.2}–{hi:.2}. ε = positive actuator work / (m g d); the report does not say which energy it uses (see the electrical ε in the CSV)."),
    ));
    // the same range check with the electrical specific resistance (documented motor model)
    let eps_el: Vec<f64> = all(c1)
        .iter()
        .chain(all(c2).iter())
        .filter_map(|x| x.metrics.map(|m| m.specific_resistance_electrical))
        .filter(|e| e.is_finite())
        .collect();
    let inside_el = eps_el.iter().filter(|&&e| (1.0..=4.0).contains(&e)).count();
    let (lo_el, hi_el) = eps_el
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &e| {
            (a.min(e), b.max(e))
        });
    part.claims.push(Claim::qualitative(
        "ch2.hexapod_fig_2_19_2_22.specific_resistance_electrical_1_to_4",
        2,
        "the specific resistance was within a range of 1 to 4 (both concepts), read as electrical energy",
        !eps_el.is_empty() && inside_el == eps_el.len(),
        Some(inside_el as f64 / eps_el.len().max(1) as f64),
        "",
        format!("ours = fraction of standing runs with 1 ≤ ε_el ≤ 4; our range {lo_el:.2}–{hi_el:.2}. ε_el = electrical energy of the documented motor model (k_m = 1 N·m/√W, no regeneration; docs/models/hexapod.md) / (m g d): the other reading of the report's unstated energy."),
    ));
    // smooth running with the nose up, for each stiffness; variable stiffness widens it
    for (c, n) in [(c1, 1), (c2, 2)] {
        let ok = |ik: usize, jf: usize| {
            at(c, ik, jf)
                .metrics
                .is_some_and(|m| m.smooth && m.mean_pitch > 0.0)
        };
        let rows_with = (0..ks.len())
            .filter(|&ik| (0..fs.len()).any(|jf| ok(ik, jf)))
            .count();
        part.claims.push(Claim::qualitative(
            format!("ch2.hexapod_fig_2_19_2_22.concept_{n}_smooth_range_per_stiffness"),
            2,
            format!("concept {n}: for each stiffness a velocity range of smooth running with a slightly upward pitched nose"),
            rows_with == ks.len(),
            Some(rows_with as f64),
            "",
            format!("ours = number of stiffness settings (of {}) with at least one smooth, nose-up run (RMS height < 4 mm, RMS pitch < 0.03 rad, mean pitch > 0; thresholds chosen by us, docs/models/hexapod.md).", ks.len()),
        ));
        let fixed = (0..ks.len())
            .map(|ik| (0..fs.len()).filter(|&jf| ok(ik, jf)).count())
            .max()
            .unwrap_or(0);
        let scheduled = (0..fs.len())
            .filter(|&jf| (0..ks.len()).any(|ik| ok(ik, jf)))
            .count();
        part.claims.push(Claim::qualitative(
            format!("ch2.hexapod_fig_2_19_2_22.concept_{n}_variable_stiffness_widens_smooth_range"),
            2,
            format!("beyond the report: scheduling the stiffness with the commanded frequency (velocity) widens concept {n}'s range of smooth gaits"),
            scheduled > fixed,
            Some(scheduled as f64 - fixed as f64),
            "",
            format!("Policy: at each CPG frequency pick the grid stiffness giving a smooth, nose-up run. ours = smooth frequencies with the policy ({scheduled}) − with the best fixed stiffness ({fixed}); the report's conclusion predicts > 0."),
        ));
    }
}
