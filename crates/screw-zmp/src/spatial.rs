//! Spatial vectors: [`UnitAxis`], [`Wrench`] (m; f) and [`Twist`] (ω; v), their rigid-body
//! transforms and the power pairing.
//!
//! # Frame notation (Drake monogram style)
//!
//! ```text
//! X_AB      pose of frame B in frame A (nalgebra Isometry3): p_A = X_AB · p_B
//! p_AoP_A   position of point P from the origin Ao of A, expressed in A
//! W_Bo_B    wrench about the origin Bo of B, expressed in B  (the report's  ᴮW, eq. 6.1)
//! W_P_A     wrench about point P, expressed in A's orientation
//! V_B       twist of a body, (ω; v) with v the velocity of the body point at Bo, expressed in B
//! ```
//!
//! A wrench or twist value does not carry its frame at run time: the frame is part of the
//! variable name (`w_bo_b`, `x_ab`), and the only way to change it is a function that names
//! both frames ([`Wrench::re_expressed`], [`Twist::re_expressed`], [`Wrench::shifted_to`]).
//! Twists and wrenches are distinct types; the only product between them is the power
//! pairing ⟨W|T⟩ = m·ω + f·v ([`Wrench::power`]); there is no product of two wrenches.

use nalgebra::{Isometry3, Matrix3, Matrix6, Point3, Unit, Vector3, Vector6};

use crate::error::{Error, Result, check_f64, check_overflow_vec, check_vec};

/// A unit direction vector (|ω| = 1), the direction of a screw axis.
///
/// # Examples
/// ```
/// use nalgebra::Vector3;
/// use screw_zmp::UnitAxis;
/// let u = UnitAxis::new(Vector3::new(0.0, 3.0, 4.0))?;
/// approx::assert_relative_eq!(u.into_inner(), Vector3::new(0.0, 0.6, 0.8), epsilon = 1e-15);
/// assert!(UnitAxis::new(Vector3::zeros()).is_err());
/// # Ok::<(), screw_zmp::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "UnitAxisRepr")
)]
pub struct UnitAxis(Unit<Vector3<f64>>);
/// The serialised fields of a [`UnitAxis`], checked by its constructor on deserialisation.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct UnitAxisRepr(Vector3<f64>);

#[cfg(feature = "serde")]
impl TryFrom<UnitAxisRepr> for UnitAxis {
    type Error = Error;
    /// Validated by [`UnitAxis::new`]; a vector that is already unit to round-off
    /// (`|‖v‖ − 1| ≤ UNIT_ROUND_TRIP_TOL`) is kept bitwise, so that a serialised axis reads back
    /// equal (renormalising moves it by an ulp).
    fn try_from(r: UnitAxisRepr) -> Result<Self> {
        /// A few ulps of 1: the norm error of a normalised f64 vector.
        const UNIT_ROUND_TRIP_TOL: f64 = 4.0 * f64::EPSILON;
        let normalised = Self::new(r.0)?;
        if (r.0.norm() - 1.0).abs() <= UNIT_ROUND_TRIP_TOL {
            // The constructor's checks passed: the vector is finite and unit to round-off.
            Ok(Self(Unit::new_unchecked(r.0)))
        } else {
            Ok(normalised)
        }
    }
}

impl UnitAxis {
    /// Normalises `v`.
    ///
    /// The vector is first scaled by its largest component so that neither tiny (subnormal)
    /// nor huge (1e308) vectors under- or overflow.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite component, [`Error::ZeroDirection`] for v = 0.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Vector3;
    /// use screw_zmp::UnitAxis;
    /// let u = UnitAxis::new(Vector3::new(1e-310, 0.0, 0.0))?;
    /// assert_eq!(u.into_inner(), Vector3::x());
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn new(v: Vector3<f64>) -> Result<Self> {
        check_vec("direction", &v)?;
        let s = v.amax();
        if s == 0.0 {
            return Err(Error::ZeroDirection { name: "direction" });
        }
        let w = v / s;
        Ok(Self(Unit::new_normalize(w)))
    }

    /// The unit +x axis.
    ///
    /// # Examples
    /// ```
    /// assert_eq!(screw_zmp::UnitAxis::x().into_inner(), nalgebra::Vector3::x());
    /// ```
    pub fn x() -> Self {
        Self(Vector3::x_axis())
    }

