//! One engine for every walker: strides from full section states on possibly lowered ground,
//! and the analyses written once against it (walks, convergence trials, settling, step-down
//! scans and robustness, basins of trial starts).
//!
//! A [`Walker`] is a [`PoincareMap`] (so fixed points, multipliers, Floquet modes, period
//! detection, basins on the section and continuation apply to it) that also exposes the full
//! state a stride starts from ([`Walker::Start`]) and strides on ground lowered by a given
//! height. The rigid walkers implement it through [`StrideMap`] (any [`StepDown`] hybrid
//! system: one continuous mode, guarded resets), the compliant walker through
//! [`crate::compliant::CompliantMap`] (four contact modes of the swing foot per stride, guarded
//! switches between them, [`crate::compliant::SwingMode`]). A user's walker gets every
//! analysis by implementing [`StepDown`] (see `examples/user_walker.rs`) or [`Walker`] itself.
//!
//! ```text
//! start_at(z) = s₀ → stride_from(s₀, h₀) → s₁ → stride_from(s₁, 0) → s₂ → …
//! converged at stride k   ⇔   ‖section_of(s_k) − c‖∞ ≤ tol on the first convergence_dim()
//!                             coordinates, for a centre c of the orbit
//! ```

use crate::analysis::{BasinCell, BasinCriterion, BasinGrid, ConvergenceRule, ScanOptions};
use crate::error::{Error, Result, ensure_len, ensure_positive};
use crate::hybrid::{FailureMode, HybridSystem, Stride, StrideOutcome, simulate_stride};
use crate::poincare::{PoincareMap, SectionChart, StrideMap};
use rayon::prelude::*;

/// Outcome of one stride of a [`Walker`].
#[derive(Debug, Clone, PartialEq)]
pub enum WalkerOutcome<S, R> {
    /// The stride reached the next section.
    Step {
        /// The state the next stride starts from (after the reset / leg swap).
        next: S,
        /// The walker's record of the stride (ledger, duration, …).
        stride: R,
    },
    /// The stride failed (a typed outcome, not an error).
    Failed {
        /// Why.
        mode: FailureMode,
        /// Time since the stride's start (model time unit).
        t: f64,
    },
}

/// A walker: a stride map on its section coordinates that also strides from full states, on
/// ground that may be lowered for one stride.
///
/// Consistency: `apply(z)` is `section_of(next)` of `stride_from(start_at(z), 0)`.
pub trait Walker: PoincareMap {
    /// The full state at a section, what a stride starts from.
    type Start: Clone + Send + Sync;
    /// What one stride reports.
    type Stride: Send;
    /// The start state at section coordinates `z` (`dim()` entries).
    fn start_at(&self, z: &[f64]) -> Self::Start;
    /// The section coordinates (`dim()` entries) of a start state.
    fn section_of(&self, start: &Self::Start) -> Vec<f64>;
    /// One stride from `start` whose landing ground is lowered by `drop` (model length unit;
    /// 0: the nominal ground).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite drop; integrator errors.
    fn stride_from(
        &self,
        start: &Self::Start,
        drop: f64,
    ) -> Result<WalkerOutcome<Self::Start, Self::Stride>>;
    /// The leading section coordinates that convergence tests compare (default all of them;
    /// the compliant walker compares `θ, θ̇`, the report's reduced state).
    fn convergence_dim(&self) -> usize {
        self.dim()
    }
}

/// A rigid walker whose next heel strike can be on lowered ground: with it, its
/// [`StrideMap`] is a [`Walker`].
pub trait StepDown: HybridSystem + SectionChart + Sync {
    /// The walker with lowered ground (usually `Self`).
    type Dropped: HybridSystem;
    /// The same walker with the ground of the next heel strike lowered by `drop` (model length
    /// unit).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite drop.
    fn with_ground_drop(&self, drop: f64) -> Result<Self::Dropped>;
}

impl<T: StepDown + ?Sized> StepDown for &T {
    type Dropped = T::Dropped;
    fn with_ground_drop(&self, drop: f64) -> Result<Self::Dropped> {
        (**self).with_ground_drop(drop)
    }
}

impl StepDown for crate::walkers::SimplestWalker {
    type Dropped = Self;
    fn with_ground_drop(&self, drop: f64) -> Result<Self> {
        crate::walkers::SimplestWalker::with_ground_drop(self, drop)
    }
}

impl StepDown for crate::walkers::CompassWalker {
    type Dropped = Self;
    fn with_ground_drop(&self, drop: f64) -> Result<Self> {
        crate::walkers::CompassWalker::with_ground_drop(self, drop)
    }
}

