//! Quadratures and variational equations of a compliant stride, integrated step by step on the
//! accepted steps of the forward solution.
//!
//! On each accepted step `[t₀, t₀ + h]` (truncated at an event) the forward solution's dense
//! output is evaluated at the three Radau IIA nodes `c = ((4 − √6)/10, (4 + √6)/10, 1)`. For
//! the Radau5 integrator these are its stage values (its dense output is the collocation
//! polynomial through them), so
//!
//! ```text
//! ledger     Q(t₀ + h) = Q(t₀) + h Σ_k b_k g(y(t₀ + c_k h))          b = ((16 − √6)/36, (16 + √6)/36, 1/9)
//! variations Φ(t₀ + h) = Φ(t₀) + Z₃,   Z_i = h Σ_j a_ij A_j (Φ(t₀) + Z_j),   A_j = ∂f/∂y (y(t₀ + c_j h))
//! ```
//!
//! are exactly what Radau IIA would produce for the quadratures `Q̇ = g(y)` and the
//! variational equations `Φ̇ = A(t) Φ` appended to the state (the collocation method applied
//! to the augmented system; the quadratures and the variations do not feed back into `y`), at
//! the cost of one 3n × 3n linear solve per step instead of an (n + n² + 4)-dimensional
//! implicit solve. With Dopri5 the nodes are points of its 4th-order dense output and the rule
//! is a 5th-order quadrature.
//!
//! At an event `g(y) = 0` with reset `y⁺ = R(y⁻)` and a change of vector field `f⁻ → f⁺` the
//! variations jump by the saltation matrix (Aizerman & Gantmacher 1958; Müller 1995)
//!
//! ```text
//! S = DR + (f⁺ − DR f⁻) ∇gᵀ / (∇g · f⁻),          Φ ← S Φ
//! ```
//!
//! and at the section (the end of the stride, no reset) `Φ ← (I − f ∇gᵀ/(∇g · f)) Φ`.

use nalgebra::DMatrix;

use super::dynamics::{NLEDGER, NY_MAX};
use crate::error::{Error, Result};
use phs_core::ode::Stepper;

const SQ6: f64 = 2.449_489_742_783_178;
/// Radau IIA nodes.
const C: [f64; 3] = [(4.0 - SQ6) / 10.0, (4.0 + SQ6) / 10.0, 1.0];
/// Radau IIA Butcher matrix (the last row is the weights b).
const A: [[f64; 3]; 3] = [
    [
        (88.0 - 7.0 * SQ6) / 360.0,
        (296.0 - 169.0 * SQ6) / 1800.0,
        (-2.0 + 3.0 * SQ6) / 225.0,
    ],
    [
        (296.0 + 169.0 * SQ6) / 1800.0,
        (88.0 + 7.0 * SQ6) / 360.0,
        (-2.0 - 3.0 * SQ6) / 225.0,
    ],
    [(16.0 - SQ6) / 36.0, (16.0 + SQ6) / 36.0, 1.0 / 9.0],
];

const SQ15: f64 = 3.872_983_346_207_417;
/// Gauss–Legendre nodes (3 stages, order 6): all inside the step.
const C_GAUSS: [f64; 3] = [0.5 - SQ15 / 10.0, 0.5, 0.5 + SQ15 / 10.0];
/// Gauss–Legendre Butcher matrix.
const A_GAUSS: [[f64; 3]; 3] = [
    [
        5.0 / 36.0,
        2.0 / 9.0 - SQ15 / 15.0,
        5.0 / 36.0 - SQ15 / 30.0,
    ],
    [
        5.0 / 36.0 + SQ15 / 24.0,
        2.0 / 9.0,
        5.0 / 36.0 - SQ15 / 24.0,
    ],
    [
        5.0 / 36.0 + SQ15 / 30.0,
        2.0 / 9.0 + SQ15 / 15.0,
        5.0 / 36.0,
    ],
];
/// Gauss–Legendre weights.
const B_GAUSS: [f64; 3] = [5.0 / 18.0, 4.0 / 9.0, 5.0 / 18.0];

/// The forward solution at the three nodes of the last accepted step (or of a part of it).
pub(crate) struct SegmentNodes {
    /// Step length (s); 0 for an empty step.
    pub h: f64,
    y: [[f64; NY_MAX]; 3],
    ny: usize,
    /// Gauss–Legendre nodes (interior) instead of Radau IIA (right end included).
    gauss: bool,
}

impl SegmentNodes {
    pub fn new(ny: usize) -> Self {
        Self {
            h: 0.0,
            y: [[0.0; NY_MAX]; 3],
            ny,
            gauss: false,
        }
    }

