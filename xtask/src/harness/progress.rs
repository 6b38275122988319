//! Progress on stderr: the run's line ([`RunProgress`]: experiment k/N, elapsed time, ETA) and
//! the bars of long steps inside experiments ([`Progress`]). On a terminal both share one
//! updating line; otherwise the run prints one plain line per finished experiment and the bars
//! are silent.

use std::io::Write;
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// The one status line on a terminal: the run's part and the latest bar of an experiment.
struct Line {
    run: Option<String>,
    detail: String,
}

static LINE: Mutex<Line> = Mutex::new(Line {
    run: None,
    detail: String::new(),
});

/// Redraw the status line (`\r`, the text cut to the terminal's width, clear to the end).
fn redraw(line: &Line) {
    let width = std::env::var("COLUMNS")
        .ok()
        .and_then(|c| c.parse::<usize>().ok())
        .unwrap_or(100)
        .max(20);
    let mut text = line.run.clone().unwrap_or_default();
    if !line.detail.is_empty() {
        text.push_str("  ");
        text.push_str(&line.detail);
    }
    let text: String = text.chars().take(width - 1).collect();
    let mut err = std::io::stderr().lock();
    let _ = write!(err, "\r{text}\x1b[K");
    let _ = err.flush();
}

/// A duration as `42 s`, `3 min 05 s`.
pub fn fmt_duration(seconds: f64) -> String {
    let s = seconds.max(0.0).round() as u64;
    if s < 60 {
        format!("{s} s")
    } else {
        format!("{} min {:02} s", s / 60, s % 60)
    }
}

/// Progress of a run over experiments, reported as each one finishes (from any thread).
#[derive(Debug)]
pub struct RunProgress {
    terminal: bool,
    state: Mutex<RunState>,
    stop: std::sync::atomic::AtomicBool,
}

#[derive(Debug)]
struct RunState {
    total: usize,
    done: usize,
    start: Instant,
    last: String,
}

impl RunProgress {
    /// Progress drawn as one updating line (`terminal`) or as plain lines.
    pub fn new(terminal: bool) -> Self {
        Self {
            terminal,
            state: Mutex::new(RunState {
                total: 0,
                done: 0,
                start: Instant::now(),
                last: String::new(),
            }),
            stop: std::sync::atomic::AtomicBool::new(false),
        }
    }

    fn text(st: &RunState) -> String {
        let elapsed = st.start.elapsed().as_secs_f64();
        let eta = if st.done == 0 {
            "ETA —".to_string()
        } else {
            let per = elapsed / st.done as f64;
            format!("ETA {}", fmt_duration(per * (st.total - st.done) as f64))
        };
        let k = (st.done + 1).min(st.total);
        let last = if st.last.is_empty() {
            String::new()
        } else {
            format!(" (done: {})", st.last)
        };
        format!(
            "experiment {k}/{}, {} elapsed, {eta}{last}",
            st.total,
            fmt_duration(elapsed)
        )
    }

    fn draw(&self) {
        if let (Ok(st), Ok(mut line)) = (self.state.lock(), LINE.lock()) {
            line.run = Some(Self::text(&st));
            redraw(&line);
        }
    }

    /// `total` experiments are to be computed (`cached` more were taken from the cache).
    /// On a terminal, a thread redraws the line every quarter second until [`Self::finish`].
    pub fn start(&self, total: usize, cached: usize) {
        if let Ok(mut st) = self.state.lock() {
            st.total = total;
            st.start = Instant::now();
        }
        if cached > 0 {
            eprintln!("{cached} experiment(s) taken from the cache, {total} to compute");
        }
        if self.terminal && total > 0 {
            self.draw();
        }
    }

    /// Experiment `id` finished after `seconds`.
    pub fn finished(&self, id: &str, seconds: f64) {
        let (done, total) = match self.state.lock() {
            Ok(mut st) => {
                st.done += 1;
                st.last = format!("{id} {seconds:.1} s");
                (st.done, st.total)
            }
            Err(_) => return,
        };
        if self.terminal {
            self.draw();
        } else {
            eprintln!("[{done}/{total}] {id} {seconds:.1} s");
        }
    }

    /// Redraw the line until [`Self::finish`] (call from a thread of its own; returns at once
    /// when not on a terminal).
    pub fn tick(&self) {
        if !self.terminal {
            return;
        }
        while !self.stop.load(Ordering::Relaxed) {
            std::thread::sleep(Duration::from_millis(250));
            if !self.stop.load(Ordering::Relaxed) {
                self.draw();
            }
        }
    }

    /// All experiments are done: end the line (on a terminal) with the total time.
    pub fn finish(&self) {
        self.stop.store(true, Ordering::Relaxed);
        if !self.terminal {
            return;
        }
        let Ok(st) = self.state.lock() else { return };
        if st.total == 0 {
            return;
        }
        if let Ok(mut line) = LINE.lock() {
            line.run = Some(format!(
                "experiment {n}/{n} done in {}",
                fmt_duration(st.start.elapsed().as_secs_f64()),
                n = st.total
            ));
            line.detail.clear();
            redraw(&line);
            line.run = None;
            eprintln!();
        }
    }
}

/// Progress of a long step. `inc` may be called from any thread (rayon).
/// Nothing is drawn unless enabled (stderr is a terminal); drawing is rate-limited.
#[derive(Debug)]
pub struct Progress {
    label: String,
    total: u64,
    done: AtomicU64,
    enabled: bool,
    last_draw: Mutex<Instant>,
    start: Instant,
}

impl Progress {
    /// A bar for `total` units of work.
    pub fn new(label: &str, total: u64, enabled: bool) -> Self {
        let now = Instant::now();
        Self {
            label: label.to_string(),
            total: total.max(1),
            done: AtomicU64::new(0),
            enabled,
            last_draw: Mutex::new(now - Duration::from_secs(1)),
            start: now,
        }
    }

    /// One unit done.
    pub fn inc(&self) {
        let done = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        if !self.enabled {
            return;
        }
        if let Ok(mut last) = self.last_draw.try_lock()
            && (last.elapsed() >= Duration::from_millis(100) || done == self.total)
        {
            *last = Instant::now();
            self.draw(done);
        }
    }

    fn draw(&self, done: u64) {
        let frac = done as f64 / self.total as f64;
        let width = 20;
        let filled = ((frac * width as f64) as usize).min(width);
        let bar: String = "#".repeat(filled) + &"-".repeat(width - filled);
        let text = format!(
            "{} [{bar}] {done}/{} {:.1} s",
            self.label,
            self.total,
            self.start.elapsed().as_secs_f64()
        );
        if let Ok(mut line) = LINE.lock() {
            line.detail = text;
            redraw(&line);
        }
    }

    /// Finish the bar: on the run's line it disappears; alone, its line is ended.
    pub fn finish(&self) {
        if !self.enabled {
            return;
        }
        self.draw(self.done.load(Ordering::Relaxed));
        if let Ok(mut line) = LINE.lock() {
            line.detail.clear();
            if line.run.is_some() {
                redraw(&line);
            } else {
                eprintln!();
            }
        }
    }
}
