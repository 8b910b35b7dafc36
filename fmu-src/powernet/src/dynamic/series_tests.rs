use super::battery::ImpedanceBattery;
use super::chassis::{idx, ChassisParams};
use super::driver::DriverParams;
use super::series::{SeriesParams, W_E};
use super::series_plant::{ForwardSeries, Settle};
use crate::cycle::{BuiltinCycle, Cycle};
use crate::engine::EngineMap;
use crate::plant::{Plant, Setpoints};
use crate::testing::{data_dir, Rng};
use crate::vehicle::{Vehicle, VehicleClass};

/// The series HEV and its engine map.
fn parts() -> (Vehicle, EngineMap) {
    let data = data_dir();
    let v = Vehicle::builtin(VehicleClass::SeriesHev, &data).unwrap();
    let map = EngineMap::saturn_1_9(&data)
        .unwrap()
        .scaled_to_power(v.engine.p_max);
    (v, map)
}

fn cycle(which: BuiltinCycle) -> Cycle {
    Cycle::builtin(which, &data_dir().join("cycles")).unwrap()
}

/// The causal rule of the tests: a thermostat on SOE (on below 0.70, off
/// above 0.78) with the set at `p_on` \[W\], and MG2 recovering all the
/// braking rule allows.
fn thermostat(on: bool, soe: f64, p_on: f64) -> Setpoints {
    let on = if on { soe < 0.78 } else { soe < 0.70 };
    Setpoints {
        engine_on: on,
        p_em1: if on { p_on } else { 0.0 },
        p_em2: 50_000.0,
        p_l: 0.0,
    }
}

/// The largest excursion beyond the regulation's band at `t` for speed
/// `v` \[m/s\] on `c` with its speed scaled by `scale`.
fn excursion(c: &Cycle, scale: f64, t: f64, v: f64) -> f64 {
    super::tests::beyond_band(&|t| scale * c.sample(t).v, t, v)
}

/// Runs the plant on `c` in steps of `h` under the thermostat, or replays
/// `given` setpoints; returns the setpoints and the worst excursion \[m/s\].
fn run(
    p: &mut ForwardSeries,
    c: &Cycle,
    h: f64,
    given: Option<&[Setpoints]>,
) -> (Vec<Setpoints>, f64) {
    let reference = |t: f64| {
        let s = c.sample(t);
        (s.v, s.alpha, 1)
    };
    let n = (c.t_end() / h).round() as usize;
    let (mut sps, mut worst, mut on) = (Vec::new(), 0.0_f64, false);
    for k in 0..n {
        let sp = match given {
            Some(g) => g[k],
            None => thermostat(on, p.soe(), 20_000.0),
        };
        on = sp.engine_on;
        p.step(h, &reference, &sp);
        let b = &p.vehicle.battery;
        assert!(
            p.soe() >= b.soe_min && p.soe() <= b.soe_max,
            "SOE {}",
            p.soe()
        );
        assert!(p.car.x.iter().all(|x| x.is_finite()), "{:?}", p.car.x);
        worst = worst.max(excursion(c, 1.0, p.car.t, p.car.x[idx::V]));
        sps.push(sp);
    }
    (sps, worst)
}

/// The quasi-static series plant on `c` in steps of `h` under the setpoints
/// `sps` of a forward run (MG2's recovery as its rule asks: the
/// powertrain's share of the step's demand), and MG2's net electric input
/// \[J\].
fn quasi_static(v: &Vehicle, c: &Cycle, h: f64, sps: &[Setpoints]) -> (Plant, f64) {
    let mut q = Plant::new(v.clone(), &data_dir()).unwrap();
    let (mut segs, mut e_mg2) = (Vec::new(), 0.0);
    for (k, sp) in sps.iter().enumerate() {
        let t0 = k as f64 * h;
        c.segments_into(t0, t0 + h, &mut segs);
        let d = q.demand_of(&segs);
        let sq = Setpoints {
            p_em2: (-q.powertrain_share(d.p_d)).max(0.0),
            ..*sp
        };
        e_mg2 -= q.step_over(&d, &sq).p_e2 * h;
    }
    (q, e_mg2)
}