    /// The unit +y axis.
    ///
    /// # Examples
    /// ```
    /// assert_eq!(screw_zmp::UnitAxis::y().into_inner(), nalgebra::Vector3::y());
    /// ```
    pub fn y() -> Self {
        Self(Vector3::y_axis())
    }

    /// The unit +z axis.
    ///
    /// # Examples
    /// ```
    /// assert_eq!(screw_zmp::UnitAxis::z().into_inner(), nalgebra::Vector3::z());
    /// ```
    pub fn z() -> Self {
        Self(Vector3::z_axis())
    }

    /// The underlying unit vector.
    ///
    /// # Examples
    /// ```
    /// assert_eq!(screw_zmp::UnitAxis::y().into_inner().norm(), 1.0);
    /// ```
    pub fn into_inner(self) -> Vector3<f64> {
        self.0.into_inner()
    }

    /// A reference to the underlying unit vector.
    ///
    /// # Examples
    /// ```
    /// assert_eq!(screw_zmp::UnitAxis::z().as_vector().z, 1.0);
    /// ```
    pub fn as_vector(&self) -> &Vector3<f64> {
        self.0.as_ref()
    }

    /// The opposite direction −ω (the same undirected axis).
    ///
    /// # Examples
    /// ```
    /// assert_eq!(screw_zmp::UnitAxis::z().reversed().into_inner().z, -1.0);
    /// ```
    pub fn reversed(self) -> Self {
        Self(-self.0)
    }
}

/// A wrench (6D force) in the report's Plücker coordinates (6.2), `W = (m; f)`.
///
/// ```text
/// ᵃW = (m; f):  f = resultant force (N), m = moment (N·m) about the origin Ao of frame A,
///               both expressed in A.   Monogram: W_Ao_A  (Drake: F_Ao_A)
/// ```
///
/// Layout: angular (moment) first, as in the report, SpaceVecAlg `ForceVec` and Drake
/// `SpatialForce`; Pinocchio's `Force` is linear first — see [`Wrench::to_linear_first`].
///
/// # Examples
/// ```
/// use nalgebra::{Point3, Vector3};
/// use screw_zmp::Wrench;
/// // a 10 N vertical force acting at (1, 0, 0): m = r ∧ f
/// let w_o = Wrench::from_force_at_point(&Point3::new(1.0, 0.0, 0.0), &Vector3::new(0.0, 0.0, 10.0))?;
/// approx::assert_relative_eq!(*w_o.moment(), Vector3::new(0.0, -10.0, 0.0), epsilon = 1e-15);
/// # Ok::<(), screw_zmp::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "WrenchRepr")
)]
pub struct Wrench {
    moment: Vector3<f64>,
    force: Vector3<f64>,
}

/// The serialised fields of a [`Wrench`], checked by its constructor on deserialisation.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct WrenchRepr {
    moment: Vector3<f64>,
    force: Vector3<f64>,
}

#[cfg(feature = "serde")]
impl TryFrom<WrenchRepr> for Wrench {
    type Error = Error;
    fn try_from(r: WrenchRepr) -> Result<Self> {
        Self::new(r.moment, r.force)
    }
}

impl Wrench {
    /// Builds `W = (m; f)` from a moment (N·m, about the frame origin) and a force (N).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for any non-finite component.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Vector3;
    /// let w = screw_zmp::Wrench::new(Vector3::x(), Vector3::z())?;
    /// assert_eq!(w.force().z, 1.0);
    /// assert!(screw_zmp::Wrench::new(Vector3::new(f64::NAN, 0.0, 0.0), Vector3::z()).is_err());
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn new(moment: Vector3<f64>, force: Vector3<f64>) -> Result<Self> {
        check_vec("moment", &moment)?;
        check_vec("force", &force)?;
        Ok(Self { moment, force })
    }

    /// The zero wrench.
    ///
    /// # Examples
    /// ```
    /// assert_eq!(screw_zmp::Wrench::zero().force().norm(), 0.0);
    /// ```
    pub fn zero() -> Self {
        Self::default()
    }

