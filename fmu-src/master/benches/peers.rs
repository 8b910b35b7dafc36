//! One table of the product's speed (`cargo bench -p fmu-master --bench
//! peers`, after `cargo fmu`): per class the controller's decision and the
//! plant's step in process; the S/P-HEV system through fmu-master at
//! h = 1 s and 0.01 s; the same system on the UDDS against FASTSim 3 (PyPI
//! `fastsim`, its bundled 2016 Prius on its bundled UDDS, installed into
//! `.venv-fastsim` on first use) in the same run, as time per simulated
//! step; and the share of an fmpy run's wall time that is spent inside the
//! FMUs (the master's time per step over fmpy's, examples/cosim.py).

use fmu_master::fmu::Value;
use fmu_master::ssd::Ssp;
use fmu_master::system::{self, RunOptions};
use powernet::cycle::{BuiltinCycle, Cycle};
use powernet::plant::Plant;
use powernet::strategy::{Controller, Measurement, StrategyKind};
use powernet::vehicle::{Vehicle, VehicleClass};
use std::path::PathBuf;
use std::process::Command;
use std::time::Instant;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Controller decision and plant step \[µs\] of `class` on the NEDC (ECMS with the PI estimate).
fn in_process(class: VehicleClass) -> (f64, f64) {
    let data = root().join("fmu-src/powernet/data");
    let v = Vehicle::builtin(class, &data).unwrap();
    let c = Cycle::builtin(BuiltinCycle::Nedc, &data.join("cycles")).unwrap();
    let mut plant = Plant::new(v.clone(), &data).unwrap();
    let mut ctl = Controller::new(v, &data, StrategyKind::EcmsPi).unwrap();
    let (mut t_ctl, mut t_plant) = (0.0, 0.0);
    let mut segments = Vec::new();
    let n = 1180;
    for k in 0..n {
        let t0 = k as f64;
        c.segments_into(t0, t0 + 1.0, &mut segments);
        let pv = plant.preview(&segments);
        let m = Measurement::of(&plant, &c, t0, &pv);
        let a = Instant::now();
        let d = ctl.decide(&m, 0.75, 1.0);
        ctl.advance(&m, 0.75, 1.0);
        let b = Instant::now();
        plant.step(&segments, &d.setpoints);
        t_plant += b.elapsed().as_secs_f64();
        t_ctl += (b - a).as_secs_f64();
    }
    (t_ctl / n as f64 * 1e6, t_plant / n as f64 * 1e6)
}

/// Turns of ours and a peer's runs (FASTSim, fmpy), the best of each kept.
const TURNS: usize = 5;

/// µs per communication step of the S/P-HEV system through fmu-master on
/// `cycle` (CycleKind) over `stop` s with step `h`; best of `reps`.
fn master(ssp: &Ssp, cycle: i32, stop: f64, h: f64, reps: usize) -> (f64, f64) {
    let mut sys = ssp.system.clone();
    sys.components[0].parameters = vec![("cycle".into(), Value::Integer(cycle))];
    sys.stop_time = Some(stop);
    let (fmus, _) = system::open(&sys, &ssp.root).unwrap();
    let o = RunOptions {
        step: h,
        stop: Some(stop),
        record: vec!["plant.m_fuel".into()],
    };
    let mut best = f64::INFINITY;
    let mut fuel = 0.0;
    for _ in 0..reps {
        let r = system::run(&sys, &fmus, &o).unwrap();
        assert!(r.error.is_none(), "{:?}", r.error);
        best = best.min(r.wall / (r.rows.len() - 1) as f64 * 1e6);
        fuel = r.last("plant.m_fuel").unwrap();
    }
    (best, fuel)
}

/// FASTSim 3's µs per step (best of 5 walks) and step count of its Prius on
/// its UDDS.
fn fastsim() -> Option<(f64, usize)> {
    let venv = root().join(".venv-fastsim");
    let py = venv.join("bin/python");
    if !py.is_file() {
        eprintln!("peers: installing fastsim==3.1.0 into .venv-fastsim");
        let ok = Command::new("python3")
            .args(["-m", "venv"])
            .arg(&venv)
            .status()
            .ok()?
            .success()
            && Command::new(venv.join("bin/pip"))
                .args(["install", "-q", "fastsim==3.1.0"])
                .status()
                .ok()?
                .success();
        if !ok {
            return None;
        }
    }
    let code = r#"
import fastsim as fsim, time
veh = fsim.Vehicle.from_resource('2016_TOYOTA_Prius_Two.yaml')
cyc = fsim.Cycle.from_resource('udds.csv')
n = len(fsim.SimDrive(veh, cyc).to_dict()['cyc']['time_seconds'])
best = 1e9
for _ in range(5):
    sd = fsim.SimDrive(veh, cyc)
    t = time.perf_counter()
    sd.walk()
    best = min(best, time.perf_counter() - t)
print(best / (n - 1) * 1e6, n)
"#;
    let out = Command::new(py).args(["-c", code]).output().ok()?;
    let text = String::from_utf8_lossy(&out.stdout);
    let mut f = text.split_whitespace();
    Some((f.next()?.parse().ok()?, f.next()?.parse().ok()?))
}

