//! Closed loops over the parameter space: random vehicles of every class
//! inside a physical envelope, random strategies, windows of every built-in
//! cycle and random cycles, each run in the FMUs' co-simulation order with
//! plant and controller sharing their parameters, and checked against
//! invariants that would catch wrong physics even where the books balance:
//!
//! * the plant's ledger closes (relative residual ≤ 1e-9), no NaN, fuel ≥ 0,
//!   the SOE within its window and every machine within its power limits
//!   at every step;
//! * drivability: at every step that leaves demand unmet, no setpoint of a
//!   dense grid within the machines' limits, evaluated on the plant in the
//!   same state, delivers more (summed over the run, at most 1 kJ + 1 %
//!   more);
//! * the controller's expected fuel and `∫P_s dt` match the plant's within
//!   1 %, and setpoints are clamped on under 1 % of the steps where the
//!   demand could be met;
//! * ECMS + PI ends within 2 % of its target: counted and classified, each
//!   run beyond it and why (the demand left unmet, ECMS at the PI's λ bounds
//!   cannot reach the target, or the PI misses a reachable target, with λ*
//!   inside or outside its integral band) in `target/closed_loop_pi.txt`;
//!   docs/controller.md gives the counts for other PI laws
//!   (`CLOSED_LOOP_PI_GAIN`, `CLOSED_LOOP_PI_BAND`,
//!   `CLOSED_LOOP_PI_LAMBDA0=oracle`).
//!
//! Failures are shrunk by proptest and kept in `closed_loop.regressions`.

use powernet::cycle::{BuiltinCycle, Cycle};
use powernet::plant::{clamp, Plant, Setpoints, StepReport};
use powernet::strategy::{Controller, Measurement, StrategyKind};
use powernet::testing::data_dir;
use powernet::vehicle::{Vehicle, VehicleClass};
use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence, RngSeed};
use std::sync::atomic::{AtomicUsize, Ordering};

/// A point of the envelope: factors on the class' built-in vehicle and
/// values, each documented where it is applied in [`Case::vehicle`].
#[derive(Clone, Debug)]
struct Envelope {
    mass: f64,
    c_d: f64,
    e_cap: f64,
    eta_plus: f64,
    eta_minus: f64,
    /// β as a share of the monotone limit.
    beta: f64,
    p_l: f64,
    soe_min: f64,
    soe_max: f64,
    /// SOE(0) as a share of the window.
    soe_0: f64,
    p_b_min: f64,
    p_b_max: f64,
    engine: f64,
    machines: f64,
    z: f64,
}

fn envelope() -> impl Strategy<Value = Envelope> {
    (
        (0.6..1.6f64, 0.2..0.45f64, 0.25..4.0f64, 0.8..=1.0f64),
        (0.8..=1.0f64, 0.0..=1.0f64, 0.0..2000.0f64, 0.0..0.4f64),
        (0.6..=1.0f64, 0.0..=1.0f64, 0.5..2.0f64, 0.5..2.0f64),
        (0.5..2.0f64, 0.5..2.0f64, 2.0..3.5f64),
    )
        .prop_map(
            |(
                (mass, c_d, e_cap, eta_plus),
                (eta_minus, beta, p_l, soe_min),
                (soe_max, soe_0, p_b_min, p_b_max),
                (engine, machines, z),
            )| Envelope {
                mass,
                c_d,
                e_cap,
                eta_plus,
                eta_minus,
                beta,
                p_l,
                soe_min,
                soe_max,
                soe_0,
                p_b_min,
                p_b_max,
                engine,
                machines,
                z,
            },
        )
}

/// Where the cycle comes from.
#[derive(Clone, Debug)]
enum CycleChoice {
    /// A window of a built-in cycle: which, its start as a share of the
    /// cycle, its length \[s\] (the whole cycle where longer).
    Builtin(usize, f64, f64),
    /// A random cycle: seed and duration \[s\].
    Random(u64, f64),
}

fn cycle_choice() -> impl Strategy<Value = CycleChoice> {
    prop_oneof![
        3 => (0..6usize, 0.0..1.0f64, 120.0..400.0f64)
            .prop_map(|(k, s, l)| CycleChoice::Builtin(k, s, l)),
        1 => (0..6usize).prop_map(|k| CycleChoice::Builtin(k, 0.0, 1e9)),
        2 => (any::<u64>(), 120.0..400.0f64).prop_map(|(s, d)| CycleChoice::Random(s, d)),
    ]
}

