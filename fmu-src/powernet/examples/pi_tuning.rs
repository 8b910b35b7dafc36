//! Tuning study of the PI estimate of λ (thesis 3.1.6, (3.55), App. A) for
//! every vehicle class on the NEDC, WLTC class 3b and FTP-75 (h = 1 s,
//! SOE_ref = SOE(0) = 0.75), against the constant-λ* runs (thesis 4.2.1).
//!
//! ```text
//! cargo run --release -q -p powernet --example pi_tuning            # the study
//! cargo run --release -q -p powernet --example pi_tuning rule SPEC… # ad-hoc laws
//! cargo run --release -q -p powernet --example pi_tuning frontier   # S/P-HEV trade-off
//! PI_TUNING_BATTERY=nimh cargo run … pi_tuning frontier              # with the NiMH packs
//! cargo run --release -q -p powernet --example pi_tuning check      # this loop = sim::run
//! ```
//!
//! The study runs the controller's default (`PiTuning::critical`) and the
//! thesis' tuning (`PiTuning::thesis`) through `sim::run`. For other laws
//! the PI loop is re-implemented here around a `Controller` of kind
//! `StrategyKind::Ecms` (λ set every step), so that laws the controller does
//! not have (leaks, back-calculation, gain schedules, λ caps, other kinetic
//! corrections) can be evaluated; `check` shows that this loop reproduces
//! `sim::run` with the default `StrategyKind::EcmsPi` to the last digit.
//!
//! A SPEC is `key=value,…` with keys: `c` (A.10 curvature \[g·s/J²\]: k = 8·c·E_cap/τ),
//! `kf` (k = kf × the thesis k), `tau` \[s\], `l0` (λ₀ \[g/J\]), `l0f` (λ₀ factor),
//! `kin` (weight of the kinetic correction), `kinr=v` (the formula weighted by
//! ΔSOE_rec/ΔSOE_formula at v \[km/h\]), `kr=1` (the recoverable share of the
//! controller instead of
//! the plain formula), `band` (integral term clamped to ±band·λ₀),
//! `leak` (leaky integrator time \[s\]), `bc` (back-calculation T_t \[s\]),
//! `eoo=1` (integrate only with the engine on), `sched=ε:v_ref[km/h]` (P gain
//! scaled by ε + (1 − ε)·min(1, (v/v_ref)²)), `lmin`/`lmax` (λ bounds as
//! factors of λ₀), `lmaxs` (λ_max of the series HEV as a factor of
//! bsfc_min/(η_g·η⁺)), `v=1` (full table).
//!
//! λ* searches are cached in /tmp/pi_tuning_lambda_star.txt when
//! `PI_TUNING_CACHE` is set.

use powernet::cycle::{BuiltinCycle, Cycle};
use powernet::plant::Plant;
use powernet::sim::{self, RunResult};
use powernet::strategy::{
    recoverable_soe, Controller, Measurement, Mode, PiTuning, SpeedTable, StrategyKind,
};
use powernet::vehicle::{Vehicle, VehicleClass};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

const SOE_REF: f64 = 0.75;
const H: f64 = 1.0;
/// Thesis λ₀ \[g/J\].
const LAMBDA_0: f64 = 7.0e-5;

/// Anti-windup law of the integrator (integral term `I` in g/J).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Aw {
    /// The controller's: stop integrating while λ̂ is saturated in the error's direction.
    Conditional,
    /// Back-calculation: `dI/dt = K_I·e + (λ_sat − λ_raw)/T_t`.
    BackCalc { t_t: f64 },
    /// `I` clamped to `±band·λ₀` after each update.
    Band { band: f64 },
    /// Leaky integrator `dI/dt = K_I·e − I/T_leak`.
    Leak { t_leak: f64 },
}

