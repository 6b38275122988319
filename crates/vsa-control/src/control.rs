//! The control laws of section 5.1.2: nominal (5.8), energy-efficient (5.11)–(5.13) and with
//! stiffness regulation (5.14).

use nalgebra::{DMatrix, DVector};
use phs_core::linalg::{self, Scaling};

use crate::error::{Error, Result, ensure_finite, ensure_finite_derived, ensure_positive};
use crate::field::ControlPoint;

/// Relative threshold for `ker A`: a right singular direction of `A` is in the kernel when its
/// singular value is `≤ KERNEL_RTOL · max(σ_max, 1)`; the same value as vsa-designs'
/// `KERNEL_RTOL` (1e-10, far above the round-off of an `m × n` SVD with `n ≤ 10`).
pub const KERNEL_RTOL: f64 = vsa_designs::KERNEL_RTOL;

/// The force law `Ḟ = g_F(F_d, F) = k_F (F_d − F)`: first-order tracking of the desired output
/// force with bandwidth `k_F` (1/s). The report leaves `g_F` open (section 5.1.2).
///
/// # Examples
/// ```
/// let law = vsa_control::ForceLaw::new(50.0).unwrap();
/// assert_eq!(law.rate(2.0, 1.5), 25.0);
/// assert!(vsa_control::ForceLaw::new(0.0).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "ForceLawRepr")
)]
pub struct ForceLaw {
    gain: f64,
}

/// The serialised fields of a [`ForceLaw`], checked by its constructor on deserialisation.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct ForceLawRepr {
    gain: f64,
}

#[cfg(feature = "serde")]
impl TryFrom<ForceLawRepr> for ForceLaw {
    type Error = Error;
    fn try_from(r: ForceLawRepr) -> Result<Self> {
        Self::new(r.gain)
    }
}

impl ForceLaw {
    /// A force law with bandwidth `gain` (1/s).
    ///
    /// # Errors
    /// [`Error::NonFinite`] / [`Error::NonPositive`].
    pub fn new(gain: f64) -> Result<Self> {
        Ok(Self {
            gain: ensure_positive("force_gain", gain)?,
        })
    }

    /// Bandwidth `k_F` (1/s).
    pub fn gain(&self) -> f64 {
        self.gain
    }

    /// `g_F(F_d, F) = k_F (F_d − F)` (N/s). Plain arithmetic: NaN/±∞ inputs or an overflowing
    /// product propagate (the control laws reject a non-finite demand).
    pub fn rate(&self, desired: f64, actual: f64) -> f64 {
        self.gain * (desired - actual)
    }
}

/// The stiffness law `K̇ = g_K(K_d, K) = k_K (K_d − K)` of Lemma 5.1.5, bandwidth `k_K` (1/s),
/// towards the target `K_d`. The report leaves `g_K` open.
///
/// # Examples
/// ```
/// let law = vsa_control::StiffnessLaw::new(200.0, 5.0).unwrap();
/// assert_eq!(law.rate(180.0), 100.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "StiffnessLawRepr")
)]
pub struct StiffnessLaw {
    target: f64,
    gain: f64,
}

/// The serialised fields of a [`StiffnessLaw`], checked by its constructor on deserialisation.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct StiffnessLawRepr {
    target: f64,
    gain: f64,
}

#[cfg(feature = "serde")]
impl TryFrom<StiffnessLawRepr> for StiffnessLaw {
    type Error = Error;
    fn try_from(r: StiffnessLawRepr) -> Result<Self> {
        Self::new(r.target, r.gain)
    }
}

impl StiffnessLaw {
    /// Target stiffness `K_d` (N/m or N·m/rad, > 0) and bandwidth `k_K` (1/s, > 0).
    ///
    /// # Errors
    /// [`Error::NonFinite`] / [`Error::NonPositive`].
    pub fn new(target: f64, gain: f64) -> Result<Self> {
        Ok(Self {
            target: ensure_positive("stiffness_target", target)?,
            gain: ensure_positive("stiffness_gain", gain)?,
        })
    }

    /// Target `K_d`.
    pub fn target(&self) -> f64 {
        self.target
    }

    /// Bandwidth `k_K` (1/s).
    pub fn gain(&self) -> f64 {
        self.gain
    }

