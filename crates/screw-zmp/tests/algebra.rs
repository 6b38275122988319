//! Screw and spatial-vector algebra: Poinsot's screw of a wrench, the constructors (6.2)–(6.5),
//! rigid transforms (adjoint on twists, dual map on wrenches), the power pairing, the layout
//! conversions and the Figure 6.2 example.

mod common;

use approx::assert_relative_eq;
use common::{axis, config, isometry, point, rel_diff, vec3, wrench};
use nalgebra::{Isometry3, Matrix6, Point3, Vector3, Vector6};
use proptest::prelude::*;
use screw_zmp::{
    Error, Line, Pitch, Screw, Twist, UnitAxis, Wrench, adjoint_matrix, coadjoint_matrix,
};

/// Round-off of O(10) products of numbers ≤ 500 in double precision, relative: 1e-12 leaves
/// three orders of margin over the ~1e-15 unit round-off.
const REL_TOL: f64 = 1e-12;
/// Central differences with h = 1e-5: truncation O(h²) ≈ 1e-10 and round-off ε/h ≈ 1e-11,
/// times the scale of the motion; 1e-8 leaves two orders of margin.
const FD_TOL: f64 = 1e-8;

proptest! {
    #![proptest_config(config(256))]

    /// (6.2) then Poinsot gives back the screw: λ, the unit direction, the intensity, and an
    /// axis point on the original axis; and back to the same Plücker coordinates.
    #[test]
    fn screw_form_inverts_6_2(r in point(2.0), om in axis(), lam in -0.5..0.5f64, v in 1.0..500.0f64) {
        let s = Screw::new(Line::new(r, om).unwrap(), Pitch::Finite(lam)).unwrap();
        let w = Wrench::on_screw(&s, v).unwrap();
        let back = w.screw_form().unwrap();
        prop_assert!((back.pitch_m().unwrap() - lam).abs() <= REL_TOL * (1.0 + lam.abs()) * 10.0);
        prop_assert!((back.intensity - v).abs() <= REL_TOL * v);
        prop_assert!((back.screw.axis().direction().into_inner() - om.into_inner()).norm() <= REL_TOL);
        let r0 = back.axis_point_closest_to_origin();
        prop_assert!(s.axis().distance_to_point(&r0) <= REL_TOL * 10.0);
        // closest to the origin: r0 ⟂ ω
        prop_assert!(r0.coords.dot(&om.into_inner()).abs() <= REL_TOL * 10.0);
        prop_assert!(rel_diff(&back.to_wrench().unwrap(), &w, 1.0) <= REL_TOL);
    }

    /// Poinsot on an arbitrary wrench: λ = m·f/|f|², and the wrench rebuilt from its screw.
    #[test]
    fn poinsot_round_trip(w in wrench()) {
        let s = w.screw_form().unwrap();
        let f = w.force();
        let lam = w.moment().dot(f) / f.norm_squared();
        prop_assert!((s.pitch_m().unwrap() - lam).abs() <= REL_TOL * (1.0 + lam.abs()));
        prop_assert!(rel_diff(&s.to_wrench().unwrap(), &w, 1.0) <= REL_TOL);
        // |M| along the axis is the moment at any axis point
        let at_axis = w.shifted_to(&s.axis_point_closest_to_origin()).unwrap();
        prop_assert!((at_axis.moment().norm() - s.moment_along_axis().abs()).abs() <= REL_TOL * (1.0 + at_axis.moment().norm()));
    }

    /// A pure moment (6.5) does not depend on where its axis is, and has infinite pitch.
    #[test]
    fn pure_moment_is_translation_invariant(om in axis(), vstar in -10.0..10.0f64, r in point(3.0)) {
        let w = Wrench::pure_moment(om, vstar).unwrap();
        let s = Screw::new(Line::new(r, om).unwrap(), Pitch::Infinite).unwrap();
        prop_assert_eq!(Wrench::on_screw(&s, vstar).unwrap(), w);
        prop_assume!(vstar.abs() > 1e-3);
        prop_assert_eq!(w.screw_form().unwrap().pitch_m(), None);
        prop_assert!((w.screw_form().unwrap().moment_along_axis() - vstar.abs()).abs() <= REL_TOL * 10.0);
    }

    /// Power is invariant: ⟨Ad⁻ᵀ W | Ad T⟩ = ⟨W | T⟩, and the matrices agree with the maps.
    #[test]
    fn power_is_frame_invariant(x in isometry(), m in vec3(10.0), f in vec3(100.0), om in vec3(3.0), v in vec3(2.0)) {
        let w_b = Wrench::new(m, f).unwrap();
        let t_b = Twist::new(om, v).unwrap();
        let w_a = w_b.re_expressed(&x).unwrap();
        let t_a = t_b.re_expressed(&x).unwrap();
        let p = w_b.power(&t_b);
        prop_assert!((w_a.power(&t_a) - p).abs() <= REL_TOL * (1.0 + m.norm() * om.norm() + f.norm() * (v.norm() + 2.0 * om.norm())));
        prop_assert!((coadjoint_matrix(&x) * w_b.to_angular_first() - w_a.to_angular_first()).norm() <= REL_TOL * (1.0 + w_a.to_angular_first().norm()));
        prop_assert!((adjoint_matrix(&x) * t_b.to_angular_first() - t_a.to_angular_first()).norm() <= REL_TOL * (1.0 + t_a.to_angular_first().norm()));
        prop_assert!((coadjoint_matrix(&x).transpose() * adjoint_matrix(&x) - Matrix6::identity()).amax() <= REL_TOL);
    }

    /// The adjoint against kinematics: a body moving with the body twist ξ = (ω; v) expressed
    /// in B, X_AB(t) = X_AB(0)·exp(tξ), has at t = 0 the angular velocity and the velocity of
    /// the body point at q given by Ad_X ξ (central finite differences of the motion).
    #[test]
    fn adjoint_matches_finite_differences(x0 in isometry(), om in vec3(2.0), v in vec3(2.0), q in point(1.0)) {
        let h = 1e-5;
        let pose = |t: f64| x0 * Isometry3::new(v * t, om * t);
        let q_b = x0.inverse() * q;
        let vel = (pose(h) * q_b - pose(-h) * q_b) / (2.0 * h);
        let rate = (pose(h).rotation * pose(-h).rotation.inverse()).scaled_axis() / (2.0 * h);
        let t_a = Twist::new(om, v).unwrap().re_expressed(&x0).unwrap();
        let scale = 1.0 + om.norm() * (1.0 + om.norm()) * (1.0 + v.norm() + q.coords.norm());
        prop_assert!((rate - t_a.angular()).norm() <= FD_TOL * scale);
        prop_assert!((vel - (t_a.linear() + t_a.angular().cross(&q.coords))).norm() <= FD_TOL * scale);
    }

    /// Re-expressing by X then by X⁻¹ is the identity; composing re-expressions composes poses.
    #[test]
    fn transforms_compose(x in isometry(), y in isometry(), w in wrench()) {
        let back = w.re_expressed(&x).unwrap().re_expressed(&x.inverse()).unwrap();
        prop_assert!(rel_diff(&back, &w, 1.0) <= REL_TOL);
        let two_steps = w.re_expressed(&y).unwrap().re_expressed(&x).unwrap();
        let one_step = w.re_expressed(&(x * y)).unwrap();
        prop_assert!(rel_diff(&two_steps, &one_step, 1.0) <= REL_TOL);
    }

    /// A rigid motion maps the screw of a wrench to the moved screw: same pitch and intensity,
    /// moved axis.
    #[test]
    fn screw_moves_with_the_frame(x in isometry(), w in wrench()) {
        let s = w.screw_form().unwrap();
        let s_a = w.re_expressed(&x).unwrap().screw_form().unwrap();
        let lam = s.pitch_m().unwrap();
        prop_assert!((s_a.pitch_m().unwrap() - lam).abs() <= REL_TOL * (1.0 + lam.abs()) * 10.0);
        prop_assert!((s_a.intensity - s.intensity).abs() <= REL_TOL * s.intensity);
        let moved = x * s.axis_point_closest_to_origin();
        prop_assert!(s_a.screw.axis().distance_to_point(&moved) <= REL_TOL * 100.0);
    }

    /// Shifting the moment point equals re-expressing in a translated frame.
    #[test]
    fn shift_is_a_pure_translation(w in wrench(), p in point(2.0)) {
        let shifted = w.shifted_to(&p).unwrap();
        // W_P_A = re-expression of W_Ao_A in the frame P with the orientation of A: X_PA = translation(−p)
        let via_pose = w.re_expressed(&Isometry3::translation(-p.x, -p.y, -p.z)).unwrap();
        prop_assert!(rel_diff(&shifted, &via_pose, 1.0) <= REL_TOL);
    }

    /// Layout conversions are inverse permutations of each other.
    #[test]
    fn layouts_round_trip(m in vec3(10.0), f in vec3(10.0)) {
        let w = Wrench::new(m, f).unwrap();
        prop_assert_eq!(Wrench::from_linear_first(&w.to_linear_first()).unwrap(), w);
        prop_assert_eq!(Wrench::from_angular_first(&w.to_angular_first()).unwrap(), w);
        let lf = w.to_linear_first();
        let af = w.to_angular_first();
        prop_assert_eq!(Vector6::new(lf[3], lf[4], lf[5], lf[0], lf[1], lf[2]), af);
        let t = Twist::new(m, f).unwrap();
        prop_assert_eq!(Twist::from_linear_first(&t.to_linear_first()).unwrap(), t);
        prop_assert_eq!(Twist::from_angular_first(&t.to_angular_first()).unwrap(), t);
    }
}

