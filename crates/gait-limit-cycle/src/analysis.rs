//! Gait analysis on stride maps: continuation in a parameter with period-doubling and fold
//! detection, brute-force bifurcation diagrams, basins of attraction (on a grid and along rays),
//! and directional robustness. Step-down robustness is written on walkers ([`crate::Walker`]).

use nalgebra::Complex;
use rayon::prelude::*;

use crate::error::{Error, Result, ensure_in_open, ensure_positive};
use crate::poincare::inf_norm_diff;

/// Largest `(mu_end − mu0) / min_step` of [`continue_branch`]: 10⁷ (the smallest admissible
/// advance per point, so this bounds the number of corrector solves; 10⁴ points cover a
/// typical branch).
pub const MAX_CONTINUATION_POINTS: usize = 10_000_000;

/// Bisection budget of [`scan_and_bisect`] and [`crate::bisect_transition`]: halving an
/// interval of `f64::MAX` to the smallest subnormal takes < 2100 steps, so this bound is
/// never the binding one for a representable tolerance; it only guards the loop.
pub(crate) const MAX_BISECTIONS: usize = 2_100;
use crate::hybrid::FailureMode;
use crate::poincare::{FixedPointOptions, Iterated, MapOutcome, PoincareMap, find_fixed_point};

/// A detected bifurcation along a branch.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum BifurcationKind {
    /// A real multiplier crossed −1 (period doubling / flip).
    PeriodDoubling,
    /// A real multiplier crossed +1 (fold / saddle-node), or the corrector failed at a turning
    /// point.
    Fold,
    /// A complex pair crossed the unit circle (Neimark–Sacker).
    NeimarkSacker,
}

/// A bifurcation located between two continuation points (linear interpolation of the
/// crossing multiplier).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Bifurcation {
    /// Kind.
    pub kind: BifurcationKind,
    /// Parameter value (interpolated).
    pub parameter: f64,
}

/// One point of a continued branch.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct BranchPoint {
    /// Parameter value.
    pub parameter: f64,
    /// Fixed point of `S^p`.
    pub z: Vec<f64>,
    /// Multipliers (eigenvalues of `D(S^p)`), by decreasing modulus.
    pub eigenvalues: Vec<Complex<f64>>,
}

/// A branch of period-p fixed points.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Branch {
    /// Period p.
    pub period: usize,
    /// Points in order of increasing parameter.
    pub points: Vec<BranchPoint>,
    /// Detected bifurcations.
    pub bifurcations: Vec<Bifurcation>,
}

/// Options of [`continue_branch`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ContinuationOptions {
    /// First parameter step (default 5e-4).
    pub step: f64,
    /// Smallest step before the branch is declared ended (default 1e-6).
    pub min_step: f64,
    /// Corrector options.
    pub fixed_point: FixedPointOptions,
}

impl Default for ContinuationOptions {
    fn default() -> Self {
        Self {
            step: 5e-4,
            min_step: 1e-6,
            fixed_point: FixedPointOptions {
                tol: 1e-11,
                ..FixedPointOptions::default()
            },
        }
    }
}

fn real_extremes(e: &[Complex<f64>]) -> (Option<f64>, Option<f64>, f64) {
    // (most negative real multiplier, largest real multiplier, max modulus of complex ones)
    let mut lo: Option<f64> = None;
    let mut hi: Option<f64> = None;
    let mut cplx = 0.0_f64;
    for z in e {
        if z.im.abs() <= 1e-10 * z.norm().max(1.0) {
            lo = Some(lo.map_or(z.re, |v| v.min(z.re)));
            hi = Some(hi.map_or(z.re, |v| v.max(z.re)));
        } else {
            cplx = cplx.max(z.norm());
        }
    }
    (lo, hi, cplx)
}

