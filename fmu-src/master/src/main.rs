//! `fmu-master run SYSTEM.ssp [--step H] [--stop T] [--record c.v,…] [--out FILE.csv]`:
//! runs a system of FMI 2.0 co-simulation FMUs described by an SSP and
//! writes the recorded variables as CSV (to stdout without `--out`); the
//! last values and the wall time go to stderr.

use fmu_master::system::RunOptions;
use std::path::PathBuf;
use std::process::ExitCode;

fn usage() -> ExitCode {
    eprintln!("usage: fmu-master run SYSTEM.ssp [--step 1.0] [--stop T] [--record plant.m_fuel,plant.SOE] [--out FILE.csv]");
    ExitCode::from(2)
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.first().map(String::as_str) != Some("run") || args.len() < 2 {
        return usage();
    }
    let ssp = PathBuf::from(&args[1]);
    let mut opts = RunOptions {
        step: 1.0,
        stop: None,
        record: Vec::new(),
    };
    let mut out = None;
    let mut it = args[2..].iter();
    while let Some(a) = it.next() {
        match (a.as_str(), it.next()) {
            ("--step", Some(x)) => match x.parse() {
                Ok(x) => opts.step = x,
                Err(_) => return usage(),
            },
            ("--stop", Some(x)) => match x.parse() {
                Ok(x) => opts.stop = Some(x),
                Err(_) => return usage(),
            },
            ("--record", Some(x)) => opts.record = x.split(',').map(str::to_owned).collect(),
            ("--out", Some(x)) => out = Some(PathBuf::from(x)),
            _ => return usage(),
        }
    }
    let res = match fmu_master::run_ssp(&ssp, &opts) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("fmu-master: {e}");
            return ExitCode::FAILURE;
        }
    };
    for n in &res.notes {
        eprintln!("fmu-master: note: {n}");
    }
    let csv = res.to_csv();
    match &out {
        Some(p) => {
            if let Err(e) = std::fs::write(p, csv) {
                eprintln!("fmu-master: {}: {e}", p.display());
                return ExitCode::FAILURE;
            }
        }
        None => print!("{csv}"),
    }
    for name in res.names.iter().skip(1) {
        if let Some(x) = res.last(name) {
            eprintln!("{name} = {x}");
        }
    }
    eprintln!("{} rows, {:.3} s wall", res.rows.len(), res.wall);
    match res.error {
        Some(e) => {
            eprintln!("fmu-master: {e}");
            ExitCode::FAILURE
        }
        None => ExitCode::SUCCESS,
    }
}