/// The rigid walkers: the start state is the full post-reset state `x⁺`, a stride is one
/// [`simulate_stride`] (on [`StepDown::with_ground_drop`] for a nonzero drop).
impl<W: StepDown> Walker for StrideMap<W> {
    type Start = Vec<f64>;
    type Stride = Stride;

    fn start_at(&self, z: &[f64]) -> Vec<f64> {
        let mut x = vec![0.0; self.walker.dim()];
        self.walker.lift(z, &mut x);
        x
    }

    fn section_of(&self, start: &Vec<f64>) -> Vec<f64> {
        let mut z = vec![0.0; self.walker.reduced_dim()];
        self.walker.project(start, &mut z);
        z
    }

    fn stride_from(&self, start: &Vec<f64>, drop: f64) -> Result<WalkerOutcome<Vec<f64>, Stride>> {
        let outcome = if drop == 0.0 {
            simulate_stride(&self.walker, start, false, &self.options)?
        } else {
            let dropped = self.walker.with_ground_drop(drop)?;
            simulate_stride(&dropped, start, false, &self.options)?
        };
        Ok(match outcome {
            StrideOutcome::Step(s) => WalkerOutcome::Step {
                next: s.x_plus.clone(),
                stride: s,
            },
            StrideOutcome::Failed { mode, t, .. } => WalkerOutcome::Failed { mode, t },
        })
    }
}

/// ∞-distance of the leading `n` coordinates of `z` to the nearest of `centres` (NaN
/// propagates: a NaN state is never converged).
fn distance(z: &[f64], centres: &[Vec<f64>], n: usize) -> f64 {
    centres
        .iter()
        .map(|c| crate::poincare::inf_norm_diff(&z[..n], &c[..n]))
        .fold(f64::INFINITY, |m, d| if d.is_nan() { m } else { m.min(d) })
}

/// One trial against `criterion`: strides from `start`, the first on ground lowered by
/// `first_drop`, at most `criterion.steps` in all. Inside iff no stride fails and (if
/// `criterion.convergence_tol` is set) the section state is within it of one of `centres` (the
/// points of the orbit): at any section ([`ConvergenceRule::FirstEntry`], the walk stops there)
/// or after the last stride ([`ConvergenceRule::AfterAllStrides`]). `observe(k, stride, z)` sees
/// every completed stride `k` (0-based) with the section coordinates it ends at. Returns the
/// cell and the state the next stride would start from.
///
/// # Errors
/// [`Error::OutOfRange`] for a bad `convergence_tol`; [`Error::DimensionMismatch`] for a centre
/// without `walker.dim()` entries; integrator errors.
pub fn trial_observed<W: Walker + ?Sized>(
    walker: &W,
    start: &W::Start,
    first_drop: f64,
    centres: &[Vec<f64>],
    criterion: &BasinCriterion,
    mut observe: impl FnMut(usize, &W::Stride, &[f64]),
) -> Result<(BasinCell, W::Start)> {
    crate::analysis::check_criterion(criterion)?;
    for c in centres {
        ensure_len("centre (length)", c.len(), walker.dim())?;
    }
    let n = walker.convergence_dim().min(walker.dim());
    let tol = criterion.convergence_tol;
    let mut cur = start.clone();
    let mut z = walker.section_of(&cur);
    for k in 0..criterion.steps {
        let drop = if k == 0 { first_drop } else { 0.0 };
        match walker.stride_from(&cur, drop)? {
            WalkerOutcome::Failed { mode, .. } => {
                let cell = BasinCell {
                    inside: false,
                    steps: k,
                    failure: Some(mode),
                };
                return Ok((cell, cur));
            }
            WalkerOutcome::Step { next, stride } => {
                z = walker.section_of(&next);
                observe(k, &stride, &z);
                cur = next;
                if criterion.rule == ConvergenceRule::FirstEntry
                    && tol.is_some_and(|tol| distance(&z, centres, n) <= tol)
                {
                    let cell = BasinCell {
                        inside: true,
                        steps: k + 1,
                        failure: None,
                    };
                    return Ok((cell, cur));
                }
            }
        }
    }
    let inside = match (criterion.rule, tol) {
        (_, None) => true,
        (ConvergenceRule::AfterAllStrides, Some(tol)) => distance(&z, centres, n) <= tol,
        (ConvergenceRule::FirstEntry, Some(_)) => false,
    };
    let cell = BasinCell {
        inside,
        steps: criterion.steps,
        failure: None,
    };
    Ok((cell, cur))
}

