//! Decomposition of a wrench (report §6.4) as executable theorems.
//!
//! Each rule (DEC1, DEC2, DEC3, Theorems 1–3) is a function that checks the rule's conditions
//! and returns the (pseudo-)intensities of the components, or
//! [`Error::Decomposition`] naming the theorem and the first condition that fails, with the
//! measured defect. The general least-squares [`decompose_onto`] decomposes along *any* two
//! screws and reports the residual: it is how the tests show that the converses of Theorems 1
//! and 2 fail, as the report says, and that DEC1–DEC3 and Theorem 3 are "if and only if".
//!
//! Geometric conditions are tested with [`GEOMETRIC_TOLERANCE`]: sines/cosines directly,
//! distances and pitches relative to the length scale `L = 1 m + max |r|` of the points involved.

use nalgebra::{Point3, SMatrix, Vector3, Vector6};

use crate::error::{Error, Result};
use crate::screw::{Line, Pitch, Screw, WrenchOnScrew};
use crate::spatial::{UnitAxis, Wrench};

/// Relative tolerance of the geometric conditions of §6.4 (sines, cosines, and distances or
/// pitches relative to the length scale): far above the ~1e-15 rounding of well-scaled inputs,
/// far below any physically meaningful misalignment.
pub const GEOMETRIC_TOLERANCE: f64 = 1e-9;

/// The decomposition rule of report §6.4 that was invoked.
///
/// # Examples
/// ```
/// use screw_zmp::{dec2_moment_into_moments, Error, Theorem, UnitAxis, Wrench};
/// let m = Wrench::pure_moment(UnitAxis::z(), 1.0)?;
/// let e = dec2_moment_into_moments(&m, UnitAxis::x(), UnitAxis::y()).unwrap_err();
/// assert!(matches!(e, Error::Decomposition { theorem: Theorem::Dec2, .. }));
/// # Ok::<(), screw_zmp::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Theorem {
    /// DEC1: a pure force into two pure forces.
    Dec1,
    /// DEC2: a pure moment into two pure moments.
    Dec2,
    /// DEC3: a pure force into a translated (parallel) force plus a moment.
    Dec3,
    /// Theorem 1: a wrench into a pure force on its axis plus a parallel pure moment.
    Theorem1,
    /// Theorem 2: a wrench into two wrenches of the same pitch on DEC1 axes.
    Theorem2,
    /// Theorem 3: a wrench into a pure force on a parallel axis plus a pure moment, (6.10).
    Theorem3,
}

/// The condition of a decomposition rule that failed, with its measured defect.
///
/// # Examples
/// ```
/// use nalgebra::{Point3, Vector3};
/// use screw_zmp::{dec1_force_into_forces, Condition, Error, Line, UnitAxis, Wrench};
/// // a vertical force cannot be split onto two horizontal lines through its axis point
/// let f = Wrench::pure_force(&Line::new(Point3::origin(), UnitAxis::z())?, 10.0)?;
/// let e = dec1_force_into_forces(&f, &Line::new(Point3::origin(), UnitAxis::x())?, &Line::new(Point3::origin(), UnitAxis::y())?);
/// match e {
///     Err(Error::Decomposition { condition: Condition::DirectionNotInPlane { cosine }, .. }) => {
///         approx::assert_relative_eq!(cosine, 1.0, epsilon = 1e-15)
///     }
///     other => panic!("{other:?}"),
/// }
/// # Ok::<(), screw_zmp::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum Condition {
    /// The wrench must be a pure force (λ = 0).
    NotPureForce {
        /// Its pitch.
        pitch: Pitch,
    },
    /// The wrench must be a pure moment (f = 0).
    NotPureMoment {
        /// |f| (N).
        force_norm: f64,
    },
    /// The wrench is a pure moment and has no force axis.
    NoForceAxis,
    /// The wrench is zero.
    ZeroWrench,
    /// The two component axes coincide: the split is not determined.
    CoincidentComponentAxes,
    /// The component axes are neither intersecting nor parallel.
    ComponentAxesSkew {
        /// Shortest distance between them (m).
        distance: f64,
    },
    /// ω is not in the plane spanned by ω'₁ and ω'₂.
    DirectionNotInPlane {
        /// |ω · (ω'₁ ∧ ω'₂)/|ω'₁ ∧ ω'₂||.
        cosine: f64,
    },
    /// The axis (Δ) misses the intersection point of the component axes.
    AxisMissesIntersection {
        /// Distance from the intersection point to (Δ) (m).
        distance: f64,
    },
    /// A direction that must be parallel to (Δ) is not.
    NotParallel {
        /// |ω ∧ ω'|.
        sine: f64,
    },
    /// Parallel axes that must lie in one plane do not.
    NotCoplanar {
        /// Distance of (Δ) from the plane of the component axes (m).
        distance: f64,
    },
    /// A component pitch differs from the wrench's.
    PitchMismatch {
        /// Component index (0 or 1).
        index: usize,
        /// The wrench's pitch λ (m).
        expected: f64,
        /// The component's pitch.
        found: Pitch,
    },
    /// The force axis must coincide with (Δ).
    ForceAxisNotCoincident {
        /// Distance between the (parallel) axes (m).
        distance: f64,
    },
    /// The moment direction must be parallel to (Δ).
    MomentNotParallel {
        /// |ω ∧ ω'_m|.
        sine: f64,
    },
    /// DEC3: the moment axis must be perpendicular to the plane of (Δ) and (Δ)'_f.
    MomentNotNormalToPlane {
        /// Sine of the angle between ω'_m and the plane normal.
        sine: f64,
    },
    /// Theorem 3: ω ∧ (r'_f − r) + λω ∥ ω'_m, eq. (6.10), fails.
    Condition610 {
        /// Sine of the angle between ω∧(r'_f − r) + λω and ω'_m.
        sine: f64,
    },
}

