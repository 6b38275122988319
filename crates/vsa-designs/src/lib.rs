#![doc = include_str!("../README.md")]
#![deny(missing_docs)]

mod analysis;
mod datasheet;
mod design;
mod designs;
mod error;
mod flows;
mod linalg;
mod load;
pub mod printed;
mod stiffness_port;

pub use analysis::{EfficiencyReport, KERNEL_RTOL, efficiency_report};
pub use datasheet::{
    CurvePoint, DATASHEET_MAX_EDGES, DATASHEET_MAX_POINTS, Datasheet, DatasheetSpec,
    ForceDeflectionCurve, StiffnessChangeCost, datasheet,
};
pub use design::{Configuration, Dims, DualScalar, Evaluation, VsaDesign};
pub use designs::{
    Antagonistic, Awas, AwasParams, BuiltinDesign, QuadraticSpringParams, VsaUt, VsaUtParams, Vsj,
    low_discrepancy,
};
pub use error::{Error, Result};
pub use flows::{
    INVERSE_RTOL, METRIC_RTOL, MFrame, POWER_RTOL, PowerFlows, equilibrium_position, m_frame,
    power_flows, rate_jacobian, velocity_for,
};
pub use load::{LoadParams, VsaWithLoad};
pub use stiffness_port::{StiffnessPort, StiffnessPortParams};

/// The nalgebra this crate's API uses (its matrices and vectors), so that a dependent crate
/// needs no version-matched nalgebra of its own: `use vsa_designs::nalgebra::Vector3;`.
pub use nalgebra;
