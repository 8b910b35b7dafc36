//! Co-simulation proper: `fmi2DoStep`, the status queries, and the
//! functions the FMUs do not provide (derivatives, cancelling a step).

use crate::ffi::call::with_instance;
use crate::instance::Instance;
use crate::machine::Function;
use crate::types::{
    Fmi2Boolean, Fmi2Component, Fmi2Status, Status, FMI2_LAST_SUCCESSFUL_TIME, FMI2_TERMINATED,
};
use std::ffi::c_int;

/// `fmi2DoStep`.
///
/// # Safety
/// `c` is null or a live instance.
pub unsafe fn do_step(c: Fmi2Component, t: f64, h: f64, _no_set_prior: Fmi2Boolean) -> Fmi2Status {
    // SAFETY: per the contract.
    unsafe { with_instance(c, Function::DoStep, |i| i.do_step(t, h)) }
}

/// `fmi2GetStatus`, `fmi2GetRealStatus`, …: steps are synchronous, so only
/// `fmi2LastSuccessfulTime` (Real) and `fmi2Terminated` (Boolean, always
/// false) have values; the other kinds return `fmi2Discard` as the
/// standard says for a status that is not available.
///
/// # Safety
/// `value` is writable.
pub unsafe fn get_status<T>(
    c: Fmi2Component,
    function: Function,
    kind: c_int,
    value: *mut T,
    answer: impl FnOnce(&Instance, c_int) -> Option<T>,
) -> Fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        with_instance(c, function, |i| {
            let Some(out) = value.as_mut() else {
                return i.fail(&format!("{function}: value is null"));
            };
            match answer(i, kind) {
                Some(v) => {
                    *out = v;
                    Status::Ok
                }
                None => {
                    i.logger.log(
                        Status::Discard,
                        "logStatusWarning",
                        &format!("{function}: status kind {kind} is not available: fmi2DoStep never returns fmi2Pending"),
                    );
                    Status::Discard
                }
            }
        })
    }
}

/// The last successful communication point, for `fmi2GetRealStatus`.
pub fn real_status(i: &Instance, kind: c_int) -> Option<f64> {
    (kind == FMI2_LAST_SUCCESSFUL_TIME).then(|| i.last_successful_time())
}

/// `fmi2Terminated` for `fmi2GetBooleanStatus`: the FMU never asks to stop.
pub fn boolean_status(_: &Instance, kind: c_int) -> Option<Fmi2Boolean> {
    (kind == FMI2_TERMINATED).then_some(0)
}

/// A function the FMU does not provide (its capability flag is false):
/// `fmi2Error` with a message, after the state check.
///
/// # Safety
/// `c` is null or a live instance.
pub unsafe fn unsupported(c: Fmi2Component, function: Function, why: &str) -> Fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        with_instance(c, function, |i| {
            i.fail(&format!("{function}: not supported: {why}"))
        })
    }
}
