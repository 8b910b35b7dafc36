use super::battery::ImpedanceBattery;
use super::chassis::{idx, ChassisParams};
use super::driver::DriverParams;
use super::power_split::{PowerSplitParams, W_E};
use super::power_split_plant::ForwardPowerSplit;
use crate::cycle::{BuiltinCycle, Cycle};
use crate::engine::EngineMap;
use crate::plant::{Plant, Setpoints};
use crate::strategy::{Controller, Measurement, StrategyKind};
use crate::testing::{data_dir, Rng};
use crate::vehicle::{Vehicle, VehicleClass};

/// The power-split HEV and its engine map.
fn parts() -> (Vehicle, EngineMap) {
    let data = data_dir();
    let v = Vehicle::builtin(VehicleClass::PowerSplitHev, &data).unwrap();
    let map = EngineMap::saturn_1_9(&data)
        .unwrap()
        .scaled_to_power(v.engine.p_max);
    (v, map)
}

fn cycle(which: BuiltinCycle) -> Cycle {
    Cycle::builtin(which, &data_dir().join("cycles")).unwrap()
}

/// The CPU time of this thread \[s\] (Linux' `schedstat`; 0 elsewhere):
/// the run's own cost on a shared machine.
fn cpu_time() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or(0.0, |ns| ns * 1e-9)
}

/// The largest excursion beyond the regulation's band (±2 km/h around
/// the reference within ±1 s) at `t` for speed `v` \[m/s\].
fn excursion(c: &Cycle, scale: f64, t: f64, v: f64) -> f64 {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for j in -10..=10 {
        let s = scale * c.sample(t + 0.1 * j as f64).v;
        lo = lo.min(s);
        hi = hi.max(s);
    }
    (lo - 2.0 / 3.6 - v).max(v - hi - 2.0 / 3.6).max(0.0)
}

/// Runs the plant on `c` (speeds scaled by `scale`) up to `t_end` \[s\] in steps of `h` with
/// the S/P controller of `kind` deciding in process on the plant's
/// measurements; returns the setpoints and the worst excursion \[m/s\].
fn run(
    p: &mut ForwardPowerSplit,
    c: &Cycle,
    scale: f64,
    t_end: f64,
    h: f64,
    kind: StrategyKind,
) -> (Vec<Setpoints>, f64) {
    let reference = |t: f64| {
        let s = c.sample(t);
        (scale * s.v, s.alpha, 1)
    };
    let mut ctl = Controller::new(p.vehicle.clone(), &data_dir(), kind).unwrap();
    let n = (t_end / h).round() as usize;
    let (mut sps, mut worst) = (Vec::with_capacity(n), 0.0_f64);
    for _ in 0..n {
        let t = p.car.t;
        let (v_end, alpha, _) = reference(t + h);
        let (p_d, w_d) = p.demand(h, (reference(t).0, v_end), alpha);
        let m = Measurement {
            t,
            v: p.car.x[idx::V],
            p_d,
            w_d,
            gear: 1,
            p_l: p.vehicle.loads.p_l,
            soe: p.soe(),
        };
        let d = ctl.decide(&m, p.vehicle.soe_0, h);
        let sp = d.setpoints;
        p.step(h, &reference, &sp);
        ctl.advance(&Measurement { soe: p.soe(), ..m }, p.vehicle.soe_0, h);
        let b = &p.vehicle.battery;
        assert!(
            p.soe() >= b.soe_min && p.soe() <= b.soe_max,
            "SOE {}",
            p.soe()
        );
        assert!(p.car.x.iter().all(|x| x.is_finite()), "{:?}", p.car.x);
        worst = worst.max(excursion(c, scale, p.car.t, p.car.x[idx::V]));
        sps.push(sp);
    }
    (sps, worst)
}

/// The quasi-static S/P plant on `c` in steps of `h` under `sps`.
fn quasi_static(v: &Vehicle, c: &Cycle, h: f64, sps: &[Setpoints]) -> Plant {
    let mut q = Plant::new(v.clone(), &data_dir()).unwrap();
    let mut segs = Vec::new();
    for (k, sp) in sps.iter().enumerate() {
        let t0 = k as f64 * h;
        c.segments_into(t0, t0 + h, &mut segs);
        let d = q.demand_of(&segs);
        q.step_over(&d, sp);
    }
    q
}

