//! The four designs of chapter 3 of the report (section 3.5), with parameters and validation.
//!
//! The report states no numerical parameter values for any design (its chapter-4 figures are
//! in normalised units), so every `report_d5_1()` preset is the normalised one `k = 1`, lever
//! length / pulley radius `= 1`, and says so.

use std::f64::consts::FRAC_PI_2;

use crate::design::{Configuration, Dims, DualScalar, VsaDesign};
use crate::error::{Error, Result, ensure_positive};

// ---------------------------------------------------------------------------------------------
// Design I: vsaUT
// ---------------------------------------------------------------------------------------------

/// Parameters of design I (vsaUT).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct VsaUtParams {
    /// Elastic constant k of the zero-free-length linear spring (N/m).
    pub spring_constant: f64,
    /// Maximum lever length ℓ (m).
    pub lever_length: f64,
}

impl VsaUtParams {
    /// Normalised preset `k = 1 N/m, ℓ = 1 m`. The report (D5.1, section 3.5.1) gives no values.
    pub fn report_d5_1() -> Self {
        Self {
            spring_constant: 1.0,
            lever_length: 1.0,
        }
    }
}

/// Design I, the vsaUT (report section 3.5.1, eqs. 3.25–3.27; section 4.5.1).
///
/// One zero-free-length linear spring behind a lever arm of variable length q1; q2 moves the
/// output. n = 2, m = 1; q = (q1, q2) in m, r in m, s in m.
/// ```text
/// s = λ(q, r) = ℓ (r − q2) / q1                              (3.25)
/// H(s) = ½ k s²
/// A = −ℓ/q1 [ (r − q2)/q1, 1 ],  B = ℓ/q1                     (3.26)
/// F = −k ℓ² (r − q2)/q1²,  K = −∂F/∂r = k ℓ²/q1²               (3.27)
/// ```
/// Domain: `q1 > 0` (lever arm) and `|r − q2| ≤ q1` (`sin φ` defined).
///
/// # Examples
/// ```
/// use vsa_designs::{Configuration, VsaDesign, VsaUt, VsaUtParams};
/// let d = VsaUt::new(VsaUtParams::report_d5_1()).unwrap();
/// let k = d.stiffness(&Configuration::new(&[0.5, 0.0], 0.1).unwrap()).unwrap();
/// approx::assert_relative_eq!(k, 4.0, epsilon = 1e-12);
/// assert!(d.stiffness(&Configuration::new(&[-0.5, 0.0], 0.1).unwrap()).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VsaUt {
    params: VsaUtParams,
}

impl VsaUt {
    /// Validates the parameters.
    ///
    /// # Errors
    /// [`Error::NonFinite`] / [`Error::NonPositive`] for a non-positive k or ℓ.
    pub fn new(params: VsaUtParams) -> Result<Self> {
        ensure_positive("spring_constant", params.spring_constant)?;
        ensure_positive("lever_length", params.lever_length)?;
        Ok(Self { params })
    }

    /// The parameters.
    pub fn params(&self) -> &VsaUtParams {
        &self.params
    }
}

impl VsaDesign for VsaUt {
    fn name(&self) -> &str {
        "Design I (vsaUT)"
    }
    fn dims(&self) -> Dims {
        Dims { dof: 2, springs: 1 }
    }
    fn kinematics<D: DualScalar>(&self, q: &[D], r: D) -> Vec<D> {
        vec![(r - q[1]) / q[0] * self.params.lever_length]
    }
    fn energy<D: DualScalar>(&self, s: &[D]) -> D {
        s[0] * s[0] * (0.5 * self.params.spring_constant)
    }
    fn check_configuration(&self, c: &Configuration) -> Result<()> {
        let q1 = c.q()[0];
        if q1 <= 0.0 {
            return Err(Error::LeverArmNotPositive { value: q1 });
        }
        let sin_phi = (c.r() - c.q()[1]) / q1;
        if sin_phi.abs() > 1.0 {
            return Err(Error::LeverAngleOutOfRange { sin_phi });
        }
        Ok(())
    }
}

// ---------------------------------------------------------------------------------------------
// Design II: AwAS
// ---------------------------------------------------------------------------------------------