#[test]
fn the_series_hev_drives_the_nedc_in_the_band_and_its_ledger_closes() {
    let (v, map) = parts();
    let c = cycle(BuiltinCycle::Nedc);
    let h = 0.5;
    let mut p = ForwardSeries::new(v.clone(), map.clone()).unwrap();
    let soe_0 = p.soe();
    let clock = std::time::Instant::now();
    let (sps, worst) = run(&mut p, &c, h, None);
    let secs = clock.elapsed().as_secs_f64();
    let l = *p.ledger();
    let res = p.relative_residual();
    let b = p.bus.battery_ledger;
    let starts = sps
        .windows(2)
        .filter(|w| w[1].engine_on && !w[0].engine_on)
        .count();
    eprintln!(
        "series NEDC: fuel {:.2} g, SOE {soe_0:.4} → {:.4}, {starts} starts, worst excursion {worst:.3} m/s, \
         residual {res:.2e} of {:.3e} J; gen loss {:.0} J, MG2 loss {:.0} J, battery ohmic {:.0} J, \
         polarisation {:.0} J, coulombic {:.0} J, brake {:.0} J, tire {:.0} J, shaft {:.0} J, set stops {:.0} J, \
         deficit {:.1} J, dumped {:.1} J, loads short {:.2e} J, clamps {}",
        l.m_fuel,
        p.soe(),
        l.e_fuel,
        l.e_gen_loss,
        l.e_mg2_loss,
        b.ohmic,
        b.polarisation,
        b.coulombic,
        l.e_brake,
        l.e_tire,
        l.e_shaft,
        l.e_set_stop,
        p.bus.e_bus_deficit,
        p.bus.e_dumped,
        p.bus.e_unmet_load,
        p.clamp_count
    );
    assert!(worst <= 0.0, "left the band by {worst} m/s");
    assert!(res.abs() <= 1e-6, "residual {res}");
    for (name, e) in [
        ("gen", l.e_gen_loss),
        ("mg2", l.e_mg2_loss),
        ("brake", l.e_brake),
        ("tire", l.e_tire),
        ("shaft", l.e_shaft),
        ("roll", l.e_roll),
        ("aero", l.e_aero),
        ("engine", l.e_engine_loss()),
    ] {
        assert!(e > 0.0, "{name} loss {e} J");
    }
    assert!(p.bus.e_unmet_load < 1e-6 * l.e_fuel && p.bus.e_bus_deficit.abs() < 1e-6 * l.e_fuel);

    // The quasi-static series plant under the same setpoints (MG2's
    // recovery as its rule asks: the powertrain's share of the demand).
    let (q, e_mg2_q) = quasi_static(&v, &c, h, &sps);
    let (fq, sq) = (q.ledger.m_fuel, q.soe());
    // The battery energy left differs: count it at the set's mean cost
    // (fuel per joule on the bus) of the quasi-static run.
    let e_cap = v.battery.e_cap;
    let bus_fuel = fq / (q.ledger.w_m * v.generator.as_ref().unwrap().eta_g);
    let corrected = l.m_fuel - (p.soe() - sq) * e_cap * bus_fuel / v.battery.eta_plus;
    eprintln!(
        "quasi-static, same setpoints: fuel {fq:.2} g, SOE {sq:.4}; dynamic {:+.2} %, SOE {:+.4}; \
         at the quasi-static end SOE: {corrected:.2} g ({:+.2} %)",
        100.0 * (l.m_fuel / fq - 1.0),
        p.soe() - sq,
        100.0 * (corrected / fq - 1.0)
    );
    let ql = &q.ledger;
    eprintln!(
        "  MG2's net electric input {:.0} kJ (quasi-static {:.0} kJ)",
        l.e_mg2_in / 1e3,
        e_mg2_q / 1e3
    );
    eprintln!(
        "  engine work {:.0} kJ (quasi-static {:.0} kJ), generator's input {:.0} kJ, output {:.0} kJ; machine losses {:.0} kJ \
         ({:.0} kJ), battery losses {:.0} kJ ({:.0} kJ), brakes {:.0} kJ ({:.0} kJ)",
        l.w_e / 1e3,
        ql.w_m / 1e3,
        l.w_gen / 1e3,
        l.e_gen_out / 1e3,
        (l.e_gen_loss + l.e_mg2_loss) / 1e3,
        ql.e_machine_loss / 1e3,
        (b.ohmic + b.polarisation + b.coulombic) / 1e3,
        ql.e_battery_loss / 1e3,
        l.e_brake / 1e3,
        ql.e_brake / 1e3
    );
    assert!(
        (l.m_fuel / fq - 1.0).abs() < 0.1,
        "{} g vs {fq} g",
        l.m_fuel
    );

    // The battery once per step at the step's mean power, same setpoints.
    let mut s = ForwardSeries::new(v, map).unwrap();
    s.settle = Settle::Step;
    let clock = std::time::Instant::now();
    let (_, worst_s) = run(&mut s, &c, h, Some(&sps));
    let secs_s = clock.elapsed().as_secs_f64();
    eprintln!("run time: {secs:.2} s per sub-step, {secs_s:.2} s per step");
    let bs = s.bus.battery_ledger;
    eprintln!(
        "battery per step: fuel {:.2} g, SOE {:.5} (per sub-step {:.5}), battery losses {:.0} J \
         (per sub-step {:.0} J), worst excursion {worst_s:.3} m/s, residual {:.2e}",
        s.ledger().m_fuel,
        s.soe(),
        p.soe(),
        bs.ohmic + bs.polarisation + bs.coulombic,
        b.ohmic + b.polarisation + b.coulombic,
        s.relative_residual()
    );
    assert!(s.relative_residual().abs() <= 1e-6);
}

