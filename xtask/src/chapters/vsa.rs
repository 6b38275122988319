//! Chapters 3 and 4: port-based VSA models (vsa-designs) — the closed forms of the four
//! designs against autodiff, the errata, the variable stiffness port and the VSA with a load
//! (energy ledgers), the energy-efficiency analysis, μ of the designs and Figures 4.7, 4.8, 4.10.

use nalgebra::DVector;
use phs_core::ode::{Method, NoEvents, Record, SolverOptions, solve};
use phs_core::{LedgerMethod, PortHamiltonian, simulate_ledger};
use vsa_designs::printed;
use vsa_designs::{
    Antagonistic, BuiltinDesign, Configuration, DatasheetSpec, LoadParams, QuadraticSpringParams,
    StiffnessPort, StiffnessPortParams, VsaDesign, VsaWithLoad, Vsj, datasheet, efficiency_report,
    low_discrepancy, power_flows, velocity_for,
};

use super::Experiment;
use crate::harness::plot::{Heatmap, Plot, panel};
use crate::harness::{
    Cause, ChapterPart, Claim, Criterion, Ctx, DataTable, Figure, HarnessError, Result, Snapshot,
    TextFile, Tolerance,
};

/// The experiments of this module.
pub fn experiments() -> Vec<Experiment> {
    vec![
        Experiment {
            id: "ch3.vsa_eq_3_25_3_34_designs",
            chapter: 3,
            title: "Eqs. 3.25–3.34: the four designs, closed forms against autodiff, and errata",
            run: designs_closed_forms,
        },
        Experiment {
            id: "ch3.vsa_fig_3_4_stiffness_port",
            chapter: 3,
            title: "Figure 3.4 / §3.3.1: the variable stiffness port, K = n²k, energy-free modulation",
            run: stiffness_port,
        },
        Experiment {
            id: "ch3.vsa_eq_3_22_vsa_load_energy",
            chapter: 3,
            title: "Eqs. 3.21–3.22: VSA with a load, energy enters only through the control port",
            run: vsa_load_energy,
        },
        Experiment {
            id: "ch3.vsa_sec_3_4_efficiency",
            chapter: 3,
            title: "§3.4: ker A, stiffness change at constant energy, q-dependence of B",
            run: efficiency,
        },
        Experiment {
            id: "ch3.vsa_datasheet",
            chapter: 3,
            title: "Beyond the report: a VSA datasheet (Grioli et al. 2015) of the four designs",
            run: datasheets,
        },
        Experiment {
            id: "ch4.vsa_eq_4_13_mu_designs",
            chapter: 4,
            title: "Eq. 4.13: μ of the designs (vsaUT μ = 0; antagonistic μ = 1 at s1 = s2)",
            run: mu_designs,
        },
        Experiment {
            id: "ch4.vsa_fig_4_7_4_10_mu_regions",
            chapter: 4,
            title: "Figures 4.7 and 4.10: μ over ṙ for K̇ ∈ {0.2, 0.6, 1.0} across spring loads",
            run: mu_regions,
        },
        Experiment {
            id: "ch4.vsa_fig_4_7_sensitivity",
            chapter: 4,
            title: "Figures 4.7/4.10: dependence on the unstated parameters (loads, R, rate scaling)",
            run: mu_sensitivity,
        },
        Experiment {
            id: "ch4.vsa_fig_4_8_energy_surface",
            chapter: 4,
            title: "Figure 4.8: H(s), the foliations S_r and the energy that cannot reach the output",
            run: energy_surface,
        },
    ]
}

/// Autodiff against a closed form: both exact, so only round-off of O(10) flops on O(1)
/// numbers remains (1e-12 relative to 1 + |value|).
const EXACT_BOUND: f64 = 1e-12;
/// DOPRI5 at rtol 1e-10 / atol 1e-12 over O(10) s with O(1) energies: the ledger closes to
/// the global integration error, ~1e-9; 1e-7 is the bound.
const LEDGER_BOUND: f64 = 1e-7;
/// μ through the inverse problem (SVD) and the ratio P_C⊥/P_C: round-off of O(1) values
/// amplified by 1/|P_C| near the pole P_C = 0 of the grid; 1e-9 relative to 1 + |μ|.
const MU_ROUNDOFF: f64 = 1e-9;
/// Discrete-gradient ledger: exact discrete power balance, so only the round-off of O(10³)
/// steps on energies of O(1) J (plus the Newton tolerance of each step) remains: 1e-10.
const DG_LEDGER_BOUND: f64 = 1e-10;

fn fail(id: &str, e: impl std::fmt::Display) -> HarnessError {
    HarnessError::experiment(id, e)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / (1.0 + b.abs())
}

// ---------------------------------------------------------------------------------------------
// ch3: closed forms and errata
// ---------------------------------------------------------------------------------------------

