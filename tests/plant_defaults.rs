//! The plant FMUs' parameter defaults (start values in modelDescription/)
//! are the vehicle definitions of fmu-src/powernet/data/vehicles/: the two
//! places that hold the thesis' values must agree; the dynamic plants'
//! own parameters are the forward plants' defaults
//! (`powernet::dynamic::params`).

use fmi2_export::{Causality, ModelInfo, VarInfo, VarKind, VarValues, Variability, Variables};
use powernet::dynamic::params::Dynamics;
use powernet::vehicle::{Vehicle, VehicleClass};
use powernet_fmus::controller::{params, ControllerVehicle};
use powernet_fmus::dynamic_plant::DynamicPlantVehicle;
use powernet_fmus::md;
use powernet_fmus::plant::PlantVehicle;
use std::path::Path;

fn builtin(class: VehicleClass) -> Vehicle {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("fmu-src/powernet/data");
    Vehicle::builtin(class, &data).unwrap()
}

/// Asserts that `got` (`what`) is the vehicle definition `file` of `class`,
/// listing the lines of their TOML that differ.
fn assert_same(got: &Vehicle, file: &Vehicle, class: VehicleClass, what: &str) {
    let (a, b) = (got.to_toml(), file.to_toml());
    let differences: Vec<String> = a
        .lines()
        .zip(b.lines())
        .filter(|(x, y)| x != y)
        .map(|(x, y)| format!("  FMU: {x}\n  file: {y}"))
        .collect();
    assert!(
        got == file,
        "{class:?}: {what} differs from data/vehicles/{}.toml:\n{}",
        class.file_stem(),
        differences.join("\n")
    );
}

#[test]
fn fmu_defaults_are_the_vehicle_definitions() {
    let pairs = [
        (
            md::conventional_plant::Vars::default().vehicle(),
            VehicleClass::Conventional,
        ),
        (
            md::series_hev_plant::Vars::default().vehicle(),
            VehicleClass::SeriesHev,
        ),
        (
            md::parallel_hev_plant::Vars::default().vehicle(),
            VehicleClass::ParallelHev,
        ),
        (
            md::power_split_hev_plant::Vars::default().vehicle(),
            VehicleClass::PowerSplitHev,
        ),
        (
            md::conventional_dynamic_plant::Vars::default().vehicle(),
            VehicleClass::Conventional,
        ),
        (
            md::series_hev_dynamic_plant::Vars::default().vehicle(),
            VehicleClass::SeriesHev,
        ),
        (
            md::power_split_hev_dynamic_plant::Vars::default().vehicle(),
            VehicleClass::PowerSplitHev,
        ),
        (
            md::parallel_hev_dynamic_plant::Vars::default().vehicle(),
            VehicleClass::ParallelHev,
        ),
    ];
    for (from_fmu, class) in pairs {
        let from_fmu = from_fmu.unwrap();
        let file = builtin(class);
        assert_same(&from_fmu, &file, class, "the FMU's defaults");
    }
}

#[test]
fn a_changed_parameter_changes_the_vehicle() {
    let vars = md::series_hev_plant::Vars {
        m: 1500.0,
        ..Default::default()
    };
    let v = vars.vehicle().unwrap();
    assert_eq!(v.drivetrain.m, 1500.0);
    assert_ne!(v, builtin(VehicleClass::SeriesHev));
}

