//! The bookkeeping of the refusal suites: a call refused with exactly one error naming the
//! function and the problem, and nothing changed; or accepted with no error.

use std::cell::Cell;

use fmi2::Status;

use super::{Inst, Recorded, Subject, INSTANCE_NAME};

/// Counts the cases of one test.
#[derive(Default)]
pub struct Cases {
    refused: Cell<usize>,
    accepted: Cell<usize>,
}

impl Cases {
    /// `call` must return fmi2Error, log exactly one error "<function>: ..." that contains
    /// `fragment`, and change nothing.
    pub fn refused<M: Subject>(
        &self,
        inst: &Inst<M>,
        function: &str,
        fragment: &str,
        call: impl FnOnce() -> Status,
    ) {
        self.refused.set(self.refused.get() + 1);
        let before = inst.fingerprint();
        let state = inst.state();
        inst.take();
        let status = call();
        let records = inst.take();
        let errors: Vec<_> = records.iter().filter(|r| r.status == Status::Error).collect();
        let label = M::LABEL;
        assert_eq!(
            status,
            Status::Error,
            "{label}: {function} ({fragment}): {records:?}"
        );
        assert_eq!(errors.len(), 1, "{label}: {function} ({fragment}): {records:?}");
        let e = errors[0];
        assert_eq!(e.category, "logStatusError");
        assert_eq!(e.instance, INSTANCE_NAME);
        assert!(
            e.message.starts_with(&format!("{function}: ")) && e.message.contains(fragment),
            "{label}: {function}: expected a message about \"{fragment}\", got \"{}\"",
            e.message
        );
        assert_eq!(
            inst.state(),
            state,
            "{label}: {function} ({fragment}) changed the state"
        );
        assert!(
            inst.fingerprint() == before,
            "{label}: {function} ({fragment}) changed the instance"
        );
    }

    /// `call` must return fmi2OK and log no error.
    pub fn accepted<M: Subject>(&self, inst: &Inst<M>, what: &str, call: impl FnOnce() -> Status) {
        self.accepted.set(self.accepted.get() + 1);
        inst.take();
        let status = call();
        let label = M::LABEL;
        assert_eq!(status, Status::Ok, "{label}: {what}: {:?}", inst.records());
        assert!(inst.errors().is_empty(), "{label}: {what}: {:?}", inst.records());
    }

    pub fn report<M: Subject>(&self, test: &str) {
        println!(
            "{test}, {}: {} refused cases, {} accepted cases",
            M::LABEL,
            self.refused.get(),
            self.accepted.get()
        );
    }
}