impl CycleChoice {
    fn cycle(&self) -> Cycle {
        match *self {
            CycleChoice::Builtin(k, start, len) => {
                let c = Cycle::builtin(BuiltinCycle::ALL[k], &data_dir().join("cycles")).unwrap();
                if len >= c.duration() {
                    return c;
                }
                let t0 = (c.t_start() + start * (c.duration() - len)).floor();
                let n = len as usize;
                let at = |i: usize| c.sample(t0 + i as f64);
                Cycle::from_points(
                    "window",
                    (0..=n).map(|i| i as f64).collect(),
                    (0..=n).map(|i| at(i).v).collect(),
                    (0..=n).map(|i| at(i).alpha).collect(),
                    (0..=n).map(|i| at(i).gear).collect(),
                )
                .unwrap()
            }
            CycleChoice::Random(seed, duration) => random_cycle(seed, duration),
        }
    }
}

/// A random CSV cycle: trips between stops, accelerations up to 1.5 m/s²,
/// cruising up to 36 m/s, slopes up to ±4 % per trip.
fn random_cycle(seed: u64, duration: f64) -> Cycle {
    let mut rng = powernet::testing::Rng(seed | 1);
    let mut csv = String::from("time_s,speed_mps,grade\n");
    let (mut t, mut v, mut target, mut grade) = (0.0, 0.0, 0.0, 0.0);
    let mut hold = 0;
    while t <= duration {
        csv.push_str(&format!("{t},{v},{grade}\n"));
        if hold == 0 {
            target = if rng.next() < 0.25 {
                0.0
            } else {
                rng.range(3.0, 36.0)
            };
            grade = if rng.next() < 0.5 {
                0.0
            } else {
                rng.range(-0.04, 0.04)
            };
            hold = 5 + (rng.next() * 40.0) as usize;
        }
        hold -= 1;
        let a = rng.range(0.3, 1.5);
        v = if target > v {
            (v + a).min(target)
        } else {
            (v - a).max(target)
        };
        t += 1.0;
    }
    Cycle::from_csv_str(&csv, "random.csv").unwrap()
}

#[derive(Clone, Debug)]
struct Case {
    class: VehicleClass,
    env: Envelope,
    kind: StrategyKind,
    lambda: f64,
    cycle: CycleChoice,
}

fn case() -> impl Strategy<Value = Case> {
    let class = prop_oneof![
        Just(VehicleClass::Conventional),
        Just(VehicleClass::SeriesHev),
        Just(VehicleClass::ParallelHev),
        Just(VehicleClass::PowerSplitHev),
    ];
    let kind = prop_oneof![
        1 => Just(StrategyKind::Baseline),
        1 => Just(StrategyKind::Ecms),
        2 => Just(StrategyKind::EcmsPi),
    ];
    (class, envelope(), kind, 2e-5..2e-4f64, cycle_choice()).prop_map(
        |(class, env, kind, lambda, cycle)| Case {
            class,
            env,
            kind,
            lambda,
            cycle,
        },
    )
}

impl Case {
    /// The class' built-in vehicle moved to the envelope's point: mass,
    /// air drag, battery (capacity, efficiencies, power limits, SOE window
    /// and start, β up to the monotone limit), loads, engine and machine
    /// power limits, the planetary's ratio.
    fn vehicle(&self) -> Vehicle {
        let e = &self.env;
        let mut v = Vehicle::builtin(self.class, &data_dir()).unwrap();
        v.drivetrain.m *= e.mass;
        v.drivetrain.c_d = e.c_d;
        let b = &mut v.battery;
        b.e_cap *= e.e_cap;
        b.eta_plus = e.eta_plus;
        b.eta_minus = e.eta_minus;
        b.p_b_min *= e.p_b_min;
        b.p_b_max *= e.p_b_max;
        b.beta = e.beta * b.beta_max();
        b.soe_min = e.soe_min;
        b.soe_max = e.soe_max;
        v.soe_0 = e.soe_min + e.soe_0 * (e.soe_max - e.soe_min);
        v.loads.p_l = e.p_l;
        v.loads.p_l_min = v.loads.p_l_min.min(e.p_l);
        v.loads.p_l_max = v.loads.p_l_max.max(e.p_l);
        v.engine.p_max *= e.engine;
        for m in [v.machine1.as_mut(), v.machine2.as_mut()]
            .into_iter()
            .flatten()
        {
            m.p_em_min *= e.machines;
            m.p_em_max *= e.machines;
        }
        if let Some(g) = v.generator.as_mut() {
            g.p_max *= e.engine;
        }
        if let Some(p) = v.planetary.as_mut() {
            p.z = e.z;
        }
        v.validate().unwrap();
        v
    }
}

