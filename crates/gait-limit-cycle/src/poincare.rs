//! Poincaré (stride) maps in reduced coordinates, their fixed points, Jacobians and eigenvalues,
//! period detection.
//!
//! A walker's Poincaré section is the set of states just after a reset (heel strike). It is
//! parametrised by an explicit chart ([`SectionChart`]): `lift(z)` gives the full state of the
//! reduced coordinates `z`, `project(x)` the reduced coordinates of a post-reset state. The stride
//! map is
//!
//! ```text
//! S(z) = project(R(φ_τ(lift(z))))                    τ: first reset event
//! DS   = Dproject · DR · (I − f⁻∇gᵀ/(∇g·f⁻)) · Φ(τ) · Dlift      (sensitivities, exact)
//! DS_ij ≈ (S_i(z + h_j e_j) − S_i(z − h_j e_j)) / (2 h_j)       (finite differences)
//! ```
//!
//! **Finite-difference step.** The stride map is evaluated with an integration error of about
//! δ (≈ the integrator tolerance, 1e-11 by default); the central difference then has the error
//! `δ/h + C h²` with `C = |S'''|/6`, smallest at `h = (δ/(2C))^{1/3}`. For the simplest walker
//! at γ = 0.009 the measured truncation error is 3.9e-4 at h = 1e-4 and 3.1e-5 at h = 3e-5
//! (C ≈ 4e4: the stride map is strongly curved), so `h = 1e-5 · max(|z_j|, 1)` (default
//! [`FD_STEP`]) balances the two at ≈ 5e-6 absolute on entries of size ≈ 6.

use nalgebra::{Complex, DMatrix, DVector};

use crate::error::{Error, Result, ensure_finite, ensure_positive};
use crate::floquet::{FloquetModes, SectionCoordinate};
use crate::flow::central_difference_jacobian;
use crate::hybrid::{FailureMode, HybridSystem, StrideOptions, StrideOutcome, simulate_stride};

/// Default relative finite-difference step of [`PoincareMap::jacobian_fd`] (see the module docs).
pub const FD_STEP: f64 = 1e-5;

/// An explicit chart of a Poincaré section of a hybrid system.
pub trait SectionChart {
    /// Dimension of the reduced coordinates `z`.
    fn reduced_dim(&self) -> usize;
    /// Full state of the reduced coordinates `z` into `x`.
    fn lift(&self, z: &[f64], x: &mut [f64]);
    /// Reduced coordinates of a (post-reset) full state `x` into `z`.
    fn project(&self, x: &[f64], z: &mut [f64]);
    /// Names and units of the reduced coordinates (default: `z0, z1, …` without unit).
    fn coordinates(&self) -> Vec<SectionCoordinate> {
        SectionCoordinate::generic(self.reduced_dim())
    }
    /// Jacobian of [`lift`](Self::lift) (n × r), default central differences.
    fn lift_jacobian(&self, z: &[f64], jac: &mut DMatrix<f64>) {
        central_difference_jacobian(|a, b| self.lift(a, b), z, jac);
    }
    /// Jacobian of [`project`](Self::project) (r × n), default central differences.
    fn project_jacobian(&self, x: &[f64], jac: &mut DMatrix<f64>) {
        central_difference_jacobian(|a, b| self.project(a, b), x, jac);
    }
}

/// One application of a Poincaré map.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum MapOutcome {
    /// The image `z' = S(z)`, the return time and (if requested) the Jacobian `DS(z)`.
    Step {
        /// Image point.
        z: Vec<f64>,
        /// Return time (model time units), summed over iterates.
        duration: f64,
        /// `DS(z)` if requested.
        jacobian: Option<DMatrix<f64>>,
    },
    /// The trajectory failed before reaching the section.
    Failed {
        /// Failure mode.
        mode: FailureMode,
    },
}

/// A Poincaré map `z ↦ S(z)` on reduced coordinates.
pub trait PoincareMap: Sync {
    /// Dimension of `z`.
    fn dim(&self) -> usize;
    /// `S(z)`, with the exact Jacobian if `jacobian` is true.
    ///
    /// # Errors
    /// Integrator errors ([`Error::Phs`], [`Error::Grazing`]).
    fn apply(&self, z: &[f64], jacobian: bool) -> Result<MapOutcome>;