/// Figure 6.2: |F| = 35 N, |M| = 2.4 N·m with the moment against the force give
/// λ = −2.4/35 = −0.0686 m, printed as −0.07 (one significant digit).
#[test]
fn figure_6_2_example() {
    let om = UnitAxis::new(Vector3::new(0.3, -0.2, 1.0)).unwrap();
    let r = Point3::new(0.4, 0.1, 0.0);
    let force = Wrench::pure_force(&Line::new(r, om).unwrap(), 35.0).unwrap();
    let moment = Wrench::pure_moment(om.reversed(), 2.4).unwrap();
    let w = force.plus(&moment);
    let s = w.screw_form().unwrap();
    assert_relative_eq!(s.force_magnitude(), 35.0, max_relative = REL_TOL);
    assert_relative_eq!(s.moment_along_axis(), -2.4, max_relative = REL_TOL);
    assert_relative_eq!(s.pitch_m().unwrap(), -2.4 / 35.0, max_relative = REL_TOL);
    // printed with two decimals
    assert!((s.pitch_m().unwrap() - (-0.07)).abs() < 0.005);
}

#[test]
fn non_finite_input_is_a_typed_error() {
    let nan = Vector3::new(f64::NAN, 0.0, 0.0);
    assert!(matches!(
        Wrench::new(nan, Vector3::z()),
        Err(Error::NonFinite { name: "moment", .. })
    ));
    assert!(matches!(
        Twist::new(Vector3::z(), nan),
        Err(Error::NonFinite { name: "linear", .. })
    ));
    assert!(matches!(
        UnitAxis::new(Vector3::zeros()),
        Err(Error::ZeroDirection { .. })
    ));
    assert!(matches!(
        Wrench::zero().screw_form(),
        Err(Error::ZeroWrench)
    ));
    let s = Screw::new(
        Line::new(Point3::origin(), UnitAxis::z()).unwrap(),
        Pitch::Finite(0.0),
    )
    .unwrap();
    assert!(matches!(
        Wrench::on_screw(&s, f64::INFINITY),
        Err(Error::NonFinite { .. })
    ));
    let bad = Isometry3::translation(f64::NAN, 0.0, 0.0);
    assert!(matches!(
        Wrench::zero().re_expressed(&bad),
        Err(Error::NonFinite { .. })
    ));
    // overflow of finite input is typed too
    let big = Wrench::new(Vector3::zeros(), Vector3::new(1e300, 0.0, 0.0)).unwrap();
    assert!(matches!(
        big.shifted_to(&Point3::new(0.0, 1e300, 0.0)),
        Err(Error::NonFiniteDerived { .. })
    ));
}

#[test]
fn tiny_and_huge_directions_normalise() {
    for s in [1e-310, 1e-150, 1.0, 1e150, 1e308] {
        let u = UnitAxis::new(Vector3::new(s, s, 0.0)).unwrap();
        assert_relative_eq!(u.into_inner().norm(), 1.0, max_relative = REL_TOL);
    }
}
