//! The Zero-Moment Point from the ground reaction wrench (report §6.5–6.6).
//!
//! Three ways to the same point, which the tests show to agree to round-off:
//!
//! ```text
//! explicit, ground frame G (6.19):   ᴳz = ( −m_y / f_z,  m_x / f_z,  0 )
//! any plane (point Q, unit normal n): z = Q + n ∧ m_Q / (n · f)        m_Q = moment about Q
//! geometric (§6.5):                   z = P + l,   l = λ (f_n ∧ f) / |f|²,   |l| = |λ| tan θ
//! ```
//!
//! with P the intersection of the wrench axis (Δ) with the plane, λ the pitch, θ the angle
//! between the normal and f, and f_n the force of the wrench W_n of the Theorem 2
//! decomposition at P (see [`ZmpConstruction`]). The moment that remains at the ZMP is normal
//! to the plane, `m_Z = λ f_n` (6.15).

use nalgebra::{Isometry3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};

use crate::decompose::{GEOMETRIC_TOLERANCE, theorem2_same_pitch};
use crate::error::{Error, Result, check_f64, check_overflow, check_overflow_vec, check_vec};
use crate::screw::{Line, Pitch, Screw, WrenchOnScrew};
use crate::spatial::{UnitAxis, Wrench, check_isometry};

/// Default of [`ZmpOptions::min_normal_force`]: 1 µN. Far below any contact force of a walking
/// robot, far above the round-off of the normal force of a parallel-to-plane wrench of kN size.
pub const DEFAULT_MIN_NORMAL_FORCE: f64 = 1e-6;

/// Options of the ZMP computations.
///
/// # Examples
/// ```
/// use screw_zmp::ZmpOptions;
/// assert_eq!(ZmpOptions::default().min_normal_force(), screw_zmp::DEFAULT_MIN_NORMAL_FORCE);
/// assert!(ZmpOptions::new(f64::NAN).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "ZmpOptionsRepr")
)]
pub struct ZmpOptions {
    min_normal_force: f64,
}

/// The serialised fields of a [`ZmpOptions`], checked by its constructor on deserialisation.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct ZmpOptionsRepr {
    min_normal_force: f64,
}

#[cfg(feature = "serde")]
impl TryFrom<ZmpOptionsRepr> for ZmpOptions {
    type Error = Error;
    fn try_from(r: ZmpOptionsRepr) -> Result<Self> {
        Self::new(r.min_normal_force)
    }
}

impl Default for ZmpOptions {
    /// `min_normal_force = DEFAULT_MIN_NORMAL_FORCE` (1 µN).
    fn default() -> Self {
        Self {
            min_normal_force: DEFAULT_MIN_NORMAL_FORCE,
        }
    }
}

impl ZmpOptions {
    /// Options with the smallest accepted normal force `n·f` (N). A wrench whose normal force
    /// is below it (a pulling, negative one included when the threshold is ≥ 0) gives
    /// [`Error::NormalForceBelowThreshold`] (report Remark 6.5.1: without a normal force the
    /// ZMP does not exist).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite threshold.
    ///
    /// # Examples
    /// ```
    /// let o = screw_zmp::ZmpOptions::new(5.0)?;
    /// assert_eq!(o.min_normal_force(), 5.0);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn new(min_normal_force: f64) -> Result<Self> {
        check_f64("min_normal_force", min_normal_force)?;
        Ok(Self { min_normal_force })
    }

    /// The threshold on the normal force (N).
    ///
    /// # Examples
    /// ```
    /// assert_eq!(screw_zmp::ZmpOptions::new(2.0)?.min_normal_force(), 2.0);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn min_normal_force(&self) -> f64 {
        self.min_normal_force
    }
}

/// A flat ground plane `{ x : (x − Q) · n = 0 }` expressed in some frame A: a point `Q = p_AoQ_A`
/// (m) and the unit normal `n` pointing out of the ground (into the foot). Any orientation is
/// allowed (report Remark 6.5.4).
///
/// # Examples
/// ```
/// use nalgebra::{Point3, Vector3};
/// use screw_zmp::{GroundPlane, UnitAxis};
/// let g = GroundPlane::new(Point3::new(0.0, 0.0, 0.1), UnitAxis::new(Vector3::new(0.0, 0.1, 1.0))?)?;
/// approx::assert_abs_diff_eq!(g.signed_distance(&g.project(&Point3::new(1.0, 2.0, 3.0))), 0.0, epsilon = 1e-15);
/// # Ok::<(), screw_zmp::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "GroundPlaneRepr")
)]
pub struct GroundPlane {
    point: Point3<f64>,
    normal: UnitAxis,
}

