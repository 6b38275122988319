//! Laws of the joint-space API of `Multibody` on seeded random states of the three hexapod
//! concepts, of a floating branched tree with rotated joint frames and of a fixed-base
//! chain: M(q) symmetric positive definite; RNEA inverts the ABA; CRBA + bias = RNEA;
//! ½ vᵀ M v = Σ ½ Vᵢᵀ Iᵢ Vᵢ; Jacobians against the recursive kinematics and finite
//! differences of frame poses; g(q) against the gradient of the potential; the power balance
//! dE/dt = vᵀ τ; the hexapod's force accessors against its right-hand side; typed size errors.

use hexapod_cpg::{
    Base, Body, Error, Expressed, Hexapod, JointKind, JointRole, JointSpring, LEG_COUNT, Leg,
    LegConcept, Multibody, RigidInertia,
};
use nalgebra::{
    DMatrix, DVector, Isometry3, Matrix3, Point3, Translation3, Unit, UnitQuaternion, Vector3,
    Vector6,
};
use phs_core::ode::OdeSystem;

/// Random states per model and law.
const STATES: usize = 20;

/// Identities between two O(n) recursions over the same tree (RNEA after ABA, CRBA·v̇ + bias
/// against RNEA, ½ vᵀMv against Σ ½ VᵀIV): a few hundred flops per entry on quantities
/// scaled by their magnitude, so round-off of ~1e-16 times a growth ≲ 1e3 (the masses span
/// 2 g…2.4 kg, the rotational inertias 3e-8…1e-2 kg·m²): 1e-12 of the scale.
const RECURSION_TOL: f64 = 1e-12;
/// A Jacobian times v against the recursive kinematics (the same twists by two summation
/// orders): round-off only.
const JACOBIAN_TOL: f64 = 1e-12;
/// Central differences with step H: truncation H²·|f'''| ≲ 1e-9 relative for motions of
/// O(1) rad and m (after Richardson's extrapolation where accelerations are large), round-off
/// eps·|f|/H ≲ 1e-10: 1e-7 relative leaves a margin of ≥ 10 (largest measured: 2e-8).
const FD_TOL: f64 = 1e-7;
/// Step of the central differences (s along the velocity direction).
const H: f64 = 1e-5;

/// The workspace's seeded generator (uniform numbers in [−1, 1) by `symmetric`).
use phs_core::rng::SeededRng as Rng;

fn hexapod(concept: LegConcept) -> Hexapod {
    Hexapod::preset(concept).unwrap()
}

/// A floating box with a branched chain of revolute and prismatic joints whose frames are
/// rotated and whose axes are oblique, bodies with offset centres of mass.
fn oblique_tree(base: bool) -> Multibody {
    let link = |parent: usize, kind: JointKind, axis: Vector3<f64>, at: Vector3<f64>| Body {
        parent,
        kind,
        axis: Unit::new_normalize(axis),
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
        spring: JointSpring::new(2.0, 0.0, 0.1).unwrap(),
    };
    let base = if base {
        Base::Floating(
            RigidInertia::cuboid(
                3.0,
                Vector3::new(0.3, 0.2, 0.08),
                Vector3::new(0.01, 0.0, 0.0),
            )
            .unwrap(),
        )
    } else {
        Base::Fixed
    };
    Multibody::new(
        base,
        vec![
            link(
                0,
                JointKind::Revolute,
                Vector3::z(),
                Vector3::new(0.15, 0.1, 0.0),
            ),
            link(
                1,
                JointKind::Revolute,
                Vector3::new(1.0, 0.2, 0.0),
                Vector3::new(0.0, 0.05, 0.0),
            ),
            link(
                2,
                JointKind::Prismatic,
                Vector3::new(0.2, 0.1, -1.0),
                Vector3::new(0.0, 0.0, -0.1),
            ),
            link(
                0,
                JointKind::Revolute,
                Vector3::y(),
                Vector3::new(-0.15, -0.1, 0.0),
            ),
            link(
                4,
                JointKind::Prismatic,
                Vector3::new(1.0, 0.0, 0.3),
                Vector3::new(0.0, 0.0, -0.1),
            ),
            link(
                5,
                JointKind::Revolute,
                Vector3::new(0.3, -0.5, 1.0),
                Vector3::new(0.05, 0.0, -0.1),
            ),
        ],
        Vector3::new(0.0, 0.0, -hexapod_cpg::STANDARD_GRAVITY),
    )
    .unwrap()
}

