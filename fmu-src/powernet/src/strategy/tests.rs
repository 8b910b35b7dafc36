//! Tests of the causal strategies (`strategy`).

use super::*;

use crate::testing::data_dir as data;

#[test]
fn a_speed_table_interpolates_its_function_and_holds_its_ends() {
    let t = SpeedTable::new(|v| v * v);
    assert_eq!(t.at(10.0), 100.0);
    assert_eq!(t.at(10.125), 0.5 * (100.0 + 10.25 * 10.25));
    assert_eq!(t.at(-3.0), 0.0);
    assert_eq!(t.at(f64::NAN), 0.0);
    assert_eq!(t.at(100.0), 3600.0);
}

/// Random steps of `class` (traction, braking, standstill; the battery
/// near its limits; λ from 0 to well above λ*; wear and start charges;
/// the vehicle's load or any other, up to more than the generator
/// covers): the screened controller decides
/// as the one that evaluates every candidate. The counts of engine-off,
/// charging and other decisions, and of the steps where the S/P-HEV's
/// engine-on search is skipped.
fn screened_decides_as_unscreened(class: VehicleClass, seed: u64) -> ([usize; 3], usize) {
    let v = Vehicle::builtin(class, &data()).unwrap();
    let mut screened = Controller::new(v.clone(), &data(), StrategyKind::Ecms).unwrap();
    let mut full = Controller::new(v.clone(), &data(), StrategyKind::Ecms).unwrap();
    full.screen = false;
    let mut rng = crate::testing::Rng(seed);
    let (mut kinds, mut skipped) = ([0; 3], 0);
    for i in 0..3000 {
        let lambda = rng.range(0.0, 3e-4);
        let mu = if rng.next() < 0.3 {
            rng.range(0.0, 5e-5)
        } else {
            0.0
        };
        let start = if rng.next() < 0.3 {
            rng.range(0.0, 2.0)
        } else {
            0.0
        };
        let was_on = rng.next() < 0.5;
        for c in [&mut screened, &mut full] {
            c.lambda = lambda;
            c.mu = mu;
            c.start_penalty = start;
            c.set_engine_was_on(was_on);
        }
        let speed = rng.range(0.0, 40.0);
        let soe = match i % 4 {
            0 => rng.range(0.0, 0.02) + v.battery.soe_min,
            1 => v.battery.soe_max - rng.range(0.0, 0.02),
            _ => rng.range(v.battery.soe_min, v.battery.soe_max),
        };
        let m = Measurement {
            t: i as f64,
            v: speed,
            p_d: rng.range(-60e3, 80e3),
            w_d: speed * 30.0,
            gear: 1,
            // The vehicle's load (as the plant reports it) or any.
            p_l: if rng.next() < 0.5 {
                v.loads.p_l
            } else {
                rng.range(0.0, 6000.0)
            },
            soe,
        };
        let h = if rng.next() < 0.2 {
            rng.range(0.01, 5.0)
        } else {
            1.0
        };
        let (a, b) = (screened.decide(&m, 0.75, h), full.decide(&m, 0.75, h));
        assert_eq!(a, b, "step {i}: {m:?}, h = {h}, λ = {lambda}");
        kinds[match a.mode {
            Mode::MO | Mode::R => 0,
            _ if a.p_s > 1.0 => 1,
            _ => 2,
        }] += 1;
        if class == VehicleClass::PowerSplitHev && m.w_d > 0.0 {
            // (decide set the control model's state of energy.)
            let c = &screened;
            let d = c.demand(&m, h);
            let p_pt = c.model.powertrain_share(m.p_d);
            let model = c.power_split_model().unwrap();
            let regen = model.mg2.regen_of(p_pt);
            let hi = c.model.battery_bounds(h).1;
            let off = Setpoints {
                engine_on: false,
                p_em1: 0.0,
                p_em2: regen,
                p_l: m.p_l,
            };
            skipped += c
                .off_screen(&d, &model, (p_pt, hi), &off, lambda)
                .is_some_and(|o| o.beats_floor) as usize;
        }
    }
    (kinds, skipped)
}

