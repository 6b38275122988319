//! Floquet modes of a stride map: eigenvalues *and* right eigenvectors of the (nonsymmetric)
//! Poincaré-map Jacobian `DS(z*)` at a fixed point, in the labelled coordinates of the section.
//!
//! A perturbation `δz` of the fixed point evolves as `δz_k = DS^k δz`; along the eigenvector
//! `v` of the multiplier `λ` (`DS v = λ v`) it is `λ^k` times the start, so the mode of the
//! multiplier of largest modulus is the direction in which the gait recovers most slowly (or,
//! beyond a bifurcation, diverges fastest). The multipliers alone (nalgebra's Schur
//! decomposition, [`crate::sorted_eigenvalues`]) do not say which coordinates that direction
//! moves; the eigenvectors here do.
//!
//! The decomposition is faer's dense nonsymmetric eigensolver (Hessenberg reduction, real
//! Schur form by the implicit double-shift QR, eigenvectors by back-substitution on the
//! quasi-triangular factor, LAPACK's `dgeev` path), called sequentially (`Par::Seq`), so results
//! do not depend on a global thread setting. Each eigenvector is then normalised
//! deterministically:
//!
//! ```text
//! ‖v‖₂ = 1,   v_p real and > 0,   p = first index of the largest |v_i|
//! ```
//!
//! so a real eigenvector is real (imaginary parts exactly 0), the two vectors of a complex pair
//! are exact conjugates, and the same matrix gives the same bits on every run. Modes are ordered
//! as [`crate::sorted_eigenvalues`]: by decreasing modulus, ties by decreasing real and then
//! imaginary part (`λ` before `λ̄` for `Im λ > 0`).
//!
//! Each mode carries its relative residual `‖DS v − λ v‖₂ / ‖DS‖_F` (backward error of the
//! eigenpair; a few ε for a well-conditioned matrix). For a defective or nearly defective
//! matrix the eigenvalues are ill-conditioned and the eigenvectors of a cluster nearly parallel;
//! the residual stays small, the vectors are still right eigenvectors of a nearby matrix.

use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{self, ComputeEigenvectors, EvdParams};
use faer::{Mat, Par, Spec};
use nalgebra::{Complex, DMatrix};

use crate::error::{Error, Result};

/// One coordinate of a Poincaré section: its symbol and its unit.
#[derive(Debug, Clone, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SectionCoordinate {
    /// Symbol of the coordinate (e.g. `θ`, `θ̇`, `z`).
    pub name: String,
    /// SI unit (e.g. `rad`, `rad/s`, `m`); for dimensionless models the time unit of the model
    /// (e.g. `rad/√(L/g)`).
    pub unit: String,
}

impl SectionCoordinate {
    /// A coordinate named `name` in `unit`.
    pub fn new(name: impl Into<String>, unit: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            unit: unit.into(),
        }
    }

    /// Generic labels `z0, z1, …` without unit (the default of a map that names none).
    pub fn generic(dim: usize) -> Vec<Self> {
        (0..dim).map(|i| Self::new(format!("z{i}"), "")).collect()
    }
}

/// One Floquet mode: a multiplier and its unit right eigenvector.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FloquetMode {
    /// The multiplier λ (eigenvalue of `DS`).
    pub multiplier: Complex<f64>,
    /// |λ|: the factor by which a perturbation along this mode shrinks per stride.
    pub modulus: f64,
    /// Right eigenvector `v` (`DS v = λ v`), `‖v‖₂ = 1`, its largest component real and
    /// positive; components in the section's coordinates and units
    /// ([`FloquetModes::coordinates`]).
    pub vector: Vec<Complex<f64>>,
    /// Relative residual `‖DS v − λ v‖₂ / ‖DS‖_F` (0 for the zero matrix).
    pub residual: f64,
}

impl FloquetMode {
    /// True if λ is real (imaginary part exactly 0; then `vector` is real too).
    pub fn is_real(&self) -> bool {
        self.multiplier.im == 0.0
    }

    /// The squared moduli `|v_i|²` of the components (they sum to 1): how much of the mode lies
    /// along each coordinate, in the coordinates' own units.
    pub fn weights(&self) -> Vec<f64> {
        self.vector.iter().map(|c| c.norm_sqr()).collect()
    }

