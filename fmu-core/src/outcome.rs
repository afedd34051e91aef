//! What an instance operation returns: `Ok`, or the status to return and the message to log.

use crate::abi::Status;

/// Why a call did not succeed: the status to return and the message to log.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    /// fmi2Error for refusals; fmi2Discard or fmi2Error for failed steps.
    pub status: Status,
    /// The reason, without the function name (the caller prefixes it).
    pub message: String,
}

impl Failure {
    /// A refused call: fmi2Error, nothing changed.
    pub fn refused(message: impl Into<String>) -> Self {
        Failure {
            status: Status::Error,
            message: message.into(),
        }
    }
}

impl From<String> for Failure {
    fn from(message: String) -> Self {
        Failure::refused(message)
    }
}

/// Result of an instance operation.
pub type Outcome<T = ()> = Result<T, Failure>;
