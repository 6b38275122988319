//! Walking speed of both walkers against the energy ledger, the default integrator of the
//! compliant walker, and the algebraic regularisation of the Coulomb law.
//!
//! On a periodic gait every mass of the walker (hip M, two feet m) advances along the slope by
//! the same distance d per stride, so the work of gravity per stride is
//! `W_g = (M + 2m) g sin γ · d`. The ledger fixes the same work independently: the energy
//! the gait loses per stride (ground dissipation D_n, leg dampers D_leg, tangential work −W_t;
//! the kinetic-energy loss of the heel strike for rigid contact). The speed is d / T; the chord
//! between the foot centres misses the roll of the arc feet (≈ 2 r θ*, r/L ≈ 7 %).

use gait_limit_cycle::compliant::{
    CompliantOptions, CompliantOutcome, CompliantParams, CompliantWalker, GaitOptions,
    SectionCoords, TangentialLaw, seed_from_rigid,
};
use gait_limit_cycle::{
    CompassWalker, FixedPointOptions, SectionChart, StrideMap, StrideOptions, StrideOutcome,
    find_fixed_point, simulate_stride,
};
use phs_core::ode::Method;

/// Ledger and gravity work agree on a periodic gait to the fixed point's residual (≤ 1e-9 in
/// the state) and the ledger quadrature (≈ 1e-10 of D_n on the cycle): 1e-6 relative.
const LEDGER_SPEED_REL_TOL: f64 = 1e-6;
/// The chord misses the roll, r θ*/(L sin θ*) ≈ r/L = 7 % of the advance: a definition that
/// omits it must be off by more than 5 %.
const CHORD_SHORTFALL_MIN: f64 = 0.05;
/// Fixed-point residual of the compliant cycles (the chapter's Newton tolerance).
const FP_TOL: f64 = 1e-9;
/// Upper bound on the Radau5 steps of one regularised-Coulomb stride at rtol = atol = 1e-10:
/// 10⁴, one hundredth of the ≈ 10⁶ steps an explicit method needs. An L-stable method's step
/// is limited by accuracy only; a 5th-order method at 1e-10 over a 0.4-s stride with ≈ 10
/// restarts at contact kinks needs a few hundred to a few thousand steps. A step count near the
/// explicit one would mean the stiff contact bounds the step again.
const RADAU_COULOMB_MAX_STEPS: usize = 10_000;

fn opts() -> CompliantOptions {
    CompliantOptions::new(1e-12, 1e-12, Method::Radau5).unwrap()
}

fn rigid_fixed_point(gamma: f64) -> gait_limit_cycle::FixedPoint {
    let rw = CompassWalker::report_d5_1(gamma).unwrap();
    let map = StrideMap::new(&rw, StrideOptions::default());
    find_fixed_point(&map, &rw.seed(), &FixedPointOptions::default()).unwrap()
}

fn compliant_cycle(
    p: CompliantParams,
) -> (CompliantWalker, gait_limit_cycle::compliant::CompliantCycle) {
    let w = CompliantWalker::new(p);
    let rigid = rigid_fixed_point(p.slope_rad);
    let c = w
        .gait_from(
            &seed_from_rigid(&w, &rigid.z),
            &GaitOptions {
                transient: 10,
                tol: FP_TOL,
                integrator: opts(),
            },
        )
        .map(|g| g.cycle)
        .unwrap();
    (w, c)
}

