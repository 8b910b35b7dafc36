//! The C side: the FMI 2.0 types, and one safe implementation per fmi2 function,
//! which [`crate::export_fmi2!`] exports under the standard's names.
//!
//! Every implementation checks its pointers, runs under `catch_unwind`
//! (a panic becomes `fmi2Fatal`, logged, and the instance refuses everything
//! but `fmi2FreeInstance` from then on), and checks the state machine.

use crate::instance::{create, DynModel, Instance, INSTANCE_MAGIC};
use crate::logger::Logger;
use crate::machine::{FmiState, Function};
use crate::model::{InstantiateArgs, Model, ModelInfo, Variables};
use std::ffi::{c_char, c_int, c_void, CStr};

pub use crate::types::{
    CallbackFunctions, Fmi2Boolean, Fmi2Component, Fmi2FmuState, Fmi2Status, Fmi2ValueReference,
    LoggerFn, Status, FMI2_COSIMULATION, FMI2_DO_STEP_STATUS, FMI2_LAST_SUCCESSFUL_TIME,
    FMI2_PENDING_STATUS, FMI2_TERMINATED,
};
use std::marker::PhantomData;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Makes instances of one model; the registry of a binary is a list of them.
pub trait Factory: Sync {
    fn info(&self) -> &'static ModelInfo;
    #[doc(hidden)]
    fn creator(&self) -> fn(&InstantiateArgs) -> Result<Box<dyn DynModel>, String>;
}

/// The [`Factory`] of model type `M`.
pub struct ModelFactory<M>(PhantomData<fn() -> M>);

impl<M> ModelFactory<M> {
    pub const NEW: Self = ModelFactory(PhantomData);
}

impl<M: Model> Factory for ModelFactory<M> {
    fn info(&self) -> &'static ModelInfo {
        <M::Vars as Variables>::model_info()
    }
    fn creator(&self) -> fn(&InstantiateArgs) -> Result<Box<dyn DynModel>, String> {
        create::<M>
    }
}

fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        (*s).to_owned()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".into()
    }
}

/// # Safety
/// `p` is null or a C string valid for the call.
unsafe fn c_str<'a>(p: *const c_char) -> Option<&'a str> {
    if p.is_null() {
        None
    } else {
        // SAFETY: non-null, NUL-terminated by the caller's contract.
        unsafe { CStr::from_ptr(p) }.to_str().ok()
    }
}

/// A slice from a host array; `None` when `n > 0` and the pointer is null.
///
/// # Safety
/// A non-null `p` points to `n` valid elements.
unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: the host passes n elements at p.
        Some(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

/// # Safety
/// As [`slice`], for writing.
unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: the host passes room for n elements at p.
        Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

/// Runs `body` on the instance behind `c` after checking that the state
/// allows `function`, catching panics. A null or foreign `c` gives `fmi2Error` (nothing to log
/// through).
///
/// # Safety
/// `c` is null or a pointer returned by `fmi2Instantiate` and not yet freed.
unsafe fn with_instance(
    c: Fmi2Component,
    function: Function,
    body: impl FnOnce(&mut Instance) -> Status,
) -> Fmi2Status {
    if c.is_null() {
        return Status::Error as c_int;
    }
    let inst = c.cast::<Instance>();
    // SAFETY: per the contract, c came from fmi2Instantiate.
    if unsafe { (*inst).magic } != INSTANCE_MAGIC {
        return Status::Error as c_int;
    }
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: live instance; the host calls one instance from one thread at a time.
        let i = unsafe { &mut *inst };
        i.log_call(|| function.name().to_owned());
        match i.allow(function) {
            Ok(()) => body(i),
            Err(s) => s,
        }
    }));
    match result {
        Ok(s) => s as c_int,
        Err(p) => {
            // SAFETY: the instance memory is still valid after a panic inside the body.
            let i = unsafe { &mut *inst };
            i.state = FmiState::Fatal;
            let msg = panic_message(p.as_ref());
            let _ = catch_unwind(AssertUnwindSafe(|| {
                i.logger.log(
                    Status::Fatal,
                    "logStatusFatal",
                    &format!(
                        "{function}: internal error, the instance cannot be used any more: {msg}"
                    ),
                )
            }));
            Status::Fatal as c_int
        }
    }
}

