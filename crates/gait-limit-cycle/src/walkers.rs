//! Rigid passive walkers: the simplest walking model (Garcia et al. 1998) and the compass walker
//! with the report's mass configuration and rolling arc feet (report §2.2.1, rigid contact).
//!
//! State ordering (both walkers): `x = [θ, φ, θ̇, φ̇]` — θ is the stance-leg angle from the
//! slope normal (positive when the hip is uphill of the stance foot, Garcia's convention), φ the
//! angle between stance and swing leg, so the swing leg makes `ψ = θ − φ` with the normal.
//! Positions in the slope frame (s downhill along the slope, n along the slope normal):
//!
//! ```text
//! stance-foot arc centre  C = (−r θ, r)                    (rolling without slip)
//! hip                     H = C + L (−sin θ, cos θ)
//! swing-foot arc centre   F = H + L (sin ψ, −cos ψ)
//! gravity                 g (sin γ, −cos γ)
//! swing-foot clearance    h_F = L (cos θ − cos ψ)          (= 0 ⇔ φ = 2θ for equal feet)
//! ```
//!
//! Heel strike (plastic, instantaneous double support, the old stance foot leaves the ground
//! without impulse), conserving (a) the angular momentum of the whole walker about the new
//! contact point and (b) that of the trailing leg about the hip; the legs swap roles:
//! `θ⁺ = θ⁻ − φ⁻ (= −θ⁻ when φ⁻ = 2θ⁻)`, `φ⁺ = −φ⁻`.

use nalgebra::{DMatrix, Matrix2, Vector2};
use phs_core::ode::Direction;

use crate::error::{Result, ensure_in_open, ensure_positive};
use crate::floquet::SectionCoordinate;
use crate::flow::Autonomous;
use crate::hybrid::{FailureMode, GuardAction, HybridSystem};
use crate::poincare::SectionChart;

/// Guard index of the heel strike.
pub const HEEL_STRIKE: usize = 0;
/// Guard index of the fall detector (hip reaches the slope: cos θ = 0).
pub const FALL: usize = 1;

/// Fraction of the asymptotic inter-leg angle `2 θ*(γ) ≈ 2 · 0.943 γ^{1/3}` below which a
/// swing-foot ground crossing is foot scuffing (passed through) rather than a heel strike.
///
/// The kneeless walker's swing foot briefly dips below the slope near mid-stance (report
/// §2.2.1, Garcia et al. 1998 ignore it); such crossings have |φ| ≪ 2θ*, heel strikes |φ| ≈ 2θ*.
/// At γ = 1e-4 the mid-stance crossing has |φ| ≈ 0.013 rad and the heel strike 0.087 rad; 0.3
/// separates them with margin on both sides (see docs/models/walkers.md).
pub const SCUFF_FRACTION: f64 = 0.3;

/// Smallest |φ| (rad) of a heel strike on slope γ: `SCUFF_FRACTION · 2 · 0.943 |γ|^{1/3}`,
/// at least 1e-3 rad.
pub fn min_strike_angle(gamma: f64) -> f64 {
    (SCUFF_FRACTION * 2.0 * 0.943 * gamma.abs().cbrt()).max(1e-3)
}

fn slope(gamma: f64) -> Result<f64> {
    ensure_in_open(
        "slope_rad",
        gamma,
        -std::f64::consts::FRAC_PI_2,
        std::f64::consts::FRAC_PI_2,
    )
}

/// Guards shared by both walkers: heel strike `L(cos θ − cos ψ) + drop` (swing-foot clearance
/// above the possibly lowered ground) and fall `cos θ` (hip on the slope), both falling.
fn walker_guard(i: usize, x: &[f64], leg: f64, drop: f64) -> f64 {
    match i {
        HEEL_STRIKE => leg * (x[0].cos() - (x[0] - x[1]).cos()) + drop,
        _ => x[0].cos(),
    }
}

