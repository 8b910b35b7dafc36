//! One `.ssp` per vehicle class and plant: the class's controller FMU
//! driving its quasi-static plant FMU (`<Class>.ssp`) or its forward,
//! dynamic plant FMU (`<Class>Dynamic.ssp`) with the thesis' defaults
//! (NEDC, ECMS with the PI estimate), wired by the signal contract
//! ([`fmu_master::contract`]). fmpy's `simulate_ssp`,
//! the `fmu-master` CLI and other SSP-capable simulators read it. Its
//! connectors are typed from the FMUs' model descriptions (`ssc:Real` with
//! the unit, whose definition is in the system's `ssd:Units`, `ssc:Integer`,
//! `ssc:Boolean`); the controller's `mode`, an Enumeration, is not a
//! connector (SSP masters such as libcosim cannot handle the type; it stays
//! an output of the controller FMU).

use fmu_master::contract;
use fmu_master::fmu::Value;
use fmu_master::ssd::{write_ssp, SystemDescription};
use std::path::{Path, PathBuf};

/// Vehicle classes (the FMUs `<Class>Plant` and `<Class>Em`).
pub const CLASSES: [&str; 4] = ["Conventional", "SeriesHev", "ParallelHev", "PowerSplitHev"];

/// The plants a class's systems hold: the plant FMU's suffix after the
/// class (`<Class>Plant`, `<Class>DynamicPlant`) and the system's after it.
pub const PLANTS: [(&str, &str); 2] = [("Plant", ""), ("DynamicPlant", "Dynamic")];

/// The system of `class` with the plant FMU `<class><plant>.fmu` (a
/// suffix of [`PLANTS`]).
pub fn system(class: &str, plant: &str) -> SystemDescription {
    let kind = PLANTS
        .iter()
        .find(|(p, _)| *p == plant)
        .map_or("", |(_, k)| *k);
    contract::pair(
        &format!("{class}{kind}Hybrid"),
        &format!("resources/{class}{plant}.fmu"),
        &format!("resources/{class}Em.fmu"),
        vec![("cycle".into(), Value::Integer(1))],
        vec![("strategy".into(), Value::Integer(3))],
        1180.0,
    )
}

/// Writes `<out_dir>/<class><kind>.ssp` for each class and plant of
/// [`PLANTS`] whose two FMUs are in `out_dir`; returns the paths.
pub fn write_all(out_dir: &Path) -> Result<Vec<PathBuf>, String> {
    let mut written = Vec::new();
    for (class, (plant, kind)) in CLASSES
        .iter()
        .flat_map(|c| PLANTS.iter().map(move |p| (*c, *p)))
    {
        let (p, c) = (
            out_dir.join(format!("{class}{plant}.fmu")),
            out_dir.join(format!("{class}Em.fmu")),
        );
        if !(p.is_file() && c.is_file()) {
            continue;
        }
        let mut sys = system(class, plant);
        for (component, fmu) in [("plant", &p), ("controller", &c)] {
            let md = model_description_of(fmu)?;
            sys.type_connectors(component, &md)
                .map_err(|e| format!("{}: {e}", fmu.display()))?;
        }
        let path = out_dir.join(format!("{class}{kind}.ssp"));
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

/// The model description packaged in the FMU at `path`.
fn model_description_of(path: &Path) -> Result<model_description::ModelDescription, String> {
    use std::io::Read;
    let at = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let file = std::fs::File::open(path).map_err(|e| at(&e))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| at(&e))?;
    let mut xml = String::new();
    zip.by_name("modelDescription.xml")
        .map_err(|e| at(&e))?
        .read_to_string(&mut xml)
        .map_err(|e| at(&e))?;
    model_description::parse(&xml).map_err(|e| at(&e))
}
