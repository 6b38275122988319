//! Fuzz-style property test: every public constructor, control law, simulation and tuning
//! function of `vsa-control` driven with arbitrary values (NaN, ±∞, subnormals, ±0, 1e±308,
//! ordinary numbers), struct literals that bypass the constructors (the parameter structs have
//! public fields), and degenerate matrices (empty, rank-deficient). Nothing may panic, every `Ok`
//! value must be finite, and every loop must end (bounded Newton, bounded sample counts, the
//! integrator's step budget).
//!
//! Time budget: closed-loop runs of at most 0.2 s simulated time and tuning grids of at most a
//! few hundred points, a few seconds for the whole suite in the test profile on 2 cores.

#![allow(clippy::collapsible_if)] // nested `if let` mirror the order in which values become valid

use nalgebra::{DMatrix, DVector};
use phs_core::testing::{all_finite as finite, deterministic, wild_magnitude as wild};
use proptest::prelude::*;
use vsa_control::{
    ClosedLoop, ControlPoint, Controller, ControllerKind, DcMotor, Demand, Disturbance,
    DisturbanceExperiment, EnergyWeight, Error, ForceLaw, KernelSplit, LinearJoint, LinkReference,
    PdGains, Regeneration, SimOptions, SineReference, StiffnessDefinition, StiffnessLaw,
    StiffnessMechanism, StiffnessSchedule, Stroke, TwoMassJoint, TwoMassParams, actuator_abs_work,
    efficient_rate, motion_energy, nominal_rate, stiffness_part, track_link, weighted_pinv,
};
use vsa_designs::{
    Antagonistic, Awas, AwasParams, Configuration, QuadraticSpringParams, VsaUt, VsaUtParams, Vsj,
};

/// Deterministic: fixed seed, no persistence files.
fn config(cases: u32) -> ProptestConfig {
    deterministic(cases, 0xc0_47_01)
}

fn vsaut(k: f64, l: f64) -> Option<VsaUt> {
    VsaUt::new(VsaUtParams {
        spring_constant: k,
        lever_length: l,
    })
    .ok()
}

