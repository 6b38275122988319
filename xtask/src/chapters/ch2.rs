//! Chapter 2.1–2.2: nonlinear oscillators (Van der Pol, Rayleigh, Liénard, passivity-based),
//! and rigid passive walkers (the simplest walking model of Garcia et al. 1998 and the compass
//! walker with the report's mass configuration under rigid contact).
//!
//! The report's walker results (Table 2.1, Figures 2.7–2.9) were computed with a compliant
//! ground (Hunt–Crossley, K = 1e6 N/m) in 20-sim; here they are compared with the rigid-contact
//! limit of the same walker (the compliant model is in `ch2_compliant`). Literature values of
//! the simplest walker come from Garcia et al. (1998).

use gait_limit_cycle as glc;
use glc::{
    Autonomous, BasinCriterion, BasinGrid, BifurcationKind, CompassParams, CompassWalker,
    ContinuationOptions, CrossingKind, CycleOptions, Direction, FixedPoint, FixedPointOptions,
    HybridSystem, Lienard, LienardDomain, LurieOscillator, PoincareMap, Rayleigh, Section,
    SectionChart, SimplestWalker, StrideMap, StrideOptions, StrideOutcome, VanDerPol,
};
use phs_core::ode::{Method, NoEvents, Record, SolverOptions, solve};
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
            id: "ch2.fig_2_1_limit_cycle_types",
            chapter: 2,
            title: "Figure 2.1: stable, unstable and half-stable limit cycles and their multipliers",
            run: fig_2_1,
        },
        Experiment {
            id: "ch2.fig_2_2_van_der_pol_rayleigh",
            chapter: 2,
            title: "Figures 2.2–2.3: Van der Pol and Rayleigh limit cycles, (2.1) ↔ (2.2)",
            run: fig_2_2,
        },
        Experiment {
            id: "ch2.eq_2_3_lienard_theorem",
            chapter: 2,
            title: "Equation (2.3): the five Liénard conditions checked numerically",
            run: lienard,
        },
        Experiment {
            id: "ch2.fig_2_4_passivity_oscillators",
            chapter: 2,
            title: "Figure 2.4: passivity-based oscillators, k*, Hopf and pitchfork scenarios",
            run: fig_2_4,
        },
        Experiment {
            id: "ch2.simplest_walker_garcia_1998",
            chapter: 2,
            title: "Simplest walking model (ref. 19): fixed points, γ^(1/3), period doubling",
            run: simplest_walker,
        },
        Experiment {
            id: "ch2.table_2_1_eigenvalues",
            chapter: 2,
            title: "Table 2.1: stride-map eigenvalues of the report's walker (rigid-contact limit)",
            run: table_2_1,
        },
        Experiment {
            id: "ch2.fig_2_7_limit_cycles",
            chapter: 2,
            title: "Figure 2.7: limit cycle of the report's walker at γ = 0.012 (rigid contact)",
            run: fig_2_7,
        },
        Experiment {
            id: "ch2.fig_2_8_basin",
            chapter: 2,
            title: "Figure 2.8: basins of attraction (simplest walker; report's walker, rigid)",
            run: fig_2_8,
        },
        Experiment {
            id: "ch2.fig_2_9_step_down",
            chapter: 2,
            title: "Figures 2.9, 2.11: step-down robustness, velocity and impact loss vs slope",
            run: fig_2_9,
        },
        Experiment {
            id: "ch2.models_rigid_walker_choices",
            chapter: 2,
            title: "Modelling choices of the rigid walker: arc feet and foot mass",
            run: model_choices,
        },
    ]
}

fn e(id: &'static str) -> impl Fn(glc::Error) -> HarnessError {
    move |err| HarnessError::experiment(id, err)
}

fn ep<E: std::fmt::Display>(id: &'static str) -> impl Fn(E) -> HarnessError {
    move |err| HarnessError::experiment(id, err)
}

/// Van der Pol μ = 1 reference cycle (literature, computed to 15 digits by shooting).
const VDP_PERIOD: f64 = 6.663_286_859_323_13;
const VDP_AMPLITUDE: f64 = 2.008_619_860_874_843;
/// Van der Pol checks: Newton on the cycle to 1e-10 with integration tolerances 1e-12, so the
/// period and amplitude are good to ≈ 1e-10; 1e-8 leaves a factor 100.
const VDP_TOL: f64 = 1e-8;

fn trajectory(
    sys: &dyn Autonomous,
    x0: &[f64],
    t_end: f64,
    n: usize,
) -> std::result::Result<Vec<(f64, f64)>, glc::Error> {
    let times: Vec<f64> = (0..=n).map(|k| t_end * k as f64 / n as f64).collect();
    let opts = SolverOptions::new(1e-9, 1e-11)?.with_record(Record::Times(times));
    let sol = solve(
        Method::Dopri5,
        &glc::AsOde(sys),
        0.0,
        x0,
        t_end,
        &NoEvents,
        &opts,
    )?;
    Ok(sol.iter().map(|(_, x)| (x[0], x[1])).collect())
}

/// Planar systems in polar form with the unit circle as cycle: `ṙ = ρ(r)`, `ϑ̇ = 1`
/// (Cartesian state, so the generic limit-cycle finder is used unchanged).
struct Polar {
    kind: u8,
}

impl Polar {
    fn rho(&self, r: f64) -> f64 {
        match self.kind {
            0 => r * (1.0 - r * r),     // stable
            1 => -r * (1.0 - r * r),    // unstable
            2 => r * (1.0 - r).powi(2), // half-stable
            _ => 0.0,                   // linear centre ẋ = −y, ẏ = x
        }
    }
}

impl Autonomous for Polar {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, x: &[f64], dx: &mut [f64]) {
        let r = x[0].hypot(x[1]);
        let g = self.rho(r) / r;
        dx[0] = g * x[0] - x[1];
        dx[1] = g * x[1] + x[0];
    }
}

fn fig_2_1(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch2.fig_2_1_limit_cycle_types";
    let er = e(id);
    let mut part = ChapterPart::new();
    // Section y = 0 crossed upward (x > 0); no transient (the unstable cycle repels).
    // Newton to 1e-9: the unstable cycle amplifies the 1e-12 integration error by e^{4π} ≈ 3e5
    // per period, the half-stable one converges only linearly (DS − I is singular there).
    let opts = CycleOptions {
        transient_crossings: 0,
        newton_tol: 1e-9,
        ..CycleOptions::default()
    };
    let sec = Section::coordinate(2, 1, 0.0, Direction::Rising);
    let names = ["stable", "unstable", "half-stable"];
    // Analytic multiplier exp(2π ρ'(1)): ρ' = 1 − 3r² = −2, +2, and 0 at r = 1.
    let exact = [
        (-4.0 * std::f64::consts::PI).exp(),
        (4.0 * std::f64::consts::PI).exp(),
        1.0,
    ];
    let n = ctx.pick(400, 1500);
    let mut svgs = Vec::new();
    let mut snap = Vec::new();
    for kind in 0..3u8 {
        let sys = Polar { kind };
        let c = glc::find_limit_cycle(&sys, &[1.0, 0.0], &sec, &opts).map_err(&er)?;
        let lam = c.nontrivial_multipliers()[0].re;
        let k = usize::from(kind);
        // Newton to 1e-9 and integration to 1e-12: 1e-6 relative for the hyperbolic cycles;
        // the half-stable one converges only linearly, 1e-6 absolute.
        let tol = if kind == 2 {
            Tolerance::Abs(1e-6)
        } else {
            Tolerance::Rel(1e-6)
        };
        part.claims.push(Claim::check_close(
            format!("ch2.fig_2_1.{}_multiplier", names[k].replace('-', "_")),
            2,
            format!(
                "{} cycle r = 1 of ṙ = ρ(r): the nontrivial Floquet multiplier from the \
                 variational equations equals exp(2π ρ'(1))",
                names[k]
            ),
            exact[k],
            lam,
            "",
            tol,
        ));
        snap.push(serde_json::json!({"kind": names[k], "period": c.period, "multiplier": lam}));
        let mut p = Plot::new(&format!("{} limit cycle", names[k]), "x", "y").equal_aspect();
        let t_end = if kind == 1 { 4.0 } else { 12.0 };
        // (the half-stable outer side drifts away like δ̇ = δ² and blows up at t = 1/δ₀)
        let outer = if kind == 2 { 1.05 } else { 1.5 };
        for (j, r0) in [0.5, outer].iter().enumerate() {
            // the unstable cycle is shown in reverse time via its mirror system
            let sys_t = Polar {
                kind: if kind == 1 { 0 } else { kind },
            };
            let tr = trajectory(&sys_t, &[r0 * 1.0, 0.0], t_end, n).map_err(ep(id))?;
            let label = if kind == 1 {
                format!("r₀ = {r0} (backward in time)")
            } else {
                format!("r₀ = {r0}")
            };
            let _ = j;
            p = p.dashed(&label, tr);
        }
        p = p.line(
            "cycle",
            c.trajectory.iter().map(|(_, x)| (x[0], x[1])).collect(),
        );
        svgs.push(p.render());
    }
    // §2.1.1: neighbouring trajectories spiral towards a stable cycle, away from an unstable
    // one, towards it on one side only for a half-stable one. Forward integration over 0.2
    // time units from r₀ = 0.9 and 1.1 (the unstable outer side blows up at t = 0.88): does
    // |r − 1| shrink?
    let expected = [[true, true], [false, false], [true, false]];
    let mut agree = 0;
    let mut seen = Vec::new();
    for kind in 0..3u8 {
        for (j, r0) in [0.9, 1.1].iter().enumerate() {
            let tr = trajectory(&Polar { kind }, &[*r0, 0.0], 0.2, 4).map_err(ep(id))?;
            let (x, y) = *tr.last().expect("samples");
            let approaches = (x.hypot(y) - 1.0).abs() < (r0 - 1.0).abs();
            agree += usize::from(approaches == expected[usize::from(kind)][j]);
            seen.push(format!(
                "{} from r₀ = {r0}: {}",
                names[usize::from(kind)],
                if approaches { "approaches" } else { "recedes" }
            ));
        }
    }
    part.claims.push(
        Claim::statement(
            "ch2.fig_2_1.neighbours_define_the_type",
            2,
            "§2.1.1, Fig. 2.1",
            "Neighbouring trajectories spiral towards a stable limit cycle, away from an \
             unstable one, and towards a half-stable one from one side only",
            Criterion::all(
                "initial conditions r₀ = 0.9 and 1.1 of the three cycles whose distance to the \
                 cycle after 0.2 time units shrinks or grows as the definition says",
                agree,
                6,
            ),
        )
        .because(Cause::unexplained(
            "the three polar systems are exact; a failure would be an integrator fault",
        ))
        .note(seen.join("; ")),
    );
    // §2.1.1: a linear system has a continuum of closed orbits, none isolated.
    let center = Polar { kind: 3 };
    let mut closed = 0;
    let amplitudes = [0.5, 1.0, 2.0];
    for a in amplitudes {
        let tr = trajectory(&center, &[a, 0.0], 2.0 * std::f64::consts::PI, 4).map_err(ep(id))?;
        let (x, y) = *tr.last().expect("samples");
        closed += usize::from((x - a).hypot(y) < 1e-8 * a);
    }
    part.claims.push(
        Claim::statement(
            "ch2.fig_2_1.linear_system_has_no_isolated_cycle",
            2,
            "§2.1.1",
            "In a linear system every cx(t) is a solution: infinitely many closed orbits encircle \
             the equilibrium and none is isolated, so none is a limit cycle",
            Criterion::all(
                "amplitudes 0.5, 1 and 2 of the linear centre ẋ = −y, ẏ = x whose orbit closes \
                 after 2π (to 1e-8 relative, the integration tolerance with margin)",
                closed,
                amplitudes.len(),
            ),
        )
        .because(Cause::unexplained(
            "the linear centre is exact; a failure would be an integrator fault",
        )),
    );
    part.figures.push(Figure::new(
        "fig_2_1_limit_cycles",
        Some("2.1"),
        "A stable, an unstable and a half-stable limit cycle (the unit circle of ṙ = r(1 − r²), \
         ṙ = −r(1 − r²), ṙ = r(1 − r)²): neighbouring trajectories spiral towards it, away from \
         it (shown backward in time), or towards it from inside only.",
        panel(&svgs, 3),
    ));
    part.note = "Planar systems in polar form, ṙ = ρ(r), ϑ̇ = 1, whose unit circle is the cycle \
                 (the report draws the three cases of Figure 2.1 without numbers); the \
                 multipliers are checks against the analytic exp(2π ρ'(1)), period 2π."
        .into();
    part.snapshots
        .push(Snapshot::new("ch2_fig_2_1_multipliers", &snap, 7));
    Ok(part)
}

