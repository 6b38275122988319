//! The crate's error type.

/// Errors of `vsa-control`.
///
/// Singular configurations (a configuration outside the domain `M` where `V ≠ 0`, a design
/// without the kernel the energy-efficient law needs, a joint that leaves the design's domain
/// during a simulation) are variants: outcomes of the physics, never panics or NaNs.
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
    /// A value that must be non-negative was negative.
    #[error("`{name}` must be ≥ 0, got {value}")]
    Negative {
        /// Name of the offending quantity.
        name: &'static str,
        /// The value received.
        value: f64,
    },
    /// The configuration is outside the domain `M = {(q, r) | V(q, r) ≠ 0}` of Lemma 5.1.3:
    /// the internal degrees of freedom cannot change the output force, `V⁺` is undefined.
    #[error("(q, r) outside M: |V| = {norm_v:e} ≤ {threshold:e} (V⁺ undefined)")]
    OutsideDomain {
        /// Euclidean norm of `V = ∂F/∂q`.
        norm_v: f64,
        /// The threshold it was compared with.
        threshold: f64,
    },
    /// The design does not satisfy `dim ker Λ_{q*} = k, 1 ≤ k < n` (Lemma 5.1.4).
    #[error(
        "energy-efficient control needs 1 ≤ dim ker A < n; got dim ker A = {kernel_dim}, n = {dof}"
    )]
    NoKernel {
        /// Dimension of `ker A` found at this configuration.
        kernel_dim: usize,
        /// Number `n` of internal degrees of freedom.
        dof: usize,
    },
    /// The stiffness does not depend on `q` here (`∂K/∂q = 0`), so `g_K` cannot be realised.
    #[error("stiffness independent of q: |∂K/∂q| = {norm:e}")]
    StiffnessUncontrollable {
        /// Norm of `∂K/∂q`.
        norm: f64,
    },
    /// An internal degree of freedom left the actuator's stroke `lo ≤ q_i ≤ hi`.
    #[error("q[{index}] = {value} outside the stroke [{lo}, {hi}]")]
    StrokeExceeded {
        /// Index of the degree of freedom.
        index: usize,
        /// Its value.
        value: f64,
        /// Lower end of the stroke.
        lo: f64,
        /// Upper end of the stroke.
        hi: f64,
    },
    /// A closed-loop simulation left the domain of the design or of the controller.
    #[error("closed loop left the domain at t = {t} s: {source}")]
    LeftDomain {
        /// Time (s) at which the right-hand side first failed (or of the failing sample).
        t: f64,
        /// What failed there.
        source: Box<Error>,
    },
    /// A Newton iteration reached its iteration budget without converging.
    #[error("`{what}` did not converge at t = {t} s (residual {residual:e})")]
    NoConvergence {
        /// What was being solved.
        what: &'static str,
        /// Time (s).
        t: f64,
        /// Final residual norm.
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
    /// A value outside its admissible closed interval `[min, max]` (e.g. an efficiency above 1).
    #[error("`{name}` = {value} outside [{min}, {max}]")]
    OutOfRange {
        /// Name of the value.
        name: &'static str,
        /// The value.
        value: f64,
        /// Lower end (inclusive).
        min: f64,
        /// Upper end (inclusive).
        max: f64,
    },
    /// A vector passed by the caller has the wrong length.
    #[error("dimension mismatch for `{name}`: expected {expected}, got {got}")]
    DimensionMismatch {
        /// Name of the offending quantity.
        name: &'static str,
        /// Expected length.
        expected: usize,
        /// Actual length.
        got: usize,
    },
    /// A derived quantity (a control rate, a motor state, an energy) was not finite: the
    /// inputs are finite but their combination overflows.
    #[error("derived quantity `{name}` is not finite ({value})")]
    NonFiniteDerived {
        /// Name of the derived quantity.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// A requested number of samples or grid points exceeds the crate's bound (it would not fit
    /// in memory or time).
    #[error("`{name}` = {requested} exceeds the bound {max}")]
    TooLarge {
        /// What was too large.
        name: &'static str,
        /// The number requested (saturated at `usize::MAX`).
        requested: usize,
        /// The bound.
        max: usize,
    },
    /// An error of the VSA model (its domain, non-finite derived values).
    #[error(transparent)]
    Design(#[from] vsa_designs::Error),
    /// An error of the integrator.
    #[error(transparent)]
    Phs(#[from] phs_core::Error),
}

/// Result alias of this crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;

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

/// `Err(NonFiniteDerived)` unless every entry of `values` is finite.
pub(crate) fn ensure_finite_derived(name: &'static str, values: &[f64]) -> Result<()> {
    match values.iter().find(|v| !v.is_finite()) {
        Some(&value) => Err(Error::NonFiniteDerived { name, value }),
        None => Ok(()),
    }
}

/// Returns `Err` unless `value` is finite and `≥ 0`.
///
/// # Errors
/// [`Error::NonFinite`] or [`Error::Negative`].
pub(crate) fn ensure_non_negative(name: &'static str, value: f64) -> Result<f64> {
    ensure_finite(name, value)?;
    if value >= 0.0 {
        Ok(value)
    } else {
        Err(Error::Negative { name, value })
    }
}