    /// Names and units of the map's coordinates, the rows of its Floquet modes
    /// ([`FixedPoint::modes`]); default `z0, z1, …` without unit.
    fn coordinates(&self) -> Vec<SectionCoordinate> {
        SectionCoordinate::generic(self.dim())
    }

    /// Central-difference Jacobian with steps `h_j = rel_step · max(|z_j|, 1)`.
    ///
    /// # Errors
    /// [`Error::NonPositive`] for a bad `rel_step`; [`Error::TrajectoryFailed`] if a perturbed
    /// stride fails; [`Error::NonFinite`] for a non-finite step (`z_j` near `f64::MAX`) or
    /// entry; integrator errors.
    ///
    /// # Panics
    /// If `z.len() != self.dim()` (programmer error).
    fn jacobian_fd(&self, z: &[f64], rel_step: f64) -> Result<DMatrix<f64>> {
        ensure_positive("rel_step", rel_step)?;
        let r = self.dim();
        let mut jac = DMatrix::zeros(r, r);
        let mut zp = z.to_vec();
        for j in 0..r {
            let h = rel_step * z[j].abs().max(1.0);
            ensure_finite("finite-difference step", 2.0 * h)?;
            zp[j] = z[j] + h;
            let a = image(self, &zp)?;
            zp[j] = z[j] - h;
            let b = image(self, &zp)?;
            zp[j] = z[j];
            for i in 0..r {
                jac[(i, j)] = ensure_finite(
                    "finite-difference Jacobian entry",
                    (a[i] - b[i]) / (2.0 * h),
                )?;
            }
        }
        Ok(jac)
    }
}

/// The image `S(z)` of `map`; a failed stride is an error.
///
/// # Errors
/// [`Error::TrajectoryFailed`] if the stride fails (its time is not known here: NaN);
/// integrator errors.
pub fn next_point<M: PoincareMap + ?Sized>(map: &M, z: &[f64]) -> Result<Vec<f64>> {
    match map.apply(z, false)? {
        MapOutcome::Step { z, .. } => Ok(z),
        MapOutcome::Failed { mode } => Err(Error::TrajectoryFailed { mode, t: f64::NAN }),
    }
}

use next_point as image;

/// Difference schemes of [`difference_jacobian`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Differences {
    /// `(S(z + h e) − S(z)) / h`: first order, one stride per column and one at `z` (the
    /// secant a reading with finite perturbations measures).
    Forward,
    /// `(S(z + h e) − S(z − h e)) / 2h`: second order, two strides per column.
    Central,
}

/// Difference Jacobian of the block `coords × coords` of `map` at `z` with the absolute steps
/// `steps` (`h_j` for the coordinate `c_j = coords[j]`), the other coordinates frozen: column
/// `j` is `(S(z + h_j e_{c_j}) − S(z))_coords / h_j` ([`Differences::Forward`]) or
/// `(S(z + h_j e_{c_j}) − S(z − h_j e_{c_j}))_coords / 2h_j` ([`Differences::Central`]). The
/// forward block is what a reduced analysis on a few coordinates with finite perturbations
/// measures (e.g. the report's `[θ, θ̇]` reading of Table 2.1); [`PoincareMap::jacobian_fd`]
/// is the full central Jacobian with relative steps.
///
/// # Errors
/// [`Error::DimensionMismatch`] for `z` without `map.dim()` entries or `steps` not as long as
/// `coords`; [`Error::InvalidCount`] for a coordinate outside the section; [`Error::NonPositive`]
/// for a zero step ([`Error::NonFinite`] for a step that is not finite); [`Error::TrajectoryFailed`] if a stride fails;
/// integrator errors.
pub fn difference_jacobian<M: PoincareMap + ?Sized>(
    map: &M,
    z: &[f64],
    coords: &[usize],
    steps: &[f64],
    scheme: Differences,
) -> Result<DMatrix<f64>> {
    crate::error::ensure_len("z (length)", z.len(), map.dim())?;
    crate::error::ensure_len("steps (length)", steps.len(), coords.len())?;
    for &c in coords {
        if c >= map.dim() {
            return Err(Error::InvalidCount {
                name: "secant coordinate",
                count: c,
                min: 0,
                max: map.dim().saturating_sub(1),
            });
        }
    }
    for &h in steps {
        // a step may be negative (a backward difference), not zero
        ensure_positive("difference step |h|", h.abs())?;
    }
    let base = match scheme {
        Differences::Forward => image(map, z)?,
        Differences::Central => Vec::new(),
    };
    let n = coords.len();
    let mut jac = DMatrix::zeros(n, n);
    let mut zp = z.to_vec();
    for (j, (&c, &h)) in coords.iter().zip(steps).enumerate() {
        zp[c] = z[c] + h;
        let out = image(map, &zp)?;
        let (back, w) = match scheme {
            Differences::Forward => (base.clone(), h),
            Differences::Central => {
                zp[c] = z[c] - h;
                (image(map, &zp)?, 2.0 * h)
            }
        };
        zp[c] = z[c];
        for (r, &cr) in coords.iter().enumerate() {
            jac[(r, j)] = (out[cr] - back[cr]) / w;
        }
    }
    Ok(jac)
}

