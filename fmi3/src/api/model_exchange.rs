//! The Model Exchange functions of FMI 3.0 (FMI 3.0.2, 2.3 and 3.2): event and continuous-time
//! modes, time, continuous states, derivatives, event indicators, nominals, their numbers, and
//! the directional and adjoint derivatives of both interfaces.
//!
//! Each checks its pointers and counts, then calls the core's instance operation; the guard
//! applies the state table, and the core refuses a Co-Simulation instance. Out-arguments are
//! checked before anything changes and written only when the call succeeds.

use std::ffi::c_void;

use fmu_core::api::guard::{guard, ok};
use fmu_core::api::pointers::{out, slice, slice_mut};
use fmu_core::instance::Failure;
use fmu_core::logging::Category;
use fmu_core::{Interface, Model, Status};

use crate::dialect::FMI3;
use crate::ffi::{Boolean, ValueReference, FALSE, TRUE};
use crate::state::Function;

type I = *mut c_void;

fn boolean(b: bool) -> Boolean {
    if b {
        TRUE
    } else {
        FALSE
    }
}

/// `fmi3EnterEventMode`: Model Exchange's, from Continuous-Time Mode. A Co-Simulation instance
/// was made with `eventModeUsed = false` (the FMUs have no Event Mode in Co-Simulation), so it
/// is refused with that capability named.
pub unsafe fn enter_event_mode<M: Model>(c: I) -> Status {
    unsafe {
        guard::<M, _>(c, Function::EnterEventMode, |inst| {
            if inst.interface() == Interface::CoSimulation {
                return Err(Failure::refused(
                    "not supported: the FMU has no Event Mode in Co-Simulation (hasEventMode = false)",
                ));
            }
            ok(inst.enter_event_mode())
        })
    }
}

/// The out-arguments of `fmi3UpdateDiscreteStates`.
pub struct DiscreteStatesOut {
    /// `discreteStatesNeedUpdate`.
    pub need_update: *mut Boolean,
    /// `terminateSimulation`.
    pub terminate: *mut Boolean,
    /// `nominalsOfContinuousStatesChanged`.
    pub nominals_changed: *mut Boolean,
    /// `valuesOfContinuousStatesChanged`.
    pub values_changed: *mut Boolean,
    /// `nextEventTimeDefined`.
    pub next_defined: *mut Boolean,
    /// `nextEventTime`.
    pub next_time: *mut f64,
}

/// `fmi3UpdateDiscreteStates`: the event update, its flags returned through the six pointers
/// (3.0.2, 2.3.5), all checked before the update and written only when it succeeds.
pub unsafe fn update_discrete_states<M: Model>(c: I, o: DiscreteStatesOut) -> Status {
    unsafe {
        guard::<M, _>(c, Function::UpdateDiscreteStates, |inst| {
            let need = out(o.need_update, "discreteStatesNeedUpdate")?;
            let terminate = out(o.terminate, "terminateSimulation")?;
            let nominals = out(o.nominals_changed, "nominalsOfContinuousStatesChanged")?;
            let values = out(o.values_changed, "valuesOfContinuousStatesChanged")?;
            let defined = out(o.next_defined, "nextEventTimeDefined")?;
            let next = out(o.next_time, "nextEventTime")?;
            let e = inst.update_discrete_states()?;
            if inst.log().is_enabled(Category::Events) {
                inst.log().message(
                    Status::Ok,
                    Category::Events,
                    &format!(
                        "fmi3UpdateDiscreteStates at t = {}: next time event {:?}, states changed {}",
                        inst.core().time(),
                        e.next_event_time,
                        e.values_of_continuous_states_changed
                    ),
                );
            }
            *need = boolean(e.new_discrete_states_needed);
            *terminate = boolean(e.terminate_simulation);
            *nominals = boolean(e.nominals_of_continuous_states_changed);
            *values = boolean(e.values_of_continuous_states_changed);
            *defined = boolean(e.next_event_time.is_some());
            // 2.3.5: nextEventTime is only meaningful when defined; 0 otherwise, as in FMI 2.0.
            *next = e.next_event_time.unwrap_or(0.0);
            Ok(Status::Ok)
        })
    }
}

/// `fmi3EnterContinuousTimeMode`.
pub unsafe fn enter_continuous_time_mode<M: Model>(c: I) -> Status {
    unsafe {
        guard::<M, _>(c, Function::EnterContinuousTimeMode, |inst| {
            ok(inst.enter_continuous_time_mode())
        })
    }
}

