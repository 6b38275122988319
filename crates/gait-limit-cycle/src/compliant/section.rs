//! The Poincaré section of the compliant walker (equal penetration of both feet, report
//! §2.2.2), its coordinates, the stride map and multi-step walks.

use nalgebra::DMatrix;

use super::dynamics::Layout;
use super::model::{CompliantWalker, ContactSetup, DIM, I_DELTA, NQ};
use super::stride::{CompliantOptions, CompliantOutcome, CompliantStride, StrideStart};
use crate::error::{Result, ensure_positive};
use crate::floquet::SectionCoordinate;
use crate::flow::central_difference_jacobian;
use crate::hybrid::FailureMode;
use crate::poincare::{MapOutcome, PoincareMap};

/// Coordinates of the full section (just after the leg swap, stance foot centre at s = 0,
/// both feet penetrating equally):
///
/// ```text
/// w = [θ, θ̇, φ̇, z, ż, v_s, δ_st, δ_sw]                       (rigid legs, 8)
/// w = [θ, θ̇, φ̇, z, ż, v_s, δ_st, δ_sw, ℓ_st, ℓ̇_st, ℓ_sw, ℓ̇_sw]  (compliant legs, 12)
/// ```
///
/// `z, ż, v_s` are the stance foot's penetration, penetration rate and slip velocity; the
/// swing leg angle follows from the section condition `ℓ_sw cos α_sw = ℓ_st cos θ` (φ = 2θ for
/// rigid legs), the hip velocity from the stance foot velocity `(v_s − r θ̇, −ż)` and the leg
/// rates. The report's reduced state `[θ, θ̇]` is the first two coordinates; perturbing it with
/// the others fixed keeps the stance foot's contact state (penetration, its rate, slip) and the
/// inter-leg rate φ̇ ≈ 0 of the double support: the legs rotate rigidly about the contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionCoords<'a> {
    /// The walker.
    pub walker: &'a CompliantWalker,
}

