//! Compliant-contact walker (report §2.2.1): static penetration, energy ledger, fixed point,
//! convergence to the rigid-contact walker, typed failures, bad input.

use gait_limit_cycle::compliant::{
    CompliantMap, CompliantOptions, CompliantOutcome, CompliantParams, CompliantWalker,
    ContactSetup, DIM, GaitOptions, HuntCrossley, NQ, TangentialLaw, seed_from_rigid,
};
use gait_limit_cycle::{
    CompassWalker, FailureMode, FixedPointOptions, MapOutcome, PoincareMap, StrideMap,
    StrideOptions, find_fixed_point, walk,
};
use phs_core::ode::Method;

/// Static equilibrium: accelerations at the analytic penetration are round-off (N/kg scale
/// 10 m/s², 1e-9 leaves room for the 6 × 6 Cholesky solve).
const STATIC_ACC_TOL: f64 = 1e-9;
/// Ledger residual per stride relative to the energy dissipated in the ground (Radau5 at
/// 1e-12: measured 1.3e-6 from a seed far from the cycle, the quadrature error accumulated at
/// the contact kinks; ≈ 1e-10 on the cycle).
const LEDGER_REL_TOL: f64 = 1e-5;
/// Force balance of the static test: the penetration is computed by a division (a few ulp).
const STATIC_FORCE_TOL: f64 = 1e-10;
/// Issue requirement: stride-map fixed point residual ≤ 1e-9.
const FIXED_POINT_TOL: f64 = 1e-9;
/// Stiffer grounds than the report's (K = 1e7, 1e8 N/m): `find_fixed_point` accepts 10·tol when
/// the map noise stops the line search (≈ 1e-9 at K = 1e8, rtol = 1e-12).
const STIFF_FIXED_POINT_TOL: f64 = 10.0 * FIXED_POINT_TOL;

fn opts() -> CompliantOptions {
    CompliantOptions::new(1e-12, 1e-12, Method::Radau5).unwrap()
}

fn rigid_fixed_point(gamma: f64) -> Vec<f64> {
    let rw = CompassWalker::report_d5_1(gamma).unwrap();
    let map = StrideMap::new(&rw, StrideOptions::default());
    find_fixed_point(&map, &rw.seed(), &FixedPointOptions::default())
        .unwrap()
        .z
}

#[test]
fn standing_on_both_feet_at_half_weight_penetration_is_an_equilibrium() {
    let p = CompliantParams::report_d5_1(0.0).unwrap();
    let w = CompliantWalker::new(p);
    let z = p
        .contact
        .static_penetration(0.5 * p.total_mass() * p.gravity);
    // legs vertical, both feet under the hip (legs parallel)
    let mut x = vec![0.0; DIM];
    x[1] = p.foot_radius - z + p.leg_length;
    x[4] = p.leg_length;
    x[5] = p.leg_length;
    let mut dx = vec![0.0; DIM];
    w.rhs(&x, &ContactSetup::BOTH, &mut dx);
    for v in &dx[NQ..2 * NQ] {
        assert!(v.abs() < STATIC_ACC_TOL, "{dx:?}");
    }
    let f = w.foot(&x, 0, &ContactSetup::BOTH);
    approx::assert_relative_eq!(
        2.0 * f.normal_force,
        p.total_mass() * p.gravity,
        max_relative = STATIC_FORCE_TOL
    );
}

#[test]
fn hunt_crossley_has_no_adhesion() {
    let c = HuntCrossley::report_d5_1();
    // separating faster than K/λ ≈ 0.019 m/s: the raw law would pull (negative force)
    assert_eq!(c.force(1e-5, -0.1), 0.0);
    assert!(c.force(1e-5, 0.0) > 0.0);
    assert_eq!(c.force(-1e-6, 1.0), 0.0);
}

