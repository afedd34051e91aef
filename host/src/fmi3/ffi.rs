//! The FMI 3.0 C API as a host sees it (`fmi3PlatformTypes.h`, `fmi3FunctionTypes.h` of FMI
//! 3.0.2), the functions this host calls, written from the standard and not shared with the
//! export layer, so that a layout mistake there is not repeated here.

use std::ffi::{c_char, c_int, c_void};

/// `fmi3Instance`.
pub type Instance = *mut c_void;
/// `fmi3InstanceEnvironment`.
pub type InstanceEnvironment = *mut c_void;
/// `fmi3FMUState`.
pub type FmuState = *mut c_void;
/// `fmi3ValueReference` (`uint32_t`).
pub type ValueReference = u32;
/// `fmi3Boolean` is C's `bool`: one byte, taken as `u8` so that any byte the FMU writes can be
/// read (a Rust `bool` other than 0 or 1 would be undefined behaviour).
pub type Boolean = u8;
/// `fmi3String`.
pub type FmiString = *const c_char;
/// `fmi3Byte`.
pub type Byte = u8;
/// `fmi3Status` is a C enum: taken as `int`, so that any value the FMU returns can be
/// represented.
pub type RawStatus = c_int;

/// `fmi3LogMessageCallback`: unlike FMI 2.0's logger it is not variadic, the message arrives
/// formatted.
pub type LogMessageCallback = unsafe extern "C" fn(InstanceEnvironment, RawStatus, FmiString, FmiString);
/// `fmi3IntermediateUpdateCallback` (this host passes NULL: it asks for no intermediate update).
pub type IntermediateUpdateCallback = unsafe extern "C" fn(
    InstanceEnvironment,
    f64,
    Boolean,
    Boolean,
    Boolean,
    Boolean,
    *mut Boolean,
    *mut f64,
);

type Vr = *const ValueReference;

crate::symbols::functions! {
    "FMI 3.0";
    get_version: "fmi3GetVersion" => unsafe extern "C" fn() -> *const c_char,
    set_debug_logging: "fmi3SetDebugLogging" =>
        unsafe extern "C" fn(Instance, Boolean, usize, *const FmiString) -> RawStatus,
    instantiate_co_simulation: "fmi3InstantiateCoSimulation" => unsafe extern "C" fn(
        FmiString, FmiString, FmiString, Boolean, Boolean, Boolean, Boolean, Vr, usize,
        InstanceEnvironment, Option<LogMessageCallback>, Option<IntermediateUpdateCallback>,
    ) -> Instance,
    free_instance: "fmi3FreeInstance" => unsafe extern "C" fn(Instance),
    enter_initialization_mode: "fmi3EnterInitializationMode" =>
        unsafe extern "C" fn(Instance, Boolean, f64, f64, Boolean, f64) -> RawStatus,
    exit_initialization_mode: "fmi3ExitInitializationMode" =>
        unsafe extern "C" fn(Instance) -> RawStatus,
    terminate: "fmi3Terminate" => unsafe extern "C" fn(Instance) -> RawStatus,
    reset: "fmi3Reset" => unsafe extern "C" fn(Instance) -> RawStatus,
    get_float64: "fmi3GetFloat64" =>
        unsafe extern "C" fn(Instance, Vr, usize, *mut f64, usize) -> RawStatus,
    get_int32: "fmi3GetInt32" =>
        unsafe extern "C" fn(Instance, Vr, usize, *mut i32, usize) -> RawStatus,
    get_int64: "fmi3GetInt64" =>
        unsafe extern "C" fn(Instance, Vr, usize, *mut i64, usize) -> RawStatus,
    get_boolean: "fmi3GetBoolean" =>
        unsafe extern "C" fn(Instance, Vr, usize, *mut Boolean, usize) -> RawStatus,
    set_float64: "fmi3SetFloat64" =>
        unsafe extern "C" fn(Instance, Vr, usize, *const f64, usize) -> RawStatus,
    set_int32: "fmi3SetInt32" =>
        unsafe extern "C" fn(Instance, Vr, usize, *const i32, usize) -> RawStatus,
    set_int64: "fmi3SetInt64" =>
        unsafe extern "C" fn(Instance, Vr, usize, *const i64, usize) -> RawStatus,
    set_boolean: "fmi3SetBoolean" =>
        unsafe extern "C" fn(Instance, Vr, usize, *const Boolean, usize) -> RawStatus,
    get_fmu_state: "fmi3GetFMUState" => unsafe extern "C" fn(Instance, *mut FmuState) -> RawStatus,
    set_fmu_state: "fmi3SetFMUState" => unsafe extern "C" fn(Instance, FmuState) -> RawStatus,
    free_fmu_state: "fmi3FreeFMUState" => unsafe extern "C" fn(Instance, *mut FmuState) -> RawStatus,
    serialized_fmu_state_size: "fmi3SerializedFMUStateSize" =>
        unsafe extern "C" fn(Instance, FmuState, *mut usize) -> RawStatus,
    serialize_fmu_state: "fmi3SerializeFMUState" =>
        unsafe extern "C" fn(Instance, FmuState, *mut Byte, usize) -> RawStatus,
    deserialize_fmu_state: "fmi3DeserializeFMUState" =>
        unsafe extern "C" fn(Instance, *const Byte, usize, *mut FmuState) -> RawStatus,
    do_step: "fmi3DoStep" => unsafe extern "C" fn(
        Instance, f64, f64, Boolean, *mut Boolean, *mut Boolean, *mut Boolean, *mut f64,
    ) -> RawStatus,
}

