//! Tuning study of the PI estimate of λ (thesis 3.1.6, (3.55), App. A).
//!
//! ```text
//! cargo run --release -q -p powernet --example pi_tuning [experiment]
//! ```

use powernet::cycle::{BuiltinCycle, Cycle};
use powernet::plant::Plant;
use powernet::sim::{self, RunResult};
use powernet::strategy::{Controller, Measurement, Mode, StrategyKind};
use powernet::vehicle::{Vehicle, VehicleClass};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

const SOE_REF: f64 = 0.75;
const H: f64 = 1.0;

/// Anti-windup law of the integrator.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Aw {
    /// The controller's: stop integrating while λ̂ is saturated in the error's direction.
    Conditional,
    /// Back-calculation: `dI/dt = K_I·e + (λ_sat − λ_raw)/T_t` (I in g/J).
    BackCalc { t_t: f64 },
    /// Integral term clamped to `λ₀·[1 − band, 1 + band]` (I in g/J).
    Band { band: f64 },
    /// Leaky integrator `dI/dt = K_I·e − I/T_leak`.
    Leak { t_leak: f64 },
}

/// A tuning law for one vehicle.
#[derive(Clone, Copy, Debug)]
struct Law {
    lambda_0: f64,
    k: f64,
    tau: f64,
    lambda_min: f64,
    lambda_max: f64,
    /// Weight of the kinetic-energy correction of the SOE target.
    kin: f64,
    /// Whether the kinetic correction is capped by what the machine can regenerate.
    kin_power_capped: bool,
    aw: Aw,
    /// Integrate only in steps the engine runs (the loop of App. A is closed only for S = 1).
    integrate_engine_on_only: bool,
}

impl Law {
    fn thesis(e_cap: f64) -> Law {
        Law {
            lambda_0: 7.0e-5,
            k: 2.4e-5 * e_cap / 4.0e6,
            tau: 85.0,
            lambda_min: 0.0,
            lambda_max: 1.0e-3,
            kin: 0.0,
            kin_power_capped: false,
            aw: Aw::Conditional,
            integrate_engine_on_only: false,
        }
    }
}

#[derive(Clone, Debug, Default)]
struct Trace {
    t: Vec<f64>,
    soe: Vec<f64>,
    lambda: Vec<f64>,
    v: Vec<f64>,
}

fn eta_regen(v: &Vehicle) -> f64 {
    let eta_gm = v
        .machine2
        .as_ref()
        .or(v.machine1.as_ref())
        .map_or(0.0, |m| m.eta_gm);
    v.regen_fraction * eta_gm * v.battery.eta_plus
}

/// Kinetic SOE share at speed `v`.
fn kinetic_share(veh: &Vehicle, v: f64, capped: bool) -> f64 {
    let e_kin = 0.5 * veh.drivetrain.m * v * v;
    let mut s = eta_regen(veh) * e_kin / veh.battery.e_cap;
    if capped {
        // Regen power the electric path takes at most (mechanical side).
        let p_regen_max = veh
            .machine2
            .as_ref()
            .or(veh.machine1.as_ref())
            .map_or(0.0, |m| m.p_em_max)
            .min(veh.battery.p_b_max);
        // Braking at a typical deceleration a_b: power m·a_b·v·regen_fraction; regen
        // energy ≈ ∫ min(P, P_max) over the stop.
        let a_b = 0.8;
        let e_cap_regen = {
            // ∫_0^v min(regen_fraction·m·a_b·u, P_max) du / a_b
            let u_star = p_regen_max / (veh.regen_fraction * veh.drivetrain.m * a_b);
            let m = veh.drivetrain.m;
            let rf = veh.regen_fraction;
            if v <= u_star {
                0.5 * rf * m * v * v
            } else {
                0.5 * rf * m * u_star * u_star + p_regen_max * (v - u_star) / a_b
            }
        };
        let eta = eta_regen(veh) / veh.regen_fraction.max(1e-9);
        s = s.min(eta * e_cap_regen / veh.battery.e_cap);
    }
    s
}

