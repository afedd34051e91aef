//! What a host call returns: the FMI status, the host's error type and its `Result`.

use crate::fmi2::ffi::RawStatus;

/// `fmi2Status`, plus any other number an FMU might return.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// `fmi2OK`.
    Ok,
    /// `fmi2Warning`.
    Warning,
    /// `fmi2Discard`.
    Discard,
    /// `fmi2Error`.
    Error,
    /// `fmi2Fatal`.
    Fatal,
    /// `fmi2Pending`.
    Pending,
    /// Not an `fmi2Status`.
    Invalid(i32),
}

impl Status {
    /// The status for the C value `raw`.
    pub fn from_raw(raw: RawStatus) -> Status {
        match raw {
            0 => Status::Ok,
            1 => Status::Warning,
            2 => Status::Discard,
            3 => Status::Error,
            4 => Status::Fatal,
            5 => Status::Pending,
            other => Status::Invalid(other),
        }
    }

    /// `Ok` for fmi2OK and fmi2Warning; for any other status an [`Error::Call`] of `function`
    /// with the messages `messages` returns (called only then, so a success costs nothing).
    pub fn check(self, function: &'static str, messages: impl FnOnce() -> Vec<String>) -> Result<()> {
        match self {
            Status::Ok | Status::Warning => Ok(()),
            status => Err(Error::Call {
                function,
                status,
                messages: messages(),
            }),
        }
    }
}

/// Why a host operation failed.
#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// The FMU could not be loaded.
    Load(String),
    /// An FMI function returned something other than fmi2OK or fmi2Warning.
    Call {
        /// The C function.
        function: &'static str,
        /// What it returned.
        status: Status,
        /// The messages it logged during the call.
        messages: Vec<String>,
    },
    /// The wrapper was called wrongly (lengths differ, unknown variable, foreign FMU state).
    Usage(String),
}

impl Error {
    /// The error for a variable the FMU does not have.
    pub(crate) fn no_variable(name: &str) -> Error {
        Error::Usage(format!("the FMU has no variable {name:?}"))
    }

    /// `Ok` when as many values as value references were given.
    pub(crate) fn same_length(vrs: usize, values: usize) -> Result<()> {
        if vrs == values {
            Ok(())
        } else {
            Err(Error::Usage(format!(
                "{vrs} value references but {values} values"
            )))
        }
    }

    /// The status of a failed call, if this is one.
    pub fn status(&self) -> Option<Status> {
        match self {
            Error::Call { status, .. } => Some(*status),
            _ => None,
        }
    }
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Error::Load(e) => write!(f, "cannot load the FMU: {e}"),
            Error::Call {
                function,
                status,
                messages,
            } => {
                write!(f, "{function} returned {status:?}")?;
                if !messages.is_empty() {
                    write!(f, ": {}", messages.join("; "))?;
                }
                Ok(())
            }
            Error::Usage(e) => f.write_str(e),
        }
    }
}

impl std::error::Error for Error {}

/// Result of a host operation.
pub type Result<T, E = Error> = std::result::Result<T, E>;
