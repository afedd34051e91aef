//! The Model Exchange functions of FMI 3.0 (FMI 3.0.2, 2.3 and 3.2): event and continuous-time
//! modes, time, continuous states, derivatives, event indicators, nominals, their numbers, and
//! the directional and adjoint derivatives of both interfaces.
//!
//! The work is the core's (`fmu_core::api::model_exchange`), run under this layer's
//! [`Function`] rows, as in FMI 2.0; what is FMI 3.0's own is here: the C signatures, the
//! argument names of `fmi3Functions.h` in messages, the six out-arguments of the event update,
//! the refusal of Event Mode in Co-Simulation and the two counts FMI 2.0 does not have.

use std::ffi::c_void;

use fmu_core::api::guard::guard;
use fmu_core::api::model_exchange::{self as me, Product::*, Values::*};
use fmu_core::api::pointers::out;
use fmu_core::outcome::Outcome;
use fmu_core::{Instance, Model, Status};

use crate::dialect::FMI3;
use crate::ffi::Boolean;
use crate::state::Function;

pub use fmu_core::api::model_exchange::Jacobian;

type I = *mut c_void;

/// `fmi3EnterEventMode`: Model Exchange's, from Continuous-Time Mode. A Co-Simulation instance
/// was made with `eventModeUsed = false` (the FMUs have no Event Mode in Co-Simulation), so it
/// is refused with that capability named.
pub unsafe fn enter_event_mode<M: Model>(c: I) -> Status {
    let f = Function::EnterEventMode;
    let co_simulation = "not supported: the FMU has no Event Mode in Co-Simulation (hasEventMode = false)";
    unsafe { me::enter_event_mode::<M>(f, c, Some(co_simulation)) }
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
        me::update_discrete_states::<M, _>(
            Function::UpdateDiscreteStates,
            c,
            || {
                Ok((
                    out(o.need_update, "discreteStatesNeedUpdate")?,
                    out(o.terminate, "terminateSimulation")?,
                    out(o.nominals_changed, "nominalsOfContinuousStatesChanged")?,
                    out(o.values_changed, "valuesOfContinuousStatesChanged")?,
                    out(o.next_defined, "nextEventTimeDefined")?,
                    out(o.next_time, "nextEventTime")?,
                ))
            },
            |(need, terminate, nominals, values, defined, next), e| {
                *need = e.new_discrete_states_needed.into();
                *terminate = e.terminate_simulation.into();
                *nominals = e.nominals_of_continuous_states_changed.into();
                *values = e.values_of_continuous_states_changed.into();
                *defined = e.next_event_time.is_some().into();
                // 2.3.5: nextEventTime is only meaningful when defined; 0 otherwise, as in FMI 2.0.
                *next = e.next_event_time.unwrap_or(0.0);
            },
        )
    }
}

/// `fmi3EnterContinuousTimeMode`.
pub unsafe fn enter_continuous_time_mode<M: Model>(c: I) -> Status {
    let f = Function::EnterContinuousTimeMode;
    unsafe { me::enter_continuous_time_mode::<M>(f, c) }
}

/// `fmi3CompletedIntegratorStep`: the model has no step events.
pub unsafe fn completed_integrator_step<M: Model>(
    c: I,
    _no_set_fmu_state_prior: Boolean,
    enter_event_mode: *mut Boolean,
    terminate_simulation: *mut Boolean,
) -> Status {
    let f = Function::CompletedIntegratorStep;
    unsafe { me::completed_integrator_step::<M, _>(f, c, enter_event_mode, terminate_simulation) }
}

/// `fmi3SetTime`.
pub unsafe fn set_time<M: Model>(c: I, time: f64) -> Status {
    let f = Function::SetTime;
    unsafe { me::set_time::<M>(f, c, time) }
}