    /// `g_K(K_d, K) = k_K (K_d − K)`. Plain arithmetic: non-finite input or overflow
    /// propagates ([`stiffness_part`] rejects a non-finite result).
    pub fn rate(&self, stiffness: f64) -> f64 {
        self.gain * (self.target - stiffness)
    }
}

/// The weight `α(s)` of the metric (5.12), a positive function of the stored spring energy:
///
/// ```text
/// α(s) = α₀ + H(s) / E_α        (α₀ > 0 dimensionless, E_α > 0 in J)
/// ```
///
/// The report only asks for "a positive definite function realizing a measure for the amount
/// of energy stored in the springs", growing with the energy. We add the floor `α₀` so that the
/// metric stays non-degenerate at `H = 0`; with `α₀ = 1` the law (5.13) reduces to the nominal
/// law (5.8) when the springs are empty (the Euclidean metric). `E_α` sets the energy at which
/// the complement `D` becomes twice as expensive as `ker A`; its effect is shown in
/// `docs/models/vsa-control.md`.
///
/// # Examples
/// ```
/// let w = vsa_control::EnergyWeight::new(1.0, 1e-3).unwrap();
/// approx::assert_relative_eq!(w.alpha(2e-3), 3.0, max_relative = 1e-15);
/// assert!(vsa_control::EnergyWeight::new(0.0, 1e-3).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "EnergyWeightRepr")
)]
pub struct EnergyWeight {
    floor: f64,
    energy_scale: f64,
}

/// The serialised fields of a [`EnergyWeight`], checked by its constructor on deserialisation.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct EnergyWeightRepr {
    floor: f64,
    energy_scale: f64,
}

#[cfg(feature = "serde")]
impl TryFrom<EnergyWeightRepr> for EnergyWeight {
    type Error = Error;
    fn try_from(r: EnergyWeightRepr) -> Result<Self> {
        Self::new(r.floor, r.energy_scale)
    }
}

impl EnergyWeight {
    /// `α₀` (dimensionless, > 0) and `E_α` (J, > 0).
    ///
    /// # Errors
    /// [`Error::NonFinite`] / [`Error::NonPositive`].
    pub fn new(floor: f64, energy_scale: f64) -> Result<Self> {
        Ok(Self {
            floor: ensure_positive("alpha_floor", floor)?,
            energy_scale: ensure_positive("alpha_energy_scale", energy_scale)?,
        })
    }

    /// `α₀`.
    pub fn floor(&self) -> f64 {
        self.floor
    }

    /// `E_α` (J).
    pub fn energy_scale(&self) -> f64 {
        self.energy_scale
    }

    /// `α = α₀ + max(H, 0)/E_α` for stored energy `H` (J). Always `≥ α₀ > 0`; a NaN energy
    /// counts as 0 (`f64::max` ignores NaN), an overflowing ratio gives `+∞` (then
    /// [`KernelSplit::inverse_metric`] blocks `D` entirely).
    pub fn alpha(&self, energy: f64) -> f64 {
        self.floor + energy.max(0.0) / self.energy_scale
    }
}

/// The Euclidean split `T_qQ = ker Λ_{q*} ⊕ D` of (5.11): orthonormal bases `a¹` (n × k) of
/// `ker A` and `a²` (n × (n − k)) of its orthogonal complement `D`.
///
/// # Examples
/// ```
/// use nalgebra::DMatrix;
/// let a = DMatrix::from_row_slice(1, 2, &[0.0, 2.0]);
/// let split = vsa_control::KernelSplit::new(&a).unwrap();
/// assert_eq!(split.kernel_dim(), 1);
/// approx::assert_relative_eq!(split.kernel()[(0, 0)].abs(), 1.0, epsilon = 1e-12);
/// assert!(vsa_control::KernelSplit::new(&DMatrix::from_row_slice(1, 1, &[1.0])).is_err());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct KernelSplit {
    kernel: DMatrix<f64>,
    complement: DMatrix<f64>,
}

