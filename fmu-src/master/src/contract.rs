//! The signal contract between a controller FMU and a plant FMU
//! (docs/master.md) and the system that wires a pair by it.

use crate::fmu::Value;
use crate::ssd::{Component, Connection, Connector, SystemDescription};

/// Plant outputs the controller measures.
pub const MEASUREMENTS: [&str; 7] = ["v", "a", "P_d", "w_d", "gear", "P_L", "SOE"];
/// Controller outputs the plant takes.
pub const SETPOINTS: [&str; 4] = ["engine_on", "P_em1", "P_em2", "P_L_set"];
/// Further plant outputs exposed as connectors (to record).
pub const RESULTS: [&str; 5] = ["m_fuel", "fuel_rate", "P_m", "E_s", "ledger.dE_s"];
/// Controller diagnostics exposed as connectors.
pub const DIAGNOSTICS: [&str; 2] = ["lambda_used", "mode"];

/// The system `name`: the controller FMU at `controller` (a source path in
/// the SSP) driving the plant FMU at `plant`, with start values.
pub fn pair(
    name: &str,
    plant: &str,
    controller: &str,
    plant_parameters: Vec<(String, Value)>,
    controller_parameters: Vec<(String, Value)>,
    stop_time: f64,
) -> SystemDescription {
    let connector = |n: &str, kind: &str| Connector {
        name: n.to_owned(),
        kind: kind.to_owned(),
        ty: None,
    };
    let out = |n: &str| connector(n, "output");
    let inp = |n: &str| connector(n, "input");
    let plant = Component {
        name: "plant".into(),
        source: plant.into(),
        connectors: MEASUREMENTS
            .iter()
            .chain(&RESULTS)
            .map(|n| out(n))
            .chain(SETPOINTS.iter().map(|n| inp(n)))
            .collect(),
        parameters: plant_parameters,
    };
    let controller = Component {
        name: "controller".into(),
        source: controller.into(),
        connectors: MEASUREMENTS
            .iter()
            .map(|n| inp(n))
            .chain(SETPOINTS.iter().map(|n| out(n)))
            .chain(DIAGNOSTICS.iter().map(|n| out(n)))
            .collect(),
        parameters: controller_parameters,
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
        name: name.into(),
        components: vec![plant, controller],
        connections,
        start_time: 0.0,
        stop_time: Some(stop_time),
        units: Vec::new(),
    }
}
