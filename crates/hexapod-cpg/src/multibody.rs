//! Reduced-coordinate rigid multibody dynamics: a tree of 1-DOF joints on a fixed or floating
//! base, solved by Featherstone's articulated-body algorithm (see [`Multibody`]).

use nalgebra::{
    Isometry3, Matrix3, Matrix6, Point3, Quaternion, Translation3, Unit, UnitQuaternion, Vector3,
    Vector6,
};
use phs_core::linalg::{self, Scaling};
use phs_core::ode::OdeSystem;
use screw_zmp::coadjoint_matrix;

use crate::error::{finite, non_negative, positive};
use crate::{Error, Result};

mod algorithms;
mod implicit;
pub use algorithms::{DynamicsWorkspace, Energy, Expressed};
pub(crate) use implicit::AugmentedFactor;

/// Standard gravity g₀ = 9.806 65 m/s², the default gravity of [`crate::HexapodParams`] (the one
/// value of the workspace, [`phs_core::STANDARD_GRAVITY`]).
pub use phs_core::STANDARD_GRAVITY;

/// Relative round-off admitted in the triangle inequality of the principal moments (a thin
/// rod or a flat plate satisfies it with equality).
const TRIANGLE_RTOL: f64 = 1e-9;
/// Admitted deviation of a joint axis or placement quaternion from unit norm (round-off of a
/// normalisation is ~1e-16).
const UNIT_NORM_TOL: f64 = 1e-9;

/// Mass properties of a rigid body in its own frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidInertia {
    /// Mass m (kg), > 0.
    pub mass: f64,
    /// Centre of mass in the body frame (m).
    pub com: Vector3<f64>,
    /// Rotational inertia about the centre of mass, body axes (kg·m²), symmetric positive definite.
    pub inertia_com: Matrix3<f64>,
}

impl RigidInertia {
    /// Checked constructor.
    ///
    /// # Errors
    /// As [`RigidInertia::validate`].
    pub fn new(mass: f64, com: Vector3<f64>, inertia_com: Matrix3<f64>) -> Result<Self> {
        let r = Self {
            mass,
            com,
            inertia_com,
        };
        r.validate()?;
        Ok(r)
    }

    /// Check the fields (also for a value built as a struct literal; [`Multibody::new`]
    /// checks every body with it).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for non-finite entries or a spatial inertia that overflows
    /// (`m [c][c]ᵀ` beyond `f64::MAX`, `name = "spatial inertia"`); [`Error::NonPositive`]
    /// for a non-positive mass, an asymmetric rotational inertia (`name = "inertia symmetry"`),
    /// one that is not positive definite (its smallest principal moment,
    /// `name = "principal inertia"`), or principal moments `I₁ ≤ I₂ ≤ I₃` that violate the
    /// triangle inequality `I₁ + I₂ ≥ I₃` of every rigid mass distribution
    /// (`name = "principal inertia triangle inequality"`, value `I₁ + I₂ − I₃`).
    ///
    /// # Examples
    /// ```
    /// use hexapod_cpg::RigidInertia;
    /// use nalgebra::{Matrix3, Vector3};
    /// // a "body" with principal moments 1, 1, 3 kg·m² does not exist (1 + 1 < 3)
    /// let bad = RigidInertia::new(1.0, Vector3::zeros(), Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 3.0)));
    /// assert!(bad.is_err());
    /// ```
    pub fn validate(&self) -> Result<()> {
        positive("mass", self.mass)?;
        for &c in self.com.iter() {
            finite("com", c)?;
        }
        for &c in self.inertia_com.iter() {
            finite("inertia", c)?;
        }
        let i = &self.inertia_com;
        let asym = (i - i.transpose()).amax();
        if asym > 1e-12 * i.amax() {
            return Err(Error::NonPositive {
                name: "inertia symmetry",
                value: -asym,
            });
        }
        // principal moments of the inertia by the workspace's bounded decomposition
        // (`phs_core::linalg`, scaled to max |I_ij| ≤ 1 inside: no overflow; nalgebra's
        // `symmetric_eigenvalues` iterates without bound)
        let dyn_i = nalgebra::DMatrix::from_column_slice(3, 3, i.as_slice());
        let eig = linalg::symmetric_eigenvalues(&dyn_i, Scaling::UnitMax).map_err(|e| match e {
            phs_core::Error::NoConvergence { iterations, .. } => Error::NoConvergence {
                what: "principal moments of inertia",
                iterations,
            },
            other => Error::Phs(other),
        })?;
        let mut p = Vector3::new(eig[0], eig[1], eig[2]);
        p.as_mut_slice().sort_by(f64::total_cmp);
        if p[0].is_nan() || p[0] <= 0.0 {
            return Err(Error::NonPositive {
                name: "principal inertia",
                value: p[0],
            });
        }
        let slack = p[0] + p[1] - p[2];
        if slack.is_nan() || slack < -TRIANGLE_RTOL * p[2] {
            return Err(Error::NonPositive {
                name: "principal inertia triangle inequality",
                value: slack,
            });
        }
        if let Some(&v) = self.spatial().iter().find(|v| !v.is_finite()) {
            return Err(Error::NonFinite {
                name: "spatial inertia",
                value: v,
            });
        }
        Ok(())
    }

