//! The C-function work both versions share, run under a version's [`Call`]: the guard, the
//! pointer checks, the identity check at instantiation, freeing, debug logging, exit from
//! initialization, terminate, reset, the six FMU-state functions and the Model Exchange
//! functions ([`model_exchange`], with the partial derivatives of both interfaces).
//!
//! Each version's `api/` checks its own arguments, then calls these with its `state::Function`.
//!
//! # Safety
//! Every function takes the pointers that the standard specifies for the C function it serves.
//! NULL pointers are refused with Error; non-NULL pointers must point to memory of the size the
//! standard says, and an instance pointer must be NULL or a value returned by the version's
//! instantiate function and not yet freed: the instance tag catches most violations of that
//! rule, not all.
#![allow(clippy::missing_safety_doc)]

pub use crate::call::Call;

mod fmu_state;
pub mod guard;
mod life_cycle;
pub mod model_exchange;
pub mod pointers;

pub use fmu_state::{
    deserialize_fmu_state, free_fmu_state, get_fmu_state, serialize_fmu_state, serialized_fmu_state_size,
    set_fmu_state,
};
pub use life_cycle::{
    check_identity, exit_initialization_mode, free_instance, reset, set_debug_logging, terminate, unload,
};
