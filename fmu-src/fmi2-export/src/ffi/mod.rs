//! The C side: the FMI 2.0 types, and one safe implementation per fmi2
//! function, which [`crate::export_fmi2!`] exports under the standard's
//! names.
//!
//! Every implementation checks its pointers, runs under `catch_unwind`
//! (a panic becomes `fmi2Fatal`, logged, and the instance refuses everything
//! but `fmi2FreeInstance` from then on), and checks the state machine.
//!
//! The implementations come in groups: the life of an instance
//! ([`instantiate`], [`free_instance`], [`set_debug_logging`],
//! [`setup_experiment`] and the state transitions), values ([`get_real`],
//! [`set_real`], …), FMU state ([`get_fmu_state`], …) and co-simulation
//! ([`do_step`], the status queries, the functions not provided). All of
//! them run through one entry that finds the instance, checks the state
//! for the [`Function`](crate::Function) and catches panics.

mod call;
mod cosim;
mod factory;
mod fmu_state;
mod lifecycle;
mod symbols;
mod values;

pub use crate::types::{
    CallbackFunctions, Fmi2Boolean, Fmi2Component, Fmi2FmuState, Fmi2Status, Fmi2ValueReference,
    LoggerFn, Status, FMI2_COSIMULATION, FMI2_DO_STEP_STATUS, FMI2_LAST_SUCCESSFUL_TIME,
    FMI2_PENDING_STATUS, FMI2_TERMINATED,
};
pub use cosim::{boolean_status, do_step, get_status, real_status, unsupported};
pub use factory::{Factory, ModelFactory};
pub use fmu_state::{
    de_serialize_fmu_state, free_fmu_state, get_fmu_state, serialize_fmu_state,
    serialized_fmu_state_size, set_fmu_state,
};
pub use lifecycle::{
    enter_initialization_mode, exit_initialization_mode, free_instance, get_types_platform,
    get_version, instantiate, reset, set_debug_logging, setup_experiment, terminate,
};
pub use values::{
    get_boolean, get_integer, get_real, get_string, set_boolean, set_integer, set_real, set_string,
};
