//! The crate's own CSV schema for gait records.
//!
//! ```text
//! # body_mass_kg = 56.7            metadata lines: `# key = value` (before the header)
//! # stride_time_s = 1.1396         per-% files: stride time; per-time files: see below
//! # toe_off_pct = 60.9             optional events (per-% files)
//! pct_cycle,knee_flexion_deg,ankle_dorsiflexion_deg,knee_moment_n_m_per_kg,...
//! 0,3.97,0.02,...
//! ```
//! Per-time files start with a `time_s` column and need `heel_strike_s` and
//! `next_heel_strike_s` (optional `toe_off_s`, `push_off_s`) instead of `stride_time_s`.
//!
//! Recognised columns (others are ignored; empty cells are errors):
//! ```text
//! knee_flexion_rad | knee_flexion_deg                    (required)
//! ankle_dorsiflexion_rad | ankle_dorsiflexion_deg        (required)
//! knee_moment_n_m_per_kg, ankle_moment_n_m_per_kg        extensor / plantarflexor +
//! knee_power_w_per_kg, ankle_power_w_per_kg              generation +
//! vertical_grf_n_per_kg | grf_y_BW                       (BW = body weights, × 9.80665 N/kg)
//! ```
//! Metadata absent from the file can be supplied by the caller ([`CsvMeta`]); the file wins.
//! Errors name the row (line) and column.

use crate::csv::{Record, parse, parse_f64};
use crate::error::{Error, Result};
use crate::plausible::{self, Plausible};
use crate::record::{CycleRecord, GaitEvents, GaitRecord, JointSeries};

/// Standard gravity g₀ = 9.806 65 m/s² (exact by definition: 3rd CGPM, 1901), to convert body
/// weights to N/kg. The workspace has one value of g, `phs_core`'s `STANDARD_GRAVITY`; this
/// crate depends on no workspace crate, so it defines the constant itself, and a workspace test
/// checks that both are the same `f64`.
pub const STANDARD_GRAVITY: f64 = 9.806_65;

/// Metadata of a gait CSV file; `None` = not given.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CsvMeta {
    /// Body mass (kg).
    pub body_mass_kg: Option<f64>,
    /// Stride time (s), per-% files.
    pub stride_time_s: Option<f64>,
    /// Toe-off (% of cycle), per-% files.
    pub toe_off_pct: Option<f64>,
    /// Push-off (% of cycle), per-% files.
    pub push_off_pct: Option<f64>,
    /// Heel strike (s), per-time files.
    pub heel_strike_s: Option<f64>,
    /// Next heel strike (s), per-time files.
    pub next_heel_strike_s: Option<f64>,
    /// Toe-off (s), per-time files.
    pub toe_off_s: Option<f64>,
    /// Push-off (s), per-time files.
    pub push_off_s: Option<f64>,
}

impl CsvMeta {
    fn slot(&mut self, key: &str) -> Option<&mut Option<f64>> {
        Some(match key {
            "body_mass_kg" => &mut self.body_mass_kg,
            "stride_time_s" => &mut self.stride_time_s,
            "toe_off_pct" => &mut self.toe_off_pct,
            "push_off_pct" => &mut self.push_off_pct,
            "heel_strike_s" => &mut self.heel_strike_s,
            "next_heel_strike_s" => &mut self.next_heel_strike_s,
            "toe_off_s" => &mut self.toe_off_s,
            "push_off_s" => &mut self.push_off_s,
            _ => return None,
        })
    }
    fn or(self, d: &CsvMeta) -> CsvMeta {
        CsvMeta {
            body_mass_kg: self.body_mass_kg.or(d.body_mass_kg),
            stride_time_s: self.stride_time_s.or(d.stride_time_s),
            toe_off_pct: self.toe_off_pct.or(d.toe_off_pct),
            push_off_pct: self.push_off_pct.or(d.push_off_pct),
            heel_strike_s: self.heel_strike_s.or(d.heel_strike_s),
            next_heel_strike_s: self.next_heel_strike_s.or(d.next_heel_strike_s),
            toe_off_s: self.toe_off_s.or(d.toe_off_s),
            push_off_s: self.push_off_s.or(d.push_off_s),
        }
    }
}

