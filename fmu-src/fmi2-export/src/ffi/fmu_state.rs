//! The FMU state functions: get, set and free a state, and its
//! serialization. A state the host holds is the serialized bytes of one
//! instance ([`crate::state`]), so all six share one code path.

use crate::ffi::call::{slice, slice_mut, with_instance};
use crate::machine::Function;
use crate::types::{Fmi2Component, Fmi2FmuState, Fmi2Status, Status};

/// The FMU state a host holds: the serialized bytes of one instance.
struct SavedState {
    magic: u64,
    bytes: Vec<u8>,
}

const SAVED_STATE_MAGIC: u64 = 0x504e_5354_4154_4531;

/// # Safety
/// `s` is null or a pointer from [`get_fmu_state`] / [`de_serialize_fmu_state`].
unsafe fn saved<'a>(s: Fmi2FmuState) -> Option<&'a mut SavedState> {
    // SAFETY: per the contract.
    let s = unsafe { s.cast::<SavedState>().as_mut()? };
    (s.magic == SAVED_STATE_MAGIC).then_some(s)
}

fn new_state(out: *mut Fmi2FmuState, bytes: Vec<u8>) {
    // SAFETY: out was checked non-null by the callers; a non-null *out is
    // a previous state to overwrite.
    unsafe {
        if let Some(old) = saved(*out) {
            old.bytes = bytes;
        } else {
            *out = Box::into_raw(Box::new(SavedState {
                magic: SAVED_STATE_MAGIC,
                bytes,
            }))
            .cast();
        }
    }
}

/// `fmi2GetFMUstate`.
///
/// # Safety
/// `state` points to a null or previously returned state.
pub unsafe fn get_fmu_state(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        with_instance(c, Function::GetFMUstate, |i| {
            if state.is_null() {
                return i.fail(&format!("{}: FMUstate is null", Function::GetFMUstate));
            }
            new_state(state, i.save());
            Status::Ok
        })
    }
}

/// `fmi2SetFMUstate`.
///
/// # Safety
/// `state` is null or a state of this FMU.
pub unsafe fn set_fmu_state(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    let f = Function::SetFMUstate;
    // SAFETY: per the contract.
    unsafe {
        with_instance(c, f, |i| match saved(state) {
            None => i.fail(&format!("{f}: FMUstate is null or not an FMU state")),
            Some(s) => match i.restore(&s.bytes) {
                Ok(()) => Status::Ok,
                Err(e) => i.fail(&format!("{f}: {e}")),
            },
        })
    }
}

/// `fmi2FreeFMUstate`.
///
/// # Safety
/// `state` points to a null or previously returned state.
pub unsafe fn free_fmu_state(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    let f = Function::FreeFMUstate;
    // SAFETY: per the contract.
    unsafe {
        with_instance(c, f, |i| {
            if state.is_null() {
                return i.fail(&format!("{f}: FMUstate is null"));
            }
            if (*state).is_null() {
                return Status::Ok;
            }
            match saved(*state) {
                None => i.fail(&format!("{f}: not an FMU state")),
                Some(s) => {
                    s.magic = 0;
                    drop(Box::from_raw((s as *mut SavedState).cast::<SavedState>()));
                    *state = std::ptr::null_mut();
                    Status::Ok
                }
            }
        })
    }
}

/// `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// `state` is a state of this FMU, `size` writable.
pub unsafe fn serialized_fmu_state_size(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        with_instance(c, Function::SerializedFMUstateSize, |i| {
            match (saved(state), size.as_mut()) {
                (Some(s), Some(size)) => {
                    *size = s.bytes.len();
                    Status::Ok
                }
                _ => i.fail(&format!(
                    "{}: FMUstate or size is null",
                    Function::SerializedFMUstateSize
                )),
            }
        })
    }
}

/// `fmi2SerializeFMUstate`.
///
/// # Safety
/// `out` has room for `size` bytes.
pub unsafe fn serialize_fmu_state(
    c: Fmi2Component,
    state: Fmi2FmuState,
    out: *mut u8,
    size: usize,
) -> Fmi2Status {
    let f = Function::SerializeFMUstate;
    // SAFETY: per the contract.
    unsafe {
        with_instance(c, f, |i| {
            let Some(s) = saved(state) else {
                return i.fail(&format!("{f}: FMUstate is null or not an FMU state"));
            };
            if size < s.bytes.len() {
                return i.fail(&format!(
                    "{f}: buffer of {size} bytes is smaller than the state ({} bytes, see fmi2SerializedFMUstateSize)",
                    s.bytes.len()
                ));
            }
            match slice_mut(out, s.bytes.len()) {
                Some(o) => {
                    o.copy_from_slice(&s.bytes);
                    Status::Ok
                }
                None => i.fail(&format!("{f}: serializedState is null")),
            }
        })
    }
}

/// `fmi2DeSerializeFMUstate`.
///
/// # Safety
/// `bytes` holds `size` bytes; `state` points to a null or previous state.
pub unsafe fn de_serialize_fmu_state(
    c: Fmi2Component,
    bytes: *const u8,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    let f = Function::DeSerializeFMUstate;
    // SAFETY: per the contract.
    unsafe {
        with_instance(c, f, |i| {
            let Some(b) = slice(bytes, size) else {
                return i.fail(&format!("{f}: serializedState is null"));
            };
            if state.is_null() {
                return i.fail(&format!("{f}: FMUstate is null"));
            }
            match i.check_bytes(b) {
                Ok(()) => {
                    new_state(state, b.to_vec());
                    Status::Ok
                }
                Err(e) => i.fail(&format!("{f}: {e}")),
            }
        })
    }
}
