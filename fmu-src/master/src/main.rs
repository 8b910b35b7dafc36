//! `fmu-master run SYSTEM.ssp [--step H] [--stop T] [--record c.v,…] [--out FILE.csv]`:
//! runs a system of FMI 2.0 co-simulation FMUs described by an SSP and
//! writes the recorded variables as CSV (to stdout without `--out`); the
//! last values and the wall time go to stderr.
//!
//! `fmu-master swap --controllers A.fmu,… --plants X.fmu,… [--cycles NEDC,WLTC,…]
//! [--strategies baseline,ecms,ecms_pi,schedule] [--schedule FILE.csv]
//! [--set plant.v=x|controller.v=x …] [--step H]
//! [--threads N] [--timeout S]`: every controller on every plant (wired by
//! the signal contract, docs/master.md) on every cycle and strategy; prints
//! the comparison table.
//!
//! `fmu-master sweep SYSTEM.ssp --param c.v=x,y,… [--param …] [--step H]
//! [--threads N] [--timeout S] [--out FILE.csv]`: the system for every
//! combination of the parameter values; prints (and writes) the table.
//!
//! `swap` and `sweep` run each system in a worker process of its own
//! (`fmu_master::isolate`), `--threads` of them at a time: an FMU that
//! crashes or hangs fails its own row. `fmu-master --help` and
//! `fmu-master SUBCOMMAND --help` give the options; a usage error exits
//! with status 2.

use clap::{Parser, Subcommand};
use fmu_master::fmu::Value;
use fmu_master::isolate::{self, Job, Pool};
use fmu_master::ssd::Ssp;
use fmu_master::study::{self, Outcome, SwapCase};
use fmu_master::system::RunOptions;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// An FMI 2.0 co-simulation master: runs SSP systems, swap matrices and
/// parameter sweeps.
#[derive(Parser)]
#[command(name = "fmu-master", version)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Runs the system of an SSP and writes the recorded variables as CSV.
    Run {
        /// The system (an SSP 1.0 package).
        ssp: PathBuf,
        /// Communication step [s].
        #[arg(long, default_value_t = 1.0)]
        step: f64,
        /// Stop time [s] (default: the SSP's, else the FMUs').
        #[arg(long)]
        stop: Option<f64>,
        /// Variables to record, `component.variable`, comma-separated.
        #[arg(long, value_delimiter = ',')]
        record: Vec<String>,
        /// The CSV file (default: standard output).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Every controller on every plant, cycle and strategy (wired by the
    /// signal contract); prints the comparison table.
    Swap {
        /// Controller FMUs, comma-separated.
        #[arg(long, value_delimiter = ',', required = true)]
        controllers: Vec<PathBuf>,
        /// Plant FMUs, comma-separated.
        #[arg(long, value_delimiter = ',', required = true)]
        plants: Vec<PathBuf>,
        /// Cycles: NEDC, WLTC, FTP-75, UDDS, HWFET, mountain.
        #[arg(long, value_delimiter = ',', default_value = "NEDC")]
        cycles: Vec<String>,
        /// Strategies: baseline, ecms, ecms_pi, schedule.
        #[arg(long, value_delimiter = ',', default_value = "baseline,ecms,ecms_pi")]
        strategies: Vec<String>,
        /// The setpoint CSV of the strategy `schedule`.
        #[arg(long)]
        schedule: Option<PathBuf>,
        /// A parameter `plant.variable=value` or `controller.variable=value`
        /// set in every cell (e.g. `controller.start_penalty=0.3`); repeat
        /// for more.
        #[arg(long = "set")]
        parameters: Vec<String>,
        #[command(flatten)]
        many: Many,
    },
    /// The system of an SSP for every combination of parameter values;
    /// prints (and writes) the table.
    Sweep {
        /// The system (an SSP 1.0 package).
        ssp: PathBuf,
        /// `component.variable=v1,v2,…`; repeat for more parameters.
        #[arg(long = "param", required = true)]
        params: Vec<String>,
        /// The CSV file of the table.
        #[arg(long)]
        out: Option<PathBuf>,
        #[command(flatten)]
        many: Many,
    },
    /// A worker of `swap` and `sweep`: runs the job on standard input and
    /// writes its outcome to OUT.
    #[command(hide = true)]
    Cell { out: PathBuf },
}