    /// A solid cuboid of the given mass (kg) and edge lengths (m) centred at `com`.
    ///
    /// # Errors
    /// As [`RigidInertia::new`]; [`Error::NonPositive`] for a non-positive edge.
    ///
    /// # Examples
    /// ```
    /// use hexapod_cpg::RigidInertia;
    /// use nalgebra::Vector3;
    /// let b = RigidInertia::cuboid(3.0, Vector3::new(0.3, 0.2, 0.1), Vector3::zeros())?;
    /// approx::assert_relative_eq!(b.inertia_com[(2, 2)], 3.0 * (0.09 + 0.04) / 12.0, epsilon = 1e-15);
    /// # Ok::<(), hexapod_cpg::Error>(())
    /// ```
    pub fn cuboid(mass: f64, size: Vector3<f64>, com: Vector3<f64>) -> Result<Self> {
        for &s in size.iter() {
            positive("cuboid edge", s)?;
        }
        let (a, b, c) = (size.x * size.x, size.y * size.y, size.z * size.z);
        let i = Matrix3::from_diagonal(&Vector3::new(b + c, a + c, a + b)) * (mass / 12.0);
        Self::new(mass, com, i)
    }

    /// A thin rod of mass (kg), length (m) and radius (m) along the body z axis from the origin
    /// to `−length·z` (a leg segment hanging from its joint), as a solid cylinder.
    ///
    /// # Errors
    /// As [`RigidInertia::new`].
    pub fn rod_down(mass: f64, length: f64, radius: f64) -> Result<Self> {
        positive("rod length", length)?;
        positive("rod radius", radius)?;
        let it = mass * (3.0 * radius * radius + length * length) / 12.0;
        let ia = mass * radius * radius / 2.0;
        Self::new(
            mass,
            Vector3::new(0.0, 0.0, -length / 2.0),
            Matrix3::from_diagonal(&Vector3::new(it, it, ia)),
        )
    }

    /// The 6×6 spatial inertia at the body origin, angular first (Featherstone 2008, eq. 2.63):
    ///
    /// ```text
    /// I = [ I_c + m [c][c]ᵀ   m [c] ]
    ///     [ m [c]ᵀ            m 1   ]
    /// ```
    pub fn spatial(&self) -> Matrix6<f64> {
        let cx = skew(&self.com);
        let m = self.mass;
        let mut s = Matrix6::zeros();
        s.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(self.inertia_com + cx * cx.transpose() * m));
        s.fixed_view_mut::<3, 3>(0, 3).copy_from(&(cx * m));
        s.fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&(cx.transpose() * m));
        s.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(Matrix3::identity() * m));
        s
    }
}

/// Type of a 1-DOF joint.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum JointKind {
    /// Rotation q (rad) about the axis.
    Revolute,
    /// Translation q (m) along the axis.
    Prismatic,
}

/// A passive linear spring–damper on a joint: `τ = −k (q − q_rest) − c q̇`
/// (N·m or N; k in N·m/rad or N/m, c in N·m·s/rad or N·s/m).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct JointSpring {
    /// Stiffness k ≥ 0.
    pub stiffness: f64,
    /// Damping c ≥ 0.
    pub damping: f64,
    /// Rest position q_rest (rad or m).
    pub rest: f64,
}

impl JointSpring {
    /// Checked constructor.
    ///
    /// # Errors
    /// [`Error::NonFinite`], [`Error::OutOfRange`] for negative stiffness or damping.
    pub fn new(stiffness: f64, damping: f64, rest: f64) -> Result<Self> {
        let s = Self {
            stiffness,
            damping,
            rest,
        };
        s.validate()?;
        Ok(s)
    }

    /// Check the fields (also for a value built as a struct literal).
    ///
    /// # Errors
    /// As [`JointSpring::new`].
    pub fn validate(&self) -> Result<()> {
        non_negative("joint stiffness", self.stiffness)?;
        non_negative("joint damping", self.damping)?;
        finite("joint rest", self.rest)?;
        Ok(())
    }
}

/// One body of the tree with the joint that connects it to its parent.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// Index of the parent body (0 = base); must be smaller than this body's index.
    pub parent: usize,
    /// Joint type.
    pub kind: JointKind,
    /// Joint axis in the joint frame (unit).
    pub axis: Unit<Vector3<f64>>,
    /// Pose of the joint frame in the parent frame at q = 0 (`X_PJ`).
    pub placement: Isometry3<f64>,
    /// Mass properties in the body frame (= the joint frame moved by q).
    pub inertia: RigidInertia,
    /// Passive spring–damper of the joint (zero for a free joint).
    pub spring: JointSpring,
}

/// The root of the tree.
#[derive(Clone, Debug, PartialEq)]
pub enum Base {
    /// Fixed to the world (the world frame is body 0).
    Fixed,
    /// A free-floating rigid body (6 DOF) with these mass properties.
    Floating(RigidInertia),
}

