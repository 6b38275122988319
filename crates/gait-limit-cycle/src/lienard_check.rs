//! Numerical check of the five conditions of Liénard's theorem (report §2.1.2, after Strogatz [8]).
//!
//! ```text
//! 1. f, g continuously differentiable          (sampled: values and AD derivatives finite, and
//!                                               derivative jumps shrink under grid refinement)
//! 2. g(−x) = −g(x)                             (odd)
//! 3. g(x) > 0 for x > 0
//! 4. f(−x) = f(x)                              (even)
//! 5. F(x) = ∫₀ˣ f(u) du has exactly one positive zero a, F < 0 on (0, a),
//!    F > 0 and non-decreasing on (a, ∞), F → ∞      (F by composite Simpson on the grid;
//!                                               "→ ∞" judged on the domain: F(x_max) ≥ F_grow
//!                                               and f ≥ 0 on the last quarter of (a, x_max])
//! ```
//!
//! The checker can only give *sampled evidence* on the caller's domain [0, x_max]; it reports, for
//! each condition, whether it held at every sample and, if not, the first abscissa where it failed.

use crate::error::{Error, Result, ensure_finite, ensure_positive};
use crate::oscillators::Lienard;

/// Sampling domain and tolerances of the Liénard checker.
///
/// With the `serde` feature, deserialisation goes through [`LienardDomain::new`],
/// [`LienardDomain::with_symmetry_tol`] and [`LienardDomain::with_f_growth`]: invalid JSON
/// gives this crate's [`Error`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "LienardDomainRepr")
)]
pub struct LienardDomain {
    x_max: f64,
    intervals: usize,
    symmetry_tol: f64,
    f_growth: f64,
}

/// Serialised fields of a [`LienardDomain`], validated by its constructor on deserialisation.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct LienardDomainRepr {
    x_max: f64,
    intervals: usize,
    symmetry_tol: f64,
    f_growth: f64,
}

#[cfg(feature = "serde")]
impl TryFrom<LienardDomainRepr> for LienardDomain {
    type Error = Error;
    fn try_from(r: LienardDomainRepr) -> Result<Self> {
        LienardDomain::new(r.x_max, r.intervals)?
            .with_symmetry_tol(r.symmetry_tol)?
            .with_f_growth(r.f_growth)
    }
}

/// Largest `x_max` of a [`LienardDomain`]: 1e150 (the fine grid spans `2 x_max`, and
/// `F(x)` sums products `h · f`; beyond this the grid overflowed to ∞ and the abscissae
/// to NaN).
pub const MAX_LIENARD_X: f64 = 1e150;

/// Largest number of intervals of a [`LienardDomain`]: 10⁵ (the differentiability test
/// evaluates `f`, `g` on `16 ×` as many points; `usize::MAX` overflowed that count).
pub const MAX_LIENARD_INTERVALS: usize = 100_000;

impl LienardDomain {
    /// Domain [−x_max, x_max] sampled with `intervals` intervals per half, symmetry tolerance 1e-12
    /// and growth threshold F(x_max) ≥ 1.
    ///
    /// # Errors
    /// [`Error::NonPositive`] for an `x_max` that is not > 0 ([`Error::NonFinite`] if not finite);
    /// [`Error::OutOfRange`] for `x_max` > [`MAX_LIENARD_X`]; [`Error::InvalidRange`] for
    /// fewer than 8 or more than [`MAX_LIENARD_INTERVALS`] intervals.
    pub fn new(x_max: f64, intervals: usize) -> Result<Self> {
        ensure_positive("x_max", x_max)?;
        if x_max > MAX_LIENARD_X {
            return Err(Error::OutOfRange {
                name: "x_max",
                value: x_max,
                min: 0.0_f64.next_up(),
                max: MAX_LIENARD_X,
            });
        }
        if !(8..=MAX_LIENARD_INTERVALS).contains(&intervals) {
            return Err(Error::InvalidRange {
                name: "intervals",
                min: 0.0,
                max: x_max,
                count: intervals,
            });
        }
        Ok(Self {
            x_max,
            intervals: intervals + intervals % 2,
            symmetry_tol: 1e-12,
            f_growth: 1.0,
        })
    }

    /// The same domain with absolute tolerance `tol` on the symmetry identities and on
    /// "non-decreasing" (default 1e-12).
    ///
    /// # Errors
    /// [`Error::NonFinite`] / [`Error::OutOfRange`] for a `tol` that is not finite and ≥ 0.
    pub fn with_symmetry_tol(mut self, tol: f64) -> Result<Self> {
        ensure_finite("symmetry_tol", tol)?;
        if tol < 0.0 {
            return Err(Error::OutOfRange {
                name: "symmetry_tol",
                value: tol,
                min: 0.0,
                max: f64::INFINITY,
            });
        }
        self.symmetry_tol = tol;
        Ok(self)
    }

