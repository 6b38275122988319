//! The crate's error type.

/// Errors of `vsa-designs`.
///
/// Every variant carries the offending numbers so that a caller can report them.
/// Singular configurations (a vanishing control power, a singular stiffness
/// metric, an inverse problem without solution) are variants too: they are
/// outcomes of the physics, never panics or NaNs.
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
    /// A lever arm length `q1` was zero or negative (designs I and II).
    #[error("lever arm q1 must be > 0, got {value} m")]
    LeverArmNotPositive {
        /// The lever arm length received (m).
        value: f64,
    },
    /// The lever angle of design I is not defined: `sin φ = (r − q2)/q1`
    /// must lie in `[−1, 1]`.
    #[error("lever angle undefined: sin φ = (r − q2)/q1 = {sin_phi} is outside [−1, 1]")]
    LeverAngleOutOfRange {
        /// The value of `(r − q2)/q1` (dimensionless).
        sin_phi: f64,
    },
    /// A spring state is outside the domain the model assumes
    /// (`s_i > 0` for the quadratic springs of designs III and IV).
    #[error("spring {index} state s = {value} is outside the model domain (s > 0 required)")]
    SpringOutsideDomain {
        /// Index of the spring (0-based).
        index: usize,
        /// The spring state received.
        value: f64,
    },
    /// A derived quantity (spring state, energy, derivative) was not finite.
    #[error("derived quantity `{name}` is not finite ({value})")]
    NonFiniteDerived {
        /// Name of the derived quantity.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// The stiffness metric `M = ∂²H/∂s²` is not positive definite, so no
    /// M-orthonormal coordinates `S_b` exist (eq. 4.7).
    #[error("stiffness metric M is not positive definite (smallest eigenvalue {min_eigenvalue:e})")]
    SingularMetric {
        /// Smallest eigenvalue of `M`.
        min_eigenvalue: f64,
    },
    /// The output map `B = ∂λ/∂r` vanishes, so `im B` is not a line.
    #[error("output map B vanishes (|B|_M = {norm:e}): the springs do not see the output")]
    OutputDecoupled {
        /// M-norm of `B`.
        norm: f64,
    },
    /// The control power `P_C` vanishes, so `μ = P_C⊥ / P_C` (eq. 4.13) is undefined.
    #[error("control power P_C = {p_c:e} vanishes (scale {scale:e}): μ is undefined")]
    NoControlPower {
        /// The control power (W).
        p_c: f64,
        /// The magnitude scale `‖e_S‖ ‖A‖ ‖q̇‖` it was compared to (W).
        scale: f64,
    },
    /// The apparent stiffness vanishes, so the equilibrium position `r + F/K` is undefined.
    #[error("apparent stiffness K = {stiffness:e} vanishes: equilibrium position undefined")]
    ZeroStiffness {
        /// The apparent stiffness.
        stiffness: f64,
    },
    /// The inverse problem `q̇ ↦ (ṙ₀, K̇)` has a singular Jacobian at this configuration.
    #[error("inverse problem singular: smallest singular value {min_singular_value:e}")]
    InverseSingular {
        /// Smallest singular value of `∂(r₀, K)/∂q`.
        min_singular_value: f64,
    },
    /// An iterative solve reached its iteration budget without converging.
    #[error("`{what}` did not converge in {iterations} iterations (residual {residual:e})")]
    NoConvergence {
        /// What was being solved.
        what: &'static str,
        /// Iterations used.
        iterations: usize,
        /// Final residual.
        residual: f64,
    },
    /// A range or grid that is empty or inverted (`min ≥ max`, or no admissible point in it).
    #[error("range `{name}` is empty or inverted: [{min}, {max}]")]
    InvalidRange {
        /// Name of the range.
        name: &'static str,
        /// Lower end.
        min: f64,
        /// Upper end.
        max: f64,
    },
    /// A requested size (grid points, iterations) exceeds the crate's bound, so the
    /// computation would not fit in memory or time.
    #[error("`{name}` = {requested} exceeds the bound {max}")]
    TooLarge {
        /// What was too large.
        name: &'static str,
        /// The size requested (saturated at `usize::MAX`).
        requested: usize,
        /// The bound.
        max: usize,
    },
    /// A vector or matrix passed by the caller (or returned by a user design's kinematics)
    /// has the wrong size.
    #[error("dimension mismatch for `{name}`: expected {expected}, got {got}")]
    DimensionMismatch {
        /// Name of the offending quantity.
        name: &'static str,
        /// Expected dimension.
        expected: usize,
        /// Dimension received.
        got: usize,
    },
    /// An error from `phs-core`.
    #[error(transparent)]
    Phs(#[from] phs_core::Error),
}

/// Result alias of this crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Returns `Err(DimensionMismatch)` unless `got == expected`.
///
/// # Errors
/// [`Error::DimensionMismatch`].
pub(crate) fn ensure_len(name: &'static str, expected: usize, got: usize) -> Result<()> {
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

/// Returns `Err(NonFinite)` unless `value` is finite.
///
/// # Errors
/// [`Error::NonFinite`] if `value` is NaN or infinite.
pub(crate) fn ensure_finite(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::NonFinite { name, value })
    }
}

/// Returns `Err` unless `value` is finite and strictly positive.
///
/// # Errors
/// [`Error::NonFinite`] or [`Error::NonPositive`].
pub(crate) fn ensure_positive(name: &'static str, value: f64) -> Result<f64> {
    ensure_finite(name, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(Error::NonPositive { name, value })
    }
}
