//! The linearly implicit fixed-step integrator of [`Hexapod::run`]
//! ([`Integrator::LinearlyImplicit`]): the two-stage Rosenbrock-W method ROS2 (Verwer,
//! Spee, Blom and Hundsdorfer, SIAM J. Sci. Comput. 20, 1999), second order for any
//! approximation W of the Jacobian and L-stable, γ = 1 + 1/√2:
//!
//! ```text
//! (I − γ h W) k₁ = F(y)
//! (I − γ h W) k₂ = F(y ⊕ h k₁) − 2 k₁
//! y⁺ = y ⊕ h (3/2 k₁ + 1/2 k₂)
//! ```
//!
//! on `y = (q, v, CPG, ledger)` with tangent increments (the base moves along the SE(3)
//! exponential of its body twist). W acts on the mechanics only,
//! `W = [0 1; −M⁻¹K −M⁻¹D]`, with `D` and `K` the velocity and position Jacobians
//! (sign-reversed) of the stiff forces: joint dampers and springs, the hip servos' k_d and
//! k_p (while not saturated), and per stance foot the normal contact damping and stiffness
//! and the regularised friction's tangential damping `μ F_n (1/s − v_t v_tᵀ/s³)`,
//! `s = √(|v_t|² + v_s²)`, and its dependence on the normal force `μ (v_t/s) ∂F_n` (through
//! the foot Jacobian as `Jᵀ C J`; unsymmetric). Feet that reach the ground within the step
//! at their present velocity get the terms of their predicted normal force (a W-method keeps
//! its order with any W; these keep the touch-down step stable). The Coriolis and geometric
//! terms are left out. For the CPG and the ledger flows W = 0 (the method is then Heun's).
//! Each stage's mechanical increment solves
//!
//! ```text
//! (M + γh D̃) z = γh (D̃ r_v + K r_q),   D̃ = D + γh K,   k_v = r_v − z,   k_q = r_q + γh k_v
//! ```
//!
//! for the stage's right-hand side `(r_q, r_v)`; `M + γh D̃` is never formed: the body terms
//! `Jᵀ C J` join the foot bodies' spatial inertias and the joint terms the articulated joint
//! inertias of one articulated-body inertia pass per step (O(n)), each stage one force pass.
//!
//! The scheme's energy error is booked as the ledger line
//! [`Ledger::numerical_dissipation`]: per step, the stored energy at its start plus the
//! booked net flow (h × the mean of the two stages' net powers) minus the stored energy at
//! its end.

use nalgebra::{Matrix3, Matrix3x6, Matrix6, Vector3, Vector6};
use phs_core::ode::SolverStats;

use super::{Hexapod, JointRole, Ledger, RunOptions, RunOutcome, Sample};
use crate::Result;
use crate::gait::LEG_COUNT;
use crate::multibody::{AugmentedFactor, DynamicsWorkspace};

/// γ of ROS2: 1 + 1/√2 (L-stable).
const GAMMA: f64 = 1.0 + std::f64::consts::FRAC_1_SQRT_2;

/// The W terms of one stance foot: its body, the map Φ = R [−[p] 1] of the body twist to the
/// foot point's world velocity, `C̃ = C + γh K` (world, 3×3) and K's only non-zero column,
/// the one of the foot height.
#[derive(Clone, Copy, Debug)]
struct FootTerms {
    body: usize,
    phi: Matrix3x6<f64>,
    c: Matrix3<f64>,
    k_height: Vector3<f64>,
}

/// Buffers of the fixed-step integrator, sized once per run.
struct StepScratch {
    ws: DynamicsWorkspace,
    ws2: DynamicsWorkspace,
    factor: AugmentedFactor,
    dx1: Vec<f64>,
    dx2: Vec<f64>,
    stage: Vec<f64>,
    added: Vec<Matrix6<f64>>,
    added_joint: Vec<f64>,
    joint_d: Vec<f64>,
    joint_k: Vec<f64>,
    feet: [Option<FootTerms>; LEG_COUNT],
    tau_y: Vec<f64>,
    wrench_y: Vec<Vector6<f64>>,
    tw_v: Vec<Vector6<f64>>,
    tw_q: Vec<Vector6<f64>>,
    z: Vec<f64>,
    r_q: Vec<f64>,
    r_v: Vec<f64>,
    k1q: Vec<f64>,
    k1v: Vec<f64>,
    k2q: Vec<f64>,
    k2v: Vec<f64>,
}

/// What a fixed-step run hands to [`Hexapod::run`]'s assembly of the result.
pub(super) struct FixedStepRun {
    pub samples: Vec<Sample>,
    /// The states at the samples ([`RunOptions::record_states`]), else empty.
    pub states: Vec<Vec<f64>>,
    pub outcome: RunOutcome,
    pub ledger_start: Ledger,
    pub ledger_end: Ledger,
    pub stats: SolverStats,
}

