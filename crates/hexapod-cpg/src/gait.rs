//! Legs and gait presets: phase offsets and duty factors.

use std::f64::consts::TAU;

/// Number of legs of the hexapod.
pub const LEG_COUNT: usize = 6;

/// The six legs, in the order used by every array of this crate:
/// `[L1, L2, L3, R1, R2, R3]` (1 = front, 2 = middle, 3 = hind; L = left, R = right).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Leg {
    /// Left front.
    L1,
    /// Left middle.
    L2,
    /// Left hind.
    L3,
    /// Right front.
    R1,
    /// Right middle.
    R2,
    /// Right hind.
    R3,
}

impl Leg {
    /// All legs in array order.
    pub const ALL: [Leg; LEG_COUNT] = [Leg::L1, Leg::L2, Leg::L3, Leg::R1, Leg::R2, Leg::R3];

    /// Index in the arrays of this crate.
    pub fn index(self) -> usize {
        self as usize
    }

    /// Whether the leg is on the left side (+y of the body frame).
    pub fn is_left(self) -> bool {
        self.index() < 3
    }
}

/// A gait preset: the phase offset of each leg (fraction of a cycle, leg `i` leads by `ψ_i`)
/// and the duty factor β (fraction of the cycle in stance).
///
/// ```text
/// gait      β     ψ = [L1,  L2,  L3,  R1,  R2,  R3]
/// tripod    1/2       [0,   1/2, 0,   1/2, 0,   1/2]     legs {L1, L3, R2} vs {R1, R3, L2}
/// tetrapod  2/3       [2/3, 1/3, 0,   1/3, 0,   2/3]     swing pairs (L3,R2), (L2,R1), (L1,R3)
/// ripple    3/4       [2/3, 1/3, 0,   1/6, 5/6, 1/2]     ipsilateral lag 1/3, contralateral 1/2
/// wave      5/6       [2/6, 1/6, 0,   5/6, 4/6, 3/6]     one leg at a time, hind to front
/// ```
///
/// References: D. M. Wilson, "Insect walking", Annu. Rev. Entomol. 11 (1966) 103–122 (the
/// metachronal gait family); the tripod gait is the one of report §2.3.3.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Gait {
    /// Alternating tripod, duty factor 1/2 (report §2.3.3).
    Tripod,
    /// Tetrapod: two legs swing at a time, duty factor 2/3.
    Tetrapod,
    /// Ripple: ipsilateral metachronal waves, contralateral half-cycle shift, duty factor 3/4.
    Ripple,
    /// Wave (metachronal) gait: one leg swings at a time, duty factor 5/6.
    Wave,
}

impl Gait {
    /// All presets.
    pub const ALL: [Gait; 4] = [Gait::Tripod, Gait::Tetrapod, Gait::Ripple, Gait::Wave];

    /// Phase offsets `ψ_i ∈ [0, 1)` (cycles), in [`Leg::ALL`] order.
    ///
    /// # Examples
    /// ```
    /// use hexapod_cpg::{Gait, Leg};
    /// let psi = Gait::Tripod.phase_offsets();
    /// assert_eq!(psi[Leg::L1.index()], psi[Leg::R2.index()]);
    /// assert_eq!(psi[Leg::L2.index()], 0.5);
    /// ```
    pub fn phase_offsets(self) -> [f64; LEG_COUNT] {
        match self {
            Gait::Tripod => [0.0, 0.5, 0.0, 0.5, 0.0, 0.5],
            Gait::Tetrapod => [2.0 / 3.0, 1.0 / 3.0, 0.0, 1.0 / 3.0, 0.0, 2.0 / 3.0],
            Gait::Ripple => [2.0 / 3.0, 1.0 / 3.0, 0.0, 1.0 / 6.0, 5.0 / 6.0, 0.5],
            Gait::Wave => [2.0 / 6.0, 1.0 / 6.0, 0.0, 5.0 / 6.0, 4.0 / 6.0, 3.0 / 6.0],
        }
    }

    /// Duty factor β (fraction of the cycle in stance).
    pub fn duty_factor(self) -> f64 {
        match self {
            Gait::Tripod => 0.5,
            Gait::Tetrapod => 2.0 / 3.0,
            Gait::Ripple => 0.75,
            Gait::Wave => 5.0 / 6.0,
        }
    }

    /// Phase biases `φ_ij = 2π (ψ_j − ψ_i)` (rad): the locked state has `θ_j − θ_i = φ_ij`.
    pub fn phase_biases(self) -> [[f64; LEG_COUNT]; LEG_COUNT] {
        let psi = self.phase_offsets();
        let mut phi = [[0.0; LEG_COUNT]; LEG_COUNT];
        for i in 0..LEG_COUNT {
            for j in 0..LEG_COUNT {
                phi[i][j] = TAU * (psi[j] - psi[i]);
            }
        }
        phi
    }
}

/// Wrap an angle to `(−π, π]` (rad).
pub(crate) fn wrap_angle(a: f64) -> f64 {
    let w = a.rem_euclid(TAU);
    if w > std::f64::consts::PI { w - TAU } else { w }
}
