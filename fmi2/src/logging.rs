//! Messages to the host through its `fmi2CallbackLogger` or its `fmi3LogMessageCallback`.
//!
//! FMI 2.0 hosts run the message through `vsnprintf`, so the format is always `"%s"` and the
//! text its argument: a `%` in a message can never be taken for a conversion. FMI 3.0's callback
//! takes the text as it is (3.0.2, 2.3.1: no format, no instance name; `#` is its escape
//! character for value references, so a `#` of the text is doubled).

use std::ffi::CString;

use crate::ffi::{CallbackLogger, ComponentEnvironment, Status};

/// The log categories every FMU of this layer declares, as (name, description).
pub const CATEGORIES: [(&str, &str); 6] = [
    (
        "logEvents",
        "Events of the model: grasp closed or opened, load-mass step, initialization",
    ),
    ("logStatusWarning", "Calls that return fmi2Warning"),
    (
        "logStatusDiscard",
        "Steps that return fmi2Discard, with the time reached and the cause",
    ),
    (
        "logStatusError",
        "Refused calls and failures that return fmi2Error, with the reason",
    ),
    ("logStatusFatal", "Failures that return fmi2Fatal"),
    ("logCalls", "Every FMI function call with its arguments (verbose)"),
];

/// Index of a category in [`CATEGORIES`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    /// `logEvents`.
    Events = 0,
    /// `logStatusWarning`.
    Warning = 1,
    /// `logStatusDiscard`.
    Discard = 2,
    /// `logStatusError`.
    Error = 3,
    /// `logStatusFatal`.
    Fatal = 4,
    /// `logCalls`.
    Calls = 5,
}

impl Category {
    /// The category's name.
    pub fn name(self) -> &'static str {
        CATEGORIES[self as usize].0
    }

    /// The category that reports a call ending with `status`.
    pub fn for_status(status: Status) -> Category {
        match status {
            Status::Warning => Category::Warning,
            Status::Discard => Category::Discard,
            Status::Error => Category::Error,
            Status::Fatal => Category::Fatal,
            Status::Ok | Status::Pending => Category::Events,
        }
    }
}

/// Bit mask with every category set.
pub const ALL_CATEGORIES: u32 = (1 << CATEGORIES.len()) - 1;

/// Hosts cut messages at about 2000 characters; keep ours under that.
const MAX_MESSAGE: usize = 1800;

/// The host's message callback, of either FMI version.
#[derive(Debug, Clone, Copy)]
enum Sink {
    Fmi2(CallbackLogger),
    Fmi3(LogMessage3),
}

/// `fmi3LogMessageCallback` (the FMI 3.0 layer's type; the status values are FMI 2.0's but
/// `fmi2Pending`, which no message carries).
pub type LogMessage3 = Option<
    unsafe extern "C" fn(ComponentEnvironment, Status, *const std::ffi::c_char, *const std::ffi::c_char),
>;

/// The host's logger with the instance's name, environment and enabled categories.
#[derive(Debug)]
pub struct Log {
    callback: Sink,
    environment: ComponentEnvironment,
    instance_name: CString,
    /// fmi2SetDebugLogging's loggingOn.
    pub(crate) logging_on: bool,
    /// Enabled categories, one bit per entry of [`CATEGORIES`].
    pub(crate) enabled: u32,
}

// SAFETY: the environment pointer is only ever handed back to the host's logger, which is the
// host's to make thread-safe; the layer never dereferences it.
unsafe impl Send for Log {}

impl Log {
    /// A logger for one instance.
    pub(crate) fn new(
        callback: CallbackLogger,
        environment: ComponentEnvironment,
        instance_name: CString,
        logging_on: bool,
    ) -> Self {
        Log {
            callback: Sink::Fmi2(callback),
            environment,
            instance_name,
            logging_on,
            enabled: ALL_CATEGORIES,
        }
    }

    /// A logger for one FMI 3.0 instance.
    pub fn fmi3(
        callback: LogMessage3,
        environment: ComponentEnvironment,
        instance_name: CString,
        logging_on: bool,
    ) -> Self {
        Log {
            callback: Sink::Fmi3(callback),
            ..Self::new(None, environment, instance_name, logging_on)
        }
    }

    /// Whether there is a callback to send messages to.
    fn has_callback(&self) -> bool {
        match self.callback {
            Sink::Fmi2(c) => c.is_some(),
            Sink::Fmi3(c) => c.is_some(),
        }
    }