fn detect(a: &BranchPoint, b: &BranchPoint) -> Option<Bifurcation> {
    let (la, ha, ca) = real_extremes(&a.eigenvalues);
    let (lb, hb, cb) = real_extremes(&b.eigenvalues);
    let interp = |fa: f64, fb: f64| {
        let s = fa / (fa - fb);
        a.parameter + s * (b.parameter - a.parameter)
    };
    if let (Some(x), Some(y)) = (la, lb)
        && (x + 1.0) * (y + 1.0) < 0.0
    {
        return Some(Bifurcation {
            kind: BifurcationKind::PeriodDoubling,
            parameter: interp(x + 1.0, y + 1.0),
        });
    }
    if let (Some(x), Some(y)) = (ha, hb)
        && (x - 1.0) * (y - 1.0) < 0.0
    {
        return Some(Bifurcation {
            kind: BifurcationKind::Fold,
            parameter: interp(x - 1.0, y - 1.0),
        });
    }
    if ca > 0.0 && cb > 0.0 && (ca - 1.0) * (cb - 1.0) < 0.0 {
        return Some(Bifurcation {
            kind: BifurcationKind::NeimarkSacker,
            parameter: interp(ca - 1.0, cb - 1.0),
        });
    }
    None
}

/// Natural-parameter continuation of the period-`p` fixed point of the family `map_at(μ)` from
/// `(mu0, seed)` up to `mu_end`, with a secant predictor and a Newton corrector; the step is
/// halved when the corrector fails (down to `min_step`, then the branch ends with a
/// [`BifurcationKind::Fold`] at the last parameter reached if the last multiplier is near +1).
///
/// Bounded: each accepted point advances the parameter by at least `min_step / 2` (or to
/// `mu_end`), and between two accepted points the step is halved at most
/// `log₂(step / min_step) + 1` times, so the number of corrector solves is finite; the
/// range is limited to [`MAX_CONTINUATION_POINTS`] `· min_step`.
///
/// # Errors
/// [`Error::InvalidRange`] if `mu_end ≤ mu0`, either is not finite, or
/// `(mu_end − mu0) / min_step` exceeds [`MAX_CONTINUATION_POINTS`];
/// [`Error::NonPositive`] / [`Error::OutOfRange`] for a `step` that is not > 0
/// ([`Error::NonFinite`] if not finite) or a
/// `min_step` outside `(0, step]`; [`Error::InvalidCount`] for `p = 0`; corrector errors at
/// the first point.
pub fn continue_branch<M, F>(
    map_at: F,
    mu0: f64,
    mu_end: f64,
    seed: &[f64],
    p: usize,
    opts: &ContinuationOptions,
) -> Result<Branch>
where
    M: PoincareMap,
    F: Fn(f64) -> Result<M>,
{
    let bad_range = || Error::InvalidRange {
        name: "continuation parameter",
        min: mu0,
        max: mu_end,
        count: 0,
    };
    // ±∞ end points looped forever (`last + h` never reaches ∞, `−∞ + h` never moves)
    if !(mu0.is_finite() && mu_end.is_finite())
        || mu_end.partial_cmp(&mu0) != Some(std::cmp::Ordering::Greater)
    {
        return Err(bad_range());
    }
    ensure_positive("step", opts.step)?;
    // min_step ≤ 0 (or NaN) let the step halve to 0, after which the continuation stood
    // still at one parameter value forever
    ensure_in_open("min_step", opts.min_step, 0.0, f64::INFINITY)?;
    if opts.min_step > opts.step {
        return Err(Error::OutOfRange {
            name: "min_step",
            value: opts.min_step,
            min: 0.0_f64.next_up(),
            max: opts.step,
        });
    }
    let span = (mu_end - mu0) / opts.min_step;
    if span.is_nan() || span > MAX_CONTINUATION_POINTS as f64 {
        return Err(Error::InvalidRange {
            name: "continuation parameter (range / min_step)",
            min: mu0,
            max: mu_end,
            // saturating float → integer conversion
            count: span as usize,
        });
    }
    if p == 0 {
        return Err(Error::InvalidCount {
            name: "period",
            count: 0,
            min: 1,
            max: usize::MAX,
        });
    }
    let solve = |mu: f64, guess: &[f64]| -> Result<BranchPoint> {
        let m = map_at(mu)?;
        let it = Iterated { map: &m, p };
        let fp = find_fixed_point(&it, guess, &opts.fixed_point)?;
        Ok(BranchPoint {
            parameter: mu,
            z: fp.z,
            eigenvalues: fp.eigenvalues,
        })
    };
    let mut points = vec![solve(mu0, seed)?];
    let mut bifurcations = Vec::new();
    let mut h = opts.step;
    while points.last().expect("non-empty").parameter < mu_end {
        let last = points.last().expect("non-empty");
        let mu = (last.parameter + h).min(mu_end);
        let guess: Vec<f64> = if points.len() >= 2 {
            let prev = &points[points.len() - 2];
            let s = (mu - last.parameter) / (last.parameter - prev.parameter);
            last.z
                .iter()
                .zip(&prev.z)
                .map(|(a, b)| a + s * (a - b))
                .collect()
        } else {
            last.z.clone()
        };
        match solve(mu, &guess) {
            Ok(pt) => {
                if let Some(b) = detect(last, &pt) {
                    bifurcations.push(b);
                }
                points.push(pt);
                h = (h * 1.5).min(opts.step);
            }
            Err(_) if h > opts.min_step => h *= 0.5,
            Err(_) => {
                let (_, hi, _) = real_extremes(&last.eigenvalues);
                if hi.is_some_and(|v| v > 0.5) {
                    bifurcations.push(Bifurcation {
                        kind: BifurcationKind::Fold,
                        parameter: last.parameter,
                    });
                }
                break;
            }
        }
    }
    Ok(Branch {
        period: p,
        points,
        bifurcations,
    })
}

