//! Rigid passive walkers: published fixed points (Garcia et al. 1998), impact map, conservation
//! laws, stride-map Jacobians by sensitivities vs finite differences.

use approx::assert_abs_diff_eq;
use gait_limit_cycle::{
    Autonomous, CompassParams, CompassWalker, FD_STEP, FailureMode, FixedPointOptions,
    HybridSystem, PoincareMap, SectionChart, SimplestWalker, StrideMap, StrideOptions,
    StrideOutcome, find_fixed_point, simulate_stride, stride_trajectory,
};
use phs_core::STANDARD_GRAVITY;

/// Garcia et al. (1998), γ = 0.009: long-period (stable) and short-period (unstable) gaits,
/// printed with 9 decimals.
const GARCIA_LONG: [f64; 2] = [0.200_310_900, -0.199_832_473];
const GARCIA_SHORT: [f64; 2] = [0.193_937_369, -0.203_866_927];
/// One unit of the 9th printed decimal (the short-period θ* differs from the print by 8e-10).
const GARCIA_TOL: f64 = 1e-9;
/// Issue requirement: the fixed point is a fixed point to 1e-10.
const FIXED_POINT_TOL: f64 = 1e-10;

fn simplest(gamma: f64) -> SimplestWalker {
    SimplestWalker::garcia_1998(gamma).unwrap()
}

#[test]
fn simplest_walker_reproduces_garcia_fixed_points() {
    let w = simplest(0.009);
    let map = StrideMap::new(&w, StrideOptions::default());
    let long = find_fixed_point(&map, &w.seed(), &FixedPointOptions::default()).unwrap();
    let short = find_fixed_point(&map, &[0.1939, -0.2039], &FixedPointOptions::default()).unwrap();
    for k in 0..2 {
        assert_abs_diff_eq!(long.z[k], GARCIA_LONG[k], epsilon = GARCIA_TOL);
        assert_abs_diff_eq!(short.z[k], GARCIA_SHORT[k], epsilon = GARCIA_TOL);
    }
    assert!(long.is_stable());
    assert!(!short.is_stable());
    for fp in [&long, &short] {
        let gait_limit_cycle::MapOutcome::Step { z, .. } = map.apply(&fp.z, false).unwrap() else {
            panic!("fixed point stride failed")
        };
        assert!((z[0] - fp.z[0]).abs().max((z[1] - fp.z[1]).abs()) <= FIXED_POINT_TOL);
    }
}

/// Sensitivity Jacobian vs central differences with FD_STEP: the FD error is ≈ 5e-6 on
/// entries of size ≈ 6 (see the `poincare` docs); 5e-5 leaves a factor 10.
const JACOBIAN_TOL: f64 = 5e-5;

#[test]
fn stride_jacobian_sensitivity_equals_finite_differences() {
    for gamma in [0.004, 0.009, 0.015] {
        let w = simplest(gamma);
        let map = StrideMap::new(&w, StrideOptions::default());
        let fp = find_fixed_point(&map, &w.seed(), &FixedPointOptions::default()).unwrap();
        let fd = map.jacobian_fd(&fp.z, FD_STEP).unwrap();
        assert!((&fd - &fp.jacobian).amax() < JACOBIAN_TOL, "γ = {gamma}");
    }
    let c = CompassWalker::report_d5_1(0.009).unwrap();
    let map = StrideMap::new(&c, StrideOptions::default());
    let fp = find_fixed_point(&map, &c.seed(), &FixedPointOptions::default()).unwrap();
    let fd = map.jacobian_fd(&fp.z, FD_STEP).unwrap();
    let scale = fp.jacobian.amax().max(1.0);
    assert!((&fd - &fp.jacobian).amax() < JACOBIAN_TOL * scale);
}

/// The general plastic impact of the compass walker must reduce to Garcia's closed form for
/// m/M → 0 and point feet: θ̇⁺ = cos 2θ θ̇⁻, φ̇⁺ = cos 2θ (1 − cos 2θ) θ̇⁻. With m/M = 1e-9
/// the difference is O(m/M).
const IMPACT_LIMIT_TOL: f64 = 1e-7;

#[test]
fn impact_map_on_its_own() {
    let p = CompassParams::new(1.0, 1e-9, 1.0, 0.0, 1.0, 0.009).unwrap();
    let c = CompassWalker::new(p);
    let s = simplest(0.009);
    for (th, thd, phd) in [(-0.2, -0.21, 0.01), (-0.15, -0.3, -0.2), (-0.3, -0.1, 0.4)] {
        let x = [th, 2.0 * th, thd, phd];
        let mut a = [0.0; 4];
        let mut b = [0.0; 4];
        c.reset(0, &x, &mut a);
        s.reset(0, &x, &mut b);
        let c2 = (2.0 * th).cos();
        assert_abs_diff_eq!(b[2], c2 * thd, epsilon = 1e-15);
        assert_abs_diff_eq!(b[3], c2 * (1.0 - c2) * thd, epsilon = 1e-15);
        for k in 0..4 {
            assert_abs_diff_eq!(a[k], b[k], epsilon = IMPACT_LIMIT_TOL);
        }
    }
}

/// Round-off of 2×2 solves and cross products on O(1) numbers.
const MOMENTUM_TOL: f64 = 1e-12;

