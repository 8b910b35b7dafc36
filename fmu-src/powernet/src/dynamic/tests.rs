use super::chassis::{idx, Chassis, ChassisParams};
use super::conventional::{ConventionalDynamic, PowertrainParams};
use super::driver::{Driver, DriverParams};
use super::plant::ForwardConventional;
use super::tire::Tire;
use crate::cycle::{BuiltinCycle, Cycle};
use crate::engine::EngineMap;
use crate::plant::Setpoints;
use crate::testing::data_dir;
use crate::vehicle::{Vehicle, VehicleClass};

#[test]
fn the_magic_formula_reproduces_advisors_slip_table() {
    let t = Tire::advisor();
    let table = [0.0, 0.3913, 0.6715, 0.8540, 0.9616, 1.0212];
    for (k, want) in table.iter().enumerate() {
        let got = t.mu(0.025 * k as f64);
        assert!(
            (got - want).abs() < 0.01,
            "slip {}: {got} vs {want}",
            0.025 * k as f64
        );
        assert!((t.mu(-0.025 * k as f64) + got).abs() < 1e-15, "odd");
    }
}

/// The conventional vehicle, its engine map and the NEDC.
fn parts() -> (Vehicle, EngineMap, Cycle) {
    let data = data_dir();
    let v = Vehicle::builtin(VehicleClass::Conventional, &data).unwrap();
    let map = EngineMap::saturn_1_9(&data)
        .unwrap()
        .scaled_to_power(v.engine.p_max);
    let cycle = Cycle::builtin(BuiltinCycle::Nedc, &data.join("cycles")).unwrap();
    (v, map, cycle)
}

fn conventional() -> (ConventionalDynamic, Cycle) {
    let (v, map, cycle) = parts();
    let chassis = Chassis {
        dt: v.drivetrain.clone(),
        p: ChassisParams::default(),
    };
    let driver = Driver::new(DriverParams::default(), chassis.m_eq());
    (
        ConventionalDynamic::new(chassis, map, PowertrainParams::default(), driver),
        cycle,
    )
}

/// How far speed `v` \[m/s\] at `t` \[s\] is outside the regulation's
/// band around the reference `v_ref`: ±2 km/h around any reference speed
/// within ±1 s \[m/s\] (0 inside).
pub(super) fn beyond_band(v_ref: &dyn Fn(f64) -> f64, t: f64, v: f64) -> f64 {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for j in -10..=10 {
        let s = v_ref(t + 0.1 * f64::from(j));
        lo = lo.min(s);
        hi = hi.max(s);
    }
    (lo - 2.0 / 3.6 - v).max(v - hi - 2.0 / 3.6).max(0.0)
}

/// Runs the conventional car on the NEDC to `t_end` \[s\] in communication
/// steps `h` with sub-steps of at most `h_sub`; returns the car and the
/// largest excursion beyond the regulation's band \[m/s\] and when.
fn drive(t_end: f64, h: f64, h_sub: f64) -> (ConventionalDynamic, f64, f64) {
    let (car, cycle) = conventional();
    drive_on(car, &cycle, t_end, h, h_sub)
}

/// [`drive`] with `car` on `cycle` (its gears, or the driver's shift rule).
fn drive_on(
    mut car: ConventionalDynamic,
    cycle: &Cycle,
    t_end: f64,
    h: f64,
    h_sub: f64,
) -> (ConventionalDynamic, f64, f64) {
    let reference = |t: f64| {
        let s = cycle.sample(t);
        let gear = if cycle.has_gear_schedule() {
            s.gear
        } else {
            -1
        };
        (s.v, s.alpha, gear)
    };
    let alt = |_w: f64| (500.0, 300.0);
    let n = (t_end / h).round() as usize;
    let (mut worst, mut worst_t) = (0.0_f64, 0.0);
    for _ in 0..n {
        car.advance(h, h_sub, &reference, &alt);
        let t = car.t;
        let v = car.x[idx::V];
        assert!(car.x.iter().all(|x| x.is_finite()), "t = {t}: {:?}", car.x);
        let out = beyond_band(&|t| cycle.sample(t).v, t, v);
        if out > worst {
            (worst, worst_t) = (out, t);
        }
    }
    (car, worst, worst_t)
}

/// The WLTC class 3b and the FTP-75 with the driver's shift rule: inside
/// the band, the ledger closed.
#[test]
fn the_conventional_car_drives_the_wltc_and_the_ftp_75_in_the_band() {
    let data = data_dir();
    for which in [BuiltinCycle::Wltc3b, BuiltinCycle::Ftp75] {
        let cycle = Cycle::builtin(which, &data.join("cycles")).unwrap();
        assert!(!cycle.has_gear_schedule());
        let (car, _) = conventional();
        let (car, worst, worst_t) = drive_on(car, &cycle, cycle.duration(), 0.1, 0.01);
        let (r, l) = (car.residual(), car.ledger);
        eprintln!(
            "{which:?}: fuel {:.1} g, worst excursion beyond the band {worst:.3} m/s at {worst_t:.1} s, residual {r:.3e} J of {:.3e} J",
            l.m_fuel, l.e_fuel
        );
        assert!(
            worst <= 0.0,
            "{which:?}: left the band by {worst} m/s at {worst_t} s"
        );
        assert!(r.abs() <= 1e-6 * l.e_fuel, "{which:?}: residual {r} J");
    }
}