/// One column of a brute-force bifurcation diagram.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DiagramColumn {
    /// Parameter value.
    pub parameter: f64,
    /// Recorded iterates after the transient (empty if the walker failed).
    pub points: Vec<Vec<f64>>,
    /// Failure during transient or recording.
    pub failure: Option<FailureMode>,
}

/// Brute-force bifurcation diagram: for each parameter, start from the previous column's last
/// iterate (or `seed` for the first), iterate `transient` strides and record `record`.
///
/// Sequential in the parameter (each column seeds the next: the attractor is followed).
///
/// # Errors
/// Integrator errors; errors of `map_at`; [`Error::InvalidCount`] if `transient + record`
/// overflows `usize`.
pub fn bifurcation_diagram<M, F>(
    map_at: F,
    parameters: &[f64],
    seed: &[f64],
    transient: usize,
    record: usize,
) -> Result<Vec<DiagramColumn>>
where
    M: PoincareMap,
    F: Fn(f64) -> Result<M>,
{
    let total = transient.checked_add(record).ok_or(Error::InvalidCount {
        name: "transient + record iterations",
        count: usize::MAX,
        min: 0,
        max: usize::MAX,
    })?;
    let mut out = Vec::with_capacity(parameters.len());
    let mut start = seed.to_vec();
    for &mu in parameters {
        let m = map_at(mu)?;
        let mut z = start.clone();
        // grows with the recorded iterates (`with_capacity(record)` aborted for huge `record`)
        let mut pts = Vec::new();
        let mut failure = None;
        for k in 0..total {
            match m.apply(&z, false)? {
                MapOutcome::Step { z: n, .. } => z = n,
                MapOutcome::Failed { mode } => {
                    failure = Some(mode);
                    break;
                }
            }
            if k >= transient {
                pts.push(z.clone());
            }
        }
        if failure.is_none() {
            start = z;
        } else {
            pts.clear();
        }
        out.push(DiagramColumn {
            parameter: mu,
            points: pts,
            failure,
        });
    }
    Ok(out)
}

/// When a trial's section state counts as on the cycle ([`BasinCriterion::rule`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum ConvergenceRule {
    /// After the last of the `steps` strides (survival, then closeness), the default.
    #[default]
    AfterAllStrides,
    /// At the first section within `convergence_tol`; the trial stops there (on a stable cycle
    /// a state that close stays close). Without a `convergence_tol` nothing converges early and
    /// every surviving trial counts as inside.
    FirstEntry,
}

