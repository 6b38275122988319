//! The compliant-leg hexapod of report §2.3 (see [`Hexapod`]).

use std::f64::consts::TAU;

use nalgebra::{
    Isometry3, Matrix3, Matrix3xX, Point3, Translation3, Unit, UnitQuaternion, Vector3, Vector6,
};
use phs_core::ode::{
    Direction, EventFunctions, Method, OdeSystem, Record, SolverOptions, SolverStats, StopReason,
    solve,
};
use screw_zmp::{GroundPlane, PointContact, ZmpOptions, center_of_pressure};

use crate::cpg::{Cpg, CpgCommand, CpgParams, HipMap, HipTarget, MAX_CPG_DIM, OscillatorModel};
use crate::error::{in_range, non_negative, positive};
use crate::gait::{LEG_COUNT, Leg};
use crate::multibody::{
    Base, Body, DynamicsWorkspace, JointKind, JointSpring, Multibody, RigidInertia,
};
use crate::{Error, Result};

mod stepper;

/// The three leg concepts of report §2.3.2 (Figures 2.16–2.18).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum LegConcept {
    /// Concept 1 (Fig. 2.16): two segments joined by a passive prismatic spring–damper, a 3D
    /// SLIP leg. Passive DOF: 1.
    Slip,
    /// Concept 2 (Fig. 2.17): insect-inspired; passive 1-DOF rotational femur–coxa joint,
    /// passive 2-DOF rotational tibia–femur joint, a linear "tarsus" joint. Passive DOF: 4.
    Insect,
    /// Concept 3 (Fig. 2.18): two segments joined by a rotational knee (fore-aft), a linear
    /// foot spring and an upper lateral spring. Passive DOF: 3.
    Knee,
}

impl LegConcept {
    /// All concepts in report order.
    pub const ALL: [LegConcept; 3] = [LegConcept::Slip, LegConcept::Insect, LegConcept::Knee];

    /// The report's number of the concept (1, 2, 3).
    pub fn number(self) -> u32 {
        match self {
            LegConcept::Slip => 1,
            LegConcept::Insect => 2,
            LegConcept::Knee => 3,
        }
    }
}

/// The decoupler between hip and leg (report §2.3.2): a planar joint in the leg's sagittal
/// plane (translations along the leg's x and z axes, rotation about its y axis) with springs
/// and dampers.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DecouplerParams {
    /// Translational stiffness (N/m), default 5000.
    pub stiffness: f64,
    /// Rotational stiffness (N·m/rad), default 20.
    pub rotational_stiffness: f64,
    /// Translational damping (N·s/m), default 10.
    pub damping: f64,
    /// Rotational damping (N·m·s/rad), default 0.05.
    pub rotational_damping: f64,
}

impl Default for DecouplerParams {
    fn default() -> Self {
        Self {
            stiffness: 5000.0,
            rotational_stiffness: 20.0,
            damping: 10.0,
            rotational_damping: 0.05,
        }
    }
}

/// Servo-like PD position control of the hip DOF:
/// `τ = clamp(k_p (q_d − q) + k_d (q̇_d − q̇), ±τ_max)`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ServoParams {
    /// Proportional gain k_p (N·m/rad), default 20.
    pub kp: f64,
    /// Derivative gain k_d (N·m·s/rad), default 0.15.
    pub kd: f64,
    /// Torque limit τ_max (N·m), default 3.
    pub torque_limit: f64,
    /// Motor constant k_m = k_t/√R including the gear (N·m/√W), default 1 (a ~0.02 N·m/√W
    /// DC motor behind a 50:1 gear): the electrical
    /// power is `P_el = τ q̇ + τ²/k_m²`, counted when positive (no regeneration).
    pub motor_constant: f64,
    /// Reflected rotor inertia of each hip motor (kg·m²), default 2·10⁻⁴, modelled as an
    /// isotropic inertia of the 5 g hip link it drives. Without it the decoupler leaves a
    /// hip-link mode of ~10⁻⁷ kg·m² under the servo's k_d (a time constant of µs).
    pub armature: f64,
}

impl Default for ServoParams {
    fn default() -> Self {
        Self {
            kp: 20.0,
            kd: 0.15,
            torque_limit: 3.0,
            motor_constant: 1.0,
            armature: 2e-4,
        }
    }
}

/// Foot–ground point contact (report §2.3.2), ground plane z = 0:
///
/// ```text
/// δ = −z_foot (penetration),  F_n = max(0, k δ − c ż_foot) if δ > 0, else 0
/// F_t = −μ F_n v_t / sqrt(|v_t|² + v_s²)        (regularised Coulomb friction)
/// ```
///
/// The regularisation replaces stick–slip by a steep viscous law below the slip velocity v_s:
/// see `docs/models/hexapod.md`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ContactParams {
    /// Normal stiffness k (N/m), default 2·10⁴.
    pub stiffness: f64,
    /// Normal damping c (N·s/m), default 100.
    pub damping: f64,
    /// Friction coefficient μ, default 0.8.
    pub friction: f64,
    /// Regularisation velocity v_s (m/s), default 0.05.
    pub slip_velocity: f64,
}

impl Default for ContactParams {
    fn default() -> Self {
        Self {
            stiffness: 2.0e4,
            damping: 100.0,
            friction: 0.8,
            slip_velocity: 0.05,
        }
    }
}

/// Parameters of the hexapod (SI units). Defaults: a 3 kg robot (report §2.3.3) with a
/// 2.4 kg main body and six 0.1 kg legs of 0.2 m.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct HexapodParams {
    /// Leg concept.
    pub concept: LegConcept,
    /// Main-body mass (kg), default 2.4 (the legs add 6 × 0.1 kg: 3 kg in total).
    pub body_mass: f64,
    /// Main-body box (m), default 0.36 × 0.16 × 0.05.
    pub body_size: Vector3<f64>,
    /// Fore-aft hip positions of the front, middle and hind legs (m), default ±0.14, 0.
    pub hip_x: [f64; 3],
    /// Lateral hip offset (m), default 0.08.
    pub hip_y: f64,
    /// Leg stiffness k_leg (N/m), default 3000: the passive joints get stiffnesses such that
    /// the leg's vertical stiffness at rest is about k_leg (see `docs/models/hexapod.md`).
    pub leg_stiffness: f64,
    /// Leg damping c_leg (N·s/m) per passive element, default 5 (rotational joints get
    /// c_leg d², d the lever arm).
    pub leg_damping: f64,
    /// Decoupler.
    pub decoupler: DecouplerParams,
    /// Hip servos.
    pub servo: ServoParams,
    /// Foot contact.
    pub contact: ContactParams,
    /// Gravity (m/s²), default [`crate::STANDARD_GRAVITY`] = 9.806 65; must be > 0 (the specific resistance divides by m g d).
    pub gravity: f64,
}

impl HexapodParams {
    /// Default parameters for a concept.
    pub fn new(concept: LegConcept) -> Self {
        Self {
            concept,
            body_mass: 2.4,
            body_size: Vector3::new(0.36, 0.16, 0.05),
            hip_x: [0.14, 0.0, -0.14],
            hip_y: 0.08,
            leg_stiffness: 3000.0,
            leg_damping: 5.0,
            decoupler: DecouplerParams::default(),
            servo: ServoParams::default(),
            contact: ContactParams::default(),
            gravity: crate::multibody::STANDARD_GRAVITY,
        }
    }

    /// Check every field.
    ///
    /// # Errors
    /// [`Error::NonFinite`], [`Error::NonPositive`], [`Error::OutOfRange`].
    pub fn validate(&self) -> Result<()> {
        positive("body_mass", self.body_mass)?;
        for &s in self.body_size.iter() {
            positive("body_size", s)?;
        }
        for &x in &self.hip_x {
            crate::error::finite("hip_x", x)?;
        }
        positive("hip_y", self.hip_y)?;
        positive("leg_stiffness", self.leg_stiffness)?;
        non_negative("leg_damping", self.leg_damping)?;
        let d = &self.decoupler;
        positive("decoupler stiffness", d.stiffness)?;
        positive("decoupler rotational_stiffness", d.rotational_stiffness)?;
        non_negative("decoupler damping", d.damping)?;
        non_negative("decoupler rotational_damping", d.rotational_damping)?;
        let s = &self.servo;
        positive("servo kp", s.kp)?;
        non_negative("servo kd", s.kd)?;
        positive("servo torque_limit", s.torque_limit)?;
        positive("motor_constant", s.motor_constant)?;
        positive("armature", s.armature)?;
        let c = &self.contact;
        positive("contact stiffness", c.stiffness)?;
        non_negative("contact damping", c.damping)?;
        in_range("friction", c.friction, 0.0, 10.0)?;
        positive("slip_velocity", c.slip_velocity)?;
        // g > 0: the hexapod stands on the ground, and the specific resistance divides by m g d
        positive("gravity", self.gravity)?;
        Ok(())
    }
}

