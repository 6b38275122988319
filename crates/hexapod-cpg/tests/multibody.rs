//! Articulated-body dynamics: pendulum periods (analytic), a double pendulum against its
//! Lagrangian equations, energy conservation of a passive undamped floating mechanism and
//! momentum conservation in flight.

use std::f64::consts::PI;

use hexapod_cpg::{Base, Body, JointKind, JointSpring, Multibody, RigidInertia};
use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};
use phs_core::ode::{Direction, EventFn, FnSystem, Method, NoEvents, Record, SolverOptions, solve};

const G: f64 = hexapod_cpg::STANDARD_GRAVITY;
/// rtol 1e-11 over a few seconds: global errors ~1e-9 relative.
fn opts() -> SolverOptions {
    SolverOptions::new(1e-11, 1e-13).unwrap()
}
/// Period vs the elliptic-integral value: event location is at round-off, the trajectory
/// error at ~1e-9.
const PERIOD_TOL: f64 = 1e-8;
/// Double pendulum: two independent models integrated to 1e-11; 2 s of a moderately
/// non-linear motion amplify errors by < 100.
const DOUBLE_TOL: f64 = 1e-7;
/// Relative energy / momentum drift of DOPRI5 at rtol 1e-11 over 3 s.
const CONSERVATION_TOL: f64 = 1e-8;

fn rod(m: f64, l: f64) -> RigidInertia {
    RigidInertia::rod_down(m, l, 0.01).unwrap()
}

fn hinge_y(parent: usize, at: Vector3<f64>, inertia: RigidInertia) -> Body {
    Body {
        parent,
        kind: JointKind::Revolute,
        axis: Vector3::y_axis(),
        placement: Isometry3::from_parts(Translation3::from(at), UnitQuaternion::identity()),
        inertia,
        spring: JointSpring::default(),
    }
}

/// Complete elliptic integral of the first kind K(k) by the arithmetic–geometric mean.
fn ellip_k(k: f64) -> f64 {
    let (mut a, mut b) = (1.0, (1.0 - k * k).sqrt());
    for _ in 0..30 {
        let (a1, b1) = ((a + b) / 2.0, (a * b).sqrt());
        a = a1;
        b = b1;
    }
    PI / (2.0 * a)
}

#[test]
fn physical_pendulum_period_matches_elliptic_integral() {
    let (m, l) = (0.7, 0.4);
    let inertia = rod(m, l);
    let mb = Multibody::new(
        Base::Fixed,
        vec![hinge_y(0, Vector3::zeros(), inertia)],
        Vector3::new(0.0, 0.0, -G),
    )
    .unwrap();
    let i_pivot = inertia.inertia_com[(1, 1)] + m * (l / 2.0) * (l / 2.0);
    for theta0 in [0.1, 1.0, 2.5] {
        // released from rest: θ̇ crosses zero (falling) at T/2
        let ev = EventFn::new(Direction::Rising, |_t: f64, x: &[f64]| x[1]).non_terminal();
        let sol = solve(Method::Dopri5, &mb, 0.0, &[theta0, 0.0], 3.0, &ev, &opts()).unwrap();
        let t_half = sol.events[0].t;
        let expected = 4.0 * ellip_k((theta0 / 2.0).sin()) * (i_pivot / (m * G * l / 2.0)).sqrt();
        assert!(
            (2.0 * t_half - expected).abs() < PERIOD_TOL * expected,
            "θ0 = {theta0}: {} vs {expected}",
            2.0 * t_half
        );
    }
}

