//! Fuzz-style property test: every public constructor, validator, simulation entry point and
//! infallible helper of `hexapod-cpg` driven with arbitrary values (NaN, ±∞, subnormals, ±0,
//! 1e±308, ordinary numbers). Nothing may panic, every `Ok` value must be finite, and every
//! simulation must return (the step budgets of the integrators are small here, so a case
//! that would run long ends in a typed `TooManySteps` quickly).
//!
//! Time budget: a few seconds in the test profile on 2 cores (the hexapod cases run at most
//! `MAX_STEPS` integrator steps of a 0.2 s run).

#![allow(clippy::collapsible_if)] // nested `if let` mirror the order in which values become valid

use hexapod_cpg::{
    Base, Body, ContactParams, Coupling, Cpg, CpgCommand, CpgParams, DecouplerParams, Error, Gait,
    Hexapod, HexapodParams, HipMap, JointKind, JointSpring, LEG_COUNT, Ledger, Leg, LegConcept,
    Metrics, Multibody, OscillatorModel, OscillatorOutput, RigidInertia, RunOptions, RunResult,
    ServoParams,
};
use nalgebra::{Isometry3, Matrix3, Unit, Vector3, Vector6};
use phs_core::ode::{Method, NoEvents, OdeSystem, Record, SolverOptions, solve};
use phs_core::testing::{all_finite, deterministic, wild_f64 as wild};
use proptest::prelude::*;

/// Step budget of every integration: enough for the benign short cases, small enough that a
/// case that would take long (huge stiffness, tiny steps) ends in `TooManySteps` fast.
const MAX_STEPS: usize = 300;

/// Deterministic: fixed seed, no persistence files.
fn config(cases: u32) -> ProptestConfig {
    deterministic(cases, 0x4e8a_9c61)
}

/// Mostly an ordinary value in `[lo, hi]`, sometimes a wild one: so that cases with several
/// numbers reach the deeper code (a network, a simulation) often enough.
fn usually(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![3 => lo..hi, 1 => wild()]
}

fn wild6() -> impl Strategy<Value = [f64; LEG_COUNT]> {
    prop::array::uniform6(wild())
}

fn v3() -> impl Strategy<Value = Vector3<f64>> {
    prop_oneof![
        4 => (wild(), wild(), wild()).prop_map(|(x, y, z)| Vector3::new(x, y, z)),
        4 => (0.01..1.0f64, 0.01..1.0f64, 0.01..1.0f64).prop_map(|(x, y, z)| Vector3::new(x, y, z)),
        1 => Just(Vector3::z()),
        1 => Just(Vector3::zeros()),
    ]
}

fn model() -> impl Strategy<Value = OscillatorModel> {
    prop_oneof![
        Just(OscillatorModel::Phase),
        Just(OscillatorModel::Hopf),
        Just(OscillatorModel::Matsuoka)
    ]
}

fn gait() -> impl Strategy<Value = Gait> {
    prop::sample::select(Gait::ALL.to_vec())
}

fn concept() -> impl Strategy<Value = LegConcept> {
    prop::sample::select(LegConcept::ALL.to_vec())
}

fn solver_opts() -> SolverOptions {
    SolverOptions::new(1e-6, 1e-9)
        .unwrap()
        .with_max_steps(MAX_STEPS)
        .unwrap()
}

fn ledger_finite(l: &Ledger) -> bool {
    l.t.is_finite() && l.entries().iter().all(|(_, v)| v.is_finite())
}

fn metrics_finite(m: &Metrics) -> bool {
    all_finite(&[
        m.forward_velocity,
        m.distance,
        m.specific_resistance,
        m.specific_resistance_electrical,
        m.energy_per_stance,
        m.dissipated_per_stance,
        m.recovered_per_stance,
        m.duty_factor,
        m.mean_pitch,
        m.height_rms,
        m.pitch_rms,
        m.cop_lateral_rms,
        m.internal_motion_rms,
    ])
}