/// What a joint of the [`Hexapod`] does (see [`Hexapod::joint_roles`]); the number is the
/// leg's [`Leg::index`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum JointRole {
    /// Hip lift DOF of the leg (PD servo).
    HipLift(usize),
    /// Hip fore-aft DOF of the leg (PD servo).
    HipForeAft(usize),
    /// A passive decoupler DOF of the leg (spring–damper).
    Decoupler(usize),
    /// A passive joint of the leg concept (spring–damper).
    Leg(usize),
}

/// The servo torques of one leg's hip (N·m), after the torque limit.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct HipTorques {
    /// On the hip lift joint.
    pub lift: f64,
    /// On the hip fore-aft joint.
    pub fore_aft: f64,
}

/// The forces acting on the hexapod's multibody at a state (see [`Hexapod::forces`]): with
/// them [`Multibody::accelerations`] reproduces the velocity part of the right-hand side.
#[derive(Clone, Debug, PartialEq)]
pub struct HexapodForces {
    /// Servo torques of each leg (index [`Leg::index`]).
    pub servo: [HipTorques; LEG_COUNT],
    /// Every joint's force (length n, N·m or N): passive springs and dampers plus the servo
    /// torques on the hip joints.
    pub joint: Vec<f64>,
    /// Contact force on each foot, applied at the foot point (world coordinates, N).
    pub contact: [Vector3<f64>; LEG_COUNT],
    /// World positions of the feet (m).
    pub feet: [Point3<f64>; LEG_COUNT],
    /// The contact forces as body wrenches (length n + 1; each in its body's coordinates about
    /// its origin, angular first): the `f_ext` of [`Multibody::accelerations`].
    pub body_wrenches: Vec<Vector6<f64>>,
}

/// Number of ledger quadrature states at the end of the [`Hexapod`] state.
pub const LEDGER_STATES: usize = 8;

/// The compliant-leg hexapod driven by a CPG: a floating-base [`Multibody`] with six legs,
/// PD hip servos following the CPG's [`HipMap`] targets, point contacts with the ground and an
/// energy ledger integrated along the motion.
///
/// ```text
/// state x = [multibody position (nq) | multibody velocity (nv) | CPG state | ledger (8)]
/// ledger  = [W_act⁺, W_act⁻, D_leg dampers, D_decoupler dampers, D_contact, E_electrical,
///            E_leg springs stored (Σ legs ∫ max(0, P_s)), E_leg springs returned (∫ max(0, −P_s))]
/// closure: ΔE_kin + ΔE_pot + ΔV_joint springs + ΔV_contact = W_act⁺ + W_act⁻ − D_leg − D_dec − D_contact
/// ```
///
/// Per leg the joint chain is: hip lift (axis x, mirrored for right legs) → hip fore-aft
/// (axis −y) → decoupler (prismatic x, prismatic z, revolute y) → the concept's passive joints.
/// Body frame: x forward, y left, z up; ground z = 0; gravity −z.
#[derive(Clone, Debug)]
pub struct Hexapod {
    params: HexapodParams,
    mb: Multibody,
    roles: Vec<JointRole>,
    lift: [usize; LEG_COUNT],
    fore_aft: [usize; LEG_COUNT],
    foot_body: [usize; LEG_COUNT],
    foot_point: [Point3<f64>; LEG_COUNT],
    cpg: Cpg,
    map: HipMap,
}

/// Which spring a joint of a leg chain carries.
#[derive(Clone, Copy, Debug, PartialEq)]
enum SpringOf {
    /// None (actuated hip DOF).
    Free,
    /// Decoupler translation.
    DecouplerTranslation,
    /// Decoupler rotation.
    DecouplerRotation,
    /// Passive leg joint: `k = n k_leg d²`, `c = c_leg d²` for a revolute joint with lever arm
    /// d (m), `k = n k_leg`, `c = c_leg` for a prismatic joint (d = 1).
    Leg {
        /// Series factor n.
        n: f64,
        /// Lever arm d (m).
        lever: f64,
    },
}

/// One joint of a leg chain, in the leg frame at q = 0 (x forward, y outward, z up; hip at
/// the origin): joint type and axis, joint position, the mass of its body as a rod from the
/// joint to `end`, and its spring.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Seg {
    kind: JointKind,
    axis: [f64; 3],
    at: [f64; 3],
    mass: f64,
    end: [f64; 3],
    spring: SpringOf,
}

const fn seg(
    kind: JointKind,
    axis: [f64; 3],
    at: [f64; 3],
    mass: f64,
    end: [f64; 3],
    spring: SpringOf,
) -> Seg {
    Seg {
        kind,
        axis,
        at,
        mass,
        end,
        spring,
    }
}

use JointKind::{Prismatic as P, Revolute as R};

/// Hip lift, hip fore-aft and the decoupler (common to all concepts).
#[rustfmt::skip]
const HIP_AND_DECOUPLER: [Seg; 4] = [
    seg(R, [1.0, 0.0, 0.0], [0.0; 3], 0.005, [0.0; 3], SpringOf::Free),
    seg(R, [0.0, -1.0, 0.0], [0.0; 3], 0.005, [0.0; 3], SpringOf::Free),
    seg(P, [1.0, 0.0, 0.0], [0.0, 0.0, -0.02], 0.002, [0.0, 0.0, -0.02], SpringOf::DecouplerTranslation),
    seg(P, [0.0, 0.0, 1.0], [0.0, 0.0, -0.02], 0.002, [0.0, 0.0, -0.02], SpringOf::DecouplerTranslation),
];

/// The concept's chain after the decoupler translations (the first entry is the decoupler
/// rotation, whose body is the first leg segment). Masses add up to 0.1 kg per leg with
/// [`HIP_AND_DECOUPLER`]. Lever arms: lateral (revolute about x) or fore-aft (about y)
/// distance from the joint axis to the foot at rest.
#[rustfmt::skip]
fn concept_chain(concept: LegConcept) -> Vec<Seg> {
    let dec = SpringOf::DecouplerRotation;
    match concept {
        LegConcept::Slip => vec![
            seg(R, [0.0, 1.0, 0.0], [0.0, 0.0, -0.02], 0.04, [0.0, 0.0, -0.11], dec),
            seg(P, [0.0, 0.0, 1.0], [0.0, 0.0, -0.11], 0.046, [0.0, 0.0, -0.2], SpringOf::Leg { n: 1.0, lever: 1.0 }),
        ],
        LegConcept::Insect => {
            // three load-bearing compliances in series (femur–coxa, femur–tibia, tarsus): n = 3
            let leg = |lever| SpringOf::Leg { n: 3.0, lever };
            vec![
                seg(R, [0.0, 1.0, 0.0], [0.0, 0.0, -0.02], 0.01, [0.0, 0.0, -0.03], dec),
                seg(R, [1.0, 0.0, 0.0], [0.0, 0.0, -0.03], 0.03, [0.0, 0.06, -0.08], leg(0.096)),
                seg(R, [1.0, 0.0, 0.0], [0.0, 0.06, -0.08], 0.002, [0.0, 0.06, -0.08], leg(0.036)),
                seg(R, [0.0, 1.0, 0.0], [0.0, 0.06, -0.08], 0.03, [0.0, 0.09, -0.18], leg(0.036)),
                seg(P, [0.0, 0.06, -0.2], [0.0, 0.09, -0.18], 0.014, [0.0, 0.096, -0.2], leg(1.0)),
            ]
        }
        LegConcept::Knee => {
            // knee and foot spring in series: n = 2; the upper lateral spring acts on the whole
            // leg length (lever 0.17 m), n = 1
            vec![
                seg(R, [0.0, 1.0, 0.0], [0.0, 0.0, -0.02], 0.005, [0.0, 0.0, -0.03], dec),
                seg(R, [1.0, 0.0, 0.0], [0.0, 0.0, -0.03], 0.04, [0.0, 0.0, -0.11], SpringOf::Leg { n: 1.0, lever: 0.17, }),
                seg(R, [0.0, 1.0, 0.0], [0.0, 0.0, -0.11], 0.035, [0.025, 0.0, -0.18], SpringOf::Leg { n: 2.0, lever: 0.028, }),
                seg(P, [0.003, 0.0, -0.02], [0.025, 0.0, -0.18], 0.006, [0.028, 0.0, -0.2], SpringOf::Leg { n: 2.0, lever: 1.0 }),
            ]
        }
    }
}

/// Inertia of a slender rod (radius 5 mm) from `a` to `b` (body frame), or of a 1 cm cube at
/// `a` when the points coincide.
fn rod_inertia(mass: f64, a: Vector3<f64>, b: Vector3<f64>) -> Result<RigidInertia> {
    let d = b - a;
    let l = d.norm();
    if l < 1e-9 {
        return RigidInertia::cuboid(mass, Vector3::new(0.01, 0.01, 0.01), a);
    }
    let u = d / l;
    let r = 0.005;
    let uu = u * u.transpose();
    let perp = Matrix3::identity() - uu;
    let i = perp * (mass * (l * l / 12.0 + r * r / 4.0)) + uu * (mass * r * r / 2.0);
    RigidInertia::new(mass, (a + b) / 2.0, i)
}