    /// The same domain with growth threshold `F(x_max) ≥ f_growth` for "F → ∞" (default 1).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite threshold.
    pub fn with_f_growth(mut self, f_growth: f64) -> Result<Self> {
        self.f_growth = ensure_finite("f_growth", f_growth)?;
        Ok(self)
    }

    /// Right end of the domain x_max > 0 (the checks use [−x_max, x_max]).
    pub fn x_max(&self) -> f64 {
        self.x_max
    }
    /// Number of grid intervals on [0, x_max] (≥ 8, even: Simpson's rule).
    pub fn intervals(&self) -> usize {
        self.intervals
    }
    /// Absolute tolerance on the symmetry identities and on "non-decreasing".
    pub fn symmetry_tol(&self) -> f64 {
        self.symmetry_tol
    }
    /// F(x_max) must reach this for "F → ∞" to be accepted on the domain.
    pub fn f_growth(&self) -> f64 {
        self.f_growth
    }
}

/// Outcome of one condition.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ConditionCheck {
    /// True if the condition held at every sample.
    pub holds: bool,
    /// First abscissa x where it failed (None when it holds).
    pub fails_at: Option<f64>,
}

impl ConditionCheck {
    fn ok() -> Self {
        Self {
            holds: true,
            fails_at: None,
        }
    }
    fn fail(x: f64) -> Self {
        Self {
            holds: false,
            fails_at: Some(x),
        }
    }
}

/// Report of the five Liénard conditions.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LienardReport {
    /// 1. f and g continuously differentiable.
    pub c1_differentiable: ConditionCheck,
    /// 2. g odd.
    pub c2_g_odd: ConditionCheck,
    /// 3. g(x) > 0 for x > 0.
    pub c3_g_positive: ConditionCheck,
    /// 4. f even.
    pub c4_f_even: ConditionCheck,
    /// 5. F has one positive zero a, negative before, positive non-decreasing after, unbounded.
    pub c5_antiderivative: ConditionCheck,
    /// The positive zero a of F (if exactly one was found), located by bisection.
    pub zero_a: Option<f64>,
}

impl LienardReport {
    /// True if all five conditions hold on the sampled domain.
    pub fn all_hold(&self) -> bool {
        self.c1_differentiable.holds
            && self.c2_g_odd.holds
            && self.c3_g_positive.holds
            && self.c4_f_even.holds
            && self.c5_antiderivative.holds
    }
}