impl Hexapod {
    fn step_scratch(&self) -> StepScratch {
        let n1 = self.mb.body_count();
        let nv = self.mb.nv();
        let dim = self.offsets().3;
        StepScratch {
            ws: self.mb.workspace(),
            ws2: self.mb.workspace(),
            factor: AugmentedFactor::default(),
            dx1: vec![0.0; dim],
            dx2: vec![0.0; dim],
            stage: vec![0.0; dim],
            added: vec![Matrix6::zeros(); n1],
            added_joint: vec![0.0; n1 - 1],
            joint_d: vec![0.0; n1 - 1],
            joint_k: vec![0.0; n1 - 1],
            feet: [None; LEG_COUNT],
            tau_y: vec![0.0; n1 - 1],
            wrench_y: vec![Vector6::zeros(); n1],
            tw_v: Vec::with_capacity(n1),
            tw_q: Vec::with_capacity(n1),
            z: vec![0.0; nv],
            r_q: vec![0.0; nv],
            r_v: vec![0.0; nv],
            k1q: vec![0.0; nv],
            k1v: vec![0.0; nv],
            k2q: vec![0.0; nv],
            k2v: vec![0.0; nv],
        }
    }

    /// Assemble and factor `M + γh D̃` at the state whose evaluation is in `sc.ws`, `sc.dx1`
    /// (servo torques and contact forces of that evaluation in `servo`, `forces`).
    fn factor_w(
        &self,
        h: f64,
        gh: f64,
        servo_torques: &[super::HipTorques; LEG_COUNT],
        forces: &[nalgebra::Vector3<f64>; LEG_COUNT],
        sc: &mut StepScratch,
    ) {
        let kin = &sc.ws.kin;
        let servo = &self.params.servo;
        for (k, role) in self.roles.iter().enumerate() {
            let spring = &self.mb.bodies()[k].spring;
            let (mut kk, mut cc) = (spring.stiffness, spring.damping);
            let u = match role {
                JointRole::HipLift(i) => Some(servo_torques[*i].lift),
                JointRole::HipForeAft(i) => Some(servo_torques[*i].fore_aft),
                _ => None,
            };
            if u.is_some_and(|u| u.abs() < servo.torque_limit) {
                kk += servo.kp;
                cc += servo.kd;
            }
            sc.joint_k[k] = kk;
            sc.joint_d[k] = cc + gh * kk;
            sc.added_joint[k] = gh * sc.joint_d[k];
        }
        sc.added.fill(Matrix6::zeros());
        let cp = &self.params.contact;
        for i in 0..LEG_COUNT {
            sc.feet[i] = None;
            let b = self.foot_body[i];
            let p = self.foot_point[i].coords;
            let v = self.mb.point_velocity(kin, b, &self.foot_point[i]);
            // a foot in stance, or one that reaches the ground within the step at its
            // present velocity (touch-down: its normal force, about k δ − c ż, would act on
            // the second stage without the implicit terms)
            let z_end = self.mb.point_position(kin, b, &self.foot_point[i]).z + h * v.z;
            let normal = if forces[i].z > 0.0 {
                forces[i].z
            } else if z_end < 0.0 {
                (-cp.stiffness * z_end - cp.damping * v.z).max(0.0)
            } else {
                0.0
            };
            if normal <= 0.0 {
                continue;
            }
            let s = (v.x * v.x + v.y * v.y + cp.slip_velocity * cp.slip_velocity).sqrt();
            let mu_fn = cp.friction * normal;
            // C̃ = −∂F/∂v_foot − γh ∂F/∂p_foot, F_t = −μ F_n v_t/s with F_n = k δ − c ż:
            // −∂F_t/∂v_t = μ F_n (1/s − v_t v_tᵀ/s³), −∂F_t/∂ż − γh ∂F_t/∂z = −μ (c + γh k) v_t/s,
            // −∂F_n/∂ż − γh ∂F_n/∂z = c + γh k
            let mut c = Matrix3::zeros();
            let cn = cp.damping + gh * cp.stiffness;
            if s > 0.0 {
                let s3 = s * s * s;
                c[(0, 0)] = mu_fn * (1.0 / s - v.x * v.x / s3);
                c[(1, 1)] = mu_fn * (1.0 / s - v.y * v.y / s3);
                c[(0, 1)] = -mu_fn * v.x * v.y / s3;
                c[(1, 0)] = c[(0, 1)];
                c[(0, 2)] = -cp.friction * cn * v.x / s;
                c[(1, 2)] = -cp.friction * cn * v.y / s;
            }
            c[(2, 2)] = cn;
            let r = kin.pose[b].rotation.to_rotation_matrix().into_inner();
            let mut phi = Matrix3x6::zeros();
            phi.fixed_view_mut::<3, 3>(0, 0)
                .copy_from(&(-r * crate::multibody::skew(&p)));
            phi.fixed_view_mut::<3, 3>(0, 3).copy_from(&r);
            sc.added[b] += phi.transpose() * (c * gh) * phi;
            sc.feet[i] = Some(FootTerms {
                body: b,
                phi,
                c,
                // s = 0 only for an underflowing v_s (then the friction is 0)
                k_height: if s > 0.0 {
                    Vector3::new(
                        -cp.friction * cp.stiffness * v.x / s,
                        -cp.friction * cp.stiffness * v.y / s,
                        cp.stiffness,
                    )
                } else {
                    Vector3::new(0.0, 0.0, cp.stiffness)
                },
            });
        }
        self.mb
            .factor_augmented(&mut sc.factor, kin, &sc.added, &sc.added_joint);
    }