impl KernelSplit {
    /// The split for `A = Λ_{q*}` (m × n), from the eigen-decomposition of `AᵀA`.
    ///
    /// # Errors
    /// [`Error::NoKernel`] unless `1 ≤ dim ker A < n` (Lemma 5.1.4; also for an empty `A`:
    /// no degree of freedom, or no spring); [`Error::NonFinite`] for a non-finite `A`;
    /// [`Error::NoConvergence`] if a (bounded) decomposition fails.
    pub fn new(a: &DMatrix<f64>) -> Result<Self> {
        let n = a.ncols();
        if let Some(&x) = a.iter().find(|x| !x.is_finite()) {
            return Err(Error::NonFinite {
                name: "A",
                value: x,
            });
        }
        if a.is_empty() {
            // no internal degree of freedom (n = 0), or no spring (A has no rows: ker A = ℝⁿ)
            return Err(Error::NoKernel {
                kernel_dim: n,
                dof: n,
            });
        }
        // Row space of A (= D) from the thin SVD; ker A is its orthogonal complement, taken
        // from the projector I − a²a²ᵀ whose eigenvalues are 0 or 1 (well separated). The
        // workspace's bounded decompositions (`phs_core::linalg`, `Scaling::WhenExtreme`):
        // entries beyond 2^±500 are decomposed as A / max|A| (singular values scaled back), and
        // entries 80 orders below the largest flushed to zero (far below the rank tolerance),
        // so that the rotations of the SVD stay finite; ordinary matrices are decomposed
        // unchanged.
        let no_convergence = |what: &'static str| {
            move |e: phs_core::Error| match e {
                phs_core::Error::NoConvergence { .. } => Error::NoConvergence {
                    what,
                    t: f64::NAN,
                    residual: f64::NAN,
                },
                other => Error::Phs(other),
            }
        };
        let svd = linalg::svd(a, false, true, Scaling::WhenExtreme)
            .map_err(no_convergence("SVD of A (ker A ⊕ D)"))?;
        let singular_values = svd.singular_values();
        let v_t = svd.value.v_t.as_ref().expect("v_t requested");
        let smax = singular_values.iter().fold(0.0_f64, |m, &x| m.max(x));
        let tol = KERNEL_RTOL * smax.max(1.0);
        let dcomp: Vec<DVector<f64>> = (0..singular_values.len())
            .filter(|&i| singular_values[i] > tol)
            .map(|i| v_t.row(i).transpose().into_owned())
            .collect();
        let mut projector = DMatrix::<f64>::identity(n, n);
        for d in &dcomp {
            projector -= d * d.transpose();
        }
        let eig = linalg::symmetric_eigen(&projector, Scaling::WhenExtreme)
            .map_err(no_convergence(
                "eigen-decomposition of the projector onto ker A",
            ))?
            .value;
        let ker: Vec<DVector<f64>> = (0..n)
            .filter(|&i| eig.eigenvalues[i] > 0.5)
            .map(|i| eig.eigenvectors.column(i).into_owned())
            .collect();
        if ker.is_empty() || dcomp.is_empty() {
            return Err(Error::NoKernel {
                kernel_dim: ker.len(),
                dof: n,
            });
        }
        Ok(Self {
            kernel: DMatrix::from_columns(&ker),
            complement: DMatrix::from_columns(&dcomp),
        })
    }

    /// `k = dim ker A`.
    pub fn kernel_dim(&self) -> usize {
        self.kernel.ncols()
    }

    /// Orthonormal basis `a¹` of `ker A` (n × k).
    pub fn kernel(&self) -> &DMatrix<f64> {
        &self.kernel
    }

    /// Orthonormal basis `a²` of `D = (ker A)^⊥` (n × (n − k)).
    pub fn complement(&self) -> &DMatrix<f64> {
        &self.complement
    }

    /// Component of `x` in `D`, `a² a²ᵀ x`.
    ///
    /// # Panics
    /// If `x` does not have `n` entries (a programmer error).
    pub fn complement_part(&self, x: &DVector<f64>) -> DVector<f64> {
        &self.complement * (self.complement.transpose() * x)
    }

    /// The inverse metric `g⁻¹ = a¹a¹ᵀ + α⁻¹ a²a²ᵀ` of (5.12) in canonical coordinates.
    ///
    /// `α` must be positive ([`EnergyWeight::alpha`] always is): `α = +∞` gives `a¹a¹ᵀ`, while
    /// `α ≤ 0` or NaN give an indefinite or NaN matrix, which [`weighted_pinv`] rejects.
    pub fn inverse_metric(&self, alpha: f64) -> DMatrix<f64> {
        &self.kernel * self.kernel.transpose()
            + (&self.complement * self.complement.transpose()) / alpha
    }
}