/// What a closed loop gave.
#[derive(Debug, Default)]
struct Outcome {
    steps: usize,
    m_fuel: f64,
    soe_end: f64,
    /// Unmet energy and the dense grid's at the same states \[J\].
    e_unmet: f64,
    e_unmet_ref: f64,
    /// Steps with a clamp where the demand could be met.
    clamped_steps: usize,
    m_fuel_expected: f64,
    e_s_expected: f64,
    e_s: f64,
    /// `∫|P_s| dt` \[J\].
    throughput: f64,
}

/// The least unmet power \[W\] over a dense grid of setpoints on `plant` in
/// its state, for the step over `segments`.
fn least_unmet(plant: &Plant, d: &powernet::drivetrain::StepDemand, p_l: f64) -> f64 {
    let v = plant.vehicle();
    let range = |m: Option<&powernet::machine::ElectricMachine>| {
        m.map_or((0.0, 0.0), |m| (m.p_em_min, m.p_em_max))
    };
    let (r1, r2) = match v.class {
        VehicleClass::Conventional => {
            let w = plant
                .gear_speed_of(d)
                .unwrap_or(0.0)
                .max(plant.engine().omega_idle());
            (
                v.alternator
                    .as_ref()
                    .map_or((0.0, 0.0), |a| (0.0, a.p_g(a.p_e_max(w), w))),
                (0.0, 0.0),
            )
        }
        VehicleClass::SeriesHev => (
            (0.0, v.generator.as_ref().unwrap().p_max),
            range(v.machine2.as_ref()),
        ),
        VehicleClass::ParallelHev => (range(v.machine1.as_ref()), (0.0, 0.0)),
        VehicleClass::PowerSplitHev => (range(v.machine1.as_ref()), range(v.machine2.as_ref())),
    };
    let (n1, n2) = if v.class == VehicleClass::PowerSplitHev {
        (60, 60)
    } else {
        (400, 4)
    };
    let mut least = f64::INFINITY;
    for on in [true, false] {
        for i in 0..=n1 {
            for j in 0..=n2 {
                let sp = Setpoints {
                    engine_on: on,
                    p_em1: r1.0 + (r1.1 - r1.0) * i as f64 / n1 as f64,
                    p_em2: r2.0 + (r2.1 - r2.0) * j as f64 / n2 as f64,
                    p_l,
                };
                let r = plant.evaluate(d, &sp);
                let f = r.flows;
                least = least.min(f.p_unmet + f.p_unmet_load);
            }
        }
    }
    least
}

/// Which machine a step ran beyond its power limits (up to rounding), if
/// any: MG1 (the ISG), MG2, the S-HEV's generator.
fn beyond_limits(v: &Vehicle, r: &StepReport) -> Option<String> {
    let outside = |x: f64, lo: f64, hi: f64| {
        x < lo - 1e-9 * (1.0 + lo.abs()) || x > hi + 1e-9 * (1.0 + hi.abs())
    };
    let m = |m: &Option<powernet::machine::ElectricMachine>, x: f64, name: &str| {
        m.as_ref()
            .filter(|m| outside(x, m.p_em_min, m.p_em_max))
            .map(|m| format!("{name} at {x} W, limits {} .. {} W", m.p_em_min, m.p_em_max))
    };
    match v.class {
        VehicleClass::Conventional => None,
        VehicleClass::SeriesHev => m(&v.machine2, r.p_em2, "MG2").or_else(|| {
            let g = v.generator.as_ref()?;
            outside(r.p_em1, 0.0, g.p_max).then(|| format!("generator at {} W", r.p_em1))
        }),
        _ => m(&v.machine1, r.p_em1, "MG1").or_else(|| m(&v.machine2, r.p_em2, "MG2")),
    }
}