fn fig_2_2(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch2.fig_2_2_van_der_pol_rayleigh";
    let er = e(id);
    let mut part = ChapterPart::new();
    let copts = CycleOptions::default();
    let vdp = VanDerPol::new(1.0, 1.0).map_err(&er)?;
    let ray = Rayleigh::new(1.0, 1.0).map_err(&er)?;
    let vc = glc::find_limit_cycle(
        &vdp,
        &[0.1, 0.0],
        &Section::coordinate(2, 1, 0.0, Direction::Falling),
        &copts,
    )
    .map_err(&er)?;
    let (_, vamp) = glc::cycle_extremes(&vdp, &vc, 0, &copts.solver).map_err(&er)?;
    let rc = glc::find_limit_cycle(
        &ray,
        &[0.1, 0.0],
        &Section::coordinate(2, 0, 0.0, Direction::Rising),
        &copts,
    )
    .map_err(&er)?;
    let (_, rvmax) = glc::cycle_extremes(&ray, &rc, 1, &copts.solver).map_err(&er)?;
    // Liouville: det Φ(T) = exp(∮ tr J) = exp(−μ ∮ (x² − 1) dt), trapezoid on the samples.
    let mut integral = 0.0;
    for w in vc.trajectory.windows(2) {
        let f = |x: &[f64]| -(x[0] * x[0] - 1.0);
        integral += 0.5 * (w[1].0 - w[0].0) * (f(&w[0].1) + f(&w[1].1));
    }
    let floquet = vc.nontrivial_multipliers()[0].re;
    part.claims.push(Claim::check_close(
        "ch2.fig_2_2.vdp_period",
        2,
        "Period of the Van der Pol limit cycle (2.1), μ = K = 1, against the literature value (15 digits)",
        VDP_PERIOD,
        vc.period,
        "",
        Tolerance::Abs(VDP_TOL),
    ));
    part.claims.push(Claim::check_close(
        "ch2.fig_2_2.vdp_amplitude",
        2,
        "Amplitude max x of the Van der Pol limit cycle, μ = K = 1, against the literature value (15 digits)",
        VDP_AMPLITUDE,
        vamp,
        "",
        Tolerance::Abs(VDP_TOL),
    ));
    part.claims.push(
        Claim::check_bound(
            "ch2.fig_2_2.floquet_liouville",
            2,
            "The nontrivial Floquet multiplier from the variational equations equals \
             Liouville's exp(−μ∮(x² − 1)dt): |difference| (bound: trapezoid quadrature error)",
            (floquet - integral.exp()).abs(),
            1e-7,
            "",
        )
        .note(format!(
            "multiplier {floquet:.6e}; trapezoid quadrature on {} samples",
            vc.trajectory.len()
        )),
    );
    part.claims.push(
        Claim::check_bound(
            "ch2.fig_2_3.rayleigh_derivative_is_van_der_pol",
            2,
            "The derivative of the Rayleigh cycle (2.2), scaled y = √3 ẋ, is the Van der Pol \
             cycle (2.1): max(|T_R − T_VdP|, |√3 max ẋ − A_VdP|) (bound: Newton tolerance)",
            (rc.period - vc.period)
                .abs()
                .max((3f64.sqrt() * rvmax - vamp).abs()),
            VDP_TOL,
            "",
        )
        .note("Both cycles computed independently by Newton with exact monodromy."),
    );
    // Unscaled derivative (the report's literal "replace ẋ with y"): residual of (2.1).
    let worst = |scale: f64| {
        rc.trajectory
            .iter()
            .map(|(_, x)| {
                glc::rayleigh_to_van_der_pol_residual(&ray, [x[0], x[1]], scale)
                    .map(f64::abs)
                    .unwrap_or(f64::NAN)
            })
            .fold(0.0, f64::max)
    };
    let (worst_unscaled, worst_scaled) = (worst(1.0), worst(3f64.sqrt()));
    part.claims.push(
        Claim::erratum(
            2,
            "rayleigh_derivative_scaling",
            "§2.1.2, after (2.2)",
            "differentiating (2.2) with respect to time and replacing ẋ with y gives the Van der \
             Pol equation (2.1)",
            "it gives ÿ + μ(3y² − 1)ẏ + Ky = 0, a Liénard system of Van der Pol type; (2.1) \
             itself holds for y = √3 ẋ (the printed relation is right up to this scale factor)",
            "docs/errata/gait-limit-cycle.md#rayleigh-derivative-scaling",
        )
        .note(format!(
            "Along the Rayleigh cycle (μ = K = 1) the residual of (2.1) reaches \
             {worst_unscaled:.3} for y = ẋ and {worst_scaled:.1e} for y = √3 ẋ."
        )),
    );
    // §2.1.2, Figures 2.2–2.3: small oscillations are pumped up, large ones damped down, to
    // the one cycle. Judged on the tail of each trajectory of the phase portraits.
    let ics = [
        [0.1, 0.0],
        [3.0, 3.0],
        [-3.0, -2.0],
        [0.5, -3.5],
        [-0.2, 0.3],
    ];
    let n = ctx.pick(600, 2000);
    let t_end = 20.0;
    let mut tails = Vec::new();
    let mut vdp_tr = Vec::new();
    let mut ray_tr = Vec::new();
    for ic in &ics {
        let tv = trajectory(&vdp, ic, t_end, n).map_err(ep(id))?;
        let tr = trajectory(&ray, ic, t_end, n).map_err(ep(id))?;
        let tail_max = |tr: &[(f64, f64)], k: usize, period: f64| {
            let from = ((t_end - period) / t_end * n as f64).floor() as usize;
            tr[from..]
                .iter()
                .map(|p| if k == 0 { p.0 } else { p.1 })
                .fold(f64::NEG_INFINITY, f64::max)
        };
        tails.push((tail_max(&tv, 0, vc.period), tail_max(&tr, 1, rc.period)));
        vdp_tr.push(tv);
        ray_tr.push(tr);
    }
    // Sampling error of a maximum: |ẍ| dt²/8 ≤ 4e-4 at the quick sampling (dt = 0.033, |ẍ| ≲ 3);
    // the cycles attract with multiplier 9e-4 per period, three periods fit in 20 time units.
    let conv_tol = 2e-3;
    let reached = tails
        .iter()
        .filter(|(a, b)| (a - vamp).abs() <= conv_tol && (b - rvmax).abs() <= conv_tol)
        .count();
    part.claims.push(
        Claim::statement(
            "ch2.fig_2_2.one_attracting_cycle",
            2,
            "§2.1.2, Figs. 2.2–2.3",
            "Small oscillations are pumped up and large ones damped down to one stable \
             oscillation of intermediate amplitude (Van der Pol, Figure 2.2; the Rayleigh \
             oscillator of Figure 2.3 likewise)",
            Criterion::all(
                "initial conditions of the phase portraits (inside and outside the cycle) whose \
                 last period reaches the cycle's max x (Van der Pol) and max ẋ (Rayleigh) to \
                 2e-3 after 20 time units",
                reached,
                ics.len(),
            ),
        )
        .because(Cause::unexplained(
            "μ = K = 1 as the report gives no parameters; a failure would mean a second attractor",
        ))
        .note(format!(
            "tails (max x, max ẋ): {}",
            tails
                .iter()
                .map(|(a, b)| format!("({a:.4}, {b:.4})"))
                .collect::<Vec<_>>()
                .join(", ")
        )),
    );
    // Phase portraits (Figures 2.2 and 2.3).
    let mut pv = Plot::new("Van der Pol (2.1), μ = K = 1", "x", "ẋ");
    let mut pr = Plot::new("Rayleigh (2.2), μ = K = 1", "x", "ẋ");
    for ((ic, tv), tr) in ics.iter().zip(vdp_tr).zip(ray_tr) {
        pv = pv.dashed(&format!("x₀ = ({}, {})", ic[0], ic[1]), tv);
        pr = pr.dashed(&format!("x₀ = ({}, {})", ic[0], ic[1]), tr);
    }
    let cyc = |c: &glc::LimitCycle| c.trajectory.iter().map(|(_, x)| (x[0], x[1])).collect();
    pv = pv.line("limit cycle", cyc(&vc));
    pr = pr.line("limit cycle", cyc(&rc));
    part.figures.push(Figure::new(
        "fig_2_2_van_der_pol_phase",
        Some("2.2"),
        "Phase portrait of the Van der Pol oscillator: trajectories from five initial \
         conditions (dashed) converge to the limit cycle (solid, period 6.6633, amplitude \
         2.0086).",
        pv.render(),
    ));
    part.figures.push(Figure::new(
        "fig_2_3_rayleigh_phase",
        Some("2.3"),
        "Phase portrait of the Rayleigh oscillator (same initial conditions); its cycle has \
         the Van der Pol period and max ẋ = 2.0086/√3.",
        pr.render(),
    ));
    part.tables.push(DataTable::new(
        "fig_2_2_van_der_pol_cycle",
        &["t", "x", "xdot"],
        vc.trajectory
            .iter()
            .map(|(t, x)| vec![*t, x[0], x[1]])
            .collect(),
    ));
    part.snapshots.push(Snapshot::new(
        "ch2_fig_2_2_cycles",
        &serde_json::json!({
            "vdp_period": vc.period, "vdp_amplitude": vamp,
            "vdp_multiplier": floquet,
            "rayleigh_period": rc.period, "rayleigh_max_xdot": rvmax,
        }),
        8,
    ));
    part.note = "μ = K = 1 (the report gives no parameters); cycles by Newton on (x₀, T) with \
                 exact monodromy, DOPRI5 at rtol = atol = 1e-12. The report prints no number \
                 for these oscillators: period and amplitude are checks against the literature."
        .into();
    Ok(part)
}

fn lienard(_ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch2.eq_2_3_lienard_theorem";
    let er = e(id);
    let mut part = ChapterPart::new();
    let d = LienardDomain::new(10.0, 2000).map_err(&er)?;
    let cases: Vec<(&str, Lienard)> = vec![
        (
            "Van der Pol μ = 1: f = x² − 1, g = x",
            Lienard::van_der_pol(1.0, 1.0).map_err(&er)?,
        ),
        (
            "f = x² − 1, g = x + x³",
            Lienard::new(Box::new(|x| x * x - 1.0), Box::new(|x| x + x * x * x)),
        ),
        (
            "f = |x| − 1 (not C¹)",
            Lienard::new(Box::new(|x| x * x.re.signum() - 1.0), Box::new(|x| x)),
        ),
        (
            "g = x² (not odd)",
            Lienard::new(Box::new(|x| x * x - 1.0), Box::new(|x| x * x)),
        ),
        (
            "g = −x (not positive)",
            Lienard::new(Box::new(|x| x * x - 1.0), Box::new(|x| -x)),
        ),
        (
            "f = x² − 1 + x (not even)",
            Lienard::new(Box::new(|x| x * x - 1.0 + x), Box::new(|x| x)),
        ),
        (
            "f = (x² − 1)(x² − 4) (F has three positive zeros)",
            Lienard::new(Box::new(|x| (x * x - 1.0) * (x * x - 4.0)), Box::new(|x| x)),
        ),
    ];
    let mut rows: Vec<Vec<f64>> = Vec::new();
    let mut summary = Vec::new();
    for (name, l) in &cases {
        let r = glc::check_lienard(l, &d);
        let flags = [
            r.c1_differentiable.holds,
            r.c2_g_odd.holds,
            r.c3_g_positive.holds,
            r.c4_f_even.holds,
            r.c5_antiderivative.holds,
        ];
        rows.push(
            flags
                .iter()
                .map(|&b| f64::from(u8::from(b)))
                .chain([r.zero_a.unwrap_or(f64::NAN)])
                .collect(),
        );
        summary.push(serde_json::json!({"case": name, "conditions": flags, "a": r.zero_a}));
    }
    let vdp = glc::check_lienard(&cases[0].1, &d);
    let vdp_flags = [
        vdp.c1_differentiable.holds,
        vdp.c2_g_odd.holds,
        vdp.c3_g_positive.holds,
        vdp.c4_f_even.holds,
        vdp.c5_antiderivative.holds,
    ];
    part.claims.push(
        Claim::statement(
            "ch2.eq_2_3.van_der_pol_is_lienard",
            2,
            "§2.1.2, (2.3)",
            "The Van der Pol equation (2.1) is a Liénard system (2.3) satisfying the five \
             conditions of Liénard's theorem (unique stable limit cycle)",
            Criterion::all(
                "conditions 1–5 that hold for f = x² − 1, g = x on [−10, 10]",
                vdp_flags.iter().filter(|&&b| b).count(),
                5,
            ),
        )
        .because(Cause::unexplained(
            "the checker samples the conditions on a grid; see docs/models/oscillators.md",
        )),
    );
    part.claims.push(Claim::check_close(
        "ch2.eq_2_3.van_der_pol_zero_of_f",
        2,
        "The positive zero of F(x) = x³/3 − x (condition 5) is a = √3",
        3f64.sqrt(),
        vdp.zero_a.unwrap_or(f64::NAN),
        "",
        // Simpson's rule on 2000 intervals per half and bisection: 1e-9 is far above both.
        Tolerance::Abs(1e-9),
    ));
    let detected = rows[2..]
        .iter()
        .enumerate()
        .filter(|(k, r)| r[*k] == 0.0)
        .count();
    part.claims.push(Claim::check(
        "ch2.eq_2_3.checker_finds_each_violation",
        2,
        "Each of the five conditions, violated on purpose, is reported as failing",
        Criterion::all(
            "counterexamples |x| − 1 (condition 1), g = x² (2), g = −x (3), f with an odd part \
             (4), F with three positive zeros (5) whose condition is flagged",
            detected,
            5,
        ),
    ));
    part.note = "Conditions checked on [−10, 10] with 2000 intervals per half: C¹ by sampled jump \
                 detection, symmetries to 1e-12, F by Simpson's rule (docs/models/oscillators.md)."
        .into();
    part.tables.push(DataTable::new(
        "eq_2_3_lienard_conditions",
        &["c1", "c2", "c3", "c4", "c5", "a"],
        rows,
    ));
    part.snapshots
        .push(Snapshot::new("ch2_eq_2_3_lienard_conditions", &summary, 8));
    Ok(part)
}