impl Hexapod {
    /// Build the hexapod with its CPG.
    ///
    /// # Errors
    /// As [`HexapodParams::validate`], [`Cpg::new`], [`HipMap::validate`].
    ///
    /// # Examples
    /// ```
    /// use hexapod_cpg::{CpgCommand, CpgParams, Gait, Hexapod, HexapodParams, HipMap, LegConcept, OscillatorModel};
    /// let cmd = CpgCommand::new(4.0, 0.35, Gait::Tripod)?;
    /// let hex = Hexapod::new(HexapodParams::new(LegConcept::Slip), OscillatorModel::Phase,
    ///                        CpgParams::default(), cmd, HipMap::hexapod_default())?;
    /// approx::assert_relative_eq!(hex.multibody().total_mass(), 3.0, epsilon = 1e-12);
    /// # Ok::<(), hexapod_cpg::Error>(())
    /// ```
    pub fn new(
        params: HexapodParams,
        model: OscillatorModel,
        cpg_params: CpgParams,
        command: CpgCommand,
        map: HipMap,
    ) -> Result<Self> {
        params.validate()?;
        map.validate()?;
        let cpg = Cpg::new(model, cpg_params, command)?;
        let base = RigidInertia::cuboid(params.body_mass, params.body_size, Vector3::zeros())?;
        let mut bodies = Vec::new();
        let mut roles = Vec::new();
        let mut lift = [0; LEG_COUNT];
        let mut fore_aft = [0; LEG_COUNT];
        let mut foot_body = [0; LEG_COUNT];
        let mut foot_point = [Point3::origin(); LEG_COUNT];
        let (kl, cl) = (params.leg_stiffness, params.leg_damping);
        let dec = params.decoupler;
        let mut chain = HIP_AND_DECOUPLER.to_vec();
        chain.extend(concept_chain(params.concept));
        for leg in Leg::ALL {
            let i = leg.index();
            let m = if leg.is_left() { 1.0 } else { -1.0 };
            // mirror y for right legs: points and prismatic axes flip y, revolute (axial)
            // axes flip x and z
            let point = |p: [f64; 3]| Vector3::new(p[0], m * p[1], p[2]);
            let hip = Vector3::new(params.hip_x[i % 3], m * params.hip_y, 0.0);
            let mut parent = 0;
            let mut parent_at = -hip;
            for (k, sg) in chain.iter().enumerate() {
                let at = point(sg.at);
                let axis = match sg.kind {
                    JointKind::Revolute => Vector3::new(m * sg.axis[0], sg.axis[1], m * sg.axis[2]),
                    JointKind::Prismatic => point(sg.axis),
                };
                let (spring, role) = match sg.spring {
                    SpringOf::Free => (
                        JointSpring::default(),
                        if k == 0 {
                            JointRole::HipLift(i)
                        } else {
                            JointRole::HipForeAft(i)
                        },
                    ),
                    SpringOf::DecouplerTranslation => (
                        JointSpring::new(dec.stiffness, dec.damping, 0.0)?,
                        JointRole::Decoupler(i),
                    ),
                    SpringOf::DecouplerRotation => (
                        JointSpring::new(dec.rotational_stiffness, dec.rotational_damping, 0.0)?,
                        JointRole::Decoupler(i),
                    ),
                    SpringOf::Leg { n, lever } => {
                        let d2 = if sg.kind == JointKind::Revolute {
                            lever * lever
                        } else {
                            1.0
                        };
                        (
                            JointSpring::new(n * kl * d2, cl * d2, 0.0)?,
                            JointRole::Leg(i),
                        )
                    }
                };
                let inertia = if sg.spring == SpringOf::Free {
                    // the hip link carries the reflected rotor inertia
                    RigidInertia::new(
                        sg.mass,
                        Vector3::zeros(),
                        Matrix3::identity() * params.servo.armature,
                    )?
                } else {
                    rod_inertia(sg.mass, Vector3::zeros(), point(sg.end) - at)?
                };
                bodies.push(Body {
                    parent,
                    kind: sg.kind,
                    axis: Unit::new_normalize(axis),
                    placement: Isometry3::from_parts(
                        Translation3::from(at - parent_at),
                        UnitQuaternion::identity(),
                    ),
                    inertia,
                    spring,
                });
                roles.push(role);
                parent = bodies.len();
                parent_at = at;
                match role {
                    JointRole::HipLift(_) => lift[i] = parent,
                    JointRole::HipForeAft(_) => fore_aft[i] = parent,
                    _ => {}
                }
                if k == chain.len() - 1 {
                    foot_body[i] = parent;
                    foot_point[i] = Point3::from(point(sg.end) - at);
                }
            }
        }
        let mb = Multibody::new(
            Base::Floating(base),
            bodies,
            Vector3::new(0.0, 0.0, -params.gravity),
        )?;
        Ok(Self {
            params,
            mb,
            roles,
            lift,
            fore_aft,
            foot_body,
            foot_point,
            cpg,
            map,
        })
    }

    /// CPG frequency ν of the nominal tripod (Hz): [`Hexapod::preset`].
    pub const NOMINAL_FREQUENCY_HZ: f64 = 5.0;
    /// Fore-aft hip amplitude R of the nominal tripod (rad): [`Hexapod::preset`].
    pub const NOMINAL_AMPLITUDE_RAD: f64 = 0.35;

    /// The open-loop tripod the reproduction of report §2.3 runs: the hexapod with `params`,
    /// phase oscillators ([`OscillatorModel::Phase`]) with [`CpgParams::default`], a
    /// [`Gait::Tripod`](crate::Gait::Tripod) command at `frequency_hz` with fore-aft amplitude
    /// `amplitude_rad`, and the hip map `map`. Every experiment of the reproduction builds its
    /// hexapods this way, varying only these arguments.
    ///
    /// # Errors
    /// As [`Hexapod::new`] and [`CpgCommand::new`].
    ///
    /// # Examples
    /// ```
    /// use hexapod_cpg::{Hexapod, HexapodParams, HipMap, LegConcept};
    /// let mut p = HexapodParams::new(LegConcept::Insect);
    /// p.leg_stiffness = 10_000.0;
    /// let hex = Hexapod::tripod(p, 8.0, 0.35, HipMap::hexapod_default())?;
    /// assert_eq!(hex.cpg().command().frequency_hz, 8.0);
    /// # Ok::<(), hexapod_cpg::Error>(())
    /// ```
    pub fn tripod(
        params: HexapodParams,
        frequency_hz: f64,
        amplitude_rad: f64,
        map: HipMap,
    ) -> Result<Self> {
        Self::new(
            params,
            OscillatorModel::Phase,
            CpgParams::default(),
            CpgCommand::new(frequency_hz, amplitude_rad, crate::Gait::Tripod)?,
            map,
        )
    }

    /// The nominal configuration of leg concept `concept` (1, 2 or 3 of report §2.3.2) as the
    /// reproduction's single tripod runs use it: [`HexapodParams::new`] (k_leg = 3000 N/m),
    /// an open-loop tripod of phase oscillators at ν = [`Hexapod::NOMINAL_FREQUENCY_HZ`] with
    /// R = [`Hexapod::NOMINAL_AMPLITUDE_RAD`] and [`HipMap::hexapod_default`]
    /// ([`Hexapod::tripod`]). The benchmarks, the peer exports and the accuracy study run
    /// this configuration.
    ///
    /// # Errors
    /// None for the built-in parameters (the `Result` is that of [`Hexapod::new`]).
    ///
    /// # Examples
    /// ```
    /// use hexapod_cpg::{Hexapod, LegConcept};
    /// let hex = Hexapod::preset(LegConcept::Slip)?;
    /// approx::assert_relative_eq!(hex.mass(), 3.0, epsilon = 1e-12);
    /// assert_eq!(hex.params().leg_stiffness, 3000.0);
    /// # Ok::<(), hexapod_cpg::Error>(())
    /// ```
    pub fn preset(concept: LegConcept) -> Result<Self> {
        Self::tripod(
            HexapodParams::new(concept),
            Self::NOMINAL_FREQUENCY_HZ,
            Self::NOMINAL_AMPLITUDE_RAD,
            HipMap::hexapod_default(),
        )
    }

    /// The parameters.
    pub fn params(&self) -> &HexapodParams {
        &self.params
    }

    /// The multibody model.
    pub fn multibody(&self) -> &Multibody {
        &self.mb
    }

    /// The CPG.
    pub fn cpg(&self) -> &Cpg {
        &self.cpg
    }

