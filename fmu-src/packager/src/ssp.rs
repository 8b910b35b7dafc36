//! One `.ssp` per vehicle class: the class's controller FMU driving its plant
//! FMU with the thesis' defaults (NEDC, ECMS with the PI estimate), wired by
//! the signal contract ([`fmu_master::contract`]). fmpy's `simulate_ssp`,
//! the `fmu-master` CLI and other SSP-capable simulators read it.

use fmu_master::contract;
use fmu_master::fmu::Value;
use fmu_master::ssd::{write_ssp, SystemDescription};
use std::path::{Path, PathBuf};

/// Vehicle classes (the FMUs `<Class>Plant` and `<Class>Em`).
pub const CLASSES: [&str; 4] = ["Conventional", "SeriesHev", "ParallelHev", "PowerSplitHev"];

/// The system of `class`.
pub fn system(class: &str) -> SystemDescription {
    contract::pair(
        &format!("{class}Hybrid"),
        &format!("resources/{class}Plant.fmu"),
        &format!("resources/{class}Em.fmu"),
        vec![("cycle".into(), Value::Integer(1))],
        vec![("strategy".into(), Value::Integer(3))],
        1180.0,
    )
}

/// Writes `<out_dir>/<class>.ssp` for each class whose two FMUs are in
/// `out_dir`; returns the paths.
pub fn write_all(out_dir: &Path) -> Result<Vec<PathBuf>, String> {
    let mut written = Vec::new();
    for class in CLASSES {
        let (p, c) = (
            out_dir.join(format!("{class}Plant.fmu")),
            out_dir.join(format!("{class}Em.fmu")),
        );
        if !(p.is_file() && c.is_file()) {
            continue;
        }
        let sys = system(class);
        let path = out_dir.join(format!("{class}.ssp"));
        write_ssp(
            &path,
            &sys,
            &[
                (sys.components[0].source.clone(), p),
                (sys.components[1].source.clone(), c),
            ],
        )
        .map_err(|e| e.to_string())?;
        written.push(path);
    }
    Ok(written)
}