impl SectionCoords<'_> {
    /// Number of section coordinates (8 rigid legs, 12 compliant legs).
    pub fn dim(&self) -> usize {
        if self.walker.compliant_legs() { 12 } else { 8 }
    }

    /// Names and units of the section coordinates, in the order of the type's docs.
    pub fn coordinates(&self) -> Vec<SectionCoordinate> {
        let mut c = vec![
            SectionCoordinate::new("θ", "rad"),
            SectionCoordinate::new("θ̇", "rad/s"),
            SectionCoordinate::new("φ̇", "rad/s"),
            SectionCoordinate::new("z", "m"),
            SectionCoordinate::new("ż", "m/s"),
            SectionCoordinate::new("v_s", "m/s"),
            SectionCoordinate::new("δ_st", "m"),
            SectionCoordinate::new("δ_sw", "m"),
        ];
        if self.walker.compliant_legs() {
            c.extend([
                SectionCoordinate::new("ℓ_st", "m"),
                SectionCoordinate::new("ℓ̇_st", "m/s"),
                SectionCoordinate::new("ℓ_sw", "m"),
                SectionCoordinate::new("ℓ̇_sw", "m/s"),
            ]);
        }
        c
    }

    /// Full state of section coordinates `w` (quadratures zero), level ground.
    pub fn lift(&self, w: &[f64]) -> StrideStart {
        let p = self.walker.params();
        let (r, big_l) = (p.foot_radius, p.leg_length);
        let (l_st, ld_st, l_sw, ld_sw) = if self.walker.compliant_legs() {
            (w[8], w[9], w[10], w[11])
        } else {
            (big_l, 0.0, big_l, 0.0)
        };
        let (th, thd, phid, z, zd, vs) = (w[0], w[1], w[2], w[3], w[4], w[5]);
        let (s, c) = th.sin_cos();
        let fy = r - z;
        let hx = -l_st * s;
        let hy = fy + l_st * c;
        let a_sw = -(l_st * c / l_sw).clamp(-1.0, 1.0).acos();
        let fxd = vs - r * thd;
        let fyd = -zd;
        // Ḣ = Ḟ − ℓ α̇ u' − ℓ̇ u
        let hxd = fxd - l_st * thd * c - ld_st * s;
        let hyd = fyd - l_st * thd * s + ld_st * c;
        let mut x = vec![0.0; DIM];
        x[..NQ].copy_from_slice(&[hx, hy, th, a_sw, l_st, l_sw]);
        x[NQ..2 * NQ].copy_from_slice(&[hxd, hyd, thd, thd - phid, ld_st, ld_sw]);
        x[I_DELTA] = w[6];
        x[I_DELTA + 1] = w[7];
        StrideStart {
            x,
            trail_ground: 0.0,
            next_ground: 0.0,
        }
    }

    /// Section coordinates of a post-swap full state `x` (stance ground at n = 0).
    pub fn project(&self, x: &[f64]) -> Vec<f64> {
        let f = self.walker.foot(x, 0, &super::model::ContactSetup::BOTH);
        let mut w = vec![
            x[2],
            x[NQ + 2],
            x[NQ + 2] - x[NQ + 3],
            f.penetration,
            f.penetration_rate,
            f.slip_velocity,
            x[I_DELTA],
            x[I_DELTA + 1],
        ];
        if self.walker.compliant_legs() {
            w.extend_from_slice(&[x[4], x[NQ + 4], x[5], x[NQ + 5]]);
        }
        w
    }

    /// Absolute central-difference steps for the section coordinates, chosen from the measured
    /// noise of the stride map. A central difference of step `h` errs by `≈ ε_i/h` (noise `ε_i`
    /// of output `i`) plus `h² |∂³S_i/∂z_j³|/6` (truncation), least at
    /// `h_ij = (3 ε_i/|∂³S_i/∂z_j³|)^{1/3}`; the step of column `j` is about the smallest `h_ij`
    /// over the outputs, so that truncation stays at or below the noise term in every entry.
    ///
    /// Measured at the γ = 0.009 cycle of the report's walker (g = 9.806 65 m/s²), Radau5 at
    /// rtol = atol = 1e-12: noise (largest deviation from a local quadratic fit over 17 starts
    /// spaced by a tenth of the old steps) ε = (2.3e-9, 1.5e-7, 1.6e-7, 1.5e-13, 2.1e-8,
    /// 1.1e-7, 3.6e-11, 3.1e-14) in `[θ⁺, θ̇⁺, φ̇⁺, z⁺, ż⁺, v_s⁺, δ_st⁺, δ_sw⁺]`; third
    /// derivatives from four-point differences at 30–500× the old steps (the same to two
    /// digits with BDF). The optimal steps are θ 3.9e-5, θ̇ 1.6e-4, φ̇ 6.3e-3, z 5.7e-7 m,
    /// ż 6.0e-4, v_s 1.2e-4, δ_st 1.0e-5 m, δ_sw 1.9e-6 m; BDF at 1e-10 (noise up to 7e-8)
    /// gives the same within a factor 2 (steps go as ε^{1/3}). The steps below: θ 4e-5 rad,
    /// θ̇ 1.5e-4 rad/s, φ̇ 5e-3 rad/s, ż 5e-4 m/s, v_s 1e-4 m/s and, with `z_s = (M+2m) g/K`
    /// the static penetration (3.1e-5 m for the report's ground), penetration `0.018 z_s`,
    /// anchors `0.3 z_s` and `0.06 z_s`. An entry then errs by about `1.5 ε_i/h_j`: ≈ 6e-3 in
    /// the θ column, ≈ 0.4 in the penetration column (entries up to ≈ 10⁴). The leg
    /// coordinates of compliant legs (`1e-6` m for lengths, `1e-5` m/s for rates) were not
    /// re-measured.
    pub fn fd_steps(&self) -> Vec<f64> {
        let p = self.walker.params();
        let zs = p.contact.static_penetration(p.total_mass() * p.gravity);
        let mut h = vec![
            4e-5,
            1.5e-4,
            5e-3,
            0.018 * zs,
            5e-4,
            1e-4,
            0.3 * zs,
            0.06 * zs,
        ];
        if self.walker.compliant_legs() {
            h.extend_from_slice(&[1e-6, 1e-5, 1e-6, 1e-5]);
        }
        h
    }
}

/// The stride map on the section coordinates [`SectionCoords`]: the full map (all
/// coordinates) or the report's reduced map on `[θ, θ̇]` with the other coordinates frozen at
/// `base`.
#[derive(Debug, Clone, PartialEq)]
pub struct CompliantMap<'a> {
    walker: &'a CompliantWalker,
    opts: CompliantOptions,
    /// `Some(w*)`: reduced map on (θ, θ̇), other coordinates from `w*`.
    base: Option<Vec<f64>>,
}

