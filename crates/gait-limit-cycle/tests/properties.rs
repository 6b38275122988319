//! Property tests (fixed seed): laws of the impact map and of the saltation sensitivities on
//! random pre-impact states, and synthetic maps for the bifurcation detectors.

use gait_limit_cycle::{
    BifurcationKind, CompassParams, CompassWalker, ContinuationOptions, HybridSystem, Iterated,
    MapOutcome, PeriodOptions, Periodicity, PoincareMap, Result, SimplestWalker, StrideOptions,
    StrideOutcome, continue_branch, detect_period, saltation, simulate_stride,
};
use nalgebra::DMatrix;
use phs_core::STANDARD_GRAVITY;
use proptest::prelude::*;

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 48,
        failure_persistence: None,
        rng_algorithm: prop::test_runner::RngAlgorithm::ChaCha,
        rng_seed: prop::test_runner::RngSeed::Fixed(0x6a17_c1c1),
        ..ProptestConfig::default()
    }
}

/// Round-off of 2×2 solves on O(1) numbers (momenta up to ≈ 10 kg·m²/s).
const MOMENTUM_TOL: f64 = 1e-11;
/// Sensitivity vs central differences of a full stride (h = 1e-6 on O(1) states, integration
/// error 1e-12): ≈ 1e-6 · |S'''| with entries up to ≈ 10.
const SENSITIVITY_TOL: f64 = 2e-4;

proptest! {
    #![proptest_config(config())]

    /// Angular momentum about the new contact point is conserved by the plastic heel strike,
    /// for any masses, radius, configuration (also off φ = 2θ, as after a step-down).
    #[test]
    fn heel_strike_conserves_momentum(
        hip in 0.5..10.0f64, foot in 0.01..2.0f64, len in 0.3..1.5f64, rad in 0.0..0.2f64,
        th in -0.4..-0.05f64, dphi in -0.1..0.1f64, thd in -3.0..-0.1f64, phd in -2.0..2.0f64,
    ) {
        let c = CompassWalker::new(CompassParams::new(hip, foot, len, rad, STANDARD_GRAVITY, 0.01).unwrap());
        let x = [th, 2.0 * th + dphi, thd, phd];
        let before = c.angular_momentum_about(&x, c.swing_contact_point(&x));
        let mut xp = [0.0; 4];
        c.reset(0, &x, &mut xp);
        let after = c.angular_momentum_about(&xp, [-rad * xp[0], 0.0]);
        prop_assert!((before - after).abs() <= MOMENTUM_TOL * before.abs().max(1.0));
        prop_assert!((xp[0] - (x[0] - x[1])).abs() < 1e-15 && (xp[1] + x[1]).abs() < 1e-15);
        // kinetic energy cannot increase in a plastic impact
        prop_assert!(c.kinetic_energy(&xp) <= c.kinetic_energy(&x) * (1.0 + 1e-12));
    }

    /// ∂x⁺/∂x₀ of a stride (variational equations + saltation) equals central differences,
    /// from random starts near the simplest walker's gait.
    #[test]
    fn stride_sensitivity_matches_finite_differences(
        gamma in 0.002..0.014f64, dth in -0.01..0.01f64, dthd in -0.01..0.01f64,
    ) {
        let w = SimplestWalker::garcia_1998(gamma).unwrap();
        let s = w.seed();
        let mut x0 = [0.0; 4];
        gait_limit_cycle::SectionChart::lift(&w, &[s[0] + dth, s[1] + dthd], &mut x0);
        let opts = StrideOptions::new(1e-12, 1e-12, 20.0).unwrap();
        let StrideOutcome::Step(st) = simulate_stride(&w, &x0, true, &opts).unwrap() else {
            return Ok(());
        };
        let sens = st.sensitivity.unwrap();
        let h = 1e-6;
        for j in 0..4 {
            let (mut a, mut b) = (x0, x0);
            a[j] += h;
            b[j] -= h;
            let (Some(pa), Some(pb)) = (
                simulate_stride(&w, &a, false, &opts).unwrap().step(),
                simulate_stride(&w, &b, false, &opts).unwrap().step(),
            ) else { return Ok(()); };
            for i in 0..4 {
                let fd = (pa.x_plus[i] - pb.x_plus[i]) / (2.0 * h);
                prop_assert!((fd - sens[(i, j)]).abs() <= SENSITIVITY_TOL * (1.0 + sens[(i, j)].abs()),
                    "entry ({i},{j}): fd {fd} vs {}", sens[(i, j)]);
            }
        }
    }
}

