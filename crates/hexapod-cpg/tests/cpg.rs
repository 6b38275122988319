//! CPG networks: phase locking from random phases for every gait, analytic amplitude and
//! frequency, smooth on-line command changes, typed errors.

use std::f64::consts::{PI, TAU};

use hexapod_cpg::{Cpg, CpgCommand, CpgParams, Error, Gait, HipMap, LEG_COUNT, OscillatorModel};
use phs_core::ode::{
    Direction, EventFn, Method, OdeSystem, Record, SolverOptions, StopReason, solve,
};

/// Integrator tolerances of the tests: rtol 1e-10 keeps the global error of a 10 s run
/// around 1e-8 rad, far below the asserted tolerances.
fn opts() -> SolverOptions {
    SolverOptions::new(1e-10, 1e-12).unwrap()
}

/// Locking threshold (rad) for the convergence time: 1 mrad, well above the integration
/// error and well below any gait's phase spacing (π/3).
const LOCK_THRESHOLD: f64 = 1e-3;
/// Final locking error (rad) after 20 s: the linearised locking rate is ≥ N w r_min ≈ 1.5 1/s,
/// so the error decays below 1e-8; 1e-6 leaves margin for slow seeds.
const FINAL_LOCK_TOL: f64 = 1e-6;
/// Analytic solutions vs DOPRI5 at rtol 1e-10 over a few seconds.
const ANALYTIC_TOL: f64 = 1e-7;

fn cmd(nu: f64, r: f64, gait: Gait) -> CpgCommand {
    CpgCommand::new(nu, r, gait).unwrap()
}

#[test]
fn every_gait_locks_from_random_phases_in_both_models() {
    for model in [OscillatorModel::Phase, OscillatorModel::Hopf] {
        for gait in Gait::ALL {
            let cpg = Cpg::new(model, CpgParams::default(), cmd(3.0, 0.3, gait)).unwrap();
            for seed in 0..5u64 {
                let x0 = cpg.random_initial_state(seed);
                let t_lock = cpg
                    .convergence_time(&x0, 20.0, LOCK_THRESHOLD, &opts())
                    .unwrap()
                    .unwrap_or_else(|| panic!("{model:?} {gait:?} seed {seed} did not lock"));
                assert!(
                    t_lock < 10.0,
                    "{model:?} {gait:?} seed {seed}: t_lock = {t_lock}"
                );
                let sol = solve(
                    Method::Dopri5,
                    &cpg,
                    0.0,
                    &x0,
                    20.0,
                    &phs_core::ode::NoEvents,
                    &opts().with_record(Record::Nothing),
                )
                .unwrap();
                let e = cpg.locking_error(sol.last_state());
                assert!(
                    e < FINAL_LOCK_TOL,
                    "{model:?} {gait:?} seed {seed}: error {e}"
                );
            }
        }
    }
}

#[test]
fn random_initial_state_is_deterministic_and_seed_dependent() {
    let cpg = Cpg::new(
        OscillatorModel::Phase,
        CpgParams::default(),
        cmd(2.0, 0.3, Gait::Tripod),
    )
    .unwrap();
    assert_eq!(cpg.random_initial_state(3), cpg.random_initial_state(3));
    assert_ne!(cpg.random_initial_state(3), cpg.random_initial_state(4));
}

/// On the locked pattern the coupling vanishes: amplitude and phase follow the uncoupled
/// oscillator exactly.
#[test]
fn phase_network_amplitude_and_frequency_are_analytic() {
    let (nu, big_r, r0) = (2.5, 0.4, 0.1);
    let params = CpgParams::default();
    let cpg = Cpg::new(OscillatorModel::Phase, params, cmd(nu, big_r, Gait::Wave)).unwrap();
    let psi = Gait::Wave.phase_offsets();
    let phases: [f64; LEG_COUNT] = std::array::from_fn(|i| TAU * psi[i]);
    let x0 = cpg.initial_state(&phases, &[r0; LEG_COUNT]).unwrap();
    let times: Vec<f64> = (1..=30).map(|k| 0.1 * f64::from(k)).collect();
    let sol = solve(
        Method::Dopri5,
        &cpg,
        0.0,
        &x0,
        3.0,
        &phs_core::ode::NoEvents,
        &opts().with_record(Record::Times(times.clone())),
    )
    .unwrap();
    let a = params.amplitude_gain;
    for (k, &t) in times.iter().enumerate() {
        // r̈ = a((a/4)(R − r) − ṙ), r(0) = r0, ṙ(0) = 0: critically damped
        let r = big_r + (r0 - big_r) * (1.0 + a * t / 2.0) * (-a * t / 2.0).exp();
        let osc = cpg.oscillators(t, sol.state(k));
        for (i, o) in osc.iter().enumerate() {
            assert!((o.amplitude - r).abs() < ANALYTIC_TOL, "r at t = {t}");
            assert!(
                (o.phase - phases[i] - TAU * nu * t).abs() < ANALYTIC_TOL,
                "θ at t = {t}"
            );
            assert!((o.phase_rate - TAU * nu).abs() < ANALYTIC_TOL);
        }
    }
}

