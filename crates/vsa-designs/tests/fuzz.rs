//! Fuzz-style property test: every public constructor and analysis of `vsa-designs` driven with
//! arbitrary values (NaN, ±∞, subnormals, ±0, 1e±308, ordinary numbers), wild design parameters
//! and degenerate user designs (no springs, no internal degrees of freedom, an energy that is not
//! finite). Nothing may panic, every `Ok` value must be finite, and every iteration must return
//! (bounded Newton, bounded decompositions, bounded datasheet grids).
//!
//! Time budget: datasheet grids of at most 4 × 4 points, a few seconds for the whole suite in the
//! test profile on 2 cores.

#![allow(clippy::collapsible_if)] // nested `if let` mirror the order in which values become valid

use nalgebra::{DMatrix, DVector};
use phs_core::PortHamiltonian;
use phs_core::testing::{
    all_finite as finite, deterministic, wild_f64 as wild, wild_magnitude as magnitude, wild_square,
};
use proptest::prelude::*;
use vsa_designs::{
    Antagonistic, Awas, AwasParams, BuiltinDesign, Configuration, DatasheetSpec, Dims, DualScalar,
    Error, LoadParams, QuadraticSpringParams, StiffnessPort, StiffnessPortParams, VsaDesign, VsaUt,
    VsaUtParams, VsaWithLoad, Vsj, datasheet, efficiency_report, equilibrium_position,
    low_discrepancy, m_frame, power_flows, printed, rate_jacobian, velocity_for,
};

/// Deterministic: fixed seed, no persistence files.
fn config(cases: u32) -> ProptestConfig {
    deterministic(cases, 0x05a_de51)
}

/// A user design with `dof` internal degrees of freedom and `springs` springs, a wild spring
/// constant (user designs are not validated by the crate) and optionally an energy that is not
/// defined everywhere (`√s`).
struct User {
    dof: usize,
    springs: usize,
    k: f64,
    sqrt_energy: bool,
}

impl VsaDesign for User {
    fn name(&self) -> &str {
        "user"
    }
    fn dims(&self) -> Dims {
        Dims {
            dof: self.dof,
            springs: self.springs,
        }
    }
    fn kinematics<D: DualScalar>(&self, q: &[D], r: D) -> Vec<D> {
        (0..self.springs)
            .map(|i| match q.get(i % self.dof.max(1)) {
                Some(&qi) => qi * r + D::from(i as f64),
                None => r,
            })
            .collect()
    }
    fn energy<D: DualScalar>(&self, s: &[D]) -> D {
        s.iter().fold(D::from(0.0), |acc, &x| {
            if self.sqrt_energy {
                acc + x.sqrt() * self.k
            } else {
                acc + x * x * (0.5 * self.k)
            }
        })
    }
}

/// Every derived quantity of a design at one configuration: errors allowed, non-finite `Ok`
/// values not.
fn check_design<D: VsaDesign>(
    d: &D,
    c: &Configuration,
    qd: &[f64],
    rd: f64,
    kd: f64,
) -> Result<(), TestCaseError> {
    if let Ok(s) = d.spring_state(c) {
        prop_assert!(finite(s.as_slice()));
        if let Ok((e, m)) = d.effort_and_metric(&s) {
            prop_assert!(finite(e.as_slice()) && finite(m.as_slice()));
        }
    }
    if let Ok((a, b)) = d.jacobians(c) {
        prop_assert!(finite(a.as_slice()) && finite(b.as_slice()));
    }
    if let Ok(ds) = d.dirac_structure(c) {
        prop_assert!(finite(ds.flow_matrix().as_slice()) && finite(ds.effort_matrix().as_slice()));
    }
    for v in [d.force(c), d.stiffness(c), d.stored_energy(c)]
        .into_iter()
        .flatten()
    {
        prop_assert!(v.is_finite());
    }
    if let Ok(e) = d.evaluate(c) {
        for v in [
            e.s.as_slice(),
            e.a.as_slice(),
            e.b.as_slice(),
            e.e_s.as_slice(),
            e.metric.as_slice(),
            e.tau.as_slice(),
            e.force_gradient_q.as_slice(),
            e.stiffness_gradient_q.as_slice(),
            e.output_map_gradient_q.as_slice(),
            e.output_map_gradient_r.as_slice(),
        ] {
            prop_assert!(finite(v));
        }
        prop_assert!(e.energy.is_finite() && e.force.is_finite() && e.stiffness.is_finite());
    }
    let n = d.dims().dof;
    let qdot = DVector::from_iterator(n, qd.iter().copied().cycle().take(n));
    if let Ok(pf) = power_flows(d, c, &qdot) {
        for v in [
            pf.frame.s_b.as_slice(),
            pf.frame.s_b_inv.as_slice(),
            pf.s_dot_q.as_slice(),
            pf.s_dot_q_b.as_slice(),
            pf.dh_b.as_slice(),
        ] {
            prop_assert!(finite(v));
        }
        prop_assert!(finite(&[
            pf.p_c,
            pf.p_parallel,
            pf.p_perp,
            pf.scale,
            pf.split_residual()
        ]));
        prop_assert!(
            finite(pf.frame.b_parallel().as_slice()) && finite(pf.frame.b_perp().as_slice())
        );
        if let Ok(mu) = pf.mu() {
            prop_assert!(mu.is_finite());
        }
    }
    if let Ok(r) = equilibrium_position(d, c) {
        prop_assert!(r.is_finite());
    }
    if let Ok(j) = rate_jacobian(d, c) {
        prop_assert!(finite(j.as_slice()));
    }
    if let Ok(v) = velocity_for(d, c, rd, kd) {
        prop_assert!(finite(v.as_slice()));
    }
    if let Ok(rep) = efficiency_report(d, c) {
        prop_assert!(rep.kernel_basis.iter().all(|v| finite(v)));
        prop_assert!(finite(&rep.stiffness_change_in_kernel));
        prop_assert!(rep.output_map_q_dependence.is_finite());
    }
    Ok(())
}