/// The models under test, by name.
fn models() -> Vec<(String, Multibody)> {
    let mut m: Vec<(String, Multibody)> = LegConcept::ALL
        .iter()
        .map(|&c| {
            (
                format!("concept {}", c.number()),
                hexapod(c).multibody().clone(),
            )
        })
        .collect();
    m.push(("oblique floating tree".into(), oblique_tree(true)));
    m.push(("oblique fixed tree".into(), oblique_tree(false)));
    m
}

/// A random configuration and velocity: base anywhere within 1 m in any orientation,
/// revolute joints within ±0.6 rad, prismatic ones within ±2 cm; velocities of O(1).
fn random_state(mb: &Multibody, rng: &mut Rng) -> (Vec<f64>, Vec<f64>) {
    let q: Vec<f64> = mb
        .bodies()
        .iter()
        .map(|b| match b.kind {
            JointKind::Revolute => 0.6 * rng.symmetric(),
            JointKind::Prismatic => 0.02 * rng.symmetric(),
        })
        .collect();
    let axis = Vector3::new(rng.symmetric(), rng.symmetric(), rng.symmetric());
    let x_wb = Isometry3::from_parts(
        Translation3::new(rng.symmetric(), rng.symmetric(), rng.symmetric()),
        UnitQuaternion::from_scaled_axis(axis * 3.0),
    );
    let pos = mb.position(&x_wb, &q);
    let vel = rng.symmetric_vec(mb.nv(), 2.0);
    (pos, vel)
}

