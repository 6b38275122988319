//! Chapter 2.2 with the report's compliant ground contact (gait-limit-cycle II): the
//! floating-base compass walker on Hunt–Crossley arc-foot contact, rigid legs (§2.2.2: Table
//! 2.1, Figures 2.7–2.11) and compliant legs (§2.2.3: Figures 2.13–2.15).
//!
//! Modelling choices: `docs/models/compliant-walker.md`; errata:
//! `docs/errata/compliant-walker.md`.

use gait_limit_cycle as glc;
use glc::compliant::{
    CompliantCycle, CompliantMap, CompliantOptions, CompliantOutcome, CompliantParams,
    CompliantWalker, GaitOptions, HuntCrossley, SectionCoords, StiffnessSchedule, StrideStart,
    TangentialLaw, seed_from_rigid,
};
use glc::{
    BasinCriterion, CompassWalker, FixedPointOptions, Periodicity, StrideMap, StrideOptions,
    Walker, detect_period, find_fixed_point,
};
use phs_core::ode::Method;
use rayon::prelude::*;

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
            id: "ch2.compliant_contact",
            chapter: 2,
            title: "§2.2.1: compliant contact — static penetration, damping, slip, tangential law, \
                    ledger, convergence to rigid contact",
            run: contact,
        },
        Experiment {
            id: "ch2.compliant_table_2_1",
            chapter: 2,
            title: "Table 2.1 and Figures 2.7, 2.10 with the compliant ground",
            run: table_2_1,
        },
        Experiment {
            id: "ch2.compliant_step_down",
            chapter: 2,
            title: "Figures 2.9 and 2.11 with the compliant ground: period, step-down, speed and \
                    dissipation over the slope",
            run: step_down,
        },
        Experiment {
            id: "ch2.compliant_basin",
            chapter: 2,
            title: "Figure 2.8 with the compliant ground: basins at γ = 0.007 and 0.012",
            run: basin,
        },
        Experiment {
            id: "ch2.compliant_legs",
            chapter: 2,
            title: "§2.2.3, Figures 2.14–2.15: compliant legs",
            run: legs,
        },
        Experiment {
            id: "ch2.compliant_fig_2_13",
            chapter: 2,
            title: "Figure 2.13: stable stiffness range and robustness over (ζ_st, K)",
            run: fig_2_13,
        },
        Experiment {
            id: "ch2.compliant_stiffness_schedule",
            chapter: 2,
            title: "Beyond §2.2.3: does a leg stiffness scheduled with the slope keep robustness?",
            run: stiffness_schedule,
        },
        Experiment {
            id: "ch2.compliant_table_2_1_hypotheses",
            chapter: 2,
            title: "Table 2.1: which chart, section or ground model gives the report's eigenvalues",
            run: table_2_1_hypotheses,
        },
    ]
}

/// Stance damping ratios of the Figure 2.13 grid: two in each of the report's three regions
/// (ζ_st < 0.13, 0.13–0.25, > 0.25).
const FIG_2_13_ZETAS: [f64; 6] = [0.06, 0.10, 0.15, 0.20, 0.30, 0.50];
/// Scaled leg stiffnesses of the Figure 2.13 grid: the report's range 34…226.
const FIG_2_13_KS: [f64; 5] = [34.0, 68.0, 102.0, 150.0, 226.0];
/// Slopes of Table 2.1 (rad).
const TABLE_SLOPES: [f64; 4] = [0.007, 0.009, 0.012, 0.018];
/// Report's Table 2.1 eigenvalues.
const TABLE_EIGS: [[f64; 2]; 4] = [
    [-0.2856, -0.0005],
    [-0.3147, -0.0007],
    [-0.3623, -0.0008],
    [-0.5177, -0.0007],
];
/// Table 2.1 as printed in the report's text.
const TABLE_PRINTED: [[&str; 2]; 4] = [
    ["-0.2856", "-0.0005"],
    ["-0.3147", "-0.0007"],
    ["-0.3623", "-0.0008"],
    ["-0.5177", "-0.0007"],
];
/// The erratum on the row at γ = 0.018 (period-one eigenvalues inside the unit circle in the
/// period-two range), derived for the rigid-contact limit in `ch2.table_2_1`; it covers the
/// compliant ground too (`tests/errata_compliant.rs`).
const GAMMA_0_018_ERRATUM: &str = "ch2.erratum.table_2_1_gamma_0_018";
/// Printed precision of Table 2.1: four decimals, half a unit of the last digit.
const TABLE_TOL: f64 = 5e-5;
/// Newton tolerance of the compliant fixed points (issue: residual ≤ 1e-9).
const FP_TOL: f64 = 1e-9;
/// Distance in (θ, θ̇) to the cycle that counts as converged (rad, rad/s): 1e-6, far below
/// any perturbation studied and far above the map's integration error (≈ 1e-8).
const CONV_TOL: f64 = 1e-6;
/// Convergence distance of trials with compliant legs (rad, rad/s): 1e-4, ≈ 100× below the
/// section deviations a 1-mm step-down causes. Chosen when the 10⁻¹⁰ stride map of the
/// compliant-leg walker was not smooth at the 10⁻⁵ level (before commit db1197e an unperturbed
/// walk on the cycle at γ = 0.007, K = 218.4 settled to 10⁻¹² and then jumped by 1.5·10⁻⁵, a
/// contact event resolved differently); the new stride map has no such jumps, and 1e-6 gives
/// the same results except at K = 320 on some slopes (docs/models/compliant-walker.md).
const CONV_TOL_LEGS: f64 = 1e-4;
/// Largest number of strides of a convergence trial (the report's 50-step criterion).
const MAX_STEPS: usize = 50;

/// Convergence distance of trials of walker `w` ([`CONV_TOL`], [`CONV_TOL_LEGS`]).
fn conv_tol(w: &CompliantWalker) -> f64 {
    if w.compliant_legs() {
        CONV_TOL_LEGS
    } else {
        CONV_TOL
    }
}

fn err(id: &'static str) -> impl Fn(glc::Error) -> HarnessError {
    move |e| HarnessError::experiment(id, e)
}

/// Integrator options of single strides: Radau5 at the report's tolerance 1e-10.
fn run_opts() -> CompliantOptions {
    CompliantOptions::new(1e-10, 1e-10, Method::Radau5).expect("valid")
}

/// Integrator options of fixed points and Jacobians: Radau5 at 1e-12.
fn fp_opts() -> CompliantOptions {
    CompliantOptions::new(1e-12, 1e-12, Method::Radau5).expect("valid")
}

fn rigid_fixed_point(gamma: f64) -> glc::Result<glc::FixedPoint> {
    let rw = CompassWalker::report_d5_1(gamma)?;
    let map = StrideMap::new(&rw, StrideOptions::default());
    find_fixed_point(&map, &rw.seed(), &FixedPointOptions::default())
}

fn cycle_of(
    p: CompliantParams,
    transient: usize,
) -> glc::Result<(CompliantWalker, CompliantCycle)> {
    let w = CompliantWalker::new(p);
    let opts = GaitOptions {
        transient,
        tol: FP_TOL,
        integrator: fp_opts(),
    };
    let gait = w.gait_at_with(p.slope_rad, &opts)?;
    Ok((w, gait.cycle))
}

/// The convergence test of trials: within [`conv_tol`] of the orbit on `(θ, θ̇)` at a section,
/// in at most [`MAX_STEPS`] strides.
fn trial_criterion(w: &CompliantWalker) -> BasinCriterion {
    BasinCriterion::first_entry(MAX_STEPS, conv_tol(w))
}

fn report_walker(gamma: f64) -> glc::Result<CompliantParams> {
    CompliantParams::report_d5_1(gamma)
}

/// Eigenvalues `[Re λ₁, Im λ₁, Re λ₂, Im λ₂]` of the secant (forward-difference) Jacobian of
/// the stride map on `[θ, θ̇]` at the point `z` of `w`: perturbations `h · (0.4, 0.8)`, the
/// other section coordinates frozen, integration with `opts`.
fn secant_eigs(
    w: &CompliantWalker,
    z: &[f64],
    h: f64,
    opts: &CompliantOptions,
) -> glc::Result<[f64; 4]> {
    let map = CompliantMap::full(w, opts.clone());
    let j = glc::difference_jacobian(
        &map,
        z,
        &[0, 1],
        &[h * 0.4, h * 0.8],
        glc::Differences::Forward,
    )?;
    Ok(eig_pair(&j))
}

/// Integrator options of the BDF reading of Table 2.1: the report's method (backward
/// differentiation, §2.2.1) at its tolerance rtol = atol = 1e-10 (§2.2.2).
fn bdf_opts() -> CompliantOptions {
    CompliantOptions::new(1e-10, 1e-10, Method::Bdf).expect("valid")
}

/// The BDF reading of Table 2.1 at one slope.
struct BdfReading {
    /// ‖S(z*) − z*‖∞ of the BDF map at the Radau5 fixed point z*.
    residual: f64,
    /// Multipliers of the full section map by central differences ([`SectionCoords::fd_steps`]).
    full: Vec<nalgebra::Complex<f64>>,
    /// Secant eigenvalues of the `[θ, θ̇]` map per perturbation size (as [`secant_eigs`]).
    secant: Vec<[f64; 4]>,
}

/// The BDF reading at the fixed point `z` of `w` (Radau5 at 1e-12; the BDF map moves it by
/// its residual, of the order of the BDF map's own noise): central-difference multipliers of
/// the full map and secant eigenvalues of the `[θ, θ̇]` map at the perturbation sizes `hs`,
/// every stride integrated with [`bdf_opts`]. (A fixed point of the BDF map itself is not
/// sought: it lies within the map's noise of `z`, and at γ = 0.018 the cycle is unstable, so a
/// walk cannot settle on it.)
fn bdf_reading(w: &CompliantWalker, z: &[f64], hs: &[f64]) -> glc::Result<BdfReading> {
    let map = CompliantMap::full(w, bdf_opts());
    let next = glc::next_point(&map, z)?;
    let residual = next
        .iter()
        .zip(z)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let jac = glc::PoincareMap::jacobian_fd(&map, z, glc::FD_STEP)?;
    let secant = hs
        .iter()
        .map(|&h| secant_eigs(w, z, h, &bdf_opts()))
        .collect::<glc::Result<_>>()?;
    Ok(BdfReading {
        residual,
        full: glc::sorted_eigenvalues(&jac),
        secant,
    })
}

/// Claims of a secant reading of Table 2.1 (one per perturbation size in `hs`; `per_h[i][s]`:
/// eigenvalues at perturbation `hs[i]` and slope `slopes[s]`), with `integration` describing
/// the integrator in the claim text and `tag` the id infix, and the table
/// `compliant_table_2_1_{tag}` of `[h, γ, eigenvalues]`, pushed to `part`.
fn secant_claims(
    part: &mut ChapterPart,
    tag: &str,
    integration: &str,
    (hs, slopes): (&[f64], &[f64]),
    per_h: &[Vec<[f64; 4]>],
    cause: &dyn Fn() -> Cause,
) {
    let mut rows = Vec::new();
    for (h, per) in hs.iter().zip(per_h) {
        let mut passed = 0;
        let mut cells = Vec::new();
        for (g, v) in slopes.iter().zip(per) {
            let k = TABLE_SLOPES
                .iter()
                .position(|s| s == g)
                .expect("table slope");
            for j in 0..2 {
                let (re, im) = (v[2 * j], v[2 * j + 1]);
                passed += usize::from(
                    (re - TABLE_EIGS[k][j]).abs() <= TABLE_TOL && im.abs() <= TABLE_TOL,
                );
            }
            cells.push(format!(
                "γ = {g}: {}, {}",
                fmt_c(nalgebra::Complex::new(v[0], v[1])),
                fmt_c(nalgebra::Complex::new(v[2], v[3]))
            ));
            rows.push(vec![*h, *g, v[0], v[1], v[2], v[3]]);
        }
        part.claims.push(
            Claim::statement(
                format!("ch2.compliant_table_2_1.{tag}_h_{h:.0e}"),
                2,
                "§2.2.2, Table 2.1",
                format!(
                    "Table 2.1 read as the eigenvalues of a secant Jacobian: forward differences \
                     of the stride map on [θ, θ̇] with perturbations {h:.0e} · (0.4 rad, 0.8 \
                     rad/s), the other section coordinates at the cycle's, {integration}"
                ),
                Criterion::fraction(
                    "table entries reproduced to the printed four decimals (real part within \
                     5e-5, imaginary part below 5e-5)",
                    passed,
                    2 * slopes.len(),
                    1.0,
                ),
            )
            .because(cause())
            .note(format!("Secant eigenvalues: {}.", cells.join("; "))),
        );
    }
    part.tables.push(DataTable::new(
        format!("compliant_table_2_1_{tag}"),
        &["h", "gamma", "eig1_re", "eig1_im", "eig2_re", "eig2_im"],
        rows,
    ));
}

/// The multipliers of the period-two gait near the unstable period-one cycle `c` of `w` (the
/// two-step map S², by decreasing modulus) and the θ split of its two steps; `None` if the
/// walk from the perturbed cycle does not settle on a period-two orbit.
fn period_two_multipliers(
    w: &CompliantWalker,
    c: &CompliantCycle,
) -> glc::Result<Option<(Vec<nalgebra::Complex<f64>>, f64)>> {
    let (p, points) = attractor(w, c)?;
    if p != 2 {
        return Ok(None);
    }
    let map = CompliantMap::full(w, fp_opts());
    let s2 = glc::Iterated { map: &map, p: 2 };
    let o = FixedPointOptions {
        tol: FP_TOL,
        ..FixedPointOptions::default()
    };
    match find_fixed_point(&s2, &points[0], &o) {
        Ok(fp) => {
            let other = match glc::PoincareMap::apply(&map, &fp.z, false)? {
                glc::MapOutcome::Step { z, .. } => z,
                glc::MapOutcome::Failed { .. } => return Ok(None),
            };
            Ok(Some((fp.eigenvalues, (other[0] - fp.z[0]).abs())))
        }
        Err(glc::Error::TrajectoryFailed { .. } | glc::Error::NoConvergence { .. }) => Ok(None),
        Err(x) => Err(x),
    }
}

// ---------------------------------------------------------------------------------------
// §2.2.1 contact
// ---------------------------------------------------------------------------------------

/// A claim's note extended by a sentence.
trait NoteAppend {
    fn note_append(self, more: String) -> Self;
}

impl NoteAppend for Claim {
    fn note_append(self, more: String) -> Self {
        let note = if self.note.is_empty() {
            more
        } else {
            format!("{} {more}", self.note)
        };
        self.note(note)
    }
}

