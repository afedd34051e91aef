//! The state machines of FMI 2.0.4, Co-Simulation (section 4.2.4) and Model Exchange (section
//! 3.2.3), as one table: each function has the set of states in which it may be called, checked
//! in one place before it does anything. The two machines share Instantiated,
//! InitializationMode, Terminated, Error and Fatal; a Co-Simulation instance never reaches
//! EventMode or ContinuousTimeMode, a Model Exchange one never the Step* states, and each
//! interface's own functions also refuse an instance of the other (`api/model_exchange.rs`).

pub use fmu_core::call::{Call, State};

/// The instance functions of the API (fmi2GetTypesPlatform, fmi2GetVersion and fmi2Instantiate
/// take no instance and have no state to check).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum Function {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializedFmuStateSize,
    SerializeFmuState,
    DeSerializeFmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
}

const fn mask(states: &[State]) -> u16 {
    let mut m = 0;
    let mut i = 0;
    while i < states.len() {
        m |= states[i].bit();
        i += 1;
    }
    m
}

use State::*;

const ANY_BUT_FATAL: u16 = mask(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepInProgress,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
    EventMode,
    ContinuousTimeMode,
]);
/// Reset and the FMU-state functions: not while a step runs, not after a fatal error.
const RESETTABLE: u16 = mask(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
    EventMode,
    ContinuousTimeMode,
]);
/// Getters: once initialization has begun; in Error for debugging.
const READABLE: u16 = mask(&[
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
    EventMode,
    ContinuousTimeMode,
]);
/// fmi2SetReal (inputs, parameters as their variability allows; between events continuous-time
/// inputs only, which the core checks).
const WRITABLE: u16 = mask(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    EventMode,
    ContinuousTimeMode,
]);
/// fmi2SetInteger, fmi2SetBoolean, fmi2SetString: discrete values change at events only.
const WRITABLE_DISCRETE: u16 = mask(&[Instantiated, InitializationMode, StepComplete, EventMode]);
/// Model Exchange: the two modes between initialization and termination.
const EVENT_OR_CONTINUOUS: u16 = mask(&[EventMode, ContinuousTimeMode]);
/// fmi2GetEventIndicators, fmi2GetContinuousStates, fmi2GetDerivatives.
const ME_READABLE: u16 = mask(&[
    InitializationMode,
    EventMode,
    ContinuousTimeMode,
    Terminated,
    Error,
]);
/// Output derivatives: after initialization.
const OUTPUT_DERIVATIVES: u16 = mask(&[StepComplete, StepFailed, StepCanceled, Terminated, Error]);
/// The fmi2Get*Status family.
const STATUS: u16 = mask(&[StepComplete, StepInProgress, StepFailed, Terminated]);

impl Call for Function {
    fn name(self) -> &'static str {
        Function::name(self)
    }

    fn allowed_in(self, state: State) -> bool {
        Function::allowed_in(self, state)
    }

    const FREE_INSTANCE: &'static str = "fmi2FreeInstance";
}

