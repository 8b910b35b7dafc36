//! A host's life cycle of the FMUs, to run under valgrind memcheck
//! (`tests/memcheck.sh`): `N` instantiate/free cycles of each FMU given
//! (with setup, initialization and a few steps every 100th time), then the
//! systems given (`.ssp`) over their whole cycle, twice, and the two runs
//! compared bit for bit.
//!
//! ```text
//! cargo run --release -p fmu-master --example memcheck -- N FMU… [SSP…]
//! ```

use fmu_master::fmu::Fmu;
use fmu_master::system::RunOptions;
use std::path::Path;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(n) = args.first().and_then(|s| s.parse::<usize>().ok()) else {
        eprintln!("usage: memcheck N FMU... [SSP...]");
        return ExitCode::from(2);
    };
    for path in args[1..].iter().filter(|p| p.ends_with(".fmu")) {
        let fmu = match Fmu::open(Path::new(path)) {
            Ok(f) => f,
            Err(e) => {
                eprintln!("memcheck: {e}");
                return ExitCode::FAILURE;
            }
        };
        for k in 0..n {
            let inst = match fmu.instantiate(&format!("i{k}"), None) {
                Ok(i) => i,
                Err(e) => {
                    eprintln!("memcheck: {e}");
                    return ExitCode::FAILURE;
                }
            };
            if k % 100 == 0 {
                let run = || -> Result<(), fmu_master::MasterError> {
                    inst.setup_experiment(0.0, None)?;
                    inst.enter_initialization_mode()?;
                    inst.exit_initialization_mode()?;
                    for s in 0..3 {
                        inst.do_step(s as f64, 1.0)?;
                    }
                    inst.terminate()
                };
                if let Err(e) = run() {
                    eprintln!("memcheck: {e}");
                    return ExitCode::FAILURE;
                }
            }
        }
        eprintln!("{path}: {n} instantiate/free cycles");
    }
    for path in args[1..].iter().filter(|p| p.ends_with(".ssp")) {
        let opts = RunOptions {
            step: 1.0,
            stop: None,
            record: vec![
                "plant.m_fuel".into(),
                "plant.SOE".into(),
                "controller.P_em1".into(),
            ],
        };
        let runs: Vec<_> = (0..2)
            .map(|_| fmu_master::run_ssp(Path::new(path), &opts))
            .collect();
        match (&runs[0], &runs[1]) {
            (Ok(a), Ok(b)) if a.error.is_none() && b.error.is_none() => {
                let same = a.rows.len() == b.rows.len()
                    && a.rows
                        .iter()
                        .zip(&b.rows)
                        .all(|(x, y)| x.iter().zip(y).all(|(p, q)| p.to_bits() == q.to_bits()));
                eprintln!(
                    "{path}: {} rows, fuel {:?} g, two runs bit-identical: {same}",
                    a.rows.len(),
                    a.last("plant.m_fuel")
                );
                if !same {
                    return ExitCode::FAILURE;
                }
            }
            (a, b) => {
                eprintln!(
                    "memcheck: {path}: {:?} / {:?}",
                    a.as_ref().err(),
                    b.as_ref().err()
                );
                return ExitCode::FAILURE;
            }
        }
    }
    ExitCode::SUCCESS
}