/// Tangential laws compared in `ch2.compliant_contact` (name, law).
fn tangential_laws() -> [(&'static str, TangentialLaw); 3] {
    [
        ("anchored spring", TangentialLaw::AnchoredSpring),
        ("tanh Coulomb", TangentialLaw::coulomb_default()),
        (
            "algebraic Coulomb",
            TangentialLaw::algebraic_coulomb_default(),
        ),
    ]
}

/// Largest relative speed difference between tangential laws that counts as "the gait does
/// not depend on the law" (fixed before the run): 1 %, below the two-digit reading of the
/// report's speed plots (Figures 2.11, 2.15).
const LAW_SPEED_REL: f64 = 1e-2;
/// Largest difference of the two dominant multipliers between tangential laws that counts
/// as independence (fixed before the run): half a unit of Table 2.1's fourth decimal, the
/// resolution at which the table would tell the laws apart.
const LAW_MULTIPLIER_ABS: f64 = 5e-5;

/// `x` with `d` decimals, lists joined by ", ".
fn fmt_list(v: &[f64], d: usize) -> String {
    v.iter()
        .map(|x| format!("{x:.d$}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A complex multiplier as `a` or `a ± bi` with four decimals.
fn fmt_c(z: nalgebra::Complex<f64>) -> String {
    if z.im.abs() > 1e-9 {
        format!("{:.4}{:+.4}i", z.re, z.im)
    } else {
        format!("{:.4}", z.re)
    }
}

/// Hip advance of the rigid-contact compass walker over one stride from its fixed point `z`
/// (m): [`CompassWalker::hip_advance`] of the simulated stride.
fn rigid_advance(rw: &CompassWalker, z: &[f64]) -> glc::Result<f64> {
    use glc::SectionChart;
    let mut x = [0.0; 4];
    rw.lift(z, &mut x);
    match glc::simulate_stride(rw, &x, false, &StrideOptions::default())? {
        glc::StrideOutcome::Step(s) => Ok(rw.hip_advance(&x, &s.x_minus)),
        glc::StrideOutcome::Failed { mode, t, .. } => Err(glc::Error::TrajectoryFailed { mode, t }),
    }
}

fn contact(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch2.compliant_contact";
    let e = err(id);
    let mut part = ChapterPart::new();
    part.note = "The report's walker (M = 3 kg, m = 0.1 kg, L = 0.7 m, r = 0.05 m, rigid legs) on \
                 the Hunt–Crossley ground K = 10⁶ N/m, λ = 5.2·10⁷ N·s/m², n = 1. Cycles: Newton \
                 on the full 8-D section map to a residual ≤ 10⁻⁹ with Radau5 at rtol = atol = \
                 10⁻¹², multipliers from the sensitivity Jacobian \
                 (docs/models/compliant-walker-numerics.md). Speed: hip advance per stride over \
                 the stride time."
        .to_string();
    let gamma = 0.009;
    let p = report_walker(gamma).map_err(&e)?;
    // static penetration under (M + m) g (the report's stance load) and the whole weight
    let z_stance = p
        .contact
        .static_penetration((p.hip_mass + p.foot_mass) * p.gravity);
    let z_double = p
        .contact
        .static_penetration(0.5 * p.total_mass() * p.gravity);
    part.claims.push(
        Claim::erratum_value(
            2,
            "compliant_static_penetration",
            "§2.2.1",
            "Steady-state penetration of the stance foot for K = 10⁶ N/m: the report prints \
             10⁻⁵ m; F = K z with the stance load F = (M + m) g gives z",
            "10^{-5}",
            z_stance,
            "m",
            "docs/errata/compliant-walker.md#compliant-static-penetration",
        )
        .note(format!(
            "(M + m) g / K = {z_stance:.3e} m (whole weight (M + 2m) g: {:.3e} m; each foot in \
             double support {z_double:.3e} m); 10⁻⁵ m needs K = 3.04·10⁶ N/m. Right as an order \
             of magnitude (log₁₀ z = {:.2}, nearest power of ten 10⁻⁵), three times too small \
             as a value.",
            p.contact.static_penetration(p.total_mass() * p.gravity),
            z_stance.log10()
        )),
    );

    // the damping "maximising the dissipated energy of the impact"
    let v0 = 0.3; // m/s, the stance-foot penetration rate at the section (cycle: 0.2-0.4)
    let n_lam = ctx.pick(9, 25);
    let lambdas: Vec<f64> = (0..n_lam)
        .map(|k| 10f64.powf(5.0 + 5.0 * k as f64 / (n_lam - 1) as f64))
        .collect();
    let losses: Vec<(f64, f64)> = lambdas
        .iter()
        .map(|&l| {
            let c = HuntCrossley::new(p.contact.stiffness, l, 1.0)?;
            Ok((l, c.impact_dissipated_fraction(v0)?))
        })
        .collect::<glc::Result<_>>()
        .map_err(&e)?;
    let report_loss = p.contact.impact_dissipated_fraction(v0).map_err(&e)?;
    let best_loss = losses.iter().map(|l| l.1).fold(report_loss, f64::max);
    let n_incr = losses
        .windows(2)
        .filter(|w| w[1].1 >= w[0].1 - 1e-9)
        .count();
    part.claims.push(
        Claim::statement(
            "ch2.compliant_contact.damping_maximises_dissipation",
            2,
            "§2.2.1",
            "λ = 5.2·10⁷ N·s/m² maximises the energy dissipated by an impact on the K = 10⁶ N/m \
             ground",
            Criterion::at_least(
                "dissipated fraction of the impact energy at the report's λ minus the largest \
                 over λ = 10⁵…10¹⁰ (≥ 0 if the report's λ maximises it)",
                report_loss - best_loss,
                0.0,
            ),
        )
        .because(Cause::erratum("ch2.erratum.compliant_damping_maximum"))
        .note(format!(
            "A body hitting the ground at {v0} m/s (closed form of the Hunt–Crossley \
             restitution, independent of the mass): dissipated fraction {report_loss:.6} at \
             λ = 5.2·10⁷, largest {best_loss:.6} at λ = 10¹⁰; it grows with \
             λ in {n_incr} of {} consecutive pairs (no interior maximum).",
            losses.len() - 1
        )),
    );
    part.claims.push(Claim::erratum(
        2,
        "compliant_damping_maximum",
        "§2.2.1",
        "λ = 5.2·10⁷ N·s/m² \"calculated by maximizing the dissipated energy of the impact\"",
        "for n = 1 the dissipated energy of an impact grows monotonically with λ (restitution \
         decreases with λ v₀/K); no finite λ maximises it, and on a periodic gait the loss per \
         step is fixed by the gait (the work of gravity)",
        "docs/errata/compliant-walker.md#compliant-damping-maximum",
    ));

    // the tangential laws at every Table 2.1 slope
    let slopes: Vec<f64> = ctx.pick(vec![0.009], TABLE_SLOPES.to_vec());
    let jobs: Vec<(f64, usize)> = slopes
        .iter()
        .flat_map(|&g| (0..3).map(move |k| (g, k)))
        .collect();
    let pr = ctx.progress("compliant tangential laws", jobs.len() as u64);
    let law_cycles: Vec<glc::Result<CompliantCycle>> = jobs
        .par_iter()
        .map(|&(g, k)| {
            let pk = report_walker(g)?.with_tangential(tangential_laws()[k].1)?;
            let c = cycle_of(pk, 10)?.1;
            pr.inc();
            Ok(c)
        })
        .collect();
    let law_cycles: Vec<CompliantCycle> = law_cycles
        .into_iter()
        .collect::<glc::Result<_>>()
        .map_err(&e)?;
    let cyc = |g: f64, k: usize| {
        &law_cycles[jobs.iter().position(|j| j.0 == g && j.1 == k).expect("job")]
    };
    let mut law_rows = Vec::new();
    let (mut speed_ok, mut mult_ok) = (0usize, 0usize);
    let (mut worst_speed, mut worst_mult) = (0.0_f64, 0.0_f64);
    let mut table_gap = f64::INFINITY;
    let mut per_slope = Vec::new();
    for &g in &slopes {
        let a = cyc(g, 0);
        let mut dv = 0.0_f64;
        let mut dl = 0.0_f64;
        for k in 0..3 {
            let c = cyc(g, k);
            let ev = &c.fixed_point.eigenvalues;
            law_rows.push(vec![
                g,
                k as f64,
                ev[0].re,
                ev[0].im,
                ev[1].re,
                ev[1].im,
                c.stride.speed(),
                c.stride.duration,
                c.stride.max_slip,
            ]);
            dv = dv.max((c.stride.speed() - a.stride.speed()).abs() / a.stride.speed());
            for j in 0..2 {
                dl = dl.max((ev[j] - a.fixed_point.eigenvalues[j]).norm());
            }
        }
        let kt = TABLE_SLOPES
            .iter()
            .position(|s| *s == g)
            .expect("table slope");
        let gap = (0..2)
            .map(|j| {
                (a.fixed_point.eigenvalues[j] - nalgebra::Complex::new(TABLE_EIGS[kt][j], 0.0))
                    .norm()
            })
            .fold(0.0, f64::max);
        table_gap = table_gap.min(gap);
        speed_ok += usize::from(dv <= LAW_SPEED_REL);
        mult_ok += usize::from(dl <= LAW_MULTIPLIER_ABS);
        worst_speed = worst_speed.max(dv);
        worst_mult = worst_mult.max(dl);
        per_slope.push(format!(
            "γ = {g}: {}",
            (0..3)
                .map(|k| {
                    let c = cyc(g, k);
                    format!(
                        "{} {}, {} ({:.4} m/s)",
                        tangential_laws()[k].0,
                        fmt_c(c.fixed_point.eigenvalues[0]),
                        fmt_c(c.fixed_point.eigenvalues[1]),
                        c.stride.speed()
                    )
                })
                .collect::<Vec<_>>()
                .join("; ")
        ));
    }
    let laws_note = format!(
        "Dominant multipliers and speeds per slope — {}.",
        per_slope.join(" | ")
    );
    part.claims.push(
        Claim::check(
            "ch2.compliant_contact.tangential_law_independence.speed",
            2,
            "The speed does not depend on the tangential law (the report gives none): anchored \
             spring, tanh- and algebraic-regularised Coulomb (μ = 1, v_ε = 10⁻⁴ m/s) within 1 % \
             at every Table 2.1 slope",
            Criterion::all(
                "slopes where every law's speed is within 1 % of the anchored spring's",
                speed_ok,
                slopes.len(),
            ),
        )
        .because(Cause::model_choice(
            "tangential law: anchored spring (the report gives none)",
            "docs/models/compliant-walker.md#tangential-law",
            format!("largest relative speed difference between the laws {worst_speed:.2e}"),
        ))
        .note(format!(
            "Largest relative speed difference {worst_speed:.2e}. {laws_note}"
        )),
    );
    part.claims.push(
        Claim::check(
            "ch2.compliant_contact.tangential_law_independence.multipliers",
            2,
            "The two dominant multipliers of the stride map do not depend on the tangential law \
             at the resolution of Table 2.1 (within 5·10⁻⁵ of the anchored spring's) at every \
             Table 2.1 slope",
            Criterion::all(
                "slopes where every law's two dominant multipliers are within 5e-5 of the \
                 anchored spring's",
                mult_ok,
                slopes.len(),
            ),
        )
        .because(Cause::model_choice(
            "tangential law: anchored spring (the report gives none)",
            "docs/models/compliant-walker.md#tangential-law",
            format!(
                "the dominant multipliers move by up to {worst_mult:.4} between the laws; the \
                 anchored spring's are {table_gap:.4} or more from Table 2.1 at every slope, so \
                 the range {} the report's values",
                if worst_mult >= table_gap {
                    "may span"
                } else {
                    "does not span"
                }
            ),
        ))
        .note(format!(
            "Largest multiplier difference {worst_mult:.2e}; the laws differ in the transverse \
             stiffness of the stance foot, which the multipliers feel and the speed hardly."
        )),
    );
    let c_a = cyc(gamma, 0);
    let c_b = cyc(gamma, 1);
    part.claims.push(
        Claim::check_bound(
            "ch2.compliant_contact.slip_per_step",
            2,
            "Foot slip per step is negligible: largest tangential anchor displacement of a \
             loaded foot on the γ = 0.009 cycle (anchored spring), against 10⁻⁴ m",
            c_a.stride.max_slip,
            1e-4,
            "m",
        )
        .because(Cause::unexplained(
            "slip above 0.03 % of the step; the anchored spring should hold the foot",
        ))
        .note(format!(
            "Bound 10⁻⁴ m = 0.03 % of the hip advance {:.3} m; friction the gait needs \
             max |F_t/F_n| = {:.3} (anchored) / {:.3} (tanh Coulomb, μ = 1, slip {:.2e} m).",
            c_a.stride.hip_advance,
            c_a.stride.max_friction_ratio,
            c_b.stride.max_friction_ratio,
            c_b.stride.max_slip
        )),
    );
    let l = c_a.stride.ledger;
    let ledger_res = l
        .mechanical_residual()
        .abs()
        .max(l.contact_residual().abs())
        / l.dissipated_normal;
    part.claims.push(
        Claim::check_bound(
            "ch2.compliant_contact.ledger_closes",
            2,
            "The energy ledger closes per stride: max(|ΔH − W_n − W_t + D_leg|, |W_n + ΔV_c + \
             D_n|) / D_n on the γ = 0.009 cycle",
            ledger_res,
            1e-6,
            "",
        )
        .because(Cause::unexplained(
            "ledger quadrature on the accepted Radau5 steps",
        ))
        .note(format!(
            "D_n = {:.6} J dissipated in the ground per stride, W_t = {:.2e} J tangential, work \
             of gravity {:.6} J.",
            l.dissipated_normal, l.work_tangential, l.work_gravity
        )),
    );
    // the speed against the ledger: W_g = (M + 2m) g sin γ · d on a periodic gait
    let weight_slope = p.total_mass() * p.gravity * gamma.sin();
    let d_ledger = (l.dissipated_normal + l.dissipated_leg - l.work_tangential) / weight_slope;
    part.claims.push(
        Claim::check_close(
            "ch2.compliant_contact.speed_from_ledger",
            2,
            "Hip advance per stride on the γ = 0.009 cycle against the advance the energy ledger \
             fixes, (D_n + D_leg − W_t) / ((M + 2m) g sin γ)",
            d_ledger,
            c_a.stride.hip_advance,
            "m",
            Tolerance::Rel(1e-6),
        )
        .because(Cause::unexplained(
            "ledger quadrature and fixed-point residual",
        ))
        .note(format!(
            "On a periodic gait every mass advances by the same d, so gravity does (M + 2m) g \
             sin γ · d per stride, all of it lost to the ground, the leg dampers and the \
             tangential contact. Advance {:.6} m (speed {:.4} m/s); the chord between the foot \
             centres, {:.6} m, misses the roll of the arc feet ({:.1} % short).",
            c_a.stride.hip_advance,
            c_a.stride.speed(),
            c_a.stride.step_length,
            100.0 * (1.0 - c_a.stride.step_length / c_a.stride.hip_advance)
        )),
    );

    // convergence to the rigid-contact walker
    let rigid = rigid_fixed_point(gamma).map_err(&e)?;
    let rw = CompassWalker::report_d5_1(gamma).map_err(&e)?;
    let t_rigid = rigid.duration;
    let v_rigid = rigid_advance(&rw, &rigid.z).map_err(&e)? / t_rigid;
    let stiffs: Vec<f64> = ctx.pick(vec![1e6, 1e7], vec![1e6, 3e6, 1e7, 3e7, 1e8]);
    let pr = ctx.progress("compliant K → ∞", stiffs.len() as u64);
    let rows: Vec<glc::Result<Vec<f64>>> = stiffs
        .par_iter()
        .map(|&k| {
            let pk = p.with_contact(HuntCrossley::new(k, 52.0 * k, 1.0)?)?;
            let (_, c) = cycle_of(pk, 10)?;
            pr.inc();
            Ok(vec![
                k,
                c.fixed_point.z[0],
                c.stride.duration,
                c.stride.speed(),
                c.fixed_point.eigenvalues[0].norm(),
                c.fixed_point.eigenvalues[1].norm(),
            ])
        })
        .collect();
    let rows: Vec<Vec<f64>> = rows.into_iter().collect::<glc::Result<_>>().map_err(&e)?;
    let t_err: Vec<f64> = rows.iter().map(|r| (r[2] - t_rigid).abs()).collect();
    let v_err: Vec<f64> = rows.iter().map(|r| (r[3] - v_rigid).abs()).collect();
    let n_dec = t_err.windows(2).filter(|w| w[1] < w[0]).count()
        + v_err.windows(2).filter(|w| w[1] < w[0]).count();
    let last = rows.last().expect("non-empty");
    let conv_note = format!(
        "Period error |T(K) − T_rigid| = [{}] s, speed error [{}] m/s for K = [{}] N/m \
         (T_rigid = {t_rigid:.6} s, v_rigid = {v_rigid:.5} m/s from the hip advance); θ* {:.6} \
         vs {:.6}; |λ₁| {:.4} vs rigid {:.4}, |λ₂| {:.4} vs {:.4}. The multipliers converge \
         slowest (the impact lasts ∝ 1/√K and the trailing foot shares the impulse).",
        t_err
            .iter()
            .map(|v| format!("{v:.2e}"))
            .collect::<Vec<_>>()
            .join(", "),
        v_err
            .iter()
            .map(|v| format!("{v:.2e}"))
            .collect::<Vec<_>>()
            .join(", "),
        stiffs
            .iter()
            .map(|k| format!("{k:.0e}"))
            .collect::<Vec<_>>()
            .join(", "),
        last[1],
        rigid.z[0],
        last[4],
        rigid.eigenvalues[0].norm(),
        last[5],
        rigid.eigenvalues[1].norm(),
    );
    part.claims.push(
        Claim::check(
            "ch2.compliant_contact.converges_to_rigid.monotone",
            2,
            "As K → ∞ (λ/K = 52 s/m fixed) the compliant walker's step period and speed approach \
             the rigid-contact compass walker's monotonically",
            Criterion::all(
                "consecutive stiffness pairs over which the period error and the speed error \
                 both shrink",
                n_dec,
                2 * (rows.len() - 1),
            ),
        )
        .because(Cause::unexplained(
            "the stiffness sweep; a non-monotone error would point at the stride-map accuracy",
        ))
        .note(conv_note),
    );
    part.claims.push(
        Claim::check_bound(
            "ch2.compliant_contact.converges_to_rigid.period",
            2,
            "At the stiffest ground of the sweep the step period is within 0.2 % of the \
             rigid-contact walker's",
            t_err[t_err.len() - 1] / t_rigid,
            2e-3,
            "",
        )
        .because(Cause::unexplained("the stiffness sweep")),
    );

    let svg = Plot::new(
        "Compliant → rigid contact (γ = 0.009)",
        "log10 K (N/m)",
        "log10 |T(K) − T_rigid| (s)",
    )
    .line(
        "period error",
        rows.iter()
            .zip(&t_err)
            .map(|(r, t)| (r[0].log10(), t.max(1e-16).log10()))
            .collect(),
    )
    .render();
    let svg2 = Plot::new(
        "Dissipated fraction of an impact",
        "log10 λ (N·s/m²)",
        "fraction",
    )
    .line(
        "M + m at 0.3 m/s",
        losses.iter().map(|(l, f)| (l.log10(), *f)).collect(),
    )
    .vline(5.2e7f64.log10(), "report λ")
    .render();
    part.figures.push(Figure::new(
        "compliant_contact_convergence",
        None,
        "Left: step-period error of the compliant walker against the rigid-contact compass \
         walker as the ground stiffness grows (λ/K fixed). Right: energy fraction dissipated by \
         a Hunt–Crossley impact against λ — monotone, no maximum at the report's λ.",
        panel(&[svg, svg2], 2),
    ));
    part.tables.push(DataTable::new(
        "compliant_tangential_laws",
        &[
            "gamma",
            "law_0_anchored_1_tanh_2_algebraic",
            "eig1_re",
            "eig1_im",
            "eig2_re",
            "eig2_im",
            "speed_m_per_s",
            "period_s",
            "max_slip_m",
        ],
        law_rows.clone(),
    ));
    part.tables.push(DataTable::new(
        "compliant_contact_convergence",
        &[
            "K_N_per_m",
            "theta_star",
            "period_s",
            "speed_m_per_s",
            "abs_eig1",
            "abs_eig2",
        ],
        rows.clone(),
    ));
    #[derive(serde::Serialize)]
    struct Snap {
        z_stance: f64,
        theta_anchored: f64,
        theta_coulomb: f64,
        period_anchored: f64,
        speed_anchored: f64,
        convergence: Vec<Vec<f64>>,
        tangential_laws: Vec<Vec<f64>>,
    }
    part.snapshots.push(Snapshot::new(
        "ch2_compliant_contact",
        &Snap {
            z_stance,
            theta_anchored: c_a.fixed_point.z[0],
            theta_coulomb: c_b.fixed_point.z[0],
            period_anchored: c_a.stride.duration,
            speed_anchored: c_a.stride.speed(),
            convergence: rows,
            tangential_laws: law_rows,
        },
        6,
    ));
    Ok(part)
}

// ---------------------------------------------------------------------------------------
// Table 2.1, Figures 2.7 and 2.10
// ---------------------------------------------------------------------------------------

fn table_2_1(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch2.compliant_table_2_1";
    let e = err(id);
    let mut part = ChapterPart::new();
    let slopes: Vec<f64> = ctx.pick(vec![0.009, 0.012], TABLE_SLOPES.to_vec());
    let pr = ctx.progress("Table 2.1 compliant", slopes.len() as u64);
    let cycles: Vec<glc::Result<(CompliantWalker, CompliantCycle, glc::FixedPoint)>> = slopes
        .par_iter()
        .map(|&g| {
            let (w, c) = cycle_of(report_walker(g)?, 10)?;
            let r = rigid_fixed_point(g)?;
            pr.inc();
            Ok((w, c, r))
        })
        .collect();
    let cycles: Vec<_> = cycles.into_iter().collect::<glc::Result<_>>().map_err(&e)?;
    let mut rows = Vec::new();
    #[derive(serde::Serialize)]
    struct Row {
        gamma: f64,
        fixed_point: Vec<f64>,
        residual_below_1e9: bool,
        full_eigs: Vec<[f64; 2]>,
        slow_mode_weights: Vec<f64>,
        reduced_eigs: Vec<[f64; 2]>,
        rigid_eigs: Vec<[f64; 2]>,
        period: f64,
        speed: f64,
    }
    let mut snap = Vec::new();
    part.note = "Compliant ground of §2.2.1, rigid legs. Ours: the multipliers of the full 8-D \
                 section map [θ, θ̇, φ̇, z, ż, v_s, δ_st, δ_sw] at equal penetration (sensitivity \
                 Jacobian, Radau5 at 10⁻¹²), by decreasing modulus, compared by real part; the \
                 2 × 2 block on [θ, θ̇] with the other coordinates frozen is listed too (not \
                 multipliers of the gait: freezing the contact state and φ̇ while θ, θ̇ move is \
                 not an invariant reduction). Thirteen charts, sections and grounds are tested in \
                 ch2.compliant_table_2_1_hypotheses and the secant and BDF readings here; none gives the \
                 printed real pairs with λ₂ ≈ −0.0007 (docs/errata/compliant-walker.md)."
        .to_string();
    let unexplained = || {
        Cause::unexplained(
            "the full section map and thirteen charts, sections and grounds \
             (ch2.compliant_table_2_1_hypotheses), secant Jacobians of the [θ, θ̇] map at \
             h = 10⁻²…10⁻⁶ at the report's tolerance 10⁻¹⁰ (Radau5 and BDF), the full map's \
             central-difference multipliers with BDF at 10⁻¹⁰, the rigid-contact walker; none \
             reproduces the printed pairs",
        )
    };
    for (g, (_w, c, r)) in slopes.iter().zip(&cycles) {
        let k = TABLE_SLOPES
            .iter()
            .position(|s| s == g)
            .expect("table slope");
        let gs = format!("{g}");
        let full: Vec<[f64; 2]> = c
            .fixed_point
            .eigenvalues
            .iter()
            .map(|z| [z.re, z.im])
            .collect();
        let red: Vec<[f64; 2]> = c
            .frozen_block
            .eigenvalues
            .iter()
            .map(|z| [z.re, z.im])
            .collect();
        let rig: Vec<[f64; 2]> = r.eigenvalues.iter().map(|z| [z.re, z.im]).collect();
        let fmt = |v: &[[f64; 2]], n: usize| {
            v.iter()
                .take(n)
                .map(|z| fmt_c(nalgebra::Complex::new(z[0], z[1])))
                .collect::<Vec<_>>()
                .join(", ")
        };
        for j in 0..2 {
            let printed = TABLE_PRINTED[k][j];
            let claim = Claim::reproduce(
                format!("ch2.compliant_table_2_1.gamma_{gs}.eig_{}", j + 1),
                2,
                "§2.2.2, Table 2.1",
                format!(
                    "Table 2.1, γ = {gs}: eigenvalue {} of the stride-map Jacobian (compliant \
                     ground, rigid legs)",
                    j + 1
                ),
                printed,
                full[j][0],
                "",
                Tolerance::half_unit(printed).expect("printed number"),
            );
            let claim = if k == 3 {
                claim.because(Cause::erratum(GAMMA_0_018_ERRATUM))
            } else {
                claim.because(unexplained())
            };
            part.claims.push(claim.note(if j == 0 {
                format!(
                    "Full-map multipliers {}; frozen 2 × 2 block {}; rigid-contact walker {}.",
                    fmt(&full, 4),
                    fmt(&red, 2),
                    fmt(&rig, 3),
                )
            } else {
                format!(
                    "Second multiplier {} (the list is on eig_1).",
                    fmt(&full[1..], 1)
                )
            }));
        }
        rows.push(vec![
            *g,
            c.fixed_point.z[0],
            c.fixed_point.z[1],
            c.fixed_point.z[2],
            full[0][0],
            full[0][1],
            full[1][0],
            full[1][1],
            red[0][0],
            red[1][0],
            rig[0][0],
            rig[1][0],
            c.stride.duration,
            c.stride.speed(),
        ]);
        snap.push(Row {
            gamma: *g,
            fixed_point: c.fixed_point.z[..3].to_vec(),
            residual_below_1e9: c.fixed_point.residual <= FP_TOL,
            full_eigs: full.into_iter().take(2).collect(),
            slow_mode_weights: c.modes().modes[0].weights(),
            reduced_eigs: red,
            rigid_eigs: rig.into_iter().take(2).collect(),
            period: c.stride.duration,
            speed: c.stride.speed(),
        });
    }
    // Floquet modes of the full section map: which coordinates the slowest mode moves
    let (floquet_residual, floquet_agreement) =
        super::ch2::floquet_defects(cycles.iter().map(|(_, c, _)| &c.fixed_point));
    part.claims.push(Claim::check_bound(
        "ch2.compliant_table_2_1.floquet_residual",
        2,
        "Floquet modes of the 8-D section map's Jacobians at the Table 2.1 slopes (faer \
         eigenvectors): largest relative residual ‖J v − λ v‖₂ / ‖J‖_F (bound 100 ε, backward \
         stability)",
        floquet_residual,
        super::ch2::FLOQUET_RESIDUAL_BOUND,
        "",
    ));
    part.claims.push(Claim::check_bound(
        "ch2.compliant_table_2_1.floquet_multipliers_agree",
        2,
        "The multipliers of the Floquet modes (faer) equal the gait's multipliers (nalgebra's \
         Schur form of the same Jacobians) at the Table 2.1 slopes: largest |Δλ| / ‖J‖_F \
         (bound 1e-10: condition number × a few ε)",
        floquet_agreement,
        super::ch2::FLOQUET_AGREEMENT_BOUND,
        "",
    ));
    let mode_refs: Vec<(f64, &glc::FloquetModes)> = slopes
        .iter()
        .zip(&cycles)
        .map(|(g, (_, c, _))| (*g, c.modes()))
        .collect();
    part.tables.push(super::ch2::floquet_table(
        "compliant_table_2_1_floquet_modes",
        &mode_refs,
    ));
    let slow: Vec<String> = mode_refs
        .iter()
        .map(|(g, m)| {
            format!(
                "γ = {g}: λ₁ = {} ({})",
                fmt_c(m.modes[0].multiplier),
                super::ch2::mode_weights(m, 0)
            )
        })
        .collect();
    part.note.push_str(&format!(
        " Floquet modes of the full map (eigenvectors; table compliant_table_2_1_floquet_modes): \
         the coordinates the slowest mode (the multiplier of largest modulus) moves, by weight \
         |v_i|² of the unit eigenvector in SI units (θ in rad, rates in rad/s, penetration and \
         anchors in m, their rates in m/s): {}.",
        slow.join("; ")
    ));
    let stable: Vec<(f64, bool)> = slopes
        .iter()
        .zip(&cycles)
        .map(|(g, (_, c, _))| (*g, c.fixed_point.is_stable()))
        .collect();
    let n_pattern = stable.iter().filter(|(g, s)| *s == (*g < 0.0157)).count();
    part.claims.push(
        Claim::statement(
            "ch2.compliant_table_2_1.stability",
            2,
            "§2.2.2",
            "The period-one gait is stable for γ < 0.0157 and not beyond (period-two gaits for \
             0.0157 < γ < 0.022), at the Table 2.1 slopes",
            Criterion::fraction(
                "Table 2.1 slopes where the period-one cycle is stable (spectral radius < 1) \
                 exactly when γ < 0.0157",
                n_pattern,
                stable.len(),
                1.0,
            ),
        )
        .because(Cause::unexplained(
            "the period-one cycle at each Table 2.1 slope",
        ))
        .note(format!(
            "Spectral radius per slope: {}. The table's stable row at γ = 0.018 contradicts this \
             statement (erratum {GAMMA_0_018_ERRATUM}).",
            slopes
                .iter()
                .zip(&cycles)
                .map(|(g, (_, c, _))| format!("{g}: {:.4}", c.fixed_point.spectral_radius()))
                .collect::<Vec<_>>()
                .join(", ")
        )),
    );

    // the secant reading: forward differences of the [θ, θ̇] map (other coordinates frozen at
    // the cycle's) at the report's tolerance, steps h · (0.4, 0.8) (the report's nominal
    // scales of θ and θ̇)
    let hs: Vec<f64> = ctx.pick(vec![1e-3], vec![1e-2, 1e-3, 1e-4, 1e-5, 1e-6]);
    let secant: Vec<glc::Result<Vec<[f64; 4]>>> = hs
        .par_iter()
        .map(|&h| {
            slopes
                .iter()
                .zip(&cycles)
                .map(|(_, (w, c, _))| secant_eigs(w, &c.fixed_point.z, h, &run_opts()))
                .collect()
        })
        .collect();
    let secant: Vec<Vec<[f64; 4]>> = secant.into_iter().collect::<glc::Result<_>>().map_err(&e)?;
    secant_claims(
        &mut part,
        "secant",
        "integration at the report's tolerance 10⁻¹⁰ (Radau5)",
        (&hs, &slopes),
        &secant,
        &unexplained,
    );

    // the BDF reading: the report's integration method at its tolerance, difference Jacobians
    // (central differences of the full map, secants of the
    // [θ, θ̇] map)
    let bdf: Vec<glc::Result<BdfReading>> = cycles
        .par_iter()
        .map(|(w, c, _)| bdf_reading(w, &c.fixed_point.z, &hs))
        .collect();
    let bdf: Vec<BdfReading> = bdf.into_iter().collect::<glc::Result<_>>().map_err(&e)?;
    let mut bdf_rows = Vec::new();
    let mut passed = 0;
    let mut cells = Vec::new();
    for (g, b) in slopes.iter().zip(&bdf) {
        let k = TABLE_SLOPES
            .iter()
            .position(|s| s == g)
            .expect("table slope");
        for j in 0..2 {
            passed += usize::from(
                (b.full[j].re - TABLE_EIGS[k][j]).abs() <= TABLE_TOL
                    && b.full[j].im.abs() <= TABLE_TOL,
            );
        }
        cells.push(format!(
            "γ = {g}: {} (BDF residual ‖S(z*) − z*‖∞ {:.1e})",
            b.full
                .iter()
                .take(3)
                .map(|z| fmt_c(*z))
                .collect::<Vec<_>>()
                .join(", "),
            b.residual
        ));
        bdf_rows.push(vec![
            *g,
            b.residual,
            b.full[0].re,
            b.full[0].im,
            b.full[1].re,
            b.full[1].im,
        ]);
    }
    part.claims.push(
        Claim::statement(
            "ch2.compliant_table_2_1.bdf_full_map",
            2,
            "§2.2.2, Table 2.1",
            "Table 2.1 read as the gait's multipliers computed as the report did: BDF integration \
             at rtol = atol = 10⁻¹⁰ and a central-difference Jacobian of the full section map at \
             the fixed point (the two multipliers of largest modulus)",
            Criterion::fraction(
                "table entries reproduced to the printed four decimals (real part within 5e-5, \
                 imaginary part below 5e-5)",
                passed,
                2 * slopes.len(),
                1.0,
            ),
        )
        .because(unexplained())
        .note(format!(
            "BDF multipliers (three largest): {}. The differences are taken at the Radau5 fixed \
             point z*, which the BDF map moves by the residual shown (its noise level).",
            cells.join("; ")
        )),
    );
    part.tables.push(DataTable::new(
        "compliant_table_2_1_bdf",
        &[
            "gamma", "residual", "eig1_re", "eig1_im", "eig2_re", "eig2_im",
        ],
        bdf_rows,
    ));
    let bdf_secant: Vec<Vec<[f64; 4]>> = (0..hs.len())
        .map(|i| bdf.iter().map(|b| b.secant[i]).collect())
        .collect();
    secant_claims(
        &mut part,
        "bdf_secant",
        "BDF integration at the report's tolerance 10⁻¹⁰",
        (&hs, &slopes),
        &bdf_secant,
        &unexplained,
    );

    // the period-two reading of the row at γ = 0.018: the two-step map of the period-two gait
    if let Some(k18) = slopes.iter().position(|g| *g == 0.018) {
        let (w18, c18, _) = &cycles[k18];
        match period_two_multipliers(w18, c18).map_err(&e)? {
            Some((ev, split)) => {
                for j in 0..2 {
                    let printed = TABLE_PRINTED[3][j];
                    part.claims.push(
                        Claim::reproduce(
                            format!(
                                "ch2.compliant_table_2_1.gamma_0.018.period_two.eig_{}",
                                j + 1
                            ),
                            2,
                            "§2.2.2, Table 2.1",
                            format!(
                                "Table 2.1, γ = 0.018, read as the multipliers of the period-two \
                                 gait (two-step map S²): eigenvalue {}",
                                j + 1
                            ),
                            printed,
                            ev[j].re,
                            "",
                            Tolerance::half_unit(printed).expect("printed number"),
                        )
                        .because(unexplained())
                        .note(if j == 0 {
                            format!(
                                "S² multipliers {}; the two steps of the period-two gait differ \
                                 by {split:.4} rad in θ.",
                                ev.iter()
                                    .take(4)
                                    .map(|z| fmt_c(*z))
                                    .collect::<Vec<_>>()
                                    .join(", ")
                            )
                        } else {
                            "Second S² multiplier by modulus.".to_string()
                        }),
                    );
                }
            }
            None => part.claims.push(Claim::skipped(
                "ch2.compliant_table_2_1.gamma_0.018.period_two.eig_1",
                2,
                "§2.2.2, Table 2.1",
                "Table 2.1, γ = 0.018, read as the multipliers of the period-two gait",
                Some(TABLE_PRINTED[3][0]),
                "",
                "no period-two gait found near the period-one cycle at γ = 0.018",
            )),
        }
    }
    part.tables.push(DataTable::new(
        "compliant_table_2_1",
        &[
            "gamma",
            "theta",
            "theta_dot",
            "phi_dot",
            "eig1_re",
            "eig1_im",
            "eig2_re",
            "eig2_im",
            "reduced_eig1",
            "reduced_eig2",
            "rigid_eig1_re",
            "rigid_eig2_re",
            "period_s",
            "speed_m_per_s",
        ],
        rows,
    ));
    part.snapshots
        .push(Snapshot::new("ch2_compliant_table_2_1", &snap, 5));

    // Figure 2.7: one step on the γ = 0.012 cycle
    let k12 = slopes
        .iter()
        .position(|g| *g == 0.012)
        .expect("0.012 in both modes");
    let (w12, c12, _) = &cycles[k12];
    let map = CompliantMap::full(w12, fp_opts().with_record(true));
    let CompliantOutcome::Step(s) = map.stride(&c12.fixed_point.z).map_err(&e)? else {
        return Err(HarnessError::experiment(id, "cycle stride failed"));
    };
    let th: Vec<(f64, f64)> = s.samples.iter().map(|(t, x)| (*t, x[2])).collect();
    let ph: Vec<(f64, f64)> = s.samples.iter().map(|(t, x)| (*t, x[2] - x[3])).collect();
    let thp: Vec<(f64, f64)> = s.samples.iter().map(|(_, x)| (x[2], x[8])).collect();
    let php: Vec<(f64, f64)> = s
        .samples
        .iter()
        .map(|(_, x)| (x[2] - x[3], x[8] - x[9]))
        .collect();
    let t_lo = s.liftoff.as_ref().map_or(0.0, |l| l.0);
    let svgs = vec![
        Plot::new("θ over a step", "t (s)", "θ (rad)")
            .line("θ", th)
            .vline(0.0, "swap")
            .vline(s.duration, "swap")
            .vline(t_lo, "lift-off")
            .render(),
        Plot::new("φ over a step", "t (s)", "φ (rad)")
            .line("φ", ph)
            .vline(0.0, "swap")
            .vline(s.duration, "swap")
            .render(),
        Plot::new("θ phase plot", "θ (rad)", "θ̇ (rad/s)")
            .line("cycle", thp)
            .render(),
        Plot::new("φ phase plot", "φ (rad)", "φ̇ (rad/s)")
            .line("cycle", php)
            .render(),
    ];
    part.figures.push(Figure::new(
        "fig_2_7_compliant_limit_cycle",
        Some("2.7"),
        "Limit cycle at γ = 0.012 with the compliant ground (K = 1e6 N/m, λ = 5.2e7 N·s/m²), \
         rigid legs: θ and φ over one step (section to section, legs swapped at t = 0 and T), \
         and the phase plots. The trailing foot lifts off ≈ 0.5 ms after the section.",
        panel(&svgs, 2),
    ));
    let ratios: Vec<(f64, f64)> = slopes
        .iter()
        .zip(&cycles)
        .map(|(g, (_, c, _))| (*g, (c.fixed_point.z[2] / c.fixed_point.z[1]).abs()))
        .collect();
    let n_small = ratios.iter().filter(|r| r.1 <= 0.1).count();
    part.claims.push(
        Claim::statement(
            "ch2.compliant_table_2_1.phi_dot_small_at_section",
            2,
            "§2.2.2",
            "At the section both feet are in contact, so the legs cannot move relative to each \
             other: φ̇ ≈ 0",
            Criterion::fraction(
                "Table 2.1 slopes where |φ̇| at the section is at most 10 % of |θ̇| (≈ 0 read as \
                 one order of magnitude below the stance rate)",
                n_small,
                ratios.len(),
                1.0,
            ),
        )
        .because(Cause::unexplained(
            "the cycle's section state at each slope",
        ))
        .note(format!(
            "|φ̇/θ̇| at the section per slope: {}; small but not zero, so the report's reduction \
             to [θ, θ̇] is approximate.",
            ratios
                .iter()
                .map(|(g, r)| format!("{g}: {r:.3}"))
                .collect::<Vec<_>>()
                .join(", ")
        )),
    );

    // Figure 2.10: H over ten steps at γ = 0.012 from a perturbed start
    let mut start = SectionCoords { walker: w12 }.lift(&c12.fixed_point.z);
    start.x[8] *= 1.02;
    let opts = fp_opts().with_record(true);
    let mut h_pts = Vec::new();
    let (mut t0, mut h0) = (0.0, 0.0);
    let mut per_step = Vec::new();
    let ten = glc::walk(&CompliantMap::full(w12, opts), &start, 10, |_| 0.0).map_err(&e)?;
    for s in &ten.strides {
        let hs = s.ledger.h_start;
        for (t, x) in s.samples.iter().step_by(4) {
            h_pts.push((t0 + t, h0 + w12.energy(x) - hs));
        }
        per_step.push(-(s.ledger.work_normal + s.ledger.work_tangential));
        h0 += s.ledger.h_end - hs;
        t0 += s.duration;
    }
    part.figures.push(Figure::new(
        "fig_2_10_compliant_energy",
        Some("2.10"),
        "Total energy H = T + V of the walker over ten steps at γ = 0.012 (start 2 % faster than \
         the cycle), relative to the start: constant during the swing, dropping at each impact \
         by ∫F_n v dt (the report's caption says 0.0012 rad, its text 0.012).",
        Plot::new("H over ten steps", "t (s)", "H − H₀ (J)")
            .line("H", h_pts)
            .render(),
    ));
    let n_drop = per_step.iter().filter(|d| **d > 0.0).count();
    part.claims.push(
        Claim::statement(
            "ch2.compliant_table_2_1.energy_drops_at_impacts",
            2,
            "§2.2.2, Fig. 2.10",
            "At each impact the total energy H drops by the impact loss ΔH = ∫F_n v dt (ten \
             steps at γ = 0.012)",
            Criterion::all(
                "steps of the ten-step walk whose contact work ∫F_n v dt removes energy",
                n_drop,
                10,
            ),
        )
        .because(Cause::unexplained(
            "the ten-step walk from a start 2 % faster than the cycle",
        ))
        .note(format!(
            "Energy lost to the contact per step: {} J.",
            fmt_list(&per_step, 4)
        )),
    );
    Ok(part)
}

// ---------------------------------------------------------------------------------------
// Figures 2.9 and 2.11: step-down and trends over the slope
// ---------------------------------------------------------------------------------------

/// Result of the step-down scan of one walker.
/// Largest number of strides of the unperturbed walk that settles a convergence centre.
const SETTLE_STRIDES: usize = 60;
/// Stride-to-stride change in (θ, θ̇) below which the unperturbed walk has settled (rad,
/// rad/s): 1 % of [`CONV_TOL`], so the settled centre is well inside the convergence ball.
const SETTLE_TOL: f64 = 1e-8;

/// The convergence centre of trials run with [`run_opts`]: the fixed point `z` (found with
/// [`fp_opts`]) walked unperturbed with the trial options until it settles.
///
/// The stride map at rtol = 10⁻¹⁰ has its own fixed point; with compliant legs it lies up to
/// ≈ 2·10⁻⁵ from the 10⁻¹² one (measured at γ = 0.009, K = 136), far outside [`CONV_TOL`]:
/// trials measured against the 10⁻¹² point then never "converge" and a robust walker scores 0.
/// Falls back to `z` if the walk fails or does not settle.
fn settled_centre(w: &CompliantWalker, z: &[f64]) -> glc::Result<Vec<f64>> {
    let settle = glc::SettleOptions {
        max_strides: SETTLE_STRIDES,
        tol: SETTLE_TOL,
    };
    Ok(glc::settle(&CompliantMap::full(w, run_opts()), z, &settle)?.unwrap_or_else(|| z.to_vec()))
}

/// Step-down trials from the orbit point `centers[0]` over `heights` (m, increasing); with
/// `stop_at_first_failure` the scan ends at the first failure (continuous robustness only).
/// A single centre (period-one cycle) is first settled with the trial options
/// ([`settled_centre`]).
fn scan_step_down(
    w: &CompliantWalker,
    centers: &[Vec<f64>],
    heights: &[f64],
    stop_at_first_failure: bool,
) -> glc::Result<glc::StepDownScan> {
    let settled;
    let centers = if centers.len() == 1 {
        settled = vec![settled_centre(w, &centers[0])?];
        &settled[..]
    } else {
        centers
    };
    let map = CompliantMap::full(w, run_opts());
    glc::step_down_scan(
        &map,
        centers,
        heights,
        &trial_criterion(w),
        stop_at_first_failure,
    )
}

/// Period of the attractor near the period-one fixed point and the orbit points.
fn attractor(w: &CompliantWalker, c: &CompliantCycle) -> glc::Result<(usize, Vec<Vec<f64>>)> {
    if c.fixed_point.is_stable() {
        return Ok((1, vec![c.fixed_point.z.clone()]));
    }
    let map = CompliantMap::full(w, run_opts());
    let mut z0 = c.fixed_point.z.clone();
    z0[0] += 1e-4;
    Ok(
        match detect_period(&map, &z0, &glc::PeriodOptions::default())? {
            Periodicity::Period { p, points } => (p, points),
            Periodicity::Aperiodic { points } => (0, points),
            Periodicity::Failed { .. } => (0, Vec::new()),
        },
    )
}

struct SlopeResult {
    gamma: f64,
    period: usize,
    orbit_theta: Vec<f64>,
    speed: f64,
    dissipated: f64,
    gravity_work: f64,
    scan: Option<glc::StepDownScan>,
}

fn slope_result(gamma: f64, heights: &[f64], stop: bool) -> glc::Result<SlopeResult> {
    let (w, c) = cycle_of(report_walker(gamma)?, 3)?;
    let (period, orbit) = attractor(&w, &c)?;
    let scan = if orbit.is_empty() {
        None
    } else {
        Some(scan_step_down(&w, &orbit, heights, stop)?)
    };
    Ok(SlopeResult {
        gamma,
        period,
        orbit_theta: orbit.iter().map(|z| z[0]).collect(),
        speed: c.stride.speed(),
        dissipated: c.stride.ledger.dissipated_normal,
        gravity_work: c.stride.ledger.work_gravity,
        scan,
    })
}

/// Slope of the period doubling of the compliant walker between `lo` (stable period-one
/// cycle) and `hi` (unstable): bisection on the sign of 1 − spectral radius of the full section
/// map, eight halvings of the 0.001-rad grid step (≈ 4·10⁻⁶ rad).
fn flip_slope(lo: f64, hi: f64) -> glc::Result<f64> {
    glc::bisect_transition(lo, hi, 8, |mid| {
        Ok(match cycle_of(report_walker(mid)?, 3) {
            Ok((_, c)) => c.fixed_point.is_stable(),
            Err(glc::Error::TrajectoryFailed { .. } | glc::Error::NoConvergence { .. }) => false,
            Err(x) => return Err(x),
        })
    })
}

fn heights(ctx: &Ctx) -> Vec<f64> {
    ctx.pick(
        vec![0.5e-3, 1e-3, 2e-3],
        (1..=32).map(|k| 0.25e-3 * k as f64).collect(),
    )
}

fn step_down(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch2.compliant_step_down";
    let e = err(id);
    let mut part = ChapterPart::new();
    let slopes: Vec<f64> = ctx.pick(
        vec![0.009, 0.012],
        (2..=22).map(|k| 0.001 * k as f64).collect(),
    );
    let hs = heights(ctx);
    let pr = ctx.progress("compliant step-down vs slope", slopes.len() as u64);
    let res: Vec<glc::Result<SlopeResult>> = slopes
        .par_iter()
        .map(|&g| {
            let r = slope_result(g, &hs, false);
            pr.inc();
            r
        })
        .collect();
    let res: Vec<SlopeResult> = res.into_iter().collect::<glc::Result<_>>().map_err(&e)?;
    let mut rows = Vec::new();
    let mut dots = Vec::new();
    let mut bif = Vec::new();
    for r in &res {
        for t in &r.orbit_theta {
            bif.push((r.gamma, *t));
        }
        if let Some(s) = &r.scan {
            for (h, ok) in hs.iter().zip(&s.recovered) {
                if *ok {
                    dots.push((r.gamma, h * 1e3));
                }
            }
        }
        rows.push(vec![
            r.gamma,
            r.period as f64,
            r.speed,
            r.dissipated,
            r.gravity_work,
            r.scan.as_ref().map_or(f64::NAN, |s| s.continuous),
            r.scan
                .as_ref()
                .map_or(0.0, |s| s.recovered.iter().filter(|b| **b).count() as f64),
        ]);
    }
    part.note = format!(
        "Compliant ground of §2.2.1, rigid legs, slopes 0.001-rad apart; step-down heights \
         {} mm; a trial recovers if within {CONV_TOL:.0e} of the attractor (rad, rad/s) in at most \
         {MAX_STEPS} strides; attractor period from the walk off the period-one cycle. Speed: \
         hip advance per stride over the stride time.",
        if ctx.quick {
            "0.5, 1, 2"
        } else {
            "0.25…8 in steps of 0.25"
        }
    );
    let periods = res
        .iter()
        .map(|r| format!("{:.3}: {}", r.gamma, r.period))
        .collect::<Vec<_>>()
        .join(", ");
    let first_p2 = res.iter().position(|r| r.period != 1);
    match first_p2 {
        Some(i) if !ctx.quick && i > 0 => {
            let flip = flip_slope(res[i - 1].gamma, res[i].gamma).map_err(&e)?;
            part.claims.push(
                Claim::reproduce(
                    "ch2.compliant_step_down.period_doubling_slope",
                    2,
                    "§2.2.2",
                    "Period-one gaits for 0 < γ < 0.0157, period-two beyond: the slope of the \
                     period doubling (compliant ground)",
                    "0.0157",
                    flip,
                    "rad",
                    Tolerance::half_unit("0.0157").expect("printed number"),
                )
                .because(Cause::unexplained(
                    "the flip of the full 8-D section map located by bisection on γ (dominant \
                     multiplier through −1) between the last period-one and the first \
                     period-two slope of the grid; the rigid-contact walker flips at 0.01673",
                ))
                .note(format!(
                    "Flip slope {flip:.5} rad (bisection to 4·10⁻⁶ rad); attractor period per \
                     slope (0: none found): {periods}."
                )),
            );
        }
        _ => part.claims.push(Claim::skipped(
            "ch2.compliant_step_down.period_doubling_slope",
            2,
            "§2.2.2",
            "Period-one gaits for 0 < γ < 0.0157, period-two beyond: the slope of the period \
             doubling (compliant ground)",
            Some("0.0157"),
            "rad",
            if ctx.quick {
                "quick mode: two slopes, no period doubling in range"
            } else {
                "no period doubling on the slope grid"
            },
        )),
    }
    // stable limit cycle over 0 < γ < 0.022 (period-one or period-two)
    let n_stable = res.iter().filter(|r| matches!(r.period, 1 | 2)).count();
    part.claims.push(
        Claim::statement(
            "ch2.compliant_step_down.stable_range",
            2,
            "§2.2.2",
            "There is a stable limit cycle (period-one or period-two) for the whole range \
             0 < γ < 0.022",
            Criterion::fraction(
                "slopes of the grid with a stable period-one or period-two attractor",
                n_stable,
                res.len(),
                1.0,
            ),
        )
        .because(Cause::unexplained(
            "the attractor search at every slope of the grid",
        ))
        .note(format!(
            "Attractor period per slope (0: none found): {periods}."
        )),
    );
    let p2_range: Vec<&SlopeResult> = res
        .iter()
        .filter(|r| r.gamma > 0.0157 && r.gamma < 0.022)
        .collect();
    if p2_range.is_empty() {
        part.claims.push(Claim::skipped(
            "ch2.compliant_step_down.period_two_range",
            2,
            "§2.2.2",
            "The gait is period-two for 0.0157 < γ < 0.022",
            None,
            "",
            "quick mode: no slope in 0.0157…0.022",
        ));
    } else {
        part.claims.push(
            Claim::statement(
                "ch2.compliant_step_down.period_two_range",
                2,
                "§2.2.2",
                "The gait is period-two for 0.0157 < γ < 0.022",
                Criterion::fraction(
                    "grid slopes in (0.0157, 0.022) whose attractor has period two",
                    p2_range.iter().filter(|r| r.period == 2).count(),
                    p2_range.len(),
                    1.0,
                ),
            )
            .because(Cause::unexplained(
                "the attractor search at every slope of the grid (periods up to 8)",
            )),
        );
    }
    let p1: Vec<&SlopeResult> = res
        .iter()
        .filter(|r| r.period == 1 && r.gamma <= 0.0125)
        .collect();
    let robust: Vec<f64> = p1
        .iter()
        .map(|r| r.scan.as_ref().map_or(0.0, |s| s.continuous))
        .collect();
    let incr = |v: &[f64]| v.windows(2).filter(|w| w[1] >= w[0]).count();
    let strict = |v: &[f64]| v.windows(2).filter(|w| w[1] > w[0]).count();
    let n_pairs = robust.len().saturating_sub(1);
    part.claims.push(
        Claim::statement(
            "ch2.compliant_step_down.grows_with_slope",
            2,
            "§2.2.2, Fig. 2.9",
            "Step-down robustness improves with the slope for 0 < γ < 0.012 (period-one gaits)",
            Criterion::fraction(
                "consecutive period-one slope pairs up to 0.012 over which the continuous \
                 step-down limit does not decrease (a trend: threshold 3/4, fixed before the \
                 run, for the 0.25-mm resolution of the heights)",
                incr(&robust),
                n_pairs,
                0.75,
            ),
        )
        .because(Cause::unexplained(
            "the step-down scan at every period-one slope",
        ))
        .note(format!(
            "Continuous step-down limit per slope ({}): {} mm.",
            p1.iter()
                .map(|r| format!("{:.3}", r.gamma))
                .collect::<Vec<_>>()
                .join(", "),
            fmt_list(&robust.iter().map(|h| h * 1e3).collect::<Vec<_>>(), 2)
        )),
    );
    let above: Vec<&SlopeResult> = res.iter().filter(|r| r.gamma > 0.012).collect();
    let chaotic: Vec<f64> = above
        .iter()
        .filter(|r| {
            r.scan.as_ref().is_some_and(|s| {
                let first_fail = s.recovered.iter().position(|b| !b);
                first_fail.is_some_and(|k| s.recovered[k..].iter().any(|b| *b))
            })
        })
        .map(|r| r.gamma)
        .collect();
    if above.is_empty() {
        part.claims.push(Claim::skipped(
            "ch2.compliant_step_down.chaotic_robustness",
            2,
            "§2.2.2, Fig. 2.9",
            "For γ > 0.012 (mainly period-two) the walker may handle bigger step-downs but fail \
             smaller ones",
            None,
            "",
            "quick mode: no slope above 0.012",
        ));
    } else {
        part.claims.push(
            Claim::statement(
                "ch2.compliant_step_down.chaotic_robustness",
                2,
                "§2.2.2, Fig. 2.9",
                "For γ > 0.012 (mainly period-two) the walker may handle bigger step-downs but \
                 fail smaller ones",
                Criterion::at_least(
                    "slopes above 0.012 whose recovered heights are not contiguous (\"may\": at \
                     least one)",
                    chaotic.len() as f64,
                    1.0,
                ),
            )
            .because(Cause::unexplained(
                "the step-down scan at every slope above 0.012",
            ))
            .note(format!(
                "Non-contiguous slopes: {}.",
                if chaotic.is_empty() {
                    "none".to_string()
                } else {
                    fmt_list(&chaotic, 3)
                }
            )),
        );
    }
    let trend: Vec<&SlopeResult> = res
        .iter()
        .filter(|r| r.period == 1 && (0.004..=0.0145).contains(&r.gamma))
        .collect();
    let sp: Vec<f64> = trend.iter().map(|r| r.speed).collect();
    let dh: Vec<f64> = trend.iter().map(|r| r.dissipated).collect();
    let rb: Vec<f64> = trend
        .iter()
        .map(|r| r.scan.as_ref().map_or(0.0, |s| s.continuous))
        .collect();
    let np = sp.len().saturating_sub(1);
    let trend_note = format!(
        "Over γ = {}: speed {} m/s, ΔH {} J, step-down {} mm.",
        trend
            .iter()
            .map(|r| format!("{:.3}", r.gamma))
            .collect::<Vec<_>>()
            .join(", "),
        fmt_list(&sp, 4),
        fmt_list(&dh, 4),
        fmt_list(&rb.iter().map(|h| h * 1e3).collect::<Vec<_>>(), 2)
    );
    for (suffix, what, n, thr, note) in [
        (
            "speed",
            "the speed increases with the slope",
            strict(&sp),
            1.0,
            trend_note.clone(),
        ),
        (
            "dissipation",
            "the energy dissipated per step increases with the slope",
            strict(&dh),
            1.0,
            String::new(),
        ),
        (
            "robustness",
            "the step-down robustness does not decrease with the slope (a trend: 3/4 of the \
             pairs, for the 0.25-mm resolution)",
            incr(&rb),
            0.75,
            String::new(),
        ),
    ] {
        part.claims.push(
            Claim::statement(
                format!("ch2.compliant_fig_2_11.trends.{suffix}"),
                2,
                "§2.2.2, Fig. 2.11",
                format!(
                    "Over the period-one slopes 0.004…0.014 rad {what} (\"a steeper slope implies \
                     more dissipated energy, higher velocity and more robustness\")"
                ),
                Criterion::fraction("consecutive slope pairs where it holds", n, np, thr),
            )
            .because(Cause::unexplained(
                "the period-one cycles of the slope grid",
            ))
            .note(note),
        );
    }
    part.figures.push(Figure::new(
        "fig_2_9_compliant_step_down",
        Some("2.9"),
        "Step-down experiment with the compliant ground: a dot at (γ, h) if the walker on slope \
         γ recovered its gait (within 1e-6 of the cycle in ≤ 50 steps) after one step down of \
         height h; right: the attractor θ at the section (bifurcation diagram).",
        panel(
            &[
                Plot::new("Step-down recovered", "γ (rad)", "h (mm)")
                    .scatter("recovered", dots)
                    .render(),
                Plot::new("Attractor at the section", "γ (rad)", "θ (rad)")
                    .scatter("orbit points", bif)
                    .vline(0.0157, "report 0.0157")
                    .render(),
            ],
            2,
        ),
    ));
    part.figures.push(Figure::new(
        "fig_2_11_compliant_trends",
        Some("2.11"),
        "Speed, step-down robustness and energy dissipated in the ground per step over the \
         slope (period-one gaits, compliant ground).",
        panel(
            &[
                Plot::new("Speed", "γ (rad)", "v (m/s)")
                    .line("speed", trend.iter().map(|r| (r.gamma, r.speed)).collect())
                    .render(),
                Plot::new("Robustness", "γ (rad)", "step-down (mm)")
                    .line(
                        "h",
                        trend
                            .iter()
                            .zip(&rb)
                            .map(|(r, h)| (r.gamma, h * 1e3))
                            .collect(),
                    )
                    .render(),
                Plot::new("Dissipated per step", "γ (rad)", "ΔH (J)")
                    .line(
                        "ΔH",
                        trend.iter().map(|r| (r.gamma, r.dissipated)).collect(),
                    )
                    .render(),
            ],
            3,
        ),
    ));
    part.tables.push(DataTable::new(
        "compliant_step_down",
        &[
            "gamma",
            "period",
            "speed_m_per_s",
            "dissipated_J",
            "gravity_work_J",
            "step_down_continuous_m",
            "recovered_heights",
        ],
        rows.clone(),
    ));
    part.snapshots
        .push(Snapshot::new("ch2_compliant_step_down", &rows, 4));
    Ok(part)
}

// ---------------------------------------------------------------------------------------
// Figure 2.8: basins
// ---------------------------------------------------------------------------------------

fn basin(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch2.compliant_basin";
    let e = err(id);
    let mut part = ChapterPart::new();
    let n = ctx.pick(4, 60);
    // deviations scaled by θ = 0.4 and θ̇ = 0.8 (report)
    let range = 0.075;
    let mut svgs = Vec::new();
    let mut snaps = Vec::new();
    for gamma in [0.007, 0.012] {
        let (w, c) = cycle_of(report_walker(gamma).map_err(&e)?, 10).map_err(&e)?;
        let lo = c
            .stride
            .liftoff
            .clone()
            .ok_or_else(|| HarnessError::experiment(id, "no lift-off on the cycle"))?
            .1;
        let centre = [c.fixed_point.z[0], lo[8], lo[8] - lo[9]];
        let centers = vec![c.fixed_point.z.clone()];
        let coords = SectionCoords { walker: &w };
        let grid = glc::BasinGrid {
            axes: [0, 1],
            ranges: [[-range, range], [-range, range]],
            counts: [n, n],
        };
        let axis: Vec<f64> = (0..n).map(|k| grid.deviation(k, 0)[0]).collect();
        let pr = ctx.progress(&format!("compliant basin γ = {gamma}"), (n * n) as u64);
        let map = CompliantMap::full(&w, run_opts());
        let cells = glc::basin_of_starts(
            &map,
            &grid,
            |d| {
                let z = [centre[0] + 0.4 * d[0], centre[1] + 0.8 * d[1], centre[2]];
                Ok(coords.lift(&seed_from_rigid(&w, &z)))
            },
            &centers,
            &BasinCriterion::first_entry(MAX_STEPS, CONV_TOL),
            &|| pr.inc(),
        )
        .map_err(&e)?;
        let inside = cells.iter().filter(|c| c.inside).count();
        let grid: Vec<Vec<f64>> = (0..n)
            .map(|j| {
                (0..n)
                    .map(|i| f64::from(u8::from(cells[j * n + i].inside)))
                    .collect()
            })
            .collect();
        svgs.push(
            Heatmap::new(
                &format!("Basin γ = {gamma}"),
                "Δθ / 0.4",
                "Δθ̇ / 0.8",
                axis.clone(),
                axis.clone(),
                grid,
            )
            .categories(&[(0.0, "fails", "#dddddd"), (1.0, "converges", "#1f77b4")])
            .render(),
        );
        snaps.push((gamma, inside, n * n));
        let frac = inside as f64 / (n * n) as f64;
        // cells whose point reflection through the grid centre has the other outcome
        let mirror = (0..n * n)
            .filter(|&k| {
                let (i, j) = (k % n, k / n);
                cells[k].inside != cells[(n - 1 - j) * n + (n - 1 - i)].inside
            })
            .count();
        part.claims.push(
            Claim::statement(
                format!("ch2.compliant_basin.gamma_{gamma}.narrow"),
                2,
                "§2.2.2, Fig. 2.8",
                format!(
                    "The basin of attraction at γ = {gamma} is narrow: less than half of the \
                     window Δθ/0.4, Δθ̇/0.8 ∈ [−{range}, {range}] converges (the report gives no \
                     number; half the window fixed before the run)"
                ),
                Criterion::below(
                    "fraction of the grid that converges to the cycle",
                    frac,
                    0.5,
                ),
            )
            .because(Cause::unexplained("the basin grid at the report's scaling"))
            .note(format!(
                "{inside} of {n} × {n} initial conditions converge."
            )),
        );
        part.claims.push(
            Claim::statement(
                format!("ch2.compliant_basin.gamma_{gamma}.asymmetric"),
                2,
                "§2.2.2, Fig. 2.8",
                format!(
                    "The basin of attraction at γ = {gamma} does not have a simple symmetric \
                     shape about the fixed point"
                ),
                Criterion::above(
                    "fraction of grid cells whose point reflection through the centre has the \
                     other outcome",
                    mirror as f64 / (n * n) as f64,
                    0.0,
                ),
            )
            .because(Cause::unexplained("the basin grid at the report's scaling")),
        );
    }
    part.note = format!(
        "Grid {n} × {n} of Δθ/0.4, Δθ̇/0.8 ∈ [−0.075, 0.075] around the post-impact state (θ*, θ̇ \
         and φ̇ at the trailing foot's lift-off) with the contact at rest \
         (docs/models/compliant-walker.md); a cell converges once within {CONV_TOL:.0e} of the \
         cycle (rad, rad/s) in at most {MAX_STEPS} strides \
         (docs/models/compliant-walker-numerics.md)."
    );
    part.figures.push(Figure::new(
        "fig_2_8_compliant_basins",
        Some("2.8"),
        "Basins of attraction with the compliant ground at γ = 0.007 (left) and 0.012 (right): \
         deviations from the post-impact state scaled by θ = 0.4 and θ̇ = 0.8; blue: converges to \
         the cycle within 50 steps.",
        panel(&svgs, 2),
    ));
    part.snapshots
        .push(Snapshot::new("ch2_compliant_basin", &snaps, 6));
    Ok(part)
}

// ---------------------------------------------------------------------------------------
// §2.2.3: compliant legs
// ---------------------------------------------------------------------------------------

struct LegResult {
    k: f64,
    speed: f64,
    dissipated: f64,
    gravity_work: f64,
    robustness: f64,
}

fn legs(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch2.compliant_legs";
    let e = err(id);
    let mut part = ChapterPart::new();
    let gamma = 0.009;
    let zeta = 0.15;
    let base = report_walker(gamma).map_err(&e)?;
    let (m, mt) = (base.foot_mass, base.hip_mass + base.foot_mass);
    let ratio = (m / mt).sqrt();
    part.note = format!(
        "Compliant legs at γ = {gamma}, ζ_st = {zeta} (the report's §2.2.3 values) on the \
         compliant ground; rigid-leg reference on the same ground over γ = 0.005…0.012. \
         Step-down heights 0.25 mm apart up to the first failure; a trial converges within \
         {CONV_TOL_LEGS:.0e} of the cycle settled with the trial tolerance \
         (docs/models/compliant-walker.md). Speed: hip advance per stride over the stride time."
    );
    part.claims.push(
        Claim::reproduce(
            "ch2.compliant_legs.zeta_ratio",
            2,
            "§2.2.3, (2.5)",
            "ζ_st = √(m/(M+m)) ζ_sw ≈ 0.18 ζ_sw",
            "0.18",
            ratio,
            "",
            Tolerance::half_unit("0.18").expect("printed number"),
        )
        .because(Cause::unexplained("√(m/(M+m)) with the report's masses"))
        .note(format!("√(0.1/3.1) = {ratio:.4}.")),
    );
    part.claims.push(
        Claim::reproduce(
            "ch2.compliant_legs.zeta_window",
            2,
            "§2.2.3",
            "ζ_sw > 0.7 and ζ_st < 1 restrict 0.13 < ζ_st < 1: the lower end 0.7 √(m/(M+m))",
            "0.13",
            0.7 * ratio,
            "",
            Tolerance::half_unit("0.13").expect("printed number"),
        )
        .because(Cause::unexplained(
            "0.7 √(m/(M+m)) with the report's masses",
        ))
        .note(format!("0.7 · {ratio:.4} = {:.4}.", 0.7 * ratio)),
    );
    let ks: Vec<f64> = ctx.pick(
        vec![68.0, 180.0],
        vec![
            17.0, 25.0, 34.0, 51.0, 68.0, 85.0, 102.0, 136.0, 180.0, 226.0,
        ],
    );
    let rigid_slopes: Vec<f64> = ctx.pick(
        vec![0.009, 0.012],
        (5..=12).map(|k| 0.001 * k as f64).collect(),
    );
    let hs = heights(ctx);
    let pr = ctx.progress("compliant legs", (ks.len() + rigid_slopes.len()) as u64);
    let leg_res: Vec<glc::Result<Option<LegResult>>> = ks
        .par_iter()
        .map(|&k| {
            let p = base.with_compliant_legs(k, zeta)?;
            let out = match cycle_of(p, 30) {
                Ok((w, c)) if c.fixed_point.is_stable() => {
                    let s = scan_step_down(&w, std::slice::from_ref(&c.fixed_point.z), &hs, true)?;
                    Some(LegResult {
                        k,
                        speed: c.stride.speed(),
                        dissipated: c.stride.ledger.dissipated_normal,
                        gravity_work: c.stride.ledger.work_gravity,
                        robustness: s.continuous,
                    })
                }
                Ok(_)
                | Err(glc::Error::TrajectoryFailed { .. } | glc::Error::NoConvergence { .. }) => {
                    None
                }
                Err(x) => return Err(x),
            };
            pr.inc();
            Ok(out)
        })
        .collect();
    let leg_res: Vec<Option<LegResult>> = leg_res
        .into_iter()
        .collect::<glc::Result<_>>()
        .map_err(&e)?;
    let rig_res: Vec<glc::Result<SlopeResult>> = rigid_slopes
        .par_iter()
        .map(|&g| {
            let r = slope_result(g, &hs, true);
            pr.inc();
            r
        })
        .collect();
    let rig_res: Vec<SlopeResult> = rig_res
        .into_iter()
        .collect::<glc::Result<_>>()
        .map_err(&e)?;
    let rig_at = |g: f64| {
        rig_res
            .iter()
            .find(|r| (r.gamma - g).abs() < 1e-12)
            .expect("slope in grid")
    };
    let r9 = rig_at(0.009);
    let r12 = rig_at(0.012);
    let rob = |r: &SlopeResult| r.scan.as_ref().map_or(0.0, |s| s.continuous);
    let ok: Vec<&LegResult> = leg_res.iter().flatten().collect();
    let stable_ks = fmt_list(&ok.iter().map(|r| r.k).collect::<Vec<_>>(), 0);
    let grid_note = format!(
        "K grid {}; stable cycles at K = {stable_ks}; rigid legs at γ = 0.009: speed {:.4} m/s, \
         step-down {:.2} mm.",
        fmt_list(&ks, 0),
        r9.speed,
        rob(r9) * 1e3
    );
    // "for stiffness larger than K₀" read as: on the grid, the property holds exactly at K > K₀
    // (an unstable K has neither)
    let threshold_claim = |cid: &str, what: &str, k0: f64, f: &dyn Fn(&LegResult) -> bool| {
        let n = ks
            .iter()
            .zip(&leg_res)
            .filter(|(k, r)| r.as_ref().is_some_and(f) == (**k > k0))
            .count();
        let n_ge = ks
            .iter()
            .zip(&leg_res)
            .filter(|(k, r)| r.as_ref().is_some_and(f) == (**k >= k0))
            .count();
        Claim::statement(
            cid,
            2,
            "§2.2.3, Fig. 2.14",
            what,
            Criterion::fraction(
                format!("grid stiffnesses where it holds exactly when K > {k0}"),
                n,
                ks.len(),
                1.0,
            ),
        )
        .note(format!(
            "Read as K ≥ {k0} (the report's grid may include {k0} in \"larger than\"): {n_ge} of {} \
             grid stiffnesses agree.",
            ks.len()
        ))
        .because(Cause::unexplained(
            "the stable cycles of the K grid and their continuous step-down limits",
        ))
    };
    let with_k = |f: &dyn Fn(&LegResult) -> f64| {
        ok.iter()
            .map(|r| format!("{}: {:.4}", r.k, f(r)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let k_rob_note = format!(
        "Step-down limit per stable K (mm): {}. {grid_note}",
        with_k(&|r| r.robustness * 1e3)
    );
    let k_fast_note = format!("Speed per stable K (m/s): {}.", with_k(&|r| r.speed));
    if ctx.quick {
        for (cid, what) in [
            (
                "ch2.compliant_legs.robust_beyond_k",
                "Compliant legs (γ = 0.009) are more robust than rigid legs on the same slope \
                 for K > 102",
            ),
            (
                "ch2.compliant_legs.faster_beyond_k",
                "Compliant legs (γ = 0.009) walk faster than rigid legs on the same slope for \
                 K > 68",
            ),
        ] {
            part.claims.push(Claim::skipped(
                cid,
                2,
                "§2.2.3, Fig. 2.14",
                what,
                None,
                "",
                "quick mode: two stiffnesses",
            ));
        }
    } else {
        part.claims.push(
            threshold_claim(
                "ch2.compliant_legs.robust_beyond_k",
                "Compliant legs (γ = 0.009) are more robust than rigid legs on the same slope \
                 for K > 102",
                102.0,
                &|r| r.robustness > rob(r9),
            )
            .note_append(k_rob_note),
        );
        part.claims.push(
            threshold_claim(
                "ch2.compliant_legs.faster_beyond_k",
                "Compliant legs (γ = 0.009) walk faster than rigid legs on the same slope for \
                 K > 68",
                68.0,
                &|r| r.speed > r9.speed,
            )
            .note_append(k_fast_note),
        );
    }
    // Fig. 2.14: robustness improves with K; the lower end of the range
    let rob_k: Vec<f64> = ok.iter().map(|r| r.robustness).collect();
    let n_up = rob_k.windows(2).filter(|w| w[1] >= w[0]).count();
    part.claims.push(
        Claim::statement(
            "ch2.compliant_legs.robustness_grows_with_k",
            2,
            "§2.2.3, Fig. 2.14",
            "K is changed from 34 to 226 and robustness improves as the stiffness of the legs \
             increases",
            Criterion::fraction(
                "consecutive stable grid stiffnesses over which the step-down limit does not \
                 decrease (a trend: threshold 3/4, fixed before the run, for the 0.25-mm \
                 resolution)",
                n_up,
                rob_k.len().saturating_sub(1),
                0.75,
            ),
        )
        .because(Cause::unexplained(
            "the stable cycles of the K grid and their step-down limits",
        )),
    );
    let low: Vec<(f64, Option<f64>)> = ks
        .iter()
        .zip(&leg_res)
        .filter(|(k, _)| **k < 34.0)
        .map(|(k, r)| (*k, r.as_ref().map(|r| r.robustness)))
        .collect();
    let poor = 0.25e-3; // the first height of the scan: "very poor" = at most one step
    if !low.is_empty() {
        part.claims.push(
            Claim::statement(
                "ch2.compliant_legs.no_gait_below_34",
                2,
                "§2.2.3",
                "For stiffnesses smaller than 34 either there is no stable gait or the \
                 robustness is very poor",
                Criterion::fraction(
                    "grid stiffnesses below 34 without a stable gait or with a step-down limit \
                     of at most 0.25 mm (one step of the scan)",
                    low.iter()
                        .filter(|(_, r)| r.is_none_or(|h| h <= poor))
                        .count(),
                    low.len(),
                    1.0,
                ),
            )
            .because(Cause::unexplained("the K grid below 34")),
        );
    }
    let at34 = ks
        .iter()
        .zip(&leg_res)
        .find(|(k, _)| **k == 34.0)
        .map(|(_, r)| r.is_some());
    if let Some(stable34) = at34 {
        part.claims.push(
            Claim::statement(
                "ch2.compliant_legs.gait_at_34",
                2,
                "§2.2.3, Figs. 2.14–2.15",
                "A stable period-one gait exists at K = 34, the lower end of the stiffness range \
                 of Figures 2.14 and 2.15",
                Criterion::at_least(
                    "stable period-one cycles found at K = 34",
                    f64::from(u8::from(stable34)),
                    1.0,
                ),
            )
            .because(Cause::model_choice(
                "no leg-mass dynamics beyond the foot mass and the report's ζ_st = 0.15 applied \
                 as D = 2 ζ_st √((M+m) k)",
                "docs/models/compliant-walker.md#compliant-legs",
                format!(
                    "lowest stable grid stiffness {}; the report's model reaches 34",
                    ok.first()
                        .map_or("none".to_string(), |r| format!("{}", r.k))
                ),
            )),
        );
    }
    // speed controllable through K
    let sp_k: Vec<f64> = ok.iter().map(|r| r.speed).collect();
    part.claims.push(
        Claim::statement(
            "ch2.compliant_legs.speed_controlled_by_k",
            2,
            "§2.2.3, summary",
            "The forward velocity can, to some extent, be controlled by the leg stiffness: at \
             γ = 0.009 the speed increases monotonically with K over the stable grid",
            Criterion::fraction(
                "consecutive stable grid stiffnesses over which the speed increases",
                sp_k.windows(2).filter(|w| w[1] > w[0]).count(),
                sp_k.len().saturating_sub(1),
                1.0,
            ),
        )
        .because(Cause::unexplained("the stable cycles of the K grid"))
        .note(format!(
            "Speeds {:.4}…{:.4} m/s over K = {stable_ks}; rigid legs {:.4} (γ = 0.005) … {:.4} \
             m/s (γ = 0.012).",
            sp_k.iter().copied().fold(f64::INFINITY, f64::min),
            sp_k.iter().copied().fold(0.0, f64::max),
            rig_res.first().map_or(f64::NAN, |r| r.speed),
            rig_res.last().map_or(f64::NAN, |r| r.speed),
        )),
    );
    // Fig. 2.15: robustness over velocity against the rigid walker's curve
    let rigid_rob_at = |v: f64| -> Option<f64> {
        rig_res.windows(2).find_map(|w| {
            let (a, b) = (&w[0], &w[1]);
            (a.speed <= v && v <= b.speed && b.speed > a.speed)
                .then(|| rob(a) + (rob(b) - rob(a)) * (v - a.speed) / (b.speed - a.speed))
        })
    };
    let overlap: Vec<(f64, f64, f64)> = ok
        .iter()
        .filter_map(|r| rigid_rob_at(r.speed).map(|rr| (r.k, r.robustness, rr)))
        .collect();
    if !ctx.quick && !overlap.is_empty() {
        let overlap_note = format!(
            "(K, compliant, rigid at the same speed) step-down (mm): {}.",
            overlap
                .iter()
                .map(|(k, c, r)| format!("({k}, {:.2}, {:.2})", c * 1e3, r * 1e3))
                .collect::<Vec<_>>()
                .join(", ")
        );
        part.claims.push(
            Claim::statement(
                "ch2.compliant_legs.fig_2_15.rigid_more_robust_at_equal_speed",
                2,
                "§2.2.3, Fig. 2.15",
                "For a certain velocity the robustness of the rigid-leg walker is bigger than \
                 that of the compliant-leg walker",
                Criterion::fraction(
                    "stable grid stiffnesses whose speed the rigid walker reaches (γ = \
                     0.005…0.012) and where its step-down limit, interpolated at that speed, is \
                     larger",
                    overlap.iter().filter(|(_, c, r)| r > c).count(),
                    overlap.len(),
                    1.0,
                ),
            )
            .because(Cause::unexplained(
                "rigid robustness interpolated linearly in speed between grid slopes",
            ))
            .note(overlap_note),
        );
        let gaps: Vec<f64> = overlap.iter().map(|(_, c, r)| r - c).collect();
        part.claims.push(
            Claim::statement(
                "ch2.compliant_legs.fig_2_15.gap_shrinks_with_k",
                2,
                "§2.2.3, Fig. 2.15",
                "The robustness difference at equal speed becomes smaller as the leg stiffness \
                 increases",
                Criterion::fraction(
                    "consecutive stiffnesses (in the rigid walker's speed range) over which the \
                     rigid-minus-compliant step-down gap does not grow (a trend: threshold \
                     3/4)",
                    gaps.windows(2).filter(|w| w[1] <= w[0]).count(),
                    gaps.len().saturating_sub(1),
                    0.75,
                ),
            )
            .because(Cause::unexplained(
                "rigid robustness interpolated linearly in speed between grid slopes",
            )),
        );
    }
    let (v_min, v_max) = (
        sp_k.iter().copied().fold(f64::INFINITY, f64::min),
        sp_k.iter().copied().fold(0.0, f64::max),
    );
    let reach = |f: &dyn Fn(&SlopeResult) -> bool| {
        rig_res
            .iter()
            .any(|r| f(r) && r.speed >= v_min && r.speed <= v_max)
    };
    if !ctx.quick {
        part.claims.push(
            Claim::statement(
                "ch2.compliant_legs.fig_2_15.speeds_of_other_slopes",
                2,
                "§2.2.3, Fig. 2.15",
                "By varying the leg stiffness on the fixed slope 0.009 rad, the velocities of \
                 slope angles smaller and bigger than 0.009 rad are obtained",
                Criterion::all(
                    "sides (slopes below 0.009, slopes above) with a rigid-walker speed inside \
                     the compliant walker's speed range",
                    usize::from(reach(&|r| r.gamma < 0.009 - 1e-12))
                        + usize::from(reach(&|r| r.gamma > 0.009 + 1e-12)),
                    2,
                ),
            )
            .because(Cause::unexplained("the stable cycles of the K grid"))
            .note(format!(
                "Compliant speeds {v_min:.4}…{v_max:.4} m/s; rigid speeds per slope: {}.",
                rig_res
                    .iter()
                    .map(|r| format!("{:.3}: {:.4}", r.gamma, r.speed))
                    .collect::<Vec<_>>()
                    .join(", ")
            )),
        );
    }
    if let Some(c180) = ok.iter().find(|r| r.k == 180.0) {
        let ratios = with_k(&|r| r9.dissipated / r.dissipated);
        part.claims.push(
            Claim::reproduce(
                "ch2.compliant_legs.dissipation_ratio",
                2,
                "§2.2.3",
                "Impact dissipation with compliant legs (K = 180) is about 12 times smaller than \
                 with rigid legs (γ = 0.009)",
                "12",
                r9.dissipated / c180.dissipated,
                "",
                Tolerance::half_unit("12").expect("printed number"),
            )
            .because(Cause::model_choice(
                "the stiffness at which the ratio is read: K = 180, the report's example of a \
                 proper choice",
                "docs/models/compliant-walker.md#compliant-legs",
                format!("the ratio over the stable grid K: {ratios}"),
            ))
            .note(format!(
                "Energy dissipated in the ground per step: rigid {:.4} J, compliant (K = 180) \
                 {:.5} J; the leg damper takes the rest of the impact.",
                r9.dissipated, c180.dissipated
            )),
        );
        let rel_v = (c180.speed - r12.speed).abs() / r12.speed;
        part.claims.push(
            Claim::statement(
                "ch2.compliant_legs.k_180_matches_rigid_0_012_speed",
                2,
                "§2.2.3, Fig. 2.15",
                "With K = 180 at γ = 0.009 the velocity of the rigid walker at γ = 0.012 is \
                 obtained",
                Criterion::at_most(
                    "relative speed difference, compliant K = 180 at 0.009 against rigid legs \
                     at 0.012 (within 3 %: the resolution of a velocity read off Figure 2.15)",
                    rel_v,
                    0.03,
                ),
            )
            .because(Cause::unexplained("the cycles at K = 180 and at γ = 0.012"))
            .note(format!(
                "Speeds {:.4} m/s (K = 180, γ = 0.009) and {:.4} m/s (rigid legs, γ = 0.012); \
                 the K of equal speed by linear interpolation on the grid: {}.",
                c180.speed,
                r12.speed,
                ok.windows(2)
                    .find_map(|w| {
                        let (fa, fb) = (w[0].speed - r12.speed, w[1].speed - r12.speed);
                        (fa * fb <= 0.0 && fa != fb)
                            .then(|| w[0].k + (w[1].k - w[0].k) * fa / (fa - fb))
                    })
                    .map_or("none in the grid range".to_string(), |k| format!("{k:.0}"))
            )),
        );
        // robustness at K = 180 against rigid 0.012, both bisected (0.03 mm)
        if !ctx.quick {
            let (a, b) = rayon::join(
                || -> glc::Result<f64> {
                    let (w, c) = cycle_of(base.with_compliant_legs(180.0, zeta)?, 30)?;
                    continuous_step_down(&w, &c.fixed_point.z, false)
                },
                || -> glc::Result<f64> {
                    let (w, c) = cycle_of(report_walker(0.012)?, 3)?;
                    continuous_step_down(&w, &c.fixed_point.z, false)
                },
            );
            let (h180, h12) = (a.map_err(&e)?, b.map_err(&e)?);
            part.claims.push(
                Claim::reproduce(
                    "ch2.compliant_legs.robustness_ratio_vs_rigid_0_012",
                    2,
                    "§2.2.3",
                    "With K = 180 at γ = 0.009 the robustness is 9 % smaller than the rigid \
                     walker's at γ = 0.012 (percent smaller)",
                    "9%",
                    100.0 * (1.0 - h180 / h12.max(1e-12)),
                    "%",
                    Tolerance::half_unit("9%").expect("printed number"),
                )
                .because(Cause::unexplained(
                    "continuous step-down limits bisected to 0.03 mm at K = 180 and at rigid \
                     0.012 (1.5 % of the ratio)",
                ))
                .note(format!(
                    "Step-down limits {:.3} mm (compliant, K = 180) and {:.3} mm (rigid, \
                     0.012).",
                    h180 * 1e3,
                    h12 * 1e3
                )),
            );
        }
        part.claims.push(
            Claim::statement(
                "ch2.compliant_legs.less_injected_energy",
                2,
                "§2.2.3",
                "The injected energy at γ = 0.009 (K = 180) is smaller than for the rigid walker \
                 at 0.012",
                Criterion::below(
                    "work of gravity per step, compliant K = 180 at 0.009, below the rigid \
                     walker's at 0.012 (J)",
                    c180.gravity_work,
                    r12.gravity_work,
                ),
            )
            .because(Cause::unexplained("the ledgers of both cycles"))
            .note(format!(
                "Work of gravity per step {:.4} J (compliant, K = 180) vs {:.4} J (rigid, \
                 0.012).",
                c180.gravity_work, r12.gravity_work
            )),
        );
    }
    let rows: Vec<Vec<f64>> = leg_res
        .iter()
        .zip(&ks)
        .map(|(r, k)| match r {
            Some(r) => vec![*k, 1.0, r.speed, r.robustness, r.dissipated, r.gravity_work],
            None => vec![*k, 0.0, f64::NAN, f64::NAN, f64::NAN, f64::NAN],
        })
        .collect();
    let rig_rows: Vec<Vec<f64>> = rig_res
        .iter()
        .map(|r| vec![r.gamma, r.speed, rob(r), r.dissipated])
        .collect();
    let mut p14 = Plot::new(
        "Robustness vs leg stiffness (γ = 0.009, ζ_st = 0.15)",
        "K = k L/((M+m) g)",
        "step-down (mm)",
    )
    .line(
        "compliant legs",
        ok.iter().map(|r| (r.k, r.robustness * 1e3)).collect(),
    );
    for r in &rig_res {
        p14 = p14.hline(rob(r) * 1e3, &format!("rigid γ = {:.3}", r.gamma));
    }
    part.figures.push(Figure::new(
        "fig_2_14_compliant_legs_robustness",
        Some("2.14"),
        "Step-down robustness of the compliant-leg walker at γ = 0.009 over the scaled leg \
         stiffness K, against the rigid-leg walker on several slopes (horizontal lines).",
        p14.render(),
    ));
    part.figures.push(Figure::new(
        "fig_2_15_compliant_legs_velocity",
        Some("2.15"),
        "Robustness over velocity: rigid legs over slopes (dashed) and compliant legs at γ = \
         0.009 over K (line).",
        Plot::new("Robustness over velocity", "v (m/s)", "step-down (mm)")
            .dashed(
                "rigid legs, γ = 0.005…0.012",
                rig_res.iter().map(|r| (r.speed, rob(r) * 1e3)).collect(),
            )
            .line(
                "compliant legs, K = 34…226",
                ok.iter().map(|r| (r.speed, r.robustness * 1e3)).collect(),
            )
            .render(),
    ));
    part.tables.push(DataTable::new(
        "compliant_legs",
        &[
            "K_scaled",
            "stable",
            "speed_m_per_s",
            "step_down_m",
            "dissipated_ground_J",
            "gravity_work_J",
        ],
        rows.clone(),
    ));
    part.tables.push(DataTable::new(
        "compliant_legs_rigid_reference",
        &["gamma", "speed_m_per_s", "step_down_m", "dissipated_J"],
        rig_rows.clone(),
    ));
    part.snapshots
        .push(Snapshot::new("ch2_compliant_legs", &(rows, rig_rows), 4));
    Ok(part)
}

// ---------------------------------------------------------------------------------------
// Figure 2.13: (ζ_st, K)
// ---------------------------------------------------------------------------------------

fn fig_2_13(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch2.compliant_fig_2_13";
    let e = err(id);
    let mut part = ChapterPart::new();
    let base = report_walker(0.009).map_err(&e)?;
    let zetas: Vec<f64> = ctx.pick(vec![0.15], FIG_2_13_ZETAS.to_vec());
    let ks: Vec<f64> = ctx.pick(vec![180.0], FIG_2_13_KS.to_vec());
    let hs: Vec<f64> = ctx.pick(vec![1e-3], (1..=12).map(|k| 0.5e-3 * k as f64).collect());
    let cells: Vec<(f64, f64)> = zetas
        .iter()
        .flat_map(|z| ks.iter().map(move |k| (*z, *k)))
        .collect();
    let pr = ctx.progress("Figure 2.13 grid", cells.len() as u64);
    let res: Vec<glc::Result<(f64, f64, f64, bool)>> = cells
        .par_iter()
        .map(|&(zeta, k)| {
            let p = base.with_compliant_legs(k, zeta)?;
            let out = match cycle_of(p, 30) {
                Ok((w, c)) if c.fixed_point.is_stable() => {
                    let s = scan_step_down(&w, std::slice::from_ref(&c.fixed_point.z), &hs, false)?;
                    let first_fail = s.recovered.iter().position(|b| !b);
                    let chaotic = first_fail.is_some_and(|i| s.recovered[i..].iter().any(|b| *b));
                    (zeta, k, s.continuous, chaotic)
                }
                Ok(_)
                | Err(glc::Error::TrajectoryFailed { .. } | glc::Error::NoConvergence { .. }) => {
                    (zeta, k, f64::NAN, false)
                }
                Err(x) => return Err(x),
            };
            pr.inc();
            Ok(out)
        })
        .collect();
    let res: Vec<(f64, f64, f64, bool)> =
        res.into_iter().collect::<glc::Result<_>>().map_err(&e)?;
    let region = |z: f64| usize::from(z >= 0.13) + usize::from(z > 0.25);
    // per region: stable K values per ζ, best step-down, whether any cell is non-contiguous
    let stats = |reg: usize| {
        let cells: Vec<&(f64, f64, f64, bool)> =
            res.iter().filter(|r| region(r.0) == reg).collect();
        let widest = zetas
            .iter()
            .filter(|z| region(**z) == reg)
            .map(|z| {
                cells
                    .iter()
                    .filter(|r| r.0 == *z && r.2.is_finite())
                    .count()
            })
            .max()
            .unwrap_or(0);
        let lowest_k = cells
            .iter()
            .filter(|r| r.2.is_finite())
            .map(|r| r.1)
            .fold(f64::INFINITY, f64::min);
        let best = cells
            .iter()
            .filter(|r| r.2.is_finite())
            .map(|r| r.2)
            .fold(0.0, f64::max);
        let chaotic = cells.iter().any(|r| r.3);
        (widest, lowest_k, best, chaotic)
    };
    let (s1, s2, s3) = (stats(0), stats(1), stats(2));
    let lowest = |k: f64| {
        if k.is_finite() {
            format!("{k}")
        } else {
            "none".to_string()
        }
    };
    let yes = |b: bool| if b { "yes" } else { "no" };
    part.note = format!(
        "Grid ζ_st ∈ {{{}}} × K ∈ {{{}}} at γ = 0.009, step-down heights 0.5 mm apart up to 6 mm; \
         regions ζ_st < 0.13 | 0.13–0.25 | > 0.25. Per region: largest number of stable K of one \
         ζ_st {} | {} | {}, lowest stable K {} | {} | {}, best step-down {:.2} | {:.2} | {:.2} mm, \
         cells with non-contiguous recovery {} | {} | {}. Cells (ζ_st, K: step-down mm, or \
         \"none\" without a stable gait, * non-contiguous): {}.",
        fmt_list(&zetas, 2),
        fmt_list(&ks, 0),
        s1.0,
        s2.0,
        s3.0,
        lowest(s1.1),
        lowest(s2.1),
        lowest(s3.1),
        s1.2 * 1e3,
        s2.2 * 1e3,
        s3.2 * 1e3,
        yes(s1.3),
        yes(s2.3),
        yes(s3.3),
        res.iter()
            .map(|r| format!(
                "({}, {}: {}{})",
                r.0,
                r.1,
                if r.2.is_finite() {
                    format!("{:.1}", r.2 * 1e3)
                } else {
                    "none".to_string()
                },
                if r.3 { "*" } else { "" }
            ))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let limited = |s: (usize, f64, f64, bool)| s.0 < s2.0 || s.1 > s2.1;
    let claims = [
        (
            "ch2.compliant_fig_2_13.best_damping_window",
            "0.13 < ζ_st < 0.25 gives the best (\"fair\") robustness of the (ζ_st, K) plane",
            Criterion::above(
                "best step-down limit of 0.13 < ζ_st < 0.25 minus the best of the other two \
                 regions (mm; a tie at the 0.5-mm resolution does not count)",
                (s2.2 - s1.2.max(s3.2)) * 1e3,
                0.0,
            ),
        ),
        (
            "ch2.compliant_fig_2_13.low_damping_region",
            "ζ_st < 0.13: the stable stiffness range is limited (no stable gait at low K) and \
             robustness is chaotic at high K (non-contiguous recovered step-downs)",
            Criterion::all(
                "sub-statements that hold: (a) fewer stable K than 0.13–0.25 or a higher lowest \
                 stable K, (b) a cell with non-contiguous recovery",
                usize::from(limited(s1)) + usize::from(s1.3),
                2,
            ),
        ),
        (
            "ch2.compliant_fig_2_13.high_damping_region",
            "ζ_st > 0.25: the stable stiffness range is limited, robustness is not chaotic but \
             poorer than for 0.13 < ζ_st < 0.25",
            Criterion::all(
                "sub-statements that hold: (a) fewer stable K than 0.13–0.25 or a higher lowest \
                 stable K, (b) no cell with non-contiguous recovery, (c) a smaller best \
                 step-down limit",
                usize::from(limited(s3)) + usize::from(!s3.3) + usize::from(s3.2 < s2.2),
                3,
            ),
        ),
    ];
    for (cid, what, crit) in claims {
        part.claims.push(if ctx.quick {
            Claim::skipped(
                cid,
                2,
                "§2.2.3, Fig. 2.13",
                what,
                None,
                "",
                "quick mode: one cell of the grid",
            )
        } else {
            Claim::statement(cid, 2, "§2.2.3, Fig. 2.13", what, crit).because(Cause::unexplained(
                "the (ζ_st, K) grid with step-down scans at 0.5-mm resolution",
            ))
        });
    }
    let z: Vec<Vec<f64>> = ks
        .iter()
        .map(|k| {
            zetas
                .iter()
                .map(|zeta| {
                    res.iter()
                        .find(|r| r.0 == *zeta && r.1 == *k)
                        .map_or(f64::NAN, |r| if r.2.is_finite() { r.2 * 1e3 } else { -1.0 })
                })
                .collect()
        })
        .collect();
    part.figures.push(Figure::new(
        "fig_2_13_compliant_zeta_k",
        Some("2.13"),
        "Step-down robustness (mm) of the compliant-leg walker at γ = 0.009 over the stance \
         damping ratio ζ_st and the scaled leg stiffness K; −1: no stable period-one gait.",
        Heatmap::new(
            "Robustness over (ζ_st, K)",
            "ζ_st",
            "K",
            zetas.clone(),
            ks.clone(),
            z,
        )
        .z_label("step-down (mm)")
        .render(),
    ));
    let rows: Vec<Vec<f64>> = res
        .iter()
        .map(|r| vec![r.0, r.1, r.2, f64::from(u8::from(r.3))])
        .collect();
    part.tables.push(DataTable::new(
        "fig_2_13_compliant_zeta_k",
        &["zeta_st", "K_scaled", "step_down_m", "non_contiguous"],
        rows.clone(),
    ));
    part.snapshots
        .push(Snapshot::new("ch2_compliant_fig_2_13", &rows, 4));
    Ok(part)
}

// ---------------------------------------------------------------------------------------
// Beyond the report: leg stiffness scheduled with the slope (§2.2.3 conclusion)
// ---------------------------------------------------------------------------------------

/// Stance damping ratio of the stiffness-schedule study (the report's §2.2.3 value).
const SCHEDULE_ZETA: f64 = 0.15;
/// Grid step of the step-down scans of the schedule study (m), as Figure 2.14 (quick mode:
/// 1 mm).
const SCHEDULE_H_STEP: [f64; 2] = [1e-3, 0.25e-3];
/// Largest step-down scanned (m): above every limit measured on the grids (≤ 4 mm).
const SCHEDULE_H_MAX: f64 = 6e-3;
/// Bisections between the last recovered and the first failed grid height: resolution
/// 0.25 mm / 2³ ≈ 0.03 mm, below 2 % of the ≈ 2-mm limits compared (quick mode: none).
const SCHEDULE_BISECTIONS: [usize; 2] = [0, 3];
/// Design slope of the compliant-leg walker (report §2.2.3, rad): the reference of the loss.
const SCHEDULE_REF_SLOPE: f64 = 0.009;
/// "Maintained" robustness: at no slope of the range is the step-down limit below 80 % of
/// its value at the design slope (the report gives no number; 20 % is about the loss of the
/// rigid walker from γ = 0.009 to 0.005, Figure 2.9): the largest loss
/// `1 − min_γ h(γ)/h(0.009)` is 0.2.
const MAX_LOSS: f64 = 0.2;

/// Continuous step-down limit (m) of the cycle `z` of `w`: heights `SCHEDULE_H_STEP`,
/// 2·`SCHEDULE_H_STEP`, … up to the first failure, then `SCHEDULE_BISECTIONS` bisections
/// between the last recovered and the first failed height (assumes recovery is contiguous
/// in between, the report's "continuously can handle the step-down up to a maximum value").
fn continuous_step_down(w: &CompliantWalker, z: &[f64], quick: bool) -> glc::Result<f64> {
    let q = usize::from(!quick);
    let (h_step, bisections) = (SCHEDULE_H_STEP[q], SCHEDULE_BISECTIONS[q]);
    let centre = vec![settled_centre(w, z)?];
    // heights h_step, 2 h_step, … up to SCHEDULE_H_MAX, then `bisections` halvings of the
    // bracket (the tolerance 1.5 h_step/2^b ends the bisection after exactly b of them)
    let scan = glc::ScanOptions {
        max: SCHEDULE_H_MAX,
        scan: (SCHEDULE_H_MAX / h_step).round() as usize,
        tol: 1.5 * h_step / f64::from(1u32 << bisections),
    };
    let map = CompliantMap::full(w, run_opts());
    Ok(glc::step_down_robustness(&map, &centre, &scan, &trial_criterion(w))?.0)
}

/// One cell of the schedule study: the walker on slope `gamma` with legs of scaled
/// stiffness `k` (`None`: rigid legs).
#[derive(Debug, Clone, Copy, serde::Serialize)]
struct ScheduleCell {
    gamma: f64,
    /// Scaled leg stiffness (NaN: rigid legs).
    k: f64,
    /// Whether a stable period-one cycle was found.
    stable: bool,
    /// Spectral radius of the full section map (NaN without a cycle).
    rho: f64,
    speed: f64,
    /// Continuous step-down limit (m; 0 without a stable cycle).
    robustness: f64,
}

fn schedule_cell(gamma: f64, k: Option<f64>, quick: bool) -> glc::Result<ScheduleCell> {
    let mut p = report_walker(gamma)?;
    if let Some(k) = k {
        p = p.with_compliant_legs(k, SCHEDULE_ZETA)?;
    }
    let transient = if k.is_some() { 30 } else { 10 };
    let mut cell = ScheduleCell {
        gamma,
        k: k.unwrap_or(f64::NAN),
        stable: false,
        rho: f64::NAN,
        speed: f64::NAN,
        robustness: 0.0,
    };
    match cycle_of(p, transient) {
        Ok((w, c)) if c.fixed_point.is_stable() => {
            cell.stable = true;
            cell.rho = c.fixed_point.spectral_radius();
            cell.speed = c.stride.speed();
            cell.robustness = continuous_step_down(&w, &c.fixed_point.z, quick)?;
        }
        Ok(_) | Err(glc::Error::TrajectoryFailed { .. } | glc::Error::NoConvergence { .. }) => {}
        Err(x) => return Err(x),
    }
    Ok(cell)
}

/// Spread of robustness over slopes: `1 − min/max` (0: constant; 1: fails somewhere).
fn spread(r: &[f64]) -> f64 {
    let max = r.iter().copied().fold(0.0, f64::max);
    let min = r.iter().copied().fold(f64::INFINITY, f64::min);
    if max > 0.0 { 1.0 - min / max } else { 1.0 }
}

/// One segment of a walk over changing slopes: walker, and the strides walked on it.
#[derive(Debug, Clone, serde::Serialize)]
struct Segment {
    gamma: f64,
    k: f64,
    /// Strides until within [`CONV_TOL`] of the segment's cycle (None: not converged).
    strides_to_converge: Option<usize>,
    /// Failure (stride index within the segment) if the walker fell or scuffed.
    failed_at: Option<usize>,
}

/// One stride of a walk over changing slopes: `(stride index, γ, θ at the section, speed)`.
type WalkSample = (f64, f64, f64, f64);

/// Walk over slopes `plan = [(γ, K)]`: starts on the settled cycle of the first entry; at each
/// change the slope and the leg stiffness switch at a section (leg swap) and the walker walks
/// until it is within [`CONV_TOL`] of the new cycle (≤ [`MAX_STEPS`] strides). Returns the
/// segments and `(stride index, γ, θ at the section, speed)` per stride.
fn walk_plan(plan: &[(f64, f64)]) -> glc::Result<(Vec<Segment>, Vec<WalkSample>)> {
    let mut segs = Vec::new();
    let mut trace = Vec::new();
    let mut cur: Option<(CompliantWalker, StrideStart)> = None;
    let mut n = 0usize;
    let mut cache: Vec<((f64, f64), CompliantWalker, Vec<f64>)> = Vec::new();
    for &(gamma, k) in plan {
        let (w, centre) = match cache.iter().find(|c| c.0 == (gamma, k)) {
            Some(c) => (c.1, c.2.clone()),
            None => {
                let p = report_walker(gamma)?.with_compliant_legs(k, SCHEDULE_ZETA)?;
                let (w, c) = cycle_of(p, 30)?;
                let centre = settled_centre(&w, &c.fixed_point.z)?;
                cache.push(((gamma, k), w, centre.clone()));
                (w, centre)
            }
        };
        let map = CompliantMap::full(&w, run_opts());
        let start = match &cur {
            None => map.start_at(&centre),
            Some((w_old, s)) => w_old.on_slope(s, gamma)?,
        };
        let (cell, next) = glc::trial_observed(
            &map,
            &start,
            0.0,
            std::slice::from_ref(&centre),
            &trial_criterion(&w),
            |_, s, z| {
                n += 1;
                trace.push((n as f64, gamma, z[0], s.speed()));
            },
        )?;
        let seg = Segment {
            gamma,
            k,
            strides_to_converge: cell.inside.then_some(cell.steps),
            failed_at: cell.failure.map(|_| cell.steps),
        };
        let failed = seg.failed_at.is_some();
        segs.push(seg);
        if failed {
            break;
        }
        cur = Some((w, next));
    }
    Ok((segs, trace))
}

fn stiffness_schedule(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch2.compliant_stiffness_schedule";
    let e = err(id);
    let mut part = ChapterPart::new();
    let slopes: Vec<f64> = ctx.pick(vec![0.009, 0.011], vec![0.005, 0.007, 0.009, 0.011, 0.013]);
    let mids: Vec<f64> = ctx.pick(vec![], vec![0.006, 0.008, 0.010, 0.012]);
    let ks: Vec<f64> = ctx.pick(vec![226.0], vec![68.0, 102.0, 150.0, 226.0, 320.0]);
    // phase 1: the (γ, K) grid and the rigid-leg reference
    let jobs: Vec<(f64, Option<f64>)> = slopes
        .iter()
        .flat_map(|g| {
            ks.iter()
                .map(move |k| (*g, Some(*k)))
                .chain(ctx.pick(None, Some((*g, None))))
        })
        .collect();
    let pr = ctx.progress("stiffness schedule grid", jobs.len() as u64);
    let grid: Vec<glc::Result<ScheduleCell>> = jobs
        .par_iter()
        .map(|&(g, k)| {
            let c = schedule_cell(g, k, ctx.quick);
            pr.inc();
            c
        })
        .collect();
    let grid: Vec<ScheduleCell> = grid.into_iter().collect::<glc::Result<_>>().map_err(&e)?;
    let at = |g: f64, k: f64| {
        grid.iter()
            .find(|c| (c.gamma - g).abs() < 1e-12 && c.k == k)
            .expect("grid cell")
    };
    let rigid: Vec<&ScheduleCell> = grid.iter().filter(|c| c.k.is_nan()).collect();
    // the rule: per-slope argmax of robustness over the K grid (ties: the smaller K) ...
    let argmax: Vec<(f64, f64)> = slopes
        .iter()
        .map(|&g| {
            let best = ks
                .iter()
                .map(|&k| at(g, k))
                .fold(None::<&ScheduleCell>, |b, c| match b {
                    Some(b) if b.robustness >= c.robustness => Some(b),
                    _ => Some(c),
                })
                .expect("non-empty K grid");
            (g, best.k)
        })
        .collect();
    // ... then a least-squares line K(γ) = a + b γ, clamped to the grid's K range
    let (k_lo, k_hi) = (ks[0], ks[ks.len() - 1]);
    let line = StiffnessSchedule::fit_line(&argmax, [k_lo, k_hi]).map_err(&e)?;
    let StiffnessSchedule::Line {
        intercept: a,
        slope: b,
        ..
    } = line
    else {
        unreachable!("fit_line gives a line")
    };
    let schedule = |g: f64| line.stiffness_at(g);
    // the best fixed K: largest worst-case robustness over the fit slopes
    let worst = |k: f64| {
        slopes
            .iter()
            .map(|&g| at(g, k).robustness)
            .fold(f64::INFINITY, f64::min)
    };
    let k_fixed = ks
        .iter()
        .copied()
        .fold(None::<f64>, |b, k| match b {
            Some(b) if worst(b) >= worst(k) => Some(b),
            _ => Some(k),
        })
        .expect("non-empty K grid");
    // second rule: a lookup table, the argmax K of the nearest fit slope (ties: the lower)
    let table = StiffnessSchedule::lookup(&argmax).map_err(&e)?;
    let lookup = |g: f64| table.stiffness_at(g);
    // phase 2: both schedules at every slope (fit and mid slopes), fixed K at the mid slopes
    let eval: Vec<f64> = {
        let mut v: Vec<f64> = slopes.iter().chain(&mids).copied().collect();
        v.sort_by(f64::total_cmp);
        v
    };
    let on_grid = |g: f64, k: f64| {
        grid.iter()
            .find(|c| (c.gamma - g).abs() < 1e-12 && c.k == k)
            .copied()
    };
    let mut jobs2: Vec<(f64, f64)> = Vec::new();
    for (g, k) in eval
        .iter()
        .map(|&g| (g, schedule(g)))
        .chain(eval.iter().map(|&g| (g, lookup(g))))
        .chain(mids.iter().map(|&g| (g, k_fixed)))
    {
        if on_grid(g, k).is_none() && !jobs2.contains(&(g, k)) {
            jobs2.push((g, k));
        }
    }
    let plan_slopes: Vec<f64> = ctx.pick(
        vec![0.009, 0.011],
        vec![0.009, 0.007, 0.005, 0.007, 0.009, 0.011, 0.013],
    );
    let plan_of = |f: &dyn Fn(f64) -> f64| -> Vec<(f64, f64)> {
        plan_slopes.iter().map(|&g| (g, f(g))).collect()
    };
    let mut plans: Vec<Vec<(f64, f64)>> = Vec::new();
    for plan in [plan_of(&schedule), plan_of(&lookup), plan_of(&|_| k_fixed)] {
        if !plans.contains(&plan) {
            plans.push(plan);
        }
    }
    let pr = ctx.progress(
        "stiffness schedule evaluation",
        (jobs2.len() + plans.len()) as u64,
    );
    let cells2: Vec<glc::Result<ScheduleCell>> = jobs2
        .par_iter()
        .map(|&(g, k)| {
            let c = schedule_cell(g, Some(k), ctx.quick);
            pr.inc();
            c
        })
        .collect();
    let cells2: Vec<ScheduleCell> = cells2.into_iter().collect::<glc::Result<_>>().map_err(&e)?;
    let walks: Vec<glc::Result<_>> = plans
        .par_iter()
        .map(|plan| {
            let r = walk_plan(plan);
            pr.inc();
            r
        })
        .collect();
    let walks: Vec<(Vec<Segment>, Vec<WalkSample>)> =
        walks.into_iter().collect::<glc::Result<_>>().map_err(&e)?;
    let walk_of = |plan: &Vec<(f64, f64)>| {
        &walks[plans.iter().position(|p| p == plan).expect("planned walk")]
    };
    let (segs_s, trace_s) = walk_of(&plan_of(&schedule));
    let (segs_l, trace_l) = walk_of(&plan_of(&lookup));
    let (segs_f, trace_f) = walk_of(&plan_of(&|_| k_fixed));
    let cell = |g: f64, k: f64| {
        on_grid(g, k).unwrap_or_else(|| {
            *cells2
                .iter()
                .find(|c| (c.gamma - g).abs() < 1e-12 && c.k == k)
                .expect("evaluated cell")
        })
    };
    let r_s: Vec<f64> = eval
        .iter()
        .map(|&g| cell(g, schedule(g)).robustness)
        .collect();
    let r_l: Vec<f64> = eval
        .iter()
        .map(|&g| cell(g, lookup(g)).robustness)
        .collect();
    let r_f: Vec<f64> = eval.iter().map(|&g| cell(g, k_fixed).robustness).collect();
    let rho_s: Vec<f64> = eval.iter().map(|&g| cell(g, schedule(g)).rho).collect();
    // loss: the worst slope's limit against the design slope's (positive: robustness lost)
    let i_ref = eval
        .iter()
        .position(|g| (g - SCHEDULE_REF_SLOPE).abs() < 1e-12)
        .expect("design slope evaluated");
    let loss = |r: &[f64]| {
        let min = r.iter().copied().fold(f64::INFINITY, f64::min);
        if r[i_ref] > 0.0 {
            1.0 - min / r[i_ref]
        } else {
            1.0
        }
    };
    let (x_s, x_l, y_f) = (loss(&r_s), loss(&r_l), loss(&r_f));
    let worst = |r: &[f64]| r.iter().copied().fold(f64::INFINITY, f64::min);
    let mm = |v: &[f64]| {
        v.iter()
            .map(|h| format!("{:.2}", h * 1e3))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let r_rigid: Vec<f64> = rigid.iter().map(|c| c.robustness).collect();
    let (ks_s, slopes_s, mids_s, eval_s) = (
        fmt_list(&ks, 0),
        fmt_list(&slopes, 3),
        fmt_list(&mids, 3),
        fmt_list(&eval, 3),
    );
    let rule_note = format!(
        "Rule: per slope the K of the grid [{ks_s}] with the largest continuous step-down limit \
         (ζ_st = {SCHEDULE_ZETA}; argmax K per slope [{slopes_s}]: [{}]), then the least-squares \
         line K(γ) = {a:.1} + {b:.0} γ clamped to [{k_lo}, {k_hi}], evaluated off-grid at the \
         fit slopes and at the mid slopes [{mids_s}] (not used in the fit). Best fixed K = \
         {k_fixed} (largest worst-case limit over the fit slopes). Slopes [{eval_s}]: scheduled \
         K = [{}], limits {} mm (spectral radius of the scheduled cycles [{}]); lookup rule \
         (argmax K of the nearest fit slope) K = [{}], limits {} mm; fixed K = {k_fixed}: {} mm; \
         rigid legs at the fit slopes: {} mm. Spread 1 − min/max over the slopes: {:.3} \
         (line), {:.3} (lookup), {:.3} (fixed). Step-down: {} mm grid to the first failure, \
         then {} bisections.",
        fmt_list(&argmax.iter().map(|p| p.1).collect::<Vec<_>>(), 0),
        eval.iter()
            .map(|g| format!("{:.1}", schedule(*g)))
            .collect::<Vec<_>>()
            .join(", "),
        mm(&r_s),
        rho_s
            .iter()
            .map(|r| format!("{r:.2}"))
            .collect::<Vec<_>>()
            .join(", "),
        fmt_list(&eval.iter().map(|g| lookup(*g)).collect::<Vec<_>>(), 0),
        mm(&r_l),
        mm(&r_f),
        mm(&r_rigid),
        spread(&r_s),
        spread(&r_l),
        spread(&r_f),
        SCHEDULE_H_STEP[usize::from(!ctx.quick)] * 1e3,
        SCHEDULE_BISECTIONS[usize::from(!ctx.quick)],
    );
    part.note = rule_note;
    let skip = |cid: &str, what: &str| {
        Claim::skipped(
            cid,
            2,
            "§2.2.3, summary",
            what,
            None,
            "",
            "quick mode: one stiffness, two slopes",
        )
    };
    for (suffix, rule, x, r) in [
        (
            "",
            "least-squares line through the per-slope argmax",
            x_s,
            &r_s,
        ),
        (
            "_lookup",
            "lookup table (argmax K of the nearest fit slope)",
            x_l,
            &r_l,
        ),
    ] {
        let cid = format!("ch2.compliant_stiffness_schedule.robustness_maintained{suffix}");
        let what = format!(
            "\"If the compliance is variable, robustness can be maintained over different slope \
             angles\": with the stiffness schedule K(γ) of a {rule} the step-down limit stays at \
             or above 80 % of its value at the design slope γ = 0.009 over γ = 0.005…0.013 (the \
             report gives no number; 20 % is about the rigid walker's loss from 0.009 to 0.005)"
        );
        part.claims.push(if ctx.quick {
            skip(&cid, &what)
        } else {
            Claim::statement(
                cid,
                2,
                "§2.2.3, summary",
                what,
                Criterion::at_most(
                    "loss 1 − min_γ h(γ)/h(0.009) of the schedule's continuous step-down limit",
                    x,
                    MAX_LOSS,
                ),
            )
            .because(Cause::model_choice(
                format!("the schedule rule ({rule}) over the K grid"),
                "docs/models/compliant-walker.md#stiffness-schedule",
                format!(
                    "losses: line {x_s:.3}, lookup {x_l:.3}, best fixed K = {k_fixed}: {y_f:.3}"
                ),
            ))
        });
        let cid = format!("ch2.compliant_stiffness_schedule.better_than_fixed{suffix}");
        let what = format!(
            "Beyond the report: the schedule of a {rule} loses less robustness over the slope \
             range than the best fixed K, and its worst-case step-down limit is not smaller"
        );
        if ctx.quick {
            continue;
        }
        part.claims.push({
            Claim::check(
                cid,
                2,
                what,
                Criterion::all(
                    "sub-statements that hold: (a) smaller loss than the best fixed K, (b) \
                     worst-case limit not smaller",
                    usize::from(x < y_f) + usize::from(worst(r) >= worst(&r_f)),
                    2,
                ),
            )
            .because(Cause::model_choice(
                format!("the schedule rule ({rule}) over the K grid"),
                "docs/models/compliant-walker.md#stiffness-schedule",
                format!(
                    "loss {x:.3} vs {y_f:.3} (fixed K); worst limit {:.2} vs {:.2} mm",
                    worst(r) * 1e3,
                    worst(&r_f) * 1e3
                ),
            ))
        });
    }
    let seg_note = |segs: &[Segment]| {
        segs.iter()
            .map(|s| {
                format!(
                    "γ = {:.3} (K = {:.1}): {}",
                    s.gamma,
                    s.k,
                    match (s.strides_to_converge, s.failed_at) {
                        (Some(n), _) => format!("converged in {n} strides"),
                        (None, Some(i)) => format!("failed at stride {i}"),
                        (None, None) =>
                            format!("not within {CONV_TOL_LEGS:.0e} in {MAX_STEPS} strides"),
                    }
                )
            })
            .collect::<Vec<_>>()
            .join("; ")
    };
    for (suffix, rule, segs) in [("", "line", segs_s), ("_lookup", "lookup-table", segs_l)] {
        part.claims.push(
            Claim::check(
                format!("ch2.compliant_stiffness_schedule.switching_keeps_walking{suffix}"),
                2,
                format!(
                    "Beyond the report: a walker whose leg stiffness is switched by the {rule} \
                     schedule when the slope changes mid-walk (at a leg swap) keeps walking and \
                     converges to each new cycle"
                ),
                Criterion::all(
                    "segments of the walk over slope changes that converge to their cycle",
                    segs.iter()
                        .filter(|s| s.strides_to_converge.is_some())
                        .count(),
                    plan_slopes.len(),
                ),
            )
            .because(Cause::unexplained("the walk over the slope changes"))
            .note(format!(
                "The {rule} schedule: {}. Same slope changes with the fixed K = {k_fixed}: {}. The \
                 slope turns under the stance foot at a section (the state is re-expressed in \
                 the new slope frame, the trailing foot keeps its penetration of the old \
                 ground); the leg springs keep their length and rate, their stiffness and \
                 damper jump. Largest number of strides to converge (within {CONV_TOL_LEGS:.0e} of \
                 the new cycle): {}.",
                seg_note(segs),
                seg_note(segs_f),
                segs.iter()
                    .filter_map(|s| s.strides_to_converge)
                    .max()
                    .map_or("none".to_string(), |n| n.to_string())
            )),
        );
    }
    // figure
    let mut p1 = Plot::new(
        "Robustness over the slope (ζ_st = 0.15)",
        "γ (rad)",
        "step-down (mm)",
    );
    for &k in &ks {
        p1 = p1.dashed(
            &format!("fixed K = {k}"),
            slopes
                .iter()
                .map(|&g| (g, at(g, k).robustness * 1e3))
                .collect(),
        );
    }
    let p1 = p1
        .line(
            &format!("best fixed K = {k_fixed}"),
            eval.iter().zip(&r_f).map(|(g, r)| (*g, r * 1e3)).collect(),
        )
        .line(
            "scheduled K(γ)",
            eval.iter().zip(&r_s).map(|(g, r)| (*g, r * 1e3)).collect(),
        )
        .line(
            "lookup K(γ)",
            eval.iter().zip(&r_l).map(|(g, r)| (*g, r * 1e3)).collect(),
        )
        .scatter(
            "rigid legs",
            rigid
                .iter()
                .map(|c| (c.gamma, c.robustness * 1e3))
                .collect(),
        )
        .render();
    let p2 = Plot::new("The stiffness schedule", "γ (rad)", "K")
        .scatter("per-slope argmax", argmax.clone())
        .line(
            "K(γ) = a + b γ",
            eval.iter().map(|&g| (g, schedule(g))).collect(),
        )
        .dashed("lookup", eval.iter().map(|&g| (g, lookup(g))).collect())
        .hline(k_fixed, "best fixed K")
        .render();
    let p3 = Plot::new(
        "Walk over slope changes",
        "stride",
        "θ at the section (rad)",
    )
    .line(
        "line schedule",
        trace_s.iter().map(|t| (t.0, t.2)).collect(),
    )
    .line(
        "lookup schedule",
        trace_l.iter().map(|t| (t.0, t.2)).collect(),
    )
    .dashed(
        &format!("fixed K = {k_fixed}"),
        trace_f.iter().map(|t| (t.0, t.2)).collect(),
    )
    .render();
    part.figures.push(Figure::new(
        "compliant_stiffness_schedule",
        None,
        "Beyond the report: leg stiffness as a control input. Left: continuous step-down limit \
         over the slope for fixed leg stiffnesses (dashed), the best fixed K, the schedule K(γ) \
         and rigid legs. Middle: the schedule (per-slope argmax over the K grid and its \
         least-squares line). Right: θ at the section over a walk whose slope changes \
         (0.009 → 0.007 → 0.005 → 0.007 → 0.009 → 0.011 → 0.013 rad in the full run) with the \
         scheduled and the fixed K.",
        panel(&[p1, p2, p3], 3),
    ));
    let rows: Vec<Vec<f64>> = grid
        .iter()
        .chain(&cells2)
        .map(|c| {
            vec![
                c.gamma,
                c.k,
                f64::from(u8::from(c.stable)),
                c.rho,
                c.speed,
                c.robustness,
            ]
        })
        .collect();
    part.tables.push(DataTable::new(
        "compliant_stiffness_schedule",
        &[
            "gamma",
            "K_scaled_nan_rigid",
            "stable",
            "spectral_radius",
            "speed_m_per_s",
            "step_down_m",
        ],
        rows,
    ));
    #[derive(serde::Serialize)]
    struct Snap<'a> {
        argmax: Vec<(f64, f64)>,
        fit: (f64, f64),
        k_fixed: f64,
        scheduled: Vec<f64>,
        lookup: Vec<f64>,
        fixed: Vec<f64>,
        rigid: Vec<f64>,
        walk_scheduled: &'a [Segment],
        walk_lookup: &'a [Segment],
        walk_fixed: &'a [Segment],
    }
    part.snapshots.push(Snapshot::new(
        "ch2_compliant_stiffness_schedule",
        &Snap {
            argmax,
            fit: (a, b),
            k_fixed,
            scheduled: r_s,
            lookup: r_l,
            fixed: r_f,
            rigid: r_rigid,
            walk_scheduled: segs_s,
            walk_lookup: segs_l,
            walk_fixed: segs_f,
        },
        4,
    ));
    Ok(part)
}

// ---------------------------------------------------------------------------------------
// Table 2.1: which chart or model gives the report's eigenvalues?
// ---------------------------------------------------------------------------------------

/// Agreement with a Table 2.1 pair that confirms a hypothesis (fixed before the run): the
/// dominant eigenvalue within 0.01 and the second within 0.005 at every slope. Looser than the
/// printed 4 decimals because 20-sim's model details (BDF, event handling) are not ours.
const HYPOTHESIS_TOL: [f64; 2] = [0.01, 0.005];

/// The rigid-contact compass walker's stride map on `[θ, θ̇]` with `φ̇` at the section set to
/// `phid` (the report: "the legs cannot move relatively to each other, φ̇ ≈ 0").
struct RigidPhiFixed<'a> {
    map: StrideMap<&'a CompassWalker>,
    phid: f64,
}

impl glc::PoincareMap for RigidPhiFixed<'_> {
    fn dim(&self) -> usize {
        2
    }
    fn apply(&self, z: &[f64], jacobian: bool) -> glc::Result<glc::MapOutcome> {
        Ok(match self.map.apply(&[z[0], z[1], self.phid], false)? {
            glc::MapOutcome::Step { z: o, duration, .. } => glc::MapOutcome::Step {
                z: o[..2].to_vec(),
                duration,
                jacobian: if jacobian {
                    Some(self.jacobian_fd(z, glc::FD_STEP)?)
                } else {
                    None
                },
            },
            f @ glc::MapOutcome::Failed { .. } => f,
        })
    }
}

/// The two eigenvalues (by modulus) of a 2-D map's fixed point near `z0`, or None if the
/// walker falls or Newton fails.
fn fixed_point_eigs(map: &impl glc::PoincareMap, z0: &[f64]) -> glc::Result<Option<[f64; 4]>> {
    let o = FixedPointOptions {
        tol: FP_TOL,
        jacobian: glc::JacobianMethod::FiniteDifference,
        max_newton: 12,
        ..FixedPointOptions::default()
    };
    match find_fixed_point(map, z0, &o) {
        Ok(fp) => Ok(Some(eig_pair(&fp.jacobian))),
        Err(glc::Error::TrajectoryFailed { .. } | glc::Error::NoConvergence { .. }) => Ok(None),
        Err(x) => Err(x),
    }
}

/// `[Re λ₁, Im λ₁, Re λ₂, Im λ₂]` of the two largest eigenvalues of `m`.
fn eig_pair(m: &nalgebra::DMatrix<f64>) -> [f64; 4] {
    let v = glc::sorted_eigenvalues(m);
    [v[0].re, v[0].im, v[1].re, v[1].im]
}

fn table_2_1_hypotheses(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch2.compliant_table_2_1_hypotheses";
    let e = err(id);
    let mut part = ChapterPart::new();
    let slopes: Vec<f64> = ctx.pick(vec![0.012], TABLE_SLOPES.to_vec());
    let scale = nalgebra::DMatrix::from_row_slice(2, 2, &[0.4, 0.0, 0.0, 0.8]);
    type Row = Vec<Option<[f64; 4]>>;
    let pr = ctx.progress("Table 2.1 hypotheses", slopes.len() as u64);
    let per_slope: Vec<glc::Result<Row>> = slopes
        .par_iter()
        .map(|&g| {
            let rw = CompassWalker::report_d5_1(g)?;
            let rigid = rigid_fixed_point(g)?;
            let rblock = rigid.jacobian.view((0, 0), (2, 2)).into_owned();
            let phi0 = RigidPhiFixed {
                map: StrideMap::new(&rw, StrideOptions::default()),
                phid: 0.0,
            };
            let (w, c) = cycle_of(report_walker(g)?, 10)?;
            let zf = &c.fixed_point.z;
            let reduced = |base: Vec<f64>| -> glc::Result<Option<[f64; 4]>> {
                let m = CompliantMap::reduced(&w, fp_opts(), base)?;
                fixed_point_eigs(&m, &zf[..2])
            };
            let rest = seed_from_rigid(&w, &zf[..3]);
            let mut rest0 = rest.clone();
            rest0[2] = 0.0;
            let mut frozen0 = zf.clone();
            frozen0[2] = 0.0;
            let mut row: Row = vec![
                Some(eig_pair(&rigid.jacobian)),
                Some(eig_pair(&c.fixed_point.jacobian)),
                Some(eig_pair(&rblock)),
                fixed_point_eigs(&phi0, &rigid.z[..2])?,
                Some(eig_pair(&c.frozen_block.jacobian)),
                reduced(frozen0)?,
                reduced(rest)?,
                reduced(rest0)?,
                Some(eig_pair(&(&c.frozen_block.jacobian * &scale))),
                Some(eig_pair(&(&rblock * &scale))),
                {
                    let j2 = &c.fixed_point.jacobian * &c.fixed_point.jacobian;
                    Some(eig_pair(&j2))
                },
            ];
            // other grounds (full run only): stiffer ground (λ/K fixed), doubled damping
            for (k, lam) in ctx.pick(vec![], vec![(1e7, 5.2e8), (1e6, 1.04e8)]) {
                let p = report_walker(g)?.with_contact(HuntCrossley::new(k, lam, 1.0)?)?;
                row.push(match cycle_of(p, 10) {
                    Ok((_, c)) => Some(eig_pair(&c.fixed_point.jacobian)),
                    Err(glc::Error::TrajectoryFailed { .. } | glc::Error::NoConvergence { .. }) => {
                        None
                    }
                    Err(x) => return Err(x),
                });
            }
            pr.inc();
            Ok(row)
        })
        .collect();
    let per_slope: Vec<Row> = per_slope
        .into_iter()
        .collect::<glc::Result<_>>()
        .map_err(&e)?;
    let names: Vec<(&str, &str)> = vec![
        (
            "rigid_full",
            "rigid-contact compass walker's 3-D section map [θ, θ̇, φ̇] (its two largest \
             multipliers)",
        ),
        (
            "compliant_full",
            "full compliant-ground section map (8-D; its two largest multipliers, our Table 2.1 \
             values)",
        ),
        (
            "rigid_block",
            "rigid contact, 2 × 2 block on [θ, θ̇] of the 3-D map (φ̇ frozen at its fixed-point value)",
        ),
        (
            "rigid_phi_dot_zero",
            "rigid contact, 2-D map on [θ, θ̇] with φ̇ = 0 at every section (the report's φ̇ ≈ 0)",
        ),
        (
            "frozen_block",
            "compliant ground, 2 × 2 block of the full section map (contact state and φ̇ frozen)",
        ),
        (
            "frozen_phi_dot_zero",
            "compliant ground, 2-D map on [θ, θ̇], contact state frozen at the cycle's, φ̇ = 0",
        ),
        (
            "rest_contact",
            "compliant ground, 2-D map on [θ, θ̇], stance contact at rest at the half-weight \
             penetration (ż = v_s = 0), φ̇ at the cycle's",
        ),
        (
            "rest_contact_phi_dot_zero",
            "compliant ground, 2-D map on [θ, θ̇], contact at rest, φ̇ = 0",
        ),
        (
            "scaled_frozen_block",
            "the frozen block with inputs scaled by (0.4, 0.8) and outputs not (J·D, not a \
             similarity)",
        ),
        (
            "scaled_rigid_block",
            "the rigid-contact block with inputs scaled by (0.4, 0.8) (J·D)",
        ),
        (
            "two_step_full",
            "two strides: eigenvalues of J² of the full compliant section map",
        ),
        (
            "ground_k_1e7",
            "full compliant map with a 10× stiffer ground (K = 1e7 N/m, λ = 5.2e8 N·s/m²)",
        ),
        (
            "ground_damping_2x",
            "full compliant map with doubled ground damping (λ = 1.04e8 N·s/m²)",
        ),
    ];
    let n_h = per_slope[0].len();
    let mut rows = Vec::new();
    let mut snap = Vec::new();
    for (h, (name, what)) in names.iter().enumerate().take(n_h) {
        let mut dev = [0.0_f64; 2];
        let mut cells = Vec::new();
        for (g, row) in slopes.iter().zip(&per_slope) {
            let k = TABLE_SLOPES
                .iter()
                .position(|s| s == g)
                .expect("table slope");
            match row[h] {
                Some(v) => {
                    dev[0] = dev[0].max((v[0] - TABLE_EIGS[k][0]).abs().max(v[1].abs()));
                    dev[1] = dev[1].max((v[2] - TABLE_EIGS[k][1]).abs().max(v[3].abs()));
                    cells.push(format!(
                        "γ = {g}: {}",
                        [v[0], v[1], v[2], v[3]]
                            .chunks(2)
                            .map(|z| if z[1].abs() > 1e-9 {
                                format!("{:.4}{:+.4}i", z[0], z[1])
                            } else {
                                format!("{:.4}", z[0])
                            })
                            .collect::<Vec<_>>()
                            .join(", ")
                    ));
                    rows.push(vec![h as f64, *g, v[0], v[1], v[2], v[3]]);
                }
                None => {
                    dev = [f64::INFINITY; 2];
                    cells.push(format!("γ = {g}: no fixed point (falls or Newton fails)"));
                    rows.push(vec![h as f64, *g, f64::NAN, f64::NAN, f64::NAN, f64::NAN]);
                }
            }
        }
        snap.push((name.to_string(), row_snap(&per_slope, h)));
        let cid = format!("ch2.compliant_table_2_1_hypotheses.{name}");
        let what = format!("Table 2.1 lists the eigenvalues of the {what}");
        part.claims.push(if ctx.quick {
            Claim::skipped(
                cid,
                2,
                "§2.2.2, Table 2.1",
                what,
                None,
                "",
                "quick mode: one slope",
            )
        } else {
            Claim::statement(
                cid,
                2,
                "§2.2.2, Table 2.1",
                what,
                Criterion::at_most(
                    "largest deviation from the table over the four slopes in units of the \
                     confirmation tolerance, max(|Δλ₁|/0.01, |Δλ₂|/0.005) (imaginary parts \
                     count)",
                    (dev[0] / HYPOTHESIS_TOL[0]).max(dev[1] / HYPOTHESIS_TOL[1]),
                    1.0,
                ),
            )
            .because(Cause::unexplained(
                "this chart, section or ground at the four Table 2.1 slopes",
            ))
            .note(format!(
                "{}; largest deviations λ₁ {:.4}, λ₂ {:.4}.",
                cells.join("; "),
                dev[0],
                dev[1]
            ))
        });
    }
    part.note = format!(
        "Each hypothesis is a reading of Table 2.1 (report: {}); confirmed only if its two \
         dominant eigenvalues are within {} and {} of the table at every slope (fixed before \
         the run; looser than the printed four decimals because the report's integrator and \
         event handling are not ours). Compliant maps: Radau5 at 10⁻¹²; 2-D maps by central \
         differences.",
        TABLE_SLOPES
            .iter()
            .zip(TABLE_PRINTED)
            .map(|(g, p)| format!("γ = {g}: {}, {}", p[0], p[1]))
            .collect::<Vec<_>>()
            .join("; "),
        HYPOTHESIS_TOL[0],
        HYPOTHESIS_TOL[1]
    );
    part.tables.push(DataTable::new(
        "compliant_table_2_1_hypotheses",
        &[
            "hypothesis",
            "gamma",
            "eig1_re",
            "eig1_im",
            "eig2_re",
            "eig2_im",
        ],
        rows,
    ));
    part.snapshots.push(Snapshot::new(
        "ch2_compliant_table_2_1_hypotheses",
        &snap,
        4,
    ));
    Ok(part)
}

fn row_snap(per_slope: &[Vec<Option<[f64; 4]>>], h: usize) -> Vec<Option<[f64; 4]>> {
    per_slope.iter().map(|r| r[h]).collect()
}
