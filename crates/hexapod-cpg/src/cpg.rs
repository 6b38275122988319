//! Central pattern generators (see [`Cpg`]).

use std::f64::consts::{PI, TAU};

use phs_core::ode::{
    Direction, EventFn, Method, NoEvents, OdeSystem, Record, SolverOptions, solve,
};

use crate::error::{in_range, non_negative, positive};
use crate::gait::{Gait, LEG_COUNT, wrap_angle};
use crate::{Error, Result};
use phs_core::rng::SeededRng;

/// Largest state dimension of a [`Cpg`] of any [`OscillatorModel`] (stack scratch size).
pub(crate) const MAX_CPG_DIM: usize = 32;

/// Which legs are coupled.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Coupling {
    /// Every leg with every other leg (default): the shifted phases `θ_i − 2πψ_i` form an
    /// all-to-all Kuramoto network of identical oscillators, whose in-phase state attracts
    /// almost all initial conditions.
    AllToAll,
    /// Ipsilateral neighbours (L1–L2, L2–L3, R1–R2, R2–R3) and contralateral pairs
    /// (L1–R1, L2–R2, L3–R3), as in Ijspeert's salamander and hexapod CPGs.
    Neighbours,
}

impl Coupling {
    /// `c_ij` (symmetric, zero diagonal).
    pub fn matrix(self) -> [[f64; LEG_COUNT]; LEG_COUNT] {
        let mut c = [[0.0; LEG_COUNT]; LEG_COUNT];
        match self {
            Coupling::AllToAll => {
                for (i, row) in c.iter_mut().enumerate() {
                    for (j, v) in row.iter_mut().enumerate() {
                        if i != j {
                            *v = 1.0;
                        }
                    }
                }
            }
            Coupling::Neighbours => {
                for (i, j) in [(0, 1), (1, 2), (3, 4), (4, 5), (0, 3), (1, 4), (2, 5)] {
                    c[i][j] = 1.0;
                    c[j][i] = 1.0;
                }
            }
        }
        c
    }
}

/// The oscillator model of a [`Cpg`] (`#[non_exhaustive]`: further models may be added).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum OscillatorModel {
    /// Phase oscillators with critically damped amplitude dynamics (Ijspeert 2008).
    Phase,
    /// Hopf oscillators (Righetti & Ijspeert 2006).
    Hopf,
    /// Matsuoka half-centre oscillators (Matsuoka 1985): two mutually inhibiting neurons with
    /// adaptation per leg. Phase locking is tested for the tripod; for gaits with phase biases
    /// other than 0 and π the pattern is not an exact solution of this network (see [`Cpg`]).
    Matsuoka,
}

/// Matsuoka half-centre constants (dimensionless): mutual inhibition a and adaptation b (the
/// values of Williamson 1998, satisfying Matsuoka's oscillation conditions
/// `1 + τ/T < a < 1 + b`), adaptation-to-membrane time-constant ratio κ = T/τ.
const MATSUOKA_INHIBITION: f64 = 2.5;
const MATSUOKA_ADAPTATION: f64 = 2.5;
const MATSUOKA_TIME_RATIO: f64 = 2.0;
/// Period of the uncoupled half-centre in units of τ, and the first-harmonic amplitude of its
/// output `y_e − y_f` per unit tonic input s, for the constants above. Measured once (RK4,
/// Δt = 2.5·10⁻⁴ τ, 10 periods after 100 τ of transient); the network is homogeneous in
/// (u, v, s) and time-scales with τ, so `τ = 1/(P₁ ν)` and `s = R/A₁` give frequency ν and
/// amplitude R exactly (checked by `tests/cpg.rs`).
const MATSUOKA_PERIOD: f64 = 8.9210;
const MATSUOKA_AMPLITUDE: f64 = 0.47381;
/// Coupling gain of the Matsuoka network per unit coupling weight w (k_c = 0.1 w).
const MATSUOKA_COUPLING: f64 = 0.1;

/// `k = ω T = 2π κ / P₁`: the phase lag of the adaptation (a first-order low-pass of the
/// output) at the oscillation frequency, used to reconstruct the quadrature signal.
fn matsuoka_k() -> f64 {
    TAU * MATSUOKA_TIME_RATIO / MATSUOKA_PERIOD
}