/// The g-weighted pseudo-inverse of the row `V` applied to the scalar `b`:
///
/// ```text
/// V^♯ b = g⁻¹ Vᵀ (V g⁻¹ Vᵀ)⁻¹ b   = argmin { q̇ᵀ g q̇ : V q̇ = b }
/// ```
/// with `g = I` it is the Moore–Penrose `V⁺ b = Vᵀ (V Vᵀ)⁻¹ b` of (5.8).
///
/// # Errors
/// [`Error::NonFinite`] for a non-finite `b`, `V` or `g⁻¹`; [`Error::OutsideDomain`] if
/// `V g⁻¹ Vᵀ` vanishes (or is negative: `g⁻¹` not positive definite, or NaN after an
/// overflow); [`Error::NonFiniteDerived`] if the result overflows;
/// [`Error::DimensionMismatch`] if `inverse_metric` is not `n × n` for `n = v.len()`.
///
/// # Examples
/// ```
/// use nalgebra::{DMatrix, DVector};
/// let v = DVector::from_vec(vec![1.0, 1.0]);
/// let x = vsa_control::weighted_pinv(&v, &DMatrix::identity(2, 2), 2.0).unwrap();
/// approx::assert_relative_eq!(x[0], 1.0, epsilon = 1e-15);
/// ```
pub fn weighted_pinv(
    v: &DVector<f64>,
    inverse_metric: &DMatrix<f64>,
    b: f64,
) -> Result<DVector<f64>> {
    let n = v.len();
    for (name, got) in [
        ("inverse_metric rows", inverse_metric.nrows()),
        ("inverse_metric columns", inverse_metric.ncols()),
    ] {
        if got != n {
            return Err(Error::DimensionMismatch {
                name,
                expected: n,
                got,
            });
        }
    }
    ensure_finite("b", b)?;
    for &x in v.iter().chain(inverse_metric.iter()) {
        ensure_finite("V or g⁻¹", x)?;
    }
    let gv = inverse_metric * v;
    let den = v.dot(&gv);
    let threshold = crate::field::DOMAIN_RTOL * v.norm_squared() * inverse_metric.amax();
    if den.is_nan() || den <= threshold {
        return Err(Error::OutsideDomain {
            norm_v: den.max(0.0).sqrt(),
            threshold,
        });
    }
    let x = gv * (b / den);
    ensure_finite_derived("V♯ b", x.as_slice())?;
    Ok(x)
}

/// What a control law asks of the actuator at one instant: the desired force rate
/// `Ḟ = g_F(F_d, F)` (N/s) and the measured output velocity `ṙ`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Demand {
    /// Desired force rate `Ḟ` (N/s or N·m/s).
    pub force_rate: f64,
    /// Output velocity `ṙ` (m/s or rad/s).
    pub output_velocity: f64,
}

impl Demand {
    /// The right-hand side `Ḟ − (L_{v_r}F) ṙ` of (5.8)/(5.13). Plain arithmetic (the fields are
    /// public): a non-finite result is rejected by [`weighted_pinv`].
    pub fn rhs(&self, point: &ControlPoint) -> f64 {
        self.force_rate - point.lvr_force() * self.output_velocity
    }
}

/// The three controllers of section 5.1.2.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Controller {
    /// Nominal control (5.8): `q̇_n = V⁺(Ḟ − (L_{v_r}F) ṙ)`.
    Nominal,
    /// Energy-efficient control (5.13): `q̇_e = V^♯(Ḟ − (L_{v_r}F) ṙ)` in the metric (5.12).
    EnergyEfficient(EnergyWeight),
    /// (5.13) plus stiffness regulation (5.14): `q̇ = q̇_e + q̇_kV`.
    StiffnessRegulated {
        /// The weight α of the metric.
        weight: EnergyWeight,
        /// The law `g_K`.
        law: StiffnessLaw,
    },
}

/// Remarks 5.1.6–5.1.7 made measurable, for the stiffness part `q̇_kV` of (5.14).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct StiffnessPart {
    /// `q̇_k`, the minimum-norm solution of `(∂K/∂q) q̇_k = g_K(K_d, K)`.
    pub qdot_k: Vec<f64>,
    /// `q̇_kV`, its orthogonal projection onto `ker V`.
    pub qdot_kv: Vec<f64>,
    /// Demanded stiffness rate `g_K(K_d, K)`.
    pub demanded_rate: f64,
    /// Stiffness rate delivered by `q̇_kV` alone, `(∂K/∂q) q̇_kV` (Remark 5.1.6: `≠ g_K` in general).
    pub delivered_rate: f64,
    /// `‖a²a²ᵀ q̇_kV‖ / ‖q̇_kV‖`, the fraction of `q̇_kV` outside `ker Λ_{q*}` (Remark 5.1.7);
    /// 0 when `q̇_kV = 0`.
    pub outside_kernel_fraction: f64,
    /// Control-port power of `q̇_kV` alone, `e_Sᵀ A q̇_kV` (W).
    pub power: f64,
}

