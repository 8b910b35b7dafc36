//! The quasi-static limit (issue 18, item 5; thesis 2.2 against 2.1):
//! with the dynamics made stiff — a rigid drive shaft, little tire slip,
//! massless wheels and gearbox, lossless gears, quick engines and machines,
//! instant shifts, and a driver whose feed-forward is the reference's own
//! acceleration — every forward plant burns what the quasi-static plant
//! burns, under fixed setpoints and in closed loop with every strategy on
//! the NEDC; with the full dynamics the difference is measured and taken
//! apart term by term of the plants' common ledger.
//!
//! The stiff parameter sets live here, one per class ([`Stiff`]); only
//! these tests use them.

use super::chassis::ChassisParams;
use super::conventional::PowertrainParams;
use super::driver::DriverParams;
use super::forward::{ForwardPlant, Totals};
use super::parallel::IsgParams;
use super::parallel_plant::ForwardParallel;
use super::plant::ForwardConventional;
use super::power_split::PowerSplitParams;
use super::power_split_plant::ForwardPowerSplit;
use super::series::SeriesParams;
use super::series_plant::ForwardSeries;
use crate::cycle::{BuiltinCycle, Cycle};
use crate::engine::EngineMap;
use crate::ledger::Ledger;
use crate::plant::{Plant, Setpoints};
use crate::strategy::{Controller, Measurement, StrategyKind, LAMBDA_0};
use crate::testing::data_dir;
use crate::vehicle::{Vehicle, VehicleClass};

/// The stiff chassis of every class: wheels and the shaft's input nearly
/// massless, the drive shafts ten times stiffer, the tire five times
/// stiffer in slip on a quarter of its relaxation length (stiffer still
/// and the midpoint rule rings on the modes: a tenfold tire and shaft
/// loss, the fuel unchanged).
fn stiff_chassis() -> ChassisParams {
    let mut c = ChassisParams {
        j_w: 1e-3,
        j_r: 1e-3,
        j_t: 1e-4,
        k_s: 1e5,
        d_s: 20.0,
        ..ChassisParams::default()
    };
    c.tire.b *= 5.0;
    c.tire.sigma = 0.05;
    c
}

/// The stiff driver of every class: the feed-forward reads the reference
/// 10 ms ahead (its own acceleration), launches in 50 ms, shifts in 10 ms.
/// The feedback keeps the default gains: with the feed-forward ideal it
/// only mops up, and five times the gains (`k_p = 10 /s`, `k_i = 25 /s²`)
/// make the speed error flip the driver between traction and braking from
/// one sub-step to the next at the cruises, where the parallel HEV's ISG,
/// giving way to the driver's torque, then motors against its setpoint
/// (98 kJ of charge short on the NEDC).
fn stiff_driver() -> DriverParams {
    DriverParams {
        t_preview: 0.01,
        t_launch: 0.05,
        t_shift: 0.01,
        t_engage: 0.01,
        ..DriverParams::default()
    }
}

/// The conventional drive train made stiff (the parallel HEV's too): the
/// stiff chassis and driver, the gearbox's input massless, lossless gears,
/// `T_e = 10 ms`, launch at idle. The crankshaft keeps its inertia: a
/// massless one under the idle-speed control is a mode far stiffer than
/// the sub-step, which the midpoint rule keeps bounded but not damped (it
/// rings, and burns 29 % more).
fn stiff() -> (ChassisParams, PowertrainParams, DriverParams) {
    let p = PowertrainParams {
        j_g: 1e-4,
        t_e: 0.01,
        eta_g: [1.0; 5],
        eta_fd: 1.0,
        c_spin: 0.0,
        launch_factor: 1.0,
        ..PowertrainParams::default()
    };
    (stiff_chassis(), p, stiff_driver())
}

/// A forward plant with its stiff parameter set.
trait Stiff: ForwardPlant {
    /// The class the plant models.
    const CLASS: VehicleClass;

    /// The plant of `v` (engine map `map`) with its dynamics made stiff.
    fn stiff(v: Vehicle, map: EngineMap) -> Self;
}

impl Stiff for ForwardConventional {
    const CLASS: VehicleClass = VehicleClass::Conventional;

    fn stiff(v: Vehicle, map: EngineMap) -> Self {
        let (c, p, d) = stiff();
        ForwardConventional::with_dynamics(v, map, c, p, d).unwrap()
    }
}

