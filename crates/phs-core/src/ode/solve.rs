//! Whole-interval driver: [`solve`] and [`Solution`].

use super::{
    Bdf, Dopri5, EventFunctions, EventHit, Method, OdeSystem, Radau5, Record, Rk4, SolverOptions,
    SolverStats, StepOutcome, Stepper, StopReason,
};
use crate::Error;

/// A recorded trajectory with its events and stop reason.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Solution {
    /// Recorded times (s), increasing.
    pub t: Vec<f64>,
    /// Recorded states, row-major: the state at `t[i]` is `x[i*dim..(i+1)*dim]`
    /// (use [`Solution::state`]).
    pub x: Vec<f64>,
    /// State dimension.
    pub dim: usize,
    /// Why the integration stopped.
    pub stop: StopReason,
    /// All events located, in time order (the last one is the terminal event, if any).
    pub events: Vec<EventHit>,
    /// Work counters.
    pub stats: SolverStats,
    /// Final time (s) (`t_end` or the terminal event time), recorded or not.
    pub t_final: f64,
    /// Final state, recorded or not.
    pub x_final: Vec<f64>,
}

impl Solution {
    /// Number of recorded states.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// Recorded state `i` (at time `t[i]`).
    ///
    /// # Panics
    /// If `i >= len()`.
    #[track_caller]
    pub fn state(&self, i: usize) -> &[f64] {
        &self.x[i * self.dim..(i + 1) * self.dim]
    }

    /// Iterator over `(t, x)` of the recorded states.
    pub fn iter(&self) -> impl Iterator<Item = (f64, &[f64])> {
        self.t
            .iter()
            .copied()
            .zip(self.x.chunks_exact(self.dim.max(1)))
    }

    /// The final state (at [`Solution::t_final`]).
    pub fn last_state(&self) -> &[f64] {
        &self.x_final
    }
}

/// Integrate `sys` from `(t0, x0)` to `t_end` (s), stopping at the first terminal event.
///
/// `sys` and `events` are borrowed; use the steppers ([`Dopri5`], [`Radau5`], [`Rk4`])
/// directly for hybrid systems with reset maps, or [`solve_stepper`] to drive one to its end.
/// Errors are the model's type ([`OdeSystem::Error`]); the solver's own errors convert into it.
///
/// # Errors
/// Invalid options or start values (see [`Dopri5::new`]; [`Error::MissingOption`] for
/// [`Method::Rk4`] without [`SolverOptions::fixed_step`]); [`Error::OutOfRange`] if a
/// [`Record::Times`] entry is outside `[t0, t_end]`; any error of [`Stepper::step`].
///
/// # Examples
/// ```
/// use phs_core::ode::{solve, FnSystem, Method, NoEvents, Record, SolverOptions, StopReason};
/// let decay = FnSystem::new(1, |_t: f64, x: &[f64], dx: &mut [f64]| dx[0] = -2.0 * x[0]);
/// let opts = SolverOptions::new(1e-9, 1e-12)?.with_record(Record::Times(vec![0.5, 1.0]));
/// for method in [Method::Dopri5, Method::Radau5] {
///     let sol = solve(method, &decay, 0.0, &[1.0], 1.0, &phs_core::ode::NoEvents, &opts)?;
///     assert_eq!(sol.stop, StopReason::ReachedEnd);
///     approx::assert_relative_eq!(sol.state(0)[0], (-1.0f64).exp(), max_relative = 1e-7);
///     approx::assert_relative_eq!(sol.state(1)[0], (-2.0f64).exp(), max_relative = 1e-7);
/// }
/// # Ok::<(), phs_core::Error>(())
/// ```
pub fn solve<S: OdeSystem, E: EventFunctions>(
    method: Method,
    sys: &S,
    t0: f64,
    x0: &[f64],
    t_end: f64,
    events: &E,
    opts: &SolverOptions,
) -> Result<Solution, S::Error> {
    if let Record::Times(ts) = &opts.record {
        for &t in ts {
            if !(t0..=t_end).contains(&t) {
                return Err(Error::OutOfRange {
                    name: "record time",
                    value: t,
                    min: t0,
                    max: t_end,
                }
                .into());
            }
        }
    }
    match method {
        Method::Dopri5 => {
            let mut s = Dopri5::new(sys, events, t0, x0, t_end, opts)?;
            solve_stepper(&mut s, &opts.record)
        }
        Method::Radau5 => {
            let mut s = Radau5::new(sys, events, t0, x0, t_end, opts)?;
            solve_stepper(&mut s, &opts.record)
        }
        Method::Rk4 => {
            let mut s = Rk4::new(sys, events, t0, x0, t_end, opts)?;
            solve_stepper(&mut s, &opts.record)
        }
        Method::Bdf => {
            let mut s = Bdf::new(sys, events, t0, x0, t_end, opts)?;
            solve_stepper(&mut s, &opts.record)
        }
    }
}

