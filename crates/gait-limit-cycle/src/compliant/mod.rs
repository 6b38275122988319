//! The compliant-contact compass walker of report §2.2 (gait-limit-cycle II).
//!
//! A floating-base compass walker (hip mass M, point feet masses m at the centres of arc
//! feet of radius r, massless legs of length L, optionally compliant along the leg) whose
//! feet touch the slope through a Hunt–Crossley normal law and a no-slip tangential law
//! ([`TangentialLaw`]). Strides run from one section (both feet penetrating equally, the
//! report's φ = 2θ) to the next with the leg swap; each stride carries its energy ledger.
//! Modelling choices: `docs/models/compliant-walker.md`.
//!
//! # Examples
//! ```
//! use gait_limit_cycle::compliant::{CompliantParams, CompliantWalker, HuntCrossley};
//! let p = CompliantParams::report_d5_1(0.009)?;
//! // static penetration under the whole weight: (M + 2m) g / K ≈ 3.1e-5 m
//! let z = p.contact.static_penetration(p.total_mass() * p.gravity);
//! approx::assert_relative_eq!(z, 3.139e-5, max_relative = 1e-3);
//! # Ok::<(), gait_limit_cycle::Error>(())
//! ```

mod dynamics;
mod gait;
mod model;
mod params;
mod schedule;
mod section;
mod sensitivity;
mod stride;

pub use gait::{CompliantGait, GaitOptions, LegState, SectionState};
pub use model::{
    CompliantWalker, ContactSetup, DIM, FootState, I_DELTA, I_DLEG, I_DN, I_WN, I_WT, NQ,
};
pub use params::{
    CompliantParams, HuntCrossley, LegSpring, TANGENTIAL_REFERENCE_DEPTH, TangentialLaw,
};
pub use schedule::StiffnessSchedule;
pub use section::{
    CompliantCycle, CompliantMap, FrozenBlock, MAX_TRANSIENT_STRIDES, SectionCoords,
    seed_from_rigid,
};
pub use sensitivity::StrideSensitivity;
pub use stride::{
    CompliantOptions, CompliantOutcome, CompliantStride, RATIO_MIN_LOAD, SCUFF_LIMIT,
    SENSITIVITY_SUBSTEPS, StepLedger, StrideStart, SwingMode,
};
