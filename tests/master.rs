//! The co-simulation master (`fmu-master`) on the packaged FMUs and SSPs:
//! agreement with the in-process run, the errors it finds before the first
//! step, and a run that an FMU stops with fmi2Error.

mod common;

use fmu_master::ssd::{Ssp, SystemDescription};
use fmu_master::system::{self, RunOptions};
use powernet::cycle::{BuiltinCycle, Cycle};
use powernet::plant::Plant;
use powernet::strategy::{Controller, StrategyKind};
use powernet::vehicle::{Vehicle, VehicleClass};
use std::io::{Read, Write};
use std::path::{Path, PathBuf};

fn scratch(name: &str) -> PathBuf {
    let d = fmu_master::scratch_dir(&format!("test-{name}"));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn opts(record: &[&str]) -> RunOptions {
    RunOptions {
        step: 1.0,
        stop: None,
        record: record.iter().map(|s| s.to_string()).collect(),
    }
}

/// The system of `class` from its SSP, unpacked into `dir`.
fn unpacked(class: &str, dir: &Path) -> Ssp {
    Ssp::open(&common::fmu_dir().join(format!("{class}.ssp")), dir).unwrap()
}

#[test]
fn the_power_split_system_gives_the_in_process_fuel() {
    let res = fmu_master::run_ssp(
        &common::fmu_dir().join("PowerSplitHev.ssp"),
        &opts(&["plant.m_fuel", "plant.SOE", "controller.mode"]),
    )
    .unwrap();
    assert!(res.error.is_none(), "{:?}", res.error);
    assert_eq!(res.rows.len(), 1181);
    let data = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fmu-src/powernet/data");
    let v = Vehicle::builtin(VehicleClass::PowerSplitHev, &data).unwrap();
    let nedc = Cycle::builtin(BuiltinCycle::Nedc, &data.join("cycles")).unwrap();
    let r = powernet::sim::run(
        Plant::new(v.clone(), &data).unwrap(),
        Controller::new(v, &data, StrategyKind::EcmsPi).unwrap(),
        &nedc,
        1.0,
        0.75,
    );
    let fuel = res.last("plant.m_fuel").unwrap();
    assert!(
        (fuel - r.m_fuel).abs() <= 1e-9 * r.m_fuel,
        "{fuel} vs {}",
        r.m_fuel
    );
    assert!((res.last("plant.SOE").unwrap() - r.soe_end).abs() < 1e-12);
    // The setpoints of t reach the plant at t: no one-step delay.
    assert!(res.notes.is_empty(), "{:?}", res.notes);
}

#[test]
fn every_class_runs_from_its_ssp() {
    for class in ["Conventional", "SeriesHev", "ParallelHev"] {
        let res = fmu_master::run_ssp(
            &common::fmu_dir().join(format!("{class}.ssp")),
            &opts(&["plant.m_fuel"]),
        )
        .unwrap();
        assert!(res.error.is_none(), "{class}: {:?}", res.error);
        let fuel = res.last("plant.m_fuel").unwrap();
        assert!(fuel > 300.0 && fuel < 700.0, "{class}: {fuel} g");
    }
}

/// Rewrites the FMU `name` in `dir` with `edit` applied to its XML (and
/// without its binary when `drop_binary`).
fn edited_fmu(dir: &Path, name: &str, edit: &dyn Fn(&str) -> String, drop_binary: bool) {
    let path = dir.join("resources").join(name);
    let mut zin = zip::ZipArchive::new(std::fs::File::open(&path).unwrap()).unwrap();
    let mut files = Vec::new();
    for i in 0..zin.len() {
        let mut f = zin.by_index(i).unwrap();
        let mut bytes = Vec::new();
        f.read_to_end(&mut bytes).unwrap();
        files.push((f.name().to_owned(), bytes));
    }
    drop(zin);
    let mut z = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
    let o = zip::write::SimpleFileOptions::default();
    for (n, bytes) in files {
        if drop_binary && n.ends_with(".so") {
            continue;
        }
        z.start_file(n.as_str(), o).unwrap();
        if n == "modelDescription.xml" {
            z.write_all(edit(std::str::from_utf8(&bytes).unwrap()).as_bytes())
                .unwrap();
        } else {
            z.write_all(&bytes).unwrap();
        }
    }
    z.finish().unwrap();
}

fn check(sys: &SystemDescription, root: &Path) -> String {
    match system::open(sys, root) {
        Ok(_) => String::new(),
        Err(e) => e.to_string(),
    }
}

#[test]
fn errors_are_found_before_the_first_step_and_named() {
    let dir = scratch("errors");
    let ssp = unpacked("SeriesHev", &dir);
    // A renamed controller output.
    let mut s = ssp.system.clone();
    s.connections[7].start_connector = "P_em9".into();
    let e = check(&s, &ssp.root);
    assert!(
        e.contains("component `controller`") && e.contains("no variable `P_em9`"),
        "{e}"
    );
    // A connection that starts at an input.
    let mut s = ssp.system.clone();
    s.connections.push(fmu_master::ssd::Connection {
        start_element: "plant".into(),
        start_connector: "P_em1".into(),
        end_element: "controller".into(),
        end_connector: "SOE_ref".into(),
    });
    let e = check(&s, &ssp.root);
    assert!(e.contains("plant.P_em1 is an input"), "{e}");
    // Integer into Real.
    let mut s = ssp.system.clone();
    s.connections[0].start_connector = "gear".into();
    s.connections.retain(|c| c.end_connector != "gear");
    let e = check(&s, &ssp.root);
    assert!(e.contains("type mismatch, Integer → Real"), "{e}");
    // A unit changed in the controller's description.
    edited_fmu(
        &ssp.root,
        "SeriesHevEm.fmu",
        &|x| {
            let at = x.find("name=\"P_d\" valueReference").unwrap();
            let u = at + x[at..].find("unit=\"W\"").unwrap();
            format!("{}unit=\"kW\"{}", &x[..u], &x[u + 8..])
        },
        false,
    );
    let e = check(&ssp.system, &ssp.root);
    assert!(
        e.contains("plant.P_d → controller.P_d: unit mismatch, W → kW"),
        "{e}"
    );
    let dir = scratch("errors-binary");
    let ssp = unpacked("SeriesHev", &dir);
    edited_fmu(&ssp.root, "SeriesHevEm.fmu", &|x| x.to_owned(), true);
    let e = check(&ssp.system, &ssp.root);
    assert!(
        e.contains("component `controller`") && e.contains("does not load"),
        "{e}"
    );
    // A GUID the binary does not know: refused at instantiation, before any step.
    let dir = scratch("errors-guid");
    let ssp = unpacked("SeriesHev", &dir);
    edited_fmu(
        &ssp.root,
        "SeriesHevPlant.fmu",
        &|x| {
            let a = x.find("guid=\"").unwrap() + 6;
            format!("{}00000000{}", &x[..a], &x[a + 8..])
        },
        false,
    );
    let (fmus, _) = system::open(&ssp.system, &ssp.root).unwrap();
    let e = system::run(&ssp.system, &fmus, &opts(&[]))
        .unwrap_err()
        .to_string();
    assert!(e.contains("fmi2Instantiate of `plant` failed"), "{e}");
}

#[test]
fn an_fmu_error_mid_cycle_stops_the_run_and_keeps_the_results() {
    // The FMUs are set up for the system's 1180 s; asking for more makes
    // the plant refuse the step past its stop time.
    let dir = scratch("midcycle");
    let ssp = unpacked("ParallelHev", &dir);
    let (fmus, _) = system::open(&ssp.system, &ssp.root).unwrap();
    let mut o = opts(&["plant.m_fuel"]);
    o.stop = Some(1200.0);
    let res = system::run(&ssp.system, &fmus, &o).unwrap();
    let e = res.error.as_ref().expect("stopped").to_string();
    assert!(
        e.contains("stopped at t = 1180 s") && e.contains("`plant`"),
        "{e}"
    );
    assert_eq!(res.rows.len(), 1181, "the rows up to the error are kept");
    assert!(res.rows.last().unwrap()[1] > 300.0);
}

#[test]
fn the_swap_matrix_runs_pairs_by_the_contract() {
    use fmu_master::study::{self, SwapCase};
    let d = common::fmu_dir();
    let case = |strategy: (&str, i32)| SwapCase {
        controller: d.join("SeriesHevEm.fmu"),
        plant: d.join("SeriesHevPlant.fmu"),
        cycle: ("NEDC".into(), 1, 1180.0),
        strategy: (strategy.0.into(), strategy.1),
        schedule_file: None,
        parameters: Vec::new(),
    };
    let cases = [case(("baseline", 1)), case(("ecms_pi", 3))];
    let out = study::parallel(&cases, 2, "test", &|c| {
        study::outcome(&study::swap_system(c), Path::new("/"), 1.0)
    });
    assert!(out.iter().all(|o| o.error.is_none()), "{out:?}");
    // The series HEV's baseline (docs/plant.md) and its PI run (docs/controller.md).
    assert!((out[0].m_fuel - 582.1).abs() < 0.05, "{}", out[0].m_fuel);
    assert!((out[0].soe_end - 0.75).abs() < 1e-9);
    assert!((out[1].m_fuel - 496.2).abs() < 0.05, "{}", out[1].m_fuel);
    let corr = out[1].m_fuel_corrected.unwrap();
    assert!(
        corr > out[1].m_fuel,
        "SOE ends low: the correction adds fuel ({corr})"
    );
    assert_eq!(out[1].clamps, Some(0.0));
    // A plant that is not an FMU: the cell reports the error, the others run.
    let mut bad = case(("baseline", 1));
    bad.plant = d.join("missing.fmu");
    let o = study::outcome(&study::swap_system(&bad), Path::new("/"), 1.0);
    assert!(o.error.unwrap().contains("cannot open"));
}

#[test]
fn a_sweep_covers_every_combination() {
    use fmu_master::fmu::Value;
    use fmu_master::study;
    let dir = scratch("sweep");
    let ssp = unpacked("SeriesHev", &dir);
    let params = vec![
        (
            "controller.tau_pi".to_string(),
            vec![Value::Real(60.0), Value::Real(85.0)],
        ),
        (
            "plant.cycle".to_string(),
            vec![Value::Integer(1), Value::Integer(5)],
        ),
    ];
    let points = study::combinations(&params);
    assert_eq!(points.len(), 4);
    let systems: Vec<_> = points
        .iter()
        .map(|p| study::with_parameters(&ssp.system, p).unwrap())
        .collect();
    let out = study::parallel(&systems, 2, "test", &|s| study::outcome(s, &ssp.root, 1.0));
    assert!(out.iter().all(|o| o.error.is_none()), "{out:?}");
    // The HWFET (cycle 5, 765 s) is run for the system's 1180 s: the plant
    // holds the cycle's end; it differs from the NEDC.
    assert!((out[0].m_fuel - out[1].m_fuel).abs() > 1.0);
    assert!(study::with_parameters(&ssp.system, &[("nobody.x".into(), Value::Real(1.0))]).is_err());
}

#[test]
fn instances_stepped_from_several_threads_give_the_sequential_results() {
    use fmu_master::study;
    let dir = scratch("threads");
    let ssp = unpacked("PowerSplitHev", &dir);
    let o = opts(&[
        "plant.m_fuel",
        "plant.SOE",
        "controller.P_em1",
        "controller.P_em2",
    ]);
    let (fmus, _) = system::open(&ssp.system, &ssp.root).unwrap();
    let alone = system::run(&ssp.system, &fmus, &o).unwrap();
    // Four systems at once on four threads, each with its own instances.
    let jobs = [0, 1, 2, 3];
    let runs = study::parallel(&jobs, 4, "test", &|_| {
        let (fmus, _) = system::open(&ssp.system, &ssp.root).unwrap();
        system::run(&ssp.system, &fmus, &o).unwrap().rows
    });
    for rows in runs {
        assert_eq!(rows.len(), alone.rows.len());
        for (a, b) in rows.iter().zip(&alone.rows) {
            assert!(
                a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits()),
                "{a:?} vs {b:?}"
            );
        }
    }
}
