//! A VSA connected to a load mass as the input–output port-Hamiltonian system (3.21).

use nalgebra::{DMatrix, DVector};
use phs_core::{Dissipation, PortHamiltonian, SkewSymmetric};

use crate::design::{Dims, VsaDesign, raw_effort, raw_jacobians};
use crate::error::{Result, ensure_positive};

/// Parameters of the load of section 3.3.3.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LoadParams {
    /// Load inertia (kg for a linear output, kg·m² for a rotary one); `H_p = p²/(2 m)`.
    pub mass: f64,
}

/// A VSA with a load (report section 3.3.3, Figure 3.6, eq. 3.21).
///
/// State `x = (s, p, q, r)` (m + 1 + n + 1 entries), input `u = q̇` (n), and
///
/// ```text
/// H(x) = H_e(s) + p²/(2m)
///     [ṡ]   [  0    B   0   0 ] [∂H/∂s]   [A]
///     [ṗ] = [ −Bᵀ   0   0  −1 ] [∂H/∂p] + [0] u          (3.21)
///     [q̇]   [  0    0   0   0 ] [∂H/∂q]   [I]
///     [ṙ]   [  0    1   0   0 ] [∂H/∂r]   [0]
/// y = gᵀ ∂H/∂x = Aᵀ e_S = −e_C,      dH/dt = yᵀu = −⟨e_C|f_C⟩     (3.22)
/// ```
///
/// Simulate it with an energy ledger by `phs_core::simulate_ledger` (input `u(t) = q̇(t)`).
/// `J` and `g` depend on `(q, r)` through `A(q, r)`, `B(q, r)`; `∂H/∂q = ∂H/∂r = 0` because `s`
/// is a state of its own. The dynamics keep the invariant `s − λ(q, r)` constant (since
/// `ṡ = A q̇ + B ṙ`); start on `s = λ(q, r)`. The trait methods cannot fail, so the state is not
/// validated here: check the design's domain along a trajectory (e.g. with `spring_state`).
/// Documented outcome: for a finite state whose products do not overflow they return finite
/// values; otherwise NaN/±∞ propagate (phs-core's solvers then stop with `NonFiniteState`). A
/// state vector of the wrong length panics (a programmer error).
///
/// # Examples
/// ```
/// use nalgebra::DVector;
/// use phs_core::PortHamiltonian;
/// use vsa_designs::{Antagonistic, LoadParams, QuadraticSpringParams, VsaWithLoad};
/// let d = Antagonistic::new(QuadraticSpringParams::report_d5_1()).unwrap();
/// let sys = VsaWithLoad::new(d, LoadParams { mass: 2.0 }).unwrap();
/// // s = (0.4, 0.6) = λ(q, r) with q = (0.5, 0.5), r = 0.1; p = 0.3
/// let x = DVector::from_vec(vec![0.4, 0.6, 0.3, 0.5, 0.5, 0.1]);
/// let pb = sys.power_balance(&x, &DVector::from_vec(vec![0.2, -0.1]));
/// assert!(pb.residual().abs() < 1e-14);
/// ```
#[derive(Debug, Clone)]
pub struct VsaWithLoad<D> {
    design: D,
    load: LoadParams,
}

impl<D: VsaDesign> VsaWithLoad<D> {
    /// Couple `design` to a load.
    ///
    /// # Errors
    /// [`crate::Error::NonPositive`] / [`crate::Error::NonFinite`] for the mass.
    pub fn new(design: D, load: LoadParams) -> Result<Self> {
        ensure_positive("mass", load.mass)?;
        Ok(Self { design, load })
    }

    /// The design.
    pub fn design(&self) -> &D {
        &self.design
    }

    /// The load.
    pub fn load(&self) -> &LoadParams {
        &self.load
    }

    fn split<'a>(&self, x: &'a [f64]) -> (&'a [f64], f64, &'a [f64], f64) {
        let Dims { dof: n, springs: m } = self.design.dims();
        (&x[..m], x[m], &x[m + 1..m + 1 + n], x[m + 1 + n])
    }
}

impl<D: VsaDesign> PortHamiltonian for VsaWithLoad<D> {
    fn state_dim(&self) -> usize {
        let d = self.design.dims();
        d.springs + d.dof + 2
    }
    fn input_dim(&self) -> usize {
        self.design.dims().dof
    }
    fn hamiltonian(&self, x: &DVector<f64>) -> f64 {
        let (s, p, _, _) = self.split(x.as_slice());
        self.design.energy(s) + 0.5 * p * p / self.load.mass
    }
    fn gradient(&self, x: &DVector<f64>) -> DVector<f64> {
        let (s, p, _, _) = self.split(x.as_slice());
        let m = s.len();
        let mut g = DVector::zeros(self.state_dim());
        g.rows_mut(0, m).copy_from(&raw_effort(&self.design, s));
        g[m] = p / self.load.mass;
        g
    }
    fn structure(&self, x: &DVector<f64>) -> SkewSymmetric {
        let (s, _, q, r) = self.split(x.as_slice());
        let (m, n) = (s.len(), q.len());
        let (_, b) = raw_jacobians(&self.design, q, r);
        let dim = self.state_dim();
        let mut j = DMatrix::zeros(dim, dim);
        for i in 0..m {
            j[(i, m)] = b[i];
            j[(m, i)] = -b[i];
        }
        j[(m, m + n + 1)] = -1.0;
        j[(m + n + 1, m)] = 1.0;
        SkewSymmetric::new_unchecked(j)
    }
    fn dissipation(&self, _x: &DVector<f64>) -> Dissipation {
        Dissipation::zeros(self.state_dim())
    }
    fn input_map(&self, x: &DVector<f64>) -> DMatrix<f64> {
        let (s, _, q, r) = self.split(x.as_slice());
        let (m, n) = (s.len(), q.len());
        let (a, _) = raw_jacobians(&self.design, q, r);
        let mut g = DMatrix::zeros(self.state_dim(), n);
        g.view_mut((0, 0), (m, n)).copy_from(&a);
        for k in 0..n {
            g[(m + 1 + k, k)] = 1.0;
        }
        g
    }
}
