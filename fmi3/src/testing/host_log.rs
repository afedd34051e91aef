//! The recording host logger of FMI 3.0: a `fmi3LogMessageCallback` that keeps every message of
//! an instance in a list.

use fmu_core::testing::{Record, Recorded, Records};
use std::ffi::{c_char, c_void, CStr};

use crate::ffi::{LogMessageCallback, Status};

/// The messages of one instance. Its address is the instanceEnvironment, so every instance
/// logs into its own list and tests can run in parallel.
pub struct HostLog {
    magic: u64,
    /// The instance name, which FMI 3.0's callback does not pass: the records carry it all
    /// the same, to compare with those of the FMI 2.0 layer.
    name: String,
    /// What it received.
    pub records: Records,
}

const HOST_MAGIC: u64 = 0x686f_7374_6c6f_6733;

impl HostLog {
    /// Boxed: the instance keeps its address as the instanceEnvironment.
    pub fn new(instance_name: &str) -> Box<Self> {
        Box::new(HostLog {
            magic: HOST_MAGIC,
            name: instance_name.to_string(),
            records: Records::default(),
        })
    }

    /// The instanceEnvironment that [`logger`] expects.
    pub fn env(&self) -> *mut c_void {
        self as *const HostLog as *mut c_void
    }
}

impl Recorded for HostLog {
    fn log(&self) -> &Records {
        &self.records
    }
}

fn text(p: *const c_char, what: &str) -> String {
    assert!(!p.is_null(), "the layer passed a NULL {what} to logMessage");
    // SAFETY: the layer passes NUL-terminated strings that live for the call.
    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
}

/// The callback. A panic here aborts the test binary: the failure is loud, which is wanted.
unsafe extern "C" fn record(
    env: *mut c_void,
    status: Status,
    category: *const c_char,
    message: *const c_char,
) {
    assert!(!env.is_null(), "instanceEnvironment not passed back");
    // SAFETY: env is the address of a HostLog that outlives its instance (checked by magic).
    let host = unsafe { &*(env as *const HostLog) };
    assert_eq!(host.magic, HOST_MAGIC, "instanceEnvironment is not the one given");
    assert_ne!(status, Status::Pending, "FMI 3.0 has no fmi2Pending");
    let message = text(message, "message");
    // 3.0.2, 2.3.1: `#` starts a value reference, so a literal one is written `##`.
    assert!(
        message.replace("##", "").find('#').is_none(),
        "unescaped # in {message:?}"
    );
    let r = Record {
        instance: host.name.clone(),
        status,
        category: text(category, "category"),
        message: message.replace("##", "#"),
    };
    host.records.push(r);
}

/// The recording callback; its instanceEnvironment must be a [`HostLog`] ([`HostLog::env`])
/// that outlives the instance.
pub fn logger() -> LogMessageCallback {
    Some(record)
}