impl<'a> CompliantMap<'a> {
    /// The full section map.
    pub fn full(walker: &'a CompliantWalker, opts: CompliantOptions) -> Self {
        Self {
            walker,
            opts,
            base: None,
        }
    }

    /// The reduced map on `[θ, θ̇]`, the other section coordinates fixed at `base` (usually
    /// the full map's fixed point).
    ///
    /// # Errors
    /// [`crate::Error::DimensionMismatch`] if `base` is not a full section point.
    pub fn reduced(
        walker: &'a CompliantWalker,
        opts: CompliantOptions,
        base: Vec<f64>,
    ) -> Result<Self> {
        crate::error::ensure_len("base (length)", base.len(), SectionCoords { walker }.dim())?;
        Ok(Self {
            walker,
            opts,
            base: Some(base),
        })
    }

    /// The section chart.
    pub fn coords(&self) -> SectionCoords<'a> {
        SectionCoords {
            walker: self.walker,
        }
    }

    /// Full section coordinates of map coordinates `z`.
    pub fn to_section(&self, z: &[f64]) -> Vec<f64> {
        match &self.base {
            None => z.to_vec(),
            Some(b) => {
                let mut w = b.clone();
                w[..2].copy_from_slice(z);
                w
            }
        }
    }

    /// One stride from map coordinates `z` with its details.
    ///
    /// # Errors
    /// Integrator errors.
    pub fn stride(&self, z: &[f64]) -> Result<CompliantOutcome> {
        let start = self.coords().lift(&self.to_section(z));
        self.walker.stride(&start, &self.opts)
    }

    /// The image and the map Jacobian by sensitivities: the variational equations along the
    /// stride with saltation at every contact event and the section-time correction
    /// ([`CompliantWalker::stride_with_sensitivity`]), composed with the charts,
    ///
    /// ```text
    /// DS(z) = D(project ∘ swap)(y(T)) · Φ · D(lift)(z)
    /// ```
    ///
    /// (`Φ = ∂y(T)/∂y(0)` in the integrated coordinates; the chart Jacobians are central
    /// differences of these algebraic maps, step ε^{1/3}, error ≈ 1e-10). For the reduced map
    /// this is the `[θ, θ̇]` block of the full map's Jacobian.
    ///
    /// # Errors
    /// Integrator errors; [`crate::Error::Singular`] for a tangential event crossing.
    pub fn apply_with_sensitivity(&self, z: &[f64]) -> Result<MapOutcome> {
        let coords = self.coords();
        let lay = Layout::of(self.walker);
        let (ny, r) = (lay.ny(), self.dim());
        let start = coords.lift(&self.to_section(z));
        let (outcome, sens) = self.walker.stride_with_sensitivity(&start, &self.opts)?;
        let (s, sens) = match (outcome, sens) {
            (CompliantOutcome::Step(s), Some(sens)) => (s, sens),
            (CompliantOutcome::Failed { mode, .. }, _) => return Ok(MapOutcome::Failed { mode }),
            (CompliantOutcome::Step(_), None) => unreachable!("sensitivity requested"),
        };
        let mut d_in = DMatrix::zeros(ny, r);
        central_difference_jacobian(
            |zz, y| lay.pack(&coords.lift(&self.to_section(zz)).x, y),
            z,
            &mut d_in,
        );
        let mut y_sec = vec![0.0; ny];
        lay.pack(&s.x_section, &mut y_sec);
        let mut d_out = DMatrix::zeros(r, ny);
        central_difference_jacobian(
            |yy, out| {
                let mut x = s.x_section.clone();
                lay.unpack(yy, &mut x);
                let next = self.walker.swap(&x, start.next_ground);
                out.copy_from_slice(&coords.project(&next.x)[..r]);
            },
            &y_sec,
            &mut d_out,
        );
        let w = coords.project(&s.next.x);
        Ok(MapOutcome::Step {
            z: w[..r].to_vec(),
            duration: s.duration,
            jacobian: Some(d_out * sens.monodromy * d_in),
        })
    }

    fn image(&self, z: &[f64]) -> Result<std::result::Result<(Vec<f64>, f64), FailureMode>> {
        Ok(match self.stride(z)? {
            CompliantOutcome::Failed { mode, .. } => Err(mode),
            CompliantOutcome::Step(s) => {
                let w = self.coords().project(&s.next.x);
                let r = self.dim();
                Ok((w[..r].to_vec(), s.duration))
            }
        })
    }
}