    /// A logger that drops every message (tests of models without a host).
    pub fn silent() -> Self {
        Self::new(None, std::ptr::null_mut(), CString::default(), false)
    }

    /// The instance name given to fmi2Instantiate.
    pub fn instance_name(&self) -> &std::ffi::CStr {
        &self.instance_name
    }

    /// Whether a message of `category` reaches the host. Discards, errors and fatal errors always
    /// do, so a refused call or a failed step is never silent; the rest only with debug logging on
    /// and the category enabled.
    pub fn is_enabled(&self, category: Category) -> bool {
        matches!(category, Category::Discard | Category::Error | Category::Fatal)
            || (self.logging_on && self.enabled & (1 << category as u32) != 0)
    }

    /// Sends `message` with `status` under `category`, if enabled.
    pub fn message(&self, status: Status, category: Category, message: &str) {
        if !self.is_enabled(category) {
            return;
        }
        let category = category_cstr(category);
        match self.callback {
            Sink::Fmi2(Some(callback)) => {
                let text = sanitize(message);
                // SAFETY: every pointer is a valid NUL-terminated string that outlives the
                // call; the format is "%s" with exactly one string argument.
                unsafe {
                    callback(
                        self.environment,
                        self.instance_name.as_ptr(),
                        status,
                        category.as_ptr(),
                        c"%s".as_ptr(),
                        text.as_ptr(),
                    );
                }
            }
            Sink::Fmi3(Some(callback)) => {
                let text = sanitize(&message.replace('#', "##"));
                // SAFETY: both strings are valid, NUL-terminated and outlive the call.
                unsafe { callback(self.environment, status, category.as_ptr(), text.as_ptr()) };
            }
            Sink::Fmi2(None) | Sink::Fmi3(None) => {}
        }
    }

    /// As [`Log::message`], but builds the text only if it reaches the host: for messages of a
    /// step, which must not format what nobody reads.
    pub fn message_with(&self, status: Status, category: Category, message: impl FnOnce() -> String) {
        if self.has_callback() && self.is_enabled(category) {
            self.message(status, category, &message());
        }
    }

    /// A model event (category `logEvents`).
    pub fn event(&self, message: &str) {
        self.message(Status::Ok, Category::Events, message);
    }

    /// A model event, formatted only if it reaches the host (see [`Log::message_with`]).
    pub fn event_with(&self, message: impl FnOnce() -> String) {
        self.message_with(Status::Ok, Category::Events, message);
    }

    /// A warning (category `logStatusWarning`).
    pub fn warning(&self, message: &str) {
        self.message(Status::Warning, Category::Warning, message);
    }

    /// A warning, formatted only if it reaches the host (see [`Log::message_with`]).
    pub fn warning_with(&self, message: impl FnOnce() -> String) {
        self.message_with(Status::Warning, Category::Warning, message);
    }
}

fn category_cstr(category: Category) -> &'static std::ffi::CStr {
    match category {
        Category::Events => c"logEvents",
        Category::Warning => c"logStatusWarning",
        Category::Discard => c"logStatusDiscard",
        Category::Error => c"logStatusError",
        Category::Fatal => c"logStatusFatal",
        Category::Calls => c"logCalls",
    }
}

/// The message as a C string: interior NULs replaced, cut at a character boundary.
fn sanitize(message: &str) -> CString {
    let mut end = message.len().min(MAX_MESSAGE);
    while !message.is_char_boundary(end) {
        end -= 1;
    }
    let mut text = message[..end].replace('\0', "\u{fffd}");
    if end < message.len() {
        text.push_str(" [...]");
    }
    CString::new(text).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sanitize_cuts_long_messages_on_char_boundaries() {
        let long = "θ".repeat(2000);
        let s = sanitize(&long);
        let s = s.to_str().unwrap_or_default();
        assert!(s.len() <= MAX_MESSAGE + 6);
        assert!(s.ends_with(" [...]"));
    }

    #[test]
    fn sanitize_replaces_nul() {
        assert_eq!(sanitize("a\0b").to_str().unwrap_or_default(), "a\u{fffd}b");
    }

    #[test]
    fn errors_are_always_enabled() {
        let log = Log::silent();
        assert!(log.is_enabled(Category::Error));
        assert!(log.is_enabled(Category::Fatal));
        assert!(!log.is_enabled(Category::Events));
    }
}
