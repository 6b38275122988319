//! Tables with multi-row headers, as in Winter's Appendix A.
//!
//! Layout understood:
//! ```text
//! TABLE A.5(a) ...                      <- title rows: one non-empty cell starting with "TABLE"
//! STATE,FRAME,TIME,FOOT SEGMENT,,,...   <- group rows: a label spans the empty cells to its right
//! ,,,GROUND,,ANKLE,,...                    until a higher row starts a new label
//! ,,,RX,RY,RX,RY,Cof P X,MOMENT,...     <- leaf row (second to last header row)
//! ,,S,N,N,N,N,M,N.M,...                 <- unit row (last header row)
//! TOR,1,0,0,0,20.9,...                  <- data rows: the FRAME cell is an integer
//! ```
//! Blank rows are skipped. A column is addressed by its full header path, e.g.
//! `["FOOT SEGMENT", "ANKLE", "MOMENT"]` (case-insensitive, whitespace-normalised).

use crate::csv::{Record, parse, parse_f64};
use crate::error::{Error, Result};
use crate::plausible::Plausible;

/// Header of one column.
#[derive(Debug, Clone)]
pub(crate) struct ColumnHeader {
    /// Normalised (upper-case, single-spaced) non-empty labels from top to leaf.
    pub path: Vec<String>,
    /// The column's cell of the unit row (normalised; empty without a unit row).
    pub unit: String,
}

impl ColumnHeader {
    fn display(&self) -> String {
        self.path.join("/")
    }
}

/// A parsed table with multi-row headers.
#[derive(Debug, Clone)]
pub(crate) struct HeaderTable {
    pub label: String,
    pub columns: Vec<ColumnHeader>,
    pub rows: Vec<Record>,
    pub frame_col: usize,
    /// Line of the last header row (the unit row if there is one).
    pub header_line: usize,
    /// The unit in the title (`TABLE A.1 Raw Coordinate Data (cm)` → `CM`) and its line.
    pub title_unit: Option<(String, usize)>,
}

fn normalise(s: &str) -> String {
    s.split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
        .to_uppercase()
}