impl PoincareMap for CompliantMap<'_> {
    fn dim(&self) -> usize {
        if self.base.is_some() {
            2
        } else {
            self.coords().dim()
        }
    }

    /// The section coordinates ([`SectionCoords::coordinates`]); `θ, θ̇` for the reduced map.
    fn coordinates(&self) -> Vec<SectionCoordinate> {
        let mut c = self.coords().coordinates();
        c.truncate(self.dim());
        c
    }

    /// The image; with `jacobian` the Jacobian by sensitivities
    /// ([`CompliantMap::apply_with_sensitivity`]).
    fn apply(&self, z: &[f64], jacobian: bool) -> Result<MapOutcome> {
        if jacobian {
            return self.apply_with_sensitivity(z);
        }
        match self.image(z)? {
            Err(mode) => Ok(MapOutcome::Failed { mode }),
            Ok((zn, duration)) => Ok(MapOutcome::Step {
                z: zn,
                duration,
                jacobian: None,
            }),
        }
    }

    /// Central differences with the per-coordinate steps of [`SectionCoords::fd_steps`]
    /// multiplied by `rel_step / FD_STEP` ([`crate::FD_STEP`] gives the documented steps).
    ///
    /// # Errors
    /// [`crate::Error::NonPositive`] for a bad `rel_step`; [`crate::Error::NonFinite`] for a
    /// step that overflows; [`crate::Error::TrajectoryFailed`] if a perturbed stride fails;
    /// integrator errors.
    fn jacobian_fd(&self, z: &[f64], rel_step: f64) -> Result<DMatrix<f64>> {
        let scale = ensure_positive("rel_step", rel_step)? / crate::FD_STEP;
        let r = self.dim();
        let steps: Vec<f64> = self.coords().fd_steps().iter().map(|h| scale * h).collect();
        let mut jac = DMatrix::zeros(r, r);
        let mut zp = z.to_vec();
        for j in 0..r {
            let h = crate::error::ensure_finite("finite-difference step", steps[j])?;
            zp[j] = z[j] + h;
            let a = self.image(&zp)?;
            zp[j] = z[j] - h;
            let b = self.image(&zp)?;
            zp[j] = z[j];
            match (a, b) {
                (Ok((fa, _)), Ok((fb, _))) => {
                    for i in 0..r {
                        jac[(i, j)] = (fa[i] - fb[i]) / (2.0 * h);
                    }
                }
                (Err(mode), _) | (_, Err(mode)) => {
                    return Err(crate::Error::TrajectoryFailed { mode, t: f64::NAN });
                }
            }
        }
        Ok(jac)
    }
}

/// The compliant walker as a [`crate::Walker`]: the start state is the full [`StrideStart`]
/// (state and ground levels), a stride is [`CompliantWalker::stride`] with the landing ground
/// lowered by the drop; convergence compares the report's reduced state `θ, θ̇`.
impl crate::engine::Walker for CompliantMap<'_> {
    type Start = StrideStart;
    type Stride = CompliantStride;

    fn start_at(&self, z: &[f64]) -> StrideStart {
        self.coords().lift(&self.to_section(z))
    }

    fn section_of(&self, start: &StrideStart) -> Vec<f64> {
        let mut w = self.coords().project(&start.x);
        w.truncate(self.dim());
        w
    }

    fn stride_from(
        &self,
        start: &StrideStart,
        drop: f64,
    ) -> Result<crate::engine::WalkerOutcome<StrideStart, CompliantStride>> {
        crate::error::ensure_finite("drop", drop)?;
        let mut s = start.clone();
        s.next_ground = start.next_ground - drop;
        Ok(match self.walker.stride(&s, &self.opts)? {
            CompliantOutcome::Step(st) => crate::engine::WalkerOutcome::Step {
                next: st.next.clone(),
                stride: *st,
            },
            CompliantOutcome::Failed { mode, t, .. } => {
                crate::engine::WalkerOutcome::Failed { mode, t }
            }
        })
    }

    fn convergence_dim(&self) -> usize {
        2
    }
}

