//! What a loaded FMU library holds for all its instances: its identity (GUID or token) and a
//! count of its users.
//!
//! The GUID is built once per load; the count lets the library's destructor free what nothing
//! uses any more.

use std::marker::PhantomData;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use crate::per_load::PerLoad;
use crate::Model;

/// Per-FMU constants computed once per load of the library: the GUID (a hash of the generated
/// modelDescription); and a count of what uses it and the variable table, so that the library's
/// destructor frees both only when nothing does. The constants are immutable while used; the
/// count is all that instances share, and nothing they compute depends on it.
pub struct Fmu<M> {
    guid: PerLoad<Result<String, String>>,
    /// Computes the identity: the GUID (FMI 2.0) or the instantiationToken (FMI 3.0).
    identify: fn() -> Result<String, String>,
    /// Live instances made by fmi2Instantiate, plus the calls of it in progress.
    users: AtomicUsize,
    /// Set by [`Fmu::unload`]: fmi2Instantiate refuses from then on.
    unloading: AtomicBool,
    _model: PhantomData<fn() -> M>,
}

impl<M: Model> Fmu<M> {
    /// For a `static` in the exporting crate of an FMU whose instances are identified by
    /// `identify` (FMI 2.0's GUID, FMI 3.0's instantiationToken).
    pub const fn identified_by(identify: fn() -> Result<String, String>) -> Self {
        Fmu {
            guid: PerLoad::new(),
            identify,
            users: AtomicUsize::new(0),
            unloading: AtomicBool::new(false),
            _model: PhantomData,
        }
    }

    /// The GUID (or token) of the modelDescription generated from `M`'s variable table.
    pub fn guid(&self) -> Result<&str, String> {
        self.guid
            .get_or_init(self.identify)
            .as_deref()
            .map_err(Clone::clone)
    }

    /// A use of the GUID and the variable table, held by an fmi2Instantiate call and then by the
    /// instance it makes; `None` once the library is being unloaded.
    pub fn enter(&'static self) -> Option<FmuUse> {
        // SeqCst on both sides (here and in `unload`): either `unload` sees this use, or this
        // sees `unloading`.
        self.users.fetch_add(1, Ordering::SeqCst);
        let user = FmuUse(&self.users);
        (!self.unloading.load(Ordering::SeqCst)).then_some(user)
    }

    /// Frees the GUID and the variable table if no instance is alive and no fmi2Instantiate is
    /// running; refuses fmi2Instantiate from then on. Called by the destructor that
    /// each version's `export_fmu!` registers, which runs when the library is unloaded (`dlclose`) or
    /// the process exits. At exit, live instances (a host that did not free them, or other
    /// threads still running) keep both, so nothing in use is freed.
    ///
    /// # Safety
    /// No reference to the variable table or the GUID obtained outside an instance or an
    /// fmi2Instantiate call may be used afterwards.
    pub unsafe fn unload(&self) {
        self.unloading.store(true, Ordering::SeqCst);
        if self.users.load(Ordering::SeqCst) == 0 {
            // SAFETY: nothing uses them (no instance, no fmi2Instantiate, and none can start),
            // and the caller's contract covers any other holder.
            unsafe {
                self.guid.release();
                M::variable_table().release();
            }
        }
    }

    /// Whether the GUID has been computed (and not freed since).
    pub fn is_loaded(&self) -> bool {
        self.guid.is_built()
    }
}

/// One use of an [`Fmu`]'s per-load data, given back when dropped.
pub struct FmuUse(&'static AtomicUsize);

impl Drop for FmuUse {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::SeqCst);
    }
}
