//! `fmi2Get…` and `fmi2Set…` of `Real`, `Integer`, `Boolean` and `String`
//! values: the host's arrays checked, then the instance's value paths.

use crate::ffi::call::{c_str, slice, slice_mut, with_instance};
use crate::machine::Function;
use crate::types::{Fmi2Boolean, Fmi2Component, Fmi2Status};
use std::ffi::{c_char, c_int};

macro_rules! getter {
    ($(#[$doc:meta])* $name:ident, $f:ident, $t:ty, $method:ident) => {
        $(#[$doc])*
        /// # Safety
        /// `vr` and `value` hold `nvr` elements.
        pub unsafe fn $name(c: Fmi2Component, vr: *const u32, nvr: usize, value: *mut $t) -> Fmi2Status {
            // SAFETY: per the contract.
            unsafe {
                with_instance(c, Function::$f, |i| {
                    match (slice(vr, nvr), slice_mut(value, nvr)) {
                        (Some(vr), Some(out)) => i.$method(vr, out),
                        _ => i.fail(&format!("{}: vr[] or value[] is null", Function::$f)),
                    }
                })
            }
        }
    };
}

macro_rules! setter {
    ($(#[$doc:meta])* $name:ident, $f:ident, $t:ty, $method:ident) => {
        $(#[$doc])*
        /// # Safety
        /// `vr` and `value` hold `nvr` elements.
        pub unsafe fn $name(c: Fmi2Component, vr: *const u32, nvr: usize, value: *const $t) -> Fmi2Status {
            // SAFETY: per the contract.
            unsafe {
                with_instance(c, Function::$f, |i| {
                    match (slice(vr, nvr), slice(value, nvr)) {
                        (Some(vr), Some(v)) => i.$method(vr, v),
                        _ => i.fail(&format!("{}: vr[] or value[] is null", Function::$f)),
                    }
                })
            }
        }
    };
}

getter!(/// `fmi2GetReal`.
    get_real, GetReal, f64, get_real);
getter!(/// `fmi2GetInteger`.
    get_integer, GetInteger, c_int, get_integer);
getter!(/// `fmi2GetBoolean`.
    get_boolean, GetBoolean, Fmi2Boolean, get_boolean);
getter!(/// `fmi2GetString`.
    get_string, GetString, *const c_char, get_string);
setter!(/// `fmi2SetReal`.
    set_real, SetReal, f64, set_real);
setter!(/// `fmi2SetInteger`.
    set_integer, SetInteger, c_int, set_integer);
setter!(/// `fmi2SetBoolean`.
    set_boolean, SetBoolean, Fmi2Boolean, set_boolean);

/// `fmi2SetString`.
///
/// # Safety
/// `vr` and `value` hold `nvr` elements; each value is a C string.
pub unsafe fn set_string(
    c: Fmi2Component,
    vr: *const u32,
    nvr: usize,
    value: *const *const c_char,
) -> Fmi2Status {
    let f = Function::SetString;
    // SAFETY: per the contract.
    unsafe {
        with_instance(c, f, |i| {
            let (Some(vr), Some(ptrs)) = (slice(vr, nvr), slice(value, nvr)) else {
                return i.fail(&format!("{f}: vr[] or value[] is null"));
            };
            let mut values = Vec::with_capacity(nvr);
            for (k, p) in ptrs.iter().enumerate() {
                match c_str(*p) {
                    Some(s) => values.push(s.to_owned()),
                    None => return i.fail(&format!("{f}: value[{k}] is null or not UTF-8")),
                }
            }
            i.set_string(vr, &values)
        })
    }
}