    /// A force `f` (N) whose line of action passes through point `p_AoP_A` (m):
    /// `W = (p ∧ f; f)`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for non-finite input, [`Error::NonFiniteDerived`] if `p ∧ f` overflows.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::{Point3, Vector3};
    /// let w = screw_zmp::Wrench::from_force_at_point(&Point3::new(0.0, 1.0, 0.0), &Vector3::x())?;
    /// assert_eq!(w.moment().z, -1.0);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn from_force_at_point(p_aop_a: &Point3<f64>, force: &Vector3<f64>) -> Result<Self> {
        check_vec("point", &p_aop_a.coords)?;
        check_vec("force", force)?;
        let moment = p_aop_a.coords.cross(force);
        check_overflow_vec("moment", &moment)?;
        Ok(Self {
            moment,
            force: *force,
        })
    }

    /// The moment m (N·m) about the origin of the frame the wrench is expressed in.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Vector3;
    /// assert_eq!(screw_zmp::Wrench::new(Vector3::y(), Vector3::zeros())?.moment().y, 1.0);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn moment(&self) -> &Vector3<f64> {
        &self.moment
    }

    /// The resultant force f (N).
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Vector3;
    /// assert_eq!(screw_zmp::Wrench::new(Vector3::zeros(), Vector3::y())?.force().y, 1.0);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn force(&self) -> &Vector3<f64> {
        &self.force
    }

    /// Sum of two wrenches expressed in the same frame about the same point (6.6).
    ///
    /// Unchecked: the sum of two wrenches near `f64::MAX` may overflow to ±∞; every fallible
    /// function of the crate rejects such a wrench with [`Error::NonFinite`].
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Vector3;
    /// use screw_zmp::Wrench;
    /// let w = Wrench::new(Vector3::x(), Vector3::y())?.plus(&Wrench::new(Vector3::x(), Vector3::z())?);
    /// assert_eq!(w.moment().x, 2.0);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    #[must_use]
    pub fn plus(&self, other: &Wrench) -> Wrench {
        Wrench {
            moment: self.moment + other.moment,
            force: self.force + other.force,
        }
    }

    /// The wrench multiplied by a scalar (an intensity).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite factor, [`Error::NonFiniteDerived`] on overflow.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Vector3;
    /// let w = screw_zmp::Wrench::new(Vector3::x(), Vector3::y())?.scaled(-2.0)?;
    /// assert_eq!(w.force().y, -2.0);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn scaled(&self, s: f64) -> Result<Wrench> {
        check_f64("scale", s)?;
        let (moment, force) = (self.moment * s, self.force * s);
        check_overflow_vec("moment", &moment)?;
        check_overflow_vec("force", &force)?;
        Ok(Wrench { moment, force })
    }

    /// Moves the reference point: given `W_Ao_A` and a point `p_AoP_A`, returns `W_P_A`, the same
    /// wrench with its moment taken about P (orientation unchanged):
    ///
    /// ```text
    /// m_P = m_Ao − p_AoP ∧ f,    f unchanged
    /// ```
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite point, [`Error::NonFiniteDerived`] if the moment overflows.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::{Point3, Vector3};
    /// use screw_zmp::Wrench;
    /// let p = Point3::new(0.3, -0.2, 0.0);
    /// let w_p = Wrench::from_force_at_point(&p, &Vector3::new(1.0, 2.0, 30.0))?.shifted_to(&p)?;
    /// approx::assert_abs_diff_eq!(w_p.moment().norm(), 0.0, epsilon = 1e-14);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn shifted_to(&self, p_aop_a: &Point3<f64>) -> Result<Wrench> {
        check_vec("point", &p_aop_a.coords)?;
        let moment = self.moment - p_aop_a.coords.cross(&self.force);
        check_overflow_vec("moment", &moment)?;
        Ok(Wrench {
            moment,
            force: self.force,
        })
    }

    /// Re-expresses a wrench: given `W_Bo_B` and the pose `X_AB`, returns `W_Ao_A` by the dual
    /// (co-adjoint) map `Ad_{X_AB}⁻ᵀ`:
    ///
    /// ```text
    /// f_A = R f_B,   m_A = R m_B + p_AoBo_A ∧ (R f_B)      (R = R_AB)
    /// ```
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite pose, [`Error::NonFiniteDerived`] on overflow.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::{Isometry3, Vector3};
    /// use screw_zmp::Wrench;
    /// let x_ab = Isometry3::translation(1.0, 0.0, 0.0);
    /// let w_a = Wrench::new(Vector3::zeros(), Vector3::z())?.re_expressed(&x_ab)?;
    /// approx::assert_relative_eq!(*w_a.moment(), Vector3::new(0.0, -1.0, 0.0), epsilon = 1e-15);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn re_expressed(&self, x_ab: &Isometry3<f64>) -> Result<Wrench> {
        check_isometry(x_ab)?;
        let r = x_ab.rotation;
        let p = x_ab.translation.vector;
        let force = r * self.force;
        let moment = r * self.moment + p.cross(&force);
        check_overflow_vec("force", &force)?;
        check_overflow_vec("moment", &moment)?;
        Ok(Wrench { moment, force })
    }

    /// The power pairing ⟨W|T⟩ = m·ω + f·v (W), with both expressed in the same frame about the
    /// same point. It is the only product defined on wrenches.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Vector3;
    /// use screw_zmp::{Twist, Wrench};
    /// let w = Wrench::new(Vector3::new(0.0, 0.0, 2.0), Vector3::new(3.0, 0.0, 0.0))?;
    /// let t = Twist::new(Vector3::new(0.0, 0.0, 1.5), Vector3::new(0.5, 0.0, 0.0))?;
    /// approx::assert_relative_eq!(w.power(&t), 2.0 * 1.5 + 3.0 * 0.5, epsilon = 1e-15);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn power(&self, twist: &Twist) -> f64 {
        self.moment.dot(&twist.angular) + self.force.dot(&twist.linear)
    }

    /// The report's angular-first 6-vector (m; f) (also SpaceVecAlg `ForceVec`, Drake
    /// `SpatialForce`: torque first).
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Vector3;
    /// let v = screw_zmp::Wrench::new(Vector3::x(), Vector3::z())?.to_angular_first();
    /// assert_eq!((v[0], v[5]), (1.0, 1.0));
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn to_angular_first(&self) -> Vector6<f64> {
        stack(&self.moment, &self.force)
    }

    /// Builds from an angular-first 6-vector (m; f).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for any non-finite component.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Vector6;
    /// let w = screw_zmp::Wrench::from_angular_first(&Vector6::new(1.0, 0.0, 0.0, 0.0, 0.0, 2.0))?;
    /// assert_eq!((w.moment().x, w.force().z), (1.0, 2.0));
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn from_angular_first(v: &Vector6<f64>) -> Result<Self> {
        let (a, b) = unstack(v);
        Self::new(a, b)
    }

    /// Pinocchio's linear-first 6-vector (f; m) (`pinocchio::Force`).
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Vector3;
    /// let v = screw_zmp::Wrench::new(Vector3::x(), Vector3::z())?.to_linear_first();
    /// assert_eq!((v[2], v[3]), (1.0, 1.0));
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn to_linear_first(&self) -> Vector6<f64> {
        stack(&self.force, &self.moment)
    }

    /// Builds from Pinocchio's linear-first 6-vector (f; m).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for any non-finite component.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Vector6;
    /// let w = screw_zmp::Wrench::from_linear_first(&Vector6::new(0.0, 0.0, 2.0, 1.0, 0.0, 0.0))?;
    /// assert_eq!((w.moment().x, w.force().z), (1.0, 2.0));
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn from_linear_first(v: &Vector6<f64>) -> Result<Self> {
        let (a, b) = unstack(v);
        Self::new(b, a)
    }
}

