//! Bounded memory and time with the default options, and typed errors for inputs of the wrong
//! length.
//!
//! * `walk` (here of the compliant walker) reserves room for at most 1024 strides up front: `steps = usize::MAX`
//!   panicked ("capacity overflow") and 2·10⁹ aborted the process before the first stride.
//! * Compliant strides with the *default* `CompliantOptions` (Radau5, its step budget) from
//!   perturbed starts: each case returns a step, a typed failure or a typed error.
//! * A state, seed, guess, centre or direction of the wrong length is
//!   `Error::DimensionMismatch` with `expected` the model's dimension and `found` the length
//!   given (a short `largest_disturbance` direction was silently truncated; the others,
//!   `find_fixed_point`'s seed among them, were `assert!` panics).

use gait_limit_cycle::compliant::{
    CompliantMap, CompliantOptions, CompliantOutcome, CompliantParams, CompliantWalker,
    GaitOptions, seed_from_rigid,
};
use gait_limit_cycle::{
    Autonomous, BasinCriterion, BasinGrid, CompassWalker, CycleOptions, Direction, Error,
    FixedPointOptions, ScanOptions, Section, StrideMap, StrideOptions, VanDerPol,
    basin_of_attraction, cycle_extremes, find_fixed_point, find_limit_cycle, largest_disturbance,
    simulate_stride, stride_trajectory, walk,
};
use proptest::prelude::*;

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        // deterministic: fixed seed, no persistence files
        failure_persistence: None,
        rng_algorithm: prop::test_runner::RngAlgorithm::ChaCha,
        rng_seed: prop::test_runner::RngSeed::Fixed(0x9a17),
        ..ProptestConfig::default()
    }
}

fn dimension_mismatch(e: &Error, name: &str, len: usize, dim: usize) -> bool {
    matches!(e, Error::DimensionMismatch { name: n, expected, got }
        if *n == name && *got == len && *expected == dim)
}

const GAMMA: f64 = 0.009;

fn walker_and_seed() -> (CompliantWalker, Vec<f64>) {
    let rw = CompassWalker::report_d5_1(GAMMA).unwrap();
    let map = StrideMap::new(&rw, StrideOptions::default());
    let rigid = find_fixed_point(&map, &rw.seed(), &FixedPointOptions::default())
        .unwrap()
        .z;
    let w = CompliantWalker::new(CompliantParams::report_d5_1(GAMMA).unwrap());
    let seed = seed_from_rigid(&w, &rigid);
    (w, seed)
}

#[test]
fn a_walk_of_any_length_allocates_only_what_it_walks() {
    let (w, seed) = walker_and_seed();
    let opts = CompliantOptions::default();
    let start = CompliantMap::full(&w, opts.clone()).coords().lift(&seed);
    // the first landing ground is 5 cm higher: the swing foot scuffs in stride 0
    for steps in [usize::MAX, 2_000_000_000] {
        let map = CompliantMap::full(&w, opts.clone());
        let report = walk(&map, &start, steps, |_| -0.05).unwrap();
        assert!(report.strides.is_empty());
        assert_eq!(report.failure.map(|f| f.0), Some(0));
    }
    let mut short = start.clone();
    short.x.pop();
    let e = w.stride(&short, &opts).unwrap_err();
    assert!(
        dimension_mismatch(&e, "start state (length)", short.x.len(), start.x.len()),
        "{e:?}"
    );
}