fn fig_2_4(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch2.fig_2_4_passivity_oscillators";
    let er = e(id);
    let mut part = ChapterPart::new();
    let d = 0.5;
    let base = LurieOscillator::van_der_pol_type(d, 0.0).map_err(&er)?;
    let hopf = base.critical_gain(5.0, 500).map_err(&er)?;
    let a = 0.2;
    let fbase = LurieOscillator::fitzhugh_nagumo_type(a, 0.0, None).map_err(&er)?;
    let pitch = fbase.critical_gain(5.0, 500).map_err(&er)?;
    // k* of our instances: analytic d + φ'(0) and a + φ'(0) (φ'(0) = 0); bisection to 1e-12.
    part.claims.push(
        Claim::check_close(
            "ch2.fig_2_4.k_star_hopf",
            2,
            "Scenario 1 instance (G = s/(s² + 0.5 s + 1), φ = y³/3): k* equals the analytic \
             d = 0.5 with a complex pair crossing",
            d,
            if hopf.kind == CrossingKind::Hopf {
                hopf.k_star
            } else {
                f64::NAN
            },
            "",
            Tolerance::Abs(1e-9),
        )
        .note(format!("crossing at ω = {:.6}", hopf.omega)),
    );
    part.claims.push(
        Claim::statement(
            "ch2.fig_2_4.hopf_crossing_transversal",
            2,
            "§2.1.3, Scenario 1",
            "Van der Pol type: at k = k* a pair of complex conjugate poles crosses the imaginary \
             axis at non-zero speed (supercritical Hopf bifurcation)",
            Criterion::above(
                "crossing speed dRe λ/dk at k* of the complex pair of our scenario-1 instance \
                 (undefined if the crossing is real)",
                if hopf.kind == CrossingKind::Hopf {
                    hopf.speed
                } else {
                    f64::NAN
                },
                0.0,
            ),
        )
        .because(Cause::unexplained(
            "the instance is ours (the report gives only the structure)",
        )),
    );
    part.claims.push(Claim::check_close(
        "ch2.fig_2_4.k_star_pitchfork",
        2,
        "Scenario 2 instance (G = 1/(s + 0.2), φ = y³/3): k* equals the analytic a = 0.2 with a \
         single real pole crossing (pitchfork)",
        a,
        if pitch.kind == CrossingKind::Pitchfork {
            pitch.k_star
        } else {
            f64::NAN
        },
        "",
        Tolerance::Abs(1e-9),
    ));
    // Hopf: amplitude of the stable cycle vs k (averaging: y_max ≈ 2√(k − k*)).
    let ks: Vec<f64> = (1..=ctx.pick(6, 20))
        .map(|i| hopf.k_star + 0.6 * (i as f64 / ctx.pick(6, 20) as f64).powi(2))
        .collect();
    let copts = CycleOptions {
        transient_crossings: 60,
        ..CycleOptions::default()
    };
    let sec = Section::coordinate(2, 1, 0.0, Direction::Falling);
    let mut amp = Vec::new();
    let mut stable_count = 0;
    for &k in &ks {
        let o = LurieOscillator::van_der_pol_type(d, k).map_err(&er)?;
        let c = glc::find_limit_cycle(&o, &[0.05, 0.0], &sec, &copts).map_err(&er)?;
        let (_, ymax) = glc::cycle_extremes(&o, &c, 1, &copts.solver).map_err(&er)?;
        stable_count += usize::from(c.is_stable());
        amp.push((k, ymax));
    }
    let (k1, y1) = amp[0];
    let eps1 = k1 - hopf.k_star;
    part.claims.push(
        Claim::check_close(
            "ch2.fig_2_4.hopf_amplitude_near_k_star",
            2,
            "Just above k* the emerging cycle has the averaging amplitude 2√(k − k*)",
            2.0 * eps1.sqrt(),
            y1,
            "",
            // first-order averaging: relative error O(k − k*) ≤ 2 % on the first gain
            Tolerance::Rel(0.05),
        )
        .note(format!("k − k* = {eps1:.4}")),
    );
    let n_stable = stable_count;
    part.claims.push(
        Claim::statement(
            "ch2.fig_2_4.stable_cycle_above_k_star",
            2,
            "§2.1.3",
            "For k slightly above k* the unconnected system (u = 0) exhibits a self-sustained \
             stable limit cycle emerging from the origin",
            Criterion::all(
                format!(
                    "gains of the sweep k* < k ≤ k* + 0.6 ({} gains) at which our scenario-1 \
                     instance has a stable limit cycle",
                    amp.len()
                ),
                n_stable,
                amp.len(),
            ),
        )
        .because(Cause::unexplained(
            "the instance is ours; the report warns that further bifurcations may occur",
        )),
    );
    // Pitchfork: bistable equilibria without adaptation, cycle with adaptation.
    let tau = 10.0;
    let ad = glc::Adaptation::new(tau, 1.0).map_err(&er)?;
    let kf: Vec<f64> = (1..=ctx.pick(5, 16))
        .map(|i| a + 1.0 / tau + 0.02 + 0.8 * i as f64 / ctx.pick(5, 16) as f64)
        .collect();
    let sec2 = Section::coordinate(2, 0, 0.0, Direction::Rising);
    let mut famp = Vec::new();
    let mut global = 0;
    for &k in &kf {
        let o = LurieOscillator::fitzhugh_nagumo_type(a, k, Some(ad)).map_err(&er)?;
        let c1 = glc::find_limit_cycle(&o, &[0.01, 0.0], &sec2, &CycleOptions::default())
            .map_err(&er)?;
        let c2 = glc::find_limit_cycle(&o, &[3.0, -2.0], &sec2, &CycleOptions::default())
            .map_err(&er)?;
        global += usize::from(c1.is_stable() && (c1.period - c2.period).abs() < 1e-6);
        let (_, ymax) =
            glc::cycle_extremes(&o, &c1, 0, &CycleOptions::default().solver).map_err(&er)?;
        famp.push((k, ymax));
    }
    part.claims.push(
        Claim::statement(
            "ch2.fig_2_4.adaptation_gives_global_cycle",
            2,
            "§2.1.3, Scenario 2",
            "FitzHugh–Nagumo type: the bistable system becomes a system with a globally stable \
             limit cycle once the slow adaptation 1/(τs + 1) is added",
            Criterion::all(
                format!(
                    "gains of the sweep k* + 1/τ < k < k* + 1 ({} gains; τ = {tau}, adaptation \
                     gain 1) at which the cycles reached from (0.01, 0) and from (3, −2) are \
                     stable and coincide (periods to 1e-6)",
                    kf.len()
                ),
                global,
                kf.len(),
            ),
        )
        .because(Cause::unexplained(
            "the instance and the adaptation gain are ours (docs/models/oscillators.md)",
        )),
    );
    // Passivity inequality (2.4) along a closed-loop trajectory.
    let o = LurieOscillator::van_der_pol_type(d, 1.5).map_err(&er)?;
    let c = glc::find_limit_cycle(&o, &[0.5, 0.0], &sec, &CycleOptions::default()).map_err(&er)?;
    let defect = o.passivity_defect(&c.trajectory);
    part.claims.push(
        Claim::check_bound(
            "ch2.eq_2_4.passivity_along_trajectory",
            2,
            "The forward path satisfies (2.4) along the loop's trajectory: max_t [S(t) − S(0) − \
             ∫u y dt] (bound: trapezoid error of the supply integral)",
            defect,
            1e-4,
            "",
        )
        .note(
            "S = ½|x|² (P = I solves the KYP conditions); the defect is negative (strict \
               dissipation d ẏ² > 0)",
        ),
    );
    let eq: Vec<(f64, f64)> = (0..=40)
        .map(|i| {
            let k = a + 1.0 * i as f64 / 40.0;
            (k, (3.0 * (k - a)).sqrt())
        })
        .collect();
    let svg1 = Plot::new(
        "Scenario 1 (Van der Pol type): Hopf at k*",
        "k",
        "output amplitude max y",
    )
    .scatter("stable cycle", amp.clone())
    .line(
        "2√(k − k*)",
        (0..=60)
            .map(|i| {
                let k = hopf.k_star + 0.6 * i as f64 / 60.0;
                (k, 2.0 * (k - hopf.k_star).sqrt())
            })
            .collect(),
    )
    .vline(hopf.k_star, "k*")
    .render();
    let svg2 = Plot::new(
        "Scenario 2 (FitzHugh–Nagumo type): pitchfork at k*",
        "k",
        "y",
    )
    .line(
        "stable equilibria +√(3(k − k*)) (no adaptation)",
        eq.clone(),
    )
    .line(
        "stable equilibria −√(3(k − k*))",
        eq.iter().map(|&(k, y)| (k, -y)).collect(),
    )
    .scatter("cycle amplitude with adaptation (τ = 10)", famp.clone())
    .vline(pitch.k_star, "k*")
    .render();
    part.figures.push(Figure::new(
        "fig_2_4_bifurcations",
        Some("2.4"),
        "The two scenarios of the passivity-based oscillator of Figure 2.4: (left) a supercritical \
         Hopf bifurcation at k* = 0.5 with amplitude 2√(k − k*); (right) a pitchfork at k* = 0.2 \
         producing two stable equilibria, replaced by one attracting cycle with the slow \
         adaptation.",
        panel(&[svg1, svg2], 2),
    ));
    part.tables.push(DataTable::new(
        "fig_2_4_hopf_amplitude",
        &["k", "y_max"],
        amp.iter().map(|&(k, y)| vec![k, y]).collect(),
    ));
    part.snapshots.push(Snapshot::new(
        "ch2_fig_2_4_critical_gains",
        &serde_json::json!({"hopf": hopf, "pitchfork": pitch, "hopf_amplitudes": amp,
                            "fhn_amplitudes": famp}),
        6,
    ));
    part.note = "The report gives the structure of Figure 2.4 only; the instances (transfer \
                 functions, φ = y³/3, τ = 10) are ours (docs/models/oscillators.md), so k* and \
                 the amplitudes are checks against analytic values, and the scenarios' \
                 statements are tested on these instances."
        .into();
    Ok(part)
}

fn simplest_map(g: f64) -> glc::Result<StrideMap<SimplestWalker>> {
    Ok(StrideMap::new(
        SimplestWalker::garcia_1998(g)?,
        StrideOptions::default(),
    ))
}

fn compass_map(g: f64) -> glc::Result<StrideMap<CompassWalker>> {
    Ok(StrideMap::new(
        CompassWalker::report_d5_1(g)?,
        StrideOptions::default(),
    ))
}

fn fixed_point<M: PoincareMap>(map: &M, seed: &[f64]) -> glc::Result<FixedPoint> {
    glc::find_fixed_point(map, seed, &FixedPointOptions::default())
}

/// Garcia et al. (1998), γ = 0.009 (printed with 9 decimals; our recollection of the paper's
/// table, matching the converged computation to 1e-9).
const GARCIA_LONG: [f64; 2] = [0.200_310_900, -0.199_832_473];
const GARCIA_SHORT: [f64; 2] = [0.193_937_369, -0.203_866_927];

fn simplest_walker(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch2.simplest_walker_garcia_1998";
    let er = e(id);
    let mut part = ChapterPart::new();
    let w = SimplestWalker::garcia_1998(0.009).map_err(&er)?;
    let map = simplest_map(0.009).map_err(&er)?;
    let long = fixed_point(&map, &w.seed()).map_err(&er)?;
    let short = fixed_point(&map, &[0.1939, -0.2039]).map_err(&er)?;
    // One unit of the ninth printed decimal (the short-period θ* differs from it by 8e-10).
    let gtol = Tolerance::Abs(1e-9);
    for (name, what, paper, ours) in [
        (
            "theta",
            "θ* of the stable (long-period) gait at γ = 0.009",
            GARCIA_LONG[0],
            long.z[0],
        ),
        (
            "thetadot",
            "θ̇* of the stable gait at γ = 0.009",
            GARCIA_LONG[1],
            long.z[1],
        ),
        (
            "short_theta",
            "θ* of the unstable (short-period) gait",
            GARCIA_SHORT[0],
            short.z[0],
        ),
        (
            "short_thetadot",
            "θ̇* of the unstable gait",
            GARCIA_SHORT[1],
            short.z[1],
        ),
    ] {
        part.claims.push(Claim::check_close(
            format!("ch2.simplest_walker.fixed_point_{name}"),
            2,
            format!("{what} against Garcia et al. (1998)"),
            paper,
            ours,
            "rad or rad per √(L/g)",
            gtol,
        ));
    }
    let l0 = long.eigenvalues[0];
    part.claims.push(Claim::check_close(
        "ch2.simplest_walker.eigenvalue_re",
        2,
        "Stable gait at γ = 0.009: Re of the complex eigenvalue pair against the published −0.19 \
         (two decimals: ±0.005)",
        -0.19,
        l0.re,
        "",
        Tolerance::Abs(0.005),
    ));
    part.claims.push(
        Claim::check_close(
            "ch2.simplest_walker.eigenvalue_im",
            2,
            "Stable gait at γ = 0.009: |Im| of the complex eigenvalue pair against the published \
             0.58 (two decimals: ±0.005)",
            0.58,
            l0.im.abs(),
            "",
            Tolerance::Abs(0.005),
        )
        .because(Cause::unexplained(
            "sensitivity Jacobian at rtol = atol = 1e-11 and central differences agree to 4e-6 \
             (claim ch2.simplest_walker.jacobian_sensitivity_vs_fd), so the difference is not \
             ours to the third decimal; a finite-difference Jacobian in the publication is a \
             possible cause, not verified",
        ))
        .note(format!("converged: {:.5} ± {:.5}i", l0.re, l0.im.abs())),
    );
    part.claims.push(
        Claim::check_close(
            "ch2.simplest_walker.short_gait_eigenvalue",
            2,
            "Unstable gait at γ = 0.009: the unstable eigenvalue against the published 4.0 (two \
             significant digits: ±0.05)",
            4.0,
            short.eigenvalues[0].re,
            "",
            Tolerance::Abs(0.05),
        )
        .note(format!("other eigenvalue {:.4}", short.eigenvalues[1].re)),
    );
    let fd = map.jacobian_fd(&long.z, glc::FD_STEP).map_err(&er)?;
    part.claims.push(Claim::check_bound(
        "ch2.simplest_walker.jacobian_sensitivity_vs_fd",
        2,
        "Stride-map Jacobian by variational equations with saltation equals central finite \
             differences: max |ΔJ| (bound: FD truncation C h² with measured C ≈ 4e4, h = 1e-5)",
        (&fd - &long.jacobian).amax(),
        5e-5,
        "",
    ));
    // γ^(1/3) scaling on small slopes.
    let gammas = [1e-6, 3e-6, 1e-5, 3e-5, 1e-4];
    let mut pts = Vec::new();
    for &g in &gammas {
        let w = SimplestWalker::garcia_1998(g).map_err(&er)?;
        let fp = fixed_point(&simplest_map(g).map_err(&er)?, &w.seed()).map_err(&er)?;
        pts.push((g.ln(), fp.z[0].ln(), fp.duration));
    }
    let n = pts.len() as f64;
    let (sx, sy) = pts.iter().fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
    let (mx, my) = (sx / n, sy / n);
    let slope = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>()
        / pts.iter().map(|p| (p.0 - mx).powi(2)).sum::<f64>();
    let coeff = (pts[0].1 - pts[0].0 / 3.0).exp();
    part.claims.push(
        Claim::check_close(
            "ch2.simplest_walker.gamma_one_third",
            2,
            "Stance angle scaling θ* ∝ γ^(1/3) of Garcia et al. (1998): exponent of a log-log \
             fit on 1e-6 ≤ γ ≤ 1e-4 (tolerance: the O(γ^(2/3)) correction over the fit range)",
            1.0 / 3.0,
            slope,
            "",
            Tolerance::Abs(0.005),
        )
        .note(format!(
            "θ*/γ^(1/3) → {coeff:.4} as γ → 0; step period → {:.4} (in √(L/g))",
            pts[0].2
        )),
    );
    // Continuation: period-doubling onset.
    let g0 = 0.004;
    let w0 = SimplestWalker::garcia_1998(g0).map_err(&er)?;
    let branch = glc::continue_branch(
        simplest_map,
        g0,
        0.0165,
        &w0.seed(),
        1,
        &ContinuationOptions::default(),
    )
    .map_err(&er)?;
    let pd = branch
        .bifurcations
        .iter()
        .find(|b| b.kind == BifurcationKind::PeriodDoubling)
        .map_or(f64::NAN, |b| b.parameter);
    part.claims.push(Claim::check_close(
        "ch2.simplest_walker.period_doubling_onset",
        2,
        "The period-one gait is stable for 0 < γ < 0.015 (Garcia et al. 1998, abstract; two \
         significant digits): slope at which a multiplier crosses −1, by continuation",
        0.015,
        pd,
        "rad",
        Tolerance::Abs(0.0005),
    ));
    // Brute-force bifurcation diagram (cascade and loss of stable gaits).
    let ncol = ctx.pick(60, 240);
    let (ga, gb) = (0.014, 0.0200);
    let gs: Vec<f64> = (0..=ncol)
        .map(|k| ga + (gb - ga) * k as f64 / ncol as f64)
        .collect();
    let seed = fixed_point(
        &simplest_map(ga).map_err(&er)?,
        &SimplestWalker::garcia_1998(ga).map_err(&er)?.seed(),
    )
    .map_err(&er)?
    .z;
    let diag =
        glc::bifurcation_diagram(simplest_map, &gs, &seed, ctx.pick(300, 1000), 32).map_err(&er)?;
    let mut dots = Vec::new();
    let mut periods = Vec::new();
    let mut last_walking = f64::NAN;
    for col in &diag {
        for p in &col.points {
            dots.push((col.parameter, p[0]));
        }
        if col.failure.is_none() {
            last_walking = col.parameter;
            periods.push((col.parameter, period_of(&col.points, PERIOD_TOL)));
        }
    }
    let first = |from: f64, pred: &dyn Fn(usize) -> bool| {
        periods
            .iter()
            .find(|(g, p)| *g > from && pred(*p))
            .map_or(f64::NAN, |(g, _)| *g)
    };
    let p2 = first(0.0, &|p| p == 2);
    let p4 = first(p2, &|p| p == 4);
    let chaos = first(p4, &|p| p == 0 || p >= 8);
    part.claims.push(
        Claim::check(
            "ch2.simplest_walker.period_doubling_cascade",
            2,
            "Increasing γ, period-2, period-4 and then apparently chaotic gaits follow one \
             another before walking stops (the cascade of Garcia et al. 1998)",
            Criterion::truth(
                "on the slope grid: first period 2 < first period 4 < first period ≥ 8 (or none \
                 up to 16) < last walking slope",
                p2 < p4 && p4 < chaos && chaos < last_walking,
            ),
        )
        .note(format!(
            "grid of {} slopes on [{ga}, {gb}]: period 2 from {p2:.5}, period 4 from {p4:.5}, \
             period ≥ 8 or none from {chaos:.5}, last walking {last_walking:.5} (32 iterates \
             after the transient, periodic to 1e-6)",
            gs.len()
        )),
    );
    part.claims.push(Claim::check_close(
        "ch2.simplest_walker.loss_of_stable_gaits",
        2,
        "Beyond γ ≈ 0.019 (read from the published bifurcation diagram, two significant \
         digits) the walker has no stable gait: last slope of the grid at which the followed \
         attractor still walks",
        0.019,
        last_walking,
        "rad",
        Tolerance::Abs(0.0005),
    ));
    let svg = Plot::new(
        "Simplest walker: bifurcation diagram",
        "slope γ (rad)",
        "θ after heel strike (rad)",
    )
    .scatter("attractor (32 iterates)", dots.clone())
    .vline(pd, "period doubling")
    .render();
    let svg2 = Plot::new("Simplest walker: θ* ∝ γ^(1/3)", "ln γ", "ln θ*")
        .scatter("fixed points", pts.iter().map(|p| (p.0, p.1)).collect())
        .line(
            "slope 1/3",
            pts.iter().map(|p| (p.0, coeff.ln() + p.0 / 3.0)).collect(),
        )
        .render();
    part.figures.push(Figure::new(
        "simplest_walker_bifurcation",
        None,
        "Bifurcation diagram of the simplest walking model (Garcia et al. 1998): θ at heel strike \
         over the slope, period doubling at γ ≈ 0.0151, cascade to chaos and loss of walking near \
         γ ≈ 0.019; right: the γ^(1/3) scaling of the stance angle.",
        panel(&[svg, svg2], 2),
    ));
    part.tables.push(DataTable::new(
        "simplest_walker_bifurcation",
        &["gamma_rad", "theta_rad"],
        dots.iter().map(|&(g, t)| vec![g, t]).collect(),
    ));
    part.snapshots.push(Snapshot::new(
        "ch2_simplest_walker_fixed_points",
        &serde_json::json!({
            "long": long.z, "long_eig": [l0.re, l0.im.abs()], "long_period": long.duration,
            "short": short.z, "short_eig": [short.eigenvalues[0].re, short.eigenvalues[1].re],
            "exponent": slope, "coefficient": coeff, "period_doubling": pd,
            "p2": p2, "p4": p4, "chaos": chaos, "last_walking": last_walking,
        }),
        6,
    ));
    part.note = "The simplest walking model of ref. [19] (Garcia et al. 1998), which the report's \
                 walker extends; the report prints none of these numbers, so every comparison \
                 is a check against the publication (nine-decimal fixed points as recalled \
                 from its results table, the period-doubling slope from its abstract)."
        .into();
    Ok(part)
}

