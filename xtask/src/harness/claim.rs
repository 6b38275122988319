//! Claims (schema 2): what the report says, what we find, and why they differ.
//!
//! Every claim has a [`Kind`]:
//!
//! - [`Kind::Reproduction`]: a number, table entry or statement *the report prints*, cited by
//!   [`Claim::source`] (section, equation, table or figure). A numeric reproduction keeps the
//!   report's text of the number in [`Claim::printed`]; its [`Tolerance`] follows from that
//!   printed precision and is fixed in the experiment code, before the run. A qualitative
//!   reproduction is judged by a [`Criterion`] (a measure, a comparison and a threshold stated
//!   before the run). Verdicts: [`Verdict::Reproduced`] / [`Verdict::Differs`] (numbers),
//!   [`Verdict::Holds`] / [`Verdict::Fails`] (statements), [`Verdict::Skipped`].
//! - [`Kind::Check`]: a law or consistency test of ours (a ledger that closes, a Jacobian against
//!   finite differences, a value against a reference we computed) — no report value. Verdicts
//!   [`Verdict::Holds`] / [`Verdict::Fails`] / [`Verdict::Skipped`].
//! - [`Kind::Erratum`]: the report is wrong; [`Claim::derivation`] links the derivation. The
//!   verdict is [`Verdict::Differs`] (the printed form differs from the derived one).
//!
//! Every `differs` or `fails` carries a [`Cause`]. The verdict is always a function of the stored
//! values ([`Claim::judge`]), so a reader (and the test suite) can recompute it from
//! `claims.json`, and [`Claim::flipped`] shows that each comparison can fail.

use serde::{Deserialize, Serialize};

/// What kind of claim this is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, PartialOrd, Ord, Hash)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    /// A number, table entry or statement the report prints (with its source).
    Reproduction,
    /// A law or consistency test of ours; no report value.
    Check,
    /// The report is wrong; the derivation is linked.
    Erratum,
}

impl Kind {
    /// Lower-case name as in `claims.json`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Reproduction => "reproduction",
            Self::Check => "check",
            Self::Erratum => "erratum",
        }
    }
}

/// The verdict of a claim.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, PartialOrd, Ord, Hash)]
#[serde(rename_all = "lowercase")]
pub enum Verdict {
    /// A printed number: ours lies within the tolerance.
    Reproduced,
    /// A printed number (or an erratum): ours does not agree.
    Differs,
    /// A statement (reproduction) or a check: the criterion is met.
    Holds,
    /// A statement (reproduction) or a check: the criterion is not met.
    Fails,
    /// Not evaluated (the note says why).
    Skipped,
}

impl Verdict {
    /// Lower-case name as in `claims.json`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Reproduced => "reproduced",
            Self::Differs => "differs",
            Self::Holds => "holds",
            Self::Fails => "fails",
            Self::Skipped => "skipped",
        }
    }

    /// Whether this verdict needs a [`Cause`] (`differs`, `fails`).
    pub fn needs_cause(&self) -> bool {
        matches!(self, Self::Differs | Self::Fails)
    }
}

/// Tolerance of a numeric claim, chosen from the report's printed precision (a value printed
/// as `0.3623` gets `Abs(0.00005)`, see [`Tolerance::half_unit`]) *before* looking at ours.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Tolerance {
    /// `|ours − paper| ≤ abs`.
    #[serde(rename = "abs")]
    Abs(f64),
    /// `|ours − paper| ≤ rel · |paper|`.
    #[serde(rename = "rel")]
    Rel(f64),
    /// `ours ≤ bound` (a bound the report states, or the bound of a check).
    #[serde(rename = "bound")]
    Bound(f64),
}

impl Tolerance {
    /// Whether `ours` agrees with `paper` (for [`Tolerance::Bound`], `paper` is ignored).
    pub fn accepts(&self, paper: Option<f64>, ours: f64) -> bool {
        if !ours.is_finite() {
            return false;
        }
        match (*self, paper) {
            (Self::Bound(b), _) => ours <= b,
            (Self::Abs(a), Some(p)) if p.is_finite() => (ours - p).abs() <= a,
            (Self::Rel(r), Some(p)) if p.is_finite() => (ours - p).abs() <= r * p.abs(),
            _ => false,
        }
    }