/// A tree of rigid bodies connected by 1-DOF joints, on a fixed or floating base.
///
/// ```text
/// bodies:   0 = base (world if fixed), 1..=n = joint bodies, parent(i) < i
/// position: [p_WB (3, m), quaternion q_WB (4: w, x, y, z), q_1..q_n]   (floating base)
///           [q_1..q_n]                                                 (fixed base)
/// velocity: [ω_B (3, rad/s), v_B (3, m/s) in base coordinates, q̇_1..q̇_n]   (floating)
///           [q̇_1..q̇_n]                                                     (fixed)
/// ODE state x = [position; velocity]
/// ```
///
/// Spatial vectors are angular first (twist `(ω; v)`, wrench `(m; f)`), expressed in body
/// coordinates at the body origin; the parent → body transforms are screw-zmp's
/// [`adjoint_matrix`](screw_zmp::adjoint_matrix) (twists) and its transpose (wrenches), applied
/// as rotations and cross products rather than 6 × 6 products (tested against the dense
/// matrices). The forward dynamics is the articulated-body algorithm
/// (Featherstone, *Rigid Body Dynamics Algorithms*, Springer 2008, Table 7.1, with the floating
/// base of Sec. 9.3): O(n), exact for any tree. Gravity acts as an external wrench on every body.
/// Every body has positive mass and a positive-definite inertia, so every articulated inertia
/// `D_i = S_iᵀ Iᴬ_i S_i ≥ S_iᵀ I_i S_i > 0`: the algorithm cannot meet a singular joint.
///
/// As an [`OdeSystem`] the model is passive: joint springs and dampers, gravity, no contact.
///
/// Allocation: [`Multibody::forward_dynamics_with`] and the [`OdeSystem`] right-hand side run
/// in a caller-owned [`DynamicsWorkspace`] (the solvers create one per integration; grown on
/// first use, reused after) and allocate nothing per call; [`Multibody::kinematics`] and [`Multibody::forward_dynamics`] return a new
/// [`Kinematics`] (use [`Multibody::kinematics_into`] with a kept one in a hot loop).
///
/// Joint-space API (size-checked, typed errors): [`Multibody::mass_matrix`] (CRBA),
/// [`Multibody::inverse_dynamics`] (RNEA), [`Multibody::accelerations`] (the ABA with
/// generalized forces), [`Multibody::jacobian`], [`Multibody::energy`],
/// [`Multibody::integrate`] and the accessors [`Multibody::base`], [`Multibody::body`],
/// [`Multibody::body_inertia`]; each allocates its result, its `*_with` twin runs on a
/// [`DynamicsWorkspace`] and allocates nothing once that has grown.
#[derive(Clone, Debug, PartialEq)]
pub struct Multibody {
    base: Base,
    bodies: Vec<Body>,
    spatial: Vec<Matrix6<f64>>,
    gravity: Vector3<f64>,
}

/// World poses and body-coordinate twists of all bodies (index 0 = base).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Kinematics {
    /// `X_WB_i`: pose of body i in the world.
    pub pose: Vec<Isometry3<f64>>,
    /// Twist of body i in its own coordinates, angular first.
    pub twist: Vec<Vector6<f64>>,
    /// `Ad(X_iλ)`, the parent → body twist transform of every body (identity for the base),
    /// computed once here and reused by the dynamics of the same state.
    pub(crate) xm: Vec<SpatialTransform>,
}

impl Multibody {
    /// A model from its base and bodies, with gravity `g_W` (m/s², world frame).
    ///
    /// # Errors
    /// [`Error::Model`] if a parent index does not precede its body or a joint axis or
    /// placement rotation is not a unit vector / unit quaternion (to 1e-9); [`Error::NonFinite`]
    /// for non-finite placements, axes or gravity; the errors of [`RigidInertia::validate`]
    /// (base and every body) and [`JointSpring::validate`].
    pub fn new(base: Base, bodies: Vec<Body>, gravity: Vector3<f64>) -> Result<Self> {
        for &g in gravity.iter() {
            finite("gravity", g)?;
        }
        if let Base::Floating(r) = &base {
            r.validate()?;
        }
        for (k, b) in bodies.iter().enumerate() {
            b.inertia.validate()?;
            b.spring.validate()?;
            for &a in b.axis.iter() {
                finite("joint axis", a)?;
            }
            let unit = |n: f64| (n - 1.0).abs() <= UNIT_NORM_TOL;
            if !unit(b.axis.norm()) {
                return Err(Error::Model {
                    body: k + 1,
                    problem: "joint axis is not a unit vector",
                });
            }
            for &v in b.placement.rotation.coords.iter() {
                finite("placement", v)?;
            }
            if !unit(b.placement.rotation.coords.norm()) {
                return Err(Error::Model {
                    body: k + 1,
                    problem: "placement rotation is not a unit quaternion",
                });
            }
        }
        for (k, b) in bodies.iter().enumerate() {
            let i = k + 1;
            if b.parent >= i {
                return Err(Error::Model {
                    body: i,
                    problem: "parent index must precede the body",
                });
            }
            for &v in b
                .placement
                .translation
                .vector
                .iter()
                .chain(b.placement.rotation.coords.iter())
            {
                finite("placement", v)?;
            }
        }
        let mut spatial = vec![match &base {
            Base::Fixed => Matrix6::zeros(),
            Base::Floating(i) => i.spatial(),
        }];
        spatial.extend(bodies.iter().map(|b| b.inertia.spatial()));
        Ok(Self {
            base,
            bodies,
            spatial,
            gravity,
        })
    }

    /// Number of joints n.
    pub fn joint_count(&self) -> usize {
        self.bodies.len()
    }

    /// Whether the base floats.
    pub fn is_floating(&self) -> bool {
        matches!(self.base, Base::Floating(_))
    }

    /// Length of the position vector.
    pub fn nq(&self) -> usize {
        self.joint_count() + if self.is_floating() { 7 } else { 0 }
    }

    /// Length of the velocity vector.
    pub fn nv(&self) -> usize {
        self.joint_count() + if self.is_floating() { 6 } else { 0 }
    }

    /// Offset of the joint positions in the position vector (7 if floating, else 0).
    pub fn joint_offset(&self) -> usize {
        if self.is_floating() { 7 } else { 0 }
    }

    /// Offset of the joint velocities in the velocity vector (6 if floating, else 0).
    pub fn joint_velocity_offset(&self) -> usize {
        if self.is_floating() { 6 } else { 0 }
    }

