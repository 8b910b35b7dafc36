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
    /// The mountain trip of thesis 5.3: the first 585 s of the NEDC uphill
    /// at +3°, then 513 s at 32 km/h downhill at −3° (module doc of
    /// `mountain_trip`).
    MountainTrip,
}

/// End of the uphill part of the mountain trip \[s\] (thesis 5.3).
pub const MOUNTAIN_UPHILL_END: f64 = 585.0;
/// End of the mountain trip \[s\]: 513 s downhill.
pub const MOUNTAIN_END: f64 = 1098.0;
/// Road slope of the mountain trip's parts \[rad\] (±3°).
pub const MOUNTAIN_SLOPE: f64 = 3.0 * std::f64::consts::PI / 180.0;
/// Speed of the downhill part \[m/s\] (32 km/h).
pub const MOUNTAIN_DOWNHILL_SPEED: f64 = 32.0 / 3.6;

impl BuiltinCycle {
    /// All built-in cycles.
    pub const ALL: [BuiltinCycle; 6] = [
        BuiltinCycle::Nedc,
        BuiltinCycle::Wltc3b,
        BuiltinCycle::Ftp75,
        BuiltinCycle::Udds,
        BuiltinCycle::Hwfet,
        BuiltinCycle::MountainTrip,
    ];

    /// Display name: "NEDC", "WLTC class 3b", "FTP-75", "UDDS", "HWFET".
    pub fn name(self) -> &'static str {
        match self {
            BuiltinCycle::Nedc => "NEDC",
            BuiltinCycle::Wltc3b => "WLTC class 3b",
            BuiltinCycle::Ftp75 => "FTP-75",
            BuiltinCycle::Udds => "UDDS",
            BuiltinCycle::Hwfet => "HWFET",
            BuiltinCycle::MountainTrip => "Mountain trip",
        }
    }

    /// The data files the cycle reads (to copy into an FMU's `resources/`).
    pub fn file_names(self) -> &'static [&'static str] {
        match self {
            BuiltinCycle::Nedc | BuiltinCycle::MountainTrip => &[NEDC_BREAKPOINTS, NEDC_JRC],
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
            "mountaintrip" | "mountain" => Some(BuiltinCycle::MountainTrip),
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
        BuiltinCycle::MountainTrip => mountain_trip(data_dir)?,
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

/// The mountain trip of thesis 5.3 (Fig. 5.4), six road segments of which
/// three uphill and three downhill: the NEDC's first 585 s (three ECE-15
/// urban cycles, with their gears) at a slope of +3°, then, from standstill,
/// 10 s of even acceleration to 32 km/h (gears 1, 2, 3 at 0, 4 and 8 s),
/// 32 km/h until 10 s before the end and an even stop at 1098 s, at −3°.
/// The thesis gives the downhill speed as "almost constant 32 km/h" over
/// 513 s; the 10 s ramps are this crate's choice.
fn mountain_trip(dir: &Path) -> Result<Cycle, CycleError> {
    let nedc = nedc(dir)?;
    let (mut t, mut v, mut alpha, mut gear) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (k, &tk) in nedc.times().iter().enumerate() {
        if tk >= MOUNTAIN_UPHILL_END {
            break;
        }
        t.push(tk);
        v.push(nedc.speeds()[k]);
        alpha.push(MOUNTAIN_SLOPE);
        gear.push(nedc.sample(tk).gear);
    }
    let u = MOUNTAIN_DOWNHILL_SPEED;
    let t0 = MOUNTAIN_UPHILL_END;
    for (dt, speed, g) in [
        (0.0, 0.0, 1),
        (4.0, 0.4 * u, 2),
        (8.0, 0.8 * u, 3),
        (10.0, u, 3),
        (MOUNTAIN_END - 10.0 - t0, u, 3),
        (MOUNTAIN_END - t0, 0.0, 0),
    ] {
        t.push(t0 + dt);
        v.push(speed);
        alpha.push(-MOUNTAIN_SLOPE);
        gear.push(g);
    }
    Cycle::from_points("Mountain trip", t, v, alpha, gear)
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