/// [`trial_observed`] without the observer and the final state.
///
/// # Errors
/// As [`trial_observed`].
pub fn trial<W: Walker + ?Sized>(
    walker: &W,
    start: &W::Start,
    first_drop: f64,
    centres: &[Vec<f64>],
    criterion: &BasinCriterion,
) -> Result<BasinCell> {
    trial_observed(walker, start, first_drop, centres, criterion, |_, _, _| {}).map(|t| t.0)
}

/// A multi-stride walk ([`walk`]).
#[derive(Debug, Clone, PartialEq)]
pub struct WalkReport<R> {
    /// The completed strides.
    pub strides: Vec<R>,
    /// The failure that ended the walk: `(stride index, mode, time since that stride's start)`.
    pub failure: Option<(usize, FailureMode, f64)>,
}

/// Strides [`walk`] reserves room for before the first stride; longer walks grow the list.
const WALK_PREALLOCATED_STRIDES: usize = 1024;

/// Walk up to `steps` strides from `start`; stride `k` lands on ground lowered by `drops(k)`
/// (model length unit; 0 for the nominal ground).
///
/// Bounded by `steps` strides, each by the integrator's budget; memory grows with the strides
/// walked, not with `steps`.
///
/// # Errors
/// Integrator errors.
pub fn walk<W: Walker + ?Sized>(
    walker: &W,
    start: &W::Start,
    steps: usize,
    drops: impl Fn(usize) -> f64,
) -> Result<WalkReport<W::Stride>> {
    let mut cur = start.clone();
    // grows with the strides actually walked (`with_capacity(steps)` aborts for huge counts)
    let mut strides = Vec::with_capacity(steps.min(WALK_PREALLOCATED_STRIDES));
    for k in 0..steps {
        match walker.stride_from(&cur, drops(k))? {
            WalkerOutcome::Failed { mode, t } => {
                return Ok(WalkReport {
                    strides,
                    failure: Some((k, mode, t)),
                });
            }
            WalkerOutcome::Step { next, stride } => {
                cur = next;
                strides.push(stride);
            }
        }
    }
    Ok(WalkReport {
        strides,
        failure: None,
    })
}

/// Options of [`settle`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SettleOptions {
    /// Most strides walked, default 60.
    pub max_strides: usize,
    /// Stride-to-stride ∞-change of the convergence coordinates below which the walk has
    /// settled, default 1e-8.
    pub tol: f64,
}

impl Default for SettleOptions {
    fn default() -> Self {
        Self {
            max_strides: 60,
            tol: 1e-8,
        }
    }
}

/// The point where the unperturbed walk from `z` settles: plain map iterations until the
/// stride-to-stride change of the convergence coordinates is at most `opts.tol`. `None` if a
/// stride fails or the walk has not settled after `opts.max_strides`.
///
/// A fixed point found with tight integration tolerances is not the fixed point of the map
/// integrated with the looser ones of long trials; trials measured against the settled point
/// see the cycle their own integration converges to.
///
/// # Errors
/// [`Error::NonPositive`] for a `tol` that is not > 0; [`Error::DimensionMismatch`] for `z`
/// without `walker.dim()` entries; integrator errors.
pub fn settle<W: Walker + ?Sized>(
    walker: &W,
    z: &[f64],
    opts: &SettleOptions,
) -> Result<Option<Vec<f64>>> {
    ensure_positive("settle tol", opts.tol)?;
    ensure_len("z (length)", z.len(), walker.dim())?;
    let n = walker.convergence_dim().min(walker.dim());
    let mut cur = z.to_vec();
    for _ in 0..opts.max_strides {
        let crate::MapOutcome::Step { z: next, .. } = walker.apply(&cur, false)? else {
            return Ok(None);
        };
        let d = crate::poincare::inf_norm_diff(&next[..n], &cur[..n]);
        cur = next;
        if d <= opts.tol {
            return Ok(Some(cur));
        }
    }
    Ok(None)
}

/// Step-down trials over a list of heights ([`step_down_scan`]).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct StepDownScan {
    /// Whether each scanned height was recovered from (heights after the first failure are
    /// absent when the scan stopped there).
    pub recovered: Vec<bool>,
    /// The largest scanned height below which every scanned height is recovered from (0 if
    /// the first fails).
    pub continuous: f64,
}

