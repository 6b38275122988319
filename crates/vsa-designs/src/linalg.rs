//! The workspace's bounded, overflow-safe decompositions ([`phs_core::linalg`]) with this
//! crate's errors (crate-private).
//!
//! nalgebra's `svd()` / `symmetric_eigenvalues()` iterate without bound, panic on empty
//! matrices, and can produce NaN (then panic "Singular value was NaN") for entries near
//! `f64::MAX` or subnormal entries. [`phs_core::linalg`] bounds the iteration, rejects empty
//! input, and rescales (divides by the largest entry) only when the entries are extreme
//! ([`Scaling::WhenExtreme`]); ordinary matrices are decomposed unchanged.

use nalgebra::{DMatrix, DVector, Dyn, SVD};
use phs_core::linalg::{self, Scaling};

use crate::error::{Error, Result};

/// Relative magnitude (to the largest entry) below which an entry is flushed to zero
/// ([`phs_core::linalg::FLUSH_RELATIVE`]).
pub(crate) const FLUSH_RELATIVE: f64 = linalg::FLUSH_RELATIVE;

/// This crate's error for a failed decomposition of `m`.
fn to_error(e: phs_core::Error) -> Error {
    match e {
        phs_core::Error::NoConvergence {
            what, iterations, ..
        } => Error::NoConvergence {
            what,
            iterations,
            residual: f64::NAN,
        },
        phs_core::Error::Empty { .. } => Error::NonFiniteDerived {
            name: "empty matrix",
            value: f64::NAN,
        },
        phs_core::Error::NonFinite { value, .. } => Error::NonFiniteDerived {
            name: "matrix entry",
            value,
        },
        other => Error::Phs(other),
    }
}

/// The SVD (with `U` if `want_u`, `Vᵀ` if `want_v`) of a finite, non-empty matrix `m`,
/// decomposed as `m / scale`: returns `(svd, scale)` (`scale = 1` for ordinary entries).
/// Singular values of `m` are `scale · svd.singular_values`.
///
/// # Errors
/// [`Error::NoConvergence`] if the bounded iteration does not converge or returns non-finite
/// values; [`Error::NonFiniteDerived`] for an empty or non-finite matrix.
pub(crate) fn svd(
    m: &DMatrix<f64>,
    want_u: bool,
    want_v: bool,
) -> Result<(SVD<f64, Dyn, Dyn>, f64)> {
    let s = linalg::svd(m, want_u, want_v, Scaling::WhenExtreme).map_err(to_error)?;
    Ok((s.value, s.scale))
}

/// Eigenvalues of the symmetric part of a finite, non-empty square matrix (the input is
/// symmetrised halving first, so that entries near `f64::MAX` do not overflow).
///
/// # Errors
/// As [`svd`].
pub(crate) fn symmetric_eigenvalues(m: &DMatrix<f64>) -> Result<DVector<f64>> {
    linalg::symmetric_eigenvalues(m, Scaling::WhenExtreme).map_err(to_error)
}
