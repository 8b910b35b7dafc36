//! What the integration tests share.

use std::path::PathBuf;
use std::sync::OnceLock;

/// Builds every FMU and the SSPs once per test binary; returns target/fmu.
pub fn fmu_dir() -> &'static PathBuf {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let opts = fmu_packager::Options::new(fmu_packager::default_workspace());
        let paths = fmu_packager::build_and_package(&opts).expect("package the FMUs");
        paths[0].parent().unwrap().to_owned()
    })
}