/// The least cost over a dense grid of 4001 engine-on `P_em1` between
/// the machine's limits (with the decision's `P_em2` and load), and
/// engine-off, for the step the controller `c` decided last; the
/// drivability rule of [`Evaluated::beats`] among them.
fn dense_best(c: &Controller, d: &StepDemand, sp: &Setpoints, lambda: f64) -> Evaluated {
    let v = c.model.vehicle();
    let (lo, hi) = match v.class {
        VehicleClass::Conventional => {
            let alt = v.alternator.as_ref().unwrap();
            let w = c.crank_speed(d);
            (alt.p_g(0.0, w), alt.p_g(alt.p_e_max(w), w))
        }
        VehicleClass::SeriesHev => {
            let gen = v.generator.as_ref().unwrap();
            (0.0, gen.p_max.min(c.model.eline().unwrap().p_max()))
        }
        _ => {
            let m1 = v.machine1.as_ref().unwrap();
            (m1.p_em_min, m1.p_em_max)
        }
    };
    let n = 4000;
    let mut best: Option<Evaluated> = None;
    let grid = (0..=n).map(|k| Setpoints {
        engine_on: true,
        p_em1: lo + (hi - lo) * k as f64 / n as f64,
        ..*sp
    });
    let off = (v.class != VehicleClass::Conventional).then_some(Setpoints {
        engine_on: false,
        ..*sp
    });
    for sp in grid.chain(off) {
        let r = c.model.evaluate(d, &sp);
        let e = Evaluated {
            sp,
            cost: c.cost(&r, lambda),
            r,
        };
        if best.map_or(true, |b| e.beats(&b)) {
            best = Some(e);
        }
    }
    best.unwrap()
}

/// Random steps (as in `screened_decides_as_unscreened`) with random
/// β up to the monotone limit, λ and wear: the decision of the
/// conventional vehicle, the S-HEV and the P-HEV is no worse than the
/// best of a dense grid of their engine-on setpoint and engine-off.
/// Returns the largest gap the dense grid found below the decision
/// \[g/s\] (≤ 0: none).
fn decides_no_worse_than_a_dense_grid(class: VehicleClass, seed: u64, steps: usize) -> f64 {
    let v0 = Vehicle::builtin(class, &data()).unwrap();
    let mut rng = crate::testing::Rng(seed);
    let mut worst = f64::NEG_INFINITY;
    for i in 0..steps {
        let mut v = v0.clone();
        if i % 4 != 0 {
            v.battery.beta = rng.range(0.0, v.battery.beta_max());
        }
        let mut c = Controller::new(v.clone(), &data(), StrategyKind::Ecms).unwrap();
        c.lambda = rng.range(1e-6, 3e-4);
        c.mu = if rng.next() < 0.3 {
            rng.range(0.0, 5e-5)
        } else {
            0.0
        };
        let speed = rng.range(0.5, 40.0);
        let m = Measurement {
            t: 0.0,
            v: speed,
            p_d: rng.range(-30e3, 60e3),
            w_d: speed * 30.0,
            gear: 1 + (i % 3) as i32,
            p_l: v.loads.p_l,
            soe: rng.range(v.battery.soe_min, v.battery.soe_max),
        };
        let dec = c.decide(&m, 0.75, 1.0);
        let d = c.demand(&m, 1.0);
        let r = c.model.evaluate(&d, &dec.setpoints);
        let ours = Evaluated {
            sp: dec.setpoints,
            cost: dec.cost,
            r,
        };
        assert!((c.cost(&r, c.lambda) - dec.cost).abs() <= 1e-12 * dec.cost.abs().max(1.0));
        let dense = dense_best(&c, &d, &dec.setpoints, c.lambda);
        let short = Evaluated::short;
        assert!(
            short(&ours) <= short(&dense) + UNMET_TIE,
            "{class:?} step {i}: {} W unmet, the grid {} W ({m:?}, β {})",
            short(&ours),
            short(&dense),
            v.battery.beta
        );
        if (short(&ours) - short(&dense)).abs() <= UNMET_TIE {
            let gap = ours.cost - dense.cost;
            assert!(
                gap <= 1e-9 * dense.cost.abs().max(1e-3),
                "{class:?} step {i}: J {} against the grid's {} at P_em1 {} (ours {}; {m:?}, β {}, λ {}, μ {})",
                ours.cost,
                dense.cost,
                dense.sp.p_em1,
                ours.sp.p_em1,
                v.battery.beta,
                c.lambda,
                c.mu
            );
            worst = worst.max(gap);
        }
    }
    worst
}

