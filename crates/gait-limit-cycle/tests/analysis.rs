//! Continuation, period doubling, basins and step-down on the simplest walker (quick sizes).

use gait_limit_cycle::{
    BasinCriterion, BasinGrid, BifurcationKind, ContinuationOptions, PeriodOptions, Periodicity,
    ScanOptions, SimplestWalker, StrideMap, StrideOptions, basin_of_attraction, continue_branch,
    detect_period, largest_disturbance, step_down_robustness,
};

fn map_at(g: f64) -> gait_limit_cycle::Result<StrideMap<SimplestWalker>> {
    Ok(StrideMap::new(
        SimplestWalker::garcia_1998(g)?,
        StrideOptions::default(),
    ))
}

/// Scan options `(max, scan, tol)`.
fn scan(max: f64, scan: usize, tol: f64) -> ScanOptions {
    ScanOptions { max, scan, tol }
}

#[test]
fn period_doubling_is_detected_and_period_two_follows() {
    let w = SimplestWalker::garcia_1998(0.0145).unwrap();
    let opts = ContinuationOptions {
        step: 2e-4,
        ..Default::default()
    };
    let b = continue_branch(map_at, 0.0145, 0.0160, &w.seed(), 1, &opts).unwrap();
    let pd: Vec<_> = b
        .bifurcations
        .iter()
        .filter(|b| b.kind == BifurcationKind::PeriodDoubling)
        .collect();
    assert_eq!(pd.len(), 1, "{:?}", b.bifurcations);
    let g_pd = pd[0].parameter;
    assert!((0.015..0.0158).contains(&g_pd), "{g_pd}");
    // Just above the flip the attractor has period 2.
    let m = map_at(g_pd + 3e-4).unwrap();
    let last = &b.points.iter().find(|p| p.parameter > g_pd).unwrap().z;
    match detect_period(
        &m,
        last,
        &PeriodOptions {
            transient: 300,
            record: 16,
            max_period: 8,
            tol: 1e-7,
        },
    )
    .unwrap()
    {
        Periodicity::Period { p, .. } => assert_eq!(p, 2),
        other => panic!("expected period 2: {other:?}"),
    }
}

#[test]
fn basin_is_deterministic_and_contains_the_fixed_point() {
    let w = SimplestWalker::garcia_1998(0.009).unwrap();
    let map = StrideMap::new(&w, StrideOptions::default());
    let z = [0.200_310_900_5, -0.199_832_473];
    let grid = BasinGrid {
        axes: [0, 1],
        ranges: [[-0.1, 0.1], [-0.1, 0.1]],
        counts: [5, 5],
    };
    let crit = BasinCriterion {
        steps: 15,
        convergence_tol: None,
        rule: gait_limit_cycle::ConvergenceRule::AfterAllStrides,
    };
    let a = basin_of_attraction(&map, &z, &grid, &crit, &|| {}).unwrap();
    let b = basin_of_attraction(&map, &z, &grid, &crit, &|| {}).unwrap();
    assert_eq!(a, b);
    assert!(a[12].inside, "centre cell");
    assert!(a.iter().any(|c| !c.inside), "some cells fall");
    let (s, mode) =
        largest_disturbance(&map, &z, &[0.0, 1.0], &scan(0.2, 10, 1e-4), &crit).unwrap();
    assert!(s > 0.0 && s < 0.2 && mode.is_some(), "{s} {mode:?}");
}

#[test]
fn step_down_robustness_is_positive() {
    let w = SimplestWalker::garcia_1998(0.009).unwrap();
    let z = [0.200_310_900_5, -0.199_832_473];
    let crit = BasinCriterion {
        steps: 20,
        convergence_tol: Some(1e-3),
        rule: gait_limit_cycle::ConvergenceRule::AfterAllStrides,
    };
    let map = StrideMap::new(w, StrideOptions::default());
    let (h, mode) =
        step_down_robustness(&map, &[z.to_vec()], &scan(0.05, 10, 1e-4), &crit).unwrap();
    assert!(h > 0.0 && h < 0.05, "{h}");
    assert!(mode.is_some());
}

