//! Tests of the electric machines, the generator and the alternator.

use super::alternator::RPM;
use super::*;
use serde::de::value::{Error as DeError, MapDeserializer};
use serde::Deserialize;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

fn isg() -> ElectricMachine {
    ElectricMachine::from_electric_limits(0.8, 0.8, -5000.0, 5000.0)
}

#[test]
fn machine_follows_2_9_and_its_inverse() {
    let m = ElectricMachine {
        eta_mm: 0.85,
        eta_gm: 0.9,
        p_em_min: -10e3,
        p_em_max: 12e3,
    };
    assert_eq!(m.validate(), Ok(()));
    // Generator mode: P_em = P_e/η_gm; motor mode: P_em = η_mm P_e.
    assert!(rel(m.p_em_of_p_e(900.0), 1000.0) < 1e-15);
    assert!(rel(m.p_em_of_p_e(-1000.0), -850.0) < 1e-15);
    assert_eq!(m.p_em_of_p_e(0.0), 0.0);
    for k in -50..=50 {
        let p = 317.0 * k as f64;
        assert!((m.p_e_of_p_em(m.p_em_of_p_e(p)) - p).abs() <= 1e-12 * p.abs());
        assert!((m.p_em_of_p_e(m.p_e_of_p_em(p)) - p).abs() <= 1e-12 * p.abs());
        assert!(m.loss(p) >= 0.0);
        assert!((m.loss(p) - (p - m.p_e_of_p_em(p)).abs()).abs() < 1e-9);
    }
    assert_eq!(m.clamp(20e3), 12e3);
    assert_eq!(m.clamp(-20e3), -10e3);
    assert_eq!(m.clamp(500.0), 500.0);
    assert_eq!(m.clamp(f64::NAN), 0.0);
    assert_eq!(m.p_em_of_p_e(f64::NAN), 0.0);
    assert_eq!(m.loss(f64::NAN), 0.0);
}

#[test]
fn machine_limits_from_the_electric_side() {
    // 4.1.2: ±5 kW electric, η = 0.8 → −4000 ≤ P_em ≤ 6250 W.
    let m = isg();
    assert!((m.p_em_min + 4000.0).abs() < 1e-9);
    assert!((m.p_em_max - 6250.0).abs() < 1e-9);
    assert!((m.p_e_of_p_em(m.p_em_max) - 5000.0).abs() < 1e-9);
    assert!((m.p_e_of_p_em(m.p_em_min) + 5000.0).abs() < 1e-9);
}

#[test]
fn machine_validate_names_the_field() {
    crate::testing::assert_refusals_name(
        isg,
        ElectricMachine::validate,
        &[
            ("eta_mm", |m| m.eta_mm = 1.2),
            ("eta_gm", |m| m.eta_gm = 0.0),
            ("eta_gm", |m| m.eta_gm = f64::NAN),
            ("p_em_min", |m| m.p_em_min = 10.0),
            ("p_em_max", |m| m.p_em_max = -10.0),
        ],
    );
}

#[test]
fn generator_3_5() {
    let g = Generator {
        eta_g: 0.9,
        p_max: 50e3,
    };
    assert_eq!(g.validate(), Ok(()));
    assert!(rel(g.p_g(10e3), 9e3) < 1e-15);
    assert!(rel(g.p_mg_of_p_g(g.p_g(12_345.0)), 12_345.0) < 1e-15);
    assert!(rel(g.loss(10e3), 1e3) < 1e-12);
    assert_eq!(g.p_g(-5.0), 0.0);
    assert_eq!(g.loss(-5.0), 0.0);
    assert_eq!(g.p_g(f64::NAN), 0.0);
    assert_eq!(g.clamp(60e3), 50e3);
    assert_eq!(g.clamp(-1.0), 0.0);
    assert_eq!(g.clamp(f64::NAN), 0.0);
    let bad = Generator {
        eta_g: 1.1,
        p_max: 1.0,
    };
    assert!(bad.validate().expect_err("eta").contains("eta_g"));
    let bad = Generator {
        eta_g: 0.9,
        p_max: 0.0,
    };
    assert!(bad.validate().expect_err("p_max").contains("p_max"));
}