/// Network parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct CpgParams {
    /// Coupling weight w: (rad/s per rad of amplitude) for the phase network, (1/s) for Hopf.
    /// Default 5.
    pub coupling_weight: f64,
    /// Coupling topology (default [`Coupling::AllToAll`]).
    pub coupling: Coupling,
    /// Amplitude gain: `a` (1/s) of the phase network (amplitude converges as `e^{−a t/2}`),
    /// `α` (1/s) of the Hopf network (as `e^{−2α t}` near the limit cycle). Default 20 1/s
    /// (the value of Ijspeert et al. 2007).
    pub amplitude_gain: f64,
    /// Time constant τ (s) of the frequency and duty-factor filters. Default 0.2 s.
    pub command_time_constant: f64,
}

impl Default for CpgParams {
    fn default() -> Self {
        Self {
            coupling_weight: 5.0,
            coupling: Coupling::AllToAll,
            amplitude_gain: 20.0,
            command_time_constant: 0.2,
        }
    }
}

impl CpgParams {
    /// Check every field.
    ///
    /// # Errors
    /// [`Error::NonFinite`] / [`Error::NonPositive`] for a non-positive weight, gain or time
    /// constant.
    pub fn validate(&self) -> Result<()> {
        positive("coupling_weight", self.coupling_weight)?;
        positive("amplitude_gain", self.amplitude_gain)?;
        positive("command_time_constant", self.command_time_constant)?;
        Ok(())
    }
}

/// The high-level command of the CPG.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct CpgCommand {
    /// Oscillation frequency ν (Hz), `0 < ν ≤ 50`.
    pub frequency_hz: f64,
    /// Amplitude R of the fore-aft hip angle (rad), `0 < R ≤ π/2`.
    pub amplitude_rad: f64,
    /// The gait (phase biases and duty factor).
    pub gait: Gait,
}

impl CpgCommand {
    /// Largest accepted frequency (Hz).
    pub const MAX_FREQUENCY_HZ: f64 = 50.0;

    /// Checked constructor.
    ///
    /// # Errors
    /// [`Error::NonFinite`], [`Error::OutOfRange`].
    ///
    /// # Examples
    /// ```
    /// use hexapod_cpg::{CpgCommand, Gait};
    /// assert!(CpgCommand::new(4.0, 0.3, Gait::Tripod).is_ok());
    /// assert!(CpgCommand::new(-1.0, 0.3, Gait::Tripod).is_err());
    /// ```
    pub fn new(frequency_hz: f64, amplitude_rad: f64, gait: Gait) -> Result<Self> {
        let c = Self {
            frequency_hz,
            amplitude_rad,
            gait,
        };
        c.validate()?;
        Ok(c)
    }

    /// Check the fields.
    ///
    /// # Errors
    /// As [`CpgCommand::new`].
    pub fn validate(&self) -> Result<()> {
        positive("frequency_hz", self.frequency_hz)?;
        in_range(
            "frequency_hz",
            self.frequency_hz,
            0.0,
            Self::MAX_FREQUENCY_HZ,
        )?;
        positive("amplitude_rad", self.amplitude_rad)?;
        in_range("amplitude_rad", self.amplitude_rad, 0.0, PI / 2.0)?;
        Ok(())
    }
}