    /// Half a unit of the last printed digit of `printed` (`"0.3623"` → `Abs(5e-5)`,
    /// `"35"` → `Abs(0.5)`, `"1.2e-3"` → `Abs(5e-5)`), the tolerance of a number read from the
    /// report at its printed precision. `None` when `printed` is not a number.
    pub fn half_unit(printed: &str) -> Option<Self> {
        half_unit_of_last_digit(printed).map(Self::Abs)
    }

    /// The absolute half-width of the accepted band around `paper` (`None` for a bound).
    pub fn half_width(&self, paper: f64) -> Option<f64> {
        match *self {
            Self::Abs(a) => Some(a),
            Self::Rel(r) => Some(r * paper.abs()),
            Self::Bound(_) => None,
        }
    }
}

/// A comparison of a [`Criterion`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Cmp {
    /// `measure ≤ threshold`
    #[serde(rename = "<=")]
    Le,
    /// `measure < threshold`
    #[serde(rename = "<")]
    Lt,
    /// `measure ≥ threshold`
    #[serde(rename = ">=")]
    Ge,
    /// `measure > threshold`
    #[serde(rename = ">")]
    Gt,
}

impl Cmp {
    /// `measure ⋚ threshold` (false for non-finite values).
    pub fn eval(&self, measure: f64, threshold: f64) -> bool {
        if !(measure.is_finite() && threshold.is_finite()) {
            return false;
        }
        match self {
            Self::Le => measure <= threshold,
            Self::Lt => measure < threshold,
            Self::Ge => measure >= threshold,
            Self::Gt => measure > threshold,
        }
    }

    /// The symbol (`<=`, `<`, `>=`, `>`).
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Le => "<=",
            Self::Lt => "<",
            Self::Ge => ">=",
            Self::Gt => ">",
        }
    }
}

/// The criterion of a qualitative claim, stated before the run: the claim holds iff
/// `measure cmp threshold`. Over a sweep the measure is the fraction of the sweep where the
/// statement holds ([`Criterion::fraction`]), so a partial result is reported as such.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Criterion {
    /// The rule in words: what is measured and over what ("fraction of the 30 (K, c) cells in
    /// which the compliant walker beats the rigid one").
    pub rule: String,
    /// The measured value.
    pub measure: f64,
    /// The comparison.
    pub cmp: Cmp,
    /// The threshold fixed before the run.
    pub threshold: f64,
}

impl Criterion {
    fn new(rule: impl Into<String>, measure: f64, cmp: Cmp, threshold: f64) -> Self {
        Self {
            rule: rule.into(),
            measure,
            cmp,
            threshold,
        }
    }

    /// Holds iff `measure ≥ threshold`.
    pub fn at_least(rule: impl Into<String>, measure: f64, threshold: f64) -> Self {
        Self::new(rule, measure, Cmp::Ge, threshold)
    }

    /// Holds iff `measure ≤ threshold`.
    pub fn at_most(rule: impl Into<String>, measure: f64, threshold: f64) -> Self {
        Self::new(rule, measure, Cmp::Le, threshold)
    }

    /// Holds iff `measure > threshold`.
    pub fn above(rule: impl Into<String>, measure: f64, threshold: f64) -> Self {
        Self::new(rule, measure, Cmp::Gt, threshold)
    }

    /// Holds iff `measure < threshold`.
    pub fn below(rule: impl Into<String>, measure: f64, threshold: f64) -> Self {
        Self::new(rule, measure, Cmp::Lt, threshold)
    }