/// The stride map of a hybrid system with a section chart. `W` may be a walker or a reference
/// to one.
#[derive(Debug, Clone)]
pub struct StrideMap<W> {
    /// The walker (hybrid system and chart).
    pub walker: W,
    /// Stride options.
    pub options: StrideOptions,
}

impl<W: HybridSystem + SectionChart> StrideMap<W> {
    /// The stride map of `walker` with `options`.
    pub fn new(walker: W, options: StrideOptions) -> Self {
        Self { walker, options }
    }
}

impl<W: HybridSystem + SectionChart> PoincareMap for StrideMap<W> {
    fn dim(&self) -> usize {
        self.walker.reduced_dim()
    }

    fn coordinates(&self) -> Vec<SectionCoordinate> {
        self.walker.coordinates()
    }

    fn apply(&self, z: &[f64], jacobian: bool) -> Result<MapOutcome> {
        let w = &self.walker;
        let n = w.dim();
        let r = w.reduced_dim();
        let mut x = vec![0.0; n];
        w.lift(z, &mut x);
        match simulate_stride(w, &x, jacobian, &self.options)? {
            StrideOutcome::Failed { mode, .. } => Ok(MapOutcome::Failed { mode }),
            StrideOutcome::Step(s) => {
                let mut zn = vec![0.0; r];
                w.project(&s.x_plus, &mut zn);
                let jac = if let Some(sens) = s.sensitivity {
                    let mut dl = DMatrix::zeros(n, r);
                    w.lift_jacobian(z, &mut dl);
                    let mut dp = DMatrix::zeros(r, n);
                    w.project_jacobian(&s.x_plus, &mut dp);
                    Some(dp * sens * dl)
                } else {
                    None
                };
                Ok(MapOutcome::Step {
                    z: zn,
                    duration: s.duration,
                    jacobian: jac,
                })
            }
        }
    }
}

/// The `p`-fold iterate `S^p` of a map (for period-p orbits), Jacobian by the chain rule.
#[derive(Debug, Clone, Copy)]
pub struct Iterated<'a, M: ?Sized> {
    /// The map.
    pub map: &'a M,
    /// Number of iterations p ≥ 1 (`p = 0` is applied as `p = 1`: documented outcome).
    pub p: usize,
}

impl<T: SectionChart + ?Sized> SectionChart for &T {
    fn reduced_dim(&self) -> usize {
        (**self).reduced_dim()
    }
    fn lift(&self, z: &[f64], x: &mut [f64]) {
        (**self).lift(z, x)
    }
    fn project(&self, x: &[f64], z: &mut [f64]) {
        (**self).project(x, z)
    }
    fn coordinates(&self) -> Vec<SectionCoordinate> {
        (**self).coordinates()
    }
    fn lift_jacobian(&self, z: &[f64], jac: &mut DMatrix<f64>) {
        (**self).lift_jacobian(z, jac)
    }
    fn project_jacobian(&self, x: &[f64], jac: &mut DMatrix<f64>) {
        (**self).project_jacobian(x, jac)
    }
}

