//! Passivity-based oscillators (report §2.1.3, Figure 2.4, after Stan & Sepulchre [15]).
//!
//! A passive linear system `G(s)` in negative feedback with `φ_k(y) = φ(y) − k y`:
//!
//! ```text
//! ẋ = A x + B u,   y = Cᵀx,   u = −φ_k(y) − κ z + u_ext          (u_ext = 0: isolated)
//! τ ż = y − z                                                    (optional slow adaptation 1/(τs+1))
//! storage S(x) = ½ xᵀ P x,  KYP: P = Pᵀ ≻ 0,  AᵀP + PA ⪯ 0,  P B = C   ⇒  Ṡ ≤ u y   (2.4)
//! linearised loop  G_k:  ẋ = A_k x,  A_k = A + (k − φ'(0)) B Cᵀ
//! k* = smallest k > 0 with a pole of G_k on the imaginary axis
//!     complex pair at k*  → supercritical Hopf (Van der Pol type, scenario 1)
//!     real pole at k*     → pitchfork (FitzHugh–Nagumo type, scenario 2; bistable without,
//!                           oscillating with the slow adaptation)
//! ```

use nalgebra::{DMatrix, DVector};
use num_dual::Dual64;
use phs_core::linalg::{self, Scaling};

use crate::error::{Error, Result, ensure_finite, ensure_len, ensure_positive};
use crate::flow::Autonomous;
use crate::oscillators::DualFn;

/// Tolerance of the KYP checks, relative to the size of the matrices: round-off of the given
/// data (1e-10).
pub const KYP_TOL: f64 = 1e-10;

/// Bisection budget of [`LurieOscillator::critical_gain`] (halving `f64::MAX` to the
/// smallest subnormal takes < 2100 steps: never the binding bound, only a guard).
const MAX_GAIN_BISECTIONS: usize = 2_100;

/// Largest magnitude of an entry of [`PassiveLti`]'s matrices: 1e150, so that every product
/// of the KYP test (`AᵀP`, `PB`, the squared scale) stays below `f64::MAX` for any
/// dimension that fits in memory.
pub const MAX_LTI_ENTRY: f64 = 1e150;

/// Eigenvalues of a symmetric matrix by the workspace's bounded decomposition
/// ([`phs_core::linalg`]; nalgebra's `symmetric_eigenvalues` iterates without a bound).
fn symmetric_eigenvalues(m: DMatrix<f64>) -> Result<DVector<f64>> {
    linalg::symmetric_eigenvalues(&m, Scaling::WhenExtreme).map_err(|e| match e {
        phs_core::Error::NoConvergence { iterations, .. } => Error::NoConvergence {
            what: "symmetric eigenvalues (KYP test)",
            iterations,
            residual: f64::NAN,
        },
        phs_core::Error::NonFinite { value, .. } => Error::NonFinite {
            name: "eigenvalue (KYP test)",
            value,
        },
        other => Error::Phs(other),
    })
}

/// A passive single-input single-output LTI system `(A, B, C)` with a quadratic storage
/// `S = ½ xᵀ P x` certified by the KYP conditions.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "PassiveLtiRepr")
)]
pub struct PassiveLti {
    a: DMatrix<f64>,
    b: DVector<f64>,
    c: DVector<f64>,
    p: DMatrix<f64>,
}

/// The serialised fields of a [`PassiveLti`], checked by its constructor on deserialisation.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct PassiveLtiRepr {
    a: DMatrix<f64>,
    b: DVector<f64>,
    c: DVector<f64>,
    p: DMatrix<f64>,
}

#[cfg(feature = "serde")]
impl TryFrom<PassiveLtiRepr> for PassiveLti {
    type Error = Error;
    /// Through [`PassiveLti::new`], which also checks the sizes ([`Error::DimensionMismatch`]).
    fn try_from(r: PassiveLtiRepr) -> Result<Self> {
        Self::new(r.a, r.b, r.c, r.p)
    }
}