/// Heel strike iff the swing foot is ahead (θ < 0, ψ = θ − φ > 0) and the legs are apart
/// (|φ| > `min_angle`, else scuffing: ignored); the fall guard is a failure.
fn walker_action(i: usize, x: &[f64], min_angle: f64) -> GuardAction {
    let (theta, phi) = (x[0], x[1]);
    match i {
        HEEL_STRIKE if theta < 0.0 && phi < -min_angle && theta - phi > 0.0 => GuardAction::Reset,
        HEEL_STRIKE => GuardAction::Ignore,
        _ => GuardAction::Fail(FailureMode::Fell),
    }
}

/// The simplest walking model (Garcia, Chatterjee, Ruina & Coleman 1998): hip mass M, point
/// feet of mass m/M → 0, leg length L; time scaled by √(L/g) (dimensionless).
///
/// ```text
/// θ̈ = sin(θ − γ)
/// φ̈ = sin(θ − γ) + (θ̇² − cos(θ − γ)) sin φ
/// heel strike (φ = 2θ, general φ⁻ for a step-down):
///   θ⁺ = θ⁻ − φ⁻,  φ⁺ = −φ⁻,  θ̇⁺ = cos(φ⁻) θ̇⁻,  φ̇⁺ = (1 − cos φ⁻) θ̇⁺
/// ```
///
/// Garcia et al.'s equations (3)–(5) with φ⁻ = 2θ⁻. Section chart: `z = (θ, θ̇)` after heel
/// strike, `lift(z) = (θ, 2θ, θ̇, (1 − cos 2θ) θ̇)`.
///
/// # Examples
/// ```
/// use gait_limit_cycle::{FixedPointOptions, SimplestWalker, StrideMap, StrideOptions, find_fixed_point};
/// let w = SimplestWalker::garcia_1998(0.009)?;
/// let map = StrideMap::new(&w, StrideOptions::default());
/// let fp = find_fixed_point(&map, &w.seed(), &FixedPointOptions::default())?;
/// approx::assert_abs_diff_eq!(fp.z[0], 0.200310900, epsilon = 1e-6);
/// assert!(fp.is_stable());
/// # Ok::<(), gait_limit_cycle::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "SimplestWalkerRepr")
)]
pub struct SimplestWalker {
    gamma: f64,
    min_strike_angle: f64,
    ground_drop: f64,
}

/// The serialised fields of a [`SimplestWalker`], checked by its constructor on deserialisation.
/// `min_strike_angle` is derived from the slope: the constructor recomputes it (the
/// serialised value is ignored).
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct SimplestWalkerRepr {
    gamma: f64,
    ground_drop: f64,
}

#[cfg(feature = "serde")]
impl TryFrom<SimplestWalkerRepr> for SimplestWalker {
    type Error = crate::error::Error;
    fn try_from(r: SimplestWalkerRepr) -> Result<Self> {
        Self::new(r.gamma)?.with_ground_drop(r.ground_drop)
    }
}

impl SimplestWalker {
    /// Walker on slope `gamma` (rad, in (−π/2, π/2)) with the default scuffing threshold.
    ///
    /// # Errors
    /// [`crate::Error::OutOfRange`] / [`crate::Error::NonFinite`] for a bad slope.
    pub fn new(gamma: f64) -> Result<Self> {
        Ok(Self {
            gamma: slope(gamma)?,
            min_strike_angle: min_strike_angle(gamma),
            ground_drop: 0.0,
        })
    }

    /// The model of Garcia et al. (1998) on slope `gamma` (rad); same as [`Self::new`].
    ///
    /// # Errors
    /// As [`Self::new`].
    pub fn garcia_1998(gamma: f64) -> Result<Self> {
        Self::new(gamma)
    }

    /// Slope γ (rad).
    pub fn gamma(&self) -> f64 {
        self.gamma
    }

