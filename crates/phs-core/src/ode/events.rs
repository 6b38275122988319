//! Event detection over an accepted step and root location on the dense output.

use super::{Direction, EventFunctions, EventHit, SolverStats};
use crate::{Error, Result};

/// Iteration budget of the event root finder (Illinois with bisection safeguard). Bisection
/// alone reaches ulp resolution of the step in ≤ 64 halvings of the f64 mantissa + exponent
/// range used here; 200 leaves a wide margin.
pub const MAX_ROOT_ITERATIONS: usize = 200;

/// Tracks event-function signs between steps and locates crossings.
#[derive(Debug)]
pub(crate) struct EventTracker<E> {
    events: E,
    /// g at the start of the current step.
    g_old: Vec<f64>,
    /// g at the end of the current step.
    g_new: Vec<f64>,
    /// Scratch for root finding.
    g_tmp: Vec<f64>,
    x_tmp: Vec<f64>,
    /// Candidates (time, index, rising) of the current step.
    found: Vec<(f64, usize, bool)>,
    /// Events of the last step.
    pub(crate) hits: Vec<EventHit>,
}

impl<E: EventFunctions> EventTracker<E> {
    pub(crate) fn new(events: E, dim: usize) -> Self {
        let m = events.count();
        Self {
            events,
            g_old: vec![0.0; m],
            g_new: vec![0.0; m],
            g_tmp: vec![0.0; m],
            x_tmp: vec![0.0; dim],
            found: Vec::with_capacity(m),
            hits: Vec::with_capacity(m),
        }
    }

    pub(crate) fn events(&self) -> &E {
        &self.events
    }

    /// Evaluate the signs at a (re)start point.
    pub(crate) fn init(&mut self, t: f64, x: &[f64], stats: &mut SolverStats) -> Result<()> {
        self.hits.clear();
        if self.g_old.is_empty() {
            return Ok(());
        }
        self.events.eval(t, x, &mut self.g_old);
        stats.event_evals += 1;
        super::check_finite_state("event function", t, &self.g_old)
    }

    /// Detect and locate crossings over `[t0, t1]` (`x1` = state at `t1`, `interp(t, out)` =
    /// dense output). Returns the first terminal event `(index, t_event)`; the caller must then
    /// set its state to `self.hits.last().x` at `t_event` and call [`Self::after_terminal`].
    pub(crate) fn detect<F: Fn(f64, &mut [f64])>(
        &mut self,
        t0: f64,
        t1: f64,
        x1: &[f64],
        interp: F,
        stats: &mut SolverStats,
    ) -> Result<Option<(usize, f64)>> {
        self.hits.clear();
        let m = self.g_old.len();
        if m == 0 {
            return Ok(None);
        }
        self.events.eval(t1, x1, &mut self.g_new);
        stats.event_evals += 1;
        super::check_finite_state("event function", t1, &self.g_new)?;
        self.found.clear();
        for i in 0..m {
            let (a, b) = (self.g_old[i], self.g_new[i]);
            let rising = a < 0.0 && b >= 0.0;
            let falling = a > 0.0 && b <= 0.0;
            let hit = match self.events.direction(i) {
                Direction::Rising => rising,
                Direction::Falling => falling,
                Direction::Either => rising || falling,
            };
            if !hit {
                continue;
            }
            let sign = if rising { 1.0 } else { -1.0 };
            let te = self.locate(i, sign, t0, t1, a, b, &interp, stats)?;
            self.found.push((te, i, rising));
        }
        if self.found.is_empty() {
            std::mem::swap(&mut self.g_old, &mut self.g_new);
            return Ok(None);
        }
        // Time order, ties by index (deterministic).
        self.found
            .sort_by(|p, q| p.0.total_cmp(&q.0).then(p.1.cmp(&q.1)));
        let mut terminal = None;
        for k in 0..self.found.len() {
            let (te, i, rising) = self.found[k];
            let mut x = vec![0.0; self.x_tmp.len()];
            interp(te, &mut x);
            let is_terminal = self.events.terminal(i);
            self.hits.push(EventHit {
                index: i,
                t: te,
                x,
                direction: if rising {
                    Direction::Rising
                } else {
                    Direction::Falling
                },
                terminal: is_terminal,
            });
            if is_terminal {
                terminal = Some((i, te));
                break;
            }
        }
        if terminal.is_none() {
            std::mem::swap(&mut self.g_old, &mut self.g_new);
        }
        Ok(terminal)
    }