    /// Over a sweep of `total` cases of which `passed` satisfy the statement: holds iff the
    /// fraction `passed / total` is at least `threshold` (fixed before the run; `1.0` for a
    /// statement the report makes of the whole sweep). `total = 0` gives measure NaN: fails.
    pub fn fraction(rule: impl Into<String>, passed: usize, total: usize, threshold: f64) -> Self {
        let measure = if total == 0 {
            f64::NAN
        } else {
            passed as f64 / total as f64
        };
        Self::new(rule, measure, Cmp::Ge, threshold)
    }

    /// Every one of `total` cases: [`Criterion::fraction`] with threshold 1.
    pub fn all(rule: impl Into<String>, passed: usize, total: usize) -> Self {
        Self::fraction(rule, passed, total, 1.0)
    }

    /// A single yes/no observation (measure 1 or 0, threshold 1). Prefer a measure with a
    /// margin ([`Criterion::at_least`]) or a fraction over a sweep where there is one.
    pub fn truth(rule: impl Into<String>, holds: bool) -> Self {
        Self::new(rule, if holds { 1.0 } else { 0.0 }, Cmp::Ge, 1.0)
    }

    /// Whether the criterion is met.
    pub fn holds(&self) -> bool {
        self.cmp.eval(self.measure, self.threshold)
    }
}

/// Why a claim `differs` (or `fails`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case")]
pub enum Cause {
    /// The report is wrong: the id of the erratum claim that derives it.
    Erratum {
        /// Id of the erratum claim (`chN.erratum.<name>`).
        erratum: String,
    },
    /// Different data: which data differ and how.
    Data {
        /// Which data differ from the report's, and how.
        detail: String,
    },
    /// An open modelling choice of ours.
    ModelChoice {
        /// The choice (what the report leaves open and what we chose).
        choice: String,
        /// The section of `docs/models/` that documents it (`docs/models/x.md#anchor`).
        doc: String,
        /// The measured sensitivity of the claim to the choice, and whether its range spans the
        /// report's value.
        sensitivity: String,
    },
    /// Nobody has explained the difference yet: what was tried.
    Unexplained {
        /// What was tried.
        tried: String,
    },
}

impl Cause {
    /// The tag as in `claims.json` (`erratum`, `data`, `model-choice`, `unexplained`).
    pub fn tag(&self) -> &'static str {
        match self {
            Self::Erratum { .. } => "erratum",
            Self::Data { .. } => "data",
            Self::ModelChoice { .. } => "model-choice",
            Self::Unexplained { .. } => "unexplained",
        }
    }

    /// `Erratum { erratum }`.
    pub fn erratum(id: impl Into<String>) -> Self {
        Self::Erratum { erratum: id.into() }
    }

    /// `Data { detail }`.
    pub fn data(detail: impl Into<String>) -> Self {
        Self::Data {
            detail: detail.into(),
        }
    }

    /// `ModelChoice { choice, doc, sensitivity }`.
    pub fn model_choice(
        choice: impl Into<String>,
        doc: impl Into<String>,
        sensitivity: impl Into<String>,
    ) -> Self {
        Self::ModelChoice {
            choice: choice.into(),
            doc: doc.into(),
            sensitivity: sensitivity.into(),
        }
    }

    /// `Unexplained { tried }`.
    pub fn unexplained(tried: impl Into<String>) -> Self {
        Self::Unexplained {
            tried: tried.into(),
        }
    }

    /// Human-readable one-liner for tables.
    pub fn summary(&self) -> String {
        match self {
            Self::Erratum { erratum } => format!("erratum `{erratum}`"),
            Self::Data { detail } => format!("data: {detail}"),
            Self::ModelChoice {
                choice,
                doc,
                sensitivity,
            } => format!("model choice: {choice} ({doc}); sensitivity: {sensitivity}"),
            Self::Unexplained { tried } => format!("unexplained; tried: {tried}"),
        }
    }
}

