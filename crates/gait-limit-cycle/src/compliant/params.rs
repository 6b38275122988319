//! Parameters of the compliant-contact compass walker (report §2.2.1, §2.2.3).

use crate::error::{Error, Result, ensure_finite, ensure_in_open, ensure_positive};

/// Reference penetration (m) that scales the tangential stiffness of
/// [`TangentialLaw::AnchoredSpring`]: the report's quoted steady-state penetration 10⁻⁵ m.
pub const TANGENTIAL_REFERENCE_DEPTH: f64 = 1e-5;

/// Hunt–Crossley normal contact `F = K zⁿ + λ zⁿ ż` for penetration `z ≥ 0` (report §2.2.1).
///
/// ```text
/// F_n = max(0, K zⁿ + λ zⁿ ż)   (z ≥ 0),      F_n = 0   (z < 0)
/// ```
///
/// The `max(0, ·)` is the no-adhesion choice (see `docs/models/compliant-walker.md`): while the
/// foot separates faster than `K/λ` the Hunt–Crossley force would pull it into the ground.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct HuntCrossley {
    /// Elastic constant K (N/mⁿ).
    pub stiffness: f64,
    /// Damping constant λ (N·s/m^{n+1}).
    pub damping: f64,
    /// Exponent n (dimensionless, > 0).
    pub exponent: f64,
}

impl HuntCrossley {
    /// Checked contact law.
    ///
    /// # Errors
    /// [`Error::NonPositive`] unless `K > 0`, `n > 0`; [`Error::Negative`] for `λ < 0`
    /// ([`Error::NonFinite`] for a non-finite value).
    pub fn new(stiffness: f64, damping: f64, exponent: f64) -> Result<Self> {
        ensure_positive("contact stiffness", stiffness)?;
        ensure_finite("contact damping", damping)?;
        if damping < 0.0 {
            return Err(Error::Negative {
                name: "contact damping",
                value: damping,
            });
        }
        ensure_positive("contact exponent", exponent)?;
        Ok(Self {
            stiffness,
            damping,
            exponent,
        })
    }

    /// The report's ground (§2.2.1): K = 10⁶ N/m, λ = 5.2·10⁷ N·s/m², n = 1.
    pub fn report_d5_1() -> Self {
        Self {
            stiffness: 1e6,
            damping: 5.2e7,
            exponent: 1.0,
        }
    }

    /// Normal force (N, ≥ 0) at penetration `z` (m) and penetration rate `zd` (m/s).
    pub fn force(&self, z: f64, zd: f64) -> f64 {
        if z <= 0.0 {
            return 0.0;
        }
        let zn = if self.exponent == 1.0 {
            z
        } else {
            z.powf(self.exponent)
        };
        (zn * (self.stiffness + self.damping * zd)).max(0.0)
    }

    /// Elastic energy `K z^{n+1}/(n+1)` (J) stored at penetration `z` (0 for `z ≤ 0`).
    pub fn elastic_energy(&self, z: f64) -> f64 {
        if z <= 0.0 {
            0.0
        } else {
            self.stiffness * z.powf(self.exponent + 1.0) / (self.exponent + 1.0)
        }
    }

    /// Static penetration (m) under a load `w` (N): `(w/K)^{1/n}`.
    pub fn static_penetration(&self, w: f64) -> f64 {
        (w / self.stiffness).powf(1.0 / self.exponent)
    }

