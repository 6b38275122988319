//! The flat-foot contact problem (`sole_accelerations`): the foot stays iff the centre of
//! pressure of the load lies inside the support polygon (report §6.2), a tipping foot rotates
//! about the edge it is pushed beyond, and bad input is typed.

use nalgebra::{Matrix3, Vector3};
use screw_zmp::{Error, MAX_SOLE_CORNERS, sole_accelerations};

/// Rectangular sole, 0.25 m × 0.1 m.
const SOLE: [(f64, f64); 4] = [(-0.1, -0.05), (0.15, -0.05), (0.15, 0.05), (-0.1, 0.05)];

/// A 1 kg point mass at the sole origin with a small rotational inertia.
fn inertia() -> Matrix3<f64> {
    Matrix3::from_diagonal(&Vector3::new(1.0, 2e-3, 5e-3))
}

/// Load pushing down with 10 N whose centre of pressure is at `(x, y)`: τ_x = f_z y,
/// τ_y = −f_z x (moments about the sole origin of a force f_z at (x, y)).
fn load_at(x: f64, y: f64) -> Vector3<f64> {
    let fz = -10.0;
    Vector3::new(fz, fz * y, -fz * x)
}

/// Centres of pressure on a grid: inside the rectangle the foot stays (accelerations at
/// round-off, 1e-9 of the load), outside it rotates.
#[test]
fn stays_iff_the_centre_of_pressure_is_inside() {
    for i in 0..=12 {
        for j in 0..=8 {
            let (x, y) = (-0.2 + 0.04 * f64::from(i), -0.1 + 0.025 * f64::from(j));
            let a = sole_accelerations(&SOLE, &inertia(), &load_at(x, y))
                .unwrap()
                .expect("a consistent active set");
            let near = |u: f64, v: f64| (u - v).abs() < 1e-9;
            let on_edge = (near(x, -0.1) || near(x, 0.15)) && y.abs() <= 0.05 + 1e-9
                || (near(y, -0.05) || near(y, 0.05)) && (-0.1 - 1e-9..=0.15 + 1e-9).contains(&x);
            let inside = x > -0.1 && x < 0.15 && y > -0.05 && y < 0.05 && !on_edge;
            let spin = a.y.hypot(a.z);
            if inside {
                assert!(a.norm() < 1e-9, "({x}, {y}): {a}");
            } else if !on_edge {
                assert!(spin > 1e-6, "({x}, {y}) outside must tip: {a}");
            }
        }
    }
}

/// Pushed beyond the front edge x = 0.15 the foot tips forward about it: the front corners keep
/// contact (their normal acceleration z̈ + y φ̈_x − x φ̈_y is 0), the heel rises.
#[test]
fn tips_about_the_edge_it_is_pushed_beyond() {
    let a = sole_accelerations(&SOLE, &inertia(), &load_at(0.2, 0.0))
        .unwrap()
        .unwrap();
    for &(x, y) in &SOLE[1..3] {
        assert!(
            (a.x + y * a.y - x * a.z).abs() < 1e-9,
            "front corner ({x}, {y}): {a}"
        );
    }
    for &(x, y) in &[SOLE[0], SOLE[3]] {
        assert!(
            a.x + y * a.y - x * a.z > 1e-6,
            "heel corner ({x}, {y}) must rise: {a}"
        );
    }
}

#[test]
fn bad_input_is_typed() {
    let m = inertia();
    assert!(matches!(
        sole_accelerations(&[(f64::NAN, 0.0)], &m, &load_at(0.0, 0.0)),
        Err(Error::NonFinite { .. })
    ));
    let mut bad = m;
    bad[(1, 1)] = f64::INFINITY;
    assert!(sole_accelerations(&SOLE, &bad, &load_at(0.0, 0.0)).is_err());
    let many = vec![(0.0, 0.0); MAX_SOLE_CORNERS + 1];
    assert!(matches!(
        sole_accelerations(&many, &m, &load_at(0.0, 0.0)),
        Err(Error::TooLarge { .. })
    ));
    // no corner: the foot falls freely, M a = q
    let a = sole_accelerations(&[], &m, &load_at(0.0, 0.0))
        .unwrap()
        .unwrap();
    assert!((a.x + 10.0).abs() < 1e-12);
}