/// A λ law for one vehicle: `λ̂ = clamp(λ₀ + k·s(v)·e + I, λ_min, λ_max)`,
/// `e = SOE_ref − kin·ΔSOE_kin(v) − SOE`, `dI/dt = (k/τ)·e` with `aw`.
#[derive(Clone, Copy, Debug)]
struct Law {
    lambda_0: f64,
    k: f64,
    tau: f64,
    lambda_min: f64,
    lambda_max: f64,
    kin: f64,
    /// ΔSOE_kin: the recoverable energy of a stop instead of the controller's formula.
    kin_recoverable: bool,
    aw: Aw,
    /// Integrate only in steps the engine runs (App. A: the loop is closed only for S = 1).
    integrate_engine_on_only: bool,
    /// Speed schedule of the P gain (ε, v_ref \[m/s\]).
    k_sched: Option<(f64, f64)>,
}

impl Law {
    /// The law of a [`PiTuning`] (what `Controller` runs).
    fn of(p: &PiTuning) -> Law {
        Law {
            lambda_0: p.lambda_0,
            k: p.k,
            tau: p.tau,
            lambda_min: p.lambda_min,
            lambda_max: p.lambda_max,
            kin: p.kinetic,
            kin_recoverable: true,
            aw: if p.integral_max.is_finite() {
                Aw::Band {
                    band: p.integral_max / p.lambda_0,
                }
            } else {
                Aw::Conditional
            },
            integrate_engine_on_only: false,
            k_sched: None,
        }
    }

    /// The thesis' tuning ([`PiTuning::thesis`]).
    fn thesis(e_cap: f64) -> Law {
        Law::of(&PiTuning::thesis(e_cap))
    }
}

/// The A.10 gain `k = 8·c·E_cap/τ` \[g/J\].
fn k_a10(c: f64, e_cap: f64, tau: f64) -> f64 {
    8.0 * c * e_cap / tau
}

fn eta_regen(v: &Vehicle) -> f64 {
    let eta_gm = v
        .machine2
        .as_ref()
        .or(v.machine1.as_ref())
        .map_or(0.0, |m| m.eta_gm);
    v.regen_fraction * eta_gm * v.battery.eta_plus
}

/// Kinetic SOE share at speed `v` \[m/s\]: `regen_fraction·η_gm·η⁺·½mv²/E_cap`,
/// or (`recoverable`) [`recoverable_soe`].
fn kinetic_share(veh: &Vehicle, v: f64, recoverable: bool) -> f64 {
    if !recoverable {
        let e_kin = 0.5 * veh.drivetrain.m * v * v;
        return eta_regen(veh) * e_kin / veh.battery.e_cap;
    }
    recoverable_soe(veh, v)
}

/// Best BSFC of the vehicle's (scaled) engine map \[g/J\].
fn bsfc_min(veh: &Vehicle, data: &Path) -> f64 {
    let plant = Plant::new(veh.clone(), data).unwrap();
    let map = plant.engine();
    let mut best = f64::INFINITY;
    for (i, &w) in map.speeds().iter().enumerate() {
        for (j, &t) in map.torques().iter().enumerate() {
            if let Some(f) = map.grid_fuel_rate(i, j) {
                let p = w * t;
                if p > 1000.0 && t <= map.tau_max(w) + 1e-9 {
                    best = best.min(f / p);
                }
            }
        }
    }
    best
}