fn builtin(kind: u8, p1: f64, p2: f64) -> Option<BuiltinDesign> {
    let qp = QuadraticSpringParams {
        spring_constant: p1,
        pulley_radius: p2,
    };
    match kind % 4 {
        0 => VsaUt::new(VsaUtParams {
            spring_constant: p1,
            lever_length: p2,
        })
        .ok()
        .map(BuiltinDesign::VsaUt),
        1 => Awas::new(AwasParams {
            spring_constant: p1,
            rest_state: p2,
        })
        .ok()
        .map(BuiltinDesign::Awas),
        2 => Antagonistic::new(qp).ok().map(BuiltinDesign::Antagonistic),
        _ => Vsj::new(qp).ok().map(BuiltinDesign::Vsj),
    }
}

proptest! {
    #![proptest_config(config(1500))]

    #[test]
    fn scalars_configurations_and_parameters(
        a in wild(), b in wild(), c in wild(), i in any::<usize>(), kind in any::<u8>(),
    ) {
        if let Ok(cf) = Configuration::new(&[a, b], c) {
            prop_assert!(finite(cf.q().as_slice()) && cf.r().is_finite());
            if let Ok(c2) = cf.with_r(a) { prop_assert!(c2.r().is_finite()); }
            if let Ok(c3) = cf.displaced(&DVector::from_vec(vec![c, a]), b) {
                prop_assert!(finite(c3.q().as_slice()) && c3.r().is_finite());
            }
        }
        let u: [f64; 3] = low_discrepancy(i);
        prop_assert!(u.iter().all(|x| (0.0..1.0).contains(x)));
        let _: [f64; 0] = low_discrepancy(i);
        let qp = QuadraticSpringParams { spring_constant: a, pulley_radius: b };
        if let Ok(d) = Antagonistic::new(qp) {
            if let Ok(cf) = d.configuration_at(c, a, b) { prop_assert!(finite(cf.q().as_slice())); }
        }
        if let Ok(d) = Vsj::new(qp) {
            if let Ok(cf) = d.configuration_at(c, a, b) { prop_assert!(finite(cf.q().as_slice())); }
        }
        if let Some(d) = builtin(kind, a, b) {
            if let Ok(cf) = d.sample_configuration([a, b, c]) {
                prop_assert!(finite(cf.q().as_slice()) && cf.r().is_finite());
            }
        }
    }

    #[test]
    fn builtin_designs_anywhere(
        kind in any::<u8>(), p1 in magnitude(), p2 in magnitude(),
        q1 in magnitude(), q2 in magnitude(), r in magnitude(),
        qd in prop::collection::vec(magnitude(), 2), rd in magnitude(), kd in magnitude(),
    ) {
        for d in [builtin(kind, p1, p2), builtin(kind, 1.0, 1.0)].into_iter().flatten() {
            if let Ok(c) = Configuration::new(&[q1, q2], r) {
                check_design(&d, &c, &qd, rd, kd)?;
            }
            // a valid configuration of the sampling box, with wild rates
            if let Ok(c) = d.sample_configuration([0.3, 0.6, 0.2]) {
                check_design(&d, &c, &qd, rd, kd)?;
            }
        }
    }

    #[test]
    fn user_designs_degenerate_shapes(
        dof in 0usize..4, springs in 0usize..4, k in wild(), sqrt_energy in any::<bool>(),
        q in prop::collection::vec(wild(), 3), r in wild(),
        qd in prop::collection::vec(wild(), 1..3), rd in wild(), kd in wild(),
    ) {
        let d = User { dof, springs, k, sqrt_energy };
        if let Ok(c) = Configuration::new(&q[..dof], r) {
            check_design(&d, &c, &qd, rd, kd)?;
        }
    }

    #[test]
    fn m_frame_wild_metric(metric in wild_square(3), b in prop::collection::vec(wild(), 0..4)) {
        let n = metric.nrows();
        let b = if b.is_empty() { DVector::zeros(n) } else { DVector::from_iterator(n, b.iter().copied().cycle().take(n)) };
        if let Ok(f) = m_frame(&metric, &b) {
            prop_assert!(finite(f.s_b.as_slice()) && finite(f.s_b_inv.as_slice()));
            prop_assert!(finite(f.b_parallel().as_slice()) && finite(f.b_perp().as_slice()));
        }
    }

    #[test]
    fn stiffness_port_and_load(k in wild(), m in wild(), n in wild(), t in wild(), x in prop::collection::vec(wild(), 6), u in wild()) {
        if let Ok(port) = StiffnessPort::new(StiffnessPortParams { spring_constant: k, load_mass: m }, move |_t: f64| n) {
            // documented outcome: K = n² k, never NaN for a finite n (+∞ beyond f64::MAX)
            if n.is_finite() { prop_assert!(!port.stiffness(t).is_nan()); }
            if let Ok(d) = port.mtf_at(t) { prop_assert!(finite(d.flow_matrix().as_slice())); }
            if let Ok(d) = port.structure_at(t) { prop_assert!(finite(d.effort_matrix().as_slice())); }
        }
        if let Ok(sys) = VsaWithLoad::new(BuiltinDesign::report_d5_1()[2], LoadParams { mass: m }) {
            // documented outcome: finite for a finite state that does not overflow
            let xv = DVector::from_vec(x.clone());
            let pb = sys.power_balance(&xv, &DVector::from_vec(vec![u, u]));
            if x.iter().chain([&u]).all(|v| v.abs() < 1e10) && m > 1e-10 {
                prop_assert!(pb.residual().is_finite());
            }
        }
    }

    #[test]
    fn printed_formulas_never_panic(a in wild(), b in wild(), c in wild(), d in wild(), e in wild()) {
        // documented outcome: the closed forms are plain arithmetic; finite for finite data
        // away from their poles (q1 = 0, s_i ≤ 0), ±∞/NaN otherwise
        let _ = (printed::vsaut_a(a, b, c, d), printed::vsaut_b(a, b), printed::vsaut_energy(a, b, c, d, e));
        let _ = (printed::awas_s(a, b, c, d), printed::awas_a(a, b, c), printed::awas_b(a, b, c));
        let _ = (printed::quadratic_sb(a, b, c), printed::quadratic_dh_b(a, b, c), printed::vsj_sq_b(a, b, c, d, e, a));
        let _ = printed::stiffness_eq_3_24(&[a, b], &DMatrix::from_element(2, 2, c));
        if [a, b, c, d, e].iter().all(|v| v.abs() < 1e10 && v.abs() > 1e-10) {
            prop_assert!(printed::vsaut_force(a, b, c, d, e.clamp(-1.0, 1.0)).is_finite());
            prop_assert!(printed::antagonistic_stiffness(a, b, c, d).is_finite());
        }
    }
}