impl std::fmt::Display for Condition {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Condition::NotPureForce { pitch } => {
                write!(f, "the wrench is not a pure force (pitch {pitch:?})")
            }
            Condition::NotPureMoment { force_norm } => {
                write!(f, "the wrench is not a pure moment (|f| = {force_norm} N)")
            }
            Condition::NoForceAxis => {
                write!(f, "the wrench is a pure moment and has no force axis")
            }
            Condition::ZeroWrench => write!(f, "the wrench is zero"),
            Condition::CoincidentComponentAxes => write!(f, "the two component axes coincide"),
            Condition::ComponentAxesSkew { distance } => {
                write!(f, "the component axes are skew: distance {distance} m")
            }
            Condition::DirectionNotInPlane { cosine } => write!(
                f,
                "ω is not in the plane of ω'1, ω'2: out-of-plane cosine {cosine}"
            ),
            Condition::AxisMissesIntersection { distance } => write!(
                f,
                "the axis misses the intersection of the component axes by {distance} m"
            ),
            Condition::NotParallel { sine } => write!(
                f,
                "a direction that must be parallel to the axis is not: sine {sine}"
            ),
            Condition::NotCoplanar { distance } => write!(
                f,
                "the parallel axes are not coplanar: out-of-plane distance {distance} m"
            ),
            Condition::PitchMismatch {
                index,
                expected,
                found,
            } => write!(
                f,
                "component {index} has pitch {found:?}, the wrench has {expected} m"
            ),
            Condition::ForceAxisNotCoincident { distance } => write!(
                f,
                "the force axis does not coincide with the wrench axis: distance {distance} m"
            ),
            Condition::MomentNotParallel { sine } => write!(
                f,
                "the moment direction is not parallel to the wrench axis: sine {sine}"
            ),
            Condition::MomentNotNormalToPlane { sine } => write!(
                f,
                "the moment axis is not normal to the plane of the force axes: sine {sine}"
            ),
            Condition::Condition610 { sine } => write!(
                f,
                "condition (6.10) fails: ω∧(r'_f − r) + λω is not parallel to ω'_m (sine {sine})"
            ),
        }
    }
}

/// A two-component decomposition `W = v₁ Ŵ₁ + v₂ Ŵ₂` (6.6), Ŵᵢ the unit wrenches on the
/// component screws (pseudo-intensities for pure moments).
///
/// # Examples
/// ```
/// use nalgebra::{Point3, Vector3};
/// use screw_zmp::{dec1_force_into_forces, Line, UnitAxis, Wrench};
/// let f = Wrench::pure_force(&Line::new(Point3::origin(), UnitAxis::new(Vector3::new(1.0, 1.0, 0.0))?)?, 2f64.sqrt())?;
/// let d = dec1_force_into_forces(&f, &Line::new(Point3::origin(), UnitAxis::x())?, &Line::new(Point3::origin(), UnitAxis::y())?)?;
/// approx::assert_relative_eq!(d.intensities[0], 1.0, epsilon = 1e-14);
/// approx::assert_relative_eq!(d.sum().to_angular_first(), f.to_angular_first(), epsilon = 1e-14);
/// # Ok::<(), screw_zmp::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TwoComponents {
    /// v₁, v₂ (N for forces/finite pitch, N·m for pure moments).
    pub intensities: [f64; 2],
    /// The component wrenches vᵢ Ŵᵢ.
    pub components: [Wrench; 2],
    /// `false` when the rule admits a one-parameter family (DEC2 with parallel axes); the
    /// minimum-norm member is returned.
    pub unique: bool,
}