    /// One stage's mechanical increment `(k_q, k_v)` for the right-hand side `(r_q, r_v)` in
    /// `sc.r_q`, `sc.r_v` (see the module documentation), into `sc.k1q`, `sc.k1v` (`sc.k2q`,
    /// `sc.k2v` for the `second` stage).
    fn w_solve(&self, gh: f64, sc: &mut StepScratch, second: bool) {
        let jv = self.mb.joint_velocity_offset();
        let kin = &sc.ws.kin;
        for k in 0..self.roles.len() {
            sc.tau_y[k] = gh * (sc.joint_d[k] * sc.r_v[jv + k] + sc.joint_k[k] * sc.r_q[jv + k]);
        }
        sc.wrench_y.fill(Vector6::zeros());
        self.mb.body_twists(kin, &sc.r_v, &mut sc.tw_v);
        self.mb.body_twists(kin, &sc.r_q, &mut sc.tw_q);
        for ft in sc.feet.iter().flatten() {
            let mut g = ft.c * (ft.phi * sc.tw_v[ft.body]);
            g += ft.k_height * (ft.phi * sc.tw_q[ft.body]).z;
            sc.wrench_y[ft.body] += ft.phi.transpose() * (g * gh);
        }
        self.mb
            .solve_augmented(&mut sc.factor, kin, &sc.tau_y, &sc.wrench_y, &mut sc.z);
        let (kq, kv) = if second {
            (&mut sc.k2q, &mut sc.k2v)
        } else {
            (&mut sc.k1q, &mut sc.k1v)
        };
        for j in 0..sc.z.len() {
            kv[j] = sc.r_v[j] - sc.z[j];
            kq[j] = sc.r_q[j] + gh * kv[j];
        }
    }

    /// One ROS2 step of length `h` from `x` (time `t`) into `out`; returns the stored energy
    /// at `x` (J) and the booked net power of the step (W, the mean of the stages').
    fn implicit_step(
        &self,
        t: f64,
        h: f64,
        x: &[f64],
        out: &mut [f64],
        sc: &mut StepScratch,
    ) -> (f64, f64) {
        let (nq, v_end, c_end, _) = self.offsets();
        let (pos, vel) = (&x[..nq], &x[nq..v_end]);
        let gh = GAMMA * h;
        let net = |l: &[f64]| l[0] + l[1] - l[2] - l[3] - l[4];
        // stage 1
        let ev = self.evaluate(t, x, &mut sc.dx1, &mut sc.ws);
        let kin = &sc.ws.kin;
        let stored = self.mb.kinetic_energy(kin)
            + self.mb.potential_energy(kin)
            + self.mb.spring_energy(pos)
            + ev.contact_energy;
        let p1 = net(&sc.dx1[c_end..]);
        self.factor_w(h, gh, &ev.servo, &ev.forces, sc);
        sc.r_q.copy_from_slice(vel);
        sc.r_v.copy_from_slice(&sc.dx1[nq..v_end]);
        self.w_solve(gh, sc, false);
        // stage 2 at y ⊕ h k₁
        self.mb.integrate_into(pos, &sc.k1q, h, &mut sc.stage[..nq]);
        for j in 0..vel.len() {
            sc.stage[nq + j] = vel[j] + h * sc.k1v[j];
        }
        for j in v_end..x.len() {
            sc.stage[j] = x[j] + h * sc.dx1[j];
        }
        self.evaluate(t + h, &sc.stage, &mut sc.dx2, &mut sc.ws2);
        let p2 = net(&sc.dx2[c_end..]);
        for j in 0..vel.len() {
            sc.r_q[j] = sc.stage[nq + j] - 2.0 * sc.k1q[j];
            sc.r_v[j] = sc.dx2[nq + j] - 2.0 * sc.k1v[j];
        }
        self.w_solve(gh, sc, true);
        // y⁺ = y ⊕ h (3/2 k₁ + 1/2 k₂)
        for j in 0..vel.len() {
            sc.z[j] = 1.5 * sc.k1q[j] + 0.5 * sc.k2q[j];
            out[nq + j] = vel[j] + h * (1.5 * sc.k1v[j] + 0.5 * sc.k2v[j]);
        }
        self.mb.integrate_into(pos, &sc.z, h, &mut out[..nq]);
        for j in v_end..x.len() {
            out[j] = x[j] + 0.5 * h * (sc.dx1[j] + sc.dx2[j]);
        }
        (stored, 0.5 * (p1 + p2))
    }