#[test]
fn alternator_preset_is_valid_and_sized() {
    let a = Alternator::mondeo_like();
    assert_eq!(a.validate(), Ok(()));
    let p = a.params();
    // Rated: 120 A at 6000 alternator rpm = 1644 W.
    let w_rated = p.omega_rated / p.pulley_ratio;
    assert!(
        (a.p_e_max(w_rated) - 1644.0).abs() < 10.0,
        "{}",
        a.p_e_max(w_rated)
    );
    // Nothing below cut-in (1000 alternator rpm = 370 engine rpm).
    assert_eq!(a.p_e_max(300.0 * RPM), 0.0);
    assert_eq!(a.p_e_max(0.0), 0.0);
    // Output rises with speed to ≈ 1.86 kW.
    let mut last = 0.0;
    for n in 0..=70 {
        let pm = a.p_e_max(100.0 * n as f64 * RPM);
        assert!(pm >= last);
        last = pm;
    }
    assert!((1800.0..1900.0).contains(&last), "{last}");
    // Speeds beyond the map and NaN are defined.
    assert_eq!(a.p_e_max(1e9), a.p_e_max(a.omega_engine_max()));
    assert_eq!(a.p_g(f64::NAN, f64::NAN), a.p_g(0.0, 0.0));
    assert_eq!(a.p_g(-100.0, 200.0), a.p_g(0.0, 200.0));
}

#[test]
fn alternator_efficiency_in_the_normal_range() {
    let a = Alternator::mondeo_like();
    let (mut lo, mut hi) = (1.0_f64, 0.0_f64);
    for n in (1500..=4000).step_by(100) {
        let w = n as f64 * RPM;
        let pm = a.p_e_max(w);
        for f in 4..=20 {
            let p_e = 0.05 * f as f64 * pm; // 20 % .. 100 %
            let eta = a.efficiency(p_e, w);
            assert!((0.4..=0.8).contains(&eta), "{n} rpm, {p_e} W: {eta}");
            lo = lo.min(eta);
            hi = hi.max(eta);
        }
    }
    // The span is wide, as in the thesis (40–80 %).
    assert!(lo < 0.5 && hi > 0.7, "{lo}..{hi}");
}

#[test]
fn alternator_map_is_increasing_and_close_to_the_model() {
    let a = Alternator::mondeo_like();
    let p = a.params();
    for n in (0..=7000).step_by(50) {
        let w = n as f64 * RPM;
        let pm = a.p_e_max(w).max(500.0);
        let mut last = a.p_g(0.0, w);
        assert!(last > 0.0 || n == 0);
        for k in 1..=200 {
            let p_e = 1.2 * pm * k as f64 / 200.0;
            let y = a.p_g(p_e, w);
            assert!(y > last, "{n} rpm, {p_e} W");
            assert!(y > p_e);
            last = y;
            if n >= 800 && p_e <= a.p_e_max(w) && n as f64 * RPM <= a.omega_engine_max() {
                let model = p.p_g_model(p_e, a.omega_alt(w));
                assert!(rel(y, model) < 0.01, "{n} rpm, {p_e} W: {y} vs {model}");
            }
        }
    }
}

#[test]
fn alternator_inverse_is_the_largest_output_within_the_input() {
    // Against bisection of the map on random speeds, inputs and caps.
    let a = Alternator::mondeo_like();
    let mut rng = crate::testing::Rng(0xA17E);
    for _ in 0..5000 {
        let w = rng.range(0.0, 1.1 * a.omega_engine_max());
        let p_e_max = a.p_e_max(w);
        let hi = if rng.next() < 0.5 {
            p_e_max
        } else {
            rng.range(0.0, p_e_max)
        };
        let p_g = rng.range(0.5 * a.p_g(0.0, w), 1.2 * a.p_g(p_e_max, w) + 1.0);
        let x = a.p_e_of_p_g(p_g, w, hi);
        let reference = crate::numeric::largest_feasible(0.0, hi, |m| a.p_g(m, w) - p_g);
        assert!((0.0..=hi).contains(&x), "{x} outside [0, {hi}]");
        assert!(
            (x - reference).abs() <= 1e-9 * (1.0 + hi),
            "{x} vs {reference}"
        );
        if p_g >= a.p_g(0.0, w) {
            assert!(a.p_g(x, w) <= p_g + 1e-9);
        } else {
            assert_eq!(x, 0.0);
        }
    }
    let w = 200.0;
    assert_eq!(a.p_e_of_p_g(0.0, w, a.p_e_max(w)), 0.0);
    assert_eq!(a.p_e_of_p_g(1e9, w, 1000.0), 1000.0);
    assert_eq!(a.p_e_of_p_g(f64::NAN, w, 1000.0), 0.0);
    assert_eq!(a.p_e_of_p_g(1e9, w, f64::NAN), 0.0);
    // A table point is found exactly.
    let p = a.p_g(a.d_p * 7.0, w);
    assert!((a.p_e_of_p_g(p, w, a.p_e_max(w)) - 7.0 * a.d_p).abs() <= 1e-9);
}