impl TwoComponents {
    /// The sum of the components, which equals the decomposed wrench.
    ///
    /// # Examples
    /// ```
    /// use screw_zmp::{dec2_moment_into_moments, UnitAxis, Wrench};
    /// let m = Wrench::pure_moment(UnitAxis::z(), 3.0)?;
    /// let d = dec2_moment_into_moments(&m, UnitAxis::z(), UnitAxis::z())?;
    /// assert!(!d.unique);
    /// approx::assert_relative_eq!(d.sum().moment().z, 3.0, epsilon = 1e-14);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn sum(&self) -> Wrench {
        self.components[0].plus(&self.components[1])
    }
}

/// The least-squares decomposition of [`decompose_onto`].
///
/// # Examples
/// ```
/// use nalgebra::Vector3;
/// use screw_zmp::{decompose_onto, Wrench};
/// let w = Wrench::new(Vector3::x(), Vector3::z())?;
/// let ls = decompose_onto(&w, &Wrench::new(Vector3::x(), Vector3::zeros())?, &Wrench::new(Vector3::zeros(), Vector3::z())?)?;
/// assert!(ls.relative_residual < 1e-15);
/// # Ok::<(), screw_zmp::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LeastSquares {
    /// Minimum-norm least-squares intensities.
    pub intensities: [f64; 2],
    /// |W − v₁Ŵ₁ − v₂Ŵ₂| / |W| in angular-first coordinates (0 when an exact decomposition
    /// exists, up to rounding).
    pub relative_residual: f64,
}

/// Decomposes `w` along two arbitrary unit wrenches by minimum-norm least squares in
/// angular-first Plücker coordinates (about the common frame origin).
///
/// This is the "mathematically not challenging" sum (6.6); the theorems below say *when* it is
/// exact from the geometry of the screws alone.
///
/// # Errors
/// [`Error::ZeroWrench`] for `w = 0`; [`Error::NonFiniteDerived`] for non-finite entries.
///
/// # Examples
/// ```
/// use nalgebra::Vector3;
/// use screw_zmp::{decompose_onto, Wrench};
/// let w = Wrench::new(Vector3::x(), Vector3::z())?;
/// let only_force = Wrench::new(Vector3::zeros(), Vector3::z())?;
/// let ls = decompose_onto(&w, &only_force, &only_force)?;
/// assert!(ls.relative_residual > 0.5); // the moment cannot be represented
/// # Ok::<(), screw_zmp::Error>(())
/// ```
pub fn decompose_onto(w: &Wrench, u1: &Wrench, u2: &Wrench) -> Result<LeastSquares> {
    let b = w.to_angular_first();
    let a = SMatrix::<f64, 6, 2>::from_columns(&[u1.to_angular_first(), u2.to_angular_first()]);
    if b.iter().chain(a.iter()).any(|x| !x.is_finite()) {
        return Err(Error::NonFiniteDerived {
            name: "decomposition input",
            value: f64::NAN,
        });
    }
    let bn = b.norm();
    if bn == 0.0 {
        return Err(Error::ZeroWrench);
    }
    let svd = a.svd(true, true);
    let smax = svd.singular_values.max();
    let x = if smax == 0.0 {
        nalgebra::Vector2::zeros()
    } else {
        svd.solve(&b, smax * 1e-12)
            .unwrap_or_else(|_| nalgebra::Vector2::zeros())
    };
    let r: Vector6<f64> = b - a * x;
    let relative_residual = r.norm() / bn;
    if !relative_residual.is_finite() || !x.iter().all(|v| v.is_finite()) {
        return Err(Error::NonFiniteDerived {
            name: "decomposition",
            value: f64::NAN,
        });
    }
    Ok(LeastSquares {
        intensities: [x[0], x[1]],
        relative_residual,
    })
}

