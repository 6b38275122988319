//! Bounded, overflow-safe matrix decompositions: the one helper every crate of the workspace
//! uses for SVDs and eigen-decompositions.
//!
//! nalgebra's `svd()`, `symmetric_eigen()` and `Schur::new` iterate without bound, panic on
//! empty matrices, and can produce NaN (then panic "Singular value was NaN") for entries near
//! `f64::MAX` or for entries many orders of magnitude below the largest. The functions here
//!
//! - bound the QR sweeps by [`MAX_SWEEPS`] and return [`Error::NoConvergence`] instead of
//!   looping or panicking;
//! - reject empty ([`Error::Empty`]) and non-finite ([`Error::NonFinite`]) input;
//! - condition the matrix first ([`Scaling`]): divide by its largest entry and flush entries
//!   below [`FLUSH_RELATIVE`] times it to zero. Such entries are 64 orders of magnitude below
//!   round-off, so no rank decision changes, but their products inside the sweeps underflow and
//!   turn Givens rotations into NaN.
//!
//! A decomposition comes with the factor the matrix was divided by ([`Scaled`]), and gives the
//! singular values and eigenvalues of the matrix as given. With [`Scaling::WhenExtreme`] an ordinary matrix is decomposed unchanged, so its
//! results are bitwise those of nalgebra's bounded calls (`try_svd`, `SymmetricEigen::try_new`
//! with `f64::EPSILON` and [`MAX_SWEEPS`]).
//!
//! # Examples
//! ```
//! use phs_core::linalg::{self, Scaling};
//! use phs_core::nalgebra::DMatrix;
//! let m = DMatrix::from_row_slice(2, 2, &[2.0, 1.0, 1.0, 2.0]);
//! let e = linalg::symmetric_eigenvalues(&m, Scaling::WhenExtreme)?;
//! let (lo, hi) = (e.min(), e.max());
//! approx::assert_relative_eq!(lo, 1.0, epsilon = 1e-14);
//! approx::assert_relative_eq!(hi, 3.0, epsilon = 1e-14);
//! // entries near f64::MAX: no overflow, no panic
//! let big = DMatrix::from_row_slice(2, 2, &[1e308, 0.0, 0.0, 1e-300]);
//! let s = linalg::svd(&big, false, false, Scaling::WhenExtreme)?;
//! approx::assert_relative_eq!(s.singular_values().max(), 1e308, max_relative = 1e-15);
//! assert_eq!(s.scale, 1e308);
//! # Ok::<(), phs_core::Error>(())
//! ```

use nalgebra::{Complex, DMatrix, DVector, Dyn, SVD, Schur, SymmetricEigen};

use crate::error::{Error, Result};

/// Upper bound on the QR sweeps of one decomposition: a guard against a non-terminating
/// iteration. The matrices of this workspace are at most a few dozen rows; after
/// conditioning, convergence takes a few sweeps per value.
pub const MAX_SWEEPS: usize = 10_000;

/// Entries below `FLUSH_RELATIVE · max|m_ij|` are set to zero before decomposing.
///
/// 1e-80, not smaller: an entry of relative size 1e-145 survived a threshold of 1e-150, its
/// products inside the Golub–Kahan sweeps fell to subnormals and nalgebra's SVD panicked
/// ("Singular value was NaN"). Squares of entries ≥ 1e-80 stay normal (≥ 1e-160).
pub const FLUSH_RELATIVE: f64 = 1e-80;

/// [`Scaling::WhenExtreme`] divides by the largest entry when it lies beyond `2^±500`
/// (≈ 3.3e±150), where squares inside the sweeps would overflow or underflow.
pub const RESCALE_EXPONENT: i32 = 500;