    /// The weights of the mode after dividing each component by a scale `s_i` of its
    /// coordinate (`|v_i/s_i|²`, renormalised to sum 1): the reading in units of `scales`, for
    /// sections whose coordinates have different units (angles, lengths, rates).
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] if `scales` has the wrong length; [`Error::NonPositive`]
    /// for a scale that is not > 0 ([`Error::NonFinite`] if not finite).
    pub fn weights_scaled(&self, scales: &[f64]) -> Result<Vec<f64>> {
        if scales.len() != self.vector.len() {
            return Err(Error::DimensionMismatch {
                name: "coordinate scales of a Floquet mode",
                expected: self.vector.len(),
                got: scales.len(),
            });
        }
        for &s in scales {
            crate::error::ensure_positive("coordinate scale", s)?;
        }
        let w: Vec<f64> = self
            .vector
            .iter()
            .zip(scales)
            .map(|(c, s)| (c / *s).norm_sqr())
            .collect();
        let total: f64 = w.iter().sum();
        Ok(w.iter().map(|x| x / total).collect())
    }

    /// Index of the component of largest modulus (the normalisation pivot: first such index).
    pub fn dominant_coordinate(&self) -> usize {
        pivot(&self.vector)
    }
}

/// The Floquet modes of a stride-map Jacobian in labelled section coordinates.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FloquetModes {
    /// The section's coordinates (the rows of every eigenvector).
    pub coordinates: Vec<SectionCoordinate>,
    /// The modes, by decreasing modulus of the multiplier (see the module docs for ties).
    pub modes: Vec<FloquetMode>,
}

impl FloquetModes {
    /// The Floquet modes of `jacobian` (n × n) with coordinates `coordinates` (n labels).
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] for a non-square matrix or a wrong number of coordinates;
    /// [`Error::NonFinite`] for a non-finite entry (or a non-finite result);
    /// [`Error::NoConvergence`] if the QR iteration does not converge.
    pub fn new(jacobian: &DMatrix<f64>, coordinates: Vec<SectionCoordinate>) -> Result<Self> {
        let (n, m) = jacobian.shape();
        if n != m {
            return Err(Error::DimensionMismatch {
                name: "columns of a Jacobian for eigenvectors (must equal its rows)",
                expected: n,
                got: m,
            });
        }
        if coordinates.len() != n {
            return Err(Error::DimensionMismatch {
                name: "section coordinates of a Floquet analysis",
                expected: n,
                got: coordinates.len(),
            });
        }
        if let Some(&v) = jacobian.iter().find(|v| !v.is_finite()) {
            return Err(Error::NonFinite {
                name: "Jacobian entry (Floquet modes)",
                value: v,
            });
        }
        let mut modes = eigenpairs(jacobian)?;
        modes.sort_by(|a, b| {
            b.modulus
                .total_cmp(&a.modulus)
                .then(b.multiplier.re.total_cmp(&a.multiplier.re))
                .then(b.multiplier.im.total_cmp(&a.multiplier.im))
        });
        Ok(Self { coordinates, modes })
    }

    /// The Floquet modes of `jacobian` with generic coordinate labels
    /// ([`SectionCoordinate::generic`]).
    ///
    /// # Errors
    /// As [`Self::new`].
    pub fn of_matrix(jacobian: &DMatrix<f64>) -> Result<Self> {
        Self::new(jacobian, SectionCoordinate::generic(jacobian.nrows()))
    }

    /// The mode of largest |λ| (the slowest to decay; `None` for a 0-dimensional section).
    pub fn slowest(&self) -> Option<&FloquetMode> {
        self.modes.first()
    }

    /// The multipliers, in the order of [`Self::modes`].
    pub fn multipliers(&self) -> Vec<Complex<f64>> {
        self.modes.iter().map(|m| m.multiplier).collect()
    }

    /// Largest relative residual of the modes (0 for an empty set).
    pub fn max_residual(&self) -> f64 {
        self.modes.iter().map(|m| m.residual).fold(0.0, f64::max)
    }
}

/// Index of the first component of largest modulus.
fn pivot(v: &[Complex<f64>]) -> usize {
    let mut p = 0;
    let mut best = -1.0;
    for (i, c) in v.iter().enumerate() {
        let a = c.norm();
        if a > best {
            best = a;
            p = i;
        }
    }
    p
}

/// Unit 2-norm, pivot component real and positive.
fn normalise(v: &mut [Complex<f64>]) {
    let norm = v.iter().map(|c| c.norm_sqr()).sum::<f64>().sqrt();
    if norm == 0.0 {
        return;
    }
    for c in v.iter_mut() {
        *c /= norm;
    }
    let p = pivot(v);
    let a = v[p].norm();
    let phase = v[p].conj() / a;
    for c in v.iter_mut() {
        *c *= phase;
    }
    v[p] = Complex::new(a, 0.0);
}

