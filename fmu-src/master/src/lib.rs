//! An FMI 2.0 co-simulation master (no model code linked in): it unpacks
//! any co-simulation `.fmu`, reads its `modelDescription.xml`, loads
//! `binaries/linux64/<modelIdentifier>.so`, wires a system of FMUs from an
//! SSP's `SystemStructure.ssd` by variable name, checks it before the first
//! step (missing variables, causality, type and unit mismatches, a binary
//! that does not load, a refused GUID), and steps it without a one-step
//! delay ([`system`]). The CLI `fmu-master` runs a system and writes a CSV.

/// The model-description types the master reads (re-exported for its users).
pub use model_description::schema;

pub mod contract;
pub mod fmu;
pub mod isolate;
pub mod ssd;
pub mod study;
pub mod system;

use std::fmt;

/// An error of the master, with the component, connection or variable it
/// concerns in its text.
#[derive(Clone, Debug, PartialEq)]
pub struct MasterError(pub String);

impl MasterError {
    pub fn new(msg: impl Into<String>) -> MasterError {
        MasterError(msg.into())
    }
}

impl fmt::Display for MasterError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for MasterError {}

/// A fresh folder name under the system's temporary directory:
/// `fmu-master-<tag>-<process>-<n>` (`n` counts the folders of the process).
pub fn scratch_dir(tag: &str) -> std::path::PathBuf {
    use std::sync::atomic::{AtomicU64, Ordering};
    static MADE: AtomicU64 = AtomicU64::new(0);
    std::env::temp_dir().join(format!(
        "fmu-master-{tag}-{}-{}",
        std::process::id(),
        MADE.fetch_add(1, Ordering::Relaxed)
    ))
}

/// Unpacks the archive `path` (an `what`: "FMU", "SSP") into `dir` and reads
/// its file `entry`; the errors name `path`.
pub(crate) fn unpack(
    path: &std::path::Path,
    dir: &std::path::Path,
    what: &str,
    entry: &str,
) -> Result<String, MasterError> {
    use std::io::Read;
    let at = |e: String| MasterError::new(format!("{}: {e}", path.display()));
    let file = std::fs::File::open(path).map_err(|e| at(format!("cannot open: {e}")))?;
    let mut zip =
        zip::ZipArchive::new(file).map_err(|e| at(format!("not an {what} (zip): {e}")))?;
    zip.extract(dir)
        .map_err(|e| at(format!("cannot unpack: {e}")))?;
    let mut text = String::new();
    std::fs::File::open(dir.join(entry))
        .and_then(|mut f| f.read_to_string(&mut text))
        .map_err(|e| at(format!("no {entry}: {e}")))?;
    Ok(text)
}

/// Runs the SSP at `path` (unpacked under the system's temporary folder).
pub fn run_ssp(
    path: &std::path::Path,
    opts: &system::RunOptions,
) -> Result<system::Results, MasterError> {
    let dir = scratch_dir("ssp");
    let result = (|| {
        let ssp = ssd::Ssp::open(path, &dir)?;
        let (fmus, _) = system::open(&ssp.system, &ssp.root)?;
        system::run(&ssp.system, &fmus, opts)
    })();
    let _ = std::fs::remove_dir_all(&dir);
    result
}
