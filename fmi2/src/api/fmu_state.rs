//! The FMU-state functions (fmi2GetFMUstate ... fmi2DeSerializeFMUstate): the core's, whose work
//! and byte format both versions share; [`crate::export_fmu!`] runs them under this layer's
//! [`crate::state::Function`] rows.

pub use fmu_core::api::{
    deserialize_fmu_state, free_fmu_state, get_fmu_state, serialize_fmu_state, serialized_fmu_state_size,
    set_fmu_state,
};