/// The serialised fields of a [`GroundPlane`], checked by its constructor on deserialisation.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct GroundPlaneRepr {
    point: Point3<f64>,
    normal: UnitAxis,
}

#[cfg(feature = "serde")]
impl TryFrom<GroundPlaneRepr> for GroundPlane {
    type Error = Error;
    fn try_from(r: GroundPlaneRepr) -> Result<Self> {
        Self::new(r.point, r.normal)
    }
}

impl GroundPlane {
    /// The plane through `point` (m) with unit `normal`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite point.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Point3;
    /// assert!(screw_zmp::GroundPlane::new(Point3::new(f64::NAN, 0.0, 0.0), screw_zmp::UnitAxis::z()).is_err());
    /// ```
    pub fn new(point: Point3<f64>, normal: UnitAxis) -> Result<Self> {
        check_vec("plane point", &point.coords)?;
        Ok(Self { point, normal })
    }

    /// The horizontal plane z = 0 with normal +z.
    ///
    /// # Examples
    /// ```
    /// assert_eq!(screw_zmp::GroundPlane::horizontal().normal(), screw_zmp::UnitAxis::z());
    /// ```
    pub fn horizontal() -> Self {
        Self {
            point: Point3::origin(),
            normal: UnitAxis::z(),
        }
    }

    /// The xy-plane of a ground frame G with pose `X_AG`: Q = origin of G, n = z axis of G
    /// (the frame Ψ₀ of report §6.6).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite pose.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::{Isometry3, Vector3};
    /// let x_ag = Isometry3::new(Vector3::new(1.0, 0.0, 0.0), Vector3::new(0.2, 0.0, 0.0));
    /// let g = screw_zmp::GroundPlane::from_pose(&x_ag)?;
    /// approx::assert_relative_eq!(g.normal().into_inner(), x_ag.rotation * Vector3::z(), epsilon = 1e-15);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn from_pose(x_ag: &Isometry3<f64>) -> Result<Self> {
        check_isometry(x_ag)?;
        let normal = UnitAxis::new(x_ag.rotation * Vector3::z())?;
        Self::new(Point3::from(x_ag.translation.vector), normal)
    }

    /// The stored point Q of the plane (m).
    ///
    /// # Examples
    /// ```
    /// assert_eq!(screw_zmp::GroundPlane::horizontal().point().z, 0.0);
    /// ```
    pub fn point(&self) -> &Point3<f64> {
        &self.point
    }

    /// The unit normal n (out of the ground).
    ///
    /// # Examples
    /// ```
    /// assert_eq!(screw_zmp::GroundPlane::horizontal().normal().into_inner().z, 1.0);
    /// ```
    pub fn normal(&self) -> UnitAxis {
        self.normal
    }

    /// Signed distance (m) of `q` from the plane, positive on the side n points to.
    ///
    /// # Examples
    /// ```
    /// let d = screw_zmp::GroundPlane::horizontal().signed_distance(&nalgebra::Point3::new(3.0, 1.0, -0.5));
    /// assert_eq!(d, -0.5);
    /// ```
    pub fn signed_distance(&self, q: &Point3<f64>) -> f64 {
        (q - self.point).dot(self.normal.as_vector())
    }

    /// The orthogonal projection of `q` onto the plane (m).
    ///
    /// # Examples
    /// ```
    /// let p = screw_zmp::GroundPlane::horizontal().project(&nalgebra::Point3::new(3.0, 1.0, -0.5));
    /// assert_eq!(p, nalgebra::Point3::new(3.0, 1.0, 0.0));
    /// ```
    pub fn project(&self, q: &Point3<f64>) -> Point3<f64> {
        q - self.normal.as_vector() * self.signed_distance(q)
    }

    /// The plane after the rigid motion `X_BA` (given in A, returned in B): Q ↦ X·Q, n ↦ R·n.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite pose, [`Error::NonFiniteDerived`] on overflow.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::{Isometry3, Vector3};
    /// let g = screw_zmp::GroundPlane::horizontal().transformed(&Isometry3::translation(0.0, 0.0, 2.0))?;
    /// assert_eq!(g.point().z, 2.0);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn transformed(&self, x_ba: &Isometry3<f64>) -> Result<GroundPlane> {
        check_isometry(x_ba)?;
        let point = x_ba * self.point;
        check_overflow_vec("plane point", &point.coords)?;
        let normal = UnitAxis::new(x_ba.rotation * self.normal.into_inner())?;
        Ok(GroundPlane { point, normal })
    }

    /// A right-handed orthonormal tangent basis (e₁, e₂) with e₁ ∧ e₂ = n, chosen
    /// deterministically (e₁ ⟂ the coordinate axis least aligned with n).
    ///
    /// # Examples
    /// ```
    /// let (e1, e2) = screw_zmp::GroundPlane::horizontal().tangent_basis();
    /// approx::assert_relative_eq!(e1.cross(&e2), nalgebra::Vector3::z(), epsilon = 1e-15);
    /// ```
    pub fn tangent_basis(&self) -> (Vector3<f64>, Vector3<f64>) {
        let n = self.normal.into_inner();
        let a = n.abs();
        let helper = if a.x <= a.y && a.x <= a.z {
            Vector3::x()
        } else if a.y <= a.z {
            Vector3::y()
        } else {
            Vector3::z()
        };
        let e2 = n.cross(&helper).normalize();
        let e1 = e2.cross(&n);
        (e1, e2)
    }

    /// The pose `X_AG` of a ground frame G: origin Q, z axis n, x and y the
    /// [`GroundPlane::tangent_basis`]. The inverse of [`GroundPlane::from_pose`] up to a rotation
    /// about n.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::{Point3, Vector3};
    /// use screw_zmp::{GroundPlane, UnitAxis};
    /// let g = GroundPlane::new(Point3::new(0.0, 0.0, 1.0), UnitAxis::new(Vector3::new(1.0, 0.0, 1.0))?)?;
    /// let back = GroundPlane::from_pose(&g.ground_frame())?;
    /// approx::assert_relative_eq!(back.normal().into_inner(), g.normal().into_inner(), epsilon = 1e-15);
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn ground_frame(&self) -> Isometry3<f64> {
        let (e1, e2) = self.tangent_basis();
        let r = Rotation3::from_basis_unchecked(&[e1, e2, self.normal.into_inner()]);
        Isometry3::from_parts(
            Translation3::from(self.point.coords),
            UnitQuaternion::from_rotation_matrix(&r),
        )
    }
}

