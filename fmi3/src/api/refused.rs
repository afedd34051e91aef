//! The functions of capabilities these FMUs do not have: refused in every state, with the
//! capability named (3.0.2, 2.5: every function of fmi3Functions.h is exported, and "the
//! recommended implementation for such stub functions is to return fmi3Error after logging the
//! error reason").

use std::ffi::c_void;

use fmu_core::api::guard::guard;
use fmu_core::instance::Failure;
use fmu_core::{Model, Status};

use crate::state::{Function, Rule};

/// The refusal of `f`, whose table row is [`Rule::Refused`]; its pointer arguments are not read.
pub unsafe fn refused<M: Model>(c: *mut c_void, f: Function) -> Status {
    unsafe {
        guard::<M, _>(c, f, |_| {
            Err(Failure::refused(match f.rule() {
                Rule::Refused(why) => format!("not supported: {why}"),
                Rule::In(_) => "not supported by this FMU".to_string(),
            }))
        })
    }
}