/// `fmi3SetContinuousStates`.
pub unsafe fn set_continuous_states<M: Model>(c: I, x: *const f64, nx: usize) -> Status {
    let f = Function::SetContinuousStates;
    unsafe { me::set_continuous_states::<M>(f, c, x, nx, "continuousStates") }
}

/// `fmi3GetContinuousStateDerivatives`.
pub unsafe fn get_continuous_state_derivatives<M: Model>(c: I, dx: *mut f64, nx: usize) -> Status {
    let f = Function::GetContinuousStateDerivatives;
    unsafe { me::get_values::<M>(f, c, Derivatives, (dx, nx), "derivatives") }
}

/// `fmi3GetEventIndicators`.
pub unsafe fn get_event_indicators<M: Model>(c: I, z: *mut f64, ni: usize) -> Status {
    let f = Function::GetEventIndicators;
    unsafe { me::get_values::<M>(f, c, EventIndicators, (z, ni), "eventIndicators") }
}

/// `fmi3GetContinuousStates`.
pub unsafe fn get_continuous_states<M: Model>(c: I, x: *mut f64, nx: usize) -> Status {
    let f = Function::GetContinuousStates;
    unsafe { me::get_values::<M>(f, c, ContinuousStates, (x, nx), "continuousStates") }
}

/// `fmi3GetNominalsOfContinuousStates`.
pub unsafe fn get_nominals_of_continuous_states<M: Model>(c: I, x: *mut f64, nx: usize) -> Status {
    let f = Function::GetNominalsOfContinuousStates;
    unsafe { me::get_values::<M>(f, c, Nominals, (x, nx), "nominals") }
}

/// Writes the count that `number` gives of the instance to `*n`, named `what` in messages.
unsafe fn count<M: Model>(
    f: Function,
    c: I,
    (n, what): (*mut usize, &str),
    number: fn(&Instance<M>) -> Outcome<usize>,
) -> Status {
    unsafe {
        guard::<M, _>(c, f, |inst| {
            let n = out(n, what)?;
            *n = number(inst)?;
            Ok(Status::Ok)
        })
    }
}

/// `fmi3GetNumberOfEventIndicators`.
pub unsafe fn get_number_of_event_indicators<M: Model>(c: I, n: *mut usize) -> Status {
    let (f, number) = (
        Function::GetNumberOfEventIndicators,
        Instance::number_of_event_indicators,
    );
    unsafe { count::<M>(f, c, (n, "nEventIndicators"), number) }
}

/// `fmi3GetNumberOfContinuousStates`.
pub unsafe fn get_number_of_continuous_states<M: Model>(c: I, n: *mut usize) -> Status {
    let (f, number) = (
        Function::GetNumberOfContinuousStates,
        Instance::number_of_continuous_states,
    );
    unsafe { count::<M>(f, c, (n, "nContinuousStates"), number) }
}

/// The C names of a Jacobian's arrays (unknowns, knowns, seed, sensitivity), for messages.
const JACOBIAN: [&str; 4] = ["unknowns", "knowns", "seed", "sensitivity"];

/// `fmi3GetDirectionalDerivative` (both interfaces): `sensitivity = J seed`, a seed per known
/// and a sensitivity per unknown (all scalar variables, so the sizes are the counts); refused,
/// with the reason, by a model without them.
pub unsafe fn get_directional_derivative<M: Model>(c: I, j: Jacobian) -> Status {
    let f = Function::GetDirectionalDerivative;
    unsafe { me::get_partial_derivative::<M>(f, c, &FMI3, Directional, j, JACOBIAN) }
}

/// `fmi3GetAdjointDerivative` (both interfaces): `sensitivity = J^T seed`, a seed per unknown
/// and a sensitivity per known.
pub unsafe fn get_adjoint_derivative<M: Model>(c: I, j: Jacobian) -> Status {
    let f = Function::GetAdjointDerivative;
    unsafe { me::get_partial_derivative::<M>(f, c, &FMI3, Adjoint, j, JACOBIAN) }
}
