//! The hexapod: a closed energy ledger for every concept, non-negative dissipation, falls as
//! typed outcomes, typed errors for bad parameters.

use hexapod_cpg::{
    Error, FallCause, Hexapod, HexapodParams, HipMap, LegConcept, RunOptions, RunOutcome,
};

/// Ledger residual relative to the energy throughput (actuator work + dissipation): DOPRI5 at
/// rtol 1e-8 integrates the quadrature states with the motion, so the residual is the
/// integration error, ~1e-8 of the throughput; 1e-6 leaves margin for the kinks of the
/// contact and saturation laws.
const LEDGER_RTOL: f64 = 1e-6;

fn build(p: HexapodParams, freq: f64) -> Result<Hexapod, Error> {
    Hexapod::tripod(
        p,
        freq,
        Hexapod::NOMINAL_AMPLITUDE_RAD,
        HipMap::hexapod_default(),
    )
}

fn hexapod(concept: LegConcept, k_leg: f64, freq: f64) -> Hexapod {
    let mut p = HexapodParams::new(concept);
    p.leg_stiffness = k_leg;
    build(p, freq).unwrap()
}

#[test]
fn energy_ledger_closes_for_every_concept() {
    for concept in LegConcept::ALL {
        let hex = hexapod(concept, 3000.0, 4.0);
        let opts = RunOptions {
            duration: 0.4,
            settle: 0.2,
            rtol: 1e-8,
            atol: 1e-10,
            ..RunOptions::default()
        };
        let r = hex.run(&opts).unwrap();
        assert_eq!(r.outcome, RunOutcome::Completed, "{concept:?}");
        let (a, b) = (&r.ledger_initial, &r.ledger_end);
        let throughput = b.actuator_positive - b.actuator_negative
            + b.leg_damping
            + b.decoupler_damping
            + b.contact_dissipation;
        assert!(
            throughput > 0.1,
            "{concept:?}: the gait does work ({throughput} J)"
        );
        let res = b.residual(a);
        assert!(
            res.abs() < LEDGER_RTOL * throughput,
            "{concept:?}: residual {res:e} J of {throughput} J"
        );
        // every dissipation is non-negative, the negative work is negative, the electrical
        // energy covers the positive mechanical work (copper losses ≥ 0)
        assert!(b.leg_damping >= 0.0 && b.decoupler_damping >= 0.0 && b.contact_dissipation > 0.0);
        assert!(b.actuator_negative <= 0.0 && b.actuator_positive > 0.0);
        assert!(b.electrical >= b.actuator_positive);
        // the hexapod touched the ground and was carried by its legs
        assert!(
            r.samples
                .iter()
                .any(|s| s.foot_force.iter().any(|f| f.z > 0.0))
        );
    }
}

#[test]
fn total_mass_is_three_kilograms() {
    for concept in LegConcept::ALL {
        let m = hexapod(concept, 3000.0, 4.0).mass();
        assert!((m - 3.0).abs() < 1e-12, "{concept:?}: {m}");
    }
}

#[test]
fn too_soft_legs_fall_as_a_typed_outcome() {
    let hex = hexapod(LegConcept::Slip, 5.0, 4.0);
    let r = hex
        .run(&RunOptions {
            duration: 3.0,
            settle: 1.0,
            ..RunOptions::default()
        })
        .unwrap();
    match r.outcome {
        RunOutcome::Fell {
            t,
            cause: FallCause::BodyOnGround { height },
        } => {
            assert!(t > 0.0 && t < 3.0);
            assert!((height - RunOptions::default().fall_height).abs() < 1e-6);
        }
        other => panic!("expected a fall, got {other:?}"),
    }
    assert!(r.metrics.is_none());
}

