//! The crate's error type.

use thiserror::Error;

/// Errors of `gait-limit-cycle`: invalid parameters and numerical failures.
///
/// A walker that falls is *not* an error: it is a [`crate::StrideOutcome::Failed`].
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum Error {
    /// A parameter that must be strictly positive is not (a NaN or ±∞ is [`Error::NonFinite`]).
    #[error("parameter `{name}` must be > 0, got {value}")]
    NonPositive {
        /// Parameter name.
        name: &'static str,
        /// Offending value.
        value: f64,
    },
    /// A parameter that must be finite is NaN or infinite.
    #[error("parameter `{name}` must be finite, got {value}")]
    NonFinite {
        /// Parameter name.
        name: &'static str,
        /// Offending value.
        value: f64,
    },
    /// A parameter lies outside its admissible closed interval `[min, max]` (a condition with
    /// an open bound, such as a slope in (−π/2, π/2), reports the nearest representable
    /// number inside it, `f64::next_up` / `next_down` of the bound).
    #[error("`{name}` = {value} is outside [{min}, {max}]")]
    OutOfRange {
        /// Parameter name.
        name: &'static str,
        /// Offending value.
        value: f64,
        /// Smallest admissible value.
        min: f64,
        /// Largest admissible value.
        max: f64,
    },
    /// A parameter that must be ≥ 0 is negative (a NaN or ±∞ is [`Error::NonFinite`]).
    #[error("parameter `{name}` must be ≥ 0, got {value}")]
    Negative {
        /// Parameter name.
        name: &'static str,
        /// Offending value.
        value: f64,
    },
    /// An integrator error of `phs-core` (step-size underflow, step budget, non-finite state,
    /// invalid tolerances).
    #[error("integrator: {0}")]
    Phs(#[from] phs_core::Error),
    /// A Newton iteration (fixed point, periodic orbit, continuation corrector) did not converge.
    #[error("{what}: no convergence after {iterations} iterations (residual {residual:e})")]
    NoConvergence {
        /// Which iteration.
        what: &'static str,
        /// Iterations performed.
        iterations: usize,
        /// Last residual norm.
        residual: f64,
    },
    /// A linear system in a Newton step was singular.
    #[error("singular linear system in {context}")]
    Singular {
        /// Where it happened.
        context: &'static str,
    },
    /// The trajectory ended in a failure (fall, scuff, timeout) where a periodic orbit was needed.
    #[error("trajectory failed ({mode:?}) at t = {t}")]
    TrajectoryFailed {
        /// Failure mode.
        mode: crate::FailureMode,
        /// Time of failure (s or the model's time unit).
        t: f64,
    },
    /// The flow is tangent to a guard at the event (∇g·f = 0): the saltation matrix does not exist.
    #[error("guard {index} is grazed (∇g·f = {rate:e})")]
    Grazing {
        /// Guard index.
        index: usize,
        /// ∇g·f at the event.
        rate: f64,
    },
    /// An empty or inverted range/grid was given.
    #[error("invalid range for `{name}`: [{min}, {max}] with {count} points")]
    InvalidRange {
        /// Name of the range.
        name: &'static str,
        /// Lower end.
        min: f64,
        /// Upper end.
        max: f64,
        /// Number of points.
        count: usize,
    },
    /// A state-space system offered as passive fails the KYP conditions
    /// (`P = Pᵀ ≻ 0`, `AᵀP + PA ⪯ 0`, `PB = Cᵀ`).
    #[error("system is not passive with the given storage: {condition} violated by {defect:e}")]
    NotPassive {
        /// Which KYP condition.
        condition: &'static str,
        /// Size of the violation.
        defect: f64,
    },
    /// A count (period, samples, grid points, continuation points) outside its admissible
    /// range, e.g. a period of 0 or more trajectory samples than the documented budget.
    #[error("`{name}` = {count} outside [{min}, {max}]")]
    InvalidCount {
        /// What is counted.
        name: &'static str,
        /// The count requested (saturated at `usize::MAX`).
        count: usize,
        /// Smallest admissible count.
        min: usize,
        /// Largest admissible count.
        max: usize,
    },
    /// A collection (a list of orbit points, of heights) that must have at least one element
    /// has none.
    #[error("`{name}` is empty")]
    Empty {
        /// Name of the empty collection.
        name: &'static str,
    },
    /// A matrix or vector argument has the wrong dimension: a state, seed, guess, centre or
    /// direction whose length is not the model's dimension, a non-square Jacobian, a label or
    /// scale list of the wrong length.
    #[error("dimension mismatch for `{name}`: expected {expected}, got {got}")]
    DimensionMismatch {
        /// What was measured.
        name: &'static str,
        /// The dimension required.
        expected: usize,
        /// The dimension given.
        got: usize,
    },
    /// No imaginary-axis crossing of the linearised loop was found for `0 < k ≤ k_max`.
    #[error("no pole of G_k reaches the imaginary axis for 0 < k <= {k_max}")]
    NoCrossing {
        /// Largest gain searched.
        k_max: f64,
    },
}

/// Result alias of this crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Checks `value` finite ([`Error::NonFinite`]) and `> 0` ([`Error::NonPositive`]).
pub(crate) fn ensure_positive(name: &'static str, value: f64) -> Result<f64> {
    if !value.is_finite() {
        Err(Error::NonFinite { name, value })
    } else if value > 0.0 {
        Ok(value)
    } else {
        Err(Error::NonPositive { name, value })
    }
}

/// Checks that a slice the caller passed has the length the model needs: a mismatch is an
/// [`Error::DimensionMismatch`] (`expected` the model's, `got` the caller's length).
pub(crate) fn ensure_len(name: &'static str, got: usize, expected: usize) -> Result<()> {
    if got == expected {
        Ok(())
    } else {
        Err(Error::DimensionMismatch {
            name,
            expected,
            got,
        })
    }
}

/// Checks that `value` is finite.
pub(crate) fn ensure_finite(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::NonFinite { name, value })
    }
}

/// Checks `min < value < max` (and finiteness); the error reports the closed interval
/// `[next_up(min), next_down(max)]` of the admissible values.
pub(crate) fn ensure_in_open(name: &'static str, value: f64, min: f64, max: f64) -> Result<f64> {
    ensure_finite(name, value)?;
    if value > min && value < max {
        Ok(value)
    } else {
        Err(Error::OutOfRange {
            name,
            value,
            min: min.next_up(),
            max: max.next_down(),
        })
    }
}
