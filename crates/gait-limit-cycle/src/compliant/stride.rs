//! One stride of the compliant-contact walker: contact modes, foot scuffing, the Poincaré
//! section at equal penetration, leg swap, and the per-step energy ledger.

use nalgebra::DMatrix;
use num_dual::{Dual64, DualNum};
use phs_core::ode::{
    Direction, EventFunctions, Method, OdeSystem, SolverOptions, StepOutcome, Stepper,
};

use super::dynamics::{Layout, NY_MAX};
use super::model::{CompliantWalker, ContactSetup, DIM, I_DELTA, I_DLEG, I_DN, I_WN, I_WT, NQ};
use super::sensitivity::{SegmentNodes, StrideSensitivity, Variational};
use crate::error::{Result, ensure_positive};
use crate::hybrid::FailureMode;
use crate::walkers::min_strike_angle;

/// Options of a compliant stride simulation.
#[derive(Debug, Clone, PartialEq)]
pub struct CompliantOptions {
    /// Integration method (default [`Method::Radau5`]: the contact is stiff — the Hunt–Crossley
    /// ground has a time constant m/λz ≈ 10⁻⁵ s and the regularised Coulomb laws one of
    /// m v_ε/(μ F_n) ≈ 10⁻⁶ s — so an explicit method's step is bounded by stability, not
    /// accuracy: with the regularised-Coulomb law a stride takes about 10⁶ Dopri5 steps, a few
    /// hundred Radau5 steps; `docs/models/compliant-walker-numerics.md`). [`Method::Rk4`]
    /// takes its step from `solver.fixed_step`.
    pub integrator: Method,
    /// Solver options (default rtol = atol = 1e-10, the report's tolerance, §2.2.2).
    pub solver: SolverOptions,
    /// Longest stride (s) before [`FailureMode::Timeout`], default 4 s.
    pub t_max: f64,
    /// Record `(t, x)` after every accepted step (for plots), default false.
    pub record: bool,
}

impl CompliantOptions {
    /// Options with tolerances `rtol`, `atol` (report: 10⁻¹⁰ both) and `integrator`.
    ///
    /// # Errors
    /// [`crate::Error::Phs`] for invalid tolerances.
    pub fn new(rtol: f64, atol: f64, integrator: Method) -> Result<Self> {
        Ok(Self {
            integrator,
            solver: SolverOptions::new(rtol, atol)?.with_max_steps(2_000_000)?,
            t_max: 4.0,
            record: false,
        })
    }

    /// The same options with recording switched on or off.
    pub fn with_record(mut self, record: bool) -> Self {
        self.record = record;
        self
    }

    /// The same options with stride time limit `t_max` (s).
    ///
    /// # Errors
    /// [`crate::Error::NonPositive`] for `t_max ≤ 0`.
    pub fn with_t_max(mut self, t_max: f64) -> Result<Self> {
        self.t_max = ensure_positive("t_max", t_max)?;
        Ok(self)
    }
}

impl Default for CompliantOptions {
    fn default() -> Self {
        Self::new(1e-10, 1e-10, Method::Radau5).expect("valid defaults")
    }
}

/// Contact mode of the swing foot during a stride.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum SwingMode {
    /// Trailing foot of the double support that started the stride: contact enabled (on the
    /// ground level it stood on) until its first lift-off.
    Trailing,
    /// After lift-off: contact disabled (the kneeless swing foot may pass through the ground
    /// near mid-stance, foot scuffing, report §2.2.1).
    Swinging,
    /// Past the arming angle but still inside the landing ground (scuffing lasts longer):
    /// contact disabled until the foot emerges, then [`SwingMode::Armed`].
    Emerging,
    /// The swing leg is ahead of the stance leg by more than
    /// [`crate::min_strike_angle`]`(γ)` with the foot above the landing ground: contact
    /// enabled (heel strike).
    Armed,
}