fn designs_closed_forms(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch3.vsa_eq_3_25_3_34_designs";
    let samples = ctx.pick(50, 500);
    let [ut, aw, ag, vsj] = BuiltinDesign::report_d5_1();
    let (k, l, l0, rad) = (1.0, 1.0, 1.0, 1.0);
    // worst relative deviations: [design][quantity]
    let mut worst = [[0.0_f64; 5]; 4];
    let mut eq_3_24_gap = 0.0_f64;
    let mut rows = Vec::new();
    for i in 0..samples {
        let u: [f64; 3] = low_discrepancy(i);
        // sampling boxes: BuiltinDesign::sample_configuration
        let c = ut.sample_configuration(u).map_err(|e| fail(id, e))?;
        let (q1, q2, r) = (c.q()[0], c.q()[1], c.r());
        let e = ut.evaluate(&c).map_err(|e| fail(id, e))?;
        let a = printed::vsaut_a(l, q1, q2, r);
        worst[0][0] = worst[0][0]
            .max(rel(e.a[(0, 0)], a[0]))
            .max(rel(e.a[(0, 1)], a[1]));
        worst[0][1] = worst[0][1].max(rel(e.b[0], printed::vsaut_b(l, q1)));
        worst[0][2] = worst[0][2].max(rel(e.energy, printed::vsaut_energy(k, l, q1, q2, r)));
        worst[0][3] = worst[0][3].max(rel(e.force, printed::vsaut_force(k, l, q1, q2, r)));
        worst[0][4] = worst[0][4].max(rel(e.stiffness, printed::vsaut_stiffness(k, l, q1)));
        rows.push(vec![0.0, i as f64, q1, q2, r, e.force, e.stiffness]);

        let c = aw.sample_configuration(u).map_err(|e| fail(id, e))?;
        let (q1, q2, r) = (c.q()[0], c.q()[1], c.r());
        let e = aw.evaluate(&c).map_err(|e| fail(id, e))?;
        let a = printed::awas_a(q1, q2, r);
        let b = printed::awas_b(q1, q2, r);
        for ii in 0..2 {
            worst[1][1] = worst[1][1].max(rel(e.b[ii], b[ii]));
            for jj in 0..2 {
                worst[1][0] = worst[1][0].max(rel(e.a[(ii, jj)], a[(ii, jj)]));
            }
        }
        worst[1][2] = worst[1][2].max(rel(e.energy, printed::awas_energy(k, l0, q1, q2, r)));
        worst[1][3] = worst[1][3].max(rel(e.force, printed::awas_force(k, q1, q2, r)));
        worst[1][4] = worst[1][4].max(rel(e.stiffness, printed::awas_stiffness(k, q1, q2, r)));
        eq_3_24_gap = eq_3_24_gap
            .max((printed::stiffness_eq_3_24(e.b.as_slice(), &e.metric) - e.stiffness).abs());
        rows.push(vec![1.0, i as f64, q1, q2, r, e.force, e.stiffness]);

        let c = ag.sample_configuration(u).map_err(|e| fail(id, e))?;
        let (q1, q2, r) = (c.q()[0], c.q()[1], c.r());
        let e = ag.evaluate(&c).map_err(|e| fail(id, e))?;
        worst[2][0] = worst[2][0].max((e.a.clone() - nalgebra::DMatrix::identity(2, 2)).amax());
        worst[2][1] = worst[2][1].max(rel(e.b[0], -rad)).max(rel(e.b[1], rad));
        worst[2][2] = worst[2][2].max(rel(
            e.energy,
            printed::antagonistic_energy(k, rad, q1, q2, r),
        ));
        worst[2][3] = worst[2][3].max(rel(
            e.force,
            printed::antagonistic_force_ch3(k, rad, q1, q2, r),
        ));
        worst[2][4] = worst[2][4].max(rel(
            e.stiffness,
            printed::antagonistic_stiffness(k, rad, q1, q2),
        ));
        rows.push(vec![2.0, i as f64, q1, q2, r, e.force, e.stiffness]);

        let c = vsj.sample_configuration(u).map_err(|e| fail(id, e))?;
        let (q1, q2, r) = (c.q()[0], c.q()[1], c.r());
        let e = vsj.evaluate(&c).map_err(|e| fail(id, e))?;
        let a = printed::vsj_a(rad);
        for ii in 0..2 {
            for jj in 0..2 {
                worst[3][0] = worst[3][0].max(rel(e.a[(ii, jj)], a[(ii, jj)]));
            }
        }
        worst[3][1] = worst[3][1].max(rel(e.b[0], -rad)).max(rel(e.b[1], rad));
        worst[3][2] = worst[3][2].max(rel(e.energy, printed::vsj_energy(k, rad, q1, q2, r)));
        worst[3][3] = worst[3][3].max(rel(e.force, printed::vsj_force_ch3(k, rad, q1, q2, r)));
        worst[3][4] = worst[3][4].max(rel(e.stiffness, printed::vsj_stiffness(k, rad, q2)));
        rows.push(vec![3.0, i as f64, q1, q2, r, e.force, e.stiffness]);
    }

    let mut part = ChapterPart::new();
    part.note = format!(
        "Normalised units k = 1, ℓ = l0 = R = 1 (the report gives no values); {samples} \
         configurations per design from the sampling boxes of docs/models/vsa-designs.md. Ours: \
         exact automatic differentiation of the kinematics λ(q, r) and the energy H(s): \
         A = ∂λ/∂q, B = ∂λ/∂r, F = −Bᵀe_S, K = ∂²H̄/∂r² = −∂F/∂r (the convention (3.24) \
         states). Chapter 4 (§4.5.1–§4.5.3) restates the kinematics, A, B, H̄ and K of designs \
         I, III and IV; the chapter-3 claims cover both places. Measure: max |ours − printed| / \
         (1 + |printed|); both sides are exact, so the bound 1e-12 is round-off."
    );
    let names = [
        ("design_i_vsaut", "Design I (vsaUT)"),
        ("design_ii_awas", "Design II (AwAS)"),
        ("design_iii_antagonistic", "Design III (antagonistic)"),
        ("design_iv_vsj", "Design IV (VSJ)"),
    ];
    // Where each printed quantity stands: [design][A, B, H, F, K].
    let sources: [[&str; 5]; 4] = [
        [
            "(3.26), §4.5.1",
            "(3.26), §4.5.1",
            "§3.5.1, §4.5.1",
            "§3.5.1, §4.5.1",
            "(3.27), §4.5.1",
        ],
        ["(3.29)", "(3.29)", "§3.5.2", "§3.5.2", "(3.30)"],
        [
            "§3.5.3, §4.5.2",
            "§3.5.3, §4.5.2",
            "§3.5.3, §4.5.2",
            "§3.5.3",
            "(3.32), §4.5.2",
        ],
        [
            "§3.5.4, §4.5.3",
            "§3.5.4, §4.5.3",
            "§3.5.4, §4.5.3",
            "§3.5.4",
            "(3.34), §4.5.3",
        ],
    ];
    let quantities = [
        ("A", "A = ∂λ/∂q"),
        ("B", "B = ∂λ/∂r"),
        ("H", "the stored energy H̄(q, r)"),
        ("F", "the output force F = e_I"),
        ("K", "the apparent output stiffness K"),
    ];
    for (d, (slug, title)) in names.iter().enumerate() {
        for (qi, (qn, qwhat)) in quantities.iter().enumerate() {
            let claim = Claim::statement(
                format!("ch3.eq_3_25_3_34.{slug}.{qn}"),
                3,
                sources[d][qi],
                format!("{title}: the printed closed form of {qwhat} equals ours"),
                Criterion::at_most(
                    format!("max |ours − printed| / (1 + |printed|) over {samples} configurations"),
                    worst[d][qi],
                    EXACT_BOUND,
                ),
            );
            let claim = match (d, qi) {
                (1, 3) => claim
                    .because(Cause::erratum("ch3.erratum.awas_force_sign"))
                    .note("the printed F has the opposite sign of −Bᵀe_S"),
                (2, 4) => claim
                    .because(Cause::erratum("ch3.erratum.stiffness_sign"))
                    .note("printed −2kR²(q1 + q2), the literal ∂F/∂r; ours −∂F/∂r = 2kR²(q1 + q2)"),
                (3, 4) => claim
                    .because(Cause::erratum("ch3.erratum.stiffness_sign"))
                    .note("printed −4kR²q2, the literal ∂F/∂r; ours −∂F/∂r = 4kR²q2"),
                _ => claim,
            };
            part.claims.push(claim);
        }
    }
    // ---- errata -----------------------------------------------------------------------------
    part.claims.push(
        Claim::erratum(
            3,
            "stiffness_sign",
            "(3.1), (3.24), (3.27), (3.30), (3.32), (3.34), §3.3.1, §4.5.1–§4.5.3",
            "K := δF/δr (3.1); K = ∂F/∂r = ∂²H/∂r² = k(ℓ/q1)² (3.27), δF = n²k δr (§3.3.1), \
             K = ∂F/∂r = 2kq1² cos(2α) (3.30), but K = ∂F/∂r = −2kR²(q1 + q2) (3.32) and \
             K = −4kR²q2 (3.34)",
            "F = −∂H̄/∂r, so ∂F/∂r = −∂²H̄/∂r²: (3.27), (3.30) and §3.3.1 print −∂F/∂r (the \
             convention (3.24) states: 'the minus sign is omitted'), (3.32) and (3.34) print \
             +∂F/∂r; in the convention of (3.24) K = 2kR²(q1 + q2) and K = 4kR²q2",
            "docs/errata/vsa-designs.md#stiffness-sign",
        )
        .note(format!(
            "Each printed value is right under one of the two readings and wrong under the \
             other: read literally as δF/δr (3.1), (3.32) and (3.34) are right and (3.27), \
             (3.30), §3.3.1 have the wrong sign; in the convention of (3.24) it is the other \
             way round. Measured: designs III and IV differ from the printed K by \
             {:.2} and {:.2} (max relative), designs I and II agree to {:.1e}.",
            worst[2][4],
            worst[3][4],
            worst[0][4].max(worst[1][4])
        )),
    );
    part.claims.push(
        Claim::erratum(
            3,
            "awas_force_sign",
            "§3.5.2",
            "e_I = −q1 cos α (∂H/∂s1 − ∂H/∂s2) = −2kq1² cos α sin α",
            "−q1 cos α (∂H/∂s1 − ∂H/∂s2) = +2kq1² cos α sin α = kq1² sin 2α, since \
             ∂H/∂s1 − ∂H/∂s2 = k(s1 − s2) = −2kq1 sin α",
            "docs/errata/vsa-designs.md#awas-force-sign",
        )
        .note(format!(
            "A sign slip in the last step: the middle expression is right. The printed stiffness \
             (3.30) 2kq1² cos 2α is −∂F/∂r of the correct force (and +∂F/∂r of the printed one). \
             Ours against the printed F: max relative deviation {:.2}.",
            worst[1][3]
        )),
    );
    let c_ex = Configuration::new(&[0.5, 0.3], 0.0).map_err(|e| fail(id, e))?;
    let e_ex = aw.evaluate(&c_ex).map_err(|e| fail(id, e))?;
    part.claims.push(
        Claim::erratum(
            3,
            "eq_3_24_b_depends_on_r",
            "(3.24)",
            "K = Bᵀ (∂²H̄/∂λ²) B, 'where we used that B(q, r̄) is not a function of r'",
            "K = ∂²H̄/∂r² = Bᵀ M B + e_Sᵀ ∂B/∂r; the second term vanishes for designs I, III \
             and IV, whose B does not depend on r, but for design II (B = q1 cos α (1, −1)) it \
             is −2kq1² sin²α",
            "docs/errata/vsa-designs.md#eq-3-24",
        )
        .note(format!(
            "For design II at q = (0.5, 0.3), r = 0: (3.24) gives {:.4} N·m/rad, K = ∂²H̄/∂r² = \
             {:.4} N·m/rad; max |(3.24) − K| over the sampled configurations {eq_3_24_gap:.3} \
             N·m/rad. (3.30) itself is right (it comes from H̄), and (3.24) is right wherever \
             ∂B/∂r = 0.",
            printed::stiffness_eq_3_24(e_ex.b.as_slice(), &e_ex.metric),
            e_ex.stiffness
        )),
    );
    // (3.23): Ḣ = e_Sᵀ A q̇ for dim ker A ≠ 0. Design II has rank A = 1; at α = 0 the springs
    // are equally loaded, e_S ⟂ im A, and Ḣ = 0 for q̇ ∉ ker A.
    let c_ex = Configuration::new(&[0.5, 0.3], 0.3).map_err(|e| fail(id, e))?;
    let e_aw = aw.evaluate(&c_ex).map_err(|e| fail(id, e))?;
    let rep_aw = efficiency_report(&aw, &c_ex).map_err(|e| fail(id, e))?;
    let qd_ex = DVector::from_vec(vec![0.0, 1.0]);
    let a_qd = &e_aw.a * &qd_ex;
    let h_dot = e_aw.e_s.dot(&a_qd);
    part.claims.push(
        Claim::erratum(
            3,
            "eq_3_23_not_iff",
            "(3.23), §3.4.1",
            "if dim(ker A(q, r)) ≠ 0: Ḣ = 0 ⇔ q̇ ∈ ker A(q, r)",
            "Ḣ = e_Sᵀ A q̇ (3.22): '⇐' always holds; '⇒' holds only where rank A = 1 and \
             Aᵀe_S ≠ 0. Counter-example: design II at α = 0, where e_S ⟂ im A",
            "docs/errata/vsa-designs.md#eq-3-23",
        )
        .note(format!(
            "Design II at q = (0.5, 0.3), r = 0.3 (α = 0): dim ker A = {} (rank {}), \
             q̇ = (0, 1) ∉ ker A (‖A q̇‖ = {:.3}), yet Ḣ = {h_dot:.1e} W. The same holds for \
             design I at s = 0. Away from these configurations the equivalence does hold for \
             designs I and II (rank A = 1); it fails generically for designs with rank A ≥ 2 \
             and n > rank A. §3.4.1 needs only '⇐'.",
            rep_aw.kernel_basis.len(),
            rep_aw.rank_a,
            a_qd.norm()
        )),
    );
    part.claims.push(
        Claim::erratum(
            3,
            "eq_3_5_semidefinite",
            "(3.5)",
            "'a positive semi-definite matrix R = Rᵀ > 0'",
            "R = Rᵀ ⪰ 0 (R = Rᵀ > 0 would be definite)",
            "docs/errata.md#eq-3-5",
        )
        .note(
            "Typographic: the words are right, the symbol is not; (3.9) writes R(x) = Rᵀ(x) ≥ 0. \
             A definite R would exclude the common case of damping on some coordinates only.",
        ),
    );

    part.tables.push(DataTable::new(
        "eq_3_25_3_34_samples",
        &["design", "sample", "q1", "q2", "r", "F", "K"],
        rows,
    ));
    part.snapshots.push(Snapshot::new(
        "ch3_vsa_designs_worst_deviation",
        &serde_json::json!({
            "samples": samples,
            "rows_within_bound": worst.iter().flatten().filter(|&&w| w <= EXACT_BOUND).count(),
            "eq_3_24_gap_awas": eq_3_24_gap,
        }),
        4,
    ));
    Ok(part)
}

// ---------------------------------------------------------------------------------------------
// ch3: the variable stiffness port
// ---------------------------------------------------------------------------------------------