proptest! {
    #![proptest_config(config(1500))]

    #[test]
    fn constructors_and_plain_laws(a in wild(), b in wild(), c in wild(), d in wild()) {
        if let Ok(l) = ForceLaw::new(a) { prop_assert!(l.gain() > 0.0 && l.gain().is_finite()); }
        if let Ok(l) = StiffnessLaw::new(a, b) { prop_assert!(finite(&[l.target(), l.gain()])); }
        if let Ok(w) = EnergyWeight::new(a, b) {
            // documented outcome: α ≥ α₀ > 0, never NaN (NaN energy counts as 0)
            let alpha = w.alpha(c);
            prop_assert!(alpha >= w.floor() && !alpha.is_nan());
        }
        if let Ok(j) = LinearJoint::new(a) { prop_assert!(j.mass() > 0.0 && j.mass().is_finite()); }
        if let Ok(g) = PdGains::new(a, b) { prop_assert!(finite(&[g.kp(), g.kv()])); }
        if let Ok(r) = SineReference::new(a, b) {
            // documented outcome: finite whenever the phase 2πf t is finite
            if (std::f64::consts::TAU * b * c).is_finite() { let (x, v) = r.at(c); prop_assert!(finite(&[x, v])); }
        }
        if let Ok(dist) = Disturbance::new(a, b, c) {
            prop_assert!(finite(&[dist.force(), dist.t_on(), dist.t_off()]) && dist.t_on() < dist.t_off());
        }
        if let Ok(s) = Stroke::new(&[a, b], &[c, d]) { let _ = s.check(&[a, d]); }
        let _ = Stroke::unbounded(2).check(&[a, b]);
        if let Ok(p) = TwoMassParams::new(a, b, c, d, a) {
            prop_assert!(p.link_side_inertia().is_finite());
            for f in [p.link_natural_frequency(c), p.coupled_natural_frequency(c), p.stiffness_for_link_frequency(c)]
                .into_iter().flatten() { prop_assert!(f.is_finite()); }
            if let Ok(q) = p.with_motor_damping(b) { prop_assert!(q.motor_damping.is_finite()); }
        }
        // struct literals bypass `new`: every method validates
        let raw = TwoMassParams { motor_inertia: a, link_inertia: b, load_mass: c, load_distance: d, motor_damping: a };
        for f in [raw.link_natural_frequency(1.0), raw.coupled_natural_frequency(1.0), raw.stiffness_for_link_frequency(1.0)]
            .into_iter().flatten() { prop_assert!(f.is_finite()); }
        for r in [LinkReference::sine(a, b), LinkReference::chirp(a, b, c, d)].into_iter().flatten() {
            prop_assert!(r.validate().is_ok());
        }
        if let Ok(m) = DcMotor::new(a, b, c, d, Regeneration::Lost) {
            // documented outcome: plain arithmetic, never NaN for finite torque and speed
            let p = m.supply_power(1.0, 2.0);
            prop_assert!(!p.is_nan());
        }
        if let Ok(m) = StiffnessMechanism::new(a, b, c) {
            if let Ok(rs) = m.lever_position(d) { prop_assert!(rs.is_finite()); }
        }
    }

    #[test]
    fn kernel_split_and_weighted_pinv(
        rows in 0usize..4, cols in 0usize..4,
        entries in prop::collection::vec(wild(), 9), alpha in wild(), b in wild(),
    ) {
        let a = DMatrix::from_iterator(rows, cols, entries.iter().copied().cycle().take(rows * cols));
        if let Ok(split) = KernelSplit::new(&a) {
            prop_assert!(finite(split.kernel().as_slice()) && finite(split.complement().as_slice()));
            prop_assert!(split.kernel_dim() >= 1 && split.kernel_dim() < cols);
            let x = DVector::from_element(cols, 1.0);
            prop_assert!(finite(split.complement_part(&x).as_slice()));
            let g = split.inverse_metric(alpha);
            let v = DVector::from_iterator(cols, entries.iter().copied().cycle().take(cols));
            if let Ok(q) = weighted_pinv(&v, &g, b) { prop_assert!(finite(q.as_slice())); }
        }
        let v = DVector::from_iterator(cols, entries.iter().copied().cycle().take(cols));
        let g = DMatrix::from_iterator(cols, cols, entries.iter().rev().copied().cycle().take(cols * cols));
        if let Ok(q) = weighted_pinv(&v, &g, b) { prop_assert!(finite(q.as_slice())); }
        if let Ok(q) = weighted_pinv(&v, &DMatrix::identity(cols, cols), b) { prop_assert!(finite(q.as_slice())); }
    }

    #[test]
    fn control_laws_anywhere(
        k in wild(), l in wild(), q1 in wild(), q2 in wild(), r in wild(),
        force_rate in wild(), velocity in wild(), floor in wild(), scale in wild(),
        target in wild(), gain in wild(), kind in any::<u8>(),
    ) {
        let demand = Demand { force_rate, output_velocity: velocity };
        let c = Configuration::new(&[q1, q2], r);
        let qp = QuadraticSpringParams { spring_constant: k, pulley_radius: l };
        let points: Vec<ControlPoint> = match (&c, kind % 4) {
            (Ok(c), 0) => vsaut(k, l).and_then(|d| ControlPoint::new(&d, c).ok()).into_iter().collect(),
            (Ok(c), 1) => Awas::new(AwasParams { spring_constant: k, rest_state: l }).ok()
                .and_then(|d| ControlPoint::new(&d, c).ok()).into_iter().collect(),
            // designs III and IV: A has full rank, so the energy-efficient laws give NoKernel
            (Ok(c), 2) => Antagonistic::new(qp).ok().and_then(|d| ControlPoint::new(&d, c).ok()).into_iter().collect(),
            (Ok(c), _) => Vsj::new(qp).ok().and_then(|d| ControlPoint::new(&d, c).ok()).into_iter().collect(),
            _ => vec![],
        };
        for p in &points {
            prop_assert!(finite(p.v().as_slice()) && finite(&[p.force(), p.stiffness(), p.spring_energy(), p.lvr_force()]));
            if let Ok(q) = nominal_rate(p, &demand) { prop_assert!(finite(q.as_slice())); }
            let weights: Vec<EnergyWeight> = [EnergyWeight::new(floor, scale), EnergyWeight::new(1.0, 1e-3)]
                .into_iter().flatten().collect();
            for w in &weights {
                if let Ok((q, alpha, split)) = efficient_rate(p, &demand, w) {
                    prop_assert!(finite(q.as_slice()) && !alpha.is_nan());
                    if let Ok(law) = StiffnessLaw::new(target, gain) {
                        if let Ok(part) = stiffness_part(p, &law, &split) {
                            prop_assert!(finite(&part.qdot_k) && finite(&part.qdot_kv));
                            prop_assert!(finite(&[part.demanded_rate, part.delivered_rate, part.outside_kernel_fraction, part.power]));
                        }
                    }
                }
                let laws: Vec<StiffnessLaw> = [StiffnessLaw::new(target, gain), StiffnessLaw::new(200.0, 5.0)]
                    .into_iter().flatten().collect();
                let mut controllers = vec![Controller::Nominal, Controller::EnergyEfficient(*w)];
                controllers.extend(laws.iter().map(|&law| Controller::StiffnessRegulated { weight: *w, law }));
                for ctl in controllers {
                    if let Ok(u) = ctl.rate(p, &demand) {
                        prop_assert!(finite(&u.qdot) && finite(&u.force_part) && !u.alpha.is_nan());
                        prop_assert!(u.complement_norm.is_none_or(f64::is_finite));
                    }
                }
            }
        }
    }

    #[test]
    fn two_mass_tuning_anywhere(
        im in wild(), il in wild(), m in wild(), dist in wild(), bm in wild(),
        amp in wild(), f0 in wild(), f1 in wild(), dur in wild(), k in wild(), tuned in any::<bool>(),
        t in wild(), t0 in wild(), t1 in wild(), dt in wild(), rate in wild(),
    ) {
        let params = TwoMassParams { motor_inertia: im, link_inertia: il, load_mass: m, load_distance: dist, motor_damping: bm };
        let reference = if f1.is_sign_negative() {
            LinkReference::Sine { amplitude: amp, frequency: f0 }
        } else {
            LinkReference::Chirp { amplitude: amp, f_start: f0, f_end: f1, duration: dur }
        };
        let schedule = if tuned { StiffnessSchedule::TunedToLink } else { StiffnessSchedule::Fixed(k) };
        let joint = TwoMassJoint { params, reference, schedule };
        if let Ok(s) = joint.inverse_dynamics(t) {
            prop_assert!(finite(&[s.t, s.q, s.q_dot, s.theta, s.theta_dot, s.theta_ddot, s.stiffness, s.stiffness_rate, s.torque]));
            let mech = StiffnessMechanism::assumed_awas();
            let mut s2 = s;
            s2.stiffness_rate = rate;
            for st in [s, s2] {
                if let Ok((ps, pf)) = mech.power(&st) { prop_assert!(finite(&[ps, pf])); }
            }
        }
        // short trajectories only (the ends are wild, the span is clamped by the grid bound)
        if let Ok(traj) = joint.trajectory(t0, t1, dt.abs().max(1e-6).max((t1 - t0).abs() / 50.0)) {
            prop_assert!(traj.len() >= 2 && traj.iter().all(|s| finite(&[s.theta, s.torque])));
        }
        let motor = DcMotor { resistance: k, torque_constant: im, gear_ratio: il, gear_efficiency: bm, regeneration: Regeneration::Recovered };
        let mech = StiffnessMechanism { spring_constant: amp, friction: m, efficiency: dist };
        for (mo, me) in [(motor, mech), (DcMotor::assumed_awas_main(Regeneration::Lost), StiffnessMechanism::assumed_awas())] {
            if let Ok(e) = motion_energy(&joint, &mo, &me, 0.0, 0.05, 1e-3) {
                prop_assert!(finite(&[e.duration, e.motor_abs_work, e.motor_positive_work, e.motor_electrical,
                    e.motor_electrical_regen, e.stiffness_abs_work, e.stiffness_consumption, e.motor_amplitude]));
                prop_assert!(e.total_consumption().is_finite() && e.total_mechanical().is_finite());
            }
        }
    }
}