#[test]
fn double_pendulum_matches_lagrange_equations() {
    let (m1, l1, m2, l2) = (1.0, 0.5, 0.6, 0.4);
    let (r1, r2) = (rod(m1, l1), rod(m2, l2));
    let mb = Multibody::new(
        Base::Fixed,
        vec![
            hinge_y(0, Vector3::zeros(), r1),
            hinge_y(1, Vector3::new(0.0, 0.0, -l1), r2),
        ],
        Vector3::new(0.0, 0.0, -G),
    )
    .unwrap();
    let (i1, i2) = (r1.inertia_com[(1, 1)], r2.inertia_com[(1, 1)]);
    let (c1, c2) = (l1 / 2.0, l2 / 2.0);
    // θ1 absolute from the downward vertical, θ2 relative; M θ̈ + C + G = 0
    let lagrange = FnSystem::new(4, move |_t: f64, x: &[f64], dx: &mut [f64]| {
        let (t1, t2, w1, w2) = (x[0], x[1], x[2], x[3]);
        let h = m2 * l1 * c2;
        let m22 = i2 + m2 * c2 * c2;
        let m12 = m22 + h * t2.cos();
        let m11 = i1 + m1 * c1 * c1 + m2 * l1 * l1 + m22 + 2.0 * h * t2.cos();
        let b1 = h * t2.sin() * (2.0 * w1 * w2 + w2 * w2)
            - (m1 * c1 + m2 * l1) * G * t1.sin()
            - m2 * c2 * G * (t1 + t2).sin();
        let b2 = -h * t2.sin() * w1 * w1 - m2 * c2 * G * (t1 + t2).sin();
        let det = m11 * m22 - m12 * m12;
        dx[0] = w1;
        dx[1] = w2;
        dx[2] = (m22 * b1 - m12 * b2) / det;
        dx[3] = (m11 * b2 - m12 * b1) / det;
    });
    let x0 = [1.2, -0.7, 0.3, 1.5];
    let times: Vec<f64> = (1..=20).map(|k| 0.1 * f64::from(k)).collect();
    let o = opts().with_record(Record::Times(times));
    let a = solve(Method::Dopri5, &mb, 0.0, &x0, 2.0, &NoEvents, &o).unwrap();
    let b = solve(Method::Dopri5, &lagrange, 0.0, &x0, 2.0, &NoEvents, &o).unwrap();
    for k in 0..a.len() {
        for j in 0..4 {
            assert!(
                (a.state(k)[j] - b.state(k)[j]).abs() < DOUBLE_TOL,
                "t = {}, component {j}: {} vs {}",
                a.t[k],
                a.state(k)[j],
                b.state(k)[j]
            );
        }
    }
}

/// A floating box with a branched chain of revolute and prismatic joints with springs, every
/// joint axis different; no dampers.
fn spring_mechanism(gravity: f64) -> Multibody {
    let base = RigidInertia::cuboid(3.0, Vector3::new(0.3, 0.2, 0.08), Vector3::zeros()).unwrap();
    let link =
        |parent: usize, kind: JointKind, axis: Vector3<f64>, at: Vector3<f64>, k: f64| Body {
            parent,
            kind,
            axis: nalgebra::Unit::new_normalize(axis),
            placement: Isometry3::from_parts(
                Translation3::from(at),
                UnitQuaternion::from_euler_angles(0.1, -0.2, 0.3),
            ),
            inertia: RigidInertia::new(
                0.2,
                Vector3::new(0.01, -0.02, -0.05),
                Matrix3::from_diagonal(&Vector3::new(2e-4, 3e-4, 1e-4)),
            )
            .unwrap(),
            spring: JointSpring::new(k, 0.0, 0.1).unwrap(),
        };
    Multibody::new(
        Base::Floating(base),
        vec![
            link(
                0,
                JointKind::Revolute,
                Vector3::z(),
                Vector3::new(0.15, 0.1, 0.0),
                2.0,
            ),
            link(
                1,
                JointKind::Revolute,
                Vector3::x(),
                Vector3::new(0.0, 0.05, 0.0),
                3.0,
            ),
            link(
                2,
                JointKind::Prismatic,
                Vector3::new(0.2, 0.1, -1.0),
                Vector3::new(0.0, 0.0, -0.1),
                200.0,
            ),
            link(
                0,
                JointKind::Revolute,
                Vector3::y(),
                Vector3::new(-0.15, -0.1, 0.0),
                1.0,
            ),
            link(
                4,
                JointKind::Prismatic,
                Vector3::new(1.0, 0.0, 0.3),
                Vector3::new(0.0, 0.0, -0.1),
                50.0,
            ),
        ],
        Vector3::new(0.0, 0.0, -gravity),
    )
    .unwrap()
}