proptest! {
    #![proptest_config(config(96))]

    #[test]
    fn datasheet_wild_specs(
        kind in any::<u8>(),
        lo in wild(), hi in wild(), grid in prop_oneof![0usize..5, Just(usize::MAX), Just(1usize << 40)],
        r_guess in wild(), held_load in wild(), max_deflection in wild(),
        presets in 0usize..4, curve_points in 0usize..5, path_points in 0usize..5,
    ) {
        let d = builtin(kind, 1.0, 1.0).expect("normalised preset is valid");
        let spec = DatasheetSpec {
            q_box: vec![(lo, hi), (0.2, 1.0)],
            grid, r_guess, held_load, max_deflection, presets, curve_points, path_points,
        };
        if let Ok(s) = datasheet(&d, &spec) {
            prop_assert!(finite(&[s.stiffness_min, s.stiffness_max, s.max_elastic_energy,
                                  s.stiffness_change.net_energy]));
            prop_assert!(s.stiffness_change.naive_path.is_none_or(f64::is_finite));
            prop_assert!(s.stiffness_change.cheapest_path.is_none_or(f64::is_finite));
            prop_assert!(s.curves.iter().all(|c| c.stiffness.is_finite()
                && c.points.iter().all(|p| p.force.is_finite() && p.deflection.is_finite())));
        }
    }
}

