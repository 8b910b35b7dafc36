//! `powernet lambda-star --class CLASS [--cycle CYCLE] [--step H] [--tol T]`:
//! the constant λ for which ECMS returns the battery to its initial SOE on a
//! cycle (thesis 4.2.1), with the vehicle definitions and data of the crate.
//!
//!
//! `powernet dp --class CLASS [--cycle CYCLE] [--step H] [--dp W[,W…]] [--de J]
//! [--start-penalty G] [--threads N] [--schedule-out FILE]`: the DP optimum
//! (thesis 3.1.4) on an input grid of `W` watts and a state grid of `J`
//! joules; a list of input grids prints the grid-convergence table (each
//! optimum also replayed through the plant); `--schedule-out` writes the
//! optimum of the last grid as a setpoint schedule for the controller FMUs'
//! `strategy = schedule`.
//!
//! `powernet qp [--cycle CYCLE] [--step H] [--horizon N[,N…]] [--pdm W]
//! [--schedule-out FILE]`: the QP of chapter 6 for the conventional vehicle
//! over the whole cycle, or MPC with each horizon `N` (periods), run through
//! the plant; `--pdm W` adds a flexible load of average `W` above `P_L,min`
//! (PDM), else PSM; `--schedule-out` writes the setpoints of the last run
//! as a schedule for the controller FMUs' `strategy = schedule`.
//!
//! `powernet ehorizon --class CLASS [--cycle CYCLE] [--step H] [--bounds
//! T0,T1,…|--split N] [--out FILE]`: the e-horizon of chapter 5: per road
//! segment the fuel curve (5.6) from a λ sweep, the energy schedule
//! (5.7)–(5.11) and the `SOE_ref` trajectory (5.13); `--out` writes its
//! knots as CSV (`time_s,SOE_ref`, linear in between) for a controller's
//! `SOE_ref` input. Default segments: the thesis' six for the mountain trip
//! (three of 195 s uphill, three of 171 s downhill), else `--split 6`.
//!
//! `powernet map --class CLASS --out DIR`: the class's engine map (scaled to
//! its power) as `DIR/engine_map.csv` (`omega_rad_s, tau_nm, tau_max_nm,
//! fuel_g_s, efficiency` on the map's grid) and its e-line as
//! `DIR/eline.csv` (`p_m_w, omega_rad_s, tau_nm, fuel_g_s`, every 500 W),
//! for plots of operating points (thesis Fig. 4.4).
//!
//! CLASS: conventional, series_hev, parallel_hev, power_split_hev;
//! CYCLE: NEDC, WLTC, FTP-75, UDDS, HWFET, or a CSV file. `--battery nimh`
//! (lambda-star, dp, ehorizon) puts the HEV's NiMH pack of
//! `powernet::nimh` in place of the thesis' linear battery. `--help` on
//! every subcommand; a usage error exits with status 2 (clap).

use clap::{Args, Parser, Subcommand};
use powernet::cycle::{BuiltinCycle, Cycle};
use powernet::dp::{self, DpOptions};
use powernet::ehorizon;
use powernet::plant::Plant;
use powernet::qp::{self, QpOptions};
use powernet::sim;
use powernet::strategy::{Controller, StrategyKind};
use powernet::vehicle::{Vehicle, VehicleClass};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// The offline tools of powernet: λ*, dynamic programming, the QP/MPC of
/// chapter 6, the e-horizon of chapter 5 and the engine map's export.
#[derive(Parser)]
#[command(name = "powernet", version)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// The vehicle and the cycle of a tool.
#[derive(Args)]
struct Setting {
    /// Vehicle class: conventional, series_hev, parallel_hev, power_split_hev.
    #[arg(long, value_parser = class_of)]
    class: VehicleClass,
    /// Battery: linear (the thesis') or nimh (the NiMH pack of docs/plant.md).
    #[arg(long, default_value = "linear")]
    battery: String,
    /// NEDC, WLTC, FTP-75, UDDS, HWFET, mountain, or a CSV file.
    #[arg(long, default_value = "NEDC")]
    cycle: String,
    /// Step [s].
    #[arg(long, default_value_t = 1.0)]
    step: f64,
}