    /// Nodes of the step `[last_step_start, t]` just taken by `s`.
    pub fn fill(&mut self, s: &dyn Stepper<Error = crate::Error>) {
        let (t0, t1) = (s.last_step_start(), s.t());
        self.h = t1 - t0;
        self.gauss = false;
        if self.h <= 0.0 {
            return;
        }
        let ny = self.ny;
        for k in 0..2 {
            s.interpolate(t0 + C[k] * self.h, &mut self.y[k][..ny]);
        }
        self.y[2][..ny].copy_from_slice(s.x());
    }

    /// Nodes of the `k`-th of `m` equal parts of the step just taken by `s` (dense output).
    /// With `gauss` (a step that ended on an event, a switching surface of the vector field)
    /// the Gauss–Legendre nodes, all inside the part: the Jacobian at the step's end point
    /// would be taken on the wrong side of the switch (e.g. at a touchdown with the contact
    /// already active and the old tangential anchor, `∂F_t/∂z = −K δ/z_ref ≈ 1e11`).
    pub fn fill_part(
        &mut self,
        s: &dyn Stepper<Error = crate::Error>,
        k: usize,
        m: usize,
        gauss: bool,
    ) {
        let (t0, t1) = (s.last_step_start(), s.t());
        let h = (t1 - t0) / m as f64;
        self.h = h;
        self.gauss = gauss;
        let ny = self.ny;
        let a = t0 + k as f64 * h;
        let nodes = if gauss { C_GAUSS } else { C };
        for j in 0..3 {
            let tj = if !gauss && k + 1 == m && j == 2 {
                t1
            } else {
                a + nodes[j] * h
            };
            s.interpolate(tj.min(t1), &mut self.y[j][..ny]);
        }
    }

    /// `h Σ b_k g(y_k)` (the Radau IIA quadrature on the step).
    pub fn quadrature(&self, g: impl Fn(&[f64]) -> [f64; NLEDGER]) -> [f64; NLEDGER] {
        let mut out = [0.0; NLEDGER];
        for k in 0..3 {
            let v = g(&self.y[k][..self.ny]);
            for (o, vi) in out.iter_mut().zip(v) {
                *o += self.h * A[2][k] * vi;
            }
        }
        out
    }
}

/// Sensitivity of one stride: `Φ = ∂y(T)/∂y(0)` in the integrated (compact) coordinates, the
/// section time's dependence included (`T = T(y₀)`), saltation matrices at every contact event.
///
/// Compact coordinates (`docs/models/compliant-walker-numerics.md`):
/// `y = [x_h, y_h, α_st, α_sw, ẋ_h, ẏ_h, α̇_st, α̇_sw, δ_st, δ_sw]` with rigid legs (10),
/// `y = [x_h, y_h, α_st, α_sw, ℓ_st, ℓ_sw, ẋ_h, ẏ_h, α̇_st, α̇_sw, ℓ̇_st, ℓ̇_sw, δ_st, δ_sw]`
/// with compliant legs (14); the state before the leg swap.
#[derive(Debug, Clone, PartialEq)]
pub struct StrideSensitivity {
    /// `∂y(T)/∂y(0)` (ny × ny).
    pub monodromy: DMatrix<f64>,
    /// Events at which a saltation matrix other than the identity was applied.
    pub saltations: usize,
}

/// Variational equations along a stride.
pub(crate) struct Variational {
    phi: DMatrix<f64>,
    ny: usize,
    jac: [DMatrix<f64>; 3],
    big: DMatrix<f64>,
    rhs: DMatrix<f64>,
    saltations: usize,
}

impl Variational {
    pub fn new(ny: usize) -> Self {
        Self {
            phi: DMatrix::identity(ny, ny),
            ny,
            jac: std::array::from_fn(|_| DMatrix::zeros(ny, ny)),
            big: DMatrix::zeros(3 * ny, 3 * ny),
            rhs: DMatrix::zeros(3 * ny, ny),
            saltations: 0,
        }
    }

