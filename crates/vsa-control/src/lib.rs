#![doc = include_str!("../README.md")]
#![deny(missing_docs)]

mod control;
mod energy;
mod error;
mod field;
mod joint;
mod preset;
mod tuning;

pub use control::{
    ControlRate, Controller, Demand, EnergyWeight, ForceLaw, KERNEL_RTOL, KernelSplit,
    StiffnessLaw, StiffnessPart, efficient_rate, nominal_rate, stiffness_part, weighted_pinv,
};
pub use energy::{
    ActuatorEnergy, Drive, EnergyModel, GearLoss, Holding, Measure, PowerFlows, Winding,
    actuator_energy, carriage_load,
};
pub use error::{Error, Result};
pub use field::{ControlPoint, DOMAIN_RTOL};
pub use joint::{
    ClosedLoop, ClosedLoopRun, Disturbance, LinearJoint, PdGains, SIM_MAX_SAMPLES, Sample,
    SimOptions, SineReference, Stroke,
};
pub use preset::{ControllerKind, DisturbanceExperiment};
pub use tuning::{
    DcMotor, LinkReference, MotionEnergy, MotorState, Regeneration, StiffnessDefinition,
    StiffnessMechanism, StiffnessSchedule, TRACK_MAX_NEWTON, TRACK_RTOL, TRAJECTORY_MAX_POINTS,
    TrackPoint, TwoMassJoint, TwoMassParams, actuator_abs_work, motion_energy, track_link,
};

/// The nalgebra this crate's API uses (its matrices and vectors), so that a dependent crate
/// needs no version-matched nalgebra of its own: `use vsa_control::nalgebra::Vector3;`.
pub use nalgebra;
