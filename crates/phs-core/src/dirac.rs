//! Constant Dirac structures on finite-dimensional port spaces (report §3.2, §4.1).
//!
//! A Dirac structure on the port space `V × V*` (dim `V` = `n`, all ports stacked)
//! is an `n`-dimensional subspace on which `⟨e|f⟩ = 0`. Two representations:
//!
//! ```text
//! kernel:  D = { (f, e) : F f + E e = 0 },  E Fᵀ + F Eᵀ = 0,  rank [F E] = n
//! hybrid:  y = S x,  S = −Sᵀ,  x_i ∈ {f_i, e_i} chosen per port ("causality"),
//!          y_i the conjugate variable                       (report 3.15 / 4.4)
//! ```
//!
//! **Sign convention.** Every port's power `⟨e_i|f_i⟩` is counted positive *into*
//! the structure (all bonds point inwards), so power continuity is `Σ_i ⟨e_i|f_i⟩ = 0`.
//! Bonds drawn outwards are handled with [`Orientation::Out`], which flips the flow.
//!
//! Elements (0-/1-junctions, TF/MTF, GY) are constructors of [`DiracStructure`];
//! [`DiracStructure::compose`] interconnects two structures over shared ports and
//! returns a Dirac structure (Cervera, van der Schaft & Baños, *Interconnection of
//! port-Hamiltonian systems and composition of Dirac structures*, Automatica 43, 2007).
//! A *modulated* element (MTF with a ratio that depends on a signal or state) is a
//! [`Mtf`]: a family of Dirac structures evaluated at a modulation value.

use nalgebra::{DMatrix, DVector};

use crate::linalg::{self, Scaling};
use crate::matrix::SkewSymmetric;
use crate::port::{Effort, Flow, Orientation};
use crate::{Error, Result};

/// Relative tolerance of the structural checks (`E Fᵀ + F Eᵀ = 0`, ranks).
///
/// Kernel matrices come from products of user matrices; anything above a few
/// hundred ulps of their scale is a modelling error, not round-off.
pub const DIRAC_RTOL: f64 = 1e-10;

/// A named port of dimension `dim` (a multi-bond when `dim > 1`).
#[derive(Debug, Clone, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Port {
    /// Unique name within a structure.
    pub name: String,
    /// Number of scalar flow (and effort) components.
    pub dim: usize,
}

impl Port {
    /// A port `name` of dimension `dim`.
    pub fn new(name: impl Into<String>, dim: usize) -> Self {
        Self {
            name: name.into(),
            dim,
        }
    }
}

/// Which variable of a port is the *input* of the hybrid representation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Causality {
    /// The effort is imposed (input); the flow is the output (e.g. the storage
    /// port of (4.4): `e_S → f_S`).
    EffortIn,
    /// The flow is imposed (input); the effort is the output (e.g. the control
    /// and interaction ports of (4.4)).
    FlowIn,
}

/// A constant Dirac structure in kernel representation over named ports.
///
/// # Examples
/// The structure (4.4) of a VSA with one spring, one motor and the output,
/// `f_S = A f_C + B f_I`, `e_C = −Aᵀ e_S`, `e_I = −Bᵀ e_S`:
/// ```
/// use nalgebra::DMatrix;
/// use phs_core::{Causality, DiracStructure, Port, SkewSymmetric};
/// let (a, b) = (0.7, -1.3);
/// let d = SkewSymmetric::new(DMatrix::from_row_slice(3, 3, &[
///     0.0, a, b,
///     -a, 0.0, 0.0,
///     -b, 0.0, 0.0,
/// ])).unwrap();
/// let ports = vec![Port::new("S", 1), Port::new("C", 1), Port::new("I", 1)];
/// let causality = [Causality::EffortIn, Causality::FlowIn, Causality::FlowIn];
/// let dirac = DiracStructure::from_hybrid(ports, &causality, &d).unwrap();
/// assert!(dirac.max_power_residual(100, 7) < 1e-14);
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "DiracStructureRepr")
)]
pub struct DiracStructure {
    ports: Vec<Port>,
    /// `n × n` flow coefficients.
    f: DMatrix<f64>,
    /// `n × n` effort coefficients.
    e: DMatrix<f64>,
}

