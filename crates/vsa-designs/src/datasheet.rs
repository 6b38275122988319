//! A VSA datasheet in the spirit of Grioli et al. 2015 ("Variable stiffness actuators: the
//! user's point of view", IJRR 34(6)): stiffness range, force–deflection curves at stiffness
//! presets, maximum elastic energy, and the static energy cost of changing the stiffness from
//! its minimum to its maximum, for any design over a box of internal configurations.

use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::fmt::Write as _;

use crate::design::{Configuration, VsaDesign, check_finite_vec};
use crate::error::{Error, Result, ensure_finite, ensure_positive};

/// Largest number of Newton steps for the unloaded equilibrium `F(q, r) = 0`.
const EQUILIBRIUM_MAX_ITER: usize = 50;
/// Stiffness values closer than this (relative) count as equal when the extremes are picked:
/// round-off of the autodiff stiffness, a few hundred ulps.
const STIFFNESS_TIE_RTOL: f64 = 1e-12;
/// Newton stops when `|F| ≤ EQUILIBRIUM_FTOL · (1 + |K|)` (force units; round-off of F).
const EQUILIBRIUM_FTOL: f64 = 1e-12;
/// Largest number of grid points `grid^n` of a datasheet: each point costs a Newton solve of a
/// few autodiff evaluations, so 10⁶ points take tens of seconds; beyond that the request is a
/// typed [`Error::TooLarge`] instead of an allocation failure or an effectively endless run.
pub const DATASHEET_MAX_POINTS: usize = 1_000_000;
/// Largest number of grid-graph edges `grid^n · 3^n` of the cheapest-path search.
pub const DATASHEET_MAX_EDGES: usize = 100_000_000;

/// What to put on the datasheet.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DatasheetSpec {
    /// Box of the internal configuration: `(lo, hi)` per q_j (units of q_j).
    pub q_box: Vec<(f64, f64)>,
    /// Grid points per q axis (≥ 2); the box is sampled on `grid^n` points.
    pub grid: usize,
    /// Start of the Newton search for the equilibrium output position (m or rad).
    pub r_guess: f64,
    /// External load held at rest (N or N·m, acting on the output): the equilibrium is
    /// `F(q, r) = −held_load`. `0` for the unloaded datasheet.
    pub held_load: f64,
    /// Number of stiffness presets for the force–deflection curves (≥ 2): evenly spaced between
    /// the minimum and the maximum stiffness.
    pub presets: usize,
    /// Largest deflection from equilibrium on the curves (m or rad), `> 0`.
    pub max_deflection: f64,
    /// Points per force–deflection curve (≥ 3).
    pub curve_points: usize,
    /// Points on the naive (straight-line in q) path from minimum to maximum stiffness (≥ 2).
    pub path_points: usize,
}

impl DatasheetSpec {
    /// Validate the fields.
    ///
    /// # Errors
    /// [`Error::InvalidRange`] for an inverted box, [`Error::NonFinite`] for a bound or a box
    /// width `hi − lo` that is not finite, [`Error::NonPositive`] for sizes below their minimum,
    /// [`Error::TooLarge`] beyond [`DATASHEET_MAX_POINTS`] grid points (or presets, curve
    /// points, path points) or [`DATASHEET_MAX_EDGES`] grid edges.
    pub fn validate(&self) -> Result<()> {
        for &(lo, hi) in &self.q_box {
            ensure_finite("q_box", lo)?;
            ensure_finite("q_box", hi)?;
            if lo >= hi {
                return Err(Error::InvalidRange {
                    name: "q_box",
                    min: lo,
                    max: hi,
                });
            }
            // the grid is lo + (hi − lo)·i/(grid − 1): the width must be representable
            ensure_finite("q_box width", hi - lo)?;
        }
        ensure_finite("r_guess", self.r_guess)?;
        ensure_finite("held_load", self.held_load)?;
        ensure_positive("max_deflection", self.max_deflection)?;
        for (name, v, min) in [
            ("grid", self.grid, 2),
            ("presets", self.presets, 2),
            ("curve_points", self.curve_points, 3),
            ("path_points", self.path_points, 2),
        ] {
            if v < min {
                return Err(Error::NonPositive {
                    name,
                    value: v as f64,
                });
            }
        }
        let n = self.q_box.len() as u32;
        let points = self.grid.checked_pow(n).unwrap_or(usize::MAX);
        if points > DATASHEET_MAX_POINTS {
            return Err(Error::TooLarge {
                name: "datasheet grid points grid^n",
                requested: points,
                max: DATASHEET_MAX_POINTS,
            });
        }
        let edges = 3usize
            .checked_pow(n)
            .and_then(|e| e.checked_mul(points))
            .unwrap_or(usize::MAX);
        if edges > DATASHEET_MAX_EDGES {
            return Err(Error::TooLarge {
                name: "datasheet grid edges grid^n · 3^n",
                requested: edges,
                max: DATASHEET_MAX_EDGES,
            });
        }
        for (name, v) in [
            ("presets", self.presets),
            ("curve_points", self.curve_points),
            ("path_points", self.path_points),
        ] {
            if v > DATASHEET_MAX_POINTS {
                return Err(Error::TooLarge {
                    name,
                    requested: v,
                    max: DATASHEET_MAX_POINTS,
                });
            }
        }
        Ok(())
    }
}