/// One claim: a reproduction of the report, a check of ours, or an erratum.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Claim {
    /// Stable id, e.g. `ch2.table_2_1.gamma_0.009.eig_1`; errata: `chN.erratum.<name>`.
    pub id: String,
    /// Chapter of the report.
    pub chapter: u32,
    /// Reproduction, check or erratum.
    pub kind: Kind,
    /// Where the report says it (section, equation, table or figure), e.g. `§2.2.3, Table 2.1`.
    /// Present for reproductions and errata.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
    /// What is claimed (one sentence; for errata the printed and the derived form).
    pub what: String,
    /// The report's text of the number (`"-0.3623"`), for numeric reproductions and errata.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub printed: Option<String>,
    /// The report's value (parsed from `printed`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub paper: Option<f64>,
    /// A reference value of ours that a check compares with (never a report value).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reference: Option<f64>,
    /// Our value from this run.
    pub ours: Option<f64>,
    /// Unit of `paper`, `reference` and `ours` (`""` for dimensionless).
    pub unit: String,
    /// Tolerance of a numeric comparison.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<Tolerance>,
    /// Criterion of a qualitative claim.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub criterion: Option<Criterion>,
    /// The verdict, derived from the above ([`Claim::judge`]).
    pub verdict: Verdict,
    /// Why it differs (present iff the verdict is `differs` or `fails`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cause: Option<Cause>,
    /// Errata: link to the derivation (`docs/errata/x.md#anchor`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub derivation: Option<String>,
    /// What is specific to this claim (the experiment's shared note is in the report once).
    pub note: String,
}

impl Claim {
    fn base(id: String, chapter: u32, kind: Kind, what: String, unit: String) -> Self {
        Self {
            id,
            chapter,
            kind,
            source: None,
            what,
            printed: None,
            paper: None,
            reference: None,
            ours: None,
            unit,
            tolerance: None,
            criterion: None,
            verdict: Verdict::Skipped,
            cause: None,
            derivation: None,
            note: String::new(),
        }
    }

    /// A reproduction of a number the report prints at `source`: `printed` is the report's
    /// text of it (its value is `paper`), `tolerance` follows from that printed precision.
    /// Verdict: reproduced iff the tolerance accepts ours.
    #[allow(clippy::too_many_arguments)]
    pub fn reproduce(
        id: impl Into<String>,
        chapter: u32,
        source: impl Into<String>,
        what: impl Into<String>,
        printed: impl Into<String>,
        ours: f64,
        unit: impl Into<String>,
        tolerance: Tolerance,
    ) -> Self {
        let printed = printed.into();
        let mut c = Self::base(
            id.into(),
            chapter,
            Kind::Reproduction,
            what.into(),
            unit.into(),
        );
        c.source = Some(source.into());
        c.paper = parse_printed(&printed);
        c.printed = Some(printed);
        c.ours = finite(ours);
        c.tolerance = Some(tolerance);
        c.verdict = c.compute().unwrap_or(Verdict::Differs);
        c
    }

    /// A reproduction of a statement the report makes at `source`, judged by `criterion`.
    pub fn statement(
        id: impl Into<String>,
        chapter: u32,
        source: impl Into<String>,
        what: impl Into<String>,
        criterion: Criterion,
    ) -> Self {
        let mut c = Self::base(
            id.into(),
            chapter,
            Kind::Reproduction,
            what.into(),
            String::new(),
        );
        c.source = Some(source.into());
        c.ours = finite(criterion.measure);
        c.criterion = Some(criterion);
        c.verdict = c.compute().unwrap_or(Verdict::Fails);
        c
    }

    /// A check of ours: `ours` against a `reference` we computed (never a report value).
    pub fn check_close(
        id: impl Into<String>,
        chapter: u32,
        what: impl Into<String>,
        reference: f64,
        ours: f64,
        unit: impl Into<String>,
        tolerance: Tolerance,
    ) -> Self {
        let mut c = Self::base(id.into(), chapter, Kind::Check, what.into(), unit.into());
        c.reference = finite(reference);
        c.ours = finite(ours);
        c.tolerance = Some(tolerance);
        c.verdict = c.compute().unwrap_or(Verdict::Fails);
        c
    }

