//! The power-flow analysis of chapter 4: the M-orthonormal frame `S_b` on `T_s S` (4.7), the
//! split of the control-induced spring rate (4.9), the power flows (4.11)–(4.12), the
//! performance measure μ (4.13), and the inverse problem `(ṙ, K̇) ↦ q̇` behind Figures 4.7
//! and 4.10.

use nalgebra::{DMatrix, DVector};

use crate::design::{Configuration, VsaDesign, check_finite_vec};
use crate::error::{Error, Result, ensure_finite, ensure_len};
use crate::linalg;

/// Relative threshold below which the stiffness metric `M` counts as singular: its smallest
/// eigenvalue must exceed `METRIC_RTOL · max(1, λ_max)` (round-off of an `m × m` symmetric
/// eigen-decomposition is ~1e-15 · λ_max; 1e-12 leaves three orders of margin).
pub const METRIC_RTOL: f64 = 1e-12;

/// Relative threshold below which the control power `P_C` counts as zero, compared with
/// `‖e_S‖ ‖A‖_F ‖q̇‖` (a few hundred ulps of the products that make up `P_C`).
pub const POWER_RTOL: f64 = 1e-12;

/// Relative threshold on the singular values of `∂(r_eq, K)/∂q` below which the inverse
/// problem is singular (σ_min ≤ INVERSE_RTOL · σ_max): beyond that the solution amplifies
/// round-off by more than 1e10.
pub const INVERSE_RTOL: f64 = 1e-10;

/// The M-orthonormal frame `S_b = [b∥ b⊥]` of `T_s S` (report eq. 4.7, section 4.3.1).
///
/// ```text
/// ⟨u, v⟩_M = uᵀ M v,   M = ∂²H/∂s²
/// b∥ = B / ‖B‖_M                 (im B = span{b∥}, ‖b∥‖_M = 1)
/// ⟨b∥, b⊥_i⟩_M = 0,  ⟨b⊥_i, b⊥_j⟩_M = δ_ij      (m − 1 vectors)
/// S_bᵀ M S_b = I   ⇒   S_b⁻¹ = S_bᵀ M
/// ```
///
/// For `m > 2` the basis `b⊥` is not unique; the power flows `P∥`, `P⊥` do not depend on its
/// choice (they are the M-orthogonal projections onto `im B` and its complement). We build it by
/// modified Gram–Schmidt in the M inner product from the unit vectors `e_1, …, e_m`, which for
/// the two-spring designs gives the report's `b⊥` with positive entries.
#[derive(Debug, Clone, PartialEq)]
pub struct MFrame {
    /// `S_b` (m × m); column 0 is `b∥`, columns 1.. are `b⊥`.
    pub s_b: DMatrix<f64>,
    /// `S_b⁻¹ = S_bᵀ M` (m × m).
    pub s_b_inv: DMatrix<f64>,
}

impl MFrame {
    /// `b∥` (m).
    ///
    /// # Panics
    /// If `s_b` has no column (impossible for a frame from [`m_frame`]; the fields are public).
    pub fn b_parallel(&self) -> DVector<f64> {
        self.s_b.column(0).into_owned()
    }

    /// `b⊥` (m × (m − 1)); empty for a single spring.
    ///
    /// # Panics
    /// If `s_b` has no column (as [`Self::b_parallel`]).
    pub fn b_perp(&self) -> DMatrix<f64> {
        let m = self.s_b.nrows();
        self.s_b.columns(1, m - 1).into_owned()
    }
}

fn m_dot(metric: &DMatrix<f64>, u: &DVector<f64>, v: &DVector<f64>) -> f64 {
    u.dot(&(metric * v))
}