    /// The bodies (index k is body k + 1).
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }

    /// Gravity (m/s², world frame).
    pub fn gravity(&self) -> Vector3<f64> {
        self.gravity
    }

    /// Total mass (kg).
    pub fn total_mass(&self) -> f64 {
        let b = match &self.base {
            Base::Fixed => 0.0,
            Base::Floating(i) => i.mass,
        };
        b + self.bodies.iter().map(|b| b.inertia.mass).sum::<f64>()
    }

    fn mass_of(&self, i: usize) -> Option<&RigidInertia> {
        if i == 0 {
            match &self.base {
                Base::Fixed => None,
                Base::Floating(r) => Some(r),
            }
        } else {
            Some(&self.bodies[i - 1].inertia)
        }
    }

    /// Pose of body i (≥ 1) in its parent at joint position q.
    fn joint_pose(&self, i: usize, q: f64) -> Isometry3<f64> {
        let b = &self.bodies[i - 1];
        let xj = match b.kind {
            JointKind::Revolute => Isometry3::from_parts(
                Translation3::identity(),
                UnitQuaternion::from_axis_angle(&b.axis, q),
            ),
            JointKind::Prismatic => Isometry3::from_parts(
                Translation3::from(b.axis.into_inner() * q),
                UnitQuaternion::identity(),
            ),
        };
        b.placement * xj
    }

    fn motion_subspace(&self, i: usize) -> Vector6<f64> {
        let b = &self.bodies[i - 1];
        let a = b.axis.into_inner();
        match b.kind {
            JointKind::Revolute => Vector6::new(a.x, a.y, a.z, 0.0, 0.0, 0.0),
            JointKind::Prismatic => Vector6::new(0.0, 0.0, 0.0, a.x, a.y, a.z),
        }
    }

    /// `m S_i` for a 6 × 6 `m` (S_i has one non-zero 3-block, the axis: 18 products, not 36).
    pub(crate) fn times_subspace(&self, i: usize, m: &Matrix6<f64>) -> Vector6<f64> {
        let b = &self.bodies[i - 1];
        let a = b.axis.into_inner();
        match b.kind {
            JointKind::Revolute => m.fixed_columns::<3>(0) * a,
            JointKind::Prismatic => m.fixed_columns::<3>(3) * a,
        }
    }

    /// `S_iᵀ v` of a 6-vector.
    pub(crate) fn subspace_dot(&self, i: usize, v: &Vector6<f64>) -> f64 {
        let b = &self.bodies[i - 1];
        let a = b.axis.into_inner();
        match b.kind {
            JointKind::Revolute => a.dot(&v.fixed_rows::<3>(0)),
            JointKind::Prismatic => a.dot(&v.fixed_rows::<3>(3)),
        }
    }

    /// Base pose from the position vector (identity if fixed). The quaternion is normalised.
    pub fn base_pose(&self, pos: &[f64]) -> Isometry3<f64> {
        if self.is_floating() {
            let q =
                UnitQuaternion::from_quaternion(Quaternion::new(pos[3], pos[4], pos[5], pos[6]));
            Isometry3::from_parts(Translation3::new(pos[0], pos[1], pos[2]), q)
        } else {
            Isometry3::identity()
        }
    }

    /// Poses and twists of all bodies.
    ///
    /// # Panics
    /// If `pos`/`vel` have the wrong lengths ([`Multibody::try_kinematics`] returns a typed
    /// error instead).
    #[track_caller]
    pub fn kinematics(&self, pos: &[f64], vel: &[f64]) -> Kinematics {
        let n = self.joint_count();
        let mut kin = Kinematics {
            pose: Vec::with_capacity(n + 1),
            twist: Vec::with_capacity(n + 1),
            xm: Vec::with_capacity(n + 1),
        };
        self.kinematics_into(pos, vel, &mut kin);
        kin
    }

    /// As [`Multibody::kinematics`], written into `kin` (its vectors are cleared and refilled;
    /// once they have the capacity n + 1 nothing is allocated).
    ///
    /// # Panics
    /// If `pos`/`vel` have the wrong lengths.
    #[track_caller]
    pub fn kinematics_into(&self, pos: &[f64], vel: &[f64], kin: &mut Kinematics) {
        assert_eq!(pos.len(), self.nq(), "position length");
        assert_eq!(vel.len(), self.nv(), "velocity length");
        let n = self.joint_count();
        let (jo, jv) = (self.joint_offset(), self.joint_velocity_offset());
        let (pose, twist, xm) = (&mut kin.pose, &mut kin.twist, &mut kin.xm);
        pose.clear();
        twist.clear();
        xm.clear();
        xm.push(SpatialTransform::IDENTITY);
        pose.push(self.base_pose(pos));
        twist.push(if self.is_floating() {
            Vector6::from_column_slice(&vel[0..6])
        } else {
            Vector6::zeros()
        });
        for i in 1..=n {
            let b = &self.bodies[i - 1];
            let x_pi = self.joint_pose(i, pos[jo + i - 1]);
            let m = SpatialTransform::from_pose(&x_pi);
            let p = pose[b.parent] * x_pi;
            pose.push(p);
            let v = m.motion(&twist[b.parent]) + self.motion_subspace(i) * vel[jv + i - 1];
            twist.push(v);
            xm.push(m);
        }
    }

    /// Passive joint torques/forces `τ_i = −k (q − q_rest) − c q̇` into `tau` (length n).
    ///
    /// # Panics
    /// If `pos`, `vel` or `tau` are shorter than the model needs
    /// ([`Multibody::try_passive_torques`] returns a typed error instead).
    pub fn passive_torques(&self, pos: &[f64], vel: &[f64], tau: &mut [f64]) {
        let (jo, jv) = (self.joint_offset(), self.joint_velocity_offset());
        for (k, b) in self.bodies.iter().enumerate() {
            tau[k] = -b.spring.stiffness * (pos[jo + k] - b.spring.rest)
                - b.spring.damping * vel[jv + k];
        }
    }

    /// Energy stored in the joint springs (J).
    pub fn spring_energy(&self, pos: &[f64]) -> f64 {
        let jo = self.joint_offset();
        self.bodies
            .iter()
            .enumerate()
            .map(|(k, b)| 0.5 * b.spring.stiffness * (pos[jo + k] - b.spring.rest).powi(2))
            .sum()
    }

    /// Power dissipated by the joint dampers (W, ≥ 0).
    pub fn damper_power(&self, vel: &[f64]) -> f64 {
        let jv = self.joint_velocity_offset();
        self.bodies
            .iter()
            .enumerate()
            .map(|(k, b)| b.spring.damping * vel[jv + k] * vel[jv + k])
            .sum()
    }

    /// Kinetic energy `Σ ½ vᵢᵀ Iᵢ vᵢ` (J).
    pub fn kinetic_energy(&self, kin: &Kinematics) -> f64 {
        kin.twist
            .iter()
            .zip(&self.spatial)
            .map(|(v, i)| 0.5 * v.dot(&(i * v)))
            .sum()
    }

    /// Gravitational potential energy `−Σ mᵢ g·c_i` (J, zero at the world origin).
    pub fn potential_energy(&self, kin: &Kinematics) -> f64 {
        (0..=self.joint_count())
            .filter_map(|i| self.mass_of(i).map(|r| (i, r)))
            .map(|(i, r)| {
                -r.mass
                    * self
                        .gravity
                        .dot(&(kin.pose[i] * Point3::from(r.com)).coords)
            })
            .sum()
    }

    /// Total spatial momentum `(L; P)` about the world origin in world coordinates
    /// (N·m·s, N·s).
    pub fn momentum(&self, kin: &Kinematics) -> Vector6<f64> {
        (0..=self.joint_count())
            .map(|i| coadjoint_matrix(&kin.pose[i]) * (self.spatial[i] * kin.twist[i]))
            .sum()
    }

    /// Centre of mass in the world (m).
    pub fn center_of_mass(&self, kin: &Kinematics) -> Point3<f64> {
        let mut s = Vector3::zeros();
        let mut m = 0.0;
        for i in 0..=self.joint_count() {
            if let Some(r) = self.mass_of(i) {
                s += (kin.pose[i] * Point3::from(r.com)).coords * r.mass;
                m += r.mass;
            }
        }
        Point3::from(s / m)
    }

    /// World position of a point fixed in body i (`p_local` in body coordinates).
    pub fn point_position(&self, kin: &Kinematics, i: usize, p_local: &Point3<f64>) -> Point3<f64> {
        kin.pose[i] * p_local
    }

    /// World velocity of a point fixed in body i (m/s).
    pub fn point_velocity(
        &self,
        kin: &Kinematics,
        i: usize,
        p_local: &Point3<f64>,
    ) -> Vector3<f64> {
        let v = &kin.twist[i];
        let w = Vector3::new(v[0], v[1], v[2]);
        let u = Vector3::new(v[3], v[4], v[5]);
        kin.pose[i].rotation * (u + w.cross(&p_local.coords))
    }

    /// The body-coordinate wrench (about the body origin) of a world force `f_W` (N) applied at
    /// `p_local` of body i.
    pub fn wrench_of_point_force(
        &self,
        kin: &Kinematics,
        i: usize,
        p_local: &Point3<f64>,
        f_world: &Vector3<f64>,
    ) -> Vector6<f64> {
        let f = kin.pose[i].rotation.inverse() * f_world;
        let m = p_local.coords.cross(&f);
        Vector6::new(m.x, m.y, m.z, f.x, f.y, f.z)
    }

    /// Forward dynamics by the articulated-body algorithm: velocity derivatives `acc`
    /// (length [`nv`](Self::nv)) under joint forces `tau` (length n) and external body wrenches
    /// `f_ext` (body coordinates about the body origin, length n + 1; gravity is added here).
    ///
    /// # Panics
    /// On wrong slice lengths ([`Multibody::try_forward_dynamics`] returns a typed error
    /// instead).
    #[track_caller]
    pub fn forward_dynamics(
        &self,
        pos: &[f64],
        vel: &[f64],
        tau: &[f64],
        f_ext: &[Vector6<f64>],
        acc: &mut [f64],
    ) -> Kinematics {
        let kin = self.kinematics(pos, vel);
        self.forward_dynamics_with(&mut self.workspace(), &kin, pos, vel, tau, f_ext, acc);
        kin
    }

    /// As [`Multibody::forward_dynamics`] with the kinematics of `(pos, vel)` already computed
    /// (by [`Multibody::kinematics`]) and the articulated-body scratch of a caller-owned
    /// workspace ([`Multibody::workspace`]; it allocates nothing once it has the model's size).
    ///
    /// # Panics
    /// On wrong slice lengths.
    #[track_caller]
    #[allow(clippy::too_many_arguments)]
    pub fn forward_dynamics_with(
        &self,
        ws: &mut DynamicsWorkspace,
        kin: &Kinematics,
        pos: &[f64],
        vel: &[f64],
        tau: &[f64],
        f_ext: &[Vector6<f64>],
        acc: &mut [f64],
    ) {
        let n = self.joint_count();
        assert_eq!(tau.len(), n, "tau length");
        assert_eq!(f_ext.len(), n + 1, "f_ext length");
        assert_eq!(acc.len(), self.nv(), "acc length");
        self.articulated_body(&mut ws.aba, kin, pos, vel, tau, f_ext, acc);
    }

    /// The three passes of the articulated-body algorithm (Featherstone 2008, Table 7.1) in
    /// the preallocated scratch `s` (cleared and refilled; no allocation once it has grown to
    /// n + 1 bodies).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn articulated_body(
        &self,
        s: &mut AbaScratch,
        kin: &Kinematics,
        pos: &[f64],
        vel: &[f64],
        tau: &[f64],
        f_ext: &[Vector6<f64>],
        acc: &mut [f64],
    ) {
        let n = self.joint_count();
        let jv = self.joint_velocity_offset();
        // Ad(X_iλ): parent → body twists, from the kinematics of the same state (a
        // `Kinematics` that does not carry them, e.g. a default value, gets them here)
        if kin.xm.len() != n + 1 {
            self.joint_transforms(pos, &mut s.xm);
        }
        let AbaScratch {
            xm: xm_own,
            ia,
            pa,
            c,
            u_vec,
            d,
            u,
            a,
        } = s;
        let xm: &[SpatialTransform] = if kin.xm.len() == n + 1 {
            &kin.xm
        } else {
            xm_own
        };
        ia.clear();
        ia.extend_from_slice(&self.spatial);
        pa.clear();
        c.clear();
        c.resize(n + 1, Vector6::zeros());
        for i in 0..=n {
            if i > 0 {
                let s = self.motion_subspace(i);
                c[i] = cross_motion(&kin.twist[i], &(s * vel[jv + i - 1]));
            }
            let v = &kin.twist[i];
            let mut p = cross_force(v, &(self.spatial[i] * v)) - f_ext[i];
            if let Some(r) = self.mass_of(i) {
                let g_b = kin.pose[i].rotation.inverse() * self.gravity * r.mass;
                let m = r.com.cross(&g_b);
                p -= Vector6::new(m.x, m.y, m.z, g_b.x, g_b.y, g_b.z);
            }
            pa.push(p);
        }
        u_vec.clear();
        u_vec.resize(n + 1, Vector6::zeros());
        d.clear();
        d.resize(n + 1, 0.0);
        u.clear();
        u.resize(n + 1, 0.0);
        for i in (1..=n).rev() {
            let ui = self.times_subspace(i, &ia[i]);
            let di = self.subspace_dot(i, &ui);
            let uu = tau[i - 1] - self.subspace_dot(i, &pa[i]);
            let w = ui / di;
            let i_a = ia[i] - ui * w.transpose();
            let p_a = pa[i] + i_a * c[i] + w * uu;
            let parent = self.bodies[i - 1].parent;
            xm[i].add_congruence(&i_a, true, &mut ia[parent]);
            pa[parent] += xm[i].force_to_parent(&p_a);
            u_vec[i] = ui;
            d[i] = di;
            u[i] = uu;
        }
        a.clear();
        a.resize(n + 1, Vector6::zeros());
        if self.is_floating() {
            // Iᴬ_0 is positive definite (the base has mass): Cholesky cannot fail; fall back to
            // LU only on round-off.
            let rhs = -pa[0];
            let a0 = ia[0]
                .cholesky()
                .map(|ch| ch.solve(&rhs))
                .or_else(|| ia[0].lu().solve(&rhs))
                .unwrap_or_else(Vector6::zeros);
            a[0] = a0;
            acc[0..6].copy_from_slice(a0.as_slice());
        }
        for i in 1..=n {
            let parent = self.bodies[i - 1].parent;
            let s = self.motion_subspace(i);
            let ap = xm[i].motion(&a[parent]) + c[i];
            let qdd = (u[i] - u_vec[i].dot(&ap)) / d[i];
            a[i] = ap + s * qdd;
            acc[jv + i - 1] = qdd;
        }
    }

    /// Position derivative from the velocity: `ṗ_WB = R_WB v_B`, `q̇_WB = ½ q_WB ⊗ (0, ω_B)`,
    /// joint rates = joint velocities.
    pub fn position_rate(&self, pos: &[f64], vel: &[f64], dpos: &mut [f64]) {
        let (jo, jv) = (self.joint_offset(), self.joint_velocity_offset());
        if self.is_floating() {
            let quat = Quaternion::new(pos[3], pos[4], pos[5], pos[6]);
            let r = UnitQuaternion::from_quaternion(quat);
            let v = r * Vector3::new(vel[3], vel[4], vel[5]);
            dpos[0..3].copy_from_slice(v.as_slice());
            let dq = quat * Quaternion::new(0.0, vel[0], vel[1], vel[2]) * 0.5;
            dpos[3] = dq.w;
            dpos[4] = dq.i;
            dpos[5] = dq.j;
            dpos[6] = dq.k;
        }
        let n = self.joint_count();
        dpos[jo..jo + n].copy_from_slice(&vel[jv..jv + n]);
    }

    /// A position vector with the base at `x_wb` (ignored if fixed) and joints at `q`.
    ///
    /// # Panics
    /// If `q.len() != n`.
    #[track_caller]
    pub fn position(&self, x_wb: &Isometry3<f64>, q: &[f64]) -> Vec<f64> {
        assert_eq!(q.len(), self.joint_count(), "joint count");
        let mut p = Vec::with_capacity(self.nq());
        if self.is_floating() {
            let t = x_wb.translation.vector;
            let r = x_wb.rotation;
            p.extend_from_slice(&[t.x, t.y, t.z, r.w, r.i, r.j, r.k]);
        }
        p.extend_from_slice(q);
        p
    }
}