/// A ZMP: the point of the plane about which the moment of the wrench has no tangential
/// component.
///
/// # Examples
/// ```
/// use nalgebra::{Point3, Vector3};
/// use screw_zmp::{zmp_on_plane, GroundPlane, Wrench, ZmpOptions};
/// let w = Wrench::from_force_at_point(&Point3::new(0.1, 0.05, 0.0), &Vector3::new(3.0, 0.0, 600.0))?;
/// let z = zmp_on_plane(&w, &GroundPlane::horizontal(), &ZmpOptions::default())?;
/// approx::assert_relative_eq!(z.point, Point3::new(0.1, 0.05, 0.0), epsilon = 1e-14);
/// approx::assert_relative_eq!(z.normal_force, 600.0, epsilon = 1e-12);
/// # Ok::<(), screw_zmp::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Zmp {
    /// The ZMP `p_AoZ_A` (m), on the plane.
    pub point: Point3<f64>,
    /// The normal force n·f (N), > the threshold of [`ZmpOptions`].
    pub normal_force: f64,
    /// The residual moment about the ZMP along the normal, `m_Z · n` (N·m); the tangential
    /// part of `m_Z` is zero.
    pub normal_moment: f64,
}

/// Checks the normal force of `w` on `plane` (report Remark 6.5.1), returning `(n·f, |f|)`.
fn checked_normal_force(w: &Wrench, n: &Vector3<f64>, opts: &ZmpOptions) -> Result<(f64, f64)> {
    check_vec("moment", w.moment())?;
    check_vec("force", w.force())?;
    let f = w.force();
    let fs = f.amax();
    if fs == 0.0 {
        return Err(match w.moment().amax() {
            0.0 => Error::ZeroWrench,
            _ => Error::PureMoment {
                moment_norm: w.moment().norm(),
            },
        });
    }
    let force_norm = (f / fs).norm() * fs;
    check_overflow("force norm", force_norm)?;
    let normal_force = n.dot(f);
    check_overflow("normal force", normal_force)?;
    if normal_force.abs() <= GEOMETRIC_TOLERANCE * force_norm {
        return Err(Error::AxisParallelToPlane {
            normal_force,
            force_norm,
        });
    }
    if normal_force < opts.min_normal_force {
        return Err(Error::NormalForceBelowThreshold {
            normal_force,
            threshold: opts.min_normal_force,
        });
    }
    Ok((normal_force, force_norm))
}

