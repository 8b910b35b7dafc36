//! The FMU-state format on any bytes: the envelope (`unseal`: magic,
//! version, GUID, length, checksum) and then the typed reader driven by the
//! bytes themselves; errors, never a panic.
#![no_main]
use fmi2_export::state::{seal, unseal, StateReader};
use libfuzzer_sys::fuzz_target;

const GUID: &str = "{fuzz}";

fn read_all(payload: &[u8]) {
    let mut r = StateReader::new(payload);
    // The first bytes choose the sequence of reads, as a model's read_state would.
    for &op in payload.iter().take(16) {
        let ok = match op % 9 {
            0 => r.f64().is_ok(),
            1 => r.i32().is_ok(),
            2 => r.u32().is_ok(),
            3 => r.u64().is_ok(),
            4 => r.u8().is_ok(),
            5 => r.bool().is_ok(),
            6 => r.bytes().is_ok(),
            7 => r.string().is_ok(),
            _ => r.f64s().is_ok(),
        };
        if !ok {
            return;
        }
    }
    let _ = r.finish();
}

fuzz_target!(|data: &[u8]| {
    // Foreign bytes through the envelope, and the bytes sealed as a payload.
    if let Ok(p) = unseal(GUID, data) {
        read_all(p);
    }
    let sealed = seal(GUID, data);
    let p = unseal(GUID, &sealed).expect("a sealed payload unseals");
    assert_eq!(p, data);
    read_all(p);
});