/// Checks the five Liénard conditions for `system` on `domain`.
///
/// Infallible and bounded (a fixed number of evaluations of `f`, `g`: `O(intervals)`, the
/// bisection for `a` ≤ 200 steps). Outcome for hostile `f`, `g` (documented): a NaN or
/// infinite value or derivative anywhere on the fine grid fails condition 1 at that
/// abscissa; every reported abscissa (`fails_at`, `zero_a`) is finite, since a validated
/// domain lies within ±[`MAX_LIENARD_X`].
///
/// # Examples
/// ```
/// use gait_limit_cycle::{Lienard, LienardDomain, check_lienard};
/// let vdp = Lienard::van_der_pol(1.0, 1.0)?;
/// let r = check_lienard(&vdp, &LienardDomain::new(10.0, 2000)?);
/// assert!(r.all_hold());
/// // F(x) = μ (x³/3 − x) has its positive zero at a = √3
/// approx::assert_relative_eq!(r.zero_a.unwrap(), 3f64.sqrt(), epsilon = 1e-10);
/// # Ok::<(), gait_limit_cycle::Error>(())
/// ```
pub fn check_lienard(system: &Lienard, domain: &LienardDomain) -> LienardReport {
    let n = domain.intervals;
    let h = domain.x_max / n as f64;
    let xs: Vec<f64> = (0..=n).map(|i| i as f64 * h).collect();
    let tol = domain.symmetry_tol;

    // 1. differentiability: finite values/derivatives on [−x_max, x_max], and no jump of f, g,
    //    f', g': on a fine uniform grid (8 pieces per interval) every window of 8 consecutive
    //    pieces (windows overlap by half) is tested; a smooth function spreads its variation
    //    over the pieces (largest piece ≈ 1/8 of the window's total variation), a jump
    //    concentrates it in one piece (largest piece ≈ total variation).
    let mut c1 = ConditionCheck::ok();
    const PIECES: usize = 8;
    let fine = 2 * n * PIECES;
    let dx = 2.0 * domain.x_max / fine as f64;
    let sub: Vec<f64> = (0..=fine).map(|j| -domain.x_max + j as f64 * dx).collect();
    let vals: Vec<[f64; 4]> = sub
        .iter()
        .map(|&x| {
            let (f, df) = system.f(x);
            let (g, dg) = system.g(x);
            [f, df, g, dg]
        })
        .collect();
    if let Some((x, _)) = sub
        .iter()
        .zip(&vals)
        .find(|(_, v)| !v.iter().all(|q| q.is_finite()))
    {
        c1 = ConditionCheck::fail(*x);
    }
    let mut w0 = 0;
    'outer: while c1.holds && w0 + PIECES <= fine {
        for q in 0..4 {
            let mut tv = 0.0_f64;
            let mut biggest = 0.0_f64;
            let mut at = sub[w0];
            let mut scale = 1.0_f64;
            for j in w0..w0 + PIECES {
                let d = (vals[j + 1][q] - vals[j][q]).abs();
                tv += d;
                scale = scale.max(vals[j][q].abs());
                if d > biggest {
                    biggest = d;
                    at = 0.5 * (sub[j] + sub[j + 1]);
                }
            }
            if tv > 1e-6 * scale && biggest > 0.5 * tv {
                c1 = ConditionCheck::fail(at);
                break 'outer;
            }
        }
        w0 += PIECES / 2;
    }

    // 2, 3, 4 on the grid
    let mut c2 = ConditionCheck::ok();
    let mut c3 = ConditionCheck::ok();
    let mut c4 = ConditionCheck::ok();
    for &x in &xs {
        let (gp, _) = system.g(x);
        let (gm, _) = system.g(-x);
        if c2.holds && (gp + gm).abs() > tol * (1.0 + gp.abs()) {
            c2 = ConditionCheck::fail(x);
        }
        if c3.holds && x > 0.0 && gp.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            c3 = ConditionCheck::fail(x);
        }
        let (fp, _) = system.f(x);
        let (fm, _) = system.f(-x);
        if c4.holds && (fp - fm).abs() > tol * (1.0 + fp.abs()) {
            c4 = ConditionCheck::fail(x);
        }
    }

    // 5. F by composite Simpson on each interval (midpoint sampled), cumulative
    let mut big_f = vec![0.0; n + 1];
    for i in 0..n {
        let (a, b) = (xs[i], xs[i + 1]);
        let m = 0.5 * (a + b);
        big_f[i + 1] =
            big_f[i] + (b - a) / 6.0 * (system.f(a).0 + 4.0 * system.f(m).0 + system.f(b).0);
    }
    let zero_tol = tol * (1.0 + big_f.iter().fold(0.0_f64, |m, v| m.max(v.abs())));
    // sign changes of F on (0, x_max]
    let mut zeros = Vec::new();
    for i in 1..n {
        let (f0, f1) = (big_f[i], big_f[i + 1]);
        if (f0 < -zero_tol && f1 >= -zero_tol) || (f0 > zero_tol && f1 <= zero_tol) {
            zeros.push(i);
        }
    }
    let mut zero_a = None;
    let c5 = if zeros.len() != 1 {
        ConditionCheck::fail(zeros.get(1).map_or(domain.x_max, |&i| xs[i]))
    } else {
        let i0 = zeros[0];
        // refine a by bisection on F(x) = F(x_i) + ∫_{x_i}^{x} f (Simpson on the sub-interval)
        let fi = big_f[i0];
        let xi = xs[i0];
        let cum = |x: f64| {
            let m = 0.5 * (xi + x);
            fi + (x - xi) / 6.0 * (system.f(xi).0 + 4.0 * system.f(m).0 + system.f(x).0)
        };
        let (mut lo, mut hi) = (xi, xs[i0 + 1]);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if (cum(mid) < 0.0) == (cum(lo) < 0.0) {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo < 1e-15 * hi.max(1.0) {
                break;
            }
        }
        let a = 0.5 * (lo + hi);
        zero_a = Some(a);
        let mut res = ConditionCheck::ok();
        for i in 1..=n {
            let x = xs[i];
            if x < a && big_f[i] >= 0.0 && x > h {
                res = ConditionCheck::fail(x);
                break;
            }
            if x > a + h && (big_f[i] <= 0.0 || big_f[i] < big_f[i - 1] - zero_tol) {
                res = ConditionCheck::fail(x);
                break;
            }
        }
        if res.holds {
            // "F → ∞": F(x_max) ≥ threshold and f ≥ 0 on the last quarter of (a, x_max]
            let start = a + 0.75 * (domain.x_max - a);
            let tail_ok = xs
                .iter()
                .filter(|&&x| x >= start)
                .all(|&x| system.f(x).0 >= 0.0);
            if !(tail_ok && big_f[n] >= domain.f_growth) {
                res = ConditionCheck::fail(domain.x_max);
            }
        }
        res
    };

    LienardReport {
        c1_differentiable: c1,
        c2_g_odd: c2,
        c3_g_positive: c3,
        c4_f_even: c4,
        c5_antiderivative: c5,
        zero_a,
    }
}