/// A stepper of `method` at `(t0, x0)` towards `t_end` (s), behind the [`Stepper`] trait: the
/// one way to turn a [`Method`] into a stepper (for hybrid systems that step, stop at guards
/// and reset).
///
/// # Errors
/// As the method's constructor ([`Dopri5::new`], [`Radau5::new`], [`Rk4::new`],
/// [`Bdf::new`]).
///
/// # Examples
/// ```
/// use phs_core::ode::{stepper, FnSystem, Method, NoEvents, SolverOptions, StepOutcome};
/// let decay = FnSystem::new(1, |_t: f64, x: &[f64], dx: &mut [f64]| dx[0] = -x[0]);
/// let opts = SolverOptions::new(1e-9, 1e-12)?;
/// for method in [Method::Dopri5, Method::Radau5, Method::Bdf] {
///     let mut s = stepper(method, &decay, NoEvents, 0.0, &[1.0], 1.0, &opts)?;
///     while s.step()? != StepOutcome::ReachedEnd {}
///     approx::assert_relative_eq!(s.x()[0], (-1.0f64).exp(), max_relative = 1e-7);
/// }
/// # Ok::<(), phs_core::Error>(())
/// ```
pub fn stepper<'a, S: OdeSystem + 'a, E: EventFunctions + 'a>(
    method: Method,
    sys: S,
    events: E,
    t0: f64,
    x0: &[f64],
    t_end: f64,
    opts: &SolverOptions,
) -> Result<Box<dyn Stepper<Error = S::Error> + 'a>, S::Error> {
    Ok(match method {
        Method::Dopri5 => Box::new(Dopri5::new(sys, events, t0, x0, t_end, opts)?),
        Method::Radau5 => Box::new(Radau5::new(sys, events, t0, x0, t_end, opts)?),
        Method::Rk4 => Box::new(Rk4::new(sys, events, t0, x0, t_end, opts)?),
        Method::Bdf => Box::new(Bdf::new(sys, events, t0, x0, t_end, opts)?),
    })
}

/// Drive `stepper` from its current state to its end time or first terminal event, recording
/// as `record` says (times of [`Record::Times`] before the current time are skipped).
///
/// # Errors
/// Any error of [`Stepper::step`].
pub fn solve_stepper<St: Stepper + ?Sized>(
    stepper: &mut St,
    record: &Record,
) -> Result<Solution, St::Error> {
    let n = stepper.x().len();
    let mut sol = Solution {
        t: Vec::new(),
        x: Vec::new(),
        dim: n,
        stop: StopReason::ReachedEnd,
        events: Vec::new(),
        stats: stepper.stats(),
        t_final: stepper.t(),
        x_final: stepper.x().to_vec(),
    };
    let t_start = stepper.t();
    let mut next_time = 0usize;
    let mut buf = vec![0.0; n];
    match record {
        Record::Steps | Record::Nothing => {
            sol.t.push(t_start);
            sol.x.extend_from_slice(stepper.x());
        }
        Record::Times(ts) => {
            while next_time < ts.len() && ts[next_time] < t_start {
                next_time += 1;
            }
            if next_time < ts.len() && ts[next_time] == t_start {
                sol.t.push(t_start);
                sol.x.extend_from_slice(stepper.x());
                next_time += 1;
            }
        }
    }
    loop {
        let outcome = stepper.step()?;
        sol.events.extend_from_slice(stepper.last_events());
        match record {
            Record::Steps => {
                sol.t.push(stepper.t());
                sol.x.extend_from_slice(stepper.x());
            }
            Record::Nothing => {}
            Record::Times(ts) => {
                let t_now = stepper.t();
                while next_time < ts.len() && ts[next_time] <= t_now {
                    let tr = ts[next_time].max(stepper.last_step_start());
                    stepper.interpolate(tr, &mut buf);
                    sol.t.push(ts[next_time]);
                    sol.x.extend_from_slice(&buf);
                    next_time += 1;
                }
            }
        }
        match outcome {
            StepOutcome::Step => {}
            StepOutcome::Event { index, t } => {
                sol.stop = StopReason::Event { index, t };
                break;
            }
            StepOutcome::ReachedEnd => {
                sol.stop = StopReason::ReachedEnd;
                break;
            }
        }
    }
    if matches!(record, Record::Nothing) {
        sol.t.push(stepper.t());
        sol.x.extend_from_slice(stepper.x());
    }
    sol.stats = stepper.stats();
    sol.t_final = stepper.t();
    sol.x_final = stepper.x().to_vec();
    Ok(sol)
}