/// `fmi3CompletedIntegratorStep`: the model has no step events.
pub unsafe fn completed_integrator_step<M: Model>(
    c: I,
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

/// `fmi3SetTime`.
pub unsafe fn set_time<M: Model>(c: I, time: f64) -> Status {
    unsafe { guard::<M, _>(c, Function::SetTime, |inst| ok(inst.set_time(time))) }
}

/// `fmi3SetContinuousStates`.
pub unsafe fn set_continuous_states<M: Model>(c: I, x: *const f64, nx: usize) -> Status {
    unsafe {
        guard::<M, _>(c, Function::SetContinuousStates, |inst| {
            ok(inst.set_continuous_states(slice(x, nx, "continuousStates")?))
        })
    }
}

/// `fmi3GetContinuousStateDerivatives`.
pub unsafe fn get_continuous_state_derivatives<M: Model>(c: I, dx: *mut f64, nx: usize) -> Status {
    unsafe {
        guard::<M, _>(c, Function::GetContinuousStateDerivatives, |inst| {
            ok(inst.derivatives(slice_mut(dx, nx, "derivatives")?))
        })
    }
}

/// `fmi3GetEventIndicators`.
pub unsafe fn get_event_indicators<M: Model>(c: I, z: *mut f64, ni: usize) -> Status {
    unsafe {
        guard::<M, _>(c, Function::GetEventIndicators, |inst| {
            ok(inst.event_indicators(slice_mut(z, ni, "eventIndicators")?))
        })
    }
}

/// `fmi3GetContinuousStates`.
pub unsafe fn get_continuous_states<M: Model>(c: I, x: *mut f64, nx: usize) -> Status {
    unsafe {
        guard::<M, _>(c, Function::GetContinuousStates, |inst| {
            ok(inst.continuous_states(slice_mut(x, nx, "continuousStates")?))
        })
    }
}

/// `fmi3GetNominalsOfContinuousStates`.
pub unsafe fn get_nominals_of_continuous_states<M: Model>(c: I, x: *mut f64, nx: usize) -> Status {
    unsafe {
        guard::<M, _>(c, Function::GetNominalsOfContinuousStates, |inst| {
            ok(inst.nominals(slice_mut(x, nx, "nominals")?))
        })
    }
}

/// `fmi3GetNumberOfEventIndicators`.
pub unsafe fn get_number_of_event_indicators<M: Model>(c: I, n: *mut usize) -> Status {
    unsafe {
        guard::<M, _>(c, Function::GetNumberOfEventIndicators, |inst| {
            let n = out(n, "nEventIndicators")?;
            *n = inst.number_of_event_indicators()?;
            Ok(Status::Ok)
        })
    }
}

/// `fmi3GetNumberOfContinuousStates`.
pub unsafe fn get_number_of_continuous_states<M: Model>(c: I, n: *mut usize) -> Status {
    unsafe {
        guard::<M, _>(c, Function::GetNumberOfContinuousStates, |inst| {
            let n = out(n, "nContinuousStates")?;
            *n = inst.number_of_continuous_states()?;
            Ok(Status::Ok)
        })
    }
}

/// The arguments of `fmi3GetDirectionalDerivative` and `fmi3GetAdjointDerivative` (the same
/// signature, 3.0.2, 2.2.11): unknowns and knowns by value reference, the seed and the
/// sensitivity with their sizes.
pub struct Jacobian {
    /// `unknowns`, `nUnknowns`.
    pub unknowns: (*const ValueReference, usize),
    /// `knowns`, `nKnowns`.
    pub knowns: (*const ValueReference, usize),
    /// `seed`, `nSeed`.
    pub seed: (*const f64, usize),
    /// `sensitivity`, `nSensitivity`.
    pub sensitivity: (*mut f64, usize),
}

/// `fmi3GetDirectionalDerivative` (both interfaces): `sensitivity = J seed`, a seed per known
/// and a sensitivity per unknown (all scalar variables, so the sizes are the counts); refused,
/// with the reason, by a model without them.
pub unsafe fn get_directional_derivative<M: Model>(c: I, j: Jacobian) -> Status {
    unsafe {
        guard::<M, _>(c, Function::GetDirectionalDerivative, |inst| {
            let unknowns = slice(j.unknowns.0, j.unknowns.1, "unknowns")?;
            let knowns = slice(j.knowns.0, j.knowns.1, "knowns")?;
            let seed = slice(j.seed.0, j.seed.1, "seed")?;
            let out = slice_mut(j.sensitivity.0, j.sensitivity.1, "sensitivity")?;
            ok(inst.directional_derivative_in(&FMI3, unknowns, knowns, seed, out))
        })
    }
}

/// `fmi3GetAdjointDerivative` (both interfaces): `sensitivity = J^T seed`, a seed per unknown
/// and a sensitivity per known.
pub unsafe fn get_adjoint_derivative<M: Model>(c: I, j: Jacobian) -> Status {
    unsafe {
        guard::<M, _>(c, Function::GetAdjointDerivative, |inst| {
            let unknowns = slice(j.unknowns.0, j.unknowns.1, "unknowns")?;
            let knowns = slice(j.knowns.0, j.knowns.1, "knowns")?;
            let seed = slice(j.seed.0, j.seed.1, "seed")?;
            let out = slice_mut(j.sensitivity.0, j.sensitivity.1, "sensitivity")?;
            ok(inst.adjoint_derivative_in(&FMI3, unknowns, knowns, seed, out))
        })
    }
}