#[derive(Subcommand)]
enum Command {
    /// The constant λ for which ECMS returns the battery to its initial SOE.
    LambdaStar {
        #[command(flatten)]
        setting: Setting,
        /// Tolerance on SOE(T) − SOE(0) (fraction of E_cap).
        #[arg(long, default_value_t = 0.001)]
        tol: f64,
    },
    /// The DP optimum on input grids of W watts (a list prints the
    /// grid-convergence table) and a state grid of J joules.
    Dp {
        #[command(flatten)]
        setting: Setting,
        /// Input grids [W], comma-separated.
        #[arg(long, value_delimiter = ',', default_value = "200")]
        dp: Vec<f64>,
        /// State grid [J].
        #[arg(long, default_value_t = 1.0e3)]
        de: f64,
        /// Fuel charged per engine start [g].
        #[arg(long, default_value_t = 0.0)]
        start_penalty: f64,
        /// Worker threads (default: the machine's cores).
        #[arg(long)]
        threads: Option<usize>,
        /// Writes the optimum of the last grid as a setpoint schedule (CSV).
        #[arg(long)]
        schedule_out: Option<PathBuf>,
    },
    /// The QP of chapter 6 for the conventional vehicle over the cycle, or
    /// MPC with each horizon.
    Qp {
        /// NEDC, WLTC, FTP-75, UDDS, HWFET, mountain, or a CSV file.
        #[arg(long, default_value = "NEDC")]
        cycle: String,
        /// Period [s].
        #[arg(long, default_value_t = 1.0)]
        step: f64,
        /// MPC horizons in periods, comma-separated (default: the QP over
        /// the whole cycle).
        #[arg(long, value_delimiter = ',')]
        horizon: Vec<usize>,
        /// PDM: a flexible load of this average power above P_L,min [W].
        #[arg(long, default_value_t = 0.0)]
        pdm: f64,
        /// Writes the setpoints of the last run as a setpoint schedule (CSV).
        #[arg(long)]
        schedule_out: Option<PathBuf>,
    },
    /// The e-horizon of chapter 5: fuel curves per road segment, the energy
    /// schedule and the SOE_ref trajectory.
    Ehorizon {
        #[command(flatten)]
        setting: Setting,
        /// Segment bounds [s], comma-separated (default: the thesis' six for
        /// the mountain trip, else --split).
        #[arg(long, value_delimiter = ',', conflicts_with = "split")]
        bounds: Option<Vec<f64>>,
        /// Equal segments of the cycle.
        #[arg(long, default_value_t = 6, value_parser = clap::value_parser!(u64).range(1..))]
        split: u64,
        /// Writes the SOE_ref knots as CSV (time_s,SOE_ref).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// The class's engine map and e-line as CSV files in a folder.
    Map {
        /// Vehicle class: conventional, series_hev, parallel_hev, power_split_hev.
        #[arg(long, value_parser = class_of)]
        class: VehicleClass,
        /// The folder.
        #[arg(long)]
        out: PathBuf,
    },
}

fn class_of(s: &str) -> Result<VehicleClass, String> {
    VehicleClass::ALL
        .into_iter()
        .find(|k| k.file_stem() == s)
        .ok_or_else(|| {
            format!("`{s}`: expected conventional, series_hev, parallel_hev or power_split_hev")
        })
}

/// What a long run is doing, on standard error: a spinner with the elapsed
/// time (indicatif) on a terminal, else a line per stage.
struct Activity(Option<indicatif::ProgressBar>);

impl Activity {
    fn new() -> Activity {
        use std::io::IsTerminal;
        Activity(std::io::stderr().is_terminal().then(|| {
            let b = indicatif::ProgressBar::new_spinner();
            if let Ok(style) =
                indicatif::ProgressStyle::with_template("{spinner} {msg} ({elapsed})")
            {
                b.set_style(style);
            }
            b.enable_steady_tick(std::time::Duration::from_millis(120));
            b
        }))
    }

    /// The stage now under way.
    fn stage(&self, msg: String) {
        match &self.0 {
            Some(b) => b.set_message(msg),
            None => eprintln!("powernet: {msg}"),
        }
    }

    /// A step within the stage (the terminal's spinner only).
    fn tick(&self, msg: String) {
        if let Some(b) = &self.0 {
            b.set_message(msg);
        }
    }

