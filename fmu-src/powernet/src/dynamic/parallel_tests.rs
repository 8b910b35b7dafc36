use super::chassis::{idx, ChassisParams};
use super::conventional::PowertrainParams;
use super::driver::DriverParams;
use super::parallel::IsgParams;
use super::parallel_plant::ForwardParallel;
use crate::cycle::{BuiltinCycle, Cycle};
use crate::engine::EngineMap;
use crate::plant::{Plant, Setpoints};
use crate::testing::{data_dir, Rng};
use crate::vehicle::{Vehicle, VehicleClass};

/// The parallel HEV and its engine map.
fn parts() -> (Vehicle, EngineMap) {
    let data = data_dir();
    let v = Vehicle::builtin(VehicleClass::ParallelHev, &data).unwrap();
    let map = EngineMap::saturn_1_9(&data)
        .unwrap()
        .scaled_to_power(v.engine.p_max);
    (v, map)
}

fn cycle(which: BuiltinCycle) -> Cycle {
    Cycle::builtin(which, &data_dir().join("cycles")).unwrap()
}

/// The causal rule of the tests: the engine off while the step's demand is
/// not positive (braking, standing), the ISG then recovering all the
/// braking rule allows; on otherwise, the ISG charging at `p_charge` \[W\]
/// under a thermostat on SOE (on below 0.72, off above 0.78).
fn rule(p: &ForwardParallel, c: &Cycle, h: f64, charging: &mut bool, p_charge: f64) -> Setpoints {
    let t = p.car.t;
    let s = c.sample(t + h);
    let g = if c.has_gear_schedule() {
        c.sample(t).gear
    } else {
        -1
    };
    let (p_d, _, _) = p.demand(h, (c.sample(t).v, s.v), s.alpha, g);
    let soe = p.soe();
    *charging = if *charging { soe < 0.78 } else { soe < 0.72 };
    let engine_on = p_d > 0.0;
    Setpoints {
        engine_on,
        p_em1: if !engine_on {
            p.vehicle.machine1.as_ref().unwrap().p_em_max
        } else if *charging {
            p_charge
        } else {
            0.0
        },
        p_em2: 0.0,
        p_l: 0.0,
    }
}

/// What a run did: the setpoints, the worst excursion beyond the band
/// \[m/s\], the ISG's mechanical input with the engine on and off \[J\].
struct Run {
    sps: Vec<Setpoints>,
    worst: f64,
    isg_on: f64,
    isg_off: f64,
}

/// Runs the plant on `c` (its speed scaled by `scale`) for `t_end` \[s\] in
/// steps of `h` under the rule.
fn run(p: &mut ForwardParallel, c: &Cycle, scale: f64, h: f64, t_end: f64) -> Run {
    let gears = c.has_gear_schedule();
    let v_ref = |t: f64| scale * c.sample(t).v;
    let reference = |t: f64| {
        let s = c.sample(t);
        (scale * s.v, s.alpha, if gears { s.gear } else { -1 })
    };
    let n = (t_end / h).round() as usize;
    let (mut sps, mut worst, mut charging) = (Vec::new(), 0.0_f64, false);
    let (mut isg_on, mut isg_off) = (0.0, 0.0);
    for _ in 0..n {
        let sp = rule(p, c, h, &mut charging, 2000.0);
        let r = p.step(h, &reference, &sp);
        if sp.engine_on {
            isg_on += r.p_g * h;
        } else {
            isg_off += r.p_g * h;
        }
        let b = &p.vehicle.battery;
        assert!(
            p.soe() >= b.soe_min && p.soe() <= b.soe_max,
            "SOE {}",
            p.soe()
        );
        assert!(p.car.x.iter().all(|x| x.is_finite()), "{:?}", p.car.x);
        worst = worst.max(super::tests::beyond_band(&v_ref, p.car.t, p.car.x[idx::V]));
        sps.push(sp);
    }
    Run {
        sps,
        worst,
        isg_on,
        isg_off,
    }
}