/// Iterates that repeat to this ∞-distance count as periodic (well above the integration error
/// 1e-11, well below the spread of period-2 points ≈ 1e-3).
const PERIOD_TOL: f64 = 1e-6;

/// Smallest p ≤ 16 with ‖z_k − z_{k+p}‖∞ ≤ tol for all recorded k, 0 if none.
fn period_of(points: &[Vec<f64>], tol: f64) -> usize {
    glc::period_of_points(points, 16, tol).unwrap_or(0)
}

fn compass_branch(id: &'static str, g_end: f64) -> Result<glc::Branch> {
    let g0 = 0.004;
    let w = CompassWalker::report_d5_1(g0).map_err(e(id))?;
    glc::continue_branch(
        compass_map,
        g0,
        g_end,
        &w.seed(),
        1,
        &ContinuationOptions {
            step: 2.5e-4,
            ..ContinuationOptions::default()
        },
    )
    .map_err(e(id))
}

/// The fixed point of the branch point nearest to slope `g` (a seed for Newton at `g`).
fn nearest_z(branch: &glc::Branch, g: f64) -> Vec<f64> {
    branch
        .points
        .iter()
        .min_by(|a, b| (a.parameter - g).abs().total_cmp(&(b.parameter - g).abs()))
        .expect("a branch has at least its first point")
        .z
        .clone()
}

/// Table 2.1 of the report as printed (compliant ground, 20-sim BDF, tolerances 1e-10):
/// slope, λ₁, λ₂.
const TABLE_2_1: [(&str, &str, &str); 4] = [
    ("0.007", "-0.2856", "-0.0005"),
    ("0.009", "-0.3147", "-0.0007"),
    ("0.012", "-0.3623", "-0.0008"),
    ("0.018", "-0.5177", "-0.0007"),
];

/// Perturbation sizes of the finite-perturbation (secant) readings of Table 2.1 (rad, rad/s).
const SECANT_STEPS: [f64; 5] = [1e-2, 1e-3, 1e-4, 1e-5, 1e-6];

fn parse(p: &str) -> f64 {
    crate::harness::claim::parse_printed(p).unwrap_or(f64::NAN)
}

/// An eigenvalue pair (λ₁, λ₂) of one reading of Table 2.1.
type EigPair = (nalgebra::Complex<f64>, nalgebra::Complex<f64>);

/// The eigenvalues of largest and of smallest modulus.
fn extreme_eigs(ev: &[nalgebra::Complex<f64>]) -> (nalgebra::Complex<f64>, nalgebra::Complex<f64>) {
    (ev[0], ev[ev.len() - 1])
}

/// A computed eigenvalue reproduces a printed real one at its printed precision.
fn reproduces(z: nalgebra::Complex<f64>, printed: &str) -> bool {
    let half = crate::harness::claim::half_unit_of_last_digit(printed).unwrap_or(0.0);
    (z.re - parse(printed)).abs() <= half && z.im.abs() <= half
}

