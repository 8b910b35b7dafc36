//! Cost of the four forward plants (`dynamic::forward::ForwardPlant`):
//! `cargo bench -p powernet --bench dynamic [-- REPEATS [H …] [CLASS …]]`
//! (default 3 repeats, communication steps `H` of 1 s and 0.01 s, every
//! class; a `CLASS` argument — `conventional`, `series`, `parallel`,
//! `power_split`, or any part of one — keeps the classes it names).
//!
//! The whole NEDC (1180 s) through `ForwardPlant::advance` with each
//! class' built-in vehicle, its engine map scaled to the engine's power
//! and a causal rule of setpoints held over each communication step that
//! does not read the driver's demand (so that the rule decides the same
//! at every step length):
//!
//! * conventional: the alternator at 500 W mechanical, loads 220 W;
//! * series HEV: the set on at 20 kW below 70 % SOE, off above 78 % (the
//!   thermostat of `dynamic::series_tests`), MG2 recovering up to 50 kW;
//! * parallel HEV: the engine always on, the ISG charging at 2 kW below
//!   72 % SOE until 78 %;
//! * series/parallel HEV: the engine on with MG1 at 1 kW and MG2 at 3 kW
//!   (the operating point of `plant::power_split`; these keep SOE inside
//!   the thermostat's window on the NEDC at 1 s steps) below 70 % SOE
//!   until 78 %, off otherwise with MG2 recovering up to its rating.
//!
//! Prints, per class and communication step, the best of `REPEATS` runs:
//! wall time, the thread's time on a CPU (Linux' schedstat; the wall time
//! elsewhere), which a machine shared with other work disturbs less, and
//! from the latter the whole plant's cost (drive train, battery, bus) per
//! simulated second and per sub-step of the drive train, the sub-steps
//! and, where the drive train counts it (conventional and parallel), the
//! Newton effort (pieces, iterations, Jacobians per sub-step), and the
//! run's fuel, end SOE, clamped steps and ledger residual, so that a
//! faster scheme can be checked against the same results. Plain
//! `std::time::Instant` and schedstat, no harness.

use powernet::cycle::{BuiltinCycle, Cycle};
use powernet::dynamic::forward::ForwardPlant;
use powernet::dynamic::midpoint::Effort;
use powernet::dynamic::parallel_plant::ForwardParallel;
use powernet::dynamic::plant::ForwardConventional;
use powernet::dynamic::power_split_plant::ForwardPowerSplit;
use powernet::dynamic::series::next_time;
use powernet::dynamic::series_plant::ForwardSeries;
use powernet::engine::EngineMap;
use powernet::plant::Setpoints;
use powernet::testing::data_dir;
use powernet::vehicle::{Vehicle, VehicleClass};
use std::path::Path;
use std::time::Instant;

/// The NEDC's length \[s\].
const T_END: f64 = 1180.0;

/// What one run measured.
struct Run {
    /// Wall time \[s\].
    wall: f64,
    /// Time on a CPU \[s\].
    cpu: f64,
    /// Fuel \[g\].
    m_fuel: f64,
    /// State of energy at the end \[-\].
    soe: f64,
    /// Steps with a setpoint held within a limit.
    clamps: u64,
    /// Ledger residual relative to the fuel's energy \[-\].
    residual: f64,
    /// Sub-steps of the drive train.
    sub_steps: u64,
    /// The Newton effort, where the drive train counts it.
    effort: Option<Effort>,
}

/// The calling thread's time on a CPU \[s\] (`/proc/thread-self/schedstat`).
fn cpu_time() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = s.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

/// The sub-steps of the series grid (`dynamic::series::next_time`, which
/// the series and the series/parallel plants step on) in `[t, t + h]`
/// \[s\] of nominal length `h_sub` \[s\].
fn grid_sub_steps(t: f64, h: f64, h_sub: f64) -> u64 {
    let (mut s, end, mut n) = (t, t + h, 0);
    while s < end - 1e-9 * h {
        s = next_time(s, end, h_sub);
        n += 1;
    }
    n
}