/// A closed loop with λ from `law`, in the order of `sim::run`.
fn run_law(veh: &Vehicle, data: &Path, cycle: &Cycle, law: &Law) -> RunResult {
    let mut plant = Plant::new(veh.clone(), data).unwrap();
    let mut c = Controller::new(veh.clone(), data, StrategyKind::Ecms).unwrap();
    plant.auto_gear = !cycle.has_gear_schedule();
    let mut segments = Vec::new();
    let n = ((cycle.t_end() - cycle.t_start()) / H).round().max(1.0) as usize;
    let mut r = RunResult {
        soe_0: plant.soe(),
        ..RunResult::default()
    };
    let (mut lambda_sum, mut t_sum) = (0.0, 0.0);
    let mut integ = 0.0;
    let kin_table = SpeedTable::new(|v| kinetic_share(veh, v, law.kin_recoverable));
    for step in 0..n {
        let t0 = cycle.t_start() + step as f64 * H;
        let t1 = if step + 1 == n { cycle.t_end() } else { t0 + H };
        let dt = t1 - t0;
        cycle.segments_into(t0, t1, &mut segments);
        let preview = plant.preview(&segments);
        let m = Measurement::of(&plant, cycle, t0, &preview);
        let v = m.v;
        let kin = if law.kin == 0.0 {
            0.0
        } else {
            law.kin * kin_table.at(v)
        };
        let e = SOE_REF - kin - m.soe;
        let sched = match law.k_sched {
            Some((eps, v_ref)) => eps + (1.0 - eps) * (v / v_ref).powi(2).min(1.0),
            None => 1.0,
        };
        let raw = law.lambda_0 + law.k * sched * e + integ;
        let lambda = raw.clamp(law.lambda_min, law.lambda_max);
        c.lambda = lambda;
        let d = c.decide(&m, SOE_REF, dt);
        plant.step(&segments, &d.setpoints);
        c.advance(&m, SOE_REF, dt);
        let ki = law.k / law.tau;
        let engine_on = !matches!(d.mode, Mode::MO | Mode::R);
        if !law.integrate_engine_on_only || engine_on {
            match law.aw {
                Aw::Conditional => {
                    let sat =
                        (raw >= law.lambda_max && e > 0.0) || (raw <= law.lambda_min && e < 0.0);
                    if !sat {
                        integ += ki * e * dt;
                    }
                }
                Aw::BackCalc { t_t } => integ += (ki * e + (lambda - raw) / t_t) * dt,
                Aw::Band { band } => {
                    let sat =
                        (raw >= law.lambda_max && e > 0.0) || (raw <= law.lambda_min && e < 0.0);
                    if !sat {
                        integ += ki * e * dt;
                    }
                    integ = integ.clamp(-band * law.lambda_0, band * law.lambda_0)
                }
                Aw::Leak { t_leak } => integ += (ki * e - integ / t_leak) * dt,
            }
        }
        lambda_sum += lambda * dt;
        t_sum += dt;
        r.modes[d.mode as usize - 1] += 1;
    }
    r.close(&plant, lambda_sum, t_sum);
    r
}

struct Case {
    class: VehicleClass,
    cycle: BuiltinCycle,
    veh: Vehicle,
    cyc: Cycle,
    lambda_star: f64,
    fuel_star: f64,
    bsfc_min: f64,
}

fn short(c: BuiltinCycle) -> &'static str {
    match c {
        BuiltinCycle::Nedc => "NEDC",
        BuiltinCycle::Wltc3b => "WLTC",
        BuiltinCycle::Ftp75 => "FTP75",
        BuiltinCycle::Udds => "UDDS",
        BuiltinCycle::Hwfet => "HWFET",
        BuiltinCycle::MountainTrip => "MOUNT",
    }
}

fn cls(c: VehicleClass) -> &'static str {
    match c {
        VehicleClass::Conventional => "Conv",
        VehicleClass::SeriesHev => "SHEV",
        VehicleClass::ParallelHev => "PHEV",
        VehicleClass::PowerSplitHev => "SPHEV",
    }
}