/// Parameters of design II (AwAS).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct AwasParams {
    /// Elastic constant k of each of the two linear springs (N/m).
    pub spring_constant: f64,
    /// Spring state l0 at α = 0 (m).
    pub rest_state: f64,
}

impl AwasParams {
    /// Normalised preset `k = 1 N/m, l0 = 1 m`. The report (section 3.5.2) gives no values.
    pub fn report_d5_1() -> Self {
        Self {
            spring_constant: 1.0,
            rest_state: 1.0,
        }
    }
}

/// Design II, the AwAS (report section 3.5.2, eqs. 3.28–3.30).
///
/// Two linear springs at a lever arm of variable length q1 (m); q2 (rad) positions the output
/// r (rad). n = 2, m = 2.
/// ```text
/// α = q2 − r,  s = [l0 − q1 sin α, l0 + q1 sin α]               (3.28)
/// H(s) = ½ k (s1² + s2²) = k (l0² + q1² sin²α)
/// A = [[−sin α, −q1 cos α], [sin α, q1 cos α]],  B = [q1 cos α, −q1 cos α]   (3.29)
/// F = −Bᵀ e_S = +2 k q1² sin α cos α   (the report prints −, see docs/errata/vsa-designs.md)
/// K = −∂F/∂r = 2 k q1² cos 2α                                   (3.30)
/// ```
/// Domain: `q1 > 0`.
///
/// # Examples
/// ```
/// use vsa_designs::{Awas, AwasParams, Configuration, VsaDesign};
/// let d = Awas::new(AwasParams::report_d5_1()).unwrap();
/// let k = d.stiffness(&Configuration::new(&[0.5, 0.0], 0.0).unwrap()).unwrap();
/// approx::assert_relative_eq!(k, 2.0 * 0.25, epsilon = 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Awas {
    params: AwasParams,
}

impl Awas {
    /// Validates the parameters.
    ///
    /// # Errors
    /// [`Error::NonFinite`] / [`Error::NonPositive`] for a non-positive k or l0.
    pub fn new(params: AwasParams) -> Result<Self> {
        ensure_positive("spring_constant", params.spring_constant)?;
        ensure_positive("rest_state", params.rest_state)?;
        Ok(Self { params })
    }

    /// The parameters.
    pub fn params(&self) -> &AwasParams {
        &self.params
    }
}

impl VsaDesign for Awas {
    fn name(&self) -> &str {
        "Design II (AwAS)"
    }
    fn dims(&self) -> Dims {
        Dims { dof: 2, springs: 2 }
    }
    fn kinematics<D: DualScalar>(&self, q: &[D], r: D) -> Vec<D> {
        let alpha = q[1] - r;
        let l0 = D::from(self.params.rest_state);
        let d = q[0] * alpha.sin();
        vec![l0 - d, l0 + d]
    }
    fn energy<D: DualScalar>(&self, s: &[D]) -> D {
        (s[0] * s[0] + s[1] * s[1]) * (0.5 * self.params.spring_constant)
    }
    fn check_configuration(&self, c: &Configuration) -> Result<()> {
        let q1 = c.q()[0];
        if q1 <= 0.0 {
            return Err(Error::LeverArmNotPositive { value: q1 });
        }
        Ok(())
    }
}

// ---------------------------------------------------------------------------------------------
// Quadratic springs (designs III and IV)
// ---------------------------------------------------------------------------------------------

/// Parameters shared by designs III and IV: two identical quadratic springs on a pulley.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct QuadraticSpringParams {
    /// Elastic constant k of each quadratic spring, H_i = k s_i³ / 3 (N/m², i.e. J/m³).
    pub spring_constant: f64,
    /// Pulley radius R (m).
    pub pulley_radius: f64,
}

impl QuadraticSpringParams {
    /// Normalised preset `k = 1 N/m², R = 1 m`, the units in which we draw figures 4.7 and
    /// 4.10 (the report, sections 3.5.3–3.5.4 and 4.5.2–4.5.3, gives no values).
    pub fn report_d5_1() -> Self {
        Self {
            spring_constant: 1.0,
            pulley_radius: 1.0,
        }
    }

