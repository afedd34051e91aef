//! The harness's look inside an instance: its state, and its core serialized.
//!
//! The `fmi2Component` is a `*mut fmi2::Instance<M>`; its core, serialized, compares every field
//! bit for bit.

use fmi2::ffi::Component;
use fmi2::state::State;
use fmi2::{Core, Instance, Model};

/// The instance behind a live component.
pub(crate) fn instance<'a, M: Model>(c: Component) -> &'a Instance<M> {
    // SAFETY: only called with components returned by api::instantiate and not yet freed.
    unsafe { &*(c as *const Instance<M>) }
}

/// The instance's core, serialized: equal bytes mean equal cores, NaN payloads included.
pub(crate) fn encoded<M: Model>(c: Component) -> Vec<u8> {
    let inst = instance::<M>(c);
    fmi2::snapshot::encode(inst.guid(), inst.core()).expect("a core always encodes")
}

/// A fresh core (as fmi2Instantiate and fmi2Reset make it) for the instance `c`, serialized.
pub(crate) fn fresh<M: Model>(c: Component) -> Vec<u8> {
    fmi2::snapshot::encode(instance::<M>(c).guid(), &Core::<M>::fresh()).expect("a core always encodes")
}

pub(crate) fn state_of<M: Model>(c: Component) -> State {
    instance::<M>(c).core().state()
}