/// When an initial condition counts as inside the basin.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct BasinCriterion {
    /// Strides the walker walks at most (the report uses 50, §2.2.2); in a step-down trial the
    /// first of them lands on the lowered ground.
    pub steps: usize,
    /// If set, the iterate must also come within this ∞-distance of the fixed point
    /// (convergence, not only survival), when [`BasinCriterion::rule`] says.
    pub convergence_tol: Option<f64>,
    /// When closeness is tested, default [`ConvergenceRule::AfterAllStrides`].
    pub rule: ConvergenceRule,
}

impl Default for BasinCriterion {
    /// The report's criterion: walk at least 50 steps.
    fn default() -> Self {
        Self {
            steps: 50,
            convergence_tol: None,
            rule: ConvergenceRule::AfterAllStrides,
        }
    }
}

impl BasinCriterion {
    /// Convergence within `tol` in at most `steps` strides, tested at every section
    /// ([`ConvergenceRule::FirstEntry`]).
    pub fn first_entry(steps: usize, tol: f64) -> Self {
        Self {
            steps,
            convergence_tol: Some(tol),
            rule: ConvergenceRule::FirstEntry,
        }
    }
}

/// Outcome of one initial condition.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct BasinCell {
    /// Whether the criterion holds.
    pub inside: bool,
    /// Strides completed.
    pub steps: usize,
    /// Failure mode, if the walker failed.
    pub failure: Option<FailureMode>,
}

/// Test one initial condition `z0` against `criterion` (fixed point `center` for convergence).
///
/// # Errors
/// [`Error::OutOfRange`] for a `convergence_tol` that is NaN or negative (`+∞` means
/// survival only); integrator errors (a non-finite `z0` is [`Error::Phs`] for stride maps).
pub fn basin_cell<M: PoincareMap + ?Sized>(
    map: &M,
    z0: &[f64],
    center: &[f64],
    criterion: &BasinCriterion,
) -> Result<BasinCell> {
    check_criterion(criterion)?;
    let mut z = z0.to_vec();
    for k in 0..criterion.steps {
        match map.apply(&z, false)? {
            MapOutcome::Step { z: n, .. } => z = n,
            MapOutcome::Failed { mode } => {
                return Ok(BasinCell {
                    inside: false,
                    steps: k,
                    failure: Some(mode),
                });
            }
        }
        if criterion.rule == ConvergenceRule::FirstEntry
            && criterion
                .convergence_tol
                .is_some_and(|tol| inf_norm_diff(&z, center) <= tol)
        {
            return Ok(BasinCell {
                inside: true,
                steps: k + 1,
                failure: None,
            });
        }
    }
    let inside = match (criterion.rule, criterion.convergence_tol) {
        (_, None) => true,
        (ConvergenceRule::AfterAllStrides, Some(tol)) => inf_norm_diff(&z, center) <= tol,
        (ConvergenceRule::FirstEntry, Some(_)) => false,
    };
    Ok(BasinCell {
        inside,
        steps: criterion.steps,
        failure: None,
    })
}

/// `convergence_tol` must be ≥ 0 (NaN made every cell "outside" silently).
pub(crate) fn check_criterion(criterion: &BasinCriterion) -> Result<()> {
    if let Some(tol) = criterion.convergence_tol
        && (tol.is_nan() || tol < 0.0)
    {
        return Err(Error::OutOfRange {
            name: "convergence_tol",
            value: tol,
            min: 0.0,
            max: f64::INFINITY,
        });
    }
    Ok(())
}

/// A 2-D grid of deviations `(Δz_a, Δz_b)` around a fixed point on the section (other
/// reduced coordinates at their fixed-point values).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct BasinGrid {
    /// The two reduced coordinates varied.
    pub axes: [usize; 2],
    /// Deviation ranges `[min, max]` of the two axes.
    pub ranges: [[f64; 2]; 2],
    /// Grid points per axis (≥ 2).
    pub counts: [usize; 2],
}

impl BasinGrid {
    /// Deviation of grid point `(i, j)` (an axis with fewer than 2 points gives its range
    /// start; [`basin_of_attraction`] rejects such grids).
    pub fn deviation(&self, i: usize, j: usize) -> [f64; 2] {
        let f = |k: usize, n: usize, r: [f64; 2]| {
            if n < 2 {
                return r[0];
            }
            r[0] + (r[1] - r[0]) * k as f64 / (n - 1) as f64
        };
        [
            f(i, self.counts[0], self.ranges[0]),
            f(j, self.counts[1], self.ranges[1]),
        ]
    }
}