    /// The fall events `[body height − fall height, up_z − cos(max tilt)]` at `x`.
    fn fall_functions(&self, x: &[f64], opts: &RunOptions) -> [f64; 2] {
        let pose = self.mb.base_pose(&x[..self.mb.nq()]);
        let r = pose.rotation.to_rotation_matrix();
        [
            pose.translation.vector.z - opts.fall_height,
            r.matrix()[(2, 2)] - opts.max_tilt.cos(),
        ]
    }

    /// [`Hexapod::run`] with [`Integrator::LinearlyImplicit`]: steps of `sample_dt / ⌈sample_dt
    /// / step⌉` (a whole number per sample), fall events detected at step ends and timed by
    /// linear interpolation within the step.
    pub(super) fn run_fixed_step(
        &self,
        opts: &RunOptions,
        step: f64,
        x0: &[f64],
    ) -> Result<FixedStepRun> {
        let per_sample = (opts.sample_dt / step).ceil().max(1.0) as usize;
        let h = opts.sample_dt / per_sample as f64;
        let n_samples = (opts.duration / opts.sample_dt).floor() as usize;
        let total = n_samples * per_sample;
        let budget = opts.step_budget();
        if total > budget {
            return Err(phs_core::Error::TooManySteps {
                max_steps: budget,
                t: 0.0,
            }
            .into());
        }
        let mut sc = self.step_scratch();
        let mut x = x0.to_vec();
        let mut next = x0.to_vec();
        let mut samples = Vec::with_capacity(n_samples + 1);
        samples.push(self.sample(0.0, x0));
        let mut states = Vec::new();
        if opts.record_states {
            states.reserve(n_samples + 1);
            states.push(x0.to_vec());
        }
        // the booked defect up to the last step start, and that step's start energy and flow
        let mut defect = 0.0;
        let mut last = None;
        let ledger_at = |t: f64, x: &[f64], defect: f64, last: Option<(f64, f64)>| {
            let mut l = self.ledger(t, x);
            let tail = last.map_or(0.0, |(e, p): (f64, f64)| e + h * p - l.stored());
            l.numerical_dissipation = defect + tail;
            l
        };
        // the window starts at the first sample at or after `settle` (as `settle_index`)
        let mut ledger_start = ledger_at(0.0, x0, 0.0, None);
        let mut window_started = samples[0].t >= opts.settle - 1e-12;
        let mut g_prev = self.fall_functions(x0, opts);
        let mut outcome = RunOutcome::Completed;
        let mut t_end = 0.0;
        let mut steps = 0;
        for k in 0..total {
            let t = k as f64 * h;
            let (e, p) = self.implicit_step(t, h, &x, &mut next, &mut sc);
            if let Some((e0, p0)) = last {
                defect += e0 + h * p0 - e;
            }
            last = Some((e, p));
            std::mem::swap(&mut x, &mut next);
            steps += 1;
            let t1 = (k + 1) as f64 * h;
            t_end = t1;
            let g = self.fall_functions(&x, opts);
            if let Some(j) = (0..2).find(|&j| g_prev[j] > 0.0 && g[j] <= 0.0) {
                let te = t + h * g_prev[j] / (g_prev[j] - g[j]);
                outcome = self.fell(te, &x, j);
                t_end = te;
                break;
            }
            g_prev = g;
            if (k + 1) % per_sample == 0 {
                samples.push(self.sample(t1, &x));
                if opts.record_states {
                    states.push(x.clone());
                }
                if !window_started && t1 >= opts.settle - 1e-12 {
                    ledger_start = ledger_at(t1, &x, defect, last);
                    window_started = true;
                }
            }
        }
        let ledger_end = ledger_at(t_end, &x, defect, last);
        let stats = SolverStats {
            steps,
            rhs_evals: 2 * steps,
            jac_evals: steps,
            lu_decompositions: steps,
            event_evals: steps,
            ..SolverStats::default()
        };
        Ok(FixedStepRun {
            samples,
            states,
            outcome,
            ledger_start,
            ledger_end,
            stats,
        })
    }
}