#[test]
fn bad_analysis_inputs_are_typed_errors() {
    use gait_limit_cycle::Error;
    let w = SimplestWalker::garcia_1998(0.009).unwrap();
    let map = StrideMap::new(w, StrideOptions::default());
    let z = [0.200_310_900_5, -0.199_832_473];
    let crit = BasinCriterion::default();
    let bad = BasinGrid {
        axes: [0, 1],
        ranges: [[0.1, -0.1], [-0.1, 0.1]],
        counts: [5, 5],
    };
    assert!(matches!(
        basin_of_attraction(&map, &z, &bad, &crit, &|| {}),
        Err(Error::InvalidRange { .. })
    ));
    let bad_axis = BasinGrid {
        axes: [0, 2],
        ranges: [[-0.1, 0.1], [-0.1, 0.1]],
        counts: [5, 5],
    };
    assert!(basin_of_attraction(&map, &z, &bad_axis, &crit, &|| {}).is_err());
    assert!(matches!(
        continue_branch(map_at, 0.01, 0.005, &z, 1, &ContinuationOptions::default()),
        Err(Error::InvalidRange { .. })
    ));
    assert!(largest_disturbance(&map, &z, &[1.0, 0.0], &scan(-1.0, 10, 1e-4), &crit).is_err());
    assert!(step_down_robustness(&map, &[z.to_vec()], &scan(0.01, 5, 0.0), &crit).is_err());
}

#[test]
fn basin_is_identical_for_any_thread_count() {
    let w = SimplestWalker::garcia_1998(0.009).unwrap();
    let map = StrideMap::new(w, StrideOptions::default());
    let z = [0.200_310_900_5, -0.199_832_473];
    let grid = BasinGrid {
        axes: [0, 1],
        ranges: [[-0.04, 0.04], [-0.04, 0.04]],
        counts: [6, 6],
    };
    let crit = BasinCriterion {
        steps: 10,
        convergence_tol: Some(1e-2),
        rule: gait_limit_cycle::ConvergenceRule::AfterAllStrides,
    };
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| basin_of_attraction(&map, &z, &grid, &crit, &|| {}).unwrap())
    };
    assert_eq!(run(1), run(3));
}

/// A `Walk` yields exactly the iterates of the map (bitwise: the same strides), and ends after
/// the stride that fails.
#[test]
fn walk_yields_the_map_iterates_and_ends_at_a_failure() {
    use gait_limit_cycle::{MapOutcome, PoincareMap, Walk};
    let w = SimplestWalker::garcia_1998(0.009).unwrap();
    let map = StrideMap::new(&w, StrideOptions::default());
    let mut z = vec![0.2005, -0.1998];
    for out in Walk::new(&map, &z.clone()).take(5) {
        let MapOutcome::Step { z: next, .. } = map.apply(&z, false).unwrap() else {
            panic!("stride from the near-cycle start failed")
        };
        match out.unwrap() {
            MapOutcome::Step { z: got, .. } => assert_eq!(got, next),
            other => panic!("expected a step: {other:?}"),
        }
        z = next;
    }
    // far off the cycle the walker falls: one Failed item, then the walk is over
    let mut walk = Walk::new(&map, &[0.21, -0.2]);
    let items: Vec<MapOutcome> = walk.by_ref().take(50).collect::<Result<_, _>>().unwrap();
    assert!(
        matches!(items.last(), Some(MapOutcome::Failed { .. })),
        "{items:?}"
    );
    assert!(
        items[..items.len() - 1]
            .iter()
            .all(|o| matches!(o, MapOutcome::Step { .. }))
    );
    assert!(walk.next().is_none());
}

/// `scan_and_bisect` finds a threshold to its tolerance and reports the failure beyond it; a
/// trial that always succeeds gives `max`.
#[test]
fn scan_and_bisect_finds_a_threshold() {
    use gait_limit_cycle::{FailureMode, scan_and_bisect};
    let opts = scan(1.0, 7, 1e-9);
    let (s, mode) = scan_and_bisect(&opts, |s| {
        Ok((s <= 0.3, (s > 0.3).then_some(FailureMode::Fell)))
    })
    .unwrap();
    assert!((0.3 - 1e-9..=0.3).contains(&s), "{s}");
    assert_eq!(mode, Some(FailureMode::Fell));
    assert_eq!(
        scan_and_bisect(&opts, |_| Ok((true, None))).unwrap(),
        (1.0, None)
    );
    assert!(scan_and_bisect(&scan(0.0, 7, 1e-9), |_| Ok((true, None))).is_err());
}
