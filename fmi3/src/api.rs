//! The FMI 3.0 functions, generic over the model. [`crate::export_fmu!`] exports them under their
//! C names.
//!
//! Each function checks its pointers and array lengths, then runs inside the core's guard
//! with this layer's [`crate::state::Function`] table: the guard looks up the instance, applies
//! the table, catches any panic (logged, fmi3Fatal: no panic crosses the C boundary) and logs
//! every failure with the function's name. Where FMI 3.0 does what FMI 2.0 does (debug logging,
//! exit from initialization, terminate, reset, the six FMU-state functions, freeing), the
//! macro calls the core's function (`fmu_core::api`) with the FMI 3.0 name and table; the Model
//! Exchange functions are this layer's C signatures over the core's work
//! (`fmu_core::api::model_exchange`), which FMI 2.0's share. The groups
//! follow the standard's: life cycle, values, FMU state, model exchange (with the partial
//! derivatives of both interfaces), co-simulation, and the refusals of what these FMUs do not
//! offer.
//!
//! # Safety
//! Every function takes the pointers that FMI 3.0.2 specifies for it. NULL pointers are refused
//! with fmi3Error (or NULL from an instantiate function); non-NULL pointers must point to memory
//! of the size the standard says (for value arrays: `nValues` elements), and an instance must be
//! NULL or a value returned by [`instantiate_co_simulation`] or [`instantiate_model_exchange`]
//! and not yet freed: the instance tag catches most violations of that rule, not all.
#![allow(clippy::missing_safety_doc)]

mod co_simulation;
mod fmu_state;
mod life_cycle;
mod model_exchange;
mod refused;
mod values;

pub use co_simulation::do_step;
pub use fmu_state::{
    deserialize_fmu_state, free_fmu_state, get_fmu_state, serialize_fmu_state, serialized_fmu_state_size,
    set_fmu_state,
};
pub use life_cycle::{
    enter_initialization_mode, get_version, instantiate_co_simulation, instantiate_model_exchange,
    instantiate_other, token, CoSimulationArguments, ModelExchangeArguments,
};
pub use model_exchange::{
    completed_integrator_step, enter_continuous_time_mode, enter_event_mode, get_adjoint_derivative,
    get_continuous_state_derivatives, get_continuous_states, get_directional_derivative,
    get_event_indicators, get_nominals_of_continuous_states, get_number_of_continuous_states,
    get_number_of_event_indicators, set_continuous_states, set_time, update_discrete_states,
    DiscreteStatesOut, Jacobian,
};
pub use refused::refused;
pub use values::{
    get_binary, get_boolean, get_float64, get_int32, get_int64, get_none, get_string, set_binary,
    set_boolean, set_float64, set_int32, set_int64, set_none, set_string,
};