impl<M: PoincareMap + ?Sized> PoincareMap for Iterated<'_, M> {
    fn dim(&self) -> usize {
        self.map.dim()
    }
    fn coordinates(&self) -> Vec<SectionCoordinate> {
        self.map.coordinates()
    }
    fn apply(&self, z: &[f64], jacobian: bool) -> Result<MapOutcome> {
        let r = self.map.dim();
        let mut cur = z.to_vec();
        let mut total = 0.0;
        let mut jac = jacobian.then(|| DMatrix::identity(r, r));
        for _ in 0..self.p.max(1) {
            match self.map.apply(&cur, jacobian)? {
                MapOutcome::Failed { mode } => return Ok(MapOutcome::Failed { mode }),
                MapOutcome::Step {
                    z,
                    duration,
                    jacobian: j,
                } => {
                    cur = z;
                    total += duration;
                    if let (Some(acc), Some(j)) = (jac.as_mut(), j) {
                        *acc = j * &*acc;
                    }
                }
            }
        }
        Ok(MapOutcome::Step {
            z: cur,
            duration: total,
            jacobian: jac,
        })
    }
}

/// How the stride-map Jacobian is obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum JacobianMethod {
    /// Variational equations with saltation at the reset (exact up to integration error).
    Sensitivity,
    /// Central finite differences with [`FD_STEP`].
    FiniteDifference,
}

/// Options of [`find_fixed_point`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FixedPointOptions {
    /// Newton stops when `‖S(z) − z‖∞ ≤ tol`, default 1e-11 (the stride map is evaluated to
    /// ≈ 1e-11 by default, so smaller residuals are round-off; a residual within 10·tol is
    /// accepted when the line search can no longer decrease it).
    pub tol: f64,
    /// Newton iteration budget, default 40.
    pub max_newton: usize,
    /// Backtracking halvings per Newton step before falling back to map iteration, default 12.
    pub max_halvings: usize,
    /// Map iterations of the fallback (only useful near a stable fixed point), default 200.
    pub fallback_iterations: usize,
    /// Jacobian used in Newton (default [`JacobianMethod::Sensitivity`]).
    pub jacobian: JacobianMethod,
    /// Map iterations applied to the seed before Newton (default 0). Near a *stable* fixed
    /// point they move a rough seed into Newton's basin of that fixed point (and away from a
    /// nearby unstable one); a failing stride stops them and Newton starts from the last
    /// iterate.
    pub pre_iterations: usize,
}

impl Default for FixedPointOptions {
    fn default() -> Self {
        Self {
            tol: 1e-11,
            max_newton: 40,
            max_halvings: 12,
            fallback_iterations: 200,
            jacobian: JacobianMethod::Sensitivity,
            pre_iterations: 0,
        }
    }
}

/// A fixed point `z* = S(z*)` with its linearisation: the multipliers (eigenvalues of
/// `DS(z*)`) and the Floquet modes (multipliers with their eigenvectors in the map's labelled
/// coordinates).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FixedPoint {
    /// The fixed point.
    pub z: Vec<f64>,
    /// Return time (model time units).
    pub duration: f64,
    /// `DS(z*)`.
    pub jacobian: DMatrix<f64>,
    /// Eigenvalues of `DS(z*)` (the multipliers), by decreasing modulus (nalgebra's Schur
    /// decomposition, [`sorted_eigenvalues`]).
    pub eigenvalues: Vec<Complex<f64>>,
    /// The Floquet modes of `DS(z*)`: multipliers with unit eigenvectors in the coordinates of
    /// [`PoincareMap::coordinates`], same order as `eigenvalues` (faer's eigensolver; the two
    /// sets of multipliers agree to rounding, see [`FloquetModes`]).
    pub modes: FloquetModes,
    /// `‖S(z*) − z*‖∞`.
    pub residual: f64,
    /// Newton iterations used.
    pub iterations: usize,
}

impl FixedPoint {
    /// Spectral radius max |λ|.
    pub fn spectral_radius(&self) -> f64 {
        self.eigenvalues.first().map_or(0.0, |z| z.norm())
    }
    /// True if all |λ| < 1.
    pub fn is_stable(&self) -> bool {
        self.spectral_radius() < 1.0
    }
}

/// Eigenvalues of a square matrix sorted by decreasing modulus (ties: larger imaginary part
/// first, so conjugate pairs come out in a fixed order).
///
/// Infallible; documented outcome for hostile input: a matrix with a non-finite entry, or one
/// whose Schur iteration does not converge within a bounded budget (10 000 iterations;
/// nalgebra's own `complex_eigenvalues` has no bound and could spin forever on NaN
/// entries), gives `n` NaN eigenvalues. [`find_fixed_point`] turns that into a typed error.
///
/// # Panics
/// If `m` is not square (programmer error).
#[track_caller]
pub fn sorted_eigenvalues(m: &DMatrix<f64>) -> Vec<Complex<f64>> {
    assert!(m.is_square(), "eigenvalues of a non-square matrix");
    try_sorted_eigenvalues(m).unwrap_or_else(|_| vec![Complex::new(f64::NAN, f64::NAN); m.nrows()])
}