proptest! {
    #![proptest_config(config(64))]

    #[test]
    fn track_link_anywhere(
        qa in wild(), qb in wild(), t_end in wild(), dt in wild(), k in wild(),
        local in any::<bool>(), tuned in any::<bool>(),
    ) {
        let design = Awas::new(AwasParams { spring_constant: 77_000.0, rest_state: 1.0 }).expect("valid");
        let schedule = if tuned { StiffnessSchedule::TunedToLink } else { StiffnessSchedule::Fixed(k) };
        let joint = TwoMassJoint { params: TwoMassParams::table_5_1(), reference: LinkReference::report_fixed(), schedule };
        let def = if local { StiffnessDefinition::Local } else { StiffnessDefinition::AtEquilibrium };
        // grids of at most ~200 points: wild t_end and dt, span clamped
        let dt = if dt.is_finite() && dt.abs() > 1e-3 { dt } else { 1e-3 };
        let t_end = if t_end.is_finite() { t_end.clamp(-1.0, 0.2) } else { t_end };
        for q0 in [[qa, qb], [0.02, 0.0]] {
            if let Ok(points) = track_link(&design, &joint, def, &q0, t_end, dt) {
                prop_assert!(points.len() >= 2);
                prop_assert!(points.iter().all(|p| finite(&p.q) && finite(&p.q_dot) && finite(&p.power)
                    && finite(&[p.t, p.force, p.stiffness])));
                prop_assert!(actuator_abs_work(&points).is_finite());
            }
        }
    }

    #[test]
    fn closed_loop_anywhere(
        kind in 0usize..3, mass in wild(), kp in wild(), kv in wild(), force_gain in wild(),
        alpha_floor in wild(), alpha_scale in wild(), k_target in wild(), k_gain in wild(),
        k in wild(), l in wild(), t_end in wild(), sample_dt in wild(), rtol in wild(), v0 in wild(),
    ) {
        let ours = DisturbanceExperiment::ours();
        let e = DisturbanceExperiment {
            spring_constant: k, lever_length: l, mass, kp, kv, force_gain, alpha_floor,
            alpha_energy_scale: alpha_scale, stiffness_target: k_target, stiffness_gain: k_gain, ..ours
        };
        // short runs: simulated time ≤ 0.2 s (wild t_end beyond that only checks validation)
        let short = |t: f64| if t.is_finite() && t > 0.2 { 0.2 } else { t };
        let opts = SimOptions { t_end: short(t_end), sample_dt, rtol, atol: 1e-9 };
        let kind = ControllerKind::ALL[kind];
        for exp in [e, ours] {
            for o in [opts, SimOptions { t_end: 0.1, ..SimOptions::default() }] {
                let Ok(cl) = exp.closed_loop(kind) else { continue };
                let Ok((c, v)) = exp.start() else { continue };
                for v0 in [v, v0] {
                    if let Ok(run) = cl.simulate(&c, v0, &o) {
                        prop_assert!(run.samples.iter().all(|s| finite(&s.q) && finite(&[
                            s.t, s.x, s.v, s.force, s.stiffness, s.spring_energy, s.kinetic_energy,
                            s.control_power, s.control_work, s.control_abs_work, s.disturbance_work, s.alpha])));
                        prop_assert!(run.ledger.max_abs_residual().is_finite());
                        prop_assert!(run.control_abs_energy().is_finite());
                        prop_assert!(run.max_tracking_error_after(0.0).is_finite());
                    }
                }
            }
        }
    }
}

