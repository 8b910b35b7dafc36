//! `fmu-master run SYSTEM.ssp [--step H] [--stop T] [--record c.v,…] [--out FILE.csv]`:
//! runs a system of FMI 2.0 co-simulation FMUs described by an SSP and
//! writes the recorded variables as CSV (to stdout without `--out`); the
//! last values and the wall time go to stderr.
//!
//! `fmu-master swap --controllers A.fmu,… --plants X.fmu,… [--cycles NEDC,WLTC,…]
//! [--strategies baseline,ecms,ecms_pi,schedule] [--schedule FILE.csv] [--step H] [--threads N]`: every
//! controller on every plant (wired by the signal contract, docs/master.md)
//! on every cycle and strategy, on all cores; prints the comparison table.
//!
//! `fmu-master sweep SYSTEM.ssp --param c.v=x,y,… [--param …] [--step H]
//! [--threads N] [--out FILE.csv]`: the system for every combination of
//! the parameter values, on all cores; prints (and writes) the table.

use fmu_master::fmu::Value;
use fmu_master::ssd::Ssp;
use fmu_master::study::{self, Outcome, SwapCase};
use fmu_master::system::RunOptions;
use std::path::PathBuf;
use std::process::ExitCode;

fn usage() -> ExitCode {
    eprintln!("usage: fmu-master run SYSTEM.ssp [--step 1.0] [--stop T] [--record plant.m_fuel,plant.SOE] [--out FILE.csv]");
    eprintln!("       fmu-master swap --controllers A.fmu,… --plants X.fmu,… [--cycles NEDC,WLTC] [--strategies baseline,ecms,ecms_pi,schedule] [--schedule FILE.csv] [--step 1.0] [--threads N]");
    eprintln!("       fmu-master sweep SYSTEM.ssp --param component.variable=v1,v2,… [--param …] [--step 1.0] [--threads N] [--out FILE.csv]");
    ExitCode::from(2)
}

/// `--step H` or `--threads N` of swap and sweep; false when the value does not parse.
fn step_or_threads(key: &str, value: &str, step: &mut f64, threads: &mut usize) -> bool {
    match key {
        "--step" => value.parse().map(|x| *step = x).is_ok(),
        _ => value.parse().map(|x| *threads = x).is_ok(),
    }
}

fn threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

fn opt(x: &Option<f64>, prec: usize) -> String {
    x.map_or("–".to_owned(), |v| format!("{v:.prec$}"))
}

fn row(o: &Outcome) -> String {
    format!(
        "{:>9.2} {:>10} {:>7.2}% {:>+8.2}% {:>7} {:>10} {:>7.2}{}",
        o.m_fuel,
        opt(&o.m_fuel_corrected, 2),
        o.soe_end * 100.0,
        (o.soe_end - o.soe_0) * 100.0,
        opt(&o.clamps, 0),
        opt(&o.e_unmet.map(|e| e / 1000.0), 1),
        o.wall,
        o.error
            .as_ref()
            .map_or(String::new(), |e| format!("  error: {e}"))
    )
}

const HEADER: &str = "fuel [g] corr. [g]  SOE end    ΔSOE  clamps unmet [kJ] wall [s]";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("run") => run(&args[1..]),
        Some("swap") => swap(&args[1..]),
        Some("sweep") => sweep(&args[1..]),
        _ => usage(),
    }
}

