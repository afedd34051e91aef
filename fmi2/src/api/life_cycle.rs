//! The life-cycle functions of FMI 2.0's own: fmi2GetTypesPlatform, fmi2GetVersion,
//! fmi2Instantiate, fmi2SetDebugLogging's C arguments, fmi2SetupExperiment and
//! fmi2EnterInitializationMode. Freeing, exit from initialization, terminate and reset are the
//! core's (`fmu_core::api`).

use std::ffi::{c_char, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

use fmu_core::api::guard::{guard, ok};
use fmu_core::api::{check_identity, Call};
use fmu_core::logging::Category;
use fmu_core::{Fmu, Instance, Interface, Model};
use libc::{c_int, size_t};

use crate::ffi::{Boolean, CallbackFunctions, Component, FmiString, Status, CO_SIMULATION, MODEL_EXCHANGE};
use crate::state::Function;

/// `fmi2GetTypesPlatform`.
pub fn get_types_platform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`.
pub fn get_version() -> *const c_char {
    c"2.0".as_ptr()
}

#[allow(clippy::too_many_arguments)]
/// `fmi2Instantiate`. Any problem is logged through the host's logger, then NULL is returned.
pub unsafe fn instantiate<M: Model>(
    fmu: &'static Fmu<M>,
    instance_name: FmiString,
    fmu_type: c_int,
    guid: FmiString,
    resource_location: FmiString,
    functions: *const CallbackFunctions,
    _visible: Boolean,
    logging_on: Boolean,
) -> Component {
    if functions.is_null() || !functions.is_aligned() {
        return std::ptr::null_mut();
    }
    // SAFETY: non-NULL and, per the standard, a valid fmi2CallbackFunctions.
    let callbacks = unsafe { *functions };
    let result = catch_unwind(AssertUnwindSafe(|| {
        // A copy: hosts may free their name after fmi2Instantiate.
        let name = if instance_name.is_null() {
            CString::default()
        } else {
            // SAFETY: a NUL-terminated string per the standard.
            unsafe { CStr::from_ptr(instance_name) }.to_owned()
        };
        let log = crate::logger::log(
            callbacks.logger,
            callbacks.component_environment,
            name,
            logging_on != 0,
        );
        let fail = |message: String| {
            log.message(
                Status::Error,
                Category::Error,
                &format!("fmi2Instantiate: {message}"),
            );
            std::ptr::null_mut()
        };
        if log.instance_name().is_empty() {
            return fail("instanceName is NULL or empty".into());
        }
        let interface = match fmu_type {
            CO_SIMULATION => Interface::CoSimulation,
            MODEL_EXCHANGE if M::MODEL_EXCHANGE => Interface::ModelExchange,
            MODEL_EXCHANGE => {
                return fail(format!(
                    "{} supports fmi2CoSimulation only; fmi2ModelExchange ({fmu_type}) was requested",
                    M::INFO.model_identifier
                ))
            }
            _ => {
                return fail(format!(
                    "an unknown fmuType ({fmu_type}) was requested: neither fmi2ModelExchange ({MODEL_EXCHANGE}) nor fmi2CoSimulation ({CO_SIMULATION})"
                ))
            }
        };
        // SAFETY: NULL or a NUL-terminated string per the standard.
        let (fmu_use, expected) = match unsafe { check_identity(fmu, "GUID", guid) } {
            Ok(identity) => identity,
            Err(e) => return fail(e),
        };
        let resources = if resource_location.is_null() {
            None
        } else {
            // SAFETY: a NUL-terminated string per the standard.
            let text = unsafe { CStr::from_ptr(resource_location) }.to_string_lossy();
            match fmu_core::uri::file_uri_to_path(&text) {
                Ok(p) => Some(p),
                Err(e) => {
                    log.event(&format!("fmi2Instantiate: resourceLocation ignored: {e}"));
                    None
                }
            }
        };
        log.event(&format!(
            "fmi2Instantiate: {} {expected}, resources {}",
            M::INFO.model_identifier,
            resources
                .as_ref()
                .map_or("none".into(), |p| p.display().to_string())
        ));
        let inst = Instance::<M>::holding(expected, log, fmu_use);
        let inst = Box::new(match interface {
            Interface::CoSimulation => inst,
            Interface::ModelExchange => inst.for_model_exchange(),
        });
        Box::into_raw(inst) as Component
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// `fmi2SetDebugLogging`.
pub unsafe fn set_debug_logging<M: Model>(
    f: impl Call,
    c: Component,
    logging_on: Boolean,
    n: size_t,
    categories: *const FmiString,
) -> Status {
    unsafe { fmu_core::api::set_debug_logging::<M>(f, c, logging_on != 0, n, categories) }
}

/// `fmi2SetupExperiment`.
pub unsafe fn setup_experiment<M: Model>(
    c: Component,
    tolerance_defined: Boolean,
    tolerance: f64,
    start_time: f64,
    stop_time_defined: Boolean,
    stop_time: f64,
) -> Status {
    unsafe {
        guard::<M, _>(c, Function::SetupExperiment, |inst| {
            ok(inst.setup_experiment(
                (tolerance_defined != 0).then_some(tolerance),
                start_time,
                (stop_time_defined != 0).then_some(stop_time),
            ))
        })
    }
}

/// `fmi2EnterInitializationMode`.
pub unsafe fn enter_initialization_mode<M: Model>(c: Component) -> Status {
    unsafe {
        guard::<M, _>(c, Function::EnterInitializationMode, |inst| {
            ok(inst.enter_initialization_mode())
        })
    }
}