/// A point of a force–deflection curve.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct CurvePoint {
    /// Deflection `δ = r − r_eq` (m or rad).
    pub deflection: f64,
    /// Output force/torque `F(q, r_eq + δ)` (N or N·m).
    pub force: f64,
}

/// The force–deflection curve at one stiffness preset.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ForceDeflectionCurve {
    /// Internal configuration of the preset.
    pub q: Vec<f64>,
    /// Stiffness at zero deflection `K(q, r_eq)` (N/m or N·m/rad).
    pub stiffness: f64,
    /// Points (only where the configuration is valid).
    pub points: Vec<CurvePoint>,
}

/// Static energy cost of going from the minimum to the maximum stiffness, the output at its
/// static equilibrium under the held load all the way (quasi-static: `F = −held_load`). The
/// motor work between two equilibria is, from (3.22) with the output port,
///
/// ```text
/// W = −∫⟨e_C|f_C⟩ dt = ΔH̄_eq + F Δr_eq          (F constant; unloaded: W = ΔH̄_eq)
/// ```
///
/// Motors are assumed not to recover energy: the cost of a path is its positive work
/// `Σ max(0, W_step)` (J).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct StiffnessChangeCost {
    /// Start (minimum stiffness) configuration.
    pub q_start: Vec<f64>,
    /// End (maximum stiffness) configuration.
    pub q_end: Vec<f64>,
    /// Net motor work `ΔH̄_eq + F Δr_eq` from start to end (J): a lower bound of any path's cost
    /// (for the naive path; the grid path ends on the same configuration).
    pub net_energy: f64,
    /// Positive work along the straight line in q (J); `None` if the line leaves the domain.
    pub naive_path: Option<f64>,
    /// Positive work along the cheapest grid path (Dijkstra over the 3ⁿ − 1 neighbours) (J).
    pub cheapest_path: Option<f64>,
}

/// A VSA datasheet.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Datasheet {
    /// Design name.
    pub design: String,
    /// The specification it was computed for.
    pub spec: DatasheetSpec,
    /// Smallest stiffness at the equilibrium under the held load over the box (N/m or N·m/rad).
    pub stiffness_min: f64,
    /// Largest stiffness at the equilibrium under the held load over the box.
    pub stiffness_max: f64,
    /// Force–deflection curves at the presets.
    pub curves: Vec<ForceDeflectionCurve>,
    /// Largest elastic energy over the box and the deflection range (J).
    pub max_elastic_energy: f64,
    /// Energy cost of the stiffness change.
    pub stiffness_change: StiffnessChangeCost,
    /// Valid grid points (of `grid^n`).
    pub valid_points: usize,
}

impl Datasheet {
    /// The datasheet as pretty-printed JSON.
    ///
    /// # Errors
    /// Never for finite data (serde_json cannot fail on these types); non-finite numbers are
    /// written as `null`.
    #[cfg(feature = "serde")]
    pub fn to_json(&self) -> serde_json::Result<String> {
        serde_json::to_string_pretty(self)
    }

