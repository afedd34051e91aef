//! The FMI 2.0 sink of the shared logger: messages through the host's `fmi2CallbackLogger`.
//!
//! FMI 2.0 hosts run the message through `vsnprintf`, so the format is always `"%s"` and the
//! text its argument: a `%` in a message can never be taken for a conversion.

use std::ffi::{CStr, CString};

use fmu_core::logging::{c_text, Log, Sink};
use fmu_core::Status;

use crate::ffi::{CallbackLogger, ComponentEnvironment};

/// The host's `fmi2CallbackLogger` and its componentEnvironment.
struct Fmi2Sink {
    callback: unsafe extern "C" fn(
        ComponentEnvironment,
        *const std::ffi::c_char,
        Status,
        *const std::ffi::c_char,
        *const std::ffi::c_char,
        ...
    ),
    environment: ComponentEnvironment,
}

// SAFETY: the environment pointer is only ever handed back to the host's logger, which is the
// host's to make thread-safe; the layer never dereferences it.
unsafe impl Send for Fmi2Sink {}

impl Sink for Fmi2Sink {
    fn send(&self, instance_name: &CStr, status: Status, category: &CStr, message: &str) {
        let text = c_text(message);
        // SAFETY: every pointer is a valid NUL-terminated string that outlives the call; the
        // format is "%s" with exactly one string argument.
        unsafe {
            (self.callback)(
                self.environment,
                instance_name.as_ptr(),
                status,
                category.as_ptr(),
                c"%s".as_ptr(),
                text.as_ptr(),
            );
        }
    }
}

/// The logger of one FMI 2.0 instance: silent if the host gave no callback.
pub fn log(
    callback: CallbackLogger,
    environment: ComponentEnvironment,
    instance_name: CString,
    logging_on: bool,
) -> Log {
    let sink = callback.map(|callback| {
        Box::new(Fmi2Sink {
            callback,
            environment,
        }) as Box<dyn Sink>
    });
    Log::new(sink, instance_name, logging_on)
}