/// The serialised fields of a [`DiracStructure`], checked (and re-orthonormalised) by
/// [`DiracStructure::from_kernel`] on deserialisation: the result spans the same subspace
/// ([`DiracStructure::same_subspace`]), its matrices may differ by round-off.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct DiracStructureRepr {
    ports: Vec<Port>,
    f: DMatrix<f64>,
    e: DMatrix<f64>,
}

#[cfg(feature = "serde")]
impl TryFrom<DiracStructureRepr> for DiracStructure {
    type Error = Error;
    fn try_from(r: DiracStructureRepr) -> Result<Self> {
        Self::from_kernel(r.ports, r.f, r.e)
    }
}

fn check_finite_matrix(name: &'static str, m: &DMatrix<f64>) -> Result<()> {
    match m.iter().find(|v| !v.is_finite()) {
        Some(&value) => Err(Error::NonFinite { name, value }),
        None => Ok(()),
    }
}

fn check_ports(ports: &[Port]) -> Result<usize> {
    for (i, p) in ports.iter().enumerate() {
        if ports[..i].iter().any(|q| q.name == p.name) {
            return Err(Error::Port {
                name: p.name.clone(),
                problem: "used twice",
            });
        }
        if p.dim == 0 {
            return Err(Error::Port {
                name: p.name.clone(),
                problem: "has dimension 0",
            });
        }
    }
    let n = ports.iter().map(|p| p.dim).sum();
    if n == 0 {
        // The trivial structure {0} on an empty port space: nothing to represent, and the
        // SVD of an empty matrix is undefined. A composition that pairs every port ends here.
        return Err(Error::Port {
            name: String::new(),
            problem: "no ports: a Dirac structure needs at least one port",
        });
    }
    Ok(n)
}

/// Singular values and `Vᵀ` of `m / max(1, max|m_ij|)` padded with zero rows to at least
/// square (so that the SVD returns the full right basis), by [`linalg::svd`] with
/// [`Scaling::UnitMax`]: the division keeps every intermediate finite for entries up to
/// `f64::MAX`, and leaves the rank decisions of the callers unchanged: the largest singular
/// value is at least the largest entry, so the relative tolerance `DIRAC_RTOL · max(σ_max, 1)`
/// scales exactly with the matrix when `max|m_ij| > 1`.
///
/// # Errors
/// [`Error::NoConvergence`] if the bounded SVD does not converge.
fn padded_svd(m: &DMatrix<f64>) -> Result<(DVector<f64>, DMatrix<f64>, usize)> {
    let cols = m.ncols();
    let rows = m.nrows().max(cols);
    let mut padded = DMatrix::zeros(rows, cols);
    padded.view_mut((0, 0), (m.nrows(), cols)).copy_from(m);
    let svd = linalg::svd(&padded, false, true, Scaling::UnitMax)?.value;
    let v_t = svd.v_t.expect("requested V");
    Ok((svd.singular_values, v_t, rows))
}

/// Orthonormal basis (as rows) of the row space of `m`, and its numerical rank.
fn row_space(m: &DMatrix<f64>) -> Result<(DMatrix<f64>, usize)> {
    let cols = m.ncols();
    let (sv, v_t, size) = padded_svd(m)?;
    let tol = DIRAC_RTOL * sv.max().max(1.0) * (size as f64);
    let mut idx: Vec<usize> = (0..sv.len()).filter(|&i| sv[i] > tol).collect();
    idx.sort_by(|&a, &b| sv[b].total_cmp(&sv[a]));
    let mut out = DMatrix::zeros(idx.len(), cols);
    for (r, &i) in idx.iter().enumerate() {
        out.row_mut(r).copy_from(&v_t.row(i));
    }
    Ok((out, idx.len()))
}

/// Orthonormal basis (as columns) of the null space of `m`.
fn null_space(m: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let cols = m.ncols();
    let (sv, v_t, size) = padded_svd(m)?;
    let tol = DIRAC_RTOL * sv.max().max(1.0) * (size as f64);
    let idx: Vec<usize> = (0..sv.len()).filter(|&i| sv[i] <= tol).collect();
    let mut out = DMatrix::zeros(cols, idx.len());
    for (c, &i) in idx.iter().enumerate() {
        out.column_mut(c).copy_from(&v_t.row(i).transpose());
    }
    Ok(out)
}

