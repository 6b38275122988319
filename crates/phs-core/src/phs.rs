//! Port-Hamiltonian systems in input–state–output form (report eqs. 3.7–3.9):
//!
//! ```text
//! ẋ = (J(x) − R(x)) ∇H(x) + g(x) u
//! y = g(x)ᵀ ∇H(x)
//! dH/dt = −∇Hᵀ R ∇H + yᵀ u          (power balance, 3.6)
//! ```
//!
//! with `J = −Jᵀ` ([`SkewSymmetric`]) and `R = Rᵀ ⪰ 0` ([`Dissipation`]).
//! The sign convention is the report's: `yᵀu > 0` is power supplied *to* the system.

use nalgebra::{DMatrix, DVector};
use num_dual::DualDVec64;

use crate::matrix::{Dissipation, SkewSymmetric};
use crate::{Error, Result};

/// A port-Hamiltonian system in input–state–output form (3.9).
///
/// Implementors provide `H`, `∇H`, `J(x)`, `R(x)` and `g(x)`; the dynamics,
/// output and term-by-term power balance follow.
///
/// State ordering and units are the implementor's to document.
pub trait PortHamiltonian {
    /// Dimension of the state `x`.
    fn state_dim(&self) -> usize;
    /// Dimension of the input `u` (and of the conjugate output `y`).
    fn input_dim(&self) -> usize;
    /// The Hamiltonian (stored energy) `H(x)` in J.
    fn hamiltonian(&self, x: &DVector<f64>) -> f64;
    /// The gradient `∂H/∂x (x)` (the co-energy variables / efforts of the storage port).
    fn gradient(&self, x: &DVector<f64>) -> DVector<f64>;
    /// The interconnection structure `J(x) = −J(x)ᵀ`.
    fn structure(&self, x: &DVector<f64>) -> SkewSymmetric;
    /// The dissipation `R(x) = R(x)ᵀ ⪰ 0`.
    fn dissipation(&self, x: &DVector<f64>) -> Dissipation;
    /// The input map `g(x)` (`state_dim × input_dim`).
    fn input_map(&self, x: &DVector<f64>) -> DMatrix<f64>;

    /// The vector field `ẋ = (J − R)∇H + g u`.
    #[track_caller]
    fn dynamics(&self, x: &DVector<f64>, u: &DVector<f64>) -> DVector<f64> {
        assert_eq!(u.len(), self.input_dim(), "input dimension");
        let grad = self.gradient(x);
        let j = self.structure(x);
        let r = self.dissipation(x);
        (j.as_matrix() - r.as_matrix()) * &grad + self.input_map(x) * u
    }

    /// The output `y = gᵀ ∇H`, power conjugate to `u`.
    fn output(&self, x: &DVector<f64>) -> DVector<f64> {
        self.input_map(x).transpose() * self.gradient(x)
    }

    /// The power balance at `(x, u)`, term by term.
    #[track_caller]
    fn power_balance(&self, x: &DVector<f64>, u: &DVector<f64>) -> PowerBalance {
        let grad = self.gradient(x);
        let xdot = self.dynamics(x, u);
        let r = self.dissipation(x);
        let y = self.output(x);
        let dh_dt = grad.dot(&xdot);
        let supplied = y.dot(u);
        let dissipated = grad.dot(&(r.as_matrix() * &grad));
        // The J-term is zero by skew-symmetry; report it so a user sees it.
        let internal = grad.dot(&(self.structure(x).as_matrix() * &grad));
        PowerBalance {
            dh_dt,
            supplied,
            dissipated,
            internal,
        }
    }
}

/// Power balance of a port-Hamiltonian system at one instant (W).
///
/// `dh_dt = supplied − dissipated + internal`, where `internal = ∇Hᵀ J ∇H`
/// vanishes for a skew-symmetric `J` (it is reported to make that visible).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PowerBalance {
    /// `dH/dt = ∇Hᵀ ẋ` (W).
    pub dh_dt: f64,
    /// Power supplied through the port, `yᵀ u` (W).
    pub supplied: f64,
    /// Power dissipated, `∇Hᵀ R ∇H ≥ 0` (W).
    pub dissipated: f64,
    /// `∇Hᵀ J ∇H`, zero up to round-off (W).
    pub internal: f64,
}

impl PowerBalance {
    /// `dH/dt − (yᵀu − ∇ᵀR∇)`: zero up to round-off for a port-Hamiltonian system.
    pub fn residual(&self) -> f64 {
        self.dh_dt - (self.supplied - self.dissipated)
    }
}