fn fail(theorem: Theorem, condition: Condition) -> Error {
    Error::Decomposition { theorem, condition }
}

fn scale_of(points: &[&Point3<f64>]) -> f64 {
    1.0 + points.iter().map(|p| p.coords.norm()).fold(0.0, f64::max)
}

/// The screw of `w`, or the typed reason it has none / no force axis.
fn finite_screw(theorem: Theorem, w: &Wrench) -> Result<(WrenchOnScrew, f64)> {
    let s = w.screw_form().map_err(|e| match e {
        Error::ZeroWrench => fail(theorem, Condition::ZeroWrench),
        other => other,
    })?;
    match s.screw.pitch() {
        Pitch::Finite(l) => Ok((s, l)),
        Pitch::Infinite => Err(fail(theorem, Condition::NoForceAxis)),
    }
}

fn pure_force_axis(theorem: Theorem, w: &Wrench, others: &[&Point3<f64>]) -> Result<(Line, f64)> {
    let (s, l) = finite_screw(theorem, w)?;
    let axis = *s.screw.axis();
    let mut pts: Vec<&Point3<f64>> = others.to_vec();
    pts.push(axis.point());
    if l.abs() > GEOMETRIC_TOLERANCE * scale_of(&pts) {
        return Err(fail(
            theorem,
            Condition::NotPureForce {
                pitch: Pitch::Finite(l),
            },
        ));
    }
    Ok((axis, s.intensity))
}

/// DEC1 axis conditions on (Δ), (Δ)'₁, (Δ)'₂; also used by Theorem 2.
fn dec1_axes(theorem: Theorem, delta: &Line, a1: &Line, a2: &Line) -> Result<()> {
    let scale = scale_of(&[delta.point(), a1.point(), a2.point()]);
    let tol_d = GEOMETRIC_TOLERANCE * scale;
    let w = delta.direction().into_inner();
    let w1 = a1.direction().into_inner();
    let w2 = a2.direction().into_inner();
    let c12 = w1.cross(&w2);
    let s12 = c12.norm();
    let p1 = a1.point();
    let p2 = a2.point();
    if s12 <= GEOMETRIC_TOLERANCE {
        // second condition: all three parallel and coplanar
        let d12 = a1.distance_to_point(p2);
        if d12 <= tol_d {
            return Err(fail(theorem, Condition::CoincidentComponentAxes));
        }
        let sine = w.cross(&w1).norm();
        if sine > GEOMETRIC_TOLERANCE {
            return Err(fail(theorem, Condition::NotParallel { sine }));
        }
        let perp = |v: Vector3<f64>| v - w1 * v.dot(&w1);
        let e = perp(p2 - p1).normalize();
        let dp = perp(delta.point() - p1);
        let distance = (dp - e * dp.dot(&e)).norm();
        if distance > tol_d {
            return Err(fail(theorem, Condition::NotCoplanar { distance }));
        }
        Ok(())
    } else {
        let n = c12 / s12;
        let distance = (p2 - p1).dot(&n).abs();
        if distance > tol_d {
            return Err(fail(theorem, Condition::ComponentAxesSkew { distance }));
        }
        let t = (p2 - p1).cross(&w2).dot(&c12) / (s12 * s12);
        let p = p1 + w1 * t;
        let cosine = w.dot(&n).abs();
        if cosine > GEOMETRIC_TOLERANCE {
            return Err(fail(theorem, Condition::DirectionNotInPlane { cosine }));
        }
        let distance = delta.distance_to_point(&p);
        if distance > tol_d {
            return Err(fail(
                theorem,
                Condition::AxisMissesIntersection { distance },
            ));
        }
        Ok(())
    }
}

fn two(w: &Wrench, u1: Wrench, u2: Wrench, unique: bool) -> Result<TwoComponents> {
    let ls = decompose_onto(w, &u1, &u2)?;
    let [v1, v2] = ls.intensities;
    Ok(TwoComponents {
        intensities: [v1, v2],
        components: [u1.scaled(v1)?, u2.scaled(v2)?],
        unique,
    })
}