/// The control input of one controller at one instant.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ControlRate {
    /// The total `q̇` to apply.
    pub qdot: Vec<f64>,
    /// The force part (`q̇_n` or `q̇_e`).
    pub force_part: Vec<f64>,
    /// `α` used (1 for the nominal law).
    pub alpha: f64,
    /// `‖a²a²ᵀ q̇‖` of the force part, its component in `D` (None for the nominal law on
    /// designs without kernel).
    pub complement_norm: Option<f64>,
    /// The stiffness part of (5.14), if any.
    pub stiffness: Option<StiffnessPart>,
}

/// Nominal control (5.8): `q̇_n = V⁺ (Ḟ − (L_{v_r}F) ṙ)`, `V⁺ = Vᵀ(VVᵀ)⁻¹`.
///
/// # Errors
/// [`Error::NonFinite`] for a non-finite demand `Ḟ − (L_{v_r}F) ṙ`; [`Error::OutsideDomain`]
/// (cannot happen for a [`ControlPoint`], which is in `M`); [`Error::NonFiniteDerived`] if
/// `q̇_n` overflows.
///
/// # Examples
/// ```
/// use vsa_control::{ControlPoint, Demand, nominal_rate};
/// use vsa_designs::{Configuration, VsaUt, VsaUtParams};
/// let d = VsaUt::new(VsaUtParams { spring_constant: 50.0, lever_length: 0.1 }).unwrap();
/// let p = ControlPoint::new(&d, &Configuration::new(&[0.05, 0.0], 0.01).unwrap()).unwrap();
/// let demand = Demand { force_rate: 3.0, output_velocity: 0.2 };
/// let qdot = nominal_rate(&p, &demand).unwrap();
/// approx::assert_relative_eq!(p.force_rate(&qdot, 0.2), 3.0, max_relative = 1e-12);
/// ```
pub fn nominal_rate(point: &ControlPoint, demand: &Demand) -> Result<DVector<f64>> {
    let n = point.v().len();
    weighted_pinv(point.v(), &DMatrix::identity(n, n), demand.rhs(point))
}

/// Energy-efficient control (5.13) with the metric (5.12) built from `ker A` at this point.
/// Returns `(q̇_e, α, split)`.
///
/// # Errors
/// [`Error::NoKernel`] for designs without `1 ≤ dim ker A < n`; as [`weighted_pinv`]
/// ([`Error::NonFinite`] demand, [`Error::OutsideDomain`], [`Error::NonFiniteDerived`]).
pub fn efficient_rate(
    point: &ControlPoint,
    demand: &Demand,
    weight: &EnergyWeight,
) -> Result<(DVector<f64>, f64, KernelSplit)> {
    let split = KernelSplit::new(&point.evaluation().a)?;
    let alpha = weight.alpha(point.spring_energy());
    let qdot = weighted_pinv(point.v(), &split.inverse_metric(alpha), demand.rhs(point))?;
    Ok((qdot, alpha, split))
}