struct Parsed {
    meta: CsvMeta,
    header: Vec<String>,
    header_line: usize,
    rows: Vec<Record>,
    label: String,
}

fn split(label: &str, text: &str) -> Result<Parsed> {
    let mut meta = CsvMeta::default();
    let mut body = String::new();
    let mut first_body_line = 1;
    let mut in_meta = true;
    for (i, line) in text.lines().enumerate() {
        let t = line.trim();
        if in_meta && (t.starts_with('#') || t.is_empty()) {
            if let Some((k, v)) = t.strip_prefix('#').and_then(|kv| kv.split_once('=')) {
                let (k, v) = (k.trim(), v.trim());
                let bad = || Error::InvalidMetadata {
                    table: label.to_owned(),
                    row: i + 1,
                    key: k.to_owned(),
                    value: v.to_owned(),
                };
                let slot = meta.slot(k).ok_or_else(bad)?;
                *slot = Some(parse_f64(v).ok_or_else(bad)?);
            }
            first_body_line = i + 2;
            continue;
        }
        in_meta = false;
        body.push_str(line);
        body.push('\n');
    }
    let mut recs = parse(label, &body)?;
    for r in &mut recs {
        r.line += first_body_line - 1;
    }
    let mut it = recs.into_iter().filter(|r| !r.is_blank());
    let header_record = it.next().ok_or(Error::MissingHeader {
        table: label.to_owned(),
        expected: "pct_cycle or time_s",
    })?;
    let header_line = header_record.line;
    let header = header_record
        .cells
        .iter()
        .map(|c| c.trim().to_owned())
        .collect();
    Ok(Parsed {
        meta,
        header,
        header_line,
        rows: it.collect(),
        label: label.to_owned(),
    })
}