impl DiracStructure {
    /// Build from a kernel representation `F f + E e = 0`.
    ///
    /// `F` and `E` have `n` columns (`n` = total port dimension) and at least `n`
    /// rows; they are reduced to an orthonormal `n`-row representation.
    ///
    /// # Errors
    /// [`Error::Port`] for duplicate or zero-dimensional ports or no ports at all,
    /// [`Error::DimensionMismatch`],
    /// [`Error::NonFinite`], [`Error::NotPowerConserving`] when
    /// `E Fᵀ + F Eᵀ ≠ 0`, [`Error::RankDeficient`] when `rank [F E] ≠ n`.
    pub fn from_kernel(ports: Vec<Port>, f: DMatrix<f64>, e: DMatrix<f64>) -> Result<Self> {
        let n = check_ports(&ports)?;
        for (name, m) in [("F", &f), ("E", &e)] {
            check_finite_matrix(name, m)?;
            if m.ncols() != n {
                return Err(Error::DimensionMismatch {
                    name,
                    expected: n,
                    got: m.ncols(),
                });
            }
        }
        if e.nrows() != f.nrows() {
            return Err(Error::DimensionMismatch {
                name: "rows of E",
                expected: f.nrows(),
                got: e.nrows(),
            });
        }
        let mut fe = DMatrix::zeros(f.nrows(), 2 * n);
        fe.view_mut((0, 0), (f.nrows(), n)).copy_from(&f);
        fe.view_mut((0, n), (f.nrows(), n)).copy_from(&e);
        let (basis, rank) = row_space(&fe)?;
        if rank != n {
            return Err(Error::RankDeficient { rank, expected: n });
        }
        let f_red = basis.columns(0, n).into_owned();
        let e_red = basis.columns(n, n).into_owned();
        let defect = (&e_red * f_red.transpose() + &f_red * e_red.transpose()).amax();
        if defect > DIRAC_RTOL * (n as f64) {
            return Err(Error::NotPowerConserving { max_defect: defect });
        }
        Ok(Self {
            ports,
            f: f_red,
            e: e_red,
        })
    }

    /// Build from the hybrid (skew-symmetric matrix) representation `y = S x`
    /// of (3.15)/(4.4), where for port `i` the input `x_i` is its effort
    /// ([`Causality::EffortIn`]) or its flow ([`Causality::FlowIn`]).
    ///
    /// # Errors
    /// As [`DiracStructure::from_kernel`], and [`Error::DimensionMismatch`] when
    /// `S` or `causality` do not match the ports.
    pub fn from_hybrid(
        ports: Vec<Port>,
        causality: &[Causality],
        s: &SkewSymmetric,
    ) -> Result<Self> {
        let n = check_ports(&ports)?;
        if causality.len() != ports.len() {
            return Err(Error::DimensionMismatch {
                name: "causality",
                expected: ports.len(),
                got: causality.len(),
            });
        }
        if s.dim() != n {
            return Err(Error::DimensionMismatch {
                name: "S",
                expected: n,
                got: s.dim(),
            });
        }
        let flags = expand_causality(&ports, causality);
        // Row k: y_k − Σ_j S_kj x_j = 0.
        let mut f = DMatrix::zeros(n, n);
        let mut e = DMatrix::zeros(n, n);
        for k in 0..n {
            // output of component k
            match flags[k] {
                Causality::EffortIn => f[(k, k)] += 1.0,
                Causality::FlowIn => e[(k, k)] += 1.0,
            }
            for j in 0..n {
                let sk = s.as_matrix()[(k, j)];
                match flags[j] {
                    Causality::EffortIn => e[(k, j)] -= sk,
                    Causality::FlowIn => f[(k, j)] -= sk,
                }
            }
        }
        Self::from_kernel(ports, f, e)
    }