/// The start of a stride: the full state (stance/swing order) and the ground levels.
#[derive(Debug, Clone, PartialEq)]
pub struct StrideStart {
    /// Full state (length [`DIM`]).
    pub x: Vec<f64>,
    /// Ground level under the trailing (swing) foot at the start (m, relative to the stance
    /// foot's ground; non-zero after a step-down).
    pub trail_ground: f64,
    /// Ground level where the swing foot will land (m, relative to the stance foot's ground;
    /// `−h` for a step-down of height h).
    pub next_ground: f64,
}

/// Energy ledger of one stride (J).
///
/// ```text
/// ΔH = W_n + W_t − D_leg            (H = T + V_g + V_leg; W: work of contact forces on the walker)
/// W_n = −ΔV_c − D_n                 (V_c = Σ K z^{n+1}/(n+1): elastic energy in the ground)
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct StepLedger {
    /// Mechanical energy at the stride start and end, same frame (J).
    pub h_start: f64,
    /// See `h_start`.
    pub h_end: f64,
    /// Work of the normal contact forces on the walker `W_n = ∫ Σ F_n ẏ_F dt` (J), the
    /// report's ΔH = ∫ F_n v dt.
    pub work_normal: f64,
    /// Work of the tangential contact forces `W_t = ∫ Σ F_t v_s dt` (J).
    pub work_tangential: f64,
    /// Energy dissipated in the normal contacts (J, ≥ 0).
    pub dissipated_normal: f64,
    /// Energy dissipated in the leg dampers (J, ≥ 0).
    pub dissipated_leg: f64,
    /// Work of gravity `−ΔV_g` (J).
    pub work_gravity: f64,
    /// Ground elastic energy at start and end (J).
    pub contact_start: f64,
    /// See `contact_start`.
    pub contact_end: f64,
}

impl StepLedger {
    /// Residual of `ΔH = W_n + W_t − D_leg` (J).
    pub fn mechanical_residual(&self) -> f64 {
        (self.h_end - self.h_start)
            - (self.work_normal + self.work_tangential - self.dissipated_leg)
    }
    /// Residual of `W_n = −ΔV_c − D_n` (J).
    pub fn contact_residual(&self) -> f64 {
        self.work_normal + (self.contact_end - self.contact_start) + self.dissipated_normal
    }
}

/// A completed stride.
#[derive(Debug, Clone, PartialEq)]
pub struct CompliantStride {
    /// Duration (s).
    pub duration: f64,
    /// Full state at the section (equal penetration), before the leg swap.
    pub x_section: Vec<f64>,
    /// Start of the next stride (legs swapped, re-centred on the new stance foot).
    pub next: StrideStart,
    /// Energy ledger.
    pub ledger: StepLedger,
    /// Step length: distance along the slope between the foot arc centres at the section (m),
    /// the chord `≈ 2 L sin θ`. It is not the distance walked: the arc feet roll, so the hip
    /// advances by the chord plus the roll `≈ 2 r θ` ([`Self::hip_advance`]).
    pub step_length: f64,
    /// Advance of the hip along the slope from the stride start to the section (m). On a
    /// periodic gait every mass advances by it, so the work of gravity per stride is
    /// `(M + 2m) g sin γ · hip_advance`.
    pub hip_advance: f64,
    /// Largest tangential anchor displacement |δ| of a loaded foot during the stride (m).
    pub max_slip: f64,
    /// Largest |F_t/F_n| over feet loaded by more than [`RATIO_MIN_LOAD`] (the friction
    /// coefficient the gait needs; at touchdown and lift-off both forces vanish and their ratio
    /// is meaningless).
    pub max_friction_ratio: f64,
    /// Largest normal force (N).
    pub max_normal_force: f64,
    /// Samples `(t, x)` after each accepted step if recording was requested.
    pub samples: Vec<(f64, Vec<f64>)>,
    /// Accepted integrator steps.
    pub steps: usize,
    /// Time (s) and state when the trailing foot lifted off (end of the double support).
    pub liftoff: Option<(f64, Vec<f64>)>,
}

impl CompliantStride {
    /// Mean walking speed over the stride (m/s): hip advance / duration (the definition of
    /// the rigid walkers too, [`crate::CompassWalker::hip_advance`]).
    pub fn speed(&self) -> f64 {
        self.hip_advance / self.duration
    }
}

