//! The packager: builds the release `cdylib` of the FMU models and writes one
//! FMI 2.0 co-simulation archive per model description,
//! `target/fmu/<modelIdentifier>.fmu`, holding
//!
//! * `modelDescription.xml` with its GUID (hashed from the source XML, as
//!   the binary has it) and `generationDateAndTime` filled in;
//! * `binaries/linux64/<modelIdentifier>.so`;
//! * `resources/`: the data the models read (driving cycles, …) with their
//!   licence notes, copied from `fmu-src/powernet/data/`;
//! * `documentation/index.html`: what the FMU is, its variables with units
//!   and defaults, and how to run it with fmpy.

mod docs;

pub mod ssp;

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Package of the FMU models (the workspace's root package).
pub const MODELS_PACKAGE: &str = "powernet-fmus";
/// File name of its `cdylib` on Linux.
pub const CDYLIB_FILE: &str = "libpowernet_fmus.so";

/// Where things are and what to build.
#[derive(Debug, Clone)]
pub struct Options {
    /// The workspace root (holds `Cargo.toml` and `modelDescription/`).
    pub workspace: PathBuf,
    /// Cargo's target folder.
    pub target_dir: PathBuf,
    /// Where the `.fmu` files go (default `target/fmu`).
    pub out_dir: PathBuf,
    /// Model identifiers to package; empty: all.
    pub only: Vec<String>,
    /// `generationDateAndTime`; default: `SOURCE_DATE_EPOCH` or now.
    pub generation_date_and_time: String,
}

impl Options {
    /// Defaults for the workspace at `workspace`.
    pub fn new(workspace: impl Into<PathBuf>) -> Self {
        let workspace = workspace.into();
        let target_dir = std::env::var_os("CARGO_TARGET_DIR")
            .map(PathBuf::from)
            .unwrap_or_else(|| workspace.join("target"));
        let seconds = std::env::var("SOURCE_DATE_EPOCH")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or_else(|| {
                std::time::SystemTime::now()
                    .duration_since(std::time::UNIX_EPOCH)
                    .map_or(0, |d| d.as_secs())
            });
        Options {
            out_dir: target_dir.join("fmu"),
            target_dir,
            workspace,
            only: Vec::new(),
            generation_date_and_time: model_description::format_utc(seconds),
        }
    }
}

/// The workspace this crate was built in (for tests and the CLI).
pub fn default_workspace() -> PathBuf {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    p.canonicalize().unwrap_or(p)
}

/// Builds the release `cdylib` with cargo and returns its path.
pub fn build_cdylib(opts: &Options) -> Result<PathBuf, String> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let status = Command::new(cargo)
        .arg("build")
        .arg("--release")
        .arg("--lib")
        .arg("-p")
        .arg(MODELS_PACKAGE)
        .arg("--manifest-path")
        .arg(opts.workspace.join("Cargo.toml"))
        .arg("--target-dir")
        .arg(&opts.target_dir)
        .status()
        .map_err(|e| format!("cannot run cargo: {e}"))?;
    if !status.success() {
        return Err(format!("cargo build of {MODELS_PACKAGE} failed ({status})"));
    }
    let so = opts.target_dir.join("release").join(CDYLIB_FILE);
    if so.is_file() {
        Ok(so)
    } else {
        Err(format!("cargo built no {}", so.display()))
    }
}

/// One model description found in `modelDescription/`.
pub struct Source {
    pub path: PathBuf,
    pub text: String,
    pub md: model_description::ModelDescription,
}

impl Source {
    pub fn model_identifier(&self) -> &str {
        self.md
            .co_simulation
            .as_ref()
            .map_or("", |c| c.model_identifier.as_str())
    }
}

/// Reads and checks every model description of the workspace.
pub fn sources(workspace: &Path) -> Result<Vec<Source>, String> {
    let dir = workspace.join("modelDescription");
    let mut paths: Vec<PathBuf> = std::fs::read_dir(&dir)
        .map_err(|e| format!("{}: {e}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "xml"))
        .collect();
    paths.sort();
    paths
        .into_iter()
        .map(|path| {
            let text =
                std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
            let md =
                model_description::parse(&text).map_err(|e| format!("{}: {e}", path.display()))?;
            model_description::validate(&md, &text)
                .map_err(|e| format!("{}: {e}", path.display()))?;
            Ok(Source { path, text, md })
        })
        .collect()
}

/// Every file below `dir`, relative to it, sorted.
fn files_below(dir: &Path) -> Result<Vec<PathBuf>, String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).map_err(|e| format!("{}: {e}", d.display()))? {
            let p = e.map_err(|e| e.to_string())?.path();
            if p.is_dir() {
                stack.push(p);
            } else if let Ok(rel) = p.strip_prefix(dir) {
                out.push(rel.to_path_buf());
            }
        }
    }
    out.sort();
    Ok(out)
}