    /// Coefficient of restitution `e = v_out/v₀` of a body hitting this ground at the speed
    /// `v₀ > 0` (m/s) without other forces during the impact. From `m u du/dz = −zⁿ (K + λ u)` (u = ż),
    /// integrated from entry (z = 0, u = v₀) to exit (z = 0, u = −v_out), the right side
    /// vanishes and `∫ u/(K + λu) du = 0` (Hunt & Crossley 1975; Marhefka & Orin 1999):
    ///
    /// ```text
    /// x (1 + e) = ln((1 + x) / (1 − x e)),   x = λ v₀ / K,   0 < x e < 1
    /// ```
    ///
    /// independent of the mass and of the exponent n; `e ≈ 1 − 2x/3` for small x, `e = 1`
    /// without damping, decreasing monotonically towards 0 as x grows. The force stays
    /// positive up to the exit (`K + λu > 0` ⇔ `x e < 1`), so the no-adhesion clip never acts.
    /// Solved by bisection on `e ∈ (0, min(1, 1/x))` to the spacing of f64.
    ///
    /// # Errors
    /// [`Error::NonPositive`] for a `v₀` that is not > 0 ([`Error::NonFinite`] if not finite);
    /// the errors of [`Self::new`] for a law built field by field.
    ///
    /// ```
    /// use gait_limit_cycle::compliant::HuntCrossley;
    /// let e = HuntCrossley::report_d5_1().restitution(0.3)?; // x = 15.6
    /// assert!(e > 0.0 && e < 0.07);
    /// # Ok::<(), gait_limit_cycle::Error>(())
    /// ```
    pub fn restitution(&self, v0: f64) -> Result<f64> {
        // the fields are public: validate the law again on the way in
        Self::new(self.stiffness, self.damping, self.exponent)?;
        ensure_positive("impact velocity", v0)?;
        let x = self.damping * v0 / self.stiffness;
        if x == 0.0 {
            return Ok(1.0);
        }
        let g = |e: f64| ((1.0 + x) / (1.0 - x * e)).ln() - x * (1.0 + e);
        let (mut lo, mut hi) = (0.0_f64, (1.0 / x).min(1.0));
        // g(0) = ln(1 + x) − x < 0; g → +∞ as x e → 1, and g(1) = ln((1+x)/(1−x)) − 2x > 0
        for _ in 0..crate::analysis::MAX_BISECTIONS {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if g(mid) < 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Ok(0.5 * (lo + hi))
    }

    /// Fraction `1 − e²` of the impact's kinetic energy dissipated by the ground
    /// ([`Self::restitution`]).
    ///
    /// # Errors
    /// As [`Self::restitution`].
    pub fn impact_dissipated_fraction(&self, v0: f64) -> Result<f64> {
        Ok(1.0 - self.restitution(v0)?.powi(2))
    }
}

/// The tangential (no-slip) contact law; the report does not give one (§2.2.1).
///
/// `v_s = ẋ_F + r α̇` is the slip velocity of the foot's material contact point (foot centre
/// velocity plus rolling), `z` the penetration.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum TangentialLaw {
    /// A tangential spring–damper anchored at touchdown (`δ = ∫ v_s dt` since touchdown),
    /// with Hunt–Crossley-like scaling by the penetration, so it vanishes with the normal
    /// force:
    /// ```text
    /// F_t = −(z / z_ref) K δ − λ z v_s,      z_ref = 10⁻⁵ m (TANGENTIAL_REFERENCE_DEPTH)
    /// ```
    /// (`K`, `λ` of the normal law). Rolling of the arc foot advects the contact point without
    /// stretching the spring (only slip `v_s` does).
    AnchoredSpring,
    /// Regularised Coulomb friction `F_t = −μ F_n tanh(v_s / v_ε)`.
    RegularisedCoulomb {
        /// Friction coefficient μ (dimensionless, > 0).
        mu: f64,
        /// Regularisation velocity v_ε (m/s, > 0).
        v_eps: f64,
    },
    /// Regularised Coulomb friction with the algebraic sign function
    /// `F_t = −μ F_n v_s / √(v_s² + v_ε²)`, the form of MuJoCo-style and many multibody codes:
    /// the same slope μ F_n / v_ε at `v_s = 0` as the tanh form, but it approaches ±μ F_n
    /// algebraically (`1 − v_ε²/(2 v_s²)`) rather than exponentially.
    AlgebraicCoulomb {
        /// Friction coefficient μ (dimensionless, > 0).
        mu: f64,
        /// Regularisation velocity v_ε (m/s, > 0).
        v_eps: f64,
    },
}

