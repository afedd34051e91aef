//! The instance's logger: its categories, which of them reach the host, and the message text.
//!
//! How a message reaches the host is the version's: each layer hands the logger a [`Sink`] over
//! its C callback (FMI 2.0's `fmi2CallbackLogger`, FMI 3.0's `fmi3LogMessageCallback`).

use std::ffi::{CStr, CString};

use crate::abi::Status;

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

/// A version's C message callback with the host's environment pointer: where [`Log`] sends a
/// message that is enabled.
pub trait Sink: Send {
    /// Hands one message to the host. `message` is the text as the layer wrote it; the sink
    /// makes it a C string ([`c_text`]) in the form its version asks for.
    fn send(&self, instance_name: &CStr, status: Status, category: &CStr, message: &str);
}

/// The host's logger with the instance's name and enabled categories.
pub struct Log {
    sink: Option<Box<dyn Sink>>,
    instance_name: CString,
    /// SetDebugLogging's loggingOn.
    pub(crate) logging_on: bool,
    /// Enabled categories, one bit per entry of [`CATEGORIES`].
    pub(crate) enabled: u32,
}

impl std::fmt::Debug for Log {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Log")
            .field("has_sink", &self.sink.is_some())
            .field("instance_name", &self.instance_name)
            .field("logging_on", &self.logging_on)
            .field("enabled", &self.enabled)
            .finish()
    }
}

impl Log {
    /// A logger for one instance; `None` for a host that gave no callback.
    pub fn new(sink: Option<Box<dyn Sink>>, instance_name: CString, logging_on: bool) -> Self {
        Log {
            sink,
            instance_name,
            logging_on,
            enabled: ALL_CATEGORIES,
        }
    }

    /// Whether there is a callback to send messages to.
    fn has_callback(&self) -> bool {
        self.sink.is_some()
    }

    /// A logger that drops every message (tests of models without a host).
    pub fn silent() -> Self {
        Self::new(None, CString::default(), false)
    }

    /// The instance name given to the instantiate function.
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
        if let Some(sink) = &self.sink {
            sink.send(&self.instance_name, status, category_cstr(category), message);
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

/// The message as a C string: interior NULs replaced, cut at a character boundary (hosts cut
/// messages at about 2000 characters).
pub fn c_text(message: &str) -> CString {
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
    fn c_text_cuts_long_messages_on_char_boundaries() {
        let long = "θ".repeat(2000);
        let s = c_text(&long);
        let s = s.to_str().unwrap_or_default();
        assert!(s.len() <= MAX_MESSAGE + 6);
        assert!(s.ends_with(" [...]"));
    }

    #[test]
    fn c_text_replaces_nul() {
        assert_eq!(c_text("a\0b").to_str().unwrap_or_default(), "a\u{fffd}b");
    }

    #[test]
    fn errors_are_always_enabled() {
        let log = Log::silent();
        assert!(log.is_enabled(Category::Error));
        assert!(log.is_enabled(Category::Fatal));
        assert!(!log.is_enabled(Category::Events));
    }
}