    /// The same walker whose next heel strike is on ground lowered by `drop` (in leg lengths),
    /// for step-down experiments.
    ///
    /// # Errors
    /// [`crate::Error::NonFinite`] for a non-finite drop.
    pub fn with_ground_drop(&self, drop: f64) -> Result<Self> {
        Ok(Self {
            ground_drop: crate::error::ensure_finite("ground_drop", drop)?,
            ..*self
        })
    }

    /// Seed for the stable (long-period) gait: the small-slope scaling `θ* ≈ 0.97 γ^{1/3}`
    /// (Garcia et al.'s γ^{1/3} law; 0.97 is our converged coefficient for γ → 0) with the θ̇* that brings the linearised inverted pendulum
    /// `θ̈ = θ − γ` from θ* to −θ* in the step time τ ≈ 3.85 (the long-period gait's τ):
    /// `θ̇* = −(θ*(1 + cosh τ) − γ(cosh τ − 1)) / sinh τ`.
    pub fn seed(&self) -> Vec<f64> {
        let g = self.gamma;
        let t = 0.97 * g.abs().cbrt();
        let tau: f64 = 3.85;
        let (ch, sh) = (tau.cosh(), tau.sinh());
        vec![t, -(t * (1.0 + ch) - g * (ch - 1.0)) / sh]
    }

    /// Total energy per unit M g L in the small-foot-mass limit (hip only):
    /// `E = ½ θ̇² + cos(θ − γ)`, conserved during swing.
    pub fn energy(&self, x: &[f64]) -> f64 {
        0.5 * x[2] * x[2] + (x[0] - self.gamma).cos()
    }
}

impl Autonomous for SimplestWalker {
    fn dim(&self) -> usize {
        4
    }
    fn rhs(&self, x: &[f64], dx: &mut [f64]) {
        let (th, ph, thd) = (x[0], x[1], x[2]);
        let s = (th - self.gamma).sin();
        let c = (th - self.gamma).cos();
        dx[0] = x[2];
        dx[1] = x[3];
        dx[2] = s;
        dx[3] = s + (thd * thd - c) * ph.sin();
    }
    fn jacobian(&self, x: &[f64], j: &mut DMatrix<f64>) {
        let (th, ph, thd) = (x[0], x[1], x[2]);
        let s = (th - self.gamma).sin();
        let c = (th - self.gamma).cos();
        j.fill(0.0);
        j[(0, 2)] = 1.0;
        j[(1, 3)] = 1.0;
        j[(2, 0)] = c;
        j[(3, 0)] = c + s * ph.sin();
        j[(3, 1)] = (thd * thd - c) * ph.cos();
        j[(3, 2)] = 2.0 * thd * ph.sin();
    }
}

impl HybridSystem for SimplestWalker {
    fn guard_count(&self) -> usize {
        2
    }
    fn guard(&self, i: usize, x: &[f64]) -> f64 {
        walker_guard(i, x, 1.0, self.ground_drop)
    }
    fn guard_direction(&self, _i: usize) -> Direction {
        Direction::Falling
    }
    fn on_guard(&self, i: usize, x: &[f64]) -> GuardAction {
        walker_action(i, x, self.min_strike_angle)
    }
    fn reset(&self, _i: usize, x: &[f64], out: &mut [f64]) {
        let (th, ph, thd) = (x[0], x[1], x[2]);
        let c = ph.cos();
        out[0] = th - ph;
        out[1] = -ph;
        out[2] = c * thd;
        out[3] = (1.0 - c) * c * thd;
    }
    fn guard_gradient(&self, i: usize, x: &[f64], g: &mut [f64]) {
        g.fill(0.0);
        match i {
            HEEL_STRIKE => {
                let sp = (x[0] - x[1]).sin();
                g[0] = -x[0].sin() + sp;
                g[1] = -sp;
            }
            _ => g[0] = -x[0].sin(),
        }
    }
    fn reset_jacobian(&self, _i: usize, x: &[f64], j: &mut DMatrix<f64>) {
        let (ph, thd) = (x[1], x[2]);
        let (c, s) = (ph.cos(), ph.sin());
        j.fill(0.0);
        j[(0, 0)] = 1.0;
        j[(0, 1)] = -1.0;
        j[(1, 1)] = -1.0;
        j[(2, 1)] = -s * thd;
        j[(2, 2)] = c;
        // d/dφ [(1 − c) c θ̇] = (s c − (1 − c) s) θ̇ = s (2c − 1) θ̇
        j[(3, 1)] = s * (2.0 * c - 1.0) * thd;
        j[(3, 2)] = (1.0 - c) * c;
    }
}