/// The options of the runs of `swap` and `sweep`.
#[derive(clap::Args)]
struct Many {
    /// Communication step [s].
    #[arg(long, default_value_t = 1.0)]
    step: f64,
    /// Worker processes at once (default: the machine's cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Wall time one run may take before its worker is killed [s].
    #[arg(long, default_value_t = isolate::DEFAULT_TIMEOUT)]
    timeout: f64,
}

impl Many {
    fn pool(&self, label: &str) -> Result<Pool, String> {
        let exe = std::env::current_exe().map_err(|e| format!("the worker executable: {e}"))?;
        if !(self.step.is_finite() && self.step > 0.0) {
            return Err(format!("--step {}: must be positive", self.step));
        }
        if !(self.timeout.is_finite() && self.timeout > 0.0) {
            return Err(format!("--timeout {}: must be positive", self.timeout));
        }
        Ok(Pool {
            exe,
            workers: self
                .threads
                .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
                .max(1),
            timeout: self.timeout,
            step: self.step,
            label: label.to_owned(),
        })
    }
}

fn opt(x: &Option<f64>, prec: usize) -> String {
    x.map_or("–".to_owned(), |v| format!("{v:.prec$}"))
}

fn row(o: &Outcome) -> String {
    format!(
        "{:>9.2} {:>10} {:>10} {:>7.2}% {:>+8.2}% {:>7} {:>10} {:>9} {:>7.2}{}",
        o.m_fuel,
        opt(&o.m_fuel_corrected, 2),
        opt(&o.m_fuel_expected, 2),
        o.soe_end * 100.0,
        (o.soe_end - o.soe_0) * 100.0,
        opt(&o.clamps, 0),
        opt(&o.e_unmet.map(|e| e / 1000.0), 1),
        opt(&o.v_error_max.map(|e| e * 3.6), 2),
        o.wall,
        o.error
            .as_ref()
            .map_or(String::new(), |e| format!("  error: {e}"))
    )
}

const HEADER: &str =
    "fuel [g] corr. [g]  exp. [g]  SOE end    ΔSOE  clamps unmet [kJ] |e| [km/h] wall [s]";

/// A usage error: the message and exit status 2.
fn usage_error(msg: &str) -> ExitCode {
    eprintln!("fmu-master: {msg}");
    ExitCode::from(2)
}

fn main() -> ExitCode {
    match Cli::parse().command {
        Command::Run {
            ssp,
            step,
            stop,
            record,
            out,
        } => run(&ssp, RunOptions { step, stop, record }, out),
        Command::Swap {
            controllers,
            plants,
            cycles,
            strategies,
            schedule,
            parameters,
            many,
        } => swap(
            &controllers,
            &plants,
            &cycles,
            &strategies,
            schedule,
            &parameters,
            &many,
        ),
        Command::Sweep {
            ssp,
            params,
            out,
            many,
        } => sweep(&ssp, &params, out, &many),
        Command::Cell { out } => match isolate::cell(&out) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("fmu-master: {e}");
                ExitCode::FAILURE
            }
        },
    }
}