/// The quasi-static parallel plant on `c` in steps of `h` under the
/// setpoints `sps` of a forward run, and the ISG's mechanical input with
/// the engine on and off \[J\].
fn quasi_static(v: &Vehicle, c: &Cycle, h: f64, sps: &[Setpoints]) -> (Plant, f64, f64) {
    let mut q = Plant::new(v.clone(), &data_dir()).unwrap();
    // Where the cycle has no gears, the quasi-static plant's shift rule.
    q.auto_gear = !c.has_gear_schedule();
    let mut segs = Vec::new();
    let (mut on, mut off) = (0.0, 0.0);
    for (k, sp) in sps.iter().enumerate() {
        let t0 = k as f64 * h;
        c.segments_into(t0, t0 + h, &mut segs);
        let d = q.demand_of(&segs);
        let r = q.step_over(&d, sp);
        if sp.engine_on {
            on += r.p_em1 * h;
        } else {
            off += r.p_em1 * h;
        }
    }
    (q, on, off)
}

#[test]
fn the_parallel_hev_drives_the_nedc_in_the_band_and_its_ledger_closes() {
    let (v, map) = parts();
    let c = cycle(BuiltinCycle::Nedc);
    let h = 0.5;
    let mut p = ForwardParallel::new(v.clone(), map).unwrap();
    let soe_0 = p.soe();
    let clock = std::time::Instant::now();
    let fwd = run(&mut p, &c, 1.0, h, c.t_end());
    let (sps, worst) = (&fwd.sps, fwd.worst);
    let secs = clock.elapsed().as_secs_f64();
    let l = *p.ledger();
    let res = p.relative_residual();
    let b = p.bus.battery_ledger;
    let stops = sps
        .windows(2)
        .filter(|w| !w[1].engine_on && w[0].engine_on)
        .count();
    eprintln!(
        "parallel NEDC: fuel {:.2} g, SOE {soe_0:.4} → {:.4}, {stops} engine stops, worst excursion {worst:.3} m/s, \
         residual {res:.2e} of {:.3e} J; ISG in {:.0} J, out {:.0} J, loss {:.0} J; battery ohmic {:.0} J, \
         polarisation {:.0} J, coulombic {:.0} J; brake {:.0} J, clutch {:.0} J, gear {:.0} J, tire {:.0} J, \
         deficit {:.1} J, dumped {:.1} J, loads short {:.2e} J, clamps {}, wall {secs:.2} s",
        l.m_fuel,
        p.soe(),
        l.e_fuel,
        l.w_isg,
        l.e_isg_out,
        l.e_isg_loss,
        b.ohmic,
        b.polarisation,
        b.coulombic,
        l.e_brake,
        l.e_clutch,
        l.e_gear,
        l.e_tire,
        p.bus.e_bus_deficit,
        p.bus.e_dumped,
        p.bus.e_unmet_load,
        p.clamp_count
    );
    assert!(worst <= 0.0, "left the band by {worst} m/s");
    assert!(res.abs() <= 1e-6, "residual {res}");
    for (name, e) in [
        ("isg", l.e_isg_loss),
        ("brake", l.e_brake),
        ("clutch", l.e_clutch),
        ("gear", l.e_gear),
        ("dumped", p.bus.e_dumped),
    ] {
        assert!(e >= 0.0, "{name} loss {e} J");
    }
    assert!(stops > 5, "the engine stops in the decelerations: {stops}");
    let (q, q_on, q_off) = quasi_static(&v, &c, h, sps);
    let (fq, sq) = (q.m_fuel(), q.soe());
    let gap = l.m_fuel / fq - 1.0;
    // The battery energy left differs: count it at the quasi-static run's
    // mean cost of charging (fuel per joule of engine work, through the
    // ISG and into the battery).
    let ql = &q.ledger;
    let isg = v.machine1.as_ref().unwrap();
    let per_joule = fq / ql.w_m / isg.eta_gm / v.battery.eta_plus;
    let corrected = l.m_fuel - (p.soe() - sq) * v.battery.e_cap * per_joule;
    eprintln!(
        "parallel NEDC, quasi-static under the same setpoints: fuel {fq:.2} g ({:+.2} %), SOE {sq:.4}; \
         at the quasi-static end SOE: {corrected:.2} g ({:+.2} %)",
        100.0 * gap,
        100.0 * (corrected / fq - 1.0)
    );
    eprintln!(
        "  engine work {:.0} kJ (quasi-static {:.0} kJ); ISG's input, engine on {:.0} kJ ({:.0} kJ), \
         engine off {:.0} kJ ({:.0} kJ); machine loss {:.0} kJ ({:.0} kJ), battery losses {:.0} kJ ({:.0} kJ), \
         brakes {:.0} kJ ({:.0} kJ), clutch {:.0} kJ ({:.0} kJ)",
        l.w_e / 1e3,
        ql.w_m / 1e3,
        fwd.isg_on / 1e3,
        q_on / 1e3,
        fwd.isg_off / 1e3,
        q_off / 1e3,
        l.e_isg_loss / 1e3,
        ql.e_machine_loss / 1e3,
        (b.ohmic + b.polarisation + b.coulombic) / 1e3,
        ql.e_battery_loss / 1e3,
        l.e_brake / 1e3,
        ql.e_brake / 1e3,
        l.e_clutch / 1e3,
        ql.e_clutch_loss / 1e3
    );
    assert!(gap.abs() < 0.15, "fuel gap {gap}");
}