/// A network of six coupled oscillators (the model: parameters and the current command, never
/// the state). Implements [`OdeSystem`].
///
///
/// # Models
///
/// Phase oscillators with amplitude dynamics (Ijspeert, Crespi, Ryczko & Cabelguen 2007;
/// Ijspeert 2008, eqs. 1–2), state `[θ_0..θ_5, r_0..r_5, ṙ_0..ṙ_5, ν_f, β_f]`:
///
/// ```text
/// θ̇_i = 2π ν_f + Σ_j c_ij w r_j sin(θ_j − θ_i − φ_ij)          (rad/s)
/// r̈_i = a ( (a/4)(R − r_i) − ṙ_i )                              (critically damped, rate a/2)
/// ```
///
/// Hopf oscillators (Righetti & Ijspeert 2006) with diffusive rotated coupling, state
/// `[x_0..x_5, y_0..y_5, ν_f, β_f]`, `z_i = x_i + i y_i`, `ρ_i = |z_i|`, `μ = R²`:
///
/// ```text
/// ż_i = α (1 − ρ_i²/μ) z_i + i 2π ν_f z_i + w Σ_j c_ij (e^{−iφ_ij} z_j − z_i)
/// ```
///
/// (the radial gain is normalised by μ so that the amplitude converges at the rate 2α for any
/// R; Righetti & Ijspeert write α(μ − ρ²), i.e. our α/μ). Uncoupled, `ρ → √μ = R` and the
/// frequency is exactly `ν_f`; in the locked state the coupling vanishes, so the network
/// oscillates with the analytic amplitude and frequency.
///
/// Matsuoka half-centres (Matsuoka 1985), state `[u_e, u_f, v_e, v_f (6 each), ν_f, β_f]`,
/// `y = max(0, u)`, output `x_i = y_e − y_f` (rad), τ = 1/(P₁ ν_f), T = κ τ, s = R/A₁:
///
/// ```text
/// τ u̇_e = −u_e − b v_e − a y_f + s + c_i,   T v̇_e = −v_e + y_e
/// τ u̇_f = −u_f − b v_f − a y_e + s − c_i,   T v̇_f = −v_f + y_f
/// c_i = 0.1 w Σ_j c_ij (cos φ_ij x_j − x_i)
/// ```
///
/// with a = b = 2.5, κ = 2 and the measured period P₁ = 8.921 τ and first-harmonic amplitude
/// A₁ = 0.4738 s of the uncoupled oscillator. The coupling vanishes on patterns whose biases
/// are 0 or π (the tripod); for other gaits it does not, and their pattern is not an exact
/// solution. Phase and amplitude come from the output and the adaptation difference
/// `Δv = v_e − v_f`, an exact first-order low-pass of x: with `k = 2πκ/P₁`,
/// `X = x`, `Y = (Δv (1 + k²) − x)/k`, θ = atan2(Y, X), r = |(X, Y)| (exact for the first
/// harmonic; the rates are bounded but jump where a neuron switches on or off).
///
/// In both networks the locked state has `θ_j − θ_i = φ_ij = 2π(ψ_j − ψ_i)` with the gait's
/// offsets ψ ([`Gait::phase_offsets`]); `c_ij ∈ {0, 1}` is the topology ([`Coupling`]).
///
/// # Commands
///
/// A [`CpgCommand`] (frequency ν, amplitude R, gait) can change at any time. R enters the
/// amplitude dynamics (second order for the phase network, first order for Hopf), ν and the
/// gait's duty factor β are low-pass filtered, `ν̇_f = (ν − ν_f)/τ`, `β̇_f = (β − β_f)/τ`, and a
/// gait change switches the biases φ_ij, which the coupling then tracks. Hence all outputs stay
/// continuous with bounded derivatives across a command change.
///
/// # Output
///
/// [`HipMap`] maps (θ_i, r_i) to the two hip angles of leg i. With `s = (θ_i / 2π) mod 1` the
/// phase is warped so that stance (s < β) takes the fraction β of the cycle:
///
/// ```text
/// φ_w = π s / β                      s < β   (stance: fore-aft goes from +r to −r)
/// φ_w = π (1 + (s − β)/(1 − β))      s ≥ β   (swing: the leg is lifted and brought forward)
/// q_fore_aft = q0_fa + r cos φ_w,    q_lift = q0_lift + λ r max(0, −sin φ_w)
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Cpg {
    model: OscillatorModel,
    params: CpgParams,
    command: CpgCommand,
    c: [[f64; LEG_COUNT]; LEG_COUNT],
    phi: [[f64; LEG_COUNT]; LEG_COUNT],
}

/// Phase, phase rate, amplitude and amplitude rate of one oscillator.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct OscillatorOutput {
    /// Phase θ (rad, unwrapped for the phase network, in (−π, π] for Hopf).
    pub phase: f64,
    /// dθ/dt (rad/s).
    pub phase_rate: f64,
    /// Amplitude r (rad).
    pub amplitude: f64,
    /// dr/dt (rad/s).
    pub amplitude_rate: f64,
}

impl Cpg {
    /// A network with the given model, parameters and initial command.
    ///
    /// # Errors
    /// As [`CpgParams::validate`] and [`CpgCommand::validate`].
    ///
    /// # Examples
    /// ```
    /// use hexapod_cpg::{Cpg, CpgCommand, CpgParams, Gait, OscillatorModel};
    /// use phs_core::ode::OdeSystem;
    /// let cmd = CpgCommand::new(4.0, 0.3, Gait::Tripod)?;
    /// let cpg = Cpg::new(OscillatorModel::Phase, CpgParams::default(), cmd)?;
    /// assert_eq!(cpg.dim(), 20);
    /// # Ok::<(), hexapod_cpg::Error>(())
    /// ```
    pub fn new(model: OscillatorModel, params: CpgParams, command: CpgCommand) -> Result<Self> {
        params.validate()?;
        command.validate()?;
        Ok(Self {
            model,
            params,
            command,
            c: params.coupling.matrix(),
            phi: command.gait.phase_biases(),
        })
    }

