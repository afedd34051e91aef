//! White-box reads of the instance behind a component: what the API cannot show, or refuses.

use crate::abi::Handle as Component;
use crate::call::State;
use crate::logging::Category;
use crate::{Instance, Model};

/// The instance behind a component: a component of this layer is a `*mut Instance<M>`. The only
/// way to look at an instance in state Fatal, where the API refuses everything.
///
/// # Safety
/// `c` was returned by `api::instantiate::<M>` and is not freed, and no call of the API on it
/// runs while the reference is used.
pub unsafe fn instance<'a, M: Model>(c: Component) -> &'a Instance<M> {
    // SAFETY: the caller's contract.
    unsafe { &*(c as *const Instance<M>) }
}

/// The FMI state, read from the instance itself.
///
/// # Safety
/// As for [`instance`].
pub unsafe fn state_of<M: Model>(c: Component) -> State {
    // SAFETY: the caller's contract.
    unsafe { instance::<M>(c) }.core().state()
}

/// The FMU's time, read from the instance itself.
///
/// # Safety
/// As for [`instance`].
pub unsafe fn time_of<M: Model>(c: Component) -> f64 {
    // SAFETY: the caller's contract.
    unsafe { instance::<M>(c) }.core().time()
}

/// The instance's core in the serialized-state format: equal bytes mean equal cores, NaN
/// payloads included.
///
/// # Safety
/// As for [`instance`].
pub unsafe fn encoded<M: Model>(c: Component) -> Vec<u8> {
    // SAFETY: the caller's contract.
    let inst = unsafe { instance::<M>(c) };
    crate::snapshot::encode(inst.guid(), inst.core()).expect("a core always encodes")
}

/// Everything the instance holds: its core as [`encoded`], then which log categories are
/// enabled.
///
/// # Safety
/// As for [`instance`].
pub unsafe fn peek<M: Model>(c: Component) -> Vec<u8> {
    // SAFETY: the caller's contract.
    let mut bytes = unsafe { encoded::<M>(c) };
    // SAFETY: as above.
    let log = unsafe { instance::<M>(c) }.log();
    for cat in [
        Category::Events,
        Category::Warning,
        Category::Discard,
        Category::Error,
        Category::Fatal,
        Category::Calls,
    ] {
        bytes.push(u8::from(log.is_enabled(cat)));
    }
    bytes
}
