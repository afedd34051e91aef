//! The host side of the harness: the logger, the callbacks, what every message must be.
//!
//! The logger is the C logger of `fmu-host`, declared as the layer declares it, and not the
//! recording logger of `fmi2::testing`: that one takes the layer's `"%s"` argument as it comes,
//! while a host formats the message with `vsnprintf`. This one does, as fmpy does, and notes what
//! [`check_messages`] checks: an instanceName other than the instance's, a message `vsnprintf`
//! could not format or that is not UTF-8, and the length `vsnprintf` reported.

use std::ffi::c_char;

use fmi2::ffi::{CallbackFunctions, CallbackLogger};
use fmi2::Status;
use fmu_host::logger::Environment;

/// The logger as the layer declares it. `fmu_host::fmi2::logger::c_logger` has the same C signature
/// but for the status, which it takes as `int`: `fmi2::Status` is a `#[repr(C)]` enum of C int
/// size, so both describe the same C function.
pub fn logger() -> CallbackLogger {
    // SAFETY: see above.
    Some(unsafe {
        std::mem::transmute::<
            fmu_host::fmi2::logger::CallbackLogger,
            unsafe extern "C" fn(
                *mut std::ffi::c_void,
                *const c_char,
                Status,
                *const c_char,
                *const c_char,
                ...
            ),
        >(fmu_host::fmi2::logger::c_logger())
    })
}

/// The callbacks for an instance logging to `env`, without a logger if `with_logger` is false.
pub(crate) fn callbacks(env: &Environment, with_logger: bool) -> CallbackFunctions {
    fmi2::testing::callbacks(if with_logger { logger() } else { None }, env.as_ptr())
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