    /// The hybrid representation `y = S x` for a given causality assignment.
    ///
    /// # Errors
    /// [`Error::CausalityNotAdmissible`] when the structure cannot be written in
    /// that causality (e.g. imposing both efforts of a 0-junction);
    /// [`Error::DimensionMismatch`] when `causality` does not match the ports.
    pub fn to_hybrid(&self, causality: &[Causality]) -> Result<SkewSymmetric> {
        if causality.len() != self.ports.len() {
            return Err(Error::DimensionMismatch {
                name: "causality",
                expected: self.ports.len(),
                got: causality.len(),
            });
        }
        let n = self.dim();
        let flags = expand_causality(&self.ports, causality);
        // Columns of the kernel matrix for outputs (M_y) and inputs (M_x).
        let mut my = DMatrix::zeros(n, n);
        let mut mx = DMatrix::zeros(n, n);
        for j in 0..n {
            let (out_col, in_col) = match flags[j] {
                Causality::EffortIn => (self.f.column(j), self.e.column(j)),
                Causality::FlowIn => (self.e.column(j), self.f.column(j)),
            };
            my.column_mut(j).copy_from(&out_col);
            mx.column_mut(j).copy_from(&in_col);
        }
        // singular values of M_y / max(1, max|M_y|): the rank tolerance below is relative to
        // max(σ_max, 1), the same decision as on M_y itself (see `padded_svd`)
        let sv = linalg::svd(&my, false, false, Scaling::UnitMax)?
            .value
            .singular_values;
        let tol = DIRAC_RTOL * sv.max().max(1.0) * n as f64;
        let rank = sv.iter().filter(|&&s| s > tol).count();
        if rank < n {
            return Err(Error::CausalityNotAdmissible { rank, expected: n });
        }
        let lu = my.lu();
        let s = lu
            .solve(&(-mx))
            .ok_or(Error::CausalityNotAdmissible { rank, expected: n })?;
        SkewSymmetric::skew_part(&s)
    }

    /// The ports, in the order their variables are stacked.
    pub fn ports(&self) -> &[Port] {
        &self.ports
    }

    /// Total port dimension `n`.
    pub fn dim(&self) -> usize {
        self.f.nrows()
    }

    /// The flow coefficient matrix `F` of the (orthonormalised) kernel representation.
    pub fn flow_matrix(&self) -> &DMatrix<f64> {
        &self.f
    }

    /// The effort coefficient matrix `E` of the (orthonormalised) kernel representation.
    pub fn effort_matrix(&self) -> &DMatrix<f64> {
        &self.e
    }

    /// Offset of port `name` in the stacked vectors.
    ///
    /// # Errors
    /// [`Error::Port`] if there is no such port.
    pub fn port_offset(&self, name: &str) -> Result<(usize, usize)> {
        let mut off = 0;
        for p in &self.ports {
            if p.name == name {
                return Ok((off, p.dim));
            }
            off += p.dim;
        }
        Err(Error::Port {
            name: name.to_string(),
            problem: "not found",
        })
    }

    /// `‖F f + E e‖`: how far `(f, e)` is from the structure (0 for members).
    #[track_caller]
    pub fn constraint_residual(&self, f: &Flow, e: &Effort) -> f64 {
        assert_eq!(f.dim(), self.dim(), "stacked flow");
        assert_eq!(e.dim(), self.dim(), "stacked effort");
        (&self.f * &f.0 + &self.e * &e.0).norm()
    }

    /// A basis of the structure as a subspace of `V × V*`: the columns of the
    /// returned `2n × n` matrix are elements `(f; e)`.
    pub fn basis(&self) -> DMatrix<f64> {
        let n = self.dim();
        let mut fe = DMatrix::zeros(n, 2 * n);
        fe.view_mut((0, 0), (n, n)).copy_from(&self.f);
        fe.view_mut((0, n), (n, n)).copy_from(&self.e);
        // `[F E]` has orthonormal rows (every constructor reduces it so): all its singular
        // values are 1 and the bounded SVD converges in one sweep.
        null_space(&fe).expect("SVD of a matrix with orthonormal rows converges")
    }

    /// Sample `samples` random elements (coefficients uniform in `[−1, 1)` on the basis, drawn
    /// by [`crate::rng::SeededRng`] from `seed`: deterministic) and return the
    /// largest normalised power residual `|⟨e|f⟩| / ‖(f, e)‖²`. For a Dirac
    /// structure this is round-off (~1e-16). (Normalising by `‖f‖ ‖e‖` instead
    /// would blow up round-off for elements whose flow is zero, such as pure
    /// effort elements of a 0-junction.)
    pub fn max_power_residual(&self, samples: usize, seed: u64) -> f64 {
        let n = self.dim();
        let basis = self.basis();
        let mut rng = crate::rng::SeededRng::new(seed);
        let mut worst = 0.0_f64;
        for _ in 0..samples {
            let c = DVector::from_fn(basis.ncols(), |_, _| rng.symmetric());
            let z = &basis * c;
            let f = z.rows(0, n);
            let e = z.rows(n, n);
            let denom = z.norm_squared().max(f64::MIN_POSITIVE);
            worst = worst.max(e.dot(&f).abs() / denom);
        }
        worst
    }

