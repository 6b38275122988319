//! The kinematic energy-efficiency analysis of section 3.4: `ker A(q, r)`, whether motions in it
//! change the apparent stiffness, and whether `B` depends on `q`.

use nalgebra::{DMatrix, DVector};

use crate::design::{Configuration, VsaDesign, check_finite_vec};
use crate::error::Result;
use crate::linalg;

/// Relative threshold for the numerical rank of `A` and for "does not change K" / "does not
/// depend on q": singular values and derivatives below `KERNEL_RTOL` times the matrix scale
/// count as zero (autodiff derivatives are exact to a few ulps; 1e-10 leaves a wide margin).
pub const KERNEL_RTOL: f64 = 1e-10;

/// Result of the energy-efficiency analysis of section 3.4 at one configuration.
///
/// ```text
/// Ḣ = 0  ⇔  q̇ ∈ ker A(q, r)                                   (3.23)
/// energy efficient (section 3.1):  ∃ v ∈ ker A with ∂K/∂q · v ≠ 0
/// K = Bᵀ M B + e_Sᵀ ∂B/∂r  can change at constant energy only through B(q)   (3.24)
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct EfficiencyReport {
    /// Design name.
    pub design: String,
    /// Numerical rank of `A` (m × n).
    pub rank_a: usize,
    /// Orthonormal basis of `ker A`, one vector (length n) per entry.
    pub kernel_basis: Vec<Vec<f64>>,
    /// `∂K/∂q · v` for every kernel vector `v` (N/m per unit of q, or N·m/rad …).
    pub stiffness_change_in_kernel: Vec<f64>,
    /// `max_ij |∂B_i/∂q_j|`: whether the transmission to the output depends on q.
    pub output_map_q_dependence: f64,
    /// Whether `B` depends on `q` at this configuration.
    pub b_depends_on_q: bool,
    /// Whether some `q̇ ∈ ker A` changes `K`: the design is energy efficient in the sense of
    /// section 3.1 here.
    pub energy_efficient: bool,
    /// One sentence saying why.
    pub reason: String,
}

/// Analyse `design` at configuration `c` (section 3.4).
///
/// # Errors
/// The design's configuration errors (those of [`VsaDesign::evaluate`]);
/// [`crate::Error::NoConvergence`] if the (bounded) SVD of `A` fails;
/// [`crate::Error::NonFiniteDerived`] if `∂K/∂q · v` overflows.
///
/// # Examples
/// ```
/// use vsa_designs::{efficiency_report, Configuration, QuadraticSpringParams, VsaUt, VsaUtParams, Vsj};
/// let ut = VsaUt::new(VsaUtParams::report_d5_1()).unwrap();
/// let rep = efficiency_report(&ut, &Configuration::new(&[0.5, 0.0], 0.1).unwrap()).unwrap();
/// assert!(rep.energy_efficient && rep.b_depends_on_q);
/// let vsj = Vsj::new(QuadraticSpringParams::report_d5_1()).unwrap();
/// let rep = efficiency_report(&vsj, &vsj.configuration_at(0.4, 0.6, 0.0).unwrap()).unwrap();
/// assert!(!rep.energy_efficient && rep.kernel_basis.is_empty());
/// ```
pub fn efficiency_report<D: VsaDesign>(design: &D, c: &Configuration) -> Result<EfficiencyReport> {
    let e = design.evaluate(c)?;
    let n = e.a.ncols();
    let m = e.a.nrows();
    // Null space of A from the SVD of A padded to n × n.
    // (no internal degree of freedom: rank 0, empty kernel; no spring: A = 0, ker A = ℝⁿ)
    let mut padded = DMatrix::zeros(n.max(m), n);
    padded.view_mut((0, 0), (m, n)).copy_from(&e.a);
    let (singular_values, v_t) = if n == 0 {
        (DVector::zeros(0), DMatrix::zeros(0, 0))
    } else {
        // A = scale · As (scale = 1 for ordinary entries)
        let (svd, scale) = linalg::svd(&padded, false, true)?;
        let v_t = svd.v_t.unwrap_or_else(|| DMatrix::zeros(0, n));
        (svd.singular_values * scale, v_t)
    };
    let smax = singular_values.max().max(f64::MIN_POSITIVE);
    let tol = KERNEL_RTOL * smax.max(1.0);
    let mut kernel_basis = Vec::new();
    let mut rank_a = 0;
    for (i, &sv) in singular_values.iter().enumerate() {
        if sv > tol {
            rank_a += 1;
        } else {
            let mut v: Vec<f64> = v_t.row(i).iter().copied().collect();
            // deterministic sign: largest-magnitude component positive
            let imax = (0..n)
                .max_by(|&a, &b| v[a].abs().total_cmp(&v[b].abs()))
                .unwrap_or(0);
            if v[imax] < 0.0 {
                v.iter_mut().for_each(|x| *x = -*x);
            }
            kernel_basis.push(v);
        }
    }
    let dk = &e.stiffness_gradient_q;
    let k_scale = dk.amax().max(e.stiffness.abs()).max(f64::MIN_POSITIVE);
    let stiffness_change_in_kernel: Vec<f64> = kernel_basis
        .iter()
        .map(|v| dk.dot(&DVector::from_column_slice(v)))
        .collect();
    check_finite_vec("∂K/∂q · ker A", &stiffness_change_in_kernel)?;
    let energy_efficient = stiffness_change_in_kernel
        .iter()
        .any(|d| d.abs() > KERNEL_RTOL * k_scale);
    let output_map_q_dependence = e.output_map_gradient_q.amax();
    let b_depends_on_q = output_map_q_dependence > KERNEL_RTOL * e.b.amax().max(1.0);
    let reason = match (kernel_basis.is_empty(), energy_efficient) {
        (true, _) => format!(
            "A has full column rank {rank_a}: every motion of q changes the spring state, so \
             every stiffness change costs elastic energy"
        ),
        (false, true) => format!(
            "dim ker A = {}: moving q along ker A keeps the spring state (Ḣ = 0) and changes K{}",
            kernel_basis.len(),
            if b_depends_on_q {
                ", through the q-dependence of B (3.24)"
            } else {
                ""
            }
        ),
        (false, false) => format!(
            "dim ker A = {}, but motions in ker A leave K unchanged",
            kernel_basis.len()
        ),
    };
    Ok(EfficiencyReport {
        design: design.name().to_string(),
        rank_a,
        kernel_basis,
        stiffness_change_in_kernel,
        output_map_q_dependence,
        b_depends_on_q,
        energy_efficient,
        reason,
    })
}
