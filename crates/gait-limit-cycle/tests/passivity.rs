//! Passivity-based oscillators (report §2.1.3): k*, Hopf vs pitchfork, emerging cycle,
//! adaptation, passivity inequality (2.4).

use approx::assert_abs_diff_eq;
use gait_limit_cycle::{
    Adaptation, Autonomous, CrossingKind, CycleOptions, Direction, LurieOscillator, PassiveLti,
    Section, cycle_extremes, find_limit_cycle,
};
use nalgebra::{DMatrix, DVector};

/// Bisection tolerance of k* is 1e-12; analytic k* = d (Hopf) and a (pitchfork).
const KSTAR_TOL: f64 = 1e-10;

#[test]
fn critical_gains_and_kinds() {
    let v = LurieOscillator::van_der_pol_type(0.5, 0.0).unwrap();
    let c = v.critical_gain(5.0, 500).unwrap();
    assert_abs_diff_eq!(c.k_star, 0.5, epsilon = KSTAR_TOL);
    assert_eq!(c.kind, CrossingKind::Hopf);
    assert_abs_diff_eq!(c.omega, 1.0, epsilon = 1e-8);
    assert!(c.speed > 0.1);
    let f = LurieOscillator::fitzhugh_nagumo_type(0.2, 0.0, None).unwrap();
    let c = f.critical_gain(5.0, 500).unwrap();
    assert_abs_diff_eq!(c.k_star, 0.2, epsilon = KSTAR_TOL);
    assert_eq!(c.kind, CrossingKind::Pitchfork);
}

/// Averaging: the output amplitude of the emerging cycle is 2√ε(1 + O(ε)); ε = 0.01 → 2e-2 · 1e-2.
const HOPF_AMPLITUDE_REL: f64 = 0.02;

#[test]
fn stable_cycle_emerges_just_above_k_star() {
    let eps = 0.01;
    let v = LurieOscillator::van_der_pol_type(0.5, 0.5 + eps).unwrap();
    let sec = Section::coordinate(2, 1, 0.0, Direction::Falling);
    let opts = CycleOptions {
        transient_crossings: 60,
        ..Default::default()
    };
    let c = find_limit_cycle(&v, &[0.05, 0.0], &sec, &opts).unwrap();
    assert!(c.is_stable());
    let (_, ymax) = cycle_extremes(&v, &c, 1, &opts.solver).unwrap();
    assert_abs_diff_eq!(
        ymax,
        2.0 * eps.sqrt(),
        epsilon = HOPF_AMPLITUDE_REL * 2.0 * eps.sqrt()
    );
    // below k* the origin is stable: no cycle, trajectories decay
    let below = LurieOscillator::van_der_pol_type(0.5, 0.5 - eps).unwrap();
    let mut jac = DMatrix::zeros(2, 2);
    below.jacobian(&[0.0, 0.0], &mut jac);
    assert!(jac.complex_eigenvalues().iter().all(|z| z.re < 0.0));
}

#[test]
fn adaptation_turns_bistability_into_a_global_cycle() {
    // Without adaptation: two stable equilibria y = ±√(3(k − a)).
    let (a, k) = (0.2, 0.7);
    let f = LurieOscillator::fitzhugh_nagumo_type(a, k, None).unwrap();
    let ye = (3.0 * (k - a)).sqrt();
    let mut j = DMatrix::zeros(1, 1);
    f.jacobian(&[ye], &mut j);
    assert!(j[(0, 0)] < 0.0);
    let mut dx = [0.0];
    f.rhs(&[ye], &mut dx);
    assert_abs_diff_eq!(dx[0], 0.0, epsilon = 1e-14);
    // With adaptation (τ = 10, κ = 1): one cycle reached from inside and outside.
    let fa = LurieOscillator::fitzhugh_nagumo_type(a, k, Some(Adaptation::new(10.0, 1.0).unwrap()))
        .unwrap();
    let sec = Section::coordinate(2, 0, 0.0, Direction::Rising);
    let opts = CycleOptions::default();
    let c1 = find_limit_cycle(&fa, &[0.01, 0.0], &sec, &opts).unwrap();
    let c2 = find_limit_cycle(&fa, &[3.0, -2.0], &sec, &opts).unwrap();
    assert!(c1.is_stable());
    assert_abs_diff_eq!(c1.period, c2.period, epsilon = 1e-8);
    assert_abs_diff_eq!(c1.x0[1], c2.x0[1], epsilon = 1e-8);
}

/// Trapezoid supply integral on 400 samples of a smooth cycle: error ≈ 1e-5 of the storage.
const PASSIVITY_TOL: f64 = 1e-4;

#[test]
fn passivity_inequality_holds_along_trajectories() {
    let v = LurieOscillator::van_der_pol_type(0.5, 1.5).unwrap();
    let sec = Section::coordinate(2, 1, 0.0, Direction::Falling);
    let c = find_limit_cycle(&v, &[0.5, 0.0], &sec, &CycleOptions::default()).unwrap();
    assert!(v.passivity_defect(&c.trajectory) <= PASSIVITY_TOL);
}

#[test]
fn non_passive_systems_are_rejected() {
    // unstable A
    let r = PassiveLti::new(
        DMatrix::from_element(1, 1, 1.0),
        DVector::from_element(1, 1.0),
        DVector::from_element(1, 1.0),
        DMatrix::identity(1, 1),
    );
    assert!(r.is_err());
    // P B ≠ C
    let r = PassiveLti::new(
        DMatrix::from_element(1, 1, -1.0),
        DVector::from_element(1, 1.0),
        DVector::from_element(1, -1.0),
        DMatrix::identity(1, 1),
    );
    assert!(r.is_err());
    assert!(PassiveLti::damped_resonator(0.0).is_err());
    // mismatched dimensions are a typed error, not a panic
    let r = PassiveLti::new(
        DMatrix::from_element(2, 2, -1.0),
        DVector::from_element(1, 1.0),
        DVector::from_element(2, 1.0),
        DMatrix::identity(2, 2),
    );
    assert!(matches!(
        r,
        Err(gait_limit_cycle::Error::DimensionMismatch {
            name: "length of b",
            expected: 2,
            got: 1
        })
    ));
    assert!(LurieOscillator::van_der_pol_type(0.5, -1.0).is_err());
    assert!(Adaptation::new(0.0, 1.0).is_err());
}
