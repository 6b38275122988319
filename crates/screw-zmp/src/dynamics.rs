//! The ZMP from the dynamics: the "group 1" definitions of report §6.2 (gravity and inertia
//! forces), completed with the external disturbance the report says they leave out.
//!
//! Newton–Euler for the whole robot (mass m, centre of mass C, rate of angular momentum about C
//! `ḣ_C`), all in frame A, wrenches about Ao:
//!
//! ```text
//! W_grf + W_gravity + W_dist = (ḣ_C + c ∧ m a_C ; m a_C)            c = p_AoC_A
//! W_gravity = (c ∧ m g ; m g)
//! ⇒ W_grf = −W_gi − W_dist,      W_gi = (c ∧ m (g − a_C) − ḣ_C ; m (g − a_C))
//! ```
//!
//! `W_gi` is the gravity-plus-inertia wrench of the group-1 definitions ("the net moment of the
//! inertial forces and the gravity forces has no component along the horizontal axes"). The ZMP
//! of `−(W_gi + W_dist)` is the ZMP of the ground reaction; dropping `W_dist`, as the quoted
//! definitions do, moves the point.

use nalgebra::{Point3, Vector3};

use crate::error::{Error, Result, check_f64, check_overflow_vec, check_vec};
use crate::spatial::Wrench;
use crate::zmp::{GroundPlane, Zmp, ZmpOptions, zmp_on_plane};

/// Standard gravity g₀ = 9.806 65 m/s² (exact by definition: 3rd CGPM, 1901), the default of
/// [`CentroidalMotion::gravity_down_z`]. The workspace has one value of g, `phs_core`'s
/// `STANDARD_GRAVITY`; this crate depends on no workspace crate, so it defines the constant
/// itself, and a workspace test checks that both are the same `f64`.
pub const STANDARD_GRAVITY: f64 = 9.806_65;

/// The centroidal motion of a robot at one instant (all in frame A): what the group-1 ZMP
/// definitions need.
///
/// # Examples
/// ```
/// use nalgebra::{Point3, Vector3};
/// use screw_zmp::CentroidalMotion;
/// // 60 kg standing still, CoM 0.9 m above the origin, gravity −z
/// let b = CentroidalMotion::new(60.0, Point3::new(0.0, 0.0, 0.9), Vector3::zeros(), Vector3::zeros(), CentroidalMotion::gravity_down_z())?;
/// approx::assert_relative_eq!(b.gravity_inertia_wrench()?.force().z, -60.0 * screw_zmp::STANDARD_GRAVITY, epsilon = 1e-12);
/// # Ok::<(), screw_zmp::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "CentroidalMotionRepr")
)]
pub struct CentroidalMotion {
    mass: f64,
    com: Point3<f64>,
    com_acceleration: Vector3<f64>,
    angular_momentum_rate: Vector3<f64>,
    gravity: Vector3<f64>,
}

/// The serialised fields of a [`CentroidalMotion`], checked by its constructor on deserialisation.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct CentroidalMotionRepr {
    mass: f64,
    com: Point3<f64>,
    com_acceleration: Vector3<f64>,
    angular_momentum_rate: Vector3<f64>,
    gravity: Vector3<f64>,
}

#[cfg(feature = "serde")]
impl TryFrom<CentroidalMotionRepr> for CentroidalMotion {
    type Error = Error;
    fn try_from(r: CentroidalMotionRepr) -> Result<Self> {
        Self::new(
            r.mass,
            r.com,
            r.com_acceleration,
            r.angular_momentum_rate,
            r.gravity,
        )
    }
}

impl CentroidalMotion {
    /// Total mass `mass` (kg), centre of mass `com = p_AoC_A` (m), its acceleration `a_C`
    /// (m/s²), the rate of angular momentum about the centre of mass `ḣ_C` (N·m) and the
    /// gravitational acceleration `g` (m/s², e.g. [`CentroidalMotion::gravity_down_z`]).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for non-finite input, [`Error::NonPositive`] for mass ≤ 0.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::{Point3, Vector3};
    /// use screw_zmp::CentroidalMotion;
    /// let g = CentroidalMotion::gravity_down_z();
    /// assert!(CentroidalMotion::new(0.0, Point3::origin(), Vector3::zeros(), Vector3::zeros(), g).is_err());
    /// ```
    pub fn new(
        mass: f64,
        com: Point3<f64>,
        com_acceleration: Vector3<f64>,
        angular_momentum_rate: Vector3<f64>,
        gravity: Vector3<f64>,
    ) -> Result<Self> {
        check_f64("mass", mass)?;
        if mass <= 0.0 {
            return Err(Error::NonPositive {
                name: "mass",
                value: mass,
            });
        }
        check_vec("com", &com.coords)?;
        check_vec("com_acceleration", &com_acceleration)?;
        check_vec("angular_momentum_rate", &angular_momentum_rate)?;
        check_vec("gravity", &gravity)?;
        Ok(Self {
            mass,
            com,
            com_acceleration,
            angular_momentum_rate,
            gravity,
        })
    }