fn fmt_eigs(ev: &[nalgebra::Complex<f64>]) -> String {
    ev.iter()
        .map(|z| {
            if z.im.abs() > 5e-5 {
                format!(
                    "{:.4} {} {:.4}i",
                    z.re,
                    if z.im < 0.0 { "−" } else { "+" },
                    z.im.abs()
                )
            } else {
                format!("{:.4}", z.re)
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// Finite-perturbation Jacobian of `map` at `z` with absolute step `h`: forward (secant)
/// `(S(z + h e_j) − S(z)) / h` or central `(S(z + h e_j) − S(z − h e_j)) / 2h`.
fn perturbation_jacobian<M: PoincareMap>(
    map: &M,
    z: &[f64],
    h: f64,
    central: bool,
) -> glc::Result<nalgebra::DMatrix<f64>> {
    let scheme = if central {
        glc::Differences::Central
    } else {
        glc::Differences::Forward
    };
    let all: Vec<usize> = (0..map.dim()).collect();
    glc::difference_jacobian(map, z, &all, &vec![h; all.len()], scheme)
}

/// The 2 × 2 block on [θ, θ̇] of a Jacobian of the 3-D rigid section (φ̇ frozen at its
/// fixed-point value: the report's state space [θ θ̇]).
fn theta_block(j: &nalgebra::DMatrix<f64>) -> nalgebra::DMatrix<f64> {
    j.view((0, 0), (2, 2)).into_owned()
}

/// ASCII stem of a section coordinate for CSV headers (`θ̇` → `theta_dot`, `δ_st` → `delta_st`).
fn coordinate_stem(name: &str) -> String {
    let mut out = String::new();
    for c in name.chars() {
        match c {
            'θ' => out.push_str("theta"),
            'φ' => out.push_str("phi"),
            'δ' => out.push_str("delta"),
            'ℓ' => out.push('l'),
            'ż' => out.push_str("z_dot"),
            '\u{307}' => out.push_str("_dot"),
            c if c.is_ascii_alphanumeric() || c == '_' => out.push(c),
            _ => out.push('_'),
        }
    }
    out
}

/// The Floquet modes of fixed points at several slopes as a data table: one row per slope and
/// mode (by decreasing |λ|), the multiplier, its residual, and per section coordinate the
/// eigenvector component (real, imaginary) and its weight |v_i|².
pub(super) fn floquet_table(stem: &str, per_slope: &[(f64, &glc::FloquetModes)]) -> DataTable {
    let coords = per_slope
        .first()
        .map_or(&[][..], |(_, m)| &m.coordinates[..]);
    let mut cols: Vec<String> = [
        "gamma_rad",
        "mode",
        "multiplier_re",
        "multiplier_im",
        "modulus",
        "residual",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for c in coords {
        let s = coordinate_stem(&c.name);
        cols.extend([
            format!("v_{s}_re"),
            format!("v_{s}_im"),
            format!("weight_{s}"),
        ]);
    }
    let mut rows = Vec::new();
    for (g, modes) in per_slope {
        for (k, m) in modes.modes.iter().enumerate() {
            let mut r = vec![
                *g,
                k as f64,
                m.multiplier.re,
                m.multiplier.im,
                m.modulus,
                m.residual,
            ];
            for (v, w) in m.vector.iter().zip(m.weights()) {
                r.extend([v.re, v.im, w]);
            }
            rows.push(r);
        }
    }
    let names: Vec<&str> = cols.iter().map(String::as_str).collect();
    DataTable::new(stem, &names, rows)
}

/// The coordinates carrying at least 1 % of a mode's weight |v_i|², largest first, e.g.
/// `φ̇ 81 %, θ̇ 18 %, θ 1 %`.
pub(super) fn mode_weights(modes: &glc::FloquetModes, k: usize) -> String {
    let m = &modes.modes[k];
    let mut w: Vec<(usize, f64)> = m.weights().into_iter().enumerate().collect();
    w.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
    w.iter()
        .filter(|(_, x)| *x >= 0.01)
        .map(|(i, x)| format!("{} {:.0} %", modes.coordinates[*i].name, 100.0 * x))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Largest residual of the modes and largest distance of their multipliers from the fixed
/// point's (nalgebra) eigenvalues relative to ‖J‖_F, over several fixed points.
pub(super) fn floquet_defects<'a>(fps: impl IntoIterator<Item = &'a FixedPoint>) -> (f64, f64) {
    fps.into_iter().fold((0.0_f64, 0.0_f64), |(r, d), fp| {
        let scale = fp.jacobian.norm().max(f64::MIN_POSITIVE);
        let dist = fp
            .modes
            .modes
            .iter()
            .zip(&fp.eigenvalues)
            .map(|(m, z)| (m.multiplier - z).norm() / scale)
            .fold(0.0, f64::max);
        (r.max(fp.modes.max_residual()), d.max(dist))
    })
}

/// Bound of the Floquet residual checks: 100 ε, a backward-stable eigensolver's residual
/// `‖J v − λ v‖₂ / ‖J‖_F` on matrices of size ≤ 12 is a small multiple of n ε.
pub(super) const FLOQUET_RESIDUAL_BOUND: f64 = 100.0 * f64::EPSILON;
/// Bound of the multiplier agreement checks: faer's and nalgebra's eigenvalues of the same
/// Jacobian relative to ‖J‖_F, both backward stable: condition number × a few ε.
pub(super) const FLOQUET_AGREEMENT_BOUND: f64 = 1e-10;

fn table_2_1(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch2.table_2_1_eigenvalues";
    let er = e(id);
    let mut part = ChapterPart::new();
    let branch = compass_branch(id, 0.025)?;
    let pd = branch
        .bifurcations
        .iter()
        .find(|b| b.kind == BifurcationKind::PeriodDoubling)
        .map_or(f64::NAN, |b| b.parameter);
    let model_doc = "docs/models/walkers.md#rigid-contact-limit-and-table-21";
    let choice = "rigid-contact limit (plastic impact, instantaneous double support) of the \
                  report's compliant-ground walker, section (θ, θ̇, φ̇⁺)";
    // Readings of the printed eigenvalues: exact (sensitivity) Jacobian of the 3-D map and its
    // [θ, θ̇] block; forward and central finite-perturbation Jacobians of both at each step.
    let readings = [
        "forward secant, 3-D",
        "forward secant, 2-D block",
        "central, 3-D",
        "central, 2-D block",
    ];
    // matched[r][s] = printed entries reproduced by reading r at step s
    let mut matched = vec![vec![0usize; SECANT_STEPS.len()]; readings.len()];
    let mut secant_rows = Vec::new();
    let mut fd_error = 0.0_f64;
    let mut falls = Vec::new();
    let mut rows = Vec::new();
    let mut spread_notes = Vec::new();
    let mut table_fps = Vec::new();
    for (row, &(gp, l1p, l2p)) in TABLE_2_1.iter().enumerate() {
        let g = parse(gp);
        let map = compass_map(g).map_err(&er)?;
        let fp = fixed_point(&map, &nearest_z(&branch, g)).map_err(&er)?;
        table_fps.push((g, fp.clone()));
        let ev = &fp.eigenvalues;
        let (big, small) = extreme_eigs(ev);
        let block_ev = glc::sorted_eigenvalues(&theta_block(&fp.jacobian));
        // every reading's (λ₁, λ₂) at this slope
        let mut all: Vec<(nalgebra::Complex<f64>, nalgebra::Complex<f64>)> =
            vec![(big, small), extreme_eigs(&block_ev)];
        for (s, &h) in SECANT_STEPS.iter().enumerate() {
            for (c, central) in [false, true].into_iter().enumerate() {
                // a perturbed stride that falls leaves this reading undefined (NaN)
                let j3 = match perturbation_jacobian(&map, &fp.z, h, central) {
                    Ok(j) => j,
                    Err(glc::Error::TrajectoryFailed { .. }) => {
                        falls.push(format!(
                            "γ = {gp}, h = {h:.0e} ({})",
                            if central { "central" } else { "forward" }
                        ));
                        nalgebra::DMatrix::from_element(3, 3, f64::NAN)
                    }
                    Err(err) => return Err(HarnessError::experiment(id, err)),
                };
                let e3 = glc::sorted_eigenvalues(&j3);
                let e2 = glc::sorted_eigenvalues(&theta_block(&j3));
                for (k, evs) in [e3, e2].iter().enumerate() {
                    let (a, b) = extreme_eigs(evs);
                    let r = 2 * c + k;
                    matched[r][s] +=
                        usize::from(reproduces(a, l1p)) + usize::from(reproduces(b, l2p));
                    secant_rows.push(vec![g, r as f64, h, a.re, a.im, b.re, b.im]);
                    all.push((a, b));
                    if central && k == 0 && h == glc::FD_STEP {
                        for (x, y) in evs.iter().zip(ev) {
                            fd_error = fd_error.max((x - y).norm());
                        }
                    }
                }
            }
        }
        let range = |f: &dyn Fn(&EigPair) -> f64| {
            all.iter()
                .map(f)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |a, v| {
                    (a.0.min(v), a.1.max(v))
                })
        };
        let r1 = range(&|p| p.0.re);
        let r2 = range(&|p| p.1.re);
        let spans = |r: (f64, f64), p: &str| {
            if r.0 <= parse(p) && parse(p) <= r.1 {
                "spans"
            } else {
                "does not span"
            }
        };
        let sens = |r: (f64, f64), p: &str| {
            format!(
                "over the {} Jacobian readings tried at this slope (exact and finite-perturbation \
                 with h = 1e-2 … 1e-6, forward and central, 3-D map and its 2-D [θ, θ̇] block) \
                 the real part ranges {:.4} … {:.4}, which {} the printed {p}",
                all.len(),
                r.0,
                r.1,
                spans(r, p)
            )
        };
        spread_notes.push(format!("{:.4} … {:.4} at γ = {gp}", r1.0, r1.1));
        let beyond_flip = g > pd;
        let cause1 = if beyond_flip {
            Cause::erratum("ch2.erratum.table_2_1_gamma_0_018")
        } else {
            Cause::model_choice(choice, model_doc, sens(r1, l1p))
        };
        let cause2 = if beyond_flip {
            Cause::erratum("ch2.erratum.table_2_1_gamma_0_018")
        } else {
            Cause::model_choice(choice, model_doc, sens(r2, l2p))
        };
        part.claims.push(
            Claim::reproduce(
                format!("ch2.table_2_1.gamma_{gp}.eig_1"),
                2,
                "§2.2.2, Table 2.1",
                format!(
                    "γ = {gp}: first eigenvalue of the stride-function Jacobian (ours: real part \
                     of the eigenvalue of largest modulus)"
                ),
                l1p,
                big.re,
                "",
                Tolerance::half_unit(l1p).expect("printed number"),
            )
            .because(cause1)
            .note(format!(
                "ours (3-D section): {}; the 2-D [θ, θ̇] block: {}",
                fmt_eigs(ev),
                fmt_eigs(&block_ev)
            )),
        );
        part.claims.push(
            Claim::reproduce(
                format!("ch2.table_2_1.gamma_{gp}.eig_2"),
                2,
                "§2.2.2, Table 2.1",
                format!(
                    "γ = {gp}: second eigenvalue of the stride-function Jacobian (ours: real part \
                     of the eigenvalue of smallest modulus)"
                ),
                l2p,
                small.re,
                "",
                Tolerance::half_unit(l2p).expect("printed number"),
            )
            .because(cause2),
        );
        rows.push(vec![
            g,
            parse(l1p),
            parse(l2p),
            big.re,
            big.im,
            big.norm(),
            small.re,
        ]);
        let _ = row;
    }
    // Floquet modes of the four fixed points: which coordinates the slowest mode moves.
    let (floquet_residual, floquet_agreement) = floquet_defects(table_fps.iter().map(|(_, f)| f));
    part.claims.push(Claim::check_bound(
        "ch2.table_2_1.floquet_residual",
        2,
        "Floquet modes of the 3-D stride-map Jacobians at the four Table 2.1 slopes (faer \
         eigenvectors): largest relative residual ‖J v − λ v‖₂ / ‖J‖_F (bound 100 ε, backward \
         stability)",
        floquet_residual,
        FLOQUET_RESIDUAL_BOUND,
        "",
    ));
    part.claims.push(Claim::check_bound(
        "ch2.table_2_1.floquet_multipliers_agree",
        2,
        "The multipliers of the Floquet modes (faer) equal the eigenvalues of the same Jacobians \
         (nalgebra's Schur form) at the four slopes: largest |Δλ| / ‖J‖_F (bound 1e-10: \
         condition number × a few ε)",
        floquet_agreement,
        FLOQUET_AGREEMENT_BOUND,
        "",
    ));
    let mode_refs: Vec<(f64, &glc::FloquetModes)> =
        table_fps.iter().map(|(g, f)| (*g, &f.modes)).collect();
    part.tables
        .push(floquet_table("table_2_1_floquet_modes", &mode_refs));
    let slow: Vec<String> = table_fps
        .iter()
        .map(|(g, f)| {
            format!(
                "γ = {g}: λ₁ = {} ({})",
                fmt_eigs(&f.eigenvalues[..1]),
                mode_weights(&f.modes, 0)
            )
        })
        .collect();
    let dominant: Vec<&str> = table_fps
        .iter()
        .filter_map(|(_, f)| f.modes.slowest())
        .map(|m| m.dominant_coordinate())
        .map(|i| table_fps[0].1.modes.coordinates[i].name.as_str())
        .collect();
    let same = dominant.windows(2).all(|w| w[0] == w[1]);
    let floquet_note = format!(
        " Floquet modes (eigenvectors of the 3-D Jacobian; table table_2_1_floquet_modes): the \
         slowest mode, of the multiplier of largest modulus, moves mostly {} ({}); weights \
         |v_i|² of the unit eigenvector with θ in rad and θ̇, φ̇ in rad/s. At γ = 0.018, beyond \
         the period doubling, that mode is the unstable flip direction.",
        if same {
            format!(
                "{} at all four slopes",
                dominant.first().copied().unwrap_or("—")
            )
        } else {
            format!("{} at the four slopes", dominant.join(", "))
        },
        slow.join("; ")
    );
    let slow_snapshot: Vec<Vec<f64>> = table_fps
        .iter()
        .filter_map(|(_, f)| f.modes.slowest())
        .map(|m| m.weights())
        .collect();
    // γ = 0.018 lies beyond the period doubling: the printed stable eigenvalues can only be
    // those of a period-2 gait's two-step map S².
    let g18 = 0.018;
    let m18 = compass_map(g18).map_err(&er)?;
    let p1 = fixed_point(&m18, &nearest_z(&branch, g18)).map_err(&er)?;
    let kick: Vec<f64> =
        p1.z.iter()
            .enumerate()
            .map(|(i, v)| if i == 0 { v + 1e-3 } else { *v })
            .collect();
    let s2 = glc::Iterated { map: &m18, p: 2 };
    let p2 = glc::find_fixed_point(
        &s2,
        &kick,
        &FixedPointOptions {
            pre_iterations: 100,
            ..FixedPointOptions::default()
        },
    )
    .map_err(&er)?;
    let split = (p2.z[0] - p1.z[0]).abs();
    let (s2big, s2small) = extreme_eigs(&p2.eigenvalues);
    part.claims.push(
        Claim::erratum(
            2,
            "table_2_1_gamma_0_018",
            "§2.2.2, Table 2.1 and the text after it",
            "γ = 0.018: eigenvalues [−0.5177 −0.0007] of J = ∂S/∂x̃ at a fixed point x̃* = S(x̃*), \
             inside the unit circle, while the text places γ = 0.018 in the period-two range \
             0.0157 < γ < 0.022",
            "beyond the period doubling at γ = 0.0157 the period-one fixed point has a real \
             multiplier below −1, so no stable fixed point of S exists at γ = 0.018; stable \
             multipliers there are those of the two-step map S² of the period-two gait. Read \
             as eigenvalues of ∂S²/∂x̃ the row is admissible (a stable period-two orbit's S² \
             multiplier runs from +1 at the flip to −1 at the next doubling, through −0.5177); \
             read as labelled it contradicts the text",
            "docs/errata/gait-limit-cycle.md#table-2-1-gamma-0-018",
        )
        .note(format!(
            "Rigid-contact limit at γ = 0.018 (flip at {pd:.5}): period-one multipliers {}; the \
             period-two gait exists (θ of its two steps differ by {split:.4} rad) and its S² has \
             eigenvalues {}.",
            fmt_eigs(&p1.eigenvalues),
            fmt_eigs(&p2.eigenvalues)
        )),
    );
    let s2_cause = |p: &str, z: nalgebra::Complex<f64>| {
        Cause::model_choice(
            choice,
            model_doc,
            format!(
                "the two-step reading gives {:.4} against the printed {p}; under rigid contact \
                 the period-two window starts at γ = {pd:.5} instead of 0.0157, so γ = 0.018 is \
                 {:.4} rad past our flip against 0.0023 in the report",
                z.re,
                g18 - pd
            ),
        )
    };
    part.claims.push(
        Claim::reproduce(
            "ch2.table_2_1.gamma_0.018.two_step_eig_1",
            2,
            "§2.2.2, Table 2.1",
            "γ = 0.018, read as the period-two gait's two-step map S²: first eigenvalue (ours: \
             real part of the eigenvalue of largest modulus of ∂S²/∂x̃)",
            "-0.5177",
            s2big.re,
            "",
            Tolerance::half_unit("-0.5177").expect("printed number"),
        )
        .because(s2_cause("-0.5177", s2big)),
    );
    part.claims.push(
        Claim::reproduce(
            "ch2.table_2_1.gamma_0.018.two_step_eig_2",
            2,
            "§2.2.2, Table 2.1",
            "γ = 0.018, read as the two-step map S²: second eigenvalue (ours: real part of the \
             eigenvalue of smallest modulus of ∂S²/∂x̃)",
            "-0.0007",
            s2small.re,
            "",
            Tolerance::half_unit("-0.0007").expect("printed number"),
        )
        .because(s2_cause("-0.0007", s2small)),
    );
    // Finite-perturbation readings: would any perturbation size give the printed table?
    for (r, name) in readings.iter().enumerate() {
        let best = matched[r].iter().copied().max().unwrap_or(0);
        let per_step = SECANT_STEPS
            .iter()
            .zip(&matched[r])
            .map(|(h, m)| format!("h = {h:.0e}: {m}"))
            .collect::<Vec<_>>()
            .join(", ");
        part.claims.push(
            Claim::statement(
                format!(
                    "ch2.table_2_1.perturbation_{}",
                    name.replace([',', '-'], "")
                        .replace(' ', "_")
                        .replace("__", "_")
                ),
                2,
                "§2.2.2, Table 2.1",
                format!(
                    "Table 2.1 read as eigenvalues of a finite-perturbation Jacobian of the \
                     stride map ({name}) at a perturbation size a user would pick"
                ),
                Criterion::fraction(
                    "largest fraction, over h = 1e-2, 1e-3, 1e-4, 1e-5, 1e-6 (rad, rad/s), of \
                     the 8 printed entries reproduced at their printed precision (real, within \
                     ±5e-5)",
                    best,
                    2 * TABLE_2_1.len(),
                    1.0,
                ),
            )
            .because(Cause::model_choice(
                choice,
                model_doc,
                format!(
                    "over all readings and perturbation sizes the real part of λ₁ ranges {} \
                     (table table_2_1_perturbation_jacobians)",
                    spread_notes.join("; ")
                ),
            ))
            .note(format!("{name}: entries reproduced per step: {per_step}")),
        );
    }
    let shared = "Our model is the rigid-contact limit (plastic impact, instantaneous double \
                 support) of the report's walker (M = 3 kg, m = 0.1 kg, L = 0.7 m, r = 0.05 m); \
                 the report used a compliant ground (K = 1e6 N/m, λ = 5.2e7 N·s/m²) and a 2-D \
                 section [θ, θ̇] with φ̇ ≈ 0. Ours is 3-D (θ, θ̇, φ̇⁺) because the swing rate after \
                 impact is not fixed by θ̇ for m > 0; the 2-D [θ, θ̇] block (φ̇ frozen) is reported \
                 alongside. Readings of the perturbation Jacobians: 0 = forward 3-D, 1 = forward \
                 2-D block, 2 = central 3-D, 3 = central 2-D block."
        .to_string();
    part.note = shared;
    part.note.push_str(&floquet_note);
    if !falls.is_empty() {
        part.note.push_str(&format!(
            " A perturbed stride falls (reading undefined, no entry reproduced) at {}.",
            falls.join(", ")
        ));
    }
    part.claims.push(Claim::check_bound(
        "ch2.table_2_1.central_differences_converge",
        2,
        "Central differences with h = 1e-5 reproduce the eigenvalues of the sensitivity \
         Jacobian at the four slopes: max |Δλ| (bound: truncation C h² + integration error \
         1e-11/h ≈ 1e-5, with margin)",
        fd_error,
        1e-4,
        "",
    ));
    // The printed period-one range: our flip, and the simplest walker's for comparison.
    let w0 = SimplestWalker::garcia_1998(0.004).map_err(&er)?;
    let sbranch = glc::continue_branch(
        simplest_map,
        0.004,
        0.0165,
        &w0.seed(),
        1,
        &ContinuationOptions::default(),
    )
    .map_err(&er)?;
    let spd = sbranch
        .bifurcations
        .iter()
        .find(|b| b.kind == BifurcationKind::PeriodDoubling)
        .map_or(f64::NAN, |b| b.parameter);
    let (plo, phi) = (spd.min(pd), spd.max(pd));
    part.claims.push(
        Claim::reproduce(
            "ch2.table_2_1.period_one_range",
            2,
            "§2.2.2, text after Table 2.1",
            "The period-one gait is observed for 0 < γ < 0.0157 rad: upper end (ours: the \
             period doubling of the period-one branch, by continuation)",
            "0.0157",
            pd,
            "rad",
            Tolerance::half_unit("0.0157").expect("printed number"),
        )
        .because(Cause::model_choice(
            choice,
            model_doc,
            format!(
                "the flip is at {pd:.5} for the report's masses and arc feet and at {spd:.5} for \
                 the simplest walker (point feet, m/M → 0); the rigid models span {plo:.5} … \
                 {phi:.5}, which {} the printed 0.0157",
                if plo <= 0.0157 && 0.0157 <= phi {
                    "spans"
                } else {
                    "does not span"
                }
            ),
        )),
    );
    // Period of the followed attractor over the sweep: stable period-one fixed points along
    // the branch (and Newton below its start), then the brute-force diagram beyond 0.014.
    let mut low = Vec::new();
    let start = &branch.points[0].z;
    for g in [0.001, 0.002, 0.003] {
        let fp = fixed_point(&compass_map(g).map_err(&er)?, start)
            .map_err(|err| HarnessError::experiment(id, format!("γ = {g}: {err}")))?;
        low.push((g, fp.is_stable()));
    }
    let ncol = ctx.pick(48, 240);
    let (ga, gb) = (0.014, 0.026);
    let gs: Vec<f64> = (0..=ncol)
        .map(|k| ga + (gb - ga) * k as f64 / ncol as f64)
        .collect();
    let diag = glc::bifurcation_diagram(
        compass_map,
        &gs,
        &nearest_z(&branch, ga),
        ctx.pick(150, 500),
        16,
    )
    .map_err(&er)?;
    let last_walking = diag
        .iter()
        .filter(|c| c.failure.is_none())
        .map(|c| c.parameter)
        .fold(f64::NAN, f64::max);
    // (slope, period of the attractor; 0 = none up to 16; usize::MAX = falls)
    let mut sweep: Vec<(f64, usize)> = low
        .iter()
        .map(|&(g, st)| (g, if st { 1 } else { 0 }))
        .chain(branch.points.iter().filter(|p| p.parameter < ga).map(|p| {
            (
                p.parameter,
                if p.eigenvalues[0].norm() < 1.0 { 1 } else { 0 },
            )
        }))
        .collect();
    sweep.extend(diag.iter().map(|c| {
        (
            c.parameter,
            if c.failure.is_some() {
                usize::MAX
            } else {
                period_of(&c.points, PERIOD_TOL)
            },
        )
    }));
    let within = |lo: f64, hi: f64| sweep.iter().filter(move |(g, _)| *g > lo && *g < hi);
    let count = |lo: f64, hi: f64, pred: &dyn Fn(usize) -> bool| {
        (
            within(lo, hi).filter(|(_, p)| pred(*p)).count(),
            within(lo, hi).count(),
        )
    };
    // first slope past the flip with a period above two (or a fall)
    let first_p4 = sweep
        .iter()
        .find(|(g, p)| *g > pd && *p > 2)
        .map_or(f64::NAN, |(g, _)| *g);
    let failing = |lo: f64, hi: f64, pred: &dyn Fn(usize) -> bool| {
        let v: Vec<String> = within(lo, hi)
            .filter(|(_, p)| !pred(*p))
            .map(|(g, p)| match *p {
                usize::MAX => format!("{g:.5} (falls)"),
                0 => format!("{g:.5} (none ≤ 16)"),
                p => format!("{g:.5} (period {p})"),
            })
            .collect();
        if v.is_empty() {
            "none".to_string()
        } else {
            v.join(", ")
        }
    };
    let (n1, t1) = count(0.0, 0.0157, &|p| p == 1);
    part.claims.push(
        Claim::statement(
            "ch2.table_2_1.period_one_gait",
            2,
            "§2.2.2, text after Table 2.1",
            "The period-one gait is observed for the slope angles 0 < γ < 0.0157 rad",
            Criterion::all(
                "slopes of the sweep in (0, 0.0157) (0.001–0.003, then the continuation grid \
                 from 0.004 in steps of 2.5e-4) at which the period-one gait is stable",
                n1,
                t1,
            ),
        )
        .because(Cause::model_choice(
            choice,
            model_doc,
            format!("under rigid contact the period-one range ends at {pd:.5}"),
        )),
    );
    let (n2, t2) = count(0.0157, 0.022, &|p| p == 2);
    part.claims.push(
        Claim::statement(
            "ch2.table_2_1.period_two_gait",
            2,
            "§2.2.2, text after Table 2.1",
            "Period-two gaits for 0.0157 < γ < 0.022 rad",
            Criterion::all(
                format!(
                    "slopes of the sweep in (0.0157, 0.022) ({} columns of the brute-force \
                     diagram, 16 iterates after the transient) at which the followed attractor \
                     has period two (to 1e-6)",
                    t2
                ),
                n2,
                t2,
            ),
        )
        .because(Cause::model_choice(
            choice,
            model_doc,
            format!(
                "under rigid contact period two is followed by higher periods from \
                 {first_p4:.5}, and the flip is at {pd:.5}"
            ),
        ))
        .note(format!(
            "slopes without period two: {}",
            failing(0.0157, 0.022, &|p| p == 2)
        )),
    );
    let (nh, th) = count(0.0157, 0.022, &|p| p != 1);
    part.claims.push(
        Claim::statement(
            "ch2.table_2_1.higher_period_for_steeper_slopes",
            2,
            "§2.2.2, text after Table 2.1",
            "For slopes steeper than 0.0157 rad, higher-period gaits are recognized",
            Criterion::all(
                "slopes of the sweep in (0.0157, 0.022) at which the followed attractor is not \
                 period-one",
                nh,
                th,
            ),
        )
        .because(Cause::model_choice(
            choice,
            model_doc,
            format!("under rigid contact the period-one gait is stable up to {pd:.5}"),
        ))
        .note(format!(
            "period-one slopes: {}",
            failing(0.0157, 0.022, &|p| p != 1)
        )),
    );
    let (ns, ts) = count(0.0, 0.022, &|p| (1..=16).contains(&p));
    part.claims.push(
        Claim::statement(
            "ch2.table_2_1.stable_limit_cycle_range",
            2,
            "§2.2.2, text after Table 2.1",
            "There is a stable limit cycle for the whole range 0 < γ < 0.022 rad of the \
             eigenvalue calculation",
            Criterion::all(
                "slopes of the sweep in (0, 0.022) at which the walker has a stable periodic \
                 gait (stable period-one fixed point, or a walking attractor of period ≤ 16)",
                ns,
                ts,
            ),
        )
        .because(Cause::model_choice(
            choice,
            model_doc,
            "slopes near the period doubling converge too slowly for the 16-iterate period test, \
             and past the cascade the attractor is aperiodic",
        ))
        .note(format!(
            "slopes without a periodic gait: {}; the followed attractor walks up to γ = \
             {last_walking:.4} (the report's 0.022 is the end of its calculation, not a limit \
             it states)",
            failing(0.0, 0.022, &|p| (1..=16).contains(&p))
        )),
    );
    let dots: Vec<(f64, f64)> = diag
        .iter()
        .flat_map(|c| c.points.iter().map(move |p| (c.parameter, p[0])))
        .collect();
    let svg_bd = Plot::new(
        "Report's walker (rigid): bifurcation diagram",
        "slope γ (rad)",
        "θ after heel strike (rad)",
    )
    .scatter("attractor (16 iterates)", dots.clone())
    .vline(pd, "period doubling")
    .render();
    part.figures.push(Figure::new(
        "table_2_1_bifurcation_diagram",
        None,
        "Bifurcation diagram of the report's walker under rigid contact: θ after heel strike of \
         the followed attractor over the slope (period one, period doubling, loss of walking).",
        svg_bd,
    ));
    part.tables.push(DataTable::new(
        "table_2_1_bifurcation_diagram",
        &["gamma_rad", "theta_rad"],
        dots.iter().map(|&(g, t)| vec![g, t]).collect(),
    ));
    // Modulus of the eigenvalues along the branch.
    let modp: Vec<(f64, f64)> = branch
        .points
        .iter()
        .map(|p| (p.parameter, p.eigenvalues[0].norm()))
        .collect();
    let rep: Vec<(f64, f64)> = TABLE_2_1
        .iter()
        .map(|r| (parse(r.0), parse(r.1).abs()))
        .collect();
    let svg = Plot::new(
        "Report's walker: stride-map spectral radius vs slope",
        "slope γ (rad)",
        "max |λ|",
    )
    .line("rigid contact (ours)", modp.clone())
    .scatter("Table 2.1 |λ₁| (compliant contact)", rep)
    .vline(pd, "period doubling (ours)")
    .hline(1.0, "|λ| = 1")
    .render();
    part.figures.push(Figure::new(
        "table_2_1_eigenvalues",
        None,
        "Spectral radius of the stride map of the report's walker under rigid contact along the \
         period-one branch, with the |λ₁| of Table 2.1 (compliant contact).",
        svg,
    ));
    part.tables.push(DataTable::new(
        "table_2_1_eigenvalues",
        &[
            "gamma_rad",
            "report_l1",
            "report_l2",
            "ours_l1_re",
            "ours_l1_im",
            "ours_l1_abs",
            "ours_smallest",
        ],
        rows.clone(),
    ));
    part.tables.push(DataTable::new(
        "table_2_1_perturbation_jacobians",
        &[
            "gamma_rad",
            "reading",
            "step",
            "l1_re",
            "l1_im",
            "l2_re",
            "l2_im",
        ],
        secant_rows,
    ));
    part.snapshots.push(Snapshot::new(
        "ch2_table_2_1_eigenvalues",
        &serde_json::json!({"rows": rows, "period_doubling": pd, "last_walking": last_walking,
                            "simplest_period_doubling": spd, "matched": matched,
                            "two_step": [s2big.re, s2small.re],
                            "slow_mode_weights": slow_snapshot}),
        5,
    ));

    Ok(part)
}

fn fig_2_7(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch2.fig_2_7_limit_cycles";
    let er = e(id);
    let mut part = ChapterPart::new();
    let g = 0.012;
    let branch = compass_branch(id, g)?;
    let w = CompassWalker::report_d5_1(g).map_err(&er)?;
    let map = compass_map(g).map_err(&er)?;
    let fp = fixed_point(&map, &branch.points.last().expect("non-empty").z).map_err(&er)?;
    let mut x0 = [0.0; 4];
    w.lift(&fp.z, &mut x0);
    let dt = ctx.pick(0.01, 0.002);
    let tr = glc::stride_trajectory(&w, &x0, dt, &StrideOptions::default())
        .map_err(&er)?
        .ok_or_else(|| HarnessError::experiment(id, "the fixed-point stride failed"))?;
    let mut xp = [0.0; 4];
    w.reset(0, &tr.last().expect("samples").1, &mut xp);
    let closes = (0..4).map(|k| (xp[k] - x0[k]).abs()).fold(0.0, f64::max);
    part.claims.push(
        Claim::check_bound(
            "ch2.fig_2_7.cycle_closes",
            2,
            "The limit cycle of the report's walker at γ = 0.012 (rigid contact) closes after one \
             step and leg swap: max |x⁺(T) − x(0)| (bound: Newton tolerance 1e-11 with margin)",
            closes,
            1e-10,
            "rad, rad/s",
        )
        .note(format!("step period T = {:.5} s", fp.duration)),
    );
    part.claims.push(
        Claim::statement(
            "ch2.fig_2_7.stable_limit_cycle",
            2,
            "§2.2.2, Fig. 2.7",
            "At γ = 0.012 rad the walker's state converges to a (stable) limit cycle",
            Criterion::below(
                "spectral radius of the stride-map Jacobian at the fixed point, γ = 0.012",
                fp.spectral_radius(),
                1.0,
            ),
        )
        .because(Cause::model_choice(
            "rigid-contact limit of the report's compliant-ground walker",
            "docs/models/walkers.md#rigid-contact-limit-and-table-21",
            "the multipliers at γ = 0.012 are those of ch2.table_2_1.gamma_0.012",
        ))
        .note(format!("eigenvalues {}", fmt_eigs(&fp.eigenvalues))),
    );
    let before = tr.last().expect("samples").1[2];
    let jump = (xp[2] - before).abs();
    part.claims.push(
        Claim::statement(
            "ch2.fig_2_7.impact_discontinuity",
            2,
            "Fig. 2.7 (caption)",
            "The phase plot of θ is discontinuous because the stance velocity changes suddenly \
             upon impact with the ground",
            Criterion::above(
                "|θ̇⁺ − θ̇⁻| / |θ̇⁻| at heel strike (threshold: a visible jump, 1 % of the \
                 pre-impact rate)",
                jump / before.abs(),
                0.01,
            ),
        )
        .because(Cause::model_choice(
            "plastic instantaneous impact",
            "docs/models/walkers.md#heel-strike",
            "a compliant ground spreads the same jump over the contact time",
        ))
        .note(format!("θ̇⁻ = {before:.4} rad/s, θ̇⁺ = {:.4} rad/s", xp[2])),
    );
    let col = |k: usize| -> Vec<(f64, f64)> { tr.iter().map(|(t, x)| (*t, x[k])).collect() };
    let ph =
        |a: usize, b: usize| -> Vec<(f64, f64)> { tr.iter().map(|(_, x)| (x[a], x[b])).collect() };
    let svgs = vec![
        Plot::new("θ over a step", "t (s)", "θ (rad)")
            .line("θ", col(0))
            .render(),
        Plot::new("φ over a step", "t (s)", "φ (rad)")
            .line("φ", col(1))
            .render(),
        Plot::new("stance leg", "θ (rad)", "θ̇ (rad/s)")
            .line("cycle", ph(0, 2))
            .render(),
        Plot::new("inter-leg angle", "φ (rad)", "φ̇ (rad/s)")
            .line("cycle", ph(1, 3))
            .render(),
    ];
    part.figures.push(Figure::new(
        "fig_2_7_limit_cycles",
        Some("2.7"),
        "Limit cycle of the report's walker (M = 3 kg, m = 0.1 kg, L = 0.7 m, r = 0.05 m) on \
         γ = 0.012 rad under rigid contact: θ, φ over one step and the phase plots; the heel \
         strike and leg swap close the cycle (the report's Figure 2.7 is for compliant contact).",
        panel(&svgs, 2),
    ));
    part.tables.push(DataTable::new(
        "fig_2_7_limit_cycle",
        &[
            "t_s",
            "theta_rad",
            "phi_rad",
            "thetadot_rad_s",
            "phidot_rad_s",
        ],
        tr.iter()
            .map(|(t, x)| vec![*t, x[0], x[1], x[2], x[3]])
            .collect(),
    ));
    part.snapshots.push(Snapshot::new(
        "ch2_fig_2_7_fixed_point",
        &serde_json::json!({"z": fp.z, "period_s": fp.duration}),
        7,
    ));
    part.note = "The report's walker (M = 3 kg, m = 0.1 kg, L = 0.7 m, r = 0.05 m) under rigid \
                 contact; the report's Figure 2.7 is for compliant ground contact."
        .into();
    Ok(part)
}

struct BasinResult {
    grid: BasinGrid,
    cells: Vec<glc::BasinCell>,
}

fn basin<M: PoincareMap>(
    ctx: &Ctx,
    label: &str,
    map: &M,
    center: &[f64],
    grid: BasinGrid,
    crit: &BasinCriterion,
) -> glc::Result<BasinResult> {
    let pr = ctx.progress(label, (grid.counts[0] * grid.counts[1]) as u64);
    let cells = glc::basin_of_attraction(map, center, &grid, crit, &|| pr.inc())?;
    Ok(BasinResult { grid, cells })
}

/// Principal-axis aspect ratio of the inside cells (deviations divided by `scale`).
fn aspect(b: &BasinResult, scale: [f64; 2]) -> glc::Result<f64> {
    Ok(glc::basin_aspect_ratio(&b.grid, &b.cells, scale)?.unwrap_or(f64::NAN))
}

fn basin_figure(title: &str, b: &BasinResult, xl: &str, yl: &str) -> String {
    let (nx, ny) = (b.grid.counts[0], b.grid.counts[1]);
    let xs: Vec<f64> = (0..nx).map(|i| b.grid.deviation(i, 0)[0]).collect();
    let ys: Vec<f64> = (0..ny).map(|j| b.grid.deviation(0, j)[1]).collect();
    let z: Vec<Vec<f64>> = (0..ny)
        .map(|j| {
            (0..nx)
                .map(|i| f64::from(u8::from(b.cells[j * nx + i].inside)))
                .collect()
        })
        .collect();
    Heatmap::new(title, xl, yl, xs, ys, z)
        .categories(&[
            (0.0, "falls", "#dddddd"),
            (1.0, "walks 50 steps", "#0072B2"),
        ])
        .render()
}

fn fig_2_8(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch2.fig_2_8_basin";
    let er = e(id);
    let mut part = ChapterPart::new();
    let crit = BasinCriterion::default();
    let n = ctx.pick(20, 100);
    // Simplest walker at γ = 0.009 (Schwab & Wisse 2001 computed its basin).
    let map = simplest_map(0.009).map_err(&er)?;
    let w = SimplestWalker::garcia_1998(0.009).map_err(&er)?;
    let fp = fixed_point(&map, &w.seed()).map_err(&er)?;
    let grid = BasinGrid {
        axes: [0, 1],
        ranges: [[-0.05, 0.05], [-0.05, 0.05]],
        counts: [n, n],
    };
    let sb = basin(ctx, "basin simplest walker", &map, &fp.z, grid, &crit).map_err(&er)?;
    let frac = sb.cells.iter().filter(|c| c.inside).count() as f64 / sb.cells.len() as f64;
    let asp = aspect(&sb, [0.1, 0.1]).map_err(&er)?;
    part.claims.push(
        Claim::check(
            "ch2.fig_2_8.simplest_basin_thin",
            2,
            "The basin of the simplest walker at γ = 0.009 is a thin, elongated region of the \
             section (Schwab & Wisse 2001)",
            Criterion::above(
                "principal-axis aspect ratio of the cells walking 50 steps in a ±0.05 rad × \
                 ±0.05 (√(g/L)) window",
                asp,
                2.0,
            ),
        )
        .note(format!(
            "walking fraction of the window {frac:.3} ({n}×{n} grid)"
        )),
    );
    let mut svgs = vec![basin_figure(
        "simplest walker, γ = 0.009",
        &sb,
        "Δθ (rad)",
        "Δθ̇ (√(g/L))",
    )];
    let mut snap = vec![serde_json::json!({"walker": "simplest", "gamma": 0.009,
        "fraction": frac, "aspect": asp})];
    // The report's walker (rigid) at γ = 0.007 and 0.012: survival for 50 steps (the report's
    // test) and convergence to the fixed point, per cell; aspect ratios in the report's
    // scaling of the deviations by θ = 0.4 rad and θ̇ = 0.8 rad/s.
    let branch = compass_branch(id, 0.012)?;
    let nc = ctx.pick(12, 60);
    let scale = [0.4, 0.8];
    let mut survived_total = 0;
    let mut converged_total = 0;
    let mut aspects = Vec::new();
    let mut symmetric = Vec::new();
    let mut radial = Vec::new();
    let mut boundary_rows = Vec::new();
    // the basin along 16 rays of the scaled plane (φ̇ at its fixed-point value), the boundary
    // located by bisection: its shape does not depend on the grid's resolution
    let radial_opts = glc::RadialBasinOptions {
        directions: 16,
        s_max: 0.3,
        scan: ctx.pick(15, 60),
        tol: 1e-4,
    };
    for g in [0.007, 0.012] {
        let map = compass_map(g).map_err(&er)?;
        let fp = fixed_point(&map, &nearest_z(&branch, g)).map_err(&er)?;
        let rb = glc::radial_basin(&map, &fp.z, [0, 1], scale, &radial_opts, &crit).map_err(&er)?;
        aspects.push(rb.aspect_ratio().unwrap_or(f64::NAN));
        for (a, r) in rb.angles.iter().zip(&rb.radii) {
            boundary_rows.push(vec![
                g,
                *a,
                *r,
                r * scale[0] * a.cos(),
                r * scale[1] * a.sin(),
            ]);
        }
        radial.push(rb);
        let grid = BasinGrid {
            axes: [0, 1],
            ranges: [[-0.4 * 0.25, 0.4 * 0.25], [-0.8 * 0.5, 0.8 * 0.5]],
            counts: [nc, nc],
        };
        let pr = ctx.progress(&format!("basin report walker γ={g}"), (nc * nc) as u64);
        // (survives 50 strides, ends within 1e-6 of the fixed point)
        let outcome: Vec<(bool, bool)> = (0..nc * nc)
            .into_par_iter()
            .map(|k| -> glc::Result<(bool, bool)> {
                let d = grid.deviation(k % nc, k / nc);
                let mut z = fp.z.clone();
                z[0] += d[0];
                z[1] += d[1];
                let cell = glc::basin_cell(
                    &map,
                    &z,
                    &fp.z,
                    &BasinCriterion {
                        steps: crit.steps,
                        convergence_tol: Some(1e-6),
                        rule: glc::ConvergenceRule::AfterAllStrides,
                    },
                )?;
                pr.inc();
                Ok((cell.failure.is_none(), cell.inside))
            })
            .collect::<glc::Result<Vec<_>>>()
            .map_err(&er)?;
        let cells: Vec<glc::BasinCell> = outcome
            .iter()
            .map(|&(s, _)| glc::BasinCell {
                inside: s,
                steps: crit.steps,
                failure: None,
            })
            .collect();
        let b = BasinResult { grid, cells };
        survived_total += outcome.iter().filter(|o| o.0).count();
        converged_total += outcome.iter().filter(|o| o.0 && o.1).count();
        let inside: Vec<usize> = (0..nc * nc).filter(|&k| outcome[k].0).collect();
        let mirrored = inside
            .iter()
            .filter(|&&k| {
                let (i, j) = (k % nc, k / nc);
                outcome[(nc - 1 - j) * nc + (nc - 1 - i)].0
            })
            .count();
        symmetric.push(if inside.is_empty() {
            f64::NAN
        } else {
            mirrored as f64 / inside.len() as f64
        });
        let f = inside.len() as f64 / (nc * nc) as f64;
        svgs.push(basin_figure(
            &format!("report's walker (rigid), γ = {g}"),
            &b,
            "Δθ (rad)",
            "Δθ̇ (rad/s)",
        ));
        snap.push(serde_json::json!({"walker": "report_rigid", "gamma": g, "fraction": f}));
        part.tables.push(DataTable::new(
            format!("fig_2_8_basin_gamma_{g}"),
            &["dtheta_rad", "dthetadot_rad_s", "inside"],
            (0..nc * nc)
                .map(|k| {
                    let d = b.grid.deviation(k % nc, k / nc);
                    vec![d[0], d[1], f64::from(u8::from(b.cells[k].inside))]
                })
                .collect(),
        ));
    }
    part.tables.push(DataTable::new(
        "fig_2_8_basin_boundary",
        &[
            "gamma_rad",
            "angle_rad",
            "radius_scaled",
            "dtheta_rad",
            "dthetadot_rad_s",
        ],
        boundary_rows,
    ));
    let model_doc = "docs/models/walkers.md#rigid-contact-limit-and-table-21";
    let choice = "rigid-contact limit of the report's compliant-ground walker";
    part.claims.push(
        Claim::statement(
            "ch2.fig_2_8.fifty_steps_means_convergence",
            2,
            "§2.2.2, Fig. 2.8",
            "The initial conditions with which the walker manages at least 50 steps are those \
             whose trajectories converge towards the stable limit cycle",
            Criterion::all(
                format!(
                    "cells of the two {nc}×{nc} grids (γ = 0.007, 0.012) that walk 50 steps and \
                     end within 1e-6 of the fixed point"
                ),
                converged_total,
                survived_total,
            ),
        )
        .because(Cause::model_choice(
            choice,
            model_doc,
            "a survivor that does not converge lies on another attractor of the rigid model",
        )),
    );
    let narrow = aspects.iter().copied().fold(f64::INFINITY, f64::min);
    part.claims.push(
        Claim::statement(
            "ch2.fig_2_8.basin_narrow",
            2,
            "§2.2.2",
            "The basin of attraction of the passive walker is very narrow",
            Criterion::above(
                "smaller principal-axis aspect ratio of the basin at γ = 0.007 and 0.012: the \
                 polygon through its boundary along 16 rays of the plane of deviations scaled \
                 by θ = 0.4 rad and θ̇ = 0.8 rad/s as in Fig. 2.8, each boundary point the \
                 largest disturbance still walking 50 steps, by bisection to 1e-4 (threshold 2, \
                 fixed with the simplest-walker check)",
                narrow,
                2.0,
            ),
        )
        .because(Cause::model_choice(
            choice,
            model_doc,
            format!(
                "aspect ratios {}",
                aspects
                    .iter()
                    .map(|a| format!("{a:.2}"))
                    .collect::<Vec<_>>()
                    .join(" and ")
            ),
        )),
    );
    let sym = symmetric.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    part.claims.push(
        Claim::statement(
            "ch2.fig_2_8.basin_not_symmetric",
            2,
            "§2.2.2",
            "The basin of attraction does not have a simple symmetric shape",
            Criterion::below(
                "larger fraction, at γ = 0.007 and 0.012, of walking cells whose point mirror \
                 through the fixed point (−Δθ, −Δθ̇) also walks (threshold 0.9: a symmetric set \
                 gives 1 up to the grid)",
                sym,
                0.9,
            ),
        )
        .because(Cause::model_choice(
            choice,
            model_doc,
            format!(
                "mirror fractions {}",
                symmetric
                    .iter()
                    .map(|a| format!("{a:.2}"))
                    .collect::<Vec<_>>()
                    .join(" and ")
            ),
        )),
    );
    // Directional robustness: the distance to the basin boundary depends on the direction
    // (eight directions of the scaled plane, every second ray of the radial basin at 0.012).
    let radii: Vec<f64> = radial[1].radii.iter().step_by(2).copied().collect();
    let (rmin, rmax) = radii
        .iter()
        .fold((f64::INFINITY, 0.0_f64), |a, &r| (a.0.min(r), a.1.max(r)));
    part.claims.push(
        Claim::statement(
            "ch2.fig_2_8.directional_radius",
            2,
            "§2.2.2",
            "The distances from the fixed point to the boundaries of the basin differ between \
             directions, so a robustness radius must name its direction",
            Criterion::above(
                "ratio of the largest to the smallest disturbance still walking 50 steps, along \
                 8 directions of the scaled (Δθ/0.4, Δθ̇/0.8) plane at γ = 0.012 (threshold 2, \
                 fixed before the run)",
                rmax / rmin.max(1e-300),
                2.0,
            ),
        )
        .because(Cause::model_choice(
            choice,
            model_doc,
            "the rigid basin is measured; the compliant one is not",
        ))
        .note(format!(
            "radii in scaled units along 0°, 45°, …, 315°: {}",
            radii
                .iter()
                .map(|r| format!("{r:.4}"))
                .collect::<Vec<_>>()
                .join(", ")
        )),
    );
    snap.push(
        serde_json::json!({"walker": "report_rigid", "gamma": 0.012, "radii": radii,
        "aspects": aspects, "mirror": symmetric}),
    );
    part.figures.push(Figure::new(
        "fig_2_8_basin",
        Some("2.8"),
        "Basins of attraction on the Poincaré section (cells that walk at least 50 steps, the \
         report's criterion): the simplest walker at γ = 0.009 (compare Schwab & Wisse 2001), \
         and the report's walker under rigid contact at γ = 0.007 and 0.012 (φ̇ at its \
         fixed-point value; the report's Figure 2.8 is for compliant contact).",
        panel(&svgs, 3),
    ));
    part.snapshots
        .push(Snapshot::new("ch2_fig_2_8_basins", &snap, 4));
    part.note = "Basins by the report's test: perturb the fixed point on the section and walk \
                 at least 50 steps (the report's Figure 2.8 is for compliant ground contact; \
                 ours is its rigid-contact limit)."
        .into();
    Ok(part)
}

fn fig_2_9(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch2.fig_2_9_step_down";
    let er = e(id);
    let mut part = ChapterPart::new();
    // The report's sweep: slopes in (0, 0.022]; step-downs of discrete heights.
    let slopes: Vec<f64> = if ctx.quick {
        vec![0.004, 0.008, 0.012, 0.018, 0.020]
    } else {
        (1..=22).map(|k| 0.001 * k as f64).collect()
    };
    let heights: Vec<f64> = if ctx.quick {
        (1..=8).map(|k| 1e-3 * k as f64).collect()
    } else {
        (1..=20).map(|k| 5e-4 * k as f64).collect()
    };
    let branch = compass_branch(id, *slopes.last().expect("slopes"))?;
    // The report's test for Figure 2.9: handle the step-down without falling (50 steps): the
    // dropped stride and 50 more.
    let survive = BasinCriterion {
        steps: 51,
        convergence_tol: None,
        rule: glc::ConvergenceRule::AfterAllStrides,
    };
    // The largest recoverable step-down in the period-one range: back on the cycle (to 1e-4)
    // after the dropped stride and 50 more, found by scan and bisection.
    let converge = BasinCriterion {
        steps: 51,
        convergence_tol: Some(1e-4),
        rule: glc::ConvergenceRule::AfterAllStrides,
    };
    let opts = StrideOptions::default();
    let pr = ctx.progress("step-down vs slope", slopes.len() as u64);
    struct SlopeResult {
        gamma: f64,
        period: usize,
        largest: Option<f64>,
        survived: Vec<bool>,
        velocity: f64,
        loss: f64,
    }
    let results: Vec<SlopeResult> = slopes
        .par_iter()
        .map(|&g| -> glc::Result<SlopeResult> {
            let w = CompassWalker::report_d5_1(g)?;
            let map = compass_map(g)?;
            let fp = fixed_point(&map, &nearest_z(&branch, g))?;
            // the attractor: iterate from the fixed point slightly kicked
            let mut z = fp.z.clone();
            z[0] += 1e-4;
            let transient = ctx.pick(200, 400);
            let mut orbit = glc::Walk::new(&map, &z)
                .take(transient + 16)
                .map(|o| match o? {
                    glc::MapOutcome::Step { z, .. } => Ok(z),
                    glc::MapOutcome::Failed { mode } => {
                        Err(glc::Error::TrajectoryFailed { mode, t: f64::NAN })
                    }
                })
                .collect::<glc::Result<Vec<_>>>()?;
            orbit.drain(..transient);
            let period = period_of(&orbit, PERIOD_TOL);
            // velocity and impact loss averaged over one period of the attractor
            let p = period.max(1);
            let (mut v, mut loss) = (0.0, 0.0);
            for zk in orbit.iter().take(p) {
                let mut x = [0.0; 4];
                w.lift(zk, &mut x);
                let StrideOutcome::Step(s) = glc::simulate_stride(&w, &x, false, &opts)? else {
                    return Err(glc::Error::TrajectoryFailed {
                        mode: glc::FailureMode::Fell,
                        t: f64::NAN,
                    });
                };
                loss += (w.kinetic_energy(&s.x_minus) - w.kinetic_energy(&s.x_plus)) / p as f64;
                v += w.hip_advance(&x, &s.x_minus) / s.duration / p as f64;
            }
            let walker = StrideMap::new(&w, opts.clone());
            let survived =
                glc::step_down_scan(&walker, &orbit[..1], &heights, &survive, false)?.recovered;
            let largest = if period == 1 && g <= 0.012 + 1e-12 {
                Some(
                    glc::step_down_robustness(
                        &walker,
                        std::slice::from_ref(&fp.z),
                        &glc::ScanOptions {
                            max: 0.02,
                            scan: if ctx.quick { 8 } else { 20 },
                            tol: if ctx.quick { 2e-4 } else { 2e-5 },
                        },
                        &converge,
                    )?
                    .0,
                )
            } else {
                None
            };
            pr.inc();
            Ok(SlopeResult {
                gamma: g,
                period,
                largest,
                survived,
                velocity: v,
                loss,
            })
        })
        .collect::<glc::Result<Vec<_>>>()
        .map_err(&er)?;
    let model_doc = "docs/models/walkers.md#robustness-measures";
    let choice = "rigid-contact limit of the report's compliant-ground walker";
    // (a) robustness grows with the slope in 0 < γ < 0.012
    let pone: Vec<&SlopeResult> = results.iter().filter(|r| r.largest.is_some()).collect();
    let pairs = pone.len().saturating_sub(1);
    let grows = pone
        .windows(2)
        .filter(|w| w[1].largest > w[0].largest)
        .count();
    part.claims.push(
        Claim::statement(
            "ch2.fig_2_9.step_down_grows_with_slope",
            2,
            "§2.2.2, Fig. 2.9",
            "Increasing the slope in 0 < γ < 0.012 rad improves the robustness: a steeper slope \
             allows a bigger step-down",
            Criterion::all(
                "consecutive pairs of slopes of the sweep in (0, 0.012] whose largest \
                 recoverable step-down (back on the cycle to 1e-4 after 50 steps) increases",
                grows,
                pairs,
            ),
        )
        .because(Cause::model_choice(
            choice,
            model_doc,
            "the rigid model's step-down curve is in the table fig_2_9_step_down",
        ))
        .note(format!(
            "largest step-down (mm): {}",
            pone.iter()
                .map(|r| format!(
                    "{:.3} at γ = {:.3}",
                    r.largest.unwrap_or(f64::NAN) * 1e3,
                    r.gamma
                ))
                .collect::<Vec<_>>()
                .join(", ")
        )),
    );
    // (b) period one in 0 < γ < 0.012, mainly period two above
    let below: Vec<&SlopeResult> = results
        .iter()
        .filter(|r| r.gamma <= 0.012 + 1e-12)
        .collect();
    let above: Vec<&SlopeResult> = results
        .iter()
        .filter(|r| r.gamma > 0.012 + 1e-12 && r.gamma <= 0.022 + 1e-12)
        .collect();
    let periods = |v: &[&SlopeResult]| {
        v.iter()
            .map(|r| format!("{:.3}: {}", r.gamma, r.period))
            .collect::<Vec<_>>()
            .join(", ")
    };
    part.claims.push(
        Claim::statement(
            "ch2.fig_2_9.period_one_up_to_0_012",
            2,
            "§2.2.2, Fig. 2.9",
            "In the range 0 < γ < 0.012 rad the system shows a period-one gait",
            Criterion::all(
                "slopes of the sweep in (0, 0.012] whose attractor has period one",
                below.iter().filter(|r| r.period == 1).count(),
                below.len(),
            ),
        )
        .because(Cause::model_choice(choice, model_doc, periods(&below))),
    );
    let p2 = above.iter().filter(|r| r.period == 2).count();
    part.claims.push(
        Claim::statement(
            "ch2.fig_2_9.mainly_period_two_above_0_012",
            2,
            "§2.2.2, Fig. 2.9",
            "Slope angles larger than 0.012 rad mainly represent the period-two gait",
            Criterion::above(
                "fraction of the slopes of the sweep in (0.012, 0.022] whose attractor has \
                 period two (mainly: more than half)",
                p2 as f64 / above.len().max(1) as f64,
                0.5,
            ),
        )
        .because(Cause::model_choice(
            choice,
            model_doc,
            format!(
                "periods of the rigid attractor (slope: period, 0 = none up to 16): {}",
                periods(&above)
            ),
        )),
    );
    // (c) bigger step-downs above 0.012, but small ones may fail
    let max_survived = |v: &[&SlopeResult]| {
        v.iter()
            .flat_map(|r| r.survived.iter().zip(&heights).filter(|(s, _)| **s))
            .map(|(_, h)| *h)
            .fold(0.0_f64, f64::max)
    };
    let (hb, ha) = (max_survived(&below), max_survived(&above));
    part.claims.push(
        Claim::statement(
            "ch2.fig_2_9.bigger_step_downs_above_0_012",
            2,
            "§2.2.2, Fig. 2.9",
            "For slope angles larger than 0.012 rad the robot may handle bigger step-downs",
            Criterion::above(
                "largest step-down height of the grid survived (50 steps without falling) at a \
                 slope in (0.012, 0.022], divided by the largest at a slope in (0, 0.012]",
                ha / hb,
                1.0,
            ),
        )
        .because(Cause::model_choice(
            choice,
            model_doc,
            format!(
                "largest heights survived: {:.1} mm above 0.012, {:.1} mm up to it",
                ha * 1e3,
                hb * 1e3
            ),
        )),
    );
    let gaps = |r: &SlopeResult| {
        r.survived
            .iter()
            .enumerate()
            .any(|(k, s)| !*s && r.survived[k + 1..].iter().any(|t| *t))
    };
    let with_gaps = above.iter().filter(|r| gaps(r)).count();
    part.claims.push(
        Claim::statement(
            "ch2.fig_2_9.small_step_downs_may_fail_above_0_012",
            2,
            "§2.2.2, Fig. 2.9",
            "For slope angles larger than 0.012 rad the robot may not manage small step-downs \
             although it handles bigger ones",
            Criterion::above(
                "fraction of the slopes of the sweep in (0.012, 0.022] at which a step-down of \
                 the height grid fails while a bigger one is survived (may: at some slope)",
                with_gaps as f64 / above.len().max(1) as f64,
                0.0,
            ),
        )
        .because(Cause::model_choice(
            choice,
            model_doc,
            "in the rigid model every failing height lies above every survived one",
        )),
    );
    // (d) Figure 2.11: velocity and impact loss grow with the slope
    let pairs_all = results.len().saturating_sub(1);
    let v_up = results
        .windows(2)
        .filter(|w| w[1].velocity > w[0].velocity)
        .count();
    let l_up = results.windows(2).filter(|w| w[1].loss > w[0].loss).count();
    part.claims.push(
        Claim::statement(
            "ch2.fig_2_11.velocity_grows_with_slope",
            2,
            "§2.2.2, Fig. 2.11",
            "By increasing the slope angle the velocity increases",
            Criterion::all(
                "consecutive pairs of slopes of the sweep in (0, 0.022] whose mean walking \
                 speed over the attractor increases",
                v_up,
                pairs_all,
            ),
        )
        .because(Cause::model_choice(
            choice,
            model_doc,
            "speed = step length / step time averaged over the attractor's period",
        )),
    );
    part.claims.push(
        Claim::statement(
            "ch2.fig_2_11.impact_loss_grows_with_slope",
            2,
            "§2.2.2, Fig. 2.11",
            "By increasing the slope angle more energy is dissipated (per step)",
            Criterion::all(
                "consecutive pairs of slopes of the sweep in (0, 0.022] whose mean kinetic \
                 energy lost at heel strike increases",
                l_up,
                pairs_all,
            ),
        )
        .because(Cause::model_choice(
            choice,
            model_doc,
            "plastic impact loss instead of the Hunt–Crossley dissipation",
        )),
    );
    let rows: Vec<Vec<f64>> = results
        .iter()
        .map(|r| {
            vec![
                r.gamma,
                r.period as f64,
                r.largest.unwrap_or(f64::NAN),
                r.velocity,
                r.loss,
            ]
        })
        .collect();
    let dots: Vec<(f64, f64)> = results
        .iter()
        .flat_map(|r| {
            r.survived
                .iter()
                .zip(&heights)
                .filter(|(s, _)| **s)
                .map(move |(_, h)| (r.gamma, *h))
        })
        .collect();
    let pts = |k: usize| {
        rows.iter()
            .filter(|r| r[k].is_finite())
            .map(|r| (r[0], r[k]))
            .collect::<Vec<_>>()
    };
    let svgs = vec![
        Plot::new(
            "step-down experiment",
            "slope γ (rad)",
            "step-down height (m)",
        )
        .scatter("survived 50 steps", dots.clone())
        .line("largest recoverable (period one)", pts(2))
        .render(),
        Plot::new("velocity", "slope γ (rad)", "v (m/s)")
            .line("rigid contact", pts(3))
            .render(),
        Plot::new("impact loss per step", "slope γ (rad)", "ΔH (J)")
            .line("rigid contact", pts(4))
            .render(),
    ];
    part.figures.push(Figure::new(
        "fig_2_9_step_down",
        Some("2.9"),
        "Step-down experiment of the report's walker under rigid contact: dots mark the \
         step-down heights survived for 50 steps at each slope, the line the largest \
         recoverable drop in the period-one range; velocity and impact loss per step over the \
         slope (the report's Figures 2.9 and 2.11 are for compliant contact).",
        panel(&svgs, 3),
    ));
    part.tables.push(DataTable::new(
        "fig_2_9_step_down",
        &[
            "gamma_rad",
            "period",
            "step_down_m",
            "velocity_m_s",
            "impact_loss_J",
        ],
        rows.clone(),
    ));
    part.tables.push(DataTable::new(
        "fig_2_9_step_down_grid",
        &["gamma_rad", "height_m"],
        dots.iter().map(|&(g, h)| vec![g, h]).collect(),
    ));
    part.snapshots
        .push(Snapshot::new("ch2_fig_2_9_step_down", &rows, 4));
    part.note = format!(
        "The next heel strike lands on ground lowered by the step-down height, from a point of \
         the attractor (period one: the fixed point; period two: one of its two points); \
         heights {:.1}–{:.1} mm in steps of {:.1} mm. Rigid contact; the report's Figures 2.9 \
         and 2.11 are for compliant contact.",
        heights[0] * 1e3,
        heights[heights.len() - 1] * 1e3,
        (heights[1] - heights[0]) * 1e3
    );
    Ok(part)
}

fn model_choices(_ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch2.models_rigid_walker_choices";
    let er = e(id);
    let mut part = ChapterPart::new();
    let g = 0.009;
    let variants: Vec<(&str, CompassParams)> = vec![
        (
            "report: r = 0.05 m, m = 0.1 kg",
            CompassParams::report_d5_1(g).map_err(&er)?,
        ),
        (
            "point feet: r = 0",
            CompassParams::new(3.0, 0.1, 0.7, 0.0, phs_core::STANDARD_GRAVITY, g).map_err(&er)?,
        ),
        (
            "light feet: m = 1e-4 kg",
            CompassParams::new(3.0, 1e-4, 0.7, 0.05, phs_core::STANDARD_GRAVITY, g).map_err(&er)?,
        ),
        (
            "L = 0.7 m measured to the foot bottom (arc centre at 0.65 m)",
            CompassParams::new(3.0, 0.1, 0.65, 0.05, phs_core::STANDARD_GRAVITY, g).map_err(&er)?,
        ),
    ];
    let mut rows = Vec::new();
    let mut snap = Vec::new();
    // Each variant's gait is followed from the report walker's fixed point by continuation in
    // a homotopy parameter s ∈ [0, 1] that blends the parameters (a plain Newton from a rough
    // seed may land on the unstable short-period gait).
    let branch = compass_branch(id, g)?;
    let seed = branch.points.last().expect("branch").z.clone();
    let base = variants[0].1;
    for (k, (name, p)) in variants.iter().enumerate() {
        let lerp = |a: f64, b: f64, s: f64| a + s * (b - a);
        let at = |s: f64| -> glc::Result<StrideMap<CompassWalker>> {
            let q = CompassParams::new(
                base.hip_mass,
                // geometric blend keeps the foot mass positive
                base.foot_mass * (p.foot_mass / base.foot_mass).powf(s),
                lerp(base.leg_length, p.leg_length, s),
                lerp(base.foot_radius, p.foot_radius, s),
                base.gravity,
                g,
            )?;
            Ok(StrideMap::new(
                CompassWalker::new(q),
                StrideOptions::default(),
            ))
        };
        let hb = glc::continue_branch(
            at,
            0.0,
            1.0,
            &seed,
            1,
            &ContinuationOptions {
                step: 0.05,
                ..ContinuationOptions::default()
            },
        )
        .map_err(|err| HarnessError::experiment(id, format!("{name}: {err}")))?;
        let last = hb.points.last().expect("homotopy branch");
        if (last.parameter - 1.0).abs() > 1e-12 {
            return Err(HarnessError::experiment(
                id,
                format!("{name}: homotopy stopped at s = {}", last.parameter),
            ));
        }
        let map = at(1.0).map_err(&er)?;
        let fp = fixed_point(&map, &last.z)
            .map_err(|err| HarnessError::experiment(id, format!("{name}: {err}")))?;
        rows.push(vec![
            k as f64,
            fp.z[0],
            fp.z[1],
            fp.duration,
            fp.spectral_radius(),
        ]);
        snap.push(
            serde_json::json!({"variant": name, "theta": fp.z[0], "thetadot": fp.z[1],
            "period_s": fp.duration, "spectral_radius": fp.spectral_radius()}),
        );
    }
    let spread = rows
        .iter()
        .map(|r| r[4])
        .fold((f64::INFINITY, 0.0_f64), |a, v| (a.0.min(v), a.1.max(v)));
    part.claims.push(
        Claim::check(
            "ch2.models.rigid_walker_choices",
            2,
            "Modelling choices the report leaves open (arc feet, foot mass, where L is measured) \
             change the stride-map spectral radius at γ = 0.009 by more than the printed \
             precision of Table 2.1",
            Criterion::above(
                "range (max − min) of the spectral radius over the four variants (threshold: \
                 two units of the table's last digit, 1e-4)",
                spread.1 - spread.0,
                1e-4,
            ),
        )
        .note(format!(
            "spectral radius {:.4}–{:.4} over the variants (docs/models/walkers.md)",
            spread.0, spread.1
        )),
    );
    part.tables.push(DataTable::new(
        "models_rigid_walker_choices",
        &[
            "variant",
            "theta_rad",
            "thetadot_rad_s",
            "period_s",
            "spectral_radius",
        ],
        rows,
    ));
    part.snapshots
        .push(Snapshot::new("ch2_models_rigid_walker_choices", &snap, 5));
    part.note = "Each variant's gait is followed from the report walker's fixed point by \
                 continuation in a homotopy parameter that blends the parameters."
        .into();
    Ok(part)
}