    /// Whether two structures on the same ports are the same subspace
    /// (`rank [F₁ E₁; F₂ E₂] = n`).
    pub fn same_subspace(&self, other: &Self) -> bool {
        if self.ports != other.ports {
            return false;
        }
        let n = self.dim();
        let mut m = DMatrix::zeros(2 * n, 2 * n);
        m.view_mut((0, 0), (n, n)).copy_from(&self.f);
        m.view_mut((0, n), (n, n)).copy_from(&self.e);
        m.view_mut((n, 0), (n, n)).copy_from(&other.f);
        m.view_mut((n, n), (n, n)).copy_from(&other.e);
        row_space(&m).is_ok_and(|(_, rank)| rank == n)
    }

    /// Rename a port (e.g. before composing two copies of one element).
    ///
    /// # Errors
    /// [`Error::Port`] if `from` is absent or `to` already exists.
    pub fn rename_port(mut self, from: &str, to: &str) -> Result<Self> {
        if self.ports.iter().any(|p| p.name == to) {
            return Err(Error::Port {
                name: to.to_string(),
                problem: "used twice",
            });
        }
        let p = self
            .ports
            .iter_mut()
            .find(|p| p.name == from)
            .ok_or(Error::Port {
                name: from.to_string(),
                problem: "not found",
            })?;
        p.name = to.to_string();
        Ok(self)
    }

    /// Interconnect `self` and `other` over pairs of ports `(a, b)` by the
    /// power-conserving connection `f_a = −f_b`, `e_a = e_b` (what leaves one
    /// structure enters the other). The result has the remaining ports of `self`
    /// followed by the remaining ports of `other`, and is again a Dirac structure.
    ///
    /// The internal variables are eliminated by projecting onto the left null
    /// space of their coefficient block.
    ///
    /// # Errors
    /// [`Error::Port`] for unknown or repeated port names, [`Error::DimensionMismatch`]
    /// when paired ports have different dimensions, [`Error::Port`] ("no ports") when every
    /// port is paired (a closed interconnection has no port left to represent), and the
    /// errors of [`DiracStructure::from_kernel`] (which do not occur for valid inputs).
    pub fn compose(&self, other: &Self, pairs: &[(&str, &str)]) -> Result<Self> {
        let mut ia = Vec::new();
        let mut ib = Vec::new();
        for &(a, b) in pairs {
            let (oa, da) = self.port_offset(a)?;
            let (ob, db) = other.port_offset(b)?;
            if da != db {
                return Err(Error::DimensionMismatch {
                    name: "paired port",
                    expected: da,
                    got: db,
                });
            }
            if ia.iter().any(|&(o, _)| o == oa) || ib.iter().any(|&(o, _)| o == ob) {
                return Err(Error::Port {
                    name: format!("{a}/{b}"),
                    problem: "paired twice",
                });
            }
            ia.push((oa, da));
            ib.push((ob, db));
        }
        let internal_a: Vec<usize> = ia.iter().flat_map(|&(o, d)| o..o + d).collect();
        let internal_b: Vec<usize> = ib.iter().flat_map(|&(o, d)| o..o + d).collect();
        let k = internal_a.len();
        let (na, nb) = (self.dim(), other.dim());
        let ext_a: Vec<usize> = (0..na).filter(|i| !internal_a.contains(i)).collect();
        let ext_b: Vec<usize> = (0..nb).filter(|i| !internal_b.contains(i)).collect();
        let ne = ext_a.len() + ext_b.len();
        let rows = na + nb;
        // Unknowns: [f_ext (ne), e_ext (ne)] and [f_int (k), e_int (k)] with
        // f_b = −f_int, e_b = e_int.
        let mut m_ext = DMatrix::zeros(rows, 2 * ne);
        let mut m_int = DMatrix::zeros(rows, 2 * k);
        for r in 0..na {
            for (c, &j) in ext_a.iter().enumerate() {
                m_ext[(r, c)] = self.f[(r, j)];
                m_ext[(r, ne + c)] = self.e[(r, j)];
            }
            for (c, &j) in internal_a.iter().enumerate() {
                m_int[(r, c)] = self.f[(r, j)];
                m_int[(r, k + c)] = self.e[(r, j)];
            }
        }
        for r in 0..nb {
            for (c, &j) in ext_b.iter().enumerate() {
                m_ext[(na + r, ext_a.len() + c)] = other.f[(r, j)];
                m_ext[(na + r, ne + ext_a.len() + c)] = other.e[(r, j)];
            }
            for (c, &j) in internal_b.iter().enumerate() {
                m_int[(na + r, c)] = -other.f[(r, j)];
                m_int[(na + r, k + c)] = other.e[(r, j)];
            }
        }
        // Left null space of m_int: null space of its transpose.
        let left = null_space(&m_int.transpose())?.transpose();
        let kernel = left * m_ext;
        let f = kernel.columns(0, ne).into_owned();
        let e = kernel.columns(ne, ne).into_owned();
        let names_a: Vec<&str> = pairs.iter().map(|p| p.0).collect();
        let names_b: Vec<&str> = pairs.iter().map(|p| p.1).collect();
        let ports: Vec<Port> = self
            .ports
            .iter()
            .filter(|p| !names_a.contains(&p.name.as_str()))
            .chain(
                other
                    .ports
                    .iter()
                    .filter(|p| !names_b.contains(&p.name.as_str())),
            )
            .cloned()
            .collect();
        Self::from_kernel(ports, f, e)
    }