fn finite(r: &StepReport) -> bool {
    let f = &r.flows;
    [
        f.fuel_rate,
        f.p_m,
        f.p_b,
        f.p_s,
        f.p_l,
        f.p_brake,
        f.p_unmet,
        f.p_unmet_load,
        r.p_em1,
        r.p_em2,
    ]
    .iter()
    .all(|x| x.is_finite())
}

/// Runs `controller` on `plant` over `cycle` (h = 1 s, SOE_ref = SOE(0))
/// and checks the per-step invariants; `Err` names the first broken one.
fn closed_loop(
    mut plant: Plant,
    mut k: Controller,
    cycle: &Cycle,
    check: bool,
) -> Result<Outcome, String> {
    plant.auto_gear = !cycle.has_gear_schedule();
    plant.flexible_loads = k.pdm_extra > 0.0;
    let b = plant.vehicle().battery.clone();
    let soe_ref = plant.soe();
    let h = 1.0;
    let n = ((cycle.t_end() - cycle.t_start()) / h).round().max(1.0) as usize;
    let mut segments = Vec::new();
    let mut o = Outcome::default();
    let e_s0 = plant.e_s;
    for i in 0..n {
        let t0 = cycle.t_start() + i as f64 * h;
        let t1 = if i + 1 == n { cycle.t_end() } else { t0 + h };
        cycle.segments_into(t0, t1, &mut segments);
        let demand = plant.demand_of(&segments);
        let preview = plant.preview_of(&demand);
        let m = Measurement::of(&plant, cycle, t0, &preview);
        let dec = k.decide(&m, soe_ref, t1 - t0);
        let before = plant.clone();
        let r = plant.step_over(&demand, &dec.setpoints);
        k.advance(&m, soe_ref, t1 - t0);
        let dt = t1 - t0;
        if !(finite(&r) && dec.fuel_rate.is_finite() && dec.p_s.is_finite()) {
            return Err(format!("step {i}: not finite: {r:?} {dec:?}"));
        }
        if r.flows.fuel_rate < 0.0 {
            return Err(format!("step {i}: fuel rate {} g/s", r.flows.fuel_rate));
        }
        if let Some(e) = beyond_limits(plant.vehicle(), &r) {
            return Err(format!("step {i}: {e}"));
        }
        let soe = plant.soe();
        if soe < b.soe_min - 1e-9 || soe > b.soe_max + 1e-9 {
            return Err(format!(
                "step {i}: SOE {soe} outside [{}, {}]",
                b.soe_min, b.soe_max
            ));
        }
        let unmet = r.flows.p_unmet + r.flows.p_unmet_load;
        let reference = if check && unmet > 1e-6 {
            least_unmet(&before, &demand, dec.setpoints.p_l).min(unmet)
        } else {
            unmet
        };
        o.e_unmet += unmet * dt;
        o.e_unmet_ref += reference * dt;
        if r.clamped & !clamp::ENGINE != 0 && unmet <= 1e-6 {
            o.clamped_steps += 1;
        }
        o.m_fuel_expected += dec.fuel_rate * dt;
        o.e_s_expected += dec.p_s * dt;
        o.throughput += r.flows.p_s.abs() * dt;
        o.steps += 1;
    }
    o.m_fuel = plant.m_fuel();
    o.soe_end = plant.soe();
    o.e_s = plant.e_s - e_s0;
    let res = plant.ledger.relative_residual();
    if res.is_nan() || res > 1e-9 {
        return Err(format!("ledger residual {res}"));
    }
    Ok(o)
}

fn controller(v: &Vehicle, kind: StrategyKind, lambda: f64) -> Controller {
    let mut k = Controller::new(v.clone(), &data_dir(), kind).unwrap();
    k.lambda = lambda;
    // Other PI laws for the study of docs/controller.md: the gain as a
    // factor on the default's, the integral band as a share of λ₀ ("inf":
    // none); `CLOSED_LOOP_PI_LAMBDA0=oracle` starts each PI at the λ* of
    // its own run (`check_case`).
    let knob = |name: &str| std::env::var(name).ok().and_then(|s| s.parse::<f64>().ok());
    if let Some(f) = knob("CLOSED_LOOP_PI_GAIN") {
        k.pi.k *= f;
    }
    if let Some(b) = knob("CLOSED_LOOP_PI_BAND") {
        k.pi.integral_max = b * k.pi.lambda_0;
    }
    k
}

