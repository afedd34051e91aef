//! What a recording host logger of either version keeps: the messages of one instance.

use std::sync::Mutex;

use crate::Status;

/// One message, as the logger received it.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    pub instance: String,
    pub status: Status,
    pub category: String,
    pub message: String,
}

/// The messages of one instance, in the order they came.
#[derive(Debug, Default)]
pub struct Records(Mutex<Vec<Record>>);

impl Records {
    /// Adds a message.
    pub fn push(&self, r: Record) {
        self.0.lock().unwrap().push(r);
    }

    /// The records so far.
    pub fn records(&self) -> Vec<Record> {
        self.0.lock().unwrap().clone()
    }

    /// The records so far, leaving the list empty.
    pub fn take(&self) -> Vec<Record> {
        std::mem::take(&mut *self.0.lock().unwrap())
    }

    /// The messages with status Error.
    pub fn errors(&self) -> Vec<String> {
        self.records()
            .into_iter()
            .filter(|r| r.status == Status::Error)
            .map(|r| r.message)
            .collect()
    }
}

/// What holds the records of one instance: a recording host logger, or an instance handle whose
/// logger keeps them. The methods are [`Records`]'s, written once for the loggers and handles of
/// both versions.
pub trait Recorded {
    /// The records.
    fn log(&self) -> &Records;

    /// The records so far.
    fn records(&self) -> Vec<Record> {
        self.log().records()
    }

    /// The records so far, leaving the list empty.
    fn take(&self) -> Vec<Record> {
        self.log().take()
    }

    /// The messages with status Error.
    fn errors(&self) -> Vec<String> {
        self.log().errors()
    }
}
