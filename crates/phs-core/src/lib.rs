#![doc = include_str!("../README.md")]
#![deny(missing_docs)]

mod constants;
mod dirac;
mod error;
mod ledger;
pub mod linalg;
mod matrix;
pub mod ode;
mod phs;
mod port;
pub mod rng;
#[cfg(feature = "proptest")]
pub mod testing;

pub use constants::STANDARD_GRAVITY;
pub use dirac::{Causality, DIRAC_RTOL, DiracStructure, Mtf, Port, vsa_from_elements, vsa_hybrid};
pub use error::{Error, Result, ensure_finite, ensure_positive};
pub use ledger::{
    DrivenPhs, EnergyLedger, LEDGER_MAX_ROWS, LEDGER_MAX_STEPS, LedgerBudget, LedgerMethod,
    LedgerRow, simulate_ledger, simulate_ledger_with_budget,
};
pub use matrix::{Dissipation, STRUCTURE_RTOL, SkewSymmetric};
pub use phs::{Interconnection, LinearPhs, PortHamiltonian, PowerBalance, gradient_autodiff};
pub use port::{Effort, Flow, Orientation, power};

/// The nalgebra this crate's API uses (its matrices and vectors), so that a dependent crate
/// needs no version-matched nalgebra of its own: `use phs_core::nalgebra::DMatrix;`.
pub use nalgebra;