impl Parsed {
    fn col<'n>(&self, names: &[&'n str]) -> Option<(usize, &'n str)> {
        names.iter().find_map(|n| {
            self.header
                .iter()
                .position(|h| h.eq_ignore_ascii_case(n))
                .map(|i| (i, *n))
        })
    }
    fn values(&self, c: usize) -> Result<Vec<f64>> {
        self.rows
            .iter()
            .map(|r| {
                let s = r.cell(c);
                if s.is_empty() {
                    return Err(Error::MissingValue {
                        table: self.label.clone(),
                        row: r.line,
                        column: c + 1,
                        header: self.header[c].clone(),
                    });
                }
                parse_f64(s).ok_or_else(|| Error::NonNumeric {
                    table: self.label.clone(),
                    row: r.line,
                    column: c + 1,
                    header: self.header[c].clone(),
                    value: s.to_owned(),
                })
            })
            .collect()
    }
    fn required<'n>(&self, names: &[&'n str]) -> Result<(Vec<f64>, &'n str)> {
        let (c, n) = self.col(names).ok_or_else(|| Error::MissingColumn {
            table: self.label.clone(),
            row: self.header_line,
            column: names.join(" | "),
        })?;
        Ok((self.values(c)?, n))
    }
    fn optional(&self, name: &str) -> Result<Option<Vec<f64>>> {
        self.col(&[name]).map(|(c, _)| self.values(c)).transpose()
    }
    /// Checks the converted values `v` of the column named one of `names` against `q`
    /// (range and span, as for the Appendix A tables).
    fn plausible(&self, names: &[&str], q: &Plausible, v: Vec<f64>) -> Result<Vec<f64>> {
        let c = self.col(names).map_or(0, |x| x.0);
        let header = || self.header[c].clone();
        plausible::check_column(q, &v, &self.label, c + 1, &header, &|i| self.rows[i].line)?;
        Ok(v)
    }
    fn optional_checked(&self, name: &str, q: &Plausible) -> Result<Option<Vec<f64>>> {
        self.optional(name)?
            .map(|v| self.plausible(&[name], q, v))
            .transpose()
    }
    /// The time axis `time_s`, increasing, with a plausible sampling interval
    /// ([`plausible::MIN_FRAME_SPACING_S`] … [`plausible::MAX_FRAME_SPACING_S`]).
    fn time_axis(&self) -> Result<Vec<f64>> {
        let t = self.axis("time_s")?;
        let c = self.col(&["time_s"]).map_or(0, |x| x.0);
        for (i, w) in t.windows(2).enumerate() {
            let step = w[1] - w[0];
            if !(plausible::MIN_FRAME_SPACING_S..=plausible::MAX_FRAME_SPACING_S).contains(&step) {
                return Err(Error::ImplausibleFrameSpacing {
                    table: self.label.clone(),
                    row: self.rows[i + 1].line,
                    column: c + 1,
                    step_s: step,
                    min_s: plausible::MIN_FRAME_SPACING_S,
                    max_s: plausible::MAX_FRAME_SPACING_S,
                });
            }
        }
        Ok(t)
    }
    fn axis(&self, name: &'static str) -> Result<Vec<f64>> {
        let (v, _) = self.required(&[name])?;
        let c = self.col(&[name]).map_or(0, |x| x.0);
        if v.is_empty() {
            return Err(Error::NoDataRows {
                table: self.label.clone(),
            });
        }
        for (i, w) in v.windows(2).enumerate() {
            if w[1] <= w[0] {
                return Err(Error::NonMonotonicTime {
                    table: self.label.clone(),
                    row: self.rows[i + 1].line,
                    column: c + 1,
                    previous: w[0],
                    value: w[1],
                });
            }
        }
        Ok(v)
    }
    fn angle(&self, joint: &str, q: &Plausible) -> Result<Vec<f64>> {
        let (rad, deg) = (format!("{joint}_rad"), format!("{joint}_deg"));
        let names = [rad.as_str(), deg.as_str()];
        let (v, n) = self.required(&names)?;
        let s = if n.ends_with("_deg") {
            std::f64::consts::PI / 180.0
        } else {
            1.0
        };
        self.plausible(&names, q, v.into_iter().map(|x| x * s).collect())
    }
    fn joints(&self) -> Result<(JointSeries, JointSeries)> {
        let (moment, power) = (&plausible::MOMENT, &plausible::POWER);
        Ok((
            JointSeries {
                angle_rad: self.angle("knee_flexion", &plausible::KNEE_ANGLE)?,
                moment_n_m_per_kg: self.optional_checked("knee_moment_n_m_per_kg", moment)?,
                power_w_per_kg: self.optional_checked("knee_power_w_per_kg", power)?,
            },
            JointSeries {
                angle_rad: self.angle("ankle_dorsiflexion", &plausible::ANKLE_ANGLE)?,
                moment_n_m_per_kg: self.optional_checked("ankle_moment_n_m_per_kg", moment)?,
                power_w_per_kg: self.optional_checked("ankle_power_w_per_kg", power)?,
            },
        ))
    }
    fn grf(&self) -> Result<Option<Vec<f64>>> {
        let q = &plausible::VERTICAL_GRF;
        if let Some(v) = self.optional_checked("vertical_grf_n_per_kg", q)? {
            return Ok(Some(v));
        }
        self.optional("grf_y_BW")?
            .map(|v| {
                self.plausible(
                    &["grf_y_BW"],
                    q,
                    v.into_iter().map(|x| x * STANDARD_GRAVITY).collect(),
                )
            })
            .transpose()
    }
    fn need(&self, v: Option<f64>, key: &'static str) -> Result<f64> {
        v.ok_or(Error::MissingMetadata {
            table: self.label.clone(),
            key,
        })
    }
}

