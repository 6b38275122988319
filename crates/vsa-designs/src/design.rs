//! The [`VsaDesign`] trait: a design is its kinematics λ(q, r) and its elastic energy H(s);
//! everything else is derived by exact forward-mode automatic differentiation.

use nalgebra::{DMatrix, DVector};
use num_dual::{Dual2_64, Dual64, DualNum, HyperDual64, HyperHyperDual64};

use crate::error::{Error, Result, ensure_finite};

/// Scalar types a design's kinematics and energy must be written over.
///
/// Implemented by `f64` and by every `num-dual` number with `f64` primitive that is `Copy`
/// (`Dual64`, `Dual2_64`, `HyperDual64`, `HyperHyperDual64`, …). Write λ and H once, generically
/// over `D: DualScalar`, and all derivatives are exact.
///
/// # Examples
/// ```
/// use vsa_designs::DualScalar;
/// fn cube<D: DualScalar>(x: D) -> D { x.powi(3) * (1.0 / 3.0) }
/// let (v, d) = num_dual::first_derivative(cube, 2.0);
/// approx::assert_relative_eq!(v, 8.0 / 3.0, epsilon = 1e-15);
/// approx::assert_relative_eq!(d, 4.0, epsilon = 1e-15);
/// ```
pub trait DualScalar: DualNum<Primitive = f64> + Copy {}
impl<T> DualScalar for T where T: DualNum<Primitive = f64> + Copy {}

/// Sizes of a design: `n` internal degrees of freedom q, `m` elastic elements with state s.
///
/// The output r is always scalar (one-dimensional, section 4.2.1 of the report).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Dims {
    /// Number `n` of internal (actuated) degrees of freedom q.
    pub dof: usize,
    /// Number `m` of elastic elements (springs), dimension of the state s.
    pub springs: usize,
}

/// A configuration `(q, r)` of a VSA: internal degrees of freedom and output position.
///
/// Units are those of the design (documented on each design): lengths in m, angles in rad.
#[derive(Debug, Clone, PartialEq)]
pub struct Configuration {
    q: DVector<f64>,
    r: f64,
}

impl Configuration {
    /// A configuration from the internal degrees of freedom `q` and the output position `r`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] if any entry is NaN or infinite.
    ///
    /// # Examples
    /// ```
    /// let c = vsa_designs::Configuration::new(&[0.5, 0.0], 0.1).unwrap();
    /// assert_eq!(c.q().len(), 2);
    /// assert!(vsa_designs::Configuration::new(&[f64::NAN], 0.0).is_err());
    /// ```
    pub fn new(q: &[f64], r: f64) -> Result<Self> {
        for &v in q {
            ensure_finite("q", v)?;
        }
        ensure_finite("r", r)?;
        Ok(Self {
            q: DVector::from_column_slice(q),
            r,
        })
    }

    /// Internal degrees of freedom q.
    pub fn q(&self) -> &DVector<f64> {
        &self.q
    }

    /// Output position r.
    pub fn r(&self) -> f64 {
        self.r
    }

    /// The same q with a different output position.
    ///
    /// # Errors
    /// [`Error::NonFinite`] if `r` is not finite.
    pub fn with_r(&self, r: f64) -> Result<Self> {
        ensure_finite("r", r)?;
        Ok(Self {
            q: self.q.clone(),
            r,
        })
    }

    /// The configuration displaced by `(δq, δr)`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] if the result is not finite, [`Error::DimensionMismatch`] if `dq`
    /// and `q` differ in length.
    pub fn displaced(&self, dq: &DVector<f64>, dr: f64) -> Result<Self> {
        crate::error::ensure_len("dq", self.q.len(), dq.len())?;
        let q = &self.q + dq;
        Self::new(q.as_slice(), self.r + dr)
    }
}