impl OdeSystem for Multibody {
    type Workspace = DynamicsWorkspace;
    type Error = Error;

    fn dim(&self) -> usize {
        self.nq() + self.nv()
    }

    fn workspace(&self) -> DynamicsWorkspace {
        Multibody::workspace(self)
    }

    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64], ws: &mut DynamicsWorkspace) -> Result<()> {
        let (pos, vel) = x.split_at(self.nq());
        let (dpos, dvel) = dx.split_at_mut(self.nq());
        self.position_rate(pos, vel, dpos);
        ws.prepare(self.joint_count());
        self.passive_torques(pos, vel, &mut ws.tau);
        self.kinematics_into(pos, vel, &mut ws.kin);
        let DynamicsWorkspace {
            kin,
            tau,
            f_ext,
            aba,
            ..
        } = ws;
        self.articulated_body(aba, kin, pos, vel, tau, f_ext, dvel);
        Ok(())
    }
}

/// Scratch of the articulated-body algorithm: spatial transforms, articulated inertias and
/// bias forces, velocity-product terms and the joint-space quantities `U`, `D`, `u`, and the
/// body accelerations (index 0 = base). Part of the caller-owned [`DynamicsWorkspace`], grown
/// on first use, reused after: the forward dynamics allocates nothing per call. The arithmetic
/// is the same whatever the scratch held before, so results are bitwise the same whichever
/// workspace is used.
#[derive(Clone, Debug, Default)]
pub(crate) struct AbaScratch {
    xm: Vec<SpatialTransform>,
    ia: Vec<Matrix6<f64>>,
    pa: Vec<Vector6<f64>>,
    c: Vec<Vector6<f64>>,
    u_vec: Vec<Vector6<f64>>,
    d: Vec<f64>,
    u: Vec<f64>,
    a: Vec<Vector6<f64>>,
}