/// The explicit expression (6.19): the ZMP from the ground reaction wrench `W_Go_G` expressed
/// in a ground frame G whose xy-plane is the ground and whose z axis points out of it:
///
/// ```text
/// ᴳz = ( −ᴳm_y / ᴳf_z,  ᴳm_x / ᴳf_z,  0 ),     normal moment  m_z − (z_x f_y − z_y f_x)
/// ```
///
/// # Errors
/// [`Error::AxisParallelToPlane`] when f_z ≈ 0 (|f_z| ≤ [`GEOMETRIC_TOLERANCE`] |f|),
/// [`Error::NormalForceBelowThreshold`] when f_z < the threshold, [`Error::PureMoment`] /
/// [`Error::ZeroWrench`] when f = 0, [`Error::NonFinite`], [`Error::NonFiniteDerived`].
///
/// # Examples
/// ```
/// use nalgebra::Vector3;
/// use screw_zmp::{zmp_ground_frame, Wrench, ZmpOptions};
/// // 700 N up, moments (m_x, m_y) = (14, −35) N·m about the frame origin
/// let w = Wrench::new(Vector3::new(14.0, -35.0, 1.0), Vector3::new(10.0, -5.0, 700.0))?;
/// let z = zmp_ground_frame(&w, &ZmpOptions::default())?;
/// approx::assert_relative_eq!(z.point.x, 0.05, epsilon = 1e-15);
/// approx::assert_relative_eq!(z.point.y, 0.02, epsilon = 1e-15);
/// # Ok::<(), screw_zmp::Error>(())
/// ```
pub fn zmp_ground_frame(w_go_g: &Wrench, opts: &ZmpOptions) -> Result<Zmp> {
    let (normal_force, _) = checked_normal_force(w_go_g, &Vector3::z(), opts)?;
    let m = w_go_g.moment();
    let f = w_go_g.force();
    let zx = -m.y / f.z;
    let zy = m.x / f.z;
    check_overflow("zmp", zx)?;
    check_overflow("zmp", zy)?;
    let normal_moment = m.z - (zx * f.y - zy * f.x);
    check_overflow("normal moment", normal_moment)?;
    Ok(Zmp {
        point: Point3::new(zx, zy, 0.0),
        normal_force,
        normal_moment,
    })
}

/// The ZMP on an arbitrary plane (point Q, unit normal n; no horizontal assumption, report
/// Remark 6.5.4), from `W_Ao_A` and the plane, both in frame A. Derivation: at z = Q + d with
/// d · n = 0 the moment is `m_Q − d ∧ f`; it is normal iff `n ∧ (m_Q − d ∧ f) = 0`, and
/// `n ∧ (d ∧ f) = d (n·f)`, so
///
/// ```text
/// z = Q + n ∧ m_Q / (n · f),     m_Q = m_Ao − Q ∧ f
/// ```
///
/// which is (6.19) for Q = 0, n = e_z.
///
/// # Errors
/// As [`zmp_ground_frame`], with n·f in place of f_z.
///
/// # Examples
/// ```
/// use nalgebra::{Point3, Vector3};
/// use screw_zmp::{zmp_on_plane, GroundPlane, UnitAxis, Wrench, ZmpOptions};
/// // a 20° slope; a force applied at a point of the slope has its ZMP there
/// let n = UnitAxis::new(Vector3::new(20f64.to_radians().sin(), 0.0, 20f64.to_radians().cos()))?;
/// let plane = GroundPlane::new(Point3::origin(), n)?;
/// let c = plane.project(&Point3::new(0.3, 0.1, 0.0));
/// let w = Wrench::from_force_at_point(&c, &Vector3::new(30.0, 0.0, 500.0))?;
/// let z = zmp_on_plane(&w, &plane, &ZmpOptions::default())?;
/// approx::assert_relative_eq!(z.point, c, epsilon = 1e-14);
/// # Ok::<(), screw_zmp::Error>(())
/// ```
pub fn zmp_on_plane(w_ao_a: &Wrench, plane: &GroundPlane, opts: &ZmpOptions) -> Result<Zmp> {
    let n = plane.normal().into_inner();
    let (normal_force, _) = checked_normal_force(w_ao_a, &n, opts)?;
    let m_q = w_ao_a.shifted_to(plane.point())?;
    let d = n.cross(m_q.moment()) / normal_force;
    check_overflow_vec("zmp", &d)?;
    let point = plane.point() + d;
    check_overflow_vec("zmp", &point.coords)?;
    let normal_moment = (m_q.moment() - d.cross(w_ao_a.force())).dot(&n);
    check_overflow("normal moment", normal_moment)?;
    Ok(Zmp {
        point,
        normal_force,
        normal_moment,
    })
}

