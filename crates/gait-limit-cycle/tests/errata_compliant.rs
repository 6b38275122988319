//! Independent checks of the errata on the compliant-contact walker of report §2.2
//! (`docs/errata/compliant-walker.md`).
//!
//! 1. Static penetration (§2.2.1): a point load settling on the Hunt–Crossley ground, integrated
//!    in time, comes to rest at (M + m) g / K = 3.04·10⁻⁵ m, not 10⁻⁵ m (right only as an order
//!    of magnitude).
//! 2. The damping "maximising the dissipated energy of the impact" (§2.2.1): the closed-form
//!    restitution of the n = 1 Hunt–Crossley impact (a second derivation, checked against a
//!    time integration) decreases monotonically in α v₀ = λ v₀ / K, so the dissipated energy
//!    has no finite maximiser in λ.
//! 3. Table 2.1 at γ = 0.018 (§2.2.2): on the compliant ground, as in the rigid-contact limit,
//!    the period-one cycle beyond the period doubling has a real multiplier below −1
//!    (sensitivity Jacobian confirmed by central differences of the stride map).

use gait_limit_cycle::compliant::{
    CompliantMap, CompliantOptions, CompliantParams, CompliantWalker, HuntCrossley,
};
use gait_limit_cycle::{MapOutcome, PoincareMap, sorted_eigenvalues};
use nalgebra::DMatrix;
use phs_core::ode::Method;

// ---------------------------------------------------------------------------------------------
// 1. Static penetration
// ---------------------------------------------------------------------------------------------

/// Rest penetration of a mass `m` under weight `w` dropped onto the ground `c` from contact at
/// rest, by RK4 in time until the motion has decayed (the Hunt–Crossley damping vanishes at
/// z = 0 but is λ z ≈ 1.6·10³ N·s/m at rest: the settling takes ≈ 10 ms).
fn settle(c: &HuntCrossley, m: f64, w: f64) -> f64 {
    let acc = |z: f64, zd: f64| (w - c.force(z, zd)) / m;
    let (mut z, mut zd) = (0.0_f64, 0.0_f64);
    let h = 1e-7;
    for _ in 0..2_000_000 {
        let k1 = (zd, acc(z, zd));
        let k2 = (
            zd + 0.5 * h * k1.1,
            acc(z + 0.5 * h * k1.0, zd + 0.5 * h * k1.1),
        );
        let k3 = (
            zd + 0.5 * h * k2.1,
            acc(z + 0.5 * h * k2.0, zd + 0.5 * h * k2.1),
        );
        let k4 = (zd + h * k3.1, acc(z + h * k3.0, zd + h * k3.1));
        z += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
        zd += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
    }
    z
}

#[test]
fn static_penetration_is_three_times_the_printed_value() {
    let p = CompliantParams::report_d5_1(0.009).unwrap();
    let stance_load = (p.hip_mass + p.foot_mass) * p.gravity;
    let z = settle(&p.contact, p.hip_mass + p.foot_mass, stance_load);
    // 0.2 s of settling with time constant m/(λ z) ≈ 2 ms: the transient is gone to round-off;
    // RK4 at 1e-7 s is exact to 1e-12 here. 1e-9 relative.
    let derived = (p.hip_mass + p.foot_mass) * p.gravity / 1e6; // (M + m) g / K, K = 10⁶ N/m
    assert!((z - derived).abs() <= 1e-9 * derived, "z = {z:e}");
    // the printed 1e-5 m is 3× too small as a value ...
    assert!(z / 1e-5 > 3.0);
    // ... but right as an order of magnitude: the nearest power of ten of z is 10⁻⁵
    assert_eq!(z.log10().round(), -5.0);
    // the stiffness that gives 1e-5 m under the stance load
    let k_needed = stance_load / 1e-5;
    // 3.04·10⁶ N/m as the erratum states it (3.1 kg · 9.806 65 m/s² / 10⁻⁵ m = 3.0401·10⁶ N/m),
    // to half a unit of its last digit
    assert!((k_needed - 3.04e6).abs() <= 0.005e6);
}

// ---------------------------------------------------------------------------------------------
// 2. No damping maximises the dissipated energy
// ---------------------------------------------------------------------------------------------

/// The restitution by RK4 in time through the impact: a second derivation of the closed form
/// [`HuntCrossley::restitution`].
fn restitution_rk4(c: &HuntCrossley, m: f64, v0: f64) -> f64 {
    let acc = |z: f64, zd: f64| -c.force(z, zd) / m;
    let (mut z, mut zd) = (0.0_f64, v0);
    let h = 2e-8;
    for _ in 0..50_000_000 {
        let k1 = (zd, acc(z, zd));
        let k2 = (
            zd + 0.5 * h * k1.1,
            acc(z + 0.5 * h * k1.0, zd + 0.5 * h * k1.1),
        );
        let k3 = (
            zd + 0.5 * h * k2.1,
            acc(z + 0.5 * h * k2.0, zd + 0.5 * h * k2.1),
        );
        let k4 = (zd + h * k3.1, acc(z + h * k3.0, zd + h * k3.1));
        z += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
        zd += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
        if z <= 0.0 {
            return -zd / v0;
        }
    }
    0.0
}