/// Regression: a `SimOptions` asking for more samples than fit in memory (`t_end / sample_dt`
/// saturating `usize`) is a typed error, not an allocation failure.
#[test]
fn simulate_huge_sample_count_is_typed_error() {
    let e = DisturbanceExperiment::ours();
    let opts = SimOptions {
        t_end: 1e300,
        sample_dt: 1e-300,
        ..SimOptions::default()
    };
    let r = e.run(ControllerKind::Nominal, &opts);
    assert!(matches!(r, Err(Error::TooLarge { .. })), "{r:?}");
}

/// Regression: `trajectory` over a span that overflows (`t1 − t0 = ∞`) is a typed error; it
/// used to cast `∞ as usize` and collect `usize::MAX` points.
#[test]
fn trajectory_overflowing_span_is_typed_error() {
    let p = TwoMassParams::table_5_1();
    let joint = TwoMassJoint {
        params: p,
        reference: LinkReference::report_fixed(),
        schedule: StiffnessSchedule::Fixed(50.0),
    };
    let r = joint.trajectory(-1e308, 1e308, 1.0);
    assert!(matches!(r, Err(Error::TooLarge { .. })), "{r:?}");
}

/// Regression: `track_link` with `t_end < dt/2` has a single grid point, whose velocity
/// `Δq/Δt = 0/0` was NaN inside `Ok`.
#[test]
fn track_link_single_point_is_typed_error() {
    let design = Awas::new(AwasParams {
        spring_constant: 77_000.0,
        rest_state: 1.0,
    })
    .expect("valid");
    let joint = TwoMassJoint {
        params: TwoMassParams::table_5_1(),
        reference: LinkReference::report_fixed(),
        schedule: StiffnessSchedule::TunedToLink,
    };
    let r = track_link(
        &design,
        &joint,
        StiffnessDefinition::Local,
        &[0.02, 0.0],
        1e-4,
        1e-3,
    );
    assert!(matches!(r, Err(Error::InvalidRange { .. })), "{r:?}");
}

