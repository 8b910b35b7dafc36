//! `fmu-pack [--out DIR] [MODEL ...]`: builds the release binary and writes
//! `target/fmu/<modelIdentifier>.fmu` for every model description (or the
//! listed ones).

use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    let mut opts = fmu_packager::Options::new(fmu_packager::default_workspace());
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--out" => match args.next() {
                Some(d) => opts.out_dir = PathBuf::from(d),
                None => {
                    eprintln!("fmu-pack: --out needs a folder");
                    return ExitCode::from(2);
                }
            },
            "-h" | "--help" => {
                println!("usage: fmu-pack [--out DIR] [MODEL ...]\nBuilds the release cdylib and writes DIR/<MODEL>.fmu (default DIR: target/fmu) for each model description in modelDescription/.");
                return ExitCode::SUCCESS;
            }
            m => opts.only.push(m.to_owned()),
        }
    }
    match fmu_packager::build_and_package(&opts) {
        Ok(paths) => {
            for p in paths {
                println!("{}", p.display());
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("fmu-pack: {e}");
            ExitCode::FAILURE
        }
    }
}
