//! Units and plausibility ranges of the quantities read from tables.
//!
//! Every column the Appendix A reader uses is read with its unit (from the table's unit row,
//! or for table A.1 from its title, e.g. `(cm)`), converted to the crate's units, and checked
//! against the range below; a unit the column does not accept is an
//! [`Error::UnsupportedUnit`](crate::Error::UnsupportedUnit), a value outside its range an
//! [`Error::Implausible`](crate::Error::Implausible), both naming table, row and column.
//!
//! The readers of the crate's own CSV schema ([`read_cycle_csv`](crate::read_cycle_csv),
//! [`read_time_csv`](crate::read_time_csv)), whose units are part of the column names, check
//! the same ranges and spans after conversion, and the `time_s` steps against the frame
//! spacings below.
//!
//! The ranges bound *walking* by an adult (Winter 2009; Perry & Burnfield 2010) with a wide
//! margin: they reject values in the wrong unit (degrees read as radians, millimetres as
//! centimetres, N·m as N·m/kg) and corrupted cells, not unusual gait. `min_span` (the smallest
//! plausible `max − min` of the column over the trial) catches the opposite error (radians
//! read as degrees, values per kg labelled as totals), whose cells are each in range.
//!
//! | quantity | accepted units | range (crate unit) | min. span |
//! |---|---|---|---|
//! | time | `S`, `MS` | frame spacing 1 ms – 0.1 s | — |
//! | knee flexion | `DEG`, `RAD` | −30° … 150° | 20° |
//! | ankle dorsiflexion | `DEG`, `RAD` | −60° … 60° | 10° |
//! | angular velocity | `R/S`, `RAD/S`, `DEG/S` | ±40 rad/s | — |
//! | joint moment | `N.M` (÷ body mass), `N.M/KG` | ±5 N·m/kg | 0.2 N·m/kg |
//! | vertical ground reaction force | `N` (÷ body mass), `N/KG` | −2 … 30 N/kg | 4 N/kg |
//! | joint power | `W` (÷ body mass), `W/KG` | ±30 W/kg | 0.1 W/kg |
//! | marker x (walking direction) | `M`, `CM`, `MM` | −20 … 50 m | 0.3 m |
//! | hip marker height | `M`, `CM`, `MM` | 0.4 … 1.5 m | — |
//! | heel marker height | `M`, `CM`, `MM` | −0.1 … 0.8 m | 0.05 m |

/// The physical dimension of a column, which fixes the units it accepts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dimension {
    /// Time (s).
    Time,
    /// Angle (rad).
    Angle,
    /// Angular velocity (rad/s).
    AngularVelocity,
    /// Length (m).
    Length,
    /// Moment per body mass (N·m/kg).
    MomentPerKg,
    /// Force per body mass (N/kg).
    ForcePerKg,
    /// Power per body mass (W/kg).
    PowerPerKg,
}

impl Dimension {
    /// The units accepted, as written in the tables (upper case).
    pub fn accepted(self) -> &'static str {
        match self {
            Self::Time => "S, MS",
            Self::Angle => "DEG, RAD",
            Self::AngularVelocity => "R/S, RAD/S, DEG/S",
            Self::Length => "M, CM, MM",
            Self::MomentPerKg => "N.M, N.M/KG",
            Self::ForcePerKg => "N, N/KG",
            Self::PowerPerKg => "W, W/KG",
        }
    }

    /// The factor from `unit` (normalised: upper case, no spaces) to the crate's unit, for a
    /// subject of `body_mass_kg`; `None` if the unit is not accepted.
    pub fn factor(self, unit: &str, body_mass_kg: f64) -> Option<f64> {
        let u: String = unit
            .chars()
            .filter(|c| !c.is_whitespace())
            .map(|c| if c == '·' || c == '*' { '.' } else { c })
            .collect::<String>()
            .to_uppercase();
        let per_kg = 1.0 / body_mass_kg;
        let deg = std::f64::consts::PI / 180.0;
        Some(match (self, u.as_str()) {
            (Self::Time, "S") => 1.0,
            (Self::Time, "MS") => 1e-3,
            (Self::Angle, "DEG") => deg,
            (Self::Angle, "RAD") => 1.0,
            (Self::AngularVelocity, "R/S" | "RAD/S") => 1.0,
            (Self::AngularVelocity, "DEG/S") => deg,
            (Self::Length, "M") => 1.0,
            (Self::Length, "CM") => 0.01,
            (Self::Length, "MM") => 0.001,
            (Self::MomentPerKg, "N.M" | "NM") => per_kg,
            (Self::MomentPerKg, "N.M/KG" | "NM/KG") => 1.0,
            (Self::ForcePerKg, "N") => per_kg,
            (Self::ForcePerKg, "N/KG") => 1.0,
            (Self::PowerPerKg, "W") => per_kg,
            (Self::PowerPerKg, "W/KG") => 1.0,
            _ => return None,
        })
    }
}

/// A quantity read from a table: its dimension and plausible range (in the crate's unit).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plausible {
    /// What the column holds (for errors), e.g. `knee flexion`.
    pub quantity: &'static str,
    /// Its dimension.
    pub dimension: Dimension,
    /// The crate's unit, for errors.
    pub unit: &'static str,
    /// Smallest plausible value.
    pub min: f64,
    /// Largest plausible value.
    pub max: f64,
    /// Smallest plausible `max − min` over the trial (0: not checked).
    pub min_span: f64,
}

const DEG: f64 = std::f64::consts::PI / 180.0;

