//! Fuzz-style property test: every public function driven with arbitrary values (NaN, ±∞,
//! subnormals, ±0, 1e±308, ordinary numbers, and degenerate geometry such as repeated points
//! and parallel directions). Nothing may panic; every `Ok` result must be finite.

#![allow(clippy::collapsible_if)] // nested `if let` mirror the order in which values become valid

mod common;

use common::{config, wild_f64 as wild, wild_vec3 as v3};
use nalgebra::{Isometry3, Point3, Vector3, Vector6};
use proptest::prelude::*;
use screw_zmp::{
    CentroidalMotion, GroundPlane, Line, Pitch, PointContact, Screw, SupportPolygon, Twist,
    UnitAxis, Wrench, ZmpConstruction, ZmpOptions, adjoint_matrix, center_of_pressure,
    coadjoint_matrix, dec1_force_into_forces, dec2_moment_into_moments,
    dec3_force_into_force_and_moment, decompose_onto, net_wrench, theorem1_force_plus_moment,
    theorem2_same_pitch, theorem3_translated_force_plus_moment, zmp_ground_frame, zmp_on_plane,
};

fn fin3(v: &Vector3<f64>) -> bool {
    v.iter().all(|x| x.is_finite())
}
fn finw(w: &Wrench) -> bool {
    fin3(w.moment()) && fin3(w.force())
}
fn finp(p: &Point3<f64>) -> bool {
    fin3(&p.coords)
}

