//! The crate's error type.

/// Errors of `phs-core`.
///
/// Every variant carries the offending numbers so that a caller can report them.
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
    /// Two user-supplied objects have incompatible dimensions.
    #[error("dimension mismatch for `{name}`: expected {expected}, got {got}")]
    DimensionMismatch {
        /// Name of the offending quantity.
        name: &'static str,
        /// Expected dimension.
        expected: usize,
        /// Dimension received.
        got: usize,
    },
    /// A matrix that must be skew-symmetric (J = −Jᵀ) is not.
    #[error("matrix is not skew-symmetric: max |J + Jᵀ| = {max_defect:e} > {tolerance:e}")]
    NotSkewSymmetric {
        /// max_ij |J_ij + J_ji|.
        max_defect: f64,
        /// Tolerance used.
        tolerance: f64,
    },
    /// A matrix that must be symmetric is not.
    #[error("matrix is not symmetric: max |R − Rᵀ| = {max_defect:e} > {tolerance:e}")]
    NotSymmetric {
        /// max_ij |R_ij − R_ji|.
        max_defect: f64,
        /// Tolerance used.
        tolerance: f64,
    },
    /// A matrix that must be positive semi-definite has a negative eigenvalue.
    #[error("matrix is not positive semi-definite: smallest eigenvalue {min_eigenvalue:e}")]
    NotPositiveSemiDefinite {
        /// The most negative eigenvalue found.
        min_eigenvalue: f64,
    },
    /// A kernel representation `F f + E e = 0` violates `E Fᵀ + F Eᵀ = 0`.
    #[error("kernel representation is not a Dirac structure: max |E Fᵀ + F Eᵀ| = {max_defect:e}")]
    NotPowerConserving {
        /// Largest entry of `E Fᵀ + F Eᵀ`.
        max_defect: f64,
    },
    /// A kernel representation `[F E]` does not have full row rank `n`.
    #[error("kernel representation has rank {rank}, expected {expected}")]
    RankDeficient {
        /// Numerical rank found.
        rank: usize,
        /// Required rank (number of ports' total dimension).
        expected: usize,
    },
    /// A causality assignment for which the hybrid (input–output) form of a
    /// Dirac structure does not exist (the output columns are singular).
    #[error("causality assignment not admissible: output block has rank {rank} < {expected}")]
    CausalityNotAdmissible {
        /// Rank of the output block.
        rank: usize,
        /// Number of outputs.
        expected: usize,
    },
    /// A port name was not found or used twice.
    #[error("port `{name}`: {problem}")]
    Port {
        /// The port name.
        name: String,
        /// What is wrong with it.
        problem: &'static str,
    },
    /// An integrator could not reach the requested accuracy.
    #[error("step size underflow at t = {t}: h = {h:e}")]
    StepSizeUnderflow {
        /// Time at which the step size collapsed (s).
        t: f64,
        /// Last step size attempted (s).
        h: f64,
    },
    /// An iterative solve (Newton, root finding) did not converge.
    #[error("`{what}` did not converge after {iterations} iterations at t = {t}")]
    NoConvergence {
        /// The iteration that failed.
        what: &'static str,
        /// Iterations performed.
        iterations: usize,
        /// Time at which it failed (s); `0` for time-independent computations (the SVD of
        /// a Dirac structure's kernel representation).
        t: f64,
    },
    /// The integrator exceeded its step budget.
    #[error("step budget of {max_steps} steps exhausted at t = {t}")]
    TooManySteps {
        /// The budget.
        max_steps: usize,
        /// Time reached (s).
        t: f64,
    },
    /// A model evaluation produced a non-finite value at an accepted point (or after
    /// [`MAX_NONFINITE_RETRIES`](crate::ode::MAX_NONFINITE_RETRIES) step reductions).
    #[error("{what} is not finite at t = {t} (component {index})")]
    NonFiniteState {
        /// What was evaluated: `"right-hand side"`, `"Jacobian"` (index = row · n + column),
        /// `"trial stage"` (after the step-reduction retries), `"event function"`, or an
        /// energy of a ledger.
        what: &'static str,
        /// Index of the first non-finite component.
        index: usize,
        /// Time at which it happened (s).
        t: f64,
    },
    /// A method needs an option that was not set.
    #[error("`{method}` needs the option `{name}`")]
    MissingOption {
        /// The option (a field of the options struct).
        name: &'static str,
        /// The method that needs it.
        method: &'static str,
    },
    /// A solver entry point does not offer this integration method.
    #[error("{by} does not support the method {method:?}")]
    UnsupportedMethod {
        /// The method asked for.
        method: crate::ode::Method,
        /// The entry point.
        by: &'static str,
    },
    /// A linear system (a Newton iteration matrix) is singular.
    #[error("singular iteration matrix at t = {t}")]
    Singular {
        /// Time at which it happened (s).
        t: f64,
    },
    /// A value lies outside its admissible range `[min, max]`.
    #[error("`{name}` = {value:e} is outside [{min:e}, {max:e}]")]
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
    /// The optional wall-clock limit of a solver ([`crate::ode::SolverOptions::time_limit`])
    /// has passed.
    #[error("time limit of {limit_s} s exhausted at t = {t}")]
    TimeLimit {
        /// The limit (s of wall-clock time).
        limit_s: f64,
        /// Simulated time reached (s).
        t: f64,
    },
    /// A collection (a matrix, a list of points) that must have at least one element has none.
    #[error("`{name}` is empty")]
    Empty {
        /// Name of the empty collection.
        name: &'static str,
    },
}

/// Result alias with [`Error`] as the default error.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Check that `value` is finite.
///
/// # Errors
/// [`Error::NonFinite`] if it is NaN or infinite.
pub fn ensure_finite(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::NonFinite { name, value })
    }
}

/// Check that `value` is finite and strictly positive.
///
/// # Errors
/// [`Error::NonFinite`] or [`Error::NonPositive`].
pub fn ensure_positive(name: &'static str, value: f64) -> Result<f64> {
    ensure_finite(name, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(Error::NonPositive { name, value })
    }
}
