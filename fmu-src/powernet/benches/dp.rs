//! DP time and memory (thesis 3.1.4), h = 1 s: `cargo bench -p powernet
//! --bench dp [-- CLASS …]` (default: the S/P-HEV; CLASS as in `powernet
//! dp`). Prints, per input grid on the NEDC, the time of the input tables
//! and of the two DP passes on all cores, the bytes the tables and the
//! cost-to-go hold, and the process' peak resident memory (VmHWM); then
//! the recorded runs ([`RECORDED`]), each in a process of its own so that
//! its peak is its own, so that a regression of the offline tool shows.

use powernet::cycle::{BuiltinCycle, Cycle};
use powernet::dp::{self, DpOptions};
use powernet::plant::Plant;
use powernet::vehicle::{Vehicle, VehicleClass};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Peak resident set size of this process \[MiB\] (Linux), if known.
fn peak_rss_mib() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024.0)
}

/// The recorded runs: the S/P-HEV's DP at 10 W on a cycle, with a start
/// penalty `m_start` \[g\] (0: the engine state left out of the state).
const RECORDED: [(BuiltinCycle, f64); 4] = [
    (BuiltinCycle::Nedc, 0.0),
    (BuiltinCycle::Nedc, 0.1),
    (BuiltinCycle::Wltc3b, 0.0),
    (BuiltinCycle::Wltc3b, 0.1),
];

/// The header of a table row.
fn header(first: &str) {
    println!(
        "{:<22} {:>7} {:>9} {:>9} {:>9} {:>9} {:>10} {:>9}",
        first, "dp [W]", "fuel [g]", "t_in [s]", "t_dp [s]", "total [s]", "data [MiB]", "peak MiB"
    );
}

/// Solves the DP of `class` on `cyc` and prints its row under `label`.
fn row(label: &str, class: VehicleClass, cyc: &Cycle, dp_w: f64, start_penalty: f64, data: &Path) {
    let v = Vehicle::builtin(class, data).unwrap();
    let plant = Plant::new(v, data).unwrap();
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let opts = DpOptions {
        dp: dp_w,
        de: 1000.0,
        threads,
        start_penalty,
    };
    let t = Instant::now();
    let p = dp::problem(&plant, cyc, 1.0, &opts).unwrap();
    let t_in = t.elapsed().as_secs_f64();
    let r = dp::solve(&p, &opts).unwrap();
    let total = t.elapsed().as_secs_f64();
    println!(
        "{:<22} {:>7} {:>9.2} {:>9.2} {:>9.2} {:>9.2} {:>10.0} {:>9.0}",
        label,
        dp_w,
        r.m_fuel,
        t_in,
        r.t_dp,
        total,
        r.bytes as f64 / (1024.0 * 1024.0),
        peak_rss_mib().unwrap_or(f64::NAN)
    );
}

fn main() {
    let data = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/data"));
    let args: Vec<String> = std::env::args().collect();
    // A recorded run in this process: `--recorded K`.
    if let Some(k) = args
        .iter()
        .position(|a| a == "--recorded")
        .and_then(|i| args.get(i + 1)?.parse::<usize>().ok())
    {
        let (which, m_start) = RECORDED[k];
        let cyc = Cycle::builtin(which, &data.join("cycles")).unwrap();
        let short = if which == BuiltinCycle::Nedc {
            "NEDC"
        } else {
            "WLTC 3b"
        };
        let label = format!("{short}, {m_start} g");
        row(
            &label,
            VehicleClass::PowerSplitHev,
            &cyc,
            10.0,
            m_start,
            &data,
        );
        return;
    }
    let cyc = Cycle::builtin(BuiltinCycle::Nedc, &data.join("cycles")).unwrap();
    let classes: Vec<VehicleClass> = {
        let named: Vec<VehicleClass> = std::env::args()
            .skip(1)
            .filter_map(|a| VehicleClass::ALL.into_iter().find(|k| k.file_stem() == a))
            .collect();
        if named.is_empty() {
            vec![VehicleClass::PowerSplitHev]
        } else {
            named
        }
    };
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    println!("NEDC, h = 1 s, state grid 1 kJ, {threads} thread(s)");
    header("class");
    for class in classes {
        for dp_w in [200.0, 100.0, 50.0, 20.0, 10.0] {
            row(class.file_stem(), class, &cyc, dp_w, 0.0, &data);
        }
    }
    println!("recorded: the S/P-HEV, 10 W, each run a process of its own");
    header("cycle, m_start");
    let exe = std::env::current_exe().unwrap();
    for k in 0..RECORDED.len() {
        let out = std::process::Command::new(&exe)
            .args(["--recorded", &k.to_string()])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        print!("{}", String::from_utf8_lossy(&out.stdout));
    }
}