/// Reads a per-% of cycle file (first column `pct_cycle`, from 0 to ≤ 100).
///
/// # Errors
/// [`Error::InvalidMetadata`], [`Error::MissingMetadata`] (mass, stride time),
/// [`Error::MissingHeader`], [`Error::MissingColumn`], [`Error::MissingValue`],
/// [`Error::NonNumeric`], [`Error::NonMonotonicTime`] (with row and column),
/// [`Error::Implausible`] / [`Error::ImplausibleSpan`] for a column outside the walking ranges
/// of [`crate::plausible`] (knee, ankle, moments, powers, vertical GRF, after conversion to the
/// crate's units), and the errors of [`CycleRecord::new`].
///
/// # Examples
/// ```
/// use human_gait_data::{CsvMeta, read_cycle_csv};
/// let text = "# body_mass_kg = 60\n# stride_time_s = 1.2\n\
///             pct_cycle,knee_flexion_deg,ankle_dorsiflexion_deg\n0,5,0\n50,40,-10\n";
/// let c = read_cycle_csv("demo", text, &CsvMeta::default())?;
/// approx::assert_relative_eq!(c.knee().angle_rad[1], 40f64.to_radians(), epsilon = 1e-12);
/// approx::assert_relative_eq!(c.stride_time_s(), 1.2);
/// # Ok::<(), human_gait_data::Error>(())
/// ```
pub fn read_cycle_csv(label: &str, text: &str, defaults: &CsvMeta) -> Result<CycleRecord> {
    let p = split(label, text)?;
    let meta = p.meta.or(defaults);
    let pct = p.axis("pct_cycle")?;
    let (knee, ankle) = p.joints()?;
    let grf = p.grf()?;
    CycleRecord::new(
        p.need(meta.stride_time_s, "stride_time_s")?,
        p.need(meta.body_mass_kg, "body_mass_kg")?,
        pct,
        knee,
        ankle,
        grf,
        meta.toe_off_pct,
        meta.push_off_pct,
    )
}

/// Reads a per-time file (first column `time_s`).
///
/// # Errors
/// As [`read_cycle_csv`], with `heel_strike_s` and `next_heel_strike_s` required, plus
/// [`Error::ImplausibleFrameSpacing`] for a `time_s` step outside 1 ms … 0.1 s and the errors
/// of [`GaitRecord::new`].
pub fn read_time_csv(label: &str, text: &str, defaults: &CsvMeta) -> Result<GaitRecord> {
    let p = split(label, text)?;
    let meta = p.meta.or(defaults);
    let t = p.time_axis()?;
    let (knee, ankle) = p.joints()?;
    let events = GaitEvents {
        heel_strike_s: p.need(meta.heel_strike_s, "heel_strike_s")?,
        next_heel_strike_s: p.need(meta.next_heel_strike_s, "next_heel_strike_s")?,
        toe_off_s: meta.toe_off_s,
        push_off_s: meta.push_off_s,
    };
    let r = GaitRecord::new(
        p.need(meta.body_mass_kg, "body_mass_kg")?,
        t,
        knee,
        ankle,
        events,
    )?;
    match p.grf()? {
        Some(g) => r.with_vertical_grf(g),
        None => Ok(r),
    }
}

/// Writes `cycle` in the per-% schema (angles in rad, full precision); [`read_cycle_csv`]
/// reads it back exactly.
pub fn write_cycle_csv(cycle: &CycleRecord) -> String {
    let mut s = format!(
        "# body_mass_kg = {}\n# stride_time_s = {}\n",
        cycle.body_mass_kg(),
        cycle.stride_time_s()
    );
    if let Some(v) = cycle.toe_off_pct() {
        s += &format!("# toe_off_pct = {v}\n");
    }
    if let Some(v) = cycle.push_off_pct() {
        s += &format!("# push_off_pct = {v}\n");
    }
    let mut cols: Vec<(&str, &[f64])> = vec![
        ("pct_cycle", cycle.percent()),
        ("knee_flexion_rad", &cycle.knee().angle_rad),
        ("ankle_dorsiflexion_rad", &cycle.ankle().angle_rad),
    ];
    let opt = [
        (
            "knee_moment_n_m_per_kg",
            cycle.knee().moment_n_m_per_kg.as_deref(),
        ),
        (
            "ankle_moment_n_m_per_kg",
            cycle.ankle().moment_n_m_per_kg.as_deref(),
        ),
        (
            "knee_power_w_per_kg",
            cycle.knee().power_w_per_kg.as_deref(),
        ),
        (
            "ankle_power_w_per_kg",
            cycle.ankle().power_w_per_kg.as_deref(),
        ),
        ("vertical_grf_n_per_kg", cycle.vertical_grf_n_per_kg()),
    ];
    cols.extend(opt.iter().filter_map(|(n, v)| v.map(|v| (*n, v))));
    let names: Vec<&str> = cols.iter().map(|c| c.0).collect();
    s += &names.join(",");
    s.push('\n');
    for i in 0..cycle.percent().len() {
        let row: Vec<String> = cols.iter().map(|c| format!("{}", c.1[i])).collect();
        s += &row.join(",");
        s.push('\n');
    }
    s
}