/// [`sorted_eigenvalues`] with a typed error instead of NaN eigenvalues.
pub(crate) fn try_sorted_eigenvalues(m: &DMatrix<f64>) -> Result<Vec<Complex<f64>>> {
    let mut e = crate::flow::eigenvalues(m)?;
    e.sort_by(|a, b| {
        b.norm()
            .total_cmp(&a.norm())
            .then(b.re.total_cmp(&a.re))
            .then(b.im.total_cmp(&a.im))
    });
    Ok(e)
}

fn map_jacobian<M: PoincareMap + ?Sized>(
    map: &M,
    z: &[f64],
    method: JacobianMethod,
) -> Result<(Vec<f64>, f64, DMatrix<f64>)> {
    let sens = matches!(method, JacobianMethod::Sensitivity);
    match map.apply(z, sens)? {
        MapOutcome::Failed { mode } => Err(Error::TrajectoryFailed { mode, t: f64::NAN }),
        MapOutcome::Step {
            z: zn,
            duration,
            jacobian,
        } => {
            let j = match jacobian {
                Some(j) => j,
                None => map.jacobian_fd(z, FD_STEP)?,
            };
            Ok((zn, duration, j))
        }
    }
}

/// `‖a − b‖∞`, NaN if any difference is NaN (`f64::max` alone ignores NaN, which let a
/// residual with a NaN component look converged).
pub(crate) fn inf_norm_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).fold(0.0_f64, |m, (x, y)| {
        let d = (x - y).abs();
        if d.is_nan() { d } else { m.max(d) }
    })
}

/// Fixed point of `map` from `seed` by safeguarded Newton.
///
/// Each Newton step solves `(DS − I) δ = −(S(z) − z)` and is halved until the residual
/// decreases (and the stride does not fail); when that fails, `fallback_iterations` plain map
/// iterations `z ← S(z)` are tried (they converge only to a stable fixed point) and Newton
/// resumes from there.
///
/// Every loop is bounded: at most `max_newton` Newton steps, `max_halvings + 1` trial points
/// per step, one fallback of `fallback_iterations` map iterations, `pre_iterations` before.
///
/// # Errors
/// [`Error::NonPositive`] for a `tol` that is not > 0 ([`Error::NonFinite`] if not finite);
/// [`Error::TrajectoryFailed`] if the stride from the seed fails; [`Error::NoConvergence`]
/// (also for a residual that is NaN); [`Error::Singular`] if `DS − I` is singular (a fold); [`Error::NonFinite`] for a
/// non-finite Jacobian at the converged point; [`Error::DimensionMismatch`] if the map's
/// [`PoincareMap::coordinates`] do not match its dimension, or if `seed.len() != map.dim()`
/// (`expected` the map's dimension, `found` the seed's length); integrator errors (a
/// non-finite seed is [`Error::Phs`]).
pub fn find_fixed_point<M: PoincareMap + ?Sized>(
    map: &M,
    seed: &[f64],
    opts: &FixedPointOptions,
) -> Result<FixedPoint> {
    let r = map.dim();
    crate::error::ensure_len("seed (length)", seed.len(), r)?;
    ensure_positive("tol", opts.tol)?;
    let mut z = seed.to_vec();
    for _ in 0..opts.pre_iterations {
        match map.apply(&z, false)? {
            MapOutcome::Step { z: n, .. } => z = n,
            MapOutcome::Failed { .. } => break,
        }
    }
    let coordinates = map.coordinates();
    let coordinates = &coordinates;
    let mut fallback_used = false;
    let mut it = 0;
    loop {
        let (zn, duration, jac) = map_jacobian(map, &z, opts.jacobian)?;
        let res = inf_norm_diff(&zn, &z);
        let iterations = it;
        let converged = move |z: Vec<f64>, jac: DMatrix<f64>| -> Result<FixedPoint> {
            // Jacobian at the converged point (from the last evaluation, at z); a non-finite
            // Jacobian or return time is a typed error, never NaN inside `Ok`
            ensure_finite("return time", duration)?;
            let eigenvalues = try_sorted_eigenvalues(&jac)?;
            let modes = FloquetModes::new(&jac, coordinates.clone())?;
            Ok(FixedPoint {
                z,
                duration,
                jacobian: jac,
                eigenvalues,
                modes,
                residual: res,
                iterations,
            })
        };
        // `res` is finite here or NaN/∞ never counts as converged (a tol near f64::MAX made
        // 10·tol = ∞ accept an infinite residual)
        if res.is_finite() && res <= opts.tol {
            return converged(z, jac);
        }
        if it >= opts.max_newton {
            return Err(Error::NoConvergence {
                what: "stride-map fixed point",
                iterations: it,
                residual: res,
            });
        }
        it += 1;
        let a = &jac - DMatrix::identity(r, r);
        let rhs = DVector::from_iterator(r, zn.iter().zip(&z).map(|(a, b)| b - a));
        let delta = a.lu().solve(&rhs).ok_or(Error::Singular {
            context: "stride-map Newton",
        })?;
        let mut lambda = 1.0;
        let mut accepted = None;
        for _ in 0..=opts.max_halvings {
            let trial: Vec<f64> = z
                .iter()
                .zip(delta.iter())
                .map(|(a, d)| a + lambda * d)
                .collect();
            if let MapOutcome::Step { z: tn, .. } = map.apply(&trial, false)? {
                let tr = inf_norm_diff(&tn, &trial);
                if tr < res || tr <= opts.tol {
                    accepted = Some(trial);
                    break;
                }
            }
            lambda *= 0.5;
        }
        match accepted {
            Some(t) => z = t,
            None if res.is_finite() && res <= 10.0 * opts.tol => return converged(z, jac),
            None if !fallback_used => {
                fallback_used = true;
                let mut cur = z.clone();
                for _ in 0..opts.fallback_iterations {
                    match map.apply(&cur, false)? {
                        MapOutcome::Step { z: nz, .. } => cur = nz,
                        MapOutcome::Failed { .. } => break,
                    }
                }
                z = cur;
            }
            None => {
                return Err(Error::NoConvergence {
                    what: "stride-map fixed point (line search)",
                    iterations: it,
                    residual: res,
                });
            }
        }
    }
}