impl SectionChart for SimplestWalker {
    fn reduced_dim(&self) -> usize {
        2
    }
    fn lift(&self, z: &[f64], x: &mut [f64]) {
        x[0] = z[0];
        x[1] = 2.0 * z[0];
        x[2] = z[1];
        x[3] = (1.0 - (2.0 * z[0]).cos()) * z[1];
    }
    fn project(&self, x: &[f64], z: &mut [f64]) {
        z[0] = x[0];
        z[1] = x[2];
    }
    /// `θ` (rad) and `θ̇` (rad per time unit √(L/g)) after heel strike.
    fn coordinates(&self) -> Vec<SectionCoordinate> {
        vec![
            SectionCoordinate::new("θ", "rad"),
            SectionCoordinate::new("θ̇", "rad·√(g/L)"),
        ]
    }
    fn lift_jacobian(&self, z: &[f64], j: &mut DMatrix<f64>) {
        j.fill(0.0);
        j[(0, 0)] = 1.0;
        j[(1, 0)] = 2.0;
        j[(2, 1)] = 1.0;
        j[(3, 0)] = 2.0 * (2.0 * z[0]).sin() * z[1];
        j[(3, 1)] = 1.0 - (2.0 * z[0]).cos();
    }
    fn project_jacobian(&self, _x: &[f64], j: &mut DMatrix<f64>) {
        j.fill(0.0);
        j[(0, 0)] = 1.0;
        j[(1, 2)] = 1.0;
    }
}

/// Parameters of the compass walker with point masses and arc feet.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct CompassParams {
    /// Hip mass M (kg).
    pub hip_mass: f64,
    /// Foot mass m at each arc centre (kg).
    pub foot_mass: f64,
    /// Leg length L from the hip to the foot's arc centre (m).
    pub leg_length: f64,
    /// Foot (arc) radius r (m), ≥ 0 (0: point feet).
    pub foot_radius: f64,
    /// Gravitational acceleration g (m/s²).
    pub gravity: f64,
    /// Slope γ (rad).
    pub slope_rad: f64,
}

impl CompassParams {
    /// Checked parameters.
    ///
    /// # Errors
    /// [`crate::Error::NonPositive`] for non-positive (or non-finite) masses, leg length or
    /// gravity; [`crate::Error::OutOfRange`] for `r ∉ [0, L)` or `γ ∉ (−π/2, π/2)`;
    /// [`crate::Error::NonFinite`] if the time scale `√(g/L)` overflows.
    pub fn new(
        hip_mass: f64,
        foot_mass: f64,
        leg_length: f64,
        foot_radius: f64,
        gravity: f64,
        slope_rad: f64,
    ) -> Result<Self> {
        ensure_positive("hip_mass", hip_mass)?;
        ensure_positive("foot_mass", foot_mass)?;
        ensure_positive("leg_length", leg_length)?;
        ensure_positive("gravity", gravity)?;
        ensure_in_open("foot_radius", foot_radius, -f64::MIN_POSITIVE, leg_length)?;
        slope(slope_rad)?;
        // the time scale √(g/L) of the seed and of the dimensionless walker: a leg of
        // 1e-308 m with g = 9.81 overflowed it to ∞ (an infinite seed inside `Ok`)
        crate::error::ensure_finite("natural frequency sqrt(g/L)", (gravity / leg_length).sqrt())?;
        Ok(Self {
            hip_mass,
            foot_mass,
            leg_length,
            foot_radius: foot_radius.max(0.0),
            gravity,
            slope_rad,
        })
    }

