//! The linear solves of a linearly implicit step: the articulated-body algorithm on the tree
//! with added body inertias and joint terms, at zero velocity and without gravity, split into
//! a factorisation (the articulated inertias, once per matrix) and solves (the force passes,
//! once per right-hand side).

use nalgebra::{LU, Matrix6, U6, Vector6};

use super::{Kinematics, Multibody};

/// The factorisation of `M(q) + Σ_b J_bᵀ A_b J_b + diag(d)` by
/// [`Multibody::factor_augmented`]: per joint the column `U_i = Iᴬ_i S_i`, the row
/// `Ũ_iᵀ = S_iᵀ Iᴬ_i` (they differ when an `A_b` is unsymmetric) and `D_i = S_iᵀ Iᴬ_i S_i +
/// d_i`, and the LU factors of the base's articulated inertia (floating base).
#[derive(Clone, Debug, Default)]
pub(crate) struct AugmentedFactor {
    ia: Vec<Matrix6<f64>>,
    u_vec: Vec<Vector6<f64>>,
    u_row: Vec<Vector6<f64>>,
    d: Vec<f64>,
    base: Option<LU<f64, U6, U6>>,
    pa: Vec<Vector6<f64>>,
    u: Vec<f64>,
    a: Vec<Vector6<f64>>,
}

impl Multibody {
    /// Factor `(M(q) + Σ_b J_bᵀ A_b J_b + diag(d))` by the inertia pass of the
    /// articulated-body algorithm (Featherstone 2008, Table 7.1) with the body inertias
    /// `I_b + A_b` and the joint terms `D_i = Sᵢᵀ Iᴬᵢ Sᵢ + dᵢ` (Gaussian elimination along the
    /// tree, without pivoting). `J_b` is the body-coordinate Jacobian of body b at its origin
    /// ([`Multibody::jacobian`] with `Expressed::Body`), so `A_b` (6×6, body coordinates,
    /// angular first; need not be symmetric) is a stiffness or damping acting on the body's
    /// twist; `d ≥ 0` (length n) acts on the joint velocities. The pivots `D_i` are positive
    /// when the `A_b` have positive semi-definite symmetric parts. The transforms are those of `kin` (the kinematics at `q`). O(n), no
    /// allocation once `f` has grown; the matrix is never formed.
    pub(crate) fn factor_augmented(
        &self,
        f: &mut AugmentedFactor,
        kin: &Kinematics,
        added_inertia: &[Matrix6<f64>],
        added_joint: &[f64],
    ) {
        let n = self.joint_count();
        let xm = &kin.xm;
        let AugmentedFactor {
            ia,
            u_vec,
            u_row,
            d,
            base,
            ..
        } = f;
        ia.clear();
        for i in 0..=n {
            ia.push(self.spatial[i] + added_inertia[i]);
        }
        u_vec.clear();
        u_vec.resize(n + 1, Vector6::zeros());
        u_row.clear();
        u_row.resize(n + 1, Vector6::zeros());
        d.clear();
        d.resize(n + 1, 0.0);
        for i in (1..=n).rev() {
            let ui = self.times_subspace(i, &ia[i]);
            let ri = self.times_subspace(i, &ia[i].transpose());
            let di = self.subspace_dot(i, &ui) + added_joint[i - 1];
            let i_a = ia[i] - (ui / di) * ri.transpose();
            let parent = self.bodies[i - 1].parent;
            xm[i].add_congruence(&i_a, false, &mut ia[parent]);
            u_vec[i] = ui;
            u_row[i] = ri;
            d[i] = di;
        }
        *base = self.is_floating().then(|| ia[0].lu());
    }

    /// Solve with a factorisation of [`Multibody::factor_augmented`] (same `kin`):
    /// `x = (M + Σ J_bᵀ A_b J_b + diag(d))⁻¹ ([0₆; τ] + Σ_b J_bᵀ w_b)`, body wrenches `w_b`
    /// `(m; f)` in body coordinates about the body origin (length n + 1), `τ` of length n,
    /// `x` of length nv.
    pub(crate) fn solve_augmented(
        &self,
        f: &mut AugmentedFactor,
        kin: &Kinematics,
        tau: &[f64],
        wrench: &[Vector6<f64>],
        x: &mut [f64],
    ) {
        let n = self.joint_count();
        let jv = self.joint_velocity_offset();
        let xm = &kin.xm;
        let AugmentedFactor {
            u_vec,
            u_row,
            d,
            base,
            pa,
            u,
            a,
            ..
        } = f;
        pa.clear();
        pa.extend(wrench.iter().map(|w| -w));
        u.clear();
        u.resize(n + 1, 0.0);
        for i in (1..=n).rev() {
            let uu = tau[i - 1] - self.subspace_dot(i, &pa[i]);
            let p_a = pa[i] + u_vec[i] * (uu / d[i]);
            let parent = self.bodies[i - 1].parent;
            pa[parent] += xm[i].force_to_parent(&p_a);
            u[i] = uu;
        }
        a.clear();
        a.resize(n + 1, Vector6::zeros());
        if self.is_floating() {
            let rhs = -pa[0];
            // Iᴬ_0 is the base's spatial inertia (> 0) plus positive semi-definite terms
            let a0 = base
                .as_ref()
                .and_then(|lu| lu.solve(&rhs))
                .unwrap_or_else(Vector6::zeros);
            a[0] = a0;
            x[0..6].copy_from_slice(a0.as_slice());
        }
        for i in 1..=n {
            let parent = self.bodies[i - 1].parent;
            let ap = xm[i].motion(&a[parent]);
            let qdd = (u[i] - u_row[i].dot(&ap)) / d[i];
            a[i] = ap + self.motion_subspace(i) * qdd;
            x[jv + i - 1] = qdd;
        }
    }

