//! The FMI 3.0 sink of the shared logger: messages through the host's `fmi3LogMessageCallback`.
//!
//! The callback takes the text as it is (3.0.2, 2.3.1: no format, no instance name); `#` is its
//! escape character for value references, so a `#` of the text is doubled.

use std::ffi::{CStr, CString};

use fmu_core::logging::{c_text, Log, Sink};
use fmu_core::Status;

use crate::ffi::{InstanceEnvironment, LogMessageCallback};

/// The host's `fmi3LogMessageCallback` and its instanceEnvironment.
struct Fmi3Sink {
    callback:
        unsafe extern "C" fn(InstanceEnvironment, Status, *const std::ffi::c_char, *const std::ffi::c_char),
    environment: InstanceEnvironment,
}

// SAFETY: the environment pointer is only ever handed back to the host's callback, which is the
// host's to make thread-safe; the layer never dereferences it.
unsafe impl Send for Fmi3Sink {}

impl Sink for Fmi3Sink {
    fn send(&self, _instance_name: &CStr, status: Status, category: &CStr, message: &str) {
        let text = c_text(&message.replace('#', "##"));
        // SAFETY: both strings are valid, NUL-terminated and outlive the call.
        unsafe { (self.callback)(self.environment, status, category.as_ptr(), text.as_ptr()) };
    }
}

/// The logger of one FMI 3.0 instance: silent if the host gave no callback.
pub fn log(
    callback: LogMessageCallback,
    environment: InstanceEnvironment,
    instance_name: CString,
    logging_on: bool,
) -> Log {
    let sink = callback.map(|callback| {
        Box::new(Fmi3Sink {
            callback,
            environment,
        }) as Box<dyn Sink>
    });
    Log::new(sink, instance_name, logging_on)
}
