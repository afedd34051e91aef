//! What every instance function does around its work: the instance lookup and the guard.
//!
//! The guard applies the state-machine table, catches panics and logs each failure with the
//! function's name.

use std::panic::{catch_unwind, AssertUnwindSafe};

use crate::abi::{Handle as Component, Status};
use crate::call::{Call, State};
use crate::instance::Instance;
use crate::logging::Category;
use crate::outcome::{Failure, Outcome};
use crate::Model;

/// The text of a panic payload.
fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic payload".to_string()
    }
}

/// The instance behind `c`, if it is a live instance of `M`.
pub unsafe fn instance<'a, M: Model>(c: Component) -> Option<&'a mut Instance<M>> {
    let p = c as *mut Instance<M>;
    if p.is_null() || !p.is_aligned() {
        return None;
    }
    // SAFETY: per the module's contract, a non-NULL `c` came from `instantiate`.
    let inst = unsafe { &mut *p };
    inst.tag_is_valid().then_some(inst)
}

/// Runs `body` for the instance `c` if `function` is allowed in its state. Failures are logged
/// as "<function>: <reason>"; a panic is caught, logged and turns the instance Fatal.
pub unsafe fn guard<M: Model, F: Call>(
    c: Component,
    function: F,
    body: impl FnOnce(&mut Instance<M>) -> Outcome<Status>,
) -> Status {
    // SAFETY: forwarded contract.
    let Some(inst) = (unsafe { instance::<M>(c) }) else {
        // Nothing to log to: without an instance there is no logger.
        return Status::Error;
    };
    let result = catch_unwind(AssertUnwindSafe(|| {
        inst.check_call(function)?;
        body(inst)
    }));
    match result {
        Ok(Ok(status)) => status,
        Ok(Err(Failure { status, message })) => {
            inst.log.message(
                status,
                Category::for_status(status),
                &format!("{}: {message}", function.name()),
            );
            status
        }
        Err(payload) => {
            inst.core.state = State::Fatal;
            inst.log.message(
                Status::Fatal,
                Category::Fatal,
                &format!(
                    "{}: internal error ({}); the instance is unusable, only {} is allowed",
                    function.name(),
                    panic_message(payload.as_ref()),
                    F::FREE_INSTANCE
                ),
            );
            Status::Fatal
        }
    }
}

/// fmi2OK for an operation that succeeded.
pub fn ok(r: Outcome) -> Outcome<Status> {
    r.map(|()| Status::Ok)
}

/// The refusal of a function the FMU does not offer.
pub fn unsupported(what: &str) -> Outcome<Status> {
    Err(Failure::refused(format!("not supported: {what}")))
}