#[test]
fn hopf_network_amplitude_and_frequency_are_analytic() {
    let (nu, big_r, r0) = (1.5, 0.35, 0.05);
    let params = CpgParams::default();
    let cpg = Cpg::new(
        OscillatorModel::Hopf,
        params,
        cmd(nu, big_r, Gait::Tetrapod),
    )
    .unwrap();
    let psi = Gait::Tetrapod.phase_offsets();
    let phases: [f64; LEG_COUNT] = std::array::from_fn(|i| TAU * psi[i]);
    let x0 = cpg.initial_state(&phases, &[r0; LEG_COUNT]).unwrap();
    // period from the rising zero crossings of y_0 = r sin θ_0 (θ_0(0) = 4π/3: first crossing
    // at θ = 2π)
    let ev = EventFn::new(Direction::Rising, |_t: f64, x: &[f64]| x[LEG_COUNT]).non_terminal();
    let times: Vec<f64> = (1..=20).map(|k| 0.1 * f64::from(k)).collect();
    let sol = solve(
        Method::Dopri5,
        &cpg,
        0.0,
        &x0,
        4.0,
        &ev,
        &opts().with_record(Record::Times(times.clone())),
    )
    .unwrap();
    assert_eq!(sol.stop, StopReason::ReachedEnd);
    let alpha = params.amplitude_gain;
    let mu = big_r * big_r;
    for (k, &t) in times.iter().enumerate() {
        // ṙ = α r (1 − r²/μ): r² = μ / (1 + (μ/r0² − 1) e^{−2αt})
        let r = (mu / (1.0 + (mu / (r0 * r0) - 1.0) * (-2.0 * alpha * t).exp())).sqrt();
        for o in cpg.oscillators(t, sol.state(k)) {
            assert!((o.amplitude - r).abs() < ANALYTIC_TOL, "ρ at t = {t}");
            assert!((o.phase_rate - TAU * nu).abs() < ANALYTIC_TOL);
        }
    }
    let crossings: Vec<f64> = sol.events.iter().map(|e| e.t).collect();
    assert_eq!(crossings.len(), 6, "4 s at 1.5 Hz from θ = 4π/3");
    let first = (TAU - TAU * psi[0]) / (TAU * nu);
    assert!((crossings[0] - first).abs() < ANALYTIC_TOL);
    for w in crossings.windows(2) {
        assert!((w[1] - w[0] - 1.0 / nu).abs() < ANALYTIC_TOL, "period");
    }
}

/// Analytic bound of the hip-angle rates during a command schedule (see the HipMap docs):
/// |d q/dt| ≤ |ṙ| + λ_max r |φ̇_w|, |φ̇_w| ≤ (θ̇/2)/d + π |β̇| (1/d + 1/d²), d = min(β, 1 − β).
fn rate_bound(params: &CpgParams, cmds: &[CpgCommand], lift_ratio: f64) -> f64 {
    let r_max = cmds.iter().map(|c| c.amplitude_rad).fold(0.0, f64::max);
    let nu_max = cmds.iter().map(|c| c.frequency_hz).fold(0.0, f64::max);
    let betas: Vec<f64> = cmds.iter().map(|c| c.gait.duty_factor()).collect();
    let d = betas.iter().map(|&b| b.min(1.0 - b)).fold(1.0, f64::min);
    let d_beta = betas
        .iter()
        .fold(0.0, |m: f64, b| m.max((b - betas[0]).abs()))
        + 0.5;
    let beta_rate = d_beta / params.command_time_constant;
    let theta_rate = TAU * nu_max + (LEG_COUNT as f64 - 1.0) * params.coupling_weight * r_max;
    let pw_rate = theta_rate / (2.0 * d) + PI * beta_rate * (1.0 / d + 1.0 / (d * d));
    let a = params.amplitude_gain;
    // critically damped amplitude step ΔR: max |ṙ| = ΔR (a/2)/e
    let r_rate = r_max * a / 2.0 / std::f64::consts::E;
    r_rate + lift_ratio.max(1.0) * r_max * pw_rate
}

