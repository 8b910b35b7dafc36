//! The `powernet` command line: `--help` on every subcommand, usage errors
//! that name the bad flag or value with exit status 2, and a small run.

use std::process::Command;

fn powernet(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_powernet"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn every_subcommand_has_help_and_usage_errors_exit_2() {
    for sub in ["lambda-star", "dp", "qp", "ehorizon", "map"] {
        let o = powernet(&[sub, "--help"]);
        assert!(o.status.success(), "{sub} --help");
        assert!(
            String::from_utf8_lossy(&o.stdout).contains("Usage"),
            "{sub}"
        );
    }
    assert!(powernet(&["--help"]).status.success());
    let o = powernet(&["dp", "--class", "boat"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("boat"));
    let o = powernet(&["dp", "--class", "series_hev", "--grid", "5"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--grid"));
    let o = powernet(&["lambda-star", "--class", "series_hev", "--step", "-1"]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(powernet(&[]).status.code(), Some(2));
}

#[test]
fn a_map_is_written() {
    let dir = std::env::temp_dir().join(format!("powernet-cli-map-{}", std::process::id()));
    let o = powernet(&[
        "map",
        "--class",
        "series_hev",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let grid = std::fs::read_to_string(dir.join("engine_map.csv")).unwrap();
    assert!(grid.starts_with("omega_rad_s,tau_nm") && grid.lines().count() > 100);
    let _ = std::fs::remove_dir_all(&dir);
}