fn run(args: &[String]) -> ExitCode {
    let Some(ssp) = args.first().map(PathBuf::from) else {
        return usage();
    };
    let mut opts = RunOptions {
        step: 1.0,
        stop: None,
        record: Vec::new(),
    };
    let mut out = None;
    let mut it = args[1..].iter();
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

fn stem(p: &std::path::Path) -> String {
    p.file_stem().map_or_else(
        || p.display().to_string(),
        |s| s.to_string_lossy().into_owned(),
    )
}

fn swap(args: &[String]) -> ExitCode {
    let (mut controllers, mut plants) = (Vec::new(), Vec::new());
    let mut cycles = vec!["NEDC".to_owned()];
    let mut strategies = vec![
        "baseline".to_owned(),
        "ecms".to_owned(),
        "ecms_pi".to_owned(),
    ];
    let mut schedule: Option<PathBuf> = None;
    let (mut step, mut n_threads) = (1.0, threads());
    let mut it = args.iter();
    let list = |x: &String| x.split(',').map(str::to_owned).collect::<Vec<_>>();
    while let Some(a) = it.next() {
        match (a.as_str(), it.next()) {
            ("--controllers", Some(x)) => controllers = list(x),
            ("--plants", Some(x)) => plants = list(x),
            ("--cycles", Some(x)) => cycles = list(x),
            ("--strategies", Some(x)) => strategies = list(x),
            ("--schedule", Some(x)) => schedule = Some(PathBuf::from(x)),
            (k @ ("--step" | "--threads"), Some(x)) => {
                if !step_or_threads(k, x, &mut step, &mut n_threads) {
                    return usage();
                }
            }
            _ => return usage(),
        }
    }
    if controllers.is_empty() || plants.is_empty() {
        return usage();
    }
    let mut cases = Vec::new();
    for cy in &cycles {
        let Some(&(name, kind, t)) = study::CYCLES.iter().find(|c| c.0.eq_ignore_ascii_case(cy))
        else {
            eprintln!("fmu-master: unknown cycle `{cy}` (one of NEDC, WLTC, FTP-75, UDDS, HWFET, mountain)");
            return ExitCode::from(2);
        };
        for st in &strategies {
            let Some(&(sname, sval)) = study::STRATEGIES.iter().find(|s| s.0 == st) else {
                eprintln!("fmu-master: unknown strategy `{st}` (one of baseline, ecms, ecms_pi, schedule)");
                return ExitCode::from(2);
            };
            if sname == "schedule" && schedule.is_none() {
                eprintln!("fmu-master: strategy schedule needs --schedule FILE.csv");
                return ExitCode::from(2);
            }
            for p in &plants {
                for c in &controllers {
                    cases.push(SwapCase {
                        controller: PathBuf::from(c),
                        plant: PathBuf::from(p),
                        cycle: (name.to_owned(), kind, t),
                        strategy: (sname.to_owned(), sval),
                        schedule_file: (sname == "schedule").then(|| schedule.clone()).flatten(),
                    });
                }
            }
        }
    }
    let out = study::parallel(&cases, n_threads, "swap", &|c| {
        study::outcome(&study::swap_system(c), std::path::Path::new("/"), step)
    });
    println!(
        "{:<20} {:<22} {:<7} {:<9} {HEADER}",
        "controller", "plant", "cycle", "strategy"
    );
    let mut failed = false;
    for (c, o) in cases.iter().zip(&out) {
        failed |= o.error.is_some();
        println!(
            "{:<20} {:<22} {:<7} {:<9} {}",
            stem(&c.controller),
            stem(&c.plant),
            c.cycle.0,
            c.strategy.0,
            row(o)
        );
    }
    if failed {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}

fn parse_value(s: &str) -> Value {
    if let Ok(i) = s.parse::<i32>() {
        if !s.contains(['.', 'e', 'E']) {
            return Value::Integer(i);
        }
    }
    match s {
        "true" => Value::Boolean(true),
        "false" => Value::Boolean(false),
        _ => s
            .parse::<f64>()
            .map_or_else(|_| Value::String(s.to_owned()), Value::Real),
    }
}

fn sweep(args: &[String]) -> ExitCode {
    let Some(ssp_path) = args.first().map(PathBuf::from) else {
        return usage();
    };
    let mut params: Vec<(String, Vec<Value>)> = Vec::new();
    let (mut step, mut n_threads, mut out) = (1.0, threads(), None);
    let mut it = args[1..].iter();
    while let Some(a) = it.next() {
        match (a.as_str(), it.next()) {
            ("--param", Some(x)) => match x.split_once('=') {
                Some((n, vs)) => {
                    params.push((n.to_owned(), vs.split(',').map(parse_value).collect()))
                }
                None => return usage(),
            },
            (k @ ("--step" | "--threads"), Some(x)) => {
                if !step_or_threads(k, x, &mut step, &mut n_threads) {
                    return usage();
                }
            }
            ("--out", Some(x)) => out = Some(PathBuf::from(x)),
            _ => return usage(),
        }
    }
    let dir = fmu_master::scratch_dir("sweep");
    let ssp = match Ssp::open(&ssp_path, &dir) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("fmu-master: {e}");
            return ExitCode::FAILURE;
        }
    };
    let points = study::combinations(&params);
    let systems: Vec<_> = match points
        .iter()
        .map(|p| study::with_parameters(&ssp.system, p))
        .collect()
    {
        Ok(s) => s,
        Err(e) => {
            eprintln!("fmu-master: {e}");
            return ExitCode::from(2);
        }
    };
    let res = study::parallel(&systems, n_threads, "sweep", &|s| {
        study::outcome(s, &ssp.root, step)
    });
    let _ = std::fs::remove_dir_all(&dir);
    let names: Vec<&str> = params.iter().map(|p| p.0.as_str()).collect();
    let widths: Vec<usize> = names.iter().map(|n| n.len().max(10) + 1).collect();
    println!(
        "{} {HEADER}",
        names
            .iter()
            .zip(&widths)
            .map(|(n, w)| format!("{n:>w$}"))
            .collect::<String>()
    );
    let mut csv = format!(
        "{},fuel_g,fuel_corrected_g,soe_end,clamps,e_unmet_j,wall_s,error\n",
        names.join(",")
    );
    for (p, o) in points.iter().zip(&res) {
        let vals: Vec<String> = p.iter().map(|(_, v)| format!("{}", v.as_f64())).collect();
        println!(
            "{} {}",
            vals.iter()
                .zip(&widths)
                .map(|(v, w)| format!("{v:>w$}"))
                .collect::<String>(),
            row(o)
        );
        csv += &format!(
            "{},{},{},{},{},{},{},{}\n",
            vals.join(","),
            o.m_fuel,
            o.m_fuel_corrected.map_or(String::new(), |x| x.to_string()),
            o.soe_end,
            o.clamps.map_or(String::new(), |x| x.to_string()),
            o.e_unmet.map_or(String::new(), |x| x.to_string()),
            o.wall,
            o.error.clone().unwrap_or_default().replace(',', ";")
        );
    }
    if let Some(p) = out {
        if let Err(e) = std::fs::write(&p, csv) {
            eprintln!("fmu-master: {}: {e}", p.display());
            return ExitCode::FAILURE;
        }
    }
    if res.iter().any(|o| o.error.is_some()) {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}
