//! The recording host logger: a C callback that keeps every message of an instance in a list.

use fmu_core::testing::{Record, Recorded, Records};
use std::ffi::{c_char, c_int, c_void, CStr};

use crate::ffi::{CallbackFunctions, CallbackLogger, FmiString};
use crate::Status;

/// The messages of one instance. Its address is the componentEnvironment, so every instance
/// logs into its own list and tests can run in parallel.
pub struct HostLog {
    magic: u64,
    /// What it received.
    pub records: Records,
}

const HOST_MAGIC: u64 = 0x686f_7374_6c6f_6721;

impl HostLog {
    /// Boxed: the instance keeps its address as the componentEnvironment.
    pub fn new() -> Box<Self> {
        Box::new(HostLog {
            magic: HOST_MAGIC,
            records: Records::default(),
        })
    }

    /// The componentEnvironment that [`logger`] expects.
    pub fn env(&self) -> *mut c_void {
        self as *const HostLog as *mut c_void
    }

    /// Callbacks that record into this log.
    pub fn callbacks(&self) -> CallbackFunctions {
        callbacks(logger(), self.env())
    }
}

impl Recorded for HostLog {
    fn log(&self) -> &Records {
        &self.records
    }
}

/// Callbacks with this logger and componentEnvironment, and none of the optional functions
/// (the layer uses none of them).
pub fn callbacks(logger: CallbackLogger, env: *mut c_void) -> CallbackFunctions {
    CallbackFunctions {
        logger,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: env,
    }
}

fn text(p: *const c_char) -> String {
    assert!(!p.is_null(), "the layer passed a NULL string to the logger");
    // SAFETY: the layer passes NUL-terminated strings that live for the call.
    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
}

/// The logger, declared with the one variadic argument the layer passes.
///
/// `fmi2CallbackLogger` is variadic and stable Rust cannot define variadic functions. The layer
/// always calls it as `logger(env, name, status, category, "%s", message)`. On x86-64 System V
/// and on AArch64 (Linux) a call to a variadic function passes pointer and integer arguments in
/// the same registers as a call to a non-variadic one, so this function receives them intact.
/// (Not so on Apple AArch64, where variadic arguments go on the stack.) `status` is a C enum,
/// an `int`.
unsafe extern "C" fn record(
    env: *mut c_void,
    name: FmiString,
    status: c_int,
    category: FmiString,
    format: FmiString,
    message: FmiString,
) {
    // A panic here aborts the test binary: the failure is loud, which is what is wanted.
    assert_eq!(
        text(format),
        "%s",
        "the layer must pass the message as \"%s\" and one argument"
    );
    assert!(!env.is_null(), "componentEnvironment not passed back");
    // SAFETY: env is the address of a HostLog that outlives its instance (checked by magic).
    let host = unsafe { &*(env as *const HostLog) };
    assert_eq!(
        host.magic, HOST_MAGIC,
        "componentEnvironment is not the one given"
    );
    let status = match status {
        0 => Status::Ok,
        1 => Status::Warning,
        2 => Status::Discard,
        3 => Status::Error,
        4 => Status::Fatal,
        5 => Status::Pending,
        other => panic!("logger called with status {other}"),
    };
    let r = Record {
        instance: text(name),
        status,
        category: text(category),
        message: text(message),
    };
    host.records.push(r);
}

type Recorder = unsafe extern "C" fn(*mut c_void, FmiString, c_int, FmiString, FmiString, FmiString);

/// The recording logger as the layer declares it; its componentEnvironment must be a
/// [`HostLog`] ([`HostLog::env`]) that outlives the instance.
pub fn logger() -> CallbackLogger {
    // SAFETY: see `record`: ABI-compatible for the calls the layer makes.
    Some(unsafe {
        std::mem::transmute::<
            Recorder,
            unsafe extern "C" fn(*mut c_void, FmiString, Status, FmiString, FmiString, ...),
        >(record)
    })
}
