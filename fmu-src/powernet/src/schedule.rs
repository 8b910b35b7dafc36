//! Setpoint schedules: setpoints over time that a controller replays
//! (`strategy = schedule`), e.g. the DP optimum of [`crate::dp`].
//!
//! CSV format (the reader of [`crate::cycle`]: `#` comments, `,` or `;`):
//!
//! | column | unit | |
//! |---|---|---|
//! | `time_s` | s | start of the step the row holds for; strictly increasing |
//! | `engine_on` | 0 or 1 | engine running `S` |
//! | `P_em1` | W | machine 1 setpoint (optional, 0) |
//! | `P_em2` | W | machine 2 setpoint (optional, 0) |
//! | `P_L_set` | W | flexible load power (optional; without it the measured `P_L`) |
//!
//! A row holds from its time until the next row's (zero-order hold); before
//! the first row the first row holds.

use crate::plant::Setpoints;
use crate::table::{self, clean, find, Col};
use std::path::Path;

/// Error while loading a schedule: where (the file, the line) and what.
pub use crate::table::TableError as ScheduleError;

/// A setpoint schedule.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Schedule {
    /// Row times \[s\].
    t: Vec<f64>,
    sp: Vec<Setpoints>,
    /// Whether the rows give the load power.
    has_p_l: bool,
}

impl Schedule {
    /// A schedule of rows `(t, setpoints)`; `has_p_l`: whether the rows'
    /// `p_l` is a setpoint. Times must be finite and strictly increasing,
    /// powers finite.
    pub fn new(rows: Vec<(f64, Setpoints)>, has_p_l: bool) -> Result<Schedule, String> {
        if rows.is_empty() {
            return Err("a schedule needs at least one row".into());
        }
        for (k, (t, sp)) in rows.iter().enumerate() {
            if !t.is_finite() || ![sp.p_em1, sp.p_em2, sp.p_l].iter().all(|x| x.is_finite()) {
                return Err(format!("row {}: time and powers must be finite", k + 1));
            }
            if k > 0 && *t <= rows[k - 1].0 {
                return Err(format!(
                    "row {}: time not strictly increasing: {t} s after {} s",
                    k + 1,
                    rows[k - 1].0
                ));
            }
        }
        let (t, sp) = rows.into_iter().unzip();
        Ok(Schedule { t, sp, has_p_l })
    }

    /// The schedule of one setpoint per step of `h` \[s\] from `t_start`
    /// \[s\]; `has_p_l`: whether the rows' `p_l` is a setpoint. Errors for
    /// a non-positive step and non-finite values.
    pub fn from_steps(
        t_start: f64,
        h: f64,
        steps: &[Setpoints],
        has_p_l: bool,
    ) -> Result<Schedule, String> {
        if !(h.is_finite() && h > 0.0) {
            return Err(format!("the step ({h} s) must be positive"));
        }
        let rows = steps
            .iter()
            .enumerate()
            .map(|(k, sp)| (t_start + k as f64 * h, *sp))
            .collect();
        Schedule::new(rows, has_p_l)
    }

