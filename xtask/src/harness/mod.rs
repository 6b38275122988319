//! The reproduction harness: claims, figures, data tables, snapshots, and the
//! run context shared by every chapter's experiments.
//!
//! An *experiment* (see [`crate::chapters::registry`]) is a function
//! `fn(&Ctx) -> Result<ChapterPart, HarnessError>`. It computes with the
//! workspace crates and returns:
//! - [`Claim`]s: one reproduced number (or statement) of the report each, with the
//!   paper's value, ours, a tolerance chosen from the report's stated precision,
//!   a verdict that follows from them, and a note explaining any difference;
//! - [`Figure`]s: SVG drawings (made with [`plot`]) with the report's figure number;
//! - [`DataTable`]s: the data behind the figures, written as CSV;
//! - [`Snapshot`]s: small structured results checked by insta in `cargo test`.

pub mod cache;
pub mod claim;
pub mod io;
pub mod plot;
pub mod progress;
pub mod report;
pub mod run;

use std::path::PathBuf;

use serde::{Deserialize, Serialize};
use serde_json::Value;

pub use claim::{Cause, Claim, Cmp, Criterion, Kind, Tolerance, Verdict};
pub use progress::Progress;

/// Errors of the harness and of experiments.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum HarnessError {
    /// An experiment failed: which one and why.
    #[error("experiment `{id}` failed: {cause}")]
    Experiment {
        /// Experiment id.
        id: String,
        /// Human-readable cause (the library error's `Display`).
        cause: String,
    },
    /// Required input is missing (e.g. gait data in CI).
    #[error("missing input: {what} ({hint})")]
    MissingInput {
        /// What is missing.
        what: String,
        /// How to supply it.
        hint: String,
    },
    /// Writing or reading a file failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The path.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// `--check` found differences.
    #[error("check failed: {what}")]
    CheckFailed {
        /// What differs.
        what: String,
    },
    /// Bad command-line usage.
    #[error("usage: {0}")]
    Usage(String),
    /// Another run holds the lock of the output directory.
    #[error(
        "another `cargo xtask reproduce` ({holder}) is writing into {}: it holds the lock {}; \
         wait for it to finish, or pass --wait to start when it has",
        out.display(),
        lock.display()
    )]
    Locked {
        /// The output directory.
        out: PathBuf,
        /// The lock file.
        lock: PathBuf,
        /// The holder as recorded in the lock file (`pid 1234`, or `pid unknown`).
        holder: String,
    },
    /// `--version` was asked for (not an error: the version is printed, exit status 0).
    #[error("version requested")]
    Version,
    /// `--help` was asked for (not an error: the usage is printed and the exit status is 0).
    #[error("help requested")]
    Help,
}

impl HarnessError {
    /// Wrap any library error as the failure of experiment `id`.
    pub fn experiment(id: &str, cause: impl std::fmt::Display) -> Self {
        Self::Experiment {
            id: id.to_string(),
            cause: cause.to_string(),
        }
    }
}

/// Result alias of the harness.
pub type Result<T, E = HarnessError> = std::result::Result<T, E>;

/// The run context passed to every experiment.
#[derive(Debug, Clone)]
pub struct Ctx {
    /// Quick mode: reduced grids, a few seconds per experiment (used by `cargo test`).
    pub quick: bool,
    /// Directory with gait data laid out like `shared/data/` (`winter-appendix-a/`, …),
    /// from `--gait-data DIR` or `VIA_GAIT_DATA`.
    pub gait_data: Option<PathBuf>,
    /// Whether we run in CI (`CI=true`): missing data is then an error.
    pub ci: bool,
    /// Whether progress bars may be drawn (stderr is a terminal and not quiet).
    pub show_progress: bool,
}

impl Ctx {
    /// The context for tests: quick mode, gait data from `VIA_GAIT_DATA`, no progress.
    pub fn for_tests() -> Self {
        Self {
            quick: true,
            gait_data: std::env::var_os("VIA_GAIT_DATA").map(PathBuf::from),
            ci: is_ci(),
            show_progress: false,
        }
    }

    /// A progress bar for a long step with `total` units of work. Draws on stderr
    /// only when it is a terminal; otherwise silent. Thread-safe (`inc` from rayon).
    pub fn progress(&self, label: &str, total: u64) -> Progress {
        Progress::new(label, total, self.show_progress)
    }