/// The outcome of a stride: completed or a typed failure.
#[derive(Debug, Clone, PartialEq)]
pub enum CompliantOutcome {
    /// Completed stride.
    Step(Box<CompliantStride>),
    /// Failure (fall, scuff, timeout) at time `t` (s) since the stride start.
    Failed {
        /// Failure mode.
        mode: FailureMode,
        /// Time (s).
        t: f64,
        /// State at the failure.
        x: Vec<f64>,
    },
}

/// Normal load (N) above which `|F_t/F_n|` is recorded: 1 N ≈ 3 % of the weight.
pub const RATIO_MIN_LOAD: f64 = 1.0;

/// Parts into which each accepted forward step is split for the variational collocation
/// ([`CompliantWalker::stride_with_sensitivity`]): 1, the forward mesh resolves the variations
/// too (measured: 4 parts change the monodromy by 1e-9 relative,
/// `docs/models/compliant-walker-numerics.md`).
pub const SENSITIVITY_SUBSTEPS: usize = 1;

/// Event indices.
const EV_Z: usize = 0; // 0, 1: penetration of stance/swing foot (either direction)
const EV_CLIP: usize = 2; // 2, 3: K + λ ż = 0 (no-adhesion kink)
const EV_ARM: usize = 4; // α_sw − α_st − φ_min (rising)
const EV_SECTION: usize = 5; // z_sw − z_st (rising)
const EV_FALL: usize = 6; // hip height − L/2 (falling)
const EV_SCUFF: usize = 7; // α_sw − α_st − SCUFF_LIMIT φ_min (rising)
const N_EVENTS: usize = 8;

/// Multiple of the arming angle by which a scuffing swing foot must have emerged from the
/// landing ground; later is [`FailureMode::Scuffed`] (the foot is stuck in an obstacle).
/// 4 φ_min ≈ 1.2 × the asymptotic step angle 2 · 0.943 γ^{1/3}: a normal step, even a
/// perturbed one, emerges well before (the rigid walkers pass every rising crossing).
pub const SCUFF_LIMIT: f64 = 4.0;

struct Phase<'a> {
    w: &'a CompliantWalker,
    setup: ContactSetup,
    phi_min: f64,
    lay: Layout,
}

impl OdeSystem for Phase<'_> {
    type Workspace = ();
    type Error = crate::Error;
    fn dim(&self) -> usize {
        self.lay.ny()
    }
    fn workspace(&self) {}
    fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64], _ws: &mut ()) -> Result<()> {
        self.w.rhs_compact(self.lay, &self.setup, y, dy);
        Ok(())
    }
    fn jacobian(&self, _t: f64, y: &[f64], jac: &mut DMatrix<f64>, _ws: &mut ()) -> Result<()> {
        self.w
            .jacobian_compact(self.lay, &self.setup, y, |i, j, v| jac[(i, j)] = v);
        Ok(())
    }
}

