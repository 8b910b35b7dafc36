//! Readers for the ADVISOR engine files in `<data_dir>/engine/`.
//!
//! Allocation is fine here: this runs once per model instantiation.

use std::path::Path;

use super::MapError;

/// Reads a whole file; the error names the file.
pub(super) fn read(path: &Path) -> Result<String, MapError> {
    std::fs::read_to_string(path)
        .map_err(|e| MapError(format!("{}: cannot read file: {e}", path.display())))
}

/// A CSV table: the 1-based line number of each data row and its fields.
pub(super) struct Csv<'a> {
    source: &'a str,
    header_line: usize,
    header: Vec<&'a str>,
    pub(super) rows: Vec<(usize, Vec<&'a str>)>,
}

impl<'a> Csv<'a> {
    /// Splits `text` into a header and data rows; blank lines and lines
    /// starting with `#` are skipped, a UTF-8 byte-order mark is stripped.
    pub(super) fn parse(text: &'a str, source: &'a str) -> Result<Csv<'a>, MapError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
        let Some((header_line, header)) = lines.next() else {
            return Err(MapError(format!("{source}: no header line")));
        };
        let header = header
            .split(',')
            .map(|h| h.trim().trim_matches('"'))
            .collect();
        let rows = lines
            .map(|(n, l)| (n, l.split(',').map(str::trim).collect()))
            .collect();
        Ok(Csv {
            source,
            header_line,
            header,
            rows,
        })
    }

    /// Index of the column called `name` (case-insensitive).
    pub(super) fn column(&self, name: &str) -> Result<usize, MapError> {
        self.header
            .iter()
            .position(|h| h.eq_ignore_ascii_case(name))
            .ok_or_else(|| {
                MapError(format!(
                    "{}:{}: no column `{name}` in the header",
                    self.source, self.header_line
                ))
            })
    }

    /// The finite number in column `col` of data row `row`.
    pub(super) fn number(&self, row: usize, col: usize, name: &str) -> Result<f64, MapError> {
        let (line, fields) = &self.rows[row];
        let field = fields.get(col).ok_or_else(|| {
            MapError(format!(
                "{}:{line}: missing field `{name}` (column {})",
                self.source,
                col + 1
            ))
        })?;
        match field.parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            _ => Err(self.error(row, format!("`{name}` is not a finite number: `{field}`"))),
        }
    }

    /// An error that names the file and the line of data row `row`.
    pub(super) fn error(&self, row: usize, msg: String) -> MapError {
        MapError(format!("{}:{}: {msg}", self.source, self.rows[row].0))
    }
}

/// The value of a scalar assignment `name=value;` in a MATLAB file, e.g.
/// `fc_disp=1.9; % (L) engine displacement`.
pub(super) fn matlab_scalar(text: &str, name: &str, source: &str) -> Result<f64, MapError> {
    for (i, line) in text.lines().enumerate() {
        let code = line.split('%').next().unwrap_or("").trim();
        let Some(rest) = code.strip_prefix(name) else {
            continue;
        };
        let Some(value) = rest.trim_start().strip_prefix('=') else {
            continue;
        };
        let value = value.trim().trim_end_matches(';').trim();
        return match value.parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            _ => Err(MapError(format!(
                "{source}:{}: `{name}` is not a finite number: `{value}`",
                i + 1
            ))),
        };
    }
    Err(MapError(format!("{source}: no assignment `{name}=…;`")))
}