/// The M-orthonormal frame for stiffness metric `metric` and output map `b` (see [`MFrame`]).
///
/// # Errors
/// [`Error::SingularMetric`] if `M` is not positive definite (to [`METRIC_RTOL`]),
/// [`Error::OutputDecoupled`] if `B = 0`, [`Error::NonFinite`] for non-finite input,
/// [`Error::DimensionMismatch`] unless `metric` is m × m for `b` of length m.
///
/// # Examples
/// The two quadratic springs of section 4.5.2, `M = diag(2ks1, 2ks2)`, `B = [−R, R]`:
/// ```
/// use nalgebra::{DMatrix, DVector};
/// let (k, s1, s2) = (1.0, 0.3, 0.7);
/// let metric = DMatrix::from_diagonal(&DVector::from_vec(vec![2.0 * k * s1, 2.0 * k * s2]));
/// let f = vsa_designs::m_frame(&metric, &DVector::from_vec(vec![-1.0, 1.0])).unwrap();
/// let c = (2.0 * k * (s1 + s2)).sqrt();
/// approx::assert_relative_eq!(f.s_b[(0, 0)], -1.0 / c, epsilon = 1e-14);
/// approx::assert_relative_eq!(f.s_b[(0, 1)], (s2 / s1).sqrt() / c, epsilon = 1e-14);
/// approx::assert_relative_eq!(f.s_b[(1, 1)], (s1 / s2).sqrt() / c, epsilon = 1e-14);
/// ```
pub fn m_frame(metric: &DMatrix<f64>, b: &DVector<f64>) -> Result<MFrame> {
    let m = b.len();
    ensure_len("metric rows", m, metric.nrows())?;
    ensure_len("metric columns", m, metric.ncols())?;
    for &v in metric.iter().chain(b.iter()) {
        ensure_finite("M or B", v)?;
    }
    if m == 0 {
        // no springs: im B is not a line
        return Err(Error::OutputDecoupled { norm: 0.0 });
    }
    // halve before adding: entries near f64::MAX must not overflow
    let sym = metric * 0.5 + metric.transpose() * 0.5;
    let eig = linalg::symmetric_eigenvalues(&sym)?;
    let (lo, hi) = (eig.min(), eig.max());
    if lo <= METRIC_RTOL * hi.max(1.0) {
        return Err(Error::SingularMetric { min_eigenvalue: lo });
    }
    let b_norm = m_dot(&sym, b, b).sqrt();
    if b.amax() == 0.0 || b_norm == 0.0 {
        return Err(Error::OutputDecoupled { norm: b_norm });
    }
    let mut cols: Vec<DVector<f64>> = vec![b / b_norm];
    for i in 0..m {
        if cols.len() == m {
            break;
        }
        let mut v = DVector::from_fn(m, |j, _| if i == j { 1.0 } else { 0.0 });
        let n0 = m_dot(&sym, &v, &v).sqrt();
        // two passes of modified Gram–Schmidt ("twice is enough")
        for _ in 0..2 {
            for c in &cols {
                let p = m_dot(&sym, &v, c);
                v -= c * p;
            }
        }
        let n = m_dot(&sym, &v, &v).sqrt();
        if n > 1e-8 * n0 {
            cols.push(v / n);
        }
    }
    let s_b = DMatrix::from_columns(&cols);
    let s_b_inv = s_b.transpose() * &sym;
    // M-norms that overflow (entries of M or B near f64::MAX) or underflow leave ∞/NaN here
    if cols.len() != m {
        return Err(Error::SingularMetric { min_eigenvalue: lo });
    }
    check_finite_vec("S_b", s_b.as_slice())?;
    check_finite_vec("S_b⁻¹", s_b_inv.as_slice())?;
    Ok(MFrame { s_b, s_b_inv })
}

/// The power flows of section 4.3.2 at one configuration and control rate `q̇`.
///
/// ```text
/// ṡ_q = A q̇,  ṡ_q^b = S_b⁻¹ ṡ_q = (ṡ_q∥, ṡ_q⊥)                        (4.9)
/// dH^b = dH S_b = (dH∥, dH⊥)                                           (4.10)
/// P_C  = ⟨e_C|f_C⟩ = −⟨dH|ṡ_q⟩                                         (§4.3.2)
/// P_C∥ = −⟨dH∥|ṡ_q∥⟩,  P_C⊥ = −⟨dH⊥|ṡ_q⊥⟩                               (4.11), (4.12)
/// P_C∥ + P_C⊥ = P_C,   μ = P_C⊥ / P_C                                   (4.13)
/// ```
///
/// Sign: `P_C` is the report's `⟨e_C|f_C⟩` with `e_C = −Aᵀ e_S`, i.e. it is *negative* when the
/// motors put energy into the springs; `−P_C` is the power the motors supply. μ is a ratio and
/// does not depend on this convention. Units: W (with q̇ in the units of q per s).
#[derive(Debug, Clone, PartialEq)]
pub struct PowerFlows {
    /// The M-orthonormal frame.
    pub frame: MFrame,
    /// `ṡ_q = A q̇` in natural coordinates (m).
    pub s_dot_q: DVector<f64>,
    /// `ṡ_q^b = S_b⁻¹ ṡ_q` (m): component 0 is `ṡ_q∥`, the rest `ṡ_q⊥`.
    pub s_dot_q_b: DVector<f64>,
    /// `dH^b = S_bᵀ e_S` (m): component 0 is `dH∥`, the rest `dH⊥`.
    pub dh_b: DVector<f64>,
    /// `P_C = −⟨dH|ṡ_q⟩` (W).
    pub p_c: f64,
    /// `P_C∥ = −dH∥ ṡ_q∥` (W).
    pub p_parallel: f64,
    /// `P_C⊥ = −Σ dH⊥_i ṡ_q⊥_i` (W), zero for a single spring.
    pub p_perp: f64,
    /// The scale `‖e_S‖ ‖A‖_F ‖q̇‖` (W) against which `P_C = 0` is judged.
    pub scale: f64,
}