    /// A check of ours: `ours ≤ bound` (a residual at round-off, an error below a bound).
    pub fn check_bound(
        id: impl Into<String>,
        chapter: u32,
        what: impl Into<String>,
        ours: f64,
        bound: f64,
        unit: impl Into<String>,
    ) -> Self {
        let mut c = Self::base(id.into(), chapter, Kind::Check, what.into(), unit.into());
        c.ours = finite(ours);
        c.tolerance = Some(Tolerance::Bound(bound));
        c.verdict = c.compute().unwrap_or(Verdict::Fails);
        c
    }

    /// A check of ours judged by `criterion`.
    pub fn check(
        id: impl Into<String>,
        chapter: u32,
        what: impl Into<String>,
        criterion: Criterion,
    ) -> Self {
        let mut c = Self::base(id.into(), chapter, Kind::Check, what.into(), String::new());
        c.ours = finite(criterion.measure);
        c.criterion = Some(criterion);
        c.verdict = c.compute().unwrap_or(Verdict::Fails);
        c
    }

    /// An erratum: at `source` the report prints `printed`, the derivation
    /// (`derivation`: `docs/errata/x.md#anchor`) gives `derived`. Id `chN.erratum.<name>`.
    pub fn erratum(
        chapter: u32,
        name: &str,
        source: impl Into<String>,
        printed: &str,
        derived: &str,
        derivation: impl Into<String>,
    ) -> Self {
        let mut c = Self::base(
            format!("ch{chapter}.erratum.{name}"),
            chapter,
            Kind::Erratum,
            format!("printed: {printed} — derived: {derived}"),
            String::new(),
        );
        c.source = Some(source.into());
        c.derivation = Some(derivation.into());
        c.verdict = Verdict::Differs;
        c
    }

    /// An erratum about a number: at `source` the report prints `printed`; the formula or
    /// data it states gives `ours`.
    #[allow(clippy::too_many_arguments)]
    pub fn erratum_value(
        chapter: u32,
        name: &str,
        source: impl Into<String>,
        what: impl Into<String>,
        printed: impl Into<String>,
        ours: f64,
        unit: impl Into<String>,
        derivation: impl Into<String>,
    ) -> Self {
        let printed = printed.into();
        let mut c = Self::base(
            format!("ch{chapter}.erratum.{name}"),
            chapter,
            Kind::Erratum,
            what.into(),
            unit.into(),
        );
        c.source = Some(source.into());
        c.paper = parse_printed(&printed);
        c.printed = Some(printed);
        c.ours = finite(ours);
        c.derivation = Some(derivation.into());
        c.verdict = Verdict::Differs;
        c
    }

    /// A reproduction that was not evaluated (the reason goes in `note`, e.g.
    /// [`super::GAIT_DATA_NOT_SUPPLIED`]). `printed` is the report's number, if any.
    pub fn skipped(
        id: impl Into<String>,
        chapter: u32,
        source: impl Into<String>,
        what: impl Into<String>,
        printed: Option<&str>,
        unit: impl Into<String>,
        reason: impl Into<String>,
    ) -> Self {
        let mut c = Self::base(
            id.into(),
            chapter,
            Kind::Reproduction,
            what.into(),
            unit.into(),
        );
        c.source = Some(source.into());
        if let Some(p) = printed {
            c.paper = parse_printed(p);
            c.printed = Some(p.to_string());
        }
        c.verdict = Verdict::Skipped;
        c.note = reason.into();
        c
    }

    /// Attach the cause of a difference. Kept only when the verdict is `differs` or `fails`
    /// (a cause written for the case the comparison fails is dropped when it does not).
    #[must_use]
    pub fn because(mut self, cause: Cause) -> Self {
        if self.verdict.needs_cause() && self.kind != Kind::Erratum {
            self.cause = Some(cause);
        }
        self
    }

    /// Set the claim's own note (what is specific to it).
    #[must_use]
    pub fn note(mut self, note: impl Into<String>) -> Self {
        self.note = note.into();
        self
    }

