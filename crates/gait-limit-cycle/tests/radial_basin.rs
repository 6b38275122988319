//! Basins measured along rays (`radial_basin`): maps whose basins are known exactly (a rhombus,
//! a disc), the polygon's area and principal-axis aspect ratio against their closed forms, the
//! coordinate scales, the walker at γ = 0.009 (deterministic, consistent with
//! `largest_disturbance`), and bad input as typed errors.

use gait_limit_cycle::{
    BasinCriterion, Error, FailureMode, MapOutcome, PoincareMap, RadialBasinOptions, Result,
    SimplestWalker, StrideMap, StrideOptions, largest_disturbance, radial_basin,
};

/// Bisection tolerance of the tests (scaled units): radii are exact to it.
const BISECTION_TOL: f64 = 1e-9;
/// Area and aspect ratio of polygons whose vertices are exact to [`BISECTION_TOL`]: the
/// moments are Lipschitz in the vertices with constants O(1) for these O(1) shapes.
const SHAPE_TOL: f64 = 1e-7;

/// `z ↦ z/2` inside the set `inside`, a fall outside: the basin is exactly the (star-shaped)
/// set, and every start inside converges.
struct Contraction<F> {
    inside: F,
}

impl<F: Fn(f64, f64) -> bool + Sync> PoincareMap for Contraction<F> {
    fn dim(&self) -> usize {
        3
    }
    fn apply(&self, z: &[f64], _jacobian: bool) -> Result<MapOutcome> {
        if (self.inside)(z[0], z[1]) {
            Ok(MapOutcome::Step {
                z: z.iter().map(|v| 0.5 * v).collect(),
                duration: 1.0,
                jacobian: None,
            })
        } else {
            Ok(MapOutcome::Failed {
                mode: FailureMode::Fell,
            })
        }
    }
}

fn opts(directions: usize) -> RadialBasinOptions {
    RadialBasinOptions {
        directions,
        s_max: 2.0,
        scan: 8,
        tol: BISECTION_TOL,
    }
}

const CRIT: BasinCriterion = BasinCriterion {
    steps: 5,
    convergence_tol: None,
    rule: gait_limit_cycle::ConvergenceRule::AfterAllStrides,
};

#[test]
fn rhombus_basin_has_its_closed_form_moments() {
    // |x|/a + |y|/b < 1: rays at 0°, 45°, … hit the rhombus edges, so the polygon through
    // the boundary points is the rhombus itself: area 2ab, second moments a²/6 and b²/6, aspect a/b
    let (a, b) = (0.8, 0.2);
    let map = Contraction {
        inside: move |x: f64, y: f64| x.abs() / a + y.abs() / b < 1.0,
    };
    for n in [4, 8, 16] {
        let rb = radial_basin(&map, &[0.0; 3], [0, 1], [1.0, 1.0], &opts(n), &CRIT).unwrap();
        assert_eq!(rb.radii.len(), n);
        assert!((rb.radii[0] - a).abs() <= 2.0 * BISECTION_TOL);
        assert!(
            (rb.area() - 2.0 * a * b).abs() <= SHAPE_TOL,
            "{}",
            rb.area()
        );
        assert!(
            (rb.aspect_ratio().unwrap() - a / b).abs() <= SHAPE_TOL,
            "n = {n}: {}",
            rb.aspect_ratio().unwrap()
        );
        assert!(rb.failures.iter().all(|f| *f == Some(FailureMode::Fell)));
    }
    // in units of (a, b) the same basin is the unit ℓ¹ ball: aspect 1
    let rb = radial_basin(&map, &[0.0; 3], [0, 1], [a, b], &opts(8), &CRIT).unwrap();
    assert!((rb.aspect_ratio().unwrap() - 1.0).abs() <= SHAPE_TOL);
    assert!((rb.area() - 2.0).abs() <= SHAPE_TOL);
}