fn stiffness_port(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch3.vsa_fig_3_4_stiffness_port";
    let params = StiffnessPortParams::normalised();
    // n(t) sweeps 1 → 2 → 1 … (stiffness ×4)
    let n_of_t = |t: f64| 1.5 - 0.5 * (0.7 * t).cos();
    let port = StiffnessPort::new(params, n_of_t).map_err(|e| fail(id, e))?;
    let t_end = ctx.pick(20.0, 60.0);
    let s0 = 0.8;
    let x0 = [s0, 0.0, 0.0];
    let h0 = port.spring_energy(s0);
    let n_rec = ctx.pick(200, 1200);
    let times: Vec<f64> = (0..=n_rec)
        .map(|i| t_end * i as f64 / n_rec as f64)
        .collect();
    let opts = SolverOptions::new(1e-10, 1e-12)
        .map_err(|e| fail(id, e))?
        .with_record(Record::Times(times));
    let sol =
        solve(Method::Dopri5, &port, 0.0, &x0, t_end, &NoEvents, &opts).map_err(|e| fail(id, e))?;
    let mut rows = Vec::new();
    let (mut ledger, mut w_max, mut k_err) = (0.0_f64, f64::NEG_INFINITY, 0.0_f64);
    let mut worst_mtf = 0.0_f64;
    let mut worst_313 = 0.0_f64;
    for (t, x) in sol.iter() {
        let hs = port.spring_energy(x[0]);
        let hp = port.load_energy(x[1]);
        ledger = ledger.max((hs + hp - h0).abs()).max((x[2] - hp).abs());
        w_max = w_max.max(x[2]);
        let n = port.n(t);
        worst_mtf = worst_mtf.max(
            port.mtf_at(t)
                .map_err(|e| fail(id, e))?
                .max_power_residual(5, 7),
        );
        let h = port
            .structure_at(t)
            .and_then(|d| {
                Ok(d.to_hybrid(&[phs_core::Causality::EffortIn, phs_core::Causality::FlowIn])?)
            })
            .map_err(|e| fail(id, e))?;
        let hm = h.as_matrix();
        // K from the composed structure and the spring law: e_I = D_10 e_S, e_S = k s,
        // ∂s/∂r = D_01 (at f_I = ṙ) → K = −∂e_I/∂r = −D_10 k D_01
        let k_struct = -hm[(1, 0)] * params.spring_constant * hm[(0, 1)];
        k_err = k_err.max(rel(
            k_struct,
            printed::port_stiffness(n, params.spring_constant),
        ));
        worst_313 = worst_313
            .max((hm[(0, 1)] - n).abs())
            .max((hm[(1, 0)] + n).abs())
            .max(hm[(0, 0)].abs())
            .max(hm[(1, 1)].abs());
        rows.push(vec![t, n, port.stiffness(t), x[0], x[1], hs, hp, x[2]]);
    }
    // Clamped output (ṙ = 0): ṡ = n ṙ = 0, so H_s stays while K = n²k changes.
    // Evaluate the model's own rate equations with the load at rest (p = 0) while n sweeps.
    let n_a = port.n(0.0);
    let n_b = port.n(std::f64::consts::PI / 0.7);
    let mut clamped_power = 0.0_f64;
    for i in 0..=200 {
        let t = t_end * i as f64 / 200.0;
        let mut dx = [0.0; 3];
        phs_core::ode::OdeSystem::rhs(&port, t, &[s0, 0.0, 0.0], &mut dx, &mut ())
            .map_err(|e| fail(id, e))?;
        // dH_s/dt = k s ṡ
        clamped_power = clamped_power.max((params.spring_constant * s0 * dx[0]).abs());
    }
    let mut part = ChapterPart::new();
    part.note = format!(
        "The MTF-modulated spring of Figure 3.4 (k = 1 N/m) drives a unit mass; \
         n(t) = 1.5 − 0.5 cos(0.7 t), s(0) = {s0} m, load at rest; DOPRI5 at rtol 1e-10, \
         atol 1e-12 over {t_end} s. The modulation n(t) is a signal, not a power port."
    );
    part.claims.push(
        Claim::statement(
            "ch3.fig_3_4.k_equals_n2k",
            3,
            "§3.3.1",
            "K = n²k: the apparent stiffness of the modulated spring, as the load senses it",
            Criterion::at_most(
                "max |K − n²k| / (1 + n²k) along the run, K = −∂e_I/∂r from the composed Dirac \
                 structure of Fig. 3.4 and H_s = ks²/2",
                k_err,
                EXACT_BOUND,
            ),
        )
        .note(
            "K = −∂F/∂r; the report's δF = n²k δr drops the sign of F = −nks (erratum \
             ch3.erratum.stiffness_sign)",
        ),
    );
    part.claims.push(
        Claim::statement(
            "ch3.fig_3_4.energy_free_modulation",
            3,
            "§3.3.1",
            "Changing n changes the output stiffness in an energy-free way: the energy stored in \
             the spring does not change due to the modulation",
            Criterion::at_most(
                "max |dH_s/dt| (W) from the model's rate equations with the output at rest \
                 while n sweeps over 201 instants",
                clamped_power,
                EXACT_BOUND,
            ),
        )
        .note(format!(
            "ṡ = n ṙ = 0 with the output at rest, for any ṅ; K changes by a factor {:.2} (n from \
             {n_a:.2} to {n_b:.2})",
            (n_b / n_a).powi(2)
        )),
    );
    part.claims.push(Claim::check_bound(
        "ch3.fig_3_4.ledger",
        3,
        "Energy ledger with a moving load (no control port): max |H_s + H_p − H_s(0)| and \
         |W_port − H_p| along the run",
        ledger,
        LEDGER_BOUND,
        "J",
    ));
    part.claims.push(
        Claim::statement(
            "ch3.fig_3_4.port_work_bounded",
            3,
            "§3.3.1",
            "The maximum energy flow through the interaction port is limited by the initial \
             energy present in the storage element",
            Criterion::at_most(
                "max_t W(t) / H_s(0) along the run, W = work delivered to the load (bound 1 + \
                 the ledger bound 1e-7)",
                w_max / h0,
                1.0 + LEDGER_BOUND,
            ),
        )
        .note(format!("H_s(0) = {h0:.3} J")),
    );
    part.claims.push(Claim::statement(
        "ch3.fig_3_4.structure_is_3_13",
        3,
        "(3.11)–(3.13), Fig. 3.4",
        "Composing the MTF (3.11) with the 1-junction (3.12) gives (3.13): f_S = n f_I and \
         e_I = −n e_S",
        Criterion::at_most(
            "max deviation of the composed hybrid matrix (phs-core DiracStructure::compose, \
             to_hybrid) from [[0, n], [−n, 0]] along the run; bound: SVD/LU round-off",
            worst_313,
            1e-12,
        ),
    ));
    part.claims.push(Claim::check_bound(
        "ch3.fig_3_4.mtf_power_continuity",
        3,
        "The MTF of Figure 3.4 (phs-core Mtf) is power continuous at every recorded n(t): max \
         normalised |⟨e|f⟩| over sampled elements",
        worst_mtf,
        1e-12,
        "",
    ));
    let col = |i: usize| -> Vec<(f64, f64)> { rows.iter().map(|r| (r[0], r[i])).collect() };
    let total: Vec<(f64, f64)> = rows.iter().map(|r| (r[0], r[5] + r[6])).collect();
    let energies = Plot::new(
        "Variable stiffness port (Fig. 3.4) with a unit mass: energies",
        "t (s)",
        "energy (J)",
    )
    .line("spring energy H_s", col(5))
    .line("load energy H_p", col(6))
    .dashed("work through the port W", col(7))
    .line("H_s + H_p", total)
    .hline(h0, "H_s(0)")
    .render();
    let stiff = Plot::new("Modulation", "t (s)", "K (N/m)")
        .line("K = n² k", col(2))
        .render();
    let svg = panel(&[energies, stiff], 2);
    part.figures.push(Figure::new(
        "fig_3_4_stiffness_port",
        Some("3.4"),
        "The MTF-modulated spring of Figure 3.4 driving a unit mass while n(t) varies: K = n²k \
         changes fourfold, H_s + H_p stays constant, and the work delivered to the load never \
         exceeds the initial spring energy (the report draws only the bond graph).",
        svg,
    ));
    part.tables.push(DataTable::new(
        "fig_3_4_stiffness_port",
        &[
            "t_s",
            "n",
            "K_N_per_m",
            "s_m",
            "p_kg_m_per_s",
            "Hs_J",
            "Hp_J",
            "W_J",
        ],
        rows,
    ));
    Ok(part)
}

// ---------------------------------------------------------------------------------------------
// ch3: the VSA with a load (3.21)–(3.22)
// ---------------------------------------------------------------------------------------------

fn vsa_load_energy(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch3.vsa_eq_3_22_vsa_load_energy";
    let t_end = ctx.pick(3.0, 10.0);
    let opts = SolverOptions::new(1e-10, 1e-12).map_err(|e| fail(id, e))?;
    let configs = [
        Configuration::new(&[0.6, 0.0], 0.1).map_err(|e| fail(id, e))?,
        Configuration::new(&[0.5, 0.1], 0.05).map_err(|e| fail(id, e))?,
        Configuration::new(&[0.55, 0.65], 0.05).map_err(|e| fail(id, e))?,
        Configuration::new(&[std::f64::consts::FRAC_PI_2, 0.6], 0.05).map_err(|e| fail(id, e))?,
    ];
    let mut part = ChapterPart::new();
    part.note = format!(
        "Each design of §3.5 with a 0.5 kg load as the port-Hamiltonian system (3.21), driven by          q̇ = (0.05 sin t, 0.04 cos 1.7t) over {t_end} s; phs-core simulate_ledger with DOPRI5          at rtol 1e-10 (bound 1e-7 J: global integration error) and with the discrete-gradient          method, whose discrete power balance is exact (bound 1e-10 J: round-off and the Newton          tolerance). The spring and the load exchange energy only through the Dirac structure."
    );
    let mut plot = Plot::new(
        "VSA + load (3.21): H(t) − H(0) against the control work ∫yᵀu dt",
        "t (s)",
        "energy (J)",
    );
    let mut rows = Vec::new();
    let mut snap = Vec::new();
    for (di, (d, c)) in BuiltinDesign::report_d5_1()
        .iter()
        .zip(&configs)
        .enumerate()
    {
        let sys = VsaWithLoad::new(*d, LoadParams { mass: 0.5 }).map_err(|e| fail(id, e))?;
        let s = d.spring_state(c).map_err(|e| fail(id, e))?;
        let mut x0v: Vec<f64> = s.iter().copied().collect();
        x0v.push(0.0);
        x0v.extend(c.q().iter());
        x0v.push(c.r());
        let x0 = DVector::from_vec(x0v);
        let control = |t: f64| DVector::from_vec(vec![0.05 * t.sin(), 0.04 * (1.7 * t).cos()]);
        let adaptive = LedgerMethod::Adaptive {
            method: Method::Dopri5,
            options: opts.clone(),
        };
        let led =
            simulate_ledger(&sys, control, 0.0, &x0, t_end, &adaptive).map_err(|e| fail(id, e))?;
        let h0 = led.initial;
        let ledger = led.max_abs_residual();
        let (mut drift, mut work) = (0.0_f64, 0.0_f64);
        let mut dom_ok = true;
        let mut pts = Vec::new();
        let mut pts_w = Vec::new();
        let (m, n) = (d.dims().springs, d.dims().dof);
        for row in &led.rows {
            let x = &row.x;
            work = work.max(row.supplied.abs());
            match Configuration::new(&x[m + 1..m + 1 + n], x[m + 1 + n])
                .and_then(|cc| d.spring_state(&cc))
            {
                Ok(sl) => {
                    for i in 0..m {
                        drift = drift.max((sl[i] - x[i]).abs());
                    }
                }
                Err(_) => dom_ok = false,
            }
            pts.push((row.t, row.stored - h0));
            pts_w.push((row.t, row.supplied));
            rows.push(vec![di as f64, row.t, row.stored - h0, row.supplied]);
        }
        // the same run with the discrete-gradient method: the ledger closes to round-off
        let dg = simulate_ledger(
            &sys,
            control,
            0.0,
            &x0,
            t_end,
            &LedgerMethod::DiscreteGradient { h: 0.01 },
        )
        .map_err(|e| fail(id, e))?;
        let dg_residual = dg.max_abs_residual();
        // zero input: H constant
        let free = simulate_ledger(
            &sys,
            |_t: f64| DVector::zeros(2),
            0.0,
            &x0,
            t_end,
            &adaptive,
        )
        .map_err(|e| fail(id, e))?;
        let free_dh = (free.last().stored - h0).abs();
        let slug = ["vsaut", "awas", "antagonistic", "vsj"][di];
        part.claims.push(
            Claim::check_bound(
                format!("ch3.eq_3_22.{slug}.ledger"),
                3,
                format!(
                    "{}: dH/dt = yᵀu (3.22) — max |H(t) − H(0) − ∫yᵀu dt| over the run",
                    d.name()
                ),
                if dom_ok { ledger } else { f64::INFINITY },
                LEDGER_BOUND,
                "J",
            )
            .note(format!(
                "control work reached {work:.2e} J; drift of the invariant s − λ(q, r) \
                 {drift:.1e}; {}",
                if dom_ok {
                    "the state stayed in the design's domain"
                } else {
                    "the state left the design's domain"
                }
            )),
        );
        part.claims.push(Claim::check_bound(
            format!("ch3.eq_3_22.{slug}.ledger_discrete_gradient"),
            3,
            format!(
                "{}: the same ledger with the discrete-gradient method (h = 0.01 s): max residual",
                d.name()
            ),
            dg_residual,
            DG_LEDGER_BOUND,
            "J",
        ));
        part.claims.push(Claim::statement(
            format!("ch3.eq_3_22.{slug}.no_input"),
            3,
            "(3.22)",
            format!(
                "{}: energy can be added to the system only via the control port",
                d.name()
            ),
            Criterion::at_most(
                "|H(t_end) − H(0)| (J) with u = q̇ = 0, bound: the ledger bound 1e-7 J",
                free_dh,
                LEDGER_BOUND,
            ),
        ));
        snap.push(serde_json::json!({"design": slug, "work": work, "domain_kept": dom_ok}));
        plot = plot
            .line(&format!("{slug}: H − H(0)"), pts)
            .dashed(&format!("{slug}: ∫yᵀu"), pts_w);
    }
    let (skew, flow) = eq_3_21_structure(id, ctx.pick(50, 500))?;
    part.claims.push(Claim::statement(
        "ch3.eq_3_21.j_skew_symmetric",
        3,
        "(3.21), (3.22)",
        "The interconnection matrix J(x) of the VSA with a load (3.21) is skew-symmetric, so \
         the Dirac structure conserves power (eᵀJ(x)e = 0 for every effort e)",
        Criterion::at_most(
            "max over states of the four designs and random efforts of max(|J + Jᵀ|, |eᵀJe| / \
             |e|²) / max(1, max|J|), J as (3.21) assembles it from each design's B(q, r); bound: \
             round-off of the products",
            skew,
            EXACT_BOUND,
        ),
    ));
    part.claims.push(Claim::check_bound(
        "ch3.eq_3_21.flow_is_the_vsa_with_load",
        3,
        "ẋ = J(x)∂H/∂x + g(x)u (3.21) is the VSA with its load: ṗ equals the output force F of \
         the design (3.19)–(3.20), ṡ the rate of λ(q, r) along (q̇, ṙ = p/m) by central \
         differences; max relative deviation over the sampled states",
        flow,
        FD_BOUND,
        "",
    ));
    part.figures.push(Figure::new(
        "eq_3_22_vsa_load_energy",
        None,
        "Each design of §3.5 with a 0.5 kg load as the port-Hamiltonian system (3.21): the stored \
         energy follows the control work exactly (solid = H − H(0), dashed = ∫yᵀu dt).",
        plot.render(),
    ));
    part.tables.push(DataTable::new(
        "eq_3_22_vsa_load_energy",
        &["design", "t_s", "dH_J", "W_control_J"],
        rows,
    ));
    part.snapshots
        .push(Snapshot::new("ch3_vsa_load_energy", &snap, 4));
    Ok(part)
}