    /// Where the CPG state lies in the hexapod state `x` (after the multibody position and
    /// velocity, before the ledger): `x[hex.cpg_state_range()]` is a state of [`Hexapod::cpg`].
    ///
    /// # Examples
    /// ```
    /// use hexapod_cpg::{CpgCommand, CpgParams, Gait, Hexapod, HexapodParams, HipMap, LegConcept, OscillatorModel};
    /// use phs_core::ode::OdeSystem;
    /// let hex = Hexapod::new(HexapodParams::new(LegConcept::Slip), OscillatorModel::Hopf,
    ///                        CpgParams::default(), CpgCommand::new(4.0, 0.35, Gait::Tripod)?,
    ///                        HipMap::hexapod_default())?;
    /// assert_eq!(hex.cpg_state_range().len(), hex.cpg().dim());
    /// # Ok::<(), hexapod_cpg::Error>(())
    /// ```
    pub fn cpg_state_range(&self) -> std::ops::Range<usize> {
        let (_, v_end, c_end, _) = self.offsets();
        v_end..c_end
    }

    /// The hip targets `(q_d, q̇_d)` of the six legs (rad, rad/s) that the servos follow at
    /// hexapod state `x` (time `t`, s): the [`HipMap`] of the CPG's oscillators, with the
    /// rates from the CPG's right-hand side.
    ///
    /// # Panics
    /// If `x` has the wrong length ([`Hexapod::try_hip_targets`] returns a typed error
    /// instead).
    #[track_caller]
    pub fn hip_targets(&self, t: f64, x: &[f64]) -> [HipTarget; LEG_COUNT] {
        assert_eq!(x.len(), self.dim(), "hexapod state length");
        let cx = &x[self.cpg_state_range()];
        let mut dx = [0.0; MAX_CPG_DIM];
        let dx = &mut dx[..cx.len()];
        let _ = t; // the CPG is autonomous
        self.cpg.rates(cx, dx);
        self.map.targets(&self.cpg, cx, dx)
    }

    /// [`Hexapod::hip_targets`] with the state length checked.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] if `x` does not have [`OdeSystem::dim`] entries.
    pub fn try_hip_targets(&self, t: f64, x: &[f64]) -> Result<[HipTarget; LEG_COUNT]> {
        self.multibody_state(x)?;
        Ok(self.hip_targets(t, x))
    }

    /// Total mass m (kg).
    pub fn mass(&self) -> f64 {
        self.mb.total_mass()
    }

    fn offsets(&self) -> (usize, usize, usize, usize) {
        let nq = self.mb.nq();
        let nv = self.mb.nv();
        (
            nq,
            nq + nv,
            nq + nv + self.cpg.dim(),
            nq + nv + self.cpg.dim() + LEDGER_STATES,
        )
    }

    /// The role of every joint (index k is the joint of body k + 1 of
    /// [`Hexapod::multibody`]).
    pub fn joint_roles(&self) -> &[JointRole] {
        &self.roles
    }

    /// The foot of a leg: the index of the body that carries it and the foot point in that
    /// body's coordinates (m); the contact force acts at this point.
    pub fn foot(&self, leg: Leg) -> (usize, Point3<f64>) {
        let i = leg.index();
        (self.foot_body[i], self.foot_point[i])
    }

    /// The bodies of a leg's hip joints `(lift, fore-aft)` (body indices of
    /// [`Hexapod::multibody`]; the joint velocity is at `joint_velocity_offset() + body − 1`).
    pub fn hip_joints(&self, leg: Leg) -> (usize, usize) {
        let i = leg.index();
        (self.lift[i], self.fore_aft[i])
    }