impl PowerFlows {
    /// The performance measure `μ = P_C⊥ / P_C` (4.13): the fraction of the control power that
    /// cannot reach the output. `0` for single-spring designs.
    ///
    /// # Errors
    /// [`Error::NoControlPower`] when `|P_C| ≤ POWER_RTOL · ‖e_S‖ ‖A‖_F ‖q̇‖` (μ = 0/0).
    pub fn mu(&self) -> Result<f64> {
        if self.p_c.abs() <= POWER_RTOL * self.scale || self.scale == 0.0 {
            return Err(Error::NoControlPower {
                p_c: self.p_c,
                scale: self.scale,
            });
        }
        let mu = self.p_perp / self.p_c;
        if !mu.is_finite() {
            return Err(Error::NoControlPower {
                p_c: self.p_c,
                scale: self.scale,
            });
        }
        Ok(mu)
    }

    /// `P_C∥ + P_C⊥ − P_C` (W): zero up to round-off (power continuity of the change of
    /// coordinates, section 4.3.2).
    pub fn split_residual(&self) -> f64 {
        self.p_parallel + self.p_perp - self.p_c
    }
}

/// Power flows (4.11)–(4.13) of `design` at configuration `c` for control rate `q_dot`.
///
/// # Errors
/// The design's configuration errors, [`Error::SingularMetric`], [`Error::OutputDecoupled`],
/// [`Error::NonFinite`] for a non-finite `q_dot`, [`Error::DimensionMismatch`] if `q_dot`
/// does not have `n` entries or `c` does not fit the design.
///
/// # Examples
/// The antagonistic design at equal spring loads: all control power is trapped, μ = 1.
/// ```
/// use nalgebra::DVector;
/// use vsa_designs::{power_flows, Antagonistic, QuadraticSpringParams};
/// let d = Antagonistic::new(QuadraticSpringParams::report_d5_1()).unwrap();
/// let c = d.configuration_at(0.5, 0.5, 0.0).unwrap();
/// let pf = power_flows(&d, &c, &DVector::from_vec(vec![0.3, 0.1])).unwrap();
/// approx::assert_relative_eq!(pf.mu().unwrap(), 1.0, epsilon = 1e-12);
/// assert!(pf.split_residual().abs() < 1e-14);
/// ```
pub fn power_flows<D: VsaDesign>(
    design: &D,
    c: &Configuration,
    q_dot: &DVector<f64>,
) -> Result<PowerFlows> {
    ensure_len("q_dot", design.dims().dof, q_dot.len())?;
    for &v in q_dot.iter() {
        ensure_finite("q_dot", v)?;
    }
    let s = design.spring_state(c)?;
    let (a, b) = design.jacobians(c)?;
    let (e_s, metric) = design.effort_and_metric(&s)?;
    let frame = m_frame(&metric, &b)?;
    let s_dot_q = &a * q_dot;
    let s_dot_q_b = &frame.s_b_inv * &s_dot_q;
    let dh_b = frame.s_b.transpose() * &e_s;
    let p_c = -e_s.dot(&s_dot_q);
    let p_parallel = -dh_b[0] * s_dot_q_b[0];
    // `+ 0.0` turns the −0.0 of an empty sum (m = 1) into 0.0
    let p_perp = -(1..dh_b.len()).map(|i| dh_b[i] * s_dot_q_b[i]).sum::<f64>() + 0.0;
    let scale = e_s.norm() * a.norm() * q_dot.norm();
    for v in [s_dot_q.as_slice(), s_dot_q_b.as_slice(), dh_b.as_slice()] {
        check_finite_vec("power flows", v)?;
    }
    check_finite_vec("power flows", &[p_c, p_parallel, p_perp, scale])?;
    Ok(PowerFlows {
        frame,
        s_dot_q,
        s_dot_q_b,
        dh_b,
        p_c,
        p_parallel,
        p_perp,
        scale,
    })
}