#[test]
fn hunt_crossley_restitution_decreases_monotonically_with_damping() {
    let m = 3.1;
    let k = 1e6;
    let v0 = 0.3;
    // the closed form against the time integration at three dampings (RK4 at 2e-8 s resolves
    // the ≈ 1-ms impact; the exit time is found to one step, |Δe| ≲ h |z̈|/v₀ ≈ 1e-4), and with
    // the exponent n = 1.5 (the closed form does not depend on n or the mass)
    for (lam, n) in [(1e4, 1.0), (3e5, 1.0), (1e6, 1.0), (3e5, 1.5)] {
        let c = HuntCrossley::new(k, lam, n).unwrap();
        let e_ode = restitution_rk4(&c, m, v0);
        let e_cf = c.restitution(v0).unwrap();
        assert!(
            (e_ode - e_cf).abs() < 1e-3,
            "λ = {lam}, n = {n}: {e_ode} vs {e_cf}"
        );
    }
    let restitution = |x: f64| {
        HuntCrossley::new(k, x * k / v0, 1.0)
            .unwrap()
            .restitution(v0)
            .unwrap()
    };
    // the small-damping limit of the closed form: e ≈ 1 − (2/3) x (Hunt & Crossley 1975)
    let x = 1e-4;
    assert!((1.0 - restitution(x) - 2.0 / 3.0 * x).abs() < 1e-2 * x);
    // monotone over x = α v₀ ∈ [1e-4, 1e4]: the dissipated fraction 1 − e² only grows, so no
    // finite λ maximises it; at the report's λ (x = 15.6) almost all of the energy is lost
    let xs: Vec<f64> = (0..=80)
        .map(|i| 10f64.powf(-4.0 + 0.1 * i as f64))
        .collect();
    let es: Vec<f64> = xs.iter().map(|&x| restitution(x)).collect();
    for w in es.windows(2) {
        assert!(w[1] < w[0], "restitution not decreasing: {w:?}");
    }
    let report = HuntCrossley::report_d5_1();
    let loss_report = report.impact_dissipated_fraction(v0).unwrap();
    let more = HuntCrossley::new(1e6, 5.2e8, 1.0).unwrap();
    let loss_more = more.impact_dissipated_fraction(v0).unwrap();
    assert!(loss_report > 0.99 && loss_more > loss_report);
    // no damping: elastic; bad velocities are typed errors
    assert_eq!(
        HuntCrossley::new(k, 0.0, 1.0)
            .unwrap()
            .restitution(v0)
            .unwrap(),
        1.0
    );
    assert!(report.restitution(0.0).is_err() && report.restitution(f64::NAN).is_err());
    // a law built field by field is validated again
    let hand = HuntCrossley {
        damping: -1.0,
        ..report
    };
    assert!(matches!(
        hand.restitution(v0),
        Err(gait_limit_cycle::Error::Negative { .. })
    ));
}

// ---------------------------------------------------------------------------------------------
// 3. Table 2.1 at γ = 0.018
// ---------------------------------------------------------------------------------------------

/// Central-difference step of the 8-D section map: 1e-6 in every coordinate scaled by
/// max(|z|, 1e-4) (the contact coordinates are ≈ 1e-5…1e-1).
const FD_REL_STEP: f64 = 1e-6;
/// Agreement of the dominant multiplier by central differences with the sensitivity one:
/// truncation h² ≈ 1e-12 and map noise 1e-12/h ≈ 1e-6 per entry; 1e-3 is generous.
const MULTIPLIER_TOL: f64 = 1e-3;

#[test]
fn period_one_cycle_at_0_018_is_unstable_on_the_compliant_ground() {
    let gamma = 0.018;
    let w = CompliantWalker::new(CompliantParams::report_d5_1(gamma).unwrap());
    let opts = CompliantOptions::new(1e-12, 1e-12, Method::Radau5).unwrap();
    // the default gait: rigid seed, 10 strides, Newton to 1e-9 at Radau5 1e-12
    let c = w.gait_at(gamma).unwrap().cycle;
    let lead = c.fixed_point.eigenvalues[0];
    assert!(lead.im.abs() < 1e-9 && lead.re < -1.0, "λ₁ = {lead}");
    // central differences of the full section map
    let map = CompliantMap::full(&w, opts);
    let z = &c.fixed_point.z;
    let n = z.len();
    let mut jac = DMatrix::zeros(n, n);
    for j in 0..n {
        let h = FD_REL_STEP * z[j].abs().max(1e-4);
        let eval = |s: f64| {
            let mut zz = z.clone();
            zz[j] += s * h;
            match map.apply(&zz, false).unwrap() {
                MapOutcome::Step { z, .. } => z,
                MapOutcome::Failed { mode } => panic!("stride failed: {mode:?}"),
            }
        };
        let (p, m) = (eval(1.0), eval(-1.0));
        for i in 0..n {
            jac[(i, j)] = (p[i] - m[i]) / (2.0 * h);
        }
    }
    let fd = sorted_eigenvalues(&jac)[0];
    assert!(
        (fd - lead).norm() < MULTIPLIER_TOL,
        "FD {fd} vs sensitivity {lead}"
    );
    // the printed −0.5177 is not a multiplier of this period-one cycle
    assert!(
        c.fixed_point
            .eigenvalues
            .iter()
            .all(|l| (l - nalgebra::Complex::new(-0.5177, 0.0)).norm() > 0.05)
    );
}