    /// The datasheet as a Markdown section.
    pub fn to_markdown(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "### {}\n", self.design);
        let _ = writeln!(s, "| quantity | value |\n|---|---|");
        let _ = writeln!(
            s,
            "| stiffness range (held load {}) | {:.4} – {:.4} |",
            self.spec.held_load, self.stiffness_min, self.stiffness_max
        );
        let _ = writeln!(
            s,
            "| max elastic energy (box, \\|δ\\| ≤ {}) | {:.4} J |",
            self.spec.max_deflection, self.max_elastic_energy
        );
        let c = &self.stiffness_change;
        let opt = |v: Option<f64>| v.map_or("outside domain".to_string(), |x| format!("{x:.4} J"));
        let _ = writeln!(s, "| K_min → K_max, net ΔH | {:.4} J |", c.net_energy);
        let _ = writeln!(s, "| K_min → K_max, naive path | {} |", opt(c.naive_path));
        let _ = writeln!(
            s,
            "| K_min → K_max, cheapest path | {} |",
            opt(c.cheapest_path)
        );
        let _ = writeln!(s, "\nForce–deflection presets:\n");
        for cv in &self.curves {
            let (lo, hi) = (cv.points.first(), cv.points.last());
            if let (Some(lo), Some(hi)) = (lo, hi) {
                let _ = writeln!(
                    s,
                    "- K = {:.4} at q = {:?}: F({:.3}) = {:.4}, F({:.3}) = {:.4}",
                    cv.stiffness, cv.q, lo.deflection, lo.force, hi.deflection, hi.force
                );
            }
        }
        s
    }
}

/// Static equilibrium under the held load: Newton on `F(q, r) = f_target` from `r0`.
fn equilibrium<D: VsaDesign>(
    design: &D,
    q: &[f64],
    r0: f64,
    f_target: f64,
) -> Result<Configuration> {
    let mut c = Configuration::new(q, r0)?;
    for _ in 0..EQUILIBRIUM_MAX_ITER {
        let e = design.evaluate(&c)?;
        let gap = e.force - f_target;
        if gap.abs() <= EQUILIBRIUM_FTOL * (1.0 + e.stiffness.abs() + f_target.abs()) {
            return Ok(c);
        }
        if e.stiffness.abs() <= f64::EPSILON {
            return Err(Error::ZeroStiffness {
                stiffness: e.stiffness,
            });
        }
        c = c.with_r(c.r() + gap / e.stiffness)?;
    }
    let f = design.force(&c)? - f_target;
    Err(Error::NoConvergence {
        what: "static equilibrium F(q, r) = −held_load",
        iterations: EQUILIBRIUM_MAX_ITER,
        residual: f,
    })
}