fn run(ssp: &Path, opts: RunOptions, out: Option<PathBuf>) -> ExitCode {
    let res = match fmu_master::run_ssp(ssp, &opts) {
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

fn swap(
    controllers: &[PathBuf],
    plants: &[PathBuf],
    cycles: &[String],
    strategies: &[String],
    schedule: Option<PathBuf>,
    parameters: &[String],
    many: &Many,
) -> ExitCode {
    let pool = match many.pool("swap") {
        Ok(p) => p,
        Err(e) => return usage_error(&e),
    };
    let mut extra = Vec::new();
    for x in parameters {
        match x.split_once('=') {
            Some((n, v)) if n.starts_with("plant.") || n.starts_with("controller.") => {
                extra.push((n.to_owned(), parse_value(v)))
            }
            _ => {
                return usage_error(&format!(
                    "--set `{x}`: expected plant.variable=value or controller.variable=value"
                ))
            }
        }
    }
    for (n, _) in &extra {
        let (component, variable) = n.split_once('.').unwrap_or_default();
        let group = if component == "plant" {
            plants
        } else {
            controllers
        };
        let mut lacking = Vec::new();
        for f in group {
            match fmu_master::fmu::Fmu::open(f) {
                Ok(fmu) if fmu.variable(variable).is_none() => {
                    lacking.push(f.display().to_string())
                }
                Ok(_) => {}
                Err(e) => return usage_error(&format!("{}: {e}", f.display())),
            }
        }
        if lacking.len() == group.len() {
            return usage_error(&format!(
                "--set `{n}`: no {component} has the variable `{variable}`"
            ));
        }
        for f in lacking {
            eprintln!("swap: {f} has no variable `{variable}`: --set `{n}` is not set there");
        }
    }
    let mut cases = Vec::new();
    for cy in cycles {
        let Some(&(name, kind, t)) = study::CYCLES.iter().find(|c| c.0.eq_ignore_ascii_case(cy))
        else {
            return usage_error(&format!(
                "--cycles: unknown cycle `{cy}` (one of NEDC, WLTC, FTP-75, UDDS, HWFET, mountain)"
            ));
        };
        for st in strategies {
            let Some(&(sname, sval)) = study::STRATEGIES.iter().find(|s| s.0 == st) else {
                return usage_error(&format!(
                    "--strategies: unknown strategy `{st}` (one of baseline, ecms, ecms_pi, schedule)"
                ));
            };
            if sname == "schedule" && schedule.is_none() {
                return usage_error("--strategies schedule needs --schedule FILE.csv");
            }
            for p in plants {
                for c in controllers {
                    cases.push(SwapCase {
                        controller: c.clone(),
                        plant: p.clone(),
                        cycle: (name.to_owned(), kind, t),
                        strategy: (sname.to_owned(), sval),
                        schedule_file: (sname == "schedule").then(|| schedule.clone()).flatten(),
                        parameters: extra.clone(),
                    });
                }
            }
        }
    }
    let jobs: Vec<Job> = cases
        .iter()
        .map(|c| Job {
            system: study::swap_system(c),
            root: PathBuf::from("/"),
        })
        .collect();
    let out = pool.run(&jobs);
    println!(
        "{:<20} {:<24} {:<7} {:<9} {HEADER}",
        "controller", "plant", "cycle", "strategy"
    );
    let mut failed = false;
    for (c, o) in cases.iter().zip(&out) {
        failed |= o.error.is_some();
        println!(
            "{:<20} {:<24} {:<7} {:<9} {}",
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

fn sweep(ssp_path: &Path, specs: &[String], out: Option<PathBuf>, many: &Many) -> ExitCode {
    let pool = match many.pool("sweep") {
        Ok(p) => p,
        Err(e) => return usage_error(&e),
    };
    let mut params: Vec<(String, Vec<Value>)> = Vec::new();
    for x in specs {
        match x.split_once('=') {
            Some((n, vs)) => params.push((n.to_owned(), vs.split(',').map(parse_value).collect())),
            None => {
                return usage_error(&format!(
                    "--param `{x}`: expected component.variable=v1,v2,…"
                ))
            }
        }
    }
    let dir = fmu_master::scratch_dir("sweep");
    let ssp = match Ssp::open(ssp_path, &dir) {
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
        Err(e) => return usage_error(&e.to_string()),
    };
    let jobs: Vec<Job> = systems
        .into_iter()
        .map(|system| Job {
            system,
            root: ssp.root.clone(),
        })
        .collect();
    let res = pool.run(&jobs);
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
        "{},fuel_g,fuel_corrected_g,fuel_expected_g,soe_end,clamps,e_unmet_j,v_error_max_m_s,wall_s,error\n",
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
            "{},{},{},{},{},{},{},{},{},{}\n",
            vals.join(","),
            o.m_fuel,
            o.m_fuel_corrected.map_or(String::new(), |x| x.to_string()),
            o.m_fuel_expected.map_or(String::new(), |x| x.to_string()),
            o.soe_end,
            o.clamps.map_or(String::new(), |x| x.to_string()),
            o.e_unmet.map_or(String::new(), |x| x.to_string()),
            o.v_error_max.map_or(String::new(), |x| x.to_string()),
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