/// DEC1: decomposes a pure force `F` along (Δ) into pure forces along `axis1`, `axis2`.
///
/// Possible if and only if either (1) the three axes meet in one point p and ω lies in the plane
/// of the (distinct) ω'₁, ω'₂, or (2) all three are parallel and coplanar. The split is unique
/// when the component axes differ.
///
/// # Errors
/// [`Error::Decomposition`] with `Theorem::Dec1` and the failing [`Condition`]
/// (`NotPureForce`, `CoincidentComponentAxes`, `ComponentAxesSkew`, `DirectionNotInPlane`,
/// `AxisMissesIntersection`, `NotParallel`, `NotCoplanar`).
///
/// # Examples
/// ```
/// use nalgebra::{Point3, Vector3};
/// use screw_zmp::{dec1_force_into_forces, Line, UnitAxis, Wrench};
/// // a 10 N vertical force at x = 0.3 split onto vertical lines at x = 0 and x = 1
/// let f = Wrench::pure_force(&Line::new(Point3::new(0.3, 0.0, 0.0), UnitAxis::z())?, 10.0)?;
/// let d = dec1_force_into_forces(
///     &f,
///     &Line::new(Point3::origin(), UnitAxis::z())?,
///     &Line::new(Point3::new(1.0, 0.0, 0.0), UnitAxis::z())?,
/// )?;
/// approx::assert_relative_eq!(d.intensities[0], 7.0, epsilon = 1e-12);
/// approx::assert_relative_eq!(d.intensities[1], 3.0, epsilon = 1e-12);
/// # Ok::<(), screw_zmp::Error>(())
/// ```
pub fn dec1_force_into_forces(force: &Wrench, axis1: &Line, axis2: &Line) -> Result<TwoComponents> {
    let (delta, _) = pure_force_axis(Theorem::Dec1, force, &[axis1.point(), axis2.point()])?;
    dec1_axes(Theorem::Dec1, &delta, axis1, axis2)?;
    two(
        force,
        Wrench::pure_force(axis1, 1.0)?,
        Wrench::pure_force(axis2, 1.0)?,
        true,
    )
}

/// DEC2: decomposes a pure moment along ω into pure moments along `dir1`, `dir2`.
///
/// Possible if and only if ω lies in the plane of distinct ω'₁, ω'₂ (unique), or all three are
/// parallel (a one-parameter family; the minimum-norm member is returned, `unique = false`).
///
/// # Errors
/// [`Error::Decomposition`] with `Theorem::Dec2` and `NotPureMoment`, `ZeroWrench`,
/// `NotParallel` or `DirectionNotInPlane`.
///
/// # Examples
/// ```
/// use nalgebra::Vector3;
/// use screw_zmp::{dec2_moment_into_moments, UnitAxis, Wrench};
/// let m = Wrench::pure_moment(UnitAxis::new(Vector3::new(1.0, 1.0, 0.0))?, 2f64.sqrt())?;
/// let d = dec2_moment_into_moments(&m, UnitAxis::x(), UnitAxis::y())?;
/// approx::assert_relative_eq!(d.intensities[1], 1.0, epsilon = 1e-14);
/// # Ok::<(), screw_zmp::Error>(())
/// ```
pub fn dec2_moment_into_moments(
    moment: &Wrench,
    dir1: UnitAxis,
    dir2: UnitAxis,
) -> Result<TwoComponents> {
    let t = Theorem::Dec2;
    let mn = moment.moment().norm();
    let fnorm = moment.force().norm();
    if !(mn.is_finite() && fnorm.is_finite()) {
        return Err(Error::NonFiniteDerived {
            name: "wrench norm",
            value: f64::NAN,
        });
    }
    if fnorm == 0.0 && mn == 0.0 {
        return Err(fail(t, Condition::ZeroWrench));
    }
    // |f|·(1 m) negligible against |m|
    if fnorm > GEOMETRIC_TOLERANCE * mn {
        return Err(fail(t, Condition::NotPureMoment { force_norm: fnorm }));
    }
    let w = UnitAxis::new(*moment.moment())?.into_inner();
    let w1 = dir1.into_inner();
    let w2 = dir2.into_inner();
    let c12 = w1.cross(&w2);
    let s12 = c12.norm();
    let unique = if s12 <= GEOMETRIC_TOLERANCE {
        let sine = w.cross(&w1).norm();
        if sine > GEOMETRIC_TOLERANCE {
            return Err(fail(t, Condition::NotParallel { sine }));
        }
        false
    } else {
        let cosine = w.dot(&c12).abs() / s12;
        if cosine > GEOMETRIC_TOLERANCE {
            return Err(fail(t, Condition::DirectionNotInPlane { cosine }));
        }
        true
    };
    two(
        moment,
        Wrench::pure_moment(dir1, 1.0)?,
        Wrench::pure_moment(dir2, 1.0)?,
        unique,
    )
}