#[test]
fn conventional_decisions_are_no_worse_than_a_dense_grid() {
    decides_no_worse_than_a_dense_grid(VehicleClass::Conventional, 0xC0 + 7, 600);
}

#[test]
fn series_decisions_are_no_worse_than_a_dense_grid() {
    decides_no_worse_than_a_dense_grid(VehicleClass::SeriesHev, 0x5E + 7, 600);
}

#[test]
fn parallel_decisions_are_no_worse_than_a_dense_grid() {
    decides_no_worse_than_a_dense_grid(VehicleClass::ParallelHev, 0x9A + 7, 600);
}

#[test]
fn the_series_screen_decides_as_every_power_in_the_plant() {
    let (kinds, _) = screened_decides_as_unscreened(VehicleClass::SeriesHev, 0x5E41);
    // Engine off, charging and the rest all occur.
    assert!(kinds.iter().all(|&n| n > 100), "{kinds:?}");
}

/// The S-HEV's screened powers from the e-line's lower hulls
/// (`Controller::series_powers`) are the dense scan's
/// (`Controller::series_powers_dense`), in its order, on 20 000 random
/// steps: battery powers without generation `(c, c_0)` and bounds that put
/// every crossing inside the e-line or beyond it, λ from below 0 to well
/// above λ*, wear; on a quarter of them λ makes two neighbouring table
/// powers tie (exactly, or within 10⁻¹³), where the hull's minimum is not
/// certified and the stretch is scanned.
#[test]
fn the_series_hull_screens_as_the_dense_scan() {
    let v = Vehicle::builtin(VehicleClass::SeriesHev, &data()).unwrap();
    let mut ctl = Controller::new(v.clone(), &data(), StrategyKind::Ecms).unwrap();
    let hulls = ctl.series_hulls.clone().unwrap();
    let eline = ctl.model.eline().unwrap().clone();
    let (gen, bat) = (v.generator.clone().unwrap(), v.battery.clone());
    let p_max = gen.p_max.min(eline.p_max());
    let n = (p_max / eline.dp()).floor() as usize;
    let power_of = |k: usize| if k <= n { k as f64 * eline.dp() } else { p_max };
    let fuels = eline.fuel_rates().to_vec();
    let mut rng = crate::testing::Rng(0x5E_4011);
    let (mut pushed, mut steps) = (0, 0);
    for i in 0..20_000 {
        let g_max = gen.p_g(p_max);
        let c = rng.range(-1.3 * g_max, 0.3 * g_max);
        let c_0 = c + rng.range(0.0, 0.6 * g_max);
        let lo = -rng.range(0.0, 0.8 * g_max);
        let hi = rng.range(0.0, 0.8 * g_max);
        ctl.mu = if rng.next() < 0.3 {
            rng.range(0.0, 5e-5)
        } else {
            0.0
        };
        let mut lambda = rng.range(-5e-5, 4e-4);
        if i % 4 == 0 {
            // λ on the slope between two neighbouring table powers, on the
            // charging side: J_k = J_k+1 up to rounding (or 10⁻¹³).
            let k = (rng.next() * (hulls.len() - 1) as f64) as usize;
            let slope = (fuels[k + 1] - fuels[k]) / eline.dp();
            let kappa = bat.eta_plus.min(1.0 / bat.eta_minus);
            lambda = slope / (gen.eta_g * kappa) + 0.5 * ctl.mu;
            if i % 8 == 0 {
                lambda *= 1.0 + 1e-13;
            }
        }
        let (mut dense, mut hull) = (Vec::new(), Vec::new());
        let powers = (0..=n + 1).map(|k| (k, power_of(k)));
        ctl.series_powers_dense(powers, &power_of, (c, c_0), (lo, hi), lambda, &mut |p| {
            dense.push(p)
        });
        ctl.series_powers(&hulls, n, &power_of, (c, c_0), (lo, hi), lambda, &mut |p| {
            hull.push(p)
        });
        let bits = |v: &[f64]| v.iter().map(|p| p.to_bits()).collect::<Vec<_>>();
        assert_eq!(
            bits(&hull),
            bits(&dense),
            "step {i}: c = {c}, c_0 = {c_0}, ({lo}, {hi}), λ = {lambda}, μ = {}",
            ctl.mu
        );
        pushed += hull.len();
        steps += 1;
    }
    // A handful of powers per step instead of the e-line's 1002.
    assert!(pushed < 16 * steps, "{pushed} powers in {steps} steps");
}