/// Value and gradient of a scalar function by forward-mode automatic
/// differentiation (num-dual), exact to round-off.
///
/// Write `H` once over `DualDVec64` numbers and use this to implement
/// [`PortHamiltonian::gradient`].
///
/// # Examples
/// ```
/// use nalgebra::DVector;
/// use num_dual::DualNum;
/// let x = DVector::from_vec(vec![0.3, -1.2]);
/// // H = ½ x₀² + cos x₁ (a pendulum-like energy)
/// let (h, g) = phs_core::gradient_autodiff(|x| x[0].clone() * x[0].clone() * 0.5 + x[1].cos(), &x);
/// approx::assert_relative_eq!(h, 0.045 + (-1.2f64).cos(), epsilon = 1e-15);
/// approx::assert_relative_eq!(g[1], -(-1.2f64).sin(), epsilon = 1e-15);
/// ```
pub fn gradient_autodiff<F>(h: F, x: &DVector<f64>) -> (f64, DVector<f64>)
where
    F: Fn(&DVector<DualDVec64>) -> DualDVec64,
{
    num_dual::gradient(|v: DVector<DualDVec64>| h(&v), x)
}

/// A port-Hamiltonian system with quadratic energy `H = ½ xᵀ Q x` and constant
/// `J`, `R`, `g`: the linear reference model (e.g. mass–spring–damper).
///
/// # Examples
/// ```
/// use nalgebra::{DMatrix, DVector};
/// use phs_core::{Dissipation, LinearPhs, PortHamiltonian, SkewSymmetric};
/// // mass–spring–damper, x = (q, p): H = k q²/2 + p²/(2m)
/// let (k, m, c) = (4.0, 2.0, 0.1);
/// let sys = LinearPhs::new(
///     DMatrix::from_diagonal(&DVector::from_vec(vec![k, 1.0 / m])),
///     SkewSymmetric::new(DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, 0.0])).unwrap(),
///     Dissipation::new(DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 0.0, c])).unwrap(),
///     DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
/// ).unwrap();
/// let x = DVector::from_vec(vec![0.1, 0.4]);
/// let u = DVector::from_vec(vec![0.5]);
/// let pb = sys.power_balance(&x, &u);
/// assert!(pb.residual().abs() < 1e-14);
/// approx::assert_relative_eq!(pb.supplied, 0.5 * 0.4 / m, epsilon = 1e-15);
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "LinearPhsRepr")
)]
pub struct LinearPhs {
    q: DMatrix<f64>,
    j: SkewSymmetric,
    r: Dissipation,
    g: DMatrix<f64>,
}

/// The serialised fields of a [`LinearPhs`], checked by [`LinearPhs::new`] (and `J`, `R` by
/// their own constructors) on deserialisation.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct LinearPhsRepr {
    q: DMatrix<f64>,
    j: SkewSymmetric,
    r: Dissipation,
    g: DMatrix<f64>,
}

#[cfg(feature = "serde")]
impl TryFrom<LinearPhsRepr> for LinearPhs {
    type Error = Error;
    fn try_from(r: LinearPhsRepr) -> Result<Self> {
        Self::new(r.q, r.j, r.r, r.g)
    }
}

impl LinearPhs {
    /// Build from the energy matrix `Q` (symmetric positive semi-definite), `J`, `R`, `g`.
    ///
    /// `J` and `R` are checked again (by [`SkewSymmetric::new`] and [`Dissipation::new`]), so
    /// that a matrix wrapped by `new_unchecked` cannot carry a NaN or a structural defect into
    /// the system; a checked `J`, `R` pass unchanged (their symmetrisation is exact for
    /// normal entries).
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] when the sizes disagree; [`Error::NotSymmetric`]
    /// or [`Error::NotPositiveSemiDefinite`] for `Q` or `R`; [`Error::NotSkewSymmetric`] for
    /// `J`; [`Error::NonFinite`] for `Q`, `J`, `R` or `g`.
    pub fn new(q: DMatrix<f64>, j: SkewSymmetric, r: Dissipation, g: DMatrix<f64>) -> Result<Self> {
        let n = q.nrows();
        let q = Dissipation::new(q)?.into_inner(); // same invariant: symmetric PSD
        let j = SkewSymmetric::new(j.into_inner())?;
        let r = Dissipation::new(r.into_inner())?;
        for (name, got) in [("J", j.dim()), ("R", r.dim()), ("g rows", g.nrows())] {
            if got != n {
                return Err(Error::DimensionMismatch {
                    name,
                    expected: n,
                    got,
                });
            }
        }
        if let Some(&value) = g.iter().find(|v| !v.is_finite()) {
            return Err(Error::NonFinite { name: "g", value });
        }
        Ok(Self { q, j, r, g })
    }
}