/// Regression: `KernelSplit::new` of a matrix without rows or columns (a design without
/// springs or without internal degrees of freedom) panicked inside nalgebra's SVD.
#[test]
fn kernel_split_of_empty_matrix_is_typed_error() {
    for a in [DMatrix::<f64>::zeros(0, 2), DMatrix::<f64>::zeros(2, 0)] {
        assert!(matches!(KernelSplit::new(&a), Err(Error::NoKernel { .. })));
    }
}

/// Regression: a non-finite demand gave NaN rates inside `Ok` (`weighted_pinv` did not check
/// its right-hand side).
#[test]
fn non_finite_demand_is_typed_error() {
    let d = VsaUt::new(VsaUtParams {
        spring_constant: 50.0,
        lever_length: 0.1,
    })
    .expect("valid");
    let p = ControlPoint::new(&d, &Configuration::new(&[0.05, 0.0], 0.01).expect("finite"))
        .expect("in M");
    let demand = Demand {
        force_rate: f64::NAN,
        output_velocity: 0.0,
    };
    assert!(matches!(
        nominal_rate(&p, &demand),
        Err(Error::NonFinite { .. })
    ));
}

/// Struct literals that bypass the validating constructors are rejected where they are used:
/// a negative motor inertia used to give a negative torque scale without complaint.
#[test]
fn unvalidated_parameter_literals_are_rejected_on_use() {
    let joint = TwoMassJoint {
        params: TwoMassParams {
            motor_inertia: -0.35,
            ..TwoMassParams::table_5_1()
        },
        reference: LinkReference::report_fixed(),
        schedule: StiffnessSchedule::Fixed(50.0),
    };
    assert!(matches!(
        joint.inverse_dynamics(0.1),
        Err(Error::NonPositive {
            name: "motor_inertia",
            ..
        })
    ));
    let ok_joint = TwoMassJoint {
        params: TwoMassParams::table_5_1(),
        ..joint
    };
    let bad_motor = DcMotor {
        gear_efficiency: 1.5,
        ..DcMotor::assumed_awas_main(Regeneration::Lost)
    };
    assert!(matches!(
        motion_energy(
            &ok_joint,
            &bad_motor,
            &StiffnessMechanism::assumed_awas(),
            0.0,
            0.1,
            1e-3
        ),
        Err(Error::OutOfRange {
            name: "gear_efficiency",
            ..
        })
    ));
}