#[test]
fn a_saved_parallel_state_restored_gives_the_same_run_bit_for_bit() {
    let (v, map) = parts();
    let c = cycle(BuiltinCycle::Nedc);
    let h = 1.0;
    let reference = |t: f64| {
        let s = c.sample(t);
        (s.v, s.alpha, s.gear)
    };
    let mut p = ForwardParallel::new(v.clone(), map.clone()).unwrap();
    let mut charging = false;
    // Through the first hill's stop and start.
    for _ in 0..40 {
        let sp = rule(&p, &c, h, &mut charging, 2000.0);
        p.step(h, &reference, &sp);
    }
    let mut saved = Vec::new();
    p.visit_state(&mut |x| saved.push(*x));
    let mut fresh = ForwardParallel::new(v, map).unwrap();
    let mut it = saved.iter();
    fresh.visit_state(&mut |x| *x = *it.next().unwrap());
    assert!(it.next().is_none());
    let (mut ca, mut cb) = (charging, charging);
    let mut changes = 0;
    for _ in 0..80 {
        let (sa, sb) = (
            rule(&p, &c, h, &mut ca, 2000.0),
            rule(&fresh, &c, h, &mut cb, 2000.0),
        );
        assert_eq!(sa, sb);
        changes += usize::from(sa.engine_on != p.car.fired);
        assert_eq!(p.step(h, &reference, &sa), fresh.step(h, &reference, &sb));
    }
    assert!(changes > 0, "the run crosses an engine stop or start");
    assert_eq!(p.car.x, fresh.car.x);
    assert_eq!(p.ledger().m_fuel.to_bits(), fresh.ledger().m_fuel.to_bits());
    assert_eq!(p.soe().to_bits(), fresh.soe().to_bits());
}

/// Random drive trains (mass, wheels, shaft, tire, engine and ISG
/// dynamics) on the first 200 s of random built-in cycles scaled by
/// 0.7–1.0: the ledger closes, the car keeps to the band.
#[test]
fn random_parallel_drive_trains_keep_the_ledger_and_the_band() {
    let (v0, map) = parts();
    let cycles = [
        BuiltinCycle::Nedc,
        BuiltinCycle::Wltc3b,
        BuiltinCycle::Ftp75,
        BuiltinCycle::Udds,
    ];
    let mut rng = Rng(0x9a7a_11e1);
    let mut worst_all = Vec::new();
    for case in 0..8 {
        let mut v = v0.clone();
        v.drivetrain.m = rng.range(1000.0, 2000.0);
        let mut cp = ChassisParams {
            j_w: rng.range(1.0, 3.0),
            k_s: rng.range(5e3, 3e4),
            d_s: rng.range(10.0, 200.0),
            ..ChassisParams::default()
        };
        cp.tire.sigma = rng.range(0.1, 0.5);
        let pp = PowertrainParams {
            j_e: rng.range(0.05, 0.2),
            t_e: rng.range(0.05, 0.3),
            ..PowertrainParams::default()
        };
        let ip = IsgParams {
            j_isg: rng.range(0.01, 0.06),
            t_isg: rng.range(0.005, 0.05),
            tau_isg_max: rng.range(40.0, 100.0),
            ..IsgParams::default()
        };
        let which = cycles[(rng.next() * cycles.len() as f64) as usize % cycles.len()];
        let scale = rng.range(0.7, 1.0);
        let c = cycle(which);
        let mut p =
            ForwardParallel::with_params(v, map.clone(), cp, pp, ip, DriverParams::default())
                .unwrap();
        let worst = run(&mut p, &c, scale, 0.5, 200.0).worst;
        let l = *p.ledger();
        let r = p.residual();
        let scale_e = l.e_fuel.max(p.bus.battery_ledger.e_term.abs()).max(1.0);
        eprintln!(
            "parallel case {case}: {which:?} ×{scale:.2}, m {:.0} kg: fuel {:.1} g, SOE {:.4}, worst beyond the band {worst:.2} m/s, residual {r:.2e} J, clamps {}",
            p.vehicle.drivetrain.m,
            l.m_fuel,
            p.soe(),
            p.clamp_count
        );
        assert!(r.abs() <= 1e-6 * scale_e, "case {case}: residual {r} J");
        worst_all.push((case, which, worst));
    }
    for (case, which, worst) in worst_all {
        assert!(
            worst <= 0.0,
            "case {case}, {which:?}: beyond the band by {worst} m/s"
        );
    }
}

