//! Every class' system (its controller FMU driving its plant FMU, thesis
//! defaults: NEDC, ECMS + PI, h = 1 s) through the `fmi` crate's FMI 2.0
//! importer, in the no-delay order (read the plant, set the controller's
//! inputs, read its setpoints, set them on the plant, step both); prints
//! the fuel per class (after `cargo fmu`):
//!
//! ```text
//! cargo run --release --example fmi_crate
//! ```
//!
//! `tests/fmi_import.rs` runs the same systems and checks them against the
//! in-process run.

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, Instance};
use fmi::CS;
use std::path::Path;

/// An instance of `import`, initialised with its defaults.
pub fn initialized(import: &Fmi2Import, name: &str) -> Instance<CS> {
    let mut i = import
        .instantiate_cs(name, false, false)
        .expect("instantiate");
    i.setup_experiment(None, 0.0, None).expect("setup");
    i.enter_initialization_mode().expect("enter init");
    i.exit_initialization_mode().expect("exit init");
    i
}

/// Sets each `(from, to)` Real of `to` to its `from` Real of `from`.
fn pass_reals(from: &mut Instance<CS>, to: &mut Instance<CS>, pairs: &[(u32, u32)]) {
    for &(f, t) in pairs {
        let mut x = [f64::NAN];
        from.get_real(&[f], &mut x).expect("get_real");
        to.set_real(&[t], &x).expect("set_real");
    }
}

/// The plant's fuel \[g\] after the NEDC of the system `class` from `dir`.
macro_rules! system_fuel {
    ($dir:expr, $class:literal, $pl:ident, $em:ident) => {{
        use powernet_fmus::md::{$em as em, $pl as pl};
        let import = |kind: &str| {
            fmi::import::from_path::<Fmi2Import>($dir.join(format!("{}{kind}.fmu", $class)))
                .expect("import the FMU")
        };
        let (pi, ci) = (import("Plant"), import("Em"));
        let mut p = initialized(&pi, "plant");
        let mut c = initialized(&ci, "controller");
        let reals = [
            (pl::vr::v, em::vr::v),
            (pl::vr::a, em::vr::a),
            (pl::vr::P_d, em::vr::P_d),
            (pl::vr::w_d, em::vr::w_d),
            (pl::vr::P_L, em::vr::P_L),
            (pl::vr::SOE, em::vr::SOE),
        ];
        let setpoints = [
            (em::vr::P_em1, pl::vr::P_em1),
            (em::vr::P_em2, pl::vr::P_em2),
            (em::vr::P_L_set, pl::vr::P_L_set),
        ];
        for k in 0..1180 {
            pass_reals(&mut p, &mut c, &reals);
            let mut g = [0];
            p.get_integer(&[pl::vr::gear], &mut g).expect("gear");
            c.set_integer(&[em::vr::gear], &g).expect("gear");
            pass_reals(&mut c, &mut p, &setpoints);
            let mut on = [0];
            c.get_boolean(&[em::vr::engine_on], &mut on)
                .expect("engine_on");
            p.set_boolean(&[pl::vr::engine_on], &on).expect("engine_on");
            p.do_step(k as f64, 1.0, true).expect("plant step");
            c.do_step(k as f64, 1.0, true).expect("controller step");
        }
        let mut fuel = [f64::NAN];
        p.get_real(&[pl::vr::m_fuel], &mut fuel).expect("m_fuel");
        fuel[0]
    }};
}

/// The NEDC fuel \[g\] of every class' system in `dir`, by class name.
pub fn fuels(dir: &Path) -> Vec<(&'static str, f64)> {
    vec![
        (
            "Conventional",
            system_fuel!(dir, "Conventional", conventional_plant, conventional_em),
        ),
        (
            "SeriesHev",
            system_fuel!(dir, "SeriesHev", series_hev_plant, series_hev_em),
        ),
        (
            "ParallelHev",
            system_fuel!(dir, "ParallelHev", parallel_hev_plant, parallel_hev_em),
        ),
        (
            "PowerSplitHev",
            system_fuel!(
                dir,
                "PowerSplitHev",
                power_split_hev_plant,
                power_split_hev_em
            ),
        ),
    ]
}

#[allow(dead_code)]
fn main() {
    let dir = std::env::var_os("FMU_DIR").map_or_else(
        || Path::new(env!("CARGO_MANIFEST_DIR")).join("target/fmu"),
        std::path::PathBuf::from,
    );
    for (class, fuel) in fuels(&dir) {
        println!("{class} {fuel:.3}");
    }
}
