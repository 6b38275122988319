//! The linearly implicit integrator (ROS2 Rosenbrock-W) of `Hexapod::run`: its gait metrics
//! against a tight-tolerance DOPRI5 reference of the same model, the energy ledger closed by
//! its numerical-dissipation line, that line's decrease with the step, its work counters,
//! determinism and option checks.

use hexapod_cpg::{Error, Hexapod, Integrator, LegConcept, RunOptions, RunResult};

/// The accuracy requirement: forward velocity and positive actuator work per stance within
/// 1 % of the reference.
const METRIC_RTOL: f64 = 0.01;
/// Ledger residual with the numerical-dissipation line, relative to the energy throughput:
/// the line is booked step by step from the stored energies, so the residual is round-off
/// (~1e-15); 1e-6 is the stated closure requirement.
const LEDGER_RTOL: f64 = 1e-6;
/// The line at the 0.25 ms step is a small part of the throughput (measured 0.2–0.6 %):
/// 1 % bounds it.
const NUMERICAL_SHARE_MAX: f64 = 0.01;
/// Halving the step from 0.5 to 0.25 ms must shrink the line by at least 2× (a second-order
/// method gives 4× on smooth motion; the contact kinks make it noisier: measured 2.4–8×).
const HALVING_GAIN_MIN: f64 = 2.0;
/// The step of the accuracy test (s).
const STEP: f64 = 2.5e-4;

fn hexapod(concept: LegConcept) -> Hexapod {
    Hexapod::preset(concept).unwrap()
}

/// 1.2 s with a 0.6 s window: five gait cycles, three measured.
fn short() -> RunOptions {
    RunOptions {
        duration: 1.2,
        settle: 0.6,
        ..RunOptions::default()
    }
}

fn implicit(step: f64) -> RunOptions {
    RunOptions {
        integrator: Integrator::LinearlyImplicit { step },
        ..short()
    }
}

fn numerical_share(r: &RunResult) -> f64 {
    let (a, b) = (&r.ledger_initial, &r.ledger_end);
    (b.numerical_dissipation - a.numerical_dissipation) / b.throughput(a)
}

#[test]
fn gait_metrics_are_within_one_percent_of_tight_dopri5() {
    for concept in LegConcept::ALL {
        let hex = hexapod(concept);
        let reference = hex
            .run(&RunOptions {
                rtol: 1e-9,
                atol: 1e-11,
                max_steps_per_second: 1e6,
                ..short()
            })
            .unwrap();
        let ours = hex.run(&implicit(STEP)).unwrap();
        let (m_ref, m) = (reference.metrics.unwrap(), ours.metrics.unwrap());
        let dv = m.forward_velocity / m_ref.forward_velocity - 1.0;
        let de = m.energy_per_stance / m_ref.energy_per_stance - 1.0;
        assert!(
            dv.abs() < METRIC_RTOL && de.abs() < METRIC_RTOL,
            "concept {}: velocity {:.5} vs {:.5}, energy per stance {:.5} vs {:.5} J",
            concept.number(),
            m.forward_velocity,
            m_ref.forward_velocity,
            m.energy_per_stance,
            m_ref.energy_per_stance
        );
    }
}

#[test]
fn ledger_closes_with_the_numerical_dissipation_line() {
    for concept in LegConcept::ALL {
        let hex = hexapod(concept);
        let r = hex.run(&implicit(STEP)).unwrap();
        let (a, b) = (&r.ledger_initial, &r.ledger_end);
        let rel = b.residual(a).abs() / b.throughput(a);
        assert!(rel < LEDGER_RTOL, "concept {}: {rel:e}", concept.number());
        // the window's ledger closes too
        let w = &r.ledger_start;
        assert!(b.residual(w).abs() / b.throughput(w) < LEDGER_RTOL);
        let share = numerical_share(&r);
        assert!(
            share.abs() < NUMERICAL_SHARE_MAX,
            "concept {}: numerical dissipation {share:e} of the throughput",
            concept.number()
        );
        // without the line the ledger would not close: the line is what the scheme removed
        let without = b.residual(a) - (b.numerical_dissipation - a.numerical_dissipation);
        assert!(without.abs() / b.throughput(a) > 100.0 * LEDGER_RTOL);
    }
}