    /// The multibody position and velocity inside a hexapod state.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] if `x` does not have [`OdeSystem::dim`] entries.
    pub fn multibody_state<'a>(&self, x: &'a [f64]) -> Result<(&'a [f64], &'a [f64])> {
        let (nq, v_end, _, dim) = self.offsets();
        if x.len() != dim {
            return Err(Error::DimensionMismatch {
                name: "hexapod state",
                expected: dim,
                got: x.len(),
            });
        }
        Ok((&x[..nq], &x[nq..v_end]))
    }

    /// The forces on the multibody at hexapod state `x` (time `t`, s): servo torques, joint
    /// forces, foot contact forces and their body wrenches, by the same code as the
    /// right-hand side, so that
    /// `multibody().accelerations(pos, vel, [0₆, joint], body_wrenches)` equals the velocity
    /// part of [`OdeSystem::rhs`]. Allocates (one right-hand-side evaluation with fresh
    /// buffers): a diagnostic, not for the hot loop.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] if `x` does not have [`OdeSystem::dim`] entries.
    pub fn forces(&self, t: f64, x: &[f64]) -> Result<HexapodForces> {
        self.multibody_state(x)?;
        let mut dx = vec![0.0; x.len()];
        let mut scratch = self.mb.workspace();
        let ev = self.evaluate(t, x, &mut dx, &mut scratch);
        Ok(HexapodForces {
            servo: ev.servo,
            joint: scratch.tau,
            contact: ev.forces,
            feet: ev.feet,
            body_wrenches: scratch.f_ext,
        })
    }

    /// The servo torques of the six hips at hexapod state `x` (time `t`, s); see
    /// [`Hexapod::forces`].
    ///
    /// # Errors
    /// As [`Hexapod::forces`].
    pub fn servo_torques(&self, t: f64, x: &[f64]) -> Result<[HipTorques; LEG_COUNT]> {
        Ok(self.forces(t, x)?.servo)
    }

    /// The contact force on each foot (world, N) at hexapod state `x` (they depend on the
    /// multibody state only); the same numbers as [`Hexapod::forces`].
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] if `x` does not have [`OdeSystem::dim`] entries.
    pub fn contact_forces(&self, x: &[f64]) -> Result<[Vector3<f64>; LEG_COUNT]> {
        let (pos, vel) = self.multibody_state(x)?;
        let kin = self.mb.kinematics(pos, vel);
        Ok(std::array::from_fn(|i| {
            let b = self.foot_body[i];
            let p = self.mb.point_position(&kin, b, &self.foot_point[i]);
            let v = self.mb.point_velocity(&kin, b, &self.foot_point[i]);
            self.contact(&p, &v).0
        }))
    }

    /// The translational Jacobian (3 × nv) of a leg's foot point in world coordinates at
    /// hexapod state `x`: `v_foot_W = J v` ([`Multibody::point_jacobian`]); `Jᵀ F` is the
    /// generalized force of a world force `F` on the foot.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] if `x` does not have [`OdeSystem::dim`] entries.
    pub fn foot_jacobian(&self, x: &[f64], leg: Leg) -> Result<Matrix3xX<f64>> {
        let (pos, _) = self.multibody_state(x)?;
        let (b, p) = self.foot(leg);
        self.mb.point_jacobian(pos, b, &p)
    }

    /// World positions of the six feet at a state (m).
    ///
    /// # Panics
    /// If `x` is shorter than [`OdeSystem::dim`] ([`Hexapod::try_feet`] returns a typed error
    /// instead).
    pub fn feet(&self, x: &[f64]) -> [Point3<f64>; LEG_COUNT] {
        let (nq, nv_end, _, _) = self.offsets();
        let kin = self.mb.kinematics(&x[..nq], &x[nq..nv_end]);
        std::array::from_fn(|i| {
            self.mb
                .point_position(&kin, self.foot_body[i], &self.foot_point[i])
        })
    }

    /// [`Hexapod::feet`] with the state length checked.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] if `x` does not have [`OdeSystem::dim`] entries.
    pub fn try_feet(&self, x: &[f64]) -> Result<[Point3<f64>; LEG_COUNT]> {
        self.multibody_state(x)?;
        Ok(self.feet(x))
    }

    /// The initial state: joints at rest, hips at the CPG's zero-amplitude targets, CPG on the
    /// gait pattern with zero amplitude (the amplitude then rises smoothly to the command),
    /// base level with the lowest foot `clearance` (m) above the ground, at rest.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite clearance.
    pub fn initial_state(&self, clearance: f64) -> Result<Vec<f64>> {
        crate::error::finite("clearance", clearance)?;
        let n = self.mb.joint_count();
        let mut q = vec![0.0; n];
        for i in 0..LEG_COUNT {
            q[self.lift[i] - 1] = self.map.lift_offset_rad;
            q[self.fore_aft[i] - 1] = self.map.fore_aft_offset_rad;
        }
        let mut pos = self.mb.position(&Isometry3::identity(), &q);
        let vel = vec![0.0; self.mb.nv()];
        let kin = self.mb.kinematics(&pos, &vel);
        let min_z = (0..LEG_COUNT)
            .map(|i| {
                self.mb
                    .point_position(&kin, self.foot_body[i], &self.foot_point[i])
                    .z
            })
            .fold(f64::INFINITY, f64::min);
        pos[2] = -min_z + clearance;
        let psi = self.cpg.command().gait.phase_offsets();
        let phases: [f64; LEG_COUNT] = std::array::from_fn(|i| TAU * psi[i]);
        let amp0 = match self.cpg.model() {
            OscillatorModel::Phase => 0.0,
            OscillatorModel::Hopf | OscillatorModel::Matsuoka => {
                0.05 * self.cpg.command().amplitude_rad
            }
        };
        let cpg0 = self.cpg.initial_state(&phases, &[amp0; LEG_COUNT])?;
        let mut x = pos;
        x.extend_from_slice(&vel);
        x.extend_from_slice(&cpg0);
        x.extend_from_slice(&[0.0; LEDGER_STATES]);
        Ok(x)
    }

    /// Contact force on foot i (world, N), its dissipation rate (W) and the contact spring
    /// energy (J) for foot position `p` and velocity `v`.
    fn contact(&self, p: &Point3<f64>, v: &Vector3<f64>) -> (Vector3<f64>, f64, f64) {
        let c = &self.params.contact;
        let delta = -p.z;
        if delta <= 0.0 {
            return (Vector3::zeros(), 0.0, 0.0);
        }
        let fn_ = (c.stiffness * delta - c.damping * v.z).max(0.0);
        let vt = Vector3::new(v.x, v.y, 0.0);
        // |v_t|² + v_s² is 0 only for a foot at rest with a v_s so small that v_s² underflows
        // (a subnormal v_s): then the friction is 0, not 0/0
        let slip = (vt.norm_squared() + c.slip_velocity * c.slip_velocity).sqrt();
        let ft = if slip > 0.0 {
            -vt * (c.friction * fn_ / slip)
        } else {
            Vector3::zeros()
        };
        let f = Vector3::new(ft.x, ft.y, fn_);
        let diss = (c.stiffness * delta - fn_) * v.z - ft.dot(&vt);
        (f, diss, 0.5 * c.stiffness * delta * delta)
    }

    /// Everything the right-hand side and the diagnostics need at one state, computed in the
    /// buffers of `scratch` (kinematics left in `scratch.kin`; nothing is allocated once the
    /// buffers have grown to the model's size).
    fn evaluate(
        &self,
        _t: f64,
        x: &[f64],
        dx: &mut [f64],
        scratch: &mut DynamicsWorkspace,
    ) -> Eval {
        let (nq, v_end, c_end, _) = self.offsets();
        let (pos, rest) = x.split_at(nq);
        let (vel, rest) = rest.split_at(v_end - nq);
        let cpg_x = &rest[..c_end - v_end];
        let n = self.mb.joint_count();
        let (jo, jv) = (self.mb.joint_offset(), self.mb.joint_velocity_offset());
        // CPG and hip targets
        {
            let (_, d_rest) = dx.split_at_mut(v_end);
            self.cpg.rates(cpg_x, &mut d_rest[..c_end - v_end]);
        }
        let targets = self.map.targets(&self.cpg, cpg_x, &dx[v_end..c_end]);
        // joint torques
        scratch.prepare(n);
        let DynamicsWorkspace {
            kin,
            tau,
            f_ext,
            aba,
            ..
        } = scratch;
        self.mb.passive_torques(pos, vel, tau);
        let s = &self.params.servo;
        let mut p_act = 0.0;
        let mut p_act_pos = 0.0;
        let mut p_el = 0.0;
        let mut p_leg_damp = 0.0;
        let mut p_dec_damp = 0.0;
        let mut p_spring_leg = [0.0; LEG_COUNT];
        let mut servo = [HipTorques::default(); LEG_COUNT];
        for (k, role) in self.roles.iter().enumerate() {
            let (q, qd) = (pos[jo + k], vel[jv + k]);
            let b = &self.mb.bodies()[k];
            let target = match role {
                JointRole::HipLift(i) => Some((targets[*i].lift, targets[*i].lift_rate)),
                JointRole::HipForeAft(i) => Some((targets[*i].fore_aft, targets[*i].fore_aft_rate)),
                JointRole::Decoupler(_) => {
                    p_dec_damp += b.spring.damping * qd * qd;
                    None
                }
                JointRole::Leg(i) => {
                    p_leg_damp += b.spring.damping * qd * qd;
                    p_spring_leg[*i] += b.spring.stiffness * (q - b.spring.rest) * qd;
                    None
                }
            };
            if let Some((qd_ref, qd_rate)) = target {
                let u = (s.kp * (qd_ref - q) + s.kd * (qd_rate - qd))
                    .clamp(-s.torque_limit, s.torque_limit);
                tau[k] += u;
                match role {
                    JointRole::HipLift(i) => servo[*i].lift = u,
                    JointRole::HipForeAft(i) => servo[*i].fore_aft = u,
                    _ => {}
                }
                let p = u * qd;
                p_act += p;
                p_act_pos += p.max(0.0);
                p_el += (p + u * u / (s.motor_constant * s.motor_constant)).max(0.0);
            }
        }
        // contacts
        self.mb.kinematics_into(pos, vel, kin);
        let kin = &*kin;
        let mut p_contact = 0.0;
        let mut v_contact = 0.0;
        let mut forces = [Vector3::zeros(); LEG_COUNT];
        let mut feet = [Point3::origin(); LEG_COUNT];
        for i in 0..LEG_COUNT {
            let b = self.foot_body[i];
            let p = self.mb.point_position(kin, b, &self.foot_point[i]);
            let v = self.mb.point_velocity(kin, b, &self.foot_point[i]);
            let (f, diss, vc) = self.contact(&p, &v);
            feet[i] = p;
            forces[i] = f;
            if f != Vector3::zeros() || vc > 0.0 {
                f_ext[b] += self
                    .mb
                    .wrench_of_point_force(kin, b, &self.foot_point[i], &f);
                p_contact += diss;
                v_contact += vc;
            }
        }
        {
            let (dpos, d_rest) = dx.split_at_mut(nq);
            self.mb.position_rate(pos, vel, dpos);
            self.mb
                .articulated_body(aba, kin, pos, vel, tau, f_ext, &mut d_rest[..v_end - nq]);
        }
        let l = &mut dx[c_end..];
        l[0] = p_act_pos;
        l[1] = p_act - p_act_pos;
        l[2] = p_leg_damp;
        l[3] = p_dec_damp;
        l[4] = p_contact;
        l[5] = p_el;
        l[6] = p_spring_leg.iter().map(|p| p.max(0.0)).sum();
        l[7] = p_spring_leg.iter().map(|p| (-p).max(0.0)).sum();
        Eval {
            forces,
            feet,
            contact_energy: v_contact,
            servo,
        }
    }

    /// [`Hexapod::ledger`] with the state length checked.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] if `x` does not have [`OdeSystem::dim`] entries.
    pub fn try_ledger(&self, t: f64, x: &[f64]) -> Result<Ledger> {
        self.multibody_state(x)?;
        Ok(self.ledger(t, x))
    }

    /// The energy ledger at state `x` (time `t`).
    ///
    /// # Panics
    /// If `x` has the wrong length ([`Hexapod::try_ledger`] returns a typed error instead).
    pub fn ledger(&self, t: f64, x: &[f64]) -> Ledger {
        let mut dx = vec![0.0; x.len()];
        let mut scratch = self.mb.workspace();
        let ev = self.evaluate(t, x, &mut dx, &mut scratch);
        let (nq, _, c_end, _) = self.offsets();
        let l = &x[c_end..];
        Ledger {
            t,
            kinetic: self.mb.kinetic_energy(&scratch.kin),
            potential: self.mb.potential_energy(&scratch.kin),
            joint_springs: self.mb.spring_energy(&x[..nq]),
            contact_springs: ev.contact_energy,
            actuator_positive: l[0],
            actuator_negative: l[1],
            leg_damping: l[2],
            decoupler_damping: l[3],
            contact_dissipation: l[4],
            electrical: l[5],
            leg_spring_stored: l[6],
            leg_spring_returned: l[7],
            numerical_dissipation: 0.0,
        }
    }

    /// One recorded sample at state `x`.
    fn sample(&self, t: f64, x: &[f64]) -> Sample {
        let mut dx = vec![0.0; x.len()];
        let mut scratch = self.mb.workspace();
        let ev = self.evaluate(t, x, &mut dx, &mut scratch);
        let pose = scratch.kin.pose[0];
        let r = pose.rotation.to_rotation_matrix();
        let r = r.matrix();
        let (nq, _, _, _) = self.offsets();
        let v_world = pose.rotation * Vector3::new(x[nq + 3], x[nq + 4], x[nq + 5]);
        let contacts: Vec<PointContact> = (0..LEG_COUNT)
            .filter(|&i| ev.forces[i].z > 0.0)
            .filter_map(|i| PointContact::new(ev.feet[i], ev.forces[i]).ok())
            .collect();
        let cop = center_of_pressure(
            &contacts,
            &GroundPlane::horizontal(),
            &ZmpOptions::default(),
        )
        .ok()
        .map(|p| pose.inverse() * p);
        let jv = self.mb.joint_velocity_offset();
        let (n_leg, sum_sq) = self
            .roles
            .iter()
            .enumerate()
            .filter(|(_, r)| matches!(r, JointRole::Leg(_)))
            .fold((0usize, 0.0), |(n, s), (k, _)| {
                (n + 1, s + x[nq + jv + k].powi(2))
            });
        Sample {
            t,
            leg_joint_rate_rms: (sum_sq / n_leg.max(1) as f64).sqrt(),
            position: pose.translation.vector,
            velocity: v_world,
            pitch_up: r[(2, 0)].clamp(-1.0, 1.0).asin(),
            roll: r[(2, 1)].atan2(r[(2, 2)]),
            up_z: r[(2, 2)],
            foot_force: ev.forces,
            cop_body: cop,
        }
    }

    /// Simulate the open-loop CPG gait from [`Hexapod::initial_state`] with
    /// [`RunOptions::clearance`] (default 1 mm).
    ///
    /// The run stops early — a typed outcome, not an error — when the body falls (its centre
    /// below `opts.fall_height`) or flips (tilt above `opts.max_tilt`).
    ///
    /// Bounded in time by [`RunOptions::step_budget`] attempted steps (DOPRI5: six
    /// right-hand side evaluations each, plus the bounded event location; the fixed-step
    /// [`Integrator::LinearlyImplicit`] refuses a run that needs more steps than the budget
    /// before it starts) and in memory by [`RunOptions::MAX_SAMPLES`].
    ///
    /// # Errors
    /// [`RunOptions::validate`]; integrator errors (`TooManySteps` when the step budget is
    /// exhausted, step-size underflow, a non-finite state).
    pub fn run(&self, opts: &RunOptions) -> Result<RunResult> {
        opts.validate()?;
        let x0 = self.initial_state(opts.clearance)?;
        let method = match opts.integrator {
            Integrator::LinearlyImplicit { step } => {
                let r = self.run_fixed_step(opts, step, &x0)?;
                return Ok(self.assemble(
                    opts,
                    &x0,
                    (r.samples, r.states),
                    r.outcome,
                    r.ledger_start,
                    r.ledger_end,
                    r.stats,
                ));
            }
            Integrator::Adaptive { method } => method,
        };
        let n_samples = (opts.duration / opts.sample_dt).floor() as usize;
        let times: Vec<f64> = (1..=n_samples).map(|k| k as f64 * opts.sample_dt).collect();
        let so = SolverOptions::new(opts.rtol, opts.atol)?
            .with_max_steps(opts.step_budget())?
            .with_record(Record::Times(times));
        let ev = FallEvents {
            hex: self,
            opts: *opts,
        };
        let sol = solve(method, self, 0.0, &x0, opts.duration, &ev, &so)?;
        let mut samples = vec![self.sample(0.0, &x0)];
        let mut states = Vec::new();
        if opts.record_states {
            states.reserve(sol.len() + 1);
            states.push(x0.clone());
        }
        for (t, x) in sol.iter() {
            samples.push(self.sample(t, x));
            if opts.record_states {
                states.push(x.to_vec());
            }
        }
        let outcome = match sol.stop {
            StopReason::ReachedEnd => RunOutcome::Completed,
            StopReason::Event { index, t } => self.fell(t, sol.last_state(), index),
        };
        // ledger at the start of the measurement window (dense output sample) and at the end
        let k0 = settle_index(&samples, opts);
        let x_settle = if k0 == 0 {
            x0.clone()
        } else {
            sol.state(k0 - 1).to_vec()
        };
        let ledger_start = self.ledger(samples[k0].t, &x_settle);
        let ledger_end = self.ledger(sol.t_final, sol.last_state());
        Ok(self.assemble(
            opts,
            &x0,
            (samples, states),
            outcome,
            ledger_start,
            ledger_end,
            sol.stats,
        ))
    }

    /// The outcome of fall event `index` (0: body on the ground, 1: flipped) at time `t`,
    /// state `x`.
    fn fell(&self, t: f64, x: &[f64], index: usize) -> RunOutcome {
        let s = self.sample(t, x);
        RunOutcome::Fell {
            t,
            cause: if index == 0 {
                FallCause::BodyOnGround {
                    height: s.position.z,
                }
            } else {
                FallCause::Flipped {
                    tilt: s.up_z.clamp(-1.0, 1.0).acos(),
                }
            },
        }
    }

    /// The [`RunResult`] of a run's samples, outcome and ledgers.
    #[allow(clippy::too_many_arguments)]
    fn assemble(
        &self,
        opts: &RunOptions,
        x0: &[f64],
        (samples, states): (Vec<Sample>, Vec<Vec<f64>>),
        outcome: RunOutcome,
        ledger_start: Ledger,
        ledger_end: Ledger,
        stats: SolverStats,
    ) -> RunResult {
        let k0 = settle_index(&samples, opts);
        let ledger_initial = self.ledger(0.0, x0);
        let metrics = match outcome {
            RunOutcome::Completed => Some(Metrics::from_run(
                self,
                &samples[k0..],
                &ledger_start,
                &ledger_end,
                opts,
            )),
            RunOutcome::Fell { .. } => None,
        };
        RunResult {
            outcome,
            samples,
            states,
            ledger_initial,
            ledger_start,
            ledger_end,
            metrics,
            steps: stats.steps,
            stats,
        }
    }
}