impl TangentialLaw {
    /// The comparison law of `docs/models/compliant-walker.md`: μ = 1, v_ε = 10⁻⁴ m/s.
    pub fn coulomb_default() -> Self {
        Self::RegularisedCoulomb {
            mu: 1.0,
            v_eps: 1e-4,
        }
    }

    /// The algebraic comparison law: μ = 1, v_ε = 10⁻⁴ m/s (as [`Self::coulomb_default`]).
    pub fn algebraic_coulomb_default() -> Self {
        Self::AlgebraicCoulomb {
            mu: 1.0,
            v_eps: 1e-4,
        }
    }

    /// The regularised sign `s(v_s) ∈ (−1, 1)` of the Coulomb laws (`tanh(v_s/v_ε)` or
    /// `v_s/√(v_s² + v_ε²)`) and μ; `None` for [`Self::AnchoredSpring`].
    pub fn coulomb_sign(&self, vs: f64) -> Option<(f64, f64)> {
        match *self {
            Self::AnchoredSpring => None,
            Self::RegularisedCoulomb { mu, v_eps } => Some((mu, (vs / v_eps).tanh())),
            Self::AlgebraicCoulomb { mu, v_eps } => Some((mu, vs / vs.hypot(v_eps))),
        }
    }

    fn validate(&self) -> Result<()> {
        if let Self::RegularisedCoulomb { mu, v_eps } | Self::AlgebraicCoulomb { mu, v_eps } = *self
        {
            ensure_positive("mu", mu)?;
            ensure_positive("v_eps", v_eps)?;
        }
        Ok(())
    }
}

/// A linear spring–damper along each leg between the leg end and the foot mass (report §2.2.3,
/// Figure 2.12): the foot moves along the leg, rest length L.
///
/// ```text
/// F_leg = −k (ℓ − L) − D ℓ̇,     K_scaled = k L / ((M + m) g),
/// ζ_st = D / (2 √((M + m) k)),   ζ_sw = D / (2 √(m k))                         (2.5)
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LegSpring {
    /// Spring stiffness k (N/m).
    pub stiffness: f64,
    /// Parallel damping D (N·s/m).
    pub damping: f64,
}

/// Parameters of the compliant-contact compass walker.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct CompliantParams {
    /// Hip mass M (kg).
    pub hip_mass: f64,
    /// Foot mass m at each arc centre (kg).
    pub foot_mass: f64,
    /// Leg length L, hip to foot arc centre (m) (rest length of a compliant leg).
    pub leg_length: f64,
    /// Foot arc radius r (m).
    pub foot_radius: f64,
    /// Gravity g (m/s²).
    pub gravity: f64,
    /// Slope γ (rad).
    pub slope_rad: f64,
    /// Normal contact law.
    pub contact: HuntCrossley,
    /// Tangential contact law.
    pub tangential: TangentialLaw,
    /// Leg spring (None: rigid legs, §2.2.2).
    pub leg: Option<LegSpring>,
}

