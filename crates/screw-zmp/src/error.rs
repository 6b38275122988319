//! The crate's error type.

use crate::decompose::{Condition, Theorem};

/// Errors of `screw-zmp`.
///
/// Every variant carries the offending numbers so that a caller can report them.
///
/// # Examples
/// ```
/// use nalgebra::Vector3;
/// use screw_zmp::{zmp_on_plane, Error, GroundPlane, Wrench, ZmpOptions};
/// let pull = Wrench::new(Vector3::zeros(), Vector3::new(0.0, 0.0, -20.0))?;
/// let e = zmp_on_plane(&pull, &GroundPlane::horizontal(), &ZmpOptions::default()).unwrap_err();
/// assert!(matches!(e, Error::NormalForceBelowThreshold { normal_force, .. } if normal_force == -20.0));
/// assert!(e.to_string().contains("-20"));
/// # Ok::<(), screw_zmp::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A value that must be finite was NaN or infinite.
    #[error("`{name}` must be finite, got {value}")]
    NonFinite {
        /// Name of the offending quantity.
        name: &'static str,
        /// The (first) non-finite value received.
        value: f64,
    },
    /// A value that must be non-negative was negative.
    #[error("`{name}` must be >= 0, got {value}")]
    Negative {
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
    /// A direction vector had zero length, so it defines no axis.
    #[error("`{name}` is the zero vector and defines no direction")]
    ZeroDirection {
        /// Name of the offending quantity.
        name: &'static str,
    },
    /// The wrench is zero (f = 0 and m = 0): it lies on no screw.
    #[error("the wrench is zero and lies on no screw")]
    ZeroWrench,
    /// The wrench is a pure moment (f = 0, infinite pitch) where a finite
    /// pitch (a force) is required.
    #[error("the wrench is a pure moment (|m| = {moment_norm} N·m, f = 0): infinite pitch")]
    PureMoment {
        /// |m| (N·m).
        moment_norm: f64,
    },
    /// A derived quantity was not finite although all inputs were finite: their combination
    /// overflowed (the same meaning as in every crate of the workspace).
    #[error("derived quantity `{name}` is not finite ({value})")]
    NonFiniteDerived {
        /// Name of the derived quantity.
        name: &'static str,
        /// Its value (NaN where the check covers several components).
        value: f64,
    },
    /// The wrench axis is parallel to the ground plane (Remark 6.5.1): the axis meets the plane
    /// nowhere, there is no normal force and the ZMP does not exist.
    #[error(
        "wrench axis parallel to the ground plane: normal force {normal_force} N (|f| = {force_norm} N)"
    )]
    AxisParallelToPlane {
        /// n·f (N).
        normal_force: f64,
        /// |f| (N).
        force_norm: f64,
    },
    /// The normal force n·f is below the caller's threshold (this includes a pulling,
    /// negative, normal force when the threshold is >= 0).
    #[error("normal force {normal_force} N is below the threshold {threshold} N")]
    NormalForceBelowThreshold {
        /// n·f (N).
        normal_force: f64,
        /// The caller's threshold (N).
        threshold: f64,
    },
    /// A decomposition theorem of report section 6.4 does not apply: `condition` fails.
    #[error("{theorem:?} does not apply: {condition}")]
    Decomposition {
        /// Which theorem/rule was invoked.
        theorem: Theorem,
        /// Which of its conditions fails, with the measured defect.
        condition: Condition,
    },
    /// A list of points (support polygon) or contacts was empty.
    #[error("`{name}` is empty: at least one point is needed")]
    Empty {
        /// Name of the empty list.
        name: &'static str,
    },
    /// A size above a cap (the work grows with it).
    #[error("`{name}` = {requested} is above the cap {max}")]
    TooLarge {
        /// What is counted.
        name: &'static str,
        /// The size given.
        requested: usize,
        /// The largest admissible size.
        max: usize,
    },
}

/// `Result` with the crate's [`Error`].
///
/// # Examples
/// ```
/// fn unit_z() -> screw_zmp::Result<screw_zmp::UnitAxis> {
///     screw_zmp::UnitAxis::new(nalgebra::Vector3::new(0.0, 0.0, 2.0))
/// }
/// assert_eq!(unit_z().unwrap(), screw_zmp::UnitAxis::z());
/// ```
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Checks that every component of `v` is finite.
pub(crate) fn check_vec(name: &'static str, v: &nalgebra::Vector3<f64>) -> Result<()> {
    for &x in v.iter() {
        check_f64(name, x)?;
    }
    Ok(())
}

/// Checks that `x` is finite.
pub(crate) fn check_f64(name: &'static str, x: f64) -> Result<()> {
    if x.is_finite() {
        Ok(())
    } else {
        Err(Error::NonFinite { name, value: x })
    }
}

/// Checks that an overflow-prone result is finite.
pub(crate) fn check_overflow_vec(name: &'static str, v: &nalgebra::Vector3<f64>) -> Result<()> {
    match v.iter().find(|x| !x.is_finite()) {
        None => Ok(()),
        Some(&value) => Err(Error::NonFiniteDerived { name, value }),
    }
}

/// Checks that an overflow-prone scalar result is finite.
pub(crate) fn check_overflow(name: &'static str, x: f64) -> Result<()> {
    if x.is_finite() {
        Ok(())
    } else {
        Err(Error::NonFiniteDerived { name, value: x })
    }
}
