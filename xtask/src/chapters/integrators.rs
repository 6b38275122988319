//! phs-core's integrator experiments (report §3.2, power balance (3.6)/(3.9)):
//!
//! * `ch3.discrete_gradient_energy`: the discrete-gradient method keeps the energy of a
//!   lossless nonlinear pendulum at round-off, while explicit Runge–Kutta methods (RK4,
//!   DOPRI5) at the same fixed step drift by orders of magnitude more;
//! * `ch3.energy_ledger`: the energy ledger (stored, supplied per port, dissipated) of a
//!   driven damped Duffing oscillator closes, to the solver tolerance with Radau5 and to
//!   round-off with the discrete gradient; the sign conventions of the dissipative port (3.4),
//!   (3.5) against (3.3), (3.6) are an erratum.

use nalgebra::{DMatrix, DVector};
use phs_core::ode::{
    DiscreteGradient, DiscreteGradientOptions, Method, NoEvents, Record, SolverOptions, solve,
};
use phs_core::{
    Dissipation, DrivenPhs, EnergyLedger, LedgerMethod, PortHamiltonian, SkewSymmetric,
    simulate_ledger,
};

use super::Experiment;
use crate::harness::plot::{Plot, panel};
use crate::harness::{
    ChapterPart, Claim, Criterion, Ctx, DataTable, Figure, HarnessError, Result, Snapshot,
};

/// The experiments of this module.
pub fn experiments() -> Vec<Experiment> {
    vec![
        Experiment {
            id: "ch3.discrete_gradient_energy",
            chapter: 3,
            title: "Discrete-gradient integration conserves the pendulum's energy to round-off; RK drifts",
            run: discrete_gradient_energy,
        },
        Experiment {
            id: "ch3.energy_ledger",
            chapter: 3,
            title: "Energy ledger of a driven damped oscillator closes (power balance 3.6/3.9)",
            run: energy_ledger,
        },
    ]
}

/// Round-off bound per discrete-gradient step, in units of ε·H0: the discrete chain rule and
/// the Newton solve leave a few ulps of H per step (4 ulps; accumulated linearly over N steps).
const DG_ULPS_PER_STEP: f64 = 4.0;
/// "Orders larger": an explicit method's drift must exceed the discrete-gradient bound by at
/// least this factor (three orders of magnitude).
const ORDERS_LARGER: f64 = 1e3;
/// Floor for log10 plots of quantities that are exactly zero (J).
const LOG_FLOOR: f64 = 1e-17;

fn canonical_j() -> SkewSymmetric {
    SkewSymmetric::new_unchecked(DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, 0.0]))
}

/// Pendulum x = (θ, p) (rad, kg m²/s): H = p²/(2 m l²) + m g l (1 − cos θ), m = 1 kg, l = 1 m,
/// g = 9.81 m/s², lossless and unforced.
struct Pendulum;
impl PortHamiltonian for Pendulum {
    fn state_dim(&self) -> usize {
        2
    }
    fn input_dim(&self) -> usize {
        0
    }
    fn hamiltonian(&self, x: &DVector<f64>) -> f64 {
        0.5 * x[1] * x[1] + 9.81 * (1.0 - x[0].cos())
    }
    fn gradient(&self, x: &DVector<f64>) -> DVector<f64> {
        DVector::from_vec(vec![9.81 * x[0].sin(), x[1]])
    }
    fn structure(&self, _x: &DVector<f64>) -> SkewSymmetric {
        canonical_j()
    }
    fn dissipation(&self, _x: &DVector<f64>) -> Dissipation {
        Dissipation::zeros(2)
    }
    fn input_map(&self, _x: &DVector<f64>) -> DMatrix<f64> {
        DMatrix::zeros(2, 0)
    }
}