    /// Reorder the ports (and their variables) to `order`.
    ///
    /// # Errors
    /// [`Error::Port`] when `order` is not a permutation of the port names.
    pub fn reorder(&self, order: &[&str]) -> Result<Self> {
        if order.len() != self.ports.len() {
            return Err(Error::DimensionMismatch {
                name: "port order",
                expected: self.ports.len(),
                got: order.len(),
            });
        }
        let n = self.dim();
        let mut cols = Vec::with_capacity(n);
        let mut ports = Vec::with_capacity(order.len());
        for name in order {
            let (o, d) = self.port_offset(name)?;
            cols.extend(o..o + d);
            ports.push(Port::new(*name, d));
        }
        let f = DMatrix::from_fn(n, n, |r, c| self.f[(r, cols[c])]);
        let e = DMatrix::from_fn(n, n, |r, c| self.e[(r, cols[c])]);
        Self::from_kernel(ports, f, e)
    }

    // ----- elements -------------------------------------------------------

    /// A 0-junction (common effort, 4.2) joining ports of dimension `dim` with
    /// the given bond orientations: `e_1 = … = e_N`, `Σ s_i f_i = 0`.
    ///
    /// # Errors
    /// [`Error::Port`] when fewer than two names or duplicate names are given.
    pub fn zero_junction(names: &[(&str, Orientation)], dim: usize) -> Result<Self> {
        junction(names, dim, true)
    }

    /// A 1-junction (common flow, 4.1) joining ports of dimension `dim` with the
    /// given bond orientations: `f_1 = … = f_N` (bond flows), `Σ s_i e_i = 0`.
    ///
    /// # Errors
    /// [`Error::Port`] when fewer than two names or duplicate names are given.
    pub fn one_junction(names: &[(&str, Orientation)], dim: usize) -> Result<Self> {
        junction(names, dim, false)
    }

    /// A transformer (TF, 4.1) with ratio `α` (`p × q` matrix) between port
    /// `input` (dim `p`) and port `output` (dim `q`), the output bond pointing
    /// out of the element as in the report:
    ///
    /// ```text
    /// f_in = α f_out,   e_out = αᵀ e_in      (bond flows; f_out = −f₂ in the power-in convention)
    /// ```
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite ratio; [`Error::Port`] for equal names.
    pub fn transformer(input: &str, output: &str, alpha: &DMatrix<f64>) -> Result<Self> {
        check_finite_matrix("alpha", alpha)?;
        let (p, q) = alpha.shape();
        let n = p + q;
        // Rows 0..p:  f_in + α f₂ = 0  (f₂ = −f_out)
        // Rows p..n:  e₂ − αᵀ e_in = 0
        let mut f = DMatrix::zeros(n, n);
        let mut e = DMatrix::zeros(n, n);
        for i in 0..p {
            f[(i, i)] = 1.0;
            for j in 0..q {
                f[(i, p + j)] = alpha[(i, j)];
            }
        }
        for j in 0..q {
            e[(p + j, p + j)] = 1.0;
            for i in 0..p {
                e[(p + j, i)] = -alpha[(i, j)];
            }
        }
        Self::from_kernel(vec![Port::new(input, p), Port::new(output, q)], f, e)
    }