    fn validate(&self) -> Result<()> {
        ensure_positive("spring_constant", self.spring_constant)?;
        ensure_positive("pulley_radius", self.pulley_radius)?;
        Ok(())
    }
}

fn quadratic_energy<D: DualScalar>(k: f64, s: &[D]) -> D {
    (s[0].powi(3) + s[1].powi(3)) * (k / 3.0)
}

fn check_positive_springs(s: &[f64]) -> Result<()> {
    for (index, &value) in s.iter().enumerate() {
        if value <= 0.0 {
            return Err(Error::SpringOutsideDomain { index, value });
        }
    }
    Ok(())
}

/// Design III, the antagonistic VSA with quadratic springs (sections 3.5.3, 4.5.2).
///
/// Two linear motors q1, q2 (m) in series with quadratic springs acting on a pulley of radius R
/// at the output angle r (rad). n = 2, m = 2.
/// ```text
/// s = [q1 − R r, q2 + R r]                                       (3.31), (4.15)
/// H(s) = k (s1³ + s2³)/3,   e_S = [k s1², k s2²]
/// A = I,  B = [−R, R]
/// F = −Bᵀ e_S = k R (s1² − s2²)
/// K = −∂F/∂r = 2 k R² (q1 + q2)     (the report prints −2kR²(q1+q2), eq. 3.32)
/// ```
/// Domain: `s_i > 0` (the report's assumption, section 4.5.2).
///
/// # Examples
/// ```
/// use vsa_designs::{Antagonistic, Configuration, QuadraticSpringParams, VsaDesign};
/// let d = Antagonistic::new(QuadraticSpringParams::report_d5_1()).unwrap();
/// let k = d.stiffness(&Configuration::new(&[0.3, 0.5], 0.1).unwrap()).unwrap();
/// approx::assert_relative_eq!(k, 2.0 * 0.8, epsilon = 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Antagonistic {
    params: QuadraticSpringParams,
}

impl Antagonistic {
    /// Validates the parameters.
    ///
    /// # Errors
    /// [`Error::NonFinite`] / [`Error::NonPositive`] for a non-positive k or R.
    pub fn new(params: QuadraticSpringParams) -> Result<Self> {
        params.validate()?;
        Ok(Self { params })
    }

    /// The parameters.
    pub fn params(&self) -> &QuadraticSpringParams {
        &self.params
    }

    /// The configuration with spring loads `(s1, s2)` at output position `r`:
    /// `q1 = s1 + R r, q2 = s2 − R r`.
    ///
    /// # Errors
    /// [`Error::NonFinite`].
    pub fn configuration_at(&self, s1: f64, s2: f64, r: f64) -> Result<Configuration> {
        let rr = self.params.pulley_radius * r;
        Configuration::new(&[s1 + rr, s2 - rr], r)
    }
}

impl VsaDesign for Antagonistic {
    fn name(&self) -> &str {
        "Design III (antagonistic VSA)"
    }
    fn dims(&self) -> Dims {
        Dims { dof: 2, springs: 2 }
    }
    fn kinematics<D: DualScalar>(&self, q: &[D], r: D) -> Vec<D> {
        let rr = r * self.params.pulley_radius;
        vec![q[0] - rr, q[1] + rr]
    }
    fn energy<D: DualScalar>(&self, s: &[D]) -> D {
        quadratic_energy(self.params.spring_constant, s)
    }
    fn check_spring_state(&self, s: &[f64]) -> Result<()> {
        check_positive_springs(s)
    }
}

/// Design IV, the VSJ with mechanical decoupling (sections 3.5.4, 4.5.3).
///
/// q1 (rad) positions the pulley, q2 (m) pretensions both quadratic springs; r (rad).
/// n = 2, m = 2.
/// ```text
/// α = −q1 + r + π/2,  s = [q2 − R α, q2 + R α]                    (3.33), (4.17)
/// H(s) = k (s1³ + s2³)/3
/// A = [[R, 1], [−R, 1]],  B = [−R, R]
/// F = −Bᵀ e_S = k R (s1² − s2²) = −4 k R² q2 α
/// K = −∂F/∂r = 4 k R² q2            (the report prints −4kR²q2, eq. 3.34)
/// ```
/// Domain: `s_i > 0`.
///
/// # Examples
/// ```
/// use vsa_designs::{Configuration, QuadraticSpringParams, VsaDesign, Vsj};
/// let d = Vsj::new(QuadraticSpringParams::report_d5_1()).unwrap();
/// let c = d.configuration_at(0.4, 0.6, 0.0).unwrap();
/// approx::assert_relative_eq!(d.stiffness(&c).unwrap(), 4.0 * 0.5, epsilon = 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vsj {
    params: QuadraticSpringParams,
}

