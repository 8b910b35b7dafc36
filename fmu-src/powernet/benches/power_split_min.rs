//! Time per call of the S/P-HEV minimiser (3.102) against the 10 W grid:
//! `cargo bench -p powernet --bench power_split_min`.
//!
//! ~100 random operating points (traction and braking, 5..50 m/s,
//! λ ∈ \[2·10⁻⁵, 2·10⁻⁴\] g/J, loose and tight battery bounds) of the thesis'
//! S/P-HEV; plain `std::time::Instant`.

use powernet::engine::EngineMap;
use powernet::strategy::power_split::{MapFloors, PowerSplitModel, PsCandidate, Step};
use powernet::vehicle::{Vehicle, VehicleClass};
use std::hint::black_box;
use std::path::PathBuf;
use std::time::Instant;

use powernet::testing::Rng;

fn random_case(rng: &mut Rng) -> Step {
    let omega_r = 4.0 / 0.3 * rng.range(5.0, 50.0);
    let r = rng.next();
    let p_d = if r < 0.5 {
        rng.range(0.0, 50e3)
    } else if r < 0.65 {
        rng.range(40e3, 90e3)
    } else if r < 0.75 {
        rng.range(-500.0, 500.0)
    } else {
        rng.range(-40e3, 0.0)
    };
    let p_pt = if p_d < 0.0 { 0.6 * p_d } else { p_d };
    let lambda = rng.range(2e-5, 2e-4);
    let r = rng.next();
    let (lo, hi) = if r < 0.4 {
        (-25e3, 25e3)
    } else if r < 0.55 {
        (-25e3, 0.0)
    } else if r < 0.7 {
        (0.0, 25e3)
    } else if r < 0.85 {
        let x = rng.range(-2000.0, 2000.0);
        (x, x)
    } else {
        let x = rng.range(-5000.0, 5000.0);
        (x, x + rng.range(0.0, 1000.0))
    };
    Step {
        p_pt,
        omega_r,
        p_l: 645.0,
        p_b_lo: lo,
        p_b_hi: hi,
        lambda,
    }
}

fn main() {
    let data = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/data"));
    let v = Vehicle::builtin(VehicleClass::PowerSplitHev, &data).expect("vehicle");
    let map = EngineMap::saturn_1_9(&data)
        .expect("engine map")
        .scaled_to_power(v.engine.p_max);
    let floors = MapFloors::of(&map);
    let m = PowerSplitModel::of(&v, &map, &floors).expect("an S/P-HEV");
    let mut rng = Rng(0xBE7C_0001);
    let cases: Vec<Step> = (0..100).map(|_| random_case(&mut rng)).collect();

    // minimize: repeated for a stable time.
    let reps = 50;
    let mut fast: Vec<Option<PsCandidate>> = Vec::with_capacity(cases.len());
    let t0 = Instant::now();
    for r in 0..reps {
        for case in &cases {
            let c = m.minimize(black_box(case));
            if r == 0 {
                fast.push(c);
            }
            black_box(c);
        }
    }
    let t_min = t0.elapsed().as_secs_f64() / (reps * cases.len()) as f64;

    let t0 = Instant::now();
    let slow: Vec<Option<PsCandidate>> = cases
        .iter()
        .map(|case| black_box(m.minimize_grid(black_box(case), 10.0)))
        .collect();
    let t_grid = t0.elapsed().as_secs_f64() / cases.len() as f64;

    let (mut worst, mut feasible, mut disagree) = (f64::NEG_INFINITY, 0, 0);
    for ((a, g), case) in fast.iter().zip(&slow).zip(&cases) {
        match (a, g) {
            (Some(a), Some(g)) => {
                feasible += 1;
                // As the tests: relative to max(|J|, fuel rate, λ|P_s|, 1 mg/s).
                let lam = case.lambda;
                let scale = g
                    .cost
                    .abs()
                    .max(g.fuel_rate)
                    .max(lam * g.p_s.abs())
                    .max(1e-3);
                let d = (a.cost - g.cost) / scale;
                worst = worst.max(d);
            }
            (None, None) => {}
            _ => disagree += 1,
        }
    }
    println!(
        "power_split_min: {} points ({feasible} feasible, {disagree} feasibility disagreements)",
        cases.len()
    );
    println!("  minimize            {:10.2} µs/call", t_min * 1e6);
    println!("  minimize_grid(10 W) {:10.2} µs/call", t_grid * 1e6);
    println!("  ratio grid/minimize {:10.0}", t_grid / t_min);
    println!("  worst gap minimize vs grid (relative, > 0: minimize worse) {worst:.3e}");
}
