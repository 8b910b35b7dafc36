//! The SSP system-description reader on any text: a system or an error,
//! never a panic; a system it reads writes back to XML it reads again.
#![no_main]
use fmu_master::ssd::SystemDescription;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    if let Ok(s) = SystemDescription::parse(&text) {
        let again = SystemDescription::parse(&s.to_xml()).expect("its own XML reads back");
        assert_eq!(again.components.len(), s.components.len());
        assert_eq!(again.connections.len(), s.connections.len());
    }
});
