use super::*;
use crate::cycle::{BuiltinCycle, Cycle};

use crate::testing::data_dir as data;

fn plant(class: VehicleClass) -> Plant {
    Plant::new(Vehicle::builtin(class, &data()).unwrap(), &data()).unwrap()
}

fn cycle(which: BuiltinCycle) -> Cycle {
    Cycle::builtin(which, &data().join("cycles")).unwrap()
}

/// Baseline setpoints (engine on, no battery power) computed, as a
/// controller would, from the measurements of the coming step.
fn baseline(p: &Plant, m: &Preview) -> Setpoints {
    let v = p.vehicle();
    let p_l = v.loads.p_l;
    let (p_em1, p_em2) = match v.class {
        VehicleClass::Conventional => {
            let w = m.omega_d.max(p.engine().omega_idle());
            (v.alternator.as_ref().unwrap().p_g(p_l, w), 0.0)
        }
        VehicleClass::SeriesHev => {
            let mg2 = v.machine2.as_ref().unwrap();
            let p_e2 = mg2.p_e_of_p_em(-m.p_d.max(0.0));
            (
                (p_l - p_e2).max(0.0) / v.generator.as_ref().unwrap().eta_g,
                0.0,
            )
        }
        VehicleClass::ParallelHev | VehicleClass::PowerSplitHev => {
            (v.machine1.as_ref().unwrap().p_em_of_p_e(p_l), 0.0)
        }
    };
    Setpoints {
        engine_on: true,
        p_em1,
        p_em2,
        p_l,
    }
}

/// Runs `c` at step `h` with setpoints from `policy`; returns the plant.
fn run(mut p: Plant, c: &Cycle, h: f64, policy: impl Fn(&Plant, &Preview) -> Setpoints) -> Plant {
    p.auto_gear = !c.has_gear_schedule();
    let mut segs = Vec::new();
    let n = (c.t_end() / h).round() as usize;
    for k in 0..n {
        let t = k as f64 * h;
        let t1 = if k + 1 == n {
            c.t_end()
        } else {
            (k + 1) as f64 * h
        };
        c.segments_into(t, t1, &mut segs);
        let sp = policy(&p, &p.preview(&segs));
        p.step(&segs, &sp);
    }
    p
}

#[test]
fn builtin_vehicles_validate_and_round_trip_through_toml() {
    for class in VehicleClass::ALL {
        let v = Vehicle::builtin(class, &data()).unwrap();
        let again = Vehicle::from_toml(&v.to_toml(), "round trip").unwrap();
        assert_eq!(v, again, "{class:?}");
    }
    let mut bad = Vehicle::builtin(VehicleClass::SeriesHev, &data()).unwrap();
    bad.drivetrain.m = -1.0;
    assert!(bad.validate().unwrap_err().contains("m"), "negative mass");
    let mut bad = Vehicle::builtin(VehicleClass::SeriesHev, &data()).unwrap();
    bad.battery.soe_min = 0.9;
    bad.battery.soe_max = 0.1;
    assert!(bad.validate().is_err(), "SOE limits reversed");
    let mut bad = Vehicle::builtin(VehicleClass::ParallelHev, &data()).unwrap();
    bad.machine1.as_mut().unwrap().eta_mm = 1.2;
    assert!(
        bad.validate().unwrap_err().contains("eta_mm"),
        "efficiency above 1"
    );
    let mut bad = Vehicle::builtin(VehicleClass::ParallelHev, &data()).unwrap();
    bad.machine2 = bad.machine1.clone();
    assert!(
        bad.validate().unwrap_err().contains("machine2"),
        "a P-HEV has one machine"
    );
}

#[test]
fn ledger_closes_on_every_cycle_and_step_size() {
    for class in VehicleClass::ALL {
        for which in [
            BuiltinCycle::Nedc,
            BuiltinCycle::Wltc3b,
            BuiltinCycle::Ftp75,
        ] {
            let c = cycle(which);
            for h in [1.0, 0.37, 7.0] {
                let p = run(plant(class), &c, h, baseline);
                let l = &p.ledger;
                assert!(
                    l.relative_residual() < 1e-9,
                    "{class:?} {} h={h}: residual {} J of {} J",
                    which.name(),
                    l.residual(),
                    l.e_fuel
                );
                let wheel_exact = l.e_wheel();
                assert!(l.m_fuel > 0.0 && wheel_exact.is_finite());
            }
        }
    }
}