/// Step-down trials ([`trial`]) from `centres[0]` (the first point of the orbit) over
/// `heights` (increasing); recovered iff the trial is inside `criterion` around the orbit.
/// With `stop_at_first_failure` the scan ends at the first failure.
///
/// # Errors
/// [`Error::Empty`] for no centre; [`Error::InvalidRange`] for heights that are not strictly
/// increasing; [`Error::NonFinite`] for a non-finite height; errors of [`trial`].
pub fn step_down_scan<W: Walker + ?Sized>(
    walker: &W,
    centres: &[Vec<f64>],
    heights: &[f64],
    criterion: &BasinCriterion,
    stop_at_first_failure: bool,
) -> Result<StepDownScan> {
    let first = centres.first().ok_or(Error::Empty { name: "centres" })?;
    ensure_len("centre (length)", first.len(), walker.dim())?;
    // the continuous limit assumes heights in increasing order
    if heights
        .windows(2)
        .any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
    {
        return Err(Error::InvalidRange {
            name: "step-down heights (strictly increasing)",
            min: heights.first().copied().unwrap_or(f64::NAN),
            max: heights.last().copied().unwrap_or(f64::NAN),
            count: heights.len(),
        });
    }
    let start = walker.start_at(first);
    let mut recovered = Vec::with_capacity(heights.len());
    let mut continuous = 0.0;
    let mut contiguous = true;
    for &h in heights {
        let ok = trial(walker, &start, h, centres, criterion)?.inside;
        if ok && contiguous {
            continuous = h;
        }
        contiguous &= ok;
        recovered.push(ok);
        if !contiguous && stop_at_first_failure {
            break;
        }
    }
    Ok(StepDownScan {
        recovered,
        continuous,
    })
}

/// Step-down robustness: the largest height `h ≤ scan.max` such that every scanned height up
/// to `h` is recovered from ([`trial`] from `centres[0]` against `criterion`), by
/// [`crate::scan_and_bisect`]. Returns the height and the failure mode just above it (`None`
/// if every height up to `scan.max` was recovered from, or the walker survived but did not
/// converge).
///
/// # Errors
/// [`Error::Empty`] for no centre; [`Error::NonPositive`] for bad `scan.max`, `scan.tol`;
/// errors of [`trial`].
pub fn step_down_robustness<W: Walker + ?Sized>(
    walker: &W,
    centres: &[Vec<f64>],
    scan: &ScanOptions,
    criterion: &BasinCriterion,
) -> Result<(f64, Option<FailureMode>)> {
    let first = centres.first().ok_or(Error::Empty { name: "centres" })?;
    ensure_len("centre (length)", first.len(), walker.dim())?;
    crate::analysis::check_criterion(criterion)?;
    let start = walker.start_at(first);
    crate::analysis::scan_and_bisect(scan, |h| {
        trial(walker, &start, h, centres, criterion).map(|c| (c.inside, c.failure))
    })
}

/// Trials ([`trial`], no drop) from the start states `start_of(deviation)` of the cells of
/// `grid` (its `axes` are not used: `start_of` maps the two deviations to a start state, e.g.
/// through a seed in other coordinates), against `criterion` around `centres`. Cells in
/// row-major order (`j` outer, `i` inner), evaluated in parallel with rayon and collected in
/// index order (deterministic for any thread count); `progress` is called once per cell.
///
/// # Errors
/// [`Error::InvalidRange`] for a bad grid (as [`crate::basin_of_attraction`]); errors of
/// `start_of` and [`trial`].
pub fn basin_of_starts<W: Walker + ?Sized>(
    walker: &W,
    grid: &BasinGrid,
    start_of: impl Fn([f64; 2]) -> Result<W::Start> + Sync,
    centres: &[Vec<f64>],
    criterion: &BasinCriterion,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<BasinCell>> {
    crate::analysis::check_grid(grid, usize::MAX)?;
    crate::analysis::check_criterion(criterion)?;
    let (nx, ny) = (grid.counts[0], grid.counts[1]);
    (0..nx * ny)
        .into_par_iter()
        .map(|k| {
            let start = start_of(grid.deviation(k % nx, k / nx))?;
            let c = trial(walker, &start, 0.0, centres, criterion);
            progress();
            c
        })
        .collect()
}

/// The parameter where a property changes between `lo` (holds) and `hi` (fails): `halvings`
/// bisections of `[lo, hi]` on `holds`, the midpoint of the last bracket.
///
/// # Errors
/// [`Error::NonFinite`] for a non-finite bracket; errors of `holds`.
pub fn bisect_transition(
    mut lo: f64,
    mut hi: f64,
    halvings: usize,
    mut holds: impl FnMut(f64) -> Result<bool>,
) -> Result<f64> {
    crate::error::ensure_finite("bisection bracket", lo)?;
    crate::error::ensure_finite("bisection bracket", hi)?;
    for _ in 0..halvings.min(crate::analysis::MAX_BISECTIONS) {
        let mid = 0.5 * (lo + hi);
        if holds(mid)? {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}