/// A decomposition into a pure force on a given axis plus a pure moment (DEC3, Theorems 1, 3).
///
/// # Examples
/// ```
/// use nalgebra::{Point3, Vector3};
/// use screw_zmp::{theorem1_force_plus_moment, Line, UnitAxis, Wrench};
/// let w = Wrench::new(Vector3::new(0.0, 0.0, 1.0), Vector3::new(0.0, 0.0, 10.0))?;
/// let d = theorem1_force_plus_moment(&w, &Line::new(Point3::origin(), UnitAxis::z())?, UnitAxis::z())?;
/// approx::assert_relative_eq!(d.moment_pseudo_intensity, 1.0, epsilon = 1e-14);
/// # Ok::<(), screw_zmp::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ForcePlusMoment {
    /// v'_f (N), signed along the force axis direction.
    pub force_intensity: f64,
    /// v*'_m (N·m), signed along the moment direction.
    pub moment_pseudo_intensity: f64,
    /// W'_f = v'_f (r'_f ∧ ω'_f; ω'_f).
    pub force: Wrench,
    /// W'_m = v*'_m (ω'_m; 0).
    pub moment: Wrench,
}

impl ForcePlusMoment {
    /// W'_f + W'_m, which equals the decomposed wrench.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::{Point3, Vector3};
    /// use screw_zmp::{theorem1_force_plus_moment, Line, UnitAxis, Wrench};
    /// let w = Wrench::new(Vector3::new(0.0, 0.0, 1.0), Vector3::new(0.0, 0.0, 10.0))?;
    /// let d = theorem1_force_plus_moment(&w, &Line::new(Point3::origin(), UnitAxis::z())?, UnitAxis::z())?;
    /// assert_eq!(d.sum(), w);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn sum(&self) -> Wrench {
        self.force.plus(&self.moment)
    }
}

fn force_plus_moment(
    force_axis: &Line,
    vf: f64,
    moment_dir: UnitAxis,
    vm: f64,
) -> Result<ForcePlusMoment> {
    Ok(ForcePlusMoment {
        force_intensity: vf,
        moment_pseudo_intensity: vm,
        force: Wrench::pure_force(force_axis, vf)?,
        moment: Wrench::pure_moment(moment_dir, vm)?,
    })
}

/// DEC3: decomposes a pure force F on (Δ) into a force F' on a parallel axis (Δ)'_f plus a
/// moment M' about an axis perpendicular to the plane of (Δ) and (Δ)'_f:
///
/// ```text
/// F' = F,   M' = −r ∧ F     (r from a point of (Δ) to a point of (Δ)'_f)
/// ```
///
/// (The report writes `|M'| = −r ∧ F`, a magnitude equated to a vector: see the errata.)
/// When the axes coincide, M' = 0 for any moment direction.
///
/// # Errors
/// [`Error::Decomposition`] with `Theorem::Dec3` and `NotPureForce`, `NotParallel` or
/// `MomentNotNormalToPlane`.
///
/// # Examples
/// ```
/// use nalgebra::{Point3, Vector3};
/// use screw_zmp::{dec3_force_into_force_and_moment, Line, UnitAxis, Wrench};
/// let f = Wrench::pure_force(&Line::new(Point3::origin(), UnitAxis::z())?, 10.0)?;
/// let moved = Line::new(Point3::new(0.2, 0.0, 0.0), UnitAxis::z())?;
/// let d = dec3_force_into_force_and_moment(&f, &moved, UnitAxis::y())?;
/// approx::assert_relative_eq!(d.moment_pseudo_intensity, 2.0, epsilon = 1e-14); // −(0.2 x) ∧ (10 z) = +2 y
/// # Ok::<(), screw_zmp::Error>(())
/// ```
pub fn dec3_force_into_force_and_moment(
    force: &Wrench,
    force_axis: &Line,
    moment_dir: UnitAxis,
) -> Result<ForcePlusMoment> {
    let t = Theorem::Dec3;
    let (delta, v) = pure_force_axis(t, force, &[force_axis.point()])?;
    let w = delta.direction().into_inner();
    let wf = force_axis.direction().into_inner();
    let sine = w.cross(&wf).norm();
    if sine > GEOMETRIC_TOLERANCE {
        return Err(fail(t, Condition::NotParallel { sine }));
    }
    let scale = scale_of(&[delta.point(), force_axis.point()]);
    let r = force_axis.point() - delta.point();
    let d = r - w * r.dot(&w);
    let f_vec = w * v;
    let vf = v * w.dot(&wf).signum();
    if d.norm() <= GEOMETRIC_TOLERANCE * scale {
        return force_plus_moment(force_axis, vf, moment_dir, 0.0);
    }
    let normal = w.cross(&d).normalize();
    let wm = moment_dir.into_inner();
    let sine = wm.cross(&normal).norm();
    if sine > GEOMETRIC_TOLERANCE {
        return Err(fail(t, Condition::MomentNotNormalToPlane { sine }));
    }
    let vm = (-d.cross(&f_vec)).dot(&wm);
    force_plus_moment(force_axis, vf, moment_dir, vm)
}