fn run_finite(r: &RunResult) -> bool {
    let samples = r.samples.iter().all(|s| {
        all_finite(&[s.t, s.pitch_up, s.roll, s.up_z, s.leg_joint_rate_rms])
            && all_finite(s.position.as_slice())
            && all_finite(s.velocity.as_slice())
            && s.foot_force.iter().all(|f| all_finite(f.as_slice()))
            && s.cop_body.is_none_or(|p| all_finite(p.coords.as_slice()))
    });
    samples
        && ledger_finite(&r.ledger_initial)
        && ledger_finite(&r.ledger_start)
        && ledger_finite(&r.ledger_end)
        && r.metrics.as_ref().is_none_or(metrics_finite)
}

proptest! {
    #![proptest_config(config(400))]

    /// Commands, parameters, networks, states, the convergence time and scheduled
    /// simulations of the CPG; the hip map.
    #[test]
    fn cpg_api_never_panics_and_ok_values_are_finite(
        (nu, r, nu2, r2) in (usually(0.1, 10.0), usually(0.01, 1.5), usually(0.1, 10.0), usually(0.01, 1.5)),
        (w, g, tau) in (usually(0.1, 20.0), usually(1.0, 50.0), usually(0.01, 1.0)),
        (model, gait, gait2) in (model(), gait(), gait()),
        all_to_all in any::<bool>(),
        (phases, amps) in (wild6(), wild6()),
        (t0, t_end, t_switch, threshold) in (usually(-1.0, 0.5), usually(0.5, 2.0), usually(-1.0, 2.0), usually(1e-4, 3.0)),
        (lift, fa0, lift0, beta, beta_rate) in (usually(0.0, 1.0), usually(-0.5, 0.5), usually(-0.5, 0.5), usually(0.0, 1.0), usually(-5.0, 5.0)),
        seed in any::<u64>(),
    ) {
        let cmd = CpgCommand::new(nu, r, gait);
        if let Ok(c) = &cmd {
            prop_assert!(c.frequency_hz.is_finite() && c.amplitude_rad.is_finite());
        }
        let params = CpgParams {
            coupling_weight: w,
            coupling: if all_to_all { Coupling::AllToAll } else { Coupling::Neighbours },
            amplitude_gain: g,
            command_time_constant: tau,
        };
        let _ = params.validate();
        // the hip map (infallible target: finite for finite oscillator outputs and β)
        let map = HipMap { lift_ratio: lift, fore_aft_offset_rad: fa0, lift_offset_rad: lift0 };
        if map.validate().is_ok() {
            let o = OscillatorOutput {
                phase: phases[0],
                phase_rate: phases[1],
                amplitude: amps[0],
                amplitude_rate: amps[1],
            };
            let h = map.target(&o, beta, beta_rate);
            let moderate = [phases[0], phases[1], amps[0], amps[1], beta, beta_rate, lift, fa0, lift0]
                .iter()
                .all(|v| v.abs() < 1e100);
            if moderate {
                prop_assert!(
                    all_finite(&[h.fore_aft, h.lift, h.fore_aft_rate, h.lift_rate]),
                    "hip target {h:?}"
                );
            }
        }
        let Ok(cmd) = cmd else { return Ok(()) };
        let Ok(cpg) = Cpg::new(model, params, cmd) else { return Ok(()) };
        prop_assert_eq!(cpg.dim(), cpg.random_initial_state(seed).len());
        prop_assert!(all_finite(&cpg.random_initial_state(seed)));
        let x0 = match cpg.initial_state(&phases, &amps) {
            Ok(x) => {
                prop_assert!(all_finite(&x));
                x
            }
            Err(_) => cpg.random_initial_state(seed),
        };
        // infallible diagnostics never panic
        let _ = cpg.oscillators(0.0, &x0);
        let _ = cpg.locking_errors(&x0);
        let _ = cpg.locking_residual(&x0);
        let _ = cpg.filtered_command(&x0);
        if let Ok(t) = cpg.convergence_time(&x0, t_end, threshold, &solver_opts()) {
            prop_assert!(t.is_none_or(f64::is_finite));
        }
        let cmd2 = CpgCommand::new(nu2, r2, gait2).unwrap_or(cmd);
        let mut times = [t0, t_switch, t_end];
        times.sort_by(f64::total_cmp);
        let schedule = [(t_switch, cmd2)];
        if let Ok(states) = cpg.simulate(&x0, t0, t_end, &schedule, &times, &solver_opts()) {
            prop_assert!(states.len() <= times.len());
            for x in &states {
                prop_assert!(all_finite(x), "simulated state {x:?}");
            }
        }
        if let Ok(net) = cpg.with_command(cmd2) {
            let mut dx = vec![0.0; net.dim()];
            net.rhs(0.0, &x0, &mut dx, &mut ()).unwrap();
            let _ = map.targets(&net, &x0, &dx);
        }
    }

    /// Rigid inertias, joint springs, multibody trees and their passive dynamics.
    #[test]
    fn multibody_api_never_panics_and_ok_values_are_finite(
        (mass, com, diag, off) in (usually(0.01, 10.0), v3(), v3(), v3()),
        (size, length, radius) in (v3(), usually(0.01, 1.0), usually(1e-3, 0.1)),
        (k, c, rest) in (usually(0.0, 100.0), usually(0.0, 1.0), usually(-1.0, 1.0)),
        (axis, at, gravity) in (v3(), v3(), v3()),
        prismatic in any::<bool>(),
        (q, qd) in (wild(), wild()),
    ) {
        let inertia = Matrix3::new(
            diag.x, off.x, off.y,
            off.x, diag.y, off.z,
            off.y, off.z, diag.z,
        );
        let finite_inertia = |r: &RigidInertia| {
            r.mass.is_finite()
                && all_finite(r.com.as_slice())
                && all_finite(r.inertia_com.as_slice())
                && all_finite(r.spatial().as_slice())
        };
        let r1 = RigidInertia::new(mass, com, inertia);
        if let Ok(r) = &r1 {
            prop_assert!(finite_inertia(r));
            prop_assert!(r.validate().is_ok());
        }
        if let Ok(r) = RigidInertia::cuboid(mass, size, com) {
            prop_assert!(finite_inertia(&r));
        }
        if let Ok(r) = RigidInertia::rod_down(mass, length, radius) {
            prop_assert!(finite_inertia(&r));
        }
        let spring = JointSpring::new(k, c, rest);
        if let Ok(s) = &spring {
            prop_assert!(all_finite(&[s.stiffness, s.damping, s.rest]));
        }
        // a struct literal bypassing the constructors is checked by Multibody::new
        let raw_inertia = RigidInertia { mass, com, inertia_com: inertia };
        let raw_spring = JointSpring { stiffness: k, damping: c, rest };
        let link = RigidInertia::rod_down(0.3, 0.2, 0.01).unwrap();
        let body = |parent, inertia, spring| Body {
            parent,
            kind: if prismatic { JointKind::Prismatic } else { JointKind::Revolute },
            axis: Unit::new_normalize(axis),
            placement: Isometry3::translation(at.x, at.y, at.z),
            inertia,
            spring,
        };
        for base in [Base::Fixed, Base::Floating(link)] {
            let mb = Multibody::new(
                base.clone(),
                vec![body(0, link, JointSpring::default()), body(1, raw_inertia, raw_spring)],
                gravity,
            );
            let Ok(mb) = mb else { continue };
            prop_assert!(RigidInertia::validate(&raw_inertia).is_ok());
            prop_assert!(raw_spring.validate().is_ok());
            let mut x0 = mb.position(&Isometry3::identity(), &[q, -q]);
            x0.extend(std::iter::repeat_n(qd, mb.nv()));
            // infallible evaluations never panic
            let (nq, nv) = (mb.nq(), mb.nv());
            let kin = mb.kinematics(&x0[..nq], &x0[nq..]);
            let _ = (mb.kinetic_energy(&kin), mb.potential_energy(&kin), mb.momentum(&kin));
            let mut acc = vec![0.0; nv];
            let f_ext = vec![Vector6::zeros(); mb.joint_count() + 1];
            let tau = vec![q; mb.joint_count()];
            let mut ws = mb.workspace();
            mb.forward_dynamics_with(&mut ws, &kin, &x0[..nq], &x0[nq..], &tau, &f_ext, &mut acc);
            let opts = solver_opts().with_record(Record::Nothing);
            if let Ok(sol) = solve(Method::Dopri5, &mb, 0.0, &x0, 0.1, &NoEvents, &opts) {
                prop_assert!(all_finite(sol.last_state()));
            }
        }
        let _ = r1;
    }
}