impl PortHamiltonian for LinearPhs {
    fn state_dim(&self) -> usize {
        self.q.nrows()
    }
    fn input_dim(&self) -> usize {
        self.g.ncols()
    }
    fn hamiltonian(&self, x: &DVector<f64>) -> f64 {
        0.5 * x.dot(&(&self.q * x))
    }
    fn gradient(&self, x: &DVector<f64>) -> DVector<f64> {
        &self.q * x
    }
    fn structure(&self, _x: &DVector<f64>) -> SkewSymmetric {
        self.j.clone()
    }
    fn dissipation(&self, _x: &DVector<f64>) -> Dissipation {
        self.r.clone()
    }
    fn input_map(&self, _x: &DVector<f64>) -> DMatrix<f64> {
        self.g.clone()
    }
}

/// The power-conserving interconnection of two port-Hamiltonian systems
/// `A` and `B` over `k` of their ports:
///
/// ```text
/// u_A = −y_B,c + w_A      (the first k inputs of A are coupled)
/// u_B =  y_A,c + w_B      (the first k inputs of B are coupled)
/// ```
///
/// where the remaining `input_dim − k` inputs `w` stay external. The result is
/// again port-Hamiltonian, with state `(x_A, x_B)`, `H = H_A + H_B` and
///
/// ```text
/// J = [ J_A          −g_Ac g_Bcᵀ ]     R = diag(R_A, R_B)
///     [ g_Bc g_Acᵀ    J_B        ]     g = diag(g_Ae, g_Be)
/// ```
///
/// which is skew-symmetric by construction (van der Schaft, *L2-Gain and
/// Passivity Techniques in Nonlinear Control*, 3rd ed., §6.2).
#[derive(Debug, Clone)]
pub struct Interconnection<A, B> {
    a: A,
    b: B,
    coupled: usize,
}

impl<A: PortHamiltonian, B: PortHamiltonian> Interconnection<A, B> {
    /// Couple the first `coupled` ports of `a` and `b` by `u_A = −y_B`, `u_B = y_A`.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] when either system has fewer than `coupled` ports.
    pub fn new(a: A, b: B, coupled: usize) -> Result<Self> {
        for (name, got) in [("A inputs", a.input_dim()), ("B inputs", b.input_dim())] {
            if got < coupled {
                return Err(Error::DimensionMismatch {
                    name,
                    expected: coupled,
                    got,
                });
            }
        }
        Ok(Self { a, b, coupled })
    }

    /// The two subsystems.
    pub fn parts(&self) -> (&A, &B) {
        (&self.a, &self.b)
    }

    fn split(&self, x: &DVector<f64>) -> (DVector<f64>, DVector<f64>) {
        let na = self.a.state_dim();
        (
            x.rows(0, na).into_owned(),
            x.rows(na, self.b.state_dim()).into_owned(),
        )
    }
}