    /// The report's walker (§2.2.1): M = 3 kg, m = 0.1 kg, L = 0.7 m, r = 0.05 m,
    /// g = [`phs_core::STANDARD_GRAVITY`] = 9.806 65 m/s² (the report prints no value of g), on
    /// slope `slope_rad`.
    ///
    /// # Errors
    /// As [`Self::new`] (for the slope).
    pub fn report_d5_1(slope_rad: f64) -> Result<Self> {
        Self::new(3.0, 0.1, 0.7, 0.05, phs_core::STANDARD_GRAVITY, slope_rad)
    }
}

/// The compass walker with rigid contact (the K → ∞ limit of the report's compliant model):
/// point masses M (hip) and m (arc centres of the feet), massless legs, rolling arc feet,
/// plastic heel strike.
///
///
/// State ordering (both walkers): `x = [θ, φ, θ̇, φ̇]` — θ is the stance-leg angle from the
/// slope normal (positive when the hip is uphill of the stance foot, Garcia's convention), φ the
/// angle between stance and swing leg, so the swing leg makes `ψ = θ − φ` with the normal.
/// Positions in the slope frame (s downhill along the slope, n along the slope normal):
///
/// ```text
/// stance-foot arc centre  C = (−r θ, r)                    (rolling without slip)
/// hip                     H = C + L (−sin θ, cos θ)
/// swing-foot arc centre   F = H + L (sin ψ, −cos ψ)
/// gravity                 g (sin γ, −cos γ)
/// swing-foot clearance    h_F = L (cos θ − cos ψ)          (= 0 ⇔ φ = 2θ for equal feet)
/// ```
///
/// Heel strike (plastic, instantaneous double support, the old stance foot leaves the ground
/// without impulse), conserving (a) the angular momentum of the whole walker about the new
/// contact point and (b) that of the trailing leg about the hip; the legs swap roles:
/// `θ⁺ = θ⁻ − φ⁻ (= −θ⁻ when φ⁻ = 2θ⁻)`, `φ⁺ = −φ⁻`.
///
///
/// ```text
/// Σ_i m_i J_iᵀ (J_i q̈ + J̇_i q̇ − g) = 0,   q = (θ, φ),  J_i = ∂p_i/∂q,  p_i ∈ {C, H, F}
/// E = ½ q̇ᵀ M(q) q̇ − Σ_i m_i gᵀ p_i      (conserved during swing)
/// ```
///
/// Section chart: `z = (θ, θ̇, φ̇)` after heel strike, `lift(z) = (θ, 2θ, θ̇, φ̇)` (with m > 0 the
/// post-impact swing velocity is not fixed by θ̇, so the section is three-dimensional).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "CompassWalkerRepr")
)]
pub struct CompassWalker {
    p: CompassParams,
    min_strike_angle: f64,
    ground_drop: f64,
}

/// The serialised fields of a [`CompassWalker`], checked by its constructor on deserialisation.
/// `min_strike_angle` is derived from the slope: the constructor recomputes it (the
/// serialised value is ignored).
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct CompassWalkerRepr {
    p: CompassParams,
    ground_drop: f64,
}

#[cfg(feature = "serde")]
impl TryFrom<CompassWalkerRepr> for CompassWalker {
    type Error = crate::error::Error;
    fn try_from(r: CompassWalkerRepr) -> Result<Self> {
        Self::new(r.p).with_ground_drop(r.ground_drop)
    }
}