impl Vsj {
    /// Validates the parameters.
    ///
    /// # Errors
    /// [`Error::NonFinite`] / [`Error::NonPositive`] for a non-positive k or R.
    pub fn new(params: QuadraticSpringParams) -> Result<Self> {
        params.validate()?;
        Ok(Self { params })
    }

    /// The parameters.
    pub fn params(&self) -> &QuadraticSpringParams {
        &self.params
    }

    /// The configuration with spring loads `(s1, s2)` at output position `r`:
    /// `q2 = (s1 + s2)/2`, `α = (s2 − s1)/(2R)`, `q1 = r + π/2 − α`.
    ///
    /// # Errors
    /// [`Error::NonFinite`].
    pub fn configuration_at(&self, s1: f64, s2: f64, r: f64) -> Result<Configuration> {
        let alpha = (s2 - s1) / (2.0 * self.params.pulley_radius);
        Configuration::new(&[r + FRAC_PI_2 - alpha, 0.5 * (s1 + s2)], r)
    }
}

impl VsaDesign for Vsj {
    fn name(&self) -> &str {
        "Design IV (VSJ)"
    }
    fn dims(&self) -> Dims {
        Dims { dof: 2, springs: 2 }
    }
    fn kinematics<D: DualScalar>(&self, q: &[D], r: D) -> Vec<D> {
        let ra = (-q[0] + r + FRAC_PI_2) * self.params.pulley_radius;
        vec![q[1] - ra, q[1] + ra]
    }
    fn energy<D: DualScalar>(&self, s: &[D]) -> D {
        quadratic_energy(self.params.spring_constant, s)
    }
    fn check_spring_state(&self, s: &[f64]) -> Result<()> {
        check_positive_springs(s)
    }
}

// ---------------------------------------------------------------------------------------------
// The four designs behind one type
// ---------------------------------------------------------------------------------------------

/// One of the four designs of the report, for code that treats them side by side.
///
/// # Examples
/// ```
/// use vsa_designs::{BuiltinDesign, VsaDesign};
/// let all = BuiltinDesign::report_d5_1();
/// assert_eq!(all.len(), 4);
/// assert_eq!(all[0].dims().springs, 1);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BuiltinDesign {
    /// Design I.
    VsaUt(VsaUt),
    /// Design II.
    Awas(Awas),
    /// Design III.
    Antagonistic(Antagonistic),
    /// Design IV.
    Vsj(Vsj),
}

impl BuiltinDesign {
    /// The four designs with their `report_d5_1()` (normalised) parameters, in report order.
    pub fn report_d5_1() -> [BuiltinDesign; 4] {
        // The presets are valid by construction (positive constants).
        [
            BuiltinDesign::VsaUt(VsaUt {
                params: VsaUtParams::report_d5_1(),
            }),
            BuiltinDesign::Awas(Awas {
                params: AwasParams::report_d5_1(),
            }),
            BuiltinDesign::Antagonistic(Antagonistic {
                params: QuadraticSpringParams::report_d5_1(),
            }),
            BuiltinDesign::Vsj(Vsj {
                params: QuadraticSpringParams::report_d5_1(),
            }),
        ]
    }

