//! The FMI 2.0 C API as a host sees it (`fmi2FunctionTypes.h`), written from the standard and
//! not shared with the export layer, so that a layout mistake there is not repeated here.

use std::ffi::{c_char, c_int, c_uint, c_void};

use crate::fmi2::logger::CallbackLogger;

/// `fmi2Component`.
pub type Component = *mut c_void;
/// `fmi2FMUstate`.
pub type FmuState = *mut c_void;
/// `fmi2ValueReference`.
pub type ValueReference = c_uint;
/// `fmi2Boolean`.
pub type Boolean = c_int;
/// `fmi2String`.
pub type FmiString = *const c_char;
/// `fmi2Status` and `fmi2StatusKind` are C enums: taken as `int` so that any value the FMU
/// returns can be represented.
pub type RawStatus = c_int;

/// `fmi2Type` value `fmi2ModelExchange`.
pub const MODEL_EXCHANGE: c_int = 0;
/// `fmi2Type` value `fmi2CoSimulation`.
pub const CO_SIMULATION: c_int = 1;
/// `fmi2StatusKind` value `fmi2LastSuccessfulTime`.
pub const LAST_SUCCESSFUL_TIME: c_int = 2;
/// `fmi2StatusKind` value `fmi2Terminated`.
pub const TERMINATED: c_int = 3;

/// `fmi2CallbackFunctions`.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct CallbackFunctions {
    /// `logger`.
    pub logger: Option<CallbackLogger>,
    /// `allocateMemory`.
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    /// `freeMemory`.
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    /// `stepFinished`.
    pub step_finished: Option<unsafe extern "C" fn(*mut c_void, RawStatus)>,
    /// `componentEnvironment`.
    pub component_environment: *mut c_void,
}

/// `fmi2EventInfo` (FMI 2.0.4, 3.2.2), which `fmi2NewDiscreteStates` fills in.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct EventInfo {
    /// `newDiscreteStatesNeeded`.
    pub new_discrete_states_needed: Boolean,
    /// `terminateSimulation`.
    pub terminate_simulation: Boolean,
    /// `nominalsOfContinuousStatesChanged`.
    pub nominals_of_continuous_states_changed: Boolean,
    /// `valuesOfContinuousStatesChanged`.
    pub values_of_continuous_states_changed: Boolean,
    /// `nextEventTimeDefined`.
    pub next_event_time_defined: Boolean,
    /// `nextEventTime`.
    pub next_event_time: f64,
}

type Vr = *const ValueReference;