#[test]
fn a_saved_series_state_restored_gives_the_same_run_bit_for_bit() {
    let (v, map) = parts();
    let c = cycle(BuiltinCycle::Nedc);
    let reference = |t: f64| {
        let s = c.sample(t);
        (s.v, s.alpha, 1)
    };
    let mut p = ForwardSeries::new(v.clone(), map.clone()).unwrap();
    p.bus.flexible_loads = true;
    let sp = |k: usize| Setpoints {
        engine_on: (k / 20) % 2 == 1,
        p_em1: 12_000.0,
        p_em2: 30_000.0,
        p_l: 645.0,
    };
    // Into the first hill with the set starting and stopping.
    for k in 0..47 {
        p.step(1.0, &reference, &sp(k));
    }
    let mut saved = Vec::new();
    p.visit_state(&mut |x| saved.push(*x));
    let mut fresh = ForwardSeries::new(v, map).unwrap();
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
    assert!(p.car.x[W_E] > 0.0 || p.ledger().e_set_stop > 0.0);
}

/// Random series drive trains inside a physical envelope (mass, inertias,
/// shaft, tire, time constants, the set's power) on 200 s of random
/// built-in cycles scaled by 0.7–1.0: the ledger closes and the car tracks.
#[test]
fn random_series_drive_trains_keep_the_ledger_and_the_track() {
    let (v0, map) = parts();
    let cycles = [
        BuiltinCycle::Nedc,
        BuiltinCycle::Wltc3b,
        BuiltinCycle::Ftp75,
        BuiltinCycle::Udds,
    ];
    let mut rng = Rng(0x005e_71e5);
    for case in 0..5 {
        let mut v = v0.clone();
        v.drivetrain.m = rng.range(1000.0, 2000.0);
        let mut cp = ChassisParams {
            j_w: rng.range(1.0, 3.0),
            k_s: rng.range(5e3, 3e4),
            d_s: rng.range(10.0, 200.0),
            ..ChassisParams::default()
        };
        cp.tire.sigma = rng.range(0.1, 0.5);
        let sp_p = SeriesParams {
            j_e: rng.range(0.05, 0.2),
            j_gen: rng.range(0.02, 0.1),
            j_m: rng.range(0.02, 0.1),
            t_e: rng.range(0.05, 0.3),
            t_m: rng.range(0.01, 0.02),
            ..SeriesParams::default()
        };
        let p_on = rng.range(5e3, 30e3);
        let which = cycles[(rng.next() * cycles.len() as f64) as usize % cycles.len()];
        let scale = rng.range(0.7, 1.0);
        let c = cycle(which);
        let mut p =
            ForwardSeries::with_params(v, map.clone(), cp, sp_p, DriverParams::default()).unwrap();
        let reference = |t: f64| {
            let s = c.sample(t);
            (scale * s.v, s.alpha, 1)
        };
        let (mut worst, mut on) = (0.0_f64, false);
        for _ in 0..200 {
            let sp = thermostat(on, p.soe(), p_on);
            on = sp.engine_on;
            p.step(1.0, &reference, &sp);
            assert!(p.car.x.iter().all(|x| x.is_finite()), "case {case}");
            worst = worst.max(excursion(&c, scale, p.car.t, p.car.x[idx::V]));
        }
        let l = p.ledger();
        let res = p.residual();
        let scale_e = l.e_fuel.max(p.bus.battery_ledger.e_term.abs()).max(1.0);
        eprintln!(
            "case {case}: {which:?} ×{scale:.2}, m {:.0} kg, set {p_on:.0} W: fuel {:.1} g, \
             worst excursion {worst:.3} m/s, residual {res:.2e} J of {scale_e:.2e} J",
            p.vehicle.drivetrain.m, l.m_fuel
        );
        assert!(res.abs() <= 1e-6 * scale_e, "case {case}: residual {res} J");
        assert!(worst < 1.0, "case {case}: {worst} m/s beyond the band");
        for e in [l.e_gen_loss, l.e_mg2_loss, l.e_brake, l.e_shaft, l.e_aero] {
            assert!(e >= 0.0, "case {case}");
        }
    }
}