crate::symbols::functions! {
    MeFunctions, "FMI 3.0 Model Exchange";
    instantiate_model_exchange: "fmi3InstantiateModelExchange" => unsafe extern "C" fn(
        FmiString, FmiString, FmiString, Boolean, Boolean, InstanceEnvironment,
        Option<LogMessageCallback>,
    ) -> Instance,
    enter_event_mode: "fmi3EnterEventMode" => unsafe extern "C" fn(Instance) -> RawStatus,
    update_discrete_states: "fmi3UpdateDiscreteStates" => unsafe extern "C" fn(
        Instance, *mut Boolean, *mut Boolean, *mut Boolean, *mut Boolean, *mut Boolean, *mut f64,
    ) -> RawStatus,
    enter_continuous_time_mode: "fmi3EnterContinuousTimeMode" =>
        unsafe extern "C" fn(Instance) -> RawStatus,
    completed_integrator_step: "fmi3CompletedIntegratorStep" =>
        unsafe extern "C" fn(Instance, Boolean, *mut Boolean, *mut Boolean) -> RawStatus,
    set_time: "fmi3SetTime" => unsafe extern "C" fn(Instance, f64) -> RawStatus,
    set_continuous_states: "fmi3SetContinuousStates" =>
        unsafe extern "C" fn(Instance, *const f64, usize) -> RawStatus,
    get_continuous_state_derivatives: "fmi3GetContinuousStateDerivatives" =>
        unsafe extern "C" fn(Instance, *mut f64, usize) -> RawStatus,
    get_event_indicators: "fmi3GetEventIndicators" =>
        unsafe extern "C" fn(Instance, *mut f64, usize) -> RawStatus,
    get_continuous_states: "fmi3GetContinuousStates" =>
        unsafe extern "C" fn(Instance, *mut f64, usize) -> RawStatus,
    get_nominals_of_continuous_states: "fmi3GetNominalsOfContinuousStates" =>
        unsafe extern "C" fn(Instance, *mut f64, usize) -> RawStatus,
    get_number_of_event_indicators: "fmi3GetNumberOfEventIndicators" =>
        unsafe extern "C" fn(Instance, *mut usize) -> RawStatus,
    get_number_of_continuous_states: "fmi3GetNumberOfContinuousStates" =>
        unsafe extern "C" fn(Instance, *mut usize) -> RawStatus,
}
