//! What can go wrong in a run of the master, and the check that turns an FMI status into it.

use std::fmt;
use std::path::PathBuf;

use fmi::fmi2::{Fmi2Error, Fmi2Res};
use fmi::fmi3::{Fmi3Error, Fmi3Res};

#[derive(Debug)]
pub enum Error {
    /// An FMU file is not where it should be.
    MissingFmu(PathBuf),
    /// Loading, extracting or instantiating an FMU failed.
    Import {
        path: PathBuf,
        source: fmi::Error,
    },
    /// fmi2Instantiate / fmi3InstantiateCoSimulation failed (or the shared library did not load).
    Instantiate {
        model: &'static str,
        source: fmi::Error,
    },
    /// An FMI call returned Discard, Error or Fatal.
    Call {
        model: &'static str,
        call: &'static str,
        status: String,
    },
    /// fmi3DoStep set one of its flags (eventHandlingNeeded, terminateSimulation, earlyReturn),
    /// which this loop neither allowed nor can follow.
    StepRequest {
        model: &'static str,
        flag: &'static str,
        time: f64,
    },
    UnknownVariable {
        model: &'static str,
        name: String,
    },
    WrongType {
        model: &'static str,
        name: String,
        expected: &'static str,
    },
    /// modelDescription.xml could not be read for what the `fmi` crate's reader leaves out.
    Description {
        path: PathBuf,
        message: String,
    },
    /// An Enumeration variable's declared type is not among the TypeDefinitions.
    UnknownType {
        model: &'static str,
        name: String,
        declared_type: String,
    },
    /// An Enumeration variable's type has no item of that name (or value).
    UnknownItem {
        model: &'static str,
        name: String,
        item: String,
        /// The type's items, as `name = value`.
        items: Vec<String>,
    },
    /// The stop time is not a whole number of steps.
    BadTiming {
        stop_time: f64,
        step: f64,
    },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::MissingFmu(path) => write!(
                f,
                "{} not found: build it with `cargo run --release -p packaging`",
                path.display()
            ),
            Error::Import { path, source } => write!(f, "{}: {source}", path.display()),
            Error::Instantiate { model, source } => {
                write!(f, "{model}: instantiation failed: {source}")
            }
            Error::Call { model, call, status } => write!(f, "{model}: {call} returned {status}"),
            Error::StepRequest { model, flag, time } => {
                write!(f, "{model}: fmi3DoStep set {flag} at t = {time}")
            }
            Error::UnknownVariable { model, name } => {
                write!(f, "{model} has no variable named {name:?}")
            }
            Error::WrongType {
                model,
                name,
                expected,
            } => write!(f, "{model}: {name:?} is not of type {expected}"),
            Error::Description { path, message } => write!(f, "{}: {message}", path.display()),
            Error::UnknownType {
                model,
                name,
                declared_type,
            } => write!(
                f,
                "{model}: {name:?} has the type {declared_type:?}, which TypeDefinitions lacks"
            ),
            Error::UnknownItem {
                model,
                name,
                item,
                items,
            } => write!(
                f,
                "{model}: {name:?} has no item {item:?} (its items: {})",
                items.join(", ")
            ),
            Error::BadTiming { stop_time, step } => {
                write!(f, "stop time {stop_time} is not a multiple of step {step}")
            }
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Error::Import { source, .. } | Error::Instantiate { source, .. } => Some(source),
            _ => None,
        }
    }
}

/// Turns an FMI status into an error naming the model and the call.
pub(crate) trait Check {
    fn check(self, model: &'static str, call: &'static str) -> Result<(), Error>;
}

impl Check for Result<Fmi2Res, Fmi2Error> {
    fn check(self, model: &'static str, call: &'static str) -> Result<(), Error> {
        self.map(|_| ()).map_err(|status| Error::Call {
            model,
            call,
            status: status.to_string(),
        })
    }
}

impl Check for Result<Fmi3Res, Fmi3Error> {
    fn check(self, model: &'static str, call: &'static str) -> Result<(), Error> {
        self.map(|_| ()).map_err(|status| Error::Call {
            model,
            call,
            status: status.to_string(),
        })
    }
}