impl PassiveLti {
    /// Checked system.
    ///
    /// # Errors
    /// [`Error::InvalidCount`] for an empty system (n = 0); [`Error::NonFinite`] for
    /// non-finite entries; [`Error::OutOfRange`] for an entry beyond ±[`MAX_LTI_ENTRY`]
    /// (the products `AᵀP`, `(1 + max|·|)²` of the KYP test overflowed to ∞ or NaN, which
    /// passed every `defect > tolerance` comparison: such systems were accepted as passive);
    /// [`Error::NotPassive`] if `P` is not symmetric positive definite, `AᵀP + PA` has an
    /// eigenvalue > `KYP_TOL·scale`, or `PB ≠ C`; [`Error::NoConvergence`] if a symmetric
    /// eigenvalue iteration exceeds its bound; [`Error::DimensionMismatch`] if the dimensions
    /// of `a` (n × n), `b`, `c` (n) and `p` (n × n) disagree.
    pub fn new(a: DMatrix<f64>, b: DVector<f64>, c: DVector<f64>, p: DMatrix<f64>) -> Result<Self> {
        let n = a.nrows();
        for (name, got) in [
            ("columns of A", a.ncols()),
            ("length of b", b.len()),
            ("length of c", c.len()),
            ("rows of P", p.nrows()),
            ("columns of P", p.ncols()),
        ] {
            ensure_len(name, got, n)?;
        }
        if n == 0 {
            return Err(Error::InvalidCount {
                name: "state dimension",
                count: 0,
                min: 1,
                max: usize::MAX,
            });
        }
        for v in a.iter().chain(b.iter()).chain(c.iter()).chain(p.iter()) {
            ensure_finite("state-space entry", *v)?;
            if v.abs() > MAX_LTI_ENTRY {
                return Err(Error::OutOfRange {
                    name: "state-space entry",
                    value: *v,
                    min: -MAX_LTI_ENTRY,
                    max: MAX_LTI_ENTRY,
                });
            }
        }
        let scale = 1.0 + a.amax().max(p.amax()).max(b.amax()).max(c.amax());
        let asym = (&p - p.transpose()).amax();
        if asym > KYP_TOL * scale {
            return Err(Error::NotPassive {
                condition: "P = Pᵀ",
                defect: asym,
            });
        }
        let pmin = symmetric_eigenvalues(p.clone())?.min();
        if pmin <= 0.0 {
            return Err(Error::NotPassive {
                condition: "P ≻ 0",
                defect: -pmin,
            });
        }
        let q = a.transpose() * &p + &p * &a;
        let qmax = symmetric_eigenvalues(q)?.max();
        if qmax > KYP_TOL * scale * scale {
            return Err(Error::NotPassive {
                condition: "AᵀP + PA ⪯ 0",
                defect: qmax,
            });
        }
        let pbc = (&p * &b - &c).amax();
        if pbc > KYP_TOL * scale * scale {
            return Err(Error::NotPassive {
                condition: "P B = C",
                defect: pbc,
            });
        }
        Ok(Self { a, b, c, p })
    }

