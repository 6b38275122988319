//! The datasheet: stiffness ranges and energy costs against closed forms.

use approx::assert_relative_eq;
use vsa_designs::{
    Antagonistic, DatasheetSpec, Error, QuadraticSpringParams, VsaUt, VsaUtParams, datasheet,
};

/// Closed forms vs grid values at grid nodes: round-off only.
const EXACT_TOL: f64 = 1e-10;

fn spec(q_box: Vec<(f64, f64)>) -> DatasheetSpec {
    DatasheetSpec {
        q_box,
        grid: 11,
        r_guess: 0.0,
        held_load: 0.0,
        presets: 3,
        max_deflection: 0.05,
        curve_points: 7,
        path_points: 30,
    }
}

#[test]
fn antagonistic_stiffness_change_costs_the_preload_energy() {
    let (k, rad) = (1.0, 1.0);
    let d = Antagonistic::new(QuadraticSpringParams {
        spring_constant: k,
        pulley_radius: rad,
    })
    .unwrap();
    let sheet = datasheet(&d, &spec(vec![(0.2, 1.0), (0.2, 1.0)])).unwrap();
    // unloaded: s1 = s2 = (q1 + q2)/2, K = 2kR²(q1 + q2), H = (2k/3) ((q1 + q2)/2)³
    assert_relative_eq!(
        sheet.stiffness_min,
        2.0 * k * rad * rad * 0.4,
        epsilon = EXACT_TOL
    );
    assert_relative_eq!(
        sheet.stiffness_max,
        2.0 * k * rad * rad * 2.0,
        epsilon = EXACT_TOL
    );
    let h = |sum: f64| 2.0 * k / 3.0 * (sum / 2.0_f64).powi(3);
    let c = &sheet.stiffness_change;
    assert_relative_eq!(c.net_energy, h(2.0) - h(0.4), epsilon = EXACT_TOL);
    // H̄_eq grows monotonically along both paths: cost = net change
    assert_relative_eq!(c.cheapest_path.unwrap(), c.net_energy, epsilon = EXACT_TOL);
    assert_relative_eq!(c.naive_path.unwrap(), c.net_energy, epsilon = EXACT_TOL);
    assert_eq!(sheet.curves.len(), 3);
    // the curves pass through F = 0 at zero deflection with slope −K
    for cv in &sheet.curves {
        let mid = cv.points[cv.points.len() / 2];
        assert!(mid.deflection.abs() < EXACT_TOL && mid.force.abs() < EXACT_TOL);
    }
    let md = sheet.to_markdown();
    assert!(md.contains("stiffness range"));
    #[cfg(feature = "serde")]
    let json: serde_json::Value = serde_json::from_str(&sheet.to_json().unwrap()).unwrap();
    #[cfg(feature = "serde")]
    assert!(json["stiffness_max"].as_f64().unwrap() > 3.9);
}

#[test]
fn lever_arm_changes_stiffness_for_free_when_unloaded() {
    let d = VsaUt::new(VsaUtParams::report_d5_1()).unwrap();
    let sheet = datasheet(&d, &spec(vec![(0.3, 1.2), (-0.1, 0.1)])).unwrap();
    assert_relative_eq!(sheet.stiffness_max, 1.0 / (0.3 * 0.3), epsilon = EXACT_TOL);
    assert_relative_eq!(sheet.stiffness_min, 1.0 / (1.2 * 1.2), epsilon = EXACT_TOL);
    assert_eq!(sheet.stiffness_change.cheapest_path, Some(0.0));
    assert_eq!(sheet.stiffness_change.net_energy, 0.0);
}

#[test]
fn bad_specs_are_typed_errors() {
    let d = VsaUt::new(VsaUtParams::report_d5_1()).unwrap();
    assert!(matches!(
        datasheet(&d, &spec(vec![(1.0, 0.3), (-0.1, 0.1)])),
        Err(Error::InvalidRange { .. })
    ));
    let mut s = spec(vec![(0.3, 1.2), (-0.1, 0.1)]);
    s.max_deflection = 0.0;
    assert!(matches!(datasheet(&d, &s), Err(Error::NonPositive { .. })));
    // a box entirely outside the domain (q1 < 0)
    assert!(matches!(
        datasheet(&d, &spec(vec![(-1.0, -0.5), (-0.1, 0.1)])),
        Err(Error::InvalidRange { .. })
    ));
}

/// Under a held load F0 the lever design pays ½F0²(1/K_a − 1/K_b) along a path that keeps q2
/// (the output yields against the load); the cheapest path never costs more than the naive one.
#[test]
fn lever_arm_under_load_cost_follows_the_work_balance() {
    let d = VsaUt::new(VsaUtParams::report_d5_1()).unwrap();
    let mut s = spec(vec![(0.3, 1.2), (-0.1, 0.1)]);
    let f0 = 0.02;
    s.held_load = f0;
    s.grid = 31;
    let sheet = datasheet(&d, &s).unwrap();
    let (ka, kb) = (sheet.stiffness_min, sheet.stiffness_max);
    let c = &sheet.stiffness_change;
    // the K extremes lie on q1 alone; with equal q2: net W = ½F0²(1/K_a − 1/K_b)
    assert_relative_eq!(c.q_start[1], c.q_end[1], epsilon = EXACT_TOL);
    assert_relative_eq!(
        c.net_energy,
        0.5 * f0 * f0 * (1.0 / ka - 1.0 / kb),
        epsilon = EXACT_TOL
    );
    assert!(c.naive_path.unwrap() >= c.net_energy - EXACT_TOL);
    assert!(c.cheapest_path.unwrap() <= c.naive_path.unwrap() + EXACT_TOL);
}