/// The geometric construction of report §6.5, step by step, with every intermediate quantity
/// (enough to draw Figure 6.6). All vectors are expressed in the frame A of the wrench and the
/// plane; wrenches are about the origin Ao.
///
/// ```text
/// 1. P = (Δ) ∩ plane:           P = r₀ + ω (Q − r₀)·n / (ω·n)
/// 2. Theorem 2 at P, pitch λ:   W = W_n + W_⊥,  f_n ∥ n,  f_⊥ ⟂ f,  f_n = |f|²/(n·f) n
/// 3. l ⟂ plane(W, W_n):         l = λ (|f_⊥|/|f|) (f_n ∧ f)/|f_n ∧ f| = λ (f_n ∧ f)/|f|²
/// 4. ZMP z = P + l;             residual moment at z: m_n = λ f_n  (normal to the plane)
/// ```
///
/// For λ < 0 the signed length λ|f_⊥|/|f| is negative: l points against f_n ∧ f (the report
/// calls λ|f_⊥|/|f| the magnitude, see the errata).
///
/// # Examples
/// ```
/// use nalgebra::{Point3, Vector3};
/// use screw_zmp::{zmp_on_plane, GroundPlane, Wrench, ZmpConstruction, ZmpOptions};
/// let w = Wrench::new(Vector3::new(12.0, -30.0, 4.0), Vector3::new(40.0, -15.0, 650.0))?;
/// let plane = GroundPlane::horizontal();
/// let c = ZmpConstruction::new(&w, &plane, &ZmpOptions::default())?;
/// let z = zmp_on_plane(&w, &plane, &ZmpOptions::default())?;
/// approx::assert_relative_eq!(c.zmp.point, z.point, epsilon = 1e-12);
/// approx::assert_relative_eq!(c.l.norm(), c.pitch.abs() * c.theta.tan(), epsilon = 1e-12);
/// # Ok::<(), screw_zmp::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ZmpConstruction {
    /// The screw of the wrench (Poinsot) and its intensity v = |f|.
    pub screw: WrenchOnScrew,
    /// Its pitch λ (m).
    pub pitch: f64,
    /// Step 1: P, the intersection of the wrench axis with the plane (m).
    pub p: Point3<f64>,
    /// θ (rad): the angle between the normal n and f (Remark 6.5.2); in [0, π/2) for a pushing
    /// normal force (a negative threshold in [`ZmpOptions`] admits θ > π/2).
    pub theta: f64,
    /// Step 2: W_n, the Theorem 2 component on the normal through P (pitch λ).
    pub w_n: Wrench,
    /// Step 2: W_⊥, the Theorem 2 component through P perpendicular to f (pitch λ); zero when
    /// f ∥ n.
    pub w_perp: Wrench,
    /// f_n (N), the force of W_n.
    pub f_n: Vector3<f64>,
    /// f_⊥ (N), the force of W_⊥ (f_n + f_⊥ = f).
    pub f_perp: Vector3<f64>,
    /// Step 3: the vector l from P to the ZMP (m).
    pub l: Vector3<f64>,
    /// Step 4: the ZMP z = P + l, its normal force and normal moment.
    pub zmp: Zmp,
}

