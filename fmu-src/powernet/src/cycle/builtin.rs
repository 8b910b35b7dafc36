//! The built-in cycles and how they are assembled from the data files.

use std::fmt;
use std::path::Path;

use super::{csv, Cycle, CycleError};

/// NEDC speed breakpoints (time_s, speed_kmh, segment).
const NEDC_BREAKPOINTS: &str = "nedc_breakpoints.csv";
/// NEDC at 1 Hz from JRC; only its gear column is used.
const NEDC_JRC: &str = "nedc_jrc_1hz.csv";

/// The driving cycles shipped with the crate (`data/cycles/`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BuiltinCycle {
    /// New European Driving Cycle (4 × ECE-15 + EUDC), with manual gear schedule.
    Nedc,
    /// WLTC class 3b (UN GTR 15).
    Wltc3b,
    /// FTP-75 without the 10-min soak (UDDS, then its first 505 s again).
    Ftp75,
    /// Urban Dynamometer Driving Schedule (FTP-72).
    Udds,
    /// Highway Fuel Economy Test.
    Hwfet,
}

impl BuiltinCycle {
    /// All built-in cycles.
    pub const ALL: [BuiltinCycle; 5] = [
        BuiltinCycle::Nedc,
        BuiltinCycle::Wltc3b,
        BuiltinCycle::Ftp75,
        BuiltinCycle::Udds,
        BuiltinCycle::Hwfet,
    ];

    /// Display name: "NEDC", "WLTC class 3b", "FTP-75", "UDDS", "HWFET".
    pub fn name(self) -> &'static str {
        match self {
            BuiltinCycle::Nedc => "NEDC",
            BuiltinCycle::Wltc3b => "WLTC class 3b",
            BuiltinCycle::Ftp75 => "FTP-75",
            BuiltinCycle::Udds => "UDDS",
            BuiltinCycle::Hwfet => "HWFET",
        }
    }

    /// The data files the cycle reads (to copy into an FMU's `resources/`).
    pub fn file_names(self) -> &'static [&'static str] {
        match self {
            BuiltinCycle::Nedc => &[NEDC_BREAKPOINTS, NEDC_JRC],
            BuiltinCycle::Wltc3b => &["wltc_3b.csv"],
            BuiltinCycle::Ftp75 => &["ftp75.csv"],
            BuiltinCycle::Udds => &["udds.csv"],
            BuiltinCycle::Hwfet => &["hwfet.csv"],
        }
    }

    /// Looks a cycle up by name, ignoring case, spaces, `-` and `_`: accepts
    /// the [`name`](Self::name) and short forms such as "nedc", "wltc",
    /// "wltc3b", "ftp75", "udds", "hwfet".
    pub fn from_name(name: &str) -> Option<BuiltinCycle> {
        let key: String = name
            .chars()
            .filter(|c| !matches!(c, ' ' | '-' | '_'))
            .map(|c| c.to_ascii_lowercase())
            .collect();
        match key.as_str() {
            "nedc" => Some(BuiltinCycle::Nedc),
            "wltc" | "wltc3b" | "wltcclass3b" | "wltp" => Some(BuiltinCycle::Wltc3b),
            "ftp75" => Some(BuiltinCycle::Ftp75),
            "udds" | "ftp72" => Some(BuiltinCycle::Udds),
            "hwfet" | "hwfe" => Some(BuiltinCycle::Hwfet),
            _ => None,
        }
    }
}

impl fmt::Display for BuiltinCycle {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Loads `which` from `data_dir`.
pub(super) fn load(which: BuiltinCycle, data_dir: &Path) -> Result<Cycle, CycleError> {
    let cycle = match which {
        BuiltinCycle::Nedc => nedc(data_dir)?,
        _ => {
            let file = which.file_names()[0];
            Cycle::from_csv_file(&data_dir.join(file))?
        }
    };
    Ok(cycle.with_name(which.name()))
}

/// The NEDC: speed linear between the regulation's breakpoints, gear from
/// the JRC 1 Hz table (gear of row k on [t_k, t_{k+1})).
fn nedc(dir: &Path) -> Result<Cycle, CycleError> {
    let speed = Cycle::from_csv_file(&dir.join(NEDC_BREAKPOINTS))?;

    let path = dir.join(NEDC_JRC);
    let source = path.display().to_string();
    let text = std::fs::read_to_string(&path)
        .map_err(|e| CycleError::new(source.as_str(), None, format!("cannot read file: {e}")))?;
    let parsed = csv::parse(&text, &source)?;
    if !parsed.has_gear {
        return Err(CycleError::new(
            source.as_str(),
            Some(parsed.header_line),
            "no gear column (expected gear or gear_manual5)",
        ));
    }
    let gears = parsed.into_cycle(&source)?;
    with_gear_schedule(&speed, &gears)
}

/// `speed` with the gear schedule of `gears`, on the union of both time grids
/// (restricted to the span of `speed`). Refining the grid of a piece-wise
/// linear speed leaves the speed function unchanged.
fn with_gear_schedule(speed: &Cycle, gears: &Cycle) -> Result<Cycle, CycleError> {
    let (t0, t1) = (speed.t_start(), speed.t_end());
    let mut t: Vec<f64> = speed
        .times()
        .iter()
        .chain(gears.times().iter().filter(|&&x| x >= t0 && x <= t1))
        .copied()
        .collect();
    t.sort_by(f64::total_cmp);
    t.dedup();
    let mut v = Vec::with_capacity(t.len());
    let mut alpha = Vec::with_capacity(t.len());
    let mut gear = Vec::with_capacity(t.len());
    for &tk in &t {
        let s = speed.sample(tk);
        v.push(s.v);
        alpha.push(s.alpha);
        gear.push(gears.sample(tk).gear);
    }
    Cycle::from_points(speed.name(), t, v, alpha, gear)
}
