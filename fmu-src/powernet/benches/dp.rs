//! DP time and memory against the input grid (thesis 3.1.4), NEDC, h = 1 s:
//! `cargo bench -p powernet --bench dp [-- CLASS …]` (default: the S/P-HEV;
//! CLASS as in `powernet dp`). Prints, per input grid, the time of the input
//! tables and of the two DP passes on all cores, the bytes the tables and
//! the cost-to-go hold, and the process' peak resident memory (VmHWM).

use powernet::cycle::{BuiltinCycle, Cycle};
use powernet::dp::{self, DpOptions};
use powernet::plant::Plant;
use powernet::vehicle::{Vehicle, VehicleClass};
use std::path::PathBuf;
use std::time::Instant;

/// Peak resident set size of this process \[MiB\] (Linux), if known.
fn peak_rss_mib() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024.0)
}

fn main() {
    let data = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/data"));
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
    println!(
        "{:<22} {:>7} {:>9} {:>9} {:>9} {:>9} {:>10} {:>9}",
        "class",
        "dp [W]",
        "fuel [g]",
        "t_in [s]",
        "t_dp [s]",
        "total [s]",
        "data [MiB]",
        "peak MiB"
    );
    for class in classes {
        let v = Vehicle::builtin(class, &data).unwrap();
        let plant = Plant::new(v.clone(), &data).unwrap();
        for dp_w in [200.0, 100.0, 50.0, 20.0, 10.0] {
            let opts = DpOptions {
                dp: dp_w,
                de: 1000.0,
                threads,
                ..DpOptions::default()
            };
            let t = Instant::now();
            let p = dp::problem(&plant, &cyc, 1.0, &opts).unwrap();
            let t_in = t.elapsed().as_secs_f64();
            let r = dp::solve(&p, &opts).unwrap();
            let total = t.elapsed().as_secs_f64();
            println!(
                "{:<22} {:>7} {:>9.2} {:>9.2} {:>9.2} {:>9.2} {:>10.0} {:>9.0}",
                class.file_stem(),
                dp_w,
                r.m_fuel,
                t_in,
                r.t_dp,
                total,
                r.bytes as f64 / (1024.0 * 1024.0),
                peak_rss_mib().unwrap_or(f64::NAN)
            );
        }
    }
}