/// Every class on every cycle with its λ* (the fuel interpolated to
/// ΔE_s = 0 where SOE(T) jumps with λ).
fn cases(data: &Path, cycles: &[BuiltinCycle]) -> Vec<Case> {
    let cache_path = PathBuf::from("/tmp/pi_tuning_lambda_star.txt");
    let use_cache = std::env::var("PI_TUNING_CACHE").is_ok();
    let mut cache: HashMap<String, (f64, f64)> = HashMap::new();
    if use_cache {
        if let Ok(s) = std::fs::read_to_string(&cache_path) {
            for line in s.lines() {
                let f: Vec<&str> = line.split_whitespace().collect();
                if f.len() == 3 {
                    cache.insert(f[0].into(), (f[1].parse().unwrap(), f[2].parse().unwrap()));
                }
            }
        }
    }
    let mut out = Vec::new();
    for &cycle in cycles {
        let cyc = Cycle::builtin(cycle, &data.join("cycles")).unwrap();
        for class in VehicleClass::ALL {
            let veh = Vehicle::builtin(class, data).unwrap();
            // PI_TUNING_BATTERY=nimh: the HEVs with their NiMH packs.
            let battery = std::env::var("PI_TUNING_BATTERY").unwrap_or_else(|_| "linear".into());
            let veh = match class {
                VehicleClass::Conventional => veh,
                _ => veh.with_battery(&battery).unwrap(),
            };
            let key = format!("{battery}-{}-{}", cls(class), short(cycle));
            let (ls, fs) = match cache.get(&key) {
                Some(&x) => x,
                None => {
                    let s = sim::lambda_star(
                        || Plant::new(veh.clone(), data).unwrap(),
                        |l| {
                            let mut k =
                                Controller::new(veh.clone(), data, StrategyKind::Ecms).unwrap();
                            k.lambda = l;
                            k
                        },
                        &cyc,
                        H,
                        0.001,
                    );
                    let fs = s.bracket.as_ref().map_or(s.run.m_fuel, |b| b.4);
                    cache.insert(key, (s.lambda, fs));
                    (s.lambda, fs)
                }
            };
            let bsfc = bsfc_min(&veh, data);
            out.push(Case {
                class,
                cycle,
                veh,
                cyc: cyc.clone(),
                lambda_star: ls,
                fuel_star: fs,
                bsfc_min: bsfc,
            });
        }
    }
    if use_cache {
        let text: String = cache
            .iter()
            .map(|(k, (a, b))| format!("{k} {a:e} {b:e}\n"))
            .collect();
        let _ = std::fs::write(&cache_path, text);
    }
    out
}

/// Scores of a rule over all cases.
struct Score {
    pass: usize,
    worst_soe: f64,
    worst_fuel: f64,
    worst_other: f64,
}

/// Runs `run(case)` on every case and prints the full table (`verbose`) or a
/// one-line summary with `ΔSOE/Δfuel` per case \[%\].
fn evaluate(name: &str, cs: &[Case], run: &dyn Fn(&Case) -> RunResult, verbose: bool) -> Score {
    let t0 = Instant::now();
    let mut s = Score {
        pass: 0,
        worst_soe: 0.0,
        worst_fuel: 0.0,
        worst_other: 0.0,
    };
    let mut line = String::new();
    if verbose {
        println!("\n== {name}");
        println!(
            "{:<6} {:<6} {:>8} {:>9} {:>9} {:>9} {:>7} {:>10} {:>10}",
            "class",
            "cycle",
            "SOE(T)",
            "fuel [g]",
            "corr [g]",
            "λ* [g]",
            "Δcorr",
            "λ̄ [g/J]",
            "λ* [g/J]"
        );
    }
    for c in cs {
        let r = run(c);
        let dsoe = r.soe_end - SOE_REF;
        let dfuel = (r.m_fuel_corrected - c.fuel_star) / c.fuel_star;
        if c.cycle == BuiltinCycle::Nedc {
            if dsoe.abs() <= 0.015 && dfuel.abs() <= 0.015 {
                s.pass += 1;
            }
            s.worst_soe = s.worst_soe.max(dsoe.abs());
            s.worst_fuel = s.worst_fuel.max(dfuel.abs());
        } else {
            s.worst_other = s.worst_other.max(dsoe.abs());
        }
        if verbose {
            println!(
                "{:<6} {:<6} {:>7.2}% {:>9.1} {:>9.1} {:>9.1} {:>+6.2}% {:>10.3e} {:>10.3e}",
                cls(c.class),
                short(c.cycle),
                r.soe_end * 100.0,
                r.m_fuel,
                r.m_fuel_corrected,
                c.fuel_star,
                dfuel * 100.0,
                r.lambda_mean,
                c.lambda_star
            );
        } else {
            line += &format!(
                " {}/{}:{:+.1}/{:+.1}",
                cls(c.class),
                short(c.cycle),
                dsoe * 100.0,
                dfuel * 100.0
            );
        }
    }
    println!(
        "{name:<60} NEDC pass {}/4  max|ΔSOE| {:.2}%  max|Δfuel| {:.2}%  WLTC/FTP max|ΔSOE| {:.2}%  ({:.1} s){}",
        s.pass,
        s.worst_soe * 100.0,
        s.worst_fuel * 100.0,
        s.worst_other * 100.0,
        t0.elapsed().as_secs_f64(),
        if verbose {
            String::new()
        } else {
            format!("\n   {line}")
        }
    );
    s
}