#[test]
fn numerical_dissipation_shrinks_with_the_step() {
    let hex = hexapod(LegConcept::Insect);
    let coarse = numerical_share(&hex.run(&implicit(2.0 * STEP)).unwrap());
    let fine = numerical_share(&hex.run(&implicit(STEP)).unwrap());
    assert!(
        coarse.abs() >= HALVING_GAIN_MIN * fine.abs(),
        "0.5 ms: {coarse:e}, 0.25 ms: {fine:e}"
    );
}

#[test]
fn work_counters_and_determinism() {
    let hex = hexapod(LegConcept::Slip);
    let opts = RunOptions {
        duration: 0.2,
        settle: 0.1,
        ..implicit(1e-3)
    };
    let r = hex.run(&opts).unwrap();
    // 1 ms divides the 5 ms samples: 200 steps, two right-hand sides and one factorisation
    // each
    assert_eq!(r.stats.steps, 200);
    assert_eq!(r.steps, 200);
    assert_eq!(r.stats.rhs_evals, 400);
    assert_eq!(r.stats.lu_decompositions, 200);
    assert_eq!(r.stats.rejected, 0);
    assert_eq!(r.samples.len(), 41);
    // a step that does not divide the sample interval is shortened to one that does
    let r3 = hex
        .run(&RunOptions {
            integrator: Integrator::LinearlyImplicit { step: 1.5e-3 },
            ..opts
        })
        .unwrap();
    assert_eq!(r3.stats.steps, 160); // 5 ms / ⌈5 / 1.5⌉ = 1.25 ms
    // bitwise the same on a second run and on another thread
    assert_eq!(hex.run(&opts).unwrap(), r);
    let other = std::thread::spawn(move || hex.run(&opts).unwrap())
        .join()
        .unwrap();
    assert_eq!(other, r);
}

#[test]
fn bad_steps_are_typed_errors() {
    let hex = hexapod(LegConcept::Knee);
    for step in [0.0, -1e-3, f64::NAN, 0.01] {
        let e = hex.run(&implicit(step)).unwrap_err();
        assert!(
            matches!(
                e,
                Error::NonPositive { name: "step", .. }
                    | Error::NonFinite { name: "step", .. }
                    | Error::OutOfRange { name: "step", .. }
            ),
            "{step}: {e:?}"
        );
    }
}

/// In flight (the first 10 ms: the feet start 1 mm above the ground and touch down after
/// about 14 ms) the motion is smooth and ROS2 must show its order: halving the step from
/// 0.25 ms divides the error of the body velocity and of the legs' internal motion by about 4
/// (measured 4.1, 4.8); 3 leaves room for round-off of the references. (From 1 ms the ratios
/// are 2.5 and 3.3: γh against the stiff servo and decoupler modes is not yet small.)
const FLIGHT_ORDER_RATIO_MIN: f64 = 3.0;

#[test]
fn second_order_in_flight() {
    let hex = hexapod(LegConcept::Insect);
    let flight = RunOptions {
        duration: 0.01,
        settle: 0.005,
        ..RunOptions::default()
    };
    let last = |r: RunResult| r.samples.last().cloned().unwrap();
    let reference = last(
        hex.run(&RunOptions {
            rtol: 1e-12,
            atol: 1e-14,
            max_steps_per_second: 1e8,
            ..flight
        })
        .unwrap(),
    );
    assert!(
        reference.foot_force.iter().all(|f| f.z == 0.0),
        "not in flight"
    );
    let error = |step: f64| {
        let s = last(
            hex.run(&RunOptions {
                integrator: Integrator::LinearlyImplicit { step },
                ..flight
            })
            .unwrap(),
        );
        (s.velocity - reference.velocity).norm()
            + (s.leg_joint_rate_rms - reference.leg_joint_rate_rms).abs()
    };
    let (e1, e2, e3) = (error(2.5e-4), error(1.25e-4), error(6.25e-5));
    assert!(
        e1 / e2 > FLIGHT_ORDER_RATIO_MIN && e2 / e3 > FLIGHT_ORDER_RATIO_MIN,
        "errors {e1:e}, {e2:e}, {e3:e}"
    );
}
