//! The FMI 2.0 Co-Simulation functions, generic over the model. [`crate::export_fmu!`] exports
//! them under their C names.
//!
//! Each function checks its pointers, then runs inside a guard, which looks up the instance,
//! applies the state-machine table, catches any panic (logged, fmi2Fatal: no panic crosses the C
//! boundary) and logs every failure with the function's name. The functions are grouped as the
//! standard groups them: life cycle, values, FMU state, co-simulation.
//!
//! # Safety
//! Every function takes the pointers that FMI 2.0 specifies for it. NULL pointers are refused
//! with fmi2Error; non-NULL pointers must point to memory of the size the standard says (for
//! arrays: `nvr` elements), and `c` must be NULL or a value returned by [`instantiate`] and not
//! yet freed: the instance tag catches most violations of that rule, not all.
//!
//! The functions whose work is the same in FMI 3.0 (freeing, exit from initialization,
//! terminate, reset, the six FMU-state functions) are the core's (`fmu_core::api`), re-exported
//! here; they take the C function they serve as a [`Call`], which this layer's macro passes as
//! its [`crate::state::Function`]. The Model Exchange group (`model_exchange.rs`, with the
//! directional derivative both interfaces share) sits beside `co_simulation.rs`: its work is the
//! core's too (`fmu_core::api::model_exchange`), under this layer's C signatures and argument
//! names.
#![allow(clippy::missing_safety_doc)]

pub use fmu_core::api::{guard, pointers, Call};

mod co_simulation;
mod fmu_state;
mod life_cycle;
mod model_exchange;
mod values;

pub use co_simulation::{
    cancel_step, do_step, get_boolean_status, get_integer_status, get_real_output_derivatives,
    get_real_status, get_status, get_string_status, set_real_input_derivatives,
};
pub use fmu_core::api::{exit_initialization_mode, free_instance, reset, terminate, unload};
pub use fmu_state::{
    deserialize_fmu_state, free_fmu_state, get_fmu_state, serialize_fmu_state, serialized_fmu_state_size,
    set_fmu_state,
};
pub use life_cycle::{
    enter_initialization_mode, get_types_platform, get_version, instantiate, set_debug_logging,
    setup_experiment,
};
pub use model_exchange::{
    completed_integrator_step, enter_continuous_time_mode, enter_event_mode, get_continuous_states,
    get_derivatives, get_directional_derivative, get_event_indicators, get_nominals_of_continuous_states,
    new_discrete_states, set_continuous_states, set_time,
};
pub use values::{
    get_boolean, get_integer, get_real, get_string, set_boolean, set_integer, set_real, set_string,
};