/// A law from a spec "key=value,…" (see the module doc).
fn law_of(spec: &str, c: &Case) -> Law {
    let e_cap = c.veh.battery.e_cap;
    let mut l = Law::thesis(e_cap);
    let mut curv = None;
    let mut kf = 1.0;
    let mut bounds = (None, None);
    let mut lmaxs = None;
    for kv in spec.split(',') {
        let Some((key, val)) = kv.split_once('=') else {
            continue;
        };
        let num = || val.parse::<f64>().unwrap();
        match key {
            "c" => curv = Some(num()),
            "kf" => kf = num(),
            "tau" => l.tau = num(),
            "l0" => l.lambda_0 = num(),
            "l0f" => l.lambda_0 *= num(),
            "kin" => l.kin = num(),
            "kr" => l.kin_recoverable = num() != 0.0,
            // The controller's formula weighted by ΔSOE_rec/ΔSOE_formula at `val` km/h.
            "kinr" => {
                let v = num() / 3.6;
                let f = kinetic_share(&c.veh, v, false);
                l.kin = if f > 0.0 {
                    kinetic_share(&c.veh, v, true) / f
                } else {
                    0.0
                };
            }
            "band" => l.aw = Aw::Band { band: num() },
            "leak" => l.aw = Aw::Leak { t_leak: num() },
            "bc" => l.aw = Aw::BackCalc { t_t: num() },
            "eoo" => l.integrate_engine_on_only = num() != 0.0,
            "sched" => {
                let (e, vr) = val.split_once(':').unwrap();
                l.k_sched = Some((e.parse().unwrap(), vr.parse::<f64>().unwrap() / 3.6));
            }
            "lmin" => bounds.0 = Some(num()),
            "lmax" => bounds.1 = Some(num()),
            "lmaxs" => lmaxs = Some(num()),
            "v" => {}
            _ => panic!("unknown key {key}"),
        }
    }
    // Bounds relative to the thesis λ₀ (so that `l0f` probes λ₀ errors alone).
    if let Some(f) = bounds.0 {
        l.lambda_min = f * LAMBDA_0;
    }
    if let Some(f) = bounds.1 {
        l.lambda_max = f * LAMBDA_0;
    }
    if let (Some(f), VehicleClass::SeriesHev) = (lmaxs, c.class) {
        let eta_g = c.veh.generator.as_ref().map_or(1.0, |g| g.eta_g);
        l.lambda_max = f * c.bsfc_min / (eta_g * c.veh.battery.eta_plus);
    }
    l.k = match curv {
        Some(cv) => k_a10(cv, e_cap, l.tau),
        None => l.k * kf,
    };
    l
}

