use powernet::cycle::{BuiltinCycle, Cycle};
use powernet::plant::Plant;
use powernet::strategy::{Controller, Measurement, StrategyKind};
use powernet::vehicle::{Vehicle, VehicleClass};
use std::path::PathBuf;

fn main() {
    let data = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/data"));
    let c = Cycle::builtin(BuiltinCycle::Wltc3b, &data.join("cycles")).unwrap();
    let v = Vehicle::builtin(VehicleClass::SeriesHev, &data)
        .unwrap()
        .with_battery("nimh")
        .unwrap();
    for l in [8.4e-5, 8.5146e-5, 8.6e-5] {
        let mut k = Controller::new(v.clone(), &data, StrategyKind::Ecms).unwrap();
        k.lambda = l;
        let mut p = Plant::new(v.clone(), &data).unwrap();
        p.auto_gear = true;
        let mut segs = Vec::new();
        let (mut lo, mut hi) = (1.0f64, 0.0f64);
        for i in 0..1800 {
            let t = i as f64;
            c.segments_into(t, t + 1.0, &mut segs);
            let pv = p.preview(&segs);
            let m = Measurement::of(&p, &c, t, &pv);
            let d = k.decide(&m, 0.75, 1.0);
            p.step(&segs, &d.setpoints);
            k.advance(&m, 0.75, 1.0);
            lo = lo.min(p.soe());
            hi = hi.max(p.soe());
        }
        println!(
            "λ {l:.4e}: fuel {:.1} soe end {:.4} min {:.4} max {:.4} unmet {:.0}",
            p.m_fuel(),
            p.soe(),
            lo,
            hi,
            p.ledger.e_unmet
        );
    }
}
