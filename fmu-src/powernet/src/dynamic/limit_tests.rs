//! The quasi-static limit (issue's check of thesis 2.2 against 2.1): with
//! the dynamics made stiff — a rigid drive shaft, no tire slip, massless
//! wheels and gearbox, lossless gears, a quick engine and instant shifts,
//! and a driver whose feed-forward is the reference's own acceleration — the
//! forward plant burns what the quasi-static plant burns under the same
//! setpoints.

use super::chassis::ChassisParams;
use super::conventional::PowertrainParams;
use super::driver::DriverParams;
use super::plant::ForwardConventional;
use crate::cycle::{BuiltinCycle, Cycle};
use crate::engine::EngineMap;
use crate::plant::{Plant, Setpoints};
use crate::testing::data_dir;
use crate::vehicle::{Vehicle, VehicleClass};

/// The conventional drive train made stiff.
fn stiff() -> (ChassisParams, PowertrainParams, DriverParams) {
    let mut c = ChassisParams {
        j_w: 1e-3,
        j_r: 1e-3,
        j_t: 1e-4,
        k_s: 1e5,
        d_s: 20.0,
        ..ChassisParams::default()
    };
    // Five times the slip stiffness on a quarter of the relaxation length:
    // stiffer still, and the midpoint rule rings on the modes (a tenfold
    // tire and shaft loss) without changing the fuel.
    c.tire.b *= 5.0;
    c.tire.sigma = 0.05;
    // The crankshaft keeps its inertia: a massless one under the idle-speed
    // control is a mode far stiffer than the sub-step, which the midpoint
    // rule keeps bounded but not damped (it rings, and burns 29 % more).
    let p = PowertrainParams {
        j_g: 1e-4,
        t_e: 0.01,
        eta_g: [1.0; 5],
        eta_fd: 1.0,
        c_spin: 0.0,
        launch_factor: 1.0,
        ..PowertrainParams::default()
    };
    let d = DriverParams {
        t_preview: 0.01,
        k_p: 10.0,
        k_i: 25.0,
        t_launch: 0.05,
        t_shift: 0.01,
        t_engage: 0.01,
        ..DriverParams::default()
    };
    (c, p, d)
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