#[test]
fn setpoints_beyond_the_limits_are_clamped_and_counted() {
    let (v, map) = parts();
    let c = cycle(BuiltinCycle::Nedc);
    let reference = |t: f64| {
        let s = c.sample(t);
        (s.v, s.alpha, s.gear)
    };
    let mut p = ForwardParallel::new(v, map).unwrap();
    let bad = [
        Setpoints {
            engine_on: true,
            p_em1: 1e6,
            p_em2: 0.0,
            p_l: 0.0,
        },
        Setpoints {
            engine_on: true,
            p_em1: f64::NAN,
            p_em2: 0.0,
            p_l: 0.0,
        },
        Setpoints {
            engine_on: false,
            p_em1: -1e6,
            p_em2: 0.0,
            p_l: 0.0,
        },
        Setpoints {
            engine_on: true,
            p_em1: 0.0,
            p_em2: 5000.0,
            p_l: 0.0,
        },
    ];
    for (k, sp) in bad.iter().enumerate() {
        let before = p.clamp_count;
        p.step(1.0, &reference, sp);
        assert_eq!(p.clamp_count, before + 1, "setpoint {k}");
        assert!(p.car.x.iter().all(|x| x.is_finite()));
    }
    assert!(p.relative_residual().abs() < 1e-6);
}

#[test]
fn the_parallel_hev_drives_the_wltc_and_the_ftp_75_in_the_band() {
    let (v, map) = parts();
    for which in [BuiltinCycle::Wltc3b, BuiltinCycle::Ftp75] {
        let c = cycle(which);
        let mut p = ForwardParallel::new(v.clone(), map.clone()).unwrap();
        let r = run(&mut p, &c, 1.0, 0.5, c.t_end());
        let (q, _, _) = quasi_static(&v, &c, 0.5, &r.sps);
        let l = p.ledger();
        let res = p.relative_residual();
        eprintln!(
            "{which:?}: fuel {:.2} g (quasi-static {:.2} g, {:+.2} %), SOE {:.4} ({:.4}); ISG recovering {:.0} kJ, \
             brakes {:.0} kJ ({:.0} kJ); worst excursion {:.3} m/s, residual {res:.1e}, clamps {}, loads short {:.0} J",
            l.m_fuel,
            q.m_fuel(),
            100.0 * (l.m_fuel / q.m_fuel() - 1.0),
            p.soe(),
            q.soe(),
            r.isg_off / 1e3,
            l.e_brake / 1e3,
            q.ledger.e_brake / 1e3,
            r.worst,
            p.clamp_count,
            p.bus.e_unmet_load
        );
        assert!(
            r.worst <= 0.0,
            "{which:?}: beyond the band by {} m/s",
            r.worst
        );
        assert!(res.abs() <= 1e-6, "{which:?}: residual {res}");
        assert!(
            (l.m_fuel / q.m_fuel() - 1.0).abs() < 0.15,
            "{which:?}: fuel"
        );
    }
}