/// Index of the first sample of the measurement window (at or after `opts.settle`).
fn settle_index(samples: &[Sample], opts: &RunOptions) -> usize {
    samples
        .iter()
        .position(|s| s.t >= opts.settle - 1e-12)
        .unwrap_or(0)
}

struct Eval {
    forces: [Vector3<f64>; LEG_COUNT],
    feet: [Point3<f64>; LEG_COUNT],
    contact_energy: f64,
    servo: [HipTorques; LEG_COUNT],
}

impl OdeSystem for Hexapod {
    type Workspace = DynamicsWorkspace;
    type Error = Error;

    fn dim(&self) -> usize {
        self.offsets().3
    }

    fn workspace(&self) -> DynamicsWorkspace {
        self.mb.workspace()
    }

    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64], ws: &mut DynamicsWorkspace) -> Result<()> {
        self.evaluate(t, x, dx, ws);
        Ok(())
    }
}

struct FallEvents<'a> {
    hex: &'a Hexapod,
    opts: RunOptions,
}

impl EventFunctions for FallEvents<'_> {
    fn count(&self) -> usize {
        2
    }
    fn eval(&self, _t: f64, x: &[f64], g: &mut [f64]) {
        let pose = self.hex.mb.base_pose(&x[..self.hex.mb.nq()]);
        let r = pose.rotation.to_rotation_matrix();
        g[0] = pose.translation.vector.z - self.opts.fall_height;
        g[1] = r.matrix()[(2, 2)] - self.opts.max_tilt.cos();
    }
    fn direction(&self, _i: usize) -> Direction {
        Direction::Falling
    }
}

/// Options of [`Hexapod::run`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RunOptions {
    /// Simulated time (s), default 4.
    pub duration: f64,
    /// Start of the measurement window (s), default 1.5 (the gait settles before).
    pub settle: f64,
    /// Sampling interval of the recorded trajectory (s), default 0.005.
    pub sample_dt: f64,
    /// Which integrator runs: [`Integrator::Adaptive`] (default: DOPRI5 with `rtol`, `atol`)
    /// or the fixed-step [`Integrator::LinearlyImplicit`]. Options serialised without this
    /// field read back with the default.
    #[cfg_attr(feature = "serde", serde(default))]
    pub integrator: Integrator,
    /// Relative tolerance, default 1e-5.
    pub rtol: f64,
    /// Absolute tolerance (state units), default 1e-7.
    pub atol: f64,
    /// Step budget of the whole run (every attempted DOPRI5 step counts), default 200 000.
    /// The run's budget is the smaller of this and [`RunOptions::max_steps_per_second`] ×
    /// `duration`; when it is exhausted the run fails with
    /// `Error::Phs(TooManySteps)`.
    pub max_steps: usize,
    /// Step budget per simulated second, default 100 000: the gaits of the report's studies
    /// need at most about 10 500 steps per simulated second at the default tolerances
    /// (concept 3, k_leg = 10⁵ N/m) and about four times that at rtol 1e-8 (DOPRI5's steps
    /// grow as rtol^(−1/5)), so a run that needs more (a leg stiffness of 10¹² N/m needs
    /// millions per second) stops within seconds instead of running for minutes. Options serialised
    /// without this field read back with the default.
    #[cfg_attr(feature = "serde", serde(default = "default_max_steps_per_second"))]
    pub max_steps_per_second: f64,
    /// The body has fallen when its centre is below this height (m), default 0.04.
    pub fall_height: f64,
    /// The body has flipped when its tilt exceeds this angle (rad), default 1.0 (57°).
    pub max_tilt: f64,
    /// Smooth running: RMS of the body height oscillation below this (m), default 0.004.
    pub smooth_height_rms: f64,
    /// Smooth running: RMS of the pitch oscillation below this (rad), default 0.03 (1.7°).
    pub smooth_pitch_rms: f64,
    /// Height of the lowest foot above the ground at the start (m), default 0.001: the run
    /// starts from [`Hexapod::initial_state`] with this clearance. Options serialised without
    /// this field read back with the default.
    #[cfg_attr(feature = "serde", serde(default = "default_clearance"))]
    pub clearance: f64,
    /// Keep the full hexapod state at every sample in [`RunResult::states`], default `false`
    /// (the samples then hold `dim` numbers each besides the [`Sample`]). Options serialised
    /// without this field read back with the default.
    #[cfg_attr(feature = "serde", serde(default))]
    pub record_states: bool,
}