impl ZmpConstruction {
    /// Runs the construction of §6.5 for the wrench `W_Ao_A` on `plane` (in A).
    ///
    /// # Errors
    /// The normal-force errors of [`zmp_on_plane`] (Remark 6.5.1: axis parallel to the plane,
    /// normal force below the threshold, pure moment); [`Error::Decomposition`] if the Theorem 2
    /// step fails its own checks (only for extreme inputs, e.g. P at 10¹² m); [`Error::NonFiniteDerived`].
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Vector3;
    /// use screw_zmp::{Error, GroundPlane, Wrench, ZmpConstruction, ZmpOptions};
    /// let w = Wrench::new(Vector3::zeros(), Vector3::new(10.0, 0.0, 0.0))?; // horizontal force
    /// let e = ZmpConstruction::new(&w, &GroundPlane::horizontal(), &ZmpOptions::default());
    /// assert!(matches!(e, Err(Error::AxisParallelToPlane { .. })));
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn new(w_ao_a: &Wrench, plane: &GroundPlane, opts: &ZmpOptions) -> Result<Self> {
        let n = plane.normal().into_inner();
        let (normal_force, force_norm) = checked_normal_force(w_ao_a, &n, opts)?;
        let screw = w_ao_a.screw_form()?;
        let Pitch::Finite(pitch) = screw.screw.pitch() else {
            return Err(Error::PureMoment {
                moment_norm: w_ao_a.moment().norm(),
            });
        };
        let axis = screw.screw.axis();
        let omega = axis.direction().into_inner();
        let r0 = *axis.point();
        // Step 1: P on (Δ) and on the plane.
        let alpha = (plane.point() - r0).dot(&n) / omega.dot(&n);
        let p = r0 + omega * alpha;
        check_overflow_vec("P", &p.coords)?;
        let f = *w_ao_a.force();
        let theta = f.cross(&n).norm().atan2(normal_force);
        // Step 2: Theorem 2 at P. The normal component's force is fixed by f_⊥ ⟂ f:
        // f · f_n = |f|², f_n ∥ n.
        let f_n_expected = n * (force_norm / normal_force * force_norm);
        let f_perp_expected = f - f_n_expected;
        check_overflow_vec("f_n", &f_n_expected)?;
        let (w_n, w_perp) = if f_perp_expected.norm() <= GEOMETRIC_TOLERANCE * force_norm {
            (*w_ao_a, Wrench::zero())
        } else {
            let axis_n = Line::new(p, plane.normal())?;
            let axis_perp = Line::new(p, UnitAxis::new(f_perp_expected)?)?;
            let s_n = Screw::new(axis_n, Pitch::Finite(pitch))?;
            let s_perp = Screw::new(axis_perp, Pitch::Finite(pitch))?;
            let d = theorem2_same_pitch(w_ao_a, &s_n, &s_perp)?;
            (d.components[0], d.components[1])
        };
        let f_n = *w_n.force();
        let f_perp = *w_perp.force();
        // Step 3: l ⟂ plane(W, W_n), signed length λ|f_⊥|/|f|, right-hand rule W_n → W.
        let c = f_n.cross(&f);
        let cn = c.norm();
        let l = if cn == 0.0 || f_perp.norm() == 0.0 {
            Vector3::zeros()
        } else {
            c / cn * (pitch * f_perp.norm() / force_norm)
        };
        check_overflow_vec("l", &l)?;
        // Step 4.
        let point = p + l;
        check_overflow_vec("zmp", &point.coords)?;
        let normal_moment = pitch * f_n.dot(&n);
        check_overflow("normal moment", normal_moment)?;
        Ok(Self {
            screw,
            pitch,
            p,
            theta,
            w_n,
            w_perp,
            f_n,
            f_perp,
            l,
            zmp: Zmp {
                point,
                normal_force,
                normal_moment,
            },
        })
    }

    /// The small-angle approximation of Remark 6.5.2, `|l| ≈ |λ| θ` (m), against the exact
    /// `|l| = |λ| tan θ`.
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Vector3;
    /// use screw_zmp::{GroundPlane, Wrench, ZmpConstruction, ZmpOptions};
    /// let w = Wrench::new(Vector3::new(0.5, 0.0, 7.0), Vector3::new(10.0, 0.0, 100.0))?;
    /// let c = ZmpConstruction::new(&w, &GroundPlane::horizontal(), &ZmpOptions::default())?;
    /// let rel = (c.l.norm() - c.l_small_angle()) / c.l.norm();
    /// assert!(rel > 0.0 && rel < 0.004); // θ ≈ 5.7°: tan θ − θ ≈ θ³/3
    /// # Ok::<(), screw_zmp::Error>(())
    /// ```
    pub fn l_small_angle(&self) -> f64 {
        self.pitch.abs() * self.theta
    }
}
