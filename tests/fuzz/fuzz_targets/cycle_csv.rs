//! The cycle CSV reader on any bytes: a cycle or an error, never a panic;
//! a cycle it accepts samples to finite values.
#![no_main]
use libfuzzer_sys::fuzz_target;
use powernet::cycle::Cycle;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    if let Ok(c) = Cycle::from_csv_str(&text, "fuzz.csv") {
        for t in [c.t_start(), 0.5 * (c.t_start() + c.t_end()), c.t_end()] {
            let s = c.sample(t);
            assert!(s.v.is_finite() && s.distance.is_finite());
        }
    }
});
