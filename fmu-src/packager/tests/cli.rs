//! `cargo fmu`'s command line (`fmu-pack`): `--help` exits 0, an unknown
//! flag is a usage error (exit status 2) that names it.

use std::process::Command;

#[test]
fn help_and_a_bad_flag() {
    let exe = env!("CARGO_BIN_EXE_fmu-pack");
    let o = Command::new(exe).arg("--help").output().unwrap();
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stdout).contains("Usage"));
    let o = Command::new(exe).arg("--bogus").output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--bogus"));
}
