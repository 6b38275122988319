//! The walker engine (`Walker`): the same analyses on the rigid and the compliant walker.
//! Laws: the walker's strides agree with its map; a trial's rules mean what they say; the
//! step-down scan and the scan-and-bisect robustness agree; settling reaches a point the map
//! keeps within its tolerance; a drop is a lower landing ground.

use gait_limit_cycle::compliant::{
    CompliantMap, CompliantOptions, CompliantOutcome, CompliantParams, CompliantWalker,
};
use gait_limit_cycle::{
    BasinCriterion, BasinGrid, ConvergenceRule, Differences, Error, FixedPointOptions, MapOutcome,
    PoincareMap, ScanOptions, SettleOptions, SimplestWalker, StrideMap, StrideOptions, Walker,
    WalkerOutcome, basin_of_attraction, basin_of_starts, bisect_transition, difference_jacobian,
    find_fixed_point, settle, step_down_robustness, step_down_scan, trial, walk,
};
use phs_core::ode::Method;

/// Garcia's simplest walker at γ = 0.009 (period one, stable).
fn simplest() -> (StrideMap<SimplestWalker>, Vec<f64>) {
    let w = SimplestWalker::garcia_1998(0.009).unwrap();
    let map = StrideMap::new(w, StrideOptions::default());
    let fp = find_fixed_point(&map, &w.seed(), &FixedPointOptions::default()).unwrap();
    (map, fp.z)
}

/// The compliant walker's gait at γ = 0.009 (its walker, the section point).
fn compliant() -> (CompliantWalker, Vec<f64>) {
    let gamma = 0.009;
    let w = CompliantWalker::new(CompliantParams::report_d5_1(gamma).unwrap());
    let g = w.gait_at(gamma).unwrap();
    (w, g.cycle.fixed_point.z)
}

fn image(map: &impl PoincareMap, z: &[f64]) -> Vec<f64> {
    match map.apply(z, false).unwrap() {
        MapOutcome::Step { z, .. } => z,
        MapOutcome::Failed { mode } => panic!("{mode:?}"),
    }
}

fn next<W: Walker>(w: &W, s: &W::Start, drop: f64) -> W::Start {
    match w.stride_from(s, drop).unwrap() {
        WalkerOutcome::Step { next, .. } => next,
        WalkerOutcome::Failed { mode, .. } => panic!("{mode:?}"),
    }
}

/// `apply(z) = section_of(next of stride_from(start_at(z), 0))`, bit for bit: the stride and
/// the map are one computation.
#[test]
fn strides_and_the_map_agree_for_both_walkers() {
    let (map, z) = simplest();
    let mut zp = z.clone();
    zp[1] *= 1.01;
    let s = map.start_at(&zp);
    assert_eq!(map.section_of(&s), zp);
    assert_eq!(map.section_of(&next(&map, &s, 0.0)), image(&map, &zp));

    let (w, z) = compliant();
    let cmap = CompliantMap::full(&w, CompliantOptions::default());
    let mut zp = z.clone();
    zp[1] *= 1.01;
    let s = cmap.start_at(&zp);
    assert_eq!(cmap.convergence_dim(), 2);
    assert_eq!(cmap.section_of(&next(&cmap, &s, 0.0)), image(&cmap, &zp));
}

/// A drop of h lowers the landing ground by h: the compliant stride from the same state with
/// `next_ground = −h` is the same stride.
#[test]
fn a_drop_is_a_lower_landing_ground() {
    let (w, z) = compliant();
    let opts = CompliantOptions::default();
    let cmap = CompliantMap::full(&w, opts.clone());
    let s = cmap.start_at(&z);
    let mut low = s.clone();
    low.next_ground = -1e-3;
    let CompliantOutcome::Step(direct) = w.stride(&low, &opts).unwrap() else {
        panic!("the 1 mm step-down stride fails")
    };
    let WalkerOutcome::Step { next, stride } = cmap.stride_from(&s, 1e-3).unwrap() else {
        panic!("the 1 mm step-down stride fails")
    };
    assert_eq!(next, direct.next);
    assert_eq!(stride.duration, direct.duration);
    // the step-down stride lasts longer than the level one (the foot falls 1 mm further)
    let WalkerOutcome::Step { stride: level, .. } = cmap.stride_from(&s, 0.0).unwrap() else {
        panic!()
    };
    assert!(stride.duration > level.duration);
    // a walk with the drop at stride 0 starts with the same stride
    let r = walk(&cmap, &s, 2, |k| if k == 0 { 1e-3 } else { 0.0 }).unwrap();
    assert_eq!(r.strides[0].next, direct.next);
    assert!(r.failure.is_none() && r.strides.len() == 2);
    assert!(matches!(
        cmap.stride_from(&s, f64::NAN),
        Err(Error::NonFinite { .. })
    ));
}

