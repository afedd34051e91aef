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