/// Result of iterating a map from a point: the period of the attractor reached, if any.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Periodicity {
    /// A period-p orbit (`‖z_{k+p} − z_k‖∞ ≤ tol` on the recorded iterates) with its points.
    Period {
        /// Period p.
        p: usize,
        /// The p points of the orbit.
        points: Vec<Vec<f64>>,
    },
    /// No period ≤ `max_period` found (chaotic or slowly converging); the recorded iterates.
    Aperiodic {
        /// The recorded iterates.
        points: Vec<Vec<f64>>,
    },
    /// The walker failed after `steps` strides.
    Failed {
        /// Strides completed.
        steps: usize,
        /// Failure mode.
        mode: FailureMode,
    },
}

/// A walk on a stride map: the iterates `S(z₀), S²(z₀), …` as an iterator of map outcomes.
///
/// Each item is one stride: `Ok(MapOutcome::Step { .. })` (no Jacobian), or the
/// `Ok(MapOutcome::Failed { .. })` of the stride that failed, or the error of the stride that
/// could not be integrated; the walk ends after a failure or an error. It is unbounded
/// otherwise: bound it with [`Iterator::take`].
///
/// ```
/// use gait_limit_cycle::{MapOutcome, SimplestWalker, StrideMap, StrideOptions, Walk};
/// let w = SimplestWalker::garcia_1998(0.009)?;
/// let map = StrideMap::new(w, StrideOptions::default());
/// let strides: Vec<MapOutcome> = Walk::new(&map, &w.seed()).take(3).collect::<Result<_, _>>()?;
/// assert_eq!(strides.len(), 3);
/// # Ok::<(), gait_limit_cycle::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct Walk<'a, M: ?Sized> {
    map: &'a M,
    z: Vec<f64>,
    ended: bool,
}

impl<'a, M: PoincareMap + ?Sized> Walk<'a, M> {
    /// A walk on `map` from the section point `z0`.
    pub fn new(map: &'a M, z0: &[f64]) -> Self {
        Self {
            map,
            z: z0.to_vec(),
            ended: false,
        }
    }

