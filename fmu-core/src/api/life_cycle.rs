//! The life-cycle work both versions share: the identity check at instantiation, freeing an
//! instance, the library's destructor, debug logging, and exit from initialization, terminate
//! and reset under the version's [`Call`].

use std::ffi::{c_char, CStr};
use std::panic::catch_unwind;

use super::guard::{guard, instance, ok};
use super::pointers::slice;
use crate::abi::{Handle, Status};
use crate::call::Call;
use crate::instance::Instance;
use crate::library::{Fmu, FmuUse};
use crate::outcome::Failure;
use crate::Model;

/// What an instantiate function checks of the library and of the identity the host passes
/// (FMI 2.0's `guid`, FMI 3.0's `instantiationToken`, named `what` in messages): a use of the
/// library's per-load data, to be held by the instance, and the expected identity; or the
/// reason to refuse.
///
/// # Safety
/// `given` is NULL or a NUL-terminated string.
pub unsafe fn check_identity<M: Model>(
    fmu: &'static Fmu<M>,
    what: &str,
    given: *const c_char,
) -> Result<(FmuUse, &'static str), String> {
    // Held by the instance until it is freed: the library's destructor leaves the identity and
    // the variable table alone while it is held.
    let Some(fmu_use) = fmu.enter() else {
        return Err("the FMU's shared library is being unloaded".into());
    };
    let expected = match fmu.guid() {
        Ok(g) => g,
        Err(e) => return Err(format!("cannot build the model description: {e}")),
    };
    if given.is_null() {
        return Err(format!("wrong {what}: NULL given, expected {expected}"));
    }
    // SAFETY: a NUL-terminated string per the caller's contract.
    let given = unsafe { CStr::from_ptr(given) }.to_string_lossy();
    if given != expected {
        return Err(format!(
            "wrong {what}: the FMU was built with {expected}, the caller gave {given} (modelDescription.xml and binary do not match)"
        ));
    }
    Ok((fmu_use, expected))
}

/// The library's destructor (registered by each version's `export_fmu!`): frees the identity
/// and the variable table unless an instance still uses them ([`Fmu::unload`]).
///
/// # Safety
/// Only for the destructor of the library that exports `fmu`, which runs once nothing of the
/// library can be called any more, or at process exit.
pub unsafe fn unload<M: Model>(fmu: &'static Fmu<M>) {
    // A destructor must not unwind into the dynamic loader.
    // SAFETY: the caller's contract is `Fmu::unload`'s.
    let _ = catch_unwind(|| unsafe { fmu.unload() });
}

/// `fmi2FreeInstance`, `fmi3FreeInstance`: allowed in every state.
pub unsafe fn free_instance<M: Model>(c: Handle) {
    // SAFETY: module contract.
    if let Some(inst) = unsafe { instance::<M>(c) } {
        inst.invalidate();
        // SAFETY: created by Box::into_raw in an instantiate function, and the tag was valid.
        drop(unsafe { Box::from_raw(c as *mut Instance<M>) });
    }
}

/// `fmi2SetDebugLogging`, `fmi3SetDebugLogging` (their `loggingOn` read as "not zero").
pub unsafe fn set_debug_logging<M: Model>(
    f: impl Call,
    c: Handle,
    logging_on: bool,
    n: usize,
    categories: *const *const c_char,
) -> Status {
    unsafe {
        guard::<M, _>(c, f, |inst| {
            let ptrs = slice(categories, n, "categories")?;
            let mut names = Vec::with_capacity(ptrs.len());
            for &p in ptrs {
                if p.is_null() {
                    return Err(Failure::refused("a category name is NULL"));
                }
                // SAFETY: a NUL-terminated string per the standard.
                let name = CStr::from_ptr(p)
                    .to_str()
                    .map_err(|_| Failure::refused("a category name is not valid UTF-8"))?;
                names.push(name);
            }
            ok(inst.set_debug_logging(logging_on, &names))
        })
    }
}

/// `fmi2ExitInitializationMode`, `fmi3ExitInitializationMode`.
pub unsafe fn exit_initialization_mode<M: Model>(f: impl Call, c: Handle) -> Status {
    unsafe { guard::<M, _>(c, f, |inst| ok(inst.exit_initialization_mode())) }
}

/// `fmi2Terminate`, `fmi3Terminate`.
pub unsafe fn terminate<M: Model>(f: impl Call, c: Handle) -> Status {
    unsafe { guard::<M, _>(c, f, |inst| ok(inst.terminate())) }
}

/// `fmi2Reset`, `fmi3Reset`.
pub unsafe fn reset<M: Model>(f: impl Call, c: Handle) -> Status {
    unsafe { guard::<M, _>(c, f, |inst| ok(inst.reset())) }
}