proptest! {
    #![proptest_config(config(2000))]

    #[test]
    fn no_panic_and_finite_results(
        a in v3(), b in v3(), c in v3(), d in v3(), e in v3(),
        s1 in wild(), s2 in wild(), s3 in wild(),
    ) {
        // constructors
        let ua = UnitAxis::new(a);
        let ub = UnitAxis::new(b);
        if let Ok(u) = ua { prop_assert!(fin3(&u.into_inner()) && (u.into_inner().norm() - 1.0).abs() < 1e-12); }
        let w = Wrench::new(a, b);
        let w2 = Wrench::new(c, d);
        let t = Twist::new(c, e);
        let p = Point3::from(c);
        let q = Point3::from(e);
        let _ = Wrench::from_angular_first(&Vector6::new(a.x, a.y, a.z, b.x, b.y, b.z));
        let _ = Twist::from_linear_first(&Vector6::new(a.x, a.y, a.z, b.x, b.y, b.z));
        let line_a = ua.clone().and_then(|u| Line::new(p, u));
        let line_b = ub.clone().and_then(|u| Line::new(q, u));
        let opts = ZmpOptions::new(s3);
        let iso = Isometry3::new(d, e);
        if let Ok(w) = &w {
            if let Ok(r) = w.shifted_to(&p) { prop_assert!(finw(&r)); }
            if let Ok(r) = w.re_expressed(&iso) { prop_assert!(finw(&r)); }
            if let Ok(r) = w.scaled(s1) { prop_assert!(finw(&r)); }
            if let Ok(s) = w.screw_form() {
                prop_assert!(finp(&s.axis_point_closest_to_origin()) && s.intensity.is_finite());
                prop_assert!(s.pitch_m().is_none_or(f64::is_finite));
                if let Ok(back) = s.to_wrench() { prop_assert!(finw(&back)); }
            }
            if let Ok(t) = &t { let _ = w.power(t); }
            if let Ok(w2) = &w2 {
                if let Ok(ls) = decompose_onto(w, w2, &Wrench::new(e, a).unwrap_or_default()) {
                    prop_assert!(ls.relative_residual.is_finite() && ls.intensities.iter().all(|x| x.is_finite()));
                }
            }
            if let (Ok(la), Ok(lb)) = (&line_a, &line_b) {
                if let Ok(r) = dec1_force_into_forces(w, la, lb) { prop_assert!(finw(&r.sum())); }
                if let Ok(r) = dec3_force_into_force_and_moment(w, la, lb.direction()) { prop_assert!(finw(&r.sum())); }
                if let Ok(r) = theorem1_force_plus_moment(w, la, lb.direction()) { prop_assert!(finw(&r.sum())); }
                if let Ok(r) = theorem3_translated_force_plus_moment(w, la, lb.direction()) { prop_assert!(finw(&r.sum())); }
                if let Ok(r) = dec2_moment_into_moments(w, la.direction(), lb.direction()) { prop_assert!(finw(&r.sum())); }
                for pitch in [Pitch::Finite(s1), Pitch::Finite(s2), Pitch::Infinite] {
                    if let (Ok(sa), Ok(sb)) = (Screw::new(*la, pitch), Screw::new(*lb, Pitch::Finite(s2))) {
                        if let Ok(r) = theorem2_same_pitch(w, &sa, &sb) { prop_assert!(finw(&r.sum())); }
                        if let Ok(u) = sa.unit_wrench() { prop_assert!(finw(&u)); }
                        if let Ok(u) = Wrench::on_screw(&sa, s3) { prop_assert!(finw(&u)); }
                    }
                }
                let _ = la.distance_to_point(&q);
            }
            if let Ok(o) = &opts {
                if let Ok(z) = zmp_ground_frame(w, o) { prop_assert!(finp(&z.point) && z.normal_force.is_finite() && z.normal_moment.is_finite()); }
                if let Ok(n) = &ub {
                    if let Ok(g) = GroundPlane::new(p, *n) {
                        if let Ok(z) = zmp_on_plane(w, &g, o) { prop_assert!(finp(&z.point) && z.normal_moment.is_finite()); }
                        if let Ok(cz) = ZmpConstruction::new(w, &g, o) {
                            prop_assert!(finp(&cz.zmp.point) && finp(&cz.p) && fin3(&cz.l) && cz.theta.is_finite());
                            prop_assert!(finw(&cz.w_n) && finw(&cz.w_perp) && cz.l_small_angle().is_finite());
                        }
                        if let Ok(g2) = g.transformed(&iso) { prop_assert!(finp(g2.point())); }
                        let pts = [p, q, Point3::from(a), Point3::from(b), q];
                        if let Ok(poly) = SupportPolygon::new(&pts, g, s1.abs()) {
                            let _ = poly.location(&q);
                            let _ = poly.area();
                        }
                        let contacts: Vec<PointContact> = [(p, a), (q, b), (p, d)].iter()
                            .filter_map(|(x, f)| PointContact::new(*x, *f).ok()).collect();
                        if let Ok(cop) = center_of_pressure(&contacts, &g, o) { prop_assert!(finp(&cop)); }
                        if let Ok(nw) = net_wrench(&contacts) { prop_assert!(finw(&nw)); }
                        if let Ok(body) = CentroidalMotion::new(s1, p, a, b, d) {
                            if let Ok(z) = body.zmp(w, &g, o) { prop_assert!(finp(&z.point)); }
                            if let Ok(gi) = body.gravity_inertia_wrench() { prop_assert!(finw(&gi)); }
                        }
                    }
                }
            }
        }
        if let (Ok(t), true) = (&t, iso.translation.vector.iter().all(|x| x.is_finite())) {
            if let Ok(r) = t.re_expressed(&iso) { prop_assert!(fin3(r.angular()) && fin3(r.linear())); }
        }
        // infallible helpers: must not panic (finite output is only promised for fallible ones)
        let _ = (adjoint_matrix(&iso), coadjoint_matrix(&iso));
        if let Ok(l) = &line_a {
            let _ = (l.closest_point_to(&q), l.distance_to_point(&q));
        }
        if let Ok(u) = ua {
            if let Ok(g) = GroundPlane::new(q, u) {
                let _ = (g.project(&p), g.signed_distance(&p), g.tangent_basis(), g.ground_frame());
            }
            let _ = Wrench::pure_moment(u, s1);
            if let Ok(l) = &line_a {
                if let Ok(f) = Wrench::pure_force(l, s2) { prop_assert!(finw(&f)); }
            }
        }
        if let Ok(f) = Wrench::from_force_at_point(&p, &a) { prop_assert!(finw(&f)); }
        if let Ok(c) = PointContact::new(p, b) {
            if let Ok(cw) = c.wrench() { prop_assert!(finw(&cw)); }
        }
        if let Ok(w) = &w {
            let _ = (w.to_linear_first(), w.to_angular_first(), w.plus(w));
        }
        if let Ok(g) = GroundPlane::from_pose(&iso) { prop_assert!(finp(g.point())); }
    }
}