impl Stiff for ForwardSeries {
    const CLASS: VehicleClass = VehicleClass::SeriesHev;

    /// The set at a tenth of its inertias (`J_e = 0.01`, `J_gen = 0.005
    /// kg·m²`) and its speed reference ten times as quick (`α_ref = 2000
    /// rad/s²`), MG2's rotor massless, `T_e = 10 ms`, `T_m = 5 ms`. With
    /// the set's default inertias and reference each start spins 0.15
    /// kg·m² up to the operating speed over a second from the battery
    /// (ECMS + PI starts it 106 times on the NEDC, 742 kJ short of what the
    /// controller expects); the speed loop's gains scale with the inertia,
    /// so the set does not ring.
    fn stiff(v: Vehicle, map: EngineMap) -> Self {
        let p = SeriesParams {
            j_e: 0.01,
            j_gen: 0.005,
            j_m: 1e-4,
            t_e: 0.01,
            t_m: 0.005,
            alpha_ref: 2000.0,
            ..SeriesParams::default()
        };
        ForwardSeries::with_params(v, map, stiff_chassis(), p, stiff_driver()).unwrap()
    }
}

impl Stiff for ForwardPowerSplit {
    const CLASS: VehicleClass = VehicleClass::PowerSplitHev;

    /// The carrier at a tenth of its inertia (`J_c = 0.011`), the sun and
    /// MG1 at a thirtieth (`J_1 = 0.001 kg·m²`), the engine-speed
    /// reference ten times as quick (`α_ref = 2000 rad/s²`), `T_e = 10
    /// ms`, `T_1 = T_2 = 5 ms`. With the default `J_c`, `J_1` every start
    /// and every change of the operating point spins them through MG1 and
    /// the battery (ECMS + PI 25 % over, 6.1 % with them reduced); at a
    /// hundredth the engine-speed loop rings (+61 %), as the conventional
    /// crankshaft does; MG2's ring keeps its inertia (massless, the shaft
    /// rings: 11 kJ of shaft loss instead of 0.1 kJ).
    fn stiff(v: Vehicle, map: EngineMap) -> Self {
        let p = PowerSplitParams {
            j_c: 0.011,
            j_1: 0.001,
            alpha_ref: 2000.0,
            t_e: 0.01,
            t_1: 0.005,
            t_2: 0.005,
            ..PowerSplitParams::default()
        };
        ForwardPowerSplit::with_params(v, map, stiff_chassis(), p, stiff_driver()).unwrap()
    }
}

impl Stiff for ForwardParallel {
    const CLASS: VehicleClass = VehicleClass::ParallelHev;

    /// The conventional stiff drive train, the ISG's torque at `T_isg =
    /// 5 ms`; its rotor keeps its inertia (on the crank, as the engine's).
    fn stiff(v: Vehicle, map: EngineMap) -> Self {
        let (c, p, d) = stiff();
        let i = IsgParams {
            t_isg: 0.005,
            ..IsgParams::default()
        };
        ForwardParallel::with_params(v, map, c, p, i, d).unwrap()
    }
}

#[test]
fn the_stiff_conventional_plant_burns_what_the_quasi_static_plant_burns() {
    let data = data_dir();
    let v = Vehicle::builtin(VehicleClass::Conventional, &data).unwrap();
    let map = EngineMap::saturn_1_9(&data)
        .unwrap()
        .scaled_to_power(v.engine.p_max);
    let cycle = Cycle::builtin(BuiltinCycle::Nedc, &data.join("cycles")).unwrap();
    let sp = Setpoints {
        engine_on: true,
        p_em1: 600.0,
        p_em2: 0.0,
        p_l: v.loads.p_l,
    };
    let (c, p, d) = stiff();
    let mut f = ForwardConventional::with_dynamics(v.clone(), map, c, p, d).unwrap();
    let reference = |t: f64| {
        let s = cycle.sample(t);
        (s.v, s.alpha, s.gear)
    };
    let h = 1.0;
    let n = (cycle.t_end() / h).round() as usize;
    for _ in 0..n {
        f.step(h, &reference, &sp);
    }
    let mut q = Plant::new(v, &data).unwrap();
    let mut segs = Vec::new();
    for k in 0..n {
        let t0 = k as f64 * h;
        cycle.segments_into(t0, t0 + h, &mut segs);
        q.step(&segs, &sp);
    }
    let (m_dyn, m_qs) = (f.ledger().m_fuel, q.ledger.m_fuel);
    let l = f.ledger();
    eprintln!(
        "stiff conventional, NEDC, P_g = 600 W: forward {m_dyn:.2} g, quasi-static {m_qs:.2} g ({:+.2} %); clutch {:.0} J, tire {:.0} J, shaft {:.0} J, gear {:.0} J, brake {:.0} J vs {:.0} J, engine work {:.0} J vs {:.0} J",
        100.0 * (m_dyn / m_qs - 1.0),
        l.e_clutch, l.e_tire, l.e_shaft, l.e_gear, l.e_brake, q.ledger.e_brake, l.w_e, q.ledger.w_m
    );
    assert!((m_dyn / m_qs - 1.0).abs() < 0.02, "{m_dyn} g vs {m_qs} g");
    // Stiff indeed: the tire and the shaft take little.
    assert!(l.e_tire + l.e_shaft < 0.005 * l.w_e, "{l:?}");
}

