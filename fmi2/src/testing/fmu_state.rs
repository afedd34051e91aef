//! [`Inst`]'s FMU state calls: get, set, free, serialize and deserialize.

use std::ptr::null_mut;

use super::{Inst, Recorded};
use crate::api;
use crate::ffi::FmuState;
use crate::{Model, Status};

// SAFETY (every call below): the handle owns a live component, every buffer has the length
// passed with it, and `s` is NULL or a state the layer made and has not freed (of this FMU or
// another), which is what the layer checks for.
//
// That contract on `s` is not marked `unsafe`: the tests pass states they got from the layer,
// to check its answers, and an `unsafe` block at each call would say nothing more.
#[allow(clippy::not_unsafe_ptr_arg_deref)]
impl<M: Model> Inst<M> {
    pub fn get_state(&self, s: &mut FmuState) -> Status {
        unsafe { api::get_fmu_state::<M>(crate::state::Function::GetFmuState, self.c(), s) }
    }

    pub fn set_state(&self, s: FmuState) -> Status {
        unsafe { api::set_fmu_state::<M>(crate::state::Function::SetFmuState, self.c(), s) }
    }

    pub fn free_state(&self, s: &mut FmuState) -> Status {
        unsafe { api::free_fmu_state::<M>(crate::state::Function::FreeFmuState, self.c(), s) }
    }

    pub fn state_size(&self, s: FmuState) -> (Status, usize) {
        let mut size = usize::MAX;
        let st = unsafe {
            api::serialized_fmu_state_size::<M>(
                crate::state::Function::SerializedFmuStateSize,
                self.c(),
                s,
                &mut size,
            )
        };
        (st, size)
    }

    /// fmi2SerializedFMUstateSize + fmi2SerializeFMUstate, both asserted fmi2OK.
    pub fn serialize(&self, s: FmuState) -> Vec<u8> {
        let (st, size) = self.state_size(s);
        assert_eq!(st, Status::Ok, "{:?}", self.records());
        let mut bytes = vec![0u8; size];
        let st = unsafe {
            api::serialize_fmu_state::<M>(
                crate::state::Function::SerializeFmuState,
                self.c(),
                s,
                bytes.as_mut_ptr().cast(),
                size,
            )
        };
        assert_eq!(st, Status::Ok, "{:?}", self.records());
        bytes
    }

    pub fn deserialize(&self, bytes: &[u8], s: &mut FmuState) -> Status {
        unsafe {
            api::deserialize_fmu_state::<M>(
                crate::state::Function::DeSerializeFmuState,
                self.c(),
                bytes.as_ptr().cast(),
                bytes.len(),
                s,
            )
        }
    }

    /// The instance's serialized FMU state, taken through the API (a temporary FMUstate).
    pub fn snapshot(&self) -> Vec<u8> {
        let mut s = null_mut();
        assert_eq!(self.get_state(&mut s), Status::Ok, "{:?}", self.records());
        let bytes = self.serialize(s);
        assert_eq!(self.free_state(&mut s), Status::Ok);
        assert!(s.is_null());
        bytes
    }
}
