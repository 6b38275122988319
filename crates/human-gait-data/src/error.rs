//! The crate's error type.
//!
//! Row and column numbers are **1-based** and refer to the file as a text editor shows it:
//! `row` is the physical line on which the offending CSV record starts (a quoted cell may span
//! several lines), `column` is the position of the cell in that record.

use std::path::PathBuf;

/// Errors of `human-gait-data`.
///
/// Every variant carries the offending values (and, for file input, the table, row and column)
/// so that a caller can report them precisely.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A file could not be read or written.
    #[error("cannot access `{path}`: {source}")]
    Io {
        /// The file concerned.
        path: PathBuf,
        /// The underlying I/O error.
        #[source]
        source: std::io::Error,
    },
    /// A quoted CSV cell is not closed before the end of the text.
    #[error("{table}: row {row}, column {column}: quoted cell is never closed")]
    UnterminatedQuote {
        /// Table (file) label.
        table: String,
        /// Line on which the record starts (1-based).
        row: usize,
        /// Cell position (1-based).
        column: usize,
    },
    /// A double quote appears inside an unquoted cell, or text follows a closing quote.
    #[error("{table}: row {row}, column {column}: stray double quote")]
    StrayQuote {
        /// Table (file) label.
        table: String,
        /// Line on which the record starts (1-based).
        row: usize,
        /// Cell position (1-based).
        column: usize,
    },
    /// The table has no header rows, or the header does not contain the expected structure.
    #[error("{table}: no header row containing `{expected}` found")]
    MissingHeader {
        /// Table (file) label.
        table: String,
        /// What was looked for (e.g. `FRAME`).
        expected: &'static str,
    },
    /// A required column is absent.
    #[error("{table}: row {row}: missing column `{column}`")]
    MissingColumn {
        /// Table (file) label.
        table: String,
        /// Line of the last header row (1-based), where the column's label should be.
        row: usize,
        /// The column looked for (header path, `/`-separated).
        column: String,
    },
    /// A column description matches several columns.
    #[error("{table}: row {row}: column `{column}` is ambiguous ({matches} columns match)")]
    AmbiguousColumn {
        /// Table (file) label.
        table: String,
        /// Line of the last header row (1-based).
        row: usize,
        /// The column looked for.
        column: String,
        /// How many columns matched.
        matches: usize,
    },
    /// The table has a header but no data rows.
    #[error("{table}: no data rows")]
    NoDataRows {
        /// Table (file) label.
        table: String,
    },
    /// A required cell is empty or the row is too short to contain it.
    #[error("{table}: row {row}, column {column} (`{header}`): value missing")]
    MissingValue {
        /// Table (file) label.
        table: String,
        /// Line on which the record starts (1-based).
        row: usize,
        /// Cell position (1-based).
        column: usize,
        /// Header of the column.
        header: String,
    },
    /// A cell that must hold a number does not.
    #[error("{table}: row {row}, column {column} (`{header}`): `{value}` is not a finite number")]
    NonNumeric {
        /// Table (file) label.
        table: String,
        /// Line on which the record starts (1-based).
        row: usize,
        /// Cell position (1-based).
        column: usize,
        /// Header of the column.
        header: String,
        /// The offending text.
        value: String,
    },
    /// Time (or % of cycle, or frame number) does not increase strictly from one row to the next.
    #[error(
        "{table}: row {row}, column {column}: time {value} does not increase (previous {previous})"
    )]
    NonMonotonicTime {
        /// Table (file) label.
        table: String,
        /// Line on which the offending record starts (1-based).
        row: usize,
        /// Cell position (1-based).
        column: usize,
        /// Value on the previous data row.
        previous: f64,
        /// Value on this row.
        value: f64,
    },
    /// An in-memory abscissa (time or % of cycle) does not increase strictly.
    #[error("`{name}`[{index}] = {value} does not exceed the previous sample {previous}")]
    NotIncreasing {
        /// Name of the series.
        name: &'static str,
        /// 0-based index of the offending sample.
        index: usize,
        /// Previous sample.
        previous: f64,
        /// Offending sample.
        value: f64,
    },
    /// Two tables that must cover the same frames do not.
    #[error(
        "{table}: row {row}, column {column}: frame {found} does not match frame {expected} of \
         the reference table"
    )]
    FrameMismatch {
        /// Table (file) label.
        table: String,
        /// Line on which the record starts (1-based).
        row: usize,
        /// Cell position of the frame number (1-based).
        column: usize,
        /// Frame expected at this position.
        expected: i64,
        /// Frame found.
        found: i64,
    },
    /// The printed time of a frame disagrees with `frame / sampling rate`.
    #[error(
        "{table}: row {row}, column {column}: printed time {printed_s} s differs from \
         frame/rate = {expected_s:.4} s"
    )]
    TimeColumnMismatch {
        /// Table (file) label.
        table: String,
        /// Line of the record (1-based).
        row: usize,
        /// Cell position of the time (1-based).
        column: usize,
        /// The printed time (s).
        printed_s: f64,
        /// Time from the frame number and the sampling rate (s).
        expected_s: f64,
    },
    /// A column's unit (in the table's unit row, or for table A.1 in its title) is not one
    /// the column accepts (see [`crate::plausible`]).
    #[error(
        "{table}: row {row}, column {column} (`{header}`): unit `{unit}` not accepted (expected \
         one of {accepted})"
    )]
    UnsupportedUnit {
        /// Table (file) label.
        table: String,
        /// Line of the unit row (or of the title) (1-based).
        row: usize,
        /// Cell position (1-based).
        column: usize,
        /// Header of the column.
        header: String,
        /// The unit found (empty if none).
        unit: String,
        /// The units the column accepts.
        accepted: &'static str,
    },
    /// A value, converted to the crate's unit, lies outside the plausible range of its
    /// quantity ([`crate::plausible`]): a corrupted cell or a wrong unit.
    #[error(
        "{table}: row {row}, column {column} (`{header}`): {quantity} {value} {unit} outside the \
         plausible range [{min}, {max}] {unit}"
    )]
    Implausible {
        /// Table (file) label.
        table: String,
        /// Line of the record (1-based).
        row: usize,
        /// Cell position (1-based).
        column: usize,
        /// Header of the column.
        header: String,
        /// The quantity (e.g. `knee flexion`).
        quantity: &'static str,
        /// The value in the crate's unit.
        value: f64,
        /// The crate's unit.
        unit: &'static str,
        /// Lower end of the plausible range.
        min: f64,
        /// Upper end of the plausible range.
        max: f64,
    },
    /// Every value of a column is plausible, but together they vary far less than the quantity
    /// does in walking: most likely a wrong unit (radians labelled as degrees, values per kg
    /// labelled as totals). `row` is the line of the column's largest value.
    #[error(
        "{table}: row {row}, column {column} (`{header}`): {quantity} spans only {span} {unit} \
         over the trial (at least {min_span} {unit} expected; wrong unit?)"
    )]
    ImplausibleSpan {
        /// Table (file) label.
        table: String,
        /// Line of the record with the column's largest value (1-based).
        row: usize,
        /// Cell position (1-based).
        column: usize,
        /// Header of the column.
        header: String,
        /// The quantity.
        quantity: &'static str,
        /// `max − min` of the column in the crate's unit.
        span: f64,
        /// The smallest plausible span.
        min_span: f64,
        /// The crate's unit.
        unit: &'static str,
    },
    /// Frame numbers skip: a row is missing.
    #[error(
        "{table}: row {row}, column {column}: frame {found} follows frame {previous} (frames \
         missing)"
    )]
    FrameGap {
        /// Table (file) label.
        table: String,
        /// Line of the record after the gap (1-based).
        row: usize,
        /// Cell position of the frame number (1-based).
        column: usize,
        /// Frame on the previous data row.
        previous: i64,
        /// Frame on this row.
        found: i64,
    },
    /// A table does not cover the frames of the reference table: rows are missing at its
    /// start or end (or extra).
    #[error(
        "{table}: row {row}, column {column}: frames {first}–{last}, but {reference} has frames \
         {expected_first}–{expected_last}"
    )]
    FrameRangeMismatch {
        /// Table (file) label.
        table: String,
        /// Line of the first or last data row, whichever does not match (1-based).
        row: usize,
        /// Cell position of the frame number (1-based).
        column: usize,
        /// First frame of this table.
        first: i64,
        /// Last frame of this table.
        last: i64,
        /// Label of the reference table.
        reference: String,
        /// First frame of the reference table.
        expected_first: i64,
        /// Last frame of the reference table.
        expected_last: i64,
    },
    /// The spacing of a table's printed times is outside the plausible frame spacing.
    #[error(
        "{table}: row {row}, column {column}: time step {step_s} s outside the plausible frame \
         spacing [{min_s}, {max_s}] s"
    )]
    ImplausibleFrameSpacing {
        /// Table (file) label.
        table: String,
        /// Line of the record (1-based).
        row: usize,
        /// Cell position of the time (1-based).
        column: usize,
        /// The step from the previous row (s).
        step_s: f64,
        /// Smallest plausible spacing (s).
        min_s: f64,
        /// Largest plausible spacing (s).
        max_s: f64,
    },
    /// A metadata line (`# key = value`) of the crate's own CSV schema is missing.
    #[error("{table}: metadata `{key}` missing")]
    MissingMetadata {
        /// Table (file) label.
        table: String,
        /// The key.
        key: &'static str,
    },
    /// A metadata line is malformed or its value is not a finite number.
    #[error("{table}: row {row}: metadata `{key}` has invalid value `{value}`")]
    InvalidMetadata {
        /// Table (file) label.
        table: String,
        /// Line of the metadata entry (1-based).
        row: usize,
        /// The key.
        key: String,
        /// The offending text.
        value: String,
    },
    /// A gait event needed for a stride could not be found.
    #[error("gait event `{event}` not found between {from_s} s and {to_s} s")]
    MissingEvent {
        /// Which event.
        event: &'static str,
        /// Start of the searched interval (s).
        from_s: f64,
        /// End of the searched interval (s).
        to_s: f64,
    },
    /// Gait events are out of order or outside the record.
    #[error(
        "gait event `{event}` at {value_s} s outside the allowed interval [{min_s}, {max_s}] s"
    )]
    EventOutOfOrder {
        /// Which event.
        event: &'static str,
        /// Its time (s).
        value_s: f64,
        /// Earliest allowed time (s).
        min_s: f64,
        /// Latest allowed time (s).
        max_s: f64,
    },
    /// A value that must be finite was NaN or infinite.
    #[error("`{name}` must be finite, got {value}")]
    NonFinite {
        /// Name of the offending quantity.
        name: &'static str,
        /// The value received.
        value: f64,
    },
    /// A value that must be strictly positive was not.
    #[error("`{name}` must be > 0, got {value}")]
    NonPositive {
        /// Name of the offending quantity.
        name: &'static str,
        /// The value received.
        value: f64,
    },
    /// A value lies outside its allowed range.
    #[error("`{name}` = {value} outside [{min}, {max}]")]
    OutOfRange {
        /// Name of the offending quantity.
        name: &'static str,
        /// The value received.
        value: f64,
        /// Lower bound.
        min: f64,
        /// Upper bound.
        max: f64,
    },
    /// Series that must have one value per sample have different lengths.
    #[error("`{name}` has {got} samples, expected {expected}")]
    DimensionMismatch {
        /// Name of the offending series.
        name: &'static str,
        /// Expected number of samples.
        expected: usize,
        /// Number received.
        got: usize,
    },
    /// Too few samples for the requested operation.
    #[error("`{name}` needs at least {needed} samples, got {got}")]
    TooFewSamples {
        /// Name of the offending series or interval.
        name: &'static str,
        /// Minimum number needed.
        needed: usize,
        /// Number available.
        got: usize,
    },
    /// A quantity the analysis needs is absent from the record (e.g. moments in an angle-only record).
    #[error("record has no `{quantity}`")]
    MissingQuantity {
        /// The absent quantity.
        quantity: &'static str,
    },
    /// A storage-element design that cannot be fitted: an element without levers, or
    /// elements whose moments are linearly dependent over the fitted samples.
    #[error("storage design is degenerate: {what}")]
    DegenerateDesign {
        /// What is degenerate.
        what: &'static str,
    },
    /// A linear fit is undefined because the abscissa does not vary over the interval.
    #[error("fit `{name}` is degenerate: angle spread {spread_rad} rad over the interval")]
    DegenerateFit {
        /// Name of the fit.
        name: &'static str,
        /// Spread (max − min) of the joint angle over the interval (rad).
        spread_rad: f64,
    },
}

/// Result alias with the crate's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Returns `value` if finite, otherwise [`Error::NonFinite`].
///
/// # Errors
/// [`Error::NonFinite`] for NaN or ±∞.
pub fn ensure_finite(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::NonFinite { name, value })
    }
}

/// Returns `value` if finite and strictly positive.
///
/// # Errors
/// [`Error::NonFinite`] or [`Error::NonPositive`].
pub fn ensure_positive(name: &'static str, value: f64) -> Result<f64> {
    ensure_finite(name, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(Error::NonPositive { name, value })
    }
}
