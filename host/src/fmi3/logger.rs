//! The host's `fmi3LogMessageCallback`. FMI 3.0 passes the message already formatted (3.0.2,
//! 2.3.1: no variable arguments), so the callback is a plain C-ABI function in Rust, not C; it
//! hands the message to the instance's [`Environment`], as FMI 2.0's logger.c does.

use std::ffi::{c_char, CStr};

use crate::fmi3::ffi::{InstanceEnvironment, LogMessageCallback, RawStatus};
use crate::logger::Environment;

/// The callback for `fmi3InstantiateCoSimulation`; its instanceEnvironment must be an
/// [`Environment::as_ptr`].
pub fn callback() -> LogMessageCallback {
    log_message
}

unsafe extern "C" fn log_message(
    environment: InstanceEnvironment,
    status: RawStatus,
    category: *const c_char,
    message: *const c_char,
) {
    // A panic must not unwind into the FMU.
    let _ = std::panic::catch_unwind(|| {
        // SAFETY: the FMU passes back the environment it was given, which the check names if not.
        let env = unsafe { Environment::from_ptr(environment) };
        // FMI 3.0 passes no instance name: the message is the instance's own. The length is the
        // text's, -1 for NULL as logger.c reports it.
        let length = if message.is_null() {
            -1
        } else {
            // SAFETY: the FMU passes a NUL-terminated string.
            i32::try_from(unsafe { CStr::from_ptr(message) }.to_bytes().len()).unwrap_or(i32::MAX)
        };
        env.receive(env.instance_name().as_ptr(), status, category, message, length);
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Status;

    #[test]
    fn messages_arrive_as_the_fmu_wrote_them() {
        let env = Environment::new("me", false, None);
        // SAFETY: a valid environment and strings.
        unsafe {
            callback()(
                env.as_ptr(),
                3,
                c"logStatusError".as_ptr(),
                c"100% sure %s".as_ptr(),
            );
            callback()(env.as_ptr(), 0, c"logEvents".as_ptr(), std::ptr::null());
        }
        let m = env.messages_since(0);
        assert_eq!(m.len(), 2);
        // Not run through a format: the '%' stays.
        assert_eq!(m[0].text, "100% sure %s");
        assert_eq!((m[0].status, m[0].length), (Status::Error, 12));
        assert_eq!(
            (m[0].instance_name.as_str(), m[0].category.as_str()),
            ("me", "logStatusError")
        );
        assert_eq!((m[1].text.as_str(), m[1].length), ("", -1));
        // A NULL message is the one anomaly.
        assert_eq!(env.anomalies().len(), 1);
    }
}
