//! fmi3GetVersion, the three instantiate functions and fmi3EnterInitializationMode.

use std::ffi::{c_char, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

use fmu_core::api::check_identity;
use fmu_core::api::guard::{guard, ok};
use fmu_core::api::pointers::slice;
use fmu_core::logging::Category;
use fmu_core::{Fmu, Instance, Interface, Model, Status};

use crate::ffi::{Boolean, FmiString, InstanceEnvironment, LogMessageCallback, ValueReference};
use crate::state::Function;

/// `fmi3GetVersion`.
pub fn get_version() -> *const c_char {
    c"3.0".as_ptr()
}

/// The instantiationToken of `M`, as the library's per-load identity.
pub fn token<M: Model>() -> Result<String, String> {
    Ok(crate::description::instantiation_token::<M>())
}

/// A copy of the host's string, or an empty one for NULL (hosts may free theirs afterwards).
unsafe fn owned(s: FmiString) -> CString {
    if s.is_null() {
        CString::default()
    } else {
        // SAFETY: a NUL-terminated string per the standard.
        unsafe { CStr::from_ptr(s) }.to_owned()
    }
}

/// The arguments of `fmi3InstantiateCoSimulation` that this layer reads.
pub struct CoSimulationArguments {
    /// `instanceName`.
    pub instance_name: FmiString,
    /// `instantiationToken`.
    pub token: FmiString,
    /// `resourcePath`.
    pub resource_path: FmiString,
    /// `loggingOn`.
    pub logging_on: Boolean,
    /// `eventModeUsed`.
    pub event_mode_used: Boolean,
    /// `requiredIntermediateVariables`.
    pub intermediate: *const ValueReference,
    /// `nRequiredIntermediateVariables`.
    pub n_intermediate: usize,
    /// `instanceEnvironment`.
    pub environment: InstanceEnvironment,
    /// `logMessage`.
    pub log_message: LogMessageCallback,
}

/// `fmi3InstantiateCoSimulation`. Any problem is logged through the host's callback, then NULL
/// is returned (3.0.2, 2.3.1). `visible` is ignored (no user interface); `earlyReturnAllowed` is
/// accepted and never used: fmi3DoStep always completes or fails (2.3.1).
pub unsafe fn instantiate_co_simulation<M: Model>(
    fmu: &'static Fmu<M>,
    a: CoSimulationArguments,
) -> *mut std::ffi::c_void {
    // SAFETY: forwarded contract.
    unsafe { instantiate(fmu, Interface::CoSimulation, a) }
}

/// The arguments of `fmi3InstantiateModelExchange` that this layer reads.
pub struct ModelExchangeArguments {
    /// `instanceName`.
    pub instance_name: FmiString,
    /// `instantiationToken`.
    pub token: FmiString,
    /// `resourcePath`.
    pub resource_path: FmiString,
    /// `loggingOn`.
    pub logging_on: Boolean,
    /// `instanceEnvironment`.
    pub environment: InstanceEnvironment,
    /// `logMessage`.
    pub log_message: LogMessageCallback,
}

/// `fmi3InstantiateModelExchange`: as fmi3InstantiateCoSimulation, for a model that declares
/// `<ModelExchange>` (3.0.2, 2.3.1: NULL with the reason logged otherwise); the instance starts
/// in Instantiated and reaches Event Mode at the end of initialization (3.2.1).
pub unsafe fn instantiate_model_exchange<M: Model>(
    fmu: &'static Fmu<M>,
    a: ModelExchangeArguments,
) -> *mut std::ffi::c_void {
    if !M::MODEL_EXCHANGE {
        // SAFETY: forwarded contract.
        return unsafe {
            instantiate_other::<M>(
                "fmi3InstantiateModelExchange",
                a.instance_name,
                a.environment,
                a.log_message,
                a.logging_on,
            )
        };
    }
    let a = CoSimulationArguments {
        instance_name: a.instance_name,
        token: a.token,
        resource_path: a.resource_path,
        logging_on: a.logging_on,
        event_mode_used: 0,
        intermediate: std::ptr::null(),
        n_intermediate: 0,
        environment: a.environment,
        log_message: a.log_message,
    };
    // SAFETY: forwarded contract.
    unsafe { instantiate(fmu, Interface::ModelExchange, a) }
}

/// Both instantiate functions: the checks of 2.3.1, then an instance for `interface`. For Model
/// Exchange the Co-Simulation-only arguments are false and empty.
unsafe fn instantiate<M: Model>(
    fmu: &'static Fmu<M>,
    interface: Interface,
    a: CoSimulationArguments,
) -> *mut std::ffi::c_void {
    let function = match interface {
        Interface::CoSimulation => "fmi3InstantiateCoSimulation",
        Interface::ModelExchange => "fmi3InstantiateModelExchange",
    };
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: NUL-terminated strings per the standard, or NULL.
        let name = unsafe { owned(a.instance_name) };
        let log = crate::logger::log(a.log_message, a.environment, name, a.logging_on != 0);
        let fail = |message: String| {
            log.message(Status::Error, Category::Error, &format!("{function}: {message}"));
            std::ptr::null_mut()
        };
        // 2.3.1: "a non empty string (in other words, must have at least one character that is
        // not a white space)".
        if log.instance_name().to_bytes().iter().all(u8::is_ascii_whitespace) {
            return fail("instanceName is NULL, empty or only white space".into());
        }
        if a.event_mode_used != 0 {
            return fail(format!(
                "eventModeUsed = true, but {} has no Event Mode (hasEventMode = false)",
                M::INFO.model_identifier
            ));
        }
        // SAFETY: an array of n value references per the standard.
        let intermediate =
            match unsafe { slice(a.intermediate, a.n_intermediate, "requiredIntermediateVariables") } {
                Ok(vrs) => vrs,
                Err(e) => return fail(e.message),
            };
        if let Some(vr) = intermediate.first() {
            return fail(format!(
                "requiredIntermediateVariables names value reference {vr}, but no variable of {} has intermediateUpdate = true",
                M::INFO.model_identifier
            ));
        }
        // SAFETY: NULL or a NUL-terminated string per the standard.
        let (fmu_use, expected) = match unsafe { check_identity(fmu, "instantiationToken", a.token) } {
            Ok(identity) => identity,
            Err(e) => return fail(e),
        };
        // 3.0.2, 2.3.1: resourcePath is a native path with a trailing separator, or NULL. The
        // models read no resources, so it is only reported.
        // SAFETY: as above.
        let resources = unsafe { owned(a.resource_path) };
        log.event(&format!(
            "{function}: {} {expected}, resources {}",
            M::INFO.model_identifier,
            if a.resource_path.is_null() {
                "none".into()
            } else {
                resources.to_string_lossy()
            }
        ));
        let inst = Instance::<M>::holding(expected, log, fmu_use);
        let inst = Box::new(match interface {
            Interface::CoSimulation => inst,
            Interface::ModelExchange => inst.for_model_exchange(),
        });
        Box::into_raw(inst) as *mut std::ffi::c_void
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// `fmi3InstantiateScheduledExecution`, and `fmi3InstantiateModelExchange` of a model without
/// Model Exchange: the FMU lacks the interface type, so NULL, with the reason logged (2.3.1:
/// "must call logMessage with detailed information about the reason").
pub unsafe fn instantiate_other<M: Model>(
    function: &str,
    instance_name: FmiString,
    environment: InstanceEnvironment,
    log_message: LogMessageCallback,
    logging_on: Boolean,
) -> *mut std::ffi::c_void {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: as for fmi3InstantiateCoSimulation.
        let name = unsafe { owned(instance_name) };
        let log = crate::logger::log(log_message, environment, name, logging_on != 0);
        log.message(
            Status::Error,
            Category::Error,
            &format!(
                "{function}: {} does not offer this interface type (its modelDescription.xml declares {})",
                M::INFO.model_identifier,
                if M::MODEL_EXCHANGE {
                    "Model Exchange and Co-Simulation only"
                } else {
                    "Co-Simulation only; use fmi3InstantiateCoSimulation"
                }
            ),
        );
    }));
    std::ptr::null_mut()
}

/// `fmi3EnterInitializationMode`: FMI 2.0's fmi2SetupExperiment and fmi2EnterInitializationMode
/// in one call (3.0.2, 2.3.2). The tolerance is ignored, with a message: the models compute
/// with fixed steps.
pub unsafe fn enter_initialization_mode<M: Model>(
    c: *mut std::ffi::c_void,
    tolerance_defined: Boolean,
    tolerance: f64,
    start_time: f64,
    stop_time_defined: Boolean,
    stop_time: f64,
) -> Status {
    unsafe {
        guard::<M, _>(c, Function::EnterInitializationMode, |inst| {
            inst.setup_experiment(
                (tolerance_defined != 0).then_some(tolerance),
                start_time,
                (stop_time_defined != 0).then_some(stop_time),
            )?;
            ok(inst.enter_initialization_mode())
        })
    }
}