fn discrete_gradient_energy(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch3.discrete_gradient_energy";
    let err = |e: phs_core::Error| HarnessError::experiment(id, e);
    let h = 0.1;
    let steps: usize = ctx.pick(1000, 10_000);
    let t_end = h * steps as f64;
    let x0 = DVector::from_vec(vec![2.0, 0.0]); // 115° swing: strongly nonlinear
    let h0 = Pendulum.hamiltonian(&x0);
    let u = DVector::zeros(0);

    // Discrete gradient, step by step.
    let opts = DiscreteGradientOptions::new(h).map_err(err)?;
    let mut dg = DiscreteGradient::new(Pendulum, 0.0, &x0, opts).map_err(err)?;
    let mut e_dg = Vec::with_capacity(steps);
    for _ in 0..steps {
        dg.step(&u).map_err(err)?;
        e_dg.push((Pendulum.hamiltonian(dg.x()) - h0).abs());
    }
    let ode = DrivenPhs::new(Pendulum, |_t: f64| DVector::zeros(0));
    let energy_error =
        |x: &[f64]| (Pendulum.hamiltonian(&DVector::from_column_slice(x)) - h0).abs();
    // Classical RK4 at the step h (phs-core's fixed-step method), every step recorded.
    let rk_opts = SolverOptions::default()
        .with_fixed_step(h)
        .and_then(|o| o.with_max_steps(steps + 1))
        .map_err(err)?;
    let rk = solve(
        Method::Rk4,
        &ode,
        0.0,
        x0.as_slice(),
        t_end,
        &NoEvents,
        &rk_opts,
    )
    .map_err(err)?;
    let e_rk: Vec<f64> = rk.iter().skip(1).map(|(_, x)| energy_error(x)).collect();
    // DOPRI5 at the same fixed step (loose tolerance, h_initial = h_max = h).
    let dopts = SolverOptions::new(1.0, 1.0)
        .and_then(|o| o.with_h_initial(h))
        .and_then(|o| o.with_h_max(h))
        .and_then(|o| o.with_max_steps(10 * steps))
        .map_err(err)?;
    let dp = solve(
        Method::Dopri5,
        &ode,
        0.0,
        x0.as_slice(),
        t_end,
        &NoEvents,
        &dopts,
    )
    .map_err(err)?;
    let e_dp: Vec<(f64, f64)> = dp
        .iter()
        .skip(1)
        .map(|(t, x)| (t, energy_error(x)))
        .collect();
    let rejected = dp.stats.rejected;

    let max_dg = e_dg.iter().fold(0.0_f64, |a, &b| a.max(b));
    let drift_rk = e_rk.iter().fold(0.0_f64, |a, &b| a.max(b));
    let drift_dp = e_dp.iter().fold(0.0_f64, |a, &(_, b)| a.max(b));
    let bound = DG_ULPS_PER_STEP * f64::EPSILON * h0 * steps as f64;

    let mut part = ChapterPart::new();
    part.note = format!(
        "Pendulum H = p²/2 + g(1 − cos θ) (m = l = 1), θ0 = 2 rad, H0 = {h0:.4} J, fixed step \
         h = {h} s, N = {steps} steps. Discrete-gradient bound: {DG_ULPS_PER_STEP} ulps of H0 per \
         step accumulated linearly ({DG_ULPS_PER_STEP}·ε·H0·N). Explicit Runge–Kutta methods are \
         not energy-conserving (local energy error O(h^(p+1)) per step)."
    );
    part.claims.push(Claim::check_bound(
        "ch3.discrete_gradient_energy.dg_residual",
        3,
        "The discrete-gradient method conserves the energy of a lossless nonlinear pendulum to \
         round-off: max_k |H(x_k) − H(x_0)| over N fixed steps",
        max_dg,
        bound,
        "J",
    ));
    for (name, label, drift, extra) in [
        ("rk4_drift", "classical RK4", drift_rk, String::new()),
        (
            "dopri5_drift",
            "DOPRI5 (fixed step)",
            drift_dp,
            format!("; {rejected} rejected steps"),
        ),
    ] {
        part.claims.push(
            Claim::check(
                format!("ch3.discrete_gradient_energy.{name}"),
                3,
                format!(
                    "An explicit method ({label}) at the same step drifts by orders of magnitude \
                     more than the discrete gradient"
                ),
                Criterion::at_least(
                    "max |H − H0| / the discrete-gradient bound",
                    drift / bound,
                    ORDERS_LARGER,
                ),
            )
            .note(format!("max |H − H0| = {drift:.2e} J{extra}")),
        );
    }
    // Figure and data, subsampled to ≤ 1000 points.
    let stride = (steps / 1000).max(1);
    let log = |v: f64| v.max(LOG_FLOOR).log10();
    let mut rows = Vec::new();
    let (mut p_dg, mut p_rk) = (Vec::new(), Vec::new());
    for k in (0..steps).step_by(stride) {
        let t = h * (k + 1) as f64;
        p_dg.push((t, log(e_dg[k])));
        p_rk.push((t, log(e_rk[k])));
        let dp_k = e_dp[k.min(e_dp.len() - 1)].1;
        rows.push(vec![t, e_dg[k], e_rk[k], dp_k]);
    }
    let p_dp: Vec<(f64, f64)> = e_dp
        .iter()
        .step_by(stride)
        .map(|&(t, e)| (t, log(e)))
        .collect();
    let svg = Plot::new(
        "Energy error of a lossless pendulum, fixed step h = 0.1 s",
        "t (s)",
        "log10 |H(t) − H0| (J)",
    )
    .line("discrete gradient", p_dg)
    .line("RK4", p_rk)
    .dashed("DOPRI5", p_dp)
    .hline(bound.log10(), "round-off bound")
    .y_range(-18.0, 4.0)
    .render();
    part.figures.push(Figure::new(
        "discrete_gradient_energy",
        None,
        "Energy error |H(t) − H0| (log10) of a pendulum swinging at θ0 = 2 rad, integrated with a \
         fixed step of 0.1 s: the discrete gradient (Gonzalez 1996) stays at round-off, RK4 and \
         DOPRI5 drift. Not a figure of the report: it checks the integrator behind the power \
         balance (3.6)/(3.9).",
        svg,
    ));
    part.tables.push(DataTable::new(
        "discrete_gradient_energy",
        &[
            "t_s",
            "dg_abs_energy_error_J",
            "rk4_abs_energy_error_J",
            "dopri5_abs_energy_error_J",
        ],
        rows,
    ));
    part.snapshots.push(Snapshot::new(
        "ch3_discrete_gradient_energy",
        &serde_json::json!({
            "steps": steps,
            "h": h,
            "dg_below_bound": max_dg <= bound,
            "rk4_drift": drift_rk,
            "dopri5_drift": drift_dp,
            "dopri5_rejected": rejected,
        }),
        4,
    ));
    Ok(part)
}

