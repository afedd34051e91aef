//! The host side of the harness: the logger, the callbacks, what every message must be.
//!
//! The logger is the C logger of `fmu-host`, declared as the layer declares it.

use std::ffi::c_char;

use fmi2::ffi::{CallbackFunctions, CallbackLogger};
use fmi2::Status;
use fmu_host::logger::Environment;

/// The logger as the layer declares it. `fmu_host::logger::c_logger` has the same C signature
/// but for the status, which it takes as `int`: `fmi2::Status` is a `#[repr(C)]` enum of C int
/// size, so both describe the same C function.
pub fn logger() -> CallbackLogger {
    // SAFETY: see above.
    Some(unsafe {
        std::mem::transmute::<
            fmu_host::logger::CallbackLogger,
            unsafe extern "C" fn(
                *mut std::ffi::c_void,
                *const c_char,
                Status,
                *const c_char,
                *const c_char,
                ...
            ),
        >(fmu_host::logger::c_logger())
    })
}

/// The callbacks for an instance logging to `env`, without a logger if `with_logger` is false.
pub(crate) fn callbacks(env: &Environment, with_logger: bool) -> CallbackFunctions {
    CallbackFunctions {
        logger: if with_logger { logger() } else { None },
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: env.as_ptr(),
    }
}

/// What every message must be: from this instance, UTF-8, under the length hosts cut at.
pub(crate) fn check_messages(env: &Environment, messages: &[fmu_host::logger::Message]) {
    let anomalies = env.anomalies();
    assert!(anomalies.is_empty(), "logger anomalies: {anomalies:?}");
    for m in messages {
        assert!(
            (0..2000).contains(&m.length),
            "message of {} bytes: {:.80}",
            m.length,
            m.text
        );
    }
}