impl Phase<'_> {
    /// The event functions at the compact state `y` (generic scalar, for their gradients).
    fn event_values<D: DualNum<Primitive = f64> + Copy>(&self, y: &[D], g: &mut [D]) {
        let p = self.w.params();
        let c = &p.contact;
        let r = p.foot_radius;
        let nq = self.lay.nq;
        let compliant = nq == 6;
        let mut z = [D::from(0.0); 2];
        for i in 0..2 {
            let (s, co) = y[2 + i].sin_cos();
            let (l, ld) = if compliant {
                (y[4 + i], y[nq + 4 + i])
            } else {
                (D::from(p.leg_length), D::from(0.0))
            };
            let fy = y[1] - l * co;
            // ẏ_F = ẏ_h + ℓ α̇ sin α − ℓ̇ cos α
            let fyd = y[nq + 1] + l * y[nq + 2 + i] * s - ld * co;
            z[i] = -fy + self.setup.ground[i] + r;
            g[EV_Z + i] = z[i];
            g[EV_CLIP + i] = -fyd * c.damping + c.stiffness;
        }
        g[EV_ARM] = y[3] - y[2] - self.phi_min;
        g[EV_SECTION] = z[1] - z[0];
        g[EV_FALL] = y[1] - self.setup.ground[0] - 0.5 * p.leg_length;
        g[EV_SCUFF] = y[3] - y[2] - SCUFF_LIMIT * self.phi_min;
    }

    /// Gradient of event function `index` at `y` (one dual pass per coordinate).
    fn event_gradient(&self, index: usize, y: &[f64], grad: &mut [f64]) {
        let ny = self.lay.ny();
        let mut yd = [Dual64::from(0.0); NY_MAX];
        for (d, v) in yd.iter_mut().zip(y) {
            *d = Dual64::from(*v);
        }
        let mut g = [Dual64::from(0.0); N_EVENTS];
        for j in 0..ny {
            yd[j].eps = 1.0;
            self.event_values(&yd[..ny], &mut g);
            yd[j].eps = 0.0;
            grad[j] = g[index].eps;
        }
    }
}

impl EventFunctions for Phase<'_> {
    fn count(&self) -> usize {
        N_EVENTS
    }
    fn eval(&self, _t: f64, y: &[f64], g: &mut [f64]) {
        self.event_values(y, g);
    }
    fn direction(&self, i: usize) -> Direction {
        match i {
            EV_ARM | EV_SECTION | EV_SCUFF => Direction::Rising,
            EV_FALL => Direction::Falling,
            _ => Direction::Either,
        }
    }
}

fn make_stepper<'a>(
    phase: Phase<'a>,
    t: f64,
    x: &[f64],
    opts: &CompliantOptions,
) -> Result<Box<dyn Stepper<Error = crate::Error> + 'a>> {
    // The events read the same setup as the flow: a second Phase value.
    let ev = Phase {
        w: phase.w,
        setup: phase.setup,
        phi_min: phase.phi_min,
        lay: phase.lay,
    };
    let t_end = opts.t_max.max(t + 1e-9);
    let mut y = [0.0; NY_MAX];
    let y = &mut y[..phase.lay.ny()];
    phase.lay.pack(x, y);
    phs_core::ode::stepper(opts.integrator, phase, ev, t, y, t_end, &opts.solver)
}

impl CompliantWalker {
    /// Smallest inter-leg angle (rad) at which the swing foot's contact is re-enabled:
    /// [`crate::min_strike_angle`] of the slope (the rigid walkers' scuffing threshold).
    pub fn arm_angle(&self) -> f64 {
        min_strike_angle(self.params().slope_rad)
    }

    fn setup(&self, mode: SwingMode, start: &StrideStart) -> ContactSetup {
        ContactSetup {
            ground: [
                0.0,
                match mode {
                    SwingMode::Armed | SwingMode::Emerging => start.next_ground,
                    _ => start.trail_ground,
                },
            ],
            enabled: [true, matches!(mode, SwingMode::Trailing | SwingMode::Armed)],
        }
    }

    /// Simulate one stride from `start` until the section (equal penetration of both feet
    /// with the swing foot armed, report §2.2.2), a failure or `opts.t_max`.
    ///
    /// Contact modes of the swing foot: [`SwingMode::Trailing`] → (lift-off) →
    /// [`SwingMode::Swinging`] → (inter-leg angle `α_sw − α_st` exceeds [`Self::arm_angle`]) →
    /// [`SwingMode::Armed`] (via [`SwingMode::Emerging`] while the foot is still inside the
    /// landing ground, as the rigid walkers ignore the rising crossing). Reaching the arming
    /// angle before the trailing foot lifted off, or [`SCUFF_LIMIT`] times it while still
    /// inside the ground, is a [`FailureMode::Scuffed`]; the hip sinking below L/2 above
    /// the stance ground is [`FailureMode::Fell`]. At every touchdown the foot's tangential
    /// anchor δ is reset to 0; every contact kink (touchdown, lift-off, no-adhesion clip)
    /// restarts the integrator.
    ///
    /// # Errors
    /// Integrator errors ([`crate::Error::Phs`]); [`crate::Error::InvalidCount`] if
    /// `start.x.len() != DIM`.
    pub fn stride(&self, start: &StrideStart, opts: &CompliantOptions) -> Result<CompliantOutcome> {
        Ok(self.stride_impl(start, opts, false)?.0)
    }

