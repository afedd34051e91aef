//! The FMU-state functions of both versions: get, set, free, serialize and deserialize a state,
//! each run under the [`Call`] of the version's C function.
//!
//! The handle and the byte format are in [`crate::snapshot`].

use std::ffi::c_char;

use libc::size_t;

use super::guard::guard;
use super::pointers::{out, slice, slice_mut};
use crate::abi::{FmuState, Handle as Component, Status};
use crate::call::Call;
use crate::instance_core::Core;
use crate::outcome::Failure;
use crate::snapshot;
use crate::Model;

/// `fmi2GetFMUstate`, `fmi3GetFMUState`.
pub unsafe fn get_fmu_state<M: Model>(f: impl Call, c: Component, state: *mut FmuState) -> Status {
    unsafe {
        guard::<M, _>(c, f, |inst| {
            let slot = out(state, "FMUstate")?;
            snapshot::store(slot, inst.save(), inst.guid())
        })
    }
}

/// `fmi2SetFMUstate`, `fmi3SetFMUState`.
pub unsafe fn set_fmu_state<M: Model>(f: impl Call, c: Component, state: FmuState) -> Status {
    unsafe {
        guard::<M, _>(c, f, |inst| {
            let snap = snapshot::resolve::<M>(state, inst.guid())?;
            inst.check_interface_of(&snap.core)?;
            inst.restore(&snap.core);
            Ok(Status::Ok)
        })
    }
}

/// `fmi2FreeFMUstate`, `fmi3FreeFMUState`: sets `*state` to NULL.
pub unsafe fn free_fmu_state<M: Model>(f: impl Call, c: Component, state: *mut FmuState) -> Status {
    unsafe {
        guard::<M, _>(c, f, |inst| {
            snapshot::free::<M>(out(state, "FMUstate")?, inst.guid())
        })
    }
}

/// `fmi2SerializedFMUstateSize`, `fmi3SerializedFMUStateSize`.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    f: impl Call,
    c: Component,
    state: FmuState,
    size: *mut size_t,
) -> Status {
    unsafe {
        guard::<M, _>(c, f, |inst| {
            let size = out(size, "size")?;
            let snap = snapshot::resolve::<M>(state, inst.guid())?;
            *size = snapshot::encode(inst.guid(), &snap.core)?.len();
            Ok(Status::Ok)
        })
    }
}

/// `fmi2SerializeFMUstate`, `fmi3SerializeFMUState`: `size` must be at least fmi2SerializedFMUstateSize.
pub unsafe fn serialize_fmu_state<M: Model>(
    f: impl Call,
    c: Component,
    state: FmuState,
    bytes: *mut c_char,
    size: size_t,
) -> Status {
    unsafe {
        guard::<M, _>(c, f, |inst| {
            let snap = snapshot::resolve::<M>(state, inst.guid())?;
            let data = snapshot::encode(inst.guid(), &snap.core)?;
            if size < data.len() {
                return Err(Failure::refused(format!(
                    "size = {size} is too small: the state needs {} bytes (the size that SerializedFMUStateSize gives)",
                    data.len()
                )));
            }
            let dest = slice_mut(bytes as *mut u8, data.len(), "serializedState")?;
            dest.copy_from_slice(&data);
            Ok(Status::Ok)
        })
    }
}

/// `fmi2DeSerializeFMUstate`, `fmi3DeserializeFMUState`: creates a state (or overwrites `*state`); the instance itself is
/// not changed. A state of the other interface is refused here already: it could never be set.
pub unsafe fn deserialize_fmu_state<M: Model>(
    f: impl Call,
    c: Component,
    bytes: *const c_char,
    size: size_t,
    state: *mut FmuState,
) -> Status {
    unsafe {
        guard::<M, _>(c, f, |inst| {
            let slot = out(state, "FMUstate")?;
            let data = slice(bytes as *const u8, size, "serializedState")?;
            let core: Core<M> = snapshot::decode(inst.guid(), data)?;
            core.check_restorable()?;
            inst.check_interface_of(&core)?;
            snapshot::store(slot, core, inst.guid())
        })
    }
}