/// `fmi2GetTypesPlatform`.
pub fn get_types_platform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`.
pub fn get_version() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2Instantiate`: picks the model whose GUID the host passes.
///
/// # Safety
/// Pointers as the FMI 2.0 standard says (strings NUL-terminated, `functions`
/// null or valid for the instance's lifetime).
#[allow(clippy::too_many_arguments)] // the arguments of fmi2Instantiate
pub unsafe fn instantiate(
    models: &[&dyn Factory],
    instance_name: *const c_char,
    fmu_type: c_int,
    fmu_guid: *const c_char,
    resource_location: *const c_char,
    functions: *const CallbackFunctions,
    visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    let f = Function::Instantiate;
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: per the contract.
        let (callback, env) = match unsafe { functions.as_ref() } {
            Some(f) => (f.logger, f.component_environment),
            None => (None, std::ptr::null_mut()),
        };
        // SAFETY: per the contract.
        let name = unsafe { c_str(instance_name) };
        let guid = unsafe { c_str(fmu_guid) };
        let location = unsafe { c_str(resource_location) };
        let shown_name = name.unwrap_or("?");
        let model = guid.and_then(|g| models.iter().find(|m| m.info().guid == g));
        let categories = model.map_or(&["logStatusError"][..], |m| m.info().log_categories);
        let logger = Logger::new(callback, env, shown_name, categories, logging_on != 0);
        let Some(model) = model else {
            let known: Vec<String> = models
                .iter()
                .map(|m| format!("{} {}", m.info().model_identifier, m.info().guid))
                .collect();
            logger.error(&format!(
                "{f}: GUID {} does not match this binary's model description ({})",
                guid.unwrap_or("(null)"),
                known.join(", ")
            ));
            return std::ptr::null_mut();
        };
        let Some(name) = name.filter(|n| !n.is_empty()) else {
            logger.error(&format!("{f}: instanceName is null or empty"));
            return std::ptr::null_mut();
        };
        if fmu_type != FMI2_COSIMULATION {
            logger.error(&format!(
                "{f}: {} is a co-simulation FMU; fmuType {fmu_type} is not supported",
                model.info().model_identifier
            ));
            return std::ptr::null_mut();
        }
        let resources = match location
            .filter(|l| !l.is_empty())
            .map(crate::uri::resource_path)
        {
            None => None,
            Some(Ok(p)) => Some(p),
            Some(Err(e)) => {
                logger.error(&format!("{f}: {e}"));
                return std::ptr::null_mut();
            }
        };
        let args = InstantiateArgs {
            instance_name: name.to_owned(),
            resources,
            visible: visible != 0,
        };
        match Instance::new(args, logger, model.creator()) {
            Ok(i) => Box::into_raw(Box::new(i)).cast::<c_void>(),
            Err((e, logger)) => {
                logger.error(&format!("{f}: {e}"));
                std::ptr::null_mut()
            }
        }
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// `fmi2FreeInstance`.
///
/// # Safety
/// `c` is null or a live instance; it is invalid afterwards.
pub unsafe fn free_instance(c: Fmi2Component) {
    // SAFETY: per the contract.
    let status = unsafe { with_instance(c, Function::FreeInstance, |_| Status::Ok) };
    if status == Status::Ok as c_int {
        let inst = c.cast::<Instance>();
        // SAFETY: allocated by Box::into_raw in instantiate; freed once.
        let _ = catch_unwind(AssertUnwindSafe(|| unsafe {
            (*inst).magic = 0;
            drop(Box::from_raw(inst));
        }));
    }
}

/// `fmi2SetDebugLogging`.
///
/// # Safety
/// `categories` holds `n` C strings.
pub unsafe fn set_debug_logging(
    c: Fmi2Component,
    on: Fmi2Boolean,
    n: usize,
    categories: *const *const c_char,
) -> Fmi2Status {
    let f = Function::SetDebugLogging;
    // SAFETY: per the contract.
    unsafe {
        with_instance(c, f, |i| {
            let Some(ptrs) = slice(categories, n) else {
                return i.fail(&format!("{f}: categories[] is null"));
            };
            let mut names = Vec::with_capacity(n);
            for p in ptrs {
                match c_str(*p) {
                    Some(s) => names.push(s.to_owned()),
                    None => return i.fail(&format!("{f}: a category is null or not UTF-8")),
                }
            }
            i.set_debug_logging(on != 0, &names)
        })
    }
}

/// `fmi2SetupExperiment`.
///
/// # Safety
/// `c` is null or a live instance.
pub unsafe fn setup_experiment(
    c: Fmi2Component,
    _tolerance_defined: Fmi2Boolean,
    _tolerance: f64,
    start_time: f64,
    stop_time_defined: Fmi2Boolean,
    stop_time: f64,
) -> Fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        with_instance(c, Function::SetupExperiment, |i| {
            i.setup_experiment(start_time, (stop_time_defined != 0).then_some(stop_time))
        })
    }
}