    /// A valid configuration from a point `u ∈ [0, 1)³` of the unit cube, for sampling studies
    /// and property tests. The sampling boxes (report units, normalised parameters):
    ///
    /// ```text
    /// vsaUT:   q1 ∈ [0.2, 1.2] m, q2 ∈ [−0.5, 0.5] m, r = q2 + q1 (1.6 u3 − 0.8)   (|sin φ| ≤ 0.8)
    /// AwAS:    q1 ∈ [0.1, 1.1] m, q2 ∈ [−0.6, 0.6] rad, r ∈ [−0.1, 0.1] rad
    /// III, IV: s1, s2 ∈ [0.1, 1.1] m (spring loads), r ∈ [−0.5, 0.5] rad
    /// ```
    ///
    /// # Errors
    /// [`Error::NonFinite`] for non-finite `u`.
    ///
    /// # Examples
    /// ```
    /// use vsa_designs::{BuiltinDesign, VsaDesign};
    /// for d in BuiltinDesign::report_d5_1() {
    ///     let c = d.sample_configuration([0.3, 0.9, 0.1]).unwrap();
    ///     assert!(d.evaluate(&c).is_ok());
    /// }
    /// ```
    pub fn sample_configuration(&self, u: [f64; 3]) -> Result<Configuration> {
        match self {
            BuiltinDesign::VsaUt(_) => {
                let (q1, q2) = (0.2 + u[0], u[1] - 0.5);
                Configuration::new(&[q1, q2], q2 + q1 * (1.6 * u[2] - 0.8))
            }
            BuiltinDesign::Awas(_) => {
                Configuration::new(&[0.1 + u[0], 1.2 * u[1] - 0.6], 0.2 * u[2] - 0.1)
            }
            BuiltinDesign::Antagonistic(d) => {
                d.configuration_at(0.1 + u[0], 0.1 + u[1], u[2] - 0.5)
            }
            BuiltinDesign::Vsj(d) => d.configuration_at(0.1 + u[0], 0.1 + u[1], u[2] - 0.5),
        }
    }

    /// A short identifier (`"vsaut"`, `"awas"`, `"antagonistic"`, `"vsj"`).
    pub fn id(&self) -> &'static str {
        match self {
            BuiltinDesign::VsaUt(_) => "vsaut",
            BuiltinDesign::Awas(_) => "awas",
            BuiltinDesign::Antagonistic(_) => "antagonistic",
            BuiltinDesign::Vsj(_) => "vsj",
        }
    }
}

macro_rules! dispatch {
    ($self:ident, $d:ident => $e:expr) => {
        match $self {
            BuiltinDesign::VsaUt($d) => $e,
            BuiltinDesign::Awas($d) => $e,
            BuiltinDesign::Antagonistic($d) => $e,
            BuiltinDesign::Vsj($d) => $e,
        }
    };
}

impl VsaDesign for BuiltinDesign {
    fn name(&self) -> &str {
        dispatch!(self, d => d.name())
    }
    fn dims(&self) -> Dims {
        dispatch!(self, d => d.dims())
    }
    fn kinematics<D: DualScalar>(&self, q: &[D], r: D) -> Vec<D> {
        dispatch!(self, d => d.kinematics(q, r))
    }
    fn energy<D: DualScalar>(&self, s: &[D]) -> D {
        dispatch!(self, d => d.energy(s))
    }
    fn check_configuration(&self, c: &Configuration) -> Result<()> {
        dispatch!(self, d => d.check_configuration(c))
    }
    fn check_spring_state(&self, s: &[f64]) -> Result<()> {
        dispatch!(self, d => d.check_spring_state(s))
    }
}

/// Point `i` of the additive-recurrence low-discrepancy sequence in `[0, 1)^D` (Roberts' R_D
/// sequence, `u_i = frac(½ + i α)`, `α_k = φ_D^{−k}` with `φ_D` the real root of
/// `x^{D+1} = x + 1`): deterministic, evenly spread sample points for studies over
/// configurations.
///
/// # Examples
/// ```
/// let u: [f64; 3] = vsa_designs::low_discrepancy(7);
/// assert!(u.iter().all(|x| (0.0..1.0).contains(x)));
/// ```
pub fn low_discrepancy<const D: usize>(i: usize) -> [f64; D] {
    // φ_D by fixed-point iteration x ← (1 + x)^{1/(D+1)}
    let mut phi = 2.0_f64;
    for _ in 0..64 {
        phi = (1.0 + phi).powf(1.0 / (D as f64 + 1.0));
    }
    let mut out = [0.0; D];
    let mut a = 1.0;
    for v in out.iter_mut() {
        a /= phi;
        *v = (0.5 + i as f64 * a).fract();
    }
    out
}