/// A period-one gait of the compliant walker: the fixed point of the full section map with the
/// gait's multipliers and Floquet modes, the stride from it, and the report's `[θ, θ̇]` block.
#[derive(Debug, Clone, PartialEq)]
pub struct CompliantCycle {
    /// Fixed point of the full map (section coordinates, [`SectionCoords`]) with the Jacobian
    /// of the full map, the gait's multipliers (`eigenvalues`, also
    /// [`CompliantCycle::multipliers`]) and its Floquet modes (`modes`, also
    /// [`CompliantCycle::modes`]).
    pub fixed_point: crate::poincare::FixedPoint,
    /// The stride from the fixed point (ledger, speed, liftoff state).
    pub stride: CompliantStride,
    /// The report's reading on `[θ, θ̇]` with the other coordinates frozen: not multipliers.
    pub frozen_block: FrozenBlock,
}

impl CompliantCycle {
    /// The multipliers of the gait: eigenvalues of the full section map's Jacobian, by
    /// decreasing modulus.
    pub fn multipliers(&self) -> &[nalgebra::Complex<f64>] {
        &self.fixed_point.eigenvalues
    }

    /// The Floquet modes of the gait: multipliers with their eigenvectors in the section
    /// coordinates ([`SectionCoords::coordinates`]).
    pub fn modes(&self) -> &crate::floquet::FloquetModes {
        &self.fixed_point.modes
    }
}

/// The 2 × 2 block `∂(θ⁺, θ̇⁺)/∂(θ, θ̇)` of the full section map's Jacobian: the linearisation
/// of the map on `[θ, θ̇]` with the other section coordinates (contact state, φ̇, anchors) held
/// at the fixed point's values, the report's reduced state of §2.2.2.
///
/// Holding the contact state and φ̇ fixed while θ and θ̇ move is not an invariant reduction of
/// the section, so the block's eigenvalues are *not* multipliers of the gait (those are
/// [`CompliantCycle::multipliers`]); they are what a reduced `[θ, θ̇]` analysis would report.
#[derive(Debug, Clone, PartialEq)]
pub struct FrozenBlock {
    /// The 2 × 2 block.
    pub jacobian: DMatrix<f64>,
    /// Eigenvalues of the block, by decreasing modulus.
    pub eigenvalues: Vec<nalgebra::Complex<f64>>,
}

/// Seed of the full section map from a rigid-contact fixed point `(θ, θ̇, φ̇)` of
/// [`crate::CompassWalker`]: the rigid post-impact state with the stance foot at the static
/// half-weight penetration, at rest in the ground (compliant legs: both compressed by half the
/// static stance compression).
pub fn seed_from_rigid(walker: &CompliantWalker, rigid: &[f64]) -> Vec<f64> {
    let p = walker.params();
    let z = p
        .contact
        .static_penetration(0.5 * p.total_mass() * p.gravity);
    let mut w = vec![rigid[0], rigid[1], rigid[2], z, 0.0, 0.0, 0.0, 0.0];
    if walker.compliant_legs() {
        let l = p.leg_length;
        let k = p.leg.map_or(f64::INFINITY, |s| s.stiffness);
        // both legs share the load at the section: half the stance compression each
        let c = 0.5 * (p.hip_mass + p.foot_mass) * p.gravity / k;
        w.extend_from_slice(&[l - c, 0.0, l - c, 0.0]);
    }
    w
}

