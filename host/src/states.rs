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

/// The FMU-state methods of an instance type with fields `states` ([`States`]), `c` (the
/// instance pointer) and a `call(name, |functions, c| status)` method, for the C names of one
/// FMI version (`get`, `set`, `free`, `size`, `serialize`, `deserialize`) and its byte type;
/// and its `Drop`, which frees the states still held and then the instance.
macro_rules! fmu_state_calls {
    ($instance:ty, $byte:ty, $get:literal, $set:literal, $free:literal, $size:literal,
     $serialize:literal, $deserialize:literal) => {
        impl $instance {
            #[doc = concat!("`", $get, "` into a new state.")]
            pub fn get_fmu_state(&mut self) -> Result<FmuState> {
                let mut p: *mut std::ffi::c_void = std::ptr::null_mut();
                // SAFETY: `p` is a valid out-parameter, NULL asks for a new state.
                self.call($get, |f, c| unsafe { (f.get_fmu_state)(c, &mut p) })?;
                Ok(self.states.track(p))
            }

            #[doc = concat!("`", $get, "` into an existing state (the FMU may reuse its memory).")]
            pub fn update_fmu_state(&mut self, state: &FmuState) -> Result<()> {
                let mut p = self.states.get(state)?;
                // SAFETY: `p` is a live state of this instance.
                self.call($get, |f, c| unsafe { (f.get_fmu_state)(c, &mut p) })?;
                self.states.update(state, p);
                Ok(())
            }

            #[doc = concat!("`", $set, "`.")]
            pub fn set_fmu_state(&mut self, state: &FmuState) -> Result<()> {
                let p = self.states.get(state)?;
                // SAFETY: `p` is a live state of this instance.
                self.call($set, |f, c| unsafe { (f.set_fmu_state)(c, p) })
            }

            #[doc = concat!("`", $free, "`. If the FMU refuses, the state stays with the instance")]
            /// and is tried again when the instance is dropped.
            pub fn free_fmu_state(&mut self, state: FmuState) -> Result<()> {
                let mut p = self.states.get(&state)?;
                // SAFETY: `p` is a live state of this instance.
                self.call($free, |f, c| unsafe { (f.free_fmu_state)(c, &mut p) })?;
                self.states.remove(state);
                Ok(())
            }

            #[doc = concat!("`", $size, "`, then `", $serialize, "`.")]
            pub fn serialize_fmu_state(&mut self, state: &FmuState) -> Result<Vec<u8>> {
                let p = self.states.get(state)?;
                let mut size = 0usize;
                // SAFETY: `size` is a valid out-parameter.
                self.call($size, |f, c| unsafe {
                    (f.serialized_fmu_state_size)(c, p, &mut size)
                })?;
                let mut bytes = vec![0u8; size];
                // SAFETY: `bytes` has `size` bytes.
                self.call($serialize, |f, c| unsafe {
                    (f.serialize_fmu_state)(c, p, bytes.as_mut_ptr() as *mut $byte, size)
                })?;
                Ok(bytes)
            }

            #[doc = concat!("`", $deserialize, "` into a new state.")]
            pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<FmuState> {
                let mut p: *mut std::ffi::c_void = std::ptr::null_mut();
                // SAFETY: `bytes` has `bytes.len()` bytes; `p` is a valid out-parameter.
                self.call($deserialize, |f, c| unsafe {
                    (f.deserialize_fmu_state)(c, bytes.as_ptr() as *const $byte, bytes.len(), &mut p)
                })?;
                Ok(self.states.track(p))
            }

            /// The FMU states this instance still holds.
            pub fn live_fmu_states(&self) -> usize {
                self.states.len()
            }
        }

        impl Drop for $instance {
            fn drop(&mut self) {
                let f = self.shared.functions;
                for mut p in self.states.drain() {
                    // SAFETY: a live state of this live instance.
                    unsafe { (f.free_fmu_state)(self.c, &mut p) };
                }
                // SAFETY: the instance is live and freed once; the environment is dropped after
                // this.
                unsafe { (f.free_instance)(self.c) };
            }
        }
    };
}

pub(crate) use fmu_state_calls;