/// How a matrix is conditioned before it is decomposed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Scaling {
    /// Divide by `s = max|m_ij|` only when `s` lies beyond `2^±RESCALE_EXPONENT`, and flush
    /// tiny entries only when there are any: an ordinary matrix is decomposed unchanged
    /// (bitwise nalgebra's bounded `try_*` results).
    WhenExtreme,
    /// Always divide by `s = max(1, max|m_ij|)` and flush entries below `FLUSH_RELATIVE`
    /// (relative to 1 after the division): every decomposed matrix has entries of at most 1 in
    /// modulus, so that tolerances relative to `max(1, ·)` scale exactly with the matrix.
    /// Entries below `FLUSH_RELATIVE` in absolute value are therefore zero: a matrix of such
    /// entries only has zero singular values (they are far below any rank tolerance).
    UnitMax,
}

/// `(m / s, s)`, conditioned by `scaling` (see [`Scaling`]); `s = 1` when no division is made.
/// `m` must be finite.
pub(crate) fn condition(m: &DMatrix<f64>, scaling: Scaling) -> (DMatrix<f64>, f64) {
    let amax = m.amax();
    match scaling {
        Scaling::WhenExtreme => {
            let big = 2f64.powi(RESCALE_EXPONENT);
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
            (
                m.map(|v| if v.abs() < flush { 0.0 } else { v / scale }),
                scale,
            )
        }
        Scaling::UnitMax => {
            let scale = amax.max(1.0);
            (
                m.map(|v| {
                    let v = v / scale;
                    if v.abs() < FLUSH_RELATIVE { 0.0 } else { v }
                }),
                scale,
            )
        }
    }
}

/// A decomposition of `m / scale` (see [`Scaling`]): singular values and eigenvalues of `m`
/// are `scale` times those of `value`; singular vectors and eigenvectors are those of `m`.
///
/// The scale is kept apart so that a caller can solve with the conditioned matrix (`m x = b`
/// ⇔ `(m / scale) x = b / scale`) and compare values with tolerances without forming products
/// that overflow: singular values of a matrix with entries near `f64::MAX` may exceed it.
#[derive(Clone, Debug)]
pub struct Scaled<T> {
    /// The decomposition of `m / scale`.
    pub value: T,
    /// The factor `m` was divided by (1 when it was decomposed unchanged).
    pub scale: f64,
}

impl Scaled<SVD<f64, Dyn, Dyn>> {
    /// Singular values of `m` (`scale ·` those of the conditioned matrix); an entry may round
    /// to `+∞` only if the singular value exceeds `f64::MAX`.
    pub fn singular_values(&self) -> DVector<f64> {
        scaled_back(&self.value.singular_values, self.scale)
    }
}

impl Scaled<SymmetricEigen<f64, Dyn>> {
    /// Eigenvalues of the symmetric part of `m` (`scale ·` those of the conditioned matrix).
    pub fn eigenvalues(&self) -> DVector<f64> {
        scaled_back(&self.value.eigenvalues, self.scale)
    }
}

fn scaled_back(v: &DVector<f64>, scale: f64) -> DVector<f64> {
    if scale == 1.0 { v.clone() } else { v * scale }
}

/// The SVD (with `U` if `want_u`, `Vᵀ` if `want_v`) of `m / scale`, conditioned by `scaling`.
///
/// # Errors
/// [`Error::Empty`] for a matrix without entries; [`Error::NonFinite`] for a non-finite entry;
/// [`Error::NoConvergence`] if the bounded iteration does not converge or returns
/// non-finite values.
pub fn svd(
    m: &DMatrix<f64>,
    want_u: bool,
    want_v: bool,
    scaling: Scaling,
) -> Result<Scaled<SVD<f64, Dyn, Dyn>>> {
    check_input(m)?;
    let (conditioned, scale) = condition(m, scaling);
    let value = conditioned
        .try_svd(want_u, want_v, f64::EPSILON, MAX_SWEEPS)
        .filter(|s| s.singular_values.iter().all(|v| v.is_finite()))
        .ok_or(Error::NoConvergence {
            what: "singular value decomposition",
            iterations: MAX_SWEEPS,
            t: f64::NAN,
        })?;
    Ok(Scaled { value, scale })
}

