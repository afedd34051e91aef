//! The C types of the FMI 2.0 API (`fmi2TypesPlatform.h`, `fmi2FunctionTypes.h`).
//!
//! Values that arrive from the host as enumerations (`fmi2Type`, `fmi2StatusKind`) are taken as
//! plain integers and checked: a C caller can pass any number, and a Rust enum holding an
//! undeclared value would be undefined behaviour.

use libc::{c_char, c_int, c_uint, c_void, size_t};

/// `fmi2Component`: the opaque instance pointer handed to the host.
pub type Component = *mut c_void;
/// `fmi2ComponentEnvironment`: the host's pointer, passed back to its logger.
pub type ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`: an opaque saved state.
pub type FmuState = fmu_core::abi::FmuState;
/// `fmi2ValueReference`.
pub type ValueReference = c_uint;
/// `fmi2Real`.
pub type Real = f64;
/// `fmi2Integer`.
pub type Integer = c_int;
/// `fmi2Boolean`: `fmi2False` is 0, `fmi2True` is 1.
pub type Boolean = c_int;
/// `fmi2String`.
pub type FmiString = *const c_char;
/// `fmi2Byte`.
pub type Byte = c_char;

/// `fmi2True`.
pub const TRUE: Boolean = 1;
/// `fmi2False`.
pub const FALSE: Boolean = 0;

/// `fmi2Status`: the values both versions share.
pub use fmu_core::Status;

/// `fmi2Type` value `fmi2ModelExchange`.
pub const MODEL_EXCHANGE: c_int = 0;
/// `fmi2Type` value `fmi2CoSimulation`.
pub const CO_SIMULATION: c_int = 1;

/// `fmi2StatusKind` value `fmi2DoStepStatus`.
pub const DO_STEP_STATUS: c_int = 0;
/// `fmi2StatusKind` value `fmi2PendingStatus`.
pub const PENDING_STATUS: c_int = 1;
/// `fmi2StatusKind` value `fmi2LastSuccessfulTime`.
pub const LAST_SUCCESSFUL_TIME: c_int = 2;
/// `fmi2StatusKind` value `fmi2Terminated`.
pub const TERMINATED: c_int = 3;

/// `fmi2CallbackLogger`: variadic, and hosts run the message through `printf`-style formatting.
pub type CallbackLogger =
    Option<unsafe extern "C" fn(ComponentEnvironment, FmiString, Status, FmiString, FmiString, ...)>;
/// `fmi2CallbackAllocateMemory`.
pub type CallbackAllocateMemory = Option<unsafe extern "C" fn(size_t, size_t) -> *mut c_void>;
/// `fmi2CallbackFreeMemory`.
pub type CallbackFreeMemory = Option<unsafe extern "C" fn(*mut c_void)>;
/// `fmi2StepFinished`.
pub type StepFinished = Option<unsafe extern "C" fn(ComponentEnvironment, Status)>;

/// `fmi2CallbackFunctions`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct CallbackFunctions {
    /// Message sink of the host.
    pub logger: CallbackLogger,
    /// Unused: the FMUs declare `canNotUseMemoryManagementFunctions`.
    pub allocate_memory: CallbackAllocateMemory,
    /// Unused, as above.
    pub free_memory: CallbackFreeMemory,
    /// Unused: steps are never asynchronous.
    pub step_finished: StepFinished,
    /// Passed back as the first argument of every logger call.
    pub component_environment: ComponentEnvironment,
}

/// `fmi2EventInfo`: what fmi2NewDiscreteStates reports.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct EventInfo {
    pub new_discrete_states_needed: Boolean,
    pub terminate_simulation: Boolean,
    pub nominals_of_continuous_states_changed: Boolean,
    pub values_of_continuous_states_changed: Boolean,
    pub next_event_time_defined: Boolean,
    pub next_event_time: Real,
}