    /// A gyrator (GY) with scalar ratio `r` between two 1-dimensional ports:
    /// `e_in = r f_out`, `e_out = r f_in` (bond flows, output bond outwards).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite ratio; [`Error::Port`] for equal names.
    pub fn gyrator(input: &str, output: &str, r: f64) -> Result<Self> {
        crate::ensure_finite("gyrator ratio", r)?;
        // Power-in variables (f1, e1), (f2, e2) with f2 = −f_out:
        // e1 + r f2 = 0 ; e2 − r f1 = 0 → e1 f1 + e2 f2 = −r f2 f1 + r f1 f2 = 0.
        let f = DMatrix::from_row_slice(2, 2, &[0.0, r, -r, 0.0]);
        let e = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 1.0]);
        Self::from_kernel(vec![Port::new(input, 1), Port::new(output, 1)], f, e)
    }
}

/// The Dirac structure (4.4) of a variable stiffness actuator in its hybrid form:
///
/// ```text
/// [f_S]   [  0   A  B ] [e_S]
/// [e_C] = [ −Aᵀ  0  0 ] [f_C]      ports S (dim m), C (dim n), I (dim 1 or more),
/// [e_I]   [ −Bᵀ  0  0 ] [f_I]      all powers counted into the structure
/// ```
///
/// `A` is `m × n` (∂λ/∂q) and `B` is `m × k` (∂λ/∂r), evaluated at one
/// configuration `(q, r)`.
///
/// # Errors
/// [`Error::DimensionMismatch`] when `A` and `B` have different row counts,
/// [`Error::NonFinite`] for non-finite entries.
pub fn vsa_hybrid(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<DiracStructure> {
    let (m, n) = a.shape();
    if b.nrows() != m {
        return Err(Error::DimensionMismatch {
            name: "rows of B",
            expected: m,
            got: b.nrows(),
        });
    }
    check_finite_matrix("A", a)?;
    check_finite_matrix("B", b)?;
    let k = b.ncols();
    let dim = m + n + k;
    let mut d = DMatrix::zeros(dim, dim);
    d.view_mut((0, m), (m, n)).copy_from(a);
    d.view_mut((0, m + n), (m, k)).copy_from(b);
    d.view_mut((m, 0), (n, m)).copy_from(&(-a.transpose()));
    d.view_mut((m + n, 0), (k, m)).copy_from(&(-b.transpose()));
    let s = SkewSymmetric::new(d)?;
    DiracStructure::from_hybrid(
        vec![Port::new("S", m), Port::new("C", n), Port::new("I", k)],
        &[Causality::EffortIn, Causality::FlowIn, Causality::FlowIn],
        &s,
    )
}

/// The same structure assembled from elements as in Figure 4.2 of the report:
/// `MTF: A` between the control port `C` and an internal bond `C̄`, `MTF: B`
/// between the output port `I` and `Ī`, a 0-junction joining `C̄`, `Ī` and `S̄`
/// (common effort ē), and a two-port 1-junction between `S̄` and the spring
/// port `S` (`f_S = f̄_S`, `e_S = −ē_S`).
///
/// The result has ports `C`, `I`, `S` in this order (use
/// [`DiracStructure::reorder`] to compare with [`vsa_hybrid`]).
///
/// # Errors
/// As [`vsa_hybrid`].
pub fn vsa_from_elements(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<DiracStructure> {
    let m = a.nrows();
    if b.nrows() != m {
        return Err(Error::DimensionMismatch {
            name: "rows of B",
            expected: m,
            got: b.nrows(),
        });
    }
    let mtf_a = DiracStructure::transformer("Cbar", "C", a)?;
    let mtf_b = DiracStructure::transformer("Ibar", "I", b)?;
    let zero = DiracStructure::zero_junction(
        &[
            ("Cbar0", Orientation::In),
            ("Ibar0", Orientation::In),
            ("Sbar0", Orientation::In),
        ],
        m,
    )?;
    let one =
        DiracStructure::one_junction(&[("Sbar1", Orientation::In), ("S", Orientation::In)], m)?;
    let left = mtf_a.compose(&zero, &[("Cbar", "Cbar0")])?;
    let left = mtf_b.compose(&left, &[("Ibar", "Ibar0")])?;
    let all = left.compose(&one, &[("Sbar0", "Sbar1")])?;
    all.reorder(&["C", "I", "S"])
}

fn expand_causality(ports: &[Port], causality: &[Causality]) -> Vec<Causality> {
    ports
        .iter()
        .zip(causality)
        .flat_map(|(p, &c)| std::iter::repeat_n(c, p.dim))
        .collect()
}

fn junction(
    names: &[(&str, Orientation)],
    dim: usize,
    common_effort: bool,
) -> Result<DiracStructure> {
    if names.len() < 2 {
        return Err(Error::Port {
            name: names.first().map(|n| n.0.to_string()).unwrap_or_default(),
            problem: "a junction needs at least two ports",
        });
    }
    let ports: Vec<Port> = names.iter().map(|(n, _)| Port::new(*n, dim)).collect();
    let nb = names.len();
    let n = nb * dim;
    // Bond variables: common variable equal on all bonds, the conjugate ones sum
    // with orientation signs. In power-in variables the bond flow is s_i f̃_i.
    let mut f = DMatrix::zeros(n, n);
    let mut e = DMatrix::zeros(n, n);
    let sign: Vec<f64> = names.iter().map(|(_, o)| o.sign()).collect();
    for c in 0..dim {
        // (nb − 1) equalities
        for i in 1..nb {
            let row = (i - 1) * dim + c;
            if common_effort {
                e[(row, c)] = 1.0;
                e[(row, i * dim + c)] = -1.0;
            } else {
                // bond flows equal: s_0 f̃_0 = s_i f̃_i
                f[(row, c)] = sign[0];
                f[(row, i * dim + c)] = -sign[i];
            }
        }
        // one sum
        let row = (nb - 1) * dim + c;
        for i in 0..nb {
            if common_effort {
                // Σ s_i (bond flow) = Σ s_i s_i f̃_i = Σ f̃_i
                f[(row, i * dim + c)] = 1.0;
            } else {
                e[(row, i * dim + c)] = sign[i];
            }
        }
    }
    // For the 0-junction the bond flows are s_i f̃_i and the sum is Σ s_i·(bond flow)
    // = Σ f̃_i: power-in convention makes orientation irrelevant for the sum. For the
    // 1-junction the efforts carry the orientation sign, equal bond flows carry it too.
    DiracStructure::from_kernel(ports, f, e)
}

/// A modulated transformer (MTF): a transformer whose ratio `α(m)` depends on a
/// modulation value `m` (a signal or a state, e.g. the VSA configuration `(q, r)`).
/// Evaluating it at `m` gives the (constant) Dirac structure of that instant; a
/// modulated Dirac structure is power continuous at every `m`.
///
/// # Examples
/// ```
/// use nalgebra::{DMatrix, DVector};
/// use phs_core::Mtf;
/// // the variable-stiffness port of Figure 3.4: f_spring = n(m) f_port
/// let mtf = Mtf::new("spring", "port", |m: &DVector<f64>| DMatrix::from_element(1, 1, m[0]));
/// let d = mtf.at(&DVector::from_vec(vec![2.5])).unwrap();
/// assert!(d.max_power_residual(50, 1) < 1e-14);
/// ```
pub struct Mtf<R> {
    input: String,
    output: String,
    ratio: R,
}

impl<R: Fn(&DVector<f64>) -> DMatrix<f64>> Mtf<R> {
    /// An MTF between `input` and `output` with ratio function `ratio`.
    pub fn new(input: &str, output: &str, ratio: R) -> Self {
        Self {
            input: input.to_string(),
            output: output.to_string(),
            ratio,
        }
    }

    /// The ratio `α(m)`.
    pub fn ratio(&self, modulation: &DVector<f64>) -> DMatrix<f64> {
        (self.ratio)(modulation)
    }

    /// The Dirac structure at modulation `m`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] when the ratio is not finite at `m`.
    pub fn at(&self, modulation: &DVector<f64>) -> Result<DiracStructure> {
        DiracStructure::transformer(&self.input, &self.output, &self.ratio(modulation))
    }
}

impl<R> std::fmt::Debug for Mtf<R> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Mtf")
            .field("input", &self.input)
            .field("output", &self.output)
            .finish_non_exhaustive()
    }
}