/// Stiffness part of (5.14): the minimum-norm `q̇_k` of `(∂K/∂q) q̇_k = g_K(K_d, K)` projected
/// onto `ker V` (so `V q̇_kV = 0` and the output force is not affected to first order).
///
/// # Errors
/// [`Error::StiffnessUncontrollable`] if `∂K/∂q` vanishes; [`Error::NonFiniteDerived`] if a
/// component under- or overflows (`|∂K/∂q|²` or `|V|²` beyond the range of f64).
pub fn stiffness_part(
    point: &ControlPoint,
    law: &StiffnessLaw,
    split: &KernelSplit,
) -> Result<StiffnessPart> {
    let gk = point.stiffness_gradient();
    let norm = gk.norm();
    let scale = point.stiffness().abs().max(f64::MIN_POSITIVE);
    if norm <= crate::field::DOMAIN_RTOL * scale {
        return Err(Error::StiffnessUncontrollable { norm });
    }
    let demanded_rate = law.rate(point.stiffness());
    let qdot_k = gk * (demanded_rate / gk.norm_squared());
    let v = point.v();
    let qdot_kv = &qdot_k - v * (v.dot(&qdot_k) / v.norm_squared());
    let delivered_rate = gk.dot(&qdot_kv);
    let nkv = qdot_kv.norm();
    let outside_kernel_fraction = if nkv > 0.0 {
        split.complement_part(&qdot_kv).norm() / nkv
    } else {
        0.0
    };
    let power = point.control_power(&qdot_kv);
    // |∂K/∂q|² or |V|² that under- or overflow leave ∞/NaN here
    for v in [qdot_k.as_slice(), qdot_kv.as_slice()] {
        ensure_finite_derived("q̇_kV", v)?;
    }
    ensure_finite_derived(
        "q̇_kV",
        &[
            demanded_rate,
            delivered_rate,
            outside_kernel_fraction,
            power,
        ],
    )?;
    Ok(StiffnessPart {
        qdot_k: qdot_k.as_slice().to_vec(),
        qdot_kv: qdot_kv.as_slice().to_vec(),
        demanded_rate,
        delivered_rate,
        outside_kernel_fraction,
        power,
    })
}

impl Controller {
    /// The control input `q̇` at `point` for `demand`.
    ///
    /// # Errors
    /// As [`nominal_rate`], [`efficient_rate`], [`stiffness_part`]; [`Error::NonFiniteDerived`]
    /// if `q̇_e + q̇_kV` or the norm of its component in `D` overflows.
    ///
    /// # Examples
    /// ```
    /// use vsa_control::{ControlPoint, Controller, Demand, EnergyWeight};
    /// use vsa_designs::{Configuration, VsaUt, VsaUtParams};
    /// let d = VsaUt::new(VsaUtParams { spring_constant: 50.0, lever_length: 0.1 }).unwrap();
    /// let p = ControlPoint::new(&d, &Configuration::new(&[0.05, 0.0], 0.01).unwrap()).unwrap();
    /// let demand = Demand { force_rate: -1.0, output_velocity: 0.1 };
    /// let c = Controller::EnergyEfficient(EnergyWeight::new(1.0, 1e-3).unwrap());
    /// let u = c.rate(&p, &demand).unwrap();
    /// let qdot = nalgebra::DVector::from_vec(u.qdot);
    /// approx::assert_relative_eq!(p.force_rate(&qdot, 0.1), -1.0, max_relative = 1e-10);
    /// ```
    pub fn rate(&self, point: &ControlPoint, demand: &Demand) -> Result<ControlRate> {
        let rate = self.rate_parts(point, demand)?;
        // ‖a²a²ᵀ q̇‖ squares the entries: it overflows for |q̇| beyond ~1e154
        ensure_finite_derived("‖a²a²ᵀ q̇‖", &[rate.complement_norm.unwrap_or(0.0)])?;
        Ok(rate)
    }

    fn rate_parts(&self, point: &ControlPoint, demand: &Demand) -> Result<ControlRate> {
        match self {
            Self::Nominal => {
                let q = nominal_rate(point, demand)?;
                let complement_norm = KernelSplit::new(&point.evaluation().a)
                    .ok()
                    .map(|s| s.complement_part(&q).norm());
                Ok(ControlRate {
                    qdot: q.as_slice().to_vec(),
                    force_part: q.as_slice().to_vec(),
                    alpha: 1.0,
                    complement_norm,
                    stiffness: None,
                })
            }
            Self::EnergyEfficient(w) => {
                let (q, alpha, split) = efficient_rate(point, demand, w)?;
                Ok(ControlRate {
                    qdot: q.as_slice().to_vec(),
                    force_part: q.as_slice().to_vec(),
                    alpha,
                    complement_norm: Some(split.complement_part(&q).norm()),
                    stiffness: None,
                })
            }
            Self::StiffnessRegulated { weight, law } => {
                let (q, alpha, split) = efficient_rate(point, demand, weight)?;
                let part = stiffness_part(point, law, &split)?;
                let total = &q + DVector::from_column_slice(&part.qdot_kv);
                ensure_finite_derived("q̇", total.as_slice())?;
                Ok(ControlRate {
                    qdot: total.as_slice().to_vec(),
                    force_part: q.as_slice().to_vec(),
                    alpha,
                    complement_norm: Some(split.complement_part(&q).norm()),
                    stiffness: Some(part),
                })
            }
        }
    }
}