    /// `G(s) = s / (s² + d s + 1)` (a damped mass-spring seen from force to velocity), the
    /// forward path of the Van der Pol type oscillator: `A = [[0, 1], [−1, −d]]`,
    /// `B = C = (0, 1)`, `P = I`.
    ///
    /// # Errors
    /// [`Error::NonPositive`] for `d ≤ 0`.
    pub fn damped_resonator(d: f64) -> Result<Self> {
        ensure_positive("d", d)?;
        Self::new(
            DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, -d]),
            DVector::from_vec(vec![0.0, 1.0]),
            DVector::from_vec(vec![0.0, 1.0]),
            DMatrix::identity(2, 2),
        )
    }

    /// `G(s) = 1 / (s + a)`, the forward path of the FitzHugh–Nagumo type oscillator
    /// (`P = 1`).
    ///
    /// # Errors
    /// [`Error::NonPositive`] for `a ≤ 0`.
    pub fn first_order(a: f64) -> Result<Self> {
        ensure_positive("a", a)?;
        Self::new(
            DMatrix::from_element(1, 1, -a),
            DVector::from_element(1, 1.0),
            DVector::from_element(1, 1.0),
            DMatrix::identity(1, 1),
        )
    }

    /// State dimension n.
    pub fn dim(&self) -> usize {
        self.a.nrows()
    }

    /// Storage `S(x) = ½ xᵀ P x` (infallible: ±∞ or NaN when the quadratic form overflows,
    /// documented outcome).
    ///
    /// # Panics
    /// If `x.len() != self.dim()` (programmer error).
    #[track_caller]
    pub fn storage(&self, x: &[f64]) -> f64 {
        let x = DVector::from_column_slice(x);
        0.5 * x.dot(&(&self.p * &x))
    }

    /// Output `y = Cᵀ x` (infallible; uses the first n entries of `x`, overflow propagates).
    pub fn output(&self, x: &[f64]) -> f64 {
        self.c.iter().zip(x).map(|(a, b)| a * b).sum()
    }

    /// `A_k = A + (k − φ'(0)) B Cᵀ`.
    pub fn closed_loop_matrix(&self, gain: f64) -> DMatrix<f64> {
        &self.a + gain * &self.b * self.c.transpose()
    }
}

/// Slow adaptation `z = y / (τ s + 1)` fed back with gain κ.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Adaptation {
    /// Time constant τ (> 0).
    pub tau: f64,
    /// Feedback gain κ (> 0).
    pub gain: f64,
}

impl Adaptation {
    /// Checked adaptation.
    ///
    /// # Errors
    /// [`Error::NonPositive`] for τ ≤ 0 or κ ≤ 0.
    pub fn new(tau: f64, gain: f64) -> Result<Self> {
        Ok(Self {
            tau: ensure_positive("tau", tau)?,
            gain: ensure_positive("gain", gain)?,
        })
    }
}

/// Kind of the first imaginary-axis crossing of `G_k`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum CrossingKind {
    /// A complex-conjugate pair (±iω, ω > 0): Hopf, scenario 1.
    Hopf,
    /// A real pole through 0: pitchfork, scenario 2.
    Pitchfork,
}

/// The critical gain of [`LurieOscillator::critical_gain`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct CriticalGain {
    /// k*.
    pub k_star: f64,
    /// Hopf or pitchfork.
    pub kind: CrossingKind,
    /// |Im λ| of the critical pole at k* (rad per time unit).
    pub omega: f64,
    /// Crossing speed d(max Re λ)/dk at k* (≠ 0: transversal).
    pub speed: f64,
}

/// The Lur'e oscillator of Figure 2.4: a [`PassiveLti`] in negative feedback with
/// `φ_k(y) = φ(y) − k y`, optionally with a slow adaptation. State `[x; z]` (z only with
/// adaptation).
pub struct LurieOscillator {
    g: PassiveLti,
    phi: DualFn,
    k: f64,
    adaptation: Option<Adaptation>,
}

impl std::fmt::Debug for LurieOscillator {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LurieOscillator")
            .field("g", &self.g)
            .field("k", &self.k)
            .field("adaptation", &self.adaptation)
            .finish_non_exhaustive()
    }
}

impl LurieOscillator {
    /// Oscillator with forward path `g`, static nonlinearity `φ` (in sector (0, ∞), stiffening),
    /// gain `k ≥ 0` and optional adaptation.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite k, [`Error::OutOfRange`] for k < 0,
    /// [`Error::NonPositive`] for an adaptation with `τ` or `κ` not > 0 ([`Error::NonFinite`]
    /// if not finite; its fields are public: a hand-built `Adaptation { tau: 0.0, .. }` divided
    /// by zero in the flow).
    pub fn new(g: PassiveLti, phi: DualFn, k: f64, adaptation: Option<Adaptation>) -> Result<Self> {
        ensure_finite("k", k)?;
        if let Some(a) = adaptation {
            Adaptation::new(a.tau, a.gain)?;
        }
        if k < 0.0 {
            return Err(Error::OutOfRange {
                name: "k",
                value: k,
                min: 0.0,
                max: f64::INFINITY,
            });
        }
        Ok(Self {
            g,
            phi,
            k,
            adaptation,
        })
    }