#[test]
fn the_conventional_car_drives_the_nedc_in_the_band_and_its_ledger_closes() {
    let (car, worst, worst_t) = drive(1180.0, 0.1, 0.01);
    let r = car.residual();
    let l = car.ledger;
    eprintln!(
        "NEDC: fuel {:.3} g, worst excursion beyond the band {worst:.3} m/s at {worst_t:.1} s, \
         residual {r:.3e} J of {:.3e} J fuel; clutch {:.0} J, gear {:.0} J, shaft {:.0} J, \
         tire {:.0} J, brake {:.0} J",
        l.m_fuel, l.e_fuel, l.e_clutch, l.e_gear, l.e_shaft, l.e_tire, l.e_brake
    );
    assert!(worst <= 0.0, "left the band by {worst} m/s at {worst_t} s");
    assert!(
        r.abs() <= 1e-6 * l.e_fuel,
        "residual {r} J of {} J fuel",
        l.e_fuel
    );
    for (name, e) in [
        ("clutch", l.e_clutch),
        ("gear", l.e_gear),
        ("shaft", l.e_shaft),
        ("tire", l.e_tire),
        ("roll", l.e_roll),
        ("brake", l.e_brake),
        ("aero", l.e_aero),
    ] {
        assert!(e > 0.0, "{name} loss {e} J");
    }
    // The NEDC ends where it starts: no net climb.
    assert!(l.e_slope.abs() < 1e-6 * l.e_fuel, "slope {}", l.e_slope);
    // The quasi-static baseline burns 625 g on this cycle; the forward
    // model adds the rotating masses and the gearbox's losses.
    assert!(l.m_fuel > 600.0 && l.m_fuel < 720.0, "{} g", l.m_fuel);
}

#[test]
fn results_converge_with_the_sub_step_and_do_not_depend_on_the_communication_step() {
    let fuel = |h: f64, h_sub: f64| drive(200.0, h, h_sub).0.ledger.m_fuel;
    let (coarse, fine) = (fuel(0.1, 0.01), fuel(0.1, 0.0025));
    assert!(
        (coarse - fine).abs() <= 0.003 * fine,
        "{coarse} g at 10 ms, {fine} g at 2.5 ms"
    );
    let (one, hundredth) = (fuel(1.0, 0.01), fuel(0.01, 0.01));
    eprintln!(
        "first 200 s of the NEDC: {coarse:.4} g at 10 ms sub-steps, {fine:.4} g at 2.5 ms; \
         {one:.6} g in 1 s communication steps, {hundredth:.6} g in 10 ms"
    );
    // (the communication points only round the sub-steps' grid differently)
    assert!(
        (one - hundredth).abs() <= 1e-5 * one,
        "{one} g in 1 s steps, {hundredth} g in 10 ms steps"
    );
}

#[test]
fn the_forward_plant_runs_the_baseline_on_the_nedc_and_every_joule_is_booked() {
    let (vehicle, map, cycle) = parts();
    let mut p = ForwardConventional::new(vehicle, map).unwrap();
    let reference = |t: f64| {
        let s = cycle.sample(t);
        (s.v, s.alpha, s.gear)
    };
    let soe_0 = p.soe();
    // A constant alternator setpoint of 600 W mechanical: the loads' 220 W
    // and some charge.
    let sp = Setpoints {
        engine_on: true,
        p_em1: 600.0,
        p_em2: 0.0,
        p_l: 220.0,
    };
    let mut soe_prev = soe_0;
    for _ in 0..1180 {
        let r = p.step(1.0, &reference, &sp);
        assert!(
            r.p_e > 0.0 && r.p_e < r.p_g,
            "alternator {} W from {} W",
            r.p_e,
            r.p_g
        );
        assert!(p.soe() >= soe_prev - 1e-12, "charging: SOE fell");
        soe_prev = p.soe();
    }
    let res = p.relative_residual();
    eprintln!(
        "forward baseline NEDC: {:.1} g, SOE {soe_0:.4} → {:.4}, residual {res:.2e}, loads {:.0} J, battery losses {:.0} J",
        p.ledger().m_fuel,
        p.soe(),
        p.e_loads,
        p.battery_ledger.ohmic + p.battery_ledger.polarisation + p.battery_ledger.coulombic
    );
    assert!(res.abs() < 1e-6, "{res}");
    assert!((p.e_loads - 220.0 * 1180.0).abs() < 1e-6 * p.e_loads);
    assert!(p.soe() > soe_0);
}