#[test]
fn the_split_screen_decides_as_the_full_search() {
    let (kinds, skipped) = screened_decides_as_unscreened(VehicleClass::PowerSplitHev, 0x5B11);
    assert!(kinds.iter().all(|&n| n > 100), "{kinds:?}");
    // The engine-on search is skipped on a good share of the steps.
    assert!(skipped > 150, "{skipped} of 3000 skipped");
}

#[test]
fn recoverable_soe_is_the_closed_form_where_no_limit_binds() {
    let mut v = Vehicle::builtin(VehicleClass::SeriesHev, &data()).unwrap();
    v.loads.p_l = 0.0;
    let m2 = v.machine2.as_mut().unwrap();
    m2.p_em_max = 1e9;
    v.battery.p_b_max = 1e9;
    let (dt, eta) = (&v.drivetrain, m2.eta_gm * v.battery.eta_plus);
    let speed = 20.0;
    // ∫₀^v r·(m·a − C_r·m·g − ½ρC_dA_d u²)·u du / a, a = 1 m/s².
    let f0 = dt.m * A_BRAKE - dt.c_r * dt.m * dt.g;
    let q = 0.5 * dt.rho * dt.c_d * dt.a_d;
    let e = v.regen_fraction * eta * (f0 * speed * speed / 2.0 - q * speed.powi(4) / 4.0) / A_BRAKE;
    let got = recoverable_soe(&v, speed);
    let want = e / v.battery.e_cap;
    assert!((got - want).abs() <= 1e-4 * want, "{got} vs {want}");
}

#[test]
fn recoverable_soe_grows_with_speed_and_is_zero_without_a_machine() {
    let v = Vehicle::builtin(VehicleClass::SeriesHev, &data()).unwrap();
    let mut last = 0.0;
    for k in 1..=40 {
        let x = recoverable_soe(&v, k as f64);
        assert!(x >= last, "{k} m/s");
        last = x;
    }
    assert!(last > 0.02 && last < 0.2, "{last}");
    assert_eq!(recoverable_soe(&v, 0.0), 0.0);
    assert_eq!(recoverable_soe(&v, f64::NAN), 0.0);
    let conv = Vehicle::builtin(VehicleClass::Conventional, &data()).unwrap();
    assert_eq!(recoverable_soe(&conv, 30.0), 0.0);
}

#[test]
fn the_pi_target_and_the_integral_band() {
    let v = Vehicle::builtin(VehicleClass::ParallelHev, &data()).unwrap();
    let mut c = Controller::new(v.clone(), &data(), StrategyKind::EcmsPi).unwrap();
    assert_eq!(c.pi, PiTuning::critical(v.battery.e_cap));
    assert_eq!(c.soe_target(0.75, 0.0), 0.75);
    let t = c.soe_target(0.75, 25.0);
    let want = 0.75 - recoverable_soe(&v, 25.0);
    assert!((t - want).abs() < 1e-4 && t < 0.75, "{t} vs {want}");
    // A long deficit: the integral term stops at the band.
    let m = Measurement {
        soe: 0.6,
        ..Measurement::default()
    };
    for _ in 0..10_000 {
        c.advance(&m, 0.75, 1.0);
    }
    let p = c.pi;
    let term = p.k / p.tau * c.integral();
    assert!((term - p.integral_max).abs() <= 1e-12, "{term}");
    let lam = c.lambda_hat(&m, 0.75);
    assert!((lam - (p.lambda_0 + p.k * 0.15 + p.integral_max)).abs() < 1e-15);
    // The thesis' tuning has no band and a fixed target.
    c.pi = PiTuning::thesis(v.battery.e_cap);
    c.set_integral(0.0);
    for _ in 0..10_000 {
        c.advance(&m, 0.75, 1.0);
    }
    assert!(c.integral() > 1000.0);
    assert_eq!(c.soe_target(0.75, 25.0), 0.75);
}