    /// Scenario 1 (Van der Pol type): `G = s/(s² + d s + 1)`, `φ(y) = y³/3`; then k* = d with
    /// a Hopf crossing at ω = 1 and the cycle's output amplitude ≈ 2 √(k − k*) just above it.
    ///
    /// # Errors
    /// As [`PassiveLti::damped_resonator`] and [`Self::new`].
    pub fn van_der_pol_type(d: f64, k: f64) -> Result<Self> {
        Self::new(
            PassiveLti::damped_resonator(d)?,
            Box::new(|y| y * y * y / 3.0),
            k,
            None,
        )
    }

    /// Scenario 2 (FitzHugh–Nagumo type): `G = 1/(s + a)`, `φ(y) = y³/3`, k* = a (pitchfork),
    /// with the slow adaptation `adaptation` if given.
    ///
    /// # Errors
    /// As [`PassiveLti::first_order`] and [`Self::new`].
    pub fn fitzhugh_nagumo_type(a: f64, k: f64, adaptation: Option<Adaptation>) -> Result<Self> {
        Self::new(
            PassiveLti::first_order(a)?,
            Box::new(|y| y * y * y / 3.0),
            k,
            adaptation,
        )
    }

    /// The forward path.
    pub fn forward(&self) -> &PassiveLti {
        &self.g
    }

    /// Gain k.
    pub fn gain(&self) -> f64 {
        self.k
    }

    /// φ(y) and φ'(y).
    pub fn phi(&self, y: f64) -> (f64, f64) {
        let r = (self.phi)(Dual64::from(y).derivative());
        (r.re, r.eps)
    }

    /// Input `u` of the forward path at state `s` (u_ext = 0). Infallible: a non-finite `φ`
    /// or state propagates (documented outcome; the integrators reject it as a typed error).
    ///
    /// # Panics
    /// If `s` is shorter than [`Autonomous::dim`] (programmer error).
    #[track_caller]
    pub fn input(&self, s: &[f64]) -> f64 {
        let n = self.g.dim();
        let y = self.g.output(&s[..n]);
        let z = self.adaptation.map_or(0.0, |a| a.gain * s[n]);
        -(self.phi(y).0 - self.k * y) - z
    }