#[test]
fn saltation_projects_the_flow_direction_away() {
    // (I − f ∇gᵀ/(∇g·f)) f = 0, so DS annihilates time shifts along the flow.
    let w = SimplestWalker::garcia_1998(0.009).unwrap();
    let x = [-0.2, -0.4, -0.22, 0.01];
    let s = saltation(&w, 0, &x).unwrap();
    let mut f = [0.0; 4];
    gait_limit_cycle::Autonomous::rhs(&w, &x, &mut f);
    let mut dr = DMatrix::zeros(4, 4);
    w.reset_jacobian(0, &x, &mut dr);
    let fv = nalgebra::DVector::from_column_slice(&f);
    assert!((&s * &fv).amax() < 1e-12);
}

/// A 1-D map family for the detectors: `S(z) = μ z (1 − z)` (flip at μ = 3, period 2 after)
/// and `S(z) = z + (1 − μ) − z²` (fold at μ = 1).
struct Logistic(f64);
struct Fold(f64);

impl PoincareMap for Logistic {
    fn dim(&self) -> usize {
        1
    }
    fn apply(&self, z: &[f64], jacobian: bool) -> Result<MapOutcome> {
        let m = self.0;
        Ok(MapOutcome::Step {
            z: vec![m * z[0] * (1.0 - z[0])],
            duration: 1.0,
            jacobian: jacobian.then(|| DMatrix::from_element(1, 1, m * (1.0 - 2.0 * z[0]))),
        })
    }
}

impl PoincareMap for Fold {
    fn dim(&self) -> usize {
        1
    }
    fn apply(&self, z: &[f64], jacobian: bool) -> Result<MapOutcome> {
        Ok(MapOutcome::Step {
            z: vec![z[0] + (1.0 - self.0) - z[0] * z[0]],
            duration: 1.0,
            jacobian: jacobian.then(|| DMatrix::from_element(1, 1, 1.0 - 2.0 * z[0])),
        })
    }
}

#[test]
fn continuation_detects_flip_and_fold() {
    let opts = ContinuationOptions {
        step: 0.01,
        ..ContinuationOptions::default()
    };
    let b = continue_branch(|m| Ok(Logistic(m)), 2.5, 3.2, &[0.6], 1, &opts).unwrap();
    let flip = b.bifurcations[0];
    assert_eq!(flip.kind, BifurcationKind::PeriodDoubling);
    // multiplier 2 − μ is linear in μ: interpolation is exact
    assert!((flip.parameter - 3.0).abs() < 1e-9, "{flip:?}");
    let b = continue_branch(|m| Ok(Fold(m)), 0.0, 1.5, &[1.0], 1, &opts).unwrap();
    let fold = b.bifurcations.last().unwrap();
    assert_eq!(fold.kind, BifurcationKind::Fold);
    assert!((fold.parameter - 1.0).abs() < 1e-3, "{fold:?}");
}

#[test]
fn period_two_is_detected_and_iterated_map_has_it_as_fixed_point() {
    let m = Logistic(3.2);
    match detect_period(
        &m,
        &[0.3],
        &PeriodOptions {
            transient: 500,
            record: 20,
            max_period: 8,
            tol: 1e-10,
        },
    )
    .unwrap()
    {
        Periodicity::Period { p, points } => {
            assert_eq!(p, 2);
            // analytic 2-cycle of the logistic map
            let r = 3.2_f64;
            let disc = ((r + 1.0) * (r - 3.0)).sqrt();
            let lo = (r + 1.0 - disc) / (2.0 * r);
            let mut got: Vec<f64> = points.iter().map(|p| p[0]).collect();
            got.sort_by(f64::total_cmp);
            assert!((got[0] - lo).abs() < 1e-10);
        }
        other => panic!("{other:?}"),
    }
    let it = Iterated { map: &m, p: 2 };
    let fp = gait_limit_cycle::find_fixed_point(&it, &[0.5], &Default::default()).unwrap();
    assert!(fp.is_stable());
}
