//! The host's `fmi2CallbackLogger`. It is variadic, which stable Rust cannot define, so it is C
//! (`logger.c`, formatting with `vsnprintf` as fmpy and fmi-rs do); it hands the text to the
//! instance's [`Environment`](crate::logger::Environment), as FMI 3.0's logger does.

use std::ffi::{c_char, c_int, c_void};

/// `fmi2CallbackLogger`.
pub type CallbackLogger =
    unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, ...);

extern "C" {
    fn fmu_host_logger(
        environment: *mut c_void,
        instance_name: *const c_char,
        status: c_int,
        category: *const c_char,
        message: *const c_char,
        ...
    );
}

/// The C logger, for `fmi2CallbackFunctions.logger`; its componentEnvironment must be an
/// [`Environment::as_ptr`](crate::logger::Environment::as_ptr).
pub fn c_logger() -> CallbackLogger {
    fmu_host_logger
}