/// The terms of a run's ledger \[J\] (fuel in g), the forward plants' and
/// the quasi-static plant's alike (the quasi-static plant has no gear,
/// shaft or tire loss; the forward battery's polarisation energy counts
/// with its losses).
#[derive(Clone, Copy, Debug, Default)]
struct Terms {
    m_fuel: f64,
    e_fuel: f64,
    w_m: f64,
    clutch: f64,
    gear: f64,
    shaft: f64,
    tire: f64,
    machine: f64,
    battery: f64,
    de_s: f64,
    loads: f64,
    inertia: f64,
    aero: f64,
    roll: f64,
    slope: f64,
    brake: f64,
    unmet: f64,
}

impl Terms {
    fn of_forward(t: &Totals) -> Terms {
        Terms {
            m_fuel: t.m_fuel,
            e_fuel: t.e_fuel,
            w_m: t.w_m,
            clutch: t.e_clutch_loss,
            gear: t.e_gear_loss,
            shaft: t.e_shaft_loss,
            tire: t.e_tire_loss,
            machine: t.e_machine_loss,
            battery: t.e_battery_loss + t.de_cap,
            de_s: t.de_s,
            loads: t.e_loads,
            inertia: t.e_inertia,
            aero: t.e_aero,
            roll: t.e_roll,
            slope: t.e_slope,
            brake: t.e_brake,
            unmet: t.e_unmet,
        }
    }

    fn of_quasi_static(l: &Ledger) -> Terms {
        Terms {
            m_fuel: l.m_fuel,
            e_fuel: l.e_fuel,
            w_m: l.w_m,
            clutch: l.e_clutch_loss,
            machine: l.e_machine_loss,
            battery: l.e_battery_loss,
            de_s: l.de_s,
            loads: l.e_loads,
            inertia: l.e_inertia,
            aero: l.e_aero,
            roll: l.e_roll,
            slope: l.e_slope,
            brake: l.e_brake,
            unmet: l.e_unmet,
            ..Terms::default()
        }
    }

    /// Where the engine's work went, less the engine's work \[J\]: 0 where
    /// the ledger closes.
    fn balance(&self) -> f64 {
        self.clutch
            + self.gear
            + self.shaft
            + self.tire
            + self.machine
            + self.battery
            + self.de_s
            + self.loads
            + self.inertia
            + self.aero
            + self.roll
            + self.slope
            + self.brake
            - self.unmet
            - self.w_m
    }

    /// The rest of the wheel's and the bus' terms \[J\]: drag, rolling,
    /// slope, kinetic energy left, loads, less the unmet demand (what the
    /// driver's following and the loads' supply change).
    fn rest(&self) -> f64 {
        self.aero + self.roll + self.slope + self.inertia + self.loads - self.unmet
    }
}

/// What a closed-loop (or replayed) run gave.
#[derive(Clone, Debug)]
struct Run {
    terms: Terms,
    soe_end: f64,
    /// Engine starts.
    starts: usize,
    /// The fuel the controller expected of its decisions \[g\].
    expected: f64,
    /// The setpoints of each step.
    setpoints: Vec<Setpoints>,
}