/// Knee flexion (rad): −30° … 150°, spanning at least 20° over a walking trial.
pub const KNEE_ANGLE: Plausible = Plausible {
    quantity: "knee flexion",
    dimension: Dimension::Angle,
    unit: "rad",
    min: -30.0 * DEG,
    max: 150.0 * DEG,
    min_span: 20.0 * DEG,
};
/// Ankle dorsiflexion (rad): −60° … 60°, spanning at least 10°.
pub const ANKLE_ANGLE: Plausible = Plausible {
    quantity: "ankle dorsiflexion",
    dimension: Dimension::Angle,
    unit: "rad",
    min: -60.0 * DEG,
    max: 60.0 * DEG,
    min_span: 10.0 * DEG,
};
/// Joint or segment angular velocity (rad/s): ±40 rad/s.
pub const ANGULAR_VELOCITY: Plausible = Plausible {
    quantity: "angular velocity",
    dimension: Dimension::AngularVelocity,
    unit: "rad/s",
    min: -40.0,
    max: 40.0,
    min_span: 0.0,
};
/// Joint moment per body mass (N·m/kg): ±5, spanning at least 0.2 N·m/kg.
pub const MOMENT: Plausible = Plausible {
    quantity: "joint moment",
    dimension: Dimension::MomentPerKg,
    unit: "N·m/kg",
    min: -5.0,
    max: 5.0,
    min_span: 0.2,
};
/// Vertical ground reaction force per body mass (N/kg): −2 … 30 (3 body weights), spanning at
/// least 4 N/kg (the foot bears weight in the trial).
pub const VERTICAL_GRF: Plausible = Plausible {
    quantity: "vertical ground reaction force",
    dimension: Dimension::ForcePerKg,
    unit: "N/kg",
    min: -2.0,
    max: 30.0,
    min_span: 4.0,
};
/// Joint power per body mass (W/kg): ±30, spanning at least 0.1 W/kg.
pub const POWER: Plausible = Plausible {
    quantity: "joint power",
    dimension: Dimension::PowerPerKg,
    unit: "W/kg",
    min: -30.0,
    max: 30.0,
    min_span: 0.1,
};
/// Marker position in the walking direction (m): −20 … 50 m (a gait laboratory), spanning at
/// least 0.3 m (the subject walks).
pub const MARKER_X: Plausible = Plausible {
    quantity: "marker position x",
    dimension: Dimension::Length,
    unit: "m",
    min: -20.0,
    max: 50.0,
    min_span: 0.3,
};
/// Hip marker height (m): 0.4 … 1.5 m.
pub const HIP_HEIGHT: Plausible = Plausible {
    quantity: "hip marker height",
    dimension: Dimension::Length,
    unit: "m",
    min: 0.4,
    max: 1.5,
    min_span: 0.0,
};
/// Heel marker height (m): −0.1 … 0.8 m, spanning at least 5 cm (the heel lifts in swing).
pub const HEEL_HEIGHT: Plausible = Plausible {
    quantity: "heel marker height",
    dimension: Dimension::Length,
    unit: "m",
    min: -0.1,
    max: 0.8,
    min_span: 0.05,
};
/// A printed time (s), checked through the frame spacing: [`MIN_FRAME_SPACING_S`] …
/// [`MAX_FRAME_SPACING_S`].
pub const TIME: Plausible = Plausible {
    quantity: "time",
    dimension: Dimension::Time,
    unit: "s",
    min: -1e4,
    max: 1e4,
    min_span: 0.0,
};
/// Smallest plausible frame spacing (s): 1 kHz.
pub const MIN_FRAME_SPACING_S: f64 = 1e-3;
/// Largest plausible frame spacing (s): 10 Hz.
pub const MAX_FRAME_SPACING_S: f64 = 0.1;

/// Checks the values `v` of one column (already in the crate's unit) against `q`: every value
/// finite and in `[q.min, q.max]`, and `max − min ≥ q.min_span`. `line(i)` is the line of value
/// `i` in the file, `column` the 1-based cell position.
///
/// # Errors
/// [`Error::Implausible`](crate::Error::Implausible) naming the first value out of range,
/// [`Error::ImplausibleSpan`](crate::Error::ImplausibleSpan) naming the row of the largest value.
pub(crate) fn check_column(
    q: &Plausible,
    v: &[f64],
    table: &str,
    column: usize,
    header: &dyn Fn() -> String,
    line: &dyn Fn(usize) -> usize,
) -> crate::Result<()> {
    for (i, &x) in v.iter().enumerate() {
        if !(x.is_finite() && q.min <= x && x <= q.max) {
            return Err(crate::Error::Implausible {
                table: table.to_owned(),
                row: line(i),
                column,
                header: header(),
                quantity: q.quantity,
                value: x,
                unit: q.unit,
                min: q.min,
                max: q.max,
            });
        }
    }
    if q.min_span > 0.0 && !v.is_empty() {
        let (imax, hi) = v
            .iter()
            .copied()
            .enumerate()
            .fold(
                (0, f64::NEG_INFINITY),
                |a, (i, x)| if x > a.1 { (i, x) } else { a },
            );
        let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
        if hi - lo < q.min_span {
            return Err(crate::Error::ImplausibleSpan {
                table: table.to_owned(),
                row: line(imax),
                column,
                header: header(),
                quantity: q.quantity,
                span: hi - lo,
                min_span: q.min_span,
                unit: q.unit,
            });
        }
    }
    Ok(())
}