/// One class of plant: how its rule sets the setpoints and how its
/// drive train's effort is read.
struct Class<P> {
    /// The name printed and matched by the class filter.
    name: &'static str,
    vehicle: VehicleClass,
    /// The setpoints for the coming step from the plant now and the
    /// thermostat's state (updated).
    rule: fn(&P, &mut bool) -> Setpoints,
    /// The drive train's effort so far (conventional and parallel), else
    /// the nominal sub-step of its grid \[s\].
    effort: fn(&P) -> Result<Effort, f64>,
}

/// The thermostat on SOE: on below `lo`, off above `hi` \[-\].
fn thermostat(on: &mut bool, soe: f64, lo: f64, hi: f64) -> bool {
    *on = if *on { soe < hi } else { soe < lo };
    *on
}

fn conventional() -> Class<ForwardConventional> {
    Class {
        name: "conventional",
        vehicle: VehicleClass::Conventional,
        rule: |_, _| Setpoints {
            engine_on: true,
            p_em1: 500.0,
            p_em2: 0.0,
            p_l: 220.0,
        },
        effort: |p| Ok(p.car.effort),
    }
}

fn series() -> Class<ForwardSeries> {
    Class {
        name: "series",
        vehicle: VehicleClass::SeriesHev,
        rule: |p, on| {
            let on = thermostat(on, p.soe(), 0.70, 0.78);
            Setpoints {
                engine_on: on,
                p_em1: if on { 20e3 } else { 0.0 },
                p_em2: 50e3,
                p_l: 0.0,
            }
        },
        effort: |p| Err(p.h_sub),
    }
}

fn parallel() -> Class<ForwardParallel> {
    Class {
        name: "parallel",
        vehicle: VehicleClass::ParallelHev,
        rule: |p, charging| Setpoints {
            engine_on: true,
            p_em1: if thermostat(charging, p.soe(), 0.72, 0.78) {
                2e3
            } else {
                0.0
            },
            p_em2: 0.0,
            p_l: 0.0,
        },
        effort: |p| Ok(p.car.effort),
    }
}

fn power_split() -> Class<ForwardPowerSplit> {
    Class {
        name: "power_split",
        vehicle: VehicleClass::PowerSplitHev,
        rule: |p, on| {
            let on = thermostat(on, p.soe(), 0.70, 0.78);
            Setpoints {
                engine_on: on,
                p_em1: if on { 1e3 } else { 0.0 },
                p_em2: if on {
                    3e3
                } else {
                    p.vehicle.machine2.as_ref().map_or(0.0, |m| m.p_em_max)
                },
                p_l: 0.0,
            }
        },
        effort: |p| Err(p.h_sub),
    }
}

fn run<P: ForwardPlant>(
    c: &Class<P>,
    vehicle: &Vehicle,
    map: &EngineMap,
    cycle: &Cycle,
    h: f64,
) -> Run {
    let mut p = P::build(vehicle.clone(), map.clone()).unwrap();
    let reference = |t: f64| {
        let s = cycle.sample(t);
        (s.v, s.alpha, s.gear)
    };
    let n = (T_END / h).round() as usize;
    let h_sub = (c.effort)(&p).err();
    let (mut on, mut sub_steps) = (false, 0);
    let (start, cpu_0) = (Instant::now(), cpu_time());
    for k in 0..n {
        let sp = (c.rule)(&p, &mut on);
        std::hint::black_box(p.advance(h, &reference, &sp));
        if let Some(h_sub) = h_sub {
            sub_steps += grid_sub_steps(k as f64 * h, h, h_sub);
        }
    }
    let wall = start.elapsed().as_secs_f64();
    let cpu = match (cpu_0, cpu_time()) {
        (Some(a), Some(b)) => b - a,
        _ => wall,
    };
    let effort = (c.effort)(&p).ok();
    let totals = p.totals();
    Run {
        wall,
        cpu,
        m_fuel: totals.m_fuel,
        soe: p.measured().soe,
        clamps: totals.clamp_count,
        residual: totals.residual,
        sub_steps: effort.map_or(sub_steps, |e| e.sub_steps),
        effort,
    }
}