impl Run {
    /// This run's fuel at `q`'s end SOE \[g\]: the difference of the
    /// battery's chemical energy charged at the controllers' nominal
    /// incremental fuel cost `λ_0 = 7·10⁻⁵ g/J`.
    fn fuel_at_end_soe_of(&self, q: &Run) -> f64 {
        self.terms.m_fuel + LAMBDA_0 * (q.terms.de_s - self.terms.de_s)
    }

    /// The relative gap of this run's fuel at `q`'s end SOE to `q`'s \[-\].
    fn gap(&self, q: &Run) -> f64 {
        self.fuel_at_end_soe_of(q) / q.terms.m_fuel - 1.0
    }
}

fn nedc() -> Cycle {
    Cycle::builtin(BuiltinCycle::Nedc, &data_dir().join("cycles")).unwrap()
}

/// The vehicle of `class` and its engine map.
fn parts(class: VehicleClass) -> (Vehicle, EngineMap) {
    let data = data_dir();
    let v = Vehicle::builtin(class, &data).unwrap();
    let map = EngineMap::saturn_1_9(&data)
        .unwrap()
        .scaled_to_power(v.engine.p_max);
    (v, map)
}

/// Steps of `h` \[s\] over `c`.
fn steps(c: &Cycle, h: f64) -> usize {
    (c.t_end() / h).round() as usize
}

/// Runs the forward plant `p` over `c` in steps of `h` \[s\]: each step's
/// setpoints from `decide(t, measurement)`, the measurement as the
/// dynamic plant FMU writes it (`driver_demand` for the coming step, the
/// measured speed and SOE, the base loads); `after(t, measurement)` once
/// the step is taken.
fn forward_loop<P: ForwardPlant>(
    mut p: P,
    c: &Cycle,
    h: f64,
    mut decide: impl FnMut(&Measurement) -> (Setpoints, f64),
    mut after: impl FnMut(&Measurement),
) -> Run {
    let p_l = p.vehicle().loads.p_l;
    let gears = c.has_gear_schedule();
    let reference = |t: f64| {
        let s = c.sample(t);
        (s.v, s.alpha, if gears { s.gear } else { -1 })
    };
    let (mut starts, mut was_on, mut expected) = (0, p.engine_running(), 0.0);
    let mut setpoints = Vec::with_capacity(steps(c, h));
    for k in 0..steps(c, h) {
        let t = k as f64 * h;
        let (v_ref, alpha, gear_ref) = reference(t);
        let (v_end, _, _) = reference(t + h);
        let (p_d, w_d, gear) = p.driver_demand(h, (v_ref, v_end), alpha, gear_ref);
        let x = p.measured();
        let m = Measurement {
            t,
            v: x.v,
            p_d,
            w_d,
            gear,
            p_l,
            soe: x.soe,
        };
        let (sp, fuel_rate) = decide(&m);
        expected += fuel_rate * h;
        p.advance(h, &reference, &sp);
        after(&m);
        let on = p.engine_running();
        starts += usize::from(on && !was_on);
        was_on = on;
        setpoints.push(sp);
    }
    let t = p.totals();
    let terms = Terms::of_forward(&t);
    assert!(
        t.residual.abs() < 1e-4 && terms.balance().abs() < 1e-4 * t.e_fuel,
        "residual {}, balance {} J",
        t.residual,
        terms.balance()
    );
    Run {
        terms,
        soe_end: p.measured().soe,
        starts,
        expected,
        setpoints,
    }
}

/// The controller of `kind` deciding each step of `p` on `c` (SOE
/// reference the vehicle's `soe_0`), in the co-simulation's order.
fn forward_run<P: ForwardPlant>(p: P, kind: StrategyKind, c: &Cycle, h: f64) -> Run {
    let v = p.vehicle().clone();
    let ctl = std::cell::RefCell::new(Controller::new(v.clone(), &data_dir(), kind).unwrap());
    forward_loop(
        p,
        c,
        h,
        |m| {
            let d = ctl.borrow_mut().decide(m, v.soe_0, h);
            (d.setpoints, d.fuel_rate)
        },
        |m| ctl.borrow_mut().advance(m, v.soe_0, h),
    )
}

/// The quasi-static run's setpoints replayed on the forward plant `p`.
fn forward_replay<P: ForwardPlant>(p: P, q: &Run, c: &Cycle, h: f64) -> Run {
    let mut k = 0;
    forward_loop(
        p,
        c,
        h,
        |_| {
            k += 1;
            (q.setpoints[k - 1], 0.0)
        },
        |_| {},
    )
}