/// The eigen-decomposition of the symmetric part `(m + mᵀ)/2` of a square `m` (halved before
/// adding, so that entries near `f64::MAX` do not overflow), divided by `scale`.
///
/// # Errors
/// As [`svd`]; [`Error::DimensionMismatch`] if `m` is not square.
pub fn symmetric_eigen(
    m: &DMatrix<f64>,
    scaling: Scaling,
) -> Result<Scaled<SymmetricEigen<f64, Dyn>>> {
    check_square(m)?;
    let sym = m * 0.5 + m.transpose() * 0.5;
    let (conditioned, scale) = condition(&sym, scaling);
    let value = SymmetricEigen::try_new(conditioned, f64::EPSILON, MAX_SWEEPS)
        .filter(|e| e.eigenvalues.iter().all(|v| v.is_finite()))
        .ok_or(Error::NoConvergence {
            what: "symmetric eigenvalue decomposition",
            iterations: MAX_SWEEPS,
            t: f64::NAN,
        })?;
    Ok(Scaled { value, scale })
}

/// Eigenvalues of the symmetric part of a square `m` (scaled back), as [`symmetric_eigen`].
///
/// # Errors
/// As [`symmetric_eigen`].
pub fn symmetric_eigenvalues(m: &DMatrix<f64>, scaling: Scaling) -> Result<DVector<f64>> {
    symmetric_eigen(m, scaling).map(|e| e.eigenvalues())
}

/// Eigenvalues of a square, possibly nonsymmetric `m` (unsorted, complex-conjugate pairs
/// adjacent) by a bounded real Schur decomposition of the conditioned matrix, scaled back.
///
/// # Errors
/// As [`symmetric_eigen`]; [`Error::NoConvergence`] also when an eigenvalue is not finite.
pub fn eigenvalues(m: &DMatrix<f64>, scaling: Scaling) -> Result<Vec<Complex<f64>>> {
    check_square(m)?;
    let no_convergence = Error::NoConvergence {
        what: "eigenvalues (Schur decomposition)",
        iterations: MAX_SWEEPS,
        t: f64::NAN,
    };
    let (conditioned, scale) = condition(m, scaling);
    let schur =
        Schur::try_new(conditioned, f64::EPSILON, MAX_SWEEPS).ok_or(no_convergence.clone())?;
    let e: Vec<Complex<f64>> = schur
        .complex_eigenvalues()
        .iter()
        .map(|z| if scale == 1.0 { *z } else { z * scale })
        .collect();
    if e.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())) {
        return Err(no_convergence);
    }
    Ok(e)
}

/// [`check_input`], and [`Error::DimensionMismatch`] unless `m` is square.
fn check_square(m: &DMatrix<f64>) -> Result<()> {
    check_input(m)?;
    crate::ode::check_len("matrix columns (square)", m.ncols(), m.nrows())
}