    /// The same network with a new command (the state is kept by the caller).
    ///
    /// # Errors
    /// As [`CpgCommand::validate`].
    pub fn with_command(&self, command: CpgCommand) -> Result<Self> {
        command.validate()?;
        Ok(Self {
            command,
            phi: command.gait.phase_biases(),
            ..self.clone()
        })
    }

    /// The oscillator model.
    pub fn model(&self) -> OscillatorModel {
        self.model
    }

    /// The parameters.
    pub fn params(&self) -> &CpgParams {
        &self.params
    }

    /// The current command.
    pub fn command(&self) -> &CpgCommand {
        &self.command
    }

    fn osc_dim(&self) -> usize {
        match self.model {
            OscillatorModel::Phase => 3 * LEG_COUNT,
            OscillatorModel::Hopf => 2 * LEG_COUNT,
            OscillatorModel::Matsuoka => 4 * LEG_COUNT,
        }
    }

    /// Index of the filtered frequency ν_f (Hz) in the state (β_f follows it).
    pub fn frequency_index(&self) -> usize {
        self.osc_dim()
    }

    /// A state with the given phases θ_i (rad) and amplitudes r_i (rad, `ṙ = 0`), filters at
    /// the command.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for non-finite values; [`Error::OutOfRange`] for negative
    /// amplitudes, or (Hopf, Matsuoka) a zero amplitude, where the phase is undefined (the
    /// symmetric Matsuoka state never starts oscillating).
    pub fn initial_state(
        &self,
        phases: &[f64; LEG_COUNT],
        amplitudes: &[f64; LEG_COUNT],
    ) -> Result<Vec<f64>> {
        for i in 0..LEG_COUNT {
            crate::error::finite("phase", phases[i])?;
            non_negative("amplitude", amplitudes[i])?;
            if self.model != OscillatorModel::Phase {
                positive("amplitude", amplitudes[i])?;
            }
        }
        Ok(self.build_state(phases, amplitudes))
    }

    fn build_state(&self, phases: &[f64; LEG_COUNT], amplitudes: &[f64; LEG_COUNT]) -> Vec<f64> {
        let mut x = vec![0.0; self.dim()];
        for i in 0..LEG_COUNT {
            match self.model {
                OscillatorModel::Phase => {
                    x[i] = phases[i];
                    x[LEG_COUNT + i] = amplitudes[i];
                }
                OscillatorModel::Hopf => {
                    x[i] = amplitudes[i] * phases[i].cos();
                    x[LEG_COUNT + i] = amplitudes[i] * phases[i].sin();
                }
                OscillatorModel::Matsuoka => {
                    // output X = r cos θ and quadrature Y = r sin θ: u_e = −u_f = X gives
                    // y_e − y_f = X; Δv from the inverse of the quadrature map
                    let k = matsuoka_k();
                    let (xo, yo) = (
                        amplitudes[i] * phases[i].cos(),
                        amplitudes[i] * phases[i].sin(),
                    );
                    let dv = (xo + k * yo) / (1.0 + k * k);
                    x[i] = xo;
                    x[LEG_COUNT + i] = -xo;
                    x[2 * LEG_COUNT + i] = dv.max(0.0);
                    x[3 * LEG_COUNT + i] = (-dv).max(0.0);
                }
            }
        }
        let k = self.frequency_index();
        x[k] = self.command.frequency_hz;
        x[k + 1] = self.command.gait.duty_factor();
        x
    }

    /// A seeded random state: phases uniform in `[0, 2π)`, amplitudes uniform in
    /// `[0.05 R, R)` (R of the command), drawn leg by leg by [`SeededRng::new`]`(seed)`: the
    /// same state for the same seed on every machine.
    pub fn random_initial_state(&self, seed: u64) -> Vec<f64> {
        let mut rng = SeededRng::new(seed);
        let mut phases = [0.0; LEG_COUNT];
        let mut amps = [0.0; LEG_COUNT];
        for i in 0..LEG_COUNT {
            phases[i] = TAU * rng.uniform();
            amps[i] = self.command.amplitude_rad * (0.05 + 0.95 * rng.uniform());
        }
        // Finite and positive by construction: no validation needed.
        self.build_state(&phases, &amps)
    }

