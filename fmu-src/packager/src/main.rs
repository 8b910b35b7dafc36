//! `fmu-pack [--out DIR] [MODEL ...]` (`cargo fmu`): builds the release
//! binary and writes `target/fmu/<modelIdentifier>.fmu` for every model
//! description (or the listed ones), and the systems `<Class>.ssp`.

use clap::Parser;
use std::path::PathBuf;
use std::process::ExitCode;

/// Builds the release cdylib and writes DIR/MODEL.fmu for each model
/// description in modelDescription/ (and the systems CLASS.ssp).
#[derive(Parser)]
#[command(name = "fmu-pack", version)]
struct Cli {
    /// Where the FMUs go (default: target/fmu).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Model identifiers to package (default: all).
    models: Vec<String>,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let mut opts = fmu_packager::Options::new(fmu_packager::default_workspace());
    if let Some(d) = cli.out {
        opts.out_dir = d;
    }
    opts.only = cli.models;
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
