//! The worker pool of `swap` and `sweep` (`fmu_master::isolate`): a cell
//! whose controller FMU aborts, segfaults or hangs reports the signal or the
//! timeout in its own row while the other cells complete; two cells of an
//! FMU that is not safe to run twice in one process complete side by side;
//! the command line's help and usage errors. The misbehaving FMUs are built
//! here from `misbehaving.c` with the C compiler (cc) and the interface of
//! the series HEV's controller (needs `cargo fmu` first).

use fmu_master::isolate::{Job, Pool};
use fmu_master::study::{self, SwapCase};
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

fn fmu_dir() -> PathBuf {
    std::env::var_os("FMU_DIR").map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../target/fmu"),
        PathBuf::from,
    )
}

/// The FMU `<dir>/<id>.fmu`: the series HEV controller's model description
/// under the model identifier `id`, with `misbehaving.c` built in `mode`.
fn misbehaving(dir: &Path, id: &str, mode: u32) -> PathBuf {
    let src = std::fs::File::open(fmu_dir().join("SeriesHevEm.fmu")).expect("cargo fmu first");
    let mut zip = zip::ZipArchive::new(src).unwrap();
    let mut xml = String::new();
    zip.by_name("modelDescription.xml")
        .unwrap()
        .read_to_string(&mut xml)
        .unwrap();
    let xml = xml.replace(
        "modelIdentifier=\"SeriesHevEm\"",
        &format!("modelIdentifier=\"{id}\""),
    );
    let so = dir.join(format!("{id}.so"));
    let c = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/misbehaving.c");
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let st = Command::new(cc)
        .args(["-shared", "-fPIC", "-O1", &format!("-DMODE={mode}"), "-o"])
        .arg(&so)
        .arg(&c)
        .status()
        .expect("a C compiler");
    assert!(st.success(), "cc failed on {}", c.display());
    let path = dir.join(format!("{id}.fmu"));
    let mut z = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
    let opts = zip::write::SimpleFileOptions::default();
    z.start_file("modelDescription.xml", opts).unwrap();
    z.write_all(xml.as_bytes()).unwrap();
    z.start_file(format!("binaries/linux64/{id}.so"), opts)
        .unwrap();
    z.write_all(&std::fs::read(&so).unwrap()).unwrap();
    z.finish().unwrap();
    path
}

fn scratch(tag: &str) -> PathBuf {
    let d = fmu_master::scratch_dir(&format!("test-{tag}"));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The swap cell of `controller` on the series HEV plant, NEDC, ECMS + PI.
fn job(controller: PathBuf) -> Job {
    let case = SwapCase {
        controller,
        plant: fmu_dir().join("SeriesHevPlant.fmu"),
        cycle: ("NEDC".into(), 1, 1180.0),
        strategy: ("ecms_pi".into(), 3),
        schedule_file: None,
        parameters: Vec::new(),
    };
    Job {
        system: study::swap_system(&case),
        root: PathBuf::from("/"),
    }
}

fn pool(workers: usize, timeout: f64) -> Pool {
    Pool {
        exe: PathBuf::from(env!("CARGO_BIN_EXE_fmu-master")),
        workers,
        timeout,
        step: 1.0,
        label: "test".into(),
    }
}

#[test]
fn a_crashing_or_hanging_fmu_fails_only_its_own_cell() {
    let dir = scratch("misbehaving");
    let good = fmu_dir().join("SeriesHevEm.fmu");
    let jobs = [
        job(good.clone()),
        job(misbehaving(&dir, "aborts", 1)),
        job(misbehaving(&dir, "segfaults", 2)),
        job(misbehaving(&dir, "hangs", 3)),
        job(good),
    ];
    let t0 = Instant::now();
    let out = pool(2, 5.0).run(&jobs);
    let wall = t0.elapsed().as_secs_f64();
    for k in [0, 4] {
        assert!(out[k].error.is_none(), "{:?}", out[k]);
        // The series HEV's PI run (docs/controller.md).
        assert!((out[k].m_fuel - 496.2).abs() < 0.05, "{:?}", out[k]);
    }
    let err = |k: usize| out[k].error.clone().unwrap_or_default();
    assert!(err(1).contains("signal 6 (SIGABRT)"), "{}", err(1));
    assert!(err(2).contains("signal 11 (SIGSEGV)"), "{}", err(2));
    assert!(err(3).contains("timed out after 5 s"), "{}", err(3));
    // The hang cost its timeout once, not the whole run.
    assert!(wall < 20.0, "{wall} s");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_fmu_not_safe_twice_in_a_process_runs_on_two_workers() {
    let dir = scratch("global-state");
    let fmu = misbehaving(&dir, "shares_a_global", 4);
    // Two instances of it in one process free its buffer twice: the worker
    // of such a cell dies (SIGABRT) and says so.
    let twice = fmu_master::ssd::SystemDescription {
        name: "twice".into(),
        components: ["a", "b"]
            .map(|n| fmu_master::ssd::Component {
                name: n.into(),
                source: fmu.display().to_string(),
                ..Default::default()
            })
            .to_vec(),
        stop_time: Some(10.0),
        ..Default::default()
    };
    let o = &pool(1, 60.0).run(&[Job {
        system: twice,
        root: PathBuf::from("/"),
    }])[0];
    assert!(
        o.error.as_deref().unwrap_or("").contains("signal 6"),
        "{o:?}"
    );
    // One instance per cell, two cells on two workers: both complete.
    let out = pool(2, 60.0).run(&[job(fmu.clone()), job(fmu)]);
    for o in &out {
        assert!(o.error.is_none(), "{o:?}");
        // Its zero setpoints leave the series HEV on battery alone: fuel 0,
        // the SOE falls.
        assert_eq!(o.m_fuel, 0.0, "{o:?}");
        assert!(o.soe_end < o.soe_0, "{o:?}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_command_line_helps_and_names_a_bad_flag() {
    let exe = env!("CARGO_BIN_EXE_fmu-master");
    for args in [
        &["--help"][..],
        &["run", "--help"],
        &["swap", "--help"],
        &["sweep", "--help"],
    ] {
        let o = Command::new(exe).args(args).output().unwrap();
        assert!(o.status.success(), "{args:?}");
        assert!(
            String::from_utf8_lossy(&o.stdout).contains("Usage"),
            "{args:?}"
        );
    }
    let o = Command::new(exe)
        .args(["swap", "--plants", "x.fmu", "--bogus", "1"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--bogus"));
    let o = Command::new(exe)
        .args([
            "swap",
            "--controllers",
            "a.fmu",
            "--plants",
            "b.fmu",
            "--cycles",
            "Mars",
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("Mars"));
    // A parameter set in every cell: a component's name, and a variable
    // some FMU of the group has.
    let fmus = fmu_dir();
    let swap_set = |set: &str| {
        Command::new(exe)
            .args(["swap", "--controllers"])
            .arg(fmus.join("SeriesHevEm.fmu"))
            .arg("--plants")
            .arg(fmus.join("SeriesHevPlant.fmu"))
            .args(["--strategies", "baseline", "--set", set])
            .output()
            .unwrap()
    };
    for bad in ["start_penalty=0.3", "controller.no_such_thing=1"] {
        let o = swap_set(bad);
        assert_eq!(o.status.code(), Some(2), "{bad}");
        assert!(String::from_utf8_lossy(&o.stderr).contains(bad.split('=').next().unwrap()));
    }
    let o = swap_set("controller.start_penalty=0.3");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = Command::new(exe).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
}