/// First entry stops at the first section within the tolerance; after-all-strides walks all
/// of them and tests the last. From the fixed point both converge, first entry at once.
#[test]
fn the_two_convergence_rules() {
    let (map, z) = simplest();
    let centre = std::slice::from_ref(&z);
    let first = BasinCriterion::first_entry(30, 1e-6);
    let all = BasinCriterion {
        rule: ConvergenceRule::AfterAllStrides,
        ..first
    };
    let at = trial(&map, &map.start_at(&z), 0.0, centre, &first).unwrap();
    assert!(at.inside && at.steps == 1, "{at:?}");
    let at = trial(&map, &map.start_at(&z), 0.0, centre, &all).unwrap();
    assert!(at.inside && at.steps == 30, "{at:?}");
    // a perturbed start: first entry needs k strides, and the map iterate k is within tol
    let mut zp = z.clone();
    zp[1] += 2e-3;
    let c = trial(&map, &map.start_at(&zp), 0.0, centre, &first).unwrap();
    assert!(c.inside && c.steps > 1 && c.steps < 30, "{c:?}");
    let mut zk = zp.clone();
    for _ in 0..c.steps {
        zk = image(&map, &zk);
    }
    let d = zk
        .iter()
        .zip(&z)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(d <= 1e-6, "{d}");
    // on the section-level map the same rule gives the same cell
    let grid = BasinGrid {
        axes: [0, 1],
        ranges: [[0.0, 1e-9], [2e-3, 2e-3 + 1e-9]],
        counts: [2, 2],
    };
    let on_map = basin_of_attraction(&map, &z, &grid, &first, &|| ()).unwrap();
    let on_starts = basin_of_starts(
        &map,
        &grid,
        |d| {
            let mut p = z.clone();
            p[0] += d[0];
            p[1] += d[1];
            Ok(map.start_at(&p))
        },
        centre,
        &first,
        &|| (),
    )
    .unwrap();
    assert_eq!(on_map, on_starts);
    assert_eq!(on_map[0].steps, c.steps);
}

/// The scan's continuous limit brackets the scan-and-bisect robustness to one scan step, and
/// both are deterministic; no centre is a typed error.
#[test]
fn step_down_scan_and_robustness_agree() {
    let (map, z) = simplest();
    let centre = vec![z];
    let crit = BasinCriterion::first_entry(40, 1e-4);
    // the simplest walker at γ = 0.009 recovers from drops up to ≈ 1.6e-3 leg lengths
    let heights: Vec<f64> = (1..=10).map(|k| 2e-4 * k as f64).collect();
    let scan = step_down_scan(&map, &centre, &heights, &crit, true).unwrap();
    let opts = ScanOptions {
        max: 2e-3,
        scan: 10,
        tol: 1e-6,
    };
    let (h, mode) = step_down_robustness(&map, &centre, &opts, &crit).unwrap();
    assert!(scan.continuous <= h && h < scan.continuous + 2e-3 + 1e-12);
    eprintln!("{scan:?} {h} {mode:?}");
    assert!(scan.continuous > 0.0 && mode.is_some() == (h < 0.02));
    assert_eq!(
        scan.recovered.iter().filter(|r| **r).count(),
        scan.recovered.len() - 1,
        "stops at the first failure"
    );
    assert_eq!(
        step_down_robustness(&map, &centre, &opts, &crit).unwrap(),
        (h, mode)
    );
    assert!(matches!(
        step_down_scan(&map, &[], &heights, &crit, true),
        Err(Error::Empty { .. })
    ));
    assert!(matches!(
        step_down_scan(&map, &centre, &[2e-4, 1e-4], &crit, true),
        Err(Error::InvalidRange { .. })
    ));
    assert!(matches!(
        step_down_robustness(&map, &[vec![0.0]], &opts, &crit),
        Err(Error::DimensionMismatch { .. })
    ));
}

/// Settling ends at a point whose next image moves the convergence coordinates by at most
/// the tolerance; the compliant walker at a loose integration tolerance settles near (not at)
/// the tight fixed point.
#[test]
fn settling_reaches_the_loose_maps_cycle() {
    let (w, z) = compliant();
    let loose = CompliantMap::full(
        &w,
        CompliantOptions::new(1e-8, 1e-8, Method::Radau5).unwrap(),
    );
    let opts = SettleOptions::default();
    let s = settle(&loose, &z, &opts).unwrap().expect("settles");
    let n = image(&loose, &s);
    assert!((n[0] - s[0]).abs().max((n[1] - s[1]).abs()) <= 10.0 * opts.tol);
    let none = SettleOptions {
        max_strides: 0,
        ..opts
    };
    assert_eq!(settle(&loose, &z, &none).unwrap(), None);
    assert!(settle(&loose, &z[..3], &opts).is_err());
}