/// Runs a case and checks every invariant.
fn check_case(c: &Case) -> Result<(), TestCaseError> {
    let v = c.vehicle();
    let cycle = c.cycle.cycle();
    let plant = Plant::new(v.clone(), &data_dir()).unwrap();
    let mut k = controller(&v, c.kind, c.lambda);
    let target = k.soe_target(v.soe_0, cycle.sample(cycle.t_end()).v);
    if c.kind == StrategyKind::EcmsPi
        && std::env::var("CLOSED_LOOP_PI_LAMBDA0").as_deref() == Ok("oracle")
    {
        k.pi.lambda_0 = lambda_star(&v, &cycle, target, k.pi.lambda_min, k.pi.lambda_max);
    }
    let o = closed_loop(plant, k, &cycle, true).map_err(TestCaseError::fail)?;
    // (The controller's fallback for the most delivery is a grid too: a
    // margin of 1 % of what the vehicle cannot deliver.)
    prop_assert!(
        o.e_unmet <= o.e_unmet_ref * 1.01 + 1e3,
        "unmet {} J, a dense grid at the same states {} J",
        o.e_unmet,
        o.e_unmet_ref
    );
    prop_assert!(
        (o.m_fuel_expected - o.m_fuel).abs() <= 0.01 * o.m_fuel + 1e-3,
        "fuel expected {} g, the plant's {} g",
        o.m_fuel_expected,
        o.m_fuel
    );
    prop_assert!(
        (o.e_s_expected - o.e_s).abs() <= 0.01 * o.throughput + 1.0,
        "∫P_s expected {} J, the plant's {} J (throughput {} J)",
        o.e_s_expected,
        o.e_s,
        o.throughput
    );
    prop_assert!(
        o.clamped_steps * 100 <= o.steps,
        "{} of {} steps clamped",
        o.clamped_steps,
        o.steps
    );
    // The PI's target at the end: SOE_ref less what a stop from the end
    // speed would recover (PiTuning::kinetic).
    if c.kind == StrategyKind::EcmsPi {
        // A window is named so ([`CycleChoice::cycle`]).
        let whole = matches!(c.cycle, CycleChoice::Builtin(..)) && cycle.name() != "window";
        let miss = (o.soe_end - target).abs() > 0.02;
        PI_LOOPS.add(whole, 1);
        if miss {
            report_miss(c, &v, &cycle, &o, target, whole);
        }
    }
    RUNS.fetch_add(1, Ordering::Relaxed);
    Ok(())
}

/// ECMS at a fixed `lambda` \[g/J\] on `v` over `cycle`: the end SOE.
fn ecms_end(v: &Vehicle, cycle: &Cycle, lambda: f64) -> f64 {
    let plant = Plant::new(v.clone(), &data_dir()).unwrap();
    closed_loop(
        plant,
        controller(v, StrategyKind::Ecms, lambda),
        cycle,
        false,
    )
    .map(|o| o.soe_end)
    .unwrap_or(f64::NAN)
}