/// Runs `kind` on `which`, prints the comparison with the quasi-static
/// plant, and checks band, ledger and SOE.
fn drive(which: BuiltinCycle, kind: StrategyKind) -> (ForwardPowerSplit, Plant, f64) {
    let (v, map) = parts();
    let c = cycle(which);
    let h = 1.0;
    let mut p = ForwardPowerSplit::new(v.clone(), map).unwrap();
    let soe_0 = p.soe();
    let (clock, cpu) = (std::time::Instant::now(), cpu_time());
    let (sps, worst) = run(&mut p, &c, 1.0, c.t_end(), h, kind);
    let secs = clock.elapsed().as_secs_f64();
    let cpu = cpu_time() - cpu;
    let q = quasi_static(&v, &c, h, &sps);
    let (l, b) = (*p.ledger(), p.bus.battery_ledger);
    let starts = sps
        .windows(2)
        .filter(|w| w[1].engine_on && !w[0].engine_on)
        .count();
    eprintln!("  {starts} engine starts");
    let res = p.relative_residual();
    let (fq, sq) = (q.ledger.m_fuel, q.soe());
    // The battery energy left differs: count it at the quasi-static run's
    // mean fuel per joule of engine work, through MG1 and the battery.
    let mg1 = v.machine1.as_ref().unwrap();
    let per_joule = fq / q.ledger.w_m / (mg1.eta_gm * v.battery.eta_plus);
    let corrected = l.m_fuel + (sq - p.soe()) * v.battery.e_cap * per_joule;
    let ql = &q.ledger;
    eprintln!(
        "  at the quasi-static end SOE: {corrected:.2} g ({:+.2} %); battery energy {:+.0} kJ against the \
         quasi-static; losses against it: machines {:+.0} kJ, battery {:+.0} kJ, brakes {:+.0} kJ, \
         tire {:.0} kJ; engine work {:+.0} kJ; quasi-static clamps {}",
        100.0 * (corrected / fq - 1.0),
        (p.soe() - sq) * v.battery.e_cap / 1e3,
        (l.e_mg1_loss + l.e_mg2_loss - ql.e_machine_loss) / 1e3,
        (b.ohmic + b.polarisation + b.coulombic - ql.e_battery_loss) / 1e3,
        (l.e_brake - ql.e_brake) / 1e3,
        l.e_tire / 1e3,
        (l.w_e - ql.w_m) / 1e3,
        q.clamp_count
    );
    eprintln!(
        "power-split {which:?} {kind:?}: {secs:.3} s wall, {cpu:.3} s on the CPU; fuel {:.2} g (quasi-static {fq:.2} g, {:+.2} %), \
         SOE {soe_0:.4} → {:.4} (quasi-static {sq:.4}); worst excursion {worst:.3} m/s; residual {res:.2e} of \
         {:.3e} J; engine work {:.0} kJ ({:.0} kJ), MG1 loss {:.0} kJ, MG2 loss {:.0} kJ (machines {:.0} kJ), \
         battery losses {:.0} kJ ({:.0} kJ), brake {:.0} kJ ({:.0} kJ), tire {:.0} kJ, shaft {:.1} kJ, \
         carrier stops {:.1} kJ; clamps {}, MG2 limited {}, dumped {:.1} J, deficit {:.1} J, loads short {:.2e} J",
        l.m_fuel,
        100.0 * (l.m_fuel / fq - 1.0),
        p.soe(),
        l.e_fuel,
        l.w_e / 1e3,
        q.ledger.w_m / 1e3,
        l.e_mg1_loss / 1e3,
        l.e_mg2_loss / 1e3,
        q.ledger.e_machine_loss / 1e3,
        (b.ohmic + b.polarisation + b.coulombic) / 1e3,
        q.ledger.e_battery_loss / 1e3,
        l.e_brake / 1e3,
        q.ledger.e_brake / 1e3,
        l.e_tire / 1e3,
        l.e_shaft / 1e3,
        l.e_set_stop / 1e3,
        p.clamp_count,
        p.mg2_limited_count,
        p.bus.e_dumped,
        p.bus.e_bus_deficit,
        p.bus.e_unmet_load,
    );
    assert!(worst <= 0.0, "{which:?}: left the band by {worst} m/s");
    assert!(res.abs() <= 1e-6, "residual {res}");
    (p, q, secs)
}

#[test]
fn the_power_split_hev_drives_the_nedc_in_the_band_and_its_ledger_closes() {
    let (p, q, _) = drive(BuiltinCycle::Nedc, StrategyKind::Baseline);
    let l = p.ledger();
    for (name, e) in [
        ("mg1", l.e_mg1_loss),
        ("mg2", l.e_mg2_loss),
        ("tire", l.e_tire),
        ("shaft", l.e_shaft),
        ("roll", l.e_roll),
        ("aero", l.e_aero),
        ("engine", l.e_engine_loss()),
    ] {
        assert!(e > 0.0, "{name} loss {e} J");
    }
    assert!(
        (l.m_fuel / q.ledger.m_fuel - 1.0).abs() < 0.1,
        "{} g vs {} g",
        l.m_fuel,
        q.ledger.m_fuel
    );
    drive(BuiltinCycle::Nedc, StrategyKind::EcmsPi);
}