/// Point-mass positions, Jacobians and velocity-product accelerations of the walker.
struct Kinematics {
    pos: [Vector2<f64>; 3],
    jac: [Matrix2<f64>; 3],
    /// `J̇_i q̇`.
    acc: [Vector2<f64>; 3],
}

fn cross(a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

impl CompassWalker {
    /// Walker with parameters `p`.
    ///
    /// `p` should come from [`CompassParams::new`]; its fields are public, and a hand-built
    /// `CompassParams` that violates those checks (a zero or NaN mass, say) is not rejected
    /// here. Documented outcome: its strides end in typed errors (the integrator rejects the
    /// non-finite right-hand side of a singular mass matrix; [`crate::simulate_stride`]
    /// rejects a non-finite post-impact state), never in NaN inside `Ok`.
    pub fn new(p: CompassParams) -> Self {
        Self {
            p,
            min_strike_angle: min_strike_angle(p.slope_rad),
            ground_drop: 0.0,
        }
    }

    /// The report's configuration ([`CompassParams::report_d5_1`]) on slope `slope_rad`.
    ///
    /// # Errors
    /// As [`CompassParams::new`].
    pub fn report_d5_1(slope_rad: f64) -> Result<Self> {
        Ok(Self::new(CompassParams::report_d5_1(slope_rad)?))
    }

    /// Parameters.
    pub fn params(&self) -> &CompassParams {
        &self.p
    }

    /// The same walker whose next heel strike is on ground lowered by `drop` (m).
    ///
    /// # Errors
    /// [`crate::Error::NonFinite`] for a non-finite drop.
    pub fn with_ground_drop(&self, drop: f64) -> Result<Self> {
        Ok(Self {
            ground_drop: crate::error::ensure_finite("ground_drop", drop)?,
            ..*self
        })
    }

    /// Seed for the stable gait: the simplest walker's asymptotic seed, in physical units.
    pub fn seed(&self) -> Vec<f64> {
        let s = SimplestWalker {
            gamma: self.p.slope_rad,
            min_strike_angle: self.min_strike_angle,
            ground_drop: 0.0,
        }
        .seed();
        let w = (self.p.gravity / self.p.leg_length).sqrt();
        let thd = s[1] * w;
        vec![s[0], thd, (1.0 - (2.0 * s[0]).cos()) * thd]
    }

    fn kin(&self, q: [f64; 2], qd: [f64; 2]) -> Kinematics {
        let (l, r) = (self.p.leg_length, self.p.foot_radius);
        let (th, ph) = (q[0], q[1]);
        let psi = th - ph;
        let (st, ct) = th.sin_cos();
        let (sp, cp) = psi.sin_cos();
        let (thd, psid) = (qd[0], qd[0] - qd[1]);
        let c = Vector2::new(-r * th, r);
        let h = c + l * Vector2::new(-st, ct);
        let f = h + l * Vector2::new(sp, -cp);
        let jc = Matrix2::new(-r, 0.0, 0.0, 0.0);
        let jh = jc + l * Matrix2::new(-ct, 0.0, -st, 0.0);
        let jf = jh + l * Matrix2::new(cp, -cp, sp, -sp);
        let ac = Vector2::zeros();
        let ah = l * thd * thd * Vector2::new(st, -ct);
        let af = ah + l * psid * psid * Vector2::new(-sp, cp);
        Kinematics {
            pos: [c, h, f],
            jac: [jc, jh, jf],
            acc: [ac, ah, af],
        }
    }

    fn masses(&self) -> [f64; 3] {
        [self.p.foot_mass, self.p.hip_mass, self.p.foot_mass]
    }

    fn gravity_vec(&self) -> Vector2<f64> {
        let (s, c) = self.p.slope_rad.sin_cos();
        self.p.gravity * Vector2::new(s, -c)
    }

    /// Mass matrix M(q) (kg·m²).
    pub fn mass_matrix(&self, q: [f64; 2]) -> Matrix2<f64> {
        let k = self.kin(q, [0.0, 0.0]);
        let m = self.masses();
        (0..3).fold(Matrix2::zeros(), |acc, i| {
            acc + m[i] * k.jac[i].transpose() * k.jac[i]
        })
    }

    /// Total energy E = T + V (J) of state `x`, potential zero at the stance arc centre's
    /// initial position height.
    pub fn energy(&self, x: &[f64]) -> f64 {
        let k = self.kin([x[0], x[1]], [x[2], x[3]]);
        let qd = Vector2::new(x[2], x[3]);
        let m = self.masses();
        let g = self.gravity_vec();
        (0..3)
            .map(|i| {
                let v = k.jac[i] * qd;
                0.5 * m[i] * v.norm_squared() - m[i] * g.dot(&k.pos[i])
            })
            .sum()
    }

    /// Kinetic energy T = ½ q̇ᵀ M(q) q̇ (J); its drop across a heel strike is the impact loss ΔH.
    pub fn kinetic_energy(&self, x: &[f64]) -> f64 {
        let qd = Vector2::new(x[2], x[3]);
        0.5 * qd.dot(&(self.mass_matrix([x[0], x[1]]) * qd))
    }

    /// Step length (m) along the slope of a heel strike at pre-impact state `x`: distance from
    /// the stance contact point `(−r θ, 0)` to the swing contact point (the chord between the
    /// arc centres, `2 L sin θ*` on the cycle). Not the distance walked per stride: that is
    /// [`Self::hip_advance`], which adds the roll of the foot.
    pub fn step_length(&self, x: &[f64]) -> f64 {
        self.swing_contact_point(x)[0] + self.p.foot_radius * x[0]
    }

    /// Advance of the hip along the slope (m) over a stride from the post-impact state
    /// `x_start` to the pre-impact state `x_minus` (same stance chart): with the rolling foot
    /// `H_s = −r θ − L sin θ`, so on a symmetric gait (θ⁺ = −θ⁻ = θ*) the hip advances
    /// `2 L sin θ* + 2 r θ*` — the chord [`Self::step_length`] plus the roll. On a periodic
    /// gait every mass advances by it; the mean walking speed is `hip_advance / duration`.
    pub fn hip_advance(&self, x_start: &[f64], x_minus: &[f64]) -> f64 {
        let (l, r) = (self.p.leg_length, self.p.foot_radius);
        let hip_s = |th: f64| -r * th - l * th.sin();
        hip_s(x_minus[0]) - hip_s(x_start[0])
    }

    /// Angular momentum (kg·m²/s) of the whole walker about point `p` (slope frame, m) in
    /// state `x` (stance chart): `Σ m_i (p_i − p) × v_i`.
    pub fn angular_momentum_about(&self, x: &[f64], p: [f64; 2]) -> f64 {
        let k = self.kin([x[0], x[1]], [x[2], x[3]]);
        let qd = Vector2::new(x[2], x[3]);
        let p = Vector2::new(p[0], p[1]);
        let m = self.masses();
        (0..3)
            .map(|i| m[i] * cross(&(k.pos[i] - p), &(k.jac[i] * qd)))
            .sum()
    }

    /// Contact point of the swing foot (below its arc centre) in the stance chart (m).
    pub fn swing_contact_point(&self, x: &[f64]) -> [f64; 2] {
        let k = self.kin([x[0], x[1]], [0.0, 0.0]);
        [k.pos[2].x, k.pos[2].y - self.p.foot_radius]
    }
}

impl Autonomous for CompassWalker {
    fn dim(&self) -> usize {
        4
    }
    fn rhs(&self, x: &[f64], dx: &mut [f64]) {
        let k = self.kin([x[0], x[1]], [x[2], x[3]]);
        let m = self.masses();
        let g = self.gravity_vec();
        let mut mm = Matrix2::zeros();
        let mut b = Vector2::zeros();
        for i in 0..3 {
            let jt = k.jac[i].transpose();
            mm += m[i] * jt * k.jac[i];
            b += m[i] * jt * (g - k.acc[i]);
        }
        // M is positive definite (det = M m L⁴ ... > 0 for m, M, L > 0), Cramer's rule.
        let det = mm[(0, 0)] * mm[(1, 1)] - mm[(0, 1)] * mm[(1, 0)];
        dx[0] = x[2];
        dx[1] = x[3];
        dx[2] = (mm[(1, 1)] * b[0] - mm[(0, 1)] * b[1]) / det;
        dx[3] = (mm[(0, 0)] * b[1] - mm[(1, 0)] * b[0]) / det;
    }
}

impl HybridSystem for CompassWalker {
    fn guard_count(&self) -> usize {
        2
    }
    fn guard(&self, i: usize, x: &[f64]) -> f64 {
        walker_guard(i, x, self.p.leg_length, self.ground_drop)
    }
    fn guard_direction(&self, _i: usize) -> Direction {
        Direction::Falling
    }
    fn on_guard(&self, i: usize, x: &[f64]) -> GuardAction {
        walker_action(i, x, self.min_strike_angle)
    }
    fn reset(&self, _i: usize, x: &[f64], out: &mut [f64]) {
        let qm = [x[0], x[1]];
        let qdm = Vector2::new(x[2], x[3]);
        let km = self.kin(qm, [x[2], x[3]]);
        let m = self.masses();
        let p = km.pos[2] - Vector2::new(0.0, self.p.foot_radius);
        let qp = [x[0] - x[1], -x[1]];
        let kp = self.kin(qp, [0.0, 0.0]);
        // Physical mass i (old chart) ↔ new chart index: old swing foot → new stance foot (0),
        // hip → hip (1), old stance foot → new swing foot (2).
        let new_index = [2usize, 1, 0];
        let mut a = Matrix2::zeros();
        let mut b = Vector2::zeros();
        for i in 0..3 {
            let rel = km.pos[i] - p;
            let vm = km.jac[i] * qdm;
            b[0] += m[i] * cross(&rel, &vm);
            let jn = kp.jac[new_index[i]];
            for c in 0..2 {
                a[(0, c)] += m[i] * cross(&rel, &jn.column(c).into_owned());
            }
        }
        // Trailing leg (old stance foot, new swing foot) about the hip.
        let rel = km.pos[0] - km.pos[1];
        b[1] = cross(&rel, &(km.jac[0] * qdm));
        let jn = kp.jac[2];
        for c in 0..2 {
            a[(1, c)] = cross(&rel, &jn.column(c).into_owned());
        }
        let det = a[(0, 0)] * a[(1, 1)] - a[(0, 1)] * a[(1, 0)];
        out[0] = qp[0];
        out[1] = qp[1];
        out[2] = (a[(1, 1)] * b[0] - a[(0, 1)] * b[1]) / det;
        out[3] = (a[(0, 0)] * b[1] - a[(1, 0)] * b[0]) / det;
    }
}

impl SectionChart for CompassWalker {
    fn reduced_dim(&self) -> usize {
        3
    }
    fn lift(&self, z: &[f64], x: &mut [f64]) {
        x[0] = z[0];
        x[1] = 2.0 * z[0];
        x[2] = z[1];
        x[3] = z[2];
    }
    fn project(&self, x: &[f64], z: &mut [f64]) {
        z[0] = x[0];
        z[1] = x[2];
        z[2] = x[3];
    }
    /// `θ` (rad), `θ̇` and `φ̇` (rad/s) after heel strike.
    fn coordinates(&self) -> Vec<SectionCoordinate> {
        vec![
            SectionCoordinate::new("θ", "rad"),
            SectionCoordinate::new("θ̇", "rad/s"),
            SectionCoordinate::new("φ̇", "rad/s"),
        ]
    }
}