/// Theorem 1: a wrench W = v((r∧ω; ω) + λ(ω; 0)) decomposes into a pure force on an axis
/// coinciding with (Δ) plus a pure moment parallel to (Δ), with v'_f = v, v*'_m = λv (6.7)
/// (signs follow the given directions). Only "if": the converse fails (see DEC3).
///
/// # Errors
/// [`Error::Decomposition`] with `Theorem::Theorem1` and `NoForceAxis`,
/// `ForceAxisNotCoincident`, `NotParallel` or `MomentNotParallel`.
///
/// # Examples
/// ```
/// use nalgebra::{Point3, Vector3};
/// use screw_zmp::{theorem1_force_plus_moment, Line, UnitAxis, Wrench};
/// let w = Wrench::new(Vector3::new(0.0, -35.0, -2.4), Vector3::new(0.0, 0.0, 35.0))?;
/// let d = theorem1_force_plus_moment(&w, &Line::new(Point3::new(1.0, 0.0, 4.0), UnitAxis::z())?, UnitAxis::z())?;
/// approx::assert_relative_eq!(d.force_intensity, 35.0, epsilon = 1e-12);
/// approx::assert_relative_eq!(d.moment_pseudo_intensity, -2.4, epsilon = 1e-12);
/// # Ok::<(), screw_zmp::Error>(())
/// ```
pub fn theorem1_force_plus_moment(
    w: &Wrench,
    force_axis: &Line,
    moment_dir: UnitAxis,
) -> Result<ForcePlusMoment> {
    let t = Theorem::Theorem1;
    let (s, l) = finite_screw(t, w)?;
    let delta = s.screw.axis();
    let om = delta.direction().into_inner();
    let wf = force_axis.direction().into_inner();
    let sine = om.cross(&wf).norm();
    if sine > GEOMETRIC_TOLERANCE {
        return Err(fail(t, Condition::NotParallel { sine }));
    }
    let distance = delta.distance_to_point(force_axis.point());
    if distance > GEOMETRIC_TOLERANCE * scale_of(&[delta.point(), force_axis.point()]) {
        return Err(fail(t, Condition::ForceAxisNotCoincident { distance }));
    }
    let wm = moment_dir.into_inner();
    let sine = om.cross(&wm).norm();
    if sine > GEOMETRIC_TOLERANCE {
        return Err(fail(t, Condition::MomentNotParallel { sine }));
    }
    let v = s.intensity;
    force_plus_moment(
        force_axis,
        v * om.dot(&wf).signum(),
        moment_dir,
        l * v * om.dot(&wm).signum(),
    )
}