#[test]
fn wheel_work_is_independent_of_the_step_size() {
    let c = cycle(BuiltinCycle::Nedc);
    let a = run(plant(VehicleClass::ParallelHev), &c, 1.0, baseline).ledger;
    let b = run(plant(VehicleClass::ParallelHev), &c, 0.1, baseline).ledger;
    for (x, y) in [
        (a.e_aero, b.e_aero),
        (a.e_roll, b.e_roll),
        (a.e_inertia, b.e_inertia),
    ] {
        assert!((x - y).abs() <= 1e-12 * a.e_aero, "{x} vs {y}");
    }
}

#[test]
fn nedc_baseline_fuel_converges_with_the_step() {
    let c = cycle(BuiltinCycle::Nedc);
    for class in VehicleClass::ALL {
        let f1 = run(plant(class), &c, 1.0, baseline).m_fuel();
        let f01 = run(plant(class), &c, 0.1, baseline).m_fuel();
        eprintln!("{class:?}: NEDC baseline fuel {f1:.1} g at h = 1 s, {f01:.1} g at h = 0.1 s");
        assert!(
            (f1 - f01).abs() / f01 < 0.01,
            "{class:?}: {f1} g vs {f01} g"
        );
    }
}

#[test]
fn baseline_keeps_the_battery_and_meets_the_demand() {
    let c = cycle(BuiltinCycle::Nedc);
    // The thesis defines no baseline for the S/P-HEV: with MG2 idle the
    // engine alone cannot carry the ring torque of a launch.
    for class in [
        VehicleClass::Conventional,
        VehicleClass::SeriesHev,
        VehicleClass::ParallelHev,
    ] {
        let p = run(plant(class), &c, 1.0, baseline);
        let l = &p.ledger;
        assert!(l.e_unmet < 1.0, "{class:?}: unmet {} J", l.e_unmet);
        assert_eq!(l.e_unmet_load, 0.0, "{class:?}");
        // P_b = 0 up to the controller's one-point view of the step.
        assert!(
            l.de_s.abs() < 0.02 * p.vehicle().battery.e_cap,
            "{class:?}: ΔE_s = {} J",
            l.de_s
        );
    }
}

#[test]
fn bad_setpoints_are_clamped_counted_and_accounted_for() {
    let c = cycle(BuiltinCycle::Nedc);
    for class in VehicleClass::ALL {
        let bad = |p: &Plant, _: &Preview| {
            let k = (p.ledger.e_roll as i64 / 1000) % 7;
            Setpoints {
                engine_on: k != 0,
                p_em1: if k % 3 == 0 { f64::NAN } else { 1e9 },
                p_em2: if k % 2 == 0 { -1e9 } else { f64::INFINITY },
                p_l: f64::NAN,
            }
        };
        let p = run(plant(class), &c, 1.0, bad);
        assert!(p.clamp_count > 100, "{class:?}: {} clamps", p.clamp_count);
        assert!(
            p.ledger.relative_residual() < 1e-9,
            "{class:?}: residual {}",
            p.ledger.relative_residual()
        );
        let soe = p.soe();
        let b = &p.vehicle().battery;
        assert!(
            soe >= b.soe_min - 1e-12 && soe <= b.soe_max + 1e-12,
            "{class:?}: SOE {soe}"
        );
        assert!(p.m_fuel().is_finite());
    }
}

#[test]
fn an_empty_battery_leaves_demand_unmet_but_counted() {
    let c = cycle(BuiltinCycle::Nedc);
    for class in VehicleClass::HEVS {
        let mut v = Vehicle::builtin(class, &data()).unwrap();
        v.soe_0 = 0.0;
        let p = Plant::new(v, &data()).unwrap();
        // Engine off all the time: only the battery could drive.
        let off = |_: &Plant, _: &Preview| Setpoints {
            engine_on: false,
            p_em1: 0.0,
            p_em2: 0.0,
            p_l: 0.0,
        };
        let p = run(p, &c, 1.0, off);
        let l = &p.ledger;
        assert!(l.e_unmet > 1e5, "{class:?}: unmet {} J", l.e_unmet);
        assert!(p.soe() >= -1e-12, "{class:?}: SOE {}", p.soe());
        assert!(l.relative_residual() < 1e-9, "{class:?}");
        assert_eq!(l.m_fuel, 0.0);
    }
}