#[test]
fn ledger_closes_per_stride_for_both_tangential_laws() {
    let gamma = 0.009;
    for law in [
        TangentialLaw::AnchoredSpring,
        TangentialLaw::coulomb_default(),
    ] {
        let p = CompliantParams::report_d5_1(gamma)
            .unwrap()
            .with_tangential(law)
            .unwrap();
        let w = CompliantWalker::new(p);
        let map = CompliantMap::full(&w, opts());
        let CompliantOutcome::Step(s) = map
            .stride(&seed_from_rigid(&w, &rigid_fixed_point(gamma)))
            .unwrap()
        else {
            panic!("stride failed")
        };
        let l = s.ledger;
        let scale = l.dissipated_normal;
        assert!(
            l.mechanical_residual().abs() < LEDGER_REL_TOL * scale,
            "{l:?}"
        );
        assert!(l.contact_residual().abs() < LEDGER_REL_TOL * scale, "{l:?}");
        assert!(l.dissipated_normal > 0.0 && l.work_normal < 0.0);
        // slip per step negligible against the step length (≈ 0.3 m)
        assert!(s.max_slip < 1e-4, "slip {}", s.max_slip);
    }
}

#[test]
fn fixed_point_residual_and_convergence_to_rigid_contact() {
    let gamma = 0.009;
    let rigid = rigid_fixed_point(gamma);
    let rw = CompassWalker::report_d5_1(gamma).unwrap();
    let rmap = StrideMap::new(&rw, StrideOptions::default());
    let MapOutcome::Step {
        duration: t_rigid, ..
    } = rmap.apply(&rigid, false).unwrap()
    else {
        panic!()
    };
    let mut errors = Vec::new();
    for k in [1e6, 1e7, 1e8] {
        let p = CompliantParams::report_d5_1(gamma)
            .unwrap()
            .with_contact(HuntCrossley::new(k, 52.0 * k, 1.0).unwrap())
            .unwrap();
        let w = CompliantWalker::new(p);
        let c = w
            .gait_from(
                &seed_from_rigid(&w, &rigid),
                &GaitOptions {
                    transient: 10,
                    tol: FIXED_POINT_TOL,
                    integrator: opts(),
                },
            )
            .map(|g| g.cycle)
            .unwrap();
        // the report's ground (K = 1e6): 1e-9 (near the 1e-10 integration tolerance); stiffer grounds: the map noise at
        // rtol = 1e-12 grows with K (measured 1.4e-9 at K = 1e8), find_fixed_point accepts
        // 10·tol when the line search stalls there
        let tol = if k == 1e6 {
            FIXED_POINT_TOL
        } else {
            STIFF_FIXED_POINT_TOL
        };
        assert!(
            c.fixed_point.residual <= tol,
            "K {k} residual {}",
            c.fixed_point.residual
        );
        errors.push((
            (c.fixed_point.z[0] - rigid[0]).abs(),
            (c.stride.duration - t_rigid).abs(),
        ));
    }
    // θ* approaches the rigid walker's monotonically, the step period by ≥ 3× per decade of K
    // (θ converges slower: the section lies inside the impact, see docs/models)
    for pair in errors.windows(2) {
        assert!(pair[1].0 < pair[0].0, "{errors:?}");
        assert!(pair[1].1 < pair[0].1 / 3.0, "{errors:?}");
    }
}