impl CompliantWalker {
    /// The stride start `start` of this walker (slope `γ_old`) re-expressed for the same walker on
    /// slope `slope_rad` (`γ_new`), as if the slope turned under the stance foot at the section:
    /// the ground turns by `Δ = γ_new − γ_old`. The physical state is unchanged: positions are
    /// rotated about the stance arc centre F₀ and shifted so that F₀ keeps its height r − z above
    /// the new stance ground (its penetration is unchanged), velocities are rotated, leg angles
    /// grow by Δ (angles are measured from the slope normal), rates, lengths and anchors are
    /// unchanged. The trailing foot keeps its penetration of the old ground, which is modelled as
    /// level at that height in the new frame (error O(Δ r) ≈ 0.2 mm·rad over the foot).
    ///
    /// ```text
    /// R(Δ) (a, b) = (a cos Δ − b sin Δ, a sin Δ + b cos Δ),   u(α + Δ) = R(Δ) u(α)
    /// ```
    ///
    /// The walker on the new slope is `CompliantWalker::new(self.params().with_slope(slope_rad)?)`.
    ///
    /// # Errors
    /// [`crate::Error::OutOfRange`] for a bad slope; [`crate::Error::DimensionMismatch`] for a
    /// start state that is not [`DIM`] long.
    pub fn on_slope(&self, start: &StrideStart, slope_rad: f64) -> Result<StrideStart> {
        crate::error::ensure_len("start state (length)", start.x.len(), DIM)?;
        let gamma_new = slope_rad;
        let p = self.params();
        let d = gamma_new - p.slope_rad;
        let (sd, cd) = d.sin_cos();
        let rot = |a: f64, b: f64| (a * cd - b * sd, a * sd + b * cd);
        let setup = ContactSetup {
            ground: [0.0, start.trail_ground],
            enabled: [true, true],
        };
        let f0 = self.foot(&start.x, 0, &setup);
        let z1 = self.foot(&start.x, 1, &setup).penetration;
        let mut x = start.x.clone();
        let (hx, hy) = rot(x[0] - f0.centre[0], x[1] - f0.centre[1]);
        x[0] = hx;
        x[1] = hy + p.foot_radius - f0.penetration;
        let (vx, vy) = rot(x[NQ], x[NQ + 1]);
        x[NQ] = vx;
        x[NQ + 1] = vy;
        x[2] += d;
        x[3] += d;
        let w_new = CompliantWalker::new(p.with_slope(gamma_new)?);
        // trailing-foot ground: the level at which its penetration is unchanged
        let f1 = w_new.foot(&x, 1, &ContactSetup::BOTH);
        Ok(StrideStart {
            x,
            trail_ground: z1 - f1.penetration,
            next_ground: 0.0,
        })
    }
}

/// Largest `transient` of [`GaitOptions`](super::GaitOptions): 10 000 strides (about a minute of integration),
/// far beyond the few dozen a gait needs to settle from the rigid seed.
pub const MAX_TRANSIENT_STRIDES: usize = 10_000;

/// Period-one gait: `transient` plain map iterations from `seed` (section coordinates), then
/// safeguarded Newton ([`crate::find_fixed_point`]) with the Jacobian by sensitivities of
/// [`CompliantMap::apply_with_sensitivity`] to the residual `tol`.
///
/// # Errors
/// [`crate::Error::InvalidCount`] for `transient` above [`MAX_TRANSIENT_STRIDES`];
/// [`crate::Error::TrajectoryFailed`] if the walker falls during the transient or Newton;
/// [`crate::Error::NoConvergence`]; integrator errors.
pub(crate) fn find_cycle(
    walker: &CompliantWalker,
    seed: &[f64],
    transient: usize,
    tol: f64,
    opts: &CompliantOptions,
) -> Result<CompliantCycle> {
    if transient > MAX_TRANSIENT_STRIDES {
        return Err(crate::Error::InvalidCount {
            name: "transient strides",
            count: transient,
            min: 0,
            max: MAX_TRANSIENT_STRIDES,
        });
    }
    let map = CompliantMap::full(walker, opts.clone());
    let mut z = seed.to_vec();
    for _ in 0..transient {
        match map.apply(&z, false)? {
            MapOutcome::Step { z: n, .. } => z = n,
            MapOutcome::Failed { mode } => {
                return Err(crate::Error::TrajectoryFailed { mode, t: f64::NAN });
            }
        }
    }
    let fpo = crate::poincare::FixedPointOptions {
        tol,
        max_newton: 12,
        max_halvings: 6,
        fallback_iterations: 20,
        jacobian: crate::poincare::JacobianMethod::Sensitivity,
        ..Default::default()
    };
    let fixed_point = crate::poincare::find_fixed_point(&map, &z, &fpo)?;
    let stride = match map.stride(&fixed_point.z)? {
        CompliantOutcome::Step(s) => *s,
        CompliantOutcome::Failed { mode, t, .. } => {
            return Err(crate::Error::TrajectoryFailed { mode, t });
        }
    };
    let block = fixed_point.jacobian.view((0, 0), (2, 2)).into_owned();
    let frozen_block = FrozenBlock {
        eigenvalues: crate::poincare::try_sorted_eigenvalues(&block)?,
        jacobian: block,
    };
    Ok(CompliantCycle {
        fixed_point,
        stride,
        frozen_block,
    })
}