/// A twist (6D velocity) `T = (ω; v)`: angular velocity ω (rad/s) and the velocity v (m/s) of
/// the body point instantaneously at the origin of the frame it is expressed in (`V_B`).
///
/// Layout angular first (the report's, SpaceVecAlg `MotionVec`, Drake `SpatialVelocity`);
/// Pinocchio's `Motion` is linear first — see [`Twist::to_linear_first`].
///
/// # Examples
/// ```
/// use nalgebra::Vector3;
/// let t = screw_zmp::Twist::new(Vector3::z(), Vector3::zeros())?;
/// assert_eq!(t.angular().z, 1.0);
/// # Ok::<(), screw_zmp::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "TwistRepr")
)]
pub struct Twist {
    angular: Vector3<f64>,
    linear: Vector3<f64>,
}

/// The serialised fields of a [`Twist`], checked by its constructor on deserialisation.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct TwistRepr {
    angular: Vector3<f64>,
    linear: Vector3<f64>,
}

#[cfg(feature = "serde")]
impl TryFrom<TwistRepr> for Twist {
    type Error = Error;
    fn try_from(r: TwistRepr) -> Result<Self> {
        Self::new(r.angular, r.linear)
    }
}

impl Twist {
    /// Builds `T = (ω; v)` (rad/s; m/s).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for any non-finite component.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Vector3;
    /// assert!(screw_zmp::Twist::new(Vector3::z(), Vector3::new(f64::INFINITY, 0.0, 0.0)).is_err());
    /// ```
    pub fn new(angular: Vector3<f64>, linear: Vector3<f64>) -> Result<Self> {
        check_vec("angular", &angular)?;
        check_vec("linear", &linear)?;
        Ok(Self { angular, linear })
    }

