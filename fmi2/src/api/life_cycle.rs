//! The life-cycle functions, from fmi2GetTypesPlatform and fmi2Instantiate to fmi2Reset.
//!
//! Also fmi2FreeInstance, the library's destructor, debug logging, and the calls that move an
//! instance through setup, initialization and termination.

use std::ffi::{c_char, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

use libc::{c_int, size_t};

use super::guard::{guard, instance, ok};
use super::pointers::slice;
use crate::ffi::{Boolean, CallbackFunctions, Component, FmiString, Status, CO_SIMULATION, MODEL_EXCHANGE};
use crate::instance::Instance;
use crate::library::Fmu;
use crate::logging::{Category, Log};
use crate::outcome::Failure;
use crate::state::{Call, Function};
use crate::Model;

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
        let log = Log::new(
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
        if fmu_type != CO_SIMULATION {
            let requested = if fmu_type == MODEL_EXCHANGE {
                "fmi2ModelExchange"
            } else {
                "an unknown fmuType"
            };
            return fail(format!(
                "{} supports fmi2CoSimulation only; {requested} ({fmu_type}) was requested",
                M::INFO.model_identifier
            ));
        }
        // Held by the instance until it is freed: the library's destructor leaves the GUID and
        // the variable table alone while it is held.
        let Some(fmu_use) = fmu.enter() else {
            return fail("the FMU's shared library is being unloaded".into());
        };
        let expected = match fmu.guid() {
            Ok(g) => g,
            Err(e) => return fail(format!("cannot build the model description: {e}")),
        };
        if guid.is_null() {
            return fail(format!("wrong GUID: NULL given, expected {expected}"));
        }
        // SAFETY: a NUL-terminated string per the standard.
        let given = unsafe { CStr::from_ptr(guid) }.to_string_lossy();
        if given != expected {
            return fail(format!(
                "wrong GUID: the FMU was built with {expected}, the caller gave {given} (modelDescription.xml and binary do not match)"
            ));
        }
        let resources = if resource_location.is_null() {
            None
        } else {
            // SAFETY: a NUL-terminated string per the standard.
            let text = unsafe { CStr::from_ptr(resource_location) }.to_string_lossy();
            match crate::uri::file_uri_to_path(&text) {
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
        let inst = Box::new(Instance::<M>::holding(expected, log, fmu_use));
        Box::into_raw(inst) as Component
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// The library's destructor (see [`crate::export_fmu!`]): frees the GUID and the variable table
/// unless an instance still uses them ([`Fmu::unload`]).
///
/// # Safety
/// Only for the destructor of the library that exports `fmu`, which runs once nothing of the
/// library can be called any more, or at process exit.
pub unsafe fn unload<M: Model>(fmu: &'static Fmu<M>) {
    // A destructor must not unwind into the dynamic loader.
    // SAFETY: the caller's contract is `Fmu::unload`'s.
    let _ = catch_unwind(|| unsafe { fmu.unload() });
}

/// `fmi2FreeInstance`: allowed in every state.
pub unsafe fn free_instance<M: Model>(c: Component) {
    // SAFETY: module contract.
    if let Some(inst) = unsafe { instance::<M>(c) } {
        inst.invalidate();
        // SAFETY: created by Box::into_raw in `instantiate`, and the tag was valid.
        drop(unsafe { Box::from_raw(c as *mut Instance<M>) });
    }
}

/// `fmi2SetDebugLogging`.
pub unsafe fn set_debug_logging<M: Model>(
    f: impl Call,
    c: Component,
    logging_on: Boolean,
    n: size_t,
    categories: *const FmiString,
) -> Status {
    unsafe {
        guard::<M, _>(c, f, |inst| {
            let ptrs = slice(categories, n, "categories")?;
            let mut names = Vec::with_capacity(ptrs.len());
            for &p in ptrs {
                if p.is_null() {
                    return Err(Failure::refused("a category name is NULL"));
                }
                // SAFETY: a NUL-terminated string per the standard.
                let name = CStr::from_ptr(p)
                    .to_str()
                    .map_err(|_| Failure::refused("a category name is not valid UTF-8"))?;
                names.push(name);
            }
            ok(inst.set_debug_logging(logging_on != 0, &names))
        })
    }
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

/// `fmi2ExitInitializationMode`.
pub unsafe fn exit_initialization_mode<M: Model>(f: impl Call, c: Component) -> Status {
    unsafe { guard::<M, _>(c, f, |inst| ok(inst.exit_initialization_mode())) }
}

/// `fmi2Terminate`.
pub unsafe fn terminate<M: Model>(f: impl Call, c: Component) -> Status {
    unsafe { guard::<M, _>(c, f, |inst| ok(inst.terminate())) }
}

/// `fmi2Reset`.
pub unsafe fn reset<M: Model>(f: impl Call, c: Component) -> Status {
    unsafe { guard::<M, _>(c, f, |inst| ok(inst.reset())) }
}