/// The controller of `kind` on the quasi-static plant of `v`, as the
/// quasi-static plant FMU runs it (`sim::run`'s order; the measured speed
/// is the cycle's).
fn quasi_static_run(v: &Vehicle, kind: StrategyKind, c: &Cycle, h: f64) -> Run {
    let mut q = Plant::new(v.clone(), &data_dir()).unwrap();
    q.auto_gear = !c.has_gear_schedule();
    let mut ctl = Controller::new(v.clone(), &data_dir(), kind).unwrap();
    let mut segs = Vec::new();
    let (mut starts, mut was_on, mut expected) = (0, true, 0.0);
    let mut setpoints = Vec::with_capacity(steps(c, h));
    for k in 0..steps(c, h) {
        let t = k as f64 * h;
        c.segments_into(t, t + h, &mut segs);
        let preview = q.preview(&segs);
        let m = Measurement::of(&q, c, t, &preview);
        let d = ctl.decide(&m, v.soe_0, h);
        let r = q.step(&segs, &d.setpoints);
        ctl.advance(&m, v.soe_0, h);
        expected += d.fuel_rate * h;
        starts += usize::from(r.engine_on && !was_on);
        was_on = r.engine_on;
        setpoints.push(d.setpoints);
    }
    assert!(q.ledger.relative_residual() < 1e-9);
    Run {
        terms: Terms::of_quasi_static(&q.ledger),
        soe_end: q.soe(),
        starts,
        expected,
        setpoints,
    }
}

/// The strategies compared: baseline, ECMS at the default `λ_0` and ECMS
/// with the PI estimate of λ.
const KINDS: [StrategyKind; 3] = [
    StrategyKind::Baseline,
    StrategyKind::Ecms,
    StrategyKind::EcmsPi,
];

/// Prints run `f` against the quasi-static run `q` with the differences of
/// the ledger's terms \[kJ\]; the fuel's ratio is the engine work's times
/// the inverse ratio of the mean efficiencies `η̄ = W_m/E_fuel`
/// (`m_f/m_q = (W_f/W_q)·(η̄_q/η̄_f)`, printed as "work" and
/// "efficiency").
fn report(class: VehicleClass, kind: StrategyKind, what: &str, f: &Run, q: &Run) {
    let (a, b) = (&f.terms, &q.terms);
    let d = |x: f64, y: f64| (x - y) / 1e3;
    let (eta_a, eta_b) = (a.w_m / a.e_fuel, b.w_m / b.e_fuel);
    eprintln!(
        "limit {class:?} {kind:?} {what}: fuel {:.2} g, at the quasi-static end SOE {:.2} g, quasi-static {:.2} g \
         (gap {:+.2} %; fuel ratio: work {:+.2} %, efficiency {:+.2} %); SOE {:.4} / {:.4}; starts {} / {}; controller expected {:.2} g / \
         {:.2} g; Δ kJ: engine work {:+.0} = gear {:+.0} + clutch {:+.0} + tire {:+.1} + shaft {:+.1} + brake {:+.0} + \
         machines {:+.0} + battery {:+.0} + ΔE_s {:+.0} + rest {:+.1} (aero {:+.1}, roll {:+.1}, inertia {:+.1}, loads \
         {:+.1}, unmet {:+.1}); battery losses {:.0} / {:.0} kJ",
        a.m_fuel,
        f.fuel_at_end_soe_of(q),
        b.m_fuel,
        100.0 * f.gap(q),
        100.0 * (a.w_m / b.w_m - 1.0),
        100.0 * (eta_b / eta_a - 1.0),
        f.soe_end,
        q.soe_end,
        f.starts,
        q.starts,
        f.expected,
        q.expected,
        d(a.w_m, b.w_m),
        d(a.gear, b.gear),
        d(a.clutch, b.clutch),
        d(a.tire, b.tire),
        d(a.shaft, b.shaft),
        d(a.brake, b.brake),
        d(a.machine, b.machine),
        d(a.battery, b.battery),
        d(a.de_s, b.de_s),
        d(a.rest(), b.rest()),
        d(a.aero, b.aero),
        d(a.roll, b.roll),
        d(a.inertia, b.inertia),
        d(a.loads, b.loads),
        d(a.unmet, b.unmet),
        a.battery / 1e3,
        b.battery / 1e3,
    );
}