    /// Phases, amplitudes and their rates at state `x` (length [`OdeSystem::dim`]).
    ///
    /// # Panics
    /// If `x` has the wrong length.
    #[track_caller]
    pub fn oscillators(&self, t: f64, x: &[f64]) -> [OscillatorOutput; LEG_COUNT] {
        assert_eq!(x.len(), self.dim(), "CPG state length");
        let _ = t; // autonomous
        let mut dx = vec![0.0; self.dim()];
        self.rates(x, &mut dx);
        self.oscillators_with_rate(x, &dx)
    }

    /// As [`Cpg::oscillators`], given the time derivative `dx` of the state.
    pub(crate) fn oscillators_with_rate(
        &self,
        x: &[f64],
        dx: &[f64],
    ) -> [OscillatorOutput; LEG_COUNT] {
        let mut out = [OscillatorOutput::default(); LEG_COUNT];
        for i in 0..LEG_COUNT {
            out[i] = match self.model {
                OscillatorModel::Phase => OscillatorOutput {
                    phase: x[i],
                    phase_rate: dx[i],
                    amplitude: x[LEG_COUNT + i],
                    amplitude_rate: x[2 * LEG_COUNT + i],
                },
                OscillatorModel::Hopf | OscillatorModel::Matsuoka => {
                    let ((a, b), (da, db)) = self.planar(i, x, Some(dx));
                    let r2 = a * a + b * b;
                    let r = r2.sqrt();
                    if r2 > 0.0 {
                        OscillatorOutput {
                            phase: b.atan2(a),
                            phase_rate: (a * db - b * da) / r2,
                            amplitude: r,
                            amplitude_rate: (a * da + b * db) / r,
                        }
                    } else {
                        OscillatorOutput::default()
                    }
                }
            };
        }
        out
    }

    /// The planar coordinates `(X, Y)` of oscillator i (θ = atan2(Y, X)) and, given `dx`, their
    /// rates: `(x_i, y_i)` of a Hopf oscillator; the output and its quadrature for Matsuoka.
    fn planar(&self, i: usize, x: &[f64], dx: Option<&[f64]>) -> ((f64, f64), (f64, f64)) {
        let n = LEG_COUNT;
        match self.model {
            OscillatorModel::Matsuoka => {
                let k = matsuoka_k();
                let (ue, uf) = (x[i], x[n + i]);
                let xo = ue.max(0.0) - uf.max(0.0);
                let dv = x[2 * n + i] - x[3 * n + i];
                let yo = (dv * (1.0 + k * k) - xo) / k;
                let rates = dx.map_or((0.0, 0.0), |d| {
                    let on = |u: f64, du: f64| if u > 0.0 { du } else { 0.0 };
                    let dxo = on(ue, d[i]) - on(uf, d[n + i]);
                    let ddv = d[2 * n + i] - d[3 * n + i];
                    (dxo, (ddv * (1.0 + k * k) - dxo) / k)
                });
                ((xo, yo), rates)
            }
            _ => (
                (x[i], x[n + i]),
                dx.map_or((0.0, 0.0), |d| (d[i], d[n + i])),
            ),
        }
    }

    /// Filtered frequency ν_f (Hz) and duty factor β_f at state `x`.
    pub fn filtered_command(&self, x: &[f64]) -> (f64, f64) {
        let k = self.frequency_index();
        (x[k], x[k + 1])
    }

    /// Phase-locking errors `e_i = wrap(θ_i − θ_0 − 2π(ψ_i − ψ_0))` (rad) of the current gait.
    pub fn locking_errors(&self, x: &[f64]) -> [f64; LEG_COUNT] {
        let th = self.phases(x);
        let mut e = [0.0; LEG_COUNT];
        for i in 0..LEG_COUNT {
            e[i] = wrap_angle(th[i] - th[0] - self.phi[0][i]);
        }
        e
    }

    /// Largest |locking error| (rad).
    pub fn locking_error(&self, x: &[f64]) -> f64 {
        self.locking_errors(x)
            .iter()
            .fold(0.0, |m: f64, e| m.max(e.abs()))
    }

    /// Smooth locking residual `max_i (1 − cos e_i)` (dimensionless, 0 when locked): a
    /// continuous function of the state, used as event function for the convergence time.
    pub fn locking_residual(&self, x: &[f64]) -> f64 {
        self.locking_errors(x)
            .iter()
            .fold(0.0, |m: f64, e| m.max(1.0 - e.cos()))
    }

