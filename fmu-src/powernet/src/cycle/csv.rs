//! Parser of the cycle CSV format described in the module documentation of
//! [`crate::cycle`].

use std::path::Path;

use super::{check_points, Cycle, CycleError};
use crate::table::{self, clean, find, Col};

/// Names of the time column \[s\], in order of preference (lower case).
const TIME: &[&str] = &["time_s", "t", "time", "cycsecs"];
/// Names of a speed column in m/s.
const SPEED_MPS: &[&str] = &["speed_mps", "v", "cycmps"];
/// Names of a speed column in km/h.
const SPEED_KMH: &[&str] = &["speed_kmh"];
/// Names of a slope-angle column in rad.
const SLOPE_RAD: &[&str] = &["slope_rad", "alpha"];
/// Names of a grade column (rise/run, dimensionless).
const GRADE: &[&str] = &["grade", "cycgrade"];
/// Names of a gear column.
const GEAR: &[&str] = &["gear", "gear_manual5"];

/// Speed conversion factor km/h → m/s.
const KMH: f64 = 1.0 / 3.6;

/// A parsed table, not yet validated as a cycle.
pub(super) struct Parsed {
    /// Time \[s\].
    t: Vec<f64>,
    /// Speed \[m/s\].
    v: Vec<f64>,
    /// Slope angle \[rad\].
    alpha: Vec<f64>,
    gear: Vec<i32>,
    /// 1-based file line of each data row.
    lines: Vec<usize>,
    /// 1-based file line of the header.
    pub(super) header_line: usize,
    /// Whether the file has a gear column.
    pub(super) has_gear: bool,
}

impl Parsed {
    /// Validates the table; errors point at the file line of the bad row.
    pub(super) fn into_cycle(self, source: &str) -> Result<Cycle, CycleError> {
        if self.t.len() < 2 {
            return Err(CycleError::new(
                source,
                None,
                format!("need at least 2 data rows, found {}", self.t.len()),
            ));
        }
        if let Err((k, msg)) = check_points(&self.t, &self.v, &self.alpha, &self.gear) {
            let line = k.and_then(|k| self.lines.get(k).copied());
            return Err(CycleError::new(source, line, msg));
        }
        let name = Path::new(source)
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or(source);
        Ok(Cycle::from_checked(
            name.to_owned(),
            self.t,
            self.v,
            self.alpha,
            self.gear,
        ))
    }
}

/// Parses CSV text into columns in SI units. Errors name `source` and the line.
pub(super) fn parse(text: &str, source: &str) -> Result<Parsed, CycleError> {
    let csv = table::read(text, source)?;
    let (header_line, header) = (csv.header_line, &csv.header);
    let err = |line: usize, msg: String| CycleError::new(source, Some(line), msg);

    let time = find(header, TIME).ok_or_else(|| {
        err(
            header_line,
            "no time column in header (expected one of time_s, t, time, cycSecs)".into(),
        )
    })?;
    let (speed, speed_factor) = match (find(header, SPEED_MPS), find(header, SPEED_KMH)) {
        (Some(i), _) => (i, 1.0),
        (None, Some(i)) => (i, KMH),
        (None, None) => {
            return Err(err(
                header_line,
                "no speed column in header (expected one of speed_mps, v, cycMps, speed_kmh)"
                    .into(),
            ))
        }
    };
    let slope = match (find(header, SLOPE_RAD), find(header, GRADE)) {
        (Some(i), _) => Some((i, false)),
        (None, Some(i)) => Some((i, true)),
        (None, None) => None,
    };
    let gear = find(header, GEAR);

    let time = Col::new(header, time);
    let speed = Col::new(header, speed);
    let slope = slope.map(|(i, is_grade)| (Col::new(header, i), is_grade));
    let gear = gear.map(|i| Col::new(header, i));
    let needed = [
        Some(time.index),
        Some(speed.index),
        slope.map(|(c, _)| c.index),
        gear.map(|c| c.index),
    ]
    .into_iter()
    .flatten()
    .max()
    .map_or(0, |i| i + 1);

    let mut out = Parsed {
        t: Vec::new(),
        v: Vec::new(),
        alpha: Vec::new(),
        gear: Vec::new(),
        lines: Vec::new(),
        header_line,
        has_gear: gear.is_some(),
    };
    for (line, row) in csv.rows() {
        if row.len() < needed {
            return Err(err(
                line,
                format!("short row: {} field(s), need at least {needed}", row.len()),
            ));
        }
        let t = time.number(&row).map_err(|m| err(line, m))?;
        let v = speed.number(&row).map_err(|m| err(line, m))? * speed_factor;
        let alpha = match slope {
            Some((col, is_grade)) => {
                let x = col.number(&row).map_err(|m| err(line, m))?;
                if is_grade {
                    x.atan()
                } else {
                    x
                }
            }
            None => 0.0,
        };
        let g = match gear {
            Some(col) => {
                let x = col.number(&row).map_err(|m| err(line, m))?;
                if x < 0.0 || x.fract() != 0.0 || x > f64::from(i32::MAX) {
                    return Err(err(
                        line,
                        format!(
                            "gear `{}` in column `{}` is not an integer ≥ 0",
                            clean(row[col.index]),
                            col.name
                        ),
                    ));
                }
                x as i32
            }
            None => 0,
        };
        out.t.push(t);
        out.v.push(v);
        out.alpha.push(alpha);
        out.gear.push(g);
        out.lines.push(line);
    }
    Ok(out)
}