/// The controller FMUs' control models are the same vehicle definitions, and
/// their PI defaults are `PiTuning::critical` of the class's battery.
#[test]
fn controller_defaults_are_the_vehicle_definitions_and_the_default_pi() {
    use powernet::strategy::{PiTuning, LAMBDA_0};
    // (control model, parameters, class) of a controller FMU's defaults.
    macro_rules! defaults {
        ($module:ident, $class:ident) => {{
            let vars = md::$module::Vars::default();
            (vars.vehicle(), params(&vars), VehicleClass::$class)
        }};
    }
    let pairs = [
        defaults!(conventional_em, Conventional),
        defaults!(series_hev_em, SeriesHev),
        defaults!(parallel_hev_em, ParallelHev),
        defaults!(power_split_hev_em, PowerSplitHev),
    ];
    for (vehicle, params, class) in pairs {
        let mut vehicle = vehicle.unwrap();
        let file = builtin(class);
        // A controller measures the SOE: its control model has no initial SOE.
        vehicle.soe_0 = file.soe_0;
        assert_same(&vehicle, &file, class, "the controller's control model");
        let want = PiTuning::critical(file.battery.e_cap);
        let got = params.pi;
        for (name, a, b) in [
            ("lambda_0", got.lambda_0, want.lambda_0),
            ("k_pi", got.k, want.k),
            ("tau_pi", got.tau, want.tau),
            ("lambda_min", got.lambda_min, want.lambda_min),
            ("lambda_max", got.lambda_max, want.lambda_max),
            ("pi_integral_max", got.integral_max, want.integral_max),
            ("pi_kinetic", got.kinetic, want.kinetic),
        ] {
            assert!(
                (a - b).abs() <= 1e-12 * b.abs(),
                "{class:?}: {name} = {a} in the modelDescription, {b} in PiTuning::critical"
            );
        }
        assert_eq!(params.lambda, LAMBDA_0, "{class:?}: lambda");
    }
}

/// The parameters of a dynamic plant FMU that its quasi-static plant
/// `quasi_static` lacks: the dynamics' own.
fn dynamics_parameters(
    dynamic: &'static ModelInfo,
    quasi_static: &'static ModelInfo,
) -> Vec<&'static VarInfo> {
    let has = |info: &ModelInfo, name: &str| info.variables.iter().any(|v| v.name == name);
    for v in quasi_static.variables {
        assert!(
            has(dynamic, v.name),
            "{} lacks `{}` of {}",
            dynamic.model_identifier,
            v.name,
            quasi_static.model_identifier
        );
    }
    dynamic
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Parameter && !has(quasi_static, v.name))
        .collect()
}

/// The dynamics' parameters of the FMU whose variables are `V`: their start
/// values are the forward plant's defaults (`powernet::dynamic::params`),
/// and each reaches the parameter of its name (a bad value is refused
/// naming it). Returns how many there are.
fn check_dynamics<V>(quasi_static: &'static ModelInfo) -> usize
where
    V: DynamicPlantVehicle + Default + VarValues + Variables,
{
    let id = V::model_info().model_identifier;
    let defaults = V::default().dynamics();
    assert_eq!(
        defaults,
        Default::default(),
        "{id}: the start values of the dynamics' parameters are not the forward plant's defaults"
    );
    defaults.validate().unwrap();
    let params = dynamics_parameters(V::model_info(), quasi_static);
    for p in &params {
        assert_eq!(p.kind, VarKind::Real, "{id}: `{}`", p.name);
        assert_eq!(p.variability, Variability::Fixed, "{id}: `{}`", p.name);
        let mut v = V::default();
        assert!(v.set_real(p.vr, -1.0));
        let e = v
            .dynamics()
            .validate()
            .expect_err(&format!("{id}: `{} = -1` is not refused", p.name));
        assert!(
            e.starts_with(&format!("{} = -1", p.name)),
            "{id}: `{} = -1` reaches another parameter: {e}",
            p.name
        );
    }
    params.len()
}

#[test]
fn the_dynamics_parameters_are_the_forward_plants_defaults() {
    let counts = [
        check_dynamics::<md::conventional_dynamic_plant::Vars>(&md::conventional_plant::INFO),
        check_dynamics::<md::series_hev_dynamic_plant::Vars>(&md::series_hev_plant::INFO),
        check_dynamics::<md::parallel_hev_dynamic_plant::Vars>(&md::parallel_hev_plant::INFO),
        check_dynamics::<md::power_split_hev_dynamic_plant::Vars>(&md::power_split_hev_plant::INFO),
    ];
    // Chassis, tire, driver and engine response at least, each class.
    assert!(counts.iter().all(|&n| n >= 14), "{counts:?}");
}