    /// Phases θ_i (rad).
    pub fn phases(&self, x: &[f64]) -> [f64; LEG_COUNT] {
        let mut th = [0.0; LEG_COUNT];
        for i in 0..LEG_COUNT {
            th[i] = match self.model {
                OscillatorModel::Phase => x[i],
                OscillatorModel::Hopf | OscillatorModel::Matsuoka => {
                    let ((a, b), _) = self.planar(i, x, None);
                    b.atan2(a)
                }
            };
        }
        th
    }

    /// Measure the time (s) after which the locking error stays below `threshold_rad`,
    /// integrating with DOPRI5 from `(0, x0)` to `t_end` with a non-terminal event on
    /// `locking_residual − (1 − cos threshold)`. `None` if the error is above the threshold at
    /// `t_end`.
    ///
    /// # Errors
    /// [`Error::OutOfRange`] unless `0 < threshold_rad < π`; integrator errors.
    pub fn convergence_time(
        &self,
        x0: &[f64],
        t_end: f64,
        threshold_rad: f64,
        opts: &SolverOptions,
    ) -> Result<Option<f64>> {
        positive("threshold_rad", threshold_rad)?;
        in_range("threshold_rad", threshold_rad, 0.0, PI)?;
        let level = 1.0 - threshold_rad.cos();
        let ev = EventFn::new(Direction::Either, |_t: f64, x: &[f64]| {
            self.locking_residual(x) - level
        })
        .non_terminal();
        let opts = opts.clone().with_record(Record::Nothing);
        let sol = solve(Method::Dopri5, self, 0.0, x0, t_end, &ev, &opts)?;
        if self.locking_residual(sol.last_state()) >= level {
            return Ok(None);
        }
        let last_fall = sol
            .events
            .iter()
            .rev()
            .find(|e| e.direction == Direction::Falling)
            .map(|e| e.t);
        Ok(Some(last_fall.unwrap_or(0.0)))
    }

    /// Integrate from `(t0, x0)` through a command schedule, recording the state at `times`
    /// (s, strictly increasing, within `[t0, t_end]`). Each segment between command changes is
    /// a separate DOPRI5 integration (restarted at the change, where the right-hand side jumps).
    ///
    /// # Errors
    /// [`Error::NotIncreasing`] for unsorted times or schedule; [`Error::OutOfRange`] for
    /// times outside `[t0, t_end]`; command and integrator errors.
    pub fn simulate(
        &self,
        x0: &[f64],
        t0: f64,
        t_end: f64,
        schedule: &[(f64, CpgCommand)],
        times: &[f64],
        opts: &SolverOptions,
    ) -> Result<Vec<Vec<f64>>> {
        crate::error::finite("t0", t0)?;
        crate::error::finite("t_end", t_end)?;
        check_increasing("times", times)?;
        let sched_t: Vec<f64> = schedule.iter().map(|s| s.0).collect();
        check_increasing("schedule", &sched_t)?;
        for &t in times.iter().chain(sched_t.iter()) {
            in_range("time", t, t0, t_end)?;
        }
        let mut bounds = vec![t0];
        bounds.extend(sched_t.iter().copied().filter(|&t| t > t0));
        bounds.push(t_end);
        let mut x = x0.to_vec();
        let mut out = Vec::with_capacity(times.len());
        // samples at t0 are the initial state
        let mut next = times.iter().take_while(|&&t| t <= t0).count();
        for _ in 0..next {
            out.push(x.clone());
        }
        for seg in 0..bounds.len() - 1 {
            let (a, b) = (bounds[seg], bounds[seg + 1]);
            if b <= a {
                continue;
            }
            // the command in force on (a, b]: the last change at or before a
            let net = match schedule.iter().rev().find(|(ts, _)| *ts <= a) {
                Some((_, cmd)) => self.with_command(*cmd)?,
                None => self.clone(),
            };
            let inside: Vec<f64> = times[next..]
                .iter()
                .copied()
                .take_while(|&t| t <= b)
                .collect();
            next += inside.len();
            let o = opts.clone().with_record(Record::Times(inside));
            let sol = solve(Method::Dopri5, &net, a, &x, b, &NoEvents, &o)?;
            for i in 0..sol.len() {
                out.push(sol.state(i).to_vec());
            }
            x = sol.last_state().to_vec();
        }
        Ok(out)
    }
}