#[test]
fn alternator_row_inversion_is_the_bisections_to_the_bit() {
    // The row's inversion (columns interpolated once per speed, the cell
    // found from the line through the row's ends, the crossing in closed
    // form) against the inversion at a speed and against bisection of the
    // map, on random speeds, inputs and caps; both the preset and a
    // bigger machine with another grid.
    let big = AlternatorParams {
        voltage: 48.0,
        i_rated: 250.0,
        ..AlternatorParams::mondeo_like()
    };
    for a in [Alternator::mondeo_like(), Alternator::new(big).unwrap()] {
        let mut rng = crate::testing::Rng(0x0A17_2025);
        for n in 0..20_000 {
            let w = rng.range(-1.0, 1.1 * a.omega_engine_max());
            let w = if n % 97 == 0 { f64::NAN } else { w };
            let at = a.at_speed(w);
            let row = a.row_at(w);
            let p_e_max = a.p_e_max(w);
            assert_eq!(a.p_e_max_at(&at).to_bits(), p_e_max.to_bits());
            let hi = match n % 4 {
                0 => p_e_max,
                1 => rng.range(0.0, p_e_max),
                2 => a.d_p * (rng.range(0.0, 48.0) as usize) as f64,
                _ => rng.range(-10.0, 1.2 * p_e_max + 1.0),
            };
            let p_g = match n % 3 {
                // On a column of the table.
                0 => a.p_g(a.d_p * (rng.range(0.0, 49.0) as usize) as f64, w),
                _ => rng.range(0.5 * a.p_g(0.0, w), 1.2 * a.p_g(p_e_max, w) + 1.0),
            };
            let p_g_hi = a.p_g(hi, w);
            assert_eq!(a.p_g_at(hi, &at).to_bits(), p_g_hi.to_bits());
            let (x, y) = a.p_e_of_p_g_row(p_g, &row, hi, a.p_g(hi.max(0.0), w));
            let old = a.p_e_of_p_g(p_g, w, hi);
            assert_eq!(x.to_bits(), old.to_bits(), "{w} rad/s, {p_g} W, cap {hi} W");
            assert_eq!(y.to_bits(), a.p_g(x, w).to_bits());
            assert_eq!(a.p_e_of_p_g_at(p_g, &at, hi).to_bits(), old.to_bits());
            let cap = hi.max(0.0);
            let reference = crate::numeric::largest_feasible(0.0, cap, |m| a.p_g(m, w) - p_g);
            assert!(
                (x - reference).abs() <= 1e-9 * (1.0 + cap),
                "{x} vs {reference}"
            );
        }
    }
}

#[test]
fn alternator_losses_large_at_low_power_and_superlinear_at_high() {
    let a = Alternator::mondeo_like();
    let w = 2000.0 * RPM;
    let pm = a.p_e_max(w);
    // Friction etc. at zero output.
    assert!(a.p_g(0.0, w) > 50.0);
    // Marginal input per W rises with output (convex).
    let slope = |x: f64| (a.p_g(x + 20.0, w) - a.p_g(x, w)) / 20.0;
    assert!(slope(0.9 * pm) > slope(0.1 * pm) * 1.1);
    assert!(slope(0.1 * pm) > 1.0);
}