#[test]
fn compliant_speed_is_hip_advance_and_matches_the_energy_ledger() {
    let gamma = 0.009;
    for p in [
        CompliantParams::report_d5_1(gamma).unwrap(),
        CompliantParams::report_d5_1(gamma)
            .unwrap()
            .with_tangential(TangentialLaw::coulomb_default())
            .unwrap(),
        CompliantParams::report_d5_1(gamma)
            .unwrap()
            .with_compliant_legs(180.0, 0.15)
            .unwrap(),
    ] {
        let (_, c) = compliant_cycle(p);
        let s = &c.stride;
        let l = s.ledger;
        let weight_slope = p.total_mass() * p.gravity * p.slope_rad.sin();
        // the ledger's own work of gravity: V_g difference of all three masses
        let from_advance = weight_slope * s.hip_advance;
        assert!(
            (l.work_gravity - from_advance).abs() <= LEDGER_SPEED_REL_TOL * from_advance,
            "W_g {} vs (M+2m) g sin γ d {}",
            l.work_gravity,
            from_advance
        );
        // energy lost per stride, from the ledger alone (no positions)
        let lost = l.dissipated_normal + l.dissipated_leg - l.work_tangential;
        let d_ledger = lost / weight_slope;
        let rel = (d_ledger - s.hip_advance).abs() / s.hip_advance;
        assert!(
            rel <= LEDGER_SPEED_REL_TOL,
            "advance from ledger {d_ledger} vs hip {} (rel {rel:.2e})",
            s.hip_advance
        );
        eprintln!(
            "compliant: advance {:.9} m, from ledger {d_ledger:.9} m (rel {rel:.2e}), chord {:.9} m, speed {:.6} m/s",
            s.hip_advance,
            s.step_length,
            s.speed()
        );
        assert!((s.speed() - s.hip_advance / s.duration).abs() <= 1e-15);
        // the chord between the foot centres is short by the roll
        let shortfall = 1.0 - s.step_length / s.hip_advance;
        assert!(
            shortfall > CHORD_SHORTFALL_MIN,
            "chord shortfall {shortfall}"
        );
        let theta = c.fixed_point.z[0];
        let roll = s.hip_advance - s.step_length;
        // roll ≈ 2 r θ* (the stance foot rolls through 2θ*; 5 % for the penetration and the
        // leg compression, which change the rolling radius and the chord)
        assert!(
            (roll - 2.0 * p.foot_radius * theta).abs() <= 0.05 * roll,
            "roll {roll} vs 2 r θ* {}",
            2.0 * p.foot_radius * theta
        );
    }
}

#[test]
fn rigid_speed_is_hip_advance_and_matches_the_impact_loss() {
    for gamma in [0.009, 0.012] {
        let w = CompassWalker::report_d5_1(gamma).unwrap();
        let fp = rigid_fixed_point(gamma);
        let mut x = [0.0; 4];
        w.lift(&fp.z, &mut x);
        let StrideOutcome::Step(s) =
            simulate_stride(&w, &x, false, &StrideOptions::default()).unwrap()
        else {
            panic!("stride failed")
        };
        let p = w.params();
        let weight_slope = (p.hip_mass + 2.0 * p.foot_mass) * p.gravity * p.slope_rad.sin();
        let loss = w.kinetic_energy(&s.x_minus) - w.kinetic_energy(&s.x_plus);
        let d = w.hip_advance(&x, &s.x_minus);
        let rel = (loss / weight_slope - d).abs() / d;
        eprintln!("rigid γ = {gamma}: advance {d:.9} m, rel {rel:.2e}");
        assert!(rel <= LEDGER_SPEED_REL_TOL, "γ = {gamma}: rel {rel:.2e}");
        // symmetric gait: d = 2 L sin θ* + 2 r θ*
        let th = fp.z[0].abs();
        let d_formula = 2.0 * p.leg_length * th.sin() + 2.0 * p.foot_radius * th;
        assert!((d - d_formula).abs() <= 1e-6 * d, "{d} vs {d_formula}");
        let shortfall = 1.0 - w.step_length(&s.x_minus) / d;
        assert!(
            shortfall > CHORD_SHORTFALL_MIN,
            "chord shortfall {shortfall}"
        );
    }
}

#[test]
fn default_integrator_is_radau5_and_bounds_a_coulomb_stride() {
    let d = CompliantOptions::default();
    assert_eq!(d.integrator, Method::Radau5);
    let gamma = 0.009;
    let p = CompliantParams::report_d5_1(gamma)
        .unwrap()
        .with_tangential(TangentialLaw::coulomb_default())
        .unwrap();
    let (w, c) = compliant_cycle(p);
    let start = SectionCoords { walker: &w }.lift(&c.fixed_point.z);
    let CompliantOutcome::Step(s) = w.stride(&start, &d).unwrap() else {
        panic!("stride failed")
    };
    eprintln!("Radau5 steps of a Coulomb stride: {}", s.steps);
    assert!(
        s.steps <= RADAU_COULOMB_MAX_STEPS,
        "{} Radau5 steps",
        s.steps
    );
    // the stride is the cycle's: same duration to the tolerance difference (1e-10 vs 1e-12)
    assert!((s.duration - c.stride.duration).abs() < 1e-6);
    // why: the explicit method's step is bounded by the stiff friction law, not by accuracy
    let explicit = CompliantOptions::new(1e-10, 1e-10, Method::Dopri5).unwrap();
    let CompliantOutcome::Step(sx) = w.stride(&start, &explicit).unwrap() else {
        panic!("Dopri5 stride failed")
    };
    eprintln!("Dopri5 steps of the same stride: {}", sx.steps);
    assert!(
        sx.steps > 100 * s.steps,
        "Dopri5 {} vs Radau5 {} steps",
        sx.steps,
        s.steps
    );
}

