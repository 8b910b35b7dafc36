//! The `extern "C"` symbols themselves, under the standard's names: each
//! forwards to its safe implementation in [`crate::ffi`].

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
