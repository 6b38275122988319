//! Power ports: [`Flow`] and [`Effort`] are distinct types, and power exists
//! only as their pairing `⟨e|f⟩` (report §3.2.1).
//!
//! In the mechanical domain flows are velocities (m/s, rad/s) and efforts are
//! forces (N, N·m); the pairing is in W.

use nalgebra::DVector;

/// A flow vector `f ∈ V` (velocities, currents, …).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Flow(pub DVector<f64>);

/// An effort vector `e ∈ V*` (forces, voltages, …), dual to [`Flow`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Effort(pub DVector<f64>);

impl Flow {
    /// A flow from its components.
    pub fn from_vec(v: Vec<f64>) -> Self {
        Self(DVector::from_vec(v))
    }
    /// Dimension of the port.
    pub fn dim(&self) -> usize {
        self.0.len()
    }
}

impl Effort {
    /// An effort from its components.
    pub fn from_vec(v: Vec<f64>) -> Self {
        Self(DVector::from_vec(v))
    }
    /// Dimension of the port.
    pub fn dim(&self) -> usize {
        self.0.len()
    }
}

/// The dual product `⟨e|f⟩` (W): the power flowing through a port in the
/// direction of its bond.
///
/// # Examples
/// ```
/// use phs_core::{power, Effort, Flow};
/// let p = power(&Effort::from_vec(vec![2.0, 1.0]), &Flow::from_vec(vec![0.5, -3.0]));
/// assert_eq!(p, -2.0);
/// ```
#[track_caller]
pub fn power(e: &Effort, f: &Flow) -> f64 {
    assert_eq!(e.dim(), f.dim(), "effort and flow of one port");
    e.0.dot(&f.0)
}

/// Orientation of a bond relative to the element it is attached to
/// (report Figure 3.2: power `⟨e|f⟩` is positive in the direction of the half arrow).
///
/// Every Dirac structure in this crate counts port power positive **into** the
/// structure, so power continuity reads `Σ ⟨e_i|f_i⟩ = 0`. A bond pointing *out*
/// of the element is represented by flipping the sign of its flow.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Orientation {
    /// Half arrow points into the element: `⟨e|f⟩` is power received.
    In,
    /// Half arrow points out of the element: `⟨e|f⟩` is power delivered.
    Out,
}

impl Orientation {
    /// The sign applied to the flow to express it in the power-in convention.
    pub fn sign(self) -> f64 {
        match self {
            Self::In => 1.0,
            Self::Out => -1.0,
        }
    }
}