#[derive(Clone, Copy, PartialEq)]
struct Node(f64, usize);
impl Eq for Node {}
impl Ord for Node {
    fn cmp(&self, o: &Self) -> Ordering {
        // min-heap on cost, ties by index (deterministic)
        o.0.total_cmp(&self.0).then_with(|| o.1.cmp(&self.1))
    }
}
impl PartialOrd for Node {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

/// Compute the datasheet of `design` for `spec`.
///
/// The equilibrium at each grid point is found by Newton from `spec.r_guess`, or, where that
/// start is outside the domain, from the equilibrium of a neighbouring valid grid point. Grid
/// points where no equilibrium inside the design's domain is found are skipped.
///
/// # Errors
/// [`DatasheetSpec::validate`] errors; [`Error::DimensionMismatch`] unless `spec.q_box` has
/// one range per q; [`Error::InvalidRange`] when no grid point is valid;
/// [`Error::NonFiniteDerived`] when an energy of the sheet overflows. Newton is bounded
/// (50 steps per grid point; a point that does not converge is skipped), and so are the grid
/// ([`DATASHEET_MAX_POINTS`]) and the path search ([`DATASHEET_MAX_EDGES`]).
///
/// # Examples
/// ```
/// use vsa_designs::{datasheet, Antagonistic, DatasheetSpec, QuadraticSpringParams};
/// let d = Antagonistic::new(QuadraticSpringParams::report_d5_1()).unwrap();
/// let spec = DatasheetSpec {
///     q_box: vec![(0.2, 1.0), (0.2, 1.0)], grid: 9, r_guess: 0.0, held_load: 0.0, presets: 3,
///     max_deflection: 0.1, curve_points: 5, path_points: 20,
/// };
/// let sheet = datasheet(&d, &spec).unwrap();
/// // K = 2kR²(q1 + q2): from 0.8 to 4.0
/// approx::assert_relative_eq!(sheet.stiffness_min, 0.8, epsilon = 1e-12);
/// approx::assert_relative_eq!(sheet.stiffness_max, 4.0, epsilon = 1e-12);
/// ```
pub fn datasheet<D: VsaDesign>(design: &D, spec: &DatasheetSpec) -> Result<Datasheet> {
    spec.validate()?;
    let n = design.dims().dof;
    crate::error::ensure_len("q_box", n, spec.q_box.len())?;
    let g = spec.grid;
    let total = g.pow(n as u32);
    let f_target = -spec.held_load;
    let q_at = |idx: usize| -> Vec<f64> {
        let mut rem = idx;
        (0..n)
            .map(|j| {
                let i = rem % g;
                rem /= g;
                let (lo, hi) = spec.q_box[j];
                lo + (hi - lo) * i as f64 / (g - 1) as f64
            })
            .collect()
    };
    // equilibrium, stiffness and energy on the grid
    let mut pts: Vec<Option<(Configuration, f64, f64)>> = Vec::with_capacity(total);
    // Newton from r_guess; where that start is outside the domain, continue from the
    // equilibrium of the previous (then, backwards, the next) valid grid point (deterministic).
    let mut r_cont = spec.r_guess;
    for idx in 0..total {
        let q = q_at(idx);
        let solve = |r0: f64| {
            equilibrium(design, &q, r0, f_target).and_then(|c| {
                let e = design.evaluate(&c)?;
                Ok((c, e.stiffness, e.energy))
            })
        };
        let p = solve(spec.r_guess).or_else(|_| solve(r_cont)).ok();
        if let Some((c, _, _)) = &p {
            r_cont = c.r();
        }
        pts.push(p);
    }
    // backward pass for points before the first valid one of their run
    for idx in (0..total.saturating_sub(1)).rev() {
        if pts[idx].is_none()
            && let Some(r0) = pts[idx + 1].as_ref().map(|p| p.0.r())
        {
            let q = q_at(idx);
            pts[idx] = equilibrium(design, &q, r0, f_target)
                .and_then(|c| {
                    let e = design.evaluate(&c)?;
                    Ok((c, e.stiffness, e.energy))
                })
                .ok();
        }
    }
    let valid: Vec<usize> = (0..total).filter(|&i| pts[i].is_some()).collect();
    let (&first, _) = valid.split_first().ok_or(Error::InvalidRange {
        name: "valid configurations in q_box",
        min: 0.0,
        max: 0.0,
    })?;
    let k_of = |i: usize| pts[i].as_ref().map_or(f64::NAN, |p| p.1);
    let h_of = |i: usize| pts[i].as_ref().map_or(f64::NAN, |p| p.2);
    let r_of = |i: usize| pts[i].as_ref().map_or(f64::NAN, |p| p.0.r());
    // motor work between two equilibria: −⟨e_C|f_C⟩ = Ḣ + F ṙ with F = f_target constant
    let work = |dh: f64, dr: f64| dh + f_target * dr;
    let (mut i_min, mut i_max) = (first, first);
    // Ties (to round-off, STIFFNESS_TIE_RTOL) keep the first grid point, so that designs whose
    // stiffness does not depend on some q_j start and end at the same value of it.
    for &i in &valid {
        let tie = |a: f64, b: f64| (a - b).abs() <= STIFFNESS_TIE_RTOL * (1.0 + b.abs());
        if k_of(i) < k_of(i_min) && !tie(k_of(i), k_of(i_min)) {
            i_min = i;
        }
        if k_of(i) > k_of(i_max) && !tie(k_of(i), k_of(i_max)) {
            i_max = i;
        }
    }
    let (k_min, k_max) = (k_of(i_min), k_of(i_max));
    // presets and curves
    let mut curves = Vec::with_capacity(spec.presets);
    let mut max_energy = f64::NEG_INFINITY;
    for p in 0..spec.presets {
        let target = k_min + (k_max - k_min) * p as f64 / (spec.presets - 1) as f64;
        let &i = valid
            .iter()
            .min_by(|&&a, &&b| {
                (k_of(a) - target)
                    .abs()
                    .total_cmp(&(k_of(b) - target).abs())
                    .then(a.cmp(&b))
            })
            .unwrap_or(&first);
        let Some((c, k, _)) = pts[i].clone() else {
            continue;
        };
        let mut points = Vec::with_capacity(spec.curve_points);
        for j in 0..spec.curve_points {
            let dfl = spec.max_deflection * (2.0 * j as f64 / (spec.curve_points - 1) as f64 - 1.0);
            if let Ok(e) = c.with_r(c.r() + dfl).and_then(|cc| design.evaluate(&cc)) {
                points.push(CurvePoint {
                    deflection: dfl,
                    force: e.force,
                });
            }
        }
        curves.push(ForceDeflectionCurve {
            q: c.q().iter().copied().collect(),
            stiffness: k,
            points,
        });
    }
    for &i in &valid {
        let Some((c, _, h)) = &pts[i] else { continue };
        max_energy = max_energy.max(*h);
        for dfl in [-spec.max_deflection, spec.max_deflection] {
            if let Ok(hh) = c
                .with_r(c.r() + dfl)
                .and_then(|cc| design.stored_energy(&cc))
            {
                max_energy = max_energy.max(hh);
            }
        }
    }
    // naive path: straight line in q, equilibrium followed by continuation
    let (qa, qb) = (q_at(i_min), q_at(i_max));
    let mut naive = Some(0.0);
    let mut r_prev = pts[i_min].as_ref().map_or(spec.r_guess, |p| p.0.r());
    let mut h_prev = h_of(i_min);
    let r_start = r_prev;
    for s in 1..spec.path_points {
        let t = s as f64 / (spec.path_points - 1) as f64;
        let q: Vec<f64> = qa.iter().zip(&qb).map(|(a, b)| a + t * (b - a)).collect();
        match equilibrium(design, &q, r_prev, f_target)
            .and_then(|c| Ok((c.r(), design.stored_energy(&c)?)))
        {
            Ok((r, h)) => {
                naive = naive.map(|w: f64| w + work(h - h_prev, r - r_prev).max(0.0));
                r_prev = r;
                h_prev = h;
            }
            Err(_) => {
                naive = None;
                break;
            }
        }
    }
    // cheapest grid path: Dijkstra with edge cost max(0, W_step)
    let mut dist = vec![f64::INFINITY; total];
    let mut heap = BinaryHeap::new();
    dist[i_min] = 0.0;
    heap.push(Node(0.0, i_min));
    let offsets: Vec<Vec<i64>> = (0..3usize.pow(n as u32))
        .map(|m| {
            let mut rem = m;
            (0..n)
                .map(|_| {
                    let d = (rem % 3) as i64 - 1;
                    rem /= 3;
                    d
                })
                .collect()
        })
        .filter(|o: &Vec<i64>| o.iter().any(|&d| d != 0))
        .collect();
    while let Some(Node(d, i)) = heap.pop() {
        if d > dist[i] {
            continue;
        }
        if i == i_max {
            break;
        }
        let mut coords = Vec::with_capacity(n);
        let mut rem = i;
        for _ in 0..n {
            coords.push((rem % g) as i64);
            rem /= g;
        }
        for o in &offsets {
            let mut j = 0usize;
            let mut stride = 1usize;
            let mut inside = true;
            for (c, dlt) in coords.iter().zip(o) {
                let v = c + dlt;
                if v < 0 || v >= g as i64 {
                    inside = false;
                    break;
                }
                j += v as usize * stride;
                stride *= g;
            }
            if !inside || pts[j].is_none() {
                continue;
            }
            let nd = d + work(h_of(j) - h_of(i), r_of(j) - r_of(i)).max(0.0);
            if nd < dist[j] {
                dist[j] = nd;
                heap.push(Node(nd, j));
            }
        }
    }
    let cheapest = dist[i_max].is_finite().then_some(dist[i_max]);
    let net_energy = work(h_of(i_max) - h_of(i_min), r_of(i_max) - r_start);
    // energies of a huge design (or a huge held load times a displacement) may overflow
    check_finite_vec(
        "datasheet energy",
        &[max_energy, net_energy, naive.unwrap_or(0.0)],
    )?;
    Ok(Datasheet {
        design: design.name().to_string(),
        spec: spec.clone(),
        stiffness_min: k_min,
        stiffness_max: k_max,
        curves,
        max_elastic_energy: max_energy,
        stiffness_change: StiffnessChangeCost {
            q_start: qa,
            q_end: qb,
            net_energy,
            naive_path: naive,
            cheapest_path: cheapest,
        },
        valid_points: valid.len(),
    })
}
