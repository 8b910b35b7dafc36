//! One `.ssp` per vehicle class: the class's controller FMU driving its plant
//! FMU with the thesis' defaults (NEDC, ECMS with the PI estimate), wired by
//! the signal contract (docs/controller.md): the plant's measurements into
//! the controller, the controller's setpoints into the plant. fmpy's
//! `simulate_ssp`, the `fmu-master` CLI and other SSP-capable simulators
//! read it.

use fmu_master::fmu::Value;
use fmu_master::ssd::{write_ssp, Component, Connection, SystemDescription};
use std::path::{Path, PathBuf};

/// Plant outputs the controller measures.
pub const MEASUREMENTS: [&str; 7] = ["v", "a", "P_d", "w_d", "gear", "P_L", "SOE"];
/// Controller outputs the plant takes.
pub const SETPOINTS: [&str; 4] = ["engine_on", "P_em1", "P_em2", "P_L_set"];
/// Further plant outputs exposed as connectors (to record).
pub const RESULTS: [&str; 5] = ["m_fuel", "fuel_rate", "P_m", "E_s", "ledger.dE_s"];
/// Vehicle classes (the FMUs `<Class>Plant` and `<Class>Em`).
pub const CLASSES: [&str; 4] = ["Conventional", "SeriesHev", "ParallelHev", "PowerSplitHev"];

/// The system of `class`.
pub fn system(class: &str) -> SystemDescription {
    let out = |n: &str| (n.to_owned(), "output".to_owned());
    let inp = |n: &str| (n.to_owned(), "input".to_owned());
    let plant = Component {
        name: "plant".into(),
        source: format!("resources/{class}Plant.fmu"),
        connectors: MEASUREMENTS
            .iter()
            .chain(&RESULTS)
            .map(|n| out(n))
            .chain(SETPOINTS.iter().map(|n| inp(n)))
            .collect(),
        parameters: vec![("cycle".into(), Value::Integer(1))],
    };
    let controller = Component {
        name: "controller".into(),
        source: format!("resources/{class}Em.fmu"),
        connectors: MEASUREMENTS
            .iter()
            .map(|n| inp(n))
            .chain(SETPOINTS.iter().map(|n| out(n)))
            .chain(["lambda_used", "mode"].iter().map(|n| out(n)))
            .collect(),
        parameters: vec![("strategy".into(), Value::Integer(3))],
    };
    let link = |a: &str, x: &str, b: &str, y: &str| Connection {
        start_element: a.into(),
        start_connector: x.into(),
        end_element: b.into(),
        end_connector: y.into(),
    };
    let connections = MEASUREMENTS
        .iter()
        .map(|m| link("plant", m, "controller", m))
        .chain(SETPOINTS.iter().map(|s| link("controller", s, "plant", s)))
        .collect();
    SystemDescription {
        name: format!("{class}Hybrid"),
        components: vec![plant, controller],
        connections,
        start_time: 0.0,
        stop_time: Some(1180.0),
    }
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