pub(crate) fn check_increasing(name: &'static str, v: &[f64]) -> Result<()> {
    for (i, &t) in v.iter().enumerate() {
        crate::error::finite(name, t)?;
        if i > 0 && t <= v[i - 1] {
            return Err(Error::NotIncreasing { name, index: i });
        }
    }
    Ok(())
}

impl OdeSystem for Cpg {
    type Workspace = ();
    type Error = Error;

    fn dim(&self) -> usize {
        self.osc_dim() + 2
    }

    fn workspace(&self) {}

    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64], _ws: &mut ()) -> Result<()> {
        self.rates(x, dx);
        Ok(())
    }
}

impl Cpg {
    /// The state rates `dx = f(x)` (autonomous, infallible: every state of the right length
    /// has finite rates when the parameters are valid).
    pub(crate) fn rates(&self, x: &[f64], dx: &mut [f64]) {
        let n = LEG_COUNT;
        let k = self.frequency_index();
        let (nu, beta) = (x[k], x[k + 1]);
        let tau = self.params.command_time_constant;
        dx[k] = (self.command.frequency_hz - nu) / tau;
        dx[k + 1] = (self.command.gait.duty_factor() - beta) / tau;
        let w = self.params.coupling_weight;
        let g = self.params.amplitude_gain;
        let big_r = self.command.amplitude_rad;
        let omega = TAU * nu;
        match self.model {
            OscillatorModel::Phase => {
                for i in 0..n {
                    let mut s = 0.0;
                    for j in 0..n {
                        if self.c[i][j] != 0.0 {
                            s += self.c[i][j] * w * x[n + j] * (x[j] - x[i] - self.phi[i][j]).sin();
                        }
                    }
                    dx[i] = omega + s;
                    dx[n + i] = x[2 * n + i];
                    dx[2 * n + i] = g * (g / 4.0 * (big_r - x[n + i]) - x[2 * n + i]);
                }
            }
            OscillatorModel::Hopf => {
                let mu = big_r * big_r;
                for i in 0..n {
                    let (a, b) = (x[i], x[n + i]);
                    let radial = g * (1.0 - (a * a + b * b) / mu);
                    let mut ca = 0.0;
                    let mut cb = 0.0;
                    for j in 0..n {
                        if self.c[i][j] != 0.0 {
                            let (cp, sp) = (self.phi[i][j].cos(), self.phi[i][j].sin());
                            let (aj, bj) = (x[j], x[n + j]);
                            ca += self.c[i][j] * (cp * aj + sp * bj - a);
                            cb += self.c[i][j] * (cp * bj - sp * aj - b);
                        }
                    }
                    dx[i] = radial * a - omega * b + w * ca;
                    dx[n + i] = radial * b + omega * a + w * cb;
                }
            }
            OscillatorModel::Matsuoka => {
                // 1/τ = P₁ ν_f, 1/T = P₁ ν_f / κ (multiplications: no division by ν_f)
                let inv_tau = MATSUOKA_PERIOD * nu;
                let inv_t = inv_tau / MATSUOKA_TIME_RATIO;
                let tonic = big_r / MATSUOKA_AMPLITUDE;
                let (a, b) = (MATSUOKA_INHIBITION, MATSUOKA_ADAPTATION);
                let kc = MATSUOKA_COUPLING * w;
                let out = |j: usize| x[j].max(0.0) - x[n + j].max(0.0);
                for i in 0..n {
                    let mut c = 0.0;
                    for j in 0..n {
                        if self.c[i][j] != 0.0 {
                            c += self.c[i][j] * (self.phi[i][j].cos() * out(j) - out(i));
                        }
                    }
                    let c = kc * c;
                    let (ue, uf) = (x[i], x[n + i]);
                    let (ve, vf) = (x[2 * n + i], x[3 * n + i]);
                    let (ye, yf) = (ue.max(0.0), uf.max(0.0));
                    dx[i] = inv_tau * (-ue - b * ve - a * yf + tonic + c);
                    dx[n + i] = inv_tau * (-uf - b * vf - a * ye + tonic - c);
                    dx[2 * n + i] = inv_t * (-ve + ye);
                    dx[3 * n + i] = inv_t * (-vf + yf);
                }
            }
        }
    }
}

/// Hip angles of one leg (rad).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct HipTarget {
    /// Fore-aft (protraction positive) angle (rad).
    pub fore_aft: f64,
    /// Lift (foot up positive) angle (rad).
    pub lift: f64,
    /// d(fore_aft)/dt (rad/s).
    pub fore_aft_rate: f64,
    /// d(lift)/dt (rad/s).
    pub lift_rate: f64,
}