/// Theorem 2: a wrench of pitch λ decomposes into two wrenches on screws S'₁, S'₂ when their
/// axes satisfy the DEC1 conditions with (Δ) and λ'₁ = λ'₂ = λ (proof: (6.8), (6.9)).
/// Only "if": the converse fails.
///
/// # Errors
/// [`Error::Decomposition`] with `Theorem::Theorem2` and `NoForceAxis`, `PitchMismatch` or any
/// DEC1 axis condition.
///
/// # Examples
/// ```
/// use nalgebra::{Point3, Vector3};
/// use screw_zmp::{theorem2_same_pitch, Line, Pitch, Screw, UnitAxis, Wrench};
/// let lam = 0.05;
/// let w = Wrench::on_screw(&Screw::new(Line::new(Point3::origin(), UnitAxis::new(Vector3::new(1.0, 0.0, 1.0))?)?, Pitch::Finite(lam))?, 2f64.sqrt())?;
/// let s1 = Screw::new(Line::new(Point3::origin(), UnitAxis::x())?, Pitch::Finite(lam))?;
/// let s2 = Screw::new(Line::new(Point3::origin(), UnitAxis::z())?, Pitch::Finite(lam))?;
/// let d = theorem2_same_pitch(&w, &s1, &s2)?;
/// approx::assert_relative_eq!(d.intensities[0], 1.0, epsilon = 1e-14);
/// # Ok::<(), screw_zmp::Error>(())
/// ```
pub fn theorem2_same_pitch(w: &Wrench, s1: &Screw, s2: &Screw) -> Result<TwoComponents> {
    let t = Theorem::Theorem2;
    let (s, l) = finite_screw(t, w)?;
    let delta = *s.screw.axis();
    let scale = scale_of(&[delta.point(), s1.axis().point(), s2.axis().point()]);
    for (index, si) in [s1, s2].into_iter().enumerate() {
        let ok = matches!(si.pitch(), Pitch::Finite(li) if (li - l).abs() <= GEOMETRIC_TOLERANCE * scale);
        if !ok {
            return Err(fail(
                t,
                Condition::PitchMismatch {
                    index,
                    expected: l,
                    found: si.pitch(),
                },
            ));
        }
    }
    dec1_axes(t, &delta, s1.axis(), s2.axis())?;
    two(w, s1.unit_wrench()?, s2.unit_wrench()?, true)
}

/// Theorem 3: a wrench decomposes into a pure force on an axis (Δ)'_f and a pure moment along
/// ω'_m if and only if (Δ)'_f ∥ (Δ) and (6.10) holds:
///
/// ```text
/// c = ω ∧ (r'_f − r) + λ ω  ∥  ω'_m,       then  v'_f = ±v,  v*'_m = v (c · ω'_m)     (6.12)
/// ```
///
/// Note (errata): for λ ≠ 0 a solution needs ω'_m · ω ≠ 0 (then the axis location is unique);
/// for ω'_m ⊥ ω and λ ≠ 0 no translation works.
///
/// # Errors
/// [`Error::Decomposition`] with `Theorem::Theorem3` and `NoForceAxis`, `NotParallel` or
/// `Condition610`.
///
/// # Examples
/// ```
/// use nalgebra::{Point3, Vector3};
/// use screw_zmp::{theorem3_translated_force_plus_moment, Line, UnitAxis, Wrench};
/// // pure vertical force through the origin, moved to x = 0.1: moment −(0.1 x) ∧ (10 z) = +1 y
/// let w = Wrench::new(Vector3::zeros(), Vector3::new(0.0, 0.0, 10.0))?;
/// let d = theorem3_translated_force_plus_moment(&w, &Line::new(Point3::new(0.1, 0.0, 0.0), UnitAxis::z())?, UnitAxis::y())?;
/// approx::assert_relative_eq!(d.moment_pseudo_intensity, 1.0, epsilon = 1e-14);
/// # Ok::<(), screw_zmp::Error>(())
/// ```
pub fn theorem3_translated_force_plus_moment(
    w: &Wrench,
    force_axis: &Line,
    moment_dir: UnitAxis,
) -> Result<ForcePlusMoment> {
    let t = Theorem::Theorem3;
    let (s, l) = finite_screw(t, w)?;
    let delta = s.screw.axis();
    let om = delta.direction().into_inner();
    let wf = force_axis.direction().into_inner();
    let sine = om.cross(&wf).norm();
    if sine > GEOMETRIC_TOLERANCE {
        return Err(fail(t, Condition::NotParallel { sine }));
    }
    let scale = scale_of(&[delta.point(), force_axis.point()]);
    let c = om.cross(&(force_axis.point() - delta.point())) + om * l;
    let wm = moment_dir.into_inner();
    let v = s.intensity;
    let vf = v * om.dot(&wf).signum();
    if c.norm() <= GEOMETRIC_TOLERANCE * scale {
        return force_plus_moment(force_axis, vf, moment_dir, 0.0);
    }
    let sine = c.cross(&wm).norm() / c.norm();
    if sine > GEOMETRIC_TOLERANCE {
        return Err(fail(t, Condition::Condition610 { sine }));
    }
    force_plus_moment(force_axis, vf, moment_dir, v * c.dot(&wm))
}