/// Central differences of λ(q, r) with step 1e-5: truncation ~1e-10 and round-off ~1e-11
/// relative on O(1) springs; 1e-7 leaves margin for the steeper corners of the domains.
const FD_BOUND: f64 = 1e-7;

/// (3.21) at `samples` states per design: the skew-symmetry defect of J (and the power eᵀJe
/// of random efforts), and the largest deviation of the flow from the design's force and from
/// central differences of λ(q, r).
fn eq_3_21_structure(id: &str, samples: usize) -> Result<(f64, f64)> {
    let (mut skew, mut flow) = (0.0_f64, 0.0_f64);
    let h = 1e-5;
    for d in BuiltinDesign::report_d5_1() {
        let sys = VsaWithLoad::new(d, LoadParams { mass: 0.5 }).map_err(|e| fail(id, e))?;
        let (m, n) = (d.dims().springs, d.dims().dof);
        for i in 0..samples {
            let u: [f64; 6] = low_discrepancy(i);
            let c = d
                .sample_configuration([u[0], u[1], u[2]])
                .map_err(|e| fail(id, e))?;
            let s = d.spring_state(&c).map_err(|e| fail(id, e))?;
            let p = 2.0 * u[3] - 1.0;
            let mut xv: Vec<f64> = s.iter().copied().collect();
            xv.push(p);
            xv.extend(c.q().iter());
            xv.push(c.r());
            let x = DVector::from_vec(xv);
            let j = sys.structure(&x).as_matrix().clone();
            let scale = j.amax().max(1.0);
            let e = DVector::from_fn(x.len(), |k, _| {
                ((k as f64 + 1.0) * (1.0 + u[4]) * 7.1).sin() + u[5]
            });
            let power = (e.dot(&(&j * &e)) / e.norm_squared()).abs();
            skew = skew.max((&j + j.transpose()).amax().max(power) / scale);
            let qd = DVector::from_vec(vec![2.0 * u[4] - 1.0, 2.0 * u[5] - 1.0]);
            let xd = sys.dynamics(&x, &qd);
            let force = d.force(&c).map_err(|e| fail(id, e))?;
            flow = flow.max(rel(xd[m], force));
            let r_dot = p / sys.load().mass;
            let at = |t: f64| -> Result<DVector<f64>> {
                let q: Vec<f64> = (0..n).map(|k| c.q()[k] + t * qd[k]).collect();
                let cc = Configuration::new(&q, c.r() + t * r_dot).map_err(|e| fail(id, e))?;
                d.spring_state(&cc).map_err(|e| fail(id, e))
            };
            let fd = (at(h)? - at(-h)?) / (2.0 * h);
            for k in 0..m {
                flow = flow.max(rel(xd[k], fd[k]));
            }
        }
    }
    Ok((skew, flow))
}

// ---------------------------------------------------------------------------------------------
// ch3: §3.4 efficiency analysis
// ---------------------------------------------------------------------------------------------

fn efficiency(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch3.vsa_sec_3_4_efficiency";
    let samples = ctx.pick(20, 200);
    let mut part = ChapterPart::new();
    part.note = format!(
        "{samples} configurations per design from the sampling boxes of          docs/models/vsa-designs.md; ker A by SVD and ∂K/∂q by autodiff (vsa_designs::         efficiency_report). The report states that the lever-arm designs are energy efficient          (§4.5.1, after [29]) and that changing K at constant energy needs a B that depends on q          (§3.4.2)."
    );
    let expected = [true, true, false, false];
    let mut snap = Vec::new();
    for (di, d) in BuiltinDesign::report_d5_1().iter().enumerate() {
        let mut n_eff = 0;
        let mut n_bq = 0;
        let (mut max_rank, mut max_kernel, mut max_dk) = (0usize, 0usize, 0.0_f64);
        let mut min_dk = f64::INFINITY;
        for i in 0..samples {
            let u: [f64; 3] = low_discrepancy(i);
            let c = d.sample_configuration(u).map_err(|e| fail(id, e))?;
            let rep = efficiency_report(d, &c).map_err(|e| fail(id, e))?;
            n_eff += usize::from(rep.energy_efficient);
            n_bq += usize::from(rep.b_depends_on_q);
            max_rank = max_rank.max(rep.rank_a);
            max_kernel = max_kernel.max(rep.kernel_basis.len());
            min_dk = min_dk.min(
                rep.stiffness_change_in_kernel
                    .iter()
                    .fold(f64::INFINITY, |a, v| a.min(v.abs())),
            );
            max_dk = max_dk.max(
                rep.stiffness_change_in_kernel
                    .iter()
                    .fold(0.0_f64, |a, v| a.max(v.abs())),
            );
        }
        let slug = ["vsaut", "awas", "antagonistic", "vsj"][di];
        let frac = n_eff as f64 / samples as f64;
        let (source, passed) = if expected[di] {
            ("§3.4, §4.5.1", n_eff)
        } else {
            ("§3.4.2, §4.5.2, §4.5.3", samples - n_eff)
        };
        part.claims.push(
            Claim::statement(
                format!("ch3.sec_3_4.{slug}.energy_efficient"),
                3,
                source,
                format!(
                    "{} is {}energy efficient in the sense of §3.1: some q̇ ∈ ker A changes K",
                    d.name(),
                    if expected[di] { "" } else { "not " }
                ),
                Criterion::all(
                    format!(
                        "sampled configurations where it is {}energy efficient",
                        if expected[di] { "" } else { "not " }
                    ),
                    passed,
                    samples,
                ),
            )
            .note(if max_kernel == 0 {
                format!(
                    "{}: rank A = {max_rank}, ker A = {{0}}, every motion of q changes the \
                     spring state; B depends on q in {n_bq}/{samples} configurations",
                    d.name()
                )
            } else {
                format!(
                    "dim ker A = {max_kernel}; |∂K/∂q · v| for unit v ∈ ker A ranges over \
                     [{min_dk:.3}, {max_dk:.3}]; B depends on q in {n_bq}/{samples} \
                     configurations"
                )
            }),
        );
        snap.push(
            serde_json::json!({"design": slug, "efficient_fraction": frac, "b_depends_on_q": n_bq}),
        );
    }
    part.snapshots
        .push(Snapshot::new("ch3_vsa_efficiency", &snap, 4));
    Ok(part)
}

// ---------------------------------------------------------------------------------------------
// ch3: datasheet
// ---------------------------------------------------------------------------------------------

/// External load (normalised N or N·m) held at rest for the loaded variant of the datasheet:
/// small enough that every design stays inside its domain over its box.
const HELD_LOAD: f64 = 0.05;