    /// [`Self::stride`] with the variational equations integrated alongside: the sensitivity
    /// of the state at the section to the state at the start, through every contact event
    /// (saltation matrices) and the section time ([`StrideSensitivity`]). `None` for a
    /// failed stride.
    ///
    /// # Errors
    /// Integrator errors; [`crate::Error::Singular`] for an event crossed tangentially (zero
    /// crossing speed: no saltation matrix); [`crate::Error::DimensionMismatch`] if
    /// `start.x.len() != DIM`.
    pub fn stride_with_sensitivity(
        &self,
        start: &StrideStart,
        opts: &CompliantOptions,
    ) -> Result<(CompliantOutcome, Option<StrideSensitivity>)> {
        self.stride_impl(start, opts, true)
    }

    fn stride_impl(
        &self,
        start: &StrideStart,
        opts: &CompliantOptions,
        sensitivity: bool,
    ) -> Result<(CompliantOutcome, Option<StrideSensitivity>)> {
        crate::error::ensure_len("start state (length)", start.x.len(), DIM)?;
        let phi_min = self.arm_angle();
        let lay = Layout::of(self);
        let ny = lay.ny();
        // a trailing foot that is already off its ground starts the stride swinging
        let trailing = ContactSetup {
            ground: [0.0, start.trail_ground],
            enabled: [true, true],
        };
        let mut mode = if self.foot(&start.x, 1, &trailing).penetration > 0.0 {
            SwingMode::Trailing
        } else {
            SwingMode::Swinging
        };
        let mut x = start.x.clone();
        for v in &mut x[I_WN..] {
            *v = 0.0;
        }
        let setup0 = self.setup(mode, start);
        let h_start = self.energy(&x);
        let contact_start = self.contact_energy(&x, &setup0);
        let mut t;
        let mut samples = Vec::new();
        if opts.record {
            samples.push((0.0, x.clone()));
        }
        let (mut max_slip, mut max_ratio, mut max_fn) = (0.0_f64, 0.0_f64, 0.0_f64);
        let mut steps = 0;
        let mut liftoff = None;
        // ledger quadratures [W_n, W_t, D_n, D_leg], integrated over each accepted step
        let mut ledger = [0.0; 4];
        let mut nodes = SegmentNodes::new(ny);
        let mut var = sensitivity.then(|| Variational::new(ny));
        let phase = |setup: ContactSetup| Phase {
            w: self,
            setup,
            phi_min,
            lay,
        };
        let mut s = make_stepper(phase(setup0), 0.0, &x, opts)?;
        let failed = |mode: FailureMode, t: f64, x: Vec<f64>| {
            Ok((CompliantOutcome::Failed { mode, t, x }, None))
        };
        loop {
            let setup = self.setup(mode, start);
            let o = s.step()?;
            t = s.t();
            // the accepted step [t0, t]: ledger quadrature and variational step on its nodes
            nodes.fill(s.as_ref());
            if nodes.h > 0.0 {
                let q = nodes.quadrature(|y| self.ledger_integrands(lay, &setup, y));
                for (l, v) in ledger.iter_mut().zip(q) {
                    *l += v;
                }
                if let Some(var) = var.as_mut() {
                    for k in 0..SENSITIVITY_SUBSTEPS {
                        nodes.fill_part(
                            s.as_ref(),
                            k,
                            SENSITIVITY_SUBSTEPS,
                            matches!(o, StepOutcome::Event { .. }),
                        );
                        var.step(&nodes, |y, jac| {
                            self.jacobian_compact(lay, &setup, y, |i, j, v| jac[(i, j)] = v)
                        })?;
                    }
                }
            }
            lay.unpack(s.x(), &mut x);
            x[I_WN..I_WN + 4].copy_from_slice(&ledger);
            match o {
                StepOutcome::Step => {
                    steps += 1;
                    for i in 0..2 {
                        let f = self.foot(&x, i, &setup);
                        if f.normal_force > 0.0 {
                            max_slip = max_slip.max(x[I_DELTA + i].abs());
                            max_fn = max_fn.max(f.normal_force);
                        }
                        if f.normal_force > RATIO_MIN_LOAD {
                            max_ratio = max_ratio.max((f.tangential_force / f.normal_force).abs());
                        }
                    }
                    if opts.record {
                        samples.push((t, x.clone()));
                    }
                }
                StepOutcome::ReachedEnd => return failed(FailureMode::Timeout, t, x),
                StepOutcome::Event { index, .. } => {
                    let dir = s.last_events().last().map(|e| e.direction);
                    let mut rebuild = false;
                    let mut restart = false;
                    let mut reset_delta = None;
                    match index {
                        EV_FALL => return failed(FailureMode::Fell, t, x),
                        EV_SECTION if mode == SwingMode::Armed => {
                            let sens = match var {
                                Some(mut var) => {
                                    let mut grad = [0.0; NY_MAX];
                                    phase(setup).event_gradient(EV_SECTION, s.x(), &mut grad[..ny]);
                                    let mut f = [0.0; NY_MAX];
                                    self.rhs_compact(lay, &setup, s.x(), &mut f[..ny]);
                                    var.section(&f[..ny], &grad[..ny])?;
                                    Some(var.finish())
                                }
                                None => None,
                            };
                            let stride = self.finish_stride(
                                start,
                                (t, x),
                                &setup,
                                (h_start, contact_start),
                                (max_slip, max_ratio, max_fn),
                                (samples, opts.record),
                                steps,
                                liftoff,
                            );
                            return Ok((CompliantOutcome::Step(Box::new(stride)), sens));
                        }
                        EV_ARM => match mode {
                            SwingMode::Trailing => return failed(FailureMode::Scuffed, t, x),
                            SwingMode::Swinging => {
                                let armed = self.setup(SwingMode::Armed, start);
                                mode = if self.foot(&x, 1, &armed).penetration > 0.0 {
                                    SwingMode::Emerging
                                } else {
                                    SwingMode::Armed
                                };
                                rebuild = true;
                            }
                            SwingMode::Emerging | SwingMode::Armed => {}
                        },
                        EV_SCUFF if mode == SwingMode::Emerging => {
                            return failed(FailureMode::Scuffed, t, x);
                        }
                        i if i == EV_Z || i == EV_Z + 1 => {
                            let foot = i - EV_Z;
                            let active =
                                foot == 0 || matches!(mode, SwingMode::Trailing | SwingMode::Armed);
                            if foot == 1
                                && mode == SwingMode::Trailing
                                && dir == Some(Direction::Falling)
                            {
                                mode = SwingMode::Swinging;
                                liftoff = Some((t, x.clone()));
                                rebuild = true;
                            } else if foot == 1
                                && mode == SwingMode::Emerging
                                && dir == Some(Direction::Falling)
                            {
                                mode = SwingMode::Armed;
                                rebuild = true;
                            } else if active {
                                if dir == Some(Direction::Rising) {
                                    x[I_DELTA + foot] = 0.0;
                                    reset_delta = Some(2 * lay.nq + foot);
                                }
                                restart = true;
                            }
                        }
                        i if i == EV_CLIP || i == EV_CLIP + 1 => {
                            let foot = i - EV_CLIP;
                            let active =
                                foot == 0 || matches!(mode, SwingMode::Trailing | SwingMode::Armed);
                            if active && self.foot(&x, foot, &setup).penetration > 0.0 {
                                restart = true;
                            }
                        }
                        _ => {}
                    }
                    if let (true, Some(var)) = (rebuild || restart, var.as_mut()) {
                        // saltation S = DR + (f⁺ − DR f⁻) ∇gᵀ / (∇g · f⁻) at the event
                        let after = self.setup(mode, start);
                        let mut y_after = [0.0; NY_MAX];
                        lay.pack(&x, &mut y_after[..ny]);
                        let (mut f_before, mut f_after) = ([0.0; NY_MAX], [0.0; NY_MAX]);
                        self.rhs_compact(lay, &setup, s.x(), &mut f_before[..ny]);
                        self.rhs_compact(lay, &after, &y_after[..ny], &mut f_after[..ny]);
                        let mut grad = [0.0; NY_MAX];
                        phase(setup).event_gradient(index, s.x(), &mut grad[..ny]);
                        var.reset(reset_delta, &f_before[..ny], &f_after[..ny], &grad[..ny])?;
                    }
                    if rebuild {
                        s = make_stepper(phase(self.setup(mode, start)), t, &x, opts)?;
                    } else if restart {
                        let mut y = [0.0; NY_MAX];
                        lay.pack(&x, &mut y[..ny]);
                        s.reset(t, &y[..ny])?;
                    }
                }
            }
        }
    }