crate::symbols::functions! {
    "FMI 2.0";
    get_types_platform: "fmi2GetTypesPlatform" => unsafe extern "C" fn() -> *const c_char,
    get_version: "fmi2GetVersion" => unsafe extern "C" fn() -> *const c_char,
    set_debug_logging: "fmi2SetDebugLogging" =>
        unsafe extern "C" fn(Component, Boolean, usize, *const FmiString) -> RawStatus,
    instantiate: "fmi2Instantiate" => unsafe extern "C" fn(
        FmiString, c_int, FmiString, FmiString, *const CallbackFunctions, Boolean, Boolean,
    ) -> Component,
    free_instance: "fmi2FreeInstance" => unsafe extern "C" fn(Component),
    setup_experiment: "fmi2SetupExperiment" =>
        unsafe extern "C" fn(Component, Boolean, f64, f64, Boolean, f64) -> RawStatus,
    enter_initialization_mode: "fmi2EnterInitializationMode" =>
        unsafe extern "C" fn(Component) -> RawStatus,
    exit_initialization_mode: "fmi2ExitInitializationMode" =>
        unsafe extern "C" fn(Component) -> RawStatus,
    terminate: "fmi2Terminate" => unsafe extern "C" fn(Component) -> RawStatus,
    reset: "fmi2Reset" => unsafe extern "C" fn(Component) -> RawStatus,
    get_real: "fmi2GetReal" => unsafe extern "C" fn(Component, Vr, usize, *mut f64) -> RawStatus,
    get_integer: "fmi2GetInteger" => unsafe extern "C" fn(Component, Vr, usize, *mut c_int) -> RawStatus,
    get_boolean: "fmi2GetBoolean" =>
        unsafe extern "C" fn(Component, Vr, usize, *mut Boolean) -> RawStatus,
    get_string: "fmi2GetString" =>
        unsafe extern "C" fn(Component, Vr, usize, *mut FmiString) -> RawStatus,
    set_real: "fmi2SetReal" => unsafe extern "C" fn(Component, Vr, usize, *const f64) -> RawStatus,
    set_integer: "fmi2SetInteger" =>
        unsafe extern "C" fn(Component, Vr, usize, *const c_int) -> RawStatus,
    set_boolean: "fmi2SetBoolean" =>
        unsafe extern "C" fn(Component, Vr, usize, *const Boolean) -> RawStatus,
    set_string: "fmi2SetString" =>
        unsafe extern "C" fn(Component, Vr, usize, *const FmiString) -> RawStatus,
    get_fmu_state: "fmi2GetFMUstate" => unsafe extern "C" fn(Component, *mut FmuState) -> RawStatus,
    set_fmu_state: "fmi2SetFMUstate" => unsafe extern "C" fn(Component, FmuState) -> RawStatus,
    free_fmu_state: "fmi2FreeFMUstate" => unsafe extern "C" fn(Component, *mut FmuState) -> RawStatus,
    serialized_fmu_state_size: "fmi2SerializedFMUstateSize" =>
        unsafe extern "C" fn(Component, FmuState, *mut usize) -> RawStatus,
    serialize_fmu_state: "fmi2SerializeFMUstate" =>
        unsafe extern "C" fn(Component, FmuState, *mut c_char, usize) -> RawStatus,
    deserialize_fmu_state: "fmi2DeSerializeFMUstate" =>
        unsafe extern "C" fn(Component, *const c_char, usize, *mut FmuState) -> RawStatus,
    get_directional_derivative: "fmi2GetDirectionalDerivative" =>
        unsafe extern "C" fn(Component, Vr, usize, Vr, usize, *const f64, *mut f64) -> RawStatus,
    set_real_input_derivatives: "fmi2SetRealInputDerivatives" =>
        unsafe extern "C" fn(Component, Vr, usize, *const c_int, *const f64) -> RawStatus,
    get_real_output_derivatives: "fmi2GetRealOutputDerivatives" =>
        unsafe extern "C" fn(Component, Vr, usize, *const c_int, *mut f64) -> RawStatus,
    do_step: "fmi2DoStep" => unsafe extern "C" fn(Component, f64, f64, Boolean) -> RawStatus,
    cancel_step: "fmi2CancelStep" => unsafe extern "C" fn(Component) -> RawStatus,
    get_status: "fmi2GetStatus" => unsafe extern "C" fn(Component, c_int, *mut RawStatus) -> RawStatus,
    get_real_status: "fmi2GetRealStatus" => unsafe extern "C" fn(Component, c_int, *mut f64) -> RawStatus,
    get_integer_status: "fmi2GetIntegerStatus" =>
        unsafe extern "C" fn(Component, c_int, *mut c_int) -> RawStatus,
    get_boolean_status: "fmi2GetBooleanStatus" =>
        unsafe extern "C" fn(Component, c_int, *mut Boolean) -> RawStatus,
    get_string_status: "fmi2GetStringStatus" =>
        unsafe extern "C" fn(Component, c_int, *mut FmiString) -> RawStatus,
}

crate::symbols::functions! {
    MeFunctions, "FMI 2.0 Model Exchange";
    enter_event_mode: "fmi2EnterEventMode" => unsafe extern "C" fn(Component) -> RawStatus,
    new_discrete_states: "fmi2NewDiscreteStates" =>
        unsafe extern "C" fn(Component, *mut EventInfo) -> RawStatus,
    enter_continuous_time_mode: "fmi2EnterContinuousTimeMode" =>
        unsafe extern "C" fn(Component) -> RawStatus,
    completed_integrator_step: "fmi2CompletedIntegratorStep" =>
        unsafe extern "C" fn(Component, Boolean, *mut Boolean, *mut Boolean) -> RawStatus,
    set_time: "fmi2SetTime" => unsafe extern "C" fn(Component, f64) -> RawStatus,
    set_continuous_states: "fmi2SetContinuousStates" =>
        unsafe extern "C" fn(Component, *const f64, usize) -> RawStatus,
    get_derivatives: "fmi2GetDerivatives" => unsafe extern "C" fn(Component, *mut f64, usize) -> RawStatus,
    get_event_indicators: "fmi2GetEventIndicators" =>
        unsafe extern "C" fn(Component, *mut f64, usize) -> RawStatus,
    get_continuous_states: "fmi2GetContinuousStates" =>
        unsafe extern "C" fn(Component, *mut f64, usize) -> RawStatus,
    get_nominals_of_continuous_states: "fmi2GetNominalsOfContinuousStates" =>
        unsafe extern "C" fn(Component, *mut f64, usize) -> RawStatus,
}