    /// The gait-data directory for chapter 1.
    ///
    /// `Ok(None)` when no directory was given (the experiment then returns
    /// [`Claim::skipped`] claims whose note starts with [`GAIT_DATA_NOT_SUPPLIED`]);
    /// in CI (`CI=true`) missing data is an error.
    ///
    /// # Errors
    /// [`HarnessError::MissingInput`] in CI without data, or when the given
    /// directory does not exist.
    pub fn gait_data_dir(&self) -> Result<Option<&std::path::Path>> {
        match &self.gait_data {
            Some(p) if p.is_dir() => Ok(Some(p.as_path())),
            Some(p) => Err(HarnessError::MissingInput {
                what: format!("gait data directory {}", p.display()),
                hint: "it does not exist; --gait-data DIR or VIA_GAIT_DATA must name a \
                       directory laid out like shared/data/"
                    .into(),
            }),
            None if self.ci => Err(HarnessError::MissingInput {
                what: "gait data (chapter 1)".into(),
                hint: "CI=true requires it: set VIA_GAIT_DATA or pass --gait-data DIR".into(),
            }),
            None => Ok(None),
        }
    }

    /// Pick the quick or the full value of a parameter (grid size, step count).
    pub fn pick<T>(&self, quick: T, full: T) -> T {
        if self.quick { quick } else { full }
    }
}

/// The note (prefix) of claims skipped because no gait data was supplied.
pub const GAIT_DATA_NOT_SUPPLIED: &str = "skipped: gait data not supplied";

/// Whether `CI` is set to a true value.
pub fn is_ci() -> bool {
    matches!(
        std::env::var("CI").ok().as_deref(),
        Some("true" | "1" | "TRUE" | "True" | "yes")
    )
}

/// A figure: an SVG document with its caption and the report figure it reproduces.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Figure {
    /// File stem, e.g. `fig_2_8_basin_gamma_0.007` (written as `chN/<stem>.svg`).
    pub stem: String,
    /// The report's figure number (`"2.8"`), or `None` for figures beyond the report.
    pub report_figure: Option<String>,
    /// Caption: what is shown and how it compares with the report.
    pub caption: String,
    /// The SVG document (self-contained, no external references).
    pub svg: String,
}

impl Figure {
    /// A figure reproducing report figure `number` (use `None` for new figures).
    pub fn new(
        stem: impl Into<String>,
        report_figure: Option<&str>,
        caption: impl Into<String>,
        svg: String,
    ) -> Self {
        Self {
            stem: stem.into(),
            report_figure: report_figure.map(str::to_string),
            caption: caption.into(),
            svg,
        }
    }
}

/// Tabular data behind a figure, written as `chN/<stem>.csv`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DataTable {
    /// File stem.
    pub stem: String,
    /// Column names (with units, e.g. `t_s`, `theta_rad`).
    pub columns: Vec<String>,
    /// Rows of numbers.
    pub rows: Vec<Vec<f64>>,
}

impl DataTable {
    /// A table with the given columns and rows.
    pub fn new(stem: impl Into<String>, columns: &[&str], rows: Vec<Vec<f64>>) -> Self {
        Self {
            stem: stem.into(),
            columns: columns.iter().map(|s| s.to_string()).collect(),
            rows,
        }
    }

    /// CSV text (full precision, `{:e}`-free shortest round-trip formatting).
    pub fn to_csv(&self) -> String {
        let mut s = self.columns.join(",");
        s.push('\n');
        for r in &self.rows {
            let line: Vec<String> = r.iter().map(|v| format!("{v}")).collect();
            s.push_str(&line.join(","));
            s.push('\n');
        }
        s
    }
}

/// A small structured result checked by an insta YAML snapshot in `cargo test`
/// (quick mode). Name it after the report artefact: `table_2_1_eigenvalues`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Snapshot {
    /// Snapshot name (unique across the workspace; prefix with the chapter, `ch2_`).
    pub name: String,
    /// The value, with floats rounded by [`round_sig`] / [`round_json`].
    pub value: Value,
}

impl Snapshot {
    /// A snapshot of `value`, with every float rounded to `sig` significant digits.
    pub fn new(name: impl Into<String>, value: &impl Serialize, sig: u32) -> Self {
        let v = serde_json::to_value(value).unwrap_or(Value::Null);
        Self {
            name: name.into(),
            value: round_json(&v, sig),
        }
    }
}

/// What one experiment returns.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ChapterPart {
    /// What all claims of the experiment share (set-up, modelling choices, sources), shown once
    /// at experiment level; each claim's own note carries what is specific to it.
    pub note: String,
    /// Claims, in report order.
    pub claims: Vec<Claim>,
    /// Figures.
    pub figures: Vec<Figure>,
    /// Data behind the figures.
    pub tables: Vec<DataTable>,
    /// Snapshot values for the regression tests.
    pub snapshots: Vec<Snapshot>,
    /// Other exported documents (JSON, Markdown), written as `chN/<name>`.
    pub files: Vec<TextFile>,
}