/// The runs of one strategy: quasi-static, stiff forward in closed loop,
/// the quasi-static setpoints replayed on the stiff plant, full forward
/// in closed loop.
struct Limit {
    kind: StrategyKind,
    quasi_static: Run,
    stiff: Run,
    replayed: Run,
    full: Run,
}

/// Every strategy of [`KINDS`] on class `P` on the NEDC at 1 s steps,
/// printed.
fn limits<P: Stiff>() -> Vec<Limit> {
    let (v, map) = parts(P::CLASS);
    let c = nedc();
    let h = 1.0;
    KINDS
        .iter()
        .map(|&kind| {
            let q = quasi_static_run(&v, kind, &c, h);
            let s = forward_run(P::stiff(v.clone(), map.clone()), kind, &c, h);
            let r = forward_replay(P::stiff(v.clone(), map.clone()), &q, &c, h);
            let f = forward_run(P::build(v.clone(), map.clone()).unwrap(), kind, &c, h);
            report(P::CLASS, kind, "stiff", &s, &q);
            report(P::CLASS, kind, "stiff, replayed", &r, &q);
            report(P::CLASS, kind, "full", &f, &q);
            Limit {
                kind,
                quasi_static: q,
                stiff: s,
                replayed: r,
                full: f,
            }
        })
        .collect()
}

/// The gap allowed between the stiff forward plant's fuel (at the
/// quasi-static run's end SOE) and the quasi-static plant's \[-\].
const STIFF_GAP: f64 = 0.02;

/// Checks the runs of `class`: the stiff plant stiff indeed (tire and
/// shaft below 0.5 % of the engine's work) and within [`STIFF_GAP`] in
/// closed loop, and replaying the baseline's setpoints, except where a
/// cause outside the dynamics is measured (below); the full dynamics cost
/// fuel over the stiff ones, the gearbox's loss most of it where there is
/// one.
fn check(class: VehicleClass, runs: &[Limit]) {
    for l in runs {
        let (q, s, f) = (&l.quasi_static, &l.stiff, &l.full);
        let (gs, gf) = (s.gap(q), f.gap(q));
        let what = format!("{class:?} {:?}", l.kind);
        let st = &s.terms;
        assert!(st.tire + st.shaft < 0.005 * st.w_m, "{what}: {st:?}");
        assert!(gf > gs, "{what}: full {gf}, stiff {gs}");
        match (class, l.kind) {
            // Fixed λ drains the battery to its floor in both runs, where
            // the quasi-static battery loses far more than the NiMH
            // circuit: the gap is the battery models', not the dynamics'.
            (VehicleClass::SeriesHev, StrategyKind::Ecms) => {
                assert!(s.soe_end < 0.1 && q.soe_end < 0.1, "{what}");
                let less_work = q.terms.w_m - st.w_m;
                let less_battery_loss = q.terms.battery - st.battery;
                assert!(
                    less_work > 0.0 && less_battery_loss > 0.7 * less_work,
                    "{what}: {less_work} J, {less_battery_loss} J"
                );
            }
            _ => assert!(gs.abs() < STIFF_GAP, "{what}: {gs}"),
        }
        if l.kind == StrategyKind::Baseline {
            let gr = l.replayed.gap(q);
            assert!(gr.abs() < STIFF_GAP, "{what} replayed: {gr}");
        }
        if matches!(
            class,
            VehicleClass::Conventional | VehicleClass::ParallelHev
        ) {
            let more_work = f.terms.w_m - q.terms.w_m;
            assert!(f.terms.gear > 0.5 * more_work, "{what}: {:?}", f.terms);
        }
    }
}

#[test]
fn the_stiff_conventional_vehicle_burns_as_the_quasi_static_one_under_every_strategy() {
    check(VehicleClass::Conventional, &limits::<ForwardConventional>());
}

#[test]
fn the_stiff_series_hev_burns_as_the_quasi_static_one_under_every_strategy() {
    check(VehicleClass::SeriesHev, &limits::<ForwardSeries>());
}

#[test]
fn the_stiff_power_split_hev_burns_as_the_quasi_static_one_under_every_strategy() {
    check(VehicleClass::PowerSplitHev, &limits::<ForwardPowerSplit>());
}

#[test]
fn the_stiff_parallel_hev_burns_as_the_quasi_static_one_under_every_strategy() {
    check(VehicleClass::ParallelHev, &limits::<ForwardParallel>());
}
