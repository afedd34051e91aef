//! A fresh instance core, serialized: what fmi2Instantiate and fmi2Reset must give.
//!
//! Compared with `fmi2::testing::white_box::encoded`, which serializes the same way, so equal
//! bytes mean equal cores, NaN payloads included.

use fmi2::ffi::Component;
use fmi2::testing::white_box::instance;
use fmu_core::{Core, Model};

/// A fresh core (as fmi2Instantiate and fmi2Reset make it) for the instance `c`, serialized.
///
/// # Safety
/// As for [`instance`]: `c` is a live instance of `M`.
pub(crate) unsafe fn fresh<M: Model>(c: Component) -> Vec<u8> {
    // SAFETY: the caller's contract.
    let guid = unsafe { instance::<M>(c) }.guid();
    fmu_core::snapshot::encode(guid, &Core::<M>::fresh()).expect("a core always encodes")
}
