//! Bounded, overflow-safe decompositions (crate-private).
//!
//! nalgebra's `svd()` / `symmetric_eigenvalues()` iterate without bound, panic on empty
//! matrices, and can produce NaN (then panic "Singular value was NaN") for entries near
//! `f64::MAX` or subnormal entries. These wrappers bound the iteration, reject empty input, and
//! rescale (divide by the largest entry) only when the entries are extreme; ordinary matrices
//! are decomposed unchanged, so their results are bitwise those of the plain nalgebra calls.

use nalgebra::{DMatrix, DVector, Dyn, SVD};

use crate::error::{Error, Result};

/// Upper bound on the QR sweeps of one decomposition (the matrices here are at most a few
/// dozen rows; convergence takes a few sweeps per value).
pub(crate) const DECOMPOSITION_MAX_ITERATIONS: usize = 10_000;

/// Entries beyond `2^±RESCALE_EXPONENT` in modulus trigger the power-of-two rescaling.
const RESCALE_EXPONENT: i32 = 500;

/// Relative magnitude (to the largest entry) below which an entry is flushed to zero: such
/// entries are 64 orders of magnitude below round-off (and 70 below the rank tolerances), so
/// no decision changes, but their products inside the QR sweeps underflow and turn Givens
/// rotations into NaN (nalgebra then panics "Singular value was NaN"; 1e-150 was not enough:
/// entries 1 and 1e-145 in one matrix still did it).
pub(crate) const FLUSH_RELATIVE: f64 = 1e-80;

/// `(m / s, s)` with `s = max|m_ij|` when that is beyond `2^±RESCALE_EXPONENT`, else
/// `(m, 1)`; entries below `FLUSH_RELATIVE · max|m_ij|` set to zero.
fn conditioned(m: &DMatrix<f64>) -> (DMatrix<f64>, f64) {
    let amax = m.amax();
    let big = 2f64.powi(RESCALE_EXPONENT);
    // extreme entries: divide by the largest (not bitwise-exact, but every intermediate of
    // the decomposition stays finite); ordinary entries: no scaling at all
    let scale = if amax > big || (amax > 0.0 && amax < 1.0 / big) {
        amax
    } else {
        1.0
    };
    let flush = FLUSH_RELATIVE * amax;
    let needs_flush = m.iter().any(|&v| v != 0.0 && v.abs() < flush);
    if scale == 1.0 && !needs_flush {
        return (m.clone(), 1.0);
    }
    let scaled = m.map(|v| if v.abs() < flush { 0.0 } else { v / scale });
    (scaled, scale)
}

/// The SVD (with `U` if `want_u`, `Vᵀ` if `want_v`) of a finite, non-empty matrix `m`,
/// decomposed as `m / scale`: returns `(svd, scale)` (`scale = 1` for ordinary entries). Singular values of `m` are `scale · svd.singular_values`.
///
/// # Errors
/// [`Error::NoConvergence`] if the bounded iteration does not converge or returns non-finite
/// values; [`Error::NonFiniteDerived`] for an empty or non-finite matrix.
pub(crate) fn svd(
    m: &DMatrix<f64>,
    want_u: bool,
    want_v: bool,
) -> Result<(SVD<f64, Dyn, Dyn>, f64)> {
    check_input(m)?;
    let (scaled, scale) = conditioned(m);
    let svd = scaled
        .try_svd(want_u, want_v, f64::EPSILON, DECOMPOSITION_MAX_ITERATIONS)
        .filter(|s| s.singular_values.iter().all(|v| v.is_finite()))
        .ok_or(Error::NoConvergence {
            what: "singular value decomposition",
            iterations: DECOMPOSITION_MAX_ITERATIONS,
            residual: f64::NAN,
        })?;
    Ok((svd, scale))
}

/// Eigenvalues of the symmetric part of a finite, non-empty square matrix (the input is
/// symmetrised halving first, so that entries near `f64::MAX` do not overflow).
///
/// # Errors
/// As [`svd`].
pub(crate) fn symmetric_eigenvalues(m: &DMatrix<f64>) -> Result<DVector<f64>> {
    check_input(m)?;
    let sym = m * 0.5 + m.transpose() * 0.5;
    let (scaled, scale) = conditioned(&sym);
    let eig = nalgebra::SymmetricEigen::try_new(scaled, f64::EPSILON, DECOMPOSITION_MAX_ITERATIONS)
        .filter(|e| e.eigenvalues.iter().all(|v| v.is_finite()))
        .ok_or(Error::NoConvergence {
            what: "symmetric eigenvalue decomposition",
            iterations: DECOMPOSITION_MAX_ITERATIONS,
            residual: f64::NAN,
        })?;
    Ok(if scale == 1.0 {
        eig.eigenvalues
    } else {
        eig.eigenvalues * scale
    })
}

fn check_input(m: &DMatrix<f64>) -> Result<()> {
    if m.is_empty() {
        return Err(Error::NonFiniteDerived {
            name: "empty matrix",
            value: f64::NAN,
        });
    }
    if let Some(&value) = m.iter().find(|v| !v.is_finite()) {
        return Err(Error::NonFiniteDerived {
            name: "matrix entry",
            value,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn config() -> ProptestConfig {
        ProptestConfig {
            cases: 4000,
            failure_persistence: None,
            rng_algorithm: prop::test_runner::RngAlgorithm::ChaCha,
            rng_seed: prop::test_runner::RngSeed::Fixed(0x11_4a_19),
            ..ProptestConfig::default()
        }
    }

    /// An entry of any magnitude `±10^[−320, 308]` or an exact zero.
    fn entry() -> impl Strategy<Value = f64> {
        prop_oneof![
            1 => Just(0.0),
            1 => Just(1.0),
            4 => (-320.0..308.0f64, any::<bool>()).prop_map(|(e, neg)| {
                let v = 10f64.powf(e);
                if neg { -v } else { v }
            }),
        ]
    }

    proptest! {
        #![proptest_config(config())]

        /// Matrices mixing wildly different magnitudes never panic and never give NaN.
        #[test]
        fn decompositions_of_mixed_magnitudes(rows in 1usize..4, cols in 1usize..4, v in prop::collection::vec(entry(), 9)) {
            let m = DMatrix::from_iterator(rows, cols, v.iter().copied().cycle().take(rows * cols));
            if let Ok((svd, scale)) = svd(&m, true, true) {
                prop_assert!(svd.singular_values.iter().all(|x| x.is_finite() && *x >= 0.0));
                prop_assert!(scale.is_finite() && scale > 0.0);
            }
            let sq = DMatrix::from_iterator(rows, rows, v.iter().copied().cycle().take(rows * rows));
            if let Ok(e) = symmetric_eigenvalues(&sq) {
                prop_assert!(e.iter().all(|x| x.is_finite()));
            }
        }
    }
}
