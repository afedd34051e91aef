//! What a run of either call-sequence driver leaves behind, freed: the end of every run.

use std::ffi::c_void;

use fmi2::Status;

/// A call-sequence driver of either version: up to two instances and a pool of four FMU
/// states, freed at the end of a run through the version's own functions.
pub(crate) trait Release {
    /// A live instance and what it needs to stay alive (its logger).
    type Slot;

    /// The instances and the pool of states.
    fn parts(&mut self) -> (&mut [Option<Self::Slot>; 2], &mut [*mut c_void; 4]);

    /// Makes a live instance in the first slot, for freeing states when none is left.
    fn fresh(&mut self);

    /// Frees `state` through `slot`'s instance.
    ///
    /// # Safety
    /// `slot` is live and `state` a live state of its model.
    unsafe fn free_state(slot: &Self::Slot, state: &mut *mut c_void) -> Status;

    /// Frees `slot`'s instance.
    ///
    /// # Safety
    /// `slot` is live; it is freed once.
    unsafe fn free_instance(slot: Self::Slot);

    /// Frees every state (through a live instance, made for that if need be), then every
    /// instance.
    fn release(&mut self) {
        let (slots, states) = self.parts();
        if states.iter().all(|s| s.is_null()) {
            return self.free_instances();
        }
        if slots.iter().all(Option::is_none) {
            self.fresh();
        }
        let (slots, states) = self.parts();
        let live = slots.iter().flatten().next().expect("a live instance");
        for s in states.iter_mut().filter(|s| !s.is_null()) {
            // SAFETY: a live state of this model, through a live instance.
            let status = unsafe { Self::free_state(live, s) };
            assert_eq!(status, Status::Ok, "a state could not be freed");
        }
        self.free_instances();
    }

    /// Frees every instance left.
    fn free_instances(&mut self) {
        for slot in self.parts().0.iter_mut().filter_map(Option::take) {
            // SAFETY: a live instance, taken out of its slot: freed once.
            unsafe { Self::free_instance(slot) };
        }
    }
}