/// Same for a real vector (keeps the imaginary parts exactly zero).
fn normalise_real(v: &mut [f64]) {
    let norm = v.iter().map(|c| c * c).sum::<f64>().sqrt();
    if norm == 0.0 {
        return;
    }
    let mut p = 0;
    for i in 1..v.len() {
        if v[i].abs() > v[p].abs() {
            p = i;
        }
    }
    let s = if v[p] < 0.0 { -norm } else { norm };
    for c in v.iter_mut() {
        *c /= s;
    }
}

/// Eigenpairs of a finite square matrix by faer's real EVD (sequential), normalised, with
/// residuals; unsorted.
fn eigenpairs(a: &DMatrix<f64>) -> Result<Vec<FloquetMode>> {
    let n = a.nrows();
    if n == 0 {
        return Ok(Vec::new());
    }
    let fa = Mat::<f64>::from_fn(n, n, |i, j| a[(i, j)]);
    let mut s_re = Diag::<f64>::zeros(n);
    let mut s_im = Diag::<f64>::zeros(n);
    let mut u = Mat::<f64>::zeros(n, n);
    let params: Spec<EvdParams, f64> = Spec::default();
    let mut buf = MemBuffer::new(evd::evd_scratch::<f64>(
        n,
        ComputeEigenvectors::No,
        ComputeEigenvectors::Yes,
        Par::Seq,
        params,
    ));
    evd::evd_real(
        fa.as_ref(),
        s_re.as_mut(),
        s_im.as_mut(),
        None,
        Some(u.as_mut()),
        Par::Seq,
        MemStack::new(&mut buf),
        params,
    )
    .map_err(|_| Error::NoConvergence {
        what: "eigenvectors (real Schur form)",
        iterations: 0,
        residual: f64::NAN,
    })?;
    let re: Vec<f64> = s_re.column_vector().iter().copied().collect();
    let im: Vec<f64> = s_im.column_vector().iter().copied().collect();
    let norm_a = a.norm();
    let mut out = Vec::with_capacity(n);
    let mut j = 0;
    while j < n {
        if im[j] == 0.0 {
            let mut v: Vec<f64> = (0..n).map(|i| u[(i, j)]).collect();
            normalise_real(&mut v);
            let vc: Vec<Complex<f64>> = v.iter().map(|&x| Complex::new(x, 0.0)).collect();
            out.push(mode(a, norm_a, Complex::new(re[j], 0.0), vc)?);
            j += 1;
        } else {
            // a complex pair: λ = re + i·im with vector u_j + i·u_{j+1}, and its conjugate
            if j + 1 >= n {
                return Err(Error::NonFinite {
                    name: "unpaired complex eigenvalue (Floquet modes)",
                    value: im[j],
                });
            }
            let mut v: Vec<Complex<f64>> = (0..n)
                .map(|i| Complex::new(u[(i, j)], u[(i, j + 1)]))
                .collect();
            normalise(&mut v);
            let lam = Complex::new(re[j], im[j]);
            let vbar: Vec<Complex<f64>> = v.iter().map(|c| c.conj()).collect();
            out.push(mode(a, norm_a, lam, v)?);
            out.push(mode(a, norm_a, lam.conj(), vbar)?);
            j += 2;
        }
    }
    Ok(out)
}

fn mode(
    a: &DMatrix<f64>,
    norm_a: f64,
    multiplier: Complex<f64>,
    vector: Vec<Complex<f64>>,
) -> Result<FloquetMode> {
    let n = vector.len();
    let mut r2 = 0.0;
    for i in 0..n {
        let mut av = Complex::new(0.0, 0.0);
        for k in 0..n {
            av += vector[k] * a[(i, k)];
        }
        r2 += (av - multiplier * vector[i]).norm_sqr();
    }
    let residual = if norm_a > 0.0 {
        r2.sqrt() / norm_a
    } else {
        r2.sqrt()
    };
    let finite = multiplier.re.is_finite()
        && multiplier.im.is_finite()
        && residual.is_finite()
        && vector.iter().all(|c| c.re.is_finite() && c.im.is_finite());
    if !finite {
        return Err(Error::NonFinite {
            name: "eigenpair (Floquet modes)",
            value: multiplier.re,
        });
    }
    Ok(FloquetMode {
        modulus: multiplier.norm(),
        multiplier,
        vector,
        residual,
    })
}
