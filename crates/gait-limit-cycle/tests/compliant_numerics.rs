//! Numerics of the compliant-contact walker: the analytic (forward-mode autodiff) Jacobian of
//! the integrated right-hand side against central differences, on random states in contact,
//! for rigid and compliant legs and the three tangential laws; and the compact right-hand side
//! against the full-state one.

use gait_limit_cycle::central_difference_jacobian;
use gait_limit_cycle::compliant::{
    CompliantParams, CompliantWalker, ContactSetup, DIM, NQ, TangentialLaw,
};
use nalgebra::DMatrix;
use phs_core::ode::Method;
use proptest::prelude::*;

/// Central differences with step ε^{1/3}·max(|y|, 1) on entries up to ≈ 1e8 (contact stiffness
/// over the foot mass): truncation (h² |f'''|) and round-off (ε |f|/h) leave ≈ 1e-7 of the
/// largest entry of a column; 1e-5 of the column's largest entry leaves margin.
const JACOBIAN_REL_TOL: f64 = 1e-5;
/// The compact and the full right-hand side use the same assembly: equal to round-off.
const RHS_TOL: f64 = 1e-12;

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 48,
        failure_persistence: None,
        rng_seed: prop::test_runner::RngSeed::Fixed(0x5eed_c0de),
        ..ProptestConfig::default()
    }
}

/// Tangential law by index: 0 anchored spring, 1 tanh-regularised Coulomb, 2 algebraic
/// (v/√(v² + ε²)) Coulomb.
fn walker(compliant: bool, law: u8) -> CompliantWalker {
    let mut p = CompliantParams::report_d5_1(0.009).unwrap();
    match law {
        1 => p = p.with_tangential(TangentialLaw::coulomb_default()).unwrap(),
        2 => {
            p = p
                .with_tangential(TangentialLaw::algebraic_coulomb_default())
                .unwrap()
        }
        _ => {}
    }
    if compliant {
        p = p.with_compliant_legs(180.0, 0.15).unwrap();
    }
    CompliantWalker::new(p)
}

/// A full state with both feet penetrating by `z0`, `z1` (m) and the given rates.
fn state(
    w: &CompliantWalker,
    th: f64,
    phi: f64,
    rates: &[f64; 6],
    z: [f64; 2],
    d: [f64; 2],
) -> Vec<f64> {
    let p = w.params();
    let mut x = vec![0.0; DIM];
    let (l_st, l_sw) = if w.compliant_legs() {
        (p.leg_length * 0.99, p.leg_length * 1.005)
    } else {
        (p.leg_length, p.leg_length)
    };
    x[2] = th;
    x[3] = th - phi;
    x[4] = l_st;
    x[5] = l_sw;
    // stance foot centre at (0, r − z0)
    x[0] = -l_st * th.sin();
    x[1] = p.foot_radius - z[0] + l_st * th.cos();
    x[NQ..2 * NQ].copy_from_slice(rates);
    if !w.compliant_legs() {
        x[NQ + 4] = 0.0;
        x[NQ + 5] = 0.0;
    }
    x[12] = d[0];
    x[13] = d[1];
    // swing foot ground chosen so that it penetrates by z1
    let _ = z[1];
    x
}

