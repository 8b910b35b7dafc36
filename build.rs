//! Reads every `modelDescription/*.xml`, checks it (`model_description::validate`)
//! and generates the Rust variable tables and GUIDs of the FMU binary, plus
//! the export of every fmi2 symbol for the models it lists.
//!
//! An XML `X.xml` must describe the model identifier `X`, and the crate must
//! define the model type `crate::<x_snake>::X` whose `Vars` are the generated
//! `crate::md::<x_snake>::Vars`; otherwise the build fails and names what is
//! missing (a variable the code uses but the XML lacks is a compile error
//! that names the field).

use model_description::contract::Group;
use std::fmt::Write;
use std::path::Path;

/// The setpoints and measurements a controller and a plant exchange, named
/// alike in both (inputs of the one, outputs of the other).
macro_rules! exchanged {
    ($($extra:literal),* $(,)?) => {
        &["engine_on", "P_em1", "P_em2", "P_L_set", "v", "a", "P_d", "w_d", "gear", "P_L", "SOE", $($extra),*]
    };
}

/// The contract of the FMUs: the variables that several of them declare
/// alike, generated as the traits of module `contract` (see
/// `model_description::contract`). A plant FMU is `PlantFmu<Vars>` over
/// `PlantSignals`, a controller `ControllerFmu<Vars>` over
/// `ControllerSignals`; the parameter groups build the vehicle.
const CONTRACT: &[Group] = &[
    Group {
        trait_name: "VehicleParams",
        doc: "The vehicle's parameters that every plant and controller declares (drive train, engine, battery, loads).",
        names: &[
            "m", "A_d", "C_d", "C_r", "rho", "g", "w_r", "f_r", "P_m_max", "E_cap", "eta_plus",
            "eta_minus", "beta", "P_b_min", "P_b_max", "SOE_min", "SOE_max", "P_L_base", "P_L_min",
            "P_L_max", "regen_fraction",
        ],
        role: None,
    },
    Group {
        trait_name: "GearParams",
        doc: "The gearbox's five ratios (conventional vehicle, P-HEV).",
        names: &["g_r1", "g_r2", "g_r3", "g_r4", "g_r5"],
        role: None,
    },
    Group {
        trait_name: "AlternatorParams",
        doc: "The alternator (conventional vehicle).",
        names: &[
            "alt_voltage", "alt_pulley_ratio", "alt_i_rated", "alt_omega_rated", "alt_omega_cut_in",
            "alt_omega_knee", "alt_omega_max", "alt_t_friction", "alt_k_windage", "alt_k_hysteresis",
            "alt_k_eddy", "alt_r_stator", "alt_v_rectifier", "alt_i_field_min", "alt_i_field_max",
        ],
        role: None,
    },
    Group {
        trait_name: "Machine1Params",
        doc: "Electric machine 1: the P-HEV's ISG, the S/P-HEV's MG1.",
        names: &["eta_mm1", "eta_gm1", "P_em1_min", "P_em1_max"],
        role: None,
    },
    Group {
        trait_name: "Machine2Params",
        doc: "Electric machine 2: the traction machine of the S-HEV and the S/P-HEV.",
        names: &["eta_mm2", "eta_gm2", "P_em2_min", "P_em2_max"],
        role: None,
    },
    Group {
        trait_name: "GeneratorParams",
        doc: "The S-HEV's generator.",
        names: &["eta_g", "P_g_max"],
        role: None,
    },
    Group {
        trait_name: "PlanetaryParams",
        doc: "The S/P-HEV's planetary gear set.",
        names: &["Z"],
        role: None,
    },
    Group {
        trait_name: "PlantSignals",
        doc: "Every plant FMU's signals: its cycle, the setpoints it takes, what it measures and reports.",
        names: exchanged![
            "cycle", "cycle_file", "SOE_0", "external_gear", "flexible_loads", "v_ext", "a_ext",
            "alpha_ext", "gear_ext", "alpha", "distance", "m_fuel", "fuel_rate", "engine_running",
            "P_m", "tau_m", "w_m", "P_em1_act", "P_em2_act", "P_e1", "P_e2", "P_b", "P_s", "E_s",
            "P_brake", "P_unmet", "clamp_count", "ledger.E_fuel", "ledger.W_m",
            "ledger.E_engine_loss", "ledger.E_clutch_loss", "ledger.E_machine_loss",
            "ledger.E_battery_loss", "ledger.dE_s", "ledger.E_loads", "ledger.E_inertia",
            "ledger.E_aero", "ledger.E_roll", "ledger.E_slope", "ledger.E_brake", "ledger.E_unmet",
            "ledger.E_unmet_load", "ledger.residual",
        ],
        role: Some("Plant"),
    },
    Group {
        trait_name: "DynamicPlantSignals",
        doc: "What the dynamic plant FMUs add to the plants' signals: the reference, the battery's terminal quantities and the forward model's own losses.",
        names: &[
            "v_ref", "v_error", "U_b", "I_b", "SOC", "ledger.E_gear_loss", "ledger.E_shaft_loss",
            "ledger.E_tire_loss", "ledger.dE_cap",
        ],
        role: Some("DynamicPlant"),
    },
    Group {
        trait_name: "DynamicsParams",
        doc: "The dynamics' parameters every dynamic plant declares: chassis, tire, driver, engine torque response (powernet::dynamic::params).",
        names: &[
            "chassis.J_w", "chassis.J_r", "chassis.k_s", "chassis.d_s", "chassis.x_f", "tire.B",
            "tire.C", "tire.D", "tire.E", "tire.sigma", "driver.T_p", "driver.k_p", "driver.k_i",
            "engine.T_e",
        ],
        role: Some("DynamicPlant"),
    },
    Group {
        trait_name: "EngineInertiaParams",
        doc: "The crankshaft's inertia of the dynamic plants whose engine turns on its own shaft (conventional vehicle, S-HEV, P-HEV).",
        names: &["engine.J_e"],
        role: None,
    },
    Group {
        trait_name: "GearboxDynamicsParams",
        doc: "The dynamics of clutch, gearbox and gear shifts (the dynamic conventional vehicle and P-HEV).",
        names: &[
            "gearbox.J_g", "gearbox.eta_g1", "gearbox.eta_g2", "gearbox.eta_g3", "gearbox.eta_g4",
            "gearbox.eta_g5", "gearbox.eta_fd", "gearbox.c_spin", "clutch.tau_max",
            "driver.t_shift", "driver.t_hold", "driver.k_reserve",
        ],
        role: None,
    },
    Group {
        trait_name: "ControllerSignals",
        doc: "Every controller FMU's signals: its strategy and tuning, the measurements it takes, the setpoints and diagnostics it gives.",
        names: exchanged![
            "strategy", "lambda", "lambda_0", "k_pi", "tau_pi", "lambda_min", "lambda_max",
            "pi_integral_max", "pi_kinetic", "mu_wear", "start_penalty", "pdm_extra_load",
            "bl_r_mo_only", "SOE_ref", "schedule_file", "lambda_used", "mode", "P_s_exp",
            "fuel_rate_exp", "cost", "bad_input_count", "k_pi_used",
        ],
        role: Some("Em"),
    },
];