/// Folder whose content becomes each FMU's `resources/`.
pub fn resource_dir(workspace: &Path) -> PathBuf {
    workspace.join("fmu-src/powernet/data")
}

/// Writes the `.fmu` of one model with the binary `so`.
pub fn write_fmu(source: &Source, so: &Path, opts: &Options) -> Result<PathBuf, String> {
    let id = source.model_identifier();
    std::fs::create_dir_all(&opts.out_dir)
        .map_err(|e| format!("{}: {e}", opts.out_dir.display()))?;
    let out = opts.out_dir.join(format!("{id}.fmu"));
    let xml = model_description::fill_placeholders(&source.text, &opts.generation_date_and_time);
    let binary = std::fs::read(so).map_err(|e| format!("{}: {e}", so.display()))?;
    let resources = resource_dir(&opts.workspace);
    let html = docs::index_html(&source.md, &model_description::guid_of(&source.text));

    let tmp = out.with_extension("fmu.partial");
    let file = File::create(&tmp).map_err(|e| format!("{}: {e}", tmp.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let deflate = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644);
    let exe = deflate.unix_permissions(0o755);
    let z = |e: zip::result::ZipError| format!("{}: {e}", tmp.display());
    let io = |e: std::io::Error| format!("{}: {e}", tmp.display());

    zip.start_file("modelDescription.xml", deflate).map_err(z)?;
    zip.write_all(xml.as_bytes()).map_err(io)?;
    zip.add_directory("binaries/", exe).map_err(z)?;
    zip.add_directory("binaries/linux64/", exe).map_err(z)?;
    zip.start_file(format!("binaries/linux64/{id}.so"), exe)
        .map_err(z)?;
    zip.write_all(&binary).map_err(io)?;
    zip.add_directory("resources/", exe).map_err(z)?;
    let mut dirs = std::collections::BTreeSet::new();
    for rel in files_below(&resources)? {
        let name = rel.to_string_lossy().replace('\\', "/");
        if let Some(parent) = rel.parent().filter(|p| !p.as_os_str().is_empty()) {
            let d = format!("resources/{}/", parent.to_string_lossy());
            if dirs.insert(d.clone()) {
                zip.add_directory(d, exe).map_err(z)?;
            }
        }
        let bytes =
            std::fs::read(resources.join(&rel)).map_err(|e| format!("{}: {e}", rel.display()))?;
        zip.start_file(format!("resources/{name}"), deflate)
            .map_err(z)?;
        zip.write_all(&bytes).map_err(io)?;
    }
    zip.add_directory("documentation/", exe).map_err(z)?;
    zip.start_file("documentation/index.html", deflate)
        .map_err(z)?;
    zip.write_all(html.as_bytes()).map_err(io)?;
    zip.finish().map_err(z)?;
    std::fs::rename(&tmp, &out).map_err(|e| format!("{}: {e}", out.display()))?;
    Ok(out)
}

/// Builds the binary and writes every selected FMU; returns their paths.
pub fn build_and_package(opts: &Options) -> Result<Vec<PathBuf>, String> {
    let all = sources(&opts.workspace)?;
    for wanted in &opts.only {
        if !all.iter().any(|s| s.model_identifier() == wanted) {
            return Err(format!(
                "no model description for `{wanted}` in modelDescription/"
            ));
        }
    }
    let so = build_cdylib(opts)?;
    let mut out: Vec<PathBuf> = all
        .iter()
        .filter(|s| opts.only.is_empty() || opts.only.iter().any(|o| o == s.model_identifier()))
        .map(|s| write_fmu(s, &so, opts))
        .collect::<Result<_, _>>()?;
    // The systems of the classes whose FMUs are there.
    out.extend(ssp::write_all(&opts.out_dir)?);
    Ok(out)
}