#[cfg(feature = "serde")]
fn default_max_steps_per_second() -> f64 {
    RunOptions::default().max_steps_per_second
}

#[cfg(feature = "serde")]
fn default_clearance() -> f64 {
    RunOptions::default().clearance
}

impl Default for RunOptions {
    fn default() -> Self {
        Self {
            duration: 4.0,
            settle: 1.5,
            sample_dt: 0.005,
            integrator: Integrator::default(),
            rtol: 1e-5,
            atol: 1e-7,
            max_steps: 200_000,
            max_steps_per_second: 100_000.0,
            fall_height: 0.04,
            max_tilt: 1.0,
            smooth_height_rms: 0.004,
            smooth_pitch_rms: 0.03,
            clearance: 0.001,
            record_states: false,
        }
    }
}

impl RunOptions {
    /// Largest number of recorded samples, `⌊duration / sample_dt⌋` (1000 s at 1 ms): the
    /// samples are allocated up front, so an unbounded count would exhaust memory.
    pub const MAX_SAMPLES: f64 = 1e6;

    /// The step budget of a run: `min(max_steps, ⌈max_steps_per_second · duration⌉)`, at
    /// least 1 (call on validated options).
    ///
    /// # Examples
    /// ```
    /// use hexapod_cpg::RunOptions;
    /// assert_eq!(RunOptions::default().step_budget(), 200_000); // 4 s, capped by max_steps
    /// let short = RunOptions { duration: 0.2, settle: 0.1, ..RunOptions::default() };
    /// assert_eq!(short.step_budget(), 20_000);
    /// ```
    pub fn step_budget(&self) -> usize {
        let per_duration = (self.max_steps_per_second * self.duration).ceil();
        // `as usize` saturates; a NaN (unvalidated options) gives 0, hence the `max(1)`
        (per_duration as usize).min(self.max_steps).max(1)
    }

    /// Check the fields.
    ///
    /// # Errors
    /// [`Error::NonPositive`], [`Error::NonFinite`], [`Error::OutOfRange`] (settle must lie
    /// in `[0, duration)`, sample_dt ≤ duration, `duration / sample_dt` ≤
    /// [`RunOptions::MAX_SAMPLES`], `name = "samples"`); [`Error::NonPositive`] for
    /// `max_steps = 0` or a `max_steps_per_second` that is not > 0; [`Error::Phs`] with
    /// `UnsupportedMethod` for [`Method::Rk4`].
    pub fn validate(&self) -> Result<()> {
        positive("duration", self.duration)?;
        in_range("settle", self.settle, 0.0, self.duration)?;
        if self.settle >= self.duration {
            return Err(Error::OutOfRange {
                name: "settle",
                value: self.settle,
                min: 0.0,
                max: self.duration,
            });
        }
        positive("sample_dt", self.sample_dt)?;
        in_range("sample_dt", self.sample_dt, 0.0, self.duration)?;
        in_range(
            "samples",
            (self.duration / self.sample_dt).floor(),
            1.0,
            Self::MAX_SAMPLES,
        )?;
        positive("rtol", self.rtol)?;
        positive("atol", self.atol)?;
        if self.max_steps == 0 {
            return Err(Error::NonPositive {
                name: "max_steps",
                value: 0.0,
            });
        }
        positive("max_steps_per_second", self.max_steps_per_second)?;
        crate::error::finite("fall_height", self.fall_height)?;
        in_range("max_tilt", self.max_tilt, 0.0, std::f64::consts::PI)?;
        positive("smooth_height_rms", self.smooth_height_rms)?;
        positive("smooth_pitch_rms", self.smooth_pitch_rms)?;
        crate::error::finite("clearance", self.clearance)?;
        match self.integrator {
            Integrator::LinearlyImplicit { step } => {
                positive("step", step)?;
                in_range("step", step, 0.0, self.sample_dt)?;
            }
            Integrator::Adaptive { method } => {
                if !matches!(method, Method::Dopri5 | Method::Radau5 | Method::Bdf) {
                    return Err(phs_core::Error::UnsupportedMethod {
                        method,
                        by: "Hexapod::run",
                    }
                    .into());
                }
            }
        }
        Ok(())
    }
}

/// The integrator of [`Hexapod::run`].
///
/// The linearly implicit method is the hexapod's own, not a generic
/// [`phs_core::ode::Method`]: its matrix `M(q) + h D + h² K` is built from the multibody's
/// mass matrix and the hexapod's force structure (joint spring–dampers, servo gains, foot
/// contacts through the foot Jacobians) and solved by one articulated-body pass, which an
/// [`OdeSystem`] (a right-hand side and a dense Jacobian) does not expose.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Integrator {
    /// An adaptive method of phs-core with [`RunOptions::rtol`], [`RunOptions::atol`] (default:
    /// [`Method::Dopri5`]). The stiff methods [`Method::Radau5`] and [`Method::Bdf`] work with
    /// finite-difference Jacobians (n + 1 right-hand sides each) and are slower than DOPRI5 on
    /// these models; the measured real-time factors of DOPRI5 and of `LinearlyImplicit` are in
    /// `docs/performance.md` ("Hexapod"). [`Method::Rk4`] needs a fixed step and is refused
    /// (use `LinearlyImplicit`).
    Adaptive {
        /// The method.
        method: Method,
    },
    /// The two-stage Rosenbrock-W method ROS2 (second order, L-stable) with a fixed step:
    /// linearly implicit in the joint springs and dampers, the unsaturated servo gains, the
    /// stance feet's normal stiffness and damping and the friction (one articulated-body
    /// factorisation and two right-hand sides per step); see `docs/models/hexapod.md`,
    /// "Integrators". The step actually used divides `sample_dt`:
    /// `sample_dt / ⌈sample_dt / step⌉`.
    LinearlyImplicit {
        /// Largest step (s), in `(0, sample_dt]`.
        step: f64,
    },
}

impl Default for Integrator {
    /// [`Integrator::Adaptive`] with [`Method::Dopri5`].
    fn default() -> Self {
        Self::Adaptive {
            method: Method::Dopri5,
        }
    }
}

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum RunOutcome {
    /// The whole duration was simulated.
    Completed,
    /// The hexapod fell or flipped at time `t` (s).
    Fell {
        /// Time (s).
        t: f64,
        /// Why.
        cause: FallCause,
    },
}

/// Why a hexapod fell.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum FallCause {
    /// The body centre came below the fall height.
    BodyOnGround {
        /// Body height at the event (m).
        height: f64,
    },
    /// The body tilted beyond the limit.
    Flipped {
        /// Tilt (angle between body z and world z) at the event (rad).
        tilt: f64,
    },
}

/// One recorded sample of a run.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// Body origin in the world (m).
    pub position: Vector3<f64>,
    /// Body origin velocity in the world (m/s).
    pub velocity: Vector3<f64>,
    /// Pitch, nose up positive (rad).
    pub pitch_up: f64,
    /// Roll (rad).
    pub roll: f64,
    /// z component of the body's up axis (1 = level).
    pub up_z: f64,
    /// Contact force on each foot (world, N).
    pub foot_force: [Vector3<f64>; LEG_COUNT],
    /// Centre of pressure of the stance feet in body coordinates (m), by screw-zmp; `None`
    /// in flight.
    pub cop_body: Option<Point3<f64>>,
    /// RMS over the passive leg joints of their velocities (rad/s or m/s): internal motion.
    pub leg_joint_rate_rms: f64,
}

/// The energy ledger of a run up to time `t` (J): storages at `t`, flows integrated from 0.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Ledger {
    /// Time (s).
    pub t: f64,
    /// Kinetic energy.
    pub kinetic: f64,
    /// Gravitational potential energy (zero at ground level).
    pub potential: f64,
    /// Energy in all joint springs (leg and decoupler).
    pub joint_springs: f64,
    /// Energy in the contact springs.
    pub contact_springs: f64,
    /// Positive actuator work ∫ max(0, τ q̇).
    pub actuator_positive: f64,
    /// Negative actuator work ∫ min(0, τ q̇) (≤ 0).
    pub actuator_negative: f64,
    /// Dissipated by the leg dampers.
    pub leg_damping: f64,
    /// Dissipated by the decoupler dampers.
    pub decoupler_damping: f64,
    /// Dissipated by the contacts (normal damper and friction).
    pub contact_dissipation: f64,
    /// Electrical energy drawn by the hip motors (no regeneration).
    pub electrical: f64,
    /// Energy stored into the leg springs (Σ over legs of ∫ max(0, P_spring)).
    pub leg_spring_stored: f64,
    /// Energy returned by the leg springs (Σ over legs of ∫ max(0, −P_spring)).
    pub leg_spring_returned: f64,
    /// Energy removed by the integrator (J; negative if it added energy): for
    /// [`Integrator::LinearlyImplicit`] the sum over the steps of each step's energy-balance
    /// defect, stored energy at its start + h × booked net flow − stored energy at its end;
    /// 0 for [`Integrator::Adaptive`] (whose residual is its integration error, not booked).
    #[cfg_attr(feature = "serde", serde(default))]
    pub numerical_dissipation: f64,
}

