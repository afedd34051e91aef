//! A model's library in a test process: its one [`Fmu`], its GUID, and fmi2Instantiate.

use std::any::Any;
use std::ffi::{c_int, CString};
use std::sync::{Mutex, PoisonError};

use crate::api;
use crate::ffi::{Boolean, CallbackFunctions, Component, FmiString, FALSE};
use crate::{Fmu, Model};

/// The [`Fmu`] of `M` in this process: made on first use and kept for good, one per model
/// type, as the `static` of [`crate::export_fmu!`] is one per library. A generic function
/// cannot have a `static` of its own type, hence the list.
pub fn fmu<M: Model>() -> &'static Fmu<M> {
    static LIBRARIES: Mutex<Vec<&'static (dyn Any + Send + Sync)>> = Mutex::new(Vec::new());
    // A panic while the lock was held (none can happen between lock and push) leaves the list
    // whole.
    let mut libraries = LIBRARIES.lock().unwrap_or_else(PoisonError::into_inner);
    if let Some(fmu) = libraries.iter().find_map(|l| l.downcast_ref::<Fmu<M>>()) {
        return fmu;
    }
    let fmu: &'static Fmu<M> = Box::leak(Box::new(Fmu::identified_by(crate::description::guid::<M>)));
    libraries.push(fmu);
    fmu
}

/// `M`'s GUID, as a host passes it.
pub fn guid<M: Model>() -> CString {
    CString::new(fmu::<M>().guid().unwrap()).unwrap()
}

/// fmi2Instantiate with every argument under the test's control.
///
/// # Safety
/// Each pointer is NULL or valid: NUL-terminated strings, a callback struct whose logger can
/// take its componentEnvironment for as long as the instance lives.
pub unsafe fn instantiate_raw<M: Model>(
    name: FmiString,
    fmu_type: c_int,
    guid: FmiString,
    resources: FmiString,
    functions: *const CallbackFunctions,
    logging_on: bool,
) -> Component {
    // SAFETY: the caller's contract.
    unsafe {
        api::instantiate::<M>(
            fmu::<M>(),
            name,
            fmu_type,
            guid,
            resources,
            functions,
            FALSE,
            Boolean::from(logging_on),
        )
    }
}