/// Damped Duffing oscillator x = (q, p) (m, kg m/s), m = 1 kg: H = p²/2 + k q²/2 + k3 q⁴/4
/// with k = 1 N/m, k3 = 4 N/m³, damping c = 0.2 N s/m on p, a force port on p (y = velocity).
struct Duffing;
const DUFFING_C: f64 = 0.2;
impl PortHamiltonian for Duffing {
    fn state_dim(&self) -> usize {
        2
    }
    fn input_dim(&self) -> usize {
        1
    }
    fn hamiltonian(&self, x: &DVector<f64>) -> f64 {
        0.5 * x[1] * x[1] + 0.5 * x[0] * x[0] + x[0].powi(4)
    }
    fn gradient(&self, x: &DVector<f64>) -> DVector<f64> {
        DVector::from_vec(vec![x[0] + 4.0 * x[0].powi(3), x[1]])
    }
    fn structure(&self, _x: &DVector<f64>) -> SkewSymmetric {
        canonical_j()
    }
    fn dissipation(&self, _x: &DVector<f64>) -> Dissipation {
        Dissipation::new_unchecked(DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 0.0, DUFFING_C]))
    }
    fn input_map(&self, _x: &DVector<f64>) -> DMatrix<f64> {
        DMatrix::from_row_slice(2, 1, &[0.0, 1.0])
    }
}

/// rtol of the adaptive ledger run.
const LEDGER_RTOL: f64 = 1e-10;
/// Ledger residual bound of the adaptive run: 100 × rtol × the energy scale (global error of
/// the error-controlled quadrature states).
const LEDGER_GLOBAL_FACTOR: f64 = 100.0;