impl HeaderTable {
    /// Parses `text`; `label` names the table in errors.
    ///
    /// # Errors
    /// CSV errors, [`Error::MissingHeader`] (no `FRAME` header cell), [`Error::NoDataRows`],
    /// [`Error::NonNumeric`] for a non-integer frame after the first data row.
    pub fn parse(label: &str, text: &str, has_unit_row: bool) -> Result<Self> {
        let records: Vec<Record> = parse(label, text)?
            .into_iter()
            .filter(|r| !r.is_blank())
            .collect();
        // title rows
        let mut start = 0;
        let mut title_unit = None;
        while start < records.len() {
            let r = &records[start];
            let nonempty = r.cells.iter().filter(|c| !c.trim().is_empty()).count();
            if nonempty == 1 && r.cell(0).to_uppercase().starts_with("TABLE") {
                let t = r.cell(0);
                if let (Some(a), Some(b)) = (t.rfind('('), t.rfind(')'))
                    && a < b
                    && t[b + 1..].trim().is_empty()
                {
                    title_unit = Some((normalise(&t[a + 1..b]), r.line));
                }
                start += 1;
            } else {
                break;
            }
        }
        // FRAME header cell
        let mut frame_at = None;
        'outer: for (ri, r) in records.iter().enumerate().skip(start) {
            for (ci, c) in r.cells.iter().enumerate() {
                if normalise(c) == "FRAME" {
                    frame_at = Some((ri, ci));
                    break 'outer;
                }
            }
        }
        let Some((frame_row, frame_col)) = frame_at else {
            return Err(Error::MissingHeader {
                table: label.to_owned(),
                expected: "FRAME",
            });
        };
        let first_data = records
            .iter()
            .enumerate()
            .skip(frame_row + 1)
            .find(|(_, r)| r.cell(frame_col).parse::<i64>().is_ok())
            .map(|(i, _)| i)
            .ok_or_else(|| Error::NoDataRows {
                table: label.to_owned(),
            })?;
        let header_rows = &records[start..first_data];
        let ncols = records
            .iter()
            .skip(start)
            .map(|r| r.cells.len())
            .max()
            .unwrap_or(0);
        let columns = build_headers(header_rows, ncols, has_unit_row);
        let header_line = header_rows.last().map_or(1, |r| r.line);
        let rows: Vec<Record> = records[first_data..].to_vec();
        // every data row must carry an integer frame
        for r in &rows {
            if r.cell(frame_col).parse::<i64>().is_err() {
                return Err(Error::NonNumeric {
                    table: label.to_owned(),
                    row: r.line,
                    column: frame_col + 1,
                    header: "FRAME".to_owned(),
                    value: r.cell(frame_col).to_owned(),
                });
            }
        }
        Ok(Self {
            label: label.to_owned(),
            columns,
            rows,
            frame_col,
            header_line,
            title_unit,
        })
    }

    /// Index of the column whose full header path equals `path`.
    ///
    /// # Errors
    /// [`Error::MissingColumn`] or [`Error::AmbiguousColumn`].
    pub fn find(&self, path: &[&str]) -> Result<usize> {
        let want: Vec<String> = path.iter().map(|s| normalise(s)).collect();
        let hits: Vec<usize> = self
            .columns
            .iter()
            .enumerate()
            .filter(|(_, c)| c.path == want)
            .map(|(i, _)| i)
            .collect();
        match hits.as_slice() {
            [i] => Ok(*i),
            [] => Err(Error::MissingColumn {
                table: self.label.clone(),
                row: self.header_line,
                column: want.join("/"),
            }),
            _ => Err(Error::AmbiguousColumn {
                table: self.label.clone(),
                row: self.header_line,
                column: want.join("/"),
                matches: hits.len(),
            }),
        }
    }

    /// The numbers of column `path`, one per data row.
    ///
    /// # Errors
    /// Column lookup errors, [`Error::MissingValue`], [`Error::NonNumeric`].
    pub fn numbers(&self, path: &[&str]) -> Result<Vec<f64>> {
        let c = self.find(path)?;
        self.rows
            .iter()
            .map(|r| {
                let s = r.cell(c);
                if s.is_empty() {
                    return Err(Error::MissingValue {
                        table: self.label.clone(),
                        row: r.line,
                        column: c + 1,
                        header: self.columns[c].display(),
                    });
                }
                parse_f64(s).ok_or_else(|| Error::NonNumeric {
                    table: self.label.clone(),
                    row: r.line,
                    column: c + 1,
                    header: self.columns[c].display(),
                    value: s.to_owned(),
                })
            })
            .collect()
    }

    /// Frame numbers, consecutive.
    ///
    /// # Errors
    /// [`Error::NonMonotonicTime`] if a frame does not exceed its predecessor,
    /// [`Error::FrameGap`] if it exceeds it by more than 1 (a row is missing).
    pub fn frames(&self) -> Result<Vec<i64>> {
        let f: Vec<i64> = self
            .rows
            .iter()
            .map(|r| r.cell(self.frame_col).parse::<i64>().unwrap_or(i64::MIN))
            .collect();
        for (i, w) in f.windows(2).enumerate() {
            if w[1] <= w[0] {
                return Err(Error::NonMonotonicTime {
                    table: self.label.clone(),
                    row: self.rows[i + 1].line,
                    column: self.frame_col + 1,
                    previous: w[0] as f64,
                    value: w[1] as f64,
                });
            }
            if w[1] != w[0].saturating_add(1) {
                return Err(Error::FrameGap {
                    table: self.label.clone(),
                    row: self.rows[i + 1].line,
                    column: self.frame_col + 1,
                    previous: w[0],
                    found: w[1],
                });
            }
        }
        Ok(f)
    }

    /// The numbers of column `path`, required to increase strictly (a time axis).
    ///
    /// # Errors
    /// As [`HeaderTable::numbers`], plus [`Error::NonMonotonicTime`].
    #[cfg(test)]
    pub fn increasing(&self, path: &[&str]) -> Result<Vec<f64>> {
        let v = self.numbers(path)?;
        let c = self.find(path)?;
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

    /// The numbers of column `path` converted to the crate's unit of `q` (from the column's
    /// unit row cell, or the title's unit for a table without unit row) and checked against
    /// `q`'s plausible range and span; `body_mass_kg` converts totals to per-kg values.
    ///
    /// # Errors
    /// As [`HeaderTable::numbers`], plus [`Error::UnsupportedUnit`], [`Error::Implausible`],
    /// [`Error::ImplausibleSpan`].
    pub fn quantity(&self, path: &[&str], q: &Plausible, body_mass_kg: f64) -> Result<Vec<f64>> {
        let c = self.find(path)?;
        let raw = self.numbers(path)?;
        let (unit, unit_line) = match &self.title_unit {
            Some((u, line)) if self.columns[c].unit.is_empty() => (u.clone(), *line),
            _ => (self.columns[c].unit.clone(), self.header_line),
        };
        let header = || self.columns[c].display();
        let factor =
            q.dimension
                .factor(&unit, body_mass_kg)
                .ok_or_else(|| Error::UnsupportedUnit {
                    table: self.label.clone(),
                    row: unit_line,
                    column: c + 1,
                    header: header(),
                    unit: unit.clone(),
                    accepted: q.dimension.accepted(),
                })?;
        let v: Vec<f64> = raw.iter().map(|x| x * factor).collect();
        crate::plausible::check_column(q, &v, &self.label, c + 1, &header, &|i| self.rows[i].line)?;
        Ok(v)
    }

    /// Column index and 1-based cell position of `path`.
    ///
    /// # Errors
    /// Column lookup errors.
    pub fn column(&self, path: &[&str]) -> Result<usize> {
        self.find(path).map(|c| c + 1)
    }

    /// Line number of data row `i`.
    pub fn line(&self, i: usize) -> usize {
        self.rows[i].line
    }
}

