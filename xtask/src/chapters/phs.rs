//! phs-core's own experiments: power continuity of the Dirac structure of
//! Figure 4.2 assembled from MTFs and junctions, against the matrix form (4.4).

use nalgebra::DMatrix;
use phs_core::rng::SeededRng;
use phs_core::{Causality, DiracStructure, Orientation, vsa_from_elements, vsa_hybrid};

use super::Experiment;
use crate::harness::plot::Plot;
use crate::harness::{
    ChapterPart, Claim, Criterion, Ctx, DataTable, Figure, HarnessError, Result, Snapshot,
};

/// The experiments of this module.
pub fn experiments() -> Vec<Experiment> {
    vec![Experiment {
        id: "ch4.fig_4_2_power_continuity",
        chapter: 4,
        title: "Figure 4.2: MTFs and junctions compose to the Dirac structure (4.4)",
        run: fig_4_2,
    }]
}

/// Round-off bound for normalised power residuals `|⟨e|f⟩|/‖(f,e)‖²` of
/// structures with ≤ 10 ports of unit-scale ratios: 1e-12 (a few thousand ulps).
const POWER_BOUND: f64 = 1e-12;
/// Bound on `max |D_composed − D_(4.4)| / (1 + max|A|, |B|)`: SVD and LU
/// round-off on ≤ 10×10 matrices, 1e-10.
const MATRIX_BOUND: f64 = 1e-10;