proptest! {
    #![proptest_config(config(1000))]

    /// The public items the test above does not reach: reaction wrench of a body, polygon
    /// vertices and signed distance, screw-form magnitudes, layout round trips of twists,
    /// reversed axes and pitch accessors.
    #[test]
    fn remaining_entry_points(
        a in v3(), b in v3(), c in v3(), d in v3(),
        m in wild(), tol in wild(), s in wild(),
    ) {
        if let Ok(u) = UnitAxis::new(a) {
            prop_assert_eq!(u.reversed().into_inner(), -u.into_inner());
            if let Ok(g) = GroundPlane::new(Point3::from(b), u) {
                let pts = [Point3::from(b), Point3::from(c), Point3::from(d), Point3::from(c + d)];
                if let Ok(poly) = SupportPolygon::new(&pts, g, tol) {
                    prop_assert!(poly.vertices().iter().all(finp));
                    // documented outcome: ≥ 0, +∞ only beyond f64::MAX, never NaN
                    prop_assert!(poly.area() >= 0.0);
                    let q = Point3::from(c);
                    let sd = poly.signed_distance(&q);
                    let _ = poly.location(&q);
                    // Documented outcome: never NaN while the offsets from the plane point
                    // are representable (|coordinates| well below f64::MAX).
                    let small = |v: &Vector3<f64>| v.iter().all(|x| x.abs() < 1e300);
                    if small(&b) && small(&c) && small(&d) {
                        prop_assert!(!sd.is_nan());
                    }
                }
            }
        }
        if let Ok(body) = CentroidalMotion::new(m, Point3::from(a), b, c, CentroidalMotion::gravity_down_z()) {
            prop_assert!(body.mass().is_finite() && body.mass() > 0.0 && finp(body.com()));
            if let Ok(w) = Wrench::new(c, d) {
                if let Ok(r) = body.ground_reaction(&w) { prop_assert!(finw(&r)); }
            }
        }
        if let Ok(w) = Wrench::new(a, b) {
            if let Ok(sf) = w.screw_form() {
                // Documented outcome: λ·v = m·f/|f| may round to ±∞ when |m| is within a few ulps
                // of f64::MAX (infallible accessor); never NaN.
                prop_assert!(sf.force_magnitude().is_finite() && !sf.moment_along_axis().is_nan());
                prop_assert!(finp(sf.screw.axis().point()) && sf.screw.pitch().finite().is_none_or(f64::is_finite));
            }
            if let Ok(w2) = Wrench::new(c, d) {
                // Documented outcome: the sum of two finite wrenches may overflow to ±∞
                // (`plus` is infallible); it is finite whenever no component overflows.
                let sum = w.plus(&w2);
                if (w.moment() + w2.moment()).iter().chain((w.force() + w2.force()).iter()).all(|x| x.is_finite()) {
                    prop_assert!(finw(&sum));
                }
            }
        }
        if let Ok(t) = Twist::new(a, b) {
            for v in [t.to_angular_first(), t.to_linear_first()] {
                prop_assert!(v.iter().all(|x| x.is_finite()));
            }
            if let Ok(back) = Twist::from_angular_first(&t.to_angular_first()) { prop_assert_eq!(back, t); }
            if let Ok(back) = Twist::from_linear_first(&t.to_linear_first()) { prop_assert_eq!(back, t); }
        }
        for p in [Pitch::Finite(s), Pitch::Infinite] {
            prop_assert!(p.finite().is_none_or(|x| x.to_bits() == s.to_bits()));
        }
    }
}

/// A support triangle with vertices near ±1e308 m: the area overflows to +∞ (it exceeds
/// f64::MAX) but is not NaN, and the distance of a point 1 m above the bottom edge is 1 m.
#[test]
fn huge_support_polygon_stays_meaningful() {
    // Relative round-off of the rescaled distance (a few ulps of 1).
    const DISTANCE_TOL: f64 = 1e-12;
    let pts = [
        Point3::new(-1e308, 0.0, 0.0),
        Point3::new(1e308, 0.0, 0.0),
        Point3::new(0.0, 1e308, 0.0),
    ];
    let poly = SupportPolygon::new(&pts, GroundPlane::horizontal(), 0.0).expect("valid points");
    assert_eq!(poly.area(), f64::INFINITY);
    let sd = poly.signed_distance(&Point3::new(0.0, 1.0, 0.0));
    assert!((sd - 1.0).abs() < DISTANCE_TOL, "{sd}");
}