    /// Angular velocity ω (rad/s).
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Vector3;
    /// assert_eq!(screw_zmp::Twist::new(Vector3::x(), Vector3::zeros())?.angular().x, 1.0);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn angular(&self) -> &Vector3<f64> {
        &self.angular
    }

    /// Linear velocity v (m/s) of the body point at the frame origin.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Vector3;
    /// assert_eq!(screw_zmp::Twist::new(Vector3::zeros(), Vector3::x())?.linear().x, 1.0);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn linear(&self) -> &Vector3<f64> {
        &self.linear
    }

    /// Re-expresses a twist by the adjoint: given `V_B` and `X_AB`, returns `V_A`:
    ///
    /// ```text
    /// ω_A = R ω_B,   v_A = R v_B + p_AoBo_A ∧ (R ω_B)
    /// ```
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite pose, [`Error::NonFiniteDerived`] on overflow.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::{Isometry3, Vector3};
    /// use screw_zmp::Twist;
    /// // spin about the z axis through Bo = (1, 0, 0): the body point at Ao moves with ω ∧ (Ao − Bo) = −y
    /// let t_a = Twist::new(Vector3::z(), Vector3::zeros())?.re_expressed(&Isometry3::translation(1.0, 0.0, 0.0))?;
    /// approx::assert_relative_eq!(*t_a.linear(), Vector3::new(0.0, -1.0, 0.0), epsilon = 1e-15);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn re_expressed(&self, x_ab: &Isometry3<f64>) -> Result<Twist> {
        check_isometry(x_ab)?;
        let r = x_ab.rotation;
        let p = x_ab.translation.vector;
        let angular = r * self.angular;
        let linear = r * self.linear + p.cross(&angular);
        check_overflow_vec("angular", &angular)?;
        check_overflow_vec("linear", &linear)?;
        Ok(Twist { angular, linear })
    }

    /// The power pairing ⟨W|T⟩ (W); the same number as [`Wrench::power`].
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Vector3;
    /// use screw_zmp::{Twist, Wrench};
    /// let t = Twist::new(Vector3::zeros(), Vector3::x())?;
    /// assert_eq!(t.power(&Wrench::new(Vector3::zeros(), Vector3::x())?), 1.0);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn power(&self, wrench: &Wrench) -> f64 {
        wrench.power(self)
    }

    /// Angular-first 6-vector (ω; v) (report, SpaceVecAlg `MotionVec`, Drake `SpatialVelocity`).
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Vector3;
    /// assert_eq!(screw_zmp::Twist::new(Vector3::x(), Vector3::zeros())?.to_angular_first()[0], 1.0);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn to_angular_first(&self) -> Vector6<f64> {
        stack(&self.angular, &self.linear)
    }

    /// Builds from an angular-first 6-vector (ω; v).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for any non-finite component.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Vector6;
    /// let t = screw_zmp::Twist::from_angular_first(&Vector6::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0))?;
    /// assert_eq!(t.angular().x, 1.0);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn from_angular_first(v: &Vector6<f64>) -> Result<Self> {
        let (a, b) = unstack(v);
        Self::new(a, b)
    }

    /// Pinocchio's linear-first 6-vector (v; ω) (`pinocchio::Motion`).
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Vector3;
    /// assert_eq!(screw_zmp::Twist::new(Vector3::x(), Vector3::zeros())?.to_linear_first()[3], 1.0);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn to_linear_first(&self) -> Vector6<f64> {
        stack(&self.linear, &self.angular)
    }

    /// Builds from Pinocchio's linear-first 6-vector (v; ω).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for any non-finite component.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Vector6;
    /// let t = screw_zmp::Twist::from_linear_first(&Vector6::new(0.0, 0.0, 0.0, 1.0, 0.0, 0.0))?;
    /// assert_eq!(t.angular().x, 1.0);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn from_linear_first(v: &Vector6<f64>) -> Result<Self> {
        let (a, b) = unstack(v);
        Self::new(b, a)
    }
}