    /// `g = (0, 0, −g₀)` with [`STANDARD_GRAVITY`] (m/s²).
    ///
    /// # Examples
    /// ```
    /// assert_eq!(screw_zmp::CentroidalMotion::gravity_down_z().z, -screw_zmp::STANDARD_GRAVITY);
    /// ```
    pub fn gravity_down_z() -> Vector3<f64> {
        Vector3::new(0.0, 0.0, -STANDARD_GRAVITY)
    }

    /// The gravity-plus-inertia wrench about Ao,
    /// `W_gi = (c ∧ m (g − a_C) − ḣ_C ; m (g − a_C))`.
    ///
    /// # Errors
    /// [`Error::NonFiniteDerived`] on overflow.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::{Point3, Vector3};
    /// use screw_zmp::CentroidalMotion;
    /// let b = CentroidalMotion::new(2.0, Point3::new(1.0, 0.0, 0.0), Vector3::zeros(), Vector3::zeros(), Vector3::new(0.0, 0.0, -10.0))?;
    /// assert_eq!(b.gravity_inertia_wrench()?.moment().y, 20.0);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn gravity_inertia_wrench(&self) -> Result<Wrench> {
        let f = (self.gravity - self.com_acceleration) * self.mass;
        let m = self.com.coords.cross(&f) - self.angular_momentum_rate;
        check_overflow_vec("gravity-inertia force", &f)?;
        check_overflow_vec("gravity-inertia moment", &m)?;
        Wrench::new(m, f)
    }

    /// The ground reaction wrench the motion requires, `W_grf = −W_gi − W_dist`, with the
    /// disturbance `W_dist` about Ao in A (`Wrench::zero()` for none).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite disturbance, [`Error::NonFiniteDerived`] on overflow.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::{Point3, Vector3};
    /// use screw_zmp::{CentroidalMotion, Wrench};
    /// let b = CentroidalMotion::new(1.0, Point3::origin(), Vector3::zeros(), Vector3::zeros(), Vector3::new(0.0, 0.0, -10.0))?;
    /// assert_eq!(b.ground_reaction(&Wrench::zero())?.force().z, 10.0);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn ground_reaction(&self, disturbance: &Wrench) -> Result<Wrench> {
        check_vec("disturbance moment", disturbance.moment())?;
        check_vec("disturbance force", disturbance.force())?;
        let gi = self.gravity_inertia_wrench()?;
        let m = -(gi.moment() + disturbance.moment());
        let f = -(gi.force() + disturbance.force());
        check_overflow_vec("ground reaction moment", &m)?;
        check_overflow_vec("ground reaction force", &f)?;
        Wrench::new(m, f)
    }

    /// The ZMP from the dynamics (group-1 definition including the disturbance): the point of
    /// `plane` where the moment of gravity, inertia and disturbance forces has no tangential
    /// component. Equal to the ZMP of the ground reaction wrench.
    ///
    /// # Errors
    /// As [`zmp_on_plane`] (e.g. a body in free fall has no normal force).
    ///
    /// # Examples
    /// ```
    /// use nalgebra::{Point3, Vector3};
    /// use screw_zmp::{CentroidalMotion, GroundPlane, Wrench, ZmpOptions};
    /// // standing still: the ZMP is below the centre of mass; a 50 N push at 1.2 m moves it by 1.2·50/(m g)
    /// let b = CentroidalMotion::new(60.0, Point3::new(0.02, 0.0, 0.9), Vector3::zeros(), Vector3::zeros(), CentroidalMotion::gravity_down_z())?;
    /// let g = GroundPlane::horizontal();
    /// let still = b.zmp(&Wrench::zero(), &g, &ZmpOptions::default())?;
    /// approx::assert_relative_eq!(still.point.x, 0.02, epsilon = 1e-15);
    /// let push = Wrench::from_force_at_point(&Point3::new(0.0, 0.0, 1.2), &Vector3::new(50.0, 0.0, 0.0))?;
    /// let pushed = b.zmp(&push, &g, &ZmpOptions::default())?;
    /// approx::assert_relative_eq!(pushed.point.x - 0.02, 1.2 * 50.0 / (60.0 * screw_zmp::STANDARD_GRAVITY), epsilon = 1e-14);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn zmp(&self, disturbance: &Wrench, plane: &GroundPlane, opts: &ZmpOptions) -> Result<Zmp> {
        zmp_on_plane(&self.ground_reaction(disturbance)?, plane, opts)
    }

    /// Total mass (kg).
    ///
    /// # Examples
    /// ```
    /// use nalgebra::{Point3, Vector3};
    /// let b = screw_zmp::CentroidalMotion::new(3.0, Point3::origin(), Vector3::zeros(), Vector3::zeros(), Vector3::zeros())?;
    /// assert_eq!(b.mass(), 3.0);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// Centre of mass `p_AoC_A` (m).
    ///
    /// # Examples
    /// ```
    /// use nalgebra::{Point3, Vector3};
    /// let b = screw_zmp::CentroidalMotion::new(3.0, Point3::new(0.0, 0.0, 1.0), Vector3::zeros(), Vector3::zeros(), Vector3::zeros())?;
    /// assert_eq!(b.com().z, 1.0);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn com(&self) -> &Point3<f64> {
        &self.com
    }
}