#[test]
fn algebraic_coulomb_law_is_a_regularised_sign() {
    let tanh = TangentialLaw::coulomb_default();
    let alg = TangentialLaw::algebraic_coulomb_default();
    let v_eps = 1e-4;
    for &v in &[-1.0, -1e-3, -1e-4, -1e-6, 0.0, 1e-6, 1e-4, 1e-3, 1.0] {
        let (mu, s) = alg.coulomb_sign(v).unwrap();
        assert_eq!(mu, 1.0);
        // odd, bounded by 1 in modulus, the exact formula
        assert!(s.abs() < 1.0 || (v.abs() > 0.0 && (s.abs() - 1.0).abs() < 1e-15));
        assert!((s - v / (v * v + v_eps * v_eps).sqrt()).abs() <= 1e-15);
        assert_eq!(alg.coulomb_sign(-v).unwrap().1, -s);
    }
    // same slope at v = 0 as tanh: s'(0) = 1/v_ε (central difference, h = 1e-9 v_ε, exact to
    // O(h²/v_ε²) = 1e-18 relative plus round-off ε/h·v_ε ≈ 1e-7)
    let h = 1e-13;
    let slope = |law: TangentialLaw| {
        (law.coulomb_sign(h).unwrap().1 - law.coulomb_sign(-h).unwrap().1) / (2.0 * h)
    };
    assert!((slope(alg) * v_eps - 1.0).abs() < 1e-6);
    assert!((slope(tanh) * v_eps - 1.0).abs() < 1e-6);
    // algebraic approach to saturation: 1 − s(v) ≈ v_ε²/(2 v²) at v = 100 v_ε (tanh: e^{-200})
    let v = 100.0 * v_eps;
    let gap = 1.0 - alg.coulomb_sign(v).unwrap().1;
    assert!((gap / (v_eps * v_eps / (2.0 * v * v)) - 1.0).abs() < 1e-3);
    assert!(1.0 - tanh.coulomb_sign(v).unwrap().1 < 1e-15);
    assert!(
        CompliantParams::report_d5_1(0.009)
            .unwrap()
            .with_tangential(TangentialLaw::AlgebraicCoulomb {
                mu: 1.0,
                v_eps: 0.0
            })
            .is_err()
    );
}

#[test]
fn algebraic_coulomb_walker_closes_its_ledger_and_matches_the_tanh_gait() {
    let gamma = 0.009;
    let base = CompliantParams::report_d5_1(gamma).unwrap();
    let (_, ct) = compliant_cycle(
        base.with_tangential(TangentialLaw::coulomb_default())
            .unwrap(),
    );
    let (_, ca) = compliant_cycle(
        base.with_tangential(TangentialLaw::algebraic_coulomb_default())
            .unwrap(),
    );
    let l = ca.stride.ledger;
    let scale = l.dissipated_normal;
    // ledger closure on the cycle (the ledger test's 1e-5 of D_n)
    assert!(l.mechanical_residual().abs() < 1e-5 * scale, "{l:?}");
    assert!(l.contact_residual().abs() < 1e-5 * scale, "{l:?}");
    // both regularisations hold the foot (slip ≪ step): the gaits agree to the slip scale,
    // 1e-4 relative in speed and period (the slip per step is ≈ 1e-6 of the step)
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    assert!(rel(ca.stride.speed(), ct.stride.speed()) < 1e-4);
    assert!(rel(ca.stride.duration, ct.stride.duration) < 1e-4);
    assert!(ca.stride.max_slip < 1e-4);
}