    fn done(&self) {
        if let Some(b) = &self.0 {
            b.finish_and_clear();
        }
    }
}

/// A usage error: the message and exit status 2.
fn usage_error(msg: &str) -> ExitCode {
    eprintln!("powernet: {msg}");
    ExitCode::from(2)
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let (class, battery, cycle, h) = match &cli.command {
        Command::LambdaStar { setting: s, .. }
        | Command::Dp { setting: s, .. }
        | Command::Ehorizon { setting: s, .. } => {
            (s.class, s.battery.clone(), s.cycle.clone(), s.step)
        }
        Command::Qp { cycle, step, .. } => (
            VehicleClass::Conventional,
            "linear".into(),
            cycle.clone(),
            *step,
        ),
        Command::Map { class, .. } => (*class, "linear".into(), "NEDC".into(), 1.0),
    };
    if !(h.is_finite() && h > 0.0) {
        return usage_error(&format!("--step {h}: must be positive"));
    }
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
    let vehicle = match Vehicle::builtin(class, &data).and_then(|v| v.with_battery(&battery)) {
        Ok(v) => v,
        Err(e) => {
            eprintln!("powernet: {e}");
            return ExitCode::FAILURE;
        }
    };
    let tol = match cli.command {
        Command::Map { out, .. } => return write_map(&vehicle, &data, &out),
        Command::Ehorizon {
            bounds, split, out, ..
        } => {
            let bounds = bounds.unwrap_or_else(|| {
                if BuiltinCycle::from_name(&cycle) == Some(BuiltinCycle::MountainTrip) {
                    vec![0.0, 195.0, 390.0, 585.0, 756.0, 927.0, 1098.0]
                } else {
                    let (a, b) = (cyc.t_start(), cyc.t_end());
                    (0..=split)
                        .map(|k| a + (b - a) * k as f64 / split as f64)
                        .collect()
                }
            });
            return ehorizon_table(&vehicle, &data, &cyc, h, &bounds, out.as_deref());
        }
        Command::Qp {
            horizon,
            pdm,
            schedule_out,
            ..
        } => {
            let horizons: Vec<Option<usize>> = if horizon.is_empty() {
                vec![None]
            } else {
                horizon.into_iter().map(Some).collect()
            };
            return qp_table(
                &vehicle,
                &data,
                &cyc,
                h,
                pdm,
                &horizons,
                schedule_out.as_deref(),
            );
        }
        Command::Dp {
            dp,
            de,
            start_penalty,
            threads,
            schedule_out,
            ..
        } => {
            let mut opts = DpOptions {
                de,
                start_penalty,
                ..DpOptions::default()
            };
            if let Some(n) = threads {
                opts.threads = n;
            }
            return dp_table(&vehicle, &data, &cyc, h, opts, &dp, schedule_out.as_deref());
        }
        Command::LambdaStar { tol, .. } => tol,
    };
    let activity = Activity::new();
    activity.stage(format!("λ* search on {}", cyc.name()));
    let runs = std::cell::Cell::new(0);
    let s = sim::lambda_star(
        || Plant::new(vehicle.clone(), &data).expect("validated vehicle"),
        |l| {
            runs.set(runs.get() + 1);
            activity.tick(format!(
                "λ* search on {}: run {} at λ = {l:.4e} g/J",
                cyc.name(),
                runs.get()
            ));
            let mut k = Controller::new(vehicle.clone(), &data, StrategyKind::Ecms)
                .expect("validated vehicle");
            k.lambda = l;
            k
        },
        &cyc,
        h,
        tol,
    );
    activity.done();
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

/// DP on each input grid of `dps`, printed as a table.
fn dp_table(
    vehicle: &Vehicle,
    data: &Path,
    cyc: &Cycle,
    h: f64,
    opts: DpOptions,
    dps: &[f64],
    schedule_out: Option<&Path>,
) -> ExitCode {
    let plant = Plant::new(vehicle.clone(), data).expect("validated vehicle");
    println!(
        "{} on {} (h = {h} s), state grid {} J, {} thread(s)",
        vehicle.name,
        cyc.name(),
        opts.de,
        opts.threads
    );
    println!(
        "{:>8} {:>10} {:>9} {:>10} {:>7} {:>8} {:>9} {:>9} {:>9}",
        "dp [W]",
        "fuel [g]",
        "Δ [%]",
        "replay [g]",
        "starts",
        "inputs",
        "t_in [s]",
        "t_dp [s]",
        "MiB"
    );
    let mut last: Option<f64> = None;
    for &dp_w in dps {
        let o = DpOptions { dp: dp_w, ..opts };
        let t = std::time::Instant::now();
        let activity = Activity::new();
        activity.stage(format!("dp {dp_w} W: the inputs of every step"));
        let solved = dp::problem(&plant, cyc, h, &o).and_then(|p| {
            let t_in = t.elapsed().as_secs_f64();
            activity.stage(format!("dp {dp_w} W: backward and forward passes"));
            dp::solve(&p, &o).map(|r| (r, t_in))
        });
        activity.done();
        let (r, t_in) = match solved {
            Ok(x) => x,
            Err(e) => {
                eprintln!("powernet: {e}");
                return ExitCode::FAILURE;
            }
        };
        let (replay, _) = dp::replay(plant.clone(), cyc, h, &r.schedule);
        let delta = last.map_or(String::new(), |l| {
            format!("{:+.3}", (r.m_fuel / l - 1.0) * 100.0)
        });
        println!(
            "{:>8} {:>10.2} {:>9} {:>10.2} {:>7} {:>8.0} {:>9.2} {:>9.2} {:>9.0}",
            dp_w,
            r.m_fuel,
            delta,
            replay,
            r.engine_starts,
            r.mean_inputs,
            t_in,
            r.t_dp,
            r.bytes as f64 / (1024.0 * 1024.0)
        );
        last = Some(r.m_fuel);
        if let Some(path) = schedule_out {
            let written = r
                .to_schedule(cyc.t_start(), h)
                .and_then(|s| std::fs::write(path, s.to_csv()).map_err(|e| e.to_string()));
            if let Err(e) = written {
                eprintln!("powernet: {}: {e}", path.display());
                return ExitCode::FAILURE;
            }
        }
    }
    ExitCode::SUCCESS
}

/// The QP (no horizon) or MPC for each horizon, printed as a table.
fn qp_table(
    vehicle: &Vehicle,
    data: &Path,
    cyc: &Cycle,
    h: f64,
    pdm: f64,
    horizons: &[Option<usize>],
    schedule_out: Option<&Path>,
) -> ExitCode {
    let plant = Plant::new(vehicle.clone(), data).expect("validated vehicle");
    println!(
        "{} on {} (h = {h} s), {}",
        vehicle.name,
        cyc.name(),
        if pdm > 0.0 {
            format!("PDM: flexible load of {pdm} W on average")
        } else {
            "PSM".to_owned()
        }
    );
    println!(
        "{:>8} {:>10} {:>11} {:>9} {:>9} {:>7} {:>9} {:>9}",
        "N_p", "fuel [g]", "QP [g]", "SOE end", "P_L [W]", "solves", "failed", "t [s]"
    );
    let mut last = None;
    for &hz in horizons {
        let o = QpOptions {
            horizon: hz,
            pdm_extra: pdm,
            ..QpOptions::default()
        };
        match qp::run(plant.clone(), cyc, h, &o) {
            Ok(r) => {
                println!(
                    "{:>8} {:>10.2} {:>11} {:>8.2}% {:>9.1} {:>7} {:>9} {:>9.2}",
                    hz.map_or("cycle".to_owned(), |n| n.to_string()),
                    r.m_fuel,
                    // The QP's own prediction, for the whole cycle only.
                    if hz.is_none() {
                        format!("{:.2}", r.m_fuel_predicted)
                    } else {
                        "–".to_owned()
                    },
                    r.soe_end * 100.0,
                    r.p_l_mean,
                    r.solves,
                    r.failures,
                    r.t_solve
                );
                last = Some(r);
            }
            Err(e) => {
                eprintln!("powernet: {e}");
                return ExitCode::FAILURE;
            }
        }
    }
    if let (Some(path), Some(r)) = (schedule_out, last) {
        let written = r
            .to_schedule(cyc.t_start(), h, pdm > 0.0)
            .and_then(|s| std::fs::write(path, s.to_csv()).map_err(|e| e.to_string()));
        if let Err(e) = written {
            eprintln!("powernet: cannot write {}: {e}", path.display());
            return ExitCode::FAILURE;
        }
        println!("schedule: {}", path.display());
    }
    ExitCode::SUCCESS
}

/// λ of the e-horizon's sweeps [g/J]: 0, and 4e-5 to 1.6e-4 in steps of
/// 2e-6 (the range where the S-HEV's engine switches between off and
/// charging).
fn sweep_lambdas() -> Vec<f64> {
    std::iter::once(0.0)
        .chain((0..=60).map(|k| 4.0e-5 + k as f64 * 2.0e-6))
        .collect()
}

/// The e-horizon's fits, schedule and reference, printed (and written).
fn ehorizon_table(
    vehicle: &Vehicle,
    data: &Path,
    cyc: &Cycle,
    h: f64,
    bounds: &[f64],
    out: Option<&Path>,
) -> ExitCode {
    let (fits, de, reference) =
        match ehorizon::plan_trip(vehicle, data, cyc, bounds, h, &sweep_lambdas()) {
            Ok(x) => x,
            Err(e) => {
                eprintln!("powernet: {e}");
                return ExitCode::FAILURE;
            }
        };
    println!(
        "{} on {} (h = {h} s), SOE(0) = {}",
        vehicle.name,
        cyc.name(),
        vehicle.soe_0
    );
    println!(
        "{:>3} {:>7} {:>7} {:>11} {:>10} {:>8} {:>18} {:>10} {:>8}",
        "r",
        "t0 [s]",
        "t1 [s]",
        "γ2 [g/MJ²]",
        "γ1 [g/MJ]",
        "γ0 [g]",
        "ΔE range [MJ]",
        "ΔE* [MJ]",
        "SOE_ref"
    );
    for (r, (f, d)) in fits.iter().zip(&de).enumerate() {
        println!(
            "{:>3} {:>7} {:>7} {:>11.3} {:>10.2} {:>8.1} {:>8.3} … {:>7.3} {:>10.3} {:>7.2}%",
            r + 1,
            f.t0,
            f.t1,
            f.gamma[0] * 1e12,
            f.gamma[1] * 1e6,
            f.gamma[2],
            f.de_min * 1e-6,
            f.de_max * 1e-6,
            d * 1e-6,
            reference.knots[r + 1].1 * 100.0
        );
    }
    let fuel: f64 = fits.iter().zip(&de).map(|(f, d)| f.fuel(*d)).sum();
    println!("expected fuel of the schedule: {fuel:.1} g");
    if let Some(path) = out {
        let mut s = String::from("time_s,SOE_ref\n");
        for (t, x) in &reference.knots {
            s += &format!("{t},{x:?}\n");
        }
        if let Err(e) = std::fs::write(path, s) {
            eprintln!("powernet: {}: {e}", path.display());
            return ExitCode::FAILURE;
        }
    }
    ExitCode::SUCCESS
}

/// The engine map and e-line of `vehicle` as CSV files in `dir`.
fn write_map(vehicle: &Vehicle, data: &Path, dir: &Path) -> ExitCode {
    use powernet::engine::{efficiency, ELine};
    let plant = Plant::new(vehicle.clone(), data).expect("validated vehicle");
    let map = plant.engine();
    let mut grid = String::from("omega_rad_s,tau_nm,tau_max_nm,fuel_g_s,efficiency\n");
    for (i, &w) in map.speeds().iter().enumerate() {
        for (j, &tau) in map.torques().iter().enumerate() {
            if let Some(f) = map.grid_fuel_rate(i, j) {
                let eta = efficiency(w * tau, f);
                grid += &format!("{w},{tau},{},{f},{eta}\n", map.tau_max(w));
            }
        }
    }
    let eline = ELine::new(map, 500.0);
    let mut e = String::from("p_m_w,omega_rad_s,tau_nm,fuel_g_s\n");
    for &p in eline.powers() {
        let (tau, w) = eline.operating_point(p);
        e += &format!("{p},{w},{tau},{}\n", eline.fuel_rate(p));
    }
    let write = |name: &str, text: &str| std::fs::write(dir.join(name), text);
    if let Err(err) = std::fs::create_dir_all(dir)
        .and_then(|_| write("engine_map.csv", &grid))
        .and_then(|_| write("eline.csv", &e))
    {
        eprintln!("powernet: {}: {err}", dir.display());
        return ExitCode::FAILURE;
    }
    println!("{}: engine_map.csv, eline.csv", dir.display());
    ExitCode::SUCCESS
}