    /// The body twists `J_b v` of every body for a joint-space velocity `v` (length nv) into
    /// `out` (length n + 1), with the transforms of `kin`.
    pub(crate) fn body_twists(&self, kin: &Kinematics, v: &[f64], out: &mut Vec<Vector6<f64>>) {
        let jv = self.joint_velocity_offset();
        out.clear();
        out.push(if self.is_floating() {
            Vector6::from_column_slice(&v[0..6])
        } else {
            Vector6::zeros()
        });
        for i in 1..=self.joint_count() {
            let t = kin.xm[i].motion(&out[self.bodies[i - 1].parent])
                + self.motion_subspace(i) * v[jv + i - 1];
            out.push(t);
        }
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{DMatrix, DVector, Matrix3x6, Point3, Vector3};

    use super::*;
    use crate::multibody::Expressed;
    use crate::{Hexapod, LegConcept};

    /// Dense LU of a ≤ 60 × 60 well-conditioned matrix against the O(n) recursion: round-off.
    const SOLVE_TOL: f64 = 1e-10;

    #[test]
    fn augmented_solve_matches_the_dense_matrix() {
        for concept in LegConcept::ALL {
            let hex = Hexapod::preset(concept).unwrap();
            let mb = hex.multibody();
            let (nq, nv, n) = (mb.nq(), mb.nv(), mb.joint_count());
            // a non-trivial configuration: every joint moved, base tilted
            let mut pos = vec![0.0; nq];
            pos[3] = 1.0;
            for (k, p) in pos[7..].iter_mut().enumerate() {
                *p = 0.05 * ((k as f64) * 0.7).sin();
            }
            pos[4] = 0.1;
            let norm = (pos[3] * pos[3] + pos[4] * pos[4]).sqrt();
            pos[3] /= norm;
            pos[4] /= norm;
            let vel = vec![0.0; nv];
            let kin = mb.kinematics(&pos, &vel);
            // added terms: a foot-like point damper on three bodies, joint terms on all
            let mut added = vec![Matrix6::zeros(); n + 1];
            let mut dense = mb.mass_matrix(&pos).unwrap();
            let mut rhs = DVector::zeros(nv);
            let mut wrench = vec![Vector6::zeros(); n + 1];
            for (j, &b) in [n / 3, 2 * n / 3, n].iter().enumerate() {
                let p = Point3::new(0.01, -0.02, -0.1);
                // unsymmetric, like the friction's dependence on the normal velocity
                let c =
                    nalgebra::Matrix3::new(300.0, 20.0, -80.0, 20.0, 150.0, 40.0, 0.0, 0.0, 900.0);
                let r = kin.pose[b].rotation.to_rotation_matrix().into_inner();
                let mut phi = Matrix3x6::zeros();
                phi.fixed_view_mut::<3, 3>(0, 0)
                    .copy_from(&(-r * crate::multibody::skew(&p.coords)));
                phi.fixed_view_mut::<3, 3>(0, 3).copy_from(&r);
                added[b] += phi.transpose() * c * phi;
                let jp = mb.point_jacobian(&pos, b, &p).unwrap();
                dense += jp.transpose() * c * &jp;
                let f = Vector3::new(1.0, -2.0, 3.0 + j as f64);
                wrench[b] = mb.wrench_of_point_force(&kin, b, &p, &f);
                rhs += jp.transpose() * f;
                // the body-Jacobian form of the same wrench
                let jb = mb
                    .jacobian(&pos, b, &Point3::origin(), Expressed::Body)
                    .unwrap();
                let via_body = jb.transpose() * wrench[b];
                assert!((via_body - jp.transpose() * f).amax() < 1e-12);
            }
            let d: Vec<f64> = (0..n).map(|k| 0.01 * (1.0 + (k % 4) as f64)).collect();
            let tau: Vec<f64> = (0..n).map(|k| (k as f64 * 0.3).cos()).collect();
            for k in 0..n {
                dense[(6 + k, 6 + k)] += d[k];
                rhs[6 + k] += tau[k];
            }
            let mut f = AugmentedFactor::default();
            mb.factor_augmented(&mut f, &kin, &added, &d);
            let mut x = vec![0.0; nv];
            mb.solve_augmented(&mut f, &kin, &tau, &wrench, &mut x);
            let expected = dense.lu().solve(&rhs).unwrap();
            let err = (DVector::from_vec(x) - &expected).amax() / expected.amax();
            assert!(err < SOLVE_TOL, "concept {}: {err:e}", concept.number());
            let _ = DMatrix::<f64>::zeros(1, 1);
        }
    }
}