/// `√(σ_max/σ_min)` of the symmetric 2 × 2 second moment `[[sxx, sxy], [sxy, syy]]`; `None`
/// if `σ_min` is not > 0 (collinear points, no area) or a moment is not finite.
fn principal_aspect(sxx: f64, syy: f64, sxy: f64) -> Option<f64> {
    let tr = sxx + syy;
    let det = sxx * syy - sxy * sxy;
    let disc = (tr * tr / 4.0 - det).max(0.0).sqrt();
    let (big, small) = (tr / 2.0 + disc, tr / 2.0 - disc);
    (small > 0.0 && big.is_finite()).then(|| (big / small).sqrt())
}

/// Principal-axis aspect ratio `√(σ_max/σ_min)` of the cells inside a basin on `grid`
/// (`cells` in the order of [`basin_of_attraction`]), the deviations divided by `scale`: the
/// eigenvalues `σ` of the covariance of the inside points. 1 for a disc, `a/b` for an ellipse
/// with semi-axes `a ≥ b`.
///
/// # Errors
/// [`Error::DimensionMismatch`] if `cells` does not have one entry per grid cell;
/// [`Error::NonPositive`] for a scale that is not > 0 ([`Error::NonFinite`] if not finite).
/// `Ok(None)` with fewer than 3 inside cells or collinear ones (no principal axes).
pub fn basin_aspect_ratio(
    grid: &BasinGrid,
    cells: &[BasinCell],
    scale: [f64; 2],
) -> Result<Option<f64>> {
    crate::error::ensure_len(
        "basin cells (length)",
        cells.len(),
        grid.counts[0].saturating_mul(grid.counts[1]),
    )?;
    ensure_positive("aspect scale", scale[0])?;
    ensure_positive("aspect scale", scale[1])?;
    let mut pts = Vec::new();
    for j in 0..grid.counts[1] {
        for i in 0..grid.counts[0] {
            if cells[j * grid.counts[0] + i].inside {
                let d = grid.deviation(i, j);
                pts.push((d[0] / scale[0], d[1] / scale[1]));
            }
        }
    }
    if pts.len() < 3 {
        return Ok(None);
    }
    let n = pts.len() as f64;
    let (mx, my) = pts
        .iter()
        .fold((0.0, 0.0), |a, p| (a.0 + p.0 / n, a.1 + p.1 / n));
    let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
    for p in &pts {
        sxx += (p.0 - mx).powi(2) / n;
        syy += (p.1 - my).powi(2) / n;
        sxy += (p.0 - mx) * (p.1 - my) / n;
    }
    Ok(principal_aspect(sxx, syy, sxy))
}

/// A grid of at least 2 points per axis, at most [`MAX_BASIN_CELLS`] cells, finite increasing
/// ranges and axes below `dim`.
pub(crate) fn check_grid(grid: &BasinGrid, dim: usize) -> Result<()> {
    let cells = grid.counts[0].checked_mul(grid.counts[1]);
    for a in 0..2 {
        if grid.counts[a] < 2
            || cells.is_none_or(|c| c > MAX_BASIN_CELLS)
            || !(grid.ranges[a][0].is_finite() && grid.ranges[a][1].is_finite())
            || grid.axes[a] >= dim
            || grid.ranges[a][1].partial_cmp(&grid.ranges[a][0])
                != Some(std::cmp::Ordering::Greater)
        {
            return Err(Error::InvalidRange {
                name: "basin grid",
                min: grid.ranges[a][0],
                max: grid.ranges[a][1],
                count: grid.counts[a],
            });
        }
    }
    Ok(())
}