/// With quadratic losses (2.15) the battery's bounds over a step stay on the
/// monotone branch: far from its SOE limits the bounds are the power limits
/// (an SOE bound beyond the branch's vertex once read as a charging bound
/// and forced every step to charge), near them the bound stores exactly
/// what is left, and baseline setpoints leave no more of the NEDC's demand
/// unmet at any β up to the monotone limit than at β = 0 (none but the
/// S/P-HEV's).
#[test]
fn battery_bounds_with_quadratic_losses_stay_on_the_monotone_branch() {
    for class in VehicleClass::ALL {
        let v0 = Vehicle::builtin(class, &data()).unwrap();
        let limit = v0.battery.beta_max();
        let mut unmet_at_0 = None;
        for beta in [0.0, 1e-7, 1e-6, 5e-6, limit] {
            if beta > limit {
                continue;
            }
            let mut v = v0.clone();
            v.battery.beta = beta;
            let mut p = Plant::new(v.clone(), &data()).unwrap();
            let b = &v.battery;
            for h in [0.1, 1.0, 10.0] {
                let (lo, hi) = p.battery_bounds(h);
                let near = |x: f64, y: f64| (x - y).abs() <= 1e-12 * y.abs();
                assert!(
                    near(lo, b.p_b_min) && hi == b.p_b_max,
                    "{class:?} β {beta} h {h}: ({lo}, {hi})"
                );
            }
            // Near the bottom: the lower bound discharges exactly to SOE_min.
            p.e_s = (b.soe_min + 1e-3) * b.e_cap;
            let (lo, _) = p.battery_bounds(1.0);
            let stored = b.p_s_of_p_b(lo);
            let want = -1e-3 * b.e_cap;
            assert!(
                lo == b.p_b_min || (stored - want).abs() <= 1e-9 * want.abs(),
                "{class:?} β {beta}: P_s {stored} for {want}"
            );
            let p = run(
                Plant::new(v.clone(), &data()).unwrap(),
                &cycle(BuiltinCycle::Nedc),
                1.0,
                baseline,
            );
            // (The S/P-HEV's zero-power setpoints of `baseline` leave some
            // demand unmet at β = 0 already: no more with losses.)
            let unmet = p.ledger.e_unmet;
            let unmet_0 = *unmet_at_0.get_or_insert(unmet);
            assert!(
                unmet <= unmet_0 + 1e3,
                "{class:?} β {beta}: {unmet} J unmet"
            );
            assert!(p.ledger.relative_residual() < 1e-9, "{class:?} β {beta}");
        }
    }
}

/// The conventional step as [`Plant::evaluate`] computed it before the
/// step's shared part was found once (the crank probed per setpoint, the
/// alternator's row looked up per call): the reference of
/// `conventional_evaluator_is_the_step_by_step_evaluation`.
fn conventional_reference(p: &Plant, d: &StepDemand, sp: &Setpoints) -> StepReport {
    use crate::numeric::Clampf;
    let mut report = StepReport {
        demand: *d,
        ..StepReport::default()
    };
    if d.h.is_nan() || d.h <= 0.0 || !d.e_d.is_finite() {
        report.demand.h = 0.0;
        return report;
    }
    let mut clamped = 0;
    let p_l = p.load_power(sp.p_l, &mut clamped);
    let p_pt = p.powertrain_share(d.p_d);
    let (p_b_lo, p_b_hi) = p.p_b_bounds(d.h);
    let c = Ctx {
        p_pt,
        p_b_lo,
        p_b_hi,
        p_l,
        tol: tol_at(p_b_lo.abs().max(p_b_hi.abs())),
    };
    let sp = Setpoints {
        engine_on: sp.engine_on,
        p_em1: finite_or(sp.p_em1, 0.0, clamp::P_EM1, &mut clamped),
        p_em2: finite_or(sp.p_em2, 0.0, clamp::P_EM2, &mut clamped),
        p_l,
    };
    let alt = p.vehicle.alternator.as_ref().unwrap();
    let mut o = Outcome::default();
    if !sp.engine_on {
        o.clamped |= clamp::ENGINE_ON;
    }
    let mut probe = Outcome::default();
    let _ = p.crank(d, c.p_pt, 0.0, &mut probe);
    let omega = probe.omega_m;
    let p_e_max = alt.p_e_max(omega);
    let p_g_req = clamp::clamp_to(
        sp.p_em1,
        alt.p_g(0.0, omega),
        alt.p_g(p_e_max, omega),
        clamp::P_EM1,
        &mut o.clamped,
    );
    let mut p_e = alt.p_e_of_p_g(p_g_req, omega, p_e_max);
    let lo = (c.p_l + c.p_b_lo).clampf(0.0, p_e_max);
    let hi = (c.p_l + c.p_b_hi).clampf(lo, p_e_max.max(lo));
    p_e = clamp::clamp_to(p_e, lo, hi, clamp::BATTERY, &mut o.clamped);
    let p_g_want = alt.p_g(p_e, omega);
    let p_g = p.crank(d, c.p_pt, p_g_want, &mut o);
    if p_g < p_g_want - SMALL {
        p_e = alt.p_e_of_p_g(p_g, omega, p_e);
    }
    o.shed_load(p_e, c.p_l, c.p_b_lo);
    o.p_em1 = p_g;
    o.p_e1 = p_e;
    o.p_machine_loss = p_g - p_e;
    o.clamped |= clamped;
    let p_s = p.vehicle.battery.p_s_of_p_b(o.p_b);
    let diff = o.p_wheels - d.p_d;
    report.flows = StepFlows {
        fuel_rate: o.fuel_rate,
        p_m: o.p_m,
        p_clutch_loss: o.p_clutch_loss,
        p_machine_loss: o.p_machine_loss,
        p_b: o.p_b,
        p_s,
        p_l: o.p_l,
        p_brake: diff.max(0.0),
        p_unmet: (-diff).max(0.0),
        p_unmet_load: o.p_unmet_load,
    };
    report.engine_on = o.on;
    report.tau_m = o.tau_m;
    report.omega_m = o.omega_m;
    report.p_em1 = o.p_em1;
    report.p_em2 = o.p_em2;
    report.p_e1 = o.p_e1;
    report.p_e2 = o.p_e2;
    report.omega_d = o.omega_d;
    report.clamped = o.clamped;
    report
}

