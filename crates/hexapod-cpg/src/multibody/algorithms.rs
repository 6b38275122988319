//! Joint-space dynamics of a [`Multibody`]: the composite-rigid-body algorithm (mass matrix),
//! the recursive Newton–Euler algorithm (inverse dynamics), the articulated-body algorithm
//! with generalized forces, spatial and point Jacobians, energies, integration of a velocity
//! on the configuration manifold, and accessors, all with size-checked inputs.

use nalgebra::{
    DMatrix, DVector, Isometry3, Matrix3xX, Matrix6, Matrix6xX, Point3, Translation3,
    UnitQuaternion, Vector3, Vector6,
};

use super::{
    AbaScratch, Base, Body, Kinematics, Multibody, RigidInertia, SpatialTransform, cross_force,
    cross_motion,
};
use crate::{Error, Result};

/// In which frame a Jacobian's 6-vector (angular first) is expressed.
///
/// For body B, a point `Bp` fixed in B and velocity `v`, the Jacobian `J` gives the spatial
/// velocity of the frame with origin `Bp` and the axes of B, measured in the world W
/// (Drake's `V_WBp`, angular first `(ω; v)`):
///
/// * [`Expressed::World`]: `V_WBp_W = J v` — `ω_WB_W` and the world velocity `v_WBp_W` of the
///   point (Drake `CalcJacobianSpatialVelocity` with `frame_A = frame_E = world`; Pinocchio
///   `LOCAL_WORLD_ALIGNED`, linear first);
/// * [`Expressed::Body`]: `V_WBp_B = J v` — the same vectors in B's axes (Pinocchio `LOCAL`
///   for a frame at `Bp` with B's orientation).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Expressed {
    /// World axes.
    World,
    /// The body's axes.
    Body,
}

/// The mechanical energies of a state (J).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Energy {
    /// Kinetic energy `Σ ½ Vᵢᵀ Iᵢ Vᵢ = ½ vᵀ M(q) v`.
    pub kinetic: f64,
    /// Gravitational potential energy `−Σ mᵢ g·p_WCᵢ` (zero at the world origin).
    pub gravitational: f64,
    /// Energy in the joint springs `Σ ½ kᵢ (qᵢ − q_rest,ᵢ)²`.
    pub spring: f64,
}

impl Energy {
    /// Kinetic + gravitational + spring (J).
    pub fn total(&self) -> f64 {
        self.kinetic + self.gravitational + self.spring
    }
}

/// Scratch of the joint-space algorithms (the `*_with` methods of [`Multibody`]): kinematics,
/// joint transforms, composite inertias, body accelerations and forces, a copy of the
/// external wrenches. Sized by [`Multibody::workspace`] and grown on use if needed; once it
/// has the model's size the `*_with` methods allocate nothing. Results do not depend on what
/// the workspace held before.
#[derive(Clone, Debug, Default)]
pub struct DynamicsWorkspace {
    pub(crate) kin: Kinematics,
    xm: Vec<SpatialTransform>,
    ic: Vec<Matrix6<f64>>,
    a: Vec<Vector6<f64>>,
    f: Vec<Vector6<f64>>,
    /// External body wrenches (length n + 1), zeroed by [`DynamicsWorkspace::prepare`].
    pub(crate) f_ext: Vec<Vector6<f64>>,
    zero_vel: Vec<f64>,
    /// Joint forces of a right-hand side (length n).
    pub(crate) tau: Vec<f64>,
    /// The articulated-body scratch.
    pub(crate) aba: AbaScratch,
}

impl DynamicsWorkspace {
    /// Size the right-hand-side buffers for n joints: `tau` of length n (values left for the
    /// caller to overwrite), `f_ext` of length n + 1 set to zero.
    pub(crate) fn prepare(&mut self, n: usize) {
        self.tau.resize(n, 0.0);
        self.f_ext.clear();
        self.f_ext.resize(n + 1, Vector6::zeros());
    }
}