/// Bisection of a threshold: halvings to the transition of a step function.
#[test]
fn bisection_of_a_transition() {
    let t = bisect_transition(0.0, 1.0, 30, |x| Ok(x < 0.3)).unwrap();
    assert!((t - 0.3).abs() < 1e-9);
    assert_eq!(bisect_transition(0.0, 1.0, 0, |_| Ok(true)).unwrap(), 0.5);
    assert!(bisect_transition(f64::NAN, 1.0, 3, |_| Ok(true)).is_err());
}

/// `z ↦ A z + b` with a fixed 3 × 3 `A`.
struct Affine;

impl PoincareMap for Affine {
    fn dim(&self) -> usize {
        3
    }
    fn apply(&self, z: &[f64], _jacobian: bool) -> gait_limit_cycle::Result<MapOutcome> {
        let a = [[0.5, -0.25, 0.125], [0.75, 0.1, -0.5], [0.2, 0.3, 0.4]];
        let z = (0..3)
            .map(|i| (0..3).map(|j| a[i][j] * z[j]).sum::<f64>() + 1.0)
            .collect();
        Ok(MapOutcome::Step {
            z,
            duration: 1.0,
            jacobian: None,
        })
    }
}

/// The difference Jacobians of an affine map are its matrix block, for any step (differences
/// are exact on affine maps up to rounding, 1e-12 for steps ≥ 1e-3); bad
/// coordinates and steps are typed errors.
#[test]
fn difference_jacobians_of_an_affine_map_are_its_block() {
    let z = [0.3, -0.2, 0.9];
    for h in [1e-3, 0.5] {
        for scheme in [Differences::Forward, Differences::Central] {
            let j = difference_jacobian(&Affine, &z, &[2, 0], &[h, -h], scheme).unwrap();
            let want = [[0.4, 0.2], [0.125, 0.5]];
            for r in 0..2 {
                for c in 0..2 {
                    assert!((j[(r, c)] - want[r][c]).abs() < 1e-12, "{j}");
                }
            }
        }
    }
    assert!(difference_jacobian(&Affine, &z, &[3], &[1e-3], Differences::Forward).is_err());
    assert!(difference_jacobian(&Affine, &z, &[0], &[0.0], Differences::Forward).is_err());
    assert!(difference_jacobian(&Affine, &z, &[0, 1], &[1e-3], Differences::Forward).is_err());
    assert!(difference_jacobian(&Affine, &z[..2], &[0], &[1e-3], Differences::Forward).is_err());
}

/// The aspect ratio of the grid cells inside an ellipse with semi-axes 2 and 1 is 2 (to the
/// grid's resolution: 101 × 101 points, 1 %); a disc's is 1; scaling an axis rescales it.
#[test]
fn basin_aspect_ratio_of_an_ellipse() {
    let grid = BasinGrid {
        axes: [0, 1],
        ranges: [[-3.0, 3.0], [-3.0, 3.0]],
        counts: [101, 101],
    };
    let cells = |a: f64, b: f64| -> Vec<gait_limit_cycle::BasinCell> {
        (0..101 * 101)
            .map(|k| {
                let d = grid.deviation(k % 101, k / 101);
                gait_limit_cycle::BasinCell {
                    inside: (d[0] / a).powi(2) + (d[1] / b).powi(2) <= 1.0,
                    steps: 1,
                    failure: None,
                }
            })
            .collect()
    };
    let e = cells(2.0, 1.0);
    let r = gait_limit_cycle::basin_aspect_ratio(&grid, &e, [1.0, 1.0])
        .unwrap()
        .unwrap();
    assert!((r - 2.0).abs() < 0.02, "{r}");
    let r = gait_limit_cycle::basin_aspect_ratio(&grid, &e, [2.0, 1.0])
        .unwrap()
        .unwrap();
    assert!((r - 1.0).abs() < 0.01, "{r}");
    let r = gait_limit_cycle::basin_aspect_ratio(&grid, &cells(1.5, 1.5), [1.0, 1.0])
        .unwrap()
        .unwrap();
    assert!((r - 1.0).abs() < 0.01, "{r}");
    assert!(matches!(
        gait_limit_cycle::basin_aspect_ratio(&grid, &e[..10], [1.0, 1.0]),
        Err(Error::DimensionMismatch { .. })
    ));
    assert!(gait_limit_cycle::basin_aspect_ratio(&grid, &e, [0.0, 1.0]).is_err());
    // a thin line of inside cells has no principal axes: no ratio
    assert_eq!(
        gait_limit_cycle::basin_aspect_ratio(&grid, &cells(2.0, 0.01), [1.0, 1.0]),
        Ok(None)
    );
}