/// A closed loop with λ from `law`, in the order of `sim::run`.
fn run_law(
    veh: &Vehicle,
    data: &Path,
    cycle: &Cycle,
    law: &Law,
    trace: Option<&mut Trace>,
) -> RunResult {
    let mut plant = Plant::new(veh.clone(), data).unwrap();
    let mut c = Controller::new(veh.clone(), data, StrategyKind::Ecms).unwrap();
    plant.auto_gear = !cycle.has_gear_schedule();
    let mut tr = trace;
    let mut segments = Vec::new();
    let n = ((cycle.t_end() - cycle.t_start()) / H).round().max(1.0) as usize;
    let soe_0 = plant.soe();
    let mut r = RunResult {
        soe_0,
        ..RunResult::default()
    };
    let (mut lambda_sum, mut t_sum) = (0.0, 0.0);
    let mut integ = 0.0; // integral term in g/J
    let ki = law.k / law.tau;
    for step in 0..n {
        let t0 = cycle.t_start() + step as f64 * H;
        let t1 = if step + 1 == n { cycle.t_end() } else { t0 + H };
        cycle.segments_into(t0, t1, &mut segments);
        let preview = plant.preview(&segments);
        let v = cycle.sample(t0).v;
        let m = Measurement {
            v,
            p_d: preview.p_d,
            w_d: preview.omega_d,
            gear: preview.gear,
            p_l: plant.vehicle().loads.p_l,
            soe: plant.soe(),
        };
        let target = SOE_REF - law.kin * kinetic_share(veh, v, law.kin_power_capped);
        let e = target - m.soe;
        let raw = law.lambda_0 + law.k * e + integ;
        let lambda = raw.clamp(law.lambda_min, law.lambda_max);
        c.lambda = lambda;
        let d = c.decide(&m, SOE_REF, t1 - t0);
        let report = plant.step(&segments, &d.setpoints);
        c.advance(&m, SOE_REF, t1 - t0);
        let dt = t1 - t0;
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
                Aw::BackCalc { t_t } => {
                    integ += (ki * e + (lambda - raw) / t_t) * dt;
                }
                Aw::Band { band } => {
                    integ = (integ + ki * e * dt).clamp(-band * law.lambda_0, band * law.lambda_0);
                }
                Aw::Leak { t_leak } => {
                    integ += (ki * e - integ / t_leak) * dt;
                }
            }
        }
        let _ = report;
        if let Some(tr) = tr.as_deref_mut() {
            tr.t.push(t0);
            tr.soe.push(m.soe);
            tr.lambda.push(lambda);
            tr.v.push(v);
        }
        lambda_sum += lambda * dt;
        t_sum += dt;
        r.modes[d.mode as usize - 1] += 1;
    }
    let l = &plant.ledger;
    r.m_fuel = l.m_fuel;
    r.soe_end = plant.soe();
    r.lambda_mean = if t_sum > 0.0 { lambda_sum / t_sum } else { 0.0 };
    r.de_s = l.de_s;
    r.m_fuel_corrected = r.m_fuel - r.lambda_mean * l.de_s;
    r.e_unmet = l.e_unmet;
    r
}

struct Case {
    class: VehicleClass,
    cycle: BuiltinCycle,
    veh: Vehicle,
    cyc: Cycle,
    lambda_star: f64,
    fuel_star: f64,
}