fn check_len(name: &'static str, got: usize, expected: usize) -> Result<()> {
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

/// World-axes spatial velocity `(ω; v_P)` of the point `p_w` (world) induced by the unit motion
/// `s` of body j (body-j coordinates, angular first, about the body-j origin).
fn world_column(pose_j: &Isometry3<f64>, s: &Vector6<f64>, p_w: &Vector3<f64>) -> Vector6<f64> {
    let r = pose_j.rotation;
    let w = r * Vector3::new(s[0], s[1], s[2]);
    let v = r * Vector3::new(s[3], s[4], s[5]) + w.cross(&(p_w - pose_j.translation.vector));
    Vector6::new(w.x, w.y, w.z, v.x, v.y, v.z)
}

/// The exponential of the body twist `(ω; v)` (angular first): the pose reached after unit
/// time at that constant body twist, `exp([ω]^ v; 0 0)` in SE(3).
fn se3_exp(w: &Vector3<f64>, v: &Vector3<f64>) -> Isometry3<f64> {
    let th2 = w.norm_squared();
    // V = 1 + a [ω] + b [ω]², a = (1 − cos θ)/θ², b = (θ − sin θ)/θ³; Taylor series below
    // θ = 1e-4 (truncation θ⁴/720 < 1e-19)
    let (a, b) = if th2 < 1e-8 {
        (0.5 - th2 / 24.0, 1.0 / 6.0 - th2 / 120.0)
    } else {
        let th = th2.sqrt();
        ((1.0 - th.cos()) / th2, (th - th.sin()) / (th2 * th))
    };
    let wv = w.cross(v);
    let t = v + wv * a + w.cross(&wv) * b;
    Isometry3::from_parts(Translation3::from(t), UnitQuaternion::from_scaled_axis(*w))
}

impl Multibody {
    /// The base of the tree.
    pub fn base(&self) -> &Base {
        &self.base
    }

    /// Number of bodies including the base (n + 1; body 0 is the world when the base is fixed).
    pub fn body_count(&self) -> usize {
        self.bodies.len() + 1
    }

    fn check_body(&self, i: usize) -> Result<()> {
        if i <= self.bodies.len() {
            Ok(())
        } else {
            Err(Error::Index {
                name: "body",
                index: i,
                min: 0,
                max: self.bodies.len(),
            })
        }
    }

    /// Body i ≥ 1 with its joint (parent, joint type and axis, placement `X_PJ`, inertia,
    /// spring); the base is [`Multibody::base`].
    ///
    /// # Errors
    /// [`Error::Index`] unless `1 ≤ i ≤ n`.
    pub fn body(&self, i: usize) -> Result<&Body> {
        if i == 0 || i > self.bodies.len() {
            return Err(Error::Index {
                name: "joint body",
                index: i,
                min: 1,
                max: self.bodies.len(),
            });
        }
        Ok(&self.bodies[i - 1])
    }

    /// Mass properties of body i (0 = base) in its own frame; `None` for the world of a fixed
    /// base.
    ///
    /// # Errors
    /// [`Error::Index`] unless `i ≤ n`.
    pub fn body_inertia(&self, i: usize) -> Result<Option<&RigidInertia>> {
        self.check_body(i)?;
        Ok(self.mass_of(i))
    }

    /// The 6×6 spatial inertia of body i at its origin in its coordinates, angular first
    /// ([`RigidInertia::spatial`]; zero for the world of a fixed base).
    ///
    /// # Errors
    /// [`Error::Index`] unless `i ≤ n`.
    pub fn spatial_inertia(&self, i: usize) -> Result<Matrix6<f64>> {
        self.check_body(i)?;
        Ok(self.spatial[i])
    }

    /// Velocity index of the joint of body i ≥ 1 (its column in M, J).
    fn vcol(&self, i: usize) -> usize {
        self.joint_velocity_offset() + i - 1
    }

    /// Check a state's position and velocity lengths.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] (`name = "position"` or `"velocity"`).
    pub fn check_state(&self, pos: &[f64], vel: &[f64]) -> Result<()> {
        check_len("position", pos.len(), self.nq())?;
        check_len("velocity", vel.len(), self.nv())
    }

    /// [`Multibody::kinematics`] with the lengths checked: the entry point for states from
    /// outside (a file, a user); the unchecked form is the one the right-hand side uses.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] (`"position"`, `"velocity"`).
    pub fn try_kinematics(&self, pos: &[f64], vel: &[f64]) -> Result<Kinematics> {
        self.check_state(pos, vel)?;
        Ok(self.kinematics(pos, vel))
    }

    /// [`Multibody::passive_torques`] with the lengths checked.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] (`"position"`, `"velocity"`, `"tau"`: length n).
    pub fn try_passive_torques(&self, pos: &[f64], vel: &[f64], tau: &mut [f64]) -> Result<()> {
        self.check_state(pos, vel)?;
        check_len("tau", tau.len(), self.joint_count())?;
        self.passive_torques(pos, vel, tau);
        Ok(())
    }

    /// [`Multibody::forward_dynamics`] with the lengths checked (`tau` of length n, `f_ext` of
    /// length n + 1, `acc` of length nv); [`Multibody::accelerations_with`] is the same with
    /// generalized forces of length nv.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] (`"position"`, `"velocity"`, `"tau"`, `"f_ext"`, `"acceleration"`).
    pub fn try_forward_dynamics(
        &self,
        pos: &[f64],
        vel: &[f64],
        tau: &[f64],
        f_ext: &[Vector6<f64>],
        acc: &mut [f64],
    ) -> Result<Kinematics> {
        self.check_state(pos, vel)?;
        check_len("tau", tau.len(), self.joint_count())?;
        check_len("f_ext", f_ext.len(), self.body_count())?;
        check_len("acceleration", acc.len(), self.nv())?;
        Ok(self.forward_dynamics(pos, vel, tau, f_ext, acc))
    }

    fn check_f_ext(&self, f_ext: &[Vector6<f64>]) -> Result<()> {
        if f_ext.is_empty() {
            Ok(())
        } else {
            check_len("f_ext", f_ext.len(), self.body_count())
        }
    }

    /// A workspace sized for this model.
    pub fn workspace(&self) -> DynamicsWorkspace {
        let n1 = self.body_count();
        DynamicsWorkspace {
            kin: Kinematics {
                pose: Vec::with_capacity(n1),
                twist: Vec::with_capacity(n1),
                xm: Vec::with_capacity(n1),
            },
            xm: Vec::with_capacity(n1),
            ic: Vec::with_capacity(n1),
            a: Vec::with_capacity(n1),
            f: Vec::with_capacity(n1),
            f_ext: Vec::with_capacity(n1),
            zero_vel: vec![0.0; self.nv()],
            tau: Vec::with_capacity(self.joint_count()),
            aba: AbaScratch::default(),
        }
    }

    /// `Ad(X_iλ)` for every body (identity for the base) into `xm`.
    pub(super) fn joint_transforms(&self, pos: &[f64], xm: &mut Vec<SpatialTransform>) {
        let jo = self.joint_offset();
        xm.clear();
        xm.push(SpatialTransform::IDENTITY);
        for i in 1..self.body_count() {
            xm.push(SpatialTransform::from_pose(
                &self.joint_pose(i, pos[jo + i - 1]),
            ));
        }
    }

    /// The joint-space mass matrix `M(q)` (nv × nv, symmetric positive definite) by the
    /// composite-rigid-body algorithm (Featherstone 2008, Table 6.2, with the floating base
    /// as a 6-DOF joint of motion subspace 1₆). Velocity ordering as the model's: for a
    /// floating base the first 6×6 block acts on the body twist `(ω_B; v_B)` and is the
    /// composite spatial inertia of the whole tree at the base origin in base coordinates.
    /// `½ vᵀ M v` is the kinetic energy. Independent of the base pose.
    ///
    /// Allocates the result and a workspace; [`Multibody::mass_matrix_with`] does not.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] for a position of the wrong length.
    pub fn mass_matrix(&self, pos: &[f64]) -> Result<DMatrix<f64>> {
        let nv = self.nv();
        let mut m = DMatrix::zeros(nv, nv);
        self.mass_matrix_with(&mut self.workspace(), pos, &mut m)?;
        Ok(m)
    }

    /// As [`Multibody::mass_matrix`], into `m` (nv × nv) with a kept workspace.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] for a position or matrix of the wrong size.
    pub fn mass_matrix_with(
        &self,
        ws: &mut DynamicsWorkspace,
        pos: &[f64],
        m: &mut DMatrix<f64>,
    ) -> Result<()> {
        check_len("position", pos.len(), self.nq())?;
        let nv = self.nv();
        check_len("mass matrix rows", m.nrows(), nv)?;
        check_len("mass matrix columns", m.ncols(), nv)?;
        let n = self.joint_count();
        self.joint_transforms(pos, &mut ws.xm);
        let (xm, ic) = (&ws.xm, &mut ws.ic);
        ic.clear();
        ic.extend_from_slice(&self.spatial);
        for i in (1..=n).rev() {
            let (lo, hi) = ic.split_at_mut(i);
            xm[i].add_congruence(&hi[0], true, &mut lo[self.bodies[i - 1].parent]);
        }
        m.fill(0.0);
        if self.is_floating() {
            // the composite inertia of the whole tree, symmetric up to the round-off of the
            // congruences Xᵀ I X: stored exactly symmetric
            let i0 = (ic[0] + ic[0].transpose()) * 0.5;
            m.fixed_view_mut::<6, 6>(0, 0).copy_from(&i0);
        }
        for i in 1..=n {
            let ci = self.vcol(i);
            let mut f = ic[i] * self.motion_subspace(i);
            m[(ci, ci)] = self.motion_subspace(i).dot(&f);
            let mut j = i;
            loop {
                f = xm[j].force_to_parent(&f);
                j = self.bodies[j - 1].parent;
                if j == 0 {
                    if self.is_floating() {
                        for r in 0..6 {
                            m[(r, ci)] = f[r];
                            m[(ci, r)] = f[r];
                        }
                    }
                    break;
                }
                let cj = self.vcol(j);
                let h = self.motion_subspace(j).dot(&f);
                m[(cj, ci)] = h;
                m[(ci, cj)] = h;
            }
        }
        Ok(())
    }

    /// Inverse dynamics by the recursive Newton–Euler algorithm (Featherstone 2008,
    /// Table 5.1; floating base as a 6-DOF joint): the generalized forces
    ///
    /// ```text
    /// τ = M(q) v̇ + C(q, v) v + g(q) − Σᵢ Jᵢ(q)ᵀ f_ext,i
    /// ```
    ///
    /// that produce the velocity derivative `acc` (length nv: for a floating base the body
    /// spatial acceleration `(ω̇_B; v̇_B)` of the base twist, then q̈) at `(pos, vel)`.
    /// `f_ext` are external wrenches on the bodies (index 0 = base; each in its body's
    /// coordinates about its origin, angular first `(m; f)`, as `Jᵢ = ` [`Multibody::jacobian`]
    /// of the body origin with [`Expressed::Body`]), of length n + 1 or empty for none.
    /// Gravity is included; the joint springs and dampers are not (they are part of the
    /// applied τ, see [`Multibody::passive_torques`]). For a floating base `τ[0..6]` is the
    /// wrench `(m; f)` on the base at its origin in base coordinates that the motion needs
    /// (zero for a motion of the free system).
    ///
    /// Allocates the result and a workspace; [`Multibody::inverse_dynamics_with`] does not.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] for inputs of the wrong length.
    pub fn inverse_dynamics(
        &self,
        pos: &[f64],
        vel: &[f64],
        acc: &[f64],
        f_ext: &[Vector6<f64>],
    ) -> Result<DVector<f64>> {
        let mut tau = DVector::zeros(self.nv());
        self.inverse_dynamics_with(
            &mut self.workspace(),
            pos,
            vel,
            acc,
            f_ext,
            tau.as_mut_slice(),
        )?;
        Ok(tau)
    }

    /// As [`Multibody::inverse_dynamics`], into `tau` (length nv) with a kept workspace.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] for inputs of the wrong length.
    pub fn inverse_dynamics_with(
        &self,
        ws: &mut DynamicsWorkspace,
        pos: &[f64],
        vel: &[f64],
        acc: &[f64],
        f_ext: &[Vector6<f64>],
        tau: &mut [f64],
    ) -> Result<()> {
        self.check_state(pos, vel)?;
        check_len("acceleration", acc.len(), self.nv())?;
        check_len("tau", tau.len(), self.nv())?;
        self.check_f_ext(f_ext)?;
        let n = self.joint_count();
        let jv = self.joint_velocity_offset();
        self.kinematics_into(pos, vel, &mut ws.kin);
        let DynamicsWorkspace { kin, a, f, .. } = ws;
        let xm = &kin.xm;
        a.clear();
        a.push(if self.is_floating() {
            Vector6::from_column_slice(&acc[0..6])
        } else {
            Vector6::zeros()
        });
        for i in 1..=n {
            let s = self.motion_subspace(i);
            let ai = xm[i].motion(&a[self.bodies[i - 1].parent])
                + s * acc[jv + i - 1]
                + cross_motion(&kin.twist[i], &(s * vel[jv + i - 1]));
            a.push(ai);
        }
        f.clear();
        for i in 0..=n {
            let v = &kin.twist[i];
            let mut fi = self.spatial[i] * a[i] + cross_force(v, &(self.spatial[i] * v));
            if let Some(fe) = f_ext.get(i) {
                fi -= fe;
            }
            if let Some(r) = self.mass_of(i) {
                let g_b = kin.pose[i].rotation.inverse() * self.gravity * r.mass;
                let m = r.com.cross(&g_b);
                fi -= Vector6::new(m.x, m.y, m.z, g_b.x, g_b.y, g_b.z);
            }
            f.push(fi);
        }
        for i in (1..=n).rev() {
            tau[jv + i - 1] = self.motion_subspace(i).dot(&f[i]);
            let up = xm[i].force_to_parent(&f[i]);
            f[self.bodies[i - 1].parent] += up;
        }
        if self.is_floating() {
            tau[0..6].copy_from_slice(f[0].as_slice());
        }
        Ok(())
    }

    /// The bias forces `C(q, v) v + g(q)` (inverse dynamics at zero acceleration, no external
    /// wrenches), length nv: then `M v̇ + bias = τ`.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] for inputs of the wrong length.
    pub fn bias_forces(&self, pos: &[f64], vel: &[f64]) -> Result<DVector<f64>> {
        self.inverse_dynamics(pos, vel, &vec![0.0; self.nv()], &[])
    }

    /// The generalized gravity forces `g(q)` (inverse dynamics at rest), length nv; `−g(q)`
    /// is the generalized force of gravity, `g = ∂V_g/∂q` along the velocity coordinates.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] for a position of the wrong length.
    pub fn gravity_forces(&self, pos: &[f64]) -> Result<DVector<f64>> {
        check_len("position", pos.len(), self.nq())?;
        let z = vec![0.0; self.nv()];
        self.inverse_dynamics(pos, &z, &z, &[])
    }

    /// Forward dynamics by the articulated-body algorithm (the same code as the
    /// [`OdeSystem`](phs_core::ode::OdeSystem) right-hand side) with generalized forces:
    /// the velocity derivative `v̇ = M⁻¹ (τ + Σ Jᵢᵀ f_ext,i − C v − g)` for `tau` of length
    /// nv (for a floating base `tau[0..6]` is a wrench `(m; f)` on the base at its origin in
    /// base coordinates, then the n joint forces). `f_ext` as in
    /// [`Multibody::inverse_dynamics`] (length n + 1 or empty). Springs and dampers are not
    /// added (pass [`Multibody::passive_torques`] in `tau`).
    ///
    /// Allocates the result and a workspace; [`Multibody::accelerations_with`] does not (the
    /// articulated-body scratch is part of the caller's [`DynamicsWorkspace`]).
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] for inputs of the wrong length.
    pub fn accelerations(
        &self,
        pos: &[f64],
        vel: &[f64],
        tau: &[f64],
        f_ext: &[Vector6<f64>],
    ) -> Result<DVector<f64>> {
        let mut acc = DVector::zeros(self.nv());
        self.accelerations_with(
            &mut self.workspace(),
            pos,
            vel,
            tau,
            f_ext,
            acc.as_mut_slice(),
        )?;
        Ok(acc)
    }

    /// As [`Multibody::accelerations`], into `acc` (length nv) with a kept workspace.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] for inputs of the wrong length.
    pub fn accelerations_with(
        &self,
        ws: &mut DynamicsWorkspace,
        pos: &[f64],
        vel: &[f64],
        tau: &[f64],
        f_ext: &[Vector6<f64>],
        acc: &mut [f64],
    ) -> Result<()> {
        self.check_state(pos, vel)?;
        check_len("tau", tau.len(), self.nv())?;
        check_len("acceleration", acc.len(), self.nv())?;
        self.check_f_ext(f_ext)?;
        let jv = self.joint_velocity_offset();
        ws.f_ext.clear();
        if f_ext.is_empty() {
            ws.f_ext.resize(self.body_count(), Vector6::zeros());
        } else {
            ws.f_ext.extend_from_slice(f_ext);
        }
        if self.is_floating() {
            ws.f_ext[0] += Vector6::from_column_slice(&tau[0..6]);
        }
        self.kinematics_into(pos, vel, &mut ws.kin);
        let (kin, f_ext, aba) = (&ws.kin, &ws.f_ext, &mut ws.aba);
        self.articulated_body(aba, kin, pos, vel, &tau[jv..], f_ext, acc);
        Ok(())
    }

    /// The Jacobian `J` (6 × nv) of the spatial velocity of the frame at point `p_BoBp_B`
    /// (body coordinates) of body `i` with the body's axes, measured in the world, angular
    /// first: `V_WBp_E = J(q) v`, `E` per [`Expressed`]. The columns of joints that are not
    /// ancestors of body i are zero; for a floating base the first six columns act on the
    /// base twist `(ω_B; v_B)`. With [`Expressed::Body`] and the body origin, `Jᵀ f` maps a
    /// body wrench `(m; f)` at the origin in body coordinates to generalized forces (the
    /// `f_ext` convention of [`Multibody::inverse_dynamics`]).
    ///
    /// Allocates the result and a workspace; [`Multibody::jacobian_with`] does not.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] for a position of the wrong length, [`Error::Index`] for a body
    /// beyond n.
    pub fn jacobian(
        &self,
        pos: &[f64],
        i: usize,
        p_bobp_b: &Point3<f64>,
        expressed: Expressed,
    ) -> Result<Matrix6xX<f64>> {
        let mut j = Matrix6xX::zeros(self.nv());
        self.jacobian_with(&mut self.workspace(), pos, i, p_bobp_b, expressed, &mut j)?;
        Ok(j)
    }

    /// As [`Multibody::jacobian`], into `j` (6 × nv) with a kept workspace.
    ///
    /// # Errors
    /// As [`Multibody::jacobian`]; [`Error::DimensionMismatch`] for `j` without nv columns.
    pub fn jacobian_with(
        &self,
        ws: &mut DynamicsWorkspace,
        pos: &[f64],
        i: usize,
        p_bobp_b: &Point3<f64>,
        expressed: Expressed,
        j: &mut Matrix6xX<f64>,
    ) -> Result<()> {
        check_len("position", pos.len(), self.nq())?;
        self.check_body(i)?;
        check_len("jacobian columns", j.ncols(), self.nv())?;
        ws.zero_vel.clear();
        ws.zero_vel.resize(self.nv(), 0.0);
        self.kinematics_into(pos, &ws.zero_vel, &mut ws.kin);
        let pose = &ws.kin.pose;
        let p_w = (pose[i] * p_bobp_b).coords;
        j.fill(0.0);
        let mut k = i;
        while k != 0 {
            let col = world_column(&pose[k], &self.motion_subspace(k), &p_w);
            j.set_column(self.vcol(k), &col);
            k = self.bodies[k - 1].parent;
        }
        if self.is_floating() {
            for c in 0..6 {
                let mut e = Vector6::zeros();
                e[c] = 1.0;
                j.set_column(c, &world_column(&pose[0], &e, &p_w));
            }
        }
        if expressed == Expressed::Body {
            let r_bw = pose[i].rotation.inverse().to_rotation_matrix();
            for mut col in j.column_iter_mut() {
                let w = r_bw * Vector3::new(col[0], col[1], col[2]);
                let v = r_bw * Vector3::new(col[3], col[4], col[5]);
                col.copy_from(&Vector6::new(w.x, w.y, w.z, v.x, v.y, v.z));
            }
        }
        Ok(())
    }

    /// The translational Jacobian (3 × nv) of the point `p_BoBp_B` of body `i` in world
    /// coordinates: `v_WBp_W = J(q) v` (rows 3..6 of [`Multibody::jacobian`] with
    /// [`Expressed::World`]); `Jᵀ f_W` is the generalized force of a world force applied at
    /// the point.
    ///
    /// # Errors
    /// As [`Multibody::jacobian`].
    pub fn point_jacobian(
        &self,
        pos: &[f64],
        i: usize,
        p_bobp_b: &Point3<f64>,
    ) -> Result<Matrix3xX<f64>> {
        let j = self.jacobian(pos, i, p_bobp_b, Expressed::World)?;
        Ok(j.fixed_rows::<3>(3).into_owned())
    }

    /// Pose `X_WB` of body i at a configuration.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] for a position of the wrong length, [`Error::Index`] for a body
    /// beyond n.
    pub fn body_pose(&self, pos: &[f64], i: usize) -> Result<Isometry3<f64>> {
        check_len("position", pos.len(), self.nq())?;
        self.check_body(i)?;
        Ok(self.kinematics(pos, &vec![0.0; self.nv()]).pose[i])
    }

    /// Kinetic, gravitational and spring energy at a state (J).
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] for inputs of the wrong length.
    pub fn energy(&self, pos: &[f64], vel: &[f64]) -> Result<Energy> {
        self.check_state(pos, vel)?;
        let kin = self.kinematics(pos, vel);
        Ok(Energy {
            kinetic: self.kinetic_energy(&kin),
            gravitational: self.potential_energy(&kin),
            spring: self.spring_energy(pos),
        })
    }

    /// The configuration reached from `pos` after `dt` (s) at constant velocity `vel`
    /// (`pos ⊕ dt·vel`): the base moves along the SE(3) exponential of its body twist,
    /// `X_WB(dt) = X_WB exp(dt [ω_B; v_B])` (Pinocchio's `integrate`), joints by `q + dt q̇`.
    /// The base quaternion of the result is unit; its derivative at `dt = 0` is
    /// [`Multibody::position_rate`].
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] for inputs of the wrong length, [`Error::NonFinite`] for a
    /// non-finite `dt`.
    pub fn integrate(&self, pos: &[f64], vel: &[f64], dt: f64) -> Result<Vec<f64>> {
        self.check_state(pos, vel)?;
        crate::error::finite("dt", dt)?;
        let mut out = pos.to_vec();
        self.integrate_into(pos, vel, dt, &mut out);
        Ok(out)
    }

    /// [`Multibody::integrate`] into `out` (length nq; unchecked lengths).
    pub(crate) fn integrate_into(&self, pos: &[f64], vel: &[f64], dt: f64, out: &mut [f64]) {
        let (jo, jv) = (self.joint_offset(), self.joint_velocity_offset());
        if self.is_floating() {
            let w = Vector3::new(vel[0], vel[1], vel[2]) * dt;
            let v = Vector3::new(vel[3], vel[4], vel[5]) * dt;
            let x = self.base_pose(pos) * se3_exp(&w, &v);
            let (t, r) = (x.translation.vector, x.rotation);
            out[0..7].copy_from_slice(&[t.x, t.y, t.z, r.w, r.i, r.j, r.k]);
        }
        for k in 0..self.joint_count() {
            out[jo + k] = pos[jo + k] + dt * vel[jv + k];
        }
    }
}