#[test]
fn disc_basin_is_isotropic() {
    // a regular n-gon inscribed in the disc of radius R: area (n/2) R² sin(2π/n), isotropic
    // second moment (aspect 1); the plane of coordinates 1 and 2 (coordinate 0 at the centre)
    let r = 0.3;
    let map = Contraction {
        inside: move |_x: f64, y: f64| y.abs() < 10.0,
    };
    let disc = Contraction {
        inside: move |x: f64, y: f64| x * x + y * y < r * r,
    };
    // coordinates 0 and 1 of the 3-D map (the disc lives there)
    for n in [5, 16, 33] {
        let rb = radial_basin(&disc, &[0.0; 3], [0, 1], [1.0, 1.0], &opts(n), &CRIT).unwrap();
        let area = 0.5 * n as f64 * r * r * (2.0 * std::f64::consts::PI / n as f64).sin();
        assert!((rb.area() - area).abs() <= SHAPE_TOL, "n = {n}");
        assert!(
            (rb.aspect_ratio().unwrap() - 1.0).abs() <= SHAPE_TOL,
            "n = {n}"
        );
    }
    // a basin unbounded within s_max: every ray reaches s_max without a failure
    let rb = radial_basin(&map, &[0.0; 3], [1, 2], [1.0, 1.0], &opts(6), &CRIT).unwrap();
    assert!(rb.radii.iter().all(|&s| s == 2.0) && rb.failures.iter().all(Option::is_none));
}

#[test]
fn walker_radii_match_largest_disturbance_and_repeat() {
    let w = SimplestWalker::garcia_1998(0.009).unwrap();
    let map = StrideMap::new(&w, StrideOptions::default());
    let z = [0.200_310_900_5, -0.199_832_473];
    let crit = BasinCriterion {
        steps: 15,
        convergence_tol: None,
        rule: gait_limit_cycle::ConvergenceRule::AfterAllStrides,
    };
    let o = RadialBasinOptions {
        directions: 6,
        s_max: 0.2,
        scan: 10,
        tol: 1e-4,
    };
    let rb = radial_basin(&map, &z, [0, 1], [0.1, 0.1], &o, &crit).unwrap();
    assert_eq!(
        rb,
        radial_basin(&map, &z, [0, 1], [0.1, 0.1], &o, &crit).unwrap()
    );
    for (a, r) in rb.angles.iter().zip(&rb.radii) {
        let d = [0.1 * a.cos(), 0.1 * a.sin()];
        let (s, _) = largest_disturbance(
            &map,
            &z,
            &d,
            &gait_limit_cycle::ScanOptions {
                max: 0.2,
                scan: 10,
                tol: 1e-4,
            },
            &crit,
        )
        .unwrap();
        assert_eq!(s, *r);
    }
    // the walker's basin is thin: its polygon is elongated (Schwab & Wisse 2001)
    assert!(rb.aspect_ratio().unwrap() > 1.0);
}

#[test]
fn bad_radial_inputs_are_typed_errors() {
    let map = Contraction {
        inside: |x: f64, y: f64| x * x + y * y < 1.0,
    };
    let c = [0.0; 3];
    let one = [1.0, 1.0];
    assert!(matches!(
        radial_basin(&map, &c, [0, 1], one, &opts(2), &CRIT),
        Err(Error::InvalidCount { .. })
    ));
    // a centre of the wrong length is a typed error (it was an assertion)
    assert!(matches!(
        radial_basin(&map, &c[..2], [0, 1], one, &opts(8), &CRIT),
        Err(Error::DimensionMismatch {
            expected: 3,
            got: 2,
            ..
        })
    ));
    for axes in [[0, 0], [0, 3], [5, 1]] {
        assert!(matches!(
            radial_basin(&map, &c, axes, one, &opts(8), &CRIT),
            Err(Error::InvalidCount { .. })
        ));
    }
    for scales in [[0.0, 1.0], [-1.0, 1.0]] {
        assert!(matches!(
            radial_basin(&map, &c, [0, 1], scales, &opts(8), &CRIT),
            Err(Error::NonPositive { .. })
        ));
    }
    assert!(matches!(
        radial_basin(&map, &c, [0, 1], [1.0, f64::NAN], &opts(8), &CRIT),
        Err(Error::NonFinite { .. })
    ));
    let mut o = opts(8);
    o.tol = 0.0;
    assert!(matches!(
        radial_basin(&map, &c, [0, 1], one, &o, &CRIT),
        Err(Error::NonPositive { .. })
    ));
    // a basin without area: NaN aspect ratio (documented), not a panic
    let none = Contraction {
        inside: |_x: f64, _y: f64| false,
    };
    let rb = radial_basin(&none, &c, [0, 1], one, &opts(8), &CRIT).unwrap();
    assert!(rb.radii.iter().all(|&r| r == 0.0));
    assert!(rb.aspect_ratio().is_none());
}