fn main() {
    let dir = Path::new("modelDescription");
    println!("cargo:rerun-if-changed={}", dir.display());
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .expect("modelDescription/ folder")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "xml"))
        .collect();
    files.sort();

    let mut tables = String::new();
    let mut models = Vec::new();
    let mut descriptions = Vec::new();
    let mut failures = Vec::new();
    for path in &files {
        println!("cargo:rerun-if-changed={}", path.display());
        let text =
            std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let md = match model_description::parse(&text) {
            Ok(md) => md,
            Err(e) => {
                failures.push(format!("{}: {e}", path.display()));
                continue;
            }
        };
        if let Err(e) = model_description::validate(&md, &text) {
            for line in e.lines() {
                failures.push(format!("{}: {line}", path.display()));
            }
            continue;
        }
        let id = md
            .co_simulation
            .as_ref()
            .map(|c| c.model_identifier.clone())
            .unwrap_or_default();
        let stem = path
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or_default();
        if stem != id {
            failures.push(format!(
                "{}: the file must be named after its modelIdentifier `{id}`",
                path.display()
            ));
            continue;
        }
        tables.push_str(&model_description::codegen::generate(
            &md,
            &model_description::guid_of(&text),
        ));
        models.push(id);
        descriptions.push(md);
    }
    let contract = match model_description::contract::generate(
        CONTRACT,
        &descriptions.iter().collect::<Vec<_>>(),
    ) {
        Ok(c) => c,
        Err(e) => {
            failures.extend(e);
            String::new()
        }
    };
    if !failures.is_empty() {
        for f in &failures {
            println!("cargo:warning={f}");
        }
        panic!("model descriptions are not valid:\n{}", failures.join("\n"));
    }

    let mut out = String::new();
    writeln!(
        out,
        "/// Generated from modelDescription/*.xml by build.rs."
    )
    .unwrap();
    writeln!(out, "pub mod md {{\n{tables}\n}}").unwrap();
    out.push_str(&contract);
    writeln!(
        out,
        "/// Model identifiers of every FMU this binary serves."
    )
    .unwrap();
    writeln!(
        out,
        "pub const MODEL_IDENTIFIERS: &[&str] = &[{}];",
        models
            .iter()
            .map(|m| format!("{m:?}"))
            .collect::<Vec<_>>()
            .join(", ")
    )
    .unwrap();
    let paths: Vec<String> = models
        .iter()
        .map(|m| format!("crate::{}::{m}", model_description::codegen::module_name(m)))
        .collect();
    for (m, p) in models.iter().zip(&paths) {
        let module = model_description::codegen::module_name(m);
        writeln!(
            out,
            "const _: fn() = || {{ fn uses_generated_vars<M: ::fmi2_export::Model<Vars = crate::md::{module}::Vars>>() {{}} uses_generated_vars::<{p}>(); }};"
        )
        .unwrap();
    }
    writeln!(out, "::fmi2_export::export_fmi2!({});", paths.join(", ")).unwrap();
    let out_dir = std::env::var("OUT_DIR").expect("OUT_DIR");
    std::fs::write(Path::new(&out_dir).join("fmus.rs"), out).expect("write generated tables");
}