#[test]
fn conventional_evaluator_is_the_step_by_step_evaluation() {
    // Every step of the NEDC and the WLTC, random states of energy, loads
    // and setpoints (the alternator's range and beyond, its columns, NaN):
    // the evaluator, one by one and in batches, gives the reference's
    // reports to the bit.
    use crate::numeric::Clampf;
    let mut p = plant(VehicleClass::Conventional);
    let alt = p.vehicle().alternator.clone().unwrap();
    let e_cap = p.vehicle().battery.e_cap;
    let mut rng = crate::testing::Rng(0xC0_17E5);
    let mut segments = Vec::new();
    let mut sps = Vec::new();
    let (mut n, mut clamped) = (0, 0);
    for which in [BuiltinCycle::Nedc, BuiltinCycle::Wltc3b] {
        let c = cycle(which);
        let mut t = 0.0;
        while t + 1.0 <= c.duration() {
            c.segments_into(t, t + 1.0, &mut segments);
            let mut d = p.demand_of(&segments);
            if n % 53 == 0 {
                d.h = [0.0, f64::NAN, 0.5][n / 53 % 3];
            }
            p.e_s = e_cap * rng.range(-0.05, 1.05);
            p.flexible_loads = rng.next() < 0.5;
            let w = p.preview_of(&d).omega_d.clampf(0.0, 1e4);
            let p_g_max = alt.p_g(alt.p_e_max(w), w);
            sps.clear();
            for k in 0..(1 + n % 19) {
                let p_em1 = match k % 4 {
                    0 => {
                        let j = rng.range(0.0, 49.0) as usize;
                        alt.p_g(alt.columns_below(f64::INFINITY).nth(j).unwrap(), w)
                    }
                    1 => rng.range(-100.0, 1.3 * p_g_max),
                    2 => rng.range(0.9, 1.1) * p_g_max,
                    _ if k % 8 == 3 => f64::NAN,
                    _ => rng.range(0.0, 5000.0),
                };
                sps.push(Setpoints {
                    engine_on: rng.next() < 0.9,
                    p_em1,
                    p_em2: 0.0,
                    p_l: rng.range(0.0, 1500.0),
                });
            }
            let model = p.evaluator(&d);
            let mut k = 0;
            model.evaluate_each(&sps, |sp, r| {
                assert!(std::ptr::eq(sp, &sps[k]));
                let want = conventional_reference(&p, &d, sp);
                assert_eq!(r, want, "step {n}, setpoints {sp:?}");
                assert_eq!(model.evaluate(sp), want);
                assert_eq!(p.evaluate(&d, sp), want);
                clamped += usize::from(r.clamped != 0);
                k += 1;
            });
            assert_eq!(k, sps.len());
            n += 1;
            t += 1.0;
        }
    }
    // The random setpoints reach the limits too.
    assert!(clamped > 100, "{clamped}");
}