/// The 6×6 adjoint matrix of `X_AB` acting on angular-first twists: `V_A = Ad_{X_AB} · V_B`,
///
/// ```text
/// Ad_X = [ R      0 ]
///        [ [p]R   R ]       [p] = skew(p_AoBo_A)
/// ```
///
/// Wrenches transform by [`coadjoint_matrix`] = `Ad_X⁻ᵀ`, so that power is invariant.
///
/// # Examples
/// ```
/// use nalgebra::{Isometry3, Vector3};
/// use screw_zmp::{adjoint_matrix, Twist};
/// let x_ab = Isometry3::new(Vector3::new(0.1, 0.2, 0.3), Vector3::new(0.4, 0.0, -0.2));
/// let t_b = Twist::new(Vector3::new(1.0, 2.0, 3.0), Vector3::new(-1.0, 0.5, 0.0))?;
/// let t_a = t_b.re_expressed(&x_ab)?;
/// approx::assert_relative_eq!(adjoint_matrix(&x_ab) * t_b.to_angular_first(), t_a.to_angular_first(), epsilon = 1e-14);
/// # Ok::<(), screw_zmp::Error>(())
/// ```
pub fn adjoint_matrix(x_ab: &Isometry3<f64>) -> Matrix6<f64> {
    let r = x_ab.rotation.to_rotation_matrix().into_inner();
    let pr = skew(&x_ab.translation.vector) * r;
    let mut ad = Matrix6::zeros();
    ad.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
    ad.fixed_view_mut::<3, 3>(3, 3).copy_from(&r);
    ad.fixed_view_mut::<3, 3>(3, 0).copy_from(&pr);
    ad
}

/// The 6×6 dual map of `X_AB` on angular-first wrenches: `W_Ao_A = Ad_{X_AB}⁻ᵀ · W_Bo_B`,
///
/// ```text
/// Ad_X⁻ᵀ = [ R   [p]R ]
///          [ 0    R   ]
/// ```
///
/// # Examples
/// ```
/// use nalgebra::{Isometry3, Vector3};
/// use screw_zmp::{adjoint_matrix, coadjoint_matrix};
/// let x = Isometry3::new(Vector3::new(0.1, 0.2, 0.3), Vector3::new(0.4, 0.0, -0.2));
/// let should_be_identity = coadjoint_matrix(&x).transpose() * adjoint_matrix(&x);
/// approx::assert_relative_eq!(should_be_identity, nalgebra::Matrix6::identity(), epsilon = 1e-14);
/// ```
pub fn coadjoint_matrix(x_ab: &Isometry3<f64>) -> Matrix6<f64> {
    let r = x_ab.rotation.to_rotation_matrix().into_inner();
    let pr = skew(&x_ab.translation.vector) * r;
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(&r);
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(&pr);
    m
}

/// The skew-symmetric cross-product matrix: `skew(a) · b = a ∧ b`.
fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

fn stack(a: &Vector3<f64>, b: &Vector3<f64>) -> Vector6<f64> {
    Vector6::new(a.x, a.y, a.z, b.x, b.y, b.z)
}

fn unstack(v: &Vector6<f64>) -> (Vector3<f64>, Vector3<f64>) {
    (
        Vector3::new(v[0], v[1], v[2]),
        Vector3::new(v[3], v[4], v[5]),
    )
}

/// Checks that a pose is finite (rotation quaternion and translation).
pub(crate) fn check_isometry(x: &Isometry3<f64>) -> Result<()> {
    check_vec("translation", &x.translation.vector)?;
    for &q in x.rotation.coords.iter() {
        check_f64("rotation", q)?;
    }
    Ok(())
}