fn datasheets(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch3.vsa_datasheet";
    let grid = ctx.pick(15, 41);
    let half_pi = std::f64::consts::FRAC_PI_2;
    // Boxes: designs III and IV span the same stiffness range 0.8–4.0 so they compare equally.
    let boxes: [Vec<(f64, f64)>; 4] = [
        vec![(0.3, 1.2), (-0.1, 0.1)],
        vec![(0.1, 1.0), (-0.3, 0.3)],
        vec![(0.2, 1.0), (0.2, 1.0)],
        vec![(half_pi - 0.3, half_pi + 0.3), (0.2, 1.0)],
    ];
    let r_guess = [0.0, 0.0, 0.0, 0.0];
    let mut part = ChapterPart::new();
    let mut plots = Vec::new();
    let mut rows = Vec::new();
    let mut snap = Vec::new();
    let mut costs = Vec::new();
    let mut side = Vec::new();
    let mut curve_rows = Vec::new();
    let mut loaded_rows = Vec::new();
    let mut markdown = String::from(
        "# VSA datasheets of the four designs of D5.1\n\nAfter Grioli et al. 2015. Generated by \
         `cargo xtask reproduce` (experiment ch3.vsa_datasheet).\n\n",
    );
    for (di, d) in BuiltinDesign::report_d5_1().iter().enumerate() {
        let spec = DatasheetSpec {
            q_box: boxes[di].clone(),
            grid,
            r_guess: r_guess[di],
            held_load: 0.0,
            presets: 4,
            max_deflection: 0.1,
            curve_points: 21,
            path_points: ctx.pick(50, 400),
        };
        let sheet = datasheet(d, &spec).map_err(|e| fail(id, e))?;
        let loaded = datasheet(
            d,
            &DatasheetSpec {
                held_load: HELD_LOAD,
                ..spec.clone()
            },
        )
        .map_err(|e| fail(id, e))?;
        let cl = &loaded.stiffness_change;
        let c = &sheet.stiffness_change;
        let slug = ["vsaut", "awas", "antagonistic", "vsj"][di];
        for (sheet, suffix, what) in [
            (&sheet, "", "unloaded"),
            (&loaded, "_loaded", "under the held load"),
        ] {
            let json = sheet.to_json().map_err(|e| fail(id, e))?;
            part.files.push(TextFile::new(
                format!("datasheet_{slug}{suffix}.json"),
                format!("datasheet of {} ({what}), JSON", d.name()),
                json,
            ));
            markdown.push_str(&sheet.to_markdown());
            markdown.push('\n');
        }
        rows.push(vec![
            di as f64,
            sheet.stiffness_min,
            sheet.stiffness_max,
            sheet.max_elastic_energy,
            c.net_energy,
            c.naive_path.unwrap_or(f64::NAN),
            c.cheapest_path.unwrap_or(f64::NAN),
        ]);
        costs.push(c.cheapest_path.unwrap_or(f64::NAN));
        side.push(format!(
            "{}: K {:.3}–{:.3}, max energy {:.3} J, K_min→K_max cost net {:.3} / naive {} / \
             cheapest {} J",
            d.name(),
            sheet.stiffness_min,
            sheet.stiffness_max,
            sheet.max_elastic_energy,
            c.net_energy,
            c.naive_path.map_or("—".into(), |v| format!("{v:.3}")),
            c.cheapest_path.map_or("—".into(), |v| format!("{v:.3}")),
        ));
        side.push(format!(
            "  under a held load {HELD_LOAD}: net {:.2e} / naive {} / cheapest {} J",
            cl.net_energy,
            cl.naive_path.map_or("—".into(), |v| format!("{v:.2e}")),
            cl.cheapest_path.map_or("—".into(), |v| format!("{v:.2e}")),
        ));
        loaded_rows.push(vec![
            di as f64,
            loaded.stiffness_min,
            loaded.stiffness_max,
            cl.net_energy,
            cl.naive_path.unwrap_or(f64::NAN),
            cl.cheapest_path.unwrap_or(f64::NAN),
        ]);
        for (pi, cv) in sheet.curves.iter().enumerate() {
            for pt in &cv.points {
                curve_rows.push(vec![
                    di as f64,
                    pi as f64,
                    cv.stiffness,
                    pt.deflection,
                    pt.force,
                ]);
            }
        }
        snap.push(serde_json::json!({
            "design": slug,
            "k_min": sheet.stiffness_min,
            "k_max": sheet.stiffness_max,
            "max_energy": sheet.max_elastic_energy,
            "net": c.net_energy,
            "naive": c.naive_path,
            "cheapest": c.cheapest_path,
        }));
        let mut p = Plot::new(d.name(), "deflection δ = r − r_eq", "F");
        for cv in &sheet.curves {
            p = p.line(
                &format!("K = {:.2}", cv.stiffness),
                cv.points
                    .iter()
                    .map(|pt| (pt.deflection, pt.force))
                    .collect(),
            );
        }
        plots.push(p.size(460.0, 340.0).render());
    }
    let matches = [
        costs[0].abs() <= EXACT_BOUND,
        costs[1].abs() <= EXACT_BOUND,
        costs[2] > 0.0,
        costs[3] > 0.0,
    ];
    part.claims.push(
        Claim::statement(
            "ch3.datasheet.lever_designs_change_stiffness_for_free",
            3,
            "§3.4, §4.5.1",
            "In datasheet form: unloaded, the lever-arm designs (vsaUT, AwAS) go from minimum to \
             maximum stiffness at zero static energy cost, the antagonistic designs (III, IV) do \
             not",
            Criterion::all(
                "designs whose cheapest-path cost K_min → K_max matches (zero for I and II within \
                 1e-12 J, positive for III and IV)",
                matches.iter().filter(|&&m| m).count(),
                4,
            ),
        )
        .note(format!(
            "cheapest-path positive motor work: vsaUT {:.2e} J, AwAS {:.2e} J, antagonistic \
             {:.4} J, VSJ {:.4} J (III and IV over the same stiffness range 0.8–4.0: equal, as \
             their spring states at equilibrium coincide). Static, quasi-equilibrium F = 0; motors \
             do not regenerate.",
            costs[0], costs[1], costs[2], costs[3]
        )),
    );
    part.figures.push(Figure::new(
        "datasheet_force_deflection",
        None,
        format!(
            "Side by side — {}. Datasheet (after Grioli et al. 2015): force–deflection curves of \
             the four designs at four \
         stiffness presets each, over the configuration boxes of docs/models/vsa-designs.md \
         (normalised parameters). vsaUT is linear in δ (s ∝ r); AwAS follows kq1² sin 2α; the \
         antagonistic quadratic springs give a linear characteristic too, F = kR(s1 − s2)(s1 + s2) \
         with s1 + s2 independent of r — the classic reason for quadratic springs: stiffness set by \
         the preload alone.",
            side.join("; ")
        ),
        panel(&plots, 2),
    ));
    part.tables.push(DataTable::new(
        "datasheet_summary",
        &[
            "design",
            "K_min",
            "K_max",
            "max_elastic_energy_J",
            "net_energy_J",
            "naive_path_J",
            "cheapest_path_J",
        ],
        rows,
    ));
    part.tables.push(DataTable::new(
        "datasheet_held_load",
        &[
            "design",
            "K_min",
            "K_max",
            "net_work_J",
            "naive_path_J",
            "cheapest_path_J",
        ],
        loaded_rows,
    ));
    part.tables.push(DataTable::new(
        "datasheet_force_deflection",
        &["design", "preset", "K", "deflection", "force"],
        curve_rows,
    ));
    part.files.push(TextFile::new(
        "datasheets.md",
        "the four datasheets (unloaded and under the held load) side by side, Markdown",
        markdown,
    ));
    part.snapshots
        .push(Snapshot::new("ch3_vsa_datasheet", &snap, 5));
    Ok(part)
}

// ---------------------------------------------------------------------------------------------
// ch4: μ of the designs
// ---------------------------------------------------------------------------------------------