fn energy_ledger(ctx: &Ctx) -> Result<ChapterPart> {
    let id = "ch3.energy_ledger";
    let err = |e: phs_core::Error| HarnessError::experiment(id, e);
    let t_end: f64 = ctx.pick(20.0, 60.0);
    let input = |t: f64| DVector::from_vec(vec![0.8 * (1.3 * t).sin()]);
    let x0 = DVector::from_vec(vec![0.3, 0.0]);
    let times: Vec<f64> = (0..=400).map(|i| t_end * f64::from(i) / 400.0).collect();
    let adaptive = LedgerMethod::Adaptive {
        method: Method::Radau5,
        options: SolverOptions::new(LEDGER_RTOL, LEDGER_RTOL)
            .map_err(err)?
            .with_record(Record::Times(times)),
    };
    let rad = simulate_ledger(&Duffing, input, 0.0, &x0, t_end, &adaptive).map_err(err)?;
    let h = 0.01;
    let dg = simulate_ledger(
        &Duffing,
        input,
        0.0,
        &x0,
        t_end,
        &LedgerMethod::DiscreteGradient { h },
    )
    .map_err(err)?;
    let scale = |l: &EnergyLedger| {
        l.rows.iter().fold(l.initial.abs(), |a, r| {
            a.max(r.stored.abs())
                .max(r.supplied.abs())
                .max(r.dissipated.abs())
        })
    };
    let (s_rad, s_dg) = (scale(&rad), scale(&dg));
    let bound_rad = LEDGER_GLOBAL_FACTOR * LEDGER_RTOL * s_rad;
    let n_dg = dg.rows.len() - 1;
    let bound_dg = DG_ULPS_PER_STEP * f64::EPSILON * s_dg * n_dg as f64;
    let last = rad.last();

    let mut part = ChapterPart::new();
    part.note = format!(
        "Duffing oscillator H = p²/2 + q²/2 + q⁴ with damping c = {DUFFING_C} N·s/m on p, driven \
         by u = 0.8 sin(1.3 t) N over t ∈ [0, {t_end}] s from q = 0.3 m at rest. At t_end: \
         supplied {:.6} J, dissipated {:.6} J.",
        last.supplied, last.dissipated
    );
    part.claims.push(
        Claim::check_bound(
            "ch3.energy_ledger.radau5_residual",
            3,
            "Energy ledger of a driven damped Duffing oscillator closes to the solver tolerance \
             (Radau5, energy integrals as quadrature states): max |H − H0 − supplied + dissipated|",
            rad.max_abs_residual(),
            bound_rad,
            "J",
        )
        .note(format!(
            "rtol = atol = {LEDGER_RTOL:e}; bound = {LEDGER_GLOBAL_FACTOR} × rtol × the energy \
             scale {s_rad:.3} J"
        )),
    );
    part.claims.push(
        Claim::check_bound(
            "ch3.energy_ledger.dg_residual",
            3,
            "The same ledger with the discrete-gradient method closes to round-off (exact discrete \
             supply h ȳᵀū and dissipation h ∇̄ᵀR∇̄ per step)",
            dg.max_abs_residual(),
            bound_dg,
            "J",
        )
        .note(format!(
            "h = {h} s, {n_dg} steps; bound = {DG_ULPS_PER_STEP} ulps of the energy scale \
             {s_dg:.3} J per step, accumulated linearly"
        )),
    );
    // The printed (3.4)–(3.6) together: dH/dt = +e_RᵀRe_R + … (dissipation would add energy).
    let printed_residual = last.residual - 2.0 * last.dissipated;
    part.claims.push(
        Claim::erratum(
            3,
            "dissipation_sign_3_4_3_5",
            "(3.3)–(3.6)",
            "(3.3) dH/dt = ⟨e_S|f_S⟩, (3.4) ⟨e_R|f_R⟩ ≤ 0, (3.5) f_R = −R e_R and (3.6) dH/dt = \
             −⟨e_R|f_R⟩ − ⟨e_I|f_I⟩ − ⟨e_C|f_C⟩: together dH/dt = +e_RᵀR e_R − ⟨e_I|f_I⟩ − \
             ⟨e_C|f_C⟩, dissipation would add energy",
            "with every port counted out of the Dirac structure, as (3.3), (3.6), §3.3.2 and \
             (3.22) count it: ⟨e_R|f_R⟩ ≥ 0 and f_R = R e_R, so dH/dt = −e_RᵀR e_R − \
             ⟨e_I|f_I⟩ − ⟨e_C|f_C⟩ = −∇HᵀR∇H + yᵀu, as (3.9)",
            "docs/errata.md#dissipation-sign",
        )
        .note(format!(
            "(3.6) follows correctly from (3.2) and (3.3) and is right in that orientation; \
             (3.4) and (3.5) count the dissipative port's power into the structure instead. On \
             this ledger at t = {t_end} s the derived balance leaves a residual of {:.2e} J, the \
             printed signs would leave {printed_residual:.4} J (twice the dissipated energy).",
            last.residual
        )),
    );

    // Figure: the ledger terms and the residuals.
    let terms = |f: fn(&phs_core::LedgerRow) -> f64| -> Vec<(f64, f64)> {
        rad.rows.iter().map(|r| (r.t, f(r))).collect()
    };
    let h0 = rad.initial;
    let balance: Vec<(f64, f64)> = rad
        .rows
        .iter()
        .map(|r| (r.t, h0 + r.supplied - r.dissipated))
        .collect();
    let ledger_plot = Plot::new(
        "Energy ledger, driven damped Duffing oscillator (Radau5)",
        "t (s)",
        "energy (J)",
    )
    .line("stored H", terms(|r| r.stored))
    .line("supplied ∫yu dt", terms(|r| r.supplied))
    .line("dissipated ∫∇ᵀR∇ dt", terms(|r| r.dissipated))
    .dashed("H0 + supplied − diss.", balance)
    .y_range(-0.1 * s_rad, 1.4 * s_rad) // headroom for the legend
    .render();
    let log = |v: f64| v.abs().max(LOG_FLOOR).log10();
    let stride = (dg.rows.len() / 400).max(1);
    let residual_plot = Plot::new("Ledger residual", "t (s)", "log10 |residual| (J)")
        .line(
            "Radau5",
            rad.rows.iter().map(|r| (r.t, log(r.residual))).collect(),
        )
        .line(
            "discrete gradient",
            dg.rows
                .iter()
                .step_by(stride)
                .map(|r| (r.t, log(r.residual)))
                .collect(),
        )
        .hline(bound_rad.log10(), "Radau5 bound")
        .y_range(-18.0, -4.0)
        .render();
    part.figures.push(Figure::new(
        "energy_ledger",
        None,
        "Left: stored energy, energy supplied through the force port and energy dissipated in the \
         damper of a Duffing oscillator driven by u = 0.8 sin(1.3 t) N; the dashed balance \
         H0 + supplied − dissipated lies on H. Right: the ledger residual, at the solver \
         tolerance for Radau5 (rtol = 1e-10) and at round-off for the discrete gradient \
         (h = 0.01 s).",
        panel(&[ledger_plot, residual_plot], 2),
    ));
    part.tables.push(DataTable::new(
        "energy_ledger",
        &[
            "t_s",
            "q_m",
            "p_kgm_s",
            "stored_J",
            "supplied_J",
            "dissipated_J",
            "residual_J",
        ],
        rad.rows
            .iter()
            .map(|r| {
                vec![
                    r.t,
                    r.x[0],
                    r.x[1],
                    r.stored,
                    r.supplied,
                    r.dissipated,
                    r.residual,
                ]
            })
            .collect(),
    ));
    part.snapshots.push(Snapshot::new(
        "ch3_energy_ledger",
        &serde_json::json!({
            "t_end": t_end,
            "stored_end": last.stored,
            "supplied_end": last.supplied,
            "dissipated_end": last.dissipated,
            "dg_dissipated_end": dg.last().dissipated,
            "radau5_below_bound": rad.max_abs_residual() <= bound_rad,
            "dg_below_bound": dg.max_abs_residual() <= bound_dg,
        }),
        4,
    ));
    Ok(part)
}