    /// Reads a schedule file.
    pub fn from_csv_file(path: &Path) -> Result<Schedule, ScheduleError> {
        let source = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| ScheduleError::new(&source, None, format!("cannot read: {e}")))?;
        Schedule::from_csv_str(&text, &source)
    }

    /// Parses schedule CSV text; errors name `source` and the line.
    pub fn from_csv_str(text: &str, source: &str) -> Result<Schedule, ScheduleError> {
        let csv = table::read(text, source)?;
        let header = &csv.header;
        let err = |line: usize, msg: String| ScheduleError::new(source, Some(line), msg);
        let col = |names: &[&str]| find(header, names).map(|i| Col::new(header, i));
        let time = col(&["time_s", "t", "time"]).ok_or_else(|| {
            err(
                csv.header_line,
                "no time column in header (expected time_s)".into(),
            )
        })?;
        let on = col(&["engine_on", "S"])
            .ok_or_else(|| err(csv.header_line, "no engine_on column in header".into()))?;
        let (p1, p2, pl) = (col(&["P_em1"]), col(&["P_em2"]), col(&["P_L_set", "P_L"]));
        let needed = [Some(time), Some(on), p1, p2, pl]
            .into_iter()
            .flatten()
            .map(|c| c.index + 1)
            .max()
            .unwrap_or(0);
        let mut rows = Vec::new();
        let mut lines = Vec::new();
        for (line, row) in csv.rows() {
            if row.len() < needed {
                return Err(err(
                    line,
                    format!("short row: {} field(s), need at least {needed}", row.len()),
                ));
            }
            let num = |c: Option<Col>| c.map_or(Ok(0.0), |c| c.number(&row));
            let t = time.number(&row).map_err(|m| err(line, m))?;
            let s = on.number(&row).map_err(|m| err(line, m))?;
            if s != 0.0 && s != 1.0 {
                return Err(err(
                    line,
                    format!("engine_on `{}` is neither 0 nor 1", clean(row[on.index])),
                ));
            }
            let sp = Setpoints {
                engine_on: s == 1.0,
                p_em1: num(p1).map_err(|m| err(line, m))?,
                p_em2: num(p2).map_err(|m| err(line, m))?,
                p_l: num(pl).map_err(|m| err(line, m))?,
            };
            rows.push((t, sp));
            lines.push(line);
        }
        Schedule::new(rows, pl.is_some()).map_err(|m| {
            // Point at the row the message names ("row k: …").
            let line = m
                .strip_prefix("row ")
                .and_then(|r| r.split(':').next())
                .and_then(|k| k.parse::<usize>().ok())
                .and_then(|k| lines.get(k - 1).copied());
            ScheduleError::new(source, line, m)
        })
    }

    /// The setpoints at time `t` \[s\]; the load power is `p_l` \[W\] unless
    /// the schedule sets it.
    pub fn at(&self, t: f64, p_l: f64) -> Setpoints {
        let tol = 1e-9 * t.abs().max(1.0);
        let k = self.t.partition_point(|&x| x <= t + tol).max(1) - 1;
        let mut sp = self.sp[k];
        if !self.has_p_l {
            sp.p_l = p_l;
        }
        sp
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// The schedule as CSV text (readable by [`Schedule::from_csv_str`]).
    pub fn to_csv(&self) -> String {
        let mut s = String::from("time_s,engine_on,P_em1,P_em2");
        s += if self.has_p_l { ",P_L_set\n" } else { "\n" };
        for (t, sp) in self.t.iter().zip(&self.sp) {
            s += &format!(
                "{t},{},{:?},{:?}",
                u8::from(sp.engine_on),
                sp.p_em1,
                sp.p_em2
            );
            if self.has_p_l {
                s += &format!(",{:?}", sp.p_l);
            }
            s.push('\n');
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_zero_order_hold() {
        let sp = |on, a: f64, b: f64| Setpoints {
            engine_on: on,
            p_em1: a,
            p_em2: b,
            p_l: 0.0,
        };
        let s = Schedule::new(
            vec![
                (0.0, sp(true, 1234.5, -0.1)),
                (1.0, sp(false, 0.0, 3e4)),
                (2.5, sp(true, -7.0, 0.0)),
            ],
            false,
        )
        .unwrap();
        let back = Schedule::from_csv_str(&s.to_csv(), "x.csv").unwrap();
        assert_eq!(back, s);
        assert_eq!(
            s.at(-1.0, 300.0),
            Setpoints {
                p_l: 300.0,
                ..sp(true, 1234.5, -0.1)
            }
        );
        assert_eq!(s.at(0.999, 300.0).p_em1, 1234.5);
        assert_eq!(
            s.at(1.0 - 1e-12, 0.0).p_em2,
            3e4,
            "within the time tolerance"
        );
        assert!(!s.at(2.0, 0.0).engine_on);
        assert_eq!(s.at(1e6, 0.0).p_em1, -7.0);
        // One row per step, the loads set where asked.
        let steps = [sp(true, 1.0, 0.0), sp(true, 2.0, 0.0), sp(false, 0.0, 5.0)];
        let s = Schedule::from_steps(10.0, 0.5, &steps, true).unwrap();
        let back = Schedule::from_csv_str(&s.to_csv(), "steps.csv").unwrap();
        assert_eq!(back, s);
        assert_eq!(
            s.at(10.5, 300.0),
            steps[1],
            "the row's P_L_set, not the measured"
        );
        assert_eq!(s.at(11.2, 300.0).p_em2, 5.0);
        assert!(Schedule::from_steps(0.0, 0.0, &steps, false).is_err());
        assert!(Schedule::from_steps(0.0, 1.0, &[], false).is_err());
    }

    #[test]
    fn bad_files_name_the_line() {
        let cases = [
            ("", "no header"),
            ("time_s,P_em1\n0,1\n", "no engine_on column"),
            ("engine_on\n1\n", "no time column"),
            ("time_s,engine_on\n0,1\n1,2\n", ":3: engine_on `2`"),
            (
                "time_s,engine_on,P_em1\n0,1,x\n",
                ":2: `x` in column `P_em1`",
            ),
            (
                "time_s,engine_on\n0,1\n# c\n0,0\n",
                ":4: row 2: time not strictly increasing",
            ),
            ("time_s,engine_on,P_em2\n0,1\n", ":2: short row"),
            ("time_s,engine_on,P_em1\n0,1,inf\n", "not a finite number"),
        ];
        for (text, want) in cases {
            let e = Schedule::from_csv_str(text, "s.csv")
                .unwrap_err()
                .to_string();
            assert!(e.contains(want), "{text:?}: {e}");
        }
    }
}