    /// Detect and locate crossings over the accepted step `[t0, *t]` (see [`Self::detect`]); at a
    /// terminal event move `(*t, x)` to the event (time and dense-output state) and restart the
    /// signs there. Returns the terminal event `(index, t_event)`, if any.
    pub(crate) fn detect_and_stop<F: Fn(f64, &mut [f64])>(
        &mut self,
        t0: f64,
        t: &mut f64,
        x: &mut [f64],
        interp: F,
        stats: &mut SolverStats,
    ) -> Result<Option<(usize, f64)>> {
        let terminal = self.detect(t0, *t, x, interp, stats)?;
        if let Some((_, te)) = terminal {
            let xe = &self.hits.last().expect("terminal hit recorded").x;
            x.copy_from_slice(xe);
            *t = te;
            self.after_terminal(te, x, stats)?;
        }
        Ok(terminal)
    }

    /// After stopping at a terminal event at `(t, x)`: signs restart there.
    pub(crate) fn after_terminal(
        &mut self,
        t: f64,
        x: &[f64],
        stats: &mut SolverStats,
    ) -> Result<()> {
        self.events.eval(t, x, &mut self.g_old);
        stats.event_evals += 1;
        super::check_finite_state("event function", t, &self.g_old)
    }

    /// Illinois iteration on ψ(t) = sign · g_i(t, x(t)); ψ(t0) < 0 ≤ ψ(t1).
    fn locate<F: Fn(f64, &mut [f64])>(
        &mut self,
        i: usize,
        sign: f64,
        t0: f64,
        t1: f64,
        g0: f64,
        g1: f64,
        interp: &F,
        stats: &mut SolverStats,
    ) -> Result<f64> {
        let (mut a, mut b) = (t0, t1);
        let (mut fa, mut fb) = (sign * g0, sign * g1);
        if fb == 0.0 {
            return Ok(b);
        }
        let tol = 4.0 * f64::EPSILON * (t0.abs().max(t1.abs()) + (t1 - t0));
        let mut side = 0i8;
        let mut width_3_ago = [b - a; 3];
        for it in 0..MAX_ROOT_ITERATIONS {
            if b - a <= tol {
                return Ok(b);
            }
            // Bisection safeguard: if three iterations did not halve the bracket.
            let bisect = b - a > 0.5 * width_3_ago[it % 3];
            width_3_ago[it % 3] = b - a;
            let mut c = if bisect {
                0.5 * (a + b)
            } else {
                (a * fb - b * fa) / (fb - fa)
            };
            if !(c > a && c < b) {
                c = 0.5 * (a + b);
                if !(c > a && c < b) {
                    return Ok(b);
                }
            }
            interp(c, &mut self.x_tmp);
            self.events.eval(c, &self.x_tmp, &mut self.g_tmp);
            stats.event_evals += 1;
            let fc = sign * self.g_tmp[i];
            if !fc.is_finite() {
                return Err(Error::NonFiniteState {
                    what: "event function",
                    index: i,
                    t: c,
                });
            }
            if fc < 0.0 {
                a = c;
                fa = fc;
                if side == -1 {
                    fb *= 0.5;
                }
                side = -1;
            } else {
                if fc == 0.0 {
                    return Ok(c);
                }
                b = c;
                fb = fc;
                if side == 1 {
                    fa *= 0.5;
                }
                side = 1;
            }
        }
        Err(Error::NoConvergence {
            what: "event root finding",
            iterations: MAX_ROOT_ITERATIONS,
            t: b,
        })
    }
}