/// `[a]`: the cross-product matrix.
pub(crate) fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// Spatial motion cross product `v × m` (angular first):
/// `(ω × m_ω; v_lin × m_ω + ω × m_lin)`.
fn cross_motion(v: &Vector6<f64>, m: &Vector6<f64>) -> Vector6<f64> {
    let (w, u) = (v.fixed_rows::<3>(0), v.fixed_rows::<3>(3));
    let (mw, mu) = (m.fixed_rows::<3>(0), m.fixed_rows::<3>(3));
    let a = w.cross(&mw);
    let b = u.cross(&mw) + w.cross(&mu);
    Vector6::new(a.x, a.y, a.z, b.x, b.y, b.z)
}

/// Spatial force cross product `v ×* f` (angular first): `(ω × f_m + v_lin × f_f; ω × f_f)`.
fn cross_force(v: &Vector6<f64>, f: &Vector6<f64>) -> Vector6<f64> {
    let (w, u) = (v.fixed_rows::<3>(0), v.fixed_rows::<3>(3));
    let (fm, ff) = (f.fixed_rows::<3>(0), f.fixed_rows::<3>(3));
    let a = w.cross(&fm) + u.cross(&ff);
    let b = w.cross(&ff);
    Vector6::new(a.x, a.y, a.z, b.x, b.y, b.z)
}

