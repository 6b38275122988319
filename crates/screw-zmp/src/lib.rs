#![doc = include_str!("../README.md")]
#![deny(missing_docs)]

mod contacts;
mod decompose;
mod dynamics;
mod error;
mod screw;
mod spatial;
#[cfg(feature = "proptest")]
pub mod testing;
mod zmp;

// `testing` names the crate `screw_zmp`, as the integration tests that include its source do.
#[cfg(feature = "proptest")]
extern crate self as screw_zmp;

pub use contacts::{
    MAX_SOLE_CORNERS, PointContact, PolygonLocation, SupportPolygon, center_of_pressure,
    net_wrench, sole_accelerations,
};
pub use decompose::{
    Condition, ForcePlusMoment, GEOMETRIC_TOLERANCE, LeastSquares, Theorem, TwoComponents,
    dec1_force_into_forces, dec2_moment_into_moments, dec3_force_into_force_and_moment,
    decompose_onto, theorem1_force_plus_moment, theorem2_same_pitch,
    theorem3_translated_force_plus_moment,
};
pub use dynamics::{CentroidalMotion, STANDARD_GRAVITY};
pub use error::{Error, Result};
pub use screw::{Line, Pitch, Screw, WrenchOnScrew};
pub use spatial::{Twist, UnitAxis, Wrench, adjoint_matrix, coadjoint_matrix};
pub use zmp::{
    DEFAULT_MIN_NORMAL_FORCE, GroundPlane, Zmp, ZmpConstruction, ZmpOptions, zmp_ground_frame,
    zmp_on_plane,
};

/// The nalgebra this crate's API uses (its matrices and vectors), so that a dependent crate
/// needs no version-matched nalgebra of its own: `use screw_zmp::nalgebra::Vector3;`.
pub use nalgebra;
