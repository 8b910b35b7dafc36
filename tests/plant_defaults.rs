//! The plant FMUs' parameter defaults (start values in modelDescription/)
//! are the vehicle definitions of fmu-src/powernet/data/vehicles/: the two
//! places that hold the thesis' values must agree.

use powernet::vehicle::{Vehicle, VehicleClass};
use powernet_fmus::{
    conventional_plant, md, parallel_hev_plant, power_split_hev_plant, series_hev_plant,
};
use std::path::Path;

fn builtin(class: VehicleClass) -> Vehicle {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("fmu-src/powernet/data");
    Vehicle::builtin(class, &data).unwrap()
}

#[test]
fn fmu_defaults_are_the_vehicle_definitions() {
    let pairs = [
        (
            conventional_plant::ConventionalPlant::vehicle(&md::conventional_plant::Vars::default()),
            VehicleClass::Conventional,
        ),
        (
            series_hev_plant::SeriesHevPlant::vehicle(&md::series_hev_plant::Vars::default()),
            VehicleClass::SeriesHev,
        ),
        (
            parallel_hev_plant::ParallelHevPlant::vehicle(&md::parallel_hev_plant::Vars::default()),
            VehicleClass::ParallelHev,
        ),
        (
            power_split_hev_plant::PowerSplitHevPlant::vehicle(
                &md::power_split_hev_plant::Vars::default(),
            ),
            VehicleClass::PowerSplitHev,
        ),
    ];
    for (from_fmu, class) in pairs {
        let from_fmu = from_fmu.unwrap();
        let file = builtin(class);
        let (a, b) = (from_fmu.to_toml(), file.to_toml());
        let differences: Vec<String> = a
            .lines()
            .zip(b.lines())
            .filter(|(x, y)| x != y)
            .map(|(x, y)| format!("  FMU: {x}\n  file: {y}"))
            .collect();
        assert!(
            from_fmu == file,
            "{class:?}: the FMU's defaults differ from data/vehicles/{}.toml:\n{}",
            class.file_stem(),
            differences.join("\n")
        );
    }
}

#[test]
fn a_changed_parameter_changes_the_vehicle() {
    let vars = md::series_hev_plant::Vars {
        m: 1500.0,
        ..Default::default()
    };
    let v = series_hev_plant::SeriesHevPlant::vehicle(&vars).unwrap();
    assert_eq!(v.drivetrain.m, 1500.0);
    assert_ne!(v, builtin(VehicleClass::SeriesHev));
}