#[test]
fn scuff_and_fall_are_typed_outcomes() {
    let gamma = 0.009;
    let w = CompliantWalker::new(CompliantParams::report_d5_1(gamma).unwrap());
    let seed = seed_from_rigid(&w, &rigid_fixed_point(gamma));
    let coords = CompliantMap::full(&w, opts()).coords();
    // landing ground 5 cm higher than the stance ground (an obstacle): the swing foot stays
    // inside it beyond SCUFF_LIMIT times the arming angle
    let mut start = coords.lift(&seed);
    start.next_ground = 0.05;
    match w.stride(&start, &opts()).unwrap() {
        CompliantOutcome::Failed { mode, t, .. } => {
            assert_eq!(mode, FailureMode::Scuffed);
            assert!(t > 0.0);
        }
        CompliantOutcome::Step(_) => panic!("must scuff"),
    }
    // the same obstacle met at the second stride of a walk: reported with step index and time
    let map = CompliantMap::full(&w, opts());
    let report = walk(&map, &coords.lift(&seed), 5, |k| {
        if k == 1 { -0.05 } else { 0.0 }
    })
    .unwrap();
    assert_eq!(report.strides.len(), 1);
    let (step, mode, t) = report.failure.expect("must fail");
    assert_eq!((step, mode), (1, FailureMode::Scuffed));
    assert!(t > 0.0 && t < 4.0);
    // far too fast: the walker falls forward (hip below L/2) or its stride fails
    let mut fast = seed.clone();
    fast[1] *= 3.0;
    match w.stride(&coords.lift(&fast), &opts()).unwrap() {
        CompliantOutcome::Failed { mode, .. } => {
            assert!(
                matches!(mode, FailureMode::Fell | FailureMode::Scuffed),
                "{mode:?}"
            )
        }
        CompliantOutcome::Step(_) => panic!("must fail"),
    }
    // far too slow: the walker rocks back and falls backwards
    let mut slow = seed;
    slow[1] *= 0.3;
    match w.stride(&coords.lift(&slow), &opts()).unwrap() {
        CompliantOutcome::Failed { mode, .. } => assert_eq!(mode, FailureMode::Fell),
        CompliantOutcome::Step(_) => panic!("must fail"),
    }
}

#[test]
fn bad_parameters_are_typed_errors() {
    assert!(HuntCrossley::new(-1.0, 1.0, 1.0).is_err());
    assert!(HuntCrossley::new(1.0, -1.0, 1.0).is_err());
    assert!(HuntCrossley::new(1.0, f64::NAN, 1.0).is_err());
    assert!(CompliantParams::report_d5_1(2.0).is_err());
    let p = CompliantParams::report_d5_1(0.009).unwrap();
    assert!(p.with_compliant_legs(0.0, 0.15).is_err());
    assert!(p.with_compliant_legs(100.0, -0.1).is_err());
    assert!(
        p.with_tangential(TangentialLaw::RegularisedCoulomb {
            mu: 0.0,
            v_eps: 1e-4
        })
        .is_err()
    );
    assert!(CompliantOptions::new(0.0, 1e-10, Method::Dopri5).is_err());
}

#[test]
fn convergence_trials_are_bitwise_deterministic_across_thread_counts() {
    use gait_limit_cycle::compliant::SectionCoords;
    use gait_limit_cycle::{BasinCriterion, trial};
    use rayon::prelude::*;
    let gamma = 0.009;
    let w = CompliantWalker::new(CompliantParams::report_d5_1(gamma).unwrap());
    let seed = seed_from_rigid(&w, &rigid_fixed_point(gamma));
    let coords = SectionCoords { walker: &w };
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            (0..6)
                .into_par_iter()
                .map(|k| {
                    let mut z = seed.clone();
                    z[1] *= 1.0 + 0.01 * (k as f64 - 2.5);
                    let map = CompliantMap::full(&w, CompliantOptions::default());
                    let t = trial(
                        &map,
                        &coords.lift(&z),
                        0.0,
                        std::slice::from_ref(&seed),
                        &BasinCriterion::first_entry(3, 1e-6),
                    )
                    .unwrap();
                    let s = w
                        .stride(&coords.lift(&z), &CompliantOptions::default())
                        .unwrap();
                    let d = match s {
                        CompliantOutcome::Step(s) => s.duration.to_bits(),
                        CompliantOutcome::Failed { t, .. } => t.to_bits(),
                    };
                    (t.steps, t.inside, d)
                })
                .collect::<Vec<_>>()
        })
    };
    assert_eq!(run(1), run(2));
}