/// `fmi2EnterInitializationMode`.
///
/// # Safety
/// `c` is null or a live instance.
pub unsafe fn enter_initialization_mode(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        with_instance(
            c,
            Function::EnterInitializationMode,
            Instance::enter_initialization_mode,
        )
    }
}

/// `fmi2ExitInitializationMode`.
///
/// # Safety
/// `c` is null or a live instance.
pub unsafe fn exit_initialization_mode(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        with_instance(
            c,
            Function::ExitInitializationMode,
            Instance::exit_initialization_mode,
        )
    }
}

/// `fmi2Terminate`.
///
/// # Safety
/// `c` is null or a live instance.
pub unsafe fn terminate(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: per the contract.
    unsafe { with_instance(c, Function::Terminate, Instance::terminate) }
}

/// `fmi2Reset`.
///
/// # Safety
/// `c` is null or a live instance.
pub unsafe fn reset(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: per the contract.
    unsafe { with_instance(c, Function::Reset, Instance::reset) }
}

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

/// Exports the fmi2 symbols; used by [`crate::export_fmi2!`].
#[doc(hidden)]
#[macro_export]
macro_rules! __export_fmi2_symbols {
    ($models:ident) => {
        const _: () = {
            use ::std::ffi::{c_char, c_int};
            use $crate::ffi::{
                self as f, CallbackFunctions, Fmi2Boolean, Fmi2Component, Fmi2FmuState, Fmi2Status,
            };

            #[no_mangle]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                f::get_types_platform()
            }
            #[no_mangle]
            pub extern "C" fn fmi2GetVersion() -> *const c_char {
                f::get_version()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: Fmi2Component,
                on: Fmi2Boolean,
                n: usize,
                cats: *const *const c_char,
            ) -> Fmi2Status {
                unsafe { f::set_debug_logging(c, on, n, cats) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: *const c_char,
                ty: c_int,
                guid: *const c_char,
                res: *const c_char,
                cb: *const CallbackFunctions,
                visible: Fmi2Boolean,
                logging_on: Fmi2Boolean,
            ) -> Fmi2Component {
                unsafe { f::instantiate($models, name, ty, guid, res, cb, visible, logging_on) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
                unsafe { f::free_instance(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: Fmi2Component,
                tol_defined: Fmi2Boolean,
                tol: f64,
                start: f64,
                stop_defined: Fmi2Boolean,
                stop: f64,
            ) -> Fmi2Status {
                unsafe { f::setup_experiment(c, tol_defined, tol, start, stop_defined, stop) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Fmi2Component) -> Fmi2Status {
                unsafe { f::enter_initialization_mode(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Fmi2Component) -> Fmi2Status {
                unsafe { f::exit_initialization_mode(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Terminate(c: Fmi2Component) -> Fmi2Status {
                unsafe { f::terminate(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Reset(c: Fmi2Component) -> Fmi2Status {
                unsafe { f::reset(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetReal(
                c: Fmi2Component,
                vr: *const u32,
                n: usize,
                v: *mut f64,
            ) -> Fmi2Status {
                unsafe { f::get_real(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: Fmi2Component,
                vr: *const u32,
                n: usize,
                v: *mut c_int,
            ) -> Fmi2Status {
                unsafe { f::get_integer(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: Fmi2Component,
                vr: *const u32,
                n: usize,
                v: *mut Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe { f::get_boolean(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetString(
                c: Fmi2Component,
                vr: *const u32,
                n: usize,
                v: *mut *const c_char,
            ) -> Fmi2Status {
                unsafe { f::get_string(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(
                c: Fmi2Component,
                vr: *const u32,
                n: usize,
                v: *const f64,
            ) -> Fmi2Status {
                unsafe { f::set_real(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: Fmi2Component,
                vr: *const u32,
                n: usize,
                v: *const c_int,
            ) -> Fmi2Status {
                unsafe { f::set_integer(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: Fmi2Component,
                vr: *const u32,
                n: usize,
                v: *const Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe { f::set_boolean(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetString(
                c: Fmi2Component,
                vr: *const u32,
                n: usize,
                v: *const *const c_char,
            ) -> Fmi2Status {
                unsafe { f::set_string(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetFMUstate(
                c: Fmi2Component,
                s: *mut Fmi2FmuState,
            ) -> Fmi2Status {
                unsafe { f::get_fmu_state(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetFMUstate(
                c: Fmi2Component,
                s: Fmi2FmuState,
            ) -> Fmi2Status {
                unsafe { f::set_fmu_state(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeFMUstate(
                c: Fmi2Component,
                s: *mut Fmi2FmuState,
            ) -> Fmi2Status {
                unsafe { f::free_fmu_state(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: Fmi2Component,
                s: Fmi2FmuState,
                size: *mut usize,
            ) -> Fmi2Status {
                unsafe { f::serialized_fmu_state_size(c, s, size) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: Fmi2Component,
                s: Fmi2FmuState,
                out: *mut u8,
                size: usize,
            ) -> Fmi2Status {
                unsafe { f::serialize_fmu_state(c, s, out, size) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: Fmi2Component,
                b: *const u8,
                size: usize,
                s: *mut Fmi2FmuState,
            ) -> Fmi2Status {
                unsafe { f::de_serialize_fmu_state(c, b, size, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: Fmi2Component,
                _u: *const u32,
                _nu: usize,
                _k: *const u32,
                _nk: usize,
                _dk: *const f64,
                _du: *mut f64,
            ) -> Fmi2Status {
                unsafe {
                    f::unsupported(
                        c,
                        $crate::Function::GetDirectionalDerivative,
                        "providesDirectionalDerivative is false",
                    )
                }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: Fmi2Component,
                _vr: *const u32,
                _n: usize,
                _o: *const c_int,
                _v: *const f64,
            ) -> Fmi2Status {
                unsafe {
                    f::unsupported(
                        c,
                        $crate::Function::SetRealInputDerivatives,
                        "canInterpolateInputs is false; inputs are held over a step",
                    )
                }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: Fmi2Component,
                _vr: *const u32,
                _n: usize,
                _o: *const c_int,
                _v: *mut f64,
            ) -> Fmi2Status {
                unsafe {
                    f::unsupported(
                        c,
                        $crate::Function::GetRealOutputDerivatives,
                        "maxOutputDerivativeOrder is 0",
                    )
                }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DoStep(
                c: Fmi2Component,
                t: f64,
                h: f64,
                no_prior: Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe { f::do_step(c, t, h, no_prior) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2CancelStep(c: Fmi2Component) -> Fmi2Status {
                unsafe { f::unsupported(c, $crate::Function::CancelStep, "steps are synchronous") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: Fmi2Component,
                k: c_int,
                v: *mut c_int,
            ) -> Fmi2Status {
                unsafe { f::get_status(c, $crate::Function::GetStatus, k, v, |_, _| None) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: Fmi2Component,
                k: c_int,
                v: *mut f64,
            ) -> Fmi2Status {
                unsafe { f::get_status(c, $crate::Function::GetRealStatus, k, v, f::real_status) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: Fmi2Component,
                k: c_int,
                v: *mut c_int,
            ) -> Fmi2Status {
                unsafe { f::get_status(c, $crate::Function::GetIntegerStatus, k, v, |_, _| None) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: Fmi2Component,
                k: c_int,
                v: *mut Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe {
                    f::get_status(
                        c,
                        $crate::Function::GetBooleanStatus,
                        k,
                        v,
                        f::boolean_status,
                    )
                }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: Fmi2Component,
                k: c_int,
                v: *mut *const c_char,
            ) -> Fmi2Status {
                unsafe { f::get_status(c, $crate::Function::GetStringStatus, k, v, |_, _| None) }
            }
        };
    };
}
