//! The co-simulation state machine of FMI 2.0 (section 4.2.4): its states,
//! and one table that gives every exported fmi2 function its name and the
//! states in which a host may call it.

use std::fmt;

/// States of the FMI 2.0 co-simulation state machine (section 4.2.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum FmiState {
    Instantiated = 1,
    InitializationMode = 2,
    StepComplete = 3,
    StepInProgress = 4,
    StepFailed = 5,
    StepCanceled = 6,
    Terminated = 7,
    Error = 8,
    Fatal = 9,
}

impl FmiState {
    /// Every state, in the order of their numbers.
    const ALL: [FmiState; 9] = [
        FmiState::Instantiated,
        FmiState::InitializationMode,
        FmiState::StepComplete,
        FmiState::StepInProgress,
        FmiState::StepFailed,
        FmiState::StepCanceled,
        FmiState::Terminated,
        FmiState::Error,
        FmiState::Fatal,
    ];

    const fn bit(self) -> u16 {
        1 << (self as u8)
    }

    /// The state numbered `b` (as an FMU state stores it).
    pub(crate) fn from_u8(b: u8) -> Option<Self> {
        Self::ALL.into_iter().find(|s| *s as u8 == b)
    }
}

/// The set of `states` as a bit mask.
const fn mask(states: &[FmiState]) -> u16 {
    let mut r = 0;
    let mut i = 0;
    while i < states.len() {
        r |= states[i].bit();
        i += 1;
    }
    r
}

/// The table: one row per exported function, `Name => [allowed states]`.
/// The name of the C symbol is `fmi2` followed by the row's name.
macro_rules! functions {
    ($($(#[$doc:meta])* $f:ident => [$($s:ident),* $(,)?];)+) => {
        /// Every fmi2 function the layer exports (the common and the
        /// co-simulation API of FMI 2.0).
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum Function {
            $($(#[$doc])* $f,)+
        }

        impl Function {
            /// The standard's name of the function, e.g. `"fmi2DoStep"`.
            pub const fn name(self) -> &'static str {
                match self {
                    $(Function::$f => concat!("fmi2", stringify!($f)),)+
                }
            }

            /// The states in which the function may be called, as a bit
            /// mask (each computed at compile time).
            const fn allowed(self) -> u16 {
                use FmiState::*;
                match self {
                    $(Function::$f => const { mask(&[$($s),*]) },)+
                }
            }
        }
    };
}

functions! {
    /// Called without an instance, at any time.
    GetTypesPlatform => [
        Instantiated, InitializationMode, StepComplete, StepInProgress, StepFailed,
        StepCanceled, Terminated, Error, Fatal,
    ];
    /// Called without an instance, at any time.
    GetVersion => [
        Instantiated, InitializationMode, StepComplete, StepInProgress, StepFailed,
        StepCanceled, Terminated, Error, Fatal,
    ];
    SetDebugLogging => [
        Instantiated, InitializationMode, StepComplete, StepInProgress, StepFailed,
        StepCanceled, Terminated, Error,
    ];
    /// Creates the instance; there is no state to check yet.
    Instantiate => [
        Instantiated, InitializationMode, StepComplete, StepInProgress, StepFailed,
        StepCanceled, Terminated, Error, Fatal,
    ];
    /// The standard leaves a `Fatal` instance nothing; freeing it is still
    /// allowed so that a host can release its memory.
    FreeInstance => [
        Instantiated, InitializationMode, StepComplete, StepFailed, StepCanceled,
        Terminated, Error, Fatal,
    ];
    SetupExperiment => [Instantiated];
    EnterInitializationMode => [Instantiated];
    ExitInitializationMode => [InitializationMode];
    Terminate => [StepComplete, StepFailed, StepCanceled];
    Reset => [
        Instantiated, InitializationMode, StepComplete, StepFailed, StepCanceled,
        Terminated, Error,
    ];
    GetReal => [InitializationMode, StepComplete, StepFailed, StepCanceled, Terminated, Error];
    GetInteger => [InitializationMode, StepComplete, StepFailed, StepCanceled, Terminated, Error];
    GetBoolean => [InitializationMode, StepComplete, StepFailed, StepCanceled, Terminated, Error];
    GetString => [InitializationMode, StepComplete, StepFailed, StepCanceled, Terminated, Error];
    SetReal => [Instantiated, InitializationMode, StepComplete];
    SetInteger => [Instantiated, InitializationMode, StepComplete];
    SetBoolean => [Instantiated, InitializationMode, StepComplete];
    SetString => [Instantiated, InitializationMode, StepComplete];
    GetFMUstate => [
        Instantiated, InitializationMode, StepComplete, StepFailed, StepCanceled,
        Terminated, Error,
    ];
    SetFMUstate => [
        Instantiated, InitializationMode, StepComplete, StepFailed, StepCanceled,
        Terminated, Error,
    ];
    FreeFMUstate => [
        Instantiated, InitializationMode, StepComplete, StepFailed, StepCanceled,
        Terminated, Error,
    ];
    SerializedFMUstateSize => [
        Instantiated, InitializationMode, StepComplete, StepFailed, StepCanceled,
        Terminated, Error,
    ];
    SerializeFMUstate => [
        Instantiated, InitializationMode, StepComplete, StepFailed, StepCanceled,
        Terminated, Error,
    ];
    DeSerializeFMUstate => [
        Instantiated, InitializationMode, StepComplete, StepFailed, StepCanceled,
        Terminated, Error,
    ];
    GetDirectionalDerivative => [
        InitializationMode, StepComplete, StepFailed, StepCanceled, Terminated, Error,
    ];
    SetRealInputDerivatives => [Instantiated, InitializationMode, StepComplete];
    GetRealOutputDerivatives => [StepComplete, StepFailed, StepCanceled, Terminated, Error];
    DoStep => [StepComplete];
    CancelStep => [StepInProgress];
    GetStatus => [StepComplete, StepInProgress, StepFailed, Terminated];
    GetRealStatus => [StepComplete, StepInProgress, StepFailed, Terminated];
    GetIntegerStatus => [StepComplete, StepInProgress, StepFailed, Terminated];
    GetBooleanStatus => [StepComplete, StepInProgress, StepFailed, Terminated];
    GetStringStatus => [StepComplete, StepInProgress, StepFailed, Terminated];
}

impl Function {
    /// May the function be called in `state`?
    pub const fn allows(self, state: FmiState) -> bool {
        self.allowed() & state.bit() != 0
    }
}

/// The standard's name, as [`Function::name`].
impl fmt::Display for Function {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_allowed_states_come_from_the_table() {
        assert_eq!(Function::DoStep.name(), "fmi2DoStep");
        assert_eq!(
            Function::DeSerializeFMUstate.to_string(),
            "fmi2DeSerializeFMUstate"
        );
        assert!(Function::DoStep.allows(FmiState::StepComplete));
        assert!(!Function::DoStep.allows(FmiState::Instantiated));
        assert!(Function::FreeInstance.allows(FmiState::Fatal));
        assert!(!Function::Reset.allows(FmiState::Fatal));
        assert!(!Function::SetDebugLogging.allows(FmiState::Fatal));
        for b in 1..=9 {
            assert_eq!(FmiState::from_u8(b).map(|s| s as u8), Some(b));
        }
        assert_eq!(FmiState::from_u8(0), None);
        assert_eq!(FmiState::from_u8(10), None);
    }
}
