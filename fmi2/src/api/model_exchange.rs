//! The Model Exchange functions of FMI 2.0 (section 3.2): event and continuous-time modes,
//! time, continuous states, derivatives, event indicators, nominals.
//!
//! The work is the core's (`fmu_core::api::model_exchange`), run under this layer's
//! [`Function`] rows; what is FMI 2.0's own is here: the C signatures, the argument names of
//! `fmi2Functions.h` in messages, and the event update's `fmi2EventInfo`.

use libc::size_t;

use crate::dialect::FMI2;
use crate::ffi::{Boolean, Component, EventInfo, Status, ValueReference};
use crate::state::Function;
use fmu_core::api::model_exchange::{self as me, Product::Directional, Values::*};
use fmu_core::api::pointers::out;
use fmu_core::Model;

/// `fmi2EnterEventMode`.
pub unsafe fn enter_event_mode<M: Model>(c: Component) -> Status {
    let f = Function::EnterEventMode;
    unsafe { me::enter_event_mode::<M>(f, c, None) }
}

/// `fmi2NewDiscreteStates`: the event update; `*info` is written only when it succeeds.
pub unsafe fn new_discrete_states<M: Model>(c: Component, info: *mut EventInfo) -> Status {
    unsafe {
        me::update_discrete_states::<M, _>(
            Function::NewDiscreteStates,
            c,
            || out(info, "fmi2eventInfo"),
            |info, e| {
                *info = EventInfo {
                    new_discrete_states_needed: e.new_discrete_states_needed.into(),
                    terminate_simulation: e.terminate_simulation.into(),
                    nominals_of_continuous_states_changed: e.nominals_of_continuous_states_changed.into(),
                    values_of_continuous_states_changed: e.values_of_continuous_states_changed.into(),
                    next_event_time_defined: e.next_event_time.is_some().into(),
                    next_event_time: e.next_event_time.unwrap_or(0.0),
                }
            },
        )
    }
}

/// `fmi2EnterContinuousTimeMode`.
pub unsafe fn enter_continuous_time_mode<M: Model>(c: Component) -> Status {
    let f = Function::EnterContinuousTimeMode;
    unsafe { me::enter_continuous_time_mode::<M>(f, c) }
}

/// `fmi2CompletedIntegratorStep`: the model has no step events.
pub unsafe fn completed_integrator_step<M: Model>(
    c: Component,
    _no_set_fmu_state_prior: Boolean,
    enter_event_mode: *mut Boolean,
    terminate_simulation: *mut Boolean,
) -> Status {
    let f = Function::CompletedIntegratorStep;
    unsafe { me::completed_integrator_step::<M, _>(f, c, enter_event_mode, terminate_simulation) }
}

/// `fmi2SetTime`.
pub unsafe fn set_time<M: Model>(c: Component, time: f64) -> Status {
    let f = Function::SetTime;
    unsafe { me::set_time::<M>(f, c, time) }
}

/// `fmi2SetContinuousStates`.
pub unsafe fn set_continuous_states<M: Model>(c: Component, x: *const f64, nx: size_t) -> Status {
    let f = Function::SetContinuousStates;
    unsafe { me::set_continuous_states::<M>(f, c, x, nx, "x") }
}

/// `fmi2GetDerivatives`.
pub unsafe fn get_derivatives<M: Model>(c: Component, dx: *mut f64, nx: size_t) -> Status {
    let f = Function::GetDerivatives;
    unsafe { me::get_values::<M>(f, c, Derivatives, (dx, nx), "derivatives") }
}

/// `fmi2GetEventIndicators`.
pub unsafe fn get_event_indicators<M: Model>(c: Component, z: *mut f64, ni: size_t) -> Status {
    let f = Function::GetEventIndicators;
    unsafe { me::get_values::<M>(f, c, EventIndicators, (z, ni), "eventIndicators") }
}

/// `fmi2GetContinuousStates`.
pub unsafe fn get_continuous_states<M: Model>(c: Component, x: *mut f64, nx: size_t) -> Status {
    let f = Function::GetContinuousStates;
    unsafe { me::get_values::<M>(f, c, ContinuousStates, (x, nx), "x") }
}

/// `fmi2GetNominalsOfContinuousStates`.
pub unsafe fn get_nominals_of_continuous_states<M: Model>(c: Component, x: *mut f64, nx: size_t) -> Status {
    let f = Function::GetNominalsOfContinuousStates;
    unsafe { me::get_values::<M>(f, c, Nominals, (x, nx), "x_nominal") }
}

/// `fmi2GetDirectionalDerivative` (both interfaces): `dvUnknown = J dvKnown` for the unknowns
/// (outputs, state derivatives) and knowns (continuous states, Real inputs) named by value
/// reference, a seed per known and a sensitivity per unknown; refused unless the model
/// provides them.
pub unsafe fn get_directional_derivative<M: Model>(
    c: Component,
    unknowns: *const ValueReference,
    n_unknowns: size_t,
    knowns: *const ValueReference,
    n_knowns: size_t,
    dv_known: *const f64,
    dv_unknown: *mut f64,
) -> Status {
    let j = me::Jacobian {
        unknowns: (unknowns, n_unknowns),
        knowns: (knowns, n_knowns),
        seed: (dv_known, n_knowns),
        sensitivity: (dv_unknown, n_unknowns),
    };
    let f = Function::GetDirectionalDerivative;
    let names = ["vUnknown_ref", "vKnown_ref", "dvKnown", "dvUnknown"];
    unsafe { me::get_partial_derivative::<M>(f, c, &FMI2, Directional, j, names) }
}