/// The parent → body transform of twists of one joint, `X = Ad(X_PB⁻¹) = [E 0; −E[r] E]`
/// (angular first; Featherstone 2008, eq. 2.24): `E = R_PBᵀ` rotates parent coordinates into
/// body coordinates and `r = p_PB` is the body origin in parent coordinates. Applied as a
/// rotation and cross products (Featherstone's "PlX" form, as Pinocchio's `SE3::act`) instead
/// of a dense 6 × 6 product: a twist costs 24 multiplications instead of 36, the congruence
/// `Xᵀ I X` of an articulated inertia 3 × 3 block products instead of two 6 × 6 products, and
/// a transform without rotation (a prismatic joint on an unrotated placement) skips the
/// rotations altogether.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct SpatialTransform {
    /// `E = R_PBᵀ` (parent → body coordinates).
    e: Matrix3<f64>,
    /// `r = p_PB` (m, parent coordinates).
    r: Vector3<f64>,
    /// `false` when `E` is exactly the identity.
    rotates: bool,
}

impl SpatialTransform {
    /// The identity (the base's entry).
    pub(crate) const IDENTITY: Self = Self {
        e: Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
        r: Vector3::new(0.0, 0.0, 0.0),
        rotates: false,
    };

    /// The transform of body frame B placed at `x_pb` (`X_PB`) in its parent P.
    pub(crate) fn from_pose(x_pb: &Isometry3<f64>) -> Self {
        let q = x_pb.rotation;
        let rotates = !(q.i == 0.0 && q.j == 0.0 && q.k == 0.0);
        Self {
            e: if rotates {
                q.to_rotation_matrix().into_inner().transpose()
            } else {
                Matrix3::identity()
            },
            r: x_pb.translation.vector,
            rotates,
        }
    }

    /// `Eᵀ b` (body → parent axes) of a 3-vector.
    fn back(&self, b: Vector3<f64>) -> Vector3<f64> {
        if self.rotates { self.e.tr_mul(&b) } else { b }
    }

    /// `E a` (parent → body axes) of a 3-vector.
    fn fwd(&self, a: Vector3<f64>) -> Vector3<f64> {
        if self.rotates { self.e * a } else { a }
    }