#[test]
fn online_changes_of_frequency_amplitude_and_gait_are_smooth() {
    let params = CpgParams::default();
    let map = HipMap::default();
    let c0 = cmd(2.0, 0.3, Gait::Tripod);
    let schedule = [
        (1.5, cmd(4.0, 0.3, Gait::Tripod)),
        (3.0, cmd(4.0, 0.2, Gait::Tripod)),
        (4.5, cmd(4.0, 0.2, Gait::Tetrapod)),
        (6.0, cmd(3.0, 0.25, Gait::Wave)),
    ];
    let cmds: Vec<CpgCommand> = std::iter::once(c0)
        .chain(schedule.iter().map(|s| s.1))
        .collect();
    for model in [OscillatorModel::Phase, OscillatorModel::Hopf] {
        let cpg = Cpg::new(model, params, c0).unwrap();
        let psi = Gait::Tripod.phase_offsets();
        let x0 = cpg
            .initial_state(&std::array::from_fn(|i| TAU * psi[i]), &[0.3; LEG_COUNT])
            .unwrap();
        let bound = rate_bound(&params, &cmds, map.lift_ratio);
        let mut max_rate = [0.0; 2];
        for (pass, dt) in [1e-3, 5e-4].into_iter().enumerate() {
            let n = (8.0 / dt) as usize;
            let times: Vec<f64> = (0..=n).map(|k| dt * k as f64).collect();
            let states = cpg
                .simulate(&x0, 0.0, 8.0, &schedule, &times, &opts())
                .unwrap();
            assert_eq!(states.len(), times.len());
            let mut prev: Option<[f64; 2 * LEG_COUNT]> = None;
            for (k, x) in states.iter().enumerate() {
                let active = schedule
                    .iter()
                    .rev()
                    .find(|s| s.0 < times[k])
                    .map_or(c0, |s| s.1);
                let net = cpg.with_command(active).unwrap();
                let mut dx = vec![0.0; net.dim()];
                net.rhs(times[k], x, &mut dx, &mut ()).unwrap();
                let h = map.targets(&net, x, &dx);
                let q: [f64; 2 * LEG_COUNT] = std::array::from_fn(|j| {
                    if j < LEG_COUNT {
                        h[j].fore_aft
                    } else {
                        h[j - LEG_COUNT].lift
                    }
                });
                for t in &h {
                    assert!(t.fore_aft_rate.abs() <= bound && t.lift_rate.abs() <= bound);
                }
                if let Some(p) = prev {
                    for j in 0..2 * LEG_COUNT {
                        max_rate[pass] = f64::max(max_rate[pass], (q[j] - p[j]).abs() / dt);
                    }
                }
                prev = Some(q);
            }
            assert!(
                max_rate[pass] <= bound,
                "{model:?}: {} > {bound}",
                max_rate[pass]
            );
        }
        // A jump of size J would show as J/dt, doubling when dt halves; a bounded derivative
        // gives the same maximum (up to O(dt) sampling of the peak: 5 %).
        assert!(
            (max_rate[1] - max_rate[0]).abs() <= 0.05 * max_rate[0],
            "{model:?}: {max_rate:?}"
        );
        // and the final state is locked to the wave gait
        let states = cpg
            .simulate(&x0, 0.0, 16.0, &schedule, &[16.0], &opts())
            .unwrap();
        let wave = cpg.with_command(schedule[3].1).unwrap();
        assert!(wave.locking_error(&states[0]) < FINAL_LOCK_TOL);
    }
}

#[test]
fn invalid_parameters_are_typed_errors() {
    assert!(matches!(
        CpgCommand::new(f64::NAN, 0.3, Gait::Tripod),
        Err(Error::NonFinite {
            name: "frequency_hz",
            ..
        })
    ));
    assert!(matches!(
        CpgCommand::new(2.0, 2.0, Gait::Tripod),
        Err(Error::OutOfRange {
            name: "amplitude_rad",
            ..
        })
    ));
    let p = CpgParams {
        coupling_weight: -1.0,
        ..CpgParams::default()
    };
    assert!(matches!(
        Cpg::new(OscillatorModel::Phase, p, cmd(2.0, 0.3, Gait::Tripod)),
        Err(Error::NonPositive {
            name: "coupling_weight",
            ..
        })
    ));
    let hopf = Cpg::new(
        OscillatorModel::Hopf,
        CpgParams::default(),
        cmd(2.0, 0.3, Gait::Tripod),
    )
    .unwrap();
    assert!(matches!(
        hopf.initial_state(&[0.0; LEG_COUNT], &[0.0; LEG_COUNT]),
        Err(Error::NonPositive {
            name: "amplitude",
            ..
        })
    ));
    assert!(matches!(
        hopf.simulate(
            &hopf.random_initial_state(1),
            0.0,
            1.0,
            &[],
            &[0.5, 0.2],
            &opts()
        ),
        Err(Error::NotIncreasing {
            name: "times",
            index: 1
        })
    ));
}