fn initial_mechanism_state(mb: &Multibody) -> Vec<f64> {
    let x_wb = Isometry3::from_parts(
        Translation3::new(0.1, -0.2, 1.0),
        UnitQuaternion::from_euler_angles(0.3, 0.2, -0.4),
    );
    let mut x = mb.position(&x_wb, &[0.4, -0.3, 0.02, 0.5, -0.05]);
    x.extend_from_slice(&[0.5, -1.0, 2.0, 0.3, 0.1, -0.4, 3.0, -2.0, 0.5, 1.0, -0.8]);
    x
}

fn total_energy(mb: &Multibody, x: &[f64]) -> f64 {
    let (p, v) = x.split_at(mb.nq());
    let kin = mb.kinematics(p, v);
    mb.kinetic_energy(&kin) + mb.potential_energy(&kin) + mb.spring_energy(p)
}

#[test]
fn passive_undamped_mechanism_conserves_energy() {
    let mb = spring_mechanism(G);
    let x0 = initial_mechanism_state(&mb);
    let e0 = total_energy(&mb, &x0);
    let sol = solve(Method::Dopri5, &mb, 0.0, &x0, 3.0, &NoEvents, &opts()).unwrap();
    let scale = e0.abs().max(1.0);
    let mut max_drift: f64 = 0.0;
    for (_, x) in sol.iter() {
        max_drift = max_drift.max((total_energy(&mb, x) - e0).abs() / scale);
    }
    assert!(max_drift < CONSERVATION_TOL, "energy drift {max_drift:e}");
    // and the motion is not trivial: energy moves between kinetic and spring storage
    let (p, v) = sol.last_state().split_at(mb.nq());
    let ke_end = mb.kinetic_energy(&mb.kinematics(p, v));
    let (p0, v0) = x0.split_at(mb.nq());
    assert!((ke_end - mb.kinetic_energy(&mb.kinematics(p0, v0))).abs() > 1e-3);
}

#[test]
fn momentum_is_conserved_in_flight() {
    // zero gravity: the whole spatial momentum about the world origin is constant
    let mb = spring_mechanism(0.0);
    let x0 = initial_mechanism_state(&mb);
    let sol = solve(Method::Dopri5, &mb, 0.0, &x0, 3.0, &NoEvents, &opts()).unwrap();
    let mom = |x: &[f64]| {
        let (p, v) = x.split_at(mb.nq());
        mb.momentum(&mb.kinematics(p, v))
    };
    let h0 = mom(&x0);
    let scale = h0.norm();
    for (_, x) in sol.iter() {
        assert!((mom(x) - h0).norm() < CONSERVATION_TOL * scale);
    }
    // with gravity the linear momentum grows as m g t and the centre of mass is a parabola
    let mbg = spring_mechanism(G);
    let sol = solve(Method::Dopri5, &mbg, 0.0, &x0, 1.0, &NoEvents, &opts()).unwrap();
    let (p0, v0) = x0.split_at(mbg.nq());
    let kin0 = mbg.kinematics(p0, v0);
    let (p1, v1) = sol.last_state().split_at(mbg.nq());
    let kin1 = mbg.kinematics(p1, v1);
    let m = mbg.total_mass();
    let dp = mbg.momentum(&kin1) - mbg.momentum(&kin0);
    assert!((dp[5] + m * G).abs() < CONSERVATION_TOL * m * G);
    assert!(dp[3].abs() < CONSERVATION_TOL * m * G && dp[4].abs() < CONSERVATION_TOL * m * G);
    let c0 = mbg.center_of_mass(&kin0);
    let c1 = mbg.center_of_mass(&kin1);
    let vc = mbg.momentum(&kin0).fixed_rows::<3>(3) / m;
    let expected = c0.coords + vc - Vector3::new(0.0, 0.0, 0.5 * G);
    assert!((c1.coords - expected).norm() < 1e-8);
}

