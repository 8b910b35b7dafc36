//! The `cycle` enumeration shared by every FMU that plays a driving cycle
//! (`CycleKind` in the model descriptions: 1 NEDC, 2 WLTC class 3b,
//! 3 FTP-75, 4 UDDS, 5 HWFET, 6 file, 8 the mountain trip of thesis 5.3;
//! the plants' 7 is `external`), and where its data comes from.

use fmi2_export::{Context, ModelError};
use powernet::cycle::{BuiltinCycle, Cycle};

/// Sub-folder of the FMU's `resources/` that holds the cycle tables.
pub const RESOURCE_FOLDER: &str = "cycles";

/// Value of `CycleKind` that reads `cycle_file`.
pub const KIND_FILE: i32 = 6;

/// The built-in cycle of a `CycleKind` value (`None` for `file`).
pub fn builtin(kind: i32) -> Option<BuiltinCycle> {
    match kind {
        1 => Some(BuiltinCycle::Nedc),
        2 => Some(BuiltinCycle::Wltc3b),
        3 => Some(BuiltinCycle::Ftp75),
        4 => Some(BuiltinCycle::Udds),
        5 => Some(BuiltinCycle::Hwfet),
        8 => Some(BuiltinCycle::MountainTrip),
        _ => None,
    }
}

/// Loads the cycle that the parameters `cycle` and `cycle_file` select.
/// Errors name the file and, for a CSV that cannot be used, the line.
pub fn load(kind: i32, cycle_file: &str, ctx: &Context) -> Result<Cycle, ModelError> {
    if kind == KIND_FILE {
        if cycle_file.trim().is_empty() {
            return Err(ModelError::error("cycle = file, but cycle_file is empty"));
        }
        let path = ctx.resolve(cycle_file);
        return Cycle::from_csv_file(&path)
            .map_err(|e| ModelError::error(format!("cycle_file: {e}")));
    }
    let which = builtin(kind)
        .ok_or_else(|| ModelError::error(format!("cycle = {kind} is not a CycleKind")))?;
    let resources = ctx.resources.ok_or_else(|| {
        ModelError::error(format!(
            "cycle {} is read from the FMU's resources folder, but the host gave no fmuResourceLocation",
            which.name()
        ))
    })?;
    Cycle::builtin(which, &resources.join(RESOURCE_FOLDER))
        .map_err(|e| ModelError::error(e.to_string()))
}