proptest! {
    #![proptest_config(config(64))]

    #[test]
    fn datasheet_of_degenerate_user_designs(
        dof in 0usize..4, springs in 0usize..4, k in wild(), sqrt_energy in any::<bool>(),
        grid in 2usize..4, r_guess in wild(), held_load in wild(),
    ) {
        let d = User { dof, springs, k, sqrt_energy };
        let spec = DatasheetSpec {
            q_box: vec![(0.1, 1.0); dof],
            grid, r_guess, held_load, presets: 2, max_deflection: 0.1, curve_points: 3, path_points: 3,
        };
        if let Ok(s) = datasheet(&d, &spec) {
            prop_assert!(finite(&[s.stiffness_min, s.stiffness_max, s.max_elastic_energy,
                                  s.stiffness_change.net_energy]));
            prop_assert!(s.valid_points >= 1);
        }
    }
}

/// A datasheet whose grid would not fit in memory is a typed error, not an allocation
/// failure or an endless loop (regression: `grid^n` overflowed / was allocated).
#[test]
fn datasheet_huge_grid_is_typed_error() {
    let d = BuiltinDesign::report_d5_1()[2];
    let spec = DatasheetSpec {
        q_box: vec![(0.2, 1.0), (0.2, 1.0)],
        grid: 1 << 40,
        r_guess: 0.0,
        held_load: 0.0,
        presets: 2,
        max_deflection: 0.1,
        curve_points: 3,
        path_points: 2,
    };
    assert!(matches!(datasheet(&d, &spec), Err(Error::TooLarge { .. })));
}

/// Regression: `m_frame` of a design without springs (0 × 0 metric) panicked inside nalgebra
/// ("Unable to compute the symmetric tridiagonal decomposition of an empty matrix").
#[test]
fn m_frame_without_springs_is_typed_error() {
    let r = m_frame(&DMatrix::zeros(0, 0), &DVector::zeros(0));
    assert!(matches!(r, Err(Error::OutputDecoupled { .. })), "{r:?}");
    let d = User {
        dof: 2,
        springs: 0,
        k: 1.0,
        sqrt_energy: false,
    };
    let c = Configuration::new(&[0.5, 0.5], 0.1).expect("finite");
    assert!(power_flows(&d, &c, &DVector::from_vec(vec![1.0, 0.0])).is_err());
}

/// Regression: a subnormal lever arm (AwAS `q1 = 5e-324`) made nalgebra's SVD produce NaN and
/// panic ("Singular value was NaN") inside `velocity_for` / `efficiency_report`.
#[test]
fn subnormal_lever_arm_does_not_panic() {
    let d = BuiltinDesign::report_d5_1()[1];
    let c = Configuration::new(&[5e-324, 0.0], 0.0).expect("finite");
    // K = 2k q1² cos 2α underflows to 0: the inverse problem has no stiffness to work with
    let v = velocity_for(&d, &c, 0.0, 0.0);
    assert!(matches!(v, Err(Error::ZeroStiffness { .. })), "{v:?}");
    // A = q1 [[0, −1], [0, 1]] is below the rank tolerance: rank 0, ker A = ℝ², K unchanged
    let rep = efficiency_report(&d, &c).expect("finite configuration");
    assert_eq!((rep.rank_a, rep.kernel_basis.len()), (0, 2));
    assert!(rep.kernel_basis.iter().all(|v| finite(v)) && !rep.energy_efficient);
}

/// Regression: `power_flows` returned `ṡ_q = A q̇ = ∞` inside `Ok` for a rate near `f64::MAX`.
#[test]
fn overflowing_control_rate_is_typed_error() {
    let d = BuiltinDesign::report_d5_1()[0];
    let c = d.sample_configuration([0.3, 0.6, 0.2]).expect("valid");
    let r = power_flows(&d, &c, &DVector::from_vec(vec![0.0, f64::MAX]));
    assert!(matches!(r, Err(Error::NonFiniteDerived { .. })), "{r:?}");
}

/// Regression (found with 30 000 cases and another seed): `(A, B) = ([1 0 0], −9.07e144)` made
/// phs-core's SVD inside `vsa_hybrid` produce NaN and panic ("Singular value was NaN");
/// `dirac_structure` now flushes entries 80 orders below the largest before handing them over.
#[test]
fn dirac_structure_of_mixed_magnitudes_does_not_panic() {
    let d = User {
        dof: 3,
        springs: 1,
        k: 0.0,
        sqrt_energy: false,
    };
    let c = Configuration::new(&[-9.073314915846835e144, 0.0, 0.0], 1.0).expect("finite");
    // A = [1 0 0] is 145 orders below B and flushed: phs-core then reports the flushed hybrid
    // form as rank deficient (a typed outcome, no panic)
    match d.dirac_structure(&c) {
        Ok(ds) => {
            assert!(finite(ds.flow_matrix().as_slice()) && finite(ds.effort_matrix().as_slice()))
        }
        Err(e) => assert!(matches!(e, Error::Phs(_)), "{e:?}"),
    }
}