#[test]
fn invalid_inertia_and_tree_are_typed_errors() {
    assert!(RigidInertia::new(-1.0, Vector3::zeros(), Matrix3::identity()).is_err());
    assert!(
        RigidInertia::new(
            1.0,
            Vector3::zeros(),
            Matrix3::from_diagonal(&Vector3::new(1.0, 0.0, 1.0))
        )
        .is_err()
    );
    let bad = Multibody::new(
        Base::Fixed,
        vec![hinge_y(1, Vector3::zeros(), rod(1.0, 1.0))],
        Vector3::zeros(),
    );
    assert!(matches!(
        bad,
        Err(hexapod_cpg::Error::Model { body: 1, .. })
    ));
    assert!(JointSpring::new(-1.0, 0.0, 0.0).is_err());
}

mod mass_matrix {
    use super::*;
    use nalgebra::{DMatrix, DVector, Vector6};
    use proptest::prelude::*;

    /// Symmetry and energy identities of M⁻¹ assembled column by column from the ABA: round-off
    /// of O(n) 6×6 products on inertias spanning 1e-4…3 (condition ≲ 1e5): 1e-9 relative.
    const MASS_TOL: f64 = 1e-9;
    /// ½ vᵀ M v with M = (M⁻¹)⁻¹: the inversion amplifies round-off by cond(M) ≲ 1e2 here.
    const ENERGY_TOL: f64 = 1e-7;

    fn config() -> ProptestConfig {
        ProptestConfig {
            cases: 32,
            failure_persistence: None,
            rng_algorithm: prop::test_runner::RngAlgorithm::ChaCha,
            rng_seed: prop::test_runner::RngSeed::Fixed(0x4e7a_9a0d),
            ..ProptestConfig::default()
        }
    }

    proptest! {
        #![proptest_config(config())]

        /// With zero velocity and no gravity the ABA maps a unit generalised force to a column
        /// of M⁻¹; M⁻¹ must be symmetric positive definite and ½ vᵀ M v must equal the kinetic
        /// energy Σ ½ vᵢᵀ Iᵢ vᵢ computed from the body twists.
        #[test]
        fn aba_inverse_mass_matrix_is_consistent_with_kinetic_energy(
            q in prop::collection::vec(-1.0..1.0f64, 5),
            v in prop::collection::vec(-2.0..2.0f64, 11),
            euler in prop::collection::vec(-3.0..3.0f64, 3),
        ) {
            let mb = spring_mechanism(0.0);
            let x_wb = Isometry3::from_parts(
                Translation3::new(0.3, 0.1, -0.2),
                UnitQuaternion::from_euler_angles(euler[0], euler[1], euler[2]),
            );
            let mut qs = q.clone();
            qs[2] *= 0.05; // prismatic joints within a few cm
            qs[4] *= 0.05;
            let pos = mb.position(&x_wb, &qs);
            let nv = mb.nv();
            let zero_v = vec![0.0; nv];
            let zero_tau = vec![0.0; mb.joint_count()];
            let mut minv = DMatrix::zeros(nv, nv);
            for j in 0..nv {
                let mut tau = zero_tau.clone();
                let mut f = vec![Vector6::zeros(); mb.joint_count() + 1];
                if j < 6 { f[0][j] = 1.0 } else { tau[j - 6] = 1.0 }
                let mut acc = vec![0.0; nv];
                // the given τ only (no springs, v = 0, g = 0: no bias), so acc = M⁻¹ e_j
                mb.forward_dynamics(&pos, &zero_v, &tau, &f, &mut acc);
                for i in 0..nv { minv[(i, j)] = acc[i]; }
            }
            let asym = (&minv - minv.transpose()).amax();
            prop_assert!(asym < MASS_TOL * minv.amax(), "asymmetry {asym:e}");
            let m = minv.clone().try_inverse().expect("M⁻¹ invertible");
            let ev = nalgebra::SymmetricEigen::new((&m + m.transpose()) * 0.5).eigenvalues;
            prop_assert!(ev.min() > 0.0);
            let vv = DVector::from_vec(v.clone());
            let ke_m = 0.5 * vv.dot(&(&m * &vv));
            let ke = mb.kinetic_energy(&mb.kinematics(&pos, &v));
            prop_assert!((ke_m - ke).abs() < ENERGY_TOL * ke.max(1e-6), "{ke_m} vs {ke}");
        }
    }
}