#[test]
fn setpoints_beyond_the_limits_are_clamped_and_counted() {
    let (v, map) = parts();
    let mut p = ForwardSeries::new(v, map).unwrap();
    let reference = |_t: f64| (0.0, 0.0, 1);
    // The measurement at rest towards 1 m/s in 1 s: MG2's speed at 0.5 m/s.
    let (p_d, w_d) = p.demand(1.0, (0.0, 1.0), 0.0);
    let d = &p.vehicle.drivetrain;
    assert!(p_d > 0.0 && (w_d - d.f_r / d.w_r * 0.5).abs() < 1e-12);
    let cases = [
        (true, 1e6, 0.0),
        (false, 5e3, 0.0),
        (true, f64::NAN, 0.0),
        (true, 1e4, -1.0),
        (true, 1e4, f64::INFINITY),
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
    let ok = Setpoints {
        engine_on: true,
        p_em1: 1e4,
        p_em2: 1e4,
        p_l: 0.0,
    };
    assert!(!p.step(1.0, &reference, &ok).clamped);
    assert!(p.relative_residual().abs() < 1e-9);
}

#[test]
fn series_results_converge_with_the_sub_step_and_not_with_the_communication_step() {
    let (v, map) = parts();
    let c = cycle(BuiltinCycle::Nedc);
    let reference = |t: f64| {
        let s = c.sample(t);
        (s.v, s.alpha, 1)
    };
    let sp = Setpoints {
        engine_on: true,
        p_em1: 8_000.0,
        p_em2: 50_000.0,
        p_l: 0.0,
    };
    let run = |h: f64, h_sub: f64| {
        let mut p = ForwardSeries::new(v.clone(), map.clone()).unwrap();
        p.h_sub = h_sub;
        for _ in 0..(200.0 / h).round() as usize {
            p.step(h, &reference, &sp);
        }
        (p.ledger().m_fuel, p.soe())
    };
    let (coarse, fine) = (run(1.0, 0.01), run(1.0, 0.0025));
    let (tenth, _) = (run(0.1, 0.01), ());
    eprintln!(
        "series, 200 s: fuel {:.4} g at 10 ms, {:.4} g at 2.5 ms, {:.4} g in 0.1 s steps; SOE {:.5} / {:.5}",
        coarse.0, fine.0, tenth.0, coarse.1, fine.1
    );
    assert!((coarse.0 - fine.0).abs() <= 0.003 * fine.0);
    assert!((coarse.1 - fine.1).abs() <= 1e-3);
    assert!((coarse.0 - tenth.0).abs() <= 1e-5 * coarse.0);
    // Charging into the SOE window's edge: held there, the rest dumped.
    let mut p = ForwardSeries::new(v.clone(), map.clone()).unwrap();
    let full = Setpoints {
        p_em1: 30_000.0,
        ..sp
    };
    for _ in 0..200 {
        p.step(1.0, &reference, &full);
        assert!(p.soe() <= 1.0 + 1e-9, "SOE {}", p.soe());
    }
    eprintln!(
        "at 30 kW for 200 s: SOE {:.6}, dumped {:.0} J, clamps {}, residual {:.1e}",
        p.soe(),
        p.bus.e_dumped,
        p.clamp_count,
        p.relative_residual()
    );
    assert!(p.bus.e_dumped > 0.0 && p.clamp_count > 0);
    assert!(p.relative_residual().abs() < 1e-6);
}

#[test]
fn the_set_starts_reaches_its_e_line_point_and_stops() {
    let (v, map) = parts();
    let mut p = ForwardSeries::new(v, map).unwrap();
    let reference = |_t: f64| (0.0, 0.0, 1);
    let p_mg = 20_000.0;
    let on = Setpoints {
        engine_on: true,
        p_em1: p_mg,
        p_em2: 0.0,
        p_l: 0.0,
    };
    let (tau_op, w_op) = p.car.eline.operating_point(p_mg);
    let (mut t_fire, mut t_99, mut short) = (None, None, 0.0);
    for k in 0..100 {
        let r = p.step(0.1, &reference, &on);
        let t = 0.1 * (k + 1) as f64;
        if t_fire.is_none() && r.fuel_rate > 0.0 {
            t_fire = Some(t);
        }
        if t_99.is_none() && (r.p_g - p_mg).abs() < 0.01 * p_mg {
            t_99 = Some(t);
        }
        short += (p_mg - r.p_g) * 0.1;
        if t > 4.0 {
            assert!((r.p_g - p_mg).abs() < 0.005 * p_mg, "t {t}: {} W", r.p_g);
        }
    }
    let (w, tau) = (p.car.x[W_E], p.car.x[super::series::TAU_E]);
    eprintln!(
        "start at {p_mg} W: fires at {t_fire:?} s, within 1 % at {t_99:?} s, {:.1} kJ short of P_em1 over 10 s; \
         ω_e {w:.1} (e-line {w_op:.1}) rad/s, τ_e {tau:.1} (e-line {tau_op:.1}) N·m",
        short / 1e3
    );
    assert!((w - w_op).abs() < 0.01 * w_op && (tau - tau_op).abs() < 0.01 * tau_op);
    let off = Setpoints {
        engine_on: false,
        p_em1: 0.0,
        ..on
    };
    let mut t_stop = None;
    for k in 0..50 {
        let r = p.step(0.1, &reference, &off);
        assert_eq!(r.fuel_rate, 0.0);
        if t_stop.is_none() && p.car.set_held {
            t_stop = Some(0.1 * (k + 1) as f64);
        }
    }
    eprintln!("stop: at rest after {t_stop:?} s");
    assert!(p.car.set_held && p.car.x[W_E] == 0.0);
    assert!(p.relative_residual().abs() < 1e-9);
}

/// The same rule on the WLTC (class 3b), the FTP-75 and the UDDS: in the
/// band, the ledger closed, SOE in its window; fuel and SOE printed
/// against the quasi-static plant.
#[test]
fn the_series_hev_drives_the_wltc_ftp75_and_udds_in_the_band() {
    let (v, map) = parts();
    for which in [
        BuiltinCycle::Wltc3b,
        BuiltinCycle::Ftp75,
        BuiltinCycle::Udds,
    ] {
        let c = cycle(which);
        let mut p = ForwardSeries::new(v.clone(), map.clone()).unwrap();
        let (sps, worst) = run(&mut p, &c, 0.5, None);
        let (q, e_mg2_q) = quasi_static(&v, &c, 0.5, &sps);
        let (l, b) = (p.ledger(), p.bus.battery_ledger);
        eprintln!(
            "{which:?}: fuel {:.2} g (quasi-static {:.2} g, {:+.2} %), SOE {:.4} ({:.4}); generator's output \
             {:.0} kJ ({:.0} kJ), MG2's net input {:.0} kJ ({:.0} kJ), battery losses {:.0} kJ ({:.0} kJ); \
             worst excursion {worst:.3} m/s, residual {:.1e}",
            l.m_fuel,
            q.ledger.m_fuel,
            100.0 * (l.m_fuel / q.ledger.m_fuel - 1.0),
            p.soe(),
            q.soe(),
            l.e_gen_out / 1e3,
            q.ledger.w_m * v.generator.as_ref().unwrap().eta_g / 1e3,
            l.e_mg2_in / 1e3,
            e_mg2_q / 1e3,
            (b.ohmic + b.polarisation + b.coulombic) / 1e3,
            q.ledger.e_battery_loss / 1e3,
            p.relative_residual()
        );
        assert!(worst <= 0.0, "{which:?}: left the band by {worst} m/s");
        assert!(p.relative_residual().abs() <= 1e-6);
    }
}

/// The set at its full power, the car accelerating to 108 km/h and MG2
/// taking what the set gives, then at 20 kW: the engine's governor keeps
/// the speed at the e-line's (the generator's power limit at `P_mg,max`
/// cannot hold a faster set), and the set follows the lower setpoint.
#[test]
fn the_set_at_full_power_holds_its_speed_and_follows_a_lower_setpoint() {
    let (v, map) = parts();
    let mut p = ForwardSeries::new(v, map).unwrap();
    let reference = |t: f64| ((1.0 * t).min(30.0), 0.0, 1);
    let top = p.car.generator.p_max.min(p.car.eline.p_max());
    let (_, w_top) = p.car.eline.operating_point(top);
    let mut sp = Setpoints {
        engine_on: true,
        p_em1: top,
        p_em2: 0.0,
        p_l: 0.0,
    };
    let mut w_max: f64 = 0.0;
    let mut last = None;
    for k in 0..80 {
        if k == 60 {
            sp.p_em1 = 20_000.0;
        }
        let r = p.step(1.0, &reference, &sp);
        w_max = w_max.max(p.car.x[W_E]);
        last = Some(r);
    }
    let r = last.unwrap();
    let (_, w_20) = p.car.eline.operating_point(20_000.0);
    eprintln!(
        "full power: ω_e at most {w_max:.1} rad/s (e-line {w_top:.1}); at 20 kW {:.1} W, ω_e {:.1} (e-line {w_20:.1}) rad/s",
        r.p_g,
        p.car.x[W_E]
    );
    assert!(w_max < 1.02 * w_top, "{w_max} rad/s");
    assert!((r.p_g - 20_000.0).abs() < 0.01 * 20_000.0, "{} W", r.p_g);
    assert!((p.car.x[W_E] - w_20).abs() < 0.01 * w_20);
    assert!(p.relative_residual().abs() < 1e-9);
}