#[test]
fn heel_strike_conserves_angular_momentum_about_the_impact_point() {
    let c = CompassWalker::report_d5_1(0.009).unwrap();
    let m = c.params().foot_mass;
    for (th, phi, thd, phd) in [
        (-0.2, -0.4, -0.8, 0.05),
        (-0.18, -0.36, -1.1, -0.3),
        (-0.25, -0.45, -0.6, 0.4), // not symmetric: a step-down configuration
    ] {
        let x = [th, phi, thd, phd];
        let p = c.swing_contact_point(&x);
        let before = c.angular_momentum_about(&x, p);
        let mut xp = [0.0; 4];
        c.reset(0, &x, &mut xp);
        // In the new chart the contact point is below the new stance arc centre: (−r θ⁺, 0).
        let r = c.params().foot_radius;
        let after = c.angular_momentum_about(&xp, [-r * xp[0], 0.0]);
        assert_abs_diff_eq!(
            before,
            after,
            epsilon = MOMENTUM_TOL * before.abs().max(1.0)
        );
        // Trailing leg about the hip: m (C − H) × v_C, old chart vs new swing foot in new chart.
        let leg = |x: &[f64; 4], swing: bool| {
            let l = c.params().leg_length;
            let (t, ph, td, pd) = (x[0], x[1], x[2], x[3]);
            let psi = t - ph;
            let cpos = [-r * t, r];
            let h = [cpos[0] - l * t.sin(), cpos[1] + l * t.cos()];
            let vh = [-r * td - l * t.cos() * td, -l * t.sin() * td];
            if swing {
                let f = [h[0] + l * psi.sin(), h[1] - l * psi.cos()];
                let vf = [
                    vh[0] + l * psi.cos() * (td - pd),
                    vh[1] + l * psi.sin() * (td - pd),
                ];
                m * ((f[0] - h[0]) * (vf[1] - vh[1]) - (f[1] - h[1]) * (vf[0] - vh[0]))
                    + m * ((f[0] - h[0]) * vh[1] - (f[1] - h[1]) * vh[0])
            } else {
                let vc = [-r * td, 0.0];
                m * ((cpos[0] - h[0]) * vc[1] - (cpos[1] - h[1]) * vc[0])
            }
        };
        assert_abs_diff_eq!(leg(&x, false), leg(&xp, true), epsilon = MOMENTUM_TOL);
    }
}

/// Energy drift over one swing with rtol = atol = 1e-11: ≈ 1e-10 relative.
const ENERGY_TOL: f64 = 1e-8;

#[test]
fn energy_is_conserved_during_swing() {
    let c = CompassWalker::report_d5_1(0.009).unwrap();
    let mut x = [0.0; 4];
    c.lift(&c.seed(), &mut x);
    let tr = stride_trajectory(&c, &x, 0.01, &StrideOptions::default())
        .unwrap()
        .expect("stride completes");
    let e0 = c.energy(&x);
    for (_, s) in &tr {
        assert_abs_diff_eq!(c.energy(s), e0, epsilon = ENERGY_TOL * e0.abs());
    }
    let s = simplest(0.009);
    s.lift(&s.seed(), &mut x);
    let tr = stride_trajectory(&s, &x, 0.05, &StrideOptions::default())
        .unwrap()
        .expect("stride completes");
    let e0 = s.energy(&x);
    for (_, st) in &tr {
        assert_abs_diff_eq!(s.energy(st), e0, epsilon = ENERGY_TOL);
    }
}

/// The compass walker with m/M → 0, r = 0, L = g = 1 has Garcia's equations of motion; the
/// O(m/M) = 1e-9 coupling and Cramer's rule round-off stay below 1e-7.
#[test]
fn compass_walker_tends_to_the_simplest_walker() {
    let p = CompassParams::new(1.0, 1e-9, 1.0, 0.0, 1.0, 0.009).unwrap();
    let c = CompassWalker::new(p);
    let s = simplest(0.009);
    for x in [[0.2, 0.4, -0.2, -0.01], [-0.1, 0.3, -0.5, 0.7]] {
        let (mut a, mut b) = ([0.0; 4], [0.0; 4]);
        c.rhs(&x, &mut a);
        s.rhs(&x, &mut b);
        for k in 0..4 {
            assert_abs_diff_eq!(a[k], b[k], epsilon = 1e-7);
        }
    }
}

#[test]
fn falls_are_outcomes_and_bad_parameters_are_errors() {
    let w = simplest(0.009);
    let mut x = [0.0; 4];
    // far too slow: rocks back and falls backwards
    w.lift(&[0.2, -0.05], &mut x);
    match simulate_stride(&w, &x, false, &StrideOptions::default()).unwrap() {
        StrideOutcome::Failed { mode, .. } => assert_eq!(mode, FailureMode::Fell),
        StrideOutcome::Step(_) => panic!("should fall"),
    }
    assert!(SimplestWalker::new(2.0).is_err());
    assert!(SimplestWalker::new(f64::NAN).is_err());
    assert!(CompassParams::new(0.0, 0.1, 0.7, 0.05, STANDARD_GRAVITY, 0.01).is_err());
    assert!(CompassParams::new(3.0, -0.1, 0.7, 0.05, STANDARD_GRAVITY, 0.01).is_err());
    assert!(CompassParams::new(3.0, 0.1, 0.0, 0.05, STANDARD_GRAVITY, 0.01).is_err());
    assert!(CompassParams::new(3.0, 0.1, 0.7, 0.8, STANDARD_GRAVITY, 0.01).is_err());
    assert!(CompassParams::new(3.0, 0.1, 0.7, 0.05, STANDARD_GRAVITY, -1.6).is_err());
    assert!(StrideOptions::new(0.0, 1e-10, 10.0).is_err());
    assert!(StrideOptions::new(1e-8, -1.0, 10.0).is_err());
    assert!(StrideOptions::new(1e-8, 1e-10, 0.0).is_err());
}