#[test]
fn wrong_lengths_are_typed_errors() {
    let rw = CompassWalker::report_d5_1(GAMMA).unwrap();
    let map = StrideMap::new(&rw, StrideOptions::default());
    let seed = rw.seed();
    let r = seed.len();
    let criterion = BasinCriterion::default();
    let scan = ScanOptions {
        max: 0.1,
        scan: 4,
        tol: 1e-3,
    };
    for len in [0, r - 1, r + 1] {
        let v = vec![0.0; len];
        let e = largest_disturbance(&map, &seed, &v, &scan, &criterion).unwrap_err();
        assert!(
            dimension_mismatch(&e, "direction (length)", len, r),
            "{e:?}"
        );
        let e = largest_disturbance(&map, &v, &seed, &scan, &criterion).unwrap_err();
        assert!(dimension_mismatch(&e, "center (length)", len, r), "{e:?}");
        let grid = BasinGrid {
            axes: [0, 1],
            ranges: [[-0.01, 0.01], [-0.01, 0.01]],
            counts: [2, 2],
        };
        let e = basin_of_attraction(&map, &v, &grid, &criterion, &|| ()).unwrap_err();
        assert!(dimension_mismatch(&e, "center (length)", len, r), "{e:?}");
        let e = find_fixed_point(&map, &v, &FixedPointOptions::default()).unwrap_err();
        assert!(dimension_mismatch(&e, "seed (length)", len, r), "{e:?}");
    }
    let n = rw.dim();
    for len in [0, n - 1, n + 1] {
        let x = vec![0.1; len];
        let e = simulate_stride(&rw, &x, false, &StrideOptions::default()).unwrap_err();
        assert!(dimension_mismatch(&e, "x0 (length)", len, n), "{e:?}");
        let e = stride_trajectory(&rw, &x, 0.01, &StrideOptions::default()).unwrap_err();
        assert!(dimension_mismatch(&e, "x0 (length)", len, n), "{e:?}");
    }
    let vdp = VanDerPol::new(1.0, 1.0).unwrap();
    let sec = Section::coordinate(2, 1, 0.0, Direction::Falling);
    let opts = CycleOptions::default();
    for len in [0, 1, 3] {
        let e = find_limit_cycle(&vdp, &vec![0.1; len], &sec, &opts).unwrap_err();
        assert!(dimension_mismatch(&e, "x_guess (length)", len, 2), "{e:?}");
    }
    let bad_section = Section::coordinate(3, 1, 0.0, Direction::Falling);
    let e = find_limit_cycle(&vdp, &[0.1, 0.0], &bad_section, &opts).unwrap_err();
    assert!(
        dimension_mismatch(&e, "section normal (length)", 3, 2),
        "{e:?}"
    );
    let cycle = find_limit_cycle(&vdp, &[0.1, 0.0], &sec, &opts).unwrap();
    let e = cycle_extremes(&vdp, &cycle, 2, &opts.solver).unwrap_err();
    assert!(
        matches!(
            e,
            Error::InvalidCount {
                count: 2,
                min: 0,
                max: 1,
                ..
            }
        ),
        "{e:?}"
    );
}

proptest! {
    #![proptest_config(config(6))]

    /// Default options: a stride from a start perturbed by up to ±20 % per coordinate is a
    /// step with finite values, a typed failure, or a typed error.
    #[test]
    fn compliant_strides_with_default_options_return(
        scale in prop::collection::vec(0.8..1.2f64, 8),
    ) {
        let (w, seed) = walker_and_seed();
        let opts = CompliantOptions::default();
        let z: Vec<f64> = seed.iter().zip(scale.iter().cycle()).map(|(s, f)| s * f).collect();
        let start = CompliantMap::full(&w, opts.clone()).coords().lift(&z);
        match w.stride(&start, &opts) {
            Ok(CompliantOutcome::Step(s)) => {
                prop_assert!(s.next.x.iter().all(|v| v.is_finite()));
                prop_assert!(s.speed().is_finite());
            }
            Ok(CompliantOutcome::Failed { t, .. }) => prop_assert!(t.is_finite()),
            Err(e) => prop_assert!(matches!(e, Error::Phs(_) | Error::NonFinite { .. }), "{e:?}"),
        }
    }
}

/// A transient of any length is refused before the first stride when above the cap (it
/// bounded nothing: `usize::MAX` strides would run for ever).
#[test]
fn gait_from_refuses_an_unbounded_transient() {
    let (w, seed) = walker_and_seed();
    let opts = gait_limit_cycle::compliant::CompliantOptions::default();
    for transient in [
        gait_limit_cycle::compliant::MAX_TRANSIENT_STRIDES + 1,
        usize::MAX,
    ] {
        let r = w
            .gait_from(
                &seed,
                &GaitOptions {
                    transient,
                    tol: 1e-9,
                    integrator: opts.clone(),
                },
            )
            .map(|g| g.cycle);
        assert!(
            matches!(r, Err(Error::InvalidCount { count, .. }) if count == transient),
            "{r:?}"
        );
    }
}