fn check_input(m: &DMatrix<f64>) -> Result<()> {
    if m.is_empty() {
        return Err(Error::Empty { name: "matrix" });
    }
    if let Some(&value) = m.iter().find(|v| !v.is_finite()) {
        return Err(Error::NonFinite {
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
        #![proptest_config(ProptestConfig {
            cases: 2000,
            failure_persistence: None,
            rng_algorithm: prop::test_runner::RngAlgorithm::ChaCha,
            rng_seed: prop::test_runner::RngSeed::Fixed(0x11_4a_19),
            ..ProptestConfig::default()
        })]

        /// Matrices mixing wildly different magnitudes never panic and never give NaN, with
        /// either scaling.
        #[test]
        fn decompositions_of_mixed_magnitudes(rows in 1usize..4, cols in 1usize..4, v in prop::collection::vec(entry(), 9), unit in any::<bool>()) {
            let scaling = if unit { Scaling::UnitMax } else { Scaling::WhenExtreme };
            let m = DMatrix::from_iterator(rows, cols, v.iter().copied().cycle().take(rows * cols));
            if let Ok(s) = svd(&m, true, true, scaling) {
                prop_assert!(s.value.singular_values.iter().all(|x| x.is_finite() && *x >= 0.0));
                prop_assert!(s.scale.is_finite() && s.scale > 0.0);
            }
            let sq = DMatrix::from_iterator(rows, rows, v.iter().copied().cycle().take(rows * rows));
            if let Ok(e) = symmetric_eigenvalues(&sq, scaling) {
                prop_assert!(e.iter().all(|x| x.is_finite()));
            }
        }

        /// Ordinary matrices: the singular values and eigenvalues are those of nalgebra's bounded
        /// decompositions, bitwise for `WhenExtreme` and to round-off for `UnitMax`.
        #[test]
        fn ordinary_matrices_match_nalgebra(v in prop::collection::vec(-100.0..100.0f64, 9)) {
            let m = DMatrix::from_row_slice(3, 3, &v);
            let plain = m.clone().try_svd(false, false, f64::EPSILON, MAX_SWEEPS).expect("converges").singular_values;
            let ours = svd(&m, false, false, Scaling::WhenExtreme).expect("converges");
            prop_assert_eq!(ours.scale, 1.0);
            prop_assert_eq!(&ours.singular_values(), &plain);
            let unit = svd(&m, false, false, Scaling::UnitMax).expect("converges");
            // a division by max|m| and a product with it: a few ulps of the largest value
            let tol = 1e-13 * plain.max().max(1.0);
            for (a, b) in unit.singular_values().iter().zip(plain.iter()) {
                prop_assert!((a - b).abs() <= tol, "{a} vs {b}");
            }
            let sym = &m * 0.5 + m.transpose() * 0.5;
            let plain_e = SymmetricEigen::try_new(sym, f64::EPSILON, MAX_SWEEPS).expect("converges").eigenvalues;
            let plain_c: Vec<Complex<f64>> = Schur::try_new(m.clone(), f64::EPSILON, MAX_SWEEPS).expect("converges").complex_eigenvalues().iter().copied().collect();
            prop_assert_eq!(eigenvalues(&m, Scaling::WhenExtreme).expect("converges"), plain_c);
            prop_assert_eq!(symmetric_eigenvalues(&m, Scaling::WhenExtreme).expect("converges"), plain_e);
        }
    }

    /// Singular values are scaled back: the SVD of `c·I` has singular value `c` at any scale
    /// (for `UnitMax`, at any `c` above the flush threshold).
    #[test]
    fn singular_values_are_those_of_the_given_matrix() {
        for c in [1e-300, 1e-79, 1e-3, 1.0, 7.5, 1e200, 1e308] {
            for scaling in [Scaling::WhenExtreme, Scaling::UnitMax] {
                if scaling == Scaling::UnitMax && c < FLUSH_RELATIVE {
                    continue;
                }
                let s = svd(&(DMatrix::identity(2, 2) * c), false, false, scaling).unwrap();
                // one division and one product by the same power-free scale: within 2 ulps
                for x in s.singular_values().iter() {
                    assert!((x / c - 1.0).abs() <= 4.0 * f64::EPSILON, "{x} vs {c}");
                }
            }
        }
        let tiny = svd(
            &(DMatrix::identity(2, 2) * 1e-81),
            false,
            false,
            Scaling::UnitMax,
        );
        assert_eq!(tiny.unwrap().singular_values().max(), 0.0);
    }

    #[test]
    fn empty_non_finite_and_non_square_input_are_typed_errors() {
        let e = DMatrix::<f64>::zeros(0, 3);
        assert!(matches!(
            svd(&e, false, false, Scaling::WhenExtreme),
            Err(Error::Empty { name: "matrix" })
        ));
        let nan = DMatrix::from_row_slice(1, 2, &[1.0, f64::NAN]);
        assert!(matches!(
            svd(&nan, false, false, Scaling::UnitMax),
            Err(Error::NonFinite { .. })
        ));
        assert!(matches!(
            symmetric_eigen(&DMatrix::zeros(2, 3), Scaling::WhenExtreme),
            Err(Error::DimensionMismatch { .. })
        ));
    }
}