impl CompliantParams {
    /// Checked parameters.
    ///
    /// # Errors
    /// [`Error::NonPositive`] for non-positive masses, lengths, gravity, leg stiffness or
    /// negative leg damping; [`Error::OutOfRange`] for `r ∉ (0, L)` or `γ ∉ (−π/2, π/2)`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        hip_mass: f64,
        foot_mass: f64,
        leg_length: f64,
        foot_radius: f64,
        gravity: f64,
        slope_rad: f64,
        contact: HuntCrossley,
        tangential: TangentialLaw,
    ) -> Result<Self> {
        // masses, lengths, gravity and slope as for the rigid compass walker
        crate::walkers::CompassParams::new(
            hip_mass,
            foot_mass,
            leg_length,
            foot_radius,
            gravity,
            slope_rad,
        )?;
        ensure_in_open("foot_radius", foot_radius, 0.0, leg_length)?;
        let c = HuntCrossley::new(contact.stiffness, contact.damping, contact.exponent)?;
        tangential.validate()?;
        Ok(Self {
            hip_mass,
            foot_mass,
            leg_length,
            foot_radius,
            gravity,
            slope_rad,
            contact: c,
            tangential,
            leg: None,
        })
    }

    /// The report's walker (§2.2.1): M = 3 kg, m = 0.1 kg, L = 0.7 m, r = 0.05 m,
    /// g = [`phs_core::STANDARD_GRAVITY`] = 9.806 65 m/s² (the report prints no value of g),
    /// Hunt–Crossley ground [`HuntCrossley::report_d5_1`], rigid legs, the anchored-spring
    /// tangential law, on slope `slope_rad`.
    ///
    /// # Errors
    /// As [`Self::new`] (for the slope).
    pub fn report_d5_1(slope_rad: f64) -> Result<Self> {
        Self::new(
            3.0,
            0.1,
            0.7,
            0.05,
            phs_core::STANDARD_GRAVITY,
            slope_rad,
            HuntCrossley::report_d5_1(),
            TangentialLaw::AnchoredSpring,
        )
    }

    /// The same walker with compliant legs of scaled stiffness `k_scaled = k L/((M+m) g)` and
    /// stance damping ratio `zeta_st` (report §2.2.3, (2.5)): `k = K (M+m) g / L`,
    /// `D = 2 ζ_st √((M+m) k)`.
    ///
    /// # Errors
    /// [`Error::NonPositive`] unless `k_scaled > 0`; [`Error::Negative`] for `zeta_st < 0`;
    /// [`Error::NonFinite`] if the leg stiffness or damping overflows.
    pub fn with_compliant_legs(mut self, k_scaled: f64, zeta_st: f64) -> Result<Self> {
        ensure_positive("k_scaled", k_scaled)?;
        ensure_finite("zeta_st", zeta_st)?;
        if zeta_st < 0.0 {
            return Err(Error::Negative {
                name: "zeta_st",
                value: zeta_st,
            });
        }
        let mt = self.hip_mass + self.foot_mass;
        let k = k_scaled * mt * self.gravity / self.leg_length;
        let damping = 2.0 * zeta_st * (mt * k).sqrt();
        // k_scaled or zeta_st near f64::MAX overflowed to an infinite spring inside `Ok`
        ensure_finite("leg stiffness", k)?;
        ensure_finite("leg damping", damping)?;
        self.leg = Some(LegSpring {
            stiffness: k,
            damping,
        });
        Ok(self)
    }

    /// The same walker with another slope (rad).
    ///
    /// # Errors
    /// [`Error::OutOfRange`] for `γ ∉ (−π/2, π/2)`.
    pub fn with_slope(mut self, slope_rad: f64) -> Result<Self> {
        self.slope_rad = ensure_in_open(
            "slope_rad",
            slope_rad,
            -std::f64::consts::FRAC_PI_2,
            std::f64::consts::FRAC_PI_2,
        )?;
        Ok(self)
    }

    /// The same walker with another normal contact law.
    ///
    /// # Errors
    /// As [`HuntCrossley::new`].
    pub fn with_contact(mut self, contact: HuntCrossley) -> Result<Self> {
        self.contact = HuntCrossley::new(contact.stiffness, contact.damping, contact.exponent)?;
        Ok(self)
    }

    /// The same walker with another tangential law.
    ///
    /// # Errors
    /// [`Error::NonPositive`] for a non-positive μ or v_ε.
    pub fn with_tangential(mut self, law: TangentialLaw) -> Result<Self> {
        law.validate()?;
        self.tangential = law;
        Ok(self)
    }

    /// Total mass M + 2m (kg).
    pub fn total_mass(&self) -> f64 {
        self.hip_mass + 2.0 * self.foot_mass
    }

    /// Stance and swing damping ratios `(ζ_st, ζ_sw)` of (2.5), `None` for rigid legs.
    pub fn damping_ratios(&self) -> Option<(f64, f64)> {
        self.leg.map(|l| {
            (
                l.damping / (2.0 * ((self.hip_mass + self.foot_mass) * l.stiffness).sqrt()),
                l.damping / (2.0 * (self.foot_mass * l.stiffness).sqrt()),
            )
        })
    }
}