impl Ledger {
    /// Number of energies in [`Ledger::entries`].
    pub const ENTRIES: usize = 13;

    /// The energies (J) with their field names, in declaration order (without the time):
    /// for tables and CSV files.
    ///
    /// # Examples
    /// ```
    /// use hexapod_cpg::{CpgCommand, CpgParams, Gait, Hexapod, HexapodParams, HipMap, LegConcept, OscillatorModel};
    /// let hex = Hexapod::new(HexapodParams::new(LegConcept::Slip), OscillatorModel::Phase,
    ///                        CpgParams::default(), CpgCommand::new(4.0, 0.35, Gait::Tripod)?,
    ///                        HipMap::hexapod_default())?;
    /// let l = hex.ledger(0.0, &hex.initial_state(0.001)?);
    /// assert_eq!(l.entries()[0], ("kinetic", 0.0));
    /// # Ok::<(), hexapod_cpg::Error>(())
    /// ```
    pub fn entries(&self) -> [(&'static str, f64); Self::ENTRIES] {
        [
            ("kinetic", self.kinetic),
            ("potential", self.potential),
            ("joint_springs", self.joint_springs),
            ("contact_springs", self.contact_springs),
            ("actuator_positive", self.actuator_positive),
            ("actuator_negative", self.actuator_negative),
            ("leg_damping", self.leg_damping),
            ("decoupler_damping", self.decoupler_damping),
            ("contact_dissipation", self.contact_dissipation),
            ("electrical", self.electrical),
            ("leg_spring_stored", self.leg_spring_stored),
            ("leg_spring_returned", self.leg_spring_returned),
            ("numerical_dissipation", self.numerical_dissipation),
        ]
    }

    /// Mechanical energy stored: kinetic + potential + springs (J).
    pub fn stored(&self) -> f64 {
        self.kinetic + self.potential + self.joint_springs + self.contact_springs
    }

    /// Closure residual against `initial` (J):
    /// `ΔE_stored − (W⁺ + W⁻) + D_leg + D_dec + D_contact + D_numerical` (zero up to the
    /// integration error of an adaptive run, up to round-off for a linearly implicit one).
    pub fn residual(&self, initial: &Ledger) -> f64 {
        (self.stored() - initial.stored())
            - (self.actuator_positive + self.actuator_negative
                - initial.actuator_positive
                - initial.actuator_negative)
            + (self.leg_damping - initial.leg_damping)
            + (self.decoupler_damping - initial.decoupler_damping)
            + (self.contact_dissipation - initial.contact_dissipation)
            + (self.numerical_dissipation - initial.numerical_dissipation)
    }

    /// Energy throughput since `initial` (J): positive and negative actuator work in absolute
    /// value plus every dissipation line (the physical ones and the numerical one in absolute
    /// value), the scale of [`Ledger::residual`].
    pub fn throughput(&self, initial: &Ledger) -> f64 {
        (self.actuator_positive - initial.actuator_positive).abs()
            + (self.actuator_negative - initial.actuator_negative).abs()
            + (self.leg_damping - initial.leg_damping)
            + (self.decoupler_damping - initial.decoupler_damping)
            + (self.contact_dissipation - initial.contact_dissipation)
            + (self.numerical_dissipation - initial.numerical_dissipation).abs()
    }
}

/// Gait metrics over the measurement window of a completed run.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Metrics {
    /// Mean forward velocity (m/s): body x displacement over the window duration.
    pub forward_velocity: f64,
    /// Distance travelled in the window (m).
    pub distance: f64,
    /// Mechanical specific resistance ε = W⁺/(m g d) (positive actuator work).
    pub specific_resistance: f64,
    /// Electrical specific resistance ε_el = E_el/(m g d).
    pub specific_resistance_electrical: f64,
    /// Positive actuator work per tripod stance phase (J); a cycle has two stance phases.
    pub energy_per_stance: f64,
    /// Energy dissipated (dampers and contacts) per stance phase (J).
    pub dissipated_per_stance: f64,
    /// Energy returned by the leg springs per stance phase (J).
    pub recovered_per_stance: f64,
    /// Fraction of time a foot is in contact, averaged over the feet.
    pub duty_factor: f64,
    /// Mean pitch, nose up positive (rad).
    pub mean_pitch: f64,
    /// RMS of the body-height oscillation about its mean (m).
    pub height_rms: f64,
    /// RMS of the pitch oscillation about its mean (rad).
    pub pitch_rms: f64,
    /// Smooth running: both RMS values below the thresholds of [`RunOptions`].
    pub smooth: bool,
    /// RMS lateral excursion of the centre of pressure in body coordinates (m).
    pub cop_lateral_rms: f64,
    /// Time-RMS of [`Sample::leg_joint_rate_rms`]: internal oscillation of the legs.
    pub internal_motion_rms: f64,
}

fn mean_rms(v: impl Iterator<Item = f64> + Clone) -> (f64, f64) {
    let n = v.clone().count().max(1) as f64;
    let mean = v.clone().sum::<f64>() / n;
    let var = v.map(|x| (x - mean) * (x - mean)).sum::<f64>() / n;
    (mean, var.sqrt())
}

impl Metrics {
    fn from_run(hex: &Hexapod, w: &[Sample], a: &Ledger, b: &Ledger, opts: &RunOptions) -> Self {
        let (first, last) = (&w[0], &w[w.len() - 1]);
        let dt = (last.t - first.t).max(f64::MIN_POSITIVE);
        let distance = last.position.x - first.position.x;
        let mg = hex.mass() * hex.params.gravity;
        let stances = 2.0 * hex.cpg.command().frequency_hz * dt;
        let w_pos = b.actuator_positive - a.actuator_positive;
        let diss = (b.leg_damping + b.decoupler_damping + b.contact_dissipation)
            - (a.leg_damping + a.decoupler_damping + a.contact_dissipation);
        let contact_frac = w
            .iter()
            .map(|s| s.foot_force.iter().filter(|f| f.z > 0.0).count() as f64 / LEG_COUNT as f64)
            .sum::<f64>()
            / w.len() as f64;
        let (mean_pitch, pitch_rms) = mean_rms(w.iter().map(|s| s.pitch_up));
        let (_, height_rms) = mean_rms(w.iter().map(|s| s.position.z));
        let (_, cop_lateral_rms) = mean_rms(w.iter().filter_map(|s| s.cop_body.map(|p| p.y)));
        Self {
            forward_velocity: distance / dt,
            distance,
            specific_resistance: w_pos / (mg * distance.abs().max(1e-9)),
            specific_resistance_electrical: (b.electrical - a.electrical)
                / (mg * distance.abs().max(1e-9)),
            energy_per_stance: w_pos / stances,
            dissipated_per_stance: diss / stances,
            recovered_per_stance: (b.leg_spring_returned - a.leg_spring_returned) / stances,
            duty_factor: contact_frac,
            mean_pitch,
            height_rms,
            pitch_rms,
            smooth: height_rms < opts.smooth_height_rms && pitch_rms < opts.smooth_pitch_rms,
            cop_lateral_rms,
            internal_motion_rms: (w.iter().map(|s| s.leg_joint_rate_rms.powi(2)).sum::<f64>()
                / w.len() as f64)
                .sqrt(),
        }
    }
}

/// The result of [`Hexapod::run`].
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RunResult {
    /// How the run ended.
    pub outcome: RunOutcome,
    /// Recorded samples from t = 0 (every `sample_dt`).
    pub samples: Vec<Sample>,
    /// The full hexapod state at each sample (`states[k]` at `samples[k].t`) with
    /// [`RunOptions::record_states`], else empty.
    #[cfg_attr(feature = "serde", serde(default))]
    pub states: Vec<Vec<f64>>,
    /// Ledger at t = 0.
    pub ledger_initial: Ledger,
    /// Ledger at the start of the measurement window.
    pub ledger_start: Ledger,
    /// Ledger at the end of the run.
    pub ledger_end: Ledger,
    /// Gait metrics over the measurement window (`None` if the hexapod fell).
    pub metrics: Option<Metrics>,
    /// Accepted integration steps.
    pub steps: usize,
    /// The integrator's work counters (steps, rejections, right-hand-side and Jacobian
    /// evaluations, LU factorisations).
    pub stats: SolverStats,
}

impl HipMap {
    /// The hip map used for the hexapod experiments: lift ratio 0.5, legs sprawled outward by
    /// 0.15 rad (lift offset), no fore-aft offset.
    pub fn hexapod_default() -> Self {
        Self {
            lift_ratio: 0.5,
            fore_aft_offset_rad: 0.0,
            lift_offset_rad: 0.15,
        }
    }
}