    /// Widen a reproduction's tolerance beyond the printed precision, with the reason in the
    /// note (e.g. a value read off a figure). The verdict is re-derived.
    #[must_use]
    pub fn with_tolerance(mut self, tolerance: Tolerance) -> Self {
        self.tolerance = Some(tolerance);
        if let Some(v) = self.compute().filter(|_| self.verdict != Verdict::Skipped) {
            self.verdict = v;
            if !v.needs_cause() {
                self.cause = None;
            }
        }
        self
    }

    /// Whether this claim is an erratum.
    pub fn is_erratum(&self) -> bool {
        self.kind == Kind::Erratum
    }

    /// The verdict recomputed from the stored values (`None` for errata and skipped claims,
    /// whose verdicts are not comparisons).
    pub fn judge(&self) -> Option<Verdict> {
        if self.kind == Kind::Erratum || self.verdict == Verdict::Skipped {
            return None;
        }
        self.compute()
    }

    /// The verdict that follows from the values (whatever the stored verdict is).
    fn compute(&self) -> Option<Verdict> {
        if self.kind == Kind::Erratum {
            return None;
        }
        if let Some(cr) = &self.criterion {
            return Some(if cr.holds() {
                Verdict::Holds
            } else {
                Verdict::Fails
            });
        }
        let tol = self.tolerance?;
        let against = match self.kind {
            Kind::Check => self.reference,
            _ => self.paper,
        };
        let ok = self.ours.is_some_and(|o| tol.accepts(against, o));
        Some(match (self.kind, ok) {
            (Kind::Reproduction, true) => Verdict::Reproduced,
            (Kind::Reproduction, false) => Verdict::Differs,
            (_, true) => Verdict::Holds,
            (_, false) => Verdict::Fails,
        })
    }

    /// A copy with our value (or the criterion's measure) moved to the other side of the
    /// tolerance or threshold: its [`Claim::judge`] differs from this claim's verdict. Shows
    /// the comparison can fail (and can pass). `None` for errata and skipped claims.
    pub fn flipped(&self) -> Option<Self> {
        let v = self.judge()?;
        let mut c = self.clone();
        let passes = !v.needs_cause();
        if let Some(cr) = &mut c.criterion {
            cr.measure = flip_across(cr.measure, cr.cmp, cr.threshold, passes);
            c.ours = finite(cr.measure);
        } else {
            let tol = c.tolerance?;
            let against = match c.kind {
                Kind::Check => c.reference,
                _ => c.paper,
            };
            c.ours = Some(match tol {
                Tolerance::Bound(b) => {
                    if passes {
                        b + b.abs().max(1e-300)
                    } else {
                        b
                    }
                }
                Tolerance::Abs(_) | Tolerance::Rel(_) => {
                    let p = against?;
                    let w = tol.half_width(p)?;
                    if passes {
                        p + 2.0 * w + p.abs().max(1.0) * 1e-9
                    } else {
                        p
                    }
                }
            });
        }
        c.verdict = c.judge()?;
        Some(c)
    }
}

fn flip_across(_measure: f64, cmp: Cmp, threshold: f64, passes: bool) -> f64 {
    let step = threshold.abs().max(1.0);
    match (cmp, passes) {
        // currently passes: move to the failing side
        (Cmp::Ge | Cmp::Gt, true) => threshold - step,
        (Cmp::Le | Cmp::Lt, true) => threshold + step,
        // currently fails (or NaN): move to the passing side
        (Cmp::Ge, false) | (Cmp::Le, false) => threshold,
        (Cmp::Gt, false) => threshold + step,
        (Cmp::Lt, false) => threshold - step,
    }
}

fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// Normalise a number as printed in the report: Unicode minus, thin spaces, a trailing `%`.
fn normalise_printed(printed: &str) -> String {
    printed
        .trim()
        .replace(['−', '–'], "-")
        .replace(['\u{2009}', '\u{202f}', ' '], "")
        .trim_end_matches('%')
        .to_string()
}

