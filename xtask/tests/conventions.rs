//! The conventions of ARCHITECTURE.md ("Conventions") that span crates which cannot see each
//! other: one value of g, and one definition of the shared proptest strategies.

use proptest::strategy::{Strategy, ValueTree};
use proptest::test_runner::TestRunner;

/// One value of g: the crates that depend on no workspace crate define the same `f64` as
/// phs-core, and every model whose gravity is a parameter defaults to it.
#[test]
fn one_gravity_constant() {
    let g = phs_core::STANDARD_GRAVITY;
    assert_eq!(g, 9.806_65);
    for (name, v) in [
        ("screw-zmp", screw_zmp::STANDARD_GRAVITY),
        ("human-gait-data", human_gait_data::STANDARD_GRAVITY),
        ("hexapod-cpg", hexapod_cpg::STANDARD_GRAVITY),
        (
            "gait-limit-cycle CompassParams::report_d5_1",
            gait_limit_cycle::CompassParams::report_d5_1(0.009)
                .unwrap()
                .gravity,
        ),
        (
            "gait-limit-cycle CompliantParams::report_d5_1",
            gait_limit_cycle::compliant::CompliantParams::report_d5_1(0.009)
                .unwrap()
                .gravity,
        ),
        (
            "hexapod-cpg HexapodParams::new",
            hexapod_cpg::HexapodParams::new(hexapod_cpg::LegConcept::Slip).gravity,
        ),
        (
            "screw-zmp CentroidalMotion::gravity_down_z",
            -screw_zmp::CentroidalMotion::gravity_down_z().z,
        ),
    ] {
        assert_eq!(v.to_bits(), g.to_bits(), "{name}: g = {v}");
    }
}

/// `screw_zmp::testing` repeats `phs_core::testing`'s scalar strategy and configuration
/// (screw-zmp depends on no workspace crate): both draw the same values, bit for bit.
#[test]
fn shared_strategies_agree_across_crates() {
    let cfg = phs_core::testing::deterministic(64, 0x5eed);
    let (a, b) = (
        phs_core::testing::wild_f64(),
        screw_zmp::testing::wild_f64(),
    );
    let mut ra = TestRunner::new(cfg.clone());
    let mut rb = TestRunner::new(screw_zmp::testing::deterministic(64, 0x5eed));
    for _ in 0..10_000 {
        let x = a.new_tree(&mut ra).unwrap().current();
        let y = b.new_tree(&mut rb).unwrap().current();
        assert_eq!(x.to_bits(), y.to_bits());
    }
    let c = screw_zmp::testing::deterministic(64, 0x5eed);
    assert_eq!(
        (
            cfg.cases,
            cfg.rng_algorithm,
            cfg.rng_seed,
            cfg.failure_persistence.is_none()
        ),
        (
            c.cases,
            c.rng_algorithm,
            c.rng_seed,
            c.failure_persistence.is_none()
        )
    );
}
