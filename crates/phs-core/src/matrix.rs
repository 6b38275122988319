//! Matrix newtypes that carry the invariants of port-Hamiltonian structure:
//! [`SkewSymmetric`] (J = −Jᵀ) and [`Dissipation`] (R = Rᵀ ⪰ 0).

use nalgebra::DMatrix;

use crate::linalg::{self, Scaling};
use crate::{Error, Result};

/// Relative tolerance for the structural checks of user matrices.
///
/// A defect of a few ulps times the matrix scale is round-off from the user's
/// own arithmetic (e.g. `B − Bᵀ` computed from a product), not a modelling error.
pub const STRUCTURE_RTOL: f64 = 1e-12;

/// `(A − Aᵀ)/2`, halving first so that no intermediate overflows.
fn skew_half(a: &DMatrix<f64>) -> DMatrix<f64> {
    a * 0.5 - a.transpose() * 0.5
}

fn scale(m: &DMatrix<f64>) -> f64 {
    m.iter().fold(0.0_f64, |a, v| a.max(v.abs())).max(1.0)
}

fn check_finite(name: &'static str, m: &DMatrix<f64>) -> Result<()> {
    match m.iter().find(|v| !v.is_finite()) {
        Some(&value) => Err(Error::NonFinite { name, value }),
        None => Ok(()),
    }
}

fn check_square(name: &'static str, m: &DMatrix<f64>) -> Result<()> {
    if m.nrows() == m.ncols() {
        Ok(())
    } else {
        Err(Error::DimensionMismatch {
            name,
            expected: m.nrows(),
            got: m.ncols(),
        })
    }
}

/// A skew-symmetric matrix `J = −Jᵀ`: the interconnection (Dirac) structure
/// of an input–output port-Hamiltonian system (3.8)–(3.9). For every `e`,
/// `eᵀ J e = 0`, which is power continuity.
///
/// # Examples
/// ```
/// use nalgebra::DMatrix;
/// use phs_core::SkewSymmetric;
/// let j = SkewSymmetric::new(DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, 0.0])).unwrap();
/// assert_eq!(j.dim(), 2);
/// assert!(SkewSymmetric::new(DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 1.0, 0.0])).is_err());
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "SkewSymmetricRepr")
)]
pub struct SkewSymmetric(DMatrix<f64>);

/// The serialised matrix of a [`SkewSymmetric`], checked by [`SkewSymmetric::new`] on deserialisation.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct SkewSymmetricRepr(DMatrix<f64>);

#[cfg(feature = "serde")]
impl TryFrom<SkewSymmetricRepr> for SkewSymmetric {
    type Error = Error;
    fn try_from(r: SkewSymmetricRepr) -> Result<Self> {
        Self::new(r.0)
    }
}

impl SkewSymmetric {
    /// Checked constructor.
    ///
    /// # Errors
    /// [`Error::NonFinite`], [`Error::DimensionMismatch`] (not square), or
    /// [`Error::NotSkewSymmetric`] when `max |J + Jᵀ| > STRUCTURE_RTOL · max(1, max|J|)`.
    pub fn new(j: DMatrix<f64>) -> Result<Self> {
        check_finite("J", &j)?;
        check_square("J", &j)?;
        let tol = STRUCTURE_RTOL * scale(&j);
        let defect = (&j + j.transpose()).amax();
        if defect > tol {
            return Err(Error::NotSkewSymmetric {
                max_defect: defect,
                tolerance: tol,
            });
        }
        // Exact skew-symmetry: remove the admissible round-off. Halve before subtracting so
        // that entries near f64::MAX do not overflow.
        Ok(Self(skew_half(&j)))
    }

    /// Skew-symmetric part `(A − Aᵀ)/2` of any square matrix (never fails for finite input).
    ///
    /// # Errors
    /// [`Error::NonFinite`] or [`Error::DimensionMismatch`].
    pub fn skew_part(a: &DMatrix<f64>) -> Result<Self> {
        check_finite("A", a)?;
        check_square("A", a)?;
        Ok(Self(skew_half(a)))
    }

    /// The zero structure of dimension `n`.
    pub fn zeros(n: usize) -> Self {
        Self(DMatrix::zeros(n, n))
    }

    /// Wrap without checking, for structures assembled inside a model's
    /// [`PortHamiltonian::structure`](crate::PortHamiltonian::structure) (called at every
    /// right-hand side evaluation). The caller guarantees finite entries and `J = −Jᵀ`.
    /// Validating constructors that take a `SkewSymmetric` ([`LinearPhs::new`](crate::LinearPhs::new))
    /// check it again.
    pub fn new_unchecked(j: DMatrix<f64>) -> Self {
        Self(j)
    }

    /// Dimension `n` of the `n × n` matrix.
    pub fn dim(&self) -> usize {
        self.0.nrows()
    }

    /// The matrix.
    pub fn as_matrix(&self) -> &DMatrix<f64> {
        &self.0
    }