    /// The completed stride at the section `(t, x)` (ledger, leg swap).
    #[allow(clippy::too_many_arguments)]
    fn finish_stride(
        &self,
        start: &StrideStart,
        (t, x): (f64, Vec<f64>),
        setup: &ContactSetup,
        (h_start, contact_start): (f64, f64),
        (max_slip, max_friction_ratio, max_normal_force): (f64, f64, f64),
        (mut samples, record): (Vec<(f64, Vec<f64>)>, bool),
        steps: usize,
        liftoff: Option<(f64, Vec<f64>)>,
    ) -> CompliantStride {
        let ledger = StepLedger {
            h_start,
            h_end: self.energy(&x),
            work_normal: x[I_WN],
            work_tangential: x[I_WT],
            dissipated_normal: x[I_DN],
            dissipated_leg: x[I_DLEG],
            work_gravity: self.gravity_work(&start.x, &x),
            contact_start,
            contact_end: self.contact_energy(&x, setup),
        };
        let f0 = self.foot(&x, 0, setup);
        let f1 = self.foot(&x, 1, setup);
        if record {
            samples.push((t, x.clone()));
        }
        let next = self.swap(&x, start.next_ground);
        let hip_advance = x[0] - start.x[0];
        CompliantStride {
            duration: t,
            x_section: x,
            next,
            ledger,
            step_length: f1.centre[0] - f0.centre[0],
            hip_advance,
            max_slip,
            max_friction_ratio,
            max_normal_force,
            samples,
            steps,
            liftoff,
        }
    }

