//! The Model Exchange functions of FMI 2.0 (section 3.2): event and continuous-time modes,
//! time, continuous states, derivatives, event indicators, nominals.
//!
//! Each checks its pointers and counts, then calls the core's instance operation; the guard
//! applies the state table, and the core refuses a Co-Simulation instance.

use libc::size_t;

use crate::dialect::FMI2;
use crate::ffi::{Boolean, Component, EventInfo, Status, ValueReference, FALSE, TRUE};
use crate::state::Function;
use fmu_core::api::guard::{guard, ok};
use fmu_core::api::pointers::{out, slice, slice_mut};
use fmu_core::logging::Category;
use fmu_core::Model;

fn boolean(b: bool) -> Boolean {
    if b {
        TRUE
    } else {
        FALSE
    }
}

/// `fmi2EnterEventMode`.
pub unsafe fn enter_event_mode<M: Model>(c: Component) -> Status {
    unsafe { guard::<M, _>(c, Function::EnterEventMode, |inst| ok(inst.enter_event_mode())) }
}

/// `fmi2NewDiscreteStates`: the event update; `*info` is written only when it succeeds.
pub unsafe fn new_discrete_states<M: Model>(c: Component, info: *mut EventInfo) -> Status {
    unsafe {
        guard::<M, _>(c, Function::NewDiscreteStates, |inst| {
            let info = out(info, "fmi2eventInfo")?;
            let e = inst.update_discrete_states()?;
            if inst.log().is_enabled(Category::Events) {
                inst.log().message(
                    Status::Ok,
                    Category::Events,
                    &format!(
                        "fmi2NewDiscreteStates at t = {}: next time event {:?}, states changed {}",
                        inst.core().time(),
                        e.next_event_time,
                        e.values_of_continuous_states_changed
                    ),
                );
            }
            *info = EventInfo {
                new_discrete_states_needed: boolean(e.new_discrete_states_needed),
                terminate_simulation: boolean(e.terminate_simulation),
                nominals_of_continuous_states_changed: boolean(e.nominals_of_continuous_states_changed),
                values_of_continuous_states_changed: boolean(e.values_of_continuous_states_changed),
                next_event_time_defined: boolean(e.next_event_time.is_some()),
                next_event_time: e.next_event_time.unwrap_or(0.0),
            };
            Ok(Status::Ok)
        })
    }
}

/// `fmi2EnterContinuousTimeMode`.
pub unsafe fn enter_continuous_time_mode<M: Model>(c: Component) -> Status {
    unsafe {
        guard::<M, _>(c, Function::EnterContinuousTimeMode, |inst| {
            ok(inst.enter_continuous_time_mode())
        })
    }
}

/// `fmi2CompletedIntegratorStep`: the model has no step events.
pub unsafe fn completed_integrator_step<M: Model>(
    c: Component,
    _no_set_fmu_state_prior: Boolean,
    enter_event_mode: *mut Boolean,
    terminate_simulation: *mut Boolean,
) -> Status {
    unsafe {
        guard::<M, _>(c, Function::CompletedIntegratorStep, |inst| {
            let enter = out(enter_event_mode, "enterEventMode")?;
            let terminate = out(terminate_simulation, "terminateSimulation")?;
            let (e, t) = inst.completed_integrator_step()?;
            *enter = boolean(e);
            *terminate = boolean(t);
            Ok(Status::Ok)
        })
    }
}

/// `fmi2SetTime`.
pub unsafe fn set_time<M: Model>(c: Component, time: f64) -> Status {
    unsafe { guard::<M, _>(c, Function::SetTime, |inst| ok(inst.set_time(time))) }
}

/// `fmi2SetContinuousStates`.
pub unsafe fn set_continuous_states<M: Model>(c: Component, x: *const f64, nx: size_t) -> Status {
    unsafe {
        guard::<M, _>(c, Function::SetContinuousStates, |inst| {
            ok(inst.set_continuous_states(slice(x, nx, "x")?))
        })
    }
}

/// `fmi2GetDerivatives`.
pub unsafe fn get_derivatives<M: Model>(c: Component, dx: *mut f64, nx: size_t) -> Status {
    unsafe {
        guard::<M, _>(c, Function::GetDerivatives, |inst| {
            ok(inst.derivatives(slice_mut(dx, nx, "derivatives")?))
        })
    }
}

/// `fmi2GetEventIndicators`.
pub unsafe fn get_event_indicators<M: Model>(c: Component, z: *mut f64, ni: size_t) -> Status {
    unsafe {
        guard::<M, _>(c, Function::GetEventIndicators, |inst| {
            ok(inst.event_indicators(slice_mut(z, ni, "eventIndicators")?))
        })
    }
}

/// `fmi2GetContinuousStates`.
pub unsafe fn get_continuous_states<M: Model>(c: Component, x: *mut f64, nx: size_t) -> Status {
    unsafe {
        guard::<M, _>(c, Function::GetContinuousStates, |inst| {
            ok(inst.continuous_states(slice_mut(x, nx, "x")?))
        })
    }
}

/// `fmi2GetNominalsOfContinuousStates`.
pub unsafe fn get_nominals_of_continuous_states<M: Model>(c: Component, x: *mut f64, nx: size_t) -> Status {
    unsafe {
        guard::<M, _>(c, Function::GetNominalsOfContinuousStates, |inst| {
            ok(inst.nominals(slice_mut(x, nx, "x_nominal")?))
        })
    }
}

/// `fmi2GetDirectionalDerivative` (both interfaces): `dvUnknown = J dvKnown` for the unknowns
/// (outputs, state derivatives) and knowns (continuous states, Real inputs) named by value
/// reference; refused unless the model provides them.
pub unsafe fn get_directional_derivative<M: Model>(
    c: Component,
    unknowns: *const ValueReference,
    n_unknowns: size_t,
    knowns: *const ValueReference,
    n_knowns: size_t,
    dv_known: *const f64,
    dv_unknown: *mut f64,
) -> Status {
    unsafe {
        guard::<M, _>(c, Function::GetDirectionalDerivative, |inst| {
            let unknowns = slice(unknowns, n_unknowns, "vUnknown_ref")?;
            let knowns = slice(knowns, n_knowns, "vKnown_ref")?;
            let seed = slice(dv_known, n_knowns, "dvKnown")?;
            let out = slice_mut(dv_unknown, n_unknowns, "dvUnknown")?;
            ok(inst.directional_derivative_in(&FMI2, unknowns, knowns, seed, out))
        })
    }
}