/// Everything the port-based model derives from λ and H at one configuration.
///
/// Sign conventions (see the crate README):
/// ```text
/// F = −Bᵀ e_S = −∂H̄/∂r          output force, positive in the direction of increasing r
/// τ = −Aᵀ e_S = −∂H̄/∂q          control efforts (e_C of eq. 3.18)
/// K = −∂F/∂r = ∂²H̄/∂r²          apparent output stiffness, positive for a restoring actuator
///   = Bᵀ M B + e_Sᵀ ∂B/∂r        (eq. 3.24 keeps only the first term)
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// Spring state s = λ(q, r) (m or rad, per design).
    pub s: DVector<f64>,
    /// A = ∂λ/∂q (m × n), eq. (3.17).
    pub a: DMatrix<f64>,
    /// B = ∂λ/∂r (m), eq. (3.17).
    pub b: DVector<f64>,
    /// Spring efforts e_S = ∂H/∂s (N or N·m), eq. (3.14).
    pub e_s: DVector<f64>,
    /// Stiffness metric M = ∂²H/∂s² (m × m), section 4.3.1.
    pub metric: DMatrix<f64>,
    /// Stored elastic energy H̄(q, r) = H(λ(q, r)) (J).
    pub energy: f64,
    /// Output force F = −Bᵀ e_S (N or N·m).
    pub force: f64,
    /// Control efforts τ = −Aᵀ e_S (n).
    pub tau: DVector<f64>,
    /// Apparent output stiffness K = −∂F/∂r = ∂²H̄/∂r² (N/m or N·m/rad).
    pub stiffness: f64,
    /// ∂F/∂q (n).
    pub force_gradient_q: DVector<f64>,
    /// ∂K/∂q (n).
    pub stiffness_gradient_q: DVector<f64>,
    /// ∂B/∂q (m × n): column j is ∂²λ/∂r∂q_j.
    pub output_map_gradient_q: DMatrix<f64>,
    /// ∂B/∂r (m) = ∂²λ/∂r².
    pub output_map_gradient_r: DVector<f64>,
}

fn lift<D: DualScalar>(x: &[f64]) -> Vec<D> {
    x.iter().map(|&v| D::from(v)).collect()
}

/// `Err(NonFiniteDerived)` unless every entry of `v` is finite.
pub(crate) fn check_finite_vec(name: &'static str, v: &[f64]) -> Result<()> {
    for &x in v {
        if !x.is_finite() {
            return Err(Error::NonFiniteDerived { name, value: x });
        }
    }
    Ok(())
}

fn check_finite(name: &'static str, x: f64) -> Result<f64> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(Error::NonFiniteDerived { name, value: x })
    }
}

/// A = ∂λ/∂q and B = ∂λ/∂r at (q, r) without validation (used by the dynamics, whose trait
/// methods cannot fail; callers validate the state separately).
pub(crate) fn raw_jacobians<T: VsaDesign + ?Sized>(
    design: &T,
    q: &[f64],
    r: f64,
) -> (DMatrix<f64>, DVector<f64>) {
    let Dims { dof: n, springs: m } = design.dims();
    let q0: Vec<Dual64> = lift(q);
    let mut a = DMatrix::zeros(m, n);
    for j in 0..n {
        let mut qj = q0.clone();
        qj[j] = qj[j].derivative();
        let s = design.kinematics(&qj, Dual64::from(r));
        for i in 0..m {
            a[(i, j)] = s[i].eps;
        }
    }
    let s = design.kinematics(&q0, Dual64::from(r).derivative());
    let b = DVector::from_iterator(m, s.iter().map(|x| x.eps));
    (a, b)
}

/// e_S = ∂H/∂s at s without validation (see [`raw_jacobians`]).
pub(crate) fn raw_effort<T: VsaDesign + ?Sized>(design: &T, s: &[f64]) -> DVector<f64> {
    let s0: Vec<Dual64> = lift(s);
    DVector::from_fn(s.len(), |i, _| {
        let mut x = s0.clone();
        x[i] = x[i].derivative();
        design.energy(&x).eps
    })
}