/// The controller's default ([`PiTuning::critical`]) as a spec: A.10 with
/// c = 1e-9 g·s/J², τ = 60 s, λ₀ = 7e-5, integral term held within ±10 % λ₀,
/// target lowered by the recoverable kinetic energy.
const R1: &str = "c=1e-9,tau=60,band=0.1,kin=1,kr=1";
/// R3: R1 with λ̂ ≤ 1.12·λ₀, for the series HEV λ̂ ≤ 1.02·bsfc_min/(η_g·η⁺)
/// (the cap window that passes the NEDC is narrow: 1.10…1.13).
const R3: &str = "c=1e-9,tau=60,band=0.1,kin=1,kr=1,lmax=1.12,lmaxs=1.02";

fn main() {
    let data = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/data"));
    let args: Vec<String> = std::env::args().collect();
    let exp = args.get(1).cloned().unwrap_or_else(|| "study".into());
    let cycles = [
        BuiltinCycle::Nedc,
        BuiltinCycle::Wltc3b,
        BuiltinCycle::Ftp75,
    ];
    if exp == "check" {
        // This loop against sim::run with the controller's own PI.
        for class in VehicleClass::ALL {
            let veh = Vehicle::builtin(class, &data).unwrap();
            for &cy in &cycles {
                let cyc = Cycle::builtin(cy, &data.join("cycles")).unwrap();
                let a = sim::run(
                    Plant::new(veh.clone(), &data).unwrap(),
                    Controller::new(veh.clone(), &data, StrategyKind::EcmsPi).unwrap(),
                    &cyc,
                    H,
                    SOE_REF,
                );
                let b = run_law(
                    &veh,
                    &data,
                    &cyc,
                    &Law::of(&PiTuning::critical(veh.battery.e_cap)),
                );
                println!(
                    "{:<6} {:<6} sim::run SOE {:.5} fuel {:.3}   here SOE {:.5} fuel {:.3}",
                    cls(class),
                    short(cy),
                    a.soe_end,
                    a.m_fuel,
                    b.soe_end,
                    b.m_fuel
                );
            }
        }
        return;
    }
    let t0 = Instant::now();
    let cs = cases(&data, &cycles);
    println!("λ* searches: {:.1} s", t0.elapsed().as_secs_f64());
    let spec_run = |spec: &str| {
        let spec = spec.to_string();
        let data = data.clone();
        move |c: &Case| run_law(&c.veh, &data, &c.cyc, &law_of(&spec, c))
    };
    if exp == "rule" {
        for spec in &args[2..] {
            evaluate(spec, &cs, &spec_run(spec), spec.contains("v=1"));
        }
        return;
    }

    if exp == "frontier" {
        frontier(&cs, &data);
        return;
    }

    // The tables.
    let pi_run = |thesis: bool| {
        let data = data.clone();
        move |c: &Case| {
            let mut k = Controller::new(c.veh.clone(), &data, StrategyKind::EcmsPi).unwrap();
            if thesis {
                k.pi = PiTuning::thesis(c.veh.battery.e_cap);
            }
            sim::run(
                Plant::new(c.veh.clone(), &data).unwrap(),
                k,
                &c.cyc,
                H,
                SOE_REF,
            )
        }
    };
    evaluate(
        "thesis tuning (sim::run, PiTuning::thesis)",
        &cs,
        &pi_run(true),
        true,
    );
    evaluate(
        "default (sim::run, PiTuning::critical)",
        &cs,
        &pi_run(false),
        true,
    );
    evaluate(&format!("R3 {R3}"), &cs, &spec_run(R3), true);

    println!("\n== Variants (ΔSOE/Δfuel per case [%])");
    for spec in [
        "kin=1",
        "tau=300",
        "tau=1e12",
        "kf=4,tau=300",
        "kf=16,tau=85",
        "kf=16,tau=85,kin=1",
        "c=1e-9,tau=60,kin=1",
        "c=1e-9,tau=60,kin=1,kr=1",
        "c=1e-9,tau=60,kin=1,kr=1,bc=20",
        "c=1e-9,tau=60,kin=1,kr=1,leak=1000",
        "c=1e-9,tau=60,kin=1,kr=1,eoo=1",
        "c=4e-9,tau=85,kin=1,kr=1,band=0.1",
        "c=1e-9,tau=60,kin=1,kr=1,band=0.1,sched=0.05:90",
        "c=1e-9,tau=60,kin=1,kr=1,bc=20,lmin=0.9,lmax=1.1",
    ] {
        evaluate(spec, &cs, &spec_run(spec), false);
    }

    println!("\n== Sensitivity of SOE(T) on the NEDC to λ₀ (×0.98, ×1.02) [%]");
    let nedc: Vec<&Case> = cs
        .iter()
        .filter(|c| c.cycle == BuiltinCycle::Nedc)
        .collect();
    for spec in ["tau=1e12", R1, R3] {
        let mut line = format!("{spec:<56}");
        for c in &nedc {
            line += &format!(" {}:", cls(c.class));
            for f in [0.98, 1.02] {
                let r = run_law(
                    &c.veh,
                    &data,
                    &c.cyc,
                    &law_of(&format!("{spec},l0f={f}"), c),
                );
                line += &format!("{:+.1}/", (r.soe_end - SOE_REF) * 100.0);
            }
            line.pop();
        }
        println!("{line}");
    }
    println!("total {:.1} s", t0.elapsed().as_secs_f64());
}

