#![doc = include_str!("../README.md")]
#![deny(missing_docs)]

mod cpg;
mod error;
mod gait;
mod hexapod;
mod mjcf;
mod multibody;

pub use cpg::{
    Coupling, Cpg, CpgCommand, CpgParams, HipMap, HipTarget, OscillatorModel, OscillatorOutput,
};
pub use error::{Error, Result};
pub use gait::{Gait, LEG_COUNT, Leg};
pub use hexapod::{
    ContactParams, DecouplerParams, FallCause, Hexapod, HexapodForces, HexapodParams, HipTorques,
    Integrator, JointRole, LEDGER_STATES, Ledger, LegConcept, Metrics, RunOptions, RunOutcome,
    RunResult, Sample, ServoParams,
};
pub use mjcf::{mjcf_body_name, mjcf_joint_name};
pub use multibody::{
    Base, Body, DynamicsWorkspace, Energy, Expressed, JointKind, JointSpring, Kinematics,
    Multibody, RigidInertia, STANDARD_GRAVITY,
};

/// The nalgebra this crate's API uses (its matrices and vectors), so that a dependent crate
/// needs no version-matched nalgebra of its own: `use hexapod_cpg::nalgebra::Vector3;`.
pub use nalgebra;