fn mu_designs(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch4.vsa_eq_4_13_mu_designs";
    let samples = ctx.pick(100, 1000);
    let [ut, aw, ag, vsj] = BuiltinDesign::report_d5_1();
    let (mut mu_ut, mut split, mut mu_eq) = (0.0_f64, 0.0_f64, 0.0_f64);
    let mut n_ut = 0;
    for i in 0..samples {
        let u: [f64; 5] = low_discrepancy(i);
        let qd = DVector::from_vec(vec![2.0 * u[3] - 1.0, 2.0 * u[4] - 1.0]);
        let u3 = [u[0], u[1], u[2]];
        let c = ut.sample_configuration(u3).map_err(|e| fail(id, e))?;
        let pf = power_flows(&ut, &c, &qd).map_err(|e| fail(id, e))?;
        if let Ok(mu) = pf.mu() {
            mu_ut = mu_ut.max(mu.abs());
            n_ut += 1;
        }
        split = split.max(pf.split_residual().abs() / (1.0 + pf.scale));
        let c = aw.sample_configuration(u3).map_err(|e| fail(id, e))?;
        let pf = power_flows(&aw, &c, &qd).map_err(|e| fail(id, e))?;
        split = split.max(pf.split_residual().abs() / (1.0 + pf.scale));
        for d in [ag, vsj] {
            let s = 0.1 + u[0];
            let c = match d {
                BuiltinDesign::Antagonistic(a) => a.configuration_at(s, s, u[2] - 0.5),
                BuiltinDesign::Vsj(v) => v.configuration_at(s, s, u[2] - 0.5),
                _ => unreachable!("two-spring designs"),
            }
            .map_err(|e| fail(id, e))?;
            let pf = power_flows(&d, &c, &qd).map_err(|e| fail(id, e))?;
            if let Ok(mu) = pf.mu() {
                mu_eq = mu_eq.max((mu - 1.0).abs());
            }
            split = split.max(pf.split_residual().abs() / (1.0 + pf.scale));
        }
    }
    let mut part = ChapterPart::new();
    part.note = format!(
        "Normalised units k = ℓ = R = 1; {samples} configurations from the sampling boxes of \
         docs/models/vsa-designs.md with control rates q̇ uniform in [−1, 1]². Ours: the \
         M-orthonormal frame S_b built numerically from M = ∂²H/∂s² and B (vsa_designs::\
         power_flows). Closed forms are exact on both sides: bound 1e-12 (round-off)."
    );
    part.claims.push(
        Claim::statement(
            "ch4.eq_4_13.vsaut_mu_zero",
            4,
            "§4.5.1",
            "μ = 0 for the lever-arm design (vsaUT, one spring): C⊥ has zero dimension, so no \
             control power is lost",
            Criterion::at_most(
                format!("max |μ| over the {n_ut} samples with P_C ≠ 0"),
                mu_ut,
                EXACT_BOUND,
            ),
        )
        .note("with m = 1, im B spans T_sS and there is no b⊥"),
    );
    part.claims.push(
        Claim::statement(
            "ch4.eq_4_13.equal_loads_mu_one",
            4,
            "§4.5.2, (4.16)",
            "P∥ = ⟨dH∥|ṡ_q∥⟩ = 0 if s1 = s2, and hence μ = 1 (antagonistic design and VSJ)",
            Criterion::at_most(
                "max |μ − 1| over random equal loads s1 = s2 ∈ [0.1, 1.1] and control rates, both \
                 designs",
                mu_eq,
                EXACT_BOUND,
            ),
        )
        .note("dH∥ ∝ s2² − s1² = 0 (4.16), so all control power goes to C⊥"),
    );
    part.claims.push(Claim::check_bound(
        "ch4.eq_4_11_4_12.split_power_continuous",
        4,
        "P_C∥ + P_C⊥ = P_C (§4.3.2) for all four designs: max |P_C∥ + P_C⊥ − P_C| / (1 + scale)",
        split,
        EXACT_BOUND,
        "",
    ));
    // The closed forms of §4.5.2 (M, S_b), (4.16) (dH^b) and §4.5.3 (S_b⁻¹ A q̇) against the
    // numerical frame.
    let (mut dev_m, mut dev_sb, mut dev_dh, mut dev_sq) = (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
    for i in 0..samples {
        let u: [f64; 5] = low_discrepancy(i);
        let c = vsj
            .sample_configuration([u[0], u[1], u[2]])
            .map_err(|e| fail(id, e))?;
        let qd = DVector::from_vec(vec![2.0 * u[3] - 1.0, 2.0 * u[4] - 1.0]);
        let pf = power_flows(&vsj, &c, &qd).map_err(|e| fail(id, e))?;
        let ev = vsj.evaluate(&c).map_err(|e| fail(id, e))?;
        let s = &ev.s;
        let sb = printed::quadratic_sb(1.0, s[0], s[1]);
        let dh = printed::quadratic_dh_b(1.0, s[0], s[1]);
        let sq = printed::vsj_sq_b(1.0, 1.0, s[0], s[1], qd[0], qd[1]);
        let m_printed = [[2.0 * s[0], 0.0], [0.0, 2.0 * s[1]]];
        for a in 0..2 {
            for b in 0..2 {
                dev_sb = dev_sb.max(rel(pf.frame.s_b[(a, b)], sb[(a, b)]));
                dev_m = dev_m.max(rel(ev.metric[(a, b)], m_printed[a][b]));
            }
            dev_dh = dev_dh.max(rel(pf.dh_b[a], dh[a]));
            dev_sq = dev_sq.max(rel(pf.s_dot_q_b[a], sq[a]));
        }
    }
    for (slug, source, what, dev) in [
        (
            "ch4.sec_4_5_2.metric",
            "§4.5.2",
            "The metric M = ∂²H/∂s² = diag(2ks1, 2ks2) of the quadratic springs",
            dev_m,
        ),
        (
            "ch4.sec_4_5_2.s_b",
            "§4.5.2, (4.7)",
            "The M-orthonormal frame S_b = [b∥ b⊥] of the quadratic-spring designs, \
             b∥ = (−1, 1)/√(2k(s1 + s2)), b⊥ = (√(s2/s1), √(s1/s2))/√(2k(s1 + s2))",
            dev_sb,
        ),
        (
            "ch4.eq_4_16.dh_b",
            "(4.16)",
            "(dH∥, dH⊥) = dH S_b of the quadratic springs",
            dev_dh,
        ),
        (
            "ch4.sec_4_5_3.s_dot_q_b",
            "§4.5.3",
            "(ṡ_q∥, ṡ_q⊥) = S_b⁻¹ A q̇ of the VSJ",
            dev_sq,
        ),
    ] {
        part.claims.push(Claim::statement(
            slug,
            4,
            source,
            format!("{what}: the printed closed form equals ours"),
            Criterion::at_most(
                format!(
                    "max |ours − printed| / (1 + |printed|) over {samples} VSJ configurations and \
                     control rates"
                ),
                dev,
                EXACT_BOUND,
            ),
        ));
    }
    // (4.9): ṡ_r⊥ = 0 — the output's rate has no component along b⊥. Any frame whose first
    // column spans im B has it by construction; what can fail is that the printed frame S_b
    // of §4.5.2 has its b∥ along B, so it is judged with the printed S_b (quadratic springs).
    let mut sr_perp = 0.0_f64;
    for i in 0..samples {
        let u: [f64; 3] = low_discrepancy(i);
        for d in [ag, vsj] {
            let c = d.sample_configuration(u).map_err(|e| fail(id, e))?;
            let (_, b) = d.jacobians(&c).map_err(|e| fail(id, e))?;
            let s = d.spring_state(&c).map_err(|e| fail(id, e))?;
            let Some(inv) = printed::quadratic_sb(1.0, s[0], s[1]).try_inverse() else {
                sr_perp = f64::INFINITY;
                continue;
            };
            // ṡ_r^b = S_b⁻¹ B ṙ with ṙ = 1: the b⊥ component relative to the b∥ one
            let srb = inv * nalgebra::Vector2::new(b[0], b[1]);
            let size = (srb[0].abs() + srb[1].abs()).max(f64::MIN_POSITIVE);
            sr_perp = sr_perp.max(srb[1].abs() / size);
        }
    }
    part.claims.push(Claim::statement(
        "ch4.eq_4_9.s_dot_r_perp_zero",
        4,
        "(4.9), §4.5.2",
        "“The element ṡ_r⊥ is zero by construction of the coordinate set”: with the printed \
         frame S_b of the quadratic-spring designs the output's rate B ṙ has no component along \
         b⊥ (antagonistic design, VSJ)",
        Criterion::at_most(
            format!(
                "max over {samples} configurations per design of |ṡ_r⊥| / (|ṡ_r∥| + |ṡ_r⊥|), \
                 ṡ_r^b = S_b⁻¹ B ṙ with the printed S_b and our B(q, r)"
            ),
            sr_perp,
            EXACT_BOUND,
        ),
    ));
    // Chapter-4 restatements of the forces of designs III and IV (§4.5.2, §4.5.3).
    let (k, rad) = (1.0, 1.0);
    let (mut ag_ch4_force, mut vsj_ch4_force) = (0.0_f64, 0.0_f64);
    for i in 0..samples {
        let u: [f64; 3] = low_discrepancy(i);
        let c = ag.sample_configuration(u).map_err(|e| fail(id, e))?;
        let (q1, q2, r) = (c.q()[0], c.q()[1], c.r());
        let f = ag.force(&c).map_err(|e| fail(id, e))?;
        ag_ch4_force = ag_ch4_force.max(rel(f, printed::antagonistic_force_ch4(k, rad, q1, q2, r)));
        let c = vsj.sample_configuration(u).map_err(|e| fail(id, e))?;
        let (q1, q2, r) = (c.q()[0], c.q()[1], c.r());
        let f = vsj.force(&c).map_err(|e| fail(id, e))?;
        vsj_ch4_force = vsj_ch4_force.max(rel(f, printed::vsj_force_ch4(k, rad, q1, q2, r)));
    }
    for (slug, source, what, dev, erratum) in [
        (
            "ch4.sec_4_5_2.F",
            "§4.5.2",
            "Antagonistic design: the chapter-4 form of the output force e_I = −∂H̄/∂r equals ours",
            ag_ch4_force,
            "ch4.erratum.antagonistic_force_sign",
        ),
        (
            "ch4.sec_4_5_3.F",
            "§4.5.3",
            "VSJ: the chapter-4 form of the output force e_I = −∂H̄/∂r equals ours",
            vsj_ch4_force,
            "ch4.erratum.vsj_force",
        ),
    ] {
        part.claims.push(
            Claim::statement(
                slug,
                4,
                source,
                what,
                Criterion::at_most(
                    format!("max |ours − printed| / (1 + |printed|) over {samples} configurations"),
                    dev,
                    EXACT_BOUND,
                ),
            )
            .because(Cause::erratum(erratum)),
        );
    }
    part.claims.push(
        Claim::erratum(
            4,
            "antagonistic_force_sign",
            "§4.5.2",
            "e_I = −∂H̄/∂r = kR(−(q1 − Rr)² + (q2 + Rr)²)",
            "−∂H̄/∂r = kR((q1 − Rr)² − (q2 + Rr)²), as §3.5.3 prints it",
            "docs/errata/vsa-designs.md#antagonistic-force-sign",
        )
        .note("the leading minus of the chapter-3 form −kR(−s1² + s2²) was lost"),
    );
    part.claims.push(
        Claim::erratum(
            4,
            "vsj_force",
            "§4.5.3",
            "e_I = −∂H̄/∂r = kR(−(q1 − Rα)² + (q2 + Rα)²)",
            "−∂H̄/∂r = kR((q2 − Rα)² − (q2 + Rα)²) = −4kR²q2α, as §3.5.4 prints it",
            "docs/errata/vsa-designs.md#vsj-force",
        )
        .note("q1 for q2 in the first square and the overall sign lost"),
    );
    Ok(part)
}

// ---------------------------------------------------------------------------------------------
// ch4: Figures 4.7 and 4.10
// ---------------------------------------------------------------------------------------------

/// K̇ values of Figures 4.7 and 4.10 (normalised units).
const K_DOTS: [f64; 3] = [0.2, 0.6, 1.0];
/// Spring-load range of the figures (m, normalised): our choice, see docs/models/vsa-designs.md.
const LOAD_RANGE: (f64, f64) = (0.1, 1.0);

/// One ṙ column of a region: (ṙ, lower quartile, median, upper quartile, number defined).
type BandPoint = (f64, f64, f64, f64, usize);

struct Regions {
    /// per K̇: per ṙ
    bands: Vec<Vec<BandPoint>>,
    /// all values μ[k][ir][load]
    values: Vec<Vec<Vec<f64>>>,
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let i = ((sorted.len() - 1) as f64 * p).round() as usize;
    sorted[i]
}

fn regions<D: VsaDesign>(
    d: &D,
    at: impl Fn(f64, f64) -> vsa_designs::Result<Configuration>,
    rates: impl Fn(&Configuration, f64, f64) -> vsa_designs::Result<DVector<f64>>,
    n_r: usize,
    n_s: usize,
    range: (f64, f64),
) -> vsa_designs::Result<Regions> {
    let mut bands = Vec::new();
    let mut values = Vec::new();
    for &kd in &K_DOTS {
        let mut band = Vec::new();
        let mut vk = Vec::new();
        for ir in 0..n_r {
            let rd = -1.0 + 2.0 * ir as f64 / (n_r - 1) as f64;
            let mut v = Vec::with_capacity(n_s * n_s);
            for i in 0..n_s {
                for j in 0..n_s {
                    let s1 = range.0 + (range.1 - range.0) * i as f64 / (n_s - 1) as f64;
                    let s2 = range.0 + (range.1 - range.0) * j as f64 / (n_s - 1) as f64;
                    let c = at(s1, s2)?;
                    let qd = rates(&c, rd, kd)?;
                    let mu = power_flows(d, &c, &qd)?.mu().unwrap_or(f64::NAN);
                    v.push(mu);
                }
            }
            let mut sorted: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
            sorted.sort_by(f64::total_cmp);
            band.push((
                rd,
                percentile(&sorted, 0.25),
                percentile(&sorted, 0.5),
                percentile(&sorted, 0.75),
                sorted.len(),
            ));
            vk.push(v);
        }
        bands.push(band);
        values.push(vk);
    }
    Ok(Regions { bands, values })
}

fn median(mut v: Vec<f64>) -> f64 {
    v.retain(|x| x.is_finite());
    v.sort_by(f64::total_cmp);
    percentile(&v, 0.5)
}

fn region_plot(title: &str, r: &Regions) -> String {
    let mut p = Plot::new(title, "ṙ (equilibrium-position rate, normalised)", "μ")
        .y_range(-1.0, 2.0)
        .hline(0.0, "")
        .hline(1.0, "μ = 1");
    for (ki, band) in r.bands.iter().enumerate() {
        let color = crate::harness::plot::COLORS[ki];
        let clip = |y: f64| y.clamp(-1.0, 2.0);
        p = p
            .series(
                &format!("μ{} (K̇ = {}) median", ki + 1, K_DOTS[ki]),
                band.iter().map(|b| (b.0, clip(b.2))).collect(),
                crate::harness::plot::Style::Line,
                Some(color),
            )
            .series(
                &format!("μ{} quartiles", ki + 1),
                band.iter().map(|b| (b.0, clip(b.1))).collect(),
                crate::harness::plot::Style::Dashed,
                Some(color),
            )
            .series(
                "",
                band.iter().map(|b| (b.0, clip(b.3))).collect(),
                crate::harness::plot::Style::Dashed,
                Some(color),
            );
    }
    p.render()
}

fn mu_regions(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch4.vsa_fig_4_7_4_10_mu_regions";
    let (n_r, n_s) = (ctx.pick(21, 81), ctx.pick(12, 40));
    let params = QuadraticSpringParams::report_d5_1();
    let ag = Antagonistic::new(params).map_err(|e| fail(id, e))?;
    let vsj = Vsj::new(params).map_err(|e| fail(id, e))?;
    let ra = regions(
        &ag,
        |a, b| ag.configuration_at(a, b, 0.0),
        |c, rd, kd| velocity_for(&ag, c, rd, kd),
        n_r,
        n_s,
        LOAD_RANGE,
    )
    .map_err(|e| fail(id, e))?;
    let rv = regions(
        &vsj,
        |a, b| vsj.configuration_at(a, b, 0.0),
        |c, rd, kd| velocity_for(&vsj, c, rd, kd),
        n_r,
        n_s,
        LOAD_RANGE,
    )
    .map_err(|e| fail(id, e))?;
    // identity of the two designs' μ under the inverse problem
    let mut max_diff = 0.0_f64;
    for (a, b) in ra.values.iter().flatten().zip(rv.values.iter().flatten()) {
        for (x, y) in a.iter().zip(b) {
            if x.is_finite() && y.is_finite() {
                max_diff = max_diff.max((x - y).abs() / (1.0 + x.abs()));
            }
        }
    }
    // "The performance deteriorates when the stiffness change is faster": at every ṙ of the
    // figure the band (median over the loads) of a faster K̇ lies no lower.
    let columns = ra.bands[0].len();
    let up_columns = (0..columns)
        .filter(|&ir| {
            (1..K_DOTS.len()).all(|ki| ra.bands[ki][ir].2 >= ra.bands[ki - 1][ir].2 - 1e-12)
        })
        .count();
    let med_k: Vec<f64> = ra
        .values
        .iter()
        .map(|vk| median(vk.iter().flatten().copied().collect()))
        .collect();
    // "Negatively affected by higher preloads": at fixed differential load d = (s1 − s2)/2,
    // ṙ and K̇, μ does not decrease from p = 0.3 to 0.5 to 0.8.
    let preloads = [0.3, 0.5, 0.8];
    let (mut preload_up, mut preload_cases) = (0usize, 0usize);
    let (mut preload_all_up, mut preload_all) = (0usize, 0usize);
    for id_ in 0..7 {
        let dd = -0.25 + 0.5 * id_ as f64 / 6.0;
        let confs = preloads
            .iter()
            .map(|&p| ag.configuration_at(p + dd, p - dd, 0.0))
            .collect::<vsa_designs::Result<Vec<_>>>()
            .map_err(|e| fail(id, e))?;
        for &kd in &K_DOTS {
            for ir in 0..n_r {
                let rd = -1.0 + 2.0 * ir as f64 / (n_r - 1) as f64;
                let mut mus = Vec::with_capacity(preloads.len());
                for c in &confs {
                    let qd = velocity_for(&ag, c, rd, kd).map_err(|e| fail(id, e))?;
                    mus.push(
                        power_flows(&ag, c, &qd)
                            .map_err(|e| fail(id, e))?
                            .mu()
                            .unwrap_or(f64::NAN),
                    );
                }
                let up = mus.windows(2).all(|w| w[1] >= w[0] - 1e-12);
                preload_all += 1;
                preload_all_up += usize::from(up);
                // where μ is the loss fraction the report reads it as (0 ≤ μ ≤ 1)
                if mus.iter().all(|m| (0.0..=1.0).contains(m)) {
                    preload_cases += 1;
                    preload_up += usize::from(up);
                }
            }
        }
    }
    let outside: usize = ra
        .values
        .iter()
        .flatten()
        .flatten()
        .filter(|m| !(0.0..=1.0).contains(*m))
        .count();
    let total: usize = ra.values.iter().flatten().map(Vec::len).sum();
    let sens = |r: &Regions| {
        let (a, b, _) = kdot_sensitivity(r);
        b - a
    };
    let (sens_ag, sens_vsj) = (sens(&ra), sens(&rv));

    let mut part = ChapterPart::new();
    part.note = format!(
        "Figures 4.7 and 4.10 are missing from our copy of the report. Our grid: ṙ ∈ [−1, 1] \
         ({n_r} values), K̇ ∈ {{0.2, 0.6, 1.0}} as the captions state, spring loads \
         s ∈ [{}, {}]² ({n_s}² values), r = 0, k = R = 1; q̇ is the minimum-norm solution that \
         achieves (ṙ, K̇) (vsa_designs::velocity_for). The ranges of ṙ and of the loads are our \
         choice (docs/models/vsa-designs.md). Closed form (p, d = common and differential load): \
         μ = (p² − d²) / ((p² + d²) + 8pd ṙ/K̇).",
        LOAD_RANGE.0, LOAD_RANGE.1
    );
    part.claims.push(
        Claim::statement(
            "ch4.fig_4_7.mu_grows_with_kdot",
            4,
            "§4.5.2, Fig. 4.7",
            "The performance deteriorates (μ grows) when the stiffness change is faster",
            Criterion::all(
                "ṙ columns of the figure where the median μ over the loads does not decrease from \
                 K̇ = 0.2 to 0.6 to 1.0",
                up_columns,
                columns,
            ),
        )
        .because(Cause::erratum("ch4.erratum.kdot_trend"))
        .note(format!(
            "median μ over the whole grid for K̇ = 0.2, 0.6, 1.0: {:.3}, {:.3}, {:.3}",
            med_k[0], med_k[1], med_k[2]
        )),
    );
    part.claims.push(
        Claim::statement(
            "ch4.fig_4_7.mu_grows_with_preload",
            4,
            "§4.5.2, §4.5.3, §4.6",
            "μ is negatively affected by higher preloads (μ grows with the preload)",
            Criterion::all(
                "cases (7 differential loads |d| ≤ 0.25, 3 K̇, every ṙ) with 0 ≤ μ ≤ 1 at the \
                 three preloads where μ does not decrease from preload p = 0.3 to 0.5 to 0.8",
                preload_up,
                preload_cases,
            ),
        )
        .note(format!(
            "restricted to where μ is the loss fraction the report reads it as (erratum \
             ch4.erratum.mu_not_a_fraction); over all {preload_all} cases, including those, μ \
             does not decrease in {preload_all_up}"
        )),
    );
    part.claims.push(
        Claim::statement(
            "ch4.fig_4_10.vsj_more_sensitive_to_kdot",
            4,
            "§4.5.3, Fig. 4.10",
            "Because of the mechanical decoupling of position and stiffness change, the \
             influence of K̇ on μ is bigger for the VSJ than for the antagonistic design",
            Criterion::above(
                "influence of K̇ (median μ at K̇ = 1.0 minus median μ at K̇ = 0.2, over the grid): \
                 VSJ minus antagonistic design, above the round-off of μ (1e-9)",
                sens_vsj - sens_ag,
                MU_ROUNDOFF,
            ),
        )
        .because(Cause::erratum("ch4.erratum.fig_4_10_equals_fig_4_7"))
        .note(format!(
            "influence of K̇: antagonistic {sens_ag:.4}, VSJ {sens_vsj:.4}"
        )),
    );
    part.claims.push(Claim::check_bound(
        "ch4.fig_4_10.same_mu_as_fig_4_7",
        4,
        "With q̇ chosen to achieve the same (ṙ, K̇), the VSJ and the antagonistic design have the \
         same μ: max |μ_VSJ − μ_antagonistic| / (1 + |μ|) over the grid",
        max_diff,
        MU_ROUNDOFF,
        "",
    ));
    part.claims.push(
        Claim::statement(
            "ch4.fig_4_7.mu_is_a_fraction",
            4,
            "§4.4",
            "μ tells how much of the power supplied via the control port is lost, i.e. \
             0 ≤ μ ≤ 1",
            Criterion::all(
                "grid points of Fig. 4.7 where μ is defined and lies in [0, 1]",
                total - outside,
                total,
            ),
        )
        .because(Cause::erratum("ch4.erratum.mu_not_a_fraction"))
        .note(format!(
            "{outside}/{total} points fall outside [0, 1] or have P_C = 0"
        )),
    );
    part.claims.push(
        Claim::erratum(
            4,
            "fig_4_10_equals_fig_4_7",
            "§4.5.3, Fig. 4.10",
            "because of the mechanical decoupling the influence of the stiffness rate on μ is \
             bigger for the VSJ than for the antagonistic design",
            "with q̇ chosen to achieve (ṙ, K̇), both designs have the same μ at every load: same \
             H, B, M and S_b, and the same (ṙ, K̇) forces the same ṡ_q = A q̇",
            "docs/errata/vsa-designs.md#fig-4-10",
        )
        .note(
            "The statement can hold only if the two figures scale the commanded rates \
             differently (for instance q̇2 = K̇ for the VSJ instead of K̇/(4kR²)); claim \
             ch4.fig_4_10.vsj_more_sensitive_if_q2_rate_is_kdot.",
        ),
    );
    part.claims.push(
        Claim::erratum(
            4,
            "mu_not_a_fraction",
            "§4.4, (4.13)",
            "μ = P_C⊥/P_C tells how much of the power supplied via the control port is lost",
            "μ is a ratio of signed powers: negative or above 1 where P_C∥ and P_C⊥ have \
             opposite signs, unbounded near P_C = 0; it is a loss fraction in [0, 1] only where \
             the motors supply power to both virtual springs",
            "docs/errata/vsa-designs.md#mu-not-a-fraction",
        )
        .note("For the antagonistic design μ < 0 wherever 8pd ṙ/K̇ < −(p² + d²) with p > |d|."),
    );
    part.claims.push(
        Claim::erratum(
            4,
            "kdot_trend",
            "§4.5.2, §4.5.3, §4.6",
            "the performance deteriorates when the stiffness change is faster",
            "μ depends on (ṙ, K̇) only through ṙ/K̇ and tends, as K̇ grows, to (p² − d²)/(p² + d²): \
             from below where dṙ > 0, from above where dṙ < 0; over the loads, μ rises with K̇ \
             where |ṙ| is large compared with K̇ and falls near ṙ = 0",
            "docs/errata/vsa-designs.md#kdot-trend",
        )
        .note(
            "On the grid of Figures 4.7/4.10 at 81 × 40², the median over the loads rises with K̇ \
             in 57 to 79 of the 81 ṙ columns for load ranges [0.1, 1], [0.2, 1], [0.5, 1], \
             [0.1, 2] and ṙ ranges ±0.5, ±1, ±2; the columns where it falls have |ṙ| ≤ 0.15 in \
             every case.",
        ),
    );
    part.figures.push(Figure::new(
        "fig_4_7_mu_regions_antagonistic",
        Some("4.7"),
        format!(
            "μ of the antagonistic design over ṙ for K̇ = 0.2, 0.6, 1.0 (k = R = 1, s ∈ [{}, {}]², \
             r = 0): median and interquartile band over the loads, clipped to [−1, 2]. The report's figure \
             is missing from our copy; its regions μ1–μ3 correspond to these bands.",
            LOAD_RANGE.0, LOAD_RANGE.1
        ),
        region_plot("Fig. 4.7: antagonistic design", &ra),
    ));
    part.figures.push(Figure::new(
        "fig_4_10_mu_regions_vsj",
        Some("4.10"),
        "μ of the VSJ (q̇1 for ṙ, q̇2 for K̇), same axes as Fig. 4.7: identical to it (see claim \
         ch4.fig_4_10.vsj_more_sensitive_to_kdot).",
        region_plot("Fig. 4.10: VSJ (mechanical decoupling)", &rv),
    ));
    let mut rows = Vec::new();
    for (name, r) in [(0.0, &ra), (1.0, &rv)] {
        for (ki, band) in r.bands.iter().enumerate() {
            for b in band {
                rows.push(vec![name, K_DOTS[ki], b.0, b.1, b.2, b.3, b.4 as f64]);
            }
        }
    }
    part.tables.push(DataTable::new(
        "fig_4_7_4_10_mu_bands",
        &[
            "design_vsj",
            "K_dot",
            "r_dot",
            "mu_p05",
            "mu_median",
            "mu_p95",
            "n_defined",
        ],
        rows,
    ));
    let snap: Vec<serde_json::Value> = ra
        .bands
        .iter()
        .enumerate()
        .map(|(ki, band)| {
            let mid = band[band.len() / 2];
            let last = band[band.len() - 1];
            serde_json::json!({"k_dot": K_DOTS[ki], "r_dot_0_median": mid.2, "r_dot_1_median": last.2})
        })
        .collect();
    part.snapshots
        .push(Snapshot::new("ch4_vsa_fig_4_7_mu_regions", &snap, 5));
    Ok(part)
}

/// Sensitivity of a region figure to K̇: median μ at K̇ = 1.0 minus median μ at K̇ = 0.2
/// (over ṙ and the loads).
fn kdot_sensitivity(r: &Regions) -> (f64, f64, f64) {
    let med = |k: usize| median(r.values[k].iter().flatten().copied().collect());
    (med(0), med(2), med(2) - med(0))
}

fn mu_sensitivity(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch4.vsa_fig_4_7_sensitivity";
    let (n_r, n_s) = (ctx.pick(11, 41), ctx.pick(8, 25));
    let mut rows = Vec::new();
    let mut snap = Vec::new();
    // (a) load range and (b) pulley radius, antagonistic design with the physical inverse
    let cases: [(&str, f64, (f64, f64)); 5] = [
        ("baseline R=1, s in [0.1,1]", 1.0, LOAD_RANGE),
        ("s in [0.5,1]", 1.0, (0.5, 1.0)),
        ("s in [0.1,2]", 1.0, (0.1, 2.0)),
        ("R=0.5", 0.5, LOAD_RANGE),
        ("R=2", 2.0, LOAD_RANGE),
    ];
    for (ci, (name, rad, range)) in cases.iter().enumerate() {
        let ag = Antagonistic::new(QuadraticSpringParams {
            spring_constant: 1.0,
            pulley_radius: *rad,
        })
        .map_err(|e| fail(id, e))?;
        let r = regions(
            &ag,
            |a, b| ag.configuration_at(a, b, 0.0),
            |c, rd, kd| velocity_for(&ag, c, rd, kd),
            n_r,
            n_s,
            *range,
        )
        .map_err(|e| fail(id, e))?;
        let (m02, m10, sens) = kdot_sensitivity(&r);
        rows.push(vec![ci as f64, *rad, range.0, range.1, m02, m10, sens]);
        snap.push(
            serde_json::json!({"case": name, "median_kdot_0.2": m02, "median_kdot_1.0": m10}),
        );
    }
    // (c) the VSJ with the raw rate q̇2 = K̇ (not K̇/(4kR²)) against the antagonistic design with
    // the physical inverse: a hypothesis for the report's difference between Figs 4.7 and 4.10.
    let params = QuadraticSpringParams::report_d5_1();
    let ag = Antagonistic::new(params).map_err(|e| fail(id, e))?;
    let vsj = Vsj::new(params).map_err(|e| fail(id, e))?;
    let r_ag = regions(
        &ag,
        |a, b| ag.configuration_at(a, b, 0.0),
        |c, rd, kd| velocity_for(&ag, c, rd, kd),
        n_r,
        n_s,
        LOAD_RANGE,
    )
    .map_err(|e| fail(id, e))?;
    let r_raw = regions(
        &vsj,
        |a, b| vsj.configuration_at(a, b, 0.0),
        |_c, rd, kd| Ok(DVector::from_vec(vec![rd, kd])),
        n_r,
        n_s,
        LOAD_RANGE,
    )
    .map_err(|e| fail(id, e))?;
    let (_, _, s_ag) = kdot_sensitivity(&r_ag);
    let (a02, a10, s_raw) = kdot_sensitivity(&r_raw);
    rows.push(vec![5.0, 1.0, LOAD_RANGE.0, LOAD_RANGE.1, a02, a10, s_raw]);
    snap.push(serde_json::json!({"case": "VSJ raw q2_dot = K_dot", "median_kdot_0.2": a02, "median_kdot_1.0": a10}));
    let mut part = ChapterPart::new();
    part.note = format!(
        "The grid of Figures 4.7/4.10 (ṙ ∈ [−1, 1], K̇ ∈ {{0.2, 0.6, 1.0}}, loads) at reduced \
         resolution ({n_r} × {n_s}²), varying what the report leaves open: the spring-load range, \
         the pulley radius R (k = 1; R rescales ṙ against K̇ by 2kR³) and the scaling of the \
         commanded rates."
    );
    part.claims.push(
        Claim::check(
            "ch4.fig_4_10.vsj_more_sensitive_if_q2_rate_is_kdot",
            4,
            "If the VSJ's stiffness motor is driven at q̇2 = K̇ (ignoring K = 4kR²q2) while the \
             antagonistic design gets the q̇ that achieves K̇, the VSJ's μ reacts more to K̇: one \
             way to separate Figures 4.7 and 4.10",
            Criterion::above(
                "influence of K̇ (median μ at K̇ = 1.0 minus median μ at K̇ = 0.2): VSJ with \
                 q̇2 = K̇ minus the antagonistic design",
                s_raw - s_ag,
                0.0,
            ),
        )
        .note(format!(
            "influence of K̇: antagonistic {s_ag:.3}, VSJ with q̇2 = K̇ {s_raw:.3}"
        )),
    );
    let mut p = Plot::new(
        "Median μ over ṙ and loads: dependence on unstated choices",
        "case",
        "median μ",
    );
    p = p
        .scatter("K̇ = 0.2", rows.iter().map(|r| (r[0], r[4])).collect())
        .scatter("K̇ = 1.0", rows.iter().map(|r| (r[0], r[5])).collect());
    let short = ["base", "s∈[.5,1]", "s∈[.1,2]", "R=0.5", "R=2", "VSJ q̇2=K̇"];
    p = p.x_range(-0.5, 5.7).y_range(-0.12, 1.05);
    for (i, n) in short.iter().enumerate() {
        p = p.text(i as f64 - 0.3, -0.08, n);
    }
    part.figures.push(Figure::new(
        "fig_4_7_sensitivity",
        None,
        "How much Figures 4.7/4.10 depend on what the report leaves open: the spring-load range, \
         the pulley radius R (with k = 1; R rescales ṙ against K̇ by 2kR³) and the scaling of the \
         commanded rates. Cases 0–4: antagonistic design with the physical inverse problem; case 5: \
         VSJ with q̇2 = K̇.",
        p.render(),
    ));
    part.tables.push(DataTable::new(
        "fig_4_7_sensitivity",
        &[
            "case",
            "R",
            "s_lo",
            "s_hi",
            "median_mu_kdot_0.2",
            "median_mu_kdot_1.0",
            "sensitivity",
        ],
        rows,
    ));
    part.snapshots
        .push(Snapshot::new("ch4_vsa_fig_4_7_sensitivity", &snap, 4));
    Ok(part)
}

// ---------------------------------------------------------------------------------------------
// ch4: Figure 4.8
// ---------------------------------------------------------------------------------------------

fn energy_surface(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch4.vsa_fig_4_8_energy_surface";
    let params = QuadraticSpringParams::report_d5_1();
    let ag = Antagonistic::new(params).map_err(|e| fail(id, e))?;
    let k = params.spring_constant;
    let n = ctx.pick(40, 120);
    let grid: Vec<f64> = (0..n)
        .map(|i| 0.02 + 1.0 * i as f64 / (n - 1) as f64)
        .collect();
    let z: Vec<Vec<f64>> = grid
        .iter()
        .map(|&s2| {
            grid.iter()
                .map(|&s1| k / 3.0 * (s1.powi(3) + s2.powi(3)))
                .collect()
        })
        .collect();
    // Leaves S_r: s moves along B = R(−1, 1) at fixed q, i.e. s1 + s2 = const.
    // Sample configuration change at fixed r = 0 by the motors: s_a → s_b (A = I, ṡ = q̇).
    let s_a = [0.3_f64, 0.5];
    let s_b = [0.9_f64, 0.6];
    let h = |s: [f64; 2]| k / 3.0 * (s[0].powi(3) + s[1].powi(3));
    // minimum of H on the leaf through s_b, numerically along the leaf via the design
    let c_b = ag
        .configuration_at(s_b[0], s_b[1], 0.0)
        .map_err(|e| fail(id, e))?;
    let mut h_min = f64::INFINITY;
    let mut r_min = 0.0;
    let steps = ctx.pick(2000, 20000);
    let sum = s_b[0] + s_b[1];
    let r_lo = -(s_b[1] - 1e-6) / params.pulley_radius;
    let r_hi = (s_b[0] - 1e-6) / params.pulley_radius;
    for i in 0..=steps {
        let r = r_lo + (r_hi - r_lo) * i as f64 / steps as f64;
        if let Ok(hh) = ag.stored_energy(&c_b.with_r(r).map_err(|e| fail(id, e))?)
            && hh < h_min
        {
            h_min = hh;
            r_min = r;
        }
    }
    let h_min_exact = 2.0 * k / 3.0 * (sum / 2.0).powi(3);
    // Energy stored in the springs that no output motion can release: the leaf minimum.
    let trapped = h_min;
    let h_min_a = 2.0 * k / 3.0 * ((s_a[0] + s_a[1]) / 2.0).powi(3);
    let supplied = h(s_b) - h(s_a);
    let newly_trapped = h_min - h_min_a;
    let mut part = ChapterPart::new();
    part.note = "The antagonistic design of §4.5.2 (k = R = 1): H(s) = k(s1³ + s2³)/3; the \
                 leaves S_r are the lines s1 + s2 = const along which the output moves the state."
        .to_string();
    part.claims.push(
        Claim::check_close(
            "ch4.fig_4_8.leaf_minimum_at_equal_loads",
            4,
            "On each leaf S_r (s1 + s2 = const) H has its minimum at s1 = s2 (the dashed line of \
             Fig. 4.8): H_min along the leaf through s_b found by moving r, against \
             2k/3 ((s1 + s2)/2)³",
            h_min_exact,
            h_min,
            "J",
            Tolerance::Rel(1e-5),
        )
        .note(format!(
            "grid search over r with {steps} steps (tolerance: the grid resolution); minimiser \
             r = {r_min:.4} rad, expected (s1 − s2)/(2R) = {:.4} rad",
            (s_b[0] - s_b[1]) / 2.0
        )),
    );
    part.claims.push(
        Claim::statement(
            "ch4.fig_4_8.energy_not_reaching_output",
            4,
            "§4.5.2, Fig. 4.8",
            "For the configuration change drawn in our Figure 4.8 (s_a = (0.3, 0.5) → s_b = \
             (0.9, 0.6) by the motors), part of the energy supplied via the control port cannot \
             be provided to the output port",
            Criterion::above(
                "increase of the leaf minimum min_{S_r} H from s_a to s_b (J): energy supplied by \
                 this change that no output motion can release",
                newly_trapped,
                0.0,
            ),
        )
        .note(format!(
            "control energy supplied H(s_b) − H(s_a) = {supplied:.4} J, of which \
             {newly_trapped:.4} J stays trapped; at s_b at most H(s_b) − H_min = {:.4} J can do \
             work on the output and H_min = {trapped:.4} J ({:.0} % of the stored energy) stays \
             in the springs. The report draws one generic curve; this is one example, not a sweep.",
            h(s_b) - h_min,
            100.0 * trapped / h(s_b)
        )),
    );
    let heat = Heatmap::new(
        "H(s) = k(s1³ + s2³)/3",
        "s1 (m)",
        "s2 (m)",
        grid.clone(),
        grid.clone(),
        z,
    )
    .z_label("H (J)")
    .render();
    let mut leaves = Plot::new(
        "Leaves S_r (s1 + s2 = c) and minima of H on them",
        "s1 (m)",
        "s2 (m)",
    )
    .equal_aspect()
    .x_range(0.0, 1.05)
    .y_range(0.0, 1.05);
    for &c in &[0.4, 0.8, 1.2, 1.5, 2.0] {
        let pts: Vec<(f64, f64)> = (0..=20)
            .map(|i| {
                let s1 = c * i as f64 / 20.0;
                (s1, c - s1)
            })
            .filter(|p| p.0 <= 1.05 && p.1 <= 1.05)
            .collect();
        leaves = leaves.series("", pts, crate::harness::plot::Style::Line, Some("#000000"));
    }
    leaves = leaves
        .dashed(
            "minimum of H on each leaf (s1 = s2)",
            vec![(0.0, 0.0), (1.05, 1.05)],
        )
        .series(
            "configuration change s_a → s_b by q̇",
            vec![(s_a[0], s_a[1]), (s_b[0], s_b[1])],
            crate::harness::plot::Style::LineMarkers,
            Some("#D55E00"),
        )
        .scatter("minimum on the leaf of s_b", vec![(sum / 2.0, sum / 2.0)]);
    // Energy levels along the two leaves, parametrised by the output position r.
    let leaf = |s0: [f64; 2]| -> Vec<(f64, f64)> {
        let lo = -(s0[1] - 0.01) / params.pulley_radius;
        let hi = (s0[0] - 0.01) / params.pulley_radius;
        (0..=60)
            .map(|i| {
                let r = lo + (hi - lo) * i as f64 / 60.0;
                let rr = params.pulley_radius * r;
                (r, h([s0[0] - rr, s0[1] + rr]))
            })
            .collect()
    };
    let levels = Plot::new(
        "H along the leaves through s_a and s_b (output moves r)",
        "output displacement r from the configuration (rad)",
        "H (J)",
    )
    .line("leaf through s_a", leaf(s_a))
    .line("leaf through s_b", leaf(s_b))
    .scatter("s_a, s_b", vec![(0.0, h(s_a)), (0.0, h(s_b))])
    .scatter(
        "leaf minima (unreachable energy)",
        vec![
            ((s_a[0] - s_a[1]) / 2.0, h_min_a),
            ((s_b[0] - s_b[1]) / 2.0, h_min),
        ],
    )
    .render();
    part.figures.push(Figure::new(
        "fig_4_8_energy_surface",
        Some("4.8"),
        "Left: the energy H(s) of the two quadratic springs. Right: the leaves S_r along which the \
         output can move the state (black), the minima of H on them (dashed), and a configuration \
         change by the motors; the energy between H(s_b) and the leaf minimum cannot reach the \
         output (right: the energy levels along the two leaves; only the part above the leaf minimum \
         can be delivered through the output port).",
        panel(&[heat, leaves.render(), levels], 3),
    ));
    part.snapshots.push(Snapshot::new(
        "ch4_vsa_fig_4_8_energy",
        &serde_json::json!({"newly_trapped_J": newly_trapped, "supplied_J": supplied, "h_min_J": h_min}),
        5,
    ));
    Ok(part)
}