fn short(c: BuiltinCycle) -> &'static str {
    match c {
        BuiltinCycle::Nedc => "NEDC",
        BuiltinCycle::Wltc3b => "WLTC",
        BuiltinCycle::Ftp75 => "FTP75",
        BuiltinCycle::Udds => "UDDS",
        BuiltinCycle::Hwfet => "HWFET",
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

fn cases(data: &Path, cycles: &[BuiltinCycle]) -> Vec<Case> {
    let cache_path = PathBuf::from("/tmp/pi_tuning_lambda_star.txt");
    let mut cache: HashMap<String, (f64, f64)> = HashMap::new();
    if let Ok(s) = std::fs::read_to_string(&cache_path) {
        for line in s.lines() {
            let f: Vec<&str> = line.split_whitespace().collect();
            if f.len() == 3 {
                cache.insert(f[0].into(), (f[1].parse().unwrap(), f[2].parse().unwrap()));
            }
        }
    }
    let use_cache = std::env::var("PI_TUNING_CACHE").is_ok();
    let mut out = Vec::new();
    for &cycle in cycles {
        let cyc = Cycle::builtin(cycle, &data.join("cycles")).unwrap();
        for class in VehicleClass::ALL {
            let veh = Vehicle::builtin(class, data).unwrap();
            let key = format!("{}-{}", cls(class), short(cycle));
            let (ls, fs) = match cache.get(&key) {
                Some(&x) if use_cache => x,
                _ => {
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
            out.push(Case {
                class,
                cycle,
                veh,
                cyc: cyc.clone(),
                lambda_star: ls,
                fuel_star: fs,
            });
        }
    }
    let text: String = cache
        .iter()
        .map(|(k, (a, b))| format!("{k} {a:e} {b:e}\n"))
        .collect();
    let _ = std::fs::write(&cache_path, text);
    out
}

/// Scores of a rule over all cases; returns (NEDC pass count, max |ΔSOE| NEDC, max fuel dev NEDC).
fn evaluate(
    name: &str,
    cs: &[Case],
    data: &Path,
    rule: &dyn Fn(&Case) -> Law,
    verbose: bool,
) -> (usize, f64, f64, f64) {
    let t0 = Instant::now();
    let mut pass = 0;
    let (mut worst_soe, mut worst_fuel, mut worst_other) = (0.0_f64, 0.0_f64, 0.0_f64);
    let mut line = String::new();
    if verbose {
        println!("== {name}");
        println!(
            "{:<6} {:<6} {:>8} {:>9} {:>9} {:>9} {:>7} {:>10} {:>10}",
            "class", "cycle", "SOE(T)", "fuel", "corr", "λ* fuel", "Δcorr", "λ̄", "λ*"
        );
    }
    for c in cs {
        let law = rule(c);
        let r = run_law(&c.veh, data, &c.cyc, &law, None);
        let dsoe = r.soe_end - SOE_REF;
        let dfuel = (r.m_fuel_corrected - c.fuel_star) / c.fuel_star;
        if c.cycle == BuiltinCycle::Nedc {
            if dsoe.abs() <= 0.015 && dfuel.abs() <= 0.015 {
                pass += 1;
            }
            worst_soe = worst_soe.max(dsoe.abs());
            worst_fuel = worst_fuel.max(dfuel.abs());
        } else {
            worst_other = worst_other.max(dsoe.abs());
        }
        if verbose {
            println!(
                "{:<6} {:<6} {:>7.2}% {:>9.1} {:>9.1} {:>9.1} {:>6.2}% {:>10.3e} {:>10.3e}",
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
        "{name:<48} NEDC pass {pass}/4  max|ΔSOE| {:.2}%  max|Δfuel| {:.2}%  other max|ΔSOE| {:.2}%  ({:.1} s){}",
        worst_soe * 100.0,
        worst_fuel * 100.0,
        worst_other * 100.0,
        t0.elapsed().as_secs_f64(),
        if verbose { String::new() } else { format!("\n   {line}") }
    );
    (pass, worst_soe, worst_fuel, worst_other)
}

fn main() {
    let data = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/data"));
    let exp = std::env::args().nth(1).unwrap_or_else(|| "all".into());
    let cycles = [
        BuiltinCycle::Nedc,
        BuiltinCycle::Wltc3b,
        BuiltinCycle::Ftp75,
    ];
    if exp == "check" {
        // The loop here against sim::run with the controller's own PI.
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
                let b = run_law(&veh, &data, &cyc, &Law::thesis(veh.battery.e_cap), None);
                println!(
                    "{:<6} {:<6} sim {:.5} {:.3}  here {:.5} {:.3}",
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
    let cs = cases(&data, &cycles);
    if exp == "trace" {
        for c in &cs {
            let mut star = Law::thesis(c.veh.battery.e_cap);
            star.k = 0.0;
            star.lambda_0 = c.lambda_star;
            let mut a = Trace::default();
            run_law(&c.veh, &data, &c.cyc, &star, Some(&mut a));
            let mut b = Trace::default();
            run_law(
                &c.veh,
                &data,
                &c.cyc,
                &Law::thesis(c.veh.battery.e_cap),
                Some(&mut b),
            );
            println!("{} {}", cls(c.class), short(c.cycle));
            let stride = if c.cycle == BuiltinCycle::Nedc {
                50
            } else {
                100
            };
            for i in (0..a.t.len()).step_by(stride) {
                println!(
                    "  t {:5.0} v {:5.1} λ*-SOE {:6.3}  PI-SOE {:6.3} PI-λ {:.3e}",
                    a.t[i],
                    a.v[i] * 3.6,
                    a.soe[i],
                    b.soe[i],
                    b.lambda[i]
                );
            }
        }
        return;
    }
    if exp == "gain" {
        for c in &cs {
            let mut line = format!(
                "{:<6} {:<6} λ*={:.3e}:",
                cls(c.class),
                short(c.cycle),
                c.lambda_star
            );
            for f in [0.8, 0.9, 0.95, 0.98, 1.0, 1.02, 1.05, 1.1, 1.2] {
                let mut l = Law::thesis(c.veh.battery.e_cap);
                l.k = 0.0;
                l.lambda_0 = c.lambda_star * f;
                let r = run_law(&c.veh, &data, &c.cyc, &l, None);
                line += &format!(" {:.2}:{:.3}", f, r.soe_end);
            }
            println!("{line}");
        }
        return;
    }
    if exp == "grid" || exp == "grid_mean" || exp == "grid_star" {
        let kfs = [0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0];
        let taus = [85.0, 150.0, 300.0, 600.0, 1000.0, 3000.0, 1e9];
        let mean_star = |class: VehicleClass| {
            let v: Vec<f64> = cs
                .iter()
                .filter(|c| c.class == class)
                .map(|c| c.lambda_star)
                .collect();
            v.iter().sum::<f64>() / v.len() as f64
        };
        for class in VehicleClass::ALL {
            let mine: Vec<&Case> = cs.iter().filter(|c| c.class == class).collect();
            for kin in [0.0, 1.0] {
                for &kf in &kfs {
                    for &tau in &taus {
                        let mut line = String::new();
                        let mut ok = true;
                        let mut worst = 0.0_f64;
                        for c in &mine {
                            let mut l = Law::thesis(c.veh.battery.e_cap);
                            l.k *= kf;
                            l.tau = tau;
                            l.kin = kin;
                            if exp == "grid_mean" {
                                l.lambda_0 = mean_star(class);
                            } else if exp == "grid_star" {
                                l.lambda_0 = c.lambda_star;
                            }
                            let r = run_law(&c.veh, &data, &c.cyc, &l, None);
                            let ds = r.soe_end - SOE_REF;
                            let df = (r.m_fuel_corrected - c.fuel_star) / c.fuel_star;
                            if c.cycle == BuiltinCycle::Nedc {
                                ok = ds.abs() <= 0.015 && df.abs() <= 0.015;
                            } else {
                                worst = worst.max(ds.abs());
                            }
                            line += &format!(
                                " {}:{:+.1}/{:+.2}",
                                short(c.cycle),
                                ds * 100.0,
                                df * 100.0
                            );
                        }
                        if ok || std::env::var("PI_ALL").is_ok_and(|x| x == cls(class)) {
                            println!(
                                "{:<6} kin={kin} k×{kf:<4} τ={tau:<6} other≤{:.1}% |{line}",
                                cls(class),
                                worst * 100.0
                            );
                        }
                    }
                }
            }
        }
        return;
    }
    if exp == "const" {
        for c in &cs {
            println!(
                "{:<6} {:<6} λ*={:.4e} fuel*={:.1}",
                cls(c.class),
                short(c.cycle),
                c.lambda_star,
                c.fuel_star
            );
            for f in [
                0.97, 0.98, 0.99, 0.995, 0.999, 1.001, 1.005, 1.01, 1.02, 1.03,
            ] {
                let mut l = Law::thesis(c.veh.battery.e_cap);
                l.k = 0.0;
                l.lambda_0 = c.lambda_star * f;
                let r = run_law(&c.veh, &data, &c.cyc, &l, None);
                println!(
                    "   {:.3}: SOE {:.3} fuel {:.1} corr {:.1} ({:+.2}%)",
                    f,
                    r.soe_end,
                    r.m_fuel,
                    r.m_fuel_corrected,
                    (r.m_fuel_corrected / c.fuel_star - 1.0) * 100.0
                );
            }
        }
        return;
    }
    if exp == "dump" {
        // dump <class> <cycle> λ-law as kf tau kin l0fac
        let args: Vec<String> = std::env::args().collect();
        let class = VehicleClass::ALL
            .into_iter()
            .find(|&c| cls(c) == args[2])
            .unwrap();
        let cy = cycles.into_iter().find(|&c| short(c) == args[3]).unwrap();
        let c = cs
            .iter()
            .find(|c| c.class == class && c.cycle == cy)
            .unwrap();
        let mut l = Law::thesis(c.veh.battery.e_cap);
        l.k *= args[4].parse::<f64>().unwrap();
        l.tau = args[5].parse().unwrap();
        l.kin = args[6].parse().unwrap();
        if let Some(x) = args.get(7).filter(|x| x.as_str() != "-") {
            l.lambda_0 = c.lambda_star * x.parse::<f64>().unwrap();
        }
        let mut tr = Trace::default();
        let r = run_law(&c.veh, &data, &c.cyc, &l, Some(&mut tr));
        let mut out = String::from("t,v,soe,lambda\n");
        for i in 0..tr.t.len() {
            out += &format!("{},{},{},{}\n", tr.t[i], tr.v[i], tr.soe[i], tr.lambda[i]);
        }
        std::fs::write(format!("/tmp/pi_dump_{}.csv", args[8..].join("_")), out).unwrap();
        println!(
            "{:?} end {:.3} fuel {:.1} corr {:.1} ({:+.2}%)",
            r.modes,
            r.soe_end,
            r.m_fuel,
            r.m_fuel_corrected,
            (r.m_fuel_corrected / c.fuel_star - 1.0) * 100.0
        );
        return;
    }
    if exp == "sweep1" {
        for kin in [0.0, 1.0] {
            for kf in [1.0, 4.0, 16.0, 64.0] {
                for tau in [85.0, 300.0, 1000.0, 1e9] {
                    evaluate(
                        &format!("k×{kf} τ={tau} kin={kin}"),
                        &cs,
                        &data,
                        &|c| {
                            let mut l = Law::thesis(c.veh.battery.e_cap);
                            l.k *= kf;
                            l.tau = tau;
                            l.kin = kin;
                            l
                        },
                        false,
                    );
                }
            }
        }
        return;
    }
    evaluate(
        "thesis default",
        &cs,
        &data,
        &|c| Law::thesis(c.veh.battery.e_cap),
        true,
    );
}