    /// Collocation step on `nodes`; `jacobian(y, A)` writes `∂f/∂y` at `y` into `A`.
    ///
    /// # Errors
    /// [`Error::Singular`] if the 3n × 3n collocation matrix is singular.
    pub fn step(
        &mut self,
        nodes: &SegmentNodes,
        jacobian: impl Fn(&[f64], &mut DMatrix<f64>),
    ) -> Result<()> {
        let (n, h) = (self.ny, nodes.h);
        for k in 0..3 {
            jacobian(&nodes.y[k][..n], &mut self.jac[k]);
        }
        // (I − h (a ⊗ A_j)) Z = h (a ⊗ A_j) (1 ⊗ Φ₀)
        let a = if nodes.gauss { &A_GAUSS } else { &A };
        self.big.fill(0.0);
        self.rhs.fill(0.0);
        for i in 0..3 {
            for j in 0..3 {
                let c = h * a[i][j];
                let aj = &self.jac[j];
                for r in 0..n {
                    for col in 0..n {
                        self.big[(i * n + r, j * n + col)] = -c * aj[(r, col)];
                    }
                }
                let mut blk = self.rhs.view_mut((i * n, 0), (n, n));
                blk.gemm(c, aj, &self.phi, 1.0);
            }
            for r in 0..n {
                self.big[(i * n + r, i * n + r)] += 1.0;
            }
        }
        if !self.big.clone().lu().solve_mut(&mut self.rhs) {
            return Err(Error::Singular {
                context: "variational collocation matrix",
            });
        }
        if nodes.gauss {
            // Φ₁ = Φ₀ + h Σ b_j A_j (Φ₀ + Z_j)
            let mut inc = DMatrix::zeros(n, n);
            for j in 0..3 {
                let stage = &self.phi + self.rhs.view((j * n, 0), (n, n));
                inc.gemm(h * B_GAUSS[j], &self.jac[j], &stage, 1.0);
            }
            self.phi += inc;
        } else {
            // stiffly accurate: Φ₁ = Φ₀ + Z₃
            self.phi += self.rhs.view((2 * n, 0), (n, n));
        }
        Ok(())
    }

    /// Saltation at an event with gradient `grad` of the event function, fields `f_before`,
    /// `f_after`, and a reset that zeroes coordinate `zeroed` (the tangential anchor at a
    /// touchdown) or none.
    ///
    /// # Errors
    /// [`Error::Singular`] if the crossing is tangential (`∇g · f⁻ = 0`).
    pub fn reset(
        &mut self,
        zeroed: Option<usize>,
        f_before: &[f64],
        f_after: &[f64],
        grad: &[f64],
    ) -> Result<()> {
        let n = self.ny;
        // jump of the field: f⁺ − DR f⁻
        let mut jump = [0.0; NY_MAX];
        for i in 0..n {
            let dr_f = if zeroed == Some(i) { 0.0 } else { f_before[i] };
            jump[i] = f_after[i] - dr_f;
        }
        if zeroed.is_none() && jump[..n].iter().all(|&v| v == 0.0) {
            return Ok(()); // S = I
        }
        let speed: f64 = grad.iter().zip(f_before).map(|(g, f)| g * f).sum();
        if speed == 0.0 || !speed.is_finite() {
            return Err(Error::Singular {
                context: "saltation matrix: event crossed tangentially",
            });
        }
        // S Φ = DR Φ + jump (∇gᵀ Φ)/speed
        let mut gphi = [0.0; NY_MAX];
        for (c, gp) in gphi.iter_mut().enumerate().take(n) {
            *gp = (0..n).map(|k| grad[k] * self.phi[(k, c)]).sum::<f64>() / speed;
        }
        if let Some(z) = zeroed {
            for c in 0..n {
                self.phi[(z, c)] = 0.0;
            }
        }
        for r in 0..n {
            for c in 0..n {
                self.phi[(r, c)] += jump[r] * gphi[c];
            }
        }
        self.saltations += 1;
        Ok(())
    }

    /// Section-time correction `Φ ← (I − f ∇gᵀ/(∇g · f)) Φ` at the end of the stride.
    ///
    /// # Errors
    /// [`Error::Singular`] for a tangential crossing of the section.
    pub fn section(&mut self, f: &[f64], grad: &[f64]) -> Result<()> {
        let n = self.ny;
        let speed: f64 = grad.iter().zip(f).map(|(g, v)| g * v).sum();
        if speed == 0.0 || !speed.is_finite() {
            return Err(Error::Singular {
                context: "stride sensitivity: section crossed tangentially",
            });
        }
        for c in 0..n {
            let gp = (0..n).map(|k| grad[k] * self.phi[(k, c)]).sum::<f64>() / speed;
            for r in 0..n {
                self.phi[(r, c)] -= f[r] * gp;
            }
        }
        Ok(())
    }

    /// The sensitivity.
    pub fn finish(self) -> StrideSensitivity {
        StrideSensitivity {
            monodromy: self.phi,
            saltations: self.saltations,
        }
    }
}