/// The fields of the hexapod's parameters and run options that a case may set to a wild
/// value (one or two per case).
const HEXAPOD_FIELDS: usize = 32;

fn set_field(p: &mut HexapodParams, o: &mut RunOptions, field: usize, v: f64) {
    let (d, s, c): (&mut DecouplerParams, &mut ServoParams, &mut ContactParams) =
        (&mut p.decoupler, &mut p.servo, &mut p.contact);
    match field {
        0 => p.body_mass = v,
        1 => p.body_size.x = v,
        2 => p.body_size.z = v,
        3 => p.hip_x[0] = v,
        4 => p.hip_y = v,
        5 => p.leg_stiffness = v,
        6 => p.leg_damping = v,
        7 => d.stiffness = v,
        8 => d.rotational_stiffness = v,
        9 => d.damping = v,
        10 => d.rotational_damping = v,
        11 => s.kp = v,
        12 => s.kd = v,
        13 => s.torque_limit = v,
        14 => s.motor_constant = v,
        15 => s.armature = v,
        16 => c.stiffness = v,
        17 => c.damping = v,
        18 => c.friction = v,
        19 => c.slip_velocity = v,
        20 => p.gravity = v,
        21 => o.duration = v,
        22 => o.settle = v,
        23 => o.sample_dt = v,
        24 => o.rtol = v,
        25 => o.atol = v,
        26 => o.fall_height = v,
        27 => o.max_tilt = v,
        28 => o.smooth_height_rms = v,
        29 => o.smooth_pitch_rms = v,
        30 => {
            o.max_steps = if v.is_finite() {
                (v.abs() * 10.0).min(400.0) as usize
            } else {
                0
            }
        }
        _ => p.hip_x[2] = v,
    }
}