#[test]
fn bad_parameters_are_typed_errors() {
    let mut p = HexapodParams::new(LegConcept::Insect);
    p.leg_stiffness = -1.0;
    assert!(matches!(
        build(p, 4.0),
        Err(Error::NonPositive {
            name: "leg_stiffness",
            ..
        })
    ));
    let mut p = HexapodParams::new(LegConcept::Knee);
    p.contact.friction = f64::NAN;
    assert!(matches!(
        build(p, 4.0),
        Err(Error::NonFinite {
            name: "friction",
            ..
        })
    ));
    let hex = hexapod(LegConcept::Slip, 3000.0, 4.0);
    let bad = RunOptions {
        settle: 5.0,
        ..RunOptions::default()
    };
    assert!(matches!(
        hex.run(&bad),
        Err(Error::OutOfRange { name: "settle", .. })
    ));
}

/// In flight the hip servos, springs and dampers are internal: the linear momentum changes by
/// m g t and the angular momentum about the centre of mass is constant, while the CPG drives
/// the legs. DOPRI5 at rtol 1e-10 over 0.3 s: relative errors ~1e-9; 1e-7 leaves margin.
const FLIGHT_TOL: f64 = 1e-7;

#[test]
fn momentum_is_conserved_in_flight_with_the_cpg_running() {
    use phs_core::ode::{Method, NoEvents, OdeSystem, SolverOptions, solve};
    for concept in LegConcept::ALL {
        let hex = hexapod(concept, 3000.0, 5.0);
        let mb = hex.multibody();
        let mut x0 = hex.initial_state(1.0).unwrap();
        // give the body a tumbling initial twist
        let nq = mb.nq();
        x0[nq..nq + 6].copy_from_slice(&[0.5, -0.3, 0.8, 0.2, 0.1, 0.4]);
        let opts = SolverOptions::new(1e-10, 1e-12).unwrap();
        let sol = solve(Method::Dopri5, &hex, 0.0, &x0, 0.3, &NoEvents, &opts).unwrap();
        assert_eq!(sol.last_state().len(), hex.dim());
        let moments = |x: &[f64]| {
            let kin = mb.kinematics(&x[..nq], &x[nq..nq + mb.nv()]);
            let h = mb.momentum(&kin);
            let c = mb.center_of_mass(&kin);
            let p = nalgebra::Vector3::new(h[3], h[4], h[5]);
            let l_o = nalgebra::Vector3::new(h[0], h[1], h[2]);
            (l_o - c.coords.cross(&p), p)
        };
        let (l0, p0) = moments(&x0);
        let (l1, p1) = moments(sol.last_state());
        let m = hex.mass();
        let g = hex.params().gravity;
        let expected_p = p0 + nalgebra::Vector3::new(0.0, 0.0, -m * g * 0.3);
        assert!(
            (p1 - expected_p).norm() < FLIGHT_TOL * m * g,
            "{concept:?}: P"
        );
        assert!(
            (l1 - l0).norm() < FLIGHT_TOL * l0.norm().max(1e-3),
            "{concept:?}: L_c {l0} → {l1}"
        );
        // the legs did move relative to the body
        let q_end = &sol.last_state()[mb.joint_offset()..nq];
        assert!(q_end.iter().any(|q| q.abs() > 0.05));
    }
}

/// The right-hand sides run in caller-owned workspaces: evaluating the same states on several
/// threads at once, each with its own workspace, and with a workspace that held a larger
/// model, gives bitwise the same derivatives as one thread with a fresh workspace.
#[test]
fn rhs_is_bitwise_identical_on_every_thread() {
    use phs_core::ode::OdeSystem;
    let small = hexapod(LegConcept::Slip, 3000.0, 5.0);
    let large = hexapod(LegConcept::Insect, 3000.0, 5.0);
    let states: Vec<Vec<f64>> = [-0.005, 0.0, 0.002]
        .iter()
        .map(|&c| {
            let mut x = small.initial_state(c).unwrap();
            let nq = small.multibody().nq();
            x[nq..nq + 6].copy_from_slice(&[0.3, -0.2, 0.1, 0.5, 0.0, -0.4]);
            x
        })
        .collect();
    let eval = |hex: &Hexapod, ws: &mut hexapod_cpg::DynamicsWorkspace| -> Vec<Vec<u64>> {
        states
            .iter()
            .map(|x| {
                let mut dx = vec![0.0; hex.dim()];
                hex.rhs(0.0, x, &mut dx, ws).unwrap();
                dx.iter().map(|v| v.to_bits()).collect()
            })
            .collect()
    };
    let reference = eval(&small, &mut small.workspace());
    // a workspace grown by the larger model gives the same bits for the small one
    let mut ws = large.workspace();
    let mut dx = vec![0.0; large.dim()];
    large
        .rhs(0.0, &large.initial_state(0.0).unwrap(), &mut dx, &mut ws)
        .unwrap();
    assert_eq!(eval(&small, &mut ws), reference);
    std::thread::scope(|s| {
        let handles: Vec<_> = (0..3)
            .map(|_| s.spawn(|| eval(&small, &mut small.workspace())))
            .collect();
        for h in handles {
            assert_eq!(h.join().unwrap(), reference);
        }
    });
}

