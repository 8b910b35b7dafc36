//! `powernet lambda-star --class CLASS [--cycle CYCLE] [--step H] [--tol T]`:
//! the constant λ for which ECMS returns the battery to its initial SOE on a
//! cycle (thesis 4.2.1), with the vehicle definitions and data of the crate.
//!
//! CLASS: conventional, series_hev, parallel_hev, power_split_hev;
//! CYCLE: NEDC, WLTC, FTP-75, UDDS, HWFET, or a CSV file.

use powernet::cycle::{BuiltinCycle, Cycle};
use powernet::plant::Plant;
use powernet::sim;
use powernet::strategy::{Controller, StrategyKind};
use powernet::vehicle::{Vehicle, VehicleClass};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

fn usage() -> ExitCode {
    eprintln!("usage: powernet lambda-star --class conventional|series_hev|parallel_hev|power_split_hev [--cycle NEDC|WLTC|FTP-75|UDDS|HWFET|FILE.csv] [--step 1.0] [--tol 0.001]");
    ExitCode::from(2)
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.first().map(String::as_str) != Some("lambda-star") {
        return usage();
    }
    let (mut class, mut cycle, mut h, mut tol) = (None, "NEDC".to_owned(), 1.0, 0.001);
    let mut it = args[1..].iter();
    while let Some(a) = it.next() {
        let v = it.next();
        match (a.as_str(), v) {
            ("--class", Some(c)) => {
                class = VehicleClass::ALL.into_iter().find(|k| k.file_stem() == c)
            }
            ("--cycle", Some(c)) => cycle = c.clone(),
            ("--step", Some(x)) => match x.parse() {
                Ok(x) => h = x,
                Err(_) => return usage(),
            },
            ("--tol", Some(x)) => match x.parse() {
                Ok(x) => tol = x,
                Err(_) => return usage(),
            },
            _ => return usage(),
        }
    }
    let Some(class) = class else { return usage() };
    let data = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("data");
    let cyc = match BuiltinCycle::from_name(&cycle) {
        Some(b) => Cycle::builtin(b, &data.join("cycles")),
        None => Cycle::from_csv_file(Path::new(&cycle)),
    };
    let cyc = match cyc {
        Ok(c) => c,
        Err(e) => {
            eprintln!("powernet: {e}");
            return ExitCode::FAILURE;
        }
    };
    let vehicle = match Vehicle::builtin(class, &data) {
        Ok(v) => v,
        Err(e) => {
            eprintln!("powernet: {e}");
            return ExitCode::FAILURE;
        }
    };
    let s = sim::lambda_star(
        || Plant::new(vehicle.clone(), &data).expect("validated vehicle"),
        |l| {
            let mut k = Controller::new(vehicle.clone(), &data, StrategyKind::Ecms)
                .expect("validated vehicle");
            k.lambda = l;
            k
        },
        &cyc,
        h,
        tol,
    );
    println!(
        "{} on {} (h = {h} s): {} runs",
        vehicle.name,
        cyc.name(),
        s.iterations
    );
    match &s.bracket {
        None => println!(
            "lambda* = {:.6e} g/J: fuel {:.2} g, SOE {:.3} % -> {:.3} %",
            s.lambda,
            s.run.m_fuel,
            s.run.soe_0 * 100.0,
            s.run.soe_end * 100.0
        ),
        Some((lo, r_lo, hi, r_hi, fuel)) => {
            println!("SOE(T) jumps between lambda = {lo:.6e} and {hi:.6e} g/J:");
            println!(
                "  {lo:.6e} g/J: fuel {:.2} g, SOE end {:.3} %",
                r_lo.m_fuel,
                r_lo.soe_end * 100.0
            );
            println!(
                "  {hi:.6e} g/J: fuel {:.2} g, SOE end {:.3} %",
                r_hi.m_fuel,
                r_hi.soe_end * 100.0
            );
            println!("  fuel interpolated to SOE(T) = SOE(0): {fuel:.2} g");
        }
    }
    ExitCode::SUCCESS
}