    /// `X m` of a motion vector (a twist or spatial acceleration) in parent coordinates:
    /// `(E ω; E (v − r × ω))`.
    pub(crate) fn motion(&self, m: &Vector6<f64>) -> Vector6<f64> {
        let w = Vector3::new(m[0], m[1], m[2]);
        let v = Vector3::new(m[3], m[4], m[5]);
        let w2 = self.fwd(w);
        let v2 = self.fwd(v - self.r.cross(&w));
        Vector6::new(w2.x, w2.y, w2.z, v2.x, v2.y, v2.z)
    }

    /// `Xᵀ f` of a force vector (a wrench `(n; f)` in body coordinates about the body origin)
    /// into parent coordinates about the parent origin: `(Eᵀ n + r × Eᵀ f; Eᵀ f)`.
    pub(crate) fn force_to_parent(&self, f: &Vector6<f64>) -> Vector6<f64> {
        let n = self.back(Vector3::new(f[0], f[1], f[2]));
        let g = self.back(Vector3::new(f[3], f[4], f[5]));
        let n = n + self.r.cross(&g);
        Vector6::new(n.x, n.y, n.z, g.x, g.y, g.z)
    }

    /// `out += Xᵀ m X` for a 6 × 6 `m` in body coordinates (an inertia, or an unsymmetric
    /// iteration matrix), with `m = [A B; C D]` in 3 × 3 blocks: rotate the blocks
    /// (`A' = Eᵀ A E`, …), then shift by `T = [1 0; −[r] 1]`:
    ///
    /// ```text
    /// Xᵀ m X = [ A' − B'[r] + [r] K    B' + [r] D' ]      K = C' − D'[r]
    ///          [ K                     D'          ]
    /// ```
    ///
    /// With `symmetric` the caller asserts `m = mᵀ` (an articulated inertia): `C' = B'ᵀ` and
    /// the upper-right block is `Kᵀ`, and the result is exactly symmetric.
    pub(crate) fn add_congruence(&self, m: &Matrix6<f64>, symmetric: bool, out: &mut Matrix6<f64>) {
        let rot = |b: Matrix3<f64>| {
            if self.rotates {
                self.e.tr_mul(&(b * self.e))
            } else {
                b
            }
        };
        let a = rot(m.fixed_view::<3, 3>(0, 0).into_owned());
        let b = rot(m.fixed_view::<3, 3>(0, 3).into_owned());
        let d = rot(m.fixed_view::<3, 3>(3, 3).into_owned());
        let c = if symmetric {
            b.transpose()
        } else {
            rot(m.fixed_view::<3, 3>(3, 0).into_owned())
        };
        let rx = skew(&self.r);
        let k = c - d * rx;
        let tl = a - b * rx + rx * k;
        let tr = if symmetric { k.transpose() } else { b + rx * d };
        // symmetric: the two triangles of A' − B'[r] + [r]K and of D' agree to round-off;
        // store their means
        let (tl, d) = if symmetric {
            ((tl + tl.transpose()) * 0.5, (d + d.transpose()) * 0.5)
        } else {
            (tl, d)
        };
        for (i0, j0, blk) in [(0, 0, &tl), (0, 3, &tr), (3, 0, &k), (3, 3, &d)] {
            let mut v = out.fixed_view_mut::<3, 3>(i0, j0);
            v += blk;
        }
    }

    /// The dense 6 × 6 matrix `X` (for tests against screw-zmp's `adjoint_matrix`).
    #[cfg(test)]
    pub(crate) fn matrix(&self) -> Matrix6<f64> {
        let mut x = Matrix6::zeros();
        x.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.e);
        x.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.e);
        x.fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&(-(self.e * skew(&self.r))));
        x
    }
}

#[cfg(test)]
mod transform_tests {
    use nalgebra::{Isometry3, Matrix6, Translation3, UnitQuaternion, Vector3, Vector6};
    use screw_zmp::adjoint_matrix;

    use super::SpatialTransform;

    /// Structured against dense products of ≤ 6 terms of O(1) magnitude: round-off.
    const TOL: f64 = 1e-13;

    fn poses() -> Vec<Isometry3<f64>> {
        vec![
            Isometry3::from_parts(
                Translation3::new(0.1, -0.25, 0.4),
                UnitQuaternion::from_euler_angles(0.3, -1.1, 2.0),
            ),
            // no rotation: the shortcut without E
            Isometry3::from_parts(
                Translation3::new(-0.3, 0.2, 0.05),
                UnitQuaternion::identity(),
            ),
            Isometry3::from_parts(
                Translation3::new(0.0, 0.0, 0.0),
                UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.7),
            ),
        ]
    }

    fn matrix(k: f64) -> Matrix6<f64> {
        Matrix6::from_fn(|i, j| ((i * 7 + j * 3) as f64 * k).sin())
    }

    #[test]
    fn structured_products_match_the_dense_adjoint() {
        let v = Vector6::new(0.3, -0.2, 0.9, 1.1, -0.4, 0.25);
        for x_pb in poses() {
            let t = SpatialTransform::from_pose(&x_pb);
            let dense = adjoint_matrix(&x_pb.inverse());
            assert!((t.matrix() - dense).amax() < TOL);
            assert!((t.motion(&v) - dense * v).amax() < TOL);
            assert!((t.force_to_parent(&v) - dense.transpose() * v).amax() < TOL);
            // unsymmetric and symmetric congruences, added to a non-zero target
            let m = matrix(0.37);
            let s = m + m.transpose();
            for (m, symmetric) in [(m, false), (s, true)] {
                let mut out = matrix(0.11);
                t.add_congruence(&m, symmetric, &mut out);
                let expected = matrix(0.11) + dense.transpose() * m * dense;
                assert!((out - expected).amax() < TOL * 10.0);
            }
        }
    }
}