/// Map from oscillator (phase, amplitude) to the two hip DOF; see the
/// [`Cpg`] documentation.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct HipMap {
    /// λ: lift amplitude per fore-aft amplitude (dimensionless), default 0.5.
    pub lift_ratio: f64,
    /// Fore-aft offset q0_fa (rad), default 0.
    pub fore_aft_offset_rad: f64,
    /// Lift offset q0_lift (rad), default 0.
    pub lift_offset_rad: f64,
}

impl Default for HipMap {
    fn default() -> Self {
        Self {
            lift_ratio: 0.5,
            fore_aft_offset_rad: 0.0,
            lift_offset_rad: 0.0,
        }
    }
}

impl HipMap {
    /// Check the fields.
    ///
    /// # Errors
    /// [`Error::NonFinite`], [`Error::OutOfRange`] for a negative lift ratio.
    pub fn validate(&self) -> Result<()> {
        non_negative("lift_ratio", self.lift_ratio)?;
        crate::error::finite("fore_aft_offset_rad", self.fore_aft_offset_rad)?;
        crate::error::finite("lift_offset_rad", self.lift_offset_rad)?;
        Ok(())
    }

    /// Smallest and largest duty factor the map uses: β is clamped into
    /// `[MIN_DUTY_FACTOR, 1 − MIN_DUTY_FACTOR]` (the phase warp divides by β and 1 − β; every
    /// gait preset and every filtered β between presets lies far inside).
    pub const MIN_DUTY_FACTOR: f64 = 0.01;

    /// Hip targets of one oscillator with duty factor β (and its rate β̇, 1/s).
    ///
    /// Infallible: finite for finite inputs whose products do not overflow; β is clamped as
    /// said at [`HipMap::MIN_DUTY_FACTOR`] (a NaN β or phase gives NaN targets).
    ///
    /// # Examples
    /// At the start of stance (θ = 0) the leg is fully protracted and on the ground:
    /// ```
    /// use hexapod_cpg::{HipMap, OscillatorOutput};
    /// let o = OscillatorOutput { phase: 0.0, phase_rate: 6.0, amplitude: 0.3, amplitude_rate: 0.0 };
    /// let h = HipMap::default().target(&o, 0.5, 0.0);
    /// approx::assert_abs_diff_eq!(h.fore_aft, 0.3, epsilon = 1e-12);
    /// approx::assert_abs_diff_eq!(h.lift, 0.0, epsilon = 1e-12);
    /// ```
    pub fn target(&self, o: &OscillatorOutput, beta: f64, beta_rate: f64) -> HipTarget {
        let beta = beta.clamp(Self::MIN_DUTY_FACTOR, 1.0 - Self::MIN_DUTY_FACTOR);
        let s = (o.phase / TAU).rem_euclid(1.0);
        let s_rate = o.phase_rate / TAU;
        let (pw, pw_rate) = if s < beta {
            (
                PI * s / beta,
                PI * s_rate / beta - PI * s / (beta * beta) * beta_rate,
            )
        } else {
            let d = 1.0 - beta;
            (
                PI * (1.0 + (s - beta) / d),
                PI * ((s_rate - beta_rate) / d + (s - beta) / (d * d) * beta_rate),
            )
        };
        let (sn, cs) = pw.sin_cos();
        let r = o.amplitude;
        let lam = self.lift_ratio;
        let (lift, lift_rate) = if sn < 0.0 {
            (
                -lam * r * sn,
                -lam * (o.amplitude_rate * sn + r * cs * pw_rate),
            )
        } else {
            (0.0, 0.0)
        };
        HipTarget {
            fore_aft: self.fore_aft_offset_rad + r * cs,
            lift: self.lift_offset_rad + lift,
            fore_aft_rate: o.amplitude_rate * cs - r * sn * pw_rate,
            lift_rate,
        }
    }

    /// Hip targets of all legs at CPG state `x` with derivative `dx`.
    pub fn targets(&self, cpg: &Cpg, x: &[f64], dx: &[f64]) -> [HipTarget; LEG_COUNT] {
        let osc = cpg.oscillators_with_rate(x, dx);
        let k = cpg.frequency_index();
        let (beta, beta_rate) = (x[k + 1], dx[k + 1]);
        let mut out = [HipTarget::default(); LEG_COUNT];
        for i in 0..LEG_COUNT {
            out[i] = self.target(&osc[i], beta, beta_rate);
        }
        out
    }
}