fn check_jacobian(
    w: &CompliantWalker,
    x: &[f64],
    setup: &ContactSetup,
) -> std::result::Result<(), TestCaseError> {
    let y = w.to_compact(x);
    let n = y.len();
    prop_assert_eq!(n, w.compact_dim());
    let mut ja = DMatrix::zeros(n, n);
    w.compact_jacobian(&y, setup, &mut ja);
    let mut jf = DMatrix::zeros(n, n);
    central_difference_jacobian(|a, b| w.compact_rhs(a, setup, b), &y, &mut jf);
    for j in 0..n {
        let scale = jf.column(j).amax().max(ja.column(j).amax()).max(1.0);
        for i in 0..n {
            prop_assert!(
                (ja[(i, j)] - jf[(i, j)]).abs() <= JACOBIAN_REL_TOL * scale,
                "entry ({}, {}): analytic {} vs central differences {}",
                i,
                j,
                ja[(i, j)],
                jf[(i, j)]
            );
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn analytic_rhs_jacobian_matches_central_differences(
        th in 0.05f64..0.3,
        phi in 0.1f64..0.6,
        rates in prop::array::uniform6(-1.0f64..1.0),
        z0 in 5e-6f64..6e-5,
        z1 in 5e-6f64..6e-5,
        d in prop::array::uniform2(-2e-6f64..2e-6),
        compliant in any::<bool>(),
        law in 0u8..3,
    ) {
        let w = walker(compliant, law);
        let x = state(&w, th, phi, &rates, [z0, z1], d);
        // put the swing foot's ground so that it penetrates by z1 (both contacts active)
        let sw = w.foot(&x, 1, &ContactSetup::BOTH);
        let setup = ContactSetup {
            ground: [0.0, z1 - sw.penetration],
            enabled: [true, true],
        };
        // away from the no-adhesion clip (a kink of the force)
        for i in 0..2 {
            let f = w.foot(&x, i, &setup);
            let c = &w.params().contact;
            prop_assume!((c.stiffness + c.damping * f.penetration_rate).abs() > 0.05 * c.stiffness);
            prop_assume!(f.penetration > 1e-6);
        }
        check_jacobian(&w, &x, &setup)?;
        // one foot in the air: the same law holds with the contact switched off
        let swing_off = ContactSetup { enabled: [true, false], ..setup };
        check_jacobian(&w, &x, &swing_off)?;
    }

    #[test]
    fn compact_rhs_equals_full_rhs(
        th in 0.05f64..0.3,
        phi in 0.1f64..0.6,
        rates in prop::array::uniform6(-1.0f64..1.0),
        z0 in 5e-6f64..6e-5,
        compliant in any::<bool>(),
    ) {
        let w = walker(compliant, 0);
        let x = state(&w, th, phi, &rates, [z0, 0.0], [0.0, 0.0]);
        let y = w.to_compact(&x);
        let mut dy = vec![0.0; y.len()];
        w.compact_rhs(&y, &ContactSetup::BOTH, &mut dy);
        let mut dx = vec![0.0; DIM];
        w.rhs(&x, &ContactSetup::BOTH, &mut dx);
        prop_assert_eq!(w.to_compact(&dx).len(), dy.len());
        for (a, b) in w.to_compact(&dx).iter().zip(&dy) {
            prop_assert!((a - b).abs() <= RHS_TOL * b.abs().max(1.0));
        }
    }
}

/// Map noise of a stride at rtol = atol = 1e-12: the largest deviation of a section
/// coordinate from a local quadratic fit over neighbouring starts, 1.6e-7 (in φ̇⁺; measured
/// at γ = 0.009, the figures `SectionCoords::fd_steps` documents).
const MAP_NOISE: f64 = 1.6e-7;
/// Central-difference error of an entry at the default steps: noise `MAP_NOISE/h_j` plus
/// truncation `h_j² |S'''|/6`, which the steps keep at or below half the noise term, so
/// `2 MAP_NOISE/h_j` bounds both; a relative 1e-3 of the column's largest entry adds margin
/// for the third-derivative estimates behind the steps.
const FD_TRUNCATION_REL: f64 = 1e-3;

/// Central differences of `map` at `z` with steps `steps`.
fn central_differences<M: gait_limit_cycle::PoincareMap + ?Sized>(
    map: &M,
    z: &[f64],
    steps: &[f64],
) -> DMatrix<f64> {
    let image = |v: &[f64]| match map.apply(v, false).unwrap() {
        gait_limit_cycle::MapOutcome::Step { z, .. } => z,
        other => panic!("perturbed stride failed: {other:?}"),
    };
    let n = z.len();
    let mut jac = DMatrix::zeros(n, n);
    let mut zp = z.to_vec();
    for j in 0..n {
        zp[j] = z[j] + steps[j];
        let a = image(&zp);
        zp[j] = z[j] - steps[j];
        let b = image(&zp);
        zp[j] = z[j];
        for i in 0..n {
            jac[(i, j)] = (a[i] - b[i]) / (2.0 * steps[j]);
        }
    }
    jac
}

fn compare_with_fd(js: &DMatrix<f64>, jf: &DMatrix<f64>, steps: &[f64]) {
    for j in 0..js.ncols() {
        let scale = jf.column(j).amax();
        let tol = 2.0 * MAP_NOISE / steps[j] + FD_TRUNCATION_REL * scale;
        for i in 0..js.nrows() {
            assert!(
                (js[(i, j)] - jf[(i, j)]).abs() <= tol,
                "entry ({i}, {j}): sensitivities {} vs central differences {} (tol {tol})",
                js[(i, j)],
                jf[(i, j)]
            );
        }
    }
}

/// The stride-map Jacobian by sensitivities (variational equations, saltation at the contact
/// events, section-time correction) against central finite differences, on the full section
/// map (8 × 8) and the report's reduced map on [θ, θ̇] (2 × 2), at the γ = 0.009 fixed point.
#[test]
fn stride_map_jacobian_by_sensitivities_matches_finite_differences() {
    use gait_limit_cycle::compliant::{CompliantMap, CompliantOptions, SectionCoords};
    use gait_limit_cycle::{MapOutcome, PoincareMap};
    let gamma = 0.009;
    let w = CompliantWalker::new(CompliantParams::report_d5_1(gamma).unwrap());
    let o = CompliantOptions::new(1e-12, 1e-12, Method::Radau5).unwrap();
    // the default gait: rigid seed, 10 strides, Newton to 1e-9 at Radau5 1e-12
    let c = w.gait_at(gamma).unwrap().cycle;
    let z = c.fixed_point.z.clone();
    let steps = SectionCoords { walker: &w }.fd_steps();
    let full = CompliantMap::full(&w, o.clone());
    let MapOutcome::Step {
        jacobian: Some(js), ..
    } = full.apply(&z, true).unwrap()
    else {
        panic!("stride failed")
    };
    let jf = central_differences(&full, &z, &steps);
    compare_with_fd(&js, &jf, &steps);
    let reduced = CompliantMap::reduced(&w, o, z.clone()).unwrap();
    let MapOutcome::Step {
        jacobian: Some(jr), ..
    } = reduced.apply(&z[..2], true).unwrap()
    else {
        panic!("stride failed")
    };
    // the reduced Jacobian is the [θ, θ̇] block of the full one (same strides, same charts)
    for i in 0..2 {
        for j in 0..2 {
            assert!((jr[(i, j)] - js[(i, j)]).abs() <= 1e-9 * js[(i, j)].abs().max(1.0));
        }
    }
    compare_with_fd(
        &jr,
        &central_differences(&reduced, &z[..2], &steps[..2]),
        &steps[..2],
    );
}