/// The constant λ \[g/J\] in `[lo, hi]` whose ECMS run ends at `target`
/// (bisection on the end SOE, which rises with λ).
fn lambda_star(v: &Vehicle, cycle: &Cycle, target: f64, lo: f64, hi: f64) -> f64 {
    let (mut lo, mut hi) = (lo, hi);
    for _ in 0..30 {
        let mid = 0.5 * (lo + hi);
        if ecms_end(v, cycle, mid) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Classifies an ECMS + PI run that ended beyond 2 % of its `target` and
/// writes why to the report.
fn report_miss(c: &Case, v: &Vehicle, cycle: &Cycle, o: &Outcome, target: f64, whole: bool) {
    let pi = controller(v, c.kind, 0.0).pi;
    let (low, high) = (
        ecms_end(v, cycle, pi.lambda_min),
        ecms_end(v, cycle, pi.lambda_max),
    );
    let why = if o.e_unmet > 1e3 {
        PI_UNMET.add(whole, 1);
        format!(
            "the vehicle leaves {:.0} kJ unmet: drivability first spends the battery",
            o.e_unmet / 1e3
        )
    } else if high < target - 0.02 {
        PI_CANNOT.add(whole, 1);
        format!(
            "cannot charge enough: ECMS at λ_max = {} g/J ends at {high:.4}",
            pi.lambda_max
        )
    } else if low > target + 0.02 {
        PI_CANNOT.add(whole, 1);
        format!("cannot spend what it recovers: ECMS at λ = 0 ends at {low:.4}")
    } else {
        let star = lambda_star(v, cycle, target, pi.lambda_min, pi.lambda_max);
        let (b_lo, b_hi) = (pi.lambda_0 - pi.integral_max, pi.lambda_0 + pi.integral_max);
        if (b_lo..=b_hi).contains(&star) {
            PI_MISSES.add(whole, 1);
        } else {
            PI_BEYOND_BAND.add(whole, 1);
        }
        format!(
            "the PI misses it: ECMS at its λ bounds spans {low:.4} … {high:.4}, λ* = {star:.4e} g/J ({} its integral band {b_lo:.3e} … {b_hi:.3e})",
            if (b_lo..=b_hi).contains(&star) { "inside" } else { "outside" }
        )
    };
    if let Ok(mut r) = PI_REPORT.lock() {
        r.push(format!(
            "{:?} {:?} {:?} E_cap×{:.2}: SOE {:.4}, target {:.4}; {why}",
            c.class, c.kind, c.cycle, c.env.e_cap, o.soe_end, target
        ));
    }
}

/// A count of ECMS + PI runs: windows and random cycles, whole built-in
/// cycles.
struct Count(AtomicUsize, AtomicUsize);

impl Count {
    const fn new() -> Count {
        Count(AtomicUsize::new(0), AtomicUsize::new(0))
    }
    fn add(&self, whole: bool, n: usize) {
        if whole { &self.1 } else { &self.0 }.fetch_add(n, Ordering::Relaxed);
    }
    fn show(&self) -> String {
        let (a, b) = (
            self.0.load(Ordering::Relaxed),
            self.1.load(Ordering::Relaxed),
        );
        format!("{} ({b} on whole cycles)", a + b)
    }
}

static PI_LOOPS: Count = Count::new();
static PI_UNMET: Count = Count::new();
static PI_CANNOT: Count = Count::new();
static PI_MISSES: Count = Count::new();
static PI_BEYOND_BAND: Count = Count::new();

static RUNS: AtomicUsize = AtomicUsize::new(0);
/// A line per ECMS + PI run beyond 2 % of its target: which, and why.
static PI_REPORT: std::sync::Mutex<Vec<String>> = std::sync::Mutex::new(Vec::new());

/// Closed loops per test run (`PROPTEST_CASES` overrides).
const CASES: u32 = 2000;
/// The random cases' seed (`PROPTEST_RNG_SEED` overrides).
const SEED: u64 = 0x2026_1218;

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "2000 closed loops: run in release by tests/run.sh"
)]
fn closed_loops_keep_their_invariants_over_the_parameter_space() {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(CASES);
    // A fixed seed, so that every run of the test command checks the same
    // loops (`PROPTEST_RNG_SEED` draws others).
    let seed = std::env::var("PROPTEST_RNG_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(SEED);
    let config = Config {
        cases,
        rng_seed: RngSeed::Fixed(seed),
        failure_persistence: Some(Box::new(FileFailurePersistence::WithSource("regressions"))),
        ..Config::default()
    };
    proptest!(config, |(c in case())| {
        check_case(&c)?;
    });
    // The runs that end beyond 2 % of their target, and why, in a file.
    let report = PI_REPORT.lock().map(|r| r.join("\n")).unwrap_or_default();
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/closed_loop_pi.txt");
    let written = std::fs::write(&path, report + "\n").is_ok();
    eprintln!(
        "closed loops: {} run, {} of them ECMS + PI; beyond 2 % of the target: {} leave demand unmet, {} where ECMS at the PI's λ bounds cannot reach it, {} where it can with λ* inside the PI's integral band, {} with λ* outside it{}",
        RUNS.load(Ordering::Relaxed),
        PI_LOOPS.show(),
        PI_UNMET.show(),
        PI_CANNOT.show(),
        PI_MISSES.show(),
        PI_BEYOND_BAND.show(),
        if written { format!(" (each, and why: {})", path.display()) } else { String::new() }
    );
}
