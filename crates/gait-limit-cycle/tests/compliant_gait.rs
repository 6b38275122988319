//! `CompliantWalker::gait_at`: the one-call gait equals the step-by-step pipeline (rigid seed,
//! transient, Newton with sensitivities), with named section coordinates.

use gait_limit_cycle::compliant::{
    CompliantOptions, CompliantParams, CompliantWalker, GaitOptions, SectionState, seed_from_rigid,
};
use gait_limit_cycle::{
    CompassWalker, Error, FixedPointOptions, StrideMap, StrideOptions, find_fixed_point,
};
use phs_core::ode::Method;

#[test]
fn gait_at_equals_the_step_by_step_pipeline() {
    let gamma = 0.009;
    // built on another slope: gait_at moves the walker to the requested one
    let w = CompliantWalker::new(CompliantParams::report_d5_1(0.012).unwrap());
    let gait = w.gait_at(gamma).unwrap();

    let rw = CompassWalker::report_d5_1(gamma).unwrap();
    let map = StrideMap::new(&rw, StrideOptions::default());
    let rigid = find_fixed_point(&map, &rw.seed(), &FixedPointOptions::default()).unwrap();
    let w9 = CompliantWalker::new(CompliantParams::report_d5_1(gamma).unwrap());
    let o = CompliantOptions::new(1e-12, 1e-12, Method::Radau5).unwrap();
    let c = w9
        .gait_from(
            &seed_from_rigid(&w9, &rigid.z),
            &GaitOptions {
                transient: 10,
                tol: 1e-9,
                integrator: o.clone(),
            },
        )
        .map(|g| g.cycle)
        .unwrap();

    // the same calls with the same parameters: identical results
    assert_eq!(gait.cycle, c);
    assert_eq!(gait.multipliers, c.fixed_point.eigenvalues);
    assert_eq!(gait.section.to_coordinates(), c.fixed_point.z);
    assert_eq!(gait.section.theta, c.fixed_point.z[0]);
    assert_eq!(gait.section.theta_dot, c.fixed_point.z[1]);
    assert_eq!(gait.section.penetration, c.fixed_point.z[3]);
    assert!(gait.section.legs.is_none());
    assert_eq!(gait.period, c.stride.duration);
    assert_eq!(gait.speed, c.stride.speed());
    assert_eq!(gait.modes.modes.len(), 8);
    assert_eq!(gait.modes.coordinates[1].name, "θ̇");
    assert!(gait.is_stable());
    assert_eq!(gait.slope_rad, gamma);
}

#[test]
fn section_state_round_trips_and_rejects_other_lengths() {
    let w: Vec<f64> = (0..12).map(|k| 0.1 * k as f64).collect();
    let s = SectionState::from_coordinates(&w).unwrap();
    assert_eq!(s.to_coordinates(), w);
    assert_eq!(s.legs.unwrap().swing_rate, w[11]);
    let s8 = SectionState::from_coordinates(&w[..8]).unwrap();
    assert_eq!(s8.to_coordinates(), w[..8].to_vec());
    for n in [0, 7, 9, 11, 13] {
        assert!(matches!(
            SectionState::from_coordinates(&vec![0.0; n]),
            Err(Error::DimensionMismatch { got, .. }) if got == n
        ));
    }
}
