//! Packages the DriveCycle FMU and drives it through the `fmi` crate's
//! FMI 2.0 importer (a host this project did not write): the NEDC, calls in
//! the wrong order, an FMU-state round trip, and the messages the FMU logs.

mod common;
#[path = "../examples/fmi_crate.rs"]
mod fmi_crate;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, Instance};
use fmi::traits::FmiStatus;
use fmi::CS;
use std::path::PathBuf;
use std::sync::{Mutex, Once, OnceLock};

/// Messages the FMU logged through the importer's callback (which forwards
/// to the `log` crate).
static LOG: Mutex<Vec<String>> = Mutex::new(Vec::new());

struct Capture;

impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }
    fn log(&self, record: &log::Record) {
        LOG.lock().unwrap().push(record.args().to_string());
    }
    fn flush(&self) {}
}

fn logged_since(start: usize) -> String {
    LOG.lock().unwrap()[start..].join("\n")
}

fn log_len() -> usize {
    LOG.lock().unwrap().len()
}

/// Builds the release binary and writes target/fmu/DriveCycle.fmu once.
fn fmu() -> &'static PathBuf {
    static FMU: OnceLock<PathBuf> = OnceLock::new();
    static LOGGER: Once = Once::new();
    LOGGER.call_once(|| {
        log::set_logger(&Capture).unwrap();
        log::set_max_level(log::LevelFilter::Trace);
    });
    FMU.get_or_init(|| {
        let mut opts = fmu_packager::Options::new(fmu_packager::default_workspace());
        opts.only = vec!["DriveCycle".into()];
        let paths = fmu_packager::build_and_package(&opts).expect("package DriveCycle");
        paths[0].clone()
    })
}

fn import() -> Fmi2Import {
    fmi::import::from_path::<Fmi2Import>(fmu()).expect("import DriveCycle.fmu")
}

const VR_V: u32 = 0;
const VR_DISTANCE: u32 = 3;
const VR_T_END: u32 = 4;
const VR_GEAR: u32 = 1;

use fmi_crate::initialized;

fn real(i: &mut Instance<CS>, vr: u32) -> f64 {
    let mut x = [f64::NAN];
    i.get_real(&[vr], &mut x).expect("get_real");
    x[0]
}

#[test]
fn nedc_through_the_fmi_crate() {
    let import = import();
    let mut i = initialized(&import, "nedc");
    assert_eq!(real(&mut i, VR_T_END), 1180.0);
    let mut gear_at_10 = -1;
    let mut v_max: f64 = 0.0;
    for k in 0..1180 {
        i.do_step(k as f64, 1.0, true).expect("do_step");
        v_max = v_max.max(real(&mut i, VR_V));
        if k + 1 == 10 {
            let mut g = [0];
            i.get_integer(&[VR_GEAR], &mut g).unwrap();
            gear_at_10 = g[0];
        }
    }
    let d = real(&mut i, VR_DISTANCE);
    assert!((d / 1000.0 - 11.01).abs() <= 0.01, "NEDC distance {d} m");
    assert_eq!(gear_at_10, 1);
    assert!(
        (v_max * 3.6 - 120.0).abs() < 1e-9,
        "max speed {} km/h",
        v_max * 3.6
    );
    i.terminate().expect("terminate");
}

#[test]
fn calls_in_the_wrong_order_fail_and_say_why() {
    let import = import();
    let mut i = import.instantiate_cs("order", false, false).unwrap();
    let start = log_len();
    assert!(i.do_step(0.0, 1.0, true).is_err());
    let msg = logged_since(start);
    assert!(
        msg.contains("fmi2DoStep") && msg.contains("Instantiated"),
        "log: {msg}"
    );
    let mut x = [0.0];
    assert!(i.get_real(&[VR_V], &mut x).is_err(), "GetReal before init");
    assert!(i.exit_initialization_mode().is_err());
    // The instance survives and goes on normally.
    i.setup_experiment(None, 0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    assert!(i.exit_initialization_mode().is_err(), "exit twice");
    let start = log_len();
    assert!(
        i.set_real(&[VR_V], &[3.0]).is_err(),
        "an output cannot be set"
    );
    assert!(logged_since(start).contains("`v`"));
    i.do_step(0.0, 1.0, true).unwrap();
    assert!(i.do_step(0.0, 1.0, true).is_err(), "time went backwards");
    assert!(i.do_step(1.0, 0.0, true).is_err(), "zero step");
    assert!(i.do_step(1.0, -1.0, true).is_err(), "negative step");
    i.do_step(1.0, 1.0, true).unwrap();
    assert!(i.cancel_step().is_err(), "no asynchronous step to cancel");
    assert!(i.last_successful_time().unwrap() == 2.0);
}

#[test]
fn fmu_state_round_trip_continues_exactly() {
    let import = import();
    let mut a = initialized(&import, "a");
    for k in 0..500 {
        a.do_step(k as f64, 1.0, true).unwrap();
    }
    let s = a.get_fmu_state().unwrap();
    let bytes = a.serialize_fmu_state(&s).unwrap();
    let run = |i: &mut Instance<CS>| -> Vec<f64> {
        (500..1180)
            .map(|k| {
                i.do_step(k as f64, 1.0, true).unwrap();
                real(i, VR_DISTANCE)
            })
            .collect()
    };
    let uninterrupted = run(&mut a);

    // Into another instance, from the serialized bytes.
    let mut b = initialized(&import, "b");
    let restored = b.deserialize_fmu_state(&bytes).unwrap();
    b.set_fmu_state(&restored).ok().expect("set state");
    assert_eq!(run(&mut b), uninterrupted);

    // Truncated bytes are refused, and the instance is unharmed.
    let start = log_len();
    assert!(b.deserialize_fmu_state(&bytes[..bytes.len() - 5]).is_err());
    assert!(logged_since(start).contains("truncated"));
    assert!(b.deserialize_fmu_state(b"not a state at all").is_err());
    b.set_fmu_state(&restored).ok().expect("set state");
    assert_eq!(run(&mut b), uninterrupted);
}

/// Every class' system through the `fmi` crate's importer, in the no-delay
/// order (`examples/fmi_crate.rs`), gives the fuel of the in-process run
/// (and so of fmu-master and the fmpy master, docs/master.md).
#[test]
fn every_system_through_the_fmi_crate() {
    use powernet::vehicle::{Vehicle, VehicleClass};
    let data = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fmu-src/powernet/data");
    let nedc =
        powernet::cycle::Cycle::builtin(powernet::cycle::BuiltinCycle::Nedc, &data.join("cycles"))
            .unwrap();
    for ((name, fuel), class) in fmi_crate::fuels(common::fmu_dir())
        .into_iter()
        .zip(VehicleClass::ALL)
    {
        let v = Vehicle::builtin(class, &data).unwrap();
        let r = powernet::sim::run(
            powernet::plant::Plant::new(v.clone(), &data).unwrap(),
            powernet::strategy::Controller::new(v, &data, powernet::strategy::StrategyKind::EcmsPi)
                .unwrap(),
            &nedc,
            1.0,
            0.75,
        );
        assert!(
            (fuel - r.m_fuel).abs() <= 1e-9 * r.m_fuel,
            "{name}: {fuel} vs {}",
            r.m_fuel
        );
    }
}