impl Function {
    /// The name of the C function.
    pub fn name(self) -> &'static str {
        match self {
            Function::SetDebugLogging => "fmi2SetDebugLogging",
            Function::FreeInstance => "fmi2FreeInstance",
            Function::SetupExperiment => "fmi2SetupExperiment",
            Function::EnterInitializationMode => "fmi2EnterInitializationMode",
            Function::ExitInitializationMode => "fmi2ExitInitializationMode",
            Function::Terminate => "fmi2Terminate",
            Function::Reset => "fmi2Reset",
            Function::GetReal => "fmi2GetReal",
            Function::GetInteger => "fmi2GetInteger",
            Function::GetBoolean => "fmi2GetBoolean",
            Function::GetString => "fmi2GetString",
            Function::SetReal => "fmi2SetReal",
            Function::SetInteger => "fmi2SetInteger",
            Function::SetBoolean => "fmi2SetBoolean",
            Function::SetString => "fmi2SetString",
            Function::GetFmuState => "fmi2GetFMUstate",
            Function::SetFmuState => "fmi2SetFMUstate",
            Function::FreeFmuState => "fmi2FreeFMUstate",
            Function::SerializedFmuStateSize => "fmi2SerializedFMUstateSize",
            Function::SerializeFmuState => "fmi2SerializeFMUstate",
            Function::DeSerializeFmuState => "fmi2DeSerializeFMUstate",
            Function::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            Function::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Function::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Function::DoStep => "fmi2DoStep",
            Function::CancelStep => "fmi2CancelStep",
            Function::GetStatus => "fmi2GetStatus",
            Function::GetRealStatus => "fmi2GetRealStatus",
            Function::GetIntegerStatus => "fmi2GetIntegerStatus",
            Function::GetBooleanStatus => "fmi2GetBooleanStatus",
            Function::GetStringStatus => "fmi2GetStringStatus",
            Function::EnterEventMode => "fmi2EnterEventMode",
            Function::NewDiscreteStates => "fmi2NewDiscreteStates",
            Function::EnterContinuousTimeMode => "fmi2EnterContinuousTimeMode",
            Function::CompletedIntegratorStep => "fmi2CompletedIntegratorStep",
            Function::SetTime => "fmi2SetTime",
            Function::SetContinuousStates => "fmi2SetContinuousStates",
            Function::GetDerivatives => "fmi2GetDerivatives",
            Function::GetEventIndicators => "fmi2GetEventIndicators",
            Function::GetContinuousStates => "fmi2GetContinuousStates",
            Function::GetNominalsOfContinuousStates => "fmi2GetNominalsOfContinuousStates",
        }
    }

    /// The states in which the function may be called.
    const fn allowed(self) -> u16 {
        match self {
            Function::SetDebugLogging => ANY_BUT_FATAL,
            // Freeing must always be possible, or a host could not release a fatally failed
            // instance.
            Function::FreeInstance => u16::MAX,
            Function::SetupExperiment | Function::EnterInitializationMode => mask(&[Instantiated]),
            Function::ExitInitializationMode => mask(&[InitializationMode]),
            Function::Terminate => mask(&[StepComplete, StepFailed, EventMode, ContinuousTimeMode]),
            Function::Reset
            | Function::GetFmuState
            | Function::SetFmuState
            | Function::FreeFmuState
            | Function::SerializedFmuStateSize
            | Function::SerializeFmuState
            | Function::DeSerializeFmuState => RESETTABLE,
            Function::GetReal
            | Function::GetInteger
            | Function::GetBoolean
            | Function::GetString
            | Function::GetDirectionalDerivative => READABLE,
            Function::SetReal => WRITABLE,
            Function::SetInteger | Function::SetBoolean | Function::SetString => WRITABLE_DISCRETE,
            Function::SetRealInputDerivatives => mask(&[Instantiated, InitializationMode, StepComplete]),
            Function::GetRealOutputDerivatives => OUTPUT_DERIVATIVES,
            Function::DoStep => mask(&[StepComplete]),
            Function::CancelStep => mask(&[StepInProgress]),
            Function::GetStatus
            | Function::GetRealStatus
            | Function::GetIntegerStatus
            | Function::GetBooleanStatus
            | Function::GetStringStatus => STATUS,
            Function::EnterEventMode | Function::SetTime => EVENT_OR_CONTINUOUS,
            Function::NewDiscreteStates | Function::EnterContinuousTimeMode => mask(&[EventMode]),
            Function::CompletedIntegratorStep | Function::SetContinuousStates => mask(&[ContinuousTimeMode]),
            // fmi2GetDerivatives in Initialization Mode: the table of 3.2.3 and the "Bugfix in
            // FMI 2.0.1" note above it.
            Function::GetEventIndicators | Function::GetContinuousStates | Function::GetDerivatives => {
                ME_READABLE
            }
            Function::GetNominalsOfContinuousStates => mask(&[
                Instantiated,
                InitializationMode,
                EventMode,
                ContinuousTimeMode,
                Terminated,
                Error,
            ]),
        }
    }

    /// Whether the function may be called in `state`.
    pub fn allowed_in(self, state: State) -> bool {
        self.allowed() & state.bit() != 0
    }
}