    /// The section point the next stride starts from.
    pub fn position(&self) -> &[f64] {
        &self.z
    }
}

impl<M: PoincareMap + ?Sized> Iterator for Walk<'_, M> {
    type Item = Result<MapOutcome>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.ended {
            return None;
        }
        let out = self.map.apply(&self.z, false);
        match &out {
            Ok(MapOutcome::Step { z, .. }) => self.z.clone_from(z),
            Ok(MapOutcome::Failed { .. }) | Err(_) => self.ended = true,
        }
        Some(out)
    }
}

/// Options of [`detect_period`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PeriodOptions {
    /// Map iterations before recording, default 60 (a deviation along a multiplier of modulus
    /// 0.8 shrinks by 0.8⁶⁰ ≈ 1.5e-6, to about the default `tol`).
    pub transient: usize,
    /// Iterates recorded after the transient, default 8 (each period up to `max_period` is
    /// then checked on at least `record − max_period` pairs).
    pub record: usize,
    /// Largest period looked for, default 4.
    pub max_period: usize,
    /// Distance `‖z_{k+p} − z_k‖∞` below which recorded iterates count as equal, default
    /// 1e-6 (model units; above the integration noise of the walkers' maps, ≈ 1e-7).
    pub tol: f64,
}

impl Default for PeriodOptions {
    fn default() -> Self {
        Self {
            transient: 60,
            record: 8,
            max_period: 4,
            tol: 1e-6,
        }
    }
}

/// Iterate `map` `opts.transient` times from `z0` (a [`Walk`]), then record `opts.record`
/// iterates and detect the smallest period `p ≤ opts.max_period` with
/// `‖z_{k+p} − z_k‖∞ ≤ opts.tol` for all recorded k.
///
/// # Errors
/// [`Error::NonFinite`] / [`Error::OutOfRange`] for a `tol` that is not finite and ≥ 0;
/// [`Error::InvalidCount`] if `transient + record` overflows `usize`; integrator errors.
pub fn detect_period<M: PoincareMap + ?Sized>(
    map: &M,
    z0: &[f64],
    opts: &PeriodOptions,
) -> Result<Periodicity> {
    let PeriodOptions {
        transient,
        record,
        max_period,
        tol,
    } = *opts;
    ensure_finite("tol", tol)?;
    if tol < 0.0 {
        return Err(Error::OutOfRange {
            name: "tol",
            value: tol,
            min: 0.0,
            max: f64::INFINITY,
        });
    }
    let total = transient.checked_add(record).ok_or(Error::InvalidCount {
        name: "transient + record iterations",
        count: usize::MAX,
        min: 0,
        max: usize::MAX,
    })?;
    // grows with the iterates actually recorded (`with_capacity(record)` aborted on
    // `record = usize::MAX` before the first stride)
    let mut pts = Vec::new();
    for (k, out) in Walk::new(map, z0).take(total).enumerate() {
        match out? {
            MapOutcome::Step { z, .. } if k >= transient => pts.push(z),
            MapOutcome::Step { .. } => {}
            MapOutcome::Failed { mode } => return Ok(Periodicity::Failed { steps: k, mode }),
        }
    }
    match period_of_points(&pts, max_period, tol) {
        Some(p) => {
            let points = pts[pts.len() - p..].to_vec();
            Ok(Periodicity::Period { p, points })
        }
        None => Ok(Periodicity::Aperiodic { points: pts }),
    }
}

/// The smallest period `p ≤ max_period` of a recorded sequence of section points:
/// `‖z_k − z_{k+p}‖∞ ≤ tol` for every pair the record holds (`None` if no period up to
/// `max_period` fits, or fewer than two points). A NaN coordinate never matches.
///
/// ```
/// let pts = vec![vec![0.0], vec![1.0], vec![0.0], vec![1.0]];
/// assert_eq!(gait_limit_cycle::period_of_points(&pts, 4, 1e-9), Some(2));
/// assert_eq!(gait_limit_cycle::period_of_points(&pts, 1, 1e-9), None);
/// ```
pub fn period_of_points(points: &[Vec<f64>], max_period: usize, tol: f64) -> Option<usize> {
    (1..=max_period.min(points.len().saturating_sub(1)))
        .find(|&p| (0..points.len() - p).all(|k| inf_norm_diff(&points[k], &points[k + p]) <= tol))
}