/// The integration method is selectable: the stiff BDF closes the same energy ledger (its
/// residual, the integration error of the energy integrals, within `LEDGER_RTOL` of the energy
/// throughput at rtol 1e-8) and reports its work; a fixed-step method without a step is
/// refused by name.
#[test]
fn run_with_bdf_closes_the_ledger_and_reports_its_work() {
    let hex = hexapod(LegConcept::Slip, 3000.0, 4.0);
    let opts = RunOptions {
        duration: 0.3,
        settle: 0.1,
        rtol: 1e-8,
        atol: 1e-10,
        integrator: hexapod_cpg::Integrator::Adaptive {
            method: phs_core::ode::Method::Bdf,
        },
        ..RunOptions::default()
    };
    let r = hex.run(&opts).unwrap();
    assert_eq!(r.outcome, RunOutcome::Completed);
    let b = &r.ledger_end;
    let throughput = b.actuator_positive - b.actuator_negative
        + b.leg_damping
        + b.decoupler_damping
        + b.contact_dissipation;
    let residual = b.residual(&r.ledger_initial);
    assert!(
        residual.abs() < LEDGER_RTOL * throughput,
        "{residual} vs {throughput}"
    );
    assert!(
        r.stats.jac_evals > 0 && r.stats.lu_decompositions > 0,
        "{:?}",
        r.stats
    );
    assert_eq!(r.steps, r.stats.steps);
    let rk4 = RunOptions {
        integrator: hexapod_cpg::Integrator::Adaptive {
            method: phs_core::ode::Method::Rk4,
        },
        ..opts
    };
    assert!(matches!(
        hex.run(&rk4),
        Err(Error::Phs(phs_core::Error::UnsupportedMethod { .. }))
    ));
}

#[test]
fn recorded_states_are_the_sampled_states_from_the_requested_clearance() {
    use hexapod_cpg::Integrator;
    let hex = Hexapod::preset(LegConcept::Slip).unwrap();
    for integrator in [
        Integrator::default(),
        Integrator::LinearlyImplicit { step: 2.5e-4 },
    ] {
        let opts = RunOptions {
            duration: 0.1,
            settle: 0.05,
            clearance: 0.004,
            record_states: true,
            integrator,
            ..RunOptions::default()
        };
        let run = hex.run(&opts).unwrap();
        assert_eq!(run.states.len(), run.samples.len());
        // the start is `initial_state(clearance)`, bit for bit
        assert_eq!(run.states[0], hex.initial_state(0.004).unwrap());
        let lowest = hex
            .feet(&run.states[0])
            .iter()
            .map(|p| p.z)
            .fold(f64::INFINITY, f64::min);
        // the clearance is set by one subtraction of the lowest foot height: round-off
        assert!((lowest - 0.004).abs() < 1e-15, "{integrator:?}: {lowest}");
        // every sample is computed from its recorded state: the base position is the state's
        for (s, x) in run.samples.iter().zip(&run.states) {
            assert_eq!(s.position.x, x[0]);
            assert_eq!(s.position.z, x[2]);
        }
        // without the option nothing is kept, and the motion is the same
        let plain = hex
            .run(&RunOptions {
                record_states: false,
                ..opts
            })
            .unwrap();
        assert!(plain.states.is_empty());
        assert_eq!(plain.samples, run.samples);
    }
}