#[test]
fn gait_offsets_and_duty_factors_are_consistent() {
    for gait in Gait::ALL {
        let beta = gait.duty_factor();
        let psi = gait.phase_offsets();
        // fraction of legs in stance, averaged over a cycle, equals β; and at every instant at
        // least 3 legs are in stance (static stability of the presets)
        let n = 600;
        let mut mean = 0.0;
        for k in 0..n {
            let s = k as f64 / n as f64;
            let stance = psi
                .iter()
                .filter(|&&p| (s + p).rem_euclid(1.0) < beta - 1e-12)
                .count();
            assert!(stance >= 3, "{gait:?} at s = {s}: {stance} legs in stance");
            mean += stance as f64 / (n * LEG_COUNT) as f64;
        }
        assert!((mean - beta).abs() < 1e-9, "{gait:?}: {mean} vs {beta}");
    }
}

/// Matsuoka period against the command: the half-centre constants were measured once (period
/// P₁ = 8.9210 τ to ~1e-5); 1e-4 relative covers that and the event location.
const MATSUOKA_PERIOD_RTOL: f64 = 1e-4;
/// First-harmonic amplitude A₁ measured to ~1e-5; the quadrature radius r(t) varies over a
/// cycle with the higher harmonics of the clipped output (measured: 0.87 R to 1.34 R, mean
/// 1.012 R at ν = 2 Hz, R = 0.3 rad), so its mean is compared with R to 5 %.
const MATSUOKA_AMPLITUDE_RTOL: f64 = 0.05;

#[test]
fn matsuoka_tripod_oscillates_at_the_commanded_frequency_and_amplitude() {
    let (nu, big_r) = (2.0, 0.3);
    let cpg = Cpg::new(
        OscillatorModel::Matsuoka,
        CpgParams::default(),
        cmd(nu, big_r, Gait::Tripod),
    )
    .unwrap();
    let psi = Gait::Tripod.phase_offsets();
    let phases: [f64; LEG_COUNT] = std::array::from_fn(|i| TAU * psi[i]);
    let x0 = cpg.initial_state(&phases, &[big_r; LEG_COUNT]).unwrap();
    // settle onto the limit cycle, then time the rising zero crossings of leg 0's output
    let settled = solve(
        Method::Dopri5,
        &cpg,
        0.0,
        &x0,
        5.0,
        &phs_core::ode::NoEvents,
        &opts().with_record(Record::Nothing),
    )
    .unwrap();
    let out0 = |x: &[f64]| x[0].max(0.0) - x[LEG_COUNT].max(0.0);
    let ev = EventFn::new(Direction::Rising, |_t: f64, x: &[f64]| out0(x)).non_terminal();
    let times: Vec<f64> = (1..=400).map(|k| 5.0 + 0.005 * f64::from(k)).collect();
    let sol = solve(
        Method::Dopri5,
        &cpg,
        5.0,
        settled.last_state(),
        7.0,
        &ev,
        &opts().with_record(Record::Times(times.clone())),
    )
    .unwrap();
    let crossings: Vec<f64> = sol.events.iter().map(|e| e.t).collect();
    assert!(crossings.len() >= 3, "{crossings:?}");
    for w in crossings.windows(2) {
        let period = w[1] - w[0];
        assert!(
            (period * nu - 1.0).abs() < MATSUOKA_PERIOD_RTOL,
            "period {period} s for ν = {nu} Hz"
        );
    }
    let mean_r = (0..times.len())
        .map(|k| cpg.oscillators(times[k], sol.state(k))[0].amplitude)
        .sum::<f64>()
        / times.len() as f64;
    assert!(
        (mean_r / big_r - 1.0).abs() < MATSUOKA_AMPLITUDE_RTOL,
        "mean amplitude {mean_r} rad for R = {big_r}"
    );
    // the tripod pattern is an exact solution: still locked
    assert!(cpg.locking_error(sol.last_state()) < FINAL_LOCK_TOL);
}

#[test]
fn matsuoka_tripod_locks_from_random_states() {
    let cpg = Cpg::new(
        OscillatorModel::Matsuoka,
        CpgParams::default(),
        cmd(3.0, 0.3, Gait::Tripod),
    )
    .unwrap();
    for seed in 0..5u64 {
        let x0 = cpg.random_initial_state(seed);
        assert!(
            cpg.locking_error(&x0) > 0.1,
            "seed {seed} starts off the pattern"
        );
        let t_lock = cpg
            .convergence_time(&x0, 20.0, LOCK_THRESHOLD, &opts())
            .unwrap()
            .unwrap_or_else(|| panic!("Matsuoka tripod seed {seed} did not lock"));
        assert!(t_lock < 10.0, "seed {seed}: t_lock = {t_lock}");
    }
}