/// The (virtual) equilibrium position `r_eq = r + F/K`: where the output would rest if the
/// force–deflection characteristic were linear about `r` (one Newton step towards `F = 0`).
/// Exact for designs III and IV (`r_eq = (q1 − q2)/(2R)` and `q1 − π/2`); a linearisation for
/// the others. This is the position whose rate `ṙ` Figures 4.7/4.10 prescribe (a modelling
/// choice, see `docs/models/vsa-designs.md`).
///
/// # Errors
/// The design's configuration errors; [`Error::ZeroStiffness`] if `K = 0`.
pub fn equilibrium_position<D: VsaDesign>(design: &D, c: &Configuration) -> Result<f64> {
    let e = design.evaluate(c)?;
    if e.stiffness.abs() <= f64::EPSILON * (1.0 + e.force.abs()) {
        return Err(Error::ZeroStiffness {
            stiffness: e.stiffness,
        });
    }
    let r_eq = c.r() + e.force / e.stiffness;
    check_finite_vec("r_eq", &[r_eq])?;
    Ok(r_eq)
}

/// The Jacobian `∂(r_eq, K)/∂q` (2 × n) of the equilibrium position and the apparent stiffness
/// with respect to the internal degrees of freedom, at fixed `r`:
///
/// ```text
/// ∂r_eq/∂q = (∂F/∂q) / K − F (∂K/∂q) / K²,    ∂K/∂q  (exact, by autodiff)
/// ```
///
/// # Errors
/// As [`equilibrium_position`].
pub fn rate_jacobian<D: VsaDesign>(design: &D, c: &Configuration) -> Result<DMatrix<f64>> {
    let e = design.evaluate(c)?;
    let k = e.stiffness;
    if k.abs() <= f64::EPSILON * (1.0 + e.force.abs()) {
        return Err(Error::ZeroStiffness { stiffness: k });
    }
    let n = c.q().len();
    let j = DMatrix::from_fn(2, n, |i, j| {
        if i == 0 {
            e.force_gradient_q[j] / k - e.force * e.stiffness_gradient_q[j] / (k * k)
        } else {
            e.stiffness_gradient_q[j]
        }
    });
    check_finite_vec("∂(r_eq, K)/∂q", j.as_slice())?;
    Ok(j)
}

/// The control rate `q̇` that achieves a desired equilibrium-position rate `ṙ` and stiffness
/// rate `K̇` at configuration `c` (the inverse problem of Figures 4.7 and 4.10): the
/// minimum-norm solution of `∂(r_eq, K)/∂q · q̇ = (ṙ, K̇)`.
///
/// For the antagonistic design both motors act on both targets (`q̇1 ± q̇2`); for the VSJ the
/// Jacobian is diagonal, so `q̇1 = ṙ` and `q̇2 = K̇/(4kR²)` as section 4.5.3 states.
///
/// # Errors
/// As [`rate_jacobian`]; [`Error::InverseSingular`] when `∂(r_eq, K)/∂q` has rank < 2 (to
/// [`INVERSE_RTOL`]); [`Error::NonFinite`] for non-finite targets.
///
/// # Examples
/// ```
/// use vsa_designs::{velocity_for, QuadraticSpringParams, Vsj};
/// let d = Vsj::new(QuadraticSpringParams::report_d5_1()).unwrap();
/// let c = d.configuration_at(0.4, 0.8, 0.0).unwrap();
/// let qd = velocity_for(&d, &c, 0.5, 0.6).unwrap();
/// approx::assert_relative_eq!(qd[0], 0.5, epsilon = 1e-12);
/// approx::assert_relative_eq!(qd[1], 0.6 / 4.0, epsilon = 1e-12);
/// ```
pub fn velocity_for<D: VsaDesign>(
    design: &D,
    c: &Configuration,
    r_dot: f64,
    k_dot: f64,
) -> Result<DVector<f64>> {
    ensure_finite("r_dot", r_dot)?;
    ensure_finite("k_dot", k_dot)?;
    let j = rate_jacobian(design, c)?;
    if j.ncols() < 2 {
        // fewer than two internal degrees of freedom cannot set two targets
        return Err(Error::InverseSingular {
            min_singular_value: 0.0,
        });
    }
    // J = scale · Js (scale = 1 for ordinary entries): J q̇ = t  ⇔  Js q̇ = t / scale
    let (svd, scale) = linalg::svd(&j, true, true)?;
    let sv = &svd.singular_values;
    let (smax, smin) = (sv.max(), sv.min());
    if smin <= INVERSE_RTOL * smax {
        return Err(Error::InverseSingular {
            min_singular_value: smin * scale,
        });
    }
    let target = DVector::from_vec(vec![r_dot, k_dot]) / scale;
    let x = svd
        .solve(&target, INVERSE_RTOL * smax)
        .map_err(|_| Error::InverseSingular {
            min_singular_value: smin * scale,
        })?;
    check_finite_vec("q̇", x.as_slice())?;
    Ok(x)
}