/// A variable stiffness actuator defined by what its designer knows.
///
/// Implement [`dims`](Self::dims), the kinematic map λ(q, r) → s (eq. 3.16) and the elastic
/// energy H(s), generically over [`DualScalar`]; the Dirac structure, forces, apparent stiffness
/// and the power-flow measure are derived (exactly, by forward-mode autodiff).
///
/// ```text
/// ṡ = A(q, r) q̇ + B(q, r) ṙ,  A = ∂λ/∂q,  B = ∂λ/∂r              (3.17), (4.5)
/// e_S = ∂H/∂s,  τ = −Aᵀ e_S,  F = −Bᵀ e_S                          (3.18), (4.4)
/// K = −∂F/∂r = ∂²(H∘λ)/∂r²                                        (3.1), (3.24)
/// ```
///
/// # Examples
/// A one-spring lever design in a few lines:
/// ```
/// use vsa_designs::{Configuration, Dims, DualScalar, VsaDesign};
/// struct Lever { k: f64 }
/// impl VsaDesign for Lever {
///     fn name(&self) -> &str { "lever" }
///     fn dims(&self) -> Dims { Dims { dof: 1, springs: 1 } }
///     fn kinematics<D: DualScalar>(&self, q: &[D], r: D) -> Vec<D> { vec![q[0] * r] }
///     fn energy<D: DualScalar>(&self, s: &[D]) -> D { s[0] * s[0] * (0.5 * self.k) }
/// }
/// let c = Configuration::new(&[2.0], 0.1).unwrap();
/// let e = Lever { k: 10.0 }.evaluate(&c).unwrap();
/// approx::assert_relative_eq!(e.stiffness, 10.0 * 4.0, epsilon = 1e-12); // K = n²k
/// approx::assert_relative_eq!(e.force, -10.0 * 4.0 * 0.1, epsilon = 1e-12);
/// ```
pub trait VsaDesign {
    /// A short human-readable name.
    fn name(&self) -> &str;

    /// Sizes `(n, m)`.
    fn dims(&self) -> Dims;

    /// The kinematic map λ: (q, r) ↦ s (eq. 3.16). Must return `dims().springs` values.
    fn kinematics<D: DualScalar>(&self, q: &[D], r: D) -> Vec<D>;

    /// The elastic energy H(s) (J), eq. (3.14).
    fn energy<D: DualScalar>(&self, s: &[D]) -> D;

    /// Design-specific validation of a configuration (e.g. a lever arm `q1 > 0`).
    ///
    /// # Errors
    /// A typed [`Error`] describing the violated assumption. The default accepts everything.
    fn check_configuration(&self, c: &Configuration) -> Result<()> {
        let _ = c;
        Ok(())
    }

    /// Design-specific validation of a spring state (e.g. `s_i > 0` for quadratic springs).
    ///
    /// # Errors
    /// A typed [`Error`]. The default accepts everything.
    fn check_spring_state(&self, s: &[f64]) -> Result<()> {
        let _ = s;
        Ok(())
    }

    /// The composed energy H̄(q, r) = (H ∘ λ)(q, r), generic over the scalar.
    fn composed_energy<D: DualScalar>(&self, q: &[D], r: D) -> D {
        self.energy(&self.kinematics(q, r))
    }

    /// Validates a configuration and returns the spring state s = λ(q, r).
    ///
    /// # Errors
    /// The design's [`check_configuration`](Self::check_configuration) and
    /// [`check_spring_state`](Self::check_spring_state) errors, [`Error::NonFiniteDerived`];
    /// [`Error::DimensionMismatch`] if `c.q()` does not have `dims().dof` entries (`"q"`) or
    /// the design's kinematics returns other than `dims().springs` spring states
    /// (`"kinematics output"`).
    fn spring_state(&self, c: &Configuration) -> Result<DVector<f64>> {
        let dims = self.dims();
        crate::error::ensure_len("q", dims.dof, c.q().len())?;
        self.check_configuration(c)?;
        let s = self.kinematics(c.q().as_slice(), c.r());
        crate::error::ensure_len("kinematics output", dims.springs, s.len())?;
        check_finite_vec("s", &s)?;
        self.check_spring_state(&s)?;
        Ok(DVector::from_vec(s))
    }

