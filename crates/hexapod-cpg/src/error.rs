//! The crate's error type.

/// Errors of `hexapod-cpg`.
///
/// Every variant carries the offending numbers. A hexapod that falls or flips is not an
/// error but a typed outcome of a simulation run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A value that must be finite was NaN or infinite.
    #[error("`{name}` must be finite, got {value}")]
    NonFinite {
        /// Name of the offending quantity.
        name: &'static str,
        /// The value received.
        value: f64,
    },
    /// A value that must be strictly positive was not.
    #[error("`{name}` must be > 0, got {value}")]
    NonPositive {
        /// Name of the offending quantity.
        name: &'static str,
        /// The value received.
        value: f64,
    },
    /// A value lies outside its admissible range `[min, max]`.
    #[error("`{name}` = {value} is outside [{min}, {max}]")]
    OutOfRange {
        /// Name of the offending quantity.
        name: &'static str,
        /// The value received.
        value: f64,
        /// Smallest admissible value.
        min: f64,
        /// Largest admissible value.
        max: f64,
    },
    /// A sequence that must be strictly increasing is not.
    #[error("`{name}` must be strictly increasing, violated at index {index}")]
    NotIncreasing {
        /// Name of the offending sequence.
        name: &'static str,
        /// First index `i` with `v[i] <= v[i-1]`.
        index: usize,
    },
    /// A multibody tree is malformed (a parent index that does not precede its child, a body
    /// without mass on a joint's subtree).
    #[error("multibody model: {problem} (body {body})")]
    Model {
        /// Index of the offending body.
        body: usize,
        /// What is wrong.
        problem: &'static str,
    },
    /// A slice, vector or matrix passed by the caller has the wrong size.
    #[error("dimension mismatch for `{name}`: expected {expected}, got {got}")]
    DimensionMismatch {
        /// Name of the argument.
        name: &'static str,
        /// The length the model requires.
        expected: usize,
        /// The length received.
        got: usize,
    },
    /// An index (of a body or joint) is out of range.
    #[error("`{name}` = {index} is out of range (valid: {min}..={max})")]
    Index {
        /// Name of the index.
        name: &'static str,
        /// The index received.
        index: usize,
        /// Smallest valid index.
        min: usize,
        /// Largest valid index.
        max: usize,
    },
    /// An iterative computation did not converge within its bound.
    #[error("{what} did not converge in {iterations} iterations")]
    NoConvergence {
        /// What was computed.
        what: &'static str,
        /// The iteration bound.
        iterations: usize,
    },
    /// An error of phs-core (its integrators, its checks), wrapped.
    #[error("integrator: {0}")]
    Phs(#[from] phs_core::Error),
}

/// Result alias with [`Error`] as the default error.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Check that `value` is finite.
///
/// # Errors
/// [`Error::NonFinite`].
pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::NonFinite { name, value })
    }
}

/// Check that `value` is finite and `> 0`.
///
/// # Errors
/// [`Error::NonFinite`], [`Error::NonPositive`].
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64> {
    finite(name, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(Error::NonPositive { name, value })
    }
}

/// Check that `value` is finite and `≥ 0`.
///
/// # Errors
/// [`Error::NonFinite`], [`Error::OutOfRange`].
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<f64> {
    in_range(name, value, 0.0, f64::INFINITY)
}

/// Check that `value` is finite and within `[min, max]`.
///
/// # Errors
/// [`Error::NonFinite`], [`Error::OutOfRange`].
pub(crate) fn in_range(name: &'static str, value: f64, min: f64, max: f64) -> Result<f64> {
    finite(name, value)?;
    if (min..=max).contains(&value) {
        Ok(value)
    } else {
        Err(Error::OutOfRange {
            name,
            value,
            min,
            max,
        })
    }
}