/// The closed loop of a design whose stroke does not match is a programmer error, documented
/// as a panic; a matching unbounded stroke runs.
#[test]
fn closed_loop_with_unbounded_stroke_runs() {
    let e = DisturbanceExperiment::ours();
    let mut cl: ClosedLoop<VsaUt> = e
        .closed_loop(ControllerKind::EnergyEfficient)
        .expect("valid");
    cl.stroke = Stroke::unbounded(2);
    let (c, v) = e.start().expect("valid");
    /// DOPRI5 at rtol 1e-9 over 0.05 s closes the ledger to ~1e-12 J; 1e-6 J flags a broken one.
    const LEDGER_TOL: f64 = 1e-6;
    let run = cl
        .simulate(
            &c,
            v,
            &SimOptions {
                t_end: 0.05,
                ..SimOptions::default()
            },
        )
        .expect("runs");
    assert!(run.ledger.max_abs_residual() < LEDGER_TOL);
}

/// Regression: a frequency whose angular frequency `2πf` overflows gave `x_d(0) = A sin(∞ · 0)`
/// = NaN from a validated reference.
#[test]
fn sine_reference_with_overflowing_angular_frequency_is_typed_error() {
    let r = SineReference::new(1e-67, 1e308);
    assert!(matches!(r, Err(Error::NonFiniteDerived { .. })), "{r:?}");
}

/// Regression: `link_natural_frequency` returned `+∞` inside `Ok` for a subnormal link inertia.
#[test]
fn link_natural_frequency_overflow_is_typed_error() {
    let p = TwoMassParams::new(8.9, f64::MIN_POSITIVE, 6e204, 3e-223, 8.9).expect("valid fields");
    let r = p.link_natural_frequency(6e204);
    assert!(matches!(r, Err(Error::NonFiniteDerived { .. })), "{r:?}");
}

/// Regression: the nominal law returned `complement_norm = ∞` (the norm squares a rate of
/// ~1e171 m/s) inside `Ok`.
#[test]
fn overflowing_complement_norm_is_typed_error() {
    let d = VsaUt::new(VsaUtParams {
        spring_constant: 3.18,
        lever_length: 1.0,
    })
    .expect("valid");
    let p = ControlPoint::new(&d, &Configuration::new(&[1.0, 0.0], 1.0).expect("finite"))
        .expect("in M");
    let demand = Demand {
        force_rate: 0.0,
        output_velocity: 2.2e171,
    };
    let r = Controller::Nominal.rate(&p, &demand);
    assert!(matches!(r, Err(Error::NonFiniteDerived { .. })), "{r:?}");
}

/// Lengths that do not match are typed errors naming the argument, not panics.
#[test]
fn wrong_lengths_are_dimension_mismatches() {
    assert!(matches!(
        Stroke::new(&[0.0, 0.0], &[1.0]),
        Err(Error::DimensionMismatch {
            name: "stroke hi",
            expected: 2,
            got: 1
        })
    ));
    let s = Stroke::new(&[0.0, 0.0], &[1.0, 1.0]).expect("valid");
    assert!(matches!(
        s.check(&[0.5]),
        Err(Error::DimensionMismatch {
            name: "q",
            expected: 2,
            got: 1
        })
    ));
    let v = DVector::from_vec(vec![1.0, 1.0]);
    assert!(matches!(
        weighted_pinv(&v, &DMatrix::identity(3, 2), 1.0),
        Err(Error::DimensionMismatch {
            name: "inverse_metric rows",
            expected: 2,
            got: 3
        })
    ));
    assert!(matches!(
        weighted_pinv(&v, &DMatrix::identity(2, 3), 1.0),
        Err(Error::DimensionMismatch {
            name: "inverse_metric columns",
            ..
        })
    ));
}

/// An efficiency above 1 is a value outside its closed interval [0, 1].
#[test]
fn efficiency_above_one_is_out_of_range() {
    let r = DcMotor {
        gear_efficiency: 1.5,
        ..DcMotor::assumed_awas_main(Regeneration::Lost)
    }
    .validate();
    assert!(
        matches!(
            r,
            Err(Error::OutOfRange {
                name: "gear_efficiency",
                max: 1.0,
                ..
            })
        ),
        "{r:?}"
    );
}
