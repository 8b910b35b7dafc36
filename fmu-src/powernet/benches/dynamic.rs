//! Cost of the conventional vehicle's forward plant (`dynamic::plant`):
//! `cargo bench -p powernet --bench dynamic [-- REPEATS [H …]]` (default 3
//! repeats, communication steps `H` of 1 s and 0.01 s).
//!
//! The whole NEDC (1180 s) through `ForwardConventional::step` with the
//! built-in conventional vehicle, its engine map and constant setpoints
//! (alternator 500 W mechanical, loads 220 W), at each communication step.
//! Prints, per communication step, the best of `REPEATS` runs: wall
//! time, the thread's time on a CPU (Linux' schedstat; the wall time
//! elsewhere), which a machine shared with other work disturbs less, and
//! from the latter the whole plant's cost (drive train, battery, bus) per
//! simulated second and per sub-step of the drive train, the sub-steps and
//! the Newton effort (pieces, iterations, Jacobians per sub-step), and the
//! run's fuel and ledger residual, so that a faster scheme can be checked
//! against the same results. Plain `std::time::Instant` and schedstat, no
//! harness.

use powernet::cycle::{BuiltinCycle, Cycle};
use powernet::dynamic::plant::ForwardConventional;
use powernet::engine::EngineMap;
use powernet::plant::Setpoints;
use powernet::testing::data_dir;
use powernet::vehicle::{Vehicle, VehicleClass};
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
    /// Ledger residual relative to the fuel's energy \[-\].
    residual: f64,
    effort: powernet::dynamic::midpoint::Effort,
}

/// The calling thread's time on a CPU \[s\] (`/proc/thread-self/schedstat`).
fn cpu_time() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = s.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

fn run(vehicle: &Vehicle, map: &EngineMap, cycle: &Cycle, h: f64) -> Run {
    let mut p = ForwardConventional::new(vehicle.clone(), map.clone()).unwrap();
    let reference = |t: f64| {
        let s = cycle.sample(t);
        (s.v, s.alpha, s.gear)
    };
    let sp = Setpoints {
        engine_on: true,
        p_em1: 500.0,
        p_em2: 0.0,
        p_l: 220.0,
    };
    let n = (T_END / h).round() as usize;
    let (start, cpu_0) = (Instant::now(), cpu_time());
    for _ in 0..n {
        std::hint::black_box(p.step(h, &reference, &sp));
    }
    let wall = start.elapsed().as_secs_f64();
    let cpu = match (cpu_0, cpu_time()) {
        (Some(a), Some(b)) => b - a,
        _ => wall,
    };
    Run {
        wall,
        cpu,
        m_fuel: p.ledger().m_fuel,
        residual: p.relative_residual(),
        effort: p.car.effort,
    }
}

fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let repeats = args.first().map_or(3, |&r| r.max(1.0) as usize);
    let steps = if args.len() > 1 {
        args[1..].to_vec()
    } else {
        vec![1.0, 0.01]
    };
    let data = data_dir();
    let vehicle = Vehicle::builtin(VehicleClass::Conventional, &data).unwrap();
    let map = EngineMap::saturn_1_9(&data)
        .unwrap()
        .scaled_to_power(vehicle.engine.p_max);
    let cycle = Cycle::builtin(BuiltinCycle::Nedc, &data.join("cycles")).unwrap();
    println!("ForwardConventional, NEDC {T_END} s, best of {repeats}");
    println!(
        "{:>6} {:>9} {:>8} {:>12} {:>10} {:>9} {:>7} {:>7} {:>7} {:>9} {:>10}",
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
        "residual"
    );
    for h in steps {
        let mut best: Option<Run> = None;
        for _ in 0..repeats {
            let r = run(&vehicle, &map, &cycle, h);
            match &best {
                Some(b) if b.cpu <= r.cpu => {}
                _ => best = Some(r),
            }
        }
        let Some(r) = best else { continue };
        let e = r.effort;
        let subs = e.sub_steps.max(1) as f64;
        println!(
            "{:>6} {:>9.3} {:>8.3} {:>12.1} {:>10.2} {:>9} {:>7.3} {:>7.2} {:>7.3} {:>9.3} {:>10.2e}",
            h,
            r.wall,
            r.cpu,
            r.cpu / T_END * 1e6,
            r.cpu / subs * 1e6,
            e.sub_steps,
            e.pieces as f64 / subs,
            e.iterations as f64 / subs,
            e.jacobians as f64 / subs,
            r.m_fuel,
            r.residual
        );
    }
}