    /// The smallest k in `(0, k_max]` at which `A_k` has an eigenvalue on the imaginary axis
    /// (scan of `samples` gains, then bisection to 1e-12), with its kind.
    ///
    /// Bounded: `samples` eigenvalue problems, then a bisection that stops at 1e-12, when the
    /// midpoint no longer moves (for `k* > 1e4` the spacing of f64 exceeds 1e-12 and the
    /// loop never ended), or after 2100 halvings; every eigenvalue problem has a bounded
    /// Schur iteration.
    ///
    /// # Errors
    /// [`Error::NoCrossing`] if none; [`Error::NonPositive`] for a `k_max` that is not
    /// positive ([`Error::NonFinite`] if not finite); [`Error::NonFinite`] if `φ'(0)` or a
    /// closed-loop matrix is not finite
    /// (gains whose products with `B Cᵀ` overflow); [`Error::NoConvergence`] if an eigenvalue
    /// iteration exceeds its bound.
    pub fn critical_gain(&self, k_max: f64, samples: usize) -> Result<CriticalGain> {
        ensure_positive("k_max", k_max)?;
        let dphi0 = ensure_finite("phi'(0)", self.phi(0.0).1)?;
        let alpha = |k: f64| -> Result<(f64, f64)> {
            let ev = crate::flow::eigenvalues(&self.g.closed_loop_matrix(k - dphi0))?;
            Ok(ev
                .iter()
                .map(|z| (z.re, z.im.abs()))
                .fold(
                    (f64::NEG_INFINITY, 0.0),
                    |m, v| if v.0 > m.0 { v } else { m },
                ))
        };
        let samples = samples.max(2);
        let mut lo = 0.0;
        let mut hi = None;
        for i in 1..=samples {
            let mut k = k_max * i as f64 / samples as f64;
            if !k.is_finite() {
                // k_max near f64::MAX: k_max · i overflowed
                k = k_max * (i as f64 / samples as f64);
            }
            if alpha(k)?.0 >= 0.0 {
                hi = Some(k);
                break;
            }
            lo = k;
        }
        let mut hi = hi.ok_or(Error::NoCrossing { k_max })?;
        for _ in 0..MAX_GAIN_BISECTIONS {
            let mid = 0.5 * (lo + hi);
            if hi - lo <= 1e-12 || mid <= lo || mid >= hi {
                break;
            }
            if alpha(mid)?.0 >= 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let k_star = 0.5 * (lo + hi);
        let (_, omega) = alpha(k_star)?;
        let dk = 1e-6;
        let speed = ensure_finite(
            "crossing speed",
            (alpha(k_star + dk)?.0 - alpha(k_star - dk)?.0) / (2.0 * dk),
        )?;
        let kind = if omega > 1e-6 {
            CrossingKind::Hopf
        } else {
            CrossingKind::Pitchfork
        };
        Ok(CriticalGain {
            k_star,
            kind,
            omega,
            speed,
        })
    }

    /// Passivity inequality (2.4) along a trajectory of the loop: samples `(t, x)` of the full
    /// state; returns `max_t [S(x(t)) − S(x(0)) − ∫₀ᵗ u y dt]` (≤ 0 up to quadrature error if
    /// the forward path is passive) with the supply integral by the trapezoid rule.
    ///
    /// Infallible: 0 for no samples; NaN if a sample's defect is NaN, +∞ if it overflows
    /// (documented outcome).
    ///
    /// # Panics
    /// If a sample state is shorter than the forward path's dimension (programmer error).
    #[track_caller]
    pub fn passivity_defect(&self, samples: &[(f64, Vec<f64>)]) -> f64 {
        let n = self.g.dim();
        let Some((_, x0)) = samples.first() else {
            return 0.0;
        };
        let s0 = self.g.storage(&x0[..n]);
        let supply = |x: &[f64]| self.input(x) * self.g.output(&x[..n]);
        let mut w = 0.0;
        let mut worst = f64::NEG_INFINITY;
        let mut prev = (samples[0].0, supply(x0));
        for (t, x) in samples {
            let cur = supply(x);
            w += 0.5 * (t - prev.0) * (cur + prev.1);
            prev = (*t, cur);
            let d = self.g.storage(&x[..n]) - s0 - w;
            if d.is_nan() {
                // `f64::max` would skip it and report a passive-looking defect
                return f64::NAN;
            }
            worst = worst.max(d);
        }
        worst
    }
}

impl Autonomous for LurieOscillator {
    fn dim(&self) -> usize {
        self.g.dim() + usize::from(self.adaptation.is_some())
    }
    fn rhs(&self, s: &[f64], ds: &mut [f64]) {
        let n = self.g.dim();
        let u = self.input(s);
        for i in 0..n {
            let mut v = self.g.b[i] * u;
            for j in 0..n {
                v += self.g.a[(i, j)] * s[j];
            }
            ds[i] = v;
        }
        if let Some(a) = self.adaptation {
            ds[n] = (self.g.output(&s[..n]) - s[n]) / a.tau;
        }
    }
    fn jacobian(&self, s: &[f64], jac: &mut DMatrix<f64>) {
        let n = self.g.dim();
        let y = self.g.output(&s[..n]);
        let du_dy = -(self.phi(y).1 - self.k);
        jac.fill(0.0);
        for i in 0..n {
            for j in 0..n {
                jac[(i, j)] = self.g.a[(i, j)] + self.g.b[i] * du_dy * self.g.c[j];
            }
        }
        if let Some(a) = self.adaptation {
            for i in 0..n {
                jac[(i, n)] = -self.g.b[i] * a.gain;
                jac[(n, i)] = self.g.c[i] / a.tau;
            }
            jac[(n, n)] = -1.0 / a.tau;
        }
    }
}