/// fmpy's µs per step of the S/P-HEV system on the NEDC (examples/cosim.py).
fn fmpy_us() -> Option<f64> {
    let py = root().join(".venv/bin/python");
    let out = Command::new(&py)
        .arg(root().join("examples/cosim.py"))
        .args(["PowerSplitHev", "--strategy", "ecms_pi"])
        .output()
        .ok()?;
    let text = String::from_utf8_lossy(&out.stdout);
    text.split(", ")
        .last()?
        .trim()
        .strip_suffix("us/step")?
        .trim()
        .parse()
        .ok()
}

fn main() {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_owned())
        })
        .unwrap_or_default();
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    println!("machine: {cpu}, {cores} cores");
    println!(
        "\n{:<36} {:>14} {:>14}",
        "in process, NEDC, ECMS + PI", "decision [µs]", "plant step [µs]"
    );
    for class in VehicleClass::ALL {
        let (c, p) = in_process(class);
        println!("{:<36} {:>14.2} {:>14.2}", format!("{class:?}"), c, p);
    }
    let fmu_dir = root().join("target/fmu");
    let dir = fmu_master::scratch_dir("peers");
    let ssp = Ssp::open(&fmu_dir.join("PowerSplitHev.ssp"), &dir).expect("cargo fmu first");
    let (h1, fuel1) = master(&ssp, 1, 1180.0, 1.0, 5);
    let (h001, fuel001) = master(&ssp, 1, 1180.0, 0.01, 1);
    println!(
        "\n{:<36} {:>14} {:>14}",
        "S/P-HEV system, fmu-master", "µs per step", "fuel [g]"
    );
    println!("{:<36} {:>14.2} {:>14.2}", "NEDC, h = 1 s", h1, fuel1);
    println!(
        "{:<36} {:>14.2} {:>14.2}",
        "NEDC, h = 0.01 s", h001, fuel001
    );
    // Ours and FASTSim's in turns, best of each: a slow spell of the
    // machine does not fall on one side only (ours takes milliseconds, so
    // five runs a turn).
    let (mut udds, mut fuel_udds) = (f64::INFINITY, 0.0);
    let mut peer: Option<(f64, usize)> = None;
    for _ in 0..TURNS {
        let (u, f) = master(&ssp, 4, 1369.0, 1.0, 5);
        (udds, fuel_udds) = (udds.min(u), f);
        if let Some((fs, n)) = fastsim() {
            peer = Some((peer.map_or(fs, |(b, _)| b.min(fs)), n));
        }
    }
    println!("{:<36} {:>14.2} {:>14.2}", "UDDS, h = 1 s", udds, fuel_udds);
    match peer {
        Some((fs, n)) => {
            println!(
                "{:<36} {:>14.2} {:>14}",
                format!("FASTSim 3.1.0, Prius, UDDS ({n} steps)"),
                fs,
                ""
            );
            println!(
                "{:<36} {:>14.2}",
                "ratio FASTSim / ours per step",
                fs / udds
            );
        }
        None => println!("FASTSim: not available (pip install fastsim==3.1.0 failed)"),
    }
    // fmpy and fmu-master in turns, best of each (as for FASTSim).
    let (mut inside, mut fmpy) = (h1, None::<f64>);
    for _ in 0..TURNS {
        inside = inside.min(master(&ssp, 1, 1180.0, 1.0, 5).0);
        if let Some(us) = fmpy_us() {
            fmpy = Some(fmpy.map_or(us, |b| b.min(us)));
        }
    }
    match fmpy {
        Some(us) => {
            println!("{:<36} {:>14.2}", "fmpy master (cosim.py), NEDC", us);
            println!(
                "{:<36} {:>13.1}%",
                "share of fmpy's time in the FMUs",
                inside / us * 100.0
            );
        }
        None => println!("fmpy: .venv missing (bash tests/setup.sh)"),
    }
    let _ = std::fs::remove_dir_all(&dir);
}