/// Basin of attraction on `grid` around `center`: cells in row-major order (`j` outer, `i`
/// inner), evaluated in parallel with rayon and collected in index order (deterministic for any
/// thread count). `progress` is called once per finished cell (from any thread).
///
/// # Errors
/// [`Error::InvalidRange`] for fewer than 2 points per axis, an axis out of range, a
/// non-finite or empty deviation range, or more than [`MAX_BASIN_CELLS`] cells;
/// [`Error::OutOfRange`] for a bad `convergence_tol`; [`Error::DimensionMismatch`] if
/// `center.len() != map.dim()`; integrator errors.
pub fn basin_of_attraction<M: PoincareMap + ?Sized>(
    map: &M,
    center: &[f64],
    grid: &BasinGrid,
    criterion: &BasinCriterion,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<BasinCell>> {
    crate::error::ensure_len("center (length)", center.len(), map.dim())?;
    check_criterion(criterion)?;
    check_grid(grid, map.dim())?;
    let (nx, ny) = (grid.counts[0], grid.counts[1]);
    (0..nx * ny)
        .into_par_iter()
        .map(|k| {
            let (i, j) = (k % nx, k / nx);
            let d = grid.deviation(i, j);
            let mut z = center.to_vec();
            z[grid.axes[0]] += d[0];
            z[grid.axes[1]] += d[1];
            let c = basin_cell(map, &z, center, criterion);
            progress();
            c
        })
        .collect()
}

/// Largest number of cells of [`basin_of_attraction`]: 10⁸ (`counts[0] · counts[1]`
/// overflowed `usize` for huge counts; the report's basin has 900).
pub const MAX_BASIN_CELLS: usize = 100_000_000;

/// Options of a scan-then-bisect search for the largest tolerated disturbance
/// ([`scan_and_bisect`], [`largest_disturbance`], [`crate::step_down_robustness`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ScanOptions {
    /// Largest disturbance tried (the caller's unit), default 1.
    pub max: f64,
    /// Equally spaced disturbances scanned in `(0, max]` before the bisection (at least 1),
    /// default 20.
    pub scan: usize,
    /// Bisection tolerance (the caller's unit), default 1e-4.
    pub tol: f64,
}

impl Default for ScanOptions {
    fn default() -> Self {
        Self {
            max: 1.0,
            scan: 20,
            tol: 1e-4,
        }
    }
}

/// The largest `s ∈ [0, opts.max]` such that `trial(s')` succeeds for every scanned `s' ≤ s`:
/// scan `opts.scan` equally spaced values, then bisect between the last success and the first
/// failure to `opts.tol`. `trial` returns whether the disturbance `s` is tolerated and the
/// failure mode if not. Returns `(s, failure mode just beyond s)` (`None` if every scanned
/// value succeeded).
///
/// Bounded: `opts.scan` trials, then a bisection that stops at `tol`, when the midpoint no
/// longer moves (a `tol` below the spacing of f64 near `s` looped forever), or after 2100
/// halvings.
///
/// # Errors
/// [`Error::NonPositive`] for a `max` or `tol` that is not > 0 ([`Error::NonFinite`] if not
/// finite); errors of `trial`.
pub fn scan_and_bisect(
    opts: &ScanOptions,
    mut trial: impl FnMut(f64) -> Result<(bool, Option<FailureMode>)>,
) -> Result<(f64, Option<FailureMode>)> {
    let s_max = ensure_positive("max", opts.max)?;
    let tol = ensure_positive("tol", opts.tol)?;
    let scan = opts.scan.max(1);
    let mut lo = 0.0;
    let mut hi = None;
    for k in 1..=scan {
        let s = s_max * k as f64 / scan as f64;
        let (ok, failure) = trial(s)?;
        if ok {
            lo = s;
        } else {
            hi = Some((s, failure));
            break;
        }
    }
    let Some((mut h, mut mode)) = hi else {
        return Ok((s_max, None));
    };
    for _ in 0..MAX_BISECTIONS {
        let mid = 0.5 * (lo + h);
        if h - lo <= tol || mid <= lo || mid >= h {
            break;
        }
        let (ok, failure) = trial(mid)?;
        if ok {
            lo = mid;
        } else {
            h = mid;
            mode = failure;
        }
    }
    Ok((lo, mode))
}