#[test]
fn the_power_split_hev_drives_the_wltc_and_the_ftp75_in_the_band() {
    for which in [BuiltinCycle::Wltc3b, BuiltinCycle::Ftp75] {
        drive(which, StrategyKind::Baseline);
    }
}

#[test]
fn a_saved_power_split_state_restored_gives_the_same_run_bit_for_bit() {
    let (v, map) = parts();
    let c = cycle(BuiltinCycle::Nedc);
    let reference = |t: f64| {
        let s = c.sample(t);
        (s.v, s.alpha, 1)
    };
    let mut p = ForwardPowerSplit::new(v.clone(), map.clone()).unwrap();
    p.bus.flexible_loads = true;
    let sp = |k: usize| Setpoints {
        engine_on: (k / 20) % 2 == 1,
        p_em1: 2_000.0,
        p_em2: -3_000.0,
        p_l: 645.0,
    };
    // Into the first hill with the engine starting and stopping.
    for k in 0..47 {
        p.step(1.0, &reference, &sp(k));
    }
    let mut saved = Vec::new();
    p.visit_state(&mut |x| saved.push(*x));
    let mut fresh = ForwardPowerSplit::new(v, map).unwrap();
    let mut it = saved.iter();
    fresh.visit_state(&mut |x| *x = *it.next().unwrap());
    assert!(it.next().is_none());
    for k in 47..120 {
        let (a, b) = (
            p.step(1.0, &reference, &sp(k)),
            fresh.step(1.0, &reference, &sp(k)),
        );
        assert_eq!(a, b);
    }
    assert_eq!(p.car.x, fresh.car.x);
    assert_eq!(p.bus.battery.state(), fresh.bus.battery.state());
    assert_eq!(p.ledger().m_fuel.to_bits(), fresh.ledger().m_fuel.to_bits());
    assert!(p.ledger().e_set_stop > 0.0 && p.ledger().m_fuel > 0.0);
    assert!(p.relative_residual().abs() < 1e-9);
}

/// Random power-split drive trains inside a physical envelope (mass,
/// inertias, shaft, tire, time constants) on 200 s of random built-in
/// cycles scaled by 0.7–1.0 under the baseline controller: the ledger
/// closes and the car stays in the band.
#[test]
fn random_power_split_drive_trains_keep_the_ledger_and_the_band() {
    let (v0, map) = parts();
    let cycles = [
        BuiltinCycle::Nedc,
        BuiltinCycle::Wltc3b,
        BuiltinCycle::Ftp75,
        BuiltinCycle::Udds,
    ];
    let mut rng = Rng(0x0005_b1e7);
    for case in 0..6 {
        let mut v = v0.clone();
        v.drivetrain.m = rng.range(1000.0, 2000.0);
        let mut cp = ChassisParams {
            j_w: rng.range(1.0, 3.0),
            k_s: rng.range(5e3, 3e4),
            d_s: rng.range(10.0, 200.0),
            ..ChassisParams::default()
        };
        cp.tire.sigma = rng.range(0.1, 0.5);
        let pp = PowerSplitParams {
            j_c: rng.range(0.05, 0.25),
            j_1: rng.range(0.01, 0.06),
            j_2: rng.range(0.02, 0.1),
            t_e: rng.range(0.05, 0.3),
            t_1: rng.range(0.01, 0.03),
            t_2: rng.range(0.01, 0.03),
            ..PowerSplitParams::default()
        };
        let which = cycles[(rng.next() * cycles.len() as f64) as usize % cycles.len()];
        let scale = rng.range(0.7, 1.0);
        let c = cycle(which);
        let mut p = ForwardPowerSplit::with_params(v, map.clone(), cp, pp, DriverParams::default())
            .unwrap();
        let (_, worst) = run(&mut p, &c, scale, 200.0, 1.0, StrategyKind::Baseline);
        let l = p.ledger();
        let res = p.residual();
        let scale_e = l.e_fuel.max(p.bus.battery_ledger.e_term.abs()).max(1.0);
        eprintln!(
            "case {case}: {which:?} ×{scale:.2}, m {:.0} kg, J_c {:.3}, J_1 {:.3}, J_2 {:.3}: fuel {:.1} g, \
             worst excursion {worst:.3} m/s, residual {res:.2e} J of {scale_e:.2e} J",
            p.vehicle.drivetrain.m, pp.j_c, pp.j_1, pp.j_2, l.m_fuel
        );
        assert!(res.abs() <= 1e-6 * scale_e, "case {case}: residual {res} J");
        assert!(worst <= 0.0, "case {case}: {worst} m/s beyond the band");
        for e in [l.e_mg1_loss, l.e_mg2_loss, l.e_brake, l.e_shaft, l.e_aero] {
            assert!(e >= 0.0, "case {case}");
        }
    }
}