proptest! {
    #![proptest_config(config(48))]

    /// Hexapod parameters and run options with one or two wild fields: construction, the
    /// initial state, the ledger, the feet, the hip targets and a short run with a small step
    /// budget.
    #[test]
    fn hexapod_api_never_panics_and_ok_values_are_finite(
        concept in concept(),
        model in model(),
        (f1, v1, f2, v2) in (0..HEXAPOD_FIELDS, wild(), 0..HEXAPOD_FIELDS, wild()),
        two in any::<bool>(),
        clearance in wild(),
    ) {
        let mut p = HexapodParams::new(concept);
        let mut o = RunOptions {
            duration: 0.05,
            settle: 0.025,
            sample_dt: 0.005,
            max_steps: MAX_STEPS,
            ..RunOptions::default()
        };
        set_field(&mut p, &mut o, f1, v1);
        if two {
            set_field(&mut p, &mut o, f2, v2);
        }
        let cmd = CpgCommand::new(5.0, 0.35, Gait::Tripod).unwrap();
        let hex = Hexapod::new(p, model, CpgParams::default(), cmd, HipMap::hexapod_default());
        let Ok(hex) = hex else { return Ok(()) };
        prop_assert!(hex.mass().is_finite() && hex.mass() > 0.0);
        if let Ok(x) = hex.initial_state(clearance) {
            prop_assert!(all_finite(&x));
            prop_assert_eq!(x.len(), hex.dim());
            let _ = (hex.feet(&x), hex.ledger(0.0, &x), hex.hip_targets(0.0, &x));
        }
        match hex.run(&o) {
            Ok(r) => prop_assert!(run_finite(&r), "run result with a non-finite value"),
            Err(
                Error::NonFinite { .. }
                | Error::NonPositive { .. }
                | Error::OutOfRange { .. }
                | Error::Phs(_),
            ) => {}
            Err(e) => prop_assert!(false, "unexpected error {e}"),
        }
    }
}

/// The legs and gaits: indices and presets are consistent (no numbers to fuzz, but part of
/// the audited surface).
#[test]
fn legs_and_gaits_are_total() {
    for leg in Leg::ALL {
        assert!(leg.index() < LEG_COUNT);
    }
    for gait in Gait::ALL {
        let b = gait.duty_factor();
        assert!(b > 0.0 && b < 1.0);
        assert!(gait.phase_offsets().iter().all(|p| (0.0..1.0).contains(p)));
    }
    for c in [Coupling::AllToAll, Coupling::Neighbours] {
        let m = c.matrix();
        for i in 0..LEG_COUNT {
            assert_eq!(m[i][i], 0.0);
        }
    }
}