    /// The matrix, by value.
    pub fn into_inner(self) -> DMatrix<f64> {
        self.0
    }
}

/// A dissipation matrix `R = Rᵀ ⪰ 0` of (3.5)/(3.9): the power `eᵀ R e ≥ 0`
/// leaves the system through the resistive port.
///
/// # Examples
/// ```
/// use nalgebra::DMatrix;
/// use phs_core::Dissipation;
/// let r = Dissipation::new(DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 0.0, 0.3])).unwrap();
/// assert_eq!(r.dim(), 2);
/// assert!(Dissipation::new(DMatrix::from_row_slice(1, 1, &[-0.1])).is_err());
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "DissipationRepr")
)]
pub struct Dissipation(DMatrix<f64>);

/// The serialised matrix of a [`Dissipation`], checked by [`Dissipation::new`] on deserialisation.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct DissipationRepr(DMatrix<f64>);

#[cfg(feature = "serde")]
impl TryFrom<DissipationRepr> for Dissipation {
    type Error = Error;
    fn try_from(r: DissipationRepr) -> Result<Self> {
        Self::new(r.0)
    }
}

impl Dissipation {
    /// Checked constructor.
    ///
    /// # Errors
    /// [`Error::NonFinite`], [`Error::DimensionMismatch`] (not square),
    /// [`Error::NotSymmetric`], or [`Error::NotPositiveSemiDefinite`] when the
    /// smallest eigenvalue is below `−n · STRUCTURE_RTOL · max(1, max|R|)`;
    /// [`Error::NoConvergence`] if the (bounded) eigenvalue iteration fails.
    pub fn new(r: DMatrix<f64>) -> Result<Self> {
        check_finite("R", &r)?;
        check_square("R", &r)?;
        let s = scale(&r);
        let tol = STRUCTURE_RTOL * s;
        let defect = (&r - r.transpose()).amax();
        if defect > tol {
            return Err(Error::NotSymmetric {
                max_defect: defect,
                tolerance: tol,
            });
        }
        // Halve before adding so that entries near f64::MAX do not overflow.
        let sym = &r * 0.5 + r.transpose() * 0.5;
        if sym.nrows() > 0 {
            // Eigenvalues of the symmetric part, decomposed as sym / max(1, max|sym|) (entries
            // ≤ 1: no overflow inside the QR iteration, subnormal entries flushed), compared
            // with the tolerance relative to the same scale.
            let eig = linalg::symmetric_eigen(&sym, Scaling::UnitMax)?;
            let min_eig = eig.value.eigenvalues.min();
            if min_eig * eig.scale < -STRUCTURE_RTOL * (sym.nrows() as f64) * s {
                return Err(Error::NotPositiveSemiDefinite {
                    min_eigenvalue: min_eig * eig.scale,
                });
            }
        }
        Ok(Self(sym))
    }

    /// The zero (lossless) dissipation of dimension `n`.
    pub fn zeros(n: usize) -> Self {
        Self(DMatrix::zeros(n, n))
    }

    /// Wrap without checking, for matrices assembled inside a model's
    /// [`PortHamiltonian::dissipation`](crate::PortHamiltonian::dissipation). The caller
    /// guarantees finite entries and `R = Rᵀ ⪰ 0`. Validating constructors that take a
    /// `Dissipation` ([`LinearPhs::new`](crate::LinearPhs::new)) check it again.
    pub fn new_unchecked(r: DMatrix<f64>) -> Self {
        Self(r)
    }

    /// Dimension `n` of the `n × n` matrix.
    pub fn dim(&self) -> usize {
        self.0.nrows()
    }

    /// The matrix.
    pub fn as_matrix(&self) -> &DMatrix<f64> {
        &self.0
    }

    /// The matrix, by value.
    pub fn into_inner(self) -> DMatrix<f64> {
        self.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_non_finite_and_non_square() {
        let nan = DMatrix::from_row_slice(1, 1, &[f64::NAN]);
        assert!(matches!(
            SkewSymmetric::new(nan.clone()),
            Err(Error::NonFinite { .. })
        ));
        assert!(matches!(
            Dissipation::new(nan),
            Err(Error::NonFinite { .. })
        ));
        let rect = DMatrix::zeros(2, 3);
        assert!(matches!(
            SkewSymmetric::new(rect.clone()),
            Err(Error::DimensionMismatch { .. })
        ));
        assert!(matches!(
            Dissipation::new(rect),
            Err(Error::DimensionMismatch { .. })
        ));
    }

    #[test]
    fn dissipation_rejects_asymmetric_and_indefinite() {
        let asym = DMatrix::from_row_slice(2, 2, &[1.0, 0.5, 0.0, 1.0]);
        assert!(matches!(
            Dissipation::new(asym),
            Err(Error::NotSymmetric { .. })
        ));
        let indef = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 1.0]);
        assert!(matches!(
            Dissipation::new(indef),
            Err(Error::NotPositiveSemiDefinite { .. })
        ));
    }
}