fn fig_4_2(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch4.fig_4_2_power_continuity";
    let err = |e: phs_core::Error| HarnessError::experiment(id, e);
    let samples = ctx.pick(40, 400);
    // uniform entries in [−2, 2) from the workspace generator
    let mut rng = SeededRng::new(0x4_2);
    let mut rows = Vec::with_capacity(samples);
    let (mut worst_power, mut worst_matrix) = (0.0_f64, 0.0_f64);
    let mut all_same = true;
    for k in 0..samples {
        // (m springs, n internal DOF) as in the report's designs: vsaUT (1, 2),
        // AwAS (1, 2), antagonistic (2, 2), VSJ (1, 1) and larger ones.
        let (m, n) = [(1, 2), (2, 2), (1, 1), (3, 2), (2, 3)][k % 5];
        let a = DMatrix::from_fn(m, n, |_, _| rng.uniform_in(-2.0, 2.0));
        let b = DMatrix::from_fn(m, 1, |_, _| rng.uniform_in(-2.0, 2.0));
        let composed = vsa_from_elements(&a, &b).map_err(err)?;
        let hybrid = vsa_hybrid(&a, &b).map_err(err)?;
        let p = composed.max_power_residual(20, k as u64);
        let same = composed.same_subspace(&hybrid.reorder(&["C", "I", "S"]).map_err(err)?);
        let d = composed
            .reorder(&["S", "C", "I"])
            .map_err(err)?
            .to_hybrid(&[Causality::EffortIn, Causality::FlowIn, Causality::FlowIn])
            .map_err(err)?;
        let target = hybrid
            .to_hybrid(&[Causality::EffortIn, Causality::FlowIn, Causality::FlowIn])
            .map_err(err)?;
        let scale = 1.0 + a.amax().max(b.amax());
        let dm = (d.as_matrix() - target.as_matrix()).amax() / scale;
        worst_power = worst_power.max(p);
        worst_matrix = worst_matrix.max(dm);
        all_same &= same;
        rows.push(vec![k as f64, m as f64, n as f64, p, dm]);
    }
    // The elements on their own.
    let mut worst_elem = 0.0_f64;
    for nb in 2..=6 {
        let names: Vec<String> = (0..nb).map(|i| format!("p{i}")).collect();
        let spec: Vec<(&str, Orientation)> = names
            .iter()
            .enumerate()
            .map(|(i, s)| {
                let o = if i % 2 == 0 {
                    Orientation::In
                } else {
                    Orientation::Out
                };
                (s.as_str(), o)
            })
            .collect();
        for dim in 1..=3 {
            let z = DiracStructure::zero_junction(&spec, dim).map_err(err)?;
            let o = DiracStructure::one_junction(&spec, dim).map_err(err)?;
            worst_elem = worst_elem
                .max(z.max_power_residual(20, 1))
                .max(o.max_power_residual(20, 2));
        }
    }
    let gy = DiracStructure::gyrator("a", "b", 3.7).map_err(err)?;
    worst_elem = worst_elem.max(gy.max_power_residual(20, 3));

    let mut part = ChapterPart::new();
    part.note = format!(
        "{samples} random configurations (A, B uniform in [−2, 2), m springs × n internal degrees \
         of freedom from (1, 2), (2, 2), (1, 1), (3, 2), (2, 3)), 20 sampled elements of each \
         structure; the bounds are the round-off of structures with at most 10 ports."
    );
    part.claims.push(Claim::check_bound(
        "ch4.fig_4_2.power_residual",
        4,
        "The structure of Figure 4.2 (MTF A, MTF B, 0-junction, 1-junction) is power continuous: \
         max normalised |⟨e|f⟩| over sampled elements and configurations",
        worst_power,
        POWER_BOUND,
        "",
    ));
    part.claims.push(
        Claim::statement(
            "ch4.fig_4_2.equals_4_4",
            4,
            "Fig. 4.2, (4.4)",
            "The Dirac structure (4.4) can be detailed by two MTF-elements implementing A and B, \
             a 0-junction and a 1-junction",
            Criterion::at_most(
                "max |D_composed − D_(4.4)| / (1 + max(|A|, |B|)) over the configurations \
                 (infinite if a composed structure is not the subspace of (4.4)); bound: SVD and \
                 LU round-off on matrices of at most 10 × 10",
                if all_same {
                    worst_matrix
                } else {
                    f64::INFINITY
                },
                MATRIX_BOUND,
            ),
        )
        .note(
            "with the 1-junction relation e_S = −ē_S the text states after the figure; with \
             e_S = +ē_S the composition gives e_C = +Aᵀe_S, the opposite sign of (4.4)",
        ),
    );
    part.claims.push(Claim::check_bound(
        "ch4.junctions.power_residual",
        4,
        "0-junctions (4.2) and 1-junctions (4.1) with 2–6 bonds of dimension 1–3 and mixed bond \
         orientations, and a gyrator, are power continuous: max normalised |⟨e|f⟩| over 20 \
         sampled elements each",
        worst_elem,
        POWER_BOUND,
        "",
    ));

    let pts: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| (r[0], r[3].max(1e-18).log10()))
        .collect();
    let pts_d: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| (r[0], r[4].max(1e-18).log10()))
        .collect();
    let svg = Plot::new(
        "Figure 4.2 structure: power continuity and agreement with (4.4)",
        "configuration index",
        "log10 residual",
    )
    .scatter("power residual |⟨e|f⟩|/‖(f,e)‖²", pts)
    .scatter("max |D − D(4.4)| (scaled)", pts_d)
    .hline(POWER_BOUND.log10(), "power bound")
    .render();
    part.figures.push(Figure::new(
        "fig_4_2_power_continuity",
        Some("4.2"),
        "Residuals of the Dirac structure assembled from MTF: A, MTF: B, a 0-junction and a \
         1-junction, over random configurations; all at round-off. The report draws the bond \
         graph; we check that it represents (4.4).",
        svg,
    ));
    part.tables.push(DataTable::new(
        "fig_4_2_power_continuity",
        &["config", "m", "n", "power_residual", "matrix_residual"],
        rows,
    ));
    part.snapshots.push(Snapshot::new(
        "ch4_fig_4_2_structure",
        &serde_json::json!({
            "samples": samples,
            "all_same_subspace": all_same,
            "power_residual_below_bound": worst_power <= POWER_BOUND,
            "matrix_residual_below_bound": worst_matrix <= MATRIX_BOUND,
        }),
        6,
    ));
    Ok(part)
}