fn build_headers(rows: &[Record], ncols: usize, has_unit_row: bool) -> Vec<ColumnHeader> {
    // without a unit row, the last header row is the leaf row and is part of the path
    let m = if has_unit_row {
        rows.len()
    } else {
        rows.len() + 1
    };
    let mut raw: Vec<Vec<String>> = rows
        .iter()
        .map(|r| (0..ncols).map(|c| normalise(r.cell(c))).collect())
        .collect();
    if !has_unit_row {
        raw.push(vec![String::new(); ncols]);
    }
    // the last row holds units, the one before leaves: neither is forward-filled
    let groups = m.saturating_sub(2);
    let mut filled = raw.clone();
    for r in 0..groups {
        for c in 1..ncols {
            if !filled[r][c].is_empty() {
                continue;
            }
            let new_group_above = (0..r).any(|q| !raw[q][c].is_empty());
            if !new_group_above {
                filled[r][c] = filled[r][c - 1].clone();
            }
        }
    }
    (0..ncols)
        .map(|c| {
            let addressable = (0..m.saturating_sub(1)).any(|r| !raw[r][c].is_empty());
            let path = if addressable {
                (0..m.saturating_sub(1))
                    .map(|r| filled[r][c].clone())
                    .filter(|s| !s.is_empty())
                    .collect()
            } else {
                Vec::new()
            };
            let unit = if has_unit_row {
                raw.last().map_or(String::new(), |r| r[c].clone())
            } else {
                String::new()
            };
            ColumnHeader { path, unit }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const SYNTH: &str = "TABLE X.1 Synthetic,,,,,,\n\
        STATE,FRAME,TIME,A SEG,,,B SEG\n\
        ,,,P,,Q,P\n\
        ,,,U,V,U,U\n\
        ,,S,N,N,N,N\n\
        HCR,1,0.0,1,2,3,4\n\
        ,2,0.1,5,6,7,8\n";

    #[test]
    fn paths_are_forward_filled_hierarchically() {
        let t = HeaderTable::parse("synth", SYNTH, true).unwrap();
        assert_eq!(t.find(&["A SEG", "P", "U"]).unwrap(), 3);
        assert_eq!(t.find(&["a seg", "p", "v"]).unwrap(), 4);
        assert_eq!(t.find(&["A SEG", "Q", "U"]).unwrap(), 5);
        // "P" under B SEG must not inherit A SEG's Q
        assert_eq!(t.find(&["B SEG", "P", "U"]).unwrap(), 6);
        assert_eq!(t.numbers(&["B SEG", "P", "U"]).unwrap(), vec![4.0, 8.0]);
        assert_eq!(t.frames().unwrap(), vec![1, 2]);
        assert_eq!(t.increasing(&["TIME"]).unwrap(), vec![0.0, 0.1]);
    }

    #[test]
    fn bad_cells_are_located() {
        let bad = SYNTH.replace(",2,0.1,5,6,7,8", ",2,0.1,5,x,7,8");
        let t = HeaderTable::parse("synth", &bad, true).unwrap();
        match t.numbers(&["A SEG", "P", "V"]) {
            Err(Error::NonNumeric { row, column, .. }) => assert_eq!((row, column), (7, 5)),
            other => panic!("unexpected {other:?}"),
        }
        let empty = SYNTH.replace(",2,0.1,5,6,7,8", ",2,0.1,5,6,7");
        let t = HeaderTable::parse("synth", &empty, true).unwrap();
        match t.numbers(&["B SEG", "P", "U"]) {
            Err(Error::MissingValue { row, column, .. }) => assert_eq!((row, column), (7, 7)),
            other => panic!("unexpected {other:?}"),
        }
        let back = SYNTH.replace(",2,0.1,", ",2,0.0,");
        let t = HeaderTable::parse("synth", &back, true).unwrap();
        match t.increasing(&["TIME"]) {
            Err(Error::NonMonotonicTime { row, column, .. }) => assert_eq!((row, column), (7, 3)),
            other => panic!("unexpected {other:?}"),
        }
        assert!(matches!(
            t.find(&["C SEG"]),
            Err(Error::MissingColumn { .. })
        ));
    }
}