/// The value of a number printed in the report (`"-0.3623"`, `"−0.07"`, `"54 %"` → 54,
/// `"1e-10"`, `"10^{-10}"`). `None` if it is not a number.
pub fn parse_printed(printed: &str) -> Option<f64> {
    let s = normalise_printed(printed);
    if let Some(rest) = s.strip_prefix("10^") {
        let e = rest.trim_matches(|c| c == '{' || c == '}');
        return e.parse::<i32>().ok().map(|e| 10f64.powi(e));
    }
    s.parse::<f64>().ok().filter(|x| x.is_finite())
}

/// Half a unit of the last printed digit (`"0.3623"` → 5e-5; `"35"` → 0.5; `"2.4e3"` → 50).
pub fn half_unit_of_last_digit(printed: &str) -> Option<f64> {
    let s = normalise_printed(printed);
    parse_printed(printed)?;
    let (mantissa, exp) = match s.find(['e', 'E']) {
        Some(i) => (&s[..i], s[i + 1..].parse::<i32>().ok()?),
        None => (s.as_str(), 0),
    };
    let decimals = mantissa
        .find('.')
        .map(|i| (mantissa.len() - i - 1) as i32)
        .unwrap_or(0);
    Some(0.5 * 10f64.powi(exp - decimals))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn printed_numbers_and_their_precision() {
        assert_eq!(parse_printed("−0.3623"), Some(-0.3623));
        assert_eq!(parse_printed("54 %"), Some(54.0));
        assert_eq!(parse_printed("10^{-10}"), Some(1e-10));
        assert_eq!(parse_printed("abc"), None);
        assert_eq!(half_unit_of_last_digit("-0.3623"), Some(0.5 * 1e-4));
        assert_eq!(half_unit_of_last_digit("35"), Some(0.5));
        assert_eq!(half_unit_of_last_digit("2.4e3"), Some(50.0));
    }

    #[test]
    fn verdicts_follow_the_values_and_flip() {
        let c = Claim::reproduce(
            "ch9.a",
            9,
            "Table 9.1",
            "w",
            "0.35",
            0.352,
            "J/kg",
            Tolerance::Abs(0.005),
        );
        assert_eq!(c.verdict, Verdict::Reproduced);
        let f = c.flipped().unwrap();
        assert_eq!(f.verdict, Verdict::Differs);
        let d = Claim::reproduce(
            "ch9.b",
            9,
            "Table 9.1",
            "w",
            "0.35",
            0.36,
            "J/kg",
            Tolerance::Abs(0.005),
        )
        .because(Cause::unexplained("nothing yet"));
        assert_eq!(d.verdict, Verdict::Differs);
        assert!(d.cause.is_some());
        assert_eq!(d.flipped().unwrap().verdict, Verdict::Reproduced);
        // a cause is dropped when the comparison agrees
        assert!(c.clone().because(Cause::data("x")).cause.is_none());
        let s = Claim::statement(
            "ch9.c",
            9,
            "§9",
            "s",
            Criterion::fraction("cells where it holds", 9, 10, 0.9),
        );
        assert_eq!(s.verdict, Verdict::Holds);
        assert_eq!(s.flipped().unwrap().verdict, Verdict::Fails);
        let k = Claim::check_bound("ch9.d", 9, "residual", 1e-14, 1e-9, "");
        assert_eq!(k.verdict, Verdict::Holds);
        assert_eq!(k.flipped().unwrap().verdict, Verdict::Fails);
        let n = Claim::reproduce(
            "ch9.e",
            9,
            "§9",
            "w",
            "2.0",
            f64::NAN,
            "",
            Tolerance::Rel(1.0),
        );
        assert_eq!(n.verdict, Verdict::Differs);
        assert_eq!(n.ours, None);
        let e = Claim::erratum(9, "sign", "(9.1)", "+a", "−a", "docs/errata.md#sign");
        assert!(e.is_erratum());
        assert_eq!(e.verdict, Verdict::Differs);
        assert!(e.flipped().is_none());
    }
}
