//! The FMU states of one instance as handles it owns, the same for both FMI versions: a handle
//! names its instance, so a state is never set on another instance, and one freed is never used.

use std::collections::HashMap;
use std::ffi::c_void;
use std::sync::atomic::{AtomicU64, Ordering};

use crate::{Error, Result};

/// A handle to an FMU state of one instance; freed by the instance's `free_fmu_state` or with
/// the instance.
#[derive(Debug, PartialEq, Eq, Hash)]
pub struct FmuState {
    instance: u64,
    key: u64,
}

/// The FMU's state pointers of one instance, by handle.
pub(crate) struct States {
    instance: u64,
    pointers: HashMap<u64, *mut c_void>,
    next: u64,
}

impl States {
    /// The table of a new instance, with an id no other instance of this process has.
    pub(crate) fn new() -> States {
        static IDS: AtomicU64 = AtomicU64::new(1);
        States {
            instance: IDS.fetch_add(1, Ordering::Relaxed),
            pointers: HashMap::new(),
            next: 0,
        }
    }

    /// The pointer of `state`, if it is a live state of this instance.
    pub(crate) fn get(&self, state: &FmuState) -> Result<*mut c_void> {
        if state.instance != self.instance {
            return Err(Error::Usage("the FMU state belongs to another instance".into()));
        }
        self.pointers
            .get(&state.key)
            .copied()
            .ok_or_else(|| Error::Usage("the FMU state was freed".into()))
    }

    /// A new handle for the pointer `p`.
    pub(crate) fn track(&mut self, p: *mut c_void) -> FmuState {
        self.next += 1;
        self.pointers.insert(self.next, p);
        FmuState {
            instance: self.instance,
            key: self.next,
        }
    }

    /// Points `state` at `p` (the FMU may have moved it when updating it).
    pub(crate) fn update(&mut self, state: &FmuState, p: *mut c_void) {
        self.pointers.insert(state.key, p);
    }

    /// Forgets `state` (the FMU freed it).
    pub(crate) fn remove(&mut self, state: FmuState) {
        self.pointers.remove(&state.key);
    }

    pub(crate) fn len(&self) -> usize {
        self.pointers.len()
    }

    /// Every pointer still held, for freeing them with the instance.
    pub(crate) fn drain(&mut self) -> impl Iterator<Item = *mut c_void> + '_ {
        self.pointers.drain().map(|(_, p)| p)
    }
}