/// Largest `s ∈ [0, opts.max]` such that `center + s·direction` still satisfies `criterion`
/// ("the largest applied disturbance with which the walker still converges", report §2.2.2),
/// by [`scan_and_bisect`]. Returns `(s, failure mode just beyond s)`.
///
/// # Errors
/// [`Error::NonPositive`] for bad `opts.max`, `opts.tol`; [`Error::OutOfRange`] for a bad
/// `convergence_tol`; [`Error::DimensionMismatch`] if `center` or `direction` does not have
/// `map.dim()` entries (a short direction was silently truncated); integrator errors.
pub fn largest_disturbance<M: PoincareMap + ?Sized>(
    map: &M,
    center: &[f64],
    direction: &[f64],
    opts: &ScanOptions,
    criterion: &BasinCriterion,
) -> Result<(f64, Option<FailureMode>)> {
    ensure_positive("max", opts.max)?;
    ensure_positive("tol", opts.tol)?;
    check_criterion(criterion)?;
    crate::error::ensure_len("center (length)", center.len(), map.dim())?;
    crate::error::ensure_len("direction (length)", direction.len(), map.dim())?;
    scan_and_bisect(opts, |s| {
        let z: Vec<f64> = center
            .iter()
            .zip(direction)
            .map(|(c, d)| c + s * d)
            .collect();
        basin_cell(map, &z, center, criterion).map(|c| (c.inside, c.failure))
    })
}

/// Options of [`radial_basin`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RadialBasinOptions {
    /// Number of equally spaced directions (≥ 3), default 16 (every 22.5°).
    pub directions: usize,
    /// Largest disturbance tried along a direction, in scaled units, default 1.
    pub s_max: f64,
    /// Scan points of [`largest_disturbance`] before the bisection, default 20.
    pub scan: usize,
    /// Bisection tolerance of the boundary, in scaled units, default 1e-4.
    pub tol: f64,
}

impl Default for RadialBasinOptions {
    fn default() -> Self {
        Self {
            directions: 16,
            s_max: 1.0,
            scan: 20,
            tol: 1e-4,
        }
    }
}

/// A basin of attraction measured along rays from the fixed point in a plane of the section
/// ([`radial_basin`]): the boundary radius along each direction, in units of `scales`.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RadialBasin {
    /// The two section coordinates spanning the plane.
    pub axes: [usize; 2],
    /// Scales of the two coordinates: the ray at angle `a` is `scales ⊙ (cos a, sin a)`.
    pub scales: [f64; 2],
    /// Angles `a_k = 2πk/n` of the rays (rad, in the scaled plane).
    pub angles: Vec<f64>,
    /// Largest disturbance along each ray still meeting the criterion (scaled units).
    pub radii: Vec<f64>,
    /// Failure just beyond each radius (`None` if the ray reached `s_max`).
    pub failures: Vec<Option<FailureMode>>,
}

impl RadialBasin {
    /// The boundary points `r_k (cos a_k, sin a_k)` in the scaled plane, counter-clockwise.
    pub fn boundary(&self) -> Vec<[f64; 2]> {
        self.angles
            .iter()
            .zip(&self.radii)
            .map(|(a, r)| [r * a.cos(), r * a.sin()])
            .collect()
    }

    /// Area, centroid and central second moments `(A, [cx, cy], [Sxx, Syy, Sxy])` of the
    /// star-shaped polygon through the boundary points (Green's theorem; moments per unit
    /// area, so they compare with a point set's covariance).
    fn polygon_moments(&self) -> (f64, [f64; 2], [f64; 3]) {
        let p = self.boundary();
        let n = p.len();
        let (mut a, mut cx, mut cy, mut ixx, mut iyy, mut ixy) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        for k in 0..n {
            let [x0, y0] = p[k];
            let [x1, y1] = p[(k + 1) % n];
            let c = x0 * y1 - x1 * y0;
            a += c / 2.0;
            cx += (x0 + x1) * c / 6.0;
            cy += (y0 + y1) * c / 6.0;
            ixx += (x0 * x0 + x0 * x1 + x1 * x1) * c / 12.0;
            iyy += (y0 * y0 + y0 * y1 + y1 * y1) * c / 12.0;
            ixy += (x0 * y1 + 2.0 * x0 * y0 + 2.0 * x1 * y1 + x1 * y0) * c / 24.0;
        }
        let (mx, my) = (cx / a, cy / a);
        (
            a,
            [mx, my],
            [ixx / a - mx * mx, iyy / a - my * my, ixy / a - mx * my],
        )
    }