    /// Work of gravity `V_g(x0) − V_g(x1)` (J) between two states of the same stride frame.
    fn gravity_work(&self, x0: &[f64], x1: &[f64]) -> f64 {
        let v = |x: &[f64]| {
            let mut y = x.to_vec();
            for v in &mut y[NQ..2 * NQ] {
                *v = 0.0;
            }
            let leg = self.params().leg.map_or(0.0, |l| {
                (0..2)
                    .map(|i| 0.5 * l.stiffness * (x[4 + i] - self.params().leg_length).powi(2))
                    .sum()
            });
            self.energy(&y) - leg
        };
        v(x0) - v(x1)
    }

    /// Leg swap at the section: roles exchange, the state is re-centred so that the new stance
    /// foot's arc centre is at s = 0 and its ground at n = 0, quadratures are zeroed.
    pub(super) fn swap(&self, x: &[f64], next_ground: f64) -> StrideStart {
        let mut y = x.to_vec();
        for base in [2, 4, NQ + 2, NQ + 4, I_DELTA] {
            y.swap(base, base + 1);
        }
        // new stance foot centre s-coordinate
        let (s, _) = y[2].sin_cos();
        let fx = y[0] + y[4] * s;
        y[0] -= fx;
        y[1] -= next_ground;
        for v in &mut y[I_WN..] {
            *v = 0.0;
        }
        StrideStart {
            x: y,
            trail_ground: -next_ground,
            next_ground: 0.0,
        }
    }
}