    /// A = ∂λ/∂q (m × n) and B = ∂λ/∂r (m), eq. (3.17), by forward-mode autodiff.
    ///
    /// # Errors
    /// As [`spring_state`](Self::spring_state).
    fn jacobians(&self, c: &Configuration) -> Result<(DMatrix<f64>, DVector<f64>)> {
        let _ = self.spring_state(c)?;
        let (a, b) = raw_jacobians(self, c.q().as_slice(), c.r());
        check_finite_vec("A", a.as_slice())?;
        check_finite_vec("B", b.as_slice())?;
        Ok((a, b))
    }

    /// The Dirac structure D(q, r) of (3.18)/(4.4) at `c`, as a phs-core structure with ports
    /// `S` (springs, dim m), `C` (control, dim n), `I` (interaction, dim 1):
    /// `f_S = A f_C + B f_I`, `e_C = −Aᵀ e_S`, `e_I = −Bᵀ e_S`.
    ///
    /// # Errors
    /// As [`spring_state`](Self::spring_state); [`Error::Phs`] if phs-core rejects `(A, B)`.
    fn dirac_structure(&self, c: &Configuration) -> Result<phs_core::DiracStructure> {
        let (a, b) = self.jacobians(c)?;
        let mut bm = DMatrix::from_column_slice(b.len(), 1, b.as_slice());
        let mut a = a;
        // Entries 80 orders of magnitude below the largest are set to 0 (far below round-off;
        // ordinary (A, B) are passed unchanged): mixed with it they made phs-core's SVD
        // produce NaN and panic ("Singular value was NaN"), e.g. A = [1 0 0], B = −9e144.
        let amax = a.amax().max(bm.amax());
        let flush = crate::linalg::FLUSH_RELATIVE * amax;
        for x in a.iter_mut().chain(bm.iter_mut()) {
            if x.abs() < flush {
                *x = 0.0;
            }
        }
        Ok(phs_core::vsa_hybrid(&a, &bm)?)
    }

    /// Spring efforts e_S = ∂H/∂s and the stiffness metric M = ∂²H/∂s² at state `s`.
    ///
    /// # Errors
    /// The design's [`check_spring_state`](Self::check_spring_state), [`Error::NonFiniteDerived`],
    /// [`Error::DimensionMismatch`] if `s` does not have `dims().springs` entries.
    fn effort_and_metric(&self, s: &DVector<f64>) -> Result<(DVector<f64>, DMatrix<f64>)> {
        let m = self.dims().springs;
        crate::error::ensure_len("s", m, s.len())?;
        check_finite_vec("s", s.as_slice())?;
        self.check_spring_state(s.as_slice())?;
        let s0: Vec<HyperDual64> = lift(s.as_slice());
        let mut e = DVector::zeros(m);
        let mut metric = DMatrix::zeros(m, m);
        for i in 0..m {
            for j in i..m {
                let mut x = s0.clone();
                x[i] = x[i].derivative1();
                x[j] = x[j].derivative2();
                let h = self.energy(&x);
                metric[(i, j)] = h.eps1eps2;
                metric[(j, i)] = h.eps1eps2;
                if i == j {
                    e[i] = h.eps1;
                }
            }
        }
        check_finite_vec("e_S", e.as_slice())?;
        check_finite_vec("M", metric.as_slice())?;
        Ok((e, metric))
    }

    /// Output force F = −∂H̄/∂r (= −Bᵀ e_S), N or N·m.
    ///
    /// # Errors
    /// As [`spring_state`](Self::spring_state).
    fn force(&self, c: &Configuration) -> Result<f64> {
        let _ = self.spring_state(c)?;
        let q: Vec<Dual64> = lift(c.q().as_slice());
        let h = self.composed_energy(&q, Dual64::from(c.r()).derivative());
        check_finite("F", -h.eps)
    }