    /// Area of the star-shaped polygon through the boundary points (scaled units squared).
    pub fn area(&self) -> f64 {
        self.polygon_moments().0
    }

    /// Principal-axis aspect ratio `√(σ_max/σ_min)` of the polygon's central second moment:
    /// 1 for a disc, `a/b` for an ellipse or rhombus with semi-axes `a ≥ b`; `None` if the
    /// polygon has no area (all radii 0) or degenerates to a segment.
    pub fn aspect_ratio(&self) -> Option<f64> {
        let (a, _, [sxx, syy, sxy]) = self.polygon_moments();
        if a.is_nan() || a <= 0.0 {
            return None;
        }
        principal_aspect(sxx, syy, sxy)
    }
}

/// The basin of attraction around `center` measured along rays in the plane of the section
/// coordinates `axes`: [`largest_disturbance`] along `options.directions` equally spaced
/// directions `d_k = scales ⊙ (cos a_k, sin a_k)`, `a_k = 2πk/n` (other coordinates at
/// `center`), in parallel with rayon and collected in ray order (deterministic for any thread
/// count).
///
/// Unlike a grid ([`basin_of_attraction`]) the boundary along each ray is located by bisection,
/// so the measured shape does not depend on a grid's resolution; the polygon through the
/// boundary points is the part of the basin visible from the fixed point (the star-shaped
/// core: islands beyond the first failure along a ray are not seen).
///
/// # Errors
/// [`Error::InvalidCount`] for fewer than 3 directions or an axis outside the section (or
/// both axes equal); [`Error::NonPositive`] for a scale, `s_max` or `tol` that is not finite
/// and > 0; [`Error::OutOfRange`] for a bad `convergence_tol`; [`Error::DimensionMismatch`]
/// if `center.len() != map.dim()`; integrator errors.
pub fn radial_basin<M: PoincareMap + ?Sized>(
    map: &M,
    center: &[f64],
    axes: [usize; 2],
    scales: [f64; 2],
    options: &RadialBasinOptions,
    criterion: &BasinCriterion,
) -> Result<RadialBasin> {
    let dim = map.dim();
    crate::error::ensure_len("center (length)", center.len(), dim)?;
    let n = options.directions;
    if n < 3 {
        return Err(Error::InvalidCount {
            name: "radial basin directions",
            count: n,
            min: 3,
            max: usize::MAX,
        });
    }
    for (k, &a) in axes.iter().enumerate() {
        if a >= dim || (k == 1 && a == axes[0]) {
            return Err(Error::InvalidCount {
                name: "radial basin axis (distinct, below the section dimension)",
                count: a,
                min: 0,
                max: dim.saturating_sub(1),
            });
        }
    }
    ensure_positive("radial basin scale", scales[0])?;
    ensure_positive("radial basin scale", scales[1])?;
    ensure_positive("s_max", options.s_max)?;
    ensure_positive("tol", options.tol)?;
    check_criterion(criterion)?;
    let angles: Vec<f64> = (0..n)
        .map(|k| 2.0 * std::f64::consts::PI * k as f64 / n as f64)
        .collect();
    let rays: Vec<(f64, Option<FailureMode>)> = angles
        .par_iter()
        .map(|a| {
            let mut d = vec![0.0; dim];
            d[axes[0]] = scales[0] * a.cos();
            d[axes[1]] = scales[1] * a.sin();
            let scan = ScanOptions {
                max: options.s_max,
                scan: options.scan,
                tol: options.tol,
            };
            largest_disturbance(map, center, &d, &scan, criterion)
        })
        .collect::<Result<_>>()?;
    let (radii, failures) = rays.into_iter().unzip();
    Ok(RadialBasin {
        axes,
        scales,
        angles,
        radii,
        failures,
    })
}