#[test]
fn a_saved_state_restored_gives_the_same_run_bit_for_bit() {
    let (v, map, cycle) = parts();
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
    let mut p = ForwardConventional::new(v.clone(), map.clone()).unwrap();
    p.flexible_loads = true;
    // Mid-shift and mid-launch points of the first hills.
    for _ in 0..55 {
        p.step(1.0, &reference, &sp);
    }
    let mut saved = Vec::new();
    p.visit_state(&mut |x| saved.push(*x));
    // A plant just built: what the saved values do not cover stays at
    // its start and the runs part.
    let mut fresh = ForwardConventional::new(v, map).unwrap();
    let mut it = saved.iter();
    fresh.visit_state(&mut |x| *x = *it.next().unwrap());
    assert!(it.next().is_none());
    for _ in 0..60 {
        let (a, b) = (
            p.step(1.0, &reference, &sp),
            fresh.step(1.0, &reference, &sp),
        );
        assert_eq!(a, b);
    }
    assert_eq!(p.car.x, fresh.car.x);
    assert_eq!(p.ledger().m_fuel.to_bits(), fresh.ledger().m_fuel.to_bits());
}

/// Random drive trains inside a physical envelope (mass, inertias, shaft,
/// tire, engine response, gear efficiencies, accessory load) on the first
/// 300 s of random built-in cycles, their speed scaled by 0.7–1.0: the
/// ledger closes, every loss is a loss, the car follows the cycle.
#[test]
fn random_drive_trains_on_random_cycles_keep_the_ledger_and_the_track() {
    use crate::testing::Rng;
    let data = data_dir();
    let (v0, map, _) = parts();
    let cycles = [
        BuiltinCycle::Nedc,
        BuiltinCycle::Wltc3b,
        BuiltinCycle::Ftp75,
        BuiltinCycle::Udds,
    ];
    let mut rng = Rng(0x5eed_d1a6);
    let mut worst_all: Vec<(usize, BuiltinCycle, f64)> = Vec::new();
    for case in 0..12 {
        let mut dt = v0.drivetrain.clone();
        dt.m = rng.range(1000.0, 2000.0);
        let mut cp = ChassisParams {
            j_w: rng.range(1.0, 3.0),
            k_s: rng.range(5e3, 3e4),
            d_s: rng.range(10.0, 200.0),
            ..ChassisParams::default()
        };
        cp.tire.sigma = rng.range(0.1, 0.5);
        cp.tire.b *= rng.range(0.8, 1.2);
        let mut pp = PowertrainParams {
            j_e: rng.range(0.05, 0.2),
            j_g: rng.range(0.01, 0.05),
            t_e: rng.range(0.05, 0.3),
            ..PowertrainParams::default()
        };
        let eta = rng.range(0.9, 1.0);
        for e in pp.eta_g.iter_mut() {
            *e = (*e * eta).min(1.0);
        }
        let p_e = rng.range(100.0, 1000.0);
        let which = cycles[(rng.next() * cycles.len() as f64) as usize % cycles.len()];
        let scale = rng.range(0.7, 1.0);
        let cycle = Cycle::builtin(which, &data.join("cycles")).unwrap();
        let chassis = Chassis { dt, p: cp };
        let driver = Driver::new(DriverParams::default(), chassis.m_eq());
        let mut car = ConventionalDynamic::new(chassis, map.clone(), pp, driver);
        let v_ref = |t: f64| scale * cycle.sample(t).v;
        let reference = |t: f64| {
            let s = cycle.sample(t);
            let gear = if cycle.has_gear_schedule() {
                s.gear
            } else {
                -1
            };
            (v_ref(t), s.alpha, gear)
        };
        let alt = |_w: f64| (p_e / 0.6, p_e);
        let mut worst: f64 = 0.0;
        for _ in 0..3000 {
            car.advance(0.1, 0.01, &reference, &alt);
            assert!(
                car.x.iter().all(|x| x.is_finite()),
                "case {case}: {:?}",
                car.x
            );
            let b = beyond_band(&v_ref, car.t, car.x[idx::V]);
            worst = worst.max(b);
        }
        let l = car.ledger;
        let r = car.residual();
        eprintln!(
            "case {case}: {which:?} ×{scale:.2}, m {:.0} kg: fuel {:.1} g, worst beyond the band {worst:.2} m/s, residual {r:.2e} J of {:.2e} J",
            car.chassis.dt.m, l.m_fuel, l.e_fuel
        );
        assert!(r.abs() <= 1e-6 * l.e_fuel, "case {case}: residual {r} J");
        for (name, e) in [
            ("clutch", l.e_clutch),
            ("gear", l.e_gear),
            ("shaft", l.e_shaft),
            ("roll", l.e_roll),
            ("brake", l.e_brake),
            ("aero", l.e_aero),
        ] {
            assert!(e >= 0.0, "case {case}: {name} loss {e} J");
        }
        worst_all.push((case, which, worst));
    }
    // Inside the regulation's band on every cycle.
    for (case, which, worst) in worst_all {
        assert!(
            worst <= 0.0,
            "case {case}, {which:?}: beyond the band by {worst} m/s"
        );
    }
}