/// An exported text document of an experiment (e.g. a datasheet as JSON or
/// Markdown), written as `chN/<name>` and listed in the report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TextFile {
    /// File name with extension, e.g. `datasheet_vsaut.json` (no directories).
    pub name: String,
    /// One-line description for the report.
    pub description: String,
    /// The contents.
    pub contents: String,
}

impl TextFile {
    /// A document `name` (a plain file name) with a description.
    pub fn new(
        name: impl Into<String>,
        description: impl Into<String>,
        contents: impl Into<String>,
    ) -> Self {
        Self {
            name: name.into(),
            description: description.into(),
            contents: contents.into(),
        }
    }
}

impl ChapterPart {
    /// An empty part to fill.
    pub fn new() -> Self {
        Self::default()
    }
}

/// Significant digits used for the automatic claims snapshot of each experiment.
pub const CLAIM_SNAPSHOT_DIGITS: u32 = 6;

/// Round `x` to `sig` significant digits (the one rounding helper of all snapshots).
/// Non-finite values are returned unchanged; `-0.0` becomes `0.0`.
pub fn round_sig(x: f64, sig: u32) -> f64 {
    if !x.is_finite() || x == 0.0 {
        return if x == 0.0 { 0.0 } else { x };
    }
    let sig = sig.clamp(1, 17) as usize;
    let s = format!("{:.*e}", sig - 1, x);
    let r: f64 = s.parse().unwrap_or(x);
    if r == 0.0 { 0.0 } else { r }
}

/// Round every float of a JSON value to `sig` significant digits.
pub fn round_json(v: &Value, sig: u32) -> Value {
    match v {
        Value::Number(n) => {
            if n.is_f64() {
                n.as_f64()
                    .and_then(|x| serde_json::Number::from_f64(round_sig(x, sig)))
                    .map(Value::Number)
                    .unwrap_or(Value::Null)
            } else {
                v.clone()
            }
        }
        Value::Array(a) => Value::Array(a.iter().map(|x| round_json(x, sig)).collect()),
        Value::Object(o) => Value::Object(
            o.iter()
                .map(|(k, x)| (k.clone(), round_json(x, sig)))
                .collect(),
        ),
        _ => v.clone(),
    }
}

/// Values below this magnitude are recorded as 0 in the claims snapshots: they
/// are round-off (power residuals, ledger residuals) and not reproducible digit
/// by digit across CPUs.
pub const ROUND_OFF_FLOOR: f64 = 1e-9;

/// The automatic snapshot of an experiment's claims: id, rounded value, verdict.
pub fn claims_snapshot(experiment_id: &str, claims: &[Claim]) -> Snapshot {
    #[derive(Serialize)]
    struct Row<'a> {
        id: &'a str,
        kind: &'static str,
        ours: Option<f64>,
        verdict: &'static str,
    }
    let rows: Vec<Row<'_>> = claims
        .iter()
        .map(|c| Row {
            id: &c.id,
            kind: c.kind.as_str(),
            // Round-off-level values (residuals) depend on the SIMD path chosen at
            // run time by the linear-algebra kernels: snapshot them as 0.
            ours: c
                .ours
                .map(|v| if v.abs() < ROUND_OFF_FLOOR { 0.0 } else { v }),
            verdict: c.verdict.as_str(),
        })
        .collect();
    Snapshot::new(
        format!("{}_claims", experiment_id.replace('.', "_")),
        &rows,
        CLAIM_SNAPSHOT_DIGITS,
    )
}

/// Format a claim value for tables: 6 significant digits, scientific notation
/// outside [1e-3, 1e6).
pub fn fmt_claim_value(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    let r = round_sig(x, 6);
    let a = r.abs();
    if r == 0.0 {
        "0".to_string()
    } else if (1e-3..1e6).contains(&a) {
        let s = format!("{r}");
        if s.len() > 12 { format!("{r:.6}") } else { s }
    } else {
        format!("{r:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_sig_examples() {
        assert_eq!(round_sig(123_456.0, 3), 123_000.0);
        assert_eq!(round_sig(-0.000_123_456, 2), -0.000_12);
        assert_eq!(round_sig(-0.0, 3), 0.0);
        assert!(round_sig(f64::NAN, 3).is_nan());
    }
}