#[test]
fn alternator_quadratic_fit_6_17() {
    let a = Alternator::mondeo_like();
    for n in (800..=6000).step_by(200) {
        let w = n as f64 * RPM;
        let [g2, g1, g0] = a.quadratic_fit(w);
        assert!(g2 > 0.0 && g1 > 1.0 && g0 > 0.0, "{n}: {g2} {g1} {g0}");
        let pm = a.p_e_max(w);
        for k in 0..=100 {
            let p_e = pm * k as f64 / 100.0;
            let fit = (g2 * p_e + g1) * p_e + g0;
            let y = a.p_g(p_e, w);
            assert!(rel(fit, y) < 0.03, "{n} rpm, {p_e} W: {fit} vs {y}");
        }
    }
    assert_eq!(a.quadratic_fit(0.0), [0.0, 0.0, a.p_g(0.0, 0.0)]);
}

#[test]
fn alternator_validate_names_the_field() {
    crate::testing::assert_refusals_name(
        AlternatorParams::mondeo_like,
        |p| Alternator::new(p.clone()),
        &[
            ("voltage", |p| p.voltage = 0.0),
            ("pulley_ratio", |p| p.pulley_ratio = f64::NAN),
            ("omega_rated", |p| p.omega_rated = p.omega_cut_in),
            ("omega_max", |p| p.omega_max = 0.5 * p.omega_rated),
            ("r_stator", |p| p.r_stator = -0.1),
            ("i_field_max", |p| p.i_field_max = 0.1),
            ("k_windage", |p| p.k_windage = f64::INFINITY),
        ],
    );
}

/// The preset's fields as (name, value) pairs, in declaration order.
fn preset_fields() -> Vec<(&'static str, f64)> {
    let p = AlternatorParams::mondeo_like();
    vec![
        ("voltage", p.voltage),
        ("pulley_ratio", p.pulley_ratio),
        ("i_rated", p.i_rated),
        ("omega_rated", p.omega_rated),
        ("omega_cut_in", p.omega_cut_in),
        ("omega_knee", p.omega_knee),
        ("omega_max", p.omega_max),
        ("t_friction", p.t_friction),
        ("k_windage", p.k_windage),
        ("k_hysteresis", p.k_hysteresis),
        ("k_eddy", p.k_eddy),
        ("r_stator", p.r_stator),
        ("v_rectifier", p.v_rectifier),
        ("i_field_min", p.i_field_min),
        ("i_field_max", p.i_field_max),
    ]
}

fn from_fields(fields: Vec<(&'static str, f64)>) -> Result<Alternator, DeError> {
    Alternator::deserialize(MapDeserializer::<_, DeError>::new(fields.into_iter()))
}

#[test]
fn alternator_deserialises_from_its_parameters() {
    let a = from_fields(preset_fields()).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(a, Alternator::mondeo_like());
    let mut extra = preset_fields();
    extra.push(("colour", 1.0));
    let e = from_fields(extra).expect_err("unknown field").to_string();
    assert!(e.contains("colour"), "{e}");
    let mut bad = preset_fields();
    bad[0].1 = -13.7;
    let e = from_fields(bad).expect_err("bad voltage").to_string();
    assert!(e.contains("voltage"), "{e}");
}

#[test]
#[ignore = "prints the alternator's numbers"]
fn alternator_print_numbers() {
    let a = Alternator::mondeo_like();
    for n in [800, 1000, 1500, 2000, 3000, 4000, 5000, 6000] {
        let w = n as f64 * RPM;
        let pm = a.p_e_max(w);
        let etas: Vec<String> = [0.1, 0.2, 0.5, 0.8, 1.0]
            .iter()
            .map(|f| format!("{:.3}", a.efficiency(f * pm, w)))
            .collect();
        let [g2, g1, g0] = a.quadratic_fit(w);
        println!(
            "{n} rpm: P_e,max {pm:.0} W, P_g(0) {:.1} W, eta(10/20/50/80/100 %) {}, fit [{g2:.4e}, {g1:.4}, {g0:.2}]",
            a.p_g(0.0, w),
            etas.join(" ")
        );
    }
}