/// Benchmarks class `c` at every step of `steps` \[s\], the best of
/// `repeats` runs each.
fn bench<P: ForwardPlant>(c: &Class<P>, data: &Path, cycle: &Cycle, repeats: usize, steps: &[f64]) {
    let vehicle = Vehicle::builtin(c.vehicle, data).unwrap();
    let map = EngineMap::saturn_1_9(data)
        .unwrap()
        .scaled_to_power(vehicle.engine.p_max);
    for &h in steps {
        let mut best: Option<Run> = None;
        for _ in 0..repeats {
            let r = run(c, &vehicle, &map, cycle, h);
            match &best {
                Some(b) if b.cpu <= r.cpu => {}
                _ => best = Some(r),
            }
        }
        let Some(r) = best else { continue };
        let subs = r.sub_steps.max(1) as f64;
        let per = |x: u64| format!("{:.3}", x as f64 / subs);
        let (pieces, iter, jac) = r.effort.map_or(("-".into(), "-".into(), "-".into()), |e| {
            (per(e.pieces), per(e.iterations), per(e.jacobians))
        });
        println!(
            "{:<12} {:>6} {:>9.3} {:>8.3} {:>12.1} {:>10.2} {:>9} {:>7} {:>7} {:>7} {:>9.3} {:>7.4} {:>6} {:>10.2e}",
            c.name,
            h,
            r.wall,
            r.cpu,
            r.cpu / T_END * 1e6,
            r.cpu / subs * 1e6,
            r.sub_steps,
            pieces,
            iter,
            jac,
            r.m_fuel,
            r.soe,
            r.clamps,
            r.residual
        );
    }
}

fn main() {
    // Numbers are the repeats and the steps, words the classes (`cargo
    // bench` adds `--bench`, which is neither).
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    let numbers: Vec<f64> = args.iter().filter_map(|a| a.parse().ok()).collect();
    let names: Vec<String> = args
        .iter()
        .filter(|a| a.parse::<f64>().is_err())
        .map(|a| a.to_lowercase())
        .collect();
    let repeats = numbers.first().map_or(3, |&r| r.max(1.0) as usize);
    let steps = if numbers.len() > 1 {
        numbers[1..].to_vec()
    } else {
        vec![1.0, 0.01]
    };
    let wanted = |name: &str| names.is_empty() || names.iter().any(|n| name.contains(n.as_str()));
    let data = data_dir();
    let cycle = Cycle::builtin(BuiltinCycle::Nedc, &data.join("cycles")).unwrap();
    println!("forward plants, NEDC {T_END} s, best of {repeats}");
    println!(
        "{:<12} {:>6} {:>9} {:>8} {:>12} {:>10} {:>9} {:>7} {:>7} {:>7} {:>9} {:>7} {:>6} {:>10}",
        "class",
        "h [s]",
        "wall [s]",
        "cpu [s]",
        "[µs/sim s]",
        "[µs/sub]",
        "sub-steps",
        "pieces",
        "iter",
        "jac",
        "fuel [g]",
        "SOE",
        "clamps",
        "residual"
    );
    if wanted("conventional") {
        bench(&conventional(), &data, &cycle, repeats, &steps);
    }
    if wanted("series") {
        bench(&series(), &data, &cycle, repeats, &steps);
    }
    if wanted("parallel") {
        bench(&parallel(), &data, &cycle, repeats, &steps);
    }
    if wanted("power_split") {
        bench(&power_split(), &data, &cycle, repeats, &steps);
    }
}