/// The S/P-HEV on the NEDC over a grid of laws (c, τ, integral band, kinetic
/// target): the trade-off between the end SOE and the fuel against λ*.
fn frontier(cs: &[Case], data: &Path) {
    let Some(c) = cs
        .iter()
        .find(|c| c.class == VehicleClass::PowerSplitHev && c.cycle == BuiltinCycle::Nedc)
    else {
        return;
    };
    println!("S/P-HEV, NEDC: λ* fuel {:.1} g", c.fuel_star);
    println!("{:<44} {:>8} {:>8}", "law", "ΔSOE", "Δcorr");
    let mut best_fuel_on_soe: Option<(f64, String)> = None;
    let mut best_soe_on_fuel: Option<(f64, String)> = None;
    for cv in [1e-10, 3e-10, 1e-9, 3e-9] {
        for tau in [30.0, 60.0, 85.0, 150.0] {
            for band in [0.05, 0.1, 0.2, f64::INFINITY] {
                for kin in [0.0, 1.0] {
                    let mut spec = format!("c={cv:e},tau={tau},kin={kin},kr=1");
                    if band.is_finite() {
                        spec += &format!(",band={band}");
                    }
                    let r = run_law(&c.veh, data, &c.cyc, &law_of(&spec, c));
                    let dsoe = (r.soe_end - SOE_REF) * 100.0;
                    let dfuel = (r.m_fuel_corrected - c.fuel_star) / c.fuel_star * 100.0;
                    println!("{spec:<44} {dsoe:>+7.2}% {dfuel:>+7.2}%");
                    if dsoe.abs() <= 2.0 && best_fuel_on_soe.as_ref().map_or(true, |b| dfuel < b.0)
                    {
                        best_fuel_on_soe = Some((dfuel, spec.clone()));
                    }
                    if dfuel <= 1.5 && best_soe_on_fuel.as_ref().map_or(true, |b| dsoe.abs() < b.0)
                    {
                        best_soe_on_fuel = Some((dsoe.abs(), spec.clone()));
                    }
                }
            }
        }
    }
    if let Some((f, s)) = best_fuel_on_soe {
        println!("least fuel with |ΔSOE| ≤ 2 %: {f:+.2} % ({s})");
    }
    if let Some((d, s)) = best_soe_on_fuel {
        println!("least |ΔSOE| with Δcorr ≤ 1.5 %: {d:.2} % ({s})");
    }
}