impl<A: PortHamiltonian, B: PortHamiltonian> PortHamiltonian for Interconnection<A, B> {
    fn state_dim(&self) -> usize {
        self.a.state_dim() + self.b.state_dim()
    }
    fn input_dim(&self) -> usize {
        self.a.input_dim() + self.b.input_dim() - 2 * self.coupled
    }
    fn hamiltonian(&self, x: &DVector<f64>) -> f64 {
        let (xa, xb) = self.split(x);
        self.a.hamiltonian(&xa) + self.b.hamiltonian(&xb)
    }
    fn gradient(&self, x: &DVector<f64>) -> DVector<f64> {
        let (xa, xb) = self.split(x);
        let mut g = DVector::zeros(self.state_dim());
        g.rows_mut(0, xa.len()).copy_from(&self.a.gradient(&xa));
        g.rows_mut(xa.len(), xb.len())
            .copy_from(&self.b.gradient(&xb));
        g
    }
    fn structure(&self, x: &DVector<f64>) -> SkewSymmetric {
        let (xa, xb) = self.split(x);
        let (na, nb, k) = (xa.len(), xb.len(), self.coupled);
        let ga = self.a.input_map(&xa);
        let gb = self.b.input_map(&xb);
        let gac = ga.columns(0, k);
        let gbc = gb.columns(0, k);
        let mut j = DMatrix::zeros(na + nb, na + nb);
        j.view_mut((0, 0), (na, na))
            .copy_from(self.a.structure(&xa).as_matrix());
        j.view_mut((na, na), (nb, nb))
            .copy_from(self.b.structure(&xb).as_matrix());
        let c = gac * gbc.transpose();
        j.view_mut((0, na), (na, nb)).copy_from(&(-&c));
        j.view_mut((na, 0), (nb, na)).copy_from(&c.transpose());
        SkewSymmetric::new_unchecked(j)
    }
    fn dissipation(&self, x: &DVector<f64>) -> Dissipation {
        let (xa, xb) = self.split(x);
        let (na, nb) = (xa.len(), xb.len());
        let mut r = DMatrix::zeros(na + nb, na + nb);
        r.view_mut((0, 0), (na, na))
            .copy_from(self.a.dissipation(&xa).as_matrix());
        r.view_mut((na, na), (nb, nb))
            .copy_from(self.b.dissipation(&xb).as_matrix());
        Dissipation::new_unchecked(r)
    }
    fn input_map(&self, x: &DVector<f64>) -> DMatrix<f64> {
        let (xa, xb) = self.split(x);
        let (na, nb, k) = (xa.len(), xb.len(), self.coupled);
        let ga = self.a.input_map(&xa);
        let gb = self.b.input_map(&xb);
        let (ma, mb) = (ga.ncols() - k, gb.ncols() - k);
        let mut g = DMatrix::zeros(na + nb, ma + mb);
        g.view_mut((0, 0), (na, ma)).copy_from(&ga.columns(k, ma));
        g.view_mut((na, ma), (nb, mb)).copy_from(&gb.columns(k, mb));
        g
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn oscillator(k: f64, m: f64, c: f64) -> LinearPhs {
        LinearPhs::new(
            DMatrix::from_diagonal(&DVector::from_vec(vec![k, 1.0 / m])),
            SkewSymmetric::new(DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, 0.0])).unwrap(),
            Dissipation::new(DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 0.0, c])).unwrap(),
            DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 1.0, 1.0]),
        )
        .unwrap()
    }

    /// Two oscillators coupled through one port: the explicit composite dynamics
    /// must equal the two systems' own dynamics under u_A = −y_B, u_B = y_A.
    #[test]
    fn interconnection_matches_explicit_feedback() {
        let a = oscillator(2.0, 1.0, 0.2);
        let b = oscillator(5.0, 0.5, 0.0);
        let sys = Interconnection::new(a.clone(), b.clone(), 1).unwrap();
        let x = DVector::from_vec(vec![0.1, -0.3, 0.7, 0.2]);
        let w = DVector::from_vec(vec![0.4, -0.9]);
        let xa = x.rows(0, 2).into_owned();
        let xb = x.rows(2, 2).into_owned();
        let (ya, yb) = (a.output(&xa), b.output(&xb));
        let ua = DVector::from_vec(vec![-yb[0], w[0]]);
        let ub = DVector::from_vec(vec![ya[0], w[1]]);
        let expected = {
            let mut e = DVector::zeros(4);
            e.rows_mut(0, 2).copy_from(&a.dynamics(&xa, &ua));
            e.rows_mut(2, 2).copy_from(&b.dynamics(&xb, &ub));
            e
        };
        let got = sys.dynamics(&x, &w);
        // Same floating-point operations up to reassociation: a few ulps of O(1) numbers.
        const REASSOCIATION_TOL: f64 = 1e-14;
        assert!((got - expected).amax() < REASSOCIATION_TOL);
        let pb = sys.power_balance(&x, &w);
        assert!(pb.residual().abs() < REASSOCIATION_TOL);
        assert!(pb.internal.abs() < REASSOCIATION_TOL);
    }

    #[test]
    fn linear_phs_rejects_bad_sizes() {
        let err = LinearPhs::new(
            DMatrix::identity(2, 2),
            SkewSymmetric::zeros(3),
            Dissipation::zeros(2),
            DMatrix::zeros(2, 1),
        );
        assert!(matches!(err, Err(Error::DimensionMismatch { .. })));
    }
}