fn amax(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

fn random_wrenches(mb: &Multibody, rng: &mut Rng) -> Vec<Vector6<f64>> {
    (0..mb.body_count())
        .map(|_| Vector6::from_column_slice(&rng.symmetric_vec(6, 1.0)))
        .collect()
}

#[test]
fn mass_matrix_is_symmetric_positive_definite_and_inverts_the_aba() {
    let mut rng = Rng::new(1);
    for (name, mb) in models() {
        for _ in 0..STATES {
            let (pos, _) = random_state(&mb, &mut rng);
            let m = mb.mass_matrix(&pos).unwrap();
            // symmetric by construction (each off-diagonal entry is written once, mirrored)
            assert!(m == m.transpose(), "{name}: M not symmetric");
            let eig = nalgebra::SymmetricEigen::new(m.clone()).eigenvalues;
            assert!(eig.min() > 0.0, "{name}: λ_min = {:e}", eig.min());
            assert!(m.clone().cholesky().is_some(), "{name}");
            // the ABA's response to a unit generalised force at rest is a column of M⁻¹:
            // M (ABA(e_j) − ABA(0)) = e_j, the residual in units of ‖M‖ ‖M⁻¹ e_j‖
            let zero = vec![0.0; mb.nv()];
            let a0 = mb.accelerations(&pos, &zero, &zero, &[]).unwrap();
            for j in 0..mb.nv() {
                let mut e = zero.clone();
                e[j] = 1.0;
                let col = mb.accelerations(&pos, &zero, &e, &[]).unwrap() - &a0;
                let mut r = &m * &col;
                r[j] -= 1.0;
                let scale = m.amax() * col.amax() + 1.0;
                assert!(
                    r.amax() < RECURSION_TOL * scale,
                    "{name}, column {j}: {:e}",
                    r.amax()
                );
            }
        }
    }
}

#[test]
fn inverse_dynamics_inverts_the_articulated_body_algorithm() {
    let mut rng = Rng::new(2);
    for (name, mb) in models() {
        for _ in 0..STATES {
            let (pos, vel) = random_state(&mb, &mut rng);
            let tau = rng.symmetric_vec(mb.nv(), 1.0);
            let f_ext = random_wrenches(&mb, &mut rng);
            let acc = mb.accelerations(&pos, &vel, &tau, &f_ext).unwrap();
            let back = mb
                .inverse_dynamics(&pos, &vel, acc.as_slice(), &f_ext)
                .unwrap();
            let m = mb.mass_matrix(&pos).unwrap();
            let bias = mb.bias_forces(&pos, &vel).unwrap();
            // the terms that cancel in τ: M v̇, the bias and the wrenches
            let scale = (m.amax() * acc.amax()).max(bias.amax()).max(1.0);
            let err = amax((back - DVector::from_vec(tau)).as_slice());
            assert!(err < RECURSION_TOL * scale, "{name}: {err:e} of {scale:e}");
        }
    }
}

#[test]
fn mass_matrix_times_acceleration_plus_bias_is_inverse_dynamics() {
    let mut rng = Rng::new(3);
    for (name, mb) in models() {
        for _ in 0..STATES {
            let (pos, vel) = random_state(&mb, &mut rng);
            let acc = DVector::from_vec(rng.symmetric_vec(mb.nv(), 5.0));
            let m = mb.mass_matrix(&pos).unwrap();
            let bias = mb.bias_forces(&pos, &vel).unwrap();
            let tau = mb
                .inverse_dynamics(&pos, &vel, acc.as_slice(), &[])
                .unwrap();
            let lhs = &m * &acc + &bias;
            let scale = (m.amax() * acc.amax()).max(bias.amax());
            let err = (lhs - &tau).amax();
            assert!(err < RECURSION_TOL * scale, "{name}: {err:e} of {scale:e}");
            // and the external wrenches enter as −Σ Jᵢᵀ f_i (body Jacobian at the origin)
            let f_ext = random_wrenches(&mb, &mut rng);
            let tau_f = mb
                .inverse_dynamics(&pos, &vel, acc.as_slice(), &f_ext)
                .unwrap();
            let mut jtf = DVector::zeros(mb.nv());
            for (i, f) in f_ext.iter().enumerate() {
                let j = mb
                    .jacobian(&pos, i, &Point3::origin(), Expressed::Body)
                    .unwrap();
                jtf += j.transpose() * f;
            }
            let err = (&tau - jtf - tau_f).amax();
            assert!(err < RECURSION_TOL * scale, "{name}, wrenches: {err:e}");
        }
    }
}

#[test]
fn kinetic_energy_is_the_quadratic_form_of_the_mass_matrix() {
    let mut rng = Rng::new(4);
    for (name, mb) in models() {
        for _ in 0..STATES {
            let (pos, vel) = random_state(&mb, &mut rng);
            let m = mb.mass_matrix(&pos).unwrap();
            let v = DVector::from_vec(vel.clone());
            let ke_m = 0.5 * v.dot(&(&m * &v));
            let e = mb.energy(&pos, &vel).unwrap();
            assert!(
                (ke_m - e.kinetic).abs() < RECURSION_TOL * e.kinetic,
                "{name}: {ke_m} vs {}",
                e.kinetic
            );
        }
    }
}

/// Rotation vector of `R` (log map), for rotations well below π.
fn log_so3(r: &UnitQuaternion<f64>) -> Vector3<f64> {
    r.scaled_axis()
}

#[test]
fn jacobians_match_the_kinematics_and_finite_differences() {
    let mut rng = Rng::new(5);
    for (name, mb) in models() {
        for _ in 0..STATES / 4 {
            let (pos, vel) = random_state(&mb, &mut rng);
            let kin = mb.kinematics(&pos, &vel);
            let v = DVector::from_vec(vel.clone());
            let plus = mb.integrate(&pos, &vel, H).unwrap();
            let minus = mb.integrate(&pos, &vel, -H).unwrap();
            for i in 0..mb.body_count() {
                let p = Point3::new(0.03 * rng.symmetric(), 0.03 * rng.symmetric(), -0.05);
                let jb = mb
                    .jacobian(&pos, i, &Point3::origin(), Expressed::Body)
                    .unwrap();
                // the body twist of the recursive kinematics
                let tw = &jb * &v;
                let scale = kin.twist[i].amax().max(1.0);
                assert!(
                    (tw - kin.twist[i]).amax() < JACOBIAN_TOL * scale,
                    "{name}, body {i}: body twist"
                );
                let jw = mb.jacobian(&pos, i, &p, Expressed::World).unwrap();
                let vw = &jw * &v;
                let pv = mb.point_velocity(&kin, i, &p);
                let lin = Vector3::new(vw[3], vw[4], vw[5]);
                assert!(
                    (lin - pv).amax() < JACOBIAN_TOL * pv.amax().max(1.0),
                    "{name}, body {i}: point velocity"
                );
                let jp = mb.point_jacobian(&pos, i, &p).unwrap();
                assert_eq!(jp, jw.fixed_rows::<3>(3).into_owned());
                // Body = the world columns rotated into the body axes
                let rt = kin.pose[i].rotation.inverse();
                let jbp = mb.jacobian(&pos, i, &p, Expressed::Body).unwrap();
                for c in 0..mb.nv() {
                    let w = rt * Vector3::new(jw[(0, c)], jw[(1, c)], jw[(2, c)]);
                    let u = rt * Vector3::new(jw[(3, c)], jw[(4, c)], jw[(5, c)]);
                    let col = Vector6::new(w.x, w.y, w.z, u.x, u.y, u.z);
                    assert!((col - jbp.column(c)).amax() < JACOBIAN_TOL * col.amax().max(1.0));
                }
                // finite differences of the frame pose along the motion pos ⊕ t v
                let xp = mb.body_pose(&plus, i).unwrap();
                let xm = mb.body_pose(&minus, i).unwrap();
                let dp = ((xp * p).coords - (xm * p).coords) / (2.0 * H);
                let dw = log_so3(&(xp.rotation * xm.rotation.inverse())) / (2.0 * H);
                let w_j = Vector3::new(vw[0], vw[1], vw[2]);
                let s = vw.amax().max(1.0);
                assert!(
                    (dp - lin).amax() < FD_TOL * s,
                    "{name}, body {i}: FD position"
                );
                assert!(
                    (dw - w_j).amax() < FD_TOL * s,
                    "{name}, body {i}: FD orientation"
                );
            }
        }
    }
}

#[test]
fn gravity_forces_are_the_gradient_of_the_potential() {
    let mut rng = Rng::new(6);
    for (name, mb) in models() {
        for _ in 0..STATES / 4 {
            let (pos, _) = random_state(&mb, &mut rng);
            let g = mb.gravity_forces(&pos).unwrap();
            let zero = vec![0.0; mb.nv()];
            for j in 0..mb.nv() {
                let mut e = zero.clone();
                e[j] = 1.0;
                let pot = |dt: f64| {
                    let p = mb.integrate(&pos, &e, dt).unwrap();
                    mb.energy(&p, &zero).unwrap().gravitational
                };
                let fd = (pot(H) - pot(-H)) / (2.0 * H);
                let scale = mb.total_mass() * hexapod_cpg::STANDARD_GRAVITY;
                assert!(
                    (fd - g[j]).abs() < FD_TOL * scale,
                    "{name}, {j}: {fd} vs {}",
                    g[j]
                );
            }
        }
    }
}

#[test]
fn power_balance_of_the_free_system() {
    // d(E_kin + E_grav)/dt = vᵀ τ for any applied generalised force τ (no other forces):
    // central difference along the motion (pos ⊕ (t v + ½ t² v̇), v + t v̇), second order
    let mut rng = Rng::new(7);
    for (name, mb) in models() {
        for _ in 0..STATES / 4 {
            let (pos, vel) = random_state(&mb, &mut rng);
            let tau = rng.symmetric_vec(mb.nv(), 1.0);
            let acc = mb.accelerations(&pos, &vel, &tau, &[]).unwrap();
            let energy = |t: f64| {
                let step: Vec<f64> = vel
                    .iter()
                    .zip(acc.iter())
                    .map(|(v, a)| v * t + 0.5 * a * t * t)
                    .collect();
                let p = mb.integrate(&pos, &step, 1.0).unwrap();
                let v: Vec<f64> = vel.iter().zip(acc.iter()).map(|(v, a)| v + a * t).collect();
                let e = mb.energy(&p, &v).unwrap();
                e.kinetic + e.gravitational
            };
            // Richardson's extrapolation of the central difference (the light bodies reach
            // v̇ ~ 1e5 rad/s², which makes the h² term of a plain difference ~1e-5 W)
            let d = |h: f64| (energy(h) - energy(-h)) / (2.0 * h);
            let de = (4.0 * d(H / 2.0) - d(H)) / 3.0;
            let power: f64 = vel.iter().zip(&tau).map(|(v, t)| v * t).sum();
            let e0 = mb.energy(&pos, &vel).unwrap();
            // power scale: |vᵀτ| plus the stored energies per second
            let scale = power.abs() + e0.kinetic + e0.gravitational.abs();
            assert!(
                (de - power).abs() < FD_TOL * scale,
                "{name}: {de} vs {power}"
            );
        }
    }
}

#[test]
fn integrate_is_the_exponential_of_the_velocity() {
    let mut rng = Rng::new(8);
    for (name, mb) in models() {
        let (pos, vel) = random_state(&mb, &mut rng);
        // forward then backward at the negated velocity: back to the start
        let there = mb.integrate(&pos, &vel, 0.7).unwrap();
        let back = mb.integrate(&there, &vel.iter().map(|v| -v).collect::<Vec<_>>(), 0.7);
        let back = back.unwrap();
        let (x0, x1) = (mb.base_pose(&pos), mb.base_pose(&back));
        assert!(
            (x0.translation.vector - x1.translation.vector).amax() < 1e-14,
            "{name}"
        );
        assert!(x0.rotation.angle_to(&x1.rotation) < 1e-14, "{name}");
        // derivative at 0 = position_rate
        let mut rate = vec![0.0; mb.nq()];
        mb.position_rate(&pos, &vel, &mut rate);
        let p = mb.integrate(&pos, &vel, H).unwrap();
        let m = mb.integrate(&pos, &vel, -H).unwrap();
        for k in 0..mb.nq() {
            let fd = (p[k] - m[k]) / (2.0 * H);
            assert!(
                (fd - rate[k]).abs() < FD_TOL * (1.0 + rate[k].abs()),
                "{name}, {k}"
            );
        }
    }
}

#[test]
fn accessors_describe_every_body() {
    let hex = hexapod(LegConcept::Insect);
    let mb = hex.multibody();
    let Base::Floating(base) = mb.base() else {
        panic!("the hexapod floats")
    };
    assert_eq!(mb.body_inertia(0).unwrap(), Some(base));
    assert_eq!(mb.spatial_inertia(0).unwrap(), base.spatial());
    let mut mass = base.mass;
    for i in 1..mb.body_count() {
        let b = mb.body(i).unwrap();
        assert_eq!(mb.body_inertia(i).unwrap(), Some(&b.inertia));
        mass += b.inertia.mass;
    }
    // the same masses summed in two orders: at most one rounding of ulp(3 kg) per addition
    let tol = mb.body_count() as f64 * f64::EPSILON * mass;
    assert!(
        (mass - mb.total_mass()).abs() < tol,
        "{mass} vs {}",
        mb.total_mass()
    );
    assert!(matches!(mb.body(0), Err(Error::Index { .. })));
    assert!(matches!(mb.body(mb.body_count()), Err(Error::Index { .. })));
    assert_eq!(oblique_tree(false).body_inertia(0).unwrap(), None);
    // roles: two servo joints and one foot per leg; the foot body is a descendant of the hip
    let roles = hex.joint_roles();
    assert_eq!(roles.len(), mb.joint_count());
    for leg in Leg::ALL {
        let (lift, fore_aft) = hex.hip_joints(leg);
        assert_eq!(roles[lift - 1], JointRole::HipLift(leg.index()));
        assert_eq!(roles[fore_aft - 1], JointRole::HipForeAft(leg.index()));
        let (mut b, _) = hex.foot(leg);
        while b != fore_aft {
            assert!(
                matches!(roles[b - 1], JointRole::Leg(i) | JointRole::Decoupler(i) if i == leg.index())
            );
            b = mb.body(b).unwrap().parent;
        }
    }
}

#[test]
fn hexapod_forces_reproduce_the_right_hand_side() {
    for concept in LegConcept::ALL {
        let hex = hexapod(concept);
        let mb = hex.multibody();
        // feet 2 mm in the ground, the base moving: every foot pushes and slides
        let mut x = hex.initial_state(-0.002).unwrap();
        let nq = mb.nq();
        x[nq + 3] = 0.3;
        x[nq + 2] = -0.1;
        let t = 0.37;
        let f = hex.forces(t, &x).unwrap();
        let (pos, vel) = hex.multibody_state(&x).unwrap();
        let mut dx = vec![0.0; x.len()];
        hex.rhs(t, &x, &mut dx, &mut hex.workspace()).unwrap();
        let mut tau = vec![0.0; 6];
        tau.extend_from_slice(&f.joint);
        let acc = mb.accelerations(pos, vel, &tau, &f.body_wrenches).unwrap();
        // the same arithmetic as the right-hand side: bitwise equal
        assert_eq!(
            acc.as_slice(),
            &dx[nq..nq + mb.nv()],
            "concept {}",
            concept.number()
        );
        assert_eq!(hex.contact_forces(&x).unwrap(), f.contact);
        assert_eq!(hex.servo_torques(t, &x).unwrap(), f.servo);
        let limit = hex.params().servo.torque_limit;
        for leg in Leg::ALL {
            let s = f.servo[leg.index()];
            let (lift, fore_aft) = hex.hip_joints(leg);
            // the hip joints carry no spring: their joint force is the servo torque
            assert_eq!(f.joint[lift - 1], s.lift);
            assert_eq!(f.joint[fore_aft - 1], s.fore_aft);
            assert!(s.lift.abs() <= limit && s.fore_aft.abs() <= limit);
            assert!(f.contact[leg.index()].z > 0.0, "foot {leg:?} in contact");
        }
        // Σ J_footᵀ F = Σ J_bodyᵀ W: the generalized force of the contacts two ways
        let mut a = DVector::zeros(mb.nv());
        for leg in Leg::ALL {
            a += hex.foot_jacobian(&x, leg).unwrap().transpose() * f.contact[leg.index()];
        }
        let mut b = DVector::zeros(mb.nv());
        for (i, w) in f.body_wrenches.iter().enumerate() {
            b += mb
                .jacobian(pos, i, &Point3::origin(), Expressed::Body)
                .unwrap()
                .transpose()
                * w;
        }
        let scale = f.contact.iter().map(|c| c.amax()).fold(0.0, f64::max);
        assert!(
            (&a - &b).amax() < RECURSION_TOL * scale,
            "concept {}",
            concept.number()
        );
        // the foot Jacobian gives the foot velocity, and the base wrench of the contacts is
        // the total contact force: Σ F = R_WB (a[3..6])
        let r = mb.base_pose(pos).rotation;
        let total: Vector3<f64> = f.contact.iter().sum();
        let in_base = r.inverse() * total;
        assert!((Vector3::new(a[3], a[4], a[5]) - in_base).amax() < RECURSION_TOL * scale);
        assert_eq!(f.feet, hex.feet(&x));
        assert_eq!(LEG_COUNT, f.contact.len());
    }
}

#[test]
fn wrong_sizes_are_typed_errors() {
    let mb = oblique_tree(true);
    let (nq, nv) = (mb.nq(), mb.nv());
    let p = mb.position(&Isometry3::identity(), &vec![0.0; mb.joint_count()]);
    let v = vec![0.0; nv];
    let dim = |r: Result<(), Error>, name: &str| match r {
        Err(Error::DimensionMismatch { name: n, .. }) => assert_eq!(n, name),
        other => panic!("{name}: {other:?}"),
    };
    dim(mb.mass_matrix(&p[..nq - 1]).map(drop), "position");
    dim(
        mb.mass_matrix_with(&mut mb.workspace(), &p, &mut DMatrix::zeros(nv, nv - 1)),
        "mass matrix columns",
    );
    dim(
        mb.inverse_dynamics(&p, &v[1..], &v, &[]).map(drop),
        "velocity",
    );
    dim(
        mb.inverse_dynamics(&p, &v, &v[1..], &[]).map(drop),
        "acceleration",
    );
    dim(
        mb.inverse_dynamics(&p, &v, &v, &[Vector6::zeros(); 2])
            .map(drop),
        "f_ext",
    );
    dim(
        mb.inverse_dynamics_with(&mut mb.workspace(), &p, &v, &v, &[], &mut [0.0; 3]),
        "tau",
    );
    dim(mb.accelerations(&p, &v, &v[6..], &[]).map(drop), "tau");
    dim(
        mb.accelerations_with(&mut mb.workspace(), &p, &v, &v, &[], &mut [0.0; 2]),
        "acceleration",
    );
    dim(mb.bias_forces(&p, &[]).map(drop), "velocity");
    dim(mb.gravity_forces(&[]).map(drop), "position");
    dim(
        mb.jacobian(&p[1..], 1, &Point3::origin(), Expressed::World)
            .map(drop),
        "position",
    );
    dim(
        mb.jacobian_with(
            &mut mb.workspace(),
            &p,
            1,
            &Point3::origin(),
            Expressed::World,
            &mut nalgebra::Matrix6xX::zeros(3),
        ),
        "jacobian columns",
    );
    dim(mb.energy(&p, &v[1..]).map(drop), "velocity");
    dim(mb.integrate(&p, &[], 0.1).map(drop), "velocity");
    dim(mb.body_pose(&[], 0).map(drop), "position");
    assert!(matches!(
        mb.jacobian(&p, 99, &Point3::origin(), Expressed::Body),
        Err(Error::Index { index: 99, .. })
    ));
    assert!(matches!(
        mb.point_jacobian(&p, 7, &Point3::origin()),
        Err(Error::Index { .. })
    ));
    assert!(matches!(
        mb.integrate(&p, &v, f64::NAN),
        Err(Error::NonFinite { .. })
    ));
    let hex = hexapod(LegConcept::Slip);
    let x = hex.initial_state(0.001).unwrap();
    for r in [
        hex.forces(0.0, &x[1..]).map(drop),
        hex.contact_forces(&x[..3]).map(drop),
        hex.servo_torques(0.0, &[]).map(drop),
        hex.foot_jacobian(&x[2..], Leg::R2).map(drop),
        hex.multibody_state(&x[1..]).map(drop),
    ] {
        dim(r, "hexapod state");
    }
}

#[cfg(feature = "serde")]
#[test]
fn joint_roles_and_servo_torques_round_trip_through_json() {
    let hex = hexapod(LegConcept::Knee);
    let x = hex.initial_state(-0.002).unwrap();
    let roles = hex.joint_roles().to_vec();
    let text = serde_json::to_string(&roles).unwrap();
    assert_eq!(
        serde_json::from_str::<Vec<JointRole>>(&text).unwrap(),
        roles
    );
    let servo = hex.servo_torques(0.1, &x).unwrap();
    let text = serde_json::to_string(&servo).unwrap();
    let back: [hexapod_cpg::HipTorques; LEG_COUNT] = serde_json::from_str(&text).unwrap();
    assert_eq!(back, servo);
}

#[test]
fn non_finite_states_propagate_without_panicking() {
    // the joint-space methods check sizes, not values: NaN and ∞ give non-finite results
    let mb = oblique_tree(true);
    let mut rng = Rng::new(9);
    let (mut pos, mut vel) = random_state(&mb, &mut rng);
    pos[8] = f64::NAN; // joint 2 (M does not depend on the base pose)
    vel[7] = f64::INFINITY;
    let z = vec![0.0; mb.nv()];
    let m = mb.mass_matrix(&pos).unwrap();
    assert!(m.iter().any(|x| !x.is_finite()));
    let tau = mb.inverse_dynamics(&pos, &vel, &z, &[]).unwrap();
    assert!(tau.iter().any(|x| !x.is_finite()));
    let acc = mb.accelerations(&pos, &vel, &z, &[]).unwrap();
    assert!(acc.iter().any(|x| !x.is_finite()));
    let j = mb
        .jacobian(&pos, 3, &Point3::origin(), Expressed::World)
        .unwrap();
    assert!(j.iter().any(|x| !x.is_finite()));
    let e = mb.energy(&pos, &vel).unwrap();
    assert!(!e.total().is_finite());
    let p = mb.integrate(&pos, &vel, 0.1).unwrap();
    assert!(p.iter().any(|x| !x.is_finite()));
}