#[test]
fn power_split_setpoints_beyond_the_limits_are_clamped_and_counted() {
    let (v, map) = parts();
    let mut p = ForwardPowerSplit::new(v, map).unwrap();
    let reference = |t: f64| ((t - 1.0).max(0.0), 0.0, 1);
    // The measurement at rest towards 1 m/s in 1 s: the ring's speed at 0.5 m/s.
    let (p_d, w_d) = p.demand(1.0, (0.0, 1.0), 0.0);
    let d = &p.vehicle.drivetrain;
    assert!(p_d > 0.0 && (w_d - d.f_r / d.w_r * 0.5).abs() < 1e-12);
    let cases = [
        (true, 1e6, 0.0),
        (false, 5e3, 0.0),
        (true, f64::NAN, 0.0),
        (true, 1e3, -1e6),
        (true, 1e3, f64::INFINITY),
    ];
    for (k, (on, p1, p2)) in cases.into_iter().enumerate() {
        let sp = Setpoints {
            engine_on: on,
            p_em1: p1,
            p_em2: p2,
            p_l: 0.0,
        };
        let r = p.step(1.0, &reference, &sp);
        assert!(r.clamped, "case {k}");
        assert_eq!(p.clamp_count, k as u64 + 1);
        assert!(p.car.x.iter().all(|x| x.is_finite()));
    }
    assert!(p.car.x[W_E] > 0.0);
    let ok = Setpoints {
        engine_on: false,
        p_em1: 0.0,
        p_em2: 5e3,
        p_l: 0.0,
    };
    assert!(!p.step(1.0, &reference, &ok).clamped);
    assert!(p.relative_residual().abs() < 1e-9);
}

#[test]
fn power_split_results_converge_with_the_sub_step() {
    let (v, map) = parts();
    let c = cycle(BuiltinCycle::Nedc);
    let run = |h_sub: f64| {
        let mut p = ForwardPowerSplit::new(v.clone(), map.clone()).unwrap();
        p.h_sub = h_sub;
        let (_, worst) = run(&mut p, &c, 1.0, 200.0, 1.0, StrategyKind::Baseline);
        assert!(worst <= 0.0 && p.relative_residual().abs() <= 1e-6);
        (p.ledger().m_fuel, p.soe())
    };
    let (coarse, fine) = (run(0.01), run(0.0025));
    eprintln!(
        "power-split, 200 s: fuel {:.4} g at 10 ms, {:.4} g at 2.5 ms; SOE {:.5} / {:.5}",
        coarse.0, fine.0, coarse.1, fine.1
    );
    assert!((coarse.0 - fine.0).abs() <= 0.003 * fine.0);
    assert!((coarse.1 - fine.1).abs() <= 1e-3);
}

#[test]
fn the_engine_starts_idles_and_stops_at_a_standstill() {
    let (v, map) = parts();
    let mut p = ForwardPowerSplit::new(v, map).unwrap();
    let reference = |_t: f64| (0.0, 0.0, 1);
    let idle = p.car.map.omega_idle();
    let sp = |on: bool| Setpoints {
        engine_on: on,
        p_em1: 0.0,
        p_em2: 0.0,
        p_l: 0.0,
    };
    let mut t_fire = None;
    for k in 0..30 {
        let r = p.step(0.1, &reference, &sp(true));
        if t_fire.is_none() && r.fuel_rate > 0.0 {
            t_fire = Some(0.1 * (k + 1) as f64);
        }
    }
    let w = p.car.x[W_E];
    let (e_start, l_start) = (-p.bus.battery_ledger.e_term, *p.ledger());
    eprintln!(
        "start: fires at {t_fire:?} s, ω_e {w:.1} rad/s (idle {idle:.1}); the battery gave {:.2} kJ, \
         MG1 lost {:.2} kJ, {:.2} g of fuel",
        e_start / 1e3,
        l_start.e_mg1_loss / 1e3,
        l_start.m_fuel
    );
    assert!(p.car.fired && (w - idle).abs() < 0.01 * idle);
    let mut t_stop = None;
    for k in 0..30 {
        let r = p.step(0.1, &reference, &sp(false));
        assert_eq!(r.fuel_rate, 0.0);
        if t_stop.is_none() && p.car.set_held {
            t_stop = Some(0.1 * (k + 1) as f64);
        }
    }
    let l = p.ledger();
    eprintln!(
        "stop: locked after {t_stop:?} s; start and stop: the battery gave {:.2} kJ net (loads {:.2} kJ), \
         MG1 lost {:.2} kJ, the lock took {:.3} kJ",
        -p.bus.battery_ledger.e_term / 1e3,
        p.bus.e_loads / 1e3,
        l.e_mg1_loss / 1e3,
        l.e_set_stop / 1e3
    );
    assert!(p.car.set_held && p.car.x[W_E] == 0.0);
    assert!(p.relative_residual().abs() < 1e-9);
}