    /// Apparent output stiffness K = −∂F/∂r = ∂²H̄/∂r² (positive for a restoring actuator).
    ///
    /// # Errors
    /// As [`spring_state`](Self::spring_state).
    fn stiffness(&self, c: &Configuration) -> Result<f64> {
        let _ = self.spring_state(c)?;
        let q: Vec<Dual2_64> = lift(c.q().as_slice());
        let h = self.composed_energy(&q, Dual2_64::from(c.r()).derivative());
        check_finite("K", h.v2)
    }

    /// Stored elastic energy H̄(q, r) (J).
    ///
    /// # Errors
    /// As [`spring_state`](Self::spring_state).
    fn stored_energy(&self, c: &Configuration) -> Result<f64> {
        let s = self.spring_state(c)?;
        check_finite("H", self.energy(s.as_slice()))
    }

    /// All derived quantities at one configuration (see [`Evaluation`]).
    ///
    /// # Errors
    /// As [`spring_state`](Self::spring_state).
    fn evaluate(&self, c: &Configuration) -> Result<Evaluation> {
        let s = self.spring_state(c)?;
        let (a, b) = self.jacobians(c)?;
        let (e_s, metric) = self.effort_and_metric(&s)?;
        let Dims { dof: n, springs: m } = self.dims();
        let r = c.r();
        // H̄, ∂H̄/∂r, ∂²H̄/∂r²
        let qd: Vec<Dual2_64> = lift(c.q().as_slice());
        let h = self.composed_energy(&qd, Dual2_64::from(r).derivative());
        let energy = check_finite("H", h.re)?;
        let force = check_finite("F", -h.v1)?;
        let stiffness = check_finite("K", h.v2)?;
        // mixed third derivatives ∂²H̄/∂r∂q_j and ∂³H̄/∂r²∂q_j
        let q3: Vec<HyperHyperDual64> = lift(c.q().as_slice());
        let r3 = HyperHyperDual64::from(r).derivative1().derivative2();
        let mut df_dq = DVector::zeros(n);
        let mut dk_dq = DVector::zeros(n);
        for j in 0..n {
            let mut q = q3.clone();
            q[j] = q[j].derivative3();
            let h = self.composed_energy(&q, r3);
            df_dq[j] = -h.eps1eps3;
            dk_dq[j] = h.eps1eps2eps3;
        }
        // ∂B/∂q_j = ∂²λ/∂r∂q_j and ∂B/∂r
        let q2: Vec<HyperDual64> = lift(c.q().as_slice());
        let mut db_dq = DMatrix::zeros(m, n);
        for j in 0..n {
            let mut q = q2.clone();
            q[j] = q[j].derivative2();
            let sj = self.kinematics(&q, HyperDual64::from(r).derivative1());
            for i in 0..m {
                db_dq[(i, j)] = sj[i].eps1eps2;
            }
        }
        let srr = self.kinematics(&qd, Dual2_64::from(r).derivative());
        let db_dr = DVector::from_iterator(m, srr.iter().map(|x| x.v2));
        check_finite_vec("∂F/∂q", df_dq.as_slice())?;
        check_finite_vec("∂K/∂q", dk_dq.as_slice())?;
        check_finite_vec("∂B/∂q", db_dq.as_slice())?;
        check_finite_vec("∂B/∂r", db_dr.as_slice())?;
        let tau = -(a.transpose() * &e_s);
        check_finite_vec("τ", tau.as_slice())?;
        Ok(Evaluation {
            s,
            a,
            b,
            e_s,
            metric,
            energy,
            force,
            tau,
            stiffness,
            force_gradient_q: df_dq,
            stiffness_gradient_q: dk_dq,
            output_map_gradient_q: db_dq,
            output_map_gradient_r: db_dr,
        })
    }
}
